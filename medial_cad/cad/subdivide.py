"""Four-sided CAD faces (``four_sided=True``) from the meshing templates.

The CAD subdivision is the mesh's own structure, not a second rule:
:func:`medial_cad.meshing.templates.template_layout` gives the edge graph
(every block side cut at its template's spoke ends) and the templates
(centre C, spoke ends M_i at the point of each side nearest C). The CAD
lines are

* every split edge of that graph, between graph vertices, as one OCC edge
  (a line where it is straight, a degree-1 B-spline through its medial
  radii where it bends), so CAD vertices are graph vertices and a CAD edge
  gets exactly one interval count of the mesh;
* one line per spoke, from C to M_i.

Every face the splitter makes is then one structured sub-block of the mesh
(:meth:`~medial_cad.meshing.templates.Layout.sub_block_corners`): four
logical corners, maybe more vertices (a neighbour's spoke or split ending
mid-side, a circle's seam vertex) lying on its sides at 180°.
"""

from __future__ import annotations

import dataclasses

import numpy as np

__all__ = ["FourSided", "four_sided_edges", "graph_vertex_curves", "identify_pieces"]


@dataclasses.dataclass(frozen=True, eq=False)
class FourSided:
    """The four-sided CAD structure of one face.

    Attributes
    ----------
    layout : Layout — the mesh's template structure
    split_edges : list of TopoDS_Edge — one per split edge of ``layout.graph``
        (``split_graph_edges`` gives their graph edge indices)
    spoke_edges : list of TopoDS_Edge — one per spoke of every subdivided
        midpoint template (``spokes`` gives (block, i))
    problems : list of str — midpoint templates whose spokes leave their block
        (not subdivided)
    """

    layout: object
    split_edges: list
    split_graph_edges: list
    spoke_edges: list
    spokes: list
    problems: list

    @property
    def subdivided(self) -> set:
        """Blocks cut by their spokes."""
        return {b for b, _ in self.spokes}


def graph_vertex_curves(graph) -> dict:
    """Vertex -> (curve, param) for every edge-graph vertex on the boundary."""
    out = {}
    for e in graph.edges:
        if e.on_boundary:
            out.setdefault(e.start, (int(e.curve), float(e.t0)))
            out.setdefault(e.end, (int(e.curve), float(e.t1)))
    return out


def _polyline_edge(points, v0, v1):
    """One OCC edge from vertex ``v0`` to ``v1`` along 3-D ``points``: a line
    for two points, else a degree-1 B-spline (parameter = arc length)."""
    from OCP.BRep import BRep_Tool
    from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeEdge
    from OCP.Geom import Geom_BSplineCurve
    from OCP.gp import gp_Pnt
    from OCP.TColgp import TColgp_Array1OfPnt
    from OCP.TColStd import TColStd_Array1OfInteger, TColStd_Array1OfReal

    if len(points) == 2:
        return BRepBuilderAPI_MakeEdge(v0, v1).Edge()
    pts = np.asarray(points, float).copy()
    for k, v in ((0, v0), (-1, v1)):
        p = BRep_Tool.Pnt_s(v)
        pts[k] = (p.X(), p.Y(), p.Z())
    poles = TColgp_Array1OfPnt(1, len(pts))
    for i, p in enumerate(pts, 1):
        poles.SetValue(i, gp_Pnt(*map(float, p)))
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(pts, axis=0), axis=1))])
    knots = TColStd_Array1OfReal(1, len(pts))
    mults = TColStd_Array1OfInteger(1, len(pts))
    for i, v in enumerate(s, 1):
        knots.SetValue(i, float(v))
        mults.SetValue(i, 2 if i in (1, len(pts)) else 1)
    return BRepBuilderAPI_MakeEdge(Geom_BSplineCurve(poles, knots, mults, 1), v0, v1).Edge()


def _spokes_inside(block, template, diagonal) -> bool:
    """Every spoke C–M_i stays in the block (its last 1 % may cross the
    block polygon's chords of a curved side)."""
    import shapely

    region = block.polygon.buffer(1e-7 * diagonal)
    c = np.asarray(template.centre, float)
    return all(region.contains(shapely.LineString([c, c + 0.99 * (np.asarray(m) - c)]))
               for m in template.spoke_ends)


def four_sided_edges(decomposition, occ_face) -> FourSided:
    """The OCC edges that cut ``occ_face`` into the mesh's sub-blocks.

    Raises :class:`~medial_cad.meshing.errors.MeshingError` when no template
    fits some block (see :func:`~medial_cad.meshing.templates.template_layout`).
    """
    from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeEdge, BRepBuilderAPI_MakeVertex

    from ..meshing.templates import TemplateKind, template_layout
    from .build import _pnt
    from .writeback import _Snapper, _straight_runs

    boundary = decomposition.singularities.medial_axis.boundary
    layout = template_layout(decomposition)
    graph = layout.graph
    on_curve = graph_vertex_curves(graph)
    snap = _Snapper(boundary, occ_face)
    vertices = {}

    def vertex(v):
        if v not in vertices:
            pnt = snap.point(*on_curve[v]) if v in on_curve else _pnt(boundary.frame, graph.vertices[v])
            vertices[v] = BRepBuilderAPI_MakeVertex(pnt).Vertex()
        return vertices[v]

    split_edges, split_ids = [], []
    for k, e in enumerate(graph.edges):
        if e.on_boundary:
            continue
        pts = boundary.frame.to_3d(_straight_runs(np.asarray(e.points, float)))
        split_edges.append(_polyline_edge(pts, vertex(e.start), vertex(e.end)))
        split_ids.append(k)
    spoke_edges, spokes, problems = [], [], []
    for tpl in layout.templates:
        if tpl.kind is not TemplateKind.MIDPOINT:
            continue
        if not _spokes_inside(decomposition.blocks[tpl.block], tpl, boundary.diagonal):
            problems.append(f"block {tpl.block}: a template spoke leaves the block")
            continue
        centre = BRepBuilderAPI_MakeVertex(_pnt(boundary.frame, tpl.centre)).Vertex()
        for i, v in enumerate(layout.spoke_vertices(tpl)):
            spoke_edges.append(BRepBuilderAPI_MakeEdge(centre, vertex(int(v))).Edge())
            spokes.append((tpl.block, i))
    return FourSided(layout, split_edges, split_ids, spoke_edges, spokes, problems)


def identify_pieces(faces, owners, layout, frame, diagonal) -> list:
    """For each face (lying in block ``owners[k]``), ``(part, corners)``: the
    sub-block of :meth:`Layout.sub_block_corners` whose four corners are all
    vertices of the face, and those corners ((4, 2), counter-clockwise) —
    ``(-1, None)`` when none is."""
    from .writeback import _vertex_points

    by_block = {}
    for block, part, corners in layout.sub_block_corners():
        by_block.setdefault(block, []).append((part, corners))
    tol = 1e-6 * diagonal
    out = []
    for face, block in zip(faces, owners):
        pts = frame.to_2d(_vertex_points(face))
        found = [(part, corners) for part, corners in by_block.get(block, [])
                 if np.all(np.min(np.linalg.norm(corners[:, None] - pts[None], axis=2), axis=1) <= tol)]
        out.append(found[0] if len(found) == 1 else (-1, None))
    return out
