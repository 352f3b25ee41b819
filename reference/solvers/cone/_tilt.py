"""Tilt pieces of the cone cells (:mod:`reference.verifier.cone_lp`): reference offsets,
boxes and the five dual weight vectors, from HiGHS on the pieces' linear models.

Nothing here is trusted: the model is solved in floats with the bilinear ``t' tau`` terms
frozen at the piece's middle ``t'`` (the verifier minimises them exactly), and the
verifier's exact bound (:func:`reference.verifier.cone_lp.tilt_piece_bound`) decides what
a piece is worth.
"""

from __future__ import annotations

from fractions import Fraction
import math

import numpy as np

from reference.exact.numbers import float_down
from reference.verifier.cone_lp import far_pair_tilt, read_tilt_piece, tilt_piece_bound
from reference.verifier.cylinder_lp import FACES


def tilt_lp(P, w, h, T, t_lo, t_hi, fix=None):
    """HiGHS on a tilt piece's model: ``min T_out - T_in`` over ``|delta|_inf <= h``,
    ``|tau|_inf <= T``, ``t'`` in ``[t_lo, t_hi]`` (``fix = (k, sigma)``: on the face
    ``delta_k = sigma h``), ``t' tau`` frozen at the middle ``t'``.  Returns ``(value, y,
    z)`` in floats or ``None``.

    Examples
    --------
    Three rings of the cone ``rho = 1 + z`` (``t = 1``), the middle one 0.01 inside:

    >>> a = np.arange(8) * np.pi / 4
    >>> P = np.array([[r * np.cos(x), r * np.sin(x)] for r in (1.0, 2.99, 5.0) for x in a])
    >>> w = np.repeat([0.0, 2.0, 4.0], 8)
    >>> val, y, z = tilt_lp(P, w, 1e-3, 1e-6, 0.99, 1.01)
    >>> bool(abs(val - 0.01) < 1e-4), round(float(y[8:16].sum()), 6), bool(z[8:16].sum() > 0.99)
    (True, 0.0, True)
    """
    from scipy.optimize import linprog
    n = len(w)
    m = np.maximum(np.hypot(P[:, 0], P[:, 1]), 1e-300)
    g = P / m[:, None]
    kappa = 1 - T * T / 2
    tc = (t_lo + t_hi) / 2
    # variables (xi1, xi2) = delta / h, (xi3, xi4) = tau / T, t', To, Ti
    Ld = np.column_stack([-kappa * g * h, -(kappa * w[:, None] * g + tc * P) * T, -w])
    Ud = np.column_stack([-g * h, -(w[:, None] * g + tc * P) * T, -w])
    R0 = float(np.mean(m))
    scale = max(float(np.ptp(m)) + float(np.ptp(w)) * max(abs(t_lo), abs(t_hi)),
                float(np.abs(Ld).max()), 1e-300)
    A = np.vstack([np.column_stack([Ld, -np.ones(n), np.zeros(n)]),
                   np.column_stack([-Ud, np.zeros(n), np.ones(n)])]) / scale
    b = np.concatenate([R0 - kappa * m, m - R0]) / scale
    bounds = [(-1, 1)] * 4 + [(t_lo, t_hi), (None, None), (None, None)]
    if fix is not None:
        bounds[fix[0]] = (fix[1], fix[1])
    try:
        res = linprog([0, 0, 0, 0, 0, 1, -1], A_ub=A, b_ub=b, bounds=bounds, method="highs")
    except ValueError:
        return None
    if res.status != 0:
        return None
    marg = np.maximum(-np.asarray(res.ineqlin.marginals), 0)
    return float(res.fun), marg[:n], marg[n:]


def _norm(w):
    w = np.asarray(w, float)
    s = w.sum()
    return [float(x / s) for x in w] if s > 0 else [1.0] * len(w)


def far_estimate(P, w, VR, t_lo, t_hi, T):
    """Float estimate of the verifier's far-offset radius ``H`` (the same pairs), or
    ``None``."""
    tm = max(abs(t_lo), abs(t_hi))
    H = 0.0
    for k, sig in FACES:
        pair = far_pair_tilt(P, w, VR, t_lo, t_hi, T, k, sig)
        if pair is None:
            return None
        i, j = pair
        G = P[j] - P[i]
        nG = math.hypot(*G)
        dw = abs(w[i] - w[j])
        B = max(max(t_lo * (w[i] - w[j]), t_hi * (w[i] - w[j])) + VR + tm * nG * T, 0.0)
        Vp = B + (nG + dw * T) * T * T
        gam = 2 * (sig * G[k] - abs(G[1 - k])) - 2 * math.sqrt(2) * (dw * T + Vp)
        ni, nj = math.hypot(*P[i]), math.hypot(*P[j])
        q = ni + nj + (abs(w[i]) + abs(w[j])) * T
        beta = max(ni - abs(w[i]) * T, 0.0) ** 2 - (nj + abs(w[j]) * T) ** 2
        H = max(H, (Vp * q - beta) / gam)
    return H


def tilt_piece(P, w, cbar, xyz_q, Tq: Fraction, t_lo: float, t_hi: float, target: float,
               cache=None):
    """The best tilt piece found for ``[t_lo, t_hi]`` and the verifier's exact bound of it:
    ``(bound, piece dict)``; ``bound`` is ``-inf`` when none is established.

    ``P``, ``w``: float frame coordinates about ``cbar`` (the piece's reference offset);
    ``xyz_q`` the exact ones about the claimed axis point; ``Tq`` the cell's tilt bound.
    """
    T = float(Tq)
    tm = max(abs(t_lo), abs(t_hi))
    VR = max(target, 0.0) * math.sqrt(1 + tm * tm * (1 + T * T))
    H = far_estimate(P, w, VR, t_lo, t_hi, T)
    scale = float(np.abs(P).max()) + 1e-300
    # a box holding every offset the far-offset exclusion leaves needs no face weights
    # (the faces' bound is at least the box's); a smaller box needs all five
    # (near the optimum the remainder (sqrt2 h + w T)^2 / 2m wants smaller boxes, down to
    # the size by which the tilt moves the points)
    hs = [(1.02 * H, False)] + [(f * H, True) for f in (0.35, 0.1, 0.03, 0.01)] \
        if H is not None and H > 0 else [(1e-3 * scale, True)]
    best = (-math.inf, None)
    V = Fraction(max(target, 0.0))
    for h, faces in hs:
        h = max(h, 1e-12 * scale)
        sols = [tilt_lp(P, w, h, T, t_lo, t_hi)]
        if sols[0] is None:
            continue
        sols += [tilt_lp(P, w, h, T, t_lo, t_hi, fix) for fix in FACES] if faces else \
            sols * 4
        if any(s is None for s in sols):
            continue
        d = {"center": [float(cbar[0]), float(cbar[1])], "h": float(h),
             "duals": [[_norm(s[1]), _norm(s[2])] for s in sols]}
        pb = tilt_piece_bound(xyz_q, read_tilt_piece(d, len(w)), Fraction(t_lo),
                              Fraction(t_hi), Tq, V, cache)
        val = -math.inf if pb is None else float_down(pb)
        prev = best[0]
        if val > best[0] or best[1] is None:
            best = (val, d)
        # smaller boxes, while they help
        if val >= target or (faces and not val > prev):
            break
    if best[1] is None:
        best = (-math.inf, {"center": [float(cbar[0]), float(cbar[1])], "h": 1.0,
                            "duals": [[[1.0] * len(w), [1.0] * len(w)]] * 5})
    return best
