"""Fig. 9: finite and curvature contacts — semicircular ends and an ellipse.

Run:  python examples/08_semicircular_end.py [OUT_DIR]

A semicircular end's inscribed circle touches the arc over its whole
length: a medial vertex with a range of medial angles up to θ_m = π. The
paper equates it with the limit of an elliptical end and puts a
k = −floor(max θ_m / (π/2)) = −2 singularity on the vertex (eq. 7). A
stadium (a 100 x 30 rectangle with semicircular ends, build123d's
``SlotCenterToCenter``) gets one at each end; each becomes two valence-3
nodes of a half O-grid. An ellipse, the smooth case, has curvature
contacts (θ_m = 0 at a single touching point) at its ends and four k = −1
singularities instead.

Writes ``OUT_DIR/<face>.png`` and ``.svg`` and prints the numbers.
"""

import sys

import build123d as bd

from medial_cad.viz.figures import figure_cases


def faces() -> dict:
    with bd.BuildSketch() as stadium:
        bd.SlotCenterToCenter(100, 30)
    with bd.BuildSketch() as ellipse:
        bd.Ellipse(50, 20)
    return {"stadium": stadium.sketch.face(), "ellipse": ellipse.sketch.face()}


def main(out_dir="semicircular_end") -> dict:
    found = {}
    for name, case in figure_cases(faces(), out_dir, "Fig. 9: {name}"):
        found[name] = case
        result, quality = case["partition"], case["quality"]
        kinds = sorted(v.kind.name.lower() for v in result.medial_axis.vertices)
        print(f"{name:8s} medial vertices {kinds}, k = {result.singularities.types.tolist()}, "
              f"interior valences {quality.valence_histogram}, min scaled Jacobian {quality.min_scaled_jacobian:.3f}")
    return found


if __name__ == "__main__":
    main(*sys.argv[1:2])
