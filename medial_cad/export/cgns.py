"""CGNS files (HDF5 flavour) written with h5py (the ``cfd`` extra).

One ``CGNSBase_t`` holds one structured ``Zone_t`` per zone, its
``GridCoordinates``, a ``ZoneGridConnectivity`` with one
``GridConnectivity1to1_t`` per interface (both sides of each), and a
``ZoneBC`` whose ``BC_t`` nodes are ``FamilySpecified``: each names the
``Family_t`` of its original CAD edge (``edge<n>``; with ``dimension=3`` also
``front`` at k = 1 and ``back`` at k = 2), and each family carries a
``FamilyBC`` whose type the caller chooses per family (``bc_types``, default
``UserDefined``: a CAD edge says nothing about the flow).

The file follows the SIDS-to-HDF5 mapping: every node is an HDF5 group with
the attributes ``name`` and ``label`` (33-byte null-padded strings), ``type``
(3 bytes: ``MT``, ``I4``, ``R4``, ``R8``, ``C1``) and ``flags`` (one 32-bit
integer), its data in a dataset named ``" data"`` with the SIDS (Fortran)
dimensions reversed, and link creation order tracked (the CGNS library lists
children in that order). The root node has no ``flags`` and carries the
datasets ``" format"`` and ``" hdf5version"``, as the CGNS library writes
them; objects are limited to the HDF5 1.10 file format, so older CGNS builds
read them. Checked with ``cgnscheck`` (CGNS 3.4).
"""

from __future__ import annotations

import numpy as np

from ..errors import WriteError
from .files import atomic_path, check_choice
from .structure import Side, grid_index

__all__ = ["write_cgns", "BC_TYPES", "CGNS_VERSION", "LENGTH_UNITS"]

LENGTH_UNITS = ("Meter", "Centimeter", "Millimeter", "Foot", "Inch")
"""The SIDS LengthUnits names."""

CGNS_VERSION = 3.4
"""The version written into ``CGNSLibraryVersion``."""

BC_TYPES = ("UserDefined", "BCWall", "BCWallViscous", "BCWallInviscid", "BCFarfield", "BCInflow", "BCOutflow",
            "BCInflowSubsonic", "BCOutflowSubsonic", "BCSymmetryPlane", "BCTunnelInflow", "BCTunnelOutflow",
            "BCExtrapolate", "BCDirichlet", "BCNeumann", "BCGeneral")
"""The SIDS BCType names a family may carry."""


def _text(value: str, size: int) -> np.bytes_:
    return np.bytes_(value.encode("ascii")[: size - 1].ljust(size, b"\0"))


class _Tree:
    """Writes CGNS nodes as HDF5 groups."""

    def node(self, parent, name: str, label: str, data=None):
        if len(name) > 32 or "/" in name:
            raise WriteError(f"CGNS node name {name!r} is longer than 32 characters or has a '/'")
        group = parent.create_group(name, track_order=True)
        if data is None:
            kind = "MT"
        elif isinstance(data, str):
            kind = "C1"
            group.create_dataset(" data", data=np.frombuffer(data.encode("ascii"), dtype=np.int8))
        else:
            arr = np.asarray(data)
            kind = {np.dtype(np.int32): "I4", np.dtype(np.float64): "R8", np.dtype(np.float32): "R4",
                    np.dtype(np.int8): "C1"}[arr.dtype]
            # SIDS dimensions are Fortran-ordered; HDF5 stores them reversed
            group.create_dataset(" data", data=np.ascontiguousarray(arr.T) if arr.ndim > 1 else arr)
        self.attrs(group, name, label, kind)
        return group

    def attrs(self, obj, name: str, label: str, kind: str) -> None:
        obj.attrs.create("name", _text(name, 33))
        obj.attrs.create("label", _text(label, 33))
        obj.attrs.create("type", _text(kind, 3))
        obj.attrs.create("flags", np.array([1], dtype=np.int32))


def _point_range(begin, end) -> np.ndarray:
    """(IndexDimension, 2) 1-based range: column 0 begin, column 1 end."""
    return np.array([np.asarray(begin) + 1, np.asarray(end) + 1], dtype=np.int32).T


def _transform(side: Side, donor_side: Side, reversed_: bool, dimension: int) -> np.ndarray:
    """SIDS ``Transform``: own index axis a runs along donor axis |T[a]|,
    in the same sense when T[a] > 0."""
    normal = lambda s: 1 if s.along_i else 0  # noqa: E731 - the axis across side s
    own_n, don_n = normal(side), normal(donor_side)
    t = np.zeros(dimension, dtype=np.int32)
    # leaving the own zone through a max face enters the donor through its
    # min face when the axes agree in sense
    t[own_n] = (don_n + 1) * (1 if side.at_max != donor_side.at_max else -1)
    t[1 - own_n] = (1 - don_n + 1) * (-1 if reversed_ else 1)
    if dimension == 3:
        t[2] = 3
    return t


def _range3(structure, zone: int, side: Side, start: int, stop: int, dimension: int):
    shape = structure.zones[zone].shape
    begin, end = list(grid_index(shape, side, start)), list(grid_index(shape, side, stop))
    if dimension == 3:
        begin, end = begin + [0], end + [1]
    return begin, end


def write_cgns(structure, path, dimension: int = 2, bc_types: dict | None = None,
               thickness: float | None = None, units: str | None = None, base_name: str = "Base") -> None:
    """Write a :class:`~.structure.BlockStructure` as an HDF5 CGNS file.

    Parameters
    ----------
    structure : BlockStructure
    path : str or PathLike
    dimension : 2 (2-D zones, physical dimension 2) or 3 (zones one cell
        thick, z from 0 to ``thickness``, default h)
    bc_types : dict, optional — family name -> one of :data:`BC_TYPES`
        (default ``UserDefined``; ``front``/``back`` default to
        ``BCSymmetryPlane``)
    units : str, optional — the length unit of the coordinates, one of
        :data:`LENGTH_UNITS`: written as the base's ``DimensionalUnits`` (SI
        for the others) with the coordinates' exponents. The face does not
        record its units, so by default none are written (``cgnscheck``
        then warns "dataclass not given" per coordinate).
    base_name : str — name of the ``CGNSBase_t``

    Raises
    ------
    WriteError
        for an unknown option, a missing h5py, or a path that cannot be written.
    """
    check_choice("dimension", dimension, (2, 3))
    try:
        import h5py
    except ImportError as exc:
        raise WriteError("writing CGNS needs h5py: pip install 'medial_cad[cfd]'") from exc
    families = list(structure.families) + (["front", "back"] if dimension == 3 else [])
    bc_types = dict(bc_types or {})
    unknown = set(bc_types) - set(families)
    if unknown:
        raise WriteError(f"bc_types names families the mesh does not have: {sorted(unknown)}; "
                         f"its families are {families}")
    if units is not None:
        check_choice("units", units, LENGTH_UNITS)
    for fam, kind in bc_types.items():
        check_choice(f"bc_types[{fam!r}]", kind, BC_TYPES)
    thickness = structure.size if thickness is None else float(thickness)
    if not thickness > 0:
        raise WriteError(f"thickness must be positive, got {thickness!r}")
    with atomic_path(path, "CGNS file") as tmp:
        with h5py.File(tmp, "w", libver=("earliest", "v110")) as f:
            tree = _Tree()
            # the root as the CGNS library writes it: no flags, a null-ended format
            for key, value, size in (("label", "Root Node of HDF5 File", 33), ("name", "HDF5 MotherNode", 33),
                                     ("type", "MT", 3)):
                f.attrs.create(key, _text(value, size))
            f.create_dataset(" format", data=np.frombuffer(b"IEEE_LITTLE_32\0", dtype=np.int8))
            version = "HDF5 Version " + ".".join(map(str, h5py.version.hdf5_version_tuple[:3]))
            f.create_dataset(" hdf5version", data=np.frombuffer(version.encode().ljust(33, b"\0"), dtype=np.int8))
            tree.node(f, "CGNSLibraryVersion", "CGNSLibraryVersion_t", np.array([CGNS_VERSION], dtype=np.float32))
            base = tree.node(f, base_name, "CGNSBase_t", np.array([dimension, dimension], dtype=np.int32))
            if units is not None:
                tree.node(base, "DataClass", "DataClass_t", "Dimensional")
                names = ["Kilogram", units, "Second", "Kelvin", "Radian"]
                table = np.frombuffer("".join(n.ljust(32) for n in names).encode(), dtype=np.int8).reshape(5, 32)
                tree.node(base, "DimensionalUnits", "DimensionalUnits_t", table.T)
            for z in range(len(structure.zones)):
                _write_zone(tree, base, structure, z, dimension, thickness, units)
            for fam in families:
                node = tree.node(base, fam, "Family_t")
                default = "BCSymmetryPlane" if fam in ("front", "back") else "UserDefined"
                tree.node(node, "FamilyBC", "FamilyBC_t", bc_types.get(fam, default))


def _write_zone(tree, base, structure, z: int, dimension: int, thickness: float, units) -> None:
    zone = structure.zones[z]
    ni, nj = zone.shape
    vertices = [ni + 1, nj + 1] + ([2] if dimension == 3 else [])
    cells = [ni, nj] + ([1] if dimension == 3 else [])
    size = np.array([vertices, cells, [0] * dimension], dtype=np.int32).T  # (IndexDimension, 3)
    node = tree.node(base, zone.name, "Zone_t", size)
    tree.node(node, "ZoneType", "ZoneType_t", "Structured")
    coords = tree.node(node, "GridCoordinates", "GridCoordinates_t")
    xy = structure.points[zone.nodes]  # [i, j, 2]
    comps = {"CoordinateX": xy[..., 0], "CoordinateY": xy[..., 1]}
    if dimension == 3:
        comps = {k: np.stack([v, v], axis=2) for k, v in comps.items()}
        comps["CoordinateZ"] = np.concatenate([np.zeros(xy.shape[:2] + (1,)), np.full(xy.shape[:2] + (1,), thickness)],
                                              axis=2)
    for name, values in comps.items():
        array = tree.node(coords, name, "DataArray_t", np.asarray(values, dtype=np.float64))
        if units is not None:
            tree.node(array, "DimensionalExponents", "DimensionalExponents_t",
                      np.array([0, 1, 0, 0, 0], dtype=np.float64))
    own = [i for i in structure.interfaces if i.zone == z]
    if own:
        conn = tree.node(node, "ZoneGridConnectivity", "ZoneGridConnectivity_t")
        for k, itf in enumerate(own):
            donor = structure.zones[itf.donor]
            g = tree.node(conn, f"{itf.side.name}{k}_{donor.name}"[:32], "GridConnectivity1to1_t", donor.name)
            tree.node(g, "Transform", "\"int[IndexDimension]\"",
                      _transform(itf.side, itf.donor_side, itf.reversed, dimension))
            tree.node(g, "PointRange", "IndexRange_t",
                      _point_range(*_range3(structure, z, itf.side, itf.start, itf.stop, dimension)))
            tree.node(g, "PointRangeDonor", "IndexRange_t",
                      _point_range(*_range3(structure, itf.donor, itf.donor_side, itf.donor_start, itf.donor_stop,
                                            dimension)))
    bcs = tree.node(node, "ZoneBC", "ZoneBC_t")
    for k, patch in enumerate(p for p in structure.patches if p.zone == z):
        g = tree.node(bcs, f"{patch.family}_{patch.side.name}{k}"[:32], "BC_t", "FamilySpecified")
        tree.node(g, "PointRange", "IndexRange_t",
                  _point_range(*_range3(structure, z, patch.side, patch.start, patch.stop, dimension)))
        tree.node(g, "FamilyName", "FamilyName_t", patch.family)
    if dimension == 3:
        for fam, k in (("front", 0), ("back", 1)):
            g = tree.node(bcs, fam, "BC_t", "FamilySpecified")
            tree.node(g, "PointRange", "IndexRange_t", _point_range([0, 0, k], [ni, nj, k]))
            tree.node(g, "FamilyName", "FamilyName_t", fam)
