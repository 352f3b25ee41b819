"""Least-squares cones in the generator (the null-space method on the six parameters of an
axis, a half-angle and a distance) graded on axis, apex angle and size.

Thresholds written before the run (issue 11's acceptance): our ``least_squares_cone`` on
the unrounded points agrees with the constructed cone to 1e-12 relative (of the size plus
the axis point's distance from the origin; angles in radians times the size), and printed
to ``report_decimals`` on the rounded points it is correct to every digit of the 40-digit
reference (MPE 0).  The grading rules are checked on cones built by hand: the same cone
given by another axis point passes, a reversed axis or an unadjusted distance fails.
"""

import math
from decimal import Decimal

import numpy as np
import pytest

import reference
from conformance import (CYLINDER_FAMILIES, PARAMETERS, generate, grade_feature, read_suite)
from reference import InvalidInputError
from tolerance import read_points
from tolerance.cli import main


def _before(case):
    return reference.least_squares_cone(reference.validate_points(
        [list(r) for r in case.unrounded], dim=3))


def test_ls_cones_agree_with_the_construction_and_every_published_digit():
    worst = 0.0
    for family in CYLINDER_FAMILIES:
        for case in generate("cone", "LS", family, 2, seed=7, n_max=200):
            before = _before(case)
            con = case.constructed
            rc = np.array([float(x) for x in con["center"]])
            rd = np.array([float(x) for x in con["direction"]])
            d = np.array(before.axis_direction)
            scale = case.size + float(np.linalg.norm(rc))
            err = max(float(np.linalg.norm(np.cross(rc - np.array(before.axis_point), d))),
                      float(np.linalg.norm(np.cross(rd, d))) * case.size,
                      abs(before.distance - float(con["distance"])),
                      math.radians(abs(before.apex_angle_degrees - float(con["apex_angle"])))
                      * case.size)
            assert float(rd @ d) > 0, case.id  # the way the cone widens
            assert err <= 1e-12 * scale, (case.id, err / scale)
            worst = max(worst, err / scale)
            after = reference.least_squares_cone(case.points())
            k = case.parameters["report_decimals"]
            res = {"center": [f"{x:.{k}f}" for x in after.axis_point],
                   "direction": [f"{x:.{k}f}" for x in after.axis_direction],
                   "distance": f"{after.distance:.{k}f}",
                   "apex_angle": f"{after.apex_angle_degrees:.{k}f}"}
            g = grade_feature(case.id, "cone", case.reference, res, size=case.size,
                              uncertainty=case.uncertainty,
                              mpe=dict.fromkeys(PARAMETERS, 0.0))
            assert g.passed and list(g.parameters) == ["position", "orientation", "size",
                                                       "angle"], (case.id, g.message)
    assert 0 < worst


def _hand_cone():
    """A cone given exactly (7 decimals): axis z through (1, 2, 3), half-angle 30 degrees,
    s = 2."""
    return {"center": ("1.0000000", "2.0000000", "3.0000000"),
            "direction": ("0.0000000", "0.0000000", "1.0000000"), "distance": "2.0000000",
            "apex_angle": "60.0000000"}


def test_cone_grading_rules():
    ref = _hand_cone()
    zero = dict.fromkeys(PARAMETERS, 0.0)
    assert grade_feature("c", "cone", ref, ref, size=4.0, mpe=zero).passed
    # the same cone reported at the axis point moved by t = 0.75 along the axis: s grows by
    # t sin(30 deg) = 0.375 exactly
    at = ("1.0000000", "2.0000000", "3.7500000")
    g = grade_feature("c", "cone", ref, ref | {"center": at, "distance": "2.3750000"},
                      size=4.0, mpe=zero)
    assert g.passed and g.parameters["size"].value == pytest.approx(0.0, abs=1e-15), g.message
    # moved without adjusting s: size fails by 0.375
    g = grade_feature("c", "cone", ref, ref | {"center": at}, size=4.0)
    assert not g.passed and g.parameters["size"].value == pytest.approx(0.375)
    assert g.message.startswith("fails size")
    # the axis reversed is another cone (narrowing the other way): orientation pi
    g = grade_feature("c", "cone", ref, ref | {"direction": ("0", "0", "-1")}, size=4.0)
    assert g.parameters["orientation"].value == pytest.approx(math.pi) and not g.passed
    # an apex angle 1e-6 degrees off, both printed with 7 decimals: charged 1e-6 deg less
    # the half units of both (1e-7 deg), in radians, against the default MPE 1e-9 rad
    g = grade_feature("c", "cone", ref, ref | {"apex_angle": "60.0000010"}, size=4.0)
    a = g.parameters["angle"]
    assert a.value == pytest.approx(math.radians(1e-6))
    assert a.allowance == pytest.approx(math.radians(1e-7))
    assert a.excess == pytest.approx(math.radians(9e-7)) and not a.passed
    assert g.message.startswith("fails angle") and g.parameters["size"].passed
    g = grade_feature("c", "cone", ref, {"center": ref["center"]}, size=4.0)
    assert not g.passed and "lacks direction, distance, apex_angle" in g.message


def test_cone_suite_layout_and_cli(tmp_path, capsys):
    out = tmp_path / "cones"
    assert main(["conformance", "generate", "--element", "cone", "--criterion", "LS",
                 "--family", "partial-arc", "--count", "2", "--seed", "3",
                 "--out", str(out)]) == 0
    _, docs = read_suite(out)
    fit = (out / f"{docs[0]['id']}.fit").read_text().split()
    ref = docs[0]["reference"]
    # NIST's cone layout: axis point (3), direction (3), distance, full apex angle (deg)
    assert fit == [*ref["center"], *ref["direction"], ref["distance"], ref["apex_angle"]]
    assert 4 <= float(Decimal(ref["apex_angle"])) <= 70
    rows = ["id,center_x,center_y,center_z,direction_x,direction_y,direction_z,distance,"
            "apex_angle"]
    for doc in docs:
        r = reference.least_squares_cone(read_points(out / f"{doc['id']}.csv", dim=3))
        rows.append(",".join([doc["id"]] + [repr(x) for x in (
            *r.axis_point, *r.axis_direction, r.distance, r.apex_angle_degrees)]))
    (tmp_path / "cones.csv").write_text("\n".join(rows) + "\n")
    page = tmp_path / "cones.html"
    assert main(["conformance", "grade", str(out), "--results",
                 str(tmp_path / "cones.csv"), "--html", str(page)]) == 0
    assert "angle" in capsys.readouterr().out
    html = page.read_text()
    assert "<th>angle</th>" in html and "2 of 2 cases passed" in html
    with pytest.raises(InvalidInputError, match="cone cases are LS"):
        generate("cone", "MZ", "full", 1, seed=0)
    with pytest.raises(SystemExit):
        main(["conformance", "generate", "--element", "cone", "--criterion", "LS",
              "--family", "polygon", "--out", str(tmp_path / "x")])
    assert "--element cone is LS only" in capsys.readouterr().err
