"""``scipy.optimize.milp`` for the interval assignment's small problems, with
less of scipy's per-call work.

:func:`scipy.optimize.milp` hands every problem to HiGHS through scipy's
own binding (``scipy.optimize._highspy``) after checking and converting its
arguments, and reads back duals, slacks and bound multipliers besides the
solution. On the assignment's problems (10 to 400 columns) that costs 0.3
to 1 ms a call, a third to a half of the whole call, once or more a mesh. :func:`milp`
here passes the same model with the same options to the same binding
(what ``milp`` and its ``_highs_wrapper`` do, step for step, in the same
order) and reads back the status, the solution and the objective only, so
HiGHS solves the same problem and returns the same optimum. It also makes
the options object once per set of options, and keeps one solver per
thread, cleared before each problem, where milp makes both anew (~120 µs a
call). Where that
binding is not there in the expected form (another scipy), it is
``scipy.optimize.milp`` itself.
"""

from __future__ import annotations

import functools
import threading
import types

import numpy as np

__all__ = ["milp"]


_BROKEN: list = []  # set once the binding failed in a call: scipy's milp from then on

_LOCAL = threading.local()  # each thread's solver object (see _solver)


@functools.lru_cache(maxsize=None)
def _binding():
    """scipy's HiGHS binding where it has everything :func:`milp` uses, else None."""
    if _BROKEN:  # pragma: no cover
        return None
    try:
        from scipy.optimize._highspy import _core
    except ImportError:  # pragma: no cover - scipy before 1.15
        return None
    names = ("HighsLp", "_Highs", "HighsOptions", "HighsVarType", "MatrixFormat", "HighsModelStatus",
             "HighsStatus")
    if not all(hasattr(_core, n) for n in names):  # pragma: no cover - another layout
        return None
    status = _core.HighsModelStatus
    if not all(hasattr(status, n) for n in ("kOptimal", "kInfeasible", "kUnbounded", "kModelError",
                                            "kTimeLimit", "kIterationLimit")):  # pragma: no cover
        return None
    return _core


def milp(c, *, integrality=None, bounds=None, constraints=None, options=None):
    """``scipy.optimize.milp(c, integrality=..., bounds=..., constraints=...,
    options=...)`` for one ``LinearConstraint`` and a ``Bounds``: a
    namespace with ``status`` (scipy's codes: 0 optimal, 1 limit, 2
    infeasible, 3 unbounded, 4 other), ``x`` (None without an optimum) and
    ``fun``."""
    h = _binding()
    if h is not None and constraints is not None and bounds is not None:
        try:
            return _direct(h, c, integrality, bounds, constraints, options)
        except (AttributeError, TypeError):  # pragma: no cover - a binding that changed its ways
            _binding.cache_clear()
            _BROKEN.append(True)
    from scipy.optimize import milp as scipy_milp

    return scipy_milp(c, integrality=integrality, bounds=bounds, constraints=constraints, options=options)


def _direct(h, c, integrality, bounds, constraints, options):
    """:func:`milp` through the binding ``h``."""
    from scipy.sparse import csc_array

    # milp's _milp_iv: the same conversions
    c = np.atleast_1d(c).astype(np.float64)
    integrality = np.broadcast_to(0 if integrality is None else integrality, c.shape).astype(np.uint8)
    lb = np.broadcast_to(bounds.lb, c.shape).astype(np.float64)
    ub = np.broadcast_to(bounds.ub, c.shape).astype(np.float64)
    a = constraints.A if type(constraints.A) is csc_array else csc_array(constraints.A)
    b_l = np.atleast_1d(constraints.lb).astype(np.float64)
    b_u = np.atleast_1d(constraints.ub).astype(np.float64)
    settings = {"log_to_console": False, **(options or {})}
    # _highs_wrapper: the model, then the options, in the same order
    numcol, numrow = c.size, b_u.size
    lp = h.HighsLp()
    lp.num_col_ = numcol
    lp.num_row_ = numrow
    lp.a_matrix_.num_col_ = numcol
    lp.a_matrix_.num_row_ = numrow
    lp.a_matrix_.format_ = h.MatrixFormat.kColwise
    lp.col_cost_ = c
    lp.col_lower_ = lb
    lp.col_upper_ = ub
    lp.row_lower_ = b_l
    lp.row_upper_ = b_u
    lp.a_matrix_.start_ = a.indptr
    lp.a_matrix_.index_ = a.indices
    lp.a_matrix_.value_ = a.data.astype(np.float64)
    kinds = _var_types(h)
    lp.integrality_ = [kinds[i] if i < len(kinds) else h.HighsVarType(i) for i in integrality.tolist()]
    highs = _solver(h)
    settings = tuple(settings.items())
    try:
        highs_options = _options(h, settings)
    except TypeError:  # an unhashable option value: made for this call alone
        highs_options = _options.__wrapped__(h, settings)
    done = types.SimpleNamespace(status=4, x=None, fun=None)
    if highs.passOptions(highs_options) == h.HighsStatus.kError:  # pragma: no cover - options are ours
        return done
    if highs.passModel(lp) == h.HighsStatus.kError:  # pragma: no cover - a model milp would refuse too
        done.status = 2  # milp's code for HiGHS's kModelError
        return done
    if highs.run() == h.HighsStatus.kError:  # pragma: no cover
        return done
    model = highs.getModelStatus()
    info = highs.getInfo()
    ms = h.HighsModelStatus
    done.status = {ms.kOptimal: 0, ms.kTimeLimit: 1, ms.kIterationLimit: 1, ms.kInfeasible: 2,
                   ms.kModelError: 2, ms.kUnbounded: 3}.get(model, 4)
    # (a MIP stopped at a limit with an incumbent has one too; these run to the end)
    if model == ms.kOptimal:
        done.x = np.array(highs.getSolution().col_value)
        done.fun = info.objective_function_value
    return done


@functools.lru_cache(maxsize=None)
def _var_types(h) -> tuple:
    """``h.HighsVarType(i)`` for i = 0 … 3 (continuous, integer, semi-continuous,
    semi-integer: milp's integrality codes), made once: a list of them per
    call cost ~0.5 µs a column."""
    return tuple(h.HighsVarType(i) for i in range(4))


@functools.lru_cache(maxsize=64)
def _options(h, settings: tuple):
    """The ``h.HighsOptions`` with ``settings`` ((name, value) pairs, in
    order; None values left out, as the wrapper does), made once per
    settings: ``passOptions`` copies them into the solver, and making one
    costs ~50 µs."""
    highs_options = h.HighsOptions()
    for key, val in settings:
        if val is not None:
            setattr(highs_options, key, val)
    return highs_options


def _solver(h):
    """This thread's ``h._Highs()``, cleared (model, solver state and
    options: as a new one; making one costs ~70 µs, clearing one ~1 µs).
    The same answers as a new solver's, bit for bit: the fingerprint of the
    paper set and 200 generated faces, and the test against milp."""
    highs = getattr(_LOCAL, "highs", None)
    if highs is None or getattr(_LOCAL, "binding", None) is not h:
        highs = _LOCAL.highs = h._Highs()
        _LOCAL.binding = h
    else:
        highs.clear()
    return highs
