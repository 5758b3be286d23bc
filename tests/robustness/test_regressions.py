"""Failures the robustness runs found (issue 8), each kept as a test with
the face inline. Those marked ``xfail(strict=True)`` are open in stages 3–4
(``core/singularities.py``, ``core/decompose.py``): they start passing when
fixed, and then the mark must go."""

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


# long run face 28: the same polygon started one edge later moved the k = -1
# flow switch on the flare edge near (18496, 16493) by 41 (0.3 % of the
# diagonal) while Qhull saw raw coordinates; it stays put since they are normalised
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
    # the face above is a fine input: simple, and stage 3 accepts it
    result = partition(Shape("face", _polygon(POLYGON_28)), options=STRICT)
    assert result.singularities.index_sum == result.expected_index_sum
    assert math.isfinite(result.boundary.area) and result.boundary.area > 0


# hypothesis (st.floats at its favourite extremes): a spike 2.2e-16 wide up
# the y axis. Qhull kept missing its segments, each round doubled the samples
# there: 4 385 -> 1.5 million samples in 14 rounds (minutes, gigabytes)
SPIKE = [
    (0.0, 0.62989827), (3.01970129e-62, 0.947715652), (2.22044605e-16, 0.781885197),
    (0.32084474, 0.78751474), (0.56960379, 0.97379617), (0.95475683, 1.0), (0.50403549, 0.60861766),
    (0.38877495, 0.48653319), (0.33757605, 0.44400343), (0.63104968, 0.33813937),
    (0.78741668, 0.10385164), (0.67117236, 0.01507234), (0.637667857, 5.41873801e-28), (0.5, 0.1036),
    (0.274991626, 2.22507386e-308), (0.18404189, 0.0484065), (0.23236988, 0.27542357),
    (1e-300, 0.352887403), (1.72864676e-60, 0.55301252),
]


def test_zero_width_spike_is_refused_quickly():
    import time

    from medial_cad import MedialAxisError

    t = time.perf_counter()
    with pytest.raises(MedialAxisError, match="closer than its samples can resolve"):
        partition(Shape("spike", _polygon(SPIKE)), options=STRICT)
    assert time.perf_counter() - t < 30


# long run face 3799 (thin_slivers): a 1 x 0.0048 parallelogram with 19 degree
# ends; both k = -1 flow switches land 8.9e-4 outside the face
SLIVER_3799 = [(0.4439840179703043, 1.891715857883193), (1.4439840179703043, 1.891715857883193),
               (1.4579110921477865, 1.8965094945045515), (0.4579110921477864, 1.8965094945045515)]


@pytest.mark.xfail(strict=True, reason="core/singularities.py: flow switch points of a thin sliver lie outside it")
def test_sliver_singularities_lie_inside_the_face():
    result = partition(Shape("sliver_3799", _polygon(SLIVER_3799)), options=STRICT)
    inside = shapely.contains_xy(result.boundary.polygon.buffer(1e-9), *result.singularities.positions.T)
    assert inside.all()


# long run face 9450 (polygon_with_holes, as an OCC face in a tilted plane):
# a rectangle with two circular holes and a pentagon hole near its right side
def _plate_9450():
    outer = _polygon([(1.1929474536699107, -0.9262101547186701), (2.1929474536699107, -0.9262101547186701),
                      (2.1929474536699107, -0.1673074598648997), (1.1929474536699107, -0.1673074598648997)])
    holes = ((Arc([1.3446842420413163, -0.5277797487192901], 0.04537542515043052, 1.6458874758772084,
                  -6.283185307179586),),
             (Arc([1.7796677852773044, -0.3986559277671059], 0.05402257882511792, 5.508911822569402,
                  -6.283185307179586),),
             _polygon([(2.1333832215874216, -0.6301511607395716), (2.1483910199091807, -0.7014162138863074),
                       (2.0852515914594325, -0.7377115908028349), (2.0312214803254873, -0.6888783142250015),
                       (2.060968463678523, -0.6224023126013487)]))
    return Shape("plate_9450", outer, holes)


@pytest.mark.cad
def test_three_holes_tilted_decompose_or_refuse():
    """(Fixed: _hole_cuts took a hole's loop from its first piece, which can
    be a split's and has no curve: IndexError.)"""
    pytest.importorskip("OCP")
    from medial_cad import Frame

    frame = Frame((43.97518036169586, 83.46702003933194, -44.899846071792425),
                  (0.6728335571107812, -0.3933467064247746, 0.6265567595760462),
                  (-0.2151867007253368, 0.7062555848015452, 0.6744610683853974))
    from tests.robustness.strategies import as_input

    run_face(as_input(_plate_9450(), "occ", frame).face, mesh=False)


# hypothesis, shrunk (polygon_with_holes at 40 examples): a thin wedge with
# micro-edges at the origin; a singularity lands outside the face
WEDGE = [(2.86102295e-06, 9.53679085e-01), (4.34875488e-04, 9.72268105e-01), (2.93598175e-01, 9.53674316e-07),
         (2.86102295e-06, 9.53674316e-07), (9.53674316e-07, 0.0), (0.0, 0.0), (1.90734863e-06, 4.76837158e-06)]


@pytest.mark.xfail(strict=True, reason="core/singularities.py: a singularity of a thin wedge lies outside it")
def test_wedge_singularities_lie_inside_the_face():
    run_face(Shape("wedge", _polygon(WEDGE)), mesh=False)
