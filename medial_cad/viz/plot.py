"""Pictures of the pipeline's stages with matplotlib (Agg, headless)."""

from __future__ import annotations

import math
import os

import numpy as np

from ..core.medial import MedialAxis, VertexKind
from ..errors import WriteError

__all__ = ["plot_medial_axis"]

_VERTEX_STYLE = {
    VertexKind.JUNCTION: ("o", "black", "junction"),
    VertexKind.FINITE_CONTACT: ("s", "tab:purple", "finite contact"),
    VertexKind.CURVATURE_CONTACT: ("D", "tab:green", "curvature contact"),
    VertexKind.FLARE_END: ("^", "tab:orange", "flare end"),
}


def _figure(ax):
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    if ax is None:
        fig, ax = plt.subplots(figsize=(9, 6), dpi=110)
    return ax.figure, ax


def plot_boundary(boundary, ax, color="0.15"):
    """Draw every loop of the exact boundary and mark its corners."""
    for crv in boundary.curves:
        xy = crv.evaluate(np.linspace(crv.t0, crv.t1, 200))
        ax.plot(xy[:, 0], xy[:, 1], color=color, lw=1.2)
    c = boundary.corners
    if len(c):
        ax.scatter(c.position[:, 0], c.position[:, 1], s=12, c=np.where(c.convex, "0.3", "tab:red"),
                   zorder=4, marker="s")


def plot_medial_axis(axis: MedialAxis, path: str | os.PathLike | None = None, ax=None,
                     title: str | None = None, circles: bool = True):
    """Boundary, medial axis coloured by θ_m, medial vertices and their inscribed circles.

    Writes ``path`` (PNG or SVG by extension) when given; returns the figure.
    """
    from matplotlib.collections import LineCollection
    from matplotlib.colors import Normalize

    fig, ax = _figure(ax)
    plot_boundary(axis.boundary, ax)
    norm = Normalize(0.0, math.pi)
    segs, vals = [], []
    for e in axis.edges:
        segs.extend(np.stack([e.points[:-1], e.points[1:]], axis=1))
        vals.extend(0.5 * (e.medial_angle[:-1] + e.medial_angle[1:]))
    if segs:
        lc = LineCollection(np.asarray(segs), cmap="viridis", norm=norm, lw=2.0, zorder=3)
        lc.set_array(np.asarray(vals))
        ax.add_collection(lc)
        bar = fig.colorbar(lc, ax=ax, shrink=0.8)
        bar.set_label("medial angle θ_m (rad)")
    for kind, (marker, color, label) in _VERTEX_STYLE.items():
        vs = [v for v in axis.vertices if v.kind == kind]
        if not vs:
            continue
        xy = np.array([v.position for v in vs])
        ax.scatter(xy[:, 0], xy[:, 1], marker=marker, c=color, s=30, zorder=5, label=label)
        if circles and kind != VertexKind.FLARE_END:
            for v in vs:
                ax.add_patch(_circle(v.position, v.radius, color))
    ax.set_aspect("equal")
    ax.legend(loc="upper right", fontsize=7)
    ax.set_title(title or f"medial axis: {len(axis.vertices)} vertices, {len(axis.edges)} edges")
    if path is not None:
        save(fig, path)
    return fig


def _circle(centre, radius, color):
    from matplotlib.patches import Circle

    return Circle(tuple(centre), radius, fill=False, ls="--", lw=0.6, color=color, alpha=0.7)


def save(fig, path) -> None:
    """Save atomically: write a temporary file beside ``path`` then rename it."""
    import matplotlib.pyplot as plt

    path = os.fspath(path)
    ext = os.path.splitext(path)[1].lower()
    if ext not in (".png", ".svg", ".pdf"):
        raise WriteError(f"cannot write a plot as {ext or 'a file without extension'}: use .png or .svg")
    tmp = f"{path}.tmp{os.getpid()}{ext}"
    try:
        fig.savefig(tmp, bbox_inches="tight")
        os.replace(tmp, path)
    except OSError as exc:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise WriteError(f"cannot write {path}: {exc.strerror or exc}") from exc
    finally:
        plt.close(fig)
