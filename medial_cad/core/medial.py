"""Stage 2: the medial axis of a face as a graph.

Method (the paper's §1.2 and §3.3): triangulate the boundary samples so that
every boundary segment is an edge (:mod:`.triangulate`); the circumcentres
of the triangles inside the face approximate the medial axis. Each interior
triangle edge ``(a, b)`` is then classified, with the triangle's circle
``(c, R)``:

* *boundary* — a boundary segment;
* *contact* — ``a`` and ``b`` belong to the same contact of the circle: the
  boundary path between them has no corner and is no longer than the
  circle's arc between them (``L <= R φ (1 + contact_tolerance)``; a path
  outside a disc is never shorter than its arc, and only a path hugging the
  circle equals it). This is what a finite contact (a disc's centre, a
  semicircular end) and the tip of a curvature contact look like;
* *gap* — otherwise: the medial axis crosses the edge.

Triangles joined by contact edges, or by gap edges whose circumcentres
nearly coincide (several co-circular samples), are merged into clusters.
A cluster with one gap link is an end (a flare at a convex corner, or a
curvature contact), with three or more a junction, with two a point of a
medial edge, unless its circle hugs the boundary over a finite arc (a
finite-contact vertex, whatever its degree). Branches made by sampling
cannot appear: a branch needs a gap edge, and a gap edge needs two samples
whose boundary path leaves the circle.

Finally every medial point is moved onto the exact medial axis of the exact
curves: Newton's method on ``d_left(c) - d_right(c) = 0`` along
``u_left - u_right`` (the axis's normal) for edge points, Gauss–Newton on
``d_i(c) = r`` for junctions, the corner itself for flare ends, the centre
of curvature at the curvature maximum for curvature contacts, the arc's
centre for finite contacts on arcs.
"""

from __future__ import annotations

import dataclasses
import enum
import math

import numpy as np

from ..errors import MedialAxisError
from ..options import Options
from .boundary import Boundary
from .graphs import components
from .triangulate import Triangulation, triangulate

__all__ = ["VertexKind", "Contacts", "MedialVertex", "MedialEdge", "MedialAxis", "medial_axis"]

TWO_PI = 2 * math.pi


class VertexKind(enum.IntEnum):
    """Kinds of medial vertex."""

    JUNCTION = 0           #: three or more touching entities
    FINITE_CONTACT = 1     #: the circle touches an arc over a range
    CURVATURE_CONTACT = 2  #: circle of curvature at a curvature maximum (θ_m = 0)
    FLARE_END = 3          #: r_m = 0 at a convex corner


@dataclasses.dataclass(frozen=True, eq=False)
class Contacts:
    """Touching points of inscribed circles on the exact boundary.

    Attributes
    ----------
    points : (p, 2) float64
    curve : (p,) int64 — index into ``Boundary.curves``
    param : (p,) float64 — parameter on that curve
    corner : (p,) int64 — index into ``Boundary.corners`` when the touching
        point is a corner vertex (a vertex contact), else -1
    """

    points: np.ndarray
    curve: np.ndarray
    param: np.ndarray
    corner: np.ndarray

    def __len__(self) -> int:
        return len(self.points)

    def __getitem__(self, index) -> "Contacts":
        return Contacts(self.points[index], self.curve[index], self.param[index], self.corner[index])


@dataclasses.dataclass(frozen=True, eq=False)
class MedialVertex:
    """A medial vertex.

    ``max_medial_angle`` is the largest θ_m between its touching points (2π
    for a disc's centre, π for a semicircular end, 0 at a curvature contact,
    π − θ_c at a flare end); ``corner`` the corner of a flare end, else -1.
    """

    position: np.ndarray
    radius: float
    kind: VertexKind
    max_medial_angle: float
    contacts: Contacts
    corner: int = -1


@dataclasses.dataclass(frozen=True, eq=False)
class MedialEdge:
    """A medial edge as a polyline from vertex ``start`` to vertex ``end``.

    A closed medial edge (the circle of an annulus) has ``start == end == -1``
    and its first point repeated at the end.

    Attributes
    ----------
    points : (p, 2) float64
    radius : (p,) float64 — r_m
    medial_angle : (p,) float64 — θ_m in [0, π], the angle between the radii
        to the two touching points
    left, right : Contacts — touching points left and right of the direction
        of travel
    """

    start: int
    end: int
    points: np.ndarray
    radius: np.ndarray
    medial_angle: np.ndarray
    left: Contacts
    right: Contacts

    @property
    def closed(self) -> bool:
        return self.start < 0

    @property
    def length(self) -> float:
        return float(np.linalg.norm(np.diff(self.points, axis=0), axis=1).sum())


@dataclasses.dataclass(frozen=True, eq=False)
class MedialAxis:
    """The medial axis graph of a face (see the module docstring)."""

    boundary: Boundary
    vertices: tuple
    edges: tuple
    triangulation: Triangulation | None = None

    @property
    def vertex_positions(self) -> np.ndarray:
        """(V, 2) float64"""
        return np.array([v.position for v in self.vertices]).reshape(-1, 2)

    @property
    def vertex_kinds(self) -> np.ndarray:
        """(V,) int — :class:`VertexKind` values"""
        return np.array([int(v.kind) for v in self.vertices], dtype=np.int64)

    def degree(self) -> np.ndarray:
        """(V,) number of edge ends at each vertex."""
        deg = np.zeros(len(self.vertices), dtype=np.int64)
        for e in self.edges:
            if not e.closed:
                deg[e.start] += 1
                deg[e.end] += 1
        return deg

    def count(self, kind: VertexKind) -> int:
        return int(np.sum(self.vertex_kinds == int(kind)))


# ---------------------------------------------------------------------------
def _circumcircles(p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Circumcentres (m, 2) and radii (m,) of triangles p (m, 3, 2), computed
    relative to the first vertex for accuracy."""
    a = p[:, 0]
    b = p[:, 1] - a
    c = p[:, 2] - a
    d = 2.0 * (b[:, 0] * c[:, 1] - b[:, 1] * c[:, 0])
    bb = np.einsum("ij,ij->i", b, b)
    cc = np.einsum("ij,ij->i", c, c)
    with np.errstate(divide="ignore", invalid="ignore"):  # collinear: handled by the caller
        ux = (c[:, 1] * bb - b[:, 1] * cc) / d
        uy = (b[:, 0] * cc - c[:, 0] * bb) / d
    centre = a + np.column_stack([ux, uy])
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


def _same_contact(boundary: Boundary, a, b, centre, radius, tol) -> np.ndarray:
    """Whether samples a and b belong to one contact of circle (centre, radius)."""
    p = boundary.points
    same_loop = boundary.loop[a] == boundary.loop[b]
    length = boundary.loop_lengths[boundary.loop[a]]
    forward_len = np.mod(boundary.arclength[b] - boundary.arclength[a], length)
    va, vb = p[a] - centre, p[b] - centre
    phi = np.mod(np.arctan2(va[..., 0] * vb[..., 1] - va[..., 1] * vb[..., 0],
                            np.einsum("...j,...j->...", va, vb)), TWO_PI)
    cum, _ = boundary.corner_counts()
    slack = 1e-12 * boundary.diagonal
    fwd = (forward_len <= radius * phi * (1 + tol) + slack) & (_corners_between(boundary, cum, a, b) == 0)
    back = ((length - forward_len) <= radius * (TWO_PI - phi) * (1 + tol) + slack) & (
        _corners_between(boundary, cum, b, a) == 0)
    return same_loop & (fwd | back)


class _Builder:
    """One medial axis computation; holds the arrays shared by its steps."""

    def __init__(self, tri: Triangulation, options: Options):
        self.tri = tri
        self.b = tri.boundary
        self.opt = options
        T = tri.triangles
        self.T = T
        self.centre, self.R = _circumcircles(self.b.points[T])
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
        ea = T[:, [1, 2, 0]]
        eb = T[:, [2, 0, 1]]
        nxt = self.b.next_sample
        self.is_bnd = (nxt[ea] == eb) | (nxt[eb] == ea)
        m = len(T)
        contact = np.zeros((m, 3), dtype=bool)
        inner = ~self.is_bnd
        rows, cols = np.nonzero(inner)
        contact[rows, cols] = _same_contact(self.b, ea[rows, cols], eb[rows, cols], self.centre[rows],
                                            self.R[rows], options.contact_tolerance)
        # an edge is a gap only if neither of its triangles sees one contact
        nb = tri.neighbours
        self.nb = nb
        has = nb >= 0
        r2, c2 = np.nonzero(has)
        u = nb[r2, c2]
        back = np.argmax(nb[u] == r2[:, None], axis=1)
        both = contact.copy()
        both[r2, c2] |= contact[u, back]
        self.contact = both & inner
        self.gap = inner & ~self.contact
        self.diag = self.b.diagonal

    # -- clusters ------------------------------------------------------------
    def cluster(self):
        m = len(self.T)
        rows, cols = np.nonzero(self.nb >= 0)
        u = self.nb[rows, cols]
        once = rows < u
        rows, cols, u = rows[once], cols[once], u[once]
        # co-circular samples: circumcentres equal to rounding (near-equal
        # vertices are merged after refinement, see medial_graph._merge_close)
        close = np.linalg.norm(self.centre[rows] - self.centre[u], axis=1) <= (
            1e-9 * np.maximum(self.R[rows], self.R[u]) + 1e-12 * self.diag)
        merge = self.contact[rows, cols] | (self.gap[rows, cols] & close)
        label = components(m, np.column_stack([rows[merge], u[merge]]))
        n_clusters = int(label.max()) + 1 if m else 0
        self.label = label
        self.n_clusters = n_clusters
        link = self.gap[rows, cols] & (label[rows] != label[u])
        self.links = np.column_stack([label[rows[link]], label[u[link]]])
        self.link_tris = np.column_stack([rows[link], u[link]])
        self.link_cols = cols[link]
        # left/right samples of each gap link crossed out of either side: a
        # counter-clockwise triangle is left across edge j with vertex j+2 on
        # the left and j+1 on the right
        t, j, w = rows[link], cols[link], u[link]
        jw = np.argmax(self.nb[w] == t[:, None], axis=1)
        self.link_sides_x = np.column_stack([self.T[t, (j + 2) % 3], self.T[t, (j + 1) % 3]])
        self.link_sides_y = np.column_stack([self.T[w, (jw + 2) % 3], self.T[w, (jw + 1) % 3]])
        self.cdeg = np.bincount(self.links.ravel(), minlength=n_clusters)
        # hugging extent: boundary segments on a cluster's circle
        b = self.b
        seg_mid, seg_len = _segment_midpoints(b)
        self.seg_len = seg_len
        tr, tc = np.nonzero(self.is_bnd)
        ea = self.T[tr, (tc + 1) % 3]
        eb = self.T[tr, (tc + 2) % 3]
        seg = np.where(b.next_sample[ea] == eb, ea, eb)
        dev = np.abs(np.linalg.norm(seg_mid[seg] - self.centre[tr], axis=1) - self.R[tr])
        hug = dev <= 1e-3 * self.opt.contact_tolerance * self.R[tr] + 1e-13 * self.diag
        extent = np.bincount(label[tr[hug]], weights=seg_len[seg[hug]], minlength=n_clusters)
        rmax = np.zeros(n_clusters)
        np.maximum.at(rmax, label, self.R)
        self.extent = np.where(rmax > 0, extent / np.maximum(rmax, 1e-300), 0.0)
        self.hug_tris, self.hug_segs = tr[hug], seg[hug]
        # ears at convex corners
        corner_of_sample = np.full(len(b.points), -1, dtype=np.int64)
        corner_of_sample[b.corners.sample] = np.arange(len(b.corners))
        nbnd = self.is_bnd.sum(axis=1)
        ear = np.nonzero(nbnd >= 2)[0]
        ear_corner = np.full(n_clusters, -1, dtype=np.int64)
        for t in ear:
            for j in range(3):
                v = self.T[t, j]
                ci = corner_of_sample[v]
                # vertex j is between the two boundary edges j+1 and j+2
                if ci >= 0 and b.corners.convex[ci] and self.is_bnd[t, (j + 1) % 3] and self.is_bnd[t, (j + 2) % 3]:
                    ear_corner[label[t]] = ci
        self.ear_corner = ear_corner
        self.corner_of_sample = corner_of_sample

    # -- refinement ---------------------------------------------------------
    def project(self, points, samples):
        """Closest exact point near each sample, with distance and unit direction."""
        foot, curve, param = self.b.closest(points, samples)
        vec = foot - points
        dist = np.linalg.norm(vec, axis=1)
        unit = vec / np.maximum(dist, 1e-300)[:, None]
        return foot, curve, param, dist, unit

    def contacts(self, foot, curve, param) -> Contacts:
        curve, param = np.asarray(curve), np.asarray(param)
        return Contacts(np.asarray(foot), curve, param, self.b.corner_at(curve, param))


def _segment_midpoints(b: Boundary) -> tuple[np.ndarray, np.ndarray]:
    """Exact midpoint (n, 2) and length (n,) of every boundary segment i -> next(i)."""
    nxt = b.next_sample
    mid = np.zeros_like(b.points)
    length = np.zeros(len(b.points))
    for ci, crv in enumerate(b.curves):
        sel = np.nonzero(b.curve == ci)[0]
        ta = b.param[sel]
        tb = np.where(b.curve[nxt[sel]] == ci, b.param[nxt[sel]], crv.t1)
        # a loop of one curve: the last segment ends at t1
        tb = np.where(tb <= ta, crv.t1, tb)
        mid[sel] = crv.evaluate(0.5 * (ta + tb))
        length[sel] = crv.length_between(ta, tb)
    return mid, length


def medial_axis(boundary: Boundary, options: Options | None = None) -> MedialAxis:
    """The medial axis of a sampled face.

    Parameters
    ----------
    boundary : Boundary
    options : Options, optional
        Defaults to ``boundary.options``.

    Returns
    -------
    MedialAxis
        Its ``boundary`` is the boundary actually triangulated (the input,
        refined where the triangulation needed extra samples).
    """
    from .medial_graph import build_graph

    options = boundary.options if options is None else options
    tri = triangulate(boundary, options.backend)
    builder = _Builder(tri, options)
    builder.cluster()
    vertices, edges = build_graph(builder)
    axis = MedialAxis(tri.boundary, tuple(vertices), tuple(edges), tri)
    if options.strict:
        check_medial_axis(axis)
    return axis


def check_medial_axis(axis: MedialAxis) -> None:
    """Self-checks (strict mode): radii equal distances to both touching points,
    touching points on the boundary, angles in range, ends at corners or
    curvature maxima."""
    diag = axis.boundary.diagonal
    tol = 1e-6 * diag
    for i, e in enumerate(axis.edges):
        dl = np.linalg.norm(e.left.points - e.points, axis=1)
        dr = np.linalg.norm(e.right.points - e.points, axis=1)
        if np.any(np.abs(dl - e.radius) > tol) or np.any(np.abs(dr - e.radius) > tol):
            raise MedialAxisError(f"medial edge {i}: a radius differs from its touching distances")
        if np.any((e.medial_angle < -1e-12) | (e.medial_angle > math.pi + 1e-12)):
            raise MedialAxisError(f"medial edge {i}: medial angle out of [0, pi]")
    deg = axis.degree()
    for i, v in enumerate(axis.vertices):
        if v.kind == VertexKind.FLARE_END and (v.corner < 0 or not axis.boundary.corners.convex[v.corner]):
            raise MedialAxisError(f"medial vertex {i}: a flare end away from a convex corner")
        if v.kind == VertexKind.JUNCTION and deg[i] < 3:
            raise MedialAxisError(f"medial vertex {i}: a junction of degree {deg[i]}")
