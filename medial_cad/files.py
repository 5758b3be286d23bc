"""Atomic file writes: every writer of medial_cad (plots, reports, meshes,
block files) writes to a temporary file beside its target and renames it
over the target only once the file is complete, so a failure never leaves
a half-written output behind."""

from __future__ import annotations

import contextlib
import os

from .errors import WriteError

__all__ = ["atomic_path"]


@contextlib.contextmanager
def atomic_path(path, what: str):
    """Yield a temporary path beside ``path`` (with the same extension, for
    writers that pick the format from it); on success it is renamed over
    ``path``, on any failure removed. ``OSError`` becomes
    :class:`~medial_cad.errors.WriteError` naming ``what`` and the path."""
    path = os.fspath(path)
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise WriteError(f"cannot write the {what} {path!r}: folder {folder!r} does not exist")
    if os.path.isdir(path):
        raise WriteError(f"cannot write the {what} {path!r}: it is a folder")
    stem, ext = os.path.splitext(os.path.basename(path))
    tmp = os.path.join(folder, f".{stem}.tmp{os.getpid()}{ext}")
    try:
        yield tmp
        os.replace(tmp, path)
    except OSError as exc:
        raise WriteError(f"cannot write the {what} {path}: {exc.strerror or exc}") from exc
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
