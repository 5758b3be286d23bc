"""The ``--report`` JSON: what the pipeline found on each partitioned face.

Schema (one entry per face in ``faces``; positions ``xy`` are in the face's
local frame, ``xyz`` in the model; lengths in model units, angles in degrees)::

    {"input": str, "output": str,
     "faces": [{"index": int,                 # face number, from 1
                "area": float, "euler_characteristic": int,
                "frame": {"origin": [x, y, z], "x_axis": [...], "y_axis": [...]},
                "corners": [{"xy": [x, y], "xyz": [x, y, z], "angle_deg": float, "n_c": int}],
                "singularities": [{"xy": [x, y], "xyz": [x, y, z], "k": int}],
                "index_sum": int, "expected_index_sum": int, "index_theorem_holds": bool,
                "blocks": [{"name": str, "sides": int, "area": float, "faces": int}],
                "valid": bool, "problems": [str],
                "mesh": null | {              # when a mesh was made (--mesh)
                    "size": float, "quads": int, "points": int, "irregular": int,
                    "valence_histogram": {valence: count}, "corner_mismatches": int,
                    "min_scaled_jacobian": float, "mean_scaled_jacobian": float, "poor_share": float,
                    "max_angle_deviation": float, "area_coverage": float, "inverted": int,
                    "open_edges": int, "overused_edges": int, "conforming": bool},
                "four_sided": null | {        # with --four-sided: what a mapped mesher needs
                    "size": float,            # the target size the interval counts are for
                    "faces": [{"name": str, "block": int, "sub_block": int,   # both from 1
                               "corners_xy": [[x, y]] * 4, "corners_xyz": [[x, y, z]] * 4}],
                    "curves": [{"from": [x, y, z], "to": [x, y, z], "mid": [x, y, z],
                                "intervals": int}]},
                "timings_ms": {"boundary": float, "medial_axis": float, "singularities": float,
                               "decomposition": float, "mesh": float | null, "writeback": float}}],
     "problems": [str]}

``four_sided.faces`` lists every four-sided face with its four logical
corners, counter-clockwise (a face can have more vertices: a neighbour's
spoke or split ending mid-side, a circle's seam vertex); ``curves`` every
edge of those faces (end points and midpoint, to find it in a mesher) with
the interval count the medial_cad mesh gives it at ``size``: opposite sides
of every face add up to the same count, so a transfinite / mapped mesher
takes them as they are.
"""

from __future__ import annotations

import json
import math

import numpy as np

from .files import atomic_path

__all__ = ["face_report", "mesh_summary", "four_sided_report", "write_report"]

STAGES = ("boundary", "medial_axis", "singularities", "decomposition", "mesh", "writeback")


def _xy(points) -> list:
    return [[float(v) for v in p] for p in np.asarray(points, float).reshape(-1, 2)]


def _xyz(frame, points) -> list:
    pts = np.asarray(points, float).reshape(-1, 2)
    return [[float(v) for v in p] for p in frame.to_3d(pts)] if len(pts) else []


def mesh_summary(mesh, boundary) -> dict:
    """The ``mesh`` entry: :func:`medial_cad.quality` of ``mesh`` on ``boundary``."""
    from .meshing.mesh_quality import quality

    q = quality(mesh, boundary)
    return {"size": float(mesh.size), **q.summary(), "conforming": bool(q.conforming)}


def four_sided_report(index: int, result, sub_blocks, layout, size: float) -> dict:
    """The ``four_sided`` entry of face ``index``: ``sub_blocks`` its
    (block, part, corners) per output face (``ShapePartition.sub_blocks``),
    ``layout`` the template layout the faces follow, ``size`` the target
    size for the interval counts (the mesh's interval assignment)."""
    from .meshing.intervals import assign_intervals
    from .meshing.quad_mesh import DEFAULT_SAGITTA
    from .meshing.sides import edge_nodes
    from .meshing.sizing import Sizing
    from .meshing.templates import TemplateKind

    b = result.boundary
    frame = b.frame
    graph = layout.graph
    counts = assign_intervals(b, graph, layout.templates, float(size), None, Sizing(float(size), DEFAULT_SAGITTA))
    faces = []
    for blk, part, corners in sub_blocks:
        if part < 0:
            continue
        faces.append({"name": f"face{index}_block{blk + 1}" + (f"_{part + 1}" if layout.templates[blk].kind
                                                               is TemplateKind.MIDPOINT else ""),
                      "block": int(blk) + 1, "sub_block": int(part) + 1,
                      "corners_xy": _xy(corners), "corners_xyz": _xyz(frame, corners)})
    curves = []
    for e, n in zip(graph.edges, counts.edges):
        xy, _, _ = edge_nodes(b, e, 2)
        a, m, z = _xyz(frame, xy)
        curves.append({"from": a, "to": z, "mid": m, "intervals": int(n)})
    subdivided = {blk for blk, part, _ in sub_blocks if part >= 0}
    for tpl in layout.templates:
        if tpl.kind is not TemplateKind.MIDPOINT or tpl.block not in subdivided:
            continue
        for end, s in zip(tpl.spoke_ends, counts.spokes[tpl.block]):
            a, m, z = _xyz(frame, [end, 0.5 * (end + tpl.centre), tpl.centre])
            curves.append({"from": a, "to": z, "mid": m, "intervals": int(s)})
    return {"size": float(size), "faces": faces, "curves": curves}


def face_report(index: int, result, block_faces=None, mesh_quality=None, four_sided=None,
                timings: bool = True) -> dict:
    """The report entry of one face: ``result`` a :class:`~medial_cad.Partition`
    (its decomposition is computed if it was not), ``block_faces`` the block
    of every output face (to count faces per block), ``mesh_quality`` the
    :func:`mesh_summary`, ``four_sided`` the :func:`four_sided_report`;
    ``timings=False`` leaves the stage times out (null), so that the same
    input always gives the same report."""
    b = result.boundary
    sing = result.singularities
    decomposition = result.decomposition
    frame = b.frame
    corners = b.corners
    owners = list(block_faces) if block_faces is not None else list(range(len(decomposition.blocks)))
    timings = {k: (float(result.timings_ms[k]) if timings and k in result.timings_ms else None) for k in STAGES}
    return {
        "index": int(index),
        "area": float(b.area),
        "euler_characteristic": int(b.euler_characteristic),
        "frame": {"origin": [float(v) for v in frame.origin], "x_axis": [float(v) for v in frame.x_axis],
                  "y_axis": [float(v) for v in frame.y_axis]},
        "corners": [{"xy": p, "xyz": q, "angle_deg": math.degrees(float(a)), "n_c": int(n)}
                    for p, q, a, n in zip(_xy(corners.position), _xyz(frame, corners.position),
                                          corners.angle, corners.n_c)],
        "singularities": [{"xy": p, "xyz": q, "k": int(k)}
                          for p, q, k in zip(_xy(sing.positions), _xyz(frame, sing.positions), sing.types)],
        "index_sum": int(sing.index_sum),
        "expected_index_sum": int(sing.expected_index_sum),
        "index_theorem_holds": bool(sing.index_sum == sing.expected_index_sum),
        "blocks": [{"name": f"face{index}_block{j + 1}", "sides": int(blk.sides), "area": float(blk.area),
                    "faces": owners.count(j)} for j, blk in enumerate(decomposition.blocks)],
        "valid": bool(decomposition.valid),
        "problems": list(decomposition.problems),
        "mesh": mesh_quality,
        "four_sided": four_sided,
        "timings_ms": timings,
    }


def write_report(report: dict, path) -> None:
    """Write the report as JSON, atomically."""
    with atomic_path(path, "report") as tmp, open(tmp, "w", encoding="utf-8") as fh:
        json.dump(report, fh, indent=2)
        fh.write("\n")
