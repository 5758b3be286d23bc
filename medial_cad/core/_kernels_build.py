"""Numba kernels of :mod:`.medial_build` and :mod:`.graphs` (see
:mod:`.jit`): the triangles' circles, the classification of their edges
and connected components. Imported only through :func:`.jit.kernels`."""

from __future__ import annotations

import math

import numba
import numpy as np

__all__ = ["circumcircles", "classify_edges", "components", "cluster_links", "hug_and_ears"]

TWO_PI = 2 * math.pi
_jit = numba.njit(cache=True, nogil=True, error_model="numpy")


@_jit
def circumcircles(x, y, T):
    """medial_build.circumcircles: centres (m, 2) and radii (m,)."""
    m = T.shape[0]
    centre = np.empty((m, 2))
    radius = np.empty(m)
    for t in range(m):
        ax, ay = x[T[t, 0]], y[T[t, 0]]
        bx, by = x[T[t, 1]] - ax, y[T[t, 1]] - ay
        cx, cy = x[T[t, 2]] - ax, y[T[t, 2]] - ay
        d = 2.0 * (bx * cy - by * cx)
        bb = bx * bx + by * by
        cc = cx * cx + cy * cy
        ux = (cy * bb - by * cc) / d
        uy = (bx * cc - cx * bb) / d
        centre[t, 0] = ax + ux
        centre[t, 1] = ay + uy
        radius[t] = math.hypot(ux, uy)
    return centre, radius


@_jit
def classify_edges(T, nb, x, y, cx, cy, R, nxt, loop, arclength, loop_lengths, loop_offsets, cum, slack, tol):
    """Builder.__init__'s edge classes, (m, 3) each (edge j runs from vertex
    j+1 to j+2): boundary segment, its index in the neighbour across
    (``back``), contact, gap."""
    m = T.shape[0]
    is_bnd = np.zeros((m, 3), dtype=np.bool_)
    back = np.empty((m, 3), dtype=np.int64)
    raw = np.zeros((m, 3), dtype=np.bool_)
    for t in range(m):
        for j in range(3):
            a, b = T[t, (j + 1) % 3], T[t, (j + 2) % 3]
            is_bnd[t, j] = nxt[a] == b or nxt[b] == a
            u = nb[t, j] if nb[t, j] >= 0 else 0
            back[t, j] = 0 if nb[u, 0] == t else (1 if nb[u, 1] == t else 2)
            if is_bnd[t, j] or loop[a] != loop[b]:
                continue
            # medial_build.same_contact (helpers with array arguments would
            # cost reference counting on every call: written out here)
            lp = loop[a]
            length = loop_lengths[lp]
            forward_len = (arclength[b] - arclength[a]) % length  # as np.mod
            r = R[t]
            bound = r * TWO_PI * (1 + tol) + slack
            if not (forward_len <= bound or (length - forward_len) <= bound):
                continue
            vax, vay = x[a] - cx[t], y[a] - cy[t]
            vbx, vby = x[b] - cx[t], y[b] - cy[t]
            phi = math.atan2(vax * vby - vay * vbx, vax * vbx + vay * vby) % TWO_PI
            # corners strictly inside the forward paths a -> b and b -> a
            base = loop_offsets[lp]
            size = loop_offsets[lp + 1] - base
            off = base + lp
            la, lb = a - base, b - base
            after_a, after_b = cum[off + min(la + 1, size)], cum[off + min(lb + 1, size)]
            ab = cum[off + lb] - after_a if la < lb else (cum[off + size] - after_a) + cum[off + lb]
            ba = cum[off + la] - after_b if lb < la else (cum[off + size] - after_b) + cum[off + la]
            fwd = forward_len <= r * phi * (1 + tol) + slack and ab == 0
            bwd = (length - forward_len) <= r * (TWO_PI - phi) * (1 + tol) + slack and ba == 0
            raw[t, j] = fwd or bwd
    contact = np.zeros((m, 3), dtype=np.bool_)
    gap = np.zeros((m, 3), dtype=np.bool_)
    for t in range(m):
        for j in range(3):
            if is_bnd[t, j]:
                continue
            u = nb[t, j]
            c = raw[t, j] or (u >= 0 and raw[u, back[t, j]])
            contact[t, j] = c
            gap[t, j] = not c
    return is_bnd, back, contact, gap


@_jit
def components(n, pairs):
    """graphs.components: the component label of each of n items joined
    by ``pairs`` (k, 2), numbered as scipy's connected_components numbers
    them (in order of each component's lowest item)."""
    parent = np.arange(n)
    for k in range(pairs.shape[0]):
        a, b = pairs[k, 0], pairs[k, 1]
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        while parent[b] != b:
            parent[b] = parent[parent[b]]
            b = parent[b]
        if a != b:
            if a < b:
                parent[b] = a
            else:
                parent[a] = b
    label = np.full(n, -1, dtype=np.int64)
    count = 0
    for i in range(n):
        r = i
        while parent[r] != r:
            r = parent[r]
        if label[r] < 0:
            label[r] = count
            count += 1
        label[i] = label[r]
    return label


@_jit
def cluster_links(nb, cx, cy, R, contact, gap, back, T, diag):
    """Builder.cluster's merge and links: each inner edge once (from its
    lower triangle, in row order), merged where a contact or where a gap's
    two circumcentres coincide; (label (m,), links (L, 2), their triangles
    (L, 2), edge columns (L,), left/right samples out of either side (L, 2)
    each)."""
    m = nb.shape[0]
    pairs = np.empty((3 * m, 2), dtype=np.int64)
    k = 0
    for t in range(m):
        for j in range(3):
            u = nb[t, j]
            if u <= t:
                continue
            dx, dy = cx[t] - cx[u], cy[t] - cy[u]
            close = math.sqrt(dx * dx + dy * dy) <= 1e-9 * max(R[t], R[u]) + 1e-12 * diag
            if contact[t, j] or (gap[t, j] and close):
                pairs[k, 0], pairs[k, 1] = t, u
                k += 1
    label = components(m, pairs[:k])
    links = np.empty((3 * m, 2), dtype=np.int64)
    tris = np.empty((3 * m, 2), dtype=np.int64)
    cols = np.empty(3 * m, dtype=np.int64)
    sx = np.empty((3 * m, 2), dtype=np.int64)
    sy = np.empty((3 * m, 2), dtype=np.int64)
    k = 0
    for t in range(m):
        for j in range(3):
            u = nb[t, j]
            if u <= t or not gap[t, j] or label[t] == label[u]:
                continue
            jw = back[t, j]
            links[k, 0], links[k, 1] = label[t], label[u]
            tris[k, 0], tris[k, 1] = t, u
            cols[k] = j
            sx[k, 0], sx[k, 1] = T[t, (j + 2) % 3], T[t, (j + 1) % 3]
            sy[k, 0], sy[k, 1] = T[u, (jw + 2) % 3], T[u, (jw + 1) % 3]
            k += 1
    return label, links[:k].copy(), tris[:k].copy(), cols[:k].copy(), sx[:k].copy(), sy[:k].copy()


@_jit
def hug_and_ears(T, is_bnd, nxt, seg_mid, seg_len, cx, cy, R, label, n_clusters, hug_tol, diag,
                 corner_of_sample, convex):
    """Builder.cluster's hugging extent of every cluster (n_clusters,), the
    hugging (triangle, segment) pairs (h,) each, and the convex corner of
    each cluster's last ear (-1 if none)."""
    m = T.shape[0]
    extent = np.zeros(n_clusters)
    hug_t = np.empty(3 * m, dtype=np.int64)
    hug_s = np.empty(3 * m, dtype=np.int64)
    h = 0
    for t in range(m):
        for j in range(3):
            if not is_bnd[t, j]:
                continue
            ea, eb = T[t, (j + 1) % 3], T[t, (j + 2) % 3]
            seg = ea if nxt[ea] == eb else eb
            mx, my = seg_mid[seg, 0] - cx[t], seg_mid[seg, 1] - cy[t]
            if abs(math.sqrt(mx * mx + my * my) - R[t]) <= hug_tol * R[t] + 1e-13 * diag:
                extent[label[t]] += seg_len[seg]
                hug_t[h], hug_s[h] = t, seg
                h += 1
    rmax = np.zeros(n_clusters)
    for t in range(m):
        rmax[label[t]] = max(rmax[label[t]], R[t])
    for c in range(n_clusters):
        extent[c] = extent[c] / max(rmax[c], 1e-300) if rmax[c] > 0 else 0.0
    ear_corner = np.full(n_clusters, -1, dtype=np.int64)
    for t in range(m):
        if int(is_bnd[t, 0]) + int(is_bnd[t, 1]) + int(is_bnd[t, 2]) < 2:
            continue
        for j in range(3):
            ci = corner_of_sample[T[t, j]]
            if ci >= 0 and is_bnd[t, (j + 1) % 3] and is_bnd[t, (j + 2) % 3] and convex[ci]:
                ear_corner[label[t]] = ci
    return extent, hug_t[:h].copy(), hug_s[:h].copy(), ear_corner
