"""The maximum inscribed circle (MICI, ISO 12181-1:2011 3.3.4) with a certificate.

The centre is constrained to the convex hull of the points.  Exchange on a subset: the
best Voronoi vertex of the subset inside the hull, the nearest point joining until the two
agree, then the end points of hull edges the discs do not cover; checked by
:func:`reference.verify` before it is returned.
"""

from __future__ import annotations

from fractions import Fraction
import math

import numpy as np

from reference._errors import InvalidInputError
from reference.exact.numbers import exact_text, U
from reference.exact.passes import radial_extremes
from reference.exact.points import PointSet
from reference.solvers.circle.common import circle_points, CircleResult, subset_choices
from reference.solvers.circle.lsc import least_squares_circle
from reference.solvers.passes import _kernels
from reference.verifier.certificate import Certificate, verify
from reference.verifier.circle import slack_of
from reference.verifier.circle_geometry import (candidate_centres, exact_candidate_centre,
                                                mzc_candidate_ids, nearest_bounds, orient_signs)
from reference.verifier.circle_radial import exact_extremes
from reference.verifier.circle_mic import (disc_intervals, exact_in_hull, fan_of, fan_rest,
                                           hull_outside)


# ---------------------------------------------------------------------------------- MIC

def _convex_hull_exact(ps: PointSet, inside=None) -> list[int]:
    """Counter-clockwise strictly convex hull (indices): candidates from a float prefilter
    (qhull, or for large data one compiled pass of many-direction Akl-Toussaint about the
    point ``inside`` of the hull).  qhull's polygon is the answer when it is proved
    (:func:`_proved_polygon`); else Andrew's monotone chain on the candidates (compiled
    with the float orientation filter, or exact), then the exact check that every point is
    in it; points outside join the candidates."""
    k = _kernels(ps.n)
    cand = None
    if k is not None and inside is not None:
        hull = _hull_from_sample(ps, inside, k)
        if hull is not None:
            return hull
    if cand is None:
        from scipy.spatial import ConvexHull
        try:
            cand = ConvexHull(ps.values).vertices
        except Exception:  # qhull refuses degenerate input; fall back to all points
            cand = np.arange(ps.n)
        else:
            hull = _proved_polygon(ps, cand)
            if hull is not None:
                return hull
    cand = set(int(i) for i in cand)
    while True:
        hull = _monotone_chain(ps, sorted(cand))
        outside = hull_outside(ps, hull)
        if not outside.size:
            return hull
        cand = set(hull) | set(int(i) for i in outside)


def _proved_polygon(ps: PointSet, order):
    """qhull's 2-D vertices (counter-clockwise) as the exact hull, when proved: every turn
    exactly left (so the polygon is strictly convex, its vertices distinct) and no point
    outside it exactly (:func:`hull_outside`).  A strictly convex polygon whose vertices
    are data points and which holds every point is the convex hull with exactly its
    vertices.  Listed from the least vertex in (x, y) order, as the chain lists them.
    ``None`` when either test fails (floats misled qhull): the exact chain decides then."""
    h = np.asarray(order, dtype=np.intp)
    if len(h) < 3 or not np.all(orient_signs(ps, h, np.roll(h, -1), p_idx=np.roll(h, -2)) > 0):
        return None
    if hull_outside(ps, h).size:
        return None
    v = ps.values[h]
    start = int(np.lexsort((v[:, 1], v[:, 0]))[0])  # where the monotone chain starts
    return [int(i) for i in np.roll(h, -start)]


def _hull_from_sample(ps: PointSet, inside, k):
    """The hull of every point from the hull ``H_s`` of a strided sample: the points not
    proved strictly inside ``H_s`` (one compiled pass over the fan of the verifier,
    :func:`reference.verifier.circle_mic.hull_outside`) contain every vertex of the hull
    (a point strictly inside ``H_s``, whose vertices are data points, is interior), so the
    exact chain on them is the hull.  ``None`` when the sample's hull has no fan."""
    step = max(1, ps.n // 65536)
    sample = np.arange(0, ps.n, step)
    vs = np.ascontiguousarray(ps.values[sample])
    cs = sample[k.fan_candidates(vs, float(inside[0]), float(inside[1]),
                                 max(64, min(1 << 14, len(sample) // 16)))]
    hs = _fast_chain(ps, cs, k) or _monotone_chain(ps, cs)
    fan = fan_of(ps, np.asarray(hs, dtype=np.intp)) if len(hs) >= 3 else None
    if fan is None:
        return None
    rest, _ = fan_rest(ps, fan)
    cand = np.union1d(rest, hs)
    return _fast_chain(ps, cand, k) or _monotone_chain(ps, cand)


def _fast_chain(ps: PointSet, cand, k):
    """The compiled monotone chain on the candidates (float-sorted, float duplicates
    dropped), or ``None`` when a turn was undecided in floats or the result is not proved
    strictly convex (then the exact chain decides)."""
    v = ps.values[cand]
    order = np.lexsort((v[:, 1], v[:, 0]))
    v = v[order]
    keep = np.ones(len(v), dtype=bool)
    keep[1:] = np.any(v[1:] != v[:-1], axis=1)
    srt = np.asarray(cand)[order]
    if not ps.exact_floats:
        for j in np.flatnonzero(~keep):  # distinct decimals may share a float
            if ps.exact(int(srt[j])) != ps.exact(int(srt[j - 1])):
                return None
    idx = srt[keep]
    v = v[keep]
    if len(idx) < 3:
        return None
    pos, unsure = k.monotone_chain(np.ascontiguousarray(v[:, 0]), np.ascontiguousarray(v[:, 1]),
                                   ps.representation_error(), U)
    if unsure or len(pos) < 3:
        return None
    h = idx[pos]
    if not np.all(orient_signs(ps, h, np.roll(h, -1), p_idx=np.roll(h, -2)) > 0):
        return None
    return [int(i) for i in h]


def _monotone_chain(ps: PointSet, idx):
    """Andrew's monotone chain with exact decisions: the points sorted by their exact
    coordinates (the float order when no two distinct points share a float), exact
    duplicates dropped, every turn by the float orientation filter of the verifier and,
    where it cannot decide, in rationals."""
    idx = np.unique(np.asarray(list(idx), dtype=np.intp))
    v = ps.values[idx]
    order = np.lexsort((v[:, 1], v[:, 0]))
    idx, v = idx[order], v[order]
    same = np.flatnonzero(np.all(v[1:] == v[:-1], axis=1)) + 1
    if not ps.exact_floats and any(ps.exact(int(idx[j])) != ps.exact(int(idx[j - 1]))
                                   for j in same):
        # distinct decimals sharing a float: sort by the exact values
        ex = sorted(set(int(i) for i in idx), key=lambda i: ps.exact(i))
        uniq = []
        for i in ex:
            if not uniq or ps.exact(uniq[-1]) != ps.exact(i):
                uniq.append(i)
        idx = np.asarray(uniq, dtype=np.intp)
    else:
        keep = np.ones(len(idx), dtype=bool)
        keep[same] = False
        idx = idx[keep]
    xs, ys = ps.values[idx, 0].tolist(), ps.values[idx, 1].tolist()
    e = ps.representation_error()

    def turn(a, b, c):  # positions in idx
        ex, ey = xs[b] - xs[a], ys[b] - ys[a]
        qx, qy = xs[c] - xs[a], ys[c] - ys[a]
        t1, t2 = ex * qy, ey * qx
        ea = 2 * e + U * max(abs(ex), abs(ey))
        eq = 2 * e + U * max(abs(qx), abs(qy))
        bound = 1.01 * (ea * (abs(qx) + abs(qy)) + eq * (abs(ex) + abs(ey)) + 2 * ea * eq
                        + 4 * U * (abs(t1) + abs(t2)))
        if t1 - t2 > bound:
            return 1
        if t1 - t2 < -bound:
            return -1
        A, B, C = (ps.exact(int(idx[k])) for k in (a, b, c))
        q = (B[0] - A[0]) * (C[1] - A[1]) - (B[1] - A[1]) * (C[0] - A[0])
        return (q > 0) - (q < 0)

    lower, upper = [], []
    for i in range(len(idx)):
        while len(lower) >= 2 and turn(lower[-2], lower[-1], i) <= 0:
            lower.pop()
        lower.append(i)
    for i in reversed(range(len(idx))):
        while len(upper) >= 2 and turn(upper[-2], upper[-1], i) <= 0:
            upper.pop()
        upper.append(i)
    return [int(idx[k]) for k in lower[:-1] + upper[:-1]]


def maximum_inscribed_circle(points, *, max_exchanges: int = 200) -> CircleResult:
    """Maximum inscribed reference circle (MICI, ISO 12181-1 3.3.4).

    The largest circle with no point inside: maximises ``min_i |p_i - c|`` over centres
    ``c`` **constrained to the convex hull of the points** (without a constraint the
    problem is unbounded).  The inscribed circle means something only for points that
    surround it: if the least-squares centre is not strictly inside the hull (the points
    cover less than half a turn around it), this function refuses.

    Method: exchange on a subset ``S``.  The Voronoi vertices of ``S`` inside the hull are
    the only interior local maxima of ``N_S(c) = min_{s in S} |c - s|`` and ``N_P <= N_S``.
    The best candidate is evaluated on all points and the nearest point joins ``S`` until the
    two agree; then hull edges not covered by the discs ``B(s, r)`` add their end points.
    Certificate: centre, radius, ``S``, the hull and the contacts; the verifier proves (a)
    the hull is the hull, (b) the centre is in it and no point is inside the circle, (c)
    every Voronoi vertex of ``S`` inside the hull has ``N_S <= r`` and (d) every hull edge
    lies in the union of the discs ``B(s, r)``, ``s`` in ``S``: then the whole hull lies in
    that union, so no centre in the hull has a larger empty circle (docs/circles.md).
    Maxima on the hull boundary (points across a gap) are found among the crossings of the
    subset's bisectors with the hull edges.

    Parameters
    ----------
    points : array_like, shape (n, 2), or PointSet
    max_exchanges : int
        Exchange rounds at most (each adds violating points to the subset).

    Returns
    -------
    CircleResult
        ``radius = r_inner``; ``ront = r_outer - radius``.

    Raises
    ------
    InvalidInputError
        When the points do not surround their least-squares centre.

    Examples
    --------
    >>> import reference
    >>> m = reference.maximum_inscribed_circle([[1, 0], [0, 1], [-1, 0], [0, -1]])
    >>> [round(c, 12) + 0.0 for c in m.center], round(m.radius, 12), m.verdict.value
    ([0.0, 0.0], 1.0, 'certified')
    """
    pr = circle_points(points)
    ps = pr.ps
    hull = _convex_hull_exact(ps, inside=pr.centroid)
    lsc = least_squares_circle(ps)
    if hull_outside(ps, hull, pts_xy=[lsc.center]).size or _on_hull_boundary(ps, hull, lsc.center):
        raise InvalidInputError(
            "points: the least-squares centre is not inside the convex hull of the points "
            "(they cover less than half a turn); a maximum inscribed circle is not meaningful")
    sub = _start_subset(pr, lsc.center)
    hq = pr.local(hull)
    nit = 0
    best = None
    for nit in range(1, max_exchanges + 1):
        ss = sorted(sub)
        S = pr.local(ss)
        best = _mic_best_vertex(S, hq)
        if best is None:
            raise InvalidInputError("points: no Voronoi vertex of the subset lies inside the "
                                    "hull; a maximum inscribed circle is not meaningful")
        cen, r_s, how = best
        _, _, d2_near, i_near = radial_extremes(pr.v, *pr.to_global(cen))
        new = set()
        if math.sqrt(d2_near) < r_s * pr.scale * (1 - 1e-13) and i_near not in sub:
            new.add(i_near)
        if not new:
            # coverage of the hull edges by single discs of radius r_s
            new = _uncovered_edge_ends(S, hq, hull, r_s) - sub
            if not new:
                break
        sub |= new
    C = _exact_mic_centre(ps, sorted(sub), hull, how)
    if C is None or not exact_in_hull(ps, hull, C):
        # a maximum on a hull edge may round to just outside: step towards the interior
        center = pr.to_global(cen)
        lam = 2.0 ** -52
        while hull_outside(ps, hull, pts_xy=[center]).size and lam < 1e-3:
            center = (center[0] + lam * (lsc.center[0] - center[0]),
                      center[1] + lam * (lsc.center[1] - center[1]))
            lam *= 4
        C = (Fraction(center[0]), Fraction(center[1]))
    ext0 = exact_extremes(ps, C)
    if ext0 is None:
        raise InvalidInputError("points: the inscribed circle could not be evaluated")
    r_in, r_out = ext0.radii()
    inner = exact_extremes(ps, C, slack_of(ps.extent(), r_in)).inner
    center = (float(C[0]), float(C[1]))
    for subset in subset_choices(sub, inner):
        cert = Certificate("circle.MIC", ps.n, ps.sha256(),
                           {"center": [exact_text(C[0]), exact_text(C[1])], "radius": r_in},
                           {"subset": subset, "contacts": list(inner), "hull": list(hull)})
        ver = verify(cert, ps)
        if ver.certified:
            break
    return CircleResult("MIC", center, r_in, r_in, r_out, r_out - r_in, (), inner, cert, ver,
                        nit, f"{nit} exchanges, subset of {len(subset)} points, hull of "
                             f"{len(hull)} vertices", center_exact=tuple(C))


def _start_subset(pr, centre, sectors: int = 12):
    """The nearest point to ``centre`` in each of ``sectors`` angular sectors about it."""
    k = _kernels(pr.ps.n)
    if k is not None:
        got = k.sector_nearest(pr.v, float(centre[0]), float(centre[1]), sectors)
        return set(int(i) for i in got if i >= 0)
    x, y = pr.x - centre[0], pr.y - centre[1]
    ang = np.arctan2(y, x)
    d2 = x * x + y * y
    sector = np.floor((ang + np.pi) / (2 * np.pi) * sectors).astype(int) % sectors
    sub = set()
    for j in range(sectors):
        m = np.flatnonzero(sector == j)
        if m.size:
            sub.add(int(m[np.argmin(d2[m])]))
    return sub


def _exact_mic_centre(ps: PointSet, sub, hull, how):
    """The exact centre of the final MIC configuration (a circumcentre of three subset
    points, or the crossing of a bisector of two subset points with a hull edge)."""
    if how[0] == "vertex":
        c = exact_candidate_centre([ps.exact(sub[i]) for i in how[1]], [0, 1, 2])
    else:
        (i, j), k = how[1], how[2]
        si, sj = ps.exact(sub[i]), ps.exact(sub[j])
        a, b = ps.exact(hull[k]), ps.exact(hull[(k + 1) % len(hull)])
        nx, ny = sj[0] - si[0], sj[1] - si[1]
        mx, my = (si[0] + sj[0]) / 2, (si[1] + sj[1]) / 2
        den = nx * (b[0] - a[0]) + ny * (b[1] - a[1])
        if den == 0:
            return None
        t = (nx * (mx - a[0]) + ny * (my - a[1])) / den
        c = (a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]))
    return c


def _on_hull_boundary(ps, hull, c):
    h = np.asarray(hull)
    s = orient_signs(ps, h, np.roll(h, -1), p_xy=np.repeat([c], len(h), axis=0))
    return bool(np.any(s == 0))


def _point_in_poly_float(poly, p):
    a = poly
    b = np.roll(poly, -1, axis=0)
    cr = (b[:, 0] - a[:, 0]) * (p[1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (p[0] - a[:, 0])
    return bool(np.all(cr >= 0))


def _mic_best_vertex(S, hq):
    """The centre in the hull polygon ``hq`` with the largest empty circle for the subset
    ``S`` (local coordinates): the best Voronoi vertex of the subset inside the hull, or a
    point where a perpendicular bisector of two subset points crosses a hull edge (the maximum of the
    nearest-point distance restricted to an edge lies at such a crossing or an end point,
    and an end point, being a data point, has distance 0).  Only edges longer than twice the
    interior value can hold a better point: along an edge the distance to the nearer end
    point is at most half its length."""
    from reference.exact.interval import Interval
    X, Y = Interval(S[:, 0]), Interval(S[:, 1])
    tri, _ = mzc_candidate_ids(len(S))
    CX, CY = candidate_centres(X, Y, tri, np.empty((0, 4), np.intp))
    lo, hi = nearest_bounds(CX, CY, X, Y)
    with np.errstate(invalid="ignore"):
        val = 0.5 * (lo + hi)
    val[~np.isfinite(val)] = -np.inf
    best = None
    for k in np.argsort(-val):
        if not np.isfinite(val[k]):
            break
        c = (float(CX.mid[k]), float(CY.mid[k]))
        if _point_in_poly_float(hq, c):
            best = (c, float(val[k]), ("vertex", tuple(int(t) for t in tri[k])))
            break
    r0 = best[1] if best else 0.0
    a_pts = hq
    b_pts = np.roll(hq, -1, axis=0)
    e = b_pts - a_pts
    long_edges = np.flatnonzero(np.hypot(e[:, 0], e[:, 1]) > 2 * r0)
    if long_edges.size:
        ii, jj = np.triu_indices(len(S), 1)
        nrm = S[jj] - S[ii]                      # bisector normal
        mid = 0.5 * (S[jj] + S[ii])
        for k in long_edges:
            den = nrm @ e[k]
            with np.errstate(divide="ignore", invalid="ignore"):
                t = ((mid - a_pts[k]) * nrm).sum(axis=1) / den
            ok = np.flatnonzero(np.isfinite(t) & (t >= 0) & (t <= 1))
            if not ok.size:
                continue
            c = a_pts[k][None, :] + t[ok, None] * e[k][None, :]
            dist = np.sqrt(((c[:, None, :] - S[None, :, :]) ** 2).sum(axis=2)).min(axis=1)
            j = int(np.argmax(dist))
            if best is None or dist[j] > best[1]:
                best = ((float(c[j, 0]), float(c[j, 1])), float(dist[j]),
                        ("edge", (int(ii[ok[j]]), int(jj[ok[j]])), int(k)))
    return best


def _union_covers(t1, t2):
    """Do the intervals cover [0, 1]?"""
    ok = np.isfinite(t1) & np.isfinite(t2) & (t2 > t1)
    order = np.argsort(t1[ok])
    reach = 0.0
    for lo, hi in zip(t1[ok][order], t2[ok][order]):
        if lo > reach:
            return False
        reach = max(reach, hi)
        if reach >= 1.0:
            return True
    return reach >= 1.0


def _uncovered_edge_ends(sp, h, hull, r):
    """End points of hull edges not covered by the union of the discs ``B(s, r)``, ``s`` in
    the subset (``sp``, ``h``: the local coordinates of the subset and of the hull)."""
    rr = r * (1 + 1e-12)  # the verifier allows a slack of this order
    inside = ((h[:, None, :] - sp[None, :, :]) ** 2).sum(axis=2) <= rr * rr
    single = np.any(inside & np.roll(inside, -1, axis=0), axis=1)
    out = set()
    m = len(hull)
    for k in np.flatnonzero(~single):
        t1, t2 = disc_intervals(h[k], h[(k + 1) % m], sp, rr)
        if not _union_covers(t1, t2):
            out.add(int(hull[k]))
            out.add(int(hull[(k + 1) % m]))
    return out
