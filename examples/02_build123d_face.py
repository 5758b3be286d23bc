"""Partition a build123d face of your own (copy this script).

Run:  python examples/02_build123d_face.py [OUT_DIR]

A bracket plate with two holes, drawn on a tilted plane: medial_cad works in
the face's own plane and maps results back to model coordinates.
"""

import os
import sys

import build123d as bd

import medial_cad
from medial_cad.viz import plot_singularities


def bracket():
    plane = bd.Plane.XY.rotated((20, -10, 35)).offset(12)
    with bd.BuildSketch(plane) as sketch:
        bd.Rectangle(160, 80)
        with bd.Locations((-40, 0), (40, 0)):
            bd.Circle(15, mode=bd.Mode.SUBTRACT)
    return sketch.sketch.face()


def main(out_dir="build123d_face"):
    os.makedirs(out_dir, exist_ok=True)
    face = bracket()
    result = medial_cad.partition(face)
    sing = result.singularities
    frame = result.boundary.frame
    for k, xyz in zip(sing.types, frame.to_3d(sing.positions)):
        print(f"k = {k:+d} at ({xyz[0]:8.3f}, {xyz[1]:8.3f}, {xyz[2]:8.3f})")
    print(f"sum {sing.index_sum}, index theorem {sing.expected_index_sum}")
    plot_singularities(sing, os.path.join(out_dir, "bracket_singularities.png"))
    return result


if __name__ == "__main__":
    main(*sys.argv[1:2])
