"""A plate with two holes, from a STEP file to a partitioned STEP file.

Run:  python examples/10_plate_step.py [OUT_DIR]

1. build123d models a 200 x 100 x 10 plate with two 40 mm holes and writes
   it as ``OUT_DIR/plate.step`` (any CAD system's STEP file works the same);
2. ``medial_cad.cad.step.read_step`` reads it back and
   ``partition_shape`` partitions its top face in place: the solid stays
   one solid, the top face becomes one face per block;
3. ``write_step`` writes ``OUT_DIR/plate_partitioned.step`` with the block
   faces named ``face<i>_block<j>`` (FreeCAD, gmsh or a mapped mesher can
   pick them by name);
4. the top face's figure (medial axis, singularities, blocks, mesh) goes
   to ``OUT_DIR/plate_with_holes.png`` and ``.svg``.

Each hole makes four k = +1 singularities (Σ k = 4 corners − 4χ = 8), each
isolated in its own five-sided block.
"""

import pathlib
import sys

import build123d as bd

import medial_cad
from medial_cad.cad.step import partition_shape, read_step, shape_faces, write_step
from medial_cad.viz.figures import plot_stages


def plate():
    """The solid: a 200 x 100 x 10 box less two through holes of radius 20."""
    solid = bd.Box(200, 100, 10)
    for x in (-50, 50):
        solid -= bd.Pos(x, 0, 0) * bd.Cylinder(20, 10)
    return solid


def top_face_number(shape) -> int:
    """The face (numbered from 1, as ``partition_shape`` counts) on top: planar, normal +z."""
    for number, face in enumerate(shape_faces(shape), 1):
        f = bd.Face(face)
        if f.geom_type == bd.GeomType.PLANE and f.normal_at().Z > 0.99 and f.center().Z > 4.9:
            return number
    raise ValueError("the plate has no top face")


def main(out_dir="plate_step") -> dict:
    out = pathlib.Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    bd.export_step(plate(), str(out / "plate.step"))

    shape = read_step(out / "plate.step")
    top = top_face_number(shape)
    partitioned = partition_shape(shape, faces=[top])
    write_step(partitioned.shape, out / "plate_partitioned.step", partitioned.names)

    result = partitioned.partitions[top]
    mesh = result.mesh()
    quality = medial_cad.quality(mesh, result.boundary)
    plot_stages(result, mesh, [out / "plate_with_holes.png", out / "plate_with_holes.svg"],
                title="plate with holes (top face of plate.step)")
    again, names = read_step(out / "plate_partitioned.step", with_names=True)
    block_names = sorted(n for n in names if n.startswith(f"face{top}_block"))
    print(f"top face {top}: k = {result.singularities.types.tolist()}, "
          f"{len(result.blocks)} blocks {sorted(b.sides for b in result.blocks)}-sided")
    print(f"plate_partitioned.step: {len(names)} faces, named blocks {block_names}")
    print(f"mesh: {quality.quads} quads, {len(quality.irregular)} irregular, "
          f"min scaled Jacobian {quality.min_scaled_jacobian:.3f}")
    area = sum(bd.Face(f).area for _, f in partitioned.block_faces[top])
    return {"plate_with_holes": {"partition": result, "mesh": mesh, "quality": quality, "top_face": top,
                                 "block_names": block_names, "block_area": area,
                                 "face_area": bd.Face(shape_faces(shape)[top - 1]).area,
                                 "solids": len(bd.Shape.cast(again).solids())}}


if __name__ == "__main__":
    main(*sys.argv[1:2])
