"""Reports of the 3-D elements (sphere, cylinder, cone): the ISO 14253-1 decision on the
proved bracket of the form, the HTML and PDF renderings, and the CLI's output files.

The decision cases use constructed results whose verification carries a chosen bracket:
the expected result follows from the rule itself (conformance only if upper <= T - U,
nonconformance only if lower > T + U), not from our output."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
from html.parser import HTMLParser

import numpy as np
import pytest

import reference
import tolerance
from reference import Verdict, Verification
from reference.solvers.results3d import CylinderResult
from tests.cli_helpers import run, write
from tolerance.report import ElementReport, element_full_report
from tolerance.report._decision import CONFORMANCE_PROVED, NONCONFORMANCE_PROVED, NOT_PROVED
from tolerance.report._element_report import decide_element, verdict_meaning

# the octahedron's vertices with one at 1.01: by symmetry the MZ centre is (0, 0, -c); with
# c = 0.005 the poles are both 1.005 from it and the equator sqrt(1 + c**2), so the MZ
# sphericity is 1.005 - sqrt(1.000025) = 0.00498750... (constructed truth, checked against
# the verifier's bracket); a small, fast input for the renderings and the CLI
_SPHERE = [[1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1.01]]
_MZ = 1.005 - 1.000025 ** 0.5


def _cyl(verdict, lo, hi, form=0.004, method="MZ"):
    """A cylinder result whose verification proves ``lo <= minimum zone <= hi``."""
    ver = Verification(Verdict(verdict), "constructed", lower_bound=lo, upper_bound=hi,
                       slack=1e-13)
    return CylinderResult(method, (0.0, 0.0, 0.0), (0.0, 0.0, 1.0), 5.0, 5.0 - form / 2,
                          5.0 + form / 2, form, verification=ver, bounds=(lo, hi))


@pytest.mark.parametrize("verdict, lo, hi, t, u, expected", [
    ("certified", 0.004, 0.004, "0.005", "0.0005", CONFORMANCE_PROVED),
    ("certified", 0.0045, 0.0045, "0.005", "0.0005", CONFORMANCE_PROVED),  # upper == T - U
    ("certified", 0.0055, 0.0055, "0.005", "0.0005", NOT_PROVED),  # lower == T + U: not >
    ("certified", 0.006, 0.006, "0.005", "0.0005", NONCONFORMANCE_PROVED),
    ("certified", 0.0049, 0.0049, "0.005", "0.0005", NOT_PROVED),  # the uncertainty zone
    # an undecided bracket straddling T decides nothing, whatever the computed zone
    ("undecided", 0.001, 0.0062, "0.005", "0.0005", NOT_PROVED),
    ("undecided", 0.0, 0.0062, "0.005", None, NOT_PROVED),
    # an undecided bracket wholly on one side still proves the decision
    ("undecided", 0.0, 0.003, "0.005", "0.0005", CONFORMANCE_PROVED),
    ("undecided", 0.0057, 0.009, "0.005", "0.0005", NONCONFORMANCE_PROVED),
    # only the upper bound proved (the zone holds every point): [0, upper]
    ("undecided", None, 0.003, "0.005", "0.0005", CONFORMANCE_PROVED),
    ("undecided", None, 0.009, "0.005", "0.0005", NOT_PROVED),
])
def test_decision_on_the_proved_bracket(verdict, lo, hi, t, u, expected):
    d = decide_element("MZ", _cyl(verdict, lo, hi, form=hi), t, u)
    assert d.result == expected
    assert d.value_proved and (float(d.lower), float(d.upper)) == (lo or 0.0, hi)


def test_decision_not_proved_without_a_trusted_bracket():
    # a refuted certificate, a forged bracket (lower > upper), a non-finite bound and the
    # MC reference (its certificate bounds a radius): only the computed value, not proved
    for res, name in ((_cyl("refuted", 0.0, 0.001, form=0.001), "MZ"),
                      (_cyl("certified", 0.003, 0.001, form=0.001), "MZ"),
                      (_cyl("certified", float("nan"), 0.001, form=0.001), "MZ"),
                      (_cyl("certified", 0.001, 0.001, form=0.001, method="MC"), "MC")):
        d = decide_element(name, res, "0.005", "0.0005")
        assert not d.value_proved
        assert d.result == CONFORMANCE_PROVED  # 0.001 + allowance <= 0.0045 computed
        assert "computed value" in d.reason
    # a value at the limit itself is never proved conforming by the allowance
    d = decide_element("LS", _cyl("certified", 0.0, 0.0, form=0.0045, method="LS"),
                       "0.005", "0.0005")
    assert d.result == NOT_PROVED and not d.value_proved
    d = decide_element("MZ", reference.InvalidInputError("no"), "0.005")
    assert d.result == NOT_PROVED and d.value is None


def test_verdict_meanings():
    assert verdict_meaning("undecided", [0.0, 1.0]) == "proved bounds, optimum not decided"
    assert verdict_meaning("certified").startswith("proved optimal")
    assert "refuted" in verdict_meaning("refuted")


class _Page(HTMLParser):
    def __init__(self):
        super().__init__()
        self.h2, self.ids, self.text, self._tag = [], {}, [], None

    def handle_starttag(self, tag, attrs):
        self._tag = tag
        a = dict(attrs)
        if "id" in a:
            self.ids[a["id"]] = tag

    def handle_data(self, data):
        self.text.append(data)
        if self._tag == "h2":
            self.h2.append(data.strip())

    def handle_endtag(self, tag):
        self._tag = None


@pytest.fixture(scope="module")
def sphere_report():
    pts = reference.validate_points([[str(c) for c in p] for p in _SPHERE], dim=3)
    res = {"LS": reference.least_squares_sphere(pts), "MZ": reference.minimum_zone_sphere(pts),
           "MC": reference.minimum_circumscribed_sphere(pts),
           "MI": reference.InvalidInputError("constructed: not evaluated")}
    return element_full_report("sphere", pts, res, units="um", tolerance="0.004",
                               uncertainty="0.0005", meta={"operator": "A. Smith"},
                               date="2026-01-01")


def test_sphere_report_html(sphere_report):
    rep = sphere_report
    assert isinstance(rep, ElementReport)
    # the constructed optimum lies in the verifier's bracket, and 0.0049875 > T + U
    ver = rep.results["MZ"].verification
    assert ver.verdict == Verdict.CERTIFIED
    assert ver.lower_bound - 1e-15 <= _MZ <= ver.upper_bound + 1e-15 and _MZ > 0.0045
    assert rep.decision.result == NONCONFORMANCE_PROVED
    page = rep.to_html()
    p = _Page()
    p.feed(page)
    assert {"Reference spheres", "Decision on the MZ sphericity", "Deviation map",
            "Verification", "Provenance", "Approval"} <= set(p.h2)
    assert p.ids.get("deviation-map") == "svg" and "references" in p.ids
    text = " ".join(p.text)
    assert "input \u00b5m" in text and "A. Smith" in text
    assert "certified: proved optimal for these points" in " ".join(text.split())
    assert "not evaluated: constructed: not evaluated" in text
    assert "nonconformance proved" in text and "<script" not in page
    doc = rep.to_json()
    json.dumps(doc, allow_nan=False)
    assert doc["units"]["input"] == "um" and doc["decision"]["value_proved"] is True
    assert doc["decision"]["result"] == NONCONFORMANCE_PROVED


def test_undecided_bracket_is_stated_as_bounds():
    pts = reference.validate_points([[5, 0, 0], [0, 5, 1], [-5, 0, 2], [0, -5, 3], [5, 0, 4]],
                                    dim=3)
    res = {"LS": _cyl("certified", 0, 0, method="LS"), "MZ": _cyl("undecided", 0.001, 0.0062)}
    rep = element_full_report("cylinder", pts, res, tolerance="0.005")
    assert rep.decision.result == NOT_PROVED
    assert "undecided: proved bounds, optimum not decided" in rep.to_text()
    assert "proved bounds, optimum not decided" in rep.to_html()


@pytest.mark.skipif(shutil.which("pdffonts") is None, reason="poppler-utils (pdffonts) absent")
def test_sphere_report_pdf_fonts_embedded(sphere_report, tmp_path):
    pdf = sphere_report.to_pdf()
    assert pdf.startswith(b"%PDF-") and pdf == sphere_report.to_pdf()  # reproducible
    f = tmp_path / "r.pdf"
    f.write_bytes(pdf)
    info = subprocess.run(["pdfinfo", str(f)], capture_output=True, text=True, check=True)
    assert "Pages:           1" in info.stdout
    fonts = subprocess.run(["pdffonts", str(f)], capture_output=True, text=True,
                           check=True).stdout.splitlines()[2:]
    assert fonts and all("TrueType" in x and x.split()[-5:-2] == ["yes", "yes", "yes"]
                         for x in fonts)
    text = subprocess.run(["pdftotext", str(f), "-"], capture_output=True, text=True,
                          check=True).stdout
    assert "nonconformance proved" in text and "Sphericity evaluation report" in text


def _sphere_file(tmp_path):
    return write(tmp_path, "s.csv", "".join(",".join(map(str, p)) + "\n" for p in _SPHERE))


def test_cli_html_pdf_decision_and_force(tmp_path, capsys):
    f = _sphere_file(tmp_path)
    h, p = tmp_path / "r.html", tmp_path / "r.pdf"
    argv = ("sphere", str(f), "--html", str(h), "--pdf", str(p), "--units", "mm",
            "--meta", "part=P-1")
    rc, out, err = run(capsys, *argv, "--tolerance", "0.004", "--uncertainty", "0.0005")
    assert rc == 5, err  # nonconformance proved: 0.0049875 > 0.0045
    assert "nonconformance proved" in out and h.read_text().startswith("<!DOCTYPE html>")
    assert p.read_bytes().startswith(b"%PDF-") and "P-1" in h.read_text()
    before = h.read_bytes(), p.read_bytes()
    rc, out, err = run(capsys, *argv, "--tolerance", "0.01")
    assert rc == 3 and "--force" in err and out == ""
    assert (h.read_bytes(), p.read_bytes()) == before  # untouched
    rc, out, err = run(capsys, *argv, "--tolerance", "0.01", "--force")
    assert rc == 0, err
    assert "conformance proved" in h.read_text() and h.read_bytes() != before[0]


def test_cli_writes_nothing_on_bad_input(tmp_path, capsys):
    f = _sphere_file(tmp_path)
    bad = write(tmp_path, "bad.csv", "1,2\n3,4\n")
    h = tmp_path / "n.html"
    for argv, code in (((str(bad), "--html", str(h)), 3),
                       ((str(f), "--html", str(h), "--uncertainty", "0.1"), 2),
                       ((str(f), "--html", str(h), "--tolerance", "0.1", "--uncertainty",
                         "0.2"), 2),
                       ((str(f), "--html", str(h), "--pdf", str(tmp_path / "x.txt")), 2)):
        try:
            rc, out, err = run(capsys, "sphere", *argv)
        except SystemExit as exc:  # a usage error, from argparse
            rc, (out, err) = exc.code, capsys.readouterr()
        assert rc == code and "Traceback" not in err and err and out == "", argv
        assert not h.exists()
        assert not (tmp_path / "x.txt").exists()


def test_deviation_map_about_the_mz_zone(sphere_report):
    from tolerance.report._element_report import element_deviations

    e = sphere_report["MZ"]
    dev, lon, lat = element_deviations("sphere", sphere_report.values, e)
    # the deviations about the middle of the zone span exactly the zone (second method:
    # the distances from the centre computed directly)
    r = np.linalg.norm(sphere_report.values - np.asarray(e["center"]), axis=1)
    assert dev.max() - dev.min() == pytest.approx(r.max() - r.min(), rel=1e-9)
    assert dev.max() - dev.min() == pytest.approx(e["form"], rel=1e-6)
    assert np.all((0 <= lon) & (lon < 360)) and np.all(np.abs(lat) <= 90)


def _cylinder_report(heights):
    """A constructed cylinder report: points on the radius-5 cylinder about z at
    ``heights`` (a picture of the references, no solver)."""
    t = np.linspace(0, 2 * np.pi, len(heights), endpoint=False)
    pts = reference.validate_points(np.c_[5 * np.cos(t), 5 * np.sin(t), heights], dim=3)
    res = {"LS": _cyl("certified", 0, 0, method="LS"), "MZ": _cyl("undecided", 0.001, 0.0062),
           "MC": _cyl("undecided", 5.001, 5.003, method="MC")}
    return element_full_report("cylinder", pts, res, tolerance="0.01", meta={"operator": "X"})


def _axis_labels(page):
    svg = page[page.index('<svg id="deviation-map"'):]
    return [float(x) for x in re.findall(r'text-anchor="end">([^<]*)</text>', svg)]


def test_deviation_map_ticks_are_round_values():
    # positions from -4.758 to 5.029: the ticks are the multiples of 2 inside (the old
    # labels were the ends and the middle, 0.1355 here)
    page = _cylinder_report(np.linspace(-4.758, 5.029, 40)).to_html()
    assert _axis_labels(page) == [-4.0, -2.0, 0.0, 2.0, 4.0]
    # every point at one height (a ring): no round step resolves it, the ends are shown
    assert _axis_labels(_cylinder_report(np.full(12, 1e17)).to_html()) == [1e17, 1e17]


def _cone_report():
    """A cone of apex angle 40 degrees (50 points, as in tests/test_cli_elements.py) with
    a limit and a metadata entry."""
    rng = np.random.default_rng(3)
    t, h = rng.uniform(0, 2 * np.pi, 50), rng.uniform(0, 5, 50)
    r = 2.0 + h * np.tan(np.radians(20))
    return tolerance.conicity(np.c_[r * np.cos(t), r * np.sin(t), h], tolerance="0.01",
                              meta={"operator": "X"})


def test_element_html_grid_without_a_browser(sphere_report):
    """The decision and the contacts in the first column of the printed page's grid, the
    deviation map in the second; without a decision the map spans the page."""
    page = sphere_report.to_html()
    grid = page[page.index('<div class="cols">'):page.index("<h2>Verification</h2>")]
    first, second = grid.split('<div class="col">')[1:3]
    assert "<h2>Decision on the MZ sphericity</h2>" in first and 'id="contacts"' in first
    assert 'id="deviation-map"' in second and 'width="92.0mm"' in second
    assert "@media print" in page and "<script" not in page
    pts = reference.validate_points([[str(c) for c in p] for p in _SPHERE], dim=3)
    plain = element_full_report("sphere", pts, {"MZ": reference.minimum_zone_sphere(pts)})
    assert 'class="cols"' not in plain.to_html() and 'width="180.0mm"' in plain.to_html()


def test_element_html_prints_on_one_page_in_chromium(tmp_path, sphere_report):
    from tests.cli_helpers import print_in_chromium

    if shutil.which("chromium") is None or shutil.which("pdfinfo") is None:
        pytest.skip("chromium or pdfinfo not installed (Debian packages chromium, "
                    "poppler-utils)")
    for name, rep in (("sphere", sphere_report), ("cone", _cone_report())):
        page = tmp_path / f"{name}.html"
        page.write_text(rep.to_html(), encoding="utf-8")
        assert print_in_chromium(page, tmp_path / f"{name}.pdf") == 0
        info = subprocess.run(["pdfinfo", str(tmp_path / f"{name}.pdf")],
                              capture_output=True, text=True, check=True).stdout
        assert re.search(r"^Pages:\s+1$", info, re.M), (name, info)


def test_cylinder_html_in_headless_chromium(tmp_path):
    from tests.cli_helpers import print_in_chromium

    if shutil.which("chromium") is None or shutil.which("pdfinfo") is None:
        pytest.skip("chromium or pdfinfo not installed (Debian packages chromium, "
                    "poppler-utils)")
    page = tmp_path / "c.html"
    page.write_text(_cylinder_report(np.linspace(0, 10, 80)).to_html(), encoding="utf-8")
    out = tmp_path / "c.pdf"
    assert print_in_chromium(page, out) == 0
    info = subprocess.run(["pdfinfo", str(out)], capture_output=True, text=True, check=True)
    # the print layout (two-column grid, 7 pt body) fits one A4 page (docs/cli.md)
    assert re.search(r"^Pages:\s+1$", info.stdout, re.M), info.stdout

    box = subprocess.run(["pdftotext", "-bbox", str(out), "-"], capture_output=True,
                         text=True, check=True).stdout
    # every word inside the page's right margin (10 mm of 210): the references table, its
    # coordinates at full precision in their own columns, fits the width
    right = [float(x) for x in re.findall(r'xMax="([0-9.]+)"', box)]
    assert right and max(right) <= (210 - 9.5) / 25.4 * 72
    assert "undecided:" in box or "undecided" in box
