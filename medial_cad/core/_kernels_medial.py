"""Numba kernels of stage 2's graph steps (see :mod:`.jit`). Imported only
through :func:`.jit.kernels`."""

from __future__ import annotations

import numba
import numpy as np

__all__ = ["next_rows", "monotone_bad", "orient_segments", "inside_triangles", "follow", "lowest_links",
           "corner_at"]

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
