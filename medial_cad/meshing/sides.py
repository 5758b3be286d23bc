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

The nodes along the edges are placed by :mod:`.node_placement` (its
functions are importable from here too).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..core.fastnum import row_norms
from ..core.geometry import Arc, Line
from ..core.graphs import components
from ._arrays import trig_is_elementwise
from .errors import MeshingError
from .node_placement import edge_nodes, edge_samples, edges_nodes, polyline_arc_length, side_polyline  # noqa: F401

_SUM = np.add.reduce  # np.sum of a 1-D array, without its dispatch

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


def _atoms(block, by_curve, split_inner):
    """(kind, key data, start, end) for every atom of a block's outer cycle,
    cut at the cuts lying inside them (``by_curve``: curve -> the parameters
    of its boundary cuts; ``split_inner``: id(piece) -> :func:`_split_cuts`
    of each split piece, or None without split cuts). A boundary atom's ends
    are ``(curve, parameter)`` keys for :func:`_curve_points`, a split atom's
    its (2,) points."""
    out = []
    for piece in block.pieces:
        if piece.on_boundary:
            for c, t0, t1 in piece.intervals:
                c = int(c)
                inner = sorted(t for t in by_curve.get(c, ()) if t0 + 1e-9 * (t1 - t0) < t < t1 - 1e-9 * (t1 - t0))
                ts = [float(t0)] + inner + [float(t1)]
                for ta, tb in zip(ts[:-1], ts[1:]):
                    out.append(("b", (c, ta, tb), (c, ta), (c, tb)))
        else:
            p0, p1 = np.asarray(piece.points[0], float), np.asarray(piece.points[-1], float)
            inner = split_inner[id(piece)] if split_inner is not None else ()
            pts = [p0] + [xy for _, xy in sorted(inner, key=lambda x: x[0])] + [p1]
            for pa, pb in zip(pts[:-1], pts[1:]):
                out.append(("s", int(piece.split), pa, pb))
    return out


def _batched(curve) -> bool:
    """Whether ``curve.evaluate`` of an array gives every element the point
    its own call gives (a line's arithmetic is element-wise; an arc's is,
    given :func:`trig_is_elementwise`)."""
    kind = type(curve)
    return kind is Line or (kind is Arc and trig_is_elementwise())


def _curve_points(boundary, keys, memo) -> None:
    """``memo[(c, t)] = boundary.curves[c].evaluate(t)[0]`` for every key
    ``(c, t)`` not in ``memo`` yet, bit for bit: the parameters on one line
    or arc evaluated in one call, the other curves' one by one."""
    groups, batched = {}, {}
    for key in keys:
        if key not in memo:
            c, t = key
            if c not in batched:
                batched[c] = _batched(boundary.curves[c])
            if batched[c]:
                groups.setdefault(c, {})[t] = None
            else:
                memo[key] = boundary.curves[c].evaluate(t)[0]
    for c, ts in groups.items():
        ts = list(ts)
        xy = boundary.curves[c].evaluate(np.array(ts, dtype=float))
        for t, row in zip(ts, xy):
            memo[(c, t)] = row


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
    by_curve, split_xy = _cut_index(cuts)
    split_inner = None
    if len(split_xy):  # the split cuts inside every split piece, in one call
        pieces = [piece for blk in blocks for piece in blk.pieces if not piece.on_boundary]
        p0 = np.array([np.asarray(piece.points[0], float) for piece in pieces]).reshape(-1, 2)
        p1 = np.array([np.asarray(piece.points[-1], float) for piece in pieces]).reshape(-1, 2)
        split_inner = {id(piece): inner for piece, inner in zip(pieces, _split_cuts(p0, p1, split_xy, tol))}
    rows = [_atoms(blk, by_curve, split_inner) for blk in blocks]
    _curve_points(b, [key for row in rows for a in row if a[0] == "b" for key in a[2:]], memo)
    atoms = []  # per block, list of [kind, data, start end, end end]
    ends = []
    for row in rows:
        out = []
        for kind, data, p0, p1 in row:
            out.append([kind, data, len(ends), len(ends) + 1])
            if kind == "b":
                p0, p1 = memo[p0], memo[p1]
            ends.append(p0)
            ends.append(p1)
        atoms.append(out)
    ends = np.asarray(ends, float).reshape(-1, 2)
    from scipy.spatial import cKDTree

    # the pairs in the tree's order: components labels by each component's
    # lowest item, whatever the order of the pairs
    labels = components(len(ends), cKDTree(ends).query_pairs(tol, output_type="ndarray"))
    first, vertex_of = _first_of_each(labels)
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
        for atom in row:
            kind, data, u, v = atom
            key = (kind, data) if kind == "b" else (kind, data, min(u, v), max(u, v))
            atom.append(key)  # the atom's identity, for its edge's key below
            touching[u].add(key)
            touching[v].add(key)
            if kind == "b":
                on_curve += (u, v)
    is_vertex[on_curve] = True
    is_vertex |= np.array([len(t) != 2 for t in touching])
    # every look-up below in one query of one tree (each point's nearest
    # vertex is its own search: the same answer as a query of its own)
    corner_counts = [len(blk.corner_points) for blk in blocks]
    queries = [np.asarray(blk.corner_points, float).reshape(-1, 2) for blk in blocks]
    queries.append(np.asarray(b.corners.position, float).reshape(-1, 2) if len(b.corners) else np.zeros((0, 2)))
    queries.append(np.array([c[3] for c in cuts], float).reshape(-1, 2))
    dist, nearest = cKDTree(vertices).query(np.concatenate(queries))
    n_corners = sum(corner_counts)
    n_face = len(queries[-2])
    dist_list, nearest_list = dist[:n_corners].tolist(), nearest[:n_corners].tolist()
    quads_at = []  # per block: vertex -> n
    at0 = 0
    for blk, count in zip(blocks, corner_counts):
        at = {}
        for d, vi, n in zip(dist_list[at0:at0 + count], nearest_list[at0:at0 + count], blk.corner_quads.tolist()):
            if d <= 1e3 * tol:
                at[vi] = n
                if n != 2:
                    is_vertex[vi] = True
        at0 += count
        quads_at.append(at)
    if n_face:
        d, idx = dist[n_corners:n_corners + n_face], nearest[n_corners:n_corners + n_face]
        is_vertex[idx[d <= 1e3 * tol]] = True
    cut_vertices = np.zeros(0, dtype=np.int64)
    if len(cuts):
        d, cut_vertices = dist[n_corners + n_face:], nearest[n_corners + n_face:]
        if np.any(d > 1e3 * tol):
            raise MeshingError("a template's spoke end is not on its block's outline")
        is_vertex[cut_vertices] = True
    # 3. edges: chains of atoms between vertices
    chains_of_edges, edge_of = [], {}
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
            key = frozenset(a[4] for a in chain)
            e = edge_of.get(key)
            if e is None:
                e = edge_of[key] = len(chains_of_edges)
                chains_of_edges.append(chain)
            first_chain = chains_of_edges[e]
            walked.append((e, first_chain[0][2] == chain[0][2] and first_chain[-1][3] == chain[-1][3]))
        block_chains.append(walked)
    edges = _make_edges(b, vertices, chains_of_edges, memo)
    # 4. logical sides
    sides_out = []
    for bi, walked in enumerate(block_chains):
        at = quads_at[bi]
        starts = [edges[e].start if fw else edges[e].end for e, fw in walked]
        corner_pos = [k for k, v in enumerate(starts) if at.get(v, 2) == 1]
        sides = []
        twice = walked + walked  # walked[(k + s) % len(walked)] for s < len(walked) is twice[k + s]
        for j, k in enumerate(corner_pos):
            stop = corner_pos[(j + 1) % len(corner_pos)]
            span = (stop - k) % len(walked) or len(walked)
            sides.append(tuple(twice[k:k + span]))
        sides_out.append(BlockSides(bi, np.array([starts[k] for k in corner_pos], dtype=np.int64), tuple(sides)))
    return EdgeGraph(vertices, tuple(edges), tuple(sides_out), np.asarray(cut_vertices, dtype=np.int64))


_EDGE_FIELDS = tuple(f.name for f in dataclasses.fields(Edge))


def _edge(start, end, curve, t0, t1, points, split, length) -> Edge:
    """``Edge(start, end, curve, t0, t1, points, split, length)``: the same
    instance dict, set in one update instead of the frozen dataclass's
    ``object.__setattr__`` per field (Edge has no ``__post_init__``, no
    defaults and no slots; tests/meshing/test_edge_graph_shortcut.py)."""
    edge = _NEW(Edge)
    edge.__dict__.update(zip(_EDGE_FIELDS, (start, end, curve, t0, t1, points, split, length)))
    return edge


_NEW = object.__new__


def _first_of_each(labels) -> tuple:
    """``np.unique(labels, return_index=True, return_inverse=True)[1:]``: for
    labels numbered in order of first appearance (0, then each new one the
    next number), as :func:`~medial_cad.core.graphs.components` numbers
    them, each label's first index and the labels themselves; other labels
    go to np.unique."""
    labels = np.asarray(labels)
    if len(labels) and labels.dtype.kind in "iu":
        top = np.maximum.accumulate(labels)
        new = np.empty(len(labels), dtype=bool)
        new[0] = True
        np.greater(top[1:], top[:-1], out=new[1:])
        first = np.flatnonzero(new)
        if labels[0] == 0 and np.array_equal(labels[first], np.arange(len(first))):
            return first, labels.astype(np.intp, copy=False)
    _, first, inverse = np.unique(labels, return_index=True, return_inverse=True)
    return first, inverse


def _make_edges(b, vertices, chains, memo) -> list:
    """One :class:`Edge` per chain of atoms, bit for bit what one call per
    edge gives (a boundary edge's exact arc length ``length_between(t0,
    t1)``, a split edge's polyline and the sum of its segment lengths): the
    lengths of the boundary edges on one line or arc in one call (their
    arithmetic is element-wise), every split edge's segments in one array."""
    groups = {}  # curve -> [(t0, t1)] of the lengths still to measure
    splits = []  # indices of split chains
    for k, chain in enumerate(chains):
        if chain[0][0] == "b":
            c, t0, t1 = chain[0][1]
            key = ("length", c, t0, t1)
            if key in memo:
                continue
            crv = b.curves[c]
            if type(crv) in (Line, Arc):
                groups.setdefault(c, []).append((t0, t1))
            else:
                memo[key] = float(crv.length_between(t0, t1)[0])
        else:
            splits.append(k)
    for c, spans in groups.items():
        lengths = b.curves[c].length_between(np.array([s[0] for s in spans], dtype=float),
                                             np.array([s[1] for s in spans], dtype=float)).tolist()
        for (t0, t1), length in zip(spans, lengths):
            memo[("length", c, t0, t1)] = length
    split_points, split_lengths = {}, {}
    if splits:
        index, bounds = [], []
        for k in splits:
            chain = chains[k]
            bounds.append(len(index))
            index.append(chain[0][2])
            index.extend(a[3] for a in chain)
        bounds.append(len(index))
        pts = np.take(vertices, index, axis=0)  # vertices[index], faster
        norms = row_norms(pts[1:] - pts[:-1])  # np.diff's rows, across chain joins too (not read)
        for k, lo, hi in zip(splits, bounds[:-1], bounds[1:]):
            split_points[k] = pts[lo:hi].copy()
            split_lengths[k] = float(_SUM(norms[lo:hi - 1]))
    ends = np.take(vertices, [i for chain in chains for i in (chain[0][2], chain[-1][3])], axis=0).reshape(-1, 2, 2)
    edges = []
    for k, chain in enumerate(chains):
        start, end = chain[0][2], chain[-1][3]
        if chain[0][0] == "b":
            c, t0, t1 = chain[0][1]
            edges.append(_edge(start, end, c, t0, t1, ends[k], -1, memo[("length", c, t0, t1)]))
        else:
            edges.append(_edge(start, end, -1, float("nan"), float("nan"), split_points[k], int(chain[0][1]),
                              split_lengths[k]))
    return edges
