"""The Medial CAD workbench for FreeCAD: a "Partition face" command over
:mod:`medial_cad`.

The algorithm lives in ``medial_cad`` (its core needs numpy, scipy and
shapely only); this package gathers FreeCAD input, runs
:func:`medial_cad.partition` through :mod:`medial_cad.cad.freecad_part` and
keeps the result as a parametric feature. GUI code sits in
:mod:`medialcad_workbench.commands`, :mod:`~medialcad_workbench.panel` and
:mod:`~medialcad_workbench.viewproviders`, imported only when FreeCAD's GUI
is up; :func:`make_partition` works headless in ``freecadcmd``.
"""

__all__ = ["make_partition", "PartitionError"]


def __getattr__(name):
    # lazy: Init.py imports this package before medial_cad is on sys.path
    if name in __all__:
        from . import feature

        return getattr(feature, name)
    raise AttributeError(name)
