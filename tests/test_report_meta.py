"""Report metadata (``--meta KEY=VALUE``, ``--meta-file``, ``meta=``) and ``--digits``:
shown in every rendering, validated (bad values exit 2 naming the problem), and the
printed rounding checked against hand-rounded values."""

from __future__ import annotations

import json
import shutil
import subprocess

import numpy as np
import pytest

import tolerance
from tolerance.cli import main
from tolerance.report import META_KEYS, check_meta, read_meta_file

META = {"part": "Shaft 42-A", "drawing": "D-1234 rev. B", "operator": "A. Smith",
        "instrument": "Talyrond 365", "probe": "2 mm ruby", "temperature": "20.1 °C",
        "customer": "ACME <GmbH> & Co", "batch_no": "17"}


def run(capsys, *argv):
    try:
        rc = main(list(argv))
    except SystemExit as exc:
        rc = exc.code
    out, err = capsys.readouterr()
    return rc, out, err


@pytest.fixture
def circle_file(tmp_path):
    """Four points at radius 2.5 on the axes and four at radius 1.25 ((+-0.75, +-1): a
    3-4-5 triangle), every coordinate and both radii exact in binary: the MCC is the circle
    of radius 2.5 about the origin and its RONt 2.5 - 1.25 = 1.25 exactly."""
    p = tmp_path / "c.csv"
    p.write_text("2.5,0\n0.75,1\n0,2.5\n-0.75,1\n-2.5,0\n-0.75,-1\n0,-2.5\n0.75,-1\n")
    return p


def test_meta_in_every_rendering(capsys, tmp_path, circle_file):
    argv = ["circle", str(circle_file)] + [a for k, v in META.items()
                                           for a in ("--meta", f"{k}={v}")]
    rc, out, _ = run(capsys, *argv)
    assert rc == 0
    line = out.splitlines()[1]
    assert line.startswith("meta: ") and all(f"{k}: {v}" in line for k, v in META.items())
    rc, out, _ = run(capsys, *argv, "--json")
    assert json.loads(out)["meta"] == META  # in the given order, part included
    assert list(json.loads(out)["meta"]) == list(META)
    html_path, pdf_path = tmp_path / "r.html", tmp_path / "r.pdf"
    rc, _, _ = run(capsys, *argv, "--html", str(html_path))
    page = html_path.read_text()
    assert "Shaft 42-A" in page and "ACME &lt;GmbH&gt; &amp; Co" in page
    assert "<th>Instrument</th><td>Talyrond 365</td>" in page
    pytest.importorskip("matplotlib")
    if shutil.which("pdftotext") is None:
        pytest.skip("pdftotext not installed")
    run(capsys, *argv, "--pdf", str(pdf_path))
    text = subprocess.run(["pdftotext", str(pdf_path), "-"], capture_output=True,
                          text=True, check=True).stdout
    assert "Talyrond 365" in text and "Shaft 42-A" in text


@pytest.mark.parametrize("content", [
    '{"part": "P-7", "temperature": 20.5, "operator": "B"}',
    "# sidecar\npart=P-7\ntemperature = 20.5\n\noperator=B\n",
])
def test_meta_file_json_and_lines(capsys, tmp_path, circle_file, content):
    side = tmp_path / "meta.txt"
    side.write_text(content)
    rc, out, _ = run(capsys, "circle", str(circle_file), "--json", "--meta-file", str(side),
                     "--meta", "operator=C")
    assert rc == 0
    assert json.loads(out)["meta"] == {"part": "P-7", "temperature": "20.5", "operator": "C"}


@pytest.mark.parametrize("argv, problem", [
    (["--meta", "operator"], "expected KEY=VALUE"),
    (["--meta", "operator="], "'operator': the value is empty"),
    (["--meta", "operator=a\x07b"], "printable"),
    (["--meta", "1st=x"], "meta key '1st'"),
    (["--meta", "k" * 33 + "=x"], "at most 32 characters"),
    (["--meta", "probe=" + "x" * 201], "201 characters; at most 200"),
    (["--meta", "probe=a", "--meta", "Probe=b"], "'probe' is given twice"),
    (["--meta", "part=A", "--html", "o.html", "--part", "B"], "give the part once"),
    (["--meta-file", "missing.json"], "--meta-file missing.json: cannot be read"),
    (["--digits", "-1"], "--digits must be from 0 to 30"),
    (["--digits", "x"], "invalid int value"),
])
def test_bad_meta_is_a_usage_error(capsys, tmp_path, circle_file, monkeypatch, argv,
                                   problem):
    monkeypatch.chdir(tmp_path)
    rc, out, err = run(capsys, "circle", str(circle_file), *argv)
    assert rc == 2 and out == "" and problem in err and "Traceback" not in err
    assert not (tmp_path / "o.html").exists()


@pytest.mark.parametrize("content, problem", [
    ('{"part": [1]}', "the value must be text or a number"),
    ('{"part": ', "not valid JSON"),
    ("part=A\njunk line\n", "line 2: expected KEY=VALUE"),
    ('{"a": true}', "text or a number"),
])
def test_bad_meta_file(capsys, tmp_path, circle_file, content, problem):
    side = tmp_path / "m.json"
    side.write_text(content)
    rc, out, err = run(capsys, "circle", str(circle_file), "--meta-file", str(side))
    assert rc == 2 and out == "" and problem in err and str(side) in err


def test_check_meta_rules():
    assert check_meta({"Operator": "  A  "}) == (("operator", "A"),)
    assert check_meta(None) == () and set(META_KEYS) <= set(META)  # all named keys tried
    with pytest.raises(ValueError, match="at most 50 entries"):
        check_meta({f"k{i}": "v" for i in range(51)})
    with pytest.raises(ValueError, match="line breaks"):
        check_meta({"a": "x\ny"})
    assert read_meta_file("a=b=c\n") == [("a", "b=c")]


# ------------------------------------------------------------------------------ --digits

def table_row(text, name):
    return next(line.split() for line in text.splitlines() if line.startswith(name + " "))


@pytest.mark.parametrize("digits, radius, ront", [
    # MCC radius 2.5 and RONt 1.25, exact ties, hand-rounded to even (ISO 80000-1
    # Annex B rule A): 2.5 -> 2, 1.25 -> 1.2
    (0, "2", "1"),
    (1, "2.5", "1.2"),
    (3, "2.500", "1.250"),
    (6, "2.500000", "1.250000"),
])
def test_digits_hand_rounded(capsys, circle_file, digits, radius, ront):
    rc, out, _ = run(capsys, "circle", str(circle_file), "--digits", str(digits))
    assert rc == 0
    row = table_row(out, "MCC")
    assert row[3] == radius and row[4] == ront, row
    assert f"rounded to {digits} decimals as asked (--digits)" in out


def test_digits_in_report_units_and_json_full_precision(capsys, circle_file):
    rc, out, _ = run(capsys, "circle", str(circle_file), "--digits", "2",
                     "--report-units", "um", "--tolerance", "3000")
    row = table_row(out, "MCC")
    assert row[3] == "2.50" and row[4] == "1250.00"  # 1.25 mm = 1250 um, 2 decimals
    plain = json.loads(run(capsys, "circle", str(circle_file), "--json")[1])
    rounded = json.loads(run(capsys, "circle", str(circle_file), "--json", "--digits",
                             "1")[1])
    assert plain == rounded  # --digits changes no JSON value
    lsc = tolerance.roundness(circle_file, digits=4)["LSC"].result
    rep = tolerance.roundness(circle_file, digits=4)
    assert rep.fmt(lsc.radius) == f"{float(lsc.radius):.4f}"  # Python's correct rounding


def test_digits_html(tmp_path, circle_file):
    page = tolerance.roundness(circle_file, digits=1).to_html()
    assert "rounded to 1 decimals as asked" in page and '<td class="num">2.5</td>' in page
