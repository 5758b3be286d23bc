"""OCC faces in every flavour give the same boundary and medial axis (issue 2)."""

import math

import numpy as np
import pytest

pytest.importorskip("OCP")
bd = pytest.importorskip("build123d")
cq = pytest.importorskip("cadquery")

import shapely  # noqa: E402

from medial_cad import (Boundary, InvalidFaceError, UnsupportedInputError, VertexKind,  # noqa: E402
                        medial_axis)
from medial_cad.core import shapes  # noqa: E402

pytestmark = pytest.mark.cad


def _global_vertices(axis):
    """Vertex positions in 3-D with their kinds, sorted for comparison."""
    xyz = axis.boundary.frame.to_3d(axis.vertex_positions)
    order = np.lexsort(np.round(xyz, 6).T[::-1])
    return xyz[order], axis.vertex_kinds[order]


L_POINTS = [(0, 0), (100, 0), (100, 40), (40, 40), (40, 100), (0, 100)]


def _flavours():
    """The same L-shaped face with a round hole, five ways."""
    poly = shapely.Polygon(L_POINTS, [shapely.Point(20, 20).buffer(8, quad_segs=64).exterior.coords[::-1]])
    with bd.BuildSketch() as sk:
        bd.Polygon(*L_POINTS, align=None)
        with bd.Locations((20, 20)):
            bd.Circle(8, mode=bd.Mode.SUBTRACT)
    b123 = sk.sketch.face()
    cq_face = cq.Face.makeFromWires(cq.Wire.makePolygon([(x, y, 0) for x, y in L_POINTS], close=True),
                                    [cq.Wire.makeCircle(8, cq.Vector(20, 20, 0), cq.Vector(0, 0, 1))])
    tilted = b123.moved(bd.Location((10, -5, 30), (35, 20, 60)))
    return {"polygon": poly, "build123d": b123, "topods": b123.wrapped, "cadquery": cq_face, "tilted": tilted}


def test_flavours_give_the_same_medial_axis(strict):
    faces = _flavours()
    axes = {name: medial_axis(Boundary.from_face(f, options=strict) if name != "polygon"
                              else Boundary.from_polygon(f, options=strict), strict)
            for name, f in faces.items()}
    ref_xyz, ref_kinds = _global_vertices(axes["build123d"])
    assert (ref_kinds == VertexKind.FINITE_CONTACT).sum() == 0
    for name in ("topods", "cadquery"):
        xyz, kinds = _global_vertices(axes[name])
        np.testing.assert_allclose(xyz, ref_xyz, atol=1e-6)
        assert np.array_equal(kinds, ref_kinds)
        assert len(axes[name].edges) == len(axes["build123d"].edges)
    # the tilted copy: same vertices after moving the reference the same way
    loc = bd.Location((10, -5, 30), (35, 20, 60))
    moved = np.array([tuple((loc * bd.Location(tuple(p))).position) for p in ref_xyz])
    xyz, kinds = _global_vertices(axes["tilted"])
    order = np.lexsort(np.round(moved, 6).T[::-1])
    np.testing.assert_allclose(xyz, moved[order], atol=1e-6)
    # the polygon's circle is a 256-gon: same junctions within its chordal error
    poly_axis = axes["polygon"]
    junction = lambda a: a.boundary.frame.to_3d(a.vertex_positions[a.vertex_kinds == VertexKind.JUNCTION])  # noqa: E731
    from scipy.spatial import cKDTree

    near = cKDTree(junction(poly_axis)).query(junction(axes["build123d"]))[0]
    assert near.max() < 0.05


def test_face_in_tilted_plane_has_the_flat_answer(strict):
    with bd.BuildSketch(bd.Plane.XY.rotated((30, 20, 10)).offset(5)) as sk:
        bd.Rectangle(100, 25)
    axis = medial_axis(Boundary.from_face(sk.sketch.face(), options=strict), strict)
    assert axis.count(VertexKind.JUNCTION) == 2 and axis.count(VertexKind.FLARE_END) == 4
    j = axis.vertex_positions[axis.vertex_kinds == VertexKind.JUNCTION]
    assert np.linalg.norm(j[0] - j[1]) == pytest.approx(75.0, abs=1e-6)
    b = axis.boundary
    assert b.area == pytest.approx(2500.0)
    # the frame maps samples onto the face's plane
    plane_normal = np.array(tuple(bd.Plane.XY.rotated((30, 20, 10)).z_dir))
    assert abs(abs(b.frame.normal @ plane_normal) - 1) < 1e-12


def test_curved_cad_edges_are_exact(strict):
    ell = medial_axis(Boundary.from_face(bd.Ellipse(50, 20).face(), options=strict), strict)
    xyz = ell.boundary.frame.to_3d(ell.vertex_positions)
    np.testing.assert_allclose(np.sort(xyz[:, 0]), [-42.0, 42.0], atol=1e-6)
    assert all(v.kind == VertexKind.CURVATURE_CONTACT for v in ell.vertices)
    slot = medial_axis(Boundary.from_face(bd.SlotOverall(130, 30).face(), options=strict), strict)
    assert [v.kind for v in slot.vertices] == [VertexKind.FINITE_CONTACT] * 2
    assert [v.max_medial_angle for v in slot.vertices] == pytest.approx([math.pi] * 2)
    spline = bd.Face(bd.Wire([bd.Spline((0, 0), (50, 20), (100, 0)), bd.Line((100, 0), (0, 0))]))
    b = Boundary.from_face(spline, options=strict)
    assert b.area == pytest.approx(spline.area, rel=1e-9)
    assert {c.kind for c in b.curves} == {"line", "nurbs"}


def test_annulus_from_cad(strict):
    axis = medial_axis(Boundary.from_face((bd.Circle(40) - bd.Circle(20)).face(), options=strict), strict)
    (e,) = axis.edges
    centre = axis.boundary.frame.to_2d([[0, 0, 0]])[0]
    np.testing.assert_allclose(np.linalg.norm(e.points - centre, axis=1), 30.0, rtol=1e-4)


def test_edge_ids_name_cad_edges(strict):
    from OCP.TopAbs import TopAbs_EDGE
    from OCP.TopExp import TopExp
    from OCP.TopTools import TopTools_IndexedMapOfShape

    face = _flavours()["build123d"]
    b = Boundary.from_face(face, options=strict)
    edges = TopTools_IndexedMapOfShape()
    TopExp.MapShapes_s(face.wrapped, TopAbs_EDGE, edges)
    assert sorted(b.curve_ids) == list(range(edges.Size()))
    # each curve's end points lie on its CAD edge
    for ci, crv in enumerate(b.curves):
        edge = bd.Edge(edges.FindKey(b.curve_ids[ci] + 1))
        for p in (crv.start, crv.end):
            xyz = b.frame.to_3d(p)[0]
            assert edge.distance_to(bd.Vector(*xyz)) < 1e-7


def test_bad_cad_input():
    cyl = bd.Cylinder(10, 20).faces().filter_by(bd.GeomType.CYLINDER)[0]
    with pytest.raises(InvalidFaceError, match="not planar"):
        Boundary.from_face(cyl)
    with pytest.raises(UnsupportedInputError):
        Boundary.from_face(bd.Box(1, 1, 1))
    with pytest.raises(UnsupportedInputError):
        Boundary.from_face(42)


def test_shapes_match_cad_versions(strict):
    """The core's built-in rectangle equals the CAD one."""
    core = medial_axis(shapes.rectangle(100, 25).boundary(options=strict), strict)
    cad = medial_axis(Boundary.from_face(bd.Rectangle(100, 25, align=bd.Align.MIN).face(), options=strict), strict)
    a, _ = _global_vertices(core)
    b, _ = _global_vertices(cad)
    np.testing.assert_allclose(a, b, atol=1e-6)
