"""Numba kernel: closest points on an elliptic arc (see :mod:`.jit`).
Imported by :meth:`.geometry.EllipticArc.closest` only when
:func:`.jit.kernels` says the kernels are in use and :func:`usable` holds.

The kernel mirrors the numpy iteration of ``EllipticArc.closest``
operation for operation: every point steps together and all stop when all
have converged (the numpy loop's test), then each takes the nearer end.
Two things could make it differ from numpy, and :func:`usable` rules both
out: the rotation's product (numpy's matmul, which BLAS may compute with
fused multiply-adds) is reproduced exactly only where the rotation matrix
holds nothing but 0 and ±1 (every product is then exact, in any order);
and numba's ``math.cos``/``math.sin`` must be numpy's ``np.cos``/``np.sin``
bit for bit, which a probe checks once a process
(:func:`cos_sin_match_numpy`; numpy may use its own SIMD routines on some
CPUs).
"""

from __future__ import annotations

import functools
import math

import numba
import numpy as np

__all__ = ["closest", "usable", "trig_matches_numpy", "cos_sin_match_numpy"]

_jit = numba.njit(cache=True, nogil=True, error_model="numpy")


@_jit
def _trig(t, y, x):
    c = np.empty_like(t)
    s = np.empty_like(t)
    a = np.empty_like(y)
    for i in range(len(t)):
        c[i] = math.cos(t[i])
        s[i] = math.sin(t[i])
    for i in range(len(y)):
        a[i] = math.atan2(y[i], x[i])
    return c, s, a


@functools.lru_cache(maxsize=None)
def _trig_probe() -> tuple:
    """(cos and sin, atan2): whether numba's equal numpy's ``np.cos`` and
    ``np.sin``, and its ``np.arctan2``, on a spread of arguments. (They can
    differ apart: on an AVX-512 AMD EPYC numpy's SIMD arctan2 differs from
    the C library's in the last bit for 1.7 % of the probe's arguments,
    while its cos and sin are the C library's.)"""
    rng = np.random.default_rng(17)
    t = np.concatenate([rng.uniform(-7.0, 7.0, 20000), rng.uniform(-1e-4, 1e-4, 2000),
                        rng.uniform(-1e4, 1e4, 2000), np.linspace(0.0, 2 * math.pi, 4097),
                        [0.0, -0.0, math.pi, -math.pi, 0.5 * math.pi, 2 * math.pi]])
    y = np.concatenate([rng.normal(size=20000) * 10 ** rng.uniform(-6, 3, 20000), [0.0, -0.0, 1.0, -1.0, 0.0]])
    x = np.concatenate([rng.normal(size=20000) * 10 ** rng.uniform(-6, 3, 20000), [1.0, -1.0, 0.0, 0.0, -0.0]])
    c, s, a = _trig(t, y, x)
    return (bool(np.array_equal(c, np.cos(t)) and np.array_equal(s, np.sin(t))),
            bool(np.array_equal(a, np.arctan2(y, x))))


def cos_sin_match_numpy() -> bool:
    """Whether numba's cos and sin equal numpy's (:func:`_trig_probe`): the
    kernels that call those two but not atan2 stand in for numpy code only
    where they do."""
    return _trig_probe()[0]


def trig_matches_numpy() -> bool:
    """Whether numba's cos, sin and atan2 equal numpy's cos, sin and
    arctan2 (:func:`_trig_probe`; the kernels that call atan2 too stand in
    for numpy code only where they do)."""
    return all(_trig_probe())


def usable(rot) -> bool:
    """Whether the kernel gives numpy's numbers for an arc of rotation
    matrix ``rot`` (see the module docstring)."""
    return bool(np.all((rot == 0.0) | (np.abs(rot) == 1.0))) and cos_sin_match_numpy()


@_jit
def closest(points, hint, cx, cy, a, b, r00, r01, r10, r11, t0, t1, tol):
    """EllipticArc.closest of ``points`` (k, 2) from ``hint`` (k,): (k,)
    parameters. ``_stack(x, y)`` is (a x r00 + b y r01, a x r10 + b y r11)."""
    n = len(points)
    t = np.empty(n)
    for k in range(n):
        h = hint[k]
        if h < t0:
            h = t0
        if h > t1:
            h = t1
        t[k] = h
    t_new = np.empty(n)
    for _ in range(12):
        done = True
        for k in range(n):
            tk = t[k]
            cos, sin = math.cos(tk), math.sin(tk)
            ax, by = a * cos, b * sin
            lx, ly = ax * r00 + by * r01, ax * r10 + by * r11
            ax, by = a * -sin, b * cos
            d1x, d1y = ax * r00 + by * r01, ax * r10 + by * r11
            dx, dy = (cx + lx) - points[k, 0], (cy + ly) - points[k, 1]
            f = d1x * dx + d1y * dy
            speed2 = d1x * d1x + d1y * d1y
            fp = ((-lx) * dx + (-ly) * dy) + speed2
            if not fp > 1e-300:
                fp = speed2
            tn = tk - f / fp
            if tn < t0:
                tn = t0
            if tn > t1:
                tn = t1
            t_new[k] = tn
            if not abs(tn - tk) <= tol:
                done = False
        for k in range(n):
            t[k] = t_new[k]
        if done:
            break
    # Curve._or_nearer_end: an end where it is nearer
    ends = np.empty((2, 2))
    for e in range(2):
        te = t0 if e == 0 else t1
        cos, sin = math.cos(te), math.sin(te)
        ax, by = a * cos, b * sin
        ends[e, 0] = cx + (ax * r00 + by * r01)
        ends[e, 1] = cy + (ax * r10 + by * r11)
    for k in range(n):
        tk = t[k]
        cos, sin = math.cos(tk), math.sin(tk)
        ax, by = a * cos, b * sin
        px, py = cx + (ax * r00 + by * r01), cy + (ax * r10 + by * r11)
        dx, dy = px - points[k, 0], py - points[k, 1]
        best = math.sqrt(dx * dx + dy * dy)
        for e in range(2):
            dx, dy = ends[e, 0] - points[k, 0], ends[e, 1] - points[k, 1]
            dist = math.sqrt(dx * dx + dy * dy)
            if dist < best:
                tk = t0 if e == 0 else t1
                best = dist
        t[k] = tk
    return t
