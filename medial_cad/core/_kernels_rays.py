"""Numba kernels of step 2's straight rays, in the namespace
:func:`.jit.kernels` gives (see :mod:`.cuts`):

* :func:`ray_cast`, :func:`.rays._boundary_hit`'s first hit of a ray with
  the boundary, made of :func:`ray_scan` (the samples' signed distances to
  the ray's line and along it, the chord crossings of
  :func:`._kernels_pieces.chord_crossings` and the nearest four of them in
  order) and :func:`ray_root` (the regula falsi of :func:`.rays._root` on a
  line, an arc or a NURBS curve packed as :mod:`._kernels_nurbs` takes
  them, with the side function :func:`.rays._side_of` makes for it); it
  leaves to numpy the rays where equal estimates make the order the sort's
  or a chord to refine is on another curve;
* :func:`split_scan`, the crossing of a ray's segment with the splits'
  segments for :func:`.rays._split_hit`;
* :func:`nearest`, a ray's end's distance to the nearest corner for
  :func:`.step2._ray_end`.

Each does, element by element and in the same order, the operations of
the numpy code it stands in for. Two kinds of them need a probe, and the
callers use a kernel only where :func:`dot_modes` and the trigonometry
probes say it gives numpy's bits. numpy's ``@`` on 2-vectors and on
(n, 2) arrays is a BLAS dot or matrix-vector product, whose kernels may
fuse one of the two products into the sum: :func:`dot_modes` finds which
of the three ways (unfused, or one product fused into the other's sum)
BLAS uses here, for a vector, for one row and for several, and the kernels
take that ``mode``. An arc's point takes numba's cosine and sine, which
must be numpy's on one-point arrays.
"""

from __future__ import annotations

import functools
import math

import numba
import numpy as np
from numba.core import types
from numba.extending import intrinsic

from ._kernels_nurbs import _feval
from ._kernels_pieces import chord_crossings

__all__ = ["ray_scan", "ray_root", "ray_cast", "split_scan", "nearest", "dot_modes"]

_jit = numba.njit(cache=True, nogil=True, error_model="numpy")

#: the ways a dot product of two 2-vectors can be rounded
PLAIN, FUSE_X, FUSE_Y = 0, 1, 2


@intrinsic
def _fma(typingctx, a, b, c):
    """a·b + c rounded once (LLVM's fma: the instruction, or libm's)."""
    sig = types.float64(types.float64, types.float64, types.float64)

    def codegen(context, builder, signature, args):
        return builder.fma(*args)

    return sig, codegen


@_jit
def _dot2(ax, ay, vx, vy, mode):
    """(ax, ay) · (vx, vy): ax·vx + ay·vy (PLAIN), with ax·vx fused into the
    sum (FUSE_X) or with ay·vy fused (FUSE_Y)."""
    if mode == FUSE_X:
        return _fma(ax, vx, ay * vy)
    if mode == FUSE_Y:
        return _fma(ay, vy, ax * vx)
    return ax * vx + ay * vy


@_jit
def _rows(rel, v, mode):
    """Row i of ``rel`` dotted with row i of ``v`` (one row of ``v``: with it)."""
    out = np.empty(len(rel))
    for i in range(len(rel)):
        j = i if len(v) > 1 else 0
        out[i] = _dot2(rel[i, 0], rel[i, 1], v[j, 0], v[j, 1], mode)
    return out


def _mode_of(cases) -> int:
    """The first mode whose kernel dots equal numpy's ``want`` in every one
    of ``cases`` (rel, v, want), or -1."""
    for mode in (PLAIN, FUSE_X, FUSE_Y):
        if all(np.array_equal(_rows(rel, v, mode), want) for rel, v, want in cases):
            return mode
    return -1


@functools.lru_cache(maxsize=None)
def dot_modes() -> tuple[int, int, int]:
    """(vector, one row, several rows): how numpy's ``a @ b`` of two
    2-vectors, and of a (1, 2) and of an (n > 1, 2) array with a 2-vector,
    round here (PLAIN, FUSE_X or FUSE_Y), found on random operands of many
    sizes (BLAS kernels change their blocking with the size); -1 where none
    of the three gives numpy's bits."""
    rng = np.random.default_rng(29)
    a = rng.standard_normal((400, 2)) * 10.0 ** rng.uniform(-4, 4, (400, 1))
    b = rng.standard_normal((400, 2)) * 10.0 ** rng.uniform(-3, 3, (400, 1))
    vectors = [(a, b, np.array([x @ y for x, y in zip(a, b)]))]
    one = [(a, b, np.array([x[None, :] @ y for x, y in zip(a, b)]).reshape(-1))]
    sizes = list(range(2, 66)) + [127, 128, 129, 258, 387, 774, 1161, 1548, 3001, 20000]  # (BLAS may thread the last)
    pool = rng.standard_normal((sum(sizes), 2)) * 10.0 ** rng.uniform(-4, 4, (sum(sizes), 1))
    starts = np.cumsum([0] + sizes)  # slices at many offsets: BLAS may treat alignments apart
    many = [(pool[s:s + n], b[i:i + 1], pool[s:s + n] @ b[i]) for i, (s, n) in enumerate(zip(starts, sizes))]
    return _mode_of(vectors), _mode_of(one), _mode_of(many)


@_jit
def ray_scan(pts, ox, oy, dx, dy, same, mode, tol):
    """(side, k, approx, order, unique) for the ray from (ox, oy) along the
    unit (dx, dy) against the samples ``pts``: side and along the ray,
    ``(pts − origin) @ normal`` and ``@ direction`` (normal (−dy, dx),
    BLAS's rounding ``mode``), the chord crossings k and their estimates
    approx (:func:`chord_crossings`), and the positions in k of the (up to)
    four smallest of approx where approx > −tol (else ∞), in order. unique
    is False where equal values among the five smallest leave that order to
    the sort (np.argsort's, which :func:`ray_cast` leaves to numpy)."""
    n = len(pts)
    nx, ny = -dy, dx
    side = np.empty(n)
    along = np.empty(n)
    for i in range(n):
        rx, ry = pts[i, 0] - ox, pts[i, 1] - oy
        side[i] = _dot2(rx, ry, nx, ny, mode)
        along[i] = _dot2(rx, ry, dx, dy, mode)
    k, approx = chord_crossings(side, along, same)
    m = len(k)
    key = np.empty(m)
    for i in range(m):
        key[i] = approx[i] if approx[i] > -tol else np.inf
    top = min(5, m)
    picked = np.zeros(m, dtype=np.bool_)
    order = np.empty(top, dtype=np.int64)
    unique = True
    for r in range(top):
        best = -1
        for i in range(m):
            if not picked[i] and (best < 0 or key[i] < key[best]):
                best = i
        picked[best] = True
        order[r] = best
        if r and not key[order[r - 1]] < key[best]:
            unique = False
    return side, k, approx, order[:4], unique


@_jit
def _side(c, u, ox, oy, nx, ny, mode, NI, NF, INNER, ORIGIN, EVERY):
    """(side, x, y): the point at u of a line (c: 0, x0, y0, dx, dy), an
    arc (c: 1, cx, cy, r, start angle, sweep) or a packed NURBS curve (c: 2,
    its number m in NI, NF, INNER, ORIGIN, EVERY, :mod:`._kernels_nurbs`'s
    layout), as their evaluate makes it, and its signed distance
    (point − origin) · normal."""
    if c[0] == 0:
        x, y = c[1] + u * c[3], c[2] + u * c[4]
    elif c[0] == 1:
        a = c[4] + c[5] * u
        x, y = c[1] + c[3] * math.cos(a), c[2] + c[3] * math.sin(a)
    else:
        x, y = _feval(int(c[1]), u, NI, NF, INNER, ORIGIN, EVERY)
    return _dot2(x - ox, y - oy, nx, ny, mode), x, y


@_jit
def _sign(x):
    """np.sign of a float (NaN stays NaN)."""
    return 1.0 if x > 0 else (-1.0 if x < 0 else (0.0 if x == 0 else x))


@_jit
def ray_root(table, curve, ox, oy, dx, dy, lo, hi, f_lo, f_hi, xtol, mode, NI, NF, INNER, ORIGIN, EVERY):
    """(t, x, y, dist): :func:`.rays._root` in [lo, hi] of the side function
    of the curve ``table[curve]`` for the ray from (ox, oy) along the unit
    (dx, dy) (see :func:`_side`; normal (−dy, dx)), the same Illinois
    steps, the point at t and its distance (point − origin) · direction
    (``mode``: the vector dot's rounding)."""
    c = table[curve]
    nx, ny = -dy, dx
    if f_lo == 0:
        x = lo
    elif f_hi == 0:
        x = hi
    else:
        side = 0
        x = lo
        for _ in range(100):
            x = (lo * f_hi - hi * f_lo) / (f_hi - f_lo)
            fx = _side(c, x, ox, oy, nx, ny, mode, NI, NF, INNER, ORIGIN, EVERY)[0]
            if fx == 0 or abs(hi - lo) < xtol:
                break
            if _sign(fx) == _sign(f_lo):
                lo, f_lo = x, fx
                if side == -1:
                    f_hi *= 0.5
                side = -1
            else:
                hi, f_hi = x, fx
                if side == 1:
                    f_lo *= 0.5
                side = 1
            if abs(fx) < 1e-15 * (1.0 + abs(x)):
                break
    _, px, py = _side(c, x, ox, oy, nx, ny, mode, NI, NF, INNER, ORIGIN, EVERY)
    return x, px, py, _dot2(px - ox, py - oy, dx, dy, mode)


@_jit
def ray_cast(pts, curve, param, same, table, ox, oy, dx, dy, tol, reach, arcs, modes, NI, NF, INNER, ORIGIN, EVERY):
    """(done, dist, x, y, curve, t): :func:`.rays._boundary_hit`'s first hit
    of the ray from (ox, oy) along the unit (dx, dy), the nearest four chord
    crossings of :func:`ray_scan` refined in order by :func:`ray_root`
    until one is ``reach`` nearer than the next estimate; curve −1 for no
    hit. done is False (and nothing found) where the sort would order
    equal estimates, or a chord to refine is on a curve ``table`` does not
    hold (nor on an arc unless ``arcs``): the caller does it instead.
    ``modes``: :func:`dot_modes`; NI … EVERY: the packed NURBS curves."""
    side, k, approx, order, unique = ray_scan(pts, ox, oy, dx, dy, same, modes[1] if len(pts) == 1 else modes[2],
                                              tol)
    found, bd, bx, by, bc, bt = False, 0.0, 0.0, 0.0, -1, 0.0
    if not unique:
        return False, bd, bx, by, bc, bt
    for o in order:
        if found and approx[o] > bd + reach:
            break  # chords are within the sampling sagitta of the curve: no nearer hit
        j = k[o]
        ci = curve[j]
        kind = table[ci, 0]
        if kind < 0 or kind == 1 and not arcs:
            return False, 0.0, 0.0, 0.0, -1, 0.0
        span = abs(param[j + 1] - param[j])
        t, x, y, dist = ray_root(table, ci, ox, oy, dx, dy, param[j], param[j + 1], side[j], side[j + 1],
                                 1e-13 * (span if span > 1.0 else 1.0), modes[0], NI, NF, INNER, ORIGIN, EVERY)
        if dist > tol and (not found or dist < bd):
            found, bd, bx, by, bc, bt = True, dist, x, y, ci, t
    return True, bd, bx, by, bc, bt


@_jit
def split_scan(rows, ox, oy, d1x, d1y, dx, dy, tol, mode_one, mode_many):
    """(dist, x, y, row) of the first crossing of the segment from (ox, oy)
    by (d1x, d1y) with the segments ``rows`` (a_x, a_y, (b − a)_x,
    (b − a)_y) beyond ``tol`` along the unit (dx, dy), or row −1: the
    crossing test of :func:`.rays._split_hit`, then its hits ``origin +
    t·d1``, their distances ``(hits − origin) @ direction`` (BLAS's
    rounding for one row or several) and the first of the nearest."""
    n = len(rows)
    ok = np.empty(n, dtype=np.int64)
    ts = np.empty(n)
    m = 0
    for k in range(n):
        ax, ay, d2x, d2y = rows[k, 0], rows[k, 1], rows[k, 2], rows[k, 3]
        den = d1x * d2y - d1y * d2x
        if not abs(den) >= 1e-300:
            continue
        wx, wy = ax - ox, ay - oy
        t = (wx * d2y - wy * d2x) / den
        if not (0 <= t and t <= 1):
            continue
        u = (wx * d1y - wy * d1x) / den
        if 0 <= u and u <= 1:
            ok[m] = k
            ts[m] = t
            m += 1
    mode = mode_one if m == 1 else mode_many
    best, bd, bx, by = -1, 0.0, 0.0, 0.0
    for j in range(m):
        hx, hy = ox + ts[j] * d1x, oy + ts[j] * d1y
        d = _dot2(hx - ox, hy - oy, dx, dy, mode)
        if d > tol and (best < 0 or d < bd):
            best, bd, bx, by = ok[j], d, hx, hy
    return bd, bx, by, best


@_jit
def nearest(points, px, py):
    """``row_norms(points − (px, py)).min()``: √(dx² + dy²) per row (numpy's
    norm along an axis of two), the least (NaN if any is NaN)."""
    best = np.inf
    for i in range(len(points)):
        dx, dy = points[i, 0] - px, points[i, 1] - py
        d = math.sqrt(dx * dx + dy * dy)
        if d != d:
            return d
        if d < best:
            best = d
    return best
