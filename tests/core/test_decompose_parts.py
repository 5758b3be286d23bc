"""Step 1's shortcut for cuts that join two parts of the graph: such a cut
makes no new block, so the balance test it replaces (build the blocks, look
for new ones) always answered no."""

import numpy as np
import pytest

from medial_cad.core import decompose as dec
from medial_cad.core import shapes
from medial_cad.core.blocks import Split
from medial_cad.core.decompose import _joins_parts, _keeps_balance, _parts
from medial_cad.core.medial import medial_axis
from medial_cad.core.singularities import locate_singularities


def _on_loop(b, loop, point):
    """(curve, param) of the closest point of ``loop`` to ``point``."""
    best = None
    for c in np.nonzero(b.curve_loop == loop)[0]:
        crv = b.curves[c]
        t = np.linspace(crv.t0, crv.t1, 2001)
        d = np.linalg.norm(crv.evaluate(t) - point, axis=1)
        k = int(np.argmin(d))
        if best is None or d[k] < best[0]:
            best = (d[k], int(c), float(t[k]))
    return best[1], best[2]


def _cut(b, p, q, loop_p, loop_q):
    (cp, tp), (cq, tq) = _on_loop(b, loop_p, p), _on_loop(b, loop_q, q)
    return Split(np.array([b.curves[cp].evaluate(tp)[0], b.curves[cq].evaluate(tq)[0]]), (cp, tp), (cq, tq))


def test_annulus_parts_join_once():
    """Annulus (outer radius 40, inner 20): the loops are two parts until a
    radial cut joins them; a second radial cut then lies in one part."""
    b = shapes.annulus(20.0, 40.0).boundary()
    outer = int(b.curve_loop[np.argmax([np.linalg.norm(c.evaluate(c.t0)[0]) for c in b.curves])])
    inner = 1 - outer
    loops, of_split, _ = _parts(b, [])
    assert loops[0] != loops[1] and len(of_split) == 0
    first = _cut(b, np.array([40.0, 0.0]), np.array([20.0, 0.0]), outer, inner)
    assert _joins_parts(b, [], first, None)
    second = _cut(b, np.array([-40.0, 0.0]), np.array([-20.0, 0.0]), outer, inner)
    assert not _joins_parts(b, [first], second, None)
    loops, of_split, _ = _parts(b, [first])
    assert loops[0] == loops[1] == of_split[0]


def _loop_points(b, lp):
    return np.concatenate([b.curves[c].evaluate(np.linspace(b.curves[c].t0, b.curves[c].t1, 50))
                           for c in np.nonzero(b.curve_loop == lp)[0]])


def _outer_loop(b):
    return int(np.argmax([np.ptp(_loop_points(b, lp), axis=0).max() for lp in range(b.n_loops)]))


def _plate_with_a_hole_cut():
    """The plate with holes and a split from its first hole straight up to
    the outer loop, with a node half-way: (boundary, outer loop, holes,
    split, its middle node)."""
    b = shapes.plate_with_holes().boundary()
    outer = _outer_loop(b)
    holes = [lp for lp in range(b.n_loops) if lp != outer]
    centre = _loop_points(b, holes[0]).mean(axis=0)
    first = _cut(b, centre, centre + [0.0, b.diagonal], holes[0], outer)
    mid = 0.5 * (first.points[0] + first.points[1])
    return b, outer, holes, Split(np.array([first.points[0], mid, first.points[1]]), first.start, first.end), mid


def test_an_end_on_a_split_takes_that_splits_part():
    """Plate with holes: a cut from one hole to the outer loop, then a T from
    the other hole onto that cut's inner point joins the second hole."""
    b, outer, holes, host, mid = _plate_with_a_hole_cut()
    start = _on_loop(b, holes[1], mid)
    t_cut = Split(np.array([b.curves[start[0]].evaluate(start[1])[0], mid]), start, None)
    assert _joins_parts(b, [host], t_cut, ("node", 0, 1))
    loops, of_split, _ = _parts(b, [host, t_cut])
    assert loops[holes[1]] == loops[outer] == loops[holes[0]] == of_split[1]
    # a T whose host cannot be found: no answer, the blocks are built
    lost = Split(np.array([t_cut.points[0], mid + [3.0, 0.0]]), t_cut.start, None)
    assert _parts(b, [host, lost]) is None
    assert not _joins_parts(b, [host, lost], host, None)


@pytest.mark.parametrize("face", ["two_element_aerofoil", "plate_with_holes", "annulus", "indents"])
def test_shortcut_answers_as_the_blocks_do(face, monkeypatch):
    """Every balance test step 1 makes: the answer with the shortcut is the
    answer from the blocks; on the aerofoil (two trailing edges, n_c = 4,
    whose cuts join an element to the rest) the shortcut answers all."""
    shape = {s.name: s for s in shapes.paper_set()}[face]
    sing = locate_singularities(medial_axis(shape.boundary()))
    seen = []
    real = dec._keeps_balance

    def checked(sing, before, after, cut=None, where=None):
        got = real(sing, before, after, cut, where)
        short = cut is not None and _joins_parts(sing.medial_axis.boundary, before, cut, where)
        seen.append(short)
        assert got == real(sing, before, after)
        return got

    monkeypatch.setattr(dec, "_keeps_balance", checked)
    dec.decompose(sing, strict=False)
    if face == "two_element_aerofoil":
        assert len(seen) == 8 and all(seen)
    if face == "indents":
        assert seen and not any(seen)  # one loop: every cut closes a block


def test_a_trailing_edge_cut_to_the_box_keeps_no_balance():
    """The aerofoil's first trailing-edge cut, straight to the far box: the
    shortcut and the blocks both say no."""
    sing = locate_singularities(medial_axis(shapes.two_element_aerofoil().boundary()))
    b = sing.medial_axis.boundary
    k = int(np.nonzero(b.corners.n_c == 4)[0][0])
    v, s = b.corners.position[k], b.corners.sample[k]
    far = _on_loop(b, _outer_loop(b), v + [b.diagonal, 0.0])
    cut = Split(np.array([v, b.curves[far[0]].evaluate(far[1])[0]]), (int(b.curve[s]), float(b.param[s])), far)
    assert _joins_parts(b, [], cut, None)
    assert not _keeps_balance(sing, [], [cut], cut, None)
    assert not _keeps_balance(sing, [], [cut])


def test_a_cut_through_a_splits_node_meets_its_part():
    """Plate with holes: a cut from the second hole to the outer loop through
    a node of a split joining the first hole to the outer loop meets that
    part twice (closing a block): no shortcut. Through a point of its own
    it joins the second hole once."""
    b, outer, holes, host, mid = _plate_with_a_hole_cut()
    start, end = _on_loop(b, holes[1], mid), _on_loop(b, outer, mid + [0.0, b.diagonal])
    a, z = b.curves[start[0]].evaluate(start[1])[0], b.curves[end[0]].evaluate(end[1])[0]
    through = Split(np.array([a, mid, z]), start, end)
    assert not _joins_parts(b, [host], through, None)
    beside = Split(np.array([a, mid + [1.0, 0.0], z]), start, end)
    assert _joins_parts(b, [host], beside, None)
