"""Verifier of maximum inscribed cylinder brackets: ``cylinder.MI`` (docs/cylinders.md).

**The problem.**  For points ``P`` in space, the maximum inscribed cylinder (a bore's mating
size, ISO 14405-1 GN; ASME Y14.5.1M 5.4.3) is

    ``MI(P) = sup { min_i d(p_i, L) : L a line that meets conv(P) }``,

the largest radius of an infinite cylinder that contains no point in its interior and whose
axis meets the convex hull of the points.  Equivalently, for each axis direction ``u`` it is
the maximum inscribed circle of the points projected along ``u`` with its centre in the hull
of the projections (``proj_u conv(P) = conv(proj_u P)``), maximised over ``u``.  The hull
condition is what makes the problem bounded, as for the inscribed circle and sphere.

**Lower bound** (the claimed cylinder).  An axis through the exact point ``C`` (offsets from
data point ``origin``) along the exact direction ``A``.  The verifier shows (a) ``C`` lies in
the closed tetrahedron of four listed data points (four exact orientation determinants), so
the axis meets ``conv(P)``; (b) the least squared distance ``m`` of the points from the axis,
exactly (the same decision as the MZ/MC zones, :func:`reference.verifier.cylinder.
axis_extremes`), is at least ``radius^2``, and the contacts are exactly the nearest points.
Then ``MI(P) >= sqrt(m) >= radius >= lower`` (the claimed radius rounded down: the
bracket is about the claim, so a claim below the proved ``sqrt(m)`` by more than the slack
is ``undecided``, never ``certified``).

**Upper bound** (the witness cells).  The cells cover every axis direction as for the MZ/MC
brackets (three cube faces, dyadic squares, exact cover, :mod:`reference.verifier.
cylinder`); a cell names a rational unit direction ``u0``, within the angle ``d`` of every
direction of the cell (``sin d <= s``, ``1 - cos d <= c`` rational), and a subset ``S``.  Fix
a line ``L`` with direction ``u`` in the cell meeting ``conv(P)`` at ``x``.  ``R`` is the
rotation about an axis through ``o = C`` taking ``u`` to ``u0``; ``proj`` the projection
along ``u0`` in the Householder frame ``e1, e2`` of ``u0`` about ``o`` (rational).

1. *Distances.*  ``R`` is rigid, so ``d(p, L) = d(Rp, RL) = |proj(Rp) - c'|`` with ``c' =
   proj(RL)``; Rodrigues' formula bounds ``|proj(Rp) - proj(p)| <= e_p = |z_p| s + |w_p| c``
   (``z, w`` the axial and radial parts of ``p - o``).  For the projections ``Q_i`` of ``S``
   rounded to floats, ``|Q_i - proj(p_i)| <= rnd`` (exact), so with ``eps = max_S e_i``:
   ``min_P d(p, L) <= min_S d(p_i, L) <= N(c') + eps + rnd``, ``N(c) = min_S |Q_i - c|``.
2. *Where the centre can be.*  ``c' = proj(Rx)``, so ``|c' - proj(x)| <= e_x <= E = rho (s
   + c)`` with ``rho >= max_P |p - o|`` (``|z_x|, |w_x| <= |x - o|``, convex, largest at a
   point of ``P``).  ``proj(x)`` is in ``conv(proj P)``, so for every 2-D direction ``g_k``
   (``K`` of them, antipodal pairs exact negatives) ``g_k . c' <= h_k + |g_k| E`` with ``h_k
   >= max_P g_k . proj(p)``, a float bound of one pass over the data with a proved error
   bound (:func:`support_bounds`).  So ``c'`` lies in the polygon ``Q = {g_k . c <= b_k}``.
3. *The 2-D maximum.*  ``N`` restricted to the Voronoi cell ``V_i`` of ``Q_i`` is ``|c -
   Q_i|``, convex, so its maximum over the bounded polygon ``V_i cap Q`` is at a vertex,
   the intersection of two of its defining lines: two bisectors of ``Q_i`` (a circumcentre
   of three points of ``S``), a bisector and a line ``g_k . c = b_k``, or two such lines.
   Every such point that may lie in ``Q`` is a candidate; their enclosing intervals
   (outward rounding), or exact rationals where an interval is unbounded, give an upper
   bound of ``N`` at each.  The cell's bound is ``max N + eps + rnd`` (rounded up).

Every line with a direction in some cell is covered, so ``MI(P) <= max over the cells``.
Nothing in a cell but the direction and the subset comes from the certificate: a forged
direction or subset can only weaken (raise) the bound; the region is computed from all the
data.  MI is not monotone in the points (a subset has larger inscribed cylinders), which is
why the region comes from every point and the distances from the subset only.

*LP cells* (:func:`reference.verifier.cylinder_mi_lp.mi_lp_upper`).  Near the optimal axis the displacement ``eps`` is
first order in the cell's size; a cell with an eighth entry ``{center, h, weights, smax[, region, tilt]}``
instead keeps the offset ``delta`` and the tilt ``tau`` of the axis as variables: every
axis of the cell meets the plane ``o + span(e1, e2)`` at ``cbar + delta`` with the direction
``u0 + tau`` (``|tau| <= T``), and ``d(p_i, L) <= |P_i - delta - w_i tau|``.  For ``|delta|
<= h`` (inf-norm) a weighted mean of the AM-GM upper bounds (affine plus a quadratic
remainder) bounds the least distance (weak duality: any nonnegative weights); for the other
offsets the first-order region argument with ``E = rho T`` holds outside the box.  The
second-order remainder lets cells of ``~1e-7`` rad close where first-order cells need
``~1e-12``.  Optional region multipliers (``region``) add the slacks of the half-planes of
the region of traces to the weighted mean (only offsets inside it carry an axis), which
bounds the far cells of short bores, whose largest empty circle sits on the hull's
boundary; the optional ``tilt`` is where ``G(0)`` is bounded below.

**Verdict.**  ``certified`` iff ``upper - lower <= slack`` exactly (``circle.gap_closed``,
the circle verifiers' slack ``1e-12 min(lower, D) + 64 u D``); otherwise ``undecided`` with
both bounds; ``refuted`` only when a point lies inside the claimed cylinder, the contacts
are not the nearest points or the axis point is not in the listed tetrahedron.  Limits
(:data:`MAX_MI_CELL_SUBSET`, :data:`MAX_SUPPORT_WORK`, :data:`MAX_EXACT_FALLBACKS` and the
MZ/MC cell limits) answer ``undecided`` beyond them.
"""

from __future__ import annotations

from fractions import Fraction
import math

import numpy as np

from reference._errors import CertificateFormatError
from reference.exact.interval import Interval
from reference.exact.numbers import float_down, float_up, sqrt_bounds, TINY, U
from reference.exact.points import PointSet
from reference.verifier.certificate import (Certificate, register_verifier, Verdict,
                                            Verification)
from reference.verifier.circle import gap_closed, slack_of
from reference.verifier.circle_geometry import candidate_centres, mzc_candidate_ids
from reference.verifier.cylinder import _axis_extremes_of_claim, _contacts, MAX_CELLS, read_cell
from reference.verifier.cylinder_cells import (cell_coordinates, covers_faces, householder_frame,
                                               stereo_direction)
from reference.verifier.cylinder_mi_lp import mi_lp_upper, read_mi_lp
from reference.verifier.flat_claims import check_indices, claim_field, claim_number


#: most points in an MI cell's subset (``O(s^3 + K s^2)`` candidates)
MAX_MI_CELL_SUBSET = 24


#: most ``points x cells`` of the support passes (one float pass over the data a cell)
MAX_SUPPORT_WORK = 300_000_000


#: most candidates recomputed in rationals over all the cells (unbounded intervals)
MAX_EXACT_FALLBACKS = 5_000


#: the 16 float unit vectors ``g_k`` bounding the region of axis traces in a cell; the
#: antipodal pairs are exact negatives, ``g_{k+8} = -g_k``
G_DIRS = np.array([(math.cos(math.pi * k / 8), math.sin(math.pi * k / 8)) for k in range(8)])
G_DIRS = np.vstack([G_DIRS, -G_DIRS])


def tetra_contains(ps: PointSet, tet, C) -> bool:
    """Is the exact point ``C`` in the closed tetrahedron of data points ``tet`` (exact
    orientation determinants; a flat tetrahedron contains nothing)?

    Examples
    --------
    >>> ps = PointSet(np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]))
    >>> tetra_contains(ps, [0, 1, 2, 3], [Fraction(1, 4)] * 3)
    True
    >>> tetra_contains(ps, [0, 1, 2, 3], [Fraction(1, 2)] * 3)
    False
    """
    V = [ps.exact(int(i)) for i in tet]

    def det(a, b, c, d):
        r = [[b[k] - a[k] for k in range(3)], [c[k] - a[k] for k in range(3)],
             [d[k] - a[k] for k in range(3)]]
        return (r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1])
                - r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0])
                + r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0]))

    full = det(*V)
    if full == 0:
        return False
    for k in range(4):
        W = list(V)
        W[k] = C
        if det(*W) * full < 0:
            return False
    return True


def data_frame(ps: PointSet, C):
    """Floats ``D = fl(v - o~)`` of every point about the float ``o~`` nearest to ``C``,
    the bound ``err`` with ``|fl(n.D_i) - n.(p_i - C)| <= err_n`` for every float 3-vector
    ``n`` (:func:`support_bounds`) and ``rho >= max_i |p_i - C|`` (rational).

    Error model: ``|fl(v - o~) - (p - C)| <= u |fl(v - o~)| + rep + delta`` per coordinate
    (``rep`` the data's representation error, ``delta >= |o~ - C|``); the float dot
    product of three terms adds at most ``gamma_3 sum |n_j| |D_j|``.  With ``B >= max |D|``
    (rounded up) the error is at most ``|n|_1 (4 u B + rep + delta)``; ``err_n =
    1.01 |n|_1 (8 u B + rep + delta) + TINY`` (also for the rounding of ``n`` itself, taken
    ``<= u |n|``).
    """
    o = np.array([float(c) for c in C])
    delta = max(abs(Fraction(o[j]) - C[j]) for j in range(3))
    rep = ps.representation_error()
    with np.errstate(over="ignore", invalid="ignore"):
        D = ps.values - o
    B = float(np.max(np.abs(D))) * (1 + 4 * U) + TINY
    base = 8 * U * B + rep + float_up(delta) + TINY
    per = (np.abs(D) * (1 + 2 * U) + base) if math.isfinite(B) else np.full_like(D, np.inf)
    r2 = Interval(per[:, 0]).square() + Interval(per[:, 1]).square() + Interval(per[:, 2]).square()
    rho = float(np.max(r2.sqrt().hi))
    return D, base, Fraction(rho) if math.isfinite(rho) else None


def support_bounds(D, base: float, e1, e2):
    """``b_k >= max_i g_k . proj(p_i)`` for the directions :data:`G_DIRS` in the frame
    ``e1, e2`` (rational): ``n_k = g_k1 e1 + g_k2 e2`` is computed in floats from the
    nearest floats of ``e1, e2`` (each component of ``n~`` within ``4.3 u`` of the exact one:
    ``1.42 u`` from rounding ``e``, ``2.84 u`` from the two products and the sum, ``|g|_1 <=
    1.42``; so ``|(n~ - n).(p - C)| <= 12.9 u max |p - C|_j <= 1.7 base``), then one float
    pass ``max fl(n~ . D_i)`` plus ``1.01 (2 |n~|_1 + 2) base``, which covers ``|n~|_1 base``
    (:func:`data_frame`) and the rest since ``|n~|_1 >= 0.99``.

    The pass is one ``8 x n`` product for the first eight directions: ``g_{k+8} = -g_k``
    exactly, so ``n~_{k+8} = -n~_k`` (negation is exact, the same ``4.3 u`` bound) and
    ``-fl(n~_k . D_i)`` is a float evaluation of ``n~_{k+8} . D_i`` with the same error
    bound (the bound holds for any order of the three-term sum, and negating the computed
    value changes no error); so ``top_{k+8} = -min_i fl(n~_k . D_i)``.  Two reductions of
    one product instead of a 16-column product (9x less CPU at 1e5 points).

    Examples
    --------
    >>> D = np.array([[1.0, 0, 0], [0, 2.0, 0], [-3.0, 0, 0]])
    >>> b = support_bounds(D, 1e-15, [Fraction(1), 0, 0], [0, Fraction(1), 0])
    >>> bool(b[0] >= 1.0 and b[8] >= 3.0 and b[4] >= 2.0), bool(b[0] - 1.0 < 1e-13)
    (True, True)
    """
    E = np.array([[float(t) for t in e1], [float(t) for t in e2]])
    N8 = G_DIRS[:8] @ E
    N = np.vstack([N8, -N8])
    with np.errstate(over="ignore", invalid="ignore"):
        X = N8 @ D.T
        top = np.concatenate([X.max(axis=1), -X.min(axis=1)])
        err = 1.01 * (2 * np.abs(N).sum(axis=1) + 2) * base + TINY
        b = np.nextafter(top + err, np.inf)
    b[np.isnan(b)] = np.inf
    return b


def _line_pair_ids(K: int):
    """Index pairs ``(j, k)`` of lines that are not exactly parallel (antipodal
    directions of :data:`G_DIRS`, opposite sides of a square)."""
    n = len(G_DIRS)
    par = {(j, j + n // 2) for j in range(n // 2)} | {(n, n + 1), (n + 2, n + 3), (0, n),
                                                     (0, n + 1), (n // 2, n), (n // 2, n + 1)}
    return np.array([(j, k) for j in range(K) for k in range(j + 1, K) if (j, k) not in par],
                    dtype=np.intp).reshape(-1, 2)


def _in_region_maybe(CX: Interval, CY: Interval, b):
    """False where the box is proved outside some halfplane ``g_k . c <= b_k``: the least
    of ``g . c`` over the box is ``g_x`` times the box's lower or upper ``x`` (by its sign)
    plus the same in ``y``, each product and the sum rounded down."""
    gx, gy = G_DIRS[None, :, 0], G_DIRS[None, :, 1]
    with np.errstate(invalid="ignore", over="ignore"):
        px = np.where(gx >= 0, gx * CX.lo[:, None], gx * CX.hi[:, None])
        py = np.where(gy >= 0, gy * CY.lo[:, None], gy * CY.hi[:, None])
        lo = np.nextafter(np.nextafter(px, -np.inf) + np.nextafter(py, -np.inf), -np.inf)
    lo = np.where(np.isnan(lo), -np.inf, lo)
    return ~np.any(lo > np.asarray(b)[None, :], axis=1)


def _exact_in_region(c, b) -> bool:
    return all(Fraction(gx) * c[0] + Fraction(gy) * c[1] <= Fraction(bk)
               for (gx, gy), bk in zip(G_DIRS, b))


def region_nearest_max(Q, b, budget: list, box=None):
    """Upper bound of ``max_{c in Q} min_i |Q_i - c|`` over the polygon ``Q = {g_k . c <=
    b_k}`` (module docstring, step 3) for the float points ``Q`` (distinct rows), and the
    float location of the largest candidate; ``(inf, None)`` when not established.
    ``budget[0]`` counts the exact fallbacks left (shared by the cells).  With ``box = (cx,
    cy, H)`` the maximum is over ``Q`` minus the open square ``|c - (cx, cy)|_inf < H``:
    the square's four sides join the lines (each piece ``V_i cap Q cap {side's halfplane}``
    is a convex polygon on those lines) and candidates proved inside the square are dropped.

    Examples
    --------
    Four points of the unit circle, the region the square ``|x|, |y| <= 1``: the largest
    empty circle is centred at the origin (radius 1), every other candidate is nearer a
    point:

    >>> Q = np.array([[1.0, 0], [0, 1], [-1, 0], [0, -1]])
    >>> b = np.array([max(Q @ g) for g in G_DIRS]) * (1 + 1e-15)
    >>> val, at = region_nearest_max(Q, b, [100])
    >>> 1.0 <= val < 1.0 + 1e-12
    True
    """
    s = Q.shape[0]
    if s == 0 or not np.all(np.isfinite(b)):
        return math.inf, None
    lines, offs = G_DIRS, np.asarray(b, dtype=np.float64)
    if box is not None:
        lox, hix, loy, hiy = box
        lines = np.vstack([G_DIRS, [[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]]])
        offs = np.concatenate([offs, [hix, -lox, hiy, -loy]])
        if not (np.all(np.isfinite(offs)) and lox < hix and loy < hiy):
            return math.inf, None
    X, Y = Interval(Q[:, 0]), Interval(Q[:, 1])
    # (i) circumcentres of triples
    tri, _ = mzc_candidate_ids(s) if s >= 3 else (np.empty((0, 3), np.intp), None)
    CXs, CYs, kinds = [], [], []
    if len(tri):
        cx, cy = candidate_centres(X, Y, tri, np.empty((0, 4), np.intp))
        CXs.append(cx)
        CYs.append(cy)
        kinds += [("t", tuple(r)) for r in tri.tolist()]
    # (ii) bisector of (a, c) with line k: (Qc - Qa).x = (|Qc|^2 - |Qa|^2)/2, g_k.x = b_k
    pairs = np.array([(i, j) for i in range(s) for j in range(i + 1, s)],
                     dtype=np.intp).reshape(-1, 2)
    if len(pairs):
        a1 = X[pairs[:, 1]] - X[pairs[:, 0]]
        b1 = Y[pairs[:, 1]] - Y[pairs[:, 0]]
        c1 = (X[pairs[:, 1]].square() + Y[pairs[:, 1]].square()
              - X[pairs[:, 0]].square() - Y[pairs[:, 0]].square()) * 0.5
        a1, b1, c1 = _column(a1), _column(b1), _column(c1)
        a2, b2 = Interval(lines[None, :, 0]), Interval(lines[None, :, 1])
        c2 = Interval(offs[None, :])
        det = a1 * b2 - a2 * b1
        for part, lst in (((c1 * b2 - c2 * b1) / det, CXs), ((a1 * c2 - a2 * c1) / det, CYs)):
            lst.append(Interval(part.lo.T.ravel(), part.hi.T.ravel()))
        kinds += [("b", (int(i), int(j), k)) for k in range(len(lines))
                  for i, j in pairs.tolist()]
    # (iii) two lines of the polygon
    lp = _line_pair_ids(len(lines))
    gx, gy, bb = Interval(lines[:, 0]), Interval(lines[:, 1]), Interval(offs)
    a1, b1, c1 = gx[lp[:, 0]], gy[lp[:, 0]], bb[lp[:, 0]]
    a2, b2, c2 = gx[lp[:, 1]], gy[lp[:, 1]], bb[lp[:, 1]]
    det = a1 * b2 - a2 * b1
    CXs.append((c1 * b2 - c2 * b1) / det)
    CYs.append((a1 * c2 - a2 * c1) / det)
    kinds += [("l", (int(j), int(k))) for j, k in lp.tolist()]
    CX = Interval(np.concatenate([c.lo for c in CXs]), np.concatenate([c.hi for c in CXs]))
    CY = Interval(np.concatenate([c.lo for c in CYs]), np.concatenate([c.hi for c in CYs]))
    keep = _in_region_maybe(CX, CY, b)
    if box is not None:
        keep &= ~((CX.lo > lox) & (CX.hi < hix) & (CY.lo > loy) & (CY.hi < hiy))
    # wide boxes (ill-conditioned intersections: nearly coincident or parallel lines) are
    # decided exactly like unbounded ones
    wide = 1e-6 * float(np.max(np.abs(b)))
    with np.errstate(invalid="ignore", over="ignore"):
        bounded = (np.isfinite(CX.lo) & np.isfinite(CX.hi) & np.isfinite(CY.lo)
                   & np.isfinite(CY.hi) & (CX.hi - CX.lo <= wide) & (CY.hi - CY.lo <= wide))
    best, at = -math.inf, None
    idx = np.flatnonzero(keep & bounded)
    if idx.size:
        dx = Interval(CX.lo[idx, None], CX.hi[idx, None]) - Interval(X.lo[None, :], X.hi[None, :])
        dy = Interval(CY.lo[idx, None], CY.hi[idx, None]) - Interval(Y.lo[None, :], Y.hi[None, :])
        hi = (dx.square() + dy.square()).sqrt().hi.min(axis=1)
        k = int(np.argmax(hi))
        best = float(hi[k])
        at = (float(CX.mid[idx[k]]), float(CY.mid[idx[k]]))
    rest = np.flatnonzero(keep & ~bounded)
    if rest.size:
        if rest.size > budget[0]:
            return math.inf, at
        budget[0] -= rest.size
        pts = [(Fraction(x), Fraction(y)) for x, y in Q.tolist()]
        for t in rest.tolist():
            c = _exact_candidate(kinds[t], pts, lines, offs)
            if c is None or not _exact_in_region(c, b):
                continue
            if box is not None and (Fraction(lox) < c[0] < Fraction(hix)
                                    and Fraction(loy) < c[1] < Fraction(hiy)):
                continue
            d2 = min((px - c[0]) ** 2 + (py - c[1]) ** 2 for px, py in pts)
            val = float_up(sqrt_bounds(d2)[1])
            if val > best:
                best, at = val, (float(c[0]), float(c[1]))
    if not math.isfinite(best):  # no candidate at all cannot happen (Q has vertices)
        return math.inf, at
    return best, at


def spread_points(Q):
    """The rows of ``Q`` without the near repeats (within ``1e-9`` of the spread of a kept
    row): fewer points can only raise ``max min_i |Q_i - c|``, so the bound stays valid,
    and nearly coincident points would only make ill-conditioned bisectors.

    Examples
    --------
    >>> spread_points(np.array([[0.0, 0.0], [1e-17, 0.0], [1.0, 0.0]])).tolist()
    [[0.0, 0.0], [1.0, 0.0]]
    """
    Q = np.asarray(Q, dtype=np.float64).reshape(-1, 2)
    tol = 1e-9 * max(float(np.ptp(Q, axis=0).max()) if len(Q) else 0.0, 1e-300)
    keep = []
    for q in Q:
        if all(abs(q[0] - k[0]) > tol or abs(q[1] - k[1]) > tol for k in keep):
            keep.append(q)
    return np.array(keep).reshape(-1, 2)


def _column(iv: Interval) -> Interval:
    return Interval(iv.lo[:, None], iv.hi[:, None])


def _exact_candidate(kind, pts, lines, b):
    """The exact intersection of the two lines of one candidate, ``None`` if parallel."""
    tag, ids = kind
    if tag == "t":
        a, c, d = (pts[i] for i in ids)
        two = [_bisector(a, c), _bisector(a, d)]
    elif tag == "b":
        two = [_bisector(pts[ids[0]], pts[ids[1]]), _gline(ids[2], lines, b)]
    else:
        two = [_gline(ids[0], lines, b), _gline(ids[1], lines, b)]
    (a1, b1, c1), (a2, b2, c2) = two
    det = a1 * b2 - a2 * b1
    if det == 0:
        return None
    return (c1 * b2 - c2 * b1) / det, (a1 * c2 - a2 * c1) / det


def _bisector(p, q):
    return (q[0] - p[0], q[1] - p[1], (q[0] ** 2 + q[1] ** 2 - p[0] ** 2 - p[1] ** 2) / 2)


def _gline(k, lines, b):
    return Fraction(lines[k][0]), Fraction(lines[k][1]), Fraction(b[k])


def _region_and_points(D, base, e1, e2, E: float, xy):
    """The offsets ``b_k`` of the region (supports plus ``|g_k| E``, rounded up), the
    subset's projections ``xy`` (exact) as distinct floats and a bound ``rnd`` (rational,
    the largest ``|dx| + |dy|``) on the distance each moved in the rounding; ``None`` when a projection leaves the float range."""
    b = support_bounds(D, base, e1, e2)
    b = np.nextafter(b + np.nextafter(E * (1 + 4 * U), np.inf), np.inf)
    fl = [(float(x), float(y)) for x, y in xy]
    if not all(math.isfinite(p) and math.isfinite(q) for p, q in fl):
        return None
    rnd = max(abs(x - Fraction(p)) + abs(y - Fraction(q)) for (x, y), (p, q) in zip(xy, fl))
    return b, spread_points(np.array(fl, dtype=np.float64)), rnd


def mi_cell_upper(ps: PointSet, cell, C, frame, budget: list):
    """Rigorous float upper bound on ``min_P d(p, L)`` over every line ``L`` meeting
    ``conv(P)`` whose direction is in the cell (module docstring), and the float location
    (frame of the cell about ``C``) of the largest candidate: ``(bound, at)``; ``inf``
    when not established.  ``frame = (D, base, rho)`` from :func:`data_frame`.
    """
    D, base, rho = frame
    got = cell_coordinates(ps, cell, C)
    if got is None or rho is None:
        return math.inf, None
    pts, sin_hi, omc_hi = got
    xy = [(x, y) for x, y, _ in pts]
    # |w| <= |x| + |y|: the radial part's length without a square root
    eps = max(abs(z) * sin_hi + (abs(x) + abs(y)) * omc_hi for x, y, z in pts)
    e1, e2 = householder_frame(stereo_direction(cell[4], cell[5]))
    got = _region_and_points(D, base, e1, e2, float_up(rho * (sin_hi + omc_hi)), xy)
    if got is None:
        return math.inf, None
    b, Q, rnd = got
    val, at = region_nearest_max(Q, b, budget)
    if not math.isfinite(val):
        return math.inf, at
    return float_up(Fraction(val) + eps + rnd), at


def _read_mi_cells(wit, n):
    cells = claim_field(wit, "cells", "witness")
    if isinstance(cells, (str, bytes)) or not isinstance(cells, (list, tuple)) or not cells:
        raise CertificateFormatError("certificate cells must be a nonempty list")
    if len(cells) > MAX_CELLS:
        return None, f"{len(cells)} cells: more than the verifier's limit of {MAX_CELLS}"
    out = []
    for c in cells:
        if isinstance(c, (str, bytes)) or not hasattr(c, "__len__") or len(c) not in (7, 8):
            raise CertificateFormatError("an MI cell is [face, level, i, j, X, Y, subset] or "
                                         "[face, level, i, j, X, Y, subset, lp]")
        cell = read_cell(list(c[:7]), n)
        lp = read_mi_lp(c[7], len(cell[6])) if len(c) == 8 else None
        out.append(cell[:7] + (lp,))
    big = max(len(c[6]) for c in out)
    if big > MAX_MI_CELL_SUBSET or min(len(c[6]) for c in out) < 1:
        return None, (f"an MI cell subset has {big} points (1 to {MAX_MI_CELL_SUBSET} "
                      "allowed)")
    if len(out) * n > MAX_SUPPORT_WORK:
        return None, (f"{len(out)} cells over {n} points: more than {MAX_SUPPORT_WORK} "
                      "point passes")
    gap = covers_faces([c[:4] for c in out])
    if gap is not None:
        return None, f"the cells do not cover every axis direction: {gap} is missing"
    return out, None


@register_verifier("cylinder.MI")
def verify_cylinder_mi(cert: Certificate, ps: PointSet) -> Verification:
    """Verifier of ``cylinder.MI`` certificates (the maximum inscribed cylinder of a bore).

    Claim: ``origin`` (a point index), ``point`` (offsets from it), ``direction``,
    ``radius``.  Witness: ``contacts`` (exactly the nearest points), ``tetrahedron`` (four
    point indices whose closed tetrahedron holds the axis point) and ``cells`` (module
    docstring).  ``lower`` is the proved radius about the claimed axis, ``upper`` the
    largest cell bound.

    Examples
    --------
    >>> import numpy as np, reference
    >>> t = np.linspace(0, 2 * np.pi, 10, endpoint=False)
    >>> pts = [[np.cos(a), np.sin(a), h] for h in (0.0, 1.0, 2.0) for a in t]
    >>> res = reference.maximum_inscribed_cylinder(pts, max_cells=60)
    >>> v = reference.verify(res.certificate, pts)
    >>> v.verdict == res.verdict, round(v.lower_bound, 12), v.lower_bound <= v.upper_bound
    (True, 1.0, True)
    """
    cl, wit = cert.claim, cert.witness
    r = claim_number(claim_field(cl, "radius"), "radius")
    if r < 0:
        return Verification(Verdict.REFUTED, "the radius must be >= 0")
    got = _axis_extremes_of_claim(cl, ps, r)
    if isinstance(got, Verification):
        return got
    C, (_, _, m, near) = got
    if m < r * r:
        return Verification(Verdict.REFUTED, f"point {near[0]} lies inside the claimed "
                                             "cylinder")
    if _contacts(wit, "contacts", ps.n) != near:
        return Verification(Verdict.REFUTED, "the contacts are not exactly the nearest points")
    tet = check_indices(claim_field(wit, "tetrahedron", "witness"), ps.n, "tetrahedron",
                        keep_order=True, distinct=True)
    if len(tet) != 4:
        raise CertificateFormatError("certificate tetrahedron must list 4 point indices")
    if not tetra_contains(ps, tet, C):
        return Verification(Verdict.REFUTED, "the axis point is not in the listed tetrahedron "
                                             "of data points (the axis is not shown to meet "
                                             "the convex hull)")
    # the claim's radius is what is proved (``m >= r^2``) and what the verdict is about: a
    # claim below the proved ``sqrt(m)`` is an inscribed cylinder, not shown to be maximal
    # (the sphere's and the MZ/MC verifiers take their bound from the claim too)
    lower = float_down(r)
    D_ext = ps.extent()
    slack = slack_of(D_ext, lower)
    cells, why = _read_mi_cells(wit, ps.n)
    if cells is None:
        return Verification(Verdict.UNDECIDED, why, lower_bound=lower, slack=slack)
    frame = data_frame(ps, C)
    budget = [MAX_EXACT_FALLBACKS]
    upper, weakest = -math.inf, None
    for c in cells:
        if c[7] is None:
            ub, _ = mi_cell_upper(ps, c, C, frame, budget)
        else:
            ub, _ = mi_lp_upper(ps, c, c[7], C, frame, budget)
        if ub > upper:
            upper, weakest = ub, c[:4]
        if not math.isfinite(upper):
            break
    details = {"cells": len(cells), "weakest_cell": list(weakest or ()),
               "contacts": len(near)}
    if gap_closed(upper, lower, slack):
        return Verification(Verdict.CERTIFIED,
                            f"the bracket is closed: maximum inscribed radius {lower!r} (gap "
                            f"{upper - lower:.3g} <= slack {slack:.3g}, {len(cells)} cells)",
                            lower_bound=lower, upper_bound=upper, slack=slack, details=details)
    return Verification(Verdict.UNDECIDED,
                        f"proved bracket {lower!r} <= maximum inscribed radius <= {upper!r} "
                        f"(gap {upper - lower:.3g} > slack {slack:.3g}; weakest cell "
                        f"{tuple(weakest or ())})", lower_bound=lower,
                        upper_bound=upper if math.isfinite(upper) else None, slack=slack,
                        details=details)
