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


def _types(case) -> list:
    return sorted(case["partition"].singularities.types.tolist())


def _sides(case) -> list:
    return sorted(blk.sides for blk in case["partition"].blocks)


def _check_stages(case, inverted=0):
    """The index theorem holds, the blocks are valid and balanced, and the
    mesh is conforming, fills the face and has at most ``inverted`` folds."""
    from medial_cad.core.isolate import block_index

    result = case["partition"]
    sing = result.singularities
    assert sing.index_sum == sing.expected_index_sum
    dec = result.decomposition
    assert dec.valid, dec.problems
    for blk in dec.blocks:
        inside = [j for j in blk.singularities if j not in dec.resolved]
        assert block_index(blk, result.boundary) == int(sing.types[inside].sum())
    q = case["quality"]
    assert q.conforming and q.corner_mismatches == ()
    assert q.area_coverage == pytest.approx(1.0, abs=2e-3)
    assert q.inverted <= inverted


def _check_files(folder, *stems):
    for stem in stems:
        for ext in (".png", ".svg"):
            path = folder / f"{stem}{ext}"
            assert path.stat().st_size > 1000, path


def test_every_example_is_tested():
    tested = {"01_paper_faces.py", "02_build123d_face.py", "03_cadquery_face.py", "04_rectangles.py",
              "05_indents.py", "06_aerofoil.py", "07_polygons.py", "08_semicircular_end.py",
              "09_decompositions.py", "10_plate_step.py"}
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
    # a rectangle with two holes: Σk = 4 corners − 4χ = 4 + 4, one +1 per 5-sided block
    assert sing.index_sum == sing.expected_index_sum == 8
    assert sorted(sing.types.tolist()) == [1] * 8
    assert [blk.sides for blk in result.blocks] == [5] * 8
    # singularities and block faces lie on the tilted plane
    frame = result.boundary.frame
    xyz = frame.to_3d(sing.positions)
    assert np.ptp(xyz @ frame.normal) < 1e-9
    import build123d as bd

    blocks = bd.import_step(str(tmp_path / "bracket_blocks.step")).faces()
    assert len(blocks) == 8
    assert sum(f.area for f in blocks) == pytest.approx(160 * 80 - 2 * np.pi * 15**2, rel=1e-6)
    _check_files(tmp_path, "bracket")


def test_build123d_face_meshes_on_a_tilted_plane():
    pytest.importorskip("build123d")
    import medial_cad

    result = medial_cad.partition(_load("02_build123d_face.py").bracket())
    mesh = result.mesh(size=5.0)
    quality = medial_cad.quality(mesh, result.boundary)
    assert quality.inverted == 0 and len(quality.irregular) == 8


def test_cadquery_face(tmp_path):
    pytest.importorskip("cadquery")
    import cadquery as cq

    result = _load("03_cadquery_face.py").main(str(tmp_path))
    # a rectangle with one hole: Σk = 4 − 0, one +1 in each of four 5-sided blocks
    assert sorted(result.singularities.types.tolist()) == [1, 1, 1, 1]
    assert [blk.sides for blk in result.blocks] == [5, 5, 5, 5]
    assert all(isinstance(f, cq.Face) for f in result.faces)
    blocks = cq.importers.importStep(str(tmp_path / "gasket_blocks.step")).faces().vals()
    assert len(blocks) == 4
    assert sum(f.Area() for f in blocks) == pytest.approx(120 * 60 - (34 * 16 + np.pi * 8**2), rel=1e-6)
    _check_files(tmp_path, "gasket")


def test_rectangles_fig4(tmp_path):
    pytest.importorskip("build123d")
    found = _load("04_rectangles.py").main(str(tmp_path))
    # one medial axis topology (a spine, four flares), three singularity sets
    for case in found.values():
        assert len(case["partition"].medial_axis.edges) == 5
        _check_stages(case)
    assert _types(found["rectangle"]) == []
    assert _sides(found["rectangle"]) == [4]
    assert len(found["rectangle"]["quality"].irregular) == 0
    assert _types(found["squeezed_rectangle"]) == _types(found["pinched_rectangle"]) == [-1, -1, 1, 1]
    # pinched: each +1 the centre of a 5-sided block (Fig. 4 bottom right)
    assert _sides(found["pinched_rectangle"]) == [4, 4, 4, 4, 5, 5]
    assert found["pinched_rectangle"]["quality"].valence_histogram.get(5) == 2
    _check_files(tmp_path, *found)


def test_indents_fig3(tmp_path):
    pytest.importorskip("build123d")
    case = _load("05_indents.py").main(str(tmp_path))["indents"]
    _check_stages(case)
    # Fig. 3 right: five four-sided blocks, no singularity, a regular grid
    assert sorted(case["partition"].boundary.corners.n_c.tolist()) == [1] * 8 + [3] * 4
    assert _types(case) == []
    assert _sides(case) == [4] * 5
    assert len(case["quality"].irregular) == 0
    _check_files(tmp_path, "indents")


def test_aerofoil_figs_2_10_11(tmp_path):
    pytest.importorskip("build123d")
    case = _load("06_aerofoil.py").main(str(tmp_path))["two_element_aerofoil"]
    # known: a template spoke grazes the flap's nose and folds a quad or two
    _check_stages(case, inverted=2)
    corners = case["partition"].boundary.corners
    assert sorted(corners.n_c.tolist()) == [1, 1, 1, 1, 4, 4]  # box corners, two trailing edges
    assert _types(case) == [1, 1, 1, 1]
    assert _sides(case) == [5, 5, 5, 5]
    assert case["quality"].valence_histogram.get(5) == 4
    _check_files(tmp_path, "two_element_aerofoil", "two_element_aerofoil_slot")


def test_polygons_fig8(tmp_path):
    pytest.importorskip("build123d")
    found = _load("07_polygons.py").main(str(tmp_path))
    expected = {"regular_3_gon": -1, "regular_4_gon": None, "regular_5_gon": 1, "regular_6_gon": 2}
    for name, k in expected.items():
        case = found[name]
        _check_stages(case)
        sides = int(name.split("_")[1])
        assert _sides(case) == [sides]
        hist = case["quality"].valence_histogram
        if k is None:
            assert _types(case) == [] and set(hist) == {4}
        else:
            # one singularity at the centre, realised as one node of valence 4 + k
            assert _types(case) == [k]
            assert {v: n for v, n in hist.items() if v != 4} == {4 + k: 1}
            assert np.allclose(case["partition"].singularities.positions, case["partition"].boundary.polygon.centroid.coords, atol=1e-6)
    disc = found["disc"]
    _check_stages(disc)
    assert _types(disc) == [-4]
    assert disc["quality"].valence_histogram.get(3) == 4  # the O-grid's four corners
    _check_files(tmp_path, *found)


def test_semicircular_end_fig9(tmp_path):
    pytest.importorskip("build123d")
    import medial_cad

    found = _load("08_semicircular_end.py").main(str(tmp_path))
    stadium, ellipse = found["stadium"], found["ellipse"]
    for case in found.values():
        _check_stages(case)
    kinds = [v.kind for v in stadium["partition"].medial_axis.vertices]
    assert kinds == [medial_cad.VertexKind.FINITE_CONTACT] * 2
    assert _types(stadium) == [-2, -2]  # eq. 7: −floor(π / (π/2))
    assert stadium["quality"].valence_histogram.get(3) == 4  # two half O-grids
    kinds = [v.kind for v in ellipse["partition"].medial_axis.vertices]
    assert kinds == [medial_cad.VertexKind.CURVATURE_CONTACT] * 2
    assert _types(ellipse) == [-1, -1, -1, -1]
    _check_files(tmp_path, "stadium", "ellipse")


def test_decompositions_fig14(tmp_path):
    pytest.importorskip("cadquery")
    found = _load("09_decompositions.py").main(str(tmp_path))
    assert len(found) == 13
    for name, case in found.items():
        assert case["partition"].decomposition.valid, name
        assert all(case["balanced"]), name
    assert _sides(found["plate_with_holes"]) == [5] * 8
    assert _sides(found["two_element_aerofoil"]) == [5] * 4
    assert _sides(found["regular_6_gon"]) == [6]
    assert _sides(found["annulus"]) == [4] * 4
    _check_files(tmp_path, "decompositions")


def test_plate_from_step(tmp_path):
    pytest.importorskip("build123d")
    case = _load("10_plate_step.py").main(str(tmp_path))["plate_with_holes"]
    _check_stages(case)
    assert _types(case) == [1] * 8
    assert case["block_names"] == sorted(f"face{case['top_face']}_block{j}" for j in range(1, 9))
    assert case["block_area"] == pytest.approx(case["face_area"], rel=1e-9)
    assert case["solids"] == 1
    assert (tmp_path / "plate.step").exists() and (tmp_path / "plate_partitioned.step").exists()
    _check_files(tmp_path, "plate_with_holes")
