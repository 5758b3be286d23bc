"""Stage 1: the boundary of a planar face as loops of samples.

A :class:`Boundary` holds the face's loops of curves (in a local 2-D frame)
and ordered samples on them. The outer loop runs counter-clockwise and holes
clockwise, so the face is always on the left of the direction of travel.

Sampling rule
-------------
Samples always sit on every curve's end points, then on each curve so that

1. no two consecutive samples are more than ``h`` apart along the curve
   (``h`` = the ``spacing`` argument, or ``Options.spacing`` × bounding-box
   diagonal),
2. the tangent turns by at most ``Options.max_turn`` between samples
   (``spacing <= radius of curvature × max_turn``), and
3. samples are at most ``Options.feature_fraction`` × the local feature size
   apart, where the local feature size at a sample is half the distance to
   the nearest sample that is *not* its neighbour along the boundary: on
   another loop, or on the same loop but more than twice as far away along
   the boundary as across. Pairs whose boundary path only rounds one convex
   corner are ignored (that is the corner's flare, which needs no
   resolution). Rule 3 is iterated until it holds everywhere, never below
   ``Options.min_spacing`` × diagonal. A 3 mm slot between two aerofoil
   elements thus gets samples every 0.75 mm or closer, whatever ``h`` is.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from typing import Sequence

import numpy as np

from ..errors import InvalidFaceError, UnsupportedInputError
from ..options import DEFAULT_OPTIONS, Options
from . import boundary_queries, boundary_samples, jit
from .curve_table import CurveTable
from .fastnum import grid
from .geometry import Curve, Line
from .frame import Frame
from .patterns import corner_pattern
from .sampling import initial_params, refine_to_features

__all__ = ["Boundary", "Corners", "Frame", "MAX_COORDINATE"]

#: largest coordinate accepted (squares and products of coordinates must stay finite)
MAX_COORDINATE = 1e100


@dataclasses.dataclass(frozen=True)
class Corners:
    """Boundary corners: samples where the tangent turns.

    Attributes
    ----------
    sample : (c,) int64
        Index of the corner's sample in the boundary arrays.
    position : (c, 2) float64
    angle : (c,) float64
        Interior angle θ_c in (0, 2π): below π convex, above π concave.
    convex : (c,) bool
    n_c : (c,) int64
        Corner pattern: the number of quads at the corner
        (:func:`medial_cad.core.patterns.corner_pattern`).
    """

    sample: np.ndarray
    position: np.ndarray
    angle: np.ndarray
    convex: np.ndarray
    n_c: np.ndarray

    def __len__(self) -> int:
        return len(self.sample)


@dataclasses.dataclass(frozen=True, eq=False)
class Boundary:
    """Loops of samples on a face's boundary curves.

    Attributes
    ----------
    curves : tuple of Curve
        Every boundary curve, oriented along its loop (face on the left).
    curve_loop : (E,) int64
        Loop of each curve; loop 0 is the outer loop.
    curve_ids : tuple
        For each curve, the id of its source entity (CAD edge index, or the
        polygon edge index).
    points, tangents : (n, 2) float64
        Sample positions and unit tangents (the outgoing one at corners).
    curve : (n,) int64
        Curve of each sample; ``param`` (n,) its parameter on that curve.
    loop : (n,) int64
    arclength : (n,) float64
        Exact arc length from the loop's first sample.
    loop_offsets : (L + 1,) int64
        Samples of loop ``i`` are ``loop_offsets[i]:loop_offsets[i+1]``.
    loop_lengths : (L,) float64
    corners : Corners
    frame : Frame
    spacing : float
        The largest spacing ``h`` (absolute) used.
    options : Options
    """

    curves: tuple
    curve_loop: np.ndarray
    curve_ids: tuple
    points: np.ndarray
    tangents: np.ndarray
    curve: np.ndarray
    param: np.ndarray
    loop: np.ndarray
    arclength: np.ndarray
    loop_offsets: np.ndarray
    loop_lengths: np.ndarray
    corners: Corners
    frame: Frame
    spacing: float
    options: Options

    # -- construction --------------------------------------------------------
    @classmethod
    def from_polygon(cls, polygon, spacing: float | None = None,
                     options: Options = DEFAULT_OPTIONS) -> "Boundary":
        """Sample a shapely ``Polygon`` (holes allowed); each ring segment is a line."""
        import shapely

        if not isinstance(polygon, shapely.Polygon):
            raise UnsupportedInputError(
                f"expected a shapely Polygon, got {type(polygon).__name__}")
        if polygon.is_empty:
            raise InvalidFaceError("the polygon is empty")
        rings = [polygon.exterior, *polygon.interiors]
        loops = []
        for ring in rings:
            xy = np.asarray(ring.coords, dtype=float)[:, :2]
            if not np.all(np.isfinite(xy)):
                raise InvalidFaceError("the polygon has NaN or infinite coordinates")
            if len(xy) > 1 and np.allclose(xy[0], xy[-1]):
                xy = xy[:-1]
            keep = np.ones(len(xy), dtype=bool)
            keep[1:] = np.any(np.diff(xy, axis=0) != 0, axis=1)
            xy = xy[keep]
            if len(xy) < 3:
                raise InvalidFaceError("a polygon ring has fewer than three distinct points")
            loops.append([Line(a, b) for a, b in zip(xy, np.roll(xy, -1, axis=0))])
        return cls.from_loops(loops[0], loops[1:], spacing=spacing, options=options)

    @classmethod
    def from_face(cls, face, spacing: float | None = None,
                  options: Options = DEFAULT_OPTIONS) -> "Boundary":
        """Sample an OCC face: ``TopoDS_Face``, build123d ``Face`` or cadquery ``Face``.

        Needs OCP (the ``cad`` extra); the face may lie in any plane.
        """
        from ..cad import face_loops  # lazy: OCP is optional

        outer, holes, frame, ids = face_loops(face, options=options)
        return cls.from_loops(outer, holes, spacing=spacing, options=options,
                              frame=frame, curve_ids=ids)

    @classmethod
    def from_loops(cls, outer: Sequence[Curve], holes: Sequence[Sequence[Curve]] = (),
                   spacing: float | None = None, options: Options = DEFAULT_OPTIONS,
                   frame: Frame = Frame(), curve_ids: Sequence | None = None) -> "Boundary":
        """Sample loops of curves: ``outer`` and each of ``holes`` a closed chain.

        Loops are reoriented as needed (outer counter-clockwise, holes
        clockwise). ``curve_ids`` names the source entity of every curve, in
        the order given (outer first); by default their running index.
        """
        import shapely

        loops = [list(outer), *[list(h) for h in holes]]
        flat = [c for lp in loops for c in lp]
        if not flat or any(len(lp) == 0 for lp in loops):
            raise InvalidFaceError("a loop has no curves")
        if not all(isinstance(c, Curve) for c in flat):
            raise UnsupportedInputError("loops must hold medial_cad.core.geometry curves")
        ids = list(range(len(flat))) if curve_ids is None else list(curve_ids)
        if len(ids) != len(flat):
            raise InvalidFaceError("curve_ids must name every curve")
        ends = np.array([[c.start, c.end] for c in flat])
        if not np.all(np.isfinite(ends)):
            raise InvalidFaceError("a boundary curve has NaN or infinite coordinates")
        if np.max(np.abs(ends)) > MAX_COORDINATE:
            raise InvalidFaceError(f"a coordinate is beyond ±{MAX_COORDINATE:g}: the face's areas and "
                                   "circumcentres would overflow; scale the face to sensible units")
        lo, hi = ends.reshape(-1, 2).min(axis=0), ends.reshape(-1, 2).max(axis=0)
        preview = [np.concatenate([c.evaluate(grid(c.t0, c.t1, 17)) for c in lp]) for lp in loops]
        allp = np.concatenate(preview)
        diag = float(np.hypot(*(allp.max(axis=0) - allp.min(axis=0))))
        if not diag > 0:
            raise InvalidFaceError("the face has zero size")
        if not np.all(np.abs(np.concatenate([lo, hi])) < 1e12 * max(diag, 1e-300)):
            raise InvalidFaceError("the face's coordinates are too large for its size")
        # closure, then orientation
        pos = 0
        oriented_loops, oriented_ids = [], []
        for li, lp in enumerate(loops):
            lp_ids = ids[pos:pos + len(lp)]
            pos += len(lp)
            for k, c in enumerate(lp):
                gap = np.hypot(*(c.end - lp[(k + 1) % len(lp)].start))
                if gap > options.closure_tolerance * diag * 10 + 1e-12 * diag:
                    raise InvalidFaceError(
                        f"loop {li} is open: curve {lp_ids[k]} ends {gap:.3g} away from "
                        f"the start of the next curve; close the wire")
            ring = np.concatenate([c.evaluate(grid(c.t0, c.t1, 33))[:-1] for c in lp])
            if len(ring) >= 3 and not shapely.LinearRing(ring).is_simple:
                raise InvalidFaceError(f"the face's boundary is not simple: loop {li} crosses itself")
            area = _signed_area(ring)
            if abs(area) < 1e-12 * diag * diag:
                raise InvalidFaceError(f"loop {li} encloses zero area")
            if (area > 0) != (li == 0):
                lp = [c.reversed() for c in reversed(lp)]
                lp_ids = lp_ids[::-1]
            oriented_loops.append(lp)
            oriented_ids.append(lp_ids)
        h = options.spacing * diag if spacing is None else float(spacing)
        if not (math.isfinite(h) and h > 0):
            raise InvalidFaceError(f"spacing must be a positive length, got {spacing!r}")
        h_min = min(options.min_spacing * diag, h)
        curves = tuple(c for lp in oriented_loops for c in lp)
        curve_loop = np.concatenate([np.full(len(lp), i) for i, lp in enumerate(oriented_loops)])
        params = [initial_params(c, h, options.max_turn) for c in curves]
        boundary = cls._assemble(curves, curve_loop, tuple(i for lp in oriented_ids for i in lp),
                                 params, frame, h, options)
        boundary._check_simple()
        return refine_to_features(boundary, h_min)

    # -- derived -------------------------------------------------------------
    @property
    def n_loops(self) -> int:
        return len(self.loop_offsets) - 1

    @property
    def n_holes(self) -> int:
        return self.n_loops - 1

    @property
    def euler_characteristic(self) -> int:
        """χ = 1 − number of holes."""
        return 1 - self.n_holes

    def __len__(self) -> int:
        return len(self.points)

    @functools.cached_property
    def next_sample(self) -> np.ndarray:
        """(n,) index of the next sample along each sample's loop."""
        idx = np.arange(len(self.points)) + 1
        ends = self.loop_offsets[1:] - 1
        idx[ends] = self.loop_offsets[:-1]
        return idx

    @functools.cached_property
    def diagonal(self) -> float:
        return float(np.hypot(*(self.points.max(axis=0) - self.points.min(axis=0))))

    @functools.cached_property
    def polygon(self):
        """The sampled face as a shapely ``Polygon``."""
        import shapely

        rings = [self.points[a:b] for a, b in zip(self.loop_offsets[:-1], self.loop_offsets[1:])]
        return shapely.Polygon(rings[0], rings[1:])

    @functools.cached_property
    def area(self) -> float:
        """Area of the face (exact curves, Green's theorem by Gauss quadrature)."""
        return float(sum(c.green(c.t0, c.t1) for c in self.curves))

    @functools.cached_property
    def convex_mask(self) -> np.ndarray:
        """(n,) whether each sample is a convex corner."""
        mask = np.zeros(len(self.points), dtype=bool)
        mask[self.corners.sample[self.corners.convex]] = True
        return mask

    @functools.cached_property
    def is_corner(self) -> np.ndarray:
        mask = np.zeros(len(self.points), dtype=bool)
        mask[self.corners.sample] = True
        return mask

    def corner_counts(self) -> tuple[np.ndarray, np.ndarray]:
        """Cumulative counts (n + 1 per loop, flat (n + L,)) of all / convex corners.

        ``counts[loop_offsets[l] + l + i]`` is the number of corners among the
        first ``i`` samples of loop ``l``; used for "corners between two
        samples" in O(1).
        """
        all_c = np.zeros(len(self.points))
        convex = np.zeros(len(self.points))
        all_c[self.corners.sample] = 1
        convex[self.corners.sample[self.corners.convex]] = 1
        out_all, out_cvx = [], []
        for a, b in zip(self.loop_offsets[:-1], self.loop_offsets[1:]):
            out_all.append(np.concatenate([[0], np.cumsum(all_c[a:b])]))
            out_cvx.append(np.concatenate([[0], np.cumsum(convex[a:b])]))
        return np.concatenate(out_all), np.concatenate(out_cvx)

    def closest(self, points, samples, across_concave: bool = False) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Closest points on the exact curves near given samples.

        Each query searches the curve of its hinted sample; when the closest
        point there is a curve end at a smooth (non-corner) join, the search
        continues on the neighbouring curve, so a touching point can slide
        along tangent-continuous chains but never jumps across a corner;
        with ``across_concave`` it also continues across concave corners
        (the nearer point is kept), so a touching point on one side of a
        concave corner can move onto the curve on its other side.

        Returns
        -------
        foot : (k, 2) closest points; curve : (k,) their curve; param : (k,)
        """
        samples = np.asarray(samples, dtype=np.int64)
        return self.closest_near(points, self.curve[samples], self.param[samples], across_concave)

    def closest_near(self, points, curve, param,
                     across_concave: bool = False) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Like :meth:`closest`, hinted by a curve index and parameter per query."""
        return boundary_queries.closest_near(self, points, curve, param, across_concave)

    def closest_among(self, point, curves, params, across_concave: bool = False) -> tuple:
        """The closest exact boundary point to one ``point`` over several
        hints (curve and parameter each): (foot (2,), curve, param, distance)."""
        point = np.asarray(point, dtype=float).reshape(1, 2)
        best = None
        for c, t in zip(np.atleast_1d(curves), np.atleast_1d(params)):
            foot, crv, par = self.closest_near(point, [c], [t], across_concave)
            dist = float(np.linalg.norm(foot[0] - point[0]))
            if best is None or dist < best[3]:
                best = (foot[0], int(crv[0]), float(par[0]), dist)
        return best

    def locate(self, curve, param) -> tuple[np.ndarray, np.ndarray]:
        """For points given by curve and parameter: the sample at or before
        each on its curve (k,), and the exact arclength from the loop's first
        sample (k,)."""
        return boundary_queries.locate(self, curve, param)

    @functools.cached_property
    def _sample_keys(self) -> tuple:
        return boundary_queries.sample_keys(self)

    @functools.cached_property
    def curve_table(self) -> CurveTable:
        """The curves stacked for vectorised queries."""
        return CurveTable(self.curves)

    def _closest_on(self, points, curve, hint) -> np.ndarray:
        return self.curve_table.closest(points, curve, hint)

    def _evaluate(self, curve, param) -> np.ndarray:
        return self.curve_table.evaluate(curve, param)

    def corner_at(self, curve, param) -> np.ndarray:
        """(k,) the corner index at boundary points given by curve and
        parameter (a curve end that is a corner), else -1."""
        curve = np.asarray(curve, dtype=np.int64)
        param = np.asarray(param, dtype=float)
        starts, ends = self._curve_end_corners
        K = jit.kernels(curve.size)
        if K is not None:
            return K.corner_at(np.ascontiguousarray(curve.ravel()), np.ascontiguousarray(param.ravel()),
                               self.curve_t0, self.curve_t1, starts, ends).reshape(curve.shape)
        t0, t1 = self.curve_t0[curve], self.curve_t1[curve]
        span = np.abs(t1 - t0)
        corner = np.where(np.abs(param - t0) <= 1e-9 * span, starts[curve], -1)
        return np.where(np.abs(param - t1) <= 1e-9 * span, ends[curve], corner)

    @functools.cached_property
    def _curve_end_corners(self) -> tuple[np.ndarray, np.ndarray]:
        """Corner index at the start and at the end of every curve (-1 if smooth)."""
        starts = np.full(len(self.curves), -1, dtype=np.int64)
        at_start = self.param[self.corners.sample] == self.curve_t0[self.curve[self.corners.sample]]
        starts[self.curve[self.corners.sample[at_start]]] = np.nonzero(at_start)[0]
        _, next_c = self._curve_neighbours
        return starts, starts[next_c]

    @functools.cached_property
    def curve_t0(self) -> np.ndarray:
        """(E,) first parameter of every curve."""
        return self.curve_table.t0

    @functools.cached_property
    def curve_t1(self) -> np.ndarray:
        """(E,) last parameter of every curve."""
        return self.curve_table.t1

    @functools.cached_property
    def _smooth_start(self) -> np.ndarray:
        """(E,) whether each curve's start joins the previous curve without a corner."""
        smooth = np.ones(len(self.curves), dtype=bool)
        smooth[self.curve[self.corners.sample]] = False
        return smooth

    @functools.cached_property
    def _kinked_start(self) -> np.ndarray:
        """(E,) whether each curve's start is a smooth join (no corner) at
        which the tangent still turns (by more than 1e-12 rad): from inside
        a convex kink both curves can have a closest point, neither at the
        join."""
        kinked = np.zeros(len(self.curves), dtype=bool)
        prev_c, _ = self._curve_neighbours
        for c in np.nonzero(self._smooth_start)[0].tolist():
            p = self.curves[prev_c[c]]
            if p is self.curves[c]:
                continue
            t_in = p.tangent_at_end()
            t_out = self.curves[c].tangent_at_start()
            kinked[c] = abs(math.atan2(t_in[0] * t_out[1] - t_in[1] * t_out[0], float(t_in @ t_out))) > 1e-12
        return kinked

    @functools.cached_property
    def _kink_ends(self) -> np.ndarray:
        """(E,) whether either end of each curve is a kinked smooth join."""
        _, next_c = self._curve_neighbours
        return self._kinked_start | self._kinked_start[next_c]

    @functools.cached_property
    def _concave_start(self) -> np.ndarray:
        """(E,) whether each curve's start is a concave corner."""
        concave = np.zeros(len(self.curves), dtype=bool)
        s = self.corners.sample[~self.corners.convex]
        concave[self.curve[s]] = True
        return concave

    @functools.cached_property
    def _curve_neighbours(self) -> tuple[np.ndarray, np.ndarray]:
        n = len(self.curves)
        prev_c, next_c = np.arange(n) - 1, np.arange(n) + 1
        for lp in np.unique(self.curve_loop):
            members = np.nonzero(self.curve_loop == lp)[0]
            prev_c[members[0]] = members[-1]
            next_c[members[-1]] = members[0]
        return prev_c, next_c

    def refined(self, segments, pieces=2) -> "Boundary":
        """A copy with each boundary segment ``i -> next(i)`` in ``segments``
        split into ``pieces`` equal parameter steps (an int, or one per segment)."""
        params = boundary_samples.refined_params(self, segments, pieces)
        # curves with no new parameter come out the same: reuse their
        # evaluations (checked against their parameters bit for bit)
        return self._assemble(self.curves, self.curve_loop, self.curve_ids, params,
                              self.frame, self.spacing, self.options, self.__dict__.get("_per_curve"))

    def replace(self, **changes) -> "Boundary":
        return dataclasses.replace(self, **changes)

    # -- internals -----------------------------------------------------------
    @classmethod
    def _assemble(cls, curves, curve_loop, curve_ids, params, frame, h, options, reuse=None) -> "Boundary":
        """The Boundary of these curves sampled at ``params`` (one array per
        curve). ``reuse``: a Boundary of the same curves' per-curve results
        (parameters, corner turn, segment lengths, points, tangents, length
        of the tail to the curve's end), taken where the parameters are the
        same bit for bit."""
        (points, tangents, crv, par, loop, arc, offsets, lengths, corner_samples, corner_angles,
         per_curve) = boundary_samples.sample_curves(curves, curve_loop, params, options.corner_tolerance, reuse)
        corner_samples = np.asarray(corner_samples, dtype=np.int64)
        angles = np.asarray(corner_angles, dtype=float)
        corners = Corners(corner_samples, points[corner_samples].reshape(-1, 2), angles, angles < math.pi,
                          corner_pattern(angles))
        out = cls(curves=tuple(curves), curve_loop=np.asarray(curve_loop), curve_ids=tuple(curve_ids),
                  points=points, tangents=tangents, curve=crv, param=par, loop=loop, arclength=arc,
                  loop_offsets=np.asarray(offsets, dtype=np.int64), loop_lengths=np.asarray(lengths),
                  corners=corners, frame=frame, spacing=float(h), options=options)
        object.__setattr__(out, "_per_curve", per_curve)  # for refined()
        return out

    def _check_simple(self) -> None:
        import shapely

        poly = self.polygon
        if not poly.is_valid:
            reason = shapely.is_valid_reason(poly)
            raise InvalidFaceError(f"the face's boundary is not simple ({reason}): "
                                   "wires must not cross or touch themselves or each other, "
                                   "and holes must lie inside the outer loop")


def _signed_area(xy: np.ndarray) -> float:
    x, y = xy[:, 0], xy[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))
