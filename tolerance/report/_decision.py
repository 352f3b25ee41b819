"""Units of a roundness report and its decision against a RONt limit (ISO 14253-1).

Units
-----
The input's unit (``mm``, ``um``, ``in``) is a label on the data: the points, the
certificates and every centre and radius stay in it, unconverted.  Form values (RONt) may be
reported in another unit; the conversion is exact, by the factors of the definition of the
inch (1 in = 25.4 mm exactly, International Yard and Pound Agreement, 1959) and of the SI
prefix micro (1 mm = 1000 um): :func:`unit_factor` is a :class:`fractions.Fraction`, values
are multiplied by it exactly and rounded once (to a float in the JSON, to the report's
decimals in the text and HTML).

Decision (ISO 14253-1:2017, default decision rule)
--------------------------------------------------
For a RONt limit ``T`` (an upper specification limit) and the expanded measurement
uncertainty ``U`` (coverage factor k = 2), the value ``v`` of the chosen reference gives

* ``conformance proved`` when ``v <= T - U`` (the conformance zone),
* ``nonconformance proved`` when ``v > T + U`` (the nonconformance zone),
* ``not proved either way`` otherwise (the uncertainty zone, ``T - U < v <= T + U``).

The comparison is exact (rationals), on a bracket ``[lo, hi]`` of ``v``: conformance needs
``hi <= T - U`` and nonconformance ``lo > T + U``.  For a certified MZC the bracket is the
verifier's proved ``[lower_bound, upper_bound]`` on the minimum-zone RONt; for the LSC, MCC
and MIC (whose certificates, if any, bound a radius, not RONt) and for a computation that
is not certified it is the computed value widened by a float64 rounding allowance,
``v -+ 2**-48 (|cx| + |cy| + r_outer)`` (16 units of ``2**-52`` of the largest magnitude
involved: the points' own rounding, the differences, the root and the subtraction are a
few such units), so that rounding cannot turn a tie into a proof; that bracket is not
proved, and the decision says so (``value_proved`` false).
A reference that was not evaluated gives ``not proved either way`` with the reason.

This is a statement about the *part* (does its roundness conform?), made with the
user's ``U``; the certificates are statements about the *computation* (is the zone
minimal for these points?).  The two are reported apart, in different words.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from decimal import Decimal, InvalidOperation
from fractions import Fraction

__all__ = ["UNITS", "unit_factor", "convert", "exact_value", "Decision", "decide", "classify", "check_limits",
           "DECISION_RULE", "CONFORMANCE_PROVED", "NONCONFORMANCE_PROVED", "NOT_PROVED",
           "DECISION_REFERENCES", "UNIT_SYMBOLS", "UNIT_DEFINITIONS"]

#: unit code -> its length in millimetres, exactly
_MM = {"mm": Fraction(1), "um": Fraction(1, 1000), "in": Fraction(127, 5)}
UNITS = tuple(sorted(_MM))
#: how each unit is printed in the HTML report (the text and JSON use the codes)
UNIT_SYMBOLS = {"mm": "mm", "um": "\u00b5m", "in": "in"}
UNIT_DEFINITIONS = "1 in = 25.4 mm exactly; 1 mm = 1000 um"

CONFORMANCE_PROVED = "conformance proved"
NONCONFORMANCE_PROVED = "nonconformance proved"
NOT_PROVED = "not proved either way"
DECISION_REFERENCES = ("LSC", "MCC", "MIC", "MZC")
DECISION_RULE = ("ISO 14253-1:2017 default decision rule for an upper limit T with expanded "
                 "uncertainty U (k = 2): conformance proved if RONt <= T - U, nonconformance "
                 "proved if RONt > T + U, otherwise not proved either way")


def _unit(name: str, what: str) -> Fraction:
    try:
        return _MM[name]
    except (KeyError, TypeError):
        raise ValueError(f"{what} must be one of {', '.join(UNITS)}; got {name!r}") from None


def unit_factor(src: str, dst: str) -> Fraction:
    """The exact factor ``f`` with ``value_in_dst = f * value_in_src``.

    Parameters
    ----------
    src, dst : {"in", "mm", "um"}

    Returns
    -------
    Fraction

    Examples
    --------
    >>> unit_factor("mm", "um"), unit_factor("in", "mm"), unit_factor("um", "in")
    (Fraction(1000, 1), Fraction(127, 5), Fraction(1, 25400))
    """
    return _unit(src, "src") / _unit(dst, "dst")


def exact_value(x, what: str = "value") -> Fraction:
    """``x`` as an exact rational: a float or int exactly, a str or Decimal as the decimal
    it spells (``"0.01"`` is 1/100, not the float nearest to it).

    Examples
    --------
    >>> exact_value("0.01"), exact_value(0.5), exact_value(3)
    (Fraction(1, 100), Fraction(1, 2), Fraction(3, 1))
    >>> exact_value("inf")
    Traceback (most recent call last):
    ...
    ValueError: value must be a finite number; got 'inf'
    """
    if isinstance(x, Fraction):
        return x
    if isinstance(x, bool):
        raise ValueError(f"{what} must be a number; got {x!r}")
    try:
        if isinstance(x, str):
            t = x.strip()
            if len(t) > 100 or not math.isfinite(float(t)):
                raise ValueError
            d = Decimal(t)
        elif isinstance(x, Decimal):
            d = x
        else:
            f = float(x)
            if not math.isfinite(f):
                raise ValueError
            return Fraction(x) if isinstance(x, int) else Fraction(f)
        if not d.is_finite() or abs(d.adjusted()) > 400:
            raise ValueError
        return Fraction(d)
    except (ValueError, TypeError, InvalidOperation, OverflowError):
        raise ValueError(f"{what} must be a finite number; got {x!r}") from None


def convert(x, src: str, dst: str) -> float | None:
    """``x`` (a float in ``src``) in ``dst``: the exact product, rounded once to a float.

    Examples
    --------
    >>> convert(0.0085374644, "mm", "um")  # exactly 8.5374644 in decimal, then one rounding
    8.5374644
    >>> convert(1.0, "in", "mm"), convert(None, "mm", "um")
    (25.4, None)
    """
    if x is None or not math.isfinite(float(x)):
        return None
    return float(Fraction(float(x)) * unit_factor(src, dst))


@dataclass(frozen=True)
class Decision:
    """A decision per ISO 14253-1 on the RONt of one reference (module docstring).

    Attributes
    ----------
    reference : str
        ``"MZC"`` (the ISO 12181 default association), ``"LSC"``, ``"MCC"`` or ``"MIC"``.
    units : str
        The unit of ``value``, ``tolerance`` and ``uncertainty`` (the report's form unit).
    value : Fraction or None
        The reference's RONt in ``units`` (``None`` when it was not evaluated).
    lower, upper : Fraction or None
        The bracket the decision used (module docstring).
    value_proved : bool
        ``True`` when ``[lower, upper]`` is the verifier's proved bracket.
    computation : str or None
        The verdict of the reference's certificate (``"certified"``, ...), ``None`` for
        the LSC (no certificate) or a reference not evaluated.
    tolerance, uncertainty : Fraction
        ``T`` and ``U`` exactly as given; ``U = 0`` when not given.
    uncertainty_given : bool
    result : str
        :data:`CONFORMANCE_PROVED`, :data:`NONCONFORMANCE_PROVED` or :data:`NOT_PROVED`.
    reason : str
        Why, in words (which comparison held, or why no value could be compared).

    Examples
    --------
    >>> from fractions import Fraction
    >>> d = Decision("MZC", "um", Fraction(8), Fraction(8), Fraction(8), True, "certified",
    ...              Fraction(10), Fraction(1), True, CONFORMANCE_PROVED, "8 <= 9")
    >>> d.conformance_limit, d.nonconformance_limit
    (Fraction(9, 1), Fraction(11, 1))
    """

    reference: str
    units: str
    value: Fraction | None
    lower: Fraction | None
    upper: Fraction | None
    value_proved: bool
    computation: str | None
    tolerance: Fraction
    uncertainty: Fraction
    uncertainty_given: bool
    result: str
    reason: str

    @property
    def conformance_limit(self) -> Fraction:
        """``T - U``: the largest RONt in the conformance zone."""
        return self.tolerance - self.uncertainty

    @property
    def nonconformance_limit(self) -> Fraction:
        """``T + U``: RONt above it is in the nonconformance zone."""
        return self.tolerance + self.uncertainty


def check_limits(tolerance, uncertainty=None) -> tuple[Fraction, Fraction]:
    """``(T, U)`` as exact rationals, checked: ``T > 0``, ``0 <= U < T``, both finite.

    Examples
    --------
    >>> check_limits("0.01", "0.002")
    (Fraction(1, 100), Fraction(1, 500))
    >>> check_limits(1, 1)
    Traceback (most recent call last):
    ...
    ValueError: the uncertainty U must be less than the tolerance T (U = 1, T = 1): with U >= T conformance can never be proved
    """
    t = exact_value(tolerance, "the tolerance T")
    if not t > 0:
        raise ValueError(f"the tolerance T must be > 0; got {tolerance!r}")
    u = Fraction(0) if uncertainty is None else exact_value(uncertainty, "the uncertainty U")
    if u < 0:
        raise ValueError(f"the uncertainty U must be >= 0; got {uncertainty!r}")
    if u >= t:
        raise ValueError(f"the uncertainty U must be less than the tolerance T (U = "
                         f"{uncertainty}, T = {tolerance}): with U >= T conformance can "
                         "never be proved")
    return t, u


def classify(lo, hi, t, u, what: str) -> tuple[str, str]:
    """The ISO 14253-1 decision for a value known to lie in ``[lo, hi]`` against the upper
    limit ``t`` with the expanded uncertainty ``u`` (all exact): conformance proved when
    ``hi <= t - u``, nonconformance proved when ``lo > t + u``, otherwise not provable;
    ``what`` names the interval in the reason.

    Examples
    --------
    >>> classify(Fraction(1), Fraction(2), Fraction(5), Fraction(1), "the bracket")
    ('conformance proved', 'the bracket is <= T - U')
    >>> classify(Fraction(9, 2), Fraction(5), Fraction(5), Fraction(1), "the bracket")[1]
    'the bracket lies in the uncertainty zone (T - U, T + U]'
    """
    if hi <= t - u:
        return CONFORMANCE_PROVED, f"{what} is <= T - U"
    if lo > t + u:
        return NONCONFORMANCE_PROVED, f"{what} is > T + U"
    if hi <= t + u and lo > t - u:
        return NOT_PROVED, f"{what} lies in the uncertainty zone (T - U, T + U]"
    return NOT_PROVED, f"{what} straddles T - U or T + U"


def decide(entry, tolerance, uncertainty=None, *, units: str = "mm",
           form_units: str | None = None) -> Decision:
    """The ISO 14253-1 decision on the RONt of one reference entry (module docstring).

    Parameters
    ----------
    entry : ReferenceEntry
        The reference the decision is about (its result and verification).
    tolerance, uncertainty : float, int, str, Decimal or Fraction
        ``T`` and ``U`` in ``form_units``, taken exactly (:func:`exact_value`);
        ``uncertainty=None`` means not given (``U = 0``, stated).
    units, form_units : {"in", "mm", "um"}
        The input's unit and the unit of ``T``, ``U`` and the decision (default ``units``).

    Returns
    -------
    Decision

    Examples
    --------
    Eight points alternately at radius 1.001 and 0.999 mm: the certified MZC RONt is
    0.002 mm = 2 um (up to its proved bracket).

    >>> import numpy as np, reference
    >>> from tolerance.report import ReferenceEntry
    >>> t = np.arange(8) * np.pi / 4
    >>> r = 1 + 0.001 * (-1.0) ** np.arange(8)
    >>> mzc = reference.minimum_zone_circle(np.c_[r * np.cos(t), r * np.sin(t)])
    >>> e = ReferenceEntry("MZC", "minimum zone", mzc)
    >>> [decide(e, T, 0.5, form_units="um").result for T in (3, 2, 1)]
    ['conformance proved', 'not proved either way', 'nonconformance proved']
    """
    form_units = units if form_units is None else form_units
    factor = unit_factor(units, form_units)
    t, u = check_limits(tolerance, uncertainty)
    args = dict(reference=entry.name, units=form_units, tolerance=t, uncertainty=u,
                uncertainty_given=uncertainty is not None)
    if not entry.evaluated:
        return Decision(value=None, lower=None, upper=None, value_proved=False,
                        computation=None, result=NOT_PROVED,
                        reason=f"{entry.name} not evaluated: {entry.reason}", **args)
    ront = float(entry.result.ront)
    if not math.isfinite(ront):
        return Decision(value=None, lower=None, upper=None, value_proved=False,
                        computation=entry.verdict, result=NOT_PROVED,
                        reason=f"the {entry.name} RONt is not a finite number", **args)
    value = Fraction(ront) * factor
    res = entry.result
    allowance = Fraction(2) ** -48 * (abs(Fraction(float(res.center[0])))
                                      + abs(Fraction(float(res.center[1])))
                                      + abs(Fraction(float(res.r_outer)))) * factor
    lo, hi = max(value - allowance, Fraction(0)), value + allowance
    ver = entry.verification
    proved = False
    if entry.name == "MZC" and entry.verdict == "certified" and \
            ver.lower_bound is not None and ver.upper_bound is not None and \
            math.isfinite(ver.lower_bound) and math.isfinite(ver.upper_bound):
        lo = Fraction(float(ver.lower_bound)) * factor
        hi = Fraction(float(ver.upper_bound)) * factor
        proved = True
    what = "the proved bracket" if proved else "the computed value (with its rounding allowance)"
    result, why = classify(lo, hi, t, u, what)
    return Decision(value=value, lower=lo, upper=hi, value_proved=proved,
                    computation=entry.verdict, result=result, reason=why, **args)
