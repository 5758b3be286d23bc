"""The exact assignment optimum for tie classes joined by a few sum rules
(:mod:`medial_cad.meshing.tied_groups`): HiGHS's optimum where both solve,
every rule met, and HiGHS left to the problems it gives up on."""

from __future__ import annotations

import itertools
import warnings

import numpy as np
import pytest
from scipy.optimize import Bounds, LinearConstraint

import medial_cad
from medial_cad.meshing import intervals, tied_groups
from medial_cad.meshing._highs import milp

from .conftest import decomposed


def _highs_optimum(rows, lo, hi, n_int, goals, scale, lower):
    """HiGHS's optimum of the assignment's MILP built from these rules, unboxed."""
    unknown = np.arange(n_int)
    n_goals = n_int
    n_var = n_int + n_goals + 1
    cols, vals, low = intervals._goal_rows(unknown, goals, scale, n_int, n_var)
    a = intervals._csr(rows, n_var, (cols, vals))
    constraints = LinearConstraint(a.tocsc(), np.concatenate([np.array(lo, float), low]),
                                   np.concatenate([np.array(hi, float), np.full(len(low), np.inf)]))
    cost = np.zeros(n_var)
    cost[n_int:-1] = 1.0 / n_goals
    cost[-1] = 1.0
    integrality = np.zeros(n_var)
    integrality[:n_int] = 1
    bounds = Bounds(np.concatenate([lower, np.zeros(n_goals + 1)]), np.full(n_var, np.inf))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return milp(cost, constraints=constraints, integrality=integrality, bounds=bounds,
                    options=dict(intervals._highs_options()))


def _grouped(rows, lo, hi, n_int, goals, scale, lower):
    unknown = np.arange(n_int)
    tied = intervals._tied_classes(rows, lo, hi, n_int, unknown, goals, scale, lower)
    estimate = intervals._tied_estimate(tied, n_int)
    return tied_groups.grouped_optimum(rows, lo, hi, n_int, unknown, goals, scale, 2 * n_int + 1, tied, estimate)


def _meets(rows, lo, hi, x):
    return all(low - 1e-9 <= sum(v * x[c] for c, v in r.items()) <= high + 1e-9 for r, low, high in zip(rows, lo, hi))


def _random_problem(rng):
    """Unknowns in tie chains (a grid block's one-edge sides) and one or two
    rules that sum two unknowns against one or two (a side of several edges
    against its opposite, a half side against its spoke)."""
    n = int(rng.integers(5, 12))
    goals = rng.uniform(0.3, 30.0, n)
    rows = []
    order = rng.permutation(n)
    for a, b in zip(order[:-1], order[1:]):
        if rng.random() < 0.45:
            rows.append({int(a): 1.0, int(b): -1.0})
    for _ in range(int(rng.integers(1, 3))):
        pick = rng.choice(n, size=int(rng.integers(3, 5)), replace=False)
        r = {int(pick[0]): 1.0, int(pick[1]): 1.0}
        for c in pick[2:]:
            r[int(c)] = -1.0
        rows.append(r)
    lo = [0.0] * len(rows)
    return rows, lo, list(lo), n, goals, np.maximum(goals, 1.0), np.ones(n)


def test_random_problems_get_highs_optimum():
    rng = np.random.default_rng(2026)
    solved = refused = 0
    for _ in range(150):
        rows, lo, hi, n, goals, scale, lower = _random_problem(rng)
        exact = _grouped(rows, lo, hi, n, goals, scale, lower)
        highs = _highs_optimum(rows, lo, hi, n, goals, scale, lower)
        if exact is None:
            refused += 1
            continue
        solved += 1
        assert highs.status == 0
        x = exact.x[:n]
        assert np.array_equal(x, np.rint(x)) and (x >= 1).all() and _meets(rows, lo, hi, x)
        # its value is its counts' objective, and HiGHS (to its relative gap, 1e-4) finds none lower
        d = np.abs(x - goals) / scale
        assert exact.fun == pytest.approx(d.max() + d.mean(), rel=1e-12)
        assert exact.fun <= highs.fun * (1 + 1e-9)
        assert exact.fun >= highs.fun * (1 - 2e-4)
    assert solved >= 60 and refused >= 1  # (89 and 61 with this seed)


def test_a_box_that_misses_the_optimum_is_widened():
    """x0 + x1 = x2 with goals 1.5, 1.5 and 9: the classes' own best (2, 2,
    9) break the rule, so the optimum lies well above the estimate, the
    first boxes hold nothing better than their bounds, and a later one
    holds the optimum HiGHS finds."""
    rows, lo, hi = [{0: 1.0, 1: 1.0, 2: -1.0}], [0.0], [0.0]
    goals = np.array([1.5, 1.5, 9.0])
    scale = np.maximum(goals, 1.0)
    exact = _grouped(rows, lo, hi, 3, goals, scale, np.ones(3))
    highs = _highs_optimum(rows, lo, hi, 3, goals, scale, np.ones(3))
    assert exact is not None and exact.fun == pytest.approx(highs.fun, rel=2e-4)
    x = exact.x[:3]
    assert x[0] + x[1] == x[2]
    unknown = np.arange(3)
    estimate = intervals._tied_estimate(intervals._tied_classes(rows, lo, hi, 3, unknown, goals, scale, np.ones(3)), 3)
    assert exact.fun > estimate * 1.01 + 1e-3  # above the first box's bound


def test_what_it_leaves_to_highs():
    goals = np.linspace(3.0, 12.0, 8)
    scale = goals.copy()
    # a group of eight unknowns and one rule: seven free, more than _FREE allows
    wide = [{0: 1.0, 1: 1.0, 2: 1.0, 3: 1.0, 4: -1.0, 5: -1.0, 6: -1.0, 7: -1.0}]
    assert _grouped(wide, [0.0], [0.0], 8, goals, scale, np.ones(8)) is None
    # a rule that is not an equality, or sums to a count
    assert tied_groups.class_rows([{0: 1.0, 1: 1.0, 2: -1.0}], [0.0], [1.0], 8, np.arange(8)) is None
    assert tied_groups.class_rows([{0: 1.0, 1: 1.0, 2: -1.0}], [0.5], [0.5], 8, np.arange(8)) is None
    # a rule over a deviation column, not the counts
    assert tied_groups.class_rows([{0: 1.0, 9: -1.0}], [0.0], [0.0], 8, np.arange(8)) is None
    # ties alone: no group, the separable solver's problem
    assert _grouped([{0: 1.0, 1: -1.0}], [0.0], [0.0], 8, goals, scale, np.ones(8)) is None


def test_class_rows_merge_tied_unknowns():
    """x0 = x1 tie; x0 + x1 − x2 = 0 becomes 2 k0 − k2 = 0 over the classes,
    and x0 − x1 = 0 written with a third term that cancels drops out."""
    var_class = np.array([0, 0, 1, 2])
    rows = [{0: 1.0, 1: -1.0}, {0: 1.0, 1: 1.0, 2: -1.0}, {0: 1.0, 1: -1.0, 3: 0.0}]
    assert tied_groups.class_rows(rows, [0.0] * 3, [0.0] * 3, 4, var_class) == [({0: 2, 1: -1}, 0)]


@pytest.mark.parametrize("seed", range(6))
def test_enumeration_is_every_solution_in_the_box(seed):
    """Against itertools.product over the same ranges."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(3, 6))
    first = rng.integers(1, 6, n)
    last = first + rng.integers(0, 6, n)
    rws = []
    for _ in range(int(rng.integers(1, 3))):
        cs = sorted(rng.choice(n, size=3, replace=False).tolist())
        coef = rng.choice([-2, -1, 1, 2], size=3)
        rws.append(({c: int(a) for c, a in zip(cs, coef)}, int(rng.integers(-2, 3))))
    cs = sorted({c for r, _ in rws for c in r})
    got = tied_groups._enumerate(cs, rws, first, last)
    want = [v for v in itertools.product(*(range(first[c], last[c] + 1) for c in cs))
            if all(sum(a * v[cs.index(c)] for c, a in r.items()) == rhs for r, rhs in rws)]
    assert got.tolist() == sorted(list(v) for v in want)


def test_enumeration_gives_up_beyond_its_limit(monkeypatch):
    monkeypatch.setattr(tied_groups, "_LIMIT", 50)
    first, last = np.ones(3, dtype=np.int64), np.full(3, 40, dtype=np.int64)
    assert tied_groups._enumerate([0, 1, 2], [({0: 1, 1: 1, 2: -1}, 0)], first, last) is None
    monkeypatch.setattr(tied_groups, "_LIMIT", 10_000)
    assert len(tied_groups._enumerate([0, 1, 2], [({0: 1, 1: 1, 2: -1}, 0)], first, last)) == 39 * 40 // 2


def test_front_keeps_the_choices_a_threshold_can_make():
    rng = np.random.default_rng(5)
    m = rng.integers(0, 6, 40).astype(float)
    s = rng.integers(0, 6, 40).astype(float)
    keep = tied_groups._front(m, s)
    assert (np.diff(m[keep]) >= 0).all() and (np.diff(s[keep]) < 0).all()
    for t in np.unique(m):  # below every threshold the front's best is the least S there, first in order
        inside = np.nonzero(m <= t)[0]
        best = inside[np.lexsort((inside, s[inside], m[inside]))]
        best = best[s[best] == s[inside].min()][0]
        j = keep[np.searchsorted(m[keep], t, side="right") - 1]
        assert s[j] == s[best] and j == best


@pytest.mark.parametrize("name", ["plate_with_holes", "annulus", "disc", "l_shape"])
def test_the_paper_faces_it_solves_get_highs_optimum(monkeypatch, name):
    """The faces whose sum rules form small groups: solved here, with the
    optimum HiGHS finds and counts that meet every rule; the mesh holds."""
    _, dec = decomposed(name)
    got, classes = [], []
    real, real_classes = intervals.grouped_optimum, intervals._tied_classes
    monkeypatch.setattr(intervals, "grouped_optimum", lambda *a: got.append((a, real(*a))) or got[-1][1])
    monkeypatch.setattr(intervals, "_tied_classes", lambda *a: classes.append(a) or real_classes(*a))
    mesh = medial_cad.mesh(dec)
    (args, exact), = got
    assert exact is not None
    rows, lo, hi, n_int = args[:4]
    goals, scale = args[5:7]
    lower = classes[-1][7]  # the counts' lower bounds, as the tied classes took them
    x = exact.x[:n_int]
    assert _meets(rows, lo, hi, x) and (x >= lower).all()
    highs = _highs_optimum(rows, lo, hi, n_int, goals, scale, lower)
    assert exact.fun <= highs.fun * (1 + 1e-9) and exact.fun >= highs.fun * (1 - 2e-4)
    assert mesh.intervals.max_deviation == pytest.approx(float(np.max(np.abs(x - goals) / scale)), rel=1e-12)
