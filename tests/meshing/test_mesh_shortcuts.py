"""The meshing stage's shortcuts give the numbers of the code they replace,
bit for bit: the Laplacian's adjacency rows without scipy's sparse matrix,
the median, a line's speeds, the polyline and arc-length node placement,
edge_samples' arc-length tables, the node lists' conversions and np.interp's
compiled routine called directly."""

import warnings

import numpy as np
import pytest

from medial_cad.core import shapes
from medial_cad.core.fastnum import linspace, row_norms
from medial_cad.core.geometry import Arc, Line
from medial_cad.meshing import _arrays, node_placement, quad_mesh, relaxation, sides, smoothing

from .conftest import meshed


def _bits(a):
    a = np.asarray(a)
    return a.dtype, a.shape, a.tobytes()


def _quads_sets():
    rng = np.random.default_rng(1)
    out = []
    for _ in range(150):
        n = int(rng.integers(4, 300))
        out.append((n, rng.integers(0, n, size=(int(rng.integers(1, 200)), 4)), rng.random(n) < 0.6))
    for name in ("pinched_rectangle", "plate_with_holes"):
        mesh = meshed(name)[2]
        out.append((len(mesh.points), mesh.quads, mesh.node_curve < 0))
    return out


def test_free_rows_are_the_sparse_adjacency_rows():
    for n, quads, free in _quads_sets():
        rows = np.nonzero(free)[0]
        adj = smoothing._adjacency(n, quads)
        degree = np.maximum(np.asarray(adj.sum(axis=1)).ravel(), 1)[:, None][rows]
        sub = adj[rows]
        indptr, indices, deg = relaxation._free_rows(n, quads, rows)
        assert _bits(indptr) == _bits(sub.indptr.astype(np.int64))
        assert _bits(indices) == _bits(sub.indices.astype(np.int64))
        assert _bits(deg) == _bits(degree[:, 0].astype(float))


def test_median_is_numpys():
    rng = np.random.default_rng(2)
    for _ in range(3000):
        n = int(rng.integers(1, 60))
        if rng.random() < 0.3:
            x = rng.choice([0.0, 1.0, 2.5, 1e-300, 3.0], n)
        else:
            x = rng.random(n) * 10 ** rng.uniform(-300, 300)
        got = _arrays.median(x)
        if rng.random() < 0.05:
            x[rng.integers(0, n)] = np.nan
            got = _arrays.median(x)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                want = float(np.median(x))
        else:
            want = float(np.median(x))
        assert type(got) is float and _bits(got) == _bits(want)


def _curves():
    rng = np.random.default_rng(4)
    out = [Line(rng.normal(size=2) * 10 ** rng.uniform(-3, 3), rng.normal(size=2) * 10) for _ in range(20)]
    out += [Arc(rng.normal(size=2), rng.uniform(0.01, 50), rng.uniform(-7, 7), s) for s in rng.uniform(-6.28, 6.28, 8)]
    for shape in shapes.paper_set():
        out += list(shape.boundary().curves)
    return out


def _reference_arc_length(crv, t0, t1, n):
    # edge_nodes' arc-length path as it was
    fraction = linspace(0.0, 1.0, n + 1)
    grid = linspace(t0, t1, 129)
    cum = np.concatenate([[0.0], np.cumsum(crv.length_between(grid[:-1], grid[1:]))])
    goal = fraction * cum[-1]
    t = np.interp(goal, cum, grid)
    for _ in range(3):
        inner = t[1:-1]
        s = crv.length_between(np.full(len(inner), t0), inner)
        speed = row_norms(crv.derivative(inner))
        t[1:-1] = np.clip(inner - (s - goal[1:-1]) / np.maximum(speed, 1e-300), t0, t1)
    t[0], t[-1] = t0, t1
    return t, grid, cum


def test_speeds_and_arc_length_params_are_the_reference():
    rng = np.random.default_rng(6)
    for crv in _curves():
        lo, hi = float(getattr(crv, "t0", 0.0)), float(getattr(crv, "t1", 1.0))
        t = rng.uniform(lo, hi, 50)
        assert _bits(node_placement._speeds(crv, t)) == _bits(row_norms(crv.derivative(t)))
        assert _bits(node_placement._speeds(crv, t[:0])) == _bits(row_norms(crv.derivative(t[:0])))
        for n in (1, 2, 7, 64):
            a, b = (float(v) for v in np.sort(rng.uniform(lo, hi, 2)))
            got = node_placement._arc_length_params(crv, a, b, linspace(0.0, 1.0, n + 1))
            want = _reference_arc_length(crv, a, b, n)
            assert all(_bits(x) == _bits(y) for x, y in zip(got, want))


def test_polyline_nodes_are_the_reference():
    rng = np.random.default_rng(9)
    for _ in range(300):
        pts = rng.normal(size=(int(rng.integers(2, 12)), 2)) * 10 ** rng.uniform(-5, 5)
        if rng.random() < 0.1:
            pts[1] = pts[0]  # a zero-length segment
        n = int(rng.integers(1, 70))
        fraction = linspace(0.0, 1.0, n + 1)
        seg = row_norms(np.diff(pts, axis=0))
        cum = np.concatenate([[0.0], np.cumsum(seg)])
        s = fraction * cum[-1]
        want = np.column_stack([np.interp(s, cum, pts[:, 0]), np.interp(s, cum, pts[:, 1])])
        want[0], want[-1] = pts[0], pts[-1]
        assert _bits(node_placement._polyline_nodes(pts, fraction)) == _bits(want)


@pytest.mark.parametrize("name", ["two_element_aerofoil", "plate_with_holes", "pinched_rectangle"])
def test_edge_samples_tables_are_the_recomputed_ones(name):
    dec = meshed(name)[1]
    boundary = dec.singularities.medial_axis.boundary
    graph = sides.edge_graph(dec)
    arcs = {}
    got = sides.edge_samples(boundary, graph.edges, 64, arcs)
    for k, e in enumerate(graph.edges):
        assert _bits(got[k]) == _bits(sides.edge_nodes(boundary, e, 64)[0])
        if e.on_boundary:
            crv = boundary.curves[e.curve]
            grid = linspace(e.t0, e.t1, 129)
            cum = np.concatenate([[0.0], np.cumsum(crv.length_between(grid[:-1], grid[1:]))])
            assert _bits(arcs[k][0]) == _bits(grid) and _bits(arcs[k][1]) == _bits(cum)
        else:
            cum = np.concatenate([[0.0], np.cumsum(row_norms(np.diff(e.points, axis=0)))])
            assert arcs[k][0] is e.points and _bits(arcs[k][1]) == _bits(cum)
            assert _bits(sides.polyline_arc_length(e.points)) == _bits(cum)


def test_template_fields_are_the_ones_place_spoke_ends_copies():
    # place_spoke_ends builds the placed template field by field, not by
    # dataclasses.replace: a new field must be added there too
    import dataclasses

    from medial_cad.meshing.templates import Template

    assert [f.name for f in dataclasses.fields(Template)] == ["block", "kind", "m", "centre", "singularities",
                                                               "spoke_ends"]


def test_node_list_conversions():
    rng = np.random.default_rng(3)
    ints = rng.integers(-5, 50, 30)
    floats = np.concatenate([rng.normal(size=30), [np.nan, -0.0, np.inf]])
    assert quad_mesh._ints(ints) == [int(c) for c in ints]
    assert all(type(c) is int for c in quad_mesh._ints(ints))
    assert quad_mesh._ints([1, np.int64(2)]) == [1, 2]
    got, want = quad_mesh._floats(floats), [float(t) for t in floats]
    assert all(type(t) is float for t in got) and _bits(got) == _bits(want)
    assert quad_mesh._floats(np.arange(3)) == [0.0, 1.0, 2.0]


@pytest.mark.parametrize("name", ["pinched_rectangle", "plate_with_holes"])
def test_relax_and_polish_kernels_are_numpys(name):
    # the Laplacian's adjacency rows (kernel path) and the polish kernels
    # (numba's numpy error model) against the numpy code
    pytest.importorskip("numba")
    from medial_cad.core import jit

    def run(flag, fn, *args):
        jit.enabled(flag, min_size=0)
        try:
            return fn(*args)
        finally:
            jit.enabled(True, min_size=jit.MIN_SIZE)

    mesh = meshed(name, smoothing=0)[2]
    points, quads, movable = mesh.points, mesh.quads, mesh.node_curve < 0
    relaxed = run(True, relaxation.relax, points, quads, movable, 40, 60)
    assert _bits(relaxed) == _bits(run(False, relaxation.relax, points, quads, movable, 40, 60))
    polished = run(True, smoothing.polish, relaxed, quads, movable)
    assert _bits(polished) == _bits(run(False, smoothing.polish, relaxed, quads, movable))


def test_stable_order_is_the_stable_argsort():
    rng = np.random.default_rng(12)
    for _ in range(300):
        nodes = rng.integers(0, int(rng.integers(1, 400)), int(rng.integers(0, 2000)))
        for x in (nodes, nodes.astype(np.int32), nodes.astype(np.uint16)):
            assert _bits(_arrays.stable_order(x)) == _bits(np.argsort(x, kind="stable"))
    assert _bits(_arrays.stable_order(np.array([3, -1, 3]))) == _bits(np.argsort([3, -1, 3], kind="stable"))


def test_polish_directions_are_the_per_call_ones():
    angles = np.linspace(0.0, 2 * np.pi, 8, endpoint=False)
    want = np.vstack([[0.0, 0.0], np.column_stack([np.cos(angles), np.sin(angles)])])
    assert _bits(smoothing._directions()) == _bits(want)


def test_row_gathers_and_column_extremes_are_numpys():
    rng = np.random.default_rng(13)
    for _ in range(200):
        pts = rng.normal(size=(int(rng.integers(1, 300)), 2)) * 10 ** rng.uniform(-200, 200)
        if rng.random() < 0.2:
            pts[rng.integers(0, len(pts)), rng.integers(0, 2)] = rng.choice([np.nan, np.inf, -np.inf, -0.0])
        index = rng.integers(-len(pts), len(pts), size=(int(rng.integers(0, 50)), int(rng.integers(1, 4))))
        assert _bits(_arrays.rows(pts, index)) == _bits(pts[index])
        assert _bits(_arrays.rows(pts, index[:, 0])) == _bits(pts[index[:, 0]])
        assert _bits(_arrays.column_extremes(pts, np.minimum.reduce)) == _bits(pts.min(axis=0))
        assert _bits(_arrays.column_extremes(pts, np.maximum.reduce)) == _bits(pts.max(axis=0))
    quads = np.array([[0, 1, 2, 3], [4, 5, 6, 7]])
    assert _bits(quads[:, smoothing._NEXT]) == _bits(np.roll(quads, -1, axis=1))
    assert _bits(quads[:, smoothing._PREV]) == _bits(np.roll(quads, 1, axis=1))


def _reference_incidence(n, quads):
    # smoothing._incidence as it was
    q = np.asarray(quads)
    nodes = q.ravel()
    order = np.argsort(nodes, kind="stable")
    counts = np.bincount(nodes, minlength=n)
    width = int(counts.max()) if len(counts) else 0
    start = np.concatenate([[0], np.cumsum(counts)[:-1]])
    slot = np.arange(len(nodes)) - np.repeat(start, counts)
    qi, j = np.divmod(order, 4)
    rows = nodes[order]
    nbr = np.zeros((n, width, 3), dtype=np.int64)
    nbr[rows, slot, 0] = q[qi, (j - 1) % 4]
    nbr[rows, slot, 1] = q[qi, (j + 2) % 4]
    nbr[rows, slot, 2] = q[qi, (j + 1) % 4]
    mask = np.zeros((n, width), dtype=bool)
    mask[rows, slot] = True
    nbr[~mask] = np.arange(n)[:, None].repeat(width, axis=1)[~mask, None]
    return nbr, mask


def test_incidence_is_the_reference():
    for n, quads, _ in _quads_sets():
        got, want = smoothing._incidence(n, quads), _reference_incidence(n, quads)
        assert _bits(got[0]) == _bits(want[0]) and _bits(got[1]) == _bits(want[1])


def test_mean_position_is_numpys_mean():
    from medial_cad.meshing.templates import _mean_position

    rng = np.random.default_rng(14)
    pos = rng.normal(size=(30, 2)) * 10 ** rng.uniform(-300, 300, (30, 1))
    pos[:4] = [[-0.0, 1.0], [0.0, -0.0], [np.nan, -np.inf], [5e-324, -5e-324]]
    for _ in range(300):
        rows = tuple(int(r) for r in rng.choice(30, int(rng.integers(1, 4)), replace=False))
        assert _bits(_mean_position(pos, rows)) == _bits(np.mean(pos[list(rows)], axis=0))
    for r in range(30):
        assert _bits(_mean_position(pos, (r,))) == _bits(np.mean(pos[[r]], axis=0))


def test_grid_quads_are_the_stacked_ones():
    rng = np.random.default_rng(15)
    grids = [rng.integers(0, 10 ** 6, (int(rng.integers(2, 9)), int(rng.integers(2, 9)))) for _ in range(20)]
    want = np.concatenate([np.stack([g[:-1, :-1], g[1:, :-1], g[1:, 1:], g[:-1, 1:]], axis=-1).reshape(-1, 4)
                           for g in grids])
    assert _bits(quad_mesh._grid_quads(grids)) == _bits(want)
    mesh = meshed("pinched_rectangle")[2]
    assert _bits(quad_mesh._grid_quads([b.nodes for b in mesh.sub_blocks])) == _bits(mesh.quads)


def test_colour_runs_are_the_colour_groups_end_to_end():
    for n, quads, free in _quads_sets():
        nbr, mask = smoothing._incidence(n, quads)
        nodes = np.nonzero(free & mask.any(axis=1))[0]
        groups = smoothing._colours(nbr, mask, nodes)
        order, starts = smoothing._colour_runs(nbr, mask, nodes)
        if not len(nodes):
            continue
        assert _bits(order) == _bits(np.concatenate(groups))
        assert _bits(starts) == _bits(np.concatenate([[0], np.cumsum([len(g) for g in groups])]).astype(np.int64))


def test_any_below_is_numpys_any():
    rng = np.random.default_rng(16)
    for _ in range(200):
        corners = rng.uniform(-1, 1, (int(rng.integers(0, 300)), 4))
        if len(corners) and rng.random() < 0.3:
            corners[rng.integers(0, len(corners)), rng.integers(0, 4)] = np.nan
        level = float(rng.uniform(-1, 1))
        assert _bits(_arrays.any_below(corners, level)) == _bits((corners < level).any(axis=1))


def test_interp_is_numpys():
    """_arrays.interp (np.interp's compiled routine, called directly) gives
    np.interp's numbers and types: array and scalar queries, queries out of
    range, on a knot, nan and infinite, repeated knots, column views."""
    from medial_cad.meshing._arrays import interp

    rng = np.random.default_rng(13)
    for trial in range(300):
        k = int(rng.integers(1, 12))
        xp = np.sort(rng.normal(size=k) * 10.0 ** rng.integers(-3, 4))
        if trial % 4 == 0 and k > 2:
            xp[1] = xp[2]  # a repeated knot
        table = rng.normal(size=(k, 2))
        fp = table[:, trial % 2]  # a column view, as the polyline nodes pass
        x = np.concatenate([rng.uniform(xp[0] - 1, xp[-1] + 1, size=int(rng.integers(0, 20))), xp,
                            [np.nan, np.inf, -np.inf]])
        for query in (x, float(x[0]), x[:1], np.float64(x[-4])):
            got, want = interp(query, xp, fp), np.interp(query, xp, fp)
            assert type(got) is type(want)
            assert np.asarray(got).tobytes() == np.asarray(want).tobytes()


def test_polylines_nodes_are_one_call_each():
    """node_placement._polylines_nodes (the segment lengths of many
    polylines in one call) gives each polyline's own nodes and table."""
    rng = np.random.default_rng(19)
    polylines, fractions = [], []
    for _ in range(60):
        pts = rng.normal(size=(int(rng.integers(2, 9)), 2)) * 10 ** rng.uniform(-5, 5)
        if rng.random() < 0.1:
            pts[1] = pts[0]
        polylines.append(pts[:, ::-1][:, ::-1] if rng.random() < 0.2 else pts)  # some strided views
        fractions.append(linspace(0.0, 1.0, int(rng.integers(2, 40))))
    got = node_placement._polylines_nodes(polylines, fractions)
    assert node_placement._polylines_nodes([], []) == []
    for (xy, cum), pts, fraction in zip(got, polylines, fractions):
        assert _bits(cum) == _bits(node_placement.polyline_arc_length(pts))
        assert _bits(xy) == _bits(node_placement._polyline_nodes(pts, fraction))


@pytest.mark.parametrize("name", ["two_element_aerofoil", "plate_with_holes", "pinched_rectangle", "annulus"])
def test_edges_nodes_are_edge_nodes(name):
    from medial_cad.meshing.intervals import assign_intervals
    from medial_cad.meshing.sizing import Sizing
    from medial_cad.meshing.templates import template_layout

    dec = meshed(name)[1]
    boundary = dec.singularities.medial_axis.boundary
    layout = template_layout(dec)
    size = quad_mesh.DEFAULT_RELATIVE_SIZE * boundary.diagonal
    sizing = Sizing(float(size), quad_mesh.DEFAULT_SAGITTA)
    counts = assign_intervals(boundary, layout.graph, layout.templates, float(size), None, sizing).edges
    for scale in (1, 2):
        got = node_placement.edges_nodes(boundary, layout.graph.edges, counts * scale, sizing)
        for e, n, placed in zip(layout.graph.edges, counts * scale, got, strict=True):
            want = node_placement.edge_nodes(boundary, e, int(n), sizing)
            assert [_bits(a) for a in placed] == [_bits(a) for a in want]
