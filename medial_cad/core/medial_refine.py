"""Moving medial points onto the exact medial axis, many at once (used by
:mod:`.medial_graph` and :mod:`.medial_vertices`).

Every function works on flat arrays of points: the points of all medial
edges of a face together, or the touching candidates of all its junctions,
each tagged with the edge or vertex it belongs to where the iteration stops
per group.
"""

from __future__ import annotations

import math

import numpy as np

from . import jit
from .curve_table import ARC, LINE

TWO_PI = 2 * math.pi

__all__ = ["project", "project_pair", "distances", "refine_edges", "refine_junctions", "monotone",
           "nearer_across_convex"]


def project(b, points, samples):
    """Closest exact boundary points near each sample: (foot, curve, param,
    distance, unit direction from the point to the foot). A touching point
    never rounds a convex corner but does cross a concave one when the
    curve across it is nearer (clamped onto the corner, the circle would
    hold the other curve)."""
    K = jit.kernels(len(points))
    if K is not None and len(b.curve_table.others) == 0:
        samples = np.asarray(samples, dtype=np.int64).reshape(-1)
        points = np.asarray(points, dtype=float).reshape(-1, 2)
        kind, G = b.curve_table.packed
        prev_c, next_c = b._curve_neighbours
        return K.project_points(np.ascontiguousarray(points[:, 0]), np.ascontiguousarray(points[:, 1]),
                                b.curve[samples], b.param[samples], b.diagonal, kind, G, prev_c, next_c,
                                b._smooth_start | b._concave_start, b._kinked_start)
    foot, curve, param = b.closest(points, samples, across_concave=True)
    vec = foot - points
    dist = np.sqrt(vec[:, 0] * vec[:, 0] + vec[:, 1] * vec[:, 1])
    unit = vec / np.maximum(dist, 1e-300)[:, None]
    return foot, curve, param, dist, unit


def nearer_across_convex(b, points, curve, dist, tol, which=False):
    """(k,) whether a curve across a convex corner at either end of each
    touching point's curve ``curve`` (k,) is nearer to ``points`` (k, 2)
    than its distance ``dist`` (k,) by more than ``tol``: the circle then
    holds that curve, and the point is not on the axis of its touching
    points (a touching point never rounds a convex corner, so a point next
    to a flare whose samples lie across the corner refines onto the wrong
    curve). With ``which`` also the sample (k,) on that curve next to the
    corner (-1 where none is nearer)."""
    starts, ends = b._curve_end_corners
    prev_c, next_c = b._curve_neighbours
    convex = b.corners.convex
    K = jit.kernels(len(curve))
    if K is not None and len(b.curve_table.others) == 0:
        _, first, last, _ = b._sample_keys
        kind, G = b.curve_table.packed
        points = np.asarray(points, dtype=float)
        out, sample = K.nearer_across_convex(
            np.ascontiguousarray(points[:, 0]), np.ascontiguousarray(points[:, 1]),
            np.ascontiguousarray(curve, dtype=np.int64), np.ascontiguousarray(dist, dtype=float), float(tol),
            starts, ends, prev_c, next_c, np.ascontiguousarray(convex, dtype=bool), first, last, kind, G)
        return (out, sample) if which else out
    packed = b.curve_table.nurbs_packed if K is not None and len(b.curve_table.others) else None
    if packed is not None:  # lines and NURBS: in one kernel pass, the same arithmetic
        from . import _kernels_nurbs

        _, first, last, _ = b._sample_keys
        kind, G = b.curve_table.packed
        points = np.asarray(points, dtype=float)
        out, sample = _kernels_nurbs.nearer_across_convex(
            np.ascontiguousarray(points[:, 0]), np.ascontiguousarray(points[:, 1]),
            np.ascontiguousarray(curve, dtype=np.int64), np.ascontiguousarray(dist, dtype=float), float(tol),
            starts, ends, prev_c, next_c, np.ascontiguousarray(convex, dtype=bool), first, last, G,
            np.ascontiguousarray(b.curve_t0, dtype=float), np.ascontiguousarray(b.curve_t1, dtype=float), *packed)
        return (out, sample) if which else out
    out = np.zeros(len(curve), dtype=bool)
    rows, cand, hint = [], [], []
    for corner, neighbour, t_hint in ((starts, prev_c, b.curve_t1), (ends, next_c, b.curve_t0)):
        ci = corner[curve]
        r = np.nonzero(ci >= 0)[0]
        r = r[convex[ci[r]]]
        rows.append(r)
        cand.append(neighbour[curve[r]])
        hint.append(t_hint[neighbour[curve[r]]])
    n_start = len(rows[0])
    rows, cand, hint = np.concatenate(rows), np.concatenate(cand), np.concatenate(hint)
    sample = np.full(len(curve), -1, dtype=np.int64)
    if len(rows):
        table = b.curve_table
        p = points[rows]
        q = table.evaluate(cand, table.closest(p, cand, hint))
        d = np.sqrt((q[:, 0] - p[:, 0]) ** 2 + (q[:, 1] - p[:, 1]) ** 2)
        near = d < dist[rows] - tol
        out[rows[near]] = True
        if which:
            _, first, last, _ = b._sample_keys
            # the previous curve's last sample, or the next curve's first
            at = np.where(np.arange(len(rows)) < n_start, last[cand], first[cand])
            sample[rows[near]] = at[near]
    return (out, sample) if which else out


def _hint_free(b, samples_a, samples_b) -> np.ndarray:
    """Whether projecting from sample a or from sample b must give the same
    point: one curve, and a line or an arc short of a full circle (their
    closest points do not depend on where the search starts)."""
    table = b.curve_table
    ca, cb = b.curve[samples_a], b.curve[samples_b]
    kind = table.kind[ca]
    return (samples_a == samples_b) | ((ca == cb) & ((kind == LINE) | ((kind == ARC) & ~table.full[ca])))


def project_pair(b, points, hints, todo=None):
    """Project each point from both of its hint samples (k, 2) and keep the
    nearer foot (the first on a tie). ``todo``: the rows whose two hints may
    give different feet (default: from :func:`_hint_free`)."""
    r1 = project(b, points, hints[:, 0])
    if todo is None:
        todo = np.nonzero(~_hint_free(b, hints[:, 0], hints[:, 1]))[0]
    if len(todo) == 0:
        return r1
    r2 = project(b, points[todo], hints[todo, 1])
    pick = r2[3] < r1[3][todo]
    rows = todo[pick]
    out = []
    for x, y in zip(r1, r2):
        x = x.copy()
        x[rows] = y[pick]
        out.append(x)
    return tuple(out)


def distances(b, points, samples, signed=False):
    """Distance (k,) and unit direction (k, 2) from each point to its closest
    exact boundary point near each sample: :func:`project`'s, computed
    directly where the closest point is inside a line or an arc (the same
    numbers for lines; to rounding for arcs), by :func:`project` elsewhere.

    With ``signed`` also the side (k,): -1 where the point lies behind the
    line or arc of its closest point there (outside the face, which is on
    the left of every curve), else +1 (and +1 wherever :func:`project`
    answered)."""
    table = b.curve_table
    curve = b.curve[samples]
    kind = table.kind[curve]
    k = len(samples)
    vx, vy = np.empty(k), np.empty(k)
    side = np.ones(k) if signed else None
    slow = np.ones(k, dtype=bool)
    px, py = points[:, 0], points[:, 1]
    # next to a kinked smooth join the closest point may lie across it: project
    kink = b._kink_ends
    if kink.any():
        kind = np.where(kink[curve], -1, kind)
    lines = np.nonzero(kind == LINE)[0]
    if len(lines):
        c, x, y = curve[lines], px[lines], py[lines]
        ax, ay, bx, by = table.ax[c], table.ay[c], table.bx[c], table.by[c]
        t = ((x - ax) * bx + (y - ay) * by) / table.dd[c]
        inner = (t > 0.0) & (t < 1.0)
        rows = lines[inner]
        t, x, y = t[inner], x[inner], y[inner]
        vx[rows] = (ax[inner] + t * bx[inner]) - x
        vy[rows] = (ay[inner] + t * by[inner]) - y
        slow[rows] = False
        if signed:  # behind the line: the foot is to the point's left of travel
            side[rows[bx[inner] * vy[rows] - by[inner] * vx[rows] > 0.0]] = -1.0
    arcs = np.nonzero(kind == ARC)[0]
    if len(arcs):
        c, x, y = curve[arcs], px[arcs], py[arcs]
        ox, oy, sweep = table.ax[c], table.ay[c], table.sweep[c]
        rx, ry = x - ox, y - oy
        off = np.mod((np.arctan2(ry, rx) - table.start[c]) * np.copysign(1.0, sweep), TWO_PI)
        norm = np.sqrt(rx * rx + ry * ry)
        inner = (off > 0.0) & (off < np.abs(sweep)) & (norm > 0.0)
        rows = arcs[inner]
        scale = table.radius[c[inner]] / norm[inner] - 1.0
        vx[rows] = scale * rx[inner]
        vy[rows] = scale * ry[inner]
        slow[rows] = False
        if signed:  # the face is inside a counter-clockwise arc, outside a clockwise one
            side[rows[scale * sweep[inner] < 0.0]] = -1.0
    rest = np.nonzero(slow)[0]
    vx[rest] = 0.0
    vy[rest] = 0.0
    dist = np.sqrt(vx * vx + vy * vy)
    d = np.maximum(dist, 1e-300)
    unit = np.empty((k, 2))
    unit[:, 0] = vx / d
    unit[:, 1] = vy / d
    if len(rest):
        foot, crv, par, dist[rest], unit[rest] = project(b, points[rest], samples[rest])
        if signed:
            side[rest] = _side(table, points[rest], foot, crv, par)
    return (dist, unit, side) if signed else (dist, unit)


def _side(table, points, foot, curve, param) -> np.ndarray:
    """(k,) -1 where each point lies behind the line or arc of its closest
    point ``foot`` on ``curve`` at ``param`` (strictly inside the curve),
    else +1."""
    side = np.ones(len(curve))
    kind = table.kind[curve]
    if not (kind <= ARC).any():
        return side  # on other curves only (NURBS, ellipses): +1 throughout
    inner = (param > table.t0[curve]) & (param < table.t1[curve])
    vx, vy = foot[:, 0] - points[:, 0], foot[:, 1] - points[:, 1]
    r = np.nonzero(inner & (kind == LINE))[0]
    c = curve[r]
    side[r[table.bx[c] * vy[r] - table.by[c] * vx[r] > 0.0]] = -1.0
    r = np.nonzero(inner & (kind == ARC))[0]
    c = curve[r]
    rx, ry = points[r, 0] - table.ax[c], points[r, 1] - table.ay[c]
    outward = rx * vx[r] + ry * vy[r] > 0.0  # the foot lies further from the centre
    side[r[outward == (table.sweep[c] < 0.0)]] = -1.0
    return side


def signed_distances(b, points, samples):
    """:func:`distances` with ``signed``: (distance, unit, side)."""
    return distances(b, points, samples, signed=True)


def _both_sides(fn, b, points, left, right, two_l, two_r, at=-2):
    """``fn`` (:func:`distances` or :func:`project`) from the nearer of the
    two left hints and of the two right hints of each point, in one call;
    ``two_l``, ``two_r``: the rows whose two hints may differ; ``at``: the
    distance's place in ``fn``'s results. Returns (left results, right
    results), each as :func:`project_pair` would."""
    k = len(points)
    tl, tr = np.nonzero(two_l)[0], np.nonzero(two_r)[0]
    pts = np.concatenate([points, points, points[tl], points[tr]])
    hints = np.concatenate([left[:, 0], right[:, 0], left[tl, 1], right[tr, 1]])
    out = fn(b, pts, hints)
    dist = out[at]
    sides = []
    for first, todo, off in ((0, tl, 2 * k), (k, tr, 2 * k + len(tl))):
        best = first + np.arange(k)
        if len(todo):
            pick = dist[off:off + len(todo)] < dist[first + todo]
            best[todo[pick]] = off + np.nonzero(pick)[0]
        sides.append(tuple(x[best] for x in out))
    return sides


def refine_edges(b, c, left, right, group, n_groups):
    """Newton's method on d_left(c) - d_right(c) = 0 along u_left - u_right
    for medial points ``c`` (k, 2) with left and right hint samples (k, 2)
    each; a group (an edge) stops when every step of its points is below
    1e-13 of the diagonal (at most 8 steps). The distances are signed
    (negative behind a line or arc, :func:`distances`): a circumcentre
    outside the face (a thin flare sampled coarser than its width puts
    them there) sees both distances grow alike, and only their signs
    point it back inside.

    Returns the points, r_m, θ_m and the left and right touching points
    (foot, curve, param)."""
    K = jit.kernels(len(c))
    if K is not None:
        from .medial_refine_fast import refine_edges as fast

        return fast(K, b, c, left, right, group, n_groups)
    c = c.copy()
    tol = 1e-13 * b.diagonal
    rows = np.arange(len(c))
    two_l = ~_hint_free(b, left[:, 0], left[:, 1])
    two_r = ~_hint_free(b, right[:, 0], right[:, 1])
    for _ in range(8):
        if len(rows) == 0:
            break
        p = c[rows]
        (da, ua, sa), (db, ub, sb) = _both_sides(signed_distances, b, p, left[rows], right[rows],
                                                 two_l[rows], two_r[rows], at=0)
        if (sa < 0).any() or (sb < 0).any():
            da, ua, db, ub = sa * da, sa[:, None] * ua, sb * db, sb[:, None] * ub
        diff = ua - ub
        nn = diff[:, 0] * diff[:, 0] + diff[:, 1] * diff[:, 1]
        ok = nn > 1e-12
        step = np.where(ok[:, None], ((da - db) / np.where(ok, nn, 1.0))[:, None] * diff, 0.0)
        c[rows] = p + step
        big = ~(np.sqrt(step[:, 0] * step[:, 0] + step[:, 1] * step[:, 1]) <= tol)
        going = np.zeros(n_groups, dtype=bool)
        going[group[rows[big]]] = True
        rows = rows[going[group[rows]]]
    (fa, ca, pa, da, ua), (fb, cb, pb, db, ub) = _both_sides(project, b, c, left, right, two_l, two_r)
    angle = np.arccos(np.clip(ua[:, 0] * ub[:, 0] + ua[:, 1] * ub[:, 1], -1.0, 1.0))
    return c, 0.5 * (da + db), angle, (fa, ca, pa), (fb, cb, pb)


def refine_junctions(b, centre, radius, hint, group):
    """Gauss–Newton on d_i(c) = r for junctions: ``centre`` (J, 2) and
    ``radius`` (J,) the first guesses, ``hint`` (h,) samples of their
    touching candidates, ``group`` (h,) sorted, the junction of each.
    Junctions with fewer than three candidates keep their guess. Each stops
    when its step moves the centre by less than 1e-14 of the diagonal (at
    most 8 steps)."""
    centre = np.array(centre, dtype=float, copy=True).reshape(-1, 2)
    radius = np.array(radius, dtype=float, copy=True).reshape(-1)
    n = len(centre)
    count = np.bincount(group, minlength=n)
    active = count >= 3
    if active.any():
        first = np.concatenate([[0], np.cumsum(count)[:-1]])
        slot = np.arange(len(group)) - first[group]
        width = int(count.max())
        tol = 1e-14 * b.diagonal
        for _ in range(8):
            js = np.nonzero(active)[0]
            if len(js) == 0:
                break
            sel = np.nonzero(active[group])[0]
            g = group[sel]
            _, _, _, dist, unit = project(b, centre[g], hint[sel])
            local = np.searchsorted(js, g)
            J = np.zeros((len(js), width, 3))
            res = np.zeros((len(js), width))
            J[local, slot[sel], 0] = -unit[:, 0]
            J[local, slot[sel], 1] = -unit[:, 1]
            J[local, slot[sel], 2] = -1.0
            res[local, slot[sel]] = -(dist - radius[g])
            # least squares as np.linalg.lstsq(rcond=None) would solve it
            rcond = np.maximum(count[js], 3) * np.finfo(float).eps
            step = np.einsum("jkh,jh->jk", np.linalg.pinv(J, rcond=rcond), res)
            centre[js] += step[:, :2]
            radius[js] += step[:, 2]
            done = np.hypot(step[:, 0], step[:, 1]) < tol
            active[js[done]] = False
    return centre, radius


def monotone(b, fl, fr, offsets, fixed_ends) -> np.ndarray:
    """Keep points whose touching points advance consistently: going along
    an edge, right contacts move forward along the boundary and left
    contacts backward. A circumcentre that refines onto another part of the
    axis (near a junction or a tiny feature) breaks this and is dropped;
    checked from both ends, which are kept.

    ``fl``, ``fr`` are the (foot, curve, param) touching points of all edges
    one after the other, edge ``i`` at ``offsets[i]:offsets[i + 1]``;
    ``fixed_ends`` (E,) whether its end points are kept (open edges)."""
    n = len(fl[1])
    _, s = b.locate(np.concatenate([fl[1], fr[1]]), np.concatenate([fl[2], fr[2]]))
    sl, sr = s[:n], s[n:]
    ll, lr = b.curve_loop[fl[1]], b.curve_loop[fr[1]]
    tol = 1e-12 * b.diagonal
    lengths = b.loop_lengths
    keep = np.ones(len(sl), dtype=bool)
    if len(sl) < 2:
        return keep
    K = jit.kernels(len(sl))
    if K is not None:
        bad = K.monotone_bad(sl, sr, ll, lr, lengths, tol, np.asarray(offsets, dtype=np.int64))
    else:
        bad = _not_monotone(sl, sr, ll, lr, lengths, tol, offsets)
    sizes = np.diff(offsets)
    L = lengths.tolist()
    for e in np.nonzero(bad & (sizes >= 3))[0]:
        a, z = offsets[e], offsets[e + 1]
        keep[a:z] = _monotone_walk(sl[a:z].tolist(), sr[a:z].tolist(), ll[a:z].tolist(), lr[a:z].tolist(),
                                   L, tol, int(z - a), bool(fixed_ends[e]))
    return keep


def _not_monotone(sl, sr, ll, lr, lengths, tol, offsets) -> np.ndarray:
    """(E,) whether a step inside an edge breaks the order (see :func:`monotone`)."""
    i, j = np.arange(len(sl) - 1), np.arange(1, len(sl))
    len_l, len_r = lengths[ll[i]], lengths[lr[i]]
    back_l = np.mod(sl[i] - sl[j] + tol, len_l) - tol
    fwd_r = np.mod(sr[j] - sr[i] + tol, len_r) - tol
    ok = (ll[i] == ll[j]) & (lr[i] == lr[j]) & (back_l <= len_l / 2) & (fwd_r <= len_r / 2)
    bad = np.zeros(len(offsets) - 1, dtype=bool)
    edge_of = np.searchsorted(offsets, i, side="right") - 1
    # only steps inside one edge count
    inside = j < offsets[edge_of + 1]
    bad[edge_of[inside & ~ok]] = True
    return bad


def _monotone_walk(SL, SR, LL, LR, lengths, tol, n, ends_fixed) -> np.ndarray:
    """The slow path of :func:`monotone` for one edge: walk in plain floats."""
    def ok(i, j):
        if LL[i] != LL[j] or LR[i] != LR[j]:
            return False
        len_l, len_r = lengths[LL[i]], lengths[LR[i]]
        return ((SL[i] - SL[j] + tol) % len_l - tol <= len_l / 2
                and (SR[j] - SR[i] + tol) % len_r - tol <= len_r / 2)

    keep = np.ones(n, dtype=bool)
    last = 0
    for i in range(1, n - 1 if ends_fixed else n):
        if ok(last, i):
            last = i
        else:
            keep[i] = False
    if ends_fixed:
        nxt = n - 1
        for i in range(n - 2, 0, -1):
            if keep[i] and ok(i, nxt):
                nxt = i
            else:
                keep[i] = False
    return keep
