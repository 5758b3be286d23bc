"""Several :meth:`Boundary.closest_among` queries in one ``closest_near`` call.

``b.closest_among(point, curves, params)`` searches each hint with its own
one-row ``closest_near`` call and keeps the nearest (the first on ties).
For lines and circular arcs every row of ``closest_near`` is computed on
its own: closed-form arithmetic, ``np.where`` selections and per-row
``clip``, the slide onto a smooth neighbour decided row by row (a row that
does not move is left as it was, however many rounds the others take).
So one call with all the hints as rows gives each hint the same foot,
curve and parameter as its own call — provided the transcendental ufuncs
(``arctan2``, ``cos``, ``sin``) give an element the same bits whatever the
length of the array it is in, which SIMD loops need not guarantee: a probe
checks that once (:func:`_ufuncs_row_independent`), and faces with other
curves (ellipses, NURBS: iterative searches over all their rows), or a
machine where the probe fails, take ``closest_among`` itself.
"""

from __future__ import annotations

import functools

import numpy as np

__all__ = ["closest_among_many"]


@functools.lru_cache(maxsize=None)
def _ufuncs_row_independent() -> bool:
    """Whether arctan2, cos and sin give each element the same bits in an
    array of any length (1 to 9, at various offsets) as in a longer one."""
    k = np.arange(96, dtype=float)
    x = ((k * 0.7390851332151607) % 1.0 * 16.0 - 8.0) * np.array([1e-6, 1e-2, 1.0, 1e2])[np.arange(96) % 4]
    y = (k * 0.5772156649015329) % 1.0 * 16.0 - 8.0
    cases = ((np.cos, (x,)), (np.sin, (x,)), (np.arctan2, (y, x)))
    for f, args in cases:
        whole = f(*args).view(np.int64)
        for n in (1, 2, 3, 4, 5, 8):
            for start in range(0, 30, 7):
                part = f(*(a[start:start + n].copy() for a in args)).view(np.int64)
                if not np.array_equal(part, whole[start:start + n]):
                    return False
    return True


def _batchable(b) -> bool:
    return len(b.curve_table.others) == 0 and _ufuncs_row_independent()


def closest_among_many(b, point, hints) -> list:
    """``[b.closest_among(point, curves, params) for curves, params in hints]``
    (without ``across_concave``), with one ``closest_near`` call for all
    the hints where that is the same (see the module docstring)."""
    if not _batchable(b):
        return [b.closest_among(point, c, t) for c, t in hints]
    p = np.asarray(point, dtype=float).reshape(1, 2)
    curves = [np.atleast_1d(c) for c, _ in hints]
    params = [np.atleast_1d(t) for _, t in hints]
    sizes = [len(c) for c in curves]
    if any(len(c) != len(t) for c, t in zip(curves, params)):
        return [b.closest_among(point, c, t) for c, t in hints]  # zip's truncation: leave it to closest_among
    # each hint as closest_among hands it over: [c] -> int64, [t] -> float
    crv_in = np.array([c for cs in curves for c in cs], dtype=np.int64)
    par_in = np.array([np.asarray([t], dtype=float)[0] for ts in params for t in ts], dtype=float)
    if not len(crv_in):
        return [None for _ in hints]
    foot, crv, par = b.closest_near(np.repeat(p, len(crv_in), axis=0), crv_in, par_in)
    out, k = [], 0
    for n in sizes:
        best = None
        for r in range(k, k + n):
            dist = float(np.linalg.norm(foot[r] - p[0]))
            if best is None or dist < best[3]:
                best = (foot[r], int(crv[r]), float(par[r]), dist)
        out.append(best)
        k += n
    return out
