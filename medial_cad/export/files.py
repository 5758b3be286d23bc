"""File helpers of the block writers (atomic writes are :mod:`medial_cad.files`)."""

from __future__ import annotations

from ..errors import WriteError
from ..files import atomic_path

__all__ = ["atomic_path", "check_choice"]


def check_choice(name: str, value, allowed) -> None:
    """WriteError unless ``value`` is one of ``allowed``."""
    if value not in allowed:
        raise WriteError(f"{name} must be one of {', '.join(map(repr, allowed))}, got {value!r}")
