"""Delaunay triangulations of boundary samples whose edges include every
boundary segment, and the triangles inside the face.

The default backend is Qhull (:mod:`scipy.spatial`); segments it misses are
split at their midpoint on the exact curve until all are present, which
makes the result a conforming Delaunay triangulation. The optional
``triangle`` backend computes a constrained one directly.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..errors import MedialAxisError
from ..options import TriangulationBackend
from .boundary import Boundary
from .graphs import components

__all__ = ["Triangulation", "triangulate", "delaunay_simplices"]


@dataclasses.dataclass(frozen=True, eq=False)
class Triangulation:
    """Triangles of a face.

    Attributes
    ----------
    boundary : Boundary
        The boundary whose samples are the vertices (possibly refined from
        the input so that every segment is an edge).
    triangles : (m, 3) int64
        Triangles inside the face, counter-clockwise.
    neighbours : (m, 3) int64
        Neighbour across the edge opposite vertex ``j`` (index into
        ``triangles``), or -1 across a boundary segment.
    """

    boundary: Boundary
    triangles: np.ndarray
    neighbours: np.ndarray


def delaunay_simplices(points: np.ndarray, segments: np.ndarray, backend: TriangulationBackend) -> np.ndarray:
    """(m, 3) triangles of a Delaunay triangulation of ``points`` (n, 2):
    constrained by ``segments`` with the Triangle backend, of the points
    alone with Qhull (see :func:`triangulate`)."""
    return _delaunay(points, segments, backend)[0]


def _delaunay(points: np.ndarray, segments: np.ndarray, backend: TriangulationBackend):
    """Triangles (m, 3) int64, their neighbours (m, 3) int64 (across the edge
    opposite each vertex, -1 for none) and the coordinates the triangulator
    saw (n, 2)."""
    backend = TriangulationBackend(backend)
    if backend is TriangulationBackend.TRIANGLE:
        try:
            import triangle
        except ImportError as exc:  # pragma: no cover - depends on the extra
            raise MedialAxisError("the 'triangle' backend needs the optional package "
                                  "'triangle' (pip install 'medial_cad[fast]')") from exc
        out = triangle.triangulate({"vertices": points, "segments": segments}, "pQn")
        if len(out["vertices"]) != len(points):
            raise MedialAxisError("Triangle inserted points; the boundary intersects itself")
        return (np.asarray(out["triangles"], dtype=np.int64), np.asarray(out["neighbors"], dtype=np.int64),
                points)
    from scipy.spatial import Delaunay

    # Regularly spaced samples are full of co-circular quadruples and
    # collinear runs, on which Qhull's exact mode is slow (minutes at 1e5
    # points) and drops facets. A deterministic jitter of 1e-9 of the size
    # breaks the ties (the triangles are then Delaunay for points within
    # 1e-9 of ours, and the geometry is computed on the exact points), and
    # four far-away points keep every sample off the convex hull, so no
    # sliver of collinear samples can be a Delaunay triangle. Qhull works
    # on the points moved to the origin and scaled to unit size (Delaunay
    # triangles do not change; Qhull's precision tests and its lifting to
    # x² + y² then do not depend on where the face is, nor on its scale).
    lo, hi = points.min(axis=0), points.max(axis=0)
    size = float(np.max(hi - lo)) or 1.0
    jittered = points + _jitter(points.shape) * size  # (_jittered, its size being this one)
    mid = 0.5 * (lo + hi)
    far = mid + 10.0 * size * np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]])
    try:
        tri = Delaunay((np.concatenate([jittered, far]) - mid) / size, qhull_options="Qbb Qc Qz")
    except Exception as exc:  # Qhull errors (degenerate input)
        raise MedialAxisError(f"Delaunay triangulation failed: {exc}") from exc
    simplices = np.asarray(tri.simplices, dtype=np.int64)
    keep = np.all(simplices < len(points), axis=1)
    new_index = np.full(len(simplices) + 1, -1, dtype=np.int64)
    new_index[:-1][keep] = np.arange(int(keep.sum()))
    neighbours = new_index[np.asarray(tri.neighbors, dtype=np.int64)[keep]]  # -1 stays -1
    return simplices[keep], neighbours, jittered


def _jittered(points: np.ndarray) -> np.ndarray:
    """The points Qhull triangulates: ours moved by a deterministic 1e-9 of the size."""
    size = float(np.max(points.max(axis=0) - points.min(axis=0))) or 1.0
    return points + _jitter(points.shape) * size


_JITTER: list = [np.zeros((0, 2))]


def _jitter(shape) -> np.ndarray:
    """``np.random.default_rng(12345).uniform(-1e-9, 1e-9, shape)``: a fresh
    generator's first draws, so a prefix of one longer draw, kept between
    calls (making the generator costs more than the rest of the jitter)."""
    if len(shape) != 2 or shape[1] != 2:
        return np.random.default_rng(12345).uniform(-1e-9, 1e-9, shape)
    have = _JITTER[0]
    if len(have) < shape[0]:
        have = np.random.default_rng(12345).uniform(-1e-9, 1e-9, (max(shape[0], 2 * len(have), 4096), 2))
        have.flags.writeable = False
        _JITTER[0] = have
    return have[:shape[0]]


def triangulate(boundary: Boundary, backend: TriangulationBackend = TriangulationBackend.SCIPY,
                max_rounds: int = 30) -> Triangulation:
    """Triangulate the samples so every boundary segment is an edge; keep the inside."""
    from . import jit

    backend = TriangulationBackend(backend)
    first = len(boundary.points)
    K = jit.kernels(first)
    for _ in range(max_rounds):
        n = len(boundary.points)
        seg_b = boundary.next_sample
        tris, nbrs, p = _delaunay(boundary.points, np.column_stack([np.arange(n), seg_b]), backend)
        tris, nbrs, forward, backward, present = _orient_segments(K, tris, nbrs, p, seg_b)
        missing = ~present
        if not missing.any():
            break
        _check_growth(boundary, first)
        boundary = boundary.refined(np.nonzero(missing)[0])
    else:
        raise MedialAxisError("could not recover every boundary segment in the triangulation; "
                              "the boundary may nearly touch itself")
    # inside: the triangle on the left of a boundary segment a -> next(a) holds it as a -> b
    inside_seed = forward.any(axis=1)
    outside_seed = backward.any(axis=1)
    m = len(tris)
    if backend is TriangulationBackend.TRIANGLE and not outside_seed.any():
        # Triangle removed everything outside the segments and there are no
        # holes: every region of triangles left holds an inside seed
        return Triangulation(boundary, tris, nbrs)
    if K is not None:
        inside, bad = K.inside_triangles(nbrs, forward, backward)
        if bad:
            raise MedialAxisError(_INCONSISTENT)
        return _keep(boundary, tris, nbrs, inside)
    # triangles joined across edges that are not boundary segments
    is_seg = forward | backward
    rows, cols = np.nonzero((nbrs > np.arange(m)[:, None]) & ~is_seg)
    label = components(m, np.column_stack([rows, nbrs[rows, cols]]))
    inside_labels = np.unique(label[inside_seed])
    if np.intersect1d(inside_labels, np.unique(label[outside_seed])).size:
        raise MedialAxisError(_INCONSISTENT)
    is_inside_label = np.zeros(label.max() + 1, dtype=bool)
    is_inside_label[inside_labels] = True
    return _keep(boundary, tris, nbrs, is_inside_label[label])


def _orient_segments(K, tris, nbrs, p, seg_b):
    """The triangles turned counter-clockwise in the coordinates ``p`` the
    triangulator saw (so nearly collinear triples keep a consistent
    orientation), their neighbours likewise, the half-edges (edge j from
    vertex j+1 to j+2) that are boundary segments forward and backward
    (m, 3), and the segments present (n,); by the kernel ``K`` where given."""
    if K is not None:
        tris, nbrs = np.ascontiguousarray(tris), np.ascontiguousarray(nbrs)
        forward, backward, present = K.orient_segments(tris, nbrs, np.ascontiguousarray(p[:, 0]),
                                                       np.ascontiguousarray(p[:, 1]), seg_b)
        return tris, nbrs, forward, backward, present
    a, b, c = tris[:, 0], tris[:, 1], tris[:, 2]
    px, py = p[:, 0], p[:, 1]
    e1x, e1y = px[b] - px[a], py[b] - py[a]
    e2x, e2y = px[c] - px[a], py[c] - py[a]
    flip = e1x * e2y - e1y * e2x < 0
    if flip.any():
        tris = np.where(flip[:, None], tris[:, [0, 2, 1]], tris)
        nbrs = np.where(flip[:, None], nbrs[:, [0, 2, 1]], nbrs)
    edge_a = tris[:, [1, 2, 0]]
    edge_b = tris[:, [2, 0, 1]]
    # a half-edge a -> b is boundary segment a (forward) or b (backward)
    forward = seg_b[edge_a] == edge_b
    backward = seg_b[edge_b] == edge_a
    present = np.zeros(len(seg_b), dtype=bool)
    present[edge_a[forward]] = True
    present[edge_b[backward]] = True
    return tris, nbrs, forward, backward, present


_INCONSISTENT = "inside/outside classification is inconsistent; the boundary may intersect itself"


def _check_growth(boundary: Boundary, first: int) -> None:
    """A segment the triangulation keeps missing although it is split
    further lies (nearly) on another part of the boundary: a sliver
    thinner than the samples' precision. Splitting it again would only
    multiply the samples (each round doubles them there)."""
    if len(boundary.points) > 8 * first:
        raise MedialAxisError(
            "could not recover every boundary segment in the triangulation: parts of the "
            "boundary are closer than its samples can resolve (a zero-width sliver or spike?)")


def _keep(boundary: Boundary, tris: np.ndarray, nbrs: np.ndarray, inside: np.ndarray) -> Triangulation:
    """The triangles ``inside`` (m,) with their neighbours renumbered."""
    from . import jit

    K = jit.kernels(len(tris))
    if K is not None:
        return Triangulation(boundary, *K.keep_inside(tris, nbrs, inside))
    m = len(tris)
    new_index = np.full(m + 1, -1, dtype=np.int64)
    new_index[:-1][inside] = np.arange(int(inside.sum()))
    # neighbours outside (across boundary segments) become -1
    return Triangulation(boundary, tris[inside], new_index[nbrs[inside]])
