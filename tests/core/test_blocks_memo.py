"""The memory of block builds: a graph's nodes keep the arrays their
splits give (so the split segments made with them are found again), and
builds from remembered parts give the blocks fresh ones would."""

import math

import numpy as np

from medial_cad.core import blocks, jit, shapes
from medial_cad.core.boundary import Boundary
from medial_cad.core.geometry import Arc, Nurbs
from medial_cad.core.decompose import decompose
from medial_cad.core.medial import medial_axis
from medial_cad.core.singularities import locate_singularities


def _recorded(name):
    """(shape, singularities, the split sets of one decomposition's builds)."""
    shape = [s for s in shapes.paper_set() if s.name == name][0]
    sing = locate_singularities(medial_axis(shape.boundary()))
    calls, orig = [], blocks._blocks_from_splits

    def record(b, splits, s, nq):
        calls.append((tuple(splits), nq))
        return orig(b, splits, s, nq)

    blocks._blocks_from_splits = record
    try:
        decompose(sing, strict=False)
    finally:
        blocks._blocks_from_splits = orig
    return shape, sing, calls


def _same(a, b):
    assert len(a) == len(b)
    for x, y in zip(a, b):
        for px, py in zip((x.pieces,) + x.holes, (y.pieces,) + y.holes):
            assert [(p.points.tobytes(), p.intervals, p.split) for p in px] == \
                   [(p.points.tobytes(), p.intervals, p.split) for p in py]
        for f in ("corner_points", "corner_angles", "corner_quads", "singularities"):
            assert getattr(x, f).tobytes() == getattr(y, f).tobytes()
        assert x.area == y.area and x.polygon.wkb == y.polygon.wkb


def test_node_arrays_are_the_splits_own():
    b = shapes.rectangle(10, 4).boundary()
    g = blocks._Graph(b, [])
    odd = np.frombuffer(np.array([1.0, 2.0]).tobytes(), dtype=np.dtype("<f8"))  # float64, another instance
    u = g._node(odd, None)
    v = g._node([3, 4], None)
    w = g._node(np.array([5, 6]), None)  # integers: converted
    assert g.node_xy[u] is odd
    assert g.node_xy[v].dtype == np.float64 and g.node_xy[v].tolist() == [3.0, 4.0]
    assert g.node_xy[w].dtype == np.float64 and g.node_xy[w].tolist() == [5.0, 6.0]


def test_segments_are_found_again_and_builds_repeat():
    was = jit.enabled()
    try:
        for on in (True, False):
            jit.enabled(on)
            for name in ("two_element_aerofoil", "plate_with_holes", "pinched_rectangle"):
                shape, sing, calls = _recorded(name)
                b, fresh = shape.boundary(), shape.boundary()
                for sp, nq in calls:
                    first = blocks._blocks_from_splits(b, sp, sing, nq)
                    made, orig = [], blocks._segment
                    blocks._segment = lambda *a, made=made, orig=orig: made.append(a) or orig(*a)
                    try:
                        again = blocks._blocks_from_splits(b, sp, sing, nq)
                    finally:
                        blocks._segment = orig
                    assert not made  # the same splits again: every segment remembered
                    _same(first, again)
                    _same(first, blocks._blocks_from_splits(fresh, sp, sing, nq))
    finally:
        jit.enabled(was)


def _reference_angle(arrive, leave):
    """block_outline._corners' angle at a node, as it was written."""
    turn = math.atan2(arrive[0] * leave[1] - arrive[1] * leave[0], float(arrive @ leave))
    angle = math.pi - turn
    return 2 * math.pi if angle <= 1e-9 else angle


def test_node_angles_remembered_are_the_angles():
    from medial_cad.core.block_outline import _node_angle

    rng = np.random.default_rng(3)
    turns = {}
    dirs = [d / np.linalg.norm(d) for d in rng.normal(size=(40, 2))]
    dirs += [np.array([1.0, 0.0]), np.array([-1.0, 0.0]), np.array([0.0, -0.0])]
    for d in dirs:
        d.setflags(write=False)
    for _ in range(2):  # made, then found again
        for a in dirs:
            for c in dirs[::3] + [-a]:
                assert _node_angle(turns, a, c) == _reference_angle(a, c)
    assert turns
    loose = np.array([0.6, 0.8])  # writeable: not remembered (its values could change)
    n = len(turns)
    assert _node_angle(turns, loose, dirs[0]) == _reference_angle(loose, dirs[0]) and len(turns) == n
    loose[:] = [0.8, -0.6]
    assert _node_angle(turns, loose, dirs[0]) == _reference_angle(loose, dirs[0])


def test_inside_remembered_is_contains_xy():
    import shapely

    from medial_cad.core.block_outline import _inside

    b = shapes.rectangle(10, 4).boundary()
    square = shapely.Polygon([(0, 0), (2, 0), (2, 2), (0, 2)])
    pts = np.array([[1.0, 1.0], [3.0, 1.0], [2.0, 1.0], [0.5, 1.5]])
    want = np.nonzero(shapely.contains_xy(square, pts[:, 0], pts[:, 1]))[0]
    got = _inside(b, square, pts)
    assert got.tolist() == want.tolist() == [0, 3] and not got.flags.writeable
    assert _inside(b, square, pts) is got  # found again
    pts[1] = [1.5, 0.5]  # the same array with other points: asked again
    assert _inside(b, square, pts).tolist() == [0, 1, 3]
    other = shapely.Polygon([(0, 0), (2, 0), (2, 2), (0, 2)])  # an equal polygon of its own
    assert _inside(b, other, pts).tolist() == [0, 1, 3]


def test_half_edge_angles_and_greens_are_their_pieces():
    from medial_cad.core.block_pieces import _green

    for name in ("two_element_aerofoil", "plate_with_holes", "pinched_rectangle", "annulus"):
        shape, sing, calls = _recorded(name)
        b = shape.boundary()
        for splits, _ in calls + calls:  # made, then remembered
            g = blocks._Graph(b, list(splits))
            # trace's angles as it made them from the half-edges
            depart = [math.atan2(hf[2][1], hf[2][0]) for hf in g.half]
            back_of = [math.atan2(-hf[3][1], -hf[3][0]) for hf in g.half]
            assert g.depart_angle == depart and g.back_angle == back_of
            # the areas' Green integrals as _blocks_from_splits asked for them
            for cycle in g.trace():
                pieces = [g.half[h][4] for h in cycle]
                want = sum(_green(b.curves[c], t0, t1) for pc in pieces for c, t0, t1 in pc.intervals)
                assert sum(x for h in cycle for x in g.greens[h]) == want
            assert [math.copysign(1, x) for x in g.depart_angle + g.back_angle] == \
                   [math.copysign(1, x) for x in depart + back_of]


def test_boundary_halves_remembered_are_made_ones():
    from medial_cad.core.block_pieces import _boundary_piece

    for name in ("two_element_aerofoil", "plate_with_holes", "annulus"):
        shape, sing, calls = _recorded(name)
        b = shape.boundary()
        for splits, _ in calls + calls:
            g = blocks._Graph(b, list(splits))
            for u, v, depart, arrive, piece in g.half:
                if not piece.on_boundary:
                    continue
                # as _build made them before they were remembered
                n = sum(1 for x in g.boundary_nodes.values() if x[2] == g.boundary_nodes[u][2])
                intervals = tuple(g._intervals(g.boundary_nodes[u][:2], g.boundary_nodes[v][:2], full=n == 1))
                pts, d0, d1, _ = _boundary_piece(b, intervals)
                assert piece.intervals == intervals and piece.points is pts
                assert np.asarray(d0, float).tobytes() == depart.tobytes()
                assert np.asarray(d1, float).tobytes() == arrive.tobytes()


def test_boundary_halves_keep_the_sign_of_a_zero():
    b = shapes.rectangle(10, 4).boundary()
    g = blocks._Graph(b, [])
    c = next(i for i, t0 in enumerate(b.curve_t0) if t0 == 0.0)
    t1 = float(b.curve_t1[c])
    pos = g._boundary_half((c, 0.0), (c, 0.5 * t1), False)
    neg = g._boundary_half((c, -0.0), (c, 0.5 * t1), False)
    assert math.copysign(1, pos[0].intervals[0][1]) == 1 and math.copysign(1, neg[0].intervals[0][1]) == -1
    assert g._boundary_half((c, -0.0), (c, 0.5 * t1), False) is neg


def test_one_point_located_as_boundary_locate():
    from medial_cad.core.block_pieces import _locate_one

    rng = np.random.default_rng(59)
    was = jit.enabled()
    try:
        for on in (True, False):
            jit.enabled(on)
            faces = [[s for s in shapes.paper_set() if s.name == name][0].boundary()
                     for name in ("two_element_aerofoil", "ellipse", "plate_with_holes", "l_shape")]
            # an arc beside a NURBS curve (the curve table's arcs among other curves)
            faces.append(Boundary.from_loops([Arc(np.array([0.0, 0.0]), 1.0, 0.0, math.pi),
                                              Nurbs(np.array([0, 0, 0, 1, 1, 1.0]),
                                                    np.array([[-1.0, 0.0], [0.0, -0.7], [1.0, 0.0]]), 2)]))
            for b in faces:
                for c, crv in enumerate(b.curves):
                    ts = rng.uniform(crv.t0, crv.t1, 25).tolist() + [crv.t0, crv.t1, float(b.param[b.curve == c][1])]
                    for t in ts:
                        assert _locate_one(b, c, t) == float(b.locate([c], [t])[1][0])
    finally:
        jit.enabled(was)
