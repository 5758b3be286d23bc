"""The mesh's edge nodes added in one go (quad_mesh._edge_node_ids): the
ids, positions, curves and parameters of one add per vertex and one
add_many per edge's inner nodes, bit for bit."""

import numpy as np
import pytest

from medial_cad.meshing import quad_mesh
from medial_cad.meshing.intervals import assign_intervals
from medial_cad.meshing.node_placement import edges_nodes
from medial_cad.meshing.sizing import Sizing
from medial_cad.meshing.templates import template_layout

from .conftest import FACES, decomposed


def _reference_edge_node_ids(nodes, vertex_node, graph, placed) -> list:
    """quad_mesh._edge_node_ids one call per node and edge (the code it replaced)."""
    def vnode(v):
        if v not in vertex_node:
            vertex_node[v] = nodes.add(graph.vertices[v])
        return vertex_node[v]

    edge_ids = []
    for e, (xy, curve, param) in zip(graph.edges, placed):
        ids = np.empty(len(xy), dtype=np.int64)
        ids[0] = vnode(e.start)
        ids[1:-1] = nodes.add_many(xy[1:-1], curve[1:-1], param[1:-1])
        ids[-1] = vnode(e.end)
        if e.on_boundary:
            for k, at in ((0, ids[0]), (-1, ids[-1])):
                nodes.curve[at], nodes.param[at] = int(curve[k]), float(param[k])
                nodes.buf[at] = xy[k]
        edge_ids.append(ids)
    return edge_ids


@pytest.mark.parametrize("name", sorted(FACES))
def test_edge_node_ids_are_the_reference(name):
    result, dec = decomposed(name)
    if not dec.valid:
        pytest.skip(f"{name}: decomposition not valid")
    boundary = result.boundary
    layout = template_layout(dec)
    size = quad_mesh.DEFAULT_RELATIVE_SIZE * boundary.diagonal
    sizing = Sizing(float(size), quad_mesh.DEFAULT_SAGITTA)
    counts = assign_intervals(boundary, layout.graph, layout.templates, float(size), None, sizing).edges
    for scale in (1, 3):  # and more nodes per edge
        placed = edges_nodes(boundary, layout.graph.edges, counts * scale, sizing)
        got, want = [], []
        for fn, out in ((quad_mesh._edge_node_ids, got), (_reference_edge_node_ids, want)):
            nodes, vertex_node = quad_mesh._Nodes(capacity=8), {}
            out.append(fn(nodes, vertex_node, layout.graph, placed))
            out.append((nodes, vertex_node))
        (ids, (n1, v1)), (ref, (n2, v2)) = got, want
        assert v1 == v2 and n1.n == n2.n
        assert len(ids) == len(ref)
        for a, b in zip(ids, ref):
            assert a.dtype == b.dtype and a.tobytes() == b.tobytes()
        assert n1.points.tobytes() == n2.points.tobytes()
        assert n1.curve == n2.curve and all(type(c) is int for c in n1.curve)
        assert np.array(n1.param).tobytes() == np.array(n2.param).tobytes()
        assert all(type(t) is float for t in n1.param)
