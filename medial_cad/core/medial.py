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
from .curve_table import LINE
from .fastnum import row_norms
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
        return float(row_norms(np.diff(self.points, axis=0)).sum())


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
    from .medial_build import Builder
    from .medial_graph import build_graph

    options = boundary.options if options is None else options
    tri = triangulate(boundary, options.backend)
    builder = Builder(tri, options)
    builder.cluster()
    vertices, edges = build_graph(builder)
    axis = MedialAxis(tri.boundary, tuple(vertices), tuple(edges), tri)
    if options.strict:
        check_medial_axis(axis)
    return axis


def check_medial_axis(axis: MedialAxis) -> None:
    """Self-checks (strict mode): radii equal distances to both touching points,
    touching points on the boundary, angles in range, ends at corners or
    curvature maxima, every medial circle empty."""
    diag = axis.boundary.diagonal
    tol = 1e-6 * diag
    _check_empty_circles(axis, tol)
    for i, e in enumerate(axis.edges):
        dl = row_norms(e.left.points - e.points)
        dr = row_norms(e.right.points - e.points)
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


def _check_empty_circles(axis: MedialAxis, tol: float) -> None:
    """Raise MedialAxisError if a medial point's circle holds a boundary
    point: its distance to the boundary is below r − ``tol``. The nearest
    boundary segment of every point comes from one STRtree query; on a line
    the chord is the curve, elsewhere the exact closest point on that
    segment's curve stands in (a real boundary point, so whatever is
    reported is a real violation)."""
    import shapely

    b = axis.boundary
    pts = [e.points for e in axis.edges] + [np.array([v.position for v in axis.vertices]).reshape(-1, 2)]
    rad = [e.radius for e in axis.edges] + [np.array([v.radius for v in axis.vertices], dtype=float)]
    where = np.concatenate([np.full(len(e.points), i) for i, e in enumerate(axis.edges)]
                           + [-1 - np.arange(len(axis.vertices))]).astype(np.int64)
    points, radius = np.concatenate(pts), np.concatenate(rad)
    # a finite contact is the circle of its arc (centre and radius), and a
    # curvature contact its curve's circle of curvature, which a curve
    # meeting that one at a turn δ cuts into by up to r (1 − cos δ): their
    # vertices and the edge ends there are allowed that
    n_v = len(axis.vertices)
    cut = np.zeros(n_v)
    starts, ends = b._curve_end_corners
    for i, v in enumerate(axis.vertices):
        if v.kind in (VertexKind.FINITE_CONTACT, VertexKind.CURVATURE_CONTACT) and len(v.contacts):
            corner = np.concatenate([starts[v.contacts.curve], ends[v.contacts.curve]])
            angle = b.corners.angle[np.maximum(corner, 0)] if len(b.corners) else np.full(len(corner), math.pi)
            turn = np.where(corner >= 0, np.abs(math.pi - angle), b.options.corner_tolerance)
            cut[i] = 1.0 - math.cos(min(float(turn.max()), math.pi / 2))
    slack = np.full(len(points), tol)
    slack[len(points) - n_v:] += cut * radius[len(points) - n_v:]
    at = 0
    for e in axis.edges:
        for end, k in ((e.start, at), (e.end, at + len(e.points) - 1)):
            if end >= 0 and cut[end] > 0:
                slack[k] += cut[end] * radius[k]
        at += len(e.points)
    # only circles that can hold anything: r > tol
    rows = np.nonzero(radius > tol)[0]
    if len(rows) == 0:
        return
    segs = shapely.linestrings(np.stack([b.points, b.points[b.next_sample]], axis=1))
    tree = shapely.STRtree(segs)
    (qi, si), dist = tree.query_nearest(shapely.points(points[rows]), return_distance=True, all_matches=False)
    rows, dist = rows[qi], np.asarray(dist, dtype=float)
    curved = b.curve_table.kind[b.curve[si]] != LINE
    if curved.any():
        foot, _, _ = b.closest(points[rows[curved]], si[curved])
        dist[curved] = row_norms(foot - points[rows[curved]])
    bad = np.nonzero(dist < radius[rows] - slack[rows])[0]
    if len(bad):
        k = bad[np.argmax(radius[rows[bad]] - dist[bad])]
        w = int(where[rows[k]])
        what = f"medial edge {w}" if w >= 0 else f"medial vertex {-1 - w}"
        raise MedialAxisError(f"{what}: a circle holds a boundary point (by "
                              f"{(radius[rows[k]] - dist[k]) / b.diagonal:.3g} of the diagonal)")
