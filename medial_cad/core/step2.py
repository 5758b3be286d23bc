"""Step 2's candidate cuts (see :mod:`medial_cad.core.isolate`): straight
rays that meet a boundary or split near perpendicular, shortest medial paths
between singularities, and the ranked cuts of one pair of clusters along
its path."""

from __future__ import annotations

import functools
import math
import weakref

import numpy as np

from . import jit
from .blocks import Split
from .cuts import clear_mask, sample_cut, split_shapes
from .rays import ray_hit
from .singularities import Host
from .fastnum import linspace, norm_is_sqrt, row_norms

_PERPENDICULAR = math.radians(20)


def _perpendicular_hit(b, origin, d, splits, past=0.0, limit=_PERPENDICULAR, memo=None, key=None):
    """A straight ray from ``origin`` along ``d``: (point, end, where, deviation)
    if it first meets a boundary curve (away from corners) or a split within
    ``limit`` (20°) of perpendicular, beyond the distance ``past``; else None.
    ``memo``: a dict of the rays already cast against these same ``splits``
    (what they meet, whatever ``past`` and ``limit``), by ``key`` (the bytes
    of origin and d as float arrays; made here unless given)."""
    if memo is None:
        hit, seen = _ray_end(b, origin, d, splits), None
    else:
        if key is None:
            key = (np.asarray(origin, float).tobytes(), np.asarray(d, float).tobytes())
        if key not in memo:
            memo[key] = _ray_end(b, origin, d, splits)
        hit = memo[key]
    if hit is None:
        return None
    dist, seen = hit
    if dist <= past or seen is None:
        return None
    p, end, where, deviation = seen
    if deviation > limit + 1e-9:
        return None
    return p, end, where, deviation


def _ray_end(b, origin, d, splits):
    """(distance, (point, end, where, deviation) or None) where the ray first
    meets a boundary curve or a split (None there: at a corner or at a
    split's end on the boundary), or None when it meets nothing."""
    hit = ray_hit(b, origin, d, splits)
    if hit is None:
        return None
    dist, p, where = hit
    if where[0] == "boundary":
        if len(b.corners) and _nearest(b.corners.position, p) <= 1e-3 * dist:
            return dist, None
        tangent = _tangent(b, where[1], where[2])
        end = (where[1], where[2])
    else:
        seg = splits[where[1]].points[where[2]:where[2] + 2]
        tangent = (seg[1] - seg[0]) / max(np.linalg.norm(seg[1] - seg[0]), 1e-300)
        at = row_norms(seg - p)
        if at.min() <= 1e-3 * dist:  # onto a node of the split: end there, nothing to insert
            node = where[2] + int(np.argmin(at))
            host = splits[where[1]]
            if (node == 0 and host.start is not None) or (node == len(host.points) - 1 and host.end is not None):
                return dist, None  # the split's end on the boundary: a corner, not a T
            p = host.points[node].copy()
            where = ("node", where[1], node)
        end = None
    deviation = math.asin(min(1.0, abs(float(tangent @ d))))
    return dist, (p, end, where, deviation)


def _nearest(points, p):
    """``row_norms(points - p).min()`` of the (non-empty) ``points``, by
    :func:`._kernels_rays.nearest` where the kernels are in use."""
    compiled = jit.kernels(len(points))
    if compiled is None:
        return row_norms(points - p).min()
    return compiled.nearest(points, p[0], p[1])


_TANGENTS: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()


def _tangent(b, curve, param) -> np.ndarray:
    """``b.curves[curve].tangent(param)[0]``, remembered per boundary: rays
    are cast again, to the same boundary points, whenever the splits change."""
    memo = _TANGENTS.setdefault(b, {})
    key = (curve, param)
    if key not in memo:
        memo[key] = b.curves[curve].tangent(param)[0]
    return memo[key]


def _length(dx, dy) -> float:
    """np.linalg.norm of the vector (dx, dy), which is √(dx² + dy²), on floats
    (numpy's own where the probe finds otherwise)."""
    dx, dy = float(dx), float(dy)
    if norm_is_sqrt():
        return math.sqrt(dx * dx + dy * dy)
    return float(np.linalg.norm(np.array([dx, dy])))


@functools.lru_cache(maxsize=None)
def _geos_length_is_sqrt() -> bool:
    """Whether GEOS gives a two-point line's length as √(dx² + dy²) bit for
    bit here (its sum over segments, one segment: the same operations)."""
    import shapely

    rng = np.random.default_rng(11)
    a = rng.standard_normal((400, 2)) * rng.uniform(1e-3, 1e3, (400, 1))
    c = a + rng.standard_normal((400, 2)) * rng.uniform(1e-6, 1e3, (400, 1))
    geos = shapely.length(shapely.linestrings(np.stack([a, c], axis=1)))
    return all(math.sqrt((x1 - x0) * (x1 - x0) + (y1 - y0) * (y1 - y0)) == g
               for (x0, y0), (x1, y1), g in zip(a.tolist(), c.tolist(), geos.tolist()))


def _line_length(p, q) -> float:
    """``shapely.LineString([p, q]).length`` (as the ray's cut was measured),
    on floats where the probe finds GEOS computes it so."""
    if _geos_length_is_sqrt():
        (x0, y0), (x1, y1) = p.tolist(), q.tolist()
        return math.sqrt((x1 - x0) * (x1 - x0) + (y1 - y0) * (y1 - y0))
    import shapely

    return float(shapely.linestrings([p, q]).length)


def _edge_arc(e) -> np.ndarray:
    return np.concatenate([[0.0], np.cumsum(row_norms(np.diff(e.points, axis=0)))])


class _Paths:
    """Shortest paths along the medial axis between singularity hosts."""

    def __init__(self, axis):
        from scipy.sparse import coo_matrix
        from scipy.sparse.csgraph import dijkstra

        self.axis = axis
        self.arcs = {}
        self.paths = {}
        n = len(axis.vertices)
        self.best_edge = {}
        for ei, e in enumerate(axis.edges):
            if e.closed or e.start == e.end:
                continue
            key = (min(e.start, e.end), max(e.start, e.end))
            length = _edge_arc(e)[-1]
            if key not in self.best_edge or length < self.best_edge[key][1]:
                self.best_edge[key] = (ei, length)
        rows = [k[0] for k in self.best_edge] + [k[1] for k in self.best_edge]
        cols = [k[1] for k in self.best_edge] + [k[0] for k in self.best_edge]
        vals = [v[1] for v in self.best_edge.values()] * 2
        graph = coo_matrix((vals, (rows, cols)), shape=(n, n)).tocsr()
        self.dist, self.pred = dijkstra(graph, return_predecessors=True)

    def _ends(self, sing, i):
        """(vertex, partial interval, partial length) ways to leave a host."""
        if sing.host[i] == Host.VERTEX:
            return [(int(sing.host_index[i]), None, 0.0)]
        ei, s = int(sing.host_index[i]), int(sing.host_segment[i])
        e = self.axis.edges[ei]
        if ei not in self.arcs:
            self.arcs[ei] = _edge_arc(e)
        arc = self.arcs[ei]
        out = []
        if e.start >= 0:
            out.append((e.start, (ei, 1, s), arc[s]))
        if e.end >= 0:
            out.append((e.end, (ei, s + 1, len(e.points) - 2), arc[-1] - arc[min(s + 1, len(arc) - 1)]))
        return out

    def between(self, sing, a, b):
        """(edge intervals (edge, lo, hi), inner vertices) of the shortest medial
        path between singularities a and b, remembered (each pass of step 2
        asks again)."""
        key = (id(sing), a, b)
        hit = self.paths.get(key)
        if hit is None or hit[0] is not sing:
            hit = self.paths[key] = (sing, self._between(sing, a, b))
        return hit[1]

    def _between(self, sing, a, b):
        if sing.host[a] == sing.host[b] == Host.EDGE and sing.host_index[a] == sing.host_index[b]:
            lo, hi = sorted((int(sing.host_segment[a]), int(sing.host_segment[b])))
            return [(int(sing.host_index[a]), lo + 1, hi)], []
        best = None
        for va, ia, la in self._ends(sing, a):
            for vb, ib, lb in self._ends(sing, b):
                total = la + lb + self.dist[va, vb]
                if np.isfinite(total) and (best is None or total < best[0]):
                    best = (total, va, ia, vb, ib)
        if best is None:
            return [], []
        _, va, ia, vb, ib = best
        chain = [vb]
        while chain[-1] != va:
            chain.append(int(self.pred[va, chain[-1]]))
        chain = chain[::-1]
        intervals = [iv for iv in (ia, ib) if iv is not None]
        for u, v in zip(chain[:-1], chain[1:]):
            ei = self.best_edge[(min(u, v), max(u, v))][0]
            intervals.append((ei, 1, len(self.axis.edges[ei].points) - 2))
        inner = [v for v in chain if not (v == va and ia is None) and not (v == vb and ib is None)]
        return intervals, inner


def _balance(q, ends) -> np.float64:
    """| |q − a| − |q − b| | / (|q − a| + |q − b|) for the point ``q`` and
    ``ends`` (a_x, a_y, b_x, b_y), the lengths as np.linalg.norm gives them:
    on floats, the operations numpy's scalars did."""
    (qx, qy), (ax, ay, bx, by) = q.tolist(), ends
    da = _length(qx - ax, qy - ay)
    db = _length(qx - bx, qy - by)
    return np.float64(abs(da - db) / max(da + db, 1e-300))


def _rank(kind, deviation, balance, stretch=0.0):
    """Lower is better: the kind first, then the deviation from straight (or
    from π/2) with a quarter weight on imbalance between the two clusters
    and on length beyond the local inscribed diameter."""
    x = deviation + 0.25 * balance + 0.25 * max(stretch, 0.0)
    if type(x) is np.float64 and 0.0 <= x < 1e9:
        # numpy's round(x, 6) is rint(x · 1e6) / 1e6 (round half to even, as
        # Python's round to an integer), without its per-call array set-up
        return kind, np.float64(round(float(x) * 1e6) / 1e6)
    return kind, round(x, 6)


def _path_grid(lo, hi) -> np.ndarray:
    """``np.unique(np.round(np.linspace(lo, hi, min(hi - lo + 1, 24))).astype(int))``:
    the rounded grid never decreases, so its unique values are where it changes."""
    grid = np.round(linspace(lo, hi, min(hi - lo + 1, 24))).astype(int)
    return grid[np.concatenate([[True], grid[1:] != grid[:-1]])]


def _clear_points(lines, e, ei, lo, hi, margin, lasting):
    """(idx, clear): the path points step 2 tries on edge ``e`` (number ei)
    between its points lo and hi (at most 24, evenly spread) and
    :func:`.cuts.clear_mask` ``(lines, e, idx, margin)`` of them. What does
    not depend on the splits (which points are inner ones whose radii do
    not collapse, and their pairs of medial radii as LineStrings) is
    remembered in ``lasting``."""
    import shapely

    key = ("path points", ei, lo, hi)
    if key not in lasting:
        idx = _path_grid(lo, hi)
        inner = clear_mask(None, e, idx)
        j = idx[inner]
        cuts = shapely.linestrings(np.stack([e.left.points[j], e.points[j], e.right.points[j]], axis=1)) \
            if len(j) else None
        lasting[key] = (idx, inner, cuts, e.radius[j])
    idx, inner, cuts, radius = lasting[key]
    clear = inner.copy()
    if lines is not None and clear.any():
        clear[clear] = shapely.distance(cuts, lines) >= margin * radius
    return idx, clear


def _step2_candidates(b, cross, axis, sing, splits, blk, pair, intervals, inner, loose=False, with_rays=True,
                      with_pairs=True, memo=None, lasting=None):
    """The candidates of one pair of clusters, as (rank, n, candidate) and,
    for the straight rays (cast only when tried, see :func:`in_order`),
    (lower bound, n, make): n numbers them in the order they are found.
    ``memo``: a dict kept while ``splits`` and the blocks stay the same (rays
    cast, and the usable path points of a block), so later passes reuse the
    earlier ones' work; ``lasting``: one kept while the axis and the
    singularities do (each path point's balance, pair of medial radii and
    ray directions)."""
    import shapely

    memo = {} if memo is None else memo
    lasting = {} if lasting is None else lasting
    rays_cast = memo.setdefault("rays", {})

    pa, pb = sing.positions[pair[0]], sing.positions[pair[1]]
    own = sing.positions[blk.singularities] if len(blk.singularities) else np.zeros((0, 2))

    ends = (*pa.tolist(), *pb.tolist())

    # the second, loose pass lets cuts come closer to singularities and splits
    near, margin, limit = (0.1, 0.05, math.radians(35)) if loose else (0.3, 0.1, _PERPENDICULAR)

    def far_from_singularities(q, r):
        return not len(own) or row_norms(own - q).min() >= near * r

    out, pending = [], []

    def spokes(where, q, touching):
        """(touching point p, unit direction d to q, curve, param, |q − p|, the
        bytes of p and d: the ray's key), remembered."""
        if where not in lasting:
            kept = []
            for p, curve, param in touching:
                d = q - p
                n = _length(d[0], d[1])  # np.linalg.norm(q - p), on floats
                if n > 1e-9 * b.diagonal:
                    u = d / n
                    kept.append((p, u, curve, param, n, (p.tobytes(), u.tobytes())))
            lasting[where] = kept
        return lasting[where]

    def balance_at(where, q):
        if where not in lasting:
            lasting[where] = _balance(q, ends)
        return lasting[where]

    def rays(directions, r, bal):
        if not with_rays:
            return
        bound = lasting.get(("bound", bal))  # (a function of the balance alone)
        if bound is None:
            bound = lasting["bound", bal] = _rank(0, 0.0, bal)  # no ray ranks better: deviation and stretch add
        for p, d, curve, param, n, key in directions:
            pending.append((bound, len(out) + len(pending), functools.partial(ray, r, bal, p, d, curve, param, n, key)))

    def ray(r, bal, p, d, curve, param, n, key):
        """The rank of the ray's cut and a function that finishes it (see
        :func:`in_order`: its check against the splits waits until tried)."""
        hit = _perpendicular_hit(b, p, d, splits, past=n + near * r, limit=limit, memo=rays_cast, key=key)
        if hit is None:
            return None
        point, end, where, dev = hit
        key = ("line", *key)
        if key not in memo:  # the cut's length, and its distances to the splits once needed
            memo[key] = [_line_length(p, point), None]
        rank = _rank(0, dev, bal, memo[key][0] / (2 * r) - 1)
        return rank, functools.partial(finish, rank, r, p, point, end, where, curve, param, memo[key])

    def finish(rank, r, p, point, end, where, curve, param, line):
        if len(split_geoms):
            if line[1] is None:
                line[1] = shapely.distance(shapely.linestrings([p, point]), split_geoms)
            gap = line[1].copy()
            if where[0] == "split":
                gap[where[1]] = np.inf
            if (gap < 2 * margin * r).any():
                return None  # would leave a sliver beside an earlier split
        sp = Split(np.array([p, point]), (int(curve), float(param)), end, "singularity")
        return rank, sp, where, pair

    n_rays = 0
    lines, split_geoms = split_shapes(splits)
    for ei, lo, hi in intervals:
        e = axis.edges[ei]
        if hi < lo:
            continue
        key = ("usable", id(blk), ei, lo, hi, loose)
        if key not in memo:
            idx, usable = _clear_points(lines, e, ei, lo, hi, margin, lasting)
            if len(own):  # far from the block's singularities
                gap = row_norms(e.points[idx][:, None, :] - own[None, :, :], axis=2).min(axis=1)
                usable &= gap >= near * e.radius[idx]
            usable[usable] = shapely.contains_xy(blk.polygon, e.points[idx[usable]][:, 0],
                                                 e.points[idx[usable]][:, 1])
            memo[key] = idx[usable].tolist()  # Python ints: cheaper keys and indices, the same values
        for i in memo[key]:
            if with_pairs:
                c = lasting.get(("pair", pair, ei, i))
                if c is None:
                    bal = balance_at(("balance", pair, ei, i), e.points[i])
                    theta = float(e.medial_angle[i])  # sample_cut's angle; its Split only where it is the candidate
                    if theta >= 3 * math.pi / 4:  # refined to the straightest nearby pair when tried
                        c = (_rank(0, math.pi - theta, bal), (e, int(i)), None, pair)
                    else:
                        sp, theta = sample_cut(e, i, "singularity")
                        c = (_rank(1, abs(theta - math.pi / 2), bal), sp, None, pair)
                    lasting["pair", pair, ei, i] = c
                out.append((c[0], len(out) + len(pending), c))
            if n_rays % 3 == 0 and with_rays:  # straight rays from every third path point (and every junction)
                q, r = e.points[i], float(e.radius[i])
                where = ("spokes", ei, i)
                directions = lasting[where] if where in lasting else spokes(
                    where, q, [(e.left.points[i], e.left.curve[i], e.left.param[i]),
                               (e.right.points[i], e.right.curve[i], e.right.param[i])])
                rays(directions, r, balance_at(("balance", pair, ei, i), q))
            n_rays += 1
    for v in inner:  # junctions on the path: straight rays along their spokes
        vert = axis.vertices[v]
        q, r = np.asarray(vert.position, float), float(vert.radius)
        key = ("junction", id(blk), v, loose)
        if key not in memo:
            memo[key] = far_from_singularities(q, r) and blk.polygon.contains(shapely.Point(*q))
        if not memo[key]:
            continue
        if with_rays and ("spokes", "vertex", v) not in lasting:
            touching = []
            for e in axis.edges:
                for end, j in ((e.start, 0), (e.end, -1)):
                    if end == v:
                        touching += [(e.left.points[j], e.left.curve[j], e.left.param[j]),
                                     (e.right.points[j], e.right.curve[j], e.right.param[j])]
            spokes(("spokes", "vertex", v), q, touching)
        if with_rays:
            rays(lasting["spokes", "vertex", v], r, balance_at(("balance", pair, "vertex", v), q))
    return out, pending
