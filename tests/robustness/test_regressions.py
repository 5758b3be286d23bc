"""Failures the robustness runs found (issue 8), each kept as a test with
the face inline. Those marked ``xfail(strict=True)`` are open in stage 3
(``core/singularities.py``): they start passing when it is fixed, and then
the mark must go."""

import math

import numpy as np
import pytest
import shapely

from medial_cad import InvalidFaceError, partition
from medial_cad.core.geometry import Arc, Line
from medial_cad.core.shapes import Shape
from tests.robustness.invariants import STRICT, run_face, same_singularities
from tests.robustness.strategies import restarted


def _loop(items):
    return tuple(Line(*c[1:]) if c[0] == "L" else Arc(*c[1:]) for c in items)


def _polygon(points):
    pts = np.asarray(points, float)
    return tuple(Line(a, b) for a, b in zip(pts, np.roll(pts, -1, axis=0)))


# long run face 136: a 5e-4 long mesh edge on an arc lay 1.9e-4 off the
# sampled boundary's chord, and quality() called it an open edge
ARCS_136 = _loop([
    ("A", [0.9803655753578204, 0.9078668988156122], 0.20175802588581515, -1.8739831168432866, -2.5128553882522917),
    ("A", [1.0168601442262024, 1.3322240572298358], 0.25413823540342934, -1.979599801702917, -1.956161554606555),
    ("A", [0.3934011315457652, 1.545322519711104], 0.4464749248951312, -0.07134431808585638, 2.0133757332768254),
    ("L", [0.23143491313098918, 1.961383576110919], [-0.33460851566970296, 1.6218448846711544]),
    ("L", [-0.33460851566970296, 1.6218448846711544], [-0.23234820146466062, 0.6569399653839044]),
    ("L", [-0.23234820146466062, 0.6569399653839044], [0.18428810923987973, 0.3798735262669525]),
    ("A", [0.5238219477535229, 0.27816000525253803], 0.3544416282732015, 2.8505321065546427, -1.4512325819727254),
    ("L", [0.5843100289772626, 0.6274021274010966], [0.9201280620522023, 0.7153110809338957]),
])


def test_mesh_edges_on_arcs_are_not_open_edges():
    outcome = run_face(Shape("arcs_136", ARCS_136))
    assert outcome.kind == "valid"


@pytest.mark.parametrize("size", [1e200, 1e150, 1e101])
def test_huge_coordinates_are_an_invalid_face(size):
    # 1e200 raised IndexError from the sampling, 1e150 a Qhull error
    square = shapely.Polygon([(0, 0), (size, 0), (size, size), (0, size)])
    with pytest.raises(InvalidFaceError, match="beyond"):
        partition(square, options=STRICT)
    with pytest.raises(InvalidFaceError, match="beyond"):
        partition(shapely.Polygon([(0, 0), (size, 0), (0, 1)]), options=STRICT)  # was "zero area"


@pytest.mark.parametrize("scale", [1e90, 1e50, 1e-50, 1e-90])
def test_extreme_scales_triangulate(scale):
    # Qhull saw raw coordinates and failed ("initial simplex is flat") from 1e75 on
    l_shape = shapely.Polygon(np.array([(0, 0), (4, 0), (4, 1), (1, 1), (1, 3), (0, 3)]) * scale)
    outcome = run_face(l_shape)
    assert outcome.kind == "valid" and len(outcome.result.blocks) == 2
    assert len(outcome.result.singularities) == 0


# long run face 28: the same polygon started one edge later; the samples and
# the medial vertices are identical, but the k = -1 switch point on the flare
# edge near (18496, 16493) moves by 41 (0.3 % of the diagonal)
POLYGON_28 = [
    (21063.153457559314, 15627.51084827814), (18496.2132815646, 16493.249649634097),
    (20707.05808265126, 16565.378140523546), (22518.50991438201, 16207.089579281164),
    (25949.836115277394, 15034.894460035295), (27620.659559223215, 15871.382740019628),
    (27277.798216156778, 12193.589571601471), (25620.307158863077, 10160.836913249706),
    (27377.113609040818, 7725.166905792141), (23799.88555643708, 7723.309817157151),
    (21153.94086634962, 8309.578831134597), (18090.98912175114, 7369.470346988559),
    (17936.89906878576, 8354.202357023474), (21209.632977687463, 9085.846273905514),
    (25117.244286351764, 11652.697844084727), (22966.517762044845, 13088.75817506951),
]


def test_switch_points_do_not_depend_on_the_loop_start():
    """(Fixed: in a flare's last sliver D is constant up to the corner, where
    it takes the corner's own value; the switch is now the sliver's middle.)"""
    face = Shape("polygon_28", _polygon(POLYGON_28))
    moved = restarted(face, [1], [False])
    assert same_singularities(partition(face, options=STRICT), partition(moved, options=STRICT), tol=1e-3) == ""


def test_reproducer_is_a_valid_face():
    # the xfail face above is a fine input: simple, and stage 3 accepts it
    result = partition(Shape("face", _polygon(POLYGON_28)), options=STRICT)
    assert result.singularities.index_sum == result.expected_index_sum
    assert math.isfinite(result.boundary.area) and result.boundary.area > 0
