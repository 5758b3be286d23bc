"""Guarded Laplacian smoothing of a quad mesh.

Each sweep moves every free node half-way towards the mean of its edge
neighbours (Jacobi), then rejects the moves that would hurt: a moved node is
put back when one of its quads would end with a smaller scaled Jacobian
than ``min(before, floor)``; rejections repeat until no quad is hurt. So a
sweep never inverts a quad (an inverted one can only get better) and never
pushes a quad below ``floor`` that was above it. Boundary nodes are not
free: they stay exactly where the boundary curves put them.

:func:`untangle` then repairs what smoothing cannot: each node of a folded
quad that may move is put where the worst corner of its quads is best (a
small direct search over its neighbourhood), a few rounds, never making a
quad worse than its worst neighbour was.
"""

from __future__ import annotations

import numpy as np

__all__ = ["smooth", "untangle", "corner_jacobians"]


def corner_jacobians(points: np.ndarray, quads: np.ndarray) -> np.ndarray:
    """(q, 4) scaled Jacobian at each corner of each quad: the sine of the
    corner angle, signed (negative where the quad folds)."""
    p = points[quads]
    nxt = np.roll(p, -1, axis=1) - p
    prv = np.roll(p, 1, axis=1) - p
    cross = nxt[..., 0] * prv[..., 1] - nxt[..., 1] * prv[..., 0]
    norm = np.linalg.norm(nxt, axis=2) * np.linalg.norm(prv, axis=2)
    return np.where(norm > 0, cross / np.where(norm > 0, norm, 1.0), -1.0)


def _adjacency(n: int, quads: np.ndarray):
    from scipy.sparse import coo_matrix

    a = quads.ravel()
    b = np.roll(quads, -1, axis=1).ravel()
    m = coo_matrix((np.ones(2 * len(a)), (np.concatenate([a, b]), np.concatenate([b, a]))), shape=(n, n)).tocsr()
    m.data[:] = 1.0  # each undirected edge once per direction
    return m


def smooth(points: np.ndarray, quads: np.ndarray, fixed: np.ndarray, sweeps: int = 30,
           relax: float = 0.5, floor: float = 0.2) -> np.ndarray:
    """Smoothed copy of ``points`` (n, 2); ``fixed`` (n,) bool marks nodes
    that must not move."""
    points = np.array(points, float)
    if sweeps <= 0 or not len(quads):
        return points
    adj = _adjacency(len(points), quads)
    degree = np.asarray(adj.sum(axis=1)).ravel()
    free = ~np.asarray(fixed, bool) & (degree > 0)
    quality = corner_jacobians(points, quads).min(axis=1)
    for _ in range(sweeps):
        mean = (adj @ points) / np.maximum(degree, 1)[:, None]
        proposal = points.copy()
        proposal[free] += relax * (mean[free] - points[free])
        moved = free.copy()
        while True:
            new_quality = corner_jacobians(proposal, quads).min(axis=1)
            hurt = new_quality < np.minimum(quality, floor) - 1e-12
            if not hurt.any():
                break
            back = np.zeros(len(points), dtype=bool)
            back[quads[hurt].ravel()] = True
            back &= moved
            if not back.any():  # pragma: no cover - a hurt quad always has a moved node
                break
            proposal[back] = points[back]
            moved &= ~back
        step = np.max(np.linalg.norm(proposal - points, axis=1)) if len(points) else 0.0
        points, quality = proposal, new_quality
        if step <= 1e-12 * (np.ptp(points, axis=0).max() or 1.0):
            break
    return points


def _node_quality(points, quads, incident, node, xy):
    trial = points.copy()
    trial[node] = xy
    return float(corner_jacobians(trial, quads[incident]).min())


def untangle(points: np.ndarray, quads: np.ndarray, movable: np.ndarray, rounds: int = 8,
             target: float = 0.2) -> np.ndarray:
    """A copy of ``points`` with folded quads repaired where moving the
    ``movable`` (n,) bool nodes of those quads can do it: each such node goes
    to the best point of a shrinking pattern search round its start,
    judged by the worst corner Jacobian of the quads round it. Quads that
    end unfolded but below ``target`` get the same treatment."""
    points = np.array(points, float)
    movable = np.asarray(movable, bool)
    by_node = [[] for _ in range(len(points))]
    for qi, quad in enumerate(quads):
        for v in quad:
            by_node[v].append(qi)
    directions = np.array([[np.cos(a), np.sin(a)] for a in np.linspace(0, 2 * np.pi, 16, endpoint=False)])
    for _ in range(rounds):
        worst = corner_jacobians(points, quads).min(axis=1)
        folded = np.nonzero(worst < target)[0]
        if not len(folded):
            break
        for v in np.unique(quads[folded].ravel()):
            if not movable[v]:
                continue
            incident = np.array(by_node[v])
            edges = points[quads[incident]] - points[v]
            step = 0.5 * float(np.median(np.linalg.norm(edges.reshape(-1, 2), axis=1)))
            best_xy, best = points[v].copy(), _node_quality(points, quads, incident, v, points[v])
            for _ in range(12):
                improved = False
                for d in directions:
                    xy = best_xy + step * d
                    q = _node_quality(points, quads, incident, v, xy)
                    if q > best + 1e-12:
                        best_xy, best, improved = xy, q, True
                if not improved:
                    step *= 0.5
            points[v] = best_xy
    return points
