"""Pinned reproducers of the circle-verifier soundness issue (forged and degenerate data).

Every case states the expected behaviour next to it.  The promise being tested: a
``certified`` verdict for MZC, MCC or MIC is a proof, for every input, forged certificates
and degenerate data included: the claimed zone holds every point exactly, and no zone is
better by more than a slack that depends on the data only (never on the claim).  The
oracles are independent exact brute force (``tests/oracles.py``); the tolerance of the
check is ``1e-10 * D + 1e-9 * value`` (D: the data's bounding-box diagonal) unless a case
says otherwise.
"""

from __future__ import annotations

import copy
import json
import math
import subprocess
import sys
import time

import numpy as np
import pytest

import reference
from reference import Certificate, CertificateFormatError, InvalidInputError, Verdict
from tests import oracles as O
from tests.cli_helpers import run, write


SOLVERS = {"circle.MZC": reference.minimum_zone_circle,
           "circle.MCC": reference.minimum_circumscribed_circle,
           "circle.MIC": reference.maximum_inscribed_circle}
ORACLES = {"circle.MZC": O.mzc, "circle.MCC": O.mcc, "circle.MIC": O.mic}


def verify(cert, pts, limit=10.0):
    return O.call_with_limit(limit, reference.verify, cert, pts)


def solve(kind, pts, limit=10.0):
    return O.call_with_limit(limit, SOLVERS[kind], pts)


def assert_sound(kind, res_or_cert, ver, pts, tol=None, oracle=None):
    """If ``ver`` is certified, the claim must hold every point and be optimal within tol."""
    if not ver.certified:
        return
    d = (res_or_cert.certificate if hasattr(res_or_cert, "certificate") else res_or_cert)
    d = d.to_dict() if isinstance(d, Certificate) else d
    O.check_certified(kind, d["claim"], ver, pts, tol=tol, oracle=oracle)


def assert_solver_sound(kind, pts, tol=None, limit=10.0):
    """The solver raises InvalidInputError with a message or returns a sound result."""
    try:
        res = solve(kind, pts, limit)
    except InvalidInputError as exc:
        assert str(exc)
        return None
    assert_sound(kind, res, res.verification, pts, tol=tol)
    return res


def set_centre(d, cx, cy):
    """Write a centre (floats) into a claim."""
    d["claim"]["center"] = [float(cx), float(cy)]


def forge_zone(genuine: dict, pts, centre, contacts="all"):
    """A certificate document built from a genuine one: the claim moved to ``centre``
    with the tightest honest radii about it (every point provably inside), every point
    listed as a contact and in the subset; nothing else recomputed."""
    d = copy.deepcopy(genuine)
    set_centre(d, *centre)
    r_in, r_out = O.outward_radii(pts, centre)
    n = len(pts)
    allidx = list(range(n))
    if d["kind"] == "circle.MZC":
        d["claim"]["r_inner"], d["claim"]["r_outer"] = r_in, r_out
        if contacts == "all":
            d["witness"]["contacts_outer"] = allidx
            d["witness"]["contacts_inner"] = allidx
        d["witness"]["subset"] = allidx
    elif d["kind"] == "circle.MCC":
        d["claim"]["radius"] = r_out
        if contacts == "all":
            d["witness"]["contacts"] = allidx
    else:
        d["claim"]["radius"] = r_in
        if contacts == "all":
            d["witness"]["contacts"] = allidx
        d["witness"]["subset"] = allidx
    return d


def contact_variants(d, pts):
    """Witness variants a forger would try for the claim in ``d``: contacts as given, every
    point, the exact extremes, and every point within the slack the verifier reports
    (the points a verifier accepting that slack must list)."""
    import mpmath
    kind = d["kind"]
    E = O.Exact.of(pts)
    z = O.claim_zone(kind, d["claim"])
    cx, cy = z["center"]
    dist = [mpmath.sqrt(O._mp((x - cx) ** 2 + (y - cy) ** 2)) for x, y in
            (O.exact_points([p])[0] for p in pts)]
    n = len(pts)
    keys = (("contacts_outer", max), ("contacts_inner", min)) if kind == "circle.MZC" else \
        (("contacts", max if kind == "circle.MCC" else min),)
    yield copy.deepcopy(d)
    for choice in ("all", "extreme", "slack"):
        v = copy.deepcopy(d)
        slack = None
        if choice == "slack":
            try:
                slack = reference.verify(d, pts).slack
            except CertificateFormatError:
                slack = None
            if slack is None:
                continue
        for key, ext in keys:
            if choice == "all":
                v["witness"][key] = list(range(n))
            elif choice == "extreme":
                m = ext(dist)
                v["witness"][key] = [i for i in range(n) if dist[i] == m]
            else:
                m = ext(dist)
                v["witness"][key] = [i for i in range(n) if abs(dist[i] - m) <= slack]
        yield v
    del E


def assert_never_certified(d, pts):
    for v in contact_variants(d, pts):
        ver = verify(v, pts)
        assert not ver.certified, (v["claim"], v["witness"], ver.reason, ver.slack)


def perturbed_circle(n=12, amp=6.5e-4):
    """n points of the unit circle at equal angles, radial form of +-amp (deterministic)."""
    t = 2 * np.pi * np.arange(n) / n
    r = 1 + amp * np.cos(2.3 * np.arange(n) + 0.4)
    return np.column_stack([r * np.cos(t), r * np.sin(t)])


# ------------------------------------------------- a. forged MZC certificate, far centre

A_PTS = perturbed_circle()


def test_a_genuine_certificate_is_certified_and_optimal():
    """Sanity for (a): the data's MZC (about 0.0013) is certified and right."""
    opt = O.mzc(A_PTS)
    assert 1.0e-3 < float(opt.value) < 1.4e-3
    res = solve("circle.MZC", A_PTS)
    assert res.certified
    assert_sound("circle.MZC", res, res.verification, A_PTS)


@pytest.mark.parametrize("centre", [(1e16, 0.0), (1e20, 0.0), (1e100, 0.0), (1e150, 0.0),
                                    (-1e20, 0.0), (0.0, 1e20), (3e18, -4e18)])
def test_a_forged_far_centre_mzc_not_certified(centre):
    """A far centre with honest (outward-rounded) radii holds every point, but its width
    (about the data's strip width, ~2) is far above the optimum 0.0013: must be refuted or
    undecided, never certified."""
    genuine = reference.minimum_zone_circle(A_PTS).certificate.to_dict()
    forged = forge_zone(genuine, A_PTS, centre)
    assert_never_certified(forged, A_PTS)
    # the same through JSON text
    assert not verify(json.dumps(forged), A_PTS).certified


# --------------------------------------------------------------- b. exactly collinear

B_ROWS = "0,-2\n-5,-17\n1,1\n-1,-5\n-3,-11\n"  # all on y = 3x - 2
B_PTS = np.array([[0, -2], [-5, -17], [1, 1], [-1, -5], [-3, -11]], dtype=float)


@pytest.mark.parametrize("func", [reference.minimum_zone_circle,
                                  reference.minimum_circumscribed_circle,
                                  reference.maximum_inscribed_circle,
                                  reference.least_squares_circle])
def test_b_collinear_points_raise(func):
    """Five points on y = 3x - 2: InvalidInputError naming the collinearity."""
    with pytest.raises(InvalidInputError, match="collinear"):
        O.call_with_limit(10, func, B_PTS)
    with pytest.raises(InvalidInputError, match="collinear"):
        O.call_with_limit(10, func, B_PTS.astype(np.int64))


def test_b_collinear_cli_exit_3(tmp_path, capsys):
    """``tolerance circle FILE``: exit 3, one line on stderr, no traceback."""
    p = write(tmp_path, "line.csv", B_ROWS)
    rc, out, err = run(capsys, "circle", str(p))
    assert rc == 3
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err
    assert "collinear" in err


def test_b_collinear_cli_subprocess_no_traceback(tmp_path):
    p = write(tmp_path, "line.csv", B_ROWS)
    cp = subprocess.run([sys.executable, "-m", "tolerance", "circle", str(p)],
                        capture_output=True, text=True, timeout=60)
    assert cp.returncode == 3, cp.stderr
    assert "Traceback" not in cp.stderr and len(cp.stderr.strip().splitlines()) == 1


# ------------------------------------------------------ c. integer points, one repeated

C_ROWS = [(0, 0), (2, -1), (2, -1), (2, 2), (-2, 1), (-3, 2), (1, -3), (-1, 3), (3, -1),
          (3, 3), (0, -3), (-1, 1)]
C_PTS = np.array(C_ROWS, dtype=float)


@pytest.mark.parametrize("dtype", [float, np.int64])
def test_c_integer_points_mzc(dtype):
    """The optimum is 2.70889 (an annulus about (1, 1)); a zone of width 16 about a centre
    at 7e16 was certified.  Certified => within tol of the oracle."""
    opt = O.mzc(C_PTS)
    assert abs(float(opt.value) - 2.7088920632445657) < 1e-12
    res = solve("circle.MZC", C_PTS.astype(dtype))
    assert not (res.certified and res.ront > 3), res.ront
    assert_sound("circle.MZC", res, res.verification, C_PTS)


@pytest.mark.parametrize("kind", ["circle.MCC", "circle.MIC"])
def test_c_integer_points_mcc_mic(kind):
    assert_solver_sound(kind, C_PTS)


def test_c_integer_points_cli_lengths_not_rounded_to_zero(tmp_path, capsys):
    """The text report: LSC, MCC and MIC radii (about 2.66, 3.62, 1.75) must be printed
    as such, not rounded to 0 by an uncertainty inflated by a bogus MZC."""
    p = write(tmp_path, "c.csv", "".join(f"{x},{y}\n" for x, y in C_ROWS))
    rc, out, err = run(capsys, "circle", str(p), "--json")
    assert "Traceback" not in err
    refs = json.loads(out)["references"]
    # by default printed to the input's resolution, 1 (integers): 2.66 -> 3, 3.62 -> 4,
    # 1.75 -> 2, never 0; with --digits 3 to 2 % of the value
    for extra, close in (((), lambda printed, true: printed == round(true) != 0),
                         (("--digits", "3"),
                          lambda printed, true: abs(printed - true) <= 0.02 * true)):
        rc, out, err = run(capsys, "circle", str(p), *extra)
        rows = {ln.split()[0]: ln for ln in out.splitlines()
                if ln[:3] in ("LSC", "MCC", "MIC")}
        for name in ("LSC", "MCC", "MIC"):
            tail = rows[name].split(")", 1)[1].split()
            printed, true = float(tail[0]), refs[name]["radius"]
            assert close(printed, true), (name, rows[name], true)


def test_c_integer_points_cli_mzc(tmp_path, capsys):
    """``--json``: a certified MZC has RONt 2.70889 (not 16)."""
    p = write(tmp_path, "c.csv", "".join(f"{x},{y}\n" for x, y in C_ROWS))
    rc, out, err = run(capsys, "circle", str(p), "--json")
    mz = json.loads(out)["references"]["MZC"]
    if mz.get("verdict") == "certified":
        assert abs(mz["ront"] - 2.7088920632445657) <= 1e-9, mz["ront"]


# ------------------------------------------------------------ d. two aligned squares

SQ = np.array([[1, 0], [0, 1], [-1, 0], [0, -1]], dtype=float)  # angles 0, 90, 180, 270
D_PTS = np.vstack([SQ * 7, SQ * 6]) + (3, -1)


def test_d_two_aligned_squares_mzc():
    """Radii 7 and 6 about (3, -1): the optimum is 1.0.  Certified => within tol of 1.0
    (undecided allowed); never certified at 32."""
    opt = O.mzc(D_PTS)
    assert float(opt.value) == 1.0 and opt.center == (3, -1)
    res = solve("circle.MZC", D_PTS)
    assert not (res.certified and abs(res.ront - 1.0) > 1e-6), res.ront
    assert_sound("circle.MZC", res, res.verification, D_PTS)


def double_polygon(k, seed):
    rng = np.random.default_rng(seed)
    r1 = rng.uniform(1, 10)
    r2 = r1 * rng.uniform(0.5, 0.99)
    c = rng.uniform(-100, 100, 2)
    t = rng.uniform(0, 2 * np.pi) + 2 * np.pi * np.arange(k) / k
    u = np.column_stack([np.cos(t), np.sin(t)])
    return np.vstack([r1 * u, r2 * u]) + c


@pytest.mark.parametrize("kind", ["circle.MZC", "circle.MCC", "circle.MIC"])
@pytest.mark.parametrize("k", [4, 6, 8])
@pytest.mark.parametrize("seed", range(4))
def test_d_double_polygon_family(kind, k, seed):
    """Aligned double polygons (random centre, rotation, radii r1 > r2): the ties of the
    two rings.  Certified => within tol of the oracle."""
    assert_solver_sound(kind, double_polygon(k, seed))


# ---------------------------------------------------------------- e. near-collinear

def near_line(seed, n=12, noise=1e-9):
    rng = np.random.default_rng(seed)
    x = np.sort(rng.uniform(-1, 1, n))
    a, b = rng.uniform(-2, 2, 2)
    return np.column_stack([x, a * x + b + noise * rng.standard_normal(n)])


@pytest.mark.parametrize("kind", ["circle.MZC", "circle.MCC", "circle.MIC"])
@pytest.mark.parametrize("seed", range(5))
def test_e_near_collinear(kind, seed):
    """12 points on a line with 1e-9 noise: the MZC has finite centres at ~2.5e-9 to
    3.6e-9 width and the strip below; certified => within tol of the oracle (or an
    InvalidInputError with a message)."""
    assert_solver_sound(kind, near_line(seed))


# ------------------------------------------------------------ f. far from the origin

def far_circle(seed=3, n=12, form=1.3e-6, off=1e9):
    rng = np.random.default_rng(seed)
    t = np.sort(rng.uniform(0, 2 * np.pi, n))
    r = 5 + rng.uniform(-form / 2, form / 2, n)
    return np.column_stack([r * np.cos(t) + off, r * np.sin(t) + off])


F_PTS = far_circle()
F_TOL = 1e-3 * 1.3e-6  # 1e-10 * D would be 1.4e-9: too loose for a 1.3e-6 form


@pytest.mark.parametrize("kind", ["circle.MZC", "circle.MCC", "circle.MIC"])
def test_f_far_from_origin_solvers(kind):
    """A 10 mm circle with 1.3 um form 1e9 from the origin: certified (or undecided) and,
    if certified, within 1.3e-9 of the oracle (a width of 1.3683e-6 was certified where
    1.3423e-6 is achievable)."""
    res = solve(kind, F_PTS)
    assert res.verdict in (Verdict.CERTIFIED, Verdict.UNDECIDED), res.verification.reason
    assert_sound(kind, res, res.verification, F_PTS, tol=F_TOL)


def test_f_far_mzc_is_certified_tightly():
    """The same part at the origin certifies; 1e9 away it must certify as tightly."""
    res = solve("circle.MZC", F_PTS)
    assert res.certified, res.verification.reason
    assert abs(res.ront - float(O.mzc(F_PTS).value)) <= F_TOL


def test_f_forged_wide_zone_not_certified():
    """A consistent certificate (radii recomputed to hold every point) for a zone 2.17x
    the minimum, centre moved off the optimum: not certified."""
    opt = O.mzc(F_PTS)
    w0 = float(opt.value)
    cx, cy = (float(v) for v in opt.center)
    genuine = reference.minimum_zone_circle(F_PTS).certificate.to_dict()
    u = np.array([0.6, 0.8])
    lo, hi = 0.0, 1e-4
    for _ in range(80):  # bisection on the shift giving 2.17 w0 (float centre)
        mid = 0.5 * (lo + hi)
        c = (cx + mid * u[0], cy + mid * u[1])
        if float(O.width_about(F_PTS, c)) < 2.17 * w0:
            lo = mid
        else:
            hi = mid
    c = (cx + hi * u[0], cy + hi * u[1])
    w = float(O.width_about(F_PTS, c))
    assert 2.0 * w0 < w < 2.6 * w0, (w, w0)
    assert_never_certified(forge_zone(genuine, F_PTS, c, contacts="keep"), F_PTS)


def test_f_forged_large_mcc_not_certified():
    """An MCC claim with a radius 9.7e-7 too large (witness unchanged, or no contacts):
    not certified."""
    genuine = reference.minimum_circumscribed_circle(F_PTS).certificate.to_dict()
    d = copy.deepcopy(genuine)
    d["claim"]["radius"] = math.nextafter(d["claim"]["radius"] + 9.7e-7, math.inf)
    assert_never_certified(d, F_PTS)


def test_f_forged_small_mic_not_certified():
    """The mirror image for the MIC: a radius 9.7e-7 too small is not certified."""
    try:
        genuine = reference.maximum_inscribed_circle(F_PTS).certificate.to_dict()
    except InvalidInputError:
        pytest.skip("MIC refused on these data")
    d = copy.deepcopy(genuine)
    d["claim"]["radius"] = math.nextafter(d["claim"]["radius"] - 9.7e-7, -math.inf)
    assert_never_certified(d, F_PTS)


# -------------------------------------------------------------------------- g. ties

def regular_polygon(k, r=1.0):
    t = 2 * np.pi * np.arange(k) / k
    return np.column_stack([r * np.cos(t), r * np.sin(t)])


@pytest.mark.parametrize("k", [18, 24, 36, 50])
def test_g_regular_polygon_mzc(k):
    """Float vertices of a regular polygon: width at most that about the origin (a few
    1e-16), certified, within a few seconds."""
    P = regular_polygon(k)
    t0 = time.process_time()  # CPU: wall time means nothing under load
    res = solve("circle.MZC", P, limit=5.0)
    assert res.certified, res.verification.reason
    w_origin = float(O.width_about(P, (0, 0)))
    tol = 1e-10 * O.bbox_diagonal(P)
    assert res.ront <= w_origin + tol, (res.ront, w_origin)
    assert res.verification.upper_bound <= w_origin + tol
    assert time.process_time() - t0 < 10.0


@pytest.mark.parametrize("k", [18, 24, 36, 50])
@pytest.mark.parametrize("kind", ["circle.MCC", "circle.MIC"])
def test_g_regular_polygon_mcc_mic(kind, k):
    """MCC radius <= max |p| and MIC radius >= min |p| (the origin is a candidate)."""
    P = regular_polygon(k)
    res = solve(kind, P, limit=5.0)
    if not res.certified:
        return
    r = np.hypot(P[:, 0], P[:, 1])
    tol = 1e-10 * O.bbox_diagonal(P)
    if kind == "circle.MCC":
        assert res.radius <= r.max() + tol
    else:
        assert res.radius >= r.min() - tol


def lattice_circle(R):
    """All integer points on x^2 + y^2 = R^2, counter-clockwise."""
    pts = []
    for x in range(-R, R + 1):
        y2 = R * R - x * x
        y = math.isqrt(y2)
        if y * y == y2:
            pts.append((x, y))
            if y:
                pts.append((x, -y))
    pts.sort(key=lambda p: math.atan2(p[1], p[0]))
    return np.array(pts, dtype=float)


@pytest.mark.parametrize("R, count", [(25, 20), (65, 36), (325, 60)])
@pytest.mark.parametrize("offset", [0.0, 1e6, 2.0 ** 40])
def test_g_lattice_circle_mzc_zero_width(R, count, offset):
    """Exactly cocircular integer points: width 0, certified, under ~2 s."""
    P = lattice_circle(R)
    assert len(P) == count
    P = P + offset
    assert np.all(np.hypot(P[:, 0] - offset, P[:, 1] - offset) == R)
    t0 = time.process_time()  # CPU: wall time means nothing under load
    res = solve("circle.MZC", P, limit=5.0)
    dt = time.process_time() - t0
    assert res.certified, res.verification.reason
    assert res.ront <= 1e-10 * O.bbox_diagonal(P)
    assert dt < 5.0, dt


def test_g_lattice_108_points_mic_finishes():
    """108 integer points on x^2 + y^2 = 1105^2: the MIC finishes within a few seconds
    (certified or undecided); if certified, radius >= 1105 - tol (the origin gives 1105)."""
    P = lattice_circle(1105)
    assert len(P) == 108
    res = solve("circle.MIC", P, limit=5.0)
    assert res.verdict in (Verdict.CERTIFIED, Verdict.UNDECIDED), res.verification.reason
    if res.certified:
        assert res.radius >= 1105 - 1e-10 * O.bbox_diagonal(P) - 1e-9 * 1105


def test_g_lattice_108_points_mzc_mcc():
    P = lattice_circle(1105)
    for kind in ("circle.MZC", "circle.MCC"):
        res = solve(kind, P, limit=5.0)
        assert res.certified, (kind, res.verification.reason)
        if kind == "circle.MZC":
            assert res.ront <= 1e-10 * O.bbox_diagonal(P)
        else:
            assert abs(res.radius - 1105) <= 1e-9 * 1105


# --------------------------------------------------------- h. a repeated contact point

H_ROWS = [["1", "0"], ["0", "1"], ["-1", "0"], ["0", "-1.1"], ["0.7", "0.7"], ["1", "0"]]


@pytest.mark.parametrize("as_text", [False, True])
def test_h_repeated_contact_point(as_text):
    """(1, 0) twice and on a zone circle: not refuted; certified at the oracle's value."""
    pts = H_ROWS if as_text else np.array(H_ROWS, dtype=float)
    opt = O.mzc(pts)
    res = solve("circle.MZC", reference.validate_points(pts) if as_text else pts)
    assert res.verdict is not Verdict.REFUTED, res.verification.reason
    assert res.certified, res.verification.reason
    assert abs(res.ront - float(opt.value)) <= O.fuzz_tol(pts, opt.value)
    assert_sound("circle.MZC", res, res.verification, pts)


@pytest.mark.parametrize("kind", ["circle.MCC", "circle.MIC"])
@pytest.mark.parametrize("as_text", [False, True])
def test_h_repeated_point_mcc_mic(kind, as_text):
    pts = H_ROWS if as_text else np.array(H_ROWS, dtype=float)
    res = solve(kind, reference.validate_points(pts) if as_text else pts)
    assert res.verdict is not Verdict.REFUTED, res.verification.reason
    assert_sound(kind, res, res.verification, pts)


def test_h_repeated_contact_point_cli(tmp_path, capsys):
    p = write(tmp_path, "h.csv", "".join(f"{x},{y}\n" for x, y in H_ROWS))
    rc, out, err = run(capsys, "circle", str(p), "--json")
    doc = json.loads(out)
    mz = doc["references"]["MZC"]
    assert mz["verdict"] == "certified", mz.get("verification")
    opt = O.mzc(H_ROWS)
    assert abs(mz["ront"] - float(opt.value)) <= O.fuzz_tol(H_ROWS, opt.value)
    for name in ("MCC", "MIC"):
        assert doc["references"][name]["verdict"] != "refuted", name
    assert rc == 0, err


# ------------------------------------------------------- i. malformed certificate text

def _genuine(kind, pts):
    return SOLVERS[kind](pts).certificate.to_dict()


HUGE = 10 ** 400


def _huge_variants():
    out = []
    for kind in ("circle.MZC", "circle.MCC", "circle.MIC"):
        out += [(kind, ("claim", "center"), [HUGE, 0]), (kind, ("claim", "center"), [0, -HUGE]),
                (kind, ("n_points",), HUGE), (kind, ("n_points",), -HUGE)]
        for f in (("r_inner",), ("r_outer",)) if kind == "circle.MZC" else (("radius",),):
            out += [(kind, ("claim",) + f, HUGE), (kind, ("claim",) + f, -HUGE)]
        w = {"circle.MZC": "subset", "circle.MCC": "support", "circle.MIC": "subset"}[kind]
        out += [(kind, ("witness", w), [0, 1, HUGE]), (kind, ("witness", w), [-HUGE, 0, 1])]
    return out


@pytest.mark.parametrize("kind, path, value", _huge_variants(),
                         ids=lambda v: v if isinstance(v, str) else None)
@pytest.mark.parametrize("as_json", [False, True])
def test_i_integers_beyond_float_range(kind, path, value, as_json):
    """10**400 anywhere: CertificateFormatError or not certified; never OverflowError."""
    d = _genuine(kind, A_PTS)
    tgt = d
    for k in path[:-1]:
        tgt = tgt[k]
    tgt[path[-1]] = value
    doc = json.dumps(d) if as_json else d
    try:
        ver = verify(doc, A_PTS)
    except CertificateFormatError:
        return
    assert not ver.certified


def _nested(depth, leaf="0"):
    return "[" * depth + leaf + "]" * depth


@pytest.mark.parametrize("depth", [600, 5000, 100_000])
@pytest.mark.parametrize("where", ["top", "claim", "witness", "center", "dict"])
def test_i_deeply_nested_json(depth, where):
    """Deep nesting: CertificateFormatError (or, from from_json, a Certificate whose
    verification is not certified); never RecursionError."""
    d = _genuine("circle.MZC", A_PTS)
    if where == "top":
        text = _nested(depth)
    else:
        body = json.dumps(d)
        if where == "claim":
            text = body.replace('"claim": {', '"claim": {"x": ' + _nested(depth) + ', ', 1)
        elif where == "witness":
            text = body.replace('"witness": {', '"witness": {"subset": ' + _nested(depth)
                                + ', "_": ', 1)
        elif where == "center":
            text = body.replace('"center": [', '"center": [' + _nested(depth) + ', ', 1)
        else:
            text = body.replace('"claim": {', '"claim": {"x": ' + '{"a": ' * depth + "0"
                                + "}" * depth + ", ", 1)
    json_ok = True
    try:
        c = Certificate.from_json(text)
    except CertificateFormatError:
        json_ok = False
    if json_ok:
        assert isinstance(c, Certificate)
    try:
        ver = verify(text, A_PTS)
    except CertificateFormatError:
        return
    assert not ver.certified


def test_i_mic_subset_of_150_points_answers_quickly():
    """An MIC certificate whose subset lists all 150 points: an answer (undecided is fine)
    within ~5 s, not 52 s and 4.5 GB."""
    rng = np.random.default_rng(5)
    t = np.sort(rng.uniform(0, 2 * np.pi, 150))
    r = 1 + 1e-3 * rng.standard_normal(150)
    P = np.column_stack([r * np.cos(t), r * np.sin(t)])
    d = _genuine("circle.MIC", P)
    d["witness"]["subset"] = list(range(150))
    t0 = time.process_time()  # CPU: wall time means nothing under load
    ver = verify(d, P, limit=5.0)
    assert time.process_time() - t0 < 10.0
    assert_sound("circle.MIC", d, ver, P, oracle=_mic_lower_from(P, d))


def _mic_lower_from(P, d):
    """For n = 150 the brute-force MIC is too slow; the genuine claim is a lower bound on
    the optimum (its centre is feasible), enough for check_certified's direction."""
    import mpmath
    return O.Optimum(mpmath.mpf(d["claim"]["radius"]), True, None, (), len(P))


# ------------------------------------------ j. pinned from the fuzz suite (tests/test_fuzz_*)

J_SETS = {
    "circle12": A_PTS,
    "far": F_PTS,
    "arc4": np.array([[27.29741921, -46.13540975], [27.38902253, -46.1753295],
                      [27.45612578, -46.15903763], [27.51216094, -46.09970244]]),
}


@pytest.mark.parametrize("name", sorted(J_SETS))
@pytest.mark.parametrize("kind, field, factor", [
    ("circle.MZC", "r_outer", 1.1), ("circle.MZC", "r_inner", 0.9),
    ("circle.MZC", "r_outer", 1 + 1e-6), ("circle.MCC", "radius", 1.1),
    ("circle.MCC", "radius", 1 + 1e-6), ("circle.MIC", "radius", 0.9),
    ("circle.MIC", "radius", 1 - 1e-6)])
def test_j_claim_loosened_with_genuine_witness(name, kind, field, factor):
    """A genuine certificate whose zone is loosened (the witness kept, every point still
    inside): the claimed zone is not optimal, so it must not be certified."""
    P = J_SETS[name]
    try:
        d = SOLVERS[kind](P).certificate.to_dict()
    except InvalidInputError as exc:
        # the one refusal expected: four points on a short arc cover less than half a turn,
        # so no maximum inscribed circle is meaningful (nothing to loosen)
        assert (name, kind) == ("arc4", "circle.MIC"), (name, kind, str(exc))
        return
    d["claim"][field] = d["claim"][field] * factor
    assert_never_certified(d, P)


@pytest.mark.parametrize("exponent", [64, 155, 200, 300])
@pytest.mark.parametrize("kind", ["circle.MZC", "circle.MCC", "circle.MIC"])
def test_j_far_centre_honest_radii_no_warning(kind, exponent):
    """A far centre (1e64..1e300) with honest radii on three points: no warning or
    exception escapes verify (warnings are errors here), and no certificate."""
    P = np.array([[-92.59965226, -90.33799455], [-96.91298841, -100.56064545],
                  [-85.90324496, -99.18477868]])
    try:
        g = SOLVERS[kind](P).certificate.to_dict()
    except InvalidInputError:
        pytest.skip("refused on these data")
    d = forge_zone(g, P, (10.0 ** exponent, 0.0), contacts="keep")
    assert_never_certified(d, P)


def test_j_negative_radius_far_centre_not_certified():
    """MCC claim with a negative radius (its square holds every point): refuted."""
    P = J_SETS["arc4"]
    d = reference.minimum_circumscribed_circle(P).certificate.to_dict()
    d = forge_zone(d, P, (6.2369512069581655e+63, -7.816677020449488e+63), contacts="keep")
    d["claim"]["radius"] = -d["claim"]["radius"]
    assert_never_certified(d, P)


def test_k_far_candidate_centres_at_1e140_do_not_overflow():
    # pinned from the randomised fuzz profile: the solver evaluated a candidate centre so
    # far away (beyond 1e150, where no claim is accepted) that squared distances overflowed
    # (RuntimeWarning, an error under the suite's warning filter)
    P = np.array([[1e140, -3e140], [-5e140, 4e140], [-5e140, 2e140], [-2e140, 0.0],
                  [-2e140, 2e140], [-3e140, 3e140], [-1e140, -1e140], [-5e140, 1e140]])
    res = reference.minimum_zone_circle(P)
    assert res.certified
    best = O.mzc(O.Exact.of(P))
    assert res.ront == pytest.approx(float(best.value), rel=1e-12)


def test_k_far_witness_centres_at_1e140_are_not_evaluated():
    # pinned from the randomised fuzz profile: the verifier tried a candidate centre beyond
    # 1e150 as a possible refutation and its squared distances overflowed
    P = np.array([[-3e140, 2e140], [0.0, 1e140], [5e140, 4e140], [-5e140, -3e140],
                  [3e140, -1e140], [-1e140, 1e140], [0.0, 0.0]])
    res = reference.minimum_zone_circle(P)
    assert res.verdict in (Verdict.CERTIFIED, Verdict.UNDECIDED)
    if res.certified:
        assert res.ront == pytest.approx(float(O.mzc(O.Exact.of(P)).value), rel=1e-12)
