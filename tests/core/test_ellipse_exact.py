"""EllipticArc's shortcuts give the generic code's values bit for bit."""
import math

import numpy as np

from medial_cad.core.geometry import Curve, EllipticArc


def _old_local(e, t, f):
    t = np.atleast_1d(np.asarray(t, dtype=float))
    x, y = f(t)
    return np.column_stack([e.a * x, e.b * y]) @ e._rot.T


def _same(a, b):
    a, b = np.asarray(a), np.asarray(b)
    return a.shape == b.shape and a.tobytes() == b.tobytes()


def _ellipses(rng, k):
    for _ in range(k):
        a, b = rng.uniform(0.01, 50.0, 2)
        t0 = float(rng.uniform(-4, 4))
        yield EllipticArc(rng.uniform(-100, 100, 2), float(a), float(b), float(rng.choice([0.0, rng.uniform(-4, 4)])),
                          t0, t0 + float(rng.uniform(0.1, 2 * math.pi)))


def test_evaluations_match_column_stack_form():
    rng = np.random.default_rng(3)
    for e in _ellipses(rng, 60):
        t = rng.uniform(e.t0, e.t1, int(rng.integers(1, 40)))
        p = e.centre[None, :] + _old_local(e, t, lambda t: (np.cos(t), np.sin(t)))
        d1 = _old_local(e, t, lambda t: (-np.sin(t), np.cos(t)))
        d2 = _old_local(e, t, lambda t: (-np.cos(t), -np.sin(t)))
        assert _same(e.evaluate(t), p) and _same(e.derivative(t), d1) and _same(e.second_derivative(t), d2)
        for got, want in zip(e.derivatives(t), (p, d1, d2)):
            assert _same(got, want)
        cross = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
        assert _same(e.curvature(t), cross / np.linalg.norm(d1, axis=1) ** 3)
        assert _same(e.curvature(float(t[0])), Curve.curvature(e, float(t[0])))


def test_closest_matches_generic_newton():
    rng = np.random.default_rng(4)
    for e in _ellipses(rng, 80):
        k = int(rng.integers(1, 30))
        pts = e.centre + rng.uniform(-2, 2, (k, 2)) * max(e.a, e.b)
        hint = rng.uniform(e.t0, e.t1, k)
        assert _same(e.closest(pts, hint), Curve.closest(e, pts, hint))
        # on the curve, and hints at the ends
        on = e.evaluate(hint)
        assert _same(e.closest(on, np.full(k, e.t0)), Curve.closest(e, on, np.full(k, e.t0)))
        rev = e.reversed()
        assert _same(rev.closest(pts, hint), rev._flip(Curve.closest(e, pts, rev._flip(hint))))


def test_linspace_and_cols_match_numpy():
    from medial_cad.core.fastnum import linspace
    from medial_cad.core.geometry import _cols

    rng = np.random.default_rng(5)
    cases = [(0.0, 1.0), (0, 1), (-0.0, 0.0), (1.0, 1.0), (5e-324, 1e-323), (0.0, 5e-324), (-3.5, 2.25),
             (1e300, -1e300), (np.float64(0.1), 0.7), (2.0, -7.0)]
    cases += [tuple(rng.uniform(-1e3, 1e3, 2)) for _ in range(200)]
    for a, b in cases:
        for num in (1, 2, 3, 9, 17, 33, 65, 513):
            assert _same(linspace(a, b, num), np.linspace(a, b, num)), (a, b, num)
    x, y = rng.normal(size=7), rng.normal(size=7)
    assert _same(_cols(x, y), np.column_stack([x, y]))
