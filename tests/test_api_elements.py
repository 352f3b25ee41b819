"""The Python report API of the 3-D elements (``tolerance.sphericity``, ``cylindricity``,
``conicity``): the same document as the command, the ISO 14253-1 decision zones on a
constructed truth, bad input with the command's message; ``tolerance.roundness`` on 3-D
points near a plane; the line and plane warnings on stderr.

Truths are constructed, not copied from our output: the octahedron with one pole at 1.01
has the MZ sphericity 1.005 - sqrt(1.000025) (by symmetry the MZ centre is (0, 0, -0.005):
both poles 1.005 from it, the equator sqrt(1 + 0.005**2)); three rings of the unit
cylinder with one point pushed out by 0.01 lie in the zone of radii 1 and 1.01 about z, so
their minimum zone is at most 0.01.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

import tolerance
from reference import InvalidInputError
from tests.cli_helpers import run, write
from tolerance.report import element_full_report
from tolerance.report._decision import CONFORMANCE_PROVED, NONCONFORMANCE_PROVED, NOT_PROVED

_SPHERE = [["1", "0", "0"], ["0", "1", "0"], ["-1", "0", "0"], ["0", "-1", "0"],
           ["0", "0", "1"], ["0", "0", "-1.01"]]
_SPHERE_MZ = 1.005 - 1.000025 ** 0.5

_RING = [("1", "0"), ("0", "1"), ("-1", "0"), ("0", "-1")]
_CYLINDER = [[x, y, z] for z in ("0", "1", "2") for x, y in _RING]
_CYLINDER[5] = ["0", "1.01", "1"]

_CONE = [[x, y, z] for z, r in (("0", "1"), ("1", "2"), ("2", "3"))
         for x, y in ((r, "0"), ("0", r), ("-" + r, "0"), ("0", "-" + r))]
_CONE[5] = ["0", "2.01", "1"]


def _file(tmp_path, name, rows):
    return write(tmp_path, name, "".join(" ".join(r) + "\n" for r in rows))


@pytest.mark.parametrize("element, api, rows, cli_args, api_args", [
    ("sphere", tolerance.sphericity, _SPHERE, (), {}),
    ("cylinder", tolerance.cylindricity, _CYLINDER, ("--cells", "8"), {"cells": 8}),
    ("cone", tolerance.conicity, _CONE, (), {}),  # the default 3 cells on both sides
])
def test_api_and_cli_print_the_same_json(tmp_path, capsys, element, api, rows, cli_args,
                                         api_args):
    f = _file(tmp_path, f"{element}.txt", rows)
    # the limits in um for points in mm: 20 um against forms of at most 10 um
    opts = ("--tolerance", "20", "--uncertainty", "1", "--units", "mm", "--report-units",
            "um", "--meta", "operator=A. Smith", "--digits", "5")
    rc, out, err = run(capsys, element, str(f), "--json", *opts, *cli_args)
    assert rc == 0, err
    rep = api(f, tolerance="20", uncertainty="1", units="mm", report_units="um",
              meta={"operator": "A. Smith"}, digits=5, **api_args)
    assert json.loads(out) == json.loads(json.dumps(rep.to_json()))
    assert rep.element == element and rep.decision.result == CONFORMANCE_PROVED
    assert rep.to_json()["units"]["form"] == "um"
    if element == "sphere":  # (the cylinder's and the cone's solvers are the slow ones)
        # an array of the same decimals: the same references (the source and hash aside)
        doc = api(rows, tolerance="0.02", uncertainty="0.001", **api_args).to_json()
        assert doc["references"] == json.loads(out)["references"]
        assert doc["points_sha256"] == json.loads(out)["points_sha256"]
        # and the text table is the command's
        rc, text, _ = run(capsys, element, str(f), *opts, *cli_args)
        assert text == rep.to_text() + "\n"


@pytest.mark.parametrize("t, u, expected", [
    ("0.006", "0.001", CONFORMANCE_PROVED),      # upper 0.0049875 <= 0.005
    ("0.005", None, CONFORMANCE_PROVED),         # U not given: 0.0049875 <= 0.005
    ("0.00498", None, NONCONFORMANCE_PROVED),    # lower 0.0049875 > 0.00498
    ("0.0045", "0.0004", NONCONFORMANCE_PROVED),  # lower 0.0049875 > 0.0049
    ("0.005", "0.0005", NOT_PROVED),             # 0.0045 < 0.0049875 <= 0.0055
    ("0.0045", "0.0005", NOT_PROVED),            # lower == 0.0049875 <= 0.005: not >
])
def test_sphericity_decision_zones_on_the_constructed_truth(t, u, expected):
    rep = tolerance.sphericity(_SPHERE, tolerance=t, uncertainty=u)
    d = rep.decision
    assert rep["MZ"]["verdict"] == "certified" and d.value_proved
    assert float(d.lower) <= _SPHERE_MZ <= float(d.upper)
    assert float(d.upper) - float(d.lower) < 1e-12
    assert d.result == expected


def test_sphericity_in_report_units_converts_the_limits_exactly():
    # 4.98 um and 5 um about a 4.9875 um sphericity of points in mm
    assert tolerance.sphericity(_SPHERE, tolerance="5", report_units="um"
                                ).decision.result == CONFORMANCE_PROVED
    assert tolerance.sphericity(_SPHERE, tolerance="4.98", report_units="um"
                                ).decision.result == NONCONFORMANCE_PROVED


def test_cylindricity_decides_on_the_proved_bracket():
    # the zone about z proves MZ <= 0.01: conformance to 0.02 is provable with any
    # budget; a bracket [lower, ~0.01] with a lower bound below 0.009 cannot prove
    # conformance to T - U = 0.009, nor nonconformance beyond T + U = 0.011
    ok = tolerance.cylindricity(_CYLINDER, tolerance="0.02", cells=8)
    lo, hi = ok["MZ"]["bounds"]
    assert 0 <= lo <= hi <= 0.01 + 1e-12 and ok.decision.result == CONFORMANCE_PROVED
    assert ok.decision.value_proved
    # the same results decided against other limits (the report is a pure function of them)
    pts = tolerance.validate_points(_CYLINDER, dim=3)
    near = element_full_report("cylinder", pts, ok.results, tolerance="0.01",
                               uncertainty="0.001")
    assert near["MZ"]["bounds"][0] < 0.009 < near["MZ"]["bounds"][1]
    assert near.decision.result == NOT_PROVED
    # the LS cylinder's form is computed, never a proof
    ls = element_full_report("cylinder", pts, ok.results, tolerance="0.02",
                             decision_reference="LS")
    assert not ls.decision.value_proved


def test_cylindricity_progress_callback_is_called():
    seen = []
    tolerance.cylindricity(_CYLINDER, cells=4, progress=lambda *a: seen.append(a))
    assert seen and all(len(a) == 4 and a[1] == 4 for a in seen)


def test_conicity_upper_bound_holds_the_constructed_zone():
    rep = tolerance.conicity(_CONE, tolerance="0.0071")
    lo, hi = rep["MZ"]["bounds"]
    # about the generating cone the pushed point is 0.01 cos(45 deg) off, the rest on it
    assert 0 <= lo <= hi <= 0.01 * 0.5 ** 0.5
    assert rep.decision.result == CONFORMANCE_PROVED


@pytest.mark.parametrize("element, api, text, needle", [
    ("sphere", tolerance.sphericity, "0 0 0\n1 0 0\n0 1 0\n", "at least 4"),
    ("sphere", tolerance.sphericity, "0 0 0\n1 0 0\n0 1 0\n1 1 0\n2 3 0\n", "coplanar"),
    ("sphere", tolerance.sphericity, "0 0 0\n1 0 0\nnan 1 0\n0 0 1\n", "finite"),
    ("sphere", tolerance.sphericity, "0 0\n1 0\n0 1\n1 1\n", "3 coordinates"),
    ("cylinder", tolerance.cylindricity, "0 0 0\n1 1 1\n2 2 2\n3 3 3\n4 4 4\n", "collinear"),
    ("cone", tolerance.conicity, "0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 1 1\n", "at least 6"),
])
def test_bad_input_raises_the_message_the_command_prints(tmp_path, capsys, element, api,
                                                         text, needle):
    f = write(tmp_path, "bad.txt", text)
    rc, out, err = run(capsys, element, str(f))
    assert rc == 3 and out == ""
    with pytest.raises(InvalidInputError) as exc:
        api(f)
    assert err == f"tolerance {element}: error: {exc.value}\n"
    assert needle in str(exc.value)


def test_bad_arrays_and_options(monkeypatch):
    with pytest.raises(InvalidInputError, match="shape"):
        tolerance.sphericity([[0, 0], [1, 0], [0, 1], [1, 1]])
    with pytest.raises(InvalidInputError, match="row"):
        tolerance.cylindricity([[0, 0, 0], [1, 0, 0], [0, float("nan"), 0], [0, 0, 1],
                                [1, 1, 1]])
    for kwargs, needle in (({"cells": 0}, "cells"), ({"cells": 1001}, "cells"),
                           ({"cells": True}, "cells"), ({"cells": 2.5}, "cells"),
                           ({"uncertainty": "0.001"}, "needs a tolerance"),
                           ({"tolerance": "0.01", "uncertainty": "0.02"}, "U"),
                           ({"units": "cm"}, "cm"), ({"digits": 31}, "digits"),
                           ({"decision_reference": "MZC"}, "decision_reference")):
        with pytest.raises(ValueError, match=needle):
            tolerance.cylindricity(_CYLINDER, **kwargs)
    from tolerance.cli import _element

    def no_solver(*args, **kwargs):
        raise AssertionError("a solver ran before the options were checked")

    monkeypatch.setattr(_element, "evaluate_element", no_solver)
    with pytest.raises(ValueError, match="meta"):
        tolerance.conicity(_CONE, meta={"": "x"})
    with pytest.raises(ValueError, match="no cell budget"):
        _element.element_evaluation("sphere", tolerance.validate_points(_SPHERE, dim=3),
                                    cells=3)


def test_roundness_of_3d_points_near_a_plane(tmp_path):
    # a circle of radius 6 about (40, -12, 7) on a plane tilted about x (normal
    # (0, -0.6, 0.8)): the centre in the input's coordinates, as for a 3-column file
    t = np.linspace(0, 2 * np.pi, 24, endpoint=False)
    u, v = np.array([1.0, 0.0, 0.0]), np.array([0.0, 0.8, 0.6])
    r = 6.0 + 0.001 * np.cos(3 * t)
    P = np.array([40.0, -12.0, 7.0]) + r[:, None] * (np.cos(t)[:, None] * u
                                                     + np.sin(t)[:, None] * v)
    rows = [[repr(float(c)) for c in p] for p in P]
    from_array = tolerance.roundness(rows).to_json()
    from_file = tolerance.roundness(_file(tmp_path, "c3.txt", rows)).to_json()
    assert from_array["references"] == from_file["references"]
    assert from_array["projection"] == from_file["projection"]
    mzc = from_array["references"]["MZC"]
    assert np.allclose(mzc["center"], (40.0, -12.0, 7.0), atol=1e-9)
    assert mzc["verdict"] == "certified"
    assert abs(mzc["ront"] - 0.002) < 1e-6  # 3 lobes of 0.001 amplitude, 24 points
    # a constant column is dropped, as for a file
    flat = tolerance.roundness([["1", "5", "0"], ["0", "5", "1"], ["-1", "5", "0"],
                                ["0", "5", "-1.01"]]).to_json()
    assert flat["dropped_column"] == "y"


@pytest.mark.parametrize("feature, rows", [
    ("line", [["0", "0"], ["1", "0.5"], ["2", "0"], ["3", "0.2"]]),
    ("plane", [["0", "0", "0"], ["1", "0", "0.5"], ["0", "1", "0.5"], ["1", "1", "0"],
               ["0.5", "0.5", "0.2"]]),
])
def test_line_and_plane_warnings_on_stderr(tmp_path, capsys, feature, rows):
    f = _file(tmp_path, f"{feature}.txt", rows)
    rc, out, err = run(capsys, feature, str(f))
    api = tolerance.straightness if feature == "line" else tolerance.flatness
    warnings = api(f).warnings
    assert warnings and "resolution" in warnings[0]
    assert err == "".join(f"tolerance {feature}: warning: {w}\n" for w in warnings)
    assert rc == 0 and "warning" in out.lower()  # and still in the rendering
    # --json: the same warnings on stderr, the document on stdout
    rc, out, err = run(capsys, feature, str(f), "--json")
    assert err.count("warning:") == len(warnings) and json.loads(out)["schema"]


def test_default_cell_budgets_are_the_commands():
    import inspect

    from tolerance.cli._main import _parser_for

    for element, api in (("cylinder", tolerance.cylindricity), ("cone", tolerance.conicity)):
        cli_default = _parser_for([element]).parse_args([element, "FILE"]).cells
        assert inspect.signature(api).parameters["cells"].default == cli_default
