"""Split edges and partitioned faces back in OCC, in the input's flavour (issue 6)."""

import numpy as np
import pytest

pytest.importorskip("OCP")
bd = pytest.importorskip("build123d")
cq = pytest.importorskip("cadquery")

import medial_cad  # noqa: E402
from medial_cad.cad.build import as_occ_face  # noqa: E402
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


@pytest.fixture(scope="module")
def four_sided_results():
    """Every paper face partitioned with ``four_sided=True``, and its mesh
    without smoothing (nodes exactly on the template structure)."""
    out = {}
    for name, s in PAPER.items():
        result = medial_cad.partition(s, four_sided=True)
        out[name] = (result, medial_cad.mesh(result.decomposition, smoothing=0))
    return out


def _border(sb) -> np.ndarray:
    """Node indices round a sub-block's grid."""
    g = sb.nodes
    return np.concatenate([g[:, 0], g[-1, :], g[::-1, -1], g[0, ::-1]])


@pytest.mark.parametrize("name", list(PAPER))
def test_four_sided_faces_are_the_mesh_sub_blocks(four_sided_results, name):
    result, mesh = four_sided_results[name]
    wb = result.cad
    assert not wb.problems
    frame, tol = result.boundary.frame, 1e-7 * result.boundary.diagonal
    subs = {(sb.block, sb.part): sb for sb in mesh.sub_blocks}
    keys = list(zip(wb.face_blocks, wb.face_parts))
    assert sorted(keys) == sorted(subs)  # one CAD face per mesh sub-block, and back
    assert_tiles(wb.faces, as_occ_face(PAPER[name]), frame)
    for face, key, corners in zip(wb.faces, keys, wb.face_corners):
        sb = subs[key]
        g = sb.nodes
        mesh_corners = mesh.points[[g[0, 0], g[-1, 0], g[-1, -1], g[0, -1]]]
        np.testing.assert_allclose(corners, mesh_corners, atol=tol)
        # every vertex of the face is a node on the sub-block's border, the
        # four corners among them
        ring = mesh.points[_border(sb)]
        pts = frame.to_2d(vertex_points(face))
        d = np.linalg.norm(pts[:, None] - ring[None], axis=2).min(axis=1)
        assert d.max() < tol, (key, d.max())
        assert np.all(np.linalg.norm(pts[:, None] - corners[None], axis=2).min(axis=0) < tol)
        p = mesh.points[np.stack([g[:-1, :-1], g[1:, :-1], g[1:, 1:], g[:-1, 1:]], axis=-1).reshape(-1, 4)]
        x, y = p[..., 0], p[..., 1]
        quads_area = 0.5 * np.sum(x * np.roll(y, -1, axis=1) - np.roll(x, -1, axis=1) * y)
        # and the face has the sub-block's area, up to the chords of the mesh's
        # border (within sagitta x h of curved sides; bends of a split cut)
        perimeter = np.sum(np.linalg.norm(np.diff(ring, axis=0), axis=1))
        assert quads_area == pytest.approx(area(face), abs=0.01 * perimeter * mesh.size)


def test_four_sided_spokes_end_at_the_nearest_point_of_each_side(four_sided_results):
    # the ellipse's 3-sided ends: the spoke to the curved side ends where that
    # side is nearest the centre, which is not the side's arc-length midpoint
    # (the ellipse's vertex on the x axis)
    import shapely

    from medial_cad.meshing.templates import template_layout

    result, _ = four_sided_results["ellipse"]
    b = result.boundary
    (curve,) = b.curves
    dense = curve.evaluate(np.linspace(curve.t0, curve.t1, 20_001))
    ends = 0
    for tpl in template_layout(result.decomposition).templates:
        if tpl.m != 3:
            continue
        region = result.blocks[tpl.block].polygon.buffer(1e-3 * b.diagonal)
        side = dense[[region.contains(shapely.Point(q)) for q in dense]]
        on_curve = [m for m in tpl.spoke_ends if np.min(np.linalg.norm(dense - m, axis=1)) < 1e-3 * b.diagonal]
        assert len(on_curve) == 1
        end = on_curve[0]
        assert np.linalg.norm(end - tpl.centre) == pytest.approx(np.linalg.norm(side - tpl.centre, axis=1).min(),
                                                                 rel=1e-4)
        assert abs(end[1]) > 0.05 * np.ptp(side[:, 1])
        ends += 1
    assert ends == 2
