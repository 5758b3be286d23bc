"""Straight rays from a point of the face to the first boundary curve or
split they meet (step 2's candidate cuts, step 1's and step 4's
projections): the boundary's samples scanned for the chord crossings ahead,
the nearest refined on the exact curve (in one numba kernel call where the
kernels are in use, :mod:`._kernels_rays`), and the split segments' crossing
test."""

from __future__ import annotations

import functools

import numpy as np

from . import jit
from .block_pieces import _memo
from .geometry import Arc, Line
from .fastnum import grid

__all__ = ["ray_hit"]


def _curve_samples(boundary):
    """(curve index, param, point) of 129 samples per curve (the parameters
    ``np.linspace(t0, t1, 129)``, by :func:`.fastnum.grid`), cached per
    boundary."""
    memo = _memo(boundary)
    if "curve_samples" not in memo:
        cs, ts, ps = [], [], []
        for ci, crv in enumerate(boundary.curves):
            t = grid(crv.t0, crv.t1, 129)
            cs.append(np.full(len(t), ci))
            ts.append(t)
            ps.append(crv.evaluate(t))
        memo["curve_samples"] = (np.concatenate(cs), np.concatenate(ts), np.concatenate(ps))
    return memo["curve_samples"]


def _root(f, lo, hi, f_lo, f_hi, xtol):
    """A root of f in [lo, hi] where f changes sign (Illinois regula falsi)."""
    if f_lo == 0:
        return lo
    if f_hi == 0:
        return hi
    side = 0
    for _ in range(100):
        x = (lo * f_hi - hi * f_lo) / (f_hi - f_lo)
        fx = f(x)
        if fx == 0 or abs(hi - lo) < xtol:
            return x
        if np.sign(fx) == np.sign(f_lo):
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
            return x
    return x


def _same_curve(boundary):
    """Whether consecutive samples of :func:`_curve_samples` are on one curve."""
    memo = _memo(boundary)
    if "same_curve" not in memo:
        curve = _curve_samples(boundary)[0]
        memo["same_curve"] = curve[:-1] == curve[1:]
    return memo["same_curve"]


def _side_of(crv, origin, normal):
    """u -> ``float((crv.evaluate(u)[0] - origin) @ normal)``: for a line or
    an arc the point is made as their ``evaluate`` makes it (the same
    products and sums, on floats; the arc's cosine and sine by numpy on a
    one-point array, as there), without its array set-up."""
    if type(crv) is Line:
        (x0, y0), (dx, dy) = crv.p0.tolist(), (crv.p1 - crv.p0).tolist()

        def side(u):
            u = float(u)
            return float((np.array([x0 + u * dx, y0 + u * dy]) - origin) @ normal)
    elif type(crv) is Arc:
        (cx, cy), r, a0, sweep = crv.centre.tolist(), crv.radius, crv.start_angle, crv.sweep

        def side(u):
            a = np.array([a0 + sweep * float(u)])
            return float((np.array([cx + r * float(np.cos(a)[0]), cy + r * float(np.sin(a)[0])]) - origin) @ normal)
    else:
        def side(u):
            return float((crv.evaluate(u)[0] - origin) @ normal)
    return side


_NO_NURBS = (np.zeros((0, 9), dtype=np.int64), np.zeros((0, 3)), np.zeros(0), np.zeros(0), np.zeros((0, 1, 1)))


def _ray_curves(boundary):
    """(table, nurbs) for :func:`._kernels_rays.ray_cast`: per curve a row
    (0, x0, y0, dx, dy, 0) for a line (its p0 and p1 − p0), (1, cx, cy, r,
    start angle, sweep) for an arc, (2, m, 0, 0, 0, 0) for the packed NURBS
    curve m, (-1, 0, …) for any other curve; and the packed NURBS curves
    (NI, NF, INNER, ORIGIN, EVERY of the boundary's
    ``curve_table.nurbs_packed``, empty where it has none)."""
    packed = boundary.curve_table.nurbs_packed
    nurbs_of = packed[0].tolist() if packed is not None else [-1] * len(boundary.curves)
    rows = []
    for crv, m in zip(boundary.curves, nurbs_of):
        if type(crv) is Line:
            rows.append([0.0, *crv.p0.tolist(), *(crv.p1 - crv.p0).tolist(), 0.0])
        elif type(crv) is Arc:
            rows.append([1.0, *crv.centre.tolist(), crv.radius, crv.start_angle, crv.sweep])
        elif m >= 0:
            rows.append([2.0, float(m), 0.0, 0.0, 0.0, 0.0])
        else:
            rows.append([-1.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    return np.array(rows, dtype=float).reshape(-1, 6), packed[1:] if packed is not None else _NO_NURBS


@functools.lru_cache(maxsize=None)
def _arc_trig_is_numpys() -> bool:
    """Whether numba's cos and sin are numpy's on one-point arrays here
    (:func:`._kernels_ellipse.cos_sin_match_numpy`, and numpy's the same on
    one point as on many): an arc's side in the ray kernel needs both (and
    no atan2)."""
    from ._kernels_ellipse import cos_sin_match_numpy
    from .closest_rows import _ufuncs_row_independent

    return cos_sin_match_numpy() and _ufuncs_row_independent()


def _boundary_hit(boundary, origin, direction):
    """First hit of the ray with a boundary curve, (t, point, curve, param) or
    None; cached per boundary (step 2 shoots the same rays pass after pass).
    With the kernels in use (and the probes of :mod:`._kernels_rays` holding)
    the samples are scanned, and the roots on lines, arcs and NURBS curves
    found, compiled."""
    cache = _memo(boundary).setdefault("ray_hits", {})
    key = origin.tobytes() + direction.tobytes()
    if key in cache:
        return cache[key]
    curve, param, pts = _curve_samples(boundary)
    compiled = jit.kernels(len(pts))  # in use already: a ray's few thousand samples never load numba
    modes = compiled.dot_modes() if compiled is not None else None
    if modes is not None and min(modes[0], modes[1 if len(pts) == 1 else 2]) >= 0:
        best = _compiled_hit(compiled, modes, boundary, origin, direction)
    else:
        best = _numpy_hit(compiled, boundary, origin, direction)
    if len(cache) > 100_000:
        cache.clear()
    cache[key] = best
    return best


def _compiled_hit(compiled, modes, boundary, origin, direction):
    """:func:`_numpy_hit` by :func:`._kernels_rays.ray_cast` (``modes``: its
    dot products' rounding, :func:`._kernels_rays.dot_modes`), or by numpy
    where the kernel leaves the ray to it (equal chord estimates, a chord to
    refine on a curve the kernel does not evaluate)."""
    memo = _memo(boundary)
    if "ray_kernel_args" not in memo:  # what every ray hands the kernel, in one look-up
        curve, param, pts = _curve_samples(boundary)
        table, nurbs = _ray_curves(boundary)
        arcs = not (table[:, 0] == 1).any() or _arc_trig_is_numpys()
        memo["ray_kernel_args"] = (pts, curve, param, _same_curve(boundary), table, 1e-9 * boundary.diagonal,
                                   1e-2 * boundary.diagonal, arcs, nurbs)
    pts, curve, param, same, table, tol, reach, arcs, nurbs = memo["ray_kernel_args"]
    (ox, oy), (dx, dy) = origin.tolist(), direction.tolist()
    done, dist, px, py, ci, t = compiled.ray_cast(pts, curve, param, same, table, ox, oy, dx, dy, tol, reach, arcs,
                                                  modes, *nurbs)
    if not done:
        return _numpy_hit(compiled, boundary, origin, direction)
    return None if ci < 0 else (dist, np.array([px, py]), ci, np.float64(t))


def _numpy_hit(compiled, boundary, origin, direction):
    """The first hit of the ray with a boundary curve by numpy (with
    :func:`._kernels_pieces.chord_crossings` where ``compiled``): the chords
    of the samples it crosses, the nearest four refined in order."""
    best = None
    normal = np.array([-direction[1], direction[0]])
    curve, param, pts = _curve_samples(boundary)
    rel = pts - origin
    side = rel @ normal
    along = rel @ direction
    if compiled is not None:  # the same, in one pass
        k, approx = compiled.chord_crossings(side, along, _same_curve(boundary))
    else:
        # sign changes between consecutive samples of one curve, ahead of the origin
        sign = np.sign(side)
        k = np.nonzero((sign[:-1] * sign[1:] <= 0) & _same_curve(boundary)
                       & (np.maximum(along[:-1], along[1:]) > 0))[0]
        # chord estimates of the hit distance; only the nearest few are refined
        w = side[k] / np.where(side[k] == side[k + 1], 1.0, side[k] - side[k + 1])
        approx = along[k] + w * (along[k + 1] - along[k])
    tol = 1e-9 * boundary.diagonal
    order = np.argsort(np.where(approx > -tol, approx, np.inf))[:4]
    for j in k[order]:
        if best is not None and approx[np.searchsorted(k, j)] > best[0] + 1e-2 * boundary.diagonal:
            break  # chords are within the sampling sagitta of the curve: no nearer hit
        crv = boundary.curves[curve[j]]
        t = _root(_side_of(crv, origin, normal), param[j], param[j + 1],
                  side[j], side[j + 1], 1e-13 * max(1.0, abs(param[j + 1] - param[j])))
        p = crv.evaluate(t)[0]
        dist = float((p - origin) @ direction)
        if dist > tol and (best is None or dist < best[0]):
            best = (dist, p, int(curve[j]), t)
    return best


def _per_split_set(cache: dict, splits, make):
    """``make(splits)``, remembered for the last few sets of splits (kept
    with the splits, so their ids stay theirs): step 2 asks again for every
    pair of clusters, pass and ray."""
    key = tuple(id(sp) for sp in splits)
    if key not in cache:
        if len(cache) >= 8:
            cache.pop(next(iter(cache)))
        cache[key] = (tuple(splits), make(splits))
    return cache[key][1]


_SEGMENTS: dict = {}


def _segments(splits):
    """(start, end, owning split, segment index) of every split segment."""
    return _per_split_set(_SEGMENTS, splits, lambda sps: (
        np.concatenate([sp.points[:-1] for sp in sps]),
        np.concatenate([sp.points[1:] for sp in sps]),
        np.concatenate([np.full(len(sp.points) - 1, si) for si, sp in enumerate(sps)]),
        np.concatenate([np.arange(len(sp.points) - 1) for sp in sps])))


_COLUMNS: dict = {}


def _segment_rows(splits):
    """(per segment (a_x, a_y, (b − a)_x, (b − a)_y) as an (n, 4) array,
    owning split, segment index) of :func:`_segments`, remembered like it."""
    def make(sps):
        a, b, owner, segment = _segments(sps)
        return np.column_stack([a, b - a]), owner, segment

    return _per_split_set(_COLUMNS, splits, make)


def _split_hit(origin, direction, splits, far, tol):
    """First hit of the segment origin → origin + far·direction with a split:
    (t, point, split index, segment index) or None. The crossing test runs
    on plain floats, segment by segment (a few dozen: numpy's per-call cost
    was most of it), with the arithmetic numpy did element by element;
    compiled (:func:`._kernels_rays.split_scan`) where the kernels are in use
    and the probe of the distances' dot product holds."""
    if not splits:
        return None
    table, owner, segment = _segment_rows(splits)
    compiled = jit.kernels(len(table))
    modes = compiled.dot_modes() if compiled is not None else None
    if modes is not None and min(modes[1], modes[2]) >= 0:
        (ox, oy), (dx, dy) = origin.tolist(), direction.tolist()
        dist, hx, hy, i = compiled.split_scan(table, ox, oy, far * dx, far * dy, dx, dy, tol, modes[1], modes[2])
        if i < 0:
            return None
        return dist, np.array([hx, hy]), int(owner[i]), int(segment[i])
    d1 = far * direction
    d1x, d1y = float(d1[0]), float(d1[1])
    ox, oy = float(origin[0]), float(origin[1])
    ok, ts = [], []
    for k, (ax, ay, d2x, d2y) in enumerate(table.tolist()):
        den = d1x * d2y - d1y * d2x
        if not abs(den) >= 1e-300:  # parallel segments: no hit
            continue
        wx, wy = ax - ox, ay - oy
        t = (wx * d2y - wy * d2x) / den
        if not 0 <= t <= 1:
            continue
        u = (wx * d1y - wy * d1x) / den
        if 0 <= u <= 1:
            ok.append(k)
            ts.append(t)
    if not ok:
        return None
    hits = origin + np.array(ts)[:, None] * d1
    dist = (hits - origin) @ direction
    good = np.nonzero(dist > tol)[0]
    if not len(good):
        return None
    j = good[np.argmin(dist[good])]  # the first segment of the nearest (ties: split order)
    i = ok[j]
    return float(dist[j]), hits[j], int(owner[i]), int(segment[i])


def ray_hit(boundary, origin, direction, splits):
    """First hit of the ray origin + t·direction (t > 0) with the boundary or
    with a split: (t, point, ('boundary', curve, param) | ('split', index, segment))."""
    origin = np.ascontiguousarray(origin, float)
    direction = np.ascontiguousarray(direction, float)
    best = None
    hit = _boundary_hit(boundary, origin, direction)
    if hit is not None:
        best = (hit[0], hit[1].copy(), ("boundary", hit[2], hit[3]))
    hit = _split_hit(origin, direction, splits, 4 * boundary.diagonal, 1e-9 * boundary.diagonal)
    if hit is not None and (best is None or hit[0] < best[0]):
        best = (hit[0], hit[1], ("split", hit[2], hit[3]))
    return best
