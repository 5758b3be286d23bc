"""Property-based checks of stages 1–4 on generated faces (CI-sized)."""

import math

import numpy as np
import pytest
import shapely
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from medial_cad import MedialCadError, Options, partition

STRICT = Options(strict=True)


@st.composite
def star_polygons(draw, with_hole=False):
    n = draw(st.integers(3, 12))
    # angular gaps of comparable size: sharp spikes are issue-8 territory
    gaps = np.array(draw(st.lists(st.floats(0.2, 1.0), min_size=n, max_size=n)))
    angles = draw(st.floats(0, 2 * math.pi)) + 2 * math.pi * np.cumsum(gaps) / gaps.sum()
    radii = np.array(draw(st.lists(st.floats(0.6 if with_hole else 0.3, 1.0), min_size=n, max_size=n)))
    ring = np.column_stack([radii * np.cos(angles), radii * np.sin(angles)])
    holes = []
    if with_hole:
        r = draw(st.floats(0.1, 0.3))
        holes = [shapely.Point(0, 0).buffer(r, quad_segs=draw(st.integers(1, 6))).exterior.coords[::-1]]
    return shapely.Polygon(ring, holes)


def _check(poly):
    if not poly.is_valid or poly.area < 1e-3:
        return
    try:
        result = partition(poly, options=STRICT)
    except MedialCadError:
        return  # strict mode refused the face: allowed, never a wrong answer
    sing = result.singularities
    b = result.boundary
    assert sing.index_sum == int(np.sum(2 - b.corners.n_c)) - 4 * (1 - b.n_holes)
    # the decomposition, finished or not, tiles the face exactly
    dec = result.decompose(strict=False)
    assert sum(blk.area for blk in dec.blocks) == pytest.approx(b.area, rel=1e-9)
    assert all(blk.is_disc for blk in dec.blocks)
    # medial graph cycles = holes (the graph is connected)
    axis = result.medial_axis
    closed = sum(e.closed for e in axis.edges)
    assert len(axis.edges) - len(axis.vertices) + 1 - (1 if closed and not axis.vertices else 0) == b.n_holes


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(star_polygons())
def test_star_polygons(poly):
    _check(poly)


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(star_polygons(with_hole=True))
def test_star_polygons_with_hole(poly):
    _check(poly)


@pytest.mark.parametrize("scale", [1e-3, 1.0, 1e4])
def test_scale_invariance(scale):
    poly = shapely.Polygon(np.array([(0, 0), (4, 0), (4, 1), (1, 1), (1, 3), (0, 3)]) * scale)
    sing = partition(poly, options=STRICT).singularities
    assert sing.index_sum == 0 and len(sing) == 0
    tri = shapely.Polygon(np.array([(0, 0), (2, 0), (1, math.sqrt(3))]) * scale)
    sing = partition(tri, options=STRICT).singularities
    np.testing.assert_allclose(sing.positions, [[scale, scale / math.sqrt(3)]], rtol=1e-9)
