"""Numba kernels of stage 1 (see :mod:`.jit`). Imported only through
:func:`.jit.kernels`."""

from __future__ import annotations

import math

import numba
import numpy as np

__all__ = ["pair_thickness", "grid_pairs", "band_thickness", "nearest_thickness"]

_jit = numba.njit(cache=True, nogil=True, error_model="numpy")
#: band_thickness' grid cells are this many times finer than a band's largest reach
SPLIT = 4
#: band_thickness indexes its grid's cells directly where they number at most this many a sample
DENSE = 16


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
        # sampling._far (written out: helpers with array arguments cost
        # reference counting on every call)
        lp = loop[i]
        same_loop = lp == loop[j]
        along = abs(arclength[i] - arclength[j])
        along = min(along, loop_lengths[lp] - along)
        if not ((not same_loop or along > 2.0 * dist) and dist > 0):
            continue
        if same_loop:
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
            if path_all == 1 and path_cvx == 1:
                continue  # round one convex corner: its flare
        if for_a and dist < thick[i]:
            thick[i] = dist
        if for_b and dist < thick[j]:
            thick[j] = dist


@_jit
def _grid_pairs(x, y, order, sk, ny, lim, out_a, out_b):
    """Pairs (i, j) of points in the same or neighbouring cells with
    squared distance at most ``lim``, each once: ``sk`` are the points'
    cell keys (column * ny + row + 1) sorted, ``order`` the points in that
    order. Written to out_a, out_b while they last; returns how many."""
    n = len(order)
    run_start = np.empty(n + 1, dtype=np.int64)
    n_runs = 0
    for p in range(n):
        if p == 0 or sk[p] != sk[p - 1]:
            run_start[n_runs] = p
            n_runs += 1
    run_start[n_runs] = n
    run_key = np.empty(n_runs, dtype=np.int64)
    for c in range(n_runs):
        run_key[c] = sk[run_start[c]]
    cap = len(out_a)
    k = 0
    for c in range(n_runs):
        kc = run_key[c]
        # this cell, the next one in its column, and three in the next column
        lo = np.searchsorted(run_key, kc + ny - 1)
        for d in range(-1, 4):
            if d == -1:
                other = c
            elif d == 0:
                other = c + 1
                if other >= n_runs or run_key[other] != kc + 1:
                    continue
            else:
                other = lo + d - 1
                if other >= n_runs or run_key[other] > kc + ny + 1:
                    continue
            for p in range(run_start[c], run_start[c + 1]):
                i = order[p]
                q0 = p + 1 if other == c else run_start[other]
                for q in range(q0, run_start[other + 1]):
                    j = order[q]
                    dx, dy = x[j] - x[i], y[j] - y[i]
                    if dx * dx + dy * dy <= lim:
                        if k < cap:
                            out_a[k], out_b[k] = i, j
                        k += 1
    return k


@_jit
def grid_pairs(x, y, order, sk, ny, lim):
    """:func:`_grid_pairs` as two arrays."""
    a = np.empty(8 * len(x), dtype=np.int64)
    b = np.empty(8 * len(x), dtype=np.int64)
    k = _grid_pairs(x, y, order, sk, ny, lim, a, b)
    if k > len(a):
        a = np.empty(k, dtype=np.int64)
        b = np.empty(k, dtype=np.int64)
        _grid_pairs(x, y, order, sk, ny, lim, a, b)
    return a[:k], b[:k]


@_jit
def band_thickness(band, bands, x, y, reach, thick, count, loop, arclength, loop_lengths, loop_offsets,
                   cum_all, cum_cvx, is_corner, convex):
    """sampling._band_pairs and :func:`pair_thickness` in one pass: for
    each band of reaches, the samples of the band against all samples in
    the neighbouring cells of a grid of side the band's largest reach
    (a hair more), each ordered pair (i in the band, j != i) at distance
    below ``reach[i]`` counted for i and lowering ``thick[i]`` when across
    the face. Pairs are taken in another order than the KD-tree gives
    them; the counts and minima do not depend on it. (The cells are SPLIT
    times finer than the band's reach and each sample scans as many as its
    own reach needs: reaches within a band differ by up to four. Where
    the cells a scan can reach number at most DENSE a sample, the samples
    are counting-sorted by cell and each cell's first found by index,
    else argsorted and found by bisection: the same samples either way.)

    Returns False, touching nothing, where a band's grid would need more
    than 1e6 cells a side (the caller then searches with KD-trees)."""
    n = len(x)
    nb = len(bands)
    if n == 0:
        return True
    xmin, xmax, ymin, ymax = x[0], x[0], y[0], y[0]
    for p in range(n):
        xmin, xmax = min(xmin, x[p]), max(xmax, x[p])
        ymin, ymax = min(ymin, y[p]), max(ymax, y[p])
    span = max(xmax - xmin, ymax - ymin)
    top = np.full(nb, -np.inf)
    for p in range(n):
        k = np.searchsorted(bands, band[p])
        if reach[p] > top[k]:
            top[k] = reach[p]
    for k in range(nb):
        if not (top[k] > 0 and span < 1e6 * top[k]):
            return False
    key = np.empty(n, dtype=np.int64)
    sk = np.empty(n, dtype=np.int64)
    sx, sy = np.empty(n), np.empty(n)
    for kb in range(nb):
        # cells SPLIT times finer than the band's largest reach: each sample
        # scans the columns and rows its own reach can reach (a hair more)
        cell = top[kb] * (1 + 1e-9) / SPLIT
        ny = int(math.floor((ymax - ymin) / cell)) + 2 * SPLIT + 3
        for p in range(n):
            ix = int(math.floor((x[p] - xmin) / cell))
            iy = int(math.floor((y[p] - ymin) / cell))
            key[p] = ix * ny + iy + SPLIT + 1
        # the keys a scan can ask for: [k0, k0 + span_keys)
        pad = (SPLIT + 1) * ny + SPLIT + 1
        k0 = SPLIT + 1 - pad
        span_keys = int(math.floor((xmax - xmin) / cell)) * ny + ny - SPLIT - 2 + pad + 2 - k0
        dense = span_keys <= DENSE * n + 4096
        if dense:
            # few cells: counting sort, and first[k - k0] = the first
            # sorted sample with key k or more (np.searchsorted's answer)
            first = np.zeros(span_keys + 1, dtype=np.int64)
            for p in range(n):
                first[key[p] - k0 + 1] += 1
            for t in range(1, span_keys + 1):
                first[t] += first[t - 1]
            fill = first[:span_keys].copy()
            order = np.empty(n, dtype=np.int64)
            for p in range(n):
                t = key[p] - k0
                order[fill[t]] = p
                fill[t] += 1
        else:
            first = np.zeros(1, dtype=np.int64)
            order = np.argsort(key)
        for p in range(n):
            o = order[p]
            sk[p], sx[p], sy[p] = key[o], x[o], y[o]
        for i in range(n):
            if band[i] != bands[kb]:
                continue
            xi, yi, ri = x[i], y[i], reach[i]
            m = min(int(math.ceil(ri / cell + 1e-6)), SPLIT + 1)
            # squared distances above this are at least ri away (a wide
            # margin over sqrt's rounding): no square root for them
            lim = ri * ri * (1 + 1e-6)
            c_i, t_i = count[i], thick[i]
            for d in range(-m, m + 1):
                kc = key[i] + d * ny
                if dense:
                    q, end = first[kc - m - k0], first[kc + m + 1 - k0]
                else:
                    # np.searchsorted(sk, kc - m), written out (see below)
                    q, hi = 0, n
                    while q < hi:
                        mid = (q + hi) >> 1
                        if sk[mid] < kc - m:
                            q = mid + 1
                        else:
                            hi = mid
                    end = q
                    while end < n and sk[end] <= kc + m:
                        end += 1
                while q < end:
                    dx, dy = sx[q] - xi, sy[q] - yi
                    j = order[q]
                    q += 1
                    s2 = dx * dx + dy * dy
                    if s2 > lim or j == i:
                        continue
                    dist = math.sqrt(s2)
                    if not dist < ri:
                        continue
                    c_i += 1
                    if not dist < t_i:
                        continue
                    # sampling._far, as in pair_thickness (written out: even
                    # an inlined helper with array arguments costs reference
                    # counting on every call, here most of the time)
                    lp = loop[i]
                    same_loop = lp == loop[j]
                    along = abs(arclength[i] - arclength[j])
                    along = min(along, loop_lengths[lp] - along)
                    if not ((not same_loop or along > 2.0 * dist) and dist > 0):
                        continue
                    if same_loop:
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
                        if path_all == 1 and path_cvx == 1:
                            continue  # round one convex corner: its flare
                    t_i = dist
            count[i], thick[i] = c_i, t_i
    return True


@_jit
def nearest_thickness(rows, k, x, y, reach, thick, loop, arclength, loop_lengths, loop_offsets, cum_all, cum_cvx,
                      is_corner, convex):
    """sampling._crowded_fallback without the KD-tree: for each of ``rows``
    the k nearest samples (the row itself included) by squared distance
    dx² + dy² (cKDTree's, see sampling._kd_is_sqrt), found by scanning all
    samples; ``thick`` of the row set to the least distance among them to a
    sample across the face (sampling._far) if below its reach, else inf.

    Returns False, touching nothing, where the k-th and (k + 1)-th nearest
    of a row are equally far (which of them the KD-tree keeps is its own
    affair); the caller then asks the KD-tree."""
    n = len(x)
    out = np.empty(len(rows))
    s2s = np.empty(k + 1)
    idx = np.empty(k + 1, dtype=np.int64)
    for r in range(len(rows)):
        i = rows[r]
        xi, yi = x[i], y[i]
        m = 0  # the m ≤ k + 1 least squared distances so far, ascending
        for j in range(n):
            dx, dy = x[j] - xi, y[j] - yi
            s2 = dx * dx + dy * dy
            if m == k + 1:
                if not s2 < s2s[k]:
                    continue
                m -= 1
            q = m
            while q > 0 and s2s[q - 1] > s2:
                s2s[q], idx[q] = s2s[q - 1], idx[q - 1]
                q -= 1
            s2s[q], idx[q] = s2, j
            m += 1
        if m > k and s2s[k] == s2s[k - 1]:
            return False
        best = np.inf
        for q in range(min(m, k)):
            j = idx[q]
            dist = math.sqrt(s2s[q])
            if not dist < best:
                continue
            # sampling._far, as in pair_thickness
            lp = loop[i]
            same_loop = lp == loop[j]
            along = abs(arclength[i] - arclength[j])
            along = min(along, loop_lengths[lp] - along)
            if not ((not same_loop or along > 2.0 * dist) and dist > 0):
                continue
            if same_loop:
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
                if path_all == 1 and path_cvx == 1:
                    continue  # round one convex corner: its flare
            best = dist
        out[r] = best if best < reach[i] else np.inf
    for r in range(len(rows)):
        thick[rows[r]] = out[r]
    return True
