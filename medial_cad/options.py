"""All tolerances and choices in one frozen value.

Lengths marked *relative* are fractions of the face's bounding-box diagonal.
"""

from __future__ import annotations

import dataclasses
import enum
import math

__all__ = ["Options", "TriangulationBackend", "DEFAULT_OPTIONS"]


class TriangulationBackend(str, enum.Enum):
    """Which Delaunay triangulator builds the medial axis.

    ``SCIPY``
        Qhull through :mod:`scipy.spatial` (permissive licence, the default).
        Qhull is unconstrained, so boundary segments missing from the
        triangulation are split until every one is present: the result is a
        *conforming* Delaunay triangulation, whose interior circumcentres
        approximate the medial axis exactly as a constrained one does.
    ``TRIANGLE``
        Shewchuk's Triangle through the ``triangle`` package (optional extra
        ``fast``; free for non-commercial use only), constrained and about
        ten times faster on large inputs.
    """

    SCIPY = "scipy"
    TRIANGLE = "triangle"


@dataclasses.dataclass(frozen=True)
class Options:
    """Tolerances and choices shared by every stage.

    Parameters
    ----------
    spacing : float
        Largest boundary sample spacing, *relative* to the bounding-box
        diagonal. ``Boundary.from_*(spacing=...)`` overrides it with an
        absolute length.
    max_turn : float
        Largest tangent turn (radians) between two boundary samples; sets the
        sampling density on curves (spacing <= radius of curvature * max_turn).
    feature_fraction : float
        Samples are at most this fraction of the local feature size apart,
        the local feature size being the distance across the face to a part
        of the boundary that is not a neighbour along it (half the width of a
        slot, a gap, a thin wall).
    min_spacing : float
        Floor of the sample spacing, *relative*.
    corner_tolerance : float
        Tangent turns below this (radians) are smooth joins, not corners.
    closure_tolerance : float
        Largest gap, *relative*, between the end of one edge and the start of
        the next in a closed wire.
    contact_tolerance : float
        Relative excess of boundary length over circle-arc length below which
        two points on an inscribed circle belong to the same contact (finite
        contact along an arc, or the tip of a curvature contact).
    merge_tolerance : float
        Medial vertices joined by an edge shorter than this fraction of their
        radius are one vertex (four or more touching entities, as at the
        centre of a square or a regular hexagon).
    backend : TriangulationBackend
        Triangulator used by :func:`medial_cad.medial_axis`.
    singularity_merge : float
        Singularities closer than this fraction of their local medial radius
        are kept in one block by the decomposition (the paper's §4 threshold;
        a close ± pair then meshes as a regular grid).
    o_grid_core : float
        Where the valence-3 nodes of an O-grid (a disc's centre, a
        semicircular end, a fillet) sit, as a fraction of the arc's radius
        from its centre, in (0, 1): larger makes a bigger core and a thinner
        ring round it (0.7: the best worst quad on a disc, a stadium and a
        filleted plate of those tried; lower it to leave room for a boundary
        layer).
    strict : bool
        When true every stage checks its own invariants and raises instead of
        returning a bad result. On in the test suite.
    """

    spacing: float = 1.0 / 100.0
    max_turn: float = math.radians(5.0)
    feature_fraction: float = 0.5
    min_spacing: float = 1e-5
    corner_tolerance: float = math.radians(1.0)
    closure_tolerance: float = 1e-7
    contact_tolerance: float = 1e-6
    merge_tolerance: float = 1e-6
    backend: TriangulationBackend = TriangulationBackend.SCIPY
    singularity_merge: float = 0.25
    o_grid_core: float = 0.7
    strict: bool = False

    def __post_init__(self) -> None:
        from .errors import MedialCadError

        positive = ("spacing", "max_turn", "feature_fraction", "min_spacing",
                    "closure_tolerance", "contact_tolerance", "merge_tolerance", "singularity_merge")
        for name in positive:
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise MedialCadError(f"option {name} must be a positive finite number, got {value!r}")
        if not 0 < self.o_grid_core < 1:
            raise MedialCadError(f"option o_grid_core must be in (0, 1), got {self.o_grid_core!r}")
        if not 0 <= self.corner_tolerance < math.pi / 2:
            raise MedialCadError("option corner_tolerance must be in [0, pi/2) radians")
        if self.min_spacing > self.spacing:
            raise MedialCadError("option min_spacing must not exceed spacing")
        object.__setattr__(self, "backend", TriangulationBackend(self.backend))

    def replace(self, **changes) -> "Options":
        """A copy with some fields changed."""
        return dataclasses.replace(self, **changes)


DEFAULT_OPTIONS = Options()
