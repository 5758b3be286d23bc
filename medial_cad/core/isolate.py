"""Steps 2 and 4 of the decomposition: cuts that isolate singularities, and
projections that remove logically concave corners.

Both steps choose among candidate cuts by the index theorem applied to each
block: a disc block whose corners take n_i quads must hold singularities
summing to Σ (2 − n_i) − 4 (:func:`block_index`). A candidate is accepted
only if every block it creates satisfies that balance, so the geometry of a
cut (a kink counted as a corner or not) always agrees with the flux balance
that placed the singularities.

Step 2, for a block holding several clusters (singularities closer than the
merge threshold count as one), each cluster paired with its two nearest:
candidates lie on the medial path between the two — pairs of medial radii
at points of that path, and straight rays from a touching point through a
path point (or a junction on it) to a boundary or split they meet within
20° of perpendicular. Ranked as the paper's §4.2 says: logically straight
cuts (θ_m >= 3π/4, or a perpendicular straight ray) by their deviation
from straight, then n_c = 1 type pairs by |θ_m − π/2|, a quarter weight on
imbalance between the clusters and on length beyond the local inscribed
diameter. A cut must separate its two clusters. Passes: nearly straight
pairs alone, then with the rays, then everything with looser distances.

Step 4, for a block with a logically concave corner (n = 3) at a split node:
a straight projection to a side or split it meets within 35° of
perpendicular — along one of the corner's two cross arms (the node stays
regular), or along its bisector when the block holds an unresolved k = −1:
the node then joins three blocks with one quad each, a valence-3 vertex
that realises the nearest such singularity (recorded as resolved).
"""

from __future__ import annotations

import itertools
import math
import weakref

import numpy as np

from .block_pieces import face_area
from .blocks import DecompositionError, Split, blocks_from_splits
from .candidate_order import in_order
from .crossfield import QUARTER
from .cuts import arms as face_arms
from .cuts import crosses_any, straightest_cut
from .step2 import _PERPENDICULAR, _Paths, _perpendicular_hit, _step2_candidates  # noqa: F401 (re-exported)
from .fastnum import row_norms

__all__ = ["block_index", "balanced", "isolate", "convexify", "with_cut"]


def block_index(blk, boundary=None) -> int:
    """Σ (2 − n_i) − 4χ over the block's corners: the Σ k its singularities
    need. A block with holes (whole loops of the face no split touches)
    also counts the face's corners on them (``boundary`` gives those)."""
    index = int(np.sum(2 - blk.corner_quads)) - 4 * (1 - len(blk.holes))
    if blk.holes and boundary is not None and len(boundary.corners):
        loops = {int(boundary.curve_loop[pc.intervals[0][0]]) for hole in blk.holes for pc in hole if pc.intervals}
        on = np.isin(boundary.loop[boundary.corners.sample], list(loops))
        index += int(np.sum(2 - boundary.corners.n_c[on]))
    return index


def balanced(blk, sing, resolved) -> bool:
    inside = [j for j in blk.singularities if j not in resolved]
    return block_index(blk, sing.medial_axis.boundary) == int(np.sum(sing.types[inside]))


def with_cut(splits, split, where=None) -> list:
    """A copy of ``splits`` with ``split`` added; ``where`` = ('split', i, segment)
    for an end on an earlier split (the T point is inserted into it)."""
    out = list(splits)
    if where is not None and where[0] == "split":
        host = out[where[1]]
        pts = np.insert(host.points, where[2] + 1, split.points[-1], axis=0)
        out[where[1]] = Split(pts, host.start, host.end, host.kind)
    out.append(split)
    return out


# block -> (scale, key): the blocks before a trial are the same objects trial
# after trial, and a finely sampled block's centroid is not free
_KEYS: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()


def _new_blocks_balanced(before, after, sing, resolved) -> bool:
    """Whether a trial's new blocks are discs that satisfy the index balance
    (and the blocks still cover the face: a cut can close a sliver cycle
    the graph does not keep)."""
    area = face_area(sing.medial_axis.boundary)
    if abs(sum(blk.area for blk in after) - area) > 1e-9 * abs(area):
        return False
    scale = sing.medial_axis.boundary.diagonal

    def key(blk):  # relative to the face's size: the same at 1e-3 and 1e4 scale
        hit = _KEYS.get(blk)
        if hit is None or hit[0] != scale:
            c = blk.polygon.centroid
            hit = _KEYS[blk] = (scale, (round(blk.area / scale**2, 9), round(c.x / scale, 7), round(c.y / scale, 7)))
        return hit[1]

    old = {key(blk) for blk in before}
    fresh = [blk for blk in after if key(blk) not in old]
    return bool(fresh) and all(balanced(blk, sing, resolved) for blk in fresh)


def _neighbour_pairs(sing, members, k=2):
    """Pairs of clusters (by their first members) to cut between: each
    cluster with its ``k`` nearest others — cuts between far clusters are
    found again once the near ones are separated."""
    lead = [c[0] for c in members]
    pos = sing.positions[lead]
    pairs = set()
    for x in range(len(lead)):
        d = row_norms(pos - pos[x])
        for y in np.argsort(d)[1:k + 1]:
            pairs.add((lead[min(x, y)], lead[max(x, y)]))
    return sorted(pairs)


def _around(b, splits, blk) -> list:
    """Indices of the splits that bound block ``blk`` or end on its boundary,
    with every split one of them ends on. A cut inside ``blk`` makes the same
    new blocks with these alone as with all splits: the blocks a trial cut
    makes are found on this smaller graph, and only a winner is checked on
    the whole one."""
    import shapely

    tol = 1e-9 * b.diagonal
    keep = {pc.split for pc in blk.pieces if not pc.on_boundary}
    keep |= {pc.split for hole in blk.holes for pc in hole if not pc.on_boundary}
    if splits:
        rim = blk.polygon.boundary
        ends = np.array([[sp.points[0], sp.points[-1]] for sp in splits])
        near = shapely.distance(shapely.points(ends.reshape(-1, 2)), rim).reshape(-1, 2) <= 1e3 * tol
        keep |= set(np.nonzero(near.any(axis=1))[0].tolist())
    todo = list(keep)
    while todo:  # an end on another split's inner point needs that split
        sp = splits[todo.pop()]
        for end, xy in ((sp.start, sp.points[0]), (sp.end, sp.points[-1])):
            if end is not None:
                continue
            for i, host in enumerate(splits):
                if i not in keep and row_norms(host.points[1:-1] - xy).min(initial=np.inf) <= tol:
                    keep.add(i)
                    todo.append(i)
    return sorted(keep)


_AROUND: dict = {}


def _around_remembered(b, splits, blk) -> list:
    """:func:`_around`, remembered for the last few (splits, block): each
    pass of step 2 asks again for the same block (kept with the entry, so
    the ids stay theirs)."""
    key = (id(b), id(blk), tuple(id(sp) for sp in splits))
    hit = _AROUND.get(key)
    if hit is None or hit[0]() is not b:  # the boundary weakly: its memos go with it
        if len(_AROUND) >= 8:
            _AROUND.pop(next(iter(_AROUND)))
        hit = _AROUND[key] = (weakref.ref(b), blk, tuple(splits), _around(b, splits, blk))
    return list(hit[3])


def _separates(after, pair) -> bool:
    holder = {j: bi for bi, blk in enumerate(after) for j in blk.singularities}
    return pair[0] in holder and holder.get(pair[0]) != holder.get(pair[1])


def _first_balanced(b, cross, sing, splits, blocks, candidates, node_quads, resolved, target=None):
    """Apply the first candidate that separates its two clusters into
    balanced blocks; the new blocks, or None. With the ``target`` block the
    candidates cut, each after the first is tried on the splits around it
    first: a cheaper graph that rejects most of the losers. The first
    candidate, usually the winner (17 of the paper set's 18 step 2 cuts,
    201 of 280 on 200 generated faces), goes to the whole graph at once,
    which a winner needs anyway: the smaller one would cost two more block
    builds."""
    local = None
    tried = 0
    for _, sp, where, pair in candidates:
        if isinstance(sp, tuple):
            sp = straightest_cut(b, cross, *sp, "singularity")
            if crosses_any(splits, sp.points):
                continue  # refined along the edge into an earlier split
        trial = with_cut(splits, sp, where)
        tried += 1
        if tried == 2 and target is not None:
            keep = _around_remembered(b, splits, target)
            try:
                local = (keep, blocks_from_splits(b, [splits[i] for i in keep], sing, node_quads))
            except DecompositionError:
                local = None
        if local is not None:
            keep, before = local
            try:
                near = blocks_from_splits(b, [trial[i] for i in keep] + [trial[-1]], sing, node_quads)
            except DecompositionError:
                continue
            if not _separates(near, pair) or not _new_blocks_balanced(before, near, sing, resolved):
                continue
        try:
            after = blocks_from_splits(b, trial, sing, node_quads)
        except DecompositionError:  # a candidate that does not make a planar subdivision
            continue
        if not _separates(after, pair):
            continue  # the cut must separate the two clusters it was made for
        if _new_blocks_balanced(blocks, after, sing, resolved):
            splits[:] = trial
            return after
    return None


def isolate(sing, splits, clusters, node_quads, resolved, cross, tries=40) -> list:
    """Step 2: cut blocks holding several clusters (see the module docstring)."""
    axis = sing.medial_axis
    b = axis.boundary
    paths = _Paths(axis)
    blocks = blocks_from_splits(b, splits, sing, node_quads)
    stuck = set()
    memo = {}  # work shared by the candidate searches while the splits stay the same
    lasting = {}  # and while the axis and the singularities do: all along
    for _ in range(2 * len(clusters)):
        target = None
        for bi, blk in enumerate(blocks):
            members = [c for c in clusters if set(c) & set(blk.singularities.tolist())
                       and not set(c) <= resolved]
            key = tuple(sorted(blk.singularities.tolist()))
            if len(members) > 1 and key not in stuck:
                target = (bi, blk, members, key)
                break
        if target is None:
            break
        _, blk, members, key = target
        # passes: nearly straight pairs of medial radii alone (cheap, and best
        # when they balance), then every candidate, then every candidate loosely
        pairs_only = []
        neighbours = _neighbour_pairs(sing, members)  # the same for every pass
        for loose, with_rays in ((False, False), (False, True), (True, True)):
            # ordered as one stable sort of the pairs' candidates in turn would
            ready = [(c[0], (0, n), c) for n, c in enumerate(pairs_only)] if with_rays and not loose else []
            pending = []
            for k, pair in enumerate(neighbours, start=1):
                intervals, inner = paths.between(sing, *pair)
                found, later = _step2_candidates(b, cross, axis, sing, splits, blk, pair, intervals, inner, loose,
                                                 with_rays, with_pairs=loose or not with_rays, memo=memo,
                                                 lasting=lasting)
                ready += [(rank, (k, n), c) for rank, n, c in found]
                pending += [(bound, (k, n), make) for bound, n, make in later]
            candidates = in_order(ready, pending)
            if not with_rays:  # the second pass adds the rays to these
                pairs_only = list(candidates)
                candidates = [c for c in pairs_only if c[0][0] == 0 and c[0][1] <= 0.05]
            candidates = itertools.islice(candidates, tries)
            after = _first_balanced(b, cross, sing, splits, blocks, candidates, node_quads, resolved, blk)
            if after is not None:
                blocks = after
                memo.clear()  # new splits and blocks
                break
        else:
            stuck.add(key)
    return splits


# -- step 4 -----------------------------------------------------------------

def _concave_nodes(blk, b):
    """(index, point, arm directions, start) of the block's concave corners
    (n = 3): split nodes (start None) and corners of the face that step 1
    left uncut (start: the corner's (curve, param); their two cross arms
    only — a boundary node cannot be a valence-3 node)."""
    pts = np.concatenate([pc.points[:1] for pc in blk.pieces])
    out = []
    for ci in np.nonzero(blk.corner_quads == 3)[0]:
        q = blk.corner_points[ci]
        if len(b.corners):
            gap = row_norms(b.corners.position - q)
            kf = int(np.argmin(gap))
            if gap[kf] <= 1e-9 * b.diagonal:
                if b.corners.n_c[kf] == 3:  # nothing ends at it: the face's own corner, uncut
                    s = b.corners.sample[kf]
                    out.append((ci, q, [(d, False) for d in face_arms(b, kf)], (int(b.curve[s]), float(b.param[s]))))
                continue
        k = int(np.argmin(row_norms(pts - q)))
        prev_pc, next_pc = blk.pieces[k - 1], blk.pieces[k]
        t_in = prev_pc.points[-1] - prev_pc.points[-2]
        t_out = next_pc.points[1] - next_pc.points[0]
        a_in = math.atan2(-t_in[1], -t_in[0])
        a_out = math.atan2(t_out[1], t_out[0])
        sweep = (a_in - a_out) % (2 * math.pi)  # the block lies counter-clockwise from t_out to −t_in
        bisector = a_out + sweep / 2
        arms = [(np.array([math.cos(bisector + s), math.sin(bisector + s)]), s == 0)
                for s in (0.0, -QUARTER / 2, QUARTER / 2)]
        out.append((ci, q, arms, None))
    return out


def convexify(sing, splits, node_quads, resolved, tries=8) -> list:
    """Step 4: project from concave split nodes (see the module docstring)."""
    b = sing.medial_axis.boundary
    blocks = blocks_from_splits(b, splits, sing, node_quads)
    done = set()
    for _ in range(4 * len(blocks) + 4):
        work = None
        for blk in blocks:
            for _, q, arms, start in _concave_nodes(blk, b):
                if (round(q[0] / b.diagonal, 9), round(q[1] / b.diagonal, 9)) not in done:
                    work = (blk, q, arms, start)
                    break
            if work:
                break
        if work is None:
            break
        blk, q, arms, start = work
        done.add((round(q[0] / b.diagonal, 9), round(q[1] / b.diagonal, 9)))
        import shapely

        minus = [j for j in range(len(sing)) if j not in resolved and sing.types[j] == -1]
        inside = []
        if minus:
            near = blk.polygon.buffer(1e-6 * b.diagonal)  # a −1 on the projection line counts
            inside = [j for j in minus if near.contains(shapely.Point(*sing.positions[j]))]
        absorbed = min(inside, key=lambda j: np.linalg.norm(sing.positions[j] - q)) if inside else None
        options = []
        for d, bisects in arms:
            if bisects and absorbed is None:
                continue
            # up to 35° off perpendicular the hit still makes two one-quad corners
            hit = _perpendicular_hit(b, q, d, splits, limit=math.radians(35))
            if hit is not None:
                point, end, where, dev = hit
                options.append((dev, Split(np.array([q, point]), start, end, "convex"), where, bisects))
        for _, sp, where, bisects in sorted(options, key=lambda o: o[0])[:tries]:
            trial = with_cut(splits, sp, where)
            now = resolved | ({absorbed} if bisects else set())
            # along the bisector the node becomes valence 3: every block takes one quad there
            quads = {**node_quads, (q[0], q[1]): 1} if bisects else node_quads
            try:
                after = blocks_from_splits(b, trial, sing, quads)
            except DecompositionError:
                continue
            if _new_blocks_balanced(blocks, after, sing, now):
                splits[:] = trial
                blocks = after
                if bisects:
                    node_quads[(q[0], q[1])] = 1
                    resolved.add(absorbed)
                break
    return splits
