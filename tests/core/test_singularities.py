"""Singularity identification (issue 3): known answers computed from the geometry."""

import math

import numpy as np
import pytest

from medial_cad import Host, Options, locate_singularities, medial_axis, partition
from medial_cad.core import shapes
from medial_cad.core.patterns import corner_pattern, corner_source, flow_type


def _sing(shape, options, **kw):
    return locate_singularities(medial_axis(shape.boundary(options=options, **kw), options))


def test_corner_pattern_ranges():
    deg = np.radians([10, 44, 46, 60, 90, 120, 134, 136, 180, 224, 226, 270, 314, 316, 343.5, 359])
    assert corner_pattern(deg).tolist() == [1, 1, 1, 1, 1, 1, 1, 2, 2, 2, 3, 3, 3, 4, 4, 4]
    # the pattern minimises |source| over 1..4
    for a in np.radians(np.arange(46, 360, 7)):
        best = min(range(1, 5), key=lambda n: abs(corner_source(a, n)))
        assert corner_pattern(a) == best


def test_flow_type_ranges():
    deg = np.radians([180, 136, 134, 90, 46, 44, 0])
    assert flow_type(deg).tolist() == [0, 0, 1, 1, 1, 2, 2]


@pytest.mark.parametrize("shape", shapes.paper_set(), ids=lambda s: s.name)
def test_index_theorem(shape, strict):
    """Σ k = Σ_corners (2 − n_c) − 4χ, computed from the corners and holes."""
    sing = _sing(shape, strict)
    b = sing.medial_axis.boundary
    expected = int(np.sum(2 - b.corners.n_c)) - 4 * (1 - b.n_holes)
    assert sing.expected_index_sum == expected
    assert int(sing.types.sum()) == expected
    assert np.all(sing.types != 0)


@pytest.mark.parametrize("shape", [shapes.rectangle(), shapes.l_shape(), shapes.annulus(),
                                   shapes.regular_polygon(4), shapes.indents()], ids=lambda s: s.name)
def test_no_singularities(shape, strict):
    assert len(_sing(shape, strict)) == 0


def test_equilateral_triangle(strict):
    shape = shapes.regular_polygon(3, 50.0, rotation=0.2)
    sing = _sing(shape, strict)
    assert sing.types.tolist() == [-1]
    vertices = np.array([c.start for c in shape.outer])
    np.testing.assert_allclose(sing.positions[0], vertices.mean(axis=0), atol=1e-9)
    assert sing.host[0] == Host.VERTEX


def test_regular_hexagon(strict):
    sing = _sing(shapes.regular_polygon(6, 50.0, rotation=0.1), strict)
    assert sing.types.tolist() == [2]
    np.testing.assert_allclose(sing.positions[0], [0, 0], atol=1e-9)
    assert np.all(sing.medial_axis.boundary.corners.n_c == 1)  # 120° corners


def test_disc(strict):
    sing = _sing(shapes.disc(30.0, centre=(5.0, -2.0)), strict)
    assert sing.types.sum() == -4 and len(sing) == 1
    np.testing.assert_allclose(sing.positions[0], [5.0, -2.0], atol=1e-9)


def test_stadium_ends(strict):
    """Eq. 7: k = −floor(max θ_m / (π/2)) with max θ_m = π at each end."""
    sing = _sing(shapes.stadium(100.0, 30.0), strict)
    axis = sing.medial_axis
    expected = [-math.floor(v.max_medial_angle / (math.pi / 2) + 1e-9) for v in axis.vertices]
    assert expected == [-2, -2]
    assert sorted(sing.types.tolist()) == [-2, -2]
    np.testing.assert_allclose(sorted(sing.positions[:, 0]), [0.0, 100.0], atol=1e-9)


@pytest.mark.parametrize("tilt", [5.0, 15.0, 20.0])
def test_gently_dipped_rectangle_has_no_singularity(tilt, strict):
    assert len(_sing(shapes.dipped_rectangle(tilt), strict)) == 0


@pytest.mark.parametrize("tilt", [30.0, 60.0])
def test_squeezed_and_pinched_rectangles(tilt, strict):
    shape = shapes.dipped_rectangle(tilt)
    sing = _sing(shape, strict)
    axis = sing.medial_axis
    # the rectangle's medial topology: 2 junctions, 4 flares, one centre edge
    assert len(axis.vertices) == 6 and len(axis.edges) == 5
    assert sing.types.sum() == 0 and (sing.types > 0).sum() == (sing.types < 0).sum() >= 2
    assert set(np.abs(sing.types)) == {1}
    # symmetric about the waist x = 150, on the centre line
    waist = 150.0
    mirrored = np.column_stack([2 * waist - sing.positions[:, 0], sing.positions[:, 1]])
    order = np.lexsort(sing.positions.T[::-1])
    order_m = np.lexsort(mirrored.T[::-1])
    np.testing.assert_allclose(sing.positions[order], mirrored[order_m], atol=1e-6)
    np.testing.assert_allclose(sing.types[order], sing.types[order_m])
    np.testing.assert_allclose(sing.positions[:, 1], 50.0, atol=1e-6)
    # each sits at a flow switch: the medial angle there is 3π/4 (n = 0 | 1)
    centre = [i for i, e in enumerate(axis.edges) if abs(e.points[:, 1] - 50).max() < 1e-6][0]
    e = axis.edges[centre]
    assert np.all(sing.host == Host.EDGE) and np.all(sing.host_index == centre)
    for p in sing.positions:
        theta = np.interp(p[0], e.points[:, 0], e.medial_angle) if e.points[0, 0] < e.points[-1, 0] else \
            np.interp(p[0], e.points[::-1, 0], e.medial_angle[::-1])
        assert theta == pytest.approx(3 * math.pi / 4, abs=2e-3)


def test_two_element_aerofoil(strict):
    """A box with two sharp-trailing-edge elements: Σk = 4, at the theorem's floor (four +1)."""
    sing = _sing(shapes.two_element_aerofoil(), strict)
    b = sing.medial_axis.boundary
    assert sorted(b.corners.n_c.tolist()) == [1, 1, 1, 1, 4, 4]
    assert sing.types.tolist() == [1, 1, 1, 1]


def test_plate_with_holes(strict):
    sing = _sing(shapes.plate_with_holes(), strict)
    assert sing.types.tolist() == [1] * 8
    # mirror-symmetric about both centre lines
    pts = sing.positions
    flipped = np.column_stack([200 - pts[:, 0], pts[:, 1]])
    from scipy.spatial import cKDTree

    assert cKDTree(pts).query(flipped)[0].max() < 1e-6
    flipped = np.column_stack([pts[:, 0], 100 - pts[:, 1]])
    assert cKDTree(pts).query(flipped)[0].max() < 1e-6


@pytest.mark.parametrize("shape", [shapes.two_element_aerofoil(), shapes.dipped_rectangle(60.0),
                                   shapes.plate_with_holes(), shapes.ellipse()], ids=lambda s: s.name)
def test_stable_under_refinement(shape, strict):
    coarse = _sing(shape, strict)
    denser = strict.replace(spacing=strict.spacing / 2, max_turn=strict.max_turn / 2,
                            feature_fraction=strict.feature_fraction / 2)
    fine = _sing(shape, denser)
    assert sorted(fine.types.tolist()) == sorted(coarse.types.tolist())
    from scipy.spatial import cKDTree

    dist, idx = cKDTree(coarse.positions).query(fine.positions)
    assert np.array_equal(fine.types, coarse.types[idx])
    # local medial radius at each singularity: distance to the boundary
    import shapely

    boundary = coarse.medial_axis.boundary.polygon.boundary
    r = shapely.distance(shapely.points(coarse.positions[idx]), boundary)
    assert np.all(dist < 0.01 * r)


def test_partition_result(strict):
    result = partition(shapes.regular_polygon(6), options=strict)
    assert result.index_sum == result.expected_index_sum == 2
    assert set(result.timings_ms) == {"boundary", "medial_axis", "singularities"}
    assert result.singularities.medial_axis is result.medial_axis


def test_flow_fields_cover_every_edge_point(strict):
    sing = _sing(shapes.l_shape(), strict)
    for e, f in zip(sing.medial_axis.edges, sing.flows):
        assert len(f.rho) == len(f.flow) == len(e.points)
        assert np.all((f.rho >= -math.pi / 4 - 1e-12) & (f.rho < math.pi / 4 + 1e-12))
        assert set(np.unique(f.flow)) <= {0, 1, 2}


def test_filleted_corners_are_minus_one_each(strict):
    """A fillet is a finite contact at the end of one medial edge: the circle
    touches the whole quarter arc, its region turns by π/2, so k = −1 at the
    fillet's centre (found in the wild: the touching points at such an end
    were taken anywhere on the arc, giving −3). With a hole the theorem's
    Σk is 0: the four −1 and four +1 round the hole."""
    sing = _sing(shapes.rounded_rectangle(100.0, 60.0, 10.0), strict)
    at_fillets = [(40, -20), (40, 20), (-40, 20), (-40, -20)]
    assert sorted(sing.types.tolist()) == [-1] * 4
    from scipy.spatial import cKDTree

    assert cKDTree(sing.positions).query(at_fillets)[0].max() < 1e-9
    holed = _sing(shapes.rounded_rectangle(100.0, 60.0, 10.0, hole=12.0), strict)
    assert holed.index_sum == holed.expected_index_sum == 0
    assert sorted(holed.types[holed.types < 0].tolist()) == [-1] * 4


def test_one_semicircular_end_is_minus_two(strict):
    """Fig. 9 on a strip whose other end is square: k = −2 at the arc's centre."""
    sing = _sing(shapes.d_shape(100.0, 30.0), strict)
    assert sing.types.tolist() == [-2]
    np.testing.assert_allclose(sing.positions[0], [100.0, 0.0], atol=1e-9)
    # the end's touching points are the arc's ends, not points anywhere on it
    axis = sing.medial_axis
    v = [i for i, vx in enumerate(axis.vertices) if vx.kind.name == "FINITE_CONTACT"][0]
    e = next(e for e in axis.edges if v in (e.start, e.end))
    j = 0 if e.start == v else -1
    ends = sorted(map(tuple, np.round([e.left.points[j], e.right.points[j]], 9)))
    assert ends == [(100.0, -15.0), (100.0, 15.0)]


def test_half_way_corners_take_the_flatter_pattern_whatever_the_noise():
    """135°, 225° and 315° sit half-way between two patterns; rounding noise
    in the coordinates must not give equal corners different n_c (a regular
    octagon's corners came out as 1 and 2 mixed)."""
    for deg, n in ((135, 2), (225, 2), (315, 3)):
        noisy = np.radians(deg) + np.array([-1e-12, 0.0, 1e-12])
        assert corner_pattern(noisy).tolist() == [n] * 3
    sing = _sing(shapes.regular_polygon(8, rotation=0.3), Options(strict=True))
    assert len(set(sing.medial_axis.boundary.corners.n_c.tolist())) == 1


def test_a_crossing_exactly_at_the_far_end_is_taken_at_once():
    """D − target exactly 0 at the bracket's far end (a sliver ending on a
    concave corner's fixed cross): that end is the crossing, with no
    evaluation asked for, as for the near end. (The bracket search takes 0
    for negative, so with the near end negative it never closed in on the
    far end: 80 rounds of 11 evaluations each, 70 ms of the pinched
    rectangle's stage 3 on a machine whose arithmetic gave the exact 0.)"""
    from medial_cad.core.switches import _crossing

    for lo_val, hi_val in ((-0.17, 0.0), (0.0, 0.3), (0.2, 0.0), (-0.0, 0.4)):
        gen = _crossing(0.5, (0.0, lo_val, "near"), (1.0, hi_val, "far"), 1e-7)
        with pytest.raises(StopIteration) as stop:
            next(gen)
        assert stop.value.value == ("near" if lo_val == 0.0 else "far")
    # a proper bracket is searched: the generator asks for fractions inside it
    gen = _crossing(0.5, (0.0, -0.17, "near"), (1.0, 0.2, "far"), 1e-7)
    xs = next(gen)
    assert xs and all(0.0 < x < 1.0 for x in xs)
