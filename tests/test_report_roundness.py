"""Roundness reports with the ISO 12181-1 parameters, the ISO 16610-21 filter, harmonics,
the polar plot and the PDF: values against constructed truths, what is labelled proved,
the CLI options and the output-safety rules of ``--pdf``."""

from __future__ import annotations

import dataclasses
import io
import json
import math
import re
import shutil
import subprocess

import numpy as np
import pytest

import reference
import tolerance
from reference import Verdict
from tolerance.filters import ALPHA, evaluate_roundness
from tolerance.report import REFERENCES, circle_report, to_html, to_json, to_pdf, to_text
from tolerance.report import _plot as plot
from tolerance.report._plot import _circle_deviation, polar_geometry

from cli_helpers import print_in_chromium, run

A3, A15, R, N = 4e-3, 1e-3, 25.0, 720


def lobes_text(n=N, center=(100.0, -30.0)) -> str:
    """``r = R + A3 cos 3t + A15 cos 15t`` at ``n`` equiangular angles, 12 decimals."""
    t = 2 * np.pi * np.arange(n) / n
    r = R + A3 * np.cos(3 * t) + A15 * np.cos(15 * t)
    return "".join(f"{center[0] + a * math.cos(b):.12f},{center[1] + a * math.sin(b):.12f}\n"
                   for a, b in zip(r, t))


def a(k, upr):
    return math.exp(-math.pi * (ALPHA * k / upr) ** 2)


@pytest.fixture(scope="module")
def lobes(tmp_path_factory):
    p = tmp_path_factory.mktemp("lobes") / "lobes.csv"
    p.write_text(lobes_text())
    return p


def test_cli_filter_and_harmonics_json(capsys, lobes):
    rc, out, _ = run(capsys, "circle", str(lobes), "--filter", "50", "--harmonics", "20",
                     "--units", "mm", "--report-units", "um", "--json")
    assert rc == 0
    doc = json.loads(out)
    flt = doc["filter"]
    assert (flt["type"], flt["cutoff_upr"], flt["points"], flt["resampled"]) == \
        ("gaussian", 50, N, False)
    # the grid holds t = 0 (both peaks) and t = 60 degrees (both valleys): the filtered
    # LSC RONt is 2 (a_3 A3 + a_15 A15), the MZC's too (constructed truth)
    truth = 2 * (a(3, 50) * A3 + a(15, 50) * A15)
    for name in ("LSC", "MZC"):
        assert flt["parameters"][name]["ront"] == pytest.approx(truth, abs=1e-9)
        assert flt["parameters"][name]["form"]["ront"] == pytest.approx(truth * 1000,
                                                                        abs=1e-6)
    raw = doc["parameters"]["unfiltered"]
    assert raw["LSC"]["ront"] == pytest.approx(2 * (A3 + A15), abs=1e-9)
    assert raw["LSC"]["ronq"] == pytest.approx(math.sqrt((A3 ** 2 + A15 ** 2) / 2), abs=1e-9)
    h = doc["harmonics"]
    assert h["amplitudes"][2] == pytest.approx(A3, rel=1e-6)
    assert h["amplitudes"][14] == pytest.approx(A15, rel=1e-6)
    assert h["lobing"] == 3 and h["dominant"][1][0] == 15
    # only the certified MZC RONt of the points as given is proved
    assert doc["references"]["MZC"]["verdict"] == "certified"
    assert {n: e["proved"] for n, e in raw.items()} == \
        {"LSC": [], "MZC": ["ront"], "MCC": [], "MIC": []}
    assert all(e["proved"] == [] and "not proved" in e["status"]
               for e in flt["parameters"].values())


def test_text_report_says_what_is_proved(capsys, lobes):
    rc, out, _ = run(capsys, "circle", str(lobes), "--filter", "50", "--harmonics", "20")
    assert rc == 0
    rows = [line for line in out.splitlines() if line.startswith("  ") and "UPR  " in line]
    assert len(rows) == 4 and all("computed on the filtered profile (not proved)" in r
                                  for r in rows)
    assert not any("certified" in r for r in rows)
    mzc = next(line for line in out.splitlines() if line.startswith("  MZC  unfiltered"))
    assert "RONt certified" in mzc and "RONp, RONv, RONq computed" in mzc
    assert "ISO 16610-21" in out and "cut-off 50 UPR" in out and "dominant lobing 3" in out


def test_a_filtered_or_uncertified_value_is_never_labelled_certified():
    """An MZC whose verification is undecided: its RONt is computed, not proved."""
    t = 2 * np.pi * np.arange(400) / 400
    r = 10 + 1e-3 * np.cos(5 * t)
    pts = reference.validate_points(np.c_[r * np.cos(t), r * np.sin(t)])
    res = {n: getattr(reference, f)(pts) for n, f, _ in REFERENCES}
    ver = dataclasses.replace(res["MZC"].verification, verdict=Verdict.UNDECIDED,
                              reason="forged for the test")
    res["MZC"] = dataclasses.replace(res["MZC"], verification=ver)
    rep = circle_report(res, source=None, input_sha256="0" * 64, n_points=400,
                        evaluation=evaluate_roundness(pts, res, cutoff=50))
    doc = to_json(rep)
    assert doc["parameters"]["unfiltered"]["MZC"]["proved"] == []
    assert "RONt certified" not in to_text(rep) and "RONt certified" not in to_html(rep)


def test_sampling_guard_in_the_cli_writes_nothing(capsys, tmp_path):
    out = tmp_path / "r.html"
    rc, _, err = run(capsys, "circle", "--example", "jywe1999", "--filter", "50",
                     "--html", str(out))
    assert rc == 3 and "at least 350 points" in err and "Traceback" not in err
    assert not out.exists()
    rc, _, err = run(capsys, "circle", "--example", "jywe1999", "--harmonics", "12")
    assert rc == 3 and "half the shortest undulation" in err


@pytest.mark.parametrize("argv,needle", [
    (["--filter-type", "gaussian"], "--filter-type needs --filter"),
    (["--filter", "60"], "invalid choice"),
    (["--harmonics", "0"], "--harmonics must be >= 1"),
    (["--force"], "--force needs --certificate, --html, --pdf or --plot"),
    (["--pdf", "r.txt"], "the format is chosen by the extension: .pdf"),
])
def test_usage_errors(capsys, tmp_path, monkeypatch, argv, needle):
    monkeypatch.chdir(tmp_path)
    try:
        rc, _, err = run(capsys, "circle", "--example", "jywe1999", *argv)
    except SystemExit as exc:  # argparse's parser.error
        rc, err = exc.code, capsys.readouterr().err
    assert rc == 2 and needle in err
    assert list(tmp_path.iterdir()) == []


def _pdf_text(data: bytes):
    pypdf = pytest.importorskip("pypdf", reason="pypdf (test extra) reads the PDF back")
    reader = pypdf.PdfReader(io.BytesIO(data))
    return reader, "\n".join(page.extract_text() for page in reader.pages)


def test_pdf_report_content_fonts_and_metadata(capsys, tmp_path):
    out = tmp_path / "r.pdf"
    rc, _, _ = run(capsys, "circle", "--example", "jywe1999", "--tolerance", "0.01",
                   "--units", "mm", "--pdf", str(out), "--harmonics", "8")
    assert rc == 0
    data = out.read_bytes()
    assert data.startswith(b"%PDF-") and data.rstrip().endswith(b"%%EOF")
    reader, text = _pdf_text(data)
    assert len(reader.pages) == 1
    for needle in ("Roundness evaluation report", "conformance proved", "RONt / mm",
                   "MZC certified: the zone is proved minimal for these points",
                   "computed (not proved)", "dominant lobing"):
        assert needle in " ".join(text.split()), needle  # a wrapped line breaks at a blank
    assert reader.metadata.title.startswith("Roundness evaluation report")
    fonts = []
    for page in reader.pages:
        for font in page["/Resources"]["/Font"].values():
            font = font.get_object()
            desc = font.get("/FontDescriptor") or \
                font["/DescendantFonts"][0].get_object()["/FontDescriptor"]
            fonts.append("/FontFile2" in desc.get_object())
    assert fonts and all(fonts)  # every font embedded (TrueType)


def test_pdf_never_replaces_a_file_without_force(capsys, tmp_path):
    out = tmp_path / "r.pdf"
    out.write_bytes(b"keep me")
    rc, _, err = run(capsys, "circle", "--example", "jywe1999", "--pdf", str(out))
    assert rc == 3 and "--force" in err and out.read_bytes() == b"keep me"
    rc, _, _ = run(capsys, "circle", "--example", "jywe1999", "--pdf", str(out), "--force")
    assert rc == 0 and out.read_bytes().startswith(b"%PDF-")


def test_pdf_is_reproducible():
    pts = reference.validate_points([[1, 0], [0, 1], [-1, 0], [0, -1.01], [0.7, 0.71]])
    res = {n: getattr(reference, f)(pts) for n, f, _ in REFERENCES}
    rep = circle_report(res, source="p", input_sha256="0" * 64, n_points=5,
                        evaluation=evaluate_roundness(pts, res), environment=())
    assert to_pdf(rep) == to_pdf(rep)


@pytest.mark.skipif(shutil.which("pdftoppm") is None,
                    reason="pdftoppm (poppler-utils) is not installed")
def test_pdf_renders_with_pdftoppm(capsys, tmp_path):
    out = tmp_path / "r.pdf"
    assert run(capsys, "circle", "--example", "jywe1999", "--pdf", str(out))[0] == 0
    subprocess.run(["pdftoppm", "-r", "30", "-png", str(out), str(tmp_path / "p")],
                   check=True, timeout=60)
    pngs = sorted(tmp_path.glob("p*.png"))
    assert len(pngs) == 1 and pngs[0].stat().st_size > 1000


def test_polar_plot_draws_every_point_inside_the_drawn_mzc_zone(lobes):
    """The drawn MZC circles pass along each ray through the certified zone's bounds:
    every profile point's deviation lies between them (the zone holds every point)."""
    pts = reference.validate_points(np.loadtxt(lobes, delimiter=","))
    res = {n: getattr(reference, f)(pts) for n, f, _ in REFERENCES}
    ev = evaluate_roundness(pts, res)
    rep = circle_report(res, source=None, input_sha256="0" * 64, n_points=pts.n,
                        evaluation=ev)
    prof, mzc = ev.profile, res["MZC"]
    e = np.asarray(mzc.center) - np.asarray(prof.center)
    inner = _circle_deviation(prof.theta, e, float(mzc.r_inner), prof.radius)
    outer = _circle_deviation(prof.theta, e, float(mzc.r_outer), prof.radius)
    slack = 1e-12
    assert np.all(inner <= prof.deviation + slack) and np.all(prof.deviation <= outer + slack)
    # and touch it at the contacts
    for ids, curve in ((mzc.contacts_outer, outer), (mzc.contacts_inner, inner)):
        assert np.allclose(prof.deviation[list(ids)], curve[list(ids)], atol=1e-10)
    g = polar_geometry(rep)
    assert len(g.contacts) == len(mzc.contacts_outer) + len(mzc.contacts_inner)
    page = to_html(rep)
    assert page.count('class="contact ') == len(g.contacts)
    assert 'id="polar-plot"' in page and "magnification \u00d7" in page
    radii = np.hypot(*g.profile.T)
    assert radii.min() >= 0.35 - 1e-12 and radii.max() <= 0.95 + 1e-12


def test_polar_plot_decimates_long_profiles_to_bin_extremes(monkeypatch):
    n = 20000
    t = 2 * np.pi * np.arange(n) / n
    r = 5 + 1e-3 * np.cos(7 * t) + 1e-4 * np.cos(1000 * t)
    pts = np.c_[r * np.cos(t), r * np.sin(t)]
    res = {n_: getattr(reference, f)(pts) for n_, f, _ in REFERENCES}
    rep = circle_report(res, source=None, input_sha256="0" * 64, n_points=n,
                        evaluation=evaluate_roundness(pts, res))
    g = polar_geometry(rep)
    assert len(g.profile) <= 4000
    monkeypatch.setattr(plot, "MAX_VERTICES", n)
    full = polar_geometry(rep)
    assert len(full.profile) == n
    radii, all_radii = np.hypot(*g.profile.T), np.hypot(*full.profile.T)
    assert radii.min() == all_radii.min() and radii.max() == all_radii.max()


@pytest.mark.parametrize("u,expect", [("0.0015", "0.0085"), ("0.00153", "0.0085"),
                                      ("0.0002", "0.00854"), ("0.00009", "0.008537")])
def test_form_values_rounded_to_the_expanded_uncertainty(capsys, u, expect):
    """GUM 7.2.6: U to two significant digits (0.0015 -> 4 decimals, 0.00153 -> 0.0016,
    0.0002 = 0.00020 -> 5, 0.00009 = 0.000090 -> 6), RONt to the same place."""
    rc, out, _ = run(capsys, "circle", "--example", "jywe1999", "--tolerance", "0.02",
                     "--uncertainty", u)
    assert rc == 0
    mzc = next(line for line in out.splitlines() if line.startswith("MZC ") and "(" in line)
    assert mzc.split()[-2] == expect
    assert f"U = {u} mm" in out
    param = next(line for line in out.splitlines() if line.startswith("  MZC  unfiltered"))
    assert param.split()[2] == expect


def test_polar_plot_of_a_partial_arc_and_of_a_perfect_circle():
    t = np.radians(np.linspace(0, 60, 25))
    r = 5 + 1e-3 * np.cos(7 * t)
    pts = np.c_[r * np.cos(t), r * np.sin(t)]
    res = {}
    for n, f, _ in REFERENCES:
        try:
            res[n] = getattr(reference, f)(pts)
        except reference.InvalidInputError as exc:  # the MIC of a 60-degree arc
            res[n] = exc
    ev = evaluate_roundness(pts, res)
    rep = circle_report(res, source=None, input_sha256="0" * 64, n_points=25,
                        evaluation=ev)
    g = polar_geometry(rep)
    assert not g.closed
    lo, hi = np.degrees(ev.profile.theta.min()), np.degrees(ev.profile.theta.max())
    radii = np.hypot(*g.profile.T)  # the profile fills the plot (not a far MCC)
    assert radii.min() >= 0.35 - 1e-12 and radii.max() <= 0.95 + 1e-12
    assert radii.max() - radii.min() > 0.3
    ang = np.degrees(np.arctan2(g.profile[-1, 1], g.profile[-1, 0]))
    assert ang == pytest.approx(hi, abs=1e-9)  # open: it ends at the arc's end
    for _, xy in g.circles:  # nothing drawn across the gap (angles about the LSC centre)
        ok = np.isfinite(xy).all(axis=1)
        a_ = np.degrees(np.mod(np.arctan2(xy[ok, 1], xy[ok, 0]), 2 * np.pi))
        assert np.all((a_ >= lo - 1e-9) & (a_ <= hi + 1e-9))
    assert "<polyline" in to_html(rep)
    # eight lattice points on one circle (radius 5): RONt 0, the plot has a finite scale
    sq = np.array([[3.0, 4.0], [-4.0, 3.0], [-3.0, -4.0], [4.0, -3.0],
                   [5.0, 0.0], [0.0, 5.0], [-5.0, 0.0], [0.0, -5.0]])
    res = {n: getattr(reference, f)(sq) for n, f, _ in REFERENCES}
    assert res["MZC"].ront == 0
    rep = circle_report(res, source=None, input_sha256="0" * 64, n_points=8,
                        evaluation=evaluate_roundness(sq, res))
    g = polar_geometry(rep)
    assert np.all(np.isfinite(g.profile)) and 0 < g.step
    assert to_pdf(rep).startswith(b"%PDF-")


def _print_rules(page: str) -> dict[str, str]:
    """The declarations of the page's ``@media print`` block, by selector."""
    block = page[page.index("@media print {"):]
    block = block[:block.index("\n}\n")]
    return {sel.strip(): decl for sel, decl in re.findall(r"([^{}]+)\{([^{}]*)\}",
                                                         block[len("@media print {"):])}


def test_html_print_layout_without_a_browser():
    """The print CSS (A4, type no smaller than 7 pt body and 6.5 pt small text) and the
    page's grid: references, decision and contacts in the first column, the plots in the
    second; a references table too wide for a column (3-D centres) spans the page."""
    rep = tolerance.roundness(tolerance.load_example("jywe1999"), tolerance="0.01",
                              harmonics=8)
    page = rep.to_html()
    assert "@page { size: A4;" in page and "<script" not in page
    rules = _print_rules(page)
    sizes = [float(x) for decl in rules.values()
             for x in re.findall(r"font-size: ([0-9.]+)pt", decl)]
    assert min(sizes) >= 6.5 and "font-size: 7pt" in rules["body"]
    grid = page[page.index('<div class="cols print-only">'):]
    first, second = grid.split('<div class="col">')[1:3]
    for heading in ("Reference circles", "Decision on the MZC RONt", "Contact points"):
        assert f"<h2>{heading}</h2>" in first
    assert 'id="polar-plot"' in second and 'id="harmonics"' in second
    assert "<h2>Verification</h2>" not in grid[:grid.index('id="harmonics"')]
    t = np.linspace(0, 2 * np.pi, 12, endpoint=False)
    tilted = tolerance.roundness(np.c_[5 * np.cos(t), 5 * np.sin(t), 0.5 * np.cos(t)]).to_html()
    assert tilted.index('id="references"') < tilted.index('<div class="cols print-only">')


@pytest.mark.skipif(shutil.which("chromium") is None,
                    reason="headless Chromium (Debian package chromium) is not installed")
def test_html_prints_on_one_page_in_a_real_browser(capsys, tmp_path):
    """Chromium prints the acceptance report (a decision, harmonics) and a circle measured
    in space (3-D centres at full precision) on one A4 page each."""
    page, tilted = tmp_path / "r.html", tmp_path / "t.html"
    assert run(capsys, "circle", "--example", "jywe1999", "--tolerance", "0.01",
               "--harmonics", "8", "--meta", "operator=A. Smith", "--html", str(page))[0] == 0
    t = np.linspace(0, 2 * np.pi, 24, endpoint=False)
    r = 6 + 1e-3 * np.cos(3 * t)
    pts = np.c_[40 + r * np.cos(t), -12 + r * np.sin(t), 7 + 0.3 * r * np.cos(t)]
    tilted.write_text(tolerance.roundness(pts, tolerance="0.01").to_html(), encoding="utf-8")
    for html_file in (page, tilted):
        pdf = html_file.with_suffix(".pdf")
        assert print_in_chromium(html_file, pdf) == 0
        reader, text = _pdf_text(pdf.read_bytes())
        assert len(reader.pages) == 1, html_file.name
        assert "Approval" in text and "conformance proved" in text
    assert "Polar plot and harmonics" in _pdf_text(page.with_suffix(".pdf").read_bytes())[1]
