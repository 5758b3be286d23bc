"""Optional compiled kernels for :mod:`.smoothing` (numba).

Each kernel does the same floating-point operations in the same order as
the numpy code it stands in for, so the results are bit-identical; when
numba is missing, or ``MEDIAL_CAD_NUMBA=0`` is set, :data:`polish_sweeps`
is None and the numpy code runs.
"""

from __future__ import annotations

import math
import os

__all__ = ["polish_sweeps"]

polish_sweeps = None

if os.environ.get("MEDIAL_CAD_NUMBA", "1") != "0":
    try:
        import numba
    except ImportError:  # pragma: no cover - numba is optional
        numba = None
    if numba is not None:

        @numba.njit(cache=True, inline="always")
        def _sine(ax, ay, bx, by):
            return (ax * by - ay * bx) / math.sqrt((ax * ax + ay * ay) * (bx * bx + by * by) + 1e-300)

        @numba.njit(cache=True)
        def _quality(points, nbr, mask, v, xx, xy):
            out = math.inf
            for w in range(nbr.shape[1]):
                if not mask[v, w]:
                    continue
                p, o, n = nbr[v, w, 0], nbr[v, w, 1], nbr[v, w, 2]
                px, py = points[p, 0], points[p, 1]
                ox, oy = points[o, 0], points[o, 1]
                nx, ny = points[n, 0], points[n, 1]
                q = min(min(_sine(nx - xx, ny - xy, px - xx, py - xy), _sine(ox - nx, oy - ny, xx - nx, xy - ny)),
                        _sine(xx - px, xy - py, ox - px, oy - py))
                if q < out:
                    out = q
            return out

        @numba.njit(cache=True)
        def _polish_sweeps(points, nbr, mask, order, starts, step, smallest, level, dirs, sweeps, current, stale):
            qual = dirs[:, 0].copy()
            for _ in range(sweeps):
                moved = False
                for c in range(len(starts) - 1):
                    for i in range(starts[c], starts[c + 1]):
                        v = order[i]
                        if not step[v] > smallest[v]:
                            continue
                        if stale[v]:
                            current[v] = _quality(points, nbr, mask, v, points[v, 0], points[v, 1])
                            stale[v] = False
                        now = current[v]
                        if not now < level:
                            continue
                        moved = True
                        x0, y0, s = points[v, 0], points[v, 1], step[v]
                        for d in range(len(dirs)):
                            qual[d] = _quality(points, nbr, mask, v, x0 + s * dirs[d, 0], y0 + s * dirs[d, 1])
                        best, top = 0, qual[0]
                        for d in range(1, len(dirs)):
                            if qual[d] > top:
                                best, top = d, qual[d]
                        if top > min(now, level) + 1e-9 and top > now:
                            points[v, 0] = x0 + s * dirs[best, 0]
                            points[v, 1] = y0 + s * dirs[best, 1]
                            for w in range(nbr.shape[1]):
                                for k in range(3):
                                    stale[nbr[v, w, k]] = True
                            stale[v] = False
                            current[v] = top
                            step[v] = s * 1.5
                        else:
                            step[v] = s * 0.5
                if not moved:
                    break

        polish_sweeps = _polish_sweeps
