"""Small numeric helpers for the mesh stage: the same floating-point
operations, in the same order, as the numpy calls they replace, without
their per-call overhead (they run on hundreds of tiny arrays per mesh)."""

from __future__ import annotations

import numpy as np

__all__ = ["linspace", "row_norm"]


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


def row_norm(v: np.ndarray) -> np.ndarray:
    """``np.linalg.norm(v, axis=1)`` of a (k, 2) float array, bit for bit:
    numpy reduces the squares along the axis (``x² + y²``, then the root)."""
    return np.sqrt(v[:, 0] * v[:, 0] + v[:, 1] * v[:, 1])
