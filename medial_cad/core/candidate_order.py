"""Candidates in rank order without evaluating all of them.

A search tries only the first few of its ranked candidates, but some are
costly to make (a straight ray cast against the boundary and the splits).
Those come as *pending*: a lower bound on their rank and a function that
gives the rank (or None) and a function that finishes the candidate (or
gives None: a check that can wait until the candidate would be tried).
:func:`in_order` yields the candidates in the order a stable sort of them
all would give, leaving out the ones finished to None, making a pending one
only when its bound could put it ahead of the best candidate at hand, and
finishing one only when it is the best.
"""

from __future__ import annotations

import heapq

__all__ = ["in_order"]


def in_order(ready, pending):
    """Candidates by (rank, order): ``ready`` holds (rank, order, candidate),
    ``pending`` (bound, order, make) with ``make()`` giving None or (rank,
    finish): ``rank`` no less than ``bound``, ``finish()`` the candidate
    (whose first item is ``rank``) or None to leave it out. ``order``
    (unique) breaks ties among equal ranks, as a stable sort's input order."""
    if not pending:  # a plain sort (orders are unique: no candidates compared)
        yield from [c for _, _, c in sorted(ready, key=lambda x: (x[0], x[1]))]
        return
    heap = [(rank, order, i) for i, (rank, order, _) in enumerate(ready)]
    items = [c for _, _, c in ready]
    unfinished = set()  # indices of items that are still finish functions
    heapq.heapify(heap)
    waiting = sorted(pending, key=lambda p: (p[0], p[1]))
    w = 0
    while True:
        while w < len(waiting) and (not heap or (waiting[w][0], waiting[w][1]) < heap[0][:2]):
            _, order, make = waiting[w]
            w += 1
            made = make()
            if made is not None:
                unfinished.add(len(items))
                items.append(made[1])
                heapq.heappush(heap, (made[0], order, len(items) - 1))
        if not heap:
            return
        i = heapq.heappop(heap)[2]
        if i in unfinished:
            candidate = items[i]()
            if candidate is None:
                continue  # left out: the next best may be a pending one
            items[i] = candidate
        yield items[i]
