"""Medial vertices from clusters of triangles (used by :mod:`.medial_graph`):
junctions, finite contacts, flare ends and curvature contacts."""

from __future__ import annotations

import math

import numpy as np

from .medial import Contacts, MedialVertex, VertexKind
from .medial_refine import nearer_across_convex, project, refine_junctions

__all__ = ["FINITE_EXTENT", "make_vertices", "max_gap_complement", "contact_range_ends"]

FINITE_EXTENT = 1e-3  # radians of hugging arc that make a finite contact


def make_vertices(bd, clusters, mean_c, sides) -> list:
    """The vertex of every cluster in ``clusters`` (sorted), or None for a
    spurious one (a curvature end on a line: its branch is pruned).
    ``sides`` (2L, 2): left and right sample of every half-link."""
    b = bd.b
    deg, finite = bd.cdeg[clusters], bd.extent[clusters] > FINITE_EXTENT
    # the triangles of each of these clusters, in increasing order
    wanted = np.zeros(bd.n_clusters, dtype=bool)
    wanted[clusters] = True
    tris = np.nonzero(wanted[bd.label])[0]
    order = tris[np.argsort(bd.label[tris], kind="stable")]
    lo = np.searchsorted(bd.label[order], clusters, side="left")
    hi = np.searchsorted(bd.label[order], clusters, side="right")
    out = [None] * len(clusters)
    junction = []
    for i, c in enumerate(clusters.tolist()):
        members = order[lo[i]:hi[i]]
        if finite[i]:
            out[i] = _finite_vertex(bd, c, members, mean_c[c])
        elif deg[i] == 1 and bd.ear_corner[c] >= 0:
            ci = int(bd.ear_corner[c])
            s = b.corners.sample[ci]
            cont = Contacts(b.points[[s]], b.curve[[s]], b.param[[s]], np.array([ci]))
            out[i] = MedialVertex(b.points[s].copy(), 0.0, VertexKind.FLARE_END,
                                  float(math.pi - b.corners.angle[ci]), cont, ci)
        elif deg[i] == 1:
            out[i] = _curvature_vertex(bd, np.unique(bd.T[members].ravel()))
        else:
            junction.append(i)
    if junction:
        for i, v in zip(junction, _junctions(bd, clusters[junction], mean_c, sides, order, lo[junction],
                                             hi[junction])):
            out[i] = v
    return out


def _junctions(bd, clusters, mean_c, sides, order, lo, hi) -> list:
    """Junctions: Gauss–Newton on d_i(c) = r over each one's distinct contacts."""
    b = bd.b
    n = len(b.points)
    nj = len(clusters)
    where = np.full(bd.n_clusters, -1, dtype=np.int64)
    where[clusters] = np.arange(nj)
    # touching candidates: the samples of its triangles and of its links
    tris = np.concatenate([order[a:z] for a, z in zip(lo.tolist(), hi.tolist())])
    tri_j = where[bd.label[tris]]
    tail = bd.links.ravel()
    out_h = np.nonzero(where[tail] >= 0)[0]
    js = np.concatenate([np.repeat(tri_j, 3), np.repeat(where[tail[out_h]], 2)])
    ss = np.concatenate([bd.T[tris].ravel(), sides[out_h].ravel()])
    key = np.unique(js * n + ss)
    group, hint = key // n, key % n
    centre = mean_c[clusters]
    foot, _, _, dist, _ = project(b, centre[group], hint)
    start = np.searchsorted(group, np.arange(nj + 1))
    keep_rows, r_first = [], np.zeros(nj)
    for j in range(nj):
        a, z = start[j], start[j + 1]
        d = dist[a:z]
        fj = foot[a:z].tolist()
        dl = d.tolist()
        r0 = _median(dl) if dl and not any(x != x for x in dl) else float(np.median(d))
        keep = []
        for i in np.argsort(d).tolist():
            if dl[i] > r0 * 1.5 + 1e-9 * bd.diag:
                continue
            fx, fy = fj[i]
            if all(math.hypot(fx - fj[k][0], fy - fj[k][1]) > 1e-6 * r0 for k in keep):
                keep.append(i)
        keep_rows.extend(a + k for k in keep)
        r_first[j] = float(np.mean(d[keep])) if keep else r0
    rows = np.asarray(keep_rows, dtype=np.int64)
    group, hint = group[rows], hint[rows]
    centre, _ = refine_junctions(b, centre, r_first, hint, group)
    foot, crv, par, dist, unit = project(b, centre[group], hint)
    # a touching point never rounds a convex corner: where the curve across
    # one is nearer than a touching point, the circle holds it and that
    # curve is the contact (its samples missed the corner's flare); solve
    # those junctions again with it
    radius = np.bincount(group, weights=dist, minlength=nj) / np.maximum(np.bincount(group, minlength=nj), 1)
    near, other = nearer_across_convex(b, centre[group], crv, radius[group], 1e-9 * bd.diag, which=True)
    if near.any():
        hint = np.where(near, other, hint)
        js = np.unique(group[near])
        sub = np.nonzero(np.isin(group, js))[0]
        centre[js], _ = refine_junctions(b, centre[js], radius[js], hint[sub], np.searchsorted(js, group[sub]))
        foot, crv, par, dist, unit = project(b, centre[group], hint)
    cont = bd.contacts(foot, crv, par)
    angles = np.arctan2(unit[:, 1], unit[:, 0])
    start = np.searchsorted(group, np.arange(nj + 1))
    out = []
    for j in range(nj):
        a, z = start[j], start[j + 1]
        out.append(MedialVertex(centre[j].copy(), float(np.mean(dist[a:z])), VertexKind.JUNCTION,
                                max_gap_complement(angles[a:z]), cont[a:z]))
    return out


def _median(values: list) -> float:
    """``np.median`` of a non-empty list of floats without NaN: the middle
    value, or the mean of the middle two (their sum halved, as np.mean
    gives it)."""
    v = sorted(values)
    m = len(v) // 2
    return v[m] if len(v) % 2 else (v[m - 1] + v[m]) / 2.0


def _finite_vertex(bd, cluster, members, centre):
    b = bd.b
    segs = np.unique(bd.hug_segs[bd.label[bd.hug_tris] == cluster])
    curves = np.unique(b.curve[segs])
    arcs = [b.curves[c] for c in curves if b.curves[c].kind == "arc"]
    if arcs:
        # the exact arc: its centre, and the whole of every arc concentric with it
        centre, radius = arcs[0].centre, arcs[0].radius
        on_circle = [c for c in curves if b.curves[c].kind == "arc"
                     and np.hypot(*(b.curves[c].centre - centre)) <= 1e-9 * bd.diag
                     and abs(b.curves[c].radius - radius) <= 1e-9 * bd.diag]
        rest = segs[~np.isin(b.curve[segs], on_circle)]
        extent = (sum(b.curves[c].length for c in on_circle) + bd.seg_len[rest].sum()) / radius
    else:
        radius = float(np.mean(bd.R[members]))
        extent = bd.extent[cluster]
    cont = bd.contacts(b.points[segs], b.curve[segs], b.param[segs])
    return MedialVertex(np.asarray(centre, float), float(radius), VertexKind.FINITE_CONTACT,
                        float(min(extent, 2 * math.pi)), cont)


def max_gap_complement(angles) -> float:
    """Largest angle between two touching directions (θ_m of the widest pair)."""
    angles = np.asarray(angles, dtype=float)
    if len(angles) < 2:
        return 0.0
    d = np.abs(np.mod(angles[None, :] - angles[:, None] + math.pi, 2 * math.pi) - math.pi)
    return max(0.0, float(d.max()))


def _curvature_vertex(bd, samples):
    """The end of a branch inside a smooth curve: its centre of curvature at
    the curvature maximum (θ_m = 0)."""
    b = bd.b
    best = None
    for s in samples:
        crv = b.curves[b.curve[s]]
        if crv.kind == "line":
            continue
        k = float(crv.curvature(b.param[s])[0])
        if best is None or k > best[0]:
            best = (k, s)
    if best is None or best[0] <= 0:
        return None  # no curvature maximum: a branch made by sampling, pruned
    s = best[1]
    crv = b.curves[b.curve[s]]
    window = 4 * (crv.t1 - crv.t0) * max(b.spacing / max(crv.length, 1e-300), 1e-6)
    lo, hi = max(crv.t0, b.param[s] - window), min(crv.t1, b.param[s] + window)
    t = _minimize_bounded(lambda t: -float(crv.curvature(t)[0]), lo, hi, 1e-12 * (crv.t1 - crv.t0))
    kappa = float(crv.curvature(t)[0])
    p = crv.evaluate(t)[0]
    tan = crv.tangent(t)[0]
    normal = np.array([-tan[1], tan[0]])
    cont = bd.contacts(p[None], np.array([b.curve[s]]), np.array([t]))
    return MedialVertex(p + normal / kappa, 1.0 / kappa, VertexKind.CURVATURE_CONTACT, 0.0, cont)


def _minimize_bounded(func, x1, x2, xatol, maxfun=500) -> float:
    """``scipy.optimize.minimize_scalar(func, bounds=(x1, x2), method="bounded",
    options={"xatol": xatol}).x`` as a float: the same steps of Brent's
    method (scipy 1.17's ``_minimize_scalar_bounded``, the same operations on
    plain floats instead of numpy scalars: equal values) without its
    per-step overheads, which cost more than the curvature evaluations."""
    if not (math.isfinite(x1) and math.isfinite(x2)):
        raise ValueError("Optimization bounds must be finite scalars.")
    if x1 > x2:
        raise ValueError("The lower bound exceeds the upper bound.")

    def sign1(v):  # np.sign(v) + (v == 0)
        return v if v != v else (-1.0 if v < 0 else 1.0)

    sqrt_eps = math.sqrt(2.2e-16)
    golden_mean = 0.5 * (3.0 - math.sqrt(5.0))
    a, b = x1, x2
    fulc = a + golden_mean * (b - a)
    nfc, xf = fulc, fulc
    rat = e = 0.0
    x = xf
    fx = func(x)
    num = 1
    ffulc = fnfc = fx
    xm = 0.5 * (a + b)
    tol1 = sqrt_eps * abs(xf) + xatol / 3.0
    tol2 = 2.0 * tol1
    while abs(xf - xm) > (tol2 - 0.5 * (b - a)):
        golden = 1
        if abs(e) > tol1:  # parabolic fit
            golden = 0
            r = (xf - nfc) * (fx - ffulc)
            q = (xf - fulc) * (fx - fnfc)
            p = (xf - fulc) * q - (xf - nfc) * r
            q = 2.0 * (q - r)
            if q > 0.0:
                p = -p
            q = abs(q)
            r = e
            e = rat
            if (abs(p) < abs(0.5 * q * r)) and (p > q * (a - xf)) and (p < q * (b - xf)):
                rat = (p + 0.0) / q
                x = xf + rat
                if ((x - a) < tol2) or ((b - x) < tol2):
                    rat = tol1 * sign1(xm - xf)
            else:
                golden = 1
        if golden:
            e = a - xf if xf >= xm else b - xf
            rat = golden_mean * e
        ar = abs(rat)
        x = xf + sign1(rat) * (ar if (ar != ar or ar >= tol1) else tol1)  # np.maximum keeps NaN
        fu = func(x)
        num += 1
        if fu <= fx:
            if x >= xf:
                a = xf
            else:
                b = xf
            fulc, ffulc = nfc, fnfc
            nfc, fnfc = xf, fx
            xf, fx = x, fu
        else:
            if x < xf:
                a = x
            else:
                b = x
            if (fu <= fnfc) or (nfc == xf):
                fulc, ffulc = nfc, fnfc
                nfc, fnfc = x, fu
            elif (fu <= ffulc) or (fulc == xf) or (fulc == nfc):
                fulc, ffulc = x, fu
        xm = 0.5 * (a + b)
        tol1 = sqrt_eps * abs(xf) + xatol / 3.0
        tol2 = 2.0 * tol1
        if num >= maxfun:
            break
    return float(xf)


def contact_range_ends(b, v, left_sample, right_sample, near=None):
    """The touching points of an edge's end at a finite-contact vertex: the
    two ends of the boundary range the circle touches (projecting the centre
    is no use there: every point of the concentric arc is closest). The
    sampled range is extended to the end of a concentric arc it lies on.
    The edge's left and right touching points run into the ends on their
    own sides: each side takes the end nearer its neighbouring touching point
    (``near``), or else its link sample."""
    _, s = b.locate(v.contacts.curve, v.contacts.param)
    loop = int(b.curve_loop[v.contacts.curve[0]])
    length = b.loop_lengths[loop]
    order = np.argsort(s)
    gaps = np.diff(np.concatenate([s[order], [s[order[0]] + length]]))
    j = int(np.argmax(gaps))  # the range runs forward from order[j + 1] round to order[j]
    ends = []
    for k, forward in ((order[(j + 1) % len(order)], False), (order[j], True)):
        c, t = int(v.contacts.curve[k]), float(v.contacts.param[k])
        crv = b.curves[c]
        if crv.kind == "arc" and np.linalg.norm(np.asarray(crv.centre) - v.position) <= 1e-6 * b.diagonal \
                and abs(crv.radius - v.radius) <= 1e-6 * max(v.radius, 1e-300):
            t = crv.t1 if forward else crv.t0
        ends.append((crv.evaluate(t)[0], c, t))
    if near is None:
        near = (b.points[left_sample], b.points[right_sample])
    straight = np.linalg.norm(ends[0][0] - near[0]) + np.linalg.norm(ends[1][0] - near[1])
    crossed = np.linalg.norm(ends[1][0] - near[0]) + np.linalg.norm(ends[0][0] - near[1])
    left, right = (ends[0], ends[1]) if straight <= crossed else (ends[1], ends[0])
    pack = lambda e: (e[0][None], np.array([e[1]], np.int64), np.array([e[2]]))  # noqa: E731
    return pack(left), pack(right)
