"""The rounding rule of the text and HTML reports (GUM 7.2.6; ISO 80000-1:2009, Annex B).

See the :mod:`tolerance.report` docstring for the rule and its citations.
"""

from __future__ import annotations

import math
from decimal import ROUND_HALF_EVEN, Context, Decimal
from fractions import Fraction

__all__ = ["decimals_for_uncertainty", "decimals_for_resolution", "round_half_even",
           "fixed_point", "reading_resolution", "FULL_PRECISION_DIGITS", "RESIDUE_DECADES"]

#: a number written with this many significant digits or more is a float printed at full
#: precision (``repr`` gives 15 to 17), not a reading: its file has no reading resolution
FULL_PRECISION_DIGITS = 15
#: an e-notation cell at least this many decades below the file's largest magnitude (or an
#: e-notation zero) is a computed zero's float residue (``6.123233995736766e-16`` beside
#: ``10.0``): it neither sets the resolution nor makes a file of readings binary
RESIDUE_DECADES = 9

_ROUNDING_RULE = ("decimal input: to its resolution (GUM JCGM 100:2008, F.2.2.1), coarser if "
                  "the proved numerical uncertainty u is; binary input: the second "
                  "significant digit of u, rounded up; RONt with an expanded uncertainty U: "
                  "the second significant digit of U (GUM 7.2.6); ties to even "
                  "(ISO 80000-1:2009, Annex B, rule A)")


def decimals_for_uncertainty(u: float) -> int:
    """Decimal places that quote the uncertainty ``u`` to two significant digits.

    GUM (JCGM 100:2008) 7.2.6: quote an uncertainty with at most two significant digits,
    rounding it up; the value is then given to the same decimal place.  ``u`` is rounded up
    exactly (from its binary value) to two significant digits ``n * 10**(k-1)``
    (``10 <= n <= 99``, carrying into the next decade when needed), and the result is
    ``1 - k``, negative when the last quoted digit lies left of the decimal point.

    Parameters
    ----------
    u : float or Fraction
        A positive, finite uncertainty (a Fraction is taken exactly: an uncertainty
        converted to another unit by an exact factor).

    Returns
    -------
    int

    Examples
    --------
    >>> decimals_for_uncertainty(0.29)      # 0.29: hundredths
    2
    >>> decimals_for_uncertainty(1.0063e-12)  # quoted 1.1e-12
    13
    >>> decimals_for_uncertainty(0.0996)    # rounded up to 0.10: two digits, hundredths
    2
    >>> decimals_for_uncertainty(250.0)     # 250: tens
    -1
    >>> from fractions import Fraction
    >>> decimals_for_uncertainty(Fraction(1, 127))  # 0.00787... quoted 0.0079
    4
    """
    if not isinstance(u, Fraction):
        u = float(u)
        if not math.isfinite(u):
            raise ValueError(f"u must be a positive finite uncertainty; got {u!r}")
    if not u > 0:
        raise ValueError(f"u must be a positive finite uncertainty; got {u!r}")
    return 1 - _two_digit_exponent(u)[0]


def decimals_for_resolution(resolution, factor=1) -> int:
    """Decimal places that print a value to its reading resolution and no finer.

    A reading carries no information below its resolution (GUM JCGM 100:2008, F.2.2.1), so
    a length read to ``resolution`` (a power of ten in the input unit, ``"0.001"``) is
    printed to the decimal place of the resolution's leading digit after conversion by the
    exact ``factor`` into the printed unit: ``-k`` with ``10**k <= resolution * factor <
    10**(k+1)``.  A power of ten keeps its own place (0.001 mm: 3 decimals in mm, 0 in um).

    Parameters
    ----------
    resolution : str, Fraction or int
        The positive resolution in the input unit (decimal text is taken exactly).
    factor : Fraction or int
        Exact factor from the input unit to the printed unit (1: the same unit).

    Returns
    -------
    int
        Negative when the place lies left of the decimal point.

    Examples
    --------
    >>> decimals_for_resolution("0.001"), decimals_for_resolution("0.001", 1000)
    (3, 0)
    >>> from fractions import Fraction
    >>> decimals_for_resolution("0.0001", Fraction(127, 5) * 1000)  # 0.0001 in = 2.54 um
    0
    >>> decimals_for_resolution("0.01", 25400)  # 0.01 in = 254 um: hundreds
    -2
    """
    q = Fraction(str(resolution) if isinstance(resolution, str) else resolution) * \
        Fraction(factor)
    if not q > 0:
        raise ValueError(f"resolution must be positive; got {resolution!r}")
    return -_decade(q)


def reading_resolution(text) -> str | None:
    """The reading resolution of decimal text (``"0.001"``), or ``None`` when the numbers
    are floats written at full precision (binary input: no reading resolution).

    A reading says nothing below its resolution (GUM JCGM 100:2008, F.2.2.1); a file of
    readings shows it as the finest decimal place of its cells (``"1.250"``: 0.001).  A
    file of shortest-repr float64 values (``9.921730163534795``) has no such place: its
    last digits are the binary value's, so its lengths are rounded by the proved
    numerical uncertainty like any binary input.  The rule, over every cell of every
    column:

    * an e-notation cell that is zero or at least :data:`RESIDUE_DECADES` decades below
      the largest magnitude of the file is a float's residue of a computed zero
      (``6.123233995736766e-16`` beside ``10.0``): left out of the rule;
    * any other cell with :data:`FULL_PRECISION_DIGITS` significant digits or more makes
      the text binary (``None``);
    * else the resolution is ``10**e``, ``e`` the smallest decimal exponent of the cells
      kept (``"7"``: 0, ``"2e-5"``: -5), unless it is finer than the float spacing of
      the largest magnitude's decade (``math.ulp(10.0**(L+1))``, ``10**L`` the decade of
      the largest magnitude): a resolution that float64 cannot show is none (``None``).

    Rows read from a large file by :func:`tolerance.read_points` carry the facts found on
    the bytes (plain decimals: no e-notation): ``text.exponent``, ``text.digits`` (the
    most significant digits of a cell, or any bound below :data:`FULL_PRECISION_DIGITS`) and ``text.decade`` (``L``).

    Parameters
    ----------
    text : sequence of sequences of str, or None
        The cells (:attr:`reference.PointSet.text`); ``None`` (binary input) gives ``None``.

    Returns
    -------
    str or None

    Examples
    --------
    >>> reading_resolution([("1.250", "7"), ("-0.5", "2")])
    '0.001'
    >>> reading_resolution([("10.0", "0.0"), ("9.921730163534795", "1.2534060046693538")])
    >>> reading_resolution([("10.0012", "6.123233995736766e-16"), ("-0.0007", "9.9981")])
    '0.0001'
    >>> reading_resolution([("1e+20", "3"), ("0.5", "0")]) is None  # 0.1 < float spacing
    True
    >>> print(reading_resolution(None))
    None
    """
    if text is None:
        return None
    exp = getattr(text, "exponent", None)
    digits, decade = getattr(text, "digits", None), getattr(text, "decade", None)
    if exp is not None and digits is not None and decade is not None:
        return _checked_place(exp, decade, digits)  # found on the bytes (tolerance.io._fast)
    cells = []  # (sign-free digits, exponent, e-notation) of every finite decimal cell
    for row in text:
        for cell in row:
            try:
                t = Decimal(cell).as_tuple()
            except ArithmeticError:
                continue
            if isinstance(t.exponent, int):
                digits = len(t.digits) if any(t.digits) else 0
                cells.append((digits, t.exponent, "e" in cell or "E" in cell))
    decades = [e + d - 1 for d, e, _ in cells if d]
    if not cells:
        return None
    top = max(decades) if decades else None
    kept = [(d, e) for d, e, sci in cells
            if not (sci and top is not None and (d == 0 or e + d - 1 <= top - RESIDUE_DECADES))]
    return _checked_place(min(e for _, e in kept), top if top is not None else 0,
                          max(d for d, _ in kept))


def _checked_place(exp: int, decade: int, digits: int) -> str | None:
    """``10**exp`` as a decimal string, or ``None`` for full-precision digits or a place
    finer than the float spacing below ``10**(decade+1)``."""
    if digits >= FULL_PRECISION_DIGITS:
        return None
    res = Fraction(10) ** exp
    if decade + 1 < 308 and res < Fraction(math.ulp(float(Fraction(10) ** (decade + 1)))):
        return None
    return format(Decimal(1).scaleb(exp), "f")


def _decade(q: Fraction) -> int:
    """The exact ``k`` with ``10**k <= q < 10**(k+1)`` of a positive rational."""
    k = len(str(q.numerator)) - len(str(q.denominator))  # within one of the answer
    while Fraction(10) ** k > q:
        k -= 1
    while Fraction(10) ** (k + 1) <= q:
        k += 1
    return k


def _two_digit_exponent(u) -> tuple[int, int]:
    """``(k, n)`` with ``n * 10**(k-1)`` the smallest two-digit number ``>= u`` (a positive
    float or Fraction, taken exactly)."""
    q = Fraction(u)
    k = _decade(q)  # exact: the decimal exponent of u's leading digit
    n = math.ceil(q / Fraction(10) ** (k - 1))
    if n >= 100:  # 99.6 -> 100: one more decade, 10 * 10**k
        k, n = k + 1, 10
    return k, n


def _quoted_uncertainty(u: float) -> str:
    k, n = _two_digit_exponent(u)
    return f"{n / 10:.1f}e{k:+03d}" if not -3 <= k <= 3 else \
        format(Decimal(n).scaleb(k - 1), "f")


def round_half_even(x: float, decimals: int) -> str:
    """``x`` rounded to ``decimals`` places as fixed-point text, exactly.

    ISO 80000-1:2009, Annex B: the nearest integer multiple of ``10**-decimals`` to the
    exact binary value of ``x``; of two equally near multiples the even one (rule A).  The
    result never shows ``-0``.

    Parameters
    ----------
    x : float or Fraction
        The value; its exact binary (or rational) value is rounded (no decimal string in
        between).
    decimals : int
        Decimal places; negative rounds to tens, hundreds, ...

    Returns
    -------
    str
        Fixed-point text with exactly ``max(decimals, 0)`` digits after the point.

    Examples
    --------
    >>> round_half_even(0.125, 2), round_half_even(0.375, 2)  # exact ties: to even
    ('0.12', '0.38')
    >>> round_half_even(2.675, 2)  # the float 2.675 is 2.67499999999999982236431605997495353221893310546875
    '2.67'
    >>> round_half_even(-0.0004, 3), round_half_even(1234.5, -1)
    ('0.000', '1230')
    >>> from fractions import Fraction
    >>> round_half_even(Fraction(1, 8), 2), round_half_even(Fraction(-5, 127), 4)
    ('0.12', '-0.0394')
    """
    decimals = int(decimals)
    if isinstance(x, Fraction):
        # Fraction.__round__ is exact, with ties to the even integer
        m = round(x * Fraction(10) ** decimals)
        sign, digits = ("-" if m < 0 else ""), str(abs(m))
        if decimals <= 0:
            return sign + (digits + "0" * -decimals if m else "0")
        digits = digits.rjust(decimals + 1, "0")
        return sign + digits[:-decimals] + "." + digits[-decimals:]
    d = Decimal(float(x))  # exact
    q = d.quantize(Decimal(1).scaleb(-decimals), rounding=ROUND_HALF_EVEN,
                   context=Context(prec=800))
    if q.is_zero():
        q = abs(q)
    return format(q, "f")


def fixed_point(x: float, decimals: int) -> str:
    """``x`` as fixed-point text with ``decimals`` places (Python's rounding of the binary
    value), never a signed zero: ``-0.0`` and values that round to zero print as ``0.000``.

    For the tables of the line, plane, ellipse, drill and fitter reports; the roundness
    report rounds by its own rule (:func:`round_half_even`).

    Parameters
    ----------
    x : float
    decimals : int
        Places after the decimal point (``>= 0``).

    Returns
    -------
    str

    Examples
    --------
    >>> fixed_point(-0.0, 3), fixed_point(-1e-12, 9), fixed_point(-0.25, 1), fixed_point(2.5, 0)
    ('0.000', '0.000000000', '-0.2', '2')
    >>> fixed_point(float("nan"), 2)
    'nan'
    """
    text = f"{float(x):.{int(decimals)}f}"
    return text[1:] if text.startswith("-") and not text.strip("-0.") else text
