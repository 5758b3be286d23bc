"""Numba kernels of stage 1 (see :mod:`.jit`). Imported only through
:func:`.jit.kernels`."""

from __future__ import annotations

import numba  # noqa: F401

__all__: list = []
