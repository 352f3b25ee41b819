"""Verifier of cone brackets: ``cone.MZ`` (conicity, docs/cones.md).

**The quantity.**  A cone zone (ISO 1101 conicity; ISO 10360-6 cone) is the region between
two coaxial cones with the same half-angle ``alpha`` (``0 < alpha < pi/2``).  For an axis
through ``C`` along the unit vector ``A`` (pointing the way the cones widen) write, for a
point ``p``, ``h = (p - C).A`` and ``rho = |(p - C) x A|`` (Lagrange's identity), and

    ``e(p) = rho cos(alpha) - h sin(alpha)``.

The solid cone ``{e <= s}`` is exactly the cone with apex at ``h = -s / sin(alpha)`` on the
axis (behind the apex ``s + h sin(alpha) < 0 <= rho cos(alpha)``, so no point there is
inside), hence the zone between the cones of offsets ``s_in <= s_out`` is exactly ``{s_in
<= e(p) <= s_out}``, for every point, near or beyond either apex; its width measured along
the surface normal (the distance of the two parallel generators in a meridian half-plane)
is ``s_out - s_in``.  ``e(p) - s`` is the signed orthogonal distance of ``p`` from the cone
``{e = s}`` only where the foot of the perpendicular lies on the generator, i.e. ``(h - h_a)
cos(alpha) + rho sin(alpha) >= 0`` with ``h_a = -s / sin(alpha)``; near the apex the zone's
true thickness is larger, and the conicity is by definition the normal separation ``s_out -
s_in``.  The conicity of the points is the least such width over every axis and every
half-angle; ``W(axis, alpha) = max_i e_i - min_i e_i``.

**Upper bound** (the claimed zone).  The claim gives ``C`` exactly (offsets from the data
point ``origin``), a rational unit ``A`` (``|A|^2 = 1`` exactly), a rational pair ``(cos,
sin)`` with ``cos^2 + sin^2 = 1``, both ``> 0``, and exact offsets.  The verifier decides
exactly (outward-rounded intervals as a filter, then rationals and exact comparisons of
numbers ``c sqrt(q) - s h``, see :func:`sign_sqrt_diff`) that ``s_in <= e_i <= s_out`` for
every point and that the listed contacts are exactly the points of largest / least ``e``.
So ``upper = s_out - s_in`` (rounded up) is the width of a cone zone holding every point.

**Lower bound** (the witness cells; all of it can only weaken the bound).  Directions as for
cylinders (:mod:`reference.verifier.cylinder`): dyadic squares of the three cube faces,
checked to cover every line direction; a cell names a rational unit ``u0`` (stereographic
``X, Y``) and a subset ``S`` (a subset needs no wider zone: monotonicity).  Write ``t =
tan(alpha)``; with the axis orientation ``u.u0 > 0`` every cone of the cell has some real
``t`` (the other orientation is ``-t``; ``t = 0`` adds the cylinders, a superset, which
can only lower the bound).

1. *Rotation.*  The cell's angle ``d`` (corners, convex cone) bounds the angle between the
   cone's axis and ``u0``; the rotation about an axis through ``C`` taking one to the other
   moves each ``p`` by at most ``|p - C| 2 sin(d/2) <= |p - C| sqrt(2 (1 - cos d))``, and
   ``e`` is 1-Lipschitz in ``p`` (``|cos| |Delta_perp| + |sin| |Delta_par| <= |Delta|``), so
   ``W >= W' - 2 eps`` where ``W'`` is the width of the *unrotated* points about a cone of
   direction exactly ``u0`` and ``eps`` the largest move over ``S``.
2. *Frame.*  ``(x_i, y_i, z_i)`` the exact coordinates of ``p_i - C`` in the Householder
   frame ``(e1, e2, u0)``, ``P_i = (x_i, y_i) - cbar`` (``cbar`` from the certificate).  A
   cone of direction ``u0`` has its axis through ``C + cbar + delta`` (in the plane ``z =
   0``), ``rho_i = |P_i - delta|``, ``h_i = z_i`` up to a constant, and ``W' = cos(alpha)
   D(delta, t)``, ``D = max_i (rho_i - t z_i) - min_j (rho_j - t z_j)``.
3. *Tails in t.*  For a pair with ``Dz = z_j - z_i > 0`` and ``c = |P_i - P_j|``: ``D >=
   t Dz - c`` (``rho_i - rho_j >= -c``), and ``phi(t) = (t Dz - c) / sqrt(1 + t^2)`` has
   derivative of the sign of ``Dz + t c > 0`` for ``t >= 0``: for every ``t >= t_hi >= 0``,
   ``W' >= phi(t_hi)``.  Mirrored (``t -> -t``, the pair swapped) for ``t <= t_lo <= 0``.
4. *Pieces.*  The certificate's breaks ``t_lo = b_0 < ... < b_m = t_hi`` cut the rest into
   pieces; in each, with ``|g_i| <= 1`` rational (``rho_i >= g_i.(P_i - delta)``) and
   ``m_j > 0`` (AM-GM: ``rho_j <= v_j + |delta|^2 / (2 m_j)``, ``v_j = (|P_j|^2 + m_j^2) /
   (2 m_j) - P_j.delta / m_j``), ``D >= f(delta, t) - |delta|^2 / (2 m)``, ``f = max_i
   (g_i.(P_i - delta) - t z_i) - min_{j in J} (v_j - t z_j)``, jointly convex and piecewise
   affine in ``(delta, t)`` (``t`` enters exactly: no remainder in ``t``), ``J`` the points
   with a positive weight, ``m = min_J m_j``.  Weak duality (any weights ``>= 0``,
   normalised) bounds ``f`` on the box ``|delta|_inf <= h`` (``lam``) and on its four faces
   (``mb``) exactly.  ``F(delta) = min_t f`` is convex, so for ``|delta|_inf = s h``, ``s >=
   1``: ``D >= g(s) = F0 + s (mb - F0) - s^2 h^2 / m`` (``F0 = min f(0, b)`` over the
   piece's ends ``>= F(0)``), concave: at least ``min(g(1), g(Smax))`` on ``[1, Smax]``.
4'. *Ring pieces.*  A piece may instead name a ring ``R`` (part of ``S``, at most ten
   points): for every cone of the cell with ``|t| <= tm``, ``W >= cos(alpha) (spread_R(rho)
   - tm spread_R(h))`` (``rho_i - t h_i`` differ over ``R`` by at least the spread of
   ``rho`` less ``|t|`` times that of ``h``); ``spread_R(rho)`` is at least the cylinder
   cell's first-order bound of ``R`` (the 2-D minimum zone of the projection less the
   displacement, :func:`reference.verifier.cylinder.mz_cell_lower`, which accounts for the
   direction itself) and ``spread_R(h) <= max_R z - min_R z + 2 eps`` (``|(p_i - p_j).(u -
   u0)| <= |p_i - p_j| chord``).  Bound: ``x / sqrt(1 + tm^2)`` for ``x >= 0``, else ``x``.
5. *Far offsets.*  ``V`` the verifier's target (from the verified claim, never from the
   certificate).  If ``W <= V`` then ``W' <= V + 2 eps``, so for any pair ``rho_i - rho_j
   <= B = max_ends t (z_i - z_j) + (V + 2 eps) sqrt(1 + tm^2)`` (``tm`` the piece's largest
   ``|t|``), hence with ``G = P_j - P_i`` in the sector ``sigma delta_k = |delta|_inf``:
   ``|P_i|^2 - |P_j|^2 + 2 |delta|_inf (sigma G_k - |G_o|) <= B+ (|P_i| + |P_j| + 2 sqrt2
   |delta|_inf)``: no cone with ``|delta|_inf > H = max_k (B+ q + |P_j|^2 - |P_i|^2) /
   gamma_k`` (``gamma_k = 2 (sigma G_k - |G_o|) - 2 sqrt2 B+ > 0``) has ``W <= V``.
   ``Smax = max(1, H / h)``.
6. *The (LP) piece's bound* on ``W``: ``min(conv(lam - h^2/m), conv(min(g(1), g(Smax))), V)`` with
   ``conv(x) = x / sqrt(1 + tm^2) - 2 eps`` for ``x >= 0`` (``cos(alpha) >= 1 / sqrt(1 +
   tm^2)``) and ``x - 2 eps`` for ``x < 0`` (``cos <= 1``).  The cell's bound is the least of
   its pieces and tails; the lower bound the least over the cells (and ``>= 0``).
7. *Tilt pieces* (second order in the direction, :mod:`reference.verifier.cone_lp`, where
   the proof is written out).  A cell may instead cut ``[b_0, b_m]`` into intervals of
   ``t' = t / sqrt(1 + |tau|^2)`` (``tau`` the axis tilt about ``u0``, ``|t'| <= |t|`` with
   the sign of ``t``, so they cover every cone the tails of step 3 leave): the tilt is a
   variable of the linear model, the bilinear ``t' tau`` terms are minimised exactly (the
   dual function is concave in ``t'`` after the exact minimum over the box in ``(delta,
   tau)``), convexity in ``delta`` is used only for a fixed ``(tau, t')``, and the far
   offsets are excluded with the tilt's terms.  No rotation is paid: the loss is quadratic
   in the cell's angle.  A cell's pieces are all of this kind or none.
8. *Sharp pieces* (a kind of tilt piece, :mod:`reference.verifier.cone_sharp`, where the
   proof is written out).  The tilt piece's remainders kept pointwise and convex (the
   AM-GM sum, ``1/n >= 1 - |tau|^2/2``, ``sqrt(1 + t^2) <= sqrt(1 + t'^2) + tm^2 |tau|^2 /
   2``), the box cut at a point into 32 sub-boxes, each with its own weights: the
   function to keep ``>= 0`` is concave in ``(delta, tau)`` and in ``t'``, so it is checked
   at the sub-boxes' vertices; passing proves ``W >= V`` on the box, nothing lost at the
   cut.

Every step is exact rational arithmetic on the exact input except ``sqrt`` (rational
bounds, outward) and the final rounding down.  ``certified`` iff ``upper - lower <= slack``
(the circle verifiers' ``1e-12 min(value, D) + 64 u D``); otherwise ``undecided`` with the
bracket; ``refuted`` only for a point outside the claimed zone or wrong contacts.  How far
the bracket closes in how many cells is measured in docs/cones.md.
"""

from __future__ import annotations

from fractions import Fraction
import math

import numpy as np

from reference._errors import CertificateFormatError
from reference.exact.interval import Interval
from reference.exact.numbers import float_down, float_up, MAX_COORDINATE
from reference.exact.points import PointSet
from reference.verifier.certificate import (Certificate, register_verifier, Verdict,
                                            Verification)
from reference.verifier.circle import closing_target, gap_closed, slack_of
from reference.verifier.cone_cells import cone_cell_lower, read_cells
from reference.verifier.cylinder import MAX_EXACT_EXTREMES
from reference.verifier.flat_claims import (check_index, check_indices, claim_field,
                                            claim_number, claim_numbers)


# ------------------------------------------------------------------ exact comparisons

def sign_sqrt_minus(a: Fraction, q: Fraction) -> int:
    """The sign of ``sqrt(a) - q`` (``a >= 0`` rational, ``q`` rational), exactly.

    Examples
    --------
    >>> sign_sqrt_minus(Fraction(2), Fraction(7, 5)), sign_sqrt_minus(Fraction(4), Fraction(2))
    (1, 0)
    """
    if q < 0:
        return 1
    d = a - q * q
    return (d > 0) - (d < 0)


def sign_sqrt_diff(a: Fraction, b: Fraction, D: Fraction) -> int:
    """The sign of ``sqrt(a) - sqrt(b) - D`` (``a, b >= 0``, all rational), exactly.

    With ``R = sqrt(b) + D``: if ``R < 0`` the sign is ``+1``; if ``R = 0`` it is the sign
    of ``a``; else that of ``a - R^2 = K - 2 D sqrt(b)``, ``K = a - b - D^2``, itself a
    comparison of one square root with a rational.

    Examples
    --------
    >>> sign_sqrt_diff(Fraction(9), Fraction(4), Fraction(1))        # 3 - 2 - 1
    0
    >>> sign_sqrt_diff(Fraction(2), Fraction(3), Fraction(-1, 3))    # 1.414 - 1.732 + 0.333
    1
    """
    sR = sign_sqrt_minus(b, -D)
    if sR < 0:
        return 1
    if sR == 0:
        return int(a > 0)
    K = a - b - D * D
    if D == 0:
        return (K > 0) - (K < 0)
    if D > 0:
        return -sign_sqrt_minus(4 * D * D * b, K)
    return sign_sqrt_minus(4 * D * D * b, -K)


# ------------------------------------------------------------------ the claimed zone

def read_cone(cl, ps: PointSet):
    """``(C, A, c, s, s_in, s_out)`` from a ``cone.MZ`` claim (exact), checking that ``A``
    is a unit vector and ``(c, s)`` a point of the unit circle in the open first quadrant
    exactly (see the module docstring)."""
    g = claim_numbers(claim_field(cl, "point"), 3, "point")
    o = check_index(claim_field(cl, "origin"), ps.n, "origin")
    P = ps.exact(o)
    C = [P[j] + g[j] for j in range(3)]
    A = claim_numbers(claim_field(cl, "direction"), 3, "direction")
    if sum(a * a for a in A) != 1:
        raise CertificateFormatError("certificate direction must be a unit vector exactly "
                                     "(a rational point of the sphere)")
    c, s = claim_numbers(claim_field(cl, "cos_sin"), 2, "cos_sin")
    if not (c > 0 and s > 0 and c * c + s * s == 1):
        raise CertificateFormatError("certificate cos_sin must be (cos, sin) of a half-angle "
                                     "in (0, 90) degrees exactly: both > 0, squares summing "
                                     "to 1")
    s_in = claim_number(claim_field(cl, "s_inner"), "s_inner")
    s_out = claim_number(claim_field(cl, "s_outer"), "s_outer")
    return C, A, c, s, s_in, s_out


def cone_extremes(ps: PointSet, C, A, c: Fraction, s: Fraction):
    """The points of largest and least ``e = c rho - s h`` about the axis ``(C, A)`` (``A``
    rational unit), exactly: ``(top, (q, h) of top[0], bottom, (q, h) of bottom[0])`` with
    ``q = rho^2`` and ``h`` rationals; ``None`` when too many points may be extreme or a
    value leaves the float range.

    Examples
    --------
    >>> from fractions import Fraction as F
    >>> ps = PointSet(np.array([[1.0, 0, 0], [0, 2.0, 0], [0, 0, 1.0], [-1.0, 0, 1.0],
    ...                         [0, 1.0, 3.0], [2.0, 0, 0]]))
    >>> top, qt, bot, qb = cone_extremes(ps, [F(0)] * 3, [F(0), F(0), F(1)], F(3, 5), F(4, 5))
    >>> top, bot
    ([1, 5], [4])
    """
    v = ps.values
    o = v[0]
    inexact = not ps.exact_floats

    def iv(q):
        return Interval(float_down(q), float_up(q))

    X = [Interval.of_floats(v[:, j], inexact) - float(o[j]) - iv(C[j] - Fraction(float(o[j])))
         for j in range(3)]
    ax, ay, az = (iv(t) for t in A)
    q = ((X[1] * az - X[2] * ay).square() + (X[2] * ax - X[0] * az).square()
         + (X[0] * ay - X[1] * ax).square())
    h = X[0] * ax + X[1] * ay + X[2] * az
    e = iv(c) * q.sqrt() - iv(s) * h
    if not (np.all(np.isfinite(e.hi)) and np.all(np.isfinite(e.lo))):
        return None
    top = np.flatnonzero(e.hi >= e.lo.max())
    bot = np.flatnonzero(e.lo <= e.hi.min())
    if top.size + bot.size > MAX_EXACT_EXTREMES:
        return None
    cc = c * c
    cache = {}

    def qh(i):
        if i not in cache:
            P = ps.exact(i)
            Q = [P[m] - C[m] for m in range(3)]
            cr = (Q[1] * A[2] - Q[2] * A[1], Q[2] * A[0] - Q[0] * A[2],
                  Q[0] * A[1] - Q[1] * A[0])
            cache[i] = (sum(t * t for t in cr), sum(a * b for a, b in zip(Q, A)))
        return cache[i]

    def cmp(i, j):  # sign of e_i - e_j
        (qi, hi), (qj, hj) = qh(i), qh(j)
        return sign_sqrt_diff(cc * qi, cc * qj, s * (hi - hj))

    def extreme(idx, sign):
        best = [int(idx[0])]
        for i in idx[1:]:
            r = sign * cmp(int(i), best[0])
            if r > 0:
                best = [int(i)]
            elif r == 0:
                best.append(int(i))
        return sorted(best)

    t, b = extreme(top, 1), extreme(bot, -1)
    return t, qh(t[0]), b, qh(b[0])


def _zone_check(ps, C, A, c, s, s_in, s_out, wit):
    """``None`` when every point lies in the zone and the contacts are exactly the extreme
    points, else the :class:`Verification` that ends the check."""
    if max(abs(x) for x in C) > MAX_COORDINATE or max(abs(s_in), abs(s_out)) > 2 * MAX_COORDINATE:
        return Verification(Verdict.UNDECIDED, f"the claimed axis point or offsets are beyond "
                            f"{MAX_COORDINATE:g}, outside the range this verifier supports "
                            "(docs/threat_model.md)")
    ext = cone_extremes(ps, C, A, c, s)
    if ext is None:
        return Verification(Verdict.UNDECIDED, "too many points may be extreme to decide them "
                                               "exactly (or the zone is out of range)")
    top, (qt, ht), bot, (qb, hb) = ext
    # e <= s_out  <=>  c sqrt(q) <= s_out + s h ;  e >= s_in  <=>  c sqrt(q) >= s_in + s h
    if sign_sqrt_minus(c * c * qt, s_out + s * ht) > 0:
        return Verification(Verdict.REFUTED, f"point {top[0]} lies outside the claimed outer "
                                             "cone")
    if sign_sqrt_minus(c * c * qb, s_in + s * hb) < 0:
        return Verification(Verdict.REFUTED, f"point {bot[0]} lies inside the claimed inner "
                                             "cone")
    listed = [check_indices(claim_field(wit, k, "witness"), ps.n, k, distinct=True)
              for k in ("contacts_outer", "contacts_inner")]
    if listed[0] != top or listed[1] != bot:
        return Verification(Verdict.REFUTED, "the contacts are not exactly the points of "
                                             "largest and least deviation")
    return None


@register_verifier("cone.MZ")
def verify_cone_mz(cert: Certificate, ps: PointSet) -> Verification:
    """Verifier of ``cone.MZ`` certificates (module docstring).

    Claim: ``origin`` (a point index), ``point`` (offsets from it), ``direction`` (a rational
    unit vector, the way the cones widen), ``cos_sin`` (the half-angle's rational cosine and
    sine), ``s_inner``, ``s_outer`` (exact offsets: the zone is ``s_inner <= rho cos - h sin
    <= s_outer``).  Witness: ``contacts_outer``, ``contacts_inner`` (exactly the points of
    largest / least deviation) and ``cells``.
    """
    cl, wit = cert.claim, cert.witness
    if ps.dim != 3:
        return Verification(Verdict.REFUTED, f"the certificate is for 3-D points; got {ps.dim}-D")
    C, A, c, s, s_in, s_out = read_cone(cl, ps)
    if not s_in <= s_out:
        return Verification(Verdict.REFUTED, "offsets must satisfy s_inner <= s_outer")
    bad = _zone_check(ps, C, A, c, s, s_in, s_out, wit)
    if bad is not None:
        return bad
    upper = float_up(s_out - s_in)
    cells, why = read_cells(wit, ps.n)
    if cells is None:
        return Verification(Verdict.UNDECIDED, why, upper_bound=upper)
    D = ps.extent()
    slack = slack_of(D, upper)
    target = closing_target(upper, slack)
    lower, weakest = math.inf, None
    for cell in cells:
        lb = cone_cell_lower(ps, cell, C, target)
        if lb < lower:
            lower, weakest = lb, cell[:4]
    lower = max(lower, 0.0)
    details = {"cells": len(cells), "weakest_cell": list(weakest or ()),
               "pieces": sum(len(c[8]) for c in cells)}
    if gap_closed(upper, lower, slack):
        return Verification(Verdict.CERTIFIED, f"the bracket is closed: minimum-zone conicity "
                            f"{upper!r} (gap {upper - lower:.3g} <= slack {slack:.3g}, "
                            f"{len(cells)} cells)", lower_bound=lower, upper_bound=upper,
                            slack=slack, details=details)
    return Verification(Verdict.UNDECIDED, f"proved bracket {lower!r} <= minimum-zone conicity "
                        f"<= {upper!r} (gap {upper - lower:.3g} > slack {slack:.3g}; weakest "
                        f"cell {tuple(weakest or ())})", lower_bound=lower, upper_bound=upper,
                        slack=slack, details=details)
