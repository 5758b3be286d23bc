"""Split edges and partitioned faces back in OCC, in the input's flavour (issue 6)."""

import math

import numpy as np
import pytest

pytest.importorskip("OCP")
bd = pytest.importorskip("build123d")
cq = pytest.importorskip("cadquery")

import medial_cad  # noqa: E402
from medial_cad.cad.build import as_occ_face, face_from_loops  # noqa: E402
from medial_cad.cad.subdivide import side_midpoints  # noqa: E402
from medial_cad.cad.writeback import write_back  # noqa: E402
from medial_cad.core import shapes  # noqa: E402

from tests.cad.occ_checks import area, assert_tiles, distance, valid, vertex_points  # noqa: E402

pytestmark = pytest.mark.cad

PAPER = {s.name: s for s in shapes.paper_set()}


@pytest.fixture(scope="module")
def build123d_results():
    """Every paper face built as a build123d Face and partitioned once."""
    return {name: medial_cad.partition(bd.Face(as_occ_face(s))) for name, s in PAPER.items()}


def test_converted_faces_have_the_shapes_area():
    for s in PAPER.values():
        face = as_occ_face(s)
        assert valid(face)
        assert area(face) == pytest.approx(s.boundary().area, rel=1e-6)


@pytest.mark.parametrize("name", list(PAPER))
def test_build123d_faces_partition(build123d_results, name):
    result = build123d_results[name]
    face = result.source
    faces = result.faces
    assert all(isinstance(f, bd.Face) for f in faces)
    assert all(isinstance(e, bd.Edge) for e in result.split_edges)
    assert len(faces) == len(result.blocks)
    assert_tiles(faces, face, result.boundary.frame)
    # each face's area is its block's (the block's comes from the exact curves)
    for f, blk in zip(faces, result.blocks):
        assert area(f) == pytest.approx(blk.area, rel=1e-5, abs=1e-9 * area(face))


@pytest.mark.parametrize("name", list(PAPER))
def test_split_edges_are_lines_ending_on_the_face(build123d_results, name):
    from OCP.BRepAdaptor import BRepAdaptor_Curve
    from OCP.GeomAbs import GeomAbs_Line

    result = build123d_results[name]
    edges = [e.wrapped for e in result.split_edges]
    assert all(BRepAdaptor_Curve(e).GetType() == GeomAbs_Line for e in edges)
    frame = result.boundary.frame
    ends = vertex_points(bd.Compound(result.split_edges).wrapped) if edges else np.zeros((0, 3))
    from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeVertex
    from OCP.gp import gp_Pnt

    outer = bd.Wire(result.source.outer_wire().wrapped)
    wires = [outer] + list(result.source.inner_wires())
    for sp in result.decomposition.splits:
        for end, xy in ((sp.start, sp.points[0]), (sp.end, sp.points[-1])):
            if end is None:
                continue
            target = frame.to_3d([xy])[0]
            near = ends[np.argmin(np.linalg.norm(ends - target, axis=1))]
            assert np.linalg.norm(near - target) < 1e-6 * result.boundary.diagonal
            vertex = BRepBuilderAPI_MakeVertex(gp_Pnt(*near)).Vertex()
            assert min(distance(vertex, w) for w in wires) < 1e-7


@pytest.mark.parametrize("name", list(PAPER))
def test_cadquery_faces_partition(build123d_results, name):
    # the same geometry as a cadquery Face: same decomposition, cadquery faces out
    result = build123d_results[name]
    cq_face = cq.Face(result.source.wrapped)
    wb = write_back(result.decomposition, cq_face)
    assert len(wb.faces) == len(result.blocks)
    assert_tiles(wb.faces, cq_face, result.boundary.frame)


def test_native_cadquery_face_comes_back_as_cadquery():
    points = [(0, 0, 0), (100, 0, 0), (100, 40, 0), (40, 40, 0), (40, 100, 0), (0, 100, 0)]
    face = cq.Face.makeFromWires(cq.Wire.makePolygon(points, close=True))
    result = medial_cad.partition(face)
    assert all(isinstance(f, cq.Face) for f in result.faces)
    assert all(isinstance(e, cq.Edge) for e in result.split_edges)
    assert len(result.faces) == len(result.blocks) == 2
    assert_tiles(result.faces, face, result.boundary.frame)


def test_tilted_build123d_face_keeps_its_plane():
    with bd.BuildSketch(bd.Plane.XY.rotated((30, 20, 10)).offset(5)) as sk:
        bd.Polygon((0, 0), (100, 0), (100, 40), (40, 40), (40, 100), (0, 100), align=None)
        with bd.Locations((20, 20)):
            bd.Circle(8, mode=bd.Mode.SUBTRACT)
    face = sk.sketch.face()
    result = medial_cad.partition(face)
    assert len(result.faces) == len(result.blocks) > 1
    assert_tiles(result.faces, face, result.boundary.frame)
    normal = np.array(tuple(face.normal_at()))
    for f in result.faces:
        assert abs(abs(np.dot(tuple(f.normal_at()), normal)) - 1) < 1e-9
        assert distance(f.wrapped, face.wrapped) < 1e-9


def test_topods_and_shapely_inputs_give_topods_faces():
    from OCP.TopoDS import TopoDS_Face

    import shapely

    face = as_occ_face(shapes.l_shape())
    for given in (face, shapely.Polygon([(0, 0), (100, 0), (100, 40), (40, 40), (40, 100), (0, 100)]),
                  shapes.l_shape()):
        result = medial_cad.partition(given)
        assert all(isinstance(f, TopoDS_Face) for f in result.faces)
        assert sum(area(f) for f in result.faces) == pytest.approx(6400.0, rel=1e-12)


def test_four_sided_subdivides_polygons_into_quads():
    for sides in (3, 5, 6):
        s = shapes.regular_polygon(sides)
        result = medial_cad.partition(s, four_sided=True)
        assert len(result.blocks) == 1 and result.blocks[0].sides == sides
        faces = result.faces
        assert len(faces) == sides
        assert_tiles(faces, as_occ_face(s), result.boundary.frame)
        for f in faces:  # corner, side midpoint, centre, side midpoint
            assert len(vertex_points(f)) == 4
        assert result.cad.face_blocks == (0,) * sides


def test_side_midpoints_halve_the_exact_sides():
    # a quarter disc: two straight sides of length 10 and an arc of length 5π
    outer = (medial_cad.Line((0, 0), (10, 0)), medial_cad.Arc((0, 0), 10, 0.0, math.pi / 2),
             medial_cad.Line((0, 10), (0, 0)))
    result = medial_cad.partition(shapes.Shape("quarter", outer))
    (blk,) = result.blocks
    mids = sorted((tuple(np.round(m, 9)) for m, _ in side_midpoints(blk, result.boundary)))
    r = 10 / math.sqrt(2)
    assert len(mids) == 3
    np.testing.assert_allclose(sorted(mids), sorted([(0, 5), (5, 0), (round(r, 9), round(r, 9))]), atol=1e-7)


def test_face_from_loops_rejects_open_loops():
    with pytest.raises(medial_cad.InvalidFaceError):
        face_from_loops((medial_cad.Line((0, 0), (1, 0)), medial_cad.Line((1, 0), (1, 1))))
