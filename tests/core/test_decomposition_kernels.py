"""The decomposition's kernels against the numpy code they stand in for,
bit for bit: the arc weights of block_pieces._sample_piece (where the
kernel is used at all) and the chord crossings of rays._boundary_hit."""

import math

import numpy as np
import pytest

from medial_cad.core import block_pieces, jit, shapes
from medial_cad.core.geometry import Arc

pytest.importorskip("numba")


@pytest.fixture
def kernels_on():
    was = jit.enabled()
    jit.enabled(True)
    if block_pieces._arc_kernel() is None:
        jit.enabled(was)
        pytest.skip("numba's trigonometry differs from numpy's here: the kernel is not used")
    yield
    jit.enabled(was)


def _pieces(rng, crv, k):
    out = [(crv.t0, crv.t1), (crv.t1, crv.t0), (crv.t0, crv.t0 + 1e-9)]
    out += [tuple(np.sort(rng.uniform(crv.t0, crv.t1, 2))) for _ in range(k)]
    return [(float(a), float(b)) for a, b in out]


def test_arc_kernel_gives_the_numpy_samples(kernels_on):
    rng = np.random.default_rng(23)
    cases = []
    for shape in shapes.paper_set():
        b = shape.boundary()
        cases += [(b, c, t0, t1) for c, crv in enumerate(b.curves) if type(crv) is Arc
                  for t0, t1 in _pieces(rng, crv, 25)]
    arcs = [Arc(np.array([0.5, -0.25]), 2.0, 3.0, -2 * math.pi), Arc(np.array([-3.0, 1e3]), 1e-3, -1.0, 0.7),
            Arc(np.array([1e4, -2e4]), 5e3, 0.1, 1e-6), Arc(np.array([0.0, 0.0]), 1.0, -math.pi, 2 * math.pi)]
    b = shapes.paper_set()[0].boundary()
    for crv in arcs:  # a boundary of its own curve: _sample_piece reads b.curves and b.spacing
        fake = type("B", (), {"curves": [crv], "spacing": b.spacing})()
        cases += [(fake, 0, t0, t1) for t0, t1 in _pieces(rng, crv, 25)]
    assert len(cases) > 300
    for bd, c, t0, t1 in cases:
        fast = block_pieces._sample_piece(bd, c, t0, t1)
        jit.enabled(False)
        try:
            slow = block_pieces._sample_piece(bd, c, t0, t1)
        finally:
            jit.enabled(True)
        assert np.array_equal(fast, slow)


def _numpy_crossings(side, along, same):
    sign = np.sign(side)
    k = np.nonzero((sign[:-1] * sign[1:] <= 0) & same & (np.maximum(along[:-1], along[1:]) > 0))[0]
    w = side[k] / np.where(side[k] == side[k + 1], 1.0, side[k] - side[k + 1])
    return k, along[k] + w * (along[k + 1] - along[k])


def test_chord_crossings_are_numpys():
    from medial_cad.core._kernels_pieces import chord_crossings
    from medial_cad.core.rays import _curve_samples, _same_curve

    rng = np.random.default_rng(29)
    cases = []
    for shape in shapes.paper_set():
        b = shape.boundary()
        _, _, pts = _curve_samples(b)
        same = _same_curve(b)
        for _ in range(40):  # rays from inside the face's box, any direction, and from sample points
            origin = pts[rng.integers(len(pts))] if rng.random() < 0.3 else rng.uniform(pts.min(0), pts.max(0))
            a = rng.uniform(-math.pi, math.pi)
            d = np.array([math.cos(a), math.sin(a)])
            rel = pts - origin
            cases.append((rel @ np.array([-d[1], d[0]]), rel @ d, same))
    for n in (0, 1, 2, 7, 300):  # hostile values: zeros, signed zeros, ties, nan, inf
        pool = np.array([0.0, -0.0, 1.0, -1.0, 2.5, np.nan, np.inf, -np.inf, 1e-300, -1e-300])
        cases.append((rng.choice(pool, n), rng.choice(pool, n), rng.random(max(n - 1, 0)) < 0.8))
    for side, along, same in cases:
        k, approx = chord_crossings(side, along, same)
        with np.errstate(invalid="ignore", divide="ignore"):
            k0, approx0 = _numpy_crossings(side, along, same)
        assert k.dtype == k0.dtype and np.array_equal(k, k0)
        assert np.array_equal(approx, approx0, equal_nan=True)
        assert np.array_equal(np.signbit(approx), np.signbit(approx0))  # signed zeros too
