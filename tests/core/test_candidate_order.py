"""in_order: the candidates a stable sort of them all would give, making and
finishing pending ones lazily; and the ray cut's length on floats."""

import numpy as np
import pytest
import shapely

from medial_cad.core.candidate_order import in_order
from medial_cad.core.step2 import _geos_length_is_sqrt, _line_length


def _case(seed):
    """ready (rank, order, candidate), pending (bound, order, make) and the
    stable sort of every candidate that is not left out; ranks on a coarse
    grid so that ties are common."""
    rng = np.random.default_rng(seed)
    ready, pending, everything = [], [], []
    calls = {"make": 0, "finish": 0}
    for order in rng.permutation(int(rng.integers(0, 30))).tolist():
        rank = (int(rng.integers(0, 3)), float(rng.integers(0, 6)) / 4)
        if rng.random() < 0.4:
            cand = (rank, f"ready {order}")
            ready.append((rank, order, cand))
            everything.append((rank, order, cand))
            continue
        bound = (rank[0], rank[1] - float(rng.integers(0, 3)) / 4) if rng.random() < 0.8 else (0, -1.0)
        outcome = rng.random()
        cand = (rank, f"pending {order}")

        def make(rank=rank, cand=cand, outcome=outcome):
            calls["make"] += 1
            if outcome < 0.15:
                return None  # nothing to make (a ray that meets nothing)

            def finish():
                calls["finish"] += 1
                return None if outcome < 0.35 else cand  # left out at the last check
            return rank, finish
        pending.append((bound, order, make))
        if outcome >= 0.35:
            everything.append((rank, order, cand))
    expected = [c for _, _, c in sorted(everything, key=lambda x: (x[0], x[1]))]
    return ready, pending, expected, calls


@pytest.mark.parametrize("seed", range(300))
def test_in_order_is_a_stable_sort_of_the_kept_candidates(seed):
    ready, pending, expected, calls = _case(seed)
    assert list(in_order(ready, pending)) == expected
    assert calls["finish"] <= calls["make"] <= len(pending)


@pytest.mark.parametrize("seed", range(100))
def test_in_order_finishes_only_what_it_yields_or_leaves_out_at_the_top(seed):
    ready, pending, expected, calls = _case(seed)
    first = next(iter(in_order(ready, pending)), None)
    assert first == (expected[0] if expected else None)
    # one candidate taken: every finish called was the best at its time,
    # so at most the left-out ones ranked ahead of it, plus itself
    assert calls["finish"] <= 1 + sum(1 for b, o, m in pending) - len([c for c in expected if "pending" in c[1]])


def test_line_length_is_geos_length():
    rng = np.random.default_rng(5)
    for _ in range(2000):
        p = rng.standard_normal(2) * rng.uniform(1e-4, 1e4)
        q = p + rng.standard_normal(2) * rng.uniform(1e-9, 1e4)
        assert _line_length(p, q) == shapely.LineString([p, q]).length
    assert isinstance(_geos_length_is_sqrt(), bool)


@pytest.mark.parametrize("seed", range(50))
def test_in_order_without_pending_is_the_heap_order(seed):
    ready, _, _, _ = _case(seed)
    expected = [c for _, _, c in sorted(ready, key=lambda x: (x[0], x[1]))]
    assert list(in_order(ready, [])) == expected
    # and with a pending one that makes nothing, the heap path gives the same
    assert list(in_order(ready, [((9, 0.0), 10**6, lambda: None)])) == expected
