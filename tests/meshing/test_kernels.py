"""The optional numba kernels give the numpy code's results bit for bit."""

import numpy as np
import pytest

from medial_cad.meshing import _kernels
from medial_cad.meshing.smoothing import polish, relax

from .conftest import meshed

NAMES = ("polish_sweeps", "corner_energy", "laplace_sweeps", "greedy_colours")
_kernels.load()


def _without_kernels(monkeypatch, fn, *args, **kwargs):
    with monkeypatch.context() as m:
        for name in NAMES:
            m.setattr(_kernels, name, None)
        return fn(*args, **kwargs)


@pytest.mark.skipif(_kernels.polish_sweeps is None, reason="numba is not installed (or MEDIAL_CAD_NUMBA=0)")
@pytest.mark.parametrize("name", ["squeezed_rectangle", "disc", "two_element_aerofoil"])
def test_kernels_match_numpy(monkeypatch, name):
    _, _, mesh = meshed(name, smoothing=0)
    points, quads, movable = mesh.points, mesh.quads, mesh.node_curve < 0
    relaxed = relax(points, quads, movable, iterations=40, warm=60)
    assert np.array_equal(relaxed, _without_kernels(monkeypatch, relax, points, quads, movable,
                                                    iterations=40, warm=60))
    polished = polish(relaxed, quads, movable)
    assert np.array_equal(polished, _without_kernels(monkeypatch, polish, relaxed, quads, movable))
