"""The conformance report as JSON (``grade --json-report``, schema tolerance.conformance/1)
and the HTML report printed by a real browser (headless Chromium), one page per element.

The suite mixes two elements (circle LS, line MZ, two cases each); the results are the
constructed answers, with a known error put into one circle's radius (1e-6, against the
default MPE of 1e-9 x size) and one line left without a result.  Thresholds written
before the run: exactly those two cases fail, the circle on size only, and the JSON and the
HTML report the same verdicts, counts and worst cases.
"""

import io
import json
import os
import shutil
import unicodedata
from html.parser import HTMLParser

import pytest

from conformance import generate, write_suite
from tolerance.cli import main

from cli_helpers import print_in_chromium


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    d = tmp_path_factory.mktemp("report")
    suite = d / "suite"
    cases = (generate("circle", "LS", "offset", 2, seed=11)
             + generate("line", "MZ", "full", 2, seed=12))
    write_suite(suite, cases, {"seed": 11, "family": "mixed"})
    res = [{"id": c.id} | dict(c.reference) for c in cases]  # the constructed answers
    circle, line = cases[0].id, cases[3].id
    res[0]["radius"] = repr(float(res[0]["radius"]) + 1e-6)
    res = [r for r in res if r["id"] != line]
    results = d / "results.json"
    results.write_text(json.dumps(res))
    return {"dir": d, "suite": suite, "results": results, "bad": {circle, line},
            "circle": circle, "line": line, "ids": [c.id for c in cases]}


class _Cases(HTMLParser):
    def __init__(self):
        super().__init__()
        self.rows = {}
        self.sections = []

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "tr" and "case" in (a.get("class") or "").split():
            self.rows[a["id"].split("-", 1)[1]] = "failed" not in a["class"]
        if tag == "section":
            self.sections.append(a.get("data-element"))


def test_json_report_content_matches_html(graded, capsys):
    g = graded
    js, page = g["dir"] / "report.json", g["dir"] / "report.html"
    argv = ["conformance", "grade", str(g["suite"]), "--results", str(g["results"]),
            "--json-report", str(js), "--html", str(page)]
    assert main(argv) == 4
    capsys.readouterr()
    doc = json.loads(js.read_text())  # strict JSON: no NaN or Infinity tokens
    assert doc["schema"] == "tolerance.conformance/1" and doc["passed"] is False
    import hashlib
    assert doc["suite"]["manifest_sha256"] == hashlib.sha256(
        (g["suite"] / "manifest.json").read_bytes()).hexdigest()
    assert doc["suite"]["generator"]["seed"] == 11 and doc["suite"]["cases"] == 4
    assert doc["suite"]["elements"] == ["circle", "line"]
    (prog,) = doc["programs"]
    assert prog["program"] == str(g["results"]) and prog["kind"] == "results"
    assert {k for k, c in prog["grades"].items() if not c["passed"]} == g["bad"]
    assert prog["cases_passed"] == 2 and prog["cases"] == 4
    # the biased radius: size fails with the error put in, nothing else fails
    c = prog["grades"][g["circle"]]["parameters"]
    assert not c["size"]["passed"] and c["size"]["value"] == pytest.approx(1e-6, rel=1e-6)
    assert all(p["passed"] for n, p in c.items() if n != "size")
    assert prog["grades"][g["line"]]["message"] == "no result"
    el = prog["elements"]
    assert (el["circle"]["passed"], el["circle"]["cases_passed"]) == (False, 1)
    assert el["circle"]["parameters"]["size"]["failed"] == 1
    assert el["circle"]["parameters"]["size"]["max_excess_over_mpe"] > 1
    assert (el["line"]["passed"], el["line"]["cases_passed"], el["line"]["cases"]) == (
        False, 1, 2)
    # worst first: the case with nothing graded (inf), then the radius
    assert [w["case"] for w in prog["worst_cases"]] == [g["line"], g["circle"]]
    assert prog["worst_cases"][0]["excess_over_mpe"] == "inf"
    assert all((g["dir"] / w["data"]).resolve().parent == g["suite"].resolve()
               for w in prog["worst_cases"])
    # the same model rendered as HTML: the same verdict per case, one section per element
    p = _Cases()
    p.feed(page.read_text())
    assert p.rows == {k: c["passed"] for k, c in prog["grades"].items()}
    assert p.sections == ["circle", "line"]
    html = page.read_text()
    worst_line = html.split("Worst cases")[1].split("</p>")[0]
    assert worst_line.index(g["line"]) < worst_line.index(g["circle"])


def test_json_report_output_safety(graded, capsys):
    g = graded
    js = g["dir"] / "safe.json"
    base = ["conformance", "grade", str(g["suite"]), "--results", str(g["results"])]
    assert main(base + ["--json-report", str(js)]) == 4
    before = js.read_bytes()
    assert main(base + ["--json-report", str(js)]) == 3  # exists, no --force
    assert "give --force" in capsys.readouterr().err and js.read_bytes() == before
    assert main(base + ["--json-report", str(js), "--force", "--mpe", "1"]) == 4
    assert js.read_bytes() != before  # replaced (the missing line still fails)
    # never over an input, never with another extension, never the same file as --html
    for extra, code, msg in (
            (["--json-report", str(g["results"]), "--force"], 2, "is the input file"),
            (["--json-report", str(g["dir"] / "r.txt")], 2, "unknown file extension"),
            (["--json-report", str(g["dir"] / "x.json"), "--html", str(g["dir"] / "x.json")],
             2, "unknown file extension")):
        assert main(base + extra) == code
        assert msg in capsys.readouterr().err
    assert not (g["dir"] / "r.txt").exists() and not (g["dir"] / "x.json").exists()
    assert not any(n.startswith(".") or n.endswith(".tmp") for n in os.listdir(g["dir"]))


@pytest.mark.skipif(shutil.which("chromium") is None,
                    reason="headless Chromium (Debian package chromium) is not installed")
def test_html_report_prints_one_page_per_element_in_a_real_browser(graded, capsys):
    pypdf = pytest.importorskip("pypdf", reason="pypdf (test extra) reads the PDF back")
    g = graded
    page, pdf = g["dir"] / "print.html", g["dir"] / "print.pdf"
    assert main(["conformance", "grade", str(g["suite"]), "--results", str(g["results"]),
                 "--html", str(page)]) == 4
    capsys.readouterr()
    assert print_in_chromium(page, pdf) == 0
    reader = pypdf.PdfReader(io.BytesIO(pdf.read_bytes()))
    # NFKC: the PDF's text has the font's ligatures ("ﬀ" in "offset")
    texts = [unicodedata.normalize("NFKC", pg.extract_text()) for pg in reader.pages]
    flat = ["".join(t.split()) for t in texts]  # a case id may wrap in its table cell
    # page 1: the suite and the summary; then one page per element of the program
    assert len(texts) == 3, [t[:80] for t in texts]
    assert "Conformance report" in texts[0] and "Summary" in texts[0]
    assert "circle: FAIL 1 of 2 cases passed" in texts[1] and g["circle"] in flat[1]
    assert "line: FAIL 1 of 2 cases passed" in texts[2] and g["line"] in flat[2]
    assert g["circle"] not in flat[2] and g["line"] not in flat[1]
