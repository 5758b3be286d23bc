"""The paper's test faces: medial axis, flow types, singularities and crosses.

Run:  python examples/01_paper_faces.py [OUT_DIR]

For every face of the paper's set (rectangle, squeezed and pinched
rectangles, indents, two-element aerofoil, hexagon, triangle, stadium, disc,
annulus, plate with holes, ellipse, L-shape) this writes
``OUT_DIR/<face>_medial_axis.png`` and ``OUT_DIR/<face>_singularities.png``
(blue k < 0, red k > 0) and prints the singularity types with the index
theorem's sum.
"""

import os
import sys

import medial_cad
from medial_cad.core import shapes
from medial_cad.viz import plot_medial_axis, plot_singularities


def main(out_dir="paper_faces"):
    os.makedirs(out_dir, exist_ok=True)
    found = {}
    for shape in shapes.paper_set():
        result = medial_cad.partition(shape)
        sing = result.singularities
        plot_medial_axis(result.medial_axis, os.path.join(out_dir, f"{shape.name}_medial_axis.png"),
                         title=f"{shape.name}: medial axis")
        plot_singularities(sing, os.path.join(out_dir, f"{shape.name}_singularities.png"),
                           title=f"{shape.name}: Σk = {sing.index_sum} (index theorem {sing.expected_index_sum})")
        found[shape.name] = sorted(sing.types.tolist())
        print(f"{shape.name:22s} k = {found[shape.name]}  (theorem: {sing.expected_index_sum})")
    return found


if __name__ == "__main__":
    main(*sys.argv[1:2])
