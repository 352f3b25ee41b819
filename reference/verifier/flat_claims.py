"""Reading and comparing the numbers of line and plane certificates.

Claims are exact rationals (floats, integers, ``"p/q"`` or decimal text, with limits on
their length and exponent), index lists are checked against the data, and a claimed float
is compared with the exact value it stands for (relative closeness, square roots to
2**-120, directions parallel within a stated tolerance).
"""

from __future__ import annotations

from decimal import Decimal
from fractions import Fraction
import math
import re

from reference._errors import CertificateFormatError


# ------------------------------------------------------------ certificate numbers

#: longest text accepted for one exact number in a certificate
MAX_NUMBER_TEXT = 4096


_RATIONAL = re.compile(r"[+-]?[0-9]+(/[0-9]+)?")


_DECIMAL = re.compile(r"[+-]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]{1,3})?")


_FLOAT_MAX = Fraction(2**1024 - 2**971)  # the largest finite float, exactly


def claim_number(x, what: str) -> Fraction:
    """The exact value of a number in a certificate.

    A float or an int stands for its exact value; a string holds an exact rational
    ``"p/q"`` or a decimal (``"-1.25e3"``), so that a claim can state a value no float
    represents.  Anything else, NaN, infinity, a boolean, a magnitude beyond the float range
    or a string longer than :data:`MAX_NUMBER_TEXT` raises :class:`CertificateFormatError`
    (never ``OverflowError``).

    Examples
    --------
    >>> claim_number(0.5, "w"), claim_number("1/3", "w"), claim_number("-2.5e1", "w")
    (Fraction(1, 2), Fraction(1, 3), Fraction(-25, 1))
    >>> try:
    ...     claim_number(10**400, "width")
    ... except CertificateFormatError as exc:
    ...     print(exc)
    certificate width must be a number within the float range; got an integer of 401 digits
    """
    if isinstance(x, bool) or not isinstance(x, (int, float, str)):
        raise CertificateFormatError(f"certificate {what} must be a number; got {x!r:.60}")
    if isinstance(x, int):
        if abs(x) > _FLOAT_MAX:
            raise CertificateFormatError(
                f"certificate {what} must be a number within the float range; got an "
                f"integer of {len(str(abs(x)))} digits")
        return Fraction(x)
    if isinstance(x, float):
        if not math.isfinite(x):
            raise CertificateFormatError(f"certificate {what} must be a finite number; "
                                         f"got {x!r}")
        return Fraction(x)
    t = x.strip()
    if len(t) > MAX_NUMBER_TEXT:
        raise CertificateFormatError(f"certificate {what}: a number of {len(t)} characters "
                                     f"is longer than the limit of {MAX_NUMBER_TEXT}")
    if _RATIONAL.fullmatch(t):
        num, _, den = t.partition("/")
        if den and int(den) == 0:
            raise CertificateFormatError(f"certificate {what}: zero denominator in {t[:40]!r}")
        q = Fraction(int(num), int(den) if den else 1)
    elif _DECIMAL.fullmatch(t):
        q = Fraction(Decimal(t))
    else:
        raise CertificateFormatError(f"certificate {what} must be a number or a string "
                                     f"'p/q' or a decimal; got {t[:40]!r}")
    if abs(q) > _FLOAT_MAX:  # beyond it float() overflows (1.7976931348623159e308 too)
        raise CertificateFormatError(f"certificate {what} must be a number within the float "
                                     f"range; got {t[:40]!r}")
    return q


def claim_numbers(seq, n: int, what: str) -> list[Fraction]:
    """``n`` exact numbers (see :func:`claim_number`) from a certificate list."""
    if isinstance(seq, (str, bytes)) or not isinstance(seq, (list, tuple)):
        raise CertificateFormatError(f"certificate {what} must be a list of {n} numbers; "
                                     f"got {type(seq).__name__}")
    if len(seq) != n:
        raise CertificateFormatError(f"certificate {what} must have {n} components; "
                                     f"got {len(seq)}")
    return [claim_number(x, f"{what}[{j}]") for j, x in enumerate(seq)]


# ------------------------------------------------------------------ scaling helpers

def pow2_normalise(N):
    """``(N * 2**k, 2**k)`` (exact) with the largest ``|component|`` in ``[1, 2)``; a
    zone ``lo <= N.x <= hi`` is the zone ``lo 2**k <= (2**k N).x <= hi 2**k``.  Float
    images of the scaled vector neither overflow nor underflow."""
    m = max((abs(c) for c in N), default=Fraction(0))
    if m == 0:
        return tuple(N), Fraction(1)
    e = _floor_log2(m)
    s = Fraction(1, 2**e) if e >= 0 else Fraction(2**-e)
    return tuple(c * s for c in N), s


def _floor_log2(q: Fraction) -> int:
    """``floor(log2(q))`` for a rational ``q > 0`` (exact)."""
    e = q.numerator.bit_length() - q.denominator.bit_length()
    if Fraction(2) ** e > q:
        e -= 1
    elif Fraction(2) ** (e + 1) <= q:
        e += 1
    return e


def pow2_scale_float(m: float) -> float:
    """The power of two ``2**-k`` that maps ``m > 0`` into ``[1, 2)`` (1 for ``m == 0``)."""
    if not m > 0:
        return 1.0
    return math.ldexp(1.0, -(math.frexp(m)[1] - 1))


# ------------------------------------------------------------ square roots, relative

_ROOT_BITS = 120


def sqrt_bounds(q: Fraction) -> tuple[Fraction, Fraction]:
    """Rational ``lo <= sqrt(q) <= hi`` with ``hi - lo`` about ``2**-119 sqrt(q)``
    (``q >= 0``): *relative* precision, so that widths of 1e-140 keep every digit.

    Examples
    --------
    >>> sqrt_bounds(Fraction(25))
    (Fraction(5, 1), Fraction(5, 1))
    >>> q = Fraction(2, 10**300)
    >>> lo, hi = sqrt_bounds(q); lo < hi and lo * lo < q < hi * hi and hi - lo < 1e-185
    True
    """
    if q < 0:
        raise ValueError("sqrt of a negative number")
    if q == 0:
        return Fraction(0), Fraction(0)
    e = _floor_log2(q)
    k = (2 * _ROOT_BITS - e) // 2          # q 4**k in [2**(2 bits - 1), 2**(2 bits + 2))
    num, den = q.numerator, q.denominator
    if k >= 0:
        num <<= 2 * k
    else:
        den <<= -2 * k
    lo_n = math.isqrt(num // den)
    ceil_n = -((-num) // den)
    hi_n = math.isqrt(ceil_n)
    if hi_n * hi_n < ceil_n:
        hi_n += 1
    s = Fraction(1, 2**k) if k >= 0 else Fraction(2**-k)
    return lo_n * s, hi_n * s


def exact_dot(N, X) -> Fraction:
    s = Fraction(0)
    for a, b in zip(N, X):
        s += a * b
    return s


def parallel_within(n, N, tol: float) -> bool:
    """Exact test: the angle between the exact vector ``n`` and ``+-N`` has
    ``sin^2 <= tol^2``  (``|n|^2 |N|^2 - (n . N)^2 <= tol^2 |n|^2 |N|^2``)."""
    n = [Fraction(x) for x in n]
    nn = sum(x * x for x in n)
    NN = sum(x * x for x in N)
    if nn == 0 or NN == 0:
        return False
    d = exact_dot(n, N)
    t2 = Fraction(tol) ** 2
    return nn * NN - d * d <= t2 * nn * NN


def close_rel(claimed, exact: Fraction, rel: float, absolute: Fraction = Fraction(0)) -> bool:
    """``|claimed - exact| <= rel |exact| + absolute`` exactly."""
    return abs(Fraction(claimed) - exact) <= Fraction(rel) * abs(exact) + absolute


def sqrt_close(claimed, q: Fraction, rel: float) -> bool:
    """``|claimed - sqrt(q)| <= rel sqrt(q)`` exactly (``q >= 0``)."""
    c = Fraction(claimed)
    if q == 0:
        return c == 0
    if c <= 0:
        return False
    r = Fraction(rel)
    return (c / (1 + r)) ** 2 <= q <= (c / (1 - r)) ** 2


def contacts_mismatch(listed, on_lo, on_hi):
    actual = set(on_lo) | set(on_hi)
    listed = set(listed)
    if listed - actual:
        return f"listed contact {min(listed - actual)} does not lie on the zone boundary"
    if actual - listed:
        return (f"point {min(actual - listed)} lies on the zone boundary but is not listed "
                "as a contact")
    return None


def check_indices(idx, n, what, *, keep_order=False, limit=None, distinct=False):
    """Point indices from a certificate: a list of ints in ``[0, n)``, at most ``limit``
    long (default ``n``); ``distinct`` refuses repeats.  Raises
    :class:`CertificateFormatError`.  Sorted and deduplicated unless ``keep_order``."""
    if isinstance(idx, (str, bytes)) or not isinstance(idx, (list, tuple)):
        raise CertificateFormatError(f"certificate {what} must be a list of point indices; "
                                     f"got {type(idx).__name__}")
    limit = n if limit is None else limit
    if len(idx) > limit:
        raise CertificateFormatError(f"certificate {what} lists {len(idx)} indices; at most "
                                     f"{limit} are allowed")
    out = []
    for i in idx:
        if isinstance(i, bool) or not isinstance(i, int) or not 0 <= i < n:
            raise CertificateFormatError(f"certificate {what}: {i!r:.40} is not a point "
                                         f"index in [0, {n})")
        out.append(int(i))
    if distinct and len(set(out)) != len(out):
        dup = next(i for i in out if out.count(i) > 1)
        raise CertificateFormatError(f"certificate {what} lists point {dup} twice")
    return out if keep_order else sorted(set(out))


def check_index(i, n, what):
    return check_indices([i], n, what)[0]


def claim_field(mapping, key, what="claim"):
    try:
        return mapping[key]
    except (KeyError, TypeError):
        raise CertificateFormatError(f"certificate {what} lacks the field {key!r}") from None
