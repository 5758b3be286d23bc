"""Smoothing of a quad mesh: a regularising relaxation, then a polish of
the worst corners.

:func:`relax` (the main smoothing) starts from a few plain Laplacian
sweeps and minimises, with L-BFGS over the free nodes, the sum over quad
corners of κ² (κ = (|a|² + |b|²) / (2 a×b), the corner's condition number:
1 for a square corner, large for a skewed or stretched one) plus a penalty
on every scaled Jacobian below 0.9. The κ term keeps cells regular and
unstretched where a Laplacian would leave skewed strips (a boundary whose
nodes crowd round a curve against a straight side's even ones); a×b is
regularised so a folded corner costs a finite, steep amount.

:func:`polish` then raises the worst corners themselves: each node of a
quad below a level (the mesh's worst plus a margin) moves where the worst
scaled Jacobian of the corners it shapes is best — a small pattern search,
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

__all__ = ["smooth", "relax", "polish", "untangle", "corner_jacobians"]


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
    mask. Padding slots hold the node itself."""
    q = np.asarray(quads)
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


class _Energy:
    """Σ over the quad corners that a free node shapes of κ^2 + weight ·
    max(0, target − sine)²: κ = (|a|² + |b|²) / (2 a×b) is the corner's
    condition number (1 for a square corner; it keeps cells regular and
    unstretched) with a×b regularised as (c + sqrt(c² + 4δ²)) / 2 so a folded
    corner has a finite, steep cost; sine = a×b / (|a| |b|) is its scaled
    Jacobian, pushed above ``target``."""

    def __init__(self, points, quads, free, target, weight):
        q = np.asarray(quads)
        v, nx, pv = q.ravel(), q[:, _NEXT].ravel(), q[:, _PREV].ravel()  # np.roll(q, ∓1, axis=1)
        keep = free[v] | free[nx] | free[pv]
        self.v, self.nx, self.pv = v[keep], nx[keep], pv[keep]
        self.base = np.array(points, float)
        self.free = np.nonzero(free)[0]
        slot = np.full(len(points), len(self.free), dtype=np.int64)  # fixed nodes: a dropped slot
        slot[self.free] = np.arange(len(self.free))
        self.idx = np.concatenate([slot[self.nx], slot[self.pv], slot[self.v]])
        self.n = len(self.free) + 1
        p = self.base
        a = _rows(p, self.nx) - _rows(p, self.v)
        b = _rows(p, self.pv) - _rows(p, self.v)
        area = np.abs(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0])
        self.delta2 = 4.0 * (1e-3 * median(area) if len(area) else 0.0) ** 2
        self.target, self.weight = float(target), float(weight)

    def points(self, flat):
        p = self.base.copy()
        p[self.free] = flat.reshape(-1, 2)
        return p

    def __call__(self, flat):
        p = self.points(flat)
        _kernels.load(len(p))
        if _kernels.corner_energy is not None:  # the same numbers, compiled
            if not hasattr(self, "_slots"):
                k = len(self.v)
                self._slots = (self.idx[2 * k:], self.idx[:k], self.idx[k:2 * k])
                self._kappa, self._short = np.empty(k), np.empty(k)
            kappa, short = self._kappa, self._short
            grad = _kernels.corner_energy(p, self.v, self.nx, self.pv, *self._slots, self.n, self.delta2,
                                          self.target, self.weight, kappa, short)
            return float(np.dot(kappa, kappa) + self.weight * np.dot(short, short)), grad
        return self.numpy_energy(p)

    def numpy_energy(self, p):
        """(value, gradient) at the points ``p`` (n, 2), in numpy."""
        pv, pn, pp = _rows(p, self.v), _rows(p, self.nx), _rows(p, self.pv)
        ax, ay = pn[:, 0] - pv[:, 0], pn[:, 1] - pv[:, 1]
        bx, by = pp[:, 0] - pv[:, 0], pp[:, 1] - pv[:, 1]
        c = ax * by - ay * bx
        root = np.sqrt(c * c + self.delta2)
        creg = 0.5 * (c + root)
        dcreg = 0.5 * (1.0 + c / root)
        aa, bb = ax * ax + ay * ay, bx * bx + by * by
        kappa = (aa + bb) / (2.0 * creg)
        lab = np.sqrt(aa * bb)
        lab = np.where(lab > 0, lab, 1e-300)
        sine = c / lab
        short = np.maximum(self.target - sine, 0.0)
        energy = float(np.dot(kappa, kappa) + self.weight * np.dot(short, short))
        # d(κ²) = 2κ dκ, dκ/da = a / creg − κ dcreg / creg · dc/da, dc/da = (b_y, −b_x), dc/db = (−a_y, a_x);
        # d(short²) = −2 short dsine, dsine/da = dc/da / lab − sine a / |a|²
        w = 2.0 * kappa / creg
        gs = -2.0 * self.weight * short
        fc = -w * kappa * dcreg + gs / lab
        fa = w - gs * sine / np.where(aa > 0, aa, 1e-300)
        fb = w - gs * sine / np.where(bb > 0, bb, 1e-300)
        gax, gay = fa * ax + fc * by, fa * ay - fc * bx
        gbx, gby = fb * bx - fc * ay, fb * by + fc * ax
        gx = np.bincount(self.idx, np.concatenate([gax, gbx, -(gax + gbx)]), self.n)[:-1]
        gy = np.bincount(self.idx, np.concatenate([gay, gby, -(gay + gby)]), self.n)[:-1]
        return energy, np.column_stack([gx, gy]).ravel()


    def minimise(self, x, iterations, first_step, memory=8, tol=1e-7):
        """:func:`_lbfgs` on this energy from ``x`` (compiled whole when the
        kernel is there: the same steps and numbers)."""
        _kernels.load(len(self.base))
        if _kernels.lbfgs_energy is None or len(x) > _kernels.LBFGS_MAX:
            return _lbfgs(self, x, iterations, first_step, memory, tol)
        k = len(self.v)
        slots = (self.idx[2 * k:], self.idx[:k], self.idx[k:2 * k])
        return _kernels.lbfgs_energy(np.asarray(x, float), self.base, self.free, self.v, self.nx, self.pv, slots,
                                     self.n, self.delta2, self.target, self.weight, int(iterations),
                                     float(first_step), int(memory), float(tol))


def energy_kernel_agrees(kernel) -> bool:
    """Whether the compiled energy ``kernel`` (``_numba_kernels._corner_energy``)
    gives numpy's value and gradient bit for bit here, on random corners of
    every shape (folded, degenerate, of wildly different sizes). Its corner
    loop is vectorised: IEEE operations lane by lane, which no machine
    should round otherwise, but probed once rather than assumed."""
    rng = np.random.default_rng(2024)
    for n, q in ((9, 6), (64, 90), (300, 517)):
        points = rng.normal(size=(n, 2)) * 10 ** rng.uniform(-3, 3, (n, 1))
        quads = rng.integers(0, n, (q, 4))
        free = rng.random(n) < 0.7
        energy = _Energy(points, quads, free, 0.9, 100.0)
        k = len(energy.v)
        kappa, short = np.empty(k), np.empty(k)
        try:
            grad = kernel(energy.base, energy.v, energy.nx, energy.pv, energy.idx[2 * k:], energy.idx[:k],
                          energy.idx[k:2 * k], energy.n, energy.delta2, energy.target, energy.weight, kappa, short)
        except ZeroDivisionError:  # pragma: no cover - δ > 0 here
            return False
        value = float(np.dot(kappa, kappa) + energy.weight * np.dot(short, short))
        with np.errstate(all="ignore"):
            want_value, want_grad = energy.numpy_energy(energy.base)
        if np.float64(value).tobytes() != np.float64(want_value).tobytes() or grad.tobytes() != want_grad.tobytes():
            return False
    return True


def _lbfgs(fun, x, iterations, first_step, memory=8, tol=1e-7):
    """Minimise ``fun`` (returning value and gradient) from ``x``: L-BFGS
    with a backtracking (Armijo) line search, the first step moving the
    coordinate with the largest gradient by ``first_step``; stops after
    ``iterations`` or when a step gains less than ``tol`` relative."""
    f, g = fun(x)
    if float(np.abs(g).max(initial=0.0)) * first_step <= 1e-12 * abs(f):
        return x  # already at a minimum (a perfect grid): rounding noise is no direction
    s_hist, y_hist, ys_hist = [], [], []  # ys: each pair's y·s, kept (the same number each time)
    scaling = 1.0  # the newest pair's s·y / y·y
    for _ in range(iterations):
        d = -g  # a fresh array, updated in place below (the same values as new arrays)
        alphas = []
        for s, y, ys in zip(reversed(s_hist), reversed(y_hist), reversed(ys_hist)):
            a = np.dot(s, d) / ys
            alphas.append(a)
            d -= a * y
        if s_hist:
            d *= scaling
        for (s, y, ys), a in zip(zip(s_hist, y_hist, ys_hist), reversed(alphas)):
            d += s * (a - np.dot(y, d) / ys)
        slope = np.dot(g, d)
        if slope >= 0:  # not a descent direction: restart from the gradient
            s_hist, y_hist, ys_hist, d = [], [], [], -g
            slope = -np.dot(g, g)
            if slope == 0:
                break
        t = 1.0 if s_hist else first_step / max(float(np.abs(g).max()), 1e-300)
        while True:
            xn = x + t * d
            fn, gn = fun(xn)
            if fn <= f + 1e-4 * t * slope or t < 1e-12:
                break
            t *= 0.3
        if fn > f:
            break
        s, y = xn - x, gn - g
        sy, yy = np.dot(s, y), np.dot(y, y)
        if sy > 1e-12 * yy:
            s_hist.append(s)
            y_hist.append(y)
            ys_hist.append(np.dot(y, s))
            scaling = sy / yy
            if len(s_hist) > memory:
                for h in (s_hist, y_hist, ys_hist):
                    h.pop(0)
        done = f - fn <= tol * abs(f)
        x, f, g = xn, fn, gn
        if done:
            break
    return x


def _free_rows(n: int, quads: np.ndarray, rows: np.ndarray) -> tuple:
    """``(indptr, indices, degree)`` of the rows ``rows`` (ascending) of
    :func:`_adjacency`: what ``adj[rows].indptr``, ``adj[rows].indices`` and
    the rows' ``max(adj.sum(axis=1), 1)`` are, without building the sparse
    matrix. ``tocsr`` leaves the COO matrix canonical (each row's neighbours
    once, ascending), which is the order of the sorted unique keys
    ``row · n + column``; the sums of ones are neighbour counts."""
    q = np.asarray(quads, dtype=np.int64)
    a, b = q.ravel(), np.roll(q, -1, axis=1).ravel()
    keys = np.sort(np.concatenate([a * n + b, b * n + a]))
    first = np.ones(len(keys), dtype=bool)  # np.unique's values: each key's first copy in sorted order
    np.not_equal(keys[1:], keys[:-1], out=first[1:])
    row, col = np.divmod(keys[first], n)
    counts = np.bincount(row, minlength=n)
    keep = np.zeros(n, dtype=bool)
    keep[rows] = True
    indptr = np.zeros(len(rows) + 1, dtype=np.int64)
    np.cumsum(counts[rows], out=indptr[1:])
    return indptr, col[keep[row]], np.maximum(counts[rows], 1).astype(float)


def _laplace(points, quads, free, sweeps, rate=0.5):
    """Plain (unguarded) Jacobi Laplacian sweeps of the ``free`` nodes."""
    rows = np.nonzero(free)[0]
    out = points.copy()
    _kernels.load(len(points))
    if _kernels.laplace_sweeps is not None:  # the same sums in the same order, compiled
        indptr, indices, degree = _free_rows(len(points), quads, rows)
        _kernels.laplace_sweeps(out, rows, indptr, indices, degree, int(sweeps), float(rate))
        return out
    adj = _adjacency(len(points), quads)
    degree = np.maximum(np.asarray(adj.sum(axis=1)).ravel(), 1)[:, None]
    adj, degree = adj[rows], degree[rows]  # the free rows only (the same sums, in the same order)
    for _ in range(sweeps):
        out[rows] += rate * ((adj @ out) / degree - out[rows])
    return out


def relax(points: np.ndarray, quads: np.ndarray, movable: np.ndarray, target: float = 0.9,
          weight: float = 100.0, iterations: int = 40, warm: int = 60) -> np.ndarray:
    """The ``movable`` nodes moved to minimise :class:`_Energy` (L-BFGS):
    regular, unstretched cells, every corner pushed above ``target``; the
    start is ``warm`` plain Laplacian sweeps of ``points`` (or ``points``
    when those fold a quad). Returns that start when the result would fold
    a quad the points did not."""
    points = np.array(points, float)
    free = np.asarray(movable, bool)
    if not free.any() or not len(quads):
        return points
    start = _laplace(points, quads, free, warm) if warm > 0 else points
    if corner_jacobians(start, quads).min() <= 0 < corner_jacobians(points, quads).min():
        start = points
    origin, scale = _normalised(start, quads)
    unit = (start - origin) / scale
    energy = _Energy(unit, quads, free, target, weight)
    moved = energy.minimise(unit[free].ravel(), iterations, 0.1).reshape(-1, 2)
    out = start.copy()
    out[free] = origin + scale * moved
    if corner_jacobians(out, quads).min() <= 0 < corner_jacobians(points, quads).min():
        return start  # the Laplacian start (it folds nothing the points did not)
    return out
