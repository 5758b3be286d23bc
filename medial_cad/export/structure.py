"""The multiblock structure of a quad mesh: zones, 1-to-1 interfaces and
boundary patches on the original CAD edges.

Every :class:`~medial_cad.meshing.SubBlock` becomes a *zone*: a structured
grid ``nodes[i, j]`` (i along the zone's first side, j along its second;
i, j counter-clockwise, so the zone is right-handed with k = +z). A zone has
four sides; :class:`Side` names them as CFD codes do (``IMIN`` is i = 0, ...).
Along a side nodes are counted by the other index: i on ``JMIN``/``JMAX``,
j on ``IMIN``/``IMAX``.

Each side is cut into *runs* of mesh intervals: an :class:`Interface` where
the intervals are shared with one side of another zone (a 1-to-1 abutting
interface with matching nodes, possibly covering part of either side), a
:class:`Patch` where they lie on one boundary curve. Curves are grouped into
*families* by their source CAD edge (``Boundary.curve_ids``), named
``edge<n>`` with n counted from 1 in the face's edge order
(``TopExp::MapShapes``, as FreeCAD numbers ``Edge1``, ``Edge2``, ...).

>>> import medial_cad
>>> from medial_cad.core import shapes
>>> from medial_cad.export import block_structure
>>> face = medial_cad.partition(shapes.l_shape())
>>> blocks = block_structure(medial_cad.mesh(face, size=10.0), face)
>>> [z.shape for z in blocks.zones], len(blocks.interfaces)
([(4, 10), (4, 6)], 2)
>>> sorted(blocks.families)
['edge1', 'edge2', 'edge3', 'edge4', 'edge5', 'edge6']
"""

from __future__ import annotations

import dataclasses
import enum

import numpy as np

from ..meshing.errors import MeshingError

__all__ = ["Side", "Zone", "Interface", "Patch", "BlockStructure", "block_structure", "family_name", "is_straight",
           "side_nodes", "grid_index"]


class Side(enum.IntEnum):
    """The four sides of a zone, counter-clockwise from the first: j = 0,
    i = ni, j = nj, i = 0."""

    JMIN = 0
    IMAX = 1
    JMAX = 2
    IMIN = 3

    @property
    def along_i(self) -> bool:
        """Whether nodes along this side are counted by i (``JMIN``, ``JMAX``)."""
        return self in (Side.JMIN, Side.JMAX)

    @property
    def at_max(self) -> bool:
        """Whether the side lies at the largest index of its normal direction."""
        return self in (Side.IMAX, Side.JMAX)


def side_nodes(nodes: np.ndarray, side: Side) -> np.ndarray:
    """Node indices along ``side`` of a zone's ``(ni+1, nj+1)`` grid, in
    increasing i or j."""
    return {Side.JMIN: nodes[:, 0], Side.IMAX: nodes[-1, :], Side.JMAX: nodes[:, -1],
            Side.IMIN: nodes[0, :]}[Side(side)]


def grid_index(zone_shape, side: Side, position: int) -> tuple:
    """(i, j) of the node at ``position`` along ``side`` of a zone whose
    intervals are ``zone_shape`` = (ni, nj)."""
    ni, nj = zone_shape
    return {Side.JMIN: (position, 0), Side.IMAX: (ni, position), Side.JMAX: (position, nj),
            Side.IMIN: (0, position)}[Side(side)]


@dataclasses.dataclass(frozen=True)
class Zone:
    """One structured block.

    Attributes
    ----------
    name : str — ``block<b>`` for a grid block, ``block<b>_<part>`` for
        part ``part`` of a midpoint template
    block, part : int — the :class:`~medial_cad.meshing.SubBlock` it comes from
    nodes : (ni + 1, nj + 1) int64 — mesh node indices
    """

    name: str
    block: int
    part: int
    nodes: np.ndarray = dataclasses.field(compare=False)

    @property
    def shape(self) -> tuple:
        """(ni, nj): cells in each direction."""
        return self.nodes.shape[0] - 1, self.nodes.shape[1] - 1


@dataclasses.dataclass(frozen=True)
class Interface:
    """A 1-to-1 abutting interface seen from ``zone``: nodes ``start`` to
    ``stop`` (``start < stop``) along ``side`` coincide with nodes
    ``donor_start`` to ``donor_stop`` along ``donor_side`` of ``donor``
    (``donor_start > donor_stop`` when the donor runs the other way). Every
    interface is listed once from each of its two zones."""

    zone: int
    side: Side
    start: int
    stop: int
    donor: int
    donor_side: Side
    donor_start: int
    donor_stop: int

    @property
    def reversed(self) -> bool:
        """Whether the donor counts its nodes the other way along the interface."""
        return self.donor_stop < self.donor_start

    def donor_position(self, position: int) -> int:
        """The donor's position of the node at ``position`` along this side."""
        return self.donor_start + (position - self.start) * (-1 if self.reversed else 1)


@dataclasses.dataclass(frozen=True)
class Patch:
    """Nodes ``start`` to ``stop`` along ``side`` of ``zone`` lie on boundary
    curve ``curve``, of CAD-edge family ``family``."""

    zone: int
    side: Side
    start: int
    stop: int
    curve: int
    family: str


@dataclasses.dataclass(frozen=True, eq=False)
class BlockStructure:
    """A mesh as structured blocks with their connectivity.

    Attributes
    ----------
    points : (n, 2) float64 — mesh nodes in the face's local frame
    zones : tuple of Zone
    interfaces : tuple of Interface — both sides of every interface
    patches : tuple of Patch
    families : dict — family name -> tuple of boundary curve indices, in
        curve order
    boundary : Boundary — the exact curves (``boundary.curves``) and the
        face's frame (``boundary.frame`` maps the local frame to 3-D)
    node_curve, node_param : (n,) — boundary curve and parameter of every
        boundary node (-1 / nan inside), as in :class:`~medial_cad.QuadMesh`
    size : float — the mesh's target element size h
    """

    points: np.ndarray
    zones: tuple
    interfaces: tuple
    patches: tuple
    families: dict
    boundary: object
    node_curve: np.ndarray
    node_param: np.ndarray
    size: float

    @property
    def n_cells(self) -> int:
        """Cells of all zones together (the mesh's quad count)."""
        return int(sum(z.shape[0] * z.shape[1] for z in self.zones))

    def chain_params(self, chain, curve: int) -> np.ndarray:
        """Parameters on boundary curve ``curve`` of a run of nodes along it
        (a node at a curve's end lies on its neighbour too; a closed curve's
        seam node takes the end that keeps the run monotonic)."""
        options = [[t for c, t in self._incidences.get(int(n), ()) if c == curve] for n in chain]
        if any(not o for o in options):
            raise MeshingError(f"nodes {list(chain)} do not all lie on boundary curve {curve}")
        best = None
        for first in options[0]:
            for last in options[-1]:
                ts = [first] + [o[0] for o in options[1:-1]] + [last] if len(options) > 1 else [first]
                variation = float(np.sum(np.abs(np.diff(ts))))
                if best is None or variation < best[0]:
                    best = (variation, ts)
        return np.asarray(best[1], dtype=float)

    @property
    def _incidences(self) -> dict:
        cache = self.__dict__.get("_incidence_cache")
        if cache is None:
            cache = _incidences(self.boundary, self.node_curve, self.node_param)
            object.__setattr__(self, "_incidence_cache", cache)
        return cache

    def runs(self, zone: int, side: Side) -> list:
        """Interfaces and patches along one side, in increasing position;
        together they cover the side."""
        own = [r for r in self.interfaces + self.patches if r.zone == zone and r.side == side]
        return sorted(own, key=lambda r: r.start)


def is_straight(points, scale: float) -> bool:
    """Whether a polyline's inner points lie on its chord (within 1e-9 of
    ``scale`` or of the chord's length)."""
    pts = np.asarray(points, float)
    if len(pts) <= 2:
        return True
    chord = pts[-1] - pts[0]
    length = float(np.hypot(*chord))
    rel = pts[1:-1] - pts[0]
    off = np.abs(chord[0] * rel[:, 1] - chord[1] * rel[:, 0]) / max(length, 1e-300)
    return bool(off.max() <= 1e-9 * max(length, scale))


def family_name(curve_id) -> str:
    """The family of a boundary curve from its source id: ``edge<id + 1>``
    for an integer edge index, else the id as text with unsafe characters
    replaced (names go into CGNS, OpenFOAM and gmsh files)."""
    if isinstance(curve_id, (int, np.integer)):
        return f"edge{int(curve_id) + 1}"
    text = "".join(ch if ch.isalnum() or ch == "_" else "_" for ch in str(curve_id))
    return text if text[:1].isalpha() else f"edge_{text}"


def _boundary_of(face):
    """The Boundary held by a Boundary, a Partition or a Decomposition."""
    from ..core.boundary import Boundary

    if isinstance(face, Boundary):
        return face
    if hasattr(face, "singularities"):  # Partition or Decomposition
        return face.singularities.medial_axis.boundary
    raise TypeError(f"need the face's Boundary, Partition or Decomposition, got {type(face).__name__}")


def _incidences(boundary, node_curve, node_param):
    """node -> list of (curve, parameter) it lies at: its own curve, and the
    neighbouring curve too at a curve end."""
    prev_c, next_c = boundary._curve_neighbours
    t0, t1 = boundary.curve_t0, boundary.curve_t1
    out = {}
    for n in np.nonzero(node_curve >= 0)[0]:
        c, t = int(node_curve[n]), float(node_param[n])
        span = t1[c] - t0[c]
        inc = [(c, t)]
        if abs(t - t0[c]) <= 1e-9 * span:
            inc.append((int(prev_c[c]), float(t1[prev_c[c]])))
        if abs(t - t1[c]) <= 1e-9 * span:
            inc.append((int(next_c[c]), float(t0[next_c[c]])))
        out[int(n)] = inc
    return out


def _interval_curve(incidences, a, b):
    """The boundary curve running from node a to node b (the face on its
    left), or None."""
    best = None
    for c, ta in incidences.get(a, ()):
        for cb, tb in incidences.get(b, ()):
            if cb == c and tb > ta and (best is None or tb - ta < best[1]):
                best = (c, tb - ta)
    return None if best is None else best[0]


def block_structure(mesh, face) -> BlockStructure:
    """The zones, interfaces and boundary patches of a quad mesh.

    Parameters
    ----------
    mesh : QuadMesh
    face : the Boundary the mesh was made on, or its Partition or
        Decomposition (the curves ``mesh.node_curve`` refers to)

    Raises
    ------
    MeshingError
        when a mesh interval on a zone's side is neither shared with another
        zone nor on a boundary curve (a non-conforming mesh).
    """
    boundary = _boundary_of(face)
    zones = []
    for sb in mesh.sub_blocks:
        template = mesh.templates[sb.block]
        name = f"block{sb.block}" if template.sub_blocks == 1 else f"block{sb.block}_{sb.part}"
        zones.append(Zone(name, int(sb.block), int(sb.part), np.asarray(sb.nodes, dtype=np.int64)))
    # every mesh interval on a zone side -> the (zone, side, position) using it
    uses = {}
    for z, zone in enumerate(zones):
        for side in Side:
            ids = side_nodes(zone.nodes, side)
            for k in range(len(ids) - 1):
                key = (min(ids[k], ids[k + 1]), max(ids[k], ids[k + 1]))
                uses.setdefault(key, []).append((z, side, k))
    incidences = _incidences(boundary, np.asarray(mesh.node_curve), np.asarray(mesh.node_param))
    families, names = {}, {}
    for c, cid in enumerate(boundary.curve_ids):
        names[c] = family_name(cid)
        families.setdefault(names[c], []).append(c)
    interfaces, patches = [], []
    for z, zone in enumerate(zones):
        for side in Side:
            ids = side_nodes(zone.nodes, side)
            labels = []  # per interval: ("i", donor, donor_side, donor start, donor end) or ("p", curve)
            for k in range(len(ids) - 1):
                a, b = int(ids[k]), int(ids[k + 1])
                others = [u for u in uses[(min(a, b), max(a, b))] if u != (z, side, k)]
                if len(others) > 1:
                    raise MeshingError(f"zone {zone.name}: mesh edge {a}-{b} is shared by {len(others) + 1} zones")
                if others:
                    dz, ds, dk = others[0]
                    forward = side_nodes(zones[dz].nodes, ds)[dk] == a
                    labels.append(("i", dz, ds, dk if forward else dk + 1, dk + 1 if forward else dk))
                    continue
                # counter-clockwise around the zone the boundary runs along its curves
                p, q = (a, b) if side in (Side.JMIN, Side.IMAX) else (b, a)
                curve = _interval_curve(incidences, p, q)
                if curve is None:
                    raise MeshingError(f"zone {zone.name}: mesh edge {a}-{b} on side {side.name} is neither "
                                       "shared with another zone nor on a boundary curve")
                labels.append(("p", curve))
            start = 0
            for k in range(1, len(labels) + 1):
                if k < len(labels) and _continues(labels[k - 1], labels[k]) \
                        and not (labels[k][0] == "p" and _at_curve_end(boundary, incidences, ids[k], labels[k][1])):
                    continue
                first, last = labels[start], labels[k - 1]
                if first[0] == "i":
                    interfaces.append(Interface(z, side, start, k, first[1], Side(first[2]), first[3], last[4]))
                else:
                    patches.append(Patch(z, side, start, k, first[1], names[first[1]]))
                start = k
    return BlockStructure(np.asarray(mesh.points, float), tuple(zones), tuple(interfaces), tuple(patches),
                          {k: tuple(v) for k, v in families.items()}, boundary,
                          np.asarray(mesh.node_curve), np.asarray(mesh.node_param), float(mesh.size))


def _at_curve_end(boundary, incidences, node, curve) -> bool:
    """Whether a node sits at an end of ``curve`` (a closed curve's seam
    too): patches stop there, as CAD edges do."""
    t0, t1 = boundary.curve_t0[curve], boundary.curve_t1[curve]
    return any(c == curve and min(abs(t - t0), abs(t - t1)) <= 1e-9 * (t1 - t0)
               for c, t in incidences.get(int(node), ()))


def _continues(prev, label) -> bool:
    if prev[0] != label[0]:
        return False
    if prev[0] == "p":
        return prev[1] == label[1]
    return prev[1:3] == label[1:3] and label[3] == prev[4]
