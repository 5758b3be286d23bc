"""The meshing entry points, and meshing without optional dependencies."""

import pathlib
import subprocess
import sys
import textwrap

import numpy as np
import shapely

import medial_cad
from medial_cad.core import shapes

ROOT = pathlib.Path(__file__).resolve().parents[2]


def test_partition_mesh_and_mesh_agree():
    result = medial_cad.partition(shapes.l_shape())
    a = result.mesh(size=8.0)
    b = medial_cad.mesh(shapes.l_shape(), size=8.0)
    assert "mesh" in result.timings_ms
    np.testing.assert_allclose(a.points, b.points)
    np.testing.assert_array_equal(a.quads, b.quads)


def test_shapely_polygon_in():
    mesh = medial_cad.mesh(shapely.Polygon([(0, 0), (2, 0), (1, 3 ** 0.5)]), size=0.2)
    q = medial_cad.quality(mesh, medial_cad.as_boundary(shapely.Polygon([(0, 0), (2, 0), (1, 3 ** 0.5)])))
    assert q.valence_histogram.get(3) == 1 and q.inverted == 0 and len(mesh.sub_blocks) == 3


def test_meshing_needs_neither_cad_nor_meshio_nor_matplotlib():
    code = textwrap.dedent("""
        import importlib.abc, sys
        class Block(importlib.abc.MetaPathFinder):
            def find_spec(self, name, path=None, target=None):
                if name.split('.')[0] in {'OCP', 'cadquery', 'build123d', 'meshio', 'matplotlib', 'gmsh'}:
                    raise ImportError('blocked: ' + name)
        sys.meta_path.insert(0, Block())
        import medial_cad
        from medial_cad.core import shapes
        mesh = medial_cad.mesh(shapes.regular_polygon(6), size=10.0)
        print(mesh.n_quads, sorted(medial_cad.quality(mesh, shapes.regular_polygon(6).boundary()).valence_histogram))
        try:
            mesh.write('never.vtu')
        except medial_cad.WriteError as exc:
            print('WriteError', 'meshio' in str(exc))
    """)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    assert lines[1] == "WriteError True"
    assert lines[0].split()[1:] == ["[4,", "6]"]
