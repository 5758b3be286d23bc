"""Plots (matplotlib, the ``viz`` extra; imported lazily)."""

from .plot import plot_decomposition, plot_medial_axis, plot_singularities

__all__ = ["plot_medial_axis", "plot_singularities", "plot_decomposition"]
