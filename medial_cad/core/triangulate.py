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
    if backend is TriangulationBackend.TRIANGLE:
        try:
            import triangle
        except ImportError as exc:  # pragma: no cover - depends on the extra
            raise MedialAxisError("the 'triangle' backend needs the optional package "
                                  "'triangle' (pip install 'medial_cad[fast]')") from exc
        out = triangle.triangulate({"vertices": points, "segments": segments}, "pQ")
        if len(out["vertices"]) != len(points):
            raise MedialAxisError("Triangle inserted points; the boundary intersects itself")
        return np.asarray(out["triangles"], dtype=np.int64)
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
    jittered = _jittered(points)
    lo, hi = points.min(axis=0), points.max(axis=0)
    size = float(np.max(hi - lo)) or 1.0
    mid = 0.5 * (lo + hi)
    far = mid + 10.0 * size * np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]])
    try:
        tri = Delaunay((np.concatenate([jittered, far]) - mid) / size, qhull_options="Qbb Qc Qz")
    except Exception as exc:  # Qhull errors (degenerate input)
        raise MedialAxisError(f"Delaunay triangulation failed: {exc}") from exc
    simplices = np.asarray(tri.simplices, dtype=np.int64)
    return simplices[np.all(simplices < len(points), axis=1)]


def _jittered(points: np.ndarray) -> np.ndarray:
    """The points Qhull triangulates: ours moved by a deterministic 1e-9 of the size."""
    size = float(np.max(points.max(axis=0) - points.min(axis=0))) or 1.0
    rng = np.random.default_rng(12345)
    return points + rng.uniform(-1e-9, 1e-9, points.shape) * size


def _edge_keys(a: np.ndarray, b: np.ndarray, n: int) -> np.ndarray:
    return np.minimum(a, b) * n + np.maximum(a, b)


def triangulate(boundary: Boundary, backend: TriangulationBackend = TriangulationBackend.SCIPY,
                max_rounds: int = 30) -> Triangulation:
    """Triangulate the samples so every boundary segment is an edge; keep the inside."""
    backend = TriangulationBackend(backend)
    first = len(boundary.points)
    for _ in range(max_rounds):
        n = len(boundary.points)
        seg_a = np.arange(n)
        seg_b = boundary.next_sample
        tris = delaunay_simplices(boundary.points, np.column_stack([seg_a, seg_b]), backend)
        # orient counter-clockwise in the coordinates the triangulator saw, so
        # that nearly collinear triples keep a consistent orientation
        p = _jittered(boundary.points) if backend is TriangulationBackend.SCIPY else boundary.points
        e1 = p[tris[:, 1]] - p[tris[:, 0]]
        e2 = p[tris[:, 2]] - p[tris[:, 0]]
        area2 = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]
        tris = np.where((area2 < 0)[:, None], tris[:, [0, 2, 1]], tris)
        edge_a = tris[:, [1, 2, 0]].ravel()  # edge j runs from vertex j+1 to j+2 (opposite j)
        edge_b = tris[:, [2, 0, 1]].ravel()
        keys = _edge_keys(edge_a, edge_b, n)
        # a half-edge a -> b is boundary segment a (forward) or b (backward)
        forward = seg_b[edge_a] == edge_b
        backward = seg_b[edge_b] == edge_a
        present = np.zeros(n, dtype=bool)
        present[edge_a[forward]] = True
        present[edge_b[backward]] = True
        missing = ~present
        if not missing.any():
            break
        # a segment the triangulation keeps missing although it is split
        # further lies (nearly) on another part of the boundary: a sliver
        # thinner than the samples' precision. Splitting it again would only
        # multiply the samples (each round doubles them there)
        if len(boundary.points) > 8 * first:
            raise MedialAxisError(
                "could not recover every boundary segment in the triangulation: parts of the "
                "boundary are closer than its samples can resolve (a zero-width sliver or spike?)")
        boundary = boundary.refined(np.nonzero(missing)[0])
    else:
        raise MedialAxisError("could not recover every boundary segment in the triangulation; "
                              "the boundary may nearly touch itself")
    # inside: the triangle on the left of a boundary segment a -> next(a) holds it as a -> b
    inside_seed = forward.reshape(-1, 3).any(axis=1)
    outside_seed = backward.reshape(-1, 3).any(axis=1)
    m = len(tris)
    # triangle adjacency across non-boundary edges
    order = np.argsort(keys, kind="stable")
    sk = keys[order]
    pair = np.nonzero(sk[1:] == sk[:-1])[0]
    h1, h2 = order[pair], order[pair + 1]
    is_seg = forward[h1] | backward[h1]
    neighbours = np.full(3 * m, -1, dtype=np.int64)
    neighbours[h1] = h2 // 3
    neighbours[h2] = h1 // 3
    keep = ~is_seg
    label = components(m, np.column_stack([h1[keep] // 3, h2[keep] // 3]))
    inside_labels = np.unique(label[inside_seed])
    if np.intersect1d(inside_labels, np.unique(label[outside_seed])).size:
        raise MedialAxisError("inside/outside classification is inconsistent; the boundary "
                              "may intersect itself")
    is_inside_label = np.zeros(label.max() + 1, dtype=bool)
    is_inside_label[inside_labels] = True
    inside = is_inside_label[label]
    new_index = np.full(m, -1, dtype=np.int64)
    new_index[inside] = np.arange(inside.sum())
    nb = neighbours.reshape(m, 3)[inside]
    nb = np.where(nb >= 0, new_index[np.maximum(nb, 0)], -1)
    # neighbours across boundary segments are outside: already -1 via new_index
    return Triangulation(boundary, tris[inside], nb)
