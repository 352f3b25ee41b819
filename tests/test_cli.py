"""The command line: tolerance circle, tolerance verify, exit codes, files, subprocesses."""

from __future__ import annotations

import io
import json
from fractions import Fraction
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import least_squares

from tolerance import load_example
from tolerance.cli import EXIT_INVALID_INPUT, EXIT_NOT_CERTIFIED, EXIT_OK, EXIT_USAGE, main
from cli_helpers import copies, issue_certificate, run, write

ROOT = Path(__file__).resolve().parent.parent

# Jywe et al. (1999) points as published (seed 002); expected values: their certified
# minimum zone (docs/circles.md, docs/fitters.md)
JYWE_MZC_WIDTH = 0.0085374644
JYWE_R_OUTER = 1.0044940
JYWE_R_INNER = 0.9959565




def alternating_circle(n=16, center=(0.0, 0.0), r=1.0, dr=1e-3, decimals=12):
    """n equally spaced points alternately at r + dr and r - dr: the minimum zone is the
    pair of circles about ``center`` (the 2-2 alternation of n >= 4 points is optimal), the
    MCC radius is r + dr, the MIC radius r - dr, the LSC centre ``center`` by symmetry."""
    t = 2 * np.pi * np.arange(n) / n
    rr = r + dr * np.where(np.arange(n) % 2 == 0, 1.0, -1.0)
    cx, cy = center
    return "".join(f"{cx + a * np.cos(b):.{decimals}f},{cy + a * np.sin(b):.{decimals}f}\n"
                   for a, b in zip(rr, t))


# --------------------------------------------------------------------------- circle

def test_example_table(capsys):
    rc, out, err = run(capsys, "circle", "--example", "jywe1999")
    assert rc == EXIT_OK and err == ""  # no warning: resolution 0.0001 mm < RONt / 10
    lines = out.splitlines()
    assert lines[0].startswith("circle: 39 points from example:jywe1999")
    table = {ln.split()[0]: ln for ln in lines if ln[:3] in ("LSC", "MZC", "MCC", "MIC")}
    assert set(table) == {"LSC", "MZC", "MCC", "MIC"}
    for name in ("MZC", "MCC", "MIC"):
        assert table[name].rstrip().endswith("certified"), table[name]
    # printed to the data's resolution, 4 decimals (0.0001 mm): the published width
    # 0.0085374644 (JYWE_MZC_WIDTH) rounded by hand to 4 decimals is 0.0085
    assert table["MZC"].split()[-2] == "0.0085"
    assert "the input's resolution 0.0001 mm" in out
    assert "MZC outer [14, 33] inner [11, 31]" in out
    assert "Measurement 26 (1999)" in out


def test_example_json_has_the_schema_names_and_the_published_zone(capsys):
    rc, out, _ = run(capsys, "circle", "--example", "jywe1999", "--json")
    assert rc == EXIT_OK
    doc = json.loads(out)
    assert doc["schema"] == "tolerance.circle/1" and doc["feature"] == "circle"
    assert doc["n_points"] == 39 and len(doc["input_sha256"]) == 64
    refs = doc["references"]
    assert set(refs) == {"LSC", "MZC", "MCC", "MIC"}
    assert set(refs["LSC"]) >= {"center", "radius", "ront"}
    assert set(refs["MZC"]) >= {"center", "r_inner", "r_outer", "ront", "contacts", "verdict"}
    for name in ("MCC", "MIC"):
        assert set(refs[name]) >= {"center", "radius", "ront", "contacts", "verdict"}
        assert refs[name]["verdict"] == "certified"
        assert all(isinstance(i, int) for i in refs[name]["contacts"])
    mzc = refs["MZC"]
    assert mzc["verdict"] == "certified"
    assert abs(mzc["ront"] - JYWE_MZC_WIDTH) <= 1e-9
    assert abs(mzc["r_outer"] - JYWE_R_OUTER) <= 5e-8
    assert abs(mzc["r_inner"] - JYWE_R_INNER) <= 5e-8
    # the paper's points 15, 34 (outer) and 12, 32 (inner), 0-based
    assert sorted(mzc["contacts"]["outer"]) == [14, 33]
    assert sorted(mzc["contacts"]["inner"]) == [11, 31]
    # the published GA zone (seed 002, Table 1) is wider than the certified minimum zone
    assert mzc["ront"] < 0.00853799707
    for name in ("LSC", "MCC", "MIC"):
        assert mzc["ront"] <= refs[name]["ront"]


def test_json_lsc_agrees_with_an_independent_geometric_fit(capsys):
    rc, out, _ = run(capsys, "circle", "--example", "jywe1999", "--json")
    lsc = json.loads(out)["references"]["LSC"]
    xy = load_example("jywe1999").values

    def resid(p):
        return np.hypot(xy[:, 0] - p[0], xy[:, 1] - p[1]) - p[2]

    sol = least_squares(resid, [0.0, 0.0, 1.0], xtol=1e-15, ftol=1e-15, gtol=1e-15)
    assert np.max(np.abs(np.array(lsc["center"]) - sol.x[:2])) <= 1e-10
    assert abs(lsc["radius"] - sol.x[2]) <= 1e-10
    d = np.hypot(xy[:, 0] - lsc["center"][0], xy[:, 1] - lsc["center"][1])
    assert abs(lsc["ront"] - (d.max() - d.min())) <= 1e-12


def test_file_and_stdin_give_the_same_report(capsys, tmp_path, monkeypatch):
    text = "x,y\n" + alternating_circle(12)
    p = write(tmp_path, "c.csv", text)
    rc1, out1, _ = run(capsys, "circle", str(p), "--json")
    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(text.encode())))
    rc2, out2, _ = run(capsys, "circle", "-", "--json")
    a, b = json.loads(out1), json.loads(out2)
    assert rc1 == rc2 == EXIT_OK
    assert a["references"] == b["references"] and a["input_sha256"] == b["input_sha256"]
    assert b["source"] == "<stdin>"


@pytest.mark.parametrize("center", [(0.0, 0.0), (1e6, 1e6), (-1e6, 2.5e5)])
def test_known_answer_far_from_origin(capsys, tmp_path, center):
    # a 1 mm circle (r = 1) with +-1 um form 1e6 mm from the origin, as 9-decimal text
    p = write(tmp_path, "far.csv", alternating_circle(16, center, 1.0, 1e-3, decimals=9))
    rc, out, _ = run(capsys, "circle", str(p), "--json")
    assert rc == EXIT_OK, out
    refs = json.loads(out)["references"]
    tol = 5e-9  # text rounded to 1e-9, coordinates of 1e6 carry ulps of 1.2e-10
    for name in ("LSC", "MZC", "MCC", "MIC"):
        assert np.max(np.abs(np.array(refs[name]["center"]) - center)) <= tol, name
    assert abs(refs["LSC"]["radius"] - 1.0) <= tol
    assert abs(refs["MZC"]["r_outer"] - 1.001) <= tol
    assert abs(refs["MZC"]["r_inner"] - 0.999) <= tol
    assert abs(refs["MZC"]["ront"] - 0.002) <= 2 * tol
    assert abs(refs["MCC"]["radius"] - 1.001) <= tol
    assert abs(refs["MIC"]["radius"] - 0.999) <= tol
    for name in ("MZC", "MCC", "MIC"):
        assert refs[name]["verdict"] == "certified"


def test_integer_input(capsys, tmp_path):
    p = write(tmp_path, "int.txt", "5 0\n0 5\n-5 0\n0 -5\n3 4\n")
    rc, out, _ = run(capsys, "circle", str(p), "--json")
    refs = json.loads(out)["references"]
    assert rc == EXIT_OK
    # radii are rounded outward by the solver so that the zone provably holds the points
    assert refs["MZC"]["ront"] == pytest.approx(0.0, abs=1e-14)
    assert refs["MCC"]["radius"] == pytest.approx(5.0, rel=1e-14)
    assert refs["MZC"]["center"] == [0.0, 0.0]


def test_duplicates_are_allowed(capsys, tmp_path):
    p = write(tmp_path, "dup.csv", "1,0\n1,0\n0,1\n-1,0\n0,-1\n0,-1\n")
    rc, out, _ = run(capsys, "circle", str(p), "--json")
    doc = json.loads(out)
    assert rc == EXIT_OK and doc["n_points"] == 6
    assert doc["references"]["MCC"]["radius"] == pytest.approx(1.0, abs=1e-15)


def test_tilted_plane_is_projected_and_reported(capsys, tmp_path):
    t = np.linspace(0, 2 * np.pi, 20, endpoint=False)
    r = 3 + 0.01 * np.cos(3 * t)
    flat = np.c_[r * np.cos(t), r * np.sin(t)]
    n = np.array([1.0, 2.0, 2.0]) / 3
    a = np.cross(n, [1.0, 0, 0])
    a /= np.linalg.norm(a)
    b = np.cross(n, a)
    pts = np.array([100.0, -40.0, 7.0]) + np.outer(flat[:, 0], a) + np.outer(flat[:, 1], b)
    p = write(tmp_path, "tilt.ds", f"{len(pts)}\n" + "".join(
        " ".join(repr(float(c)) for c in row) + "\n" for row in pts))
    rc, out, _ = run(capsys, "circle", str(p), "--json")
    doc = json.loads(out)
    assert rc == EXIT_OK and doc["projection"] is not None
    assert any("least-squares plane" in note for note in doc["notes"])
    q = write(tmp_path, "flat.csv", "".join(f"{float(x)!r},{float(y)!r}\n" for x, y in flat))
    _, out2, _ = run(capsys, "circle", str(q), "--json")
    flat_refs = json.loads(out2)["references"]
    for name in ("LSC", "MZC", "MCC", "MIC"):  # rotation and translation invariance
        assert abs(doc["references"][name]["ront"] - flat_refs[name]["ront"]) <= 1e-12
    rc, out, _ = run(capsys, "circle", str(p))
    assert "projected onto their least-squares plane" in out


def test_short_arc_mic_is_reported_not_fatal(capsys, tmp_path):
    t = np.radians(np.linspace(0, 60, 25))
    r = 5 + 1e-3 * np.cos(7 * t)
    p = write(tmp_path, "arc.txt", "".join(f"{a:.9f} {b:.9f}\n" for a, b in
                                           zip(r * np.cos(t), r * np.sin(t))))
    rc, out, _ = run(capsys, "circle", str(p), "--json")
    mic = json.loads(out)["references"]["MIC"]
    assert mic["verdict"] != "certified" or not mic["evaluated"]
    assert rc in (EXIT_OK, EXIT_NOT_CERTIFIED)
    rc2, text, _ = run(capsys, "circle", str(p))
    assert rc2 == rc
    assert "MIC not evaluated:" in text or "MIC undecided:" in text


# --------------------------------------------------------------------------- bad input

@pytest.mark.parametrize("content, pattern", [
    ("", "empty file"),
    ("# nothing\n\n", "empty file"),
    ("1,2\n3,4\n5\n", "line 3: ragged rows"),
    ("1,2\n3,x4\n5,6\n", "line 2: cell 2 is not a number: 'x4'"),
    ("1 0\nnan 1\n-1 0\n", "line 2: cell 1 is 'nan'"),
    ("1 0\n0 inf\n-1 0\n", "line 2: cell 2 is 'inf'"),
    ("1 0\n0 1\n", "at least 3"),
    ("1 0\n", "at least 3"),
    ("2 2\n2 2\n2 2\n2 2\n", "coincident"),
    ("1 0\n1 0\n0 1\n1 0\n", "coincident"),
    ("0 0\n1 1\n2 2\n3 3\n", "collinear"),
    ("1e6 0\n1000001 1e-12\n1000002 2e-12\n", "collinear"),
    ("1 2 3 4\n5 6 7 8\n9 1 2 3\n", "wrong column count"),
])
def test_bad_input_exits_3_with_one_line_naming_the_file(capsys, tmp_path, content, pattern):
    p = write(tmp_path, "bad.csv", content)
    out_file = tmp_path / "cert.json"
    rc, out, err = run(capsys, "circle", str(p), "--certificate", str(out_file))
    assert rc == EXIT_INVALID_INPUT
    assert out == ""
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    assert str(p) in err and pattern in err, err
    assert not out_file.exists()
    assert sorted(os.listdir(tmp_path)) == ["bad.csv"]  # no temporary files left behind


def test_missing_file_exits_3(capsys, tmp_path):
    rc, out, err = run(capsys, "circle", str(tmp_path / "nope.csv"))
    assert rc == EXIT_INVALID_INPUT and "nope.csv" in err and len(err.splitlines()) == 1


def test_unknown_example_exits_3_and_lists_the_known(capsys):
    rc, _, err = run(capsys, "circle", "--example", "nope")
    assert rc == EXIT_INVALID_INPUT and "known examples: jywe1999" in err


@pytest.mark.parametrize("argv", [
    [], ["circle"], ["circle", "x.csv", "--example", "jywe1999"], ["circle", "--bogus", "x"],
    ["verify"], ["verify", "c.json"], ["nosuchcommand"],
])
def test_usage_errors_exit_2(capsys, argv):
    try:
        rc = main(argv)
    except SystemExit as exc:
        rc = exc.code
    assert rc == EXIT_USAGE
    assert "Traceback" not in capsys.readouterr().err


# --------------------------------------------------------------------------- output files

def test_certificate_file_holds_every_certificate(capsys, tmp_path):
    cert = tmp_path / "cert.json"
    rc, _, _ = run(capsys, "circle", "--example", "jywe1999", "--certificate", str(cert))
    assert rc == EXIT_OK
    doc = json.loads(cert.read_text())
    assert doc["schema"] == "tolerance.certificates/1"
    assert doc["input_sha256"] == load_example("jywe1999").input_sha256
    assert set(doc["certificates"]) == {"MZC", "MCC", "MIC"}
    for name, c in doc["certificates"].items():
        assert c["kind"] == f"circle.{name}" and c["n_points"] == 39
    assert sorted(os.listdir(tmp_path)) == ["cert.json"]


def test_existing_output_is_untouched_on_error(capsys, tmp_path):
    cert = write(tmp_path, "cert.json", "old contents\n")
    bad = write(tmp_path, "bad.csv", "1,2\n")
    rc, _, _ = run(capsys, "circle", str(bad), "--certificate", str(cert))
    assert rc == EXIT_INVALID_INPUT and cert.read_text() == "old contents\n"


def test_failed_write_leaves_no_partial_file(capsys, tmp_path, monkeypatch):
    cert = tmp_path / "cert.json"

    def boom(src, dst):
        raise OSError(28, "No space left on device", str(dst))

    monkeypatch.setattr(os, "replace", boom)
    monkeypatch.setattr(os, "link", boom)  # a new name is moved into place by a hard link
    rc, out, err = run(capsys, "circle", "--example", "jywe1999", "--certificate", str(cert))
    assert rc == EXIT_INVALID_INPUT and "No space left on device" in err
    assert os.listdir(tmp_path) == []


def test_output_directory_missing_exits_3(capsys, tmp_path):
    rc, _, err = run(capsys, "circle", "--example", "jywe1999", "--certificate",
                     str(tmp_path / "no" / "cert.json"))
    assert rc == EXIT_INVALID_INPUT and len(err.splitlines()) == 1


# --------------------------------------------------------------------------- verify

@pytest.fixture(scope="module")
def issued_once(tmp_path_factory):
    return issue_certificate(tmp_path_factory.mktemp("issued"), "pts.csv",
                             "x,y\n" + alternating_circle(14, (250.0, -80.0), 12.0, 0.004))


@pytest.fixture
def issued(tmp_path, issued_once):
    """Points and their certificates, issued once for the module; the test's own copies."""
    return copies(tmp_path, *issued_once)


def test_verify_fresh_certificate_exits_0(capsys, issued):
    data, cert = issued
    rc, out, err = run(capsys, "verify", str(cert), str(data))
    assert rc == EXIT_OK, out + err
    assert out.count(": certified:") == 3 and "all certificates certified" in out
    rc, out, _ = run(capsys, "verify", str(cert), str(data), "--json")
    doc = json.loads(out)
    assert rc == EXIT_OK and doc["all_certified"] and doc["input_sha256_matches"]
    assert {v["verdict"] for v in doc["verdicts"].values()} == {"certified"}


def test_verify_example(capsys, tmp_path):
    cert = tmp_path / "c.json"
    run(capsys, "circle", "--example", "jywe1999", "--certificate", str(cert))
    rc, out, _ = run(capsys, "verify", str(cert), "--example", "jywe1999")
    assert rc == EXIT_OK and "all certificates certified" in out


def _tamper(cert: Path, name: str, edit) -> None:
    doc = json.loads(cert.read_text())
    edit(doc["certificates"][name])
    cert.write_text(json.dumps(doc))


@pytest.mark.parametrize("name, edit", [
    ("MZC", lambda c: c["claim"].__setitem__("center", [
        float(Fraction(c["claim"]["center"][0])) + 1e-3, c["claim"]["center"][1]])),
    ("MZC", lambda c: c["claim"].__setitem__("r_outer", c["claim"]["r_outer"] - 1e-4)),
    ("MZC", lambda c: c["witness"].__setitem__("contacts_outer",
                                               c["witness"]["contacts_outer"][:1])),
    ("MCC", lambda c: c["claim"].__setitem__("radius", c["claim"]["radius"] * 0.999)),
    ("MIC", lambda c: c["claim"].__setitem__("radius", c["claim"]["radius"] * 1.001)),
    ("MIC", lambda c: c.__setitem__("kind", "circle.nonsense")),
])
def test_verify_tampered_certificate_exits_4(capsys, issued, name, edit):
    data, cert = issued
    _tamper(cert, name, edit)
    rc, out, _ = run(capsys, "verify", str(cert), str(data))
    assert rc == EXIT_NOT_CERTIFIED
    line = next(ln for ln in out.splitlines() if ln.startswith(name))
    assert ": certified:" not in line, line
    assert "NOT all certificates are certified" in out


def test_verify_with_a_point_added_exits_4(capsys, issued, tmp_path):
    data, cert = issued
    more = write(tmp_path, "more.csv", data.read_text() + "250.5,-80.25\n")
    rc, out, _ = run(capsys, "verify", str(cert), str(more))
    assert rc == EXIT_NOT_CERTIFIED
    assert out.count(": refuted:") == 3
    assert "sha256 differs" in out


def test_verify_same_points_reformatted_is_certified_with_a_note(capsys, issued, tmp_path):
    data, cert = issued
    lines = data.read_text().splitlines()
    same = write(tmp_path, "same.txt", "# reformatted\n" + "\n".join(
        ln.replace(",", "   ") for ln in lines[1:]) + "\n")
    rc, out, _ = run(capsys, "verify", str(cert), str(same))
    assert rc == EXIT_OK and "sha256 differs" in out


@pytest.mark.parametrize("content", ["not json", "[]", '{"schema": "other"}',
                                     '{"schema": "tolerance.certificates/1", "certificates": {}}'])
def test_verify_bad_certificate_file_exits_3(capsys, issued, content):
    data, cert = issued
    cert.write_text(content)
    rc, out, err = run(capsys, "verify", str(cert), str(data))
    assert rc == EXIT_INVALID_INPUT and len(err.splitlines()) == 1 and "Traceback" not in err


def test_verify_single_bare_certificate(capsys, issued, tmp_path):
    data, cert = issued
    one = tmp_path / "one.json"
    one.write_text(json.dumps(json.loads(cert.read_text())["certificates"]["MCC"]))
    rc, out, _ = run(capsys, "verify", str(one), str(data))
    assert rc == EXIT_OK and "circle.MCC: certified" in out


# --------------------------------------------------------------------------- subprocesses

def _env():
    env = dict(os.environ)
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    return env


def test_python_dash_m_tolerance(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "tolerance", "circle", "--example",
                           "jywe1999", "--json"], capture_output=True, text=True, env=_env(),
                          cwd=tmp_path, timeout=120)
    assert proc.returncode == 0, proc.stderr
    doc = json.loads(proc.stdout)
    assert abs(doc["references"]["MZC"]["ront"] - JYWE_MZC_WIDTH) <= 1e-9


def _console_script():
    here = Path(sys.executable).parent / ("tolerance.exe" if os.name == "nt" else "tolerance")
    return str(here) if here.exists() else shutil.which("tolerance")


def test_console_script_exit_codes(tmp_path):
    script = _console_script()
    assert script, "the 'tolerance' console script is not installed: pip install '.[test]'"
    bad = write(tmp_path, "bad.csv", "1,2\n3,oops\n4,5\n")
    proc = subprocess.run([script, "circle", str(bad)], capture_output=True, text=True,
                          timeout=120, cwd=tmp_path)
    assert proc.returncode == 3
    assert proc.stderr.strip() == f"tolerance circle: error: {bad}: line 2: cell 2 is not a " \
                                  f"number: 'oops'"
    proc = subprocess.run([script, "circle"], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    cert = tmp_path / "c.json"
    proc = subprocess.run([script, "circle", "--example", "jywe1999", "--certificate",
                           str(cert)], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0 and cert.exists()
    proc = subprocess.run([script, "verify", str(cert), "--example", "jywe1999"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stdout + proc.stderr


def test_console_script_out_of_tolerance_exits_5(capsys):
    # Jywe's certified MZC RONt is 8.5374644 um (docs/circles.md): T = 8 um, U = 0.5 um puts
    # it above T + U = 8.5 um, nonconformance proved; T = 9.5 um puts it below T - U = 9 um
    # exit 5 through the console script; 0 and 2 in-process (test_console_script_exit_codes
    # runs the script to exit 0 and 2)
    script = _console_script()
    assert script, "the 'tolerance' console script is not installed: pip install '.[test]'"
    base = ["circle", "--example", "jywe1999", "--report-units", "um", "--uncertainty", "0.5",
            "--tolerance"]
    proc = subprocess.run([script, *base, "8"], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 5 and "part          nonconformance proved" in proc.stdout
    rc, out, _ = run(capsys, *base, "9.5")
    assert rc == EXIT_OK and "part          conformance proved" in out
    try:  # a usage error: argparse's exit, or the code returned
        rc = main([*base, "0.4"])
    except SystemExit as exc:
        rc = exc.code
    err = capsys.readouterr().err
    assert rc == EXIT_USAGE and "less than the tolerance" in err
    assert "Traceback" not in err
