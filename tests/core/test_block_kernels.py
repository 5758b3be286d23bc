"""The kernels of _kernels_blocks against the numpy code they stand in for,
bit for bit: NURBS sampling weights and arc weights with unwrapped turns
(block_pieces._sample_piece), NURBS Green integrals (block_pieces._green_of),
and their pieces (np.unwrap's turns, the break points)."""

import math

import numpy as np
import pytest

from medial_cad.core import block_pieces, jit, shapes
from medial_cad.core.geometry import Arc, Curve, Nurbs, Reversed

pytest.importorskip("numba")


def _slow(fn, *args):
    """``fn(*args)`` with the kernels off (numpy's code), then on again."""
    jit.enabled(False)
    try:
        return fn(*args)
    finally:
        jit.enabled(True)


def _pieces(rng, crv, k):
    out = [(crv.t0, crv.t1), (crv.t1, crv.t0), (crv.t0, crv.t0 + 1e-9), (crv.t1 - 1e-12, crv.t1)]
    out += [tuple(np.sort(rng.uniform(crv.t0, crv.t1, 2))) for _ in range(k)]
    out += [tuple(rng.uniform(crv.t0, crv.t1, 2)) for _ in range(k)]
    return [(float(a), float(b)) for a, b in out]


def _nurbs_curves():
    """The paper's NURBS curves (reversed on the aerofoil), their bases, and
    a rational one with a repeated inner knot."""
    b = [s for s in shapes.paper_set() if s.name == "two_element_aerofoil"][0].boundary()
    found = [(b, c) for c in b.curves if type(c) in (Nurbs, Reversed)]
    curves = [c for _, c in found] + [c.base for _, c in found if type(c) is Reversed]
    rational = Nurbs(np.array([0, 0, 0, 0.5, 0.5, 1, 1, 1.0]), np.array([[0, 0], [1, 2], [2, 0], [3, 1], [4, -1.0]]),
                     2, np.array([1.0, 0.7, 1.3, 0.9, 1.0]))
    curves += [rational, Reversed(rational)]
    return b, curves


def _unwrap_turns(angle):
    """block_pieces._sample_piece's turns: |Δangle|, unwrapped where one is not below π."""
    turn = np.abs(np.diff(angle))
    if not (turn < math.pi).all():
        turn = np.abs(np.diff(np.unwrap(angle)))
    return turn


def test_turns_are_numpys_unwrap(kernels):
    from medial_cad.core._kernels_blocks import _turns

    rng = np.random.default_rng(5)
    cases = [np.array([0.0, math.pi, 0.0, -math.pi, math.pi, 0.5]), np.array([3.0, -3.0, 3.1, -3.1]),
             np.array([0.0, 2 * math.pi, -2 * math.pi, 4 * math.pi]), np.array([1.0, np.nan, 2.0]),
             np.array([-0.0, 0.0, -0.0]), np.array([0.0, math.pi, 2 * math.pi, 3 * math.pi]),
             np.array([1.0, np.inf, 0.0]), np.array([2.0])]
    for _ in range(300):
        n = int(rng.integers(2, 600))
        walk = np.cumsum(rng.normal(0, rng.choice([0.01, 1.0, 3.0]), n))
        cases += [walk, np.arctan2(np.sin(walk), np.cos(walk)), rng.uniform(-4, 4, n)]
    for angle in cases:
        with np.errstate(invalid="ignore"):
            want = _unwrap_turns(angle)
        assert _turns(angle).tobytes() == want.tobytes()


def test_breaks_are_nurbs_breaks(kernels):
    from medial_cad.core._kernels_blocks import _breaks

    rng = np.random.default_rng(9)
    _, curves = _nurbs_curves()
    for crv in curves:
        base = crv.base if type(crv) is Reversed else crv
        knots = block_pieces._knots(base)
        cases = _pieces(rng, base, 40) + [(float(k), float(k2)) for k, k2 in zip(knots[:-1], knots[1:])]
        cases += [(float(knots[1]), float(knots[-2])), (0.3, 0.3)]
        for ta, tb in cases:
            for pieces in (64, 1, 7, 300):
                grid, ok = _breaks(knots, ta, tb, pieces)
                if ok:
                    assert grid.tobytes() == Nurbs._breaks(base, ta, tb, pieces).tobytes()
                else:
                    assert ta == tb


def test_nurbs_samples_are_numpys(kernels):
    if block_pieces._trig_kernels() is None:
        pytest.skip("numba's trigonometry differs from numpy's here: the kernel is not used")
    rng = np.random.default_rng(31)
    b, curves = _nurbs_curves()
    for crv in curves:
        fake = type("B", (), {"curves": [crv], "spacing": b.spacing})()
        for t0, t1 in _pieces(rng, crv, 30):
            fast = block_pieces._sample_piece(fake, 0, t0, t1)
            assert np.array_equal(fast, _slow(block_pieces._sample_piece, fake, 0, t0, t1))


def test_wrapping_arc_samples_are_numpys(kernels):
    if block_pieces._trig_kernels() is None:
        pytest.skip("numba's trigonometry differs from numpy's here: the kernel is not used")
    rng = np.random.default_rng(37)
    b = shapes.paper_set()[0].boundary()
    arcs = [Arc(np.array([50.0, 50.0]), 20.0, 0.0, -2 * math.pi), Arc(np.array([0.5, -0.25]), 2.0, 3.0, 2 * math.pi),
            Arc(np.array([-3.0, 1e3]), 1e-3, -1.0, 5.0), Arc(np.array([0.0, 0.0]), 1.0, math.pi / 2, -math.pi)]
    wrapped = 0
    for crv in arcs:
        fake = type("B", (), {"curves": [crv], "spacing": b.spacing})()
        for t0, t1 in _pieces(rng, crv, 30):
            grid = np.linspace(t0, t1, 513)
            _, ok = jit.kernels().arc_weights(grid, crv.start_angle, crv.sweep, crv.radius, *crv.centre.tolist(),
                                              float(b.spacing))
            wrapped += not ok
            fast = block_pieces._sample_piece(fake, 0, t0, t1)
            assert np.array_equal(fast, _slow(block_pieces._sample_piece, fake, 0, t0, t1))
    assert wrapped > 20


def test_arc_samples_from_numpys_angles_are_numpys(kernels, monkeypatch):
    """Where only numba's atan2 differs (the arc weights kernel off), the
    pieces' weights from numpy's cosines, sines and directions, compiled
    (arc_weights_given), then arc_points: numpy's samples, wrapping pieces
    (np.unwrap's case) among them."""
    if block_pieces._cos_sin_kernels() is None:
        pytest.skip("numba's cos and sin differ from numpy's here: the kernels are not used")
    monkeypatch.setattr(block_pieces, "_trig_kernels", lambda: None)
    rng = np.random.default_rng(39)
    b = shapes.paper_set()[0].boundary()
    arcs = [Arc(np.array([50.0, 50.0]), 20.0, 0.0, -2 * math.pi), Arc(np.array([0.5, -0.25]), 2.0, 3.0, 2 * math.pi),
            Arc(np.array([-3.0, 1e3]), 1e-3, -1.0, 5.0), Arc(np.array([0.0, 0.0]), 1.0, math.pi / 2, -math.pi)]
    cases = [(type("B", (), {"curves": [crv], "spacing": b.spacing})(), t0, t1)
             for crv in arcs for t0, t1 in _pieces(rng, crv, 30)]
    calls = []
    given = kernels.arc_weights_given
    monkeypatch.setattr(kernels, "arc_weights_given", lambda *a: calls.append(1) or given(*a))
    fast = [block_pieces._sample_piece(fake, 0, t0, t1) for fake, t0, t1 in cases]
    assert len(calls) == len(cases)  # every piece went through the kernel
    for (fake, t0, t1), got in zip(cases, fast):
        assert got.tobytes() == _slow(block_pieces._sample_piece, fake, 0, t0, t1).tobytes()
    assert sum(block_pieces._wraps(fake.curves[0], t0, t1) for fake, t0, t1 in cases) > 20


def test_nurbs_green_is_curve_green(kernels):
    rng = np.random.default_rng(41)
    _, curves = _nurbs_curves()
    for crv in curves:
        for t0, t1 in _pieces(rng, crv, 40) + [(0.4, 0.4)]:
            fast = block_pieces._green_of(crv, t0, t1)
            assert fast == _slow(block_pieces._green_of, crv, t0, t1) == Curve.green(crv, t0, t1)


def _reference_ring(pieces, tol):
    """block_outline._ring as it was written (numpy's norm)."""
    pts = np.concatenate([pc.points for pc in pieces])
    keep = np.concatenate([[True], np.linalg.norm(np.diff(pts, axis=0), axis=1) > tol])
    pts = pts[keep]
    if len(pts) > 3 and np.linalg.norm(pts[-1] - pts[0]) <= tol:
        pts = pts[:-1]
    return pts


def test_ring_and_lowest_are_numpys(kernels):
    from medial_cad.core import block_outline
    from medial_cad.core.blocks import Piece

    rng = np.random.default_rng(43)
    tol = 1e-9
    cycles = []
    for _ in range(300):
        k = int(rng.integers(1, 7))
        pieces = []
        for _ in range(k):
            n = int(rng.integers(1, 300))
            pts = np.round(rng.normal(size=(n, 2)), int(rng.integers(0, 3)))
            if rng.random() < 0.3:  # near-duplicates and exact repeats
                pts[1::3] = pts[::3][: len(pts[1::3])] + rng.choice([0.0, 1e-12, 1e-9, 2e-9])
            pieces.append(Piece(pts))
        if rng.random() < 0.3:  # closed: the last point on the first
            pieces[-1] = Piece(np.concatenate([pieces[-1].points, pieces[0].points[:1] + 1e-12]))
        cycles.append(pieces)
    nan = np.array([[0.0, 1.0], [np.nan, 0.0], [0.0, np.nan], [-1.0, 2.0], [-1.0, np.nan], [-0.0, 0.0]])
    cycles += [[Piece(nan)], [Piece(nan[:3])], [Piece(nan[2:])], [Piece(np.array([[-0.0, 0.0], [0.0, -0.0]]))]]
    for pieces in cycles:
        ring, low = block_outline._ring_and_lowest(pieces, tol)
        pts = np.concatenate([pc.points for pc in pieces])
        assert ring.tobytes() == _reference_ring(pieces, tol).tobytes() == block_outline._ring(pieces, tol).tobytes()
        assert low.tobytes() == pts[np.lexsort((pts[:, 1], pts[:, 0]))[0]].tobytes()
        slow = _slow(block_outline._ring_and_lowest, pieces, tol)
        assert slow[0].tobytes() == ring.tobytes() and slow[1].tobytes() == low.tobytes()


def test_nurbs_points_and_tangents_are_the_curves(kernels):
    rng = np.random.default_rng(47)
    b, curves = _nurbs_curves()
    for crv in curves:
        fake = type("B", (), {"curves": [crv]})()
        t = np.concatenate([rng.uniform(crv.t0, crv.t1, 300), [crv.t0, crv.t1, crv.t0 - 1.0, crv.t1 + 1.0]])
        args = block_pieces._nurbs_args(crv)
        for name, fast in (("evaluate", args[0].nurbs_points), ("tangent", args[0].nurbs_tangents)):
            got = fast(t, *args[1:])
            assert got.tobytes() == getattr(crv, name)(t).tobytes() == _slow(getattr(crv, name), t).tobytes()
        for x in t[:40].tolist():
            assert block_pieces._point(fake, 0, x).tobytes() == crv.evaluate(x)[0].tobytes()
            assert block_pieces._point(fake, 0, x).tobytes() == _slow(block_pieces._point, fake, 0, x).tobytes()
    line = shapes.paper_set()[0].boundary()
    assert block_pieces._nurbs_args(line.curves[0]) is None
    assert block_pieces._point(line, 0, 0.25).tobytes() == line.curves[0].evaluate(0.25)[0].tobytes()


def test_nurbs_end_tangents_are_the_curves(kernels):
    b = [s for s in shapes.paper_set() if s.name == "two_element_aerofoil"][0].boundary()
    rng = np.random.default_rng(53)
    for c, crv in enumerate(b.curves):
        for x in rng.uniform(crv.t0, crv.t1, 30).tolist() + [crv.t0, crv.t1]:
            fast = block_pieces._tangent_at(b, c, x)
            assert fast.tobytes() == crv.tangent(x)[0].tobytes() and not fast.flags.writeable
    fresh = [s for s in shapes.paper_set() if s.name == "two_element_aerofoil"][0].boundary()
    for c, crv in enumerate(fresh.curves):
        x = 0.5 * (crv.t0 + crv.t1)
        assert _slow(block_pieces._tangent_at, fresh, c, x).tobytes() == block_pieces._tangent_at(b, c, x).tobytes()


def test_line_sample_counts_are_length_betweens():
    from medial_cad.core.geometry import Line

    rng = np.random.default_rng(61)
    lines = [Line(np.array([0.0, 0.0]), np.array([3.0, 4.0])), Line(np.array([1e4, -2.0]), np.array([1e4 + 1e-3, 7.0])),
             Line(np.array([-1.0, 2.0]), np.array([-1.0, 2.0 + 1e-9]))]
    for crv in lines:
        for spacing in (0.01, 0.37, 5.0):
            fake = type("B", (), {"curves": [crv], "spacing": spacing})()
            for t0, t1 in [(0.0, 1.0), (1.0, 0.0)] + [tuple(rng.uniform(-0.1, 1.1, 2)) for _ in range(40)]:
                n = block_pieces._count(float(crv.length_between(t0, t1)[0]) / spacing * 2)
                want = crv.evaluate(np.linspace(t0, t1, n))
                assert block_pieces._sample_piece(fake, 0, np.float64(t0), t1).tobytes() == want.tobytes()


def test_arc_points_are_arc_evaluate(kernels):
    if block_pieces._cos_sin_kernels() is None:
        pytest.skip("numba's cos and sin differ from numpy's here: the kernels are not used")
    rng = np.random.default_rng(67)
    arcs = [Arc(np.array([50.0, 50.0]), 20.0, 0.0, -2 * math.pi), Arc(np.array([-3.0, 1e3]), 1e-3, -1.0, 5.0),
            Arc(np.array([1e4, -2e4]), 5e3, 0.1, 1e-6), Arc(np.array([0.0, 0.0]), 1.0, math.pi / 2, -math.pi)]
    for crv in arcs:
        t = np.concatenate([rng.uniform(-0.2, 1.2, 500), [0.0, 1.0, 0.5, -0.0]])
        got = kernels.arc_points(t, crv.start_angle, crv.sweep, crv.radius, *crv.centre.tolist())
        assert got.tobytes() == crv.evaluate(t).tobytes()


def test_arc_wrap_guess_mostly_right(kernels):
    """block_pieces._wraps only picks the kernel tried first; its guess
    agrees with arc_weights' own finding on all but a few pieces."""
    rng = np.random.default_rng(71)
    arcs = [Arc(np.array([50.0, 50.0]), 20.0, 0.0, -2 * math.pi), Arc(np.array([0.5, -0.25]), 2.0, 3.0, 2 * math.pi),
            Arc(np.array([-3.0, 1e3]), 1e-3, -1.0, 5.0), Arc(np.array([0.0, 0.0]), 1.0, math.pi / 2, -math.pi)]
    agree = total = 0
    for crv in arcs:
        for t0, t1 in _pieces(rng, crv, 40):
            grid = np.linspace(t0, t1, 513)
            _, ok = kernels.arc_weights(grid, crv.start_angle, crv.sweep, crv.radius, *crv.centre.tolist(), 1.0)
            agree += block_pieces._wraps(crv, t0, t1) == (not ok)
            total += 1
    assert agree >= 0.95 * total


def test_arc_ends_and_tangents_are_the_curves(kernels):
    if block_pieces._cos_sin_kernels() is None:
        pytest.skip("numba's cos and sin differ from numpy's here: the kernels are not used")
    rng = np.random.default_rng(73)
    arcs = [Arc(np.array([50.0, 50.0]), 20.0, 0.0, -2 * math.pi), Arc(np.array([-3.0, 1e3]), 1e-3, -1.0, 5.0),
            Arc(np.array([1e4, -2e4]), 5e3, 0.1, 1e-6), Arc(np.array([0.0, 0.0]), 1.0, math.pi / 2, -math.pi)]
    for crv in arcs:
        t = np.concatenate([rng.uniform(-0.2, 1.2, 300), [0.0, 1.0, 0.5]])
        got = kernels.arc_tangents(t, crv.start_angle, crv.sweep, crv.radius)
        assert got.tobytes() == crv.tangent(t).tobytes()
        fake = type("B", (), {"curves": [crv]})()
        for x in t[:60].tolist():
            assert block_pieces._point(fake, 0, x).tobytes() == crv.evaluate(x)[0].tobytes()
    for shape in shapes.paper_set():
        b, fresh = shape.boundary(), shape.boundary()
        for c, crv in enumerate(b.curves):
            for x in rng.uniform(crv.t0, crv.t1, 10).tolist() + [crv.t0, crv.t1]:
                fast = block_pieces._tangent_at(b, c, x)
                assert fast.tobytes() == crv.tangent(x)[0].tobytes()
                assert fast.tobytes() == _slow(block_pieces._tangent_at, fresh, c, x).tobytes()
