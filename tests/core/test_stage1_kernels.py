"""The numba shortcuts of stages 1-2 against the code they replace, bit
for bit: sampling's one-pass band search (_kernels_sampling.band_thickness
against the KD-tree pairs of sampling._band_pairs fed to pair_thickness)
and Boundary.closest_near on faces of lines and NURBS curves
(_kernels_nurbs.closest_near against the numpy rounds of
boundary_queries.closest_near), and EllipticArc.closest
(_kernels_ellipse.closest against its numpy Newton steps), on paper faces
and random inputs."""

import math

import numpy as np
import pytest

from medial_cad.core import boundary_queries, jit, sampling, shapes
from medial_cad.core.boundary import Boundary
from medial_cad.core.geometry import EllipticArc, Line, Nurbs

pytest.importorskip("numba")

R2 = math.sqrt(0.5)


def _paper(name):
    return next(s for s in shapes.paper_set() if s.name == name)


def _circle(cx, cy, r):
    """A full circle as a rational quadratic NURBS (counter-clockwise)."""
    knots = np.array([0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 4], float)
    ctrl = np.array([[1, 0], [1, 1], [0, 1], [-1, 1], [-1, 0], [-1, -1], [0, -1], [1, -1], [1, 0]], float)
    return Nurbs(knots, ctrl * r + [cx, cy], 2, np.array([1, R2, 1, R2, 1, R2, 1, R2, 1]))


def _nurbs_faces():
    """The aerofoil (reversed polynomial cubics in a box) and a plate whose
    top is a rational quadratic and whose holes are rational circles
    (reversed: holes run clockwise)."""
    rng = np.random.default_rng(3)
    ctrl = np.column_stack([np.linspace(100.0, 0.0, 9), 40 + rng.uniform(-4, 4, 9)])
    ctrl[[0, -1], 1] = 40.0
    knots = np.concatenate([[0.0] * 3, np.sort(rng.uniform(0.0, 1.0, 6)), [1.0] * 3])
    top = Nurbs(knots, ctrl, 2, rng.uniform(0.5, 2.0, 9))
    outer = (Line([0.0, 40.0], [0.0, 0.0]), Line([0.0, 0.0], [100.0, 0.0]), Line([100.0, 0.0], [100.0, 40.0]), top)
    holes = [(_circle(30.0, 20.0, 8.0),), (_circle(70.0, 18.0, 5.0),)]
    return [_paper("two_element_aerofoil").boundary(), Boundary.from_loops(outer, holes)]


def _band_reference(K, b, reach):
    top = reach.max()
    band = np.minimum(np.floor(np.log2(top / np.maximum(reach, top * 1e-300)) / 2), 600).astype(np.int64)
    bands = np.unique(band)
    x, y = np.ascontiguousarray(b.points[:, 0]), np.ascontiguousarray(b.points[:, 1])
    cc = b.corner_counts()
    args = (x, y, reach)
    rest = (b.loop, b.arclength, b.loop_lengths, b.loop_offsets, cc[0], cc[1], b.is_corner, b.convex_mask)
    ref, ref_n = np.full(len(x), np.inf), np.zeros(len(x), dtype=np.int64)
    for a, c, both in sampling._band_pairs(b.points, reach, band, bands):
        K.pair_thickness(np.ascontiguousarray(a), np.ascontiguousarray(c), both, *args, ref, ref_n, *rest)
    got, got_n = np.full(len(x), np.inf), np.zeros(len(x), dtype=np.int64)
    ok = K.band_thickness(band, bands, *args, got, got_n, *rest)
    return ok, (ref, ref_n), (got, got_n)


@pytest.mark.parametrize("name", ["two_element_aerofoil", "plate_with_holes", "pinched_rectangle", "annulus",
                                  "l_shape"])
def test_band_thickness_matches_kd_tree_pairs(kernels, name):
    b = _paper(name).boundary()
    rng = np.random.default_rng(11)
    for _ in range(10):
        reach = b.diagonal * 10 ** rng.uniform(-4.5, -0.3, len(b.points))
        ok, ref, got = _band_reference(kernels, b, reach)
        assert ok
        np.testing.assert_array_equal(got[0], ref[0])
        np.testing.assert_array_equal(got[1], ref[1])


def test_band_thickness_declines_huge_grids(kernels):
    b = _paper("rectangle").boundary()
    reach = np.full(len(b.points), b.diagonal * 0.1)
    reach[0] = b.diagonal * 1e-9
    ok, _, got = _band_reference(kernels, b, reach)
    assert not ok and np.all(got[0] == np.inf) and not got[1].any()


def test_thickness_within_same_with_and_without_kernels():
    b = _paper("two_element_aerofoil").boundary()
    rng = np.random.default_rng(5)
    reach = b.diagonal * 10 ** rng.uniform(-4, -0.5, len(b.points))
    before = jit.kernels() is not None
    try:
        jit.enabled(False)
        ref = sampling.thickness_within(b, reach)
        jit.enabled(True)
        got = sampling.thickness_within(b, reach)
    finally:
        jit.enabled(before)
    np.testing.assert_array_equal(got, ref)


@pytest.mark.parametrize("face", [0, 1])
def test_closest_near_nurbs_kernel_matches_numpy(face):
    b = _nurbs_faces()[face]
    assert b.curve_table.nurbs_packed is not None
    rng = np.random.default_rng(face)
    lo, hi = b.points.min(axis=0), b.points.max(axis=0)
    before = jit.kernels() is not None
    try:
        for trial in range(8):
            k = 400
            if trial % 2:
                pts = rng.uniform(lo - 0.1 * (hi - lo), hi + 0.1 * (hi - lo), (k, 2))
            else:
                pts = b.points[rng.integers(0, len(b.points), k)]
                pts = pts + rng.normal(0, 1, (k, 2)) * 10 ** rng.uniform(-7, -1, (k, 1)) * b.diagonal
            smp = rng.integers(0, len(b.points), k)
            for across in (False, True):
                jit.enabled(True)
                got = boundary_queries.closest_near(b, pts, b.curve[smp], b.param[smp], across)
                jit.enabled(False)
                ref = boundary_queries.closest_near(b, pts, b.curve[smp], b.param[smp], across)
                for g, r in zip(got, ref):
                    np.testing.assert_array_equal(g, r)
    finally:
        jit.enabled(before)


def test_nurbs_packed_only_for_lines_and_nurbs_of_one_degree():
    b = _nurbs_faces()[1]
    mixed = Boundary.from_loops(b.curves[:3] + (Nurbs.interpolate(b.curves[3].evaluate(np.linspace(0, 1, 9))),),
                                [(_circle(30.0, 20.0, 8.0),)])
    assert mixed.curve_table.nurbs_packed is None
    assert _paper("plate_with_holes").boundary().curve_table.nurbs_packed is None  # arcs
    assert _paper("ellipse").boundary().curve_table.nurbs_packed is None
    assert _paper("rectangle").boundary().curve_table.nurbs_packed is None  # no NURBS


def test_ellipse_closest_kernel_matches_numpy():
    from medial_cad.core import _kernels_ellipse

    rng = np.random.default_rng(2)
    before = jit.kernels() is not None
    try:
        for trial in range(120):
            partial = trial % 3 == 0
            t0 = float(rng.uniform(0, 1)) if partial else 0.0
            t1 = t0 + (float(rng.uniform(0.5, 6.0)) if partial else 2 * math.pi)
            arc = EllipticArc(rng.uniform(-50, 50, 2), float(rng.uniform(1, 60)), float(rng.uniform(1, 60)),
                              0.0, t0, t1)
            k = int(rng.integers(1, 60))
            pts = rng.uniform(-100, 100, (k, 2))
            if trial % 4 == 1:  # near the curve
                pts = arc.evaluate(rng.uniform(t0, t1, k)) + rng.normal(0, 1e-3, (k, 2))
            hint = rng.uniform(t0 - 1, t1 + 1, k) if trial % 5 else rng.uniform(t0, t1, 1)
            jit.enabled(True)
            assert arc._kernel(k) is (_kernels_ellipse if _kernels_ellipse.cos_sin_match_numpy() else None)
            got = arc.closest(pts, hint)
            jit.enabled(False)
            np.testing.assert_array_equal(got, arc.closest(pts, hint))
    finally:
        jit.enabled(before)


def test_ellipse_kernel_only_for_exact_rotations():
    from medial_cad.core import _kernels_ellipse

    assert not _kernels_ellipse.usable(EllipticArc([0.0, 0.0], 3.0, 1.0, 0.3)._rot)
    assert not _kernels_ellipse.usable(EllipticArc([0.0, 0.0], 3.0, 1.0, math.pi / 2)._rot)  # cos is 6e-17
    assert _kernels_ellipse.usable(EllipticArc([0.0, 0.0], 3.0, 1.0, 0.0)._rot) == \
        _kernels_ellipse.cos_sin_match_numpy()  # (the kernel calls cos and sin, no atan2)


def test_ellipse_paper_face_same_with_and_without_kernels():
    from medial_cad.core.medial import medial_axis
    from medial_cad.core.singularities import locate_singularities

    before = jit.kernels() is not None
    out = []
    try:
        for flag in (True, False):
            jit.enabled(flag)
            s = locate_singularities(medial_axis(_paper("ellipse").boundary()))
            out.append((s.types.tolist(), s.positions.copy()))
    finally:
        jit.enabled(before)
    assert out[0][0] == out[1][0]
    np.testing.assert_array_equal(out[0][1], out[1][1])


@pytest.mark.parametrize("name", ["plate_with_holes", "stadium", "annulus", "disc", "squeezed_rectangle",
                                  "pinched_rectangle", "l_shape"])
def test_closest_near_lines_arcs_kernel_matches_numpy(name):
    from medial_cad.core import _kernels_ellipse

    if not _kernels_ellipse.trig_matches_numpy():
        pytest.skip("numba's trigonometry differs from numpy's here: the kernel is not used")
    b = _paper(name).boundary()
    rng = np.random.default_rng(7)
    lo, hi = b.points.min(axis=0), b.points.max(axis=0)
    before = jit.kernels() is not None
    try:
        for trial in range(6):
            k = 300
            if trial % 2:
                pts = rng.uniform(lo - 0.1 * (hi - lo), hi + 0.1 * (hi - lo), (k, 2))
            else:
                pts = b.points[rng.integers(0, len(b.points), k)]
                pts = pts + rng.normal(0, 1, (k, 2)) * 10 ** rng.uniform(-8, -1, (k, 1)) * b.diagonal
            smp = rng.integers(0, len(b.points), k)
            for across in (False, True):
                jit.enabled(True)
                got = boundary_queries.closest_near(b, pts, b.curve[smp], b.param[smp], across)
                jit.enabled(False)
                ref = boundary_queries.closest_near(b, pts, b.curve[smp], b.param[smp], across)
                for g, r in zip(got, ref):
                    np.testing.assert_array_equal(g, r)
    finally:
        jit.enabled(before)


def test_trig_probe_agrees_with_a_direct_check():
    from medial_cad.core import _kernels_ellipse

    t = np.linspace(-4.0, 4.0, 1001)
    c, s, a = _kernels_ellipse._trig(t, np.sin(t), np.cos(t))
    same = np.array_equal(c, np.cos(t)) and np.array_equal(s, np.sin(t)) and \
        np.array_equal(a, np.arctan2(np.sin(t), np.cos(t)))
    if _kernels_ellipse.trig_matches_numpy():  # (where it fails, this grid may still agree)
        assert same
    if _kernels_ellipse.cos_sin_match_numpy():
        assert np.array_equal(c, np.cos(t)) and np.array_equal(s, np.sin(t))
    assert _kernels_ellipse.trig_matches_numpy() == (_kernels_ellipse.cos_sin_match_numpy()
                                                     and _kernels_ellipse._trig_probe()[1])


def test_side_on_other_curves_only_is_plus_one_as_the_full_test_gives():
    from medial_cad.core import medial_refine
    from medial_cad.core.curve_table import LINE

    b = _paper("two_element_aerofoil").boundary()
    table = b.curve_table
    rng = np.random.default_rng(4)
    rows = rng.integers(0, len(b.points), 300)
    pts = b.points[rows] + rng.normal(0, 1e-2 * b.diagonal, (300, 2))
    foot, crv, par = b.closest(pts, rows, across_concave=True)
    nurbs = np.nonzero(table.kind[crv] != LINE)[0]
    assert len(nurbs) and np.all(medial_refine._side(table, pts[nurbs], foot[nurbs], crv[nurbs], par[nurbs]) == 1.0)
    # with lines among them the full test runs, and gives +1 on the NURBS rows too
    full = medial_refine._side(table, pts, foot, crv, par)
    np.testing.assert_array_equal(full[nurbs], 1.0)


@pytest.mark.parametrize("face", [0, 1])
def test_nurbs_signed_distances_kernel_matches_numpy(face):
    from medial_cad.core import medial_refine, medial_refine_fast

    b = _nurbs_faces()[face]
    rng = np.random.default_rng(10 + face)
    lo, hi = b.points.min(axis=0), b.points.max(axis=0)
    before = jit.kernels() is not None
    sides = 0
    try:
        for trial in range(8):
            k = 400
            if trial % 2:  # some outside the face: behind a line
                pts = rng.uniform(lo - 0.1 * (hi - lo), hi + 0.1 * (hi - lo), (k, 2))
            else:
                pts = b.points[rng.integers(0, len(b.points), k)]
                pts = pts + rng.normal(0, 1, (k, 2)) * 10 ** rng.uniform(-8, -1, (k, 1)) * b.diagonal
            smp = rng.integers(0, len(b.points), k)
            jit.enabled(True)
            got = medial_refine_fast._nurbs_signed_distances(b, b.curve_table.nurbs_packed, pts[:, 0], pts[:, 1],
                                                              smp)
            jit.enabled(False)
            d, u, s = medial_refine.distances(b, pts, smp, signed=True)
            for g, r in zip(got, (d, u[:, 0], u[:, 1], s)):
                np.testing.assert_array_equal(g, r)
            sides += int((s < 0).sum())
    finally:
        jit.enabled(before)
    assert sides > 0


@pytest.mark.parametrize("face", [0, 1])
def test_nearer_across_convex_nurbs_kernel_matches_numpy(face):
    from medial_cad.core import medial_refine

    b = _nurbs_faces()[face]
    rng = np.random.default_rng(20 + face)
    lo, hi = b.points.min(axis=0), b.points.max(axis=0)
    before = jit.kernels() is not None
    hits = 0
    try:
        for _ in range(8):
            k = 400
            pts = rng.uniform(lo, hi, (k, 2))
            curve = rng.integers(0, len(b.curves), k)
            dist = rng.uniform(0, 0.5, k) * b.diagonal
            tol = 1e-9 * b.diagonal
            jit.enabled(True)
            got = medial_refine.nearer_across_convex(b, pts, curve, dist, tol, which=True)
            jit.enabled(False)
            ref = medial_refine.nearer_across_convex(b, pts, curve, dist, tol, which=True)
            for g, r in zip(got, ref):
                np.testing.assert_array_equal(g, r)
            hits += int(ref[0].sum())
    finally:
        jit.enabled(before)
    assert hits > 0


def test_continuous_flow_shortcut_matches_the_run_walk():
    from medial_cad.core import singularities

    rng = np.random.default_rng(30)
    for _ in range(200):
        n = int(rng.integers(1, 30))
        flow = rng.integers(0, 3, n)
        rho = np.cumsum(rng.choice([0.0, 0.01, 1.0], n))
        contact = rng.random(n) < rng.choice([0.0, 0.3, 1.0])
        got = singularities._continuous_flow(flow, rho, contact)
        # the walk over runs of continuous rho, written out
        ref = flow.copy()
        cuts = np.nonzero(np.abs(np.diff(rho)) > singularities.QUARTER / 2)[0] + 1
        for run in np.split(np.arange(n), cuts):
            free, fixed = run[~contact[run]], run[contact[run]]
            if len(free) and len(fixed):
                ref[fixed] = flow[free[np.argmin(np.abs(fixed[:, None] - free[None, :]), axis=1)]]
        np.testing.assert_array_equal(got, ref)
        assert got is not flow


@pytest.mark.parametrize("which", ["aerofoil", "plate", "ellipse"])
def test_locate_sample_search_kernel_matches_numpy(which):
    if which == "aerofoil":
        b = _nurbs_faces()[0]
    elif which == "plate":
        b = _nurbs_faces()[1]
    else:
        b = _paper("ellipse").boundary()
    rng = np.random.default_rng(40)
    k = 3000
    curve = rng.integers(0, len(b.curves), k)
    t0, t1 = b.curve_t0[curve], b.curve_t1[curve]
    param = t0 + (t1 - t0) * rng.uniform(-0.05, 1.05, k)
    exact = rng.random(k) < 0.3  # on samples exactly, and a hair either side
    smp = rng.integers(0, len(b.points), k)
    curve[exact], param[exact] = b.curve[smp[exact]], b.param[smp[exact]]
    nudge = rng.random(k) < 0.1
    param[nudge] = np.nextafter(param[nudge], rng.choice([-np.inf, np.inf], int(nudge.sum())))
    param[:3] = [np.nan, np.inf, -np.inf]
    before = jit.kernels() is not None
    try:
        with np.errstate(invalid="ignore"):  # (the lengths at inf and NaN)
            jit.enabled(True)
            got = boundary_queries.locate(b, curve, param)
            jit.enabled(False)
            ref = boundary_queries.locate(b, curve, param)
    finally:
        jit.enabled(before)
    np.testing.assert_array_equal(got[0], ref[0])
    np.testing.assert_array_equal(got[1], ref[1])
