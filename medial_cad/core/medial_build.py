"""The triangles' circles, the classification of their edges and the
clusters (the first steps of :func:`medial_cad.core.medial.medial_axis`;
see that module's docstring), all with array operations."""

from __future__ import annotations

import math

import numpy as np

from ..options import Options
from . import jit
from .boundary import Boundary
from .graphs import components
from .medial import Contacts
from .medial_refine import project
from .triangulate import Triangulation

__all__ = ["Builder", "circumcircles", "same_contact", "segment_midpoints"]

TWO_PI = 2 * math.pi


def circumcircles(x: np.ndarray, y: np.ndarray, T: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Circumcentres (m, 2) and radii (m,) of triangles ``T`` (m, 3) of the
    points (x, y), computed relative to the first vertex for accuracy."""
    ax, ay = x[T[:, 0]], y[T[:, 0]]
    bx, by = x[T[:, 1]] - ax, y[T[:, 1]] - ay
    cx, cy = x[T[:, 2]] - ax, y[T[:, 2]] - ay
    d = 2.0 * (bx * cy - by * cx)
    bb = bx * bx + by * by
    cc = cx * cx + cy * cy
    with np.errstate(divide="ignore", invalid="ignore"):  # collinear: handled by the caller
        ux = (cy * bb - by * cc) / d
        uy = (bx * cc - cx * bb) / d
    centre = np.empty((len(T), 2))
    centre[:, 0] = ax + ux
    centre[:, 1] = ay + uy
    return centre, np.hypot(ux, uy)


def _corners_between(boundary: Boundary, cum: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Corners strictly inside the forward path a -> b (same loop)."""
    loop = boundary.loop[a]
    base = boundary.loop_offsets[loop]
    size = boundary.loop_offsets[loop + 1] - base
    off = base + loop
    la, lb = a - base, b - base
    total = cum[off + size]
    direct = cum[off + lb] - cum[off + np.minimum(la + 1, size)]
    wrapped = (total - cum[off + np.minimum(la + 1, size)]) + cum[off + lb]
    return np.where(la < lb, direct, wrapped)


def same_contact(boundary: Boundary, a, b, cx, cy, radius, tol) -> np.ndarray:
    """Whether samples a and b (k,) belong to one contact of the circles
    (cx, cy, radius) (k,): the boundary path between them has no corner and
    is no longer than the circle's arc between them."""
    a, b = np.asarray(a), np.asarray(b)
    out = np.zeros(len(a), dtype=bool)
    loop_a = boundary.loop[a]
    length = boundary.loop_lengths[loop_a]
    forward_len = np.mod(boundary.arclength[b] - boundary.arclength[a], length)
    slack = 1e-12 * boundary.diagonal
    # neither path can be longer than the whole circle: only those left need
    # the angle between the radii (same comparisons, with φ at its largest)
    bound = radius * TWO_PI * (1 + tol) + slack
    cand = np.nonzero((loop_a == boundary.loop[b])
                      & ((forward_len <= bound) | ((length - forward_len) <= bound)))[0]
    if len(cand) == 0:
        return out
    a, b, r = a[cand], b[cand], radius[cand]
    forward_len, length = forward_len[cand], length[cand]
    x, y = boundary.points[:, 0], boundary.points[:, 1]
    vax, vay = x[a] - cx[cand], y[a] - cy[cand]
    vbx, vby = x[b] - cx[cand], y[b] - cy[cand]
    phi = np.mod(np.arctan2(vax * vby - vay * vbx, vax * vbx + vay * vby), TWO_PI)
    cum, _ = boundary.corner_counts()
    fwd = (forward_len <= r * phi * (1 + tol) + slack) & (_corners_between(boundary, cum, a, b) == 0)
    back = ((length - forward_len) <= r * (TWO_PI - phi) * (1 + tol) + slack) & (
        _corners_between(boundary, cum, b, a) == 0)
    out[cand] = fwd | back
    return out


def segment_midpoints(b: Boundary) -> tuple[np.ndarray, np.ndarray]:
    """Exact midpoint (n, 2) and length (n,) of every boundary segment i -> next(i)."""
    nxt = b.next_sample
    t1 = b.curve_t1[b.curve]
    ta = b.param
    tb = np.where(b.curve[nxt] == b.curve, b.param[nxt], t1)
    # a loop of one curve: the last segment ends at t1
    tb = np.where(tb <= ta, t1, tb)
    table = b.curve_table
    return table.evaluate(b.curve, 0.5 * (ta + tb)), table.length_between(b.curve, ta, tb)


class Builder:
    """One medial axis computation; holds the arrays shared by its steps."""

    def __init__(self, tri: Triangulation, options: Options):
        self.tri = tri
        self.b = tri.boundary
        self.opt = options
        T = tri.triangles
        self.T = T
        m = len(T)
        x = np.ascontiguousarray(self.b.points[:, 0])
        y = np.ascontiguousarray(self.b.points[:, 1])
        K = jit.kernels(m)
        self.centre, self.R = (K.circumcircles if K is not None else circumcircles)(x, y, T)
        # a triangle of (nearly) collinear samples has no finite circle; it
        # can only be a sliver along a boundary that the jittered
        # triangulation kept: give it the circle of its longest edge
        flat = ~np.isfinite(self.R) | (self.R > 1e3 * self.b.diagonal)
        if flat.any():
            p = self.b.points[T[flat]]
            lengths = np.linalg.norm(p - np.roll(p, -1, axis=1), axis=2)
            j = np.argmax(lengths, axis=1)
            a = p[np.arange(len(j)), j]
            c = p[np.arange(len(j)), (j + 1) % 3]
            self.centre[flat] = 0.5 * (a + c)
            self.R[flat] = 0.5 * lengths[np.arange(len(j)), j]
        self.cx = np.ascontiguousarray(self.centre[:, 0])
        self.cy = np.ascontiguousarray(self.centre[:, 1])
        self.nb = tri.neighbours
        self.diag = self.b.diagonal
        if K is not None:
            b = self.b
            self.is_bnd, self.back, self.contact, self.gap = K.classify_edges(
                np.ascontiguousarray(T), np.ascontiguousarray(self.nb), x, y, self.cx, self.cy, self.R,
                b.next_sample, b.loop, b.arclength, b.loop_lengths, b.loop_offsets, b.corner_counts()[0],
                1e-12 * b.diagonal, options.contact_tolerance)
            return
        ea = T[:, [1, 2, 0]]  # edge j runs from vertex j+1 to j+2 (opposite j)
        eb = T[:, [2, 0, 1]]
        nxt = self.b.next_sample
        self.is_bnd = (nxt[ea] == eb) | (nxt[eb] == ea)
        inner = ~self.is_bnd
        # across edge j of triangle t into neighbour u: the edge's index in u
        nb = self.nb
        has = nb >= 0
        u = np.where(has, nb, 0)
        t = np.arange(m)[:, None]
        self.back = np.where(nb[u, 0] == t, 0, np.where(nb[u, 1] == t, 1, 2))
        flat_inner = np.nonzero(inner.ravel())[0]
        rows = flat_inner // 3
        contact = np.zeros(3 * m, dtype=bool)
        contact[flat_inner] = same_contact(self.b, ea.ravel()[flat_inner], eb.ravel()[flat_inner],
                                           self.cx[rows], self.cy[rows], self.R[rows],
                                           options.contact_tolerance)
        contact = contact.reshape(m, 3)
        # an edge is a contact if either of its triangles sees one contact
        both = contact | (has & contact[u, self.back])
        self.contact = both & inner
        self.gap = inner & ~self.contact

    # -- clusters ------------------------------------------------------------
    def cluster(self):
        m = len(self.T)
        K = jit.kernels(m)
        if K is not None:
            return self._cluster_kernels(K)
        nb, T, R = self.nb, self.T, self.R
        rows, cols = np.nonzero(nb > np.arange(m)[:, None])  # each inner edge once
        u = nb[rows, cols]
        # co-circular samples: circumcentres equal to rounding (near-equal
        # vertices are merged after refinement, see medial_graph._merge_close)
        dx, dy = self.cx[rows] - self.cx[u], self.cy[rows] - self.cy[u]
        close = np.sqrt(dx * dx + dy * dy) <= 1e-9 * np.maximum(R[rows], R[u]) + 1e-12 * self.diag
        gap = self.gap[rows, cols]
        merge = self.contact[rows, cols] | (gap & close)
        label = components(m, np.column_stack([rows[merge], u[merge]]))
        n_clusters = int(label.max()) + 1 if m else 0
        self.label = label
        self.n_clusters = n_clusters
        link = gap & (label[rows] != label[u])
        t, j, w = rows[link], cols[link], u[link]
        self.links = np.column_stack([label[t], label[w]])
        self.link_tris = np.column_stack([t, w])
        self.link_cols = j
        # left/right samples of each gap link crossed out of either side: a
        # counter-clockwise triangle is left across edge j with vertex j+2 on
        # the left and j+1 on the right
        jw = self.back[t, j]
        self.link_sides_x = np.column_stack([T[t, (j + 2) % 3], T[t, (j + 1) % 3]])
        self.link_sides_y = np.column_stack([T[w, (jw + 2) % 3], T[w, (jw + 1) % 3]])
        self.cdeg = np.bincount(self.links.ravel(), minlength=n_clusters)
        # hugging extent: boundary segments on a cluster's circle
        b = self.b
        seg_mid, seg_len = segment_midpoints(b)
        self.seg_len = seg_len
        tr, tc = np.nonzero(self.is_bnd)
        ea = T[tr, (tc + 1) % 3]
        eb = T[tr, (tc + 2) % 3]
        seg = np.where(b.next_sample[ea] == eb, ea, eb)
        mx, my = seg_mid[seg, 0] - self.cx[tr], seg_mid[seg, 1] - self.cy[tr]
        dev = np.abs(np.sqrt(mx * mx + my * my) - R[tr])
        hug = dev <= 1e-3 * self.opt.contact_tolerance * R[tr] + 1e-13 * self.diag
        extent = np.bincount(label[tr[hug]], weights=seg_len[seg[hug]], minlength=n_clusters)
        rmax = np.zeros(n_clusters)
        np.maximum.at(rmax, label, R)
        self.extent = np.where(rmax > 0, extent / np.maximum(rmax, 1e-300), 0.0)
        self.hug_tris, self.hug_segs = tr[hug], seg[hug]
        # ears at convex corners: vertex j of a triangle between its two
        # boundary edges j+1 and j+2 (the last such of a cluster counts)
        corner_of_sample = np.full(len(b.points), -1, dtype=np.int64)
        corner_of_sample[b.corners.sample] = np.arange(len(b.corners))
        ear = np.nonzero(self.is_bnd.sum(axis=1) >= 2)[0]
        et, ej = np.repeat(ear, 3), np.tile(np.arange(3), len(ear))
        ci = corner_of_sample[T[et, ej]]
        ok = (ci >= 0) & self.is_bnd[et, (ej + 1) % 3] & self.is_bnd[et, (ej + 2) % 3]
        ok[ok] = b.corners.convex[ci[ok]]
        ear_corner = np.full(n_clusters, -1, dtype=np.int64)
        lab, ci = label[et[ok]][::-1], ci[ok][::-1]
        lab, last = np.unique(lab, return_index=True)
        ear_corner[lab] = ci[last]
        self.ear_corner = ear_corner
        self.corner_of_sample = corner_of_sample

    def _cluster_kernels(self, K):
        """:meth:`cluster` with the compiled kernels of :mod:`.jit`."""
        b, T = self.b, np.ascontiguousarray(self.T)
        (label, self.links, self.link_tris, self.link_cols, self.link_sides_x,
         self.link_sides_y) = K.cluster_links(np.ascontiguousarray(self.nb), self.cx, self.cy, self.R,
                                              self.contact, self.gap, self.back, T, self.diag)
        self.label = label
        self.n_clusters = n_clusters = int(label.max()) + 1 if len(label) else 0
        self.cdeg = np.bincount(self.links.ravel(), minlength=n_clusters)
        seg_mid, self.seg_len = segment_midpoints(b)
        self.corner_of_sample = np.full(len(b.points), -1, dtype=np.int64)
        self.corner_of_sample[b.corners.sample] = np.arange(len(b.corners))
        self.extent, self.hug_tris, self.hug_segs, self.ear_corner = K.hug_and_ears(
            T, self.is_bnd, b.next_sample, np.ascontiguousarray(seg_mid), self.seg_len, self.cx, self.cy,
            self.R, label, n_clusters, 1e-3 * self.opt.contact_tolerance, self.diag, self.corner_of_sample,
            np.ascontiguousarray(b.corners.convex, dtype=bool))

    # -- refinement ---------------------------------------------------------
    def project(self, points, samples):
        """Closest exact point near each sample, with distance and unit direction."""
        return project(self.b, points, samples)

    def contacts(self, foot, curve, param) -> Contacts:
        curve, param = np.asarray(curve), np.asarray(param)
        return Contacts(np.asarray(foot), curve, param, self.b.corner_at(curve, param))
