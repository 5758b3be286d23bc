"""FreeCAD Part faces to core loops and back: the Part-native twin of
:mod:`medial_cad.cad.occ` and :mod:`medial_cad.cad.writeback`.

Only usable inside FreeCAD (``import Part``); OCP is never imported, since
shapes do not pass between OCP and FreeCAD's own OpenCASCADE. Lines, circles
and ellipses become exact :class:`~medial_cad.core.geometry.Line`,
:class:`~medial_cad.core.geometry.Arc` and
:class:`~medial_cad.core.geometry.EllipticArc`; B-spline edges their exact
segment as a :class:`~medial_cad.core.geometry.Nurbs`; any other curve its
``toBSpline`` conversion. Splits go back as ``Part.LineSegment`` edges whose
boundary ends are moved onto the face's own edges, and ``generalFuse`` cuts
the face (or the solid it belongs to) with them, so every block face keeps
the original curves on its boundary.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..core.frame import Frame
from ..core.geometry import Arc, EllipticArc, Line, Nurbs, Reversed
from ..errors import InvalidFaceError, MedialCadError, UnsupportedInputError
from .joins import close_joins

__all__ = ["plane_frame", "face_loops", "boundary_of", "face_area", "face_from_loops", "split_edges",
           "PartSplit", "split_faces", "block_of_faces"]


def _part():
    try:
        import Part
    except ImportError as exc:  # pragma: no cover - only outside FreeCAD
        raise UnsupportedInputError("medial_cad.cad.freecad_part runs inside FreeCAD only") from exc
    return Part


def _xyz(v) -> np.ndarray:
    return np.array([v.x, v.y, v.z], dtype=float)


def _vec(p):
    from FreeCAD import Vector

    return Vector(*map(float, p))


def plane_frame(face) -> Frame:
    """The frame of a planar face: x, y in its plane, normal along the face's
    (outward, orientation included) normal."""
    Part = _part()
    if not isinstance(face, Part.Face):
        raise UnsupportedInputError(f"expected a Part.Face, got {type(face).__name__}")
    surface = face.Surface
    plane = surface if isinstance(surface, Part.Plane) else face.findPlane()
    if plane is None:
        raise InvalidFaceError("the face is not planar; medial_cad partitions planar faces only")
    rot = plane.Rotation
    x = _xyz(rot.multVec(_vec((1, 0, 0))))
    y = _xyz(rot.multVec(_vec((0, 1, 0))))
    u0, u1, v0, v1 = face.ParameterRange
    normal = _xyz(face.normalAt(0.5 * (u0 + u1), 0.5 * (v0 + v1)))
    if np.cross(x, y) @ normal < 0:
        y = -y
    return Frame(tuple(_xyz(plane.Position)), tuple(x), tuple(y))


def _nurbs(bs, frame: Frame) -> Nurbs:
    if bs.isPeriodic():
        bs = bs.copy()
        bs.setNotPeriodic()
    poles = frame.to_2d([_xyz(p) for p in bs.getPoles()])
    weights = np.array(bs.getWeights(), float) if bs.isRational() else None
    return Nurbs(np.array(bs.KnotSequence, float), poles, int(bs.Degree), weights)


def _edge_curve(edge, frame: Frame):
    """One edge as a core curve in its geometric direction (orientation ignored)."""
    Part = _part()
    first, last = edge.ParameterRange
    geom = edge.Curve
    normal = frame.normal

    def pt(u):
        return frame.to_2d([_xyz(edge.valueAt(u))])[0]

    if isinstance(geom, (Part.Line, Part.LineSegment)):
        # from its vertices (at the curve's first and last parameter), each if
        # within its tolerance of the curve's end: neighbours then share them
        # exactly (a STEP reader that dropped a tiny edge leaves a gap that
        # is closed in OCC's sense, as in the OCP adapter)
        ends = []
        reach = 1e-3 * float(np.hypot(*(pt(last) - pt(first))))  # not a vertex a repair moved far
        for vertex, end in ((edge.firstVertex(False), pt(first)), (edge.lastVertex(False), pt(last))):
            q = frame.to_2d([_xyz(vertex.Point)])[0]
            ends.append(q if np.hypot(*(q - end)) <= min(2 * vertex.Tolerance, reach) else end)
        return Line(*ends)
    if isinstance(geom, Part.Circle):
        centre = frame.to_2d([_xyz(geom.Center)])[0]
        sign = math.copysign(1.0, float(_xyz(geom.Axis) @ normal))
        p0 = pt(first) - centre
        return Arc(centre, geom.Radius, math.atan2(p0[1], p0[0]), sign * (last - first))
    if isinstance(geom, Part.Ellipse):
        centre = frame.to_2d([_xyz(geom.Center)])[0]
        major = _xyz(geom.XAxis)
        rot = math.atan2(major @ np.asarray(frame.y_axis), major @ np.asarray(frame.x_axis))
        if float(_xyz(geom.Axis) @ normal) > 0:
            return EllipticArc(centre, geom.MajorRadius, geom.MinorRadius, rot, first, last)
        # seen from the other side the parameter runs backwards
        return EllipticArc(centre, geom.MajorRadius, geom.MinorRadius, rot, -last, -first).reversed()
    if isinstance(geom, Part.BSplineCurve):
        bs = geom.copy()
        if (first, last) != (bs.FirstParameter, bs.LastParameter):
            bs.segment(first, last)
        return _nurbs(bs, frame)
    try:
        bs = geom.toBSpline(first, last)
    except Exception as exc:  # FreeCAD raises Part.OCCError and plain RuntimeError
        raise UnsupportedInputError(f"cannot convert a {type(geom).__name__} edge to a B-spline: {exc}") from exc
    return _nurbs(bs, frame)


def _chain(curves, diag: float):
    """Orient curves (in wire order) so each starts where the previous ends."""
    out = list(curves)
    if len(out) == 1:
        return out
    tol = 1e-6 * diag

    def gap(a, b):
        return float(np.hypot(*(a - b)))

    # orient the first so that its end meets the second curve
    second = out[1]
    if min(gap(out[0].start, second.start), gap(out[0].start, second.end)) < \
            min(gap(out[0].end, second.start), gap(out[0].end, second.end)) - tol:
        out[0] = out[0].reversed()
    for k in range(1, len(out)):
        if gap(out[k].end, out[k - 1].end) < gap(out[k].start, out[k - 1].end):
            out[k] = out[k].reversed()
    return out


def face_loops(face):
    """Loops of core curves of a planar ``Part.Face``.

    Returns
    -------
    outer : list of Curve
    holes : list of list of Curve
    frame : Frame — the face's plane
    ids : list of int — for every curve (outer first), the index of its edge
        in ``face.Edges`` (0-based: ``Edge{i+1}``)
    """
    frame = plane_frame(face)
    outer_wire = face.OuterWire
    wires = [outer_wire] + [w for w in face.Wires if not w.isSame(outer_wire)]
    bb = face.BoundBox
    diag = math.hypot(bb.XLength, math.hypot(bb.YLength, bb.ZLength))
    all_edges = face.Edges
    loops, ids = [], []
    for wire in wires:
        edges = wire.OrderedEdges
        if not edges:
            raise InvalidFaceError("a wire of the face has no edges")
        loop = _chain([_edge_curve(e, frame) for e in edges], diag)
        # joins within their vertices' tolerance made exact (as the OCP adapter does)
        tols = [max(v.Tolerance for v in edges[k].Vertexes + edges[k - 1].Vertexes) for k in range(len(edges))]
        loops.append(close_joins(loop, tols))
        for e in edges:
            index = next((i for i, other in enumerate(all_edges) if other.isSame(e)), -1)
            ids.append(index)
    return loops[0], loops[1:], frame, ids


def boundary_of(face, spacing: float | None = None, options=None):
    """The :class:`~medial_cad.core.boundary.Boundary` of a planar ``Part.Face``."""
    from ..core.boundary import Boundary
    from ..options import DEFAULT_OPTIONS

    outer, holes, frame, ids = face_loops(face)
    return Boundary.from_loops(outer, holes, spacing=spacing, options=options or DEFAULT_OPTIONS,
                               frame=frame, curve_ids=ids)


def face_area(face) -> float:
    """The area of a planar ``Part.Face`` by Green's theorem on its exact
    curves (the core's quadrature, good to about 1e-12 relative).

    ``Face.Area`` integrates faces bounded by splines to about 1e-4 only (the
    two-element aerofoil: 155459.0 against 155434.8 by both this and OCC's
    ``BRepGProp.SurfaceProperties`` with eps = 1e-10).
    """
    outer, holes, _, _ = face_loops(face)
    loops = [abs(sum(c.green(c.t0, c.t1) for c in loop)) for loop in [outer, *holes]]
    return loops[0] - sum(loops[1:])


# -- core curves to Part ------------------------------------------------------
def _to_edge(curve, frame: Frame):
    Part = _part()
    if isinstance(curve, Reversed):
        return _to_edge(curve.base, frame).reversed()
    to3 = lambda xy: _vec(frame.to_3d([xy])[0])  # noqa: E731
    if isinstance(curve, Line):
        return Part.LineSegment(to3(curve.p0), to3(curve.p1)).toShape()
    if isinstance(curve, Arc):
        if abs(curve.sweep) >= 2 * math.pi - 1e-12:
            axis = frame.normal * math.copysign(1.0, curve.sweep)
            return Part.Circle(to3(curve.centre), _vec(axis), curve.radius).toShape()
        return Part.Arc(*(to3(p) for p in curve.evaluate([0.0, 0.5, 1.0]))).toShape()
    if isinstance(curve, EllipticArc):
        c, s = math.cos(curve.rotation), math.sin(curve.rotation)
        major, minor = np.array([c, s]), np.array([-s, c])
        ellipse = Part.Ellipse(to3(curve.centre + curve.a * major), to3(curve.centre + curve.b * minor),
                               to3(curve.centre))
        if curve.t1 - curve.t0 >= 2 * math.pi - 1e-12:
            return ellipse.toShape()
        return Part.ArcOfEllipse(ellipse, curve.t0, curve.t1).toShape()
    if isinstance(curve, Nurbs):
        values, mults = np.unique(np.asarray(curve.knots, float), return_counts=True)
        bs = Part.BSplineCurve()
        weights = None if curve.weights is None else [float(w) for w in curve.weights]
        poles = [to3(p) for p in np.asarray(curve.control_points, float)]
        bs.buildFromPolesMultsKnots(poles, [int(m) for m in mults], [float(v) for v in values],
                                    False, int(curve.degree), weights)
        return bs.toShape()
    raise UnsupportedInputError(f"no Part edge for a {type(curve).__name__}")


def face_from_loops(outer, holes=(), frame: Frame = Frame()):
    """A planar ``Part.Face`` bounded by loops of core curves (a built-in
    ``shapes.Shape``'s ``outer`` and ``holes``, say)."""
    Part = _part()
    wires = [Part.Wire([_to_edge(c, frame) for c in loop]) for loop in [outer, *holes]]
    face = Part.makeFace(wires, "Part::FaceMakerBullseye")
    if face.isNull() or not face.isValid():
        raise InvalidFaceError("FreeCAD could not make a valid face from the loops")
    return face


# -- decomposition back to Part -----------------------------------------------
class _Snapper:
    """Boundary points (curve, param) as points on the Part face's edges."""

    def __init__(self, boundary, face):
        self.boundary = boundary
        self.edges = face.Edges
        # relative to the face, or the edges' own tolerance (as in the OCP adapter)
        self.tol = max(1e-6 * boundary.diagonal,
                       min(2 * max((e.Tolerance for e in self.edges), default=0.0), 1e-4 * boundary.diagonal))

    def _project(self, edge, xyz):
        dist, pairs, _ = edge.distToShape(_part().Vertex(_vec(xyz)))
        return _xyz(pairs[0][0]), dist

    def point(self, curve: int, param: float) -> np.ndarray:
        b = self.boundary
        xyz = b.frame.to_3d(b.curves[curve].evaluate(param))[0]
        guess = b.curve_ids[curve]
        if isinstance(guess, (int, np.integer)) and 0 <= guess < len(self.edges):
            best, dist = self._project(self.edges[guess], xyz)
            if dist <= self.tol:
                return best
        best, dist = min((self._project(e, xyz) for e in self.edges), key=lambda bd: bd[1])
        if dist > self.tol:
            raise MedialCadError(f"a split end is {dist:.3g} away from every edge of the face")
        return best


def _line_edges(boundary, face, polylines):
    """``Part.LineSegment`` edges along polylines ``(points, start, end)`` in
    the boundary's frame; boundary ends are moved onto the face's edges."""
    from .writeback import _straight_runs

    Part = _part()
    snap = _Snapper(boundary, face)
    key_tol = 1e-9 * boundary.diagonal
    points = {}

    def point(xy, on_boundary=None):
        key = (round(xy[0] / key_tol), round(xy[1] / key_tol))
        if key not in points:
            points[key] = (snap.point(*on_boundary) if on_boundary is not None
                           else boundary.frame.to_3d([xy])[0])
        return _vec(points[key])

    out = []
    for pts, start, end in polylines:
        pts = _straight_runs(np.asarray(pts, float))
        vs = [point(pts[0], start)] + [point(p) for p in pts[1:-1]] + [point(pts[-1], end)]
        out.append([Part.LineSegment(a, b).toShape() for a, b in zip(vs[:-1], vs[1:])])
    return out


def _polyline_edge(points):
    """One ``Part.Edge`` along 3-D ``points``: a line segment for two
    points, else a degree-1 B-spline (parameter = arc length)."""
    Part = _part()
    if len(points) == 2:
        return Part.LineSegment(_vec(points[0]), _vec(points[1])).toShape()
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))])
    bs = Part.BSplineCurve()
    bs.buildFromPolesMultsKnots([_vec(p) for p in points], [2] + [1] * (len(points) - 2) + [2],
                                [float(v) for v in s], False, 1)
    return bs.toShape()


def _four_sided_edges(decomposition, face):
    """The Part twin of :func:`medial_cad.cad.subdivide.four_sided_edges`:
    one edge per split edge of the mesh's template layout (between its
    vertices) and one line per template spoke."""
    from ..meshing.templates import TemplateKind, template_layout
    from .subdivide import _spokes_inside, graph_vertex_curves
    from .writeback import _straight_runs

    boundary = decomposition.singularities.medial_axis.boundary
    frame = boundary.frame
    layout = template_layout(decomposition)
    graph = layout.graph
    on_curve = graph_vertex_curves(graph)
    snap = _Snapper(boundary, face)
    points = {}

    def vertex(v):
        if v not in points:
            points[v] = snap.point(*on_curve[v]) if v in on_curve else frame.to_3d([graph.vertices[v]])[0]
        return points[v]

    edges, problems = [], []
    for e in graph.edges:
        if e.on_boundary:
            continue
        pts = frame.to_3d(_straight_runs(np.asarray(e.points, float)))
        pts[0], pts[-1] = vertex(e.start), vertex(e.end)
        edges.append(_polyline_edge(pts))
    for tpl in layout.templates:
        if tpl.kind is not TemplateKind.MIDPOINT:
            continue
        if not _spokes_inside(decomposition.blocks[tpl.block], tpl, boundary.diagonal):
            problems.append(f"block {tpl.block}: a template spoke leaves the block")
            continue
        centre = frame.to_3d([tpl.centre])[0]
        edges.extend(_polyline_edge(np.array([centre, vertex(int(v))])) for v in layout.spoke_vertices(tpl))
    return edges, problems


def split_edges(decomposition, face, four_sided: bool = False):
    """``(edges, problems)``: the decomposition of ``face``'s boundary as
    ``Part.Edge`` lying on it: the splits (one line segment per straight
    run), or with ``four_sided`` the edges cutting every block into the quad
    mesh's four-sided sub-blocks (template spokes included) and the blocks
    whose spokes would leave them (not subdivided)."""
    if four_sided:
        return _four_sided_edges(decomposition, face)
    boundary = decomposition.singularities.medial_axis.boundary
    polylines = [(sp.points, sp.start, sp.end) for sp in decomposition.splits]
    return [e for es in _line_edges(boundary, face, polylines) for e in es], []


@dataclasses.dataclass(frozen=True, eq=False)
class PartSplit:
    """The outcome of :func:`split_faces`.

    Attributes
    ----------
    shape : Part.Shape — the input shape with its faces cut
    faces : tuple of tuple of Part.Face — per input face, the faces it became
    """

    shape: object
    faces: tuple


def _inner_point(face) -> np.ndarray:
    """A point well inside a face: the centroid of its largest mesh triangle."""
    bb = face.BoundBox
    points, triangles = face.tessellate(0.05 * max(bb.DiagonalLength, 1e-300))
    pts = np.array([_xyz(p) for p in points])
    tri = np.array(triangles, int)
    if len(tri) == 0:
        raise MedialCadError("FreeCAD could not triangulate a partitioned face")
    a, b, c = pts[tri[:, 0]], pts[tri[:, 1]], pts[tri[:, 2]]
    k = int(np.argmax(np.linalg.norm(np.cross(b - a, c - a), axis=1)))
    return (a[k] + b[k] + c[k]) / 3.0


def _on_face(candidate, face, frame: Frame, tol: float) -> bool:
    """Whether ``candidate`` (a face of the cut shape) lies inside ``face``."""
    p = _inner_point(candidate)
    off_plane = abs(float((p - np.asarray(frame.origin)) @ frame.normal))
    return off_plane <= tol and face.isInside(_vec(p), tol, True)


def _leaves(shape) -> list:
    """The non-compound shapes inside ``shape`` (itself when not a compound)."""
    if shape.ShapeType != "Compound":
        return [shape]
    return [leaf for child in shape.childShapes() for leaf in _leaves(child)]


def split_faces(shape, faces, edges_per_face, frames) -> PartSplit:
    """Cut ``faces`` of ``shape`` (a face, shell, solid or compound) with the
    edges lying on each, in one ``generalFuse``.

    ``edges_per_face[i]`` are ``Part.Edge`` on ``faces[i]``, ``frames[i]`` its
    frame. The result keeps the shape's structure (a solid stays one solid
    whose faces are cut; a compound stays a compound of its cut members).
    """
    tools = [e for es in edges_per_face for e in es]
    if not tools:
        return PartSplit(shape, tuple((f,) for f in faces))
    Part = _part()
    leaves = _leaves(shape)  # generalFuse maps no pieces to a compound argument
    _, pieces = leaves[0].generalFuse(leaves[1:] + tools, 0.0)
    new = [list(pieces[i]) for i in range(len(leaves))]
    if not all(new):
        raise MedialCadError("FreeCAD's generalFuse lost part of the shape while cutting it")
    flat = [p for ps in new for p in ps]
    cut = flat[0] if len(flat) == 1 and shape.ShapeType != "Compound" else Part.Compound(flat)
    tol = 1e-7 * max(shape.BoundBox.DiagonalLength, 1e-300)
    per_face = []
    for face, frame in zip(faces, frames):
        mine = tuple(f for f in cut.Faces if _on_face(f, face, frame, tol))
        if not mine:
            raise MedialCadError("none of the cut faces lies on a partitioned face")
        per_face.append(mine)
    return PartSplit(cut, tuple(per_face))


def block_of_faces(faces, decomposition) -> list:
    """For each ``Part.Face`` of a partition, the block it lies in."""
    import shapely

    frame = decomposition.singularities.medial_axis.boundary.frame
    blocks = decomposition.blocks
    out = []
    for f in faces:
        p = shapely.Point(frame.to_2d([_inner_point(f)])[0])
        out.append(int(np.argmin([blk.polygon.distance(p) for blk in blocks])))
    return out
