"""The stage-1..3 shortcuts on lines, arcs and the Delaunay jitter give the
bits of the code they replace."""

import numpy as np
import pytest

from medial_cad.core import triangulate
from medial_cad.core.geometry import Arc, Curve, Line


def _lines(rng, n):
    for _ in range(n):
        scale = rng.uniform(1e-3, 1e3)
        yield Line(rng.normal(size=2) * scale, rng.normal(size=2) * scale)


def test_line_tangent_derivative_and_ends_are_the_generic_ones():
    rng = np.random.default_rng(3)
    for line in _lines(rng, 500):
        for t in (rng.uniform(0, 1, int(rng.integers(1, 7))), 0.25, [0.0, 1.0]):
            ref_d = np.broadcast_to(line.p1 - line.p0, (len(np.atleast_1d(t)), 2)).copy()
            assert line.derivative(t).tobytes() == ref_d.tobytes()
            assert line.tangent(t).tobytes() == Curve.tangent(line, t).tobytes()
            assert line.tangent(t).shape == Curve.tangent(line, t).shape
        for _ in range(2):  # computed, then kept
            assert line.start.tobytes() == line.evaluate(0.0)[0].tobytes()
            assert line.end.tobytes() == line.evaluate(1.0)[0].tobytes()


def test_arc_ends_are_the_generic_ones():
    rng = np.random.default_rng(4)
    for _ in range(500):
        arc = Arc(rng.normal(size=2) * 10, rng.uniform(0.1, 10), rng.uniform(-7, 7), rng.uniform(-6.3, 6.3))
        for _ in range(2):
            assert arc.start.tobytes() == arc.evaluate(0.0)[0].tobytes()
            assert arc.end.tobytes() == arc.evaluate(1.0)[0].tobytes()


def test_kept_values_are_copies():
    line = Line([0.0, 0.0], [1.0, 2.0])
    line.start[0] = 9.0
    line.tangent([0.5])[0, 0] = 9.0
    assert line.start[0] == 0.0
    assert line.tangent([0.5])[0, 0] == Curve.tangent(line, [0.5])[0, 0]


@pytest.mark.parametrize("n", [0, 1, 2, 3, 17, 333, 4095, 4096, 4097, 9000, 3])
def test_jitter_is_a_fresh_generators(n):
    ref = np.random.default_rng(12345).uniform(-1e-9, 1e-9, (n, 2))
    got = triangulate._jitter((n, 2))
    assert got.shape == ref.shape and got.tobytes() == ref.tobytes()


def test_jittered_points_unchanged():
    rng = np.random.default_rng(5)
    p = rng.uniform(-50, 50, (257, 2))
    size = float(np.max(p.max(axis=0) - p.min(axis=0))) or 1.0
    ref = p + np.random.default_rng(12345).uniform(-1e-9, 1e-9, p.shape) * size
    assert triangulate._jittered(p).tobytes() == ref.tobytes()


def _initial_params_generic(curve, h, max_turn):
    """sampling.initial_params as it was for curves that are not lines."""
    import math

    from medial_cad.core.fastnum import linspace

    grid = linspace(curve.t0, curve.t1, 513)
    speed = np.linalg.norm(curve.derivative(grid), axis=1)
    kappa = np.abs(curve.curvature(grid))
    density = speed * np.maximum(1.0 / h, kappa / max_turn)
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (density[1:] + density[:-1]) * np.diff(grid))])
    n = max(2, math.ceil(cum[-1] - 1e-9))
    return np.interp(linspace(0.0, cum[-1], n + 1)[:-1], cum, grid)


def test_arc_initial_params_and_speed_are_the_generic_ones():
    from medial_cad.core.sampling import initial_params

    rng = np.random.default_rng(6)
    for _ in range(1000):
        arc = Arc(rng.normal(size=2) * 10, rng.uniform(1e-2, 1e2), rng.uniform(-7, 7), rng.uniform(-6.3, 6.3))
        h, max_turn = rng.uniform(0.01, 5), rng.uniform(0.05, 1)
        assert initial_params(arc, h, max_turn).tobytes() == _initial_params_generic(arc, h, max_turn).tobytes()
        t = rng.uniform(0, 1, 37)
        assert arc.speed(t).tobytes() == np.linalg.norm(arc.derivative(t), axis=1).tobytes()


def test_line_length_is_kept_and_the_same():
    rng = np.random.default_rng(7)
    for line in _lines(rng, 300):
        ref = float(np.hypot(*(line.p1 - line.p0)))
        ta, tb = rng.uniform(0, 1, 5), rng.uniform(0, 1, 5)
        for _ in range(2):
            assert line.length == ref
            assert line.length_between(ta, tb).tobytes() == ((tb - ta) * ref).tobytes()


def test_end_tangents_are_the_tangents_there():
    from medial_cad.core.geometry import EllipticArc

    rng = np.random.default_rng(8)
    curves = list(_lines(rng, 100))
    curves += [Arc(rng.normal(size=2), rng.uniform(0.1, 10), rng.uniform(-7, 7), rng.uniform(-6.3, 6.3))
               for _ in range(100)]
    curves += [EllipticArc([0.0, 0.0], 3.0, 1.0, 0.3, 0.2, 2.0)]
    for c in curves + [c.reversed() for c in curves]:
        for _ in range(2):
            assert c.tangent_at_start().tobytes() == c.tangent(c.t0)[0].tobytes()
            assert c.tangent_at_end().tobytes() == c.tangent(c.t1)[0].tobytes()


def test_arc_points_and_tangents_are_evaluate_and_tangent():
    rng = np.random.default_rng(9)
    for _ in range(300):
        arc = Arc(rng.normal(size=2) * 10, rng.uniform(1e-2, 1e2), rng.uniform(-7, 7), rng.uniform(-6.3, 6.3))
        t = rng.uniform(0, 1, int(rng.integers(1, 40)))
        p, tan = arc.points_and_tangents(t)
        assert p.tobytes() == arc.evaluate(t).tobytes()
        assert tan.tobytes() == arc.tangent(t).tobytes()
