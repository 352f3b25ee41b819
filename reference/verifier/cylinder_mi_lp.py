"""LP cells of the maximum inscribed cylinder's bracket (``cylinder.MI``): the second-order
upper bound near the optimal axis (docs/cylinders.md, "Maximum inscribed cylinder"; the proof
is in :func:`mi_lp_upper`'s docstring).  Part of the trusted base: it imports only the exact
layer, the verifier and the standard library.
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
import math

from reference._errors import CertificateFormatError
from reference.exact.numbers import float_down, float_up, sqrt_bounds
from reference.exact.points import PointSet
from reference.verifier.cylinder_cells import cell_coordinates, householder_frame, stereo_direction
from reference.verifier.cylinder_lp import SQRT2_HI
from reference.verifier.cylinder_mi_sharp import read_sharp, sharp_box_upper
from reference.verifier.flat_claims import claim_number


#: order of the five weight vectors of an LP cell: the box, then the faces delta_k = sigma H
FACES = (None, (0, 1), (0, -1), (1, 1), (1, -1))


def read_mi_lp(obj, s: int):
    """``(cbar, H, weights, smax, region, tilt, sharp)`` of an LP cell's part ``{center: [x, y],
    h: H > 0, weights: five lists of s numbers >= 0 (the box, then the faces of FACES),
    smax >= 1}`` and the optional ``region`` (five lists of ``K = 16`` numbers ``>= 0``,
    the multipliers of the region's half-planes; absent: zeros) and ``tilt`` (two numbers,
    the tilt at which ``G(0)`` is bounded below; absent: zero) and ``sharp`` (the box's
    sub-box weights, :func:`reference.verifier.cylinder_mi_sharp.read_sharp`; absent:
    ``None``) (:func:`mi_lp_upper`); every value is rounded to a float (any value is
    valid: it can only weaken the bound).

    Examples
    --------
    >>> cb, H, w, sm, mu, tilt, sharp = read_mi_lp({"center": [0, 0.5], "h": 0.25,
    ...                                "weights": [[1, 0]] * 5, "smax": 4}, 2)
    >>> cb, H, w[0], sm, sum(mu[0])
    ((Fraction(0, 1), Fraction(1, 2)), Fraction(1, 4), (Fraction(1, 1), Fraction(0, 1)), Fraction(4, 1), Fraction(0, 1))
    """
    if not isinstance(obj, Mapping):
        raise CertificateFormatError("an MI cell's LP part is a mapping {center, h, weights, "
                                     "smax[, region]}")
    cen = obj.get("center")
    if isinstance(cen, (str, bytes)) or not hasattr(cen, "__len__") or len(cen) != 2:
        raise CertificateFormatError("MI LP cell center must be two numbers")
    num = [Fraction(float(claim_number(x, "MI LP value"))) for x in
           (cen[0], cen[1], obj.get("h"), obj.get("smax"))]
    if not (num[2] > 0 and num[3] >= 1):
        raise CertificateFormatError("MI LP cell needs h > 0 and smax >= 1")
    out = _read_lists(obj.get("weights"), s, "weights")
    if any(not sum(lam) > 0 for lam in out):
        raise CertificateFormatError("MI LP cell weights must be >= 0, not all 0")
    reg = obj.get("region")
    mu = ((Fraction(0),) * REGION_K,) * 5 if reg is None else _read_lists(reg, REGION_K,
                                                                           "region")
    tilt = obj.get("tilt", (0, 0))
    if isinstance(tilt, (str, bytes)) or not hasattr(tilt, "__len__") or len(tilt) != 2:
        raise CertificateFormatError("MI LP cell tilt must be two numbers")
    tilt = tuple(Fraction(float(claim_number(x, "MI LP tilt"))) for x in tilt)
    sharp = read_sharp(obj.get("sharp"), s, REGION_K)
    return (num[0], num[1]), num[2], out, num[3], mu, tilt, sharp


#: the region's directions ``g_k`` as exact rationals (filled on first use)
G_DIRS_EXACT = None


#: number of half-planes of the region of axis traces (``cylinder_mi.G_DIRS``)
REGION_K = 16


def _read_lists(wts, s: int, name: str):
    """Five lists of ``s`` numbers ``>= 0``, each rounded to a float, as Fractions."""
    if isinstance(wts, (str, bytes)) or not hasattr(wts, "__len__") or len(wts) != 5:
        raise CertificateFormatError(f"MI LP cell {name}: five lists expected")
    out = []
    for one in wts:
        if isinstance(one, (str, bytes)) or not hasattr(one, "__len__") or len(one) != s:
            raise CertificateFormatError(f"MI LP cell {name}: {s} numbers a list expected")
        lam = tuple(Fraction(float(claim_number(x, "MI LP weight"))) for x in one)
        if any(x < 0 for x in lam):
            raise CertificateFormatError(f"MI LP cell {name} must be >= 0")
        out.append(lam)
    return tuple(out)


def _affine_max(terms, lam, H, T, face, region=None):
    """Upper bound (exact up to the rounding up of one square root) of the maximum of
    ``(sum lam_i v_i + sum mu_k s_k) / sum lam`` (``v_i = a0_i + g_i . theta``; ``s_k = b_k
    - g_k . (cbar + delta) >= 0`` the slack of the region's half-plane ``k``, ``region =
    (mu, rows)`` with ``rows[k] = (b_k - g_k . cbar, -g_k)``) over ``|delta|_inf <= H,
    |tau|_2 <= T`` or its face ``delta_k = sigma H``."""
    tot = sum(lam)
    a0, a = Fraction(0), [Fraction(0)] * 4
    for (t0, tg), l in zip(terms, lam):
        if l:
            a0 += l * t0
            for k in range(4):
                a[k] += l * tg[k]
    if region is not None:
        for m, (r0, (rx, ry)) in zip(*region):
            if m:
                a0 += m * r0
                a[0] += m * rx
                a[1] += m * ry
    val = a0 + T * _norm_up(a[2], a[3])
    for k in (0, 1):
        val += face[1] * a[k] * H if face is not None and face[0] == k else H * abs(a[k])
    return val / tot


def _norm_up(x: Fraction, y: Fraction) -> Fraction:
    """A rational ``>= sqrt(x^2 + y^2)`` (the largest ``(x, y) . tau`` over ``|tau|_2 <=
    1``), rounded up to a float."""
    q = x * x + y * y
    return Fraction(float_up(sqrt_bounds(q)[1])) if q else Fraction(0)


def mi_lp_upper(ps: PointSet, cell, lp, C, frame, budget: list):
    """Second-order upper bound of an LP cell (docs/cylinders.md, "MI LP cells"): over every
    axis with a direction in the cell meeting ``conv(P)``, ``min_S d(p_i, L)`` is at most
    the returned float; ``inf`` when not established.

    Every such axis meets the plane ``o + span(e1, e2)`` at ``cbar + delta`` and has the
    direction ``u0 + tau`` (``|tau| <= T``, ``T >= tan`` of the cell's angle); ``d_i <= rho_i
    = |P_i - delta - w_i tau|`` (``P_i`` relative to ``cbar``, Lagrange's identity as in
    :mod:`reference.verifier.cylinder_lp`), and ``rho_i <= v_i + q_i`` with ``v_i = (|P_i|^2
    + m_i^2) / (2 m_i) - P_i . (delta + w_i tau) / m_i`` affine and ``q_i = |delta + w_i
    tau|^2 / (2 m_i) <= E(s) = max_i (sqrt2 s H + |w_i| T)^2 / (2 m_i)`` for ``|delta|_inf
    <= s H`` (AM-GM, rational ``m_i > 0``).  ``G(delta) = max_{|tau|_2 <= T} min_i v_i``
    is concave (a partial maximum of a concave function over a convex set).  For weights
    ``lam >= 0`` ``min_i v_i <= sum lam_i v_i / sum lam``, an affine function whose maximum
    over the box in ``delta`` times the disc in ``tau`` is ``a0 + H (|a_1| + |a_2|) + T
    |(a_3, a_4)|_2`` (the norm rounded up; weak duality):

    * ``|delta|_inf <= H``: at most ``lam_box + E(1)``, or the sharp part's bound when the
      certificate has one and it is less (:func:`reference.verifier.cylinder_mi_sharp.
      sharp_box_upper`: 16 sub-boxes about a split point, a pointwise convex remainder,
      the largest value at a vertex; it covers ``|tau|_inf <= T``, which holds the disc);
    * ``H <= |delta|_inf = s H <= smax H``: ``delta / s`` is on a face, so concavity gives
      ``G(delta) <= F0 + s (mb - F0)`` with ``mb`` the largest face bound and ``F0 = min_i
      v_i(0, tau0) <= G(0)`` for the certificate's ``tilt`` ``tau0`` (zero when absent or
      when ``|tau0|_2 > T``, checked exactly); with ``E(s)`` convex in ``s`` the bound is at most ``max(g(1),
      g(smax))``, ``g(s) = F0 + s (mb - F0) + E(s)``;
    * ``|delta|_inf >= smax H``: ``rho_i <= |P_i - delta| + |w_i| T`` and the trace lies in
      the region of the first-order cells with ``E = rho T``: ``max N + rnd + max |w_i| T``
      over the region minus the open box of half-width ``smax H``
      (:func:`reference.verifier.cylinder_mi.region_nearest_max`).

    *Region multipliers* (``region``, optional).  The trace ``cbar + delta`` of every axis
    of the cell lies in the polygon ``{c : g_k . c <= b_k}`` of the far part (the axis
    meets ``conv(P)`` at ``x``; ``cbar + delta = proj(x - o) - w_x tau`` with ``|w_x tau|
    <= rho T``), so only the *feasible* ``delta`` (``s_k(delta) = b_k - g_k . (cbar +
    delta) >= 0`` for every ``k``) carry an axis.  For ``mu >= 0`` and a feasible
    ``delta``, ``min_i v_i <= (sum lam_i v_i + sum mu_k s_k) / sum lam``: an affine
    function of ``(delta, tau)`` whose maximum over the box or a face is exact, so the box
    bound holds with the box's multipliers whatever they are.  The faces need the concavity
    step on the feasible set: ``G`` restricted to feasible ``delta`` is concave on a convex
    set, and ``delta / s`` is feasible when ``delta`` and ``0`` are; so the faces'
    multipliers are used only when ``cbar`` itself is shown feasible (exact rational
    comparisons), and are replaced by zeros otherwise.  This is what bounds the far cells
    of a short bore, whose largest empty circle is centred on the boundary of the
    projected hull: without the region the box lets the axis leave the hull.
    """
    from reference.verifier.cylinder_mi import (_region_and_points, G_DIRS,
                                                region_nearest_max)
    global G_DIRS_EXACT
    if G_DIRS_EXACT is None:
        G_DIRS_EXACT = [(Fraction(gx), Fraction(gy)) for gx, gy in G_DIRS.tolist()]
    D, base, rho = frame
    got = cell_coordinates(ps, cell, C)
    if got is None or rho is None:
        return math.inf, None
    pts, sin_hi, omc_hi = got
    cos_lo = 1 - omc_hi
    if not cos_lo > 0:
        return math.inf, None
    try:
        T = Fraction(float_up(sin_hi / cos_lo))
        (cx, cy), H, weights, smax = lp[:4]
        mus = lp[4] if len(lp) > 4 else ((Fraction(0),) * REGION_K,) * 5
        e1, e2 = householder_frame(stereo_direction(cell[4], cell[5]))
        got = _region_and_points(D, base, e1, e2, float_up(rho * T),
                                 [(x, y) for x, y, _ in pts])
        if got is None:
            return math.inf, None
        b, Q, rnd = got
        if not all(math.isfinite(t) for t in b):
            return math.inf, None
        rows = []
        for (gx, gy), bk in zip(G_DIRS_EXACT, b.tolist()):
            rows.append((Fraction(bk) - gx * cx - gy * cy, (-gx, -gy)))
        feasible = all(r0 >= 0 for r0, _ in rows)
        terms, ms, rel = [], [], []
        for x, y, w in pts:
            px, py = x - cx, y - cy
            m = Fraction(math.hypot(float(px), float(py)))
            if not (m > 0 and math.isfinite(m)):
                return math.inf, None
            terms.append(((px * px + py * py + m * m) / (2 * m),
                          [-px / m, -py / m, -w * px / m, -w * py / m]))
            ms.append((m, abs(w)))
            rel.append(((px, py), w))

        def E(s):
            return max((SQRT2_HI * s * H + aw * T) ** 2 / (2 * m) for m, aw in ms)

        bounds = [_affine_max(terms, lam, H, T, face,
                              (mu, rows) if (face is None or feasible) else None)
                  for lam, face, mu in zip(weights, FACES, mus)]
        mb = max(bounds[1:])
        t1, t2 = lp[5] if len(lp) > 5 else (Fraction(0), Fraction(0))
        if t1 * t1 + t2 * t2 > T * T:
            t1 = t2 = Fraction(0)
        F0 = min(t0 + tg[2] * t1 + tg[3] * t2 for t0, tg in terms)

        def g(s):
            return F0 + s * (mb - F0) + E(s)

        box = bounds[0] + E(1)
        if len(lp) > 6 and lp[6] is not None:
            sb = sharp_box_upper(rel, H, T, rows, lp[6])
            if sb is not None and sb < box:
                box = sb
        inner = max(box, g(Fraction(1)), g(smax))
        R = smax * H
        box = (float_up(cx - R), float_down(cx + R), float_up(cy - R), float_down(cy + R))
        val, at = region_nearest_max(Q, b, budget, box)
        if not math.isfinite(val):
            return math.inf, at
        outer = Fraction(val) + rnd + max(aw for _, aw in ms) * T
        return float_up(max(inner, outer)), at
    except (OverflowError, ZeroDivisionError, ValueError):
        return math.inf, None
