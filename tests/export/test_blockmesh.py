"""OpenFOAM blockMeshDict: Debian's OpenFOAM runs blockMesh on it and
checkMesh reports "Mesh OK" with as many cells as the mesh has quads."""

import os
import re
import subprocess

import numpy as np
import pytest

import medial_cad
from medial_cad.errors import WriteError
from medial_cad.export import hex_blocks, write_blockmesh
from medial_cad.export.structure import Side

from .conftest import NAMES, meshed, need

# blockMesh fills each block by its own interpolation (medial_cad's smoothing
# is not carried over): the writer halves any block whose interpolation would
# fold (the ellipse's thin tip blocks did), so no face is expected to fail
KNOWN = {}

_DICT = "FoamFile {{ version 2.0; format ascii; class dictionary; object {}; }}\n"
CONTROL = _DICT.format("controlDict") + (
    "application blockMesh; startFrom startTime; startTime 0; stopAt endTime; endTime 1; deltaT 1;\n"
    "writeControl timeStep; writeInterval 1; writeFormat ascii; writePrecision 12; writeCompression off;\n"
    "timeFormat general; timePrecision 6; runTimeModifiable false;\n")
SCHEMES = _DICT.format("fvSchemes") + (
    "ddtSchemes {} gradSchemes {} divSchemes {} laplacianSchemes {} interpolationSchemes {} snGradSchemes {}\n")


def _openfoam_env():
    """OpenFOAM finds its etc/ through WM_PROJECT_DIR; Debian's lives in
    /usr/share/openfoam (its bashrc sets nothing else blockMesh needs)."""
    env = dict(os.environ)
    env.setdefault("WM_PROJECT_DIR", "/usr/share/openfoam")
    return env


def run_case(bs, folder, **options):
    """blockMesh then checkMesh on a fresh case; (checkMesh output, number of cells)."""
    blockmesh, checkmesh = need("blockMesh"), need("checkMesh")
    system = folder / "system"
    system.mkdir(parents=True)
    (system / "controlDict").write_text(CONTROL)
    (system / "fvSchemes").write_text(SCHEMES)
    (system / "fvSolution").write_text(_DICT.format("fvSolution"))
    write_blockmesh(bs, system / "blockMeshDict", **options)
    env = _openfoam_env()
    made = subprocess.run([blockmesh, "-case", str(folder)], capture_output=True, text=True, env=env, timeout=300)
    assert made.returncode == 0, made.stdout[-3000:] + made.stderr[-3000:]
    check = subprocess.run([checkmesh, "-case", str(folder)], capture_output=True, text=True, env=env, timeout=300)
    assert check.returncode == 0, check.stdout[-3000:] + check.stderr[-3000:]
    cells = int(re.search(r"^\s*cells:\s+(\d+)", check.stdout, re.M).group(1))
    return check.stdout, cells


@pytest.mark.parametrize("name", [pytest.param(n, marks=KNOWN[n]) if n in KNOWN else n for n in NAMES])
def test_blockmesh_and_checkmesh_accept_every_paper_face(name, tmp_path):
    result, mesh, bs = meshed(name)
    report, cells = run_case(bs, tmp_path / name)
    assert cells == mesh.n_quads
    assert "hexahedra:     %d" % mesh.n_quads in report
    patches = set(re.findall(r"^\s{4}(\w+)\s+\d+\s+\d+\s+ok", report, re.M))
    assert patches == set(bs.families) | {"frontAndBack"}
    folded = medial_cad.quality(mesh, result.boundary).inverted
    if folded:
        # the aerofoil's mesh has had folded quads (tests/meshing): blockMesh
        # rebuilds the same blocks and checkMesh must not call that OK
        assert "Mesh OK." not in report
        pytest.xfail(f"medial_cad's mesh of {name} has {folded} folded quads; checkMesh fails it too")
    assert "Mesh OK." in report, report[-3000:]


def test_finer_blocks_reproduce_the_smoothed_mesh_of_the_ellipse(tmp_path):
    _, mesh, bs = meshed("ellipse")
    report, cells = run_case(bs, tmp_path / "ellipse", max_cells=8)
    assert cells == mesh.n_quads and "Mesh OK." in report, report[-3000:]
    # blockMesh's nodes on every block edge are medial_cad's nodes
    text = (tmp_path / "ellipse" / "constant" / "polyMesh" / "points").read_text()
    body = text[text.index("(", text.index("}")) + 1:text.rindex(")")]
    points = np.array(re.findall(r"\(([^()]+)\)", body), dtype=object)
    xyz = np.array([row.split() for row in points], dtype=float)
    front = xyz[xyz[:, 2] == 0][:, :2]
    assert len(front) == mesh.n_points
    from scipy.spatial import cKDTree

    distance, _ = cKDTree(front).query(mesh.points)
    edges = set()
    for z, i0, i1, j0, j1 in hex_blocks(bs, 8):
        nodes = bs.zones[z].nodes
        for line in (nodes[i0:i1 + 1, j0], nodes[i0:i1 + 1, j1], nodes[i0, j0:j1 + 1], nodes[i1, j0:j1 + 1]):
            edges.update(line.tolist())
    assert distance[sorted(edges)].max() < 1e-3 * mesh.size


@pytest.mark.parametrize("name", NAMES)
def test_blocks_keep_the_cells_and_put_each_face_on_one_run(name):
    _, mesh, bs = meshed(name)
    for max_cells in (None, 4):
        blocks = hex_blocks(bs, max_cells)
        assert sum((i1 - i0) * (j1 - j0) for _, i0, i1, j0, j1 in blocks) == mesh.n_quads
        for z, i0, i1, j0, j1 in blocks:
            ni, nj = bs.zones[z].shape
            assert max_cells is None or max(i1 - i0, j1 - j0) <= max_cells
            for side, on, (p0, p1) in ((Side.JMIN, j0 == 0, (i0, i1)), (Side.JMAX, j1 == nj, (i0, i1)),
                                       (Side.IMIN, i0 == 0, (j0, j1)), (Side.IMAX, i1 == ni, (j0, j1))):
                if on:
                    assert sum(r.start <= p0 and p1 <= r.stop for r in bs.runs(z, side)) == 1


def test_dict_names_patches_after_cad_edges_and_uses_arcs(tmp_path):
    _, mesh, bs = meshed("annulus")
    path = tmp_path / "blockMeshDict"
    write_blockmesh(bs, path, thickness=0.5)
    text = path.read_text()
    assert re.search(r"^\s+arc \d+ \d+ \(", text, re.M)
    assert "edge1" in text and "edge2" in text and "type empty;" in text
    assert "spline" in open(_write(meshed("ellipse")[2], tmp_path / "e")).read()


def _write(bs, folder):
    folder.mkdir()
    write_blockmesh(bs, folder / "blockMeshDict")
    return folder / "blockMeshDict"


def test_bad_options_raise_write_error(tmp_path):
    _, _, bs = meshed("rectangle")
    with pytest.raises(WriteError, match="thickness"):
        write_blockmesh(bs, tmp_path / "blockMeshDict", thickness=-1.0)
    with pytest.raises(WriteError, match="max_cells"):
        write_blockmesh(bs, tmp_path / "blockMeshDict", max_cells=0)
    with pytest.raises(WriteError, match="does not exist"):
        write_blockmesh(bs, tmp_path / "case" / "system" / "blockMeshDict")
    assert list(tmp_path.iterdir()) == []


def test_blocks_whose_interpolation_would_fold_are_halved():
    """The writer's own check: transfinite interpolation of every written
    block from its edges (what blockMesh does) folds no cell."""
    from medial_cad.export.blockmesh import _folds

    _, _, bs = meshed("ellipse")
    for z, i0, i1, j0, j1 in hex_blocks(bs):
        assert not _folds(bs.points, bs.zones[z].nodes[i0:i1 + 1, j0:j1 + 1])
