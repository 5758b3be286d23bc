"""STEP in, STEP out, and faces of a solid partitioned in place (issue 6)."""

import os

import numpy as np
import pytest

pytest.importorskip("OCP")

from OCP.TopAbs import TopAbs_FACE, TopAbs_SOLID  # noqa: E402

from medial_cad import InvalidFaceError, ReadError, WriteError  # noqa: E402
from medial_cad.cad.build import as_occ_face  # noqa: E402
from medial_cad.cad.step import partition_shape, read_step, shape_faces, write_step  # noqa: E402
from medial_cad.core import shapes  # noqa: E402

from tests.cad.occ_checks import area, assert_tiles, sub_shapes, valid, volume  # noqa: E402

pytestmark = pytest.mark.cad


def compound(faces):
    from OCP.BRep import BRep_Builder
    from OCP.TopoDS import TopoDS_Compound

    comp = TopoDS_Compound()
    builder = BRep_Builder()
    builder.MakeCompound(comp)
    for f in faces:
        builder.Add(comp, f)
    return comp


def moved(shape, dx=0.0, dy=0.0, dz=0.0):
    from OCP.BRepBuilderAPI import BRepBuilderAPI_Transform
    from OCP.gp import gp_Trsf, gp_Vec

    t = gp_Trsf()
    t.SetTranslation(gp_Vec(dx, dy, dz))
    return BRepBuilderAPI_Transform(shape, t, True).Shape()


def plate_solid(thickness=10.0, shape=None):
    """The plate with two holes (or ``shape``) extruded by ``thickness``."""
    from OCP.BRepPrimAPI import BRepPrimAPI_MakePrism
    from OCP.gp import gp_Vec

    face = as_occ_face(shape or shapes.plate_with_holes())
    return BRepPrimAPI_MakePrism(face, gp_Vec(0, 0, thickness)).Shape()


@pytest.fixture(scope="module")
def plate_step(tmp_path_factory):
    path = tmp_path_factory.mktemp("step") / "plate.step"
    write_step(plate_solid(), path)
    return path


def test_round_trip_keeps_faces_and_names(tmp_path):
    faces = [moved(as_occ_face(s), dy=300 * i) for i, s in
             enumerate([shapes.l_shape(), shapes.annulus(), shapes.indents()])]
    src = tmp_path / "faces.step"
    write_step(compound(faces), src)
    shape = read_step(src)
    got = shape_faces(shape)
    assert [round(area(f), 6) for f in got] == [round(area(f), 6) for f in faces]
    result = partition_shape(shape)
    out = tmp_path / "blocks.step"
    write_step(result.shape, out, result.names)
    back, names = read_step(out, with_names=True)
    back_faces = shape_faces(back)
    n_blocks = sum(len(p.blocks) for p in result.partitions.values())
    assert len(back_faces) == n_blocks == len(result.names)
    assert sorted(names) == sorted(n for _, n in result.names)
    assert "face2_block1" in names and all(n.startswith("face") for n in names)
    # the faces named after face i's blocks tile face i
    for i, f in enumerate(faces, 1):
        mine = [g for g, n in zip(back_faces, names) if n.startswith(f"face{i}_")]
        assert len(mine) == len(result.partitions[i].blocks)
        assert_tiles(mine, f, result.partitions[i].boundary.frame)


def test_solid_face_is_imprinted_in_place(tmp_path):
    # an extruded annulus (quick to partition; the CLI test takes the plate)
    write_step(plate_solid(shape=shapes.annulus()), tmp_path / "ring.step")
    solid = read_step(tmp_path / "ring.step")
    faces = shape_faces(solid)
    top = max(range(len(faces)), key=lambda i: area(faces[i]) if _z(faces[i]) > 5 else -1) + 1
    result = partition_shape(solid, faces=[top])
    new = result.shape
    assert len(sub_shapes(new, TopAbs_SOLID)) == 1 and valid(new)
    assert volume(new) == pytest.approx(volume(solid), rel=1e-9)
    blocks = result.partitions[top].blocks
    new_faces = shape_faces(new)
    assert len(new_faces) == len(faces) - 1 + len(blocks)
    pieces = [f for _, f in result.block_faces[top]]
    assert_tiles(pieces, faces[top - 1], result.partitions[top].boundary.frame)
    # the untouched faces: as many, with the same areas
    untouched = sorted(area(f) for i, f in enumerate(faces, 1) if i != top)
    rest = sorted(area(f) for f in new_faces if not any(f.IsSame(p) for p in pieces))
    np.testing.assert_allclose(rest, untouched, rtol=1e-9)


def _z(face):
    from OCP.BRepGProp import BRepGProp
    from OCP.GProp import GProp_GProps

    props = GProp_GProps()
    BRepGProp.SurfaceProperties_s(face, props)
    return props.CentreOfMass().Z()


def test_face_selection_errors(plate_step):
    solid = read_step(plate_step)
    n = len(shape_faces(solid))
    with pytest.raises(InvalidFaceError, match="out of range"):
        partition_shape(solid, faces=[n + 1])
    with pytest.raises(InvalidFaceError, match="out of range"):
        partition_shape(solid, faces=[0])
    cylinder = next(i for i, f in enumerate(shape_faces(solid), 1) if _z(f) == pytest.approx(5.0)
                    and area(f) == pytest.approx(2 * np.pi * 20 * 10))
    with pytest.raises(InvalidFaceError, match="not planar"):
        partition_shape(solid, faces=[cylinder])


def test_no_planar_face_is_an_error(tmp_path):
    from OCP.BRepPrimAPI import BRepPrimAPI_MakeSphere

    path = tmp_path / "ball.step"
    write_step(BRepPrimAPI_MakeSphere(10.0).Shape(), path)
    with pytest.raises(InvalidFaceError, match="no planar face"):
        partition_shape(read_step(path))


def hostile_files(tmp_path, good):
    """Files read_step must refuse, by name."""
    text = good.read_bytes()
    (tmp_path / "empty.step").write_bytes(b"")
    (tmp_path / "truncated.step").write_bytes(text[: len(text) // 2])
    rng = np.random.default_rng(7)
    (tmp_path / "random.step").write_bytes(rng.integers(0, 256, 4096, dtype=np.uint8).tobytes())
    (tmp_path / "garbled.step").write_bytes(text.replace(b"DATA;", b"DATA;\n#1 = ((( ;\n", 1)
                                            .replace(b"ADVANCED_FACE", b"ADVANCED_FAC"))
    (tmp_path / "folder.step").mkdir()
    from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeEdge
    from OCP.gp import gp_Pnt

    write_step(BRepBuilderAPI_MakeEdge(gp_Pnt(0, 0, 0), gp_Pnt(1, 0, 0)).Edge(), tmp_path / "edges.step")
    names = ["missing", "empty", "truncated", "random", "garbled", "folder", "edges"]
    return {n: tmp_path / f"{n}.step" for n in names}


def test_hostile_files_raise_read_error(tmp_path, plate_step):
    for name, path in hostile_files(tmp_path, plate_step).items():
        with pytest.raises(ReadError) as info:
            read_step(path)
        assert "\n" not in str(info.value), name


def test_unwritable_step_leaves_nothing(tmp_path):
    face = as_occ_face(shapes.rectangle())
    with pytest.raises(WriteError):
        write_step(face, tmp_path / "missing" / "out.step")
    target = tmp_path / "dir.step"
    target.mkdir()
    with pytest.raises(WriteError):
        write_step(face, target)
    assert sorted(os.listdir(tmp_path)) == ["dir.step"] and not os.listdir(target)


def test_faces_come_in_map_order(plate_step):
    shape = read_step(plate_step)
    assert len(shape_faces(shape)) == len(sub_shapes(shape, TopAbs_FACE)) == 8


def test_small_rounded_face_read_back_from_step_partitions(tmp_path):
    # long-run face 1601: a rounded rectangle of lines and quarter circles at
    # 1e-3 scale; read back from STEP, a line and its arc end up 5e-8 apart,
    # within their shared vertex's tolerance (OCC counts them joined) but
    # more than 1e-6 of the face: the loop was refused as open
    from medial_cad.core.geometry import Arc, Line
    from medial_cad.cad.occ import face_loops

    r = 0.00014615178074924397
    sweep = 1.5700834059263735
    outer = (Arc([-0.0014461644607859665, -0.00024768044800412134], r, -3.1412361931555317, sweep),
             Line([-0.001446216558112097, -0.0003938322194680475], [-0.0007384159063876881, -0.00039383221946804746]),
             Arc([-0.0007384680037138187, -0.00024768044800412134], r, -1.5704398663606354, sweep),
             Line([-0.0005923162322498926, -0.00024773254533025206], [-0.0005923162322498926, -7.35328713203457e-05]),
             Arc([-0.0007384680037138187, -7.358496864647636e-05], 0.000146151780749244, 0.000356460434261654, sweep),
             Line([-0.0007384159063876881, 7.256680281744976e-05], [-0.001446216558112097, 7.256680281744976e-05]),
             Arc([-0.0014461644607859665, -7.358496864647631e-05], r, 1.5711527872291582, sweep),
             Line([-0.0015923162322498926, -7.353287132034564e-05], [-0.0015923162322498926, -0.00024773254533025206]))
    face = shapes.Shape("rounded_1601", outer)
    path = str(tmp_path / "rounded.step")
    write_step(as_occ_face(face), path)
    back = shape_faces(read_step(path))[0]
    loop, holes, frame, ids = face_loops(back)
    for a, b in zip(loop, loop[1:] + loop[:1]):  # every join exact again
        assert np.hypot(*(a.end - b.start)) <= 1e-12 * 2e-3
    result = partition_shape(read_step(path))
    assert list(result.partitions) == [1] and result.partitions[1].decomposition.valid
    assert len(result.block_faces[1]) == len(result.partitions[1].decomposition.blocks)
