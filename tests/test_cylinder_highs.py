"""The cylinder solvers' direct HiGHS call (``_highs.lp_min``) returns what
``scipy.optimize.linprog(method="highs")`` returns: the same solution and row marginals,
bit for bit, on random dense LPs of the fit's and the LP cells' shapes, and no solution
where linprog reports none (infeasible, unbounded) or refuses the input (NaN).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import linprog

from reference.solvers.cylinder._highs import lp_min


def _case(rng, m, n, kind):
    A = rng.normal(size=(m, n))
    A[rng.uniform(size=A.shape) < 0.1] = 0.0          # explicit zeros, dropped as linprog does
    b = rng.uniform(0.5, 2.0, m)
    c = rng.normal(size=n)
    lo = np.where(rng.uniform(size=n) < 0.5, -rng.uniform(0.5, 2, n), -np.inf)
    hi = np.where(rng.uniform(size=n) < 0.5, rng.uniform(0.5, 2, n), np.inf)
    if kind == "infeasible":
        A = np.vstack([A, -A[:1]])
        b = np.concatenate([b, [-b[0] - 1.0]])
    elif kind == "unbounded":
        A, b, lo, hi = A[:, :1] * 0 + 1, b, np.full(n, -np.inf), np.full(n, np.inf)
        A = np.hstack([A, np.zeros((m, n - 1))])
        c = np.zeros(n)
        c[-1] = -1.0
    return c, A, b, lo, hi


@pytest.mark.parametrize("presolve", [False, True])
@pytest.mark.parametrize("kind", ["bounded", "infeasible", "unbounded"])
def test_direct_highs_is_linprog(presolve, kind):
    rng = np.random.default_rng(5 + presolve)
    for _ in range(12):
        m, n = int(rng.integers(8, 300)), int(rng.choice([5, 6]))
        c, A, b, lo, hi = _case(rng, m, n, kind)
        if kind == "bounded":   # the fit's box: every variable bounded, a bounded optimum
            lo, hi = np.maximum(lo, -3.0), np.minimum(hi, 3.0)
        bounds = [(None if np.isinf(a) else a, None if np.isinf(z) else z) for a, z in zip(lo, hi)]
        res = linprog(c, A_ub=A, b_ub=b, bounds=bounds, method="highs",
                      options={"presolve": presolve})
        got = lp_min(c, A, b, lo, hi, presolve=presolve, duals=True)
        assert (res.status == 0) == (got is not None)
        if got is not None:
            assert np.array_equal(got[0], res.x)
            assert np.array_equal(got[1], res.ineqlin.marginals)
            assert np.array_equal(lp_min(c, A, b, lo, hi, presolve=presolve), res.x)
        assert (kind == "bounded") == (got is not None)


def test_nan_input_is_no_solution():
    A = np.array([[1.0, np.nan], [1.0, 1.0]])
    assert lp_min(np.ones(2), A, np.ones(2), np.zeros(2), np.ones(2)) is None
