"""Mesh files through meshio (the ``mesh`` extra): ``.vtu`` (VTK),
``.msh`` (gmsh 2.2) and ``.inp`` (Abaqus).

Every quad carries the cell data ``block`` (block number from 1, as in the
STEP names ``face<i>_block<j>``), ``sub_block`` (its sub-block of the
block's template from 1, the ``_<k>`` of a four-sided face's name) and, for
meshes of CAD faces, ``face`` (the face number from 1) in ``.vtu`` files.
In ``.msh`` files each (face, block) is one physical group named like its
STEP face (``face3_block7``, or ``block7`` without face numbers) and each
sub-block one elementary entity (numbered 1, 2, ... in file order);
``.inp`` files get one ``*ELSET`` per physical group, of the same name. Files are written atomically: to a temporary file beside the
target, then renamed over it.
"""

from __future__ import annotations

import os

import numpy as np

from ..errors import WriteError
from ..files import atomic_path

__all__ = ["write_mesh", "write_meshes", "FORMATS"]

FORMATS = {".vtu": "vtu", ".msh": "gmsh", ".inp": "abaqus"}
"""File extension -> meshio format name."""


def _to_meshio(parts, file_format: str):
    """One meshio Mesh of ``parts``: (QuadMesh, Frame or None, face number or None)."""
    import meshio

    points, quads, face, block, sub = [], [], [], [], []
    offset = 0
    for mesh, frame, number in parts:
        pts = np.asarray(mesh.points, float)
        points.append(frame.to_3d(pts) if frame is not None else np.column_stack([pts, np.zeros(len(pts))]))
        quads.append(np.asarray(mesh.quads, dtype=np.int64) + offset)
        offset += len(pts)
        cells = [sb.shape[0] * sb.shape[1] for sb in mesh.sub_blocks]
        block.append(np.repeat([sb.block + 1 for sb in mesh.sub_blocks], cells).astype(np.int64))
        sub.append(np.repeat([sb.part + 1 for sb in mesh.sub_blocks], cells).astype(np.int64))
        face.append(np.full(len(mesh.quads), 0 if number is None else int(number), dtype=np.int64))
    points = np.concatenate(points).reshape(-1, 3)
    quads = np.concatenate(quads).reshape(-1, 4)
    face, block, sub = (np.concatenate(a) for a in (face, block, sub))
    with_faces = any(number is not None for _, _, number in parts)
    groups = {}
    for f, b in zip(face.tolist(), block.tolist()):
        groups.setdefault((f, b), len(groups) + 1)
    names = {key: (f"face{key[0]}_block{key[1]}" if with_faces else f"block{key[1]}") for key in groups}
    group = np.array([groups[key] for key in zip(face.tolist(), block.tolist())], dtype=np.int32)
    cell_data = {"block": [block], "sub_block": [sub]}
    if with_faces:
        cell_data["face"] = [face]
    kwargs = {}
    if file_format == "gmsh":  # meshio's text $ElementData does not read back: tags only
        pieces = {}
        for key in zip(face.tolist(), block.tolist(), sub.tolist()):
            pieces.setdefault(key, len(pieces) + 1)
        entity = np.array([pieces[key] for key in zip(face.tolist(), block.tolist(), sub.tolist())], np.int32)
        cell_data = {"gmsh:physical": [group], "gmsh:geometrical": [entity]}
        kwargs["field_data"] = {names[key]: np.array([tag, 2]) for key, tag in groups.items()}
    elif file_format == "abaqus":
        cell_data = {}
        kwargs["cell_sets"] = {names[key]: [np.nonzero(group == tag)[0]] for key, tag in groups.items()}
    return meshio.Mesh(points, [("quad", quads)], cell_data=cell_data, **kwargs)


def write_meshes(parts, path, file_format: str | None = None) -> None:
    """Write several face meshes into one file: ``parts`` holds
    ``(QuadMesh, frame, face number)``; a :class:`~medial_cad.Frame` maps the
    mesh to 3-D model coordinates (None keeps it in its plane, z = 0) and the
    face number tags its quads (see the module docstring). The faces' nodes
    are not merged: each face keeps its own. Format and errors as
    :func:`write_mesh`.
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
    data = _to_meshio(list(parts), file_format)
    with atomic_path(path, "mesh") as tmp:
        if file_format == "gmsh":
            meshio.write(tmp, data, file_format="gmsh22", binary=False)
        else:
            meshio.write(tmp, data, file_format=file_format)


def write_mesh(mesh, path, file_format: str | None = None) -> None:
    """Write a :class:`~.quad_mesh.QuadMesh` to ``path`` (in its plane, z = 0).

    ``file_format`` is ``"vtu"``, ``"gmsh"`` or ``"abaqus"``; by default it
    follows the extension (``.vtu``, ``.msh``, ``.inp``). Raises
    :class:`~medial_cad.errors.WriteError` for another extension, a
    missing meshio, or a file that cannot be written.
    """
    write_meshes([(mesh, None, None)], path, file_format)
