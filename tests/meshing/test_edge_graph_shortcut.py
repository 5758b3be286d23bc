"""The batched edge graph (:func:`medial_cad.meshing.sides.edge_graph`: the
points on one line or arc evaluated in one call, the lengths of their edges
in one call, one tree query for every corner and cut) gives the graph of the
per-atom code it replaced (``reference_sides``), bit for bit, with and
without the template spoke ends as cuts."""

import numpy as np
import pytest

import medial_cad
from medial_cad.core.geometry import Arc, Line
from medial_cad.meshing import _arrays, sides
from medial_cad.meshing.templates import choose_templates, place_spoke_ends

from . import reference_sides
from .conftest import FACES, decomposed, meshable


def _same_array(a, b):
    a, b = np.asarray(a), np.asarray(b)
    return a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()


def _same_float(a, b):
    return np.float64(a).tobytes() == np.float64(b).tobytes()


def assert_same_graph(got, want):
    assert _same_array(got.vertices, want.vertices)
    assert _same_array(got.cut_vertices, want.cut_vertices)
    assert len(got.edges) == len(want.edges)
    for e, f in zip(got.edges, want.edges):
        assert (e.start, e.end, e.curve, e.split) == (f.start, f.end, f.curve, f.split)
        assert type(e.t0) is type(f.t0) and type(e.t1) is type(f.t1) and type(e.length) is type(f.length)
        assert _same_float(e.t0, f.t0) and _same_float(e.t1, f.t1) and _same_float(e.length, f.length)
        assert _same_array(e.points, f.points)
    assert len(got.blocks) == len(want.blocks)
    for s, t in zip(got.blocks, want.blocks):
        assert s.block == t.block and s.sides == t.sides and _same_array(s.corners, t.corners)


def _check(dec):
    memo, ref_memo = {}, {}
    graph = sides.edge_graph(dec, memo=memo)
    assert_same_graph(graph, reference_sides.edge_graph(dec, memo=ref_memo))
    boundary = dec.singularities.medial_axis.boundary
    templates, cuts = place_spoke_ends(boundary, graph, choose_templates(dec, graph))
    want_templates, want_cuts = reference_sides.place_spoke_ends(boundary, graph, choose_templates(dec, graph))
    assert all(
        (a.block, a.kind, a.m, a.singularities) == (b.block, b.kind, b.m, b.singularities)
        and _same_array(a.centre, b.centre) and (a.spoke_ends is None) == (b.spoke_ends is None)
        and (a.spoke_ends is None or _same_array(a.spoke_ends, b.spoke_ends))
        for a, b in zip(templates, want_templates, strict=True))
    assert len(cuts) == len(want_cuts)
    for a, b in zip(cuts, want_cuts):
        assert a[:2] == b[:2] and _same_float(a[2], b[2]) and _same_array(a[3], b[3])
    # a fresh memo and the first graph's one give the same second graph
    assert_same_graph(sides.edge_graph(dec, cuts, memo), reference_sides.edge_graph(dec, cuts, ref_memo))
    # and so does the first graph's memo with the spoke ends' points in it
    # (place_spoke_ends(…, memo=…), as template_layout calls it)
    memo = {}
    graph = sides.edge_graph(dec, memo=memo)
    again, cuts_again = place_spoke_ends(boundary, graph, choose_templates(dec, graph), memo=memo)
    assert len(cuts_again) == len(want_cuts)
    for a, b in zip(cuts_again, want_cuts):
        assert a[:2] == b[:2] and _same_float(a[2], b[2]) and _same_array(a[3], b[3])
    assert all(_same_array(a.spoke_ends, b.spoke_ends) for a, b in zip(again, want_templates)
               if b.spoke_ends is not None)
    assert_same_graph(sides.edge_graph(dec, cuts_again, memo), reference_sides.edge_graph(dec, cuts))
    assert_same_graph(sides.edge_graph(dec, cuts), reference_sides.edge_graph(dec, cuts))
    return len(cuts)


@pytest.mark.parametrize("name", sorted(FACES))
def test_edge_graph_is_the_reference_on_paper_faces(name):
    _, dec = decomposed(name)
    if dec.problems:
        pytest.skip("decomposition not meshable")
    _check(dec)


def test_edge_graph_is_the_reference_on_generated_faces():
    from tests.robustness import strategies as S

    checked = with_cuts = 0
    for i in range(40):
        family = sorted(S.FAMILIES)[i % len(S.FAMILIES)]
        dec = meshable(S.generate(family, S.RandomSource(1000 + i)))
        if dec is None:
            continue
        try:
            with_cuts += _check(dec) > 0
        except medial_cad.MedialCadError:
            continue
        checked += 1
    assert checked >= 10 and with_cuts >= 5


def test_curve_points_are_one_call_each():
    rng = np.random.default_rng(3)

    class _Boundary:
        curves = ([Line(rng.normal(size=2) * 10, rng.normal(size=2) * 10) for _ in range(5)]
                  + [Arc(rng.normal(size=2), rng.uniform(0.01, 50), rng.uniform(-7, 7), s)
                     for s in rng.uniform(-6.28, 6.28, size=5)])

    keys = [(int(c), float(t)) for c, t in zip(rng.integers(0, 10, 600), rng.uniform(0, 1, 600))]
    keys += [(c, 0.0) for c in range(10)] + [(c, 1.0) for c in range(10)]
    memo = {}
    sides._curve_points(_Boundary, keys, memo)
    for c, t in keys:
        assert _same_array(memo[(c, t)], _Boundary.curves[c].evaluate(t)[0])


def test_trig_probe_matches_numpy_here():
    x = np.random.default_rng(8).uniform(-9, 9, 300)
    if _arrays.trig_is_elementwise():
        assert all(_same_float(np.cos(x)[i], np.cos(x[i:i + 1])[0]) for i in range(len(x)))


def test_pair_array_and_first_of_each_are_the_set_and_np_unique():
    from scipy.spatial import cKDTree

    from medial_cad.core.graphs import components

    rng = np.random.default_rng(0)
    for _ in range(300):
        pts = rng.normal(size=(int(rng.integers(1, 200)), 2))
        pts = np.concatenate([pts, pts[rng.integers(0, len(pts), len(pts) // 2)] + rng.normal(size=(len(pts) // 2, 2)) * 1e-12])
        tree = cKDTree(pts)
        as_array = tree.query_pairs(1e-10, output_type="ndarray")
        assert set(map(tuple, as_array.tolist())) == tree.query_pairs(1e-10)
        labels = components(len(pts), as_array)
        assert _same_array(labels, components(len(pts), np.array(sorted(tree.query_pairs(1e-10)), dtype=np.int64)))
        for lab in (labels, rng.integers(0, 10, len(pts)), rng.permutation(len(pts))):
            first, inverse = sides._first_of_each(lab)
            _, want_first, want_inverse = np.unique(lab, return_index=True, return_inverse=True)
            assert _same_array(first, want_first) and _same_array(inverse, want_inverse)


def test_edge_maker_is_the_dataclass():
    """sides._edge builds the instance Edge(...) builds: same type, same
    fields and instance dict (order too), still frozen."""
    import dataclasses

    pts = np.zeros((2, 2))
    for args in [(1, 2, 3, 0.25, 0.5, pts, -1, 1.5), (4, 4, -1, float("nan"), float("nan"), pts, 7, 2.0)]:
        got, want = sides._edge(*args), sides.Edge(*args)
        assert type(got) is sides.Edge
        assert list(vars(got)) == list(vars(want))
        assert all(getattr(got, f.name) is getattr(want, f.name) for f in dataclasses.fields(sides.Edge))
        assert got.on_boundary == want.on_boundary
        with pytest.raises(dataclasses.FrozenInstanceError):
            got.start = 0
    assert not hasattr(sides.Edge, "__post_init__") and not hasattr(sides.Edge, "__slots__")
    assert all(f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING
               for f in dataclasses.fields(sides.Edge))


@pytest.mark.parametrize("name", ["plate_with_holes", "two_element_aerofoil"])
def test_spoke_ends_with_numpys_norm(name, monkeypatch):
    """place_spoke_ends where the probe finds numpy's norm is not √(x² + y²):
    the nearest samples' distances by np.linalg.norm, the same spoke ends
    here (where the probe finds it is)."""
    from medial_cad.core.fastnum import norm_is_sqrt
    from medial_cad.meshing import templates as templates_module

    _, dec = decomposed(name)
    boundary = dec.singularities.medial_axis.boundary
    graph = sides.edge_graph(dec)
    want, want_cuts = place_spoke_ends(boundary, graph, choose_templates(dec, graph))
    monkeypatch.setattr(templates_module, "norm_is_sqrt", lambda: False)
    got, got_cuts = place_spoke_ends(boundary, graph, choose_templates(dec, graph))
    if norm_is_sqrt():
        assert all(_same_array(a.spoke_ends, b.spoke_ends) for a, b in zip(got, want) if b.spoke_ends is not None)
        assert len(got_cuts) == len(want_cuts)
        for a, b in zip(got_cuts, want_cuts):
            assert a[:2] == b[:2] and _same_float(a[2], b[2]) and _same_array(a[3], b[3])
