"""Our block-structured quad meshes against gmsh's quad meshers on the paper's faces.

Run by hand:  python benchmarks/gmsh_compare.py [--faces rectangle disc ...] [--json out.json]

For every face of ``shapes.paper_set()``, at the target size h = 1/40 of the
face's bounding-box diagonal (our default):

* ``medial_cad``  boundary → medial axis → singularities → decomposition →
  mesh (``medial_cad.mesh``), timed from the exact curves to the quads;
* ``gmsh QS``     gmsh's quasi-structured quad mesher (``Mesh.Algorithm =
  11``) at twice the target size (it needs that for comparable element
  counts: it halves its first triangulation's size);
* ``gmsh FDQ``    Frontal-Delaunay for quads (``Mesh.Algorithm = 8``) with
  Blossom recombination (``Mesh.RecombineAll = 1``) at h.

The faces reach gmsh through its OpenCASCADE kernel: lines as lines, whole
circles as circles, every other curve as an interpolating spline through
points of the exact curve (closed curves in two halves). gmsh's time is geometry construction plus
``mesh.generate(2)``, best of ``--repeat`` runs, as ours is (wall time, or
process time with ``--cpu``); the methods take turns, one run each per
round, so that on a machine whose speed drifts all bests come from the
same stretch of time. Each of our runs meshes a new copy of the
face (new curve objects, made before the clock starts): nothing an earlier
run remembered carries over, as for a face read afresh from CAD. Ours runs
with the optional numba kernels loaded before timing (``--numpy``: without
them). Every mesh is measured by
``medial_cad.quality`` on the same exact face.
"""

from __future__ import annotations

import argparse
import functools
import json
import math
import os
import time

import numpy as np


CLOCK = time.perf_counter  # --cpu: time.process_time (less disturbed by other jobs)


def _best(fn, repeat, prepare=None):
    """(best time, last result) of ``repeat`` calls; with ``prepare``, each
    call is ``fn(prepare())`` and only ``fn`` is timed."""
    best, out = float("inf"), None
    for _ in range(repeat):
        arg = prepare() if prepare is not None else None
        t = CLOCK()
        out = fn() if prepare is None else fn(arg)
        best = min(best, CLOCK() - t)
    return best, out


def fresh_curve(c):
    """A new curve object equal to ``c`` (its own fields, through its
    constructor): nothing a previous run remembered on the curve, or keyed
    by it, carries over, as for a face read afresh from CAD."""
    import dataclasses

    from medial_cad.core.geometry import Reversed

    if isinstance(c, Reversed):
        return Reversed(fresh_curve(c.base))
    return dataclasses.replace(c)


def fresh_shape(shape):
    """``shape`` with every curve made anew (:func:`fresh_curve`)."""
    import dataclasses

    return dataclasses.replace(shape, outer=tuple(fresh_curve(c) for c in shape.outer),
                               holes=tuple(tuple(fresh_curve(c) for c in hole) for hole in shape.holes))


class _Mesh:
    def __init__(self, points, quads, triangles=0):
        self.points, self.quads, self.triangles = points, quads, triangles


def gmsh_mesh(shape, size, algorithm, recombine):
    """Mesh a ``shapes.Shape`` with gmsh; returns a _Mesh (points, quads) and the triangle count."""
    import gmsh

    from medial_cad.core.geometry import Arc, Line

    gmsh.initialize(["-nopopup"])
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.model.add(shape.name)
        occ = gmsh.model.occ
        points = {}

        def point(xy):
            key = (round(float(xy[0]), 9), round(float(xy[1]), 9))
            if key not in points:
                points[key] = occ.addPoint(key[0], key[1], 0.0)
            return points[key]

        loops = []
        for loop in (shape.outer,) + tuple(shape.holes):
            tags = []
            for crv in loop:
                if isinstance(crv, Line):
                    tags.append(occ.addLine(point(crv.p0), point(crv.p1)))
                    continue
                if isinstance(crv, Arc) and abs(abs(crv.sweep) - 2 * math.pi) < 1e-12:
                    # a whole circle: gmsh's own (the curve loop orients it; a
                    # clockwise zAxis makes the quasi-structured mesher fold quads)
                    tags.append(occ.addCircle(float(crv.centre[0]), float(crv.centre[1]), 0.0, crv.radius))
                    continue
                k = max(24, int(math.ceil(crv.length / (size / 4))))
                closed = np.linalg.norm(crv.start - crv.end) < 1e-9 * max(crv.length, 1.0)
                spans = [(crv.t0, 0.5 * (crv.t0 + crv.t1)), (0.5 * (crv.t0 + crv.t1), crv.t1)] if closed \
                    else [(crv.t0, crv.t1)]
                for a, b in spans:
                    xy = crv.evaluate(np.linspace(a, b, k))
                    inner = [occ.addPoint(float(x), float(y), 0.0) for x, y in xy[1:-1]]
                    tags.append(occ.addSpline([point(xy[0])] + inner + [point(xy[-1])]))
            loops.append(occ.addCurveLoop(tags))
        occ.addPlaneSurface(loops)
        occ.synchronize()
        gmsh.option.setNumber("Mesh.MeshSizeMin", 0.0)
        gmsh.option.setNumber("Mesh.MeshSizeMax", size)
        gmsh.option.setNumber("Mesh.MeshSizeFromPoints", 0)
        gmsh.option.setNumber("Mesh.Algorithm", algorithm)
        gmsh.option.setNumber("Mesh.RecombineAll", 1 if recombine else 0)
        gmsh.option.setNumber("Mesh.RecombinationAlgorithm", 1)  # Blossom
        gmsh.model.mesh.generate(2)
        tags, coords, _ = gmsh.model.mesh.getNodes()
        index = np.full(int(tags.max()) + 1, -1, dtype=np.int64)
        index[tags.astype(np.int64)] = np.arange(len(tags))
        xy = coords.reshape(-1, 3)[:, :2]
        types, _, nodes = gmsh.model.mesh.getElements(2)
        quads = np.zeros((0, 4), dtype=np.int64)
        triangles = 0
        for etype, enodes in zip(types, nodes):
            if etype == 3:
                quads = index[enodes.astype(np.int64)].reshape(-1, 4)
            elif etype == 2:
                triangles += len(enodes) // 3
        # gmsh's orientation follows the surface normal; make every quad CCW in the plane
        p = xy[quads]
        area = np.sum(p[..., 0] * np.roll(p[..., 1], -1, axis=1) - np.roll(p[..., 0], -1, axis=1) * p[..., 1], axis=1)
        quads[area < 0] = quads[area < 0][:, ::-1]
        used = np.unique(quads)
        remap = np.full(len(xy), -1, dtype=np.int64)
        remap[used] = np.arange(len(used))
        return _Mesh(xy[used], remap[quads], triangles)
    finally:
        gmsh.finalize()


def ours(shape, size):
    import medial_cad

    return medial_cad.mesh(shape, size=size)


def run(names=None, repeat=3) -> list:
    import medial_cad
    from medial_cad.core import shapes

    rows = []
    for shape in shapes.paper_set():
        if names and shape.name not in names:
            continue
        boundary = shape.boundary()
        h = boundary.diagonal / 40.0
        # the methods take turns, one run each per round: on a machine whose
        # speed drifts (a shared host), every method's best comes from the
        # same stretch of time
        jobs = {"medial_cad": (lambda s: ours(s, h), functools.partial(fresh_shape, shape)),
                "mesh stage": (lambda d: medial_cad.mesh(d, size=h),
                               lambda: medial_cad.partition(fresh_shape(shape)).decompose(strict=False)),
                "gmsh QS": (functools.partial(gmsh_mesh, shape, 2 * h, 11, False), None),
                "gmsh FDQ": (functools.partial(gmsh_mesh, shape, h, 8, True), None)}
        best = {name: (math.inf, None) for name in jobs}
        failed = None
        for _ in range(repeat):
            for name, (fn, prepare) in jobs.items():
                if failed is not None and name in ("medial_cad", "mesh stage"):
                    continue
                try:
                    t, out = _best(fn, 1, prepare)
                except medial_cad.MedialCadError as exc:
                    failed = str(exc)
                    continue
                if t < best[name][0]:
                    best[name] = (t, out)
        entries = {"medial_cad": (best["medial_cad"][0], best["medial_cad"][1], 0) if failed is None
                   else (math.nan, None, failed)}
        mesh_stage = best["mesh stage"][0] if failed is None else math.nan
        for method in ("gmsh QS", "gmsh FDQ"):
            t, m = best[method]
            entries[method] = (t, m, m.triangles)
        for method, (t, mesh, extra) in entries.items():
            row = {"face": shape.name, "method": method, "size": h, "time_s": t,
                   "mesh_stage_s": mesh_stage if method == "medial_cad" else math.nan}
            if mesh is None:
                row["error"] = extra
            else:
                q = medial_cad.quality(mesh, boundary)
                row.update(q.summary())
                row["triangles"] = extra
            rows.append(row)
    return rows


def table(rows) -> str:
    out = ["| face | method | quads | irregular | min SJ | mean SJ | inverted | time (s) |",
           "|---|---|---:|---:|---:|---:|---:|---:|"]
    # time: exact curves to quads; for medial_cad the mesh stage alone follows in brackets
    for r in rows:
        if "error" in r:
            out.append(f"| {r['face']} | {r['method']} | – | – | – | – | – | {r['error'][:40]} |")
            continue
        tri = f" (+{r['triangles']} tri)" if r.get("triangles") else ""
        out.append(f"| {r['face']} | {r['method']} | {r['quads']}{tri} | {r['irregular']} | "
                   f"{r['min_scaled_jacobian']:.3f} | {r['mean_scaled_jacobian']:.3f} | {r['inverted']} | "
                   f"{r['time_s']:.3f}{_stage(r)} |")
    return "\n".join(out)


def _stage(row) -> str:
    stage = row.get("mesh_stage_s", math.nan)
    return "" if not np.isfinite(stage) else f" ({stage:.3f})"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--faces", nargs="*", help="face names (default: the whole paper set)")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--json", help="also write the rows as JSON here")
    parser.add_argument("--cpu", action="store_true", help="time by process CPU time, not wall time")
    parser.add_argument("--numpy", action="store_true",
                        help="without the optional numba kernels (default: loaded before timing, as in a "
                             "long-running process such as a CAD session; medial_cad.core.jit)")
    args = parser.parse_args(argv)
    global CLOCK
    if args.cpu:
        CLOCK = time.process_time
    from medial_cad.core import jit

    jit.enabled(not args.numpy)
    rows = run(args.faces, args.repeat)
    print(table(rows))
    if args.json:
        tmp = f"{args.json}.tmp{os.getpid()}"
        with open(tmp, "w") as fh:
            json.dump(rows, fh, indent=1, default=float)
        os.replace(tmp, args.json)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
