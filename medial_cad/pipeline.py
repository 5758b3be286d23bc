"""The driver users call: ``partition(face)`` chains the stages.

Each stage is a function returning an immutable value; the result holds them
all (later stages add the decomposition and the mesh).
"""

from __future__ import annotations

import dataclasses
import time

from .core.boundary import Boundary
from .core.medial import MedialAxis, medial_axis
from .core.singularities import Singularities, locate_singularities
from .options import DEFAULT_OPTIONS, Options

__all__ = ["Partition", "partition"]


@dataclasses.dataclass(frozen=True, eq=False)
class Partition:
    """What :func:`partition` found for one face.

    Attributes
    ----------
    boundary : Boundary — stage 1 (as refined for the triangulation)
    medial_axis : MedialAxis — stage 2
    singularities : Singularities — stage 3
    timings_ms : dict — wall time of each stage in milliseconds
    """

    boundary: Boundary
    medial_axis: MedialAxis
    singularities: Singularities
    timings_ms: dict

    @property
    def index_sum(self) -> int:
        """Σ k over the singularities."""
        return self.singularities.index_sum

    @property
    def expected_index_sum(self) -> int:
        """Σ_corners (2 − n_c) − 4χ (the index theorem)."""
        return self.singularities.expected_index_sum

    def decompose(self, strict: bool | None = None):
        """Stage 4 (in progress): the blocks, see :func:`medial_cad.decompose`."""
        from .core.decompose import decompose

        return decompose(self.singularities, strict=strict)


def partition(face, spacing: float | None = None, options: Options | None = None) -> Partition:
    """Partition a face: a shapely Polygon, a ``TopoDS_Face``, a build123d or
    cadquery ``Face``, or a :class:`Boundary`.

    Parameters
    ----------
    spacing : float, optional
        Largest boundary sample spacing (absolute); default 1 % of the
        bounding-box diagonal.
    options : Options, optional

    Examples
    --------
    >>> import shapely, medial_cad
    >>> result = medial_cad.partition(shapely.Polygon([(0, 0), (2, 0), (1, 3 ** 0.5)]))
    >>> result.singularities.types.tolist(), result.expected_index_sum
    ([-1], -1)
    """
    from . import as_boundary

    options = options or DEFAULT_OPTIONS
    timings = {}
    t = time.perf_counter()
    boundary = as_boundary(face, spacing=spacing, options=options)
    timings["boundary"] = 1e3 * (time.perf_counter() - t)
    t = time.perf_counter()
    axis = medial_axis(boundary, options)
    timings["medial_axis"] = 1e3 * (time.perf_counter() - t)
    t = time.perf_counter()
    sing = locate_singularities(axis, strict=options.strict)
    timings["singularities"] = 1e3 * (time.perf_counter() - t)
    return Partition(axis.boundary, axis, sing, timings)
