"""View providers (GUI only): blocks coloured one by one, the medial axis as
lines, singularities as points coloured by the sign of k."""

from __future__ import annotations

import colorsys

from .feature import ICON, OVERLAY_TYPE

__all__ = ["attach", "block_colours", "ViewProviderPartition", "ViewProviderOverlay"]

UNPARTITIONED = (0.8, 0.8, 0.8, 0.0)
NEGATIVE = (0.1, 0.3, 1.0, 0.0)  # k < 0, e.g. valence 3
POSITIVE = (1.0, 0.15, 0.1, 0.0)  # k > 0, e.g. valence 5
MEDIAL_AXIS = (0.0, 0.55, 0.2, 0.0)


def block_colours(count: int) -> list:
    """``count`` well separated colours (golden-ratio hues), RGBA in [0, 1]."""
    return [colorsys.hsv_to_rgb((0.61803398875 * i) % 1.0, 0.45, 0.95) + (0.0,) for i in range(count)]


class _ViewProvider:
    def __init__(self, vobj):
        vobj.Proxy = self

    def attach(self, vobj):
        self.Object = vobj.Object

    def getIcon(self):
        return ICON

    def __getstate__(self):
        return None

    def __setstate__(self, state):
        return None

    dumps, loads = __getstate__, __setstate__


class ViewProviderPartition(_ViewProvider):
    """The partition feature: each block face in a colour of its own; the
    overlays as children in the tree."""

    def updateData(self, obj, prop):
        if prop == "FaceBlocks" and obj.ViewObject is not None:
            blocks = list(obj.FaceBlocks)
            if len(blocks) == len(obj.Shape.Faces):
                palette = block_colours(max(blocks, default=-1) + 1)
                obj.ViewObject.DiffuseColor = [palette[b] if b >= 0 else UNPARTITIONED for b in blocks]

    def claimChildren(self):
        return [o for o in self.Object.InList
                if getattr(getattr(o, "Proxy", None), "Type", None) == OVERLAY_TYPE]

    def onDelete(self, vobj, subelements):
        base = vobj.Object.Base[0] if vobj.Object.Base else None
        if base is not None and base.ViewObject is not None:
            base.ViewObject.Visibility = True
        return True


class ViewProviderOverlay(_ViewProvider):
    def updateData(self, obj, prop):
        vobj = obj.ViewObject
        if vobj is None:
            return
        if prop == "Types" and obj.Kind == "Singularities":
            vobj.PointSize = 9
            vobj.PointColorArray = [NEGATIVE if k < 0 else POSITIVE for k in obj.Types] or [NEGATIVE]
        elif prop == "Shape" and obj.Kind == "MedialAxis":
            vobj.LineColor = MEDIAL_AXIS
            vobj.LineWidth = 2


def attach(feature, overlays):
    """Give a new feature and its overlays their view providers."""
    ViewProviderPartition(feature.ViewObject)
    for child in overlays:
        ViewProviderOverlay(child.ViewObject)
