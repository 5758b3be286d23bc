"""The "Partition face" command: gathers the selection, opens the panel."""

from __future__ import annotations

import FreeCAD as App
import FreeCADGui as Gui

from .feature import ICON, PartitionError, resolve_faces
from .paths import dependency_problem

__all__ = ["PartitionFaceCommand", "selected_targets", "COMMAND"]

COMMAND = "MedialCad_PartitionFace"


def selected_targets() -> list:
    """``[(object, [face names]), ...]`` from the selection: faces picked in
    the 3D view, or whole objects picked in the tree. Raises
    :class:`PartitionError` when that is not planar faces."""
    selection = Gui.Selection.getSelectionEx()
    if not selection:
        resolve_faces(None)  # raises the "nothing selected" message
    targets = []
    for sel in selection:
        names = [n for n in sel.SubElementNames if n]
        resolve_faces(sel.Object, names)
        targets.append((sel.Object, names))
    return targets


class PartitionFaceCommand:
    def GetResources(self):
        return {
            "Pixmap": ICON,
            "MenuText": "Partition face",
            "ToolTip": ("Partition the selected planar faces into blocks for structured quad meshing "
                        "(medial axis and mesh singularities)"),
        }

    def IsActive(self):
        return App.ActiveDocument is not None

    def Activated(self):
        from .panel import PartitionPanel, tell

        problem = dependency_problem()
        if problem:
            tell(problem)
            return
        try:
            targets = selected_targets()
        except PartitionError as exc:
            tell(str(exc))
            return
        if Gui.Control.activeDialog():
            tell("Close the open task dialog first.")
            return
        Gui.Control.showDialog(PartitionPanel(targets))


def register():
    Gui.addCommand(COMMAND, PartitionFaceCommand())
