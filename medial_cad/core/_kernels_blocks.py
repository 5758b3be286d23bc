"""Numba kernels of the blocks' boundary pieces, in the namespace
:func:`.jit.kernels` gives (:mod:`.block_pieces` uses them only once the
kernels are in use, when its numpy code evaluates NURBS with
:func:`._kernels_nurbs.horner` too):

* :func:`nurbs_weights`, the sampling weights of a piece of a NURBS curve
  (or of one reversed) for :func:`.block_pieces._sample_piece`, only where
  numba's atan2 is numpy's bit for bit
  (:func:`._kernels_ellipse.trig_matches_numpy`);
* :func:`arc_turn_weights`, the same for a piece of an arc whose tangent
  direction wraps past ±π (``np.unwrap``'s case, which
  :func:`._kernels_pieces.arc_weights` leaves to numpy), and
  :func:`arc_points` and :func:`arc_tangents`, Arc.evaluate and
  Curve.tangent of an arc (for the samples, the ends and the end
  tangents), where numba's cos and sin are numpy's
  (:func:`._kernels_ellipse.cos_sin_match_numpy`; the first under the
  condition above);
* :func:`arc_weights_given`, an arc piece's sampling weights from numpy's
  cosines, sines and tangent directions, where only atan2 differs;
* :func:`nurbs_green_terms`, the break points, half widths and Gauss-node
  integrand x·y' − y·x' of :func:`.block_pieces._green_of` on a NURBS curve
  (plain arithmetic: no probe); the weighted sum stays numpy's;
* :func:`nurbs_points` and :func:`nurbs_tangents`, Curve.evaluate and
  Curve.tangent of a NURBS curve (or of one reversed) for the pieces' samples,
  ends and end tangents (plain arithmetic: no probe);
* :func:`ring_and_lowest`, a block outline's ring without near-duplicate
  points and its lowest-leftmost point, for :func:`.block_outline.outline`
  (plain arithmetic and comparisons: no probe).

Every function does, element by element and in the same order, what the
numpy code does: the same Horner evaluation (:func:`._kernels_nurbs.horner`'s
steps), the same quotients, differences, products and sums (numba leaves
products and sums unfused without ``fastmath``), numpy's running sums left
to right, and ``np.unwrap`` as numpy writes it (``np.mod`` being Python's
float ``%``, which numba implements as CPython does: fmod moved to the
divisor's sign, a zero remainder taking that sign too).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from ._kernels_nurbs import _clamp, _horner, _span

__all__ = ["nurbs_weights", "arc_turn_weights", "arc_weights_given", "arc_points", "arc_tangents",
           "nurbs_green_terms", "ring_and_lowest", "nurbs_points", "nurbs_tangents"]

_jit = numba.njit(cache=True, nogil=True, error_model="numpy")
_inline = numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")


@_inline
def _turns(angle):
    """np.abs(np.diff(angle)), or where one of those is not below π (or
    NaN) np.abs(np.diff(np.unwrap(angle)))."""
    n = len(angle)
    turn = np.empty(max(n - 1, 0))
    wrapped = False
    for i in range(n - 1):
        turn[i] = abs(angle[i + 1] - angle[i])
        if not turn[i] < math.pi:
            wrapped = True
    if not wrapped:
        return turn
    period = 2 * math.pi
    high = period / 2
    low = -high
    up = np.empty(n)
    up[0] = angle[0]
    total = 0.0
    for i in range(n - 1):
        dd = angle[i + 1] - angle[i]
        ddmod = (dd - low) % period + low
        if ddmod == low and dd > 0:
            ddmod = high
        correct = ddmod - dd
        if abs(dd) < high:
            correct = 0.0
        total = correct if i == 0 else total + correct
        up[i + 1] = angle[i + 1] + total
    for i in range(n - 1):
        turn[i] = abs(up[i + 1] - up[i])
    return turn


@_inline
def _weights(length, turn, spacing):
    """np.concatenate([[0], np.cumsum(length / (0.5 spacing) + turn /
    radians(2.5))])."""
    half = 0.5 * spacing
    degree = math.radians(2.5)
    weight = np.empty(len(length) + 1)
    weight[0] = 0.0
    total = 0.0
    for i in range(len(length)):
        step = length[i] / half + turn[i] / degree
        total = step if i == 0 else total + step
        weight[i + 1] = total
    return weight


@_inline
def _points_tangents(t, flip, t01, t0, t1, inner, origin, value, first, rational):
    """(points, derivatives) of Curve.evaluate and .derivative at ``t`` for a
    NURBS curve (``flip``: one reversed, at t01 − t with the derivative
    negated): :func:`._kernels_nurbs.horner`'s clamp, span and Horner sums
    for both polynomials, the span found once a point (the last one's where
    it holds the point, as the search would find it: sorted parameters
    rarely leave a span)."""
    n, m = len(t), len(inner)
    p = np.empty((n, 2))
    d = np.empty((n, 2))
    i = 0
    for k in range(n):
        tk = _clamp(t01 - t[k] if flip else t[k], t0, t1)
        if not ((i == 0 or inner[i - 1] <= tk) and (i == m or tk < inner[i])):
            i = _span(inner, tk)
        u = tk - origin[i]
        if rational:
            w = _horner(value, i, 2, u)
            p[k, 0], p[k, 1] = _horner(value, i, 0, u) / w, _horner(value, i, 1, u) / w
            w0, w1 = _horner(first, i, 2, u), _horner(first, i, 5, u)
            d[k, 0] = (_horner(first, i, 3, u) - w1 * (_horner(first, i, 0, u) / w0)) / w0
            d[k, 1] = (_horner(first, i, 4, u) - w1 * (_horner(first, i, 1, u) / w0)) / w0
        else:
            p[k, 0], p[k, 1] = _horner(value, i, 0, u), _horner(value, i, 1, u)
            d[k, 0], d[k, 1] = _horner(first, i, 0, u), _horner(first, i, 1, u)
        if flip:
            d[k, 0], d[k, 1] = -d[k, 0], -d[k, 1]
    return p, d


@_jit
def nurbs_weights(grid, flip, t01, t0, t1, inner, origin, value, first, rational, spacing):
    """The cumulative sampling weight (n,) of a NURBS piece at the ``grid``
    parameters: the tangents' directions (atan2), the chords' lengths, the
    turns between samples (unwrapped where one reaches π), the steps and
    their running sum, as :func:`.block_pieces._sample_piece` makes them."""
    p, d = _points_tangents(grid, flip, t01, t0, t1, inner, origin, value, first, rational)
    n = len(grid)
    angle = np.empty(n)
    for k in range(n):
        angle[k] = math.atan2(d[k, 1], d[k, 0])
    length = np.empty(max(n - 1, 0))
    for k in range(n - 1):
        cx, cy = p[k + 1, 0] - p[k, 0], p[k + 1, 1] - p[k, 1]
        length[k] = math.sqrt(cx * cx + cy * cy)
    return _weights(length, _turns(angle), spacing)


@_jit
def arc_weights_given(cos, sin, angle, radius, cx, cy, spacing):
    """The cumulative sampling weight (n,) of an arc from numpy's cosines,
    sines and tangent directions at the grid (``np.cos``, ``np.sin``,
    ``np.arctan2``, as :func:`.block_pieces._sample_piece`'s numpy code makes
    them, for machines where only numba's atan2 differs from numpy's): the
    points, the chords' lengths, the turns (unwrapped where one reaches π),
    the steps and their running sum, as that code goes on."""
    n = len(cos)
    x, y = np.empty(n), np.empty(n)
    for k in range(n):
        x[k], y[k] = cx + radius * cos[k], cy + radius * sin[k]
    length = np.empty(max(n - 1, 0))
    for k in range(n - 1):
        dx, dy = x[k + 1] - x[k], y[k + 1] - y[k]
        length[k] = math.sqrt(dx * dx + dy * dy)
    return _weights(length, _turns(angle), spacing)


@_jit
def arc_turn_weights(grid, start_angle, sweep, radius, cx, cy, spacing):
    """The cumulative sampling weight (n,) of an arc at the ``grid``
    parameters as :func:`.block_pieces._sample_piece`'s numpy code for arcs
    makes it, turns unwrapped where one reaches π."""
    n = len(grid)
    rs = radius * sweep
    angle = np.empty(n)
    x, y = np.empty(n), np.empty(n)
    for k in range(n):
        a = start_angle + sweep * grid[k]
        c, s = math.cos(a), math.sin(a)
        angle[k] = math.atan2(rs * c, rs * -s)
        x[k], y[k] = cx + radius * c, cy + radius * s
    length = np.empty(max(n - 1, 0))
    for k in range(n - 1):
        dx, dy = x[k + 1] - x[k], y[k + 1] - y[k]
        length[k] = math.sqrt(dx * dx + dy * dy)
    return _weights(length, _turns(angle), spacing)


@_inline
def _breaks(knots, ta, tb, pieces):
    """(grid, ok): block_pieces._nurbs_breaks (the knot spans inside [ta,
    tb], each cut into equal pieces, without repeats, reversed if tb < ta);
    not ok where a span has zero length or the grid is not increasing (or
    repeats a zero, whose sign np.unique's sort could pick either way)."""
    lo = tb if tb < ta else ta
    hi = tb if tb > ta else ta
    m = 0
    for k in range(len(knots)):
        if knots[k] > lo and knots[k] < hi:
            m += 1
    edges = np.empty(m + 2)
    edges[0] = lo
    j = 1
    for k in range(len(knots)):
        if knots[k] > lo and knots[k] < hi:
            edges[j] = knots[k]
            j += 1
    edges[m + 1] = hi
    spans = m + 1
    per = max(2, -(-pieces // spans))
    rows = np.empty(spans * (per + 1))
    for i in range(spans):
        a, b = edges[i], edges[i + 1]
        step = (b - a) / per
        if step == 0:
            return rows, False
        for r in range(per):
            rows[i * (per + 1) + r] = float(r) * step + a
        rows[i * (per + 1) + per] = b
    grid = np.empty(len(rows))
    grid[0] = rows[0]
    if rows[0] != rows[0]:
        return rows, False
    g = 1
    for k in range(1, len(rows)):
        if rows[k] < rows[k - 1] or rows[k] != rows[k]:
            return rows, False
        if rows[k] == rows[k - 1]:
            if rows[k] == 0.0:
                return rows, False
            continue
        grid[g] = rows[k]
        g += 1
    grid = grid[:g]
    return (grid if ta <= tb else grid[::-1].copy()), True


@_jit
def nurbs_green_terms(ta, tb, pieces, knots, nodes, flip, t01, t0, t1, inner, origin, value, first, rational):
    """(half (m,), integrand (m, len(nodes)), ok) of
    :func:`.block_pieces._green_of` on a NURBS curve (``flip``: one
    reversed, whose breaks are its base's at t01 − ta, t01 − tb, flipped
    back): the pieces' half widths and x·y' − y·x' at their Gauss nodes,
    for the caller's ``0.5 * np.sum(half * (integrand @ weights))``; not ok
    where the break points need numpy (see :func:`_breaks`)."""
    if flip:
        grid, ok = _breaks(knots, t01 - ta, t01 - tb, pieces)
        for k in range(len(grid)):
            grid[k] = t01 - grid[k]
    else:
        grid, ok = _breaks(knots, ta, tb, pieces)
    g = len(nodes)
    m = max(len(grid) - 1, 0)
    half = np.empty(m)
    t = np.empty(m * g)
    if not ok:
        return half, np.empty((m, g)), False
    for i in range(m):
        a, b = grid[i], grid[i + 1]
        half[i] = 0.5 * (b - a)
        mid = 0.5 * (a + b)
        for j in range(g):
            t[i * g + j] = mid + half[i] * nodes[j]
    p, d = _points_tangents(t, flip, t01, t0, t1, inner, origin, value, first, rational)
    integrand = np.empty((m, g))
    for i in range(m):
        for j in range(g):
            k = i * g + j
            integrand[i, j] = p[k, 0] * d[k, 1] - p[k, 1] * d[k, 0]
    return half, integrand, True


@_jit
def ring_and_lowest(points, tol):
    """(ring, lowest) of a cycle's concatenated piece samples: the points
    kept by :func:`.block_outline._ring` before its test of the last point
    against the first (the first point, and every point more than ``tol``
    from the one before it, ``np.sqrt(np.add.reduce(d * d, axis=1))``), and
    the index of the lexicographically smallest point (x, then y; the first
    of equal ones), or -1 where a coordinate there is NaN."""
    n = len(points)
    keep = np.empty(n, dtype=np.bool_)
    keep[0] = True
    k = 1
    for i in range(1, n):
        dx, dy = points[i, 0] - points[i - 1, 0], points[i, 1] - points[i - 1, 1]
        keep[i] = math.sqrt(dx * dx + dy * dy) > tol
        k += keep[i]
    ring = np.empty((k, 2))
    j = 0
    for i in range(n):
        if keep[i]:
            ring[j, 0], ring[j, 1] = points[i, 0], points[i, 1]
            j += 1
    lowest = 0
    for i in range(n):
        x, y = points[i, 0], points[i, 1]
        if x != x:
            return ring, -1
        bx, by = points[lowest, 0], points[lowest, 1]
        if x < bx or (x == bx and y < by):
            lowest = i
    for i in range(n):
        if points[i, 0] == points[lowest, 0] and points[i, 1] != points[i, 1]:
            return ring, -1
    return ring, lowest


@_jit
def nurbs_points(t, flip, t01, t0, t1, inner, origin, value, first, rational):
    """Curve.evaluate of a NURBS curve (or of one reversed) at ``t`` (k,):
    (k, 2)."""
    return _points_tangents(t, flip, t01, t0, t1, inner, origin, value, first, rational)[0]


@_jit
def nurbs_tangents(t, flip, t01, t0, t1, inner, origin, value, first, rational):
    """Curve.tangent of a NURBS curve (or of one reversed) at ``t`` (k,): the
    derivatives over their norms ``np.sqrt(np.add.reduce(d * d, axis=1))``,
    (k, 2)."""
    d = _points_tangents(t, flip, t01, t0, t1, inner, origin, value, first, rational)[1]
    for k in range(len(t)):
        norm = math.sqrt(d[k, 0] * d[k, 0] + d[k, 1] * d[k, 1])
        d[k, 0], d[k, 1] = d[k, 0] / norm, d[k, 1] / norm
    return d


@_jit
def arc_points(t, start_angle, sweep, radius, cx, cy):
    """Arc.evaluate at ``t`` (k,): the centre plus the radius times the
    angle's cosine and sine, (k, 2)."""
    out = np.empty((len(t), 2))
    for k in range(len(t)):
        a = start_angle + sweep * t[k]
        out[k, 0], out[k, 1] = cx + radius * math.cos(a), cy + radius * math.sin(a)
    return out


@_jit
def arc_tangents(t, start_angle, sweep, radius):
    """Curve.tangent of an Arc at ``t`` (k,): Arc.derivative (the radius
    times the sweep, times minus the sine and the cosine) over its norm,
    (k, 2)."""
    rs = radius * sweep
    out = np.empty((len(t), 2))
    for k in range(len(t)):
        a = start_angle + sweep * t[k]
        dx, dy = rs * -math.sin(a), rs * math.cos(a)
        norm = math.sqrt(dx * dx + dy * dy)
        out[k, 0], out[k, 1] = dx / norm, dy / norm
    return out
