"""Least-squares ellipses in the conformance generator (the null-space method on centre,
semi-axes and angle; 40-digit Gauss-Newton reference for the rounded points) and their
grading (centre, major-axis angle modulo pi, semi-axes, RMS).

Thresholds written before the run (the acceptance of the generated LS cases): our geometric
fit on the unrounded points agrees with the constructed ellipse to 1e-12 relative (of the
size plus the centre's distance from the origin; the angle times the semi-major axis), and
printed to ``report_decimals`` on the rounded points it is correct to every digit of the
reference (MPE 0).  Independent checks of the construction: the sum of squared orthogonal
distances computed by ``tolerance.ellipse.ellipse_distance`` (another code path than the
generator's) grows when any parameter of the constructed ellipse moves, and the reference
for the rounded data beats our fit and its perturbations in 40-digit arithmetic.
"""

import csv
import json
import math

import numpy as np
import pytest

from conformance import ELLIPSE_FAMILIES, PARAMETERS, generate, grade_feature
from conformance._ellipse import _foot_parameter, _geometry
from conformance._program import parse_program_output
from reference import InvalidInputError
from tolerance.cli import main
from tolerance.ellipse import ellipse_distance, fit_ellipse

MPE0 = dict.fromkeys(PARAMETERS, 0.0)


@pytest.fixture(scope="module")
def cases():
    counts = {"partial-arc": 4, "axis-ratio": 9, "noise": 9}
    return {f: generate("ellipse", "LS", f, counts.get(f, 2), seed=7, n_max=200)
            for f in ELLIPSE_FAMILIES}


def _fit(xy):
    """Our geometric fit, no restart: it iterates until the Gauss-Newton step is at the
    rounding level (or is rounding noise) and reports ``success`` only when the gradient
    passes its first-order test."""
    f = fit_ellipse(xy, "geometric")
    assert f.success, f.message
    return f


def _error(fit, con, size):
    c = [float(v) for v in con["center"]]
    ab = [float(v) for v in con["semi_axes"]]
    th = fit.angle - float(con["angle"])
    th -= math.pi * round(th / math.pi)
    err = max(math.hypot(fit.center[0] - c[0], fit.center[1] - c[1]),
              max(abs(x - y) for x, y in zip(fit.semi_axes, ab)), abs(th) * ab[0])
    return err / (size + math.hypot(*c))


def _unrounded(case):
    return np.array([[float(v) for v in r] for r in case.unrounded])


def test_geometric_fit_agrees_with_the_construction_and_every_published_digit(cases):
    worst = 0.0
    for fam, cs in cases.items():
        for case in cs:
            xy = _unrounded(case)
            err = _error(_fit(xy), case.constructed, case.size)
            assert err <= 1e-12, (case.id, err)
            worst = max(worst, err)
            after = _fit(case.points().values)
            k = case.parameters["report_decimals"]
            res = {"center": [f"{v:.{k}f}" for v in after.center],
                   "semi_axes": [f"{v:.{k}f}" for v in after.semi_axes],
                   "angle": f"{after.angle:.{k}f}", "rms": f"{after.rms_orthogonal:.{k}f}"}
            g = grade_feature(case.id, "ellipse", case.reference, res, size=case.size,
                              uncertainty=case.uncertainty, mpe=MPE0)
            assert g.passed, (case.id, g.message)
            assert list(g.parameters) == ["position", "orientation", "size", "form"]
    assert 0 < worst <= 1e-12  # measured 1.0e-13 (30-degree arc); 1.3e-15 from 90 degrees


def test_geometric_fit_on_a_thirty_degree_arc_converges(cases):
    """The 30-degree arc (43 points): converged (first-order test) within the default
    iterations, 28 with the geodesic acceleration (174 without, more than the default 100),
    and after the compensated refinement 1.0e-13 of the size from the constructed ellipse
    (2.4e-12 at the float64 fixed point; 1.0e-13 is how far the float64 points' own LS
    ellipse is); the same fit capped at 5 iterations says it has not converged, and why."""
    case = cases["partial-arc"][3]
    assert case.parameters["span_deg"] == 30
    xy = _unrounded(case)
    f = _fit(xy)
    assert f.nit <= 50, f.nit
    assert "compensated residuals" in f.message
    assert _error(f, case.constructed, case.size) <= 1e-12
    short = fit_ellipse(xy, "geometric", max_iter=5)
    assert not short.success and short.message.startswith("not converged: 5 iterations")


def test_the_first_order_test_on_constructed_ellipses(cases):
    """The fit's ``converged`` test (gradient within 64 times its float64 rounding bound)
    holds at the constructed LS ellipse (a stationary point by construction, 1e-13 from
    the float64 points' own) and fails when the major semi-axis moves by 1e-9 of it."""
    from tolerance.ellipse._common import _Scaled
    from tolerance.ellipse._geometric import GRADIENT_TOL, _geom_normal_eqs, _stationarity
    for case in (cases["full"][0], cases["partial-arc"][3], cases["noise"][8]):
        d = _Scaled.from_points(_unrounded(case))
        con = case.constructed
        c = [(float(v) - m) / d.s for v, m in zip(con["center"], d.m)]
        p = np.array(c + [float(v) / d.s for v in con["semi_axes"]] + [float(con["angle"])])
        assert _stationarity(d, p, *_geom_normal_eqs(d, p)) <= GRADIENT_TOL, case.id
        p[2] *= 1 + 1e-9
        assert _stationarity(d, p, *_geom_normal_eqs(d, p)) > GRADIENT_TOL, case.id


def test_geometric_fit_on_short_arcs_against_forty_digits(cases):
    """Against the 40-digit LS ellipse of the same float64 points (the generator's
    Gauss-Newton, another code path), relative to the size plus the centre's distance from
    the origin: within 1e-14 (measured 9e-17 on the 30-degree arc, 3.5e-16 on the 90-degree
    one; the float64 fixed point alone is 2.3e-12 away on the 30-degree arc: the rounding
    of the residuals, of the Jacobian rows and of J^T d, amplified by the arc's
    condition)."""
    import mpmath as mp

    from conformance._ellipse import _DPS, _ls_ellipse
    for case, limit in ((cases["partial-arc"][3], 1e-14), (cases["partial-arc"][2], 1e-14)):
        xy = _unrounded(case)
        con = case.constructed
        with mp.workdps(_DPS):
            pts = [(mp.mpf(x), mp.mpf(y)) for x, y in xy]
            q = [mp.mpf(v) for v in (*con["center"], *con["semi_axes"], con["angle"])]
            cr, sr = mp.cos(q[4]), mp.sin(q[4])
            ts = [mp.atan2((cr * (y - q[1]) - sr * (x - q[0])) / q[3],
                           (cr * (x - q[0]) + sr * (y - q[1])) / q[2]) for x, y in pts]
            ref = [mp.nstr(v, 25) for v in _ls_ellipse(mp, pts, q, ts)[0]]
        lsq = {"center": ref[:2], "semi_axes": ref[2:4], "angle": ref[4]}
        assert _error(_fit(xy), lsq, case.size) <= limit, case.id


def _sse(xy, center, axes, angle):
    return float(np.sum(np.asarray(ellipse_distance(xy, center, axes, angle)) ** 2))


def test_the_constructed_ellipse_is_a_least_squares_minimum(cases):
    """Brute force with another distance code: every parameter moved by +-1e-6 of the size
    (angle: 1e-6 rad) makes the sum of squared orthogonal distances larger, and the RMS of
    those distances is the constructed one."""
    for fam in ("full", "partial-arc", "axis-ratio", "offset"):
        for case in cases[fam][:4]:
            con = case.constructed
            p = [float(v) for v in con["center"]] + [float(v) for v in con["semi_axes"]] + \
                [float(con["angle"])]
            xy = _unrounded(case) - np.array(p[:2])  # translated exactly enough: <= 1e-10
            p0 = [0.0, 0.0] + p[2:]
            base = _sse(xy, p0[:2], p0[2:4], p0[4])
            assert math.sqrt(base / len(xy)) == pytest.approx(float(con["rms"]), rel=1e-6)
            for j in range(5):
                for s in (-1, 1):
                    q = list(p0)
                    q[j] += s * (1e-6 if j == 4 else 1e-6 * case.size)
                    assert _sse(xy, q[:2], q[2:4], q[4]) > base, (case.id, j, s)


def test_the_reference_beats_our_fit_in_forty_digits(cases):
    """On the rounded data of short arcs (where our fit stops short) the 40-digit reference
    has the smaller sum of squares, evaluated exactly from the printed points."""
    import mpmath as mp
    for case in cases["partial-arc"]:
        with mp.workdps(40):
            pts = [[mp.mpf(v) for v in r] for r in case.text]

            def sse(cx, cy, a, b, th):
                cr, sr, total = mp.cos(th), mp.sin(th), 0
                for px, py in pts:
                    dx, dy = px - cx, py - cy
                    u, v = cr * dx + sr * dy, -sr * dx + cr * dy
                    t = _foot_parameter(mp, a, b, u, v, mp.atan2(v / b, u / a),
                                        mp.mpf(10) ** -38)
                    f, n, _ = _geometry(mp, a, b, th, t)
                    total += (n[0] * (dx - f[0]) + n[1] * (dy - f[1])) ** 2
                return total

            ref = case.reference
            r = [mp.mpf(v) for v in ref["center"]] + [mp.mpf(v) for v in ref["semi_axes"]] + \
                [mp.mpf(ref["angle"])]
            fit = fit_ellipse(case.points().values, "geometric")
            ours = [mp.mpf(v) for v in (*fit.center, *fit.semi_axes, fit.angle)]
            best = sse(*r)
            assert best <= sse(*ours), case.id
            assert mp.sqrt(best / len(pts)) == pytest.approx(mp.mpf(ref["rms"]), rel=1e-20)


def _program(case, *, semi_major=0.0, digits=None):
    f = _fit(case.points().values)
    vals = [*f.center, f.semi_axes[0] + semi_major, f.semi_axes[1], f.angle]
    return [repr(float(v)) if digits is None else f"{v:.{digits}f}" for v in vals]


def test_wrong_and_rounded_programs_through_the_cli(tmp_path, capsys):
    suite = tmp_path / "suite"
    assert main(["conformance", "generate", "--element", "ellipse", "--criterion", "LS",
                 "--family", "offset", "--count", "3", "--seed", "7", "--out",
                 str(suite)]) == 0
    docs = [json.loads(p.read_text()) for p in sorted(suite.glob("*.json"))
            if p.name != "manifest.json"]
    fit_lines = (suite / f"{docs[0]['id']}.fit").read_text().split()
    assert len(fit_lines) == 11 and fit_lines[5] == "1"
    from conformance import read_suite
    ids = [d["id"] for d in read_suite(suite)[1]]
    cases = {c.id: c for c in generate("ellipse", "LS", "offset", 3, seed=7)}
    assert sorted(ids) == sorted(cases)
    header = ["id", "center_x", "center_y", "semi_axis_1", "semi_axis_2", "angle"]
    for name, kw, mpe, code in (("wrong", {"semi_major": 1e-6}, [], 4),
                                ("rounded", {"digits": 6}, ["--mpe", "1e-6"], 0)):
        path = tmp_path / f"{name}.csv"
        with open(path, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(header)
            for cid in ids:
                w.writerow([cid] + _program(cases[cid], **kw))
        capsys.readouterr()
        assert main(["conformance", "grade", str(suite), "--results", str(path), "--json"]
                    + mpe) == code
        doc = json.loads(capsys.readouterr().out)
        assert sorted(doc["cases"]) == sorted(ids)
        for cid, g in doc["cases"].items():
            failed = sorted(k for k, p in g["parameters"].items() if not p["passed"])
            assert failed == (["size"] if name == "wrong" else []), (name, cid, g)


def test_grading_rules_on_hand_built_ellipses():
    ref = {"center": ["10", "-5"], "semi_axes": ["4", "2"], "angle": "1.5", "rms": "0.001"}
    unc = {"center": [0.0, 0.0], "semi_axes": [0.0, 0.0], "angle": 0.0, "rms": 0.0}

    def grade(res, **kw):
        return grade_feature("h", "ellipse", ref, res, size=8.0, uncertainty=unc, **kw)

    exact = {"center": [10.0, -5.0], "semi_axes": [4.0, 2.0], "angle": 1.5}
    assert grade(exact).passed and "form" not in grade(exact).parameters
    # the major axis modulo pi: 1.5 - pi is the same axis; swapped axes with angle + pi/2
    assert grade(exact | {"angle": 1.5 - math.pi}).passed
    assert grade(exact | {"semi_axes": [2.0, 4.0], "angle": 1.5 + math.pi / 2}).passed
    assert not grade(exact | {"semi_axes": [2.0, 4.0]}).passed
    # printed digits count: "1.500" stands for [1.4995, 1.5005]; a float is its exact value
    ref["angle"] = "1.5003"
    g = grade(exact | {"angle": "1.500"})
    assert g.passed and g.parameters["orientation"].allowance == pytest.approx(5e-4)
    assert g.parameters["orientation"].value == pytest.approx(3e-4)
    assert not grade(exact | {"angle": 1.5}).passed
    assert not grade(exact | {"angle": "1.5000"}).passed
    ref["angle"] = "1.5"
    # form: graded when the result gives its RMS
    g = grade(exact | {"rms": "0.0011"}, mpe={"form": 1e-5})
    assert g.parameters["form"].value == pytest.approx(1e-4) and not g.passed
    assert grade(exact | {"rms": "0.00100"}).passed
    assert grade({"center": [10.0, -5.0], "angle": 1.5}).message == "result lacks semi_axes"
    with pytest.raises(InvalidInputError, match="center has 2 values"):
        grade(exact | {"center": [10.0, -5.0, 0.0]})
    assert parse_program_output("center_x,center_y,semi_axis_1,semi_axis_2,angle,rms\n"
                                "1,2,3,1,0.5,0.01\n") == {
        "center": ["1", "2"], "semi_axis_1": "3", "semi_axis_2": "1", "angle": "0.5",
        "rms": "0.01"}
    assert parse_program_output('{"center": [1, 2], "semi_axes": [3, 1], "angle": 0.5}') \
        == {"center": ["1", "2"], "semi_axes": ["3", "1"], "angle": "0.5"}


def test_generator_arguments_and_determinism():
    a = generate("ellipse", "LS", "axis-ratio", 2, seed=3, n=8)
    assert a == generate("ellipse", "LS", "axis-ratio", 2, seed=3, n=8)
    assert [c.parameters["axis_ratio"] for c in a] == [0.05, 0.1]
    assert generate("ellipse", "LS", "axis-ratio", 3, seed=3, n=8)[1] == a[1]
    for bad, match in ((dict(criterion="MZ"), "LS only"), (dict(family="polygon"),
                                                          "ellipse family"),
                       (dict(n=5), "n must be")):
        kw = dict(criterion="LS", family="full", n=8) | bad
        with pytest.raises(InvalidInputError, match=match):
            generate("ellipse", kw["criterion"], kw["family"], 1, seed=1, n=kw["n"])


def test_peers_graded_on_ellipses():
    """Every verdict follows the rule recomputed here; our geometric fit passes every case
    of arcs of 90 degrees or more at 1e-9; peers whose library is missing are skipped."""
    from conformance._peers import (ELLIPSE_PEERS, _run, available_peers, ellipse_cases,
                                    grade_peer)
    cs = ellipse_cases(seed=11, counts={"full": 1, "partial-arc": 4, "offset": 1})
    have = {p.name for p in available_peers(ELLIPSE_PEERS)}
    if not {"cv2.fitEllipse", "skimage.measure.EllipseModel"} <= have:
        pytest.skip("OpenCV or scikit-image is not installed (optional peers)")
    for peer in ELLIPSE_PEERS:
        answers = {c.id: _run(peer, c) for c in cs}
        g = grade_peer(peer, cs, mpe_relative=1e-6, answers=answers)
        assert g.graded == len(cs)
        for c in cs:
            cg = g.grades[c.id]
            if not cg.parameters:
                assert cg.message.startswith("raised") and not cg.passed
                continue
            res = answers[c.id]
            ab, th = list(res["semi_axes"]), res["angle"]
            if ab[1] > ab[0]:
                ab, th = ab[::-1], th + math.pi / 2
            ref = c.reference
            d = (th - float(ref["angle"])) % math.pi
            want = {"position": math.dist(res["center"], [float(v) for v in ref["center"]]),
                    "size": max(abs(x - float(y)) for x, y in zip(ab, ref["semi_axes"])),
                    "orientation": min(d, math.pi - d)}
            for k, v in want.items():
                assert cg.parameters[k].value == pytest.approx(v, rel=1e-9, abs=1e-12 * (
                    c.size + max(abs(float(x)) for x in ref["center"])))
    ours = grade_peer(next(p for p in ELLIPSE_PEERS if p.name == "tolerance.ellipse geometric"),
                      [c for c in cs if "span 30" not in c.provenance], mpe_relative=1e-9)
    assert ours.passed == ours.graded


# the worked example of docs/testing.md: a naive algebraic ellipse fit on short arcs
# --------------------------------------------------------------------------------------

def naive_ellipse_fit(points):
    """The algebraic ellipse fit done the obvious way (centred, so no offset trouble): the
    unit-norm conic ``v`` minimising ``|D v|`` over the rows ``(x^2, xy, y^2, x, y, 1)``."""
    from tolerance.ellipse import conic_to_geometric
    m = points.mean(axis=0)
    x, y = (points - m).T
    v = np.linalg.svd(np.column_stack([x * x, x * y, y * y, x, y, np.ones_like(x)]),
                      full_matrices=False)[2][-1]
    g = conic_to_geometric(v)
    return {"center": (g.center[0] + m[0], g.center[1] + m[1]), "semi_axes": g.semi_axes,
            "angle": g.angle}


def test_the_ellipse_strategy_draws_from_the_generator():
    """Cases of tolerance.testing.ellipse_cases are the generator's, moved by an exact
    decimal shift (data and reference centre together); the id reproduces each."""
    from decimal import Decimal
    from fractions import Fraction
    from hypothesis import given, settings
    from tolerance.testing import ellipse_cases, generated_case
    seen = []

    @settings(max_examples=6, database=None)
    @given(ellipse_cases(n=(8, 12), offset=(0, 1e5), outliers=True))
    def prop(case):
        fam = case.family
        assert case.id.startswith(f"ellipse-LS-{fam}-") and fam in ELLIPSE_FAMILIES
        p = case.parameters
        g = generate("ellipse", "LS", fam, p["index"] + 1, p["seed"], n=p["n"])[p["index"]]
        def exact(v):
            return Fraction(Decimal(v))
        shift = [exact(s) for s in p["shift"]]
        assert [[exact(v) for v in r] for r in case.text] == \
            [[exact(v) + s for v, s in zip(r, shift)] for r in g.text]
        assert [exact(v) for v in case.reference["center"]] == \
            [exact(v) + s for v, s in zip(g.reference["center"], shift)]
        assert case.reference["semi_axes"] == g.reference["semi_axes"]
        again = generated_case("ellipse", "LS", fam, seed=p["seed"], index=p["index"],
                               n=p["n"], offset=p["offset_ratio"])
        assert again.reference["semi_axes"] == case.reference["semi_axes"]
        seen.append(fam)

    prop()
    assert len(set(seen)) >= 2


NAIVE_SHRUNK = dict(seed=0, index=1, n=21, offset=0.0)  # what hypothesis shrinks to


def test_a_naive_algebraic_ellipse_fit_is_biased_on_short_arcs():
    """The property a user writes, on 90-degree arcs, fails for the naive fit (at MPE 1e-4
    of the size, 1e-4 rad) and passes for the geometric fit; the case hypothesis shrinks
    the property on every span to (``find``, docs/testing.md: a 180-degree arc of 21
    points) fails orientation only, and the geometric fit passes it: the algebraic
    criterion is the bug."""
    from hypothesis import Phase, given, settings
    from tolerance.testing import assert_fit_within, ellipse_cases, generated_case

    def prop(fit, examples=40):
        @settings(max_examples=examples, database=None, print_blob=False,
                  phases=[Phase.generate])
        @given(ellipse_cases(n=(20, 40), offset=(0, 1e3), spans=90))
        def test(case):  # 90-degree arcs: the naive fit fails 6 in 8 (docs/testing.md)
            assert_fit_within(case, fit(case.points()), rel=1e-4)
        return test

    with pytest.raises(AssertionError, match=r"ellipse-LS-.* fails (orientation|position|size)"):
        prop(naive_ellipse_fit)()
    prop(lambda xy: fit_ellipse(xy, "geometric"), examples=12)()
    from tolerance.testing import grade_fit
    case = generated_case("ellipse", "LS", "partial-arc", **NAIVE_SHRUNK)
    g = grade_fit(case, naive_ellipse_fit(case.points()), rel=1e-4)
    assert case.parameters["span_deg"] == 180 and not g.passed
    assert [k for k, p in g.parameters.items() if not p.passed] == ["orientation"]
    assert_fit_within(case, fit_ellipse(case.points(), "geometric"), rel=1e-9)
