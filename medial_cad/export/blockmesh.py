"""OpenFOAM ``blockMeshDict`` for a 2-D case: one cell thick, ``empty``
front and back.

blockMesh blocks are hexahedra whose faces each lie on one patch and match
one neighbouring block face to face, so a zone is cut further wherever a run
of its sides changes (a boundary curve ends, a neighbouring zone's interface
ends); the cuts run straight through the zone's grid and on into its
neighbours until they reach the boundary. Every block keeps the zone's cell
counts: the blocks hold ``n_cells`` cells in all, the quad count.

Vertices: every block corner at z = 0, then the same at z = ``thickness``.
Each hex lists ``(v0 v1 v2 v3 v4 v5 v6 v7)`` with v0 -> v1 along i, v0 -> v3
along j (counter-clockwise, so v0 -> v4 is +z: right-handed) and cells
``(ni nj 1)``. Curved edges, on both faces: ``arc`` (through its mid-point)
on a circular boundary curve, ``spline`` through points of the exact curve
on any other, ``spline`` through the mesh's own nodes on a curved interior
side; straight sides need no entry. Patches: one per original CAD edge
(``edge<n>``, type ``patch``), and ``frontAndBack`` (type ``empty``).
Coordinates are the face's local frame, ``scale 1``.
"""

from __future__ import annotations

import numpy as np

from ..errors import WriteError
from ..core.geometry import Arc, Line, Reversed
from .files import atomic_path
from .structure import Patch, Side, is_straight

__all__ = ["write_blockmesh", "hex_blocks"]


def hex_blocks(structure, max_cells: int | None = None) -> list:
    """The blockMesh blocks: (zone, i0, i1, j0, j1) grid ranges, each face
    on a single run (patch or interface) of its zone's side, none more than
    ``max_cells`` cells along an edge when that is given."""
    cuts = []
    for z, zone in enumerate(structure.zones):
        ni, nj = zone.shape
        ci, cj = {0, ni}, {0, nj}
        for side in Side:
            for run in structure.runs(z, side):
                (ci if side.along_i else cj).update((run.start, run.stop))
        cuts.append((ci, cj))
    while True:
        changed = True
        while changed:  # carry every cut across the interfaces it meets
            changed = False
            for itf in structure.interfaces:
                own = cuts[itf.zone][0 if itf.side.along_i else 1]
                donor = cuts[itf.donor][0 if itf.donor_side.along_i else 1]
                for c in [c for c in own if itf.start < c < itf.stop]:
                    d = itf.donor_position(c)
                    if d not in donor:
                        donor.add(d)
                        changed = True
        added = False
        if max_cells is not None:
            for cut_set in (c for pair in cuts for c in pair):
                ordered = sorted(cut_set)
                for a, b in zip(ordered[:-1], ordered[1:]):
                    pieces = -(-(b - a) // max_cells)
                    if pieces > 1:
                        cut_set.update(a + (b - a) * k // pieces for k in range(1, pieces))
                        added = True
        # blockMesh fills each block by interpolating its edges, without our
        # smoothing: a block whose interpolation would fold is halved
        for z, (ci, cj) in enumerate(cuts):
            nodes = structure.zones[z].nodes
            si, sj = sorted(ci), sorted(cj)
            for j0, j1 in zip(sj[:-1], sj[1:]):
                for i0, i1 in zip(si[:-1], si[1:]):
                    if max(i1 - i0, j1 - j0) > 1 and _folds(structure.points, nodes[i0:i1 + 1, j0:j1 + 1]):
                        if i1 - i0 >= j1 - j0:
                            ci.add((i0 + i1) // 2)
                        else:
                            cj.add((j0 + j1) // 2)
                        added = True
        if not added:
            break
    blocks = []
    for z, (ci, cj) in enumerate(cuts):
        si, sj = sorted(ci), sorted(cj)
        for j0, j1 in zip(sj[:-1], sj[1:]):
            for i0, i1 in zip(si[:-1], si[1:]):
                blocks.append((z, i0, i1, j0, j1))
    return blocks


def _folds(points, grid) -> bool:
    """Whether transfinite interpolation of this block of the mesh from its
    four edges (what blockMesh does) folds a cell."""
    from ..meshing.smoothing import corner_jacobians
    from ..meshing.tfi import transfinite

    xy = points[grid]
    filled = transfinite(xy[:, 0], xy[-1, :], xy[:, -1], xy[0, :])
    ids = np.arange(filled.shape[0] * filled.shape[1]).reshape(filled.shape[:2])
    quads = np.stack([ids[:-1, :-1], ids[1:, :-1], ids[1:, 1:], ids[:-1, 1:]], axis=-1).reshape(-1, 4)
    flat = filled.reshape(-1, 2)
    own = np.sign(np.sum(corner_jacobians(points, np.stack([grid[:-1, :-1], grid[1:, :-1], grid[1:, 1:],
                                                               grid[:-1, 1:]], axis=-1).reshape(-1, 4))))
    return bool(np.any(own * corner_jacobians(flat, quads) <= 0))


def _face_run(structure, zone: int, side: Side, p0: int, p1: int):
    for run in structure.runs(zone, side):
        if run.start <= p0 and p1 <= run.stop:
            return run
    raise WriteError(f"zone {structure.zones[zone].name}: no run covers {side.name} {p0}..{p1}")  # pragma: no cover


def _fmt(p) -> str:
    return "(" + " ".join(f"{v:.12g}" for v in p) + ")"


def _edge(structure, chain, curve_index):
    """(shape, lengths) of a block edge along ``chain`` (mesh nodes in
    walking order) on boundary curve ``curve_index`` (None inside the face).
    ``shape`` is None for a straight edge, else (keyword, inner points);
    ``lengths`` (len(chain) - 1,) are the cells' lengths along the edge."""
    pts = structure.points[chain]
    chords = np.hypot(*np.diff(pts, axis=0).T)
    if curve_index is not None:
        curve = structure.boundary.curves[curve_index]
        base = curve.base if isinstance(curve, Reversed) else curve
        ts = structure.chain_params(chain, curve_index)
        lengths = np.abs(curve.length_between(ts[:-1], ts[1:]))
        if isinstance(base, Line):
            return None, lengths
        if isinstance(base, Arc):
            return ("arc", curve.evaluate(0.5 * (ts[0] + ts[-1]))), lengths
        fine = np.concatenate([np.linspace(a, b, 4, endpoint=False) for a, b in zip(ts[:-1], ts[1:])] + [ts[-1:]])
        return ("spline", curve.evaluate(fine[1:-1])), lengths
    if is_straight(pts, structure.size):
        return None, chords
    return ("polyLine", pts[1:-1]), chords


def _grading(lengths) -> str:
    """blockMesh multi-grading placing every cell boundary of an edge where
    the mesh has its node: one segment per cell, its share of the length."""
    lengths = np.asarray(lengths, float)
    if np.allclose(lengths, lengths.mean(), rtol=1e-6):
        return "1"
    share = lengths / lengths.sum()
    return "(" + " ".join(f"({f:.10g} 1 1)" for f in share) + ")"


def write_blockmesh(structure, path, thickness: float | None = None, max_cells: int | None = None) -> None:
    """Write a :class:`~.structure.BlockStructure` as an OpenFOAM
    ``blockMeshDict`` (a 2-D case, one cell thick from z = 0 to
    ``thickness``, default the mesh size h).

    Raises
    ------
    WriteError
        for a bad thickness, a block structure blockMesh cannot take (two
        different curved edges between one pair of vertices), or a path that
        cannot be written.
    """
    thickness = structure.size if thickness is None else float(thickness)
    if not thickness > 0:
        raise WriteError(f"thickness must be positive, got {thickness!r}")
    if max_cells is not None and not (isinstance(max_cells, (int, np.integer)) and max_cells >= 1):
        raise WriteError(f"max_cells must be a positive integer, got {max_cells!r}")
    blocks = hex_blocks(structure, max_cells)
    vertex = {}
    for z, i0, i1, j0, j1 in blocks:
        nodes = structure.zones[z].nodes
        for i, j in ((i0, j0), (i1, j0), (i1, j1), (i0, j1)):
            vertex.setdefault(int(nodes[i, j]), len(vertex))
    nv = len(vertex)
    hexes, edges, faces = [], {}, {name: [] for name in structure.families}
    empty = []
    for z, i0, i1, j0, j1 in blocks:
        nodes = structure.zones[z].nodes
        ni, nj = structure.zones[z].shape
        v = [vertex[int(nodes[i, j])] for i, j in ((i0, j0), (i1, j0), (i1, j1), (i0, j1))]
        empty += [(v[0], v[3], v[2], v[1]), tuple(x + nv for x in v)]
        grading = {}
        # (side, positions, end vertices, nodes in walking order from v[a], on the zone's side?)
        for side, (p0, p1), (a, b), line, on_side in (
                (Side.JMIN, (i0, i1), (0, 1), nodes[i0:i1 + 1, j0], j0 == 0),
                (Side.IMAX, (j0, j1), (1, 2), nodes[i1, j0:j1 + 1], i1 == ni),
                (Side.JMAX, (i0, i1), (3, 2), nodes[i0:i1 + 1, j1], j1 == nj),
                (Side.IMIN, (j0, j1), (0, 3), nodes[i0, j0:j1 + 1], i0 == 0)):
            run = _face_run(structure, z, side, p0, p1) if on_side else None
            curve = run.curve if isinstance(run, Patch) else None
            chain = [int(n) for n in line]
            key = (v[a], v[b]) if v[a] < v[b] else (v[b], v[a])
            if key not in edges:
                shape, lengths = _edge(structure, chain, curve)
                edges[key] = (chain, v[a], v[b], shape, lengths)
            stored = edges[key]
            if sorted(stored[0]) != sorted(chain):
                raise WriteError(f"blockMesh needs one edge per vertex pair: vertices {key} of zone "
                                 f"{structure.zones[z].name} are joined by two different sides")
            grading[side] = stored[4] if stored[1] == v[a] else stored[4][::-1]
            if curve is not None:
                # outward normal by the right-hand rule
                faces[run.family].append((v[a], v[b], v[b] + nv, v[a] + nv) if side in (Side.JMIN, Side.IMAX)
                                         else (v[b], v[a], v[a] + nv, v[b] + nv))
        # blockMesh's edge order: 0-1 3-2 7-6 4-5, 0-3 1-2 5-6 4-7, then the four along z
        order = [Side.JMIN, Side.JMAX, Side.JMAX, Side.JMIN, Side.IMIN, Side.IMAX, Side.IMAX, Side.IMIN]
        grades = " ".join(_grading(grading[s]) for s in order) + " 1 1 1 1"
        hexes.append(f"    hex ({' '.join(map(str, v + [x + nv for x in v]))}) ({i1 - i0} {j1 - j0} 1) "
                     f"edgeGrading ({grades})")
    points = np.empty((nv, 2))
    for node, k in vertex.items():
        points[k] = structure.points[node]
    out = ["/*--------------------------------*- C++ -*----------------------------------*\\",
           "  blockMeshDict written by medial_cad: one block per structured sub-block",
           "  (cut where boundary curves or neighbouring blocks change), 2-D, one cell thick",
           "\\*---------------------------------------------------------------------------*/",
           "FoamFile", "{", "    version     2.0;", "    format      ascii;", "    class       dictionary;",
           "    object      blockMeshDict;", "}", "", "scale 1;", "", "vertices", "("]
    out += [f"    {_fmt((x, y, 0.0))} // {k}" for k, (x, y) in enumerate(points)]
    out += [f"    {_fmt((x, y, thickness))} // {k + nv}" for k, (x, y) in enumerate(points)]
    out += [");", "", "blocks", "("] + hexes + [");", "", "edges", "("]
    for _, a, b, shape, _ in edges.values():
        if shape is None:
            continue
        kind, inner = shape
        for lift, z in ((0, 0.0), (nv, thickness)):
            xyz = [(x, y, z) for x, y in np.atleast_2d(inner)]
            if kind == "arc":
                out.append(f"    arc {a + lift} {b + lift} {_fmt(xyz[0])}")
            else:
                out.append(f"    {kind} {a + lift} {b + lift} (" + " ".join(_fmt(p) for p in xyz) + ")")
    out += [");", "", "boundary", "("]
    for name, quads in faces.items():
        if not quads:
            continue
        out += [f"    {name}", "    {", "        type patch;", "        faces", "        ("]
        out += [f"            ({' '.join(map(str, q))})" for q in quads]
        out += ["        );", "    }"]
    out += ["    frontAndBack", "    {", "        type empty;", "        faces", "        ("]
    out += [f"            ({' '.join(map(str, q))})" for q in empty]
    out += ["        );", "    }", ");", "", "mergePatchPairs", "(", ");", ""]
    with atomic_path(path, "blockMeshDict") as tmp:
        with open(tmp, "w", encoding="ascii") as fh:
            fh.write("\n".join(out))
