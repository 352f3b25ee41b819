"""The fit's small dense LPs solved by the HiGHS that ``scipy.optimize.linprog`` wraps,
called directly: the same model (the constraint matrix in compressed columns without its
zeros, infinite bounds as ``kHighsInf``) and the options ``linprog(method="highs")``
passes, without its input parsing and per-option checks (about half of a 600-row LP's
time).  Nothing here is trusted; :func:`lp_min` falls back to ``linprog`` if SciPy's
bindings are not where this expects them.
"""

from __future__ import annotations

import numpy as np


def _bindings():
    try:
        from scipy.optimize._highspy import _core
        from scipy.optimize._highspy._core import simplex_constants
        return _core, simplex_constants.SimplexStrategy.kSimplexStrategyDual
    except (ImportError, AttributeError):   # pragma: no cover - another SciPy layout
        return None


_BIND = _bindings()


def lp_min(cost, A_ub, b_ub, lb, ub, presolve: bool = False, duals: bool = False):
    """``min cost.x`` subject to ``A_ub x <= b_ub`` and ``lb <= x <= ub`` (``inf`` for no
    bound): ``x`` at the optimum, or ``None`` unless HiGHS reports it optimal.  The
    solution ``linprog(cost, A_ub=A_ub, b_ub=b_ub, bounds=..., method="highs",
    options={"presolve": presolve})`` returns; ``duals``: ``(x, marginals)``, the rows'
    ``res.ineqlin.marginals``.

    Examples
    --------
    >>> x = lp_min(np.array([-1.0, -1.0]), np.array([[1.0, 2.0], [3.0, 1.0]]),
    ...            np.array([4.0, 6.0]), np.zeros(2), np.full(2, np.inf))
    >>> [round(float(t), 12) for t in x]
    [1.6, 1.2]
    """
    cost = np.asarray(cost, dtype=np.float64)
    A_ub, b_ub = np.asarray(A_ub, dtype=np.float64), np.asarray(b_ub, dtype=np.float64)
    if not (np.all(np.isfinite(cost)) and np.all(np.isfinite(A_ub))
            and np.all(np.isfinite(b_ub))):
        return None   # linprog refuses these (ValueError)
    if _BIND is None:   # pragma: no cover
        from scipy.optimize import linprog
        res = linprog(cost, A_ub=A_ub, b_ub=b_ub, bounds=list(zip(lb, ub)), method="highs",
                      options={"presolve": presolve})
        if res.status != 0:
            return None
        return (res.x, res.ineqlin.marginals) if duals else res.x
    from scipy.sparse import csc_array
    h, dual = _BIND
    inf = h.kHighsInf
    A = csc_array(A_ub)
    m, n = A.shape

    def fin(x, fill):
        x = np.array(x, dtype=np.float64)
        x[np.isinf(x)] = np.sign(x[np.isinf(x)]) * inf
        return x if x.size else np.full(n, fill)

    lp = h.HighsLp()
    lp.num_col_, lp.num_row_ = n, m
    lp.a_matrix_.num_col_, lp.a_matrix_.num_row_ = n, m
    lp.a_matrix_.format_ = h.MatrixFormat.kColwise
    lp.col_cost_ = cost
    lp.col_lower_, lp.col_upper_ = fin(lb, -inf), fin(ub, inf)
    lp.row_lower_ = np.full(m, -inf)
    lp.row_upper_ = fin(b_ub, inf)
    lp.a_matrix_.start_, lp.a_matrix_.index_, lp.a_matrix_.value_ = A.indptr, A.indices, A.data
    highs = h._Highs()
    opts = h.HighsOptions()
    opts.presolve = "on" if presolve else "off"
    opts.highs_debug_level = h.HighsDebugLevel.kHighsDebugLevelNone
    opts.log_to_console = False
    opts.output_flag = False
    opts.simplex_strategy = dual
    if (highs.passOptions(opts) == h.HighsStatus.kError
            or highs.passModel(lp) == h.HighsStatus.kError
            or highs.run() == h.HighsStatus.kError
            or highs.getModelStatus() != h.HighsModelStatus.kOptimal):
        return None
    sol = highs.getSolution()
    x = np.array(sol.col_value)
    return (x, np.array(sol.row_dual)) if duals else x
