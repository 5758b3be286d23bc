"""The quad mesh of every face of the paper's set: conforming, valid, exact
on the boundary, singularities where the decomposition put them."""

import numpy as np
import pytest
import shapely
from scipy.spatial import cKDTree

import medial_cad
from medial_cad.meshing import mesh_quality as q_mod

from .conftest import FACES, meshed

KNOWN = {}  # faces expected to fail, with the reason (none today)
NAMES = [pytest.param(n, marks=KNOWN[n]) if n in KNOWN else n for n in sorted(FACES)]


def _edge_uses(quads):
    pairs = np.sort(np.stack([quads, np.roll(quads, -1, axis=1)], axis=-1).reshape(-1, 2), axis=1)
    return np.unique(pairs, axis=0, return_counts=True)


@pytest.mark.parametrize("name", NAMES)
def test_mesh_is_conforming_counter_clockwise_and_covers_the_face(name):
    result, dec, mesh = meshed(name)
    b = result.boundary
    pts, quads = mesh.points, mesh.quads
    assert quads.shape[1] == 4 and pts.shape[1] == 2
    assert np.array_equal(np.unique(quads), np.arange(len(pts)))  # no stray nodes
    p = pts[quads]
    signed = 0.5 * np.sum(p[..., 0] * np.roll(p[..., 1], -1, axis=1) - np.roll(p[..., 0], -1, axis=1) * p[..., 1],
                          axis=1)
    assert np.all(signed > 0)
    # every corner of every quad turns left: nothing inverted or folded
    e1 = np.roll(p, -1, axis=1) - p
    e0 = p - np.roll(p, 1, axis=1)
    assert np.all(e0[..., 0] * e1[..., 1] - e0[..., 1] * e1[..., 0] > 0)
    # each edge is used by one quad (on the face boundary) or exactly two
    edges, uses = _edge_uses(quads)
    assert set(uses.tolist()) <= {1, 2}
    border = np.unique(edges[uses == 1])
    hint = cKDTree(b.points).query(pts[border])[1]
    foot, _, _ = b.closest(pts[border], hint)
    assert np.max(np.linalg.norm(foot - pts[border], axis=1)) < 1e-9 * b.diagonal  # on the exact curves
    # border edges run along the boundary: their midpoints are near it, not across the face
    be = edges[uses == 1]
    mid = 0.5 * (pts[be[:, 0]] + pts[be[:, 1]])
    dist = shapely.distance(b.polygon.boundary, shapely.points(mid))
    # (a chord's sag is 5 % of its length at most, or the mesher's sagitta rule
    # — 1 % of h — where a coarse size meets a tight nose)
    sag = np.maximum(0.05 * np.linalg.norm(pts[be[:, 0]] - pts[be[:, 1]], axis=1), 0.01 * mesh.size)
    assert np.all(dist < sag + 1e-3 * b.spacing)
    # border length equals the boundary's length up to chords
    assert np.sum(np.linalg.norm(pts[be[:, 0]] - pts[be[:, 1]], axis=1)) == pytest.approx(
        b.loop_lengths.sum(), rel=1e-3)
    assert signed.sum() == pytest.approx(b.area, rel=1e-3)


@pytest.mark.parametrize("name", NAMES)
def test_irregular_vertices_are_the_placed_singularities(name):
    result, dec, mesh = meshed(name)
    valence = np.bincount(mesh.quads.ravel())
    edges, uses = _edge_uses(mesh.quads)
    interior = np.ones(len(mesh.points), dtype=bool)
    interior[edges[uses == 1].ravel()] = False
    irregular = set(np.nonzero(interior & (valence != 4))[0].tolist())
    sing = dec.singularities
    _, _, raw = meshed(name, smoothing=0)
    assert np.array_equal(raw.quads, mesh.quads)
    raw_tree = cKDTree(raw.points)
    expected_k = 0
    for blk in dec.blocks:
        inside = [j for j in blk.singularities if j not in dec.resolved]
        k = int(sing.types[inside].sum()) if inside else 0
        if blk.sides == 4:
            assert k == 0  # a merged ± pair: the grid cancels it
            continue
        assert len(inside) == 1 and blk.sides == 4 + k
        # before smoothing (same connectivity) the template centre sits on
        # its singularity; untangling may move it, never change its valence
        d, node = raw_tree.query(sing.positions[inside[0]])
        assert d < 1e-9 * result.boundary.diagonal, "a template centre sits on its singularity"
        assert valence[node] == 4 + k
        irregular.discard(int(node))
        expected_k += k
    # the rest are split nodes realising resolved singularities (a disc's
    # O-grid corners): before smoothing moves them (same connectivity) they
    # sit exactly on a corner of a block holding one
    resolved_k = int(sing.types[list(dec.resolved)].sum()) if dec.resolved else 0
    assert sum(int(valence[v]) - 4 for v in irregular) == resolved_k
    hosts = [blk.corner_points for blk in dec.blocks if set(blk.singularities) & set(dec.resolved)]
    for v in irregular:
        assert min(np.linalg.norm(c - raw.points[v], axis=1).min() for c in hosts) < 1e-9 * result.boundary.diagonal
    # discrete index theorem on the mesh itself
    assert int(np.sum(valence[interior] - 4)) == result.expected_index_sum


@pytest.mark.parametrize("name", NAMES)
def test_boundary_corners_get_their_pattern(name):
    result, dec, mesh = meshed(name)
    c = result.boundary.corners
    if not len(c):
        pytest.skip("no corners")
    d, node = cKDTree(mesh.points).query(c.position)
    assert np.all(d < 1e-9 * result.boundary.diagonal)  # a node on every corner
    valence = np.bincount(mesh.quads.ravel())
    assert valence[node].tolist() == c.n_c.tolist()


@pytest.mark.parametrize("name", NAMES)
def test_sub_blocks_are_structured_grids_of_the_mesh(name):
    result, dec, mesh = meshed(name)
    edges, _ = _edge_uses(mesh.quads)
    edge_set = set(map(tuple, edges.tolist()))
    assert sum(sb.shape[0] * sb.shape[1] for sb in mesh.sub_blocks) == len(mesh.quads)
    for sb in mesh.sub_blocks:
        g = sb.nodes
        for a, bb in ((g[:-1, :], g[1:, :]), (g[:, :-1], g[:, 1:])):
            pairs = np.sort(np.stack([a.ravel(), bb.ravel()], axis=1), axis=1)
            assert all(tuple(p) in edge_set for p in pairs.tolist())


def _side_counts(block, points, tol):
    """Intervals along each logical side of a block, counted from the mesh
    nodes on the block's outline (unsmoothed mesh: split nodes stay on splits)."""
    ring = block.polygon.exterior
    on = np.nonzero(shapely.distance(ring, shapely.points(points)) < tol)[0]
    s = shapely.line_locate_point(ring, shapely.points(points[on]))
    corners = block.corner_points[block.corner_quads == 1]
    cs = np.sort(shapely.line_locate_point(ring, shapely.points(corners)))
    pos = np.searchsorted(cs, s, side="right")  # side index (wrapping: 0 and len(cs) are one side)
    pos[pos == len(cs)] = 0
    counts = np.bincount(pos, minlength=len(cs))
    return counts  # nodes strictly inside each side plus its first corner = intervals


@pytest.mark.parametrize("name", NAMES)
def test_opposite_sides_match_and_midpoint_sides_split(name):
    result, dec, mesh = meshed(name, smoothing=0)
    edges, _ = _edge_uses(mesh.quads)
    # the nodes of block outlines: on the face's curves or exactly on a split
    # (unsmoothed); one counts for a block within half the shortest edge of
    # its sampled outline (whose chords stand off a nose's exact curve)
    splits = shapely.MultiLineString([sp.points for sp in dec.splits]) if dec.splits else None
    on_split = (shapely.distance(splits, shapely.points(mesh.points)) < 1e-9 * result.boundary.diagonal
                if splits is not None else np.zeros(len(mesh.points), bool))
    outline_nodes = mesh.points[(mesh.node_curve >= 0) | on_split]
    tol = 0.5 * np.min(np.linalg.norm(mesh.points[edges[:, 0]] - mesh.points[edges[:, 1]], axis=1))
    for blk in dec.blocks:
        n = _side_counts(blk, outline_nodes, tol)
        m = len(n)
        assert m == blk.sides
        if m == 4:
            assert n[0] == n[2] and n[1] == n[3]
        else:  # n_i = s_(i-1) + s_(i+1) with integer spokes s_i >= 1
            a = np.zeros((m, m))
            for i in range(m):
                a[i, (i - 1) % m] += 1
                a[i, (i + 1) % m] += 1
            s = np.linalg.lstsq(a, n, rcond=None)[0]
            if m == 6:  # singular system: check the two triangles' parity and bounds instead
                assert (n[0] + n[2] + n[4]) % 2 == 0 and (n[1] + n[3] + n[5]) % 2 == 0
            else:
                assert np.allclose(s, np.rint(s)) and np.all(np.rint(s) >= 1)


def test_rectangle_is_a_perfect_grid():
    result, dec, mesh = meshed("rectangle")
    (sb,) = mesh.sub_blocks
    assert sb.shape == (39, 10) or sorted(sb.shape) == [10, 39]
    q = medial_cad.quality(mesh, result.boundary)
    assert q.min_scaled_jacobian == pytest.approx(1.0, abs=1e-12)
    assert len(q.irregular) == 0 and q.corner_mismatches == () and q.inverted == 0
    assert q.area_coverage == pytest.approx(1.0, abs=1e-12)
    # 100 x 25 at h = 103.08 / 40: 39 x 10 intervals (39 * 2.58 = 100.5, 10 * 2.58 = 25.8)
    xs = np.unique(np.round(mesh.points[:, 0], 9))
    assert np.allclose(np.diff(xs), 100 / 39)


@pytest.mark.parametrize("name", NAMES)
def test_quality_report_agrees_with_the_mesh(name):
    result, dec, mesh = meshed(name)
    q = medial_cad.quality(mesh, result.boundary)
    assert q.conforming and q.inverted == 0 and q.corner_mismatches == ()
    assert abs(q.area_coverage - 1) < 1e-3
    assert 0 < q.min_scaled_jacobian <= q.mean_scaled_jacobian <= 1
    assert sum(q.valence_histogram.values()) == int(np.sum(q_mod.vertex_valence(mesh)[1]))
    assert q.quads == len(mesh.quads)


# issue 5's quality target: a min scaled Jacobian at least gmsh's quasi-structured
# mesher's on every face of the paper's set (its figures from
# benchmarks/gmsh_compare.py, gmsh 4.15, at twice our target size)
QUASI_STRUCTURED_MIN_SJ = {
    "rectangle": 0.999, "squeezed_rectangle": 0.957, "pinched_rectangle": 0.661, "indents": 0.835,
    "two_element_aerofoil": 0.341, "regular_6_gon": 0.760, "regular_3_gon": 0.860, "stadium": 0.801,
    "disc": 0.864, "annulus": 0.568, "plate_with_holes": 0.613, "ellipse": 0.809, "l_shape": 0.692,
}


@pytest.mark.parametrize("name", NAMES)
def test_min_scaled_jacobian_at_least_the_quasi_structured_meshers(name):
    result, dec, mesh = meshed(name)
    if name not in QUASI_STRUCTURED_MIN_SJ:
        pytest.skip("no gmsh figure for this face")
    q = medial_cad.quality(mesh, result.boundary)
    assert q.min_scaled_jacobian >= QUASI_STRUCTURED_MIN_SJ[name]


@pytest.mark.parametrize("name", ["disc", "stadium"])
def test_o_grid_corners_reach_120_degrees(name):
    # three quads round a valence-3 node can at best all have 120 deg there
    result, dec, mesh = meshed(name)
    valence, interior = q_mod.vertex_valence(mesh)
    assert np.sum(interior & (valence == 3)) == 4
    assert medial_cad.quality(mesh, result.boundary).min_scaled_jacobian == pytest.approx(np.sqrt(3) / 2, abs=2e-3)
