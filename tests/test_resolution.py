"""The input's reading resolution (tolerance.report._rounding.reading_resolution): readings
keep their finest decimal place; floats written at full precision (repr) are binary."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

import tolerance
from tolerance.io._fast import parse_fast
from tolerance.report._rounding import reading_resolution

from cli_helpers import run, write

N = 50


def _circle(k, r=10.0, lobes=0.001):
    t = 2 * math.pi * k / N
    rho = r + lobes * math.cos(3 * t)
    return rho * math.cos(t), rho * math.sin(t)


def repr_text(n=N) -> str:
    """Shortest-repr floats: 10.001,0.0 then 16-17 digits and e-notation residues
    (sin(pi) * r = 1.2e-15 at k = 25: a computed zero)."""
    return "".join(f"{x!r},{y!r}\n" for x, y in map(_circle, range(n)))


def readings_text(decimals=4, residue=False) -> str:
    rows = [(f"{x:.{decimals}f}", f"{y:.{decimals}f}") for x, y in map(_circle, range(N))]
    if residue:  # one y as a float's residue of a computed zero, in e-notation
        rows[25] = (rows[25][0], "1.2245243344674385e-15")
    return "".join(f"{x},{y}\n" for x, y in rows)


def test_the_repr_file_is_binary_in_text_html_and_json(capsys, tmp_path):
    text = repr_text()
    assert "e-" in text and "10.001,0.0\n" in text  # the case of the issue
    data = write(tmp_path, "F.csv", text)
    html = tmp_path / "R.html"
    rc, out, err = run(capsys, "circle", str(data), "--html", str(html))
    assert rc == 0, err
    page = html.read_text(encoding="utf-8")
    for doc in (out, page):
        assert "input's resolution" not in doc
        assert "0.000000000000000" not in doc  # no silly resolution (the old 1e-31 mm)
        assert "floats written at full precision" in doc
        assert "resolution of the data" not in doc  # no coarse-resolution warning
    assert "resolution of the data" not in err
    rc, out, _ = run(capsys, "circle", str(data), "--json")
    assert rc == 0
    doc = json.loads(out)
    assert "0.000000000000000000000000000001" not in out
    assert doc.get("input", {}).get("resolution") is None
    pts = tolerance.read_points(str(data))
    assert tolerance.report.describe_input(pts)["resolution"] is None


@pytest.mark.parametrize("residue", [False, True])
def test_four_decimal_readings_keep_their_resolution(capsys, tmp_path, residue):
    data = write(tmp_path, "R.csv", readings_text(4, residue))
    pts = tolerance.read_points(str(data))
    assert tolerance.report.describe_input(pts)["resolution"] == "0.0001"
    rc, out, _ = run(capsys, "circle", str(data))
    assert rc == 0
    assert "the input's resolution 0.0001 mm" in out
    # MZC RONt printed to 4 decimals (RONt is about 0.002 mm)
    row = next(line for line in out.splitlines() if line.startswith("MZC"))
    assert row.split()[-2].count(".") == 1 and len(row.split()[-2].split(".")[1]) == 4


def test_a_residue_does_not_hide_a_coarse_resolution(capsys, tmp_path):
    """1-decimal readings with one computed-zero residue: 0.1 mm, coarser than RONt/10, so
    the warning stays (the residue's 1e-31 place neither fools nor silences it)."""
    data = write(tmp_path, "C.csv", readings_text(1, residue=True))
    rc, out, err = run(capsys, "circle", str(data))
    assert rc == 0
    assert "the input's resolution 0.1 mm" in out
    assert "the resolution of the data, 0.1 mm" in err


@pytest.mark.parametrize("rows, expected", [
    # genuine readings: the finest place of any cell (constructed truth)
    ([("1.250", "7"), ("-0.5", "2")], "0.001"),
    ([("12", "3"), ("0", "-4")], "1"),
    ([("2e-5", "1.5e-5"), ("3e-5", "0")], "0.000001"),  # e-notation readings at their scale
    # mixed: one full-precision column or cell makes the text binary
    ([("10.0012", "9.921730163534795"), ("-0.0007", "9.9981")], None),
    ([("10.0", "0.0"), ("9.921730163534795", "1.2534060046693538")], None),
    ([("1.00000000000000", "2")], None),  # %.14f near 1: 15 significant digits
    ([("123456789012.34", "1")], "0.01"),  # 14 digits: still a reading
    # residues of computed zeros are left out, whatever their digits
    ([("10.0012", "6.123233995736766e-16"), ("-0.0007", "9.9981")], "0.0001"),
    ([("10.5", "0.0e+00"), ("-1.5", "2.5")], "0.1"),
    # e-notation 8 decades below the largest: a reading, not a residue
    ([("10.5", "1e-7"), ("-1.5", "2.5")], "0.0000001"),
    # a place finer than float64's spacing is not a resolution
    ([("1e+20", "3"), ("0.5", "0")], None),
    ([("0", "0")], "1"),
])
def test_rule(rows, expected):
    assert reading_resolution(rows) == expected


def _never_finer_than_float_spacing(rows, res):
    top = max(abs(float(c)) for row in rows for c in row)
    assert res is None or float(res) >= math.ulp(top)


@pytest.mark.parametrize("body", [
    "10.001,0.0\n9.922069458065366,1.253448867536511\n-3,0.25\n",
    "10.0012,-0.0007\n9.9981,0.5\n",
    "0.00123,12.5\n+.5,7.25\n-0,0.000\n",
    "123456789012.5,0.00001\n1,2\n",  # 0.00001 < ulp(1.2e11): binary
    "0.5,0.25\n0.125,0.0625\n",
    "-0.000012345678,1\n0.5,-0.000000000001\n",  # long cells, few digits: readings
    "2,3\n123456789012345,1\n",  # 15 digits: binary
    "9999.99999,0.001\n1000,0\n",
])
def test_fast_path_agrees_with_the_cells(body):
    """The facts found on the bytes (large files) give the rule read from the cells."""
    got = parse_fast(body.encode(), ds=False)
    assert got is not None
    rows = got[2]
    cells = [tuple(line.split(",")) for line in body.splitlines()]
    assert reading_resolution(rows) == reading_resolution(cells)
    _never_finer_than_float_spacing(cells, reading_resolution(cells))


def test_large_repr_file_is_binary(tmp_path):
    """A file over the fast reader's threshold (1 MiB): repr floats are binary there too."""
    rng = np.random.default_rng(5)
    t = rng.uniform(0, 2 * np.pi, 40000)
    rows = [f"{x!r},{y!r}\n" for x, y in zip((10 * np.cos(t)).tolist(),
                                             (10 * np.sin(t)).tolist())]
    body = "".join(r for r in rows if "e" not in r)  # the fast reader takes plain decimals
    assert len(body) > 1 << 20
    path = tmp_path / "big.csv"
    path.write_text(body)
    pts = tolerance.read_points(str(path))
    assert getattr(pts.text, "digits", None) is not None  # the fast path read it
    assert tolerance.report.describe_input(pts)["resolution"] is None
    short = "".join(f"{x:.4f},{y:.4f}\n" for x, y in zip(10 * np.cos(t), 10 * np.sin(t)))
    path.write_text(short * 2)
    assert len(short * 2) > 1 << 20
    assert tolerance.report.describe_input(tolerance.read_points(str(path)))["resolution"] \
        == "0.0001"


def test_the_reader_stops_counting_at_the_same_threshold():
    from tolerance.io import _fast
    from tolerance.report import _rounding

    assert _fast.FULL_PRECISION_DIGITS == _rounding.FULL_PRECISION_DIGITS


_cell = st.builds(
    lambda sign, whole, frac: sign + (whole or "0") + ("." + frac if frac else ""),
    st.sampled_from(["", "-", "+"]),
    st.text("0123456789", max_size=12), st.text("0123456789", max_size=12))


@settings(max_examples=60)
@given(st.lists(st.tuples(_cell, _cell), min_size=1, max_size=6))
@example([("0.000000000000001", "1"), ("10", "1")])
def test_fast_facts_agree_with_the_cells_on_random_decimals(rows):
    """The byte facts of the large-file reader and the cell rule: the same answer, and
    never a resolution finer than the float spacing of the largest value."""
    body = "".join(f"{x},{y}\n" for x, y in rows)
    got = parse_fast(body.encode(), ds=False)
    assert got is not None
    assert reading_resolution(got[2]) == reading_resolution(rows)
    _never_finer_than_float_spacing(rows, reading_resolution(rows))
