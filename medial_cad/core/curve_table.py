"""Many boundary curves at once: evaluation, closest points and arc lengths
for points that each name their own curve, vectorised by curve type.

Lines and circular arcs (almost every curve of a real face) are stacked into
arrays and done in closed form with one set of numpy operations for all of
them, using the same formulas as :class:`~medial_cad.core.geometry.Line`
and :class:`~medial_cad.core.geometry.Arc`; any other curve (ellipses,
NURBS, reversed ones) is handed to its own vectorised methods, one call per
curve. This keeps the cost of a query independent of how many curves the
face has.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from .geometry import Arc, Line

__all__ = ["CurveTable", "LINE", "ARC", "OTHER"]

LINE, ARC, OTHER = 0, 1, 2
TWO_PI = 2 * math.pi


class CurveTable:
    """The curves of a boundary as arrays (see the module docstring)."""

    def __init__(self, curves):
        self.curves = tuple(curves)
        n = len(self.curves)
        self.kind = np.full(n, OTHER, dtype=np.int8)
        self.t0 = np.array([c.t0 for c in self.curves], dtype=float)
        self.t1 = np.array([c.t1 for c in self.curves], dtype=float)
        # lines: p0, d = p1 - p0, d·d, length; arcs: centre, radius, angles
        self.ax = np.zeros(n)
        self.ay = np.zeros(n)
        self.bx = np.zeros(n)
        self.by = np.zeros(n)
        self.dd = np.ones(n)
        self.scale = np.zeros(n)  # length per unit parameter (lines, arcs)
        self.radius = np.zeros(n)
        self.start = np.zeros(n)
        self.sweep = np.zeros(n)
        self.full = np.zeros(n, dtype=bool)
        for i, c in enumerate(self.curves):
            if type(c) is Line:
                d = c.p1 - c.p0
                self.kind[i] = LINE
                self.ax[i], self.ay[i] = c.p0
                self.bx[i], self.by[i] = d
                self.dd[i] = d @ d
                self.scale[i] = float(np.hypot(*(c.p1 - c.p0)))
            elif type(c) is Arc:
                self.kind[i] = ARC
                self.ax[i], self.ay[i] = c.centre
                self.radius[i] = c.radius
                self.start[i] = c.start_angle
                self.sweep[i] = c.sweep
                self.full[i] = abs(c.sweep) >= TWO_PI - 1e-12
        self.others = np.nonzero(self.kind == OTHER)[0]
        self._others_list = [int(ci) for ci in self.others]
        self.all_lines = bool(np.all(self.kind == LINE))

    @functools.cached_property
    def packed(self) -> tuple[np.ndarray, np.ndarray]:
        """The lines' and arcs' numbers for the compiled kernels (:mod:`.jit`):
        kind (E,) int64 and (E, 12) columns ax, ay, bx, by, dd, start, sweep,
        radius, full, scale, cos(start), sin(start)."""
        cols = (self.ax, self.ay, self.bx, self.by, self.dd, self.start, self.sweep, self.radius, self.full,
                self.scale, np.cos(self.start), np.sin(self.start))
        return self.kind.astype(np.int64), np.column_stack(cols).astype(float)

    @functools.cached_property
    def nurbs_packed(self):
        """For :func:`._kernels_nurbs.closest_near`: where every curve is a
        line or a NURBS curve (:class:`~.nurbs.Nurbs`, plain or reversed by
        :class:`~.geometry.Reversed`), at least one is, and all of these
        are of one degree, (nurbs_of (E,)
        int64: each curve's packed NURBS or -1, NI, NF, INNER, ORIGIN,
        EVERY) as that module lays them out; else None."""
        from .geometry import Reversed
        from .nurbs import Nurbs

        if not len(self.others) or np.any(self.kind == ARC):
            return None
        nurbs_of = np.full(len(self.curves), -1, dtype=np.int64)
        bases = [c.base if type(c) is Reversed else c for c in (self.curves[ci] for ci in self._others_list)]
        if any(type(base) is not Nurbs for base in bases) or len({base._every.shape[1] for base in bases}) != 1:
            return None
        cols = max(base._every.shape[2] for base in bases)
        NI, NF, every = [], [], []
        n_inner = n_span = 0
        for m, (ci, base) in enumerate(zip(self._others_list, bases)):
            nurbs_of[ci] = m
            ev = base._every
            NI.append([n_inner, n_inner + len(base._inner), n_span, n_span + len(base._origin), 0, 0, 0,
                       int(base._rational), int(type(self.curves[ci]) is Reversed)])
            t0, t1 = base.t0, base.t1
            NF.append([t0, t1, 1e-14 * (t1 - t0)])  # Nurbs.closest's tolerance
            padded = np.zeros((ev.shape[0], ev.shape[1], cols))
            padded[:, :, :ev.shape[2]] = ev
            every.append(padded)
            n_inner += len(base._inner)
            n_span += len(base._origin)
        return (nurbs_of, np.array(NI, dtype=np.int64), np.array(NF, dtype=float),
                np.ascontiguousarray(np.concatenate([base._inner for base in bases]), dtype=float),
                np.ascontiguousarray(np.concatenate([base._origin for base in bases]), dtype=float),
                np.ascontiguousarray(np.concatenate(every), dtype=float))

    # -- helpers ---------------------------------------------------------
    def _groups(self, curve):
        """(lines, arcs, [(curve index, rows) for other curves]) of queries."""
        if self.all_lines:
            return slice(None), None, ()
        kind = self.kind[curve]
        lines = (kind == LINE).nonzero()[0]  # (the method: no dispatch wrapper)
        arcs = (kind == ARC).nonzero()[0]
        other = []
        if len(self.others):
            rest = (kind == OTHER).nonzero()[0]
            if len(self.others) <= 8:
                # a few such curves (the usual case): one test for each the
                # queries are on (np.unique's fixed cost is many of these),
                # in the same order
                if len(rest):
                    present = set(curve[rest].tolist())
                    for ci in self._others_list:
                        if ci in present:
                            other.append((ci, (curve == ci).nonzero()[0]))
                return lines, arcs, other
            if len(rest):
                for ci in np.unique(curve[rest]):
                    other.append((int(ci), rest[curve[rest] == ci]))
        return lines, arcs, other

    # -- queries -----------------------------------------------------------
    def evaluate(self, curve, t) -> np.ndarray:
        """(k, 2) points at parameters ``t`` (k,) on curves ``curve`` (k,)."""
        curve = np.asarray(curve, dtype=np.int64)
        t = np.asarray(t, dtype=float)
        out = np.empty((len(curve), 2))
        lines, arcs, other = self._groups(curve)
        if lines is not None:
            c, tl = curve[lines], t[lines]
            out[lines, 0] = self.ax[c] + tl * self.bx[c]
            out[lines, 1] = self.ay[c] + tl * self.by[c]
        if arcs is not None and len(arcs):
            c = curve[arcs]
            a = self.start[c] + self.sweep[c] * t[arcs]
            r = self.radius[c]
            out[arcs, 0] = self.ax[c] + r * np.cos(a)
            out[arcs, 1] = self.ay[c] + r * np.sin(a)
        for ci, rows in other:
            out[rows] = self.curves[ci].evaluate(t[rows])
        return out

    def closest(self, points, curve, hint) -> np.ndarray:
        """(k,) parameters of the closest points on curves ``curve`` (k,) to
        ``points`` (k, 2), each search started from ``hint`` (k,)."""
        points = np.asarray(points, dtype=float).reshape(-1, 2)
        curve = np.asarray(curve, dtype=np.int64)
        hint = np.asarray(hint, dtype=float)
        out = np.empty(len(curve))
        lines, arcs, other = self._groups(curve)
        if lines is not None:
            c = curve[lines]
            p = points[lines]
            bx, by = self.bx[c], self.by[c]
            t = ((p[:, 0] - self.ax[c]) * bx + (p[:, 1] - self.ay[c]) * by) / self.dd[c]
            out[lines] = np.clip(t, 0.0, 1.0)
        if arcs is not None and len(arcs):
            c = curve[arcs]
            p = points[arcs]
            sweep = self.sweep[c]
            angle = np.arctan2(p[:, 1] - self.ay[c], p[:, 0] - self.ax[c])
            off = np.mod((angle - self.start[c]) * np.copysign(1.0, sweep), TWO_PI)
            span = np.abs(sweep)
            t = off / span
            outside = off > span
            if outside.any():
                # beyond the arc: the nearer end by angular distance, unless
                # the point's antipode on the circle lies on the arc (the
                # distance then grows from both ends to the antipode): both
                # ends are closest points locally, and the search stays on
                # the hint's side (a junction on the axis of two lines
                # tangent to a fillet's ends would otherwise pick an end by
                # rounding)
                nearer = np.where(off - span < TWO_PI - off, 1.0, 0.0)
                anti = np.mod(off + np.pi, TWO_PI)
                sided = np.where(hint[arcs] * span < anti, 0.0, 1.0)
                t = np.where(outside, np.where(anti <= span, sided, nearer), t)
            full = self.full[c]
            if full.any():
                # full circle: t = 0 and t = 1 coincide; keep the hint's side
                h = hint[arcs]
                tf = np.where((np.abs(t - h) > 0.5) & (t < 0.5), t + 1.0, t)
                tf = np.where((np.abs(tf - h) > 0.5) & (tf > 0.5), tf - 1.0, tf)
                t = np.where(full, np.clip(tf, 0.0, 1.0), t)
            out[arcs] = t
        for ci, rows in other:
            out[rows] = self.curves[ci].closest(points[rows], hint[rows])
        return out

    def length_between(self, curve, ta, tb) -> np.ndarray:
        """(k,) arc length from ``ta`` to ``tb`` on curves ``curve``."""
        curve = np.asarray(curve, dtype=np.int64)
        ta = np.asarray(ta, dtype=float)
        tb = np.asarray(tb, dtype=float)
        out = np.empty(len(curve))
        lines, arcs, other = self._groups(curve)
        if lines is not None:
            out[lines] = (tb[lines] - ta[lines]) * self.scale[curve[lines]]
        if arcs is not None and len(arcs):
            c = curve[arcs]
            out[arcs] = (tb[arcs] - ta[arcs]) * self.radius[c] * np.abs(self.sweep[c])
        for ci, rows in other:
            out[rows] = self.curves[ci].length_between(ta[rows], tb[rows])
        return out
