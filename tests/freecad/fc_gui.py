# Run by tests/freecad/test_gui.py as `xvfb-run freecad fc_gui.py`: activates
# the Medial CAD workbench, tries the command on bad selections, selects the
# plate's face, runs "Partition face" through Gui.runCommand, accepts the task
# panel, saves a screenshot of the 3D view, and reports what it saw as JSON.
import json
import os
import time
import traceback

import FreeCAD as App
import FreeCADGui as Gui

OUT_DIR = os.environ["MEDIAL_CAD_TEST_OUT"]
report = {}


def settle(seconds=0.2):
    from PySide import QtGui

    end = time.time() + seconds
    while time.time() < end:
        QtGui.QApplication.processEvents()
        time.sleep(0.01)


def report_view_text() -> str:
    from PySide import QtGui

    mw = Gui.getMainWindow()
    views = [w for w in mw.findChildren(QtGui.QTextEdit) if "report" in (w.objectName() or "").lower()]
    return "\n".join(v.toPlainText() for v in views)


def messages() -> list:
    """Texts of the workbench's open message boxes (then closed)."""
    from PySide import QtGui

    boxes = [w for w in QtGui.QApplication.topLevelWidgets()
             if w.objectName() == "MedialCadMessage" and w.isVisible()]
    boxes += [w for w in Gui.getMainWindow().findChildren(QtGui.QMessageBox, "MedialCadMessage") if w.isVisible()]
    texts = sorted({b.text() for b in boxes})
    for b in boxes:
        b.close()
    settle(0.1)
    return texts


def attempt(doc, select):
    """Run the command on a bad selection: message, document unchanged?"""
    Gui.Selection.clearSelection()
    select()
    before = ([o.Name for o in doc.Objects], doc.UndoCount)
    log_before = len(report_view_text())
    Gui.runCommand("MedialCad_PartitionFace")
    settle()
    log = report_view_text()[log_before:]
    return {"messages": messages(), "unchanged": before == ([o.Name for o in doc.Objects], doc.UndoCount),
            "traceback": "Traceback" in log, "dialog": bool(Gui.Control.activeDialog()), "log": log[-500:]}


def main():
    from medial_cad.cad.freecad_part import face_from_loops
    from medial_cad.core import shapes

    Gui.activateWorkbench("MedialCadWorkbench")
    settle()
    wb = Gui.activeWorkbench()
    report["workbench"] = {"name": wb.name(), "menu_text": wb.MenuText,
                           "commands": list(Gui.listCommands()).count("MedialCad_PartitionFace")}
    from PySide import QtGui

    mw = Gui.getMainWindow()
    report["toolbar_actions"] = [a.text() for tb in mw.findChildren(QtGui.QToolBar) if tb.windowTitle() == "Medial CAD"
                                 for a in tb.actions()]
    report["menu_actions"] = [a.text() for m in mw.menuBar().actions() if m.text().replace("&", "") == "Medial CAD"
                              for a in m.menu().actions()]

    doc = App.newDocument("Gui")
    s = shapes.plate_with_holes()
    plate = doc.addObject("Part::Feature", "Plate")
    plate.Shape = face_from_loops(s.outer, s.holes)
    cylinder = doc.addObject("Part::Cylinder", "Cylinder")
    cylinder.Placement.Base = App.Vector(0, 0, 50)
    doc.recompute()
    report["undo_mode"] = doc.UndoMode

    report["bad"] = {
        "nothing": attempt(doc, lambda: None),
        "edge": attempt(doc, lambda: Gui.Selection.addSelection(doc.Name, plate.Name, "Edge1")),
        "curved": attempt(doc, lambda: Gui.Selection.addSelection(doc.Name, cylinder.Name, "Face1")),
    }
    cylinder.Visibility = False

    from medialcad_workbench.panel import PartitionPanel

    Gui.Selection.clearSelection()
    Gui.Selection.addSelection(doc.Name, plate.Name, "Face1")
    Gui.runCommand("MedialCad_PartitionFace")
    settle()
    panel = PartitionPanel.current
    report["panel_open"] = panel is not None and bool(Gui.Control.activeDialog())
    panel.medial_axis.setChecked(True)
    panel.singularities.setChecked(True)
    report["accepted"] = panel.accept()
    settle()
    feature = doc.getObject("Partition")
    report["feature"] = {"blocks": feature.BlockCount, "faces": len(feature.Shape.Faces), "valid": feature.Valid,
                         "colours": len(set(feature.ViewObject.DiffuseColor)),
                         "children": [c.Name for c in feature.ViewObject.Proxy.claimChildren()],
                         "point_colours": len(doc.getObject("Partition_Singularities").ViewObject.PointColorArray),
                         "base_visible": plate.Visibility}
    report["dialog_closed"] = not Gui.Control.activeDialog()

    view = Gui.activeDocument().activeView()
    view.viewTop()
    Gui.SendMsgToActiveView("ViewFit")
    settle(0.5)
    shot = os.path.join(OUT_DIR, "partition.png")
    view.saveImage(shot, 1000, 700, "White")
    report["screenshot"] = shot

    names = [o.Name for o in doc.Objects]
    Gui.runCommand("Std_Undo")
    settle()
    report["after_undo"] = {"names": [o.Name for o in doc.Objects], "base_visible": plate.Visibility}
    Gui.runCommand("Std_Redo")
    settle()
    report["after_redo"] = [o.Name for o in doc.Objects] == names
    report["tracebacks"] = report_view_text().count("Traceback")
    App.closeDocument(doc.Name)


rc = 0
try:
    main()
except Exception:
    report["error"] = traceback.format_exc()
    rc = 1
finally:
    with open(os.path.join(OUT_DIR, "gui.json"), "w") as fh:
        json.dump(report, fh, indent=1)
    for name in list(App.listDocuments()):
        App.closeDocument(name)
    os._exit(rc)
