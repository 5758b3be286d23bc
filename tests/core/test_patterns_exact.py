"""corner_pattern's float path gives what its numpy path gives."""

import math

import numpy as np

from medial_cad.core import patterns


def _numpy_pattern(angle):
    x = np.asarray(angle, dtype=float) / (math.pi / 2)
    low, high = np.floor(x + 0.5 - patterns._HALF_TIE), np.floor(x + 0.5 + patterns._HALF_TIE)
    n = np.where(np.abs(low - 2) <= np.abs(high - 2), low, high)
    return np.clip(n, 1, 4).astype(np.int64)


def test_small_pattern_matches_numpy():
    rng = np.random.default_rng(8)
    q = math.pi / 2
    ties = np.array([k * q / 2 for k in range(-2, 20)])
    for _ in range(400):
        n = int(rng.integers(0, 12))
        a = np.concatenate([rng.uniform(-1, 8, n), rng.choice(ties, 3) + rng.normal(0, 1e-6, 3) * q,
                            rng.choice(ties, 2)])
        got = patterns.corner_pattern(a)
        assert got.dtype == np.int64 and got.tolist() == _numpy_pattern(a).tolist()
    a = np.array([1.0, np.inf, 2.0])
    assert patterns.corner_pattern(a).tolist() == _numpy_pattern(a).tolist()
