"""Exact and rigorously bounded circle kernels of the verifier (the solvers use them too).

Nothing here calls an optimiser.  Two kinds of kernels (the radial classification of the
points against circles about a claimed centre and the exact extremes are in
:mod:`reference.verifier.circle_radial`):

* candidate enumeration on a small subset ``S``: every circumcentre of three points and every
  intersection of the perpendicular bisectors of two disjoint pairs, evaluated in outward
  rounded interval arithmetic, with an exact rational fallback where the intervals are too
  wide to decide;
* exact orientation tests for hull checks.
"""

from __future__ import annotations

from fractions import Fraction
from functools import lru_cache
from itertools import combinations

import numpy as np

from reference.exact.interval import Interval
from reference.exact.numbers import float_down, float_up, sqrt_bounds, U
from reference.exact.points import PointSet


# ------------------------------------------------------------------ subset and candidates

def subset_intervals(ps: PointSet, subset, origin):
    """Intervals enclosing the exact coordinates of ``subset`` minus the float ``origin``."""
    sub = np.asarray(subset, dtype=np.intp)
    inexact = not ps.exact_floats
    X = Interval.of_floats(ps.values[sub, 0], inexact) - float(origin[0])
    Y = Interval.of_floats(ps.values[sub, 1], inexact) - float(origin[1])
    return X, Y


@lru_cache(maxsize=128)
def mzc_candidate_ids(s: int):
    """Index arrays of every candidate configuration on ``s`` points.

    Returns ``(triples (t, 3), pairs2 (q, 4))``: each row of ``pairs2`` is two disjoint
    pairs ``(a, b | c, d)``; every 4-subset contributes its three pairings.
    """
    tri = np.array(list(combinations(range(s), 3)), dtype=np.intp).reshape(-1, 3)
    quad = np.array(list(combinations(range(s), 4)), dtype=np.intp).reshape(-1, 4)
    p2 = np.concatenate([quad[:, [0, 1, 2, 3]], quad[:, [0, 2, 1, 3]],
                         quad[:, [0, 3, 1, 2]]]) if len(quad) else np.empty((0, 4), np.intp)
    tri.setflags(write=False)  # cached: shared by every caller
    p2.setflags(write=False)
    return tri, p2


def _abs_lo(iv: Interval):
    """Lower bound of ``|x|`` over each interval (0 where it contains 0)."""
    return np.where((iv.lo <= 0) & (iv.hi >= 0), 0.0, np.minimum(np.abs(iv.lo), np.abs(iv.hi)))


def _abs_hi(iv: Interval):
    return np.maximum(np.abs(iv.lo), np.abs(iv.hi))


def _pair_rows(s: int, rows):
    """Row ``k`` of ``rows`` (an ``(m, 2)`` array of ``i < j`` indices of ``s`` points)
    as its position in the list of every pair ``(i, j)``, ``i < j``, in lexicographic
    order (the order of :func:`itertools.combinations`)."""
    i, j = rows[:, 0], rows[:, 1]
    return i * (2 * s - i - 1) // 2 + (j - i - 1)


def _pairs(X: Interval, Y: Interval):
    """Per pair ``(i, j)``, ``i < j``, of the points: ``X_j - X_i``, ``Y_j - Y_i``, the
    bisector's right-hand side ``(|s_j|^2 - |s_i|^2) / 2`` and ``|s_j - s_i|^2``, as
    intervals.  Each interval operation on a pair's row gives the same floats wherever the
    pair occurs, so the candidates gather these rows instead of recomputing them (a
    4-subset's three pairings share six pairs)."""
    s = X.lo.shape[0]
    ij = np.array(list(combinations(range(s), 2)), dtype=np.intp).reshape(-1, 2)
    i, j = ij[:, 0], ij[:, 1]
    dx, dy = X[j] - X[i], Y[j] - Y[i]
    sx, sy = X.square(), Y.square()
    rhs = (sx[j] + sy[j] - sx[i] - sy[i]) * 0.5
    return dx, dy, rhs, dx.square() + dy.square()


def _candidate_parts(X: Interval, Y: Interval, tri, p2):
    """The interval pieces of every candidate centre, shared by :func:`candidate_centres`
    and :func:`candidate_distance_lower`: for the triples ``(a, b, c)``: ``a``, the
    numerators ``(Cy |B|^2 - By |C|^2, Bx |C|^2 - Cx |B|^2)`` and ``D = 2 (Bx Cy - By Cx)``
    (``B = b - a``, ``C = c - a``); for the 2-2 configurations the Cramer numerators and
    determinant of the two bisectors.  Each interval is the one the formula gives
    operation by operation (pairwise pieces are computed once per pair: the same floats
    for pairs listed ``i < j``, as :func:`mzc_candidate_ids` lists them; a pair listed
    ``(j, i)`` takes the exact negation of ``(i, j)``'s intervals, which enclose the
    negated values)."""
    s = X.lo.shape[0]
    out = {}
    if s < 2:
        return out
    dx, dy, rhs, d2 = _pairs(X, Y)
    if len(tri):
        ab = _pair_rows(s, tri[:, [0, 1]])
        ac = _pair_rows(s, tri[:, [0, 2]])
        bx, by, b2 = dx[ab], dy[ab], d2[ab]
        cx, cy, c2 = dx[ac], dy[ac], d2[ac]
        out["tri"] = (X[tri[:, 0]], Y[tri[:, 0]], cy * b2 - by * c2, bx * c2 - cx * b2,
                      (bx * cy - by * cx) * 2.0)
    if len(p2):
        r1 = _pair_rows(s, np.sort(p2[:, [0, 1]], axis=1))
        r2 = _pair_rows(s, np.sort(p2[:, [2, 3]], axis=1))
        # a pair listed as (j, i) has both sides negated: -dx, -dy, -rhs (exact negations)
        f1 = np.where(p2[:, 0] < p2[:, 1], 1.0, -1.0)
        f2 = np.where(p2[:, 2] < p2[:, 3], 1.0, -1.0)
        a1, b1, c1 = _signed(dx[r1], f1), _signed(dy[r1], f1), _signed(rhs[r1], f1)
        a2, b2_, c2_ = _signed(dx[r2], f2), _signed(dy[r2], f2), _signed(rhs[r2], f2)
        out["p2"] = (c1 * b2_ - c2_ * b1, a1 * c2_ - a2 * c1, a1 * b2_ - a2 * b1)
    return out


def _signed(iv: Interval, f):
    """``iv`` where ``f`` is ``+1``, ``-iv`` (exact) where it is ``-1``."""
    if np.all(f > 0):
        return iv
    # one sign a row: over the trailing axes of a batch of subsets too
    pos = (f > 0).reshape(f.shape + (1,) * (iv.lo.ndim - 1))
    return Interval(np.where(pos, iv.lo, -iv.hi), np.where(pos, iv.hi, -iv.lo))


def candidate_distance_lower(X: Interval, Y: Interval, tri, p2):
    """Rigorous lower bounds on the distance of every candidate centre from the origin of
    the intervals ``X, Y``, also where the centre's interval is unbounded (a nearly
    collinear triple, nearly parallel bisectors): a centre ``a + N / d`` is at least
    ``max(|N_x|, |N_y|) / |d| - |a|`` away, with the numerator bounded away from 0 and the
    denominator's magnitude bounded above (the pieces of :func:`_candidate_parts`)."""
    got = _candidate_parts(X, Y, tri, p2)
    parts = []
    if "tri" in got:
        ax, ay, nx, ny, d = got["tri"]
        parts.append((nx, ny, d, _abs_hi(ax) + _abs_hi(ay)))
    if "p2" in got:
        nx, ny, det = got["p2"]
        parts.append((nx, ny, det, np.zeros(len(p2))))
    out = []
    for nx, ny, d, a_hi in parts:
        num = np.maximum(_abs_lo(nx), _abs_lo(ny))
        den = _abs_hi(d)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            r = np.nextafter(num / den, -np.inf)
            r = np.nextafter(r - a_hi, -np.inf)
        r[np.isnan(r)] = 0.0
        out.append(np.maximum(r, 0.0))
    return np.concatenate(out) if out else np.empty(0)


def far_width_lower(strip_lo: float, reach: float, dist_lo):
    """Lower bounds on ``W_S`` at centres at least ``dist_lo`` from an origin within
    ``reach`` of every point of ``S``: ``W_S(c) >= strip - reach^2 / (2 (R - reach))``.

    With ``q = s - o``, ``R = |c - o|`` and ``u`` the unit vector from ``o`` to ``c``:
    ``0 <= |c - s| - (R - u.q) <= |q|^2 / (2 (R - |q|))``, so the far and near distances
    differ by at least the range of ``u.q`` (never below the minimum strip width) minus
    that term.  ``-inf`` where ``dist_lo <= reach``.
    """
    dist_lo = np.asarray(dist_lo, dtype=np.float64)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        gap = np.nextafter(dist_lo - reach, -np.inf)
        eps = np.nextafter(np.nextafter(reach * reach, np.inf) / np.nextafter(2 * gap, -np.inf),
                           np.inf)
        w = np.nextafter(strip_lo - eps, -np.inf)
    w[~(gap > 0) | np.isnan(w)] = -np.inf
    return w


def candidate_centres(X: Interval, Y: Interval, tri, p2):
    """Interval centres of every circumcentre (``tri``) and 2-2 bisector intersection (``p2``).

    Circumcentre of a, b, c with ``B = b - a``, ``C = c - a``, ``D = 2 (Bx Cy - By Cx)``:
    ``a + ((Cy |B|^2 - By |C|^2) / D, (Bx |C|^2 - Cx |B|^2) / D)``.
    Bisector of (a, b): ``(b - a) . x = (|b|^2 - |a|^2) / 2``; two of them meet by Cramer's rule.
    Degenerate configurations (collinear triples, parallel bisectors) give infinite intervals.
    The pieces come from :func:`_candidate_parts` (each pair's bisector once).
    """
    got = _candidate_parts(X, Y, tri, p2)
    parts_x, parts_y = [], []
    if "tri" in got:
        ax, ay, nx, ny, d = got["tri"]
        parts_x.append(ax + nx / d)
        parts_y.append(ay + ny / d)
    if "p2" in got:
        nx, ny, det = got["p2"]
        parts_x.append(nx / det)
        parts_y.append(ny / det)
    if not parts_x:
        return Interval(np.empty(0)), Interval(np.empty(0))
    return (Interval(np.concatenate([p.lo for p in parts_x]), np.concatenate([p.hi for p in parts_x])),
            Interval(np.concatenate([p.lo for p in parts_y]), np.concatenate([p.hi for p in parts_y])))


def _dist2_intervals(CX: Interval, CY: Interval, X: Interval, Y: Interval):
    """Intervals of the squared distances ``|c - s_j|^2``, candidates by points."""
    dx = Interval(CX.lo[:, None], CX.hi[:, None]) - Interval(X.lo[None, :], X.hi[None, :])
    dy = Interval(CY.lo[:, None], CY.hi[:, None]) - Interval(Y.lo[None, :], Y.hi[None, :])
    return dx.square() + dy.square()


def _root_extremes(d2: Interval, largest: bool) -> Interval:
    """Bounds of ``max_j`` (``largest``) or ``min_j`` of the distances whose squares are
    the rows of ``d2``: the extreme of the squared bounds first, then one outward root each
    (``sqrt`` is increasing, so the largest distance lies in ``[sqrt(max lo), sqrt(max
    hi)]``, the least in ``[sqrt(min lo), sqrt(min hi)]``).  Every step of the outward root
    is monotone, so these are the same floats as the extremes of the per-point roots."""
    red = np.max if largest else np.min
    return Interval(red(d2.lo, axis=1), red(d2.hi, axis=1)).sqrt()


def _unbounded(CX: Interval, CY: Interval):
    """Candidates whose centre interval is not finite (degenerate configurations)."""
    return ~(np.isfinite(CX.lo) & np.isfinite(CX.hi) & np.isfinite(CY.lo) & np.isfinite(CY.hi))


def width_bounds(CX: Interval, CY: Interval, X: Interval, Y: Interval, chunk: int = 8192):
    """Bounds on ``W_S(c) = max_j |c - s_j| - min_j |c - s_j|`` at interval centres.

    Returns ``(lo, hi)`` arrays; ``lo`` is a rigorous lower bound (``-inf`` where the centre
    interval is unbounded), ``hi`` an upper bound.  Trailing axes are a batch of subsets
    (``CX`` of shape ``(k, m)``, ``X`` of ``(s, m)``: ``m`` subsets of ``s`` points each):
    every element is the same operations on its own subset's intervals.
    """
    m = CX.lo.shape[0]
    lo = np.empty(CX.lo.shape)
    hi = np.empty(CX.lo.shape)
    for a in range(0, m, chunk):
        sl = slice(a, a + chunk)
        d2 = _dist2_intervals(CX[sl], CY[sl], X, Y)
        far, near = _root_extremes(d2, True), _root_extremes(d2, False)
        far_lo, far_hi, near_lo, near_hi = far.lo, far.hi, near.lo, near.hi
        with np.errstate(invalid="ignore"):
            w_lo = np.nextafter(far_lo - near_hi, -np.inf)
            w_hi = np.nextafter(far_hi - near_lo, np.inf)
        bad = _unbounded(CX[sl], CY[sl])
        w_lo[bad | np.isnan(w_lo)] = -np.inf
        w_hi[bad | np.isnan(w_hi)] = np.inf
        lo[sl], hi[sl] = w_lo, w_hi
    return lo, hi


def nearest_bounds(CX: Interval, CY: Interval, X: Interval, Y: Interval, chunk: int = 8192):
    """Bounds on ``N_S(c) = min_j |c - s_j|`` at interval centres: ``(lo, hi)``."""
    m = CX.lo.shape[0]
    lo = np.empty(m)
    hi = np.empty(m)
    for a in range(0, m, chunk):
        sl = slice(a, a + chunk)
        near = _root_extremes(_dist2_intervals(CX[sl], CY[sl], X, Y), False)
        n_lo, n_hi = near.lo.copy(), near.hi.copy()
        bad = _unbounded(CX[sl], CY[sl])
        n_lo[bad] = 0.0
        n_hi[bad] = np.inf
        lo[sl], hi[sl] = n_lo, n_hi
    return lo, hi


def strip_width_bounds(X: Interval, Y: Interval):
    """Bounds on the minimum width of a strip containing the subset.

    The minimum-width strip has a side through two of the points (a hull edge), so the
    minimum over all pairs ``(i, j)`` of the range of ``(s_j - s_i) x (s_k - s_i) / |s_j - s_i|``
    over ``k`` is exact.  Returns ``(lo, hi, (i, j))`` with the best pair; coincident pairs
    are skipped (``lo`` is then ``-inf`` only if every pair is coincident).
    """
    s = X.lo.shape[0]
    if s < 3:
        return 0.0, 0.0, None
    w_lo, w_hi, pairs = strip_pair_bounds(X, Y)
    k = int(np.argmin(w_hi))
    return float(np.min(w_lo)), float(w_hi[k]), tuple(int(t) for t in pairs[k])


def strip_pair_bounds(X: Interval, Y: Interval):
    """Per pair ``(i, j)``, ``i < j``, of ``s >= 3`` points: bounds ``(w_lo, w_hi)`` on the
    width of the thinnest strip with a side parallel to ``s_j - s_i`` holding every point
    (``inf`` for a coincident pair), and the pairs (:func:`strip_width_bounds` takes the
    least).  Trailing axes of ``X, Y`` are a batch of subsets, as in :func:`width_bounds`:
    the arrays are then ``(pairs, m)``."""
    s = X.lo.shape[0]
    pairs = np.array(list(combinations(range(s), 2)), dtype=np.intp)
    ex, ey = X[pairs[:, 1]] - X[pairs[:, 0]], Y[pairs[:, 1]] - Y[pairs[:, 0]]
    px = Interval(X.lo[None, :], X.hi[None, :]) - Interval(X.lo[pairs[:, 0], None], X.hi[pairs[:, 0], None])
    py = Interval(Y.lo[None, :], Y.hi[None, :]) - Interval(Y.lo[pairs[:, 0], None], Y.hi[pairs[:, 0], None])
    exb = Interval(ex.lo[:, None], ex.hi[:, None])
    eyb = Interval(ey.lo[:, None], ey.hi[:, None])
    cr = exb * py - eyb * px
    rng_lo = np.nextafter(cr.lo.max(axis=1) - cr.hi.min(axis=1), -np.inf)
    rng_hi = np.nextafter(cr.hi.max(axis=1) - cr.lo.min(axis=1), np.inf)
    ln = (ex.square() + ey.square()).sqrt()
    with np.errstate(divide="ignore", invalid="ignore"):
        w_lo = np.where(ln.hi > 0, np.nextafter(np.maximum(rng_lo, 0) / ln.hi, -np.inf), np.inf)
        w_hi = np.where(ln.lo > 0, np.nextafter(rng_hi / ln.lo, np.inf), np.inf)
    coincident = ln.hi <= 0
    w_lo[coincident] = np.inf
    w_hi[coincident] = np.inf
    return w_lo, w_hi, pairs


def mzc_interval_lower_many(X: Interval, Y: Interval, chunk: int = 1 << 17):
    """For ``m`` subsets of ``s >= 4`` points each (intervals ``X, Y`` of shape ``(s, m)``,
    each subset relative to an origin of its own): ``(cand, strip)``, arrays of ``m``
    rigorous lower bounds, ``cand`` on ``W_S`` at every candidate centre of the subset
    (every circumcentre and 2-2 bisector crossing, the least interval bound over them, and
    at least 0: a width is never negative) and ``strip`` on its thinnest strip.

    The interval stage of :func:`reference.verifier.circle.mzc_lower_bound` on many subsets
    at once: the same formulas (:func:`candidate_centres`, :func:`width_bounds`,
    :func:`strip_pair_bounds`) applied elementwise, each element computed from its own
    subset's intervals only, so each subset's bounds are what that function's interval stage
    gives it (up to the outward rounding, which widens small arrays by one
    ``numpy.nextafter`` step and large ones by ``max(|y| 2^-52, 2^-1074)``: both enclose,
    :mod:`reference.exact.interval`).  Where every candidate's bound is at least that
    function's target, its lower bound is ``min(cand, strip)`` and nothing is recomputed
    exactly; ``chunk``: about the most elements of one temporary array.

    Examples
    --------
    Two subsets of eight points alternately at radii 1 and 1.01 (MZC width 0.01) and 1 and
    1.02 (width 0.02) about the origin, at uneven angles, relative to the first point of the
    first:

    >>> k = np.arange(8)
    >>> t = k * np.pi / 4 + 0.1 * np.sin(3 * k)
    >>> pts = [np.column_stack([(1 + w * (k % 2)) * np.cos(t), (1 + w * (k % 2)) * np.sin(t)])
    ...        for w in (0.01, 0.02)]
    >>> X = Interval(np.column_stack([p[:, 0] for p in pts])) - Interval(pts[0][0, 0])
    >>> Y = Interval(np.column_stack([p[:, 1] for p in pts])) - Interval(pts[0][0, 1])
    >>> cand, strip = mzc_interval_lower_many(X, Y)
    >>> [bool(w - 1e-9 < c <= w) for c, w in zip(cand, (0.01, 0.02))], bool(min(strip) > 1)
    ([True, True], True)
    """
    s, m = X.lo.shape
    tri, p2 = mzc_candidate_ids(s)
    CX, CY = candidate_centres(X, Y, tri, p2)
    lo, _ = width_bounds(CX, CY, X, Y, chunk=max(1, chunk // (s * m)))
    w_lo, _, _ = strip_pair_bounds(X, Y)
    return np.maximum(lo.min(axis=0), 0.0), w_lo.min(axis=0)


def exact_candidate_centre(pts, ids):
    """Exact rational centre of one configuration: 3 ids (circumcentre) or 4 ids (2-2).

    ``pts`` is a sequence of exact (Fraction, Fraction) points.  Returns ``None`` when the
    configuration has no finite centre (collinear triple, parallel bisectors).
    """
    if len(ids) == 3:
        (ax, ay), (bx, by), (cx, cy) = (pts[i] for i in ids)
        bx, by, cx, cy = bx - ax, by - ay, cx - ax, cy - ay
        d = 2 * (bx * cy - by * cx)
        if d == 0:
            return None
        b2, c2 = bx * bx + by * by, cx * cx + cy * cy
        return ax + (cy * b2 - by * c2) / d, ay + (bx * c2 - cx * b2) / d
    (p0, p1, p2, p3) = (pts[i] for i in ids)
    a1, b1 = p1[0] - p0[0], p1[1] - p0[1]
    c1 = (p1[0] ** 2 + p1[1] ** 2 - p0[0] ** 2 - p0[1] ** 2) / 2
    a2, b2 = p3[0] - p2[0], p3[1] - p2[1]
    c2 = (p3[0] ** 2 + p3[1] ** 2 - p2[0] ** 2 - p2[1] ** 2) / 2
    det = a1 * b2 - a2 * b1
    if det == 0:
        return None
    return (c1 * b2 - c2 * b1) / det, (a1 * c2 - a2 * c1) / det


def exact_width_lower(pts, centre) -> float:
    """Float rounded down from below ``max_j |c - s_j| - min_j |c - s_j|`` (exact input)."""
    cx, cy = centre
    d2 = [(px - cx) ** 2 + (py - cy) ** 2 for px, py in pts]
    far = sqrt_bounds(max(d2))[0]
    near = sqrt_bounds(min(d2))[1]
    return float_down(far - near)


def exact_nearest_upper(pts, centre) -> float:
    """Float rounded up from ``min_j |c - s_j|`` (exact input)."""
    cx, cy = centre
    d2 = min((px - cx) ** 2 + (py - cy) ** 2 for px, py in pts)
    return float_up(sqrt_bounds(d2)[1])


# ------------------------------------------------------------------------- orientation

def orient_signs(ps: PointSet, a_idx, b_idx, p_xy=None, p_idx=None):
    """Exact signs of ``(b - a) x (p - a)`` for index arrays ``a_idx``, ``b_idx`` and points
    given either as indices ``p_idx`` into ``ps`` or as exact float coordinates ``p_xy``
    (shape (m, 2)).  +1 left turn (counter-clockwise), -1 right turn, 0 collinear."""
    v = ps.values
    a = v[np.asarray(a_idx)]
    b = v[np.asarray(b_idx)]
    p = v[np.asarray(p_idx)] if p_idx is not None else np.asarray(p_xy, dtype=np.float64)
    bx, by = b[:, 0] - a[:, 0], b[:, 1] - a[:, 1]
    qx, qy = p[:, 0] - a[:, 0], p[:, 1] - a[:, 1]
    t1, t2 = bx * qy, by * qx
    det = t1 - t2
    e = ps.representation_error()
    # |fl(x - y) - (X - Y)| <= 2e + u|x - y|; products and the difference add 3u relative.
    ea = 2 * e + U * np.maximum(np.abs(bx), np.abs(by))
    eq = 2 * e + U * np.maximum(np.abs(qx), np.abs(qy))
    bound = 1.01 * (ea * (np.abs(qx) + np.abs(qy)) + eq * (np.abs(bx) + np.abs(by))
                    + 2 * ea * eq + 4 * U * (np.abs(t1) + np.abs(t2)))
    s = np.zeros(det.shape[0], dtype=np.int8)
    s[det > bound] = 1
    s[det < -bound] = -1
    und = np.flatnonzero(np.abs(det) <= bound)
    for j in und:
        ia, ib = int(np.asarray(a_idx)[j]), int(np.asarray(b_idx)[j])
        ax, ay = ps.exact(ia)
        bx_, by_ = ps.exact(ib)
        if p_idx is not None:
            px, py = ps.exact(int(np.asarray(p_idx)[j]))
        else:
            px, py = Fraction(float(p[j, 0])), Fraction(float(p[j, 1]))
        q = (bx_ - ax) * (py - ay) - (by_ - ay) * (px - ax)
        s[j] = (q > 0) - (q < 0)
    return s
