"""Decimal input through the float filters of the circle verifiers and the MIC hull.

A decimal coordinate is not a float: the filters take its nearest float and add the
distance between the two to their error bound.  The oracles are exact rationals
(``fractions.Fraction`` on the decimal text, ``tests/oracles.py`` for the MIC), and the
data are built so that points lie exactly on a circle, or a few units of the 20th digit
off it, where float64 cannot tell the sides apart.
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest

import reference
from reference import Certificate, Verdict
from reference.solvers.circle import mic
from reference.verifier.circle_radial import radial_classify
from tests import oracles as O


def _signs_exact(rows, centre, rho):
    c = [Fraction(t) for t in centre]
    r2 = Fraction(rho) ** 2
    out = []
    for x, y in rows:
        q = (Fraction(x) - c[0]) ** 2 + (Fraction(y) - c[1]) ** 2 - r2
        out.append((q > 0) - (q < 0))
    return out


def test_radial_classify_about_a_decimal_centre_is_exact():
    # centre (0.1, 0.3) is no float; rho = 0.5 is; (0.4, 0.7) is exactly on the circle
    # (0.3^2 + 0.4^2 = 0.25), the others 1e-20 inside or outside it, and far ones
    rows = [("0.4", "0.7"), ("0.40000000000000000001", "0.7"), ("0.39999999999999999999", "0.7"),
            ("-0.2", "-0.1"), ("-0.20000000000000000001", "-0.1"), ("0.6", "0.3"),
            ("0.59999999999999999999", "0.3"), ("0.1", "0.3"), ("3", "4"), ("0.1", "-0.2")]
    ps = reference.validate_points(rows)
    centre = (Fraction("0.1"), Fraction("0.3"))
    sg = radial_classify(ps, centre, [0.5])
    got = np.zeros(len(rows), dtype=int)
    got[sg.where(0, lambda t: t > 0)] = 1
    got[sg.where(0, lambda t: t < 0)] = -1
    assert got.tolist() == _signs_exact(rows, centre, 0.5)
    assert got.tolist() == [0, 1, -1, 0, 1, 0, -1, -1, 1, 0]
    assert sg.n_exact >= 7  # the float filter decided none of the near ones


def _decimal_ring(n, seed, digits=15):
    rng = np.random.default_rng(seed)
    t = np.sort(rng.uniform(0, 2 * np.pi, n))
    r = 7 + 1e-3 * rng.standard_normal(n)
    return [(f"{123.25 + a:.{digits}f}", f"{-45.5 + b:.{digits}f}")
            for a, b in zip(r * np.cos(t), r * np.sin(t))]


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_decimal_mic_agrees_with_brute_force(seed):
    rows = _decimal_ring(24, seed)
    ps = reference.validate_points(rows)
    res = reference.maximum_inscribed_circle(ps)
    assert res.verdict is Verdict.CERTIFIED, res.verification.reason
    opt = O.mic(rows)
    assert abs(res.radius - float(opt.value)) <= O.fuzz_tol(rows, opt.value)


def test_decimal_mic_forged_larger_radius_is_not_certified():
    rows = _decimal_ring(24, 3)
    ps = reference.validate_points(rows)
    cert = reference.maximum_inscribed_circle(ps).certificate.to_dict()
    for factor in (1 + 1e-6, 1 + 1e-9):
        forged = {**cert, "claim": {**cert["claim"], "radius": cert["claim"]["radius"] * factor}}
        v = reference.verify(Certificate.from_dict(forged), ps)
        assert v.verdict is not Verdict.CERTIFIED, factor
    # a smaller radius with the same centre: a point is then not a contact, or the
    # subset's discs no longer cover the hull; never certified as the maximum
    small = {**cert, "claim": {**cert["claim"], "radius": cert["claim"]["radius"] * (1 - 1e-6)}}
    assert reference.verify(Certificate.from_dict(small), ps).verdict is not Verdict.CERTIFIED


def test_qhull_order_is_the_exact_hull_or_refused():
    # corners of a square, points on its edges, and one point 1e-20 above the top edge,
    # which rounds onto it in floats: qhull drops it, the exact test refuses its polygon,
    # and the exact chain keeps it as a vertex
    rows = [("0", "0"), ("1", "0"), ("1", "1"), ("0", "1"), ("0.5", "0"), ("1", "0.25"),
            ("0.5", "1.00000000000000000001"), ("0.25", "0.5")]
    ps = reference.validate_points(rows)
    from scipy.spatial import ConvexHull
    assert mic._proved_polygon(ps, ConvexHull(ps.values).vertices) is None
    hull = mic._convex_hull_exact(ps)
    assert hull == mic._monotone_chain(ps, range(len(rows)))
    assert 6 in hull and 4 not in hull and 5 not in hull
    # as floats the same point is on the edge: qhull's square is proved and is the chain's
    pf = reference.validate_points(np.array(rows, dtype=float))
    got = mic._proved_polygon(pf, ConvexHull(pf.values).vertices)
    assert got == mic._monotone_chain(pf, range(len(rows))) == [0, 1, 2, 3]
