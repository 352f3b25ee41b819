"""Sharp sub-boxes of the cylinder LP cells (reference.verifier.cylinder_lp.sharp_lower,
docs/cylinders.md "LP cells"): the bound is never above the subset's width (MZ) or largest
distance (MC) about any axis of its box, for honest and adversarial weights, cells near and
far from the optimum, expansion points off the cell's centre, tiny and huge boxes and
coordinates near the float range's edge; malformed parts are format errors; a certificate
built with sharp cells verifies after a JSON round trip, also through ``tolerance verify``,
and tampered sharp weights never certify a bracket the brute force contradicts.

Oracles: the subset's width about explicit axes of the box computed directly in 3-D floats
(distances ``|(p - q) x d| / |d|``), sampled densely and minimised by Nelder-Mead from the
best samples: each is an upper bound of the true minimum over the box, up to the float
rounding stated with each test; the nested-grid brute force of exact 2-D minimum zones of
tests/test_cylinder_lp.py.
"""

from __future__ import annotations

from fractions import Fraction
from itertools import product
import json
import math

import numpy as np
import pytest
from scipy.optimize import minimize

import reference
from reference import Verdict, verify
from reference.exact.numbers import float_up
from reference.exact.points import PointSet
from reference.solvers.cylinder._common import _stereo, exact_axis, fit_axis
from reference.solvers.cylinder.lp_cells import _sharp_weights
from reference.verifier import cylinder_cells as cc
from reference.verifier.cylinder_lp import read_lp, sharp_cell_lower, SUBBOXES
from test_cylinder_lp import brute_min
from test_cylinder_zone import synthetic
from tests.cli_helpers import run
from tolerance.io import read_points


def small_cylinder(seed, n=10, scale=1.0):
    rng = np.random.default_rng(seed)
    r = 10 ** rng.uniform(-0.5, 1)
    L = r * rng.uniform(0.8, 3)
    th, h = rng.uniform(0, 2 * np.pi, n), rng.uniform(-L / 2, L / 2, n)
    rr = r * (1 + 10 ** rng.uniform(-4, -2) * rng.uniform(-1, 1, n))
    P = np.column_stack([rr * np.cos(th), rr * np.sin(th), h])
    Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    return (P @ Q.T + rng.normal(size=3) * r) * scale


def cell_about(ps, u_star, X, Y, level, offset):
    """The cell of ``level`` holding the direction ``u_star`` turned by ``offset`` (chart
    units), expanded at ``(X, Y)``, with every point in its subset."""
    f = int(np.argmax(np.abs(u_star)))
    w = u_star / u_star[f]
    s, t = [float(w[k]) for k in range(3) if k != f]
    side = 2.0 / (1 << level)
    s, t = min(max(s + offset[0], -1), 1 - 1e-12), min(max(t + offset[1], -1), 1 - 1e-12)
    return [f, level, int((s + 1) / side), int((t + 1) / side), X, Y, list(range(ps.n))]


def geometry(ps, cell, C):
    got = cc.cell_coordinates(ps, (*cell[:4], Fraction(cell[4]), Fraction(cell[5]), cell[6]),
                              C)
    if got is None:
        return None
    pts, sin_hi, omc_hi = got
    T = float_up(sin_hi / (1 - omc_hi))
    return pts, sin_hi, omc_hi, T


def box_widths(P, C, cell, h, T, mc, rng, samples=300):
    """The subset's width (MZ) or largest distance (MC) about axes of the box ``|delta|_inf
    <= h``, ``|tau|_inf <= T`` about the cell's direction and ``C``: the least of dense
    samples (vertices included) and of Nelder-Mead runs from the best three."""
    e1, e2, u0 = [np.array([float(t) for t in e]) for e in
                  (*cc.householder_frame(cc.stereo_direction(Fraction(cell[4]),
                                                             Fraction(cell[5]))),
                   cc.stereo_direction(Fraction(cell[4]), Fraction(cell[5])))]
    Q = np.asarray(P, float) - np.array([float(t) for t in C])
    hw = np.array([h, h, T, T])

    def value(x):
        th = np.clip(x, -1, 1) * hw
        d = u0 + th[2] * e1 + th[3] * e2
        r = np.linalg.norm(np.cross(Q - th[0] * e1 - th[1] * e2, d), axis=1) / np.linalg.norm(d)
        return float(r.max() - (0.0 if mc else r.min()))

    xs = list(rng.uniform(-1, 1, (samples, 4))) + [np.array(v, float) for v in
                                                   product((-1, 0, 1), repeat=4)]
    vals = sorted((value(x), i) for i, x in enumerate(xs))
    best = vals[0][0]
    for _, i in vals[:3]:
        res = minimize(value, xs[i], method="Nelder-Mead",
                       options={"xatol": 1e-12, "fatol": 1e-16, "maxfev": 400})
        best = min(best, float(res.fun), value(res.x))
    return best


def near_optimum(P, method, level):
    """The points, the fitted axis' exact point ``C``, a cell of ``level`` holding the
    fitted direction and expanded at it, its geometry, and the largest distance."""
    ps = PointSet(P)
    o, a, d, _ = fit_axis(P, method)
    _, _, C, _ = exact_axis(ps, o, a)
    cell = cell_about(ps, np.asarray(a), *_stereo(a), level, (0, 0))
    return ps, C, cell, geometry(ps, cell, C), float(d.max())


def honest_sharp(pts, h, T, mc):
    A3 = np.array([[float(t) for t in p] for p in pts])
    # the solver's weights on the points within 1e-9 of the extremes about the fitted axis
    got = _sharp_weights(A3, h, T, mc, 1e-9 * float(np.abs(A3[:, :2]).max()))
    assert got is not None
    return {"split": [0.0] * 4, "duals": got[1]}


def lp_with(sharp, h, s, mc):
    part = {"center": [0.0, 0.0], "h": h, "duals": [[[1.0] * s, [] if mc else [1.0] * s]] * 5,
            "sharp": sharp}
    return read_lp(part, s, mc)


CASES = [  # seed, method, level, offset from the optimum (chart units), expansion, h / R
    (0, "MZ", 12, (0, 0), "star", 1e-3),
    (1, "MZ", 9, (0, 0), "star", 1e-2),
    (2, "MZ", 14, (3e-4, -2e-4), "centre", 1e-6),
    (3, "MC", 11, (0, 0), "star", 1e-3),
    (4, "MC", 8, (5e-3, 5e-3), "random", 1e-1),
    (5, "MZ", 7, (2e-2, 0), "random", 1e-4),
    (6, "MZ", 30, (0, 0), "star", 1e-12),   # a tiny box
    (7, "MZ", 5, (0, 0), "star", 1e3),      # a huge one
]


@pytest.mark.parametrize("seed, method, level, offset, at, rel", CASES)
def test_sharp_bound_is_below_the_sampled_truth(seed, method, level, offset, at, rel):
    mc = method == "MC"
    rng = np.random.default_rng(100 + seed)
    P = small_cylinder(seed)
    ps = PointSet(P)
    o, a, d, _ = fit_axis(P, method)
    _, _, C, _ = exact_axis(ps, o, a)
    cell = cell_about(ps, np.asarray(a), *_stereo(a), level, offset)
    if at != "star":
        side = 2.0 / (1 << level)
        frac = (0.5, 0.5) if at == "centre" else rng.uniform(0, 1, 2)
        v = [-1 + (cell[2] + frac[0]) * side, -1 + (cell[3] + frac[1]) * side]
        v.insert(cell[0], 1.0)
        cell[4], cell[5] = _stereo(v)
    pts, sin_hi, omc_hi, T = geometry(ps, cell, C)
    h = rel * float(d.max())
    lp = lp_with(honest_sharp(pts, h, T, mc), h, ps.n, mc)
    lb = sharp_cell_lower(pts, lp, sin_hi, omc_hi, mc)
    truth = box_widths(P, C, cell, h, T, mc, rng)
    tol = 1e-12 * float(np.abs(P).max())
    assert lb <= truth + tol
    if rel <= 1e-3 and level >= 11 and offset == (0, 0):
        # near the optimum with a small box the bound is sharp: within 1e-6 of the truth
        assert lb >= truth - 1e-6 * float(d.max())


def test_greedy_adversary_never_lifts_the_bound_above_the_truth():
    # weights and split chosen to raise the bound (hill climbing on the verifier's own
    # value) stay below every sampled width of the box
    rng = np.random.default_rng(7)
    P = small_cylinder(11, n=8)
    ps, C, cell, (pts, sin_hi, omc_hi, T), R = near_optimum(P, "MZ", 9)
    h = 1e-2 * R
    sharp = honest_sharp(pts, h, T, False)

    def bound(sh):
        return sharp_cell_lower(pts, lp_with(sh, h, ps.n, False), sin_hi, omc_hi, False)

    best = bound(sharp)
    for _ in range(60):
        cand = json.loads(json.dumps(sharp))
        k, side, i = rng.integers(16), rng.integers(2), rng.integers(ps.n)
        cand["duals"][k][side][i] = float(rng.choice([0.0, rng.uniform(0, 2), 10.0]))
        if rng.uniform() < 0.3:
            cand["split"] = list(rng.uniform(-1, 1, 4) * [h, h, T, T])
        v = bound(cand)
        if v > best:
            best, sharp = v, cand
    truth = box_widths(P, C, cell, h, T, False, rng)
    assert best <= truth + 1e-12 * float(np.abs(P).max())


@pytest.mark.parametrize("scale", [1e150, 1e-150])
def test_coordinates_near_the_float_range_edge(scale):
    P = small_cylinder(3, n=8, scale=scale)
    ps, C, cell, (pts, sin_hi, omc_hi, T), R = near_optimum(P, "MZ", 10)
    h = 1e-3 * R
    lb = sharp_cell_lower(pts, lp_with(honest_sharp(pts, h, T, False), h, ps.n, False),
                          sin_hi, omc_hi, False)
    truth = box_widths(P, C, cell, h, T, False, np.random.default_rng(0), samples=60)
    assert lb <= truth + 1e-12 * float(np.abs(P).max())
    huge = [(Fraction(10) ** 400, Fraction(0), Fraction(0))] * 2
    lp = lp_with({"split": [0] * 4, "duals": [[[1, 1], [1, 1]]] * 16}, 1.0, 2, False)
    assert sharp_cell_lower(huge, lp, Fraction(0), Fraction(0), False) == -math.inf


GOOD = {"split": [0, 0, 0, 0], "duals": [[[1.0, 0.0], [0.0, 1.0]]] * SUBBOXES}


@pytest.mark.parametrize("edit, what", [
    (lambda s: s.__setitem__("split", [0, 0, 0]), "four numbers"),
    (lambda s: s.__setitem__("split", [0, 0, 0, float("nan")]), "finite"),
    (lambda s: s.__setitem__("duals", s["duals"][:15]), "sixteen"),
    (lambda s: s.__setitem__("duals", s["duals"] + s["duals"][:1]), "sixteen"),
    (lambda s: s["duals"].__setitem__(3, [[-1.0, 1.0], [1.0, 1.0]]), ">= 0"),
    (lambda s: s["duals"].__setitem__(3, [[float("nan"), 1.0], [1.0, 1.0]]), "finite"),
    (lambda s: s["duals"].__setitem__(3, [[1.0], [1.0, 1.0]]), "2 numbers"),
    (lambda s: s.pop("split"), "four numbers"),
])
def test_malformed_sharp_parts_are_format_errors(edit, what):
    sharp = json.loads(json.dumps(GOOD))
    edit(sharp)
    part = {"center": [0, 0], "h": 1.0, "duals": [[[1, 1], [1, 1]]] * 5, "sharp": sharp}
    with pytest.raises(reference.CertificateFormatError, match=what):
        read_lp(part, 2, False)
    with pytest.raises(reference.CertificateFormatError, match="mapping"):
        read_lp({**part, "sharp": [1, 2]}, 2, False)


@pytest.fixture(scope="module")
def sharp_case(tmp_path_factory):
    # the points as the command line reads them (exact decimals), so that the CLI's
    # verify sees the same input
    P, o, a = synthetic(3, n=60)
    data = tmp_path_factory.mktemp("sharp") / "p.csv"
    data.write_text("".join(",".join(repr(float(c)) for c in p) + "\n" for p in P))
    ps = read_points(str(data), dim=3)
    return ps, reference.minimum_zone_cylinder(ps, max_cells=400), data


def test_a_certificate_with_sharp_cells_survives_json_and_the_cli(sharp_case, tmp_path,
                                                                  capsys):
    P, res, data = sharp_case
    cells = res.certificate.witness["cells"]
    assert any(len(c) == 8 and "sharp" in c[7] for c in cells)
    assert res.verdict is Verdict.CERTIFIED, res.verification.reason
    doc = json.loads(res.certificate.to_json())
    again = verify(doc, P)
    assert again.verdict is Verdict.CERTIFIED and again.lower_bound == res.bounds[0]
    cert = tmp_path / "c.json"
    cert.write_text(res.certificate.to_json())
    rc, out, err = run(capsys, "verify", str(cert), str(data))
    assert rc == 0 and "certified" in out, out + err


def test_tampered_sharp_weights_never_certify_against_the_brute_force(sharp_case):
    P, res, _ = sharp_case
    rng = np.random.default_rng(9)
    pv = np.asarray(P.values)
    bf = brute_min(pv, np.asarray(res.axis_direction), n_grid=3, spans=(1e-4, 1e-7, 1e-10))
    for trial in range(4):
        doc = json.loads(res.certificate.to_json())
        for c in doc["witness"]["cells"]:
            if len(c) == 8 and "sharp" in c[7]:
                for pair in c[7]["sharp"]["duals"]:
                    for part in pair:
                        for i in range(len(part)):
                            if rng.uniform() < 0.2:
                                part[i] = float(rng.choice([0.0, 1.0, 1e6]))
                if trial % 2:
                    c[7]["sharp"]["split"] = [float(x) for x in rng.uniform(-1, 1, 4)]
        ver = verify(doc, P)
        assert ver.verdict is not Verdict.REFUTED
        assert ver.lower_bound <= bf + 1e-12 * float(np.abs(pv).max())
        if ver.verdict is Verdict.CERTIFIED:
            assert ver.upper_bound <= bf + ver.slack
    # a narrower claim with the same cells is refuted (a point lies outside)
    doc = json.loads(res.certificate.to_json())
    gap = float(doc["claim"]["r_outer"]) - float(doc["claim"]["r_inner"])
    doc["claim"]["r_outer"] = float(doc["claim"]["r_outer"]) - gap * 1e-6
    assert verify(doc, P).verdict is Verdict.REFUTED


def test_many_dense_sharp_cells_are_refused_by_the_work_budget(sharp_case):
    # a sharp part costs about what a first-order cell's s^4 candidates do, so it counts
    # s^4: 200 cells of 24 points with dense weights answer undecided before any is read
    P, res, _ = sharp_case
    doc = json.loads(res.certificate.to_json())
    dense = [[[1.0] * 24, [1.0] * 24]]
    part = {"center": [0.0, 0.0], "h": 1e-3, "duals": dense * 5,
            "sharp": {"split": [0.0] * 4, "duals": dense * SUBBOXES}}
    cell = doc["witness"]["cells"][0][:6] + [list(range(24)), part]
    doc["witness"]["cells"] = [cell] * 200
    ver = verify(doc, P)
    assert ver.verdict is Verdict.UNDECIDED and "units of work" in ver.reason
