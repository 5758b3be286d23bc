"""Mesh files through meshio (the ``mesh`` extra): ``.vtu`` (VTK),
``.msh`` (gmsh) and ``.inp`` (Abaqus).

Every sub-block's quads carry its block index as the cell data
``block`` (and the gmsh physical / geometrical tags), so a solver sees the
block structure. Files are written atomically: to a temporary file beside
the target, then renamed over it.
"""

from __future__ import annotations

import os

import numpy as np

from ..errors import WriteError

__all__ = ["write_mesh", "FORMATS"]

FORMATS = {".vtu": "vtu", ".msh": "gmsh", ".inp": "abaqus"}
"""File extension -> meshio format name."""


def _to_meshio(mesh, file_format: str):
    import meshio

    points = np.column_stack([mesh.points, np.zeros(len(mesh.points))])
    block = np.concatenate([np.full(sb.shape[0] * sb.shape[1], sb.block, dtype=np.int64)
                            for sb in mesh.sub_blocks]) if mesh.sub_blocks else np.zeros(len(mesh.quads), np.int64)
    cell_data = {"block": [block]}
    if file_format == "gmsh":
        tag = (block + 1).astype(np.int32)
        cell_data = {"gmsh:physical": [tag], "gmsh:geometrical": [tag]}
    return meshio.Mesh(points, [("quad", np.asarray(mesh.quads, dtype=np.int64))], cell_data=cell_data)


def write_mesh(mesh, path, file_format: str | None = None) -> None:
    """Write a :class:`~.quad_mesh.QuadMesh` to ``path``.

    ``file_format`` is ``"vtu"``, ``"gmsh"`` or ``"abaqus"``; by default it
    follows the extension (``.vtu``, ``.msh``, ``.inp``). Raises
    :class:`~medial_cad.errors.WriteError` for another extension, a
    missing meshio, or a file that cannot be written.
    """
    path = os.fspath(path)
    ext = os.path.splitext(path)[1].lower()
    if file_format is None:
        if ext not in FORMATS:
            raise WriteError(f"cannot tell the mesh format of {path!r}: use one of "
                             f"{', '.join(FORMATS)} or pass file_format")
        file_format = FORMATS[ext]
    if file_format not in FORMATS.values():
        raise WriteError(f"unknown mesh format {file_format!r}: use one of {', '.join(FORMATS.values())}")
    try:
        import meshio
    except ImportError as exc:
        raise WriteError("writing meshes needs meshio: pip install 'medial_cad[mesh]'") from exc
    tmp = f"{path}.tmp{os.getpid()}{ext}"
    try:
        if file_format == "gmsh":
            meshio.write(tmp, _to_meshio(mesh, file_format), file_format="gmsh22", binary=False)
        else:
            meshio.write(tmp, _to_meshio(mesh, file_format), file_format=file_format)
        os.replace(tmp, path)
    except OSError as exc:
        raise WriteError(f"cannot write {path}: {exc.strerror or exc}") from exc
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
