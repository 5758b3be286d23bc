"""Fig. 8: flux balance at medial vertices — regular polygons and a disc.

Run:  python examples/07_polygons.py [OUT_DIR]

Where medial edges meet, the region round the medial vertex is balanced as
a whole (Fig. 8, the vertex highlighted). Its residual is the type of the
singularity there, higher-order ones included, from the same formula:
an equilateral triangle's centre is a k = −1 (valence 3) node, a square's
none, a regular pentagon's k = +1 (valence 5), a regular hexagon's k = +2
(valence 6, Fig. 8 bottom right), and a disc's centre k = −4 (no quads
can meet there: an O-grid, whose four valence-3 nodes carry it).

The faces are drawn in build123d. Writes ``OUT_DIR/<face>.png`` and
``.svg`` and prints the singularities and the valences the mesh realises.
"""

import sys

import build123d as bd

from medial_cad.viz.figures import figure_cases


def faces() -> dict:
    out = {}
    for sides in (3, 4, 5, 6):
        out[f"regular_{sides}_gon"] = bd.RegularPolygon(50, sides).face()
    with bd.BuildSketch() as disc:
        bd.Circle(30)
    out["disc"] = disc.sketch.face()
    return out


def main(out_dir="polygons") -> dict:
    found = {}
    for name, case in figure_cases(faces(), out_dir, "Fig. 8: {name}"):
        found[name] = case
        result, quality = case["partition"], case["quality"]
        print(f"{name:15s} k = {result.singularities.types.tolist()}, blocks "
              f"{sorted(b.sides for b in result.blocks)}-sided, interior valences {quality.valence_histogram}")
    return found


if __name__ == "__main__":
    main(*sys.argv[1:2])
