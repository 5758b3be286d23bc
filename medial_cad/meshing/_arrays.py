"""numpy's results on the meshing stage's arrays without its slow paths:
the same numbers (or the same integers and booleans) by a faster route,
each checked against the numpy expression it replaces
(tests/meshing/test_mesh_shortcuts.py), and a probe for the one shortcut
that leans on how this machine's numpy loops round (cos and sin)."""

from __future__ import annotations

import functools

import numpy as np

__all__ = ["rows", "column_extremes", "median", "stable_order", "any_below", "trig_is_elementwise", "interp"]


def _compiled_interp():
    """The compiled routine behind np.interp (its C function for real data),
    or np.interp itself where numpy keeps that routine elsewhere."""
    try:
        from numpy._core.multiarray import interp as compiled
    except ImportError:  # pragma: no cover - another numpy layout
        return np.interp
    return compiled


interp = _compiled_interp()
"""``np.interp(x, xp, fp)`` for real ``fp``: np.interp converts ``fp`` with
asarray, finds it real and hands all three to this routine with ``left`` and
``right`` None; called directly, the same routine on the same arrays gives
the same numbers without np.interp's dispatch and checks (a third of its
cost on the meshing's small arrays, called about 200 times a mesh)."""


def rows(a: np.ndarray, index) -> np.ndarray:
    """``a[index]`` for an integer index array: the same rows gathered by
    np.take, which numpy runs several times faster than fancy indexing of
    a 2-D array (that path handles the trailing axis element by element)."""
    return np.take(a, index, axis=0)


def column_extremes(points: np.ndarray, reduce) -> np.ndarray:
    """``reduce(points, axis=0)`` of an (n, 2) array, ``reduce`` being
    np.minimum.reduce or np.maximum.reduce: one 1-D reduction per column,
    faster than numpy's reduction across rows and the same numbers (a
    minimum or maximum is exact, and a nan wins either way)."""
    return np.array([reduce(points[:, 0]), reduce(points[:, 1])])


def median(x) -> float:
    """``float(np.median(x))`` of a non-empty 1-D float64 array, without its
    dispatch: the middle order statistic, or the two middle ones' mean as
    np.mean takes it (their sum, divided by 2); nan when any element is."""
    n = len(x)
    h = n // 2
    part = np.partition(x, [h - 1, h, n - 1] if n % 2 == 0 else [h, n - 1])  # np.median's kth
    if part[-1] != part[-1]:  # a nan sorts last
        return float("nan")
    if n % 2:
        return float(part[h])
    return float((part[h - 1] + part[h]) / 2)


def stable_order(nodes) -> np.ndarray:
    """``np.argsort(nodes, kind="stable")`` of non-negative integers: the
    sorted keys ``node · k + position`` (all distinct, so any sort puts them
    in that one order) give back the positions, and numpy's sort of plain
    integers is much faster than its stable argsort."""
    k = len(nodes)
    if not k or nodes.dtype.kind not in "iu" or int(nodes.min()) < 0 or int(nodes.max()) >= (2 ** 62) // k:
        return np.argsort(nodes, kind="stable")
    return np.sort(nodes.astype(np.int64) * k + np.arange(k)) % k


def any_below(corners: np.ndarray, level: float) -> np.ndarray:
    """``(corners < level).any(axis=1)`` of a (q, 4) array, as the or of its
    four columns (the same booleans, without numpy's slow reduction along a
    short axis)."""
    below = corners < level
    return below[:, 0] | below[:, 1] | below[:, 2] | below[:, 3]


@functools.lru_cache(maxsize=None)
def trig_is_elementwise() -> bool:
    """Whether numpy's cos and sin give each element of an array the number
    they give it alone (a SIMD loop could treat lanes and a tail apart); an
    arc's points are evaluated in one call only where this probe finds so."""
    x = np.random.default_rng(11).uniform(-40.0, 40.0, 517)
    cos, sin = np.cos(x), np.sin(x)
    return all(np.cos(x[i:i + 1])[0] == cos[i] and np.sin(x[i:i + 1])[0] == sin[i] for i in range(len(x)))
