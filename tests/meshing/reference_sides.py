"""The edge graph as medial_cad built it before the batched version in
:mod:`medial_cad.meshing.sides` (one curve call per atom end and per edge
length, one tree query per block): kept as the reference the shortcut
tests compare against, bit for bit."""

from __future__ import annotations

import numpy as np

from medial_cad.core.fastnum import row_norms
from medial_cad.core.graphs import components
from medial_cad.meshing.errors import MeshingError
from medial_cad.meshing.sides import BlockSides, Edge, EdgeGraph


def _atoms(block, boundary, cuts, tol, by_curve=None, split_xy=None, memo=None, split_inner=None):
    """(kind, key data, start xy, end xy) for every atom of a block's outer
    cycle, cut at the ``cuts`` lying inside them (``by_curve``: curve -> the
    parameters of its boundary cuts, ``split_xy`` (k, 2): the split cuts'
    points, both taken from ``cuts`` when not given; ``memo``: curve points
    already evaluated, by (curve, parameter); ``split_inner``: id(piece) ->
    :func:`_split_cuts` of each split piece, computed for all at once)."""
    if by_curve is None:
        by_curve, split_xy = _cut_index(cuts)
    memo = {} if memo is None else memo

    def at(c, t):
        key = (c, t)
        if key not in memo:
            memo[key] = boundary.curves[c].evaluate(t)[0]
        return memo[key]

    out = []
    for piece in block.pieces:
        if piece.on_boundary:
            for c, t0, t1 in piece.intervals:
                inner = sorted(t for t in by_curve.get(int(c), ()) if t0 + 1e-9 * (t1 - t0) < t < t1 - 1e-9 * (t1 - t0))
                ts = [float(t0)] + inner + [float(t1)]
                for ta, tb in zip(ts[:-1], ts[1:]):
                    out.append(("b", (int(c), ta, tb), at(int(c), ta), at(int(c), tb)))
        else:
            p0, p1 = np.asarray(piece.points[0], float), np.asarray(piece.points[-1], float)
            if split_inner is not None:
                inner = split_inner[id(piece)]
            else:
                inner = _split_cuts(p0[None], p1[None], split_xy, tol)[0]
            pts = [p0] + [xy for _, xy in sorted(inner, key=lambda x: x[0])] + [p1]
            for pa, pb in zip(pts[:-1], pts[1:]):
                out.append(("s", int(piece.split), pa, pb))
    return out


def _split_cuts(p0, p1, split_xy, tol) -> list:
    """For each segment p0[i] → p1[i] ((s, 2) arrays), the split cuts inside
    it: ``[(f, xy)]``, f its fraction along the segment. Element-wise on an
    (s, k) array, so one call for many segments gives each its own numbers."""
    if not len(split_xy):
        return [[] for _ in range(len(p0))]
    d = p1 - p0
    rel = split_xy[None, :, :] - p0[:, None, :]
    dx, dy = d[:, 0, None], d[:, 1, None]
    f = (rel[..., 0] * dx + rel[..., 1] * dy) / (dx * dx + dy * dy)
    off = p0[:, None, :] + f[..., None] * d[:, None, :] - split_xy[None, :, :]
    near = (1e-6 < f) & (f < 1 - 1e-6) & (np.sqrt(off[..., 0] ** 2 + off[..., 1] ** 2) <= 1e3 * tol)
    out = [[] for _ in range(len(p0))]
    for i, k in zip(*np.nonzero(near)):
        out[i].append((float(f[i, k]), split_xy[k]))
    return out


def _cut_index(cuts):
    by_curve = {}
    for kind, c, t, _ in cuts:
        if kind == "b":
            by_curve.setdefault(int(c), []).append(t)
    split_xy = np.array([xy for kind, _, _, xy in cuts if kind == "s"], float).reshape(-1, 2)
    return by_curve, split_xy


def edge_graph(decomposition, cuts=(), memo=None) -> EdgeGraph:
    """The :class:`EdgeGraph` of a decomposition whose blocks are discs.

    ``cuts`` are extra vertices on block outlines (where midpoint templates
    put their spoke ends): ``("b", curve, param, xy)`` on the boundary or
    ``("s", split, nan, xy)`` on a split segment. ``memo`` (a dict) keeps
    curve points and lengths for another graph of the same decomposition.
    Raises :class:`MeshingError` for a block with a hole or without corners.
    """
    memo = {} if memo is None else memo
    b = decomposition.singularities.medial_axis.boundary
    tol = 1e-9 * b.diagonal
    blocks = decomposition.blocks
    for i, blk in enumerate(blocks):
        if not blk.is_disc:
            raise MeshingError(f"block {i} has a hole: only topological discs can be meshed")
    # 1. atoms and their end points
    atoms = []  # per block, list of [kind, data, p0, p1]
    ends = []
    by_curve, split_xy = _cut_index(cuts)
    split_inner = None
    if len(split_xy):  # the split cuts inside every split piece, in one call
        pieces = [piece for blk in blocks for piece in blk.pieces if not piece.on_boundary]
        p0 = np.array([np.asarray(piece.points[0], float) for piece in pieces]).reshape(-1, 2)
        p1 = np.array([np.asarray(piece.points[-1], float) for piece in pieces]).reshape(-1, 2)
        split_inner = {id(piece): inner for piece, inner in zip(pieces, _split_cuts(p0, p1, split_xy, tol))}
    for blk in blocks:
        row = []
        for kind, data, p0, p1 in _atoms(blk, b, cuts, tol, by_curve, split_xy, memo, split_inner):
            row.append([kind, data, len(ends), len(ends) + 1])
            ends.extend([p0, p1])
        atoms.append(row)
    ends = np.asarray(ends, float).reshape(-1, 2)
    from scipy.spatial import cKDTree

    labels = components(len(ends), np.array(sorted(cKDTree(ends).query_pairs(tol)), dtype=np.int64))
    _, first, vertex_of = np.unique(labels, return_index=True, return_inverse=True)
    vertices = ends[first]
    vertex_of = vertex_of.tolist()
    for row in atoms:
        for atom in row:
            atom[2], atom[3] = vertex_of[atom[2]], vertex_of[atom[3]]
    # a split ending within rounding of a curve end leaves a sliver of that
    # curve shorter than the tolerance: its two ends are one vertex, drop it
    atoms = [[a for a in row if a[2] != a[3]] for row in atoms]
    # 2. which vertices are corners of the edge graph
    is_vertex = np.zeros(len(vertices), dtype=bool)
    touching = [set() for _ in vertices]
    on_curve = []  # both ends of every boundary atom
    for row in atoms:
        for kind, data, u, v in row:
            key = (kind, data) if kind == "b" else (kind, data, min(u, v), max(u, v))
            touching[u].add(key)
            touching[v].add(key)
            if kind == "b":
                on_curve += (u, v)
    is_vertex[on_curve] = True
    is_vertex |= np.array([len(t) != 2 for t in touching])
    tree = cKDTree(vertices)  # one tree for every look-up below
    quads_at = []  # per block: vertex -> n
    for blk in blocks:
        at = {}
        if len(blk.corner_points):
            d, idx = tree.query(blk.corner_points)
            for dist, vi, n in zip(d, idx, blk.corner_quads):
                if dist <= 1e3 * tol:
                    at[int(vi)] = int(n)
                    if n != 2:
                        is_vertex[vi] = True
        quads_at.append(at)
    if len(b.corners):
        d, idx = tree.query(b.corners.position)
        is_vertex[idx[d <= 1e3 * tol]] = True
    cut_vertices = np.zeros(0, dtype=np.int64)
    if len(cuts):
        d, cut_vertices = tree.query(np.array([c[3] for c in cuts], float))
        if np.any(d > 1e3 * tol):
            raise MeshingError("a template's spoke end is not on its block's outline")
        is_vertex[cut_vertices] = True
    # 3. edges: chains of atoms between vertices
    edges, edge_of = [], {}
    block_chains = []
    is_vertex = is_vertex.tolist()
    for bi, row in enumerate(atoms):
        starts = [k for k, a in enumerate(row) if is_vertex[a[2]]]
        if not starts:
            raise MeshingError(f"block {bi} has no corner: a closed loop needs splits before it can be meshed")
        k0 = starts[0]
        row = row[k0:] + row[:k0]
        chains, current = [], []
        for atom in row:
            if current and is_vertex[atom[2]]:
                chains.append(current)
                current = []
            current.append(atom)
        chains.append(current)
        walked = []
        for chain in chains:
            key = frozenset((a[0], a[1]) if a[0] == "b" else (a[0], a[1], min(a[2], a[3]), max(a[2], a[3]))
                            for a in chain)
            if key not in edge_of:
                edge_of[key] = len(edges)
                edges.append(_make_edge(b, vertices, chain, memo))
            e = edge_of[key]
            walked.append((e, edges[e].start == chain[0][2] and edges[e].end == chain[-1][3]))
        block_chains.append(walked)
    # 4. logical sides
    sides_out = []
    for bi, walked in enumerate(block_chains):
        at = quads_at[bi]
        starts = [edges[e].start if fw else edges[e].end for e, fw in walked]
        corner_pos = [k for k, v in enumerate(starts) if at.get(v, 2) == 1]
        sides = []
        for j, k in enumerate(corner_pos):
            stop = corner_pos[(j + 1) % len(corner_pos)]
            span = (stop - k) % len(walked) or len(walked)
            sides.append(tuple(walked[(k + s) % len(walked)] for s in range(span)))
        sides_out.append(BlockSides(bi, np.array([starts[k] for k in corner_pos], dtype=np.int64), tuple(sides)))
    return EdgeGraph(vertices, tuple(edges), tuple(sides_out), np.asarray(cut_vertices, dtype=np.int64))


def _make_edge(b, vertices, chain, memo=None) -> Edge:
    start, end = chain[0][2], chain[-1][3]
    if chain[0][0] == "b":
        c, t0, t1 = chain[0][1]
        key = ("length", c, t0, t1)
        memo = {} if memo is None else memo
        if key not in memo:
            memo[key] = float(b.curves[c].length_between(t0, t1)[0])
        return Edge(start, end, c, t0, t1, vertices[[start, end]], -1, memo[key])
    pts = vertices[[start] + [a[3] for a in chain]]  # the same rows, one fancy index
    return Edge(start, end, -1, float("nan"), float("nan"), pts, int(chain[0][1]),
                float(np.sum(row_norms(np.diff(pts, axis=0)))))



# templates.place_spoke_ends as it was (dataclasses.replace, its polyline
# tables recomputed), for tests/meshing/test_edge_graph_shortcut.py
import bisect  # noqa: E402
import dataclasses  # noqa: E402

from medial_cad.core.fastnum import linspace, linspace_at, norm_is_sqrt  # noqa: E402
from medial_cad.meshing.templates import TemplateKind  # noqa: E402


def place_spoke_ends(boundary, graph, templates, keep_off: float = 0.02, snap: float = 0.02) -> tuple:
    """M_i for every midpoint template: the point of side i closest to the
    centre, at least ``keep_off`` of the side's length from its corners, and
    moved onto an existing vertex of the side within ``snap`` of its length.

    Returns ``(templates, cuts)``: the templates with ``spoke_ends`` set, and
    the new vertices for :func:`~.sides.edge_graph` (``cuts``).
    """
    from medial_cad.meshing.sides import edge_samples

    out, cuts = [], []
    # every side edge of a midpoint template sampled once (an edge two blocks
    # share too), all in one call
    needed = list(dict.fromkeys(e for sides, tpl in zip(graph.blocks, templates)
                                if tpl.kind is TemplateKind.MIDPOINT for side in sides.sides for e, _ in side))
    arcs = {}
    sampled = dict(zip(needed, edge_samples(boundary, [graph.edges[e] for e in needed], 64, arcs)))
    arc_table = {needed[k]: v for k, v in arcs.items()}
    for sides, tpl in zip(graph.blocks, templates):
        if tpl.kind is not TemplateKind.MIDPOINT:
            out.append(tpl)
            continue
        # each side edge's sample nearest the centre (the first of equals),
        # for all the template's sides at once
        walk = [ef for side in sides.sides for ef in side]
        rows = np.stack([sampled[e] if forward else sampled[e][::-1] for e, forward in walk]) - tpl.centre
        dist = row_norms(rows.reshape(-1, 2)).reshape(len(walk), -1)
        nearest = np.argmin(dist, axis=1)
        if norm_is_sqrt():  # np.linalg.norm(rows[i, k]) is dist[i, k]
            dist = dist[np.arange(len(walk)), nearest].tolist()
        else:
            dist = [np.linalg.norm(rows[i, k]) for i, k in enumerate(nearest)]
        nearest = nearest.tolist()
        ends = []
        first = 0  # the side's first edge in walk
        for side in sides.sides:
            lengths = [graph.edges[e].length for e, _ in side]
            starts = [0.0]  # np.cumsum's running sums, in the same order
            for length in lengths:
                starts.append(starts[-1] + length)
            total = starts[-1]
            best = None  # (distance, arc position)
            for i in range(len(side)):
                if best is None or dist[first + i] < best[0]:
                    # s0 + linspace(0, length, samples)[k], the one element
                    best = (dist[first + i], starts[i] + linspace_at(0.0, lengths[i], rows.shape[1], nearest[first + i]))
            first += len(side)
            lo, hi = keep_off * total, (1 - keep_off) * total
            at = float(min(max(best[1], lo), hi))  # np.clip's value (NaN kept)
            near = [abs(s0 - at) for s0 in starts[1:-1]]
            if near and min(near) <= snap * total:  # an existing vertex of the side
                j = near.index(min(near)) + 1  # np.argmin: the first of equals
                e, forward = side[j]
                ends.append(graph.vertices[graph.edges[e].start if forward else graph.edges[e].end])
                continue
            j = min(max(bisect.bisect_right(starts, at) - 1, 0), len(side) - 1)  # np.searchsorted(…, "right")
            e, forward = side[j]
            edge = graph.edges[e]
            local = np.float64(at - starts[j]) / lengths[j]
            local = local if forward else 1.0 - local
            if edge.on_boundary:
                crv = boundary.curves[edge.curve]
                if e in arc_table:  # edge_samples' own parameter grid and arc lengths
                    grid, cum = arc_table[e]
                else:
                    grid = linspace(edge.t0, edge.t1, 129)
                    cum = np.concatenate([[0.0], np.cumsum(crv.length_between(grid[:-1], grid[1:]))])
                t = float(np.interp(local * cum[-1], cum, grid))
                point = crv.evaluate(t)[0]
                cuts.append(("b", edge.curve, t, point))
            else:
                seg = row_norms(np.diff(edge.points, axis=0))
                cum = np.concatenate([[0.0], np.cumsum(seg)])
                point = np.array([np.interp(local * cum[-1], cum, edge.points[:, 0]),
                                  np.interp(local * cum[-1], cum, edge.points[:, 1])])
                cuts.append(("s", edge.split, float("nan"), point))
            ends.append(point)
        out.append(dataclasses.replace(tpl, spoke_ends=np.asarray(ends, float)))
    return tuple(out), cuts
