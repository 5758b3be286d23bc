"""Transfinite interpolation of one structured sub-block.

Given the node positions on the four sides of a logical rectangle — bottom
``B`` (ni+1 nodes, left to right), top ``T`` (ni+1, left to right), left
``L`` (nj+1, bottom to top) and right ``R`` (nj+1, bottom to top) — the
interior nodes are the discrete Coons patch

    P_ij = (1−η) B_i + η T_i + (1−ξ) L_j + ξ R_j
           − [(1−ξ)(1−η) P00 + ξ(1−η) P10 + (1−ξ)η P01 + ξη P11]

with (ξ, η)_ij from the sides' normalised arc lengths: ξ_ij blends the
bottom and top distributions, η_ij the left and right ones, solved together
so that grading on opposite sides is followed (Thompson, Soni & Weatherill,
*Handbook of grid generation*, ch. 3).
"""

from __future__ import annotations

import numpy as np

from . import _kernels
from ..core.fastnum import linspace, row_norms

__all__ = ["transfinite"]


def _arc_fraction(points: np.ndarray) -> np.ndarray:
    s = np.concatenate([[0.0], np.cumsum(row_norms(np.diff(points, axis=0)))])
    return s / s[-1] if s[-1] > 0 else linspace(0.0, 1.0, len(points))


def transfinite(bottom, right, top, left) -> np.ndarray:
    """(ni+1, nj+1, 2) node positions of a sub-block from its four sides
    (shapes above); the sides' own nodes are returned unchanged."""
    bottom, right, top, left = (np.asarray(a, float) for a in (bottom, right, top, left))
    ni, nj = len(bottom) - 1, len(left) - 1
    if len(top) != ni + 1 or len(right) != nj + 1:
        raise ValueError("opposite sides of a sub-block need equal node counts")
    if _kernels.transfinite is not None:  # the same numbers, compiled (bound by _kernels.load)
        return _kernels.transfinite(bottom, right, top, left)
    xb, xt = _arc_fraction(bottom), _arc_fraction(top)
    yl, yr = _arc_fraction(left), _arc_fraction(right)
    # ξ = (1−η) xb_i + η xt_i,  η = (1−ξ) yl_j + ξ yr_j  (solved exactly)
    xb_, xt_ = xb[:, None], xt[:, None]
    yl_, yr_ = yl[None, :], yr[None, :]
    den = 1.0 - (xt_ - xb_) * (yr_ - yl_)
    xi = (xb_ + yl_ * (xt_ - xb_)) / den
    eta = (yl_ + xb_ * (yr_ - yl_)) / den
    xi3, eta3 = xi[..., None], eta[..., None]
    p00, p10, p01, p11 = bottom[0], bottom[-1], top[0], top[-1]
    grid = ((1 - eta3) * bottom[:, None, :] + eta3 * top[:, None, :]
            + (1 - xi3) * left[None, :, :] + xi3 * right[None, :, :]
            - ((1 - xi3) * (1 - eta3) * p00 + xi3 * (1 - eta3) * p10
               + (1 - xi3) * eta3 * p01 + xi3 * eta3 * p11))
    grid[:, 0], grid[:, -1] = bottom, top
    grid[0, :], grid[-1, :] = left, right
    return grid
