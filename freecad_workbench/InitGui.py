# FreeCAD runs this file (exec, no __file__) when the GUI starts.


class MedialCadWorkbench(Workbench):  # noqa: F821 - Workbench is FreeCAD's, given to this file
    MenuText = "Medial CAD"
    ToolTip = "Partition planar faces into blocks for structured quad meshing (medial axis)"

    def __init__(self):
        from medialcad_workbench.paths import ICONS

        self.__class__.Icon = ICONS + "/MedialCad.svg"

    def Initialize(self):
        from medialcad_workbench import commands

        commands.register()
        self.appendToolbar("Medial CAD", [commands.COMMAND])
        self.appendMenu("Medial CAD", [commands.COMMAND])

    def GetClassName(self):
        return "Gui::PythonWorkbench"


Gui.addWorkbench(MedialCadWorkbench())  # noqa: F821
