"""Boundary curves in a face's local 2-D frame.

Each curve is an immutable value parametrised on ``[t0, t1]`` in the
direction of its loop. All methods are vectorised: ``t`` is an array of shape
``(k,)`` and points are ``(k, 2)`` float64 arrays.

The core needs only three things of a curve: evaluate it (with derivatives),
find the closest point to a query point near a hint, and measure arc length.
Lines and circular arcs do these exactly in closed form; ellipses and NURBS
(what CAD adapters turn every other edge into) use Newton's method on the
exact parametrisation.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from . import jit

__all__ = ["Curve", "Line", "Arc", "EllipticArc", "Nurbs", "Reversed"]

_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(8)


_F64 = np.dtype(np.float64)


def _as_t(t) -> np.ndarray:
    if type(t) is np.ndarray and t.ndim and t.dtype == _F64:
        return t  # what asarray and atleast_1d return for it (the same object)
    return np.atleast_1d(np.asarray(t, dtype=float))


def linspace(start, stop, num: int) -> np.ndarray:
    """``np.linspace(start, stop, num)`` for two real scalars, with its
    arithmetic (``arange * step + start``, the end set to ``stop``; where the
    step underflows to 0, ``arange / div * delta + start``) without its
    dispatch cost."""
    if num < 2:
        return np.linspace(start, stop, num)
    start, stop = float(start), float(stop)
    div = num - 1
    delta = stop - start
    step = delta / div
    y = np.arange(num, dtype=float)
    if step == 0:
        y /= div
        y *= delta
    else:
        y *= step
    y += start
    y[-1] = stop
    return y


def _cols(x, y) -> np.ndarray:
    """``np.column_stack([x, y])`` of two (k,) arrays."""
    if x.ndim != 1:
        return np.column_stack([x, y])
    out = np.empty((len(x), 2))
    out[:, 0] = x
    out[:, 1] = y
    return out


def _clamp(t, lo, hi) -> np.ndarray:
    """``np.clip`` (same values, NaN kept) without its dispatch cost, which
    dominates on the one-point arrays of the closest-point iterations."""
    return np.minimum(np.maximum(t, lo), hi)


class Curve:
    """Base class of boundary curves. Subclasses set ``t0`` and ``t1``."""

    t0: float = 0.0
    t1: float = 1.0
    kind: str = "curve"

    # -- to be provided by subclasses -------------------------------------
    def evaluate(self, t) -> np.ndarray:  # pragma: no cover - abstract
        raise NotImplementedError

    def derivative(self, t) -> np.ndarray:  # pragma: no cover - abstract
        raise NotImplementedError

    def second_derivative(self, t) -> np.ndarray:  # pragma: no cover - abstract
        raise NotImplementedError

    # -- generic implementations -------------------------------------------
    @property
    def start(self) -> np.ndarray:
        return self.evaluate(self.t0)[0]

    @property
    def end(self) -> np.ndarray:
        return self.evaluate(self.t1)[0]

    def tangent(self, t) -> np.ndarray:
        """Unit tangents, shape (k, 2)."""
        d = self.derivative(t)
        return d / np.linalg.norm(d, axis=1, keepdims=True)

    def curvature(self, t) -> np.ndarray:
        """Signed curvature (positive turning left), shape (k,)."""
        d1 = self.derivative(t)
        d2 = self.second_derivative(t)
        cross = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
        return cross / np.linalg.norm(d1, axis=1) ** 3

    def length_between(self, ta, tb) -> np.ndarray:
        """Arc length from ``ta`` to ``tb`` (8-point Gauss–Legendre per interval)."""
        ta, tb = np.broadcast_arrays(_as_t(ta), _as_t(tb))
        half = 0.5 * (tb - ta)
        mid = 0.5 * (tb + ta)
        nodes = mid[:, None] + half[:, None] * _GAUSS_X[None, :]
        speed = np.linalg.norm(self.derivative(nodes.ravel()), axis=1).reshape(nodes.shape)
        return half * (speed @ _GAUSS_W)

    def green(self, ta: float, tb: float, pieces: int = 64) -> float:
        """½ ∫ (x dy − y dx) from ``ta`` to ``tb``: this piece's share of the
        area of any closed loop through it (Green's theorem, Gauss–Legendre)."""
        grid = self._breaks(ta, tb, pieces)
        a, b = grid[:-1], grid[1:]
        half, mid = 0.5 * (b - a), 0.5 * (a + b)
        t = (mid[:, None] + half[:, None] * _GAUSS_X[None, :]).ravel()
        p, d = self.evaluate(t), self.derivative(t)
        integrand = (p[:, 0] * d[:, 1] - p[:, 1] * d[:, 0]).reshape(len(a), len(_GAUSS_X))
        return 0.5 * float(np.sum(half * (integrand @ _GAUSS_W)))

    def _breaks(self, ta: float, tb: float, pieces: int) -> np.ndarray:
        """Quadrature break points from ``ta`` to ``tb`` (in that order)."""
        return linspace(ta, tb, pieces + 1)

    @property
    def length(self) -> float:
        grid = linspace(self.t0, self.t1, 33)
        return float(self.length_between(grid[:-1], grid[1:]).sum())

    def derivatives(self, t) -> tuple:
        """(point, first, second derivative) at ``t`` in one call."""
        return self.evaluate(t), self.derivative(t), self.second_derivative(t)

    def closest(self, points, t_hint) -> np.ndarray:
        """Parameters of the closest points, clamped to ``[t0, t1]``.

        Newton's method on ``C'(t)·(C(t) - p) = 0`` started from ``t_hint``;
        good hints (the parameter of a nearby sample) make it converge in a
        few steps.
        """
        points = np.atleast_2d(np.asarray(points, dtype=float))
        t = _clamp(_as_t(t_hint), self.t0, self.t1)
        for _ in range(12):
            c, d1, d2 = self.derivatives(t)
            diff = c - points
            f = (d1 * diff).sum(axis=1)
            speed2 = (d1 * d1).sum(axis=1)
            fp = (d2 * diff).sum(axis=1) + speed2
            fp = np.where(fp > 1e-300, fp, speed2)
            t_new = _clamp(t - f / fp, self.t0, self.t1)
            # converged where the step is negligible or held at an end by the clamp
            done = np.all(np.abs(t_new - t) <= 1e-14 * (self.t1 - self.t0))
            t = t_new
            if done:
                break
        # endpoints can be closer than an interior stationary point
        return self._or_nearer_end(t, points)

    def _or_nearer_end(self, t, points) -> np.ndarray:
        """``t``, or the curve's end where an end is closer to the point (one
        evaluation for the parameters and both ends)."""
        n = len(t)
        at = self.evaluate(np.concatenate([t, np.full(n, self.t0), np.full(n, self.t1)]))
        best = np.linalg.norm(at[:n] - points, axis=1)
        for k, end in ((1, self.t0), (2, self.t1)):
            dist = np.linalg.norm(at[k * n:(k + 1) * n] - points, axis=1)
            better = dist < best
            t = np.where(better, end, t)
            best = np.where(better, dist, best)
        return t

    def reversed(self) -> "Curve":
        """The same curve traversed the other way."""
        return Reversed(self)


@dataclasses.dataclass(frozen=True, eq=False)
class Reversed(Curve):
    """A curve traversed backwards: ``t -> t0 + t1 - t``."""

    base: Curve

    def __post_init__(self):
        object.__setattr__(self, "t0", self.base.t0)
        object.__setattr__(self, "t1", self.base.t1)
        object.__setattr__(self, "kind", self.base.kind)

    def _flip(self, t):
        return self.t0 + self.t1 - _as_t(t)

    def evaluate(self, t):
        return self.base.evaluate(self._flip(t))

    def derivative(self, t):
        return -self.base.derivative(self._flip(t))

    def second_derivative(self, t):
        return self.base.second_derivative(self._flip(t))

    def derivatives(self, t):
        p, d1, d2 = self.base.derivatives(self._flip(t))
        return p, -d1, d2

    def closest(self, points, t_hint):
        return self._flip(self.base.closest(points, self._flip(t_hint)))

    def length_between(self, ta, tb):
        return self.base.length_between(self._flip(tb), self._flip(ta))

    def _breaks(self, ta, tb, pieces):
        return self._flip(self.base._breaks(float(self._flip(ta)[0]), float(self._flip(tb)[0]), pieces))

    @property
    def length(self):
        return self.base.length

    def reversed(self):
        return self.base


@dataclasses.dataclass(frozen=True, eq=False)
class Line(Curve):
    """Straight segment from ``p0`` (t = 0) to ``p1`` (t = 1)."""

    p0: np.ndarray
    p1: np.ndarray
    kind = "line"

    def __post_init__(self):
        object.__setattr__(self, "p0", np.asarray(self.p0, dtype=float).reshape(2))
        object.__setattr__(self, "p1", np.asarray(self.p1, dtype=float).reshape(2))

    def evaluate(self, t):
        t = _as_t(t)
        return self.p0[None, :] + t[:, None] * (self.p1 - self.p0)[None, :]

    def derivative(self, t):
        return np.broadcast_to(self.p1 - self.p0, (len(_as_t(t)), 2)).copy()

    def second_derivative(self, t):
        return np.zeros((len(_as_t(t)), 2))

    def curvature(self, t):
        return np.zeros(len(_as_t(t)))

    def closest(self, points, t_hint=None):
        points = np.atleast_2d(np.asarray(points, dtype=float))
        d = self.p1 - self.p0
        t = (points - self.p0) @ d / (d @ d)
        return np.clip(t, 0.0, 1.0)

    def length_between(self, ta, tb):
        return (_as_t(tb) - _as_t(ta)) * float(np.hypot(*(self.p1 - self.p0)))

    @property
    def length(self):
        return float(np.hypot(*(self.p1 - self.p0)))

    def reversed(self):
        return Line(self.p1, self.p0)


@dataclasses.dataclass(frozen=True, eq=False)
class Arc(Curve):
    """Circular arc: angle ``start_angle + sweep * t`` for t in [0, 1].

    ``sweep`` > 0 runs counter-clockwise; ``abs(sweep)`` may reach 2π (a full
    circle).
    """

    centre: np.ndarray
    radius: float
    start_angle: float
    sweep: float
    kind = "arc"

    def __post_init__(self):
        object.__setattr__(self, "centre", np.asarray(self.centre, dtype=float).reshape(2))
        object.__setattr__(self, "radius", float(self.radius))
        object.__setattr__(self, "start_angle", float(self.start_angle))
        object.__setattr__(self, "sweep", float(self.sweep))

    def _angle(self, t):
        return self.start_angle + self.sweep * _as_t(t)

    def evaluate(self, t):
        a = self._angle(t)
        return self.centre[None, :] + self.radius * _cols(np.cos(a), np.sin(a))

    def derivative(self, t):
        a = self._angle(t)
        return self.radius * self.sweep * _cols(-np.sin(a), np.cos(a))

    def second_derivative(self, t):
        a = self._angle(t)
        return -self.radius * self.sweep**2 * _cols(np.cos(a), np.sin(a))

    def curvature(self, t):
        return np.full(len(_as_t(t)), math.copysign(1.0 / self.radius, self.sweep))

    def closest(self, points, t_hint=None):
        points = np.atleast_2d(np.asarray(points, dtype=float))
        rel = points - self.centre
        angle = np.arctan2(rel[:, 1], rel[:, 0])
        # unwrap into the sweep's direction from the start angle
        off = (angle - self.start_angle) * math.copysign(1.0, self.sweep)
        off = np.mod(off, 2 * math.pi)
        span = abs(self.sweep)
        t = off / span
        outside = off > span
        if np.any(outside):
            # beyond the arc: the nearer end by angular distance, unless the
            # point's antipode lies on the arc (the distance then grows from
            # both ends to it): both ends are local closest points, and the
            # hint's side is kept (CurveTable.closest does the same)
            to_end = off - span
            to_start = 2 * math.pi - off
            nearer = np.where(to_end < to_start, 1.0, 0.0)
            if t_hint is not None:
                anti = np.mod(off + math.pi, 2 * math.pi)
                sided = np.where(_as_t(t_hint) * span < anti, 0.0, 1.0)
                nearer = np.where(anti <= span, sided, nearer)
            t = np.where(outside, nearer, t)
        if t_hint is not None and span >= 2 * math.pi - 1e-12:
            # full circle: t = 0 and t = 1 coincide; keep the hint's side
            hint = _as_t(t_hint)
            t = np.where((np.abs(t - hint) > 0.5) & (t < 0.5), t + 1.0, t)
            t = np.where((np.abs(t - hint) > 0.5) & (t > 0.5), t - 1.0, t)
            t = np.clip(t, 0.0, 1.0)
        return t

    def length_between(self, ta, tb):
        return (_as_t(tb) - _as_t(ta)) * self.radius * abs(self.sweep)

    @property
    def length(self):
        return self.radius * abs(self.sweep)

    def reversed(self):
        return Arc(self.centre, self.radius, self.start_angle + self.sweep, -self.sweep)


@dataclasses.dataclass(frozen=True, eq=False)
class EllipticArc(Curve):
    """Elliptic arc ``centre + R(rotation) (a cos t, b sin t)``, t in [t0, t1].

    ``t1 < t0`` is not allowed; build the clockwise arc with :meth:`reversed`.
    """

    centre: np.ndarray
    a: float
    b: float
    rotation: float = 0.0
    t0: float = 0.0
    t1: float = 2 * math.pi
    kind = "ellipse"

    def __post_init__(self):
        object.__setattr__(self, "centre", np.asarray(self.centre, dtype=float).reshape(2))
        c, s = math.cos(self.rotation), math.sin(self.rotation)
        object.__setattr__(self, "_rot", np.array([[c, -s], [s, c]]))

    def _stack(self, x, y):
        """``np.column_stack([a x, b y]) @ rot.T``: the same (k, 2) array
        (C order, so the same product) without column_stack's dispatch."""
        if x.ndim != 1:
            return np.column_stack([self.a * x, self.b * y]) @ self._rot.T
        m = np.empty((len(x), 2))
        m[:, 0] = self.a * x
        m[:, 1] = self.b * y
        return m @ self._rot.T

    def evaluate(self, t):
        t = _as_t(t)
        return self.centre[None, :] + self._stack(np.cos(t), np.sin(t))

    def derivative(self, t):
        t = _as_t(t)
        return self._stack(-np.sin(t), np.cos(t))

    def second_derivative(self, t):
        t = _as_t(t)
        return self._stack(-np.cos(t), -np.sin(t))

    def derivatives(self, t):
        t = _as_t(t)
        c, s = np.cos(t), np.sin(t)
        return self.centre[None, :] + self._stack(c, s), self._stack(-s, c), self._stack(-c, -s)

    def closest(self, points, t_hint):
        """:meth:`Curve.closest`'s Newton steps with fewer array operations:
        the second derivative as minus the local point (equal but maybe for
        the sign of a zero component, which cannot change f' = C''·(C − p)
        + |C'|²: a zero term adds nothing, and where both are zero the sum
        is |C'|², or zero either way), the sums as ``add.reduce``."""
        points = np.atleast_2d(np.asarray(points, dtype=float))
        t = _clamp(_as_t(t_hint), self.t0, self.t1)
        add = np.add.reduce
        centre = self.centre[None, :]
        tol = 1e-14 * (self.t1 - self.t0)
        for _ in range(12):
            cos, sin = np.cos(t), np.sin(t)
            local = self._stack(cos, sin)
            d1 = self._stack(-sin, cos)
            diff = (centre + local) - points
            f = add(d1 * diff, axis=1)
            speed2 = add(d1 * d1, axis=1)
            fp = add(-local * diff, axis=1) + speed2
            fp = np.where(fp > 1e-300, fp, speed2)
            t_new = _clamp(t - f / fp, self.t0, self.t1)
            done = (np.abs(t_new - t) <= tol).all()
            t = t_new
            if done:
                break
        return self._or_nearer_end(t, points)

    def curvature(self, t):
        # Curve.curvature with the sine and cosine computed once
        t = _as_t(t)
        c, s = np.cos(t), np.sin(t)
        d1 = self._stack(-s, c)
        d2 = self._stack(-c, -s)
        cross = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
        return cross / np.linalg.norm(d1, axis=1) ** 3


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
        ta, tb = np.broadcast_arrays(_as_t(ta), _as_t(tb))
        half = 0.5 * (tb - ta)
        mid = 0.5 * (tb + ta)
        if jit.kernels(len(mid) * len(_GAUSS_X)) is None:
            nodes = mid[:, None] + half[:, None] * _GAUSS_X[None, :]
            speed = np.linalg.norm(self.derivative(nodes.ravel()), axis=1).reshape(nodes.shape)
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
