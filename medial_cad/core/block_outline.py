"""The outlines of blocks, remembered per boundary: a trial cut changes one
or two blocks, and the others come back with the same pieces — their
corners, polygons and order keys are made once.

A block's outer cycle is known by its pieces (a boundary piece by its
intervals, a split segment by its points): the corners, the polygon and the
lowest-leftmost point depend on nothing else, and the polygon with holes
also on the holes' pieces. The singularities inside a block are found
with its polygon, and remembered with it.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from . import jit
from .block_pieces import _memo

_LIMIT = 4096  # outlines remembered per boundary (the memo starts afresh beyond)


def _piece_key(pc):
    return pc.intervals if pc.on_boundary else pc.points.tobytes()


def _remembered(b, key, make):
    memo = _memo(b).setdefault("outlines", {})
    if key not in memo:
        if len(memo) >= _LIMIT:
            memo.clear()
        memo[key] = make()
    return memo[key]


def outline(graph, cycle, pieces, b) -> tuple:
    """(polygon without holes, corner points, corner angles, rounded
    lowest-leftmost point / diagonal) of a block's outer cycle (``cycle``
    None: a whole loop), remembered."""
    import shapely

    def make():
        pts, angles = _corners(graph, cycle, pieces, b)
        for arr in (pts, angles):
            arr.setflags(write=False)
        ring, low = _ring_and_lowest(pieces, graph.tol)
        return shapely.Polygon(ring), pts, angles, tuple(np.round(low / b.diagonal, 9))

    if cycle is None:
        return make()
    return _remembered(b, ("outline", tuple(_piece_key(pc) for pc in pieces)), make)


def with_holes(graph, poly, pieces, holes, b) -> tuple:
    """(polygon, rounded centroid / diagonal) of a block: ``poly`` (its outer
    cycle's, from :func:`outline`) with the hole cycles ``holes``, remembered."""
    import shapely

    def make():
        # without holes the outer cycle's own polygon: Polygon(poly.exterior.coords)
        # would be a copy of it, the same coordinates (the ring already closed)
        polygon = shapely.Polygon(poly.exterior.coords, [_ring(h, graph.tol) for h in holes]) if holes else poly
        c = polygon.centroid
        return polygon, (round(c.x / b.diagonal, 9), round(c.y / b.diagonal, 9))

    key = ("holes", tuple(_piece_key(pc) for pc in pieces), tuple(tuple(_piece_key(pc) for pc in h) for h in holes))
    return _remembered(b, key, make)


def _ring_and_lowest(pieces, tol) -> tuple:
    """(:func:`_ring`, :func:`_lowest_left` of all the pieces' points) of a
    cycle, in one pass of :func:`._kernels_blocks.ring_and_lowest` where the
    kernels are in use (the same differences, norms and comparisons)."""
    points = np.concatenate([pc.points for pc in pieces])
    k = jit.kernels(len(points))
    if k is None:
        return _ring(pieces, tol), _lowest_left(points)
    ring, lowest = k.ring_and_lowest(points, tol)
    if len(ring) > 3 and np.linalg.norm(ring[-1] - ring[0]) <= tol:
        ring = ring[:-1]
    return ring, (points[lowest] if lowest >= 0 else _lowest_left(points))


def _ring(pieces, tol) -> np.ndarray:
    """The points of a cycle of pieces without the near-duplicates where one
    piece ends and the next starts (or a curve's end and the next curve's
    start): a vertex 1e-12 off its twin makes a zero-length edge that GEOS
    calls a self-intersection, and ``make_valid`` then tears the block."""
    pts = np.concatenate([pc.points for pc in pieces])
    d = np.diff(pts, axis=0)
    step = np.sqrt(np.add.reduce(d * d, axis=1))  # np.linalg.norm(d, axis=1), as numpy computes it
    keep = np.concatenate([[True], step > tol])
    pts = pts[keep]
    if len(pts) > 3 and np.linalg.norm(pts[-1] - pts[0]) <= tol:
        pts = pts[:-1]
    return pts


def _lowest_left(points) -> np.ndarray:
    """The lexicographically smallest point (x, then y) of (n, 2) points:
    ``points[np.lexsort((y, x))[0]]`` (the first of equal ones, lexsort
    being stable) without sorting them all."""
    x = points[:, 0]
    xmin = x.min()
    if xmin == xmin:  # no NaN (lexsort puts them last, min() first)
        at = np.flatnonzero(x == xmin)
        ys = points[at, 1]
        j = int(np.argmin(ys))
        if ys[j] == ys[j]:
            return points[at[j]]
    return points[np.lexsort((points[:, 1], points[:, 0]))[0]]


def _corners(graph, cycle, pieces, b):
    """Corners of a block's outer cycle: its nodes where the direction turns,
    and the face's own corners inside its boundary pieces."""
    pts, angles = [], []
    if cycle is None:  # a whole loop: its corners are the face's
        for k in range(len(b.corners)):
            if b.curve_loop[b.curve[b.corners.sample[k]]] == b.curve_loop[pieces[0].intervals[0][0]]:
                pts.append(b.corners.position[k])
                angles.append(b.corners.angle[k])
        return np.asarray(pts, float).reshape(-1, 2), np.asarray(angles, float)
    memo = _memo(b)
    if "corner_at" not in memo:
        memo["corner_at"] = {(int(b.curve[s]), float(b.param[s])): k for k, s in enumerate(b.corners.sample)}
    corner_at = memo["corner_at"]
    turns = memo.setdefault("turns", {})
    if len(turns) >= _LIMIT:
        turns.clear()
    for i, h in enumerate(cycle):
        u, v, depart, arrive, piece = graph.half[h]
        # corners inside this boundary piece (at the start of each later interval)
        for c, t0, _ in piece.intervals[1:]:
            k = corner_at.get((int(c), float(t0)))
            if k is not None:
                pts.append(b.corners.position[k])
                angles.append(b.corners.angle[k])
        leave = graph.half[cycle[(i + 1) % len(cycle)]][2]
        pts.append(graph.node_xy[v])
        angles.append(_node_angle(turns, arrive, leave))
    return np.asarray(pts, float).reshape(-1, 2), np.asarray(angles, float)


def _node_angle(turns, arrive, leave) -> float:
    """The interior angle at a node between the direction a cycle arrives in
    and the one it leaves in (read-only arrays the graphs share: a
    boundary tangent, a split segment's direction), remembered in
    ``turns`` with them (kept, so their ids stay theirs): most of a new
    block's nodes are an old block's too."""
    key = (id(arrive), id(leave))
    hit = turns.get(key)
    if hit is not None and hit[0] is arrive and hit[1] is leave:
        return hit[2]
    turn = math.atan2(arrive[0] * leave[1] - arrive[1] * leave[0], float(arrive @ leave))
    angle = math.pi - turn
    if angle <= 1e-9:  # a dead end walked back: a full turn
        angle = 2 * math.pi
    if not (arrive.flags.writeable or leave.flags.writeable):
        turns[key] = (arrive, leave, angle)
    return angle


def _inside(b, polygon, positions) -> np.ndarray:
    """The indices of the points ``positions`` inside ``polygon`` (shapely's
    contains_xy), remembered with the polygon (outlines share theirs:
    :func:`with_holes`; kept, so its id stays its own) and
    the points' coordinates; read-only."""
    import shapely

    memo = _memo(b).setdefault("inside", {})
    key = (id(polygon), positions.shape, positions.tobytes())
    hit = memo.get(key)
    if hit is None or hit[0] is not polygon:
        if len(memo) >= 4096:
            memo.clear()
        inside = np.nonzero(shapely.contains_xy(polygon, positions[:, 0], positions[:, 1]))[0]
        inside.setflags(write=False)
        hit = memo[key] = (polygon, inside)
    return hit[1]


def _claim_on_sides(blocks, singularities, tol) -> tuple:
    """A singularity on a side between blocks (a split through it, as along
    a face's axis of symmetry) is inside none of them; the first block, in
    order, whose closure holds it (within ``tol``) takes it. Which block
    had it used to hang on the last bit of its position."""
    import shapely

    owned = {int(j) for blk in blocks for j in blk.singularities}
    loose = [j for j in range(len(singularities)) if j not in owned]
    if not loose:
        return blocks
    blocks = list(blocks)
    for j, point in zip(loose, shapely.points(singularities.positions[loose])):
        for bi, blk in enumerate(blocks):
            if shapely.distance(blk.polygon, point) <= tol:
                inside = np.sort(np.append(blk.singularities, j))
                inside.setflags(write=False)
                blocks[bi] = dataclasses.replace(blk, singularities=inside)
                break
    return tuple(blocks)
