# FreeCAD runs this file (exec, no __file__) at start-up, headless too:
# make medial_cad and shapely 2.x importable for the Medial CAD workbench.
import medialcad_workbench.paths

medialcad_workbench.paths.add_library_paths()
