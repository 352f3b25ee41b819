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

from reference.exact.interval import _dn, _up, Interval

MAX = sys.float_info.max
SUB = 5e-324  # the smallest subnormal
EDGE = [0.0, -0.0, SUB, -SUB, 2.0 ** -1022, -(2.0 ** -1022), 2.0 ** -1022 - SUB,
        2.0 ** -970, 2.0 ** -969 * 1.5, 1.0, -1.0, 1.5, 2.0 ** 52, 2.0 ** 53 - 1,
        MAX, -MAX, MAX / 2, 1.7e308, -1.7e308, 1e-310, -3e-320, 0.1, -0.7]

finite = st.floats(allow_nan=False, allow_infinity=False)
anyf = st.floats(allow_nan=True, allow_infinity=True)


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
