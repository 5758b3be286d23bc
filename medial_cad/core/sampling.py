"""The sampling rules of :class:`~medial_cad.core.boundary.Boundary`
(see that module's docstring): curvature-adaptive first samples on each
curve, then refinement to the local feature size."""

from __future__ import annotations

import functools
import math

import numpy as np

from . import jit
from .fastnum import grid as unit_grid
from .fastnum import linspace
from .geometry import Arc, Curve

__all__ = ["initial_params", "feature_targets", "thickness_within", "refine_to_features"]

#: the local feature size looks at this many nearest samples (the sample itself included)
NEIGHBOURS = 16


def initial_params(curve: Curve, h: float, max_turn: float) -> np.ndarray:
    """Parameters meeting rules 1 and 2: equal steps of ∫ max(1/h, |κ|/max_turn) ds."""
    if curve.kind == "line":
        n = max(1, math.ceil(curve.length / h - 1e-9))
        return linspace(curve.t0, curve.t1, n + 1)[:-1]
    grid = unit_grid(curve.t0, curve.t1, 513)  # (linspace's, read-only)
    if type(curve) is Arc:  # the same values without the (513, 2) arrays (constant curvature)
        kappa = abs(math.copysign(1.0 / curve.radius, curve.sweep))
        density = curve.speed(grid) * np.maximum(1.0 / h, kappa / max_turn)
    else:
        speed = np.linalg.norm(curve.derivative(grid), axis=1)
        kappa = np.abs(curve.curvature(grid))
        density = speed * np.maximum(1.0 / h, kappa / max_turn)
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (density[1:] + density[:-1]) * np.diff(grid))])
    n = max(2, math.ceil(cum[-1] - 1e-9))
    return np.interp(linspace(0.0, cum[-1], n + 1)[:-1], cum, grid)


def _far(boundary, a, b, dist, counts) -> np.ndarray:
    """Whether sample ``b`` is *across* the face from sample ``a`` (flat
    arrays of pairs at distance ``dist``): on another loop, or more than
    twice as far along the loop as across, and not just round one convex
    corner (that is the corner's flare)."""
    loop_a = boundary.loop[a]
    same_loop = loop_a == boundary.loop[b]
    along = np.abs(boundary.arclength[a] - boundary.arclength[b])
    loop_len = boundary.loop_lengths[loop_a]
    along = np.minimum(along, loop_len - along)
    far = ((~same_loop) | (along > 2.0 * dist)) & (dist > 0)
    # among same-loop candidates, drop pairs whose shorter boundary path
    # rounds just one convex corner: that is the corner's flare
    sel = np.nonzero(far & same_loop)[0]
    a, b = a[sel], b[sel]
    cum_all, cum_cvx = counts
    lp = boundary.loop[a]
    base = boundary.loop_offsets[lp]
    off = base + lp
    size = boundary.loop_offsets[lp + 1] - base
    lo, hi = np.minimum(a, b) - base, np.maximum(a, b) - base
    inner_all = cum_all[off + hi + 1] - cum_all[off + lo]
    inner_cvx = cum_cvx[off + hi + 1] - cum_cvx[off + lo]
    forward = np.abs(boundary.arclength[a] - boundary.arclength[b]) <= boundary.loop_lengths[lp] / 2
    ends_all = boundary.is_corner[a].astype(int) + boundary.is_corner[b]
    ends_cvx = boundary.convex_mask[a].astype(int) + boundary.convex_mask[b]
    path_all = np.where(forward, inner_all, cum_all[off + size] - inner_all + ends_all)
    path_cvx = np.where(forward, inner_cvx, cum_cvx[off + size] - inner_cvx + ends_cvx)
    flare = (path_all == 1) & (path_cvx == 1)
    far[sel[flare]] = False
    return far


def _nearest_thickness(boundary, tree, rows, counts) -> np.ndarray:
    """Thickness at samples ``rows``: the distance to the nearest sample
    across the face among their NEIGHBOURS nearest (inf if none)."""
    n = len(boundary.points)
    k = min(n, NEIGHBOURS)
    dist, idx = tree.query(boundary.points[rows], k=k)
    dist, idx = dist.reshape(len(rows), k), idx.reshape(len(rows), k)
    a = np.repeat(rows, k)
    far = _far(boundary, a, idx.ravel(), dist.ravel(), counts).reshape(len(rows), k)
    return np.where(far, dist, np.inf).min(axis=1)


def feature_targets(boundary) -> np.ndarray:
    """Largest allowed spacing at each sample from the local feature size (rule 3)."""
    from scipy.spatial import cKDTree

    rows = np.arange(len(boundary.points))
    thick = _nearest_thickness(boundary, cKDTree(boundary.points), rows, boundary.corner_counts())
    return boundary.options.feature_fraction * 0.5 * thick


def thickness_within(boundary, reach) -> np.ndarray:
    """The thickness behind :func:`feature_targets` (twice the local feature
    size) at each sample where it is below ``reach`` (n,), else inf.

    Exactly :func:`feature_targets`' value there, for far less work: the
    samples within ``reach`` come from one pair search per band of reaches
    (a factor of four wide) instead of a nearest-neighbour query per sample;
    a sample with NEIGHBOURS or more others in reach falls back to that
    query (its nearest NEIGHBOURS might not hold them all).
    """
    points = boundary.points
    n = len(points)
    reach = np.asarray(reach, dtype=float)
    thick = np.full(n, np.inf)
    top = float(reach.max()) if n else 0.0
    if not top > 0:
        return thick
    band = np.minimum(np.floor(np.log2(top / np.maximum(reach, top * 1e-300)) / 2), 600).astype(np.int64)
    bands = np.unique(band)
    K = jit.kernels(n)
    x, y = np.ascontiguousarray(points[:, 0]), np.ascontiguousarray(points[:, 1])
    counts = boundary.corner_counts()
    if K is not None and len(bands) > 1:
        # several bands: each band's samples against the grid of its reach
        # in one kernel pass (the pairs the KD-trees of _band_pairs find)
        count = np.zeros(n, dtype=np.int64)
        bd = boundary
        if K.band_thickness(band, bands, x, y, reach, thick, count, bd.loop, bd.arclength, bd.loop_lengths,
                            bd.loop_offsets, counts[0], counts[1], bd.is_corner, bd.convex_mask):
            return _crowded_fallback(boundary, count >= NEIGHBOURS, reach, thick, counts)
    if K is not None and len(bands) == 1 and max(np.ptp(x), np.ptp(y)) < 1e6 * top:
        # one band: every pair within reach once, from a grid of cells
        parts = [_grid_pairs(K, x, y, top) + (True,)]
    else:
        parts = _band_pairs(points, reach, band, bands)
    K = jit.kernels(sum(len(p[0]) for p in parts))
    if K is not None:
        count = np.zeros(n, dtype=np.int64)
        bd = boundary
        for a, b, both in parts:
            K.pair_thickness(np.ascontiguousarray(a), np.ascontiguousarray(b), both, x, y, reach, thick, count,
                             bd.loop, bd.arclength, bd.loop_lengths, bd.loop_offsets, counts[0], counts[1],
                             bd.is_corner, bd.convex_mask)
        crowded = count >= NEIGHBOURS
    else:
        crowded = _pairs_numpy(boundary, parts, reach, thick, counts)
    return _crowded_fallback(boundary, crowded, reach, thick, counts)


def _crowded_fallback(boundary, crowded, reach, thick, counts) -> np.ndarray:
    """``thick`` with the samples that have NEIGHBOURS or more others in
    reach (``crowded``) answered by the nearest-neighbour query instead
    (by ``_kernels_sampling.nearest_thickness`` where it can)."""
    from scipy.spatial import cKDTree

    rows = np.nonzero(crowded)[0]
    if not len(rows):
        return thick
    K = jit.kernels(len(rows) * len(boundary.points))
    if K is not None and _kd_is_sqrt():
        bd = boundary
        x, y = np.ascontiguousarray(bd.points[:, 0]), np.ascontiguousarray(bd.points[:, 1])
        if K.nearest_thickness(rows, min(len(x), NEIGHBOURS), x, y, reach, thick, bd.loop, bd.arclength,
                               bd.loop_lengths, bd.loop_offsets, counts[0], counts[1], bd.is_corner,
                               bd.convex_mask):
            return thick
    near = _nearest_thickness(boundary, cKDTree(boundary.points), rows, counts)
    thick[rows] = np.where(near < reach[rows], near, np.inf)
    return thick


@functools.lru_cache(maxsize=None)
def _kd_is_sqrt() -> bool:
    """Whether ``cKDTree.query``'s distances are √(dx² + dy²) bit for bit
    here, and it picks the nearest by dx² + dy² (what
    ``_kernels_sampling.nearest_thickness`` computes): checked on 400
    random queries into 300 random points of very different scales."""
    from scipy.spatial import cKDTree

    rng = np.random.default_rng(11)
    points = rng.standard_normal((300, 2)) * rng.uniform(1e-3, 1e3, (300, 1))
    queries = rng.standard_normal((400, 2)) * rng.uniform(1e-3, 1e3, (400, 1))
    dist, idx = cKDTree(points).query(queries, k=NEIGHBOURS)
    d = queries[:, None, :] - points[None, :, :]
    s2 = d[..., 0] * d[..., 0] + d[..., 1] * d[..., 1]
    mine = np.sqrt(np.take_along_axis(s2, idx, axis=1))
    kth = np.sort(s2, axis=1)[:, NEIGHBOURS - 1]
    return bool(np.array_equal(mine, dist) and np.array_equal(kth, np.take_along_axis(s2, idx[:, -1:], axis=1)[:, 0]))


def _grid_pairs(K, x, y, r) -> tuple:
    """Every pair of points closer than ``r`` (and a few a hair further),
    each once, from a grid of cells of side ``r`` (what
    ``cKDTree.query_pairs(r)`` finds, faster on boundary samples): the
    kernel scans the cells, numpy sorts the points by cell (its stable sort
    is fast on keys that come in runs, as samples along a loop do)."""
    cell = r * (1 + 1e-9)
    ix = np.floor((x - x.min()) / cell).astype(np.int64)
    iy = np.floor((y - y.min()) / cell).astype(np.int64)
    ny = int(iy.max()) + 3
    key = ix * ny + iy + 1  # a cell's neighbours in its column are key ± 1
    order = np.argsort(key, kind="stable")
    return K.grid_pairs(x, y, order, key[order], ny, cell * cell)


def _band_pairs(points, reach, band, bands) -> list:
    """The pairs within reach, one KD-tree search per band of reaches:
    [(a, b, found from both sides)]."""
    from scipy.spatial import cKDTree

    n = len(points)
    tree = cKDTree(points, balanced_tree=False, compact_nodes=False)
    parts = []
    for k in bands:
        rows = np.nonzero(band == k)[0]
        r = float(reach[rows].max())
        if len(rows) == n:  # one band: every pair once
            pairs = tree.query_pairs(r, output_type="ndarray").astype(np.int64, copy=False)
            parts.append((pairs[:, 0], pairs[:, 1], True))
        else:  # pairs from this band's samples to all
            sub = cKDTree(points[rows], balanced_tree=False, compact_nodes=False)
            m = sub.sparse_distance_matrix(tree, r, output_type="ndarray")
            a, b = rows[m["i"]], m["j"].astype(np.int64)
            keep = a != b
            parts.append((a[keep], b[keep], False))
    return parts


def _pairs_numpy(boundary, parts, reach, thick, counts) -> np.ndarray:
    """:func:`thickness_within`'s pass over the pairs within reach: lowers
    ``thick`` in place; returns the samples with NEIGHBOURS or more."""
    points = boundary.points
    n = len(points)
    a = np.concatenate([p[0] for p in parts])
    b = np.concatenate([p[1] for p in parts])
    both = np.concatenate([np.full(len(p[0]), p[2]) for p in parts])
    x, y = points[:, 0].copy(), points[:, 1].copy()
    dx, dy = x[b] - x[a], y[b] - y[a]
    dist = np.sqrt(dx * dx + dy * dy)
    # each pair counts for a, and for b too when found from both sides
    for_a = dist < reach[a]
    for_b = both & (dist < reach[b])
    sel = np.nonzero(for_a | for_b)[0]
    a, b, dist, for_a, for_b = a[sel], b[sel], dist[sel], for_a[sel], for_b[sel]
    crowded = (np.bincount(a[for_a], minlength=n) + np.bincount(b[for_b], minlength=n)) >= NEIGHBOURS
    far = _far(boundary, a, b, dist, counts)  # symmetric in a and b
    use_a = far & for_a
    use_b = far & for_b
    np.minimum.at(thick, np.concatenate([a[use_a], b[use_b]]), np.concatenate([dist[use_a], dist[use_b]]))
    return crowded


def refine_to_features(boundary, h_min: float):
    """Split boundary segments until rule 3 holds everywhere (at most 12 rounds)."""
    scale = boundary.options.feature_fraction * 0.5
    for _ in range(12):
        nxt = boundary.next_sample
        seg_len = np.where(nxt > np.arange(len(boundary.points)),
                           boundary.arclength[nxt] - boundary.arclength,
                           boundary.loop_lengths[boundary.loop] - boundary.arclength)
        # a sample's target only matters where it is below the length of a
        # segment it ends (then that segment is split): look no further
        prev = np.empty_like(nxt)
        prev[nxt] = np.arange(len(nxt))
        # (split iff seg_len / target > 1 + 1e-9 below)
        reach = np.maximum(seg_len, seg_len[prev]) / (scale * (1 + 1e-9)) * (1 + 1e-12)
        target = np.maximum(scale * thickness_within(boundary, reach), h_min)
        seg_target = np.minimum(target, target[nxt])
        pieces = np.ceil(seg_len / seg_target - 1e-9).astype(np.int64)
        split = np.nonzero(pieces > 1)[0]
        if len(split) == 0:
            return boundary
        boundary = boundary.refined(split, pieces[split])
    return boundary
