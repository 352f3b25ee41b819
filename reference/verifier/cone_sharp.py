"""Sharp tilt pieces of the cone cells: pointwise remainders, checked at the vertices.

A tilt piece (:mod:`reference.verifier.cone_lp`) pays its remainders cell-wide: the
AM-GM term ``E(1)``, the factor ``kappa = 1 - T^2/2`` on every lower model and ``cos(alpha)
>= 1 / R`` at the piece's largest ``|t'|``, the last one first order in the piece's width
in ``t'``.  A piece holding the optimum then bounds below it by that loss.  A *sharp
piece* keeps every remainder as a function of the point, convex, so that what the
certificate's weights must beat vanishes at the claimed cone; docs/cones.md ("Sharp
pieces") has the same proof.

**Notation** (:mod:`reference.verifier.cone_lp`).  The cell's frame ``(e1, e2, u0)``,
``P_i = (x_i, y_i) - cbar``, ``w_i`` the frame coordinates of ``p_i - C``; an axis of the
cell has direction ``(u0 + tau_1 e1 + tau_2 e2) / n``, ``n = sqrt(1 + |tau|^2)``, through
``C + cbar + delta``; ``Z_i = P_i - delta - w_i tau``, ``r_i = sqrt(|Z_i|^2 - (Z_i.tau)^2 /
n^2)``, ``t' = t / n``, ``k_i = r_i - t' (w_i + P_i.tau)``, ``D = max_i k_i - min_j k_j``
and ``W = cos(alpha) D``, ``cos(alpha) = 1 / sqrt(1 + t^2)``, ``t^2 = t'^2 (1 + |tau|^2)``.

**The box.**  ``|delta|_inf <= h``, ``|tau|_inf <= T`` (the cell's tilt bound: it holds
every direction of the cell), ``t'`` in the piece ``[t_lo, t_hi]``: five coordinates
``x = (delta_1, delta_2, tau_1, tau_2, t')``.  The certificate's *cut* ``c`` (clipped into
the box) splits it into 32 sub-boxes: sub-box ``b`` takes ``[lo_k, c_k]`` in coordinate
``k`` where bit ``k`` of ``b`` is 0, else ``[c_k, hi_k]``.  Each has its own weights ``y, z
>= 0`` (normalised, any values: weak duality).

**Pointwise minorant.**  On the box, with rational ``|g_i| <= 1``, ``m_j > 0``:

* ``r_i >= |Z_i| / n`` (``(Z_i.tau)^2 <= |Z_i|^2 |tau|^2``) ``>= |Z_i| (1 - |tau|^2 / 2)``
  (``1 / sqrt(1 + x) >= 1 - x/2``) ``>= g_i.Z_i - zeta_i |tau|^2 / 2``, ``zeta_i = |P_i|_hi +
  sqrt2 (h + |w_i| T) >= |Z_i|``; so ``k_i >= l_i - zeta_i |tau|^2 / 2`` with ``l_i =
  g_i.Z_i - t' (w_i + P_i.tau)``;
* ``r_j <= |Z_j| <= (|Z_j|^2 + m_j^2) / (2 m_j) = v_j + |delta + w_j tau|^2 / (2 m_j)``
  (AM-GM, ``v_j`` affine in ``(delta, tau)``); so ``k_j <= u_j + |delta + w_j tau|^2 / (2
  m_j)``, ``u_j = v_j - t' (w_j + P_j.tau)``.

Hence ``D >= sum y_i k_i - sum z_j k_j >= A - Q - K |tau|^2``: ``A = sum y_i l_i - sum z_j
u_j`` (affine in ``delta``; in ``(tau, t')`` bilinear: terms ``1, delta, tau, t', t' tau``),
``Q = sum z_j |delta + w_j tau|^2 / (2 m_j)`` (convex: nonnegative sum of convex
quadratics) and ``K = sum y_i zeta_i / 2`` (a constant), the sums over normalised weights.

**The angle, pointwise.**  ``sqrt(a + b) <= sqrt(a) + b / (2 sqrt(a))`` with ``a = 1 +
t'^2 >= 1``, ``b = t'^2 |tau|^2``: ``sqrt(1 + t^2) <= sqrt(1 + t'^2) + tm^2 |tau|^2 / 2``,
``tm`` the sub-box's largest ``|t'|``.  So for the target ``V >= 0``, ``W >= V`` follows
from ``D >= V sqrt(1 + t^2)``, which follows from

    ``Phi = A - Q - (K + V tm^2 / 2) |tau|^2 - V sqrt(1 + t'^2) >= 0``.

**The vertices suffice.**  For fixed ``t'``, ``Phi`` is an affine function of ``(delta,
tau)`` less convex ones: concave, so its least value on the ``(delta, tau)`` box is at one
of its 16 vertices.  For fixed ``(delta, tau)``, ``Phi`` is affine in ``t'`` less ``V
sqrt(1 + t'^2)`` (convex): concave, least at an end of the sub-box's ``t'`` interval.  So
``min_sub-box Phi = min_{t' end} min_{(delta, tau)} Phi`` is taken at one of the 32
vertices.  Each vertex value is exact rational arithmetic but ``sqrt(1 + t'^2)`` and
``|P_i|`` (rational upper bounds).  If every vertex of every sub-box has ``Phi >= 0``, every
cone of the cell with ``|delta|_inf <= h`` and ``t'`` in the piece has ``W >= V``.

**The piece's bound**: ``min(inside, outside, V)``, ``inside = V`` when the vertices pass
and else the tilt piece's box bound, ``outside`` the tilt piece's bound beyond the box
(convexity in ``delta`` with the face weights, the far-offset exclusion:
:func:`reference.verifier.cone_lp.tilt_parts`, ``V`` when ``H <= h``).  The piece's
``center``, ``h`` and five ``duals`` are a tilt piece's; ``cut`` (five numbers) and
``sharp`` (32 ``[y, z]`` pairs) are added.  Composition: :mod:`reference.verifier.cone`
takes the least over pieces, tails and cells, and certifies when it reaches its target
``V`` (the verified upper bound less the slack), so a piece returning ``V`` is what a
piece holding the optimum must return.  Nothing depends on ``c`` being the optimum: any
cut and weights are valid (a forged one fails a vertex, and the piece falls back).
The verifier drops weights below ``2^-60`` of their vector's largest and rounds the cut to
about ``2^-60`` of its interval (:func:`_relative`, :func:`_coarse`): valid for the same
reason, and it bounds the rationals' size against denormal-perturbed forgeries.
"""

from __future__ import annotations

from fractions import Fraction

from reference._errors import CertificateFormatError
from reference.exact.numbers import sqrt_bounds
from reference.verifier.cone_lp import (_models, float_number, read_pairs, read_tilt_piece,
                                        tilt_parts, weighted_mean)
from reference.verifier.cylinder_lp import SQRT2_HI


#: sub-boxes of a sharp piece (two halves in each of the five coordinates)
SUBBOXES = 32


def read_sharp_piece(obj, s: int):
    """``("sharp", cbar, h, duals, cut, pairs)`` from a sharp piece: a tilt piece
    (:func:`reference.verifier.cone_lp.read_tilt_piece`) with ``cut`` (five numbers
    ``delta_1, delta_2, tau_1, tau_2, t'``) and ``sharp`` (:data:`SUBBOXES` ``[y, z]``
    pairs over the cell's ``s`` subset points).  Values are rounded to floats.

    Examples
    --------
    >>> p = read_sharp_piece({"center": [0, 0], "h": 0.5, "duals": [[[1], [1]]] * 5,
    ...                       "cut": [0, 0, 0, 0, 0.25], "sharp": [[[1], [1]]] * 32}, 1)
    >>> p[0], p[4][4], len(p[5])
    ('sharp', Fraction(1, 4), 32)
    """
    _, cbar, h, duals = read_tilt_piece(obj, s)
    cut = obj.get("cut")
    if isinstance(cut, (str, bytes)) or not hasattr(cut, "__len__") or len(cut) != 5:
        raise CertificateFormatError("sharp piece cut must be five numbers")
    cut = tuple(float_number(x, "sharp piece cut") for x in cut)
    return "sharp", cbar, h, duals, cut, read_pairs(obj.get("sharp"), SUBBOXES, s,
                                                    "sharp piece weights")


def _subbox(b: int, lo, hi, cut):
    """The intervals of sub-box ``b``: ``[lo_k, c_k]`` where bit ``k`` is 0, else ``[c_k,
    hi_k]``."""
    return [(lo[k], cut[k]) if not (b >> k) & 1 else (cut[k], hi[k]) for k in range(5)]


#: weights below this fraction of their vector's largest are dropped, and a cut is rounded
#: to this fraction of its interval (any weights and cut are valid, so this only bounds the
#: size of the rationals: forged denormal perturbations cost 13 times an honest piece)
COARSE = Fraction(1, 1 << 60)


def _relative(ws):
    """The weights divided by their largest, those below :data:`COARSE` of it set to 0
    (the weighted means are normalised, so only the dropped weights change them; any
    weights are valid)."""
    mx = max(ws, default=Fraction(0))
    if not mx > 0:
        return ws
    return [w / mx if w >= mx * COARSE else Fraction(0) for w in ws]


def _coarse(x, lo, hi):
    """``x`` rounded to a multiple of a power of two near :data:`COARSE` times ``hi - lo``,
    then clipped into ``[lo, hi]`` (any cut in the box is valid)."""
    span = hi - lo
    if not span > 0:
        return lo
    e = span.numerator.bit_length() - span.denominator.bit_length() - 60
    q = Fraction(2) ** e
    return min(max(Fraction(round(x / q)) * q, lo), hi)


def sharp_holds(xyz, cbar, h: Fraction, T: Fraction, t_lo: Fraction, t_hi: Fraction, cut,
                pairs, V: Fraction, cache=None) -> bool:
    """Does ``Phi >= 0`` hold at every vertex of every sub-box (module docstring)?  Then
    every cone of the cell with ``|delta|_inf <= h`` and ``t'`` in ``[t_lo, t_hi]`` has
    ``W >= V``.

    Examples
    --------
    Two rings of four points on the cylinder of radius 1 and a point at radius 1/2
    between them (the zone ``D >= 1/2`` for ``t' = 0``), one weight on it and one on a ring
    point: the vertices pass for ``V = 1/4`` on a small box, not for ``V = 1``:

    >>> F = Fraction
    >>> pts = [(F(1), F(0), F(0)), (F(0), F(1), F(0)), (F(-1), F(0), F(0)),
    ...        (F(0), F(-1), F(0)), (F(1), F(0), F(2)), (F(0), F(1), F(2)),
    ...        (F(-1), F(0), F(2)), (F(0), F(-1), F(2)), (F(1, 2), F(0), F(1))]
    >>> y, z = [F(1)] + [F(0)] * 8, [F(0)] * 8 + [F(1)]
    >>> args = ((F(0), F(0)), F(1, 1000), F(1, 1000), F(0), F(1, 1000), [F(0)] * 5,
    ...         [(y, z)] * 32)
    >>> sharp_holds(pts, *args, F(1, 4)), sharp_holds(pts, *args, F(1))
    (True, False)
    """
    cx, cy = cbar
    key = ("sharp", cx, cy)
    if cache is not None and key in cache:
        P, w, ell, ups, ms = cache[key]
    else:
        P, w, ell, ups, ms = _models(xyz, cx, cy, Fraction(1))
        if cache is not None:
            cache[key] = (P, w, ell, ups, ms)
    lo = (-h, -h, -T, -T, t_lo)
    hi = (h, h, T, T, t_hi)
    c = [_coarse(x, a, b) for x, a, b in zip(cut, lo, hi)]
    zeta = {}
    for b, pair in enumerate(pairs):
        yw, zw = (_relative(ws) for ws in pair)
        I = [i for i, wt in enumerate(yw) if wt > 0]
        J = [j for j, wt in enumerate(zw) if wt > 0]
        if not I or not J or any(ups[j] is None for j in J):
            return False
        for i in I:
            if i not in zeta:
                x, y = P[i]
                zeta[i] = sqrt_bounds(x * x + y * y)[1] + SQRT2_HI * (h + abs(w[i]) * T)
        ty, tz = sum(yw[i] for i in I), sum(zw[j] for j in J)
        la = weighted_mean([ell[i] for i in I], [yw[i] for i in I])
        ua = weighted_mean([ups[j] for j in J], [zw[j] for j in J])
        a = [p - q for p, q in zip(la, ua)]
        K = sum(yw[i] * zeta[i] for i in I) / (2 * ty)
        qa = sum(zw[j] / (2 * ms[j]) for j in J) / tz                     # |delta|^2
        qb = sum(zw[j] * w[j] / ms[j] for j in J) / tz                    # delta.tau
        qc = sum(zw[j] * w[j] * w[j] / (2 * ms[j]) for j in J) / tz       # |tau|^2
        iv = _subbox(b, lo, hi, c)
        tm = max(abs(iv[4][0]), abs(iv[4][1]))
        for tp in iv[4]:
            base = a[0] + a[5] * tp - V * sqrt_bounds(1 + tp * tp)[1]
            c3, c4 = a[3] + a[6] * tp, a[4] + a[7] * tp
            ktau = qc + K + V * tm * tm / 2
            for d1 in iv[0]:
                for d2 in iv[1]:
                    dd = base + a[1] * d1 + a[2] * d2 - qa * (d1 * d1 + d2 * d2)
                    for t1 in iv[2]:
                        for t2 in iv[3]:
                            phi = (dd + c3 * t1 + c4 * t2 - qb * (d1 * t1 + d2 * t2)
                                   - ktau * (t1 * t1 + t2 * t2))
                            if phi < 0:
                                return False
    return True


def sharp_piece_bound(xyz, piece, t_lo: Fraction, t_hi: Fraction, T: Fraction, V: Fraction,
                      cache=None) -> Fraction | None:
    """Lower bound on ``W`` over the cones of the cell with ``t'`` in ``[t_lo, t_hi]`` from a
    sharp piece (:func:`read_sharp_piece`; module docstring): ``V`` when the vertices pass
    and the offsets beyond the box are excluded or bounded to ``V``; ``None`` when not
    established.

    Examples
    --------
    >>> F = Fraction
    >>> pts = [(F(1), F(0), F(0)), (F(0), F(1), F(0)), (F(-1), F(0), F(0)),
    ...        (F(0), F(-1), F(0)), (F(1), F(0), F(2)), (F(0), F(1), F(2)),
    ...        (F(-1), F(0), F(2)), (F(0), F(-1), F(2)), (F(1, 2), F(0), F(1))]
    >>> y, z = [F(1)] + [F(0)] * 8, [F(0)] * 8 + [F(1)]
    >>> def piece(h):
    ...     return ("sharp", (F(0), F(0)), h, [(y, z)] * 5, [F(0)] * 5, [(y, z)] * 32)
    >>> sharp_piece_bound(pts, piece(F(1, 1000)), F(0), F(1, 1000), F(1, 1000), F(1, 4))
    Fraction(1, 4)

    On a box of ``h = 2`` a vertex fails and the tilt piece's bound is what is left:

    >>> sharp_piece_bound(pts, piece(F(2)), F(0), F(1, 1000), F(1, 1000), F(1, 4)) < 0
    True
    """
    _, cbar, h, duals, cut, pairs = piece
    parts = tilt_parts(xyz, ("tilt", cbar, h, duals), t_lo, t_hi, T, V, cache)
    if parts is None:
        return None
    inside, outside = parts
    if sharp_holds(xyz, cbar, h, T, t_lo, t_hi, cut, pairs, V, cache):
        inside = V
    return min(inside, outside, V)
