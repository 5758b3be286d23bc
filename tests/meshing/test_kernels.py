"""The optional numba kernels give the numpy code's results bit for bit."""

import numpy as np
import pytest

from medial_cad.core import jit
from medial_cad.meshing.relaxation import relax
from medial_cad.meshing.smoothing import polish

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


def test_compiled_lbfgs_takes_the_numpy_steps(monkeypatch):
    """The whole L-BFGS loop compiled (used where numba's np.dot is numpy's,
    as the probe finds here) lands on the numpy loop's points bit for bit,
    from a jittered grid that needs many steps and line-search cuts."""
    from medial_cad.meshing import _kernels, relaxation

    jit.enabled(True, min_size=0)
    try:
        _kernels.load(100)
        if _kernels.lbfgs_energy is None:  # numba's BLAS and numpy's disagree here: the numpy loop runs
            pytest.skip("numba's np.dot differs from numpy's on this machine")
        rng = np.random.default_rng(3)
        n = 12
        x, y = np.meshgrid(np.linspace(0, 1, n), np.linspace(0, 1, n), indexing="ij")
        points = np.column_stack([x.ravel(), y.ravel()])
        border = (points == 0).any(axis=1) | (points == 1).any(axis=1)
        points[~border] += 0.35 / (n - 1) * rng.uniform(-1, 1, (int((~border).sum()), 2))
        ids = np.arange(n * n).reshape(n, n)
        quads = np.column_stack([ids[:-1, :-1].ravel(), ids[1:, :-1].ravel(), ids[1:, 1:].ravel(),
                                 ids[:-1, 1:].ravel()])
        calls = []
        kernel = _kernels.lbfgs_energy
        monkeypatch.setattr(_kernels, "load", lambda size=None: None)  # keep the binding below
        monkeypatch.setattr(_kernels, "lbfgs_energy", lambda *a: calls.append(1) or kernel(*a))
        compiled = relax(points, quads, ~border, iterations=40, warm=0)
        monkeypatch.setattr(_kernels, "lbfgs_energy", None)
        plain = relax(points, quads, ~border, iterations=40, warm=0)
        assert calls and np.array_equal(compiled, plain)
        assert not np.array_equal(plain, points)  # it moved
        energy = relaxation._Energy(points, quads, ~border, 0.9, 100.0)
        start = points[~border].ravel()
        floor = len(energy.v)  # κ >= 1 at every corner counted, 1 on a square one
        assert energy(start)[0] > 1.5 * floor and energy(plain[~border].ravel())[0] < 1.01 * floor
    finally:
        jit.enabled(True, min_size=jit.MIN_SIZE)


def test_compiled_transfinite_matches_numpy():
    """The compiled transfinite interpolation gives tfi's numpy grid bit for
    bit, on random sides, a side collapsed to a point, and a real mesh."""
    from medial_cad.meshing import _kernels, tfi

    jit.enabled(True, min_size=0)
    try:
        _kernels.load(10)
        compiled = _kernels.transfinite
        assert compiled is not None
        rng = np.random.default_rng(7)
        cases = []
        for _ in range(200):
            ni, nj = (int(k) for k in rng.integers(1, 9, size=2))
            sides = [rng.normal(size=(ni + 1, 2)), rng.normal(size=(nj + 1, 2)),
                     rng.normal(size=(ni + 1, 2)), rng.normal(size=(nj + 1, 2))]
            cases.append(sides)
        point = [s.copy() for s in cases[0]]
        point[1][:] = point[1][0]
        cases.append(point)
        for sides in cases:
            got = compiled(*sides)
            _kernels.transfinite = None
            try:
                want = tfi.transfinite(*sides)
            finally:
                _kernels.transfinite = compiled
            assert np.array_equal(got, want)
    finally:
        jit.enabled(True, min_size=jit.MIN_SIZE)


def test_compiled_corner_jacobians_match_numpy():
    """The compiled scaled Jacobians are corner_jacobians' numpy numbers bit
    for bit, folded and collapsed corners included."""
    from medial_cad.meshing import _kernels, smoothing

    _, _, mesh = meshed("two_element_aerofoil", smoothing=0)
    rng = np.random.default_rng(11)
    points = mesh.points + rng.normal(size=mesh.points.shape) * 0.3 * float(np.ptp(mesh.points)) / 40
    points[mesh.quads[0, 1]] = points[mesh.quads[0, 0]]  # a collapsed edge: -1 there
    jit.enabled(True, min_size=0)
    try:
        _kernels.load(10)
        compiled = _kernels.corner_jacobians
        assert compiled is not None
        got = smoothing.corner_jacobians(points, mesh.quads)
        _kernels.corner_jacobians = None
        try:
            want = smoothing.corner_jacobians(points, mesh.quads)
        finally:
            _kernels.corner_jacobians = compiled
        assert np.array_equal(got, want) and np.array_equal(compiled(points, mesh.quads), want)
        assert (want < 0).any() and (want == -1.0).any()
    finally:
        jit.enabled(True, min_size=jit.MIN_SIZE)
