"""Plot3D multiblock grid files (``.xyz``): every zone a structured block.

The file is the *multi-grid, whole* form without iblank, the one NASA's
PLOT3D, ParaView/VTK (``vtkMultiBlockPLOT3DReader``), Tecplot, Pointwise and
the CGNS tools (``plot3d_to_cgns``) read:

1. the number of blocks ``nblocks``;
2. the node counts of every block: ``idim jdim`` (2-D) or ``idim jdim kdim``
   (3-D), blocks in order, ``idim = ni + 1`` nodes;
3. per block, all x, then all y (then all z), i running fastest, then j,
   then k (Fortran order of ``x(i, j, k)``).

Encodings:

``"ascii"``
    Formatted text, whitespace-separated (ParaView: *Binary File* off;
    ``plot3d_to_cgns -f``).
``"fortran"``
    Fortran unformatted sequential: one record for ``nblocks``, one for all
    the node counts, one per block for its coordinates; every record framed
    by its byte length as a 4-byte integer before and after (ParaView: *Has
    Byte Count* on; ``plot3d_to_cgns -u``).
``"binary"``
    The same numbers as plain C binary, no record markers (ParaView: *Has
    Byte Count* off; ``plot3d_to_cgns`` default).

Integers are 4-byte; coordinates 8-byte (``precision="double"``; ParaView's
*Double Precision*, ``plot3d_to_cgns -d``) or 4-byte; byte order little-endian
unless ``byteorder=">"``. 2-D files (``dimension=2``) need the reader told
so (ParaView: *Two Dimensional Geometry*); most other tools only read 3-D, so
``dimension=3`` writes each zone one cell thick: k = 0 at z = 0 and k = 1 at
z = ``thickness`` (default: the mesh size h), (i, j, k) right-handed.
Coordinates are in the face's local frame (``Boundary.frame`` maps them to
the model).
"""

from __future__ import annotations

import numpy as np

from ..errors import WriteError
from .files import atomic_path, check_choice

__all__ = ["write_plot3d", "ENCODINGS"]

ENCODINGS = ("ascii", "fortran", "binary")


def _block_arrays(structure, dimension: int, thickness: float) -> list:
    """Per zone: the coordinate arrays in file order (x, y[, z]), each
    flattened with i fastest."""
    out = []
    for zone in structure.zones:
        xy = structure.points[zone.nodes]  # (ni+1, nj+1, 2), [i, j]
        if dimension == 2:
            comps = [xy[..., 0], xy[..., 1]]
        else:
            xyz = np.stack([xy, xy], axis=2)  # [i, j, k]
            z = np.zeros(xyz.shape[:3])
            z[:, :, 1] = thickness
            comps = [xyz[..., 0], xyz[..., 1], z]
        out.append([c.ravel(order="F") for c in comps])
    return out


def _dims(structure, dimension: int) -> np.ndarray:
    rows = [[zone.nodes.shape[0], zone.nodes.shape[1]] + ([2] if dimension == 3 else []) for zone in structure.zones]
    return np.asarray(rows, dtype=np.int64).ravel()


def write_plot3d(structure, path, dimension: int = 3, encoding: str = "fortran", precision: str = "double",
                 byteorder: str = "<", thickness: float | None = None) -> None:
    """Write a :class:`~.structure.BlockStructure` as a Plot3D multiblock grid.

    Parameters
    ----------
    structure : BlockStructure
    path : str or PathLike
    dimension : 2 or 3 — 2-D blocks, or 3-D blocks one cell thick
    encoding : ``"ascii"``, ``"fortran"`` (unformatted, record markers) or
        ``"binary"`` (plain C binary)
    precision : ``"double"`` or ``"single"``
    byteorder : ``"<"`` (little-endian) or ``">"`` (big-endian), for the
        binary encodings
    thickness : float, optional — z extent of the 3-D blocks (default h)

    Raises
    ------
    WriteError
        for an unknown option or a path that cannot be written.
    """
    check_choice("dimension", dimension, (2, 3))
    check_choice("encoding", encoding, ENCODINGS)
    check_choice("precision", precision, ("double", "single"))
    check_choice("byteorder", byteorder, ("<", ">"))
    thickness = structure.size if thickness is None else float(thickness)
    if not thickness > 0:
        raise WriteError(f"thickness must be positive, got {thickness!r}")
    dims = _dims(structure, dimension)
    blocks = _block_arrays(structure, dimension, thickness)
    with atomic_path(path, "Plot3D file") as tmp:
        if encoding == "ascii":
            with open(tmp, "w", encoding="ascii") as fh:
                fh.write(f"{len(structure.zones)}\n")
                per = dimension
                for z in range(len(structure.zones)):
                    fh.write(" ".join(str(int(d)) for d in dims[z * per:(z + 1) * per]) + "\n")
                fmt = "%.9g" if precision == "single" else "%.17g"
                for comps in blocks:
                    for c in comps:
                        for row in range(0, len(c), 5):
                            fh.write(" ".join(fmt % v for v in c[row:row + 5]) + "\n")
            return
        int_t = np.dtype(byteorder + "i4")
        real_t = np.dtype(byteorder + ("f8" if precision == "double" else "f4"))
        records = [np.asarray([len(structure.zones)], dtype=int_t).tobytes(), dims.astype(int_t).tobytes()]
        records += [np.concatenate(comps).astype(real_t).tobytes() for comps in blocks]
        with open(tmp, "wb") as fh:
            for rec in records:
                if encoding == "fortran":
                    marker = np.asarray([len(rec)], dtype=int_t).tobytes()
                    fh.write(marker + rec + marker)
                else:
                    fh.write(rec)
