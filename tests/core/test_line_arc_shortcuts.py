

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
