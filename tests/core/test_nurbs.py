"""Nurbs: the per-span polynomial evaluation against scipy's de Boor
evaluation, closest points with known answers, and the numba kernels
against the numpy code (bit for bit)."""

import math

import numpy as np
import pytest
from scipy.interpolate import BSpline

from medial_cad.core import jit
from medial_cad.core.geometry import Nurbs

R2 = math.sqrt(0.5)
CIRCLE = dict(knots=np.array([0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 4], float),
              control_points=np.array([[1, 0], [1, 1], [0, 1], [-1, 1], [-1, 0], [-1, -1], [0, -1], [1, -1], [1, 0]],
                                      float),
              degree=2, weights=np.array([1, R2, 1, R2, 1, R2, 1, R2, 1]))


def _random_spline(rng, degree, rational, repeated, clamped=True, n=20):
    inner = np.sort(rng.uniform(0.0, 3.0, n - degree - 1 + (0 if clamped else 2 * degree)))
    if repeated:  # a knot of multiplicity `degree` (a C0 join) and a double one
        mid = len(inner) // 2
        inner[mid - degree:mid] = inner[mid - degree]
        inner[mid + 1:mid + 3] = inner[mid + 1]
    knots = np.concatenate([[0.0] * (degree + 1), inner, [3.0] * (degree + 1)]) if clamped else \
        np.concatenate([[-0.5], inner, [3.5]])
    ctrl = rng.normal(size=(len(knots) - degree - 1, 2)) * 10 + 40
    w = rng.uniform(0.3, 3.0, len(ctrl)) if rational else None
    return knots, ctrl, w


def _reference(knots, ctrl, w, degree, t):
    """Point and derivatives by scipy's BSpline (homogeneous coordinates and
    the quotient rule)."""
    w = np.ones(len(ctrl)) if w is None else w
    s = BSpline(knots, np.column_stack([ctrl * w[:, None], w]), degree, extrapolate=False)
    h = [s(t, nu) for nu in range(3)]
    w0, w1, w2 = h[0][:, 2:3], h[1][:, 2:3], h[2][:, 2:3]
    p = h[0][:, :2] / w0
    d1 = (h[1][:, :2] - w1 * p) / w0
    d2 = (h[2][:, :2] - 2 * w1 * d1 - w2 * p) / w0
    return p, d1, d2


@pytest.fixture(params=[False, True], ids=["numpy", "numba"])
def kernels(request):
    if request.param:
        pytest.importorskip("numba")
    jit.enabled(request.param, min_size=0)
    try:
        yield request.param
    finally:
        jit.enabled(True, min_size=jit.MIN_SIZE)


@pytest.mark.parametrize("degree", [1, 2, 3, 4, 5])
@pytest.mark.parametrize("rational", [False, True])
@pytest.mark.parametrize("repeated", [False, True])
@pytest.mark.parametrize("clamped", [True, False])
def test_evaluation_matches_de_boor(degree, rational, repeated, clamped, kernels):
    rng = np.random.default_rng(100 * degree + 10 * rational + 2 * repeated + clamped)
    knots, ctrl, w = _random_spline(rng, degree, rational, repeated, clamped)
    c = Nurbs(knots, ctrl, degree, w)
    inside = knots[(knots >= c.t0) & (knots <= c.t1)]
    t = np.concatenate([rng.uniform(c.t0, c.t1, 400), inside, [c.t0, c.t1]])
    ref = _reference(knots, ctrl, w, degree, t)
    got = c.derivatives(t)
    singles = (c.evaluate(t), c.derivative(t), c.second_derivative(t))
    for r, g, s in zip(ref, got, singles):
        scale = np.max(np.abs(r)) if np.any(r) else 1.0
        np.testing.assert_allclose(g, r, rtol=0, atol=1e-13 * scale)
        np.testing.assert_allclose(s, r, rtol=0, atol=1e-13 * scale)
    # one call or three: the same numbers
    np.testing.assert_array_equal(singles[0], got[0])
    np.testing.assert_array_equal(singles[1], got[1])
    # the ends are de Boor's numbers exactly
    ends = c.evaluate([c.t0, c.t1])
    te = np.array([c.t0, c.t1])
    exact = _reference(knots, ctrl, w, degree, te)[0] if rational else BSpline(knots, ctrl, degree)(te)
    np.testing.assert_array_equal(ends, exact)
    # parameters outside [t0, t1] are clamped
    np.testing.assert_array_equal(c.evaluate([c.t0 - 1.0, c.t1 + 1.0]), ends)


def test_polynomial_with_constant_weights_is_polynomial():
    rng = np.random.default_rng(5)
    knots, ctrl, _ = _random_spline(rng, 3, False, False)
    a = Nurbs(knots, ctrl, 3)
    b = Nurbs(knots, ctrl, 3, np.full(len(ctrl), 2.5))
    t = np.linspace(a.t0, a.t1, 50)
    for x, y in zip(a.derivatives(t), b.derivatives(t)):
        np.testing.assert_array_equal(x, y)


def test_circle_closest_points_lie_on_the_radius(kernels):
    c = Nurbs(**CIRCLE)
    np.testing.assert_allclose(np.linalg.norm(c.evaluate(np.linspace(0, 4, 101)), axis=1), 1.0, atol=1e-15)
    angle = np.linspace(0.05, 2 * math.pi - 0.05, 60)
    radius = np.where(np.arange(60) % 2 == 0, 1.7, 0.4)  # outside and inside
    pts = radius[:, None] * np.column_stack([np.cos(angle), np.sin(angle)])
    # a hint within the quarter (the parametrisation is not the angle's)
    hint = angle / (math.pi / 2) + 0.1 * np.sin(3 * angle)
    foot = c.evaluate(c.closest(pts, hint))
    np.testing.assert_allclose(foot, np.column_stack([np.cos(angle), np.sin(angle)]), atol=1e-12)
    # the search does not go round the start: held there by the clamp
    # (t0 and t1 are the same point, the end no nearer)
    assert c.closest([[2.0, -1e-3]], [0.0])[0] == 0.0
    assert c.closest([[2.0, 1e-3]], [4.0])[0] == 4.0


def test_closest_from_the_far_side_takes_the_nearer_end():
    # an open quarter circle (t in [0, 1]) and points beyond its ends
    c = Nurbs(CIRCLE["knots"][[0, 1, 2, 3, 3, 3]] * 1.0, CIRCLE["control_points"][:3], 2, CIRCLE["weights"][:3])
    pts = np.array([[1.5, -0.5], [-0.5, 1.5]])
    np.testing.assert_array_equal(c.closest(pts, [0.5, 0.5]), [0.0, 1.0])


def test_closest_of_points_on_the_curve(kernels):
    rng = np.random.default_rng(8)
    knots, ctrl, w = _random_spline(rng, 3, True, True)
    c = Nurbs(knots, ctrl, 3, w)
    t = np.linspace(c.t0, c.t1, 41)[1:-1]
    back = c.closest(c.evaluate(t), t + 1e-3)
    np.testing.assert_allclose(c.evaluate(back), c.evaluate(t), atol=1e-9)
    # reversed: the same points
    r = c.reversed()
    back_r = r.closest(c.evaluate(t), c.t0 + c.t1 - t - 1e-3)
    np.testing.assert_allclose(r.evaluate(back_r), c.evaluate(t), atol=1e-9)


def test_closest_does_not_depend_on_the_other_points(kernels):
    rng = np.random.default_rng(9)
    knots, ctrl, w = _random_spline(rng, 3, False, False)
    c = Nurbs(knots, ctrl, 3, w)
    pts = rng.normal(size=(50, 2)) * 10 + 40
    hint = rng.uniform(c.t0, c.t1, 50)
    together = c.closest(pts, hint)
    alone = np.array([c.closest(pts[i:i + 1], hint[i:i + 1])[0] for i in range(50)])
    np.testing.assert_array_equal(together, alone)


@pytest.mark.parametrize("rational", [False, True])
def test_kernels_match_numpy_bit_for_bit(rational):
    pytest.importorskip("numba")
    rng = np.random.default_rng(11 + rational)
    knots, ctrl, w = _random_spline(rng, 3, rational, True)
    c = Nurbs(knots, ctrl, 3, w)
    t = np.concatenate([rng.uniform(c.t0 - 0.1, c.t1 + 0.1, 300), knots])
    pts = rng.normal(size=(300, 2)) * 10 + 40
    hint = rng.uniform(c.t0, c.t1, 300)
    out = {}
    for flag in (False, True):
        jit.enabled(flag, min_size=0)
        try:
            out[flag] = (c.evaluate(t), c.derivative(t), *c.derivatives(t), c.closest(pts, hint),
                         c.length_between(t[:100], t[100:200]), c.green(c.t0, c.t1))
        finally:
            jit.enabled(True, min_size=jit.MIN_SIZE)
    for a, b in zip(out[False], out[True]):
        np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("rational", [False, True])
def test_unclamped_spline_ending_on_a_repeated_knot(rational, kernels):
    # t1 a double knot of an unclamped cubic: de Boor's algorithm (scipy)
    # evaluates t1 in an empty interval; the curve's end is the left limit
    rng = np.random.default_rng(21 + rational)
    inner = np.sort(rng.uniform(0.0, 3.0, 14))
    inner[-4:-2] = inner[-4]  # = knots[-5] = knots[-4] = t1
    knots = np.concatenate([[-0.5], inner, [3.5]])
    ctrl = rng.normal(size=(len(knots) - 4, 2)) * 10 + 40
    w = rng.uniform(0.3, 3.0, len(ctrl)) if rational else None
    c = Nurbs(knots, ctrl, 3, w)
    assert c.t1 == knots[-5] == knots[-4]
    near = _reference(knots, ctrl, w, 3, np.array([c.t1 - 1e-9]))
    for r, g in zip(near, c.derivatives([c.t1])):
        np.testing.assert_allclose(g, r, rtol=1e-4, atol=0)  # (the limit from 1e-9 before)
