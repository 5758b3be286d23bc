"""Queries on a :class:`~medial_cad.core.boundary.Boundary`'s exact curves
for many points at once: closest points that slide across smooth joins,
and the position of boundary points along their loop. The Boundary's
``closest_near`` and ``locate`` methods call these."""

from __future__ import annotations

import numpy as np

from . import jit
from .fastnum import row_norms

__all__ = ["closest_near", "locate", "sample_keys"]


def closest_near(b, points, curve, param, across_concave: bool = False) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Closest points on the exact curves to ``points`` (k, 2), each searched
    on its hinted curve from its hinted parameter; a closest point at a
    curve's end where the next curve joins smoothly continues on that curve
    (up to three curves on). With ``across_concave`` a closest point at a
    concave corner is also searched on the curve across the corner, and the
    nearer of the two kept: seen from inside the face, the corner is the
    closest point of the two curves only inside the fan between their
    normals there; and at a smooth join where the tangent turns a little
    (a kink below the corner tolerance) the curve across it is searched
    too, wherever the closest point is, the nearer kept: from inside a
    convex kink both curves have a closest point, neither at the join.
    Returns (foot (k, 2), curve (k,), param (k,))."""
    table = b.curve_table
    points = np.atleast_2d(np.asarray(points, dtype=float))
    curve = np.array(curve, dtype=np.int64, copy=True).reshape(-1)
    K = jit.kernels(len(curve))
    if K is not None:
        if not len(table.others):
            from ._kernels_ellipse import trig_matches_numpy

            if trig_matches_numpy():  # (the kernel's atan2, cos and sin are numpy's)
                return _closest_near_lines_arcs(K, b, points, curve, param, across_concave)
        else:
            packed = table.nurbs_packed
            if packed is not None:
                return _closest_near_nurbs(b, packed, points, curve, param, across_concave)
    param = table.closest(points, curve, np.asarray(param, dtype=float).reshape(-1))
    prev_c, next_c = b._curve_neighbours
    if across_concave:
        kinked = b._kinked_start
        if kinked.any():
            _across_kinks(b, points, curve, param, kinked, prev_c, next_c)
    smooth_start = b._smooth_start
    if across_concave:
        smooth_start = smooth_start | b._concave_start
    t0_all, t1_all = table.t0, table.t1
    for _ in range(3):
        # only points at an end of their curve can move on
        end = np.nonzero((param >= t1_all[curve]) | (param <= t0_all[curve]))[0]
        if len(end) == 0:
            break
        c, t = curve[end], param[end]
        at_end = (t >= t1_all[c]) & smooth_start[next_c[c]]
        at_start = (t <= t0_all[c]) & smooth_start[c]
        moved = at_end | at_start
        if not moved.any():
            break
        rows = end[moved]
        cand = np.where(at_end, next_c[c], prev_c[c])[moved]
        hint = np.where(at_end[moved], t0_all[cand], t1_all[cand])
        p = points[rows]
        t_new = table.closest(p, cand, hint)
        old = table.evaluate(curve[rows], param[rows])
        new = table.evaluate(cand, t_new)
        better = (row_norms(new - p)
                  < row_norms(old - p) - 1e-15 * b.diagonal)
        if not better.any():
            break
        idx = rows[better]
        curve[idx] = cand[better]
        param[idx] = t_new[better]
    return table.evaluate(curve, param), curve, param


def _closest_near_lines_arcs(K, b, points, curve, param, across_concave):
    """:func:`closest_near` on a face of lines and arcs in one kernel pass
    (``project_points`` of :mod:`._kernels_curves`, which mirrors it; without
    ``across_concave`` the smooth starts alone and no kinks)."""
    kind, G = b.curve_table.packed
    prev_c, next_c = b._curve_neighbours
    if across_concave:
        smooth, kinked = b._smooth_start | b._concave_start, b._kinked_start
    else:
        smooth, kinked = b._smooth_start, np.zeros(len(b.curves), dtype=bool)
    F, C, P, _, _ = K.project_points(np.ascontiguousarray(points[:, 0]), np.ascontiguousarray(points[:, 1]), curve,
                                     np.ascontiguousarray(np.asarray(param, dtype=float).reshape(-1)), b.diagonal,
                                     kind, G, prev_c, next_c, smooth, kinked)
    return F, C, P


def _closest_near_nurbs(b, packed, points, curve, param, across_concave):
    """:func:`closest_near` on a face of lines and NURBS curves in one
    kernel pass (:func:`._kernels_nurbs.closest_near`, the same arithmetic)."""
    from . import _kernels_nurbs

    table = b.curve_table
    kind, G = table.packed
    nurbs_of, NI, NF, INNER, ORIGIN, EVERY = packed
    prev_c, next_c = b._curve_neighbours
    smooth = (b._smooth_start | b._concave_start) if across_concave else b._smooth_start
    return _kernels_nurbs.closest_near(
        np.ascontiguousarray(points[:, 0]), np.ascontiguousarray(points[:, 1]), curve,
        np.ascontiguousarray(np.asarray(param, dtype=float).reshape(-1)), 1e-15 * b.diagonal, kind, G,
        table.t0, table.t1, nurbs_of, NI, NF, INNER, ORIGIN, EVERY, prev_c, next_c, smooth, b._kinked_start,
        bool(across_concave))


def _across_kinks(b, points, curve, param, kinked, prev_c, next_c) -> None:
    """Move each closest point (``curve``, ``param``, updated in place) onto
    the curve across a kinked smooth join at either end of its curve where
    that curve is nearer."""
    table = b.curve_table
    for at_start in (True, False):
        rows = np.nonzero(kinked[curve] if at_start else kinked[next_c[curve]])[0]
        if len(rows) == 0:
            continue
        cand = prev_c[curve[rows]] if at_start else next_c[curve[rows]]
        p = points[rows]
        t_new = table.closest(p, cand, table.t1[cand] if at_start else table.t0[cand])
        old = table.evaluate(curve[rows], param[rows])
        new = table.evaluate(cand, t_new)
        better = (row_norms(new - p) < row_norms(old - p) - 1e-15 * b.diagonal)
        curve[rows[better]] = cand[better]
        param[rows[better]] = t_new[better]


def locate(b, curve, param) -> tuple[np.ndarray, np.ndarray]:
    """For points given by curve and parameter: the sample at or before
    each on its curve (its first sample if before all), and the exact
    arclength from the loop's first sample."""
    curve = np.asarray(curve, dtype=np.int64).reshape(-1)
    param = np.asarray(param, dtype=float).reshape(-1)
    keys, first, last, inv_span = b._sample_keys
    K = jit.kernels(len(curve))
    if K is not None and len(b.curve_table.others) == 0:
        kind, G = b.curve_table.packed
        return K.locate(curve, param, keys, first, last, inv_span, b.curve_t0, b.param, b.arclength, kind, G)
    lo, hi = first[curve], last[curve]
    if len(curve) and K is not None:
        # other curves (NURBS, ellipses): the sample search in a kernel, the
        # lengths as below
        from ._kernels_nurbs import sample_at_or_before

        i = sample_at_or_before(curve, np.ascontiguousarray(param), first, last, b.param)
    elif len(curve):
        # samples are sorted by (curve, parameter): search one increasing
        # float key, then settle the last few ulps with exact comparisons
        t0 = b.curve_t0[curve]
        i = np.searchsorted(keys, (param - t0) * inv_span[curve] + 2.0 * curve, side="right") - 1
        i = np.clip(i, lo, hi)
        sp = b.param
        top = len(sp) - 1
        for _ in range(64):
            up = (i < hi) & (sp[np.minimum(i + 1, top)] <= param)
            down = (i > lo) & (sp[i] > param)
            step = up.astype(np.int64) - down
            if not step.any():
                break
            i = i + step
        else:  # pragma: no cover - float keys far off: search exactly
            i = np.clip(np.searchsorted(b.curve + 1j * b.param, curve + 1j * param, side="right") - 1, lo, hi)
    else:
        i = np.zeros(0, dtype=np.int64)
    return i, b.arclength[i] + b.curve_table.length_between(curve, b.param[i], param)


def sample_keys(b):
    """Increasing float keys of the samples (their curve's parameter range
    mapped onto [2c, 2c + 1]), the first and last sample of every curve, and
    1 / parameter span of every curve (for :func:`locate`)."""
    n_curves = len(b.curves)
    if len(b.curve) > 1 and not (np.all(b.curve[1:] >= b.curve[:-1])
                                 and np.all((b.param[1:] > b.param[:-1]) | (b.curve[1:] > b.curve[:-1]))):
        raise AssertionError("boundary samples are not ordered by curve and parameter")  # pragma: no cover
    span = b.curve_t1 - b.curve_t0
    inv_span = 1.0 / np.where(span > 0, span, 1.0)
    keys = (b.param - b.curve_t0[b.curve]) * inv_span[b.curve] + 2.0 * b.curve
    first = np.searchsorted(b.curve, np.arange(n_curves), side="left")
    last = np.searchsorted(b.curve, np.arange(n_curves), side="right") - 1
    return keys, first, last, inv_span
