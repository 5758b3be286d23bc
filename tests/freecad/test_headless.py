"""The workbench headless in freecadcmd (issue 7): a plate with two holes
made from a sketch, the two-element aerofoil in a tilted plane and the top
face of a solid, partitioned by ``make_partition`` with Debian's numpy 1.24
and scipy 1.10."""

import pytest

from .conftest import run_script

pytestmark = pytest.mark.freecad


@pytest.fixture(scope="module")
def headless(freecad_env):
    return run_script(freecad_env, "headless")


def test_runs_on_debian_numpy_and_scipy(headless):
    v = headless["versions"]
    assert v["freecad"].startswith("0.")
    assert v["shapely"].startswith("2.")
    if v["freecad"].startswith("0.20."):  # Debian 12's: numpy 1.24 and scipy 1.10, the oldest supported
        assert v["numpy"].startswith("1.24.") and v["scipy"].startswith("1.10.")
    # medial_cad from the --target folder, not from a checkout or a venv
    assert "/lib/medial_cad/" in v["medial_cad_file"]


def assert_partition(m, rel=1e-9):
    assert m["faces_valid"] and m["shape_valid"]
    assert m["block_count"] == m["core_blocks"] > 1
    assert m["block_faces"] == m["block_count"]
    assert sorted(b for b in m["face_blocks"] if b >= 0) == list(range(m["block_count"]))
    assert m["area"] == pytest.approx(m["original_area"], rel=rel)
    assert m["block_area_error"] < 1e-6
    assert m["valid"] and m["problems"] == []


@pytest.mark.parametrize("case", ["plate", "aerofoil"])
def test_faces_tile_the_original(headless, case):
    m = headless[case]
    assert_partition(m)
    assert m["faces"] == m["block_count"]  # a planar object: one face per block
    assert m["shape_type"] == "Compound"


def test_plate_has_eight_blocks(headless):
    assert headless["plate"]["block_count"] == 8
    # FreeCAD's own Area agrees for faces bounded by lines and circles
    m = headless["plate"]
    assert m["freecad_area"] == pytest.approx(m["freecad_original_area"], rel=1e-9)


def test_four_sided_faces_are_the_mesh_sub_blocks(headless):
    m = headless["four_sided"]
    assert m["faces_valid"] and m["shape_valid"] and m["valid"]
    assert m["faces"] == m["block_faces"] == m["sub_blocks"] > m["block_count"] == 8
    assert m["area"] == pytest.approx(m["original_area"], rel=1e-9)
    assert m["block_area_error"] < 1e-6  # each block's sub-blocks add up to it
    assert min(m["sides"]) >= 4  # four logical corners (more vertices where a neighbour's line ends)


def test_resizing_the_sketch_recomputes(headless):
    before, after = headless["plate"], headless["resized"]
    assert "Touched" not in headless["resized_state"] and "Invalid" not in headless["resized_state"]
    assert before["bound_box"][0] == pytest.approx(200)
    assert after["bound_box"][0] == pytest.approx(260)
    assert after["original_area"] == pytest.approx(260 * 100 - 2 * 3.141592653589793 * 400, rel=1e-12)
    assert_partition(after)


def test_a_reopened_document_still_recomputes(headless):
    m = headless["reopened"]
    assert m["bound_box"][0] == pytest.approx(230)
    assert_partition(m)
    assert m["overlay_types"] == headless["overlays"]["types"]


def test_undo_removes_the_feature_and_redo_restores_it(headless):
    undo = headless["undo"]
    assert undo["after_undo"] == undo["before"]
    assert headless["base_hidden"] and undo["base_visible"]
    assert headless["redo"] == {"names": True, "blocks": headless["aerofoil"]["block_count"]}


@pytest.mark.parametrize("case", ["plate", "aerofoil"])
def test_step_export_keeps_the_faces(headless, case):
    step, m = headless[f"{case}_step"], headless[case]
    assert step["valid"] and step["faces"] == m["faces"]
    assert step["area"] == pytest.approx(m["area"], rel=1e-7)


def test_overlays_show_the_core_result(headless):
    o = headless["overlays"]
    assert o["medial_axis_edges"] > 10
    assert o["types"] == o["core_types"] and o["singularity_vertices"] == len(o["types"]) > 0


def test_a_solid_stays_one_solid(headless):
    m = headless["solid"]
    assert_partition(m)
    assert m["solids"] == 1  # Part::Cut gives a compound holding one solid
    assert m["faces"] == m["original_faces"] - 1 + m["block_count"]
    assert m["volume"] == pytest.approx(m["original_volume"], rel=1e-9)


@pytest.mark.parametrize("case, words", [("nothing", "Nothing selected"), ("edge", "Edge1 is not a face"),
                                         ("curved", "is not planar"), ("curved_object", "is not planar")])
def test_bad_input_is_a_message_and_changes_nothing(headless, case, words):
    e = headless["errors"][case]
    assert e["message"] is not None and words in e["message"]
    assert e["unchanged"]
