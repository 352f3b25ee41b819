"""Grading a program's results against references, in the style of NIST's Algorithm
Testing System and PTB's TraCIM: errors written down per case before the run, scored in
digits of agreement."""

from __future__ import annotations

import math
from dataclasses import dataclass
from decimal import Decimal

import reference

from ._catalog import half_unit

__all__ = ["Grade", "grade_lsc", "grade_roundness", "digits", "printed"]


def printed(value) -> Decimal:
    """The decimal a program printed: ``str`` and ``Decimal`` as given, a float through its
    shortest ``repr`` (the digits Python prints for it).

    Examples
    --------
    >>> printed(0.004828), printed("0.0048280"), printed(1e-7)
    (Decimal('0.004828'), Decimal('0.0048280'), Decimal('1E-7'))
    """
    if isinstance(value, Decimal):
        d = value
    elif isinstance(value, str):
        try:
            d = Decimal(value.strip())
        except ArithmeticError:
            raise reference.InvalidInputError(f"not a number: {value!r}") from None
    elif isinstance(value, (int, float)) and not isinstance(value, bool):
        d = Decimal(repr(float(value)))
    else:
        raise reference.InvalidInputError(f"a printed value must be a str, Decimal or "
                                          f"float; got {type(value).__name__}")
    if not d.is_finite():
        raise reference.InvalidInputError(f"not a finite number: {value!r}")
    if abs(d.as_tuple().exponent) > 100_000 or abs(d.adjusted()) > 100_000:
        # far beyond float64 (an exact double needs exponents down to -1074 only); its half
        # unit would leave the exponent range of decimal's context
        raise reference.InvalidInputError(f"not a number in the graded range (decimal "
                                          f"exponents within +-100000): {value!r}")
    return d


def digits(error: float, size: float) -> float:
    """Digits of agreement ``-log10(|error| / size)``, capped at 16 (exact agreement).

    The score NIST's Algorithm Testing System reports (the number of significant digits to
    which a result matches the reference), rounded to two decimals.

    Parameters
    ----------
    error : float
        Absolute error (its sign is ignored).
    size : float
        The size of the feature (a diameter, a width) the error is relative to.

    Returns
    -------
    float
        ``16.0`` when ``error`` or ``size`` is zero.

    Examples
    --------
    >>> digits(1e-9, 10.0)
    10.0
    >>> digits(-2e-6, 1.0)  # -log10(2e-6) = 6 - log10(2) = 5.699
    5.7
    >>> digits(0.0, 1.0)
    16.0
    """
    if error == 0 or size == 0:
        return 16.0
    return round(min(16.0, -math.log10(abs(error) / abs(size))), 2)


@dataclass(frozen=True)
class Grade:
    """Outcome of grading one result.

    Attributes
    ----------
    case : str
    passed : bool
        Against the tolerance written down before the run.
    errors : dict
        Named absolute errors.
    digits : float
        Digits of agreement of the worst error relative to the feature size.
    message : str

    Examples
    --------
    An LSC claim off by ``1e-10`` in one centre coordinate, exact in the diameter 2:
    ``digits = -log10(1e-10 / 2) = 10 + log10(2) = 10.30``.

    >>> from decimal import Decimal
    >>> from conformance import CircleCase, grade_lsc, jywe1999
    >>> c = CircleCase("t", jywe1999().points, (Decimal(0), Decimal(0)), Decimal(2), None, "")
    >>> g = grade_lsc(c, (0.0, 1e-10), 2.0)
    >>> g.case, g.passed, g.errors, g.digits
    ('t', True, {'center': 1e-10, 'diameter': 0.0}, 10.3)
    """

    case: str
    passed: bool
    errors: dict
    digits: float
    message: str


def grade_lsc(case, center, diameter, *, tolerance_mm: float = 1e-9) -> Grade:
    """Grade a least-squares circle (centre and diameter) against a published reference.

    Passed when every error is at most ``tolerance_mm`` (default 1e-9 mm, the acceptance
    threshold of our own LSC against NIST).  Each claimed float is converted to decimal
    through its shortest ``repr`` (what a program would print) and compared exactly with the
    published decimal.

    Parameters
    ----------
    case : CircleCase
        With ``lsc_center`` and ``lsc_diameter``.
    center : pair of float
        The claimed centre, in the coordinates of ``case.points``.
    diameter : float
        The claimed diameter.
    tolerance_mm : float, keyword-only
        Largest error accepted (same unit as the data).

    Returns
    -------
    Grade
        ``errors`` has ``center`` (the worse coordinate) and ``diameter``; ``digits`` is
        relative to the published diameter.

    Examples
    --------
    >>> from conformance import jywe1999, CircleCase
    >>> from decimal import Decimal
    >>> c = CircleCase("t", jywe1999().points, (Decimal(0), Decimal(0)), Decimal(2), None, "")
    >>> grade_lsc(c, (0.0, 1e-10), 2.0).passed
    True
    """
    ec = max(abs(float(Decimal(repr(float(a))) - b)) for a, b in zip(center, case.lsc_center))
    ed = abs(float(Decimal(repr(float(diameter))) - case.lsc_diameter))
    worst = max(ec, ed)
    return Grade(case.name, worst <= tolerance_mm, {"center": ec, "diameter": ed},
                 digits(worst, float(case.lsc_diameter)),
                 f"centre error {ec:.3g}, diameter error {ed:.3g} (tolerance {tolerance_mm:g})")


def grade_roundness(points, claimed, *, name: str = "case",
                    tolerance: float | None = None) -> Grade:
    """Grade another program's minimum-zone roundness value against the certified MZC.

    Rounding-aware: a value printed with ``k`` decimals stands for every width within
    ``h = 0.5e-k`` of it (:func:`conformance.half_unit`), so it is judged by the interval
    ``[claimed - h, claimed + h]``.  The claim is *impossible* when even ``claimed + h`` is
    below the certified lower bound less the verifier's slack (no zone is thinner than the
    minimum); *not minimal* when even ``claimed - h`` exceeds the certified width by more
    than ``tolerance`` (default: 1e-6 of the width, or the slack if larger); otherwise it
    agrees.  A float is read through its shortest ``repr`` (:func:`printed`): ``0.0085``
    counts as printed with 4 decimals.

    Parameters
    ----------
    points : array_like or PointSet
        The data the claim is about.
    claimed : str, Decimal or float
        The other program's minimum-zone roundness (RONt, ISO 12181-1 3.2.2), as printed.
    name : str, keyword-only
        Case name for the grade.
    tolerance : float, optional, keyword-only
        Largest excess over the certified width accepted.

    Returns
    -------
    Grade
        ``errors["width"] = claimed - certified`` and ``errors["rounding"] = h``; a failed
        grade when the MZC could not be certified (``undecided``).

    Examples
    --------
    Outer points at ``(0, +-1.1)`` alternating with inner points at ``(+-1, 0)``: by the
    four-point alternation criterion the minimum zone is centred at the origin, width 0.1.

    >>> pts = [[1, 0], [0, 1.1], [-1, 0], [0, -1.1]]
    >>> grade_roundness(pts, 0.1).passed, grade_roundness(pts, "0.09").message.split(":")[0]
    (True, 'impossible')
    >>> grade_roundness(pts, "0.2").message.split(":")[0]
    'not minimal'

    ``"0.10"``, ``"0.1"`` and ``"0"`` (0 decimals: any width below 0.5) all agree:

    >>> [grade_roundness(pts, t).passed for t in ("0.10", "0.1", "0", "0.11")]
    [True, True, True, False]
    """
    text = printed(claimed)
    h = float(half_unit(text))
    value = float(text)
    z = reference.minimum_zone_circle(points)
    if not z.certified:
        return Grade(name, False, {}, 0.0, f"undecided: {z.verification.reason}")
    ver = z.verification
    tol = max(1e-6 * z.ront, ver.slack) if tolerance is None else tolerance
    err = value - z.ront
    if value + h < ver.lower_bound - ver.slack:
        msg = (f"impossible: {text} (+-{h:.1g} for its printed digits) is thinner than the "
               f"certified minimum {z.ront!r}")
        ok = False
    elif value - h - z.ront > tol:
        msg = (f"not minimal: {text} (+-{h:.1g} for its printed digits) exceeds the "
               f"certified minimum {z.ront!r} by {err:.3g}")
        ok = False
    else:
        msg = f"agrees with the certified minimum {z.ront!r} (error {err:.3g}, printed +-{h:.1g})"
        ok = True
    return Grade(name, ok, {"width": err, "rounding": h}, digits(err, z.ront), msg)
