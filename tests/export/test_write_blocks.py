"""write_blocks picks the writer from the file name."""

import pytest

from medial_cad.errors import WriteError
from medial_cad.export import block_format, write_blocks

from .conftest import meshed


@pytest.mark.parametrize("file_name, kind", [("a.cgns", "cgns"), ("a.xyz", "plot3d"), ("A.P3D", "plot3d"),
                                              ("a.geo", "geo"), ("blockMeshDict", "blockmesh")])
def test_format_from_the_file_name(file_name, kind, tmp_path):
    assert block_format(tmp_path / file_name) == kind
    if kind == "cgns":
        pytest.importorskip("h5py")
    result, mesh, _ = meshed("l_shape")
    written = write_blocks(mesh, result, tmp_path / file_name)
    assert (tmp_path / file_name).stat().st_size > 0
    assert written.n_cells == mesh.n_quads


def test_unknown_names_and_options_raise_write_error(tmp_path):
    result, mesh, _ = meshed("l_shape")
    with pytest.raises(WriteError, match="blockMeshDict"):
        write_blocks(mesh, result, tmp_path / "a.vtk")
    with pytest.raises(WriteError, match="unknown block format"):
        write_blocks(mesh, result, tmp_path / "a.xyz", file_format="tecplot")
    with pytest.raises(WriteError, match="unexpected keyword"):
        write_blocks(mesh, result, tmp_path / "a.geo", encoding="ascii")
    assert list(tmp_path.iterdir()) == []
