"""Verifiers of circle certificates: ``circle.MZC``, ``circle.MCC``, ``circle.MIC``.

Each verifier reads a claim (exact numbers; an MZC or MIC centre may be given as offsets
from a data point), checks on the exact input that the claimed zone holds every point,
and proves minimality from the witness subset alone: exhaustive candidate enumeration
(circumcentres, bisector intersections) for the MZC and MIC, the enclosing-circle
optimality condition for the MCC.  The slack on a value is ``1e-12 * min(value, D) +
64 u D`` with ``D`` the data's extent (never the claim's magnitude).  See
``docs/threat_model.md`` for what a verdict guarantees.

Also :func:`zone_width_bounds`, the proved width of the zone about any centre.
"""

from __future__ import annotations

from fractions import Fraction
import math

import numpy as np

from reference._errors import CertificateFormatError, InvalidInputError
from reference.exact.numbers import (exact_number, float_down, float_up, MAX_COORDINATE,
                                     sqrt_bounds, U)
from reference.exact.points import PointSet, validate_points
from reference.verifier.certificate import (Certificate, finite_float, register_verifier,
                                            Verdict, Verification)
from reference.verifier.circle_geometry import (candidate_centres, candidate_distance_lower,
                                                exact_candidate_centre, exact_width_lower,
                                                far_width_lower, mzc_candidate_ids,
                                                strip_width_bounds, subset_intervals,
                                                width_bounds)
from reference.verifier.circle_radial import centre_floats, exact_extremes


#: relative part of the verifier's slack on a zone width
REL_SLACK = 1e-12


#: ulps of the data's diameter allowed between a claim and the proved bound
ABS_SLACK = 64.0


_MAX_EXACT_CANDIDATES = 5000


#: largest essential subset the MZC verifier enumerates (O(s^4) candidates)
MAX_MZC_SUBSET = 60


def slack_of(extent: float, value: float) -> float:
    """The verifier's slack: ``1e-12 * value + 64 u D`` with ``D`` the data's diameter.

    A function of the data (and, relatively, of the value proved), never of where a claim
    puts its centre: a claim cannot widen its own slack.  ``64 u D`` absorbs the rounding
    of a float radius or centre of a feature no larger than the data.
    """
    value = min(max(float(value), 0.0), extent) if math.isfinite(value) else extent
    return REL_SLACK * value + ABS_SLACK * U * extent


def gap_closed(upper: float, lower: float, slack: float) -> bool:
    """``upper - lower <= slack``, decided exactly (a float subtraction could round a gap
    just above the slack down to it).

    Examples
    --------
    >>> gap_closed(1.0, 1.0 - 2.0 ** -53, 2.0 ** -53)
    True
    >>> gap_closed(1.0 + 2.0 ** -52, 2.0 ** -53, 1.0)   # the float gap is 1.0 exactly
    False
    >>> gap_closed(1.0, -math.inf, 1.0)
    False
    """
    if not (math.isfinite(upper) and math.isfinite(lower) and math.isfinite(slack)):
        return False
    return Fraction(upper) - Fraction(lower) <= Fraction(slack)


def closing_target(upper: float, slack: float) -> float:
    """The least float ``t`` with ``upper - t <= slack`` exactly: a lower bound ``>= t``
    closes the gap (:func:`gap_closed`).

    Examples
    --------
    >>> t = closing_target(1.0, 0.1); gap_closed(1.0, t, 0.1), t <= 0.9
    (True, True)
    """
    t = upper - slack
    if math.isfinite(t) and math.isfinite(upper) and math.isfinite(slack):
        while not gap_closed(upper, t, slack):
            t = math.nextafter(t, math.inf)
    return t


def zone_width_bounds(points, center) -> tuple[float, float]:
    """Rigorous bounds on the width of the thinnest annulus about ``center`` holding every
    point: ``W(c) = max_i |p_i - c| - min_i |p_i - c|`` (ISO 12181-1 RONt about a given
    centre), decided on the data exactly as given.

    Use it to grade another program's centre: its zone is never thinner than the
    certified minimum zone's lower bound.

    Parameters
    ----------
    points : array_like, shape (n, 2), or PointSet
    center : pair of float, Fraction or exact ``"p/q"``/decimal strings

    Returns
    -------
    (float, float)
        ``lo <= W(c) <= hi``, within a relative ``2**-110`` of each other before rounding.

    Examples
    --------
    >>> import reference
    >>> reference.zone_width_bounds([[1, 0], [0, 1.1], [-1, 0], [0, -1.1]], (0, 0))
    (0.10000000000000009, 0.10000000000000009)
    """
    ps = validate_points(points, dim=2, min_points=1)
    C = (exact_number(center[0], "center[0]"), exact_number(center[1], "center[1]"))
    if too_far(ps, C, 0.0):
        raise InvalidInputError(f"center: coordinates beyond {MAX_COORDINATE:g} are not supported")
    ext = exact_extremes(ps, C, max_exact=ps.n)
    return ext.width_bounds()


def read_exact_center(claim):
    """The claimed centre as two exact rationals (floats, ints, or ``"p/q"``/decimal
    strings, see :func:`reference.exact.numbers.exact_number`)."""
    c = claim["center"]
    if isinstance(c, (str, bytes)) or len(c) != 2:
        raise CertificateFormatError("certificate center must be a list of 2 numbers")
    return (exact_number(c[0], "center[0]"), exact_number(c[1], "center[1]"))


def check_indices(idx, n, what):
    out = []
    for i in idx:
        if isinstance(i, bool) or not isinstance(i, int) or not 0 <= i < n:
            raise IndexError(f"{what} index {i!r} is not a point index in [0, {n})")
        out.append(i)
    return sorted(set(out))


def contact_mismatch(listed, actual, what):
    listed, actual = set(listed), set(actual)
    if listed - actual:
        i = min(listed - actual)
        return f"listed {what} contact {i} does not lie on the {what} circle"
    if actual - listed:
        i = min(actual - listed)
        return f"point {i} lies on the {what} circle but is not listed as a contact"
    return None


def claimed_width(claim, r_in: Fraction, r_out: Fraction):
    """The width a zone claim asks to be proved minimal: ``r_outer - r_inner`` rounded up,
    or the claim's ``width`` when stated (never less than ``r_outer - r_inner``: else the
    :class:`Verification` refuting it)."""
    w_claim = float_up(r_out - r_in)
    if "width" in claim:
        w_stated = finite_float(claim["width"], "width")
        if Fraction(w_stated) < r_out - r_in:
            return Verification(Verdict.REFUTED,
                                f"the stated width {w_stated!r} is less than r_outer - r_inner")
        w_claim = w_stated
    return w_claim


def zone_holds_points(ext, r_in: Fraction, r_out: Fraction, shape: str):
    """``None`` when the exact extremes ``ext`` (of :func:`exact_extremes` or its 3-D
    analogue) lie in the claimed shell ``r_in <= |p - C| <= r_out``; else the
    :class:`Verification` that ends the check (``shape`` names it: circle, sphere)."""
    if ext is None:
        return Verification(Verdict.UNDECIDED,
                            "the claimed centre is so far from the data that float64 cannot "
                            "separate the points; too many exact evaluations")
    if ext.max_d2 > r_out * r_out:
        return Verification(Verdict.REFUTED,
                            f"point {ext.i_max} lies outside the claimed outer {shape}")
    if ext.min_d2 < r_in * r_in:
        return Verification(Verdict.REFUTED,
                            f"point {ext.i_min} lies inside the claimed inner {shape}")
    return None


@register_verifier("circle.MZC")
def _verify_mzc(cert: Certificate, ps: PointSet) -> Verification:
    """Prove a minimum-zone claim (docs/threat_model.md).

    (a) The exact extremes about the exact claimed centre ``C``: every point lies in the
    claimed annulus, the contacts are exactly the points within the slack of the extreme
    circles, and ``W_P(C)`` is bracketed to 110 bits.  (b) A rigorous lower bound ``L`` on
    the minimum zone of the essential subset ``S`` (every circumcentre, every 2-2 bisector
    crossing, and the minimum strip for the infimum at infinity); ``S`` is a subset of the
    data, so ``L`` bounds the minimum zone of all points.  Certified iff
    ``W_P(C) - L <= slack`` with ``slack = 1e-12 W + 64 u D``, ``D`` the data's diameter:
    the slack depends on the data, never on the claim.
    """
    claim, wit = cert.claim, cert.witness
    n = ps.n
    C = read_exact_center(claim)
    # the radii are exact numbers (floats, or "p/q" text where a float radius would be
    # ulps of a large radius too coarse for the width)
    fr_in = exact_number(claim["r_inner"], "r_inner")
    fr_out = exact_number(claim["r_outer"], "r_outer")
    if not 0 <= fr_in <= fr_out:
        return Verification(Verdict.REFUTED, f"radii must satisfy 0 <= r_inner <= r_outer; "
                                             f"got {claim['r_inner']!r}, {claim['r_outer']!r}")
    subset = check_indices(wit["subset"], n, "subset")
    c_out = check_indices(wit["contacts_outer"], n, "contacts_outer")
    c_in = check_indices(wit["contacts_inner"], n, "contacts_inner")
    far = too_far(ps, C, fr_out)
    if far:
        return Verification(Verdict.UNDECIDED, far)
    D = ps.extent()
    w_claim = claimed_width(claim, fr_in, fr_out)
    if isinstance(w_claim, Verification):
        return w_claim
    # (a) exact extremes about the exact centre
    ext = exact_extremes(ps, C, slack_of(D, min(w_claim, D)))
    bad = zone_holds_points(ext, fr_in, fr_out, "circle")
    if bad is not None:
        return bad
    w_lo, w_hi = w_claim, w_claim
    slack = slack_of(D, w_hi)
    for listed, actual, what in ((c_out, ext.outer, "outer"), (c_in, ext.inner, "inner")):
        bad = contact_mismatch(listed, actual, what)
        if bad:
            return Verification(Verdict.REFUTED, bad, upper_bound=w_hi, slack=slack)
    details = {"subset_size": 0, "points_decided_exactly": ext.n_exact,
               "pattern": f"{len(c_out)}-{len(c_in)}"}
    if ext.max_d2 == ext.min_d2:
        # a zone of width 0 holding every point: nothing is thinner
        return Verification(Verdict.CERTIFIED,
                            f"every one of the {n} points lies exactly on one circle "
                            "(width 0)", lower_bound=0.0, upper_bound=0.0, slack=slack,
                            details=details)
    if w_hi <= slack:
        # every width is >= 0, so nothing is thinner by more than the slack
        return Verification(Verdict.CERTIFIED,
                            f"zone holds all {n} points and is no wider than the slack "
                            f"({w_hi:.3g} <= {slack:.3g})", lower_bound=0.0, upper_bound=w_hi,
                            slack=slack, details=details)
    # (b) lower bound: global optimum of the subset (duplicates removed)
    # any subset of the data gives a lower bound (monotonicity); the contacts need not
    # be in it (ties: every point may be a contact)
    sub = distinct_indices(ps, set(subset))
    details["subset_size"] = len(sub)
    if len(sub) > MAX_MZC_SUBSET:
        return Verification(Verdict.UNDECIDED, f"essential subset too large to enumerate "
                                               f"({len(sub)} > {MAX_MZC_SUBSET} points)",
                            upper_bound=w_hi, slack=slack, details=details)
    lower, info = mzc_lower_bound(ps, sub, C, closing_target(w_hi, slack))
    witness = info.pop("best", None)
    details.update(info)
    if lower is None:
        return Verification(Verdict.UNDECIDED, info.get("why", "lower bound not established"),
                            upper_bound=w_hi, slack=slack, details=details)
    gap = w_hi - lower
    if gap_closed(w_hi, lower, slack):
        return Verification(Verdict.CERTIFIED,
                            f"zone holds all {n} points; no centre gives a thinner zone for the "
                            f"{len(sub)}-point essential subset (gap {gap:.3g} <= slack {slack:.3g})",
                            lower_bound=lower, upper_bound=w_hi, slack=slack, details=details)
    # not proved: refute only with a witness, a zone about another centre that holds every
    # point and is thinner by more than the slack
    if witness is not None and too_far(ps, witness, 0) is None:  # (a far one: no float pass)
        wext = exact_extremes(ps, witness)
        # compared exactly (a float w_lo - slack may round up and refute a true claim)
        if wext is not None and (Fraction(wext.width_bounds()[1])
                                 < Fraction(w_lo) - Fraction(slack)):
            wc = (float(witness[0]), float(witness[1]))
            return Verification(
                Verdict.REFUTED,
                f"a thinner zone exists: about centre {wc!r} every point lies in an annulus "
                f"of width {wext.width_bounds()[1]!r} < {w_lo!r}",
                lower_bound=lower, upper_bound=w_hi, slack=slack, details=details)
    return Verification(Verdict.UNDECIDED,
                        f"the essential subset admits width {lower!r} < {w_hi!r} by more than "
                        f"the slack {slack:.3g}: the subset is not essential or the zone is not "
                        "minimal", lower_bound=lower, upper_bound=w_hi, slack=slack,
                        details=details)


def _lipschitz_lower(ps: PointSet, sub, C, origin, CX, CY):
    """Lower bounds on ``W_S`` at every candidate from the value at the claimed centre:
    ``W_S`` is 2-Lipschitz (its max and min of distances are 1-Lipschitz), so
    ``W_S(v) >= W_S(C) - 2|v - C|``.  Ties (many candidates at one centre: regular polygons,
    lattice circles) are settled this way without exact arithmetic."""
    ext = exact_extremes(ps, C, idx=sub)
    if ext is None:
        return None
    w_c = ext.width_bounds()[0]
    (cx, cy), delta = centre_floats(C)
    # the candidate intervals are relative to origin; so is the centre (rounded, bounded)
    rx, ry = cx - origin[0], cy - origin[1]
    d_rel = delta + U * (abs(rx) + abs(ry)) * (1 + 2 * U)
    with np.errstate(invalid="ignore", over="ignore"):
        ex = np.maximum(np.abs(CX.hi - rx), np.abs(CX.lo - rx))
        ey = np.maximum(np.abs(CY.hi - ry), np.abs(CY.lo - ry))
        rho = ((ex + ey) * (1 + 4 * U) + 2 * d_rel) * (1 + 4 * U)
        bound = np.nextafter(w_c - 2 * rho * (1 + 2 * U), -np.inf)
    bound[~np.isfinite(bound)] = -np.inf
    return bound


def mzc_lower_bound(ps: PointSet, sub, C, target):
    """Rigorous lower bound on ``min_c W_S(c)``: every candidate vertex plus the strip.

    Candidates are bounded in interval arithmetic about a data point (never the claim) and
    by the Lipschitz bound from the claimed centre; those still below ``target`` (they
    would block the proof) are recomputed exactly.  Also returns, in ``info["best"]``, the
    exact centre of the candidate with the smallest upper bound (a possible witness).

    The Lipschitz bound and the far-centre bound (:func:`far_width_lower`) only raise a
    candidate's bound, each taken as the largest of valid bounds, so they serve only a
    candidate below ``target``: when every candidate's interval bound (or ``0``) is at
    least ``target`` they are not computed.  Then every candidate's bound is at most what
    it is with them (a valid bound, the least of fewer valid bounds; the returned lower
    bound is at most the one with them) and at least ``target`` either way, so the same
    candidates (none) are recomputed and ``lower >= target`` holds exactly when it holds
    with them; otherwise the bounds are the ones with them, computed the same way.

    Examples
    --------
    Eight points alternately at radii 1 and 1.01 about the origin (an MZC of width 0.01
    whose centre is a candidate):

    >>> t = np.arange(8) * np.pi / 4
    >>> r = 1 + 0.01 * (np.arange(8) % 2)
    >>> ps = PointSet(np.column_stack([r * np.cos(t), r * np.sin(t)]))
    >>> lower, info = mzc_lower_bound(ps, list(range(8)), (Fraction(0), Fraction(0)), 0.0099)
    >>> 0.0099 <= lower <= 0.01
    True
    """
    origin = (float(ps.values[sub[0], 0]), float(ps.values[sub[0], 1]))
    X, Y = subset_intervals(ps, sub, origin)
    tri, p2 = mzc_candidate_ids(len(sub))
    CX, CY = candidate_centres(X, Y, tri, p2)
    lo, hi = width_bounds(CX, CY, X, Y)
    s_lo, s_hi, _ = strip_width_bounds(X, Y)
    # a width is never negative
    lo = np.maximum(lo, 0.0)
    if not np.all(lo >= target):
        lip = _lipschitz_lower(ps, sub, C, origin, CX, CY)
        if lip is not None:
            lo = np.maximum(lo, lip)
        # a centre far from the subset is nearly a strip
        reach = float(np.nextafter(np.sqrt(np.maximum(X.lo ** 2, X.hi ** 2).max()
                                           + np.maximum(Y.lo ** 2, Y.hi ** 2).max()), np.inf)
                      * (1 + 4 * U))
        lo = np.maximum(lo, far_width_lower(s_lo, reach,
                                            candidate_distance_lower(X, Y, tri, p2)))
    redo = np.flatnonzero(~(lo >= target))
    info = {"candidates": int(lo.size), "candidates_exact": int(redo.size)}
    if redo.size > _MAX_EXACT_CANDIDATES:
        return None, {**info, "why": f"{redo.size} candidates need exact arithmetic "
                                     f"(limit {_MAX_EXACT_CANDIDATES})"}
    pts = [ps.exact(i) for i in sub]
    nt = len(tri)
    best, best_w = None, math.inf
    for k in redo:
        ids = tri[k] if k < nt else p2[k - nt]
        c = exact_candidate_centre(pts, list(ids))
        if c is None:
            lo[k] = np.inf
            continue
        lo[k] = exact_width_lower(pts, c)
        if lo[k] < best_w:
            best, best_w = c, float(lo[k])
    lower = min(float(lo.min()) if lo.size else math.inf, s_lo)
    if best is not None:
        info["best"] = best
    return lower, info


def distinct_indices(ps: PointSet, idx) -> list[int]:
    """The indices ``idx`` with exact duplicates removed (the first of each kept), sorted.
    A repeated point changes no zone; as two points it would only blur the bounds."""
    seen = {}
    for i in sorted(idx):
        seen.setdefault(ps.exact(i), i)
    return sorted(seen.values())


def too_far(ps: PointSet, C, radius):
    """A reason to answer ``undecided`` when a claimed centre or radius is beyond the range
    where the float filters' error bounds hold, else ``None``."""
    if max(abs(C[0]), abs(C[1])) > MAX_COORDINATE or radius > 2 * MAX_COORDINATE:
        return (f"the claimed centre or radius is beyond {MAX_COORDINATE:g}, outside the range "
                "this verifier supports (docs/threat_model.md)")
    return None


def mec_exact_lower(pts) -> float:
    """Float lower bound on the radius of the smallest circle enclosing 2 or 3 exact points."""
    if len(pts) == 2:
        (ax, ay), (bx, by) = pts
        return float_down(sqrt_bounds(((ax - bx) ** 2 + (ay - by) ** 2) / 4)[0])
    a, b, c = pts

    def d2(p, q):
        return (p[0] - q[0]) ** 2 + (p[1] - q[1]) ** 2

    # the triangle is obtuse (or degenerate) iff some angle has a negative dot product
    def dot(o, p, q):
        return (p[0] - o[0]) * (q[0] - o[0]) + (p[1] - o[1]) * (q[1] - o[1])

    cen = exact_candidate_centre([a, b, c], [0, 1, 2])
    if cen is None or dot(a, b, c) < 0 or dot(b, a, c) < 0 or dot(c, a, b) < 0:
        longest = max(d2(a, b), d2(b, c), d2(a, c))
        return float_down(sqrt_bounds(longest / 4)[0])
    return float_down(sqrt_bounds(d2(a, cen))[0])


@register_verifier("circle.MCC")
def _verify_mcc(cert: Certificate, ps: PointSet) -> Verification:
    """Prove a minimum circumscribed circle: every point is inside the claimed circle
    (exact extremes about the exact centre), and the 2 or 3 support points alone need a
    radius within the slack of the claim (their own smallest circle, exactly); since
    ``MCC(S) <= MCC(P)`` for a subset, no smaller circle holds every point."""
    C = read_exact_center(cert.claim)
    r = finite_float(cert.claim["radius"], "radius")
    support = check_indices(cert.witness["support"], ps.n, "support")
    contacts = check_indices(cert.witness["contacts"], ps.n, "contacts")
    if not 2 <= len(support) <= 3:
        return Verification(Verdict.REFUTED, f"an MCC support has 2 or 3 points; got {len(support)}")
    if r < 0:
        return Verification(Verdict.REFUTED, f"the radius must be >= 0; got {r!r}")
    far = too_far(ps, C, r)
    if far:
        return Verification(Verdict.UNDECIDED, far)
    D = ps.extent()
    slack = slack_of(D, r)
    ext = exact_extremes(ps, C, slack)
    if ext is None:
        return Verification(Verdict.UNDECIDED,
                            "the claimed centre is so far from the data that float64 cannot "
                            "separate the points; too many exact evaluations")
    if ext.max_d2 > Fraction(r) ** 2:
        return Verification(Verdict.REFUTED,
                            f"point {ext.i_max} lies outside the claimed circle", slack=slack)
    bad = contact_mismatch(contacts, ext.outer, "circumscribed")
    if bad:
        return Verification(Verdict.REFUTED, bad, slack=slack)
    if not set(support) <= set(contacts):
        return Verification(Verdict.REFUTED, "support points must be contacts")
    lower = mec_exact_lower([ps.exact(i) for i in support])
    details = {"points_decided_exactly": ext.n_exact, "support": list(support)}
    upper = r
    if gap_closed(upper, lower, slack):
        return Verification(Verdict.CERTIFIED,
                            f"circle holds all {ps.n} points; its {len(support)} support points "
                            f"alone need radius >= {lower!r}",
                            lower_bound=lower, upper_bound=upper, slack=slack, details=details)
    return Verification(Verdict.UNDECIDED,
                        f"the support points need only radius {lower!r} < {upper!r} by more "
                        "than the slack: the support does not prove the circle minimal",
                        lower_bound=lower, upper_bound=upper, slack=slack, details=details)
