"""Fig. 3: the *indents* face, and the decomposition the paper prefers.

Run:  python examples/05_indents.py [OUT_DIR]

A 200 x 100 rectangle with two facing 40 x 25 rectangular indents at
mid-length. The four concave corners (n_c = 3) pair up across the gap and
share inscribed circles; the T&A method splits straight between them (Fig. 3
centre), which leaves badly shaped blocks. Splitting each concave corner
along its cross arm instead gives the preferred decomposition of Fig. 3
(right): five four-sided blocks and no singularity at all.

Writes ``OUT_DIR/indents.png`` and ``.svg`` and prints the numbers.
"""

import sys

import build123d as bd

from medial_cad.viz.figures import figure_cases


def faces() -> dict:
    """The indents face, drawn in build123d."""
    a, b, depth, height = 80.0, 120.0, 25.0, 100.0
    outline = [(0, 0), (a, 0), (a, depth), (b, depth), (b, 0), (200, 0), (200, height), (b, height),
               (b, height - depth), (a, height - depth), (a, height), (0, height)]
    with bd.BuildSketch() as sketch:
        bd.Polygon(*outline, align=None)
    return {"indents": sketch.sketch.face()}


def main(out_dir="indents") -> dict:
    found = {}
    for name, case in figure_cases(faces(), out_dir, "Fig. 3: indents"):
        found[name] = case
        result, quality = case["partition"], case["quality"]
        corners = result.boundary.corners
        print(f"{name}: n_c at the corners {corners.n_c.tolist()}, k = {result.singularities.types.tolist()}, "
              f"{len(result.blocks)} blocks {sorted(b.sides for b in result.blocks)}-sided, "
              f"{quality.quads} quads, min scaled Jacobian {quality.min_scaled_jacobian:.3f}")
    return found


if __name__ == "__main__":
    main(*sys.argv[1:2])
