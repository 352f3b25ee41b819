"""The sharp part of the maximum inscribed cylinder's LP cells (``cylinder.MI``,
docs/cylinders.md, "Maximum inscribed cylinder"): the LP cell's box cut at a split point
into 16 sub-boxes, one weight vector each, and a pointwise convex remainder, so that a
sharp optimum closes on a box of about sharpness over curvature instead of a box of
``~1e-7`` rad (the proof is in :func:`sharp_box_upper`'s docstring).  Part of the trusted
base: it imports only the exact layer, the verifier and the standard library.
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
import math

import numpy as np

from reference._errors import CertificateFormatError
from reference.exact.interval import Interval
from reference.verifier.flat_claims import claim_number


#: number of sub-boxes (two sides of the split point in each of the four coordinates
#: ``delta_1, delta_2, tau_1, tau_2``; sub-box ``b`` takes the upper side in coordinate
#: ``k`` when bit ``k`` of ``b`` is set)
SUBBOXES = 16


def _numbers(seq, n: int, what: str, nonneg: bool):
    """``n`` certificate numbers rounded to floats (a finite float is its own value: the
    fast path of :func:`claim_number`, which reads and checks everything else)."""
    if isinstance(seq, (str, bytes)) or not hasattr(seq, "__len__") or len(seq) != n:
        raise CertificateFormatError(f"MI sharp part {what}: {n} numbers expected")
    out = tuple(x if type(x) is float and math.isfinite(x)
                else float(claim_number(x, f"MI sharp {what}")) for x in seq)
    if nonneg and any(x < 0 for x in out):
        raise CertificateFormatError(f"MI sharp part {what} must be >= 0")
    return out


def read_sharp(obj, s: int, K: int):
    """``(split, weights, region)`` of an LP cell's optional sharp part ``{split: [d1, d2,
    t1, t2], weights: 16 lists of s numbers >= 0, not all 0 in a list[, region: 16 lists
    of K numbers >= 0]}`` (:func:`sharp_box_upper`); every value rounded to a float (any
    value is valid: it can only weaken the bound); ``None`` when absent.

    Examples
    --------
    >>> sp, w, mu = read_sharp({"split": [0, 0, 1e-3, 0], "weights": [[1, 0]] * 16}, 2, 16)
    >>> sp[2] == Fraction(1e-3), w[5], sum(mu[0])
    (True, (1.0, 0.0), 0.0)
    >>> try:
    ...     read_sharp({"split": [0, 0, 0, 0], "weights": [[0, 0]] * 16}, 2, 16)
    ... except CertificateFormatError as exc:
    ...     print(exc)
    MI sharp part weights must not be all 0 in a sub-box
    """
    if obj is None:
        return None
    if not isinstance(obj, Mapping):
        raise CertificateFormatError("an MI cell's sharp part is a mapping {split, weights"
                                     "[, region]}")
    split = tuple(Fraction(x) for x in _numbers(obj.get("split"), 4, "split", False))
    lists = []
    for name, n in (("weights", s), ("region", K)):
        got = obj.get(name)
        if got is None and name == "region":
            lists.append(((0.0,) * K,) * SUBBOXES)
            continue
        if isinstance(got, (str, bytes)) or not hasattr(got, "__len__") or len(got) != SUBBOXES:
            raise CertificateFormatError(f"MI sharp part {name}: {SUBBOXES} lists expected")
        lists.append(tuple(_numbers(one, n, name, True) for one in got))
    if any(not sum(lam) > 0 for lam in lists[0]):
        raise CertificateFormatError("MI sharp part weights must not be all 0 in a sub-box")
    return split, lists[0], lists[1]


def sharp_box_upper(pts, H: Fraction, T: Fraction, rows, sharp):
    """Upper bound (a float, as a rational) of ``min_S d(p_i, L)`` over every axis ``L`` of an
    LP cell whose offset and tilt are in the box ``|delta|_inf <= H``, ``|tau|_inf <= T``
    and whose trace is in the region; ``None`` when the split point is outside the box or
    a distance ``m_i`` is not positive (no bound: the caller keeps its other one).

    ``pts`` are the subset's ``(P_i, w_i)``: ``P_i`` the projection of ``p_i - o``
    relative to ``cbar`` (exact), ``w_i`` its axial coordinate; ``rows[k] = (b_k - g_k .
    cbar, -g_k)`` the region's half-planes, ``s_k(delta) = b_k - g_k . (cbar + delta) >=
    0`` for every offset that carries an axis (:func:`reference.verifier.cylinder_mi_lp.
    mi_lp_upper`).

    *Proof.*  Every axis of the cell meets the plane ``o + span(e1, e2)`` at ``cbar +
    delta`` with the direction ``u0 + tau`` and ``d(p_i, L) <= rho_i = |P_i - delta - w_i
    tau|`` (Lagrange's identity).  Write ``x = (delta, tau) = x* + (xi, eta)`` about the
    certificate's split point ``x* = (delta*, tau*)`` and ``P'_i = P_i - delta* - w_i
    tau*``; for a rational ``m_i > 0`` (AM-GM, exact for every ``x``)

        ``rho_i = |P'_i - xi - w_i eta| <= v_i(xi, eta) + |xi + w_i eta|^2 / (2 m_i)``,
        ``v_i = (|P'_i|^2 + m_i^2) / (2 m_i) - P'_i . (xi + w_i eta) / m_i`` (affine).

    The split point cuts the box into 16 sub-boxes ``B_b`` (in each coordinate the part
    below or above ``x*_k``; they cover the box when ``x*`` is in it, checked exactly).  For
    sub-box ``b`` the certificate gives weights ``lam >= 0`` (not all 0) and region
    multipliers ``mu >= 0``; for every ``x`` in ``B_b`` whose trace is in the region

        ``min_i rho_i <= sum_i lam_i rho_i / Lam <= Phi_b(x) = (sum_i lam_i (v_i + |xi +
        w_i eta|^2 / (2 m_i)) + sum_k mu_k s_k(delta)) / Lam``    (``Lam = sum lam``),

    since a minimum is at most a weighted mean and ``mu_k s_k >= 0`` there.  ``Phi_b`` is
    convex on all of ``R^4`` (affine plus a sum of squares of affine functions with
    nonnegative factors, ``alpha |xi|^2 + 2 beta xi . eta + gamma |eta|^2`` with ``alpha =
    sum c_i``, ``beta = sum c_i w_i``, ``gamma = sum c_i w_i^2``, ``c_i = lam_i / (2 m_i)``),
    so its maximum over the box ``B_b`` (the hull of its 16 vertices) is at a vertex; the
    region is not needed for that step (the bound holds on the feasible part of ``B_b``
    because it holds on all of it).  The result is the largest value over the 16 sub-boxes'
    vertices, each evaluated in outward-rounded interval arithmetic
    (:class:`reference.exact.interval.Interval`) from enclosures of the exact ``P'_i``,
    ``w_i``, the region's offsets and the sides of the sub-boxes (the weights and ``m_i``
    are floats, exact); the upper end of the largest is returned.  No cell-wide remainder: at the split ``Phi_b(x*) =
    sum lam_i (|P'_i|^2 + m_i^2) / (2 m_i Lam) + ...``, which is ``min_S rho_i(x*)`` when
    the weights sit on the nearest points and ``m_i = |P'_i|``, and a sharp optimum's
    linear decrease outweighs the quadratic term on every other vertex of a box of about
    sharpness over curvature.  Any split, weights and multipliers give a valid bound.

    Examples
    --------
    Four points on the unit circle about ``cbar``, no tilt (``w = 0``), equal weights: the
    mean of the four AM-GM bounds is ``1 + |delta|^2 / 2``, largest at a corner of the box
    ``|delta|_inf <= 1/10``: ``1 + 1/100``, above the true largest least distance ``1`` (at
    ``delta = 0``):

    >>> F = Fraction
    >>> pts = [((F(1), F(0)), F(0)), ((F(0), F(1)), F(0)), ((F(-1), F(0)), F(0)),
    ...        ((F(0), F(-1)), F(0))]
    >>> sharp = ((F(0),) * 4, ((1.0,) * 4,) * 16, ((0.0,) * 16,) * 16)
    >>> bound = sharp_box_upper(pts, F(1, 10), F(1, 100), [], sharp)
    >>> bound >= F(101, 100), float(bound - F(101, 100)) < 1e-14
    (True, True)
    """
    split, weights, mus = sharp
    ends = (H, H, T, T)
    if any(abs(c) > e for c, e in zip(split, ends)):
        return None
    d1, d2, t1, t2 = split
    try:
        QX = _enclose([px - d1 - w * t1 for (px, _), w in pts])
        QY = _enclose([py - d2 - w * t2 for (_, py), w in pts])
        W = _enclose([w for _, w in pts])
        reg = _enclose([r0 + G[0] * d1 + G[1] * d2 for r0, G in rows]) if rows else None
        sides = [_enclose([-e - c, e - c]) for c, e in zip(split, ends)]
    except OverflowError:
        return None
    with np.errstate(over="ignore", invalid="ignore"):
        m = np.hypot(QX.mid, QY.mid)
        m2 = 2 * m
    if not (np.all(m > 0) and np.all(np.isfinite(m2))):
        return None
    M2 = Interval(m2)  # m and 2 m are finite floats, exact; any positive m is valid
    coef = [(QX.square() + QY.square() + Interval(m).square()) / M2,
            -(QX / Interval(m)), -(QY / Interval(m)), -(W * QX / Interval(m)),
            -(W * QY / Interval(m))]
    C = Interval(1.0) / M2
    coef += [C, C * W, C * W * W]
    lam = np.array(weights, dtype=np.float64)  # floats, >= 0
    a0, a1, a2, a3, a4, al, be, ga = (_wsum(lam, c) for c in coef)
    tot = _wsum(lam, Interval(np.ones(len(pts))))
    if reg is not None:
        mu = np.array(mus, dtype=np.float64)
        gx = Interval(np.array([float(G[0]) for _, G in rows]))
        gy = Interval(np.array([float(G[1]) for _, G in rows]))
        a0, a1, a2 = a0 + _wsum(mu, reg), a1 + _wsum(mu, gx), a2 + _wsum(mu, gy)
    # X[k]: coordinate k of vertex v of sub-box b, shape (16, 16): 0 or the b-side's end
    bits = (np.arange(SUBBOXES)[:, None] >> np.arange(4)[None, :]) & 1  # (16, 4)
    X = []
    for k in range(4):
        lo = np.where(bits[None, :, k] == 1, sides[k].lo[bits[:, k]][:, None], 0.0)
        hi = np.where(bits[None, :, k] == 1, sides[k].hi[bits[:, k]][:, None], 0.0)
        X.append(Interval(lo, hi))
    col = [Interval(t.lo[:, None], t.hi[:, None]) for t in (a0, a1, a2, a3, a4, al, be, ga, tot)]
    val = (col[0] + col[1] * X[0] + col[2] * X[1] + col[3] * X[2] + col[4] * X[3]
           + col[5] * (X[0].square() + X[1].square())
           + col[6] * (X[0] * X[2] + X[1] * X[3]) * 2.0
           + col[7] * (X[2].square() + X[3].square())) / col[8]
    top = float(np.max(val.hi))
    return Fraction(top) if math.isfinite(top) else None


def _enclose(qs) -> Interval:
    """Intervals of floats holding the exact rationals ``qs`` (``float`` of a rational is
    correctly rounded, so one step down and up encloses it); ``OverflowError`` beyond the
    float range."""
    f = np.array([float(q) for q in qs], dtype=np.float64)
    return Interval(np.nextafter(f, -np.inf), np.nextafter(f, np.inf))


def _wsum(lam, coef: Interval) -> Interval:
    """``sum_i lam[b, i] coef_i`` for every row ``b`` of the nonnegative float matrix
    ``lam``, in outward-rounded intervals."""
    acc = Interval(np.zeros(lam.shape[0]))
    for i in range(lam.shape[1]):
        acc = acc + Interval(lam[:, i]) * coef[i]
    return acc
