"""Element size along the boundary: a target size h, refined where the
boundary curves.

A chord c on a curve of curvature κ strays from it by about κ c² / 8; keeping
that under ``sagitta`` × h allows c <= sqrt(8 sagitta h / |κ|). Nodes along a
boundary edge equidistribute the density

    ρ(s) = sqrt(1 / h² + |κ(s)| / (8 sagitta h))

(intervals per unit length): spacing h on straight parts, finer at an
aerofoil's nose, and ∫ ρ ds is the edge's goal in the interval assignment;
∫ sqrt(|κ| / (8 sagitta h)) ds, rounded up, is a hard lower bound on its count.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..core.geometry import Arc, Line
from ..core.fastnum import linspace
from ._arrays import interp

__all__ = ["Sizing"]

_SUM = np.add.reduce  # np.sum of a 1-D array (the same pairwise sum), without its dispatch


def _sqrt(x: float):
    """``np.sqrt(x)`` of a float, as a number: math.sqrt's root, correctly
    rounded like numpy's, without a numpy scalar (numpy's nan below 0)."""
    return math.sqrt(x) if x >= 0 else np.sqrt(x)


def _constant_curvature(curve):
    """|κ| of a line or an arc: the number ``np.abs(curve.curvature(t))``
    gives at every t (0.0; |copysign(1 / r, sweep)|), or None for a curve
    whose curvature varies."""
    kind = type(curve)
    if kind is Line:
        return 0.0
    if kind is Arc:
        return abs(math.copysign(1.0 / curve.radius, curve.sweep))
    return None


@dataclasses.dataclass(frozen=True)
class Sizing:
    """Target size ``size`` (h, absolute) and curvature rule ``sagitta`` (fraction of h)."""

    size: float
    sagitta: float
    _memo: dict = dataclasses.field(default_factory=dict, init=False, repr=False, compare=False)

    def _samples(self, curve, t0: float, t1: float, k: int = 256):
        # the goal and the node placement of one edge sample it alike: once
        key = (id(curve), float(t0), float(t1), int(k))
        hit = self._memo.get(key)
        if hit is not None and hit[0] is curve:
            return hit[1]
        grid = linspace(t0, t1, k + 1)
        ds = curve.length_between(grid[:-1], grid[1:])
        constant = _constant_curvature(curve)
        if constant is not None:  # the same array, without the midpoints and the curve's call
            kappa = np.full(k, constant)
        else:
            kappa = np.abs(curve.curvature(0.5 * (grid[:-1] + grid[1:])))
        self._memo[key] = (curve, (grid, ds, kappa))
        return grid, ds, kappa

    def _weights(self, curve, t0: float, t1: float):
        # ρ Δs of each sample interval: the goal's sum and the placement's
        # running sum of the same numbers, computed once
        key = ("w", id(curve), float(t0), float(t1))
        hit = self._memo.get(key)
        if hit is not None and hit[0] is curve:
            return hit[1]
        grid, ds, kappa = self._samples(curve, t0, t1)
        constant = _constant_curvature(curve)
        if constant is not None:  # ρ is one number: the same IEEE operations once, not per sample
            w = _sqrt(1.0 / self.size ** 2 + constant / (8.0 * self.sagitta * self.size)) * ds
        else:
            w = self.density(kappa) * ds
        self._memo[key] = (curve, w)
        return w

    def density(self, kappa) -> np.ndarray:
        """ρ: intervals per unit length at curvature ``kappa``."""
        return np.sqrt(1.0 / self.size ** 2 + np.abs(kappa) / (8.0 * self.sagitta * self.size))

    def goal_and_least(self, curve, t0: float, t1: float) -> tuple:
        """(∫ ρ ds, fewest intervals the curvature rule allows) over ``[t0, t1]``."""
        goal = float(_SUM(self._weights(curve, t0, t1)))
        constant = _constant_curvature(curve)
        if constant is not None:
            rate = _sqrt(constant / (8.0 * self.sagitta * self.size))
            if rate == 0.0 and math.isfinite(goal) and 1.0 / self.size ** 2 > 0:
                # a line: the sum of 0 · ds is ±0 for finite ds (which a finite
                # goal, the sum of ρ ds with ρ > 0, guarantees): the count is 1
                return goal, 1
            least = float(_SUM(rate * self._samples(curve, t0, t1)[1]))
        else:
            _, ds, kappa = self._samples(curve, t0, t1)
            least = float(_SUM(np.sqrt(kappa / (8.0 * self.sagitta * self.size)) * ds))
        return goal, max(1, int(math.ceil(least - 1e-9)))

    def params(self, curve, t0: float, t1: float, n: int) -> np.ndarray:
        """(n + 1,) parameters in ``[t0, t1]`` equidistributing ρ."""
        grid = self._samples(curve, t0, t1)[0]
        w = self._weights(curve, t0, t1)
        cum = np.empty(len(w) + 1)  # np.concatenate([[0.0], np.cumsum(w)])
        cum[0] = 0.0
        np.cumsum(w, out=cum[1:])
        t = interp(linspace(0.0, cum[-1], n + 1), cum, grid)
        t[0], t[-1] = t0, t1
        return t
