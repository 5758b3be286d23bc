"""Mesh files through meshio, written atomically."""

import os

import numpy as np
import pytest

import medial_cad
from medial_cad.meshing.export import write_mesh

from .conftest import decomposed

meshio = pytest.importorskip("meshio")


@pytest.fixture(scope="module")
def mesh():
    _, dec = decomposed("l_shape")
    return medial_cad.mesh(dec, size=10.0)


@pytest.mark.parametrize("ext", [".vtu", ".msh", ".inp"])
def test_round_trip(mesh, tmp_path, ext):
    path = tmp_path / f"l_shape{ext}"
    mesh.write(path)
    back = meshio.read(path)
    quads = back.get_cells_type("quad")
    assert len(quads) == mesh.n_quads
    np.testing.assert_allclose(back.points[:, :2], mesh.points, atol=1e-9)
    # same quads, same orientation (up to the order of cells)
    assert sorted(map(tuple, quads.tolist())) == sorted(map(tuple, mesh.quads.tolist()))
    assert os.listdir(tmp_path) == [path.name]  # no temporary file left


def test_blocks_are_tagged(mesh, tmp_path):
    path = tmp_path / "l.vtu"
    write_mesh(mesh, path)
    block = meshio.read(path).cell_data["block"][0]
    assert sorted(set(block.tolist())) == sorted({sb.block + 1 for sb in mesh.sub_blocks})  # numbered from 1


def test_unknown_extension(mesh, tmp_path):
    with pytest.raises(medial_cad.WriteError, match=".vtu"):
        mesh.write(tmp_path / "mesh.stl")


def test_unwritable_place(mesh, tmp_path):
    with pytest.raises(medial_cad.WriteError, match="cannot write"):
        mesh.write(tmp_path / "missing" / "mesh.vtu")
