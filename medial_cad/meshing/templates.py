"""Block templates (paper §4, Fig. 13 right).

A 4-sided block is meshed as one structured grid. An m-sided block
(m = 3, 5, 6) is cut by *midpoint subdivision*: a centre point C is joined
by m spokes to one point M_i on each side i, giving m quads, the i-th at
corner V_i with corners V_i, M_i, C, M_(i−1). With s_i intervals on spoke i,
opposite sides of every sub-quad are equal when side i has

    n_i = s_(i−1) + s_(i+1)

intervals, split at M_i into s_(i−1) (from V_i) and s_(i+1) (to V_(i+1)).
M_i is the point of side i nearest to C (spokes perpendicular to the sides,
as the cross field is there), kept off the corners; it becomes a vertex of
the edge graph, so the counts on its two halves are free integers whatever
its position, and a neighbour sharing the side sees the same nodes.
The centre becomes an interior vertex of valence m, i.e. a singularity of
type k = m − 4: C is the position of the block's singularity (the
decomposition put exactly one, of type m − 4, in each such block), or the
block's area centroid when it holds none (then the block's own corners
carry the index, as at a 120° corner). A 4-sided block holding a merged
± pair is a plain grid: the pair cancels.
"""

from __future__ import annotations

import bisect
import dataclasses
import enum
import math

import numpy as np

from ..core.fastnum import linspace, linspace_at, norm_is_sqrt, row_norms
from ._arrays import interp
from .errors import MeshingError

__all__ = ["TemplateKind", "Template", "Layout", "template_layout", "choose_templates", "place_spoke_ends",
           "side_halves"]


class TemplateKind(str, enum.Enum):
    """How one block is subdivided."""

    GRID = "grid"
    MIDPOINT = "midpoint"


@dataclasses.dataclass(frozen=True)
class Template:
    """The template of one block.

    Attributes
    ----------
    block : int — index into ``Decomposition.blocks``
    kind : TemplateKind
    m : int — logical sides
    centre : (2,) float64 or None — C of a midpoint template
    singularities : tuple of int — singularities (indices into
        ``Decomposition.singularities``) the centre realises
    spoke_ends : (m, 2) float64 or None — M_i on each side of a midpoint
        template (see :func:`place_spoke_ends`)
    """

    block: int
    kind: TemplateKind
    m: int
    centre: np.ndarray | None
    singularities: tuple = ()
    spoke_ends: np.ndarray | None = None

    @property
    def sub_blocks(self) -> int:
        """Number of structured sub-blocks: 1 for a grid, m for a midpoint template."""
        return 1 if self.kind is TemplateKind.GRID else self.m


def choose_templates(decomposition, graph) -> tuple:
    """One :class:`Template` per block of ``decomposition`` (its ``EdgeGraph``
    is ``graph``). Raises :class:`MeshingError` for a block no template fits."""
    import shapely

    sing = decomposition.singularities
    resolved = set(decomposition.resolved) | set(decomposition.cancelled)  # neither is a template centre
    out = []
    for sides, blk in zip(graph.blocks, decomposition.blocks):
        i, m = sides.block, sides.m
        if np.any(blk.corner_quads > 2):
            raise MeshingError(f"block {i} has a logically concave corner (n = "
                               f"{int(blk.corner_quads.max())}): split it first")
        if not 3 <= m <= 6:
            raise MeshingError(f"block {i} has {m} logical sides: templates take 3 to 6")
        inside = tuple(int(j) for j in blk.singularities if int(j) not in resolved)
        k = int(sing.types[list(inside)].sum()) if inside else 0
        if m == 4:
            if k != 0:
                raise MeshingError(f"block {i} is 4-sided but its singularities sum to {k}")
            out.append(Template(i, TemplateKind.GRID, 4, None, ()))
            continue
        if inside and k != m - 4:
            raise MeshingError(f"block {i} is {m}-sided but its singularities sum to {k} (needs {m - 4})")
        if inside:
            centre = _mean_position(sing.positions, inside)
        else:
            centre = np.asarray(blk.polygon.centroid.coords[0], float)
        if not blk.polygon.contains(shapely.Point(centre)):
            centre = np.asarray(blk.polygon.point_on_surface().coords[0], float)
        out.append(Template(i, TemplateKind.MIDPOINT, m, centre, inside))
    return tuple(out)


def _mean_position(positions, rows) -> np.ndarray:
    """``np.mean(positions[list(rows)], axis=0)``; for one float64 row, the
    value numpy's mean gives it without its dispatch: its sum from 0.0 (so
    −0.0 becomes 0.0), divided by 1."""
    if len(rows) == 1 and positions.dtype == np.float64 and positions.ndim == 2:
        return positions[rows[0]] + 0.0
    return np.mean(positions[list(rows)], axis=0)


def place_spoke_ends(boundary, graph, templates, keep_off: float = 0.02, snap: float = 0.02,
                     memo: dict | None = None) -> tuple:
    """M_i for every midpoint template: the point of side i closest to the
    centre, at least ``keep_off`` of the side's length from its corners, and
    moved onto an existing vertex of the side within ``snap`` of its length.

    Returns ``(templates, cuts)``: the templates with ``spoke_ends`` set, and
    the new vertices for :func:`~.sides.edge_graph` (``cuts``). The points
    of the cuts on boundary curves are evaluated together at the end
    (:func:`~.sides._curve_points`: those on one line or arc in one call,
    each the point its own ``evaluate`` gives) into ``memo``, the curve
    points of :func:`~.sides.edge_graph` (a fresh dict when not given), so
    the graph cut there finds them.
    """
    from .node_placement import edge_samples, polyline_arc_length
    from .sides import _curve_points

    memo = {} if memo is None else memo
    out, cuts, placed = [], [], []
    on_curves = []  # (template's ends, index there, index in cuts, (curve, t)) of each boundary cut
    # every side edge of a midpoint template sampled once (an edge two blocks
    # share too), all in one call
    needed = list(dict.fromkeys(e for sides, tpl in zip(graph.blocks, templates)
                                if tpl.kind is TemplateKind.MIDPOINT for side in sides.sides for e, _ in side))
    arcs = {}
    sampled = dict(zip(needed, edge_samples(boundary, [graph.edges[e] for e in needed], 64, arcs)))
    arc_table = {needed[k]: v for k, v in arcs.items()}
    # each side edge's sample nearest its template's centre (the first of
    # equals), for the sides of all the templates at once: the rows of each
    # walked edge's samples less its centre, their norms, argmins
    walks = [[ef for side in sides.sides for ef in side] if tpl.kind is TemplateKind.MIDPOINT else []
             for sides, tpl in zip(graph.blocks, templates)]
    flat = [ef for walk in walks for ef in walk]
    nearest, dist, samples = [], [], 0  # samples: points per edge (edge_samples' 64 intervals + 1)
    if flat:
        centres = np.repeat(np.array([tpl.centre for tpl, walk in zip(templates, walks) if walk], float),
                            [len(walk) for walk in walks if walk], axis=0)
        rows = np.stack([sampled[e] if forward else sampled[e][::-1] for e, forward in flat]) - centres[:, None, :]
        samples = rows.shape[1]
        norms = row_norms(rows.reshape(-1, 2)).reshape(len(flat), -1)
        picked = np.argmin(norms, axis=1)
        if norm_is_sqrt():  # np.linalg.norm(rows[i, k]) is norms[i, k]
            dist = norms[np.arange(len(flat)), picked].tolist()
        else:
            dist = [np.linalg.norm(rows[i, k]) for i, k in enumerate(picked)]
        nearest = picked.tolist()
    first = 0  # the side's first edge in flat
    for sides, tpl in zip(graph.blocks, templates):
        if tpl.kind is not TemplateKind.MIDPOINT:
            out.append(tpl)
            continue
        ends = []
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
                    best = (dist[first + i], starts[i] + linspace_at(0.0, lengths[i], samples, nearest[first + i]))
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
                t = float(interp(local * cum[-1], cum, grid))
                on_curves.append((ends, len(ends), len(cuts), (edge.curve, t)))
                cuts.append(("b", edge.curve, t, None))
                point = None  # evaluated below
            else:
                if e in arc_table:  # edge_samples' own arc-length table of the polyline
                    cum = arc_table[e][1]
                else:
                    cum = polyline_arc_length(edge.points)
                point = np.array([interp(local * cum[-1], cum, edge.points[:, 0]),
                                  interp(local * cum[-1], cum, edge.points[:, 1])])
                cuts.append(("s", edge.split, float("nan"), point))
            ends.append(point)
        placed.append((len(out), tpl, ends))
        out.append(None)  # the template, once its ends are all there
    _curve_points(boundary, [key for _, _, _, key in on_curves], memo)
    for ends, at, k, key in on_curves:
        ends[at] = memo[key]
        cuts[k] = cuts[k][:3] + (memo[key],)
    for i, tpl, ends in placed:
        out[i] = Template(tpl.block, tpl.kind, tpl.m, tpl.centre, tpl.singularities,
                          np.asarray(ends, float))  # dataclasses.replace(tpl, spoke_ends=…)
    return tuple(out), cuts


def side_halves(graph, sides, template) -> list:
    """For each side i of a midpoint template, ``(first, second)``: the
    ``(edge, forward)`` runs V_i → M_i and M_i → V_(i+1) of the edge graph
    (built with the template's spoke ends as cuts)."""
    out = []
    edges = graph.edges
    for side, end in zip(sides.sides, template.spoke_ends.tolist()):
        starts = [edges[e].start if fw else edges[e].end for e, fw in side]
        d = _distances(np.take(graph.vertices, starts, axis=0).tolist(), end)
        k = _argmin(d)
        if k == 0 or d[k] > 1e-6 * max(edges[side[0][0]].length, 1e-300):
            raise MeshingError(f"block {sides.block}: a spoke end is not a vertex inside its side")
        out.append((side[:k], side[k:]))
    return out


def _distances(points, end) -> list:
    """``row_norms(np.array(points) - end).tolist()`` for 2-D points (lists):
    each row's √(dx² + dy²), the same IEEE operations (numpy's sum of a
    row's two squares is their one addition; math.sqrt rounds correctly)."""
    ex, ey = end
    return [math.sqrt((x - ex) * (x - ex) + (y - ey) * (y - ey)) for x, y in points]


def _argmin(values) -> int:
    """``int(np.argmin(values))`` of a non-empty list of floats: the first
    smallest, or the first nan when there is one."""
    best = 0
    for k, v in enumerate(values):
        if v != v:
            return k
        if v < values[best]:
            best = k
    return best


@dataclasses.dataclass(frozen=True, eq=False)
class Layout:
    """The template structure of a decomposition, shared by the mesh and the
    four-sided CAD faces (:mod:`medial_cad.cad.subdivide`).

    Attributes
    ----------
    graph : EdgeGraph — cut at every spoke end, so each spoke end is a vertex
    templates : tuple of Template — one per block, spoke ends placed
    """

    graph: object
    templates: tuple

    def spoke_vertices(self, template) -> np.ndarray:
        """(m,) int64: the graph vertex at each spoke end M_i of a midpoint template."""
        from scipy.spatial import cKDTree

        dist, at = cKDTree(self.graph.vertices).query(template.spoke_ends)
        scale = max(float(np.ptp(self.graph.vertices, axis=0).max()), 1e-300)
        if np.any(dist > 1e-9 * scale):
            raise MeshingError(f"block {template.block}: a spoke end is not a vertex of the edge graph")
        return np.asarray(at, dtype=np.int64)

    def sub_block_corners(self) -> list:
        """``(block, part, corners (4, 2))`` of every structured sub-block, in
        the order and orientation of :attr:`QuadMesh.sub_blocks
        <medial_cad.meshing.quad_mesh.QuadMesh.sub_blocks>`: a grid block's
        logical corners, or V_i, M_i, C, M_(i−1) for part i of a midpoint
        template (``SubBlock.nodes`` corners [0, 0], [-1, 0], [-1, -1], [0, -1])."""
        out = []
        vertices = self.graph.vertices
        for sides, tpl in zip(self.graph.blocks, self.templates):
            if tpl.kind is TemplateKind.GRID:
                out.append((tpl.block, 0, vertices[sides.corners].copy()))
                continue
            mids = vertices[self.spoke_vertices(tpl)]
            for i in range(tpl.m):
                out.append((tpl.block, i, np.array([vertices[sides.corners[i]], mids[i], tpl.centre,
                                                    mids[(i - 1) % tpl.m]], float)))
        return out


def template_layout(decomposition) -> Layout:
    """The edge graph and the templates of a decomposition with their spoke
    ends placed (:func:`choose_templates`, :func:`place_spoke_ends`): the one
    template rule both the quad mesh and the four-sided CAD faces follow.
    Raises :class:`MeshingError` for a block no template fits."""
    from .sides import edge_graph

    boundary = decomposition.singularities.medial_axis.boundary
    memo = {}  # curve points and lengths, for the second graph
    graph = edge_graph(decomposition, memo=memo)
    templates, cuts = place_spoke_ends(boundary, graph, choose_templates(decomposition, graph), memo=memo)
    if cuts:
        graph = edge_graph(decomposition, cuts, memo)
    return Layout(graph, templates)
