"""Transfinite interpolation and guarded smoothing on known cases."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from medial_cad.meshing.relaxation import relax
from medial_cad.meshing.smoothing import corner_jacobians, polish, smooth
from medial_cad.meshing.tfi import transfinite


def _square_sides(xb, yl):
    bottom = np.column_stack([xb, np.zeros_like(xb)])
    top = np.column_stack([xb, np.ones_like(xb)])
    left = np.column_stack([np.zeros_like(yl), yl])
    right = np.column_stack([np.ones_like(yl), yl])
    return bottom, right, top, left


def test_square_with_graded_sides_is_the_tensor_grid():
    xb = np.array([0.0, 0.1, 0.3, 0.6, 1.0])
    yl = np.array([0.0, 0.5, 1.0])
    grid = transfinite(*_square_sides(xb, yl))
    assert grid.shape == (5, 3, 2)
    np.testing.assert_allclose(grid[..., 0], np.repeat(xb[:, None], 3, axis=1), atol=1e-14)
    np.testing.assert_allclose(grid[..., 1], np.repeat(yl[None, :], 5, axis=0), atol=1e-14)


def test_curved_side_is_kept_exactly():
    t = np.linspace(0, 1, 9)
    bottom = np.column_stack([t, -0.2 * np.sin(np.pi * t)])
    bottom[-1, 1] = 0.0  # the corner the right side starts from
    top = np.column_stack([t, np.ones_like(t)])
    s = np.linspace(0, 1, 4)
    left, right = np.column_stack([np.zeros_like(s), s]), np.column_stack([np.ones_like(s), s])
    grid = transfinite(bottom, right, top, left)
    np.testing.assert_array_equal(grid[:, 0], bottom)
    assert np.all(corner_jacobians(grid.reshape(-1, 2), _quads(9, 4)) > 0)


def _quads(ni1, nj1):
    idx = np.arange(ni1 * nj1).reshape(ni1, nj1)
    return np.stack([idx[:-1, :-1], idx[1:, :-1], idx[1:, 1:], idx[:-1, 1:]], axis=-1).reshape(-1, 4)


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 2 ** 32 - 1), st.floats(0.05, 0.45))
def test_smoothing_never_inverts_and_never_drops_below_its_floor(seed, amplitude):
    rng = np.random.default_rng(seed)
    n = 8
    x, y = np.meshgrid(np.linspace(0, 1, n), np.linspace(0, 1, n), indexing="ij")
    points = np.column_stack([x.ravel(), y.ravel()])
    quads = _quads(n, n)
    fixed = np.zeros(len(points), dtype=bool)
    fixed[np.r_[0:n, n * (n - 1):n * n, ::n][:0]] = True
    border = (x.ravel() == 0) | (x.ravel() == 1) | (y.ravel() == 0) | (y.ravel() == 1)
    fixed |= border
    jitter = points + amplitude / (n - 1) * rng.uniform(-1, 1, points.shape) * ~border[:, None]
    before = corner_jacobians(jitter, quads).min(axis=1)
    after_points = smooth(jitter, quads, fixed, sweeps=20)
    after = corner_jacobians(after_points, quads).min(axis=1)
    np.testing.assert_array_equal(after_points[border], jitter[border])
    assert np.all(after >= np.minimum(before, 0.2) - 1e-12)
    if before.min() > 0:
        assert after.min() > 0
    assert after.mean() >= before.mean() - 1e-12  # it does smooth


def _jittered_grid(seed, amplitude, n=8):
    rng = np.random.default_rng(seed)
    x, y = np.meshgrid(np.linspace(0, 1, n), np.linspace(0, 1, n), indexing="ij")
    points = np.column_stack([x.ravel(), y.ravel()])
    border = (x.ravel() == 0) | (x.ravel() == 1) | (y.ravel() == 0) | (y.ravel() == 1)
    jitter = points + amplitude / (n - 1) * rng.uniform(-1, 1, points.shape) * ~border[:, None]
    return jitter, _quads(n, n), border


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 2 ** 32 - 1), st.floats(0.05, 0.45))
def test_polish_never_lowers_the_worst_corner_nor_moves_fixed_nodes(seed, amplitude):
    points, quads, border = _jittered_grid(seed, amplitude)
    before = corner_jacobians(points, quads)
    after_points = polish(points, quads, ~border)
    after = corner_jacobians(after_points, quads)
    np.testing.assert_array_equal(after_points[border], points[border])
    assert after.min() >= before.min() - 1e-12
    if before.min() < 0.9:
        assert after.min() > before.min()  # it does raise it


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 2 ** 32 - 1), st.floats(0.05, 0.45))
def test_relax_straightens_a_jittered_grid(seed, amplitude):
    points, quads, border = _jittered_grid(seed, amplitude)
    before = corner_jacobians(points, quads)
    after_points = relax(points, quads, ~border)
    after = corner_jacobians(after_points, quads)
    np.testing.assert_array_equal(after_points[border], points[border])
    assert after.min() > 0.99 and after.mean() >= before.mean()  # the grid comes back


def test_relax_leaves_a_perfect_grid_exactly():
    n = 6
    x, y = np.meshgrid(np.linspace(0, 2, n), np.linspace(0, 1, n), indexing="ij")
    points = np.column_stack([x.ravel(), y.ravel()])
    border = (x.ravel() == 0) | (x.ravel() == 2) | (y.ravel() == 0) | (y.ravel() == 1)
    np.testing.assert_allclose(relax(points, _quads(n, n), ~border), points, atol=1e-12)


def test_polish_gives_a_valence_3_node_120_degree_corners():
    # a regular hexagon as three quads round its centre, the centre pulled off
    hexagon = np.column_stack([np.cos(np.arange(6) * np.pi / 3), np.sin(np.arange(6) * np.pi / 3)])
    points = np.vstack([hexagon, [[0.25, -0.1]]])
    quads = np.array([[6, 0, 1, 2], [6, 2, 3, 4], [6, 4, 5, 0]])
    movable = np.arange(7) == 6
    assert corner_jacobians(points, quads).min() < 0.8
    out = polish(points, quads, movable)
    assert corner_jacobians(out, quads).min() == pytest.approx(np.sqrt(3) / 2, abs=1e-3)
    np.testing.assert_allclose(out[6], [0, 0], atol=1e-2)
