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
                "mesh": null,                 # the mesh's quality figures, when one was made
                "timings_ms": {"boundary": float, "medial_axis": float, "singularities": float,
                               "decomposition": float, "mesh": float | null, "writeback": float}}],
     "problems": [str]}
"""

from __future__ import annotations

import json
import math
import os

import numpy as np

from .errors import WriteError

__all__ = ["face_report", "write_report"]

STAGES = ("boundary", "medial_axis", "singularities", "decomposition", "mesh", "writeback")


def _xy(points) -> list:
    return [[float(v) for v in p] for p in np.asarray(points, float).reshape(-1, 2)]


def _xyz(frame, points) -> list:
    pts = np.asarray(points, float).reshape(-1, 2)
    return [[float(v) for v in p] for p in frame.to_3d(pts)] if len(pts) else []


def face_report(index: int, result, block_faces=None, mesh_quality=None) -> dict:
    """The report entry of one face: ``result`` a :class:`~medial_cad.Partition`
    (its decomposition is computed if it was not), ``block_faces`` the block
    of every output face (to count faces per block)."""
    b = result.boundary
    sing = result.singularities
    decomposition = result.decomposition
    frame = b.frame
    corners = b.corners
    owners = list(block_faces) if block_faces is not None else list(range(len(decomposition.blocks)))
    timings = {k: (float(result.timings_ms[k]) if k in result.timings_ms else None) for k in STAGES}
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
        "timings_ms": timings,
    }


def write_report(report: dict, path) -> None:
    """Write the report as JSON, atomically."""
    path = os.fspath(path)
    tmp = f"{path}.tmp{os.getpid()}"
    try:
        with open(tmp, "w", encoding="utf-8") as fh:
            json.dump(report, fh, indent=2)
            fh.write("\n")
        os.replace(tmp, path)
    except OSError as exc:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise WriteError(f"cannot write {path}: {exc.strerror or exc}") from exc
