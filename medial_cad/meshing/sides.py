"""The edge graph of a decomposition: the curves the interval assignment
gives one integer each, and every block's logical sides as chains of them.

A block's boundary (``Block.pieces``) is cut into *atoms*: every interval of a
boundary piece on one exact curve, and every segment of a split. Atom ends
are grouped into *vertices* (points closer than ``1e-9`` of the face's
diagonal are one). An **edge** is a maximal chain of atoms whose inner
vertices are nobody's corner: a split's inner medial points that no other
split meets and where every block goes straight on (n = 2) are inside an
edge; every boundary curve end, every face corner, every split end and every
block corner with n ≠ 2 is a vertex. So an edge lies on one boundary curve
or on one split, both neighbours of a split see the same edges, and a shared
side gets one interval count by construction.

A block's **logical sides** are the chains of edges between its corners
with n = 1 (paper §4: an m-sided block has m such corners).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..core.graphs import components
from ..core.fastnum import linspace, row_norms
from .errors import MeshingError

__all__ = ["Edge", "BlockSides", "EdgeGraph", "edge_graph", "edge_nodes", "edge_samples", "edges_nodes", "side_polyline"]


@dataclasses.dataclass(frozen=True, eq=False)
class Edge:
    """One curve of the edge graph, from vertex ``start`` to vertex ``end``.

    Attributes
    ----------
    start, end : int — vertex indices
    curve : int — the boundary curve it lies on, or -1 for a split edge
    t0, t1 : float — its parameter range on ``curve`` (in the curve's
        direction, so ``t0 < t1``; nan for a split edge)
    points : (k, 2) float64 — the polyline of a split edge (its atoms'
        ends), or the two end points of a boundary edge
    split : int — the split it belongs to, or -1
    length : float — exact arc length
    """

    start: int
    end: int
    curve: int
    t0: float
    t1: float
    points: np.ndarray
    split: int
    length: float

    @property
    def on_boundary(self) -> bool:
        return self.curve >= 0


@dataclasses.dataclass(frozen=True)
class BlockSides:
    """The logical sides of one block.

    Attributes
    ----------
    block : int — index into ``Decomposition.blocks``
    corners : (m,) int64 — vertex of each logical corner, counter-clockwise;
        side i runs from ``corners[i]`` to ``corners[(i + 1) % m]``
    sides : tuple of m tuples of (edge, forward) — the edges along side i in
        walking order; ``forward`` is true when the block walks the edge from
        its ``start`` to its ``end``
    """

    block: int
    corners: np.ndarray
    sides: tuple

    @property
    def m(self) -> int:
        return len(self.sides)


@dataclasses.dataclass(frozen=True, eq=False)
class EdgeGraph:
    """Vertices, edges and block sides of a decomposition.

    Attributes
    ----------
    vertices : (v, 2) float64
    edges : tuple of Edge
    blocks : tuple of BlockSides — one per block, in the decomposition's order
    cut_vertices : (k,) int64 — the vertex of each of the ``cuts`` given
    """

    vertices: np.ndarray
    edges: tuple
    blocks: tuple
    cut_vertices: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros(0, dtype=np.int64))

    def edges_on_curve(self, curve: int) -> list:
        """Indices of the edges lying on boundary curve ``curve``."""
        return [i for i, e in enumerate(self.edges) if e.curve == curve]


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


def edge_nodes(boundary, edge: Edge, n: int, sizing=None) -> tuple:
    """``n + 1`` nodes along ``edge`` from its start to its end:
    ``(xy (n+1, 2), curve (n+1,), param (n+1,))``.

    Nodes of a boundary edge lie exactly on its curve (``curve`` and
    ``param`` give them), spaced by ``sizing`` (a :class:`~.sizing.Sizing`:
    finer where the curve bends) or evenly by arc length; nodes of a split
    edge lie on its polyline, evenly spaced (``curve`` -1, ``param`` nan).
    """
    n = int(n)
    if n < 1:
        raise MeshingError(f"an edge needs at least one interval, got {n}")
    if edge.on_boundary and sizing is not None:
        t = sizing.params(boundary.curves[edge.curve], edge.t0, edge.t1, n)
        return boundary.curves[edge.curve].evaluate(t), np.full(n + 1, edge.curve, dtype=np.int64), t
    fraction = linspace(0.0, 1.0, n + 1)
    if not edge.on_boundary:
        seg = row_norms(np.diff(edge.points, axis=0))
        cum = np.concatenate([[0.0], np.cumsum(seg)])
        s = fraction * cum[-1]
        xy = np.column_stack([np.interp(s, cum, edge.points[:, 0]), np.interp(s, cum, edge.points[:, 1])])
        xy[0], xy[-1] = edge.points[0], edge.points[-1]
        return xy, np.full(n + 1, -1, dtype=np.int64), np.full(n + 1, np.nan)
    crv = boundary.curves[edge.curve]
    grid = linspace(edge.t0, edge.t1, 129)
    cum = np.concatenate([[0.0], np.cumsum(crv.length_between(grid[:-1], grid[1:]))])
    goal = fraction * cum[-1]
    t = np.interp(goal, cum, grid)
    for _ in range(3):  # Newton on s(t) = goal, exact arc length
        inner = t[1:-1]
        s = crv.length_between(np.full(len(inner), edge.t0), inner)
        speed = row_norms(crv.derivative(inner))
        t[1:-1] = np.clip(inner - (s - goal[1:-1]) / np.maximum(speed, 1e-300), edge.t0, edge.t1)
    t[0], t[-1] = edge.t0, edge.t1
    return crv.evaluate(t), np.full(n + 1, edge.curve, dtype=np.int64), t


def _elementwise_curves() -> tuple:
    # curves whose length_between, derivative and evaluate work element by
    # element (no sums along the array), so one call on many edges' samples
    # gives each edge's own numbers
    from ..core.geometry import Arc, Line

    return Line, Arc


def edge_samples(boundary, edges, n: int, arcs: dict | None = None) -> list:
    """``[edge_nodes(boundary, e, n)[0] for e in edges]`` (arc-length spacing,
    no sizing), bit for bit, with the boundary edges on one line or arc
    sampled together: the same element-wise operations on the rows of one
    array instead of one small array per edge. ``arcs`` (a dict), if given,
    receives index -> (parameter grid (129,), arc length from the edge's
    start (129,)) of those edges: edge_nodes' first guess, for reuse."""
    n = int(n)
    out = [None] * len(edges)
    groups = {}
    batched = _elementwise_curves()
    for k, e in enumerate(edges):
        if n >= 2 and e.on_boundary and type(boundary.curves[e.curve]) in batched:
            groups.setdefault(e.curve, []).append(k)
        else:
            out[k] = edge_nodes(boundary, e, n)[0]
    fraction = linspace(0.0, 1.0, n + 1)
    for c, ks in groups.items():
        crv, m = boundary.curves[c], len(ks)
        t0 = np.array([edges[k].t0 for k in ks], float)
        t1 = np.array([edges[k].t1 for k in ks], float)
        grid = np.stack([linspace(edges[k].t0, edges[k].t1, 129) for k in ks])
        ds = crv.length_between(grid[:, :-1].ravel(), grid[:, 1:].ravel()).reshape(m, 128)
        cum = np.concatenate([np.zeros((m, 1)), np.cumsum(ds, axis=1)], axis=1)
        goal = fraction[None, :] * cum[:, -1:]
        t = np.stack([np.interp(goal[i], cum[i], grid[i]) for i in range(m)])
        lo, hi, inner_goal = np.repeat(t0, n - 1), np.repeat(t1, n - 1), goal[:, 1:-1].ravel()
        for _ in range(3):  # edge_nodes' Newton steps
            inner = t[:, 1:-1].ravel()
            s = crv.length_between(lo, inner)
            speed = row_norms(crv.derivative(inner))
            t[:, 1:-1] = np.clip(inner - (s - inner_goal) / np.maximum(speed, 1e-300), lo, hi).reshape(m, n - 1)
        t[:, 0], t[:, -1] = t0, t1
        xy = crv.evaluate(t.ravel()).reshape(m, n + 1, 2)
        for i, k in enumerate(ks):
            out[k] = xy[i]
            if arcs is not None:
                arcs[k] = (grid[i], cum[i])
    return out


def edges_nodes(boundary, edges, counts, sizing) -> list:
    """``[edge_nodes(boundary, e, n, sizing) for e, n in zip(edges, counts)]``,
    bit for bit, with the nodes of all edges on one line or arc evaluated in
    one call (the parameters are each edge's own)."""
    out = [None] * len(edges)
    groups = {}
    batched = _elementwise_curves()
    for k, (e, n) in enumerate(zip(edges, counts)):
        n = int(n)
        if n >= 1 and e.on_boundary and type(boundary.curves[e.curve]) in batched:
            groups.setdefault(e.curve, []).append((k, sizing.params(boundary.curves[e.curve], e.t0, e.t1, n)))
        else:
            out[k] = edge_nodes(boundary, e, n, sizing)
    for c, items in groups.items():
        xy = boundary.curves[c].evaluate(np.concatenate([t for _, t in items]))
        at = 0
        for k, t in items:
            out[k] = xy[at:at + len(t)], np.full(len(t), c, dtype=np.int64), t
            at += len(t)
    return out


def side_polyline(boundary, graph: EdgeGraph, walk, per_edge: int = 32) -> tuple:
    """A logical side (a chain of ``(edge index, forward)``) sampled as a
    polyline: ``(points (k, 2), arclength (k,))`` from its first corner."""
    pieces = []
    for e, forward in walk:
        xy, _, _ = edge_nodes(boundary, graph.edges[e], per_edge)
        pieces.append(xy if forward else xy[::-1])
    pts = np.concatenate([pieces[0]] + [p[1:] for p in pieces[1:]])
    return pts, np.concatenate([[0.0], np.cumsum(row_norms(np.diff(pts, axis=0)))])
