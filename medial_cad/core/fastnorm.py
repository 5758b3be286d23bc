"""``np.linalg.norm(x, axis=k)`` of float arrays without its dispatch.

For one axis and the default order numpy computes the norm as
``sqrt(add.reduce((x.conj() * x).real, axis))``; on real float64 arrays
that is ``sqrt(add.reduce(x * x, axis))``, the same ufuncs on the same
values, so the result is the same bit for bit on any machine (unlike the
whole-array norm, which is a BLAS dot). Other inputs go to numpy itself.
"""

from __future__ import annotations

import numpy as np

__all__ = ["row_norms"]

_SQRT, _ADD = np.sqrt, np.add.reduce


def row_norms(x, axis: int = 1) -> np.ndarray:
    """``np.linalg.norm(x, axis=axis)``."""
    if type(x) is not np.ndarray or x.dtype != np.float64:
        return np.linalg.norm(x, axis=axis)
    return _SQRT(_ADD(x * x, axis=axis))
