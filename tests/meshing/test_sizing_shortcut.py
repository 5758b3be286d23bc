"""Sizing's line/arc shortcut (one density for the whole curve) gives the
numbers of the per-sample formulas it replaces, bit for bit."""

import math

import numpy as np
import pytest

from medial_cad.core import shapes
from medial_cad.core.fastnum import linspace
from medial_cad.core.geometry import Arc, Line
from medial_cad.meshing.sizing import Sizing


def _reference(sizing, curve, t0, t1, n, k=256):
    grid = linspace(t0, t1, k + 1)
    ds = curve.length_between(grid[:-1], grid[1:])
    kappa = np.abs(curve.curvature(0.5 * (grid[:-1] + grid[1:])))
    w = sizing.density(kappa) * ds
    goal = float(np.sum(w))
    least = float(np.sum(np.sqrt(kappa / (8.0 * sizing.sagitta * sizing.size)) * ds))
    cum = np.concatenate([[0.0], np.cumsum(w)])
    t = np.interp(linspace(0.0, cum[-1], n + 1), cum, grid)
    t[0], t[-1] = t0, t1
    return (goal, max(1, int(math.ceil(least - 1e-9)))), ds, kappa, w, t


def _curves():
    rng = np.random.default_rng(11)
    out = [Line(rng.normal(size=2) * 10, rng.normal(size=2) * 10) for _ in range(10)]
    out += [Arc(rng.normal(size=2), rng.uniform(0.01, 50), rng.uniform(-7, 7), s)
            for s in rng.uniform(-6.28, 6.28, size=10)]
    for shape in shapes.paper_set():
        out += list(shape.boundary().curves)
    return out


@pytest.mark.parametrize("curve", _curves(), ids=lambda c: type(c).__name__)
def test_sizing_is_the_per_sample_formula(curve):
    rng = np.random.default_rng(5)
    lo, hi = float(getattr(curve, "t0", 0.0)), float(getattr(curve, "t1", 1.0))
    if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
        lo, hi = 0.0, 1.0
    for size, sagitta in ((0.3, 0.02), (7.0, 0.1), (1e-3, 0.02)):
        sizing = Sizing(size, sagitta)
        for a, b in [(lo, hi)] + [tuple(np.sort(rng.uniform(lo, hi, 2))) for _ in range(3)]:
            a, b = float(a), float(b)
            n = int(rng.integers(1, 40))
            want, ds, kappa, w, t = _reference(sizing, curve, a, b, n)
            assert sizing.goal_and_least(curve, a, b) == want
            grid, ds2, kappa2 = sizing._samples(curve, a, b)
            assert np.array_equal(ds2, ds) and np.array_equal(kappa2, kappa) and kappa2.dtype == kappa.dtype
            assert np.array_equal(np.signbit(kappa2), np.signbit(kappa))
            assert np.array_equal(sizing._weights(curve, a, b), w)
            assert np.array_equal(sizing.params(curve, a, b, n), t)


def test_scalar_root_is_numpys():
    from medial_cad.meshing.sizing import _sqrt

    rng = np.random.default_rng(3)
    xs = np.concatenate([rng.uniform(0, 1, 2000), 10.0 ** rng.uniform(-300, 300, 2000), [0.0, -0.0, 5e-324, np.inf]])
    for x in xs.tolist():
        got, want = _sqrt(x), np.sqrt(x)
        assert np.float64(got).tobytes() == np.float64(want).tobytes()
    with np.errstate(invalid="ignore"):
        assert np.isnan(_sqrt(-1.0))
