"""The boundary pieces of blocks, remembered per boundary: the
decomposition's trial cuts ask for the same pieces (their samples, end
tangents, arclength positions and Green integrals) again and again."""

from __future__ import annotations

import math
import weakref

import numpy as np

from .boundary import Boundary

_MEMO: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()


def _memo(b: Boundary) -> dict:
    """Per-boundary memory of the pieces every trial cut asks for again."""
    return _MEMO.setdefault(b, {})


def _arclength(b: Boundary, curve: int, param: float) -> float:
    """Arclength of a boundary point from its loop's first sample, remembered."""
    memo = _memo(b)
    key = ("s", int(curve), float(param))
    if key not in memo:
        memo[key] = float(b.locate([curve], [param])[1][0])
    return memo[key]


def _boundary_piece(b: Boundary, intervals: tuple) -> tuple:
    """(points, tangent at the start, tangent at the end) of the boundary
    between two nodes, as intervals (curve, t0, t1); remembered."""
    memo = _memo(b)
    key = ("b", intervals)
    if key not in memo:
        pts = np.concatenate([_sample(b, c, t0, t1) for c, t0, t1 in intervals])
        pts.setflags(write=False)
        c0, t0, _ = intervals[0]
        c1, _, t1 = intervals[-1]
        memo[key] = (pts, _tangent_at(b, c0, t0), _tangent_at(b, c1, t1))
    return memo[key]


def _tangent_at(b: Boundary, curve: int, param: float) -> np.ndarray:
    """``b.curves[curve].tangent(param)[0]``, remembered (read-only): a node
    inside a curve ends one boundary piece and starts the next."""
    memo = _memo(b)
    key = ("t", curve, param)
    if key not in memo:
        tangent = b.curves[curve].tangent(param)[0]
        tangent.setflags(write=False)
        memo[key] = tangent
    return memo[key]


def _sample(b: Boundary, curve: int, t0: float, t1: float) -> np.ndarray:
    """:func:`_sample_piece`, remembered (read-only: pieces share the array)."""
    memo = _memo(b)
    key = ("p", int(curve), float(t0), float(t1))
    if key not in memo:
        pts = _sample_piece(b, curve, t0, t1)
        pts.setflags(write=False)
        memo[key] = pts
    return memo[key]


def _sample_piece(b: Boundary, curve: int, t0: float, t1: float) -> np.ndarray:
    """Points along a piece of a curve, as dense as the boundary's samples:
    at most half its spacing apart and never turning more than 2.5° between
    points (placed by equal shares of length and turning, so a leading edge
    or a flap's nose stays round)."""
    crv = b.curves[curve]
    if crv.kind == "line":
        n = int(np.clip(np.ceil(float(crv.length_between(t0, t1)[0]) / b.spacing * 2) + 1, 8, 4000))
        return crv.evaluate(np.linspace(t0, t1, n))
    grid = np.linspace(t0, t1, 513)
    tangent = crv.derivative(grid)
    heading = np.unwrap(np.arctan2(tangent[:, 1], tangent[:, 0]))
    steps = np.linalg.norm(np.diff(crv.evaluate(grid), axis=0), axis=1) / (0.5 * b.spacing) \
        + np.abs(np.diff(heading)) / math.radians(2.5)
    weight = np.concatenate([[0.0], np.cumsum(steps)])
    n = int(np.clip(np.ceil(weight[-1]) + 1, 8, 4000))
    return crv.evaluate(np.interp(np.linspace(0.0, weight[-1], n), weight, grid))


_GREEN: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()


def _green(curve, t0: float, t1: float) -> float:
    """``curve.green(t0, t1)``, remembered: the decomposition's trial cuts
    ask for the same pieces again and again (a NURBS integral runs over all
    its knot spans)."""
    memo = _GREEN.setdefault(curve, {})
    key = (float(t0), float(t1))
    if key not in memo:
        memo[key] = curve.green(t0, t1)
    return memo[key]
