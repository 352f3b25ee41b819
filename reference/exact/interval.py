"""Vectorised interval arithmetic with outward rounding (numpy, float64).

Every operation computes the float result ``y`` of the endpoints (IEEE 754 binary64, round
to nearest, gradual underflow: numpy's default) and widens it outward by
``w = max(fl(|y| * 2**-52), 2**-1074)`` (:func:`_up`, :func:`_dn`); the true result of the
operation on any reals inside the operand intervals therefore lies inside the returned
interval.  NaN endpoints (from ``0 * inf`` and the like) are widened to infinities, so an
interval is never *narrower* than the truth: at worst it is useless, never wrong.

**Why the widening is outward.**  Let ``z`` be the exact result and ``y = fl(z)`` its
round-to-nearest float, finite, and ``y+ = nextafter(y, +inf)``.  Round to nearest puts
``z`` between the midpoints of ``y`` and its neighbours, so ``z < y+``; hence any float
``>= y+`` is an upper bound of ``z``.  Claim: ``fl(y + w) >= y+``.  Let ``g = y+ - y > 0`` (the
gap above ``y``) and ``2**e <= |y| < 2**(e+1)``:

* ``|y| >= 2**-1022`` (normal ``y``): ``g <= 2**(e-52)`` (the spacing of the floats of
  ``|y|``'s binade, or half of it just below a power of two when ``y < 0``).  ``2**(e-52)``
  is a float (``e - 52 >= -1074``) and ``|y| 2**-52 >= 2**(e-52)``, so by the monotonicity
  of rounding ``fl(|y| 2**-52) >= 2**(e-52)`` (also when the product underflows): ``w >= g``;
* ``|y| < 2**-1022`` (zero, either sign, or subnormal): ``g = 2**-1074 <= w``.

Then ``y + w >= y + g = y+``, a float, so ``fl(y + w) >= y+`` (rounding is monotone).  The
same with signs flipped gives ``fl(y - w) <= nextafter(y, -inf)``.  The interval is
therefore never narrower than one :func:`numpy.nextafter` step (the former widening); it is
at most about two of them on each side (``w <= 2 ulp(y)`` for normal ``y``, since ``|y|
2**-52 < 2 ulp(y)``, a float; ``w = 2**-1074``, one step, for subnormal ``y``;
``tests/test_interval.py`` checks two steps at binade edges and on random floats).  It
costs a few plain vector operations instead of ``nextafter``, several times slower per
element (small arrays, where the number of numpy calls is what costs, still take one
``nextafter`` step).  Like the former widening it assumes IEEE arithmetic with gradual
underflow, numpy's default; a flush-to-zero mode set by some other library would break
both.

**Range.**  A finite ``y`` whose widened value overflows gives ``+-inf``: an upper bound
``+inf`` (lower ``-inf``) is always valid.  ``y = +inf`` as a lower endpoint means the float
operation overflowed (``z`` exceeds the largest float): the lower bound becomes the largest
finite float, as ``nextafter(inf, -inf)`` did; ``y = -inf`` as an upper endpoint likewise
becomes ``-max``; ``y = +inf`` as an upper endpoint stays ``+inf`` (``-inf`` as a lower one).
``y = nan`` gives ``-inf`` (lower) and ``+inf`` (upper).
"""

from __future__ import annotations

import math

import numpy as np


_NEG = -np.inf


_POS = np.inf


#: the relative part of the widening (see the module docstring)
_REL = 2.0 ** -52


#: the absolute part: the smallest subnormal float
_ABS = 2.0 ** -1074


#: the largest finite float
_MAX = float(np.finfo(np.float64).max)


#: arrays up to this size are widened by one nextafter step (three numpy calls; the
#: arithmetic widening takes five but is several times cheaper per element)
_SMALL = 384


def _widen(x, sign: float):
    """``fl(x + sign * w)`` with ``w = max(fl(|x| 2**-52), 2**-1074)``, then the overflow
    and NaN rules of the module docstring (a new array; 0-d for a scalar).  Call it inside
    ``numpy.errstate(over="ignore", invalid="ignore")``: ``x + w`` may overflow, which is
    the intended ``+-inf``.

    For finite ``x`` the result is never NaN (``x`` and ``w`` are finite), and an overflow
    is already the right infinity; a NaN result comes only from a NaN ``x`` or from ``x =
    -sign * inf`` (``inf - inf``), so one reduction (the sum is NaN if any term is, and
    sometimes when none is: then the fix below changes nothing) decides whether the rules
    for those need applying.  Vector operations only: numpy's per-call cost dominates the
    small arrays of the verifiers, so the common path is five calls.  Arrays of at most
    :data:`_SMALL` elements take one :func:`numpy.nextafter` step instead (fewer calls,
    which is what costs there; the same guarantee, the bound ``nextafter`` itself)."""
    x = np.asarray(x, dtype=np.float64)
    if x.size <= _SMALL:
        r = np.nextafter(x, sign * _POS)
        return np.where(np.isnan(r), sign * _POS, r)
    w = np.abs(x)
    if w.ndim == 0:
        w = np.array(w)
    w *= _REL
    np.maximum(w, _ABS, out=w)
    if sign > 0:
        np.add(x, w, out=w)
    else:
        np.subtract(x, w, out=w)
    if math.isnan(w.sum()):
        bad = np.isnan(w)
        # x = -sign * inf (an overflow the other way): the largest finite float towards
        # x's side, as nextafter(inf, -inf) gives; x = NaN: the infinity of the side
        w[bad] = np.where(np.isnan(x[bad]), sign * _POS, -sign * _MAX)
    return w


def _dn(x):
    """A float ``<= nextafter(x, -inf)`` for every float ``x`` (module docstring): a lower
    bound of any real whose round-to-nearest float is ``x``; ``-inf`` for NaN.

    Examples
    --------
    >>> float(_dn(1.0)) <= float(np.nextafter(1.0, -np.inf)), float(_dn(np.inf))
    (True, 1.7976931348623157e+308)
    """
    with np.errstate(over="ignore", invalid="ignore"):
        return _widen(x, -1.0)


def _up(x):
    """A float ``>= nextafter(x, +inf)`` for every float ``x`` (module docstring): an upper
    bound of any real whose round-to-nearest float is ``x``; ``+inf`` for NaN.

    Examples
    --------
    >>> float(_up(-0.0)) > 0, float(_up(np.nan)), float(_up(-np.inf))
    (True, inf, -1.7976931348623157e+308)
    """
    with np.errstate(over="ignore", invalid="ignore"):
        return _widen(x, 1.0)


class Interval:
    """Arrays of closed intervals ``[lo, hi]``.

    Examples
    --------
    >>> from fractions import Fraction
    >>> s = Interval(0.1) + Interval(0.2)
    >>> bool(s.lo[()] < 0.30000000000000004 < s.hi[()])
    True
    >>> third = Interval(1.0) / Interval(3.0)
    >>> bool(Fraction(third.lo[()]) < Fraction(1, 3) < Fraction(third.hi[()]))
    True
    """

    __slots__ = ("lo", "hi")

    def __init__(self, lo, hi=None):
        self.lo = np.asarray(lo, dtype=np.float64)
        self.hi = self.lo if hi is None else np.asarray(hi, dtype=np.float64)

    @classmethod
    def around(cls, x, err):
        """The interval ``[x - err, x + err]``, rounded outward."""
        x = np.asarray(x, dtype=np.float64)
        with np.errstate(over="ignore", invalid="ignore"):
            return cls(_widen(x - err, -1.0), _widen(x + err, 1.0))

    @classmethod
    def of_floats(cls, x, inexact: bool):
        """Exact floats (``inexact=False``) or the nearest floats of exact decimals, which lie
        within half an ulp: then ``[nextafter down, nextafter up]`` encloses the decimal."""
        x = np.asarray(x, dtype=np.float64)
        if not inexact:
            return cls(x, x)
        return cls(np.nextafter(x, _NEG), np.nextafter(x, _POS))

    def __getitem__(self, idx):
        return Interval(self.lo[idx], self.hi[idx])

    # an overflow gives +-inf; _dn/_up then step back to the largest float where that is
    # a bound (a lower bound of a sum that overflowed upwards), else keep the infinity
    def __add__(self, o):
        o = _as_iv(o)
        with np.errstate(over="ignore", invalid="ignore"):
            return Interval(_widen(self.lo + o.lo, -1.0), _widen(self.hi + o.hi, 1.0))

    def __sub__(self, o):
        o = _as_iv(o)
        with np.errstate(over="ignore", invalid="ignore"):
            return Interval(_widen(self.lo - o.hi, -1.0), _widen(self.hi - o.lo, 1.0))

    def __neg__(self):
        return Interval(-self.hi, -self.lo)

    def __mul__(self, o):
        # numpy.minimum / maximum propagate NaN (0 * inf), which _dn / _up turn into -inf /
        # +inf: a NaN product gives the whole line
        o = _as_iv(o)
        with np.errstate(invalid="ignore", over="ignore"):
            p1, p2 = self.lo * o.lo, self.lo * o.hi
            p3, p4 = self.hi * o.lo, self.hi * o.hi
            lo = np.minimum(np.minimum(p1, p2), np.minimum(p3, p4))
            hi = np.maximum(np.maximum(p1, p2), np.maximum(p3, p4))
            return Interval(_widen(lo, -1.0), _widen(hi, 1.0))

    def square(self):
        with np.errstate(over="ignore", invalid="ignore"):
            a, b = self.lo * self.lo, self.hi * self.hi
            lo = np.where((self.lo <= 0) & (self.hi >= 0), 0.0, np.minimum(a, b))
            hi = np.maximum(a, b)
            return Interval(np.maximum(_widen(lo, -1.0), 0.0), _widen(hi, 1.0))

    def __truediv__(self, o):
        o = _as_iv(o)
        zero = (o.lo <= 0) & (o.hi >= 0)
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
            q1, q2 = self.lo / o.lo, self.lo / o.hi
            q3, q4 = self.hi / o.lo, self.hi / o.hi
            lo = np.minimum(np.minimum(q1, q2), np.minimum(q3, q4))
            hi = np.maximum(np.maximum(q1, q2), np.maximum(q3, q4))
            # a NaN quotient (inf / inf, 0 / 0) becomes -inf / +inf in _widen
            return Interval(np.where(zero, _NEG, _widen(lo, -1.0)),
                            np.where(zero, _POS, _widen(hi, 1.0)))

    def sqrt(self):
        with np.errstate(over="ignore", invalid="ignore"):
            lo = np.sqrt(np.maximum(self.lo, 0.0))
            hi = np.sqrt(np.maximum(self.hi, 0.0))
            return Interval(np.maximum(_widen(lo, -1.0), 0.0), _widen(hi, 1.0))

    @property
    def mid(self):
        with np.errstate(invalid="ignore"):
            return 0.5 * self.lo + 0.5 * self.hi

    @property
    def width(self):
        return self.hi - self.lo


def _as_iv(o) -> Interval:
    return o if isinstance(o, Interval) else Interval(o, o)
