"""The interval assignment's first box comes from _tied_estimate, a lower
bound on the optimum made without the LP relaxation: it is one (checked
against the unboxed MILP's optimum and against a plain computation of its
definition), and the assignment it leads to is the optimum the LP's boxes
and the unboxed problem give, where its guess holds and where it does not."""

import numpy as np
import pytest

import medial_cad
from medial_cad.meshing import _highs, intervals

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


def _estimate_args(monkeypatch, run):
    got = []
    real = intervals._tied_estimate
    monkeypatch.setattr(intervals, "_tied_estimate", lambda *a: got.append(a) or real(*a))
    run()
    monkeypatch.setattr(intervals, "_tied_estimate", real)
    return got


@pytest.mark.parametrize("name", sorted(FACES))
def test_the_estimate_is_its_definition_and_a_lower_bound(monkeypatch, name):
    _, dec = decomposed(name)
    seen = _spy(monkeypatch)
    (args,) = _estimate_args(monkeypatch, lambda: medial_cad.mesh(dec))
    estimate = intervals._tied_estimate(*args)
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
    LP's boxes give the optimum, the one the unboxed problem has."""
    from benchmarks.robustness import make_face

    for index in (40, 41, 157):
        dec = meshable(make_face(index)[1])
        assert dec is not None
        seen = _spy(monkeypatch)
        medial_cad.mesh(dec)
        monkeypatch.undo()
        (call, result), = seen
        assert result.fun > 3 * call[-1] + 1  # the first guess did not hold
        fixed, problem, solve, cost, bounds = call[:5]
        unboxed = solve(fixed, bounds, problem(fixed))
        assert result.fun == pytest.approx(unboxed.fun, rel=2e-4)
        n_int = call[8]
        assert np.all(np.abs(result.x[:n_int] - np.rint(result.x[:n_int])) < 1e-6)


def test_a_class_of_widely_spread_goals_is_bounded_not_enumerated(monkeypatch):
    """Unknowns 0 = 1 = 2 (goals 3, 20 and 9000: more integers between them
    than are tried one by one) and 3 alone (goal 7.5): still a lower bound
    on the definition's value, from the class's extreme goals."""
    rows = [{0: 1.0, 1: -1.0}, {1: 1.0, 2: -1.0}]
    goals = np.array([3.0, 20.0, 9000.0, 7.5])
    scale = np.maximum(goals, 1.0)
    args = ([dict(r) for r in rows], [0.0, 0.0], [0.0, 0.0], 4, np.arange(4), goals, scale, np.ones(4))
    estimate = intervals._tied_estimate(*args)
    plain = _plain_estimate(*args)
    assert 0.0 < estimate <= plain
    # the class's worst deviation over real k between 3 and 9000, with the largest scale 9000
    assert estimate == pytest.approx((9000 - 3) / (2 * 9000) + ((9000 - 3) / 9000 + 0.5 / 7.5) / 4)
    monkeypatch.setattr(intervals, "_ENUMERATED", 10_000)  # tried one by one: the definition itself
    assert intervals._tied_estimate(*args) == pytest.approx(plain)
