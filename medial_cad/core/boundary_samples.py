"""Sampling a Boundary's curves: the per-curve points, tangents and
arclengths of :meth:`Boundary._assemble <medial_cad.core.boundary.Boundary>`
and the parameters :meth:`Boundary.refined` adds."""

from __future__ import annotations

import math

import numpy as np

from .geometry import Arc

__all__ = ["sample_curves", "refined_params"]


def refined_params(b, segments, pieces) -> list:
    """Each curve's sample parameters once every boundary segment ``i ->
    next(i)`` of ``b`` in ``segments`` is split into ``pieces`` equal
    parameter steps (an int, or one per segment): one sorted array per curve."""
    segments = np.asarray(segments, dtype=np.int64)
    pieces = np.broadcast_to(np.asarray(pieces, dtype=np.int64), segments.shape)
    nxt = b.next_sample[segments]
    c = b.curve[segments]
    t_a = b.param[segments]
    # the segment runs to the next sample on this curve, or to the
    # curve's end (the next curve's, or a closed curve's own start)
    t_b = b.param[nxt]
    ends = np.array([cv.t1 for cv in b.curves], dtype=float)
    t_b = np.where((b.curve[nxt] != c) | (t_b <= t_a), ends[c], t_b)
    # np.linspace(t_a, t_b, k + 1)[1:-1] for every segment at once, with
    # linspace's arithmetic: i * step + t_a, step = (t_b - t_a) / k (and
    # where the step underflows to 0, i / k * (t_b - t_a) + t_a)
    inner = np.maximum(pieces - 1, 0)
    seg = np.repeat(np.arange(len(segments)), inner)
    first = np.cumsum(inner) - inner
    i = (np.arange(len(seg)) - first[seg] + 1).astype(float)
    delta = t_b - t_a
    div = pieces.astype(float)
    step = delta / div
    new = i * step[seg] + t_a[seg]
    zero = step[seg] == 0
    if zero.any():
        new[zero] = i[zero] / div[seg[zero]] * delta[seg[zero]] + t_a[seg[zero]]
    # per curve: its samples' parameters in order, then the new ones in
    # segment order (the sequence np.unique always saw)
    new_curve = c[seg]
    order = np.argsort(new_curve, kind="stable")
    new, new_curve = new[order], new_curve[order]
    n_c = len(b.curves)
    old_order = np.argsort(b.curve, kind="stable")
    old, old_curve = b.param[old_order], b.curve[old_order]
    old_cut = np.searchsorted(old_curve, np.arange(n_c + 1))
    new_cut = np.searchsorted(new_curve, np.arange(n_c + 1))
    params = [np.unique(np.concatenate([old[old_cut[k]:old_cut[k + 1]], new[new_cut[k]:new_cut[k + 1]]]))
              for k in range(n_c)]
    return params


def sample_curves(curves, curve_loop, params, corner_tolerance, reuse=None) -> tuple:
    """The samples of ``curves`` at ``params`` (one array per curve), loop by
    loop: (points, tangents, curve, param, loop, arclength, loop offsets,
    loop lengths, corner samples, corner angles, per-curve results).
    ``reuse``: an earlier call's per-curve results (parameters, corner turn,
    segment lengths, points, tangents, length of the tail to the curve's
    end), taken where the parameters are the same bit for bit."""
    pts, tans, crv, par, loop, arc = [], [], [], [], [], []
    per_curve = {}
    n_pts = 0
    offsets, lengths = [0], []
    corner_samples, corner_angles = [], []
    n_loops = int(curve_loop.max()) + 1
    for lp in range(n_loops):
        members = np.nonzero(curve_loop == lp)[0]
        s0 = 0.0
        for k, ci in enumerate(members):
            c = curves[ci]
            t = np.asarray(params[ci], dtype=float)
            t = t[(t >= c.t0) & (t < c.t1)]
            if len(t) == 0 or t[0] != c.t0:
                t = np.concatenate([[c.t0], t])
            hit = reuse.get(int(ci)) if reuse is not None else None
            if hit is not None and hit[0].shape == t.shape and hit[0].tobytes() == t.tobytes():
                _, turn, seg, p_c, tan_c, tail = hit
            else:
                if hit is not None:
                    turn = hit[1]
                else:
                    # corner test at the curve's start against the previous curve's end
                    prev = curves[members[k - 1]]
                    t_in = prev.tangent_at_end()
                    t_out = c.tangent_at_start()
                    turn = math.atan2(t_in[0] * t_out[1] - t_in[1] * t_out[0], float(t_in @ t_out))
                seg = c.length_between(t[:-1], t[1:]) if len(t) > 1 else np.zeros(0)
                p_c, tan_c = c.points_and_tangents(t) if type(c) is Arc else (c.evaluate(t), c.tangent(t))
                tail = float(c.length_between(t[-1], c.t1)[0])
            per_curve[int(ci)] = (t, turn, seg, p_c, tan_c, tail)
            s = s0 + np.concatenate([[0.0], np.cumsum(seg)])
            if abs(turn) > corner_tolerance:
                corner_samples.append(n_pts)
                corner_angles.append(math.pi - turn)
            pts.append(p_c)
            tans.append(tan_c)
            crv.append(int(ci))
            par.append(t)
            loop.append(lp)
            arc.append(s)
            s0 = s[-1] + tail
            n_pts += len(t)
        offsets.append(n_pts)
        lengths.append(s0)
    points = np.concatenate(pts)
    counts = [len(t) for t in par]  # (np.full of each curve's and loop's number, at once)
    crv = np.repeat(np.asarray(crv, dtype=np.int64), counts)
    loop = np.repeat(np.asarray(loop, dtype=np.int64), counts)
    return (points, np.concatenate(tans), crv, np.concatenate(par), loop, np.concatenate(arc), offsets, lengths,
            corner_samples, corner_angles, per_curve)
