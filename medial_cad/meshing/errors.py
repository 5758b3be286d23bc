"""Errors of the meshing stage (stage 5–6)."""

from ..errors import MedialCadError

__all__ = ["MeshingError", "IntervalAssignmentError"]


class MeshingError(MedialCadError, RuntimeError):
    """A decomposition no template can mesh (a block with a hole, a block
    that is not 3- to 6-sided, a logically concave corner), or a mesh that
    failed its self-check."""


class IntervalAssignmentError(MeshingError, ValueError):
    """No integer interval counts satisfy the templates together with the
    counts the caller fixed. The message names the boundary curves whose
    fixed counts conflict and the blocks that tie them together."""
