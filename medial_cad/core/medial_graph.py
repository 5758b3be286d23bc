"""From clusters of triangles to medial vertices and edges (used by
:func:`medial_cad.core.medial.medial_axis`)."""

from __future__ import annotations

import math

import numpy as np

from .graphs import components
from .medial import Contacts, MedialEdge, MedialVertex, VertexKind

FINITE_EXTENT = 1e-3  # radians of hugging arc that make a finite contact


def _link_sides(bd, k, from_cluster):
    """(left, right) samples of gap links ``k`` crossed out of ``from_cluster``
    (arrays or scalars)."""
    k = np.asarray(k)
    out_of_x = bd.links[k, 0] == from_cluster
    sides = np.where(out_of_x[..., None], bd.link_sides_x[k], bd.link_sides_y[k])
    return sides[..., 0], sides[..., 1]


def build_graph(bd):
    n_clusters = bd.n_clusters
    deg = bd.cdeg
    finite = bd.extent > FINITE_EXTENT
    is_vertex = (deg != 2) | finite
    alive = (deg > 0) | finite
    # adjacency lists of links per cluster
    incident = [[] for _ in range(n_clusters)]
    for k, (x, y) in enumerate(bd.links.tolist()):
        incident[x].append(k)
        incident[y].append(k)
    # mean circumcentre of each cluster
    count = np.bincount(bd.label, minlength=n_clusters)
    mean_c = np.column_stack([np.bincount(bd.label, weights=bd.centre[:, i], minlength=n_clusters)
                              for i in range(2)]) / np.maximum(count, 1)[:, None]

    # walk chains of plain clusters between vertices
    used = np.zeros(len(bd.links), dtype=bool)
    chains = []  # (start cluster, end cluster or -1, [(cluster, in link, out link)], first link, last link)
    links = bd.links.tolist()

    def walk(start, k0):
        path = []
        cur_from, k = start, k0
        while True:
            used[k] = True
            x, y = links[k]
            nxt = y if x == cur_from else x
            if is_vertex[nxt] or nxt == start:
                return path, nxt, k
            ks = [kk for kk in incident[nxt] if kk != k and not used[kk]]
            if not ks:  # the chain closes on itself
                return path, nxt, k
            path.append((nxt, k, ks[0]))
            cur_from, k = nxt, ks[0]

    vertex_clusters = [int(c) for c in np.nonzero(is_vertex & alive)[0]]
    for v in vertex_clusters:
        for k in incident[v]:
            if not used[k]:
                path, end, last = walk(v, k)
                chains.append((v, end, path, k, last))
    for k in range(len(links)):
        if not used[k]:  # a closed loop of plain clusters
            start = links[k][0]
            path, end, last = walk(start, k)
            chains.append((-1, -1, [(start, last, k)] + path, k, last))

    # vertices
    vid = {c: i for i, c in enumerate(vertex_clusters)}
    vertices = [_make_vertex(bd, c, mean_c[c], deg[c], finite[c], incident[c]) for c in vertex_clusters]
    spurious = {i for i, v in enumerate(vertices) if v is None}
    for i in spurious:  # a placeholder until _prune drops it and its branch
        vertices[i] = MedialVertex(mean_c[vertex_clusters[i]], 0.0, VertexKind.CURVATURE_CONTACT, 0.0,
                                   Contacts(np.zeros((0, 2)), np.zeros(0, np.int64), np.zeros(0),
                                            np.zeros(0, np.int64)))

    edges = []
    for start, end, path, k_first, k_last in chains:
        edges.append(_make_edge(bd, start, end, path, k_first, k_last, mean_c, vid, vertices))
    vertices, edges = _prune(vertices, edges, spurious)
    return _merge_close(bd, vertices, edges)


def _make_vertex(bd, cluster, centre, degree, finite, links):
    b = bd.b
    members = np.nonzero(bd.label == cluster)[0]
    samples = np.unique(bd.T[members].ravel())
    if finite:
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
    if degree == 1 and bd.ear_corner[cluster] >= 0:
        ci = int(bd.ear_corner[cluster])
        s = b.corners.sample[ci]
        cont = Contacts(b.points[[s]], b.curve[[s]], b.param[[s]], np.array([ci]))
        return MedialVertex(b.points[s].copy(), 0.0, VertexKind.FLARE_END,
                            float(math.pi - b.corners.angle[ci]), cont, ci)
    if degree == 1:
        return _curvature_vertex(bd, samples, centre)
    # junction: Gauss–Newton on d_i(c) = r over its distinct contacts
    hint = []
    for k in links:
        hint.extend(int(x) for x in _link_sides(bd, k, cluster))
    hint = np.unique(np.concatenate([np.asarray(hint, dtype=np.int64), samples]))
    c = np.asarray(centre, float)
    foot, _, _, dist, _ = bd.project(np.repeat(c[None], len(hint), axis=0), hint)
    r0 = float(np.median(dist))
    keep = []
    for i in np.argsort(dist):
        if dist[i] > r0 * 1.5 + 1e-9 * bd.diag:
            continue
        if all(np.linalg.norm(foot[i] - foot[j]) > 1e-6 * r0 for j in keep):
            keep.append(i)
    hint = hint[keep]
    r = float(np.mean(dist[keep])) if keep else r0
    if len(hint) >= 3:
        for _ in range(8):
            foot, _, _, dist, unit = bd.project(np.repeat(c[None], len(hint), axis=0), hint)
            J = np.column_stack([-unit, -np.ones(len(hint))])
            step, *_ = np.linalg.lstsq(J, -(dist - r), rcond=None)
            c = c + step[:2]
            r = r + step[2]
            if np.hypot(*step[:2]) < 1e-14 * bd.diag:
                break
    foot, crv, par, dist, unit = bd.project(np.repeat(c[None], len(hint), axis=0), hint)
    cont = bd.contacts(foot, crv, par)
    angles = np.arctan2(unit[:, 1], unit[:, 0])
    return MedialVertex(c, float(np.mean(dist)), VertexKind.JUNCTION,
                        _max_gap_complement(angles), cont)


def _max_gap_complement(angles) -> float:
    """Largest angle between two touching directions (θ_m of the widest pair)."""
    if len(angles) < 2:
        return 0.0
    best = 0.0
    for i in range(len(angles)):
        d = np.abs(np.mod(angles - angles[i] + math.pi, 2 * math.pi) - math.pi)
        best = max(best, float(d.max()))
    return best


def _curvature_vertex(bd, samples, centre):
    """The end of a branch inside a smooth curve: its centre of curvature at
    the curvature maximum (θ_m = 0)."""
    from scipy.optimize import minimize_scalar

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
    res = minimize_scalar(lambda t: -float(crv.curvature(t)[0]), bounds=(lo, hi), method="bounded",
                          options={"xatol": 1e-12 * (crv.t1 - crv.t0)})
    t = float(res.x)
    kappa = float(crv.curvature(t)[0])
    p = crv.evaluate(t)[0]
    tan = crv.tangent(t)[0]
    normal = np.array([-tan[1], tan[0]])
    cont = bd.contacts(p[None], np.array([b.curve[s]]), np.array([t]))
    return MedialVertex(p + normal / kappa, 1.0 / kappa, VertexKind.CURVATURE_CONTACT, 0.0, cont)


def _make_edge(bd, start, end, path, k_first, k_last, mean_c, vid, vertices):
    closed = start < 0
    n = len(path)
    if n:
        route = np.asarray(path, dtype=np.int64)
        clusters, k_in, k_out = route[:, 0], route[:, 1], route[:, 2]
        prev = links_other(bd, k_in, clusters)
        l_in, r_in = _link_sides(bd, k_in, prev)
        l_out, r_out = _link_sides(bd, k_out, clusters)
        left = np.column_stack([l_in, l_out])
        right = np.column_stack([r_in, r_out])
        c, radius, angle, fl, fr = _refine(bd, mean_c[clusters], left, right)
        # near a sharp tip a circumcentre can fall outside the face and both
        # touching points clamp onto the tip: not a medial point, drop it
        good = np.linalg.norm(fl[0] - fr[0], axis=1) > 1e-3 * radius + 1e-12 * bd.diag
        if not good.all():
            c, radius, angle = c[good], radius[good], angle[good]
            fl = tuple(x[good] for x in fl)
            fr = tuple(x[good] for x in fr)
    else:
        c = np.zeros((0, 2))
        radius = angle = np.zeros(0)
        fl = fr = (np.zeros((0, 2)), np.zeros(0, np.int64), np.zeros(0))
    pts, rad, ang = [c], [radius], [angle]
    lefts, rights = [fl], [fr]
    if not closed:
        for where, vcluster, k in (("start", start, k_first), ("end", end, k_last)):
            v = vertices[vid[vcluster]]
            from_cluster = vcluster if where == "start" else links_other(bd, k, vcluster)
            l, r = _link_sides(bd, k, from_cluster)
            # the inner touching points next to this end, if any (a finite
            # contact's ends follow them)
            j = 0 if where == "start" else -1
            near = (fl[0][j], fr[0][j]) if len(c) else None
            p, rr, aa, fl_v, fr_v = _vertex_end(bd, v, int(l), int(r), near)
            if where == "start":
                pts.insert(0, p[None]); rad.insert(0, [rr]); ang.insert(0, [aa])
                lefts.insert(0, fl_v); rights.insert(0, fr_v)
            else:
                pts.append(p[None]); rad.append([rr]); ang.append([aa])
                lefts.append(fl_v); rights.append(fr_v)
    else:
        pts.append(c[:1]); rad.append(radius[:1]); ang.append(angle[:1])
        lefts.append(tuple(x[:1] for x in fl)); rights.append(tuple(x[:1] for x in fr))
    cat = lambda parts, i: np.concatenate([np.asarray(p[i]) for p in parts])  # noqa: E731
    fl_all = tuple(cat(lefts, i) for i in range(3))
    fr_all = tuple(cat(rights, i) for i in range(3))
    keep = _monotone(bd.b, fl_all, fr_all, ends_fixed=not closed)
    if not keep.all():
        pts, rad, ang = [np.concatenate(pts)[keep]], [np.concatenate([np.asarray(r, float) for r in rad])[keep]], \
            [np.concatenate([np.asarray(a, float) for a in ang])[keep]]
        lefts, rights = [tuple(x[keep] for x in fl_all)], [tuple(x[keep] for x in fr_all)]
    return MedialEdge(
        start=-1 if closed else vid[start], end=-1 if closed else vid[end],
        points=np.concatenate(pts), radius=np.concatenate([np.asarray(r, float) for r in rad]),
        medial_angle=np.concatenate([np.asarray(a, float) for a in ang]),
        left=bd.contacts(cat(lefts, 0), cat(lefts, 1).astype(np.int64), cat(lefts, 2)),
        right=bd.contacts(cat(rights, 0), cat(rights, 1).astype(np.int64), cat(rights, 2)))


def _monotone(b, fl, fr, ends_fixed: bool) -> np.ndarray:
    """Keep points whose touching points advance consistently: going along an
    edge, right contacts move forward along the boundary and left contacts
    backward. A circumcentre that refines onto another part of the axis (near
    a junction or a tiny feature) breaks this and is dropped; checked from
    both ends, which are kept."""
    _, sl = b.locate(fl[1], fl[2])
    _, sr = b.locate(fr[1], fr[2])
    ll, lr = b.curve_loop[fl[1]], b.curve_loop[fr[1]]
    n = len(sl)
    tol = 1e-12 * b.diagonal

    def ordered(i, j):  # may points j follow points i? (vectorised)
        len_l, len_r = b.loop_lengths[ll[i]], b.loop_lengths[lr[i]]
        back_l = np.mod(sl[i] - sl[j] + tol, len_l) - tol
        fwd_r = np.mod(sr[j] - sr[i] + tol, len_r) - tol
        return (ll[i] == ll[j]) & (lr[i] == lr[j]) & (back_l <= len_l / 2) & (fwd_r <= len_r / 2)

    keep = np.ones(n, dtype=bool)
    idx = np.arange(n)
    if n < 3 or ordered(idx[:-1], idx[1:]).all():
        return keep  # the usual case: every step advances
    # some point is out of order: walk in plain Python floats
    SL, SR, LL, LR = sl.tolist(), sr.tolist(), ll.tolist(), lr.tolist()
    lengths = b.loop_lengths.tolist()

    def ok(i, j):
        if LL[i] != LL[j] or LR[i] != LR[j]:
            return False
        len_l, len_r = lengths[LL[i]], lengths[LR[i]]
        return ((SL[i] - SL[j] + tol) % len_l - tol <= len_l / 2
                and (SR[j] - SR[i] + tol) % len_r - tol <= len_r / 2)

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


def links_other(bd, k, cluster):
    """The cluster at the other end of links ``k`` from ``cluster``."""
    x, y = bd.links[k, 0], bd.links[k, 1]
    return np.where(x == cluster, y, x)


def _refine(bd, c, left, right):
    c = c.copy()
    for _ in range(8):
        fa, ca, pa, da, ua = _project_pair(bd, c, left)
        fb, cb, pb, db, ub = _project_pair(bd, c, right)
        diff = ua - ub
        nn = np.einsum("ij,ij->i", diff, diff)
        ok = nn > 1e-12
        step = np.where(ok[:, None], ((da - db) / np.where(ok, nn, 1.0))[:, None] * diff, 0.0)
        c = c + step
        if np.all(np.linalg.norm(step, axis=1) <= 1e-13 * bd.diag):
            break
    fa, ca, pa, da, ua = _project_pair(bd, c, left)
    fb, cb, pb, db, ub = _project_pair(bd, c, right)
    angle = np.arccos(np.clip(np.einsum("ij,ij->i", ua, ub), -1.0, 1.0))
    return c, 0.5 * (da + db), angle, (fa, ca, pa), (fb, cb, pb)


def _project_pair(bd, c, hints):
    r1 = bd.project(c, hints[:, 0])
    r2 = bd.project(c, hints[:, 1])
    pick = r2[3] < r1[3]
    return tuple(np.where(pick[:, None], y, x) if x.ndim == 2 else np.where(pick, y, x)
                 for x, y in zip(r1, r2))


def _vertex_end(bd, v, left_sample, right_sample, near=None):
    """Position, r_m, θ_m and touching points of an edge's end at vertex v
    (``near``: the edge's neighbouring left and right touching points)."""
    p = v.position
    if v.kind in (VertexKind.FLARE_END, VertexKind.CURVATURE_CONTACT) and len(v.contacts):
        cont = v.contacts
        one = (cont.points[:1], cont.curve[:1], cont.param[:1])
        return p, v.radius, v.max_medial_angle if v.kind == VertexKind.FLARE_END else 0.0, one, one
    if v.kind == VertexKind.FINITE_CONTACT and len(v.contacts) > 1:
        fl, fr = _contact_range_ends(bd.b, v, left_sample, right_sample, near)
        ul, ur = fl[0][0] - p, fr[0][0] - p
        cos = float(ul @ ur) / max(float(np.linalg.norm(ul) * np.linalg.norm(ur)), 1e-300)
        return p, v.radius, float(np.arccos(np.clip(cos, -1.0, 1.0))), fl, fr
    fl = bd.project(p[None], np.array([left_sample]))
    fr = bd.project(p[None], np.array([right_sample]))
    angle = float(np.arccos(np.clip(fl[4][0] @ fr[4][0], -1.0, 1.0)))
    return p, float(0.5 * (fl[3][0] + fr[3][0])), angle, fl[:3], fr[:3]


def _contact_range_ends(b, v, left_sample, right_sample, near=None):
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


def _prune(vertices, edges, spurious):
    """Remove branches that end at a spurious vertex (a curvature end on a line)."""
    if not spurious:
        return vertices, edges
    edges = [e for e in edges if e.closed or (e.start not in spurious and e.end not in spurious)]
    keep = [i for i in range(len(vertices)) if i not in spurious]
    remap = {old: new for new, old in enumerate(keep)}
    vertices = [vertices[i] for i in keep]
    edges = [e if e.closed else _renumber(e, remap) for e in edges]
    return vertices, edges


def _renumber(e, remap):
    import dataclasses

    return dataclasses.replace(e, start=remap[e.start], end=remap[e.end])


def _merge_close(bd, vertices, edges):
    """Merge junctions joined by an edge shorter than ``merge_tolerance`` × r_m:
    one vertex touching four or more entities (a square's or a regular
    polygon's centre) comes out of the triangulation as several junctions
    that refine onto the same point."""
    short, joined = set(), []
    for k, e in enumerate(edges):
        if e.closed or e.start == e.end:
            continue
        vs, ve = vertices[e.start], vertices[e.end]
        if vs.kind != VertexKind.JUNCTION or ve.kind != VertexKind.JUNCTION:
            continue
        if e.length <= bd.opt.merge_tolerance * max(vs.radius, ve.radius) + 1e-12 * bd.diag:
            short.add(k)
            joined.append((e.start, e.end))
    if not short:
        return vertices, edges
    groups = {}
    for i, label in enumerate(components(len(vertices), joined)):
        groups.setdefault(label, []).append(i)
    new_vertices, remap = [], {}
    for members in groups.values():
        for i in members:
            remap[i] = len(new_vertices)
        if len(members) == 1:
            new_vertices.append(vertices[members[0]])
            continue
        vs = [vertices[i] for i in members]
        points = np.concatenate([v.contacts.points for v in vs])
        _, first = np.unique(np.round(points / (1e-9 * bd.diag)), axis=0, return_index=True)
        first = np.sort(first)
        cont = Contacts(points[first], np.concatenate([v.contacts.curve for v in vs])[first],
                        np.concatenate([v.contacts.param for v in vs])[first],
                        np.concatenate([v.contacts.corner for v in vs])[first])
        centre = np.mean([v.position for v in vs], axis=0)
        rel = cont.points - centre
        new_vertices.append(MedialVertex(centre, float(np.mean([v.radius for v in vs])), VertexKind.JUNCTION,
                                         _max_gap_complement(np.arctan2(rel[:, 1], rel[:, 0])), cont))
    new_edges = [e if e.closed else _renumber(e, remap) for k, e in enumerate(edges) if k not in short]
    return new_vertices, new_edges
