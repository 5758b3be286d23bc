"""The optional numba kernels (medial_cad.core.jit) give the numpy code's results."""

import numpy as np
import pytest

from medial_cad import Options, medial_axis
from medial_cad.core import jit, shapes
from tests.robustness import strategies as S

pytest.importorskip("numba")


def _faces():
    out = [s for s in shapes.paper_set()]
    fams = sorted(S.FAMILIES)
    out += [S.generate(fams[i % len(fams)], S.RandomSource(70000 + i)) for i in range(16)]
    return out


def _run(shape, backend, flag):
    jit.enabled(flag, min_size=0)  # the kernels on every call, however small
    try:
        b = shape.boundary(options=Options(backend=backend))
        return b, medial_axis(b)
    finally:
        jit.enabled(True, min_size=jit.MIN_SIZE)


@pytest.mark.parametrize("backend", ["scipy", "triangle"])
def test_kernels_match_numpy(backend):
    if backend == "triangle":
        pytest.importorskip("triangle")
    for shape in _faces():
        (b0, a0), (b1, a1) = _run(shape, backend, False), _run(shape, backend, True)
        tol = 1e-12 * b0.diagonal
        np.testing.assert_allclose(b1.points, b0.points, rtol=0, atol=tol)
        assert len(a1.vertices) == len(a0.vertices) and len(a1.edges) == len(a0.edges), shape.name
        for v0, v1 in zip(a0.vertices, a1.vertices):
            assert v0.kind == v1.kind
            np.testing.assert_allclose(v1.position, v0.position, rtol=0, atol=tol)
        for e0, e1 in zip(a0.edges, a1.edges):
            assert (e0.start, e0.end) == (e1.start, e1.end)
            np.testing.assert_allclose(e1.points, e0.points, rtol=0, atol=tol)
            np.testing.assert_allclose(e1.radius, e0.radius, rtol=0, atol=tol)
            np.testing.assert_array_equal(e1.left.curve, e0.left.curve)
            np.testing.assert_array_equal(e1.right.curve, e0.right.curve)
