"""The minimum circumscribed circle (MCCI, ISO 12181-1:2011 3.3.3) with a certificate.

Exchange on a subset: the subset's smallest circle (2 diametral or 3 support points, by
enumeration), the farthest point joining until none lies outside, then refined to the
exact enclosing circle of the support; checked by :func:`reference.verify` before it is
returned.
"""

from __future__ import annotations

from itertools import combinations

import numpy as np

from reference._errors import InvalidInputError
from reference.exact.numbers import exact_text
from reference.exact.passes import radial_extremes
from reference.exact.points import PointSet
from reference.solvers.circle.common import circle_points, CircleResult, Prepared
from reference.verifier.certificate import Certificate, verify
from reference.verifier.circle import distinct_indices, mec_exact_lower, slack_of
from reference.verifier.circle_geometry import exact_candidate_centre, mzc_candidate_ids
from reference.verifier.circle_radial import exact_extremes


# ---------------------------------------------------------------------------------- MCC

def _mec_small(pts, sub):
    """Smallest enclosing circle of the few points ``pts`` (labelled ``sub``) by evaluating
    every pair (diametral circle) and triple (circumcircle) at once; returns
    (centre, radius, support labels)."""
    m = len(sub)
    x, y = pts[:, 0], pts[:, 1]
    ii, jj = np.triu_indices(m, 1)
    tri, _ = mzc_candidate_ids(m)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        px, py = 0.5 * (x[ii] + x[jj]), 0.5 * (y[ii] + y[jj])
        ax, ay = x[tri[:, 0]], y[tri[:, 0]]
        bx, by = x[tri[:, 1]] - ax, y[tri[:, 1]] - ay
        cx, cy = x[tri[:, 2]] - ax, y[tri[:, 2]] - ay
        b2, c2 = bx * bx + by * by, cx * cx + cy * cy
        d = 2 * (bx * cy - by * cx)
        tx = ax + (cy * b2 - by * c2) / d
        ty = ay + (bx * c2 - cx * b2) / d
        CX = np.concatenate([px, tx])
        CY = np.concatenate([py, ty])
        dist = np.sqrt((CX[:, None] - x[None, :]) ** 2 + (CY[:, None] - y[None, :]) ** 2)
        own = np.concatenate([dist[np.arange(len(ii)), ii], dist[len(ii) + np.arange(len(tri)), tri[:, 0]]])
        ok = np.all(dist <= own[:, None] * (1 + 1e-12) + 1e-12, axis=1) & np.isfinite(own)
    r = np.where(ok, own, np.inf)
    k = int(np.argmin(r))
    if k < len(ii):
        support = (sub[ii[k]], sub[jj[k]])
    else:
        support = tuple(sub[t] for t in tri[k - len(ii)])
    return np.array([CX[k], CY[k]]), float(r[k]), support


def minimum_circumscribed_circle(points, *, max_exchanges: int = 200) -> CircleResult:
    """Minimum circumscribed reference circle (MCCI, ISO 12181-1 3.3.3).

    The smallest circle enclosing all points: minimises ``max_i |p_i - c|``.  Exchange on a
    subset: the smallest circle of the subset (2 diametral or 3 support points, by
    enumeration) is checked against all points and the farthest point joins the subset
    until none lies outside.  Certificate: centre, radius, the support points and the
    complete list of points on the circle; the verifier proves every point is inside and
    that the support set alone needs this radius (its own smallest circle, computed exactly).

    Parameters
    ----------
    points : array_like, shape (n, 2), or PointSet
    max_exchanges : int
        Exchange rounds at most (each adds violating points to the subset).

    Returns
    -------
    CircleResult
        ``radius = r_outer``; ``ront = radius - r_inner``.

    Examples
    --------
    >>> import reference
    >>> m = reference.minimum_circumscribed_circle([[2, 0], [-2, 0], [0, 1], [0, -1]])
    >>> m.center, m.radius, m.contacts_outer, m.verdict.value
    ((0.0, 0.0), 2.0, (0, 1), 'certified')
    """
    pr = circle_points(points, kasa=False)
    ps, v, x, y = pr.ps, pr.v, pr.x, pr.y
    ix = pr.extremes[:2]
    iy = pr.extremes[2:]
    c0 = (0.5 * (x[ix[0]] + x[ix[1]]), 0.5 * (y[iy[0]] + y[iy[1]]))
    far = []
    _, i_far, _, _ = radial_extremes(v, *c0, block_maxima=far)
    # start from the bounding-box extremes and the farthest point of every block
    sub = sorted({i_far, *ix, *iy} | {i for _, i in sorted(far)[-24:]})
    nit = 0
    for nit in range(1, max_exchanges + 1):
        cen, r, support = _mec_small(pr.local(sub), sub)
        center = pr.to_global(cen)
        far = []
        d2max, i_far, d2min, _ = radial_extremes(v, *center, block_maxima=far)
        rg = r * pr.scale
        if d2max <= rg * rg * (1 + 4e-15) or i_far in sub:
            break
        # keep the subset small: the support plus the block maxima outside the circle
        out = {i for q, i in far if q > rg * rg * (1 + 4e-15)}
        sub = sorted(set(support) | {i_far} | set(sorted(out)[:12]))
    # exact refinement: the exact smallest circle of the support, grown with the points
    # that stick out of it exactly, until it holds every point
    group = set(support)
    band = slack_of(ps.extent(), ps.extent())  # the widest the verifier's can be
    for _ in range(8):
        C = _exact_mec(ps, sorted(group))
        ext = exact_extremes(ps, C, band)
        if ext is None or ext.i_max in group or ext.max_d2 <= max(_exact_d2(ps, C, i) for i in group):
            break
        group.add(ext.i_max)
    got = _exact_zone_mcc(ps, C, ext)
    if got is None:
        raise InvalidInputError("points: the circumscribed circle could not be evaluated")
    r_in, r_out, outer = got
    center = (float(C[0]), float(C[1]))
    support = _best_support(ps, outer, center)
    cert = Certificate("circle.MCC", ps.n, ps.sha256(),
                       {"center": [exact_text(C[0]), exact_text(C[1])], "radius": r_out},
                       {"support": list(support), "contacts": list(outer)})
    ver = verify(cert, ps)
    caveats = ()
    if len(support) == 2 and _all_one_side(pr, support):
        caveats = ("the points lie on one side of the diameter through the two support "
                   "points (at most half a turn): the MCC is the circle on that chord, not "
                   "the feature's circle",)
    return CircleResult("MCC", center, r_out, r_in, r_out, r_out - r_in, outer, (),
                        cert, ver, nit, f"{nit} exchanges", caveats, center_exact=tuple(C))


def _all_one_side(pr: Prepared, pair) -> bool:
    """Do all points lie (weakly) on one side of the line through the two points ``pair``?
    (float test; it only selects a caveat, it proves nothing)."""
    a, b = pr.v[pair[0]], pr.v[pair[1]]
    ex, ey = b[0] - a[0], b[1] - a[1]
    cr = ex * (pr.y - a[1]) - ey * (pr.x - a[0])
    tol = 1e-12 * (abs(ex) + abs(ey)) * (abs(ex) + abs(ey))
    return bool(cr.min() >= -tol or cr.max() <= tol)


def _exact_d2(ps: PointSet, C, i):
    px, py = ps.exact(i)
    return (px - C[0]) ** 2 + (py - C[1]) ** 2


def _exact_mec(ps: PointSet, idx):
    """Exact centre of the smallest circle enclosing the few points ``idx`` (every pair's
    diametral circle and every triple's circumcircle, in rationals)."""
    pts = [ps.exact(i) for i in distinct_indices(ps, idx)]
    if len(pts) == 1:
        return pts[0]
    best, best_r2 = None, None
    cands = [((a[0] + b[0]) / 2, (a[1] + b[1]) / 2) for a, b in combinations(pts, 2)]
    cands += [c for c in (exact_candidate_centre(t, [0, 1, 2]) for t in combinations(pts, 3))
              if c is not None]
    for c in cands:
        r2 = max((px - c[0]) ** 2 + (py - c[1]) ** 2 for px, py in pts)
        if best_r2 is None or r2 < best_r2:
            best, best_r2 = c, r2
    return best


def _exact_zone_mcc(ps: PointSet, C, ext0=None):
    """``(r_in, r_out, contacts)`` about the exact centre ``C``: the radii rounded outward
    and the points within the verifier's band ``slack_of(D, r_out)`` of the circle, taken
    from the rows of ``ext0`` (the exact extremes about ``C`` with a band at least as
    wide: ``slack_of`` caps its value at ``D``) or of one new pass."""
    if ext0 is None:
        ext0 = exact_extremes(ps, C, slack_of(ps.extent(), ps.extent()))
    if ext0 is None:
        return None
    r_in, r_out = ext0.radii()
    return r_in, r_out, ext0.within(slack_of(ps.extent(), r_out)).outer


def _best_support(ps, contacts, center):
    """2 or 3 contacts whose own smallest circle is largest (they prove the radius)."""
    idx = list(contacts)
    if len(idx) > 12:
        # keep those spread most in angle about the centre
        ang = np.arctan2(ps.values[idx, 1] - center[1], ps.values[idx, 0] - center[0])
        order = np.argsort(ang)
        idx = [idx[k] for k in order[np.linspace(0, len(idx) - 1, 12).astype(int)]]
    best, best_r = tuple(idx[:2]), -1.0
    for k in (2, 3):
        for t in combinations(idx, k):
            r = mec_exact_lower([ps.exact(i) for i in t])
            if r > best_r:
                best, best_r = t, r
    return tuple(sorted(best))
