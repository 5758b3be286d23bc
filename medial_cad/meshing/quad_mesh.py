"""Stage 6: the block-structured quad mesh of a decomposition.

:func:`mesh_decomposition` chains the meshing steps: the edge graph
(:mod:`.sides`), one template per block (:mod:`.templates`), the interval
assignment (:mod:`.intervals`), node placement on the exact boundary curves,
transfinite interpolation of every sub-block (:mod:`.tfi`) and smoothing
(:mod:`.smoothing`: a regularising relaxation, then a polish of the worst
corners).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from . import _kernels
from ..core.fastnum import grid
from .errors import MeshingError
from .intervals import IntervalAssignment, assign_intervals
from .node_placement import edges_nodes
from .sizing import Sizing
from .relaxation import relax
from .smoothing import corner_jacobians, polish, untangle
from .templates import TemplateKind, template_layout
from .tfi import transfinite

__all__ = ["QuadMesh", "SubBlock", "mesh_decomposition", "DEFAULT_RELATIVE_SIZE", "DEFAULT_SAGITTA"]

DEFAULT_RELATIVE_SIZE = 1.0 / 40.0
"""Default target element size h, relative to the face's bounding-box diagonal."""

DEFAULT_SAGITTA = 0.01
"""Default curvature sizing (:mod:`.sizing`): a boundary interval's chord
strays from the curve by at most this fraction of h (a chord c on radius R
strays c²/(8R)). At the default size a circle then loses well under 1e-3 of
its area to the chords."""


@dataclasses.dataclass(frozen=True, eq=False)
class SubBlock:
    """One structured sub-block: ``nodes[i, j]`` is the mesh node at grid
    position (i, j), 0 <= i <= ni, 0 <= j <= nj; the quad (i, j) is
    ``nodes[i, j], nodes[i+1, j], nodes[i+1, j+1], nodes[i, j+1]`` (CCW).

    Attributes
    ----------
    block : int — index into ``Decomposition.blocks``
    part : int — which quad of the block's template (0 for a grid; the
        corner index i of a midpoint template)
    nodes : (ni + 1, nj + 1) int64
    """

    block: int
    part: int
    nodes: np.ndarray

    @property
    def shape(self) -> tuple:
        """(ni, nj): intervals in each direction."""
        return self.nodes.shape[0] - 1, self.nodes.shape[1] - 1


@dataclasses.dataclass(frozen=True, eq=False)
class QuadMesh:
    """A conforming, block-structured quad mesh of a face.

    Attributes
    ----------
    points : (n, 2) float64 — in the face's local frame
    quads : (q, 4) int64 — node indices, counter-clockwise
    sub_blocks : tuple of SubBlock — the structured grids, which together
        hold every quad exactly once
    node_curve : (n,) int64 — boundary curve of each node on the boundary,
        -1 inside; ``node_param`` (n,) float64 its parameter there (nan inside)
    centre_nodes : dict — node index -> singularity indices realised by a
        midpoint template's centre
    intervals : IntervalAssignment
    templates : tuple of Template
    size : float — the target size h used
    """

    points: np.ndarray
    quads: np.ndarray
    sub_blocks: tuple
    node_curve: np.ndarray
    node_param: np.ndarray
    centre_nodes: dict
    intervals: IntervalAssignment
    templates: tuple
    size: float

    @property
    def n_points(self) -> int:
        return len(self.points)

    @property
    def n_quads(self) -> int:
        return len(self.quads)

    def write(self, path, file_format: str | None = None) -> None:
        """Write the mesh with meshio (see :func:`medial_cad.meshing.export.write_mesh`)."""
        from .export import write_mesh

        write_mesh(self, path, file_format)


def _ints(values) -> list:
    """``[int(c) for c in values]`` (an integer array's ``tolist`` gives those ints)."""
    if type(values) is np.ndarray and values.dtype.kind in "iu":
        return values.tolist()
    return [int(c) for c in values]


def _floats(values) -> list:
    """``[float(t) for t in values]`` (a float64 array's ``tolist`` gives those floats)."""
    if type(values) is np.ndarray and values.dtype == np.float64:
        return values.tolist()
    return [float(t) for t in values]


class _Nodes:
    """The mesh nodes so far: positions in a growing (capacity, 2) buffer,
    boundary curve and parameter in lists."""

    def __init__(self, capacity: int = 1024):
        self.buf = np.empty((capacity, 2))
        self.n = 0
        self.curve, self.param = [], []

    def _grow(self, k: int) -> int:
        start = self.n
        if start + k > len(self.buf):
            buf = np.empty((max(2 * len(self.buf), start + k), 2))
            buf[:start] = self.buf[:start]
            self.buf = buf
        self.n = start + k
        return start

    def add(self, xy, curve=-1, param=np.nan) -> int:
        at = self._grow(1)
        self.buf[at] = xy
        self.curve.append(int(curve))
        self.param.append(float(param))
        return at

    def add_many(self, xy, curve=None, param=None) -> np.ndarray:
        rows = np.asarray(xy, float).reshape(-1, 2)
        start = self._grow(len(rows))
        self.buf[start:self.n] = rows
        self.curve.extend([-1] * len(rows) if curve is None else _ints(curve))
        self.param.extend([np.nan] * len(rows) if param is None else _floats(param))
        return np.arange(start, self.n)

    def reserve(self, k: int) -> np.ndarray:
        """Ids for ``k`` inner nodes whose positions come later (:meth:`fill`)."""
        start = self._grow(k)
        self.curve.extend([-1] * k)
        self.param.extend([np.nan] * k)
        return np.arange(start, self.n)

    def xy(self, ids) -> np.ndarray:
        return np.take(self.buf, ids, axis=0)  # self.buf[ids], faster for integer ids

    @property
    def points(self) -> np.ndarray:
        return self.buf[:self.n].copy()


def _edge_node_ids(nodes, vertex_node, graph, placed) -> list:
    """Every edge's node ids (start vertex, inner nodes, end vertex), its
    nodes added to ``nodes`` (``vertex_node``: vertex -> node, extended)
    as adding them one by one does (the test's reference: an ``add`` for each new
    vertex, an ``add_many`` for each edge's inner nodes; a boundary edge's
    ends then given its own curve, parameter and point, the last such
    edge's winning): the same ids, rows and lists, with one buffer write
    for all the rows and one array for all the ids."""
    nan = float("nan")
    at = nodes.n
    rows, curves, params, flat, bounds, fixes = [], [], [], [], [0], []

    def vertex(v):
        nonlocal at
        node = vertex_node.get(v)
        if node is None:
            node = vertex_node[v] = at
            at += 1
            rows.append(graph.vertices[v].reshape(1, 2))
            curves.append(-1)
            params.append(nan)
        return node

    for e, (xy, curve, param) in zip(graph.edges, placed):
        start = vertex(e.start)
        k = len(xy) - 2
        inner = range(at, at + k)
        at += k
        rows.append(xy[1:-1])
        cs, ts = _ints(curve), _floats(param)
        curves.extend(cs[1:-1])
        params.extend(ts[1:-1])
        end = vertex(e.end)
        flat.append(start)
        flat.extend(inner)
        flat.append(end)
        bounds.append(len(flat))
        if e.on_boundary:
            fixes.append((start, cs[0], ts[0], xy[0]))
            fixes.append((end, cs[-1], ts[-1], xy[-1]))
    first = nodes._grow(at - nodes.n)
    if rows:
        nodes.buf[first:nodes.n] = np.concatenate(rows).reshape(-1, 2)
    nodes.curve.extend(curves)
    nodes.param.extend(params)
    for node, c, t, xy in fixes:
        nodes.curve[node], nodes.param[node] = c, t
        nodes.buf[node] = xy
    ids = np.array(flat, dtype=np.int64)
    return [ids[lo:hi] for lo, hi in zip(bounds[:-1], bounds[1:])]


def _grid_quads(grids) -> np.ndarray:
    """(q, 4) int64: every grid's quads (i, j) in row-major order, corners
    ``g[i, j], g[i+1, j], g[i+1, j+1], g[i, j+1]``, written into one array
    (what concatenating each grid's ``np.stack([...], axis=-1).reshape(-1, 4)``
    gives)."""
    sizes = [(g.shape[0] - 1) * (g.shape[1] - 1) for g in grids]
    out = np.empty((sum(sizes), 4), dtype=np.int64)
    at = 0
    for g, size in zip(grids, sizes):
        block = out[at:at + size].reshape(g.shape[0] - 1, g.shape[1] - 1, 4)
        block[..., 0] = g[:-1, :-1]
        block[..., 1] = g[1:, :-1]
        block[..., 2] = g[1:, 1:]
        block[..., 3] = g[:-1, 1:]
        at += size
    return out


def _sub_blocks(graph, templates, assignment, nodes, vertex_node, edge_ids) -> tuple:
    """``(sub_blocks, grids, centre_nodes, pending)``: every block's
    structured sub-blocks, their node grids, the midpoint templates' centre
    nodes, and per sub-block ``((bottom, right, top, left), inner)``, its
    sides' node ids and the ids reserved for its interior, which
    :func:`_interpolate` places. New nodes (a corner not on an edge yet, a
    centre, a spoke's inner nodes, the interiors) join ``nodes`` in block
    order; ``edge_ids``: each edge's node ids, as a list."""
    sub_blocks, grids, centre_nodes = [], [], {}
    pending = []

    def vnode(v):
        if v not in vertex_node:
            vertex_node[v] = nodes.add(graph.vertices[v])
        return vertex_node[v]

    for sides, tpl in zip(graph.blocks, templates):
        chains = []
        for corner, side in zip(sides.corners.tolist(), sides.sides):
            ids = [vnode(corner)]
            for e, forward in side:
                run = edge_ids[e]
                ids.extend(run[1:] if forward else run[-2::-1])  # the run, reversed when walked backwards
            chains.append(ids)
        if tpl.kind is TemplateKind.GRID:
            c0, c1, c2, c3 = (np.array(ids, dtype=np.int64) for ids in chains)
            parts = [(0, c0, c1, c2[::-1], c3[::-1])]
        else:
            m, s = tpl.m, assignment.spokes[sides.block].tolist()
            centre = nodes.add(tpl.centre)
            centre_nodes[centre] = tpl.singularities
            # spoke i from M_i to the centre, its inner nodes at the fractions
            # of linspace(0, 1, s_i + 1): every spoke's a + f (c − a) rows in
            # one array, added in spoke order (one add_many per spoke's ids)
            mids = [chains[i][s[(i - 1) % m]] for i in range(m)]
            a = np.repeat(np.take(nodes.buf, mids, axis=0), [k - 1 for k in s], axis=0)
            f = np.concatenate([grid(0.0, 1.0, k + 1)[1:-1] for k in s])
            inner = nodes.add_many(a + f[:, None] * (np.asarray(tpl.centre, float) - a)).tolist()
            spokes, at = [], 0
            for mid, k in zip(mids, s):
                spokes.append(np.array([mid, *inner[at:at + k - 1], centre], dtype=np.int64))
                at += k - 1
            chains = [np.array(ids, dtype=np.int64) for ids in chains]
            parts = []
            for i in range(m):
                prev = (i - 1) % m
                parts.append((i, chains[i][: s[prev] + 1], spokes[i], spokes[prev],
                              chains[prev][s[(i - 2) % m]:][::-1]))
        for part, bottom, right, top, left in parts:
            if len(bottom) != len(top) or len(left) != len(right):
                raise MeshingError(f"block {sides.block}: opposite sides of sub-block {part} have "
                                   f"{len(bottom) - 1}/{len(top) - 1} and {len(left) - 1}/{len(right) - 1} intervals")
        # the block's interiors reserved together: one run, each part's its next piece
        reserved = nodes.reserve(sum((len(p[1]) - 2) * (len(p[4]) - 2) for p in parts))
        at = 0
        for part, bottom, right, top, left in parts:
            ids = np.empty((len(bottom), len(left)), dtype=np.int64)
            ids[:, 0], ids[:, -1], ids[0, :], ids[-1, :] = bottom, top, left, right
            inner = reserved[at:at + (ids.shape[0] - 2) * (ids.shape[1] - 2)]
            at += len(inner)
            ids[1:-1, 1:-1] = inner.reshape(ids.shape[0] - 2, ids.shape[1] - 2)
            pending.append(((bottom, right, top, left), inner))
            sub_blocks.append(SubBlock(sides.block, part, ids))
            grids.append(ids)
    return sub_blocks, grids, centre_nodes, pending


def _interpolate(nodes, pending) -> None:
    """The interior nodes of every sub-block of ``pending`` (:func:`_sub_blocks`)
    placed by :func:`~.tfi.transfinite` of its sides: one compiled call for
    them all where the kernel is bound (the same numbers)."""
    if _kernels.transfinite_into is not None and pending:
        runs = [side for sides, _ in pending for side in sides]
        bounds = np.zeros(len(runs) + 1, dtype=np.int64)
        np.cumsum([len(run) for run in runs], out=bounds[1:])
        inner = np.array([ids[0] if len(ids) else 0 for _, ids in pending], dtype=np.int64)
        _kernels.transfinite_into(nodes.buf, np.concatenate(runs), bounds, inner)
        return
    for (bottom, right, top, left), inner in pending:
        grid_xy = transfinite(nodes.xy(bottom), nodes.xy(right), nodes.xy(top), nodes.xy(left))
        if len(inner):  # reserve's ids are one run: nodes.buf[inner] = …
            nodes.buf[inner[0]:inner[-1] + 1] = grid_xy[1:-1, 1:-1].reshape(-1, 2)


def mesh_decomposition(decomposition, size: float | None = None, counts: dict | None = None,
                       smoothing: int = 30, sagitta: float = DEFAULT_SAGITTA) -> QuadMesh:
    """The quad mesh of a decomposition.

    Parameters
    ----------
    decomposition : Decomposition — every block 3- to 6-sided, logically
        convex, a disc (``decomposition.valid``)
    size : float, optional — target element size h (absolute); default
        ``DEFAULT_RELATIVE_SIZE`` × the bounding-box diagonal
    counts : dict, optional — boundary curve index -> number of intervals
        along that curve (honoured exactly, or
        :class:`~.errors.IntervalAssignmentError`)
    smoothing : int — smoothing effort n: 2n plain Laplacian sweeps and n + 10
        relaxation iterations (:func:`~.relaxation.relax`), untangling of any
        fold left, then the polish of the worst corners (:func:`~.smoothing.polish`);
        0: the plain transfinite interpolation, for inspection: not checked
        for folds even in strict mode
    sagitta : float — curvature sizing: every boundary interval's chord
        stays within ``sagitta`` × h of its curve, so curves are resolved
        (a ``counts`` request below that is infeasible)

    Raises
    ------
    MeshingError
        for a decomposition with blocks no template meshes.
    """
    boundary = decomposition.singularities.medial_axis.boundary
    if decomposition.problems:
        raise MeshingError("the decomposition has blocks no template can mesh: " + "; ".join(decomposition.problems))
    if size is None:
        size = DEFAULT_RELATIVE_SIZE * boundary.diagonal
    if not (isinstance(size, (int, float, np.floating)) and math.isfinite(size) and size > 0):
        raise MeshingError(f"the target size must be a positive finite length, got {size!r}")
    if not (math.isfinite(sagitta) and sagitta > 0):
        raise MeshingError(f"sagitta must be a positive fraction of the size, got {sagitta!r}")
    layout = template_layout(decomposition)
    graph, templates = layout.graph, layout.templates
    sizing = Sizing(float(size), float(sagitta))
    assignment = assign_intervals(boundary, graph, templates, float(size), counts, sizing)
    nodes = _Nodes()
    vertex_node = {}
    edge_ids = _edge_node_ids(nodes, vertex_node, graph,
                              edges_nodes(boundary, graph.edges, assignment.edges, sizing))
    sub_blocks, grids, centre_nodes, pending = _sub_blocks(graph, templates, assignment, nodes, vertex_node,
                                                           [ids.tolist() for ids in edge_ids])
    # the interpolation reads only side nodes (edges, spokes, centres), never
    # another sub-block's inner ones, so it can wait until the node count,
    # which decides whether the compiled kernel is worth loading, is known
    _kernels.load(nodes.n)
    _interpolate(nodes, pending)
    points = nodes.points
    quads = _grid_quads(grids)
    node_curve = np.asarray(nodes.curve, dtype=np.int64)
    # boundary nodes stay exactly on their curves; every other node may move:
    # split nodes (an O-grid's valence-3 corners too) and template centres,
    # which keep their block and valence but give up the singularity's exact
    # position where that makes better quads (a 3-sided tip block whose
    # curvature-driven counts want its centre nearer the tip, a centre
    # squeezed against a side like the slot's 1 mm above the flap's nose)
    movable = node_curve < 0
    if smoothing > 0:
        points = relax(points, quads, movable, iterations=max(int(smoothing), 1) + 10, warm=2 * int(smoothing))
        if np.any(corner_jacobians(points, quads).min(axis=1) <= 0):
            points = untangle(points, quads, movable)
        points = polish(points, quads, movable)
    if boundary.options.strict and smoothing > 0:
        inverted = int(np.sum(corner_jacobians(points, quads).min(axis=1) <= 0))
        if inverted:
            raise MeshingError(f"{inverted} quads are inverted after meshing")
    return QuadMesh(points, quads, tuple(sub_blocks), node_curve, np.asarray(nodes.param, float),
                    centre_nodes, assignment, templates, float(size))
