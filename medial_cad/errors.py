"""Exceptions raised by medial_cad.

Every error the package raises on purpose derives from :class:`MedialCadError`,
so callers can catch one class; the subclasses say which stage or which input
was at fault.
"""

__all__ = [
    "MedialCadError",
    "InvalidFaceError",
    "UnsupportedInputError",
    "MedialAxisError",
    "ReadError",
    "WriteError",
]


class MedialCadError(Exception):
    """Base class of every error raised by medial_cad."""


class InvalidFaceError(MedialCadError, ValueError):
    """The face cannot be processed: non-planar, open or self-intersecting
    wire, zero area, NaN coordinates, holes outside the outer loop, ..."""


class UnsupportedInputError(MedialCadError, TypeError):
    """The object given is not a face medial_cad knows how to read."""


class MedialAxisError(MedialCadError, RuntimeError):
    """The medial axis could not be built or failed a self-check (strict mode)."""


class ReadError(MedialCadError, OSError):
    """A file could not be read (missing, corrupt, or without usable faces)."""


class WriteError(MedialCadError, OSError):
    """An output file could not be written."""
