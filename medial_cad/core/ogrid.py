"""O-grids: singularities realised by split nodes rather than by a
template's centre.

A disc's centre (an isolated finite contact, k = −4) becomes a full O-grid:
a central square whose four corners are valence-3 nodes. A semicircular end
(a finite contact at the end of one medial edge, k = −2, Fig. 9) becomes
half of one: two valence-3 nodes on the radii at ±45° from the axis,
joined to each other, radially to the arc, and back along the axis by
projections onto the split or side they meet. A fillet (a quarter arc's
finite contact, k = −1) becomes a quarter of one: a valence-3 node on the
arc's bisector, joined radially to the arc and back along its two end
radii onto the splits or sides they meet.
"""

from __future__ import annotations

import math

import numpy as np

from .blocks import DecompositionError, Split, blocks_from_splits
from .crossfield import QUARTER
from .isolate import _new_blocks_balanced, _perpendicular_hit, with_cut
from .medial import VertexKind
from .singularities import Host

__all__ = ["o_grids", "half_o_grids"]


def _rim(b, point):
    """The boundary point closest to ``point``: (foot, (curve, param))."""
    near = int(np.argmin(np.linalg.norm(b.points - point, axis=1)))
    foot, curve, param, _ = b.closest_among(point, [b.curve[near]], [b.param[near]])
    return foot, (curve, param)


def o_grids(sing, splits, node_quads, resolved, core=0.7):
    """A disc's centre (an isolated finite contact, k = −4): a central square
    whose corners, at ``core`` × r from the centre, are four valence-3 nodes,
    joined radially to the circle: five 4-sided blocks (the O-grid)."""
    axis = sing.medial_axis
    b = axis.boundary
    for si in np.nonzero(sing.host == 0)[0]:
        v = axis.vertices[sing.host_index[si]]
        if sing.types[si] != -4 or axis.degree()[sing.host_index[si]] != 0:
            continue
        c, r = np.asarray(v.position, float), v.radius
        angles = math.pi / 4 + QUARTER * np.arange(4)
        dirs = np.column_stack([np.cos(angles), np.sin(angles)])
        inner = c + core * r * dirs
        rims = [_rim(b, c + r * d) for d in dirs]
        splits.append(Split(np.array([rims[0][0], inner[0], inner[1], rims[1][0]]), rims[0][1], rims[1][1], "core"))
        splits.append(Split(np.array([rims[2][0], inner[2], inner[3], rims[3][0]]), rims[2][1], rims[3][1], "core"))
        splits.append(Split(np.array([inner[1], inner[2]]), None, None, "core"))
        splits.append(Split(np.array([inner[3], inner[0]]), None, None, "core"))
        node_quads.update({tuple(q): 1 for q in inner})
        resolved.add(int(si))


def half_o_grids(sing, splits, node_quads, resolved, core=0.7):
    """Semicircular ends (see the module docstring); each is kept only if
    the blocks it makes satisfy the index balance."""
    axis = sing.medial_axis
    b = axis.boundary
    degree = axis.degree()
    for si in np.nonzero(np.isin(sing.types, (-1, -2)) & (sing.host == Host.VERTEX))[0]:
        vi = int(sing.host_index[si])
        v = axis.vertices[vi]
        if si in resolved or degree[vi] != 1 or v.kind != VertexKind.FINITE_CONTACT:
            continue
        e = next(e for e in axis.edges if vi in (e.start, e.end))
        inward = e.points[1] if e.start == vi else e.points[-2]
        c, r = np.asarray(v.position, float), float(v.radius)
        u = c - inward
        u = u / np.linalg.norm(u)  # along the axis, out of the end
        if sing.types[si] == -2:
            dirs = [np.array([u[0] * math.cos(a) - u[1] * math.sin(a), u[0] * math.sin(a) + u[1] * math.cos(a)])
                    for a in (QUARTER / 2, -QUARTER / 2)]
            inner = [c + core * r * d for d in dirs]
            rims = [_rim(b, c + r * d) for d in dirs]
            trial = list(splits) + [Split(np.array([rims[0][0], inner[0], inner[1], rims[1][0]]),
                                          rims[0][1], rims[1][1], "core")]
            arms = [(q, -u) for q in inner]
        else:  # a fillet: one node on the arc's bisector, back along both end radii
            j = 0 if e.start == vi else -1
            ends = [e.left.points[j], e.right.points[j]]
            mid = (ends[0] - c) + (ends[1] - c)
            if np.linalg.norm(mid) <= 1e-9 * r:
                continue
            mid = mid / np.linalg.norm(mid)
            q = c + core * r * mid
            rim = _rim(b, c + r * mid)
            trial = list(splits) + [Split(np.array([rim[0], q]), rim[1], None, "core")]
            inner = [q]
            arms = [(q, (c - x) / np.linalg.norm(c - x)) for x in ends]
        ok = True
        for q, d in arms:
            hit = _perpendicular_hit(b, q, d, trial)
            if hit is None:
                ok = False
                break
            point, end, where, _ = hit
            trial = with_cut(trial, Split(np.array([q, point]), None, end, "core"), where)
        if not ok:
            continue
        quads = {**node_quads, **{tuple(q): 1 for q in inner}}
        before = blocks_from_splits(b, splits, sing, node_quads)
        try:
            after = blocks_from_splits(b, trial, sing, quads)
        except DecompositionError:
            continue
        if _new_blocks_balanced(before, after, sing, resolved | {int(si)}):
            splits[:] = trial
            node_quads.update({tuple(q): 1 for q in inner})
            resolved.add(int(si))
    return splits
