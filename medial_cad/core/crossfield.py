"""The boundary-aligned cross field, as one unwrapped angle along each loop.

Ψ(s) is the absolute angle of the mesh's cross at arclength ``s`` of a loop
(crosses repeat every π/2, so only Ψ mod π/2 is a direction; the unwrapped
value carries the turning). Along smooth boundary Ψ follows the tangent; at a
corner it turns by Bunin's corner source n_c π/2 − θ_c instead of the
tangent's exterior angle π − θ_c, half before the corner point and half after
it, so that at the corner itself it points along the corner's assigned cross
(the bisector for even n_c, π/4 off it for odd n_c).

Going once round a loop Ψ changes by ±2π − Σ (2 − n_c) π/2: a multiple of
π/2, so Ψ mod π/2 is single-valued. Summing over all loops gives the index
theorem Σ k = Σ (2 − n_c) − 4χ.
"""

from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np

from .boundary import Boundary
from .geometry import Line
from .patterns import corner_source

__all__ = ["CrossAngles", "wrap_quarter", "atan2_is_elementwise"]

QUARTER = math.pi / 2


def wrap_quarter(angle) -> np.ndarray:
    """The representative of ``angle`` mod π/2 in [−π/4, π/4)."""
    return np.mod(np.asarray(angle, dtype=float) + QUARTER / 2, QUARTER) - QUARTER / 2


@functools.lru_cache(maxsize=None)
def atan2_is_elementwise() -> bool:
    """Whether ``np.arctan2`` gives each element of strided arrays the angle
    it gives it alone (a SIMD loop could treat lanes and a tail apart):
    :meth:`CrossAngles.at` takes the angles of all its points in one call,
    and singularities._flow_types those of all edges, only where this probe
    finds so."""
    u = np.random.default_rng(29).standard_normal((517, 2)) * np.logspace(-6, 6, 517)[:, None]
    ang = np.arctan2(u[:, 1], u[:, 0])
    return all(np.arctan2(u[i:i + 1, 1], u[i:i + 1, 0])[0] == ang[i] for i in range(len(u)))


def _wrap_pi(angle):
    return np.mod(np.asarray(angle) + math.pi, 2 * math.pi) - math.pi


def _angle(v):
    return np.arctan2(v[..., 1], v[..., 0])


@dataclasses.dataclass(frozen=True, eq=False)
class CrossAngles:
    """Ψ at the samples of a boundary, and at any touching point.

    Attributes
    ----------
    boundary : Boundary
    at_sample : (n,) float64 — Ψ just after each sample (after a corner's jump)
    loop_total : (L,) float64 — change of Ψ once round each loop
    corner_jump : (c,) float64 — n_c π/2 − θ_c at each corner
    """

    boundary: Boundary
    at_sample: np.ndarray
    loop_total: np.ndarray
    corner_jump: np.ndarray

    @classmethod
    def of(cls, boundary: Boundary) -> "CrossAngles":
        b = boundary
        n = len(b.points)
        out_angle = _angle(b.tangents)
        # incoming tangent at every sample: the outgoing one, except at the
        # start of a curve, where it is the previous curve's end tangent
        in_angle = out_angle.copy()
        prev_c, _ = b._curve_neighbours
        starts = np.nonzero(b.param == b.curve_t0[b.curve])[0]
        for s in starts:
            prev = b.curves[prev_c[b.curve[s]]]
            in_angle[s] = _angle(prev.tangent_at_end())
        jump = corner_source(b.corners.angle, b.corners.n_c)
        jump_at = np.zeros(n)
        jump_at[b.corners.sample] = jump
        nxt = b.next_sample
        # step from sample i to next(i): smooth turning, then the jump at next(i)
        step = _wrap_pi(in_angle[nxt] - out_angle) + jump_at[nxt]
        # a sample that is not a corner but starts a curve: the smooth join's
        # (sub-tolerance) tangent change counts as turning
        smooth_join = np.zeros(n)
        mask = np.ones(n, dtype=bool)
        mask[b.corners.sample] = False
        smooth_join[mask] = _wrap_pi(out_angle[mask] - in_angle[mask])
        step = step + smooth_join[nxt]
        at = np.zeros(n)
        totals = np.zeros(b.n_loops)
        for lp in range(b.n_loops):
            a, e = b.loop_offsets[lp], b.loop_offsets[lp + 1]
            at[a] = out_angle[a]
            at[a + 1:e] = out_angle[a] + np.cumsum(step[a:e - 1])
            totals[lp] = step[a:e].sum()
        return cls(b, at, totals, jump)

    def at(self, curve, param, corner) -> tuple[np.ndarray, np.ndarray]:
        """Ψ and loop arclength at touching points.

        Parameters
        ----------
        curve, param : (k,) — the touching point on the exact boundary
        corner : (k,) int — its corner index, or -1

        Returns
        -------
        psi : (k,) float64 ; s : (k,) float64 (arclength from the loop's first sample)
        """
        b = self.boundary
        curve = np.asarray(curve, dtype=np.int64)
        param = np.asarray(param, dtype=float)
        corner = np.asarray(corner, dtype=np.int64)
        i, s = b.locate(curve, param)
        if atan2_is_elementwise():
            # a line's tangent is one kept vector: its angle once per boundary;
            # the other curves' tangents curve by curve, then one subtraction
            is_line, line_angle = self._line_angles
            tangent = line_angle[curve]
            others = curve[~is_line[curve]]
            for ci in sorted(set(others.tolist())):
                sel = np.nonzero(curve == ci)[0]
                tangent[sel] = _angle(b.curves[ci].tangent(param[sel]))
            psi = self.at_sample[i] + _wrap_pi(tangent - _angle(b.tangents[i]))
        else:
            psi = np.zeros(len(curve))
            for ci in sorted(set(curve.tolist())):  # np.unique(curve)'s order
                sel = np.nonzero(curve == ci)[0]
                tangent = _angle(b.curves[ci].tangent(param[sel]))
                psi[sel] = self.at_sample[i[sel]] + _wrap_pi(tangent - _angle(b.tangents[i[sel]]))
        at_corner = corner >= 0
        if at_corner.any():
            cs = b.corners.sample[corner[at_corner]]
            psi[at_corner] = self.at_sample[cs] - 0.5 * self.corner_jump[corner[at_corner]]
            s[at_corner] = b.arclength[cs]
        return psi, s

    @functools.cached_property
    def _line_angles(self) -> tuple:
        """Which curves are lines (c,) and the angle of each line's tangent
        (c,; 0 elsewhere): ``Line.tangent`` is the same kept unit vector at
        every parameter."""
        curves = self.boundary.curves
        is_line = np.array([type(c) is Line for c in curves], dtype=bool)
        units = np.array([c.tangent(np.array([c.t0]))[0] if type(c) is Line else (1.0, 0.0) for c in curves],
                         dtype=float).reshape(-1, 2)
        return is_line, np.where(is_line, _angle(units), 0.0)

    def loop_of(self, curve) -> np.ndarray:
        return self.boundary.curve_loop[np.asarray(curve, dtype=np.int64)]

    def along(self, x: tuple, y: tuple, tol: float) -> np.ndarray:
        """Turn of Ψ walking the boundary forward (face on the left) from x to y.

        ``x`` and ``y`` are ``(psi, s, loop)`` triples of arrays on the same
        loops; a forward distance within ``tol`` of zero is zero (no lap).
        """
        psi_x, s_x, loop = x
        psi_y, s_y, _ = y
        forward = s_y - s_x
        lap = forward < -tol
        return psi_y - psi_x + np.where(lap, self.loop_total[loop], 0.0)
