"""``medial_cad.mesh``: face (or partition, or decomposition) to quad mesh."""

from __future__ import annotations

from .quad_mesh import DEFAULT_SAGITTA, QuadMesh, mesh_decomposition

__all__ = ["mesh"]


def mesh(face, size: float | None = None, counts: dict | None = None, smoothing: int = 30,
         sagitta: float = DEFAULT_SAGITTA, options=None) -> QuadMesh:
    """Block-structured quad mesh of a face.

    Parameters
    ----------
    face : a :class:`~medial_cad.Decomposition`, a :class:`~medial_cad.Partition`,
        or any face :func:`medial_cad.partition` takes (shapely Polygon, OCC
        face, ``shapes.Shape``, :class:`~medial_cad.Boundary`)
    size : float, optional — target element size h (absolute); default 1/40
        of the bounding-box diagonal
    counts : dict, optional — boundary curve index -> intervals on it
    smoothing : int — smoothing effort (see :func:`~.quad_mesh.mesh_decomposition`;
        0 for plain transfinite interpolation)
    sagitta : float — curvature sizing: boundary chords stay within
        ``sagitta`` × h of the curves
    options : Options, optional — for a face that still has to be partitioned

    Returns
    -------
    QuadMesh

    Raises
    ------
    MeshingError
        the decomposition has a block no template meshes;
    IntervalAssignmentError
        the fixed ``counts`` cannot all hold.
    """
    from ..core.decompose import Decomposition
    from ..pipeline import Partition, partition

    if isinstance(face, Decomposition):
        decomposition = face
    else:
        result = face if isinstance(face, Partition) else partition(face, options=options)
        decomposition = result.decompose(strict=False)
    return mesh_decomposition(decomposition, size=size, counts=counts, smoothing=smoothing, sagitta=sagitta)
