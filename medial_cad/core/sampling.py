"""The sampling rules of :class:`~medial_cad.core.boundary.Boundary`
(see that module's docstring): curvature-adaptive first samples on each
curve, then refinement to the local feature size."""

from __future__ import annotations

import math

import numpy as np

from .geometry import Curve

__all__ = ["initial_params", "feature_targets", "refine_to_features"]


def initial_params(curve: Curve, h: float, max_turn: float) -> np.ndarray:
    """Parameters meeting rules 1 and 2: equal steps of ∫ max(1/h, |κ|/max_turn) ds."""
    if curve.kind == "line":
        n = max(1, math.ceil(curve.length / h - 1e-9))
        return np.linspace(curve.t0, curve.t1, n + 1)[:-1]
    grid = np.linspace(curve.t0, curve.t1, 513)
    speed = np.linalg.norm(curve.derivative(grid), axis=1)
    kappa = np.abs(curve.curvature(grid))
    density = speed * np.maximum(1.0 / h, kappa / max_turn)
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (density[1:] + density[:-1]) * np.diff(grid))])
    n = max(2, math.ceil(cum[-1] - 1e-9))
    return np.interp(np.linspace(0.0, cum[-1], n + 1)[:-1], cum, grid)


def feature_targets(boundary) -> np.ndarray:
    """Largest allowed spacing at each sample from the local feature size (rule 3)."""
    from scipy.spatial import cKDTree

    n = len(boundary.points)
    k = min(n, 16)
    dist, idx = cKDTree(boundary.points).query(boundary.points, k=k)
    i = np.broadcast_to(np.arange(n)[:, None], idx.shape)
    loop_i = boundary.loop[i]
    same_loop = loop_i == boundary.loop[idx]
    along = np.abs(boundary.arclength[i] - boundary.arclength[idx])
    loop_len = boundary.loop_lengths[loop_i]
    along = np.minimum(along, loop_len - along)
    far = ((~same_loop) | (along > 2.0 * dist)) & (dist > 0)
    # among same-loop candidates, drop pairs whose shorter boundary path
    # rounds just one convex corner: that is the corner's flare
    rows, cols = np.nonzero(far & same_loop)
    a, b = i[rows, cols], idx[rows, cols]
    cum_all, cum_cvx = boundary.corner_counts()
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
    far[rows[flare], cols[flare]] = False
    thick = np.where(far, dist, np.inf).min(axis=1)
    return boundary.options.feature_fraction * 0.5 * thick


def refine_to_features(boundary, h_min: float):
    """Split boundary segments until rule 3 holds everywhere (at most 12 rounds)."""
    for _ in range(12):
        target = np.maximum(feature_targets(boundary), h_min)
        nxt = boundary.next_sample
        seg_len = np.where(nxt > np.arange(len(boundary.points)),
                           boundary.arclength[nxt] - boundary.arclength,
                           boundary.loop_lengths[boundary.loop] - boundary.arclength)
        seg_target = np.minimum(target, target[nxt])
        pieces = np.ceil(seg_len / seg_target - 1e-9).astype(np.int64)
        split = np.nonzero(pieces > 1)[0]
        if len(split) == 0:
            return boundary
        boundary = boundary.refined(split, pieces[split])
    return boundary
