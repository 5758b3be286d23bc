"""Nodes along the edges of an edge graph (:mod:`.sides`): on a boundary
edge exactly on its curve, spaced by the sizing or evenly by arc length, on
a split edge evenly along its polyline; the edges on one line or arc
evaluated together where that gives each edge its own numbers."""

from __future__ import annotations

import numpy as np

from ..core.fastnum import grid as unit_grid
from ..core.fastnum import linspace, row_norms
from ..core.geometry import Arc, Line
from ._arrays import interp, trig_is_elementwise
from .errors import MeshingError

__all__ = ["edge_nodes", "polyline_arc_length", "edge_samples", "edges_nodes", "side_polyline"]


def edge_nodes(boundary, edge, n: int, sizing=None) -> tuple:
    """``n + 1`` nodes along ``edge`` (a :class:`~.sides.Edge`) from its
    start to its end: ``(xy (n+1, 2), curve (n+1,), param (n+1,))``.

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
        return _polyline_nodes(edge.points, fraction), np.full(n + 1, -1, dtype=np.int64), np.full(n + 1, np.nan)
    crv = boundary.curves[edge.curve]
    t = _arc_length_params(crv, edge.t0, edge.t1, fraction)[0]
    return crv.evaluate(t), np.full(n + 1, edge.curve, dtype=np.int64), t


def polyline_arc_length(points) -> np.ndarray:
    """(k,) arc length from a polyline's first point at each of its k points:
    ``np.concatenate([[0.0], np.cumsum(row_norms(np.diff(points, axis=0)))])``."""
    seg = row_norms(points[1:] - points[:-1])  # np.diff's rows
    cum = np.empty(len(points))
    cum[0] = 0.0
    np.cumsum(seg, out=cum[1:])
    return cum


def _polyline_nodes(points, fraction, cum=None) -> np.ndarray:
    """The points at arc-length ``fraction`` (from 0 to 1) along a polyline,
    its own ends exactly at the ends (``cum``: its
    :func:`polyline_arc_length`, computed when not given)."""
    cum = polyline_arc_length(points) if cum is None else cum
    s = fraction * cum[-1]
    xy = np.empty((len(s), 2))  # np.column_stack of the two interpolations
    xy[:, 0] = interp(s, cum, points[:, 0])
    xy[:, 1] = interp(s, cum, points[:, 1])
    xy[0], xy[-1] = points[0], points[-1]
    return xy


def _polylines_nodes(polylines, fractions) -> list:
    """``[(_polyline_nodes(p, f), polyline_arc_length(p)) for p, f in …]``:
    the segment lengths of all the polylines in one call on their points
    end to end (row by row the same norms; the segments across the joins
    are not read), then each polyline's running sum and nodes."""
    if not polylines:
        return []
    pts = np.concatenate(polylines)
    seg = row_norms(pts[1:] - pts[:-1])
    out, at = [], 0
    for points, fraction in zip(polylines, fractions):
        cum = np.empty(len(points))
        cum[0] = 0.0
        np.cumsum(seg[at:at + len(points) - 1], out=cum[1:])
        out.append((_polyline_nodes(points, fraction, cum), cum))
        at += len(points)
    return out


def _speeds(crv, t) -> np.ndarray:
    """``row_norms(crv.derivative(t))`` of a 1-D ``t``: for a line, whose
    derivative rows are all ``p1 − p0``, the one norm they all have."""
    if type(crv) is Line:
        return np.full(len(t), row_norms((crv.p1 - crv.p0)[None, :])[0])
    return row_norms(crv.derivative(t))


def _arc_length_params(crv, t0, t1, fraction) -> tuple:
    """``(t, grid, cum)``: the parameters at arc-length ``fraction`` of
    ``[t0, t1]`` on ``crv`` (interpolated in a 129-sample arc-length table,
    then three Newton steps on the exact arc length) and that table (the
    parameter grid, the arc length from t0 at each)."""
    grid = linspace(t0, t1, 129)
    cum = np.concatenate([[0.0], np.cumsum(crv.length_between(grid[:-1], grid[1:]))])
    goal = fraction * cum[-1]
    t = interp(goal, cum, grid)
    for _ in range(3):  # Newton on s(t) = goal, exact arc length
        inner = t[1:-1]
        s = crv.length_between(np.full(len(inner), t0), inner)
        speed = _speeds(crv, inner)
        t[1:-1] = np.clip(inner - (s - goal[1:-1]) / np.maximum(speed, 1e-300), t0, t1)
    t[0], t[-1] = t0, t1
    return t, grid, cum


def _elementwise_curves() -> tuple:
    # curves whose length_between, derivative and evaluate work element by
    # element (no sums along the array), so one call on many edges' samples
    # gives each edge's own numbers: an arc's cos and sin only where the
    # probe finds numpy's loops element-wise
    return (Line, Arc) if trig_is_elementwise() else (Line,)


def edge_samples(boundary, edges, n: int, arcs: dict | None = None) -> list:
    """``[edge_nodes(boundary, e, n)[0] for e in edges]`` (arc-length spacing,
    no sizing), bit for bit, with the boundary edges on one line or arc
    sampled together: the same element-wise operations on the rows of one
    array instead of one small array per edge. ``arcs`` (a dict), if given,
    receives index -> (parameter grid (129,), arc length from the edge's
    start (129,)) of the boundary edges: edge_nodes' first guess, for reuse;
    and of a split edge (its points, :func:`polyline_arc_length` of them)."""
    n = int(n)
    out = [None] * len(edges)
    groups = {}
    batched = _elementwise_curves()
    fraction = linspace(0.0, 1.0, n + 1)
    splits = []
    for k, e in enumerate(edges):
        if n >= 2 and e.on_boundary and type(boundary.curves[e.curve]) in batched:
            groups.setdefault(e.curve, []).append(k)
        elif e.on_boundary and n >= 1:  # edge_nodes' arc-length path, its table kept
            crv = boundary.curves[e.curve]
            t, grid, cum = _arc_length_params(crv, e.t0, e.t1, fraction)
            out[k] = crv.evaluate(t)
            if arcs is not None:
                arcs[k] = (grid, cum)
        elif n >= 1:  # edge_nodes' polyline path, its table kept (below, all together)
            splits.append(k)
        else:
            out[k] = edge_nodes(boundary, e, n)[0]
    for k, (xy, cum) in zip(splits, _polylines_nodes([edges[k].points for k in splits], [fraction] * len(splits))):
        out[k] = xy
        if arcs is not None:
            arcs[k] = (edges[k].points, cum)
    for c, ks in groups.items():
        crv, m = boundary.curves[c], len(ks)
        t0 = np.array([edges[k].t0 for k in ks], float)
        t1 = np.array([edges[k].t1 for k in ks], float)
        grid = np.stack([linspace(edges[k].t0, edges[k].t1, 129) for k in ks])
        ds = crv.length_between(grid[:, :-1].ravel(), grid[:, 1:].ravel()).reshape(m, 128)
        cum = np.concatenate([np.zeros((m, 1)), np.cumsum(ds, axis=1)], axis=1)
        goal = fraction[None, :] * cum[:, -1:]
        t = np.stack([interp(goal[i], cum[i], grid[i]) for i in range(m)])
        lo, hi, inner_goal = np.repeat(t0, n - 1), np.repeat(t1, n - 1), goal[:, 1:-1].ravel()
        for _ in range(3):  # edge_nodes' Newton steps
            inner = t[:, 1:-1].ravel()
            s = crv.length_between(lo, inner)
            speed = _speeds(crv, inner)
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
    splits = []  # (index, n) of the split edges, their polylines' nodes made together
    batched = _elementwise_curves()
    for k, (e, n) in enumerate(zip(edges, counts)):
        n = int(n)
        if n >= 1 and e.on_boundary and type(boundary.curves[e.curve]) in batched:
            groups.setdefault(e.curve, []).append((k, sizing.params(boundary.curves[e.curve], e.t0, e.t1, n)))
        elif n >= 1 and not e.on_boundary:
            splits.append((k, n))
        else:
            out[k] = edge_nodes(boundary, e, n, sizing)
    placed = _polylines_nodes([edges[k].points for k, _ in splits], [unit_grid(0.0, 1.0, n + 1) for _, n in splits])
    for (k, n), (xy, _) in zip(splits, placed):
        out[k] = xy, np.full(n + 1, -1, dtype=np.int64), np.full(n + 1, np.nan)
    for c, items in groups.items():
        xy = boundary.curves[c].evaluate(np.concatenate([t for _, t in items]))
        at = 0
        for k, t in items:
            out[k] = xy[at:at + len(t)], np.full(len(t), c, dtype=np.int64), t
            at += len(t)
    return out


def side_polyline(boundary, graph, walk, per_edge: int = 32) -> tuple:
    """A logical side (a chain of ``(edge index, forward)``) sampled as a
    polyline: ``(points (k, 2), arclength (k,))`` from its first corner."""
    pieces = []
    for e, forward in walk:
        xy, _, _ = edge_nodes(boundary, graph.edges[e], per_edge)
        pieces.append(xy if forward else xy[::-1])
    pts = np.concatenate([pieces[0]] + [p[1:] for p in pieces[1:]])
    return pts, np.concatenate([[0.0], np.cumsum(row_norms(np.diff(pts, axis=0)))])
