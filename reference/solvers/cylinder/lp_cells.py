"""LP cells of the cylinder branch and bound: the reference offset, the box, the tilt and
the dual weights of :mod:`reference.verifier.cylinder_lp` for a cell near the optimum.

Nothing here is trusted: HiGHS (``scipy.optimize.linprog``) solves the linear model in
floats, the active set is polished by a small linear solve so that the weights are optimal
to rounding, and the verifier's exact bound decides what the cell is worth.
"""

from __future__ import annotations

from fractions import Fraction
from itertools import product
import math

import numpy as np

from reference.exact.numbers import float_up
from reference.solvers.cylinder._highs import lp_min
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
    # linprog(method="highs")'s solution and marginals, HiGHS called directly (_highs)
    got = lp_min(cost, Aub, bub, [-math.inf if t[0] is None else t[0] for t in bounds],
                 [math.inf if t[1] is None else t[1] for t in bounds], presolve=True,
                 duals=True)
    if got is None:
        return None
    x, marg = got[0], -got[1]
    y, z = np.maximum(marg[:n], 0), (np.maximum(marg[n:], 0) if not mc else np.zeros(0))
    xi = x[:4]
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
    val = float(x[4] + R0) if mc else float(x[4] - x[5])
    return val, xi[:2] * h, xi[2:] * T, y, z


def _coordinates(ps, cell, C):
    """The cell's exact subset coordinates, angle bounds, the verifier's tilt bound ``T``
    and the coordinates as floats, or ``None`` when the cell is too wide for an LP part."""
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
    return pts, sin_hi, omc_hi, T, np.array([[float(t) for t in p] for p in pts])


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
    got = _coordinates(ps, cell, C)
    if got is None:
        return None
    pts, sin_hi, omc_hi, T, A3 = got
    cbar = np.zeros(2)
    for box in (hb, hb * 1e-3):
        r = _solve(A3, cbar, box, T, mc)
        if r is None:
            return None
        cbar = cbar + r[1]
        # the curvature test below, on the first box's margin with a factor 4 to spare (the
        # smaller boxes move the margin by far less: the same three digits on the bench),
        # ends a hopeless cell after one LP instead of three
        if box == hb and not float(np.hypot(*(A3[:, :2] - cbar).T).max()) * T * T / 2 < (
                4 * max(r[0] - target, slack) / 6):
            return None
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


def _sharp_weights(A3, h, T, mc, tol):
    """Weights of the sharp sub-boxes split at 0 (:func:`reference.verifier.cylinder_lp.
    sharp_lower`) over the points active at 0 (within ``tol`` of the largest ``l_i`` /
    least ``v_j``), so that every ``A_k(0)`` is the model's value at 0 whatever the
    weights: for each of the 16 sub-boxes the weights maximising the least growth margin
    ``A_k(v) - A_k(0) - Q(v)`` over its vertices ``v != 0`` (scaled to the growth terms,
    so that HiGHS' tolerances are relative to them), one HiGHS call for the 16
    independent blocks.  Returns ``(estimate, duals)`` (floats: the value at 0 plus the
    least margin if negative; the verifier's exact bound decides) or ``None``."""
    from scipy.optimize import linprog
    from scipy.sparse import block_diag
    P, w = A3[:, :2], A3[:, 2]
    m = np.hypot(P[:, 0], P[:, 1])
    if not m.min() > 0:
        return None
    g = P / m[:, None]
    G = -np.column_stack([g, w[:, None] * g])           # gradient of l_i (and of v_i)
    out = np.flatnonzero(m >= m.max() - tol)
    inn = np.zeros(0, int) if mc else np.flatnonzero(m <= m.min() + tol)
    wmax = float(np.abs(w).max())
    K = (float(m.max()) + math.sqrt(2) * (h + wmax * T)) / 2
    half_m = 1 / (2 * float(m.min()))
    hw = np.array([h, h, T, T])
    corners = np.array(list(product((0, 1), repeat=4)), float)[1:]   # the 15 vertices != 0
    nb = out.size + inn.size + 1                          # variables of one block
    blocks, b_ub = [], []
    for k in range(16):
        sgn = np.array([1.0 if k >> b & 1 else -1.0 for b in range(4)])
        V = corners * sgn * hw
        tt = (V[:, 2:] ** 2).sum(1)
        Q = K * tt
        if not mc:
            Q = Q + (np.hypot(V[:, 0], V[:, 1]) + wmax * np.sqrt(tt)) ** 2 * half_m
        # t - sum y_i G_i.v + sum z_j G_j.v <= -Q(v)
        blocks.append(np.hstack([-(V @ G[out].T), V @ G[inn].T, np.ones((15, 1))]))
        b_ub.append(-Q * (1 + 1e-9))
    sc = max(max(float(np.abs(B[:, :-1]).max()) for B in blocks), 1e-300)
    # rows divided by sc, t in units of sc
    A_ub = block_diag([B / np.array([sc] * (nb - 1) + [1.0]) for B in blocks], format="csr")
    b_ub = np.concatenate(b_ub) / sc
    eq = np.zeros((16 * (1 if mc else 2), 16 * nb))
    for k in range(16):
        eq[k * (1 if mc else 2), k * nb:k * nb + out.size] = 1
        if not mc:
            eq[2 * k + 1, k * nb + out.size:k * nb + nb - 1] = 1
    cost = np.zeros(16 * nb)
    cost[nb - 1::nb] = -1.0
    bounds = ([(0, None)] * (nb - 1) + [(None, None)]) * 16
    try:
        res = linprog(cost, A_ub=A_ub, b_ub=b_ub, A_eq=eq, b_eq=np.ones(len(eq)),
                      bounds=bounds, method="highs")
    except ValueError:
        return None
    if res.status != 0:
        return None
    s = len(A3)
    duals, margin = [], math.inf
    for k in range(16):
        x = np.maximum(res.x[k * nb:(k + 1) * nb], 0)
        y, z = np.zeros(s), np.zeros(0 if mc else s)
        y[out] = x[:out.size]
        if not mc:
            z[inn] = x[out.size:out.size + inn.size]
        duals.append([[float(t) for t in y], [float(t) for t in z]])
        margin = min(margin, float(res.x[(k + 1) * nb - 1]) * sc)
    value0 = float(m[out].max()) - (0.0 if mc else float(m[inn].min()))
    return value0 + min(margin, 0.0), duals


def propose_sharp(ps, cell, C, method: str, target: float, slack: float, R: float,
                  trace=None):
    """A cell expanded at the claimed axis (``cell``'s ``X, Y`` the claimed direction's,
    the LP part's centre the claimed axis point) with a sharp part
    (:func:`reference.verifier.cylinder_lp.sharp_lower`) and its exact bound, or ``None``
    when no box size closes it.  ``R``: the claimed radius (sets the box sizes tried).
    ``trace``, a list if given, receives the first box's shortfall ``target - estimate``
    (``inf`` without weights) when that box fails.

    Examples
    --------
    Twelve points of a unit circle at heights 0 and 2, alternately 1 and 1.01 from the
    axis (MZ zone 0.01), a cell of about 0.03 rad about ``e_z``:

    >>> from reference.exact.points import PointSet
    >>> from reference.verifier.circle import slack_of
    >>> t = np.arange(12) * np.pi / 6
    >>> r = 1 + 0.01 * (np.arange(12) % 2)
    >>> ps = PointSet(np.array([[q * np.cos(a), q * np.sin(a), z] for z in (-1.0, 1.0)
    ...                         for q, a in zip(r, t)]))
    >>> sl = slack_of(ps.extent(), 0.01)
    >>> got = propose_sharp(ps, [2, 6, 32, 32, 0.0, 0.0, list(range(24))],
    ...                     [Fraction(0)] * 3, "MZ", 0.01 - sl, sl, 1.0)
    >>> got is not None and 0.01 - sl <= got[0], sorted(got[1][7])
    (True, ['center', 'duals', 'h', 'sharp'])
    """
    mc = method == "MC"
    got = _coordinates(ps, cell, C)
    if got is None:
        return None
    pts, sin_hi, omc_hi, T, A3 = got
    best, e, seen, short = None, -4, set(), None
    # a smaller box has a smaller Q (the sharp part), a larger one clears the faces' g(1):
    # from 1e-4 of the radius, down when the sharp estimate fails, up when the rest does;
    # down no further once the estimate's shortfall shrinks only in proportion to the box
    # (a shortfall ~ c h stays one for every smaller box: measured, the sharp estimate of
    # a cell too wide for its tilt's curvature falls short by 7e-6, 7e-7, 7e-8, 7e-9 at h
    # = 1e-4 .. 1e-7 of the radius)
    while -7 <= e <= -1 and e not in seen:
        seen.add(e)
        h = 10.0 ** e * R
        sw = _sharp_weights(A3, h, T, mc, slack / 8)
        if sw is None or sw[0] < target:
            miss = math.inf if sw is None else target - sw[0]
            if trace is not None and not seen - {-4}:
                trace.append(miss)
            if short is not None and miss > short / 20:
                break
            short = miss
            e -= 1
            continue
        faces = [_solve(A3, np.zeros(2), h, T, mc, fix) for fix in FACES]
        if any(s is None for s in faces):
            break
        lp = {"center": [0.0, 0.0], "h": float(h),
              "duals": [[[float(x) for x in s[3]], [float(x) for x in s[4]]]
                        for s in faces[:1] + faces],
              "sharp": {"split": [0.0] * 4, "duals": sw[1]}}
        bound = lp_cell_lower(pts, read_lp(lp, len(pts), mc), sin_hi, omc_hi, target, mc)
        if best is None or bound > best[0]:
            best = (bound, list(cell[:7]) + [lp])
        if bound >= target:
            break
        e += 1
    return best
