"""Kernel-neutral clean-up of loops read from a CAD kernel."""

from __future__ import annotations

import numpy as np

from ..core.geometry import Line

__all__ = ["close_joins"]


def close_joins(loop, tols):
    """A line's end moved onto its neighbour's where the two are apart by no
    more than their shared vertex's tolerance (OCC counts them joined; a
    STEP reader's repair leaves such gaps next to arcs) and by 1e-3 of the
    line's length at most. ``tols[k]``: the vertex where curve k starts."""
    out = list(loop)
    for k in range(len(out)):
        nxt = (k + 1) % len(out)
        a, b = out[k], out[nxt]
        gap = float(np.hypot(*(a.end - b.start)))
        if not 0.0 < gap <= 2 * tols[nxt]:
            continue
        if isinstance(b, Line) and gap <= 1e-3 * b.length:
            out[nxt] = Line(a.end, b.p1)
        elif isinstance(a, Line) and gap <= 1e-3 * a.length:
            out[k] = Line(a.p0, b.start)
    return out
