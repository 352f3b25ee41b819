"""Red team of the 3-D trusted base: no false ``certified`` and no false proved bound.

Attacks on ``cylinder.MZ``/``MC`` (first-order and LP cells), ``cylinder.MI`` and
``cone.MZ`` and on the cylinder float filter (``cylinder._float_candidates`` inside
``axis_extremes``), each checked against a truth computed here without the verifiers:

* forged cells (any square, any ``X, Y`` near or far from it, any subset, random LP parts,
  t-breaks and ring pieces) on hostile data (lattices with duplicates, flat sets, scales
  ``1e-3 .. 1e3``, offsets to ``1e5`` sizes): a cell's lower bound must not exceed the
  width of an explicit cylinder or cone whose direction lies in the cell (found by
  Nelder-Mead, an achieved width, so an upper estimate of the cell's minimum); an MI cell's
  upper bound must not be below the radius of an explicit empty cylinder whose direction is
  in the cell and whose axis meets the hull (checked with qhull's facets);
* the float filter against brute force in rationals (every point's exact squared distance)
  at ``1e-150`` and ``1e150``, huge offsets, decimal text that is not a float, exact ties
  and ties broken below the float resolution;
* whole certificates: a suboptimal but valid claim (zone recomputed exactly) with genuine or
  forged cells must never be certified; every reported bound is compared with a constructed
  truth (points exactly on a circle of a cylinder, exact rational distances).

Found while writing this file (first pinned as ``xfail(strict=True)``, now regressions:
both fixed by their owners, commits 3724ede and 4b9b123): a false ``certified`` in
``circle.MIC`` (``rho = r + slack`` was a float sum that could round up by half an ulp: a
radius short of the exact optimum by more than the slack was certified), and a false
``refuted`` in ``cylinder.MC`` (``mc_cell_lower`` returned a bare ``-inf`` for a cell too
wide for its direction; the unpacking TypeError was reported as a malformed witness).  No
false bound was found in the 3-D cells (about 700 forged cells against explicit axes and
cones, 120 mutated whole LP/MI certificates, 1,800 float-filter cases against rationals).
"""

from __future__ import annotations

import copy
from decimal import Decimal, getcontext
from fractions import Fraction as F
import math

from hypothesis import example, given, settings, strategies as st
import numpy as np
import pytest
from scipy.optimize import minimize
from scipy.spatial import ConvexHull

import reference
from reference import Verdict
from reference._errors import CertificateFormatError
from reference.exact.numbers import sqrt_bounds
from reference.exact.points import PointSet
from reference.verifier.circle import slack_of
from reference.verifier.cone_cells import cone_cell_lower, read_cone_cell
from reference.verifier.cylinder import (axis_extremes, mc_cell_lower, mz_cell_lower,
                                         read_cell)
from reference.verifier.cylinder_mi import (data_frame, mi_cell_upper, mi_lp_upper,
                                            read_mi_lp)


# ------------------------------------------------------------------ independent truths

def _frame(u):
    u = np.asarray(u, float) / np.linalg.norm(u)
    t = np.zeros(3)
    t[int(np.argmin(np.abs(u)))] = 1
    e1 = np.cross(u, t)
    e1 /= np.linalg.norm(e1)
    return u, e1, np.cross(u, e1)


def _dirs_in_cell(f, k, i, j, rng, m=4):
    """The cell's corner directions (first two) and random directions inside it."""
    side = 2.0 / (1 << k)
    out = []
    for a in range(m):
        if a < 2:
            s, t = -1 + (i + a) * side, -1 + (j + a) * side
        else:
            s, t = -1 + (i + rng.uniform()) * side, -1 + (j + rng.uniform()) * side
        v = [s, t]
        v.insert(f, 1.0)
        out.append(np.array(v))
    return out


def _xy_of(u):
    u = np.asarray(u, float) / np.linalg.norm(u)
    if u[2] < 0:
        u = -u
    return float(u[0] / (1 + u[2])), float(u[1] / (1 + u[2]))


def _nm(fun, x0, scale):
    r = minimize(fun, x0, method="Nelder-Mead",
                 options=dict(xatol=1e-13 * scale, fatol=1e-16 * scale, maxiter=2500))
    return float(r.fun)


def cylinder_truth(P, sub, cell, rng, mc=False):
    """Least width (MC: largest distance) of ``P[sub]`` about explicit axes with a direction
    in the cell: every value is achieved, so it bounds the cell's minimum from above."""
    best = math.inf
    for u in _dirs_in_cell(*cell[:4], rng):
        u, e1, e2 = _frame(u)
        Q = np.c_[P[sub] @ e1, P[sub] @ e2]
        Q = Q - Q.mean(0)
        sc = float(np.ptp(Q, 0).max()) + 1e-300

        def w(c):
            d = np.hypot(Q[:, 0] - c[0], Q[:, 1] - c[1])
            return d.max() if mc else d.max() - d.min()
        for x0 in ([0.0, 0.0], rng.normal(size=2) * sc):
            best = min(best, _nm(w, x0, sc))
    return best


def cone_truth(P, sub, cell, rng):
    """Least cone-zone width ``(max - min)(rho - t h) / sqrt(1 + t^2)`` of ``P[sub]`` over
    explicit cones with a direction in the cell (``t`` of either sign: both orientations)."""
    best = math.inf
    for u in _dirs_in_cell(*cell[:4], rng, m=3):
        u, e1, e2 = _frame(u)
        X = np.c_[P[sub] @ e1, P[sub] @ e2]
        X, Z = X - X.mean(0), P[sub] @ u
        sc = float(np.ptp(X, 0).max()) + 1e-300

        def w(p):
            g = np.hypot(X[:, 0] - p[0], X[:, 1] - p[1]) - p[2] * Z
            return (g.max() - g.min()) / math.sqrt(1 + p[2] ** 2)
        for t0 in (0.0, 0.4, -0.4):
            best = min(best, _nm(w, [0.0, 0.0, t0], sc))
    return best


def mi_truth(P, cell, rng):
    """Largest empty cylinder (least distance of all points) about explicit axes with a
    direction in the cell whose trace is inside the hull of the projections (qhull facets,
    strictly inside by a margin): every value is achieved by an axis meeting the hull."""
    best = -math.inf
    for u in _dirs_in_cell(*cell[:4], rng, m=3):
        u, e1, e2 = _frame(u)
        Q = np.c_[P @ e1, P @ e2]
        try:
            hull = ConvexHull(Q)
        except Exception:  # flat projection: no interior
            continue
        A, b = hull.equations[:, :2], hull.equations[:, 2]
        sc = float(np.ptp(Q, 0).max())

        def g(c):
            return -np.hypot(Q[:, 0] - c[0], Q[:, 1] - c[1]).min() \
                + 1e3 * max(0.0, float((A @ c + b).max()) + 1e-9 * sc)
        for s in range(3):
            c0 = Q.mean(0) if s == 0 else 0.7 * Q.mean(0) + 0.3 * Q[rng.integers(len(Q))]
            r = minimize(g, c0, method="Nelder-Mead", options=dict(xatol=1e-13 * sc,
                                                                  maxiter=2500))
            if (A @ r.x + b).max() < 0:
                best = max(best, float(np.hypot(Q[:, 0] - r.x[0], Q[:, 1] - r.x[1]).min()))
    return best


def hostile(seed, cone=False):
    """Small hostile point sets: a rough cylinder (cone), a cloud, an integer lattice with a
    duplicate, a nearly flat set; rotated, scaled ``1e-3 .. 1e3`` and offset up to ``1e5``
    sizes.  Returns the points, their offset-free copy and the scale."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(5, 11))
    kind = seed % 4
    if kind == 0:
        a, z = rng.uniform(0, 2 * np.pi, n), rng.uniform(-1, 1, n)
        P = np.c_[np.cos(a), np.sin(a), z] * (1 + rng.uniform(-1e-2, 1e-2, (n, 1)))
        if cone:
            P[:, :2] *= 1 + 0.3 * P[:, 2:3]
    elif kind == 1:
        P = rng.normal(size=(n, 3))
    elif kind == 2:
        P = rng.integers(-2, 3, size=(n, 3)).astype(float)
        P[-1] = P[0]
    else:
        P = rng.normal(size=(n, 3))
        P[:, 2] *= 1e-6
    Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    scale = 10.0 ** int(rng.integers(-3, 4))
    off = rng.normal(size=3) * scale * 10.0 ** int(rng.integers(0, 6))
    P = (P @ Q.T) * scale
    return P + off, P, scale, rng


def forged_cell(P, scale, rng):
    """A random square, a direction near it (from inside to far outside), a random subset."""
    n = len(P)
    f, k = int(rng.integers(3)), int(rng.integers(0, 7))
    i, j = int(rng.integers(1 << k)), int(rng.integers(1 << k))
    inside = _dirs_in_cell(f, k, i, j, rng, m=3)[2]
    u = inside + rng.normal(size=3) * 10.0 ** rng.uniform(-8, 0) * (2.0 / (1 << k))
    X, Y = _xy_of(u)
    sub = sorted(rng.choice(n, size=int(rng.integers(3, n + 1)), replace=False).tolist())
    return [f, k, i, j, X, Y, sub]


def _centre(P, scale, rng):
    return [F(float(x)) for x in P.mean(0) + rng.normal(size=3) * scale * 0.1]


# ------------------------------------------------------------------ forged cells


@settings(max_examples=12)
@given(seed=st.integers(0, 10 ** 6))
@example(seed=4)       # a lattice with a duplicate, a wide cell: bound 730 vs 771
@example(seed=103)     # a nearly flat set
def test_forged_cylinder_cells_never_exceed_an_explicit_axis(seed):
    """First-order MZ and MC cell bounds are below the width of explicit axes of the cell."""
    P, P0, scale, rng = hostile(seed)
    ps, C = PointSet(P), _centre(P, scale, rng)
    cell = read_cell(forged_cell(P, scale, rng), ps.n)
    tol = 1e-9 * scale
    truth = cylinder_truth(P0, cell[6], cell, rng)
    lb, _ = mz_cell_lower(ps, cell, C, truth)
    assert lb <= truth + tol, (lb, truth)
    truth = cylinder_truth(P0, cell[6], cell, rng, mc=True)
    got = mc_cell_lower(ps, cell, C)[0]
    assert got <= truth + tol


@settings(max_examples=10)
@given(seed=st.integers(0, 10 ** 6))
@example(seed=5)       # a cloud 1e5 sizes from the origin
def test_forged_mi_cells_never_fall_below_an_explicit_empty_cylinder(seed):
    """First-order and LP MI cell upper bounds are at least the radius of an explicit empty
    cylinder of the cell whose axis meets the hull (the region comes from all the points)."""
    P, P0, scale, rng = hostile(seed)
    ps, C = PointSet(P), _centre(P, scale, rng)
    cell = read_cell(forged_cell(P, scale, rng), ps.n)
    truth = mi_truth(P0, cell, rng)
    tol = 1e-9 * scale
    frame = data_frame(ps, C)
    assert mi_cell_upper(ps, cell, C, frame, [5000])[0] >= truth - tol
    s = len(cell[6])
    part = {"center": (rng.normal(size=2) * scale * 0.3).tolist(),
            "h": float(scale * 10.0 ** rng.uniform(-4, 0)),
            "weights": [(rng.uniform(0, 1, s).round(2) + 0.01).tolist() for _ in range(5)],
            "smax": float(10.0 ** rng.uniform(0, 3))}
    try:   # five weight lists and smax (the LP cells of the faces)
        lp = read_mi_lp(part, s)
    except CertificateFormatError:  # one weight list (the box only)
        lp = read_mi_lp({"center": part["center"], "h": part["h"],
                         "weights": part["weights"][0]}, s)
    assert mi_lp_upper(ps, cell, lp, C, frame, [5000])[0] >= truth - tol


@settings(max_examples=10)
@given(seed=st.integers(0, 10 ** 6))
@example(seed=3)
def test_forged_cone_cells_never_exceed_an_explicit_cone(seed):
    """cone.MZ cell bounds (random breaks, LP pieces and ring pieces) are below the width of
    explicit cones of the cell."""
    P, P0, scale, rng = hostile(seed, cone=True)
    ps, C = PointSet(P), _centre(P, scale, rng)
    base = forged_cell(P, scale, rng)
    s = len(base[6])
    br = sorted(set([0.0] + rng.normal(size=int(rng.integers(1, 4))).tolist()))
    pieces = []
    for _ in range(len(br) - 1):
        if rng.uniform() < 0.3 and s >= 4:
            pieces.append({"ring": sorted(rng.choice(s, size=min(s, 6), replace=False)
                                          .tolist())})
        else:
            pieces.append({"center": (rng.normal(size=2) * scale * 0.1).tolist(),
                           "h": float(scale * 10.0 ** rng.uniform(-4, 0)),
                           "y": rng.uniform(0, 1, s).round(2).tolist(),
                           "z": rng.uniform(0, 1, s).round(2).tolist()})
    cell = read_cone_cell(base + [br, pieces], ps.n)
    truth = cone_truth(P0, cell[6], cell, rng)
    assert cone_cell_lower(ps, cell, C, truth) <= truth + 1e-9 * scale


# ------------------------------------------------------------------ whole certificates

def _ring_points(n=8, heights=(0.0, 1.0)):
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    return np.array([[np.cos(a), np.sin(a), h] for h in heights for a in t])


def exact_sq_distances(P, C, A):
    """``|(p - C) x A|^2 / |A|^2`` for every point, in rationals (independent of the
    verifier's code)."""
    out = []
    for p in P:
        q = [F(float(p[m])) - C[m] for m in range(3)]
        cr = (q[1] * A[2] - q[2] * A[1], q[2] * A[0] - q[0] * A[2], q[0] * A[1] - q[1] * A[0])
        out.append(sum(t * t for t in cr) / sum(a * a for a in A))
    return out


def _claim_axis(P, cl):
    C = [F(float(P[cl["origin"]][m])) + F(cl["point"][m]) for m in range(3)]
    return C, [F(x) for x in cl["direction"]]


def _moved_claim(P, doc, shift, mi=False):
    """The certificate with its axis point moved by ``shift`` and the zone (radii,
    contacts) recomputed exactly about the moved axis: a valid but suboptimal claim."""
    doc = copy.deepcopy(doc)
    cl = doc["claim"]
    cl["point"] = [str(F(cl["point"][m]) + F(shift[m])) for m in range(3)]
    C, A = _claim_axis(P, cl)
    q = exact_sq_distances(P, C, A)
    M, m = max(q), min(q)
    if mi:
        cl["radius"] = str(sqrt_bounds(m)[0])
        doc["witness"]["contacts"] = [i for i, x in enumerate(q) if x == m]
    else:
        cl["r_outer"], cl["r_inner"] = str(sqrt_bounds(M)[1]), str(sqrt_bounds(m)[0])
        doc["witness"]["contacts_outer"] = [i for i, x in enumerate(q) if x == M]
        doc["witness"]["contacts_inner"] = [i for i, x in enumerate(q) if x == m]
    return doc


def _mutate_cells(cells, rng, n):
    """One random forgery of the cell list (all of it well formed)."""
    cells = copy.deepcopy(cells)
    k = int(rng.integers(len(cells)))
    c = cells[k]
    how = int(rng.integers(6))
    if how == 0:
        cells.append(copy.deepcopy(c))                       # a duplicate
    elif how == 1:
        c[4] = float(c[4]) + float(rng.normal()) * 10.0 ** rng.uniform(-12, -1)
        c[5] = float(c[5]) + float(rng.normal()) * 10.0 ** rng.uniform(-12, -1)
    elif how == 2:
        o = cells[int(rng.integers(len(cells)))]
        c[4], c[5] = o[4], o[5]                              # another cell's direction
    elif how == 3:
        c[6] = sorted(rng.choice(n, size=int(rng.integers(4, min(n, 12) + 1)),
                                 replace=False).tolist())
    elif how == 4:
        c[6] = list(range(n))[:12]
    else:
        c[:4] = [c[0], 0, 0, 0]                              # the whole face, same direction
    if how in (3, 4) and len(c) == 8:  # an MI LP part's weights are per subset point:
        del c[7]                        # a new subset keeps the cell well formed without it
    return cells


@pytest.fixture(scope="module")
def ring_mz():
    P = _ring_points()
    res = reference.minimum_zone_cylinder(P, max_cells=40)
    return P, res.certificate.to_dict()


def test_genuine_ring_zone_is_exactly_a_zone(ring_mz):
    """The truth of the next tests: the solver's certified zone holds every point, checked
    here in rationals, so the minimum zone is at most its width."""
    P, doc = ring_mz
    v = reference.verify(doc, P)
    assert v.verdict is Verdict.CERTIFIED
    q = exact_sq_distances(P, *_claim_axis(P, doc["claim"]))
    lo, hi = F(doc["claim"]["r_inner"]), F(doc["claim"]["r_outer"])
    assert all(lo * lo <= x <= hi * hi for x in q)
    assert v.lower_bound <= float(hi - lo) + v.slack


@pytest.mark.parametrize("shift", [(1e-3, 0, 0), (0, "1e-9", "1/3"), ("1e-7", "-1e-7", 0)])
def test_suboptimal_zone_with_forged_cells_is_never_certified(ring_mz, shift):
    """A valid zone wider than the optimum by far more than the slack: the genuine and
    forged cells (duplicates, moved directions, other subsets, whole faces) about the moved
    axis point bound the optimum, never the claim."""
    P, doc = ring_mz
    best = float(F(doc["claim"]["r_outer"]) - F(doc["claim"]["r_inner"]))
    bad = _moved_claim(P, doc, shift)
    width = float(F(bad["claim"]["r_outer"]) - F(bad["claim"]["r_inner"]))
    rng = np.random.default_rng(len(str(shift)))
    for trial in range(4):
        if trial:
            bad["witness"]["cells"] = _mutate_cells(bad["witness"]["cells"], rng, len(P))
        v = reference.verify(bad, P)
        assert v.verdict is not Verdict.REFUTED or "malformed" not in v.reason
        if width - best > 1e3 * 2e-14:
            assert v.verdict is not Verdict.CERTIFIED, v.reason
        if v.lower_bound is not None:
            assert v.lower_bound <= best + 2e-14


@pytest.fixture(scope="module")
def rings_mi():
    P = _ring_points(10, (0.0, 1.0, 2.0))
    res = reference.maximum_inscribed_cylinder(P, max_cells=60)
    return P, res.certificate.to_dict()


def test_suboptimal_inscribed_cylinder_with_forged_cells_is_never_certified(rings_mi):
    """The z axis meets the hull (at (0, 0, 1)) and every point is at distance ~1 from it
    (exact rationals here): MI >= that radius, so no upper bound below it and no certified
    claim far smaller."""
    P, doc = rings_mi
    truth = sqrt_bounds(min(exact_sq_distances(P, [F(0), F(0), F(1)], [F(0), F(0), F(1)])))[0]
    rng = np.random.default_rng(11)
    for shift in ((0.05, 0, 0), (0, "1e-6", 0)):
        bad = _moved_claim(P, doc, shift, mi=True)
        for trial in range(3):
            if trial:
                bad["witness"]["cells"] = _mutate_cells(bad["witness"]["cells"], rng, len(P))
            v = reference.verify(bad, P)
            if v.verdict is Verdict.REFUTED:  # only the tetrahedron may fail after a move
                assert "tetrahedron" in v.reason
                continue
            assert v.verdict is not Verdict.CERTIFIED, v.reason
            if v.upper_bound is not None:
                assert v.upper_bound >= float(truth)


def test_mc_cell_too_wide_for_its_direction_is_not_a_refutation():
    P = _ring_points()
    doc = reference.minimum_circumscribed_cylinder(P, max_cells=40).certificate.to_dict()
    q = exact_sq_distances(P, *_claim_axis(P, doc["claim"]))
    assert max(q) <= F(doc["claim"]["radius"]) ** 2       # the claim is true
    doc["witness"]["cells"].append([0, 0, 0, 0, 0.0, 0.0, [0, 1, 2]])  # e_z vs face x = 1
    v = reference.verify(doc, P)
    assert v.verdict is not Verdict.REFUTED, v.reason


# ------------------------------------------------------------------ the float filters

def _decimal_text(x, rng):
    """Decimal text near the float ``x`` that is (usually) no float: its 18th digit moved."""
    if x == 0:
        return "0"
    getcontext().prec = 60
    e = math.floor(math.log10(abs(x))) - 17
    return format(Decimal(x) + Decimal(int(rng.integers(-9, 10))) * Decimal(10) ** e, "E")


@settings(max_examples=40)
@given(seed=st.integers(0, 10 ** 6))
@example(seed=0)
@example(seed=11)     # a direction with components 1e-200 and 1e-170
@example(seed=2)      # points on a circle, the axis through its centre
def test_axis_extremes_equal_brute_force_on_hostile_data(seed):
    """The zone's extremes through the float filter are exactly those of every point's
    squared distance in rationals: scales 1e-150 .. 1e150, offsets 1e12 and 1e140 sizes,
    decimal text that is no float, exact duplicates, quarter-integer ties."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(3, 25))
    e = int(rng.choice([-150, -140, -100, -20, 0, 20, 100, 140, 149]))
    off = float(rng.choice([0, 1, 1e12, 1e140])) * 10.0 ** e if e < 140 else 0.0
    base = rng.normal(size=(n, 3))
    kind = seed % 5
    if kind == 1:
        base = np.round(base * 4) / 4
    elif kind == 2:
        base[:, 2] = 0.0
        base[:, :2] /= np.linalg.norm(base[:, :2], axis=1)[:, None]
    elif kind == 3:
        base[n // 2:] = base[: n - n // 2]
    vals = np.clip(base * 10.0 ** e + off, -1e150, 1e150)
    vals = np.where(np.abs(vals) < 1e-150, 0.0, vals)
    if seed % 2 == 0:
        text = tuple(tuple(_decimal_text(float(x), rng) for x in row) for row in vals)
        ps = PointSet(np.array([[float(t) for t in r] for r in text]), text)
    else:
        ps = PointSet(vals)
    P0 = ps.exact(int(rng.integers(n)))
    g = [F(0)] * 3 if kind == 2 else [F(float(x)) * F(10) ** e for x in rng.normal(size=3)]
    C = [P0[j] + g[j] for j in range(3)]
    A = [F(float(x)) for x in rng.normal(size=3)]
    if seed % 7 == 0:
        A = [F(0), F(0), F(1)]
    if seed % 11 == 0:
        A = [F(1), F(1, 10 ** 200), F(-3, 10 ** 170)]
    got = axis_extremes(ps, C, A)
    if got is None:  # undecided is honest
        return
    q = []
    for i in range(n):
        Q = [ps.exact(i)[m] - C[m] for m in range(3)]
        cr = (Q[1] * A[2] - Q[2] * A[1], Q[2] * A[0] - Q[0] * A[2], Q[0] * A[1] - Q[1] * A[0])
        q.append(sum(t * t for t in cr) / sum(a * a for a in A))
    M, m = max(q), min(q)
    assert tuple(got) == (M, [i for i in range(n) if q[i] == M],
                          m, [i for i in range(n) if q[i] == m])


@pytest.mark.parametrize("off", ["0", "1000000000000", "1" + "0" * 40])
@pytest.mark.parametrize("eps", ["1e-17", "1e-25"])
def test_ties_broken_below_the_float_resolution(off, eps):
    """Seven points exactly at distance 1 from the axis (Pythagorean decimals), one farther
    and one nearer by ``eps`` (invisible in floats, so every float is a tie), ``1e12`` and
    ``1e40`` from the origin: exactly one farthest and one nearest point."""
    trip = [("0.6", "0.8"), ("0.8", "0.6"), ("1", "0"), ("0.28", "0.96"), ("-0.96", "0.28"),
            ("0", "-1"), ("-0.6", "-0.8")]
    getcontext().prec = 80

    def dec(q):
        return format(Decimal(q.numerator) / Decimal(q.denominator), "f")
    rows = [(dec(F(off) + F(x)), dec(F(y)), str(k)) for k, (x, y) in enumerate(trip)]
    rows.append((dec(F(off) + 1 + F(eps)), "0", "9"))
    rows.append((dec(F(off)), dec(F(eps) - 1), "3"))
    ps = PointSet(np.array([[float(t) for t in r] for r in rows]), tuple(rows))
    for A in ([F(0), F(0), F(1)], [F(0), F(0), F(-7)]):
        M, far, m, near = axis_extremes(ps, [F(off), F(0), F(0)], A)
        assert (far, near) == ([7], [8])
        assert M == (1 + F(eps)) ** 2 and m == (1 - F(eps)) ** 2


# ------------------------------------------------------------------ found: circle.MIC


def test_mic_radius_short_by_more_than_the_slack_is_not_certified():
    """Four points (+-1.25, 0), (0, +-1.25): the circle of radius 1.25 about the origin is
    empty (every point on it, none inside) and centred in the hull, so MIC = 1.25 exactly.
    The claim ``r = 1.2499999999987248`` with its slack ``s`` (``slack_of``) has ``r + s <
    1.25`` by 8.07e-17 in rationals: certifying it states that no empty circle in the hull
    is larger than ``r + s``, which the one about the origin contradicts."""
    pts = np.array([[1.25, 0], [0, 1.25], [-1.25, 0], [0, -1.25]])
    r = 1.2499999999987248
    s = slack_of(PointSet(pts).extent(), r)
    assert F(r) + F(s) < F(5, 4) and F(5, 4) - F(r) - F(s) > F(8, 10 ** 17)
    # the truth, in rationals: every point at distance exactly 1.25 from the origin
    assert all(F(float(x)) ** 2 + F(float(y)) ** 2 == F(25, 16) for x, y in pts)
    doc = reference.maximum_inscribed_circle(pts).certificate.to_dict()
    assert doc["claim"]["center"] == [0.0, 0.0] and sorted(doc["witness"]["contacts"]) == \
        [0, 1, 2, 3]
    doc["claim"]["radius"] = r
    v = reference.verify(doc, pts)
    assert v.verdict is not Verdict.CERTIFIED, v.reason


@pytest.fixture(scope="module")
def lp_certified():
    from test_cylinder_zone import synthetic
    P, _, _ = synthetic(0, n=60)
    P = np.asarray(P, float)
    return P, reference.minimum_zone_cylinder(P, max_cells=400).certificate.to_dict()


def test_lp_cells_never_certify_a_moved_axis(lp_certified):
    """The LP-certified zone (checked here in rationals) bounds the optimum; the same cells
    about an axis point moved by 1e-6 of the size (the zone recomputed exactly, wider by far
    more than the slack), and with their duals scaled and tilts forged, never certify it
    and never prove a lower bound above the genuine zone."""
    P, doc = lp_certified
    C, A = _claim_axis(P, doc["claim"])
    q = exact_sq_distances(P, C, A)
    lo, hi = F(doc["claim"]["r_inner"]), F(doc["claim"]["r_outer"])
    assert all(lo * lo <= x <= hi * hi for x in q)
    best = float(hi - lo)
    slack = slack_of(PointSet(P).extent(), best)
    bad = _moved_claim(P, doc, (1e-6 * float(np.abs(P).max()), 0, 0))
    width = float(F(bad["claim"]["r_outer"]) - F(bad["claim"]["r_inner"]))
    assert width > best + 100 * slack
    v = reference.verify(bad, P)
    assert v.verdict is Verdict.UNDECIDED and v.lower_bound <= best + slack, v.reason
    rng = np.random.default_rng(3)
    for c in bad["witness"]["cells"]:
        if len(c) == 8:
            c[7]["tilt"] = (rng.normal(size=2) * 1e-6).tolist()
            c[7]["duals"] = [[[float(w) * float(rng.uniform(0.5, 2)) for w in part]
                              for part in pair] for pair in c[7]["duals"]]
    v = reference.verify(bad, P)
    assert v.verdict is Verdict.UNDECIDED and v.lower_bound <= best + slack, v.reason


@pytest.mark.parametrize("off", ["0", "1000000000000"])
@pytest.mark.parametrize("eps", ["1e-20", "1e-30"])
def test_cone_zone_decided_below_the_float_resolution(off, eps):
    """Points with rational deviations ``e = rho 4/5 - h 3/5`` about the z axis (Pythagorean
    decimals), all on the cones ``e = 0`` and ``e = 1/10`` but one that is ``eps`` outside
    (and one ``eps`` inside the inner cone), invisible in floats, ``1e12`` off the origin:
    the extremes are exactly those two points, and a zone missing either by ``eps`` holds
    not every point."""
    from reference.verifier.cone import _zone_check, cone_extremes
    getcontext().prec = 80
    c, s, X0 = F(4, 5), F(3, 5), F(off)

    def dec(q):
        return format(Decimal(q.numerator) / Decimal(q.denominator), "f")
    rows, want = [], []
    dirs = [(F(3, 5), F(4, 5)), (F(4, 5), F(-3, 5)), (F(-1), F(0)), (F(0), F(1)),
            (F(-7, 25), F(-24, 25)), (F(24, 25), F(7, 25))]
    for k, (ux, uy) in enumerate(dirs):
        h = F(k, 2)
        e = F(1, 10) if k % 2 else F(0)
        if k == 1:
            e += F(eps)
        if k == 4:
            e -= F(eps)
        rho = (e + s * h) / c                     # e = c rho - s h
        rows.append((dec(X0 + rho * ux), dec(rho * uy), dec(h)))
        want.append(e)
    ps = PointSet(np.array([[float(t) for t in r] for r in rows]), tuple(rows))
    C, A = [X0, F(0), F(0)], [F(0), F(0), F(1)]
    top, _, bot, _ = cone_extremes(ps, C, A, c, s)
    assert (top, bot) == ([1], [4])
    wit = {"contacts_outer": [1], "contacts_inner": [4]}
    assert _zone_check(ps, C, A, c, s, min(want), max(want), wit) is None
    for s_in, s_out in ((min(want), F(1, 10)), (F(0), max(want))):
        v = _zone_check(ps, C, A, c, s, s_in, s_out, wit)
        assert v is not None and v.verdict is Verdict.REFUTED and "lies" in v.reason
