"""The decomposition's fast paths give exactly what the plain computations
they replace gave (bit for bit: the splits and blocks must not move)."""

import math

import numpy as np

from medial_cad import Options, partition
from medial_cad.core import shapes
from medial_cad.core.cuts import clear_of
from medial_cad.core.rays import _segments, _split_hit
from medial_cad.core.decompose import _straightest_clear, decompose
from medial_cad.core.step2 import _length, _rank


def test_rank_rounds_as_numpy_does():
    rng = np.random.default_rng(1)
    values = np.concatenate([rng.uniform(0, 1, 20000), rng.uniform(0, 50, 20000),
                             np.round(rng.uniform(0, 3, 5000), 6) + 5e-7])  # half-way cases too
    for x in values:
        kind, got = _rank(1, np.float64(x), np.float64(0.0))
        want = round(np.float64(x) + 0.25 * np.float64(0.0) + 0.25 * 0.0, 6)
        assert kind == 1 and type(got) is type(want) and got.tobytes() == want.tobytes()
    assert _rank(0, 0.1, 0.2, 0.3) == (0, round(0.1 + 0.25 * 0.2 + 0.25 * 0.3, 6))  # plain floats: Python's round


def test_lengths_are_numpys_norms():
    """On any machine: √(x² + y²) where numpy's norm is that, numpy's otherwise."""
    rng = np.random.default_rng(2)
    for v in rng.standard_normal((20000, 2)) * rng.uniform(1e-3, 1e3, (20000, 1)):
        assert _length(v[0], v[1]) == float(np.linalg.norm(v))


def test_lengths_fall_back_to_numpy_where_the_probe_fails(monkeypatch):
    from medial_cad.core import step2

    monkeypatch.setattr(step2, "norm_is_sqrt", lambda: False)
    v = np.array([0.1, 0.7])
    assert step2._length(*v) == float(np.linalg.norm(v))


def _split_hit_numpy(origin, direction, splits, far, tol):
    """The array version the float loop replaced."""
    a, b, owner, segment = _segments(splits)
    d1 = far * direction
    d2 = b - a
    den = d1[0] * d2[:, 1] - d1[1] * d2[:, 0]
    w = a - origin
    safe = np.where(np.abs(den) >= 1e-300, den, 1.0)
    t = (w[:, 0] * d2[:, 1] - w[:, 1] * d2[:, 0]) / safe
    u = (w[:, 0] * d1[1] - w[:, 1] * d1[0]) / safe
    ok = (np.abs(den) >= 1e-300) & (t >= 0) & (t <= 1) & (u >= 0) & (u <= 1)
    if not ok.any():
        return None
    hits = origin + t[ok, None] * d1
    dist = (hits - origin) @ direction
    good = np.nonzero(dist > tol)[0]
    if not len(good):
        return None
    j = good[np.argmin(dist[good])]
    i = np.nonzero(ok)[0][j]
    return float(dist[j]), hits[j], int(owner[i]), int(segment[i])


def test_split_hit_matches_the_array_version():
    from medial_cad.core.blocks import Split

    rng = np.random.default_rng(3)
    for _ in range(300):
        splits = [Split(rng.uniform(-1, 1, (int(rng.integers(2, 5)), 2)), (0, 0.0), (0, 0.0))
                  for _ in range(int(rng.integers(1, 8)))]
        origin = rng.uniform(-1, 1, 2)
        a = rng.uniform(0, 2 * math.pi)
        direction = np.array([math.cos(a), math.sin(a)])
        got, want = _split_hit(origin, direction, splits, 8.0, 1e-9), _split_hit_numpy(origin, direction, splits, 8.0,
                                                                                       1e-9)
        assert (got is None) == (want is None)
        if got is not None:
            assert got[0] == want[0] and got[1].tobytes() == want[1].tobytes() and got[2:] == want[2:]


def test_hole_cut_choice_is_the_first_best_clear_point():
    sing = partition(shapes.plate_with_holes(), options=Options(strict=True)).singularities
    axis = sing.medial_axis
    b = axis.boundary
    later = list(decompose(sing, strict=False).splits)
    for splits in ([], later[:1], later[:4]):
        for loop in range(1, b.n_loops):
            best = None  # every point in turn, a strictly better clear one kept
            for e in axis.edges:
                ll, lr = b.curve_loop[e.left.curve], b.curve_loop[e.right.curve]
                for i in np.nonzero(((ll == loop) ^ (lr == loop)) & (e.radius > 0))[0]:
                    score = abs(e.medial_angle[i] - math.pi)
                    if (best is None or score < best[0]) and clear_of(splits, e, i):
                        best = (score, e, i)
            got = _straightest_clear(axis, b, splits, loop)
            assert (got is None) == (best is None)
            if got is not None:
                assert got[1] is best[1] and got[2] == best[2] and got[0] == best[0]
