"""Numba kernels: closest points on a NURBS curve (see :mod:`.jit`).
Imported by :meth:`.nurbs.Nurbs.closest` only when :func:`.jit.kernels`
says the kernels are in use.

The curve comes as :func:`.nurbs._span_form` gives it: the breakpoints
inside the parameter range, each span's expansion point, and the
coefficients of its polynomial pieces. Every function mirrors the numpy
code of :class:`~.nurbs.Nurbs` operation for operation (Horner's rule
term by term, the same quotient for rational curves, the same Newton step,
clamp and stopping test), so the results are the same bit for bit.
"""

from __future__ import annotations

import math

import numba
import numpy as np

__all__ = ["closest", "horner", "speeds", "closest_near", "signed_distances", "nearer_across_convex",
           "sample_at_or_before"]

_jit = numba.njit(cache=True, nogil=True, error_model="numpy")
_inline = numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")


@_inline
def _span(inner, t):
    """np.searchsorted(inner, t, side="right") for one t (not NaN)."""
    lo, hi = 0, len(inner)
    while lo < hi:
        mid = (lo + hi) >> 1
        if inner[mid] <= t:
            lo = mid + 1
        else:
            hi = mid
    return lo


@_inline
def _clamp(t, lo, hi):
    """geometry._clamp (np.minimum(np.maximum(t, lo), hi); NaN kept)."""
    if t < lo:
        t = lo
    if t > hi:
        t = hi
    return t


@_inline
def _horner(coef, i, col, u):
    n = coef.shape[1]
    r = coef[i, n - 1, col]
    for j in range(n - 2, -1, -1):
        r = r * u + coef[i, j, col]
    return r


@_inline
def _point(t, inner, origin, coef, rational):
    """Nurbs._points for one parameter (``coef``: the point's coefficients
    first): :func:`_fpoint_at` in the span holding t."""
    return _fpoint_at(_span(inner, t), rational, t, origin, coef)


@_inline
def _all(t, inner, origin, every, rational):
    """Nurbs._all for one parameter: point, first and second derivative
    (:func:`_fall_at` in the span holding t)."""
    return _fall_at(_span(inner, t), rational, t, origin, every)


@_jit
def closest(points, t_hint, t0, t1, tol, inner, origin, every, rational):
    """Nurbs.closest for ``points`` (k, 2) from hints ``t_hint`` (k,): (k,)
    parameters. (The point alone is the first columns of ``every``: the
    same numbers as Nurbs._points' coefficients.)"""
    n = len(points)
    out = np.empty(n)
    sx, sy = _point(t0, inner, origin, every, rational)
    ex, ey = _point(t1, inner, origin, every, rational)
    for k in range(n):
        x, y = points[k, 0], points[k, 1]
        t = _clamp(t_hint[k], t0, t1)
        for _ in range(12):
            cx, cy, ax, ay, bx, by = _all(t, inner, origin, every, rational)
            dx, dy = cx - x, cy - y
            f = ax * dx + ay * dy
            speed2 = ax * ax + ay * ay
            fp = (bx * dx + by * dy) + speed2
            if not fp > 1e-300:
                fp = speed2
            t_new = _clamp(t - f / fp, t0, t1)
            done = abs(t_new - t) <= tol
            t = t_new
            if done:
                break
        qx, qy = _point(t, inner, origin, every, rational)
        dx, dy = qx - x, qy - y
        best = math.sqrt(dx * dx + dy * dy)
        dx, dy = sx - x, sy - y
        dist = math.sqrt(dx * dx + dy * dy)
        if dist < best:
            t, best = t0, dist
        dx, dy = ex - x, ey - y
        dist = math.sqrt(dx * dx + dy * dy)
        if dist < best:
            t = t1
        out[k] = t
    return out


@_jit
def horner(t, t0, t1, inner, origin, coef):
    """nurbs._horner at ``t`` (k,) clamped to [t0, t1] (geometry._clamp):
    (k, columns)."""
    n, cols = len(t), coef.shape[2]
    out = np.empty((n, cols))
    for k in range(n):
        tk = _clamp(t[k], t0, t1)
        i = _span(inner, tk)
        u = tk - origin[i]
        for c in range(cols):
            out[k, c] = _horner(coef, i, c, u)
    return out


@_jit
def speeds(mid, half, nodes, t0, t1, inner, origin, first, rational):
    """Nurbs.length_between's integrand: the speed |C'| at ``mid + half *
    nodes`` (k, len(nodes)), as np.linalg.norm of Nurbs.derivative."""
    n, g = len(mid), len(nodes)
    out = np.empty((n, g))
    for k in range(n):
        for j in range(g):
            t = _clamp(mid[k] + half[k] * nodes[j], t0, t1)
            i = _span(inner, t)
            u = t - origin[i]
            if rational:
                w = _horner(first, i, 2, u)
                w1 = _horner(first, i, 5, u)
                dx = (_horner(first, i, 3, u) - w1 * (_horner(first, i, 0, u) / w)) / w
                dy = (_horner(first, i, 4, u) - w1 * (_horner(first, i, 1, u) / w)) / w
            else:
                dx = _horner(first, i, 0, u)
                dy = _horner(first, i, 1, u)
            out[k, j] = math.sqrt(dx * dx + dy * dy)
    return out


# -- Boundary.closest_near on faces of lines and NURBS ------------------------
# The NURBS curves of a face packed (CurveTable.nurbs_packed): per curve
# m, NI[m] = (inner start, inner end, span start, span end, 0, 0, 0,
# rational, reversed) into INNER and ORIGIN (the curves' breakpoints and
# span origins one after the other) and EVERY (their ``_every`` stacked
# span by span, the columns padded to the widest; all of one degree), NF[m]
# = (t0, t1, tol). The functions below are :func:`_span`, :func:`_point`,
# :func:`_all` and :func:`closest` on that layout, operation for operation.

@_inline
def _fspan(INNER, lo, hi, t):
    """_span on INNER[lo:hi] (the index into it)."""
    a, b = lo, hi
    while a < b:
        mid = (a + b) >> 1
        if INNER[mid] <= t:
            a = mid + 1
        else:
            b = mid
    return a - lo


@_inline
def _fspan_near(INNER, lo, hi, t, g):
    """:func:`_fspan`, trying span ``g`` first (the previous Newton step's:
    the parameter rarely leaves it): the same index, found in O(1) mostly."""
    if g >= 0 and (g == 0 or INNER[lo + g - 1] <= t) and (lo + g == hi or INNER[lo + g] > t):
        return g
    return _fspan(INNER, lo, hi, t)


@_inline
def _fpoint_at(o, rational, t, ORIGIN, EVERY):
    """The point at t in span o (of a curve's spans, or of the stacked spans
    of packed curves): Horner on that span's coefficients."""
    u = t - ORIGIN[o]
    x = _horner(EVERY, o, 0, u)
    y = _horner(EVERY, o, 1, u)
    if rational:
        w = _horner(EVERY, o, 2, u)
        return x / w, y / w
    return x, y


@_inline
def _fpoint(lo, hi, o0, rational, t, INNER, ORIGIN, EVERY):
    """_point at t (in its range) of the packed curve whose breakpoints are
    INNER[lo:hi] and whose spans start at o0."""
    return _fpoint_at(o0 + _fspan(INNER, lo, hi, t), rational, t, ORIGIN, EVERY)


@_inline
def _fall_at(o, rational, t, ORIGIN, EVERY):
    """Point, first and second derivative at t in span o (of a curve's
    spans, or of the stacked spans of packed curves)."""
    u = t - ORIGIN[o]
    if not rational:
        return (_horner(EVERY, o, 0, u), _horner(EVERY, o, 1, u), _horner(EVERY, o, 2, u),
                _horner(EVERY, o, 3, u), _horner(EVERY, o, 4, u), _horner(EVERY, o, 5, u))
    X, Y, W = _horner(EVERY, o, 0, u), _horner(EVERY, o, 1, u), _horner(EVERY, o, 2, u)
    X1, Y1, W1 = _horner(EVERY, o, 3, u), _horner(EVERY, o, 4, u), _horner(EVERY, o, 5, u)
    X2, Y2, W2 = _horner(EVERY, o, 6, u), _horner(EVERY, o, 7, u), _horner(EVERY, o, 8, u)
    px, py = X / W, Y / W
    ax, ay = (X1 - W1 * px) / W, (Y1 - W1 * py) / W
    bx = (X2 - 2 * W1 * ax - W2 * px) / W
    by = (Y2 - 2 * W1 * ay - W2 * py) / W
    return px, py, ax, ay, bx, by


@_inline
def _fclosest(x, y, hint, m, NI, NF, INNER, ORIGIN, EVERY, ENDS):
    """:func:`closest` for one point on packed curve m; on a reversed one
    (geometry.Reversed) with its parameter flips, t0 + t1 - t, on the way
    in and out. ENDS[m]: the curve's points at t0 and t1 (:func:`_fends`)."""
    t0, t1, tol = NF[m, 0], NF[m, 1], NF[m, 2]
    lo, hi, o0, rational, rev = NI[m, 0], NI[m, 1], NI[m, 2], NI[m, 7] != 0, NI[m, 8] != 0
    t = _clamp((t0 + t1) - hint if rev else hint, t0, t1)
    g = -1
    for _ in range(12):
        g = _fspan_near(INNER, lo, hi, t, g)
        cx, cy, ax, ay, bx, by = _fall_at(o0 + g, rational, t, ORIGIN, EVERY)
        dx, dy = cx - x, cy - y
        f = ax * dx + ay * dy
        speed2 = ax * ax + ay * ay
        fp = (bx * dx + by * dy) + speed2
        if not fp > 1e-300:
            fp = speed2
        t_new = _clamp(t - f / fp, t0, t1)
        done = abs(t_new - t) <= tol
        t = t_new
        if done:
            break
    qx, qy = _fpoint_at(o0 + _fspan_near(INNER, lo, hi, t, g), rational, t, ORIGIN, EVERY)
    dx, dy = qx - x, qy - y
    best = math.sqrt(dx * dx + dy * dy)
    dx, dy = ENDS[m, 0] - x, ENDS[m, 1] - y
    dist = math.sqrt(dx * dx + dy * dy)
    if dist < best:
        t, best = t0, dist
    dx, dy = ENDS[m, 2] - x, ENDS[m, 3] - y
    dist = math.sqrt(dx * dx + dy * dy)
    if dist < best:
        t = t1
    return (t0 + t1) - t if rev else t


@_inline
def _fends(NI, NF, INNER, ORIGIN, EVERY):
    """(M, 4) the packed curves' points at t0 and t1 (what :func:`closest`
    computes once a call)."""
    M = len(NF)
    ENDS = np.empty((M, 4))
    for m in range(M):
        lo, hi, o0, rational = NI[m, 0], NI[m, 1], NI[m, 2], NI[m, 7] != 0
        ENDS[m, 0], ENDS[m, 1] = _fpoint(lo, hi, o0, rational, NF[m, 0], INNER, ORIGIN, EVERY)
        ENDS[m, 2], ENDS[m, 3] = _fpoint(lo, hi, o0, rational, NF[m, 1], INNER, ORIGIN, EVERY)
    return ENDS


@_inline
def _feval(m, t, NI, NF, INNER, ORIGIN, EVERY):
    """Nurbs.evaluate (clamped, flipped on a reversed curve) of packed curve m."""
    t0, t1 = NF[m, 0], NF[m, 1]
    if NI[m, 8] != 0:
        t = (t0 + t1) - t
    return _fpoint(NI[m, 0], NI[m, 1], NI[m, 2], NI[m, 7] != 0, _clamp(t, t0, t1), INNER, ORIGIN, EVERY)


@_inline
def _any_closest(x, y, c, hint, kind, G, nurbs_of, NI, NF, INNER, ORIGIN, EVERY, ENDS):
    """CurveTable.closest for one point on curve c (a line or a packed NURBS)."""
    m = nurbs_of[c]
    if m >= 0:
        return _fclosest(x, y, hint, m, NI, NF, INNER, ORIGIN, EVERY, ENDS)
    t = ((x - G[c, 0]) * G[c, 2] + (y - G[c, 1]) * G[c, 3]) / G[c, 4]
    return min(max(t, 0.0), 1.0)


@_inline
def _any_eval(c, t, G, nurbs_of, NI, NF, INNER, ORIGIN, EVERY):
    """CurveTable.evaluate for one parameter on curve c (a line or a packed NURBS)."""
    m = nurbs_of[c]
    if m >= 0:
        return _feval(m, t, NI, NF, INNER, ORIGIN, EVERY)
    return G[c, 0] + t * G[c, 2], G[c, 1] + t * G[c, 3]


@_inline
def _any_dist(x, y, c, t, G, nurbs_of, NI, NF, INNER, ORIGIN, EVERY):
    fx, fy = _any_eval(c, t, G, nurbs_of, NI, NF, INNER, ORIGIN, EVERY)
    return math.sqrt((fx - x) * (fx - x) + (fy - y) * (fy - y))


@_jit
def closest_near(px, py, curve0, param0, tol, kind, G, t0s, t1s, nurbs_of, NI, NF, INNER, ORIGIN, EVERY,
                 prev_c, next_c, smooth, kinked, use_kinks):
    """boundary_queries.closest_near on faces of lines and NURBS curves
    (plain or reversed), one point at a time: foot (k, 2), curve, param.
    ``smooth``: the curve starts a closest point slides across; ``kinked``
    the kinked smooth starts, searched across where ``use_kinks``
    (across_concave). A point that does not move on in a round would not
    in the next either, so each stops on its own where the numpy rounds
    stop all."""
    n = len(px)
    F = np.empty((n, 2))
    C = np.empty(n, dtype=np.int64)
    P = np.empty(n)
    ENDS = _fends(NI, NF, INNER, ORIGIN, EVERY)
    for i in range(n):
        x, y = px[i], py[i]
        c = curve0[i]
        t = _any_closest(x, y, c, param0[i], kind, G, nurbs_of, NI, NF, INNER, ORIGIN, EVERY, ENDS)
        if use_kinks:
            for side in range(2):
                if not (kinked[c] if side == 0 else kinked[next_c[c]]):
                    continue
                cand = prev_c[c] if side == 0 else next_c[c]
                tn = _any_closest(x, y, cand, t1s[cand] if side == 0 else t0s[cand], kind, G, nurbs_of, NI, NF,
                                  INNER, ORIGIN, EVERY, ENDS)
                if (_any_dist(x, y, cand, tn, G, nurbs_of, NI, NF, INNER, ORIGIN, EVERY)
                        < _any_dist(x, y, c, t, G, nurbs_of, NI, NF, INNER, ORIGIN, EVERY) - tol):
                    c, t = cand, tn
        for _ in range(3):
            at_end = t >= t1s[c] and smooth[next_c[c]]
            if not (at_end or (t <= t0s[c] and smooth[c])):
                break
            cand = next_c[c] if at_end else prev_c[c]
            tn = _any_closest(x, y, cand, t0s[cand] if at_end else t1s[cand], kind, G, nurbs_of, NI, NF,
                              INNER, ORIGIN, EVERY, ENDS)
            if not (_any_dist(x, y, cand, tn, G, nurbs_of, NI, NF, INNER, ORIGIN, EVERY)
                    < _any_dist(x, y, c, t, G, nurbs_of, NI, NF, INNER, ORIGIN, EVERY) - tol):
                break
            c, t = cand, tn
        fx, fy = _any_eval(c, t, G, nurbs_of, NI, NF, INNER, ORIGIN, EVERY)
        F[i, 0], F[i, 1], C[i], P[i] = fx, fy, c, t
    return F, C, P


@_jit
def signed_distances(px, py, samples, sample_curve, sample_param, diag, kind, G, t0s, t1s, nurbs_of, NI, NF,
                     INNER, ORIGIN, EVERY, prev_c, next_c, smooth, kinked, kink):
    """medial_refine.distances(signed=True) on faces of lines and NURBS
    curves: distance, unit direction (x, y) and side (k,) each, from each
    point ``p`` to its closest exact boundary point near sample
    ``samples``: inside a line (away from a kinked join) directly, else by
    medial_refine.project (:func:`closest_near` with across_concave: here
    ``smooth`` the smooth or concave starts, ``kinked`` the kinked ones),
    the side then from medial_refine._side (a foot strictly inside a line
    only; there are no arcs)."""
    n = len(px)
    D = np.empty(n)
    UX = np.empty(n)
    UY = np.empty(n)
    S = np.ones(n)
    rest = np.empty(n, dtype=np.int64)
    m = 0
    for i in range(n):
        x, y = px[i], py[i]
        c = sample_curve[samples[i]]
        if kind[c] == 0 and not kink[c]:
            ax, ay, bx, by = G[c, 0], G[c, 1], G[c, 2], G[c, 3]
            t = ((x - ax) * bx + (y - ay) * by) / G[c, 4]
            if t > 0.0 and t < 1.0:
                vx = (ax + t * bx) - x
                vy = (ay + t * by) - y
                if bx * vy - by * vx > 0.0:
                    S[i] = -1.0
                dist = math.sqrt(vx * vx + vy * vy)
                d = max(dist, 1e-300)
                D[i], UX[i], UY[i] = dist, vx / d, vy / d
                continue
        rest[m] = i
        m += 1
    if m == 0:
        return D, UX, UY, S
    rest = rest[:m]
    qx, qy = px[rest], py[rest]
    s = samples[rest]
    F, C, P = closest_near(qx, qy, sample_curve[s], sample_param[s], 1e-15 * diag, kind, G, t0s, t1s, nurbs_of, NI,
                           NF, INNER, ORIGIN, EVERY, prev_c, next_c, smooth, kinked, True)
    for k in range(m):
        i = rest[k]
        vx, vy = F[k, 0] - qx[k], F[k, 1] - qy[k]
        dist = math.sqrt(vx * vx + vy * vy)
        d = max(dist, 1e-300)
        D[i], UX[i], UY[i] = dist, vx / d, vy / d
        c, t = C[k], P[k]
        if nurbs_of[c] < 0 and t > t0s[c] and t < t1s[c] and G[c, 2] * vy - G[c, 3] * vx > 0.0:
            S[i] = -1.0
    return D, UX, UY, S


@_jit
def nearer_across_convex(px, py, curve, dist, tol, starts, ends, prev_c, next_c, convex, first, last, G, t0s, t1s,
                         nurbs_of, NI, NF, INNER, ORIGIN, EVERY):
    """medial_refine.nearer_across_convex on faces of lines and NURBS
    curves: (near, sample) (k,) each. The curves' starts first, then their
    ends, as there (where both are nearer the end's sample wins)."""
    n = len(curve)
    near = np.zeros(n, dtype=np.bool_)
    sample = np.full(n, -1, dtype=np.int64)
    ENDS = _fends(NI, NF, INNER, ORIGIN, EVERY)
    for side in range(2):
        for i in range(n):
            c = curve[i]
            ci = starts[c] if side == 0 else ends[c]
            if ci < 0 or not convex[ci]:
                continue
            cand = prev_c[c] if side == 0 else next_c[c]
            x, y = px[i], py[i]
            t = _any_closest(x, y, cand, t1s[cand] if side == 0 else t0s[cand], G, G, nurbs_of, NI, NF, INNER,
                             ORIGIN, EVERY, ENDS)
            qx, qy = _any_eval(cand, t, G, nurbs_of, NI, NF, INNER, ORIGIN, EVERY)
            d = math.sqrt((qx - x) * (qx - x) + (qy - y) * (qy - y))
            if d < dist[i] - tol:
                near[i] = True
                sample[i] = last[cand] if side == 0 else first[cand]
    return near, sample


@_jit
def sample_at_or_before(curve, param, first, last, sample_param):
    """boundary_queries.locate's sample index for faces its kernel does not
    take: for each (curve, param) the last sample of that curve whose
    parameter is at most param, or the curve's first sample if none is
    (the fixed point its numpy search settles on: the samples of a curve
    are in increasing parameter order); a NaN param gets the curve's last
    sample, as numpy's search puts NaN after everything."""
    n = len(curve)
    out = np.empty(n, dtype=np.int64)
    for k in range(n):
        c, t = curve[k], param[k]
        lo, hi = first[c], last[c]
        if t != t:
            out[k] = hi
            continue
        a, b = lo, hi + 1
        while a < b:
            mid = (a + b) >> 1
            if sample_param[mid] <= t:
                a = mid + 1
            else:
                b = mid
        out[k] = max(a - 1, lo)
    return out
