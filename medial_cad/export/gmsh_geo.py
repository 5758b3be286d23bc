"""gmsh ``.geo`` scripts that rebuild the block structure for gmsh's
transfinite mesher.

The script uses the OpenCASCADE kernel. Every zone is a ``Plane Surface``
bounded by the zone's sides, cut into curves at the ends of their runs
(:mod:`.structure`): a curve per boundary-curve piece or per interface with
one neighbour, shared by the two zones it separates. Every curve is
``Transfinite`` with the node count medial_cad assigned to it, every surface
``Transfinite`` with the zone's four corners given explicitly (a side may
hold several curves) and ``Recombine``-d, so gmsh meshes each zone as the same
structured grid: the same node count, the same quad count.

Geometry: boundary lines stay ``Line``; circular arcs become ``Circle`` arcs
through their centre (a piece sweeping more than 0.9 π is cut at a mesh node
into shorter arcs); other boundary curves (ellipses, NURBS) are ``Spline``
curves interpolating the exact curve at the mesh nodes and three points
between each pair; interfaces are a ``Line`` when straight, else a
``Spline`` through medial_cad's (smoothed) nodes on them. Centres and spline
points are deleted after use, so no stray point gets a mesh node.

Physical groups: ``Physical Curve("edge<n>")`` per original CAD edge,
``Physical Surface("<zone name>")`` per zone. Coordinates are the face's
local frame. Mesh with ``gmsh -2 out.geo`` (or ``gmsh.open`` and
``gmsh.model.mesh.generate(2)``).
"""

from __future__ import annotations

import math

import numpy as np

from ..core.geometry import Arc, Line, Reversed
from .files import atomic_path
from .structure import Patch, Side, is_straight, side_nodes

__all__ = ["write_geo"]

_MAX_SWEEP = 0.9 * math.pi


class _Script:
    def __init__(self, structure):
        self.s = structure
        self.lines = ['SetFactory("OpenCASCADE");', f"h = {structure.size:.12g};"]
        self.point_of = {}  # mesh node -> gmsh point
        self.n_points = 0
        self.curves = {}  # canonical node chain -> (curve tag, chain as stored)
        self.helpers = []  # centre and spline points to delete
        self.n_curves = 0
        self.physical = {}  # family -> curve tags
        self.family = {c: name for name, cs in structure.families.items() for c in cs}

    def point(self, node=None, xy=None) -> int:
        if node is not None and node in self.point_of:
            return self.point_of[node]
        self.n_points += 1
        x, y = self.s.points[node] if xy is None else xy
        self.lines.append(f"Point({self.n_points}) = {{{x:.15g}, {y:.15g}, 0, h}};")
        if node is not None:
            self.point_of[node] = self.n_points
        else:
            self.helpers.append(self.n_points)
        return self.n_points

    def curve(self, chain, curve_index) -> list:
        """Signed curve tags covering ``chain`` (mesh nodes in walking order)."""
        key = tuple(chain) if (chain[0], chain[1]) < (chain[-1], chain[-2]) else tuple(chain[::-1])
        if key not in self.curves:
            self.curves[key] = self._new_curves(list(key), curve_index)
        tags = self.curves[key]
        return tags if key[0] == chain[0] and key[1] == chain[1] else [-t for t in tags[::-1]]

    def _new_curves(self, chain, curve_index) -> list:
        tags = []
        for piece, kind, extra in self._pieces(chain, curve_index):
            ends = [self.point(piece[0]), self.point(piece[-1])]
            self.n_curves += 1
            tag = self.n_curves
            if kind == "line":
                self.lines.append(f"Line({tag}) = {{{ends[0]}, {ends[1]}}};")
            elif kind == "circle":
                centre = self.point(xy=extra)
                self.lines.append(f"Circle({tag}) = {{{ends[0]}, {centre}, {ends[1]}}};")
            else:
                inner = [self.point(xy=p) for p in extra]
                self.lines.append(f"Spline({tag}) = {{{', '.join(map(str, [ends[0]] + inner + [ends[1]]))}}};")
            self.lines.append(f"Transfinite Curve{{{tag}}} = {len(piece)};")
            if curve_index is not None:
                self.physical.setdefault(self.family[curve_index], []).append(tag)
            tags.append(tag)
        return tags

    def _pieces(self, chain, curve_index):
        """(node run, kind, centre or spline points) covering the chain."""
        pts = self.s.points[chain]
        if curve_index is None:
            if is_straight(pts, self.s.size):
                return [(chain, "line", None)]
            return [(chain, "spline", pts[1:-1])]
        curve = self.s.boundary.curves[curve_index]
        base = curve.base if isinstance(curve, Reversed) else curve
        if isinstance(base, Line):
            return [(chain, "line", None)]
        ts = self.s.chain_params(chain, curve_index)
        if isinstance(base, Arc):
            sweep = np.abs(np.diff(ts)) * abs(base.sweep)
            if sweep.max() < _MAX_SWEEP:
                out, start, acc = [], 0, 0.0
                for k, step in enumerate(sweep):
                    if acc + step >= _MAX_SWEEP:
                        out.append((chain[start:k + 1], "circle", base.centre))
                        start, acc = k, 0.0
                    acc += step
                out.append((chain[start:], "circle", base.centre))
                return out
        fine = np.concatenate([np.linspace(a, b, 4, endpoint=False) for a, b in zip(ts[:-1], ts[1:])] + [ts[-1:]])
        return [(chain, "spline", curve.evaluate(fine[1:-1]))]


def write_geo(structure, path) -> None:
    """Write a :class:`~.structure.BlockStructure` as a gmsh ``.geo`` script
    (see the module docstring). Raises
    :class:`~medial_cad.errors.WriteError` for a path that cannot be written."""
    script = _Script(structure)
    surfaces = []
    for z, zone in enumerate(structure.zones):
        loop = []
        for side in Side:
            ids = [int(n) for n in side_nodes(zone.nodes, side)]
            runs = structure.runs(z, side)
            ccw = side in (Side.JMIN, Side.IMAX)
            for run in (runs if ccw else runs[::-1]):
                chain = ids[run.start:run.stop + 1]
                curve = run.curve if isinstance(run, Patch) else None
                loop += script.curve(chain if ccw else chain[::-1], curve)
        corners = [script.point(int(zone.nodes[i, j])) for i, j in ((0, 0), (-1, 0), (-1, -1), (0, -1))]
        surfaces.append((zone.name, loop, corners))
    lines = script.lines
    # all loops first: OpenCASCADE numbers the wires it makes for surfaces too
    for s, (_, loop, _) in enumerate(surfaces, start=1):
        lines.append(f"Curve Loop({s}) = {{{', '.join(map(str, loop))}}};")
    for s, (_, _, corners) in enumerate(surfaces, start=1):
        lines.append(f"Plane Surface({s}) = {{{s}}};")
        lines.append(f"Transfinite Surface{{{s}}} = {{{', '.join(map(str, corners))}}};")
        lines.append(f"Recombine Surface{{{s}}};")
    if script.helpers:
        lines.append(f"Delete {{ Point{{{', '.join(map(str, script.helpers))}}}; }}")
    for name, tags in script.physical.items():
        lines.append(f'Physical Curve("{name}") = {{{", ".join(map(str, tags))}}};')
    for s, (name, _, _) in enumerate(surfaces, start=1):
        lines.append(f'Physical Surface("{name}") = {{{s}}};')
    with atomic_path(path, "gmsh script") as tmp:
        with open(tmp, "w", encoding="ascii") as fh:
            fh.write("// gmsh script written by medial_cad: one transfinite surface per structured block\n")
            fh.write("\n".join(lines) + "\n")
