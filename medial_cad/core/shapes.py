"""Built-in faces: the paper's test set and the usual known-answer shapes.

Every function returns a :class:`Shape` (loops of exact curves, no CAD kernel
needed); ``shape.boundary()`` samples it.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..options import DEFAULT_OPTIONS, Options
from .boundary import Boundary
from .geometry import Arc, EllipticArc, Line, Nurbs

__all__ = [
    "Shape", "rectangle", "l_shape", "disc", "stadium", "annulus", "ellipse",
    "regular_polygon", "naca4", "two_element_aerofoil", "plate_with_holes",
    "dipped_rectangle", "indents", "rounded_rectangle", "d_shape", "paper_set",
]


@dataclasses.dataclass(frozen=True)
class Shape:
    """A face as loops of curves: ``outer`` and ``holes`` (tuples of Curve)."""

    name: str
    outer: tuple
    holes: tuple = ()

    def boundary(self, spacing: float | None = None, options: Options = DEFAULT_OPTIONS) -> Boundary:
        return Boundary.from_loops(self.outer, self.holes, spacing=spacing, options=options)


def _polyline(points) -> tuple:
    pts = np.asarray(points, dtype=float)
    return tuple(Line(a, b) for a, b in zip(pts, np.roll(pts, -1, axis=0)))


def rectangle(width: float = 100.0, height: float = 25.0) -> Shape:
    """Axis-aligned rectangle with its lower-left corner at the origin."""
    return Shape("rectangle", _polyline([(0, 0), (width, 0), (width, height), (0, height)]))


def l_shape(size: float = 100.0, arm: float = 40.0) -> Shape:
    """An L: a ``size`` square less its upper-right part, arms ``arm`` wide."""
    s, a = size, arm
    return Shape("l_shape", _polyline([(0, 0), (s, 0), (s, a), (a, a), (a, s), (0, s)]))


def disc(radius: float = 30.0, centre=(0.0, 0.0)) -> Shape:
    return Shape("disc", (Arc(centre, radius, 0.0, 2 * math.pi),))


def stadium(length: float = 100.0, width: float = 30.0) -> Shape:
    """A rectangle ``length`` x ``width`` with semicircular ends added beyond it."""
    r = width / 2
    return Shape("stadium", (
        Line((0, -r), (length, -r)),
        Arc((length, 0), r, -math.pi / 2, math.pi),
        Line((length, r), (0, r)),
        Arc((0, 0), r, math.pi / 2, math.pi),
    ))


def rounded_rectangle(width: float = 100.0, height: float = 60.0, fillet: float = 10.0,
                      hole: float = 0.0) -> Shape:
    """A ``width`` x ``height`` rectangle centred on the origin with its corners
    filleted (quarter arcs tangent to the sides), optionally with a central
    round hole of radius ``hole``: the commonest CAD plate."""
    w, h, f = width / 2, height / 2, fillet
    outer = (
        Line((-w + f, -h), (w - f, -h)), Arc((w - f, -h + f), f, -math.pi / 2, math.pi / 2),
        Line((w, -h + f), (w, h - f)), Arc((w - f, h - f), f, 0.0, math.pi / 2),
        Line((w - f, h), (-w + f, h)), Arc((-w + f, h - f), f, math.pi / 2, math.pi / 2),
        Line((-w, h - f), (-w, -h + f)), Arc((-w + f, -h + f), f, math.pi, math.pi / 2),
    )
    holes = ((Arc((0, 0), hole, 0.0, -2 * math.pi),),) if hole > 0 else ()
    return Shape("rounded_rectangle", outer, holes)


def d_shape(length: float = 100.0, width: float = 30.0) -> Shape:
    """A rectangle with one semicircular end (Fig. 9's end on a square-ended strip)."""
    r = width / 2
    return Shape("d_shape", (
        Line((0, -r), (length, -r)),
        Arc((length, 0), r, -math.pi / 2, math.pi),
        Line((length, r), (0, r)),
        Line((0, r), (0, -r)),
    ))


def annulus(inner: float = 20.0, outer: float = 40.0) -> Shape:
    return Shape("annulus", (Arc((0, 0), outer, 0.0, 2 * math.pi),),
                 ((Arc((0, 0), inner, 0.0, -2 * math.pi),),))


def ellipse(a: float = 50.0, b: float = 20.0) -> Shape:
    return Shape("ellipse", (EllipticArc((0, 0), a, b),))


def regular_polygon(sides: int, circumradius: float = 50.0, rotation: float = 0.0) -> Shape:
    """Regular polygon centred on the origin (3: equilateral triangle, 6: hexagon)."""
    angles = rotation + 2 * math.pi * np.arange(sides) / sides
    return Shape(f"regular_{sides}_gon", _polyline(circumradius * np.column_stack([np.cos(angles), np.sin(angles)])))


def naca4(code: str = "2412", chord: float = 1.0, points: int = 81) -> np.ndarray:
    """Closed-trailing-edge NACA 4-digit section, (2 points - 1, 2), from the
    trailing edge over the upper surface to the leading edge and back."""
    m, p, t = int(code[0]) / 100, int(code[1]) / 10, int(code[2:]) / 100
    beta = np.linspace(0.0, math.pi, points)
    x = 0.5 * (1 - np.cos(beta))
    yt = 5 * t * (0.2969 * np.sqrt(x) - 0.1260 * x - 0.3516 * x**2 + 0.2843 * x**3 - 0.1036 * x**4)
    if m > 0:
        yc = np.where(x < p, m / p**2 * (2 * p * x - x**2), m / (1 - p) ** 2 * (1 - 2 * p + 2 * p * x - x**2))
        dyc = np.where(x < p, 2 * m / p**2 * (p - x), 2 * m / (1 - p) ** 2 * (p - x))
    else:
        yc = np.zeros_like(x)
        dyc = np.zeros_like(x)
    theta = np.arctan(dyc)
    upper = np.column_stack([x - yt * np.sin(theta), yc + yt * np.cos(theta)])
    lower = np.column_stack([x + yt * np.sin(theta), yc - yt * np.cos(theta)])
    loop = np.concatenate([upper[::-1], lower[1:]]) * chord
    loop[-1] = loop[0]
    return loop


def _place(points: np.ndarray, angle_deg: float, offset) -> np.ndarray:
    a = math.radians(angle_deg)
    rot = np.array([[math.cos(a), math.sin(a)], [-math.sin(a), math.cos(a)]])  # clockwise = flap down
    return points @ rot.T + np.asarray(offset, dtype=float)


def aerofoil_loop(points: np.ndarray) -> tuple:
    """One closed cubic spline through a section's points (a corner at the trailing edge)."""
    return (Nurbs.interpolate(points),)


def two_element_aerofoil(chord: float = 150.0, flap_chord: float = 52.5, flap_angle: float = 20.0,
                         slot: float = 3.5) -> Shape:
    """A main element (NACA 2412) and a slotted flap (NACA 0012) in a box.

    The flap's leading edge sits under the main element's trailing edge so
    that the slot between them is about ``slot`` wide (3.5 mm for a 150 mm
    chord), the thin gap a medial axis must resolve.
    """
    main = naca4("2412", chord)
    flap = naca4("0012", flap_chord)
    flap = _place(flap, flap_angle, (0.0, 0.0))
    # put the flap's upper surface ``slot`` below the main trailing-edge region
    lead = np.array([chord * 0.93, 0.0])
    flap = flap - flap[np.argmin(flap[:, 0])] + lead
    main_pts = main
    # lower the flap until its nearest distance to the main element equals ``slot``
    from scipy.spatial import cKDTree

    tree = cKDTree(naca4("2412", chord, 801))
    dense = _place(naca4("0012", flap_chord, 801), flap_angle, (0, 0))
    dense = dense - dense[np.argmin(dense[:, 0])] + lead
    lo, hi = 0.0, chord * 0.2
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        gap = tree.query(dense - [0, mid])[0].min()
        inside = _inside(main_pts, dense - [0, mid])
        if inside or gap < slot:
            lo = mid
        else:
            hi = mid
    flap = flap - [0, hi]
    box = _polyline([(-chord, -chord), (2.5 * chord, -chord), (2.5 * chord, chord), (-chord, chord)])
    return Shape("two_element_aerofoil", box, (aerofoil_loop(main_pts), aerofoil_loop(flap)))


def _inside(loop: np.ndarray, pts: np.ndarray) -> bool:
    import shapely

    return bool(np.any(shapely.contains_xy(shapely.Polygon(loop), pts[:, 0], pts[:, 1])))


def plate_with_holes(width: float = 200.0, height: float = 100.0, radius: float = 20.0) -> Shape:
    """A rectangular plate with two circular holes on its centre line."""
    holes = tuple((Arc((cx, height / 2), radius, 0.0, -2 * math.pi),) for cx in (width / 4, 3 * width / 4))
    return Shape("plate_with_holes", _polyline([(0, 0), (width, 0), (width, height), (0, height)]), holes)


def _dip(x0: float, y: float, tilt: float, shoulder: float, crest: float, up: bool) -> tuple:
    """Arcs of a smooth dip starting at (x0, y) heading +x: a concave shoulder
    (radius ``shoulder``) turning by ``tilt``, a convex crest (``crest``)
    turning by −2 tilt, and a shoulder back to level; G1 throughout."""
    s = 1.0 if up else -1.0
    pieces = []
    x, yy, heading = x0, y, 0.0
    for radius, turn in ((shoulder, tilt), (crest, -2 * tilt), (shoulder, tilt)):
        turn = s * turn
        # centre on the left of the heading for a left (positive) turn
        side = math.copysign(1.0, turn)
        cx = x - side * radius * math.sin(heading)
        cy = yy + side * radius * math.cos(heading)
        start = math.atan2(yy - cy, x - cx)
        arc = Arc((cx, cy), radius, start, turn)
        pieces.append(arc)
        x, yy = arc.end
        heading += turn
    return tuple(pieces), x


def dipped_rectangle(tilt_deg: float = 30.0, length: float = 300.0, height: float = 100.0,
                     shoulder: float = 55.0, crest: float = 5.0) -> Shape:
    """A rectangle whose long sides both dip smoothly inward at mid-length,
    reaching a maximum side tilt of ``tilt_deg``: exact arcs, tangent
    continuous. The shoulders' radius (55) exceeds every inscribed circle's,
    so the medial axis keeps the rectangle's topology (the paper's Fig. 4:
    plain, squeezed = 30°, pinched = 60°) and only the medial angle changes."""
    t = math.radians(tilt_deg)
    half = (shoulder + crest) * math.sin(t)
    x0 = 0.5 * length - half
    bottom, x_end = _dip(x0, 0.0, t, shoulder, crest, up=True)
    top, _ = _dip(x0, height, t, shoulder, crest, up=False)
    top_rev = tuple(c.reversed() for c in reversed(top))
    lowest = min(c.evaluate(np.linspace(0, 1, 50))[:, 1].min() for c in top)
    highest = max(c.evaluate(np.linspace(0, 1, 50))[:, 1].max() for c in bottom)
    if highest >= lowest or x0 <= 0:
        raise ValueError("the dips do not fit in the rectangle")
    outer = ((Line((0, 0), (x0, 0)),) + bottom + (Line(bottom[-1].end, (length, 0)),
             Line((length, 0), (length, height)), Line((length, height), top[-1].end)) + top_rev
             + (Line((x0, height), (0, height)), Line((0, height), (0, 0))))
    name = {30.0: "squeezed_rectangle", 60.0: "pinched_rectangle"}.get(float(tilt_deg), "dipped_rectangle")
    return Shape(name, outer)


def indents(length: float = 200.0, height: float = 100.0, width: float = 40.0, depth: float = 25.0) -> Shape:
    """A rectangle with two facing rectangular indents at mid-length (the
    paper's Fig. 3): the four concave vertices pair up across the gap and
    share inscribed circles."""
    a, b = 0.5 * (length - width), 0.5 * (length + width)
    return Shape("indents", _polyline([
        (0, 0), (a, 0), (a, depth), (b, depth), (b, 0), (length, 0),
        (length, height), (b, height), (b, height - depth), (a, height - depth), (a, height), (0, height),
    ]))


def paper_set() -> tuple:
    """The paper's test faces with the usual known-answer shapes."""
    return (rectangle(), dipped_rectangle(30.0), dipped_rectangle(60.0), indents(), two_element_aerofoil(),
            regular_polygon(6), regular_polygon(3), stadium(), disc(), annulus(), plate_with_holes(),
            ellipse(), l_shape())
