"""The sphere, cylinder and cone report: one model (:class:`ElementReport`) around the
``tolerance.sphere/1`` / ``tolerance.cylinder/1`` / ``tolerance.cone/1`` document of
:func:`tolerance.report.element_report`, rendered as text, JSON, HTML (with a developed
deviation map as SVG) and PDF (the same map, vector).

It adds what the roundness and flatness reports carry, from the same modules: the units
(``_decision.py``), an ISO 14253-1 decision on the form (sphericity, cylindricity or
conicity), metadata (``_meta.py``), the rounding rule (``_rounding.py``, by way of
:func:`tolerance.report._flat_report.rule_decimals`), part, date, provenance and
signature lines.  The *computation* (is the zone proved minimal for these points?) and the
*part* (does its form conform?) are stated apart.

Decision (ISO 14253-1:2017 default rule), on the form of ``decision_reference`` (``"MZ"``,
the ISO 12180-2 / ISO 1101 default association, or ``"LS"``, ``"MC"``, ``"MI"``) against
the upper limit ``T`` with the expanded uncertainty ``U`` (k = 2), exactly (rationals), on
a bracket ``[lo, hi]`` of the minimum-zone form: for the MZ reference whose verification
is ``certified`` or ``undecided`` (not refuted), the verifier's proved bracket
``[lower_bound, upper_bound]`` taken from the verification object itself (never from a
document that could have been edited); otherwise (the LS, MC, MI, a refuted or missing
certificate) the computed form widened by ``2**-48 (|point| + r_outer + form)``, not
proved (``value_proved`` false).  Conformance is proved only if ``hi <= T - U``,
nonconformance only if ``lo > T + U``; anything else is not provable.  An ``undecided``
bracket is "proved bounds, optimum not decided": it may still prove either decision when
it lies wholly on one side.
"""

from __future__ import annotations

import math
import textwrap
from dataclasses import dataclass
from fractions import Fraction
import numpy as np

from reference import Verdict

from ._circle import _environment, _resolution
from ._decision import (NOT_PROVED, UNIT_DEFINITIONS, UNIT_SYMBOLS, Decision, _unit,
                        check_limits, classify, unit_factor)
from ._element import ELEMENTS, contacts_text, element_report, format_element_report
from ._flat_plot import _ticks, colour
from ._flat_report import (FlatReport, _check_digits, _length, decision_section,
                           header_table, notes_section, numerical_uncertainty, pdf_pages,
                           provenance_section, report_header_lines, verification_section,
                           warnings_section, wrap_lines)
from ._flat_report import _decision_rows as _flat_decision_rows, _to_json as _flat_to_json
from ._html import APPROVAL_ROLES, _e, approval_section, columns, page_start
from ._meta import check_meta
from ._text import meta_lines

__all__ = ["ElementReport", "element_full_report", "decide_element", "verdict_meaning",
           "ELEMENT_DECISION_REFERENCES", "element_deviations"]

#: the references a decision may be about
ELEMENT_DECISION_REFERENCES = ("MZ", "LS", "MC", "MI")


def verdict_meaning(verdict, bounds=None) -> str:
    """What a reference's verdict says, in words (printed beside it in every rendering).

    Examples
    --------
    >>> from tolerance.report._element_report import verdict_meaning
    >>> verdict_meaning("undecided", [0.0, 0.004])
    'proved bounds, optimum not decided'
    >>> verdict_meaning(None)
    'a fit, no certificate'
    """
    if verdict is None:
        return "a fit, no certificate"
    if verdict == Verdict.CERTIFIED.value:
        return ("proved optimal for these points (the bracket closed to the verifier's slack)"
                if bounds else "proved optimal for these points")
    if verdict == Verdict.UNDECIDED.value:
        return ("proved bounds, optimum not decided" if bounds else
                "not proved either way (the verifier could not decide)")
    return "the certificate was refuted: the value is not proved"


def _proved_bracket(name, res):
    """``(lo, hi)`` floats of the verifier's proved bracket on the minimum-zone form, or
    ``None``: only the MZ reference, a verification that is not refuted, finite bounds with
    ``0 <= lo <= hi``; a verification that proves only the upper bound (the zone holds
    every point) gives ``lo = 0`` (every zone width is >= 0)."""
    if name != "MZ" or res is None or isinstance(res, BaseException):
        return None
    ver = getattr(res, "verification", None)
    if ver is None or ver.verdict not in (Verdict.CERTIFIED, Verdict.UNDECIDED):
        return None
    lo, hi = (0.0 if ver.lower_bound is None else ver.lower_bound), ver.upper_bound
    if hi is None:
        return None
    lo, hi = float(lo), float(hi)
    if not (math.isfinite(lo) and math.isfinite(hi) and 0.0 <= lo <= hi):
        return None
    return lo, hi


def decide_element(name, res, tolerance, uncertainty=None, *, units="mm",
                   form_units=None) -> Decision:
    """The ISO 14253-1 decision on the form of one sphere, cylinder or cone reference
    (module docstring: proved only on the verifier's bracket of the MZ reference).

    Parameters
    ----------
    name : {"MZ", "LS", "MC", "MI"}
    res : SphereResult, CylinderResult, ConeResult, exception or None
        An exception or ``None``: not evaluated (not provable).
    tolerance, uncertainty : number, decimal str, Decimal or Fraction
        ``T`` and ``U`` in ``form_units``, exactly; ``uncertainty=None`` is ``U = 0``, said.
    units, form_units : {"in", "mm", "um"}

    Returns
    -------
    Decision

    Examples
    --------
    >>> import reference
    >>> from tolerance.report._element_report import decide_element
    >>> pts = reference.validate_points([[1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, -1, 0],
    ...                                  [0, 0, 1], [0, 0, -1.01], [0.6, 0.0, 0.8]], dim=3)
    >>> mz = reference.minimum_zone_sphere(pts)
    >>> [decide_element("MZ", mz, t, "0.001").result for t in ("0.02", "0.0055", "0.003")]
    ['conformance proved', 'not proved either way', 'nonconformance proved']
    """
    form_units = units if form_units is None else form_units
    factor = unit_factor(units, form_units)
    t, u = check_limits(tolerance, uncertainty)
    args = dict(reference=name, units=form_units, tolerance=t, uncertainty=u,
                uncertainty_given=uncertainty is not None)
    evaluated = res is not None and not isinstance(res, BaseException)
    ver = getattr(res, "verification", None) if evaluated else None
    verdict = None if ver is None else ver.verdict.value
    form = float(res.form) if evaluated else math.nan
    if not math.isfinite(form):
        why = (f"{name} not evaluated" + (f": {res}" if res is not None else "")
               if not evaluated else f"{name}: the form is not a finite number")
        return Decision(value=None, lower=None, upper=None, value_proved=False,
                        computation=verdict, result=NOT_PROVED, reason=why, **args)
    value = Fraction(form) * factor
    where = res.center if hasattr(res, "center") else res.axis_point
    size = float(getattr(res, "r_outer", getattr(res, "distance", 0.0)))
    mag = sum(abs(Fraction(float(c))) for c in where) + abs(Fraction(size)) + Fraction(form)
    allowance = Fraction(2) ** -48 * mag * factor
    lo, hi = max(value - allowance, Fraction(0)), value + allowance
    bracket = _proved_bracket(name, res)
    proved = bracket is not None
    if proved:
        lo, hi = Fraction(bracket[0]) * factor, Fraction(bracket[1]) * factor
    what = ("the proved bracket" if proved else
            "the computed value (with its rounding allowance)")
    result, why = classify(lo, hi, t, u, what)
    return Decision(value=value, lower=lo, upper=hi, value_proved=proved,
                    computation=verdict, result=result, reason=why, **args)


def element_deviations(element, values, entry):
    """``(deviations, angle in degrees, second coordinate)`` of every point about the
    reference ``entry`` (a document entry): the signed radial deviation from the middle of
    the zone (``r - (r_inner + r_outer) / 2`` for a sphere or cylinder, the orthogonal
    distance ``rho cos(psi) - h sin(psi) - s`` minus its mid-range for a cone), and the
    developed position: the angle about the axis and the position ``h`` along it (a
    cylinder or cone), or the longitude and the latitude about the centre (a sphere), in
    degrees.  Computed in float64 for the plot: a picture, not a proof.

    Examples
    --------
    >>> import numpy as np
    >>> from tolerance.report._element_report import element_deviations
    >>> P = np.array([[2.0, 0, 0], [0, 1.0, 0], [0, 0, 1.5]])
    >>> dev, lon, lat = element_deviations("sphere", P, {"center": [0, 0, 0],
    ...                                    "r_inner": 1.0, "r_outer": 2.0})
    >>> dev.tolist(), lon.tolist(), lat.tolist()
    ([0.5, -0.5, 0.0], [0.0, 90.0, 0.0], [0.0, 0.0, 90.0])
    """
    P = np.asarray(values, dtype=float)
    if element == "sphere":
        d = P - np.asarray(entry["center"], dtype=float)
        r = np.sqrt(np.einsum("ij,ij->i", d, d))
        dev = r - 0.5 * (entry["r_inner"] + entry["r_outer"])
        lon = np.degrees(np.arctan2(d[:, 1], d[:, 0])) % 360.0
        lat = np.degrees(np.arcsin(np.clip(d[:, 2] / np.where(r > 0, r, 1.0), -1.0, 1.0)))
        return dev, lon, lat
    x0 = np.asarray(entry["axis"]["point"], dtype=float)
    a = np.asarray(entry["axis"]["direction"], dtype=float)
    a = a / np.linalg.norm(a)
    q = P - x0
    h = q @ a
    radial = q - h[:, None] * a
    rho = np.sqrt(np.einsum("ij,ij->i", radial, radial))
    b = np.eye(3)[int(np.argmin(np.abs(a)))]
    u = np.cross(a, b)
    u /= np.linalg.norm(u)
    v = np.cross(a, u)
    ang = np.degrees(np.arctan2(radial @ v, radial @ u)) % 360.0
    if element == "cone":
        psi = math.radians(entry["half_angle_degrees"])
        e = rho * math.cos(psi) - h * math.sin(psi) - entry["distance"]
        dev = e - 0.5 * (float(e.max()) + float(e.min()))
    else:
        dev = rho - 0.5 * (entry["r_inner"] + entry["r_outer"])
    return dev, ang, h


@dataclass(frozen=True)
class ElementReport(FlatReport):
    """Everything a sphere, cylinder or cone report shows, gathered by
    :func:`element_full_report` (a pure function of the points and the results).

    The fields, the rounding (:attr:`decimals`, :attr:`form_decimals`, :meth:`fmt`,
    :meth:`fmt_form`) and :attr:`warnings` are those of the straightness and flatness
    report (:class:`tolerance.report.FlatReport`); ``feature`` is the element
    (``"sphere"``, ``"cylinder"`` or ``"cone"``), ``document`` the
    ``tolerance.<element>/1`` document, ``results`` the references as evaluated (an
    exception: not evaluated).  The renderings are the element's own.

    Examples
    --------
    >>> import tolerance, reference
    >>> from tolerance.report._element_report import element_full_report
    >>> pts = reference.validate_points([[1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, -1, 0],
    ...                                  [0, 0, 1], [0, 0, -1.01]], dim=3)
    >>> res = {"LS": reference.least_squares_sphere(pts),
    ...        "MZ": reference.minimum_zone_sphere(pts)}
    >>> rep = element_full_report("sphere", pts, res, tolerance="0.02")
    >>> rep.element, rep.decision.result, rep.decision.value_proved
    ('sphere', 'conformance proved', True)
    """

    @property
    def element(self) -> str:
        """``"sphere"``, ``"cylinder"`` or ``"cone"`` (the ``feature`` field)."""
        return self.feature

    @property
    def form_name(self) -> str:
        """``"sphericity"``, ``"cylindricity"`` or ``"conicity"``."""
        return ELEMENTS[self.feature][0]

    @property
    def uncertainty(self) -> float:
        """``u = max(u_verifier, u_float)`` of the rounding rule over the references
        (the brackets and slacks of the certified verifications, and ``2**-52`` of the
        largest magnitude reported; an undecided bracket is shown, not used to round).

        Examples
        --------
        >>> import reference
        >>> from reference.solvers.results3d import SphereResult
        >>> from tolerance.report._element_report import element_full_report
        >>> pts = reference.validate_points([[1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, 0, 1]], dim=3)
        >>> element_full_report("sphere", pts, {"LS": SphereResult(
        ...     "LS", (0.0, 0.0, 0.0), 1.0, 1.0, 1.0, 0.0)}).uncertainty == 2.0 ** -52
        True
        """
        done = [r for r in self.results.values()
                if r is not None and not isinstance(r, BaseException)]
        mags = []
        for r in done:
            where = r.center if hasattr(r, "center") else r.axis_point
            mags += [abs(float(c)) for c in where] + [abs(float(r.form))]
            mags.append(abs(float(getattr(r, "r_outer", getattr(r, "distance", 0.0)))))
        # only certified verifications: an open bracket (undecided) bounds the optimum, not
        # the rounding of the values computed and printed
        vers = [getattr(r, "verification", None) for r in done]
        return numerical_uncertainty([v for v in vers if v is not None
                                      and v.verdict == Verdict.CERTIFIED], mags)

    def to_text(self) -> str:
        """The text report: the element table of :func:`format_element_report`, then the
        metadata, units, the verdicts' meanings and the decision.

        Examples
        --------
        >>> import tolerance
        >>> rep = tolerance.sphericity([[1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, 0, 1]], units="in")
        >>> rep.to_text().splitlines()[-2][:22]
        'units: input in (centr'
        """
        return _to_text(self)

    def to_json(self) -> dict:
        """The element document with ``units``, ``meta``, ``decision`` (full precision).

        Examples
        --------
        >>> import tolerance
        >>> doc = tolerance.sphericity([[1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, 0, 1]]).to_json()
        >>> doc["schema"], doc["units"]["input"], doc["decision"]
        ('tolerance.sphere/1', 'mm', None)
        """
        return _to_json(self)

    def to_html(self) -> str:
        """A self-contained printable HTML page (no script, no external file), with the
        developed deviation map as SVG.

        Examples
        --------
        >>> import tolerance
        >>> page = tolerance.sphericity([[1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, 0, 1]]).to_html()
        >>> page.startswith("<!DOCTYPE html>"), 'id="deviation-map"' in page
        (True, True)
        """
        return _to_html(self)

    def to_pdf(self) -> bytes:
        """The report as PDF bytes (matplotlib, Type 42 fonts, no creation date): the
        deviation map (vector) and the text report.

        Examples
        --------
        >>> import tolerance
        >>> tolerance.sphericity([[1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, 0, 1]]).to_pdf()[:5]
        b'%PDF-'
        """
        return _to_pdf(self)


def element_full_report(element, points, results, *, notes=(), raw=None, units="mm",
                        form_units=None, tolerance=None, uncertainty=None,
                        decision_reference="MZ", part=None, date=None, meta=None,
                        digits=None, environment=None) -> ElementReport:
    """Gather a sphere's, cylinder's or cone's references and the input's facts into an
    :class:`ElementReport` (pure: no solver, no verifier, no I/O, no clock).

    Parameters
    ----------
    element : {"sphere", "cylinder", "cone"}
    points : PointSet
    results : mapping
        ``{"LS": ..., "MZ": ..., "MC": ..., "MI": ...}`` as for
        :func:`tolerance.report.element_report` (an exception: not evaluated).
    notes : sequence of str
    raw : PointSet, optional
    units, form_units : {"in", "mm", "um"}
    tolerance, uncertainty : number or decimal str, optional
        ``T > 0`` and ``0 <= U < T`` (k = 2) in ``form_units`` for the ISO 14253-1
        decision on the form (module docstring).
    decision_reference : {"MZ", "LS", "MC", "MI"}
    part, date : str, optional
    meta : mapping or iterable of (key, value), optional
    digits : int, optional
    environment : sequence of (name, version), optional

    Returns
    -------
    ElementReport

    Examples
    --------
    >>> import reference
    >>> from tolerance.report._element_report import element_full_report
    >>> pts = reference.validate_points([[1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, -1, 0],
    ...                                  [0, 0, 1], [0, 0, -1.01]], dim=3)
    >>> res = {"LS": reference.least_squares_sphere(pts),
    ...        "MZ": reference.minimum_zone_sphere(pts)}
    >>> rep = element_full_report("sphere", pts, res, tolerance="0.003", uncertainty="0.001")
    >>> rep.decision.result
    'nonconformance proved'
    """
    from .. import __version__

    if element not in ELEMENTS:
        raise ValueError(f"element must be one of {', '.join(ELEMENTS)}; got {element!r}")
    _unit(units, "units")
    form_units = units if form_units is None else form_units
    _unit(form_units, "form_units")
    if decision_reference not in ELEMENT_DECISION_REFERENCES:
        raise ValueError("decision_reference must be one of "
                         f"{', '.join(ELEMENT_DECISION_REFERENCES)}; got {decision_reference!r}")
    if uncertainty is not None and tolerance is None:
        raise ValueError("an uncertainty needs a tolerance: the decision compares the form "
                         "with T - U and T + U")
    digits = _check_digits(digits)
    meta = check_meta(meta)
    meta_part = dict(meta).get("part")
    if part is not None and meta_part is not None and str(part) != meta_part:
        raise ValueError(f"part {part!r} and meta part {meta_part!r} differ: give one")
    part = meta_part if part is None else part
    src = raw if raw is not None else points
    doc = element_report(element, points, results, list(notes), raw)
    decision = None
    if tolerance is not None:
        decision = decide_element(decision_reference, results.get(decision_reference),
                                  tolerance, uncertainty, units=units, form_units=form_units)
    return ElementReport(
        feature=element, document=doc, values=np.asarray(points.values, dtype=float),
        results=dict(results), units=units, form_units=form_units, decision=decision,
        meta=meta, digits=digits, part=part, date=date, resolution=_resolution(src.text),
        library_version=__version__,
        environment=tuple((str(a), str(b)) for a, b in
                          (environment if environment is not None else _environment())))


# ---------------------------------------------------------------------------- shared rows

def _bracket_what(element, name) -> str:
    form = ELEMENTS[element][0]
    return {"MZ": f"minimum-zone {form}", "MC": "minimum circumscribed radius",
            "MI": "maximum inscribed radius"}.get(name, "")


def _computation(report: ElementReport) -> str:
    d = report.decision
    if d.value is None:
        return f"{d.reference} not evaluated"
    if d.computation is None:
        return f"{d.reference}: a fit, no certificate"
    if d.value_proved:
        return (f"{d.reference} {d.computation}: "
                f"{verdict_meaning(d.computation, True)}; the decision uses its proved "
                f"bracket on the minimum-zone {report.form_name}")
    return (f"{d.reference} {d.computation}: the {report.form_name} used is computed, "
            "not proved")


def _decision_rows(report: ElementReport, symbols=False) -> list[tuple[str, str]]:
    """The decision rows of :func:`tolerance.report._flat_report._decision_rows` with the
    form's name, lengths by :func:`_length` and a proved bracket printed unrounded (a
    bracket closed to the slack would print as one number)."""
    nd = report.form_decimals

    def q(x):
        return "-" if x is None else _length(float(x), nd, Fraction(1))

    def bracket(d, unit):
        return f" (proved bracket [{float(d.lower)!r}, {float(d.upper)!r}] {unit})"

    return _flat_decision_rows(report, symbols, name=report.form_name, q=q,
                               bracket=bracket, computation=_computation(report))


def _rule(report) -> str:
    return ("ISO 14253-1:2017 default decision rule for an upper limit T with expanded "
            f"uncertainty U (k = 2), on the proved bracket [lower, upper] of the "
            f"{report.form_name}: conformance proved only if upper <= T - U, nonconformance "
            "proved only if lower > T + U, otherwise not provable either way")


def _units_line(report) -> str:
    return (f"units: input {report.units} (centres, axes, radii and the certificates, as "
            f"given); the {report.form_name}" + (
                f" in {report.form_units}, converted exactly ({UNIT_DEFINITIONS})"
                if report.form_units != report.units else f" in {report.units}"))


# ---------------------------------------------------------------------------- text / JSON

def _to_text(report: ElementReport) -> str:
    lines = format_element_report(report.document).splitlines()
    extra = list(meta_lines(report)) if report.meta else []
    lines[1:1] = extra
    refs = report.document["references"]
    meanings = [f"  {n}: {e.get('verdict') or 'n/a'} = "
                f"{verdict_meaning(e.get('verdict'), e.get('bounds'))}"
                for n, e in refs.items() if e["evaluated"]]
    lines += ["", "verdicts (about the computation, not the part):"] + meanings
    d = report.decision
    if d is not None:
        lines.append(f"decision on the {d.reference} {report.form_name} ({d.units}):")
        lines += [f"  {label:<13} {text}" for label, text in _decision_rows(report)]
    lines.append(_units_line(report))
    lines.append(f"rounding: lengths to {report.decimals} decimals, the {report.form_name} "
                 f"to {report.form_decimals} in {report.form_units}; JSON full precision")
    return "\n".join(lines)


def _to_json(report: ElementReport) -> dict:
    return _flat_to_json(report, parameter=report.form_name, rule=_rule(report))


# ---------------------------------------------------------------------------- plot

def _plot_reference(report):
    for name in ("MZ", "LS"):
        e = report.document["references"].get(name)
        if e and e["evaluated"]:
            return name, e
    return None, None


_MAX_DOTS = 3000


def _plot_data(report):
    """``(reference name, deviations, x in [0, 360), y, y label)`` or ``None``."""
    name, e = _plot_reference(report)
    if e is None or len(report.values) == 0:
        return None
    dev, x, y = element_deviations(report.element, report.values, e)
    if not (np.all(np.isfinite(dev)) and np.all(np.isfinite(y))):
        return None
    if len(dev) > _MAX_DOTS:  # an even subset
        keep = np.linspace(0, len(dev) - 1, _MAX_DOTS).astype(int)
        dev, x, y = dev[keep], x[keep], y[keep]
    ylabel = ("latitude / deg" if report.element == "sphere" else
              f"position along the axis / {UNIT_SYMBOLS[report.units]}")
    return name, dev, x, y, ylabel


def _caption(report, name) -> str:
    xlabel = "longitude about the centre" if report.element == "sphere" else \
        "angle about the axis"
    return (f"Developed deviation map: each point at its {xlabel} (degrees) and "
            + ("its latitude" if report.element == "sphere" else "its position along the axis")
            + f"; colour: its radial deviation from the middle of the {name} zone in "
              f"{UNIT_SYMBOLS[report.form_units]} (computed in float64 for the picture, not "
              "proved).")


def _bar_label(v: float) -> str:
    """A colour bar's end, to 3 significant digits (the map is a float64 picture; the
    values are in the tables).

    Examples
    --------
    >>> _bar_label(0.0004946958501514), _bar_label(-0.0)
    ('0.000495', '0')
    """
    return f"{v + 0.0:.3g}"


def _svg(report, data, W=180.0, H=62.0) -> str:
    name, dev, x, y, ylabel = data
    lo, hi = float(dev.min()), float(dev.max())
    span = hi - lo if hi > lo else 1.0
    y0, y1 = float(y.min()), float(y.max())
    ys = y1 - y0 if y1 > y0 else 1.0
    L, R, T, B = 16.0, 23.0, 4.0, 12.0
    pw, ph = W - L - R, H - T - B

    def X(v):
        return L + pw * v / 360.0

    def Y(v):
        return T + ph * (1.0 - (v - y0) / ys)

    out = [f'<svg id="deviation-map" xmlns="http://www.w3.org/2000/svg" width="{W}mm" '
           f'height="{H}mm" viewBox="0 0 {W} {H}" font-family="DejaVu Sans, sans-serif">',
           f'<rect x="{L}" y="{T}" width="{pw}" height="{ph}" fill="none" stroke="#000" '
           'stroke-width="0.2"/>']
    for k in range(0, 361, 90):
        out.append(f'<text x="{X(k):.2f}" y="{T + ph + 4:.2f}" font-size="2.6" '
                   f'text-anchor="middle">{k}</text>')
    for v, w in _ticks(y0, y1, 1.0)[0]:  # round values
        out.append(f'<line x1="{L - 0.8:.2f}" y1="{Y(w):.2f}" x2="{L:.2f}" y2="{Y(w):.2f}" '
                   'stroke="#000" stroke-width="0.2"/>')
        out.append(f'<text x="{L - 1.2:.2f}" y="{Y(w) + 0.9:.2f}" font-size="2.6" '
                   f'text-anchor="end">{v + 0.0:g}</text>')
    out.append(f'<text x="{L + pw / 2:.2f}" y="{H - 2:.2f}" font-size="2.8" '
               'text-anchor="middle">'
               + ("longitude / deg" if report.element == "sphere" else "angle about the axis / deg")
               + "</text>")
    out.append(f'<text x="3" y="{T + ph / 2:.2f}" font-size="2.8" text-anchor="middle" '
               f'transform="rotate(-90 3 {T + ph / 2:.2f})">{_e(ylabel)}</text>')
    for dv, xv, yv in zip(dev, x, y):
        out.append(f'<circle cx="{X(xv):.2f}" cy="{Y(yv):.2f}" r="0.8" '
                   f'fill="{colour((dv - lo) / span)}" stroke="#333" stroke-width="0.08"/>')
    bx = L + pw + 4
    for i in range(20):
        out.append(f'<rect x="{bx}" y="{T + ph * (1 - (i + 1) / 20):.2f}" width="4" '
                   f'height="{ph / 20 + 0.05:.2f}" fill="{colour((i + 0.5) / 20)}"/>')
    unit = _e(UNIT_SYMBOLS[report.form_units])
    for v, yy in ((hi, T), (lo, T + ph)):
        out.append(f'<text x="{bx + 5:.2f}" y="{yy + 0.9:.2f}" font-size="2.6">'
                   f'{_e(_bar_label(v))}</text>')
    out.append(f'<text x="{bx:.2f}" y="{T + ph + 4:.2f}" font-size="2.6">{unit}</text>')
    out.append("</svg>")
    return "\n".join(out)


# ---------------------------------------------------------------------------- HTML

def _reference_rows(report: ElementReport) -> list[str]:
    """The rows of the references table: one column per coordinate (an axis: the point,
    its direction below it), the size (radius; the MZ's inner and outer radii; a cone's
    distance and apex angle), the form, the verdict with its meaning.  The proved
    brackets are in the verification table, unrounded."""
    rows = []
    for name, e in report.document["references"].items():
        if not e["evaluated"]:
            rows.append(f"<tr><td class='ref'><b>{_e(name)}</b></td>"
                        + "<td class='num'>-</td>" * 5
                        + f"<td>not evaluated: {_e(e['reason'])}</td></tr>")
            continue
        if "center" in e:
            cells = [_e(report.fmt(c)) for c in e["center"]]
        else:
            cells = [f"{_e(report.fmt(p))}<br><span class='small'>{d + 0.0:.9f}</span>"
                     for p, d in zip(e["axis"]["point"], e["axis"]["direction"])]
        if "half_angle_degrees" in e:
            size = f"{_e(report.fmt(e['distance']))}<br>{e['apex_angle_degrees']:.6f}\u00b0"
        elif "radius" in e:
            size = _e(report.fmt(e["radius"]))
        else:
            size = f"{_e(report.fmt(e['r_inner']))}<br>{_e(report.fmt(e['r_outer']))}"
        verdict = e.get("verdict") or "n/a"
        rows.append(
            f"<tr><td class='ref'><b>{_e(name)}</b></td>"
            + "".join(f"<td class='num'>{c}</td>" for c in cells)
            + f"<td class='num'>{size}</td><td class='num'>{_e(report.fmt_form(e['form']))}"
            f"</td><td><span class='{_e(verdict.split()[0])}'>{_e(verdict)}</span>: "
            f"{_e(verdict_meaning(e.get('verdict'), e.get('bounds')))}</td></tr>")
    return rows


#: the 3-D element page: the references table's columns sized for one A4 page
_ELEMENT_CSS = ("#references td.num { font-size: 7.5pt; padding: 0.5mm 0.8mm; }"
                "#verification td.num { white-space: normal; word-break: break-all; "
                "width: 38mm; } #verification td.num .small { word-break: normal; }"
                "#verification td.num:nth-child(3) { width: 17mm; white-space: nowrap; "
                "word-break: normal; }")


#: the form's name with a soft hyphen (a narrow column may break it there)
_SHY = {"sphere": "Spheri&shy;city", "cylinder": "Cylin&shy;dricity", "cone": "Coni&shy;city"}


def _to_html(report: ElementReport) -> str:
    doc = report.document
    el, form = report.element, report.form_name
    unit, form_unit = UNIT_SYMBOLS[report.units], UNIT_SYMBOLS[report.form_units]
    title = f"{form.capitalize()} evaluation report"
    out = page_start(title, doc["source"], _ELEMENT_CSS)
    w = out.append
    w(f"<h1>{_e(title)} <span class='small'>{_e(doc['standard'])}: least-squares, minimum "
      f"zone, circumscribed and inscribed {_e(el)}s; every zone checked by a solver-free "
      "verifier (the computation verdicts concern the points, not the part)</span></h1>")
    out += header_table(report, "centres, axes, radii and the certificates", form)
    out += warnings_section(report.warnings)

    w("<section>")
    w(f"<h2>Reference {_e(el)}s</h2>")
    w('<table id="references">')
    what = ("Centre" if el == "sphere" else
            "Axis point<br><span class='small'>direction</span>")
    size = ("Distance s<br><span class='small'>apex angle</span>" if el == "cone" else
            "Radius<br><span class='small'>MZ: inner, outer</span>")
    w("<tr><th>Ref.</th>" + "".join(f"<th>{what} {a}</th>" for a in "xyz")
      + f"<th>{size}</th><th>{_SHY[el]}</th>"
      "<th>Computation: verdict and its meaning</th></tr>")
    w('<tr class="units"><th>unit</th>' + f"<th>{_e(unit)}</th>" * 4
      + f"<th>{_e(form_unit)}</th><th></th></tr>")
    out += _reference_rows(report)
    w("</table>")
    w(f'<p class="small">{_e(form.capitalize())}: the peak-to-valley orthogonal deviation of '
      "the points from each reference (LS: about the fit; MZ: the width of the zone). "
      f"Lengths in {_e(unit)} to {report.decimals} decimals, the {_e(form)} in "
      f"{_e(form_unit)} to {report.form_decimals} (rule under Provenance); the proved "
      "brackets, unrounded, under Verification.</p>")
    w("</section>")

    left = [] if report.decision is None else decision_section(
        report.decision, form, _decision_rows(report, symbols=True), _rule(report))
    # the printed page's grid: the decision and the contacts beside the deviation map
    # (without a decision the map spans the page)
    data = _plot_data(report)
    plot = ['<section id="plot">', "<h2>Deviation map</h2>"]
    if data is None:
        plot.append('<p class="small">No plot: no evaluated reference with finite '
                    "deviations.</p>")
    else:
        plot += [_svg(report, data, *((92.0, 56.0) if left else (180.0, 62.0))),
                 f'<p class="small">{_e(_caption(report, data[0]))}</p>']
    cont = contacts_text(doc["references"])
    contacts = ['<p id="contacts"><b>Contact points</b> <span class="mono">'
                + _e("; ".join(cont)) + "</span> <span class='small'>(0-based indices into "
                "the points in input order)</span></p>"] if cont else []
    if left:
        out += columns(left + contacts, plot + ["</section>"])
    else:
        out += plot + contacts + ["</section>"]

    out += verification_section(
        doc["references"], "Bracket: the verifier's rigorous bounds, rounded outward, shown "
        f"unrounded (a bound rounded to nearest would no longer bracket the optimum), in "
        f"{unit}. The verifier calls no solver and decides every comparison on the input "
        "exactly as given.", label=lambda name: _bracket_what(el, name))
    notes = list(doc["notes"])
    for name, e in doc["references"].items():
        notes += [f"{name}: {c}" for c in e.get("caveats", ())]
    out += notes_section(notes)
    out += provenance_section(
        report, f"{_e(doc['standard'])}; LS least squares (orthogonal distances), MZ minimum "
        "zone, MC minimum circumscribed, MI maximum inscribed")
    out += approval_section()
    return "\n".join(out) + "\n"


# ---------------------------------------------------------------------------- PDF

_A4 = (8.27, 11.69)
_FONT = 6.2
_TEXT_WIDTH = 0.9 * _A4[0] * 72  # points
_MONO_ADVANCE = 0.6021  # DejaVu Sans Mono advance width per point of size


def _to_pdf(report: ElementReport) -> bytes:
    doc = report.document
    form = report.form_name
    sign = ["", "approval:"] + [f"  {role:<13}{'_' * 40}   signature {'_' * 26}   "
                                f"date {'_' * 12}" for role in APPROVAL_ROLES]
    prov = ["", f"provenance: tolerance {report.library_version}; "
            + ", ".join(f"{k} {v}" for k, v in report.environment)
            + f"; schema {doc['schema']}; methods {doc['standard']}", f"rule: {_rule(report)}"]
    lines = report_header_lines(report) + [""] + _to_text(report).splitlines() + prov + sign
    # the body's size: the widest table row on one line, down to 4.6 points
    font = min(_FONT, max(4.6, _TEXT_WIDTH / (_MONO_ADVANCE * max(map(len, lines)))))
    body = wrap_lines(lines, int(_TEXT_WIDTH / (_MONO_ADVANCE * font)))
    sub = (f"{doc['standard']}: LS, MZ, MC, MI {report.element}s; every zone checked by a "
           "solver-free verifier (the computation verdicts concern the points, not the part)")
    data = _plot_data(report)
    return pdf_pages(report, f"{form.capitalize()} evaluation report", sub, form, body, font,
                     lambda fig, top: top if data is None else _draw(fig, report, data, top),
                     f"tolerance {report.library_version}; input SHA-256 "
                     f"{doc['input_sha256'][:16]}...")


def _draw(fig, report, data, top: float) -> float:
    """The deviation map (vector scatter and colour bar) below ``top``; the new top."""
    from matplotlib.colors import ListedColormap

    name, dev, x, y, ylabel = data
    lo, hi = float(dev.min()), float(dev.max())
    span = hi - lo if hi > lo else 1.0
    h = 0.17
    ax = fig.add_axes((0.10, top - h, 0.74, h))
    ax.scatter(x, y, s=6, c=[colour((v - lo) / span) for v in dev], edgecolors="#333333",
               linewidths=0.15)
    ax.set_xlim(0, 360)
    ax.set_xticks([0, 90, 180, 270, 360])
    ax.tick_params(labelsize=5)
    ax.set_xlabel("longitude / deg" if report.element == "sphere" else
                  "angle about the axis / deg", fontsize=5.5)
    ax.set_ylabel(ylabel, fontsize=5.5)
    bx = fig.add_axes((0.87, top - h, 0.02, h))
    grid = np.linspace(0, 1, 64)
    bx.imshow(grid[:, None], origin="lower", aspect="auto", extent=(0, 1, 0, 1),
              cmap=ListedColormap([colour(t) for t in grid]))
    bx.set_xticks([])
    bx.yaxis.tick_right()
    bx.set_yticks([0, 1], [_bar_label(lo), _bar_label(hi)])
    bx.tick_params(labelsize=5)
    bx.set_title(UNIT_SYMBOLS[report.form_units], fontsize=5.5)
    cap = "\n".join(textwrap.wrap(_caption(report, name), 160))
    fig.text(0.06, top - h - 0.03, cap, fontsize=5.2, va="top", linespacing=1.3)
    return top - h - 0.06
