"""The boundary pieces of blocks, remembered per boundary: the
decomposition's trial cuts ask for the same pieces (their samples, end
tangents, arclength positions and Green integrals) again and again."""

from __future__ import annotations

import functools
import math
import weakref

import numpy as np

from . import jit
from .boundary import Boundary
from .curve_table import ARC, LINE
from .fastnum import linspace
from .geometry import _GAUSS_W, _GAUSS_X, Arc, Curve, Line, Nurbs, Reversed

_MEMO: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()


_LAST: list = [None, None]  # (weak reference to the boundary last asked for, its memo)


def _memo(b: Boundary) -> dict:
    """Per-boundary memory of the pieces every trial cut asks for again
    (the last boundary's at hand: a decomposition asks thousands of times)."""
    ref, memo = _LAST
    if ref is not None and ref() is b:
        return memo
    memo = _MEMO.setdefault(b, {})
    _LAST[:] = [weakref.ref(b, _forget_last), memo]
    return memo


def _forget_last(_ref) -> None:
    """A boundary gone: let its memo go too (at worst a later one's is
    dropped from hand, to be found again)."""
    _LAST[:] = [None, None]


def _arclength(b: Boundary, curve: int, param: float) -> float:
    """Arclength of a boundary point from its loop's first sample, remembered."""
    memo = _memo(b)
    key = ("s", int(curve), float(param))
    if key not in memo:
        memo[key] = _locate_one(b, int(curve), float(param))
    return memo[key]


def _locate_one(b: Boundary, curve: int, param: float) -> float:
    """``float(b.locate([curve], [param])[1][0])``. On a face with curves
    other than lines and arcs, with the kernels in use, that is the sample
    at or before the point (:func:`._kernels_nurbs.sample_at_or_before`)
    and its arclength plus the curve table's length from it: these are its
    steps for the one point, without its grouping of queries by curve (the
    same kernel, the same differences and products, the same curve's
    length_between on the same one-element arrays)."""
    table = b.curve_table
    if type(b) is not Boundary or not len(table.others) or jit.kernels(1) is None:
        return float(b.locate([curve], [param])[1][0])
    from ._kernels_nurbs import sample_at_or_before

    c, t = np.array([curve], dtype=np.int64), np.array([param], dtype=float)
    _, first, last, _ = b._sample_keys
    i = sample_at_or_before(c, t, first, last, b.param)
    ta = b.param[i]
    if table.kind[curve] == LINE:
        length = (t - ta) * table.scale[c]
    elif table.kind[curve] == ARC:
        length = (t - ta) * table.radius[c] * np.abs(table.sweep[c])
    else:
        length = table.curves[curve].length_between(ta, t)
    return float((b.arclength[i] + length)[0])


def _boundary_piece(b: Boundary, intervals: tuple) -> tuple:
    """(points, tangent at the start, tangent at the end, (angle of the
    first, angle back along the second)) of the boundary between two nodes,
    as intervals (curve, t0, t1); remembered."""
    memo = _memo(b)
    key = ("b", intervals)
    if key not in memo:
        pts = np.concatenate([_sample(b, c, t0, t1) for c, t0, t1 in intervals])
        pts.setflags(write=False)
        c0, t0, _ = intervals[0]
        c1, _, t1 = intervals[-1]
        start, end = _tangent_at(b, c0, t0), _tangent_at(b, c1, t1)
        memo[key] = (pts, start, end, (math.atan2(start[1], start[0]), math.atan2(-end[1], -end[0])))
    return memo[key]


def _tangent_at(b: Boundary, curve: int, param: float) -> np.ndarray:
    """``b.curves[curve].tangent(param)[0]``, remembered (read-only): a node
    inside a curve ends one boundary piece and starts the next."""
    memo = _memo(b)
    key = ("t", curve, param)
    if key not in memo:
        crv = b.curves[curve]
        nurbs = _nurbs_args(crv)
        trig = _cos_sin_kernels() if type(crv) is Arc else None
        if nurbs is not None:  # Curve.tangent in one kernel
            tangent = nurbs[0].nurbs_tangents(np.array([param], dtype=float), *nurbs[1:])[0]
        elif trig is not None:
            tangent = trig.arc_tangents(np.array([param], dtype=float), crv.start_angle, crv.sweep, crv.radius)[0]
        else:
            tangent = crv.tangent(param)[0]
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


def _count(x) -> int:
    """``int(np.clip(np.ceil(x) + 1, 8, 4000))``: the same integer for a
    finite x, numpy itself for another."""
    if not math.isfinite(x):
        return int(np.clip(np.ceil(x) + 1, 8, 4000))
    return min(max(math.ceil(x) + 1, 8), 4000)


def _diff(a: np.ndarray) -> np.ndarray:
    """``np.diff(a)`` of a 1-D array: ``a[1:] - a[:-1]``, which is what it
    computes, without its argument handling."""
    return a[1:] - a[:-1]


def _trig_kernels():
    """The kernels (:func:`.jit.kernels`) where they are already in use (a
    piece's 513 samples never load numba) and numba's cos, sin and atan2
    are numpy's here; else None."""
    k = jit.kernels(513)
    return k if k is not None and _trig_is_numpys() else None


def _cos_sin_kernels():
    """:func:`_trig_kernels` for the kernels that call cos and sin but not
    atan2 (an arc's points and tangents): where numba's cos and sin alone
    are numpy's."""
    k = jit.kernels(513)
    return k if k is not None and _cos_sin_are_numpys() else None


def _arc_kernel():
    """The compiled arc weights (:func:`._kernels_pieces.arc_weights`) where
    :func:`_trig_kernels` are there; else None."""
    k = _trig_kernels()
    return k.arc_weights if k is not None else None


def _wraps(arc, t0: float, t1: float) -> bool:
    """Whether the tangent's direction on the arc from t0 to t1 (an angle in
    (−π, π]) seems to pass ±π, so that the sampling turns need unwrapping:
    only which kernel to try first (:func:`._kernels_pieces.arc_weights`
    says whether it could do without)."""
    quarter = math.copysign(0.5 * math.pi, arc.sweep * arc.radius)
    a, b = sorted((arc.start_angle + arc.sweep * t0 + quarter, arc.start_angle + arc.sweep * t1 + quarter))
    if not (math.isfinite(a) and math.isfinite(b)):
        return False
    return math.pi + 2 * math.pi * math.ceil((a - math.pi) / (2 * math.pi)) <= b


def _nurbs_args(curve):
    """(kernels, then the curve's arguments to the NURBS kernels of
    :mod:`._kernels_blocks` after the parameters) where the kernels are
    in use (as for :func:`_trig_kernels`, the NURBS evaluations of numpy's
    code are then :func:`._kernels_nurbs.horner`'s) and ``curve`` is a NURBS
    or one reversed; else None."""
    form = _nurbs_form(curve)
    k = jit.kernels(513) if form is not None else None
    if k is None:
        return None
    flip, t01, base = form
    return k, flip, t01, base.t0, base.t1, base._inner, base._origin, base._value, base._first, base._rational


def _nurbs_form(curve):
    """(reversed, t0 + t1, the NURBS) of a NURBS curve or of one reversed,
    for the kernels of :mod:`._kernels_blocks`; None for other curves."""
    if type(curve) is Nurbs:
        return False, 0.0, curve
    if type(curve) is Reversed and type(curve.base) is Nurbs:
        return True, curve.t0 + curve.t1, curve.base
    return None


@functools.lru_cache(maxsize=None)
def _cos_sin_are_numpys() -> bool:
    """:func:`._kernels_ellipse.cos_sin_match_numpy` (imported once numba is in)."""
    from ._kernels_ellipse import cos_sin_match_numpy

    return cos_sin_match_numpy()


@functools.lru_cache(maxsize=None)
def _trig_is_numpys() -> bool:
    """:func:`._kernels_ellipse.trig_matches_numpy` (imported once numba is in)."""
    from ._kernels_ellipse import trig_matches_numpy

    return trig_matches_numpy()


def _sample_piece(b: Boundary, curve: int, t0: float, t1: float) -> np.ndarray:
    """Points along a piece of a curve, as dense as the boundary's samples:
    at most half its spacing apart and never turning more than 2.5° between
    points (placed by equal shares of length and turning, so a leading edge
    or a flap's nose stays round)."""
    crv = b.curves[curve]
    if crv.kind == "line":
        if type(crv) is Line:  # Line.length_between on floats: the same difference and product
            length = (float(t1) - float(t0)) * crv.length
        else:
            length = float(crv.length_between(t0, t1)[0])
        return crv.evaluate(linspace(t0, t1, _count(length / b.spacing * 2)))
    grid = linspace(t0, t1, 513)
    k = _trig_kernels()
    nurbs = _nurbs_args(crv) if k is not None else None
    if nurbs is not None:  # the numpy code below in kernels (Curve.evaluate and .derivative: horner's)
        weight = k.nurbs_weights(grid, *nurbs[1:], float(b.spacing))
        return k.nurbs_points(np.interp(linspace(0.0, weight[-1], _count(weight[-1])), weight, grid), *nurbs[1:])
    if type(crv) is Arc:
        if k is not None:
            (cx, cy) = crv.centre.tolist()
            args = (grid, crv.start_angle, crv.sweep, crv.radius, cx, cy, float(b.spacing))
            weight, ok = (None, False) if _wraps(crv, t0, t1) else k.arc_weights(*args)
            if not ok:  # the angles need unwrapping (the same weights where they do not)
                weight = k.arc_turn_weights(*args)
            t = np.interp(linspace(0.0, weight[-1], _count(weight[-1])), weight, grid)
            return k.arc_points(t, crv.start_angle, crv.sweep, crv.radius, cx, cy)  # Arc.evaluate
        # Arc.derivative and Arc.evaluate column by column (the same products
        # and sums), with one cosine and sine between them
        a = crv._angle(grid)
        cos, sin = np.cos(a), np.sin(a)
        rs = crv.radius * crv.sweep
        angle = np.arctan2(rs * cos, rs * -sin)
        ks = _cos_sin_kernels()
        if ks is not None:  # only numba's atan2 differs from numpy's: the rest of this compiled
            (cx, cy) = crv.centre.tolist()
            weight = ks.arc_weights_given(cos, sin, angle, crv.radius, cx, cy, float(b.spacing))
            t = np.interp(linspace(0.0, weight[-1], _count(weight[-1])), weight, grid)
            return ks.arc_points(t, crv.start_angle, crv.sweep, crv.radius, cx, cy)  # Arc.evaluate
        cx, cy = crv.centre
        x, y = cx + crv.radius * cos, cy + crv.radius * sin
        dx, dy = _diff(x), _diff(y)
        # np.linalg.norm of the chords along one axis: sqrt(dx · dx + dy · dy)
        length = np.sqrt(dx * dx + dy * dy)
    else:
        tangent, points = crv.derivative(grid), crv.evaluate(grid)
        angle = np.arctan2(tangent[:, 1], tangent[:, 0])
        chord = np.diff(points, axis=0)
        # np.linalg.norm(chord, axis=1) is this (its special case for one axis)
        length = np.sqrt(np.add.reduce(chord * chord, axis=1))
    turn = np.abs(_diff(angle))
    if not (turn < math.pi).all():  # else np.unwrap changes nothing (but the sign of a zero)
        turn = np.abs(np.diff(np.unwrap(angle)))
    steps = length / (0.5 * b.spacing) + turn / math.radians(2.5)
    weight = np.empty(len(steps) + 1)  # np.concatenate([[0.0], np.cumsum(steps)])
    weight[0] = 0.0
    np.cumsum(steps, out=weight[1:])
    n = _count(weight[-1])
    return crv.evaluate(np.interp(linspace(0.0, weight[-1], n), weight, grid))


_GREEN: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()


def _green(curve, t0: float, t1: float) -> float:
    """``curve.green(t0, t1)``, remembered: the decomposition's trial cuts
    ask for the same pieces again and again (a NURBS integral runs over all
    its knot spans)."""
    memo = _GREEN.setdefault(curve, {})
    key = (float(t0), float(t1))
    if key not in memo:
        memo[key] = _green_of(curve, t0, t1)
    return memo[key]


def face_area(b: Boundary) -> float:
    """``b.area`` (the face's Green integral over its curves, a cached
    property), made from the remembered curve integrals :func:`_green`
    (the same sum of the same values) and left in ``b``'s cache."""
    prop = type(b).__dict__.get("area")
    if "area" in b.__dict__ or not isinstance(prop, functools.cached_property) or prop.attrname != "area":
        return b.area
    value = float(sum(_green(c, c.t0, c.t1) for c in b.curves))
    b.__dict__["area"] = value
    return value


def _green_of(curve, ta: float, tb: float, pieces: int = 64) -> float:
    """``curve.green(ta, tb)`` with the same arithmetic, its break points
    made without a ``np.linspace`` call per knot span on a NURBS
    (:func:`_nurbs_breaks`); other curves ask their own ``green`` (lines and
    arcs: in closed form)."""
    if type(curve).green is not Curve.green:
        return curve.green(ta, tb, pieces)
    nurbs = _nurbs_args(curve) if Nurbs._breaks is _NURBS_BREAKS and Reversed._breaks is _REVERSED_BREAKS else None
    if nurbs is not None:  # the break points and the integrand below in one kernel
        base = curve.base if nurbs[1] else curve
        half, integrand, ok = nurbs[0].nurbs_green_terms(float(ta), float(tb), pieces, _knots(base), _GAUSS_X,
                                                         *nurbs[1:])
        if ok:
            return 0.5 * float(np.sum(half * (integrand @ _GAUSS_W)))
    if type(curve) is Nurbs and Nurbs._breaks is _NURBS_BREAKS:
        grid = _nurbs_breaks(curve, ta, tb, pieces)
    elif type(curve) is Reversed and type(curve.base) is Nurbs and Reversed._breaks is _REVERSED_BREAKS \
            and Nurbs._breaks is _NURBS_BREAKS:
        flip = curve._flip
        grid = flip(_nurbs_breaks(curve.base, float(flip(ta)[0]), float(flip(tb)[0]), pieces))
    else:
        return curve.green(ta, tb, pieces)
    # the rest as Curve.green
    a, b = grid[:-1], grid[1:]
    half, mid = 0.5 * (b - a), 0.5 * (a + b)
    t = (mid[:, None] + half[:, None] * _GAUSS_X[None, :]).ravel()
    p, d = curve.evaluate(t), curve.derivative(t)
    integrand = (p[:, 0] * d[:, 1] - p[:, 1] * d[:, 0]).reshape(len(a), len(_GAUSS_X))
    return 0.5 * float(np.sum(half * (integrand @ _GAUSS_W)))


_NURBS_BREAKS = Nurbs._breaks
_REVERSED_BREAKS = Reversed._breaks
_KNOTS: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()


def _nurbs_breaks(crv, ta: float, tb: float, pieces: int) -> np.ndarray:
    """``Nurbs._breaks``: the knot spans inside [ta, tb], each cut into
    ``per`` pieces, as np.linspace(a, b, per + 1) for each span gives them
    (i · ((b − a) / per) + a, the last b), in one array operation."""
    knots = _knots(crv)
    lo, hi = min(ta, tb), max(ta, tb)
    edges = np.concatenate([[lo], knots[(knots > lo) & (knots < hi)], [hi]])
    per = max(2, -(-pieces // max(len(edges) - 1, 1)))
    a, b = edges[:-1], edges[1:]
    step = (b - a) / per
    if not (step != 0).all():  # np.linspace's other branch (a span of zero length)
        return _NURBS_BREAKS(crv, ta, tb, pieces)
    rows = np.arange(per + 1, dtype=float)[None, :] * step[:, None]
    rows += a[:, None]
    rows[:, -1] = b
    grid = np.unique(rows.ravel())
    return grid if ta <= tb else grid[::-1]


def _knots(crv) -> np.ndarray:
    """``np.unique(crv.knots)`` of a NURBS, remembered."""
    knots = _KNOTS.get(crv)
    if knots is None:
        knots = _KNOTS[crv] = np.unique(np.asarray(crv.knots, float))
    return knots


def _point(b: Boundary, curve: int, param: float) -> np.ndarray:
    """``b.curves[curve].evaluate(param)[0]``, a NURBS's or an arc's in one
    kernel (an arc's where :func:`_cos_sin_kernels` are there)."""
    crv = b.curves[curve]
    nurbs = _nurbs_args(crv)
    if nurbs is not None:
        return nurbs[0].nurbs_points(np.array([param], dtype=float), *nurbs[1:])[0]
    trig = _cos_sin_kernels() if type(crv) is Arc else None
    if trig is not None:
        (cx, cy) = crv.centre.tolist()
        return trig.arc_points(np.array([param], dtype=float), crv.start_angle, crv.sweep, crv.radius, cx, cy)[0]
    return crv.evaluate(param)[0]
