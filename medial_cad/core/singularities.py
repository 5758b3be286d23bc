"""Stage 3: mesh singularities by the medial-angle flux balance (the paper's
Algorithm 1, §3).

Every analysis position on a medial edge carries the curve α made of its two
medial radii, from the right touching point R through the medial point to
the left touching point L. The cross field turns along α by the smallest
rotation that takes R's cross onto L's,

    ρ = wrap_{π/2}(Ψ(L) − Ψ(R))       (the flux Φ_α of eq. 4, minimised as in eq. 5),

Ψ being the boundary's cross angle (:mod:`.crossfield`; at a concave vertex
contact its assigned cross, which is the paper's θ_a, θ_b adjustment). The
α curves cut the face into slivers between consecutive positions on an edge
(Fig. 7) and one region round each medial vertex (Fig. 8). Going once round
a region the cross turns by its α rotations plus the boundary's own turn
between touching points; in a flat face that total is −k π/2 for the
singularity of type k inside (eq. 1). So

* a sliver whose ρ jumps (the optimum flow switches) holds a singularity,
  placed at the switch point, found on the exact medial axis
  (:mod:`.switches`);
* a vertex region holds k = −(Σ ± ρ + Σ boundary turns)/(π/2): k = +2 at a
  regular hexagon's centre, −1 at an equilateral triangle's, −2 at a
  semicircular end (eq. 7), −4 at a disc's centre, from one formula.

Summed over the face the regions give the index theorem
Σ k = Σ (2 − n_c) − 4χ, which strict mode asserts.
"""

from __future__ import annotations

import dataclasses
import enum
import math

import numpy as np

from ..errors import MedialCadError
from .crossfield import QUARTER, CrossAngles, atan2_is_elementwise, wrap_quarter
from .fastnum import row_norms
from .medial import MedialAxis
from .switches import contact_key, sliver_switches

__all__ = ["Host", "Singularities", "FlowField", "locate_singularities", "expected_index_sum",
           "SingularityError"]


class SingularityError(MedialCadError, RuntimeError):
    """The flux balance did not close (strict mode)."""


class Host(enum.IntEnum):
    """What kind of medial element holds a singularity."""

    VERTEX = 0  #: a medial vertex (``host_index`` into ``MedialAxis.vertices``)
    EDGE = 1    #: a flow switch on a medial edge (``host_index`` into ``MedialAxis.edges``)


@dataclasses.dataclass(frozen=True, eq=False)
class FlowField:
    """Per-edge flow data at every edge point.

    Attributes
    ----------
    rho : (p,) float64 — cross rotation along the medial radii, in [−π/4, π/4)
    flow : (p,) int64 — optimum mesh-flow type n (0, 1 or 2; eq. 6 with the
        concave-vertex adjustment of Fig. 6 left)
    psi_left, psi_right : (p,) float64 — Ψ at the touching points
    """

    rho: np.ndarray
    flow: np.ndarray
    psi_left: np.ndarray
    psi_right: np.ndarray


@dataclasses.dataclass(frozen=True, eq=False)
class Singularities:
    """Singularity positions and types.

    Attributes
    ----------
    positions : (n, 2) float64 — in the face's local frame
    types : (n,) int64 — k = quads at the vertex − 4 (k = −1: valence 3)
    host : (n,) int64 — :class:`Host`
    host_index : (n,) int64 — the vertex or edge holding each
    host_segment : (n,) int64 — for edge hosts, the sliver i (between edge
        points i and i + 1); −1 for vertices
    flows : tuple of FlowField — one per medial edge
    index_sum, expected_index_sum : int — Σ k, and Σ_corners (2 − n_c) − 4χ
    medial_axis : MedialAxis
    """

    positions: np.ndarray
    types: np.ndarray
    host: np.ndarray
    host_index: np.ndarray
    host_segment: np.ndarray
    flows: tuple
    index_sum: int
    expected_index_sum: int
    medial_axis: MedialAxis

    def __len__(self) -> int:
        return len(self.types)


def expected_index_sum(boundary) -> int:
    """The index theorem's right-hand side, Σ_corners (2 − n_c) − 4χ."""
    return int(np.sum(2 - boundary.corners.n_c)) - 4 * boundary.euler_characteristic


def _cross_at_contacts(cross: CrossAngles, edges) -> list:
    """``((psi, s) left, (psi, s) right)`` of every medial edge's touching
    points: :meth:`CrossAngles.at` (point by point) called once on them all."""
    sides = [side for e in edges for side in (e.left, e.right)]
    if not sides:
        return []
    psi, s = cross.at(*(np.concatenate([getattr(side, f) for side in sides]) for f in ("curve", "param", "corner")))
    cuts = np.cumsum([len(side.curve) for side in sides])[:-1]
    parts = list(zip(np.split(psi, cuts), np.split(s, cuts)))
    return [(parts[2 * i], parts[2 * i + 1]) for i in range(len(edges))]


def _per_point(b, cross, edges, tol):
    """The data of every medial edge that :func:`locate_singularities`
    needs point by point and sliver by sliver, made once for all edges
    (elementwise on the edges' points end to end, the pairs across two
    edges dropped): a function of the edge index giving ``((ψ, s, loop) of
    the left touching points, the same on the right, ρ, the left and right
    boundary turns of each sliver, whether each point touches a concave or
    convex vertex with r > 0, whether each sliver holds a step of D and the
    flow types (:func:`_flow_types`)`` (a step: a touching point reaching
    or leaving a concave corner; such a sliver may hold a ± pair as well as
    one switch, so it is looked into whatever its flux)."""
    located = _cross_at_contacts(cross, edges)
    if not edges:
        return None
    ends = np.cumsum([len(e.points) for e in edges]).tolist()
    psi_l = np.concatenate([pair[0][0] for pair in located])
    s_l = np.concatenate([pair[0][1] for pair in located])
    psi_r = np.concatenate([pair[1][0] for pair in located])
    s_r = np.concatenate([pair[1][1] for pair in located])
    curve_l = np.concatenate([e.left.curve for e in edges])
    curve_r = np.concatenate([e.right.curve for e in edges])
    corner_l = np.concatenate([e.left.corner for e in edges])
    corner_r = np.concatenate([e.right.corner for e in edges])
    loop_l, loop_r = b.curve_loop[curve_l], b.curve_loop[curve_r]
    # slivers between points i and i + 1 (Fig. 7)
    left_turn = cross.along((psi_l[1:], s_l[1:], loop_l[1:]), (psi_l[:-1], s_l[:-1], loop_l[:-1]), tol)
    right_turn = cross.along((psi_r[:-1], s_r[:-1], loop_r[:-1]), (psi_r[1:], s_r[1:], loop_r[1:]), tol)
    turns = left_turn + right_turn
    rho = wrap_quarter(psi_l - psi_r)
    gap_l, gap_r = np.concatenate([e.left.points for e in edges]), np.concatenate([e.right.points for e in edges])
    vertex_contact = ((corner_l >= 0) | (corner_r >= 0)) & (row_norms(gap_l - gap_r) > 1e-12)
    key_l, key_r = contact_key(b, corner_l, curve_l), contact_key(b, corner_r, curve_r)
    steps = (((key_l[1:] != key_l[:-1]) & ((key_l[1:] < 0) | (key_l[:-1] < 0)))
             | ((key_r[1:] != key_r[:-1]) & ((key_r[1:] < 0) | (key_r[:-1] < 0))))
    flow = None
    if atan2_is_elementwise():
        flow = _flow_types(np.concatenate([e.points for e in edges]), (gap_l, corner_l), (gap_r, corner_r),
                           np.concatenate([e.medial_angle for e in edges]), psi_l, psi_r)

    def of(ei):
        e, z = edges[ei], ends[ei]
        a = z - len(e.points)
        pts, sl = slice(a, z), slice(a, max(z - 1, a))
        types = (flow[pts] if flow is not None else
                 _flow_types(e.points, (e.left.points, e.left.corner), (e.right.points, e.right.corner),
                             e.medial_angle, psi_l[pts], psi_r[pts]))
        return ((psi_l[pts], s_l[pts], loop_l[pts]), (psi_r[pts], s_r[pts], loop_r[pts]),
                _settle_end_ties(rho[pts], turns[sl]), left_turn[sl], right_turn[sl], vertex_contact[pts], steps[sl],
                types)

    return of


def _flow_types(points, left, right, medial_angle, psi_left, psi_right):
    """Flow type n per point with concave-vertex radii turned onto their cross
    arm (``left``, ``right``: the touching points' (points, corner);
    ``psi_*``: Ψ at them, :meth:`CrossAngles.at`): an edge's, or several
    edges' end to end (elementwise)."""
    def adjusted(side_points, corner, psi):
        u = side_points - points
        ang = np.arctan2(u[:, 1], u[:, 0])
        at_corner = corner >= 0
        if at_corner.any():
            ang[at_corner] = ang[at_corner] - wrap_quarter(ang[at_corner] - psi[at_corner])
        return ang

    a = adjusted(*left, psi_left)
    b = adjusted(*right, psi_right)
    theta = np.abs(np.mod(a - b + math.pi, 2 * math.pi) - math.pi)
    # a flare end or curvature contact (r = 0 or one touching point): the
    # geometric medial angle is the right one
    degenerate = row_norms(left[0] - right[0]) <= 1e-12
    theta = np.where(degenerate, medial_angle, theta)
    return np.clip(np.floor((math.pi - theta) / QUARTER + 0.5), 0, 2).astype(np.int64)


def _continuous_flow(flow, rho, vertex_contact):
    """While a touching point sits on a concave vertex its cross is fixed, so
    the flow type may only change where ρ jumps: within each run of
    continuous ρ, vertex-contact points take the type of the nearest point
    touching two edges."""
    flow = flow.copy()
    if not vertex_contact.any() or vertex_contact.all():
        return flow  # no point to take a type, or none to take it from
    cuts = np.nonzero(np.abs(np.diff(rho)) > QUARTER / 2)[0] + 1
    for run in np.split(np.arange(len(rho)), cuts):
        free = run[~vertex_contact[run]]
        fixed = run[vertex_contact[run]]
        if len(free) and len(fixed):
            nearest = free[np.argmin(np.abs(fixed[:, None] - free[None, :]), axis=1)]
            flow[fixed] = flow[nearest]
    return flow


def locate_singularities(axis: MedialAxis, strict: bool | None = None) -> Singularities:
    """Singularities of a face from its medial axis (see the module docstring)."""
    b = axis.boundary
    strict = b.options.strict if strict is None else strict
    cross = CrossAngles.of(b)
    tol = 1e-9 * max(b.loop_lengths.max(), 1e-300)
    flows, states = [], []
    pos, typ, host, hidx, hseg = [], [], [], [], []
    slivers = []  # (edge index, edge, sliver, flux, steps) of the slivers that may hold switches
    total = 0.0
    per_point = _per_point(b, cross, axis.edges, tol)
    for ei, e in enumerate(axis.edges):
        (pl, sl, ll), (pr, sr, lr), rho, left_turn, right_turn, vertex_contact, steps, types = per_point(ei)
        flow = _continuous_flow(types, rho, vertex_contact)
        flows.append(FlowField(rho, flow, pl, pr))
        states.append(((pl, sl, ll), (pr, sr, lr)))
        turn = rho[1:] - rho[:-1] + left_turn + right_turn
        k = -turn / QUARTER
        total += float(np.sum(k))
        if strict:
            _check_integral(k, f"medial edge {ei}")
        slivers.extend((ei, e, int(i), int(round(k[i])), bool(steps[i]))
                       for i in np.nonzero((np.abs(k) > 0.5) | steps)[0])
    # the flow switches of all those slivers, searched together
    found = sliver_switches(axis, cross, [(e, i, ki, st) for _, e, i, ki, st in slivers])
    for (ei, _, i, _, _), switches in zip(slivers, found):
        for point, kind in switches:
            pos.append(point)
            typ.append(kind)
            host.append(Host.EDGE)
            hidx.append(ei)
            hseg.append(i)
    # vertex regions (Fig. 8); each vertex visits the edges at it, in order
    n_v = len(axis.vertices)
    at_vertex = [[] for _ in range(n_v)]
    for ei, e in enumerate(axis.edges):
        for end in {int(e.start), int(e.end)}:
            if 0 <= end < n_v:
                at_vertex[end].append(ei)
    for vi, v in enumerate(axis.vertices):
        turn = 0.0
        arrivals, starts = [], []
        for ei in sorted(at_vertex[vi]):
            e = axis.edges[ei]
            (left, right) = states[ei]
            rho = flows[ei].rho
            # round the region counter-clockwise: in from the medial point
            # along one radius, forward along the boundary, out along the other
            if e.start == vi:  # behind position 0: q → L, boundary L → R, R → q (α crossed R to L)
                turn += rho[0]
                arrivals.append(tuple(x[0] for x in left))
                starts.append(tuple(x[0] for x in right))
            if e.end == vi:  # ahead of the last position: q → R, boundary R → L, L → q
                turn -= rho[-1]
                arrivals.append(tuple(x[-1] for x in right))
                starts.append(tuple(x[-1] for x in left))
        if arrivals:
            turn += _boundary_between(cross, arrivals, starts, tol)
        else:  # an isolated vertex (a disc's centre): its region is all the loops it touches
            loops = np.unique(b.curve_loop[v.contacts.curve])
            turn += float(cross.loop_total[loops].sum())
        k = -turn / QUARTER
        total += k
        if strict:
            _check_integral(np.array([k]), f"medial vertex {vi}")
        if abs(k) > 0.5:
            pos.append(np.asarray(v.position, float))
            typ.append(int(round(k)))
            host.append(Host.VERTEX)
            hidx.append(vi)
            hseg.append(-1)
    pos, typ, host, hidx, hseg = _merge_coincident(pos, typ, host, hidx, hseg, 1e-7 * b.diagonal)
    expected = expected_index_sum(b)
    index_sum = int(np.sum(typ)) if typ else 0
    if strict and (index_sum != expected or abs(total - expected) > 1e-6):
        raise SingularityError(f"index theorem fails: Σk = {index_sum} (flux total {total:.6f}) "
                               f"but Σ(2 − n_c) − 4χ = {expected}")
    return Singularities(np.asarray(pos, float).reshape(-1, 2), np.asarray(typ, np.int64),
                         np.asarray(host, np.int64), np.asarray(hidx, np.int64),
                         np.asarray(hseg, np.int64), tuple(flows), index_sum, expected, axis)


TIE = 1e-7  #: radians: a ρ this close to ±π/4 has no one wrapped value


def _settle_end_ties(rho, turns):
    """ρ at an edge's end where the two crosses sit half-way between
    matchings (ρ = ±π/4: a 45° chamfer's flare meeting the inscribed circle
    of its two neighbours). Which of the two wraps rounding picks decides
    whether the end sliver holds a switch, the vertex region taking the
    opposite one: a −1 at the vertex, or a −1 on each flare and a +1 at the
    vertex, by the last bit of the loop's numbering. The end takes the wrap
    that leaves its sliver the smaller flux, so the vertex region keeps it."""
    if len(rho) < 2:
        return rho
    rho = rho.copy()
    for end, inner, sign in ((0, 1, 1.0), (-1, -2, -1.0)):
        if QUARTER / 2 - abs(rho[end]) > TIE:
            continue
        sliver = 0 if end == 0 else len(turns) - 1
        options = (rho[end], rho[end] - math.copysign(QUARTER, rho[end]))
        # the sliver's flux k = −(ρ_i+1 − ρ_i + turns)/(π/2), ρ_end on either side
        flux = [abs(sign * (rho[inner] - r) + turns[sliver]) for r in options]
        rho[end] = options[int(np.argmin(flux))]
    return rho


def _merge_coincident(pos, typ, host, hidx, hseg, tol):
    """Sum singularities at one point (a flow switch exactly at a medial vertex,
    as at the symmetric junctions of a plate with holes, belongs to the vertex);
    drop those that cancel."""
    if not typ:
        return pos, typ, host, hidx, hseg
    groups = []
    for i, p in enumerate(pos):
        for g in groups:
            if np.linalg.norm(pos[g[0]] - p) <= tol:
                g.append(i)
                break
        else:
            groups.append([i])
    out = ([], [], [], [], [])
    for g in groups:
        k = sum(typ[i] for i in g)
        if k == 0:
            continue
        lead = min(g, key=lambda i: (host[i] != Host.VERTEX, i))  # prefer the vertex as host
        for lst, val in zip(out, (pos[lead], k, host[lead], hidx[lead], hseg[lead])):
            lst.append(val)
    return out


def _check_integral(k, where):
    bad = np.abs(k - np.round(k)) > 1e-6
    if bad.any():
        raise SingularityError(f"{where}: flux residual {k[bad][0]:.6f} π/2 is not a whole number")


def _boundary_between(cross: CrossAngles, arrivals, starts, tol) -> float:
    """Boundary turns from each α arrival to the next α start forward along its loop."""
    total = 0.0
    used = set()
    for psi_x, s_x, loop_x in arrivals:
        best, best_j = None, None
        for j, (_, s_y, loop_y) in enumerate(starts):
            if loop_y != loop_x or j in used:
                continue
            length = cross.boundary.loop_lengths[loop_x]
            forward = s_y - s_x
            forward = forward + length if forward < -tol else max(forward, 0.0)
            if best is None or forward < best:
                best, best_j = forward, j
        if best_j is None:
            raise SingularityError("a medial vertex's touching points do not close up along the boundary")
        used.add(best_j)
        psi_y, s_y, _ = starts[best_j]
        # CrossAngles.along on one pair, in plain floats (the same operations)
        lap = float(s_y) - float(s_x) < -tol
        total += float(psi_y) - float(psi_x) + (float(cross.loop_total[loop_x]) if lap else 0.0)
    return total
