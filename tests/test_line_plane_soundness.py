"""Soundness of the line, plane and 3-D line verifiers against forged certificates and
degenerate data, each checked against an exact brute force (docs/lines_planes.md).

The rule tested: a ``certified`` verdict is a proof.  No certificate, however forged, whose
claimed width differs from the true minimum (computed here in ``fractions.Fraction`` by
brute force) by more than the verifier's stated relative tolerance is certified; a forged
certificate is refuted only with a proof, otherwise it is undecided, or a format error.
"""

from __future__ import annotations

import itertools
import math
import time
from decimal import Decimal
from fractions import Fraction

import numpy as np
import pytest

import reference
from reference import (Certificate, CertificateFormatError, InvalidInputError, PointSet,
                       Verdict, minimum_zone_line, minimum_zone_plane, verify)

REL = 4 * 2.0**-53  # the verifiers' CLAIM_REL: a claimed float width rounds the exact one


# ------------------------------------------------------------------ exact brute force

def exact_points(p):
    return [tuple(Fraction(c) if not isinstance(c, str) else Fraction(Decimal(c)) for c in row)
            for row in p]


def range2(N, P):
    vals = [sum(a * b for a, b in zip(N, x)) for x in P]
    return max(vals) - min(vals)


def brute_strip2(p):
    """Least squared strip width of 2-D points: over every pair (i, j), the range of the
    orthogonal distances to the line through i and j (Houle & Toussaint)."""
    P = exact_points(p)
    best = None
    for a, b in itertools.combinations(P, 2):
        N = (a[1] - b[1], b[0] - a[0])
        nn = N[0] ** 2 + N[1] ** 2
        if nn == 0:
            continue
        w2 = range2(N, P) ** 2 / nn
        best = w2 if best is None or w2 < best else best
    return Fraction(0) if best is None else best


def brute_slab3(p):
    """Least squared slab width of 3-D points: over the normals of every triple
    (facet-vertex) and of every two pairs (edge-edge, ``(b - a) x (d - c)``)."""
    P = exact_points(p)

    def cross(u, v):
        return (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])

    def sub(u, v):
        return tuple(x - y for x, y in zip(u, v))

    best = None
    normals = [cross(sub(b, a), sub(c, a)) for a, b, c in itertools.combinations(P, 3)]
    for a, b, c, d in itertools.combinations(P, 4):
        for (p1, p2), (p3, p4) in (((a, b), (c, d)), ((a, c), (b, d)), ((a, d), (b, c))):
            normals.append(cross(sub(p2, p1), sub(p4, p3)))
    for N in normals:
        nn = sum(x * x for x in N)
        if nn == 0:
            continue
        w2 = range2(N, P) ** 2 / nn
        best = w2 if best is None or w2 < best else best
    return Fraction(0) if best is None else best


def brute_height_line(p, axis=1):
    """Least height along ``axis`` of a 2-D zone: the LP optimum is at a slope through two
    points."""
    P = exact_points(p)
    o = 1 - axis
    best = None
    for a, b in itertools.combinations(P, 2):
        if a[o] == b[o]:
            continue
        s = (b[axis] - a[axis]) / (b[o] - a[o])
        r = [x[axis] - s * x[o] for x in P]
        h = max(r) - min(r)
        best = h if best is None or h < best else best
    return best


def brute_height_plane(p, axis=2):
    """Least height along ``axis`` of a 3-D zone: ``h(s) = max r - min r`` with residuals
    ``r = x_axis - s . t`` is convex and piecewise linear in the slopes ``s``; its minimum
    is at a vertex of the arrangement of the planes ``r_i(s) = r_j(s)``, the solution of two
    such equations (two pairs of points with equal residuals)."""
    P = exact_points(p)
    o = [j for j in range(3) if j != axis]
    eqs = [((a[o[0]] - b[o[0]], a[o[1]] - b[o[1]]), a[axis] - b[axis])
           for a, b in itertools.combinations(P, 2)]
    best = None
    for (u, cu), (v, cv) in itertools.combinations(eqs, 2):
        det = u[0] * v[1] - u[1] * v[0]
        if det == 0:
            continue
        s0 = (cu * v[1] - u[1] * cv) / det
        s1 = (u[0] * cv - cu * v[0]) / det
        r = [x[axis] - s0 * x[o[0]] - s1 * x[o[1]] for x in P]
        h = max(r) - min(r)
        best = h if best is None or h < best else best
    return best


def sqrt_f(q):
    return math.sqrt(float(q)) if q >= 0 else float("nan")


# ------------------------------------------------------------------ mutations

def mutate(cert, path, value):
    d = cert.to_dict()
    part, key = path
    if value is DELETE:
        d[part].pop(key, None)
    else:
        d[part][key] = value
    return d


DELETE = object()


def perpendicular_mutations(cert, n):
    c = cert.claim
    w = c["width"]
    nrm = list(c["normal"])
    pt = list(c["point"])
    cont = list(c["contacts"])
    wit = cert.witness
    sub = list(wit["subset"])
    dim = len(nrm)
    out = []
    for f in (1 - 1e-3, 1 - 1e-9, 1 - 1e-15, 1 + 1e-15, 1 + 1e-9, 1 + 1e-3, 2.0, 0.5):
        out.append((("claim", "width"), w * f))
    out += [(("claim", "width"), v) for v in (0.0, 0, 1e308, 1e-308, 5e-324, 10**400, -w,
                                             float("inf"), "1/0", "nan", True, "1" * 5000,
                                             str(w), "1e999",
                                             # above the largest float, below 2**1024: float()
                                             # of them overflows (were an OverflowError)
                                             "1.7976931348623159e308", 2**1024 - 2**970)]
    for eps in (1e-15, 1e-9, 1e-3):
        t = list(nrm)
        t[0] += eps
        out.append((("claim", "normal"), t))
    out += [(("claim", "normal"), [x * 1e300 for x in nrm]),
            (("claim", "normal"), [x * 1e-300 for x in nrm]),
            (("claim", "normal"), [0] * dim), (("claim", "normal"), nrm[:1]),
            (("claim", "normal"), [-x for x in nrm]), (("claim", "normal"), [10**400] * dim)]
    # the point: moved along the line/plane far away, off it, huge, absolute vs origin
    direction = [nrm[1], -nrm[0]] + [0.0] * (dim - 2)
    for far in (1e16, 1e100, 1e300):
        out.append((("claim", "point"), [pt[j] + far * direction[j] for j in range(dim)]))
    out += [(("claim", "point"), [pt[0] + 1e-6] + pt[1:]),
            (("claim", "point"), [10**400] * dim), (("claim", "point"), ["1/3"] * dim),
            (("claim", "point"), ["-1.7976931348623159e308"] * dim),
            (("claim", "origin"), DELETE), (("claim", "origin"), n), (("claim", "origin"), -1),
            (("claim", "origin"), 0), (("claim", "origin"), True)]
    # contacts: permuted, duplicated, dropped, all points, none
    out += [(("claim", "contacts"), cont[::-1]), (("claim", "contacts"), cont + cont[:1]),
            (("claim", "contacts"), cont[1:]), (("claim", "contacts"), list(range(n))),
            (("claim", "contacts"), []), (("claim", "contacts"), [n]),
            (("claim", "contacts"), list(range(n)) * 3)]
    # witness
    nf = list(wit["normal_from"])
    out += [(("witness", "normal_from"), nf[::-1]), (("witness", "normal_from"), nf[:1] * len(nf)),
            (("witness", "normal_from"), [0, 1, 2, 3][:len(nf)]),
            (("witness", "normal_from"), nf + nf),
            (("witness", "low"), wit["high"]), (("witness", "high"), wit["low"]),
            (("witness", "subset"), []), (("witness", "subset"), list(range(n))),
            (("witness", "subset"), sub + sub), (("witness", "subset"), sub[::-1]),
            (("witness", "subset"), [0] * 10**6)]
    return out


def check_verdict(doc, pts, true_w2, what):
    """Verify a (possibly forged) certificate document; the verdict must be sound."""
    try:
        ver = verify(doc, pts)
    except CertificateFormatError:
        return "format"
    w = doc["claim"].get("width", doc["claim"].get("height"))
    if ver.verdict is Verdict.CERTIFIED:
        wq = Fraction(w)
        tw = Fraction(sqrt_f(true_w2)) if what == "width" else true_w2
        # the exact comparison on squares, with the stated relative tolerance
        if what == "width":
            assert wq * wq <= true_w2 * (1 + 3 * Fraction(REL)), (doc, ver)
            assert wq * wq >= true_w2 * (1 - 3 * Fraction(REL)), (doc, ver)
        else:
            assert abs(wq - tw) <= Fraction(REL) * 2 * tw, (doc, ver)
    if ver.verdict is Verdict.REFUTED:
        assert any(s in ver.reason for s in (
            "outside the claimed", "thinner zone", "below the proved", "contact",
            "not the farthest", "exceeds")), ver.reason
    return ver.verdict.value


def small_line(seed, n=9):
    rng = np.random.default_rng(seed)
    t = rng.uniform(0, 10, n)
    return np.c_[t, 0.3 * t + 0.1 * rng.standard_normal(n)]


def small_plane(seed, n=8):
    rng = np.random.default_rng(seed)
    xy = rng.uniform(0, 10, (n, 2))
    return np.c_[xy, 0.2 * xy[:, 0] - 0.1 * xy[:, 1] + 0.1 * rng.standard_normal(n)]


@pytest.mark.parametrize("offset", [0.0, 1e2, 1e9])
@pytest.mark.parametrize("seed", [0, 1])
def test_forged_line_certificates(seed, offset):
    p = small_line(seed) + offset
    true_w2 = brute_strip2(p)
    res = minimum_zone_line(p)
    assert res.certified
    assert res.straightness == pytest.approx(math.sqrt(true_w2), rel=1e-15)
    seen = set()
    for path, value in perpendicular_mutations(res.certificate, len(p)):
        seen.add(check_verdict(mutate(res.certificate, path, value), p, true_w2, "width"))
    assert {"format", "refuted", "undecided", "certified"} <= seen


@pytest.mark.parametrize("offset", [0.0, 1e5])
def test_forged_plane_certificates(offset):
    p = small_plane(3) + offset
    true_w2 = brute_slab3(p)
    res = minimum_zone_plane(p)
    assert res.certified
    assert res.flatness == pytest.approx(math.sqrt(true_w2), rel=1e-15)
    for path, value in perpendicular_mutations(res.certificate, len(p)):
        check_verdict(mutate(res.certificate, path, value), p, true_w2, "width")


def fixed_mutations(cert, n, dim):
    c = cert.claim
    h = c["height"]
    sl = list(c["slopes"])
    off = list(c["offsets"])
    up, dn = list(cert.witness["upper"]), list(cert.witness["lower"])
    out = [(("claim", "height"), h * f) for f in (1 - 1e-9, 1 + 1e-9, 0.5, 2.0)]
    out += [(("claim", "height"), v) for v in (0.0, 1e308, 10**400, "nan", -h)]
    out += [(("claim", "slopes"), [s * (1 + 1e-9) + 1e-12 for s in sl]),
            (("claim", "slopes"), [1e300] * len(sl)), (("claim", "slopes"), [10**400] * len(sl)),
            (("claim", "offsets"), [off[0] - 1e-6, off[1]]),
            (("claim", "offsets"), [off[0], off[1] + 1.0]),
            (("claim", "offsets"), [-1e308, 1e308]), (("claim", "origin"), DELETE),
            (("claim", "origin"), (c["origin"] + 1) % n), (("claim", "axis"), dim),
            (("claim", "axis"), 1.0), (("claim", "contacts"), list(range(n))),
            (("claim", "contacts"), list(c["contacts"]) * 2),
            (("witness", "upper"), up[::-1]), (("witness", "lower"), dn[::-1]),
            (("witness", "upper"), dn), (("witness", "lower"), up),
            (("witness", "upper"), up + up), (("witness", "upper"), [0] * 10**6)]
    return out


def test_forged_fixed_certificates():
    for p, dim, brute in ((small_line(4) + 1e6, 2, brute_height_line),
                          (small_plane(5) + 1e6, 3, brute_height_plane)):
        axis = dim - 1
        true_h = brute(p, axis)
        res = (minimum_zone_line if dim == 2 else minimum_zone_plane)(
            p, direction="yz"[dim - 2])
        assert res.certified and res.form_error == pytest.approx(float(true_h), rel=1e-15)
        for path, value in fixed_mutations(res.certificate, len(p), dim):
            check_verdict(mutate(res.certificate, path, value), p, true_h, "height")


def test_non_optimal_zone_claims_are_never_certified():
    # every strip through a pair of points that holds all the points, claimed with an
    # honest witness of its own: certified exactly when it is a minimum
    p = small_line(6, n=7)
    P = exact_points(p)
    true_w2 = brute_strip2(p)
    ps = PointSet(p)
    for i, j in itertools.permutations(range(len(p)), 2):
        N = (P[i][1] - P[j][1], P[j][0] - P[i][0])
        vals = [N[0] * x[0] + N[1] * x[1] for x in P]
        lo_i, hi_i = int(np.argmin(vals)), int(np.argmax(vals))
        nn = N[0] ** 2 + N[1] ** 2
        w2 = (vals[hi_i] - vals[lo_i]) ** 2 / nn
        nf = np.array([float(N[0]), float(N[1])])
        nf /= np.linalg.norm(nf)
        mid = (vals[hi_i] + vals[lo_i]) / 2
        Pm = [P[lo_i][k] + (mid - vals[lo_i]) * N[k] / nn for k in range(2)]
        cont = sorted(k for k, v in enumerate(vals) if v in (vals[lo_i], vals[hi_i]))
        cert = Certificate("line.MZ", len(p), ps.sha256(),
                           {"width": math.sqrt(w2), "normal": list(nf), "origin": lo_i,
                            "point": [float(Pm[k] - P[lo_i][k]) for k in range(2)],
                            "contacts": cont},
                           {"normal_from": [i, j], "low": lo_i, "high": hi_i,
                            "subset": list(range(len(p)))})
        ver = verify(cert, p)
        if w2 > true_w2:
            assert ver.verdict is Verdict.REFUTED and "thinner" in ver.reason
        else:
            assert ver.certified


# ------------------------------------------------------------------ where the data sit

@pytest.mark.parametrize("offset", [0.0, 1e2, 1e5, 1e9])
def test_far_data_certify_as_tightly(offset):
    rng = np.random.default_rng(8)
    t = rng.uniform(0, 1, 40)
    base = np.c_[t, 0.1 * t + 1e-6 * rng.standard_normal(40)]
    p = base + offset
    res = minimum_zone_line(p)
    assert res.certified
    ver = res.verification
    # the slack is relative to the form, not to where the part sits
    assert ver.slack <= 1e-15 * res.straightness
    assert ver.upper_bound - ver.lower_bound <= 4e-16 * res.straightness
    # the claim states its point relative to a data point: small offsets
    cl = res.certificate.claim
    assert "origin" in cl and max(abs(x) for x in cl["point"]) <= 2.0
    pl = np.c_[rng.uniform(0, 1, (40, 2)), 1e-6 * rng.standard_normal(40)] + offset
    r3 = minimum_zone_plane(pl)
    assert r3.certified and r3.verification.slack <= 1e-15 * r3.flatness
    assert max(abs(x) for x in r3.certificate.claim["point"]) <= 3.0


def test_claimed_point_tolerance_does_not_grow_with_the_claim():
    # the circle verifier's flaw: a slack 16u (|claimed centre| + r).  Here a point claimed
    # far along the mid-line (where the float point is off the line by far more than the
    # width) must not certify, whatever its distance
    p = small_line(9)
    res = minimum_zone_line(p)
    cl = res.certificate.claim
    X = p[cl["origin"]]
    P = X + np.asarray(cl["point"])
    d = np.array([cl["normal"][1], -cl["normal"][0]])
    for far in (1e3, 1e8, 1e16, 1e100):
        for rel in (True, False):
            q = P + far * d
            doc = mutate(res.certificate, ("claim", "point"),
                         list(q - X) if rel else list(q))
            if not rel:
                doc["claim"].pop("origin")
            ver = verify(doc, p)
            assert not ver.certified or far <= 1e3, (far, rel, ver)
            if ver.verdict is Verdict.REFUTED:
                assert "outside the claimed zone" in ver.reason


@pytest.mark.parametrize("scale", [1e-140, 1e-100, 1e100, 1e140])
def test_extreme_scales(scale):
    rng = np.random.default_rng(10)
    x = np.linspace(0, 10, 30)
    cases = [
        (minimum_zone_line, np.c_[x, 0.01 * rng.standard_normal(30)] * scale, {}),
        (minimum_zone_line, np.c_[x, 0.01 * rng.standard_normal(30)] * scale,
         {"direction": "y"}),
        (minimum_zone_plane, np.c_[rng.uniform(0, 10, (30, 2)),
                                   0.01 * rng.standard_normal(30)] * scale, {}),
        (minimum_zone_plane, np.c_[rng.uniform(0, 10, (30, 2)),
                                   0.01 * rng.standard_normal(30)] * scale,
         {"direction": "z"}),
        (minimum_zone_line, np.c_[x, 0.01 * rng.standard_normal((30, 2))] * scale, {}),
    ]
    for func, p, kw in cases:
        res = func(p, **kw)
        assert math.isfinite(res.form_error) and res.form_error > 0
        text = res.certificate.to_json()  # allow_nan=False: no inf or nan anywhere
        assert verify(text, p).verdict is res.verification.verdict
        if p.shape[1] == 2 or kw or func is minimum_zone_plane:
            assert res.certified
            # scale covariance: the same form error as the unscaled data, to rounding
            ref = func(p / scale, **kw)
            assert res.form_error / scale == pytest.approx(ref.form_error, rel=1e-13)
        else:
            assert res.verdict in (Verdict.CERTIFIED, Verdict.UNDECIDED)
        ls = (reference.least_squares_line if func is minimum_zone_line
              else reference.least_squares_plane)(p)
        assert math.isfinite(ls.form_error) and all(map(math.isfinite, ls.point))


def test_scale_limits_are_input_errors():
    for s in (1e-300, 1e300):
        with pytest.raises(InvalidInputError, match="not supported"):
            minimum_zone_line(np.array([[0.0, 0.0], [1.0, 2.0], [3.0, 1.0]]) * s)


# ------------------------------------------------------------------ 3-D straightness

def two_lines_034(offset=0.0):
    xs = np.arange(-7, 9)
    a = np.c_[xs, 0 * xs, 0 * xs]
    b = np.c_[xs + 0.5, 3 + 0 * xs, 4 + 0 * xs]
    return np.r_[a, b].astype(float) + offset


@pytest.mark.parametrize("offset", [0.0, 1e2, 1e6, 1e9])
def test_3d_two_parallel_lines_5_apart_along_034_close(offset):
    # 32 points on two parallel lines 5 apart along (0, 3, 4): the bound from the plane
    # through the lines' direction and their separation is exactly 5, and the axis midway
    # between the lines attains it (the 12 planes through the fitted axis reach 4.964 only)
    p = two_lines_034(offset)
    res = minimum_zone_line(p)
    ver = res.verification
    assert res.certified, ver.reason
    assert ver.lower_bound == ver.upper_bound == res.straightness == 5.0
    assert "closed" in res.message
    assert verify(res.certificate.to_json(), p).certified
    text = [[repr(float(c)) for c in row] for row in p]   # the same data as decimal text
    assert minimum_zone_line(text).certified


def test_3d_forged_bracket_certificates():
    p = two_lines_034()
    res = minimum_zone_line(p)
    cert = res.certificate
    c = cert.claim
    good = verify(cert, p)
    assert good.certified
    muts = [
        (("claim", "radius_upper"), 2.5 * (1 - 1e-9)),   # a point outside: refuted
        (("claim", "radius_upper"), 2.5 * (1 + 1e-9)),   # bracket open: undecided
        (("claim", "radius_upper"), 10**400), (("claim", "radius_lower"), 2.6),
        (("claim", "radius_lower"), 2.5 * (1 + 1e-9)), (("claim", "radius_lower"), -1.0),
        (("claim", "point"), [1e16, 0, 0]), (("claim", "point"), [10**400, 0, 0]),
        (("claim", "direction"), [0, 0, 0]), (("claim", "direction"), [1.0, 1e-9, 0.0]),
        (("claim", "direction"), ["1/0", 0, 0]), (("claim", "origin"), DELETE),
        (("claim", "contacts"), []), (("claim", "contacts"), list(c["contacts"]) * 2),
        (("witness", "planes"), [[0, 0, 1]] * len(cert.witness["planes"])),
        (("witness", "planes"), [[0, 0, 1]] * 1000),
        (("witness", "subsets"), [list(range(32))] * len(cert.witness["planes"])),
        (("witness", "radius_lower_each"), [3.0] * len(cert.witness["planes"])),
    ]
    for path, value in muts:
        doc = mutate(cert, path, value)
        try:
            ver = verify(doc, p)
        except CertificateFormatError:
            continue
        if ver.certified:
            # certified only if the claimed bracket still brackets 5 tightly
            assert Fraction(doc["claim"]["radius_upper"]) == Fraction(5, 2)
            assert Fraction(doc["claim"]["radius_lower"]) <= Fraction(5, 2)
        if ver.verdict is Verdict.REFUTED:
            assert any(s in ver.reason for s in ("outside", "farthest", "exceeds")), ver.reason
    bad = mutate(cert, ("claim", "radius_upper"), 2.5 * (1 - 1e-9))
    assert verify(bad, p).verdict is Verdict.REFUTED


def test_3d_limits_answer_fast():
    rng = np.random.default_rng(2)
    p = np.c_[np.linspace(0, 10, 200), 0.01 * rng.standard_normal((200, 2))]
    cert = minimum_zone_line(p).certificate
    k = len(cert.witness["planes"])
    for w in ({"subsets": [list(range(200))] * k},
              {"planes": [[0, 0, 1]] * 100, "subsets": [[0, 1]] * 100,
               "radius_lower_each": [0.0] * 100}):
        d = cert.to_dict()
        d["witness"].update(w)
        t0 = time.process_time()
        ver = verify(d, p)
        assert ver.verdict is Verdict.UNDECIDED and "limit" in ver.reason
        assert time.process_time() - t0 < 5.0  # CPU time


# ------------------------------------------------------------------ exactly flat, decimal

def flat_rows_03():
    # z = 0.3 x written from floats: repr(0.3 * x) is the decimal 3x/10 exactly for these x
    # (not for x = 3, 6, 9: 0.8999999999999999 and so on), so the decimal text lies exactly
    # on the plane z = 0.3 x while the nearest floats do not
    xs = [x for x in range(10) if Fraction(repr(0.3 * x)) == Fraction(3 * x, 10)]
    assert xs == [0, 1, 2, 4, 5, 7, 8]
    return [[f"{x}", f"{y}", f"{0.3 * x!r}"] for x in xs for y in range(10)]


def test_exactly_flat_decimal_plane_is_certified_zero():
    rows = flat_rows_03()
    floats = np.array([[float(c) for c in r] for r in rows])
    assert minimum_zone_plane(floats).flatness > 0        # the nearest floats are not flat
    for direction in (None, "z", "x"):
        res = minimum_zone_plane(rows, direction=direction)
        assert res.certified and res.flatness == 0.0, res.verification.reason
        assert res.verification.lower_bound == res.verification.upper_bound == 0.0
    # one decimal digit off the plane: no zero zone
    bad = [list(r) for r in rows]
    bad[17][2] = bad[17][2] + "1"
    res = minimum_zone_plane(bad)
    assert res.flatness > 0.001
    # a zero-width claim on data that are not flat is refuted (a point outside)
    cert = minimum_zone_plane(rows).certificate
    ps_bad = reference.validate_points(bad, dim=3)
    doc = cert.to_dict()
    doc["points_sha256"] = ps_bad.sha256()
    assert verify(doc, ps_bad).verdict is Verdict.REFUTED


def test_zero_height_needs_no_multipliers():
    rows = flat_rows_03()
    res = minimum_zone_plane(rows, direction="z")
    cert = res.certificate
    assert cert.claim["height"] == 0.0
    # witness contacts whose multipliers are negative or singular: zero height holds anyway
    for up, dn in (([0, 1, 2], [3]), ([0], [10, 20, 30])):
        d = cert.to_dict()
        d["witness"].update({"upper": up, "lower": dn})
        ver = verify(d, rows)
        assert ver.verdict in (Verdict.CERTIFIED, Verdict.UNDECIDED)
        assert ver.verdict is not Verdict.REFUTED


# ------------------------------------------------------------------ degenerate data

@pytest.mark.parametrize("pts,func", [
    ([[0, 0], [1, 1], [2, 2], [5, 5]], minimum_zone_line),                 # collinear
    ([[1, 2]] * 7 + [[3, 5]], minimum_zone_line),                          # all but one equal
    ([[0, 0, 0], [1, 0, 0], [0, 1, 0], [2, 3, 0], [1, 1, 0]], minimum_zone_plane),
    ([[1, 2, 3]] * 6 + [[2, 2, 3]], minimum_zone_line),                    # 3-D, all but one
    ([[0, 0, 0], [1, 2, 3], [2, 4, 6], [3, 6, 9]], minimum_zone_line),     # 3-D collinear
])
def test_exactly_degenerate_zero_form(pts, func):
    res = func(np.array(pts, dtype=float))
    assert res.certified and res.form_error == 0.0, res.verification.reason


def test_all_points_identical_but_one_plane_is_input_error():
    with pytest.raises(InvalidInputError, match="collinear"):
        minimum_zone_plane([[1, 2, 3]] * 6 + [[2, 2, 3]])


@pytest.mark.parametrize("seed", range(4))
def test_integer_grids_and_duplicates_match_brute_force(seed):
    rng = np.random.default_rng(seed)
    g = rng.integers(-3, 4, (10, 2)).astype(float)
    g = np.r_[g, g[:3]]                                                  # duplicates
    res = minimum_zone_line(g)
    assert res.certified
    assert res.straightness == pytest.approx(math.sqrt(brute_strip2(g)), rel=1e-15, abs=0)
    h = rng.integers(-2, 3, (8, 3)).astype(float)
    h = np.r_[h, h[:2], [[0, 0, 0], [1, 0, 0], [0, 1, 0]]]
    res = minimum_zone_plane(h)
    assert res.certified
    assert res.flatness == pytest.approx(math.sqrt(brute_slab3(h)), rel=1e-15, abs=0)


def test_nearly_flat_binary_grid_is_never_wrong():
    # z = 0.3 x in binary floats: flat to the last bit, every candidate a near tie; the
    # solver must not return a zone the verifier can beat, and any certificate must match
    # the exact brute force
    p = np.array([[x * 0.1, y * 0.1, 0.3 * (x * 0.1)] for x in range(6) for y in range(3)])
    res = minimum_zone_plane(p)
    assert res.verdict is not Verdict.REFUTED
    if res.certified:
        assert Fraction(res.flatness) ** 2 == pytest.approx(brute_slab3(p), rel=1e-14)


# ------------------------------------------------------------------ limits

def test_witness_size_limits_answer_fast():
    rng = np.random.default_rng(4)
    p = rng.uniform(0, 1, (300, 3))
    cert = minimum_zone_plane(p).certificate
    d = cert.to_dict()
    d["witness"]["subset"] = list(range(300))            # 3-D: more than 72 subset points
    t0 = time.process_time()
    ver = verify(d, p)
    assert ver.verdict is Verdict.UNDECIDED and "too large" in ver.reason
    assert time.process_time() - t0 < 5.0  # CPU time
    d["witness"]["subset"] = [0] * 10**6                 # absurdly long lists: format error
    with pytest.raises(CertificateFormatError, match="at most"):
        verify(d, p)
    d = cert.to_dict()
    d["claim"]["width"] = "1" * 5000
    with pytest.raises(CertificateFormatError, match="longer than the limit"):
        verify(d, p)
