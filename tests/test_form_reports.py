"""Straightness and flatness reports: values against constructed truths and hand
computations, the ISO 14253-1 decision and exit codes, the profile plot and deviation map
(SVG and PDF), the output-file rules, and the page in a real browser."""

from __future__ import annotations

import dataclasses
import html.parser
import json
import math
import shutil
import subprocess

import numpy as np
import pytest

import reference
import tolerance
from reference import Verdict, Verification
from tolerance.cli import EXIT_INVALID_INPUT, EXIT_NOT_CERTIFIED, EXIT_OK, EXIT_USAGE
from tolerance.cli._main import EXIT_OUT_OF_TOLERANCE
from tolerance.report._flat_plot import colour, map_geometry, profile_geometry
from tolerance.report._flat_report import flat_report
from cli_helpers import print_in_chromium, run, write

H = "0.004"  # the constructed zone's width (mm)


def zone_line_rows(n=41, seed=0):
    """Points 1000 mm from the origin in a strip of width H about y = 500: 0, n//2 and n-1
    on its edges (+, -, +: the Chebyshev alternation, so the strip is the minimum zone),
    the others strictly inside; decimal text, so the truth is exact."""
    rng = np.random.default_rng(seed)
    h = float(H)
    e = rng.uniform(-0.4 * h, 0.4 * h, n)
    e[0], e[n // 2], e[-1] = h / 2, -h / 2, h / 2
    s = np.linspace(0, 100, n)
    text = [(f"{1000 + a:.3f}", f"{500 + b:.6f}") for a, b in zip(s, e)]
    exact = np.array([[float(a), float(b) - 500] for a, b in text])
    return text, exact


def twist_rows():
    """Four corners of a unit square, two opposite ones 0.01 high, and the centre at
    0.004: the minimum zone is the slab 0 <= z <= 0.01 (the two diagonals cross)."""
    return [["0", "0", "0"], ["1", "0", "0.01"], ["0", "1", "0.01"], ["1", "1", "0"],
            ["0.5", "0.5", "0.004"]]


class _Tags(html.parser.HTMLParser):
    """Every start tag with its attributes; fails on a tag closed that was not open."""

    VOID = {"meta", "br", "line", "circle", "rect", "polyline", "polygon", "path", "img"}

    def __init__(self):
        super().__init__()
        self.tags, self.stack = [], []

    def handle_starttag(self, tag, attrs):
        self.tags.append((tag, dict(attrs)))
        if tag not in self.VOID:
            self.stack.append(tag)

    def handle_startendtag(self, tag, attrs):
        self.tags.append((tag, dict(attrs)))

    def handle_endtag(self, tag):
        if tag in self.VOID:
            return
        assert self.stack and self.stack[-1] == tag, f"</{tag}> closes {self.stack[-1:]}"
        self.stack.pop()


def parse(page):
    p = _Tags()
    p.feed(page)
    p.close()
    assert p.stack == [], p.stack
    return p.tags


# ---------------------------------------------------------------- values


def test_strt_of_a_constructed_zone_and_its_parameters():
    text, e = zone_line_rows()
    rep = tolerance.straightness(text)
    mz = rep["MZ"]
    assert mz["verdict"] == "certified"
    assert mz["straightness"] == pytest.approx(float(H), rel=1e-12)
    assert sorted(mz["contacts"]) == [0, 20, 40]
    p = mz["parameters"]
    # about the MZ the median line is y = 500: STRp = STRv = H / 2, STRq the rms of e
    assert p["STRt"] == pytest.approx(float(H), rel=1e-9)
    assert p["STRp"] == pytest.approx(float(H) / 2, rel=1e-9)
    assert p["STRv"] == pytest.approx(float(H) / 2, rel=1e-9)
    assert p["STRq"] == pytest.approx(math.sqrt(np.mean(e[:, 1] ** 2)), rel=1e-6)
    # the LS line is never thinner than the minimum zone
    assert rep["LS"]["straightness"] >= mz["straightness"]
    # a rigid motion changes neither the width nor the plot's zone
    a = math.radians(30)
    rot = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
    moved = tolerance.straightness(e @ rot.T + [250.0, -40.0])
    assert moved["MZ"]["straightness"] == pytest.approx(float(H), rel=1e-9)
    g = profile_geometry(moved)
    lines = dict(g.lines)
    gap = (lines["MZ upper"][:, 1] - lines["MZ lower"][:, 1]) / g.y_scale
    assert gap == pytest.approx([float(H)] * 2, rel=1e-6)


def test_fltq_by_hand_on_the_twist():
    rep = tolerance.flatness(twist_rows())
    mz = rep["MZ"]
    assert mz["verdict"] == "certified"
    # median plane z = 0.005: deviations -5, 5, 5, -5, -1 (thousandths)
    q = math.sqrt((4 * 0.005 ** 2 + 0.001 ** 2) / 5)
    assert mz["parameters"] == pytest.approx(
        {"FLTt": 0.01, "FLTp": 0.005, "FLTv": 0.005, "FLTq": q}, rel=1e-9)
    assert sorted(mz["contacts"]) == [0, 1, 2, 3]


@pytest.mark.parametrize("t, u, result", [
    ("0.005", "0.0005", "conformance proved"),        # 0.004 <= 0.0045
    ("0.0042", "0.0005", "not proved either way"),    # 0.0037 < 0.004 <= 0.0047
    ("0.003", "0.0005", "nonconformance proved"),     # 0.004 > 0.0035
])
def test_decision_zones(t, u, result):
    rep = tolerance.straightness(zone_line_rows()[0], tolerance=t, uncertainty=u)
    d = rep.decision
    assert d.result == result and d.value_proved and d.reference == "MZ"
    assert d.lower <= d.value <= d.upper
    assert rep.to_json()["decision"]["result"] == result
    text = rep.to_text()
    # the computation and the part in separate words
    assert "computation   MZ certified: the zone is proved minimal" in text
    assert f"part          {result}" in text


def test_decision_on_a_forged_verification_is_not_proved():
    pts = reference.validate_points(zone_line_rows()[0])
    ls, mz = reference.least_squares_line(pts), reference.minimum_zone_line(pts)
    fake = Verification(Verdict.REFUTED, "forged", lower_bound=0.0, upper_bound=0.0)
    res = {"LS": ls, "MZ": dataclasses.replace(mz, verification=fake)}
    rep = flat_report("line", pts, res, tolerance="0.005")
    # the computed value may still decide, but never as a proved bracket
    assert not rep.decision.value_proved
    assert "not proved" in rep.to_text() and "refuted" in rep.to_html()
    from tolerance.cli._line import exit_status
    assert exit_status(rep) == EXIT_NOT_CERTIFIED
    # a certified verdict of a zone measured along an axis does not prove the ISO width
    res = {"LS": ls, "MZ": reference.minimum_zone_line(pts, direction="y")}
    assert not flat_report("line", pts, res, tolerance="0.005").decision.value_proved


def test_units_and_rounding():
    rep = tolerance.straightness(zone_line_rows()[0], report_units="um", tolerance="5",
                                 meta={"drawing": "D-7"})
    assert rep.form_units == "um" and rep.decision.units == "um"
    # decimal input to 0.000001 mm: 1e-3 um, 3 decimals in um
    assert rep.form_decimals == 3 and rep.fmt_form(rep["MZ"]["straightness"]) == "4.000"
    assert rep.to_json()["units"]["form"] == "um"
    row = next(r for r in rep.to_text().splitlines() if r.startswith("MZ "))
    assert row.split()[-2:] == ["4.000", "certified"]  # the text: the same rule and unit
    page = rep.to_html()
    assert "\u00b5m" in page and "D-7" in page
    # digits override; the JSON keeps full precision
    rep2 = tolerance.straightness(zone_line_rows()[0], digits=1)
    assert rep2.fmt_form(rep2["MZ"]["straightness"]) == "0.0"
    assert rep2.to_json()["references"]["MZ"]["straightness"] == pytest.approx(0.004)


def test_extreme_scale_prints_short_numbers():
    rng = np.random.default_rng(3)
    t = np.linspace(0, 10, 30)
    pts = np.c_[t, 0.01 * rng.standard_normal(30)] * 1e140
    rep = tolerance.straightness(pts)
    shown = rep.fmt_form(rep["MZ"]["straightness"])
    assert len(shown) < 30 and float(shown) == pytest.approx(rep["MZ"]["straightness"],
                                                              rel=1e-6)
    assert "id=\"profile-plot\"" in rep.to_html()


# ---------------------------------------------------------------- plots


def test_profile_svg_has_the_zone_lines_a_width_apart():
    text, _ = zone_line_rows()
    rep = tolerance.straightness(text)
    g = profile_geometry(rep)
    lines = dict(g.lines)
    # the MZ lines' vertical distance in the plot is the width (n . m ~ 1), at both ends
    gap = (lines["MZ upper"][:, 1] - lines["MZ lower"][:, 1]) / g.y_scale
    assert gap == pytest.approx([float(H)] * 2, rel=1e-6)
    assert np.allclose(lines["LS"][:, 1], lines["LS"][0, 1])  # LS: e = 0, horizontal
    tags = parse(rep.to_html())
    svg = [a for t, a in tags if t == "svg" and a.get("id") == "profile-plot"]
    assert len(svg) == 1
    zone = [a for t, a in tags if t == "polyline" and "zone-line" in a.get("class", "")]
    assert len(zone) == 2 and any(a.get("class") == "ls-line" for t, a in tags)
    contacts = [a for t, a in tags if t == "circle" and "contact" in a.get("class", "")]
    assert len(contacts) == 3
    assert {a["class"] for a in contacts} == {"contact upper", "contact lower"}
    assert "magnification: vertical" in rep.to_html()


def test_deviation_map_colours_and_contacts():
    rng = np.random.default_rng(5)
    xy = rng.uniform(-20, 20, (150, 2))
    z = 0.002 * np.sin(xy[:, 0] / 6) + 0.0003 * rng.standard_normal(150)
    rep = tolerance.flatness(np.c_[xy, z + 0.01 * xy[:, 0]], report_units="um")
    g = map_geometry(rep)
    width = rep["MZ"]["flatness"]
    assert g.e_max - g.e_min == pytest.approx(width, rel=1e-9)
    assert len(g.dots) == 150 and g.triangles is not None
    # every contact sits at an end of the colour scale
    pts = np.asarray(rep.values)
    for which, x, y in g.contacts:
        k = int(np.argmin(np.hypot(g.dots[:, 0] - x, g.dots[:, 1] - y)))
        assert g.dot_colours[k] == colour(1.0 if which == "upper" else 0.0)
    assert len(g.contacts) == len(rep["MZ"]["contacts"]) == 4 and pts.shape == (150, 3)
    tags = parse(rep.to_html())
    assert sum(1 for t, a in tags if a.get("class") == "dot") == 150
    assert any(a.get("id") == "colour-bar" for t, a in tags)
    assert "MZ zone: two parallel planes" in rep.to_html()


def test_map_of_many_points_is_decimated_and_keeps_contacts():
    rng = np.random.default_rng(1)
    xy = rng.uniform(0, 100, (6000, 2))
    rep = tolerance.flatness(np.c_[xy, 1e-3 * rng.standard_normal(6000)])
    g = map_geometry(rep)
    assert g.triangles is None and len(g.dots) <= 3000 + 4
    assert len(g.contacts) == len(rep["MZ"]["contacts"])


def test_spatial_line_has_no_profile_plot():
    t = np.linspace(0, 10, 20)
    rng = np.random.default_rng(2)
    rep = tolerance.straightness(np.c_[t, 2 * t, 3 * t] + 1e-3 * rng.standard_normal((20, 3)))
    assert rep["MZ"]["verdict"] == "undecided" and profile_geometry(rep) is None
    # the cylinder's width is an upper bound, not the proved minimum zone
    assert not tolerance.straightness(rep.values, tolerance=1).decision.value_proved
    assert "No profile plot for a spatial line" in rep.to_html()


# ---------------------------------------------------------------- PDF and browser


def _pdf_checks(pdf, tmp_path, name):
    f = tmp_path / f"{name}.pdf"
    f.write_bytes(pdf)
    assert pdf.startswith(b"%PDF-") and pdf.rstrip().endswith(b"%%EOF")
    if shutil.which("pdffonts") is None or shutil.which("pdftoppm") is None:
        pytest.skip("poppler-utils (pdffonts, pdftoppm) not installed")
    fonts = subprocess.run(["pdffonts", str(f)], capture_output=True, text=True,
                           check=True).stdout.splitlines()[2:]
    assert fonts and all(row.split()[-5] == "yes" for row in fonts), fonts  # emb
    subprocess.run(["pdftoppm", "-r", "40", "-png", str(f), str(tmp_path / name)], check=True)
    pages = sorted(tmp_path.glob(f"{name}-*.png"))
    assert len(pages) == 1
    return pages[0]


def test_pdf_pages_fonts_and_vector_plot(tmp_path):
    pytest.importorskip("matplotlib")
    line = tolerance.straightness(zone_line_rows()[0], tolerance="0.005")
    plane = tolerance.flatness(twist_rows(), tolerance="0.02")
    pdf = line.to_pdf()
    assert pdf == line.to_pdf()  # no creation date: the same bytes
    assert b"/Subtype /Image" not in pdf  # the profile is vector paths
    _pdf_checks(pdf, tmp_path, "line")
    _pdf_checks(plane.to_pdf(), tmp_path, "plane")


def test_html_in_headless_chromium(tmp_path):
    if shutil.which("chromium") is None or shutil.which("pdftoppm") is None:
        pytest.skip("chromium or pdftoppm not installed (Debian packages chromium, "
                    "poppler-utils)")
    # one A4 page each (the print CSS of the roundness report: docs/cli.md)
    for name, rep in (("plane", tolerance.flatness(twist_rows(), tolerance="0.02")),
                      ("line", tolerance.straightness(zone_line_rows()[0], tolerance="0.02",
                                                      meta={"operator": "X"}))):
        page = tmp_path / f"{name}.html"
        page.write_text(rep.to_html(), encoding="utf-8")
        out = tmp_path / f"{name}.pdf"
        assert print_in_chromium(page, out) == 0 and out.stat().st_size > 1000
        subprocess.run(["pdftoppm", "-r", "30", "-png", str(out), str(tmp_path / name)],
                       check=True)
        assert len(sorted(tmp_path.glob(f"{name}-*.png"))) == 1, name


# ---------------------------------------------------------------- command line


def _line_file(tmp_path):
    return write(tmp_path, "l.csv", "".join(f"{a},{b}\n" for a, b in zone_line_rows()[0]))


def test_line_cli_writes_html_and_pdf_and_refuses_to_replace(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    f = _line_file(tmp_path)
    h, p = tmp_path / "r.html", tmp_path / "r.pdf"
    argv = ["line", str(f), "--html", str(h), "--pdf", str(p), "--tolerance", "5",
            "--uncertainty", "0.5", "--units", "mm", "--report-units", "um",
            "--meta", "operator=A. Smith"]
    rc, out, err = run(capsys, *argv)
    assert rc == EXIT_OK, err
    assert "conformance proved" in out and "meta: operator: A. Smith" in out
    page = h.read_text(encoding="utf-8")
    assert "A. Smith" in page and 'id="decision"' in page and p.read_bytes()[:5] == b"%PDF-"
    before = h.read_bytes()
    rc, out, err = run(capsys, *argv)
    assert rc == EXIT_INVALID_INPUT and "exists" in err and "--force" in err and out == ""
    assert h.read_bytes() == before
    rc, _, err = run(capsys, *argv, "--force")
    assert rc == EXIT_OK, err


@pytest.mark.parametrize("extra, code", [
    (["--tolerance", "0.003"], EXIT_OUT_OF_TOLERANCE),
    (["--tolerance", "0.0042", "--uncertainty", "0.0005"], EXIT_OK),
    (["--tolerance", "0.0042", "--uncertainty", "0.0005", "--strict"], EXIT_OUT_OF_TOLERANCE),
    (["--tolerance", "0.0042", "--decision-reference", "LS", "--json"], None),
    (["--uncertainty", "0.001"], EXIT_USAGE),
    (["--force"], EXIT_USAGE),
    (["--part", "X"], EXIT_USAGE),
    (["--tolerance", "0.001", "--uncertainty", "0.001"], EXIT_USAGE),
    (["--meta", "novalue"], EXIT_USAGE),
    (["--digits", "31"], EXIT_USAGE),
])
def test_line_cli_exit_codes(tmp_path, capsys, extra, code):
    f = _line_file(tmp_path)
    try:
        rc, out, err = run(capsys, "line", str(f), *extra)
    except SystemExit as exc:  # a usage error: argparse exits, naming the problem
        rc, (out, err) = exc.code, capsys.readouterr()
    if code is None:  # the LS decision: a computed value, not proved
        d = json.loads(out)["decision"]
        assert d["reference"] == "LS" and d["value_proved"] is False
        assert d["computation"] is None and rc in (EXIT_OK, EXIT_OUT_OF_TOLERANCE)
        return
    assert rc == code, err
    if code == EXIT_USAGE:
        assert "Traceback" not in err and err.strip()


def test_plane_cli_html_pdf_and_nothing_written_on_bad_input(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    f = write(tmp_path, "p.txt", "".join(" ".join(r) + "\n" for r in twist_rows()))
    h, p = tmp_path / "p.html", tmp_path / "p.pdf"
    rc, out, err = run(capsys, "plane", str(f), "--html", str(h), "--pdf", str(p),
                       "--tolerance", "0.02", "--meta", "probe=T1")
    assert rc == EXIT_OK, err
    assert 'id="deviation-map"' in h.read_text(encoding="utf-8") and p.exists()
    rc, _, _ = run(capsys, "plane", str(f), "--tolerance", "0.009")
    assert rc == EXIT_OUT_OF_TOLERANCE
    bad = write(tmp_path, "bad.txt", "1 2\n3 4\n5 7\n")
    h2 = tmp_path / "bad.html"
    rc, out, err = run(capsys, "plane", str(bad), "--html", str(h2))
    assert rc == EXIT_INVALID_INPUT and not h2.exists() and "Traceback" not in err


def test_api_inputs_and_errors(tmp_path):
    f = _line_file(tmp_path)
    a = tolerance.straightness(f)
    b = tolerance.straightness(reference.validate_points(zone_line_rows()[0]))
    assert a["MZ"]["straightness"] == b["MZ"]["straightness"]
    assert a.to_json()["input_sha256"] != b.to_json()["input_sha256"]  # the file's bytes
    # 3 columns with a constant one: a line in a coordinate plane
    c = tolerance.straightness([[r[0], "7", r[1]] for r in zone_line_rows()[0]])
    assert c["MZ"]["straightness"] == pytest.approx(float(H), rel=1e-12)
    assert any("constant" in n for n in c.to_json()["notes"])
    with pytest.raises(tolerance.InvalidInputError, match=r"shape \(n, 3\)"):
        tolerance.flatness([[0, 0], [1, 0], [0, 1]])
    with pytest.raises(ValueError, match="uncertainty needs a tolerance"):
        tolerance.flatness(twist_rows(), uncertainty="0.001")
    with pytest.raises(ValueError, match="direction"):
        tolerance.straightness(f, direction="z")


def test_coarse_resolution_is_warned_everywhere(tmp_path, capsys):
    # read to 0.1 mm, a zone 0.5 mm wide: the resolution is a fifth of STRt
    f = write(tmp_path, "c.csv", "0,0\n1,0.5\n2,0\n3,0.2\n")
    rc, out, err = run(capsys, "line", str(f), "--json")
    # on stderr too, as the circle's (the exit code unchanged)
    assert rc == EXIT_OK and err.startswith("tolerance line: warning: the resolution")
    assert any(n.startswith("warning: the resolution") for n in json.loads(out)["notes"])
    rep = tolerance.straightness(f)
    assert rep.to_text().splitlines()[1].startswith("WARNING: the resolution of the data")
    assert 'id="warnings"' in rep.to_html()
    # read to 0.01 mm: no warning
    assert tolerance.straightness([["0", "0"], ["1", "0.5"], ["2", "0"], ["3", "0.25"]]
                                  ).warnings == ()
