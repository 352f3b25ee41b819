"""Outward rounding of :mod:`reference.exact.interval` against exact rationals.

Every operation's interval must enclose the exact result (``fractions.Fraction`` of the
float endpoints) for every input, including zeros of either sign, subnormals, values near
the largest float and infinities; the widening must never be narrower than the one
``numpy.nextafter`` step it replaced, and at most two such steps.
"""

from __future__ import annotations

from fractions import Fraction
import math
import sys

import numpy as np
import pytest
from hypothesis import example, given, strategies as st

from reference.exact import interval
from reference.exact.interval import _dn, _up, Interval

MAX = sys.float_info.max
SUB = 5e-324  # the smallest subnormal
EDGE = [0.0, -0.0, SUB, -SUB, 2.0 ** -1022, -(2.0 ** -1022), 2.0 ** -1022 - SUB,
        2.0 ** -970, 2.0 ** -969 * 1.5, 1.0, -1.0, 1.5, 2.0 ** 52, 2.0 ** 53 - 1,
        MAX, -MAX, MAX / 2, 1.7e308, -1.7e308, 1e-310, -3e-320, 0.1, -0.7]

finite = st.floats(allow_nan=False, allow_infinity=False)
anyf = st.floats(allow_nan=True, allow_infinity=True)


@pytest.fixture(scope="module", autouse=True, params=["arithmetic", "nextafter"])
def widening(request):
    """Every test twice: all arrays through the arithmetic widening, then all through the
    one-nextafter-step path (the module picks by size; both must enclose)."""
    saved = interval._SMALL
    interval._SMALL = -1 if request.param == "arithmetic" else 1 << 62
    yield request.param
    interval._SMALL = saved


def _lo_ok(lo: float, exact) -> bool:
    """``lo`` is a valid lower bound of the exact real ``exact`` (``None``: unbounded)."""
    return lo == -math.inf if exact is None else (lo == -math.inf or Fraction(lo) <= exact)


def _hi_ok(hi: float, exact) -> bool:
    return hi == math.inf if exact is None else (hi == math.inf or Fraction(hi) >= exact)


def _check(iv: Interval, exact):
    lo, hi = float(iv.lo), float(iv.hi)
    assert not (math.isnan(lo) or math.isnan(hi))
    assert _lo_ok(lo, exact) and _hi_ok(hi, exact), (lo, hi, exact)


def _next(x, d):
    with np.errstate(over="ignore"):
        return np.nextafter(x, d)


def test_widening_never_narrower_than_nextafter_on_the_edges():
    x = np.array(EDGE + [math.inf, -math.inf])
    up, dn = _up(x), _dn(x)
    assert np.all(up >= _next(x, math.inf))
    assert np.all(dn <= _next(x, -math.inf))
    # infinities: +inf as a lower endpoint (an overflow) steps back to the largest float,
    # -inf as an upper one to minus it, as nextafter did; the others stay infinite
    assert float(_dn(math.inf)) == MAX and float(_up(-math.inf)) == -MAX
    assert float(_up(math.inf)) == math.inf and float(_dn(-math.inf)) == -math.inf
    assert float(_up(math.nan)) == math.inf and float(_dn(math.nan)) == -math.inf
    # at most two nextafter steps, subnormals included
    for v in EDGE:
        if abs(v) < MAX / 2:
            assert float(_up(v)) <= _next(_next(v, math.inf), math.inf)
            assert float(_dn(v)) >= _next(_next(v, -math.inf), -math.inf)


@given(anyf)
@example(2.0 ** -1022)
@example(-(2.0 ** 53))
@example(MAX)
@example(-MAX)
@example(-0.0)
@example(1.9 * 2.0 ** -1022)  # |x| 2**-52 rounds up to 2 ulp in the subnormal range
@example(-(2.0 ** 60) * (1 - 2.0 ** -53))
@example(-(2.0 ** 60) * (1 + 2.0 ** -52))
@example(2.0 ** 60 * (1 - 2.0 ** -53))
def test_widening_brackets_nextafter(x):
    up, dn = float(_up(x)), float(_dn(x))
    if math.isnan(x):
        assert up == math.inf and dn == -math.inf
        return
    assert up >= _next(x, math.inf) and dn <= _next(x, -math.inf)
    if math.isfinite(x) and abs(x) <= MAX / 4:
        assert up <= _next(_next(x, math.inf), math.inf)
        assert dn >= _next(_next(x, -math.inf), -math.inf)


def _exact(x):
    return Fraction(x) if math.isfinite(x) else None


@given(finite, finite)
@example(MAX, MAX)
@example(-MAX, -1.7e308)
@example(SUB, -0.0)
@example(2.0 ** -1022, -(2.0 ** -1022) + SUB)
@example(1e308, 1e308)
@example(0.1, 0.2)
def test_sum_and_difference_enclose_the_exact_value(a, b):
    A, B = Interval(a), Interval(b)
    _check(A + B, Fraction(a) + Fraction(b))
    _check(A - B, Fraction(a) - Fraction(b))


@given(finite, finite)
@example(SUB, SUB)
@example(SUB, 0.5)
@example(1e-160, 1e-160)
@example(MAX, 2.0)
@example(-MAX, MAX)
@example(3e-308, 0.9999999999999999)
@example(-0.0, 5.0)
def test_product_and_square_enclose_the_exact_value(a, b):
    _check(Interval(a) * Interval(b), Fraction(a) * Fraction(b))
    sq = Interval(a).square()
    _check(sq, Fraction(a) ** 2)
    assert float(sq.lo) >= 0.0


@given(finite, finite)
@example(1.0, 3.0)
@example(SUB, 3.0)
@example(MAX, 0.5)
@example(1.0, SUB)
@example(-7.0, 0.0)
@example(0.0, -0.0)
def test_quotient_encloses_the_exact_value(a, b):
    q = Interval(a) / Interval(b)
    _check(q, None if b == 0 else Fraction(a) / Fraction(b))


@given(st.floats(min_value=0.0, allow_infinity=False, allow_nan=False))
@example(SUB)
@example(2.0)
@example(MAX)
@example(2.0 ** -1022)
def test_square_root_encloses_the_exact_value(a):
    r = Interval(a).sqrt()
    lo, hi = float(r.lo), float(r.hi)
    assert 0.0 <= lo and (Fraction(lo) ** 2 <= Fraction(a))
    assert hi == math.inf or Fraction(hi) ** 2 >= Fraction(a)


@given(finite, finite, finite, finite)
@example(-1.0, 2.0, -3.0, 0.5)
@example(-MAX, MAX, 2.0, 3.0)
@example(SUB, 2 * SUB, -SUB, SUB)
def test_intervals_enclose_every_corner(a, b, c, d):
    """Wide operands: the result holds the operation at every pair of corners (the
    extremes of ``+ - * /`` over a box are at corners)."""
    A = Interval(min(a, b), max(a, b))
    B = Interval(min(c, d), max(c, d))
    for x in (a, b):
        for y in (c, d):
            X, Y = Fraction(x), Fraction(y)
            for iv, val in ((A + B, X + Y), (A - B, X - Y), (A * B, X * Y),
                            (A / B, X / Y if not (min(c, d) <= 0 <= max(c, d)) else None)):
                lo, hi = float(iv.lo), float(iv.hi)
                assert _lo_ok(lo, val) and _hi_ok(hi, val)


def test_infinities_and_nan_give_the_whole_line_not_a_wrong_bound():
    inf = math.inf
    z = Interval(0.0) * Interval(inf)  # 0 * inf: NaN -> the whole line
    assert float(z.lo) == -inf and float(z.hi) == inf
    q = Interval(inf) / Interval(inf)
    assert float(q.lo) == -inf and float(q.hi) == inf
    d = Interval(inf) - Interval(inf)
    assert float(d.lo) == -inf and float(d.hi) == inf
    # a sum that overflows: the lower bound is the largest float, the upper +inf
    s = Interval(MAX) + Interval(MAX)
    assert float(s.lo) == MAX and float(s.hi) == inf
    n = Interval(-MAX) - Interval(MAX)
    assert float(n.lo) == -inf and float(n.hi) == -MAX
    # an interval straddling zero divides into the whole line
    w = Interval(1.0) / Interval(-1.0, 1.0)
    assert float(w.lo) == -inf and float(w.hi) == inf


def test_widths_against_nextafter_on_arrays():
    """The width of one rounding on arrays over the whole exponent range: never below the
    nextafter widening, at most twice it (subnormal results included)."""
    rng = np.random.default_rng(3)
    x = rng.normal(size=2000) * 10.0 ** rng.integers(-300, 300, 2000)
    y = rng.normal(size=2000)
    X, Y = Interval(x), Interval(y)
    with np.errstate(over="ignore", under="ignore"):
        cases = ((X * Y, x * y), (X + Y, x + y), (X / Y, x / y), (X.sqrt(), np.sqrt(np.abs(x))))
    for iv, f in cases[:3] + ((Interval(np.abs(x)).sqrt(), cases[3][1]),):
        fin = np.isfinite(f)
        w_new = (iv.hi - iv.lo)[fin]
        w_old = (np.nextafter(f, np.inf) - np.nextafter(f, -np.inf))[fin]
        assert fin.sum() > 1000
        assert np.all(w_new >= w_old) and np.all(w_new <= 2 * w_old)


@pytest.mark.parametrize("shape", [(), (3,), (2, 3)])
def test_shapes_are_kept(shape):
    a = np.full(shape, 0.1)
    iv = Interval(a) * Interval(a) + Interval(a)
    assert iv.lo.shape == shape and iv.hi.shape == shape
    assert np.all(iv.lo < 0.1 * 0.1 + 0.1) and np.all(iv.hi > 0.1 * 0.1 + 0.1)


# ---------------------------------------------------------------- the circle kernels' pieces

def _centres_row_by_row(X, Y, tri, p2):
    """Candidate centres by the formulas of ``candidate_centres`` on each row's own points
    (no shared pairs): the definition the pair-sharing code must reproduce."""
    out_x, out_y = [], []
    if len(tri):
        ax, ay = X[tri[:, 0]], Y[tri[:, 0]]
        bx, by = X[tri[:, 1]] - ax, Y[tri[:, 1]] - ay
        cx, cy = X[tri[:, 2]] - ax, Y[tri[:, 2]] - ay
        b2, c2 = bx.square() + by.square(), cx.square() + cy.square()
        d = (bx * cy - by * cx) * 2.0
        out_x.append(ax + (cy * b2 - by * c2) / d)
        out_y.append(ay + (bx * c2 - cx * b2) / d)
    if len(p2):
        def bis(i, j):
            rhs = (X[j].square() + Y[j].square() - X[i].square() - Y[i].square()) * 0.5
            return X[j] - X[i], Y[j] - Y[i], rhs
        a1, b1, c1 = bis(p2[:, 0], p2[:, 1])
        a2, b2, c2 = bis(p2[:, 2], p2[:, 3])
        det = a1 * b2 - a2 * b1
        out_x.append((c1 * b2 - c2 * b1) / det)
        out_y.append((a1 * c2 - a2 * c1) / det)
    cat = lambda ps: Interval(np.concatenate([p.lo for p in ps]), np.concatenate([p.hi for p in ps]))
    return cat(out_x), cat(out_y)


def _subsets():
    rng = np.random.default_rng(8)
    for s in (4, 5, 9, 11):
        for kind in range(4):
            x = rng.normal(size=s) * 10.0 ** rng.integers(-4, 5)
            y = rng.normal(size=s) * 10.0 ** rng.integers(-4, 5)
            if kind == 1:
                x[2], y[2] = x[0], y[0]          # a repeated point
            elif kind == 2:
                y = 3 * x - 1                    # collinear: unbounded centres
            elif kind == 3:
                x, y = x * 1e-310, y * 1e150     # subnormal and huge coordinates
            yield (Interval(np.nextafter(x, -np.inf), np.nextafter(x, np.inf)),
                   Interval(np.nextafter(y, -np.inf), np.nextafter(y, np.inf)))


def _same(a, b):
    return np.array_equal(a, b, equal_nan=True)


def test_shared_pair_candidates_are_the_row_by_row_intervals():
    from reference.verifier import circle_geometry as cg
    for X, Y in _subsets():
        tri, p2 = cg.mzc_candidate_ids(X.lo.size)
        with np.errstate(all="ignore"):
            want = _centres_row_by_row(X, Y, tri, p2)
            got = cg.candidate_centres(X, Y, tri, p2)
        for w, g in zip(want, got):
            assert _same(w.lo, g.lo) and _same(w.hi, g.hi)
        # a pair listed (j, i): the exact negation, still an enclosure of each centre
        flip = p2[:, [1, 0, 3, 2]]
        with np.errstate(all="ignore"):
            w2 = _centres_row_by_row(X, Y, tri[:0], flip)
            g2 = cg.candidate_centres(X, Y, tri[:0], flip)
        for w, g in zip(w2, g2):
            fin = np.isfinite(w.lo) & np.isfinite(w.hi)
            assert np.all((g.lo[fin] <= w.hi[fin]) & (g.hi[fin] >= w.lo[fin]))


def test_width_bounds_root_the_extremes_to_the_same_floats():
    from reference.verifier import circle_geometry as cg
    for X, Y in _subsets():
        tri, p2 = cg.mzc_candidate_ids(X.lo.size)
        with np.errstate(all="ignore"):
            CX, CY = cg.candidate_centres(X, Y, tri, p2)
            d = cg._dist2_intervals(CX, CY, X, Y).sqrt()  # per-point roots
            lo, hi = cg.width_bounds(CX, CY, X, Y)
            n_lo, n_hi = cg.nearest_bounds(CX, CY, X, Y)
            w_lo = np.nextafter(d.lo.max(axis=1) - d.hi.min(axis=1), -np.inf)
            w_hi = np.nextafter(d.hi.max(axis=1) - d.lo.min(axis=1), np.inf)
        ok = ~cg._unbounded(CX, CY) & ~np.isnan(w_lo) & ~np.isnan(w_hi)
        assert _same(lo[ok], w_lo[ok]) and _same(hi[ok], w_hi[ok])
        assert _same(n_lo[ok], d.lo.min(axis=1)[ok]) and _same(n_hi[ok], d.hi.min(axis=1)[ok])
