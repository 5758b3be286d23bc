"""Partition a build123d face of your own (copy this script).

Run:  python examples/02_build123d_face.py [OUT_DIR]

A bracket plate with two holes, drawn on a tilted plane: medial_cad works in
the face's own plane and hands everything back in model coordinates. Replace
``bracket()`` with your face (any planar build123d ``Face``).
"""

import pathlib
import sys

import build123d as bd

import medial_cad
from medial_cad.viz.figures import plot_stages


def bracket():
    plane = bd.Plane.XY.rotated((20, -10, 35)).offset(12)
    with bd.BuildSketch(plane) as sketch:
        bd.Rectangle(160, 80)
        with bd.Locations((-40, 0), (40, 0)):
            bd.Circle(15, mode=bd.Mode.SUBTRACT)
    return sketch.sketch.face()


def main(out_dir="build123d_face"):
    out = pathlib.Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    face = bracket()

    # medial axis and singularities (k = valence - 4), in the face's plane
    result = medial_cad.partition(face)
    sing = result.singularities
    frame = result.boundary.frame          # local (x, y) <-> model (x, y, z)
    for k, xyz in zip(sing.types, frame.to_3d(sing.positions)):
        print(f"k = {k:+d} at ({xyz[0]:8.3f}, {xyz[1]:8.3f}, {xyz[2]:8.3f})")
    print(f"sum {sing.index_sum}, index theorem {sing.expected_index_sum}")

    # the blocks as build123d faces on the tilted plane, and as a STEP file
    blocks = result.faces
    bd.export_step(bd.Compound(blocks), str(out / "bracket_blocks.step"))
    print(f"{len(blocks)} blocks, sides {[b.sides for b in result.blocks]}")

    # a quad mesh at element size 5 (model units) and its quality
    mesh = result.mesh(size=5.0)
    quality = medial_cad.quality(mesh, result.boundary)
    print(f"{quality.quads} quads, {len(quality.irregular)} irregular vertices, "
          f"min scaled Jacobian {quality.min_scaled_jacobian:.3f}")

    # the picture: medial axis, singularities, blocks, mesh
    plot_stages(result, mesh, [out / "bracket.png", out / "bracket.svg"], title="bracket")
    return result


if __name__ == "__main__":
    main(*sys.argv[1:2])
