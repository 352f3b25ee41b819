"""Cylinder brackets (cylinder.MZ, cylinder.MC): the bracket contains the truth, forged
certificates are never certified, bad input errors (docs/cylinders.md).

Oracles: for points constructed on two coaxial cylinders the width about the true axis is
an upper bound of the optimum, and every sampled direction's exact 2-D minimum zone
(``reference.minimum_zone_circle`` of the projected points, certified) is an upper bound
too; a proved lower bound above any of them is a bug.
"""

from __future__ import annotations

import numpy as np
import pytest

import reference
from reference import InvalidInputError, Verdict, verify
from reference.verifier.cylinder_cells import (covers_faces, stereo_direction, cell_angle,
                                               cell_corners)
from fractions import Fraction


def synthetic(seed: int, n: int = 160):
    """Points of a cylinder with lobing, taper and bend, randomly rotated and offset;
    returns the points, the true axis (point, direction) and the form amplitude."""
    rng = np.random.default_rng(seed)
    r = 10 ** rng.uniform(-1, 2)
    L = r * rng.uniform(0.8, 4)
    rel = 10 ** rng.uniform(-6, -3)
    th = rng.uniform(0, 2 * np.pi, n)
    h = rng.uniform(-L / 2, L / 2, n)
    kind = seed % 3
    if kind == 0:      # lobing
        dev = np.cos(rng.integers(2, 8) * th + rng.uniform(0, 6))
    elif kind == 1:    # taper
        dev = h / (L / 2)
    else:              # bend (a banana: deviation along one side grows with h^2)
        dev = np.cos(th) * (2 * (h / L) ** 2 * 4 - 1)
    dev = dev + 0.2 * rng.uniform(-1, 1, n)
    rr = r * (1 + rel * dev / 2)
    P = np.column_stack([rr * np.cos(th), rr * np.sin(th), h])
    Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    off = rng.normal(size=3) * r * 10
    return P @ Q.T + off, off, Q[:, 2]


def width_about(P, o, a):
    a = a / np.linalg.norm(a)
    c = P - o
    d = np.linalg.norm(c - np.outer(c @ a, a), axis=1)
    return float(d.max() - d.min())


def mzc_along(P, u):
    """The certified exact 2-D minimum zone of ``P`` projected along ``u`` plus the float
    projection's rounding (each point moves by at most ~4 u |p|): an upper bound on the
    minimum-zone cylindricity; ``inf`` when the 2-D MZC is not certified."""
    u = u / np.linalg.norm(u)
    t = np.zeros(3)
    t[int(np.argmin(np.abs(u)))] = 1
    e1 = np.cross(u, t)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(u, e1)
    res = reference.minimum_zone_circle(np.column_stack([P @ e1, P @ e2]))
    if not res.certified:
        return np.inf
    return res.verification.upper_bound + 16 * 2.0 ** -53 * float(np.abs(P).max())


def brute_upper(P, a, samples=6, spread=1e-7):
    """The least exact 2-D minimum zone over directions sampled around ``a``."""
    rng = np.random.default_rng(0)
    return min(mzc_along(P, a + (0 if k == 0 else spread) * rng.normal(size=3))
               for k in range(samples))


@pytest.mark.parametrize("seed", range(6))
def test_mz_bracket_contains_the_truth(seed):
    P, o, a = synthetic(seed)
    res = reference.minimum_zone_cylinder(P, max_cells=150)
    lo, hi = res.bounds
    assert res.verdict in (Verdict.CERTIFIED, Verdict.UNDECIDED)
    truth_upper = width_about(P, o, a) * (1 + 1e-9)
    assert lo <= truth_upper
    assert lo <= hi
    assert hi <= truth_upper * 1.05   # the zone found is near the true axis's width
    if res.certified:
        assert hi - lo <= res.verification.slack


@pytest.mark.parametrize("seed", range(3))
def test_mc_bracket_contains_the_truth(seed):
    P, o, a = synthetic(seed)
    res = reference.minimum_circumscribed_cylinder(P, max_cells=150)
    lo, hi = res.bounds
    c = P - o
    d = np.linalg.norm(c - np.outer(c @ a, a), axis=1)
    assert lo <= float(d.max()) * (1 + 1e-12)
    assert lo <= hi


def test_mz_lower_bound_below_exact_2d_oracle():
    P, o, a = synthetic(4, n=60)
    res = reference.minimum_zone_cylinder(P, max_cells=150)
    assert res.bounds[0] <= brute_upper(P, np.asarray(res.axis_direction))


@pytest.fixture(scope="module")
def mz_case():
    P, o, a = synthetic(0, n=80)
    return P, reference.minimum_zone_cylinder(P, max_cells=100)


def _forge(cert, claim=None, witness=None):
    d = cert.to_dict()
    d["claim"].update(claim or {})
    d["witness"].update(witness or {})
    return d


def test_forged_zone_narrowed_is_refuted(mz_case):
    P, res = mz_case
    c = res.certificate
    r_in = c.claim["r_inner"]
    r_out = c.claim["r_outer"]
    narrowed = _forge(c, {"r_outer": r_out - (r_out - r_in) / 4})
    assert verify(narrowed, P).verdict is Verdict.REFUTED
    thick_in = _forge(c, {"r_inner": r_in + (r_out - r_in) / 4})
    assert verify(thick_in, P).verdict is Verdict.REFUTED


def test_forged_axis_moved_is_refuted(mz_case):
    P, res = mz_case
    c = res.certificate
    g = list(c.claim["point"])
    g[0] += 10 * (c.claim["r_outer"] - c.claim["r_inner"])
    g[1] += 10 * (c.claim["r_outer"] - c.claim["r_inner"])
    assert verify(_forge(c, {"point": g}), P).verdict is Verdict.REFUTED


def test_forged_contact_dropped_is_refuted(mz_case):
    P, res = mz_case
    c = res.certificate
    outer = list(c.witness["contacts_outer"])
    assert verify(_forge(c, witness={"contacts_outer": outer[1:]}), P).verdict is Verdict.REFUTED


def test_forged_cells_removed_do_not_cover(mz_case):
    P, res = mz_case
    c = res.certificate
    cells = [list(x) for x in c.witness["cells"]]
    v = verify(_forge(c, witness={"cells": cells[1:]}), P)
    assert v.verdict is Verdict.UNDECIDED and "cover" in v.reason


def test_forged_cell_direction_far_away_is_not_certified(mz_case):
    # a cell's stated direction far from the cell: the verifier computes the angle itself
    # (nothing of the Lipschitz radius is read from the certificate)
    P, res = mz_case
    c = res.certificate
    cells = [list(x) for x in c.witness["cells"]]
    deepest = max(range(len(cells)), key=lambda k: cells[k][1])
    cells[deepest][4], cells[deepest][5] = 0.9, -0.4
    v = verify(_forge(c, witness={"cells": cells}), P)
    assert v.verdict is not Verdict.CERTIFIED


def test_forged_full_subsets_emptied_give_zero_lower(mz_case):
    P, res = mz_case
    c = res.certificate
    cells = [list(x[:6]) + [[0, 1, 2]] for x in c.witness["cells"]]
    v = verify(_forge(c, witness={"cells": cells}), P)
    assert v.verdict is Verdict.UNDECIDED and v.lower_bound == 0.0


def test_coverage_check_is_exact():
    leaves = [(f, 1, i, j) for f in range(3) for i in (0, 1) for j in (0, 1)]
    assert covers_faces(leaves) is None
    assert covers_faces(leaves[:-1]) is not None
    deeper = leaves[:-1] + [(2, 2, 2 + a, 2 + b) for a in (0, 1) for b in (0, 1)]
    assert covers_faces(deeper) is None
    assert covers_faces(leaves[:-1] + [(2, 2, 2, 2)]) is not None


def test_cell_angle_bounds_the_true_angle():
    # independent check: sample directions of the cell, compare their angle to u0 in floats
    rng = np.random.default_rng(3)
    for _ in range(20):
        f, k = int(rng.integers(3)), int(rng.integers(1, 6))
        i, j = (int(x) for x in rng.integers(0, 1 << k, 2))
        side = 2.0 / (1 << k)
        s0, t0 = -1 + (i + 0.5) * side, -1 + (j + 0.5) * side
        v = [s0, t0]
        v.insert(f, 1.0)
        v = np.array(v) / np.linalg.norm(v)
        if v[2] < 0:
            v = -v
        X, Y = v[0] / (1 + v[2]), v[1] / (1 + v[2])
        u = stereo_direction(Fraction(X), Fraction(Y))
        ang = cell_angle(u, cell_corners(f, k, i, j))
        assert ang is not None
        uf = np.array([float(x) for x in u])
        for s, t in rng.uniform(0, 1, (50, 2)):
            w = [-1 + (i + s) * side, -1 + (j + t) * side]
            w.insert(f, 1.0)
            w = np.array(w) / np.linalg.norm(w)
            assert np.sqrt(max(0.0, 1 - (uf @ w) ** 2)) <= float(ang[0]) * (1 + 1e-9) + 1e-12


@pytest.mark.parametrize("pts, what", [
    ([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], "at least 5"),
    ([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0], [2, 3, 0]], "coplanar"),
    ([[0, 0, 0], [1, 1, 1], [2, 2, 2], [3, 3, 3], [4, 4, 4]], "collinear"),
])
def test_bad_input_errors(pts, what):
    with pytest.raises(InvalidInputError, match=what):
        reference.minimum_zone_cylinder(pts)
    with pytest.raises(InvalidInputError, match=what):
        reference.minimum_circumscribed_cylinder(pts)


def test_a_wide_forged_claim_costs_a_bounded_amount_of_exact_work():
    # the outer radius forged 1.5x: no cell reaches the claim, so every candidate below it
    # used to be recomputed in rationals in every cell (0.17 s a cell); the exact work is
    # now bounded over the whole certificate and the answer is an honest open bracket
    from reference.verifier.cylinder import MAX_EXACT_CANDIDATES_TOTAL
    rng = np.random.default_rng(4)
    t, h = rng.uniform(0, 2 * np.pi, 40), rng.uniform(0, 5, 40)
    rr = 2 + 5e-4 * np.cos(3 * t)
    P = np.c_[rr * np.cos(t), rr * np.sin(t), h] + rng.uniform(-100, 100, 3)
    d = reference.minimum_zone_cylinder(P, max_cells=40).certificate.to_dict()
    d["claim"]["r_outer"] = float(d["claim"]["r_outer"]) * 1.5
    ver = verify(d, P)
    assert ver.verdict is Verdict.UNDECIDED
    assert ver.details["candidates_exact"] <= MAX_EXACT_CANDIDATES_TOTAL + 5000
    assert ver.lower_bound <= 1e-3 * (1 + 1e-9)  # still a valid bound on the true minimum
