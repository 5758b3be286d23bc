# Run by tests/freecad/test_headless.py inside freecadcmd: partitions the
# plate with two holes (a face made from a sketch, and the top face of a
# solid) and the two-element aerofoil (a face in a tilted plane) through the
# workbench's make_partition, and reports what it measured as JSON. The test
# makes the assertions; this script only measures.
import json
import math
import os
import tempfile
import time
import traceback

import FreeCAD as App

OUT = os.path.join(os.environ["MEDIAL_CAD_TEST_OUT"], "headless.json")
report = {}


def measure(feature, originals, decompositions):
    """What the test checks of one partition feature."""
    from medial_cad.cad.freecad_part import face_area

    faces = feature.Shape.Faces
    blocks = [blk for d in decompositions for blk in d.blocks]
    block_faces = [(f, b) for f, b in zip(faces, feature.FaceBlocks) if b >= 0]
    return {
        "faces": len(faces),
        "block_faces": len(block_faces),
        "face_blocks": list(feature.FaceBlocks),
        "block_count": feature.BlockCount,
        "core_blocks": len(blocks),
        "faces_valid": all(f.isValid() for f in faces),
        "shape_valid": feature.Shape.isValid(),
        "shape_type": feature.Shape.ShapeType,
        "area": sum(face_area(f) for f, _ in block_faces),
        "original_area": sum(face_area(f) for f in originals),
        "freecad_area": sum(f.Area for f, _ in block_faces),
        "freecad_original_area": sum(f.Area for f in originals),
        "block_area_error": max(abs(sum(face_area(f) for f, fb in block_faces if fb == b) - blk.area) / blk.area
                                for b, blk in enumerate(blocks)),
        "valid": feature.Valid,
        "problems": list(feature.Problems),
        "bound_box": [feature.Shape.BoundBox.XLength, feature.Shape.BoundBox.YLength,
                      feature.Shape.BoundBox.ZLength],
    }


def core_decompositions(faces, size=None):
    """The same faces through the core directly: the block counts to expect."""
    import medial_cad
    from medial_cad.cad.freecad_part import boundary_of

    return [medial_cad.partition(boundary_of(f, spacing=size)).decomposition for f in faces]


def plate_sketch(doc, width=200.0, height=100.0, radius=20.0):
    """The plate with two holes as a constrained sketch and a Part::Face."""
    import Part
    import Sketcher

    V = App.Vector
    sk = doc.addObject("Sketcher::SketchObject", "PlateSketch")
    pts = [V(0, 0, 0), V(width, 0, 0), V(width, height, 0), V(0, height, 0)]
    for a, b in zip(pts, pts[1:] + pts[:1]):
        sk.addGeometry(Part.LineSegment(a, b))
    for i in range(4):
        sk.addConstraint(Sketcher.Constraint("Coincident", i, 2, (i + 1) % 4, 1))
    sk.addConstraint(Sketcher.Constraint("Horizontal", 0))
    sk.addConstraint(Sketcher.Constraint("Horizontal", 2))
    sk.addConstraint(Sketcher.Constraint("Vertical", 1))
    sk.addConstraint(Sketcher.Constraint("Vertical", 3))
    sk.addConstraint(Sketcher.Constraint("Coincident", 0, 1, -1, 1))
    width_c = sk.addConstraint(Sketcher.Constraint("DistanceX", 0, 1, 0, 2, width))
    sk.renameConstraint(width_c, "Width")
    sk.addConstraint(Sketcher.Constraint("DistanceY", 1, 1, 1, 2, height))
    for cx in (width / 4, 3 * width / 4):
        c = sk.addGeometry(Part.Circle(V(cx, height / 2, 0), V(0, 0, 1), radius))
        sk.addConstraint(Sketcher.Constraint("Radius", c, radius))
        sk.addConstraint(Sketcher.Constraint("DistanceX", -1, 1, c, 3, cx))
        sk.addConstraint(Sketcher.Constraint("DistanceY", -1, 1, c, 3, height / 2))
    face = doc.addObject("Part::Face", "Plate")
    face.Sources = [sk]
    doc.recompute()
    return sk, face


def aerofoil_face(doc):
    """The two-element aerofoil from the core's parameters, in a tilted plane."""
    from medial_cad.cad.freecad_part import face_from_loops
    from medial_cad.core import shapes
    from medial_cad.core.frame import Frame

    s = shapes.two_element_aerofoil()
    tilt = math.radians(30)
    frame = Frame((10.0, -5.0, 30.0), (1.0, 0.0, 0.0), (0.0, math.cos(tilt), math.sin(tilt)))
    obj = doc.addObject("Part::Feature", "Aerofoil")
    obj.Shape = face_from_loops(s.outer, s.holes, frame)
    doc.recompute()
    return obj


def step_round_trip(feature, path):
    """Export with FreeCAD's STEP exporter, read back: faces and their area."""
    import Import
    import Part

    from medial_cad.cad.freecad_part import face_area

    Import.export([feature], path)
    shape = Part.read(path)
    return {"faces": len(shape.Faces), "area": sum(face_area(f) for f in shape.Faces),
            "valid": shape.isValid(), "solids": len(shape.Solids)}


def rejected(doc, make_partition, error_type, obj, names):
    """Try a bad input: the message, and whether the document changed."""
    before = ([o.Name for o in doc.Objects], doc.UndoCount)
    try:
        make_partition(doc, obj, names)
        message = None
    except error_type as exc:
        message = str(exc)
    return {"message": message, "unchanged": before == ([o.Name for o in doc.Objects], doc.UndoCount)}


def main():
    import numpy
    import scipy
    import shapely

    import medial_cad
    from medial_cad.cad.freecad_part import boundary_of
    from medialcad_workbench import PartitionError, make_partition

    report["versions"] = {"freecad": ".".join(App.Version()[:3]), "numpy": numpy.__version__,
                          "scipy": scipy.__version__, "shapely": shapely.__version__,
                          "medial_cad_file": medial_cad.__file__}
    doc = App.newDocument("Headless")
    doc.UndoMode = 1  # on in the GUI, off by default in freecadcmd

    # plate with two holes: a face made from a sketch; then resized
    sketch, plate = plate_sketch(doc)
    t = time.perf_counter()
    feature = make_partition(doc, plate, ["Face1"])
    report["plate_seconds"] = time.perf_counter() - t
    report["plate"] = measure(feature, plate.Shape.Faces, core_decompositions(plate.Shape.Faces))
    report["plate_step"] = step_round_trip(feature, os.path.join(tempfile.mkdtemp(), "plate.step"))
    # four-sided: the faces are the quad mesh's structured sub-blocks (Debian's scipy runs the mesher too)
    four = make_partition(doc, plate, ["Face1"], four_sided=True, name="FourSided")
    decomposition = core_decompositions(plate.Shape.Faces)
    report["four_sided"] = measure(four, plate.Shape.Faces, decomposition)
    report["four_sided"]["sub_blocks"] = len(medial_cad.mesh(decomposition[0]).sub_blocks)
    report["four_sided"]["sides"] = sorted({len([v for v in f.Vertexes]) for f in four.Shape.Faces})
    doc.removeObject(four.Name)
    sketch.setDatum("Width", App.Units.Quantity("260 mm"))
    doc.recompute()
    report["resized_state"] = list(feature.State)
    report["resized"] = measure(feature, plate.Shape.Faces, core_decompositions(plate.Shape.Faces))

    # the two-element aerofoil, undo and redo
    aerofoil = aerofoil_face(doc)
    names_before = [o.Name for o in doc.Objects]
    t = time.perf_counter()
    foil = make_partition(doc, aerofoil, [], medial_axis=True, singularities=True)
    report["aerofoil_seconds"] = time.perf_counter() - t
    report["aerofoil"] = measure(foil, aerofoil.Shape.Faces, core_decompositions(aerofoil.Shape.Faces))
    overlays = [doc.getObject(f"{foil.Name}_{k}") for k in ("MedialAxis", "Singularities")]
    report["overlays"] = {"medial_axis_edges": len(overlays[0].Shape.Edges),
                          "singularity_vertices": len(overlays[1].Shape.Vertexes),
                          "types": list(overlays[1].Types),
                          "core_types": [int(k) for k in medial_cad.partition(
                              boundary_of(aerofoil.Shape.Faces[0])).singularities.types]}
    report["aerofoil_step"] = step_round_trip(foil, os.path.join(tempfile.mkdtemp(), "aerofoil.step"))
    report["base_hidden"] = not aerofoil.Visibility
    undo_names = [o.Name for o in doc.Objects]
    doc.undo()
    report["undo"] = {"before": names_before, "after_undo": [o.Name for o in doc.Objects],
                      "base_visible": aerofoil.Visibility}
    doc.redo()
    redone = doc.getObject(foil.Name)
    report["redo"] = {"names": [o.Name for o in doc.Objects] == undo_names,
                      "blocks": redone.BlockCount if redone else None}

    # the top face of a solid (a box with two holes): the solid stays one solid
    box = doc.addObject("Part::Box", "Box")
    box.Length, box.Width, box.Height = 200, 100, 20
    holes = []
    for cx in (50, 150):
        cyl = doc.addObject("Part::Cylinder", f"Hole{cx}")
        cyl.Radius, cyl.Height = 20, 40
        cyl.Placement.Base = App.Vector(cx, 50, -10)
        holes.append(cyl)
    fused = doc.addObject("Part::MultiFuse", "Holes")
    fused.Shapes = holes
    block = doc.addObject("Part::Cut", "Block")
    block.Base, block.Tool = box, fused
    doc.recompute()
    top = next(f"Face{i + 1}" for i, f in enumerate(block.Shape.Faces)
               if abs(f.normalAt(0, 0).z - 1) < 1e-9 and abs(f.CenterOfMass.z - 20) < 1e-9)
    solid = make_partition(doc, block, [top], name="SolidPartition")
    top_face = block.Shape.getElement(top)
    report["solid"] = measure(solid, [top_face], core_decompositions([top_face]))
    report["solid"].update(solids=len(solid.Shape.Solids), volume=solid.Shape.Volume,
                           original_volume=block.Shape.Volume, original_faces=len(block.Shape.Faces))

    # bad input: nothing, an edge, a curved face; the document must not change
    report["errors"] = {
        "nothing": rejected(doc, make_partition, PartitionError, None, []),
        "edge": rejected(doc, make_partition, PartitionError, plate, ["Edge1"]),
        "curved": rejected(doc, make_partition, PartitionError, holes[0], ["Face1"]),
        "curved_object": rejected(doc, make_partition, PartitionError, holes[0], []),
    }

    # saved and reopened: the proxies come back and still recompute
    path = os.path.join(tempfile.mkdtemp(), "partition.FCStd")
    foil_name = foil.Name
    doc.saveAs(path)
    App.closeDocument(doc.Name)
    doc = App.openDocument(path)
    doc.getObject("PlateSketch").setDatum("Width", App.Units.Quantity("230 mm"))
    doc.recompute()
    again = doc.getObject("Partition")
    report["reopened"] = measure(again, doc.getObject("Plate").Shape.Faces,
                                 core_decompositions(doc.getObject("Plate").Shape.Faces))
    report["reopened"]["overlay_types"] = list(doc.getObject(f"{foil_name}_Singularities").Types)
    App.closeDocument(doc.Name)


try:
    main()
except Exception:
    report["error"] = traceback.format_exc()
finally:
    with open(OUT, "w") as fh:
        json.dump(report, fh, indent=1)
