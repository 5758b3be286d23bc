"""Cut primitives of the decomposition: the cross arms and foot directions
of corners, pairs of medial radii placed on the exact medial axis, and the
guards that keep a new cut from crossing or crowding earlier splits
(straight rays are :mod:`.rays`)."""

from __future__ import annotations

import math
import weakref

import numpy as np

from .blocks import Split
from .closest_rows import closest_among_many
from .crossfield import QUARTER
from .rays import _per_split_set, _root
from .switches import medial_point
from .fastnum import row_norms

__all__ = ["segment_hit", "wedge", "arms", "foot_directions", "medial_pair", "crosses_any", "clear_of",
           "clear_mask", "split_lines", "split_shapes", "cut_at", "sample_cut", "straightest_cut"]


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

    if not splits:
        return False
    line = shapely.LineString(points)
    # only the splits the polyline meets at all can meet it beyond its ends
    # (the exact predicate, on the remembered LineStrings, all at once)
    shapes = split_shapes(splits)[1]
    meets = np.nonzero(shapely.intersects(shapes, line))[0]
    if not len(meets):
        return False
    ends = shapely.MultiPoint([points[0], points[-1]]).buffer(1e-9 * max(line.length, 1e-300))
    return any(not shapes[i].intersection(line).difference(ends).is_empty for i in meets.tolist())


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
