"""Midpoint-subdivision lines of m-sided blocks (numpy and shapely only).

A logically convex m-sided block (m = 3, 5 or 6) becomes m four-sided
sub-blocks by joining a centre to the midpoints of its sides (the paper's
Fig. 14): the centre is the block's singularity when it holds exactly one,
otherwise the centroid of the block (then of its logical corners, then its
pole of inaccessibility, when lines from the former leave the block). A side runs between two consecutive
logical corners (n = 1); its midpoint is at half its exact arc length, on a
boundary curve or on a split. Four-sided blocks need no lines.
"""

from __future__ import annotations

import dataclasses

import numpy as np

__all__ = ["SubdivisionLine", "subdivision_lines"]


@dataclasses.dataclass(frozen=True, eq=False)
class SubdivisionLine:
    """A straight line from a block's centre to one side's midpoint.

    Attributes
    ----------
    block : int — index of the block in the decomposition
    centre, midpoint : (2,) float64 — local frame
    on_boundary : (curve, param) of the midpoint on the exact boundary, or
        None when the midpoint lies on a split
    """

    block: int
    centre: np.ndarray
    midpoint: np.ndarray
    on_boundary: tuple | None


def _elements(block, boundary):
    """The outer cycle as (start xy, length, where) elements, ``where`` being
    ('curve', c, t0, t1) or ('segment', p0, p1)."""
    out = []
    for piece in block.pieces:
        if piece.on_boundary:
            for c, t0, t1 in piece.intervals:
                crv = boundary.curves[c]
                out.append((crv.evaluate(t0)[0], float(crv.length_between(t0, t1)[0]), ("curve", c, t0, t1)))
        else:
            p0, p1 = np.asarray(piece.points[0], float), np.asarray(piece.points[-1], float)
            out.append((p0, float(np.hypot(*(p1 - p0))), ("segment", p0, p1)))
    return out


def _point_at(boundary, where, length, target):
    """The point at arc length ``target`` into one element."""
    if where[0] == "segment":
        _, p0, p1 = where
        f = target / length if length > 0 else 0.0
        return p0 + f * (p1 - p0), None
    _, c, t0, t1 = where
    crv = boundary.curves[c]
    lo, hi = t0, t1
    for _ in range(80):  # bisection on the exact arc length
        mid = 0.5 * (lo + hi)
        if float(crv.length_between(t0, mid)[0]) < target:
            lo = mid
        else:
            hi = mid
    t = 0.5 * (lo + hi)
    return crv.evaluate(t)[0], (int(c), float(t))


def side_midpoints(block, boundary):
    """Midpoints of a block's logical sides, in order: list of (xy, (curve, param) or None)."""
    elements = _elements(block, boundary)
    starts = np.array([e[0] for e in elements])
    corners = block.corner_points[block.corner_quads == 1]
    at = sorted({int(np.argmin(np.linalg.norm(starts - c, axis=1))) for c in corners})
    n = len(elements)
    out = []
    for a, b in zip(at, at[1:] + [at[0] + n]):
        run = [elements[k % n] for k in range(a, b)]
        half = 0.5 * sum(e[1] for e in run)
        for _, length, where in run:
            if half <= length:
                out.append(_point_at(boundary, where, length, half))
                break
            half -= length
    return out


def _centres(block, singularities):
    """Centres to try, best first: the block's one singularity, the centroid
    of the block, of its logical corners, and the point farthest inside."""
    from shapely.ops import polylabel

    if len(block.singularities) == 1:
        yield np.asarray(singularities.positions[block.singularities[0]], float)
    yield np.asarray(block.polygon.centroid.coords[0], float)
    yield block.corner_points[block.corner_quads == 1].mean(axis=0)
    yield np.asarray(polylabel(block.polygon, block.polygon.length * 1e-4).coords[0], float)


def subdivision_lines(decomposition):
    """Subdivision lines of every block a template subdivides.

    Returns
    -------
    lines : list of SubdivisionLine
    problems : list of str — one per block that cannot be cut into
        four-sided pieces this way (not a disc, logically concave, fewer than
        3 or more than 6 sides, or a line leaving the block)
    """
    import shapely

    sing = decomposition.singularities
    boundary = sing.medial_axis.boundary
    tol = 1e-7 * boundary.diagonal
    lines, problems = [], []
    for i, blk in enumerate(decomposition.blocks):
        if blk.sides == 4 and blk.is_disc and blk.logically_convex:
            continue
        if not (3 <= blk.sides <= 6 and blk.is_disc and blk.logically_convex):
            problems.append(f"block {i} ({blk.sides} sides) has no four-sided template subdivision")
            continue
        mids = side_midpoints(blk, boundary)
        region = blk.polygon.buffer(tol)
        for centre in _centres(blk, sing):
            if all(region.contains(shapely.LineString([centre, m])) for m, _ in mids):
                lines.extend(SubdivisionLine(i, centre, np.asarray(m, float), where) for m, where in mids)
                break
        else:
            problems.append(f"block {i}: every line from a centre to the side midpoints leaves the block")
    return lines, problems
