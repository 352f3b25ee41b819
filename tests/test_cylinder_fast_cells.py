"""The cylinder verifier's first-order cells settled all at once
(``cylinder.mz_cells_lower_fast``: float projections from integers, the 2-D interval stage
batched over cells by ``circle_geometry.mzc_interval_lower_many``).

Checked against independent references: an exact rational brute force of the 2-D minimum
zone over every candidate centre and strip (the batched bounds are never above it and, on
well-conditioned subsets, close to it), the exact projection (the floats are its correctly
rounded values, the rounding bound holds), the per-cell path ``mz_cell_lower`` on a solver's
certificate (the same bounds to rounding, the same cells closing), and a dense sampling of
directions in a cell with the 2-D brute force (never above it).
"""

from __future__ import annotations

from fractions import Fraction
from itertools import combinations
import math

import numpy as np
import pytest

import reference
from reference.exact.interval import Interval
from reference.exact.numbers import sqrt_bounds
from reference.exact.points import PointSet
from reference.verifier import cylinder as vcyl
from reference.verifier.circle import closing_target, slack_of
from reference.verifier.circle_geometry import exact_candidate_centre, mzc_interval_lower_many
from reference.verifier.cylinder_cells import (cell_angle, cell_angle_of, cell_coordinates,
                                               cell_corners, project_cell_floats,
                                               stereo_direction)


def exact_mzc_upper(pts):
    """Exact brute force: an upper bound (within 2^-60 relative) on ``min_c W_S(c)`` over
    every circumcentre and 2-2 bisector crossing of the rational points, and on the
    thinnest strip (the two candidate families that contain the minimum)."""
    best = math.inf
    n = len(pts)
    confs = [list(t) for t in combinations(range(n), 3)]
    for a, b, c, d in combinations(range(n), 4):
        confs += [[a, b, c, d], [a, c, b, d], [a, d, b, c]]
    for ids in confs:
        cen = exact_candidate_centre(pts, ids)
        if cen is None:
            continue
        d2 = [(x - cen[0]) ** 2 + (y - cen[1]) ** 2 for x, y in pts]
        best = min(best, float(sqrt_bounds(max(d2))[1] - sqrt_bounds(min(d2))[0]))
    strip = math.inf
    for i, j in combinations(range(n), 2):
        ex, ey = pts[j][0] - pts[i][0], pts[j][1] - pts[i][1]
        ln2 = ex * ex + ey * ey
        if ln2 == 0:
            continue
        cr = [ex * (y - pts[i][1]) - ey * (x - pts[i][0]) for x, y in pts]
        strip = min(strip, float((max(cr) - min(cr)) / sqrt_bounds(ln2)[0]))
    return best, strip


def _subsets(rng, s, m, kind):
    out = []
    for _ in range(m):
        t = np.sort(rng.uniform(0, 2 * np.pi, s))
        if kind == "noisy":
            r = 1 + 1e-3 * rng.standard_normal(s)
            P = np.column_stack([r * np.cos(t), r * np.sin(t)])
        elif kind == "lattice":   # ties and concyclic quadruples (no duplicates: s distinct)
            P = rng.permutation(np.array([[x, y] for x in range(-2, 3) for y in range(-2, 3)],
                                         float))[:s]
        else:                     # nearly collinear: centres far away, the strip wins
            P = np.column_stack([rng.uniform(-1, 1, s), 1e-7 * rng.standard_normal(s)])
        out.append(P * 10.0 ** rng.choice([-6, 0, 5]) + rng.choice([0.0, 1e6]))
    return out


@pytest.mark.parametrize("kind", ["noisy", "lattice", "collinear"])
def test_batched_bounds_are_below_the_exact_brute_force(kind):
    rng = np.random.default_rng(7)
    close = 0
    for s in (4, 6):
        subs = _subsets(rng, s, 5, kind)
        A = np.stack(subs, axis=-1)                            # (s, 2, m)
        X = Interval(A[:, 0]) - Interval(A[:1, 0])
        Y = Interval(A[:, 1]) - Interval(A[:1, 1])
        cand, strip = mzc_interval_lower_many(X, Y)
        for P, c, st in zip(subs, cand, strip):
            pts = [(Fraction(x), Fraction(y)) for x, y in P]
            best, exact_strip = exact_mzc_upper(pts)
            assert min(c, st) <= min(best, exact_strip)     # a lower bound of the 2-D MZC
            assert st <= exact_strip
            scale = float(np.ptp(P, axis=0).max())
            if kind == "noisy" and min(best, exact_strip) - min(c, st) <= 1e-9 * scale:
                close += 1
    if kind == "noisy":
        assert close == 10                                   # and tight where conditioned


def _cylinder(n, seed=0, rel=1e-4, offset=100.0):
    rng = np.random.default_rng(seed)
    th, h = rng.uniform(0, 2 * np.pi, n), rng.uniform(0, 30, n)
    rr = 10 * (1 + rel * np.cos(3 * th) * np.cos(np.pi * h / 30) / 2)
    P = np.column_stack([rr * np.cos(th), rr * np.sin(th), h])
    Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    return P @ Q.T + offset


@pytest.fixture(scope="module")
def certificate_cells():
    P = _cylinder(400)
    res = reference.minimum_zone_cylinder(P, max_cells=400)
    ps = PointSet(P)
    C, _ = vcyl._read_axis(res.certificate.claim, ps)
    cells, _ = vcyl._read_cells(res.certificate.witness, ps.n)
    upper = res.bounds[1]
    target = closing_target(upper, slack_of(ps.extent(), upper))
    return res, ps, C, cells, target


def test_fast_cells_agree_with_the_per_cell_bound(certificate_cells):
    res, ps, C, cells, target = certificate_cells
    assert res.certified
    fast = vcyl.mz_cells_lower_fast(ps, cells, C, target)
    first = [k for k, c in enumerate(cells) if c[7] is None]
    assert set(fast) <= set(first) and len(fast) >= 0.9 * len(first)
    tol = 1e-14 * ps.extent()
    for k in first:
        slow, used = vcyl.mz_cell_lower(ps, cells[k], C, target)
        if k in fast:
            assert used == 0 and abs(fast[k] - slow) <= tol
            assert fast[k] >= target and slow >= target
    # the verification takes the same verdict and, to rounding, the same lower bound
    ver = reference.verify(res.certificate, ps)
    assert ver.certified and abs(ver.lower_bound - res.bounds[0]) <= tol


def test_float_projection_is_the_rounded_exact_projection(certificate_cells):
    _, ps, C, cells, _ = certificate_cells
    for c in cells[:40]:
        pts, _, _ = cell_coordinates(ps, c, C)
        xy, eps, rnd = project_cell_floats(ps, c, C)
        for (x, y, _), (a, b) in zip(pts, xy.tolist()):
            assert (a, b) == (float(x), float(y))
            assert math.hypot(float(x - Fraction(a)), float(y - Fraction(b))) <= rnd
        assert Fraction(eps) == vcyl.project_cell(ps, c, C)[1]


def _frame(u):
    u = u / np.linalg.norm(u)
    t = np.zeros(3)
    t[int(np.argmin(np.abs(u)))] = 1
    e1 = np.cross(u, t)
    e1 /= np.linalg.norm(e1)
    return e1, np.cross(u, e1)


@pytest.mark.parametrize("level", [6, 40])
def test_fast_cell_bound_below_dense_direction_sampling(level):
    # seven points of a short lobed cylinder along e_z; a cell about e_z of the given level
    rng = np.random.default_rng(11)
    th = rng.uniform(0, 2 * np.pi, 7)
    r = 1 + 0.01 * np.cos(3 * th)
    P = np.column_stack([r * np.cos(th), r * np.sin(th), rng.uniform(0, 2, 7)])
    ps = PointSet(P)
    half = 1 << (level - 1)
    cell = (2, level, half, half - 1, Fraction(1, 1 << (level + 3)), Fraction(-1, 1 << (level + 2)),
            list(range(7)))
    got = vcyl.mz_cells_lower_fast(ps, [cell], [Fraction(0)] * 3, -math.inf)
    assert list(got) == [0]
    side = 2.0 / (1 << level)
    brute = math.inf
    for s in np.linspace(0, side, 9):
        for t in np.linspace(-side, 0, 9):
            e1, e2 = _frame(np.array([s, t, 1.0]))
            Q = [(Fraction(float(p @ e1)), Fraction(float(p @ e2))) for p in P]
            # the float projection's rounding moves a width by at most ~8 u |p|
            brute = min(brute, min(exact_mzc_upper(Q)) + 8 * 2.0 ** -53 * 3)
    assert got[0] <= brute
    if level == 40:   # a tiny cell (1e-12 rad): the bound is the 2-D zone there
        assert got[0] >= brute - 1e-10


def test_cells_out_of_float_range_are_left_to_the_per_cell_path():
    P = _cylinder(30) * 1e300
    ps = PointSet(P)
    cell = (2, 2, 1, 1, Fraction(0), Fraction(0), list(range(10)))
    assert vcyl.mz_cells_lower_fast(ps, [cell], [Fraction(0)] * 3, 0.0) == {}


def former_cell_angle(u, corners):
    """``cell_angle`` as it was, in rationals (the reference for the integer version)."""
    dots = [sum(a * b for a, b in zip(u, c)) for c in corners]
    if not (all(d > 0 for d in dots) or all(d < 0 for d in dots)):
        return None
    cos_lo = min(abs(d) / sqrt_bounds(sum(x * x for x in c))[1] for d, c in zip(dots, corners))
    cos_lo = min(cos_lo, Fraction(1))
    return sqrt_bounds(1 - cos_lo * cos_lo)[1], 1 - cos_lo


def test_integer_cell_angle_is_the_former_rational_one():
    rng = np.random.default_rng(5)
    seen = 0
    for _ in range(300):
        f, k = int(rng.integers(3)), int(rng.integers(0, 50))
        i, j = (int(x) for x in rng.integers(0, 1 << k, 2))
        if rng.uniform() < 0.7:   # the cell's centre, as the solvers name it (else anywhere)
            side = 2.0 / (1 << k)
            w = [-1 + (i + 0.5) * side, -1 + (j + 0.5) * side]
            w.insert(f, 1.0)
            w = np.array(w) / np.linalg.norm(w)
            w = -w if w[2] < 0 else w
            X, Y = Fraction(w[0] / (1 + w[2])), Fraction(w[1] / (1 + w[2]))
        else:
            X, Y = (Fraction(float(t)) for t in rng.uniform(-1.5, 1.5, 2))
        u, cs = stereo_direction(X, Y), cell_corners(f, k, i, j)
        want = former_cell_angle(u, cs)
        assert cell_angle(u, cs) == want == cell_angle_of(f, k, i, j, X, Y)
        seen += want is not None
    assert seen > 200


def former_float_candidates(ps, C, An):
    """``cylinder._float_candidates`` as it was: whole-array temporaries, no blocks."""
    from reference.exact.numbers import float_up, TINY, U
    v = ps.values
    o = v[0]
    eta = 2.0 ** -1074
    rep = ps.representation_error()
    c = [float(C[j] - Fraction(float(o[j]))) for j in range(3)]
    dc = max(float_up(abs(Fraction(c[j]) - (C[j] - Fraction(float(o[j]))))) for j in range(3))
    ah = [float(t) for t in An]
    da = max(float_up(abs(Fraction(ah[k]) - An[k])) for k in range(3))
    with np.errstate(over="ignore", invalid="ignore"):
        X, Em, Xm = [], 0.0, 0.0
        for j in range(3):
            t = v[:, j] - o[j]
            X.append(t - c[j])
            xm = float(np.abs(X[j]).max())
            Xm = max(Xm, xm)
            Em = max(Em, rep + dc + U / (1 - U) * (float(np.abs(t).max()) + xm))
        cr = [X[1] * ah[2] - X[2] * ah[1], X[2] * ah[0] - X[0] * ah[2],
              X[0] * ah[1] - X[1] * ah[0]]
        Cm = max(float(np.abs(q).max()) for q in cr)
        sh = cr[0] * cr[0] + cr[1] * cr[1]
        sh += cr[2] * cr[2]
        ec = 2 * Em + 2 * (Xm + Em) * da + 2 * U * Xm + U * (1 + 2 * U) * Cm + 2 * eta
        e = 1.01 * (3 * ec * (2 * Cm + ec) + 9 * U * (1 + U) ** 2 * Cm * Cm + 3 * eta) + TINY
        if not (math.isfinite(e) and np.all(np.isfinite(sh))):
            return None
        top = np.flatnonzero(sh >= math.nextafter(float(sh.max()) - 2 * e, -math.inf))
        bot = np.flatnonzero(sh <= math.nextafter(float(sh.min()) + 2 * e, math.inf))
    return top, bot


@pytest.mark.parametrize("scale, offset", [(1.0, 100.0), (1e-150, 0.0), (1e140, 3e140),
                                           (1.0, 1e9), (1e300, 0.0)])
def test_blocked_float_filter_is_the_whole_array_filter(scale, offset):
    P = (_cylinder(2 * vcyl._FILTER_BLOCK + 77, seed=4) - 100) * scale + offset
    P[5] = P[9]                            # a tie
    ps = PointSet(P)
    C = [Fraction(float(x)) for x in P.mean(axis=0)]
    An = [Fraction(1, 3), Fraction(-2, 7), Fraction(1)]
    got, want = vcyl._float_candidates(ps, C, An), former_float_candidates(ps, C, An)
    assert (got is None) == (want is None) == (scale == 1e300)   # 1e300: squares overflow
    if want is not None:
        assert all(np.array_equal(g, w) for g, w in zip(got, want))


def test_batches_of_cells_give_the_same_bounds(certificate_cells, monkeypatch):
    _, ps, C, cells, target = certificate_cells
    whole = vcyl.mz_cells_lower_fast(ps, cells, C, target)
    monkeypatch.setattr(vcyl, "_BATCH_CANDIDATES", 1000)   # a cell or two a batch
    small = vcyl.mz_cells_lower_fast(ps, cells, C, target)
    # the same cells settled, the same bounds up to the outward rounding (small arrays
    # are widened by one nextafter step, large ones arithmetically: both enclose)
    assert small.keys() == whole.keys()
    assert all(abs(small[k] - whole[k]) <= 1e-14 * ps.extent() for k in whole)
