"""Fig. 4: three faces with one medial axis topology, three decompositions.

Run:  python examples/04_rectangles.py [OUT_DIR]

A plain 300 x 100 rectangle and the same rectangle with both long sides
dipped smoothly inward, to a largest side tilt of 30° ("squeezed") and 60°
("pinched"). Their medial axes have the same graph: a straight spine with
two flares at each end. Only the medial angle θ_m along the spine differs,
and that is what places singularities: the dipped faces get a −1/+1 pair
on each side of the waist, the plain one none (Fig. 10's results).

The dips are exact tangent arcs (``medial_cad.core.shapes.dipped_rectangle``)
handed to build123d as a ``Face``; the plain rectangle is drawn in build123d.
For every face this writes ``OUT_DIR/<face>.png`` and ``.svg``: medial axis
with analysis positions, singularities with crosses, blocks with template
lines dotted, and the quad mesh; then prints the numbers.
"""

import sys

import build123d as bd

from medial_cad.cad.build import as_occ_face
from medial_cad.core import shapes
from medial_cad.viz.figures import figure_cases


def faces() -> dict:
    """The three faces of Fig. 4 (top row), as build123d faces."""
    with bd.BuildSketch() as plain:
        bd.Rectangle(300, 100, align=bd.Align.MIN)
    return {
        "rectangle": plain.sketch.face(),
        "squeezed_rectangle": bd.Face(as_occ_face(shapes.dipped_rectangle(30.0))),
        "pinched_rectangle": bd.Face(as_occ_face(shapes.dipped_rectangle(60.0))),
    }


def main(out_dir="rectangles") -> dict:
    found = {}
    for name, case in figure_cases(faces(), out_dir, "Fig. 4: {name}"):
        found[name] = case
        result, quality = case["partition"], case["quality"]
        print(f"{name:20s} k = {sorted(result.singularities.types.tolist())}, "
              f"blocks {sorted(b.sides for b in result.blocks)}-sided, {quality.quads} quads, "
              f"{len(quality.irregular)} irregular, min scaled Jacobian {quality.min_scaled_jacobian:.3f}")
    return found


if __name__ == "__main__":
    main(*sys.argv[1:2])
