"""Boundary curves in a face's local 2-D frame.

Each curve is an immutable value parametrised on ``[t0, t1]`` in the
direction of its loop. All methods are vectorised: ``t`` is an array of shape
``(k,)`` and points are ``(k, 2)`` float64 arrays.

The core needs only three things of a curve: evaluate it (with derivatives),
find the closest point to a query point near a hint, and measure arc length.
Lines and circular arcs do these exactly in closed form; ellipses and NURBS
(what CAD adapters turn every other edge into) use Newton's method on the
exact parametrisation (NURBS in :mod:`.nurbs`).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .fastnum import linspace, row_norms

__all__ = ["Curve", "Line", "Arc", "EllipticArc", "Nurbs", "Reversed"]  # noqa: F822 (Nurbs: __getattr__)


def __getattr__(name):
    # Nurbs lives in .nurbs (it builds on Curve); it is this module's too
    if name == "Nurbs":
        from .nurbs import Nurbs

        return Nurbs
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(8)


_F64 = np.dtype(np.float64)
_ONE_T = np.zeros(1)


def _as_t(t) -> np.ndarray:
    if type(t) is np.ndarray and t.ndim and t.dtype == _F64:
        return t  # what asarray and atleast_1d return for it (the same object)
    return np.atleast_1d(np.asarray(t, dtype=float))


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
        return d / row_norms(d)[:, None]

    def tangent_at_start(self) -> np.ndarray:
        """``self.tangent(self.t0)[0]`` (kept per curve on lines and arcs)."""
        return self.tangent(self.t0)[0]

    def tangent_at_end(self) -> np.ndarray:
        """``self.tangent(self.t1)[0]`` (kept per curve on lines and arcs)."""
        return self.tangent(self.t1)[0]

    def _kept(self, key: str, make) -> np.ndarray:
        """A copy of ``make()``, computed once per curve (curves are immutable;
        lines and arcs use it for their ends and a line for its tangent)."""
        v = self.__dict__.get(key)
        if v is None:
            v = self.__dict__[key] = make()
        return v.copy()

    def curvature(self, t) -> np.ndarray:
        """Signed curvature (positive turning left), shape (k,)."""
        d1 = self.derivative(t)
        d2 = self.second_derivative(t)
        cross = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
        return cross / row_norms(d1) ** 3

    def length_between(self, ta, tb) -> np.ndarray:
        """Arc length from ``ta`` to ``tb`` (8-point Gauss–Legendre per interval)."""
        ta, tb = _as_t(ta), _as_t(tb)
        if ta.shape != tb.shape:  # (broadcast_arrays costs more than the quadrature on a few points)
            ta, tb = np.broadcast_arrays(ta, tb)
        half = 0.5 * (tb - ta)
        mid = 0.5 * (tb + ta)
        nodes = mid[:, None] + half[:, None] * _GAUSS_X[None, :]
        speed = row_norms(self.derivative(nodes.ravel())).reshape(nodes.shape)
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
        best = row_norms(at[:n] - points)
        for k, end in ((1, self.t0), (2, self.t1)):
            dist = row_norms(at[k * n:(k + 1) * n] - points)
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


class _KeptEnds(Curve):
    """Ends and end tangents computed once per curve (:meth:`Curve._kept`):
    lines and arcs, whose corners and sample turns ask for them again and
    again. The same values as :class:`Curve`'s, copied out."""

    @property
    def start(self):
        return self._kept("_start", lambda: self.evaluate(self.t0)[0])

    @property
    def end(self):
        return self._kept("_end", lambda: self.evaluate(self.t1)[0])

    def tangent_at_start(self):
        return self._kept("_t_start", lambda: self.tangent(self.t0)[0])

    def tangent_at_end(self):
        return self._kept("_t_end", lambda: self.tangent(self.t1)[0])


@dataclasses.dataclass(frozen=True, eq=False)
class Line(_KeptEnds):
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
        out = np.empty((len(_as_t(t)), 2))  # (np.broadcast_to(p1 - p0, (k, 2)).copy(), cheaper)
        out[:] = self.p1 - self.p0
        return out

    def second_derivative(self, t):
        return np.zeros((len(_as_t(t)), 2))

    def tangent(self, t):
        # every row of Curve.tangent's d / |d| is the same one: made once
        out = np.empty((len(_as_t(t)), 2))
        out[:] = self._kept("_unit", lambda: Curve.tangent(self, _ONE_T)[0])
        return out

    def curvature(self, t):
        return np.zeros(len(_as_t(t)))

    def closest(self, points, t_hint=None):
        points = np.atleast_2d(np.asarray(points, dtype=float))
        d = self.p1 - self.p0
        t = (points - self.p0) @ d / (d @ d)
        return np.clip(t, 0.0, 1.0)

    def length_between(self, ta, tb):
        return (_as_t(tb) - _as_t(ta)) * self.length

    @property
    def length(self):
        v = self.__dict__.get("_length")
        if v is None:  # made once per line
            v = self.__dict__["_length"] = float(np.hypot(*(self.p1 - self.p0)))
        return v

    def reversed(self):
        return Line(self.p1, self.p0)

    def green(self, ta: float, tb: float, pieces: int = 64) -> float:
        """:meth:`Curve.green` in closed form: on a line x·y′ − y·x′ is the
        constant x0·Δy − y0·Δx (``pieces`` is not needed)."""
        (x0, y0), (x1, y1) = self.p0.tolist(), self.p1.tolist()
        return 0.5 * (x0 * (y1 - y0) - y0 * (x1 - x0)) * (float(tb) - float(ta))


@dataclasses.dataclass(frozen=True, eq=False)
class Arc(_KeptEnds):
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

    def green(self, ta: float, tb: float, pieces: int = 64) -> float:
        """:meth:`Curve.green` in closed form: x·y′ − y·x′ = r·s·(cx·cos a +
        cy·sin a + r) with a = start + s·t, so the integral is ½·r·(cx·Δsin a
        − cy·Δcos a + r·Δa), the differences as products of half-angle sines
        (no cancellation on a short piece; ``pieces`` is not needed)."""
        (cx, cy), r = self.centre.tolist(), self.radius
        a0 = self.start_angle + self.sweep * float(ta)
        a1 = self.start_angle + self.sweep * float(tb)
        half = 0.5 * self.sweep * (float(tb) - float(ta))
        mid = 0.5 * (a0 + a1)
        s = 2.0 * math.sin(half)  # sin a1 − sin a0 = s·cos mid, cos a1 − cos a0 = −s·sin mid
        return 0.5 * r * (s * (cx * math.cos(mid) + cy * math.sin(mid)) + r * 2.0 * half)

    def curvature(self, t):
        return np.full(len(_as_t(t)), math.copysign(1.0 / self.radius, self.sweep))

    def points_and_tangents(self, t):
        """``(self.evaluate(t), self.tangent(t))``, the sines and cosines made once."""
        a = self._angle(t)
        sin, cos = np.sin(a), np.cos(a)
        p = self.centre[None, :] + self.radius * _cols(cos, sin)
        d = self.radius * self.sweep * _cols(-sin, cos)
        return p, d / row_norms(d)[:, None]

    def speed(self, t):
        """``row_norms(self.derivative(t))``, without the (k, 2) array."""
        a = self._angle(t)
        rs = self.radius * self.sweep
        x = rs * -np.sin(a)
        y = rs * np.cos(a)
        x *= x
        y *= y
        x += y
        return np.sqrt(x, out=x)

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
        fast = self._kernel(len(points))
        if fast is not None:
            hint = np.broadcast_to(_as_t(t_hint), (len(points),))
            rot = self._rot
            return fast.closest(np.ascontiguousarray(points), np.ascontiguousarray(hint), float(self.centre[0]),
                                float(self.centre[1]), float(self.a), float(self.b), rot[0, 0], rot[0, 1],
                                rot[1, 0], rot[1, 1], float(self.t0), float(self.t1),
                                1e-14 * (self.t1 - self.t0))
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

    def _kernel(self, size):
        """:mod:`._kernels_ellipse` where :mod:`.jit` says the kernels are in
        use and that module's kernel gives numpy's numbers for this arc."""
        from . import jit

        if jit.kernels(size) is None:
            return None
        from . import _kernels_ellipse

        return _kernels_ellipse if _kernels_ellipse.usable(self._rot) else None

    def curvature(self, t):
        # Curve.curvature with the sine and cosine computed once
        t = _as_t(t)
        c, s = np.cos(t), np.sin(t)
        d1 = self._stack(-s, c)
        d2 = self._stack(-c, -s)
        cross = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
        return cross / row_norms(d1) ** 3
