"""Optional compiled kernels for :mod:`.smoothing` and :mod:`.tfi` (numba).

Each kernel (in :mod:`._numba_kernels`; the smoothing's integer set-up in
:mod:`._numba_setup`) does the same floating-point operations in the same
order as the numpy code it stands in for, so the results are
bit-identical. :func:`load`, called before each use, binds them
under the policy of stages 1–2 (:mod:`medial_cad.core.jit`): when numba is
in use there (imported by a call on ``jit.MIN_SIZE`` points or more, or
switched on with ``jit.enabled(True)``), or for a mesh of that many nodes;
otherwise — numba missing, ``MEDIAL_CAD_NUMBA=0``, or a small mesh in a
process that has not imported numba, which would cost it a third of a
second — they are None and the numpy code runs.
"""

from __future__ import annotations

__all__ = ["load", "polish_sweeps", "corner_energy", "laplace_sweeps", "greedy_colours", "lbfgs_energy", "transfinite",
           "transfinite_into", "corner_jacobians", "incidence", "free_rows", "first_steps",
           "energy_corners"]

polish_sweeps = corner_energy = laplace_sweeps = greedy_colours = lbfgs_energy = transfinite = None
transfinite_into = corner_jacobians = incidence = free_rows = first_steps = energy_corners = None
LBFGS_MAX = 0  # the longest coordinate vector lbfgs_energy takes
_DOT: dict = {}  # whether numba's np.dot is numpy's here (probed once)


def load(size: int | None = None) -> None:
    """Bind the kernels, or unbind them, for a mesh of ``size`` nodes."""
    global polish_sweeps, corner_energy, laplace_sweeps, greedy_colours, lbfgs_energy, transfinite, transfinite_into
    global corner_jacobians, incidence, free_rows, first_steps, energy_corners, LBFGS_MAX
    from ..core import jit

    k = None
    if jit.kernels(size) is not None:
        try:
            from . import _numba_kernels as k
            from . import _numba_setup as setup
        except ImportError:  # pragma: no cover - numba is optional
            k = None
    if k is None:
        polish_sweeps = corner_energy = laplace_sweeps = greedy_colours = lbfgs_energy = transfinite = None
        transfinite_into = corner_jacobians = incidence = free_rows = first_steps = energy_corners = None
        return
    # the energy kernel's vectorised corner loop gives numpy's numbers
    # (probed once); without it, neither it nor the L-BFGS built on it
    if "energy" not in _DOT:
        from .relaxation import energy_kernel_agrees

        _DOT["energy"] = energy_kernel_agrees(k._corner_energy)
    polish_sweeps, corner_energy = k._polish_sweeps, (k._corner_energy if _DOT["energy"] else None)
    laplace_sweeps, greedy_colours = k._laplace_sweeps, k._greedy_colours
    transfinite, transfinite_into, corner_jacobians = k._transfinite, k._transfinite_into, k._corner_jacobians
    incidence, free_rows = setup._incidence, setup._free_rows
    first_steps, energy_corners = setup._first_steps, setup._energy_corners
    # the whole L-BFGS loop compiled: its dot products are np.dot's in both,
    # the same numbers only where both BLAS libraries agree (probed)
    if "agrees" not in _DOT:
        _DOT["agrees"] = k.dot_agrees()
    lbfgs_energy = k._lbfgs_energy if _DOT["agrees"] and _DOT["energy"] else None
    LBFGS_MAX = k.LBFGS_MAX
