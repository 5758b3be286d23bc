"""STEP in, STEP out, and partitioning the planar faces of a shape in place.

Faces are numbered from 1 in ``TopExp::MapShapes`` order (FreeCAD's
``Face1``, ``Face2``, ...). A partitioned face's blocks are named
``face<i>_block<j>`` (``face<i>_block<j>_<k>`` for the four-sided pieces of
block j: sub-block k − 1 of its meshing template, ``SubBlock.part``) on
their ``ADVANCED_FACE`` entities in the STEP file.
"""

from __future__ import annotations

import contextlib
import dataclasses
import os
import time

from ..errors import InvalidFaceError, ReadError, WriteError
from ..files import atomic_path
from .occ import _ocp

__all__ = ["read_step", "write_step", "shape_faces", "is_planar", "partition_shape", "ShapePartition"]


@contextlib.contextmanager
def _quiet():
    """Silence OCCT's transfer statistics on stdout."""
    from OCP.Message import Message, Message_Gravity

    printers = list(Message.DefaultMessenger_s().Printers())
    levels = [p.GetTraceLevel() for p in printers]
    for p in printers:
        p.SetTraceLevel(Message_Gravity.Message_Fail)
    try:
        yield
    finally:
        for p, level in zip(printers, levels):
            p.SetTraceLevel(level)


def _name_products(model) -> None:
    """Name the PRODUCT entities after their order in the file (OCC's
    default names count the writes made in the process, so a second write
    of the same shape would differ)."""
    from OCP.TCollection import TCollection_HAsciiString

    products = [model.Value(i) for i in range(1, model.NbEntities() + 1)]
    products = [e for e in products if type(e).__name__ == "StepBasic_Product"]
    for k, product in enumerate(products, 1):
        name = TCollection_HAsciiString("medial_cad" if len(products) == 1 else f"medial_cad {k}")
        product.SetName(name)
        product.SetId(name)


def shape_faces(shape) -> list:
    """The faces of a shape, in ``TopExp::MapShapes`` order (face i is ``[i - 1]``)."""
    from OCP.TopAbs import TopAbs_FACE
    from OCP.TopExp import TopExp
    from OCP.TopTools import TopTools_IndexedMapOfShape
    from OCP.TopoDS import TopoDS

    face_map = TopTools_IndexedMapOfShape()
    TopExp.MapShapes_s(getattr(shape, "wrapped", shape), TopAbs_FACE, face_map)
    return [TopoDS.Face_s(face_map.FindKey(i)) for i in range(1, face_map.Extent() + 1)]


def is_planar(face) -> bool:
    from .occ import _plane_frame

    try:
        _plane_frame(face)
    except InvalidFaceError:
        return False
    return True


def _check_step_text(path: str) -> None:
    try:
        size = os.path.getsize(path)
        with open(path, "rb") as fh:
            head = fh.read(256)
            fh.seek(max(0, size - 4096))
            tail = fh.read()
    except FileNotFoundError:
        raise ReadError(f"{path}: no such file") from None
    except IsADirectoryError:
        raise ReadError(f"{path} is a folder, not a STEP file") from None
    except OSError as exc:
        raise ReadError(f"cannot read {path}: {exc.strerror or exc}") from None
    if size == 0:
        raise ReadError(f"{path} is empty")
    if b"ISO-10303-21" not in head.lstrip()[:32]:
        raise ReadError(f"{path} is not a STEP file (no ISO-10303-21 header)")
    if b"END-ISO-10303-21" not in tail:
        raise ReadError(f"{path} is truncated (no END-ISO-10303-21 line)")


#: largest coordinate read_step accepts (OCC's Precision::Infinite is 2e100)
MAX_COORDINATE = 1e100


def _check_points(model, path: str) -> None:
    """ReadError for a point with a NaN, infinite or huge coordinate (OCC's
    transfer would hang on a NaN, or fail without saying why)."""
    import math

    for i in range(1, model.NbEntities() + 1):
        entity = model.Value(i)
        if type(entity).__name__ != "StepGeom_CartesianPoint":
            continue
        xyz = [entity.CoordinatesValue(k) for k in range(1, entity.NbCoordinates() + 1)]
        if not all(math.isfinite(v) and abs(v) <= MAX_COORDINATE for v in xyz):
            raise ReadError(f"{path}: entity {i} (a CARTESIAN_POINT) has coordinates {xyz}: "
                            f"not finite or beyond ±{MAX_COORDINATE:g}")


def read_step(path, with_names: bool = False):
    """Read a STEP file.

    Returns the shape (a ``TopoDS_Shape``), or ``(shape, names)`` with
    ``with_names``, ``names[i]`` being the STEP name of face ``i + 1`` (``''``
    when unnamed). Raises :class:`~medial_cad.errors.ReadError` for a file
    that is missing, empty, not STEP, truncated, unreadable or without faces.
    """
    _ocp()
    from OCP.IFSelect import IFSelect_RetDone
    from OCP.STEPControl import STEPControl_Reader

    path = os.fspath(path)
    _check_step_text(path)
    reader = STEPControl_Reader()
    with _quiet():
        status = reader.ReadFile(path)
        if status != IFSelect_RetDone:
            raise ReadError(f"{path} is not a readable STEP file ({status.name})")
        _check_points(reader.StepModel(), path)
        if reader.TransferRoots() == 0 or reader.OneShape().IsNull():
            raise ReadError(f"{path} holds no shape OCC can read")
    shape = reader.OneShape()
    faces = shape_faces(shape)
    if not faces:
        raise ReadError(f"{path} holds no faces (only edges or points?)")
    if not with_names:
        return shape
    tr = reader.WS().TransferReader()
    names = []
    for f in faces:
        entity = tr.EntityFromShapeResult(f, -1)  # -1: any match (faces of a compound too)
        name = entity.Name() if entity is not None and hasattr(entity, "Name") else None
        names.append(name.ToCString() if name is not None else "")
    return shape, names


def write_step(shape, path, names=(), timestamp: str | None = None) -> None:
    """Write ``shape`` to a STEP file atomically (a temporary file in the same
    folder renamed over ``path``). ``names`` holds ``(face, name)`` pairs
    given to the faces' ``ADVANCED_FACE`` entities. ``timestamp`` (ISO 8601)
    goes in the header's ``FILE_NAME``, default the time of writing: with a
    fixed one the same shape always gives the same bytes."""
    _ocp()
    from OCP.APIHeaderSection import APIHeaderSection_MakeHeader
    from OCP.IFSelect import IFSelect_RetDone
    from OCP.STEPConstruct import STEPConstruct
    from OCP.STEPControl import STEPControl_AsIs, STEPControl_Writer
    from OCP.TCollection import TCollection_HAsciiString
    from OCP.TopLoc import TopLoc_Location

    path = os.fspath(path)
    writer = STEPControl_Writer()
    with _quiet():
        if writer.Transfer(getattr(shape, "wrapped", shape), STEPControl_AsIs) != IFSelect_RetDone:
            raise WriteError(f"OCC could not translate the shape to STEP for {path}")
        finder = writer.WS().TransferWriter().FinderProcess()
        for face, name in names:
            entity = STEPConstruct.FindEntity_s(finder, face, TopLoc_Location())
            if entity is not None:
                entity.SetName(TCollection_HAsciiString(name))
        _name_products(writer.Model())
        if timestamp is not None:
            APIHeaderSection_MakeHeader(writer.Model()).SetTimeStamp(TCollection_HAsciiString(str(timestamp)))
        with atomic_path(path, "STEP file") as tmp:
            if writer.Write(tmp) != IFSelect_RetDone:
                raise WriteError(f"OCC could not write {path}")


@dataclasses.dataclass(frozen=True, eq=False)
class ShapePartition:
    """A shape whose planar faces were partitioned in place.

    Attributes
    ----------
    shape : TopoDS_Shape — the new shape (one solid stays one solid)
    partitions : dict — face number (from 1) → its :class:`~medial_cad.Partition`
    block_faces : dict — face number → list of (block index, TopoDS_Face)
    names : list of (TopoDS_Face, str) — for :func:`write_step`
    problems : list of str — four-sided subdivisions that could not be made
    writeback_ms : float — time to make the edges and imprint them
    sub_blocks : dict — ``four_sided`` only: face number → list of
        (block, part, corners) aligned with ``block_faces``: the mesh
        sub-block each face is (``part`` as ``SubBlock.part``, -1 for a block
        left whole) and its four logical corners ((4, 2) in the face's frame,
        counter-clockwise; None when part is -1)
    layouts : dict — ``four_sided`` only: face number → the mesh's template
        :class:`~medial_cad.meshing.templates.Layout` the faces follow
    """

    shape: object
    partitions: dict
    block_faces: dict
    names: list
    problems: list
    writeback_ms: float
    sub_blocks: dict = dataclasses.field(default_factory=dict)
    layouts: dict = dataclasses.field(default_factory=dict)


def select_faces(shape, faces=None) -> list:
    """Face numbers to partition: ``faces`` checked (in range, planar), or every planar face."""
    all_faces = shape_faces(shape)
    if faces is None:
        chosen = [i for i, f in enumerate(all_faces, 1) if is_planar(f)]
        if not chosen:
            raise InvalidFaceError("the shape has no planar face to partition")
        return chosen
    chosen = []
    for i in faces:
        if not 1 <= int(i) <= len(all_faces):
            raise InvalidFaceError(f"face {i} is out of range: the shape has faces 1 to {len(all_faces)}")
        if not is_planar(all_faces[int(i) - 1]):
            raise InvalidFaceError(f"face {i} is not planar; medial_cad partitions planar faces only")
        if int(i) not in chosen:
            chosen.append(int(i))
    return chosen


def partition_shape(shape, faces=None, spacing=None, four_sided: bool = False, options=None) -> ShapePartition:
    """Partition planar faces of a shape in place.

    ``faces``: face numbers (from 1), default every planar face. All split
    edges are imprinted at once with ``BRepAlgoAPI_Splitter``, so faces of a
    solid stay sewn together and the solid stays one valid solid; faces with
    no split are kept (their edges may gain vertices where a neighbour's
    split ends on them).
    """
    from ..pipeline import partition
    from .subdivide import identify_pieces
    from .writeback import block_edges, imprint, ordered_by_block

    shape = getattr(shape, "wrapped", shape)
    all_faces = shape_faces(shape)
    chosen = select_faces(shape, faces)
    partitions, edges, problems, spent, layouts = {}, [], [], {}, {}
    for i in chosen:
        result = partition(all_faces[i - 1], spacing=spacing, options=options, four_sided=four_sided)
        decomposition = result.decomposition
        t = time.perf_counter()
        splits, subs, bad, layouts[i] = block_edges(decomposition, all_faces[i - 1], four_sided)
        spent[i] = time.perf_counter() - t
        edges += splits + subs
        problems += [f"face {i}: {p}" for p in bad]
        partitions[i] = result
    t = time.perf_counter()
    new_shape, faces_of = imprint(shape, edges)
    shared = (time.perf_counter() - t) / len(chosen)
    block_faces, names, sub_blocks = {}, [], {}
    for i in chosen:
        t = time.perf_counter()
        result = partitions[i]
        b = result.boundary
        pieces, owners = ordered_by_block(faces_of(all_faces[i - 1]), result.decomposition, b.frame)
        if layouts[i] is not None:
            found = identify_pieces(pieces, owners, layouts[i].layout, b.frame, b.diagonal)
            order = sorted(range(len(pieces)), key=lambda k: (owners[k], found[k][0]))
            pieces, owners, found = [pieces[k] for k in order], [owners[k] for k in order], [found[k] for k in order]
            sub_blocks[i] = [(blk, part, corners) for blk, (part, corners) in zip(owners, found)]
            problems += [f"face {i}: block {blk}: a face matches no sub-block of its template"
                         for blk, (part, _) in zip(owners, found) if part < 0 and blk in layouts[i].subdivided]
        block_faces[i] = list(zip(owners, pieces))
        for k, (blk, f) in enumerate(block_faces[i]):
            if layouts[i] is not None and blk in layouts[i].subdivided and sub_blocks[i][k][1] >= 0:
                suffix = f"_{sub_blocks[i][k][1] + 1}"
            else:
                suffix = f"_{owners[:k].count(blk) + 1}" if owners.count(blk) > 1 else ""
            names.append((f, f"face{i}_block{blk + 1}{suffix}"))
        spent[i] += shared + time.perf_counter() - t
        result.timings_ms["writeback"] = 1e3 * spent[i]
    return ShapePartition(new_shape, partitions, block_faces, names, problems, 1e3 * sum(spent.values()),
                          sub_blocks, {i: f.layout for i, f in layouts.items() if f is not None})
