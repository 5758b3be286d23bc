"""Step 3's hole cuts: without blocks while the graph is one block whose
holes are the loops no split touches, the same cuts as with them."""

import math

import numpy as np
import pytest

from medial_cad.core import decompose as D
from medial_cad.core import shapes
from medial_cad.core.blocks import Split, blocks_from_splits
from medial_cad.core.geometry import Arc, Line
from medial_cad.core.medial import medial_axis
from medial_cad.core.singularities import locate_singularities


def _reference(sing, splits):
    """The hole cuts as step 3 is specified: build the blocks, cut the first
    holed block's first hole to another loop, until no block has a hole."""
    axis = sing.medial_axis
    b = axis.boundary
    for _ in range(b.n_loops):
        holed = [blk for blk in blocks_from_splits(b, splits, sing) if not blk.is_disc]
        if not holed:
            return
        curves = [pc.intervals[0][0] for hole in holed[0].holes for pc in hole if pc.intervals]
        best = D._straightest_clear(axis, b, splits, int(b.curve_loop[curves[0]]))
        _, e, i = best
        splits.append(Split(np.array([e.left.points[i], e.points[i], e.right.points[i]]),
                            (int(e.left.curve[i]), float(e.left.param[i])),
                            (int(e.right.curve[i]), float(e.right.param[i])), "disc"))


def _box(w, h):
    c = [(0, 0), (w, 0), (w, h), (0, h)]
    return tuple(Line(c[k], c[(k + 1) % 4]) for k in range(4))


def _circle(x, y, r):
    return (Arc((x, y), r, 0.0, -2 * math.pi),)


def _square(x, y, s):
    c = [(x - s, y - s), (x - s, y + s), (x + s, y + s), (x + s, y - s)]
    return tuple(Line(c[k], c[(k + 1) % 4]) for k in range(4))


FACES = [shapes.plate_with_holes(),
         # three holes in a row: cuts from hole to outer loop
         shapes.Shape("three_holes", _box(300, 100), (_circle(60, 50, 20), _circle(150, 50, 20), _circle(240, 50, 20))),
         # two square holes side by side in a disc: the second cut joins the
         # second hole to the first, already joined to the outer loop
         shapes.Shape("squares_in_disc", (Arc((0, 0), 200, 0.0, 2 * math.pi),),
                      (_square(-15, 0, 10), _square(15, 0, 10))),
         # the same in a box: the first cut joins the two holes, not the outer loop
         shapes.Shape("twins", _box(400, 400), (_square(185, 200, 10), _square(215, 200, 10))),
         shapes.Shape("twins_and_one", _box(400, 400),
                      (_square(185, 200, 10), _square(215, 200, 10), _circle(60, 60, 15)))]


def _sing(shape):
    return locate_singularities(medial_axis(shape.boundary()))


@pytest.mark.parametrize("shape", FACES, ids=lambda s: s.name)
def test_hole_cuts_match_the_block_built_reference(shape):
    sing = _sing(shape)
    got, want = [], []
    D._hole_cuts(sing, got)
    _reference(sing, want)
    assert len(got) == len(want) >= sing.medial_axis.boundary.n_loops - 1
    for a, b in zip(got, want):
        assert a.points.tobytes() == b.points.tobytes() and a.start == b.start and a.end == b.end


def _loops(shape):
    sing = _sing(shape)
    splits = []
    D._hole_cuts(sing, splits)
    b = sing.medial_axis.boundary
    return [{int(b.curve_loop[sp.start[0]]), int(b.curve_loop[sp.end[0]])} for sp in splits]


def test_both_ways_through_hole_cuts_are_taken():
    """In the disc the second cut joins hole to hole with the outer loop's
    part already holding one of them (no blocks built); in the box the
    first cut joins the two holes alone, and the blocks are built after."""
    assert _loops(FACES[2]) == [{0, 1}, {1, 2}]
    assert _loops(FACES[3])[0] == {1, 2}
