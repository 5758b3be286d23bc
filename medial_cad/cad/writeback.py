"""Write-back (stage 7): a decomposition as OCC edges and partitioned faces.

Every split becomes straight edges (a split is a polyline of medial radii:
one line edge per straight run) mapped to 3-D through the face's frame; the
ends on the face's boundary are projected onto the face's own edges, so they
lie on them to rounding. ``BRepAlgoAPI_Splitter`` then cuts the face (or the
whole solid the face belongs to, see :func:`imprint`) with those edges: every
block face keeps the face's own curves on its boundary, and the faces of a
solid stay sewn to their neighbours. With ``four_sided`` the edges come from
the mesh's template structure instead (:mod:`.subdivide`).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..errors import MedialCadError
from .build import _pnt, as_occ_face
from .occ import _ocp

__all__ = ["WriteBack", "write_back", "block_edges", "imprint", "make_edges", "ordered_by_block",
           "flavour_of", "in_flavour"]


@dataclasses.dataclass(frozen=True, eq=False)
class WriteBack:
    """The decomposition in OCC.

    Attributes
    ----------
    face : TopoDS_Face — the face that was partitioned
    split_edges : tuple of TopoDS_Edge — the splits, in split order (with
        ``four_sided``: one edge per split edge of the mesh's edge graph)
    subdivision_edges : tuple of TopoDS_Edge — the template spokes
        (``four_sided=True`` only)
    faces : tuple of TopoDS_Face — the partitioned faces, ordered by block
    face_blocks : tuple of int — the block each face belongs to (one face
        per block, or one per sub-block with ``four_sided=True``)
    problems : tuple of str — blocks ``four_sided`` could not subdivide
    face_parts : tuple of int — ``four_sided`` only: the sub-block (part of
        the block's template, as ``SubBlock.part``) of each face, -1 for a
        face of a block left whole
    face_corners : tuple — ``four_sided`` only: each face's four logical
        corners ((4, 2) in the face's frame, counter-clockwise, as the
        mesh's sub-block corners) or None
    """

    face: object
    split_edges: tuple
    subdivision_edges: tuple
    faces: tuple
    face_blocks: tuple
    problems: tuple = ()
    face_parts: tuple = ()
    face_corners: tuple = ()


def flavour_of(obj) -> str:
    """``'build123d'``, ``'cadquery'`` or ``'occ'``: which wrapper ``obj`` comes in."""
    top = type(obj).__module__.split(".")[0]
    return top if top in ("build123d", "cadquery") else "occ"


def in_flavour(shape, flavour: str):
    """A TopoDS face or edge wrapped as build123d / cadquery (or left as is)."""
    from OCP.TopAbs import TopAbs_EDGE, TopAbs_FACE
    from OCP.TopoDS import TopoDS

    kind = shape.ShapeType()
    shape = TopoDS.Face_s(shape) if kind == TopAbs_FACE else TopoDS.Edge_s(shape) if kind == TopAbs_EDGE else shape
    if flavour == "build123d":
        import build123d

        return build123d.Face(shape) if kind == TopAbs_FACE else build123d.Edge(shape)
    if flavour == "cadquery":
        import cadquery

        return cadquery.Face(shape) if kind == TopAbs_FACE else cadquery.Edge(shape)
    return shape


def _face_edges(face) -> list:
    from OCP.TopAbs import TopAbs_EDGE
    from OCP.TopExp import TopExp
    from OCP.TopTools import TopTools_IndexedMapOfShape
    from OCP.TopoDS import TopoDS

    edge_map = TopTools_IndexedMapOfShape()
    TopExp.MapShapes_s(face, TopAbs_EDGE, edge_map)
    return [TopoDS.Edge_s(edge_map.FindKey(i)) for i in range(1, edge_map.Extent() + 1)]


def _project(edge, pnt):
    """The nearest point to ``pnt`` on ``edge`` (ends included) and its distance."""
    from OCP.BRepAdaptor import BRepAdaptor_Curve
    from OCP.Extrema import Extrema_ExtPC

    curve = BRepAdaptor_Curve(edge)
    candidates = [curve.Value(curve.FirstParameter()), curve.Value(curve.LastParameter())]
    ext = Extrema_ExtPC(pnt, curve)
    if ext.IsDone():
        candidates += [ext.Point(i).Value() for i in range(1, ext.NbExt() + 1)]
    best = min(candidates, key=pnt.Distance)
    return best, pnt.Distance(best)


class _Snapper:
    """Boundary points (curve, param) of a Boundary as points on the OCC face's edges."""

    def __init__(self, boundary, face):
        from OCP.BRep import BRep_Tool

        self.boundary = boundary
        self.edges = _face_edges(face)
        # relative to the face, or the edges' own tolerance (at 1e-3 scale
        # OCC's 1e-7 is larger: a line taken between its vertices may stray
        # that far from the edge's curve) up to 1e-4 of the face (a reader's
        # repair can swell tolerances over a corrupted edge)
        edge_tol = max((BRep_Tool.Tolerance_s(e) for e in self.edges), default=0.0)
        self.tol = max(1e-6 * boundary.diagonal, min(2 * edge_tol, 1e-4 * boundary.diagonal))

    def point(self, curve: int, param: float):
        b = self.boundary
        pnt = _pnt(b.frame, b.curves[curve].evaluate(param)[0])
        guess = b.curve_ids[curve]
        if isinstance(guess, (int, np.integer)) and 0 <= guess < len(self.edges):
            best, dist = _project(self.edges[guess], pnt)
            if dist <= self.tol:
                return best
        best, dist = min((_project(e, pnt) for e in self.edges), key=lambda bd: bd[1])
        if dist > self.tol:
            raise MedialCadError(f"a split end is {dist:.3g} away from every edge of the face")
        return best


def _straight_runs(points: np.ndarray) -> np.ndarray:
    """Drop inner points where a polyline goes straight on."""
    keep = [0]
    for i in range(1, len(points) - 1):
        a, b = points[i] - points[keep[-1]], points[i + 1] - points[i]
        if abs(a[0] * b[1] - a[1] * b[0]) > 1e-12 * np.hypot(*a) * np.hypot(*b) or a @ b <= 0:
            keep.append(i)
    keep.append(len(points) - 1)
    return points[keep]


def make_edges(boundary, face, polylines):
    """Line edges along polylines in the boundary's frame.

    ``polylines`` holds ``(points, start, end)`` with ``start``/``end`` a
    ``(curve, param)`` on the boundary (the end is then moved onto the face's
    edge) or None. Polylines sharing an end point share its vertex.
    Returns one list of edges per polyline.
    """
    _ocp()
    from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeEdge, BRepBuilderAPI_MakeVertex

    snap = _Snapper(boundary, face)
    key_tol = 1e-9 * boundary.diagonal
    vertices = {}

    def vertex(xy, on_boundary=None):
        key = (round(xy[0] / key_tol), round(xy[1] / key_tol))
        if key not in vertices:
            pnt = snap.point(*on_boundary) if on_boundary is not None else _pnt(boundary.frame, xy)
            vertices[key] = BRepBuilderAPI_MakeVertex(pnt).Vertex()
        return vertices[key]

    out = []
    for points, start, end in polylines:
        pts = _straight_runs(np.asarray(points, float))
        vs = [vertex(pts[0], start)] + [vertex(p) for p in pts[1:-1]] + [vertex(pts[-1], end)]
        out.append([BRepBuilderAPI_MakeEdge(a, b).Edge() for a, b in zip(vs[:-1], vs[1:])])
    return out


def imprint(shape, edges):
    """Cut the faces of ``shape`` (a face, shell, solid or compound) with
    ``edges`` lying on them, by ``BRepAlgoAPI_Splitter``.

    Returns the new shape and a function giving the faces an input face
    became (the face itself when no edge touched it).
    """
    _ocp()
    from OCP.BRepAlgoAPI import BRepAlgoAPI_Splitter
    from OCP.TopTools import TopTools_ListOfShape
    from OCP.TopoDS import TopoDS

    if not edges:
        return shape, lambda f: [f]
    args, tools = TopTools_ListOfShape(), TopTools_ListOfShape()
    args.Append(shape)
    for e in edges:
        tools.Append(e)
    splitter = BRepAlgoAPI_Splitter()
    splitter.SetArguments(args)
    splitter.SetTools(tools)
    splitter.SetNonDestructive(True)
    splitter.Build()
    if not splitter.IsDone() or splitter.Shape().IsNull():
        raise MedialCadError("OCC's splitter failed to cut the face with the split edges")

    def faces_of(face):
        modified = [TopoDS.Face_s(s) for s in splitter.Modified(face)]
        return modified or ([] if splitter.IsDeleted(face) else [face])

    return splitter.Shape(), faces_of


def _inner_point(face) -> np.ndarray:
    """A point well inside a face: the centroid of its largest mesh triangle."""
    from OCP.BRep import BRep_Tool
    from OCP.BRepMesh import BRepMesh_IncrementalMesh
    from OCP.BRepTools import BRepTools
    from OCP.TopLoc import TopLoc_Location

    BRepMesh_IncrementalMesh(face, 1e9, False, 0.5, False)  # coarse: angular deflection rules
    loc = TopLoc_Location()
    tri = BRep_Tool.Triangulation_s(face, loc)
    if tri is None:
        raise MedialCadError("OCC could not triangulate a partitioned face")
    trsf = loc.Transformation()
    nodes = np.array([[p.X(), p.Y(), p.Z()] for p in
                      (tri.Node(i).Transformed(trsf) for i in range(1, tri.NbNodes() + 1))])
    tris = np.array([tri.Triangle(i).Get() for i in range(1, tri.NbTriangles() + 1)]) - 1
    BRepTools.Clean_s(face)
    a, b, c = nodes[tris[:, 0]], nodes[tris[:, 1]], nodes[tris[:, 2]]
    k = int(np.argmax(np.linalg.norm(np.cross(b - a, c - a), axis=1)))
    return (a[k] + b[k] + c[k]) / 3.0


def block_of_faces(faces, decomposition, frame) -> list:
    """For each face, the block it lies in (by a point inside it)."""
    import shapely

    blocks = decomposition.blocks
    out = []
    for f in faces:
        p = shapely.Point(frame.to_2d([_inner_point(f)])[0])
        dist = [blk.polygon.distance(p) for blk in blocks]
        out.append(int(np.argmin(dist)))
    return out


def block_edges(decomposition, occ_face, four_sided: bool = False):
    """The OCC edges of a decomposition of ``occ_face``'s boundary.

    Returns ``(split_edges, subdivision_edges, problems, four)``: lists of
    ``TopoDS_Edge``; with ``four_sided``, the problems of the subdivision
    and its :class:`~medial_cad.cad.subdivide.FourSided` structure (the
    mesh's templates: the splits come as one edge per edge of its graph,
    the subdivision edges are its spokes), else ``[]`` and None. A
    decomposition no template fits gets its plain splits and a problem.
    """
    from ..meshing.errors import MeshingError
    from .subdivide import four_sided_edges

    if four_sided:
        try:
            four = four_sided_edges(decomposition, occ_face)
        except MeshingError as exc:
            problems = [f"no four-sided subdivision: {exc}"]
        else:
            return four.split_edges, four.spoke_edges, four.problems, four
    else:
        problems = []
    boundary = decomposition.singularities.medial_axis.boundary
    per = make_edges(boundary, occ_face, [(sp.points, sp.start, sp.end) for sp in decomposition.splits])
    return [e for es in per for e in es], [], problems, None


def _vertex_points(shape) -> np.ndarray:
    """(k, 3) points of the vertices of an OCC shape."""
    from OCP.BRep import BRep_Tool
    from OCP.TopAbs import TopAbs_VERTEX
    from OCP.TopExp import TopExp
    from OCP.TopTools import TopTools_IndexedMapOfShape
    from OCP.TopoDS import TopoDS

    found = TopTools_IndexedMapOfShape()
    TopExp.MapShapes_s(shape, TopAbs_VERTEX, found)
    pts = [BRep_Tool.Pnt_s(TopoDS.Vertex_s(found.FindKey(i))) for i in range(1, found.Extent() + 1)]
    return np.array([[p.X(), p.Y(), p.Z()] for p in pts]).reshape(-1, 3)


def ordered_by_block(faces, decomposition, frame):
    """``(faces, owners)``: the faces sorted by the block each lies in."""
    owners = block_of_faces(faces, decomposition, frame) if len(faces) > 1 else [0] * len(faces)
    order = sorted(range(len(faces)), key=lambda k: owners[k])
    return [faces[k] for k in order], [owners[k] for k in order]


def write_back(decomposition, face=None, four_sided: bool = False) -> WriteBack:
    """Split edges and partitioned faces of a decomposition.

    Parameters
    ----------
    decomposition : Decomposition — of the face's boundary
    face : the OCC face (any flavour) the boundary was read from; None
        rebuilds a face from the boundary's exact curves
    four_sided : bool — also cut every 3-, 5- and 6-sided block into the
        four-sided sub-blocks of its meshing template
    """
    from .subdivide import identify_pieces

    boundary = decomposition.singularities.medial_axis.boundary
    occ_face = as_occ_face(boundary if face is None else face)
    split_edges, sub_edges, problems, four = block_edges(decomposition, occ_face, four_sided)
    _, faces_of = imprint(occ_face, split_edges + sub_edges)
    faces, owners = ordered_by_block(faces_of(occ_face), decomposition, boundary.frame)
    if four is None:
        parts, corners = (), ()
    else:
        pieces = identify_pieces(faces, owners, four.layout, boundary.frame, boundary.diagonal)
        order = sorted(range(len(faces)), key=lambda k: (owners[k], pieces[k][0]))
        faces, owners, pieces = [faces[k] for k in order], [owners[k] for k in order], [pieces[k] for k in order]
        parts, corners = tuple(p for p, _ in pieces), tuple(c for _, c in pieces)
    return WriteBack(occ_face, tuple(split_edges), tuple(sub_edges), tuple(faces), tuple(owners),
                     tuple(problems), parts, corners)
