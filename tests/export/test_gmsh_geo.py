"""gmsh meshes the .geo script with the same nodes and quads as medial_cad."""

import numpy as np
import pytest

from medial_cad.errors import WriteError
from medial_cad.export import write_geo

from .conftest import NAMES, meshed

gmsh = pytest.importorskip("gmsh")


@pytest.mark.parametrize("name", NAMES)
def test_gmsh_meshes_the_same_nodes_and_quads(name, tmp_path):
    _, mesh, bs = meshed(name)
    path = tmp_path / f"{name}.geo"
    write_geo(bs, path)
    gmsh.initialize(["-noenv"])
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.open(str(path))
        gmsh.model.mesh.generate(2)
        tags, coords, _ = gmsh.model.mesh.getNodes()
        types, elements, _ = gmsh.model.mesh.getElements(2)
        counts = {gmsh.model.mesh.getElementProperties(t)[0]: len(e) for t, e in zip(types, elements)}
        physical = {gmsh.model.getPhysicalName(d, t) for d, t in gmsh.model.getPhysicalGroups(1)}
        n_surfaces = len(gmsh.model.getEntities(2))
    finally:
        gmsh.finalize()
    assert len(tags) == mesh.n_points
    assert counts == {"Quadrilateral 4": mesh.n_quads}
    assert physical == set(bs.families)
    assert n_surfaces == len(bs.zones)
    # boundary nodes sit where medial_cad put them (same counts, same curves)
    xy = np.asarray(coords).reshape(-1, 3)[:, :2]
    from scipy.spatial import cKDTree

    boundary = np.nonzero(mesh.node_curve >= 0)[0]
    distance, _ = cKDTree(xy).query(mesh.points[boundary])
    assert distance.max() < 0.5 * mesh.size


def test_unwritable_path_raises_write_error(tmp_path):
    _, _, bs = meshed("rectangle")
    with pytest.raises(WriteError, match="does not exist"):
        write_geo(bs, tmp_path / "no" / "a.geo")
