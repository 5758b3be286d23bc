"""Interval assignment: fixed counts honoured, infeasible requests named."""

import numpy as np
import pytest

import medial_cad
from medial_cad.core import shapes
from medial_cad.meshing import IntervalAssignmentError, MeshingError

from .conftest import decomposed


def _count_on(mesh, boundary, curve):
    """Intervals along one boundary curve: border edges of the mesh whose
    both ends lie on it."""
    import shapely

    crv = boundary.curves[curve]
    line = shapely.LineString(crv.evaluate(np.linspace(crv.t0, crv.t1, 400)))
    pairs = np.stack([mesh.quads, np.roll(mesh.quads, -1, axis=1)], axis=-1).reshape(-1, 2)
    edges, uses = np.unique(np.sort(pairs, axis=1), axis=0, return_counts=True)
    border = edges[uses == 1]
    near = shapely.distance(line, shapely.points(mesh.points)) < 1e-9 * boundary.diagonal
    return int(np.sum(near[border[:, 0]] & near[border[:, 1]]))


def test_fixed_counts_are_honoured_and_opposite_sides_follow():
    result, dec = decomposed("rectangle")
    mesh = medial_cad.mesh(dec, counts={0: 17, 1: 3})
    assert [_count_on(mesh, result.boundary, c) for c in range(4)] == [17, 3, 17, 3]
    (sb,) = mesh.sub_blocks
    assert sb.shape == (17, 3)


def test_size_sets_the_counts():
    result, dec = decomposed("rectangle")
    mesh = medial_cad.mesh(dec, size=5.0)
    assert [_count_on(mesh, result.boundary, c) for c in range(4)] == [20, 5, 20, 5]
    assert mesh.intervals.max_deviation == 0.0


def test_shared_split_has_one_count_for_both_blocks():
    """The L's split runs from the reflex corner (40, 40) down to (40, 0).
    In the right block it is opposite curve 1 (x = 100); in the left block
    it continues curve 3 (x = 40, upwards) opposite curve 5 (x = 0). One
    count on the split for both blocks means n5 = n3 + n1."""
    result, dec = decomposed("l_shape")
    b = result.boundary
    mesh = medial_cad.mesh(dec, counts={1: 9})
    n = [_count_on(mesh, b, c) for c in range(6)]
    assert n[1] == 9
    assert n[5] == n[3] + n[1]
    assert n[0] == n[2] + n[4]


def test_opposite_sides_cannot_differ():
    _, dec = decomposed("rectangle")
    with pytest.raises(IntervalAssignmentError, match=r"curves \[0, 2\]") as err:
        medial_cad.mesh(dec, counts={0: 10, 2: 12})
    assert "opposite sides equal" in str(err.value)


def test_triangle_needs_an_even_total():
    """n_i = s_(i-1) + s_(i+1) makes n_0 + n_1 + n_2 = 2 Σ s even."""
    _, dec = decomposed("regular_3_gon")
    medial_cad.mesh(dec, counts={0: 4, 1: 4, 2: 4})
    with pytest.raises(IntervalAssignmentError, match="curve"):
        medial_cad.mesh(dec, counts={0: 4, 1: 4, 2: 5})


def test_curvature_bound_conflicts_are_named():
    _, dec = decomposed("annulus")
    with pytest.raises(IntervalAssignmentError, match=r"curve 0"):
        medial_cad.mesh(dec, counts={0: 4})


@pytest.mark.parametrize("counts, message", [({7: 3}, "does not exist"), ({0: 0}, "positive integer"),
                                             ({0: 2.5}, "positive integer")])
def test_bad_requests(counts, message):
    _, dec = decomposed("rectangle")
    with pytest.raises(IntervalAssignmentError, match=message):
        medial_cad.mesh(dec, counts=counts)


@pytest.mark.parametrize("size", [0.0, -1.0, float("nan"), float("inf")])
def test_bad_size(size):
    _, dec = decomposed("rectangle")
    with pytest.raises(MeshingError, match="size"):
        medial_cad.mesh(dec, size=size)


def test_invalid_decomposition_is_refused():
    result = medial_cad.partition(shapes.rectangle())
    dec = result.decompose()
    broken = type(dec)(dec.blocks, dec.splits, ("block 0 is made up",), dec.singularities, dec.resolved)
    with pytest.raises(MeshingError, match="made up"):
        medial_cad.mesh(broken)


def test_errors_are_medial_cad_errors():
    assert issubclass(IntervalAssignmentError, medial_cad.MedialCadError)
    assert issubclass(MeshingError, medial_cad.MedialCadError)


def test_rules_in_conflict_names_the_blocks_that_break():
    from medial_cad.meshing.intervals import _rules_in_conflict

    # unknowns x0, x1, x2 >= 1: block 0 asks x0 = x1, block 1 asks x1 = x0 + x2
    # (impossible with x2 >= 1), block 2 asks x2 = x2 (always holds)
    rules = np.array([[1.0, -1.0, 0.0], [-1.0, 1.0, -1.0], [0.0, 0.0, 0.0]])
    blocks = _rules_in_conflict(rules, np.array([0, 1, 2]), 3, np.ones(3), np.ones(3))
    assert blocks and set(blocks) <= {0, 1} and 2 not in blocks


def test_a_decomposition_whose_rules_cannot_close_names_its_blocks():
    # the plate with three holes of tests/core/test_decompose.py (generated
    # face 20058): every block passes the template checks, but the interval
    # rules of three 5-sided blocks cannot hold together
    import re

    from tests.core.test_decompose import plate_20058

    d = medial_cad.partition(plate_20058()).decompose()
    assert d.valid
    with pytest.raises(MeshingError, match="template rules of blocks") as err:
        medial_cad.mesh(d)
    named = [int(x) for x in re.search(r"blocks \[([\d, ]+)\]", str(err.value)).group(1).split(",")]
    assert named and all(0 <= b < len(d.blocks) for b in named) and len(named) < len(d.blocks)


@pytest.mark.parametrize("name", ["annulus", "two_element_aerofoil", "stadium", "pinched_rectangle", "regular_3_gon"])
def test_chord_rows_keep_the_optimum(name, monkeypatch):
    """The chord lower bounds on each deviation cut off no integer point:
    the optimum is the one the plain formulation finds (to HiGHS's relative
    gap, 1e-4), and no worse."""
    from medial_cad.meshing import intervals

    _, dec = decomposed(name)
    monkeypatch.setattr(intervals, "_SEPARABLE", False)  # HiGHS's formulation on the triangle too
    monkeypatch.setattr(intervals, "_GROUPED", False)
    solve = intervals._solve_bounded
    found = {}
    for chords in (True, False):
        got = []
        monkeypatch.setattr(intervals, "_CHORDS", chords)
        monkeypatch.setattr(intervals, "_solve_bounded", lambda *a, got=got: got.append(solve(*a)) or got[-1])
        mesh = medial_cad.mesh(dec)
        found[chords] = (got[-1].fun, got[-1].x)
        assert mesh.intervals.max_deviation <= got[-1].fun  # the max is part of the objective
    (with_fun, with_x), (plain_fun, plain_x) = found[True], found[False]
    assert with_fun <= plain_fun * (1 + 2e-4) and plain_fun <= with_fun * (1 + 2e-4)
    assert len(with_x) == len(plain_x)  # rows only: the same unknowns
