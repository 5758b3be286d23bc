"""Structured multiblock exports for CFD: Plot3D, CGNS, OpenFOAM
``blockMeshDict`` and gmsh ``.geo``.

:func:`block_structure` turns a :class:`~medial_cad.QuadMesh` into zones
(one per structured sub-block), their 1-to-1 interfaces and their boundary
patches on the original CAD edges; one writer per format takes that
structure. :func:`write_blocks` picks the writer from the file name.

>>> import medial_cad, os, tempfile
>>> from medial_cad.core import shapes
>>> from medial_cad.export import write_blocks
>>> face = medial_cad.partition(shapes.l_shape())
>>> with tempfile.TemporaryDirectory() as folder:
...     blocks = write_blocks(medial_cad.mesh(face), face, os.path.join(folder, "l_shape.geo"))
>>> len(blocks.zones), blocks.n_cells
(2, 495)
"""

from __future__ import annotations

import os

from ..errors import WriteError
from .blockmesh import hex_blocks, write_blockmesh
from .cgns import BC_TYPES, LENGTH_UNITS, write_cgns
from .gmsh_geo import write_geo
from .plot3d import ENCODINGS, write_plot3d
from .structure import BlockStructure, Interface, Patch, Side, Zone, block_structure, family_name

__all__ = [
    "write_blocks", "block_format", "block_structure", "BlockStructure", "Zone", "Interface", "Patch", "Side", "family_name",
    "write_plot3d", "write_cgns", "write_blockmesh", "write_geo", "hex_blocks",
    "FORMATS", "ENCODINGS", "BC_TYPES", "LENGTH_UNITS",
]

FORMATS = {"plot3d": write_plot3d, "cgns": write_cgns, "blockmesh": write_blockmesh, "geo": write_geo}
"""Format name -> writer."""

_EXTENSIONS = {".xyz": "plot3d", ".p3d": "plot3d", ".x": "plot3d", ".cgns": "cgns", ".geo": "geo"}


def block_format(path) -> str:
    """The format a file name asks for: ``.xyz``/``.p3d``/``.x`` Plot3D,
    ``.cgns``, ``.geo``, or a file named ``blockMeshDict``."""
    name = os.path.basename(os.fspath(path))
    if name == "blockMeshDict":
        return "blockmesh"
    ext = os.path.splitext(name)[1].lower()
    if ext not in _EXTENSIONS:
        raise WriteError(f"cannot tell the block format of {os.fspath(path)!r}: name it *.cgns, *.xyz "
                         "(Plot3D), *.geo (gmsh) or blockMeshDict (OpenFOAM)")
    return _EXTENSIONS[ext]


def write_blocks(mesh, face, path, file_format: str | None = None, **options) -> BlockStructure:
    """Write the block structure of ``mesh`` to ``path``.

    Parameters
    ----------
    mesh : QuadMesh
    face : the mesh's Boundary, Partition or Decomposition
    path : str or PathLike — ``*.cgns``, ``*.xyz``, ``*.geo`` or ``blockMeshDict``
    file_format : ``"cgns"``, ``"plot3d"``, ``"blockmesh"`` or ``"geo"``;
        by default from the file name
    **options : passed to the writer (:func:`write_cgns`,
        :func:`write_plot3d`, :func:`write_blockmesh`, :func:`write_geo`)

    Returns
    -------
    BlockStructure — what was written

    Raises
    ------
    WriteError
        for an unknown format or option, or a path that cannot be written.
    """
    file_format = block_format(path) if file_format is None else file_format
    if file_format not in FORMATS:
        raise WriteError(f"unknown block format {file_format!r}: use one of {', '.join(FORMATS)}")
    structure = block_structure(mesh, face)
    try:
        FORMATS[file_format](structure, path, **options)
    except TypeError as exc:
        if "unexpected keyword" not in str(exc):
            raise
        raise WriteError(f"{file_format}: {exc}") from exc
    return structure
