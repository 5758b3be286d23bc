"""Long-run faces (issue 8) whose result hung on a tie that rounding broke:
a cross half-way between two matchings, an arc end equally near both
ways, a closed curve's wrap-around sample segment. Each face is kept with
the mechanism's own known-answer test."""

import math

import numpy as np
import pytest

from medial_cad import Frame, partition
from medial_cad.core.boundary import Boundary
from medial_cad.core.crossfield import QUARTER
from medial_cad.core.curve_table import CurveTable
from medial_cad.core.geometry import Arc, Line
from medial_cad.core.shapes import Shape
from medial_cad.core.singularities import _settle_end_ties
from tests.robustness.invariants import STRICT, same_singularities
from tests.robustness.strategies import restarted


def _loop(items):
    return tuple(Line(*c[1:]) if c[0] == "L" else Arc(*c[1:]) for c in items)


def _shape(index, loops):
    return Shape(f"face_{index}", _loop(loops[0]), tuple(_loop(h) for h in loops[1:]))


# -- a cross half-way between two matchings ----------------------------------

@pytest.mark.parametrize("tie", [QUARTER / 2 - 1e-13, -QUARTER / 2, -QUARTER / 2 + 1e-12])
def test_an_end_tie_takes_the_wrap_that_leaves_its_sliver_no_flux(tie):
    # a sliver's flux is k = -(ρ_1 - ρ_0 + boundary turns)/(π/2); with ρ = 0
    # at the inner point and turns of -π/4 (last sliver) or +π/4 (first),
    # ρ_end = +π/4 gives k = 0 and -π/4 gives k = ±1, whichever way rounding
    # put the tie
    for rho, turns in ((np.array([0.0, tie]), np.array([-QUARTER / 2])),
                       (np.array([tie, 0.0]), np.array([QUARTER / 2]))):
        settled = _settle_end_ties(rho, turns)
        k = -(settled[1] - settled[0] + turns[0]) / QUARTER
        assert abs(k) < 1e-9
        assert np.max(np.abs(settled - rho)) in (0.0, pytest.approx(QUARTER))


def test_a_clear_end_is_left_alone():
    rho = np.array([0.1, -0.7])
    assert np.array_equal(_settle_end_ties(rho, np.array([0.3])), rho)


RESTARTED = [
    # long run face 7563: short_edges, scale 10000, input shapely
    (7563, [3], [[("L", [14899.844877147782, -10217.535291376109], [14993.226525007578, -10310.916939235905]),
      ("L", [14993.226525007578, -10310.916939235905], [24889.74510230212, -10310.916939235905]),
      ("L", [24889.74510230212, -10310.916939235905], [24899.84487714778, -10300.817164390248]),
      ("L", [24899.84487714778, -10300.817164390248], [24899.84487714778, -5860.816964843655]),
      ("L", [24899.84487714778, -5860.816964843655], [24899.32870292359, -5860.678922047439]),
      ("L", [24899.32870292359, -5860.678922047439], [14899.954133017107, -7912.1481736017195]),
      ("L", [14899.954133017107, -7912.1481736017195], [14899.844877147782, -7912.282116797531]),
      ("L", [14899.844877147782, -7912.282116797531], [14899.844877147782, -10217.535291376109])]]),
    # long run face 6407: thin_slivers, scale 1, input occ
    (6407, [2, 2], [[("L", [1.1771868356990818, -0.6303022680478461], [2.177186835699082, -0.6303022680478461]),
      ("L", [2.177186835699082, -0.6303022680478461], [2.177186835699082, -0.0916949240273568]),
      ("L", [2.177186835699082, -0.0916949240273568], [1.1771868356990818, -0.0916949240273568]),
      ("L", [1.1771868356990818, -0.0916949240273568], [1.1771868356990818, -0.6303022680478461])],
     [("A", [1.691795222421602, -0.5355441031172858], 0.09409245125244728, 2.7871297869801315, -6.283185307179586)]]),
]


@pytest.mark.parametrize("index, shifts, loops", RESTARTED, ids=[f"face_{f[0]}" for f in RESTARTED])
def test_restarted_long_run_faces_keep_their_singularities(index, shifts, loops):
    # 7563: a 45° chamfer's flares met its neighbours' circle at ρ = ±π/4 and
    # the renumbered face gained a -1 on each flare and a +1 at the vertex;
    # 6407: the circle's last sample segment was split backwards (towards
    # its start), so the renumbered thin gap never triangulated
    face = _shape(index, loops)
    moved = restarted(face, shifts, [False] * len(shifts))
    assert same_singularities(partition(face, options=STRICT), partition(moved, options=STRICT), tol=1e-3) == ""


# -- an arc end equally near both ways ---------------------------------------

def test_beyond_an_arc_with_its_antipode_on_it_the_search_keeps_the_hints_side():
    # a quarter arc of the unit circle from -135° to -45°; the point is
    # inside the circle on its axis at 90°: both ends are 135° away (the
    # antipode, -90°, is on the arc), so each end is a local closest point
    table = CurveTable([Arc(np.zeros(2), 1.0, -0.75 * math.pi, 0.5 * math.pi)])
    p = np.array([[0.0, 0.2], [0.0, 0.2]])
    assert table.closest(p, np.array([0, 0]), np.array([0.0, 1.0])).tolist() == [0.0, 1.0]
    assert table.closest(p, np.array([0, 0]), np.array([0.3, 0.7])).tolist() == [0.0, 1.0]
    # where the antipode is off the arc the distance falls monotonically to
    # the nearer end: that end from either hint (inside or outside the circle)
    for x in (0.2, 2.0):
        q = np.array([[x, 0.0], [x, 0.0]])
        assert table.closest(q, np.array([0, 0]), np.array([0.0, 1.0])).tolist() == [1.0, 1.0]
    # and beyond it on the far side, with the antipode on the arc, both ends
    q = np.array([[-0.3, 2.0], [-0.3, 2.0]])
    assert table.closest(q, np.array([0, 0]), np.array([0.0, 1.0])).tolist() == [0.0, 1.0]


FLAT = [
    # long run face 7600: lines_and_arcs, scale 1, input occ
    (7600, [7], [[("A", [0.35798485461984364, -0.41520907238162924], 0.09094906686716922, 2.423188378528908, 1.566138666844084),
      ("L", [0.2978053524903884, -0.4834011561411077], [0.40739726243337715, -0.5801159977207718]),
      ("A", [1.023970952981615, 0.11855121058065443], 0.9318256187892575, -2.293858261806595, 0.2862972603279865),
      ("L", [0.629799328100784, -0.7257992581056537], [1.4108300901543802, -1.0904110821975703]),
      ("A", [1.438806543657361, -1.0304830454329652], 0.06613661271235716, -2.007561001478607, 1.1520179663452383),
      ("L", [1.482179506652491, -1.0804113702805647], [1.689441817931104, -0.9003616573207959]),
      ("A", [1.395796676605671, -0.5623351773760964], 0.44776039370162896, -0.8555430351333694, 0.694983243327207),
      ("L", [1.8377979509018356, -0.6339190001882692], [1.871187129802839, -0.42775426851880327]),
      ("A", [1.5659791164902703, -0.37832464553725753], 0.30918476517820687, -0.16055979180616242, 1.4126881542432634),
      ("L", [1.6628472805169467, -0.08470622340335288], [0.861726148312001, 0.17959304186643477]),
      ("A", [0.8177495958744694, 0.046295109905620024], 0.14036479554831757, 1.252128362437101, 1.195312275425067),
      ("L", [0.7098657105757291, 0.13609122965569176], [0.5254076618665189, -0.08552247731473639]),
      ("L", [0.5254076618665189, -0.08552247731473639], [0.28951321588812917, -0.35534783740103093])]],
     ((-92.32785073362018, 38.81536975699868, 85.76648086540536), (0.6934375933454939, -0.5505388821862492, 0.46481312732788055),
      (-0.2017499149209594, 0.4709437304877359, 0.8587834270313327))),
    # long run face 1849: near_tangent_arcs, scale 1, input occ
    (1849, [1], [[("A", [1.3903889251849544, -1.1754280400951476], 0.21742708781636436, -3.107304558342023, 1.502220136299356),
      ("L", [1.3829352252083738, -1.3927273288030588], [1.9632440477457125, -1.3927273288030588]),
      ("A", [1.9557903477691319, -1.1754280400951476], 0.2174270878163644, -1.5365082315471261, 1.502220136299356),
      ("L", [2.173089636477043, -1.1828817400717282], [2.173089636477043, -1.020623510333567]),
      ("A", [1.9557903477691319, -1.0280772103101476], 0.2174270878163644, 0.03428809524777045, 1.502220136299356),
      ("L", [1.9632440477457125, -0.8107779216022365], [1.3829352252083738, -0.8107779216022365]),
      ("A", [1.3903889251849544, -1.0280772103101476], 0.2174270878163644, 1.6050844220426672, 1.502220136299356),
      ("L", [1.1730896364770431, -1.0206235103335672], [1.1730896364770431, -1.1828817400717282])]],
     ((22.3358419718207, -55.82715860409979, 57.22885525849122), (-0.0779806006853266, -0.6127196492161926, -0.7864436771830146),
      (0.4884558127570887, -0.711159077594662, 0.5056319662941827))),
]


@pytest.mark.parametrize("index, shifts, loops, frame", FLAT, ids=[f"face_{f[0]}" for f in FLAT])
def test_flat_long_run_faces_close_their_flux(index, shifts, loops, frame):
    # 7600: lines tangent to both ends of a fillet, a junction on their
    # axis: its projection from the fillet's start rounded onto the far end
    # and the vertex touched one line twice (Σk = -8 for -4)
    face = _shape(index, loops)
    result = partition(face, options=STRICT)
    assert result.index_sum == result.expected_index_sum


@pytest.mark.cad
@pytest.mark.parametrize("index, shifts, loops, frame", FLAT, ids=[f"face_{f[0]}" for f in FLAT])
def test_tilted_long_run_faces_keep_the_flat_singularities(index, shifts, loops, frame):
    # 1849: a rounded rectangle whose corner arcs turn 86°: the tilted face
    # gained a ± pair where ρ sat at π/4
    pytest.importorskip("OCP")
    from tests.robustness.strategies import as_input

    face = _shape(index, loops)
    frame = Frame(*frame)
    tilted = partition(as_input(face, "occ", frame).face, options=STRICT)
    flat = partition(face, options=STRICT)
    assert same_singularities(tilted, flat, tilted.boundary.frame, frame, tol=1e-3) == ""


# -- a closed curve's wrap-around segment --------------------------------------

def test_refining_a_circles_last_segment_splits_it_not_the_circle():
    circle = Arc(np.zeros(2), 1.0, 0.3, 2 * math.pi)
    b = Boundary.from_loops([circle], spacing=0.5)
    last = len(b.points) - 1
    assert b.next_sample[last] == 0
    t_last = b.param[last]
    finer = b.refined(np.array([last]))
    assert len(finer.points) == len(b.points) + 1
    added = np.setdiff1d(finer.param, b.param)
    assert added.tolist() == pytest.approx([0.5 * (t_last + 1.0)])
