"""medial_cad: medial-axis block decompositions of planar CAD faces.

The pipeline (see DESIGN in the README): :class:`Boundary` (stage 1) →
:func:`medial_axis` (stage 2) → singularities → decomposition → mesh.

>>> import medial_cad
>>> from medial_cad.core import shapes
>>> axis = medial_cad.medial_axis(shapes.rectangle(100, 25).boundary())
>>> len(axis.vertices), len(axis.edges)
(6, 5)
"""

from .core.boundary import Boundary, Corners, Frame
from .core.geometry import Arc, Curve, EllipticArc, Line, Nurbs
from .core.medial import Contacts, MedialAxis, MedialEdge, MedialVertex, VertexKind
from .core.medial import medial_axis as _medial_axis
from .core.blocks import Block, DecompositionError, Split
from .core.decompose import Decomposition, decompose
from .core.singularities import FlowField, Host, SingularityError, Singularities, locate_singularities
from .errors import (InvalidFaceError, MedialAxisError, MedialCadError, ReadError,
                     UnsupportedInputError, WriteError)
from .options import DEFAULT_OPTIONS, Options, TriangulationBackend

__version__ = "0.1.0"

from .pipeline import Partition, partition  # noqa: E402  (needs as_boundary below at call time)
from .meshing import (IntervalAssignmentError, MeshingError, MeshQuality, QuadMesh,  # noqa: E402
                      SubBlock, mesh, quality)

__all__ = [
    "Boundary", "Corners", "Frame",
    "Curve", "Line", "Arc", "EllipticArc", "Nurbs",
    "MedialAxis", "MedialEdge", "MedialVertex", "Contacts", "VertexKind",
    "medial_axis", "as_boundary",
    "Singularities", "FlowField", "Host", "SingularityError", "locate_singularities",
    "Partition", "partition",
    "Decomposition", "decompose", "Block", "Split", "DecompositionError",
    "mesh", "quality", "QuadMesh", "SubBlock", "MeshQuality", "MeshingError", "IntervalAssignmentError",
    "Options", "TriangulationBackend", "DEFAULT_OPTIONS",
    "MedialCadError", "InvalidFaceError", "UnsupportedInputError", "MedialAxisError",
    "ReadError", "WriteError",
]


def as_boundary(face, spacing: float | None = None, options: Options = DEFAULT_OPTIONS) -> Boundary:
    """A :class:`Boundary` from a Boundary, a built-in ``shapes.Shape``, a
    shapely Polygon or an OCC face (``TopoDS_Face``, build123d ``Face``,
    cadquery ``Face``)."""
    if isinstance(face, Boundary):
        return face
    from .core.shapes import Shape

    if isinstance(face, Shape):
        return face.boundary(spacing=spacing, options=options)
    try:
        import shapely

        if isinstance(face, shapely.Polygon):
            return Boundary.from_polygon(face, spacing=spacing, options=options)
    except ImportError:  # pragma: no cover - shapely is a core dependency
        pass
    return Boundary.from_face(face, spacing=spacing, options=options)


def medial_axis(face, options: Options | None = None) -> MedialAxis:
    """The medial axis of a face (a :class:`Boundary`, shapely Polygon or OCC face).

    See :func:`medial_cad.core.medial.medial_axis` for the method.
    """
    boundary = as_boundary(face, options=options or DEFAULT_OPTIONS)
    return _medial_axis(boundary, options)
