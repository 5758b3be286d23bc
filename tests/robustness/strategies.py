"""Generated faces for the robustness checks (issue 8).

Every family is a plain function of a *source* of numbers, so the same code
serves hypothesis (:class:`DrawSource`: shrinkable examples) and the long
run in ``benchmarks/robustness.py`` (:class:`RandomSource`: a numpy
generator seeded per face, so any face can be replayed from its seed).
Each returns a :class:`~medial_cad.core.shapes.Shape` of exact lines and
circular arcs, simple by construction (candidates that cross themselves
are straightened or dropped while generating, never handed on), in a
roughly unit-sized box.

Transforms of a face (:func:`scaled`, :func:`restarted`) and the inputs
the pipeline takes (:func:`as_input`: the Shape, a shapely polygon, or an
OCC face in a tilted plane) complete the set.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import shapely
from hypothesis import strategies as st

from medial_cad.core.frame import Frame
from medial_cad.core.geometry import Arc, Line
from medial_cad.core.shapes import Shape

__all__ = [
    "DrawSource", "RandomSource", "FAMILIES", "generate", "faces", "scaled", "restarted",
    "as_input", "ring_of", "tilted_frame",
]


# -- sources of numbers ----------------------------------------------------------
class DrawSource:
    """Numbers drawn by hypothesis (inside ``st.composite``)."""

    def __init__(self, draw):
        self._draw = draw

    def integer(self, lo: int, hi: int) -> int:
        return self._draw(st.integers(lo, hi))

    def real(self, lo: float, hi: float) -> float:
        # a grid of 2^20 steps: shrinks towards ``lo``, and leaves out the
        # subnormal and bound-hugging floats st.floats favours, whose faces
        # are the hostile-input tests' business, not every family's
        step = self._draw(st.integers(0, 1 << 20))
        return lo + (hi - lo) * step / (1 << 20)

    def chance(self, p: float) -> bool:
        return self.real(0.0, 1.0) < p


class RandomSource:
    """Numbers from a seeded numpy generator (the long run)."""

    def __init__(self, seed: int):
        self._rng = np.random.default_rng(seed)

    def integer(self, lo: int, hi: int) -> int:
        return int(self._rng.integers(lo, hi + 1))

    def real(self, lo: float, hi: float) -> float:
        return float(self._rng.uniform(lo, hi))

    def chance(self, p: float) -> bool:
        return self.real(0.0, 1.0) < p


def _log_uniform(src, lo: float, hi: float) -> float:
    return math.exp(src.real(math.log(lo), math.log(hi)))


# -- helpers ---------------------------------------------------------------------
def _polyline(points) -> tuple:
    pts = np.asarray(points, dtype=float)
    return tuple(Line(a, b) for a, b in zip(pts, np.roll(pts, -1, axis=0)))


def ring_of(loop, per_curve: int = 24) -> np.ndarray:
    """(k, 2) points along a loop of curves (each curve's end left to the next)."""
    return np.concatenate([c.evaluate(np.linspace(c.t0, c.t1, per_curve + 1))[:-1] for c in loop])


def _simple(loop) -> bool:
    ring = ring_of(loop)
    return len(ring) >= 3 and shapely.LinearRing(ring).is_simple and shapely.Polygon(ring).area > 0


def _region(shape: Shape):
    return shapely.Polygon(ring_of(shape.outer), [ring_of(h) for h in shape.holes])


def _arc_through(a, b, sweep: float) -> Arc:
    """The circular arc from ``a`` to ``b`` whose tangent turns by ``sweep``
    (> 0: turning left, the centre left of the chord; in a counter-clockwise
    loop that bulges outwards)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    chord = b - a
    length = float(np.hypot(*chord))
    radius = length / (2 * math.sin(abs(sweep) / 2))
    mid = 0.5 * (a + b)
    normal = np.array([-chord[1], chord[0]]) / length  # left of a -> b
    # the centre lies on the left for a left (positive) turn
    offset = math.copysign(1.0, sweep) * radius * math.cos(abs(sweep) / 2)
    centre = mid + offset * normal
    start = math.atan2(a[1] - centre[1], a[0] - centre[0])
    return Arc(centre, radius, start, sweep)


def _star_points(src, n: int, r_lo: float, r_hi: float) -> np.ndarray:
    gaps = np.array([src.real(0.3, 1.0) for _ in range(n)])
    angles = src.real(0.0, 2 * math.pi) + 2 * math.pi * np.cumsum(gaps) / gaps.sum()
    radii = np.array([src.real(r_lo, r_hi) for _ in range(n)])
    return np.column_stack([radii * np.cos(angles), radii * np.sin(angles)])


# -- the families -------------------------------------------------------------------
def simple_polygon(src) -> Shape:
    """A random simple polygon, not star-shaped in general: the concave hull
    of random points (shapely's, ratio drawn), falling back to their convex hull."""
    n = src.integer(5, 24)
    pts = np.array([[src.real(0.0, 1.0), src.real(0.0, 1.0)] for _ in range(n)])
    hull = shapely.concave_hull(shapely.MultiPoint(pts), ratio=src.real(0.05, 0.8))
    if not isinstance(hull, shapely.Polygon) or hull.area < 0.02:
        hull = shapely.MultiPoint(pts).convex_hull
    if not isinstance(hull, shapely.Polygon) or hull.area < 0.02:
        hull = shapely.box(0.0, 0.0, 1.0, 0.6)
    ring = np.asarray(hull.exterior.coords)[:-1]
    return Shape("simple_polygon", _polyline(ring))


def star_polygon(src) -> Shape:
    """A star-shaped polygon with 3–14 vertices of random radius."""
    return Shape("star_polygon", _polyline(_star_points(src, src.integer(3, 14), 0.3, 1.0)))


def spiky_star(src) -> Shape:
    """A star with many concave corners: tips and notches alternate."""
    tips = src.integer(4, 14)
    angles = src.real(0.0, math.pi) + math.pi * np.arange(2 * tips) / tips
    angles = angles + np.array([src.real(-0.25, 0.25) * math.pi / tips for _ in range(2 * tips)])
    inner = src.real(0.25, 0.7)
    radii = np.array([src.real(0.8, 1.0) if i % 2 == 0 else inner * src.real(0.85, 1.15)
                      for i in range(2 * tips)])
    return Shape("spiky_star", _polyline(np.column_stack([radii * np.cos(angles), radii * np.sin(angles)])))


def _holes_in(src, outer_loop, count: int, name: str) -> Shape:
    """Up to ``count`` holes (circles or small regular polygons) placed in the
    face of ``outer_loop`` at least a drawn gap from everything else."""
    region = shapely.Polygon(ring_of(outer_loop))
    lo_x, lo_y, hi_x, hi_y = region.bounds
    size = max(hi_x - lo_x, hi_y - lo_y)
    holes = []
    for _ in range(count):
        for _attempt in range(6):
            radius = size * src.real(0.03, 0.2)
            centre = (src.real(lo_x, hi_x), src.real(lo_y, hi_y))
            gap = size * _log_uniform(src, 2e-3, 0.1)
            sides = src.integer(2, 8)
            if sides == 2:  # a circle
                loop = (Arc(centre, radius, src.real(0, 2 * math.pi), -2 * math.pi),)
            else:
                a = src.real(0, 2 * math.pi) - 2 * math.pi * np.arange(sides) / sides
                loop = _polyline(np.asarray(centre) + radius * np.column_stack([np.cos(a), np.sin(a)]))
            disc = shapely.Polygon(ring_of(loop))
            if region.buffer(-gap).contains(disc):
                region = region.difference(disc.buffer(gap))
                holes.append(loop)
                break
    return Shape(name, tuple(outer_loop), tuple(holes))


def polygon_with_holes(src) -> Shape:
    """A rectangle, star or random polygon with 1–3 random holes."""
    pick = src.integer(0, 2)
    if pick == 0:
        h = src.real(0.3, 1.0)
        outer = _polyline([(0, 0), (1, 0), (1, h), (0, h)])
    elif pick == 1:
        outer = _polyline(_star_points(src, src.integer(4, 10), 0.6, 1.0))
    else:
        outer = simple_polygon(src).outer
    return _holes_in(src, outer, src.integer(1, 3), "polygon_with_holes")


def lines_and_arcs(src) -> Shape:
    """A polygon some of whose edges are circular arcs bulging in or out, or
    with its corners rounded by tangent fillets."""
    pts = _star_points(src, src.integer(3, 8), 0.5, 1.0)
    n = len(pts)
    if src.chance(0.3):  # tangent fillets at every corner (G1 loop)
        return Shape("filleted_polygon", _filleted(src, pts))
    curves = []
    for i in range(n):
        a, b = pts[i], pts[(i + 1) % n]
        if src.chance(0.5):
            sweep = math.radians(src.real(5.0, 150.0)) * (1 if src.chance(0.5) else -1)
            curves.append(_arc_through(a, b, sweep))
        else:
            curves.append(Line(a, b))
    for _ in range(4):  # straighten arcs until the loop is simple
        if _simple(curves):
            break
        curves = [Line(c.start, c.end) if isinstance(c, Arc) and k % 2 == _ % 2 else c
                  for k, c in enumerate(curves)]
    else:
        curves = list(_polyline(pts))
    holes = ()
    if src.chance(0.3):
        return _holes_in(src, tuple(curves), 1, "lines_and_arcs")
    return Shape("lines_and_arcs", tuple(curves), holes)


def _filleted(src, pts) -> tuple:
    """Loop of lines and tangent arcs rounding every corner of a convex-or-not polygon."""
    n = len(pts)
    if _signed_area(pts) < 0:
        pts = pts[::-1]
    cut = [src.real(0.05, 0.45) for _ in range(n)]  # share of each adjacent edge the fillet eats
    starts, ends, arcs = [], [], []
    for i in range(n):
        prev_p, p, next_p = pts[i - 1], pts[i], pts[(i + 1) % n]
        u = (prev_p - p) / np.linalg.norm(prev_p - p)
        v = (next_p - p) / np.linalg.norm(next_p - p)
        half = 0.5 * math.acos(float(np.clip(u @ v, -1.0, 1.0)))
        if half > math.radians(89.0):  # nearly straight: no fillet
            arcs.append(None)
            starts.append(p)
            ends.append(p)
            continue
        d = cut[i] * min(np.linalg.norm(prev_p - p), np.linalg.norm(next_p - p))
        a, b = p + d * u, p + d * v
        turn = math.pi - 2 * half  # tangent turn, signed by the corner's convexity
        cross = u[0] * v[1] - u[1] * v[0]
        sweep = turn if cross < 0 else -turn
        arcs.append(_arc_through(a, b, sweep))
        starts.append(a)
        ends.append(b)
    loop = []
    for i in range(n):
        if arcs[i] is not None:
            loop.append(arcs[i])
        nxt = starts[(i + 1) % n]
        if np.linalg.norm(nxt - ends[i]) > 1e-12:
            loop.append(Line(ends[i], nxt))
    return tuple(loop)


def near_tangent_arcs(src) -> Shape:
    """Arcs meeting lines or each other almost tangentially: a slot whose end
    caps turn π − 2δ (δ from 0.01° to 5°, about the corner tolerance), or a
    rounded rectangle whose fillets stop δ short of tangency."""
    delta = math.radians(_log_uniform(src, 0.01, 5.0))
    length, width = 1.0, src.real(0.1, 0.6)
    sign = 1 if src.chance(0.5) else -1  # near-tangent at smooth side or a slightly sharp one
    if src.chance(0.5):
        w = width / 2
        sweep = math.pi - 2 * delta * sign if math.pi - 2 * delta * sign < 2 * math.pi else math.pi
        outer = (Line((0, -w), (length, -w)), _arc_through((length, -w), (length, w), sweep),
                 Line((length, w), (0, w)), _arc_through((0, w), (0, -w), sweep))
        return Shape("near_tangent_slot", outer)
    r = width * src.real(0.1, 0.45)
    sweep = math.pi / 2 - delta
    box = [(0, 0), (length, 0), (length, width), (0, width)]
    loop = []
    for i, p in enumerate(box):
        p = np.asarray(p, float)
        u = np.asarray(box[i - 1], float) - p
        v = np.asarray(box[(i + 1) % 4], float) - p
        u, v = u / np.linalg.norm(u), v / np.linalg.norm(v)
        loop.append(_arc_through(p + r * u, p + r * v, sweep))
    curves = []
    for i in range(4):
        curves.append(loop[i])
        curves.append(Line(loop[i].end, loop[(i + 1) % 4].start))
    return Shape("near_tangent_rounded", tuple(curves))


def thin_slivers(src) -> Shape:
    """Thin regions and narrow gaps: a sliver (aspect 1:20 to 1:1000), a
    C-shape with a narrow slot, or a hole a narrow gap from the outer loop."""
    thin = _log_uniform(src, 1e-3, 0.05)
    pick = src.integer(0, 2)
    if pick == 0:
        skew = src.real(-0.3, 0.3)
        return Shape("sliver", _polyline([(0, 0), (1, 0), (1 + skew, thin), (skew, thin)]))
    if pick == 1:
        h, depth = src.real(0.3, 1.0), src.real(0.2, 0.9)
        y0 = src.real(0.1, 0.9 - thin) * h
        return Shape("narrow_slot", _polyline([(0, 0), (1, 0), (1, y0), (1 - depth, y0),
                                               (1 - depth, y0 + thin * h), (1, y0 + thin * h), (1, h), (0, h)]))
    h = src.real(0.4, 1.0)
    radius = src.real(0.05, 0.45) * h
    centre = (src.real(0.1, 0.9), radius + thin * h)
    hole = (Arc(centre, radius, src.real(0, 2 * math.pi), -2 * math.pi),)
    if centre[0] - radius <= 0.0 or centre[0] + radius >= 1.0 or centre[1] + radius >= h:
        centre = (0.5, radius + thin * h)
        hole = (Arc(centre, radius, 0.0, -2 * math.pi),)
        h = max(h, 2 * radius + 2 * thin * h + 0.05)
    return Shape("narrow_gap_hole", _polyline([(0, 0), (1, 0), (1, h), (0, h)]), (hole,))


def short_edges(src) -> Shape:
    """Very short edges next to long ones: corners chamfered by ε, or an
    edge with a vertex ε from its end nudged off the line (ε from 1e-6 to 1e-2
    of the size)."""
    base = (_star_points(src, src.integer(3, 9), 0.5, 1.0) if src.chance(0.5)
            else np.array([(0, 0), (1, 0), (1, src.real(0.2, 1.0)), (0, src.real(0.2, 1.0))], float))
    if _signed_area(base) < 0:
        base = base[::-1]
    pts = []
    n = len(base)
    for i in range(n):
        p, prev_p, next_p = base[i], base[i - 1], base[(i + 1) % n]
        eps = _log_uniform(src, 1e-6, 1e-2)
        pick = src.integer(0, 3)
        if pick == 0:  # chamfer the corner by eps
            u = (prev_p - p) / np.linalg.norm(prev_p - p)
            v = (next_p - p) / np.linalg.norm(next_p - p)
            pts += [p + eps * u, p + eps * v]
        elif pick == 1:  # a vertex eps after the corner, nudged sideways by eps/2
            v = next_p - p
            v = v / np.linalg.norm(v)
            normal = np.array([-v[1], v[0]]) * (1 if src.chance(0.5) else -1)
            pts += [p, p + eps * v + 0.5 * eps * normal]
        else:
            pts.append(p)
    pts = np.asarray(pts)
    loop = _polyline(pts)
    if not _simple(loop):
        loop = _polyline(base)
    return Shape("short_edges", loop)


def _signed_area(xy) -> float:
    x, y = np.asarray(xy)[:, 0], np.asarray(xy)[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


FAMILIES = {
    "simple_polygon": simple_polygon,
    "star_polygon": star_polygon,
    "spiky_star": spiky_star,
    "polygon_with_holes": polygon_with_holes,
    "lines_and_arcs": lines_and_arcs,
    "near_tangent_arcs": near_tangent_arcs,
    "thin_slivers": thin_slivers,
    "short_edges": short_edges,
}


def generate(family: str, src) -> Shape:
    """A face of ``family`` from ``src`` (a source of numbers)."""
    return FAMILIES[family](src)


def faces(family: str) -> st.SearchStrategy:
    """Hypothesis strategy of Shapes of one family."""
    return st.composite(lambda draw: generate(family, DrawSource(draw)))()


# -- transforms ----------------------------------------------------------------------
def _moved(curve, factor: float, offset):
    offset = np.asarray(offset, float)
    if isinstance(curve, Line):
        return Line(curve.p0 * factor + offset, curve.p1 * factor + offset)
    if isinstance(curve, Arc):
        return Arc(curve.centre * factor + offset, curve.radius * factor, curve.start_angle, curve.sweep)
    raise TypeError(f"cannot move a {type(curve).__name__}")


def scaled(shape: Shape, factor: float, offset=(0.0, 0.0)) -> Shape:
    """The face scaled by ``factor`` about the origin, then moved by ``offset``."""
    outer = tuple(_moved(c, factor, offset) for c in shape.outer)
    holes = tuple(tuple(_moved(c, factor, offset) for c in h) for h in shape.holes)
    return Shape(shape.name, outer, holes)


def _split_curve(curve, at: float):
    """Two curves that together are ``curve``, split at the fraction ``at``."""
    if isinstance(curve, Line):
        mid = curve.p0 + at * (curve.p1 - curve.p0)
        return Line(curve.p0, mid), Line(mid, curve.p1)
    return (Arc(curve.centre, curve.radius, curve.start_angle, at * curve.sweep),
            Arc(curve.centre, curve.radius, curve.start_angle + at * curve.sweep, (1 - at) * curve.sweep))


def restarted(shape: Shape, shifts, reverse, split_closed: bool = True) -> Shape:
    """The same face with each loop starting ``shifts[i]`` curves later and
    run backwards where ``reverse[i]``. A loop of one closed curve (a full
    circle) is started half-way round instead."""
    loops = [shape.outer, *shape.holes]
    if not len(shifts) == len(reverse) == len(loops):
        raise ValueError(f"the face has {len(loops)} loops: give a shift and a direction for each")
    out = []
    for loop, shift, back in zip(loops, shifts, reverse):
        loop = list(loop)
        if len(loop) == 1 and split_closed and isinstance(loop[0], Arc):
            c = loop[0]
            loop = [Arc(c.centre, c.radius, c.start_angle + (0.5 + 0.1 * shift) * c.sweep, c.sweep)]
        else:
            k = shift % len(loop)
            loop = loop[k:] + loop[:k]
        if back:
            loop = [c.reversed() for c in reversed(loop)]
        out.append(tuple(loop))
    return Shape(shape.name, out[0], tuple(out[1:]))


def tilted_frame(src) -> Frame:
    """A right-handed orthonormal frame with a random normal and origin."""
    a = np.array([src.real(-1, 1) for _ in range(3)])
    b = np.array([src.real(-1, 1) for _ in range(3)])
    if np.linalg.norm(a) < 0.1:
        a = np.array([1.0, 0.0, 0.0])
    x = a / np.linalg.norm(a)
    y = b - (b @ x) * x
    if np.linalg.norm(y) < 0.1:
        y = np.cross(x, [0.0, 0.0, 1.0]) if abs(x[2]) < 0.9 else np.cross(x, [1.0, 0.0, 0.0])
    y = y / np.linalg.norm(y)
    origin = tuple(src.real(-100, 100) for _ in range(3))
    return Frame(origin, tuple(x), tuple(y))


@dataclasses.dataclass(frozen=True)
class Input:
    """What is handed to :func:`medial_cad.partition`: ``face`` and how it
    was made (``kind`` 'shape', 'shapely' or 'occ'; the OCC face's frame)."""

    face: object
    kind: str
    frame: Frame = Frame()


def as_input(shape: Shape, kind: str, frame: Frame = Frame()) -> Input:
    """The face as a built-in Shape, a shapely Polygon (lines only) or an OCC
    face built in ``frame`` (needs OCP)."""
    if kind == "shape":
        return Input(shape, kind)
    if kind == "shapely":
        if not all(isinstance(c, Line) for lp in (shape.outer, *shape.holes) for c in lp):
            raise ValueError("a shapely polygon carries lines only")
        rings = [[c.p0 for c in lp] for lp in (shape.outer, *shape.holes)]
        return Input(shapely.Polygon(rings[0], rings[1:]), kind)
    if kind == "occ":
        from medial_cad.cad.build import face_from_loops

        return Input(face_from_loops(shape.outer, shape.holes, frame), kind, frame)
    raise ValueError(f"unknown input kind {kind!r}")
