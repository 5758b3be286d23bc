"""Atomic file writes shared by the block writers."""

from __future__ import annotations

import contextlib
import os

from ..errors import WriteError

__all__ = ["atomic_path", "check_choice"]


@contextlib.contextmanager
def atomic_path(path, what: str):
    """Yield a temporary path beside ``path``; on success it is renamed over
    ``path``, on any failure removed. ``OSError`` becomes
    :class:`~medial_cad.errors.WriteError` naming ``what`` and the path."""
    path = os.fspath(path)
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise WriteError(f"cannot write the {what} {path!r}: folder {folder!r} does not exist")
    if os.path.isdir(path):
        raise WriteError(f"cannot write the {what} {path!r}: it is a folder")
    tmp = os.path.join(folder, f".{os.path.basename(path)}.tmp{os.getpid()}")
    try:
        yield tmp
        os.replace(tmp, path)
    except OSError as exc:
        raise WriteError(f"cannot write the {what} {path}: {exc.strerror or exc}") from exc
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def check_choice(name: str, value, allowed) -> None:
    """WriteError unless ``value`` is one of ``allowed``."""
    if value not in allowed:
        raise WriteError(f"{name} must be one of {', '.join(map(repr, allowed))}, got {value!r}")
