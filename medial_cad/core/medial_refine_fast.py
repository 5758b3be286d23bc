""":func:`.medial_refine.refine_edges` with the compiled kernels of
:mod:`.jit`: the same iteration, each step one pass over the points; the
queries the kernels leave (curve ends, kinked joins, curves other than
lines and arcs) are answered by the numpy functions of
:mod:`.medial_refine`, as there."""

from __future__ import annotations

import numpy as np

__all__ = ["refine_edges"]


def refine_edges(K, b, c, left, right, group, n_groups):
    """:func:`.medial_refine.refine_edges` with the kernels ``K``."""
    from .medial_refine import _hint_free

    tol = 1e-13 * b.diagonal
    kind, G = b.curve_table.packed
    kink = b._kink_ends
    sc = b.curve
    group = np.ascontiguousarray(group, dtype=np.int64)
    two_l = ~_hint_free(b, left[:, 0], left[:, 1])
    two_r = ~_hint_free(b, right[:, 0], right[:, 1])
    # hints: left, right, second left, second right (-1 where the two agree)
    H = np.column_stack([left[:, 0], right[:, 0], np.where(two_l, left[:, 1], -1),
                         np.where(two_r, right[:, 1], -1)]).astype(np.int64)
    cx, cy = c[:, 0].copy(), c[:, 1].copy()
    rows = np.arange(len(c))
    for _ in range(8):
        if len(rows) == 0:
            break
        state = K.newton_pass(cx, cy, rows, H, sc, kind, G, kink, tol)
        slow = np.nonzero(state < 0)[0]
        if len(slow):
            state[slow] = _slow_steps(K, b, cx, cy, rows[slow], H, tol)
        rows = K.next_rows(rows, state, group, n_groups)
    F, C, P, D, U, slow = K.project_pick(cx, cy, H, sc, b.param, kind, G, kink)
    slow = np.nonzero(slow)[0]
    if len(slow):
        for x, y in zip((F, C, P, D, U), _slow_project(K, b, cx[slow], cy[slow], H[slow])):
            x[:, slow] = y
    angle = np.arccos(np.clip(U[0, :, 0] * U[1, :, 0] + U[0, :, 1] * U[1, :, 1], -1.0, 1.0))
    left, right = ((F[s], C[s], P[s]) for s in (0, 1))
    return np.column_stack([cx, cy]), 0.5 * (D[0] + D[1]), angle, left, right


def _slow_steps(K, b, cx, cy, rows, H, tol):
    """Newton steps of ``rows`` whose signed distances need the numpy code."""
    from .medial_refine import distances

    kind, G = b.curve_table.packed
    D, UX, UY, S, slow = K.signed_distances(cx, cy, rows, H, b.curve, kind, G, b._kink_ends)
    i, j = np.nonzero(slow)
    r = rows[i]
    packed = b.curve_table.nurbs_packed if len(b.curve_table.others) else None
    if packed is not None:  # lines and NURBS: the numpy distances in one kernel pass
        D[i, j], UX[i, j], UY[i, j], S[i, j] = _nurbs_signed_distances(b, packed, cx[r], cy[r], H[r, j])
    else:
        d, u, s = distances(b, np.column_stack([cx[r], cy[r]]), H[r, j], signed=True)
        D[i, j], UX[i, j], UY[i, j], S[i, j] = d, u[:, 0], u[:, 1], s
    return K.newton_apply(cx, cy, rows, D, UX, UY, S, H, tol)


def _nurbs_signed_distances(b, packed, x, y, samples):
    """medial_refine.distances(b, (x, y), samples, signed=True) on a face of
    lines and NURBS curves (:func:`._kernels_nurbs.signed_distances`, the
    same arithmetic): distance, unit x, unit y, side."""
    from . import _kernels_nurbs

    table = b.curve_table
    kind, G = table.packed
    prev_c, next_c = b._curve_neighbours
    return _kernels_nurbs.signed_distances(
        np.ascontiguousarray(x), np.ascontiguousarray(y), np.ascontiguousarray(samples, dtype=np.int64), b.curve,
        b.param, b.diagonal, kind, G, table.t0, table.t1, *packed, prev_c, next_c,
        b._smooth_start | b._concave_start, b._kinked_start, b._kink_ends)


def _slow_project(K, b, cx, cy, H):
    """project_pick's results for points whose projections need the numpy code."""
    from .medial_refine import project

    kind, G = b.curve_table.packed
    FX, FY, T, D, UX, UY, slow = K.project_hints(cx, cy, H, b.curve, b.param, kind, G, b._kink_ends)
    C = b.curve[np.maximum(H, 0)]
    i, j = np.nonzero(slow)
    foot, crv, par, d, u = project(b, np.column_stack([cx[i], cy[i]]), H[i, j])
    FX[i, j], FY[i, j], C[i, j], T[i, j], D[i, j] = foot[:, 0], foot[:, 1], crv, par, d
    UX[i, j], UY[i, j] = u[:, 0], u[:, 1]
    k = np.arange(len(H))
    out = [np.empty((2, len(H), 2)), np.empty((2, len(H)), np.int64), np.empty((2, len(H))),
           np.empty((2, len(H))), np.empty((2, len(H), 2))]
    for side in (0, 1):
        second = (H[:, side + 2] >= 0) & (D[k, side + 2] < D[k, side])
        jj = np.where(second, side + 2, side)
        out[0][side] = np.column_stack([FX[k, jj], FY[k, jj]])
        out[1][side], out[2][side], out[3][side] = C[k, jj], T[k, jj], D[k, jj]
        out[4][side] = np.column_stack([UX[k, jj], UY[k, jj]])
    return out
