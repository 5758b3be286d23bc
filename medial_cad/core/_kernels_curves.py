"""Numba kernels: closest points on lines and arcs, one point at a time
(see :mod:`.jit`). Imported only through :func:`.jit.kernels`.

The curves come as :attr:`.curve_table.CurveTable.packed`: ``kind`` (E,)
and ``G`` (E, 12) with columns ax, ay, bx, by, dd, start, sweep, radius,
full, scale, cos(start), sin(start), as in :class:`~.curve_table.CurveTable`. Every function mirrors a
numpy one named in its docstring, operation for operation; where that one
takes a path these do not (a curve end, a kinked join, a curve that is
neither line nor arc), they report the query as *slow* and the caller
answers it with the numpy code.
"""

from __future__ import annotations

import math

import numba
import numpy as np

__all__ = ["signed_distances", "project_hints", "nearer_across_convex", "newton_pass", "newton_apply",
           "project_pick", "project_points"]

LINE, ARC = 0, 1
TWO_PI = 2 * math.pi
_jit = numba.njit(cache=True, nogil=True, error_model="numpy")
_inline = numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")


@_inline
def _signed_one(x, y, k, ax, ay, bx, by, dd, st, sw, rad, full, c0, s0):
    """medial_refine.distances(signed=True) inside a line or an arc (not
    at a kinked join): (fast, vx, vy, side). Curves come as scalars (the
    columns of G): array arguments cost reference counting on every call."""
    if k == ARC and full != 0.0:
        # a full circle: the point is inside unless on its centre or on the
        # start ray, where its angle must be compared exactly (atan2)
        rx, ry = x - ax, y - ay
        norm = math.sqrt(rx * rx + ry * ry)
        if norm > 0.0 and (c0 * rx + s0 * ry <= 0.0 or abs(c0 * ry - s0 * rx) > 1e-6 * norm):
            scale = rad / norm - 1.0
            side = -1.0 if scale * sw < 0.0 else 1.0
            return True, scale * rx, scale * ry, side
    if k == LINE:
        t = ((x - ax) * bx + (y - ay) * by) / dd
        if not (t > 0.0 and t < 1.0):
            return False, 0.0, 0.0, 1.0
        vx = (ax + t * bx) - x
        vy = (ay + t * by) - y
        side = -1.0 if bx * vy - by * vx > 0.0 else 1.0
        return True, vx, vy, side
    if k == ARC:
        rx, ry = x - ax, y - ay
        off = ((math.atan2(ry, rx) - st) * math.copysign(1.0, sw)) % TWO_PI  # as np.mod
        norm = math.sqrt(rx * rx + ry * ry)
        if not (off > 0.0 and off < abs(sw) and norm > 0.0):
            return False, 0.0, 0.0, 1.0
        scale = rad / norm - 1.0
        side = -1.0 if scale * sw < 0.0 else 1.0
        return True, scale * rx, scale * ry, side
    return False, 0.0, 0.0, 1.0


@_inline
def _closest_t(x, y, k, ax, ay, bx, by, dd, st, sw, full, hint):
    """CurveTable.closest for one point on a line or an arc (t, ok)."""
    if k == LINE:
        t = ((x - ax) * bx + (y - ay) * by) / dd
        return min(max(t, 0.0), 1.0), True
    if k == ARC:
        angle = math.atan2(y - ay, x - ax)
        off = ((angle - st) * math.copysign(1.0, sw)) % TWO_PI
        span = abs(sw)
        t = off / span
        if off > span:
            # as CurveTable.closest: the nearer end, or the hint's side where
            # the point's antipode lies on the arc
            anti = (off + math.pi) % TWO_PI
            if anti <= span:
                t = 0.0 if hint * span < anti else 1.0
            else:
                t = 1.0 if off - span < TWO_PI - off else 0.0
        if full != 0.0:
            tf = t + 1.0 if (abs(t - hint) > 0.5 and t < 0.5) else t
            tf = tf - 1.0 if (abs(tf - hint) > 0.5 and tf > 0.5) else tf
            t = min(max(tf, 0.0), 1.0)
        return t, True
    return 0.0, False


@_inline
def _evaluate(k, t, ax, ay, bx, by, st, sw, rad):
    """CurveTable.evaluate for one parameter on a line or an arc."""
    if k == LINE:
        return ax + t * bx, ay + t * by
    a = st + sw * t
    return ax + rad * math.cos(a), ay + rad * math.sin(a)


@_jit
def signed_distances(cx, cy, rows, H, sample_curve, kind, G, kink):
    """medial_refine.distances(signed=True) of the points ``c[rows]`` from
    each of their hint samples ``H[rows]`` (-1: none): distance, unit
    direction, side and whether the numpy code must answer (slow), each
    (len(rows), H.shape[1])."""
    m, w = len(rows), H.shape[1]
    D = np.zeros((m, w))
    UX = np.zeros((m, w))
    UY = np.zeros((m, w))
    S = np.ones((m, w))
    slow = np.zeros((m, w), dtype=np.bool_)
    for i in range(m):
        r = rows[i]
        x, y = cx[r], cy[r]
        for j in range(w):
            s = H[r, j]
            if s < 0:
                continue
            cv = sample_curve[s]
            fast, vx, vy, side = _signed_one(x, y, kind[cv], G[cv, 0], G[cv, 1], G[cv, 2], G[cv, 3], G[cv, 4],
                                             G[cv, 5], G[cv, 6], G[cv, 7], G[cv, 8], G[cv, 10], G[cv, 11])
            if kink[cv] or not fast:
                slow[i, j] = True
                continue
            dist = math.sqrt(vx * vx + vy * vy)
            d = max(dist, 1e-300)
            D[i, j] = dist
            UX[i, j] = vx / d
            UY[i, j] = vy / d
            S[i, j] = side
    return D, UX, UY, S, slow


@_jit
def project_hints(cx, cy, H, sample_curve, sample_param, kind, G, kink):
    """medial_refine.project of every point ``c`` from each of its hint
    samples ``H`` (-1: none) where the closest point is inside a line or an
    arc away from a kinked join: foot (x, y), parameter, distance, unit
    direction and slow, each (k, H.shape[1]) (the curve is the hint's)."""
    m, w = H.shape
    FX = np.zeros((m, w))
    FY = np.zeros((m, w))
    T = np.zeros((m, w))
    D = np.zeros((m, w))
    UX = np.zeros((m, w))
    UY = np.zeros((m, w))
    slow = np.zeros((m, w), dtype=np.bool_)
    for i in range(m):
        x, y = cx[i], cy[i]
        for j in range(w):
            s = H[i, j]
            if s < 0:
                continue
            cv = sample_curve[s]
            k, ax, ay, bx, by = kind[cv], G[cv, 0], G[cv, 1], G[cv, 2], G[cv, 3]
            st, sw, rad = G[cv, 5], G[cv, 6], G[cv, 7]
            t, ok = _closest_t(x, y, k, ax, ay, bx, by, G[cv, 4], st, sw, G[cv, 8], sample_param[s])
            if kink[cv] or not ok or not (t > 0.0 and t < 1.0):
                slow[i, j] = True
                continue
            fx, fy = _evaluate(k, t, ax, ay, bx, by, st, sw, rad)
            vx, vy = fx - x, fy - y
            dist = math.sqrt(vx * vx + vy * vy)
            d = max(dist, 1e-300)
            FX[i, j], FY[i, j], T[i, j], D[i, j] = fx, fy, t, dist
            UX[i, j] = vx / d
            UY[i, j] = vy / d
    return FX, FY, T, D, UX, UY, slow


@_jit
def nearer_across_convex(px, py, curve, dist, tol, starts, ends, prev_c, next_c, convex,
                         first, last, kind, G):
    """medial_refine.nearer_across_convex on lines and arcs only: (near,
    sample) (k,) each."""
    n = len(curve)
    near = np.zeros(n, dtype=np.bool_)
    sample = np.full(n, -1, dtype=np.int64)
    for side in range(2):
        for i in range(n):
            c = curve[i]
            ci = starts[c] if side == 0 else ends[c]
            if ci < 0 or not convex[ci]:
                continue
            cand = prev_c[c] if side == 0 else next_c[c]
            hint = 1.0 if side == 0 else 0.0  # t1, t0 of a line or an arc
            k, ax, ay, bx, by = kind[cand], G[cand, 0], G[cand, 1], G[cand, 2], G[cand, 3]
            st, sw, rad = G[cand, 5], G[cand, 6], G[cand, 7]
            t, _ = _closest_t(px[i], py[i], k, ax, ay, bx, by, G[cand, 4], st, sw, G[cand, 8], hint)
            qx, qy = _evaluate(k, t, ax, ay, bx, by, st, sw, rad)
            d = math.sqrt((qx - px[i]) * (qx - px[i]) + (qy - py[i]) * (qy - py[i]))
            if d < dist[i] - tol:
                near[i] = True
                sample[i] = last[cand] if side == 0 else first[cand]
    return near, sample


@_inline
def _step(dl, uxl, uyl, sl, dr, uxr, uyr, sr):
    """refine_edges' Newton step from the signed distances and unit
    directions of the left and right touching points (scalars only: array
    arguments cost reference counting on every call)."""
    dx = sl * uxl - sr * uxr
    dy = sl * uyl - sr * uyr
    nn = dx * dx + dy * dy
    if nn > 1e-12:
        f = (sl * dl - sr * dr) / nn
        return f * dx, f * dy
    return 0.0, 0.0


@_jit
def _apply(cx, cy, r, D, UX, UY, S, H, tol):
    """Move point r by the step from the nearer of each side's two hints; 1
    if by more than ``tol``."""
    jl = 2 if (H[r, 2] >= 0 and D[2] < D[0]) else 0
    jr = 3 if (H[r, 3] >= 0 and D[3] < D[1]) else 1
    sx, sy = _step(D[jl], UX[jl], UY[jl], S[jl], D[jr], UX[jr], UY[jr], S[jr])
    cx[r] = cx[r] + sx
    cy[r] = cy[r] + sy
    return 0 if math.sqrt(sx * sx + sy * sy) <= tol else 1


@_jit
def newton_pass(cx, cy, rows, H, sample_curve, kind, G, kink, tol):
    """One step of refine_edges for the points ``c[rows]`` whose hints
    (H: left, right, second left, second right; -1 none) all answer fast.
    (len(rows),) state: 1 moved by more than ``tol``, 0 not, -1 not moved
    (slow: the numpy distances must answer, then :func:`newton_apply`)."""
    m = len(rows)
    state = np.empty(m, dtype=np.int64)
    D, UX, UY, S = np.zeros(4), np.zeros(4), np.zeros(4), np.ones(4)
    for i in range(m):
        r = rows[i]
        x, y = cx[r], cy[r]
        ok = True
        for j in range(4):
            s = H[r, j]
            if s < 0:
                continue
            cv = sample_curve[s]
            if j >= 2 and sample_curve[H[r, j - 2]] == cv:  # the distance does not depend on the hint
                D[j], UX[j], UY[j], S[j] = D[j - 2], UX[j - 2], UY[j - 2], S[j - 2]
                continue
            fast, vx, vy, side = _signed_one(x, y, kind[cv], G[cv, 0], G[cv, 1], G[cv, 2], G[cv, 3], G[cv, 4],
                                             G[cv, 5], G[cv, 6], G[cv, 7], G[cv, 8], G[cv, 10], G[cv, 11])
            if kink[cv] or not fast:
                ok = False
                break
            dist = math.sqrt(vx * vx + vy * vy)
            d = max(dist, 1e-300)
            D[j], UX[j], UY[j], S[j] = dist, vx / d, vy / d, side
        if not ok:
            state[i] = -1
            continue
        jl = 2 if (H[r, 2] >= 0 and D[2] < D[0]) else 0
        jr = 3 if (H[r, 3] >= 0 and D[3] < D[1]) else 1
        sx, sy = _step(D[jl], UX[jl], UY[jl], S[jl], D[jr], UX[jr], UY[jr], S[jr])
        cx[r] = x + sx
        cy[r] = y + sy
        state[i] = 0 if math.sqrt(sx * sx + sy * sy) <= tol else 1
    return state


@_jit
def newton_apply(cx, cy, rows, D, UX, UY, S, H, tol):
    """:func:`newton_pass`'s step from given signed distances (len(rows), 4)."""
    m = len(rows)
    state = np.empty(m, dtype=np.int64)
    for i in range(m):
        state[i] = _apply(cx, cy, rows[i], D[i], UX[i], UY[i], S[i], H, tol)
    return state


@_jit
def project_pick(cx, cy, H, sample_curve, sample_param, kind, G, kink):
    """refine_edges' last projection where every hint answers fast: for
    each side (0 left, 1 right) the foot (2, k, 2), curve, param, distance
    (2, k) and unit direction (2, k, 2) from the nearer of its two hints,
    and slow (k,) where the numpy project must answer instead."""
    m = H.shape[0]
    F = np.zeros((2, m, 2))
    C = np.zeros((2, m), dtype=np.int64)
    P = np.zeros((2, m))
    DD = np.zeros((2, m))
    U = np.zeros((2, m, 2))
    slow = np.zeros(m, dtype=np.bool_)
    FX, FY, T, D, UX, UY = np.zeros(4), np.zeros(4), np.zeros(4), np.zeros(4), np.zeros(4), np.zeros(4)
    for i in range(m):
        x, y = cx[i], cy[i]
        for j in range(4):
            s = H[i, j]
            if s < 0:
                continue
            cv = sample_curve[s]
            if j >= 2 and sample_curve[H[i, j - 2]] == cv:
                # the same curve as the first hint: the same closest point,
                # but on a full circle the hint picks t = 0 or 1 (an end)
                t = T[j - 2]
                if kind[cv] == ARC and G[cv, 8] != 0.0:
                    h = sample_param[s]
                    tf = t + 1.0 if (abs(t - h) > 0.5 and t < 0.5) else t
                    tf = tf - 1.0 if (abs(tf - h) > 0.5 and tf > 0.5) else tf
                    if tf != t:
                        slow[i] = True
                        break
                FX[j], FY[j], T[j], D[j], UX[j], UY[j] = FX[j - 2], FY[j - 2], t, D[j - 2], UX[j - 2], UY[j - 2]
                continue
            k, ax, ay, bx, by = kind[cv], G[cv, 0], G[cv, 1], G[cv, 2], G[cv, 3]
            st, sw, rad = G[cv, 5], G[cv, 6], G[cv, 7]
            t, ok = _closest_t(x, y, k, ax, ay, bx, by, G[cv, 4], st, sw, G[cv, 8], sample_param[s])
            if kink[cv] or not ok or not (t > 0.0 and t < 1.0):
                slow[i] = True
                break
            fx, fy = _evaluate(k, t, ax, ay, bx, by, st, sw, rad)
            vx, vy = fx - x, fy - y
            dist = math.sqrt(vx * vx + vy * vy)
            d = max(dist, 1e-300)
            FX[j], FY[j], T[j], D[j], UX[j], UY[j] = fx, fy, t, dist, vx / d, vy / d
        if slow[i]:
            continue
        for side in range(2):
            j = side + 2 if (H[i, side + 2] >= 0 and D[side + 2] < D[side]) else side
            F[side, i, 0], F[side, i, 1] = FX[j], FY[j]
            C[side, i], P[side, i], DD[side, i] = sample_curve[H[i, j]], T[j], D[j]
            U[side, i, 0], U[side, i, 1] = UX[j], UY[j]
    return F, C, P, DD, U, slow


@_jit
def _dist_to(x, y, c, t, kind, G):
    k, ax, ay, bx, by = kind[c], G[c, 0], G[c, 1], G[c, 2], G[c, 3]
    fx, fy = _evaluate(k, t, ax, ay, bx, by, G[c, 5], G[c, 6], G[c, 7])
    return math.sqrt((fx - x) * (fx - x) + (fy - y) * (fy - y))


@_jit
def _closest_on(x, y, c, hint, kind, G):
    t, _ = _closest_t(x, y, kind[c], G[c, 0], G[c, 1], G[c, 2], G[c, 3], G[c, 4], G[c, 5], G[c, 6], G[c, 8], hint)
    return t


@_jit
def project_points(px, py, curve0, param0, diag, kind, G, prev_c, next_c, smooth, kinked):
    """medial_refine.project (Boundary.closest_near with across_concave) on
    faces of lines and arcs only: foot (k, 2), curve, param, distance (k,)
    and unit direction (k, 2). ``smooth``: curve starts that are smooth or
    concave; ``kinked``: kinked smooth starts (see boundary_queries)."""
    n = len(px)
    F = np.empty((n, 2))
    C = np.empty(n, dtype=np.int64)
    P = np.empty(n)
    D = np.empty(n)
    U = np.empty((n, 2))
    tol = 1e-15 * diag
    for i in range(n):
        x, y = px[i], py[i]
        c = curve0[i]
        t = _closest_on(x, y, c, param0[i], kind, G)
        # the curve across a kinked join at either end, where nearer
        for side in range(2):
            if not (kinked[c] if side == 0 else kinked[next_c[c]]):
                continue
            cand = prev_c[c] if side == 0 else next_c[c]
            tn = _closest_on(x, y, cand, 1.0 if side == 0 else 0.0, kind, G)
            if _dist_to(x, y, cand, tn, kind, G) < _dist_to(x, y, c, t, kind, G) - tol:
                c, t = cand, tn
        # slide on across smooth (and concave) joins, up to three curves on
        for _ in range(3):
            at_end = t >= 1.0 and smooth[next_c[c]]
            if not (at_end or (t <= 0.0 and smooth[c])):
                break
            cand = next_c[c] if at_end else prev_c[c]
            tn = _closest_on(x, y, cand, 0.0 if at_end else 1.0, kind, G)
            if not _dist_to(x, y, cand, tn, kind, G) < _dist_to(x, y, c, t, kind, G) - tol:
                break
            c, t = cand, tn
        k, ax, ay, bx, by = kind[c], G[c, 0], G[c, 1], G[c, 2], G[c, 3]
        fx, fy = _evaluate(k, t, ax, ay, bx, by, G[c, 5], G[c, 6], G[c, 7])
        vx, vy = fx - x, fy - y
        dist = math.sqrt(vx * vx + vy * vy)
        d = max(dist, 1e-300)
        F[i, 0], F[i, 1], C[i], P[i], D[i] = fx, fy, c, t, dist
        U[i, 0], U[i, 1] = vx / d, vy / d
    return F, C, P, D, U
