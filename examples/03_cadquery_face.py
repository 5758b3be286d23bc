"""Partition a cadquery face of your own (copy this script).

Run:  python examples/03_cadquery_face.py [OUT_DIR]

A gasket: a 120 x 60 plate with a 50 x 16 slot, modelled in cadquery. Any
planar ``cq.Face`` works; medial_cad hands the blocks back as ``cq.Face``.
"""

import pathlib
import sys

import cadquery as cq

import medial_cad
from medial_cad.viz.figures import plot_stages


def gasket() -> cq.Face:
    plate = (cq.Workplane("XY").rect(120, 60).extrude(3)
             .faces(">Z").workplane().slot2D(50, 16).cutThruAll())
    return plate.faces(">Z").val()                       # the top face


def main(out_dir="cadquery_face"):
    out = pathlib.Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    face = gasket()

    result = medial_cad.partition(face)                  # medial axis, singularities
    print(f"k = {result.singularities.types.tolist()} (index theorem: sum {result.expected_index_sum})")

    blocks = result.faces                                # cq.Face per block, on the face's plane
    cq.exporters.export(cq.Compound.makeCompound(blocks), str(out / "gasket_blocks.step"))
    print(f"{len(blocks)} blocks, sides {[b.sides for b in result.blocks]}")

    mesh = result.mesh(size=4.0)                         # quad mesh, element size 4
    quality = medial_cad.quality(mesh, result.boundary)
    print(f"{quality.quads} quads, min scaled Jacobian {quality.min_scaled_jacobian:.3f}")

    plot_stages(result, mesh, [out / "gasket.png", out / "gasket.svg"], title="gasket")
    return result


if __name__ == "__main__":
    main(*sys.argv[1:2])
