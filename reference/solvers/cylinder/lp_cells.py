"""LP cells of the cylinder branch and bound: the reference offset, the box, the tilt and
the dual weights of :mod:`reference.verifier.cylinder_lp` for a cell near the optimum.

Nothing here is trusted: HiGHS (``scipy.optimize.linprog``) solves the linear model in
floats, the active set is polished by a small linear solve so that the weights are optimal
to rounding, and the verifier's exact bound decides what the cell is worth.
"""

from __future__ import annotations

from fractions import Fraction
import math

import numpy as np

from reference.exact.numbers import float_up
from reference.verifier.cylinder_cells import cell_coordinates
from reference.verifier.cylinder_lp import FACES, lp_cell_lower, MAX_TILT, read_lp


def _model(A3, cbar, T):
    """Float model of the verifier's functions: tangent ``g``, ``m``, the gradients of
    ``kappa l_i`` and of ``v_j`` in ``(delta, tau)``."""
    P = A3[:, :2] - np.asarray(cbar, float)
    w = A3[:, 2]
    m = np.hypot(P[:, 0], P[:, 1])
    g = P / np.maximum(m, 1e-300)[:, None]
    kappa = 1 - T * T / 2
    grad_v = -np.column_stack([g, w[:, None] * g])
    return kappa * m, kappa * grad_v, m, grad_v


def _solve(A3, cbar, h, T, mc, fix=None):
    """The linear model's minimum over the box (``fix = (k, sigma)``: on that face), with
    polished weights: ``(value, delta, tau, y, z)`` in floats, or ``None``."""
    from scipy.optimize import linprog
    L0, Lg, V0, Vg = _model(A3, cbar, T)
    n = len(L0)
    R0 = float(np.mean(V0))
    hw = np.array([h, h, T, T], float)
    S = Lg * hw          # scaled variables xi in [-1, 1]^4
    Sv = Vg * hw
    scale = max(float(np.ptp(V0)), float(np.abs(S).max()), 1e-300)
    rows = [np.hstack([S, -np.ones((n, 1))] + ([] if mc else [np.zeros((n, 1))]))]
    rhs = [R0 - L0]
    if not mc:
        rows.append(np.hstack([-Sv, np.zeros((n, 1)), np.ones((n, 1))]))
        rhs.append(V0 - R0)
    Aub = np.vstack(rows) / scale
    bub = np.concatenate(rhs) / scale
    cost = [0, 0, 0, 0, 1] + ([] if mc else [-1])
    bounds = [(-1, 1)] * 4 + [(None, None)] * (1 if mc else 2)
    if fix is not None:
        bounds[fix[0]] = (fix[1], fix[1])
    try:
        res = linprog(cost, A_ub=Aub, b_ub=bub, bounds=bounds, method="highs")
    except ValueError:
        return None
    if res.status != 0:
        return None
    marg = -np.asarray(res.ineqlin.marginals)
    y, z = np.maximum(marg[:n], 0), (np.maximum(marg[n:], 0) if not mc else np.zeros(0))
    xi = res.x[:4]
    # polish: on the support, the weights solving sum y = sum z = 1 and a zero gradient in
    # every coordinate not at a bound
    free = [k for k in range(4) if abs(xi[k]) < 1 - 1e-9 and not (fix and fix[0] == k)]
    sy = np.flatnonzero(y > 1e-9 * max(y.max(), 1e-300))
    sz = np.flatnonzero(z > 1e-9 * max(z.max(), 1e-300)) if not mc else np.zeros(0, int)
    M, b = [], []
    M.append(np.concatenate([np.ones(sy.size), np.zeros(sz.size)]))
    b.append(1.0)
    if not mc:
        M.append(np.concatenate([np.zeros(sy.size), np.ones(sz.size)]))
        b.append(1.0)
    for k in free:
        M.append(np.concatenate([S[sy, k], -Sv[sz, k]]) / scale)
        b.append(0.0)
    sol = np.linalg.lstsq(np.array(M), np.array(b), rcond=None)[0]
    if np.all(sol >= 0) and np.all(np.isfinite(sol)):
        y2, z2 = np.zeros(n), np.zeros(z.size)
        y2[sy], z2[sz] = sol[:sy.size], sol[sy.size:]
        y, z = y2, z2
    val = float(res.x[4] + R0) if mc else float(res.x[4] - res.x[5])
    return val, xi[:2] * h, xi[2:] * T, y, z


def propose(ps, cell, C, method: str, target: float, slack: float, hb: float):
    """An LP cell ``cell + [lp]`` and its exact bound (the verifier's), or ``None`` when the
    cell is too wide or its linear model cannot reach ``target``.

    Parameters
    ----------
    ps : PointSet
    cell : list
        ``[face, level, i, j, X, Y, subset]`` (floats ``X, Y``).
    C : sequence of Fraction
        The claimed axis point.
    method : {"MZ", "MC"}
    target, slack : float
        The verifier's target and slack for the claim.
    hb : float
        Half-width of the first box of offsets.

    Examples
    --------
    Eight points of a unit circle at heights 0 and 1, a cell of ``1e-6`` rad about ``e_z``:

    >>> import numpy as np
    >>> from reference.exact.points import PointSet
    >>> t = np.arange(8) * np.pi / 4
    >>> ps = PointSet(np.array([[np.cos(a), np.sin(a), z] for z in (0.0, 1.0) for a in t]))
    >>> got = propose(ps, [2, 20, 2 ** 19, 2 ** 19, 0.0, 0.0, list(range(16))],
    ...               [Fraction(0)] * 3, "MC", 1.0 - 1e-9, 1e-9, 1e-3)
    >>> bound, cell = got
    >>> 1.0 - 1e-9 <= bound <= 1.0, sorted(cell[7])
    (True, ['center', 'duals', 'h', 'tilt'])
    """
    mc = method == "MC"
    f, k, i, j, X, Y, sub = cell[:7]
    got = cell_coordinates(ps, (f, k, i, j, Fraction(X), Fraction(Y), sub), C)
    if got is None:
        return None
    pts, sin_hi, omc_hi = got
    if not 1 - omc_hi > 0:
        return None
    T = float_up(sin_hi / (1 - omc_hi))  # the verifier's tilt bound
    if not T <= float(MAX_TILT) / 2:
        return None
    A3 = np.array([[float(t) for t in p] for p in pts])
    cbar = np.zeros(2)
    for box in (hb, hb * 1e-3):
        r = _solve(A3, cbar, box, T, mc)
        if r is None:
            return None
        cbar = cbar + r[1]
    r = _solve(A3, cbar, hb * 1e-6, T, mc)
    if r is None:
        return None
    val = r[0]
    margin = val - target
    if not margin > 0:
        return None
    P = A3[:, :2] - cbar
    m = np.hypot(P[:, 0], P[:, 1])
    mmin, wmax = float(m.min()), float(np.abs(A3[:, 2]).max())
    e = max(margin, slack) / 6
    if not (mmin > 0 and m.max() * T * T / 2 < e):
        return None
    h = (math.sqrt(2 * mmin * e) - wmax * T) / math.sqrt(2)
    if not h > 0:
        return None
    sols = [_solve(A3, cbar, h, T, mc)] + [_solve(A3, cbar, h, T, mc, fix) for fix in FACES]
    if any(s is None for s in sols):
        return None
    tilt = np.clip(sols[0][2], -T, T)
    lp = {"center": [float(cbar[0]), float(cbar[1])], "h": float(h),
          "tilt": [float(tilt[0]), float(tilt[1])],
          "duals": [[[float(x) for x in s[3]], [float(x) for x in s[4]]] for s in sols]}
    parsed = read_lp(lp, len(pts), mc)
    bound = lp_cell_lower(pts, parsed, sin_hi, omc_hi, target, mc)
    return bound, list(cell[:7]) + [lp]


def polish_axis(v, o, a, method: str, k: int = 12):
    """The axis moved to the minimum of the linear model on nested boxes (relative sizes
    ``1e-5 .. 1e-11``): HiGHS solves each to its tolerance relative to the box, so the
    nested boxes reach the float resolution the sequential LP's single box does not.
    Returns ``(o, a)``, unchanged unless the float zone about the new axis is smaller.

    Examples
    --------
    >>> t = np.arange(12) * np.pi / 6
    >>> v = np.array([[np.cos(a), np.sin(a), z] for z in (0.0, 2.0) for a in t])
    >>> o, a = polish_axis(v, np.array([1e-6, 0, 1.0]), np.array([1e-6, 0, 1.0]), "MZ")
    >>> bool(np.abs(o[:2]).max() < 1e-12 and abs(a[0] / a[2]) < 1e-12)
    True
    """
    from reference.solvers.cylinder._common import distances, frame
    mc = method == "MC"

    def value(o_, a_):
        d, _ = distances(v, o_, a_)
        return float(d.max() - (0.0 if mc else d.min()))

    best = value(o, a)
    for rel in (1e-5, 1e-7, 1e-9, 1e-11, 1e-12):
        a1, e1, e2 = frame(a)
        c = v - o
        x, y, w = c @ e1, c @ e2, c @ a1
        d = np.hypot(x, y)
        order = np.argsort(d)
        idx = order[::-1][:k] if mc else np.concatenate([order[::-1][:k], order[:k]])
        A3 = np.column_stack([x, y, w])[np.unique(idx)]
        R = float(d.max())
        r = _solve(A3, np.zeros(2), rel * R, rel * R / max(float(np.abs(w).max()), 1e-300), mc)
        if r is None:
            break
        o2 = o + r[1][0] * e1 + r[1][1] * e2
        a2 = a1 + r[2][0] * e1 + r[2][1] * e2
        a2 = a2 / np.linalg.norm(a2)
        val = value(o2, a2)
        if val < best:
            o, a, best = o2, a2, val
    return o, a
