"""STRt/p/v/q (ISO 12780-1) and FLTt/p/v/q (ISO 12781-1) in the line and plane reports,
against constructed truths: deviations with zero mean and zero covariance with the
coordinates, so that the least-squares line / plane is the axis line / plane exactly and
the minimum zone is known by its alternating contacts."""

from __future__ import annotations

import json
import math

import pytest

from tolerance.cli import main

# y = e at x = -2..2: sum e = 0, sum x e = 0 -> LS line y = 0; the minimum zone is
# horizontal (upper contact at x = 0 between lower contacts at x = -1, 1: alternation),
# width 0.5, median y = 0.05 (deviations 0, -0.25, 0.25, -0.25, 0)
LINE = "-2,0.05\n-1,-0.2\n0,0.3\n1,-0.2\n2,0.05\n"
LINE_LS = {"STRt": 0.5, "STRp": 0.3, "STRv": 0.2, "STRq": math.sqrt(0.175 / 5)}
LINE_MZ = {"STRt": 0.5, "STRp": 0.25, "STRv": 0.25, "STRq": math.sqrt(3 * 0.0625 / 5)}

# z on the 3 x 3 grid {-1, 0, 1}^2: 0.3 at the centre, -0.1 at the edge midpoints, 0.025
# at the corners (sum 0, symmetric: LS plane z = 0); the minimum zone is horizontal (the
# upper contact projects inside the square of the four lower ones), width 0.4, median
# z = 0.1 (deviations 0.2, -0.2, -0.075)
Z = {(0, 0): "0.3", (1, 0): "-0.1", (-1, 0): "-0.1", (0, 1): "-0.1", (0, -1): "-0.1",
     (1, 1): "0.025", (1, -1): "0.025", (-1, 1): "0.025", (-1, -1): "0.025"}
PLANE = "".join(f"{x},{y},{z}\n" for (x, y), z in Z.items())
PLANE_LS = {"FLTt": 0.4, "FLTp": 0.3, "FLTv": 0.1,
            "FLTq": math.sqrt((0.09 + 4 * 0.01 + 4 * 0.025 ** 2) / 9)}
PLANE_MZ = {"FLTt": 0.4, "FLTp": 0.2, "FLTv": 0.2,
            "FLTq": math.sqrt((0.04 + 4 * 0.04 + 4 * 0.075 ** 2) / 9)}


def oriented(expected, entry, axis):
    """The expectation for deviations positive along +axis, swapped (p <-> v) when the
    reported normal points the other way."""
    normal = entry.get("normal")
    if normal[axis] > 0:
        return expected
    t, p, v, q = expected
    return {t: expected[t], p: expected[v], v: expected[p], q: expected[q]}


@pytest.mark.parametrize("feature, text, axis, want", [
    ("line", LINE, 1, {"LS": LINE_LS, "MZ": LINE_MZ}),
    ("plane", PLANE, 2, {"LS": PLANE_LS, "MZ": PLANE_MZ}),
])
def test_parameters_constructed(capsys, tmp_path, feature, text, axis, want):
    p = tmp_path / "pts.csv"
    p.write_text(text)
    assert main([feature, str(p), "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    value_key = "straightness" if feature == "line" else "flatness"
    for name, expected in want.items():
        entry = doc["references"][name]
        got = entry["parameters"]
        for key, value in oriented(expected, entry, axis).items():
            assert got[key] == pytest.approx(value, abs=1e-12), (name, key)
        # t of the MZ is the certified zone width (a second route to the same number)
        t_key = list(expected)[0]
        assert got[t_key] == pytest.approx(entry[value_key], abs=1e-12)
    assert main([feature, str(p)]) == 0
    out = capsys.readouterr().out
    assert ("ISO 12780-1:2011" if feature == "line" else "ISO 12781-1:2011") in out
    assert "computed, not proved" in out


def test_no_parameters_for_a_spatial_line(capsys, tmp_path):
    p = tmp_path / "l3.csv"
    p.write_text("0,0,0\n1,0.1,0\n2,0,0.1\n3,-0.1,0\n4,0,-0.05\n")
    main(["line", str(p), "--json"])
    doc = json.loads(capsys.readouterr().out)
    assert all("parameters" not in e for e in doc["references"].values())
