"""Zones, interfaces and patches of the paper's faces: every zone side is
covered exactly once, interfaces pair up node for node, patches lie on
their curves and carry the CAD edge's family."""

import numpy as np
import pytest
import shapely

import medial_cad
from medial_cad.core import shapes
from medial_cad.core.boundary import Boundary
from medial_cad.export import Interface, Patch, Side, block_structure, family_name
from medial_cad.export.structure import side_nodes

from .conftest import NAMES, meshed


@pytest.mark.parametrize("name", NAMES)
def test_runs_cover_every_side_and_interfaces_match_node_for_node(name):
    result, mesh, bs = meshed(name)
    assert bs.n_cells == mesh.n_quads
    assert len(bs.zones) == len(mesh.sub_blocks)
    for z, zone in enumerate(bs.zones):
        for side in Side:
            runs = bs.runs(z, side)
            ids = side_nodes(zone.nodes, side)
            assert runs[0].start == 0 and runs[-1].stop == len(ids) - 1
            assert all(a.stop == b.start for a, b in zip(runs[:-1], runs[1:]))
            assert all(r.start < r.stop for r in runs)
    mirrored = set()
    for itf in bs.interfaces:
        own = side_nodes(bs.zones[itf.zone].nodes, itf.side)
        donor = side_nodes(bs.zones[itf.donor].nodes, itf.donor_side)
        assert abs(itf.donor_stop - itf.donor_start) == itf.stop - itf.start
        positions = range(itf.start, itf.stop + 1)
        assert [own[p] for p in positions] == [donor[itf.donor_position(p)] for p in positions]
        lo, hi = sorted((itf.donor_start, itf.donor_stop))
        mirrored.add((itf.zone, itf.side, itf.start, itf.stop, itf.donor, itf.donor_side, lo, hi))
    for itf in bs.interfaces:  # listed from both zones
        assert any(m[:4] == (itf.donor, itf.donor_side, min(itf.donor_start, itf.donor_stop),
                             max(itf.donor_start, itf.donor_stop)) and m[4] == itf.zone for m in mirrored)


@pytest.mark.parametrize("name", NAMES)
def test_patches_lie_on_their_curves_and_cover_the_boundary(name):
    result, mesh, bs = meshed(name)
    b = result.boundary
    length = 0.0
    for patch in bs.patches:
        ids = side_nodes(bs.zones[patch.zone].nodes, patch.side)[patch.start:patch.stop + 1]
        ts = bs.chain_params(ids, patch.curve)
        assert np.all(np.diff(ts) != 0) and (np.all(np.diff(ts) > 0) or np.all(np.diff(ts) < 0))
        np.testing.assert_allclose(b.curves[patch.curve].evaluate(ts), mesh.points[ids], atol=1e-9 * b.diagonal)
        assert patch.family == family_name(b.curve_ids[patch.curve])
        pts = mesh.points[ids]
        length += np.hypot(*np.diff(pts, axis=0).T).sum()
    assert length == pytest.approx(b.loop_lengths.sum(), rel=1e-3)


def test_families_follow_the_cad_edge_ids():
    # two curves of one CAD edge (ids 7, 7) share a family; names count from 1
    loop = shapes.rectangle(40, 20).outer
    boundary = Boundary.from_loops(loop, curve_ids=[3, 7, 7, 0])
    bs = block_structure(medial_cad.mesh(medial_cad.partition(boundary), size=5.0), boundary)
    assert bs.families == {"edge4": (0,), "edge8": (1, 2), "edge1": (3,)}
    assert {p.family for p in bs.patches} == {"edge4", "edge8", "edge1"}
    assert family_name("top wall") == "top_wall" and family_name("3d") == "edge_3d"


def test_a_closed_curve_is_cut_at_its_seam():
    # the disc's single circle: no patch runs across the curve's start
    _, mesh, bs = meshed("disc")
    for patch in bs.patches:
        ids = side_nodes(bs.zones[patch.zone].nodes, patch.side)[patch.start:patch.stop + 1]
        ts = bs.chain_params(ids, patch.curve)
        steps = np.diff(ts)
        assert ts.min() >= 0 and ts.max() <= 1 and (np.all(steps > 0) or np.all(steps < 0))


def test_block_structure_needs_the_face():
    _, mesh, _ = meshed("rectangle")
    with pytest.raises(TypeError, match="Boundary, Partition or Decomposition"):
        block_structure(mesh, shapely.box(0, 0, 1, 1))


def test_records_are_plain_values():
    itf = Interface(0, Side.IMAX, 2, 5, 1, Side.JMIN, 7, 4)
    assert itf.reversed and itf.donor_position(3) == 6
    assert Patch(0, Side.JMIN, 0, 3, 2, "edge3").family == "edge3"
    assert Side.JMIN.along_i and not Side.IMIN.along_i and Side.JMAX.at_max and not Side.IMIN.at_max


def test_exports_need_no_cad_kernel(tmp_path):
    import subprocess
    import sys

    code = (
        "import sys\n"
        "for name in ('OCP', 'cadquery', 'build123d', 'FreeCAD'):\n"
        "    sys.modules[name] = None\n"
        "import medial_cad\n"
        "from medial_cad.core import shapes\n"
        "from medial_cad.export import write_blocks\n"
        "face = medial_cad.partition(shapes.annulus())\n"
        "mesh = medial_cad.mesh(face)\n"
        "for name in ('a.xyz', 'a.geo', 'blockMeshDict'):\n"
        f"    write_blocks(mesh, face, {str(tmp_path)!r} + '/' + name)\n"
        "print(sorted(m for m, v in sys.modules.items() if v is not None and m.split('.')[0] in ('OCP', 'cadquery')))\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "[]"
