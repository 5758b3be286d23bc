"""NURBS boundary curves, evaluated piece by piece as polynomials.

A (rational) B-spline is converted once into one polynomial per knot span
(:func:`_span_form`) and evaluated with Horner's rule; its closest-point
search and Gauss speeds run in numba kernels (:mod:`._kernels_nurbs`) where
:mod:`.jit` says so, with the same arithmetic. Also importable from
:mod:`.geometry`, with the other curves.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from . import jit
from .fastnum import row_norms
from .geometry import _GAUSS_W, _GAUSS_X, Curve, _as_t, _clamp

__all__ = ["Nurbs"]


def _span_form(knots, ctrl, weights, degree):
    """The spline's pieces as polynomials: one per knot span of ``[t0, t1]``,
    in powers of ``u = t - origin`` of the span.

    Returns (inner, origin, value, first, every): ``inner`` the breakpoints
    inside ``(t0, t1)`` (a parameter's span is ``searchsorted(inner, t,
    "right")``: spans are closed on the left, the last one on both sides),
    ``origin`` (m,) the expansion point of each span (its left end, the
    last span's right end, so that the knots but the last span's and both
    ends evaluate to exactly what de Boor's algorithm gives there), and the
    coefficients
    (m, degree + 1, columns), constant term first, of: the point's
    coordinates (x, y; of a rational spline x·w, y·w, w), of those and
    their first derivative (polynomial: the derivative only), and of those,
    their first and their second derivative side by side (the shorter
    polynomials padded with zeros at the top, which Horner's rule passes
    through exactly). Each coefficient is one de Boor derivative at the
    origin divided by a factorial, so one rounding from the exact
    polynomial."""
    from scipy.interpolate import BSpline

    p = int(degree)
    rational = weights is not None and not np.all(weights == weights[0])
    coords = np.column_stack([ctrl * weights[:, None], weights]) if rational else ctrl
    spline = BSpline(knots, coords, p, extrapolate=False)
    t0, t1 = float(knots[p]), float(knots[-p - 1])
    brk = np.unique(knots[(knots >= t0) & (knots <= t1)])
    if len(brk) < 2:  # a degenerate curve: one point
        brk = np.array([t0, t1])
    origin = brk[:-1].copy()
    origin[-1] = brk[-1]
    nc = coords.shape[1]
    m = len(origin)
    ders = [np.asarray(spline(origin, nu), float).reshape(m, nc) for nu in range(p + 1)]
    if len(knots) > p + 1 and knots[-p - 2] >= t1:
        # t1 is a repeated knot: de Boor's algorithm evaluates there in an
        # empty interval (scipy gives zero). The mirror image t -> -t of
        # the spline has t1 at its start, which it evaluates from the right
        mirror = BSpline(-knots[::-1], coords[::-1], p, extrapolate=False)
        for nu in range(p + 1):
            ders[nu][-1] = (-1.0) ** nu * np.asarray(mirror(np.array([-t1]), nu), float).reshape(nc)
    ders += [np.zeros((m, nc))] * 2  # beyond the degree: zero

    def poly(shift, size):
        return np.stack([ders[j + shift] / math.factorial(j) for j in range(size)], axis=1)

    value = poly(0, p + 1)
    d1 = poly(1, max(p, 1))
    first = d1 if not rational else np.concatenate([value, poly(1, p + 1)], axis=2)
    every = np.concatenate([value, poly(1, p + 1), poly(2, p + 1)], axis=2)
    return (np.ascontiguousarray(brk[1:-1]), origin, np.ascontiguousarray(value),
            np.ascontiguousarray(first), np.ascontiguousarray(every), rational)


def _horner(coef, inner, origin, t):
    """The polynomials ``coef`` (m, n, columns) of :func:`_span_form` at
    ``t`` (k,) (inside ``[t0, t1]``): (k, columns)."""
    i = np.searchsorted(inner, t, side="right")
    u = (t - origin[i])[:, None]
    c = coef[i]
    r = c[:, -1]
    for j in range(coef.shape[1] - 2, -1, -1):
        r = r * u + c[:, j]
    return r


def _kernels_nurbs():
    from . import _kernels_nurbs

    return _kernels_nurbs


@dataclasses.dataclass(frozen=True, eq=False)
class Nurbs(Curve):
    """A (rational) B-spline, evaluated piece by piece as polynomials.

    The spline is converted once (with :class:`scipy.interpolate.BSpline`)
    into one polynomial per knot span (:func:`_span_form`), evaluated with
    Horner's rule: point and both derivatives in one pass, a few numpy
    operations for any number of parameters. The closest-point search runs
    in a compiled kernel (:mod:`._kernels_nurbs`) when :mod:`.jit` says so,
    with the same arithmetic as the numpy loop.

    Parameters
    ----------
    knots : (n + degree + 1,) array
    control_points : (n, 2) array
    degree : int
    weights : (n,) array or None for a polynomial spline.
    """

    knots: np.ndarray
    control_points: np.ndarray
    degree: int
    weights: np.ndarray | None = None
    kind = "nurbs"

    def __post_init__(self):
        knots = np.asarray(self.knots, dtype=float)
        ctrl = np.asarray(self.control_points, dtype=float).reshape(-1, 2)
        w = None if self.weights is None else np.asarray(self.weights, dtype=float).reshape(-1)
        inner, origin, value, first, every, rational = _span_form(knots, ctrl, w, self.degree)
        object.__setattr__(self, "_inner", inner)
        object.__setattr__(self, "_origin", origin)
        object.__setattr__(self, "_value", value)
        object.__setattr__(self, "_first", first)
        object.__setattr__(self, "_every", every)
        object.__setattr__(self, "_rational", rational)
        object.__setattr__(self, "t0", float(knots[self.degree]))
        object.__setattr__(self, "t1", float(knots[-self.degree - 1]))
        object.__setattr__(self, "_ends", self._points(np.array([self.t0, self.t1])))

    # -- evaluation -----------------------------------------------------------
    def _poly(self, coef, t, clamped=False):
        """The span polynomials ``coef`` at ``t`` (clamped to [t0, t1]
        unless ``clamped``), in :mod:`._kernels_nurbs` where :mod:`.jit`
        says so (the same arithmetic)."""
        t = np.asarray(t, dtype=float).reshape(-1)
        if jit.kernels(len(t)) is not None:
            return _kernels_nurbs().horner(t, self.t0, self.t1, self._inner, self._origin, coef)
        return _horner(coef, self._inner, self._origin, t if clamped else _clamp(t, self.t0, self.t1))

    def _points(self, t, clamped=False):
        h = self._poly(self._value, t, clamped)
        return h[:, 0:2] / h[:, 2:3] if self._rational else h

    def _all(self, t, clamped=False):
        h = self._poly(self._every, t, clamped)
        if not self._rational:
            return h[:, 0:2], h[:, 2:4], h[:, 4:6]
        w0, w1, w2 = h[:, 2:3], h[:, 5:6], h[:, 8:9]
        p = h[:, 0:2] / w0
        d1 = (h[:, 3:5] - w1 * p) / w0
        d2 = (h[:, 6:8] - 2 * w1 * d1 - w2 * p) / w0
        return p, d1, d2

    def evaluate(self, t):
        return self._points(t)

    def derivative(self, t):
        h = self._poly(self._first, t)
        if not self._rational:
            return h
        w0 = h[:, 2:3]
        return (h[:, 3:5] - h[:, 5:6] * (h[:, 0:2] / w0)) / w0

    def second_derivative(self, t):
        return self._all(t)[2]

    def length_between(self, ta, tb):
        """:meth:`Curve.length_between`, the speeds at the Gauss nodes in
        one kernel call where :mod:`.jit` says so (the same arithmetic)."""
        ta, tb = _as_t(ta), _as_t(tb)
        if ta.shape != tb.shape:  # (broadcast_arrays costs more than the quadrature on a few points)
            ta, tb = np.broadcast_arrays(ta, tb)
        half = 0.5 * (tb - ta)
        mid = 0.5 * (tb + ta)
        if jit.kernels(len(mid) * len(_GAUSS_X)) is None:
            nodes = mid[:, None] + half[:, None] * _GAUSS_X[None, :]
            speed = row_norms(self.derivative(nodes.ravel())).reshape(nodes.shape)
        else:
            speed = _kernels_nurbs().speeds(np.ascontiguousarray(mid), np.ascontiguousarray(half), _GAUSS_X,
                                            self.t0, self.t1, self._inner, self._origin, self._first,
                                            self._rational)
        return half * (speed @ _GAUSS_W)

    def derivatives(self, t):
        return self._all(t)

    def closest(self, points, t_hint):
        """:meth:`Curve.closest`'s Newton iteration, each point stopping on
        its own (so a point's answer does not depend on the others asked
        with it), in :mod:`._kernels_nurbs` where :mod:`.jit` says so (the
        same arithmetic)."""
        points = np.asarray(points, dtype=float).reshape(-1, 2)
        hint = np.asarray(t_hint, dtype=float).reshape(-1)
        if len(hint) != len(points):
            hint = np.broadcast_to(hint, (len(points),))
        t0, t1 = self.t0, self.t1
        tol = 1e-14 * (t1 - t0)
        if jit.kernels(len(hint)) is not None:
            return _kernels_nurbs().closest(points, hint, t0, t1, tol, self._inner, self._origin, self._every,
                                            self._rational)
        t = _clamp(hint, t0, t1)
        px, py = points[:, 0], points[:, 1]
        rows = None  # the points still moving (None: all)
        tt = t
        for _ in range(12):
            c, d1, d2 = self._all(tt, clamped=True)
            dx, dy = c[:, 0] - px, c[:, 1] - py
            ax, ay = d1[:, 0], d1[:, 1]
            f = ax * dx + ay * dy
            speed2 = ax * ax + ay * ay
            fp = (d2[:, 0] * dx + d2[:, 1] * dy) + speed2
            fp = np.where(fp > 1e-300, fp, speed2)
            t_new = _clamp(tt - f / fp, t0, t1)
            # converged where the step is negligible or held at an end by the clamp
            done = np.abs(t_new - tt) <= tol
            if rows is None:
                t = t_new
            else:
                t[rows] = t_new
            if done.all():
                break
            if done.any():
                keep = ~done
                rows = np.nonzero(keep)[0] if rows is None else rows[keep]
                px, py, t_new = px[keep], py[keep], t_new[keep]
            tt = t_new
        # endpoints can be closer than an interior stationary point
        at = self._points(t, clamped=True)
        px, py = points[:, 0], points[:, 1]
        dx, dy = at[:, 0] - px, at[:, 1] - py
        best = np.sqrt(dx * dx + dy * dy)
        for k in (0, 1):
            dx, dy = self._ends[k, 0] - px, self._ends[k, 1] - py
            dist = np.sqrt(dx * dx + dy * dy)
            better = dist < best
            t = np.where(better, t0 if k == 0 else t1, t)
            best = np.where(better, dist, best)
        return t

    def _breaks(self, ta, tb, pieces):
        """Knot spans inside [ta, tb] (the integrand is smooth only within a
        span), each cut into pieces enough for the 8-point rule."""
        lo, hi = min(ta, tb), max(ta, tb)
        knots = np.unique(np.asarray(self.knots, float))
        edges = np.concatenate([[lo], knots[(knots > lo) & (knots < hi)], [hi]])
        per = max(2, -(-pieces // max(len(edges) - 1, 1)))
        grid = np.unique(np.concatenate([np.linspace(a, b, per + 1) for a, b in zip(edges[:-1], edges[1:])]))
        return grid if ta <= tb else grid[::-1]

    @property
    def length(self):
        inner = np.unique(np.asarray(self.knots)[self.degree:-self.degree])
        grid = np.concatenate([np.linspace(a, b, 9)[:-1] for a, b in zip(inner[:-1], inner[1:])] + [[self.t1]])
        return float(self.length_between(grid[:-1], grid[1:]).sum())

    @classmethod
    def interpolate(cls, points, closed_cusp: bool = False) -> "Nurbs":
        """A cubic spline through ``points`` (centripetal parametrisation)."""
        from scipy.interpolate import make_interp_spline

        points = np.asarray(points, dtype=float)
        steps = np.sqrt(np.linalg.norm(np.diff(points, axis=0), axis=1))
        u = np.concatenate([[0.0], np.cumsum(steps)])
        u /= u[-1]
        spline = make_interp_spline(u, points, k=3)
        return cls(spline.t, spline.c, 3)
