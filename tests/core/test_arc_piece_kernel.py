"""The compiled arc weights of block_pieces._sample_piece give the numpy
path's samples bit for bit (where the kernel is used at all)."""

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
