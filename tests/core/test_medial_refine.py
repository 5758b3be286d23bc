"""Batched medial refinement helpers (medial_refine, medial_build)."""

import math

import numpy as np
import pytest

from medial_cad.core import shapes
from medial_cad.core.medial_build import same_contact
from medial_cad.core.medial_refine import monotone, refine_junctions

TWO_PI = 2 * math.pi


def _same_contact_unfiltered(b, a, c, centre, radius, tol):
    """The contact test computed for every pair (what same_contact's
    pre-filter must agree with)."""
    p = b.points
    same_loop = b.loop[a] == b.loop[c]
    length = b.loop_lengths[b.loop[a]]
    forward_len = np.mod(b.arclength[c] - b.arclength[a], length)
    va, vb = p[a] - centre, p[c] - centre
    phi = np.mod(np.arctan2(va[:, 0] * vb[:, 1] - va[:, 1] * vb[:, 0], np.einsum("ij,ij->i", va, vb)), TWO_PI)
    cum, _ = b.corner_counts()
    from medial_cad.core.medial_build import _corners_between

    slack = 1e-12 * b.diagonal
    fwd = (forward_len <= radius * phi * (1 + tol) + slack) & (_corners_between(b, cum, a, c) == 0)
    back = ((length - forward_len) <= radius * (TWO_PI - phi) * (1 + tol) + slack) & (
        _corners_between(b, cum, c, a) == 0)
    return same_loop & (fwd | back)


def test_same_contact_prefilter_changes_nothing():
    rng = np.random.default_rng(2)
    for shape in (shapes.stadium(), shapes.annulus(), shapes.plate_with_holes(), shapes.rectangle()):
        b = shape.boundary()
        k = 3000
        a = rng.integers(0, len(b), k)
        c = np.where(rng.random(k) < 0.5, (a + rng.integers(1, 4, k)) % len(b), rng.integers(0, len(b), k))
        # circles through both samples, of random size
        mid = 0.5 * (b.points[a] + b.points[c])
        half = np.linalg.norm(b.points[c] - b.points[a], axis=1) / 2
        normal = np.column_stack([-(b.points[c] - b.points[a])[:, 1], (b.points[c] - b.points[a])[:, 0]])
        normal /= np.maximum(np.linalg.norm(normal, axis=1), 1e-300)[:, None]
        off = rng.normal(0, 2, k) * half
        centre = mid + off[:, None] * normal
        radius = np.hypot(half, off)
        got = same_contact(b, a, c, centre[:, 0].copy(), centre[:, 1].copy(), radius, 1e-6)
        np.testing.assert_array_equal(got, _same_contact_unfiltered(b, a, c, centre, radius, 1e-6))


def test_refine_junctions_finds_the_incentre():
    b = shapes.regular_polygon(3).boundary()
    # one hint sample on each side, from a poor first guess
    hint = np.array([b.curve.tolist().index(i) + 3 for i in range(3)])
    centre, radius = refine_junctions(b, np.array([[3.0, -2.0]]), np.array([20.0]), hint, np.zeros(3, np.int64))
    np.testing.assert_allclose(centre[0], [0.0, 0.0], atol=1e-9)
    assert abs(radius[0] - 25.0) < 1e-9
    # fewer than three candidates: the guess is kept
    centre, radius = refine_junctions(b, np.array([[3.0, -2.0]]), np.array([20.0]), hint[:2], np.zeros(2, np.int64))
    np.testing.assert_array_equal(centre, [[3.0, -2.0]])


def test_monotone_drops_a_point_out_of_order():
    b = shapes.rectangle(100, 20).boundary(spacing=1.0)
    # an edge along y = 10: right contacts on the bottom side move forward
    # (+x), left contacts on the top side move backward (+x too, the top
    # runs from right to left)
    x = np.array([5.0, 10.0, 15.0, 12.0, 20.0, 25.0])
    bottom, top = 0, 2
    fr = (np.column_stack([x, 0 * x]), np.full(6, bottom), x / 100)
    fl = (np.column_stack([x, 0 * x + 20]), np.full(6, top), 1 - x / 100)
    keep = monotone(b, fl, fr, np.array([0, 6]), np.array([True]))
    assert keep.tolist() == [True, True, True, False, True, True]
    # in order: nothing dropped; two edges checked separately
    keep = monotone(b, tuple(np.concatenate([v[:3], v[:3]]) for v in fl),
                    tuple(np.concatenate([v[:3], v[:3]]) for v in fr), np.array([0, 3, 6]),
                    np.array([True, True]))
    assert keep.all()


def _l_shape():
    import shapely

    from medial_cad.core.boundary import Boundary

    return Boundary.from_polygon(shapely.Polygon([(0, 0), (4, 0), (4, 1), (1, 1), (1, 3), (0, 3)]))


def test_projection_crosses_a_concave_corner_to_the_nearer_curve():
    from medial_cad.core.medial_refine import project

    b = _l_shape()
    concave = b.corners.sample[~b.corners.convex][0]  # (1, 1)
    assert np.allclose(b.points[concave], (1, 1))
    nxt = concave + 1  # a sample on the curve after the corner (up the inner wall x = 1)
    # a point below the corner's level: its closest point on the curve
    # after the corner is the corner, the curve before it (y = 1) is nearer
    point = np.array([[2.0, 0.7]])
    foot, _, _ = b.closest(point, [nxt])
    assert np.allclose(foot, (1, 1))  # the plain search stops at the corner
    foot, _, _, dist, _ = project(b, point, np.array([nxt]))
    assert np.allclose(foot, (2, 1)) and dist[0] == pytest.approx(0.3)


def test_projection_never_rounds_a_convex_corner():
    from medial_cad.core.medial_refine import nearer_across_convex, project

    b = _l_shape()
    on_bottom = np.nonzero((b.points[:, 1] == 0) & (b.points[:, 0] > 3))[0][0]
    point = np.array([[3.9, 0.5]])  # nearer the right side x = 4 than the bottom
    foot, curve, _, dist, _ = project(b, point, np.array([on_bottom]))
    assert np.allclose(foot, (3.9, 0))
    assert nearer_across_convex(b, point, curve, dist, 1e-12).tolist() == [True]
    assert nearer_across_convex(b, np.array([[3.5, 0.2]]), curve, np.array([0.2]), 1e-12).tolist() == [False]


def test_refinement_brings_a_circumcentre_outside_a_sliver_back():
    from medial_cad.core.boundary import Boundary
    from medial_cad.core.medial_refine import refine_edges
    import shapely

    b = Boundary.from_polygon(shapely.Polygon([(0, 0), (1, 0), (1, 0.01), (0, 0.01)]))
    bottom = np.nonzero((b.points[:, 1] == 0) & (b.points[:, 0] > 0.3) & (b.points[:, 0] < 0.7))[0][:2]
    top = np.nonzero((b.points[:, 1] == 0.01) & (b.points[:, 0] > 0.3) & (b.points[:, 0] < 0.7))[0][:2]
    c = np.array([[0.5, 0.03]])  # above the sliver: both distances grow alike
    point, radius, _, _, _ = refine_edges(b, c, top[None, :], bottom[None, :], np.array([0]), 1)
    assert point[0] == pytest.approx([0.5, 0.005], abs=1e-12) and radius[0] == pytest.approx(0.005)


def test_strict_mode_refuses_a_medial_circle_that_is_not_empty():
    import dataclasses

    from medial_cad.core.medial import check_medial_axis, medial_axis
    from medial_cad.errors import MedialAxisError

    axis = medial_axis(_l_shape())
    check_medial_axis(axis)
    e = max(axis.edges, key=lambda e: len(e.points))
    grown = dataclasses.replace(e, radius=e.radius * 1.001)
    # radius and touching distances stay within the other checks' 1e-6
    # tolerance only if the change is small: check the circles alone
    from medial_cad.core.medial import _check_empty_circles

    bad = dataclasses.replace(axis, edges=tuple(grown if x is e else x for x in axis.edges))
    with pytest.raises(MedialAxisError, match="circle holds a boundary point"):
        _check_empty_circles(bad, 1e-6 * axis.boundary.diagonal)
