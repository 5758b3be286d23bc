"""Stage 3's flow switches inside slivers, on the exact medial axis.

:func:`sliver_switches` finds, for every sliver (the region between two
consecutive points of a medial edge) that holds a singularity, where the
optimum flow switches (see :mod:`.singularities` for the flux balance that
picks the slivers and :func:`_sliver_switches` for what a switch is).

Each evaluation projects a point onto the exact medial axis (Newton on the
two touching points, each a closest-point search on the exact curves). Done
one point at a time that cost hundreds of tiny numpy calls per evaluation;
here the search of each sliver is written as a generator that yields the
fractions it wants evaluated next, and :func:`_run` evaluates the requests
of all slivers at once (:func:`medial_points`, vectorised over points), so a
face costs a few batched rounds instead of one projection per evaluation.
The crossing search (:func:`_crossing`) asks several fractions per round:
an interpolation estimate with probes round it at geometric offsets, and a
uniform grid, which brackets a smooth crossing to rounding in about four
rounds and a step of D by a factor of nine a round.
"""

from __future__ import annotations

import math

import numpy as np

from .crossfield import QUARTER, CrossAngles
from .fastnum import row_norms

__all__ = ["sliver_switches", "medial_points", "medial_point", "contact_key"]

#: |D − target| below which a probe is the crossing (radians)
_EXACT = 1e-14
#: a crossing is bracketed to this share of the sliver's tolerance
_FINE = 1.0 / 16.0
#: relative offsets of the probes round an interpolation estimate
_OFFSETS = (1.0, 1e-2, 1e-4, 1e-6)
_MAX_ROUNDS = 80


def contact_key(b, corner, curve) -> np.ndarray:
    """−1 − the corner for touching points on a concave corner, else the
    curve (a convex corner is touched only at a flare's end, r = 0)."""
    concave = corner >= 0
    if concave.any():
        concave[concave] = ~b.corners.convex[corner[concave]]
    return np.where(concave, -1 - corner, curve)


# -- the exact medial axis, many points at once ------------------------------

def _closest_among(b, points, hints):
    """For each of the m ``points``, the closest boundary point over its h
    hints (``hints``: curves (m, h), params (m, h)), the first hint winning
    ties: (foot (m, 2), curve (m,), param (m,), distance (m,))."""
    curves, params = hints
    m, h = curves.shape
    rep = np.repeat(points, h, axis=0)
    foot, crv, par = b.closest_near(rep, curves.ravel(), params.ravel(), across_concave=True)
    dist = row_norms(foot - rep).reshape(m, h)
    rows = np.arange(m) * h + np.argmin(dist, axis=1)
    return foot[rows], crv[rows], par[rows], dist.ravel()[rows]


def _both_sides(b, points, hints_l, hints_r):
    """:func:`_closest_among` on the left and on the right hints in one query."""
    m = len(points)
    curves = np.concatenate([hints_l[0], hints_r[0]])
    params = np.concatenate([hints_l[1], hints_r[1]])
    foot, crv, par, dist = _closest_among(b, np.concatenate([points, points]), (curves, params))
    return (foot[:m], crv[:m], par[:m], dist[:m]), (foot[m:], crv[m:], par[m:], dist[m:])


def medial_points(b, cross: CrossAngles, guesses, hints_l, hints_r):
    """Newton onto the exact medial axis from each of the m ``guesses``
    (each stops on its own, as the one-point iteration did), the touching
    points searched from the hints (curves (m, h), params (m, h) per side).

    Returns (points (m, 2), ψ_l − ψ_r unwrapped (m,), left, right), each
    side (s, loop, corner or −1, curve) of (m,) arrays."""
    hints_l = tuple(np.atleast_2d(np.asarray(h)) for h in hints_l)
    hints_r = tuple(np.atleast_2d(np.asarray(h)) for h in hints_r)
    c = _onto_axis(b, guesses, hints_l, hints_r)
    (_, cl, tl, _), (_, cr, tr, _) = _both_sides(b, c, hints_l, hints_r)
    corner_l, corner_r = b.corner_at(cl, tl), b.corner_at(cr, tr)
    psi_l, s_l = cross.at(cl, tl, corner_l)
    psi_r, s_r = cross.at(cr, tr, corner_r)
    return (c, psi_l - psi_r, (s_l, b.curve_loop[cl], corner_l, cl), (s_r, b.curve_loop[cr], corner_r, cr))


def _onto_axis(b, guesses, hints_l, hints_r) -> np.ndarray:
    """The Newton iteration of :func:`medial_points` (hints as 2-D arrays):
    the points (m, 2) on the exact medial axis."""
    c = np.array(guesses, dtype=float).reshape(-1, 2)
    active = np.arange(len(c))
    small = 1e-13 * b.diagonal
    for _ in range(20):
        if not len(active):
            break
        sub_l = (hints_l[0][active], hints_l[1][active])
        sub_r = (hints_r[0][active], hints_r[1][active])
        (fl, _, _, dl), (fr, _, _, dr) = _both_sides(b, c[active], sub_l, sub_r)
        ul = (fl - c[active]) / np.maximum(dl, 1e-300)[:, None]
        ur = (fr - c[active]) / np.maximum(dr, 1e-300)[:, None]
        diff = ul - ur
        nn = np.einsum("ij,ij->i", diff, diff)
        moving = nn >= 1e-12
        step = ((dl - dr) / np.where(moving, nn, 1.0))[:, None] * diff
        c[active[moving]] += step[moving]
        going = moving & (row_norms(step) >= small)
        active = active[going]
    return c


def medial_point(b, guess, hint_l, hint_r) -> np.ndarray:
    """One point of :func:`medial_points`, without the cross field's angles
    at its touching points: the point (2,) alone."""
    return _onto_axis(b, [guess], (np.asarray(hint_l[0])[None], np.asarray(hint_l[1])[None]),
                      (np.asarray(hint_r[0])[None], np.asarray(hint_r[1])[None]))[0]


# -- D along one sliver --------------------------------------------------------

class _SliverD:
    """D = Ψ(L) − Ψ(R) at fractions of sliver i of an edge, on the exact
    axis: the evaluations come back as (medial point, D, which concave
    corner or curve each touching point is on, :func:`contact_key`).

    D is kept on one branch: relative to the touching points at x = 0 (the
    first fraction evaluated), a touching point that got to x across its
    loop's start (the same rule as :meth:`CrossAngles.along` for the
    sliver's flux) has the loop's total turn taken off (left) or added
    (right). Without that the two ends of a sliver could be a loop's total
    turn apart, the crossing was missed and the switch went to the sliver's
    middle, in one numbering of the loops and not in another. (The
    evaluations of all slivers are made together, in :func:`_run`; this
    holds a sliver's ends, hints and ``ref``, the arclengths (left, right)
    of its touching points at x = 0 once evaluated.)"""

    def __init__(self, e, i):
        self.p0, self.p1 = e.points[i], e.points[i + 1]
        self.hint_l = (e.left.curve[i:i + 2], e.left.param[i:i + 2])
        self.hint_r = (e.right.curve[i:i + 2], e.right.param[i:i + 2])
        self.ref = None


def _run(b, cross, jobs) -> list:
    """Drive the generators ``jobs`` ((sliver D, generator) pairs; each
    generator yields lists of fractions and is sent their evaluations) to
    their ends, evaluating every round's requests together; their return
    values in order."""
    out = [None] * len(jobs)
    asked = {}
    for j, (_, gen) in enumerate(jobs):
        _advance(out, asked, j, gen, None)
    if not asked:
        return out
    slivers = [d for d, _ in jobs]
    ends = np.array([d.p0 for d in slivers]), np.array([d.p1 for d in slivers])
    hints = [np.array([d.hint_l[0] for d in slivers]), np.array([d.hint_l[1] for d in slivers]),
             np.array([d.hint_r[0] for d in slivers]), np.array([d.hint_r[1] for d in slivers])]
    tol_s = 1e-9 * max(b.loop_lengths.max(), 1e-300)
    total = cross.loop_total
    while asked:
        order = list(asked)
        counts = [len(asked[j]) for j in order]
        rows = np.repeat(np.array(order, dtype=np.int64), counts)
        x = np.array([v for j in order for v in asked[j]], dtype=float)[:, None]
        guesses = (1 - x) * ends[0][rows] + x * ends[1][rows]
        hl, pl, hr, pr = (h[rows] for h in hints)
        points, diff, left, right = medial_points(b, cross, guesses, (hl, pl), (hr, pr))
        (s_l, loop_l, c_l, cv_l), (s_r, loop_r, c_r, cv_r) = left, right
        start = 0
        for j, n in zip(order, counts):
            if n and slivers[j].ref is None:
                slivers[j].ref = (s_l[start], s_r[start])
            start += n
        s_l0 = np.repeat(np.array([slivers[j].ref[0] for j in order]), counts)
        s_r0 = np.repeat(np.array([slivers[j].ref[1] for j in order]), counts)
        d = (diff - np.where(s_l0 - s_l < -tol_s, total[loop_l], 0.0)
             - np.where(s_r - s_r0 < -tol_s, total[loop_r], 0.0)).tolist()
        keys = list(zip(contact_key(b, c_l, cv_l).tolist(), contact_key(b, c_r, cv_r).tolist()))
        start = 0
        for j, n in zip(order, counts):
            vals = [(points[q], d[q], keys[q]) for q in range(start, start + n)]
            start += n
            _advance(out, asked, j, jobs[j][1], vals)
    return out


def _advance(out, asked, j, gen, vals):
    try:
        asked[j] = list(next(gen) if vals is None else gen.send(vals))
    except StopIteration as stop:
        asked.pop(j, None)
        out[j] = stop.value


def sliver_switches(axis, cross, requests) -> list:
    """The flow switches, a list of (point, type) for each request (e, i, k,
    steps): the sliver between points i and i + 1 of medial edge e, whose
    flux is k, ``steps`` whether a touching point reaches or leaves a
    concave corner in it (see :func:`_sliver_switches`)."""
    b = axis.boundary
    jobs = []
    for e, i, k, steps in requests:
        jobs.append((_SliverD(e, i), _sliver_switches(b, cross, e, i, k, steps)))
    return _run(b, cross, jobs)


def _sliver_switches(b, cross, e, i: int, k: int, steps: bool):
    """(generator, see :func:`_run`) The flow switches, (point, type), in
    the sliver between edge points i and i + 1, whose flux is ``k``, on the
    exact axis.

    ρ is the difference of the cross angles at the two touching points
    wrapped to [−π/4, π/4); unwrapped, that difference D varies continuously
    along the edge where both touching points slide along curves, steps
    where one of them reaches or leaves a concave corner (whose cross is
    fixed), and
    ρ jumps where D crosses π/4 + jπ/2: the sliver's flux is the number of
    such crossings, ⌊(D₁ + π/4)/(π/2)⌋ − ⌊(D₀ + π/4)/(π/2)⌋. A crossing is
    found by :func:`_crossing`; where D crosses no such value inside the
    sliver (a flare's last sliver, whose flux is the corner's), the sliver's
    middle.

    Where a touching point reaches or leaves a concave corner in the sliver
    (``steps``), D is smooth on each side of the step and the parts may
    cross in opposite directions: a −1 and a +1 that cancel in the sliver's
    flux. Whether such a pair was seen depended on whether an edge point
    fell between its two crossings, i.e. on the samples, which depend on
    where the loops start. So the sliver is cut at its steps
    (:func:`_steps`) and every part, the steps included, gets its own
    crossings.

    Ψ is unwrapped along each loop from the loop's first sample, so Ψ of a
    touching point jumps by the loop's total turn where it passes that
    sample: D is taken on one branch, see :class:`_SliverD`."""
    p0, p1 = e.points[i], e.points[i + 1]
    length = float(np.linalg.norm(p1 - p0))
    if length <= 1e-12 * b.diagonal:
        return [(p0.copy(), k)] if k else []
    tol = 1e-9 * b.diagonal / length
    (q0, d0, s0), (q1, d1, s1) = yield [0.0, 1.0]
    # at a flare's end both radii run into the corner and D there is the
    # corner's own cross, on no branch of D along the edge: no crossing
    collapsed = any(np.linalg.norm(e.left.points[j] - e.right.points[j]) <= 1e-9 * b.diagonal for j in (i, i + 1))
    if steps and not collapsed and s0 != s1 and _may_turn_back(cross, e, i, d0, d1):
        brackets = yield from _steps((0.0, (q0, d0, s0)), (1.0, (q1, d1, s1)), 1e-2)
        ends = [(0.0, (q0, d0))] + [(x, v[:2]) for bracket in brackets for x, v in bracket] + [(1.0, (q1, d1))]
        cuts, values = [x for x, _ in ends], [v for _, v in ends]
        parts = [(cuts[j], cuts[j + 1], values[j], values[j + 1]) for j in range(len(cuts) - 1)]
        counts = [_crossings(va[1], vc[1]) for _, _, va, vc in parts]
        if sum(counts) == k:
            out = []
            for (a, c, va, vc), n in zip(parts, counts):
                if n:
                    point = yield from _switch_in(a, c, va, vc, tol)
                    out.append(((yield [0.5 * (a + c)])[0][0] if point is None else point, n))
            return out
    if not k:
        return []
    point = None if collapsed else (yield from _switch_in(0.0, 1.0, (q0, d0), (q1, d1), tol))
    if point is None:
        # no crossing inside the sliver (its flux comes from the boundary
        # turning, as in a flare's last sliver where both radii run into the
        # corner): the switch has no one place, so take the sliver's middle on
        # the exact axis, the same whichever way the loop is numbered
        point = (yield [0.5])[0][0]
    return [(point, k)]


def _crossings(d0, d1) -> int:
    """Signed number of values π/4 + jπ/2 D passes from d0 to d1: the flux."""
    return int(np.floor((d1 + QUARTER / 2) / QUARTER) - np.floor((d0 + QUARTER / 2) / QUARTER))


def _may_turn_back(cross, e, i, d0, d1) -> bool:
    """Whether D can cross a value π/4 + jπ/2 inside the sliver that it
    does not cross from end to end: only within half the corner jumps of
    the concave corners touched at its ends (each step of D is half a
    corner's jump; the smooth parts of a sliver are monotone)."""
    corners = {int(c) for side in (e.left.corner, e.right.corner) for c in side[i:i + 2] if c >= 0}
    reach = 0.5 * sum(abs(float(cross.corner_jump[c])) for c in corners) + 1e-9
    lo, hi = min(d0, d1), max(d0, d1)
    first = math.floor((lo - reach - QUARTER / 2) / QUARTER)
    for j in range(first, first + 64):
        t = QUARTER / 2 + j * QUARTER
        if t >= hi + reach:
            return False
        if t < lo or t > hi:
            if lo - reach < t < hi + reach:
                return True
    return False


def _steps(lo, hi, tol):
    """(generator) Brackets ((x, value), (x', value')) no wider than ``tol``
    round the places between ``lo`` and ``hi`` ((x, evaluation) each) where
    the touching points change between corners and curves (where D may
    step), by bisection on which corner or curve each touches: every
    bracket of one depth halved in one round; in order along x."""
    todo, found = [(lo, hi)], []
    while todo:
        wide = []
        for a, c in todo:
            if a[1][2] == c[1][2]:
                continue
            if c[0] - a[0] <= tol:
                found.append((a, c))
            else:
                wide.append((a, c))
        if not wide:
            break
        mids = [0.5 * (a[0] + c[0]) for a, c in wide]
        vals = yield mids
        todo = [half for (a, c), m, v in zip(wide, mids, vals) for half in ((a, (m, v)), ((m, v), c))]
    return sorted(found, key=lambda bracket: bracket[0][0])


def _switch_in(a, c, va, vc, tol):
    """(generator) The crossing of D between fractions a and c (``va``,
    ``vc``: (point, D) there), or None if D crosses no π/4 + jπ/2 there, or
    more than one."""
    da, dc = va[1], vc[1]
    j = np.floor((max(da, dc) - QUARTER / 2) / QUARTER)
    target = QUARTER / 2 + j * QUARTER
    if min(da, dc) <= target <= max(da, dc) and abs(dc - da) < QUARTER:
        return (yield from _crossing(target, (a, da - target, va[0]), (c, dc - target, vc[0]), tol))
    return None


def _crossing(target, lo, hi, tol):
    """(generator) Where D crosses ``target`` in x ∈ [lo, hi] (``lo``, ``hi``:
    (x, D − target, point), on either side of 0): an evaluated point with
    |D − target| < 1e-14, or the nearer to it of the two ends of a bracket
    narrower than ``tol`` / 16. D is smooth where both touching points
    slide along curves and steps where one of them leaves or reaches a
    concave corner; each round asks (:func:`_probes`) for an interpolation
    estimate of the crossing with probes round it, which close in on a
    smooth crossing, and a uniform grid over the bracket, which brackets a
    step, the bracket becoming the first sign change from ``lo``."""
    if lo[1] == 0.0:
        return lo[2]
    if hi[1] == 0.0:
        # the sign test below takes 0 for negative, so with lo negative no
        # bracket would ever shrink towards hi: every round to _MAX_ROUNDS
        return hi[2]
    samples = [lo, hi]
    hit = True
    for _ in range(_MAX_ROUNDS):
        if hi[0] - lo[0] < _FINE * tol:
            break
        xs, estimate = _probes(samples, lo, hi, 2 if hit else 8, tol)
        vals = yield xs
        new = [(x, v[1] - target, v[0]) for x, v in zip(xs, vals)]
        exact = [s for s in new if abs(s[1]) < _EXACT]
        if exact:
            return min(exact, key=lambda s: abs(s[1]))[2]
        samples = sorted(samples + new, key=lambda s: s[0])
        inside = [s for s in samples if lo[0] <= s[0] <= hi[0]]
        positive = lo[1] > 0
        for a, c in zip(inside[:-1], inside[1:]):
            if (c[1] > 0) != positive:
                lo, hi = a, c
                break
        hit = lo[0] <= estimate <= hi[0]
    return (lo if abs(lo[1]) <= abs(hi[1]) else hi)[2]


def _probes(samples, lo, hi, grid, tol):
    """Fractions to evaluate inside the bracket (lo, hi): the crossing
    estimated by inverse interpolation through the samples at and next to
    the bracket (regula falsi where they are not monotone), probes at
    geometric offsets either side of it, and ``grid`` evenly spaced ones
    (in plain floats: numpy's elementwise arithmetic on these few values,
    and its unique's sorted distinct values)."""
    a, c = lo[0], hi[0]
    secant = a - lo[1] * (c - a) / (hi[1] - lo[1])
    near = [s for s in samples if s[0] < a][-1:] + [lo, hi] + [s for s in samples if s[0] > c][:1]
    fs = [float(s[1]) for s in near]
    steps = [f1 - f0 for f0, f1 in zip(fs[:-1], fs[1:])]
    estimate, spread = secant, 0.25 * (c - a)
    if len(near) > 2 and (all(d > 0 for d in steps) or all(d < 0 for d in steps)):
        guess = _inverse_interpolation(fs, [float(s[0]) for s in near])
        if a < guess < c:
            estimate, spread = guess, max(abs(guess - secant), 1e-3 * _FINE * tol)
    if not a < estimate < c:
        estimate = 0.5 * (a + c)
    estimate, spread = float(estimate), float(spread)
    offsets = [spread * o for o in _OFFSETS]
    xs = ([estimate] + [estimate - o for o in offsets] + [estimate + o for o in offsets]
          + [a + (c - a) * k / (grid + 1) for k in range(1, grid + 1)])
    return sorted({x for x in xs if a < x < c}), estimate


def _inverse_interpolation(fs, xs) -> float:
    """x at f = 0 of the polynomial x(f) through the points (fs, xs) (Neville)."""
    p = list(xs)
    n = len(fs)
    for level in range(1, n):
        for j in range(n - level):
            p[j] = (fs[j + level] * p[j] - fs[j] * p[j + 1]) / (fs[j + level] - fs[j])
    return p[0]
