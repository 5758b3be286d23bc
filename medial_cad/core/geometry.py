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

__all__ = ["Curve", "Line", "Arc", "EllipticArc", "Nurbs", "Reversed"]

_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(8)


def _as_t(t) -> np.ndarray:
    return np.atleast_1d(np.asarray(t, dtype=float))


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
        return np.linspace(ta, tb, pieces + 1)

    @property
    def length(self) -> float:
        grid = np.linspace(self.t0, self.t1, 33)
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
        n = len(t)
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
        # endpoints can be closer than an interior stationary point (one
        # evaluation for the result and both ends)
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
        return self.centre[None, :] + self.radius * np.column_stack([np.cos(a), np.sin(a)])

    def derivative(self, t):
        a = self._angle(t)
        return self.radius * self.sweep * np.column_stack([-np.sin(a), np.cos(a)])

    def second_derivative(self, t):
        a = self._angle(t)
        return -self.radius * self.sweep**2 * np.column_stack([np.cos(a), np.sin(a)])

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

    def _local(self, t, f):
        t = _as_t(t)
        x, y = f(t)
        return np.column_stack([self.a * x, self.b * y]) @ self._rot.T

    def evaluate(self, t):
        return self.centre[None, :] + self._local(t, lambda t: (np.cos(t), np.sin(t)))

    def derivative(self, t):
        return self._local(t, lambda t: (-np.sin(t), np.cos(t)))

    def second_derivative(self, t):
        return self._local(t, lambda t: (-np.cos(t), -np.sin(t)))


def _evaluator(spline):
    """``f(x, nu)`` evaluating a BSpline (clamped, no extrapolation).

    The closest-point iterations evaluate one or two points at a time, where
    ``BSpline.__call__``'s argument handling costs three times the
    evaluation itself; scipy's evaluation routine is called directly when it
    is there and gives bit-identical results on a probe, else the public
    call is used."""
    def public(x, nu):
        return spline(x, nu)

    try:
        from scipy.interpolate import _dierckx

        fn = _dierckx.evaluate_spline
        t, k = np.ascontiguousarray(spline.t, float), int(spline.k)
        c = np.ascontiguousarray(np.asarray(spline.c, float).reshape(len(spline.c), -1))
        probe = np.linspace(t[k], t[-k - 1], 11)
        for nu in range(3):
            if not np.array_equal(fn(t, c, k, probe, nu, False), public(probe, nu).reshape(len(probe), -1)):
                return public
    except Exception:  # another scipy: its internals differ
        return public

    def direct(x, nu):
        return fn(t, c, k, np.ascontiguousarray(x, float), nu, False)

    return direct


@dataclasses.dataclass(frozen=True, eq=False)
class Nurbs(Curve):
    """A (rational) B-spline evaluated with :class:`scipy.interpolate.BSpline`.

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
        from scipy.interpolate import BSpline

        knots = np.asarray(self.knots, dtype=float)
        ctrl = np.asarray(self.control_points, dtype=float).reshape(-1, 2)
        w = np.ones(len(ctrl)) if self.weights is None else np.asarray(self.weights, dtype=float)
        homogeneous = np.column_stack([ctrl * w[:, None], w])
        spline = BSpline(knots, homogeneous, int(self.degree), extrapolate=False)
        object.__setattr__(self, "_spline", _evaluator(spline))
        object.__setattr__(self, "t0", float(knots[self.degree]))
        object.__setattr__(self, "t1", float(knots[-self.degree - 1]))

    def _eval(self, t, order, every=False):
        t = _clamp(_as_t(t), self.t0, self.t1)
        # evaluating derivatives directly also works across repeated knots
        h = [self._spline(t, nu) for nu in range(order + 1)]
        w0 = h[0][:, 2:3]
        p = h[0][:, :2] / w0
        if order == 0:
            return p
        w1 = h[1][:, 2:3]
        d1 = (h[1][:, :2] - w1 * p) / w0
        if order == 1:
            return d1
        w2 = h[2][:, 2:3]
        d2 = (h[2][:, :2] - 2 * w1 * d1 - w2 * p) / w0
        return (p, d1, d2) if every else d2

    def derivatives(self, t):
        return self._eval(t, 2, every=True)

    def evaluate(self, t):
        return self._eval(t, 0)

    def derivative(self, t):
        return self._eval(t, 1)

    def second_derivative(self, t):
        return self._eval(t, 2)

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
