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

__all__ = ["closest", "horner", "speeds"]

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
    first)."""
    i = _span(inner, t)
    u = t - origin[i]
    x = _horner(coef, i, 0, u)
    y = _horner(coef, i, 1, u)
    if rational:
        w = _horner(coef, i, 2, u)
        return x / w, y / w
    return x, y


@_inline
def _all(t, inner, origin, every, rational):
    """Nurbs._all for one parameter: point, first and second derivative."""
    i = _span(inner, t)
    u = t - origin[i]
    if not rational:
        return (_horner(every, i, 0, u), _horner(every, i, 1, u), _horner(every, i, 2, u),
                _horner(every, i, 3, u), _horner(every, i, 4, u), _horner(every, i, 5, u))
    X, Y, W = _horner(every, i, 0, u), _horner(every, i, 1, u), _horner(every, i, 2, u)
    X1, Y1, W1 = _horner(every, i, 3, u), _horner(every, i, 4, u), _horner(every, i, 5, u)
    X2, Y2, W2 = _horner(every, i, 6, u), _horner(every, i, 7, u), _horner(every, i, 8, u)
    px, py = X / W, Y / W
    ax, ay = (X1 - W1 * px) / W, (Y1 - W1 * py) / W
    bx = (X2 - 2 * W1 * ax - W2 * px) / W
    by = (Y2 - 2 * W1 * ay - W2 * py) / W
    return px, py, ax, ay, bx, by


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
