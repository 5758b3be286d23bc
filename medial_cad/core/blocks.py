"""Blocks: the faces of the planar graph made by the boundary and a set of
splits (groundwork of stage 4, the decomposition).

A :class:`Split` is a polyline inside the face whose two ends lie exactly on
the boundary (given by curve and parameter) and whose inner points are
medial points; splits may share inner points (spokes of one medial vertex)
but must not cross. :func:`blocks_from_splits` traces the faces of the
graph with the face on the left of every half-edge, so every block's
boundary is made of pieces of the exact boundary curves and of split
segments, and the blocks tile the face exactly: each split segment is
walked once in each direction, each boundary piece once.

Each :class:`Block` carries its corners (every node or boundary corner on its
boundary with the interior angle there and the number of quads
n = round(angle / (π/2)) it takes, as for boundary corners), its logical
side count m (corners with n = 1), its area by Green's theorem on the exact
pieces, its holes (a block with a hole is not a topological disc) and the
singularities inside.
"""

from __future__ import annotations

import dataclasses
import math
import weakref

import numpy as np

from ..errors import MedialCadError
from .block_outline import _claim_on_sides, _inside, _ring, outline, with_holes  # noqa: F401 (_ring for tests)
from .block_pieces import _arclength, _boundary_piece, _green, _memo, _point, _sample
from .boundary import Boundary
from .patterns import corner_pattern
from .fastnum import row_norms

__all__ = ["Split", "Piece", "Block", "blocks_from_splits", "DecompositionError"]


class DecompositionError(MedialCadError, RuntimeError):
    """Splits that do not make a valid planar subdivision of the face."""


@dataclasses.dataclass(frozen=True, eq=False)
class Split:
    """A polyline from boundary point to boundary point (or to an inner point
    of another split).

    Attributes
    ----------
    points : (k, 2) float64 — k >= 2
    start, end : (curve, param) of an end on the exact boundary, or None for
        an end at an inner point of another split
    kind : str — why it was made (``"concave"``, ``"singularity"``, ...)
    """

    points: np.ndarray
    start: tuple
    end: tuple
    kind: str = "split"


@dataclasses.dataclass(frozen=True, eq=False)
class Piece:
    """One piece of a block's boundary, walked with the block on its left.

    ``intervals`` lists ``(curve, t_from, t_to)`` for a piece of the face's
    boundary (empty for a split segment); ``points`` samples the piece.
    """

    points: np.ndarray
    intervals: tuple = ()
    split: int = -1

    @property
    def on_boundary(self) -> bool:
        return self.split < 0


@dataclasses.dataclass(frozen=True, eq=False)
class Block:
    """One block of a decomposition.

    Attributes
    ----------
    pieces : tuple of Piece — the outer cycle, counter-clockwise
    holes : tuple of tuple of Piece — inner cycles (a disc has none)
    corner_points : (c, 2) ; corner_angles : (c,) ; corner_quads : (c,) int
        Every vertex of the outer cycle where the direction changes, with the
        block's interior angle and its quad count n; the logical corners
        are those with n = 1.
    area : float — exact (Green's theorem on the pieces)
    polygon : shapely Polygon — the sampled block, for tests and plots
    singularities : (s,) int — indices into ``Singularities`` inside
    """

    pieces: tuple
    holes: tuple
    corner_points: np.ndarray
    corner_angles: np.ndarray
    corner_quads: np.ndarray
    area: float
    polygon: object
    singularities: np.ndarray

    @property
    def sides(self) -> int:
        """m: the number of logical (n = 1) corners."""
        return int(np.sum(self.corner_quads == 1))

    @property
    def is_disc(self) -> bool:
        return not self.holes

    @property
    def logically_convex(self) -> bool:
        return bool(np.all(self.corner_quads <= 2))


def _normalise(b: Boundary, curve: int, param: float) -> tuple:
    """A boundary point as (curve, param) with param < t1 (the end of a curve
    is the start of the next)."""
    curve = int(curve)
    if param >= b.curve_t1[curve] - 1e-14 * (b.curve_t1[curve] - b.curve_t0[curve]):
        _, nxt = b._curve_neighbours
        return int(nxt[curve]), float(b.curve_t0[nxt[curve]])
    return curve, float(max(param, b.curve_t0[curve]))


def _angle(v) -> float:
    return math.atan2(v[1], v[0])


class _Graph:
    def __init__(self, boundary: Boundary, splits):
        self.b = boundary
        self.splits = splits
        self.tol = 1e-9 * boundary.diagonal
        self.node_xy = []
        self.node_key = {}
        self.boundary_nodes = {}  # node -> (curve, param, loop, s)
        self.out = {}  # node -> list of half-edge ids
        self.half = []  # (u, v, depart_dir, arrive_dir, piece)
        # each half-edge's departing angle and the angle back along its arrival
        # (atan2 of the directions, made with them: the graphs share them)
        self.depart_angle, self.back_angle = [], []
        self.greens = []  # each half-edge's Green integrals, interval by interval (none on a split)
        self._build()

    def _node(self, xy, on_boundary=None, key=None):
        if key is None:
            key = _node_key(xy, on_boundary, self.tol)
        if key not in self.node_key:
            self.node_key[key] = len(self.node_xy)
            # the array itself where it is one of floats (np.asarray would make a new
            # view of one whose dtype is float64 but not numpy's own instance, as from
            # a kernel, and the segments remembered with the nodes' arrays be made again)
            self.node_xy.append(xy if type(xy) is np.ndarray and xy.dtype == np.float64 else np.asarray(xy, float))
            if on_boundary is not None:
                self.boundary_nodes[self.node_key[key]] = (on_boundary[0], on_boundary[1],
                                                           int(self.b.curve_loop[on_boundary[0]]),
                                                           _arclength(self.b, *on_boundary))
        return self.node_key[key]

    def _add(self, u, v, piece, depart, arrive, angles, greens):
        self.half.append((u, v, depart, arrive, piece))
        self.greens.append(greens)
        self.depart_angle.append(angles[0])
        self.back_angle.append(angles[1])
        self.out.setdefault(u, []).append(len(self.half) - 1)

    def _build(self):
        b = self.b
        for si, sp in enumerate(self.splits):
            specs, segments = _split_nodes(b, sp, self.tol)
            nodes = [self._node(xy, on, key) for xy, on, key in specs]
            nodes = [nodes[0]] + nodes[2:] + [nodes[1]]  # registered start, end, inner points: walked in order
            for j, (u, v) in enumerate(zip(nodes[:-1], nodes[1:])):
                pu, pv = self.node_xy[u], self.node_xy[v]
                made = segments.get((si, j))
                if made is None or made[0] is not pu or made[1] is not pv:
                    made = segments[si, j] = (pu, pv) + _segment(pu, pv, si, self.tol)
                _, _, d, back, fwd, bwd, ahead, behind = made
                half, out = self.half, self.out  # two _add calls, inlined
                half.append((u, v, d, d, fwd))
                out.setdefault(u, []).append(len(half) - 1)
                half.append((v, u, back, back, bwd))
                out.setdefault(v, []).append(len(half) - 1)
                self.depart_angle += (ahead, behind)  # -back is d: the angle back from v is d's
                self.greens += ((), ())
                self.back_angle += (behind, ahead)
        # boundary pieces between consecutive nodes of each loop
        self.free_loops = []
        for lp in range(b.n_loops):
            nodes = sorted((s, n) for n, (c, t, loop, s) in self.boundary_nodes.items() if loop == lp)
            if not nodes:
                self.free_loops.append(lp)
                continue
            for k, (_, a) in enumerate(nodes):
                _, nb = nodes[(k + 1) % len(nodes)]
                self._add(a, nb, *self._boundary_half(self.boundary_nodes[a][:2], self.boundary_nodes[nb][:2],
                                                      len(nodes) == 1))

    def _boundary_half(self, start, end, full) -> tuple:
        """(piece, departing direction, arriving direction, their angles as
        :func:`._boundary_piece` gives them, the Green integrals of its
        intervals) of the boundary from node
        ``start`` to node ``end`` (curve, param; ``full``: the whole loop
        round), remembered per boundary (graphs share the piece, as they
        share their split segments): most of a trial's boundary pieces are
        the last trial's. Known by the ends' values and the signs of their
        parameters (a zero's sign would go into the intervals)."""
        memo = _memo(self.b).setdefault("boundary_halves", {})
        key = (start, end, full, math.copysign(1.0, start[1]), math.copysign(1.0, end[1]))
        hit = memo.get(key)
        if hit is None:
            if len(memo) >= 4096:
                memo.clear()
            intervals = tuple(self._intervals(start, end, full=full))
            pts, depart, arrive, angles = _boundary_piece(self.b, intervals)
            # (np.asarray once: of a float64 array whose dtype is not numpy's own
            # instance, as a kernel makes them, it would be a new view every time)
            greens = tuple(_green(self.b.curves[c], t0, t1) for c, t0, t1 in intervals)
            hit = memo[key] = (Piece(pts, intervals), np.asarray(depart, float), np.asarray(arrive, float), angles,
                               greens)
        return hit

    def _intervals(self, start, end, full=False):
        b = self.b
        _, nxt = b._curve_neighbours
        (ca, pa), (cb, pb) = start, end
        if ca == cb and pb > pa and not full:
            return [(ca, pa, pb)]
        out = [(ca, pa, float(b.curve_t1[ca]))]
        c = int(nxt[ca])
        while c != cb:
            out.append((c, float(b.curve_t0[c]), float(b.curve_t1[c])))
            c = int(nxt[c])
        if pb > b.curve_t0[cb] or (full and cb == ca):
            out.append((cb, float(b.curve_t0[cb]), pb))
        return [iv for iv in out if iv[2] > iv[1]]

    def trace(self):
        half, out = self.half, self.out
        n = len(half)
        depart, back_of = self.depart_angle, self.back_angle
        owner = [hf[4].split for hf in half]
        full = 2 * math.pi
        used = [False] * n
        cycles = []
        for h0 in range(n):
            if used[h0]:
                continue
            cycle, h = [], h0
            for _ in range(n + 1):
                used[h] = True
                cycle.append(h)
                u, v = half[h][0], half[h][1]
                back = back_of[h]
                own = owner[h]
                leaving = out.get(v, [])
                several = len(leaving) > 1
                best, best_rot = None, None
                for o in leaving:
                    if half[o][1] == u and owner[o] == own >= 0 and several:
                        continue  # the twin: only to leave a dead end
                    rot = (back - depart[o]) % full
                    rot = rot if rot > 1e-12 else full
                    if best_rot is None or rot < best_rot:
                        best, best_rot = o, rot
                if best is None:
                    raise DecompositionError("a split ends inside the face")
                h = best
                if h == h0:
                    break
            else:
                raise DecompositionError("could not close a block boundary")
            cycles.append(cycle)
        return cycles


def _split_nodes(b: Boundary, sp, tol) -> tuple:
    """The nodes of a split as (xy, boundary (curve, param) or None, key), in the
    order :class:`_Graph` registers them (start, end, inner points), and a
    dict of its segments' half-edge data made so far; remembered per
    boundary for the last few hundred splits (kept with them, so their ids
    stay theirs): every trial cut rebuilds the graph of all the splits."""
    memo = _memo(b).setdefault("split_nodes", {})
    hit = memo.get(id(sp))
    if hit is not None and hit[0] is sp and hit[1] == tol:
        return hit[2], hit[3]
    pts = np.asarray(sp.points, float)
    specs = []
    for k, end in ((0, sp.start), (-1, sp.end)):
        if end is None:  # ends on another split's inner point
            specs.append((pts[k], None))
        else:
            c, t = _normalise(b, *end)
            specs.append((_end_point(b, c, t), (c, t)))
    specs += [(p, None) for p in pts[1:-1]]
    specs = [(xy, on, _node_key(xy, on, tol)) for xy, on in specs]
    if len(memo) >= 512:
        memo.clear()
    memo[id(sp)] = (sp, tol, specs, {})
    return specs, memo[id(sp)][3]


def _node_key(xy, on_boundary, tol) -> tuple:
    """A graph node's key: a boundary point by (curve, param), an inner one
    by its position on the grid of ``tol``."""
    if on_boundary is not None:
        return "b", on_boundary[0], round(on_boundary[1], 12)
    return "p", round(xy[0] / tol), round(xy[1] / tol)


def _end_point(b: Boundary, c: int, t: float) -> np.ndarray:
    """``b.curves[c].evaluate(t)[0]``, remembered (read-only: graphs share it)."""
    memo = _memo(b).setdefault("end_points", {})
    key = (c, t)
    if key not in memo:
        xy = _point(b, c, t)
        xy.setflags(write=False)
        memo[key] = xy
    return memo[key]


def _segment(pu, pv, si, tol) -> tuple:
    """(direction, reversed direction, forward piece, backward piece, and the
    angles of the two directions) of the split segment pu → pv."""
    d = pv - pu
    if np.hypot(*d) <= tol:
        raise DecompositionError(f"split {si} has a zero-length segment")
    d = d / np.hypot(*d)
    seg = np.array([pu, pv])
    back = -d
    for arr in (d, back, seg):
        arr.setflags(write=False)
    return (d, back, Piece(seg, (), si), Piece(seg[::-1], (), si), math.atan2(d[1], d[0]),
            math.atan2(back[1], back[0]))


def _pattern(b: Boundary, angles) -> np.ndarray:
    """``corner_pattern(angles)`` for an outline's (read-only, remembered)
    corner angles, remembered with them (kept, so their ids stay theirs)."""
    memo = _memo(b).setdefault("patterns", {})
    hit = memo.get(id(angles))
    if hit is None or hit[0] is not angles:
        if len(memo) >= 4096:
            memo.clear()
        hit = memo[id(angles)] = (angles, corner_pattern(angles))
    return hit[1]


def _cycle_area(pieces) -> float:
    total = 0.0
    for pc in pieces:
        if pc.on_boundary:
            continue
        p = pc.points
        (x0, y0), (x1, y1) = p[0].tolist(), p[-1].tolist()  # plain floats: numpy's scalar arithmetic, faster
        total += 0.5 * (x0 * y1 - x1 * y0)
    return total


def blocks_from_splits(boundary: Boundary, splits, singularities=None, node_quads=None) -> tuple:
    """The blocks a set of splits cuts the face into (see the module docstring).

    ``node_quads`` maps inner points ``(x, y)`` to the number of quads each
    incident block takes there, where the geometry alone cannot say: at a
    valence-3 node of an O-grid the angles are 90°, 135°, 135° and every
    block takes one quad. Elsewhere n = round(angle / (π/2)).

    Remembered for the boundary's last few sets of arguments (the
    decomposition's steps ask again for the blocks they started from, about
    one call in two); the blocks' arrays are read-only, as they are shared.
    """
    splits = tuple(splits)
    quads = tuple(sorted((node_quads or {}).items()))
    key = ("blocks", tuple(id(sp) for sp in splits), id(singularities), quads)
    memo = _memo(boundary)
    recent = memo.setdefault("blocks", {})
    hit = recent.get(key)
    # the splits are kept with the blocks, so their ids stay theirs; the
    # singularities only weakly (they hold the boundary, the memo's key)
    if hit is None or (singularities is not None and hit[1]() is not singularities):
        if len(recent) >= 64:
            recent.pop(next(iter(recent)))
        ref = weakref.ref(singularities) if singularities is not None else None
        hit = recent[key] = (splits, ref, _blocks_from_splits(boundary, splits, singularities, node_quads))
    return hit[2]


def _blocks_from_splits(boundary: Boundary, splits, singularities, node_quads) -> tuple:
    import shapely

    graph = _Graph(boundary, list(splits))
    cycles = graph.trace()
    b = boundary
    loops = []
    for cycle in cycles:
        pieces = tuple(graph.half[h][4] for h in cycle)
        # (the pieces' Green integrals, made with them, in the same order)
        area = _cycle_area(pieces) + sum(g for h in cycle for g in graph.greens[h])
        loops.append((cycle, pieces, area))
    for lp in graph.free_loops:  # a loop no split touches: one cycle of its own
        members = np.nonzero(b.curve_loop == lp)[0]
        pieces = tuple(Piece(_sample(b, c, b.curve_t0[c], b.curve_t1[c]),
                             ((int(c), float(b.curve_t0[c]), float(b.curve_t1[c])),)) for c in members)
        loops.append((None, pieces, sum(_green(b.curves[c], b.curve_t0[c], b.curve_t1[c]) for c in members)))
    outer = [x for x in loops if x[2] > 0]
    inner = [x for x in loops if x[2] <= 0]
    outlines = [outline(graph, x[0], x[1], b) for x in outer]
    polys = [o[0] for o in outlines]
    holes_of = [[] for _ in outer]
    for x in inner:
        probe = shapely.Point(x[1][0].points[len(x[1][0].points) // 2])
        owners = [i for i, poly in enumerate(polys) if shapely.distance(poly, probe) <= 1e-9 * b.diagonal]
        if not owners:
            raise DecompositionError("a hole of the face lies in no block")
        holes_of[min(owners, key=lambda i: polys[i].area)].append(x)
    blocks = []
    keys = []
    for (_, pieces, area), (poly, pts, angles, lowest), holes in zip(outer, outlines, holes_of):
        quads = _pattern(b, angles).copy()
        for key, n in (node_quads or {}).items():
            at = row_norms(pts - np.asarray(key, float)) <= graph.tol
            quads[at] = n
        polygon, centroid = with_holes(graph, poly, pieces, [h[1] for h in holes], b)
        keys.append(lowest + centroid)
        inside = np.zeros(0, dtype=np.int64)
        if singularities is not None and len(singularities):
            inside = _inside(b, polygon, singularities.positions)
        for arr in (quads, inside):
            arr.setflags(write=False)
        blocks.append(Block(tuple(pieces), tuple(h[1] for h in holes), pts, angles, quads,
                            float(area + sum(h[2] for h in holes)), polygon, inside))
    # deterministic order, the same at any scale: by the lowest-leftmost point
    # of each block, then by its centroid (blocks can share that point)
    ordered = tuple(blk for _, blk in sorted(zip(keys, blocks), key=lambda kv: kv[0]))
    return _claim_on_sides(ordered, singularities, graph.tol) if singularities is not None else ordered
