"""The task panel of "Partition face": target size, four-sided, overlays."""

from __future__ import annotations

import FreeCAD as App
import FreeCADGui as Gui
from PySide import QtCore, QtGui

from .feature import ICON, PartitionError, make_partition

__all__ = ["PartitionPanel", "tell"]

_open_messages = []  # non-modal boxes stay referenced until closed


def tell(message: str, title: str = "Partition face") -> None:
    """Show a message the FreeCAD way (report view, status bar and a
    non-modal box) without raising or blocking."""
    App.Console.PrintWarning(f"{title}: {message}\n")
    window = Gui.getMainWindow()
    window.statusBar().showMessage(message.splitlines()[0], 15000)
    box = QtGui.QMessageBox(QtGui.QMessageBox.Warning, title, message, QtGui.QMessageBox.Ok, window)
    box.setObjectName("MedialCadMessage")
    box.setWindowModality(QtCore.Qt.NonModal)
    box.setAttribute(QtCore.Qt.WA_DeleteOnClose)
    box.finished.connect(lambda *_: _open_messages.remove(box) if box in _open_messages else None)
    _open_messages.append(box)
    box.show()


class PartitionPanel:
    """Options, then OK: one partition feature per selected object."""

    current = None  # the open panel (scripts and tests reach it here)

    def __init__(self, targets):
        self.targets = targets  # [(object, [face names]), ...]
        self.form = QtGui.QWidget()
        self.form.setWindowTitle("Partition face")
        self.form.setWindowIcon(QtGui.QIcon(ICON))
        layout = QtGui.QFormLayout(self.form)
        picked = ", ".join(f"{obj.Label}" + (f" ({', '.join(names)})" if names else "") for obj, names in targets)
        layout.addRow(QtGui.QLabel(f"Faces: {picked}"))
        self.size = QtGui.QDoubleSpinBox()
        self.size.setRange(0.0, 1e9)
        self.size.setDecimals(4)
        self.size.setSuffix(" mm")
        self.size.setSpecialValueText("automatic")
        self.size.setToolTip("Largest boundary sample spacing; automatic: 1 % of each face's diagonal")
        layout.addRow("Target size", self.size)
        self.four_sided = QtGui.QCheckBox("Four-sided faces (midpoint subdivision of every block)")
        self.medial_axis = QtGui.QCheckBox("Show the medial axis")
        self.singularities = QtGui.QCheckBox("Show the singularities (red k > 0, blue k < 0)")
        self.singularities.setChecked(True)
        for box in (self.four_sided, self.medial_axis, self.singularities):
            layout.addRow(box)
        PartitionPanel.current = self

    def getStandardButtons(self):
        return int(QtGui.QDialogButtonBox.Ok | QtGui.QDialogButtonBox.Cancel)

    def accept(self):
        doc = App.ActiveDocument
        made = []
        for obj, names in self.targets:
            try:
                made.append(make_partition(doc, obj, names, size=self.size.value() or None,
                                           four_sided=self.four_sided.isChecked(),
                                           medial_axis=self.medial_axis.isChecked(),
                                           singularities=self.singularities.isChecked()))
            except PartitionError as exc:
                tell(str(exc))
                return False
        self._close()
        Gui.Selection.clearSelection()  # a selected feature would hide the block colours
        return True

    def reject(self):
        self._close()
        return True

    def _close(self):
        PartitionPanel.current = None
        Gui.Control.closeDialog()
