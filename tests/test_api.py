"""tolerance.roundness: the Python API of the roundness report, one code path with
``tolerance circle`` (the same JSON), its input forms (array, PointSet, path) and its
option errors; circle_report computing the hashes itself."""

from __future__ import annotations

import hashlib
import json
import subprocess
import sys

import numpy as np
import pytest

import reference
import tolerance
from tolerance.cli import main
from tolerance.report import CircleReport, REFERENCES, circle_report

R, A = 2.0, 0.003  # the three-lobe profile r = R + A cos(3 theta)


def three_lobe_text(n=120):
    """n points (n a multiple of 6) of r = R + A cos 3 theta as 17-digit decimal text.

    Constructed truth: the radii are R + A at theta = 0, 120, 240 degrees and R - A at
    60, 180, 300 degrees, six alternating extremes about the origin, so the minimum zone
    is the annulus about the origin (ISO 12181-1 MZCI: four alternating contacts
    suffice) and RONt = 2 A."""
    t = 2 * np.pi * np.arange(n) / n
    r = R + A * np.cos(3 * t)
    return "".join(f"{x:.17g},{y:.17g}\n" for x, y in zip(r * np.cos(t), r * np.sin(t)))


@pytest.fixture(scope="module")
def lobe_file(tmp_path_factory):
    p = tmp_path_factory.mktemp("api") / "lobes.csv"
    p.write_text(three_lobe_text())
    return p


def test_roundness_is_the_cli_json(lobe_file, capsys):
    rc = main(["circle", str(lobe_file), "--json", "--tolerance", "0.01", "--filter", "15",
               "--harmonics", "6"])  # 120 points: 8 per 15 UPR undulation (>= 7)
    cli = json.loads(capsys.readouterr().out)
    rep = tolerance.roundness(lobe_file, tolerance="0.01", filter=15, harmonics=6)
    assert isinstance(rep, CircleReport) and rc == 0
    assert json.loads(json.dumps(rep.to_json(), allow_nan=False)) == cli


def test_constructed_three_lobes(lobe_file):
    rep = tolerance.roundness(str(lobe_file))
    mzc = rep["MZC"]
    assert mzc.verdict == "certified"
    assert abs(float(mzc.result.ront) - 2 * A) < 1e-12
    assert np.allclose(np.asarray(mzc.result.center, float), 0.0, atol=1e-12)
    # the input's hash is of the file's bytes (computed independently here)
    assert rep.input_sha256 == hashlib.sha256(lobe_file.read_bytes()).hexdigest()
    assert rep.source == str(lobe_file)


def test_array_pointset_and_path_agree(lobe_file):
    rows = [line.split(",") for line in three_lobe_text().split()]
    by_path = tolerance.roundness(lobe_file)
    by_text = tolerance.roundness(rows)  # decimal strings: taken exactly, as the file
    by_set = tolerance.roundness(reference.validate_points(rows))
    by_floats = tolerance.roundness(np.array(rows, dtype=float))
    # the hash of decimal input is of its text, of binary floats of their bytes
    assert by_text.points_sha256 == by_set.points_sha256 == by_path.points_sha256
    assert by_floats.points_sha256 != by_path.points_sha256
    for rep in (by_text, by_set, by_floats):
        for name, _, _ in REFERENCES:
            assert float(rep[name].result.ront) == float(by_path[name].result.ront)
    assert by_text.resolution == by_path.resolution and by_floats.resolution is None


def test_decisions_on_the_constructed_value(lobe_file):
    ok = tolerance.roundness(lobe_file, tolerance="0.009", uncertainty="0.001")
    bad = tolerance.roundness(lobe_file, tolerance="0.004", uncertainty="0.001")
    open_ = tolerance.roundness(lobe_file, tolerance="6", uncertainty="1", units="mm",
                                report_units="um")  # 6 um: 5 <= 6 <= 7
    assert ok.decision.result == "conformance proved"
    assert bad.decision.result == "nonconformance proved"
    assert open_.decision.result not in ("conformance proved", "nonconformance proved")
    assert "RONt / um" in open_.to_text()


def test_renderings(lobe_file):
    rep = tolerance.roundness(lobe_file, harmonics=4, meta={"part": "P-1"}, date="today")
    assert rep.to_text().startswith("circle: 120 points")
    page = rep.to_html()
    assert page.startswith("<!DOCTYPE html>") and "P-1" in page and "<svg" in page
    pytest.importorskip("matplotlib")
    assert rep.to_pdf()[:5] == b"%PDF-"


def test_polar_columns_refused_unless_xy():
    t = np.linspace(0, 350, 36)
    polar = np.c_[t, 20 + 0.01 * np.cos(3 * np.radians(t))]
    with pytest.raises(tolerance.InvalidInputError, match="polar"):
        tolerance.roundness(polar)
    assert tolerance.roundness(polar, xy=True)["MZC"].evaluated


@pytest.mark.parametrize("kwargs, match", [
    ({"filter": 40}, "filter must be one of"),
    ({"filter_type": "gaussian"}, "needs a filter"),
    ({"harmonics": 0}, "harmonics"),
    ({"tolerance": "-1"}, "T"),
    ({"uncertainty": "0.1"}, "uncertainty needs a tolerance"),
    ({"units": "cm"}, "units"),
    ({"digits": 31}, "digits"),
    ({"digits": 2.5}, "digits"),
    ({"meta": {"operator": "a\tb"}}, "printable"),
    ({"part": "A", "meta": {"part": "B"}}, "differ"),
])
def test_bad_options_are_value_errors(kwargs, match):
    pts = [[1, 0], [0, 1], [-1, 0], [0, -1.01], [0.7, 0.7]]
    with pytest.raises(ValueError, match=match):
        tolerance.roundness(pts, **kwargs)


def test_circle_report_computes_the_hashes():
    pts = reference.validate_points([[1, 0], [0, 1], [-1, 0], [0, -1.01]])
    res = {name: getattr(reference, func)(pts) for name, func, _ in REFERENCES}
    rep = circle_report(res, points=pts)
    assert rep.input_sha256 == rep.points_sha256 == pts.sha256() and rep.n_points == 4
    assert circle_report(res, points=pts, source="given").source == "given"
    with pytest.raises(TypeError, match="points="):
        circle_report(res)


def test_roundness_is_lazy_and_version_needs_no_numpy():
    code = ("import sys, tolerance; v = tolerance.__version__; "
            "assert 'numpy' not in sys.modules; assert 'roundness' in dir(tolerance); "
            "f = tolerance.roundness; assert 'numpy' not in sys.modules; print(f.__name__)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    assert out.strip() == "roundness"
