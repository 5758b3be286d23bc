"""Interval assignment: integer division numbers for every edge (stage 5).

A small integer program solved by :func:`scipy.optimize.milp` (HiGHS; its
solves go through :func:`._highs.milp`, the same model and options handed
to the same HiGHS binding with less of scipy's per-call work, the same
answers), after Mitchell's interval assignment (min-max of relative
deviation from goals):

* one integer x_e >= 1 per edge of the :class:`~.sides.EdgeGraph` (a block
  side is a chain of edges; a side shared by two blocks is the same edges,
  so both neighbours see one count);
* a grid block: Σ side 0 = Σ side 2 and Σ side 1 = Σ side 3;
* a midpoint block (m sides): integer spokes s_i >= 1 with the half of
  side i from its first corner to the spoke end M_i summing to s_(i−1) and
  the other half to s_(i+1) (so side i has s_(i−1) + s_(i+1));
* counts fixed by the caller: Σ x_e over the edges on a boundary curve
  equals the count given for that curve;
* goal g = L / h for every edge (L its length, h the target size), or
  ∫ ρ ds on a boundary edge with curvature sizing (:mod:`.sizing`), whose
  curvature rule is then also a hard lower bound on the count; |M_i C| / h
  for spoke i of a midpoint template;
  the objective is  max_j d_j + (1/J) Σ_j d_j  with
  d_j >= |x_j − g_j| / max(g_j, 1): the worst relative deviation first,
  then the total.

Each d_j also has a third lower bound, the chord of |x − g_j| / max(g_j, 1)
between the integers either side of g_j: above it wherever x is an integer
(|x − g| is convex, so the chord's extension lies below it beyond those two
integers), so no integer solution is cut off and the optimum is the same,
but it is the convex hull of the integer points: the LP relaxation is much
tighter, and HiGHS closes the gap at its root in about half the time (the
aerofoil's solve 14 → 6 ms; over the paper set and 200 generated faces 1.14
→ 0.71 s). Where several assignments reach the optimum, which one HiGHS
returns may differ from the formulation without the chords.

Most rules tie two unknowns equal; :func:`.tied_classes._tied_classes`
groups the unknowns so tied. Where every rule is such a tie and no count is
fixed (the rectangle, the hexagon, the triangle; 7 of 135 problems from 200
generated faces) the classes are free of each other but for the objective,
and :func:`.tied_classes._separable_optimum` finds the optimum from their
tables without HiGHS (0.3 ms against HiGHS's 0.8–2.5; the same counts on
all ten). Where
a few rules sum several unknowns, :func:`.tied_groups.grouped_optimum`
enumerates the classes they join inside a box round the goals, exactly,
when those groups are small (the plate with holes, the annulus, the disc,
the L-shape). Else the classes give HiGHS its first box
(:func:`_solve_bounded`).
"""

from __future__ import annotations

import dataclasses
import functools
import math
import warnings

import numpy as np

from .errors import IntervalAssignmentError, MeshingError
from .templates import TemplateKind, side_halves
from .tied_classes import _separable_optimum, _tied_classes, _tied_estimate
from .tied_groups import grouped_optimum

__all__ = ["IntervalAssignment", "assign_intervals"]

_NO_FEASIBILITY_JUMP = {"mip_heuristic_run_feasibility_jump": False}
"""HiGHS's feasibility jump heuristic spends a fixed ~7 ms even on a
9-variable problem, where its branch and bound needs ~1 ms; it only finds
incumbents, so the optimum is the same without it."""


_SEPARABLE = True  # the exact optimum of separable problems (off only to test it against HiGHS's)

_GROUPED = True  # the exact optimum of ties plus a few sum rules (off only to test it against HiGHS's)

_CHORDS = True  # the chord rows (see the module docstring; off only to test they change no optimum)


@functools.lru_cache(maxsize=None)
def _highs_options() -> tuple:
    """The extra options for milp, passed to HiGHS verbatim: the switch above
    where the HiGHS inside this scipy has it, else none."""
    try:
        from scipy.optimize._highspy import _core

        known = hasattr(_core.HighsOptions(), "mip_heuristic_run_feasibility_jump")
    except Exception:  # pragma: no cover - another scipy layout: leave HiGHS's defaults
        known = False
    return tuple(_NO_FEASIBILITY_JUMP.items()) if known else ()


@dataclasses.dataclass(frozen=True)
class IntervalAssignment:
    """Division numbers.

    Attributes
    ----------
    edges : (E,) int64 — intervals on every edge of the edge graph
    spokes : dict — block index -> (m,) int64 spokes s_i of a midpoint template
    max_deviation : float — the largest |x − g| / max(g, 1) over edges and spokes
    """

    edges: np.ndarray
    spokes: dict
    max_deviation: float

    def side_counts(self, sides) -> np.ndarray:
        """(m,) intervals along each logical side of a :class:`~.sides.BlockSides`."""
        return np.array([sum(int(self.edges[e]) for e, _ in side) for side in sides.sides], dtype=np.int64)


def assign_intervals(boundary, graph, templates, size: float, counts: dict | None = None,
                     sizing=None) -> IntervalAssignment:
    """Solve the interval assignment (see the module docstring).

    Parameters
    ----------
    boundary : Boundary
    graph : EdgeGraph
    templates : tuple of Template — one per block of ``graph``
    size : float — target element size h (absolute)
    counts : dict, optional — boundary curve index -> intervals on that curve
    sizing : Sizing, optional — curvature sizing of boundary edges: their
        goal becomes ∫ ρ ds and the curvature rule a lower bound on their
        count (default: goal L / h, no bound)

    Raises
    ------
    IntervalAssignmentError
        when the fixed counts cannot all hold, naming the curves in conflict.
    """
    from scipy.optimize import Bounds, LinearConstraint

    from ._highs import milp

    if not (np.isfinite(size) and size > 0):
        raise MeshingError(f"the target size must be a positive finite length, got {size!r}")
    counts = dict(counts or {})
    for c, n in counts.items():
        if not (isinstance(c, (int, np.integer)) and 0 <= c < len(boundary.curves)):
            raise IntervalAssignmentError(f"curve {c!r} does not exist: the face has curves 0 to "
                                          f"{len(boundary.curves) - 1}")
        if not (isinstance(n, (int, np.integer)) and n >= 1):
            raise IntervalAssignmentError(f"curve {c}: an interval count must be a positive integer, got {n!r}")
    n_edges = len(graph.edges)
    # integer unknowns: edges, then the spokes of every midpoint template;
    # goals: (unknown, goal) pairs, one deviation variable d_j each
    targets = [(i, e.length / size) for i, e in enumerate(graph.edges)]
    least = {}
    if sizing is not None:
        for i, e in enumerate(graph.edges):
            if e.on_boundary:
                goal, least[i] = sizing.goal_and_least(boundary.curves[e.curve], e.t0, e.t1)
                targets[i] = (i, max(goal, least[i]))
    spoke_at = {}
    n_int = n_edges
    for sides, tpl in zip(graph.blocks, templates):
        if tpl.kind is TemplateKind.MIDPOINT:
            spoke_at[sides.block] = n_int + np.arange(sides.m)
            targets.extend((n_int + i, float(np.linalg.norm(tpl.spoke_ends[i] - tpl.centre)) / size)
                           for i in range(sides.m))
            n_int += sides.m
    unknown = np.array([t[0] for t in targets], dtype=np.int64)
    goals = np.array([t[1] for t in targets], float)
    scale = np.maximum(goals, 1.0)
    n_goals = len(targets)
    n_var = n_int + n_goals + 1  # x, d, z
    rows, lo, hi = [], [], []  # rows: {column: value}, the constraint matrix's nonzeros
    rule_block = []  # the block of each template rule (the rows before the goal rows)

    def counted(edges, r=None):  # r[e] += 1.0 for each edge, as a dense row would
        r = {} if r is None else r
        for e, _ in edges:
            r[e] = r.get(e, 0.0) + 1.0
        return r

    for sides, tpl in zip(graph.blocks, templates):
        if tpl.kind is TemplateKind.GRID:
            side_rows = [counted(side) for side in sides.sides]
            for a, b in ((0, 2), (1, 3)):
                ra, rb = side_rows[a], side_rows[b]
                rows.append({e: ra.get(e, 0.0) - rb.get(e, 0.0) for e in {**ra, **rb}})
                lo.append(0.0)
                hi.append(0.0)
                rule_block.append(sides.block)
        else:
            s = spoke_at[sides.block]
            m = sides.m
            for i, halves in enumerate(side_halves(graph, sides, tpl)):
                for half, spoke in zip(halves, (s[(i - 1) % m], s[(i + 1) % m])):
                    r = counted(half)
                    r[int(spoke)] = r.get(int(spoke), 0.0) - 1.0
                    rows.append(r)
                    lo.append(0.0)
                    hi.append(0.0)
                    rule_block.append(sides.block)
    # the goal rows on whole arrays (the same as a dict per row, built row by
    # row, gives), and the matrix in the CSC form milp converts it to (once here,
    # not in each of its two calls: the same arrays)
    cols, vals, low = _goal_rows(unknown, goals, scale, n_int, n_var)
    a = _csr(rows, n_var, (cols, vals))
    base = (a.tocsc(), np.concatenate([np.array(lo, float), low]),
            np.concatenate([np.array(hi, float), np.full(len(low), np.inf)]))
    fixed_rows = {}
    for c, n in counts.items():
        r = np.zeros(n_var)
        on = graph.edges_on_curve(c)
        if not on:  # pragma: no cover - every curve carries at least one edge
            raise IntervalAssignmentError(f"curve {c} is in no block side")
        r[on] = 1.0
        fixed_rows[c] = (r, float(n))
    cost = np.zeros(n_var)
    cost[n_int:n_int + n_goals] = 1.0 / n_goals
    cost[-1] = 1.0
    integrality = np.zeros(n_var)
    integrality[:n_int] = 1
    lower = np.ones(n_int)
    for e, n in least.items():
        lower[e] = max(1, int(n))
    bounds = Bounds(np.concatenate([lower, np.zeros(n_goals + 1)]), np.full(n_var, np.inf))

    def problem(fixed):
        from scipy.sparse import csr_array

        a, lo_, hi_ = base
        if fixed:
            a = np.vstack([a.toarray()] + [fixed_rows[c][0] for c in fixed])
            vals = np.array([fixed_rows[c][1] for c in fixed])
            lo_, hi_ = np.concatenate([lo_, vals]), np.concatenate([hi_, vals])
            a = csr_array(a)
        return LinearConstraint(a, lo_, hi_)

    def solve(fixed, box=bounds, constraints=None):
        with warnings.catch_warnings():  # an option milp passes to HiGHS verbatim
            warnings.simplefilter("ignore", RuntimeWarning)
            return milp(cost, constraints=constraints or problem(fixed), integrality=integrality, bounds=box,
                        options=dict(_highs_options()))

    result = None
    if n_goals:
        tied = _tied_classes(rows, lo, hi, n_int, unknown, goals, scale, lower)
        if not fixed_rows and _SEPARABLE:
            result = _separable_optimum(tied, unknown, goals, scale, n_int, n_var)
    if result is None:
        estimate = _tied_estimate(tied, n_goals) if n_goals else 0.0
        if n_goals and not fixed_rows and not tied.every and _GROUPED:
            result = grouped_optimum(rows, lo, hi, n_int, unknown, goals, scale, n_var, tied, estimate)
    if result is None:
        result = _solve_bounded(list(fixed_rows), problem, solve, cost, bounds, unknown, goals, scale, n_int,
                                estimate)
    if result.status == 2 or result.x is None:
        if not fixed_rows:
            blocks = _rules_in_conflict(base[0][:len(rule_block)].toarray(), np.array(rule_block), n_int,
                                        integrality[:n_int], bounds.lb[:n_int])
            raise MeshingError(
                f"the interval assignment has no solution: the template rules of blocks {blocks} (opposite "
                "sides equal in a 4-sided block, side i = s(i-1) + s(i+1) in a midpoint one) cannot all hold "
                "with at least one interval on every edge (and the curvature minimum on curved ones)")
        raise IntervalAssignmentError(_explain(graph, templates, counts, fixed_rows, solve))
    x = np.rint(result.x[:n_int]).astype(np.int64)
    spokes = {blk: x[idx] for blk, idx in spoke_at.items()}
    deviation = float(np.max(np.abs(x[unknown] - goals) / scale)) if n_goals else 0.0
    return IntervalAssignment(x[:n_edges], spokes, deviation)


def _goal_rows(unknown, goals, scale, n_int, n_var):
    """The rows of every goal j, the same as a dict per row built one goal at
    a time gives (the test's reference): d_j >= ±(x − g)/scale, z >= d_j and (where g is not
    an integer) the chord through (⌊g⌋, (g − ⌊g⌋)/scale) and (⌊g⌋ + 1,
    (⌊g⌋ + 1 − g)/scale), as (n_rows, 2) columns (increasing along each row)
    and values (a 0 where :func:`_csr` leaves the entry out) and (n_rows,)
    lower bounds; the same floating-point operations on whole arrays."""
    n = len(unknown)
    d = n_int + np.arange(n)
    fl = np.floor(goals)
    chord = (fl < goals) if _CHORDS else np.zeros(n, dtype=bool)
    slope = (2 * fl + 1 - 2 * goals) / scale
    cols = np.empty((n, 4, 2), dtype=np.int64)
    vals = np.empty((n, 4, 2))
    low = np.empty((n, 4))
    cols[:, 0, 0] = cols[:, 1, 0] = cols[:, 3, 0] = unknown
    cols[:, 0, 1] = cols[:, 1, 1] = cols[:, 3, 1] = cols[:, 2, 0] = d
    cols[:, 2, 1] = n_var - 1
    vals[:, 0, 0] = -1.0 / scale
    vals[:, 1, 0] = 1.0 / scale
    vals[:, 3, 0] = -slope
    vals[:, 0, 1] = vals[:, 1, 1] = vals[:, 3, 1] = vals[:, 2, 1] = 1.0
    vals[:, 2, 0] = -1.0
    low[:, 0] = -goals / scale
    low[:, 1] = goals / scale
    low[:, 2] = 0.0
    low[:, 3] = (goals - fl) / scale - slope * fl
    keep = np.ones((n, 4), dtype=bool)
    keep[:, 3] = chord
    return cols[keep], vals[keep], low[keep]


def _csr(rows, n_var, tail=None):
    """The CSR matrix of the rows ({column: value}) that csr_array of their
    dense form gives: columns sorted in each row, zeros left out; ``tail``:
    (columns, values) of further rows of two entries each ((k, 2) arrays,
    the columns increasing along each row), appended likewise."""
    from scipy.sparse import csr_array

    indptr, indices, data = [0], [], []
    for r in rows:
        for c in sorted(r):
            if r[c] != 0:
                indices.append(c)
                data.append(r[c])
        indptr.append(len(indices))
    indptr, indices, data = (np.array(indptr, dtype=np.int32), np.array(indices, dtype=np.int32),
                             np.array(data, dtype=float))
    n_rows = len(rows)
    if tail is not None and len(tail[0]):
        cols, vals = tail
        keep = vals != 0
        indices = np.concatenate([indices, cols[keep].astype(np.int32)])
        data = np.concatenate([data, vals[keep]])
        indptr = np.concatenate([indptr, indptr[-1] + np.cumsum(keep.sum(axis=1), dtype=np.int32)])
        n_rows += len(cols)
    return csr_array((data, indices, indptr), shape=(n_rows, n_var))


def _solve_bounded(fixed, problem, solve, cost, bounds, unknown, goals, scale, n_int, estimate=None):
    """The MILP solved inside a box round the goals: for a guess F every
    unknown is bounded to |x − g| <= F · scale and every deviation to <= F.
    Any solution with objective <= F has all its deviations <= F (they are
    at most the max deviation), so when the boxed problem's optimum is <= F
    it is the optimum of the whole problem (and the optima are the same
    set), whatever F was; otherwise the next guess, and at last the unboxed
    problem. The box lets HiGHS's presolve and branching finish in a few
    milliseconds. The guesses: 3 e + 1 from the ``estimate`` e of
    :func:`.tied_classes._tied_estimate` (it holds on 13 of the paper set's
    13 problems and on 128 of 131 from 200 generated faces, and saves the LP, a third of
    HiGHS's time here); then, from the LP relaxation's value v0 (a lower
    bound on the optimum v*), 1.5 v0 + 0.5 and 4 v0 + 2."""
    from scipy.optimize import Bounds

    from ._highs import milp

    constraints = problem(fixed)

    def boxed(guess):
        lo, hi = bounds.lb.copy(), bounds.ub.copy()
        slack = guess * scale
        lo[unknown] = np.maximum(lo[unknown], np.ceil(goals - slack - 1e-7 * (1.0 + goals)))
        hi[unknown] = np.minimum(hi[unknown], np.floor(goals + slack + 1e-7 * (1.0 + goals)))
        hi[n_int:] = guess
        if np.any(lo > hi):
            return None
        result = solve(fixed, Bounds(lo, hi), constraints)
        if result.status == 0 and result.x is not None and result.fun <= guess:
            return result
        return None

    if len(unknown):
        if estimate is not None:  # a first guess without the LP
            result = boxed(3.0 * estimate + 1.0)
            if result is not None:
                return result
        relaxed = milp(cost, constraints=constraints, bounds=bounds)  # the LP relaxation
        if relaxed.status == 0 and relaxed.x is not None and math.isfinite(relaxed.fun):
            v0 = max(float(relaxed.fun), 0.0)
            for guess in (1.5 * v0 + 0.5, 4.0 * v0 + 2.0):
                result = boxed(guess)
                if result is not None:
                    return result
    return solve(fixed, bounds, constraints)


def _rules_in_conflict(rules, rule_block, n_int, integrality, lower) -> list:
    """The blocks whose template rules an infeasible assignment breaks: the
    rules left unmet when every rule may be broken at a cost (the least total
    breach, counts integral and at least their lower bounds)."""
    from scipy.optimize import Bounds, LinearConstraint, milp

    m = len(rules)
    if not m:
        return []
    a = np.hstack([rules[:, :n_int], np.eye(m), -np.eye(m)])  # rule + over − under = 0
    cost = np.concatenate([np.zeros(n_int), np.ones(2 * m)])
    res = milp(cost, constraints=LinearConstraint(a, 0.0, 0.0),
               integrality=np.concatenate([integrality, np.zeros(2 * m)]),
               bounds=Bounds(np.concatenate([lower, np.zeros(2 * m)]), np.inf))
    if res.x is None:  # pragma: no cover - breaking every rule is always allowed
        return sorted({int(b) for b in rule_block})
    breach = res.x[n_int:n_int + m] + res.x[n_int + m:]
    return sorted({int(b) for b in rule_block[breach > 1e-9]}) or sorted({int(b) for b in rule_block})


def _explain(graph, templates, counts, fixed_rows, solve) -> str:
    """Name the fixed curves in conflict: those whose release alone makes the
    problem feasible (or all of them), and the blocks that join them."""
    fixed = list(fixed_rows)
    culprits = [c for c in fixed if solve([d for d in fixed if d != c]).status == 0] or fixed
    kinds = {t.block: t for t in templates}
    blocks = sorted({s.block for s in graph.blocks for side in s.sides for e, _ in side
                     if graph.edges[e].curve in culprits})
    described = []
    for b in blocks:
        t = kinds[b]
        rule = ("opposite sides equal" if t.kind is TemplateKind.GRID
                else f"{t.m}-sided midpoint template: side i = s(i-1) + s(i+1)")
        described.append(f"block {b} ({rule})")
    fixed_txt = ", ".join(f"curve {c} = {counts[c]}" for c in culprits)
    return (f"the interval counts fixed on curves {culprits} cannot all hold ({fixed_txt}); "
            f"they are tied together by {'; '.join(described)}. Free or change one of these counts.")
