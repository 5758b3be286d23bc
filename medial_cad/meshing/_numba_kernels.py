"""The numba kernels :mod:`._kernels` loads (imported only when numba is
there and wanted): each does the same floating-point operations in the same
order as the numpy code in :mod:`.smoothing` it stands in for."""

import math

import numba
import numpy as np

@numba.njit(cache=True, inline="always")
def _sine(ax, ay, bx, by):
    return (ax * by - ay * bx) / math.sqrt((ax * ax + ay * ay) * (bx * bx + by * by) + 1e-300)

@numba.njit(cache=True)
def _quality(points, nbr, mask, v, xx, xy):
    out = math.inf
    for w in range(nbr.shape[1]):
        if not mask[v, w]:
            continue
        p, o, n = nbr[v, w, 0], nbr[v, w, 1], nbr[v, w, 2]
        px, py = points[p, 0], points[p, 1]
        ox, oy = points[o, 0], points[o, 1]
        nx, ny = points[n, 0], points[n, 1]
        q = min(min(_sine(nx - xx, ny - xy, px - xx, py - xy), _sine(ox - nx, oy - ny, xx - nx, xy - ny)),
                _sine(xx - px, xy - py, ox - px, oy - py))
        if q < out:
            out = q
    return out

@numba.njit(cache=True)
def _polish_sweeps(points, nbr, mask, order, starts, step, smallest, level, dirs, sweeps, current, stale):
    qual = dirs[:, 0].copy()
    for _ in range(sweeps):
        moved = False
        for c in range(len(starts) - 1):
            for i in range(starts[c], starts[c + 1]):
                v = order[i]
                if not step[v] > smallest[v]:
                    continue
                if stale[v]:
                    current[v] = _quality(points, nbr, mask, v, points[v, 0], points[v, 1])
                    stale[v] = False
                now = current[v]
                if not now < level:
                    continue
                moved = True
                x0, y0, s = points[v, 0], points[v, 1], step[v]
                for d in range(len(dirs)):
                    qual[d] = _quality(points, nbr, mask, v, x0 + s * dirs[d, 0], y0 + s * dirs[d, 1])
                best, top = 0, qual[0]
                for d in range(1, len(dirs)):
                    if qual[d] > top:
                        best, top = d, qual[d]
                if top > min(now, level) + 1e-9 and top > now:
                    points[v, 0] = x0 + s * dirs[best, 0]
                    points[v, 1] = y0 + s * dirs[best, 1]
                    for w in range(nbr.shape[1]):
                        for k in range(3):
                            stale[nbr[v, w, k]] = True
                    stale[v] = False
                    current[v] = top
                    step[v] = s * 1.5
                else:
                    step[v] = s * 0.5
        if not moved:
            break


@numba.njit(cache=True)
def _corner_energy(p, v, nx, pv, slot_v, slot_nx, slot_pv, n, delta2, target, weight, kappa, short):
    """The gradient of :class:`~.smoothing._Energy` (filling ``kappa``
    and ``short`` for the value): its array expressions element by
    element, the gradient summed in np.bincount's order."""
    m = len(v)
    gx = np.zeros(n)
    gy = np.zeros(n)
    gax = np.empty(m)
    gay = np.empty(m)
    gbx = np.empty(m)
    gby = np.empty(m)
    for i in range(m):
        a, b, o = nx[i], pv[i], v[i]
        ax, ay = p[a, 0] - p[o, 0], p[a, 1] - p[o, 1]
        bx, by = p[b, 0] - p[o, 0], p[b, 1] - p[o, 1]
        c = ax * by - ay * bx
        root = math.sqrt(c * c + delta2)
        creg = 0.5 * (c + root)
        dcreg = 0.5 * (1.0 + c / root)
        aa, bb = ax * ax + ay * ay, bx * bx + by * by
        k = (aa + bb) / (2.0 * creg)
        lab = math.sqrt(aa * bb)
        if not lab > 0:
            lab = 1e-300
        sine = c / lab
        sh = target - sine
        if not sh > 0.0:
            sh = 0.0
        kappa[i] = k
        short[i] = sh
        w = 2.0 * k / creg
        gs = (-2.0 * weight) * sh
        fc = -w * k * dcreg + gs / lab
        fa = w - gs * sine / (aa if aa > 0 else 1e-300)
        fb = w - gs * sine / (bb if bb > 0 else 1e-300)
        gax[i], gay[i] = fa * ax + fc * by, fa * ay - fc * bx
        gbx[i], gby[i] = fb * bx - fc * ay, fb * by + fc * ax
    for i in range(m):
        gx[slot_nx[i]] += gax[i]
        gy[slot_nx[i]] += gay[i]
    for i in range(m):
        gx[slot_pv[i]] += gbx[i]
        gy[slot_pv[i]] += gby[i]
    for i in range(m):
        gx[slot_v[i]] += -(gax[i] + gbx[i])
        gy[slot_v[i]] += -(gay[i] + gby[i])
    out = np.empty(2 * (n - 1))
    for i in range(n - 1):
        out[2 * i] = gx[i]
        out[2 * i + 1] = gy[i]
    return out

@numba.njit(cache=True)
def _laplace_sweeps(out, rows, indptr, indices, degree, sweeps, rate):
    """Jacobi sweeps out[rows] += rate (mean of the neighbours − out[rows]),
    the neighbours summed in the CSR order scipy's product uses."""
    new = np.empty((len(rows), 2))
    for _ in range(sweeps):
        for r in range(len(rows)):
            sx, sy = 0.0, 0.0
            for j in range(indptr[r], indptr[r + 1]):
                sx += out[indices[j], 0]
                sy += out[indices[j], 1]
            i = rows[r]
            new[r, 0] = out[i, 0] + rate * (sx / degree[r] - out[i, 0])
            new[r, 1] = out[i, 1] + rate * (sy / degree[r] - out[i, 1])
        for r in range(len(rows)):
            out[rows[r], 0] = new[r, 0]
            out[rows[r], 1] = new[r, 1]

@numba.njit(cache=True)
def _greedy_colours(nbr, mask, nodes, colour):
    """:func:`~.smoothing._colours`' greedy colouring: each node in turn
    takes the smallest colour no node sharing a quad with it has."""
    taken = np.zeros(4 * nbr.shape[1] + 2, dtype=np.bool_)
    for v in nodes:
        taken[:] = False
        for w in range(nbr.shape[1]):
            if mask[v, w]:
                for k in range(3):
                    c = colour[nbr[v, w, k]]
                    if 0 <= c < len(taken):
                        taken[c] = True
        c = 0
        while taken[c]:
            c += 1
        colour[v] = c
