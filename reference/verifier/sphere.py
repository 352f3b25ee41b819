"""Verifiers of sphere certificates: ``sphere.MZ`` (sphericity), ``sphere.MC`` and
``sphere.MI`` (its proof is in :func:`_verify_mi`).

``sphere.MZ``: two concentric spheres about an exact centre ``C`` with radii ``r_inner <=
r_outer`` (exact numbers: floats, ints or ``"p/q"``/decimal text), the essential subset
``S`` and the contacts.  Certified iff (a) every point lies in the closed shell, decided
exactly, and the listed contacts are exactly the points within the slack of the extreme
spheres; (b) no centre gives ``S`` a thinner shell than ``w - slack``: every candidate
centre of ``S`` (circumcentres of four points, circumaxes of three crossed by the bisector
of two more; the proof that these and the thinnest slab of ``S`` suffice is in
:mod:`reference.verifier.sphere_geometry`) has ``W_S >= w - slack``, and so has the
thinnest slab of ``S`` (the infimum at infinity).  ``S`` is a subset of the data, so
``W_S <= W_P`` everywhere and the bound holds for every point.

``sphere.MC``: a ball about an exact centre holds every point (exactly), and its 2 to 4
support points alone need a ball of radius within the slack of the claim (their own
smallest ball computed in rationals); the smallest ball of a subset is never larger than
that of the whole set.

The slack on a value is ``1e-12 * min(value, D) + 64 u D`` with ``D`` the diagonal of the
data's 3-D bounding box, never the claim's magnitude (:func:`reference.verifier.circle.
slack_of`).  ``undecided`` is answered for subsets beyond :data:`MAX_MZ_SUBSET` points,
for more than :data:`MAX_EXACT_CANDIDATES` candidates needing rationals, and for claims
beyond ``1e150``.
"""

from __future__ import annotations

from fractions import Fraction
import math

import numpy as np

from reference._errors import CertificateFormatError, InvalidInputError
from reference.exact.numbers import (exact_number, exact_text, float_down, float_up,
                                     MAX_COORDINATE, sqdist_error_bound, sqrt_bounds, TINY, U)
from reference.exact.points import PointSet, validate_points
from reference.verifier.certificate import (Certificate, register_verifier, Verdict,
                                            Verification)
from reference.verifier.circle import (check_indices, claimed_width, distinct_indices, slack_of,
                                       zone_holds_points)
from reference.verifier.flat_geometry import lower_bound_check
from reference.verifier.sphere_geometry import (boundary_candidates, candidate_centres3,
                                                centre_distance_upper, exact_candidate3,
                                                exact_d2, exact_width_lower3, extent3,
                                                extremes3, mz_candidate_count,
                                                mz_candidate_rows, nearest_upper3,
                                                smallest_ball_sq, subset_intervals3,
                                                width_lower3)
from reference.verifier.sphere_hull import exact_in_hull3, hull_problem


#: largest essential subset the MZ verifier enumerates (``O(s^5)`` candidates)
MAX_MZ_SUBSET = 24


#: most candidate centres the MZ verifier recomputes in rational arithmetic
MAX_EXACT_CANDIDATES = 5000


#: largest subset the MI verifier enumerates (``O(s^4)`` interior candidates)
MAX_MI_SUBSET = 40


#: most boundary candidates (on hull triangles not inside one ball ``B(s, r + slack)``) the
#: MI verifier evaluates in rational arithmetic
MAX_MI_BOUNDARY_CANDIDATES = 20_000


def read_center3(claim):
    """The claimed centre as three exact rationals."""
    c = claim["center"]
    if isinstance(c, (str, bytes)) or len(c) != 3:
        raise CertificateFormatError("certificate center must be a list of 3 numbers")
    return tuple(exact_number(c[k], f"center[{k}]") for k in range(3))


def _too_far(C, radius):
    if max(abs(c) for c in C) > MAX_COORDINATE or radius > 2 * MAX_COORDINATE:
        return (f"the claimed centre or radius is beyond {MAX_COORDINATE:g}, outside the range "
                "this verifier supports (docs/threat_model.md)")
    return None


def _mismatch(listed, actual, what):
    listed, actual = set(listed), set(actual)
    if listed - actual:
        return f"listed {what} contact {min(listed - actual)} does not lie on the {what} sphere"
    if actual - listed:
        return (f"point {min(actual - listed)} lies on the {what} sphere but is not listed as "
                "a contact")
    return None


def _not_3d(ps: PointSet):
    if ps.dim != 3:
        return Verification(Verdict.REFUTED,
                            f"a sphere certificate is about 3-D points; got {ps.dim}-D data")
    return None


def sphere_zone_width_bounds(points, center) -> tuple[float, float]:
    """Rigorous bounds on the width of the thinnest spherical shell about ``center``
    holding every point: ``W(c) = max_i |p_i - c| - min_i |p_i - c|`` (ISO 12181-style
    sphericity about a given centre), decided on the data exactly as given.

    Parameters
    ----------
    points : array_like, shape (n, 3), or PointSet
    center : three floats, Fractions or exact ``"p/q"``/decimal strings

    Returns
    -------
    (float, float)
        ``lo <= W(c) <= hi``.

    Examples
    --------
    >>> sphere_zone_width_bounds([[1, 0, 0], [0, 1.5, 0], [0, 0, -1], [0, 0, 1]], (0, 0, 0))
    (0.5, 0.5)
    """
    ps = validate_points(points, dim=3, min_points=1)
    C = tuple(exact_number(center[k], f"center[{k}]") for k in range(3))
    if _too_far(C, 0.0):
        raise InvalidInputError(f"center: coordinates beyond {MAX_COORDINATE:g} are not supported")
    return extremes3(ps, C, max_exact=ps.n).width_bounds()


@register_verifier("sphere.MZ")
def _verify_mz(cert: Certificate, ps: PointSet) -> Verification:
    """Prove a minimum-zone sphere claim (module docstring)."""
    bad = _not_3d(ps)
    if bad:
        return bad
    claim, wit = cert.claim, cert.witness
    n = ps.n
    C = read_center3(claim)
    r_in = exact_number(claim["r_inner"], "r_inner")
    r_out = exact_number(claim["r_outer"], "r_outer")
    if not 0 <= r_in <= r_out:
        return Verification(Verdict.REFUTED, f"radii must satisfy 0 <= r_inner <= r_outer; "
                                             f"got {claim['r_inner']!r}, {claim['r_outer']!r}")
    subset = check_indices(wit["subset"], n, "subset")
    c_out = check_indices(wit["contacts_outer"], n, "contacts_outer")
    c_in = check_indices(wit["contacts_inner"], n, "contacts_inner")
    far = _too_far(C, r_out)
    if far:
        return Verification(Verdict.UNDECIDED, far)
    D = extent3(ps)
    w_claim = claimed_width(claim, r_in, r_out)
    if isinstance(w_claim, Verification):
        return w_claim
    ext = extremes3(ps, C, slack_of(D, min(w_claim, D)))
    bad = zone_holds_points(ext, r_in, r_out, "sphere")
    if bad is not None:
        return bad
    slack = slack_of(D, w_claim)
    for listed, actual, what in ((c_out, ext.outer, "outer"), (c_in, ext.inner, "inner")):
        bad = _mismatch(listed, actual, what)
        if bad:
            return Verification(Verdict.REFUTED, bad, upper_bound=w_claim, slack=slack)
    details = {"subset_size": 0, "points_decided_exactly": ext.n_exact,
               "pattern": f"{len(c_out)}-{len(c_in)}"}
    if w_claim <= slack:
        # every width is >= 0, so nothing is thinner by more than the slack
        return Verification(Verdict.CERTIFIED,
                            f"zone holds all {n} points and is no wider than the slack "
                            f"({w_claim:.3g} <= {slack:.3g})", lower_bound=0.0,
                            upper_bound=w_claim, slack=slack, details=details)
    sub = distinct_indices(ps, set(subset))
    details["subset_size"] = len(sub)
    if len(sub) > MAX_MZ_SUBSET:
        return Verification(Verdict.UNDECIDED, f"essential subset too large to enumerate "
                                               f"({len(sub)} > {MAX_MZ_SUBSET} points)",
                            upper_bound=w_claim, slack=slack, details=details)
    target = float_down(Fraction(w_claim) - Fraction(slack))
    lower, info = mz_lower_bound(ps, sub, C, target)
    best = info.pop("best", None)
    details.update(info)
    if lower is not None and lower >= target:
        return Verification(Verdict.CERTIFIED,
                            f"zone holds all {n} points; no centre gives a thinner zone for the "
                            f"{len(sub)}-point essential subset (every candidate and the "
                            f"thinnest slab >= {target!r})", lower_bound=target,
                            upper_bound=w_claim, slack=slack, details=details)
    if best is not None and _too_far(best, 0) is None:  # (a far one: no float pass)
        wext = extremes3(ps, best)
        if wext is not None and wext.width_bounds()[1] < target:
            wc = tuple(float(c) for c in best)
            return Verification(
                Verdict.REFUTED,
                f"a thinner zone exists: about centre {wc!r} every point lies in a shell of "
                f"width {wext.width_bounds()[1]!r} < {w_claim!r}", lower_bound=lower,
                upper_bound=w_claim, slack=slack, details=details)
    why = info.get("why") or (f"the essential subset admits width {lower!r} < {w_claim!r} by "
                              "more than the slack: the subset is not essential or the zone "
                              "is not minimal")
    return Verification(Verdict.UNDECIDED, why, lower_bound=lower, upper_bound=w_claim,
                        slack=slack, details=details)


def mz_lower_bound(ps: PointSet, sub, C, target: float):
    """Prove ``W_S(c) >= target`` for every candidate centre of ``S = sub`` and for the
    thinnest slab of ``S``.

    Returns ``(lower, info)``: ``lower`` a float lower bound on ``inf W_S`` when it is
    ``>= target`` (the proof succeeded), else the smallest bound found (or ``None`` with
    ``info["why"]``).  Candidates are enclosed in interval arithmetic relative to a data
    point, bounded also by ``W_S(v) >= W_S(C) - 2 |v - C|`` (both extremes of distance are
    1-Lipschitz), and those still below ``target`` are recomputed exactly, up to
    :data:`MAX_EXACT_CANDIDATES`.  ``info["best"]`` is the exact candidate with the
    smallest width found, a possible witness of a thinner zone.
    """
    s = len(sub)
    info = {"candidates": mz_candidate_count(s), "candidates_exact": 0}
    lower = math.inf
    if s >= 4:
        origin = tuple(float(t) for t in ps.values[sub[0]])
        X = subset_intervals3(ps, sub, origin)
        rows = mz_candidate_rows(s)
        V = candidate_centres3(X, rows)
        lo = width_lower3(V, X)
        ext_c = extremes3(ps, C, idx=sub)
        if ext_c is not None:
            w_c = ext_c.width_bounds()[0]
            with np.errstate(over="ignore", invalid="ignore"):
                lip = np.nextafter(w_c - 2.0 * centre_distance_upper(V, C, origin), -np.inf)
            lip[~np.isfinite(lip)] = -np.inf
            lo = np.maximum(lo, lip)
        lo = np.maximum(lo, 0.0)
        redo = np.flatnonzero(~(lo >= target))
        info["candidates_exact"] = int(redo.size)
        if redo.size > MAX_EXACT_CANDIDATES:
            return None, {**info, "why": f"{redo.size} candidates need exact arithmetic "
                                         f"(limit {MAX_EXACT_CANDIDATES})"}
        pts = [ps.exact(i) for i in sub]
        best, best_w = None, math.inf
        for k in redo:
            c = exact_candidate3(pts, [int(t) for t in rows[k]])
            if c is None:
                lo[k] = math.inf  # the three planes do not meet in a point: no candidate
                continue
            lo[k] = exact_width_lower3(pts, c)
            if lo[k] < best_w:
                best, best_w = c, float(lo[k])
        if best is not None:
            info["best"] = best
        lower = float(lo.min()) if lo.size else math.inf
    # the infimum at infinity: the thinnest slab of S (plane minimum-zone candidates)
    if target > 0:
        status, sinfo = lower_bound_check(ps, sub, Fraction(target) ** 2)
        info["slab_candidates"] = sinfo.get("candidates", 0)
        if status != "ok":
            why = sinfo.get("why", "the subset's thinnest slab is thinner than the claimed "
                                   "zone (the minimum may lie at infinity: a plane)")
            # "thinner": a slab of S is thinner than target, so inf W_S < target may hold
            # at infinity; no lower bound >= target is proved either way
            return None, {**info, "why": why}
        lower = min(lower, target)
    return lower, info


@register_verifier("sphere.MC")
def _verify_mc(cert: Certificate, ps: PointSet) -> Verification:
    """Prove a minimum circumscribed sphere claim (module docstring)."""
    bad = _not_3d(ps)
    if bad:
        return bad
    C = read_center3(cert.claim)
    r = exact_number(cert.claim["radius"], "radius")
    support = check_indices(cert.witness["support"], ps.n, "support")
    contacts = check_indices(cert.witness["contacts"], ps.n, "contacts")
    support = distinct_indices(ps, support)
    if not 2 <= len(support) <= 4:
        return Verification(Verdict.REFUTED,
                            f"an MC support has 2 to 4 distinct points; got {len(support)}")
    if r < 0:
        return Verification(Verdict.REFUTED, f"the radius must be >= 0; got {float(r)!r}")
    far = _too_far(C, r)
    if far:
        return Verification(Verdict.UNDECIDED, far)
    D = extent3(ps)
    r_up = float_up(r)
    slack = slack_of(D, r_up)
    ext = extremes3(ps, C, slack)
    if ext is None:
        return Verification(Verdict.UNDECIDED,
                            "the claimed centre is so far from the data that float64 cannot "
                            "separate the points; too many exact evaluations")
    if ext.max_d2 > r * r:
        return Verification(Verdict.REFUTED,
                            f"point {ext.i_max} lies outside the claimed sphere", slack=slack)
    bad = _mismatch(contacts, ext.outer, "circumscribed")
    if bad:
        return Verification(Verdict.REFUTED, bad, slack=slack)
    if not set(support) <= set(contacts):
        return Verification(Verdict.REFUTED, "support points must be contacts")
    r2 = smallest_ball_sq([ps.exact(i) for i in support])
    lower = float_down(sqrt_bounds(r2)[0])
    details = {"points_decided_exactly": ext.n_exact, "support": list(support)}
    if Fraction(r_up) - Fraction(lower) <= Fraction(slack):
        return Verification(Verdict.CERTIFIED,
                            f"sphere holds all {ps.n} points; its {len(support)} support points "
                            f"alone need radius >= {lower!r}", lower_bound=lower,
                            upper_bound=r_up, slack=slack, details=details)
    return Verification(Verdict.UNDECIDED,
                        f"the support points need only radius {lower!r} < {r_up!r} by more "
                        "than the slack: the support does not prove the sphere minimal",
                        lower_bound=lower, upper_bound=r_up, slack=slack, details=details)


def _within(ps: PointSet, rows, cols, rho2: Fraction) -> np.ndarray:
    """``|p_i - p_j|^2 <= rho2`` for ``i`` in ``rows``, ``j`` in ``cols`` (boolean matrix):
    floats with the bound of ``sqdist_error_bound`` (both points carry the representation
    error), the undecided pairs in rationals."""
    v = ps.values
    a, b = v[np.asarray(rows)], v[np.asarray(cols)]
    d = a[:, None, :] - b[None, :, :]
    d2 = np.einsum("ijk,ijk->ij", d, d)
    m = np.abs(d).reshape(-1, 3).max(axis=0) * (1 + 4 * U)
    e = sqdist_error_bound(m[0], m[1], 2 * ps.representation_error(), m[2]) + TINY
    lo2, hi2 = float_down(rho2), float_up(rho2)
    out = d2 + e < lo2
    for i, j in np.argwhere(~out & ~(d2 - e > hi2)):
        out[i, j] = exact_d2(ps.exact(int(rows[i])), ps.exact(int(cols[j]))) <= rho2
    return out


def _near(pts, X, rho2: Fraction) -> bool:
    """Is some exact point of ``pts`` within ``sqrt(rho2)`` of ``X`` (``N_S(X) <= rho``)?"""
    return any(exact_d2(p, X) <= rho2 for p in pts)


@register_verifier("sphere.MI")
def _verify_mi(cert: Certificate, ps: PointSet) -> Verification:
    """Prove a maximum inscribed sphere claim: the largest ball empty of points with its
    centre in the convex hull ``K`` (docs/spheres.md).

    (a) The listed triangles are the boundary of ``K``
    (:func:`reference.verifier.sphere_geometry.hull_problem`) and the centre is in ``K``;
    (b) no point is strictly inside the ball, the contacts are the points within the slack
    of it; (c) with ``N_S(x) = min_S |x - s|`` and ``rho = r + slack``: ``N_S <= rho`` on
    ``K``.  ``N_S = |x - s|`` on the Voronoi cell ``V_s`` of ``s``, a convex function, so
    its maximum on the polytope ``V_s`` cap ``K`` is at a vertex ``x``.  Inside ``K`` that
    vertex is where three independent bisectors of ``s`` meet: the circumcentre of four
    points of ``S``.  On the boundary, ``x`` lies in a listed triangle ``f`` and is a vertex
    of the polygon ``V_s`` cap ``f``: a vertex of ``f``, an edge of ``f`` crossing a
    bisector plane, or a circumaxis of three points of ``S`` crossing the plane of ``f``
    inside it (:func:`~reference.verifier.sphere_geometry.boundary_candidates`); a triangle
    whose three vertices are within ``rho`` of one ``s`` lies in that ball and needs no
    candidates.  Since ``N_P <= N_S``, no empty ball centred in ``K`` has a radius above
    ``rho``.
    """
    bad = _not_3d(ps)
    if bad:
        return bad
    n = ps.n
    C = read_center3(cert.claim)
    r = exact_number(cert.claim["radius"], "radius")
    hull = cert.witness["hull"]
    for t in hull:
        if isinstance(t, (str, bytes)) or len(t) != 3:
            raise IndexError("hull facets must be triples of point indices")
        for i in t:
            if isinstance(i, bool) or not isinstance(i, int) or not 0 <= i < n:
                raise IndexError(f"hull index {i!r} is not a point index in [0, {n})")
    tris = np.asarray([list(t) for t in hull], dtype=np.intp).reshape(-1, 3)
    subset = check_indices(cert.witness["subset"], n, "subset")
    contacts = check_indices(cert.witness["contacts"], n, "contacts")
    if r < 0:
        return Verification(Verdict.REFUTED, f"the radius must be >= 0; got {float(r)!r}")
    far = _too_far(C, r)
    if far:
        return Verification(Verdict.UNDECIDED, far)
    why = hull_problem(ps, tris)
    if why:
        verdict = Verdict.UNDECIDED if why.startswith("too many") else Verdict.REFUTED
        return Verification(verdict, f"the listed hull is not the convex hull: {why}")
    if not exact_in_hull3(ps, tris, C):
        return Verification(Verdict.REFUTED, "the claimed centre is outside the convex hull")
    D = extent3(ps)
    r_up = float_up(r)
    slack = slack_of(D, r_up)
    ext = extremes3(ps, C, slack)
    if ext is None:
        return Verification(Verdict.UNDECIDED, "too many exact evaluations about the centre")
    if ext.min_d2 < r * r:
        return Verification(Verdict.REFUTED, f"point {ext.i_min} lies inside the claimed sphere",
                            slack=slack)
    bad = _mismatch(contacts, ext.inner, "inscribed")
    if bad:
        return Verification(Verdict.REFUTED, bad, slack=slack)
    sub = distinct_indices(ps, set(subset))
    details = {"subset_size": len(sub), "hull_facets": int(len(tris)),
               "points_decided_exactly": ext.n_exact}
    if not 4 <= len(sub) <= MAX_MI_SUBSET:
        return Verification(Verdict.UNDECIDED, f"the subset must have 4 to {MAX_MI_SUBSET} "
                                               f"distinct points; got {len(sub)}",
                            lower_bound=float_down(r), slack=slack, details=details)
    rhoF = Fraction(r) + Fraction(slack)  # exactly the claim plus the slack (not r rounded up)
    rho2 = rhoF * rhoF
    pts = [ps.exact(i) for i in sub]

    def blocked(X, where):
        # N_S(X) > rho at X in K: a refutation if no point at all is within rho of X
        wext = extremes3(ps, X)
        details["blocking_centre"] = [exact_text(t) for t in X]
        if wext is not None and wext.min_d2 > rho2:
            return Verification(Verdict.REFUTED, f"a larger empty ball exists: centre "
                                f"{tuple(float(t) for t in X)!r} in the hull, no point within "
                                f"{float(rhoF)!r}", lower_bound=float_down(r), slack=slack,
                                details=details)
        return Verification(Verdict.UNDECIDED, f"the subset leaves an empty ball larger than "
                            f"the claim centred in the hull ({where}); the subset is too small "
                            "to prove the claim", lower_bound=float_down(r), slack=slack,
                            details=details)

    # (c1) interior: circumcentres of four points of S
    s = len(sub)
    rows = mz_candidate_rows(s)[:math.comb(s, 4)]
    origin = tuple(float(t) for t in ps.values[sub[0]])
    X = subset_intervals3(ps, sub, origin)
    nhi = nearest_upper3(candidate_centres3(X, rows), X)
    redo = np.flatnonzero(~(nhi <= float_down(rhoF)))
    details["candidates"], details["candidates_exact"] = int(rows.shape[0]), int(redo.size)
    if redo.size > MAX_EXACT_CANDIDATES:
        return Verification(Verdict.UNDECIDED, f"{redo.size} candidates need exact arithmetic "
                                               f"(limit {MAX_EXACT_CANDIDATES})",
                            lower_bound=float_down(r), slack=slack, details=details)
    for k in redo:
        Xc = exact_candidate3(pts, [int(t) for t in rows[k]])
        if Xc is None or _near(pts, Xc, rho2) or not exact_in_hull3(ps, tris, Xc):
            continue
        return blocked(Xc, "a Voronoi vertex of the subset")
    # (c2) boundary: triangles not inside one ball B(s, rho), by their candidates
    hv = sorted({int(i) for i in tris.ravel()})
    pos = {i: t for t, i in enumerate(hv)}
    inside = _within(ps, hv, sub, rho2)
    ti = np.vectorize(pos.__getitem__)(tris)
    covered = np.any(inside[ti[:, 0]] & inside[ti[:, 1]] & inside[ti[:, 2]], axis=1)
    open_f = np.flatnonzero(~covered)
    details["open_facets"] = int(open_f.size)
    work = int(open_f.size) * (math.comb(s, 3) + 3 * math.comb(s, 2) + 3)
    if work > MAX_MI_BOUNDARY_CANDIDATES:
        return Verification(Verdict.UNDECIDED, f"{open_f.size} hull triangles are not inside "
                                               f"one ball of the subset: {work} boundary "
                                               f"candidates (limit {MAX_MI_BOUNDARY_CANDIDATES})",
                            lower_bound=float_down(r), slack=slack, details=details)
    for f in open_f:
        tri = [ps.exact(int(i)) for i in tris[f]]
        for Xc in boundary_candidates(pts, tri):
            if not _near(pts, Xc, rho2):
                return blocked(Xc, f"on hull facet {tuple(int(i) for i in tris[f])}")
    return Verification(Verdict.CERTIFIED,
                        f"no point inside the sphere; centre in the hull; every centre in the "
                        f"hull has an empty ball of radius <= {float(rhoF)!r}",
                        lower_bound=float_down(r), upper_bound=float_up(rhoF), slack=slack,
                        details=details)
