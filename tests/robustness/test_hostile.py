"""Hostile input (issue 8): corrupted STEP entities, NaN and huge
coordinates — each a ReadError / InvalidFaceError from the library and exit
2 from the CLI, with no output file left behind. (Missing, empty,
truncated, random-byte and edges-only files: tests/cad/test_step.py and
tests/test_cli.py.)"""

import os
import re

import numpy as np
import pytest
import shapely

from medial_cad import InvalidFaceError, MedialCadError, ReadError, partition
from medial_cad.cli import main
from medial_cad.core import shapes
from tests.robustness.invariants import STRICT

pytestmark = pytest.mark.cad


@pytest.fixture(scope="module")
def l_step(tmp_path_factory):
    pytest.importorskip("OCP")
    from medial_cad.cad.build import as_occ_face
    from medial_cad.cad.step import write_step

    path = tmp_path_factory.mktemp("hostile") / "l.step"
    write_step(as_occ_face(shapes.l_shape()), path)
    return path


def _point(text: str, x: float) -> re.Match:
    """The CARTESIAN_POINT entity of the L's vertex at (x, 0, 0)."""
    match = re.search(r"(#\d+ = CARTESIAN_POINT\('',\()" + re.escape(f"{x:g}.") + r",0\.,0\.\)\);", text)
    assert match, "the L-shape's STEP file changed its layout"
    return match


def _corrupted(text: str) -> dict:
    vertex = _point(text, 100)
    edge_loop = re.search(r"EDGE_LOOP\('',\((#\d+),(#\d+),", text)
    curve = re.search(r"#(\d+) = LINE\(", text)
    return {
        # a NaN coordinate: OCC's transfer used to hang on it
        "nan_coordinate": text.replace(vertex.group(0), vertex.group(1) + "NAN,0.,0.));"),
        "huge_coordinate": text.replace(vertex.group(0), vertex.group(1) + "1.E+300,0.,0.));"),
        "infinite_coordinate": text.replace(vertex.group(0), vertex.group(1) + "1.E+999,0.,0.));"),
        "garbled_number": text.replace(vertex.group(0), vertex.group(1) + "1x0.,0.,0.));"),
        "dangling_reference": re.sub(r"(EDGE_CURVE\('',#\d+,)#\d+", r"\g<1>#99999", text, count=1),
        "edge_left_out_of_its_loop": text.replace(edge_loop.group(0), f"EDGE_LOOP('',({edge_loop.group(1)},", 1),
        "line_made_a_circle": text.replace(f"#{curve.group(1)} = LINE(", f"#{curve.group(1)} = CIRCLE(", 1),
        "unbalanced_brackets": text.replace(edge_loop.group(0), f"EDGE_LOOP('',(({edge_loop.group(1)},", 1),
        "vertex_moved_off_its_edge": text.replace(vertex.group(0), vertex.group(1) + "100.,37.,0.));"),
    }


def test_corrupted_entities_are_refused(l_step, tmp_path):
    from medial_cad.cad.step import partition_shape, read_step

    for name, text in _corrupted(l_step.read_text()).items():
        path = tmp_path / f"{name}.step"
        path.write_text(text)
        with pytest.raises((ReadError, InvalidFaceError)) as info:
            partition_shape(read_step(path), options=STRICT)
        assert "\n" not in str(info.value), name
        if "coordinate" in name:
            assert isinstance(info.value, ReadError) and "CARTESIAN_POINT" in str(info.value), name


def test_corrupted_entities_exit_2_and_leave_nothing(l_step, tmp_path, capsys):
    (tmp_path / "in").mkdir()
    out = tmp_path / "out"
    out.mkdir()
    for name, text in _corrupted(l_step.read_text()).items():
        path = tmp_path / "in" / f"{name}.step"
        path.write_text(text)
        args = ["partition", str(path), "-o", str(out / "x.step"), "--report", str(out / "r.json"),
                "--plot", str(out / "p.png"), "--mesh", str(out / "m.vtu")]
        assert main(args) == 2, name
        err = capsys.readouterr().err
        assert err.startswith("medial-cad: error:") and err.count("\n") == 1, (name, err)
        assert os.listdir(out) == [], name


def test_nan_in_a_shapely_polygon():
    for poly in (shapely.Polygon([(0, 0), (1, np.nan), (1, 0)]),
                 shapely.Polygon([(0, 0), (4, 0), (4, 4), (0, 4)], [[(1, 1), (2, np.nan), (2, 1)]]),
                 shapely.Polygon([(0, 0), (1, np.inf), (1, 0)])):
        with pytest.raises(InvalidFaceError, match="NaN or infinite"):
            partition(poly, options=STRICT)


def test_huge_coordinate_in_a_face():
    with pytest.raises(InvalidFaceError, match="beyond"):
        partition(shapely.Polygon([(0, 0), (1e300, 0), (1e300, 1), (0, 1)]), options=STRICT)
    # far from the origin for its size: refused, not a garbled medial axis
    with pytest.raises(MedialCadError):
        partition(shapely.Polygon([(1e15, 1e15), (1e15 + 1, 1e15), (1e15, 1e15 + 1)]), options=STRICT)


def test_huge_coordinate_face_exit_2(tmp_path, capsys):
    pytest.importorskip("OCP")
    from medial_cad.cad.build import face_from_loops
    from medial_cad.cad.step import write_step
    from medial_cad.core.geometry import Line

    # a valid OCC face far out for its size: refused (by OCC or stage 1), nothing written
    corners = np.array([(0, 0), (1, 0), (1, 1), (0, 1)]) + 1e14
    src = tmp_path / "far.step"
    write_step(face_from_loops([Line(a, b) for a, b in zip(corners, np.roll(corners, -1, axis=0))]), src)
    out = tmp_path / "out"
    out.mkdir()
    assert main(["partition", str(src), "-o", str(out / "x.step"), "--report", str(out / "r.json")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("medial-cad: error:") and err.count("\n") == 1
    assert os.listdir(out) == []
