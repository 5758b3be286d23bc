"""Shortcuts of stages 1-3 against the code they replace, bit for bit:
sampling._crowded_fallback's scan (_kernels_sampling.nearest_thickness)
against the KD-tree query it replaces; switches._run's batched rounds and
switches._probes' plain floats against the per-sliver numpy code;
band_thickness' directly indexed cells; singularities' per-point data of
all edges at once and CrossAngles.at's kept line angles against the
per-edge and per-curve code."""

import numpy as np
import pytest
from scipy.spatial import cKDTree

from medial_cad.core import jit, sampling, shapes, switches
from medial_cad.core.boundary import Boundary
from medial_cad.core.crossfield import CrossAngles
from medial_cad.core.geometry import Line
from medial_cad.core.medial import medial_axis
from medial_cad.core.singularities import locate_singularities

pytest.importorskip("numba")


def _paper(name):
    return next(s for s in shapes.paper_set() if s.name == name)


def _crowded_reference(b, rows, reach, thick):
    """sampling._crowded_fallback before the kernel: the KD-tree's NEIGHBOURS nearest."""
    k = min(len(b.points), sampling.NEIGHBOURS)
    dist, idx = cKDTree(b.points).query(b.points[rows], k=k)
    dist, idx = dist.reshape(len(rows), k), idx.reshape(len(rows), k)
    far = sampling._far(b, np.repeat(rows, k), idx.ravel(), dist.ravel(), b.corner_counts()).reshape(len(rows), k)
    near = np.where(far, dist, np.inf).min(axis=1)
    out = thick.copy()
    out[rows] = np.where(near < reach[rows], near, np.inf)
    return out


def _kernel(K, b, rows, reach, thick):
    x, y = np.ascontiguousarray(b.points[:, 0]), np.ascontiguousarray(b.points[:, 1])
    cc = b.corner_counts()
    got = thick.copy()
    ok = K.nearest_thickness(rows, min(len(x), sampling.NEIGHBOURS), x, y, reach, got, b.loop, b.arclength,
                             b.loop_lengths, b.loop_offsets, cc[0], cc[1], b.is_corner, b.convex_mask)
    return ok, got


def test_kd_probe_holds_here():
    assert sampling._kd_is_sqrt()


@pytest.mark.parametrize("name", ["two_element_aerofoil", "plate_with_holes", "pinched_rectangle", "annulus",
                                  "l_shape", "indents", "ellipse"])
def test_nearest_thickness_matches_kd_tree(kernels, name):
    b = _paper(name).boundary()
    rng = np.random.default_rng(13)
    answered = 0
    for _ in range(40):
        rows = np.sort(rng.choice(len(b.points), size=rng.integers(1, 4), replace=False))
        reach = b.diagonal * 10 ** rng.uniform(-3, 0, len(b.points))
        thick = np.where(rng.uniform(size=len(b.points)) < 0.5, np.inf, rng.uniform(size=len(b.points)))
        ok, got = _kernel(kernels, b, rows, reach, thick)
        if ok:  # (else a tie at the cut: see below)
            answered += 1
            np.testing.assert_array_equal(got, _crowded_reference(b, rows, reach, thick))
        else:
            np.testing.assert_array_equal(got, thick)
    assert answered >= 10


def test_nearest_thickness_declines_ties_at_the_cut(kernels):
    # a square's samples moved onto the integers: from a side's middle
    # sample the 16th and 17th nearest are equally far
    outer = (Line([0.0, 0.0], [10.0, 0.0]), Line([10.0, 0.0], [10.0, 10.0]), Line([10.0, 10.0], [0.0, 10.0]),
             Line([0.0, 10.0], [0.0, 0.0]))
    b = Boundary.from_loops(outer, [], spacing=1.0)
    x, y = np.round(b.points[:, 0]), np.round(b.points[:, 1])
    s2 = np.sort((x - x[5]) ** 2 + (y - y[5]) ** 2)
    assert s2[sampling.NEIGHBOURS - 1] == s2[sampling.NEIGHBOURS]
    thick = np.full(len(x), 7.0)
    cc = b.corner_counts()
    ok = kernels.nearest_thickness(np.array([3, 5]), sampling.NEIGHBOURS, x, y, np.full(len(x), 100.0), thick,
                                   b.loop, b.arclength, b.loop_lengths, b.loop_offsets, cc[0], cc[1], b.is_corner,
                                   b.convex_mask)
    assert not ok and np.all(thick == 7.0)


@pytest.mark.parametrize("name", ["two_element_aerofoil", "pinched_rectangle"])
def test_crowded_fallback_same_with_and_without_kernels(name):
    b = _paper(name).boundary()
    rng = np.random.default_rng(2)
    reach = b.diagonal * 10 ** rng.uniform(-2, -0.5, len(b.points))
    crowded = rng.uniform(size=len(b.points)) < 0.2
    thick = np.full(len(b.points), np.inf)
    before = jit.kernels() is not None
    try:
        jit.enabled(False)
        ref = sampling._crowded_fallback(b, crowded, reach, thick.copy(), b.corner_counts())
        jit.enabled(True)
        got = sampling._crowded_fallback(b, crowded, reach, thick.copy(), b.corner_counts())
    finally:
        jit.enabled(before)
    np.testing.assert_array_equal(got, ref)
    np.testing.assert_array_equal(got, _crowded_reference(b, np.nonzero(crowded)[0], reach, thick))


# -- switches: the batched rounds and the plain-float probes ------------------

_REF_OFFSETS = np.array([1.0, 1e-2, 1e-4, 1e-6])


def _ref_inverse_interpolation(fs, xs):
    p = xs.astype(float).copy()
    n = len(fs)
    for level in range(1, n):
        for j in range(n - level):
            p[j] = (fs[j + level] * p[j] - fs[j] * p[j + 1]) / (fs[j + level] - fs[j])
    return float(p[0])


def _ref_probes(samples, lo, hi, grid, tol):
    """switches._probes before plain floats."""
    a, c = lo[0], hi[0]
    secant = a - lo[1] * (c - a) / (hi[1] - lo[1])
    near = [s for s in samples if s[0] < a][-1:] + [lo, hi] + [s for s in samples if s[0] > c][:1]
    fs = np.array([s[1] for s in near])
    estimate, spread = secant, 0.25 * (c - a)
    if len(near) > 2 and (np.all(np.diff(fs) > 0) or np.all(np.diff(fs) < 0)):
        guess = _ref_inverse_interpolation(fs, np.array([s[0] for s in near]))
        if a < guess < c:
            estimate, spread = guess, max(abs(guess - secant), 1e-3 * switches._FINE * tol)
    if not a < estimate < c:
        estimate = 0.5 * (a + c)
    offsets = spread * _REF_OFFSETS
    xs = np.concatenate([[estimate], estimate - offsets, estimate + offsets,
                         a + (c - a) * np.arange(1, grid + 1) / (grid + 1)])
    xs = np.unique(xs[(xs > a) & (xs < c)])
    return [float(x) for x in xs], estimate


def test_probes_match_numpys():
    rng = np.random.default_rng(17)
    for trial in range(3000):
        xs = np.sort(rng.uniform(0, 1, rng.integers(2, 7))).tolist()
        f = rng.standard_normal() * 10 ** rng.uniform(-14, 0)
        slope = rng.choice([-1.0, 1.0]) * 10 ** rng.uniform(-3, 3)
        curve = rng.standard_normal() * (trial % 3)  # monotone, bent or not monotone
        vals = [np.float64(f + slope * (x - 0.5) + curve * (x - 0.5) ** 2) for x in xs]
        samples = [(x, v, None) for x, v in zip(xs, vals)]
        k = int(rng.integers(0, len(xs) - 1))
        lo, hi = samples[k], samples[k + 1]
        tol = 10 ** rng.uniform(-12, -2)
        grid = int(rng.choice([2, 8]))
        got, est = switches._probes(samples, lo, hi, grid, tol)
        want, want_est = _ref_probes(samples, lo, hi, grid, tol)
        assert got == want and est == want_est
        assert all(type(x) is float for x in got)


class _RefSliverD:
    """switches._SliverD before the rounds were batched."""

    def __init__(self, b, cross, e, i):
        self.b, self.cross = b, cross
        self.p0, self.p1 = e.points[i], e.points[i + 1]
        self.hint_l = (e.left.curve[i:i + 2], e.left.param[i:i + 2])
        self.hint_r = (e.right.curve[i:i + 2], e.right.param[i:i + 2])
        self.tol_s = 1e-9 * max(b.loop_lengths.max(), 1e-300)
        self.ref = None

    def guesses(self, xs):
        x = np.asarray(xs, float)[:, None]
        return (1 - x) * self.p0 + x * self.p1

    def values(self, points, diff, left, right):
        (s_l, loop_l, c_l, cv_l), (s_r, loop_r, c_r, cv_r) = left, right
        if self.ref is None:
            self.ref = (s_l[0], s_r[0])
        s_l0, s_r0 = self.ref
        total = self.cross.loop_total
        d = diff - np.where(s_l0 - s_l < -self.tol_s, total[loop_l], 0.0) \
            - np.where(s_r - s_r0 < -self.tol_s, total[loop_r], 0.0)
        key_l, key_r = switches.contact_key(self.b, c_l, cv_l), switches.contact_key(self.b, c_r, cv_r)
        return [(points[j], float(d[j]), (int(key_l[j]), int(key_r[j]))) for j in range(len(d))]


def _ref_run(b, cross, jobs):
    """switches._run before the rounds were batched."""
    out = [None] * len(jobs)
    asked = {}
    for j, (_, gen) in enumerate(jobs):
        switches._advance(out, asked, j, gen, None)
    while asked:
        order = list(asked)
        slivers = [jobs[j][0] for j in order]
        counts = [len(asked[j]) for j in order]
        guesses = np.concatenate([d.guesses(asked[j]) for j, d in zip(order, slivers)])
        hl = [np.repeat(np.asarray(h)[None], n, axis=0) for d, n in zip(slivers, counts) for h in d.hint_l]
        hr = [np.repeat(np.asarray(h)[None], n, axis=0) for d, n in zip(slivers, counts) for h in d.hint_r]
        hints_l = (np.concatenate(hl[0::2]), np.concatenate(hl[1::2]))
        hints_r = (np.concatenate(hr[0::2]), np.concatenate(hr[1::2]))
        points, diff, left, right = switches.medial_points(b, cross, guesses, hints_l, hints_r)
        start = 0
        for j, d, n in zip(order, slivers, counts):
            rows = slice(start, start + n)
            start += n
            vals = d.values(points[rows], diff[rows], tuple(a[rows] for a in left), tuple(a[rows] for a in right))
            switches._advance(out, asked, j, jobs[j][1], vals)
    return out


@pytest.mark.parametrize("name", ["two_element_aerofoil", "plate_with_holes", "pinched_rectangle", "ellipse",
                                  "indents", "regular_3_gon"])
def test_batched_rounds_match_the_per_sliver_rounds(name):
    b = _paper(name).boundary()
    axis = medial_axis(b)
    cross = CrossAngles.of(b)
    got_s = locate_singularities(axis)
    requests = []
    for ei, seg in zip(got_s.host_index[got_s.host == 1], got_s.host_segment[got_s.host == 1]):
        requests.append((axis.edges[ei], int(seg), 1, True))
    requests += [(e, i, k, st) for e in axis.edges[:3] for i in range(min(4, len(e.points) - 1))
                 for k, st in ((1, False), (-1, True))]
    got = switches._run(b, cross, [(switches._SliverD(e, i), switches._sliver_switches(b, cross, e, i, k, st))
                                   for e, i, k, st in requests])
    want = _ref_run(b, cross, [(_RefSliverD(b, cross, e, i), switches._sliver_switches(b, cross, e, i, k, st))
                               for e, i, k, st in requests])
    assert len(got) == len(want)
    for g, w in zip(got, want):
        assert len(g) == len(w)
        for (pg, kg), (pw, kw) in zip(g, w):
            assert kg == kw
            np.testing.assert_array_equal(pg, pw)


def _dense_bands(b, reach):
    """Which of band_thickness' bands index their cells directly (its rule)."""
    from medial_cad.core import _kernels_sampling as ks

    top = reach.max()
    band = np.minimum(np.floor(np.log2(top / np.maximum(reach, top * 1e-300)) / 2), 600).astype(np.int64)
    x, y = b.points[:, 0], b.points[:, 1]
    out = []
    for k in np.unique(band):
        cell = reach[band == k].max() * (1 + 1e-9) / ks.SPLIT
        ny = int(np.floor((y.max() - y.min()) / cell)) + 2 * ks.SPLIT + 3
        pad = (ks.SPLIT + 1) * ny + ks.SPLIT + 1
        span = int(np.floor((x.max() - x.min()) / cell)) * ny + ny - ks.SPLIT - 2 + 2 * pad + 1 - ks.SPLIT
        out.append(span <= ks.DENSE * len(x) + 4096)
    return out


@pytest.mark.parametrize("name", ["two_element_aerofoil", "plate_with_holes", "l_shape"])
def test_band_thickness_dense_and_sparse_cells_match_kd_tree(kernels, name):
    # reaches from 1e-4 to 0.5 of the diagonal: the coarse bands' cells
    # indexed directly, the fine bands' searched
    b = _paper(name).boundary()
    rng = np.random.default_rng(23)
    reach = b.diagonal * 10 ** rng.uniform(-4, -0.3, len(b.points))
    dense = _dense_bands(b, reach)
    assert any(dense) and not all(dense)
    band = np.minimum(np.floor(np.log2(reach.max() / reach) / 2), 600).astype(np.int64)
    bands = np.unique(band)
    x, y = np.ascontiguousarray(b.points[:, 0]), np.ascontiguousarray(b.points[:, 1])
    cc = b.corner_counts()
    rest = (b.loop, b.arclength, b.loop_lengths, b.loop_offsets, cc[0], cc[1], b.is_corner, b.convex_mask)
    ref, ref_n = np.full(len(x), np.inf), np.zeros(len(x), dtype=np.int64)
    for a, c, both in sampling._band_pairs(b.points, reach, band, bands):
        kernels.pair_thickness(np.ascontiguousarray(a), np.ascontiguousarray(c), both, x, y, reach, ref, ref_n,
                               *rest)
    got, got_n = np.full(len(x), np.inf), np.zeros(len(x), dtype=np.int64)
    assert kernels.band_thickness(band, bands, x, y, reach, got, got_n, *rest)
    np.testing.assert_array_equal(got, ref)
    np.testing.assert_array_equal(got_n, ref_n)


# -- singularities: the per-point data of all edges at once -------------------

def _ref_flow_types(edge, psi_left, psi_right):
    """singularities._flow_types before it ran on all edges at once."""
    import math

    from medial_cad.core.crossfield import QUARTER, wrap_quarter
    from medial_cad.core.fastnum import row_norms

    def adjusted(points, side, psi):
        u = side.points - points
        ang = np.arctan2(u[:, 1], u[:, 0])
        at_corner = side.corner >= 0
        if at_corner.any():
            ang[at_corner] = ang[at_corner] - wrap_quarter(ang[at_corner] - psi[at_corner])
        return ang

    a = adjusted(edge.points, edge.left, psi_left)
    b = adjusted(edge.points, edge.right, psi_right)
    theta = np.abs(np.mod(a - b + math.pi, 2 * math.pi) - math.pi)
    degenerate = row_norms(edge.left.points - edge.right.points) <= 1e-12
    theta = np.where(degenerate, edge.medial_angle, theta)
    return np.clip(np.floor((math.pi - theta) / QUARTER + 0.5), 0, 2).astype(np.int64)


def test_atan2_probe_holds_here():
    from medial_cad.core import singularities as sg

    assert sg.atan2_is_elementwise()


@pytest.mark.parametrize("elementwise", [True, False])
@pytest.mark.parametrize("name", ["two_element_aerofoil", "plate_with_holes", "pinched_rectangle", "ellipse",
                                  "indents", "regular_3_gon", "annulus", "l_shape"])
def test_per_point_matches_the_per_edge_code(name, elementwise, monkeypatch):
    from medial_cad.core import singularities as sg
    from medial_cad.core.crossfield import wrap_quarter
    from medial_cad.core.fastnum import row_norms

    monkeypatch.setattr(sg, "atan2_is_elementwise", lambda: elementwise)
    b = _paper(name).boundary()
    axis = medial_axis(b)
    cross = CrossAngles.of(b)
    tol = 1e-9 * max(b.loop_lengths.max(), 1e-300)
    per_point = sg._per_point(b, cross, axis.edges, tol)
    located = sg._cross_at_contacts(cross, axis.edges)
    for ei, e in enumerate(axis.edges):
        # locate_singularities' loop body before the edges were done together
        (pl, sl), (pr, sr) = located[ei]
        ll, lr = b.curve_loop[e.left.curve], b.curve_loop[e.right.curve]
        left_turn = cross.along((pl[1:], sl[1:], ll[1:]), (pl[:-1], sl[:-1], ll[:-1]), tol)
        right_turn = cross.along((pr[:-1], sr[:-1], lr[:-1]), (pr[1:], sr[1:], lr[1:]), tol)
        rho = sg._settle_end_ties(wrap_quarter(pl - pr), left_turn + right_turn)
        vertex_contact = ((e.left.corner >= 0) | (e.right.corner >= 0)) & (
            row_norms(e.left.points - e.right.points) > 1e-12)
        key_l = switches.contact_key(b, e.left.corner, e.left.curve)
        key_r = switches.contact_key(b, e.right.corner, e.right.curve)
        steps = (((key_l[1:] != key_l[:-1]) & ((key_l[1:] < 0) | (key_l[:-1] < 0)))
                 | ((key_r[1:] != key_r[:-1]) & ((key_r[1:] < 0) | (key_r[:-1] < 0))))
        want = ((pl, sl, ll), (pr, sr, lr), rho, left_turn, right_turn, vertex_contact, steps,
                _ref_flow_types(e, pl, pr))
        got = per_point(ei)
        assert len(got) == len(want)
        for g, w in zip(got[:2], want[:2]):
            for ga, wa in zip(g, w):
                np.testing.assert_array_equal(ga, wa, strict=True)
        for ga, wa in zip(got[2:], want[2:]):
            np.testing.assert_array_equal(ga, wa, strict=True)


def _ref_at(cross, curve, param, corner):
    """CrossAngles.at before the line angles were kept and the angles taken at once."""
    from medial_cad.core.crossfield import _angle, _wrap_pi

    b = cross.boundary
    curve = np.asarray(curve, dtype=np.int64)
    param = np.asarray(param, dtype=float)
    corner = np.asarray(corner, dtype=np.int64)
    i, s = b.locate(curve, param)
    psi = np.zeros(len(curve))
    for ci in sorted(set(curve.tolist())):
        sel = np.nonzero(curve == ci)[0]
        tangent = _angle(b.curves[ci].tangent(param[sel]))
        psi[sel] = cross.at_sample[i[sel]] + _wrap_pi(tangent - _angle(b.tangents[i[sel]]))
    at_corner = corner >= 0
    if at_corner.any():
        cs = b.corners.sample[corner[at_corner]]
        psi[at_corner] = cross.at_sample[cs] - 0.5 * cross.corner_jump[corner[at_corner]]
        s[at_corner] = b.arclength[cs]
    return psi, s


@pytest.mark.parametrize("elementwise", [True, False])
@pytest.mark.parametrize("name", ["two_element_aerofoil", "plate_with_holes", "pinched_rectangle", "ellipse",
                                  "indents", "stadium", "annulus", "l_shape"])
def test_cross_angles_at_matches_the_per_curve_code(name, elementwise, monkeypatch):
    from medial_cad.core import crossfield

    monkeypatch.setattr(crossfield, "atan2_is_elementwise", lambda: elementwise)
    b = _paper(name).boundary()
    cross = CrossAngles.of(b)
    rng = np.random.default_rng(31)
    for m in (0, 1, 7, 200):
        curve = rng.integers(0, len(b.curves), m)
        param = b.curve_t0[curve] + rng.uniform(0, 1, m) * (b.curve_t1[curve] - b.curve_t0[curve])
        n_c = len(b.corners.sample)
        corner = np.where(rng.uniform(size=m) < 0.2, rng.integers(0, max(n_c, 1), m), -1) if n_c else np.full(m, -1)
        got, want = cross.at(curve, param, corner), _ref_at(cross, curve, param, corner)
        np.testing.assert_array_equal(got[0], want[0], strict=True)
        np.testing.assert_array_equal(got[1], want[1], strict=True)


def _ref_boundary_between(cross, arrivals, starts, tol):
    """singularities._boundary_between before its plain-float turn."""
    total = 0.0
    used = set()
    for psi_x, s_x, loop_x in arrivals:
        best, best_j = None, None
        for j, (_, s_y, loop_y) in enumerate(starts):
            if loop_y != loop_x or j in used:
                continue
            length = cross.boundary.loop_lengths[loop_x]
            forward = s_y - s_x
            forward = forward + length if forward < -tol else max(forward, 0.0)
            if best is None or forward < best:
                best, best_j = forward, j
        used.add(best_j)
        psi_y, s_y, loop_y = starts[best_j]
        total += float(cross.along((np.array([psi_x]), np.array([s_x]), np.array([loop_x])),
                                   (np.array([psi_y]), np.array([s_y]), np.array([loop_y])), tol)[0])
    return total


@pytest.mark.parametrize("name", ["two_element_aerofoil", "plate_with_holes", "annulus", "indents"])
def test_boundary_between_matches_along(name):
    from medial_cad.core import singularities as sg

    b = _paper(name).boundary()
    cross = CrossAngles.of(b)
    tol = 1e-9 * max(b.loop_lengths.max(), 1e-300)
    rng = np.random.default_rng(37)
    for _ in range(200):
        m = int(rng.integers(1, 4))
        loops = rng.integers(0, b.n_loops, m)
        ends = [[(np.float64(rng.uniform(-10, 10)), np.float64(rng.uniform(0, b.loop_lengths[lp])), np.int64(lp))
                 for lp in loops] for _ in range(2)]
        ends[1][0] = (ends[1][0][0], ends[0][0][1], ends[1][0][2])  # a start at its arrival: no lap
        got = sg._boundary_between(cross, ends[0], ends[1], tol)
        assert got == _ref_boundary_between(cross, ends[0], ends[1], tol)
