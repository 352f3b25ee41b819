"""The straightness and flatness report: one model (:class:`FlatReport`) of the LS and MZ
reference lines (ISO 12780-1:2011) or planes (ISO 12781-1:2011), rendered as text, JSON,
HTML (with the profile plot or the deviation map as SVG) and PDF (the same, vector).

The model wraps the ``tolerance.line/1`` / ``tolerance.plane/1`` document of
:func:`tolerance.report.form_report` (the references, STRt/p/v/q or FLTt/p/v/q, contacts,
verifications) and adds what the roundness report carries: the units, an ISO 14253-1
decision on the zone width, metadata, the rounding rule, part and date.  Units, decisions,
metadata and rounding are those of the roundness report (``_decision.py``, ``_meta.py``,
``_rounding.py``); the words stay apart in the same way: the *computation* is certified
(the zone is provably minimal for these points) and the *part* conforms or not.

Decision (ISO 14253-1:2017 default rule): on the STRt / FLTt of ``decision_reference``
(``"MZ"``, the ISO 12780-2 / ISO 12781-2 default association, or ``"LS"``) against the
upper limit ``T`` with the expanded uncertainty ``U`` (k = 2), exactly (rationals), on a
bracket ``[lo, hi]`` of the value: for a certified MZ the verifier's proved bracket on the
minimum-zone width; otherwise (the LS, a 3-D line's cylinder bracket, a zone not
certified) the computed width widened by ``2**-48 (|point| + width)`` (``|point|`` the sum
of the reference point's absolute coordinates: a few float64 roundings of the largest
magnitude involved), not proved (``value_proved`` false).
"""

from __future__ import annotations

import io
import math
import operator
import textwrap
from collections.abc import Mapping
from dataclasses import dataclass, field
from decimal import Decimal
from fractions import Fraction
from typing import Any

import numpy as np

from reference import Verdict

from ._circle import COARSE_RESOLUTION, WARNING_PREFIX, _environment, _resolution
from ._decision import (NOT_PROVED, UNIT_DEFINITIONS, UNIT_SYMBOLS, Decision, _unit,
                        check_limits, classify, unit_factor)
from ._form import _PARAMS, form_report
from ._html import _e, _fill, _float_repr, approval_section, meta_rows, page_start
from ._meta import check_meta
from ._rounding import (_ROUNDING_RULE, _quoted_uncertainty, decimals_for_resolution,
                        decimals_for_uncertainty, fixed_point, round_half_even)
from ._text import _exact_text, meta_lines

__all__ = ["FlatReport", "flat_report", "decide_flat", "FLAT_DECISION_REFERENCES",
           "flat_decision_rule", "numerical_uncertainty", "rule_decimals"]

#: the references a decision may be about
FLAT_DECISION_REFERENCES = ("LS", "MZ")

#: feature -> (standard, LS term and clause, MZ term and clause, the width's name)
_ISO = {"line": ("ISO 12780-1:2011", ("LSLI", "3.3.1"), ("MZLI", "3.3.2"), "straightness"),
        "plane": ("ISO 12781-1:2011", ("LSPL", "3.3.1"), ("MZPL", "3.3.2"), "flatness")}


def flat_decision_rule(feature: str) -> str:
    """The decision rule in words, with the feature's parameter (STRt or FLTt).

    Examples
    --------
    >>> from tolerance.report._flat_report import flat_decision_rule
    >>> flat_decision_rule("plane")[:60]
    'ISO 14253-1:2017 default decision rule for an upper limit T '
    """
    t = _PARAMS[feature][0]
    return ("ISO 14253-1:2017 default decision rule for an upper limit T with expanded "
            f"uncertainty U (k = 2): conformance proved if {t} <= T - U, nonconformance "
            f"proved if {t} > T + U, otherwise not proved either way")


def _proved_kind(res) -> bool:
    cert = getattr(res, "certificate", None)
    return cert is not None and cert.kind in ("line.MZ", "plane.MZ")


def decide_flat(name, res, tolerance, uncertainty=None, *, units="mm",
                form_units=None) -> Decision:
    """The ISO 14253-1 decision on the zone width (STRt or FLTt) of one reference line or
    plane (module docstring).

    Parameters
    ----------
    name : {"LS", "MZ"}
        The reference's name in the report.
    res : LineResult or PlaneResult or None
        Its result (``None``: not evaluated, the decision is not provable).
    tolerance, uncertainty : number, decimal str, Decimal or Fraction
        ``T`` and ``U`` in ``form_units``, exactly; ``uncertainty=None`` is ``U = 0``, said.
    units, form_units : {"in", "mm", "um"}

    Returns
    -------
    Decision

    Examples
    --------
    The zone of these four points is 0.5 wide, certified:

    >>> import reference
    >>> from tolerance.report._flat_report import decide_flat
    >>> pts = reference.validate_points([["0", "0"], ["1", "0.5"], ["2", "0"], ["3", "0.25"]])
    >>> mz = reference.minimum_zone_line(pts)
    >>> [decide_flat("MZ", mz, t, "0.1").result for t in ("0.6", "0.55", "0.39")]
    ['conformance proved', 'not proved either way', 'nonconformance proved']
    >>> decide_flat("MZ", mz, "0.6").value_proved
    True
    """
    form_units = units if form_units is None else form_units
    factor = unit_factor(units, form_units)
    t, u = check_limits(tolerance, uncertainty)
    args = dict(reference=name, units=form_units, tolerance=t, uncertainty=u,
                uncertainty_given=uncertainty is not None)
    ver = None if res is None else getattr(res, "verification", None)
    verdict = None if ver is None else ver.verdict.value
    width = None if res is None else float(res.form_error)
    if width is None or not math.isfinite(width):
        return Decision(value=None, lower=None, upper=None, value_proved=False,
                        computation=verdict, result=NOT_PROVED,
                        reason=f"{name}: no finite zone width to compare", **args)
    value = Fraction(width) * factor
    allowance = Fraction(2) ** -48 * (sum(abs(Fraction(float(c))) for c in res.point)
                                      + Fraction(width)) * factor
    lo, hi = max(value - allowance, Fraction(0)), value + allowance
    proved = False
    if verdict == Verdict.CERTIFIED.value and _proved_kind(res) and \
            ver.lower_bound is not None and ver.upper_bound is not None and \
            math.isfinite(ver.lower_bound) and math.isfinite(ver.upper_bound):
        lo = Fraction(float(ver.lower_bound)) * factor
        hi = Fraction(float(ver.upper_bound)) * factor
        proved = True
    what = "the proved bracket" if proved else "the computed value (with its rounding allowance)"
    result, why = classify(lo, hi, t, u, what)
    return Decision(value=value, lower=lo, upper=hi, value_proved=proved,
                    computation=verdict, result=result, reason=why, **args)


def numerical_uncertainty(verifications, magnitudes) -> float:
    """``u = max(u_verifier, u_float)`` of the rounding rule (:mod:`tolerance.report`):
    the widest proved bracket ``upper_bound - lower_bound`` or ``slack`` of the
    verifications (``None`` entries skipped), and ``2**-52`` times the largest of the
    reported ``magnitudes``.

    Examples
    --------
    >>> from reference import Verdict, Verification
    >>> from tolerance.report._flat_report import numerical_uncertainty
    >>> v = Verification(Verdict.CERTIFIED, "ok", lower_bound=1.0, upper_bound=1.0 + 2 ** -40)
    >>> numerical_uncertainty([v, None], [3.0]) == 2 ** -40, numerical_uncertainty([], [4.0])
    (True, 8.881784197001252e-16)
    """
    u_ver = 0.0
    for ver in verifications:
        if ver is None:
            continue
        lo, hi, slack = ver.lower_bound, ver.upper_bound, ver.slack
        if lo is not None and hi is not None and math.isfinite(hi - lo):
            u_ver = max(u_ver, float(hi) - float(lo))
        if slack is not None and math.isfinite(slack):
            u_ver = max(u_ver, float(slack))
    return max([u_ver] + [2.0 ** -52 * float(m) for m in magnitudes])


def rule_decimals(u, resolution=None, factor=1) -> int:
    """Decimals of the roundness report's rule for values converted by the exact
    ``factor``: decimal input (``resolution`` known), the resolution's place
    (:func:`decimals_for_resolution`) or fewer when ``u * factor`` is coarser; binary input,
    :func:`decimals_for_uncertainty` of ``u * factor`` (6 when ``u`` is 0).

    Examples
    --------
    >>> from tolerance.report._flat_report import rule_decimals
    >>> rule_decimals(1e-15, "0.001"), rule_decimals(1e-15, "0.001", 1000), rule_decimals(0.004)
    (3, 0, 4)
    """
    uf = Fraction(u) * Fraction(factor)
    by_u = decimals_for_uncertainty(uf) if uf > 0 else None
    if resolution is not None:
        by_res = decimals_for_resolution(resolution, factor)
        return by_res if by_u is None else min(by_res, by_u)
    return 6 if by_u is None else by_u


@dataclass(frozen=True)
class FlatReport:
    """Everything a straightness or flatness report shows, gathered by :func:`flat_report`.

    Attributes
    ----------
    feature : {"line", "plane"}
    document : dict
        The ``tolerance.line/1`` / ``tolerance.plane/1`` document of
        :func:`tolerance.report.form_report` (full precision, input unit).
    values : ndarray
        The evaluated points (float64), for the plots.
    results : mapping
        ``{"LS": result, "MZ": result, "MZ-<axis>": ...}`` as evaluated.
    units, form_units : str
        The input's unit, and the unit of the zone widths and parameters in the HTML and
        PDF and of the decision (exact conversion).
    decision : Decision or None
    meta : tuple of (str, str)
    digits : int or None
        Decimals of every printed length (text, HTML, PDF); ``None``: the rounding rule.
    part, date : str or None
    resolution : str or None
        The finest decimal place of the input text.
    library_version : str
    environment : tuple of (str, str)

    Examples
    --------
    >>> import tolerance
    >>> rep = tolerance.flatness([[0, 0, 0], [1, 0, 0.01], [0, 1, 0.01], [1, 1, 0],
    ...                           [0.5, 0.5, 0.004]], tolerance="0.02")
    >>> rep.feature, rep["MZ"]["verdict"], rep.decision.result
    ('plane', 'certified', 'conformance proved')
    """

    feature: str
    document: Mapping[str, Any] = field(repr=False, hash=False, compare=False)
    values: np.ndarray = field(repr=False, hash=False, compare=False)
    results: Mapping[str, Any] = field(repr=False, hash=False, compare=False)
    units: str = "mm"
    form_units: str = "mm"
    decision: Decision | None = None
    meta: tuple[tuple[str, str], ...] = ()
    digits: int | None = None
    part: str | None = None
    date: str | None = None
    resolution: str | None = None
    library_version: str = ""
    environment: tuple[tuple[str, str], ...] = ()

    def __getitem__(self, name: str) -> dict:
        """The document's entry of reference ``name`` (``"LS"``, ``"MZ"``, ...)."""
        return self.document["references"][name]

    @property
    def warnings(self) -> tuple[str, ...]:
        """The warnings about the input (the notes that start with ``"warning: "``,
        without it); every rendering shows them before the results.

        Examples
        --------
        >>> import tolerance
        >>> tolerance.straightness([["0", "0"], ["1", "0.5"], ["2", "0"], ["3", "0.2"]]
        ...                        ).warnings[0][:30]
        'the resolution of the data, 0.'
        """
        n = len(WARNING_PREFIX)
        return tuple(x[n:] for x in self.document["notes"] if x.startswith(WARNING_PREFIX))

    # ------------------------------------------------------------------ names and units
    @property
    def parameter_names(self) -> tuple[str, str, str, str]:
        """``("STRt", "STRp", "STRv", "STRq")`` or ``("FLTt", ...)``."""
        return _PARAMS[self.feature]

    @property
    def value_key(self) -> str:
        """``"straightness"`` or ``"flatness"`` (the document's key of the zone width)."""
        return _ISO[self.feature][3]

    @property
    def form_factor(self) -> Fraction:
        """The exact factor from :attr:`units` to :attr:`form_units`."""
        return unit_factor(self.units, self.form_units)

    # ------------------------------------------------------------------ rounding
    @property
    def uncertainty(self) -> float:
        """``u = max(u_verifier, u_float)`` of the rounding rule (:mod:`tolerance.report`):
        the widest proved bracket or slack of a verification, and ``2**-52`` times the
        largest magnitude reported (a coordinate of a reference point, a width).

        Examples
        --------
        >>> import tolerance
        >>> rep = tolerance.straightness([["0", "0"], ["1", "0.5"], ["2", "0"], ["3", "0.25"]])
        >>> rep.uncertainty == 2.0 ** -52 * 1.5  # the slack 2**-52 * 0.5 is smaller
        True
        """
        done = [r for r in self.results.values() if r is not None]
        return numerical_uncertainty(
            [getattr(r, "verification", None) for r in done],
            [abs(float(r.form_error)) for r in done]
            + [abs(float(c)) for r in done for c in r.point])

    @property
    def decimals(self) -> int:
        """Decimals of the lengths in the input unit, by the roundness report's rule:
        ``digits`` when given; decimal input: the reading resolution's place
        (:func:`decimals_for_resolution`), or fewer when the proved numerical uncertainty
        is coarser; binary input: :func:`decimals_for_uncertainty` of :attr:`uncertainty`.

        Examples
        --------
        >>> import tolerance
        >>> tolerance.straightness([["0", "0"], ["1", "0.5"], ["2", "0"], ["3", "0.25"]]).decimals
        2
        """
        if self.digits is not None:
            return self.digits
        return rule_decimals(self.uncertainty, self.resolution)

    @property
    def measurement_uncertainty(self) -> Fraction | None:
        """The decision's ``U`` when given and positive (form unit, exact), else ``None``."""
        d = self.decision
        if d is None or not d.uncertainty_given or not d.uncertainty > 0:
            return None
        return Fraction(d.uncertainty)

    @property
    def form_decimals(self) -> int:
        """Decimals of the widths and parameters in :attr:`form_units`: with an expanded
        uncertainty ``U``, its second significant digit (or that of ``u`` converted, when
        larger; GUM 7.2.6); otherwise the rule of :attr:`decimals` with the resolution and
        ``u`` converted exactly.

        Examples
        --------
        >>> import tolerance
        >>> pts = [["0", "0"], ["1", "0.5"], ["2", "0"], ["3", "0.25"]]
        >>> rep = tolerance.straightness(pts, tolerance="0.6", uncertainty="0.015")
        >>> rep.form_decimals, rep.fmt_form(rep["MZ"]["straightness"])
        (3, '0.500')
        >>> tolerance.straightness(pts, report_units="um").form_decimals
        -1
        """
        if self.digits is not None:
            return self.digits
        u = Fraction(self.uncertainty) * self.form_factor
        big_u = self.measurement_uncertainty
        if big_u is not None:
            return decimals_for_uncertainty(max(big_u, u))
        return rule_decimals(self.uncertainty, self.resolution, self.form_factor)

    def fmt(self, x) -> str:
        """A length in the input unit, rounded by the report's rule (``"-"`` for None)."""
        return _length(x, self.decimals, Fraction(1))

    def fmt_form(self, x) -> str:
        """A width or parameter (input unit) in :attr:`form_units`, converted exactly and
        rounded once (``"-"`` for None)."""
        return _length(x, self.form_decimals, self.form_factor)

    # ------------------------------------------------------------------ renderings
    def to_text(self) -> str:
        """The text report (what ``tolerance line`` / ``tolerance plane`` print): the
        references, the parameters, contacts, units, rounding, the decision and the notes,
        lengths by the report's rounding rule.

        Examples
        --------
        >>> import tolerance
        >>> rep = tolerance.straightness([[0, 0], [1, 0.5], [2, 0], [3, 0.25]],
        ...                              meta={"operator": "A. Smith"})
        >>> print("\\n".join(rep.to_text().splitlines()[:2]))  # doctest: +ELLIPSIS
        line: 4 points from None (input sha256 ...)
        meta: operator: A. Smith
        """
        return _to_text(self)

    def to_json(self) -> dict:
        """The ``tolerance.line/1`` / ``tolerance.plane/1`` document with ``units``,
        ``meta`` and ``decision`` (full precision; what ``--json`` prints).

        Examples
        --------
        >>> import tolerance
        >>> doc = tolerance.straightness([[0, 0], [1, 0.5], [2, 0], [3, 0.25]]).to_json()
        >>> doc["schema"], doc["units"]["input"], doc["decision"], doc["meta"]
        ('tolerance.line/1', 'mm', None, {})
        """
        return _to_json(self)

    def to_html(self) -> str:
        """A self-contained printable HTML page (no script, no external file).

        Examples
        --------
        >>> import tolerance
        >>> page = tolerance.straightness([[0, 0], [1, 0.5], [2, 0], [3, 0.25]]).to_html()
        >>> page.startswith("<!DOCTYPE html>"), 'id="profile-plot"' in page
        (True, True)
        """
        return _to_html(self)

    def to_pdf(self) -> bytes:
        """The report as PDF bytes (needs matplotlib): the plot, vector, and the text.

        Examples
        --------
        >>> import tolerance
        >>> tolerance.straightness([[0, 0], [1, 0.5], [2, 0], [3, 0.25]]).to_pdf()[:5]
        b'%PDF-'
        """
        return _to_pdf(self)


def _length(x, decimals: int, factor: Fraction) -> str:
    """``x * factor`` rounded half-even to ``decimals`` places; in scientific notation
    (the same last place) when the fixed layout would need more than 30 decimals or 15
    integer digits (data at extreme scales)."""
    if x is None or not math.isfinite(float(x)):
        return "-"
    v = Fraction(float(x)) * factor
    if -15 <= decimals <= 30 and abs(v) < 10 ** 15:
        return round_half_even(v, decimals)
    fv = float(v)
    if fv == 0:
        return "0"
    sig = min(17, max(1, math.floor(math.log10(abs(fv))) + decimals + 1))
    return f"{fv:.{sig - 1}e}"


def coarse_resolution_warning(feature, results, resolution, units="mm") -> list[str]:
    """The warning (a list of zero or one) when the input's reading resolution is more
    than :data:`tolerance.report._circle.COARSE_RESOLUTION` (a tenth) of the MZ zone
    width: the value is then limited by the resolution of the data, not only by the form
    (the roundness report's guard, on STRt / FLTt).

    Examples
    --------
    >>> import reference
    >>> from tolerance.report._flat_report import coarse_resolution_warning
    >>> mz = reference.minimum_zone_line([[0, 0], [1, 0.5], [2, 0], [3, 0.25]])
    >>> coarse_resolution_warning("line", {"MZ": mz}, "0.1")[0][:46]
    'the resolution of the data, 0.1 mm, is more th'
    >>> coarse_resolution_warning("line", {"MZ": mz}, "0.01")
    []
    """
    mz = results.get("MZ")
    if resolution is None or mz is None or not math.isfinite(float(mz.form_error)):
        return []
    width = Fraction(float(mz.form_error))
    t = _PARAMS[feature][0]
    if Fraction(resolution) > COARSE_RESOLUTION * width:
        return [f"the resolution of the data, {resolution} {units}, is more than a tenth of "
                f"{t} (MZ {float(width):.3g} {units}): the value is limited by the resolution "
                f"of the data (each coordinate is known to +/- {Decimal(resolution) / 2} "
                f"{units} at best), not only by the form of the part"]
    return []


def _check_digits(digits):
    if digits is None:
        return None
    try:
        ok = not isinstance(digits, bool) and 0 <= operator.index(digits) <= 30
    except TypeError:
        ok = False
    if not ok:
        raise ValueError(f"digits must be an integer from 0 to 30; got {digits!r}")
    return operator.index(digits)


def flat_report(feature, points, results, *, notes=(), raw=None, units="mm",
                form_units=None, tolerance=None, uncertainty=None,
                decision_reference="MZ", part=None, date=None, meta=None, digits=None,
                environment=None) -> FlatReport:
    """Gather a line's or a plane's references and the input's facts into a
    :class:`FlatReport` (a pure function: no solver, no verifier, no I/O, no clock).

    Parameters
    ----------
    feature : {"line", "plane"}
    points : PointSet
        The evaluated points (the hashes are computed from them, or from ``raw``).
    results : mapping
        ``{"LS": ..., "MZ": ..., "MZ-<axis>": ...}`` of the :mod:`reference` line or plane
        solvers, with their verifications.
    notes : sequence of str
    raw : PointSet, optional
        The points as read when ``points`` is a reduction of them (a dropped column).
    units, form_units : {"in", "mm", "um"}
        The input's unit (a label) and the unit of the widths, parameters, ``tolerance``
        and ``uncertainty`` (default ``units``).
    tolerance, uncertainty : number or decimal str, optional
        ``T > 0`` and ``0 <= U < T`` (k = 2) for the ISO 14253-1 decision.
    decision_reference : {"MZ", "LS"}
    part, date : str, optional
    meta : mapping or iterable of (key, value), optional
        :func:`tolerance.report.check_meta`.
    digits : int, optional
        ``0..30`` decimals instead of the rounding rule.
    environment : sequence of (name, version), optional

    Returns
    -------
    FlatReport

    Examples
    --------
    >>> import reference
    >>> from tolerance.report._flat_report import flat_report
    >>> pts = reference.validate_points([["0", "0"], ["1", "0.5"], ["2", "0"], ["3", "0.25"]])
    >>> res = {"LS": reference.least_squares_line(pts), "MZ": reference.minimum_zone_line(pts)}
    >>> rep = flat_report("line", pts, res, units="mm", form_units="um", tolerance=600)
    >>> rep.form_decimals  # the input's resolution, 0.01 mm, is 10 um: to the tens
    -1
    >>> rep.decision.result, rep.fmt_form(rep["MZ"]["straightness"])
    ('conformance proved', '500')
    """
    from .. import __version__

    if feature not in _ISO:
        raise ValueError(f"feature must be one of line, plane; got {feature!r}")
    _unit(units, "units")
    form_units = units if form_units is None else form_units
    _unit(form_units, "form_units")
    if decision_reference not in FLAT_DECISION_REFERENCES:
        raise ValueError("decision_reference must be one of "
                         f"{', '.join(FLAT_DECISION_REFERENCES)}; got {decision_reference!r}")
    if uncertainty is not None and tolerance is None:
        raise ValueError(f"an uncertainty needs a tolerance: the decision compares "
                         f"{_PARAMS[feature][0]} with T - U and T + U")
    digits = _check_digits(digits)
    meta = check_meta(meta)
    meta_part = dict(meta).get("part")
    if part is not None and meta_part is not None and str(part) != meta_part:
        raise ValueError(f"part {part!r} and meta part {meta_part!r} differ: give one")
    part = meta_part if part is None else part
    src = raw if raw is not None else points
    resolution = _resolution(src.text)
    notes = list(notes) + [WARNING_PREFIX + w for w in
                           coarse_resolution_warning(feature, results, resolution, units)]
    doc = form_report(feature, points, results, notes, raw)
    decision = None
    if tolerance is not None:
        decision = decide_flat(decision_reference, results.get(decision_reference),
                               tolerance, uncertainty, units=units, form_units=form_units)
    return FlatReport(
        feature=feature, document=doc, values=np.asarray(points.values, dtype=float),
        results=dict(results), units=units, form_units=form_units, decision=decision,
        meta=meta, digits=digits, part=part, date=date, resolution=resolution,
        library_version=__version__,
        environment=tuple((str(a), str(b)) for a, b in
                          (environment if environment is not None else _environment())))


# ---------------------------------------------------------------------------- text

def _computation(report: FlatReport) -> str:
    d = report.decision
    if d.computation is None:
        return (f"{d.reference}: a fit, no certificate" if d.value is not None else
                f"{d.reference} not evaluated")
    if d.computation == Verdict.CERTIFIED.value and d.value_proved:
        return f"{d.reference} {d.computation}: the zone is proved minimal for these points"
    if d.computation == Verdict.CERTIFIED.value:
        return (f"{d.reference} {d.computation} (a zone measured along an axis); the "
                "ISO minimum-zone width is computed, not proved")
    return f"{d.reference} {d.computation}: the value is the solver's, not proved"


def _decision_rows(report: FlatReport, symbols: bool = False, *, name: str | None = None,
                   q=None, bracket=None, computation=None) -> list[tuple[str, str]]:
    """``(label, text)`` rows of the decision: limit, zones, value, computation, part
    (units as codes, ``um``, or with ``symbols`` as printed in the HTML, ``\u00b5m``);
    shared with the 3-D element reports, which give the value's ``name`` (default the
    report's first parameter), ``q`` how a length is printed (default rounded half to even
    to the form's decimals), ``bracket(d, unit)`` the text of a proved bracket (default
    rounded like the value) and the ``computation`` row's text."""
    d = report.decision
    t = report.parameter_names[0] if name is None else name
    unit, nd = (UNIT_SYMBOLS[d.units] if symbols else d.units), report.form_decimals
    if q is None:
        def q(x):
            return "-" if x is None else round_half_even(x, nd)
    if bracket is None:
        def bracket(d, unit):
            return f" (proved bracket [{q(d.lower)}, {q(d.upper)}] {unit}, rounded)"

    u_text = (f"U = {_exact_text(d.uncertainty)} {unit} (expanded, k = 2)"
              if d.uncertainty_given else
              "U not given (taken as 0: the decision ignores measurement uncertainty)")
    rows = [("tolerance", f"T = {_exact_text(d.tolerance)} {unit}; {u_text}"),
            ("zones", f"conformance {t} <= T - U = {_exact_text(d.conformance_limit)} {unit}; "
                      f"nonconformance {t} > T + U = {_exact_text(d.nonconformance_limit)} "
                      f"{unit}")]
    if d.value is not None:
        value = f"{t} = {q(d.value)} {unit}"
        value += (bracket(d, unit) if d.value_proved else
                  f" (computed; with its rounding allowance [{q(d.lower)}, {q(d.upper)}] "
                  f"{unit}, not proved)")
        rows.append(("value", value))
    rows.append(("computation", _computation(report) if computation is None else computation))
    rows.append(("part", f"{d.result}: {d.reason} (ISO 14253-1:2017)"))
    return rows


def _columns(rows, right=(1, 2, 3)) -> list[str]:
    """Lines of a table: the columns in ``right`` right-aligned, the others left."""
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    return ["  ".join(c.rjust(widths[i]) if i in right else c.ljust(widths[i])
                      for i, c in enumerate(r)).rstrip() for r in rows]


def _to_text(report: FlatReport) -> str:
    """Header, warnings, the references (point in the input unit by the rounding rule,
    direction or normal to 9 decimals, the zone width in the form unit), the parameters,
    contacts, units, rounding, the decision and the notes."""
    doc = report.document
    names = report.parameter_names
    axis_key = "direction" if report.feature == "line" else "normal"
    lines = [f"{report.feature}: {doc['n_points']} points from {doc['source']} "
             f"(input sha256 {doc['input_sha256'][:16]}...)"]
    lines.extend(meta_lines(report))
    lines.extend(f"WARNING: {w}" for w in report.warnings)
    lines.append("")
    rows = [("ref", f"point / {report.units}", axis_key,
             f"{report.value_key} / {report.form_units}", "verdict")]
    params = []
    for name, e in doc["references"].items():
        if not e["evaluated"]:
            rows.append((name, "-", "-", "-", "not evaluated"))
            continue
        rows.append((name, "(" + ", ".join(report.fmt(c) for c in e["point"]) + ")",
                     "(" + ", ".join(fixed_point(c, 9) for c in e[axis_key]) + ")",
                     report.fmt_form(e[report.value_key]), e.get("verdict") or "n/a"))
        if e.get("parameters"):
            params.append((name,) + tuple(report.fmt_form(e["parameters"][k]) for k in names))
    lines.extend(_columns(rows, right=(1, 2, 3)))
    lines.append("")
    std = _ISO[report.feature][0]
    if params:
        lines.append(f"{'/'.join(names)} / {report.form_units} ({std}, 3.2.3-3.2.6; about each "
                     "reference, positive along its normal; computed, not proved: a certified "
                     "MZ's certificate covers its width only):")
        lines.extend("  " + r for r in _columns([("ref",) + names] + params, right=(1, 2, 3, 4)))
    cont = [f"{n} {e['contacts']}" for n, e in doc["references"].items()
            if e["evaluated"] and n != "LS"]
    if cont:
        lines.append("contacts (0-based, input order): " + "; ".join(cont))
    lines.append(f"units: input {report.units} (points and the certificates, as given; no "
                 "conversion inside a certificate)"
                 + ("" if report.form_units == report.units else
                    f"; {'/'.join(names)} and the decision in {report.form_units}, converted "
                    f"exactly ({UNIT_DEFINITIONS})"))
    lines.append(_rounding_line(report))
    d = report.decision
    if d is not None:
        lines.append(f"decision on the {d.reference} {names[0]} ({d.units}):")
        lines.extend(f"  {label:<13} {text}" for label, text in _decision_rows(report))
    notes = _notes(report)
    if notes:
        lines.append("notes:")
        lines.extend(f"  - {n}" for n in notes)
    return "\n".join(lines)


def _rounding_line(report: FlatReport) -> str:
    """What sets the printed decimals (the roundness report's rule), in one line."""
    if report.digits is not None:
        return (f"lengths rounded to {report.digits} decimals as asked (--digits), not by the "
                "rule; ties to even (ISO 80000-1:2009, Annex B, rule A); the JSON keeps full "
                "precision")
    u = report.uncertainty
    if report.resolution is not None and report.decimals == rule_decimals(0, report.resolution):
        basis = f"the input's reading resolution {report.resolution} {report.units}"
    else:
        basis = (f"the proved numerical uncertainty u <= {_quoted_uncertainty(u)} "
                 f"{report.units}")
    text = (f"rounding: points to {report.decimals} decimals, {report.parameter_names[0]} and "
            f"the parameters in {report.form_units} to {report.form_decimals}, set by {basis}")
    if report.measurement_uncertainty is not None:
        text += (f" and, for the form values, the expanded uncertainty U = "
                 f"{_exact_text(report.measurement_uncertainty)} {report.form_units} (GUM "
                 "JCGM 100:2008, 7.2.6)")
    return text + "; ties to even (ISO 80000-1:2009, Annex B, rule A); JSON full precision"


# ---------------------------------------------------------------------------- JSON

def _to_json(report: FlatReport, *, parameter: str | None = None,
             rule: str | None = None) -> dict:
    """The report's JSON document with ``meta``, ``units`` and ``decision``; shared with the
    3-D element reports, which give the decided ``parameter``'s name and the ``rule``."""
    doc = dict(report.document)
    doc["meta"] = dict(report.meta)
    doc["units"] = {"input": report.units, "lengths": report.units,
                    "form": report.form_units, "definitions": UNIT_DEFINITIONS}
    d = report.decision
    if d is None:
        doc["decision"] = None
        return doc

    def fl(x):
        return None if x is None else float(x)

    doc["decision"] = {
        "reference": d.reference, "units": d.units,
        "parameter": report.parameter_names[0] if parameter is None else parameter,
        "value": fl(d.value), "bounds": None if d.value is None else [fl(d.lower), fl(d.upper)],
        "value_proved": d.value_proved, "computation": d.computation,
        "tolerance": fl(d.tolerance), "uncertainty": fl(d.uncertainty),
        "uncertainty_given": d.uncertainty_given, "coverage_factor": 2,
        "conformance_limit": fl(d.conformance_limit),
        "nonconformance_limit": fl(d.nonconformance_limit),
        "rule": flat_decision_rule(report.feature) if rule is None else rule,
        "result": d.result, "reason": d.reason}
    return doc


# ---------------------------------------------------------------------------- HTML

def _notes(report: FlatReport) -> list[str]:
    """The notes of the input and of every reference that is not a certified zone."""
    out = list(report.document["notes"])
    for name, e in report.document["references"].items():
        if not e["evaluated"]:
            out.append(f"{name} not evaluated: {e['reason']}")
        elif name == "LS":
            out.append("LS: no certificate (a least-squares fit is not a zone)")
        elif "bracket" in e:
            lo, hi = e["bracket"]
            out.append(f"{name}: certified bracket {lo!r} <= minimum-zone straightness <= "
                       f"{hi!r} (a spatial line: the exact optimum is not solved)")
        elif e["verdict"] != Verdict.CERTIFIED.value:
            out.append(f"{name} {e['verdict']}: {e['verification']['reason']}")
        if e.get("measured_along"):
            out.append(f"{name}: the zone's width is measured along {e['measured_along']} "
                       "(not the ISO perpendicular minimum zone)")
    return out


def _status(report: FlatReport, name: str) -> str:
    e = report[name]
    t = report.parameter_names[0]
    if name == "MZ" and e.get("verdict") == Verdict.CERTIFIED.value:
        return f"{t} certified (the zone is proved minimal for these points); the others computed"
    return "computed (not proved)"


def _plot_html(report: FlatReport, w) -> None:
    from ._flat_plot import map_geometry, map_svg, profile_geometry, profile_svg

    unit = _e(UNIT_SYMBOLS[report.form_units])
    if report.feature == "line":
        geom = profile_geometry(report)
        if geom is None:
            w('<section><h2>Profile</h2><p class="small">No profile plot for a spatial '
              "line: its deviations are distances from an axis, without a sign.</p></section>")
            return
        w("<section>")
        w("<h2>Profile</h2>")
        w(profile_svg(geom, report))
        w(f'<p class="small">Deviation of every point from the LS line (positive along its '
          f"normal), in {unit}, against its position along the line; the two MZ lines bound "
          "the minimum zone (their distance is the MZ STRt), the dashed line is the LS line. "
          "The deviation axis is magnified (scale below the plot).</p>")
        w("</section>")
        return
    geom = map_geometry(report)
    if geom is None:  # pragma: no cover - a plane report always has its MZ plane
        return
    w("<section>")
    w("<h2>Deviation map</h2>")
    w('<div class="plots">')
    w(map_svg(geom, report))
    width = report.fmt_form(geom.width)
    w(f'<div class="plot-side"><p>MZ zone: two parallel planes {_e(width)} {unit} apart '
      f"(the MZ FLTt); colour: each point's deviation from the zone's median plane, from "
      f"\u2212{_e(report.fmt_form(geom.width / 2))} to +{_e(report.fmt_form(geom.width / 2))} "
      f"{unit}. Positions are in-plane coordinates of the MZ plane (its x axis the input's x "
      "axis projected onto it), true to scale."
      + ("" if geom.triangles is not None else
         " Too many points to triangulate: dots only.") + "</p></div>")
    w("</div>")
    w("</section>")


#: the references table's numbers may wrap (long coordinates)
_NUM_WRAP = "#references td.num { white-space: normal; word-break: break-all; }"


def warnings_section(warnings) -> list[str]:
    """The *Warnings* section of the line, plane and 3-D element pages (none: nothing).

    Examples
    --------
    >>> warnings_section(["short <arc>"])
    ['<section id="warnings"><h2>Warnings</h2><ul><li><b>short &lt;arc&gt;</b></li></ul></section>']
    """
    if not warnings:
        return []
    return ['<section id="warnings"><h2>Warnings</h2><ul>'
            + "".join(f"<li><b>{_e(x)}</b></li>" for x in warnings) + "</ul></section>"]


def header_table(report, given, form) -> list[str]:
    """The page's header table: part and date, source and points (with the reading
    resolution), the input's SHA-256, the units (``given``: what is in the input's unit;
    ``form``: the name of the form value) and the metadata.

    Examples
    --------
    >>> import tolerance
    >>> rep = tolerance.straightness([["0", "0"], ["1", "0.5"], ["2", "0"], ["3", "0.25"]])
    >>> [row[:30] for row in header_table(rep, "points", "STRt")][3]
    '<tr><th>Input SHA-256</th><td '
    """
    doc = report.document
    unit, form_unit = UNIT_SYMBOLS[report.units], UNIT_SYMBOLS[report.form_units]
    pts = f"{doc['n_points']} ({_e(doc['exact_input'])}"
    if report.resolution:
        pts += f"; finest reading resolution {_e(report.resolution)} {_e(unit)}"
    pts += ")"
    return ['<table class="meta" id="header">',
            f"<tr><th>Part / drawing</th><td>{_fill(report.part)}</td>"
            f"<th>Date</th><td>{_fill(report.date)}</td></tr>",
            f'<tr><th>Source</th><td class="mono">{_e(doc["source"] or "(not given)")}</td>'
            f"<th>Points</th><td>{pts}</td></tr>",
            f'<tr><th>Input SHA-256</th><td class="mono" colspan="3">'
            f'{_e(doc["input_sha256"])}</td></tr>',
            f'<tr><th>Units</th><td colspan="3" id="units">input {_e(unit)} ({_e(given)}, as '
            f"given: no conversion inside a certificate); {_e(form)} in {_e(form_unit)}"
            + ("" if report.units == report.form_units else
               f", converted exactly ({_e(UNIT_DEFINITIONS)})") + "</td></tr>",
            *meta_rows(report.meta), "</table>"]


def notes_section(notes) -> list[str]:
    """The *Notes* section (no notes: nothing).

    Examples
    --------
    >>> notes_section(["a < b"])
    ['<section><h2>Notes</h2><ul><li>a &lt; b</li></ul></section>']
    """
    if not notes:
        return []
    return ["<section><h2>Notes</h2><ul>" + "".join(f"<li>{_e(n)}</li>" for n in notes)
            + "</ul></section>"]


def provenance_section(report, methods) -> list[str]:
    """The *Provenance* section: software versions, ``methods`` (HTML), the schema and the
    points' SHA-256, the rounding rule.

    Examples
    --------
    >>> import tolerance
    >>> rep = tolerance.straightness([["0", "0"], ["1", "0.5"], ["2", "0"], ["3", "0.25"]])
    >>> provenance_section(rep, "LS, MZ")[1]
    '<h2>Provenance</h2>'
    """
    doc = report.document
    versions = [f"tolerance {_e(report.library_version)}"] + [
        f"{_e(k)} {_e(v)}" for k, v in report.environment]
    return ["<section>", "<h2>Provenance</h2>", '<table class="meta" id="provenance">',
            f"<tr><th>Software</th><td>{', '.join(versions)}</td></tr>",
            f"<tr><th>Methods</th><td>{methods}</td></tr>",
            f"<tr><th>Data</th><td>schema {_e(doc['schema'])}; points SHA-256 "
            f"<span class='mono'>{_e(doc['points_sha256'])}</span></td></tr>",
            f"<tr><th>Rounding</th><td>{_e(_ROUNDING_RULE)}; the JSON output "
            "(<span class='mono'>--json</span>) keeps full precision</td></tr>",
            "</table>", "</section>"]


def verification_section(refs, note, label=None) -> list[str]:
    """The *Verification* section: each verified reference of the document ``refs`` with
    its verdict, the proved bracket unrounded (``label(name)``, if given, names what it
    bounds), the slack, what was proved and the arithmetic; ``note`` under the table.

    Examples
    --------
    >>> refs = {"MZ": {"verification": {"verdict": "certified", "reason": "r < s",
    ...         "lower_bound": 0.5, "upper_bound": 0.5, "slack": 1e-16, "arithmetic": "exact"}}}
    >>> html = "".join(verification_section(refs, "note"))
    >>> "\u2265 0.5<br>\u2264 0.5" in html, "r &lt; s" in html
    (True, True)
    """
    out = ["<section>", "<h2>Verification</h2>",
           '<table id="verification"><tr><th>Reference</th><th>Proved bracket on the '
           "optimum</th><th>Slack</th><th>What was proved</th></tr>"]
    verified = [(n, e) for n, e in refs.items() if e.get("verification")]
    for n, e in verified:
        ver = e["verification"]
        slack = "-" if ver.get("slack") is None else f"{float(ver['slack']) + 0.0:.3g}"
        what = label(n) if label is not None else ""
        out.append(
            f"<tr><td>{_e(n)} <span class='{_e(ver['verdict'])}'>{_e(ver['verdict'])}</span>"
            f"</td><td class=\"num\">" + (f"<span class='small'>{_e(what)}</span><br>"
                                           if what else "")
            + f"\u2265 {_e(_float_repr(ver.get('lower_bound')))}<br>"
            f"\u2264 {_e(_float_repr(ver.get('upper_bound')))}</td>"
            f'<td class="num">{_e(slack)}</td><td>{_e(ver["reason"])}'
            f"<br><span class='small'>arithmetic: {_e(ver.get('arithmetic', ''))}</span>"
            "</td></tr>")
    if not verified:
        out.append("<tr><td colspan='4'>no certificate was issued</td></tr>")
    return out + ["</table>", f'<p class="small">{_e(note)}</p>', "</section>"]


def decision_section(d, name, rows, rule) -> list[str]:
    """The *Decision* section of the decision ``d`` on the form value ``name``: its
    ``(label, text)`` rows (the ``part`` row's result in bold) and the ``rule``.

    Examples
    --------
    >>> import tolerance
    >>> rep = tolerance.straightness([["0", "0"], ["1", "0.5"], ["2", "0"], ["3", "0.25"]],
    ...                              tolerance="0.6")
    >>> html = decision_section(rep.decision, "STRt", [("part", "conformance proved: x")], "R")
    >>> html[1], html[3]
    ('<h2>Decision on the MZ STRt</h2>', '<tr><th>Part</th><td><b class="result">conformance proved</b>: x</td></tr>')
    """
    out = ["<section>", f"<h2>Decision on the {_e(d.reference)} {_e(name)}</h2>",
           '<table class="meta" id="decision">']
    for label, text in rows:
        cell = (f'<b class="result">{_e(d.result)}</b>{_e(text[len(d.result):])}'
                if label == "part" else _e(text))
        out.append(f"<tr><th>{_e(label.capitalize())}</th><td>{cell}</td></tr>")
    return out + [f'<tr><th>Rule</th><td class="small">{_e(rule)}</td></tr>', "</table>",
                  "</section>"]


def _to_html(report: FlatReport) -> str:
    std, ls_term, mz_term, what = _ISO[report.feature]
    doc = report.document
    names = report.parameter_names
    unit, form_unit = UNIT_SYMBOLS[report.units], UNIT_SYMBOLS[report.form_units]
    title = f"{what.capitalize()} evaluation report"
    out: list[str] = []
    w = out.append
    out += page_start(title, doc["source"], _NUM_WRAP)
    w(f"<h1>{_e(title)} <span class='small'>{_e(std)} least-squares and minimum-zone "
      f"references and {_e('/'.join(names))}; the minimum zone checked by a solver-free "
      "verifier (the computation verdicts concern the points, not the part)</span></h1>")
    out += header_table(report, "points and the certificates", "/".join(names))
    out += warnings_section(report.warnings)
    refs = doc["references"]
    axis_key = "direction" if report.feature == "line" else "normal"
    axes = "xyz"[:doc["dim"]]
    w("<section>")
    w(f"<h2>Reference {'lines' if report.feature == 'line' else 'planes'}</h2>")
    w('<table id="references">')
    w(f"<tr><th>Reference<br><span class='small'>{_e(std)}</span></th>"
      + "".join(f"<th>Point {a}</th>" for a in axes)
      + f"<th>{_e(axis_key.capitalize())}</th><th>{_e(names[0])}</th>"
      "<th>Computation<br><span class='small'>certificate verdict</span></th></tr>")
    w('<tr class="units"><th>unit</th>' + "".join(f"<th>{_e(unit)}</th>" for _ in axes)
      + f"<th>1</th><th>{_e(form_unit)}</th><th></th></tr>")
    for name, e in refs.items():
        term, clause = (ls_term if name == "LS" else mz_term)
        label = (f"<b>{_e(name)}</b> <span class='small'>{_e(clause)} {_e(term)}</span>"
                 if name in ("LS", "MZ") else f"<b>{_e(name)}</b> <span class='small'>along "
                 f"{_e(e.get('measured_along', ''))}</span>")
        if not e["evaluated"]:
            w(f"<tr><td class='ref'>{label}</td>" + "<td class='num'>-</td>" * (len(axes) + 2)
              + "<td>not evaluated</td></tr>")
            continue
        verdict = e.get("verdict") or "n/a"
        w(f"<tr><td class='ref'>{label}</td>"
          + "".join(f'<td class="num">{_e(report.fmt(c))}</td>' for c in e["point"])
          + f'<td class="num">({_e(", ".join(f"{c + 0.0:.9f}" for c in e[axis_key]))})</td>'
          f'<td class="num">{_e(report.fmt_form(e[what]))}</td>'
          f'<td class="{_e(verdict.split()[0])}">{_e(verdict)}</td></tr>')
    w("</table>")
    u = report.uncertainty
    if report.digits is not None:
        rounding = (f"Lengths rounded to {report.digits} decimals as asked "
                    "(<span class='mono'>--digits</span>), not by the uncertainty rule.")
    else:
        basis = (f"the input's reading resolution {_e(report.resolution)} {_e(unit)}"
                 if report.resolution is not None and
                 report.decimals == rule_decimals(0, report.resolution) else
                 f"the proved numerical uncertainty u \u2264 {_e(_quoted_uncertainty(u))} "
                 f"{_e(unit)}")
        if report.measurement_uncertainty is not None:
            basis += (f"; {_e('/'.join(names))} by the expanded uncertainty U = "
                      f"{_e(_exact_text(report.measurement_uncertainty))} {_e(form_unit)}")
        rounding = (f"Points in {_e(unit)} to {report.decimals} decimals, {_e('/'.join(names))} "
                    f"in {_e(form_unit)} to {report.form_decimals} decimals, set by {basis} "
                    "(rule under Provenance).")
    w(f'<p class="small">{rounding} {_e(names[0])} ({_e(std)}, 3.2.3): the peak-to-valley '
      "deviation, the width of the zone about the reference.</p>")
    params = [(n, e["parameters"]) for n, e in refs.items() if e.get("parameters")]
    if params:
        w('<table id="parameters"><tr><th>Reference</th>'
          + "".join(f"<th>{_e(k)}</th>" for k in names) + "<th>Status</th></tr>")
        w('<tr class="units"><th></th>' + f"<th>{_e(form_unit)}</th>" * 4 + "<th></th></tr>")
        for n, p in params:
            w(f"<tr><td>{_e(n)}</td>" + "".join(
                f'<td class="num">{_e(report.fmt_form(p[k]))}</td>' for k in names)
              + f"<td class='small'>{_e(_status(report, n))}</td></tr>")
        w("</table>")
        w(f'<p class="small">{_e(std)}, 3.2.3-3.2.6: local deviations e about each '
          "reference, positive along its normal (about the MZ: from its median); "
          f"{_e(names[0])} = {_e(names[1])} + {_e(names[2])}, {_e(names[1])} = max e, "
          f"{_e(names[2])} = \u2212min e, {_e(names[3])} = root mean square of e.</p>")
    w("</section>")

    if report.decision is not None:
        out += decision_section(report.decision, names[0], _decision_rows(report, symbols=True),
                                flat_decision_rule(report.feature))

    _plot_html(report, w)

    cont = [(n, e["contacts"]) for n, e in refs.items() if e["evaluated"] and n != "LS"]
    if cont:
        w("<section>")
        w("<h2>Contact points</h2>")
        w('<p id="contacts">' + " &nbsp;\u00b7&nbsp; ".join(
            f"<b>{_e(n)}</b> <span class='mono'>{_e(', '.join(map(str, idx)))}</span>"
            for n, idx in cont)
          + "<br><span class='small'>0-based indices into the points in input order."
          "</span></p>")
        w("</section>")

    out += verification_section(
        refs, "Bracket: the verifier's rigorous bounds on the optimal zone width, rounded "
        f"outward, shown unrounded, in {unit} (a certificate is about the data as given). "
        "The verifier calls no solver and decides every comparison on the input exactly as "
        "given.")

    out += notes_section(_notes(report))

    methods = (f"LS orthogonal least squares, {_e(std)}, {ls_term[1]} ({ls_term[0]}); MZ "
               f"minimum zone (perpendicular width), {_e(std)}, {mz_term[1]} ({mz_term[0]})")
    out += provenance_section(report, methods)
    out += approval_section()
    return "\n".join(out) + "\n"


# ---------------------------------------------------------------------------- PDF

#: the page (inches), the body's monospace size (points) and characters per line at it
_A4 = (8.27, 11.69)
_FONT = 6.2
_WRAP = 118


def _to_pdf(report: FlatReport) -> bytes:
    """One A4 page (more when the text is longer): title, header, the plot (vector), the
    text report; fonts embedded (TrueType), no creation date (same report, same bytes)."""
    from ._flat_plot import draw_plot

    std, _, _, what = _ISO[report.feature]
    body = wrap_lines(report_header_lines(report) + [""] + _to_text(report).splitlines(),
                      _WRAP)
    sub = (f"{std} LS and MZ references, {'/'.join(report.parameter_names)}; the minimum "
           "zone checked by a solver-free verifier (the computation verdicts concern the "
           "points, not the part)")
    return pdf_pages(report, f"{what.capitalize()} evaluation report", sub,
                     f"{what} ({std})", body, _FONT,
                     lambda fig, top: draw_plot(fig, report, top),
                     f"tolerance {report.library_version}; "
                     + ", ".join(f"{k} {v}" for k, v in report.environment))


def report_header_lines(report) -> list[str]:
    """The PDF's header lines: part and date (blank lines to write on), the hashes."""
    doc = report.document
    return [f"part / drawing: {report.part or '________________________'}    "
            f"date: {report.date or '____________'}",
            f"input sha256 {doc['input_sha256']}", f"points sha256 {doc['points_sha256']}"]


def wrap_lines(lines, width) -> list[str]:
    """Each line wrapped to ``width`` characters, continuations indented 4 more.

    Examples
    --------
    >>> wrap_lines(["  a bb ccc dd", ""], 9)
    ['  a bb', '      ccc', '      dd', '']
    """
    out = []
    for line in lines:
        indent = len(line) - len(line.lstrip())
        out.extend(textwrap.wrap(line, width, subsequent_indent=" " * (indent + 4),
                                 break_long_words=True, break_on_hyphens=False) or [""])
    return out


def pdf_pages(report, title, sub, subject, body, font, draw, footer) -> bytes:
    """A4 pages as PDF bytes (matplotlib; TrueType fonts embedded, vector paths, no
    creation date): the title and ``sub`` on the first, ``draw(fig, top)`` below them (it
    returns the new top), then the monospace ``body`` lines at ``font`` points, continued
    on as many pages as they need, ``footer`` and the page number at each page's foot."""
    try:
        import matplotlib
        from matplotlib.backends.backend_pdf import PdfPages
        from matplotlib.figure import Figure
    except ImportError:  # pragma: no cover - matplotlib is in the test extra
        from ._pdf import PDF_EXTRA

        raise ImportError(f"the PDF report needs matplotlib: {PDF_EXTRA}") from None
    meta = {"Title": f"{title} - {report.document['source'] or 'points'}",
            "Subject": f"{subject}; " + (f"decision: {report.decision.result}"
                                         if report.decision else "no decision"),
            "Creator": f"tolerance {report.library_version}", "Producer": "matplotlib",
            "CreationDate": None}
    line_h = font * 1.3 / 72 / _A4[1]
    buf = io.BytesIO()
    rc = {"pdf.fonttype": 42, "font.family": "DejaVu Sans", "path.simplify": False}
    with matplotlib.rc_context(rc), PdfPages(buf, metadata=meta) as pdf:
        remaining, page = list(body), 0
        while page == 0 or remaining:
            fig = Figure(figsize=_A4)
            top = 0.965
            if page == 0:
                fig.text(0.06, top, title, fontsize=13, weight="bold", va="top")
                fig.text(0.06, top - 0.022, "\n".join(textwrap.wrap(sub, 150)), fontsize=6.5,
                         va="top", linespacing=1.3)
                top = draw(fig, top - 0.055)
            n_lines = max(1, int((top - 0.04) / line_h))
            chunk, remaining = remaining[:n_lines], remaining[n_lines:]
            fig.text(0.05, top, "\n".join(chunk), family="DejaVu Sans Mono", fontsize=font,
                     va="top", linespacing=1.3)
            fig.text(0.05, 0.018, f"{footer}; page {page + 1}", fontsize=5, color="#444444")
            pdf.savefig(fig)
            page += 1
    return buf.getvalue()
