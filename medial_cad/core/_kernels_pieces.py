"""Numba kernels of the decomposition's geometry, in the namespace
:func:`.jit.kernels` gives (its callers use them only once the kernels are
in use):

* :func:`arc_weights`, the sampling weights of a piece of a circular arc
  for :func:`.block_pieces._sample_piece`, only where numba's cos, sin and
  atan2 are numpy's bit for bit (:func:`._kernels_ellipse.trig_matches_numpy`);
* :func:`chord_crossings`, where a ray crosses the chords of the boundary
  samples, for :func:`.rays._boundary_hit` (plain arithmetic: no probe).

The arc kernel does, element by element and in the same order, what the numpy
code there does to the 513 grid parameters: the angle, one cosine and sine,
the tangent's direction (atan2), the chords' lengths and the turns between
samples, the steps and their running sum. Every operation is one IEEE
operation on the same operands (numba leaves products and sums unfused
without ``fastmath``), and the running sum is numpy's ``cumsum``, left to
right.
"""

from __future__ import annotations

import math

import numba
import numpy as np

__all__ = ["arc_weights", "chord_crossings"]


@numba.njit(cache=True, nogil=True, error_model="numpy")
def arc_weights(grid, start_angle, sweep, radius, cx, cy, spacing):
    """(weight (n,), ok): the cumulative sampling weight of the arc at the
    ``grid`` parameters (weight[0] = 0), and whether every turn between
    samples is below π (else the caller unwraps the angles with numpy)."""
    n = len(grid)
    rs = radius * sweep
    half = 0.5 * spacing
    degree = math.radians(2.5)
    weight = np.empty(n)
    weight[0] = 0.0
    a = start_angle + sweep * grid[0]
    c, s = math.cos(a), math.sin(a)
    px, py = cx + radius * c, cy + radius * s
    pa = math.atan2(rs * c, rs * -s)
    ok = True
    total = 0.0
    for i in range(1, n):
        a = start_angle + sweep * grid[i]
        c, s = math.cos(a), math.sin(a)
        x, y = cx + radius * c, cy + radius * s
        angle = math.atan2(rs * c, rs * -s)
        dx, dy = x - px, y - py
        turn = abs(angle - pa)
        if not turn < math.pi:
            ok = False
        step = math.sqrt(dx * dx + dy * dy) / half + turn / degree
        total = step if i == 1 else total + step
        weight[i] = total
        px, py, pa = x, y, angle
    return weight, ok


@numba.njit(cache=True, nogil=True, error_model="numpy")
def chord_crossings(side, along, same):
    """(k, approx): the i (ascending) where the samples' signed distances
    ``side`` to the ray's line change sign (or touch 0) between samples i and
    i + 1 of one curve (``same[i]``) and one of the two lies ahead
    (max(along) > 0), with the chord's estimate of the distance along the
    ray there: numpy's ``sign``, ``maximum`` (nan wins) and the estimate's
    division, product and sum, in its order."""
    n = len(side)
    k = np.empty(max(n - 1, 0), dtype=np.int64)
    approx = np.empty(max(n - 1, 0))
    m = 0
    for i in range(n - 1):
        if not same[i]:
            continue
        s0, s1 = side[i], side[i + 1]
        g0 = 1.0 if s0 > 0 else (-1.0 if s0 < 0 else (0.0 if s0 == 0 else s0))
        g1 = 1.0 if s1 > 0 else (-1.0 if s1 < 0 else (0.0 if s1 == 0 else s1))
        if not g0 * g1 <= 0:
            continue
        a0, a1 = along[i], along[i + 1]
        if a0 != a0 or a1 != a1 or not (a0 if a0 >= a1 else a1) > 0:
            continue
        w = s0 / (1.0 if s0 == s1 else s0 - s1)
        approx[m] = a0 + w * (a1 - a0)
        k[m] = i
        m += 1
    return k[:m], approx[:m]
