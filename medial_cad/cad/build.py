"""Core curves to OCC: edges, wires and planar faces in a face's frame.

The inverse of :func:`medial_cad.cad.occ.face_loops`: a
:class:`~medial_cad.core.geometry.Line` becomes a line segment, an
:class:`~medial_cad.core.geometry.Arc` a circle arc, an
:class:`~medial_cad.core.geometry.EllipticArc` an ellipse arc and a
:class:`~medial_cad.core.geometry.Nurbs` a ``Geom_BSplineCurve`` with the
same knots, poles and weights, all mapped to 3-D through the
:class:`~medial_cad.core.frame.Frame`. Used to hand built-in faces
(``shapes``) and shapely polygons to OCC, and for the split edges.
"""

from __future__ import annotations

import math

import numpy as np

from ..core.frame import Frame
from ..core.geometry import Arc, EllipticArc, Line, Nurbs, Reversed
from ..errors import InvalidFaceError, UnsupportedInputError
from .occ import _ocp

__all__ = ["curve_to_edge", "polyline_to_edges", "face_from_loops", "as_occ_face"]


def _pnt(frame: Frame, xy):
    from OCP.gp import gp_Pnt

    p = frame.to_3d([xy])[0]
    return gp_Pnt(*map(float, p))


def _dir(v):
    from OCP.gp import gp_Dir

    return gp_Dir(*map(float, v))


def _axes(frame: Frame, centre, rotation: float = 0.0, flip: bool = False):
    """gp_Ax2 at ``centre`` (local), normal ±frame normal, x axis at ``rotation``."""
    from OCP.gp import gp_Ax2

    x = np.asarray(frame.x_axis, float)
    y = np.asarray(frame.y_axis, float)
    xdir = math.cos(rotation) * x + math.sin(rotation) * y
    normal = -frame.normal if flip else frame.normal
    return gp_Ax2(_pnt(frame, centre), _dir(normal), _dir(xdir))


def _bspline(curve: Nurbs, frame: Frame):
    from OCP.Geom import Geom_BSplineCurve
    from OCP.TColgp import TColgp_Array1OfPnt
    from OCP.TColStd import TColStd_Array1OfInteger, TColStd_Array1OfReal

    ctrl = np.asarray(curve.control_points, float)
    poles = TColgp_Array1OfPnt(1, len(ctrl))
    for i, p in enumerate(ctrl, 1):
        poles.SetValue(i, _pnt(frame, p))
    values, mults = np.unique(np.asarray(curve.knots, float), return_counts=True)
    knots = TColStd_Array1OfReal(1, len(values))
    mult = TColStd_Array1OfInteger(1, len(values))
    for i, (v, m) in enumerate(zip(values, mults), 1):
        knots.SetValue(i, float(v))
        mult.SetValue(i, int(m))
    if curve.weights is None:
        return Geom_BSplineCurve(poles, knots, mult, int(curve.degree))
    weights = TColStd_Array1OfReal(1, len(ctrl))
    for i, w in enumerate(np.asarray(curve.weights, float), 1):
        weights.SetValue(i, float(w))
    return Geom_BSplineCurve(poles, weights, knots, mult, int(curve.degree))


def curve_to_edge(curve, frame: Frame = Frame()):
    """A ``TopoDS_Edge`` running along ``curve`` (in its direction) in 3-D."""
    _ocp()
    from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeEdge
    from OCP.gp import gp_Circ, gp_Elips

    if isinstance(curve, Reversed):
        from OCP.TopoDS import TopoDS

        return TopoDS.Edge_s(curve_to_edge(curve.base, frame).Reversed())
    if isinstance(curve, Line):
        maker = BRepBuilderAPI_MakeEdge(_pnt(frame, curve.p0), _pnt(frame, curve.p1))
    elif isinstance(curve, Arc):
        # a counter-clockwise circle about ±normal: angle a about -normal is -a
        flip = curve.sweep < 0
        circ = gp_Circ(_axes(frame, curve.centre, flip=flip), curve.radius)
        a0 = curve.start_angle if not flip else -curve.start_angle
        maker = BRepBuilderAPI_MakeEdge(circ, a0, a0 + abs(curve.sweep))
    elif isinstance(curve, EllipticArc):
        a, b, rot = curve.a, curve.b, curve.rotation
        if a < b:  # OCC wants the major radius first: turn the axes by 90°
            a, b, rot = b, a, rot + math.pi / 2
            t0, t1 = curve.t0 - math.pi / 2, curve.t1 - math.pi / 2
        else:
            t0, t1 = curve.t0, curve.t1
        elips = gp_Elips(_axes(frame, curve.centre, rot), a, b)
        maker = BRepBuilderAPI_MakeEdge(elips, t0, t1)
    elif isinstance(curve, Nurbs):
        maker = BRepBuilderAPI_MakeEdge(_bspline(curve, frame))
    else:
        raise UnsupportedInputError(f"cannot convert a {type(curve).__name__} to an OCC edge")
    if not maker.IsDone():
        raise InvalidFaceError(f"OCC could not make an edge of a {type(curve).__name__}")
    return maker.Edge()


def polyline_to_edges(points, frame: Frame = Frame()):
    """Line edges along a (k, 2) polyline, consecutive edges sharing vertices."""
    _ocp()
    from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeEdge, BRepBuilderAPI_MakeVertex

    pts = np.asarray(points, float)
    vertices = [BRepBuilderAPI_MakeVertex(_pnt(frame, p)).Vertex() for p in pts]
    return [BRepBuilderAPI_MakeEdge(a, b).Edge() for a, b in zip(vertices[:-1], vertices[1:])]


def _wire(curves, frame: Frame):
    from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeWire

    maker = BRepBuilderAPI_MakeWire()
    for c in curves:
        maker.Add(curve_to_edge(c, frame))
        if not maker.IsDone():
            raise InvalidFaceError("the face's curves do not join into a closed wire")
    return maker.Wire()


def _oriented(loop, counter_clockwise: bool):
    ring = np.concatenate([c.evaluate(np.linspace(c.t0, c.t1, 65))[:-1] for c in loop])
    x, y = ring[:, 0], ring[:, 1]
    area = 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))
    if (area > 0) == counter_clockwise:
        return list(loop)
    return [c.reversed() for c in reversed(loop)]


def face_from_loops(outer, holes=(), frame: Frame = Frame()):
    """A planar ``TopoDS_Face`` from loops of core curves in the frame's
    plane (reoriented as needed: the face's normal is the frame's)."""
    _ocp()
    outer = _oriented(outer, True)
    holes = [_oriented(h, False) for h in holes]
    from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeFace
    from OCP.BRepCheck import BRepCheck_Analyzer
    from OCP.gp import gp_Ax3, gp_Pln

    plane = gp_Pln(gp_Ax3(_pnt(frame, (0.0, 0.0)), _dir(frame.normal), _dir(frame.x_axis)))
    maker = BRepBuilderAPI_MakeFace(plane, _wire(outer, frame), True)
    for hole in holes:
        maker.Add(_wire(hole, frame))
    if not maker.IsDone():
        raise InvalidFaceError("OCC could not make a face of these loops")
    face = maker.Face()
    if not BRepCheck_Analyzer(face).IsValid():
        raise InvalidFaceError("the face made of these loops is not valid in OCC")
    return face


def as_occ_face(face):
    """A ``TopoDS_Face`` for any input :func:`medial_cad.partition` takes:
    OCC faces as they are, a built-in ``Shape``, a shapely Polygon or a
    :class:`~medial_cad.core.boundary.Boundary` rebuilt from its exact curves."""
    from ..core.boundary import Boundary
    from ..core.shapes import Shape
    from .occ import to_topods_face

    if isinstance(face, Shape):
        return face_from_loops(face.outer, face.holes)
    if isinstance(face, Boundary):
        loops = [[face.curves[i] for i in np.nonzero(face.curve_loop == lp)[0]] for lp in range(face.n_loops)]
        return face_from_loops(loops[0], loops[1:], face.frame)
    import shapely

    if isinstance(face, shapely.Polygon):
        b = Boundary.from_polygon(face)
        return as_occ_face(b)
    return to_topods_face(face)
