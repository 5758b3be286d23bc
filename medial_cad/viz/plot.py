"""Pictures of the pipeline's stages with matplotlib (Agg, headless)."""

from __future__ import annotations

import math
import os

import numpy as np

from ..core.medial import MedialAxis, VertexKind
from ..errors import WriteError
from ..files import atomic_path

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
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc="upper right", fontsize=7)
    ax.set_title(title or f"medial axis: {len(axis.vertices)} vertices, {len(axis.edges)} edges")
    if path is not None:
        save(fig, path)
    return fig


def _circle(centre, radius, color):
    from matplotlib.patches import Circle

    return Circle(tuple(centre), radius, fill=False, ls="--", lw=0.6, color=color, alpha=0.7)


def save(fig, path, close: bool = True) -> None:
    """Save atomically (a temporary file beside ``path``, then renamed), and
    close the figure unless ``close`` is false."""
    import matplotlib.pyplot as plt

    try:
        path = os.fspath(path)
        ext = os.path.splitext(path)[1].lower()
        if ext not in (".png", ".svg", ".pdf"):
            raise WriteError(f"cannot write a plot as {ext or 'a file without extension'}: use .png or .svg")
        with atomic_path(path, "plot") as tmp:
            fig.savefig(tmp, bbox_inches="tight")
    finally:
        if close:
            plt.close(fig)


_FLOW_COLOURS = ("tab:blue", "tab:green", "tab:orange")


def _crosses(ax, sing, spacing, size):
    """The cross field sketched along medial radii (paper Fig. 10, right):
    along each α the cross turns evenly from Ψ(R) to Ψ(R) + ρ."""
    from matplotlib.collections import LineCollection

    segs = []
    for e, flow in zip(sing.medial_axis.edges, sing.flows):
        arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(e.points, axis=0), axis=1))])
        if arc[-1] <= 0:
            continue
        marks = np.unique(np.searchsorted(arc, np.arange(spacing / 2, arc[-1], spacing)))
        for j in marks[marks < len(arc)]:
            p, r_pt, l_pt = e.points[j], e.right.points[j], e.left.points[j]
            for frac in (0.15, 0.5, 0.85):
                # position along α: R -> p for frac < 0.5, p -> L after
                if frac < 0.5:
                    q = r_pt + (p - r_pt) * (frac / 0.5)
                else:
                    q = p + (l_pt - p) * ((frac - 0.5) / 0.5)
                angle = flow.psi_right[j] + flow.rho[j] * frac
                for a in (angle, angle + math.pi / 2):
                    d = 0.5 * size * np.array([math.cos(a), math.sin(a)])
                    segs.append([q - d, q + d])
    if segs:
        ax.add_collection(LineCollection(np.asarray(segs), colors="0.55", lw=0.5, zorder=2))


def plot_singularities(sing, path=None, ax=None, title=None, crosses: bool = True):
    """Medial axis coloured by optimum flow type, singularities (blue k < 0,
    red k > 0, labelled with k) and the cross field along medial radii."""
    from matplotlib.collections import LineCollection
    from matplotlib.lines import Line2D

    fig, ax = _figure(ax)
    axis = sing.medial_axis
    plot_boundary(axis.boundary, ax)
    diag = axis.boundary.diagonal
    for e, flow in zip(axis.edges, sing.flows):
        seg = np.stack([e.points[:-1], e.points[1:]], axis=1)
        colours = [_FLOW_COLOURS[f] for f in np.minimum(flow.flow[:-1], flow.flow[1:])]
        ax.add_collection(LineCollection(seg, colors=colours, lw=2.2, zorder=3))
    if crosses:
        _crosses(ax, sing, diag / 40, diag / 90)
    for p, k in zip(sing.positions, sing.types):
        colour = "tab:blue" if k < 0 else "tab:red"
        ax.scatter([p[0]], [p[1]], s=40 + 25 * abs(k), c=colour, zorder=6, edgecolors="k", linewidths=0.5)
        ax.annotate(f"{k:+d}", p, textcoords="offset points", xytext=(4, 4), fontsize=8, color=colour)
    handles = [Line2D([], [], color=c, lw=2.2, label=f"flow n = {i}") for i, c in enumerate(_FLOW_COLOURS)]
    handles += [Line2D([], [], marker="o", ls="", color="tab:blue", label="k < 0 (valence < 4)"),
                Line2D([], [], marker="o", ls="", color="tab:red", label="k > 0 (valence > 4)")]
    ax.legend(handles=handles, loc="upper right", fontsize=7)
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.set_title(title or f"singularities: Σk = {sing.index_sum} (theorem: {sing.expected_index_sum})")
    if path is not None:
        save(fig, path)
    return fig


def _template_spokes(decomposition) -> list:
    """(centre, spoke end) pairs of every midpoint template: the mesh's and
    the four-sided CAD faces' subdivision lines (none while a block has no
    template)."""
    from ..meshing.errors import MeshingError
    from ..meshing.templates import TemplateKind, template_layout

    try:
        layout = template_layout(decomposition)
    except MeshingError:
        return []
    return [(t.centre, m) for t in layout.templates if t.kind is TemplateKind.MIDPOINT for m in t.spoke_ends]


def plot_decomposition(decomposition, path=None, ax=None, title=None):
    """Blocks (each its own colour), the splits, and the midpoint-subdivision
    lines of every non-quadrilateral block dotted (paper Fig. 14): the spokes
    of its meshing template, from its centre to the point of each side
    nearest it."""
    import matplotlib.pyplot as plt
    from matplotlib.patches import Polygon as PolygonPatch

    fig, ax = _figure(ax)
    sing = decomposition.singularities
    colours = plt.get_cmap("tab20")
    for i, blk in enumerate(decomposition.blocks):
        ring = np.asarray(blk.polygon.exterior.coords)
        ax.add_patch(PolygonPatch(ring, closed=True, facecolor=colours(i % 20), alpha=0.45, lw=0))
        c = np.asarray(blk.polygon.representative_point().coords)[0]
        ax.annotate(f"{blk.sides}", c, fontsize=7, ha="center", color="0.25")
    for centre, m in _template_spokes(decomposition):
        ax.plot([centre[0], m[0]], [centre[1], m[1]], ls=":", color="0.2", lw=1.0)
    plot_boundary(sing.medial_axis.boundary, ax)
    for sp in decomposition.splits:
        ax.plot(sp.points[:, 0], sp.points[:, 1], color="k", lw=1.6)
    for p, k in zip(sing.positions, sing.types):
        ax.scatter([p[0]], [p[1]], s=40, c="tab:blue" if k < 0 else "tab:red", zorder=6, edgecolors="k",
                   linewidths=0.5)
    ax.set_aspect("equal")
    ax.autoscale_view()
    state = "valid" if decomposition.valid else f"{len(decomposition.problems)} problem(s)"
    ax.set_title(title or f"{len(decomposition.blocks)} blocks ({state})")
    if path is not None:
        save(fig, path)
    return fig
