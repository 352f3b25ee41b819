"""The cylinder brackets' fast paths (issue 10 item 6, issue 14 item 8): the verifier's float
filter of the zone's extremes, the solver's candidate pool, the branch and bound's progress
callback, and the MC bracket on a long cylinder (docs/cylinders.md, "Speed").

Oracles: the extremes of the distances from an axis computed in rationals for every point
(brute force), points constructed exactly at equal distances (ties), and the width about
the construction's axis.
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest

import reference
from reference.exact.points import PointSet
from reference.solvers.cylinder._common import distances, fit_axis
from reference.verifier.cylinder import _float_candidates, axis_extremes
from reference.verifier.cylinder_cells import (cell_angle, cell_coordinates, cell_corners,
                                               householder_frame, stereo_direction)


def brute_extremes(ps, C, A):
    """Every point's squared distance from the axis in rationals: (max, argmaxes, min,
    argmins)."""
    aa = sum(a * a for a in A)
    q = []
    for i in range(ps.n):
        P = ps.exact(i)
        Q = [P[m] - C[m] for m in range(3)]
        cr = (Q[1] * A[2] - Q[2] * A[1], Q[2] * A[0] - Q[0] * A[2], Q[0] * A[1] - Q[1] * A[0])
        q.append(sum(t * t for t in cr) / aa)
    M, m = max(q), min(q)
    return M, [i for i, t in enumerate(q) if t == M], m, [i for i, t in enumerate(q) if t == m]


def tied_points(offset, rng):
    """Points at exactly equal distances from the axis through ``offset`` along (1, 2, 2):
    (2, -2, 1) and (2, 1, -2) are perpendicular to it with length 3, so ``offset + t (1, 2,
    2) + a (2, -2, 1) + b (2, 1, -2)`` is at distance ``3 sqrt(a^2 + b^2)``; the outer ones
    at 15 (a, b in {(3, 4), (5, 0), (0, -5), (-4, 3)}), the inner at 6 ((0, 2), (2, 0)),
    the rest strictly between.  Small integers: every coordinate is an exact float."""
    ab = [(3, 4), (5, 0), (0, -5), (-4, 3), (0, 2), (2, 0)]
    ab += [(int(a), int(b)) for a, b in rng.integers(-3, 4, size=(40, 2))
           if 4 < a * a + b * b < 25]
    rows = []
    for k, (a, b) in enumerate(ab):
        t = int(rng.integers(-5, 6))
        rows.append([offset + t + 2 * a + 2 * b, offset + 2 * t - 2 * a + b,
                     offset + 2 * t + a - 2 * b])
    order = rng.permutation(len(rows))
    return np.array(rows, dtype=float)[order], order


@pytest.mark.parametrize("offset", [0.0, 1e6, -3e9])
def test_float_filter_keeps_every_tied_extreme(offset):
    rng = np.random.default_rng(7)
    P, order = tied_points(offset, rng)
    ps = PointSet(P)
    C = [Fraction(offset)] * 3
    A = [Fraction(1), Fraction(2), Fraction(2)]
    got = axis_extremes(ps, C, A)
    M, far, m, near = brute_extremes(ps, C, A)
    assert got == (M, far, m, near)
    assert M == 225 and m == 36 and len(far) == 4 and len(near) == 2
    top, bot = _float_candidates(ps, C, [a / 2 for a in A])  # the filter alone: a superset
    assert set(far) <= set(top.tolist()) and set(near) <= set(bot.tolist())


def test_float_filter_on_decimal_text_and_rational_claims():
    # decimal input (each float within half an ulp of its text) and an axis point and
    # direction that are not floats: the filter must still keep every extreme
    rng = np.random.default_rng(3)
    n = 300
    th, h = rng.uniform(0, 2 * np.pi, n), rng.uniform(0, 5, n)
    r = 2 + 1e-9 * rng.integers(0, 3, n)  # many near-ties, 1e-9 apart
    P = np.column_stack([r * np.cos(th) + 123.25, r * np.sin(th) - 7.5, h + 1e4])
    text = tuple(tuple(repr(float(x)) + "1" for x in row) for row in P)  # not floats
    ps = PointSet(np.array([[float(x) for x in row] for row in text]), text)
    assert not ps.exact_floats
    C = [Fraction(12325, 100) + Fraction(1, 3 * 10**12), Fraction(-15, 2), Fraction(0)]
    A = [Fraction(1, 7 * 10**10), Fraction(-1, 3 * 10**11), Fraction(1)]
    assert axis_extremes(ps, C, A) == brute_extremes(ps, C, A)


def _coordinates_by_the_definition(ps, cell, o):
    """The cell's exact coordinates straight from the rational frame (the definition the
    integer-denominator path of ``cell_coordinates`` must reproduce)."""
    f, k, i, j, X, Y, sub = cell
    u = stereo_direction(X, Y)
    ang = cell_angle(u, cell_corners(f, k, i, j))
    if ang is None:
        return None
    e1, e2 = householder_frame(u)
    pts = []
    for t in sub:
        r = [ps.exact(t)[m] - o[m] for m in range(3)]
        pts.append(tuple(sum(a * b for a, b in zip(r, e)) for e in (e1, e2, u)))
    return pts, ang[0], ang[1]


def test_cell_coordinates_are_the_rational_frame_exactly():
    # float input and decimal text, axis points that are floats, decimals and thirds,
    # directions from dyadic cells, arbitrary rationals and large exponents
    rng = np.random.default_rng(5)
    P = rng.normal(size=(12, 3)) * [3.0, 2.0, 7.0] + [1e6, -2.5, 0.125]
    text = tuple(tuple(repr(float(x)) + "3" for x in row) for row in P)
    sets = [PointSet(P), PointSet(np.array([[float(x) for x in r] for r in text]), text)]
    axes = [[Fraction(0)] * 3, [Fraction(10**6), Fraction(-5, 2), Fraction(1, 3)],
            [Fraction(float(x)) for x in P[4]]]
    dirs = [(Fraction(0), Fraction(0)), (Fraction(1, 3), Fraction(-2, 7)),
            (Fraction(5, 2**40), Fraction(-3, 2**41)), (Fraction(0.7), Fraction(-0.2)),
            (Fraction(-10**9 + 1, 10**9), Fraction(1, 10**15))]
    done = 0
    for ps in sets:
        for o in axes:
            for X, Y in dirs:
                for cell in [(2, 3, 4, 4, X, Y, list(range(12))),
                             (0, 1, 1, 0, X, Y, [0, 5, 11]), (2, 41, 2**40, 2**40, X, Y, [3])]:
                    want = _coordinates_by_the_definition(ps, cell, o)
                    assert cell_coordinates(ps, cell, o) == want
                    done += want is not None
    assert done >= 40


def test_fit_on_a_pool_matches_the_full_fit():
    # the pool path (pool 64 of 1,500 points) ends where the full fit does, and the
    # distances it returns are those about its axis
    rng = np.random.default_rng(11)
    n = 1500
    th, h = rng.uniform(0, 2 * np.pi, n), rng.uniform(0, 20, n)
    rr = 5 * (1 + 1e-4 * np.cos(3 * th))
    Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    P = np.column_stack([rr * np.cos(th), rr * np.sin(th), h]) @ Q.T + 40
    true_w = float(np.ptp(np.hypot(*(((P - 40) @ Q)[:, :2].T))))
    for method in ("MZ", "MC"):
        o, a, d, z = fit_axis(P, method, pool=64)
        o2, a2, d2, _ = fit_axis(P, method, pool=10**6)  # all the points
        d_check, _ = distances(P, o, a)
        assert np.array_equal(d, d_check)
        if method == "MZ":
            assert np.ptp(d) <= true_w * (1 + 1e-9)
            assert abs(np.ptp(d) - np.ptp(d2)) <= 1e-9 * true_w
        else:
            assert abs(d.max() - d2.max()) <= 1e-9 * 5


def test_progress_reports_a_shrinking_gap():
    rng = np.random.default_rng(5)
    n = 60
    th, h = rng.uniform(0, 2 * np.pi, n), rng.uniform(0, 3, n)
    rr = 1 + 1e-4 * np.cos(2 * th) + 2e-5 * rng.uniform(-1, 1, n)
    P = np.column_stack([rr * np.cos(th), rr * np.sin(th), h])
    calls = []
    res = reference.minimum_zone_cylinder(P, max_cells=120,
                                          progress=lambda *a: calls.append(a))
    assert len(calls) >= 3
    cells = [c[0] for c in calls]
    gaps = [c[3] - c[2] for c in calls]
    assert all(c[1] == 120 for c in calls) and all(c[3] == res.bounds[1] for c in calls)
    assert cells == sorted(cells) and cells[0] == 48 and cells[-1] <= 120
    assert all(g2 <= g1 for g1, g2 in zip(gaps, gaps[1:]))  # never grows
    assert gaps[-1] < gaps[0]                                # and shrinks
    assert res.bounds[0] <= res.bounds[1]


def test_mc_bracket_closes_on_a_long_cylinder():
    # bench/bench_cylinder.py's 1,000 points (radius 10, length 30, lobing 1e-4 of the
    # radius): the MC bracket stayed open at 9.46 (against 10.0005) with 400 cells when
    # the cells' subsets missed the cylinder's ends; the truth lies in it: the radius
    # about the construction's axis bounds it above
    rng = np.random.default_rng(0)
    n = 1000
    th, h = rng.uniform(0, 2 * np.pi, n), rng.uniform(0, 30, n)
    rr = 10 * (1 + 1e-4 * np.cos(3 * th) * np.cos(np.pi * h / 30) / 2)
    Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    P = np.column_stack([rr * np.cos(th), rr * np.sin(th), h]) @ Q.T + 100
    res = reference.minimum_circumscribed_cylinder(P, max_cells=400)
    lo, hi = res.bounds
    assert lo <= float(rr.max()) * (1 + 1e-12) and lo <= hi
    assert res.certified, res.verification.reason


def test_cli_bar_draws_cells_and_gap_on_a_terminal_only(capsys):
    # tolerance cylinder passes a bar factory to the brackets (tests/test_cli_elements.py
    # checks that a piped run writes nothing to stderr); forced on, it draws the cells
    import contextlib
    from tolerance.cli._element import _cells_progress, evaluate_element
    rng = np.random.default_rng(2)
    th, h = rng.uniform(0, 2 * np.pi, 40), rng.uniform(0, 2, 40)
    P = np.column_stack([np.cos(th), np.sin(th), h]) * (1 + 1e-4 * rng.uniform(size=(40, 1)))
    seen = []

    @contextlib.contextmanager
    def bars(name):
        seen.append(name)
        with _cells_progress(name, 60, enabled=True) as cb:
            yield cb

    res = evaluate_element("cylinder", P, max_cells=60, progress=bars)
    assert seen[:2] == ["MZ", "MC"] and {"LS", "MZ", "MC"} <= set(res)
    err = capsys.readouterr().err
    assert "MZ cells" in err and "MC cells" in err and "gap" in err
    with _cells_progress("MZ", 60) as cb:  # stderr is not a terminal here: no bar
        assert cb is None


def test_zone_2d_matches_an_exact_brute_force():
    """The solver's float 2-D zone (squared distances, one root a candidate) against every
    candidate's width in rationals (50-digit roots): the same least width to 1e-14 of the
    radius on ring-like subsets, as the cells' estimates need."""
    from decimal import Decimal, localcontext
    from itertools import combinations
    from reference.solvers.cylinder._exchange import _zone_2d
    from reference.verifier.circle_geometry import exact_candidate_centre

    def root(q):
        with localcontext() as ctx:
            ctx.prec = 50
            return Decimal(q.numerator) / Decimal(q.denominator)

    rng = np.random.default_rng(4)
    for rel in (1e-3, 1e-6):
        for _ in range(4):
            s = int(rng.integers(5, 8))
            th = rng.uniform(0, 2 * np.pi, s)
            r = 10 * (1 + rel * rng.uniform(size=s))
            Q = np.column_stack([r * np.cos(th) + 0.01, r * np.sin(th) - 0.003])
            pts = [(Fraction(a), Fraction(b)) for a, b in Q]
            best = None
            ids = [c for c in combinations(range(s), 3)] + [
                (a, b, c, d) for a, b, c, d in combinations(range(s), 4)] + [
                (a, c, b, d) for a, b, c, d in combinations(range(s), 4)] + [
                (a, d, b, c) for a, b, c, d in combinations(range(s), 4)]
            for cand in ids:
                C = exact_candidate_centre(pts, list(cand))
                if C is None:
                    continue
                d = [root((p[0] - C[0]) ** 2 + (p[1] - C[1]) ** 2).sqrt() for p in pts]
                w = float(max(d) - min(d))
                best = w if best is None else min(best, w)
            (w, _), = _zone_2d(Q)[0]
            assert abs(w - best) <= 1e-14 * 10


def test_displacement_bound_in_directed_floats_bounds_the_exact_one():
    """``project_cell``'s ``eps`` (directed float arithmetic) is at least the exact
    ``max_i |z_i| sin_hi + |w_i| omc_hi`` and within 1e-12 of it, on cells from wide to
    deep, for float and decimal input far from the origin."""
    from reference.exact.numbers import sqrt_bounds
    from reference.verifier.cylinder_cells import project_cell
    rng = np.random.default_rng(9)
    P = rng.normal(size=(10, 3)) * [10.0, 10.0, 30.0] + [1e6, -3e4, 7.0]
    text = tuple(tuple(repr(float(x)) + "7" for x in row) for row in P)
    o = [Fraction(10**6), Fraction(-3 * 10**4), Fraction(7)]
    for ps in (PointSet(P), PointSet(np.array([[float(x) for x in r] for r in text]), text)):
        for k, X, Y in ((2, Fraction(0), Fraction(0)), (9, Fraction(1, 1000), Fraction(0)),
                        (30, Fraction(3, 2**31), Fraction(-1, 2**30))):
            side = 1 << (k - 1)
            cell = (2, k, side, side, X, Y, list(range(10)))
            pts, sin_hi, omc_hi = cell_coordinates(ps, cell, o)
            exact_lo = max(abs(z) * sin_hi + sqrt_bounds(x * x + y * y)[0] * omc_hi
                           for x, y, z in pts)
            _, eps = project_cell(ps, cell, o)
            assert eps >= exact_lo and eps <= exact_lo * (1 + Fraction(1, 10**12))
