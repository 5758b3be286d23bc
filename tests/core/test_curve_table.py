"""Vectorised curve queries (curve_table, boundary_queries, medial_refine)
against the curves' own methods."""

import math

import numpy as np
import pytest

from medial_cad.core import shapes
from medial_cad.core.curve_table import CurveTable
from medial_cad.core.geometry import Arc, EllipticArc, Line
from medial_cad.core.medial_refine import distances, project
from medial_cad.core.medial_vertices import max_gap_complement


def _curves():
    return (Line((0, 0), (3, 1)), Arc((1, 2), 2.0, 0.3, 2.0), Arc((0, 0), 1.0, 1.0, -2 * math.pi),
            EllipticArc((0, 0), 3.0, 1.0, 0.2, 0.0, 2.0), EllipticArc((0, 0), 3.0, 1.0, 0.2, 0.0, 2.0).reversed(),
            Line((1, 1), (1, -4)), Arc((-2, 0), 0.5, 2.0, 4.0))


def test_curve_table_matches_the_curves():
    curves = _curves()
    table = CurveTable(curves)
    rng = np.random.default_rng(3)
    k = 400
    curve = rng.integers(0, len(curves), k)
    t0, t1 = table.t0[curve], table.t1[curve]
    t = t0 + rng.uniform(0, 1, k) * (t1 - t0)
    ta = t0 + rng.uniform(0, 1, k) * (t1 - t0)
    pts = rng.uniform(-4, 4, (k, 2))
    got_p, got_t, got_l = table.evaluate(curve, t), table.closest(pts, curve, t), table.length_between(curve, ta, t)
    for i in range(k):
        c = curves[curve[i]]
        np.testing.assert_allclose(got_p[i], c.evaluate(t[i])[0], rtol=0, atol=1e-14)
        np.testing.assert_allclose(got_t[i], c.closest(pts[i:i + 1], t[i:i + 1])[0], rtol=0, atol=1e-12)
        np.testing.assert_allclose(got_l[i], c.length_between(ta[i], t[i])[0], rtol=1e-14, atol=1e-14)


def test_locate_and_closest_match_a_search_per_curve():
    b = shapes.two_element_aerofoil().boundary()
    rng = np.random.default_rng(5)
    k = 300
    curve = rng.integers(0, len(b.curves), k)
    t = b.curve_t0[curve] + rng.uniform(-0.1, 1.1, k) * (b.curve_t1[curve] - b.curve_t0[curve])
    t = np.clip(t, b.curve_t0[curve], b.curve_t1[curve])
    # some queries exactly on samples
    on = rng.integers(0, len(b), 50)
    curve[:50], t[:50] = b.curve[on], b.param[on]
    sample, s = b.locate(curve, t)
    for i in range(k):
        members = np.nonzero(b.curve == curve[i])[0]
        j = members[np.clip(np.searchsorted(b.param[members], t[i], side="right") - 1, 0, len(members) - 1)]
        assert sample[i] == j
        assert s[i] == pytest.approx(b.arclength[j] + b.curves[curve[i]].length_between(b.param[j], t[i])[0],
                                     rel=1e-13, abs=1e-12)
    # closest points slide along smooth joins to the truly nearest
    pts = b.points[rng.integers(0, len(b), 200)] + rng.normal(0, 2.0, (200, 2))
    hint = rng.integers(0, len(b), 200)
    foot, crv, par = b.closest(pts, hint)
    np.testing.assert_allclose(foot, b.curve_table.evaluate(crv, par), atol=1e-12)
    d, u = distances(b, pts, hint)
    _, _, _, d2, u2 = project(b, pts, hint)
    np.testing.assert_allclose(d, d2, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(u, u2, atol=1e-9)


def test_max_gap_complement():
    assert max_gap_complement([]) == 0.0 and max_gap_complement([1.0]) == 0.0
    assert max_gap_complement([0.0, math.pi / 2]) == pytest.approx(math.pi / 2)
    assert max_gap_complement([0.1, 0.1 + math.pi, 2.0]) == pytest.approx(math.pi)
    angles = np.random.default_rng(0).uniform(-math.pi, math.pi, 9)
    best = max(abs((a - c + math.pi) % (2 * math.pi) - math.pi) for a in angles for c in angles)
    assert max_gap_complement(angles) == pytest.approx(best, abs=1e-12)
