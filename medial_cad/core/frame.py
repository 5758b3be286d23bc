"""The plane of a face."""

from __future__ import annotations

import dataclasses

import numpy as np

__all__ = ["Frame"]


@dataclasses.dataclass(frozen=True)
class Frame:
    """The plane of a face: ``origin + x * x_axis + y * y_axis`` in 3-D."""

    origin: tuple = (0.0, 0.0, 0.0)
    x_axis: tuple = (1.0, 0.0, 0.0)
    y_axis: tuple = (0.0, 1.0, 0.0)

    @property
    def normal(self) -> np.ndarray:
        return np.cross(self.x_axis, self.y_axis)

    def to_3d(self, points) -> np.ndarray:
        """Local (k, 2) points to global (k, 3) points."""
        p = np.atleast_2d(np.asarray(points, dtype=float))
        return (np.asarray(self.origin) + p[:, :1] * np.asarray(self.x_axis)
                + p[:, 1:2] * np.asarray(self.y_axis))

    def to_2d(self, points) -> np.ndarray:
        """Global (k, 3) points to local (k, 2) points (projected on the plane)."""
        p = np.atleast_2d(np.asarray(points, dtype=float)) - np.asarray(self.origin)
        return np.column_stack([p @ np.asarray(self.x_axis), p @ np.asarray(self.y_axis)])
