"""The workbench in FreeCAD's GUI under Xvfb (issue 7): the toolbar button
and menu entry, Gui.runCommand on a selected face, the task panel, undo,
a screenshot of the coloured blocks; bad selections give a message."""

import pathlib

import numpy as np
import pytest

from .conftest import run_script

pytestmark = pytest.mark.freecad


@pytest.fixture(scope="module")
def gui(freecad_env):
    return run_script(freecad_env, "gui", gui=True)


def test_workbench_has_the_button_and_menu_entry(gui):
    assert gui["workbench"] == {"name": "MedialCadWorkbench", "menu_text": "Medial CAD", "commands": 1}
    assert gui["toolbar_actions"] == ["Partition face"]
    assert gui["menu_actions"] == ["Partition face"]


def test_command_partitions_the_selected_face(gui):
    assert gui["panel_open"] and gui["accepted"] and gui["dialog_closed"]
    f = gui["feature"]
    assert f["blocks"] == f["faces"] == 8 and f["valid"]
    assert f["colours"] == 8  # one colour per block
    assert f["children"] == ["Partition_MedialAxis", "Partition_Singularities"]
    assert f["point_colours"] == 8 and not f["base_visible"]


def test_undo_and_redo_through_the_gui(gui):
    assert gui["after_undo"] == {"names": ["Plate", "Cylinder"], "base_visible": True}
    assert gui["after_redo"]
    assert gui["tracebacks"] == 0


@pytest.mark.parametrize("case, words", [("nothing", "Nothing selected"), ("edge", "Plate.Edge1 is not a face"),
                                         ("curved", "Cylinder.Face1 is not planar")])
def test_bad_selection_gives_a_message_and_changes_nothing(gui, case, words):
    bad = gui["bad"][case]
    assert len(bad["messages"]) == 1 and words in bad["messages"][0]
    assert words in bad["log"]  # the report view has it too
    assert bad["unchanged"] and not bad["traceback"] and not bad["dialog"]


def test_screenshot_shows_the_blocks(gui):
    from PIL import Image

    image = np.asarray(Image.open(pathlib.Path(gui["screenshot"])).convert("RGB"), float) / 255
    assert image.shape[:2] == (700, 1000)
    saturation = image.max(axis=2) - image.min(axis=2)
    coloured = saturation > 0.2  # the pastel block faces; the background is white
    assert coloured.mean() > 0.2, f"only {coloured.mean():.1%} of the view is coloured"
    hues = {tuple(np.round(px * 8)) for px in image[coloured][::97]}
    assert len(hues) >= 6, "the blocks should show in several colours"
