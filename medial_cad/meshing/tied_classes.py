"""The interval assignment's classes of tied unknowns (see :mod:`.intervals`).

Most template rules tie two unknowns equal (a row x_a − x_b = 0: a one-edge
side and its opposite in a grid block, a one-edge half side and its spoke
in a midpoint one). Each class of unknowns so tied takes one integer k, and
its members' relative deviations |k − g_j| / scale_j tabulated over k give
a lower bound on the optimum without an LP (:func:`_tied_estimate`) and,
where every rule is such a tie, the optimum itself (:func:`_separable_optimum`);
:mod:`.tied_groups` takes the classes a few other rules join.
"""

from __future__ import annotations

import types
from typing import NamedTuple

import numpy as np

_ENUMERATED = 256
"""The most integers a class's goals may span for its k to be tried one by
one; a class of wider ones (a fine size on a long edge) counts with a bound
over real k."""


def tie(row, low, high, n_int):
    """(a, b) where the rule ``low <= row <= high`` is x_a − x_b = 0 (or
    x_b − x_a = 0) over integer unknowns a, b < ``n_int``; else None."""
    if low == high == 0.0 and len(row) == 2:
        (ca, va), (cb, vb) = row.items()
        if va == -vb and abs(va) == 1.0 and ca < n_int and cb < n_int:
            return ca, cb
    return None


def roots(n, pairs) -> list:
    """Each of ``n`` items' root once every (a, b) of ``pairs`` has joined
    a's tree to b's (a disjoint-set forest with path halving)."""
    parent = list(range(n))

    def find(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for a, b in pairs:
        parent[find(a)] = find(b)
    return [find(i) for i in range(n)]


class TiedClasses(NamedTuple):
    """:func:`_tied_classes`' tables. Goals are numbered as ``unknown``
    lists them; ``order`` sorts them by class (stably), ``first`` is each
    class's first place in that order and ``member`` each place's class."""

    every: bool  # every rule is such a tie
    cls: np.ndarray  # (J,) each goal's class
    k: np.ndarray  # (C, K) the k tabulated for each class
    worst: np.ndarray  # (C, K) the worst member's dev at each k (inf beyond the class's last k)
    total: np.ndarray  # (C, K) the members' summed dev at each k (likewise)
    wide: np.ndarray  # (C,) the classes whose goals span more than _ENUMERATED integers
    g_lo: np.ndarray  # (C,) each class's lowest goal
    g_hi: np.ndarray  # (C,) and highest
    s_max: np.ndarray  # (C,) and largest scale
    others: list  # the indices of the rules that are not such ties
    order: np.ndarray  # (J,)
    first: np.ndarray  # (C,)
    member: np.ndarray  # (J,)
    least: np.ndarray  # (C,) each class's lowest allowed k (its members' largest lower bound)


def _tied_classes(rows, lo, hi, n_int, unknown, goals, scale, lower) -> TiedClasses:
    """The classes of unknowns that rules x_a − x_b = 0 tie equal, each
    taking one integer k >= its members' lower bounds, and their deviations
    dev_j(k) = |k − g_j| / scale_j: for each class the k from its lowest
    allowed integer up to where every dev_j grows (the largest goal's
    ceiling), dev inf beyond that; a wide class's table holds one k only."""
    pairs, others = [], []
    for i, (r, l, h) in enumerate(zip(rows, lo, hi)):
        ends = tie(r, l, h, n_int)
        if ends is None:
            others.append(i)
        else:
            pairs.append(ends)
    root = roots(n_int, pairs)
    of_goal = np.array([root[int(c)] for c in unknown])
    order = np.argsort(of_goal, kind="stable")
    of_goal, g, sc = of_goal[order], goals[order], scale[order]
    first = np.nonzero(np.concatenate([[True], of_goal[1:] != of_goal[:-1]]))[0]  # each class's first member
    member = np.repeat(np.arange(len(first)), np.diff(np.append(first, len(g))))
    least = np.maximum.reduceat(lower[unknown[order]], first)
    g_lo, g_hi = np.minimum.reduceat(g, first), np.maximum.reduceat(g, first)
    start = np.maximum(least, np.floor(g_lo))
    stop = np.maximum(least, np.ceil(g_hi))  # (beyond these k every dev_j grows)
    wide = stop - start > _ENUMERATED
    stop = np.where(wide, start, stop)
    k = start[:, None] + np.arange(int(np.max(stop - start)) + 1)[None, :]
    dev = np.abs(k[member] - g[:, None]) / sc[:, None]
    beyond = k > stop[:, None]
    worst = np.where(beyond, np.inf, np.maximum.reduceat(dev, first, axis=0))
    total = np.where(beyond, np.inf, np.add.reduceat(dev, first, axis=0))
    cls = np.empty(len(g), dtype=np.int64)
    cls[order] = member
    return TiedClasses(not others, cls, k, worst, total, wide, g_lo, g_hi, np.maximum.reduceat(sc, first), others,
                       order, first, member, least)


def _tied_estimate(tied, n_goals) -> float:
    """A lower bound on the optimum without an LP, from :func:`_tied_classes`'
    table: the objective is at least  max over classes of min_k max_j
    dev_j(k)  plus (1/J) Σ over classes of min_k Σ_j dev_j(k)  (the other
    rules only raise it). Over the paper set it is within a few per cent of
    the LP relaxation's value, above it on some faces (it knows k is an
    integer), far below it where the rules that sum several edges dominate.
    A wide class counts with a bound over real k, from its extreme goals
    and its largest scale."""
    worst, total, wide = tied.worst.min(axis=1), tied.total.min(axis=1), tied.wide
    if wide.any():  # lower bounds on these from the real k between the class's extreme goals
        worst = np.where(wide, (tied.g_hi - tied.g_lo) / (2.0 * tied.s_max), worst)
        total = np.where(wide, (tied.g_hi - tied.g_lo) / tied.s_max, total)
    return float(worst.max() + total.sum() / n_goals)


def as_result(counts, unknown, goals, scale, n_int, n_var):
    """A namespace like milp's result for the integer ``counts`` of the
    unknowns ``unknown``: the deviations and their max in the columns after
    the counts, the objective max + mean."""
    x = np.zeros(n_var)
    x[unknown] = counts
    d = np.abs(x[unknown] - goals) / scale
    x[n_int:n_int + len(goals)] = d
    x[-1] = d.max()
    return types.SimpleNamespace(status=0, x=x, fun=float(x[-1] + d.sum() / len(goals)))


def _separable_optimum(tied, unknown, goals, scale, n_int, n_var):
    """The assignment's optimum where every rule ties two unknowns equal (and
    no count is fixed): the classes are then free of each other but for the
    objective, max_C M_C(k_C) + (1/J) Σ_C S_C(k_C) (M, S: a class's worst and
    summed deviation). Its max is some M_C(k); for each such value T every
    class takes, among its k with M_C(k) <= T, the one of least S_C (the
    smallest of equal ones), and the best T gives the optimum, exactly
    (HiGHS's, to its relative gap of 1e-4; which of equal optima may
    differ). A namespace like milp's result, or None where the table is too
    big (a wide class, or more than 200 000 threshold × class × k entries)."""
    cls, k, worst, total = tied.cls, tied.k, tied.worst, tied.total
    if not tied.every or tied.wide.any():
        return None
    thresholds = np.unique(worst[np.isfinite(worst)])
    if thresholds.size * worst.size > 200_000:
        return None
    allowed = worst[None, :, :] <= thresholds[:, None, None]  # (T, C, K)
    summed = np.where(allowed, total[None, :, :], np.inf)
    pick = np.argmin(summed, axis=2)  # (T, C): the first least sum
    best_sum = np.take_along_axis(summed, pick[:, :, None], axis=2)[:, :, 0]
    best_max = np.take_along_axis(np.broadcast_to(worst, summed.shape), pick[:, :, None], axis=2)[:, :, 0]
    value = best_max.max(axis=1) + best_sum.sum(axis=1) / len(goals)  # inf where a class has no k
    t = int(np.argmin(value))
    return as_result(k[cls, pick[t][cls]], unknown, goals, scale, n_int, n_var)
