"""OCC faces (OCP: cadquery and build123d both wrap ``TopoDS_Face``) to
loops of core curves in the face's local 2-D frame.

Lines and circles map to exact :class:`~medial_cad.core.geometry.Line` and
:class:`~medial_cad.core.geometry.Arc`; every other curve is converted
exactly (``GeomConvert``) to a B-spline and becomes a
:class:`~medial_cad.core.geometry.Nurbs`.
"""

from __future__ import annotations

import math

import numpy as np

from ..core.boundary import Frame
from ..core.geometry import Arc, EllipticArc, Line, Nurbs
from .joins import close_joins
from ..errors import InvalidFaceError, UnsupportedInputError
from ..options import DEFAULT_OPTIONS, Options

__all__ = ["to_topods_face", "face_loops"]


def _ocp():
    try:
        import OCP  # noqa: F401
    except ImportError as exc:  # pragma: no cover - depends on the extra
        raise UnsupportedInputError("reading CAD faces needs OCP: pip install 'medial_cad[cad]'") from exc


def to_topods_face(face):
    """The ``TopoDS_Face`` inside a build123d/cadquery ``Face`` or a ``TopoDS_Shape``."""
    _ocp()
    from OCP.TopAbs import TopAbs_FACE
    from OCP.TopoDS import TopoDS, TopoDS_Shape

    shape = getattr(face, "wrapped", face)
    if not isinstance(shape, TopoDS_Shape):
        raise UnsupportedInputError(
            f"expected a TopoDS_Face, a build123d Face or a cadquery Face, got {type(face).__name__}")
    if shape.IsNull() or shape.ShapeType() != TopAbs_FACE:
        raise UnsupportedInputError("the shape given is not a face")
    return TopoDS.Face_s(shape)


def _plane_frame(face) -> Frame:
    from OCP.BRepAdaptor import BRepAdaptor_Surface
    from OCP.BRep import BRep_Tool
    from OCP.GeomAbs import GeomAbs_Plane
    from OCP.GeomLib import GeomLib_IsPlanarSurface
    from OCP.TopAbs import TopAbs_REVERSED

    surf = BRepAdaptor_Surface(face)
    if surf.GetType() == GeomAbs_Plane:
        pln = surf.Plane()
    else:
        check = GeomLib_IsPlanarSurface(BRep_Tool.Surface_s(face), 1e-7)
        if not check.IsPlanar():
            raise InvalidFaceError("the face is not planar; medial_cad partitions planar faces only")
        pln = check.Plan()
    ax = pln.Position()
    o, x, y = ax.Location(), ax.XDirection(), ax.YDirection()
    origin = (o.X(), o.Y(), o.Z())
    xd = np.array([x.X(), x.Y(), x.Z()])
    yd = np.array([y.X(), y.Y(), y.Z()])
    normal = np.cross(xd, yd)
    d = ax.Direction()
    sign = float(np.sign(normal @ np.array([d.X(), d.Y(), d.Z()])))
    if face.Orientation() == TopAbs_REVERSED:
        sign = -sign
    if sign < 0:  # make the local frame right-handed about the face's outward normal
        yd = -yd
    return Frame(origin, tuple(xd), tuple(yd))


def _vertex_points(edge, frame: Frame, p_first, p_last):
    """The 2-D points of an edge's first and last vertex (in the curve's own
    direction), each only if it lies within its tolerance of the curve's
    end there and within 1e-3 of the edge's length (a reader's repair can
    swell a tolerance over a vertex moved far off its edge); else the
    curve's end."""
    from OCP.BRep import BRep_Tool
    from OCP.TopExp import TopExp

    # without the edge's orientation: the vertices at the curve's first and
    # last parameter (the caller reverses the curve of a reversed edge)
    v_first, v_last = TopExp.FirstVertex_s(edge), TopExp.LastVertex_s(edge)
    out = []
    reach = 1e-3 * float(np.hypot(*(p_last - p_first)))
    for v, end in ((v_first, p_first), (v_last, p_last)):
        if v.IsNull():
            out.append(end)
            continue
        p = BRep_Tool.Pnt_s(v)
        q = frame.to_2d([[p.X(), p.Y(), p.Z()]])[0]
        gap = np.hypot(*(q - end))
        out.append(q if gap <= min(2 * BRep_Tool.Tolerance_s(v), reach) else end)
    return out


def _edge_curve(edge, frame: Frame):
    from OCP.BRep import BRep_Tool
    from OCP.BRepAdaptor import BRepAdaptor_Curve
    from OCP.Geom import Geom_TrimmedCurve
    from OCP.GeomAbs import GeomAbs_Circle, GeomAbs_Ellipse, GeomAbs_Line
    from OCP.GeomConvert import GeomConvert
    from OCP.TColStd import TColStd_Array1OfReal
    from OCP.TopAbs import TopAbs_REVERSED

    adaptor = BRepAdaptor_Curve(edge)
    first, last = adaptor.FirstParameter(), adaptor.LastParameter()
    kind = adaptor.GetType()

    def pt(u):
        p = adaptor.Value(u)
        return frame.to_2d([[p.X(), p.Y(), p.Z()]])[0]

    if kind == GeomAbs_Line:
        # from its vertices: neighbours share them exactly, where the line's
        # own ends may stray up to the vertex tolerance (a STEP reader that
        # dropped a tiny edge leaves such a gap, closed in OCC's sense)
        curve = Line(*_vertex_points(edge, frame, pt(first), pt(last)))
    elif kind == GeomAbs_Ellipse:
        el = adaptor.Ellipse()
        pos = el.Position()
        c, xdir = pos.Location(), pos.XDirection()
        centre = frame.to_2d([[c.X(), c.Y(), c.Z()]])[0]
        xv = np.array([xdir.X(), xdir.Y(), xdir.Z()])
        rot = math.atan2(xv @ np.asarray(frame.y_axis), xv @ np.asarray(frame.x_axis))
        axis = pos.Direction()
        if float(np.array([axis.X(), axis.Y(), axis.Z()]) @ frame.normal) > 0:
            curve = EllipticArc(centre, el.MajorRadius(), el.MinorRadius(), rot, first, last)
        else:  # seen from the other side the parameter runs backwards
            curve = EllipticArc(centre, el.MajorRadius(), el.MinorRadius(), rot, -last, -first).reversed()
    elif kind == GeomAbs_Circle:
        circ = adaptor.Circle()
        c = circ.Location()
        centre = frame.to_2d([[c.X(), c.Y(), c.Z()]])[0]
        axis = circ.Axis().Direction()
        sign = math.copysign(1.0, float(np.array([axis.X(), axis.Y(), axis.Z()]) @ frame.normal))
        p0 = pt(first) - centre
        curve = Arc(centre, circ.Radius(), math.atan2(p0[1], p0[0]), sign * (last - first))
    else:
        geom = BRep_Tool.Curve_s(edge, first, last)
        bs = GeomConvert.CurveToBSplineCurve_s(Geom_TrimmedCurve(geom, first, last))
        n, deg = bs.NbPoles(), bs.Degree()
        knots = TColStd_Array1OfReal(1, n + deg + 1)
        bs.KnotSequence(knots)
        poles = np.array([[bs.Pole(i).X(), bs.Pole(i).Y(), bs.Pole(i).Z()] for i in range(1, n + 1)])
        weights = np.array([bs.Weight(i) for i in range(1, n + 1)]) if bs.IsRational() else None
        curve = Nurbs(np.array([knots.Value(i) for i in range(1, knots.Length() + 1)]),
                      frame.to_2d(poles), deg, weights)
    if edge.Orientation() == TopAbs_REVERSED:
        curve = curve.reversed()
    return curve


def face_loops(face, options: Options = DEFAULT_OPTIONS):
    """Loops of core curves of an OCC face.

    Returns
    -------
    outer : list of Curve
    holes : list of list of Curve
    frame : Frame — the face's plane (local x, y axes; normal along the face's)
    ids : list of int — for every curve (outer first), the index of its edge
        in ``TopExp.MapShapes(face, TopAbs_EDGE)`` (0-based)
    """
    face = to_topods_face(face)  # first: a clear error when OCP is missing
    from OCP.BRepTools import BRepTools, BRepTools_WireExplorer
    from OCP.TopAbs import TopAbs_EDGE, TopAbs_WIRE
    from OCP.TopExp import TopExp, TopExp_Explorer
    from OCP.TopTools import TopTools_IndexedMapOfShape
    from OCP.TopoDS import TopoDS

    frame = _plane_frame(face)
    edge_map = TopTools_IndexedMapOfShape()
    TopExp.MapShapes_s(face, TopAbs_EDGE, edge_map)
    outer_wire = BRepTools.OuterWire_s(face)
    if outer_wire.IsNull():
        raise InvalidFaceError("the face has no outer wire")
    wires = [outer_wire]
    explorer = TopExp_Explorer(face, TopAbs_WIRE)
    while explorer.More():
        w = TopoDS.Wire_s(explorer.Current())
        if not w.IsSame(outer_wire):
            wires.append(w)
        explorer.Next()
    from OCP.BRep import BRep_Tool

    loops, ids = [], []
    for wire in wires:
        loop, tols = [], []
        walker = BRepTools_WireExplorer(wire, face)
        while walker.More():
            edge = walker.Current()
            loop.append(_edge_curve(edge, frame))
            vertex = walker.CurrentVertex()  # where this edge starts along the wire
            tols.append(0.0 if vertex.IsNull() else BRep_Tool.Tolerance_s(vertex))
            ids.append(edge_map.FindIndex(edge) - 1)
            walker.Next()
        if not loop:
            raise InvalidFaceError("a wire of the face has no edges")
        loops.append(close_joins(loop, tols))
    return loops[0], loops[1:], frame, ids
