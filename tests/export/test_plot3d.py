"""Plot3D grids read back by a small reader written from the format's
description (not the writer's code), and by the CGNS tools'
``plot3d_to_cgns`` (Debian's cgns-convert)."""

import subprocess

import numpy as np
import pytest

from medial_cad.errors import WriteError
from medial_cad.export import write_plot3d

from .conftest import NAMES, meshed, need


def read_plot3d(path, dimension, encoding, precision="double", byteorder="<"):
    """Multi-grid whole Plot3D, no iblank: a list of (idim, jdim[, kdim], dim)
    coordinate arrays."""
    if encoding == "ascii":
        words = open(path).read().split()
        count = int(words[0])
        dims = np.array(words[1:1 + count * dimension], dtype=int).reshape(count, dimension)
        values = np.array(words[1 + count * dimension:], dtype=float)
    else:
        raw = open(path, "rb").read()
        i4, real = np.dtype(byteorder + "i4"), np.dtype(byteorder + ("f8" if precision == "double" else "f4"))
        records, at = [], 0
        if encoding == "fortran":
            while at < len(raw):
                size = int(np.frombuffer(raw, i4, 1, at)[0])
                records.append(raw[at + 4:at + 4 + size])
                assert int(np.frombuffer(raw, i4, 1, at + 4 + size)[0]) == size  # trailing marker
                at += size + 8
        else:
            records = [raw]
        stream = b"".join(records)
        count = int(np.frombuffer(stream, i4, 1, 0)[0])
        dims = np.frombuffer(stream, i4, count * dimension, 4).reshape(count, dimension)
        values = np.frombuffer(stream, real, offset=4 + 4 * count * dimension)
        if encoding == "fortran":
            assert len(records) == 2 + count  # nblocks, dims, one per block
    blocks, at = [], 0
    for d in dims:
        n = int(np.prod(d))
        comps = [values[at + c * n: at + (c + 1) * n].reshape(tuple(d), order="F") for c in range(dimension)]
        blocks.append(np.stack(comps, axis=-1))
        at += dimension * n
    assert at == len(values)
    return blocks


OPTIONS = [(2, "ascii", "double", "<"), (3, "ascii", "double", "<"), (2, "fortran", "double", "<"),
           (3, "fortran", "single", ">"), (2, "binary", "single", "<"), (3, "binary", "double", ">")]


@pytest.mark.parametrize("dimension, encoding, precision, byteorder", OPTIONS)
@pytest.mark.parametrize("name", ["l_shape", "disc", "two_element_aerofoil"])
def test_read_back_gives_the_mesh_points(name, dimension, encoding, precision, byteorder, tmp_path):
    _, mesh, bs = meshed(name)
    path = tmp_path / f"{name}.xyz"
    write_plot3d(bs, path, dimension=dimension, encoding=encoding, precision=precision, byteorder=byteorder,
                 thickness=2.5)
    blocks = read_plot3d(path, dimension, encoding, precision, byteorder)
    assert len(blocks) == len(bs.zones)
    tol = 1e-6 * np.abs(mesh.points).max() if precision == "single" else 1e-12 * np.abs(mesh.points).max()
    for zone, grid in zip(bs.zones, blocks):
        xy = mesh.points[zone.nodes]
        if dimension == 3:
            assert grid.shape == xy.shape[:2] + (2, 3)
            np.testing.assert_allclose(grid[:, :, 1, :2], xy, atol=tol)
            np.testing.assert_allclose(grid[..., 2], np.broadcast_to([0.0, 2.5], grid.shape[:3]), atol=tol)
            grid = grid[:, :, 0, :2]
        np.testing.assert_allclose(grid, xy, atol=tol)
    assert sum(g.shape[0] - 1 for g in blocks) > 0 and len(np.unique(np.concatenate(
        [zone.nodes.ravel() for zone in bs.zones]))) == mesh.n_points  # every node in some block


@pytest.mark.parametrize("encoding, flags", [("ascii", ["-f"]), ("fortran", ["-u"]), ("binary", [])])
@pytest.mark.parametrize("name", NAMES)
def test_plot3d_to_cgns_reads_the_grid(name, encoding, flags, tmp_path):
    program = need("plot3d_to_cgns")
    h5py = pytest.importorskip("h5py")
    _, mesh, bs = meshed(name)
    xyz, cgns = tmp_path / "grid.xyz", tmp_path / "grid.cgns"
    write_plot3d(bs, xyz, dimension=3, encoding=encoding)
    out = subprocess.run([program, "-d", *flags, str(xyz), str(cgns)], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stdout + out.stderr
    with h5py.File(cgns, "r") as f:
        zones = [f["Base"][f"Zone{k + 1}"] for k in range(len(bs.zones))]
        for zone, node in zip(bs.zones, zones):
            x = node["GridCoordinates/CoordinateX/ data"][...]  # [k, j, i]
            y = node["GridCoordinates/CoordinateY/ data"][...]
            np.testing.assert_allclose(np.stack([x[0].T, y[0].T], axis=-1), mesh.points[zone.nodes], rtol=0,
                                       atol=1e-12 * np.abs(mesh.points).max())
        assert f"Zone{len(bs.zones) + 1}" not in f["Base"]


def test_bad_options_raise_write_error_and_leave_no_file(tmp_path):
    _, _, bs = meshed("rectangle")
    for kwargs, match in (({"dimension": 4}, "dimension"), ({"encoding": "hdf5"}, "encoding"),
                          ({"precision": "half"}, "precision"), ({"byteorder": "="}, "byteorder"),
                          ({"thickness": 0.0}, "thickness")):
        with pytest.raises(WriteError, match=match):
            write_plot3d(bs, tmp_path / "a.xyz", **kwargs)
    with pytest.raises(WriteError, match="does not exist"):
        write_plot3d(bs, tmp_path / "no" / "a.xyz")
    with pytest.raises(WriteError, match="folder"):
        write_plot3d(bs, tmp_path)
    assert list(tmp_path.iterdir()) == []
