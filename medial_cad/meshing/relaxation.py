"""The regularising relaxation of a quad mesh, its main smoothing.

:func:`relax` starts from a few plain Laplacian sweeps and minimises, with
L-BFGS over the free nodes, the sum over quad corners of κ² (κ = (|a|² +
|b|²) / (2 a×b), the corner's condition number: 1 for a square corner,
large for a skewed or stretched one) plus a penalty on every scaled
Jacobian below 0.9. The κ term keeps cells regular and unstretched where a
Laplacian would leave skewed strips (a boundary whose nodes crowd round a
curve against a straight side's even ones); a×b is regularised so a
folded corner costs a finite, steep amount. Boundary nodes are not free.
:func:`.smoothing.polish` then raises the worst corners.
"""

from __future__ import annotations

import numpy as np

from . import _kernels
from ._arrays import median
from ._arrays import rows as _rows
from .smoothing import _NEXT, _PREV, _adjacency, _indexable, _normalised, corner_jacobians

__all__ = ["relax"]


class _Energy:
    """Σ over the quad corners that a free node shapes of κ^2 + weight ·
    max(0, target − sine)²: κ = (|a|² + |b|²) / (2 a×b) is the corner's
    condition number (1 for a square corner; it keeps cells regular and
    unstretched) with a×b regularised as (c + sqrt(c² + 4δ²)) / 2 so a folded
    corner has a finite, steep cost; sine = a×b / (|a| |b|) is its scaled
    Jacobian, pushed above ``target``."""

    def __init__(self, points, quads, free, target, weight):
        q = np.asarray(quads)
        free = np.asarray(free)
        self.base = np.array(points, float)
        if (_kernels.energy_corners is not None and _indexable(len(self.base), q) and free.dtype == np.bool_
                and free.shape == (len(self.base),) and self.base.ndim == 2 and self.base.shape[1] == 2):
            # the same arrays, compiled
            self.v, self.nx, self.pv, self.free, self.idx, area = _kernels.energy_corners(self.base, q, free)
        else:
            v, nx, pv = q.ravel(), q[:, _NEXT].ravel(), q[:, _PREV].ravel()  # np.roll(q, ∓1, axis=1)
            keep = free[v] | free[nx] | free[pv]
            self.v, self.nx, self.pv = v[keep], nx[keep], pv[keep]
            self.free = np.nonzero(free)[0]
            slot = np.full(len(points), len(self.free), dtype=np.int64)  # fixed nodes: a dropped slot
            slot[self.free] = np.arange(len(self.free))
            self.idx = np.concatenate([slot[self.nx], slot[self.pv], slot[self.v]])
            p = self.base
            a = _rows(p, self.nx) - _rows(p, self.v)
            b = _rows(p, self.pv) - _rows(p, self.v)
            area = np.abs(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0])
        self.n = len(self.free) + 1
        self.delta2 = 4.0 * (1e-3 * median(area) if len(area) else 0.0) ** 2
        self.target, self.weight = float(target), float(weight)

    def points(self, flat):
        p = self.base.copy()
        p[self.free] = flat.reshape(-1, 2)
        return p

    def __call__(self, flat):
        p = self.points(flat)
        _kernels.load(len(p))
        if _kernels.corner_energy is not None:  # the same numbers, compiled
            if not hasattr(self, "_slots"):
                k = len(self.v)
                self._slots = (self.idx[2 * k:], self.idx[:k], self.idx[k:2 * k])
                self._kappa, self._short = np.empty(k), np.empty(k)
            kappa, short = self._kappa, self._short
            grad = _kernels.corner_energy(p, self.v, self.nx, self.pv, *self._slots, self.n, self.delta2,
                                          self.target, self.weight, kappa, short)
            return float(np.dot(kappa, kappa) + self.weight * np.dot(short, short)), grad
        return self.numpy_energy(p)

    def numpy_energy(self, p):
        """(value, gradient) at the points ``p`` (n, 2), in numpy."""
        pv, pn, pp = _rows(p, self.v), _rows(p, self.nx), _rows(p, self.pv)
        ax, ay = pn[:, 0] - pv[:, 0], pn[:, 1] - pv[:, 1]
        bx, by = pp[:, 0] - pv[:, 0], pp[:, 1] - pv[:, 1]
        c = ax * by - ay * bx
        root = np.sqrt(c * c + self.delta2)
        creg = 0.5 * (c + root)
        dcreg = 0.5 * (1.0 + c / root)
        aa, bb = ax * ax + ay * ay, bx * bx + by * by
        kappa = (aa + bb) / (2.0 * creg)
        lab = np.sqrt(aa * bb)
        lab = np.where(lab > 0, lab, 1e-300)
        sine = c / lab
        short = np.maximum(self.target - sine, 0.0)
        energy = float(np.dot(kappa, kappa) + self.weight * np.dot(short, short))
        # d(κ²) = 2κ dκ, dκ/da = a / creg − κ dcreg / creg · dc/da, dc/da = (b_y, −b_x), dc/db = (−a_y, a_x);
        # d(short²) = −2 short dsine, dsine/da = dc/da / lab − sine a / |a|²
        w = 2.0 * kappa / creg
        gs = -2.0 * self.weight * short
        fc = -w * kappa * dcreg + gs / lab
        fa = w - gs * sine / np.where(aa > 0, aa, 1e-300)
        fb = w - gs * sine / np.where(bb > 0, bb, 1e-300)
        gax, gay = fa * ax + fc * by, fa * ay - fc * bx
        gbx, gby = fb * bx - fc * ay, fb * by + fc * ax
        gx = np.bincount(self.idx, np.concatenate([gax, gbx, -(gax + gbx)]), self.n)[:-1]
        gy = np.bincount(self.idx, np.concatenate([gay, gby, -(gay + gby)]), self.n)[:-1]
        return energy, np.column_stack([gx, gy]).ravel()


    def minimise(self, x, iterations, first_step, memory=8, tol=1e-7):
        """:func:`_lbfgs` on this energy from ``x`` (compiled whole when the
        kernel is there: the same steps and numbers)."""
        _kernels.load(len(self.base))
        if _kernels.lbfgs_energy is None or len(x) > _kernels.LBFGS_MAX:
            return _lbfgs(self, x, iterations, first_step, memory, tol)
        k = len(self.v)
        slots = (self.idx[2 * k:], self.idx[:k], self.idx[k:2 * k])
        return _kernels.lbfgs_energy(np.asarray(x, float), self.base, self.free, self.v, self.nx, self.pv, slots,
                                     self.n, self.delta2, self.target, self.weight, int(iterations),
                                     float(first_step), int(memory), float(tol))


def energy_kernel_agrees(kernel) -> bool:
    """Whether the compiled energy ``kernel`` (``_numba_kernels._corner_energy``)
    gives numpy's value and gradient bit for bit here, on random corners of
    every shape (folded, degenerate, of wildly different sizes). Its corner
    loop is vectorised: IEEE operations lane by lane, which no machine
    should round otherwise, but probed once rather than assumed."""
    rng = np.random.default_rng(2024)
    for n, q in ((9, 6), (64, 90), (300, 517)):
        points = rng.normal(size=(n, 2)) * 10 ** rng.uniform(-3, 3, (n, 1))
        quads = rng.integers(0, n, (q, 4))
        free = rng.random(n) < 0.7
        energy = _Energy(points, quads, free, 0.9, 100.0)
        k = len(energy.v)
        kappa, short = np.empty(k), np.empty(k)
        try:
            grad = kernel(energy.base, energy.v, energy.nx, energy.pv, energy.idx[2 * k:], energy.idx[:k],
                          energy.idx[k:2 * k], energy.n, energy.delta2, energy.target, energy.weight, kappa, short)
        except ZeroDivisionError:  # pragma: no cover - δ > 0 here
            return False
        value = float(np.dot(kappa, kappa) + energy.weight * np.dot(short, short))
        with np.errstate(all="ignore"):
            want_value, want_grad = energy.numpy_energy(energy.base)
        if np.float64(value).tobytes() != np.float64(want_value).tobytes() or grad.tobytes() != want_grad.tobytes():
            return False
    return True


def _lbfgs(fun, x, iterations, first_step, memory=8, tol=1e-7):
    """Minimise ``fun`` (returning value and gradient) from ``x``: L-BFGS
    with a backtracking (Armijo) line search, the first step moving the
    coordinate with the largest gradient by ``first_step``; stops after
    ``iterations`` or when a step gains less than ``tol`` relative."""
    f, g = fun(x)
    if float(np.abs(g).max(initial=0.0)) * first_step <= 1e-12 * abs(f):
        return x  # already at a minimum (a perfect grid): rounding noise is no direction
    s_hist, y_hist, ys_hist = [], [], []  # ys: each pair's y·s, kept (the same number each time)
    scaling = 1.0  # the newest pair's s·y / y·y
    for _ in range(iterations):
        d = -g  # a fresh array, updated in place below (the same values as new arrays)
        alphas = []
        for s, y, ys in zip(reversed(s_hist), reversed(y_hist), reversed(ys_hist)):
            a = np.dot(s, d) / ys
            alphas.append(a)
            d -= a * y
        if s_hist:
            d *= scaling
        for (s, y, ys), a in zip(zip(s_hist, y_hist, ys_hist), reversed(alphas)):
            d += s * (a - np.dot(y, d) / ys)
        slope = np.dot(g, d)
        if slope >= 0:  # not a descent direction: restart from the gradient
            s_hist, y_hist, ys_hist, d = [], [], [], -g
            slope = -np.dot(g, g)
            if slope == 0:
                break
        t = 1.0 if s_hist else first_step / max(float(np.abs(g).max()), 1e-300)
        while True:
            xn = x + t * d
            fn, gn = fun(xn)
            if fn <= f + 1e-4 * t * slope or t < 1e-12:
                break
            t *= 0.3
        if fn > f:
            break
        s, y = xn - x, gn - g
        sy, yy = np.dot(s, y), np.dot(y, y)
        if sy > 1e-12 * yy:
            s_hist.append(s)
            y_hist.append(y)
            ys_hist.append(np.dot(y, s))
            scaling = sy / yy
            if len(s_hist) > memory:
                for h in (s_hist, y_hist, ys_hist):
                    h.pop(0)
        done = f - fn <= tol * abs(f)
        x, f, g = xn, fn, gn
        if done:
            break
    return x


def _free_rows(n: int, quads: np.ndarray, rows: np.ndarray) -> tuple:
    """``(indptr, indices, degree)`` of the rows ``rows`` (ascending) of
    :func:`_adjacency`: what ``adj[rows].indptr``, ``adj[rows].indices`` and
    the rows' ``max(adj.sum(axis=1), 1)`` are, without building the sparse
    matrix. ``tocsr`` leaves the COO matrix canonical (each row's neighbours
    once, ascending), which is the order of the sorted unique keys
    ``row · n + column``; the sums of ones are neighbour counts. Compiled
    where the kernels are bound (the same arrays)."""
    q = np.asarray(quads, dtype=np.int64)
    if _kernels.free_rows is not None and _indexable(n, q):
        return _kernels.free_rows(n, q, np.asarray(rows, dtype=np.int64))
    a, b = q.ravel(), np.roll(q, -1, axis=1).ravel()
    keys = np.sort(np.concatenate([a * n + b, b * n + a]))
    first = np.ones(len(keys), dtype=bool)  # np.unique's values: each key's first copy in sorted order
    np.not_equal(keys[1:], keys[:-1], out=first[1:])
    row, col = np.divmod(keys[first], n)
    counts = np.bincount(row, minlength=n)
    keep = np.zeros(n, dtype=bool)
    keep[rows] = True
    indptr = np.zeros(len(rows) + 1, dtype=np.int64)
    np.cumsum(counts[rows], out=indptr[1:])
    return indptr, col[keep[row]], np.maximum(counts[rows], 1).astype(float)


def _laplace(points, quads, free, sweeps, rate=0.5):
    """Plain (unguarded) Jacobi Laplacian sweeps of the ``free`` nodes."""
    rows = np.nonzero(free)[0]
    out = points.copy()
    _kernels.load(len(points))
    if _kernels.laplace_sweeps is not None:  # the same sums in the same order, compiled
        indptr, indices, degree = _free_rows(len(points), quads, rows)
        _kernels.laplace_sweeps(out, rows, indptr, indices, degree, int(sweeps), float(rate))
        return out
    adj = _adjacency(len(points), quads)
    degree = np.maximum(np.asarray(adj.sum(axis=1)).ravel(), 1)[:, None]
    adj, degree = adj[rows], degree[rows]  # the free rows only (the same sums, in the same order)
    for _ in range(sweeps):
        out[rows] += rate * ((adj @ out) / degree - out[rows])
    return out


def relax(points: np.ndarray, quads: np.ndarray, movable: np.ndarray, target: float = 0.9,
          weight: float = 100.0, iterations: int = 40, warm: int = 60) -> np.ndarray:
    """The ``movable`` nodes moved to minimise :class:`_Energy` (L-BFGS):
    regular, unstretched cells, every corner pushed above ``target``; the
    start is ``warm`` plain Laplacian sweeps of ``points`` (or ``points``
    when those fold a quad). Returns that start when the result would fold
    a quad the points did not."""
    points = np.array(points, float)
    free = np.asarray(movable, bool)
    if not free.any() or not len(quads):
        return points
    start = _laplace(points, quads, free, warm) if warm > 0 else points
    if corner_jacobians(start, quads).min() <= 0 < corner_jacobians(points, quads).min():
        start = points
    origin, scale = _normalised(start, quads)
    unit = (start - origin) / scale
    energy = _Energy(unit, quads, free, target, weight)
    moved = energy.minimise(unit[free].ravel(), iterations, 0.1).reshape(-1, 2)
    out = start.copy()
    out[free] = origin + scale * moved
    if corner_jacobians(out, quads).min() <= 0 < corner_jacobians(points, quads).min():
        return start  # the Laplacian start (it folds nothing the points did not)
    return out
