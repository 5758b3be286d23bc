"""block_outline's shortcuts give what the numpy calls they replace give."""

import numpy as np

from medial_cad.core.block_outline import _lowest_left


def test_lowest_left_is_lexsort_first():
    rng = np.random.default_rng(3)
    for n in (1, 2, 5, 40, 300):
        for _ in range(50):
            pts = rng.integers(-3, 3, size=(n, 2)).astype(float)  # many ties
            if rng.random() < 0.3:
                pts[rng.integers(n)] = [-0.0, 0.0]
            if rng.random() < 0.2:
                pts[rng.integers(n), rng.integers(2)] = np.nan
            want = pts[np.lexsort((pts[:, 1], pts[:, 0]))[0]]
            got = _lowest_left(pts)
            assert got.tobytes() == want.tobytes()
    pts = rng.normal(size=(500, 2))
    assert _lowest_left(pts).tobytes() == pts[np.lexsort((pts[:, 1], pts[:, 0]))[0]].tobytes()


def test_row_norm_is_numpy_norm():
    rng = np.random.default_rng(5)
    d = rng.normal(size=(1000, 2)) * 10.0 ** rng.integers(-8, 8, size=(1000, 1))
    assert np.sqrt(np.add.reduce(d * d, axis=1)).tobytes() == np.linalg.norm(d, axis=1).tobytes()


def test_fastnum_row_norms_is_numpy_norm():
    from medial_cad.core.fastnum import row_norms

    rng = np.random.default_rng(6)
    for shape, axis in (((500, 2), 1), ((40, 7, 2), 2), ((0, 2), 1), ((30, 3), 1)):
        x = rng.normal(size=shape) * 10.0 ** rng.integers(-150, 150, size=shape[:-1] + (1,))
        assert row_norms(x, axis=axis).tobytes() == np.linalg.norm(x, axis=axis).tobytes()
    ints = np.arange(12).reshape(6, 2)
    assert row_norms(ints).tobytes() == np.linalg.norm(ints, axis=1).tobytes()


def test_a_block_without_holes_has_its_outline_polygon():
    """with_holes gives a hole-free block the outline's polygon itself: the
    same geometry, bit for bit, as the copy Polygon(exterior.coords) made."""
    import shapely

    from medial_cad.core import shapes
    from medial_cad.core.decompose import decompose
    from medial_cad.core.medial import medial_axis
    from medial_cad.core.singularities import locate_singularities

    for shape in shapes.paper_set():
        if shape.name not in ("stadium", "plate_with_holes", "annulus"):
            continue
        d = decompose(locate_singularities(medial_axis(shape.boundary())), strict=False)
        for blk in d.blocks:
            copy = shapely.Polygon(blk.polygon.exterior.coords, [r.coords for r in blk.polygon.interiors])
            assert shapely.to_wkb(copy) == shapely.to_wkb(blk.polygon)
            assert copy.centroid.x == blk.polygon.centroid.x and copy.centroid.y == blk.polygon.centroid.y
