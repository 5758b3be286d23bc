"""The invariants every generated face must keep (issue 8), as one checker
shared by the test suite and ``benchmarks/robustness.py``.

:func:`run_face` partitions, decomposes and meshes a face in strict mode and
returns an :class:`Outcome`: ``valid``, or the ``MedialCadError`` subclass
the pipeline refused the face with and a message kind (the message with its
numbers blanked, so equal failures count together). Any other exception is
left to propagate; a broken invariant raises :class:`InvariantViolation`.
"""

from __future__ import annotations

import dataclasses
import re

import numpy as np
import shapely

from medial_cad import MedialCadError, Options, partition, quality

__all__ = ["STRICT", "Outcome", "InvariantViolation", "run_face", "message_kind",
           "check_decomposition", "check_mesh", "same_singularities"]

STRICT = Options(strict=True)
_NUMBER = re.compile(r"[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?")


class InvariantViolation(AssertionError):
    """A result the pipeline returned although it breaks an invariant."""


@dataclasses.dataclass(frozen=True)
class Outcome:
    """What happened to one face: ``kind`` 'valid' or an error class name,
    ``detail`` the message kind, ``result`` the Partition (None if refused
    before stage 3 finished)."""

    kind: str
    detail: str = ""
    result: object = None

    @property
    def label(self) -> str:
        return self.kind if not self.detail else f"{self.kind}: {self.detail}"


def message_kind(error: BaseException) -> str:
    """The message with numbers replaced by N and repeated parts merged
    (``"block 2 holds 2 ...; block 5 holds 3 ..."`` → ``"block N holds N ..."``)."""
    parts = [" ".join(_NUMBER.sub("N", p).split()) for p in str(error).split(";")]
    parts = [p.replace("[N, N]", "(x, y)") for p in parts if p]
    return "; ".join(sorted(set(parts)))


def check_decomposition(result) -> None:
    """Stage-4 invariants of a valid decomposition: the blocks tile the face
    (areas add up to 1e-9 relative, sampled blocks do not overlap and cover
    the sampled face), every block a disc with 3 to 6 sides."""
    dec = result.decomposition
    b = result.boundary
    total = sum(blk.area for blk in dec.blocks)
    if abs(total - b.area) > 1e-9 * abs(b.area):
        raise InvariantViolation(f"block areas add up to {total!r}, the face's is {b.area!r}")
    for i, blk in enumerate(dec.blocks):
        if not blk.is_disc:
            raise InvariantViolation(f"block {i} of a valid decomposition has a hole")
        if not 3 <= blk.sides <= 6:
            raise InvariantViolation(f"block {i} of a valid decomposition has {blk.sides} sides")
        if not blk.area > 0:
            raise InvariantViolation(f"block {i} has area {blk.area!r}")
    # the sampled polygons stand in for the exact blocks, their chords off
    # the curves by up to ``band``: a gap or an overlap must be wider than
    # that (what remains after shrinking it by ``band``)
    band = 1e-3 * b.diagonal
    # overlays on a fixed grid far below the band: GEOS's floating overlay
    # of two blocks sharing a long, nearly flat split once gave a whole
    # block as their "intersection"
    grid = 1e-12 * b.diagonal
    polys = [shapely.make_valid(blk.polygon) for blk in dec.blocks]
    tree = shapely.STRtree(polys)
    left, right = tree.query(polys, predicate="intersects")
    for i, j in zip(left.tolist(), right.tolist()):
        if i < j:
            overlap = shapely.intersection(polys[i], polys[j], grid_size=grid).buffer(-band)
            if not overlap.is_empty:
                raise InvariantViolation(f"blocks {i} and {j} overlap by {overlap.area:.3g} "
                                         f"(face area {b.area:.3g})")
    uncovered = shapely.difference(shapely.make_valid(b.polygon), shapely.union_all(polys, grid_size=grid),
                                   grid_size=grid).buffer(-band)
    if not uncovered.is_empty:
        raise InvariantViolation(f"the blocks leave {uncovered.area:.3g} of the face uncovered")


def check_mesh(mesh, boundary) -> None:
    """Stage-6 invariants: no inverted quad, conforming, covers the face."""
    q = quality(mesh, boundary)
    if q.inverted:
        raise InvariantViolation(f"the mesh has {q.inverted} inverted quads")
    if not q.conforming:
        raise InvariantViolation(f"the mesh is not conforming: {q.open_edges} open edges, "
                                 f"{q.overused_edges} edges in more than two quads")
    if abs(q.area_coverage - 1.0) > 0.05:
        raise InvariantViolation(f"the quads cover {q.area_coverage:.4f} of the face's area")


def _check_singularities(result) -> None:
    sing, b = result.singularities, result.boundary
    expected = int(np.sum(2 - b.corners.n_c)) - 4 * (1 - b.n_holes)
    if sing.index_sum != expected or sing.expected_index_sum != expected:
        raise InvariantViolation(f"index theorem: Σk = {sing.index_sum}, Σ(2 − n_c) − 4χ = {expected}")
    if len(sing) and not np.all(np.isfinite(sing.positions)):
        raise InvariantViolation("a singularity position is not finite")
    if len(sing):
        inside = shapely.contains_xy(shapely.make_valid(b.polygon).buffer(1e-6 * b.diagonal),
                                     sing.positions[:, 0], sing.positions[:, 1])
        if not np.all(inside):
            raise InvariantViolation(f"singularity {int(np.argmin(inside))} lies outside the face")


def run_face(face, mesh: bool = True, options: Options = STRICT) -> Outcome:
    """Partition ``face`` in strict mode, check what comes back (see the module docstring)."""
    try:
        result = partition(face, options=options)
    except MedialCadError as exc:
        return Outcome(type(exc).__name__, message_kind(exc))
    _check_singularities(result)
    try:
        dec = result.decomposition
    except MedialCadError as exc:
        return Outcome(type(exc).__name__, message_kind(exc), result)
    if not dec.valid:  # strict mode must have raised
        raise InvariantViolation(f"strict mode returned an invalid decomposition: {dec.problems}")
    check_decomposition(result)
    if mesh:
        try:
            quads = result.mesh()
        except MedialCadError as exc:
            return Outcome(type(exc).__name__, message_kind(exc), result)
        check_mesh(quads, result.boundary)
    return Outcome("valid", "", result)


def same_singularities(first, second, frame_first=None, frame_second=None, tol: float = 1e-6) -> str:
    """'' when two Partitions of the same face place the same singularity
    types at the same positions (within ``tol`` × diagonal; compared in 3-D
    when frames are given), else what differs."""
    a, b = first.singularities, second.singularities
    if sorted(a.types.tolist()) != sorted(b.types.tolist()):
        return f"types {sorted(a.types.tolist())} vs {sorted(b.types.tolist())}"
    if not len(a):
        return ""
    pa = frame_first.to_3d(a.positions) if frame_first is not None else a.positions
    pb = frame_second.to_3d(b.positions) if frame_second is not None else b.positions
    from scipy.optimize import linear_sum_assignment

    cost = np.linalg.norm(pa[:, None, :] - pb[None, :, :], axis=2)
    cost = cost + np.where(a.types[:, None] == b.types[None, :], 0.0, 1e30)
    rows, cols = linear_sum_assignment(cost)
    worst = float(cost[rows, cols].max())
    limit = tol * first.boundary.diagonal
    if worst > limit:
        return f"a singularity moved by {worst:.3g} (tolerance {limit:.3g})"
    return ""
