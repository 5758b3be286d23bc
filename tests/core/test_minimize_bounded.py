"""medial_vertices._minimize_bounded takes scipy's bounded Brent steps exactly."""
import math

import numpy as np
import pytest

from medial_cad.core.geometry import EllipticArc
from medial_cad.core.medial_vertices import _minimize_bounded

scipy_optimize = pytest.importorskip("scipy.optimize")


def _scipy(func, lo, hi, xatol):
    return float(scipy_optimize.minimize_scalar(func, bounds=(lo, hi), method="bounded",
                                                options={"xatol": xatol}).x)


def test_same_minimiser_as_scipy():
    rng = np.random.default_rng(7)
    cases = 0
    for _ in range(300):
        a, b = rng.uniform(0.2, 5.0, 2)
        crv = EllipticArc(rng.uniform(-3, 3, 2), float(a), float(b), float(rng.uniform(-3, 3)))
        centre = float(rng.uniform(0, 2 * math.pi))
        w = float(rng.choice([1e-6, 1e-3, 0.1, 1.0, 3.0]))
        lo, hi = centre - w, centre + w
        func = lambda t, crv=crv: -float(crv.curvature(t)[0])  # noqa: E731
        for xatol in (1e-12 * 2 * math.pi, 1e-5, 1e-9):
            assert _minimize_bounded(func, lo, hi, xatol) == _scipy(func, lo, hi, xatol)
            cases += 1
    # plain functions, flat ones and ends
    for func in (lambda x: (x - 0.3) ** 2, lambda x: 1.0, lambda x: -x, lambda x: x, lambda x: math.cos(3 * x)):
        for lo, hi in ((0.0, 1.0), (-2.0, 5.0), (0.5, 0.5)):
            assert _minimize_bounded(func, lo, hi, 1e-10) == _scipy(func, lo, hi, 1e-10)
    assert cases == 900


def test_bad_bounds_raise_like_scipy():
    with pytest.raises(ValueError):
        _minimize_bounded(lambda x: x, 1.0, 0.0, 1e-9)
    with pytest.raises(ValueError):
        _minimize_bounded(lambda x: x, 0.0, math.inf, 1e-9)


def test_median_matches_numpy():
    from medial_cad.core.medial_vertices import _median

    rng = np.random.default_rng(11)
    for _ in range(2000):
        n = int(rng.integers(1, 12))
        d = rng.uniform(0, 10, n) * float(rng.choice([1e-300, 1e-8, 1.0, 1e300]))
        if rng.random() < 0.3:
            d[rng.integers(0, n, n // 2 + 1)] = d[0]  # ties
        if rng.random() < 0.1:
            d[:] = 0.0
        got, want = _median(d.tolist()), float(np.median(d))
        assert np.float64(got).tobytes() == np.float64(want).tobytes()
