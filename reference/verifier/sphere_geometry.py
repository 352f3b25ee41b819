"""Exact kernels for spheres: radial extremes in 3-D, candidate centres, exact balls.

Used by :mod:`reference.verifier.sphere` and by the sphere solvers; nothing here calls an
optimiser.

Why finitely many candidate centres suffice (the minimum zone proof)
--------------------------------------------------------------------
For a finite set ``S`` let ``W_S(c) = max_S |p - c| - min_S |p - c|``.  For points ``a, b``
of ``S`` let ``C_ab`` be the closed set of centres where ``a`` is a farthest and ``b`` a
nearest point: ``|c - a|^2 >= |c - p|^2`` and ``|c - b|^2 <= |c - q|^2`` for all ``p, q``.
These inequalities are linear in ``c`` (the ``|c|^2`` cancel), so ``C_ab`` is a convex
polyhedron; the ``C_ab`` cover ``R^3``, and on ``C_ab``, ``W_S = f(c) = |c - a| - |c - b|
>= 0``.

*Lemma 1 (convex superlevel sets).*  For ``k > 0`` the set ``{f >= k}`` is convex.  If
``a = b`` it is empty.  If ``k >= |a - b|`` it is empty or the ray from ``b`` away from
``a`` (triangle inequality).  Otherwise, in coordinates with ``a = (-e, 0, 0)``, ``b = (e,
0, 0)``, it is the inside of the branch about ``b`` of the hyperboloid ``x^2 / al^2 - (y^2
+ z^2) / be^2 = 1`` (``al = k / 2``, ``be^2 = e^2 - al^2``): ``x >= |(al, al y / be, al z /
be)|``, the epigraph of a Euclidean norm of an affine map, which is convex.

*Lemma 2.*  On a closed convex set ``K`` on which ``f >= 0``, ``f(x) >= min(f(y), f(z))``
for every ``x`` on the segment ``[y, z]`` in ``K``: take ``k = min(f(y), f(z))``; if ``k
<= 0`` then ``f(x) >= 0 >= k``; otherwise ``y, z`` lie in the convex ``{f >= k}``.

*Theorem.*  ``inf W_S >= min(min_V W_S, w(S))`` where ``V`` is the set of vertices of the
cells ``C_ab`` and ``w(S)`` the minimum width of ``S`` (the thinnest slab holding it).
Proof: let ``x`` lie in ``C_ab = P + L`` (Minkowski-Weyl: ``L`` the lineality space, ``P =
conv(vertices) + cone(R)`` pointed, in ``L``'s orthogonal complement).  If ``L != 0`` the
whole line ``x + t l`` lies in ``C_ab``; otherwise ``x = v + r`` with ``v`` in the hull of
the vertices and ``r`` in the recession cone, and the ray ``v + t r`` lies in ``C_ab``.
Along a ray with unit direction ``u``, ``|p - c| = t - p.u + O(1/t)``, so ``W_S(v + t u)``
tends to ``max_S p.u - min_S p.u >= w(S)`` (one of the two ends of the line, if ``L !=
0``).  Lemma 2 on the segments ``[v, v + T r]`` (``T -> oo``) and on the hull of the
vertices (by induction on the number of vertices combined) gives ``f(x) >= min(min_V f,
w(S))``.

*Candidates.*  At a vertex three linearly independent bisector equations ``2 (q - p).c =
|q|^2 - |p|^2`` are tight, between ``a`` and other farthest points (the set ``O``) or
between ``b`` and other nearest points (``I``).  If ``O`` and ``I`` meet, all of ``S`` is
equidistant and the vertex is the circumcentre of four affinely independent points of
``S``.  Otherwise the direction spaces of ``aff O`` and ``aff I`` together span ``R^3``:
one is 3-dimensional (four of its points: a circumcentre), or one holds a triangle ``T``
and the other a pair ``{d, e}`` with ``d - e`` not parallel to ``T``'s plane, and the
vertex is where the circumaxis of ``T`` crosses the bisector plane of ``d, e``.  The
rows of :func:`mz_candidate_rows` (every 4-subset, every triangle with every disjoint
pair) therefore cover ``V``; each candidate's own ``W_S`` is ``>= inf W_S``, so
``L(S) = min(min over candidates of W_S, w(S))`` is a lower bound on ``inf W_S``, and by
monotonicity (``S`` a subset of ``P`` gives ``W_S <= W_P`` pointwise) on the minimum zone
of ``P``.  ``w(S)`` is bounded by :func:`reference.verifier.flat_geometry.lower_bound_check`
(facet-vertex and edge-edge normals, the plane minimum-zone proof).

Float filters
-------------
``u = 2**-53``.  Squared distances use :func:`reference.exact.numbers.sqdist_error_bound`
with the centre's own rounding added to the representation error; candidate centres and
their widths are enclosed in outward-rounded :class:`reference.exact.interval.Interval`
arithmetic; whatever the filters leave open is decided in :class:`fractions.Fraction`.
"""

from __future__ import annotations

from fractions import Fraction
from functools import lru_cache
from itertools import combinations
import math

import numpy as np

from reference.exact.interval import Interval
from reference.exact.passes import blocks, CHUNK, kernels
from reference.exact.numbers import (float_down, float_up, sqdist_error_bound, sqrt_bounds,
                                     TINY, U)
from reference.exact.points import PointSet
from reference.verifier.circle_radial import Extremes


def bbox3(ps: PointSet, idx=None):
    """``(lo, hi)``: the per-coordinate minima and maxima of the float values (of ``idx``);
    for all points the cached :meth:`PointSet.column_ranges`."""
    if idx is not None:
        v = ps.values[np.asarray(idx, dtype=np.intp)]
        return v.min(axis=0), v.max(axis=0)
    return ps.column_ranges()


def extent3(ps: PointSet) -> float:
    """The diagonal of the 3-D bounding box of the float values: the data's size ``D``."""
    if ps.values.shape[0] == 0:
        return 0.0
    lo, hi = bbox3(ps)
    span = hi - lo
    return float(math.sqrt(float(np.dot(span, span))) * (1 + 4 * U))


def centre_floats3(C):
    """Nearest floats of an exact centre and a bound on their largest rounding error."""
    cf = tuple(float(c) for c in C)
    delta = max(float_up(abs(Fraction(f) - c)) for f, c in zip(cf, C))
    return cf, delta


def exact_d2(p, C) -> Fraction:
    """``|p - C|^2`` exactly (``p`` and ``C`` triples of Fractions)."""
    return (p[0] - C[0]) ** 2 + (p[1] - C[1]) ** 2 + (p[2] - C[2]) ** 2


def sq_dist3(blk, c, d2, t) -> None:
    """``d2 = fl(fl(fl(dx^2) + fl(dy^2)) + fl(dz^2))``, ``dx = fl(x - c_0)`` ..., for the
    rows of ``blk``, in place (``t`` scratch); the order of evaluation is one of those
    :func:`reference.exact.numbers.sqdist_error_bound` covers."""
    np.subtract(blk[:, 0], c[0], out=d2)
    np.multiply(d2, d2, out=d2)
    for k in (1, 2):
        np.subtract(blk[:, k], c[k], out=t)
        np.multiply(t, t, out=t)
        np.add(d2, t, out=d2)


def radial_pass3(v, c, select=None):
    """One chunked pass (blocks of :data:`reference.exact.passes.CHUNK` rows, reused
    scratch) of the float squared distances ``d2`` of the rows of ``v`` from the float
    centre ``c``: ``(d2max, imax, d2min, imin, idx, d2sel)``.

    ``select(d2max_so_far, d2min_so_far) -> (lo2, hi2)`` is called after each block's
    extremes have joined the running ones; the block's points with ``d2 >= hi2`` or
    ``d2 <= lo2`` are returned in ``idx`` (ascending) with their ``d2``.  For thresholds
    that are non-decreasing functions of the running extremes, the union over the blocks
    holds every point selected by the final extremes' thresholds: the running maximum only
    grows toward the final one (``hi2`` with it) and the running minimum only falls
    (``lo2`` with it), so a caller filters the result with the final thresholds and gets
    exactly the two-pass answer.

    For large arrays the compiled kernels (:mod:`reference.exact._kernels`, the same float
    operations in the same order, so the same ``d2`` bit for bit) make that two-pass
    answer directly: the extremes, then the points selected by the final thresholds; the
    caller's filter leaves the same points either way."""
    n = v.shape[0]
    k = kernels(n)
    c = np.asarray(c, dtype=np.float64)
    if (k is not None and v.dtype == np.float64 and v.ndim == 2 and v.shape[1] == 3
            and np.all(np.isfinite(c))):
        cx, cy, cz = (float(t) for t in c)
        best_hi, i_hi, best_lo, i_lo, _, _ = k.radial_extremes3(v, cx, cy, cz, CHUNK, False)
        best_hi, best_lo, i_hi, i_lo = float(best_hi), float(best_lo), int(i_hi), int(i_lo)
        if select is None:
            return best_hi, i_hi, best_lo, i_lo, np.zeros(0, dtype=np.intp), np.zeros(0)
        lo2, hi2 = select(best_hi, best_lo)
        idx, d2s = k.radial_outside3(v, cx, cy, cz, float(lo2), float(hi2))
        return best_hi, i_hi, best_lo, i_lo, idx, d2s
    buf, tmp = np.empty(min(n, CHUNK)), np.empty(min(n, CHUNK))
    best_hi, i_hi, best_lo, i_lo = -np.inf, 0, np.inf, 0
    idx_parts, d2_parts = [], []
    for a, b in blocks(n):
        d2, t = buf[:b - a], tmp[:b - a]
        sq_dist3(v[a:b], c, d2, t)
        k = int(np.argmax(d2))
        if not d2[k] <= best_hi:
            best_hi, i_hi = float(d2[k]), a + k
        k = int(np.argmin(d2))
        if not d2[k] >= best_lo:
            best_lo, i_lo = float(d2[k]), a + k
        if select is not None:
            lo2, hi2 = select(best_hi, best_lo)
            k = np.flatnonzero((d2 >= hi2) | (d2 <= lo2))
            if k.size:
                idx_parts.append(k + a)
                d2_parts.append(d2[k].copy())
    idx = np.concatenate(idx_parts) if idx_parts else np.zeros(0, dtype=np.intp)
    d2s = np.concatenate(d2_parts) if d2_parts else np.zeros(0)
    return best_hi, i_hi, best_lo, i_lo, idx, d2s


def extremes3(ps: PointSet, C, band: float = 0.0, *, idx=None,
              max_exact: int = 200_000) -> Extremes | None:
    """Exact extreme distances of the points (or of ``idx``) from the exact centre ``C``,
    as the circles' :class:`reference.verifier.circle_radial.Extremes` (``outer`` /
    ``inner``: the points within ``band`` of the extreme spheres).

    Float pass: ``d2f = fl(|p - cf|^2)`` is within ``e`` of the exact ``|P - C|^2``
    (``sqdist_error_bound`` with the data's representation error plus the centre's
    rounding ``delta``, as ``|fl(x - cf) - (X - C_x)| <= rep + delta + u |x - cf|``; the
    maxima ``a_k`` of ``|fl(x_k - cf_k)|`` are bounded by ``max(fl(hi_k - cf_k), fl(cf_k -
    lo_k))`` from the bounding box, rounding being monotone and odd).  Every point that
    could be an extreme or lie within ``band`` of an extreme sphere passes the thresholds
    below (each rounding taken outward) and is evaluated exactly; the thresholds are
    non-decreasing in the float extremes, so one pass selects them
    (:func:`radial_pass3`).  ``None`` when more than ``max_exact`` points need rationals.

    Examples
    --------
    >>> ps = PointSet(np.array([[1.0, 0, 0], [0, 2.0, 0], [0, 0, 3.0]]))
    >>> e = extremes3(ps, (Fraction(0), Fraction(0), Fraction(0)))
    >>> e.max_d2, e.min_d2, e.outer, e.inner
    (Fraction(9, 1), Fraction(1, 1), (2,), (0,))
    """
    sel = None if idx is None else np.asarray(sorted(idx), dtype=np.intp)
    v = ps.values if sel is None else ps.values[sel]
    if v.shape[0] == 0:
        return None
    cf, delta = centre_floats3(C)
    lo, hi = bbox3(ps, sel)
    c = np.asarray(cf)
    with np.errstate(over="ignore", invalid="ignore"):
        a = np.maximum(np.maximum(hi - c, c - lo), 0.0) * (1 + 4 * U)
    if not np.all(np.isfinite(a)):
        return None
    e = sqdist_error_bound(a[0], a[1], ps.representation_error() + delta, a[2]) + TINY
    bnd = band * (1 + 4 * U)

    def thresholds(d2max, d2min):
        # a point within band of the outer sphere has d >= sqrt(max) - band >= s (every
        # rounding below taken downward), so its float d2 is >= s^2 - e; likewise inside;
        # both are non-decreasing in (d2max, d2min)
        s = math.sqrt(max(d2max - e, 0.0)) * (1 - 4 * U) - bnd
        t = (math.sqrt(d2min + e) + band) * (1 + 4 * U)
        return t * t * (1 + 4 * U) + e, max(s, 0.0) ** 2 * (1 - 4 * U) - e

    with np.errstate(over="ignore", invalid="ignore"):
        d2max, _, d2min, _, pos, d2s = radial_pass3(v, cf, thresholds)
    if not (math.isfinite(d2max) and math.isfinite(d2min)):
        return None
    thr_in, thr_out = thresholds(d2max, d2min)
    if not (math.isfinite(thr_out) and math.isfinite(thr_in)):
        return None
    pos = pos[(d2s >= thr_out) | (d2s <= thr_in)]
    if pos.size > max_exact:
        return None
    pts = pos if sel is None else sel[pos]
    Cq = tuple(Fraction(c) for c in C)
    d2 = [exact_d2(ps.exact(int(i)), Cq) for i in pts]
    k_max = max(range(len(d2)), key=d2.__getitem__)
    k_min = min(range(len(d2)), key=d2.__getitem__)
    M, m = d2[k_max], d2[k_min]
    M_lo, m_hi = sqrt_bounds(M)[0], sqrt_bounds(m)[1]
    fb = Fraction(band)
    outer, inner = [], []
    for i, q in zip(pts, d2):
        if q == M or sqrt_bounds(q)[1] + fb >= M_lo:
            outer.append(int(i))
        if q == m or sqrt_bounds(q)[0] - fb <= m_hi:
            inner.append(int(i))
    return Extremes(M, m, int(pts[k_max]), int(pts[k_min]), tuple(sorted(outer)),
                     tuple(sorted(inner)), len(d2))


# ------------------------------------------------------------------ candidate centres

@lru_cache(maxsize=16)
def mz_candidate_rows(s: int) -> np.ndarray:
    """Every candidate centre of an ``s``-point set as three point pairs ``(i, j)``: the
    bisector planes ``|c - p_i| = |c - p_j|`` whose crossing is the candidate.

    Four points ``a < b < c < d``: ``(a,b), (a,c), (a,d)`` (circumcentre).  Three points
    ``T`` and two more ``{d, e}``: ``(a,b), (a,c), (d,e)`` (circumaxis crossing a bisector).
    ``C(s,4) + C(s,3) C(s-3,2)`` rows, shape ``(m, 6)``.
    """
    rows = [(a, b, a, c, a, d) for a, b, c, d in combinations(range(s), 4)]
    for t in combinations(range(s), 3):
        rest = [i for i in range(s) if i not in t]
        a, b, c = t
        for d, e in combinations(rest, 2):
            rows.append((a, b, a, c, d, e))
    out = np.array(rows, dtype=np.intp).reshape(-1, 6)
    out.setflags(write=False)
    return out


def mz_candidate_count(s: int) -> int:
    """``C(s,4) + C(s,3) C(s-3,2)``, the number of rows of :func:`mz_candidate_rows`."""
    return math.comb(s, 4) + math.comb(s, 3) * math.comb(max(s - 3, 0), 2)


def subset_intervals3(ps: PointSet, sub, origin) -> list[Interval]:
    """Intervals enclosing the exact coordinates of the points ``sub`` minus the float
    ``origin`` (one interval array per coordinate)."""
    v = ps.values[np.asarray(sub, dtype=np.intp)]
    out = []
    for k in range(3):
        x = Interval.of_floats(v[:, k], not ps.exact_floats)
        out.append(x - Interval(np.full(len(sub), origin[k])))
    return out


def _cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def candidate_centres3(X, rows):
    """Interval enclosures (relative to the origin of ``X``) of the candidate centres of
    ``rows``: Cramer's rule on ``M c = b``, ``M_k = 2 (x_j - x_i)``, ``b_k = |x_j|^2 -
    |x_i|^2``.  A determinant interval holding 0 gives an unbounded centre."""
    M, B = [], []
    for k in range(3):
        i, j = rows[:, 2 * k], rows[:, 2 * k + 1]
        xi = [X[d][i] for d in range(3)]
        xj = [X[d][j] for d in range(3)]
        M.append([(xj[d] - xi[d]) * 2.0 for d in range(3)])
        B.append(_dot(xj, xj) - _dot(xi, xi))
    c12, c20, c01 = _cross(M[1], M[2]), _cross(M[2], M[0]), _cross(M[0], M[1])
    det = _dot(M[0], c12)
    return [(B[0] * c12[d] + B[1] * c20[d] + B[2] * c01[d]) / det for d in range(3)]


def _distance_intervals(V, X, a: int, b: int) -> Interval:
    """Intervals of ``|x_i - v|`` for the candidate boxes ``V[a:b]`` (rows) and the subset
    ``X`` (columns)."""
    d2 = None
    for k in range(3):
        vk = Interval(V[k].lo[a:b, None], V[k].hi[a:b, None])
        xk = Interval(X[k].lo[None, :], X[k].hi[None, :])
        t = (xk - vk).square()
        d2 = t if d2 is None else d2 + t
    return d2.sqrt()


def width_lower3(V, X, chunk: int = 4096) -> np.ndarray:
    """Rigorous lower bounds on ``W_S`` at each candidate box ``V`` (``X`` the subset):
    ``max_i lo(|x_i - v|) - min_i hi(|x_i - v|)``, rounded down; ``-inf`` if unbounded."""
    m = V[0].lo.shape[0]
    out = np.empty(m)
    for a in range(0, m, chunk):
        b = min(m, a + chunk)
        d = _distance_intervals(V, X, a, b)
        with np.errstate(invalid="ignore"):
            w = np.nextafter(d.lo.max(axis=1) - d.hi.min(axis=1), -np.inf)
        w[~np.isfinite(w)] = -np.inf
        out[a:b] = w
    return out


def centre_distance_upper(V, C, origin) -> np.ndarray:
    """Upper bounds on ``|v - C|`` over each candidate box ``V`` (relative to ``origin``)
    and the exact centre ``C``: ``C - origin`` is enclosed from its float (error ``delta``
    plus one rounding of the subtraction)."""
    cf, delta = centre_floats3(C)
    out = None
    for k in range(3):
        r = cf[k] - origin[k]
        err = delta + U * abs(r) * (1 + 2 * U) + TINY
        ck = Interval.around(np.array(r), err)
        t = (V[k] - ck).square()
        out = t if out is None else out + t
    hi = out.sqrt().hi
    hi[~np.isfinite(hi)] = np.inf
    return hi


def exact_candidate3(pts, row):
    """The exact centre of one candidate (``row``: three pairs of positions in ``pts``),
    or ``None`` when its three bisector planes do not meet in one point."""
    o = pts[row[0]]
    rel = [tuple(p[d] - o[d] for d in range(3)) for p in pts]
    M, B = [], []
    for k in range(3):
        xi, xj = rel[row[2 * k]], rel[row[2 * k + 1]]
        M.append([2 * (xj[d] - xi[d]) for d in range(3)])
        B.append(_dot(xj, xj) - _dot(xi, xi))
    c12, c20, c01 = _cross(M[1], M[2]), _cross(M[2], M[0]), _cross(M[0], M[1])
    det = _dot(M[0], c12)
    if det == 0:
        return None
    return tuple(o[d] + (B[0] * c12[d] + B[1] * c20[d] + B[2] * c01[d]) / det
                 for d in range(3))


def exact_width_lower3(pts, C) -> float:
    """A float ``<= max |p - C| - min |p - C|`` over the exact points ``pts``."""
    d2 = [exact_d2(p, C) for p in pts]
    M, m = max(d2), min(d2)
    if M == m:
        return 0.0
    return float_down(sqrt_bounds(M)[0] - sqrt_bounds(m)[1])


# ------------------------------------------------------------------ exact balls

def circumcentre_in_hull(pts):
    """The exact centre of the smallest sphere through the exact points ``pts`` (2 to 4),
    in their affine hull: ``c = p0 + sum_j l_j (p_j - p0)`` with ``(p_i - p0).(c - p0) =
    |p_i - p0|^2 / 2``; ``None`` when the points are affinely dependent."""
    p0 = pts[0]
    E = [tuple(p[d] - p0[d] for d in range(3)) for p in pts[1:]]
    k = len(E)
    G = [[_dot(E[i], E[j]) for j in range(k)] + [_dot(E[i], E[i]) / 2] for i in range(k)]
    for col in range(k):  # Gauss-Jordan elimination in rationals
        piv = next((r for r in range(col, k) if G[r][col] != 0), None)
        if piv is None:
            return None
        G[col], G[piv] = G[piv], G[col]
        for r in range(k):
            if r != col and G[r][col] != 0:
                f = G[r][col] / G[col][col]
                G[r] = [x - f * y for x, y in zip(G[r], G[col])]
    lam = [G[i][k] / G[i][i] for i in range(k)]
    return tuple(p0[d] + sum(lam[j] * E[j][d] for j in range(k)) for d in range(3))


def smallest_ball_sq(pts) -> Fraction:
    """The squared radius of the smallest ball holding the exact points ``pts`` (1 to 4
    distinct points), exactly: the smallest ball is the circumscribed ball, in its own
    affine hull, of some 1 to 4 of them (its support), so the minimum of those
    circumscribed balls that hold every point is the answer."""
    best = None
    for k in range(1, len(pts) + 1):
        for sub in combinations(pts, k):
            c = sub[0] if k == 1 else circumcentre_in_hull(list(sub))
            if c is None:
                continue
            r2 = exact_d2(sub[0], c)
            if (best is None or r2 < best) and all(exact_d2(p, c) <= r2 for p in pts):
                best = r2
    return best


# ------------------------------------------------------------------ maximum inscribed

def _sub3(p, q):
    return (p[0] - q[0], p[1] - q[1], p[2] - q[2])


def nearest_upper3(V, X, chunk: int = 4096) -> np.ndarray:
    """Upper bounds on ``min_i |x_i - v|`` over each candidate box ``V`` (``inf`` if
    unbounded)."""
    m = V[0].lo.shape[0]
    out = np.empty(m)
    for a in range(0, m, chunk):
        b = min(m, a + chunk)
        hi = _distance_intervals(V, X, a, b).hi.min(axis=1)
        hi[~np.isfinite(hi)] = np.inf
        out[a:b] = hi
    return out


def boundary_candidates(pts, tri_pts):
    """Exact candidate maxima of ``N_S`` on one hull triangle ``tri_pts`` (three exact
    points): its vertices, the crossings of its edges with every bisector plane of two
    points of ``S = pts`` (on the closed edge), and the crossings of its plane with every
    circumaxis of three points of ``S`` (in the closed triangle)."""
    A, B, Cc = tri_pts
    out = [A, B, Cc]
    for P0, P1 in ((A, B), (B, Cc), (Cc, A)):
        d = _sub3(P1, P0)
        for s, q in combinations(pts, 2):
            den = 2 * _dot(_sub3(q, s), d)
            if den == 0:
                continue
            t = (_dot(q, q) - _dot(s, s) - 2 * _dot(_sub3(q, s), P0)) / den
            if 0 <= t <= 1:
                out.append(tuple(P0[k] + t * d[k] for k in range(3)))
    nrm = _cross(_sub3(B, A), _sub3(Cc, A))
    for a, b, c in combinations(pts, 3):
        M = [[2 * (b[k] - a[k]) for k in range(3)], [2 * (c[k] - a[k]) for k in range(3)],
             list(nrm)]
        rhs = [_dot(b, b) - _dot(a, a), _dot(c, c) - _dot(a, a), _dot(nrm, A)]
        c12, c20, c01 = _cross(M[1], M[2]), _cross(M[2], M[0]), _cross(M[0], M[1])
        det = _dot(M[0], c12)
        if det == 0:
            continue
        X = tuple((rhs[0] * c12[k] + rhs[1] * c20[k] + rhs[2] * c01[k]) / det
                  for k in range(3))
        # in the closed triangle: the same side of each edge as the triangle's normal
        if all(_dot(_cross(_sub3(Q1, Q0), _sub3(X, Q0)), nrm) >= 0
               for Q0, Q1 in ((A, B), (B, Cc), (Cc, A))):
            out.append(X)
    return out
