"""Quality of a quad mesh (the measures ``DESIGN.md`` names).

Works on any quad mesh given as ``points`` (n, 2) and ``quads`` (q, 4) —
a :class:`~.quad_mesh.QuadMesh` or a mesh from another mesher — so the
benchmark measures gmsh's meshes the same way.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

__all__ = ["MeshQuality", "quality", "scaled_jacobians", "vertex_valence", "mesh_edges"]


def scaled_jacobians(points: np.ndarray, quads: np.ndarray) -> np.ndarray:
    """(q,) scaled Jacobian of each quad: the smallest over its four corners
    of cross(e_next, e_prev) / (|e_next| |e_prev|). 1 for a rectangle,
    <= 0 for an inverted or folded quad."""
    from .smoothing import corner_jacobians

    return corner_jacobians(np.asarray(points, float), np.asarray(quads)).min(axis=1)


def mesh_edges(quads: np.ndarray) -> tuple:
    """Unique undirected edges (e, 2) (sorted node pairs) and how many quads use each (e,)."""
    quads = np.asarray(quads)
    pairs = np.stack([quads, np.roll(quads, -1, axis=1)], axis=-1).reshape(-1, 2)
    pairs = np.sort(pairs, axis=1)
    edges, uses = np.unique(pairs, axis=0, return_counts=True)
    return edges, uses


def vertex_valence(mesh) -> tuple:
    """(valence (n,), interior (n,) bool): quads at each node, and whether
    the node is off the mesh border (on no edge used by one quad only)."""
    quads = np.asarray(mesh.quads)
    n = len(mesh.points)
    valence = np.bincount(quads.ravel(), minlength=n)
    edges, uses = mesh_edges(quads)
    interior = valence > 0
    interior[edges[uses == 1].ravel()] = False
    return valence, interior


@dataclasses.dataclass(frozen=True)
class MeshQuality:
    """Measures of a quad mesh.

    Attributes
    ----------
    quads, points : int
    irregular : (k,) int64 — interior nodes whose valence is not 4
    valence_histogram : dict — valence -> number of interior nodes
    corner_mismatches : tuple of (corner, n_c, quads) — boundary corners
        whose quad count differs from n_c (0 quads: no node at the corner)
    min_scaled_jacobian, mean_scaled_jacobian : float
    poor_share : float — share of quads with scaled Jacobian below 0.3
    max_angle_deviation : float — degrees, largest |corner angle − 90°|
    area_coverage : float — sum of quad areas / face area
    inverted : int — quads with a corner of non-positive Jacobian
    open_edges : int — border edges of the mesh that do not lie along the
        face boundary (gaps, hanging nodes)
    overused_edges : int — edges shared by more than two quads
    """

    quads: int
    points: int
    irregular: np.ndarray
    valence_histogram: dict
    corner_mismatches: tuple
    min_scaled_jacobian: float
    mean_scaled_jacobian: float
    poor_share: float
    max_angle_deviation: float
    area_coverage: float
    inverted: int
    open_edges: int
    overused_edges: int

    @property
    def conforming(self) -> bool:
        return self.open_edges == 0 and self.overused_edges == 0

    def summary(self) -> dict:
        """Plain numbers, for tables and JSON."""
        return {
            "quads": self.quads, "points": self.points, "irregular": int(len(self.irregular)),
            "valence_histogram": {int(k): int(v) for k, v in self.valence_histogram.items()},
            "corner_mismatches": len(self.corner_mismatches),
            "min_scaled_jacobian": self.min_scaled_jacobian, "mean_scaled_jacobian": self.mean_scaled_jacobian,
            "poor_share": self.poor_share, "max_angle_deviation": self.max_angle_deviation,
            "area_coverage": self.area_coverage, "inverted": self.inverted,
            "open_edges": self.open_edges, "overused_edges": self.overused_edges,
        }


def _corner_angles(points, quads) -> np.ndarray:
    p = points[quads]
    nxt = np.roll(p, -1, axis=1) - p
    prv = np.roll(p, 1, axis=1) - p
    cross = nxt[..., 0] * prv[..., 1] - nxt[..., 1] * prv[..., 0]
    dot = np.einsum("qkd,qkd->qk", nxt, prv)
    return np.degrees(np.arctan2(cross, dot))


def _curve_distance(boundary, points, near: int = 4) -> np.ndarray:
    """(k,) distance from each point to the exact boundary curves, searched
    from the ``near`` closest boundary samples."""
    from scipy.spatial import cKDTree

    k = min(near, len(boundary.points))
    _, samples = cKDTree(boundary.points).query(points, k=k)
    samples = np.asarray(samples).reshape(len(points), k)
    best = np.full(len(points), np.inf)
    for j in range(k):
        foot, _, _ = boundary.closest(points, samples[:, j])
        best = np.minimum(best, np.linalg.norm(foot - points, axis=1))
    return best


def quality(mesh, boundary) -> MeshQuality:
    """Measure ``mesh`` (anything with ``points`` (n, 2) and ``quads`` (q, 4))
    on the face ``boundary`` (a :class:`~medial_cad.Boundary`).

    Examples
    --------
    >>> import medial_cad
    >>> from medial_cad.core import shapes
    >>> face = shapes.rectangle(100, 25)
    >>> q = medial_cad.quality(medial_cad.mesh(face, size=5.0), face.boundary())
    >>> len(q.irregular), q.min_scaled_jacobian, q.corner_mismatches, q.area_coverage
    (0, 1.0, (), 1.0)
    """
    import shapely
    from scipy.spatial import cKDTree

    points = np.asarray(mesh.points, float)
    quads = np.asarray(mesh.quads, dtype=np.int64)
    sj = scaled_jacobians(points, quads)
    valence, interior = vertex_valence(mesh)
    irregular = np.nonzero(interior & (valence != 4))[0]
    hist = dict(zip(*(a.tolist() for a in np.unique(valence[interior], return_counts=True))))
    mismatches = []
    corners = boundary.corners
    if len(corners):
        dist, node = cKDTree(points).query(corners.position)
        near = dist <= 1e-6 * boundary.diagonal
        for k in range(len(corners)):
            got = int(valence[node[k]]) if near[k] else 0
            if got != int(corners.n_c[k]):
                mismatches.append((k, int(corners.n_c[k]), got))
    p = points[quads]
    x, y = p[..., 0], p[..., 1]
    areas = 0.5 * np.sum(x * np.roll(y, -1, axis=1) - np.roll(x, -1, axis=1) * y, axis=1)
    edges, uses = mesh_edges(quads)
    border = edges[uses == 1]
    open_edges = 0
    if len(border):
        mid = 0.5 * (points[border[:, 0]] + points[border[:, 1]])
        length = np.linalg.norm(points[border[:, 0]] - points[border[:, 1]], axis=1)
        dist = shapely.distance(boundary.polygon.boundary, shapely.points(mid))
        limit = 0.25 * length + 1e-9 * boundary.diagonal
        far = np.nonzero(dist > limit)[0]
        if len(far) and hasattr(boundary, "closest"):
            # the samples' chords cut off curved boundary: measure those on the exact curves
            dist[far] = _curve_distance(boundary, mid[far])
        open_edges = int(np.sum(dist > limit))
    angles = _corner_angles(points, quads)
    return MeshQuality(
        quads=len(quads), points=int(np.sum(valence > 0)), irregular=irregular, valence_histogram=hist,
        corner_mismatches=tuple(mismatches),
        min_scaled_jacobian=float(sj.min()) if len(sj) else math.nan,
        mean_scaled_jacobian=float(sj.mean()) if len(sj) else math.nan,
        poor_share=float(np.mean(sj < 0.3)) if len(sj) else math.nan,
        max_angle_deviation=float(np.max(np.abs(angles - 90.0))) if len(sj) else math.nan,
        area_coverage=float(areas.sum() / boundary.area),
        inverted=int(np.sum(sj <= 0)), open_edges=open_edges, overused_edges=int(np.sum(uses > 2)),
    )
