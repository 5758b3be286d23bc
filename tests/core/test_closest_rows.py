"""closest_among_many gives what one closest_among call per hint set gives, bit for bit."""

import numpy as np

from medial_cad.core import shapes
from medial_cad.core import closest_rows
from medial_cad.core.closest_rows import closest_among_many


def _bits(res):
    if res is None:
        return None
    foot, curve, param, dist = res
    return (np.asarray(foot, float).tobytes(), type(curve), curve, type(param), np.float64(param).tobytes(),
            type(dist), np.float64(dist).tobytes())


def test_closest_among_many_is_closest_among():
    rng = np.random.default_rng(3)
    batched = 0
    for shape in shapes.paper_set():
        b = shape.boundary()
        batched += closest_rows._batchable(b)
        for _ in range(60):
            point = b.points[rng.integers(len(b.points))] + rng.normal(size=2) * 0.2 * b.diagonal
            hints = []
            for _ in range(int(rng.integers(1, 4))):
                s = rng.integers(len(b.points), size=int(rng.integers(1, 4)))
                hints.append((b.curve[s], b.param[s]))
            got = closest_among_many(b, point, hints)
            want = [b.closest_among(point, c, t) for c, t in hints]
            assert [_bits(g) for g in got] == [_bits(w) for w in want]
    assert batched >= 5 or not closest_rows._ufuncs_row_independent()


def test_fallback_when_probe_fails(monkeypatch):
    b = [s for s in shapes.paper_set() if s.name == "pinched_rectangle"][0].boundary()
    calls = []
    monkeypatch.setattr(closest_rows, "_ufuncs_row_independent", lambda: False)
    orig = type(b).closest_among
    monkeypatch.setattr(type(b), "closest_among", lambda self, *a, **k: calls.append(1) or orig(self, *a, **k))
    closest_among_many(b, b.points[3] * 0.9, [(b.curve[:2], b.param[:2])])
    assert calls
