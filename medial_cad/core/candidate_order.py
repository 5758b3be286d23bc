"""Candidates in rank order without evaluating all of them.

A search tries only the first few of its ranked candidates, but some are
costly to make (a straight ray cast against the boundary and the splits).
Those come as *pending*: a lower bound on their rank and a function that
makes the candidate (or None). :func:`in_order` yields the candidates in
the order a stable sort of them all would give, making a pending one only
when its bound could put it ahead of the best candidate at hand.
"""

from __future__ import annotations

import heapq

__all__ = ["in_order"]


def in_order(ready, pending):
    """Candidates by (rank, order): ``ready`` holds (rank, order, candidate),
    ``pending`` (bound, order, make) with ``make()`` giving a candidate whose
    rank is its first item and no less than ``bound``, or None. ``order``
    (unique) breaks ties among equal ranks, as a stable sort's input order."""
    heap = [(rank, order, i) for i, (rank, order, _) in enumerate(ready)]
    items = [c for _, _, c in ready]
    heapq.heapify(heap)
    waiting = sorted(pending, key=lambda p: (p[0], p[1]))
    w = 0
    while True:
        while w < len(waiting) and (not heap or (waiting[w][0], waiting[w][1]) < heap[0][:2]):
            _, order, make = waiting[w]
            w += 1
            candidate = make()
            if candidate is not None:
                items.append(candidate)
                heapq.heappush(heap, (candidate[0], order, len(items) - 1))
        if not heap:
            return
        yield items[heapq.heappop(heap)[2]]
