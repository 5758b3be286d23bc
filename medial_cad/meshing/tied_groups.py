"""The interval assignment's exact optimum where the tie classes are joined
by a few sum rules, without HiGHS (see :mod:`.intervals`).

Most template rules tie two unknowns equal, and :func:`.tied_classes._tied_classes`
groups the unknowns so tied into classes, each taking one integer k. The
other rules (a side of two edges against a side of one, a half side of
several edges against its spoke) become rows Σ a_C k_C = 0 over the
classes, and the classes those rows join form groups; the rest of the
classes are free but for the objective

    max_C M_C(k_C) + (1/J) Σ_C S_C(k_C)

(M, S: a class's worst and summed relative deviation |k − g_j| / scale_j
over its J_C goals, J in all). Given a bound V on the optimum, every
solution of objective <= V has

* M_C(k_C) <= V − (1/J) Σ_C' min S_C'  for every class, and
* S_C(k_C) <= J (V − max_C' min M_C') − Σ_(C' ≠ C) min S_C',

and both sets of k are intervals (M and S are convex in k). Inside them a
group's solutions are enumerated (whole arrays, one class at a time, each
row solved for its last unknown), and a group becomes one more class with
a table of (M, S) options. Then, as in :func:`.tied_classes._separable_optimum`,
for each value T the max can take every class takes its option of least S
among those with M <= T, and the best T gives the optimum over the box.
Where that optimum is <= V it is the optimum of the whole problem (every
solution of objective <= V is inside the box); where it is above V it is a
new bound V, and the search over the box of that bound is exact. The first
V is a little above :func:`.tied_classes._tied_estimate`'s lower bound.

Gives up (None, and HiGHS solves the problem) where a rule is not an
equality of integer unknowns, a class spans too many integers, a group
leaves more than three unknowns free or the groups more than four
(:data:`_FREE`), an enumeration would hold
more than :data:`_LIMIT` partial solutions, or no box up to the last of
:data:`_TRIES` settles it.
"""

from __future__ import annotations

import numpy as np

from .tied_classes import as_result, roots, tie

__all__ = ["grouped_optimum"]

_LIMIT = 20_000
"""The most partial solutions of a group an enumeration may hold."""

_TABLE = 60_000
"""The most (goal, k) entries of the classes' tables inside a box."""

_FREE = (3, 4)
"""The most unknowns one group may leave free (its classes less its rows),
and all groups together (see :func:`grouped_optimum`)."""

_TRIES = 4
"""The most boxes tried (their bounds 1 %, 4 %, 16 % and 64 % above the
lower bound, or a value found) before HiGHS takes the problem."""


def class_rows(rows, lo, hi, n_int, var_class):
    """The rules that do not tie two unknowns equal, over the classes: a list
    of ({class: integer coefficient}, right-hand side), or None where a rule
    is not an equality over integer unknowns with integer coefficients."""
    out = []
    for r, low, high in zip(rows, lo, hi):
        if tie(r, low, high, n_int) is not None:
            continue  # inside a class
        if low != high or any(c >= n_int for c in r):
            return None
        acc = {}
        for c, v in r.items():
            k = int(var_class[c])
            acc[k] = acc.get(k, 0.0) + v
        acc = {k: v for k, v in acc.items() if v != 0}
        if any(v != round(v) for v in acc.values()) or low != round(low):
            return None
        if not acc:
            if low != 0:
                return None  # 0 = a non-zero count: never
            continue
        out.append(({k: int(round(v)) for k, v in sorted(acc.items())}, int(round(low))))
    return out


def _groups(sums, n_cls):
    """The classes the rows join, as groups: (sorted classes, their rows) each."""
    pairs = []
    for r, _ in sums:
        lead, *rest = r
        pairs += [(c, lead) for c in rest]
    root = roots(n_cls, pairs)
    by_root = {}
    for r, rhs in sums:
        entry = by_root.setdefault(root[next(iter(r))], (set(), []))
        entry[0].update(r)
        entry[1].append((r, rhs))
    return [(sorted(cs), rws) for cs, rws in by_root.values()]


def _enumerate(cs, rws, first, last):
    """Every integer vector over the classes ``cs`` with k_c in [first[c],
    last[c]] that meets the rows ``rws``, as an (n, len(cs)) array in
    lexicographic order; None where a step would hold more than
    :data:`_LIMIT` partial vectors."""
    col = {}
    table = np.zeros((1, 0), dtype=np.int64)
    open_rows = list(range(len(rws)))

    def settle(table):
        """Solve every row with one unknown left for it; drop vectors that break a full row."""
        progress = True
        while progress and len(table):
            progress = False
            for i in list(open_rows):
                r, rhs = rws[i]
                free = [c for c in r if c not in col]
                if len(free) > 1:
                    continue
                open_rows.remove(i)
                progress = True
                acc = np.full(len(table), -rhs, dtype=np.int64)
                for c, a in r.items():
                    if c in col:
                        acc += a * table[:, col[c]]
                if not free:
                    table = table[acc == 0]
                    continue
                c = free[0]
                a = r[c]
                value = -(acc // a)
                ok = (acc % a == 0) & (value >= first[c]) & (value <= last[c])
                table = np.column_stack([table[ok], value[ok]])
                col[c] = table.shape[1] - 1
        return table

    while len(col) < len(cs) and len(table):
        # branch on an unknown of the row closest to being solved, the narrowest first
        best = None
        for i in open_rows:
            free = [c for c in rws[i][0] if c not in col]
            for c in free:
                key = (len(free), last[c] - first[c], c)
                best = key if best is None or key < best else best
        c = best[2] if best is not None else min((c for c in cs if c not in col),
                                                   key=lambda c: (last[c] - first[c], c))
        n = int(last[c] - first[c] + 1)
        if len(table) * n > _LIMIT:
            return None
        values = np.arange(first[c], last[c] + 1, dtype=np.int64)
        table = np.column_stack([np.repeat(table, n, axis=0), np.tile(values, len(table))])
        col[c] = table.shape[1] - 1
        table = settle(table)
    out = np.zeros((len(table), len(cs)), dtype=np.int64)
    if len(table):
        for j, c in enumerate(cs):
            out[:, j] = table[:, col[c]]
        out = out[np.lexsort(out.T[::-1])]
    return out


def _front(m, s):
    """Indices of the options that can be chosen: by M ascending (ties:
    first in order), each with a smaller S than every option before it."""
    order = np.lexsort((np.arange(len(m)), s, m))
    ss = s[order]
    keep = np.concatenate([[True], ss[1:] < np.minimum.accumulate(ss)[:-1]])
    return order[keep]


def grouped_optimum(rows, lo, hi, n_int, unknown, goals, scale, n_var, tied, estimate):
    """The optimum (a namespace like milp's result) or None (see the module
    docstring). ``tied``: :func:`.tied_classes._tied_classes`' result for these
    rows; ``estimate``: its :func:`.tied_classes._tied_estimate`."""
    cls, worst, total, others = tied.cls, tied.worst, tied.total, tied.others
    if tied.wide.any() or len(unknown) != n_int:
        return None
    var_class = np.full(n_int, -1, dtype=np.int64)
    var_class[unknown] = cls
    if (var_class < 0).any():
        return None
    sums = class_rows([rows[i] for i in others], [lo[i] for i in others], [hi[i] for i in others], n_int,
                      var_class)
    if sums is None:
        return None
    n_cls = worst.shape[0]
    groups = _groups(sums, n_cls)
    free = [len(cs) - len(rws) for cs, rws in groups]
    if not groups or max(free) > _FREE[0] or sum(free) > _FREE[1]:
        return None  # HiGHS does better: see _FREE
    member, start, least = tied.member, tied.first, tied.least
    g, s = goals[tied.order], scale[tied.order]
    min_m, min_s = worst.min(axis=1), total.min(axis=1)  # each class's own best (k >= its least)
    n_goals = len(goals)
    floor_max, floor_sum = float(min_m.max()), float(min_s.sum())

    def box(bound):
        """(value, k per class) of the optimum over the box of ``bound``;
        'empty' where nothing is inside, None where it is too big to search."""
        tol = 1e-9 * (1.0 + abs(bound))
        top = bound - floor_sum / n_goals  # every class's M
        budget = n_goals * (bound - floor_max) - (floor_sum - min_s)  # each class's S
        if top < floor_max - tol or (budget < -tol).any():
            return "empty"
        room = np.minimum(top, budget)[member] * s  # |k − g_j| <= room_j for each member
        first = np.maximum(least, np.maximum.reduceat(np.ceil(g - room - 1e-7 * (1.0 + g)), start))
        last = np.minimum.reduceat(np.floor(g + room + 1e-7 * (1.0 + g)), start)
        if (first > last).any():
            return "empty"
        first, last = first.astype(np.int64), last.astype(np.int64)
        width = int(np.max(last - first)) + 1
        if width * n_goals > _TABLE:
            return None
        k = first[:, None] + np.arange(width)[None, :]
        dev = np.abs(k[member] - g[:, None]) / s[:, None]
        m = np.maximum.reduceat(dev, start, axis=0)
        t = np.add.reduceat(dev, start, axis=0)
        allowed = (k <= last[:, None]) & (m <= top + tol) & (t <= budget[:, None] + n_goals * tol)
        if not allowed.any(axis=1).all():
            return "empty"
        # allowed k form an interval in every class (M and S are convex in k)
        lo_k = first + np.argmax(allowed, axis=1)
        hi_k = first + width - 1 - np.argmax(allowed[:, ::-1], axis=1)
        options = []  # (classes, (n, len(classes)) k, M, S) per free class or group
        joined = np.zeros(n_cls, dtype=bool)
        for cs, rws in groups:
            sol = _enumerate(cs, rws, lo_k, hi_k)
            if sol is None:
                return None
            if not len(sol):
                return "empty"
            idx = sol - first[cs][None, :]
            gm = m[cs[0], idx[:, 0]]
            gs = t[cs[0], idx[:, 0]].copy()
            for j, c in enumerate(cs[1:], start=1):
                gm = np.maximum(gm, m[c, idx[:, j]])
                gs += t[c, idx[:, j]]
            keep = _front(gm, gs)
            options.append((cs, sol[keep], gm[keep], gs[keep]))
            joined[cs] = True
        free = np.nonzero(~joined)[0]
        fm = np.where(allowed[free], m[free], np.inf)
        fs = np.where(allowed[free], t[free], np.inf)
        thresholds = np.unique(np.concatenate([fm[np.isfinite(fm)]] + [om for _, _, om, _ in options]))
        thresholds = thresholds[(thresholds >= floor_max - tol) & (thresholds <= bound + tol)]
        if not len(thresholds) or len(thresholds) * fm.size > _TABLE:
            return "empty" if not len(thresholds) else None
        # the free classes as the separable solver takes them: below each
        # threshold the first k of least S; the groups from their fronts
        summed = np.where(fm[None, :, :] <= thresholds[:, None, None], fs[None, :, :], np.inf)
        pick = np.argmin(summed, axis=2)  # (T, free)
        picked_sum = np.take_along_axis(summed, pick[:, :, None], axis=2)[:, :, 0].sum(axis=1)
        picked_max = np.take_along_axis(np.broadcast_to(fm, summed.shape), pick[:, :, None], axis=2)[:, :, 0]
        picked_max = picked_max.max(axis=1) if len(free) else np.full(len(thresholds), -np.inf)
        picks = []
        for _, _, om, os_ in options:  # a front: M rising, S falling
            i = np.searchsorted(om, thresholds, side="right") - 1
            ok = i >= 0
            i = np.maximum(i, 0)
            picked_max = np.maximum(picked_max, np.where(ok, om[i], np.inf))
            picked_sum = picked_sum + np.where(ok, os_[i], np.inf)
            picks.append(i)
        value = picked_max + picked_sum / n_goals
        best = int(np.argmin(value))
        if not np.isfinite(value[best]):
            return "empty"
        k_of = np.zeros(n_cls)
        k_of[free] = first[free] + pick[best]
        for (cs, sol, _, _), i in zip(options, picks):
            k_of[cs] = sol[i[best]]
        return float(value[best]), k_of

    # bounds just above the lower bound first (narrow boxes), rising: a box
    # with nothing inside, or whose optimum is above its bound, shows the
    # optimum is above that bound; a found value is a bound itself
    step = 0.01 * estimate + 1e-3
    bound, ceiling = estimate + step, np.inf
    tries = _TRIES
    while True:
        found = box(min(bound, ceiling))
        if found is None:
            return None
        if not isinstance(found, str):
            value, k_of = found
            if value <= min(bound, ceiling) * (1 + 1e-12):
                break
            ceiling = min(ceiling, value)
        if bound >= ceiling:  # pragma: no cover - the box of a found value holds the optimum
            return None
        step *= 4.0
        bound = estimate + step
        tries -= 1
        if not tries:  # far above the lower bound: HiGHS's branch and bound does better
            return None
    return as_result(k_of[cls], unknown, goals, scale, n_int, n_var)
