"""The same input gives byte-identical STEP and report output (issue 8):
twice in one process (OCC numbers its PRODUCT names per write) and with
``--reproducible`` (fixed header time stamp, no timings in the report)."""

import pytest

from medial_cad.cli import main
from medial_cad.core import shapes
from tests.robustness import strategies as S

pytestmark = pytest.mark.cad


@pytest.mark.parametrize("face", [shapes.annulus(), shapes.indents(),
                                  S.generate("lines_and_arcs", S.RandomSource(3)),
                                  S.generate("polygon_with_holes", S.RandomSource(11))],
                         ids=lambda f: f.name)
def test_cli_output_is_byte_identical(face, tmp_path, capsys, monkeypatch):
    pytest.importorskip("OCP")
    from medial_cad.cad.build import as_occ_face
    from medial_cad.cad.step import write_step

    src = tmp_path / "in.step"
    write_step(as_occ_face(face), src)
    runs = []
    for run in (1, 2):
        step, report = tmp_path / f"o{run}.step", tmp_path / f"r{run}.json"
        assert main(["partition", str(src), "-o", str(step), "--report", str(report), "--reproducible"]) == 0
        runs.append((step.read_bytes(), report.read_bytes().replace(f"o{run}.step".encode(), b"o.step")))
    assert runs[0][0] == runs[1][0]
    assert runs[0][1] == runs[1][1]
    assert b"'1970-01-01T00:00:00'" in runs[0][0] and b'"boundary": null' in runs[0][1]
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1700000000")
    assert main(["partition", str(src), "-o", str(tmp_path / "o3.step"), "--reproducible"]) == 0
    assert b"'2023-11-14T22:13:20'" in (tmp_path / "o3.step").read_bytes()
    capsys.readouterr()


def test_write_step_twice_in_one_process_is_identical(tmp_path):
    pytest.importorskip("OCP")
    from medial_cad.cad.build import as_occ_face
    from medial_cad.cad.step import write_step

    face = as_occ_face(shapes.l_shape())
    for name in ("a.step", "b.step"):
        write_step(face, tmp_path / name, timestamp="2000-01-01T00:00:00")
    assert (tmp_path / "a.step").read_bytes() == (tmp_path / "b.step").read_bytes()
