import math

import numpy as np
import pytest

from medial_cad.core.geometry import Arc, EllipticArc, Line, Nurbs


@pytest.mark.parametrize("curve", [
    Line((0, 0), (3, 4)),
    Arc((1, 2), 5.0, 0.3, 2.0),
    Arc((1, 2), 5.0, 0.3, -2.0),
    EllipticArc((0, 0), 50, 20, 0.4, 0.1, 2.5),
    Nurbs.interpolate(np.column_stack([np.linspace(0, 10, 7), np.sin(np.linspace(0, 3, 7))])),
])
def test_curve_consistency(curve):
    t = np.linspace(curve.t0, curve.t1, 9)
    p = curve.evaluate(t)
    # derivatives agree with finite differences
    eps = 1e-6 * (curve.t1 - curve.t0)
    tt = t[1:-1]
    fd = (curve.evaluate(tt + eps) - curve.evaluate(tt - eps)) / (2 * eps)
    np.testing.assert_allclose(curve.derivative(tt), fd, rtol=1e-5, atol=1e-6)
    # closest point of a point on the curve is itself, from a nearby hint
    back = curve.closest(p[1:-1] + 1e-9, np.clip(tt + 0.01 * (curve.t1 - curve.t0), curve.t0, curve.t1))
    np.testing.assert_allclose(curve.evaluate(back), p[1:-1], atol=1e-6)
    # reversal swaps the ends and keeps the length
    r = curve.reversed()
    np.testing.assert_allclose(r.start, curve.end, atol=1e-12)
    np.testing.assert_allclose(r.end, curve.start, atol=1e-12)
    assert r.length == pytest.approx(curve.length, rel=1e-9)
    # the length matches a fine polyline
    dense = curve.evaluate(np.linspace(curve.t0, curve.t1, 20001))
    assert curve.length == pytest.approx(np.linalg.norm(np.diff(dense, axis=0), axis=1).sum(), rel=1e-7)


def test_arc_closest_off_the_arc_goes_to_nearer_end():
    arc = Arc((0, 0), 1.0, 0.0, math.pi / 2)
    pts = np.array([[1.0, -0.1], [-0.1, 1.0], [0.5, -1.0], [-1.0, -0.5]])
    t = arc.closest(pts)
    ends = np.array([[1.0, 0.0], [0.0, 1.0]])
    nearest = np.argmin(np.linalg.norm(pts[:, None] - ends[None], axis=2), axis=1)
    np.testing.assert_allclose(t, nearest)


def test_ellipse_curvature_at_tip():
    e = EllipticArc((0, 0), 50, 20)
    assert e.curvature(0.0)[0] == pytest.approx(50 / 20**2)
