"""The mesh's sub-blocks assembled and interpolated (quad_mesh._sub_blocks,
quad_mesh._interpolate): the node ids, positions, curves and parameters of
the loop they replaced, with the compiled interpolation of all sub-blocks
in one call and without it, bit for bit."""

import numpy as np
import pytest

from medial_cad.core import jit
from medial_cad.core.fastnum import linspace
from medial_cad.meshing import _kernels, quad_mesh
from medial_cad.meshing.intervals import assign_intervals
from medial_cad.meshing.node_placement import edges_nodes
from medial_cad.meshing.sizing import Sizing
from medial_cad.meshing.templates import TemplateKind, template_layout
from medial_cad.meshing.tfi import transfinite

from .conftest import FACES, decomposed


def _reference(graph, templates, assignment, nodes, vertex_node, edge_ids):
    """mesh_decomposition's sub-block loop and interpolation (the code replaced)."""
    def vnode(v):
        if v not in vertex_node:
            vertex_node[v] = nodes.add(graph.vertices[v])
        return vertex_node[v]

    sub_blocks, grids, centre_nodes = [], [], {}
    pending = []
    for sides, tpl in zip(graph.blocks, templates):
        chains = []
        for side in sides.sides:
            ids = [vnode(sides.corners[len(chains)])]
            for e, forward in side:
                run = edge_ids[e] if forward else edge_ids[e][::-1]
                ids.extend(run[1:].tolist())
            chains.append(np.asarray(ids, dtype=np.int64))
        if tpl.kind is TemplateKind.GRID:
            parts = [(0, chains[0], chains[1], chains[2][::-1], chains[3][::-1])]
        else:
            m, s = tpl.m, assignment.spokes[sides.block]
            centre = nodes.add(tpl.centre)
            centre_nodes[centre] = tpl.singularities
            mids = [chains[i][s[(i - 1) % m]] for i in range(m)]
            spokes = []
            for i in range(m):
                a, c = nodes.buf[mids[i]].copy(), np.asarray(tpl.centre, float)
                inner = a + linspace(0, 1, int(s[i]) + 1)[1:-1, None] * (c - a)
                spokes.append(np.concatenate([[mids[i]], nodes.add_many(inner), [centre]]).astype(np.int64))
            parts = []
            for i in range(m):
                prev = (i - 1) % m
                parts.append((i, chains[i][: s[prev] + 1], spokes[i], spokes[prev],
                              chains[prev][s[(i - 2) % m]:][::-1]))
        for part, bottom, right, top, left in parts:
            ids = np.empty((len(bottom), len(left)), dtype=np.int64)
            ids[:, 0], ids[:, -1], ids[0, :], ids[-1, :] = bottom, top, left, right
            inner = nodes.reserve((ids.shape[0] - 2) * (ids.shape[1] - 2))
            ids[1:-1, 1:-1] = inner.reshape(ids.shape[0] - 2, ids.shape[1] - 2)
            pending.append(((bottom, right, top, left), inner))
            sub_blocks.append(quad_mesh.SubBlock(sides.block, part, ids))
            grids.append(ids)
    for (bottom, right, top, left), inner in pending:
        grid_xy = transfinite(nodes.xy(bottom), nodes.xy(right), nodes.xy(top), nodes.xy(left))
        if len(inner):
            nodes.buf[inner[0]:inner[-1] + 1] = grid_xy[1:-1, 1:-1].reshape(-1, 2)
    return sub_blocks, grids, centre_nodes


def _new(graph, templates, assignment, nodes, vertex_node, edge_ids):
    sub_blocks, grids, centre_nodes, pending = quad_mesh._sub_blocks(
        graph, templates, assignment, nodes, vertex_node, [ids.tolist() for ids in edge_ids])
    quad_mesh._interpolate(nodes, pending)
    return sub_blocks, grids, centre_nodes


@pytest.mark.parametrize("compiled", [True, False])
@pytest.mark.parametrize("name", sorted(FACES))
def test_sub_blocks_are_the_reference(name, compiled):
    result, dec = decomposed(name)
    if not dec.valid:
        pytest.skip(f"{name}: decomposition not valid")
    boundary = result.boundary
    layout = template_layout(dec)
    size = quad_mesh.DEFAULT_RELATIVE_SIZE * boundary.diagonal
    sizing = Sizing(float(size), quad_mesh.DEFAULT_SAGITTA)
    assignment = assign_intervals(boundary, layout.graph, layout.templates, float(size), None, sizing)
    placed = edges_nodes(boundary, layout.graph.edges, assignment.edges, sizing)
    jit.enabled(compiled, min_size=0)
    try:
        _kernels.load(10)
        assert compiled or _kernels.transfinite_into is None
        got, want = [], []
        for fn, out in ((_new, got), (_reference, want)):
            nodes, vertex_node = quad_mesh._Nodes(capacity=8), {}
            edge_ids = quad_mesh._edge_node_ids(nodes, vertex_node, layout.graph, placed)
            out.append(fn(layout.graph, layout.templates, assignment, nodes, vertex_node, edge_ids))
            out.append(nodes)
    finally:
        jit.enabled(True, min_size=jit.MIN_SIZE)
    ((blocks1, grids1, centres1), n1), ((blocks2, grids2, centres2), n2) = got, want
    assert n1.n == n2.n and n1.points.tobytes() == n2.points.tobytes()
    assert n1.curve == n2.curve and np.array(n1.param).tobytes() == np.array(n2.param).tobytes()
    assert centres1 == centres2
    assert len(blocks1) == len(blocks2) and len(grids1) == len(grids2)
    for a, b in zip(blocks1, blocks2):
        assert (a.block, a.part) == (b.block, b.part)
        assert a.nodes.dtype == b.nodes.dtype and a.nodes.tobytes() == b.nodes.tobytes()
    for a, b in zip(grids1, grids2):
        assert a.shape == b.shape and a.tobytes() == b.tobytes()


def test_interpolation_kernel_on_random_sides():
    """The one-call interpolation of many sub-blocks (random sides, thin
    ones without an interior, a side collapsed to a point) writes what the
    loop of tfi.transfinite calls writes."""
    jit.enabled(True, min_size=0)
    try:
        _kernels.load(10)
        if _kernels.transfinite_into is None:
            pytest.skip("numba is not in use")
        rng = np.random.default_rng(5)
        nodes = quad_mesh._Nodes(capacity=4)
        pending = []
        for k in range(60):
            ni, nj = (int(v) for v in rng.integers(1, 8, size=2))
            corners = nodes.add_many(rng.normal(size=(4, 2)))
            sides = []
            for count, a, b in ((ni, 0, 1), (nj, 1, 2), (ni, 3, 2), (nj, 0, 3)):
                inner = nodes.add_many(rng.normal(size=(count - 1, 2)))
                sides.append(np.array([corners[a], *inner.tolist(), corners[b]], dtype=np.int64))
            if k == 7:  # the right side one point
                nodes.buf[sides[1]] = nodes.buf[sides[1][0]]
            pending.append((tuple(sides), nodes.reserve((ni - 1) * (nj - 1))))
        for _, inner in pending:
            nodes.buf[inner] = np.nan
        before = nodes.buf[:nodes.n].copy()
        quad_mesh._interpolate(nodes, pending)
        got = nodes.buf[:nodes.n].copy()
        nodes.buf[:nodes.n] = before
        compiled = _kernels.transfinite_into
        _kernels.transfinite_into = None
        try:
            quad_mesh._interpolate(nodes, pending)
        finally:
            _kernels.transfinite_into = compiled
        assert got.tobytes() == nodes.buf[:nodes.n].tobytes()
        assert not np.isnan(got).any()
    finally:
        jit.enabled(True, min_size=jit.MIN_SIZE)
