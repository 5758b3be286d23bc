"""The interval assignment's array-built goal rows and its CSC constraint
matrix: the same arrays as the row-by-row dicts and the CSR matrix they
replace, which milp converted to CSC itself."""

import math
import numpy as np
import pytest
from scipy.sparse import csc_array

from medial_cad.meshing import intervals


def _reference_goal_rows(unknown, goals, scale, n_int, n_var):
    """What intervals._goal_rows computes, one goal at a time (a dict per row, the code it replaced)."""
    rows, lo = [], []
    for j, (x, g, sc) in enumerate(zip(unknown.tolist(), goals, scale)):
        rows.append({x: -1.0 / sc, n_int + j: 1.0})
        lo.append(-g / sc)
        rows.append({x: 1.0 / sc, n_int + j: 1.0})
        lo.append(g / sc)
        rows.append({n_int + j: -1.0, n_var - 1: 1.0})
        lo.append(0.0)
        fl = math.floor(g)
        if intervals._CHORDS and fl < g:
            slope = (2 * fl + 1 - 2 * g) / sc
            rows.append({x: -slope, n_int + j: 1.0})
            lo.append((g - fl) / sc - slope * fl)
    return rows, lo


def _case(rng, n_goals, n_int, halves):
    unknown = rng.integers(0, n_int, n_goals)
    goals = rng.uniform(0.0, 40.0, n_goals)
    goals[::3] = np.round(goals[::3])  # integers: no chord row
    if halves:
        goals[1::4] = np.floor(goals[1::4]) + 0.5  # a zero chord slope: the entry left out
    goals[2::7] = rng.uniform(0.0, 1.0, len(goals[2::7]))  # scale 1 below one
    return unknown, goals, np.maximum(goals, 1.0)


def _rule_rows(rng, n_int, k):
    rows = []
    for _ in range(k):
        r = {int(c): float(v) for c, v in zip(rng.integers(0, n_int, 4), rng.choice([-1.0, 1.0, 2.0], 4))}
        r[int(rng.integers(0, n_int))] = 0.0  # a zero, left out
        rows.append(r)
    return rows


def _same(a, b):
    assert a.shape == b.shape and a.format == b.format
    for name in ("indptr", "indices", "data"):
        x, y = getattr(a, name), getattr(b, name)
        assert x.dtype == y.dtype and np.array_equal(x, y), name
        assert x.tobytes() == y.tobytes(), name


@pytest.mark.parametrize("chords", [True, False])
@pytest.mark.parametrize("seed", range(12))
def test_goal_rows_and_csc_are_the_reference(seed, chords, monkeypatch):
    monkeypatch.setattr(intervals, "_CHORDS", chords)
    rng = np.random.default_rng(seed)
    n_int = int(rng.integers(1, 30))
    n_goals = int(rng.integers(0, 40))
    unknown, goals, scale = _case(rng, n_goals, n_int, halves=seed % 2 == 0)
    n_var = n_int + n_goals + 1
    rules = _rule_rows(rng, n_int, int(rng.integers(0, 8)))
    ref_rows, ref_lo = _reference_goal_rows(unknown, goals, scale, n_int, n_var)
    reference = intervals._csr(rules + ref_rows, n_var)
    cols, vals, low = intervals._goal_rows(unknown, goals, scale, n_int, n_var)
    got = intervals._csr(rules, n_var, (cols, vals))
    _same(got, reference)
    assert np.array(ref_lo, float).tobytes() == low.tobytes()
    _same(got.tocsc(), csc_array(reference))  # what milp made of the CSR matrix
