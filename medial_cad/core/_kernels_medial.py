"""Numba kernels of stage 2's graph steps (see :mod:`.jit`). Imported only
through :func:`.jit.kernels`."""

from __future__ import annotations

import numba
import numpy as np

__all__ = ["next_rows", "monotone_bad"]

_jit = numba.njit(cache=True, nogil=True, error_model="numpy")


@_jit
def next_rows(rows, state, group, n_groups):
    """The rows whose group has a row with state 1 (refine_edges' loop)."""
    going = np.zeros(n_groups, dtype=np.bool_)
    for i in range(len(rows)):
        if state[i] == 1:
            going[group[rows[i]]] = True
    n = 0
    for i in range(len(rows)):
        if going[group[rows[i]]]:
            n += 1
    out = np.empty(n, dtype=np.int64)
    n = 0
    for i in range(len(rows)):
        if going[group[rows[i]]]:
            out[n] = rows[i]
            n += 1
    return out


@_jit
def monotone_bad(sl, sr, ll, lr, lengths, tol, offsets):
    """medial_refine.monotone's test: (E,) whether some step inside edge e
    (points offsets[e]:offsets[e + 1]) breaks the order of its touching
    points (arclengths sl, sr on loops ll, lr)."""
    n_e = len(offsets) - 1
    bad = np.zeros(n_e, dtype=np.bool_)
    for e in range(n_e):
        for i in range(offsets[e], offsets[e + 1] - 1):
            j = i + 1
            len_l, len_r = lengths[ll[i]], lengths[lr[i]]
            back_l = (sl[i] - sl[j] + tol) % len_l - tol  # as np.mod
            fwd_r = (sr[j] - sr[i] + tol) % len_r - tol
            if not (ll[i] == ll[j] and lr[i] == lr[j] and back_l <= len_l / 2 and fwd_r <= len_r / 2):
                bad[e] = True
                break
    return bad
