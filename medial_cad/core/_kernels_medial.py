"""Numba kernels of stage 2's bookkeeping (see :mod:`.jit`): the
triangulation's orientation and inside test, the refinement's row
selection, chains, the edge layout, corner lookups and locating boundary
points along their loop. Imported only through :func:`.jit.kernels`."""

from __future__ import annotations

import numba
import numpy as np

__all__ = ["next_rows", "monotone_bad", "orient_segments", "inside_triangles", "follow", "lowest_links",
           "corner_at", "keep_inside", "plain_ends", "scatter_points", "locate"]

LINE = 0  # curve_table.LINE
_jit = numba.njit(cache=True, nogil=True, error_model="numpy")


@_jit
def next_rows(rows, state, group, n_groups):
    """The rows whose group has a row with state 1 (refine_edges' loop)."""
    going = np.zeros(n_groups, dtype=np.bool_)
    for i in range(len(rows)):
        if state[i] == 1:
            going[group[rows[i]]] = True
    n = 0
    for i in range(len(rows)):
        if going[group[rows[i]]]:
            n += 1
    out = np.empty(n, dtype=np.int64)
    n = 0
    for i in range(len(rows)):
        if going[group[rows[i]]]:
            out[n] = rows[i]
            n += 1
    return out


@_jit
def monotone_bad(sl, sr, ll, lr, lengths, tol, offsets):
    """medial_refine.monotone's test: (E,) whether some step inside edge e
    (points offsets[e]:offsets[e + 1]) breaks the order of its touching
    points (arclengths sl, sr on loops ll, lr)."""
    n_e = len(offsets) - 1
    bad = np.zeros(n_e, dtype=np.bool_)
    for e in range(n_e):
        for i in range(offsets[e], offsets[e + 1] - 1):
            j = i + 1
            len_l, len_r = lengths[ll[i]], lengths[lr[i]]
            back_l = (sl[i] - sl[j] + tol) % len_l - tol  # as np.mod
            fwd_r = (sr[j] - sr[i] + tol) % len_r - tol
            if not (ll[i] == ll[j] and lr[i] == lr[j] and back_l <= len_l / 2 and fwd_r <= len_r / 2):
                bad[e] = True
                break
    return bad


@_jit
def orient_segments(tris, nbrs, px, py, seg_b):
    """triangulate's first pass: turn clockwise triangles (in the
    triangulator's coordinates px, py) counter-clockwise, in place, and find
    the half-edges (edge j from vertex j+1 to j+2) that are boundary
    segments forward and backward, (m, 3) each, and the segments present (n,)."""
    m = tris.shape[0]
    forward = np.zeros((m, 3), dtype=np.bool_)
    backward = np.zeros((m, 3), dtype=np.bool_)
    present = np.zeros(len(seg_b), dtype=np.bool_)
    for t in range(m):
        a, b, c = tris[t, 0], tris[t, 1], tris[t, 2]
        e1x, e1y = px[b] - px[a], py[b] - py[a]
        e2x, e2y = px[c] - px[a], py[c] - py[a]
        if e1x * e2y - e1y * e2x < 0:
            tris[t, 1], tris[t, 2] = c, b
            nbrs[t, 1], nbrs[t, 2] = nbrs[t, 2], nbrs[t, 1]
        for j in range(3):
            u, v = tris[t, (j + 1) % 3], tris[t, (j + 2) % 3]
            if seg_b[u] == v:
                forward[t, j] = True
                present[u] = True
            if seg_b[v] == u:
                backward[t, j] = True
                present[v] = True
    return forward, backward, present


@_jit
def inside_triangles(nbrs, forward, backward):
    """triangulate's inside test: the triangles joined, across edges that
    are not boundary segments, to one left of a segment (m,), and whether
    such a region also holds one right of a segment (inconsistent)."""
    m = nbrs.shape[0]
    inside = np.zeros(m, dtype=np.bool_)
    stack = np.empty(m, dtype=np.int64)
    top = 0
    for t in range(m):
        if forward[t, 0] or forward[t, 1] or forward[t, 2]:
            inside[t] = True
            stack[top] = t
            top += 1
    bad = False
    while top > 0:
        top -= 1
        t = stack[top]
        if backward[t, 0] or backward[t, 1] or backward[t, 2]:
            bad = True
        for j in range(3):
            u = nbrs[t, j]
            if u >= 0 and not inside[u] and not (forward[t, j] or backward[t, j]):
                inside[u] = True
                stack[top] = u
                top += 1
    return inside, bad


@_jit
def follow(succ, starts):
    """medial_chains._dfs without scipy: the half-links met following
    ``succ`` from each of ``starts`` in turn, each run until a half-link
    without successor or one already met (the runs are contiguous; their
    order, which may differ from the depth-first one, is sorted later)."""
    seen = np.zeros(len(succ), dtype=np.bool_)
    out = np.empty(len(succ), dtype=np.int64)
    k = 0
    for s in starts:
        h = s
        while h >= 0 and not seen[h]:
            seen[h] = True
            out[k] = h
            k += 1
            h = succ[h]
    return out[:k].copy()


@_jit
def lowest_links(links_left, succ, n_links):
    """medial_chains._lowest_links without scipy: the lowest link of every
    closed loop among ``links_left`` (sorted)."""
    done = np.zeros(n_links, dtype=np.bool_)
    out = np.empty(len(links_left), dtype=np.int64)
    k = 0
    for link in links_left:
        if done[link]:
            continue
        out[k] = link
        k += 1
        h = 2 * link
        while h >= 0 and not done[h >> 1]:
            done[h >> 1] = True
            h = succ[h]
    return out[:k].copy()


@_jit
def corner_at(curve, param, t0, t1, starts, ends):
    """Boundary.corner_at: the corner at each (curve, param), else -1."""
    out = np.empty(len(curve), dtype=np.int64)
    for i in range(len(curve)):
        c, t = curve[i], param[i]
        span = abs(t1[c] - t0[c])
        out[i] = -1
        if abs(t - t0[c]) <= 1e-9 * span:
            out[i] = starts[c]
        if abs(t - t1[c]) <= 1e-9 * span:
            out[i] = ends[c]
    return out


@_jit
def keep_inside(tris, nbrs, inside):
    """triangulate._keep: the triangles ``inside`` and their neighbours
    renumbered (-1 outside)."""
    m = len(inside)
    new_index = np.full(m, -1, dtype=np.int64)
    k = 0
    for t in range(m):
        if inside[t]:
            new_index[t] = k
            k += 1
    T = np.empty((k, 3), dtype=np.int64)
    N = np.empty((k, 3), dtype=np.int64)
    for t in range(m):
        i = new_index[t]
        if i < 0:
            continue
        for j in range(3):
            T[i, j] = tris[t, j]
            u = nbrs[t, j]
            N[i, j] = new_index[u] if u >= 0 else -1
    return T, N


@_jit
def plain_ends(ends, is_vertex, n_ends):
    """medial_chains.walk_chains' first and last end (2k + j) at every
    cluster that is not a vertex (n_ends and -1 where none)."""
    lo = np.full(len(is_vertex), n_ends, dtype=np.int64)
    hi = np.full(len(is_vertex), -1, dtype=np.int64)
    for e in range(len(ends)):
        c = ends[e]
        if not is_vertex[c]:
            lo[c] = min(lo[c], e)
            hi[c] = max(hi[c], e)
    return lo, hi


@_jit
def scatter_points(at, c, radius, angle, lf, lc, lp, rf, rc, rp, P, RAD, ANG, LF, LC, LP, RF, RC, RP):
    """medial_graph._make_edges' put of the inner points: row i of the
    first ten arrays goes to row at[i] of the last nine."""
    for i in range(len(at)):
        a = at[i]
        P[a, 0], P[a, 1], RAD[a], ANG[a] = c[i, 0], c[i, 1], radius[i], angle[i]
        LF[a, 0], LF[a, 1], LC[a], LP[a] = lf[i, 0], lf[i, 1], lc[i], lp[i]
        RF[a, 0], RF[a, 1], RC[a], RP[a] = rf[i, 0], rf[i, 1], rc[i], rp[i]


@_jit
def _search_right(keys, key, start):
    """np.searchsorted(keys, key, side="right"), galloping from ``start``
    (queries along an edge are near each other)."""
    n = len(keys)
    lo, hi, step = start, start, 1
    if start < n and keys[start] <= key:  # answer above start
        while hi < n and keys[hi] <= key:
            lo, hi, step = hi + 1, hi + step, 2 * step
        hi = min(hi, n)
    else:  # answer at or below start
        lo = start
        while lo > 0 and keys[lo - 1] > key:
            hi, lo, step = lo - 1, max(lo - step, 0), 2 * step
        hi = min(hi, n)
    while lo < hi:  # the first index in [lo, hi) with keys[index] > key
        mid = (lo + hi) // 2
        if keys[mid] <= key:
            lo = mid + 1
        else:
            hi = mid
    return lo


@_jit
def locate(curve, param, keys, first, last, inv_span, t0, sample_param, arclength, kind, G):
    """boundary_queries.locate on lines and arcs: the sample at or before
    each point on its curve, and its arclength, (k,) each."""
    k = len(curve)
    idx = np.empty(k, dtype=np.int64)
    s = np.empty(k)
    prev = 0
    for q in range(k):
        c, t = curve[q], param[q]
        lo, hi = first[c], last[c]
        i = _search_right(keys, (t - t0[c]) * inv_span[c] + 2.0 * c, prev) - 1
        prev = max(i, 0)
        i = min(max(i, lo), hi)
        for _ in range(64):
            if i < hi and sample_param[i + 1] <= t:
                i += 1
            elif i > lo and sample_param[i] > t:
                i -= 1
            else:
                break
        idx[q] = i
        if kind[c] == LINE:
            s[q] = arclength[i] + (t - sample_param[i]) * G[c, 9]
        else:
            s[q] = arclength[i] + (t - sample_param[i]) * G[c, 7] * abs(G[c, 6])
    return idx, s
