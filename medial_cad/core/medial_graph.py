"""From clusters of triangles to medial vertices and edges (used by
:func:`medial_cad.core.medial.medial_axis`).

Chains of clusters between vertices come from :mod:`.medial_chains`, the
vertices from :mod:`.medial_vertices`; the points of every edge are moved
onto the exact medial axis together (:mod:`.medial_refine`).
"""

from __future__ import annotations

import numpy as np

from . import jit
from .graphs import components
from .medial import Contacts, MedialEdge, MedialVertex, VertexKind
from .medial_chains import walk_chains
from .medial_refine import monotone, nearer_across_convex, project, refine_edges
from .medial_vertices import FINITE_EXTENT, contact_range_ends, make_vertices, max_gap_complement

__all__ = ["build_graph", "FINITE_EXTENT"]


def build_graph(bd):
    n_clusters = bd.n_clusters
    deg = bd.cdeg
    finite = bd.extent > FINITE_EXTENT
    is_vertex = (deg != 2) | finite
    alive = (deg > 0) | finite
    # mean circumcentre of each cluster
    count = np.bincount(bd.label, minlength=n_clusters)
    mean_c = np.column_stack([np.bincount(bd.label, weights=bd.centre[:, i], minlength=n_clusters)
                              for i in range(2)]) / np.maximum(count, 1)[:, None]
    # left and right sample of every half-link 2k + d (d = 0: out of links[k, 0])
    sides = np.stack([bd.link_sides_x, bd.link_sides_y], axis=1).reshape(-1, 2)
    chains = walk_chains(bd.links, is_vertex)
    vertex_clusters = np.nonzero(is_vertex & alive)[0]
    vid = np.full(n_clusters, -1, dtype=np.int64)
    vid[vertex_clusters] = np.arange(len(vertex_clusters))
    vertices = make_vertices(bd, vertex_clusters, mean_c, sides)
    spurious = {i for i, v in enumerate(vertices) if v is None}
    for i in spurious:  # a placeholder until _prune drops it and its branch
        vertices[i] = MedialVertex(mean_c[vertex_clusters[i]], 0.0, VertexKind.CURVATURE_CONTACT, 0.0,
                                   Contacts(np.zeros((0, 2)), np.zeros(0, np.int64), np.zeros(0),
                                            np.zeros(0, np.int64)))
    edges = _make_edges(bd, chains, mean_c, vid, vertices, sides)
    vertices, edges = _prune(vertices, edges, spurious)
    return _merge_close(bd, vertices, edges)


def _make_edges(bd, ch, mean_c, vid, vertices, sides) -> list:
    """Every chain's medial edge: its clusters' points refined onto the
    exact axis, between the touching points at its two vertices."""
    b = bd.b
    n_ch = len(ch)
    if n_ch == 0:
        return []
    group = np.repeat(np.arange(n_ch), np.diff(ch.offsets))
    left = np.column_stack([sides[ch.h_in, 0], sides[ch.h_out, 0]])
    right = np.column_stack([sides[ch.h_in, 1], sides[ch.h_out, 1]])
    c, radius, angle, fl, fr = refine_edges(b, mean_c[ch.cluster], left, right, group, n_ch)
    # near a sharp tip a circumcentre can fall outside the face and both
    # touching points clamp onto the tip: not a medial point, drop it
    gap = fl[0] - fr[0]
    good = np.sqrt(gap[:, 0] * gap[:, 0] + gap[:, 1] * gap[:, 1]) > 1e-3 * radius + 1e-12 * bd.diag
    # a convex corner is touched only at r = 0 (the flare end): a point
    # whose touching point is one while r > 0 refined off the axis (next
    # to a flare, where one side clamps onto the corner from outside the
    # face) even when its two touching points are apart
    convex = b.corners.convex
    for foot in (fl, fr):
        corner = b.corner_at(foot[1], foot[2])
        at = corner >= 0
        at[at] = convex[corner[at]]
        good &= ~(at & (radius > 1e-12 * bd.diag))
        # likewise a point whose circle holds the curve across a convex
        # corner next to its touching point (its samples missed the branch
        # of that corner's flare)
        good &= ~nearer_across_convex(b, c, foot[1], radius, 1e-9 * bd.diag)
    if not good.all():
        c, radius, angle, group = c[good], radius[good], angle[good], group[good]
        fl = tuple(x[good] for x in fl)
        fr = tuple(x[good] for x in fr)
    inner = np.bincount(group, minlength=n_ch)
    inner_off = np.concatenate([[0], np.cumsum(inner)])
    closed = ch.start < 0
    # the flat layout: an open edge is its start, its inner points, its end;
    # a closed one its inner points and the first again
    size = np.where(closed, np.minimum(inner, 1) + inner, inner + 2)
    off = np.concatenate([[0], np.cumsum(size)])
    total = int(off[-1])
    P, RAD, ANG = np.zeros((total, 2)), np.zeros(total), np.zeros(total)
    LF, LC, LP = np.zeros((total, 2)), np.zeros(total, np.int64), np.zeros(total)
    RF, RC, RP = np.zeros((total, 2)), np.zeros(total, np.int64), np.zeros(total)
    cols = (P, RAD, ANG, LF, LC, LP, RF, RC, RP)

    def put(at, values):
        at = np.atleast_1d(at)
        for col, val in zip(cols, values):
            col[at] = np.reshape(val, (len(at),) + col.shape[1:])

    lead = np.where(closed, 0, 1)
    at = off[group] + lead[group] + (np.arange(len(group)) - inner_off[group])
    K = jit.kernels(len(at))
    if K is not None:
        c_ = np.ascontiguousarray
        K.scatter_points(at, c_(c), c_(radius), c_(angle), *(c_(x) for x in fl + fr), *cols)
    else:
        put(at, (c, radius, angle) + fl + fr)
    loops = np.nonzero(closed & (inner > 0))[0]
    put(off[loops] + inner[loops], tuple(x[inner_off[loops]] for x in (c, radius, angle) + fl + fr))
    _put_ends(bd, ch, vid, vertices, sides, put, off, inner, inner_off, c, fl, fr)
    keep = monotone(b, (LF, LC, LP), (RF, RC, RP), off, ~closed)
    if not keep.all():
        cols = tuple(col[keep] for col in cols)
        P, RAD, ANG, LF, LC, LP, RF, RC, RP = cols
        kept = np.bincount(np.repeat(np.arange(n_ch), size)[keep], minlength=n_ch)
        off = np.concatenate([[0], np.cumsum(kept)])
    l_corner = b.corner_at(LC, LP)
    r_corner = b.corner_at(RC, RP)
    edges = []
    for i in range(n_ch):
        a, z = off[i], off[i + 1]
        edges.append(MedialEdge(
            start=-1 if closed[i] else int(vid[ch.start[i]]), end=-1 if closed[i] else int(vid[ch.end[i]]),
            points=P[a:z], radius=RAD[a:z], medial_angle=ANG[a:z],
            left=Contacts(LF[a:z], LC[a:z], LP[a:z], l_corner[a:z]),
            right=Contacts(RF[a:z], RC[a:z], RP[a:z], r_corner[a:z])))
    return edges


def _put_ends(bd, ch, vid, vertices, sides, put, off, inner, inner_off, c, fl, fr) -> None:
    """Position, r_m, θ_m and touching points of every open edge's two ends."""
    b = bd.b
    proj = []  # ends that project the vertex onto their link's samples
    for i in np.nonzero(ch.start >= 0)[0].tolist():
        for where in ("start", "end"):
            v = vertices[vid[ch.start[i] if where == "start" else ch.end[i]]]
            h = ch.first[i] if where == "start" else ch.last[i]
            at = off[i] if where == "start" else off[i] + 1 + inner[i]
            p = v.position
            if v.kind in (VertexKind.FLARE_END, VertexKind.CURVATURE_CONTACT) and len(v.contacts):
                cont = v.contacts
                one = (cont.points[:1], cont.curve[:1], cont.param[:1])
                aa = v.max_medial_angle if v.kind == VertexKind.FLARE_END else 0.0
                put(at, (p, v.radius, aa) + one + one)
            elif v.kind == VertexKind.FINITE_CONTACT and len(v.contacts) > 1:
                # the inner touching points next to this end, if any (a
                # finite contact's ends follow them)
                near = None
                if inner[i]:
                    j = inner_off[i] if where == "start" else inner_off[i + 1] - 1
                    near = (fl[0][j], fr[0][j])
                l_v, r_v = contact_range_ends(b, v, int(sides[h, 0]), int(sides[h, 1]), near)
                ul, ur = l_v[0][0] - p, r_v[0][0] - p
                cos = float(ul @ ur) / max(float(np.linalg.norm(ul) * np.linalg.norm(ur)), 1e-300)
                put(at, (p, v.radius, float(np.arccos(np.clip(cos, -1.0, 1.0)))) + l_v + r_v)
            else:
                proj.append((at, p, h))
    if proj:
        at = np.array([x[0] for x in proj], dtype=np.int64)
        p = np.array([x[1] for x in proj], dtype=float).reshape(-1, 2)
        h = np.array([x[2] for x in proj], dtype=np.int64)
        fl_v, fr_v = (_project_end(b, p, sides[h, k]) for k in (0, 1))
        cos = fl_v[4][:, 0] * fr_v[4][:, 0] + fl_v[4][:, 1] * fr_v[4][:, 1]
        put(at, (p, 0.5 * (fl_v[3] + fr_v[3]), np.arccos(np.clip(cos, -1.0, 1.0))) + fl_v[:3] + fr_v[:3])


def _project_end(b, p, samples):
    """Touching points of edge ends at junctions ``p`` from their link's
    samples; where the curve across a convex corner is nearer (the
    junction's own contact there, see medial_vertices._junctions) from
    that curve."""
    out = project(b, p, samples)
    near, other = nearer_across_convex(b, p, out[1], out[3], 1e-9 * b.diagonal, which=True)
    if near.any():
        again = project(b, p[near], other[near])
        out = tuple(x.copy() for x in out)
        for x, y in zip(out, again):
            x[near] = y
    return out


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
                                         max_gap_complement(np.arctan2(rel[:, 1], rel[:, 0])), cont))
    new_edges = [e if e.closed else _renumber(e, remap) for k, e in enumerate(edges) if k not in short]
    return new_vertices, new_edges
