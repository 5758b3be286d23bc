"""The parametric partition feature and :func:`make_partition` (headless).

A ``Part::FeaturePython`` whose proxy, on every recompute, reads the linked
base object's faces, runs :func:`medial_cad.partition` on each through
:mod:`medial_cad.cad.freecad_part` and stores the cut shape: the faces of a
planar object become one face per block (a compound, ordered by block); a
solid or shell stays one, with the selected faces cut into blocks. Child
overlays (``Part::FeaturePython`` too) show the medial axis and the
singularities of the same result.
"""

from __future__ import annotations

import FreeCAD as App

from .paths import ICONS, dependency_problem

__all__ = ["PartitionError", "make_partition", "resolve_faces", "PartitionFeature", "OverlayFeature",
           "is_partition"]

PARTITION_TYPE = "MedialCad::Partition"
OVERLAY_TYPE = "MedialCad::Overlay"
ICON = f"{ICONS}/PartitionFace.svg"


class PartitionError(ValueError):
    """What is wrong with the user's input, in words meant for them."""


def resolve_faces(obj, face_names=()) -> list:
    """``[(name, Part.Face), ...]``: the planar faces ``face_names`` of
    ``obj`` (all its faces when empty). Raises :class:`PartitionError` for
    anything else (no object, no shape, an edge or vertex, a curved face)."""
    from medial_cad.cad.freecad_part import plane_frame
    from medial_cad.errors import InvalidFaceError

    hint = "select one or more planar faces of a Part object, or a planar object such as a face made from a sketch"
    if obj is None:
        raise PartitionError(f"Nothing selected: {hint}.")
    shape = getattr(obj, "Shape", None)
    if shape is None or shape.isNull():
        raise PartitionError(f"{obj.Label} has no shape: {hint}.")
    names = list(face_names) or [f"Face{i + 1}" for i in range(len(shape.Faces))]
    if not names:
        raise PartitionError(f"{obj.Label} has no faces: {hint}.")
    out = []
    for name in names:
        if not (name.startswith("Face") and name[4:].isdigit()):
            raise PartitionError(f"{obj.Label}.{name} is not a face: {hint}.")
        index = int(name[4:]) - 1
        if not 0 <= index < len(shape.Faces):
            raise PartitionError(f"{obj.Label} has no {name}.")
        face = shape.Faces[index]
        try:
            plane_frame(face)
        except InvalidFaceError:
            raise PartitionError(f"{obj.Label}.{name} is not planar: medial_cad partitions planar faces only.") \
                from None
        out.append((name, face))
    return out


def _partition_face(face, size: float, four_sided: bool):
    """One face through the core: ``(partition, edges, problems)``."""
    import medial_cad
    from medial_cad.cad.freecad_part import boundary_of, split_edges

    boundary = boundary_of(face, spacing=size if size > 0 else None)
    result = medial_cad.partition(boundary, four_sided=four_sided)
    decomposition = result.decomposition
    edges, problems = split_edges(decomposition, face, four_sided)
    return result, edges, list(decomposition.problems) + problems


def _set_read_only(obj, names):
    for name in names:
        obj.setEditorMode(name, 1)


class PartitionFeature:
    """Proxy of the partition feature (see the module docstring)."""

    def __init__(self, obj):
        obj.Proxy = self
        self.Type = PARTITION_TYPE
        self.setup(obj)

    def setup(self, obj):
        def add(kind, name, group, doc):
            if name not in obj.PropertiesList:
                obj.addProperty(kind, name, group, doc)

        add("App::PropertyLinkSub", "Base", "Partition", "The object and the planar faces to partition")
        add("App::PropertyLength", "Size", "Partition",
            "Target size: the largest boundary sample spacing (0: 1 % of each face's diagonal)")
        add("App::PropertyBool", "FourSided", "Partition",
            "Cut every block into four-sided faces by its midpoint-subdivision lines")
        add("App::PropertyInteger", "BlockCount", "Result", "Number of blocks over all partitioned faces")
        add("App::PropertyIntegerList", "FaceBlocks", "Result",
            "For every face of Shape, the block it belongs to (-1: a face not partitioned)")
        add("App::PropertyBool", "Valid", "Result", "Every block can be meshed by a template")
        add("App::PropertyStringList", "Problems", "Result", "Why blocks cannot be meshed, one line each")
        _set_read_only(obj, ["BlockCount", "FaceBlocks", "Valid", "Problems"])

    def onDocumentRestored(self, obj):
        self.Type = PARTITION_TYPE
        self.setup(obj)

    def partitions(self, obj) -> list:
        """``[(face name, Partition), ...]`` of the last recompute (computed
        afresh after a document is reopened)."""
        if getattr(self, "_partitions", None) is None:
            self._compute(obj)
        return self._partitions

    def _compute(self, obj):
        from medial_cad.cad.freecad_part import block_of_faces, split_faces

        base, names = obj.Base if obj.Base else (None, [])
        faces = resolve_faces(base, names)
        size = float(obj.Size.Value)
        runs = [_partition_face(face, size, obj.FourSided) for _, face in faces]
        shape = base.Shape
        cut = split_faces(shape, [f for _, f in faces], [edges for _, edges, _ in runs],
                          [r.boundary.frame for r, _, _ in runs])
        owner, offset = {}, 0  # face of the cut shape -> global block index
        for (result, _, _), pieces in zip(runs, cut.faces):
            blocks = block_of_faces(pieces, result.decomposition) if len(pieces) > 1 else [0] * len(pieces)
            for piece, block in sorted(zip(pieces, blocks), key=lambda pb: pb[1]):
                owner[piece.hashCode()] = (piece, offset + block)
            offset += len(result.decomposition.blocks)
        out = cut.shape
        if not shape.Solids and not shape.Shells:  # planar faces: one face per block, in block order
            import Part

            ordered = sorted(out.Faces, key=lambda f: owner.get(f.hashCode(), (f, offset))[1])
            out = Part.Compound(ordered)
        self._partitions = [(name, result) for (name, _), (result, _, _) in zip(faces, runs)]
        problems = [f"{name}: {p}" for (name, _), (_, _, probs) in zip(faces, runs) for p in probs]
        return out, [owner.get(f.hashCode(), (f, -1))[1] for f in out.Faces], offset, problems

    def execute(self, obj):
        from medial_cad.errors import MedialCadError

        self._partitions = None
        self.error = dependency_problem()
        if self.error:
            raise PartitionError(self.error)
        try:
            shape, face_blocks, blocks, problems = self._compute(obj)
        except (MedialCadError, PartitionError) as exc:
            self.error = f"{obj.Label}: {exc}"
            raise PartitionError(self.error) from exc
        obj.Shape = shape
        obj.BlockCount = blocks
        obj.Problems = problems
        obj.Valid = not problems
        obj.FaceBlocks = face_blocks
        for line in problems:
            App.Console.PrintWarning(f"{obj.Label}: {line}\n")

    def __getstate__(self):  # FreeCAD 0.20; dumps/loads from 0.21 on
        return {"Type": self.Type}

    def __setstate__(self, state):
        self.Type = state.get("Type", PARTITION_TYPE) if state else PARTITION_TYPE

    dumps, loads = __getstate__, __setstate__


class OverlayFeature:
    """Proxy of a child showing the medial axis (``Kind = "MedialAxis"``:
    polylines) or the singularities (``"Singularities"``: vertices, types k
    in ``Types``) of its partition feature ``Source``."""

    def __init__(self, obj, source, kind: str):
        obj.Proxy = self
        self.Type = OVERLAY_TYPE
        obj.addProperty("App::PropertyLink", "Source", "Overlay", "The partition feature shown")
        obj.addProperty("App::PropertyString", "Kind", "Overlay", "MedialAxis or Singularities")
        obj.addProperty("App::PropertyIntegerList", "Types", "Overlay",
                        "Singularity types k (quads at the vertex - 4), one per vertex of Shape")
        _set_read_only(obj, ["Kind", "Types"])
        obj.Source, obj.Kind = source, kind

    def execute(self, obj):
        import numpy as np
        import Part

        shapes, types = [], []
        for _, result in obj.Source.Proxy.partitions(obj.Source):
            frame = result.boundary.frame
            if obj.Kind == "MedialAxis":
                for edge in result.medial_axis.edges:
                    pts = frame.to_3d(edge.points)
                    keep = np.r_[True, np.linalg.norm(np.diff(pts, axis=0), axis=1) > 0]
                    if keep.sum() >= 2:
                        shapes.append(Part.makePolygon([App.Vector(*p) for p in pts[keep]]))
            else:
                sing = result.singularities
                for p, k in zip(frame.to_3d(sing.positions.reshape(-1, 2)), sing.types):
                    shapes.append(Part.Vertex(App.Vector(*p)))
                    types.append(int(k))
        obj.Shape = Part.Compound(shapes)
        obj.Types = types

    def __getstate__(self):
        return {"Type": self.Type}

    def __setstate__(self, state):
        self.Type = state.get("Type", OVERLAY_TYPE) if state else OVERLAY_TYPE

    dumps, loads = __getstate__, __setstate__


def is_partition(obj) -> bool:
    return getattr(getattr(obj, "Proxy", None), "Type", None) == PARTITION_TYPE


def _error_of(obj) -> str:
    error = getattr(obj.Proxy, "error", None)
    return error or f"{obj.Label} failed to recompute ({', '.join(obj.State)}); see the report view"


def make_partition(doc, obj, face_names=(), size: float | None = None, four_sided: bool = False,
                   medial_axis: bool = False, singularities: bool = False, name: str = "Partition"):
    """Partition planar faces of ``obj`` into blocks, in one undo step.

    Parameters
    ----------
    doc : App.Document
    obj : a document object with a Shape (a Part object, a face from a sketch, ...)
    face_names : names of planar faces of ``obj`` (``"Face2"``, ...); empty: all its faces
    size : target size (largest boundary sample spacing, mm); None: automatic
    four_sided : cut every block into four-sided faces
    medial_axis, singularities : add child objects showing them

    Returns the feature (``Part::FeaturePython``; its ``BlockCount``,
    ``FaceBlocks``, ``Valid`` and ``Problems`` describe the result). Raises
    :class:`PartitionError`, leaving the document as it was, when the input
    is not planar faces or the partition fails.
    """
    problem = dependency_problem()
    if problem:
        raise PartitionError(problem)
    faces = resolve_faces(obj, face_names)  # checked before anything changes
    before = {o.Name for o in doc.Objects}
    doc.openTransaction("Partition face")
    try:
        feature = doc.addObject("Part::FeaturePython", name)
        PartitionFeature(feature)
        feature.Base = (obj, list(face_names))
        feature.Size = float(size or 0.0)
        feature.FourSided = bool(four_sided)
        overlays = []
        for wanted, kind in ((medial_axis, "MedialAxis"), (singularities, "Singularities")):
            if wanted:
                child = doc.addObject("Part::FeaturePython", f"{feature.Name}_{kind}")
                OverlayFeature(child, feature, kind)
                overlays.append(child)
        if App.GuiUp:
            from . import viewproviders

            viewproviders.attach(feature, overlays)
        doc.recompute()
        failed = [o for o in [feature, *overlays] if "Invalid" in o.State or "Touched" in o.State]
        if failed:
            raise PartitionError(_error_of(failed[0]))
        obj.Visibility = False
    except Exception:
        doc.abortTransaction()
        for extra in [o.Name for o in doc.Objects if o.Name not in before]:
            doc.removeObject(extra)  # undo disabled (UndoMode 0): remove by hand
        raise
    doc.commitTransaction()
    App.Console.PrintMessage(f"{feature.Label}: {len(faces)} face(s) into {feature.BlockCount} blocks\n")
    return feature
