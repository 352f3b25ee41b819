"""Second-order pieces of the cone cells: the axis tilt as a variable (*tilt pieces*).

The pieces of :mod:`reference.verifier.cone_cells` (steps 1-6 of
:mod:`reference.verifier.cone`) pay for the axis direction by rotating the points onto
``u0``: ``W >= W' - 2 eps`` with ``eps ~ |p - C| d``, first order in the cell's angle ``d``.
A tilt piece keeps the tilt ``tau`` of the axis as a variable of the linear model, as the
cylinder's LP cells do (:mod:`reference.verifier.cylinder_lp`), so that what it loses is
quadratic in ``d``.  docs/cones.md ("Tilt pieces") has the same proof.

**Parameters.**  ``u0`` the cell's rational unit direction, ``(e1, e2, u0)`` its exact
Householder frame, ``C`` the claimed axis point, ``(x_i, y_i, w_i)`` the exact frame
coordinates of ``p_i - C``, ``P_i = (x_i, y_i) - cbar`` (``cbar`` from the certificate).
Every axis whose direction lies in the cell (oriented ``u.u0 > 0``) has direction ``u = (u0
+ tau_1 e1 + tau_2 e2) / n``, ``n = sqrt(1 + |tau|^2)``, ``|tau| = tan(angle to u0) <= T``
(``T = sin_hi / cos_lo`` of the cell, rounded up; ``T <= 1``), and meets the plane ``z =
0`` once, at ``C + cbar + delta``.  With ``Q_i = (P_i - delta, w_i)``: ``h_i = Q_i.u = ((P_i -
delta).tau + w_i) / n`` and, with ``Z_i = P_i - delta - w_i tau``, the distance from the axis
is ``r_i = sqrt(|Z_i|^2 - (Z_i.tau)^2 / n^2)`` (Lagrange's identity), so ``|Z_i| / n <= r_i <=
|Z_i|`` and ``kappa |Z_i| <= r_i`` with ``kappa = 1 - T^2/2 <= 1 / sqrt(1 + T^2)`` (``kappa >= 1/2``
for ``T <= 1``).

**The variable t'.**  For the half-angle's tangent ``t`` (signed as in
:mod:`reference.verifier.cone`), ``e_i = cos(alpha) (r_i - t h_i)`` and ``t h_i = t' (w_i +
P_i.tau) - t' delta.tau`` with ``t' = t / n``.  The last term is the same for every point and
cancels in the width:

    ``W = cos(alpha) D``,  ``D = max_i k_i - min_j k_j``,  ``k_i = r_i - t' (w_i + P_i.tau)``.

``t'`` has the sign of ``t`` and ``|t'| <= |t|``, so every cone with ``t`` in ``[b_0, b_m]``
(``b_0 <= 0 <= b_m``, the cell's breaks) has ``t'`` in ``[b_0, b_m]``: tilt pieces are
intervals of ``t'``, and the cell's tails (step 3 of :mod:`reference.verifier.cone`, in
``t``, valid for any cell) cover the rest.  ``|t| = |t'| n``, so ``cos(alpha) = 1 / sqrt(1 +
t^2) >= 1 / sqrt(1 + tm^2 (1 + T^2))``, ``tm`` the piece's largest ``|t'|``.  Where the
pieces of a cell are intervals of ``t'`` they must all be (a cell mixes no kinds).

**Linear models.**  With rational ``|g_i| <= 1`` (``r_i >= kappa g_i.Z_i``) and ``m_j > 0``
(``r_j <= |Z_j| <= (|Z_j|^2 + m_j^2) / (2 m_j) = v_j + |delta + w_j tau|^2 / (2 m_j)``,
AM-GM, ``v_j`` affine in ``(delta, tau)``):

    ``l_i = kappa g_i.(P_i - delta - w_i tau) - t' (w_i + P_i.tau) <= k_i``,
    ``u_j = v_j - t' (w_j + P_j.tau)``,  ``k_j <= u_j + |delta + w_j tau|^2 / (2 m_j)``,

so ``D >= f - E``, ``f = max_{i in I} l_i - min_{j in J} u_j`` (``I``, ``J`` the points
with a positive lower, upper weight in some weight vector: a maximum over fewer points is
no larger) and ``E = max_J |delta + w_j tau|^2 / (2 m_j) <= (sqrt2 |delta|_inf + w_J T)^2
/ (2 m_J)``, ``w_J = max_J |w_j|``, ``m_J = min_J m_j``.  Every ``l_i, u_j`` has the terms
``1, delta_1, delta_2, tau_1, tau_2, t', t' tau_1, t' tau_2``: affine in ``delta``, and in
``(tau, t')`` bilinear (no ``tau_1 tau_2``, no ``t'^2``).

**Dual bound.**  Weights ``y, z >= 0`` (normalised; any weights: weak duality) give ``f >=
L = sum y_i l_i - sum z_j u_j`` with coefficients ``a_0 .. a_7``.  For fixed ``t'`` it is
affine in ``(delta, tau)``, minimised exactly on the box ``|delta|_inf <= h, |tau|_inf <= T``
by ``a_0 + a_5 t' - h (|a_1| + |a_2|) - T (|a_3 + a_6 t'| + |a_4 + a_7 t'|)``, a concave
function of ``t'``: its least value on the piece is at an end.  So ``lam`` (the box) and,
with ``delta_k = sigma h`` fixed, the faces' values are exact minima.

**Outside the box.**  Fix ``(tau, t')``.  ``phi(delta) = f(delta, tau, t')`` is convex in
``delta`` (a maximum of affine functions less a minimum of affine functions); for
``|delta|_inf = s h``, ``s >= 1``, ``delta / s`` is on a face and ``phi(delta) >= s
phi(delta / s) - (s - 1) phi(0)``.  With ``phi(delta / s) >= L_face(delta / s, tau, t')``
and ``phi(0) <= max_{i in I, j in J} (l_i - u_j)(0, tau, t')``: ``D >= min_{i, j} [s L_face -
(s - 1) (l_i - u_j)(0)] - E(s)``.  Each bracket is affine in the face's free coordinate and
bilinear in ``(tau, t')``, so its least value over the face and the tilt box is at a vertex;
at each of the eight vertices ``v`` of ``(tau, t')`` the least over ``i, j`` is ``M(v) + s
(Lf(v) - M(v))`` with ``M(v) = max_I l_i(0, v) - min_J u_j(0, v)`` and ``Lf(v)`` the face's
exact minimum over its free coordinate.  Hence ``D >= g(s) = min_{face, v} [M(v) + s (Lf(v)
- M(v))] - E(s)``, concave in ``s``: at least ``min(g(1), g(Smax))`` on ``[1, Smax]``.  (No
minimum over ``(tau, t')`` is taken before the convexity step, so no joint convexity is
needed: ``f`` is not jointly convex in ``(delta, tau, t')``.)

**Far offsets.**  ``V`` the verifier's target.  If ``W <= V`` then ``D <= V sqrt(1 + t^2) <=
V R`` (``R >= sqrt(1 + tm^2 (1 + T^2))``) and for every pair ``r_i - r_j <= D + t' (w_i - w_j
+ (P_i - P_j).tau) <= B = V R + max_ends t' (w_i - w_j) + tm |G| T`` (``G = P_j - P_i``).  So
``r_i^2 - r_j^2 <= B+ (r_i + r_j) <= B+ (|Z_i| + |Z_j|)``.  With ``Q = P - w tau``: ``|Z_i|^2 -
|Z_j|^2 = |Q_i|^2 - |Q_j|^2 + 2 delta.(Q_j - Q_i)``, ``|(Z_i.tau)^2 - (Z_j.tau)^2| <= K (|Z_i| +
|Z_j|)``, ``K = (|G| + dw T) T^2``, ``dw = |w_i - w_j|``; in the sector ``sigma delta_k =
|delta|_inf``, ``delta.(Q_j - Q_i) >= |delta|_inf (sigma G_k - |G_o| - sqrt2 dw T)``,
``|Z_i| + |Z_j| <= q + 2 sqrt2 |delta|_inf`` (``q = |P_i| + |P_j| + (|w_i| + |w_j|) T``) and
``|Q_i|^2 - |Q_j|^2 >= beta = (|P_i| - |w_i| T)_+^2 - (|P_j| + |w_j| T)^2``.  Together, with
``V' = B+ + K``:

    ``|delta|_inf gamma <= V' q - beta``,  ``gamma = 2 (sigma G_k - |G_o|) - 2 sqrt2 dw T
    - 2 sqrt2 V'``,

so when ``gamma > 0`` for one pair in each of the four sectors no cone of the piece with
``|delta|_inf > H = max (V' q - beta) / gamma`` has ``W <= V``; ``Smax = max(1, H / h)``.

**The piece's bound** on ``W``: ``min(conv(lam - E(1)), conv(min(g(1), g(Smax))), V)``,
``conv(x) = x / R`` for ``x >= 0`` and ``x`` otherwise (``cos(alpha) <= 1``); the middle
term is ``V`` when ``H <= h`` (the cones with ``|delta|_inf > h >= H`` have ``W > V``).  Nothing is
lost to a rotation: only the remainders ``E`` and ``1 - kappa``, quadratic in ``h`` and
``T``.  ``None`` (no bound) when ``T > 1``, a sector has no pair with ``gamma > 0``, the
weights sum to 0 or a value leaves the float range.  Every step is exact rational
arithmetic except ``sqrt`` (outward rational bounds); the certificate's numbers (``cbar``,
``h``, weights) are rounded to floats and any of their values is valid.
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
import math

import numpy as np

from reference._errors import CertificateFormatError
from reference.exact.numbers import float_up, sqrt_bounds
from reference.verifier.cylinder_lp import FACES, SQRT2_HI, unit_below
from reference.verifier.flat_claims import claim_number


#: widest tilt bound a cell with tilt pieces may have (``kappa = 1 - T^2/2 >= 1/2``)
MAX_TILT = Fraction(1)


def float_number(x, what):
    """``x`` rounded to a float, as a Fraction (any value is valid: it can only weaken the
    bound; rounding bounds the cost of the rational arithmetic).

    Examples
    --------
    >>> float_number("1/3", "h") == Fraction(1 / 3)
    True
    >>> try:
    ...     float_number("1.7976931348623159e308", "h")
    ... except CertificateFormatError as exc:
    ...     print(exc)
    certificate h must be a number within the float range; got '1.7976931348623159e308'
    """
    return Fraction(float(claim_number(x, what)))  # claim_number: at most the largest float


def read_weights(obj, s, what):
    """``s`` nonnegative numbers (rounded to floats) from a certificate list.

    Examples
    --------
    >>> read_weights([1, 0.5], 2, "y")
    (Fraction(1, 1), Fraction(1, 2))
    """
    if isinstance(obj, (str, bytes)) or not hasattr(obj, "__len__") or len(obj) != s:
        raise CertificateFormatError(f"{what}: {s} numbers expected")
    out = tuple(float_number(x, what) for x in obj)
    if any(x < 0 for x in out):
        raise CertificateFormatError(f"{what} must be >= 0")
    return out


def read_center_h(obj, what):
    """``(cbar, h)`` of a piece, a mapping with ``center`` (two numbers) and ``h > 0``,
    rounded to floats.

    Examples
    --------
    >>> read_center_h({"center": [0, 0.5], "h": 0.25}, "piece")
    ((Fraction(0, 1), Fraction(1, 2)), Fraction(1, 4))
    """
    if not isinstance(obj, Mapping):
        raise CertificateFormatError(f"a {what} is a mapping with center and h")
    cen = obj.get("center")
    if isinstance(cen, (str, bytes)) or not hasattr(cen, "__len__") or len(cen) != 2:
        raise CertificateFormatError(f"{what} center must be two numbers")
    cbar = (float_number(cen[0], f"{what} center"), float_number(cen[1], f"{what} center"))
    h = float_number(obj.get("h"), f"{what} h")
    if not h > 0:
        raise CertificateFormatError(f"{what} h must be > 0")
    return cbar, h


def read_pairs(seq, count: int, s: int, what):
    """``count`` pairs ``(y, z)`` of :func:`read_weights` over ``s`` points.

    Examples
    --------
    >>> read_pairs([[[1], [0]]], 1, 1, "duals")
    (((Fraction(1, 1),), (Fraction(0, 1),)),)
    """
    if isinstance(seq, (str, bytes)) or not hasattr(seq, "__len__") or len(seq) != count:
        raise CertificateFormatError(f"{what} must be {count} [y, z] pairs")
    out = []
    for pair in seq:
        if isinstance(pair, (str, bytes)) or not hasattr(pair, "__len__") or len(pair) != 2:
            raise CertificateFormatError(f"{what} must be {count} [y, z] pairs")
        out.append((read_weights(pair[0], s, f"{what} y"), read_weights(pair[1], s, f"{what} z")))
    return tuple(out)


def read_tilt_piece(obj, s: int):
    """``("tilt", cbar, h, duals)`` from a tilt piece ``{center: [x, y], h, duals: [[y, z] x
    5]}``: weights over the cell's ``s`` subset points for the box, then the faces
    ``delta_0 = +h, -h, delta_1 = +h, -h``.  Values are rounded to floats.

    Examples
    --------
    >>> kind, cb, h, d = read_tilt_piece({"center": [0, 0.5], "h": 0.25,
    ...                                   "duals": [[[1, 0], [0, 2]]] * 5}, 2)
    >>> kind, cb, h, d[0][1]
    ('tilt', (Fraction(0, 1), Fraction(1, 2)), Fraction(1, 4), (Fraction(0, 1), Fraction(2, 1)))
    """
    cbar, h = read_center_h(obj, "tilt piece")
    return "tilt", cbar, h, read_pairs(obj.get("duals"), 5, s, "tilt piece duals")


def tilt_of(sin_hi: Fraction, omc_hi: Fraction) -> Fraction | None:
    """The rational tilt bound ``T >= tan(d)`` of a cell (``sin(d) <= sin_hi``, ``1 - cos(d)
    <= omc_hi``), ``None`` when it exceeds :data:`MAX_TILT`.

    Examples
    --------
    >>> tilt_of(Fraction(3, 50), Fraction(1, 500)) > Fraction(3, 50)
    True
    """
    cos_lo = 1 - omc_hi
    if not cos_lo > 0:
        return None
    T = Fraction(float_up(sin_hi / cos_lo))
    return T if T <= MAX_TILT else None


def _models(xyz, cx, cy, kappa):
    """Exact ``(P, w, l, u, m)``: the frame coordinates about ``cbar`` and the coefficients
    of ``l_i`` and ``u_j`` on ``1, d1, d2, tau1, tau2, t', t' tau1, t' tau2`` (``u_j``,
    ``m_j`` are ``None`` where ``m`` is not positive)."""
    P, w, ell, ups, ms = [], [], [], [], []
    for x0, y0, z in xyz:
        x, y = x0 - cx, y0 - cy
        P.append((x, y))
        w.append(z)
        gx, gy = unit_below(x, y)
        ell.append((kappa * (gx * x + gy * y), -kappa * gx, -kappa * gy, -kappa * z * gx,
                    -kappa * z * gy, -z, -x, -y))
        m = Fraction(math.hypot(float(x), float(y)))
        if not (m > 0 and math.isfinite(m)):
            ups.append(None)
            ms.append(None)
            continue
        ups.append(((x * x + y * y + m * m) / (2 * m), -x / m, -y / m, -z * x / m, -z * y / m,
                    -z, -x, -y))
        ms.append(m)
    return P, w, ell, ups, ms


def weighted_mean(terms, weights):
    """``sum_k w_k term_k / sum_k w_k`` of coefficient vectors (exact); ``None`` when the
    weights sum to 0.

    Examples
    --------
    >>> weighted_mean([(Fraction(1), Fraction(0)), (Fraction(0), Fraction(2))], [1, 3])
    [Fraction(1, 4), Fraction(3, 2)]
    """
    tot = sum(weights)
    if tot == 0:
        return None
    a = [Fraction(0)] * len(terms[0])
    for wt, t in zip(weights, terms):
        if wt:
            for k in range(len(a)):
                a[k] += wt * t[k]
    return [x / tot for x in a]


def _at(a, tp, tau):
    """``a_0 + a_3 tau_1 + a_4 tau_2 + a_5 t' + t' (a_6 tau_1 + a_7 tau_2)`` (``delta = 0``)."""
    return a[0] + a[5] * tp + (a[3] + a[6] * tp) * tau[0] + (a[4] + a[7] * tp) * tau[1]


def delta_min(a, h, face):
    """Exact least value of ``a_1 d_1 + a_2 d_2`` over the box ``|d|_inf <= h`` (``face
    None``) or the face ``d_k = sigma h`` (``face = (k, sigma)``).

    Examples
    --------
    >>> int(delta_min([0, 1, -2], 1, None)), int(delta_min([0, 1, -2], 1, (0, 1)))
    (-3, -1)
    """
    val = Fraction(0)
    for k in (0, 1):
        if face is not None and face[0] == k:
            val += face[1] * a[1 + k] * h
        else:
            val -= h * abs(a[1 + k])
    return val


def _box_min(a, h, T, t_lo, t_hi, face=None):
    """Exact least value of the dual function ``a`` over ``|tau|_inf <= T``, ``t'`` in the
    piece and ``delta`` in the box or on a face (module docstring: concave in ``t'``)."""
    return delta_min(a, h, face) + min(
        a[0] + a[5] * tp - T * (abs(a[3] + a[6] * tp) + abs(a[4] + a[7] * tp))
        for tp in (t_lo, t_hi))


def far_pair_tilt(P, w, VR: float, t_lo: float, t_hi: float, T: float, k: int, sig: int):
    """The pair ``(i, j)`` of least float estimate of the far-offset radius in the sector
    ``sig delta_k = |delta|_inf`` (module docstring), or ``None``; only a choice.

    ``P`` (s, 2), ``w`` (s,) floats; ``VR`` the float ``V R``.
    """
    tm = max(abs(t_lo), abs(t_hi))
    G = P[None, :, :] - P[:, None, :]
    dw = w[:, None] - w[None, :]
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        nG = np.hypot(G[:, :, 0], G[:, :, 1])
        B = np.maximum(np.maximum(t_lo * dw, t_hi * dw) + VR + tm * nG * T, 0)
        Vp = B + (nG + np.abs(dw) * T) * T * T
        gam = 2 * (sig * G[:, :, k] - np.abs(G[:, :, 1 - k])) \
            - 2 * 1.4142135624 * (np.abs(dw) * T + Vp)
        n = np.hypot(P[:, 0], P[:, 1])
        aw = np.abs(w)
        q = n[:, None] + n[None, :] + (aw[:, None] + aw[None, :]) * T
        beta = np.maximum(n - aw * T, 0)[:, None] ** 2 - (n + aw * T)[None, :] ** 2
        Hk = np.where(gam > 0, (Vp * q - beta) / gam, np.inf)
    Hk = np.where(np.isnan(Hk), np.inf, Hk)
    if not np.isfinite(Hk.min()):
        return None
    i, j = np.unravel_index(int(np.argmin(Hk)), Hk.shape)
    return int(i), int(j)


def _far_offset(P, w, VR: Fraction, t_lo, t_hi, T):
    """Exact ``H`` (module docstring, far offsets), or ``None``."""
    fl = np.array([[float(x), float(y)] for x, y in P])
    fw = np.array([float(z) for z in w])
    tm = max(abs(t_lo), abs(t_hi))
    H = Fraction(0)
    for k, sig in FACES:
        pair = far_pair_tilt(fl, fw, float(VR), float(t_lo), float(t_hi), float(T), k, sig)
        if pair is None:
            return None
        i, j = pair
        (xi, yi), (xj, yj) = P[i], P[j]
        G = (xj - xi, yj - yi)
        nG = sqrt_bounds(G[0] * G[0] + G[1] * G[1])[1]
        dw = abs(w[i] - w[j])
        B = max(max(t_lo * (w[i] - w[j]), t_hi * (w[i] - w[j])) + VR + tm * nG * T,
                Fraction(0))
        Vp = B + (nG + dw * T) * T * T
        gamma = 2 * (sig * G[k] - abs(G[1 - k])) - 2 * SQRT2_HI * (dw * T + Vp)
        if not gamma > 0:
            return None
        ni_lo, ni_hi = sqrt_bounds(xi * xi + yi * yi)
        nj_hi = sqrt_bounds(xj * xj + yj * yj)[1]
        q = ni_hi + nj_hi + (abs(w[i]) + abs(w[j])) * T
        beta = max(ni_lo - abs(w[i]) * T, Fraction(0)) ** 2 - (nj_hi + abs(w[j]) * T) ** 2
        H = max(H, (Vp * q - beta) / gamma)
    return H


def tilt_piece_bound(xyz, piece, t_lo: Fraction, t_hi: Fraction, T: Fraction, V: Fraction,
                     cache=None) -> Fraction | None:
    """Lower bound on ``W`` over the cones whose axis direction is in the cell (tilt bound
    ``T``) with ``t'`` in ``[t_lo, t_hi]`` (module docstring); ``xyz`` the exact frame
    coordinates of the cell's subset about the claimed axis point, ``piece`` from
    :func:`read_tilt_piece`, ``V >= 0`` the verifier's target.  ``None`` when not
    established.

    Examples
    --------
    Three rings of eight points on the cone ``rho = 2 + z`` (``t = 1``) and a ring ``1/100``
    inside it at mid height (the zone's width is ``cos(45 deg) / 100``), a tilt of at most
    ``1e-5``, uniform weights, ``V = 1/100``:

    >>> F = Fraction
    >>> c = [(F(1), F(0)), (F(0), F(1)), (F(-1), F(0)), (F(0), F(-1)),
    ...      (F(3, 5), F(4, 5)), (F(-4, 5), F(3, 5)), (F(-3, 5), F(-4, 5)), (F(4, 5), F(-3, 5))]
    >>> pts = [(x * r, y * r, F(z)) for z, r in ((-1, 1), (0, F(199, 100)), (1, 3))
    ...        for x, y in c]
    >>> y = [F(1)] * 8 + [F(0)] * 8 + [F(1)] * 8
    >>> z = [F(0)] * 8 + [F(1)] * 8 + [F(0)] * 8
    >>> piece = ("tilt", (F(0), F(0)), F(1, 100), ((y, z),) * 5)
    >>> b = tilt_piece_bound(pts, piece, F(99, 100), F(101, 100), F(1, 10 ** 5), F(1, 100))
    >>> 0.0069 < b < 0.00708
    True
    """
    parts = tilt_parts(xyz, piece, t_lo, t_hi, T, V, cache)
    return None if parts is None else min(parts[0], parts[1], V)


def tilt_parts(xyz, piece, t_lo: Fraction, t_hi: Fraction, T: Fraction, V: Fraction,
               cache=None):
    """``(inside, outside)``: lower bounds on ``W`` over the cones of the piece with
    ``|delta|_inf <= h`` and with ``|delta|_inf >= h`` (:func:`tilt_piece_bound`), or
    ``None``.  ``outside`` is ``V`` when the far-offset radius ``H <= h`` (no cone with
    ``|delta|_inf > H`` has ``W <= V``)."""
    _, (cx, cy), h, duals = piece[:4]
    kappa = 1 - T * T / 2
    key = ("tilt", cx, cy, T)
    if cache is not None and key in cache:
        P, w, ell, ups, ms = cache[key]
    else:
        P, w, ell, ups, ms = _models(xyz, cx, cy, kappa)
        if cache is not None:
            cache[key] = (P, w, ell, ups, ms)
    I = sorted({i for yw, _ in duals for i, wt in enumerate(yw) if wt > 0})
    J = sorted({j for _, zw in duals for j, wt in enumerate(zw) if wt > 0})
    if not I or not J or any(ups[j] is None for j in J):
        return None
    affs = []
    for yw, zw in duals:
        a = weighted_mean(ell, yw)
        b = weighted_mean([ups[j] for j in J], [zw[j] for j in J])
        if a is None or b is None:
            return None
        affs.append([p - q for p, q in zip(a, b)])
    lam = _box_min(affs[0], h, T, t_lo, t_hi)
    verts = [(tp, (s1 * T, s2 * T)) for tp in (t_lo, t_hi) for s1 in (1, -1) for s2 in (1, -1)]
    M = []  # max_I l_i - min_J u_j at each vertex, as _at: a_0 + a_5 t' + (a_3 + a_6 t') tau_1 ...
    for tp in (t_lo, t_hi):
        rl = [(a[0] + a[5] * tp, T * (a[3] + a[6] * tp), T * (a[4] + a[7] * tp))
              for a in (ell[i] for i in I)]
        ru = [(a[0] + a[5] * tp, T * (a[3] + a[6] * tp), T * (a[4] + a[7] * tp))
              for a in (ups[j] for j in J)]
        for s1 in (1, -1):
            for s2 in (1, -1):
                M.append(max(b + s1 * x + s2 * y for b, x, y in rl)
                         - min(b + s1 * x + s2 * y for b, x, y in ru))
    lines = []  # (M(v), Lf(v) - M(v)) for every face and vertex
    for a, face in zip(affs[1:], FACES):
        dm = delta_min(a, h, face)
        for (tp, tau), Mv in zip(verts, M):
            lines.append((Mv, _at(a, tp, tau) + dm - Mv))
    mJ = min(ms[j] for j in J)
    wJ = max(abs(w[j]) for j in J)

    def E(s):
        return (SQRT2_HI * s * h + wJ * T) ** 2 / (2 * mJ)

    def g(s):
        return min(m0 + s * sl for m0, sl in lines) - E(s)

    tm = max(abs(t_lo), abs(t_hi))
    R = sqrt_bounds(1 + tm * tm * (1 + T * T))[1]
    H = _far_offset(P, w, V * R, t_lo, t_hi, T)
    if H is None:
        return None
    smax = max(Fraction(1), H / h)

    def conv(x):
        return x / R if x >= 0 else x

    outside = V if H <= h else conv(min(g(Fraction(1)), g(smax)))
    return conv(lam - E(Fraction(1))), outside
