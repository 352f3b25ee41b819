"""The maximum inscribed cylinder (``cylinder.MI``): certified brackets against a brute-force
oracle, the LP cells' region bound on a short bore's far cell against sampled axes, tampered
and forged certificates, invariance and a property test.

The oracle is independent of the cylinder code: for a direction ``u`` the largest inscribed
cylinder of direction ``u`` is the certified exact 2-D maximum inscribed circle of the points
projected along ``u`` (centre in their hull; ``reference.maximum_inscribed_circle``), so the
largest such circle over sampled directions is a lower estimate of the optimum, never above
it, and refined near the optimum it approaches it.

The ten-bore measurement (how many certify, with how many cells) is
``python bench/bench_mi_cone.py --bores``; here two of its bores are solved.
"""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest
from hypothesis import example, given, settings, strategies as st

import reference
from reference import Verdict
from reference.verifier.circle import slack_of


def bore(seed: int, n: int = 40):
    """Points of a bore with lobing, taper or bend (by ``seed mod 3``), form ``10^U(-6,-3)``
    of the radius, randomly rotated and offset; returns the points and the axis."""
    rng = np.random.default_rng(seed)
    r = 10 ** rng.uniform(-1, 2)
    L = r * rng.uniform(0.8, 3)
    rel = 10 ** rng.uniform(-6, -3)
    th = rng.uniform(0, 2 * np.pi, n)
    h = rng.uniform(-L / 2, L / 2, n)
    kind = seed % 3
    if kind == 0:
        dev = np.cos(rng.integers(2, 8) * th + rng.uniform(0, 6))
    elif kind == 1:
        dev = h / (L / 2)
    else:
        dev = np.cos(th) * (8 * (h / L) ** 2 - 1)
    dev = dev + 0.2 * rng.uniform(-1, 1, n)
    rr = r * (1 + rel * dev / 2)
    P = np.column_stack([rr * np.cos(th), rr * np.sin(th), h])
    Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    return P @ Q.T + rng.normal(size=3) * r * 10, Q[:, 2]


def _frame(u):
    u = np.asarray(u, float) / np.linalg.norm(u)
    t = np.zeros(3)
    t[int(np.argmin(np.abs(u)))] = 1
    e1 = np.cross(u, t)
    e1 /= np.linalg.norm(e1)
    return u, e1, np.cross(u, e1)


def mic_along(P, u):
    """The certified exact 2-D maximum inscribed circle of ``P`` projected along ``u`` (minus
    a bound on the float projection's rounding): at most the optimum, for any ``u``."""
    u, e1, e2 = _frame(u)
    c = P - P.mean(axis=0)
    res = reference.maximum_inscribed_circle(np.column_stack([c @ e1, c @ e2]))
    if res.verdict is not Verdict.CERTIFIED:
        return -math.inf
    return res.radius - 1e-14 * float(np.abs(c).max())


def oracle(P, a, spans=(1e-3, 1e-4, 1e-5)):
    """Largest ``mic_along`` over nested 5 x 5 direction grids about ``a`` (each centred on
    the best of the previous one)."""
    a, e1, e2 = _frame(a)
    best, centre = mic_along(P, a), a
    for span in spans:
        c0 = centre
        for s in np.linspace(-span, span, 5):
            for q in np.linspace(-span, span, 5):
                u = c0 + s * e1 + q * e2
                v = mic_along(P, u)
                if v > best:
                    best, centre = v, u / np.linalg.norm(u)
    return best


#: three of the bores of bench/bench_mi_cone.py --bores (each certifies in < 150 cells;
#: bore 4's cells about the optimum closed only at ~1e-6 rad before the sharp boxes, and it
#: stayed undecided with 400 cells)
SEEDS = (2, 4, 9)


@pytest.fixture(scope="module")
def solved():
    out = {}
    for seed in SEEDS:
        P, _ = bore(seed)
        out[seed] = (P, reference.maximum_inscribed_cylinder(P, max_cells=400))
    return out


def test_brackets_hold_the_oracle_and_close(solved):
    for seed, (P, res) in solved.items():
        lo, hi = res.bounds
        ps = reference.PointSet(P)
        slack = slack_of(ps.extent(), lo)
        best = oracle(P, res.axis_direction)
        assert best <= hi + slack, (seed, best, hi)
        # the oracle samples directions near the certified axis: it comes close to it
        assert best >= lo - 1e-9 * lo, (seed, best, lo)
        assert res.verdict is Verdict.CERTIFIED, (seed, res.verification.reason)
        assert hi - lo <= slack


def _cell_truth(P, f, k, i, j, m=4):
    """The largest exact 2-D MIC over an ``m x m`` grid of directions of the cell (and its
    corners): at most the cell's true maximum, so at most any proved bound of the cell."""
    side = 2.0 / (1 << k)
    best = -math.inf
    for s in np.linspace(0, 1, m):
        for t in np.linspace(0, 1, m):
            w = [-1 + (i + s) * side, -1 + (j + t) * side]
            w.insert(f, 1.0)
            best = max(best, mic_along(P, np.array(w)))
    return best


@pytest.fixture(scope="module")
def far_cell():
    """A far cell of the short bore 8 (length 0.8 radii, the axis about 75 degrees away)
    with the solver's LP part, the exact axis point and the cell's sampled truth."""
    from fractions import Fraction
    from reference.solvers.cylinder.mi import _Cells
    from reference.verifier.cylinder import read_cell
    P, axis = bore(8)
    C = [Fraction(float(x)) for x in P.mean(axis=0)]
    model = _Cells(P, C, (np.array([float(x) for x in C]), axis), [])
    key = (0, 5, 17, 22)
    _, cell = model.evaluate(*key, mic_along(P, axis))
    assert len(cell) == 8  # an LP cell
    ps = reference.PointSet(P)
    return P, ps, C, read_cell(list(cell[:7]), ps.n), cell[7], _cell_truth(P, *key)


def test_the_region_bound_closes_a_far_cell_of_a_short_bore(far_cell):
    """The LP cell's region multipliers: the bound stays above the sampled truth, and is
    far below the same LP part without them and below the first-order bound (measured:
    +0.6 %, +19 % and +2.8 % of the bore's MI radius; the truth is -10 %)."""
    from reference.verifier.cylinder_mi import data_frame, mi_cell_upper
    from reference.verifier.cylinder_mi_lp import mi_lp_upper, read_mi_lp
    P, ps, C, cell, part, truth = far_cell
    frame = data_frame(ps, C)
    lp = read_mi_lp(part, len(cell[6]))
    with_region = mi_lp_upper(ps, cell, lp, C, frame, [5000])[0]
    without = mi_lp_upper(ps, cell, lp[:4], C, frame, [5000])[0]
    first = mi_cell_upper(ps, cell + (None,), C, frame, [5000])[0]
    assert truth <= with_region
    assert with_region < first < without
    r = mic_along(P, bore(8)[1])
    assert with_region < r * 1.01 and first > r * 1.02


def test_forged_region_multipliers_and_tilts_only_weaken(far_cell):
    from reference.verifier.cylinder_mi import data_frame
    from reference.verifier.cylinder_mi_lp import mi_lp_upper, read_mi_lp
    P, ps, C, cell, part, truth = far_cell
    frame = data_frame(ps, C)
    rng = np.random.default_rng(3)
    s = len(cell[6])
    for trial in range(3):
        forged = dict(part)
        forged["region"] = [(np.asarray(m) * rng.uniform(0, 3, len(m))
                             + rng.uniform(0, 1e3, len(m)) * (trial == 2)).tolist()
                            for m in part["region"]]
        forged["tilt"] = (rng.normal(size=2) * 10.0 ** rng.uniform(-4, 0)).tolist()
        forged["weights"] = [(np.asarray(w) * rng.uniform(0.5, 2, s)).tolist()
                             for w in part["weights"]]
        lp = read_mi_lp(forged, s)
        assert mi_lp_upper(ps, cell, lp, C, frame, [5000])[0] >= truth, trial
    # a centre outside the region (the faces' multipliers must then be ignored)
    r = float(np.ptp(P, axis=0).max())
    for cen in ([part["center"][0] + 3 * r, part["center"][1]],
                [part["center"][0], part["center"][1] - 0.6 * r]):
        forged = {**part, "center": cen, "region": [[1e3] * 16] * 5}
        lp = read_mi_lp(forged, s)
        assert mi_lp_upper(ps, cell, lp, C, frame, [5000])[0] >= truth, cen
    for bad in ({"region": [[-1.0] * 16] * 5}, {"region": [[0.0] * 15] * 5},
                {"tilt": [0.0]}, {"region": "x"}):
        with pytest.raises(reference.CertificateFormatError):
            read_mi_lp({**part, **bad}, s)


def test_the_stated_cylinder_is_empty_and_its_axis_meets_the_hull(solved):
    for seed, (P, res) in solved.items():
        a = np.array(res.axis_direction)
        c = P - np.array(res.axis_point)
        d = np.linalg.norm(c - np.outer(c @ a, a), axis=1)
        assert d.min() >= res.radius * (1 - 1e-13), seed
        assert np.all(d[list(res.contacts_inner)] <= d.min() * (1 + 1e-13)), seed
        # the axis point lies in the listed tetrahedron (barycentric weights >= 0, floats)
        T = P[list(res.certificate.witness["tetrahedron"])]
        x = P[0] + np.array(res.certificate.claim["point"])
        lam = np.linalg.solve(np.vstack([T.T, np.ones(4)]), np.append(x, 1.0))
        assert np.all(lam >= -1e-9), (seed, lam)


def _tamper(res, edit):
    doc = copy.deepcopy(res.certificate.to_dict())
    edit(doc)
    return reference.Certificate.from_dict(doc)


@pytest.fixture(scope="module")
def one(solved):
    seed = next(s for s, (_, r) in solved.items() if r.verdict is Verdict.CERTIFIED)
    return solved[seed]


def _claim_cells(doc):
    return doc["witness"]["cells"]


def test_tampered_certificates_are_never_certified(one):
    P, res = one
    assert reference.verify(res.certificate, P).verdict is Verdict.CERTIFIED

    def moved(doc):
        doc["claim"]["point"] = [x + 1e-3 * res.radius for x in doc["claim"]["point"]]

    def enlarged(doc):
        doc["claim"]["radius"] = res.radius * (1 + 1e-9)

    def contact_dropped(doc):
        doc["witness"]["contacts"] = doc["witness"]["contacts"][1:] or [0]

    def cell_removed(doc):
        del _claim_cells(doc)[len(_claim_cells(doc)) // 2]

    def far_direction(doc):
        for c in _claim_cells(doc):
            c[4], c[5] = 0.9, -0.9

    def other_tetrahedron(doc):
        # four points on one side of the bore: the axis point is not in their tetrahedron
        side = np.argsort((P - P.mean(axis=0)) @ np.cross(res.axis_direction, [1.0, 0, 0]))
        doc["witness"]["tetrahedron"] = [int(i) for i in side[-4:]]

    expect = {moved: {Verdict.REFUTED}, enlarged: {Verdict.REFUTED},
              contact_dropped: {Verdict.REFUTED}, cell_removed: {Verdict.UNDECIDED},
              far_direction: {Verdict.UNDECIDED},
              other_tetrahedron: {Verdict.REFUTED}}
    for edit, allowed in expect.items():
        try:
            v = reference.verify(_tamper(res, edit), P)
        except reference.CertificateFormatError:
            continue
        assert v.verdict in allowed, (edit.__name__, v.verdict, v.reason)


def test_a_contact_dropped_from_the_subsets_opens_the_bracket(one):
    P, res = one
    contact = res.contacts_inner[0]

    def drop(doc):
        for c in _claim_cells(doc):
            if contact in c[6] and len(c[6]) > 1:
                k = c[6].index(contact)
                del c[6][k]
                if len(c) == 8:
                    for wts in c[7]["weights"] + c[7].get("sharp", {}).get("weights", []):
                        del wts[k]
                        if not sum(wts) > 0:  # any weights are valid: uniform ones
                            wts[:] = [1.0] * len(wts)
    v = reference.verify(_tamper(res, drop), P)
    assert v.verdict is not Verdict.REFUTED
    # the bound is still a proof: never below the oracle
    assert v.upper_bound is None or v.upper_bound >= mic_along(P, res.axis_direction)


def test_a_suboptimal_axis_with_the_same_cells_is_not_certified(one):
    """A valid inscribed cylinder that is not the largest: its own radius is proved, the
    cells bound the optimum, the gap stays open."""
    P, res = one
    ps = reference.PointSet(P)
    doc = copy.deepcopy(res.certificate.to_dict())
    a, tilt, _ = _frame(doc["claim"]["direction"])
    a2 = a + 1e-4 * tilt
    o = P[0] + np.array(doc["claim"]["point"])
    c = P - o
    u = a2 / np.linalg.norm(a2)
    d = np.linalg.norm(c - np.outer(c @ u, u), axis=1)
    doc["claim"]["direction"] = [float(x) for x in a2]
    doc["claim"]["radius"] = float(d.min()) * (1 - 1e-12)
    doc["witness"]["contacts"] = []
    from reference.verifier.cylinder import axis_extremes
    from fractions import Fraction
    C = [Fraction(float(P[0, j])) + Fraction(doc["claim"]["point"][j]) for j in range(3)]
    _, _, _, near = axis_extremes(ps, C, [Fraction(x) for x in doc["claim"]["direction"]])
    doc["witness"]["contacts"] = near
    v = reference.verify(reference.Certificate.from_dict(doc), P)
    assert v.verdict is Verdict.UNDECIDED, v.reason
    assert v.lower_bound < res.bounds[0] and v.upper_bound >= res.bounds[0]


def test_rigid_motion_leaves_the_bracket(one):
    P, res = one
    rng = np.random.default_rng(7)
    Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    moved = P @ Q.T + np.array([120.0, -35.5, 7.25])
    res2 = reference.maximum_inscribed_cylinder(moved, max_cells=120)
    lo, hi = res.bounds
    lo2, hi2 = res2.bounds
    # the moved bracket (fewer cells: maybe open) holds the certified value
    assert lo2 <= hi * (1 + 1e-12) and lo <= hi2 * (1 + 1e-12)
    assert abs(lo2 - lo) <= 1e-11 * lo  # the same local optimum of the axis


def test_mz_inner_cylinder_is_at_most_the_mi(one):
    """The MZ zone's inner cylinder holds no point inside and its axis meets the hull here,
    so its radius is at most the maximum inscribed radius."""
    P, res = one
    mz = reference.minimum_zone_cylinder(P, max_cells=48)
    slack = slack_of(reference.PointSet(P).extent(), res.bounds[0])
    assert mz.r_inner <= res.bounds[1] + slack


@pytest.mark.parametrize("seed", [13, 15])
def test_the_start_finds_the_axis_of_a_nearly_isotropic_bore(seed):
    """Bores 2.6 radii long have a nearly isotropic inertia tensor (its axes were 45-80
    degrees off); the start axis is within a degree of the constructed one and the local
    optimum is at least the exact 2-D MIC along the constructed axis."""
    from reference.solvers.cylinder._common import distances
    from reference.solvers.cylinder.mi import _start, slp_inscribed
    P, axis = bore(seed)
    o, a = slp_inscribed(P, *_start(P))
    assert abs(float(a @ axis)) > math.cos(math.radians(1.0))
    assert float(distances(P, o, a)[0].min()) >= mic_along(P, axis) * (1 - 1e-9)


def test_too_few_and_flat_points_are_refused():
    with pytest.raises(reference.InvalidInputError):
        reference.maximum_inscribed_cylinder(np.zeros((4, 3)))
    flat = np.column_stack([np.cos(np.arange(8.0)), np.sin(np.arange(8.0)), np.zeros(8)])
    with pytest.raises(reference.InvalidInputError, match="coplanar"):
        reference.maximum_inscribed_cylinder(flat)


@settings(max_examples=2)
@given(st.integers(0, 10_000), st.integers(12, 24))
@example(seed=3, n=16)
@example(seed=0, n=12)  # no axis found through the hull: refused, as documented
def test_property_brackets_are_proofs(seed, n):
    """Small bores with few cells: whatever the verdict, the bracket contains the inscribed
    circle along the stated axis and bounds the one along sampled directions."""
    P, axis = bore(seed, n)
    try:
        res = reference.maximum_inscribed_cylinder(P, max_cells=60)
    except reference.InvalidInputError as exc:
        assert "convex hull" in str(exc)
        return
    lo, hi = res.bounds
    assert res.verdict is not Verdict.REFUTED
    assert reference.verify(res.certificate, P).verdict is res.verdict
    assert mic_along(P, res.axis_direction) >= lo - 1e-12 * lo
    if hi is not None:
        for u in (axis, res.axis_direction, np.array([1.0, 0.2, -0.3])):
            assert mic_along(P, u) <= hi * (1 + 1e-12)


@settings(max_examples=6)
@given(st.integers(0, 10_000))
@example(seed=0)
def test_support_bounds_hold_the_exact_supports(seed):
    """The verifier's region offsets (one 8 x n product, the antipodal eight from its
    minima) are upper bounds of the exact supports ``max_i g_k . proj(p_i - C)``, computed
    in rationals here without the verifier, and tight to ~1e-12 of the extent."""
    from fractions import Fraction as F
    from reference.exact.points import PointSet
    from reference.verifier.cylinder_cells import householder_frame, stereo_direction
    from reference.verifier.cylinder_mi import data_frame, G_DIRS, support_bounds
    rng = np.random.default_rng(seed)
    v = rng.normal(size=(30, 3)) * 10.0 ** rng.uniform(-3, 3) + rng.normal(size=3) * 1e3
    ps = PointSet(v)
    C = [F(float(t)) + F(1, 3) for t in v.mean(axis=0)]
    D, base, _ = data_frame(ps, C)
    e1, e2 = householder_frame(stereo_direction(F(int(rng.integers(-9, 9)), 7),
                                                F(int(rng.integers(-9, 9)), 11)))
    b = support_bounds(D, base, e1, e2)
    rows = [[F(x) - c for x, c in zip(p, C)] for p in v.tolist()]
    ext = float(np.ptp(v, axis=0).max())
    for k, (gx, gy) in enumerate(G_DIRS.tolist()):
        n = [F(gx) * a + F(gy) * c for a, c in zip(e1, e2)]
        exact = max(sum(a * c for a, c in zip(n, r)) for r in rows)
        assert F(b[k]) >= exact
        assert float(F(b[k]) - exact) <= 1e-12 * (ext + float(max(abs(t) for t in C)))
