"""The rewritten kernels give the numbers of the ones they replaced, bit
for bit: the energy kernel split into a gather and a branch-free
(vectorised) loop (:func:`medial_cad.meshing._numba_kernels._corner_energy`),
which raises where the one-loop kernel's division by zero raised; and the
polish sweeps with the 8 directions innermost (``_qualities``)."""

import math

import numpy as np
import pytest

numba = pytest.importorskip("numba")

from medial_cad.meshing import _numba_kernels as K  # noqa: E402
from medial_cad.meshing import relaxation, smoothing  # noqa: E402

from .conftest import meshed  # noqa: E402


@numba.njit(cache=False)
def _reference_corner_energy(p, v, nx, pv, slot_v, slot_nx, slot_pv, n, delta2, target, weight, kappa, short):
    """The gradient of :class:`~.relaxation._Energy` (filling ``kappa``
    and ``short`` for the value): its array expressions element by
    element, the gradient summed in np.bincount's order."""
    m = len(v)
    gx = np.zeros(n)
    gy = np.zeros(n)
    gax = np.empty(m)
    gay = np.empty(m)
    gbx = np.empty(m)
    gby = np.empty(m)
    for i in range(m):
        a, b, o = nx[i], pv[i], v[i]
        ax, ay = p[a, 0] - p[o, 0], p[a, 1] - p[o, 1]
        bx, by = p[b, 0] - p[o, 0], p[b, 1] - p[o, 1]
        c = ax * by - ay * bx
        root = math.sqrt(c * c + delta2)
        creg = 0.5 * (c + root)
        dcreg = 0.5 * (1.0 + c / root)
        aa, bb = ax * ax + ay * ay, bx * bx + by * by
        k = (aa + bb) / (2.0 * creg)
        lab = math.sqrt(aa * bb)
        if not lab > 0:
            lab = 1e-300
        sine = c / lab
        sh = target - sine
        if not sh > 0.0:
            sh = 0.0
        kappa[i] = k
        short[i] = sh
        w = 2.0 * k / creg
        gs = (-2.0 * weight) * sh
        fc = -w * k * dcreg + gs / lab
        fa = w - gs * sine / (aa if aa > 0 else 1e-300)
        fb = w - gs * sine / (bb if bb > 0 else 1e-300)
        gax[i], gay[i] = fa * ax + fc * by, fa * ay - fc * bx
        gbx[i], gby[i] = fb * bx - fc * ay, fb * by + fc * ax
    for i in range(m):
        gx[slot_nx[i]] += gax[i]
        gy[slot_nx[i]] += gay[i]
    for i in range(m):
        gx[slot_pv[i]] += gbx[i]
        gy[slot_pv[i]] += gby[i]
    for i in range(m):
        gx[slot_v[i]] += -(gax[i] + gbx[i])
        gy[slot_v[i]] += -(gay[i] + gby[i])
    out = np.empty(2 * (n - 1))
    for i in range(n - 1):
        out[2 * i] = gx[i]
        out[2 * i + 1] = gy[i]
    return out


def _bits(a):
    a = np.asarray(a)
    return a.dtype, a.shape, a.tobytes()


def _cases():
    rng = np.random.default_rng(21)
    for name in ("pinched_rectangle", "two_element_aerofoil", "plate_with_holes"):
        mesh = meshed(name, smoothing=0)[2]
        points, quads, free = mesh.points, mesh.quads, mesh.node_curve < 0
        origin, scale = smoothing._normalised(points, quads)
        unit = (points - origin) / scale
        for jitter in (0.0, 0.3, 3.0):  # 3.0 folds many corners
            moved = unit.copy()
            moved[free] += jitter * rng.normal(size=(int(free.sum()), 2)) * 0.05
            yield relaxation._Energy(moved, quads, free, 0.9, 100.0), moved
    # random corners: zero-length sides, collinear ones, huge and tiny ones
    n = 60
    pts = rng.normal(size=(n, 2)) * 10 ** rng.uniform(-150, 150, (n, 1))
    pts[5] = pts[4]
    pts[7] = 2 * pts[6] - pts[8]
    quads = rng.integers(0, n, (80, 4))
    free = rng.random(n) < 0.7
    yield relaxation._Energy(pts, quads, free, 0.9, 100.0), pts


def _run(fn, energy, p, delta2=None):
    k = len(energy.v)
    slots = (energy.idx[2 * k:], energy.idx[:k], energy.idx[k:2 * k])
    kappa, short = np.empty(k), np.empty(k)
    try:
        grad = fn(p, energy.v, energy.nx, energy.pv, *slots, energy.n,
                  energy.delta2 if delta2 is None else delta2, energy.target, energy.weight, kappa, short)
    except ZeroDivisionError:
        return "ZeroDivisionError"
    return grad, kappa, short


def test_corner_energy_is_the_one_loop_kernel():
    for energy, p in _cases():
        for delta2 in (None, 0.0, 1e-300):
            got, want = _run(K._corner_energy, energy, p, delta2), _run(_reference_corner_energy, energy, p, delta2)
            if isinstance(want, str):
                assert got == want
            else:
                assert all(_bits(a) == _bits(b) for a, b in zip(got, want, strict=True))


def test_zero_divisor_raises_as_before():
    p = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [0.0, 1.0]])  # a straight corner: c = 0
    energy = relaxation._Energy(p, np.array([[0, 1, 2, 3]]), np.ones(4, dtype=bool), 0.9, 100.0)
    assert _run(_reference_corner_energy, energy, p, 0.0) == "ZeroDivisionError"
    assert _run(K._corner_energy, energy, p, 0.0) == "ZeroDivisionError"


def test_energy_probe_accepts_the_kernel_and_rejects_a_wrong_one():
    assert relaxation.energy_kernel_agrees(K._corner_energy)

    def off_by_one_ulp(*args):
        grad = K._corner_energy(*args)
        grad[0] = np.nextafter(grad[0], np.inf)
        return grad

    assert not relaxation.energy_kernel_agrees(off_by_one_ulp)


# the polish kernels as they were (one _quality call per direction)
@numba.njit(inline="always", error_model="numpy")
def _reference_sine(ax, ay, bx, by):
    return (ax * by - ay * bx) / math.sqrt((ax * ax + ay * ay) * (bx * bx + by * by) + 1e-300)

@numba.njit(error_model="numpy")
def _reference_quality(points, nbr, mask, v, xx, xy):
    out = math.inf
    for w in range(nbr.shape[1]):
        if not mask[v, w]:
            continue
        p, o, n = nbr[v, w, 0], nbr[v, w, 1], nbr[v, w, 2]
        px, py = points[p, 0], points[p, 1]
        ox, oy = points[o, 0], points[o, 1]
        nx, ny = points[n, 0], points[n, 1]
        q = min(min(_reference_sine(nx - xx, ny - xy, px - xx, py - xy), _reference_sine(ox - nx, oy - ny, xx - nx, xy - ny)),
                _reference_sine(xx - px, xy - py, ox - px, oy - py))
        if q < out:
            out = q
    return out


@numba.njit(error_model="numpy")
def _reference_polish_sweeps(points, nbr, mask, order, starts, step, smallest, level, dirs, sweeps, current, stale):
    qual = dirs[:, 0].copy()
    for _ in range(sweeps):
        moved = False
        for c in range(len(starts) - 1):
            for i in range(starts[c], starts[c + 1]):
                v = order[i]
                if not step[v] > smallest[v]:
                    continue
                if stale[v]:
                    current[v] = _reference_quality(points, nbr, mask, v, points[v, 0], points[v, 1])
                    stale[v] = False
                now = current[v]
                if not now < level:
                    continue
                moved = True
                x0, y0, s = points[v, 0], points[v, 1], step[v]
                for d in range(len(dirs)):
                    qual[d] = _reference_quality(points, nbr, mask, v, x0 + s * dirs[d, 0], y0 + s * dirs[d, 1])
                best, top = 0, qual[0]
                for d in range(1, len(dirs)):
                    if qual[d] > top:
                        best, top = d, qual[d]
                if top > min(now, level) + 1e-9 and top > now:
                    points[v, 0] = x0 + s * dirs[best, 0]
                    points[v, 1] = y0 + s * dirs[best, 1]
                    for w in range(nbr.shape[1]):
                        for k in range(3):
                            stale[nbr[v, w, k]] = True
                    stale[v] = False
                    current[v] = top
                    step[v] = s * 1.5
                else:
                    step[v] = s * 0.5
        if not moved:
            break


@pytest.mark.parametrize("name", ["pinched_rectangle", "plate_with_holes", "two_element_aerofoil"])
def test_polish_sweeps_are_the_per_direction_kernel(name, monkeypatch):
    from medial_cad.core import jit
    from medial_cad.meshing import _kernels

    mesh = meshed(name)[2]
    points, quads, movable = mesh.points, mesh.quads, mesh.node_curve < 0
    rng = np.random.default_rng(5)
    calls = []
    jit.enabled(True, min_size=0)
    try:
        _kernels.load(len(points))
        kernel = _kernels.polish_sweeps

        def capture(*args):
            calls.append([a.copy() if isinstance(a, np.ndarray) else a for a in args])
            return kernel(*args)

        monkeypatch.setattr(_kernels, "load", lambda size=None: None)
        monkeypatch.setattr(_kernels, "polish_sweeps", capture)
        for jitter in (0.0, 0.2):
            moved = points.copy()
            moved[movable] += jitter * rng.normal(size=(int(movable.sum()), 2)) * mesh.size
            smoothing.polish(moved, quads, movable)
    finally:
        jit.enabled(True, min_size=jit.MIN_SIZE)
    assert calls
    for args in calls:
        got = [a.copy() if isinstance(a, np.ndarray) else a for a in args]
        want = [a.copy() if isinstance(a, np.ndarray) else a for a in args]
        K._polish_sweeps(*got)
        _reference_polish_sweeps(*want)
        assert all(_bits(a) == _bits(b) for a, b in zip(got, want) if isinstance(a, np.ndarray))
