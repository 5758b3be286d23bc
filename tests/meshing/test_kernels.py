"""The optional numba kernels give the numpy code's results bit for bit."""

import numpy as np
import pytest

from medial_cad.core import jit
from medial_cad.meshing.smoothing import polish, relax

from .conftest import meshed

pytest.importorskip("numba")


def _with(flag, fn, *args, **kwargs):
    jit.enabled(flag, min_size=0)  # the kernels on every call, however small
    try:
        return fn(*args, **kwargs)
    finally:
        jit.enabled(True, min_size=jit.MIN_SIZE)


@pytest.mark.parametrize("name", ["squeezed_rectangle", "disc", "two_element_aerofoil"])
def test_kernels_match_numpy(name):
    _, _, mesh = meshed(name, smoothing=0)
    points, quads, movable = mesh.points, mesh.quads, mesh.node_curve < 0
    relaxed = _with(True, relax, points, quads, movable, iterations=40, warm=60)
    assert np.array_equal(relaxed, _with(False, relax, points, quads, movable, iterations=40, warm=60))
    polished = _with(True, polish, relaxed, quads, movable)
    assert np.array_equal(polished, _with(False, polish, relaxed, quads, movable))


def test_small_meshes_leave_numba_alone_until_it_is_in_use():
    jit.enabled(False)
    try:
        from medial_cad.meshing import _kernels

        _kernels.load(100)
        assert _kernels.polish_sweeps is None
        jit.enabled(True, min_size=jit.MIN_SIZE)
        _kernels.load(100)  # numba is in: every mesh uses the kernels
        assert _kernels.polish_sweeps is not None
    finally:
        jit.enabled(True, min_size=jit.MIN_SIZE)
