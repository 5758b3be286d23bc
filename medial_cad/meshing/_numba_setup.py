"""The set-up of the smoothing compiled (numba; loaded by :mod:`._kernels`
with :mod:`._numba_kernels`): the same arrays as the numpy code in
:mod:`.smoothing` and :mod:`.relaxation` they stand in for. The incidence
table and the adjacency rows are integers, built by counting in one pass
instead of sorting; the polish's first steps and the energy's corner areas
are the same IEEE operations element by element."""

import numba
import numpy as np


@numba.njit(cache=True)
def _incidence(n, quads, around):
    """:func:`~.smoothing._incidence`: per node, the (prev, opposite, next)
    nodes of each incident quad in the order of the quads' rows (the stable
    sort's order of the flat corners), padded with the node itself, and the
    mask of the real slots."""
    counts = np.zeros(n, dtype=np.int64)
    for q in range(quads.shape[0]):
        for j in range(4):
            counts[quads[q, j]] += 1
    width = 0
    for v in range(n):
        width = max(width, counts[v])
    nbr = np.empty((n, width, 3), dtype=np.int64)
    for v in range(n):
        for s in range(width):
            for c in range(3):
                nbr[v, s, c] = v
    mask = np.zeros((n, width), dtype=np.bool_)
    fill = np.zeros(n, dtype=np.int64)
    for q in range(quads.shape[0]):
        for j in range(4):
            v = quads[q, j]
            s = fill[v]
            fill[v] = s + 1
            for c in range(3):
                nbr[v, s, c] = quads[q, around[j, c]]
            mask[v, s] = True
    return nbr, mask


@numba.njit(cache=True)
def _free_rows(n, quads, rows):
    """:func:`~.relaxation._free_rows`: each node's distinct neighbours along
    the quads' edges, ascending (the order of the sorted keys row · n +
    column, the canonical CSR order), gathered per node and sorted there by
    insertion (a node has a handful), for the rows ``rows`` (ascending)."""
    k = quads.shape[0]
    start = np.zeros(n + 1, dtype=np.int64)
    for q in range(k):
        for j in range(4):
            start[quads[q, j] + 1] += 2  # each corner's node: its next and its previous node
    for v in range(n):
        start[v + 1] += start[v]
    fill = start[:-1].copy()
    nbr = np.empty(8 * k, dtype=np.int64)
    for q in range(k):
        for j in range(4):
            a, b = quads[q, j], quads[q, (j + 1) % 4]
            nbr[fill[a]] = b
            fill[a] += 1
            nbr[fill[b]] = a
            fill[b] += 1
    indptr = np.zeros(len(rows) + 1, dtype=np.int64)
    degree = np.empty(len(rows))
    indices = np.empty(8 * k, dtype=np.int64)
    m = 0
    for i in range(len(rows)):
        lo, hi = start[rows[i]], start[rows[i] + 1]
        for x in range(lo + 1, hi):  # insertion sort of the node's neighbours
            value, y = nbr[x], x
            while y > lo and nbr[y - 1] > value:
                nbr[y] = nbr[y - 1]
                y -= 1
            nbr[y] = value
        count = 0
        for x in range(lo, hi):
            if x == lo or nbr[x] != nbr[x - 1]:
                indices[m] = nbr[x]
                m += 1
                count += 1
        indptr[i + 1] = indptr[i] + count
        degree[i] = float(max(count, 1))
    return indptr, indices[:m].copy(), degree


@numba.njit(cache=True)
def _first_steps(points, nbr, mask):
    """The polish's first step per node (:func:`~.smoothing.polish`): a
    quarter of its shortest edge to a next node of its quads, √(dx² + dy²)
    as numpy's row norms take it (inf for a node in no quad, nan where a
    length is nan, as numpy's minimum gives)."""
    out = np.empty(nbr.shape[0])
    for v in range(nbr.shape[0]):
        best = np.inf
        for w in range(nbr.shape[1]):
            if mask[v, w]:
                u = nbr[v, w, 2]
                dx, dy = points[u, 0] - points[v, 0], points[u, 1] - points[v, 1]
                d = np.sqrt(dx * dx + dy * dy)
                if d != d:
                    best = d
                    break
                if d < best:
                    best = d
        out[v] = 0.25 * best
    return out


@numba.njit(cache=True)
def _energy_corners(points, quads, free):
    """:class:`~.relaxation._Energy`'s corners: ``(v, nx, pv, free nodes,
    slots, areas)``, the corners (quad by quad, corner by corner) that a
    free node shapes, the free nodes ascending, each corner's slots of its
    next, previous and own node (the fixed nodes' slot the last), and
    |a × b| of each corner's sides, the same products and difference."""
    k = quads.shape[0]
    m = 0
    for q in range(k):
        for j in range(4):
            if free[quads[q, j]] or free[quads[q, (j + 1) % 4]] or free[quads[q, (j + 3) % 4]]:
                m += 1
    v, nx, pv = np.empty(m, dtype=np.int64), np.empty(m, dtype=np.int64), np.empty(m, dtype=np.int64)
    i = 0
    for q in range(k):
        for j in range(4):
            a, b, c = quads[q, j], quads[q, (j + 1) % 4], quads[q, (j + 3) % 4]
            if free[a] or free[b] or free[c]:
                v[i], nx[i], pv[i] = a, b, c
                i += 1
    count = 0
    for u in range(len(free)):
        if free[u]:
            count += 1
    rows = np.empty(count, dtype=np.int64)
    slot = np.full(len(free), count, dtype=np.int64)
    count = 0
    for u in range(len(free)):
        if free[u]:
            rows[count] = u
            slot[u] = count
            count += 1
    idx = np.empty(3 * m, dtype=np.int64)
    area = np.empty(m)
    for i in range(m):
        idx[i], idx[m + i], idx[2 * m + i] = slot[nx[i]], slot[pv[i]], slot[v[i]]
        ax, ay = points[nx[i], 0] - points[v[i], 0], points[nx[i], 1] - points[v[i], 1]
        bx, by = points[pv[i], 0] - points[v[i], 0], points[pv[i], 1] - points[v[i], 1]
        area[i] = abs(ax * by - ay * bx)
    return v, nx, pv, rows, idx, area
