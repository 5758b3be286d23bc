"""Numba kernels of stage 1 (see :mod:`.jit`). Imported only through
:func:`.jit.kernels`."""

from __future__ import annotations

import math

import numba

__all__ = ["pair_thickness"]

_jit = numba.njit(cache=True, nogil=True, error_model="numpy")


@_jit
def _far(i, j, dist, loop, arclength, loop_lengths, loop_offsets, cum_all, cum_cvx, is_corner, convex):
    """sampling._far for one pair."""
    lp = loop[i]
    same_loop = lp == loop[j]
    along = abs(arclength[i] - arclength[j])
    along = min(along, loop_lengths[lp] - along)
    if not ((not same_loop or along > 2.0 * dist) and dist > 0):
        return False
    if not same_loop:
        return True
    base = loop_offsets[lp]
    off = base + lp
    size = loop_offsets[lp + 1] - base
    lo, hi = min(i, j) - base, max(i, j) - base
    inner_all = cum_all[off + hi + 1] - cum_all[off + lo]
    inner_cvx = cum_cvx[off + hi + 1] - cum_cvx[off + lo]
    if abs(arclength[i] - arclength[j]) <= loop_lengths[lp] / 2:
        path_all, path_cvx = inner_all, inner_cvx
    else:
        path_all = cum_all[off + size] - inner_all + (int(is_corner[i]) + int(is_corner[j]))
        path_cvx = cum_cvx[off + size] - inner_cvx + (int(convex[i]) + int(convex[j]))
    return not (path_all == 1 and path_cvx == 1)


@_jit
def pair_thickness(a, b, both, x, y, reach, thick, count, loop, arclength, loop_lengths, loop_offsets,
                   cum_all, cum_cvx, is_corner, convex):
    """sampling.thickness_within's pass over the pairs (a, b) found within
    reach (each found from both sides when ``both``): lowers ``thick`` to
    the distance of every pair across the face within a sample's reach and
    counts the pairs within reach of each sample (``count``), in place."""
    for k in range(len(a)):
        i, j = a[k], b[k]
        dx, dy = x[j] - x[i], y[j] - y[i]
        dist = math.sqrt(dx * dx + dy * dy)
        for_a = dist < reach[i]
        for_b = both and dist < reach[j]
        if not (for_a or for_b):
            continue
        count[i] += for_a
        count[j] += for_b
        if _far(i, j, dist, loop, arclength, loop_lengths, loop_offsets, cum_all, cum_cvx, is_corner, convex):
            if for_a and dist < thick[i]:
                thick[i] = dist
            if for_b and dist < thick[j]:
                thick[j] = dist
