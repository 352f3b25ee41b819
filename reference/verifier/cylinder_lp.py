"""Second-order lower bounds of cylinder cells near the optimal axis: the *LP cells*.

The first-order cells of :mod:`reference.verifier.cylinder` lose a displacement linear in
the cell's angle; near the optimum that forces cells of about ``1e-15`` rad.  An LP cell
keeps the tilt and the offset of the axis as variables of a linear model whose error is
quadratic, bounds the model's minimum by a dual vector (weak duality, checked exactly: any
nonnegative weights give a bound), and handles the unbounded offset by convexity and a
far-offset exclusion.  Everything below is exact rational arithmetic on the exact input;
the certificate only proposes the reference offset ``cbar``, the box half-width ``h`` and
the weights.  docs/cylinders.md ("LP cells") has the same proof with the constants.

**Parameters.**  ``u0`` the cell's rational unit direction, ``e1, e2`` its Householder frame
(exact), ``o`` the claimed axis point.  For a data point ``p``: ``P = ((p-o).e1 - cbar_x,
(p-o).e2 - cbar_y)`` and ``w = (p-o).u0``.  Every axis whose direction is in the cell meets
the plane ``o + span(e1, e2)`` once, at ``o + cbar + delta`` (in the frame), and has direction
``u0 + tau_1 e1 + tau_2 e2`` with ``|tau| = tan(angle) <= T`` (``T`` the rational bound
``sin_hi / cos_lo`` of the cell's angle).  With ``Z = P - delta - w tau`` and ``rho = |Z|``
the exact distance of ``p`` from that axis is (Lagrange's identity in the orthonormal frame)

    ``r^2 = rho^2 - (Z.tau)^2 / (1 + |tau|^2)``,  so  ``kappa rho <= r <= rho``

with ``kappa = 1 - T^2/2 <= 1/sqrt(1 + T^2)``.

**Linear model.**  For every rational ``g`` with ``|g| <= 1`` (Cauchy-Schwarz) ``rho >= g.Z
=: l(delta, tau)``, globally; for every rational ``m > 0`` (AM-GM) ``rho <= (|Z|^2 + m^2) /
(2m) = v(delta, tau) + |delta + w tau|^2 / (2m)``, ``v`` affine.  Here ``g ~ P/|P|`` and ``m ~
|P|``.  So the zone width of the subset ``S`` (MZ) satisfies, for every axis of the cell,

    ``W >= f(delta, tau) - E``,  ``f = max_i kappa l_i - min_j v_j``,
    ``E <= (sqrt2 |delta|_inf + w_max T)^2 / (2 m_min)``

and the largest distance (MC) ``>= f = max_i kappa l_i`` with no remainder.  ``f`` is convex
and piecewise affine.

**Dual bound.**  For weights ``y, z >= 0`` normalised to sum 1, ``f >= sum y_i kappa l_i -
sum z_j v_j`` (an affine function ``a0 + a.theta``), whose minimum over a box is exact:
``a0 - sum_k |a_k| halfwidth_k``.  This is the LP dual; the weights are the certificate's
(from HiGHS) and need no check but ``>= 0``.  Five weight vectors: the box ``|delta|_inf <= h,
|tau|_inf <= T`` (bound ``lam``), and its four faces ``delta_k = +-h`` (least bound ``mb``).

**Outside the box.**  ``F(delta) = min_tau f(delta, tau)`` is convex (partial minimum of a
convex function over a convex set).  For ``|delta|_inf = s h``, ``s >= 1``, the segment from
``0`` meets the boundary at ``delta/s``; convexity gives ``F(delta) >= F0 + s (mb - F0)`` with
``F0 = min(f(0, 0), f(0, tilt)) >= F(0)`` (``tilt`` from the certificate, used only if it is
in the tilt box).  MZ: ``W >= g(s) = F0 + s (mb - F0) - E(s)``, concave in ``s``, so
on ``1 <= s <= Smax`` it is at least ``min(g(1), g(Smax))``.  MC: no remainder; if ``mb >=
F0`` the bound is at least ``mb`` for every ``s >= 1``.

**Far offsets (MZ).**  Let ``V`` be the verifier's target (the claim minus the slack).  For
a pair ``i, j`` with ``G = P_j - P_i`` and the sector ``sigma delta_k = |delta|_inf``: if an
axis had ``W <= V``, then ``r_i^2 - r_j^2 <= V (r_i + r_j)``; expanding both sides with
``Q = P - w tau`` (``|Q| <= |P| + |w| T``), ``|(Z_i.tau)^2 - (Z_j.tau)^2| <= |Q_i - Q_j| T^2
(|Z_i| + |Z_j|)`` and ``G.delta >= (sigma G_k - |G_other|) |delta|_inf`` gives

    ``|delta|_inf * gamma <= V' q - beta``,  ``gamma = 2(sigma G_k - |G_o|) - 2 sqrt2 |w_j -
    w_i| T - 2 sqrt2 V'``,  ``V' = V + (|G| + |w_i - w_j| T) T^2``,

with ``q = |P_i| + |P_j| + (|w_i| + |w_j|) T`` and ``beta = (|P_i| - |w_i| T)_+^2 - (|P_j| +
|w_j| T)^2``.  So when ``gamma > 0`` for one pair in each of the four sectors, no axis of
the cell with ``|delta|_inf > H = max (V' q - beta) / gamma`` has a width ``<= V``.

**Sharp sub-boxes** (optional ``sharp`` part; replaces ``lam - E(1)``, resp. ``lam``, when
larger).  A pointwise bound without ``kappa`` and without the cell-wide remainder.  From
Lagrange's identity ``r_i^2 >= rho_i^2 / (1 + |tau|^2)`` and ``1/sqrt(1+x) >= 1 - x/2``
(``x >= 0``), ``r_i >= rho_i - rho_i |tau|^2/2 >= l_i - K |tau|^2`` on the box ``|delta|_inf <=
h, |tau|_inf <= T``, with ``2K = Pmax + sqrt2 h + w_max sqrt2 T >= |P_i| + |delta|_2 + |w_i|
|tau|_2 >= rho_i`` (``|tau|_2 <= sqrt2 T`` on the box, not only ``T`` as on the cell).  Upper,
by AM-GM as above: ``r_j <= v_j + (|delta|_2 + w_max |tau|_2)^2 / (2 m_min)``.  So on the box

    ``W >= max_i l_i - min_j v_j - Q``,  ``Q = K |tau|^2 + (|delta|_2 + w_max |tau|_2)^2 /
    (2 m_min)``

(MC: ``max_i r_i >= max_i l_i - K |tau|^2``).  ``Q`` is convex (``|tau|^2`` is, and the
square of a nonnegative sum of norms is) and nondecreasing in ``|delta|_2, |tau|_2``.  The
certificate's split point ``c`` (clipped into the box) cuts the box into 16 sub-boxes
``B_k`` (bit ``b`` of ``k`` set: the upper side ``[c_b, hw_b]`` in coordinate ``b``, else
``[-hw_b, c_b]``; together they cover the box); each has weights ``y, z >= 0`` (normalised),
so ``max_i l_i - min_j v_j >= A_k = sum y_i l_i - sum z_j v_j`` (affine) and ``W >= A_k -
Q``, a concave function: its minimum over ``B_k`` is at one of the 16 vertices of ``B_k``.
The bound is the least over the sub-boxes and their vertices of ``A_k - Q_hi``, exact
except for two outward roundings that keep the rationals small: ``Q_hi >= Q`` in floats
rounded upwards (every operand an upper bound, every ``+ * / sqrt`` of nonnegative
numbers one step up), and ``A_k`` built on float-coefficient affine functions ``l~_i <=
l_i``, ``v~_j >= v_j`` on the box (each gradient component rounded to the nearest float,
its error ``<= |G~| 2^-53 + 2^-1074`` times the half-width moved into the constant, which
is rounded outward; :func:`_dyadic`).  It holds for every axis of the cell with
``|delta|_inf <= h``: that is what ``lam - E(1)`` bounds.  Near a sharp minimum of the
model at ``c ~ 0`` each ``A_k`` grows linearly away from ``c`` and beats the quadratic
``Q``, where ``lam - E(1)`` loses ``~ R T^2 / 2`` at once.

**The cell's bound** (MZ) is ``min(max(lam - E(1), sharp), g(1), g(H/h), V)``; (MC)
``min(max(lam, sharp), mb)`` when ``mb >= F0``.  Bounds over the subset are bounds for all
the points (a subset needs no wider zone, no larger cylinder; the far-offset pairs are
data points).  ``-inf`` (no bound) when
the cell is too wide (``T > 1/8``), a sector has no pair with ``gamma > 0``, or a number
leaves the float range.
"""

from __future__ import annotations

from fractions import Fraction
from collections.abc import Mapping
from itertools import product
import math

from reference._errors import CertificateFormatError
from reference.exact.numbers import float_down, float_up, sqrt_bounds
from reference.verifier.cylinder_cells import _float_up, _up, _up_square
from reference.verifier.flat_claims import claim_number


#: a rational upper bound of sqrt(2)
SQRT2_HI = Fraction(14142135624, 10 ** 10)


#: widest tilt bound an LP cell may have (``kappa = 1 - T^2/2`` needs ``T^2 <= 2``)
MAX_TILT = Fraction(1, 8)


#: order of the five weight vectors: the box, then the faces delta_k = sigma h
FACES = ((0, 1), (0, -1), (1, 1), (1, -1))


#: number of sub-boxes of a sharp part (the box cut at the split in each of 4 coordinates)
SUBBOXES = 16


_ZERO = Fraction(0)


def _num(x, what):
    # every value of an LP part is valid whatever it is (it can only weaken the bound), so
    # it is rounded to a float: a 4096-digit rational costs no more than a float
    if type(x) is float and math.isfinite(x):  # the common case, as claim_number does it
        return Fraction(x) if x else _ZERO
    return Fraction(float(claim_number(x, what)))


def _two(obj, what):
    if isinstance(obj, (str, bytes)) or not hasattr(obj, "__len__") or len(obj) != 2:
        raise CertificateFormatError(f"LP cell {what} must be two numbers")
    return _num(obj[0], f"LP {what}"), _num(obj[1], f"LP {what}")


_WORDS = {5: "five", 16: "sixteen"}


def _weights(pairs, count: int, s: int, mc: bool, what: str):
    """``count`` pairs ``[y, z]`` of nonnegative weights over a subset of ``s`` points (``z``
    empty for MC), each rounded to a float (:func:`_num`)."""
    msg = f"LP cell {what} must be {_WORDS.get(count, count)} [y, z] pairs"
    if isinstance(pairs, (str, bytes)) or not hasattr(pairs, "__len__") or len(pairs) != count:
        raise CertificateFormatError(msg)
    out = []
    for pair in pairs:
        if isinstance(pair, (str, bytes)) or not hasattr(pair, "__len__") or len(pair) != 2:
            raise CertificateFormatError(msg)
        ws = []
        for part, need in zip(pair, (s, 0 if mc else s)):
            if isinstance(part, (str, bytes)) or not hasattr(part, "__len__") \
                    or len(part) != need:
                raise CertificateFormatError(f"LP cell weights: {need} numbers expected")
            vals = tuple(_num(x, "LP weight") for x in part)
            if any(x < 0 for x in vals):
                raise CertificateFormatError("LP cell weights must be >= 0")
            ws.append(vals)
        out.append(tuple(ws))
    return tuple(out)


def read_lp(obj, s: int, mc: bool):
    """``(cbar, h, duals, tilt, sharp)`` from a cell's LP part: a mapping with ``center``
    (two exact numbers), ``h > 0``, ``duals``, five pairs ``[y, z]`` of nonnegative weights
    over the cell's subset (``z`` empty for MC), optionally ``tilt`` (two numbers: a tilt at
    which ``f(0, tilt)`` bounds ``F(0)``; ignored outside the cell's tilt box) and
    optionally ``sharp`` (:func:`read_sharp`; ``None`` when absent).  Every value is
    rounded to a float (any value is valid, so rounding cannot make a bound false; it
    bounds the cost of the rational arithmetic).

    Examples
    --------
    >>> cb, h, d, t, sh = read_lp({"center": [0, 0.5], "h": 1e-3,
    ...                            "duals": [[[1, 0], []]] * 5}, 2, True)
    >>> cb, h == Fraction(1e-3), d[0], t, sh
    ((Fraction(0, 1), Fraction(1, 2)), True, ((Fraction(1, 1), Fraction(0, 1)), ()), None, None)
    """
    if not isinstance(obj, Mapping):
        raise CertificateFormatError("a cell's LP part is a mapping {center, h, duals}")
    cbar = _two(obj.get("center"), "center")
    tilt = _two(obj["tilt"], "tilt") if "tilt" in obj else None
    h = _num(obj.get("h"), "LP h")
    if not h > 0:
        raise CertificateFormatError("LP cell h must be > 0")
    duals = _weights(obj.get("duals"), 5, s, mc, "duals")
    sharp = read_sharp(obj["sharp"], s, mc) if "sharp" in obj else None
    return cbar, h, duals, tilt, sharp


def read_sharp(obj, s: int, mc: bool):
    """``(split, duals)`` from an LP part's ``sharp`` entry: a mapping with ``split``
    (four numbers ``(delta_1, delta_2, tau_1, tau_2)``, clipped into the box when used: any
    value is valid) and ``duals``, :data:`SUBBOXES` pairs ``[y, z]`` of nonnegative
    weights, pair ``k`` for the sub-box on the upper side of the split in coordinate
    ``b`` iff bit ``b`` of ``k`` is set (module docstring, *Sharp sub-boxes*).

    Examples
    --------
    >>> c, d = read_sharp({"split": [0, 0, 0, 1e-3], "duals": [[[1, 1], []]] * 16}, 2, True)
    >>> c[3] == Fraction(1e-3), len(d), d[5]
    (True, 16, ((Fraction(1, 1), Fraction(1, 1)), ()))
    """
    if not isinstance(obj, Mapping):
        raise CertificateFormatError("an LP cell's sharp part is a mapping {split, duals}")
    split = obj.get("split")
    if isinstance(split, (str, bytes)) or not hasattr(split, "__len__") or len(split) != 4:
        raise CertificateFormatError("LP cell sharp split must be four numbers")
    split = tuple(_num(x, "LP sharp split") for x in split)
    return split, _weights(obj.get("duals"), SUBBOXES, s, mc, "sharp duals")


def unit_below(x: Fraction, y: Fraction):
    """A rational ``g`` with ``|g| <= 1`` (exactly) near ``(x, y) / |(x, y)|``; ``(0, 0)``
    for the origin.

    Examples
    --------
    >>> g = unit_below(Fraction(1), Fraction(1)); g[0] ** 2 + g[1] ** 2 <= 1
    True
    """
    fx, fy = float(x), float(y)
    r = math.hypot(fx, fy)
    if not (r > 0 and math.isfinite(r)):
        return Fraction(0), Fraction(0)
    gx, gy = Fraction(fx / r), Fraction(fy / r)
    shrink = 1 - Fraction(1, 1 << 50)
    while gx * gx + gy * gy > 1:
        gx, gy = gx * shrink, gy * shrink
    return gx, gy


def _affine(terms, weights):
    """``sum_k weight_k * term_k`` of affine functions ``(a0, (a1..a4))``, weights normalised
    to sum 1; ``None`` when the weights sum to 0."""
    tot = sum(weights)
    if tot == 0:
        return None
    a0, a = Fraction(0), [Fraction(0)] * 4
    for wt, (t0, ta) in zip(weights, terms):
        if wt:
            a0 += wt * t0
            for k in range(4):
                a[k] += wt * ta[k]
    return a0 / tot, [x / tot for x in a]


def _box_min(aff, h, T, face=None):
    """Exact minimum of the affine ``aff`` over ``|delta|_inf <= h, |tau|_inf <= T``, or over
    its face ``delta_k = sigma h`` (``face = (k, sigma)``)."""
    a0, a = aff
    val = a0 - T * (abs(a[2]) + abs(a[3]))
    for k in (0, 1):
        if face is not None and face[0] == k:
            val += face[1] * a[k] * h
        else:
            val -= h * abs(a[k])
    return val


def sharp_lower(ell, ups, P, h, T, sharp, mc: bool):
    """The sharp sub-boxes' bound (module docstring): a rational at most the zone width
    (MZ) or the largest distance (MC) of the subset about every axis with ``|delta|_inf <=
    h, |tau|_inf <= T``; ``None`` when a weight vector sums to 0, no point has ``m > 0`` or
    the numbers' common denominator is too large (:data:`MAX_DENOMINATOR_BITS`).
    ``ell``, ``ups``: the affine ``l_i`` (without ``kappa``) and ``v_j`` (``None`` where
    ``m_j = 0``); ``P``: exact ``(P_x, P_y, w)``; ``sharp`` from :func:`read_sharp`.

    Examples
    --------
    Four points of a unit circle at heights -1 and 1, the split at 0, uniform weights on
    the outer side: the bound at a tilt of ``1e-3`` is a little below the radius 1.

    >>> P = [(Fraction(x), Fraction(y), Fraction(z)) for z in (-1, 1)
    ...      for x, y in ((1, 0), (0, 1), (-1, 0), (0, -1))]
    >>> ell = [(Fraction(1), (-x, -y, -w * x, -w * y)) for x, y, w in P]
    >>> sh = ((Fraction(0),) * 4, ((tuple([Fraction(1)] * 8), ()),) * SUBBOXES)
    >>> b = sharp_lower(ell, None, P, Fraction(1, 10**4), Fraction(1, 10**3), sh, True)
    >>> 0.99 < b < 1
    True
    """
    try:
        return _sharp(ell, ups, P, h, T, sharp, mc)
    except (OverflowError, ZeroDivisionError, ValueError):
        return None


def _dyadic(terms, hw, up: bool):
    """Affine functions with float coefficients bounding the exact ``terms`` on the box of
    half-widths ``hw``: below (``up`` false) or above.  Each gradient component ``G_b`` is
    rounded to the nearest float ``G~_b`` (``|G_b - G~_b| <= |G~_b| 2^-53 + 2^-1074``), the
    error over the box, ``sum_b |G_b - G~_b| hw_b``, bounded in floats rounded upwards and
    moved into the constant, which is rounded outward: ``l(theta) >= c~ + G~.theta`` on the
    box.  (The rationals of the weighted sums then have power-of-two denominators.)"""
    out = []
    for t in terms:
        if t is None:
            out.append(None)
            continue
        G = [float(x) for x in t[1]]
        e = 0.0
        for gb, b in zip(G, hw):
            e = _up(e + _up(_up(abs(gb) * 2.0 ** -53 + 2.0 ** -1074) * float(b)))
        c = float_up(t[0] + Fraction(e)) if up else float_down(t[0] - Fraction(e))
        out.append((Fraction(c), tuple(Fraction(gb) for gb in G)))
    return out


def _sharp(ell, ups, P, h, T, sharp, mc):
    split, duals = sharp
    hw = (h, h, T, T)
    c = [min(max(x, -b), b) for x, b in zip(split, hw)]
    grid = [(-b, ck, b) for b, ck in zip(hw, c)]
    # the constants of Q, as floats rounded upwards (Q is subtracted: an upper bound)
    s2 = float_up(SQRT2_HI)
    pmax = max(_norm_up(x, y) for x, y, _ in P)
    wmax = max(_float_up(abs(w)) for _, _, w in P)
    K = _up(_up(_up(pmax + _up(s2 * float(h))) + _up(wmax * _up(s2 * float(T)))) / 2)
    if not mc:
        ms = [u[2] for u in ups if u is not None]
        if not ms:
            return None
        half_m = _up(0.5 / float(min(ms)))
    gf = [[abs(float(x)) for x in g] for g in grid]

    def Q(v):
        # Q at the grid point of indices v (|float(x)| of each coordinate: its magnitude
        # correctly rounded, which _float_up / _norm_up then bound from above)
        t0, t1, t2, t3 = (gf[b][v[b]] for b in range(4))
        tt = _up(_up_square(t2) + _up_square(t3))
        val = _up(K * tt)
        if not mc:
            sq = _up(_norm_up(t0, t1) + _up(wmax * _up(math.sqrt(tt))))
            val = _up(val + _up(_up_square(sq) * half_m))
        if not math.isfinite(val):
            raise OverflowError("Q beyond the float range")
        return Fraction(val)

    lows = _dyadic(ell, hw, False)
    highs = None if mc else _dyadic([u[:2] if u is not None else None for u in ups], hw, True)
    verts = [list(product(*[(1, 2) if k >> b & 1 else (0, 1) for b in range(4)]))
             for k in range(len(duals))]
    Qv = {v: Q(v) for v in set(v for vs in verts for v in vs)}
    return _vertex_min_integers(lows, highs, duals, grid, verts, Qv, mc)


#: most bits of the common denominator :func:`_vertex_min_integers` works over (a float
#: certificate needs about 1,100; only rationals chosen to be coprime come near this)
MAX_DENOMINATOR_BITS = 1 << 16


def _vertex_min_integers(lows, highs, duals, grid, verts, Qv, mc):
    """The least ``A_k(t) - Q(t)`` over the sub-boxes ``k`` and their vertices ``t`` (module
    docstring, *Sharp sub-boxes*), exactly, in integers; ``None`` when a weight total is 0
    or the common denominator has more than :data:`MAX_DENOMINATOR_BITS` bits.

    Every number ``x`` here (the float-coefficient affine functions, the weights, the grid,
    ``Q``: floats, i.e. dyadic, for a solver's certificate) is rational; with ``D`` the
    least common multiple of their denominators, ``X = x D`` is an integer.  With the
    weight totals ``ty = sum y``, ``tz = sum z`` (nonnegative weights: ``> 0`` unless 0),
    ``A_k = (sum y_i l_i) / ty - (sum z_j v_j) / tz`` and ``(A_k - Q) ty tz D^4 = S = (N_y
    TZ - N_z TY) D + sum_b (G_yb TZ - G_zb TY) T_b - Q' TY TZ D`` in the integers ``N =
    sum Y L`` (``D^2`` times the weighted constant), ``G_b`` likewise, ``TY = ty D``, ``T_b
    = t_b D``, ``Q' = Q D`` (MC: no ``z``, ``TZ = 1``, ``S = (A_k - Q) ty D^3``).  For each
    ``k`` the least ``S`` over its vertices gives the least value, divided once by ``TY TZ
    D^2`` (positive)."""
    nums = [x for t in lows for x in (t[0],) + t[1]] + [x for g in grid for x in g]
    nums += [x for t in (highs or ()) if t is not None for x in (t[0],) + t[1]]
    nums += list(Qv.values()) + [w for y, z in duals for w in (*y, *z)]
    dens = set(Fraction(x).denominator for x in nums)
    D = math.lcm(*dens)
    if D.bit_length() > MAX_DENOMINATOR_BITS:
        return None

    def up(x):
        x = Fraction(x) if not isinstance(x, (int, Fraction)) else x
        return x.numerator * (D // x.denominator)

    L = [(up(c), [up(g) for g in G]) for c, G in lows]
    H = None if mc else [None if t is None else (up(t[0]), [up(g) for g in t[1]])
                         for t in highs]
    Gr = [[up(x) for x in g] for g in grid]
    Qi = {v: up(q) for v, q in Qv.items()}
    best = None
    for k, (yw, zw) in enumerate(duals):
        Y = [up(w) for w in yw]
        ty = sum(Y)
        if ty == 0:
            return None
        Ny = sum(w * c for w, (c, _) in zip(Y, L) if w)
        Gy = [sum(w * G[b] for w, (_, G) in zip(Y, L) if w) for b in range(4)]
        if mc:
            tz, S0, Sb = 1, Ny * D, Gy
        else:
            Z = [up(w) if t is not None else 0 for w, t in zip(zw, H)]
            tz = sum(Z)
            if tz == 0:
                return None
            Nz = sum(w * t[0] for w, t in zip(Z, H) if w)
            Gz = [sum(w * t[1][b] for w, t in zip(Z, H) if w) for b in range(4)]
            S0 = (Ny * tz - Nz * ty) * D
            Sb = [Gy[b] * tz - Gz[b] * ty for b in range(4)]
        qs = ty * tz * D
        pr = [[Sb[b] * x for x in Gr[b]] for b in range(4)]
        low = min(S0 + pr[0][v[0]] + pr[1][v[1]] + pr[2][v[2]] + pr[3][v[3]] - Qi[v] * qs
                  for v in verts[k])
        val = Fraction(low, ty * tz * D * D)
        best = val if best is None else min(best, val)
    return best


def _norm_up(x, y) -> float:
    """A float ``>= sqrt(x^2 + y^2)`` of rationals or floats (each operation rounded, then
    one step up)."""
    return _up(math.sqrt(_up(_up_square(_float_up(abs(x))) + _up_square(_float_up(abs(y))))))


def _far_offset(pts, V, T):
    """``H`` such that no axis of the cell with ``|delta|_inf > H`` has a zone width
    ``<= V`` (module docstring), or ``None`` when a sector has no pair with ``gamma > 0``.
    ``pts``: exact ``(P_x, P_y, w)`` of the subset."""
    fl = [(float(x), float(y)) for x, y, _ in pts]
    H = Fraction(0)
    for k, sig in FACES:
        best, pair = -math.inf, None
        for i, a in enumerate(fl):
            for j, b in enumerate(fl):
                val = sig * (b[k] - a[k]) - abs(b[1 - k] - a[1 - k])
                if val > best:
                    best, pair = val, (i, j)
        if pair is None:
            return None
        (xi, yi, wi), (xj, yj, wj) = pts[pair[0]], pts[pair[1]]
        G = (xj - xi, yj - yi)
        dw = abs(wj - wi)
        Vp = V + (sqrt_bounds(G[0] * G[0] + G[1] * G[1])[1] + dw * T) * T * T
        gamma = 2 * (sig * G[k] - abs(G[1 - k])) - 2 * SQRT2_HI * (dw * T + Vp)
        if not gamma > 0:
            return None
        ni_lo, _ = sqrt_bounds(xi * xi + yi * yi)
        _, nj_hi = sqrt_bounds(xj * xj + yj * yj)
        q = sqrt_bounds(xi * xi + yi * yi)[1] + nj_hi + (abs(wi) + abs(wj)) * T
        beta = max(ni_lo - abs(wi) * T, Fraction(0)) ** 2 - (nj_hi + abs(wj) * T) ** 2
        H = max(H, (Vp * q - beta) / gamma)
    return H


def _tilt_bound(sin_hi: Fraction, omc_hi: Fraction):
    """The rational tilt bound ``T >= tan(angle)`` of a cell, or ``None`` when it is wider
    than :data:`MAX_TILT` (or the angle is 90 degrees or more)."""
    cos_lo = 1 - omc_hi
    if not cos_lo > 0:
        return None
    T = Fraction(float_up(sin_hi / cos_lo))
    return T if T <= MAX_TILT else None


def _linear_model(pts, cx, cy):
    """``(P, ell, ups)``: the subset about ``cbar = (cx, cy)``, the affine ``l_i = g_i.Z_i``
    (``(constant, gradient in (delta, tau))``, no ``kappa``) and ``v_j`` with its ``m_j``
    (``None`` where ``m_j = 0``) of the module docstring."""
    P = [(x - cx, y - cy, w) for x, y, w in pts]
    ell, ups = [], []
    for x, y, w in P:
        gx, gy = unit_below(x, y)
        ell.append((gx * x + gy * y, (-gx, -gy, -w * gx, -w * gy)))
        m = Fraction(math.hypot(float(x), float(y)))
        if not (m > 0 and math.isfinite(m)):
            ups.append(None)
            continue
        ups.append(((x * x + y * y + m * m) / (2 * m),
                    (-x / m, -y / m, -w * x / m, -w * y / m), m))
    return P, ell, ups


def sharp_cell_lower(pts, lp, sin_hi: Fraction, omc_hi: Fraction, mc: bool) -> float:
    """The sharp sub-boxes' bound alone (:func:`sharp_lower`, rounded down) for an LP part
    with a ``sharp`` entry: over every axis of the cell with ``|delta|_inf <= h`` about the
    part's centre, the zone width (MZ) or the largest distance (MC) of the subset is at
    least this; ``-inf`` when no bound is established (arguments as
    :func:`lp_cell_lower`).

    Examples
    --------
    >>> pts = [(Fraction(x), Fraction(y), Fraction(z))
    ...        for z in (-1, 1) for x, y in ((1, 0), (0, 1), (-1, 0), (0, -1))]
    >>> sh = ((Fraction(0),) * 4, ((tuple([Fraction(1)] * 8), ()),) * SUBBOXES)
    >>> lp = ((Fraction(0), Fraction(0)), Fraction(1, 10**4), None, None, sh)
    >>> 0.99 < sharp_cell_lower(pts, lp, Fraction(1, 10**3), Fraction(0), True) < 1
    True
    """
    try:
        T = _tilt_bound(sin_hi, omc_hi)
        if T is None or len(lp) < 5 or lp[4] is None:
            return -math.inf
        P, ell, ups = _linear_model(pts, *lp[0])
        got = sharp_lower(ell, ups, P, lp[1], T, lp[4], mc)
        return -math.inf if got is None else float_down(got)
    except (OverflowError, ZeroDivisionError, ValueError):
        return -math.inf


def lp_cell_lower(pts, lp, sin_hi: Fraction, omc_hi: Fraction, V: float, mc: bool) -> float:
    """Rigorous float lower bound of an LP cell (module docstring): over every axis whose
    direction is in the cell, the zone width (MZ) or the largest distance (MC) of the
    subset.  ``pts``: exact ``(x, y, w)`` of the subset in the cell's frame about the claimed
    axis point; ``lp`` from :func:`read_lp`; ``sin_hi, omc_hi`` the cell's angle bounds;
    ``V`` the verifier's target.  ``-inf`` when no bound is established.

    Examples
    --------
    Eight points on a unit circle at heights 0 and 1, the cell a single direction:

    >>> pts = [(Fraction(x), Fraction(y), Fraction(z))
    ...        for z in (0, 1) for x, y in ((1, 0), (0, 1), (-1, 0), (0, -1))]
    >>> lp = ((Fraction(0), Fraction(0)), Fraction(1, 8), ((tuple([Fraction(1)] * 8), ()),) * 5,
    ...       None)
    >>> 0.96 < lp_cell_lower(pts, lp, Fraction(0), Fraction(0), 1.0, True) <= 1.0
    True
    """
    try:
        T = _tilt_bound(sin_hi, omc_hi)
        if T is None:
            return -math.inf
        (cx, cy), h, duals, tilt = lp[:4]
        sharp = lp[4] if len(lp) > 4 else None
        P, ell0, ups = _linear_model(pts, cx, cy)
        ms = [u[2] for u in ups if u is not None]
        ws = [abs(w) for (_, _, w), u in zip(P, ups) if u is not None]
        kappa = 1 - T * T / 2
        ell = [(kappa * t0, [kappa * t for t in ta]) for t0, ta in ell0]
        bounds = []
        for (yw, zw), face in zip(duals, (None,) + FACES):
            a = _affine(ell, yw)
            if a is None:
                return -math.inf
            if not mc:
                zw = [z if u is not None else 0 for z, u in zip(zw, ups)]
                b = _affine([u[:2] if u else (0, (0, 0, 0, 0)) for u in ups], zw)
                if b is None:
                    return -math.inf
                a = (a[0] - b[0], [p - q for p, q in zip(a[1], b[1])])
            bounds.append(_box_min(a, h, T, face))
        lam, mb = bounds[0], min(bounds[1:])
        if not mc and not ms:
            return -math.inf
        F0 = None  # F(0) <= f(0, t) for every tilt t of the box
        for t in [(0, 0)] + ([tilt] if tilt and max(map(abs, tilt)) <= T else []):
            val = max(t0 + ta[2] * t[0] + ta[3] * t[1] for t0, ta in ell)
            if not mc:
                val -= min(u[0] + u[1][2] * t[0] + u[1][3] * t[1] for u in ups if u is not None)
            F0 = val if F0 is None else min(F0, val)

        def inner(box, cap):
            # the box's bound: the larger of lam's and the sharp sub-boxes' (computed only
            # when it can raise the cell's bound, at most cap)
            if sharp is None or box >= cap:
                return box
            got = sharp_lower(ell0, ups, P, h, T, sharp, mc)
            return box if got is None else max(box, got)

        if mc:
            return float_down(min(inner(lam, mb), mb)) if mb >= F0 else -math.inf
        wmax, mmin = max(ws), min(ms)

        def g(s):
            E = (SQRT2_HI * s * h + wmax * T) ** 2 / (2 * mmin)
            return F0 + s * (mb - F0) - E

        Vq = Fraction(max(V, 0.0))
        H = _far_offset(P, Vq, T)
        if H is None:
            return -math.inf
        smax = max(Fraction(1), H / h)
        E1 = (SQRT2_HI * h + wmax * T) ** 2 / (2 * mmin)
        rest = min(g(Fraction(1)), g(smax), Vq)
        return float_down(min(inner(lam - E1, rest), rest))
    except (OverflowError, ZeroDivisionError, ValueError):
        return -math.inf
