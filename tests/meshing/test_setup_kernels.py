"""The smoothing's set-up compiled (_numba_setup: the incidence table, the
free rows of the adjacency, the polish's first steps, the energy's corner
arrays) gives the arrays of the numpy code it replaced, on real meshes and random quads, and that code
still runs, the same, where the kernels are not bound."""

import numpy as np
import pytest

from medial_cad.core import jit
from medial_cad.meshing import _kernels, relaxation, smoothing

from .conftest import meshed

pytest.importorskip("numba")

_AROUND = np.array([[3, 2, 1], [0, 3, 2], [1, 0, 3], [2, 1, 0]])


def _incidence(n, quads):
    q = np.asarray(quads)
    nodes = q.ravel()
    order = np.argsort(nodes, kind="stable")
    counts = np.bincount(nodes, minlength=n)
    width = int(counts.max()) if len(counts) else 0
    start = np.zeros(n, dtype=np.int64)
    np.cumsum(counts[:-1], out=start[1:])
    rows = nodes[order]
    slot = np.arange(len(nodes)) - start[rows]
    nbr = np.empty((n, width, 3), dtype=np.int64)
    nbr[...] = np.arange(n)[:, None, None]
    nbr[rows, slot] = np.take(q[:, _AROUND].reshape(-1, 3), order, axis=0)
    mask = np.zeros((n, width), dtype=bool)
    mask[rows, slot] = True
    return nbr, mask


def _colour_runs(nbr, mask, nodes):
    colour = np.full(len(nbr), -1, dtype=np.int64)
    for v in nodes.tolist():
        used = colour[nbr[v][mask[v]].ravel()]
        taken = set(used[used >= 0].tolist())
        c = 0
        while c in taken:
            c += 1
        colour[v] = c
    colour = colour[nodes]
    order = nodes[np.argsort(colour, kind="stable")]
    starts = np.zeros(int(colour.max()) + 2 if len(nodes) else 1, dtype=np.int64)
    np.cumsum(np.bincount(colour), out=starts[1:])
    return order, starts


def _free_rows(n, quads, rows):
    q = np.asarray(quads, dtype=np.int64)
    a, b = q.ravel(), np.roll(q, -1, axis=1).ravel()
    keys = np.unique(np.concatenate([a * n + b, b * n + a]))
    row, col = np.divmod(keys, n)
    counts = np.bincount(row, minlength=n)
    keep = np.zeros(n, dtype=bool)
    keep[rows] = True
    indptr = np.zeros(len(rows) + 1, dtype=np.int64)
    np.cumsum(counts[rows], out=indptr[1:])
    return indptr, col[keep[row]], np.maximum(counts[rows], 1).astype(float)


def _same(got, want):
    assert len(got) == len(want)
    for a, b in zip(got, want):
        assert a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()


def _cases():
    rng = np.random.default_rng(21)
    for name in ("squeezed_rectangle", "disc", "two_element_aerofoil", "annulus"):
        _, _, mesh = meshed(name, smoothing=0)
        yield len(mesh.points), mesh.quads
    for trial in range(60):
        n = int(rng.integers(1, 40))
        quads = rng.integers(0, n, size=(int(rng.integers(0, 30)), 4)).astype(np.int64)
        yield n + int(trial % 3 == 0), quads  # some with a node in no quad


def _check(compiled):
    rng = np.random.default_rng(8)
    jit.enabled(compiled, min_size=0)
    try:
        _kernels.load(10)
        assert (_kernels.incidence is not None) == compiled
        for n, quads in _cases():
            nbr, mask = smoothing._incidence(n, quads)
            _same((nbr, mask), _incidence(n, quads))
            for nodes in (np.arange(n), np.sort(rng.choice(n, size=int(rng.integers(0, n + 1)), replace=False))):
                nodes = nodes.astype(np.int64)
                if compiled or len(nodes):  # the numpy path is only asked for nodes
                    _same(smoothing._colour_runs(nbr, mask, nodes), _colour_runs(nbr, mask, nodes))
                _same(relaxation._free_rows(n, quads, nodes), _free_rows(n, quads, nodes))
    finally:
        jit.enabled(True, min_size=jit.MIN_SIZE)


def test_compiled_set_up_is_the_numpy_one():
    _check(True)


def test_numpy_set_up_is_the_reference():
    _check(False)


def test_unsuited_quads_take_the_numpy_path():
    quads = np.array([[0, 1, 2, 3]], dtype=np.int32)
    assert not smoothing._indexable(4, quads)
    assert not smoothing._indexable(3, quads.astype(np.int64))
    assert smoothing._indexable(4, quads.astype(np.int64))
    assert smoothing._indexable(0, np.zeros((0, 4), dtype=np.int64))
    jit.enabled(True, min_size=0)
    try:
        _kernels.load(10)
        _same(smoothing._incidence(4, quads), _incidence(4, quads))
        _same(relaxation._free_rows(4, quads, np.arange(4)), _free_rows(4, quads, np.arange(4)))
    finally:
        jit.enabled(True, min_size=jit.MIN_SIZE)


def _first_steps(points, nbr, mask):
    """polish's first steps in numpy (the code replaced)."""
    edge = np.linalg.norm(points[nbr[..., 2]] - points[:, None, :], axis=-1)
    return 0.25 * np.where(mask, edge, np.inf).min(axis=1)


def test_compiled_first_steps_are_numpys():
    rng = np.random.default_rng(23)
    jit.enabled(True, min_size=0)
    try:
        _kernels.load(10)
        for trial, (n, quads) in enumerate(_cases()):
            if not len(quads):  # polish has quads (numpy's min of none fails)
                continue
            nbr, mask = smoothing._incidence(n, quads)
            points = rng.normal(size=(n, 2)) * 10.0 ** rng.integers(-150, 150)
            if trial % 7 == 3:
                points[rng.integers(0, n)] = np.nan
            got, want = _kernels.first_steps(points, nbr, mask), _first_steps(points, nbr, mask)
            assert got.tobytes() == want.tobytes()
    finally:
        jit.enabled(True, min_size=jit.MIN_SIZE)


def _energy_reference(points, quads, free):
    """_Energy's corner arrays in numpy (the code replaced)."""
    q = np.asarray(quads)
    v, nx, pv = q.ravel(), np.roll(q, -1, axis=1).ravel(), np.roll(q, 1, axis=1).ravel()
    keep = free[v] | free[nx] | free[pv]
    v, nx, pv = v[keep], nx[keep], pv[keep]
    rows = np.nonzero(free)[0]
    slot = np.full(len(points), len(rows), dtype=np.int64)
    slot[rows] = np.arange(len(rows))
    a, b = points[nx] - points[v], points[pv] - points[v]
    area = np.abs(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0])
    return v, nx, pv, rows, np.concatenate([slot[nx], slot[pv], slot[v]]), area


@pytest.mark.parametrize("compiled", [True, False])
def test_energy_corners_are_the_reference(compiled):
    rng = np.random.default_rng(29)
    jit.enabled(compiled, min_size=0)
    try:
        _kernels.load(10)
        assert (_kernels.energy_corners is not None) == compiled
        for trial, (n, quads) in enumerate(_cases()):
            points = rng.normal(size=(n, 2)) * 10.0 ** rng.integers(-40, 40)  # (δ² of 1e100 overflows)
            free = rng.random(n) < (0.0 if trial % 9 == 0 else 0.7)
            energy = relaxation._Energy(points, quads, free, 0.9, 100.0)
            want = _energy_reference(points, quads, free)
            _same((energy.v, energy.nx, energy.pv, energy.free, energy.idx), want[:5])
            assert energy.n == len(want[3]) + 1
            area = want[5]
            delta2 = 4.0 * (1e-3 * float(np.median(area)) if len(area) else 0.0) ** 2
            assert np.float64(energy.delta2).tobytes() == np.float64(delta2).tobytes()
            if compiled:
                _same(_kernels.energy_corners(np.array(points, float), quads, free), want)
    finally:
        jit.enabled(True, min_size=jit.MIN_SIZE)
