"""Step 2's ray kernels (medial_cad.core._kernels_rays) and the paths of
rays._boundary_hit and rays._split_hit that use them give what the numpy
code they replace gave, bit for bit; and so do the fallbacks (kernels off,
probes failing)."""

import math

import numpy as np
import pytest

from medial_cad.core import jit, rays, shapes
from medial_cad.core.blocks import Split
from medial_cad.core.rays import _curve_samples, _root, _same_curve, _side_of
from tests.robustness import strategies as S

pytest.importorskip("numba")


@pytest.fixture
def kernels():
    was = jit.enabled()
    jit.enabled(True)
    k = jit.kernels()
    if min(k.dot_modes()) < 0:
        jit.enabled(was)
        pytest.skip("BLAS rounds the 2-vector dot products another way here: the kernels are not used")
    yield k
    jit.enabled(was)


def _reference_hit(boundary, origin, direction):
    """rays._boundary_hit as it was before the kernels (numpy only, uncached)."""
    best = None
    normal = np.array([-direction[1], direction[0]])
    curve, param, pts = _curve_samples(boundary)
    rel = pts - origin
    side = rel @ normal
    along = rel @ direction
    sign = np.sign(side)
    k = np.nonzero((sign[:-1] * sign[1:] <= 0) & _same_curve(boundary)
                   & (np.maximum(along[:-1], along[1:]) > 0))[0]
    w = side[k] / np.where(side[k] == side[k + 1], 1.0, side[k] - side[k + 1])
    approx = along[k] + w * (along[k + 1] - along[k])
    tol = 1e-9 * boundary.diagonal
    order = np.argsort(np.where(approx > -tol, approx, np.inf))[:4]
    for j in k[order]:
        if best is not None and approx[np.searchsorted(k, j)] > best[0] + 1e-2 * boundary.diagonal:
            break
        crv = boundary.curves[curve[j]]
        t = _root(_side_of(crv, origin, normal), param[j], param[j + 1],
                  side[j], side[j + 1], 1e-13 * max(1.0, abs(param[j + 1] - param[j])))
        p = crv.evaluate(t)[0]
        dist = float((p - origin) @ direction)
        if dist > tol and (best is None or dist < best[0]):
            best = (dist, p, int(curve[j]), t)
    return best


def _faces():
    out = list(shapes.paper_set())
    fams = sorted(S.FAMILIES)
    out += [S.generate(fams[i % len(fams)], S.RandomSource(71000 + i)) for i in range(12)]
    return [shape.boundary() for shape in out]


_BOUNDARIES = []


def _boundaries():
    if not _BOUNDARIES:
        _BOUNDARIES.extend(_faces())
    return _BOUNDARIES


def _rays(rng, b, n):
    """Rays from sample points exactly, from near the boundary and from
    inside the face's box, in any direction; and from sample points along
    the axes (on straight edges along an axis: equal chord estimates)."""
    _, _, pts = _curve_samples(b)
    out = []
    for r in range(n):
        i = rng.integers(len(pts))
        a = rng.uniform(-math.pi, math.pi)
        d = np.array([math.cos(a), math.sin(a)])
        if r % 4 == 0:
            origin = pts[i].copy()
        elif r % 4 == 1:
            origin = pts[i] + rng.normal(size=2) * 1e-3 * b.diagonal
        elif r % 4 == 2:
            origin = rng.uniform(pts.min(0), pts.max(0))
        else:
            origin = pts[i].copy()
            d = np.array([(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0)][r // 4 % 4])
        out.append((np.ascontiguousarray(origin), d))
    return out


def _same(got, want):
    if got is None or want is None:
        return got is None and want is None
    return (type(got[0]) is type(want[0]) and got[0] == want[0] and got[1].tobytes() == want[1].tobytes()
            and got[2] == want[2] and type(got[3]) is type(want[3]) and np.float64(got[3]) == want[3])


def test_boundary_hits_are_the_numpy_ones(kernels):
    rng = np.random.default_rng(41)
    ties = hits = 0
    for b in _boundaries():
        modes = kernels.dot_modes()
        for origin, d in _rays(rng, b, 60):
            got = rays._compiled_hit(kernels, modes, b, origin, d)
            assert _same(got, _reference_hit(b, origin, d))
            hits += got is not None
            _, _, pts = _curve_samples(b)
            ties += not kernels.ray_scan(pts, *origin.tolist(), *d.tolist(), _same_curve(b), modes[2],
                                         1e-9 * b.diagonal)[4]
    assert hits > 500 and ties > 20, (hits, ties)  # the sort's order for equal estimates is used too
    assert any((rays._ray_curves(b)[0][:, 0] == -1).any() for b in _boundaries())  # and rays left to numpy


def test_ray_scan_is_numpys(kernels):
    rng = np.random.default_rng(43)
    for b in _boundaries()[:13]:
        _, _, pts = _curve_samples(b)
        same = _same_curve(b)
        tol = 1e-9 * b.diagonal
        for origin, d in _rays(rng, b, 30):
            side, k, approx, order, unique = kernels.ray_scan(pts, *origin.tolist(), *d.tolist(), same,
                                                              kernels.dot_modes()[2], tol)
            rel = pts - origin
            assert np.array_equal(side, rel @ np.array([-d[1], d[0]]))
            k0, approx0 = kernels.chord_crossings(rel @ np.array([-d[1], d[0]]), rel @ d, same)
            assert np.array_equal(k, k0) and np.array_equal(approx, approx0)
            if unique:
                assert np.array_equal(order, np.argsort(np.where(approx > -tol, approx, np.inf))[:4])


def test_ray_roots_are_root_of_side_of(kernels):
    from medial_cad.core.curve_table import CurveTable
    from medial_cad.core.geometry import Arc, Line

    rng = np.random.default_rng(47)
    extra = [Line(np.array([0.0, 0.0]), np.array([1e-9, 3.0])), Arc(np.array([1e3, -2.0]), 1e-4, 1.0, -6.0)]
    fake = type("B", (), {"curves": extra, "curve_table": CurveTable(extra)})()
    mode = kernels.dot_modes()[0]
    checked = {0: 0, 1: 0, 2: 0}
    for b in _boundaries() + [fake]:
        table, nurbs = rays._ray_curves(b)
        kinds = table[:, 0].astype(int).tolist()
        for ci, crv in enumerate(b.curves):
            if kinds[ci] < 0 or kinds[ci] == 1 and not rays._arc_trig_is_numpys():
                continue
            for _ in range(80 if kinds[ci] == 2 else 8):
                origin = crv.evaluate(rng.uniform(crv.t0, crv.t1))[0] + rng.normal(size=2) * 0.1
                a = rng.uniform(-math.pi, math.pi)
                d = np.array([math.cos(a), math.sin(a)])
                side = _side_of(crv, origin, np.array([-d[1], d[0]]))
                lo, hi = (np.float64(x) for x in np.sort(rng.uniform(crv.t0, crv.t1, 2)))
                f_lo, f_hi = np.float64(side(lo)), np.float64(side(hi))
                for f_a, f_b in ((f_lo, f_hi), (np.float64(0.0), f_hi), (f_lo, np.float64(-0.0))):
                    xtol = 1e-13 * max(1.0, abs(hi - lo))
                    want = _root(side, lo, hi, f_a, f_b, xtol)
                    t, px, py, dist = kernels.ray_root(table, ci, *origin.tolist(), *d.tolist(), lo, hi, f_a, f_b,
                                                       xtol, mode, *nurbs)
                    p = crv.evaluate(want)[0]
                    assert np.float64(t) == want and np.array([px, py]).tobytes() == p.tobytes()
                    assert dist == float((p - origin) @ d)
                    checked[kinds[ci]] += 1
    # lines, arcs (where the kernels' cos and sin are numpy's, else arcs take numpy) and NURBS curves
    kinds = (0, 1, 2) if rays._arc_trig_is_numpys() else (0, 2)
    assert min(checked[k] for k in kinds) > 100, checked


def test_boundary_hit_fallbacks(kernels, monkeypatch):
    """Kernels off, the dot products' probe failing, the trigonometry probe
    failing: each path gives the numpy hits (through _boundary_hit, cache
    cleared)."""
    from medial_cad.core.block_pieces import _memo

    rng = np.random.default_rng(53)
    boundaries = _boundaries()[::3]
    cases = [(b, o, d) for b in boundaries for o, d in _rays(rng, b, 20)]
    want = [_reference_hit(b, o, d) for b, o, d in cases]

    def check():
        for (b, o, d), w in zip(cases, want):
            _memo(b).pop("ray_hits", None)
            _memo(b).pop("ray_kernel_args", None)
            assert _same(rays._boundary_hit(b, o, d), w)

    with monkeypatch.context() as m:
        m.setattr(rays, "_arc_trig_is_numpys", lambda: False)
        check()
    with monkeypatch.context() as m:
        m.setattr(kernels, "dot_modes", lambda: (-1, 0, 0))
        check()
    jit.enabled(False)
    try:
        check()
    finally:
        jit.enabled(True)
    check()


def test_dot_modes_hold_on_other_operands(kernels):
    from medial_cad.core._kernels_rays import _dot2, _rows

    rng = np.random.default_rng(59)
    vector, one, many = kernels.dot_modes()
    for n in list(range(1, 40)) + [129, 500, 2001]:
        for _ in range(3):
            rel = rng.standard_normal((n, 2)) * 10.0 ** rng.uniform(-5, 5, (n, 1))
            v = rng.standard_normal(2)
            assert np.array_equal(_rows(rel, v[None, :], one if n == 1 else many), rel @ v)
            assert all(_dot2(a[0], a[1], v[0], v[1], vector) == float(a @ v) for a in rel)


def _reference_split_hit(origin, direction, splits, far, tol):
    """rays._split_hit's float loop, as it was before the kernel."""
    from medial_cad.core.rays import _segments

    a, b, owner, segment = _segments(splits)
    d2 = b - a
    rows = list(zip(a[:, 0].tolist(), a[:, 1].tolist(), d2[:, 0].tolist(), d2[:, 1].tolist()))
    d1 = far * direction
    d1x, d1y = float(d1[0]), float(d1[1])
    ox, oy = float(origin[0]), float(origin[1])
    ok, ts = [], []
    for k, (ax, ay, d2x, d2y) in enumerate(rows):
        den = d1x * d2y - d1y * d2x
        if not abs(den) >= 1e-300:
            continue
        wx, wy = ax - ox, ay - oy
        t = (wx * d2y - wy * d2x) / den
        if not 0 <= t <= 1:
            continue
        u = (wx * d1y - wy * d1x) / den
        if 0 <= u <= 1:
            ok.append(k)
            ts.append(t)
    if not ok:
        return None
    hits = origin + np.array(ts)[:, None] * d1
    dist = (hits - origin) @ direction
    good = np.nonzero(dist > tol)[0]
    if not len(good):
        return None
    j = good[np.argmin(dist[good])]
    i = ok[j]
    return float(dist[j]), hits[j], int(owner[i]), int(segment[i])


@pytest.mark.parametrize("path", ["compiled", "numpy", "unprobed"])
def test_split_hits_are_the_float_loops(kernels, path, monkeypatch):
    rng = np.random.default_rng(61)
    grid = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    if path == "unprobed":
        monkeypatch.setattr(kernels, "dot_modes", lambda: (0, 0, -1))
    jit.enabled(path != "numpy")
    try:
        seen = 0
        for r in range(600):
            if r % 4 == 0:  # shared nodes, parallel and collinear segments, hits at the ends: ties
                splits = [Split(grid[rng.permutation(4)[:int(rng.integers(2, 5))]], (0, 0.0), (0, 0.0))
                          for _ in range(int(rng.integers(1, 6)))]
                origin = rng.choice([-0.5, 0.0, 0.5, 1.0], 2)
                a = rng.choice([0.0, 0.25, 0.5, 1.0, 1.25]) * math.pi
            else:
                splits = [Split(rng.uniform(-1, 1, (int(rng.integers(2, 5)), 2)), (0, 0.0), (0, 0.0))
                          for _ in range(int(rng.integers(1, 8)))]
                origin = rng.uniform(-1, 1, 2)
                a = rng.uniform(0, 2 * math.pi)
            d = np.array([math.cos(a), math.sin(a)])
            got = rays._split_hit(origin, d, splits, 8.0, 1e-9)
            want = _reference_split_hit(origin, d, splits, 8.0, 1e-9)
            assert (got is None) == (want is None)
            if got is not None:
                seen += 1
                assert type(got[0]) is float and got[0] == want[0] and got[1].tobytes() == want[1].tobytes()
                assert got[2:] == want[2:]
        assert seen > 200
    finally:
        jit.enabled(True)


@pytest.mark.parametrize("compiled", [True, False])
def test_nearest_corner_is_row_norms_min(kernels, compiled):
    from medial_cad.core.fastnum import row_norms
    from medial_cad.core.step2 import _nearest

    rng = np.random.default_rng(67)
    jit.enabled(compiled)
    try:
        for n in (1, 2, 3, 8, 40):
            for _ in range(200):
                pts = rng.standard_normal((n, 2)) * 10.0 ** rng.uniform(-6, 6, (n, 1))
                p = rng.standard_normal(2) * 10.0 ** rng.uniform(-6, 6)
                if rng.random() < 0.1:
                    pts[rng.integers(n)] = rng.choice([np.nan, np.inf, 0.0])
                got, want = _nearest(pts, p), row_norms(pts - p).min()
                assert np.array_equal(np.float64(got), want, equal_nan=True)
    finally:
        jit.enabled(True)


def test_curve_samples_are_linspace_samples():
    from medial_cad.core.block_pieces import _memo

    for b in _boundaries():
        _memo(b).pop("curve_samples", None)
        curve, param, pts = _curve_samples(b)
        ts = [np.linspace(crv.t0, crv.t1, 129) for crv in b.curves]
        assert np.array_equal(curve, np.concatenate([np.full(129, ci) for ci in range(len(b.curves))]))
        assert np.concatenate(ts).tobytes() == param.tobytes()
        assert np.concatenate([crv.evaluate(t) for crv, t in zip(b.curves, ts)]).tobytes() == pts.tobytes()
