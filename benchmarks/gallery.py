"""The gallery: every example face through every stage, next to gmsh's quasi-structured mesh.

Run by hand (about a minute):  python benchmarks/gallery.py [--out docs] [--repeat 3]

For each face of the figure examples (``examples/03``–``08``, ``10``) this
writes five small PNGs into ``OUT/img/`` — the boundary; the medial axis
coloured by flow type with the singularities (blue k < 0, red k > 0) and
crosses; the blocks with template lines dotted; the medial_cad mesh; gmsh's
quasi-structured mesh (``Mesh.Algorithm = 11``) of the same face — and
``OUT/gallery.md`` with the images side by side and their quality numbers.

Both meshes target h = 1/40 of the face's bounding-box diagonal (gmsh QS
is given 2h, as in ``benchmarks/gmsh_compare.py``: it halves its first
triangulation's size). Times are best of ``--repeat``: ours from the face to
the quads (all six stages), gmsh's geometry construction plus
``mesh.generate(2)``. The face reaches gmsh as the exact curves medial_cad
reads from the OCC face (lines, circles, splines through the exact curve);
both meshes are measured by ``medial_cad.quality`` on the same boundary.
"""

from __future__ import annotations

import argparse
import functools
import importlib.util
import os
import pathlib
import sys
import time
import types

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

from gmsh_compare import gmsh_mesh  # noqa: E402

# (example, face names or None for all) in gallery order
EXAMPLES = (("04_rectangles.py", None), ("05_indents.py", None), ("06_aerofoil.py", None),
            ("07_polygons.py", None), ("08_semicircular_end.py", None), ("10_plate_step.py", None),
            ("03_cadquery_face.py", None))
DPI = 90
PANEL = (4.0, 3.0)


def _load(name):
    spec = importlib.util.spec_from_file_location(name.replace(".py", ""), ROOT / "examples" / name)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def cases() -> dict:
    """name -> OCC face (build123d or cadquery) of every gallery case."""
    out = {}
    for example, names in EXAMPLES:
        module = _load(example)
        if hasattr(module, "faces"):
            found = module.faces()
        elif hasattr(module, "plate"):
            import build123d as bd

            found = {"plate_with_holes": module.plate().faces().sort_by(bd.Axis.Z)[-1]}
        else:
            found = {"gasket": module.gasket()}
        out.update({k: v for k, v in found.items() if names is None or k in names})
    return out


def _best(fn, repeat):
    best, value = float("inf"), None
    for _ in range(repeat):
        t = time.perf_counter()
        value = fn()
        best = min(best, time.perf_counter() - t)
    return best, value


def _ours(face, size):
    import medial_cad

    result = medial_cad.partition(face)
    return result, result.mesh(size=size)


def _counter_clockwise(loop) -> tuple:
    import numpy as np

    xy = np.concatenate([c.evaluate(np.linspace(c.t0, c.t1, 33))[:-1] for c in loop])
    area = np.sum(xy[:, 0] * np.roll(xy[:, 1], -1) - np.roll(xy[:, 0], -1) * xy[:, 1])
    return tuple(loop) if area > 0 else tuple(c.reversed() for c in reversed(loop))


def _as_shape(face, name):
    """The face's exact curves (as medial_cad reads them) as a ``shapes.Shape``
    for ``gmsh_mesh``, every loop counter-clockwise: gmsh's quasi-structured
    mesher folds quads round clockwise hole loops (as round clockwise circles,
    see ``gmsh_compare.py``), which OCC faces have."""
    from medial_cad.cad.occ import face_loops
    from medial_cad.core.shapes import Shape

    outer, holes, _, _ = face_loops(face)
    return Shape(name, _counter_clockwise(outer), tuple(_counter_clockwise(h) for h in holes))


def _panel():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=PANEL, dpi=DPI)
    return fig, ax


def _finish(fig, ax, path, title):
    from medial_cad.viz.figures import save_all

    ax.set_title(title, fontsize=8)
    ax.set_xticks([])
    ax.set_yticks([])
    legend = ax.get_legend()
    if legend is not None:
        legend.remove()
    for extra in fig.axes[1:]:  # colour bars: the panels are too small for them
        extra.remove()
    ax.set_aspect("equal")
    save_all(fig, [path])


def _images(name, result, mesh, gmsh, quality, gmsh_quality, img: pathlib.Path) -> dict:
    from medial_cad.viz import plot_decomposition, plot_singularities
    from medial_cad.viz.mesh_plot import plot_mesh
    from medial_cad.viz.plot import plot_boundary

    paths = {k: img / f"{name}_{k}.png" for k in ("boundary", "singularities", "blocks", "mesh", "gmsh")}
    fig, ax = _panel()
    plot_boundary(result.boundary, ax)
    ax.autoscale_view()
    _finish(fig, ax, paths["boundary"], name)
    fig, ax = _panel()
    sing = result.singularities
    plot_singularities(sing, ax=ax)
    _finish(fig, ax, paths["singularities"], f"k = {sorted(sing.types.tolist())}")
    fig, ax = _panel()
    dec = result.decomposition
    plot_decomposition(dec, ax=ax)
    blocks = f"{len(dec.blocks)} block{'s' * (len(dec.blocks) != 1)}"
    _finish(fig, ax, paths["blocks"], f"{blocks}, sides {sorted(b.sides for b in dec.blocks)}")
    fig, ax = _panel()
    plot_mesh(mesh, result.boundary, ax=ax)
    _finish(fig, ax, paths["mesh"], f"medial_cad: {quality['quads']} quads")
    fig, ax = _panel()
    plot_mesh(gmsh, result.boundary, ax=ax)
    _finish(fig, ax, paths["gmsh"], f"gmsh QS: {gmsh_quality['quads']} quads")
    return paths


def run(out: pathlib.Path, repeat: int = 3) -> list:
    import medial_cad

    img = out / "img"
    img.mkdir(parents=True, exist_ok=True)
    rows = []
    for name, face in cases().items():
        boundary = medial_cad.partition(face).boundary
        h = boundary.diagonal / 40.0
        t_ours, (result, mesh) = _best(functools.partial(_ours, face, h), repeat)
        shape = _as_shape(face, name)
        t_gmsh, g = _best(functools.partial(gmsh_mesh, shape, 2 * h, 11, False), repeat)
        gmsh = types.SimpleNamespace(points=g.points, quads=g.quads, sub_blocks=(), n_quads=len(g.quads))
        quality = medial_cad.quality(mesh, result.boundary).summary()
        gmsh_quality = medial_cad.quality(gmsh, result.boundary).summary()
        paths = _images(name, result, mesh, gmsh, quality, gmsh_quality, img)
        rows.append({"face": name, "size": h, "paths": paths, "triangles": g.triangles,
                     "medial_cad": dict(quality, time_s=t_ours), "gmsh QS": dict(gmsh_quality, time_s=t_gmsh)})
        print(f"{name:22s} ours {t_ours:6.3f} s, {quality['irregular']} irregular, min SJ "
              f"{quality['min_scaled_jacobian']:.3f}; gmsh {t_gmsh:6.3f} s, {gmsh_quality['irregular']} irregular, "
              f"min SJ {gmsh_quality['min_scaled_jacobian']:.3f}", flush=True)
    return rows


def _numbers(q) -> str:
    return (f"{q['quads']} quads, {q['irregular']} irregular, SJ min {q['min_scaled_jacobian']:.2f} / "
            f"mean {q['mean_scaled_jacobian']:.2f}, {q['inverted']} inverted, {q['time_s'] * 1e3:.0f} ms")


def markdown(rows, out: pathlib.Path) -> str:
    lines = [
        "# Gallery",
        "",
        "Every face of the figure examples (`examples/03`–`08`, `10`) through the stages, next to",
        "gmsh's quasi-structured quad mesh (`Mesh.Algorithm = 11`) of the same face. Regenerate with",
        "`python benchmarks/gallery.py` (needs gmsh, build123d, cadquery, matplotlib).",
        "",
        "Both meshes target h = 1/40 of the face's bounding-box diagonal (gmsh QS is given 2h: it",
        "halves its first triangulation's size). *Irregular*: interior vertices whose valence is not",
        "4. *SJ*: scaled Jacobian, the smallest over a quad's corners (1 for a rectangle, ≤ 0 folded).",
        "*Time*: best of 3 on a shared machine; ours from the OCC face to the quads (boundary, medial",
        "axis, singularities, blocks, templates, mesh), gmsh's geometry construction plus",
        "`mesh.generate(2)`. Measured by `medial_cad.quality` on the same exact boundary.",
        "",
        "| face | mesher | quads | irregular | min SJ | mean SJ | inverted | time (ms) |",
        "|---|---|---:|---:|---:|---:|---:|---:|",
    ]
    for r in rows:
        for method in ("medial_cad", "gmsh QS"):
            q = r[method]
            tri = f" (+{r['triangles']} tri)" if method == "gmsh QS" and r["triangles"] else ""
            lines.append(f"| {r['face']} | {method} | {q['quads']}{tri} | {q['irregular']} | "
                         f"{q['min_scaled_jacobian']:.3f} | {q['mean_scaled_jacobian']:.3f} | {q['inverted']} | "
                         f"{q['time_s'] * 1e3:.0f} |")
    lines.append("")
    for r in rows:
        rel = {k: os.path.relpath(p, out).replace(os.sep, "/") for k, p in r["paths"].items()}
        lines += [
            f"## {r['face']}",
            "",
            "| boundary | medial axis, singularities | blocks | medial_cad mesh | gmsh QS mesh |",
            "|---|---|---|---|---|",
            "| " + " | ".join(f"![{r['face']} {k}]({rel[k]})" for k in
                             ("boundary", "singularities", "blocks", "mesh", "gmsh")) + " |",
            f"| h = {r['size']:.3g} | | | {_numbers(r['medial_cad'])} | {_numbers(r['gmsh QS'])} |",
            "",
        ]
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=str(ROOT / "docs"), help="folder for gallery.md and img/ (default docs/)")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args(argv)
    out = pathlib.Path(args.out)
    rows = run(out, args.repeat)
    text = markdown(rows, out)
    tmp = out / f".gallery.md.tmp{os.getpid()}"
    tmp.write_text(text + "\n")
    os.replace(tmp, out / "gallery.md")
    print(f"wrote {out / 'gallery.md'} and {len(rows) * 5} images in {out / 'img'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
