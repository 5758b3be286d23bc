"""CGNS files: cgnscheck (Debian's cgns-convert) accepts every paper face,
and the file read back with h5py holds the zones, the 1-to-1 interfaces
(checked through their Transform, as SIDS defines it) and the families."""

import subprocess

import numpy as np
import pytest

from medial_cad.errors import WriteError
from medial_cad.export import write_cgns
from medial_cad.export.structure import grid_index

from .conftest import NAMES, meshed, need

h5py = pytest.importorskip("h5py")


def _text(node) -> str:
    return bytes(node[" data"][...].astype(np.uint8)).decode()


def _attr(node, key) -> str:
    return bytes(node.attrs[key]).rstrip(b"\0").decode()


@pytest.mark.parametrize("dimension", [2, 3])
@pytest.mark.parametrize("name", NAMES)
def test_cgnscheck_accepts_every_paper_face(name, dimension, tmp_path):
    cgnscheck = need("cgnscheck")
    _, mesh, bs = meshed(name)
    path = tmp_path / f"{name}.cgns"
    write_cgns(bs, path, dimension=dimension, units="Millimeter")
    out = subprocess.run([cgnscheck, "-w3", str(path)], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    report = out.stdout + out.stderr
    assert "ERROR" not in report and " errors" not in report, report[-3000:]
    # with units given the file is complete: not even a warning
    assert "WARNING" not in report, report[-3000:]
    assert "checking complete" in report
    if dimension == 2:
        for zone in bs.zones:
            assert f'checking zone "{zone.name}"' in report


def test_cgnscheck_reports_a_broken_interface(tmp_path):
    # the check above can fail: a donor range of the wrong size is an error
    cgnscheck = need("cgnscheck")
    _, _, bs = meshed("l_shape")
    path = tmp_path / "broken.cgns"
    write_cgns(bs, path)
    with h5py.File(path, "r+") as f:
        zone = f["Base"][bs.zones[0].name]
        conn = next(iter(zone["ZoneGridConnectivity"].values()))
        data = conn["PointRangeDonor"][" data"]
        data[1, :] = data[0, :] + 1  # two points long, and not on a face
    out = subprocess.run([cgnscheck, str(path)], capture_output=True, text=True, timeout=120)
    assert "ERROR" in out.stdout + out.stderr


@pytest.mark.parametrize("dimension", [2, 3])
@pytest.mark.parametrize("name", ["l_shape", "disc", "plate_with_holes", "two_element_aerofoil"])
def test_read_back_zones_interfaces_and_families(name, dimension, tmp_path):
    _, mesh, bs = meshed(name)
    path = tmp_path / f"{name}.cgns"
    write_cgns(bs, path, dimension=dimension, bc_types={next(iter(bs.families)): "BCWall"})
    with h5py.File(path, "r") as f:
        assert _attr(f, "name") == "HDF5 MotherNode"
        base = f["Base"]
        assert _attr(base, "label") == "CGNSBase_t" and list(base[" data"][...]) == [dimension, dimension]
        coords = {}
        for zone in bs.zones:
            node = base[zone.name]
            assert _attr(node, "label") == "Zone_t" and _attr(node, "type") == "I4"
            size = node[" data"][...]  # HDF5 order: (3, IndexDimension)
            ni, nj = zone.shape
            assert size.tolist() == ([[ni + 1, nj + 1], [ni, nj], [0, 0]] if dimension == 2
                                     else [[ni + 1, nj + 1, 2], [ni, nj, 1], [0, 0, 0]])
            assert _text(node["ZoneType"]) == "Structured"
            # arrays are stored with reversed (C) dimensions: x[k, j, i]
            x = node["GridCoordinates/CoordinateX"][" data"][...]
            y = node["GridCoordinates/CoordinateY"][" data"][...]
            if dimension == 3:
                z = node["GridCoordinates/CoordinateZ"][" data"][...]
                assert np.all(z[0] == 0) and np.all(z[1] == bs.size)
                x, y = x[0], y[0]
            np.testing.assert_array_equal(np.stack([x.T, y.T], axis=-1), mesh.points[zone.nodes])
            coords[zone.name] = np.stack([x.T, y.T], axis=-1)
        n_conn = 0
        for zone in bs.zones:
            conns = base[zone.name].get("ZoneGridConnectivity", {})
            for conn in conns.values():
                n_conn += 1
                donor = _text(conn)
                transform = conn["Transform"][" data"][...][:2]
                begin, end = conn["PointRange"][" data"][...][:, :2] - 1
                dbegin, dend = conn["PointRangeDonor"][" data"][...][:, :2] - 1
                # SIDS: donor index = T (own index - begin) + donor begin
                matrix = np.zeros((2, 2), dtype=int)
                for a, t in enumerate(transform):
                    matrix[abs(t) - 1, a] = np.sign(t)
                assert np.array_equal(matrix @ (end - begin) + dbegin, dend)
                steps = max(abs(end - begin))
                direction = np.sign(end - begin)
                for s in range(steps + 1):
                    own = begin + s * direction
                    other = matrix @ (own - begin) + dbegin
                    np.testing.assert_array_equal(coords[zone.name][tuple(own)], coords[donor][tuple(other)])
        assert n_conn == len(bs.interfaces)
        families = {k for k, v in base.items() if k != " data" and _attr(v, "label") == "Family_t"}
        assert families == set(bs.families) | ({"front", "back"} if dimension == 3 else set())
        first = next(iter(bs.families))
        assert _text(base[first]["FamilyBC"]) == "BCWall"
        # every BC names its family and covers its patch
        for patch in bs.patches:
            zone = bs.zones[patch.zone]
            bcs = base[zone.name]["ZoneBC"]
            begin = np.array(grid_index(zone.shape, patch.side, patch.start)) + 1
            end = np.array(grid_index(zone.shape, patch.side, patch.stop)) + 1
            hits = [bc for bc in bcs.values() if isinstance(bc, h5py.Group) and _text(bc["FamilyName"]) == patch.family
                    and np.array_equal(bc["PointRange"][" data"][...][:, :2], [begin, end])]
            assert len(hits) == 1 and _text(hits[0]) == "FamilySpecified"


def test_bad_options_and_paths_raise_write_error(tmp_path):
    _, _, bs = meshed("rectangle")
    with pytest.raises(WriteError, match="dimension"):
        write_cgns(bs, tmp_path / "a.cgns", dimension=1)
    with pytest.raises(WriteError, match="families the mesh does not have"):
        write_cgns(bs, tmp_path / "a.cgns", bc_types={"wing": "BCWall"})
    with pytest.raises(WriteError, match="bc_types"):
        write_cgns(bs, tmp_path / "a.cgns", bc_types={"edge1": "Wall"})
    with pytest.raises(WriteError, match="units"):
        write_cgns(bs, tmp_path / "a.cgns", units="furlong")
    with pytest.raises(WriteError, match="does not exist"):
        write_cgns(bs, tmp_path / "missing" / "a.cgns")
    assert list(tmp_path.iterdir()) == []


def test_without_h5py_the_error_says_how_to_install(tmp_path, monkeypatch):
    import builtins

    real_import = builtins.__import__

    def no_h5py(name, *args, **kwargs):
        if name == "h5py":
            raise ImportError("no h5py")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_h5py)
    _, _, bs = meshed("rectangle")
    with pytest.raises(WriteError, match=r"medial_cad\[cfd\]"):
        write_cgns(bs, tmp_path / "a.cgns")
