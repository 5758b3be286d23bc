"""The interval assignment's classes of unknowns tied equal (_tied_classes):
its first box comes from _tied_estimate, a lower bound on the optimum made
without the LP relaxation: it is one (checked against the unboxed MILP's
optimum and against a plain computation of its definition), and the
assignment it leads to is the optimum the LP's boxes and the unboxed
problem give, where its guess holds and where it does not. Where every rule
is such a tie, _separable_optimum solves the problem without HiGHS: HiGHS's
optimum, and a feasible one."""

import numpy as np
import pytest

import medial_cad
from medial_cad.meshing import _highs, intervals, tied_classes

from .conftest import FACES, decomposed, meshable


def _spy(monkeypatch):
    """Record each _solve_bounded call's arguments and result."""
    seen = []
    solve = intervals._solve_bounded

    def spying(*args):
        result = solve(*args)
        seen.append((args, result))
        return result

    monkeypatch.setattr(intervals, "_solve_bounded", spying)
    return seen


def _plain_estimate(rows, lo, hi, n_int, unknown, goals, scale, lower):
    """The definition, class by class and integer by integer."""
    classes = {c: {c} for c in range(n_int)}
    for r, l, h in zip(rows, lo, hi):
        if l == h == 0 and len(r) == 2 and sorted(r.values()) == [-1.0, 1.0] and max(r) < n_int:
            a, b = r
            merged = classes[a] | classes[b]
            for c in merged:
                classes[c] = merged
    worst, total = 0.0, 0.0
    for members in {frozenset(m) for m in classes.values()}:
        js = [j for j, c in enumerate(unknown) if c in members]
        least = max(lower[c] for c in members)
        ks = range(int(least), int(max(goals[js].max(), least)) + 3)
        devs = [[abs(k - goals[j]) / scale[j] for j in js] for k in ks]
        worst = max(worst, min(max(d) for d in devs))
        total += min(sum(d) for d in devs)
    return worst + total / len(goals)


def _estimate(*args):
    """_tied_estimate of the problem (rows, lo, hi, n_int, unknown, goals, scale, lower)."""
    return intervals._tied_estimate(intervals._tied_classes(*args), len(args[5]))


def _class_args(monkeypatch, run):
    """The arguments of every _tied_classes call in ``run()``."""
    got = []
    real = intervals._tied_classes
    monkeypatch.setattr(intervals, "_tied_classes", lambda *a: got.append(a) or real(*a))
    run()
    monkeypatch.setattr(intervals, "_tied_classes", real)
    return got


@pytest.mark.parametrize("name", sorted(FACES))
def test_the_estimate_is_its_definition_and_a_lower_bound(monkeypatch, name):
    _, dec = decomposed(name)
    monkeypatch.setattr(intervals, "_SEPARABLE", False)  # HiGHS on every face, separable or not
    monkeypatch.setattr(intervals, "_GROUPED", False)
    seen = _spy(monkeypatch)
    (args,) = _class_args(monkeypatch, lambda: medial_cad.mesh(dec))
    estimate = _estimate(*args)
    assert estimate == pytest.approx(_plain_estimate(*args), rel=1e-12, abs=1e-15)
    (call, result), = seen
    assert estimate == call[-1] and estimate <= result.fun * (1 + 1e-9)
    # the optimum of the whole problem, unboxed, is no lower
    fixed, problem, solve, cost, bounds = call[:5]
    assert estimate <= solve(fixed, bounds, problem(fixed)).fun * (1 + 1e-9)


@pytest.mark.parametrize("name", ["annulus", "pinched_rectangle", "regular_6_gon", "plate_with_holes", "ellipse"])
def test_the_estimates_box_gives_the_lp_boxes_optimum(monkeypatch, name):
    """The same optimum (to HiGHS's relative gap, 1e-4) with the estimate's
    box as with the LP's boxes alone, and one HiGHS solve, not two."""
    _, dec = decomposed(name)
    found = {}
    for use in (True, False):
        monkeypatch.setattr(intervals, "_SEPARABLE", False)
        monkeypatch.setattr(intervals, "_GROUPED", False)
        seen = _spy(monkeypatch)
        if not use:
            monkeypatch.setattr(intervals, "_tied_estimate", lambda *a: None)
        calls = []
        real = _highs.milp
        monkeypatch.setattr(_highs, "milp", lambda *a, calls=calls, real=real, **k: calls.append(1) or real(*a, **k))
        mesh = medial_cad.mesh(dec)
        monkeypatch.undo()
        found[use] = (seen[-1][1].fun, len(calls), mesh.intervals.max_deviation)
    (fun, n, dev), (lp_fun, lp_n, lp_dev) = found[True], found[False]
    assert fun == pytest.approx(lp_fun, rel=2e-4) and dev == pytest.approx(lp_dev, rel=2e-4, abs=1e-9)
    assert (n, lp_n) == (1, 2)


def test_where_the_estimates_guess_fails_the_lp_boxes_follow(monkeypatch):
    """Generated faces 40, 41 and 157: rules that sum several edges put the
    optimum far above the estimate; its box's optimum is refused and the
    LP's boxes give the optimum, the one the unboxed problem has. (Face
    157's optimum is within 0.2 % of the guess: on some machines its
    rounding puts it inside, and the guess holds there.)"""
    from benchmarks.robustness import make_face

    refused = 0
    for index in (40, 41, 157):
        dec = meshable(make_face(index)[1])
        assert dec is not None
        monkeypatch.setattr(intervals, "_GROUPED", False)  # (a group small enough is solved without HiGHS)
        seen = _spy(monkeypatch)
        medial_cad.mesh(dec)
        monkeypatch.undo()
        (call, result), = seen
        if result.fun <= 3 * call[-1] + 1:
            assert index == 157  # the first guess held
            continue
        refused += 1
        fixed, problem, solve, cost, bounds = call[:5]
        unboxed = solve(fixed, bounds, problem(fixed))
        assert result.fun == pytest.approx(unboxed.fun, rel=2e-4)
        n_int = call[8]
        assert np.all(np.abs(result.x[:n_int] - np.rint(result.x[:n_int])) < 1e-6)
    assert refused >= 2


def test_a_class_of_widely_spread_goals_is_bounded_not_enumerated(monkeypatch):
    """Unknowns 0 = 1 = 2 (goals 3, 20 and 9000: more integers between them
    than are tried one by one) and 3 alone (goal 7.5): still a lower bound
    on the definition's value, from the class's extreme goals."""
    rows = [{0: 1.0, 1: -1.0}, {1: 1.0, 2: -1.0}]
    goals = np.array([3.0, 20.0, 9000.0, 7.5])
    scale = np.maximum(goals, 1.0)
    args = ([dict(r) for r in rows], [0.0, 0.0], [0.0, 0.0], 4, np.arange(4), goals, scale, np.ones(4))
    estimate = _estimate(*args)
    plain = _plain_estimate(*args)
    assert 0.0 < estimate <= plain
    # the class's worst deviation over real k between 3 and 9000, with the largest scale 9000
    assert estimate == pytest.approx((9000 - 3) / (2 * 9000) + ((9000 - 3) / 9000 + 0.5 / 7.5) / 4)
    # every rule a tie, but a class too wide to tabulate: HiGHS's problem
    assert intervals._separable_optimum(intervals._tied_classes(*args), np.arange(4), goals, scale, 4, 9) is None
    monkeypatch.setattr(tied_classes, "_ENUMERATED", 10_000)  # tried one by one: the definition itself
    assert _estimate(*args) == pytest.approx(plain)
    # tabulated now, but 9 000 thresholds × 2 classes × 9 000 k are too many: HiGHS's still
    assert intervals._separable_optimum(intervals._tied_classes(*args), np.arange(4), goals, scale, 4, 9) is None


def _check_separable(args, result, n_var):
    """The separable optimum's x: integers on the unknowns, at least their
    lower bounds, every tie kept, its deviations and objective its own."""
    rows, lo, hi, n_int, unknown, goals, scale, lower = args
    x = result.x
    assert x.shape == (n_var,) and np.array_equal(x[:n_int], np.rint(x[:n_int])) and np.all(x[:n_int] >= lower)
    for r in rows:
        assert sum(v * x[c] for c, v in r.items()) == 0
    d = np.abs(x[unknown] - goals) / scale
    assert np.array_equal(x[n_int:n_int + len(goals)], d) and x[-1] == d.max()
    assert result.fun == pytest.approx(d.max() + d.mean(), rel=1e-12)


def _mesh_or_none(dec):
    """The mesh, or None where meshing refuses the decomposition (after its assignment)."""
    from medial_cad.meshing import MeshingError

    try:
        return medial_cad.mesh(dec)
    except MeshingError:
        return None


def _both_ways(monkeypatch, run):
    """(the separable optimum and its problem's arguments, HiGHS's optimum)
    of the one assignment ``run()`` makes; None where it is not separable."""
    got = []
    real = intervals._separable_optimum
    monkeypatch.setattr(intervals, "_separable_optimum", lambda *a: got.append(a) or real(*a))
    args = _class_args(monkeypatch, run)
    monkeypatch.undo()
    exact = real(*got[0]) if got else None
    if exact is None:
        return None
    monkeypatch.setattr(intervals, "_SEPARABLE", False)
    monkeypatch.setattr(intervals, "_GROUPED", False)
    seen = _spy(monkeypatch)
    run()
    monkeypatch.undo()
    (_, highs), = seen
    return exact, args[0], got[0][-1], highs


def test_the_separable_paper_faces_get_highs_optimum(monkeypatch):
    """The rectangle, the hexagon and the triangle: every rule ties two
    unknowns; the optimum without HiGHS is HiGHS's, the same counts."""
    separable = []
    for name in sorted(FACES):
        _, dec = decomposed(name)
        both = _both_ways(monkeypatch, lambda dec=dec: medial_cad.mesh(dec))
        if both is None:
            continue
        exact, args, n_var, highs = both
        separable.append(name)
        _check_separable(args, exact, n_var)
        assert exact.fun <= highs.fun * (1 + 1e-12) and highs.fun <= exact.fun * (1 + 2e-4)
        n_int = args[3]
        assert np.array_equal(exact.x[:n_int], np.rint(highs.x[:n_int]))
    assert {"rectangle", "regular_6_gon", "regular_3_gon"} <= set(separable)


def test_separable_generated_faces_and_fixed_counts(monkeypatch):
    """Generated faces whose rules are all ties: HiGHS's optimum (to its gap).
    With a count fixed the problem goes to HiGHS."""
    from benchmarks.robustness import make_face

    seen = 0
    for index in range(0, 120):
        dec = meshable(make_face(index)[1])
        if dec is None:
            continue
        both = _both_ways(monkeypatch, lambda dec=dec: _mesh_or_none(dec))
        if both is None:
            continue
        exact, args, n_var, highs = both
        _check_separable(args, exact, n_var)
        assert exact.fun <= highs.fun * (1 + 1e-12) and highs.fun <= exact.fun * (1 + 2e-4)
        seen += 1
    assert seen >= 3
    _, dec = decomposed("rectangle")
    calls = []
    real = intervals._separable_optimum
    monkeypatch.setattr(intervals, "_separable_optimum", lambda *a: calls.append(1) or real(*a))
    mesh = medial_cad.mesh(dec, counts={0: 17})
    assert not calls and 17 in mesh.intervals.edges.tolist()


def test_random_separable_problems_get_highs_optimum():
    """Random ties among 3 to 12 unknowns with random goals and lower
    bounds: the table's optimum against HiGHS on the same MILP (the rows of
    assign_intervals: deviations, their chords, the max)."""
    from scipy.optimize import Bounds, LinearConstraint

    rng = np.random.default_rng(9)
    for _ in range(60):
        n = int(rng.integers(3, 13))
        rows = [{int(a): 1.0, int(b): -1.0} for a, b in (sorted(rng.choice(n, 2, replace=False))
                                                          for _ in range(rng.integers(0, n)))]
        goals = rng.uniform(0.3, 30.0, n)
        scale = np.maximum(goals, 1.0)
        lower = np.where(rng.random(n) < 0.2, rng.integers(1, 12, n), 1).astype(float)
        unknown = np.arange(n)
        n_var = 2 * n + 1
        args = (rows, [0.0] * len(rows), [0.0] * len(rows), n, unknown, goals, scale, lower)
        exact = intervals._separable_optimum(intervals._tied_classes(*args), unknown, goals, scale, n, n_var)
        _check_separable(args, exact, n_var)
        cols, vals, low = intervals._goal_rows(unknown, goals, scale, n, n_var)
        a = intervals._csr(rows, n_var, (cols, vals)).toarray()
        lo = np.concatenate([np.zeros(len(rows)), low])
        cost = np.concatenate([np.zeros(n), np.full(n, 1.0 / n), [1.0]])
        res = _highs.milp(cost, constraints=LinearConstraint(a, lo, np.concatenate([np.zeros(len(rows)),
                                                                                       np.full(len(low), np.inf)])),
                          integrality=np.concatenate([np.ones(n), np.zeros(n + 1)]),
                          bounds=Bounds(np.concatenate([lower, np.zeros(n + 1)]), np.inf),
                          options={"mip_rel_gap": 0.0})
        assert res.status == 0
        assert exact.fun == pytest.approx(res.fun, rel=1e-9, abs=1e-12)
