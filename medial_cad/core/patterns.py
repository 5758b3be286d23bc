"""Corner patterns and mesh-flow types (paper §3.1, Figs. 5–6).

Corner pattern n_c
------------------
Near a corner of interior angle θ_c meshed with n_c quads, the mesh is the
image of a regular grid on a wedge of angle n_c π/2 under the conformal map
w = z^(n_c π / (2 θ_c)). The element size then behaves like
h ∝ r^(1 − n_c π/(2 θ_c)), so φ = −ln h has a point source at the corner whose
flux through the face's side of a small circle (angle θ_c) is

    s(n_c) = n_c π/2 − θ_c,

which is also the turn of the mesh's cross field around the corner relative
to the boundary tangents (Bunin's corner source). Minimising |s| gives
n_c = round(θ_c / (π/2)), that is

    ========  =================  ==================
    n_c       θ_c range          example
    ========  =================  ==================
    1         below 135°         90°, 120° (hexagon), 60°
    2         135° to 225°       a flat joint
    3         225° to 315°       an L-shape's reflex corner
    4         315° and above     a sharp trailing edge cut out of the face
    ========  =================  ==================

The paper also names n_c = 0 for tips sharper than 45°; a mesh cannot have
zero quads at a corner, so tips take n_c = 1 here (they are flare ends and
the flux balance still closes: a flare's flow type equals its corner's
pattern whenever both are computed by the same rounding).

Assigned crosses: along the corner's interior bisector for even n_c, and
offset by π/4 from it for odd n_c, so that the cross is aligned with both
edges when θ_c = n_c π/2.

Mesh-flow type
--------------
Between two boundary edges linked by a medial point of medial angle θ_m the
cross turns by n quarter turns, n = round((π − θ_m)/(π/2)) (paper eq. 6):
0 for θ_m above 135° (facing sides), 1 between 45° and 135° (a corner-like
turn), 2 below 45° (sides facing the same way, as near a curvature contact).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["corner_pattern", "corner_source", "flow_type"]


_HALF_TIE = 1e-6  # in quarter turns: how near a half-way angle counts as on it


def corner_pattern(angle) -> np.ndarray:
    """n_c for interior angles θ_c (radians), clipped to 1..4.

    An angle half-way between two patterns (135°, 225°, 315°, as at a
    regular octagon's corners) takes the one nearer n = 2 (the flatter:
    a regular octagon is meshed as a disc, an octagonal hole as a round
    one), whatever rounding noise its coordinates carry: equal corners get
    equal patterns."""
    if type(angle) is np.ndarray and angle.ndim == 1 and angle.dtype == np.float64 and len(angle) <= 64:
        out = _small_pattern(angle.tolist())
        if out is not None:
            return out
    x = np.asarray(angle, dtype=float) / (math.pi / 2)
    low, high = np.floor(x + 0.5 - _HALF_TIE), np.floor(x + 0.5 + _HALF_TIE)
    n = np.where(np.abs(low - 2) <= np.abs(high - 2), low, high)
    return np.clip(n, 1, 4).astype(np.int64)


def _small_pattern(angles):
    """:func:`corner_pattern` of a few finite angles on floats (the same
    quotients, sums and floors, element by element), or None."""
    quarter = math.pi / 2
    out = []
    for a in angles:
        if not math.isfinite(a):
            return None
        x = a / quarter
        low, high = math.floor(x + 0.5 - _HALF_TIE), math.floor(x + 0.5 + _HALF_TIE)
        n = low if abs(low - 2) <= abs(high - 2) else high
        out.append(min(max(n, 1), 4))
    return np.array(out, dtype=np.int64)


def corner_source(angle, n_c) -> np.ndarray:
    """Bunin's corner source s = n_c π/2 − θ_c (radians)."""
    return np.asarray(n_c) * (math.pi / 2) - np.asarray(angle, dtype=float)


def flow_type(medial_angle) -> np.ndarray:
    """Optimum mesh-flow n = round((π − θ_m)/(π/2)) between boundary edges (eq. 6)."""
    return np.floor((math.pi - np.asarray(medial_angle, dtype=float)) / (math.pi / 2) + 0.5).astype(np.int64)
