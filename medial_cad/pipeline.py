"""The driver users call: ``partition(face)`` chains the stages.

Each stage is a function returning an immutable value; the result holds them
all (later stages add the decomposition and the mesh).
"""

from __future__ import annotations

import dataclasses
import functools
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
    source : the face as given (OCC results come back in its flavour)
    four_sided : bool — ``faces`` are cut further into four-sided faces by
        the blocks' midpoint-subdivision lines

    Stage 4 and the write-back run on first use of ``decomposition``,
    ``blocks``, ``split_edges`` or ``faces`` (their times join
    ``timings_ms``).
    """

    boundary: Boundary
    medial_axis: MedialAxis
    singularities: Singularities
    timings_ms: dict
    source: object = dataclasses.field(default=None, repr=False)
    four_sided: bool = False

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

    @functools.cached_property
    def decomposition(self):
        """Stage 4, computed once: :meth:`decompose` with the default strictness."""
        t = time.perf_counter()
        result = self.decompose()
        self.timings_ms["decomposition"] = 1e3 * (time.perf_counter() - t)
        return result

    @property
    def blocks(self) -> tuple:
        """The decomposition's blocks (:class:`~medial_cad.core.blocks.Block`)."""
        return self.decomposition.blocks

    def mesh(self, size: float | None = None, counts: dict | None = None, **kwargs):
        """Stages 5–6: the block-structured :class:`~medial_cad.QuadMesh` of
        :attr:`decomposition` (see :func:`medial_cad.mesh`; its time joins
        ``timings_ms`` as ``"mesh"``)."""
        from .meshing.quad_mesh import mesh_decomposition

        decomposition = self.decomposition
        t = time.perf_counter()
        result = mesh_decomposition(decomposition, size=size, counts=counts, **kwargs)
        self.timings_ms["mesh"] = 1e3 * (time.perf_counter() - t)
        return result

    @functools.cached_property
    def cad(self):
        """The write-back in OCC (:class:`medial_cad.cad.writeback.WriteBack`, TopoDS shapes)."""
        from .cad.writeback import write_back

        occ = self.source if self.source is not None and _is_occ(self.source) else None
        decomposition = self.decomposition
        t = time.perf_counter()
        result = write_back(decomposition, occ, four_sided=self.four_sided)
        self.timings_ms["writeback"] = 1e3 * (time.perf_counter() - t)
        return result

    @property
    def split_edges(self) -> list:
        """The splits as OCC edges (straight lines; ends on the face's edges), in
        the input's flavour: build123d ``Edge``, cadquery ``Edge`` or ``TopoDS_Edge``
        (the last for shapely, built-in and Boundary inputs); with ``four_sided``
        the template subdivision lines follow the splits."""
        return self._flavoured(self.cad.split_edges + self.cad.subdivision_edges)

    @property
    def faces(self) -> list:
        """The partitioned faces (one per block, or per sub-block when
        ``four_sided``), made by ``BRepAlgoAPI_Splitter``, in the input's flavour."""
        return self._flavoured(self.cad.faces)

    def _flavoured(self, shapes) -> list:
        from .cad.writeback import flavour_of, in_flavour

        flavour = flavour_of(self.source)
        return [in_flavour(s, flavour) for s in shapes]


def _is_occ(obj) -> bool:
    shape = getattr(obj, "wrapped", obj)
    return type(shape).__module__.split(".")[0] == "OCP"


def partition(face, spacing: float | None = None, options: Options | None = None,
              four_sided: bool = False) -> Partition:
    """Partition a face: a shapely Polygon, a ``TopoDS_Face``, a build123d or
    cadquery ``Face``, or a :class:`Boundary`.

    Parameters
    ----------
    spacing : float, optional
        Largest boundary sample spacing (absolute); default 1 % of the
        bounding-box diagonal.
    options : Options, optional
    four_sided : bool
        Cut every block into four-sided faces in ``Partition.faces`` (see
        :class:`Partition`).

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
    return Partition(axis.boundary, axis, sing, timings, source=face, four_sided=four_sided)
