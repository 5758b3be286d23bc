"""numpy's own arithmetic for a few calls made on many tiny arrays, without
their per-call dispatch: the same floating-point operations in the same
order, so the results are numpy's bit for bit (tests/core/test_fastnum.py).
Stages 1–6 call these hundreds of times a face.
"""

from __future__ import annotations

import functools
import math

import numpy as np

__all__ = ["linspace", "grid", "linspace_at", "row_norms", "norm_is_sqrt"]

_SQRT, _ADD = np.sqrt, np.add.reduce


def linspace(start, stop, num: int) -> np.ndarray:
    """``np.linspace(start, stop, num)`` for real scalars: numpy's steps
    (``arange(num) * ((stop − start) / (num − 1)) + start``, the last point
    set to ``stop``; where the step underflows to 0, ``arange / (num − 1) ·
    (stop − start) + start``)."""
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


_GRIDS: dict = {}


def grid(start, stop, num: int) -> np.ndarray:
    """:func:`linspace` ``(start, stop, num)``, for callers that do not write
    to it: on [0, 1] (a line's or an arc's parameter range; a start of −0.0
    gives the same points) one read-only array per ``num``, made once."""
    if start == 0.0 and stop == 1.0:
        g = _GRIDS.get(num)
        if g is None:
            g = _GRIDS[num] = linspace(0.0, 1.0, num)
            g.flags.writeable = False
        return g
    return linspace(start, stop, num)


def linspace_at(start, stop, num: int, k: int) -> float:
    """``np.linspace(start, stop, num)[k]`` (0 <= k < num) on floats: the
    same steps as :func:`linspace` for the one element."""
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


def row_norms(x, axis: int = 1) -> np.ndarray:
    """``np.linalg.norm(x, axis=axis)``: for one axis and the default order
    numpy computes ``sqrt(add.reduce(x * x, axis))`` on real float64 arrays
    (the same ufuncs on the same values on any machine, unlike the
    whole-array norm, which is a BLAS dot); other inputs go to numpy."""
    if type(x) is not np.ndarray or x.dtype != np.float64:
        return np.linalg.norm(x, axis=axis)
    return _SQRT(_ADD(x * x, axis=axis))


@functools.lru_cache(maxsize=None)
def norm_is_sqrt() -> bool:
    """Whether ``np.linalg.norm`` of a 2-vector is √(x² + y²) bit for bit here.
    It is a BLAS dot product, which some CPUs' kernels may sum with a fused
    multiply-add; where this probe finds that, callers use numpy's norm."""
    rng = np.random.default_rng(7)
    vectors = rng.standard_normal((400, 2)) * rng.uniform(1e-3, 1e3, (400, 1))
    return all(math.sqrt(x * x + y * y) == float(np.linalg.norm(v)) for v, (x, y) in zip(vectors, vectors.tolist()))
