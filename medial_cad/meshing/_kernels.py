"""Optional compiled kernels for :mod:`.smoothing` (numba).

Each kernel (in :mod:`._numba_kernels`) does the same floating-point
operations in the same order as the numpy code it stands in for, so the
results are bit-identical. :func:`load`, called before each use, imports
them the first time (so importing the package does not import numba); when
numba is missing, or ``MEDIAL_CAD_NUMBA=0`` is set, they stay None and the
numpy code runs.
"""

from __future__ import annotations

import os

__all__ = ["load", "polish_sweeps", "corner_energy", "laplace_sweeps", "greedy_colours"]

polish_sweeps = corner_energy = laplace_sweeps = greedy_colours = None
_loaded = False


def load() -> None:
    global _loaded, polish_sweeps, corner_energy, laplace_sweeps, greedy_colours
    if _loaded:
        return
    _loaded = True
    if os.environ.get("MEDIAL_CAD_NUMBA", "1") == "0":
        return
    try:
        from . import _numba_kernels as k
    except ImportError:  # pragma: no cover - numba is optional
        return
    polish_sweeps, corner_energy = k._polish_sweeps, k._corner_energy
    laplace_sweeps, greedy_colours = k._laplace_sweeps, k._greedy_colours
