"""Sharp pieces of the cone cells (:mod:`reference.verifier.cone_sharp`): the cut at the
claimed cone, one small LP (HiGHS) per sub-box for its weights.

Nothing here is trusted: the weights come from floats, and the verifier's exact vertex
check (:func:`reference.verifier.cone_sharp.sharp_piece_bound`) decides what a piece is
worth.  The cut is the claimed cone (``delta = 0``, ``tau = 0``, ``t'`` the claimed
tangent), where the pointwise remainders vanish; the weights of a sub-box go to the near
contacts only (points within a quarter of the slack of the extremes there), so that the
value at the cut is the claimed width, and maximise the least of ``Phi`` over the other
vertices, each divided by its distance from the cut (so that no direction of the box is
favoured).
"""

from __future__ import annotations

from fractions import Fraction
import math

import numpy as np

from reference.exact.numbers import float_down
from reference.solvers.cone._tilt import far_estimate, tilt_lp
from reference.verifier.cone_sharp import read_sharp_piece, sharp_piece_bound, SUBBOXES
from reference.verifier.cylinder_lp import FACES


def _vertices(b, lo, hi, c):
    """The 32 vertices of sub-box ``b`` (bit ``k`` of ``b``: the upper half in coordinate
    ``k``), as a (32, 5) array."""
    iv = [(lo[k], c[k]) if not (b >> k) & 1 else (c[k], hi[k]) for k in range(5)]
    grid = np.array(np.meshgrid(*iv, indexing="ij")).reshape(5, -1).T
    return grid, max(abs(iv[4][0]), abs(iv[4][1]))


def subbox_weights(P, w, h, T, t_lo, t_hi, t_c, V, top, bot, b, gaps=None, margin=None):
    """HiGHS on sub-box ``b``: weights ``(y, z)`` over ``top``, ``bot`` maximising the
    least of ``(Phi(v) - Phi(c)) / dist(v, c)`` over the sub-box's vertices ``v`` (floats;
    the cut ``c = (0, 0, 0, 0, t_c)``), with ``y.gap_top + z.gap_bot <= margin / 2`` when
    ``gaps = (gap_top, gap_bot)`` (how far each point is from the extreme at the cut) and
    ``margin`` (``Phi(c)`` for weights on the extremes) are given.  Returns ``(value, y,
    z)`` or ``None``.

    Examples
    --------
    Two rings of the cylinder ``r = 1`` and a point at ``r = 1/2`` between them:

    >>> P = np.array([[1.0, 0], [0, 1], [-1, 0], [0, -1]] * 2 + [[0.5, 0]])
    >>> w = np.array([0.0] * 4 + [2.0] * 4 + [1.0])
    >>> val, y, z = subbox_weights(P, w, 1e-3, 1e-3, -1e-3, 1e-3, 0.0, 0.25,
    ...                            list(range(8)), [8], 31)
    >>> bool(val > 0), round(float(sum(y)), 9), float(z[0])
    (True, 1.0, 1.0)
    """
    from scipy.optimize import linprog
    lo = (-h, -h, -T, -T, t_lo)
    hi = (h, h, T, T, t_hi)
    c = (0.0, 0.0, 0.0, 0.0, t_c)
    V_, tm = _vertices(b, lo, hi, c)
    span = np.array([2 * h, 2 * h, 2 * T, 2 * T, max(t_hi - t_lo, 1e-300)])
    rho = (np.abs(V_ - np.array(c)) / span).sum(1)
    keep = rho > 1e-12
    V_, rho = V_[keep], rho[keep]
    if not len(V_):
        return None
    d, tau, tp = V_[:, :2], V_[:, 2:4], V_[:, 4]
    m = np.hypot(P[:, 0], P[:, 1])
    g = P / np.maximum(m, 1e-300)[:, None]
    tau2 = (tau ** 2).sum(1)
    zeta = m + math.sqrt(2) * (h + np.abs(w) * T)
    dl, du = [], []
    for i in top:
        s = d + w[i] * tau
        dl.append(-(s @ g[i]) - w[i] * (tp - t_c) - tp * (tau @ P[i]) - zeta[i] * tau2 / 2)
    for j in bot:
        s = d + w[j] * tau
        du.append(-(s @ P[j]) / m[j] - w[j] * (tp - t_c) - tp * (tau @ P[j])
                  + (s ** 2).sum(1) / (2 * m[j]))
    dl, du = np.array(dl).T, np.array(du).T  # (vertices, |top|), (vertices, |bot|)
    cst = -V * (np.sqrt(1 + tp ** 2) - math.sqrt(1 + t_c ** 2)) - V * tm * tm * tau2 / 2
    nt, nb = len(top), len(bot)
    scale = max(float(np.abs(dl).max()), float(np.abs(du).max()), 1e-300)
    # s rho - y.dl + z.du <= cst
    A = np.column_stack([-dl, du, rho]) / scale
    cst = cst / scale
    if gaps is not None:
        A = np.vstack([A, np.concatenate([gaps[0], gaps[1], [0.0]]) / margin])
        cst = np.append(cst, 0.5)
    Aeq = np.zeros((2, nt + nb + 1))
    Aeq[0, :nt] = 1
    Aeq[1, nt:nt + nb] = 1
    cost = np.zeros(nt + nb + 1)
    cost[-1] = -1
    try:
        res = linprog(cost, A_ub=A, b_ub=cst, A_eq=Aeq, b_eq=[1, 1],
                      bounds=[(0, None)] * (nt + nb) + [(None, None)], method="highs")
    except ValueError:
        return None
    if res.status != 0:
        return None
    x = np.maximum(res.x, 0)
    return float(res.x[-1]) * scale, x[:nt], x[nt:nt + nb]


def near_contacts(P, w, t_c, tol):
    """Indices within ``tol`` of the largest and of the least ``k = |P| - t_c w`` (the
    deviations at the cut, divided by ``cos(alpha)``), their gaps to the extreme, and the
    spread ``max k - min k``: ``(top, bot, (gap_top, gap_bot), spread)``.

    Examples
    --------
    >>> near_contacts(np.array([[1.0, 0], [0, 2.0], [3.0, 0]]), np.zeros(3), 0.0, 0.5)[:2]
    ([2], [0])
    """
    k = np.hypot(P[:, 0], P[:, 1]) - t_c * w
    top = np.flatnonzero(k >= k.max() - tol)
    bot = np.flatnonzero(k <= k.min() + tol)
    return ([int(i) for i in top], [int(j) for j in bot],
            (k.max() - k[top], k[bot] - k.min()), float(k.max() - k.min()))


def _full(idx, wt, s):
    out = [0.0] * s
    for i, x in zip(idx, wt):
        out[i] = float(x)
    if not sum(out) > 0:
        for i in idx:
            out[i] = 1.0
    return out


def sharp_piece(P, w, xyz_q, Tq: Fraction, t_lo: float, t_hi: float, t_c: float,
                target: float, slack: float, cache=None):
    """The best sharp piece found for ``[t_lo, t_hi]`` (holding the claimed ``t_c``) about
    the claimed axis (``P``, ``w`` the float frame coordinates, ``cbar = 0``; ``xyz_q`` the
    exact ones) and the verifier's exact bound of it: ``(bound, piece dict)``, or ``None``
    when no box found passes.  Boxes tried: one holding every offset the far-offset
    exclusion leaves (no face weights needed), then smaller ones with the tilt piece's face
    weights (:func:`reference.solvers.cone._tilt.tilt_lp`).

    Examples
    --------
    Two rings of the cylinder ``r = 1`` and a point at ``r = 1/2`` between them (``D = 1/2``
    at ``t' = 0``), the target ``1/4``:

    >>> P = np.array([[1.0, 0], [0, 1], [-1, 0], [0, -1]] * 2 + [[0.5, 0]])
    >>> w = np.array([0.0] * 4 + [2.0] * 4 + [1.0])
    >>> xyz = [(Fraction(x), Fraction(y), Fraction(z)) for (x, y), z in zip(P, w)]
    >>> bound, d = sharp_piece(P, w, xyz, Fraction(1, 1000), -1e-3, 1e-3, 0.0, 0.25, 1e-12)
    >>> bound, len(d["sharp"])
    (0.25, 32)
    """
    s = len(w)
    T = float(Tq)
    tm = max(abs(t_lo), abs(t_hi))
    VR = max(target, 0.0) * math.sqrt(1 + tm * tm * (1 + T * T))
    H = far_estimate(P, w, VR, t_lo, t_hi, T)
    top, bot, gaps, spread = near_contacts(P, w, t_c, slack)
    margin = spread - max(target, 0.0) * math.sqrt(1 + t_c * t_c)   # Phi at the cut
    if not top or not bot or not margin > 0:
        return None
    V = Fraction(max(target, 0.0))
    scale = float(np.abs(P).max()) + 1e-300
    hs = [(1.02 * H, False)] + [(f * H, True) for f in (0.3, 0.1, 0.03)] \
        if H is not None and 0 < H < math.inf else [(1e-3 * scale, True)]
    best = None
    for h, faces in hs:
        pairs = []
        for b in range(SUBBOXES):
            got = subbox_weights(P, w, h, T, t_lo, t_hi, t_c, target, top, bot, b, gaps,
                                 margin)
            if got is None:
                break
            pairs.append([_full(top, got[1], s), _full(bot, got[2], s)])
        if len(pairs) < SUBBOXES:
            continue
        if faces:
            sols = [tilt_lp(P, w, h, T, t_lo, t_hi)] + [tilt_lp(P, w, h, T, t_lo, t_hi, fix)
                                                       for fix in FACES]
            if any(x is None for x in sols):
                continue
            duals = [[_norm(x[1]), _norm(x[2])] for x in sols]
        else:
            duals = [[[1.0] * s, [1.0] * s]] * 5
        d = {"center": [0.0, 0.0], "h": float(h), "duals": duals,
             "cut": [0.0, 0.0, 0.0, 0.0, float(t_c)], "sharp": pairs}
        pb = sharp_piece_bound(xyz_q, read_sharp_piece(d, s), Fraction(t_lo), Fraction(t_hi),
                               Tq, V, cache)
        val = -math.inf if pb is None else float_down(pb)
        if best is None or val > best[0]:
            best = (val, d)
        if val >= target:
            break
    return best


def _norm(x):
    x = np.asarray(x, float)
    t = x.sum()
    return [float(v / t) for v in x] if t > 0 else [1.0] * len(x)
