"""Cut primitives of the decomposition: straight projections, pairs of
medial radii placed on the exact medial axis, and the guards that keep a new
cut from crossing or crowding earlier splits."""

from __future__ import annotations

import functools
import math
import weakref

import numpy as np

from . import jit
from .block_pieces import _memo
from .blocks import Split
from .closest_rows import closest_among_many
from .crossfield import QUARTER
from .geometry import Arc, Line
from .switches import medial_point
from .fastnum import grid, row_norms

__all__ = ["ray_hit", "segment_hit", "wedge", "arms", "foot_directions", "medial_pair", "crosses_any", "clear_of",
           "clear_mask", "split_lines", "split_shapes", "cut_at", "sample_cut", "straightest_cut"]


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
    (:func:`._kernels_ellipse.trig_matches_numpy`, and numpy's the same on
    one point as on many): an arc's side in the ray kernel needs both."""
    from ._kernels_ellipse import trig_matches_numpy
    from .closest_rows import _ufuncs_row_independent

    return trig_matches_numpy() and _ufuncs_row_independent()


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


def segment_hit(p, q, a, b):
    d1, d2 = q - p, b - a
    den = d1[0] * d2[1] - d1[1] * d2[0]
    if abs(den) < 1e-300:
        return None
    w = a - p
    t = (w[0] * d2[1] - w[1] * d2[0]) / den
    u = (w[0] * d1[1] - w[1] * d1[0]) / den
    if 0 <= t <= 1 and 0 <= u <= 1:
        return p + t * d1
    return None


def wedge(boundary, k):
    """(a_out, sweep) of corner k: the face lies counter-clockwise from the
    outgoing tangent's angle a_out through ``sweep`` to the reversed
    incoming tangent."""
    b = boundary
    s = b.corners.sample[k]
    prev_c, _ = b._curve_neighbours
    incoming = b.curves[prev_c[b.curve[s]]]
    t_in = incoming.tangent(incoming.t1)[0]
    t_out = b.tangents[s]
    a_in = math.atan2(-t_in[1], -t_in[0])
    a_out = math.atan2(t_out[1], t_out[0])
    return a_out, (a_in - a_out) % (2 * math.pi)


def arms(boundary, k):
    """Cross arms into the face at corner k, best first."""
    b = boundary
    a_out, sweep = wedge(b, k)
    bisector = a_out + sweep / 2  # interior bisector: from the corner into the face
    n_c = int(b.corners.n_c[k])
    if n_c % 2 == 1:
        offsets = [-QUARTER / 2, QUARTER / 2] if n_c == 3 else [-QUARTER / 2 + j * QUARTER for j in range(n_c)]
    else:
        offsets = sorted([j * QUARTER for j in range(-(n_c // 2) + 1, n_c // 2)], key=abs)
    arms = []
    for off in offsets:
        a = bisector + off
        rel = (a - a_out) % (2 * math.pi)
        if 1e-6 < rel < sweep - 1e-6:  # strictly inside the face's wedge
            arms.append(np.array([math.cos(a), math.sin(a)]))
    return arms


def foot_directions(boundary, k, splits, reach):
    """Unit directions from corner k to the feet of its perpendiculars on
    earlier splits' segments and on the face's straight edges (interior
    feet only, not on the corner's own edges), strictly inside the corner's
    wedge and within ``reach`` (radians) of one of its cross arms; with the
    angle to that arm, nearest the arms first. A cut along one meets its
    target square where the arm itself would meet it too obliquely."""
    from .geometry import Line

    b = boundary
    v = b.corners.position[k]
    a_out, sweep = wedge(b, k)
    arm_angles = [math.atan2(d[1], d[0]) for d in arms(b, k)]
    segments = [(sp.points[j], sp.points[j + 1]) for sp in splits for j in range(len(sp.points) - 1)]
    segments += [(c.p0, c.p1) for c in b.curves if isinstance(c, Line)]
    out = []
    tol = 1e-9 * b.diagonal
    for a, c in segments:
        ac = c - a
        length2 = float(ac @ ac)
        if length2 <= tol * tol:
            continue
        u = float((v - a) @ ac) / length2
        if not 0.02 < u < 0.98:
            continue  # the foot near an end of the segment: a corner, not a side
        foot = a + u * ac
        gap = float(np.linalg.norm(foot - v))
        if gap <= 1e-6 * b.diagonal:
            continue  # the corner's own edge (or a split through it)
        ang = math.atan2(foot[1] - v[1], foot[0] - v[0])
        rel = (ang - a_out) % (2 * math.pi)
        if not 1e-6 < rel < sweep - 1e-6:
            continue
        off = min(abs((ang - arm + math.pi) % (2 * math.pi) - math.pi) for arm in arm_angles) if arm_angles \
            else math.inf
        if off <= reach:
            out.append((off, np.array([math.cos(ang), math.sin(ang)])))
    out.sort(key=lambda o: o[0])
    return out


def medial_pair(singularities, k, direction):
    """A pair of medial radii from concave corner k along ``direction``:
    (split points, other end (curve, param), θ_m at the kink, other end is a concave corner)."""
    axis = singularities.medial_axis
    b = axis.boundary
    v = b.corners.position[k]
    best = None
    for e in axis.edges:
        for side, other in ((e.left, e.right), (e.right, e.left)):
            idx = np.nonzero(side.corner == k)[0]
            if len(idx) < 2:
                continue
            rel = e.points[idx] - v
            ang = np.arctan2(rel[:, 1], rel[:, 0])
            f = np.mod(ang - math.atan2(direction[1], direction[0]) + math.pi, 2 * math.pi) - math.pi
            for j in range(len(idx) - 1):
                if idx[j + 1] != idx[j] + 1 or np.sign(f[j]) == np.sign(f[j + 1]) and f[j] != 0:
                    continue
                if abs(f[j]) > 0.5 or abs(f[j + 1]) > 0.5:
                    continue
                i0 = idx[j]
                hint = (other.curve[i0:i0 + 2], other.param[i0:i0 + 2])
                q, foot, curve, param = _on_ray(b, v, direction, hint, float(np.linalg.norm(rel[j])),
                                                float(np.linalg.norm(rel[j + 1])))
                if q is None:
                    continue
                u1, u2 = v - q, foot - q
                theta = math.acos(max(-1.0, min(1.0, float(u1 @ u2) / (np.linalg.norm(u1) * np.linalg.norm(u2)))))
                corner = int(b.corner_at([curve], [param])[0])
                far_concave = corner >= 0 and not b.corners.convex[corner]
                cand = (np.array([v, q, foot]), (curve, param), theta, far_concave)
                if best is None or abs(theta - math.pi) < abs(best[2] - math.pi):
                    best = cand
    return best


def _on_ray(b, v, d, hint, t_lo, t_hi):
    """The medial point on the ray v + t d: |q − v| equals the distance to the other side."""
    seen = {}

    def gap(t):  # remembered: the root's last step is asked for again below
        if t not in seen:
            foot, curve, param, dist = closest_among_many(b, v + t * d, (hint,))[0]
            seen[t] = (t - dist, (dist, foot, curve, param))
        return seen[t]

    lo, hi = min(t_lo, t_hi) * 0.5, max(t_lo, t_hi) * 2 + 1e-12
    g_lo, _ = gap(lo)
    g_hi, _ = gap(hi)
    if np.sign(g_lo) == np.sign(g_hi):
        return None, None, None, None
    # the gap is continuous in t: regula falsi, not 80 bisections
    t = _root(lambda x: float(gap(x)[0]), lo, hi, float(g_lo), float(g_hi), 1e-13 * max(hi, 1e-300))
    _, (dist, foot, curve, param) = gap(t)
    return v + t * d, foot, curve, param


def crosses_any(splits, points) -> bool:
    """Whether a polyline meets an earlier split anywhere but at its own ends."""
    import shapely

    line = shapely.LineString(points)
    ends = shapely.MultiPoint([points[0], points[-1]]).buffer(1e-9 * max(line.length, 1e-300))
    return any(not shapely.LineString(sp.points).intersection(line).difference(ends).is_empty
               for sp in splits)


def clear_of(splits, e, i, margin=0.5) -> bool:
    """Whether the medial-radius pair at edge point i can be a cut: an inner
    point of the edge with two distinct touching points, ``margin`` × r_m
    away from every earlier split (no crossing, no sliver block).
    ``splits`` may also be their union, made once by :func:`split_lines`."""
    import shapely

    if not 0 < i < len(e.points) - 1 or np.linalg.norm(e.left.points[i] - e.right.points[i]) <= 1e-3 * e.radius[i]:
        return False  # an end of the edge, or a point whose radii collapse (near a tip)
    lines = splits if isinstance(splits, shapely.Geometry) else split_lines(splits)
    if lines is None:
        return True
    cut = shapely.LineString([e.left.points[i], e.points[i], e.right.points[i]])
    return bool(shapely.distance(cut, lines) >= margin * e.radius[i])


def clear_mask(lines, e, idx, margin=0.5) -> np.ndarray:
    """:func:`clear_of` for several points ``idx`` of one edge at once
    (``lines`` from :func:`split_lines`)."""
    import shapely

    idx = np.asarray(idx, dtype=np.int64)
    ok = (idx > 0) & (idx < len(e.points) - 1)
    ok[ok] = row_norms(e.left.points[idx[ok]] - e.right.points[idx[ok]]) > 1e-3 * e.radius[idx[ok]]
    if lines is None or not ok.any():
        return ok
    j = idx[ok]
    cuts = shapely.linestrings(np.stack([e.left.points[j], e.points[j], e.right.points[j]], axis=1))
    ok[ok] = shapely.distance(cuts, lines) >= margin * e.radius[j]
    return ok


_SHAPES: dict = {}


def split_shapes(splits) -> tuple:
    """(:func:`split_lines` of the splits, an object array of one LineString
    per split), remembered for the last few sets of splits."""
    import shapely

    return _per_split_set(_SHAPES, splits, lambda sps: (
        split_lines(sps), np.array([shapely.LineString(sp.points) for sp in sps], dtype=object)))


def split_lines(splits):
    """The splits as one shapely MultiLineString (None for no splits)."""
    import shapely

    return shapely.MultiLineString([sp.points for sp in splits]) if splits else None


def sample_cut(e, i, kind):
    """The pair of medial radii at edge point i as it stands (the edge's
    points and touching points are already refined on the exact curves),
    and its medial angle."""
    return (Split(np.array([e.left.points[i], e.points[i], e.right.points[i]]),
                  (int(e.left.curve[i]), float(e.left.param[i])),
                  (int(e.right.curve[i]), float(e.right.param[i])), kind), float(e.medial_angle[i]))


def cut_at(b, cross, e, i, f, kind):
    """The pair of medial radii at fraction f between edge points i and i + 1
    (on the exact axis), and its medial angle."""
    j = min(i, len(e.points) - 2)
    guess = e.points[j] + f * (e.points[j + 1] - e.points[j])
    hint_l = (e.left.curve[j:j + 2], e.left.param[j:j + 2])
    hint_r = (e.right.curve[j:j + 2], e.right.param[j:j + 2])
    point = medial_point(b, guess, hint_l, hint_r)
    (fl, cl, tl, _), (fr, cr, tr, _) = closest_among_many(b, point, (hint_l, hint_r))
    u, w = fl - point, fr - point
    theta = math.acos(max(-1.0, min(1.0, float(u @ w) / max(np.linalg.norm(u) * np.linalg.norm(w), 1e-300))))
    return Split(np.array([fl, point, fr]), (cl, tl), (cr, tr), kind), theta


_STRAIGHTEST: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()


def straightest_cut(b, cross, e, i, kind):
    """:func:`_straightest_cut`, remembered per medial edge: step 2's passes
    and iterations refine the same path points again and again (the result
    depends on the exact axis and the cross field, never on the splits)."""
    memo = _STRAIGHTEST.setdefault(e, {})
    key = (int(i), kind, id(b), id(cross))
    if key not in memo:  # b and cross kept alive with it: their ids stay theirs
        memo[key] = (b, cross, _straightest_cut(b, cross, e, i, kind))
    return memo[key][2]


def _straightest_cut(b, cross, e, i, kind):
    """Refine a cut near edge point i to where θ_m is largest over the two
    neighbouring segments of the exact axis: successive parabolic
    interpolation started from the edge's own samples (where θ_m is already
    exact), a golden-section step whenever the parabola is no help."""
    # climb the edge's samples to the largest θ_m near i (staying off the
    # edge's end points: vertices, flare tips), then bracket it
    theta_m = e.medial_angle
    top = min(max(i, 1), len(e.points) - 2)
    while top + 1 <= len(e.points) - 2 and theta_m[top + 1] > theta_m[top]:
        top += 1
    while top - 1 >= 1 and theta_m[top - 1] > theta_m[top]:
        top -= 1
    i = top
    if math.pi - theta_m[i] <= 1e-9:  # already straight: nothing to refine
        return sample_cut(e, i, kind)[0]
    lo_i = max(i - 1, 1)
    span = min(i + 1, len(e.points) - 2) - lo_i  # segments covered
    if span < 1:
        return cut_at(b, cross, e, i, 0.0, kind)[0]

    cache = {}

    def theta(x):  # x in [0, span]: segment lo_i + floor(x), fraction
        if x not in cache:
            seg = min(int(x), span - 1)
            cache[x] = cut_at(b, cross, e, lo_i + seg, x - seg, kind)
        return cache[x][1]

    # bracket (a, m, c) with θ(m) >= θ(a), θ(c), from the samples
    xs = np.arange(span + 1, dtype=float)
    ts = e.medial_angle[lo_i:lo_i + span + 1]
    k = int(np.argmax(ts))
    if k == 0 or k == span:  # the largest sample at an end of the window: that sample
        return sample_cut(e, lo_i + k, kind)[0]
    a, m, c = xs[k - 1], xs[k], xs[k + 1]
    ta, tm, tc = theta(a), theta(m), theta(c)
    golden = (3 - math.sqrt(5)) / 2
    for _ in range(12):
        if c - a < 1e-6:
            break
        num = (m - a) ** 2 * (tm - tc) - (m - c) ** 2 * (tm - ta)
        den = (m - a) * (tm - tc) - (m - c) * (tm - ta)
        x = m - 0.5 * num / den if abs(den) > 1e-300 else None
        if x is None or not a < x < c or abs(x - m) < 1e-12:
            x = m + golden * (c - m) if c - m > m - a else m - golden * (m - a)
        tx = theta(x)
        if tx >= tm:
            if x > m:
                a, ta = m, tm
            else:
                c, tc = m, tm
            m, tm = x, tx
        elif x > m:
            c, tc = x, tx
        else:
            a, ta = x, tx
        if abs(tx - tm) < 1e-15 and abs(x - m) < 1e-9:
            break
    best = cache.get(m) or cut_at(b, cross, e, lo_i + min(int(m), span - 1), m - min(int(m), span - 1), kind)
    best = best[0]
    if np.linalg.norm(best.points[0] - best.points[-1]) <= 1e-3 * np.linalg.norm(best.points[1] - best.points[0]):
        return cut_at(b, cross, e, i, 0.0, kind)[0]  # refined onto a collapsing pair: keep the sample
    return best
