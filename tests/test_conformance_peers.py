"""Peers graded on the circle cases (conformance._peers): verdicts that follow the grading
rule computed here independently, facts that hold for any version of a peer, our own
references as the baseline that must pass."""

import math
from fractions import Fraction

import numpy as np
import pytest

from conformance._peers import PEERS, Peer, available_peers, circle_cases, grade_peer


@pytest.fixture(scope="module")
def ls_cases():
    cs = circle_cases("LS", seed=11, count=1)
    return [c for c in cs if not c.id.startswith("nist")] + \
        [c for c in cs if c.id.startswith("nist")][:6]


@pytest.fixture(scope="module")
def mc_cases():
    return circle_cases("MC", seed=11, count=2)


def _peer(name):
    p = next(p for p in PEERS if p.name == name)
    if p not in available_peers():
        pytest.skip(f"{p.module} is not installed (optional peer {name})")
    return p


@pytest.mark.parametrize("name", [p.name for p in PEERS])
def test_every_verdict_follows_the_grading_rule(name, ls_cases, mc_cases):
    """Position and size recomputed here (exact rationals from the peer's floats and the
    printed reference), each charged max(0, value - allowance) against MPE 1e-6 x size."""
    peer = _peer(name)
    cases = ls_cases if peer.criterion == "LS" else mc_cases
    g = grade_peer(peer, cases, mpe_relative=1e-6)
    assert g.graded == len(cases)
    for c in cases:
        cg = g.grades[c.id]
        if not cg.parameters:
            assert cg.message.startswith("raised") and not cg.passed
            continue
        res = peer.fit(c.xy)
        cref = [Fraction(v) for v in c.reference["center"]]
        pos = math.sqrt(sum((Fraction(a) - b) ** 2 for a, b in zip(res["center"], cref)))
        size = abs(Fraction(res["radius"]) - Fraction(c.reference["radius"]))
        pa = math.hypot(*c.uncertainty["center"])
        sa = c.uncertainty["radius"]
        mpe = 1e-6 * c.size
        # the grading works in float64 with the reference rounded to it: a few ulps
        ulps = 8e-16 * (max(abs(float(v)) for v in cref) + c.size)
        assert cg.parameters["position"].value == pytest.approx(pos, rel=1e-12, abs=ulps)
        assert cg.parameters["size"].value == pytest.approx(float(size), rel=1e-12, abs=ulps)
        if min(abs(pos - pa - mpe), abs(float(size) - sa - mpe)) <= ulps:
            continue  # at the edge within the float64 grading's rounding: no verdict to check
        want = max(0.0, pos - pa) <= mpe and max(0.0, float(size) - sa) <= mpe
        assert cg.passed == want, (c.id, cg.message)


def test_our_references_pass_every_case(ls_cases, mc_cases):
    """The constructed truth (generated) and the published fits (NIST) at 1e-9 of the size."""
    for name, cases in (("reference.least_squares_circle", ls_cases),
                        ("reference.minimum_circumscribed_circle", mc_cases)):
        g = grade_peer(_peer(name), cases, mpe_relative=1e-9)
        assert g.passed == g.graded == len(cases), name


def _nearest_float32_gap(x):
    f = np.float32(x)
    grid = (f, np.nextafter(f, np.float32(np.inf)), np.nextafter(f, np.float32(-np.inf)))
    return min(abs(float(g) - x) for g in grid)


def test_min_enclosing_circle_float32_cannot_pass_far_offsets():
    """cv2.minEnclosingCircle takes and returns float32: at 1e5 to 1e6 sizes from the
    origin the float32 numbers nearest the reference centre are farther from it than 1e-9
    of the size, so whatever the algorithm, the verdict is a failure of position."""
    peer = _peer("cv2.minEnclosingCircle")
    far = [c for c in circle_cases("MC", seed=11, count=7)
           if "offset" in c.id and np.max(np.abs(c.xy)) > 1e5 * c.size]
    assert far
    g = grade_peer(peer, far, mpe_relative=1e-9)
    for c in far:
        cref = [float(v) for v in c.reference["center"]]
        # the float32 grid around each coordinate: the best a float32 answer can do
        best = math.hypot(*(_nearest_float32_gap(x) for x in cref))
        if best <= 1e-9 * c.size:
            continue  # a lucky grid point: no fact to check here
        assert not g.grades[c.id].passed and "position" in g.grades[c.id].message, c.id


def test_a_peer_that_raises_fails_that_case(ls_cases):
    def broken(xy):
        raise ValueError("singular matrix")
    g = grade_peer(Peer("broken", "LS", "math", broken), ls_cases[:2])
    assert g.passed == 0 and g.errors == 2
    assert all(x.message == "raised ValueError: singular matrix" for x in g.grades.values())


def test_circle_fit_is_graded():
    pytest.importorskip("circle_fit", reason="circle-fit (PyPI) is not installed; it is in "
                        "the test extra")
    assert {"circle_fit.least_squares_circle", "circle_fit.hyperLSQ"} <= \
        {p.name for p in available_peers()}
