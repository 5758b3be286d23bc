"""Numba kernel: the sampling weights of a piece of a circular arc (see
:mod:`.jit`), for :func:`.block_pieces._sample_piece`. Imported there only
when :func:`.jit.kernels` says the kernels are in use and numba's cos, sin
and atan2 are numpy's bit for bit (:func:`._kernels_ellipse.trig_matches_numpy`).

The kernel does, element by element and in the same order, what the numpy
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

__all__ = ["arc_weights"]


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
