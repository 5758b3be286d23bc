"""Figs. 2, 10 and 11: the multi-element aerofoil in a box.

Run:  python examples/06_aerofoil.py [OUT_DIR]

A NACA 2412 main element (150 mm chord) and a NACA 0012 flap deflected 20°
under its trailing edge with a 3.5 mm slot, inside a 525 x 300 box
(``medial_cad.core.shapes.two_element_aerofoil``, exact cubic splines,
handed to build123d as a ``Face``). TopMaker wraps the mesh round the sharp
trailing edges (Fig. 2 top); here each trailing edge is an n_c = 4 corner
split once along its bisector, and the medial-angle flux balance puts four
k = +1 singularities where Fig. 10 has them: two in the box's wake corners
and two at the slot. Four five-sided blocks follow (compare Fig. 11's
cross-field decomposition).

Writes ``OUT_DIR/two_element_aerofoil.png`` / ``.svg`` (the whole face) and
``two_element_aerofoil_slot.png`` / ``.svg`` (zoomed onto the elements),
and prints the numbers, folded quads included.
"""

import pathlib
import sys

import build123d as bd

from medial_cad.cad.build import as_occ_face
from medial_cad.core import shapes
from medial_cad.viz.figures import figure_cases, plot_stages

ELEMENTS = (-15.0, 185.0, -45.0, 35.0)  # x0, x1, y0, y1: the window round both elements


def faces() -> dict:
    return {"two_element_aerofoil": bd.Face(as_occ_face(shapes.two_element_aerofoil()))}


def main(out_dir="aerofoil") -> dict:
    found = {}
    title = "Figs. 2, 10, 11: two-element aerofoil"
    for name, case in figure_cases(faces(), out_dir, title):
        found[name] = case
        result, mesh, quality = case["partition"], case["mesh"], case["quality"]
        out = pathlib.Path(out_dir)
        plot_stages(result, mesh, [out / f"{name}_slot.png", out / f"{name}_slot.svg"], title=title + " (elements)",
                    window=ELEMENTS)
        corners = result.boundary.corners
        print(f"{name}: trailing edges n_c = {corners.n_c[corners.n_c == 4].tolist()}, "
              f"k = {result.singularities.types.tolist()}, blocks {sorted(b.sides for b in result.blocks)}-sided")
        print(f"  {quality.quads} quads, {len(quality.irregular)} irregular, min / mean scaled Jacobian "
              f"{quality.min_scaled_jacobian:.3f} / {quality.mean_scaled_jacobian:.3f}, {quality.inverted} folded")
    return found


if __name__ == "__main__":
    main(*sys.argv[1:2])
