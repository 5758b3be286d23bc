"""Measurements of OCC shapes for the write-back and STEP tests."""

import numpy as np


def area(shape) -> float:
    from OCP.BRepGProp import BRepGProp
    from OCP.GProp import GProp_GProps

    props = GProp_GProps()
    BRepGProp.SurfaceProperties_s(getattr(shape, "wrapped", shape), props, 1e-10)
    return props.Mass()


def volume(shape) -> float:
    from OCP.BRepGProp import BRepGProp
    from OCP.GProp import GProp_GProps

    props = GProp_GProps()
    BRepGProp.VolumeProperties_s(getattr(shape, "wrapped", shape), props, 1e-10)
    return props.Mass()


def valid(shape) -> bool:
    from OCP.BRepCheck import BRepCheck_Analyzer

    return BRepCheck_Analyzer(getattr(shape, "wrapped", shape)).IsValid()


def sub_shapes(shape, kind) -> list:
    from OCP.TopExp import TopExp
    from OCP.TopTools import TopTools_IndexedMapOfShape

    found = TopTools_IndexedMapOfShape()
    TopExp.MapShapes_s(getattr(shape, "wrapped", shape), kind, found)
    return [found.FindKey(i) for i in range(1, found.Extent() + 1)]


def distance(a, b) -> float:
    from OCP.BRepExtrema import BRepExtrema_DistShapeShape

    d = BRepExtrema_DistShapeShape(getattr(a, "wrapped", a), getattr(b, "wrapped", b))
    assert d.IsDone()
    return d.Value()


def vertex_points(shape) -> np.ndarray:
    from OCP.BRep import BRep_Tool
    from OCP.TopAbs import TopAbs_VERTEX
    from OCP.TopoDS import TopoDS

    pts = [BRep_Tool.Pnt_s(TopoDS.Vertex_s(v)) for v in sub_shapes(shape, TopAbs_VERTEX)]
    return np.array([[p.X(), p.Y(), p.Z()] for p in pts])


def polygon(face, frame, per_edge: int = 64):
    """The face as a shapely polygon in ``frame`` (its edges sampled)."""
    import shapely
    from OCP.BRepAdaptor import BRepAdaptor_Curve
    from OCP.BRepTools import BRepTools, BRepTools_WireExplorer
    from OCP.TopAbs import TopAbs_REVERSED, TopAbs_WIRE
    from OCP.TopoDS import TopoDS

    face = TopoDS.Face_s(getattr(face, "wrapped", face))
    outer = BRepTools.OuterWire_s(face)
    wires = [outer] + [TopoDS.Wire_s(w) for w in sub_shapes(face, TopAbs_WIRE) if not w.IsSame(outer)]
    rings = []
    for wire in wires:
        pts = []
        walker = BRepTools_WireExplorer(wire, face)
        while walker.More():
            edge = walker.Current()
            c = BRepAdaptor_Curve(edge)
            u = np.linspace(c.FirstParameter(), c.LastParameter(), per_edge)
            if edge.Orientation() == TopAbs_REVERSED:
                u = u[::-1]
            xyz = np.array([[p.X(), p.Y(), p.Z()] for p in map(c.Value, u[:-1])])
            pts.append(frame.to_2d(xyz))
            walker.Next()
        rings.append(np.concatenate(pts))
    return shapely.make_valid(shapely.Polygon(rings[0], rings[1:]))


def assert_tiles(faces, face, frame, rel=1e-9):
    """``faces`` are valid, their areas sum to ``face``'s and they do not overlap."""
    import shapely

    assert all(valid(f) for f in faces)
    total = area(face)
    assert abs(sum(area(f) for f in faces) - total) <= rel * total
    if len(faces) > 1:
        polys = [polygon(f, frame) for f in faces]
        tree = shapely.STRtree(polys)
        for i, j in zip(*tree.query(polys, predicate="intersects")):
            if i < j:
                assert polys[i].intersection(polys[j]).area < 1e-6 * total
