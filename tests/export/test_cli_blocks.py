"""``medial-cad partition IN.step -o OUT.step --blocks ...``: one face's
block structure from the shell, in each format, all-or-nothing."""

import pytest

from medial_cad.cli import main

pytestmark = pytest.mark.cad


@pytest.fixture(scope="module")
def plate_step(tmp_path_factory):
    pytest.importorskip("OCP")
    from medial_cad.cad.build import as_occ_face
    from medial_cad.cad.step import write_step
    from medial_cad.core import shapes

    path = tmp_path_factory.mktemp("blocks_cli") / "plate.step"
    write_step(as_occ_face(shapes.plate_with_holes()), path)
    return path


@pytest.mark.parametrize("name", ["plate.cgns", "plate.xyz", "blockMeshDict", "plate.geo"])
def test_blocks_in_every_format(plate_step, tmp_path, capsys, name):
    if name.endswith(".cgns"):
        pytest.importorskip("h5py")
    out = tmp_path / "blocks.step"
    code = main(["partition", str(plate_step), "-o", str(out), "--blocks", str(tmp_path / name)])
    text = capsys.readouterr().out
    assert code == 0
    assert (tmp_path / name).stat().st_size > 0 and out.exists()
    assert "face 1 blocks: " in text and "boundary patches on 6 CAD edges" in text
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(["blocks.step", name])


def test_blocks_written_to_a_plot3d_file_read_back(plate_step, tmp_path):
    from medial_cad.cad.step import partition_shape, read_step

    from .test_plot3d import read_plot3d

    assert main(["partition", str(plate_step), "-o", str(tmp_path / "b.step"), "--blocks",
                 str(tmp_path / "b.xyz"), "--size", "8"]) == 0
    grids = read_plot3d(tmp_path / "b.xyz", 3, "fortran")
    result = partition_shape(read_step(plate_step))
    mesh = result.partitions[1].mesh(size=8.0)
    assert sum((g.shape[0] - 1) * (g.shape[1] - 1) for g in grids) == mesh.n_quads


def test_bad_block_names_and_several_faces_exit_2(plate_step, tmp_path, capsys):
    out = tmp_path / "b.step"
    assert main(["partition", str(plate_step), "-o", str(out), "--blocks", str(tmp_path / "b.vtk")]) == 2
    assert "blockMeshDict" in capsys.readouterr().err
    assert main(["partition", str(plate_step), "-o", str(out), "--blocks",
                 str(tmp_path / "missing" / "b.cgns")]) == 2
    assert "does not exist" in capsys.readouterr().err
    from medial_cad.cad.build import as_occ_face
    from medial_cad.cad.step import write_step
    from medial_cad.core import shapes
    from tests.cad.test_step import compound, moved

    two = tmp_path / "two.step"
    write_step(compound([as_occ_face(shapes.rectangle()), moved(as_occ_face(shapes.l_shape()), dx=300)]), two)
    assert main(["partition", str(two), "-o", str(out), "--blocks", str(tmp_path / "b.geo")]) == 2
    assert "--face N" in capsys.readouterr().err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["two.step"]
    assert main(["partition", str(two), "-o", str(out), "--face", "2", "--blocks", str(tmp_path / "b.geo")]) == 0
    assert (tmp_path / "b.geo").exists()
