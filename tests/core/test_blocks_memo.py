"""The memory of block builds: a graph's nodes keep the arrays their
splits give (so the split segments made with them are found again), and
builds from remembered parts give the blocks fresh ones would."""

import numpy as np

from medial_cad.core import blocks, jit, shapes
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
