"""Optional compiled kernels for the per-point loops of stages 1 to 4.

The kernels (:mod:`._kernels_sampling`, :mod:`._kernels_curves`,
:mod:`._kernels_build`, :mod:`._kernels_medial` for the boundary and the
medial axis; :mod:`._kernels_rays`, :mod:`._kernels_pieces`,
:mod:`._kernels_blocks` for the decomposition's rays and blocks) are numba
functions that do in one pass over
the points what a few dozen numpy operations do in the modules that call
them, with the same arithmetic in the same order: the numpy code stays
the reference and the fallback, and the results agree with it to rounding
(sin, cos and atan2 may come from another libm).

They are used when numba imports (the optional extra ``fast``) and the
environment variable ``MEDIAL_CAD_NUMBA`` is not ``0``, for calls on at
least :data:`MIN_SIZE` points (below that numpy's fixed costs are small and
importing numba, about a third of a second a process with the compiled code
cached, is not worth it), and for every call once one has: numba is
imported on the first such call, not with the package. Compiled code is cached on disk (``cache=True``), so only the first
run on a machine pays for compiling (seconds).
"""

from __future__ import annotations

import os

__all__ = ["kernels", "enabled"]

#: the fewest points (queries, pairs, triangles) a call hands to the kernels
MIN_SIZE = 5000

_STATE: dict = {"min": MIN_SIZE}


def kernels(size: int | None = None):
    """The kernels as a namespace (attributes are the numba functions), or
    None when numba is missing or disabled, or when ``size`` is below the
    smallest worth importing numba for and it is not imported yet."""
    if size is not None and size < _STATE["min"] and _STATE.get("k") is None:
        return None  # (once numba is in, every call uses it)
    if "k" not in _STATE:
        _STATE["k"] = _load() if os.environ.get("MEDIAL_CAD_NUMBA", "1") != "0" else None
    return _STATE["k"]


def enabled(flag: bool | None = None, min_size: int | None = None) -> bool:
    """Whether the kernels are used; with ``flag`` switch them on or off
    (on only takes effect where numba imports), with ``min_size`` set the
    fewest points a call hands them."""
    if min_size is not None:
        _STATE["min"] = int(min_size)
    if flag is not None:
        _STATE["k"] = _load() if flag else None
    return kernels() is not None


def _load():
    import types

    try:
        from . import (_kernels_blocks, _kernels_build, _kernels_curves, _kernels_medial, _kernels_pieces,
                       _kernels_rays, _kernels_sampling)
    except Exception:  # numba missing, or broken against this numpy
        return None
    ns = types.SimpleNamespace()
    for mod in (_kernels_blocks, _kernels_build, _kernels_curves, _kernels_medial, _kernels_pieces, _kernels_rays,
                _kernels_sampling):
        for name in mod.__all__:
            setattr(ns, name, getattr(mod, name))
    return ns
