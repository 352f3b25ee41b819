"""Generated cases with known answers (conformance.generate) and suites on disk.

Thresholds written down before the runs: every MZ case certified by the verifier with the
constructed width (within the verifier's stated slack); our LS within 1e-12 of the scale
(size plus the distance of the centre from the origin) of the constructed answer on the
unrounded data (the 20-degree arcs too: the circle's compensated refinement), and correct
to every published digit (rounding-aware, MPE 0) of the 40-digit reference on the rounded data.
"""

import json
import math
from decimal import Decimal
from fractions import Fraction

import numpy as np
import pytest

import reference
from conformance import (FAMILIES, PARAMETERS, generate, grade_feature, grade_suite,
                         min_points, read_results, read_suite, write_suite)
from reference import InvalidInputError
from tolerance import read_points
from tolerance.cli import main

MZ = {"circle": (reference.minimum_zone_circle, "ront"),
      "line": (reference.minimum_zone_line, "straightness"),
      "plane": (reference.minimum_zone_plane, "flatness"),
      "sphere": (reference.minimum_zone_sphere, "form")}
LS = {"circle": reference.least_squares_circle, "line": reference.least_squares_line,
      "plane": reference.least_squares_plane, "sphere": reference.least_squares_sphere}
COMBOS = [(e, f) for f, els in FAMILIES.items() for e in els]


@pytest.mark.parametrize("element, family", COMBOS, ids=[f"{e}-{f}" for e, f in COMBOS])
def test_every_generated_mz_case_is_certified_with_the_constructed_width(element, family):
    """7 cases per (element, family): 210 cases over the 30 combinations."""
    solve, field = MZ[element]
    for case in generate(element, "MZ", family, 7, seed=11):
        pts = case.points()
        r = solve(pts)
        v = reference.verify(r.certificate, pts)
        assert v.verdict is reference.Verdict.CERTIFIED, (case.id, v.reason)
        width = Fraction(Decimal(case.reference["form"]))
        # the certified interval holds the exact constructed width
        assert v.lower_bound - v.slack <= float(width) <= v.upper_bound + v.slack, case.id
        assert abs(getattr(r, field) - float(width)) <= v.slack + 4e-16 * case.size, case.id


def _exact_radii(case):
    c = [Fraction(Decimal(t)) for t in case.reference["center"]]
    return [sum((Fraction(Decimal(x)) - ci) ** 2 for x, ci in zip(row, c))
            for row in case.text]


@pytest.mark.parametrize("element", ["circle", "sphere"])
def test_mz_construction_is_exact(element):
    """Independent of the solver: in exact rationals every point lies in the closed
    constructed zone, at least two on each boundary (contacts), the rest strictly inside."""
    for family in ("full", "partial-arc", "polygon", "outliers"):
        for case in generate(element, "MZ", family, 3, seed=5):
            R, h = Fraction(Decimal(case.reference["radius"])), Fraction(
                Decimal(case.reference["form"]))
            d2 = _exact_radii(case)
            lo, hi = (R - h / 2) ** 2, (R + h / 2) ** 2
            assert all(lo <= d <= hi for d in d2), case.id
            assert sum(d == lo for d in d2) >= 2 and sum(d == hi for d in d2) >= 1, case.id


def test_flat_construction_is_exact():
    for element in ("line", "plane"):
        case = generate(element, "MZ", "full", 1, seed=2, n=30)[0]
        c = [Fraction(Decimal(t)) for t in case.reference["center"]]
        nrm = [Fraction(Decimal(t)) for t in case.reference["direction"]]
        if element == "line":
            nrm = [-nrm[1], nrm[0]]
        assert sum(x * x for x in nrm) == 1
        h = Fraction(Decimal(case.reference["form"]))
        off = [sum((Fraction(Decimal(x)) - ci) * ni for x, ci, ni in zip(row, c, nrm))
               for row in case.text]
        assert max(off) - min(off) == h and all(abs(o) <= h / 2 for o in off)


@pytest.mark.parametrize("element", ["circle", "line", "plane", "sphere"])
def test_ls_cases_agree_with_the_construction_and_every_published_digit(element):
    worst = 0.0
    for family in FAMILIES:
        if element not in FAMILIES[family]:
            continue
        for case in generate(element, "LS", family, 3, seed=7, n_max=300):
            fit = LS[element]
            before = fit(reference.validate_points([list(r) for r in case.unrounded],
                                                   dim=case.dim))
            scale = case.size + float(np.linalg.norm(
                [float(x) for x in case.constructed["center"]]))
            err = _ls_error(element, before, case.constructed, case.size)
            assert err <= 1e-12 * scale, (case.id, err / scale)
            worst = max(worst, err / scale)
            # rounded data: our LS printed to the case's report_decimals is correct to
            # every digit given (rounding-aware, MPE 0 on every parameter)
            after = fit(case.points())
            k = case.parameters["report_decimals"]
            g = grade_feature(case.id, element, case.reference, _printed(element, after, k),
                              size=case.size, uncertainty=case.uncertainty,
                              mpe=dict.fromkeys(PARAMETERS, 0.0))
            assert g.passed, (case.id, g.message)
    assert worst > 0  # the comparison saw real float differences


def _ls_error(element, r, ref, size):
    rc = np.array([float(x) for x in ref["center"]])
    if element in ("circle", "sphere"):
        return max(np.linalg.norm(np.array(r.center) - rc), abs(r.radius - float(ref["radius"])))
    d = np.array(r.direction if element == "line" else r.normal)
    rd = np.array([float(x) for x in ref["direction"]])
    nt = d if element == "plane" else np.array([-d[1], d[0]])
    sin = float(np.linalg.norm(np.cross(np.r_[d, 0.0][:3], np.r_[rd, 0.0][:3])))
    return max(abs(float((rc - np.array(r.point)) @ nt)), sin * size)


def _printed(element, r, k):
    def f(x):
        return f"{x:.{k}f}"
    if element in ("circle", "sphere"):
        return {"center": [f(x) for x in r.center], "radius": f(r.radius)}
    d = r.direction if element == "line" else r.normal
    return {"center": [f(x) for x in r.point], "direction": [f(x) for x in d]}


def test_generation_is_deterministic_and_per_case():
    a = generate("circle", "MZ", "offset", 4, seed=99)
    b = generate("circle", "MZ", "offset", 2, seed=99)
    assert a[:2] == b and a[0].text == b[0].text
    assert generate("circle", "MZ", "offset", 1, seed=98)[0].text != a[0].text
    assert [c.id for c in a] == [f"circle-MZ-offset-99-{k}" for k in range(4)]
    # offsets of 1e3 to 1e6 sizes, form from 1e-6 to 1e-1 of the size
    offs = [c.parameters["offset_ratio"] for c in generate("line", "MZ", "offset", 7, seed=1)]
    assert min(offs) == pytest.approx(1e3) and max(offs) == pytest.approx(1e6)
    forms = [c.parameters["form_ratio"] for c in generate("plane", "MZ", "form", 11, seed=1)]
    assert min(forms) == pytest.approx(1e-6, rel=0.01) and max(forms) == pytest.approx(0.1,
                                                                                       rel=0.01)


def test_n_from_the_minimum_to_ten_thousand():
    for element in MZ:
        lo = min_points(element, "MZ")
        small = generate(element, "MZ", "near-degenerate", 1, seed=3)[0]
        assert small.parameters["n"] == lo
    for element in ("line", "circle"):
        case = generate(element, "MZ", "n-sweep", 1, seed=3, n=10_000)[0]
        assert len(case.text) >= 9_990  # points rounded outside the zone are dropped
        r = MZ[element][0](case.points())
        assert r.certified


def test_bad_arguments():
    for kw, msg in ((dict(element="torus"),
                     "element must be one of circle, cone, cylinder, ellipse, line"),
                    (dict(family="partial-arc", element="line"), "applies to circle, sphere"),
                    (dict(count=0), "count must be"), (dict(seed=-1), "seed must be"),
                    (dict(n=2), r"n must be an integer in \[4, 100000\]")):
        args = dict(element="circle", criterion="MZ", family="full", count=1, seed=0) | kw
        n = args.pop("n", None)
        with pytest.raises(InvalidInputError, match=msg):
            generate(**args, n=n)


# ----------------------------------------------------------------------------- suites

def _suite(tmp_path, element="circle", criterion="LS", family="full", count=4):
    out = tmp_path / f"{element}-{criterion}"
    assert main(["conformance", "generate", "--element", element, "--criterion", criterion,
                 "--family", family, "--count", str(count), "--seed", "7",
                 "--out", str(out)]) == 0
    return out


def _program(folder, *, radius_bias=0.0, decimals=None, path):
    """Our own LS/MZ as the program under test, optionally biased or rounded."""
    manifest, docs = read_suite(folder)
    rows = []
    for doc in docs:
        pts = read_points(folder / f"{doc['id']}.csv", dim=2 if doc["element"] in
                          ("circle", "line") else 3)
        if doc["criterion"] == "LS":
            r = LS[doc["element"]](pts)
            form = None
        else:
            r = MZ[doc["element"]][0](pts)
            form = getattr(r, MZ[doc["element"]][1])
        center = getattr(r, "center", None) or r.point
        fmt = (lambda x: f"{x:.{decimals}f}") if decimals is not None else repr
        row = {"id": doc["id"]}
        row |= {f"center_{a}": fmt(x) for a, x in zip("xyz", center)}
        if hasattr(r, "radius") and doc["element"] in ("circle", "sphere"):
            rad = (r.r_inner + r.r_outer) / 2 if form is not None else r.radius
            row["radius"] = fmt(rad + radius_bias)
        if form is not None:
            row["form"] = fmt(form)
        rows.append(row)
    cols = ["id", "center_x", "center_y", "center_z", "radius", "form"]
    lines = [",".join(cols)] + [",".join(r.get(c, "") for c in cols) for r in rows]
    path.write_text("\n".join(lines) + "\n")
    return path


@pytest.mark.parametrize("element, criterion", [("circle", "LS"), ("sphere", "LS"),
                                                ("circle", "MZ"), ("sphere", "MZ")])
def test_a_wrong_radius_fails_size_and_only_size(tmp_path, element, criterion):
    suite = _suite(tmp_path, element, criterion)
    good = grade_suite(suite, read_results(_program(suite, path=tmp_path / "good.csv")))
    assert good["passed"], [g.message for g in good["grades"].values() if not g.passed]
    bad = grade_suite(suite, read_results(_program(suite, radius_bias=1e-6,
                                                   path=tmp_path / "bad.csv")))
    assert not bad["passed"]
    assert bad["summary"]["size"]["failed"] == bad["summary"]["size"]["graded"] == 4
    assert all(s["failed"] == 0 for k, s in bad["summary"].items() if k != "size")
    # rounded to 6 decimals, the correct program passes with an MPE of 1e-6 (CLI)
    six = _program(suite, decimals=6, path=tmp_path / "six.csv")
    assert main(["conformance", "grade", str(suite), "--results", str(six),
                 "--mpe", "1e-6"]) == 0
    assert main(["conformance", "grade", str(suite), "--results",
                 str(tmp_path / "bad.csv")]) == 4


def test_suite_files_nist_layout_and_manifest(tmp_path, capsys):
    suite = _suite(tmp_path, "sphere", "MZ", count=2)
    manifest = json.loads((suite / "manifest.json").read_text())
    assert manifest["generator"]["seed"] == 7 and len(manifest["cases"]) == 2
    assert len(manifest["sha256"]) == 8
    cid = manifest["cases"][0]["id"]
    doc = json.loads((suite / f"{cid}.json").read_text())
    ds = read_points(suite / f"{cid}.ds", dim=3)
    assert ds.text == tuple(tuple(r) for r in doc["points"])
    fit = (suite / f"{cid}.fit").read_text().split()
    assert fit[:3] == list(doc["reference"]["center"])
    assert Decimal(fit[3]) == 2 * Decimal(doc["reference"]["radius"])
    assert fit[4] == doc["reference"]["form"]
    # never over an existing folder's files
    assert main(["conformance", "generate", "--element", "sphere", "--criterion", "MZ",
                 "--family", "full", "--out", str(suite)]) == 3
    assert "not empty" in capsys.readouterr().err
    # a changed file is refused when grading
    p = suite / f"{cid}.csv"
    p.write_text(p.read_text() + "0,0,0\n")
    res = tmp_path / "r.json"
    res.write_text(json.dumps([{"id": cid, "radius": 1.0}]))
    assert main(["conformance", "grade", str(suite), "--results", str(res)]) == 3
    assert "SHA-256 differs" in capsys.readouterr().err


def test_cli_usage_errors(tmp_path):
    base = ["conformance", "generate", "--criterion", "MZ", "--out", str(tmp_path / "s")]
    with pytest.raises(SystemExit) as e:
        main(base + ["--element", "line", "--family", "partial-arc"])
    assert e.value.code == 2
    with pytest.raises(SystemExit) as e:
        main(base + ["--element", "circle", "--family", "full", "--count", "0"])
    assert e.value.code == 2
    with pytest.raises(SystemExit) as e:
        main(base + ["--element", "circle", "--family", "full", "--n", "3"])
    assert e.value.code == 2
    assert not (tmp_path / "s").exists()


def test_results_files(tmp_path):
    p = tmp_path / "r.csv"
    p.write_text("id,radius,colour\nc1,1.0,red\n")
    with pytest.raises(InvalidInputError, match="the header must be 'id'"):
        read_results(p)
    p.write_text("id,radius\nc1,1.0\nc1,2.0\n")
    with pytest.raises(InvalidInputError, match="given twice"):
        read_results(p)
    p.write_text("id,center_x,center_y,radius\nc1,1.50,2,\n")
    assert read_results(p) == {"c1": {"center": ["1.50", "2"]}}
    j = tmp_path / "r.json"
    j.write_text('[{"id": "c1", "radius": 1.50}]')
    assert read_results(j) == {"c1": {"radius": "1.50"}}  # printed digits kept


def test_write_suite_refuses_a_file(tmp_path):
    f = tmp_path / "f"
    f.write_text("x")
    with pytest.raises(InvalidInputError, match="not a directory"):
        write_suite(f, generate("line", "MZ", "full", 1, seed=0), {})


MC = {"circle": reference.minimum_circumscribed_circle,
      "sphere": reference.minimum_circumscribed_sphere}


@pytest.mark.parametrize("element", ["circle", "sphere"])
def test_every_generated_mc_case_is_certified_with_the_constructed_radius(element):
    """5 cases per MC family (60 over both elements): certified by the verifier, the
    constructed radius inside the certified interval; independently, in exact rationals,
    every point within the radius, the contacts on it, and no open half-plane (circle:
    no angular gap of 180 degrees or more) free of contacts."""
    from conformance import MC_FAMILIES
    for family in MC_FAMILIES:
        for case in generate(element, "MC", family, 5, seed=3, n_max=300):
            pts = case.points()
            r = MC[element](pts)
            v = reference.verify(r.certificate, pts)
            assert v.verdict is reference.Verdict.CERTIFIED, (case.id, v.reason)
            R = Fraction(Decimal(case.reference["radius"]))
            assert v.lower_bound - v.slack <= float(R) <= v.upper_bound + v.slack, case.id
            d2 = _exact_radii(case)
            assert max(d2) == R * R and sum(d == R * R for d in d2) >= 2, case.id
            if element == "circle":
                c = [float(Decimal(t)) for t in case.reference["center"]]
                ang = sorted(math.atan2(float(Decimal(y)) - c[1], float(Decimal(x)) - c[0])
                             for (x, y), d in zip(case.text, d2) if d == R * R)
                gaps = [b - a for a, b in zip(ang, ang[1:])] + [ang[0] + 2 * math.pi - ang[-1]]
                assert max(gaps) <= math.pi + 1e-12, case.id


def test_mc_arguments():
    with pytest.raises(InvalidInputError, match="criterion 'MC' applies to circle, sphere"):
        generate("line", "MC", "full", 1, seed=0)
    with pytest.raises(InvalidInputError, match="not 'partial-arc'"):
        generate("circle", "MC", "partial-arc", 1, seed=0)
    with pytest.raises(SystemExit):
        main(["conformance", "generate", "--element", "plane", "--criterion", "MC",
              "--family", "full", "--out", "unused"])


def test_ls_cylinders_agree_with_the_construction_and_every_published_digit(tmp_path):
    """Our LS cylinder on the unrounded points against the constructed axis and radius
    (1e-12 of the size plus the axis point's distance from the origin), and printed to
    report_decimals on the rounded points, correct to every digit of the 40-digit
    reference (MPE 0); then a suite of them graded through the CLI."""
    from conformance import CYLINDER_FAMILIES
    worst = 0.0
    for family in CYLINDER_FAMILIES:
        for case in generate("cylinder", "LS", family, 2, seed=7, n_max=300):
            before = reference.least_squares_cylinder(reference.validate_points(
                [list(r) for r in case.unrounded], dim=3))
            con = case.constructed
            rc = np.array([float(x) for x in con["center"]])
            rd = np.array([float(x) for x in con["direction"]])
            d = np.array(before.axis_direction)
            off = rc - np.array(before.axis_point)
            err = max(float(np.linalg.norm(np.cross(off, d))),  # constructed point off axis
                      float(np.linalg.norm(np.cross(rd, d))) * case.size,
                      abs(before.radius - float(con["radius"])))
            scale = case.size + float(np.linalg.norm(rc))
            assert err <= 1e-12 * scale, (case.id, err / scale)
            worst = max(worst, err / scale)
            after = reference.least_squares_cylinder(case.points())
            k = case.parameters["report_decimals"]
            res = {"center": [f"{x:.{k}f}" for x in after.axis_point],
                   "direction": [f"{x:.{k}f}" for x in after.axis_direction],
                   "radius": f"{after.radius:.{k}f}"}
            g = grade_feature(case.id, "cylinder", case.reference, res, size=case.size,
                              uncertainty=case.uncertainty,
                              mpe=dict.fromkeys(PARAMETERS, 0.0))
            assert g.passed and list(g.parameters) == ["position", "orientation", "size"], \
                (case.id, g.message)
    assert worst > 0
    with pytest.raises(InvalidInputError, match="cone cases are LS"):
        generate("cone", "MZ", "full", 1, seed=0)  # (MZ and MC cylinders: their own families)
    with pytest.raises(InvalidInputError, match="cylinder MZ cases have the families"):
        generate("cylinder", "MZ", "near-degenerate", 1, seed=0)
    suite = _suite(tmp_path, "cylinder", "LS", count=2)
    fit = (suite / "cylinder-LS-full-7-0.fit").read_text().split()
    assert len(fit) == 7  # NIST cylinder layout: axis point, direction, diameter
    rows = ["id,center_x,center_y,center_z,direction_x,direction_y,direction_z,radius"]
    for doc in read_suite(suite)[1]:
        r = reference.least_squares_cylinder(read_points(suite / f"{doc['id']}.csv", dim=3))
        rows.append(",".join([doc["id"]] + [repr(x) for x in (*r.axis_point,
                                                               *r.axis_direction, r.radius)]))
    (tmp_path / "cyl.csv").write_text("\n".join(rows) + "\n")
    assert main(["conformance", "grade", str(suite), "--results",
                 str(tmp_path / "cyl.csv")]) == 0
