"""Where FreeCAD's Python finds ``medial_cad`` and a shapely 2.x.

Debian's FreeCAD runs the system Python (numpy 1.24, scipy 1.10, shapely
1.8). ``medial_cad`` and shapely 2.x go into a folder of their own with
``python3 -m pip install --no-deps --target DIR "shapely>=2,<2.2" medial_cad``;
:func:`add_library_paths` puts it first on ``sys.path``. Folders searched,
in order: every entry of the environment variable ``MEDIAL_CAD_LIB``
(``os.pathsep``-separated), then ``lib`` beside this package (inside the
installed workbench folder).
"""

from __future__ import annotations

import os
import sys

__all__ = ["library_paths", "add_library_paths", "dependency_problem"]

WORKBENCH_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ICONS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "resources", "icons")
INSTALL_HINT = ('/usr/bin/python3 -m pip install --no-deps --target "{dir}" "shapely>=2,<2.2" medial_cad'
                .format(dir=os.path.join(WORKBENCH_DIR, "lib")))


def library_paths() -> list:
    """The existing library folders, in search order."""
    env = [p for p in os.environ.get("MEDIAL_CAD_LIB", "").split(os.pathsep) if p]
    return [p for p in env + [os.path.join(WORKBENCH_DIR, "lib")] if os.path.isdir(p)]


def add_library_paths() -> list:
    """Put the library folders first on ``sys.path`` (once); returns them."""
    found = library_paths()
    for path in reversed(found):
        if path not in sys.path:
            sys.path.insert(0, path)
    return found


def dependency_problem() -> str | None:
    """Why ``medial_cad`` cannot run in this Python, or None when it can."""
    try:
        import shapely
    except ImportError:
        return f"shapely is missing from FreeCAD's Python; install it with:\n{INSTALL_HINT}"
    if int(shapely.__version__.split(".")[0]) < 2:
        return (f"FreeCAD's Python has shapely {shapely.__version__}; medial_cad needs shapely 2.x "
                f"first on sys.path; install it with:\n{INSTALL_HINT}")
    try:
        import medial_cad  # noqa: F401
    except ImportError as exc:
        return f"medial_cad cannot be imported ({exc}); install it with:\n{INSTALL_HINT}"
    return None
