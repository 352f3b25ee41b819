"""Directions, frames and projections of the cylinder verifier's witness cells.

The geometry of the cells of :mod:`reference.verifier.cylinder` (whose module docstring has
the proofs: *Angle* and *Displacement*, docs/cylinders.md): a cell is a dyadic square
``(face, level, i, j)`` of one of three cube faces of line directions, with a rational unit
direction ``u0`` (the inverse stereographic image ``(2X, 2Y, 1 - X^2 - Y^2) / (1 + X^2 +
Y^2)`` of exact ``X, Y``).  Here: that direction (:func:`stereo_direction`), the rational
orthonormal frame of a Householder reflection about it (:func:`householder_frame`, over one
integer denominator :func:`integer_frame`), the square's corners and the largest angle
between ``u0`` and a direction of the square (:func:`cell_corners`, :func:`cell_angle`:
the cone ``{v : u0.v >= cos(d) |v|}`` is convex, so the corners bound every direction of
the square), the exact check that the squares cover the three faces (:func:`covers_faces`),
and a cell's subset in that frame, exactly, with the displacement bound ``e_i = |z_i|
sin(d) + |w_i| (1 - cos(d))`` in floats rounded upwards (:func:`cell_coordinates`,
:func:`project_cell`).  Nothing here calls a solver; the cone verifier
(:mod:`reference.verifier.cone_cells`) and the solvers use the same functions.
"""

from __future__ import annotations

from fractions import Fraction
import math

import numpy as np

from reference._errors import CertificateFormatError
from reference.exact.numbers import sqrt_bounds
from reference.exact.points import PointSet



def stereo_direction(X: Fraction, Y: Fraction) -> tuple[Fraction, Fraction, Fraction]:
    """The rational unit vector ``(2X, 2Y, 1 - X^2 - Y^2) / (1 + X^2 + Y^2)``.

    Examples
    --------
    >>> from fractions import Fraction as F
    >>> stereo_direction(F(1, 2), F(0))
    (Fraction(4, 5), Fraction(0, 1), Fraction(3, 5))
    """
    q = 1 + X * X + Y * Y
    return (2 * X / q, 2 * Y / q, (1 - X * X - Y * Y) / q)


def householder_frame(u):
    """Rational orthonormal ``e1, e2`` perpendicular to the rational unit vector ``u``.

    The reflection ``H = I - 2 w w^T / w.w`` with ``w = u + e_z`` (``u_z > -1`` for every
    stereographic image) is orthogonal and rational and maps ``e_z`` to ``-u``; ``e1 =
    H e_x``, ``e2 = H e_y``.

    Examples
    --------
    >>> from fractions import Fraction as F
    >>> e1, e2 = householder_frame((F(4, 5), F(0), F(3, 5)))
    >>> e1, e2
    ((Fraction(3, 5), Fraction(0, 1), Fraction(-4, 5)), (Fraction(0, 1), Fraction(1, 1), Fraction(0, 1)))
    >>> [sum(a * b for a, b in zip(p, q)) for p, q in ((e1, e2), (e1, (F(4, 5), 0, F(3, 5))))]
    [Fraction(0, 1), Fraction(0, 1)]
    """
    w = (u[0], u[1], u[2] + 1)
    ww = w[0] * w[0] + w[1] * w[1] + w[2] * w[2]
    if ww == 0:
        raise CertificateFormatError("cell direction must not be -e_z")
    e1 = tuple((1 if k == 0 else 0) - 2 * w[0] * w[k] / ww for k in range(3))
    e2 = tuple((1 if k == 1 else 0) - 2 * w[1] * w[k] / ww for k in range(3))
    return e1, e2


def cell_corners(face: int, level: int, i: int, j: int):
    """The four corner vectors of cell ``(face, level, i, j)``: ``+1`` at position
    ``face``, the square's coordinates ``(s, t)`` in the other two."""
    side = Fraction(2, 1 << level)
    out = []
    for s in (-1 + i * side, -1 + (i + 1) * side):
        for t in (-1 + j * side, -1 + (j + 1) * side):
            v = [s, t]
            v.insert(face, Fraction(1))
            out.append(tuple(v))
    return out


def cell_angle(u, corners):
    """Rational ``(sin_hi, omc_hi)`` with ``sin(d) <= sin_hi``, ``1 - cos(d) <= omc_hi``,
    ``d`` the largest angle between the line of ``u`` (unit) and a direction of the cell;
    ``None`` when a corner is at 90 degrees or more (see the module docstring).

    Over integers (:func:`_angle_bounds`): ``u = U / q`` and the corners ``c = C / L`` over
    common denominators, so ``u.c / |c| = U.C / (q |C|)``.

    Examples
    --------
    The square ``[0, 1]^2`` of the face ``z = 1`` about ``e_z``: its farthest corner
    ``(1, 1, 1)`` has ``cos^2 = 1/3``:

    >>> s, m = cell_angle(stereo_direction(Fraction(0), Fraction(0)), cell_corners(2, 1, 1, 1))
    >>> s * s >= Fraction(2, 3), (1 - m) ** 2 <= Fraction(1, 3), float(s) < 0.8166
    (True, True, True)
    """
    qu = math.lcm(*(Fraction(t).denominator for t in u))
    U = [Fraction(t).numerator * (qu // Fraction(t).denominator) for t in u]
    L = math.lcm(*(Fraction(t).denominator for c in corners for t in c))
    Cs = [[Fraction(t).numerator * (L // Fraction(t).denominator) for t in c] for c in corners]
    return _angle_bounds(U, qu, Cs)


def cell_angle_of(face: int, level: int, i: int, j: int, X: Fraction, Y: Fraction):
    """:func:`cell_angle` of the cell's direction :func:`stereo_direction` ``(X, Y)`` and its
    :func:`cell_corners`, from integers alone: ``u = U / q`` of :func:`integer_frame`, the
    corners ``L c`` with ``L = 2^level`` (``-1 + i 2/L = (2i - L) / L``; a positive scale
    changes no angle).  The same rationals as ``cell_angle(stereo_direction(X, Y),
    cell_corners(face, level, i, j))``.

    Examples
    --------
    >>> X, Y = Fraction(1, 7), Fraction(-2, 9)
    >>> cell_angle_of(2, 3, 5, 2, X, Y) == cell_angle(stereo_direction(X, Y),
    ...                                                cell_corners(2, 3, 5, 2))
    True
    """
    U, _, _, q = integer_frame(Fraction(X), Fraction(Y))
    L = 1 << level
    Cs = []
    for s in (2 * i - L, 2 * i + 2 - L):
        for t in (2 * j - L, 2 * j + 2 - L):
            c = [s, t]
            c.insert(face, L)
            Cs.append(c)
    return _angle_bounds(U, q, Cs)


def _angle_bounds(U, q, Cs):
    """:func:`cell_angle` of ``u = U / q`` (unit) and the integer corner vectors ``Cs``:
    ``cos(d) >= cos_lo = min_c |U.C| / (q H_C)`` with ``H_C >= |C|`` (``H_C = ceil(sqrt(|C|^2
    4^K)) / 2^K``, ``K`` so that ``H_C`` has about 112 bits: ``H_C <= |C| (1 + 2^-110)``),
    the least of these rationals found by integer cross-multiplication; ``cos_lo`` is capped
    at 1, ``sin_hi`` the upper rational square root of ``1 - cos_lo^2``."""
    dots = [U[0] * c[0] + U[1] * c[1] + U[2] * c[2] for c in Cs]
    if not (all(d > 0 for d in dots) or all(d < 0 for d in dots)):
        return None
    num = den = None
    for d, c in zip(dots, Cs):
        N = c[0] * c[0] + c[1] * c[1] + c[2] * c[2]
        K = max(0, 112 - N.bit_length() // 2)
        M = N << (2 * K)
        H = math.isqrt(M)
        if H * H < M:
            H += 1
        a, b = abs(d) << K, q * H     # |u.c| / |c| >= a / b
        if num is None or a * den < num * b:
            num, den = a, b
    cos_lo = min(Fraction(num, den), Fraction(1))
    sin_hi = sqrt_bounds(1 - cos_lo * cos_lo)[1]
    return sin_hi, 1 - cos_lo


def covers_faces(cells) -> str | None:
    """``None`` when the dyadic squares ``(face, level, i, j)`` cover all three faces,
    else the first uncovered square (exact: a square is covered iff it is listed or its
    four children are covered)."""
    leaves = set(cells)
    inner = set()
    for f, k, i, j in leaves:
        while k > 0:
            k, i, j = k - 1, i >> 1, j >> 1
            if (f, k, i, j) in inner:
                break
            inner.add((f, k, i, j))
    stack = [(f, 0, 0, 0) for f in range(3)]
    while stack:
        node = stack.pop()
        if node in leaves:
            continue
        if node not in inner:
            return "face {} level {} square ({}, {})".format(*node)
        f, k, i, j = node
        stack.extend((f, k + 1, 2 * i + a, 2 * j + b) for a in (0, 1) for b in (0, 1))
    return None


def integer_frame(X: Fraction, Y: Fraction):
    """The direction and Householder frame of :func:`stereo_direction` and
    :func:`householder_frame` over one integer denominator: ``(U, E1, E2, q)`` with integer
    vectors and ``u = U / q``, ``e1 = E1 / q``, ``e2 = E2 / q``.

    With ``X = a / d``, ``Y = b / d`` (``d > 0``) and ``q = a^2 + b^2 + d^2``: ``u = (2ad, 2bd,
    d^2 - a^2 - b^2) / q``; the reflection vector ``u + e_z = (2d / q) (a, b, d)``, and a
    Householder reflection does not change when its vector is scaled, so with ``w = (a, b,
    d)``, ``w.w = q``: ``e1 = e_x - 2 a w / q``, ``e2 = e_y - 2 b w / q``.  The same rationals
    as the two functions (exact arithmetic), a few integer products instead of some forty
    rational operations.

    Examples
    --------
    >>> integer_frame(Fraction(1, 2), Fraction(0))
    ((4, 0, 3), (3, 0, -4), (0, 5, 0), 5)
    >>> u = stereo_direction(Fraction(1, 3), Fraction(-2, 7))
    >>> U, E1, E2, q = integer_frame(Fraction(1, 3), Fraction(-2, 7))
    >>> tuple(Fraction(t, q) for t in U) == u
    True
    >>> (tuple(Fraction(t, q) for t in E1), tuple(Fraction(t, q) for t in E2)) == householder_frame(u)
    True
    """
    d = math.lcm(X.denominator, Y.denominator)
    a, b = X.numerator * (d // X.denominator), Y.numerator * (d // Y.denominator)
    q = a * a + b * b + d * d
    U = (2 * a * d, 2 * b * d, d * d - a * a - b * b)
    E1 = (q - 2 * a * a, -2 * a * b, -2 * a * d)
    E2 = (-2 * a * b, q - 2 * b * b, -2 * b * d)
    return U, E1, E2, q


def cell_coordinates(ps: PointSet, cell, o):
    """The cell's subset in the frame ``(e1, e2, u0)`` of its direction about ``o``, exactly:
    ``([(x, y, z)], sin_hi, omc_hi)`` with :func:`cell_angle`'s bounds; ``None`` when the
    cell is too wide for its direction.  The frame is :func:`householder_frame` of
    :func:`stereo_direction`, computed over one integer denominator
    (:func:`integer_frame`), each point's offset from ``o`` over one denominator too: the
    same rationals, one normalisation per coordinate.

    Examples
    --------
    >>> import numpy as np
    >>> ps = PointSet(np.array([[0.0, 0.0, 2.0], [1.0, 0.0, 0.0]]))
    >>> pts, s, c = cell_coordinates(ps, (2, 3, 4, 4, Fraction(0), Fraction(0), [0, 1]),
    ...                              [Fraction(0)] * 3)
    >>> pts[0][2], abs(pts[1][0]) + abs(pts[1][1]), 0 < s < 1
    (Fraction(2, 1), Fraction(1, 1), True)
    """
    got = _numerators(ps, cell, o)
    if got is None:
        return None
    rows, sin_hi, omc_hi = got
    return [tuple(Fraction(t, Dq) for t in r) for r, Dq in rows], sin_hi, omc_hi


def _numerators(ps: PointSet, cell, o):
    """:func:`cell_coordinates` over integers: ``([((n1, n2, n3), Dq)], sin_hi, omc_hi)``,
    each point's coordinates ``n_k / Dq`` (not reduced), or ``None``."""
    f, k, i, j, X, Y, sub = cell[:7]
    X, Y = Fraction(X), Fraction(Y)
    ang = cell_angle_of(f, k, i, j, X, Y)
    if ang is None:
        return None
    U, E1, E2, q = integer_frame(X, Y)
    o = [Fraction(t) for t in o]
    rows = []
    for idx in sub:
        P = ps.exact(idx)
        D = math.lcm(*(t.denominator for t in P), *(t.denominator for t in o))
        R = [P[m].numerator * (D // P[m].denominator) - o[m].numerator * (D // o[m].denominator)
             for m in range(3)]
        rows.append((tuple(R[0] * e[0] + R[1] * e[1] + R[2] * e[2] for e in (E1, E2, U)),
                     D * q))
    return rows, ang[0], ang[1]


def project_cell(ps: PointSet, cell, o):
    """The cell's subset projected along its direction, exactly, and the displacement bound.

    Returns ``(xy, eps)``: exact coordinates ``((p - o).e1, (p - o).e2)`` of each point of
    the subset, and a rational ``eps >= max_i (|z_i| sin(d) + |w_i| (1 - cos(d)))`` (module
    docstring); ``None`` when the cell is too wide for its direction.  ``eps`` is computed
    in floats rounded upwards: every operand an upper bound (one step above the correctly
    rounded ``float`` of a rational), every operation ``+ * sqrt`` of nonnegative numbers
    (increasing in each operand) followed by one step up, which bounds its exact result;
    an overflow gives ``inf`` (no bound).
    """
    got = cell_coordinates(ps, cell, o)
    if got is None:
        return None
    pts, sin_hi, omc_hi = got
    xy = [(x, y) for x, y, _ in pts]
    return xy, Fraction(_displacement([tuple(float(t) for t in p) for p in pts], sin_hi,
                                      omc_hi))


def _displacement(fl, sin_hi, omc_hi) -> float:
    """A float ``>= max_i (|z_i| sin_hi + |w_i| omc_hi)`` from the correctly rounded floats
    ``fl`` of the exact ``(x, y, z)`` (``float`` of a rational rounds to nearest, so
    ``nextafter(|float(x)|, inf) >= |x|``; then :func:`project_cell`'s directed floats)."""
    s_hi, m_hi = _float_up(sin_hi), _float_up(omc_hi)
    eps = 0.0
    for a, b, c in fl:
        w = _up(math.sqrt(_up(_up_square(_up(abs(a))) + _up_square(_up(abs(b))))))
        e = _up(_up(_up(abs(c)) * s_hi) + (_up(w * m_hi) if omc_hi else 0.0))
        eps = max(eps, e)
    return eps


def project_cell_floats(ps: PointSet, cell, o):
    """:func:`project_cell` without rationals: ``(xy, eps, rnd)`` with ``xy`` the correctly
    rounded floats of the exact projected coordinates (an ``(s, 2)`` array), ``eps`` the
    same displacement bound and ``rnd`` a float ``>=`` every point's rounding distance
    ``|(x, y) - xy_i|``; ``None`` when the cell is too wide or a coordinate overflows.

    Each coordinate is ``n / Dq`` with integers (:func:`cell_coordinates`' numerators), and
    Python's ``int / int`` is correctly rounded: the floats ``float(Fraction(n, Dq))`` gives.
    A correctly rounded ``a`` of ``x`` has ``|x - a| <= ulp(a) / 2`` (at a power of two the
    floats below are twice as dense; at zero ``ulp(0)`` is the least subnormal), so a
    point's rounding distance is at most ``(ulp(a) + ulp(b)) / 2 <= max(ulp(a), ulp(b))``,
    a float, exact.

    Examples
    --------
    >>> import numpy as np
    >>> ps = PointSet(np.array([[0.0, 0.0, 2.0], [1.0, 0.0, 0.0], [0.3, 0.7, 1.0]]))
    >>> cell = (2, 3, 4, 4, Fraction(1, 10), Fraction(0), [0, 1, 2])
    >>> xy, eps, rnd = project_cell_floats(ps, cell, [Fraction(0)] * 3)
    >>> ex, e2 = project_cell(ps, cell, [Fraction(0)] * 3)
    >>> all(abs(Fraction(float(a)) - x) <= rnd for row, p in zip(xy, ex) for a, x in zip(row, p))
    True
    >>> bool(xy.tolist() == [[float(x), float(y)] for x, y in ex]), Fraction(eps) == e2
    (True, True)
    """
    got = _numerators(ps, cell, o)
    if got is None:
        return None
    rows, sin_hi, omc_hi = got
    try:
        fl = [tuple(t / Dq for t in r) for r, Dq in rows]
    except OverflowError:
        return None
    rnd = max(max(math.ulp(a), math.ulp(b)) for a, b, _ in fl)
    xy = np.array([(a, b) for a, b, _ in fl], dtype=np.float64).reshape(-1, 2)
    return xy, _displacement(fl, sin_hi, omc_hi), rnd


def _up(t: float) -> float:
    """A float ``>= `` the exact result of the one round-to-nearest operation that gave
    the float ``t`` (the next float up: the exact value is within half a step)."""
    return math.nextafter(t, math.inf)


def _up_square(t: float) -> float:
    """A float ``>= t^2`` (one IEEE multiplication, then one step up; not ``t ** 2``,
    whose ``pow`` need not be correctly rounded)."""
    return math.nextafter(t * t, math.inf)


def _float_up(q: Fraction) -> float:
    """A float ``>= q`` (``float`` of a rational is correctly rounded, so one step up)."""
    return math.nextafter(float(q), math.inf)
