import math

import numpy as np
import pytest
import shapely

from medial_cad import Boundary, InvalidFaceError, Line, UnsupportedInputError
from medial_cad.core import shapes


def _signed_area(xy):
    x, y = xy[:, 0], xy[:, 1]
    return 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y)


def test_polygon_with_hole_orientation_and_corners(strict):
    # given clockwise outside and counter-clockwise hole: both must be flipped
    outer = [(0, 0), (0, 50), (100, 50), (100, 0)]
    hole = [(40, 20), (60, 20), (60, 30), (40, 30)]
    b = Boundary.from_polygon(shapely.Polygon(outer, [hole]), options=strict)
    assert b.n_loops == 2 and b.euler_characteristic == 0
    rings = [b.points[a:c] for a, c in zip(b.loop_offsets[:-1], b.loop_offsets[1:])]
    assert _signed_area(rings[0]) > 0 and _signed_area(rings[1]) < 0
    assert b.area == pytest.approx(100 * 50 - 20 * 10)
    # 4 convex outer corners, 4 concave hole corners, all right angles
    assert len(b.corners) == 8
    np.testing.assert_allclose(np.sort(b.corners.angle), [math.pi / 2] * 4 + [3 * math.pi / 2] * 4)
    assert b.corners.convex.sum() == 4
    # samples carry their curve and parameter: re-evaluating gives the points
    for i in range(0, len(b), 7):
        p = b.curves[b.curve[i]].evaluate(b.param[i])[0]
        np.testing.assert_allclose(p, b.points[i], atol=1e-12)
    # tangents are unit and follow the loop
    np.testing.assert_allclose(np.linalg.norm(b.tangents, axis=1), 1.0)


def test_spacing_and_curvature_rules(strict):
    b = shapes.disc(30).boundary(spacing=100.0, options=strict)
    # rule 2 alone: at most 5 degrees of turning per segment
    assert len(b) >= math.ceil(360 / math.degrees(strict.max_turn))
    b = shapes.rectangle(100, 25).boundary(spacing=2.0, options=strict)
    seg = np.diff(np.append(b.arclength, b.loop_lengths[0]))
    assert seg.max() <= 2.0 + 1e-9


def test_thin_slot_gets_enough_samples(strict):
    shape = shapes.two_element_aerofoil(slot=3.5)
    b = shape.boundary(options=strict)
    # samples on the two aerofoils within 5 mm of the other element
    main = b.points[b.loop == 1]
    flap = b.points[b.loop == 2]
    from scipy.spatial import cKDTree

    gap = cKDTree(flap).query(main)[0]
    assert gap.min() == pytest.approx(3.5, rel=0.05)
    near = np.nonzero(gap < 5.0)[0]
    seg = np.linalg.norm(np.diff(main, axis=0), axis=1)
    # rule 3: no more than feature_fraction * half the local width apart
    assert seg[near[near < len(seg)]].max() <= strict.feature_fraction * 0.5 * 5.0 * 1.05


@pytest.mark.filterwarnings("ignore:invalid value:RuntimeWarning")
def test_bad_polygons():
    with pytest.raises(InvalidFaceError, match="not simple"):
        Boundary.from_polygon(shapely.Polygon([(0, 0), (10, 10), (10, 0), (0, 10)]))
    with pytest.raises(InvalidFaceError, match="NaN"):
        Boundary.from_polygon(shapely.Polygon([(0, 0), (10, np.nan), (10, 0)]))
    with pytest.raises(InvalidFaceError):
        Boundary.from_polygon(shapely.Polygon([(0, 0), (10, 0), (20, 0)]))
    with pytest.raises(InvalidFaceError, match="not simple"):  # hole outside
        Boundary.from_polygon(shapely.Polygon([(0, 0), (1, 0), (1, 1)], [[(5, 5), (6, 5), (6, 6)]]))
    with pytest.raises(UnsupportedInputError):
        Boundary.from_polygon("square")


def test_open_loop_is_rejected():
    loop = [Line((0, 0), (10, 0)), Line((10, 0), (10, 10)), Line((10, 10), (0.5, 0.5))]
    with pytest.raises(InvalidFaceError, match="open"):
        Boundary.from_loops(loop)


def test_bad_spacing():
    with pytest.raises(InvalidFaceError, match="spacing"):
        shapes.rectangle().boundary(spacing=-1.0)
