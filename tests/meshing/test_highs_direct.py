"""meshing._highs.milp gives scipy.optimize.milp's answers: on every problem
the interval assignment poses for the paper's faces and generated ones
(fixed counts and infeasible requests among them), the same status, the
same solution bit for bit and the same objective."""

import warnings

import numpy as np
import pytest
from scipy.optimize import Bounds, LinearConstraint
from scipy.optimize import milp as scipy_milp

import medial_cad
from medial_cad.meshing import MeshingError, _highs
from medial_cad.meshing import intervals as intervals_module

from .conftest import FACES, decomposed, meshable

pytestmark = pytest.mark.skipif(_highs._binding() is None, reason="scipy without the HiGHS binding milp uses")


_DIRECT = _highs.milp


def _problems(monkeypatch, run):
    """The (args, kwargs) of every milp call the interval assignment makes in ``run()``."""
    seen = []

    def recording(*args, **kwargs):
        seen.append((args, kwargs))
        return _DIRECT(*args, **kwargs)

    monkeypatch.setattr(_highs, "milp", recording)
    monkeypatch.setattr(intervals_module, "_SEPARABLE", False)  # (separable problems are solved without HiGHS,
    monkeypatch.setattr(intervals_module, "_GROUPED", False)  # and so are those with a few small groups)
    try:
        run()
    except MeshingError:
        pass
    monkeypatch.setattr(_highs, "milp", _DIRECT)
    monkeypatch.setattr(intervals_module, "_SEPARABLE", True)
    monkeypatch.setattr(intervals_module, "_GROUPED", True)
    return seen


def _same(args, kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # the option milp passes to HiGHS verbatim
        want = scipy_milp(*args, **kwargs)
    got = _DIRECT(*args, **kwargs)
    assert got.status == want.status
    if want.x is None:
        assert got.x is None
    else:
        assert got.x.tobytes() == want.x.tobytes() and got.fun == want.fun
    return want.status


def _mesh(name, **kwargs):
    _, dec = decomposed(name)
    return lambda: medial_cad.mesh(dec, **kwargs)


@pytest.mark.parametrize("name", sorted(FACES))
def test_the_paper_faces_problems_are_milps(monkeypatch, name):
    problems = _problems(monkeypatch, _mesh(name))
    assert len(problems) >= 1  # the boxed MILP (and, where its box fails, the LP relaxation and more)
    for args, kwargs in problems:
        _same(args, kwargs)


def test_fixed_and_infeasible_counts_are_milps(monkeypatch):
    problems = _problems(monkeypatch, _mesh("rectangle", counts={0: 17, 1: 3}))
    problems += _problems(monkeypatch, _mesh("rectangle", counts={0: 17, 2: 9}))  # opposite sides differ
    problems += _problems(monkeypatch, _mesh("l_shape", counts={0: 5, 3: 40}))
    statuses = {_same(args, kwargs) for args, kwargs in problems}
    assert {0, 2} <= statuses  # solved ones and infeasible ones


def test_generated_faces_problems_are_milps(monkeypatch):
    from benchmarks.robustness import make_face

    problems = []
    for i in range(0, 96, 3):
        dec = meshable(make_face(i)[1])
        if dec is None:
            continue
        problems += _problems(monkeypatch, lambda d=dec: medial_cad.mesh(d))
    assert len(problems) >= 20
    for args, kwargs in problems:
        _same(args, kwargs)


def test_small_problems_of_each_kind():
    a = LinearConstraint(np.array([[1.0, 1.0, 0.0], [0.0, 1.0, -1.0]]), [2.0, 0.0], [np.inf, 0.0])
    statuses = set()
    for integrality in (None, np.array([1, 1, 0]), np.array([1, 1, 1])):
        for c in (np.array([1.0, 2.0, 0.5]), np.array([-1.0, 0.0, 0.0])):  # the second unbounded
            statuses.add(_same((c,), {"integrality": integrality, "bounds": Bounds(0.0, np.inf), "constraints": a}))
            statuses.add(_same((c,), {"integrality": integrality, "bounds": Bounds(0.0, 0.5), "constraints": a}))
            statuses.add(_same((c,), {"integrality": integrality, "bounds": Bounds(0.0, 5.0), "constraints": a,
                                      "options": dict(intervals_module._highs_options())}))
    assert {0, 2} <= statuses


def test_without_the_binding_it_is_scipys_milp(monkeypatch):
    monkeypatch.setattr(_highs, "_binding", lambda: None)
    _, dec = decomposed("disc")
    with_scipy = medial_cad.mesh(dec)
    monkeypatch.undo()
    direct = medial_cad.mesh(dec)
    assert with_scipy.points.tobytes() == direct.points.tobytes()
    assert np.array_equal(with_scipy.intervals.edges, direct.intervals.edges)


def test_a_binding_that_fails_in_a_call_gives_way_to_scipys_milp(monkeypatch):
    def broken(*args):
        raise AttributeError("HighsLp has no attribute 'num_col_'")

    monkeypatch.setattr(_highs, "_direct", broken)
    monkeypatch.setattr(_highs, "_BROKEN", [])
    a = LinearConstraint(np.array([[1.0, 1.0]]), [2.5], [np.inf])
    got = _highs.milp(np.array([1.0, 2.0]), integrality=np.array([1, 1]), bounds=Bounds(0.0, 9.0), constraints=a)
    assert got.status == 0 and got.x.tolist() == [3.0, 0.0]
    assert _highs._BROKEN and _highs._binding() is None  # and scipy's from then on
    monkeypatch.undo()
    _highs._binding.cache_clear()
    assert _highs._binding() is not None


def test_the_reused_solver_answers_as_a_new_one(monkeypatch):
    """Each thread keeps one HiGHS solver and clears it between problems: a
    problem solved after others gives what a new solver gives it, bit for
    bit, whatever came before (an LP, a MILP, an infeasible one)."""
    problems = _problems(monkeypatch, _mesh("annulus")) + _problems(monkeypatch, _mesh("plate_with_holes"))
    problems += _problems(monkeypatch, _mesh("rectangle", counts={0: 17, 2: 9}))  # infeasible ones

    def solve(args, kwargs):
        r = _DIRECT(*args, **kwargs)
        return r.status, None if r.x is None else r.x.tobytes(), r.fun

    reused = [solve(args, kwargs) for args, kwargs in problems]
    again = [solve(args, kwargs) for args, kwargs in reversed(problems)][::-1]
    fresh = []
    for args, kwargs in problems:
        monkeypatch.setattr(_highs._LOCAL, "highs", None)  # a new solver for each problem
        fresh.append(solve(args, kwargs))
    assert reused == again == fresh
    assert {s for s, _, _ in fresh} == {0, 2}


def test_an_option_value_that_cannot_be_hashed_is_passed_on(monkeypatch):
    monkeypatch.setattr(_highs, "_BROKEN", [])
    a = LinearConstraint(np.array([[1.0, 1.0]]), [2.5], [np.inf])
    args = (np.array([1.0, 2.0]),)
    kwargs = {"integrality": np.array([1, 1]), "bounds": Bounds(0.0, 9.0), "constraints": a}
    got = _highs.milp(*args, **kwargs, options={"log_file": bytearray(b"")})  # a str option's value, as bytes
    assert got.status == 0 and got.x.tolist() == [3.0, 0.0]
    assert not _highs._BROKEN  # the binding still in use
    kwargs["options"] = {"mip_rel_gap": 0.0}  # hashable: one options object, made once
    assert _highs.milp(*args, **kwargs).x.tolist() == [3.0, 0.0]
    assert _highs.milp(*args, **kwargs).x.tolist() == [3.0, 0.0]
    assert _highs._options.cache_info().hits >= 1
