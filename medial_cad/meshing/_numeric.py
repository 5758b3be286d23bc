"""Small numeric helpers for the mesh stage: the same floating-point
operations, in the same order, as the numpy calls they replace, without
their per-call overhead (they run on hundreds of tiny arrays per mesh)."""

from __future__ import annotations

import functools
import math

import numpy as np

__all__ = ["linspace", "linspace_at", "row_norm", "norm_is_sqrt"]


def linspace(start, stop, num: int) -> np.ndarray:
    """``np.linspace(start, stop, num)`` for float scalars, bit for bit: the
    steps of numpy's own code (``arange(num) * ((stop − start) / (num − 1))
    + start``, the last point set to ``stop``)."""
    start, stop, num = float(start), float(stop), int(num)
    div = num - 1
    delta = stop - start
    y = np.arange(0, num, dtype=float)
    if div > 0:
        step = delta / div
        if step == 0:
            y /= div
            y *= delta
        else:
            y *= step
    else:
        y = y * delta
    y += start
    if num > 1:
        y[-1] = stop
    return y


def linspace_at(start, stop, num: int, k: int) -> float:
    """``np.linspace(start, stop, num)[k]`` (0 <= k < num) on floats, bit for
    bit: the same steps as :func:`linspace` for the one element."""
    start, stop, num, k = float(start), float(stop), int(num), int(k)
    div = num - 1
    delta = stop - start
    if div > 0:
        step = delta / div
        y = (k / div) * delta if step == 0 else k * step
    else:
        y = k * delta
    y = y + start
    if num > 1 and k == num - 1:
        y = stop
    return y


@functools.lru_cache(maxsize=None)
def norm_is_sqrt() -> bool:
    """Whether ``np.linalg.norm`` of a 2-vector is √(x² + y²) bit for bit here.
    It is a BLAS dot product, which some CPUs' kernels may sum with a fused
    multiply-add; where a probe finds that, callers use numpy's norm."""
    rng = np.random.default_rng(7)
    vectors = rng.standard_normal((400, 2)) * rng.uniform(1e-3, 1e3, (400, 1))
    return all(math.sqrt(x * x + y * y) == float(np.linalg.norm(v)) for v, (x, y) in zip(vectors, vectors.tolist()))


def row_norm(v: np.ndarray) -> np.ndarray:
    """``np.linalg.norm(v, axis=1)`` of a (k, 2) float array, bit for bit:
    numpy reduces the squares along the axis (``x² + y²``, then the root)."""
    return np.sqrt(v[:, 0] * v[:, 0] + v[:, 1] * v[:, 1])
