"""Optional compiled kernels for the per-point loops of stages 1 and 2.

The kernels (:mod:`._kernels_curves`, :mod:`._kernels_medial`,
:mod:`._kernels_sampling`) are numba functions that do in one pass over
the points what a few dozen numpy operations do in the modules that call
them, with the same arithmetic in the same order: the numpy code stays
the reference and the fallback, and the results agree with it to rounding
(sin, cos and atan2 may come from another libm).

They are used when numba imports (the optional extra ``fast``) and the
environment variable ``MEDIAL_CAD_NUMBA`` is not ``0``; numba is imported
on the first call of :func:`kernels`, not with the package. Compiled code
is cached on disk (``cache=True``), so only the first run on a machine pays
for compiling.
"""

from __future__ import annotations

import os

__all__ = ["kernels", "enabled"]

_STATE: dict = {}


def kernels():
    """The kernels as a namespace (attributes are the numba functions), or
    None when numba is missing or disabled."""
    if "k" not in _STATE:
        _STATE["k"] = _load() if os.environ.get("MEDIAL_CAD_NUMBA", "1") != "0" else None
    return _STATE["k"]


def enabled(flag: bool | None = None) -> bool:
    """Whether the kernels are used; with ``flag`` switch them on or off
    (on only takes effect where numba imports)."""
    if flag is not None:
        _STATE["k"] = _load() if flag else None
    return kernels() is not None


def _load():
    import types

    try:
        from . import _kernels_curves, _kernels_medial, _kernels_sampling
    except Exception:  # numba missing, or broken against this numpy
        return None
    ns = types.SimpleNamespace()
    for mod in (_kernels_curves, _kernels_medial, _kernels_sampling):
        for name in mod.__all__:
            setattr(ns, name, getattr(mod, name))
    return ns
