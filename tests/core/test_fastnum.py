"""core.fastnum's helpers are numpy's calls bit for bit."""

import numpy as np

from medial_cad.core.fastnum import linspace, linspace_at, norm_is_sqrt, row_norms


def test_linspace_is_numpys():
    rng = np.random.default_rng(5)
    for _ in range(2000):
        a, b = rng.normal(size=2) * 10.0 ** rng.integers(-6, 6, size=2)
        a = 0.0 if rng.random() < 0.2 else a
        b = a if rng.random() < 0.1 else b
        n = int(rng.integers(1, 200))
        assert np.array_equal(linspace(a, b, n), np.linspace(a, b, n))
    for n in (1, 2, 3, 65, 129):
        assert np.array_equal(linspace(0, 1, n), np.linspace(0, 1, n))


def test_row_norms_of_pairs_are_numpys():
    rng = np.random.default_rng(6)
    v = rng.normal(size=(5000, 2)) * 10.0 ** rng.integers(-8, 8, size=(5000, 1))
    assert np.array_equal(row_norms(v), np.linalg.norm(v, axis=1))


def test_linspace_at_is_numpys_element():
    rng = np.random.default_rng(8)
    for _ in range(300):
        a, b = rng.normal(size=2) * 10.0 ** rng.integers(-6, 6, size=2)
        a = 0.0 if rng.random() < 0.3 else a
        b = a if rng.random() < 0.1 else b
        n = int(rng.integers(1, 130))
        want = np.linspace(a, b, n)
        assert all(linspace_at(a, b, n, k) == want[k] for k in range(n))


def test_norm_probe_agrees_with_numpy_where_it_says_so():
    if not norm_is_sqrt():
        return  # callers use np.linalg.norm on this machine
    v = np.random.default_rng(9).normal(size=(2000, 2))
    assert all(float(np.linalg.norm(x)) == float(r) for x, r in zip(v, row_norms(v)))


def test_grid_is_linspace():
    from medial_cad.core.fastnum import grid

    for start, stop in ((0.0, 1.0), (-0.0, 1.0), (0.25, 3.5), (1.0, 0.0)):
        for num in (1, 2, 17, 33, 513):
            for _ in range(2):  # made, then kept
                got = grid(start, stop, num)
                assert got.tobytes() == np.linspace(start, stop, num).tobytes()
    assert not grid(0.0, 1.0, 17).flags.writeable
