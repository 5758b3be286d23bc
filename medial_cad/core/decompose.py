"""Stage 4: splits chosen from the medial axis and the singularities, cut
into blocks by :mod:`.blocks` — the paper's Algorithm 2 (§4).

Every step keeps one invariant: each block (a disc whose corners take n_i
quads) holds singularities summing to Σ (2 − n_i) − 4, the index theorem
on the block (:func:`.isolate.block_index`). Among a step's candidates, best
ranked first, the first that keeps every new block balanced is taken.

1. *Splits from concavities.* Every corner with n_c >= 3 gets one split
   along one of its cross arms (n_c = 3: either arm; n_c = 4: the central
   arm). Candidates: a pair of medial radii from the vertex whose kink is
   logically straight (θ_m >= 3π/4, an n_c = 2 type split, Fig. 12); a
   straight projection along the arm onto the boundary (away from its
   corners) or an earlier split within 20° of perpendicular (35° as a last
   resort); a pair of medial radii with an n_c = 1 type kink. A split ending
   on another concave vertex (two facing vertices sharing an inscribed
   circle, Fig. 3) is never used.
3. *Discs* (made before step 2, whose balance needs disc blocks). A closed
   medial edge (an annulus) is cut by medial-radius pairs at four positions
   evenly spaced along it; then, while a block still has a hole, the hole
   is joined to another loop by the most nearly straight pair of medial
   radii between them.
2. *Isolating singularities* (:mod:`.isolate`): singularities closer than
   ``Options.singularity_merge`` × r_m form one cluster; a block holding
   several clusters is cut on the medial path between two of them.
   A disc's centre (k = −4) becomes an O-grid, a semicircular end
   (k = −2) half of one and a fillet (k = −1) a quarter (:mod:`.ogrid`).
4. *Logically concave corners* (:mod:`.isolate`): a projection from each
   concave split node to a perpendicular side; along the bisector it makes
   a valence-3 node that realises a k = −1.

Blocks are then checked for the templates (a disc, logically convex,
3 <= m <= 6 sides, m = 4 + Σk of the singularities inside, one cluster per
block) and where they meet (boundary nodes take the quads n_c their angle
asks for; irregular split nodes sum to the singularities they resolve);
what fails is reported in ``Decomposition.problems`` (and raised in strict
mode).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .block_pieces import face_area
from .blocks import DecompositionError, Split, _node_key, blocks_from_splits
from .crossfield import CrossAngles
from .graphs import components
from .isolate import _new_blocks_balanced, _perpendicular_hit, convexify, isolate, with_cut
from .ogrid import half_o_grids, o_grids
from .cuts import arms, clear_of, crosses_any, cut_at, foot_directions, medial_pair, split_lines
from .singularities import Singularities
from .fastnum import row_norms

__all__ = ["Decomposition", "decompose"]


@dataclasses.dataclass(frozen=True, eq=False)
class Decomposition:
    """Blocks of a face.

    Attributes
    ----------
    blocks : tuple of Block — in a deterministic order
    splits : tuple of Split
    problems : tuple of str — one line per block a template cannot mesh yet
    singularities : Singularities
    resolved : tuple of int — singularities realised by the splits' nodes
        rather than by a template's centre (a disc's k = −4 becomes the
        O-grid's four valence-3 nodes)
    cancelled : tuple of int — members of clusters whose types sum to zero
        (a ± pair closer than ``Options.singularity_merge`` × r_m) that step
        2 could not cut off from another cluster in their block: no template
        realises them, the block is meshed as if they were not there
    """

    blocks: tuple
    splits: tuple
    problems: tuple
    singularities: Singularities
    resolved: tuple = ()
    cancelled: tuple = ()

    @property
    def valid(self) -> bool:
        return not self.problems


def _concave_splits(sing, splits):
    b = sing.medial_axis.boundary
    for k in np.nonzero(b.corners.n_c >= 3)[0]:
        v = b.corners.position[k]
        s = b.corners.sample[k]
        options = []
        for rank, d in enumerate(arms(b, k)):
            pair = medial_pair(sing, k, d)
            if pair is not None and not pair[3] and not crosses_any(splits, pair[0]):
                kind = 0 if pair[2] >= 3 * math.pi / 4 else 2
                options.append((kind, rank, Split(pair[0], (int(b.curve[s]), float(b.param[s])), pair[1], "concave")))
            # a straight projection along the arm, ending on a boundary curve away
            # from its corners (a projection onto the facing concave vertex is the
            # split Fig. 3 argues against) or on an earlier split; within 20° of
            # perpendicular preferred, up to 35° (still two one-quad corners) after
            hit = _perpendicular_hit(b, v, d, splits, limit=math.radians(35))
            if hit is not None:
                p, end, where, dev = hit
                kind = 1 if dev <= math.radians(20) + 1e-9 else 3
                options.append((kind, rank, (Split(np.array([v, p]), (int(b.curve[s]), float(b.param[s])), end,
                                                   "concave"), where)))
        if not options:
            # every arm meets its target too obliquely (an earlier split, as
            # often as not): a straight cut square to a nearby split or edge,
            # leaving the corner within 40° of an arm — only if its blocks
            # balance (else the corner waits for step 4, which can end it in
            # a valence-3 node)
            for _, d in foot_directions(b, k, splits, math.radians(40))[:6]:
                hit = _perpendicular_hit(b, v, d, splits, limit=math.radians(10))
                if hit is None:
                    continue
                p, end, where, _ = hit
                cut = Split(np.array([v, p]), (int(b.curve[s]), float(b.param[s])), end, "concave")
                trial = with_cut(splits, cut, where)
                if _keeps_balance(sing, splits, trial, cut, where):
                    splits[:] = trial
                    break
            continue
        # n_c = 4 takes the central arm (Fig. 12 right) whatever its kind
        options.sort(key=lambda o: (o[1], o[0]) if b.corners.n_c[k] == 4 else (o[0], o[1]))
        # the best-ranked option whose blocks balance the index theorem, else the best
        made = []
        for _, _, choice in options:
            split, where = choice if isinstance(choice, tuple) else (choice, None)
            made.append(with_cut(splits, split, where))
            if _keeps_balance(sing, splits, made[-1], split, where):
                break
        else:
            made = made[:1]
        splits[:] = made[-1]


def _keeps_balance(sing, before, after, cut=None, where=None) -> bool:
    """Whether the blocks the splits ``after`` make that ``before`` did not
    all balance (``after`` is ``before`` with ``cut`` added, ending at
    ``where`` as :func:`.isolate.with_cut` takes it). A cut that joins two
    separate parts of the graph (a loop, with the splits already joined to
    it, to another) makes no new block: its block keeps its region, one
    hole fewer, so there is nothing to balance and no block to build."""
    b = sing.medial_axis.boundary
    if cut is not None and _joins_parts(b, before, cut, where):
        return False
    try:
        new = blocks_from_splits(b, after, sing)
    except DecompositionError:
        return False
    return _new_blocks_balanced(blocks_from_splits(b, before, sing), new, sing, set())


def _parts(b, splits):
    """(label of each loop, label of each split, the splits at each inner
    node by its key): the connected parts of the graph :mod:`.blocks` makes
    of the boundary loops and the splits (a split joins the loops its ends
    are on, and the splits it shares a node with: an inner point, or an end
    on another split's inner point, by the graph's own node keys); None
    where such an end lies on no other split (the graph cannot be built)."""
    tol = 1e-9 * b.diagonal
    joins, owners, loose = [], {}, []
    for i, sp in enumerate(splits):
        last = len(sp.points) - 1
        for k, xy in enumerate(sp.points):
            end = sp.start if k == 0 else sp.end if k == last else None
            if end is not None:
                joins.append((b.n_loops + i, int(b.curve_loop[end[0]])))
                continue
            key = _node_key(xy, None, tol)
            owners.setdefault(key, set()).add(i)
            if k in (0, last):
                loose.append(key)
    if any(len(owners[key]) < 2 for key in loose):
        return None
    for members in owners.values():
        lead, *rest = sorted(members)
        joins += [(b.n_loops + lead, b.n_loops + j) for j in rest]
    label = components(b.n_loops + len(splits), joins)
    return label[:b.n_loops], label[b.n_loops:], owners


def _joins_parts(b, splits, cut, where) -> bool:
    """Whether ``cut`` only joins parts of :func:`_parts` that were apart:
    each of its ends (on a loop, or on split ``where[1]``) and each inner
    point it shares with a split meets another part. A path added to a
    planar graph makes as many new faces as it has such meetings beyond
    the parts they touch: none here."""
    parts = _parts(b, splits)
    if parts is None:
        return False
    loops, of_split, owners = parts
    host = where[1] if where is not None and where[0] in ("split", "node") else None
    met = []
    for end, at in ((cut.start, None), (cut.end, host)):
        if end is not None:
            met.append(loops[int(b.curve_loop[end[0]])])
        elif at is not None:
            met.append(of_split[at])
        else:
            return False
    tol = 1e-9 * b.diagonal
    for xy in cut.points[1:-1]:
        met += [of_split[j] for j in sorted(owners.get(_node_key(xy, None, tol), ()))]
    return len(set(met)) == len(met)


def _ring_cuts(sing, splits, cuts=4):
    axis = sing.medial_axis
    b = axis.boundary
    cross = None
    for e in axis.edges:
        if not e.closed:
            continue
        if cross is None:
            cross = CrossAngles.of(b)
        arc = np.concatenate([[0.0], np.cumsum(row_norms(np.diff(e.points, axis=0)))])
        for j in range(cuts):
            target = arc[-1] * (j + 0.5) / cuts
            i = int(np.clip(np.searchsorted(arc, target) - 1, 0, len(arc) - 2))
            f = (target - arc[i]) / max(arc[i + 1] - arc[i], 1e-300)
            splits.append(cut_at(b, cross, e, i, f, "disc")[0])


def _hole_cuts(sing, splits):
    """Step 3: while a block has a hole, cut it to another loop with the most
    nearly straight pair of medial radii (θ_m closest to π) whose touching
    points are on the hole and on another loop, away from earlier splits."""
    axis = sing.medial_axis
    b = axis.boundary
    # with no splits before, and while each cut joins a loop no split touches
    # to the outer loop's part of the graph, there is one block and its holes
    # are the untouched loops in order (the free loops of blocks_from_splits):
    # the first of them is the hole to cut, with no blocks built
    joined = {0} if not splits else None
    for _ in range(b.n_loops):
        if joined is not None:
            free = [lp for lp in range(1, b.n_loops) if lp not in joined]
            if not free:
                return
            hole_loop = free[0]
        else:
            blocks = blocks_from_splits(b, splits, sing)  # with the singularities: the blocks step 2 starts from
            holed = [blk for blk in blocks if not blk.is_disc]
            if not holed:
                return
            blk = holed[0]
            # the hole's loop, from a piece of it on the face's boundary (a hole
            # cycle can also hold pieces of splits, which have no curve)
            curves = [pc.intervals[0][0] for hole in blk.holes for pc in hole if pc.intervals]
            if not curves:
                raise DecompositionError("a block's hole has no piece of the face's boundary")
            hole_loop = int(b.curve_loop[curves[0]])
        best = _straightest_clear(axis, b, splits, hole_loop)
        if best is None:
            raise DecompositionError(f"no medial radii join loop {hole_loop} to the rest of the face")
        _, e, i = best
        splits.append(Split(np.array([e.left.points[i], e.points[i], e.right.points[i]]),
                            (int(e.left.curve[i]), float(e.left.param[i])),
                            (int(e.right.curve[i]), float(e.right.param[i])), "disc"))
        if joined is not None:
            ends = {int(b.curve_loop[e.left.curve[i]]), int(b.curve_loop[e.right.curve[i]])}
            other = ends - {hole_loop}
            if hole_loop in ends and len(other) == 1 and other <= joined:
                joined.add(hole_loop)
            else:  # a cut to another hole, or back to its own loop: the blocks say what is left
                joined = None


def _straightest_clear(axis, b, splits, hole_loop):
    """(score, edge, i) of the medial point joining ``hole_loop`` to another
    loop with θ_m closest to π whose pair of radii is clear of the splits,
    the first such in edge and point order among equals; or None. The same
    as testing every point in turn and keeping a strictly better clear one,
    but the clearance (a shapely distance per point) is tested best first,
    only until one passes."""
    found = []
    for e in axis.edges:
        ll, lr = b.curve_loop[e.left.curve], b.curve_loop[e.right.curve]
        ok = ((ll == hole_loop) ^ (lr == hole_loop)) & (e.radius > 0)
        idx = np.nonzero(ok)[0]
        found += [(score, e, i) for score, i in zip(np.abs(e.medial_angle[idx] - math.pi), idx)]
    if any(math.isnan(score) for score, _, _ in found):  # no order to sort by: every point in turn
        best = None
        for score, e, i in found:
            if (best is None or score < best[0]) and clear_of(splits, e, i):
                best = (score, e, i)
        return best
    lines = split_lines(splits)  # clear_of's union of the splits, made once
    for n in sorted(range(len(found)), key=lambda n: found[n][0]):  # stable: ties keep their order
        score, e, i = found[n]
        if clear_of(lines if lines is not None else splits, e, i):
            return found[n]
    return None


def _clusters(sing, fraction, resolved) -> list:
    """Groups of singularities closer than ``fraction`` × their local medial
    radius (distance to the boundary), as lists of indices."""
    import shapely

    b = sing.medial_axis.boundary
    free = [i for i in range(len(sing)) if i not in resolved]
    if not free:
        return []
    pts = sing.positions[free]
    radius = shapely.distance(shapely.points(pts), b.polygon.boundary)
    close = [(i, j) for i in range(len(free)) for j in range(i + 1, len(free))
             if np.linalg.norm(pts[i] - pts[j]) < fraction * min(radius[i], radius[j])]
    groups = {}
    for i, label in enumerate(components(len(free), close)):
        groups.setdefault(label, []).append(free[i])
    return sorted(groups.values())


def _problems(blocks, sing, resolved=(), clusters=None, cancelled=()) -> list:
    out = []
    for i, blk in enumerate(blocks):
        inside = np.array([j for j in blk.singularities if j not in resolved and j not in cancelled],
                          dtype=np.int64)
        k = int(sing.types[inside].sum()) if len(inside) else 0
        groups = [c for c in (clusters or [[j] for j in inside]) if set(c) & set(inside.tolist())]
        if not blk.is_disc:
            out.append(f"block {i} is not a topological disc")
        elif not blk.logically_convex:
            out.append(f"block {i} has a logically concave corner")
        elif not 3 <= blk.sides <= 6:
            out.append(f"block {i} has {blk.sides} sides (templates take 3 to 6)")
        elif blk.sides != 4 + k:
            out.append(f"block {i}: {blk.sides} sides but its singularities sum to {k} (needs {4 + k} sides)")
        elif len(groups) > 1:
            out.append(f"block {i} holds {len(groups)} separate singularities")
    if not out:
        out += _node_problems(blocks, sing, resolved)
    return out


def _node_problems(blocks, sing, resolved) -> list:
    """Where blocks meet: a boundary node takes the quads its angle asks
    for (n_c), and the interior nodes that are not valence 4 realise exactly
    the resolved singularities (Σ (valence − 4) = Σ k of those)."""
    from .patterns import corner_pattern

    b = sing.medial_axis.boundary
    tol = 1e-9 * b.diagonal
    nodes = {}
    on_outline = {(round(q[0] / tol), round(q[1] / tol)) for q in b.corners.position}
    for blk in blocks:
        for pc in blk.pieces:
            if pc.on_boundary:
                on_outline |= {(round(q[0] / tol), round(q[1] / tol)) for q in (pc.points[0], pc.points[-1])}
        for q, angle, n in zip(blk.corner_points, blk.corner_angles, blk.corner_quads):
            key = (round(q[0] / tol), round(q[1] / tol))
            entry = nodes.setdefault(key, [q, 0.0, 0])
            entry[1] += angle
            entry[2] += int(n)
    out, excess = [], 0
    for key, (q, angle, quads) in nodes.items():
        if key in on_outline:
            want = int(corner_pattern(np.array([angle]))[0]) if angle < 2 * math.pi - 1e-6 else 4
            if quads != want:
                out.append(f"boundary node {np.round(q, 6).tolist()} takes {quads} quads, its angle asks for {want}")
        else:
            excess += quads - 4
    k = int(sing.types[list(resolved)].sum()) if resolved else 0
    if not out and excess != k:
        out.append(f"irregular split nodes sum to {excess}, the singularities they realise to {k}")
    return out


def decompose(singularities: Singularities, strict: bool | None = None) -> Decomposition:
    """Blocks from the singularity configuration (see the module docstring)."""
    b = singularities.medial_axis.boundary
    strict = b.options.strict if strict is None else strict
    splits: list = []
    node_quads: dict = {}
    resolved: set = set()
    _concave_splits(singularities, splits)
    _ring_cuts(singularities, splits)
    _hole_cuts(singularities, splits)
    o_grids(singularities, splits, node_quads, resolved, core=b.options.o_grid_core)
    clusters = _clusters(singularities, b.options.singularity_merge, resolved)
    cross = CrossAngles.of(b)
    isolate(singularities, splits, clusters, node_quads, resolved, cross)
    half_o_grids(singularities, splits, node_quads, resolved, core=b.options.o_grid_core)
    convexify(singularities, splits, node_quads, resolved)
    blocks = blocks_from_splits(b, splits, singularities, node_quads)
    total = sum(blk.area for blk in blocks)
    if abs(total - face_area(b)) > 1e-9 * abs(b.area):
        raise DecompositionError(f"blocks cover {total!r} of the face's area {b.area!r}")
    cancelled = _cancelled(blocks, singularities, resolved, clusters)
    problems = _problems(blocks, singularities, resolved, clusters, cancelled)
    if strict and problems:
        raise DecompositionError("; ".join(problems))
    return Decomposition(blocks, tuple(splits), tuple(problems), singularities, tuple(sorted(resolved)),
                         tuple(sorted(cancelled)))


def _cancelled(blocks, sing, resolved, clusters) -> set:
    """Members of zero-sum clusters sharing a block with another cluster:
    such a pair cancels (it changes no block's index), so it need not be
    cut off — the block's other cluster, if any, is its template's centre."""
    out = set()
    for blk in blocks:
        inside = {int(j) for j in blk.singularities} - set(resolved)
        groups = [sorted(set(c) & inside) for c in clusters if set(c) & inside]  # the parts in this block
        if len(groups) < 2:
            continue
        zero = [c for c in groups if int(sing.types[c].sum()) == 0]
        if len(groups) - len(zero) <= 1:
            out |= {j for c in zero for j in c}
    return out
