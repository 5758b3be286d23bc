"""Failures the robustness runs found (issue 8), each kept as a test with
the face inline. Any marked ``xfail(strict=True)`` is open (the reason
names the stage and what must change): it starts passing when fixed, and
then the mark must go."""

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


# stage 2 (medial_graph._make_edges): the flare edge's first circumcentre
# refined onto a point 2e-3 outside the sliver whose right touching point is
# the 19 degree corner itself (r = 5.4e-3) and whose left one is 7e-6 from
# it on the other side: it passed the "touching points apart" filter (by
# 1.6e-6) though a convex corner is only ever touched at r = 0. (Fixed: edge
# points that touch a convex corner with r > 0 are dropped; both switches
# are inside.)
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
# micro-edges at the origin; a singularity lands outside the face. (Passes
# since stage 3 brackets D's crossing to the end, ``singularities._crossing``:
# the sliver's far end is a stage-2 point outside the face as described
# above, and regula falsi ended next to it; the crossing itself is inside.)
WEDGE = [(2.86102295e-06, 9.53679085e-01), (4.34875488e-04, 9.72268105e-01), (2.93598175e-01, 9.53674316e-07),
         (2.86102295e-06, 9.53674316e-07), (9.53674316e-07, 0.0), (0.0, 0.0), (1.90734863e-06, 4.76837158e-06)]


def test_wedge_singularities_lie_inside_the_face():
    run_face(Shape("wedge", _polygon(WEDGE)), mesh=False)


def _moved_by_restart(points_per_loop, shifts, reverse=None):
    """'' when the polygon face with its loops started ``shifts`` edges later
    (and reversed where ``reverse``) has the same singularities, to the long
    run's tolerance (1e-3 of the diagonal)."""
    face = Shape("face", _polygon(points_per_loop[0]), tuple(_polygon(h) for h in points_per_loop[1:]))
    moved = restarted(face, shifts, reverse or [False] * len(shifts))
    return same_singularities(partition(face, options=STRICT), partition(moved, options=STRICT), tol=1e-3)


# long run faces 20093 (spiky star) and 20125 (spiky star at 1e4): a flow
# switch in the sliver next to a junction whose touching point sits on a
# concave corner at the loop's first sample. Ψ is unwrapped from that
# sample, so D = Ψ(L) − Ψ(R) at the sliver's two ends came out on branches a
# loop's total turn apart, |D1 − D0| > π/2, and the switch went to the
# sliver's middle instead of the crossing (0.12 and 1 010 away: 5 % and 4 %
# of the diagonal)
FACE_20093 = [
    [(2.45263430169092, 1.3635135280811927), (1.7919688050770735, 1.4184621525278005),
     (1.7142370128599729, 1.9920779285573227), (1.2842412125994662, 1.4859569577438452),
     (0.7031673707869655, 1.2277908763617786), (1.1596420066211413, 0.8888531257968992),
     (1.0652374435119372, 0.2379659175981168), (1.6032031483651015, 0.6328673834983148),
     (1.9529446974446576, 0.3232234188277201), (1.9654353462540803, 0.8687035953728843)],
]
FACE_20125 = [
    [(23945.663568348667, 15390.723896455953), (20167.791381899875, 10721.718725706634),
     (18423.872912494546, 15608.366908802143), (18299.816023767722, 10287.146278672913),
     (13871.514181690585, 15203.47424412584), (16861.44040685703, 9276.742698039176),
     (10839.6780763212, 11200.994995377758), (15656.911083860045, 7559.7319667336915),
     (10179.026464030054, 5954.956662520896), (15651.428494049662, 5591.097117618445),
     (11214.844896214303, 2292.1161242254366), (17018.56646886806, 4447.069428759044),
     (15013.026201855904, -1350.0224758541299), (18415.643700172433, 3195.5814949274004),
     (19877.33272208879, -2487.4111920445484), (20044.26231398983, 3481.7822384594465),
     (24364.532208208275, -281.52784674341274), (22356.477672501558, 4168.449239325957),
     (27860.704291532275, 2514.1585171641145), (22501.6999922477, 6190.471746098493),
     (27743.54856082578, 6964.418313375175), (22753.887840793843, 7757.233702416304),
     (26772.41928180447, 10991.724868341462), (22080.684763747126, 9940.3047358976)],
]


@pytest.mark.parametrize("face, shift", [(FACE_20093, 7), (FACE_20125, 1)], ids=["face_20093", "face_20125"])
def test_switch_point_takes_d_on_one_branch_across_the_loop_start(face, shift):
    assert _moved_by_restart(face, [shift]) == ""


# long run face 20162 (rectangle, octagon and triangle holes, at 1e4): in one
# sliver the left touching point leaves a concave corner and the right one
# reaches another, so D along it is a step function. Regula falsi stalled
# on the step and, out of iterations, fell back to the sliver's middle in
# one numbering of the loops but not in the other (85.7 apart, 0.7 %)
FACE_20162 = [
    [(2853.6167167230396, -17392.495394586054), (12853.61671672304, -17392.495394586054),
     (12853.61671672304, -10931.756792009868), (2853.6167167230396, -10931.756792009868)],
    [(8155.174867314357, -13790.15306016445), (8354.375590246978, -13610.148566484391),
     (8622.514170375121, -13623.72235036209), (8802.51866405518, -13822.923073294713),
     (8788.944880177482, -14091.061653422854), (8589.744157244857, -14271.066147102914),
     (8321.605577116716, -14257.492363225214), (8141.601083436657, -14058.291640292591)],
    [(4311.380576271702, -14727.420805515678), (5027.03654995777, -15213.215839534354),
     (4248.497722622238, -15590.09457610724)],
]


def test_switch_point_brackets_a_step_in_d():
    assert _moved_by_restart(FACE_20162, [3, 6, 1]) == ""


def test_switch_point_of_a_step_lies_on_the_step():
    """The switch of a step in D is where the touching point leaves the
    corner: within 1e-7 of the diagonal of the same point found from the
    other numbering (the corner test's own tolerance is 1e-9 of a curve's
    length), not merely inside the long run's 1e-3."""
    face = Shape("face", _polygon(FACE_20162[0]), tuple(_polygon(h) for h in FACE_20162[1:]))
    a = partition(face, options=STRICT)
    b = partition(restarted(face, [3, 6, 1], [False] * 3), options=STRICT)
    assert same_singularities(a, b, tol=1e-7) == ""


# stage 2 (medial_refine.project / Boundary.closest_near never crossed a
# corner): an edge point near a concave corner whose hint sample lies on the
# curve after the corner got the corner itself as its touching point
# although the curve before it is nearer (its circle was not empty: by 1e-4
# of the diagonal). Its D was the corner's, so the flux landed one or more
# slivers away from the true switch, and which points were wrong depended on
# the samples, i.e. on where the loop starts. Long run faces 21093 (spiky
# star, 39.1 apart) and 21332 (random polygon, 46.4 apart) at 1e4. (Fixed:
# stage 2's touching points of edge points, edge ends and junctions, and
# stage 3's, are also searched across a concave corner, the nearer kept.)
FACE_21093 = [
    [(6624.253535168129, 8664.235922144078), (2606.575223527165, 6763.054071743996),
     (3508.6369652146423, 10987.82655631352), (621.5354018349635, 7365.788294108532),
     (-1286.717887986417, 12003.937431419949), (-1941.9912334351643, 6909.428091293372),
     (-4449.384470295126, 9534.868424668639), (-4167.377868095906, 5912.248951597678),
     (-7865.222757822829, 7082.417297250743), (-5330.438044297722, 4088.4961304271073),
     (-8734.809571267007, 2862.1287131485146), (-4475.127457636051, 1342.7924994953776),
     (-7548.091328482412, -1127.3876364412113), (-3142.8815640991197, -342.1052910082999),
     (-5251.0742822864295, -5296.836103760851), (-1566.589817830695, -1645.2042987340792),
     (-1312.0801571180732, -6114.749702522862), (290.289788464617, -2362.191881927637),
     (3232.808345870547, -6470.008054881275), (2261.932284562836, -1252.0946878612717),
     (6395.653113662421, -3421.5467815541288), (3658.369973028319, 622.922348048316),
     (9214.562075510827, 415.55822033102277), (4707.324595745078, 2117.6220564894697),
     (8374.171560471077, 4044.2671207811136), (3913.768639291723, 4674.095651314681)],
]
FACE_21332 = [
    [(14462.342823124905, -5365.133314271695), (11700.896411150774, -4920.040117681116),
     (14998.522727317704, -4929.070486861978), (17697.21341634062, -4581.028151889953),
     (17452.96200260495, -9538.282721441748), (14116.941415756164, -10592.87242921536),
     (14168.21586855649, -10820.620579113645), (13501.175039379214, -9747.7088978448),
     (13426.813268414408, -9153.136794278606), (13289.975686266942, -8100.2625458620805)],
]


@pytest.mark.parametrize("face, shift", [(FACE_21093, 5), (FACE_21332, 1)], ids=["face_21093", "face_21332"])
def test_touching_points_near_concave_corners_do_not_depend_on_the_loop_start(face, shift):
    assert _moved_by_restart(face, [shift]) == ""


# long run face 20018 (rectangle with a hexagon and a triangle hole at 1e-3,
# as an OCC face in a tilted plane): the loops OCC hands back, mapped to the
# flat frame, differ from the flat face's by 1e-17 and are sampled and
# triangulated differently; one junction's cluster then has no sample on the
# curve before the triangle's 300 degree corner, Gauss–Newton solves for a
# circle through the corner, and that circle is not empty (by 1.1e-4 of the
# diagonal). The flat face has a +1 switch and a -1 junction 6e-6 apart
# there, the OCC face neither: types [1, -1, -1] against [-1]. (Fixed with
# the concave corner projection above.)
FACE_20018 = [
    [(0.0014462425508650664, 0.0007389390788694211), (0.0024462425508650666, 0.0007389390788694211),
     (0.0024462425508650666, 0.00135256718167655), (0.0014462425508650664, 0.00135256718167655)],
    [(0.0018863470054062573, 0.0012158527425406586), (0.0019492697614998831, 0.0013240713904398745),
     (0.0020744512377906203, 0.0013236880091362707), (0.0021367099579877318, 0.0012150859799334507),
     (0.002073787201894106, 0.0011068673320342348), (0.001948605725603369, 0.0011072507133378388)],
    [(0.0023701173259893012, 0.0010655239670636983), (0.002259793484474182, 0.0010868096835929377),
     (0.002333389376483817, 0.0011717100747234996)],
]
FACE_20018_FROM_OCC = [
    [(0.001446242550857608, 0.0007389390788755366), (0.0024462425508619736, 0.0007389390788746152),
     (0.0024462425508680196, 0.0013525671816826301), (0.0014462425508646405, 0.001352567181679059)],
    [(0.0018863470054042882, 0.0012158527425388446), (0.0019492697614977817, 0.001324071390446654),
     (0.0020744512377973592, 0.0013236880091240695), (0.002136709957993163, 0.0012150859799228179),
     (0.0020737872018961124, 0.0011068673320463662), (0.0019486057256005852, 0.0011072507133353465)],
    [(0.0023701173259889517, 0.0010655239670766098), (0.002259793484476527, 0.001086809683592377),
     (0.002333389376484444, 0.001171710074714752)],
]


def _face(points_per_loop):
    return Shape("face", _polygon(points_per_loop[0]), tuple(_polygon(h) for h in points_per_loop[1:]))


def test_junction_next_to_a_concave_corner_does_not_depend_on_rounding():
    flat = partition(_face(FACE_20018), options=STRICT)
    from_occ = partition(_face(FACE_20018_FROM_OCC), options=STRICT)
    assert same_singularities(flat, from_occ, tol=1e-3) == ""


def test_medial_circles_are_empty():
    """Every medial point's circle holds no boundary point (to 1e-6 of the
    diagonal): the stage-2 invariant the failures above break."""
    for points in (FACE_20018_FROM_OCC, FACE_21093, FACE_21332):
        result = partition(_face(points), options=STRICT)
        b, axis = result.boundary, result.singularities.medial_axis
        ring = shapely.Polygon(points[0], points[1:]).boundary
        for e in axis.edges:
            assert np.all(e.radius - shapely.distance(ring, shapely.points(e.points)) <= 1e-6 * b.diagonal)
        for v in axis.vertices:
            assert v.radius - shapely.distance(ring, shapely.Point(v.position)) <= 1e-6 * b.diagonal


# long run faces 21738 (an 11-gon at 1e-3) and 21882 (a rectangle with a
# pentagon and two circular holes): a −1 and a +1 close together on one
# medial edge, where D crosses π/4 + jπ/2 and steps back as a touching point
# reaches or leaves a concave corner. With an edge point between the two
# crossings each was a sliver's flux; with none, the sliver's flux was 0 and
# the pair was gone (types [1, -1, -1, -1] against [-1, -1]); the slivers
# are now cut at their steps
FACE_21738 = [
    [(0.0006382328042204367, 0.0004202126708008217), (0.0007557665522127142, 0.0007986990102162436),
     (0.0007823972323215209, 0.0007623437273493504), (0.0010695488352759912, 0.00025149666142408546),
     (0.0013044758746679377, 0.0006573370532486943), (0.0014981419541006142, 0.0008137364403388764),
     (0.0013191223045878383, 0.00034354353035768266), (0.00140634291351987, 0.00020870209075573944),
     (0.0011318435216844227, 9.281168658888483e-05), (0.0009894910881500473, -4.977332633349385e-05),
     (0.000964690541345797, 0.00018187317150316975)],
]


def test_a_pair_of_switches_in_one_sliver_is_found():
    assert _moved_by_restart(FACE_21738, [1]) == ""
    assert sorted(partition(_face(FACE_21738), options=STRICT).singularities.types.tolist()) == [-1, -1, -1, 1]


def _plate_21882():
    outer = _polygon([(0.9686169382092524, 1.5427720611081273), (1.9686169382092524, 1.5427720611081273),
                      (1.9686169382092524, 2.5381516122549774), (0.9686169382092524, 2.5381516122549774)])
    holes = (_polygon([(1.3522268583257817, 2.1733472228632973), (1.3856178019031689, 2.072966131586555),
                       (1.300468079955232, 2.0101899939936207), (1.2144517140814168, 2.07177329855549),
                       (1.2464403983305896, 2.172610011507196)]),
             (Arc([1.3582170156110702, 1.7083049912546335], 0.0372453525426518, 2.714581157999575,
                  -6.283185307179586),),
             (Arc([1.7742066524777766, 2.086722295727055], 0.07732918817734985, 3.9614226765791916,
                  -6.283185307179586),))
    return Shape("plate_21882", outer, holes)


def test_a_pair_of_switches_next_to_a_corner_contact_is_found():
    # the pentagon's corner at its loop's start and a circle hole: the +1 is
    # a smooth crossing, the -1 the step where the touching point leaves the corner
    face = _plate_21882()
    moved = restarted(face, [2, 7, 2, 2], [False] * 4)
    assert same_singularities(partition(face, options=STRICT), partition(moved, options=STRICT), tol=1e-3) == ""


# from the long runs of 2026-12-14: loops started elsewhere gave other
# singularities (stage-2 touching points clamped onto concave corners, or
# edge points touching convex ones; all pass since both are fixed): each
# face with the shifts of its loops that the run used
RESTARTS = [
    # face 21383: thin_slivers, scale 1, loops started [7] curves later
    (21383, [7], [[("L", [1.2163679772065525, 1.6814069513266188], [2.2163679772065525, 1.6814069513266188]),
      ("L", [2.2163679772065525, 1.6814069513266188], [2.160996835138187, 1.6969877042199726]),
      ("L", [2.160996835138187, 1.6969877042199726], [1.1609968351381867, 1.6969877042199726]),
      ("L", [1.1609968351381867, 1.6969877042199726], [1.2163679772065525, 1.6814069513266188])]]),
    # face 21538: polygon_with_holes, scale 10000, loops started [5, 2, 7] curves later
    (21538, [5, 2, 7], [[("L", [-698.5873749195314, 7687.475789725008], [-1118.4117185798382, 8790.050336607299]),
      ("L", [-1118.4117185798382, 8790.050336607299], [2620.098066143258, 8982.033082398724]),
      ("L", [2620.098066143258, 8982.033082398724], [3841.191559504529, 8906.923052955666]),
      ("L", [3841.191559504529, 8906.923052955666], [7637.998103260181, 4206.354681523763]),
      ("L", [7637.998103260181, 4206.354681523763], [7825.810851785773, 4995.665914634242]),
      ("L", [7825.810851785773, 4995.665914634242], [7156.229145885834, 1885.149655481463]),
      ("L", [7156.229145885834, 1885.149655481463], [6882.202539418426, 2220.52593511979]),
      ("L", [6882.202539418426, 2220.52593511979], [2348.4730003967593, 64.53574030868663]),
      ("L", [2348.4730003967593, 64.53574030868663], [-1489.6484082322092, -950.807010941932]),
      ("L", [-1489.6484082322092, -950.807010941932], [730.337506716322, 5695.6275918166]),
      ("L", [730.337506716322, 5695.6275918166], [-698.5873749195314, 7687.475789725008])],
     [("L", [1670.9940617252482, 5402.014958567653], [3192.789831680359, 5464.92461811434]),
      ("L", [3192.789831680359, 5464.92461811434], [2486.3733100136646, 4115.55599218817]),
      ("L", [2486.3733100136646, 4115.55599218817], [1670.9940617252482, 5402.014958567653])],
     [("A", [1719.9184606767535, 6889.254545579179], 882.0431927420591, 2.6834127524499074, -6.283185307179586)]]),
    # face 143: thin_slivers, scale 10000, loops started [4, 6] curves later
    (143, [4, 6], [[("L", [-4525.713901872841, -15345.19610511607], [5474.286098127159, -15345.19610511607]),
      ("L", [5474.286098127159, -15345.19610511607], [5474.286098127159, -8311.273102543653]),
      ("L", [5474.286098127159, -8311.273102543653], [-4525.713901872841, -8311.273102543653]),
      ("L", [-4525.713901872841, -8311.273102543653], [-4525.713901872841, -15345.19610511607])],
     [("A", [2136.513957528141, -13117.155670152682], 2192.6067627293014, 5.541966937825317, -6.283185307179586)]]),
    # face 381: spiky_star, scale 10000, loops started [1] curves later
    (381, [1], [[("L", [11166.028047434002, -655.0203972475931], [15983.756276176216, -2029.7981442451398]),
      ("L", [15983.756276176216, -2029.7981442451398], [11676.094205350684, -4918.618126963002]),
      ("L", [11676.094205350684, -4918.618126963002], [16265.390594560455, -3802.0248780061547]),
      ("L", [16265.390594560455, -3802.0248780061547], [13110.98526454713, -9125.86121948436]),
      ("L", [13110.98526454713, -9125.86121948436], [18157.7791809502, -4996.477802080066]),
      ("L", [18157.7791809502, -4996.477802080066], [17654.401975399483, -9574.885648255377]),
      ("L", [17654.401975399483, -9574.885648255377], [19911.911150659194, -5798.33814871442]),
      ("L", [19911.911150659194, -5798.33814871442], [22129.523372841457, -9544.19690161146]),
      ("L", [22129.523372841457, -9544.19690161146], [21982.98415454973, -5292.37486451886]),
      ("L", [21982.98415454973, -5292.37486451886], [25801.593939191567, -6576.118860034596]),
      ("L", [25801.593939191567, -6576.118860034596], [23210.77437110403, -3615.96781040645]),
      ("L", [23210.77437110403, -3615.96781040645], [27754.328137464832, -3059.995540838676]),
      ("L", [27754.328137464832, -3059.995540838676], [24006.679546529842, -1034.1426063939493]),
      ("L", [24006.679546529842, -1034.1426063939493], [28782.342594478683, 1630.5048011642987]),
      ("L", [28782.342594478683, 1630.5048011642987], [22384.228544372854, 169.2583162405017]),
      ("L", [22384.228544372854, 169.2583162405017], [25092.049620933944, 5411.496486593493]),
      ("L", [25092.049620933944, 5411.496486593493], [21491.448670783677, 2084.841035721519]),
      ("L", [21491.448670783677, 2084.841035721519], [21166.888396083417, 7283.766001751182]),
      ("L", [21166.888396083417, 7283.766001751182], [18827.54441834251, 2793.819380520117]),
      ("L", [18827.54441834251, 2793.819380520117], [16578.54626819044, 7018.272787058872]),
      ("L", [16578.54626819044, 7018.272787058872], [17240.881422420964, 1848.3165892094155]),
      ("L", [17240.881422420964, 1848.3165892094155], [12255.301480800641, 3931.439616592117]),
      ("L", [12255.301480800641, 3931.439616592117], [15889.276160693107, -242.874370100051]),
      ("L", [15889.276160693107, -242.874370100051], [11166.028047434002, -655.0203972475931])]]),
    # face 258: polygon_with_holes, scale 1, loops started [3, 2, 5, 2] curves later
    (258, [3, 2, 5, 2], [[("L", [-1.1515092097931052, -0.3367754629527534], [-0.21489760702710659, -0.04626462741655757]),
      ("L", [-0.21489760702710659, -0.04626462741655757], [-0.3291903728309393, 0.45384472807598275]),
      ("L", [-0.3291903728309393, 0.45384472807598275], [-0.7465870674633011, 0.9772711093694396]),
      ("L", [-0.7465870674633011, 0.9772711093694396], [-1.733052700150142, 1.1016929818155732]),
      ("L", [-1.733052700150142, 1.1016929818155732], [-1.6826128591516123, 0.2933283235063951]),
      ("L", [-1.6826128591516123, 0.2933283235063951], [-1.1515092097931052, -0.3367754629527534])],
     [("A", [-0.6212473134277383, 0.4725690709837722], 0.14360064900391445, 2.5479088620564903, -6.283185307179586)],
     [("L", [-0.7964181571420501, 0.3689983372876827], [-0.7449875885669808, 0.18558826641792986]),
      ("L", [-0.7449875885669808, 0.18558826641792986], [-0.856316921164294, 0.031023919999231264]),
      ("L", [-0.856316921164294, 0.031023919999231264], [-1.0465728967836911, 0.021695403422946014]),
      ("L", [-1.0465728967836911, 0.021695403422946014], [-1.1724888852691338, 0.16462727993807658]),
      ("L", [-1.1724888852691338, 0.16462727993807658], [-1.139247579073007, 0.35218893124979334]),
      ("L", [-1.139247579073007, 0.35218893124979334], [-0.9718803597600674, 0.443142608359941]),
      ("L", [-0.9718803597600674, 0.443142608359941], [-0.7964181571420501, 0.3689983372876827])],
     [("L", [-1.3055514038258242, 0.8527012620915331], [-1.3772139511354289, 0.8505898833236513]),
      ("L", [-1.3772139511354289, 0.8505898833236513], [-1.4013669366498565, 0.9180925639959225]),
      ("L", [-1.4013669366498565, 0.9180925639959225], [-1.344631755317952, 0.9619228937509986]),
      ("L", [-1.344631755317952, 0.9619228937509986], [-1.285414499382519, 0.9215088466054802]),
      ("L", [-1.285414499382519, 0.9215088466054802], [-1.3055514038258242, 0.8527012620915331])]]),
    # face 554: polygon_with_holes, scale 0.001, loops started [6, 7, 3, 7] curves later
    (554, [6, 7, 3, 7], [[("L", [-0.00024672408985981423, 0.0015056934746091992], [-0.000353010413058866, 0.0012820428624199342]),
      ("L", [-0.000353010413058866, 0.0012820428624199342], [-0.0006112794063552571, 0.0006508291622612579]),
      ("L", [-0.0006112794063552571, 0.0006508291622612579], [-0.00025045899733672927, 0.00010845411083428079]),
      ("L", [-0.00025045899733672927, 0.00010845411083428079], [0.00012193333744229767, 0.000195728236654271]),
      ("L", [0.00012193333744229767, 0.000195728236654271], [0.0006722667591163053, 3.446805154982025e-05]),
      ("L", [0.0006722667591163053, 3.446805154982025e-05], [0.0009201758236503975, 0.0005414943952863373]),
      ("L", [0.0009201758236503975, 0.0005414943952863373], [0.0011152957286011496, 0.001183537511216811]),
      ("L", [0.0011152957286011496, 0.001183537511216811], [0.0007698618462391267, 0.001599466666404732]),
      ("L", [0.0007698618462391267, 0.001599466666404732], [0.00013641767394782325, 0.0016729498208969949]),
      ("L", [0.00013641767394782325, 0.0016729498208969949], [-0.00024672408985981423, 0.0015056934746091992])],
     [("L", [0.0008948496875619686, 0.0009718861024064136], [0.0008985152207194535, 0.0010330088753319094]),
      ("L", [0.0008985152207194535, 0.0010330088753319094], [0.0009577791442433828, 0.0010484107217140868]),
      ("L", [0.0009577791442433828, 0.0010484107217140868], [0.000990740730130361, 0.000996806813342281]),
      ("L", [0.000990740730130361, 0.000996806813342281], [0.0009518481870076827, 0.0009495119976339926]),
      ("L", [0.0009518481870076827, 0.0009495119976339926], [0.0008948496875619686, 0.0009718861024064136])],
     [("L", [0.0004434407976698586, 0.0004964261674526096], [0.0004203971487310458, 0.0006614487651152415]),
      ("L", [0.0004203971487310458, 0.0006614487651152415], [0.0005517890860359772, 0.0007639164493234596]),
      ("L", [0.0005517890860359772, 0.0007639164493234596], [0.0007062246722797213, 0.0007013615358690459]),
      ("L", [0.0007062246722797213, 0.0007013615358690459], [0.0007292683212185341, 0.000536338938206414]),
      ("L", [0.0007292683212185341, 0.000536338938206414], [0.0005978763839136027, 0.00043387125399819575]),
      ("L", [0.0005978763839136027, 0.00043387125399819575], [0.0004434407976698586, 0.0004964261674526096])],
     [("A", [0.00025408323274882184, 0.0006822208685065106], 9.979591175160278e-05, 1.720984917401826, -6.283185307179586)]]),
    # face 26: polygon_with_holes, scale 0.001, loops started [6, 2, 5] curves later
    (26, [6, 2, 5], [[("L", [-0.0005852136568208178, -0.00012274945310617618], [-0.00040331776269220213, 0.00013759966582578055]),
      ("L", [-0.00040331776269220213, 0.00013759966582578055], [-0.0005055661258407708, -0.00021098485347542315]),
      ("L", [-0.0005055661258407708, -0.00021098485347542315], [-0.0004880193340897042, -0.00027442410174792454]),
      ("L", [-0.0004880193340897042, -0.00027442410174792454], [-0.0001969868494091922, -0.00019050955807091723]),
      ("L", [-0.0001969868494091922, -0.00019050955807091723], [-3.2465330111953366e-05, -1.170316098013499e-05]),
      ("L", [-3.2465330111953366e-05, -1.170316098013499e-05], [0.00018666318721863296, 0.00012589232916469014]),
      ("L", [0.00018666318721863296, 0.00012589232916469014], [0.0001719519375399061, -9.584727637166083e-05]),
      ("L", [0.0001719519375399061, -9.584727637166083e-05], [0.00010290401253926825, -0.0004876676858722731]),
      ("L", [0.00010290401253926825, -0.0004876676858722731], [0.00015908619017175195, -0.0005844757032307767]),
      ("L", [0.00015908619017175195, -0.0005844757032307767], [-0.00022553868975907934, -0.0006224571829997303]),
      ("L", [-0.00022553868975907934, -0.0006224571829997303], [-0.0005109240100461506, -0.0007572106041572492]),
      ("L", [-0.0005109240100461506, -0.0007572106041572492], [-0.0005695115670976265, -0.0003182498457684167]),
      ("L", [-0.0005695115670976265, -0.0003182498457684167], [-0.0005761236182336145, -0.0002704866119905493]),
      ("L", [-0.0005761236182336145, -0.0002704866119905493], [-0.0005852136568208178, -0.00012274945310617618])],
     [("L", [3.177304889839165e-05, -0.0005176411046176474], [-7.255928696226757e-06, -0.0004684447605189818]),
      ("L", [-7.255928696226757e-06, -0.0004684447605189818], [5.486384386384755e-05, -0.00045924284648764143]),
      ("L", [5.486384386384755e-05, -0.00045924284648764143], [3.177304889839165e-05, -0.0005176411046176474])],
     [("L", [-0.00042470746112822087, -0.0004202041047716395], [-0.00032202905759247977, -0.00043403021083467493]),
      ("L", [-0.00032202905759247977, -0.00043403021083467493], [-0.00038534201844635707, -0.000516039263685139]),
      ("L", [-0.00038534201844635707, -0.000516039263685139], [-0.00042470746112822087, -0.0004202041047716395])]]),
]


@pytest.mark.parametrize("index, shifts, loops", RESTARTS, ids=[f"face_{f[0]}" for f in RESTARTS])
def test_restart_failures_of_the_long_run(index, shifts, loops):
    face = Shape(f"face_{index}", _loop(loops[0]), tuple(_loop(h) for h in loops[1:]))
    moved = restarted(face, shifts, [False] * len(shifts))
    assert same_singularities(partition(face, options=STRICT), partition(moved, options=STRICT), tol=1e-3) == ""


OUTSIDE = [
    # face 21212: simple_polygon, scale 10000, loops started [3] curves later
    (21212, [3], [[("L", [-4412.570153744975, 19169.252777726644], [-3000.5375991177584, 20770.439030598616]),
      ("L", [-3000.5375991177584, 20770.439030598616], [916.1803052557116, 18272.151909731267]),
      ("L", [916.1803052557116, 18272.151909731267], [737.6033144395678, 18278.467222010957]),
      ("L", [737.6033144395678, 18278.467222010957], [-1598.3625864802843, 19767.422174208034]),
      ("L", [-1598.3625864802843, 19767.422174208034], [-3471.3963622309984, 19019.089657620993]),
      ("L", [-3471.3963622309984, 19019.089657620993], [-4072.741928536403, 16766.417734280556]),
      ("L", [-4072.741928536403, 16766.417734280556], [-2844.4708695706245, 14937.665458545365]),
      ("L", [-2844.4708695706245, 14937.665458545365], [-1679.319742832511, 12922.306930484889]),
      ("L", [-1679.319742832511, 12922.306930484889], [-6222.827164279859, 14382.29801316138]),
      ("L", [-6222.827164279859, 14382.29801316138], [-4602.316475636204, 18942.184019446777]),
      ("L", [-4602.316475636204, 18942.184019446777], [-4412.570153744975, 19169.252777726644])]]),
]


@pytest.mark.parametrize("index, shifts, loops", OUTSIDE, ids=[f"face_{f[0]}" for f in OUTSIDE])
def test_switch_outside_the_face(index, shifts, loops):
    # long run face 21212 (random polygon at 1e4): a switch outside the face
    # (fixed with the convex corner filter above)
    run_face(Shape(f"face_{index}", _loop(loops[0]), tuple(_loop(h) for h in loops[1:])), mesh=False)


# long run face 403 (short_edges at 1e-3 scale): written to STEP and read
# back, OCC's reader drops the 9.5e-7 edge and leaves its neighbours 9.4e-8
# apart, closed within their shared vertex's tolerance (1.5e-7) — the CLI
# refused the read-back face as an open loop, then could not place a split
# end on the edge it came from
FACE_403 = [(-0.0020821032596725518, 7.366959604657207e-06), (-0.0002123715717149776, 0.00013539594682807703),
            (-0.00021332592354435373, 0.00013542454403480826), (-0.0013394241414271986, 0.0007417795859823928),
            (-0.001339884691850939, 0.000740423283659759)]


def test_a_step_file_whose_reader_dropped_a_tiny_edge_partitions(tmp_path):
    from medial_cad.cad.build import as_occ_face
    from medial_cad.cad.step import write_step
    from medial_cad.cli import main

    src = tmp_path / "in.step"
    write_step(as_occ_face(Shape("short_edges_403", _polygon(FACE_403))), str(src))
    out = []
    for run in (1, 2):
        step, report = tmp_path / f"out{run}.step", tmp_path / f"out{run}.json"
        assert main(["partition", str(src), "-o", str(step), "--report", str(report), "--reproducible"]) == 0
        # the report names its output file: the same name in both
        out.append((step.read_bytes(), report.read_bytes().replace(f"out{run}".encode(), b"out")))
    assert out[0] == out[1]
