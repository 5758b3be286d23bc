"""Running FreeCAD (Debian's 0.20, its own Python) from the test suite.

Each test runs ``freecadcmd`` or, for the GUI, ``xvfb-run freecad`` as a
subprocess on one of the ``fc_*.py`` scripts here (they need FreeCAD's
modules, so pytest never imports them). The workbench is installed the way
the README says: copied into ``<user home>/Mod/MedialCAD``, ``medial_cad``
and shapely 2.x in ``--target`` folders named by ``MEDIAL_CAD_LIB``; HOME and
FREECAD_USER_HOME point into a temporary folder. Without FreeCAD the tests
skip, unless the environment variable CI is set: then they fail.
"""

from __future__ import annotations

import json
import os
import pathlib
import shutil
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
HERE = pathlib.Path(__file__).resolve().parent
FREECAD_PYTHON = "/usr/bin/python3"  # Debian's FreeCAD runs the system Python
SHAPELY = "shapely>=2,<2.2"  # 2.2 needs numpy >= 1.26; Debian 12 has 1.24

collect_ignore_glob = ["fc_*.py"]


def missing(what: str):
    """Skip, or fail under CI, for a missing FreeCAD piece."""
    if os.environ.get("CI"):
        pytest.fail(f"{what} is missing (CI is set: FreeCAD tests must run)")
    pytest.skip(f"{what} is missing")


def _shapely_folder(tmp: pathlib.Path) -> pathlib.Path:
    """A folder holding shapely 2.x for FreeCAD's Python: MEDIAL_CAD_FREECAD_SITE
    (made by .ci/run), else one installed here as the README says."""
    given = os.environ.get("MEDIAL_CAD_FREECAD_SITE")
    if given:
        return pathlib.Path(given)
    folder = tmp / "site"
    out = subprocess.run([FREECAD_PYTHON, "-m", "pip", "install", "--quiet", "--no-deps", "--target",
                          str(folder), SHAPELY], capture_output=True, text=True, timeout=300)
    if out.returncode != 0:
        missing(f"shapely 2.x for FreeCAD's Python (pip: {out.stderr.strip()[-300:]})")
    return folder


@pytest.fixture(scope="session")
def freecad_env(tmp_path_factory):
    """Environment variables for a FreeCAD run with the workbench installed."""
    if shutil.which("freecadcmd") is None:
        missing("freecadcmd (apt-get install freecad)")
    if not os.path.exists(FREECAD_PYTHON):
        missing(FREECAD_PYTHON)
    tmp = tmp_path_factory.mktemp("freecad")
    user = tmp / "user"
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc", "lib")
    shutil.copytree(ROOT / "freecad_workbench", user / "Mod" / "MedialCAD", ignore=ignore)
    lib = tmp / "lib"  # what `pip install --no-deps --target lib .` puts there: the package
    shutil.copytree(ROOT / "medial_cad", lib / "medial_cad", ignore=ignore)
    site = _shapely_folder(tmp)
    (tmp / "home").mkdir()
    env = dict(os.environ)
    for name in ("PYTHONPATH", "PYTHONHOME", "VIRTUAL_ENV"):  # FreeCAD runs Debian's own Python
        env.pop(name, None)
    env.update(HOME=str(tmp / "home"), FREECAD_USER_HOME=str(user), MEDIAL_CAD_LIB=os.pathsep.join([str(lib), str(site)]),
               MESA_SHADER_CACHE_DISABLE="true", QTWEBENGINE_DISABLE_SANDBOX="1",
               PYTHONDONTWRITEBYTECODE="1", MEDIAL_CAD_TEST_OUT=str(tmp / "out"))
    (tmp / "out").mkdir()
    return env


def run_script(env: dict, script: str, gui: bool = False, timeout: float = 600) -> dict:
    """Run ``fc_<script>.py`` in FreeCAD; its JSON report (``<out>/<script>.json``)."""
    path = HERE / f"fc_{script}.py"
    report = pathlib.Path(env["MEDIAL_CAD_TEST_OUT"]) / f"{script}.json"
    if report.exists():
        report.unlink()
    if gui:
        for tool in ("freecad", "xvfb-run", "xauth"):
            if shutil.which(tool) is None:
                missing(f"{tool} (apt-get install freecad xvfb xauth)")
        cmd = ["xvfb-run", "-a", "-s", "-screen 0 1280x1024x24", "freecad", str(path)]
    else:
        # `freecadcmd script.py` exits 0 when the script raises; exec() does not
        cmd = ["freecadcmd", "-c", f"exec(open({str(path)!r}).read())"]
    out = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=timeout, cwd=env["HOME"])
    log = f"exit {out.returncode}\n--- stdout\n{out.stdout[-4000:]}\n--- stderr\n{out.stderr[-4000:]}"
    assert report.exists(), f"the script wrote no report\n{log}"
    data = json.loads(report.read_text())
    assert not data.get("error"), f"{data['error']}\n{log}"
    assert out.returncode == 0, log
    data["_log"] = log
    return data
