"""Shortcuts of stages 1-3 against the code they replace, bit for bit:
sampling._crowded_fallback's scan (_kernels_sampling.nearest_thickness)
against the KD-tree query it replaces."""

import numpy as np
import pytest
from scipy.spatial import cKDTree

from medial_cad.core import jit, sampling, shapes
from medial_cad.core.boundary import Boundary
from medial_cad.core.geometry import Line

pytest.importorskip("numba")


def _paper(name):
    return next(s for s in shapes.paper_set() if s.name == name)


@pytest.fixture
def kernels():
    before = jit.kernels() is not None
    jit.enabled(True)
    yield jit.kernels()
    jit.enabled(before)


def _crowded_reference(b, rows, reach, thick):
    """sampling._crowded_fallback before the kernel: the KD-tree's NEIGHBOURS nearest."""
    k = min(len(b.points), sampling.NEIGHBOURS)
    dist, idx = cKDTree(b.points).query(b.points[rows], k=k)
    dist, idx = dist.reshape(len(rows), k), idx.reshape(len(rows), k)
    far = sampling._far(b, np.repeat(rows, k), idx.ravel(), dist.ravel(), b.corner_counts()).reshape(len(rows), k)
    near = np.where(far, dist, np.inf).min(axis=1)
    out = thick.copy()
    out[rows] = np.where(near < reach[rows], near, np.inf)
    return out


def _kernel(K, b, rows, reach, thick):
    x, y = np.ascontiguousarray(b.points[:, 0]), np.ascontiguousarray(b.points[:, 1])
    cc = b.corner_counts()
    got = thick.copy()
    ok = K.nearest_thickness(rows, min(len(x), sampling.NEIGHBOURS), x, y, reach, got, b.loop, b.arclength,
                             b.loop_lengths, b.loop_offsets, cc[0], cc[1], b.is_corner, b.convex_mask)
    return ok, got


def test_kd_probe_holds_here():
    assert sampling._kd_is_sqrt()


@pytest.mark.parametrize("name", ["two_element_aerofoil", "plate_with_holes", "pinched_rectangle", "annulus",
                                  "l_shape", "indents", "ellipse"])
def test_nearest_thickness_matches_kd_tree(kernels, name):
    b = _paper(name).boundary()
    rng = np.random.default_rng(13)
    answered = 0
    for _ in range(40):
        rows = np.sort(rng.choice(len(b.points), size=rng.integers(1, 4), replace=False))
        reach = b.diagonal * 10 ** rng.uniform(-3, 0, len(b.points))
        thick = np.where(rng.uniform(size=len(b.points)) < 0.5, np.inf, rng.uniform(size=len(b.points)))
        ok, got = _kernel(kernels, b, rows, reach, thick)
        if ok:  # (else a tie at the cut: see below)
            answered += 1
            np.testing.assert_array_equal(got, _crowded_reference(b, rows, reach, thick))
        else:
            np.testing.assert_array_equal(got, thick)
    assert answered >= 10


def test_nearest_thickness_declines_ties_at_the_cut(kernels):
    # a square's samples moved onto the integers: from a side's middle
    # sample the 16th and 17th nearest are equally far
    outer = (Line([0.0, 0.0], [10.0, 0.0]), Line([10.0, 0.0], [10.0, 10.0]), Line([10.0, 10.0], [0.0, 10.0]),
             Line([0.0, 10.0], [0.0, 0.0]))
    b = Boundary.from_loops(outer, [], spacing=1.0)
    x, y = np.round(b.points[:, 0]), np.round(b.points[:, 1])
    s2 = np.sort((x - x[5]) ** 2 + (y - y[5]) ** 2)
    assert s2[sampling.NEIGHBOURS - 1] == s2[sampling.NEIGHBOURS]
    thick = np.full(len(x), 7.0)
    cc = b.corner_counts()
    ok = kernels.nearest_thickness(np.array([3, 5]), sampling.NEIGHBOURS, x, y, np.full(len(x), 100.0), thick,
                                   b.loop, b.arclength, b.loop_lengths, b.loop_offsets, cc[0], cc[1], b.is_corner,
                                   b.convex_mask)
    assert not ok and np.all(thick == 7.0)


@pytest.mark.parametrize("name", ["two_element_aerofoil", "pinched_rectangle"])
def test_crowded_fallback_same_with_and_without_kernels(name):
    b = _paper(name).boundary()
    rng = np.random.default_rng(2)
    reach = b.diagonal * 10 ** rng.uniform(-2, -0.5, len(b.points))
    crowded = rng.uniform(size=len(b.points)) < 0.2
    thick = np.full(len(b.points), np.inf)
    before = jit.kernels() is not None
    try:
        jit.enabled(False)
        ref = sampling._crowded_fallback(b, crowded, reach, thick.copy(), b.corner_counts())
        jit.enabled(True)
        got = sampling._crowded_fallback(b, crowded, reach, thick.copy(), b.corner_counts())
    finally:
        jit.enabled(before)
    np.testing.assert_array_equal(got, ref)
    np.testing.assert_array_equal(got, _crowded_reference(b, np.nonzero(crowded)[0], reach, thick))
