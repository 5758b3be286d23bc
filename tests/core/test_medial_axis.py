"""Known answers for the medial axis (issue 2)."""

import math

import numpy as np
import pytest

from medial_cad import VertexKind, medial_axis
from medial_cad.core import shapes


def _axis(shape, options, spacing=None):
    return medial_axis(shape.boundary(spacing=spacing, options=options), options)


def _kinds(axis):
    return {k: axis.count(k) for k in VertexKind}


def test_rectangle(strict):
    w, h = 100.0, 25.0
    axis = _axis(shapes.rectangle(w, h), strict)
    diag = math.hypot(w, h)
    kinds = _kinds(axis)
    assert kinds[VertexKind.JUNCTION] == 2 and kinds[VertexKind.FLARE_END] == 4
    assert len(axis.vertices) == 6 and len(axis.edges) == 5
    junctions = axis.vertex_positions[axis.vertex_kinds == VertexKind.JUNCTION]
    expected = np.array([[h / 2, h / 2], [w - h / 2, h / 2]])
    np.testing.assert_allclose(junctions[np.argsort(junctions[:, 0])], expected, atol=1e-6 * diag)
    flares = axis.vertex_positions[axis.vertex_kinds == VertexKind.FLARE_END]
    np.testing.assert_allclose(sorted(map(tuple, flares)), sorted([(0, 0), (w, 0), (w, h), (0, h)]), atol=1e-12)
    centre = [e for e in axis.edges
              if axis.vertices[e.start].kind == VertexKind.JUNCTION == axis.vertices[e.end].kind]
    assert len(centre) == 1
    e = centre[0]
    np.testing.assert_allclose(e.points[:, 1], h / 2, atol=1e-6 * diag)
    np.testing.assert_allclose(e.radius, h / 2, atol=1e-6 * diag)
    np.testing.assert_allclose(e.medial_angle, math.pi, atol=1e-3)
    for f in axis.edges:
        if f is not e:  # flares: θ_m = π − θ_c = π/2 all along
            np.testing.assert_allclose(f.medial_angle, math.pi / 2, atol=1e-6)
            assert f.radius.min() == 0.0


def test_disc(strict):
    axis = _axis(shapes.disc(30.0), strict)
    assert len(axis.vertices) == 1 and len(axis.edges) == 0
    v = axis.vertices[0]
    assert v.kind == VertexKind.FINITE_CONTACT
    np.testing.assert_allclose(v.position, [0, 0], atol=1e-9)
    assert v.radius == pytest.approx(30.0)
    assert v.max_medial_angle == pytest.approx(2 * math.pi)
    assert len(v.contacts) == len(axis.boundary)  # touches every sample


def test_stadium(strict):
    axis = _axis(shapes.stadium(100.0, 30.0), strict)
    assert len(axis.edges) == 1 and len(axis.vertices) == 2
    assert all(v.kind == VertexKind.FINITE_CONTACT for v in axis.vertices)
    for v in axis.vertices:
        assert v.max_medial_angle == pytest.approx(math.pi)
        assert v.radius == pytest.approx(15.0)
    np.testing.assert_allclose(sorted(axis.vertex_positions[:, 0]), [0.0, 100.0], atol=1e-9)
    e = axis.edges[0]
    np.testing.assert_allclose(e.points[:, 1], 0.0, atol=1e-9)
    np.testing.assert_allclose(e.medial_angle, math.pi, atol=1e-3)


def test_annulus(strict):
    axis = _axis(shapes.annulus(20.0, 40.0), strict)
    assert len(axis.vertices) == 0 and len(axis.edges) == 1
    e = axis.edges[0]
    assert e.closed
    np.testing.assert_allclose(np.linalg.norm(e.points, axis=1), 30.0, rtol=1e-4)
    np.testing.assert_allclose(e.radius, 10.0, rtol=1e-4)
    np.testing.assert_allclose(e.medial_angle, math.pi, atol=1e-3)
    # goes once around
    ang = np.unwrap(np.arctan2(e.points[:, 1], e.points[:, 0]))
    assert abs(ang[-1] - ang[0]) == pytest.approx(2 * math.pi, rel=1e-9)


def test_ellipse(strict):
    a, b = 50.0, 20.0
    axis = _axis(shapes.ellipse(a, b), strict)
    assert len(axis.edges) == 1 and len(axis.vertices) == 2
    assert all(v.kind == VertexKind.CURVATURE_CONTACT for v in axis.vertices)
    focus_like = (a * a - b * b) / a
    xs = np.sort(axis.vertex_positions[:, 0])
    np.testing.assert_allclose(xs, [-focus_like, focus_like], atol=1e-3 * a)
    np.testing.assert_allclose(axis.vertex_positions[:, 1], 0.0, atol=1e-9)
    e = axis.edges[0]
    assert e.medial_angle[0] == pytest.approx(0.0, abs=1e-9)
    assert e.medial_angle[-1] == pytest.approx(0.0, abs=1e-9)
    # θ_m along the segment against the closed form: the circle at (x0, 0)
    # touches the ellipse at (a cos t, ±b sin t) with x0 = (a² − b²)/a cos t
    x0 = e.points[:, 0]
    t = np.arccos(np.clip(x0 / focus_like, -1, 1))
    dx, dy = a * np.cos(t) - x0, b * np.sin(t)
    np.testing.assert_allclose(e.medial_angle, np.arccos((dx**2 - dy**2) / (dx**2 + dy**2)), atol=1e-6)
    np.testing.assert_allclose(e.radius, np.hypot(dx, dy), atol=1e-6)
    np.testing.assert_allclose(e.points[:, 1], 0.0, atol=1e-9)


@pytest.mark.parametrize("sides", [3, 6])
def test_regular_polygon(strict, sides):
    axis = _axis(shapes.regular_polygon(sides, 50.0, rotation=0.3), strict)
    kinds = _kinds(axis)
    assert kinds[VertexKind.JUNCTION] == 1 and kinds[VertexKind.FLARE_END] == sides
    assert len(axis.edges) == sides
    centre = axis.vertex_positions[axis.vertex_kinds == VertexKind.JUNCTION][0]
    np.testing.assert_allclose(centre, [0, 0], atol=1e-9)
    assert axis.degree()[axis.vertex_kinds == VertexKind.JUNCTION][0] == sides
    inradius = 50.0 * math.cos(math.pi / sides)
    assert axis.vertices[int(np.argmax(axis.vertex_kinds == VertexKind.JUNCTION))].radius == pytest.approx(inradius)


def test_l_shape_vertex_contacts(strict):
    axis = _axis(shapes.l_shape(100.0, 40.0), strict)
    b = axis.boundary
    concave = np.nonzero(~b.corners.convex)[0]
    assert len(concave) == 1
    reflex = b.corners.position[concave[0]]
    hits = []
    for e in axis.edges:
        for side in (e.left, e.right):
            at = np.linalg.norm(side.points - reflex, axis=1) < 1e-9
            hits.append(at.sum())
            # every touching point at the reflex vertex is recorded as that corner
            assert np.all(side.corner[at] == concave[0])
            assert np.all(side.corner[~at] != concave[0])
    assert sum(hits) > 10  # the parabolic arc around the reflex vertex
    kinds = _kinds(axis)
    assert kinds[VertexKind.FLARE_END] == 5 and kinds[VertexKind.JUNCTION] == 3


def test_plate_with_holes_has_cycles(strict):
    axis = _axis(shapes.plate_with_holes(), strict)
    # cycles of the medial graph = holes: E - V + components
    v, e = len(axis.vertices), len(axis.edges)
    assert e - v + 1 == axis.boundary.n_holes


def test_aerofoil_convergence(strict):
    shape = shapes.two_element_aerofoil()
    coarse = _axis(shape, strict)
    denser = strict.replace(spacing=strict.spacing / 2, max_turn=strict.max_turn / 2,
                            feature_fraction=strict.feature_fraction / 2)
    fine = _axis(shape, denser)
    assert len(fine.boundary) > 1.8 * len(coarse.boundary)
    assert len(fine.vertices) == len(coarse.vertices)
    assert len(fine.edges) == len(coarse.edges)
    assert sorted(fine.vertex_kinds) == sorted(coarse.vertex_kinds)
    diag = coarse.boundary.diagonal
    from scipy.spatial import cKDTree

    moved = cKDTree(coarse.vertex_positions).query(fine.vertex_positions)[0]
    assert moved.max() < 1e-4 * diag
    # cycles of the medial graph: one per hole
    assert len(fine.edges) - len(fine.vertices) + 1 == 2


def test_touching_points_are_on_the_exact_boundary(strict):
    axis = _axis(shapes.two_element_aerofoil(), strict)
    b = axis.boundary
    for e in axis.edges:
        for side in (e.left, e.right):
            for ci in np.unique(side.curve):
                sel = side.curve == ci
                np.testing.assert_allclose(b.curves[ci].evaluate(side.param[sel]), side.points[sel], atol=1e-9)
        np.testing.assert_allclose(np.linalg.norm(e.left.points - e.points, axis=1), e.radius, atol=1e-6)
        np.testing.assert_allclose(np.linalg.norm(e.right.points - e.points, axis=1), e.radius, atol=1e-6)


def test_radius_is_distance_to_boundary(strict):
    """Every medial point's circle is inscribed: r_m equals the distance to the whole boundary."""
    import shapely

    shape = shapes.two_element_aerofoil()
    axis = _axis(shape, strict)
    dense = shape.boundary(spacing=axis.boundary.spacing / 20).polygon.boundary
    for e in axis.edges:
        d = shapely.distance(shapely.points(e.points), dense)
        np.testing.assert_allclose(d, e.radius, atol=2e-3)


def test_triangle_backend_matches_default(strict):
    pytest.importorskip("triangle")
    shape = shapes.plate_with_holes()
    a = _axis(shape, strict)
    b = medial_axis(shape.boundary(options=strict.replace(backend="triangle")))
    assert len(a.vertices) == len(b.vertices) and len(a.edges) == len(b.edges)
    from scipy.spatial import cKDTree

    assert cKDTree(a.vertex_positions).query(b.vertex_positions)[0].max() < 1e-9
