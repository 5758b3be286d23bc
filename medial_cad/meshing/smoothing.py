"""Smoothing of a quad mesh after the regularising relaxation
(:func:`.relaxation.relax`): a polish of the worst corners, and the repairs
and measures both use.

:func:`polish` raises the worst corners themselves once the relaxation
has run: each node of a quad below a level (the mesh's worst plus a
margin) moves where the worst scaled Jacobian of the corners it shapes is
best — a small pattern search,
vectorised over all nodes of one colour (no two sharing a quad) — and
moves only when that worst corner improves, so the mesh's minimum never
drops and nothing folds. The rounds repeat with the level raised until the
minimum stops rising: the valence-3 corners of O-grids reach 120° (scaled
Jacobian 0.866, the best the worst of three corners round a node can be).

Boundary nodes are not free: they stay exactly where the boundary curves
put them. :func:`smooth` (a guarded Laplacian) and :func:`untangle` (a
per-node repair of folded quads) remain for folds the relaxation leaves.
"""

from __future__ import annotations

import functools

import numpy as np

from . import _kernels
from ..core.fastnum import row_norms
from ._arrays import any_below as _any_below
from ._arrays import column_extremes as _column_extremes
from ._arrays import median
from ._arrays import rows as _rows
from ._arrays import stable_order as _stable_order

__all__ = ["smooth", "polish", "untangle", "corner_jacobians"]


_NEXT, _PREV = np.array([1, 2, 3, 0]), np.array([3, 0, 1, 2])


def corner_jacobians(points: np.ndarray, quads: np.ndarray) -> np.ndarray:
    """(q, 4) scaled Jacobian at each corner of each quad: the sine of the
    corner angle, signed (negative where the quad folds)."""
    kernel = _kernels.corner_jacobians
    if (kernel is not None and points.dtype == np.float64 and quads.dtype == np.int64 and points.ndim == 2
            and quads.ndim == 2 and quads.shape[1] == 4 and points.flags.c_contiguous and quads.flags.c_contiguous):
        return kernel(points, quads)  # the same numbers, compiled (its one signature)
    p = _rows(points, quads)
    nxt = p[:, _NEXT] - p  # np.roll(p, ∓1, axis=1) − p
    prv = p[:, _PREV] - p
    nx, ny, px, py = nxt[..., 0], nxt[..., 1], prv[..., 0], prv[..., 1]
    cross = nx * py - ny * px
    norm = np.sqrt(nx * nx + ny * ny) * np.sqrt(px * px + py * py)  # np.linalg.norm(·, axis=2)'s numbers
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


def _normalised(points, quads):
    """(origin, scale): the points' centre and their quads' median edge, so
    that (points − origin) / scale is of order one whatever the face's units
    (the squares of 1e90 or 1e-90 would overflow or vanish)."""
    origin = 0.5 * (_column_extremes(points, np.minimum.reduce) + _column_extremes(points, np.maximum.reduce))
    edges = row_norms(_rows(points, quads[:, 1]) - _rows(points, quads[:, 0]))  # np.linalg.norm(·, axis=1)
    scale = median(edges) if len(edges) else 1.0
    return origin, (scale if np.isfinite(scale) and scale > 0 else 1.0)


_AROUND = np.array([[3, 2, 1], [0, 3, 2], [1, 0, 3], [2, 1, 0]])  # corner j: (j − 1, j + 2, j + 1) mod 4


def _incidence(n: int, quads: np.ndarray):
    """Per node, padded to the largest valence: the other three nodes of each
    incident quad as (prev, opposite, next) in the quad's CCW order, and a
    mask. Padding slots hold the node itself. Compiled where the kernels
    are bound (the same arrays)."""
    q = np.asarray(quads)
    if _kernels.incidence is not None and _indexable(n, q):
        return _kernels.incidence(n, q, _AROUND)
    nodes = q.ravel()
    order = _stable_order(nodes)
    counts = np.bincount(nodes, minlength=n)
    width = int(counts.max()) if len(counts) else 0
    start = np.zeros(n, dtype=np.int64)  # each node's first slot in the sorted order
    np.cumsum(counts[:-1], out=start[1:])
    rows = nodes[order]
    slot = np.arange(len(nodes)) - start[rows]
    nbr = np.empty((n, width, 3), dtype=np.int64)
    nbr[...] = np.arange(n)[:, None, None]  # the padding, then every real slot over it
    nbr[rows, slot] = np.take(q[:, _AROUND].reshape(-1, 3), order, axis=0)
    mask = np.zeros((n, width), dtype=bool)
    mask[rows, slot] = True
    return nbr, mask


def _indexable(n: int, quads: np.ndarray) -> bool:
    """Whether ``quads`` suits the compiled set-up (:mod:`._numba_setup`):
    (q, 4) C-ordered int64 node ids in [0, n), which it indexes unchecked."""
    return (quads.dtype == np.int64 and quads.ndim == 2 and quads.shape[1] == 4 and quads.flags.c_contiguous
            and (not len(quads) or (int(quads.min()) >= 0 and int(quads.max()) < n)))


def _sine(ax, ay, bx, by):
    """Signed sine of the angle from (ax, ay) to (bx, by) (0 for a zero-length side)."""
    return (ax * by - ay * bx) / np.sqrt((ax * ax + ay * ay) * (bx * bx + by * by) + 1e-300)


def _local_quality(x, prv, opp, nxt, mask):
    """Worst scaled Jacobian over the corners that depend on a node at x of
    its incident quads (the node's own corner and its two neighbours'); x
    (..., k, 2) against the neighbours (k, width, 2), a leading candidate
    axis allowed."""
    x = x[..., None, :]
    px, py = prv[..., 0], prv[..., 1]
    ox, oy = opp[..., 0], opp[..., 1]
    nx, ny = nxt[..., 0], nxt[..., 1]
    xx, xy = x[..., 0], x[..., 1]
    q = np.minimum(np.minimum(_sine(nx - xx, ny - xy, px - xx, py - xy), _sine(ox - nx, oy - ny, xx - nx, xy - ny)),
                   _sine(xx - px, xy - py, ox - px, oy - py))
    return np.where(mask, q, np.inf).min(axis=-1)


def _colouring(nbr, mask, nodes) -> np.ndarray:
    """(n,) greedy colour of each of ``nodes`` (in their order: the smallest
    colour no node sharing a quad with it has yet), -1 elsewhere."""
    colour = np.full(len(nbr), -1, dtype=np.int64)
    _kernels.load(len(nbr))
    compiled = _kernels.greedy_colours is not None
    if compiled:  # the same colouring, compiled
        _kernels.greedy_colours(nbr, mask, np.asarray(nodes, dtype=np.int64), colour)
    for v in ([] if compiled else nodes.tolist()):
        used = colour[nbr[v][mask[v]].ravel()]
        taken = set(used[used >= 0].tolist())
        c = 0
        while c in taken:
            c += 1
        colour[v] = c
    return colour


def _colour_runs(nbr, mask, nodes) -> tuple:
    """``(order, starts)``: the groups of :func:`_colours` end to end and
    where each begins (``np.concatenate(groups)``, ``[0, cumsum(sizes)]``),
    from one stable sort by colour (a greedy colouring uses every colour up
    to its largest, so no group is empty)."""
    colour = _colouring(nbr, mask, nodes)[nodes]
    order = nodes[_stable_order(colour)]
    starts = np.zeros(int(colour.max()) + 2 if len(nodes) else 1, dtype=np.int64)
    np.cumsum(np.bincount(colour), out=starts[1:])
    return order, starts


def _colours(nbr, mask, nodes):
    """Greedy colouring of ``nodes`` so that no two of one colour share a quad."""
    colour = _colouring(nbr, mask, nodes)
    if not len(nodes):
        return []
    return [nodes[colour[nodes] == c] for c in range(int(colour[nodes].max()) + 1)]


@functools.lru_cache(maxsize=None)
def _directions() -> np.ndarray:
    """The polish's candidate moves: none, then the 8 unit directions (the
    same numbers every call, computed once; read, never written)."""
    angles = np.linspace(0.0, 2 * np.pi, 8, endpoint=False)
    return np.vstack([[0.0, 0.0], np.column_stack([np.cos(angles), np.sin(angles)])])


def polish(points: np.ndarray, quads: np.ndarray, movable: np.ndarray, target: float = 0.97,
           margin: float = 0.05, rounds: int = 8, sweeps: int = 12) -> np.ndarray:
    """A copy of ``points`` with the worst quad corners raised: in each round
    the level is the mesh's worst scaled Jacobian plus ``margin`` (at most
    ``target``), and every ``movable`` node of a quad with a corner below it
    maximises the worst scaled Jacobian of the corners it shapes (its own
    and its two neighbours' in each of its quads, capped at the level) by a
    pattern search: 8 directions, the step growing on success and halving
    on failure, all nodes of one colour (no two sharing a quad) at once. A
    node only moves when the worst of the corners it shapes improves, so
    none of them ends below that worst: the mesh's minimum never drops and
    nothing folds. Rounds stop when the minimum gains less than 1e-3."""
    original = np.array(points, float)
    movable = np.asarray(movable, bool)
    if not len(quads) or not movable.any():
        return original
    _kernels.load(len(original))
    origin, scale = _normalised(original, quads)
    points = (original - origin) / scale
    nbr, mask = _incidence(len(points), quads)
    if _kernels.first_steps is not None:  # the same numbers, compiled
        first = _kernels.first_steps(points, nbr, mask)
    else:
        edge = row_norms(_rows(points, nbr[..., 2]) - points[:, None, :], axis=-1)  # np.linalg.norm(·, axis=-1)
        first = 0.25 * np.where(mask, edge, np.inf).min(axis=1)
    dirs = _directions()
    corners = corner_jacobians(points, quads)
    worst = float(corners.min()) if len(corners) else 1.0
    # (for the kernel) the worst corner each node shapes where it stands, kept
    # while neither it nor a node sharing a quad with it moves: the numbers a
    # fresh evaluation gives, so the search is unchanged, only not recomputed
    current = np.zeros(len(points))
    stale = np.ones(len(points), dtype=bool)
    in_a_quad = mask.any(axis=1)  # the same every round
    for _ in range(rounds):
        level = min(target, worst + margin)
        if worst >= target:
            break
        near = np.zeros(len(points), dtype=bool)
        near[np.compress(_any_below(corners, level), quads, axis=0).ravel()] = True  # quads[(corners < level).any(axis=1)]
        active = np.nonzero(near & movable & in_a_quad)[0]
        if not len(active):
            break
        step = first.copy()
        smallest = 1e-3 * first
        if _kernels.polish_sweeps is not None:  # the same search, compiled
            order, starts = _colour_runs(nbr, mask, active)
            _kernels.polish_sweeps(points, nbr, mask, order, starts, step, smallest, float(level), dirs[1:],
                                   int(sweeps), current, stale)
            groups = []
        else:
            groups = _colours(nbr, mask, active)
        for _ in range(sweeps if groups else 0):
            moved = False
            for g in groups:
                g = g[step[g] > smallest[g]]
                if not len(g):
                    continue
                prv, opp, nxt = (points[nbr[g, :, k]] for k in range(3))
                # candidate 0: where the node is; 1-8: a step in each direction
                cand = points[g][None] + step[g][None, :, None] * dirs[:, None, :]  # (9, k, 2)
                qual = _local_quality(cand, prv, opp, nxt, mask[g])
                now = qual[0]
                live = now < level
                if not live.any():
                    continue
                best = np.argmax(qual, axis=0)
                better = live & (qual[best, np.arange(len(g))] > np.minimum(now, level) + 1e-9)
                points[g[better]] = cand[best[better], np.nonzero(better)[0]]
                step[g[better]] *= 1.5
                step[g[live & ~better]] *= 0.5
                moved = True
            if not moved:
                break
        corners = corner_jacobians(points, quads)
        gained, worst = float(corners.min()) - worst, float(corners.min())
        if gained < 1e-3:
            break
    out = original.copy()
    out[movable] = origin + scale * points[movable]
    return out
