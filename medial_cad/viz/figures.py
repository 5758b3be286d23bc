"""The paper's figure for one face: every stage side by side (matplotlib, Agg).

:func:`plot_analysis_positions` draws the medial radii at the analysis
positions of Algorithm 1 (the slivers of the paper's Figs. 7 and 8);
:func:`plot_stages` puts medial axis, singularities with crosses (Fig. 10),
blocks with their template lines dotted (Fig. 14) and the quad mesh in one
figure and writes it in several formats at once.
"""

from __future__ import annotations

import numpy as np

from .plot import plot_decomposition, plot_medial_axis, plot_singularities, save

__all__ = ["plot_analysis_positions", "plot_stages", "save_all"]


def plot_analysis_positions(axis, ax, spacing: float | None = None, color="0.55"):
    """Analysis positions on every medial edge, about every ``spacing``
    (default 1/30 of the face's diagonal) along it (the flux balance uses all
    of the edge's points; this thins them for the eye): a dot, and the two
    medial radii from the position to its touching points, the α curves that
    bound the flux-balance slivers. Returns the number of positions drawn."""
    from matplotlib.collections import LineCollection

    spacing = spacing or axis.boundary.diagonal / 30.0
    radii, dots = [], []
    for e in axis.edges:
        arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(e.points, axis=0), axis=1))])
        if arc[-1] <= 0:
            continue
        marks = np.unique(np.searchsorted(arc, np.arange(0.5 * spacing, arc[-1], spacing)))
        for j in marks[marks < len(arc)]:
            dots.append(e.points[j])
            radii.append([e.right.points[j], e.points[j]])
            radii.append([e.points[j], e.left.points[j]])
    if radii:
        ax.add_collection(LineCollection(np.asarray(radii), colors=color, lw=0.5, zorder=2))
    if dots:
        xy = np.asarray(dots)
        ax.scatter(xy[:, 0], xy[:, 1], s=4, c="k", zorder=4, linewidths=0)
        return len(xy)
    return 0


def plot_stages(result, mesh=None, paths=(), title: str | None = None, window=None):
    """One row per face: medial axis with analysis positions, singularities
    (blue k < 0, red k > 0) with crosses, blocks with template lines dotted,
    and ``mesh`` (a :class:`~medial_cad.QuadMesh`) when given.

    ``result`` is a :class:`~medial_cad.Partition`. Every path in ``paths``
    (``.png``, ``.svg``) is written; returns the figure (closed when written).
    ``window`` = (x0, x1, y0, y1) zooms every panel onto that part of the face.
    """
    from .mesh_plot import plot_mesh

    panels = 4 if mesh is not None else 3
    b = result.boundary
    x0, y0, x1, y1 = b.polygon.bounds
    if window is not None:
        x0, x1, y0, y1 = window
    lo, hi = (x0, y0), (x1, y1)
    aspect = (hi[1] - lo[1]) / max(hi[0] - lo[0], 1e-300)
    import matplotlib.pyplot as plt

    # wide faces: two rows of two panels; others: one row
    rows = 2 if aspect < 0.6 and panels == 4 else 1
    cols = panels // rows
    width = 6.0 if rows == 2 else 4.2
    height = max(1.6, width * min(aspect, 1.4)) + 0.7
    fig, axes = plt.subplots(rows, cols, figsize=(width * cols, height * rows), dpi=100, squeeze=False)
    axes = axes.ravel()
    sing = result.singularities
    plot_medial_axis(result.medial_axis, ax=axes[0], circles=False,
                     title=f"medial axis, θ_m ({_count(len(result.medial_axis.edges), 'edge')})")
    plot_analysis_positions(result.medial_axis, axes[0])
    plot_singularities(sing, ax=axes[1],
                       title=f"singularities Σk = {sing.index_sum} (theorem {sing.expected_index_sum})")
    dec = result.decomposition
    plot_decomposition(dec, ax=axes[2], title=f"{_count(len(dec.blocks), 'block')}, sides "
                       f"{sorted(blk.sides for blk in dec.blocks)}" + ("" if dec.valid else " (INVALID)"))
    if mesh is not None:
        from ..meshing.mesh_quality import quality

        q = quality(mesh, b)
        plot_mesh(mesh, b, ax=axes[3], title=f"{q.quads} quads, {len(q.irregular)} irregular, "
                  f"min SJ {q.min_scaled_jacobian:.2f}")
    for ax in axes:
        if window is not None:
            ax.set_xlim(x0, x1)
            ax.set_ylim(y0, y1)
        ax.set_xticks([])
        ax.set_yticks([])
        ax.title.set_fontsize(9)
        legend = ax.get_legend()
        if legend is not None:
            legend.remove()
    if title:
        fig.suptitle(title, fontsize=11)
    fig.tight_layout()
    if paths:
        save_all(fig, paths)
    return fig


def _count(n: int, noun: str) -> str:
    return f"{n} {noun}{'s' * (n != 1)}"


def save_all(fig, paths) -> None:
    """Save ``fig`` to every path (``.png``, ``.svg``, ``.pdf``), each
    atomically (a temporary file beside it, renamed), then close it."""
    import matplotlib.pyplot as plt

    try:
        for path in paths:
            save(fig, path, close=False)
    finally:
        plt.close(fig)


def figure_cases(faces: dict, out_dir, title: str = "{name}"):
    """For each ``name: face``: partition, mesh and measure it, draw its four
    stages to ``out_dir/name.png`` and ``.svg`` (``title`` formatted with
    the name), and yield ``name, {"partition", "mesh", "quality"}``."""
    import pathlib

    import medial_cad

    out = pathlib.Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    for name, face in faces.items():
        result = medial_cad.partition(face)          # stages 1-4: boundary, medial axis, singularities, blocks
        mesh = result.mesh()                          # stages 5-6: templates, quads
        quality = medial_cad.quality(mesh, result.boundary)
        plot_stages(result, mesh, [out / f"{name}.png", out / f"{name}.svg"], title=title.format(name=name))
        yield name, {"partition": result, "mesh": mesh, "quality": quality}

