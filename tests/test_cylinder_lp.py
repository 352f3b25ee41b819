"""LP cells of the cylinder brackets (reference.verifier.cylinder_lp, docs/cylinders.md):
the second-order bound is below the width about every sampled axis of its cell (offsets
from 0 to far beyond the box), the far-offset exclusion holds on sampled far axes, the
bracket closes on the issue's synthetic set and never contradicts a brute force (a dense
direction grid with the exact 2-D minimum zone circle), forged LP parts are not certified.

Oracles: widths about explicit axes computed directly in floats (an upper bound of the
minimum over the cell, up to a rounding tolerance stated with each test), the exact 2-D
MZC of ``reference.minimum_zone_circle`` (certified) at sampled directions.
"""

from __future__ import annotations

from fractions import Fraction
import math

import numpy as np
import pytest

import reference
from reference import Verdict, verify
from reference.exact.points import PointSet
from reference.verifier import cylinder as cy, cylinder_cells as cc
from reference.verifier.cylinder_lp import _far_offset, lp_cell_lower, read_lp
from test_cylinder_zone import mzc_along, synthetic, width_about


def _frame(cell):
    u = cc.stereo_direction(cell[4], cell[5])
    e1, e2 = cc.householder_frame(u)
    return [np.array([float(t) for t in e]) for e in (e1, e2, u)]


def sampled_widths(P, sub, C, cell, rng, scales, per=12):
    """Widths of ``P[sub]`` about random axes whose direction lies in ``cell`` and whose
    offset from the LP part's centre has ``|delta|_inf`` in ``scales``; also the offsets."""
    f, k, i, j = cell[:4]
    e1, e2, u0 = _frame(cell)
    cbar = [float(t) for t in cell[7][0]]
    Cf = np.array([float(t) for t in C])
    Q = np.asarray(P, float)[sub] - Cf
    side = 2.0 / (1 << k)
    out = []
    for sc in scales:
        for _ in range(per):
            s, t = rng.uniform(0, 1, 2)
            v = [-1 + (i + s) * side, -1 + (j + t) * side]
            v.insert(f, 1.0)
            v = np.array(v)
            v = v / (v @ u0)                       # u0 + tau_1 e1 + tau_2 e2
            dlt = rng.uniform(-1, 1, 2)
            dlt = dlt / np.abs(dlt).max() * sc
            pnt = (cbar[0] + dlt[0]) * e1 + (cbar[1] + dlt[1]) * e2
            c = Q - pnt
            d = np.linalg.norm(np.cross(c, v), axis=1) / np.linalg.norm(v)
            out.append((float(d.max() - d.min()), float(d.max()), float(np.abs(dlt).max())))
    return out


@pytest.fixture(scope="module")
def lp_case():
    P, o, a = synthetic(0, n=60)
    res = reference.minimum_zone_cylinder(P, max_cells=400)
    ps = PointSet(np.asarray(P, float))
    C, _ = cy._read_axis(res.certificate.claim, ps)
    cells = [cy.read_cell(c, ps.n) for c in res.certificate.witness["cells"]]
    return P, ps, res, C, [c for c in cells if c[7] is not None]


def test_lp_cells_are_used_and_close(lp_case):
    P, ps, res, C, lps = lp_case
    assert lps, "the branch and bound made no LP cell"
    assert res.verdict is Verdict.CERTIFIED, res.verification.reason


@pytest.mark.parametrize("V_factor", [1.0, 3.0])
def test_lp_bound_below_every_sampled_axis(lp_case, V_factor):
    # the bound of a cell (with the verifier's target, or a larger one so that the cap V
    # does not bind) is at most the subset's width about any axis of the cell; rounding of
    # the float widths: 1e-12 of the coordinates' size
    P, ps, res, C, lps = lp_case
    rng = np.random.default_rng(1)
    V = res.verification.upper_bound * V_factor
    tol = 1e-12 * float(np.abs(P).max())
    for cell in lps[:12]:
        lb = cy.lp_lower(ps, cell, C, V, False)
        h = float(cell[7][1])
        for w, _, _ in sampled_widths(P, cell[6], C, cell, rng,
                                      [0, h / 3, h, 3 * h, 100 * h, 1e4 * h, 1e8 * h, 1e3]):
            assert lb <= w + tol


def test_far_offset_exclusion_holds_on_sampled_axes(lp_case):
    # beyond H no axis of the cell has a width <= V (here V = 3x the optimum)
    P, ps, res, C, lps = lp_case
    rng = np.random.default_rng(2)
    V = 3 * res.verification.upper_bound
    for cell in lps[:6]:
        pts, sin_hi, omc_hi = cc.cell_coordinates(ps, cell, C)
        cx, cy_ = cell[7][0]
        T = Fraction(math.nextafter(float(sin_hi / (1 - omc_hi)), math.inf))
        H = _far_offset([(x - cx, y - cy_, w) for x, y, w in pts], Fraction(V), T)
        assert H is not None
        for w, _, off in sampled_widths(P, cell[6], C, cell, rng,
                                        [float(H) * 1.001, float(H) * 3, float(H) * 1e3]):
            assert w > V


def test_mc_lp_bound_below_every_sampled_axis():
    P, o, a = synthetic(1, n=50)
    res = reference.minimum_circumscribed_cylinder(P, max_cells=400)
    ps = PointSet(np.asarray(P, float))
    C, _ = cy._read_axis(res.certificate.claim, ps)
    lps = [c for c in (cy.read_cell(x, ps.n, True) for x in res.certificate.witness["cells"])
           if c[7] is not None]
    assert lps
    rng = np.random.default_rng(3)
    tol = 1e-12 * float(np.abs(P).max())
    for cell in lps[:8]:
        lb = cy.lp_lower(ps, cell, C, 0.0, True)
        h = float(cell[7][1])
        for _, r, _ in sampled_widths(P, cell[6], C, cell, rng, [0, h, 10 * h, 1e6 * h]):
            assert lb <= r + tol
    c = P - o
    d = np.linalg.norm(c - np.outer(c @ a, a), axis=1)
    assert res.bounds[0] <= float(d.max()) * (1 + 1e-12)
    assert res.verdict is Verdict.CERTIFIED, res.verification.reason  # MC closes too


def test_random_weights_give_valid_weaker_bounds(lp_case):
    # any nonnegative weights are dual feasible: the bound may only weaken
    P, ps, res, C, lps = lp_case
    rng = np.random.default_rng(4)
    cell = lps[0]
    cbar, h, duals, tilt = cell[7][:4]
    s = len(cell[6])
    forged = tuple((tuple(Fraction(x) for x in rng.uniform(0, 1, s)),
                    tuple(Fraction(x) for x in rng.uniform(0, 1, s))) for _ in range(5))
    c2 = cell[:7] + ((cbar, h, forged, tilt),)
    V = res.verification.upper_bound
    lb = cy.lp_lower(ps, c2, C, V, False)
    assert lb < cy.lp_lower(ps, cell, C, V, False)
    tol = 1e-12 * float(np.abs(P).max())
    for w, _, _ in sampled_widths(P, cell[6], C, c2, rng, [0, h, 1e3 * float(h)]):
        assert lb <= w + tol


def _forge_cells(res, edit):
    d = res.certificate.to_dict()
    cells = d["witness"]["cells"]
    for c in cells:
        if len(c) == 8:
            edit(c[7])
    return d


@pytest.mark.parametrize("edit", [
    lambda lp: lp["duals"][0][0].__setitem__(0, lp["duals"][0][0][0] + 0.5),
    lambda lp: lp.__setitem__("h", lp["h"] * 1e6),
    lambda lp: lp.__setitem__("center", [lp["center"][0] + 1e-3, lp["center"][1]]),
    lambda lp: lp.__setitem__("tilt", [1.0, 1.0]),
    lambda lp: [z.reverse() for y, z in lp["duals"]],
])
def test_tampered_lp_parts_are_not_certified(lp_case, edit):
    P, ps, res, C, lps = lp_case
    ver = verify(_forge_cells(res, edit), P)
    assert ver.verdict is not Verdict.CERTIFIED or ver.lower_bound <= res.bounds[0]
    assert ver.lower_bound is None or ver.lower_bound <= res.bounds[1]


def test_tampered_dual_that_breaks_closure_is_undecided(lp_case):
    P, ps, res, C, lps = lp_case
    ver = verify(_forge_cells(res, lambda lp: [z.reverse() for y, z in lp["duals"]]), P)
    assert ver.verdict is Verdict.UNDECIDED


def test_claimed_width_too_small_is_refuted(lp_case):
    P, ps, res, C, lps = lp_case
    d = res.certificate.to_dict()
    gap = float(d["claim"]["r_outer"]) - float(d["claim"]["r_inner"])
    d["claim"]["r_outer"] = float(d["claim"]["r_outer"]) - gap * 1e-9
    assert verify(d, P).verdict is Verdict.REFUTED


@pytest.mark.parametrize("bad, what", [
    ({"h": 1e-9, "duals": []}, "center"),
    ({"center": [0, 0], "h": 0, "duals": []}, "h must be > 0"),
    ({"center": [0, 0], "h": 1, "duals": [[[1], [1]]] * 4}, "five"),
    ({"center": [0, 0], "h": 1, "duals": [[[-1], [1]]] * 5}, ">= 0"),
    ({"center": [0, 0], "h": 1, "duals": [[[1, 2], [1]]] * 5}, "1 numbers"),
    ([1, 2], "mapping"),
])
def test_malformed_lp_parts_are_clear_errors(bad, what):
    with pytest.raises(reference.CertificateFormatError, match=what):
        read_lp(bad, 1, False)


def test_too_wide_or_degenerate_cells_give_no_bound():
    pts = [(Fraction(1), Fraction(0), Fraction(0)), (Fraction(-1), Fraction(0), Fraction(1))]
    lp = ((Fraction(0), Fraction(0)), Fraction(1), ((((1, 1), (1, 1)),) * 5), None)
    assert lp_cell_lower(pts, lp, Fraction(1, 2), Fraction(1, 10), 1.0, False) == -math.inf
    # every point on the reference axis: no m > 0, no bound
    zero = [(Fraction(0), Fraction(0), Fraction(t)) for t in (0, 1)]
    assert lp_cell_lower(zero, lp, Fraction(0), Fraction(0), 1.0, False) == -math.inf
    # points beyond the float range: no bound, no exception
    huge = [(Fraction(10) ** 400, Fraction(0), Fraction(0))] * 2
    assert lp_cell_lower(huge, lp, Fraction(0), Fraction(0), 1.0, False) == -math.inf


def brute_min(P, a, n_grid=5, spans=(1e-3, 1e-5, 1e-7, 1e-9)):
    """Least certified 2-D MZC width over a nested grid of directions about ``a``, each an
    upper bound of the minimum-zone cylindricity (plus the projection's rounding)."""
    a = np.asarray(a, float) / np.linalg.norm(a)
    t = np.zeros(3)
    t[int(np.argmin(np.abs(a)))] = 1
    b1 = np.cross(a, t)
    b1 /= np.linalg.norm(b1)
    b2 = np.cross(a, b1)
    best, centre = math.inf, a
    for span in spans:
        grid = np.linspace(-span, span, n_grid)
        cand = centre
        for s in grid:
            for q in grid:
                u = centre + s * b1 + q * b2
                w = mzc_along(P, u)
                if w < best:
                    best, cand = w, u / np.linalg.norm(u)
        centre = cand
    return best


@pytest.mark.parametrize("seed", [0, 2])
def test_bracket_never_contradicts_the_brute_force(seed):
    P, o, a = synthetic(seed, n=14)
    res = reference.minimum_zone_cylinder(P, max_cells=300)
    bf = brute_min(P, np.asarray(res.axis_direction))
    lo, hi = res.bounds
    assert lo <= bf
    if res.certified:
        assert hi <= bf + res.verification.slack


@pytest.mark.slow
def test_issue_acceptance_closes_on_18_of_20():
    # issue 10: 20 synthetic cylinders (lobing, taper, bend; form 1e-6 .. 1e-3 of the
    # radius): the bracket contains the true value (below the width about the true axis)
    # and closes to the slack on at least 18
    closed = 0
    for seed in range(20):
        P, o, a = synthetic(seed, n=80)
        res = reference.minimum_zone_cylinder(P, max_cells=400)
        lo, hi = res.bounds
        assert lo <= width_about(P, o, a) * (1 + 1e-9) and lo <= hi
        closed += res.certified
    assert closed >= 18
