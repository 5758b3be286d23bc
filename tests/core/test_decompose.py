"""Decomposition (issue 4): every answer computed from the geometry."""

import math

import numpy as np
import pytest
import shapely

from medial_cad import Options, partition
from medial_cad.core import shapes
from medial_cad.core.decompose import decompose

def _decompose(shape):
    return decompose(partition(shape, options=Options(strict=True)).singularities, strict=False)


@pytest.mark.parametrize("shape", shapes.paper_set(), ids=lambda s: s.name)
def test_blocks_tile_the_face_exactly(shape):
    dec = _decompose(shape)
    b = dec.singularities.medial_axis.boundary
    assert sum(blk.area for blk in dec.blocks) == pytest.approx(b.area, rel=1e-9)
    union = shapely.union_all([blk.polygon for blk in dec.blocks])
    assert union.symmetric_difference(b.polygon).area < 1e-3 * b.area  # sampled outlines
    for i, p in enumerate(dec.blocks):
        for q in dec.blocks[i + 1:]:
            assert shapely.intersection(p.polygon, q.polygon).area < 1e-9 * b.area
    # splits end exactly on the boundary curves
    for sp in dec.splits:
        for end, point in ((sp.start, sp.points[0]), (sp.end, sp.points[-1])):
            if end is not None:
                np.testing.assert_allclose(b.curves[end[0]].evaluate(end[1])[0], point, atol=1e-9)


@pytest.mark.parametrize("shape, sides", [
    (shapes.rectangle(), [4]),
    (shapes.l_shape(), [4, 4]),
    (shapes.regular_polygon(3), [3]),
    (shapes.regular_polygon(6), [6]),
    (shapes.annulus(), [4, 4, 4, 4]),
    (shapes.disc(), [4, 4, 4, 4, 4]),
    (shapes.indents(), [4, 4, 4, 4, 4]),
    (shapes.dipped_rectangle(60.0), [4, 4, 4, 4, 5, 5]),
    (shapes.ellipse(), [3, 3, 4, 4, 4, 4]),
    (shapes.stadium(), [4] * 8),
    (shapes.two_element_aerofoil(), [5, 5, 5, 5]),
    (shapes.plate_with_holes(), [5] * 8),
], ids=lambda x: getattr(x, "name", ""))
def test_known_decompositions(shape, sides):
    dec = _decompose(shape)
    assert dec.valid, dec.problems
    assert sorted(blk.sides for blk in dec.blocks) == sides
    assert all(blk.is_disc and blk.logically_convex for blk in dec.blocks)
    # each block holds at most one singularity (a disc's −4 is resolved into
    # the O-grid's four nodes), and m = 4 + k
    for blk in dec.blocks:
        inside = [j for j in blk.singularities if j not in dec.resolved]
        k = dec.singularities.types[inside].sum()
        assert len(inside) <= 1 and blk.sides == 4 + k


def test_l_shape_split_leaves_the_reflex_corner_along_an_edge():
    dec = _decompose(shapes.l_shape(100, 40))
    (sp,) = dec.splits
    b = dec.singularities.medial_axis.boundary
    reflex = b.corners.position[~b.corners.convex][0]
    np.testing.assert_allclose(sp.points[0], reflex)
    d = sp.points[-1] - sp.points[0]
    assert min(abs(d[0]), abs(d[1])) < 1e-9  # along an edge's extension
    assert sorted(blk.area for blk in dec.blocks) == pytest.approx([2400.0, 4000.0])


def test_indents_have_no_split_between_facing_concave_vertices():
    dec = _decompose(shapes.indents())
    b = dec.singularities.medial_axis.boundary
    concave = b.corners.position[~b.corners.convex]
    assert len(concave) == 4
    for sp in dec.splits:
        ends = [sp.points[0], sp.points[-1]]
        at_concave = [np.linalg.norm(concave - e, axis=1).min() < 1e-9 for e in ends]
        assert not all(at_concave)
        # every split runs parallel to the indents' floors, out to a side wall
        assert abs(sp.points[0][1] - sp.points[-1][1]) < 1e-9


def test_annulus_rings_have_no_singularity():
    dec = _decompose(shapes.annulus(20, 40))
    assert len(dec.singularities) == 0
    # cuts evenly spaced along the axis polyline: quarters to its chordal error
    np.testing.assert_allclose([blk.area for blk in dec.blocks], math.pi * (40**2 - 20**2) / 4, rtol=1e-5)


def test_holes_are_joined_so_every_block_is_a_disc():
    dec = _decompose(shapes.plate_with_holes())
    assert all(blk.is_disc for blk in dec.blocks)
    disc_cuts = [sp for sp in dec.splits if sp.kind == "disc"]
    assert len(disc_cuts) == 2
    # each joins a hole to another loop along a straight pair of medial radii
    b = dec.singularities.medial_axis.boundary
    for sp in disc_cuts:
        loops = {int(b.curve_loop[sp.start[0]]), int(b.curve_loop[sp.end[0]])}
        assert len(loops) == 2
        d1, d2 = sp.points[1] - sp.points[0], sp.points[2] - sp.points[1]
        assert abs(d1[0] * d2[1] - d1[1] * d2[0]) < 1e-9 * np.linalg.norm(d1) * np.linalg.norm(d2)


def test_disc_is_an_o_grid():
    """A central 4-sided block inside four ring blocks; its corners are the
    four valence-3 nodes the centre's k = −4 becomes."""
    r, centre = 30.0, np.array([5.0, -2.0])
    dec = _decompose(shapes.disc(r, centre=tuple(centre)))
    assert dec.valid, dec.problems
    assert [blk.sides for blk in dec.blocks] == [4] * 5
    assert dec.resolved == (0,) and dec.singularities.types.tolist() == [-4]
    core = [blk for blk in dec.blocks if blk.polygon.contains(shapely.Point(*centre))]
    assert len(core) == 1
    side = 2 * Options().o_grid_core * r / math.sqrt(2)
    assert core[0].area == pytest.approx(side**2, rel=1e-9)
    rings = [blk for blk in dec.blocks if blk is not core[0]]
    np.testing.assert_allclose([blk.area for blk in rings], (math.pi * r**2 - side**2) / 4, rtol=1e-9)
    # each square corner joins three blocks: valence 3 (k = −1), four of them = −4
    corners = core[0].corner_points[core[0].corner_quads == 1]
    for q in corners:
        touching = [blk for blk in dec.blocks if np.min(np.linalg.norm(blk.corner_points - q, axis=1)) < 1e-9]
        assert len(touching) == 3


def test_squeezed_rectangle_blocks_isolate_its_pairs():
    """Each close ± pair (within the merge threshold) gets a block of its own;
    the cut between them is the straight pair of medial radii at the waist."""
    dec = _decompose(shapes.dipped_rectangle(30.0))
    assert dec.valid, dec.problems
    assert [blk.sides for blk in dec.blocks] == [4, 4]
    for blk in dec.blocks:
        assert sorted(dec.singularities.types[blk.singularities].tolist()) == [-1, 1]
    (cut,) = dec.splits
    np.testing.assert_allclose(cut.points[:, 0], 150.0, atol=1e-6)  # the waist, straight
    # with a smaller threshold the pairs no longer count as one: reported
    tight = partition(shapes.dipped_rectangle(30.0), options=Options(strict=True, singularity_merge=0.05))
    assert not decompose(tight.singularities, strict=False).valid


def test_reachable_from_partition():
    result = partition(shapes.l_shape(), options=Options(strict=True))
    dec = result.decompose()
    assert dec.singularities is result.singularities and len(dec.blocks) == 2


def test_deterministic():
    a = _decompose(shapes.indents())
    b = _decompose(shapes.indents())
    assert [blk.area for blk in a.blocks] == [blk.area for blk in b.blocks]
    assert all(np.array_equal(x.points, y.points) for x, y in zip(a.splits, b.splits))


def test_pinched_rectangle_isolates_every_singularity():
    """Fig. 4 bottom right: each +1 the centre of a 5-sided block, each −1 a
    valence-3 node where a kinked pair of medial radii meets the projection
    from its concave side (so the −1 is resolved by the splits)."""
    dec = _decompose(shapes.dipped_rectangle(60.0))
    assert dec.valid, dec.problems
    sing = dec.singularities
    assert sorted(sing.types[list(dec.resolved)].tolist()) == [-1, -1]
    fives = [blk for blk in dec.blocks if blk.sides == 5]
    assert len(fives) == 2
    for blk in fives:
        assert sing.types[[j for j in blk.singularities if j not in dec.resolved]].tolist() == [1]
    assert sorted(blk.sides for blk in dec.blocks) == [4, 4, 4, 4, 5, 5]
    # the valence-3 nodes: interior points where exactly three blocks meet
    nodes = {}
    for blk in dec.blocks:
        for q in blk.corner_points:
            nodes.setdefault(tuple(np.round(q, 6)), set()).add(id(blk))
    b = sing.medial_axis.boundary
    inner = [q for q, owners in nodes.items()
             if b.polygon.boundary.distance(shapely.Point(q)) > 1e-3 and len(owners) == 3]
    assert len(inner) == 2
    minus = sing.positions[list(dec.resolved)]
    for q in inner:  # on the axis of symmetry, within half the local radius of a −1
        assert abs(q[1] - 50.0) < 1e-6
        d = np.linalg.norm(minus - np.array(q), axis=1)
        j = int(np.argmin(d))
        assert d[j] < 0.5 * b.polygon.boundary.distance(shapely.Point(minus[j]))


@pytest.mark.parametrize("shape", [shapes.two_element_aerofoil(), shapes.plate_with_holes()],
                         ids=lambda s: s.name)
def test_every_block_balances_and_n_c_4_corners_take_the_central_arm(shape):
    """Fig. 12 right: an n_c = 4 corner (a trailing edge) is split once,
    along its central cross arm, the bisector of its interior angle."""
    from medial_cad.core.isolate import block_index

    dec = _decompose(shape)
    assert dec.valid, dec.problems
    sing = dec.singularities
    for blk in dec.blocks:
        inside = [j for j in blk.singularities if j not in dec.resolved]
        assert block_index(blk) == sing.types[inside].sum()
    b = sing.medial_axis.boundary
    for k in np.nonzero(b.corners.n_c == 4)[0]:
        v = b.corners.position[k]
        s = b.corners.sample[k]
        t_out = b.tangents[s]
        # the corner's inward bisector, from the exact tangents of its curves
        prev_c, _ = b._curve_neighbours
        incoming = b.curves[prev_c[b.curve[s]]]
        t_in = incoming.tangent(incoming.t1)[0]
        a_in, a_out = math.atan2(-t_in[1], -t_in[0]), math.atan2(t_out[1], t_out[0])
        bisector = a_out + ((a_in - a_out) % (2 * math.pi)) / 2
        starts = [sp for sp in dec.splits
                  if min(np.linalg.norm(sp.points[0] - v), np.linalg.norm(sp.points[-1] - v)) < 1e-9]
        assert len(starts) == 1
        pts = starts[0].points if np.linalg.norm(starts[0].points[0] - v) < 1e-9 else starts[0].points[::-1]
        d = pts[1] - pts[0]
        assert abs(math.remainder(math.atan2(d[1], d[0]) - bisector, 2 * math.pi)) < 1e-6


def test_stadium_ends_are_half_o_grids():
    """Fig. 9: each semicircular end's k = −2 becomes two valence-3 nodes."""
    dec = _decompose(shapes.stadium())
    assert dec.valid, dec.problems
    sing = dec.singularities
    assert sorted(sing.types[list(dec.resolved)].tolist()) == [-2, -2]
    nodes = {}
    for blk in dec.blocks:
        for q, n in zip(blk.corner_points, blk.corner_quads):
            nodes.setdefault(tuple(np.round(q, 6)), []).append(int(n))
    b = sing.medial_axis.boundary
    inner = {q: sum(n) for q, n in nodes.items() if b.polygon.boundary.distance(shapely.Point(q)) > 1e-3}
    assert sorted(v for v in inner.values() if v != 4) == [3, 3, 3, 3]


def test_problems_are_reported_and_raised_in_strict_mode():
    tight = partition(shapes.dipped_rectangle(30.0), options=Options(strict=True, singularity_merge=0.05))
    dec = decompose(tight.singularities, strict=False)
    assert not dec.valid and dec.problems
    from medial_cad.core.blocks import DecompositionError

    with pytest.raises(DecompositionError):
        decompose(dec.singularities, strict=True)


@pytest.mark.parametrize("scale", [1e-3, 1e4])
def test_same_blocks_at_any_scale(scale):
    from shapely import affinity

    poly = shapes.dipped_rectangle(60.0).boundary().polygon
    ref = partition(poly, options=Options(strict=True)).decompose()
    dec = partition(affinity.scale(poly, scale, scale, origin=(0, 0)), options=Options(strict=True)).decompose()
    assert dec.valid and ref.valid
    # the same structure; near-ties between candidate cuts may fall either way
    assert sorted(blk.sides for blk in dec.blocks) == sorted(blk.sides for blk in ref.blocks)
    assert sorted(dec.singularities.types[list(dec.resolved)]) == sorted(ref.singularities.types[list(ref.resolved)])
    assert sum(blk.area for blk in dec.blocks) == pytest.approx(ref.singularities.medial_axis.boundary.area * scale**2,
                                                               rel=1e-9)


def test_fillets_are_quarter_o_grids():
    """A fillet's k = −1 becomes a valence-3 node on the arc's bisector,
    ``o_grid_core`` × its radius out from the fillet's centre: every block
    4-sided."""
    dec = _decompose(shapes.rounded_rectangle(100.0, 60.0, 10.0))
    assert dec.valid, dec.problems
    assert [blk.sides for blk in dec.blocks] == [4] * 12
    sing = dec.singularities
    assert sorted(sing.types[list(dec.resolved)].tolist()) == [-1] * 4
    nodes = {}
    for blk in dec.blocks:
        for q, n in zip(blk.corner_points, blk.corner_quads):
            nodes.setdefault(tuple(np.round(q, 6)), []).append(int(n))
    threes = sorted(q for q, n in nodes.items() if sum(n) == 3 and len(n) == 3)
    expected = sorted(tuple(np.round(np.array(c) + 10.0 * Options().o_grid_core * np.sign(c) / math.sqrt(2), 6))
                      for c in [(40, 20), (40, -20), (-40, 20), (-40, -20)])
    np.testing.assert_allclose(threes, expected, atol=1e-6)


def plate_20058():
    """Generated face 20058: a plate with a square, a circular and a pentagonal hole."""
    from medial_cad.core.geometry import Arc, Line

    def loop(points):
        return tuple(Line(points[i], points[(i + 1) % len(points)]) for i in range(len(points)))

    outer = loop([(0.6543763987696238, 1.1793777393771756), (0.44599019456288713, 0.7173844264237459),
                  (0.6932704682995785, -0.02644449839119456), (1.1882806150060583, -0.24645421577794735),
                  (1.9030029061433202, 0.029080602206850714), (1.7686292366593221, 0.6679121598908146),
                  (1.5447167222885392, 1.2297788381634795)])
    square = loop([(1.4364191335164036, 0.7416106621618417), (1.590531288147024, 0.7317250614287059),
                   (1.5806456874138883, 0.5776129067980856), (1.426533532783268, 0.5874985075312213)])
    circle = (Arc([1.1128780533423055, 0.7855944797826601], 0.22022773806638565, 5.693667416477584,
                  -2 * math.pi),)
    pentagon = loop([(1.2449114589892127, -0.016389923954337915), (1.1895662871485206, 0.015078259597765264),
                     (1.2023917095163446, 0.07743884942204055), (1.265663428300425, 0.08451162993983041),
                     (1.291942078667788, 0.02652225887051729)])
    return shapes.Shape("plate_20058", outer, (square, circle, pentagon))


def test_a_concave_corner_whose_arms_meet_a_split_obliquely_is_cut_square_to_it():
    # both cross arms of a corner of the pentagon of face 20058 meet an
    # earlier split 40-50 degrees off perpendicular; the corner used to stay
    # uncut (two logically concave corners), now a cut square to that split
    # ends it
    result = partition(plate_20058())
    d = result.decompose()
    assert d.valid, d.problems
    b = result.boundary
    ends = np.array([sp.points[0] for sp in d.splits] + [sp.points[-1] for sp in d.splits])
    for k in np.nonzero(b.corners.n_c >= 3)[0]:  # every concave corner has a split ending at it
        assert np.linalg.norm(ends - b.corners.position[k], axis=1).min() <= 1e-9 * b.diagonal
    assert sum(blk.area for blk in d.blocks) == pytest.approx(b.area, rel=1e-9)


def test_pairs_that_cancel_need_not_be_cut_off():
    # generated face 30046 (a star polygon, given as a shapely polygon): two
    # +1/-1 pairs, each closer than the merge distance (a cluster summing to
    # zero), end in one 4-sided block that step 2 cannot cut in two; the block
    # was refused for holding two clusters, now the pairs cancel and it is a
    # grid with no irregular vertex
    import medial_cad
    from medial_cad.core.decompose import _clusters

    star = shapely.Polygon([(-0.24647020947891873, -0.7349829887084485), (-0.161328617748555, -0.3457352829915971),
                            (-0.618753580436157, -0.1987808256509344), (-0.7977122897529816, 0.22391999351066005),
                            (-1.0849130214877205, 0.21674752102107286), (-1.7754376208551799, 0.002823459628131464),
                            (-2.002227924232576, -0.6509374769569903), (-1.1996147802207715, -0.8186276469409217),
                            (-0.7958070693517338, -1.4329266528811337), (-0.41031129577634784, -1.1959593200449847)])
    result = partition(star)
    d = result.decompose()
    assert d.valid, d.problems
    sing = result.singularities
    assert d.cancelled
    clusters = _clusters(sing, result.boundary.options.singularity_merge, set(d.resolved))
    for c in clusters:  # a cluster is cancelled whole or not at all, and only if it sums to zero
        gone = set(c) & set(d.cancelled)
        assert not gone or (gone == set(c) and int(sing.types[c].sum()) == 0)
    for blk in d.blocks:  # what is left in a block is what its sides ask for
        left = [j for j in blk.singularities if j not in d.cancelled and j not in d.resolved]
        assert blk.sides == 4 + int(sing.types[left].sum())
    mesh = medial_cad.mesh(d)
    q = medial_cad.quality(mesh, result.boundary)
    kept = [j for j in range(len(sing)) if j not in d.cancelled]
    assert len(q.irregular) == sum(abs(int(sing.types[j])) > 0 for j in kept)
    assert q.inverted == 0


def test_a_face_corner_step_1_leaves_uncut_is_projected_from_in_step_4():
    # generated face 30092 (a hexagon at 1e4 scale): step 1 finds no
    # balanced cut from one of its two concave corners; step 4 projects from
    # it once step 2's cuts give it a side to meet square
    import medial_cad

    hexagon = shapely.Polygon([(20606.683205641453, -2587.693443249358), (20310.364450296704, -978.6366710642924),
                               (23415.86875438431, -1938.6546023314804), (23981.355555052425, -5270.62184854197),
                               (21365.858439498094, -4617.738380714883), (17300.807663497846, -7350.696896212984)])
    result = partition(hexagon)
    d = result.decompose()
    assert d.valid, d.problems
    b = result.boundary
    ends = np.array([sp.points[0] for sp in d.splits] + [sp.points[-1] for sp in d.splits])
    for k in np.nonzero(b.corners.n_c >= 3)[0]:
        assert np.linalg.norm(ends - b.corners.position[k], axis=1).min() <= 1e-9 * b.diagonal
    assert sum(blk.area for blk in d.blocks) == pytest.approx(b.area, rel=1e-9)
    assert medial_cad.quality(medial_cad.mesh(d), b).inverted == 0
