"""The minimum zone reference circles (MZCI, ISO 12181-1:2011 3.3.2) with a certificate.

An exchange on a small essential subset (exact candidate centres of 4-point
configurations), grown by the points outside; the answer is checked by
:func:`reference.verify` before it is returned.
"""

from __future__ import annotations

import math

import numpy as np

from reference._errors import InvalidInputError
from reference.exact.numbers import exact_number, exact_text, float_up, sqrt_bounds
from reference.exact.passes import radial_extremes
from reference.exact.points import PointSet
from reference.solvers.circle.common import (circle_points, CircleResult, Prepared,
                                             subset_choices)
from reference.verifier.certificate import Certificate, verify
from reference.verifier.circle import distinct_indices, mzc_lower_bound, slack_of, too_far
from reference.verifier.circle_geometry import exact_candidate_centre, mzc_candidate_ids
from reference.verifier.circle_radial import exact_extremes


# ---------------------------------------------------------------------------------- MZC

def _mzc_on_subset(Q, top: int = 12):
    """Candidate minimum zones of the few points ``Q`` (local coordinates), ranked in
    plain floats (the proof is the verifier's, not this).

    Every circumcentre and 2-2 bisector crossing is computed relative to one of its own
    points ``a`` and evaluated with the stable radial differences
    ``|s - c| - |a - c| = (|q|^2 - 2 q.C) / (|q - C| + |C|)`` (``q = s - a``,
    ``C = c - a``), which keep their accuracy for centres far from the data (nearly
    straight arcs), where ``|s - c|`` itself would lose every digit of the width.

    Returns ``(ranked, strip)``: ``ranked`` lists up to ``top`` tuples ``(width, ids)``,
    best first (``ids``: the 3 or 4 positions in ``Q`` defining the centre);
    ``strip = (width, (i, j))`` is the minimum strip (the infimum at infinity).
    """
    tri, p2 = mzc_candidate_ids(len(Q))
    x, y = Q[:, 0], Q[:, 1]
    anchors, CXs, CYs = [], [], []
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        if len(tri):
            ax, ay = x[tri[:, 0]], y[tri[:, 0]]
            bx, by = x[tri[:, 1]] - ax, y[tri[:, 1]] - ay
            cx, cy = x[tri[:, 2]] - ax, y[tri[:, 2]] - ay
            b2, c2 = bx * bx + by * by, cx * cx + cy * cy
            d = 2 * (bx * cy - by * cx)
            CXs.append((cy * b2 - by * c2) / d)
            CYs.append((bx * c2 - cx * b2) / d)
            anchors.append(tri[:, 0])
        if len(p2):
            ox, oy = x[p2[:, 0]], y[p2[:, 0]]
            a1, b1 = x[p2[:, 1]] - ox, y[p2[:, 1]] - oy
            ux, uy = x[p2[:, 2]] - ox, y[p2[:, 2]] - oy
            vx, vy = x[p2[:, 3]] - ox, y[p2[:, 3]] - oy
            a2, b2_ = vx - ux, vy - uy
            c1 = 0.5 * (a1 * a1 + b1 * b1)
            c2_ = 0.5 * (vx * vx + vy * vy - ux * ux - uy * uy)
            det = a1 * b2_ - a2 * b1
            CXs.append((c1 * b2_ - c2_ * b1) / det)
            CYs.append((a1 * c2_ - a2 * c1) / det)
            anchors.append(p2[:, 0])
    if CXs:
        CX, CY, anc = np.concatenate(CXs), np.concatenate(CYs), np.concatenate(anchors)
        w = np.empty(CX.shape[0])
        step = max(1, 2_000_000 // max(1, len(Q)))
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            for k0 in range(0, CX.shape[0], step):
                sl = slice(k0, k0 + step)
                qx = x[None, :] - x[anc[sl], None]
                qy = y[None, :] - y[anc[sl], None]
                Cx, Cy = CX[sl, None], CY[sl, None]
                rc = np.hypot(Cx, Cy)
                rel = (qx * qx + qy * qy - 2 * (qx * Cx + qy * Cy)) / (np.hypot(qx - Cx, qy - Cy) + rc)
                w[sl] = rel.max(axis=1) - rel.min(axis=1)
        w[~np.isfinite(w)] = np.inf
        k = min(top, int(np.count_nonzero(np.isfinite(w))))
        order = np.argpartition(w, k - 1)[:k] if 0 < k < w.size else np.flatnonzero(np.isfinite(w))
        order = order[np.argsort(w[order])]
        nt = len(tri)
        ranked = [(float(w[i]), tuple(int(t) for t in (tri[i] if i < nt else p2[i - nt])))
                  for i in order]
    else:
        ranked = []
    # the strip at infinity: for each pair, the range of the other points across it
    ii, jj = np.triu_indices(len(Q), 1)
    ex, ey = x[jj] - x[ii], y[jj] - y[ii]
    with np.errstate(divide="ignore", invalid="ignore"):
        cr = ex[:, None] * (y[None, :] - y[ii][:, None]) - ey[:, None] * (x[None, :] - x[ii][:, None])
        sw = (cr.max(axis=1) - cr.min(axis=1)) / np.hypot(ex, ey)
    sw[~np.isfinite(sw)] = np.inf
    j = int(np.argmin(sw)) if sw.size else -1
    strip = (float(sw[j]), (int(ii[j]), int(jj[j]))) if j >= 0 else (math.inf, None)
    return ranked, strip


def _subset_d2_range(pts, C):
    """Exact ``(max, min)`` of the squared distances of the exact points ``pts`` from ``C``."""
    cx, cy = C
    d2 = [(px - cx) ** 2 + (py - cy) ** 2 for px, py in pts]
    return max(d2), min(d2)


def _best_exact_candidate(ps: PointSet, sub, ranked):
    """The exact centre, among the float-ranked candidates, with the smallest exact width
    on the subset: ``(width_hi, C)`` or ``None`` (all degenerate exactly).  Only the
    candidates whose float width is within a relative 1e-6 of the best valid one are
    evaluated exactly (the float widths are far more accurate than that)."""
    pts = [ps.exact(i) for i in sub]
    best = None
    w_first = None
    for w_float, ids in ranked:
        if w_first is not None and w_float > w_first * (1 + 1e-6) + 1e-15:
            break
        C = exact_candidate_centre(pts, list(ids))
        if C is None or too_far(ps, C, 0):  # beyond the range the verifier accepts a claim
            continue
        M, m = _subset_d2_range(pts, C)
        w = float_up(sqrt_bounds(M)[1] - sqrt_bounds(m)[0]) if M != m else 0.0
        if w_first is None:
            w_first = w_float
        if best is None or w < best[0]:
            best = (w, C)
    return best


def minimum_zone_circle(points, *, max_exchanges: int = 60) -> CircleResult:
    """Minimum-zone reference circles (MZCI, ISO 12181-1 3.3.2): the thinnest annulus.

    Minimises ``W(c) = max_i |p_i - c| - min_i |p_i - c|`` over all centres ``c``, globally.

    Method: exchange on an essential subset ``S``.  For a finite ``S`` the global minimum of
    ``W_S`` lies at a vertex of the overlay of the nearest- and farthest-point Voronoi
    diagrams (a circumcentre of three points, or the meeting point of the perpendicular
    bisectors of two disjoint pairs), or at infinity (the minimum strip of ``S``): inside a
    cell ``W`` has no critical point that is a minimum, and along an edge every critical
    point has ``W'' = (1 - s^2)(1/R - 1/r) < 0``.  Every candidate of ``S`` is enumerated; the
    best centre is evaluated on all points; the farthest and nearest points join ``S``;
    repeat until ``W_P(c) = W_S(c)``.  Since ``W_S <= W_P`` pointwise (monotonicity), the
    optimum of ``S`` is a lower bound on the optimum of all points, and equality proves global
    optimality.  The certificate (centre, radii, ``S``, contacts) is checked by
    :func:`reference.verify` without any solver.

    Parameters
    ----------
    points : array_like, shape (n, 2), or PointSet
    max_exchanges : int
        Exchange rounds at most (each adds the farthest and nearest points to the subset;
        2-5 rounds are typical).

    Returns
    -------
    CircleResult
        ``r_inner``/``r_outer`` rounded outward so the zone provably holds every point;
        ``ront = r_outer - r_inner``; ``verification`` from the independent verifier.

    Raises
    ------
    InvalidInputError
        Fewer than 3 distinct points, collinear points, or data whose minimum zone is a
        straight strip (no finite circle).

    Examples
    --------
    >>> import reference
    >>> pts = [[1, 0], [0, 1.1], [-1, 0], [0, -1.1]]   # 2-2 alternation about (0, 0)
    >>> z = reference.minimum_zone_circle(pts)
    >>> round(z.ront, 12), z.contacts_outer, z.contacts_inner, z.verdict.value
    (0.1, (1, 3), (0, 2), 'certified')
    """
    pr = circle_points(points)
    ps = pr.ps
    _, i_far, _, i_near = radial_extremes(pr.v, *pr.kasa)
    sub = distinct_indices(ps, {i_far, i_near, *pr.extremes})
    C, sub, nit, strip = _mzc_exchange(pr, sub, max_exchanges)
    if C is None:
        raise _strip_error(ps, strip)
    res = _finish_mzc(pr, C, sub, nit, strip)
    # the verifier enumerates the subset exactly; if it finds a better centre than the
    # float ranking did, continue the exchange from there (a few rounds at most)
    for _ in range(4):
        ver = res.verification
        if ver.certified or ver.lower_bound is None:
            break
        lower, info = mzc_lower_bound(ps, sorted(res.certificate.witness["subset"]),
                                       C, ver.upper_bound - ver.slack)
        better = info.get("best")
        if better is None or too_far(ps, better, 0):  # no claim is accepted beyond 1e150
            break
        C2, sub2, k, strip = _mzc_exchange(pr, sorted(res.certificate.witness["subset"]),
                                           max_exchanges, start=better)
        nit += k
        if C2 is None:
            raise _strip_error(ps, strip)
        res2 = _finish_mzc(pr, C2, sub2, nit, strip)
        if not res2.ront < res.ront:
            break
        C, res = C2, res2
    return res


def _strip_error(ps, strip):
    width = _strip_width(ps, strip) if strip else None
    what = f" of width {width:.6g}" if width is not None else ""
    return InvalidInputError(
        f"points: the minimum zone is a straight strip{what} (the points are too close to "
        "a line): roundness is not defined for them; evaluate their straightness "
        "(tolerance line)")


def _mzc_exchange(pr: Prepared, sub, max_exchanges, start=None):
    """Exchange on the essential subset: the subset's best centre (floats ranked, the best
    few re-evaluated exactly), then the exact extremes of every point about it; the points
    that stick out join the subset.  Returns ``(C, sub, nit, strip_pair)`` with ``C`` the
    exact centre, or ``None`` when the subset's best is a strip that holds every point; when
    ``C`` is a centre, ``strip_pair`` is instead its exact extremes on all points (with the
    band :func:`_band_max`, so that :func:`_exact_zone` needs no second pass; or ``None``),
    which the caller reuses."""
    ps = pr.ps
    x, y = pr.x, pr.y
    C = None
    last = None
    nit = 0
    band = _band_max(ps)
    for nit in range(1, max_exchanges + 1):
        if start is not None:
            best, start = (None, start), None
        else:
            ranked, (w_strip, pair) = _mzc_on_subset(pr.local(sub))
            best = _best_exact_candidate(ps, sub, ranked)
            if best is None or (pair is not None and w_strip * pr.scale < best[0] * (1 - 1e-9)):
                if pair is None:
                    return None, sub, nit, None
                # the subset's best is a strip: evaluate that direction on all points
                ia, ib = sub[pair[0]], sub[pair[1]]
                nx, ny = -(y[ib] - y[ia]), x[ib] - x[ia]
                proj = x * nx + y * ny
                new = {int(np.argmax(proj)), int(np.argmin(proj))}
                if new <= set(sub):
                    if best is None:
                        return None, sub, nit, (ia, ib)
                else:
                    sub = distinct_indices(ps, set(sub) | new)
                    continue
        C = best[1]
        ext = exact_extremes(ps, C, band)
        if ext is None:
            break
        last = (C, ext)
        if _subset_d2_range([ps.exact(i) for i in sub], C) == (ext.max_d2, ext.min_d2):
            break
        new = {ext.i_max, ext.i_min} - set(sub)
        if not new:
            break
        sub = distinct_indices(ps, set(sub) | new)
    return C, sub, nit, (last[1] if last is not None and last[0] is C else None)


def _strip_width(ps: PointSet, pair):
    """Float width of the strip of all points along the line through the two points."""
    v = ps.values
    a, b = v[pair[0]], v[pair[1]]
    e = b - a
    ln = math.hypot(*e)
    if ln == 0:
        return None
    cr = (e[0] * (v[:, 1] - a[1]) - e[1] * (v[:, 0] - a[0])) / ln
    return float(cr.max() - cr.min())


def _band_max(ps: PointSet) -> float:
    """The widest contact band the verifier can use on these data: its slack
    ``slack_of(D, value)`` grows with the value, which it caps at the diameter ``D``."""
    return slack_of(ps.extent(), ps.extent())


def _exact_zone(ps: PointSet, C, ext0=None):
    """The zone about the exact centre ``C`` as a certificate states it: the float radii
    rounded outward, and the contacts within the verifier's band (the same rule as the
    verifier, so that a correct zone is never refuted for its contact lists).  ``ext0``:
    the exact extremes about ``C`` computed with the band :func:`_band_max`, when the
    caller has them; the contacts of the verifier's narrower band are taken from its rows
    (one pass over the data instead of two)."""
    if ext0 is None:
        ext0 = exact_extremes(ps, C, _band_max(ps))
    if ext0 is None:
        return None
    r_in, r_out = ext0.radii()
    band = slack_of(ps.extent(), min(r_out - r_in, ps.extent()))
    return r_in, r_out, ext0.within(band)


def _claim_radii(ps: PointSet, ext, r_in: float, r_out: float):
    """The radii a certificate states: the outward floats, unless their rounding (ulps of
    the radius) would add more than a small part of the slack to the width; then rational
    bounds on the exact radii, 110 bits tight ("p/q" text)."""
    slack = slack_of(ps.extent(), ext.width_bounds()[1])
    if (r_out - r_in) - ext.width_bounds()[1] <= slack / 8:
        return r_in, r_out
    return (exact_text(sqrt_bounds(ext.min_d2)[0]), exact_text(sqrt_bounds(ext.max_d2)[1]))


def _finish_mzc(pr: Prepared, C, sub, nit, ext0=None):
    ps = pr.ps
    got = _exact_zone(ps, C, ext0)
    if got is None:
        raise InvalidInputError("points: the minimum-zone centre is too far from the data to "
                                "be evaluated (the points are too close to a line)")
    r_in, r_out, ext = got
    outer, inner = ext.outer, ext.inner
    claim_r = _claim_radii(ps, ext, r_in, r_out)
    w_claim = float_up(exact_number(claim_r[1], "r") - exact_number(claim_r[0], "r"))
    center = (float(C[0]), float(C[1]))
    # the exchange's subset is usually enough (and small: ties put every point on a
    # circle); the contacts are added only if it does not prove the zone
    for subset in subset_choices(sub, set(outer) | set(inner)):
        cert = Certificate("circle.MZC", ps.n, ps.sha256(),
                           {"center": [exact_text(C[0]), exact_text(C[1])],
                            "r_inner": claim_r[0], "r_outer": claim_r[1], "width": w_claim},
                           {"subset": subset, "contacts_outer": list(outer),
                            "contacts_inner": list(inner)})
        ver = verify(cert, ps)
        if ver.certified:
            break
    return CircleResult("MZC", center, 0.5 * (r_in + r_out), r_in, r_out, w_claim,
                        outer, inner, cert, ver, nit,
                        f"{nit} exchanges, essential subset of {len(subset)} points",
                        _short_arc_caveat(ps, r_out), center_exact=tuple(C))


def _short_arc_caveat(ps: PointSet, radius: float) -> tuple[str, ...]:
    """A caveat when the data's extent is small beside the circle: the arc they can span is
    at most ``2 asin(diagonal / 2R)`` (a chord of the bounding-box diagonal)."""
    xmin, xmax, ymin, ymax = ps.bbox()
    diag = math.hypot(xmax - xmin, ymax - ymin)
    if radius <= 0 or diag >= 2 * radius * math.sin(math.radians(10)):
        return ()
    span = math.degrees(2 * math.asin(min(1.0, diag / (2 * radius))))
    return (f"the points span at most {span:.2g} degrees of the circle: the width is certified, "
            "but the centre and radius of so short an arc are poorly determined",)
