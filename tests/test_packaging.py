"""The package imports without CAD kernels, and the README's commands hold (issue 2)."""

import pathlib
import re
import subprocess
import sys
import textwrap

ROOT = pathlib.Path(__file__).resolve().parents[1]

BLOCK_CAD = textwrap.dedent("""
    import importlib.abc, sys
    class Block(importlib.abc.MetaPathFinder):
        def find_spec(self, name, path=None, target=None):
            if name.split('.')[0] in {'OCP', 'cadquery', 'build123d', 'FreeCAD', 'Part', 'matplotlib', 'numba'}:
                raise ImportError('blocked: ' + name)
    sys.meta_path.insert(0, Block())
""")


def _run(code):
    return subprocess.run([sys.executable, "-c", BLOCK_CAD + code], capture_output=True, text=True,
                          cwd=ROOT, timeout=300)


def test_core_works_without_ocp():
    out = _run(textwrap.dedent("""
        import medial_cad
        from medial_cad.core import shapes
        axis = medial_cad.medial_axis(shapes.plate_with_holes().boundary())
        assert 'OCP' not in sys.modules and 'matplotlib' not in sys.modules
        # the optional kernels fall back to numpy without numba
        from medial_cad.core import jit
        assert not jit.enabled() and 'numba' not in sys.modules
        print(len(axis.vertices), len(axis.edges))
    """))
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["10", "11"]


def test_numba_is_imported_on_first_use_only():
    out = subprocess.run([sys.executable, "-c", "import sys, medial_cad; print('numba' in sys.modules)"],
                         capture_output=True, text=True, cwd=ROOT, timeout=300)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["False"]


def test_cad_input_without_ocp_is_a_clear_error():
    out = _run(textwrap.dedent("""
        import medial_cad
        try:
            medial_cad.Boundary.from_face(object())
        except medial_cad.UnsupportedInputError as exc:
            print('ok', exc)
    """))
    assert out.returncode == 0, out.stderr
    assert out.stdout.startswith("ok") and "medial_cad[cad]" in out.stdout


def _quick_start():
    text = (ROOT / "README.md").read_text()
    section = re.search(r"## Quick start\n(.*?)\n## ", text, re.S).group(1)
    return re.findall(r"```(?:sh|bash)\n(.*?)\n```", section, re.S)


def test_readme_quick_start_has_two_commands():
    commands = _quick_start()
    assert len(commands) == 2
    install_demo, install_test = commands
    assert "medial-cad demo" in install_demo
    assert "pytest" in install_test
    # the CI script runs the README's test command verbatim
    assert install_test.strip() in (ROOT / ".ci" / "run").read_text()


def test_readme_demo_command_runs(tmp_path):
    """Run the main job exactly as the README's first command does (install already done)."""
    install_demo = _quick_start()[0]
    demo = install_demo.split("&&")[-1].strip()
    assert demo.startswith("medial-cad demo")
    out = subprocess.run([sys.executable, "-m", "medial_cad.cli", *demo.split()[1:]], cwd=tmp_path,
                         capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    png = tmp_path / "medial_cad_demo" / "medial_axis.png"
    assert png.stat().st_size > 10_000
    assert str(png.relative_to(tmp_path)) in out.stdout


def test_console_script_is_installed():
    import shutil

    exe = shutil.which("medial-cad") or str(pathlib.Path(sys.executable).parent / "medial-cad")
    out = subprocess.run([exe, "--help"], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0 and "demo" in out.stdout
