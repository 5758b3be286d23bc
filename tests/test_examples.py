"""Every example runs (in a temporary folder) and its computed figures are right."""

import importlib.util
import pathlib

import numpy as np
import pytest

EXAMPLES = pathlib.Path(__file__).resolve().parents[1] / "examples"


def _load(name):
    spec = importlib.util.spec_from_file_location(name.replace(".py", ""), EXAMPLES / name)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_every_example_is_tested():
    tested = {"01_paper_faces.py", "02_build123d_face.py"}
    assert {p.name for p in EXAMPLES.glob("*.py")} == tested


def test_paper_faces(tmp_path):
    found = _load("01_paper_faces.py").main(str(tmp_path))
    assert found["regular_6_gon"] == [2]
    assert found["regular_3_gon"] == [-1]
    assert found["disc"] == [-4]
    assert found["stadium"] == [-2, -2]
    assert found["rectangle"] == found["indents"] == found["annulus"] == found["l_shape"] == []
    assert found["two_element_aerofoil"] == [1, 1, 1, 1]
    assert found["squeezed_rectangle"] == found["pinched_rectangle"] == [-1, -1, 1, 1]
    assert len(list(tmp_path.glob("*.png"))) == 2 * len(found)


def test_build123d_face(tmp_path):
    pytest.importorskip("build123d")
    result = _load("02_build123d_face.py").main(str(tmp_path))
    sing = result.singularities
    # a rectangle with two holes: Σk = 4 corners − 4χ = 4 + 4
    assert sing.index_sum == sing.expected_index_sum == 8
    assert (tmp_path / "bracket_singularities.png").exists()
    # singularities lie on the tilted plane
    xyz = result.boundary.frame.to_3d(sing.positions)
    n = result.boundary.frame.normal
    assert np.ptp(xyz @ n) < 1e-9
