"""Verifier of maximum inscribed circle certificates (``circle.MIC``).

The claim is a centre (exact, possibly as offsets from a data point), a radius, the convex
hull of the points and a subset ``S``.  The verifier proves (a) the listed hull is the
hull (exact orientation tests), (b) the centre lies in it and no point is strictly inside
the circle, (c) no centre in the hull does better for ``S``: every candidate of ``S`` (its
Voronoi vertices and bisector-edge crossings) and every hull edge is covered by the discs
``B(s, r + slack)``, decided in outward-rounded intervals with an exact fallback.
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np

from reference.exact.numbers import float_down, TINY, U
from reference.exact.passes import kernels
from reference.exact.points import PointSet
from reference.verifier.certificate import (Certificate, finite_float, register_verifier,
                                            Verdict, Verification)
from reference.verifier.circle import (check_indices, contact_mismatch, distinct_indices,
                                       read_exact_center, slack_of, too_far)
from reference.verifier.circle_geometry import (candidate_centres, exact_candidate_centre,
                                                exact_nearest_upper, mzc_candidate_ids,
                                                nearest_bounds, orient_signs, subset_intervals)
from reference.verifier.circle_radial import centre_floats, exact_extremes, radial_classify


#: largest subset the MIC verifier enumerates (O(s^3) candidates)
MAX_MIC_SUBSET = 80


def hull_outside(ps: PointSet, hull, pts_xy=None):
    """Indices of points (or rows of ``pts_xy``) not in the closed convex polygon ``hull``
    (CCW, strictly convex), decided exactly: a point is inside iff it is left of or on
    every edge.

    Rows of ``pts_xy`` (a few float points) are tested against every edge.  The data
    points take one pass over a fan of triangles ``(o, h_k, h_k+1)`` about a float point
    ``o``: once ``o`` is proved strictly left of every edge and the vertices are proved to
    wind once around it (so the polygon is convex and the triangles tile it), a point
    proved inside its triangle (float filter, or exactly) is inside the polygon; any other
    is tested against every edge.  The wedge a point is tried in is chosen by a float
    pseudo-angle, a heuristic that decides nothing.  Without such an ``o`` every point is
    tested against every edge.
    """
    h = np.asarray(hull, dtype=np.intp)
    m = len(h)
    if pts_xy is not None:
        p = np.asarray(pts_xy, dtype=np.float64).reshape(-1, 2)
        return np.array([j for j in range(p.shape[0]) if np.any(orient_signs(
            ps, h, np.roll(h, -1), p_xy=np.repeat(p[j:j + 1], m, axis=0)) < 0)], dtype=np.intp)
    fan = fan_of(ps, h)
    if fan is None:
        return _outside_by_edges(ps, h, np.arange(ps.n))
    rest, wk = fan_rest(ps, fan)
    o, rot = fan[0], fan[1]
    fo = (Fraction(o[0]), Fraction(o[1]))
    out = []
    for i, k in zip(rest.tolist(), wk.tolist()):
        a, b = ps.exact(int(rot[k])), ps.exact(int(rot[(k + 1) % m]))
        pe = ps.exact(i)
        if _cross(fo, a, pe) >= 0 and _cross(a, b, pe) >= 0 and _cross(b, fo, pe) >= 0:
            continue  # in the closed triangle (o, a, b), exactly
        if _outside_by_edges(ps, h, np.array([i])).size:
            out.append(i)
    return np.array(sorted(out), dtype=np.intp)


def _cross(a, b, p):
    """Exact ``(b - a) x (p - a)``."""
    return (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])


def _outside_by_edges(ps: PointSet, h, idx):
    """The points ``idx`` right of some edge of the polygon ``h``, exactly (one exact
    orientation pass per edge)."""
    bad = np.zeros(len(idx), dtype=bool)
    m = len(h)
    for k in range(m):
        s = orient_signs(ps, np.full(len(idx), h[k]), np.full(len(idx), h[(k + 1) % m]),
                         p_idx=idx)
        bad |= s < 0
    return np.asarray(idx)[bad]


def _pseudo_angle(dx, dy):
    """A float in ``[0, 4)`` increasing with the direction angle of ``(dx, dy)``."""
    s = np.abs(dx) + np.abs(dy)
    p = np.divide(dx, s, out=np.ones_like(s), where=s > 0)
    return np.where(dy >= 0, 1.0 - p, 3.0 + p)


def fan_of(ps: PointSet, h):
    """``(o, rotated vertices, their pseudo-angles, slice table)`` for the fan of the
    polygon ``h``, proved strictly convex (every turn exactly left), about a float point
    ``o`` proved (exactly) strictly left of every edge, the vertices winding
    once around it (exactly one edge crosses the horizontal through ``o`` upward); or
    ``None``."""
    v = ps.values
    m = len(h)
    hv = v[h]
    if m < 3 or not np.all(orient_signs(ps, h, np.roll(h, -1), p_idx=np.roll(h, -2)) > 0):
        return None  # the fan tiles the polygon only if it is strictly convex
    for o in (hv[[0, m // 3, (2 * m) // 3]].mean(axis=0), hv.mean(axis=0)):
        o = (float(o[0]), float(o[1]))
        if not np.all(orient_signs(ps, h, np.roll(h, -1), p_xy=np.repeat([o], m, axis=0)) > 0):
            continue
        if _upward_crossings(ps, h, o[1]) != 1:
            continue
        ph = _pseudo_angle(hv[:, 0] - o[0], hv[:, 1] - o[1])
        start = int(np.argmin(ph))
        rot = np.roll(h, -start)
        ph = np.roll(ph, -start)
        nb = 4 * m
        tbl = np.searchsorted(ph, np.arange(nb) * (4.0 / nb), side="right") - 1
        return o, rot, ph, tbl.astype(np.intp)
    return None


def _upward_crossings(ps: PointSet, h, oy: float) -> int:
    """How many edges of the polygon ``h`` go from exactly below the float ``oy`` to at or
    above it (``y_k < oy <= y_k+1``).  The float comparison is exact for float data and
    for coordinates farther than the representation error from ``oy``; the others are
    compared as rationals."""
    y = ps.values[h, 1]
    e = ps.representation_error()
    below = y < oy
    unsure = np.flatnonzero(np.abs(y - oy) <= e) if e > 0 else np.empty(0, np.intp)
    if unsure.size:
        fy = Fraction(oy)
        for j in unsure:
            below[j] = ps.exact(int(h[j]))[1] < fy
    return int(np.count_nonzero(below & ~np.roll(below, -1)))


def fan_rest(ps: PointSet, fan):
    """The points not proved inside their fan triangle by the float filter, and the wedge
    each was tried in (compiled for large data; the numpy twin decides the same)."""
    o, rot, ph, tbl = fan
    v = ps.values
    e = ps.representation_error()
    hx, hy = v[rot, 0], v[rot, 1]
    kern = kernels(ps.n)
    if kern is not None:
        return kern.fan_rest(v, hx, hy, rot, ph, tbl, o[0], o[1], *_fan_bounds(ps, fan))
    m = len(rot)
    n = ps.n
    a = _pseudo_angle(v[:, 0] - o[0], v[:, 1] - o[1])
    k = np.searchsorted(ph, a, side="right") - 1
    k[k < 0] = m - 1
    k1 = (k + 1) % m
    i = np.arange(n)
    vertex = (rot[k] == i) | (rot[k1] == i)
    x, y = v[:, 0], v[:, 1]
    ox, oy = np.full(n, o[0]), np.full(n, o[1])
    ok = ((_orient_filter(ox, oy, hx[k], hy[k], x, y, e) > 0)
          & (_orient_filter(hx[k], hy[k], hx[k1], hy[k1], x, y, e) > 0)
          & (_orient_filter(hx[k1], hy[k1], ox, oy, x, y, e) > 0))
    rest = np.flatnonzero(~(ok | vertex))
    return rest, k[rest]


def _fan_bounds(ps: PointSet, fan):
    """Float differences and per-wedge error bounds of the compiled fan test.

    For ``a``, ``b``, ``p`` within ``e`` of their exact values (``o`` is exact), the bound
    of :func:`orient_signs` on ``(b - a) x (p - a)`` is at most
    ``1.01 (6u(1 + u) X Q + 2e(1 + 2u)(X + Q) + 8e^2)`` with ``X = |ex| + |ey|`` and
    ``Q = |qx| + |qy|`` (each ``max`` by the sum, ``|t1| + |t2| <= (1 + u) X Q``); ``Q`` is
    bounded over every data point by the bounding box: ``|p - o|_1`` by the box's reach
    from ``o``, ``|p - h|_1`` by its width plus height (times ``1 + 8u`` for the rounding
    of the differences).  The factor 1.02 absorbs the rounding of this evaluation.
    Returns ``(rx, ry, ex, ey, b1, b2, b3)``.
    """
    o, rot, _, _ = fan
    v = ps.values
    e = ps.representation_error()
    hx, hy = v[rot, 0], v[rot, 1]
    rx, ry = hx - o[0], hy - o[1]
    ex, ey = np.roll(hx, -1) - hx, np.roll(hy, -1) - hy
    xmin, xmax, ymin, ymax = ps.bbox()
    q_o = (max(xmax - o[0], o[0] - xmin) + max(ymax - o[1], o[1] - ymin)) * (1 + 8 * U)
    q_e = ((xmax - xmin) + (ymax - ymin)) * (1 + 8 * U)

    def bound(X, Q):
        return 1.02 * (6 * U * (1 + U) * X * Q + 2 * e * (1 + 2 * U) * (X + Q) + 8 * e * e) + TINY

    xr = np.abs(rx) + np.abs(ry)
    return (rx, ry, ex, ey, bound(xr, q_o), bound(np.abs(ex) + np.abs(ey), q_e),
            bound(xr, q_e))


def _orient_filter(ax, ay, bx, by, px, py, e):
    """Signs of ``(b - a) x (p - a)`` by the float filter of :func:`orient_signs` (every
    coordinate within ``e`` of its exact value): +1 / -1 proved, 0 undecided."""
    ex, ey = bx - ax, by - ay
    qx, qy = px - ax, py - ay
    t1, t2 = ex * qy, ey * qx
    det = t1 - t2
    ea = 2 * e + U * np.maximum(np.abs(ex), np.abs(ey))
    eq = 2 * e + U * np.maximum(np.abs(qx), np.abs(qy))
    bound = 1.01 * (ea * (np.abs(qx) + np.abs(qy)) + eq * (np.abs(ex) + np.abs(ey))
                    + 2 * ea * eq + 4 * U * (np.abs(t1) + np.abs(t2)))
    return np.where(det > bound, 1, np.where(det < -bound, -1, 0)).astype(np.int8)


def disc_intervals(a, b, centres, rho):
    """Float parameter intervals ``[t1, t2]`` of the segment ``a + t (b - a)`` inside each
    disc ``B(s, rho)`` (NaN where it misses): roots of ``|a - s + t e|^2 = rho^2``."""
    e = b - a
    A = e @ e
    w = a[None, :] - centres
    B = w @ e
    C = (w * w).sum(axis=1) - rho * rho
    disc = B * B - A * C
    with np.errstate(invalid="ignore"):
        sq = np.sqrt(disc)
    t1 = (-B - sq) / A
    t2 = (-B + sq) / A
    miss = ~(disc > 0)
    t1[miss] = np.nan
    t2[miss] = np.nan
    return t1, t2


def _edge_covered_exact(ps: PointSet, ia: int, ib: int, sub, rho: float) -> bool:
    """Prove that the segment between points ``ia`` and ``ib`` lies in the union of the
    closed discs ``B(s, rho)``, ``s`` in ``sub``.

    Float roots give each disc's parameter interval; each is shrunk by a relative 1e-9 and
    its two end points (exact rationals ``a + t (b - a)`` with float ``t``) are checked to be
    inside the disc exactly; by convexity the whole shrunken piece is then inside.  The
    proof succeeds when the verified pieces cover ``[0, 1]`` (float comparisons, exact).
    """
    a = ps.values[ia]
    b = ps.values[ib]
    sp = ps.values[np.asarray(sub)]
    # float roots on coordinates relative to a and scaled by the edge (no underflow or
    # overflow at any data scale); the pieces are then proved exactly
    s = float(np.max(np.abs(b - a)))
    if not s > 0:
        return False
    t1, t2 = disc_intervals(np.zeros(2), (b - a) / s, (sp - a) / s, rho / s)
    ea, eb = ps.exact(ia), ps.exact(ib)
    fr2 = Fraction(rho) ** 2
    pieces = []
    for j in np.flatnonzero(np.isfinite(t1)):
        es = ps.exact(int(sub[j]))

        def inside(t):
            ft = Fraction(t)
            px = ea[0] + ft * (eb[0] - ea[0])
            py = ea[1] + ft * (eb[1] - ea[1])
            return (px - es[0]) ** 2 + (py - es[1]) ** 2 <= fr2

        # shrink the float piece until both ends are proved inside (smallest shrink first)
        for pad in (64 * U, 1e-12, 1e-9, 1e-6):
            w = pad * max(1.0, abs(float(t1[j])), abs(float(t2[j])))
            lo, hi = max(float(t1[j]) + w, 0.0), min(float(t2[j]) - w, 1.0)
            if hi <= lo:
                break
            if inside(lo) and inside(hi):
                pieces.append((lo, hi))
                break
    if not pieces:
        return False
    lo_arr = np.array([p[0] for p in pieces])
    hi_arr = np.array([p[1] for p in pieces])
    order = np.argsort(lo_arr)
    reach = 0.0
    for lo, hi in zip(lo_arr[order], hi_arr[order]):
        if lo > reach:
            return False
        reach = max(reach, hi)
    return reach >= 1.0


@register_verifier("circle.MIC")
def _verify_mic(cert: Certificate, ps: PointSet) -> Verification:
    C = read_exact_center(cert.claim)
    r = finite_float(cert.claim["radius"], "radius")
    n = ps.n
    subset = check_indices(cert.witness["subset"], n, "subset")
    contacts = check_indices(cert.witness["contacts"], n, "contacts")
    hull = list(cert.witness["hull"])
    check_indices(hull, n, "hull")
    if len(hull) < 3 or len(set(hull)) != len(hull):
        return Verification(Verdict.REFUTED, "the hull must list at least 3 distinct points")
    if r < 0:
        return Verification(Verdict.REFUTED, f"the radius must be >= 0; got {r!r}")
    far = too_far(ps, C, r)
    if far:
        return Verification(Verdict.UNDECIDED, far)
    slack = slack_of(ps.extent(), r)
    sub = distinct_indices(ps, set(subset))
    if len(sub) < 2:
        return Verification(Verdict.UNDECIDED, "the subset needs at least 2 distinct points")
    if len(sub) > MAX_MIC_SUBSET:
        return Verification(Verdict.UNDECIDED, f"subset too large ({len(sub)} > "
                                               f"{MAX_MIC_SUBSET})", lower_bound=None, slack=slack)
    h = np.asarray(hull, dtype=np.intp)
    # (a) the hull: strictly convex counter-clockwise and containing every point
    turns = orient_signs(ps, h, np.roll(h, -1), p_idx=np.roll(h, -2))
    if np.any(turns <= 0):
        return Verification(Verdict.REFUTED, "the claimed hull is not strictly convex "
                                             "counter-clockwise")
    outside = hull_outside(ps, hull)
    if outside.size:
        return Verification(Verdict.REFUTED, f"point {int(outside[0])} lies outside the "
                                             "claimed hull")
    # (b) centre in the hull, empty circle, contacts complete
    if not exact_in_hull(ps, hull, C):
        return Verification(Verdict.REFUTED, "the claimed centre is outside the convex hull")
    ext = exact_extremes(ps, C, slack)
    if ext is None:
        return Verification(Verdict.UNDECIDED,
                            "the claimed centre is so far from the data that float64 cannot "
                            "separate the points; too many exact evaluations")
    if ext.min_d2 < Fraction(r) ** 2:
        return Verification(Verdict.REFUTED, f"point {ext.i_min} lies inside the claimed circle",
                            slack=slack)
    n_exact = ext.n_exact
    bad = contact_mismatch(contacts, ext.inner, "inscribed")
    if bad:
        return Verification(Verdict.REFUTED, bad, slack=slack)
    # the discs' radius: r + slack rounded down (a float sum may round up, and a radius
    # above r + slack would certify a claim short of the optimum by more than the slack)
    rho = float_down(Fraction(r) + Fraction(slack))
    # (c) Voronoi vertices of the subset inside the hull (intervals about a data point)
    X, Y = subset_intervals(ps, sub, (float(ps.values[sub[0], 0]), float(ps.values[sub[0], 1])))
    tri, _ = mzc_candidate_ids(len(sub))
    CX, CY = candidate_centres(X, Y, tri, np.empty((0, 4), np.intp))
    lo, hi = nearest_bounds(CX, CY, X, Y)
    exact_pts = None
    upper = r
    n_outside = 0
    for k in np.flatnonzero(hi > rho):
        if exact_pts is None:
            exact_pts = [ps.exact(i) for i in sub]
        ce = exact_candidate_centre(exact_pts, list(tri[k]))
        if ce is None:
            continue
        nu = exact_nearest_upper(exact_pts, ce)
        if nu <= rho:
            upper = max(upper, nu)
            continue
        # N_S(v) > r + slack: the vertex must be outside the hull
        if _exact_outside_hull(ps, hull, ce):
            n_outside += 1
            continue
        # a witness against the claim: an empty circle of radius > r + slack for all points
        w = (float(ce[0]), float(ce[1]))
        if not hull_outside(ps, hull, pts_xy=[w]).size and \
                radial_classify(ps, w, [rho]).first(0, lambda t: t <= 0) is None:
            return Verification(Verdict.REFUTED,
                                f"a larger empty circle exists: centre {w!r} in the hull, no "
                                f"point within {rho!r}", lower_bound=r, slack=slack)
        return Verification(Verdict.UNDECIDED,
                            f"the subset has an empty circle of radius {nu!r} > {r!r} centred "
                            "inside the hull; the subset is too small to prove the claim",
                            lower_bound=r, slack=slack)
    # (d) every hull edge inside the union of the discs B(s, rho)
    hv_idx = h
    sp_idx = np.asarray(sub)
    cov = np.zeros(len(h), dtype=bool)
    # exact per-pair test via radial classification of hull vertices about each s, about
    # its exact value: a decimal s that is no float enters the float filter of
    # radial_classify as its nearest floats plus their distance delta from it, which
    # sqdist_error_bound adds to the points' representation error (|fl(x) - cx| differs
    # from |X - S_x| by at most rep_err + delta); the points the filter leaves undecided
    # are compared in rationals
    inside = np.zeros((len(h), len(sub)), dtype=bool)
    for j, sidx in enumerate(sp_idx):
        sg = radial_classify(ps, ps.exact(int(sidx)), [rho], idx=hv_idx)
        inside[sg.where(0, lambda t: t <= 0), j] = True
    cov = np.any(inside & np.roll(inside, -1, axis=0), axis=1)
    m = len(hull)
    n_union = 0
    for k in np.flatnonzero(~cov):
        n_union += 1
        if not _edge_covered_exact(ps, hull[k], hull[(k + 1) % m], sp_idx, rho):
            return Verification(Verdict.UNDECIDED,
                                f"hull edge {hull[k]}-{hull[(k + 1) % m]} is not proved to lie "
                                "in the discs of the subset; optimality over the hull not proved",
                                lower_bound=r, slack=slack)
    details = {"subset_size": len(sub), "hull_vertices": len(hull), "edges_by_union": n_union,
               "vertices_outside_hull": n_outside, "points_decided_exactly": n_exact}
    return Verification(Verdict.CERTIFIED,
                        f"no point inside the circle; centre in the hull; every centre in the "
                        f"hull has an empty circle of radius <= {rho!r}",
                        lower_bound=r, upper_bound=max(upper, rho), slack=slack, details=details)


def exact_in_hull(ps: PointSet, hull, C) -> bool:
    """Is the exact point ``C`` in the closed convex polygon ``hull`` (CCW)?  Floats with a
    proved bound settle most edges; the rest are decided in rationals."""
    (cx, cy), delta = centre_floats(C)
    if delta == 0:
        return not hull_outside(ps, hull, pts_xy=[(cx, cy)]).size
    h = np.asarray(hull, dtype=np.intp)
    v = ps.values
    a, b = v[h], v[np.roll(h, -1)]
    ex, ey = b[:, 0] - a[:, 0], b[:, 1] - a[:, 1]
    qx, qy = cx - a[:, 0], cy - a[:, 1]
    det = ex * qy - ey * qx
    e = ps.representation_error()
    # as in orient_signs, with the centre's own rounding delta added to the point's error
    ea = 2 * e + U * np.maximum(np.abs(ex), np.abs(ey))
    eq = 2 * e + delta + U * np.maximum(np.abs(qx), np.abs(qy))
    bound = 1.01 * (ea * (np.abs(qx) + np.abs(qy)) + eq * (np.abs(ex) + np.abs(ey))
                    + 2 * ea * eq + 4 * U * (np.abs(ex * qy) + np.abs(ey * qx))) + TINY
    if np.any(det < -bound):
        return False
    for k in np.flatnonzero(np.abs(det) <= bound):
        ax, ay = ps.exact(int(h[k]))
        bx, by = ps.exact(int(h[(k + 1) % len(h)]))
        if (bx - ax) * (C[1] - ay) - (by - ay) * (C[0] - ax) < 0:
            return False
    return True


def _exact_outside_hull(ps, hull, c) -> bool:
    """True when the exact point ``c`` (Fractions) is strictly right of some hull edge."""
    cx, cy = c
    m = len(hull)
    for k in range(m):
        ax, ay = ps.exact(hull[k])
        bx, by = ps.exact(hull[(k + 1) % m])
        if (bx - ax) * (cy - ay) - (by - ay) * (cx - ax) < 0:
            return True
    return False
