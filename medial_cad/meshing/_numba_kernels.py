"""The numba kernels :mod:`._kernels` loads (imported only when numba is
there and wanted): each does the same floating-point operations in the same
order as the numpy code in :mod:`.smoothing` it stands in for."""

import math

import numba
import numpy as np

# error_model="numpy" on the polish kernels: their only divisions are by
# sqrt(… + 1e-300) > 0, so no division by zero can happen for the Python
# model to raise on, and without its check per division the sweeps run a
# fifth faster, the numbers the same

@numba.njit(cache=True, inline="always", error_model="numpy")
def _sine(ax, ay, bx, by):
    return (ax * by - ay * bx) / math.sqrt((ax * ax + ay * ay) * (bx * bx + by * by) + 1e-300)

@numba.njit(cache=True, error_model="numpy")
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

@numba.njit(cache=True, error_model="numpy")
def _qualities(points, nbr, mask, v, x0, y0, s, dx, dy, qual):
    """``qual[d] = _quality(points, nbr, mask, v, x0 + s · dx[d], y0 + s ·
    dy[d])`` for every direction d (``dx``, ``dy``: the directions'
    columns), the directions innermost: each d sees the same corners in the
    same order with the same running minimum (kept by a select, not a
    branch), so the same numbers, and the loop over the directions
    vectorises."""
    for d in range(len(dx)):
        qual[d] = math.inf
    for w in range(nbr.shape[1]):
        if not mask[v, w]:
            continue
        p, o, n = nbr[v, w, 0], nbr[v, w, 1], nbr[v, w, 2]
        px, py = points[p, 0], points[p, 1]
        ox, oy = points[o, 0], points[o, 1]
        nx, ny = points[n, 0], points[n, 1]
        for d in range(len(dx)):
            xx, xy = x0 + s * dx[d], y0 + s * dy[d]
            q = min(min(_sine(nx - xx, ny - xy, px - xx, py - xy), _sine(ox - nx, oy - ny, xx - nx, xy - ny)),
                    _sine(xx - px, xy - py, ox - px, oy - py))
            old = qual[d]
            qual[d] = q if q < old else old


@numba.njit(cache=True, error_model="numpy")
def _polish_sweeps(points, nbr, mask, order, starts, step, smallest, level, dirs, sweeps, current, stale):
    qual = dirs[:, 0].copy()
    dx, dy = dirs[:, 0].copy(), dirs[:, 1].copy()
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
                _qualities(points, nbr, mask, v, x0, y0, s, dx, dy, qual)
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


@numba.njit(cache=True, error_model="numpy")
def _corner_terms(sax, say, sbx, sby, delta2, target, weight, kappa, short, gax, gay, gbx, gby):
    """The arithmetic of :func:`_corner_energy` for each corner, on its two
    gathered sides a = (``sax``, ``say``) and b = (``sbx``, ``sby``): κ and
    the shortfall, and the gradient's a and b parts. One branch-free loop
    over contiguous arrays, which the compiler vectorises: the same IEEE
    operations element by element (no contraction, no reordering), so the
    same numbers. Returns whether a divisor (√(c² + δ²) or the regularised
    c) was zero, where the Python error model raised."""
    zero = False
    for i in range(len(sax)):
        ax, ay, bx, by = sax[i], say[i], sbx[i], sby[i]
        c = ax * by - ay * bx
        root = math.sqrt(c * c + delta2)
        creg = 0.5 * (c + root)
        zero |= (root == 0.0) | (creg == 0.0)
        dcreg = 0.5 * (1.0 + c / root)
        aa, bb = ax * ax + ay * ay, bx * bx + by * by
        k = (aa + bb) / (2.0 * creg)
        lab = math.sqrt(aa * bb)
        lab = lab if lab > 0 else 1e-300
        sine = c / lab
        sh = target - sine
        sh = sh if sh > 0.0 else 0.0
        kappa[i] = k
        short[i] = sh
        w = 2.0 * k / creg
        gs = (-2.0 * weight) * sh
        fc = -w * k * dcreg + gs / lab
        fa = w - gs * sine / (aa if aa > 0 else 1e-300)
        fb = w - gs * sine / (bb if bb > 0 else 1e-300)
        gax[i], gay[i] = fa * ax + fc * by, fa * ay - fc * bx
        gbx[i], gby[i] = fb * bx - fc * ay, fb * by + fc * ax
    return zero


@numba.njit(cache=True)
def _corner_energy(p, v, nx, pv, slot_v, slot_nx, slot_pv, n, delta2, target, weight, kappa, short):
    """The gradient of :class:`~.relaxation._Energy` (filling ``kappa``
    and ``short`` for the value): its array expressions element by
    element (:func:`_corner_terms`, on the corners' sides gathered first),
    the gradient summed in np.bincount's order."""
    m = len(v)
    sax, say, sbx, sby = np.empty(m), np.empty(m), np.empty(m), np.empty(m)
    for i in range(m):
        a, b, o = nx[i], pv[i], v[i]
        sax[i], say[i] = p[a, 0] - p[o, 0], p[a, 1] - p[o, 1]
        sbx[i], sby[i] = p[b, 0] - p[o, 0], p[b, 1] - p[o, 1]
    gax, gay, gbx, gby = np.empty(m), np.empty(m), np.empty(m), np.empty(m)
    if _corner_terms(sax, say, sbx, sby, delta2, target, weight, kappa, short, gax, gay, gbx, gby):
        raise ZeroDivisionError("division by zero")
    # each slot's x and y sums side by side (slot j at 2j, 2j + 1): every
    # component gets the same additions in the same order as in separate
    # arrays; the last slot (the fixed nodes') is dropped
    g = np.zeros(2 * n)
    for i in range(m):
        j = 2 * slot_nx[i]
        g[j] += gax[i]
        g[j + 1] += gay[i]
    for i in range(m):
        j = 2 * slot_pv[i]
        g[j] += gbx[i]
        g[j + 1] += gby[i]
    for i in range(m):
        j = 2 * slot_v[i]
        g[j] += -(gax[i] + gbx[i])
        g[j + 1] += -(gay[i] + gby[i])
    return g[:2 * (n - 1)]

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


@numba.njit(cache=True)
def _energy_at(x, p, free, v, nx, pv, slots, n, delta2, target, weight, kappa, short):
    """:class:`~.relaxation._Energy` at the flat free coordinates ``x``:
    (value, gradient), as ``_Energy.__call__`` with the kernel above. ``p``
    is a working copy of the base points: its free rows are overwritten
    with ``x``, its fixed ones never change (``_Energy.points``)."""
    for i in range(len(free)):
        p[free[i], 0] = x[2 * i]
        p[free[i], 1] = x[2 * i + 1]
    grad = _corner_energy(p, v, nx, pv, slots[0], slots[1], slots[2], n, delta2, target, weight, kappa, short)
    return np.dot(kappa, kappa) + weight * np.dot(short, short), grad


@numba.njit(cache=True)
def _lbfgs_energy(x, base, free, v, nx, pv, slots, n, delta2, target, weight, iterations, first_step,
                  memory, tol):
    """:func:`~.relaxation._lbfgs` on :class:`~.relaxation._Energy`, step for
    step: the history a ring of the newest ``memory`` pairs, every dot
    product np.dot's (the BLAS numpy's own np.dot calls, checked by
    :func:`dot_agrees` before this kernel is used)."""
    m = len(v)
    kappa, short = np.empty(m), np.empty(m)
    work = base.copy()  # the points _energy_at evaluates, fixed rows from base
    f, g = _energy_at(x, work, free, v, nx, pv, slots, n, delta2, target, weight, kappa, short)
    top = 0.0
    for i in range(len(g)):
        top = max(top, abs(g[i]))
    if top * first_step <= 1e-12 * abs(f):
        return x  # already at a minimum
    k = len(x)
    s_hist = np.empty((memory + 1, k))
    y_hist = np.empty((memory + 1, k))
    ys_hist = np.empty(memory + 1)
    alphas = np.empty(memory + 1)
    count, first = 0, 0  # pairs held; the ring slot of the oldest
    slots_n = memory + 1
    scaling = 1.0
    # the vector updates as loops in place: per element the same product
    # and the same sum or difference as the array expressions (which
    # allocated a temporary each), so the same numbers
    for _ in range(iterations):
        d = -g
        for j in range(count - 1, -1, -1):  # newest to oldest
            r = (first + j) % slots_n
            a = np.dot(s_hist[r], d) / ys_hist[r]
            alphas[j] = a
            yr = y_hist[r]
            for i in range(k):  # d -= a * y
                d[i] = d[i] - a * yr[i]
        if count:
            d *= scaling
        for j in range(count):  # oldest to newest, with the alphas reversed
            r = (first + j) % slots_n
            beta = alphas[j] - np.dot(y_hist[r], d) / ys_hist[r]
            sr = s_hist[r]
            for i in range(k):  # d += s * beta
                d[i] = d[i] + sr[i] * beta
        slope = np.dot(g, d)
        if slope >= 0:
            count, first = 0, 0
            d = -g
            slope = -np.dot(g, g)
            if slope == 0:
                break
        if count:
            t = 1.0
        else:
            t = first_step / max(np.abs(g).max(), 1e-300)
        while True:
            xn = x + t * d
            fn, gn = _energy_at(xn, work, free, v, nx, pv, slots, n, delta2, target, weight, kappa, short)
            if fn <= f + 1e-4 * t * slope or t < 1e-12:
                break
            t *= 0.3
        if fn > f:
            break
        s = xn - x
        y = gn - g
        sy, yy = np.dot(s, y), np.dot(y, y)
        if sy > 1e-12 * yy:
            r = (first + count) % slots_n
            s_hist[r] = s
            y_hist[r] = y
            ys_hist[r] = np.dot(y, s)
            scaling = sy / yy
            count += 1
            if count > memory:
                first = (first + 1) % slots_n
                count -= 1
        done = f - fn <= tol * abs(f)
        x, f, g = xn, fn, gn
        if done:
            break
    return x


#: the longest flat coordinate vector the compiled L-BFGS takes (BLAS sums
#: longer dot products on several threads, where the two libraries' thread
#: counts might differ)
LBFGS_MAX = 4096


@numba.njit(cache=True)
def _dot(a, b):
    return np.dot(a, b)


def dot_agrees() -> bool:
    """Whether numba's np.dot (scipy's BLAS) gives numpy's np.dot bit for bit
    here, on vectors of the lengths where BLAS kernels change their blocking
    up to :data:`LBFGS_MAX` (longer vectors may be summed by threads)."""
    rng = np.random.default_rng(12345)
    for n in (1, 2, 3, 5, 7, 8, 15, 16, 17, 31, 32, 33, 63, 64, 65, 127, 128, 129, 255, 256, 257, 1000, 1023,
              1024, 1025, 2047, 2048, 2049, LBFGS_MAX - 1, LBFGS_MAX):
        a, b = rng.normal(size=n), rng.normal(size=n)
        if _dot(a, b) != np.dot(a, b) or _dot(-a, a) != np.dot(-a, a):
            return False
    return True


@numba.njit(cache=True, inline="always", error_model="numpy")
def _arc_fraction(p):
    # tfi._arc_fraction: 0, then the running sum of |p_k+1 − p_k| (np.cumsum
    # adds in order), over its last value; evenly spaced for a point side
    n = p.shape[0]
    s = np.zeros(n)
    acc = 0.0
    for k in range(1, n):
        dx, dy = p[k, 0] - p[k - 1, 0], p[k, 1] - p[k - 1, 1]
        acc = acc + math.sqrt(dx * dx + dy * dy)  # 0.0 + the first: the first
        s[k] = acc
    total = s[n - 1]
    if total > 0:
        for k in range(n):
            s[k] = s[k] / total
        return s
    # np.linspace(0.0, 1.0, n): k · (1 / (n − 1)), the last one 1
    if n > 1:
        step = 1.0 / (n - 1)
        for k in range(n):
            s[k] = k * step + 0.0
        s[n - 1] = 1.0
    return s


@numba.njit(cache=True, error_model="numpy")
def _transfinite(bottom, right, top, left):
    """tfi.transfinite's grid, element by element in the same order."""
    ni, nj = bottom.shape[0] - 1, left.shape[0] - 1
    xb, xt = _arc_fraction(bottom), _arc_fraction(top)
    yl, yr = _arc_fraction(left), _arc_fraction(right)
    grid = np.empty((ni + 1, nj + 1, 2))
    for i in range(ni + 1):
        for j in range(nj + 1):
            den = 1.0 - (xt[i] - xb[i]) * (yr[j] - yl[j])
            xi = (xb[i] + yl[j] * (xt[i] - xb[i])) / den
            eta = (yl[j] + xb[i] * (yr[j] - yl[j])) / den
            for c in range(2):
                grid[i, j, c] = ((1 - eta) * bottom[i, c] + eta * top[i, c]
                                 + (1 - xi) * left[j, c] + xi * right[j, c]
                                 - ((1 - xi) * (1 - eta) * bottom[0, c] + xi * (1 - eta) * bottom[ni, c]
                                    + (1 - xi) * eta * top[0, c] + xi * eta * top[ni, c]))
    for i in range(ni + 1):
        for c in range(2):
            grid[i, 0, c] = bottom[i, c]
            grid[i, nj, c] = top[i, c]
    for j in range(nj + 1):
        for c in range(2):
            grid[0, j, c] = left[j, c]
            grid[ni, j, c] = right[j, c]
    return grid


@numba.njit(cache=True, error_model="numpy")
def _transfinite_into(buf, sides, bounds, inner):
    """:func:`_transfinite` of every sub-block k, its interior written into
    ``buf`` (n, 2) row-major from row ``inner[k]`` on: its bottom, right,
    top and left node ids are ``sides[bounds[4k]:bounds[4k + 1]]`` and the
    next three runs, read from ``buf``. A sub-block reads only side nodes,
    never another one's interior, so one after the other in this order is
    the numbers one call each gives."""
    for k in range(len(inner)):
        at = bounds[4 * k]
        bottom = buf[sides[at:bounds[4 * k + 1]]]
        right = buf[sides[bounds[4 * k + 1]:bounds[4 * k + 2]]]
        top = buf[sides[bounds[4 * k + 2]:bounds[4 * k + 3]]]
        left = buf[sides[bounds[4 * k + 3]:bounds[4 * k + 4]]]
        grid = _transfinite(bottom, right, top, left)
        row = inner[k]
        for i in range(1, grid.shape[0] - 1):
            for j in range(1, grid.shape[1] - 1):
                buf[row, 0] = grid[i, j, 0]
                buf[row, 1] = grid[i, j, 1]
                row += 1


@numba.njit(cache=True, error_model="numpy")
def _corner_jacobians(points, quads):
    """smoothing.corner_jacobians, corner by corner in the same order."""
    out = np.empty((quads.shape[0], 4))
    for q in range(quads.shape[0]):
        for c in range(4):
            v, n, p = quads[q, c], quads[q, (c + 1) % 4], quads[q, (c + 3) % 4]
            nx, ny = points[n, 0] - points[v, 0], points[n, 1] - points[v, 1]
            px, py = points[p, 0] - points[v, 0], points[p, 1] - points[v, 1]
            cross = nx * py - ny * px
            norm = math.sqrt(nx * nx + ny * ny) * math.sqrt(px * px + py * py)
            out[q, c] = cross / norm if norm > 0 else -1.0
    return out
