"""Pictures of quad meshes (matplotlib, the ``viz`` extra)."""

from __future__ import annotations

import numpy as np

from .plot import _figure, plot_boundary, save

__all__ = ["plot_mesh"]


def plot_mesh(mesh, boundary=None, path=None, ax=None, title: str | None = None, quality: bool = True):
    """Quads (shaded by scaled Jacobian when ``quality``), sub-block outlines
    in bold, interior irregular vertices marked by valence.

    Writes ``path`` (PNG or SVG by extension) when given; returns the figure.
    """
    from matplotlib.collections import LineCollection, PolyCollection

    from ..meshing.mesh_quality import scaled_jacobians, vertex_valence

    fig, ax = _figure(ax)
    polys = mesh.points[mesh.quads]
    if quality:
        sj = scaled_jacobians(mesh.points, mesh.quads)
        coll = PolyCollection(polys, array=sj, cmap="RdYlGn", clim=(0.0, 1.0), edgecolors="0.35", linewidths=0.3)
        ax.add_collection(coll)
        fig.colorbar(coll, ax=ax, shrink=0.7, label="scaled Jacobian")
    else:
        ax.add_collection(PolyCollection(polys, facecolors="0.95", edgecolors="0.35", linewidths=0.3))
    outlines = []
    for sb in mesh.sub_blocks:
        g = sb.nodes
        ring = np.concatenate([g[:, 0], g[-1, 1:], g[-2::-1, -1], g[0, -2:0:-1], g[:1, 0]])
        pts = mesh.points[ring]
        outlines.extend(np.stack([pts[:-1], pts[1:]], axis=1))
    ax.add_collection(LineCollection(outlines, colors="black", linewidths=1.1))
    if boundary is not None:
        plot_boundary(boundary, ax, color="tab:blue")
    valence, interior = vertex_valence(mesh)
    for v, marker, colour in ((3, "v", "tab:blue"), (5, "^", "tab:red"), (6, "h", "tab:purple")):
        at = np.nonzero(interior & (valence == v))[0]
        if len(at):
            ax.scatter(*mesh.points[at].T, marker=marker, s=50, c=colour, zorder=5, label=f"valence {v}")
    other = np.nonzero(interior & (valence != 4) & ~np.isin(valence, (3, 5, 6)))[0]
    if len(other):
        ax.scatter(*mesh.points[other].T, marker="*", s=70, c="black", zorder=5, label="other irregular")
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc="best", fontsize=8)
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.set_title(title or f"{mesh.n_quads} quads, {len(mesh.sub_blocks)} sub-blocks")
    if path is not None:
        save(fig, path)
    return fig
