"""block_pieces._green_of gives Curve.green's value bit for bit."""

import numpy as np

from medial_cad.core import shapes
from medial_cad.core.block_pieces import _green_of
from medial_cad.core.geometry import Nurbs, Reversed


def test_green_of_matches_curve_green_bit_for_bit():
    rng = np.random.default_rng(7)
    faces = [s for s in shapes.paper_set() if s.name in ("two_element_aerofoil", "ellipse", "plate_with_holes",
                                                        "stadium", "annulus", "pinched_rectangle")]
    nurbs = 0
    for shape in faces:
        for c in shape.boundary().curves:
            base = c.base if isinstance(c, Reversed) else c
            knots = np.unique(np.asarray(base.knots, float)) if isinstance(base, Nurbs) else np.array([c.t0, c.t1])
            nurbs += isinstance(base, Nurbs)
            ends = [(c.t0, c.t1), (c.t1, c.t0), (c.t0, c.t0)]
            ends += [tuple(rng.uniform(c.t0, c.t1, 2)) for _ in range(60)]
            ends += [tuple(rng.choice(knots, 2)) for _ in range(20)]  # on the knots
            for ta, tb in ends:
                assert _green_of(c, float(ta), float(tb)) == c.green(float(ta), float(tb))
    assert nurbs
    from medial_cad.core.geometry import Arc, Line

    for crv in (Arc(np.array([0.5, -0.25]), 2.0, 3.0, -2 * np.pi), Arc(np.array([-3.0, 1e3]), 1e-3, -1.0, 0.7),
                Line(np.array([0.1, -7.0]), np.array([-3.5, 2.25])), Line(np.array([1e6, 1.0]), np.array([1e6, 1.0]))):
        for ta, tb in [(0.0, 1.0), (1.0, 0.0), (0.5, 0.5)] + [tuple(rng.uniform(0, 1, 2)) for _ in range(40)]:
            assert _green_of(crv, float(ta), float(tb)) == crv.green(float(ta), float(tb))


def test_face_area_is_boundary_area():
    from medial_cad.core.block_pieces import face_area

    for shape in shapes.paper_set():
        fresh, primed = shape.boundary(), shape.boundary()
        value = face_area(primed)
        assert value == fresh.area == primed.area
        assert face_area(primed) == value


def _sample_piece_reference(b, curve, t0, t1):
    """block_pieces._sample_piece as it was written first (numpy's own calls)."""
    import math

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


def test_sample_piece_matches_reference_bit_for_bit():
    from medial_cad.core.block_pieces import _sample_piece
    from medial_cad.core.geometry import Arc

    rng = np.random.default_rng(11)
    arcs = 0
    for shape in shapes.paper_set():
        b = shape.boundary()
        for ci, c in enumerate(b.curves):
            arcs += isinstance(c, Arc)
            ends = [(c.t0, c.t1), (c.t1, c.t0)] + [tuple(rng.uniform(c.t0, c.t1, 2)) for _ in range(8)]
            for ta, tb in ends:
                got = _sample_piece(b, ci, float(ta), float(tb))
                want = _sample_piece_reference(b, ci, float(ta), float(tb))
                assert got.shape == want.shape and got.tobytes() == want.tobytes()
    # headings that wrap past ±π (np.unwrap's work) and that do not, on arcs of either sense
    import types

    for sweep in (-2 * np.pi, 2 * np.pi, 0.5, -1.0):
        arc = Arc(np.array([0.5, -0.25]), 2.0, 3.0, sweep)
        b = types.SimpleNamespace(curves=[arc], spacing=0.05)
        for ta, tb in ((0.0, 1.0), (0.2, 0.9), (0.7, 0.1)):
            got, want = _sample_piece(b, 0, ta, tb), _sample_piece_reference(b, 0, ta, tb)
            assert got.shape == want.shape and got.tobytes() == want.tobytes()
    assert arcs


def test_linspace_is_numpy_linspace():
    from medial_cad.core.fastnum import linspace

    rng = np.random.default_rng(9)
    cases = [(0.0, 1.0, 513), (1.0, 0.0, 513), (0.3, 0.3, 9), (0.0, 5.5, 1), (0.0, 2.0, 2), (-1e-300, 1e-300, 7)]
    cases += [tuple(rng.normal(size=2) * 10.0 ** rng.integers(-12, 12)) + (int(rng.integers(1, 600)),)
              for _ in range(300)]
    for a, b, n in cases:
        got, want = linspace(a, b, n), np.linspace(a, b, n)
        assert got.dtype == want.dtype and got.shape == want.shape and got.tobytes() == want.tobytes()


def test_count_is_numpy_clip():
    import pytest

    from medial_cad.core.block_pieces import _count

    rng = np.random.default_rng(4)
    xs = [0.0, -0.0, 6.0, 6.5, 7.0, 3998.2, 3999.0, 3999.5, 1e300, -1e300, -5.0]
    xs += list(rng.uniform(-10, 5000, 500)) + list(np.arange(0, 4005, 0.5))
    for x in xs:
        x = np.float64(x)
        assert _count(x) == int(np.clip(np.ceil(x) + 1, 8, 4000))
    assert _count(np.float64(np.inf)) == int(np.clip(np.ceil(np.inf) + 1, 8, 4000))
    assert _count(np.float64(-np.inf)) == int(np.clip(np.ceil(-np.inf) + 1, 8, 4000))
    with pytest.raises(ValueError):
        _count(np.float64(np.nan))


def test_memo_is_per_boundary_and_goes_with_it():
    import gc

    from medial_cad.core import block_pieces

    shape = shapes.paper_set()[0]
    a, b = shape.boundary(), shape.boundary()
    ma = block_pieces._memo(a)
    assert block_pieces._memo(a) is ma and block_pieces._memo(b) is not ma
    assert block_pieces._memo(a) is ma is block_pieces._MEMO[a]
    gc.collect()  # earlier tests' boundaries left in cycles go now, not in the count below
    n = len(block_pieces._MEMO)
    del a, ma
    gc.collect()
    assert len(block_pieces._MEMO) == n - 1  # the last-asked reference is weak
    assert block_pieces._LAST == [None, None]  # and its memo went with it


def test_line_and_arc_green_in_closed_form():
    """Line.green and Arc.green (closed forms) against Curve.green's 64-piece
    Gauss-Legendre quadrature, exact on both to rounding, and against areas
    known by formula: a circle's π r², a triangle's half cross product."""
    import math

    from medial_cad.core.geometry import Arc, Curve, Line

    rng = np.random.default_rng(5)
    for _ in range(400):
        scale = 10.0 ** rng.uniform(-3, 4)
        arc = Arc(rng.normal(size=2) * scale, scale * rng.uniform(0.01, 2.0), rng.uniform(-7, 7),
                  rng.uniform(-2 * math.pi, 2 * math.pi))
        line = Line(rng.normal(size=2) * scale, rng.normal(size=2) * scale)
        for ta, tb in [(0.0, 1.0), (1.0, 0.0), (0.3, 0.3), tuple(rng.uniform(0, 1, 2)), (0.5, 0.5 + 1e-9)]:
            for c in (arc, line):
                assert abs(c.green(ta, tb) - Curve.green(c, ta, tb)) <= 1e-13 * scale * scale
    for centre, r in (((0.0, 0.0), 1.0), ((1e3, -2e3), 0.5), ((-3.0, 4.0), 250.0)):
        full = Arc(np.array(centre), r, 0.3, 2 * math.pi)
        assert math.isclose(full.green(0.0, 1.0), math.pi * r * r, rel_tol=1e-12)
        halves = full.green(0.0, 0.5) + full.green(0.5, 1.0)
        assert math.isclose(halves, math.pi * r * r, rel_tol=1e-12)
    p = [np.array(v) for v in ((1.0, 2.0), (4.0, 3.0), (2.0, 7.0))]
    triangle = sum(Line(p[k], p[(k + 1) % 3]).green(0.0, 1.0) for k in range(3))
    cross = (p[1] - p[0])[0] * (p[2] - p[0])[1] - (p[1] - p[0])[1] * (p[2] - p[0])[0]
    assert math.isclose(triangle, 0.5 * cross, rel_tol=1e-14)
