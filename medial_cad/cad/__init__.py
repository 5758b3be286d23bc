"""Adapters between CAD kernels and the core (OCP is imported lazily)."""

from .occ import face_loops, to_topods_face

__all__ = ["face_loops", "to_topods_face"]
