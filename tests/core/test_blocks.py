"""The planar machinery of the decomposition: splits cut a face into blocks
that tile it exactly (groundwork of issue 4)."""

import math

import numpy as np
import pytest

from medial_cad.core import shapes
from medial_cad.core.blocks import DecompositionError, Split, blocks_from_splits


def _on_boundary(b, xy):
    """(curve, param) of the boundary point nearest ``xy`` (exact)."""
    best = None
    for ci, crv in enumerate(b.curves):
        for hint in np.linspace(crv.t0, crv.t1, 9):
            t = float(crv.closest(np.array([xy], float), np.array([hint]))[0])
            d = float(np.linalg.norm(crv.evaluate(t)[0] - xy))
            if best is None or d < best[0]:
                best = (d, ci, t)
    assert best[0] < 1e-9
    return best[1], best[2]


def _split(b, *points):
    pts = np.asarray(points, float)
    return Split(pts, _on_boundary(b, pts[0]), _on_boundary(b, pts[-1]))


def _check_tiling(b, blocks):
    import shapely

    assert sum(blk.area for blk in blocks) == pytest.approx(b.area, rel=1e-9)
    for blk in blocks:
        assert blk.area > 0
        assert blk.polygon.area == pytest.approx(blk.area, rel=1e-3)
    for i in range(len(blocks)):
        for j in range(i + 1, len(blocks)):
            assert shapely.intersection(blocks[i].polygon, blocks[j].polygon).area < 1e-6 * b.area


def test_no_split_is_one_block():
    b = shapes.rectangle(100, 25).boundary()
    (blk,) = blocks_from_splits(b, [])
    assert blk.sides == 4 and blk.is_disc and blk.logically_convex
    assert blk.area == pytest.approx(2500.0, rel=1e-12)


def test_l_shape_cut_gives_two_rectangles():
    b = shapes.l_shape(100, 40).boundary()
    blocks = blocks_from_splits(b, [_split(b, (40, 40), (20, 40), (0, 40))])
    _check_tiling(b, blocks)
    assert sorted(blk.area for blk in blocks) == pytest.approx([40 * 60, 100 * 40])
    assert all(blk.sides == 4 and blk.logically_convex for blk in blocks)
    # uncut, the reflex corner makes the L logically non-convex
    (whole,) = blocks_from_splits(b, [])
    assert not whole.logically_convex and 3 in whole.corner_quads.tolist()


def test_annulus_needs_cuts_to_be_discs():
    b = shapes.annulus(20, 40).boundary()
    (whole,) = blocks_from_splits(b, [])
    assert not whole.is_disc
    cuts = [_split(b, (20 * math.cos(a), 20 * math.sin(a)), (40 * math.cos(a), 40 * math.sin(a)))
            for a in (0.3, 0.3 + math.pi / 2, 0.3 + math.pi, 0.3 + 1.5 * math.pi)]
    blocks = blocks_from_splits(b, cuts)
    _check_tiling(b, blocks)
    assert len(blocks) == 4 and all(blk.is_disc and blk.sides == 4 for blk in blocks)
    np.testing.assert_allclose([blk.area for blk in blocks], b.area / 4, rtol=1e-9)


def test_disc_o_grid_with_shared_inner_points():
    """A central square and four ring blocks: splits meet at inner points."""
    import shapely

    b = shapes.disc(30).boundary()
    a = 10.0
    corners = np.array([(a, a), (-a, a), (-a, -a), (a, -a)])
    rim = 30 / math.sqrt(2) * np.sign(corners)
    splits = [_split(b, rim[0], corners[0], corners[1], rim[1]),
              _split(b, rim[2], corners[2], corners[3], rim[3]),
              Split(np.array([corners[1], corners[2]]), None, None),
              Split(np.array([corners[3], corners[0]]), None, None)]
    # each inner corner is a valence-3 node: every block there takes one quad
    # (the angles 90°, 135°, 135° alone would not say so)
    blocks = blocks_from_splits(b, splits, node_quads={tuple(c): 1 for c in corners})
    _check_tiling(b, blocks)
    assert sorted(blk.sides for blk in blocks) == [4, 4, 4, 4, 4]
    centre = [blk for blk in blocks if blk.polygon.contains(shapely.Point(0, 0))]
    assert len(centre) == 1 and centre[0].area == pytest.approx((2 * a) ** 2, rel=1e-9)


def test_curved_pieces_keep_exact_area():
    b = shapes.plate_with_holes().boundary()
    splits = [_split(b, (50, 0), (50, 30)), _split(b, (50, 70), (50, 100)),
              _split(b, (150, 0), (150, 30)), _split(b, (150, 70), (150, 100))]
    blocks = blocks_from_splits(b, splits)
    _check_tiling(b, blocks)
    assert all(blk.is_disc for blk in blocks) and len(blocks) == 3


def test_split_ending_inside_is_an_error():
    b = shapes.rectangle(100, 25).boundary()
    bad = Split(np.array([[50.0, 0.0], [50.0, 10.0]]), _on_boundary(b, (50, 0)), _on_boundary(b, (50, 0)))
    with pytest.raises(DecompositionError):
        blocks_from_splits(b, [bad])


def test_block_order_is_deterministic():
    b = shapes.l_shape(100, 40).boundary()
    sp = [_split(b, (40, 40), (20, 40), (0, 40))]
    first = [blk.area for blk in blocks_from_splits(b, sp)]
    assert first == [blk.area for blk in blocks_from_splits(b, sp)]


def test_block_rings_drop_near_duplicate_joins():
    # where one piece ends and the next starts the two points can differ by
    # 1e-12: kept, the zero-length edge is a "self-intersection" to GEOS and
    # make_valid tore such a block (long-run face 2498: two blocks then
    # seemed to overlap by 3 % of the face)
    import shapely

    from medial_cad.core.blocks import Piece, _ring

    eps = 1e-12
    pieces = (Piece(np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]), ((0, 0.0, 1.0),)),
              Piece(np.array([[1.0 + eps, 1.0], [0.0, 1.0], [0.0, eps]]), (), 0))
    raw = shapely.Polygon(np.concatenate([pc.points for pc in pieces]))
    assert not raw.is_valid  # the spike back past (1, 1)
    ring = _ring(pieces, 1e-9)
    assert len(ring) == 4
    poly = shapely.Polygon(ring)
    assert poly.is_valid and abs(poly.area - 1.0) < 1e-9
    assert abs(raw.area - poly.area) < 1e-9  # the same block, only valid now
