"""Text renderings (what the commands print): the roundness table (:func:`to_text`) and
the straightness / flatness table (:func:`format_form_report`)."""

from __future__ import annotations

import math

from reference import Verdict

from ._circle import CircleReport, _all_notes, _contacts, _rows
from ._decision import UNIT_DEFINITIONS
from ._rounding import _quoted_uncertainty, fixed_point, round_half_even
from ._roundness import evaluation_lines

__all__ = ["to_text", "text_sections", "format_form_report", "rounding_sentence",
           "warning_lines",
           "VERDICT_LEGEND"]


def _table(rows) -> list[str]:
    """Lines of a table with 5 columns: the first and last left-aligned, the others right."""
    widths = [max(len(r[i]) for r in rows) for i in range(5)]
    return ["  ".join(r[i].ljust(widths[i]) if i in (0, 4) else r[i].rjust(widths[i])
                      for i in range(5)).rstrip() for r in rows]


#: what a computation verdict means, printed beside every table of verdicts
VERDICT_LEGEND = ("computation: certified = proved optimal for these points by a "
                  "solver-free verifier (MZC: the zone is minimal; MCC, MIC: the radius), a "
                  "statement about the computation, never that the part conforms (that is "
                  "the decision); undecided = not proved either way; refuted = the claim is "
                  "wrong; n/a = a fit without a certificate (LSC)")


def rounding_sentence(report: CircleReport) -> str:
    """How the printed lengths are rounded, and why (the same sentence in the text, HTML
    and PDF renderings).

    Examples
    --------
    >>> import tolerance
    >>> rep = tolerance.roundness([["1", "0"], ["0", "1"], ["-1", "0"], ["0", "-1.01"]])
    >>> rounding_sentence(rep)[:73]
    "lengths rounded to 2 decimals, the input's resolution 0.01 mm (the finest"
    """
    tail = "; ties to even (ISO 80000-1:2009, Annex B, rule A); the JSON keeps full precision"
    if report.digits is not None:
        return (f"lengths rounded to {report.digits} decimals as asked (--digits), not by the "
                "resolution or uncertainty rule" + tail)
    u = report.uncertainty
    u_text = (f"the proved numerical uncertainty u <= {_quoted_uncertainty(u)} {report.units}"
              if u > 0 else "no numerical uncertainty")
    form = ("" if report.form_units == report.units else
            f" (RONt in {report.form_units}: {report.form_decimals} decimals)")
    big_u = report.measurement_uncertainty
    if big_u is not None:
        form = (f" (RONt and the parameters in {report.form_units}: {report.form_decimals} "
                "decimals, the place of the second significant digit of the expanded "
                f"uncertainty U = {_exact_text(big_u)} {report.form_units}, GUM JCGM "
                "100:2008, 7.2.6)")
    if report.rounding_basis == "resolution":
        return (f"lengths rounded to {report.decimals} decimals{form}, the input's resolution "
                f"{report.resolution} {report.units} (the finest decimal place of its text: a "
                "reading says nothing below it, GUM JCGM 100:2008, F.2.2.1; "
                f"{u_text} would allow as many decimals or more)" + tail)
    why = (f"{u_text}, coarser than the input's resolution {report.resolution} "
           f"{report.units}" if report.resolution is not None else
           f"{u_text} ({_no_resolution(report)})")
    return (f"lengths rounded to {report.decimals} decimals{form}, the second significant "
            f"digit of {why} (GUM JCGM 100:2008, 7.2.6)" + tail)


def _no_resolution(report: CircleReport) -> str:
    """Why no reading resolution rounds the lengths: binary input, or decimal text of floats
    written at full precision (:func:`~tolerance.report._rounding.reading_resolution`)."""
    if report.exact_input == "decimal text":
        return ("decimal text of floats written at full precision, 15 or more significant "
                "digits: binary values, no reading resolution")
    return "binary input: no reading resolution is known"


def warning_lines(report: CircleReport) -> list[str]:
    """The warnings block of the text report (empty without warnings): one
    ``WARNING: ...`` line per :attr:`CircleReport.warnings` entry.

    Examples
    --------
    >>> import tolerance
    >>> rep = tolerance.roundness([["1.0", "0"], ["0", "1.0"], ["-1.0", "0"], ["0", "-1.1"]])
    >>> [line[:36] for line in warning_lines(rep)]
    ['WARNING: the resolution of the data,']
    """
    return [f"WARNING: {w}" for w in report.warnings]


def _units_sentence(report: CircleReport) -> str:
    """Which values are in which unit, and that the certificates are not converted."""
    text = (f"units: input {report.units} (centres, radii and the certificates, as given; "
            "no conversion inside a certificate)")
    if report.form_units != report.units:
        text += f"; RONt in {report.form_units}, converted exactly ({UNIT_DEFINITIONS})"
    return text


def meta_lines(report: CircleReport) -> list[str]:
    """The metadata line of the text report (empty without metadata): ``key: value``
    pairs in the given order."""
    if not report.meta:
        return []
    return ["meta: " + "; ".join(f"{k}: {v}" for k, v in report.meta)]


def decision_lines(report: CircleReport) -> list[str]:
    """The decision block of the text report (empty without a decision).

    The *computation* line says what the certificate of the reference proved; the *part*
    line gives the ISO 14253-1 result.  Values in the report's form unit, rounded to
    :attr:`CircleReport.form_decimals` (the limits ``T - U`` and ``T + U`` exactly as
    given); the comparison itself is exact (:func:`tolerance.report.decide`).
    """
    d = report.decision
    if d is None:
        return []
    unit, nd = d.units, report.form_decimals

    def q(x):
        return "-" if x is None else round_half_even(x, nd)

    def exact(x):
        return _exact_text(x)

    u_text = (f"U = {exact(d.uncertainty)} {unit} (expanded, k = 2)" if d.uncertainty_given
              else "U not given (taken as 0: the decision ignores measurement uncertainty)")
    lines = [f"decision on the {d.reference} RONt ({d.units}):",
             f"  tolerance     T = {exact(d.tolerance)} {unit}; {u_text}",
             f"  zones         conformance RONt <= T - U = {exact(d.conformance_limit)} {unit};"
             f" nonconformance RONt > T + U = {exact(d.nonconformance_limit)} {unit}"]
    if d.value is not None:
        value = f"  value         RONt = {q(d.value)} {unit}"
        if d.value_proved:
            value += f" (proved bracket [{q(d.lower)}, {q(d.upper)}] {unit}, rounded)"
        else:
            value += (f" (computed; with its rounding allowance [{q(d.lower)}, {q(d.upper)}] "
                      f"{unit}, not proved)")
        lines.append(value)
    lines.append(f"  computation   {_computation(d)}")
    lines.append(f"  part          {d.result}: {d.reason} (ISO 14253-1:2017)")
    return lines


def _computation(d) -> str:
    if d.value is None and d.computation is None:
        return f"{d.reference} not evaluated"
    if d.computation is None:
        return f"{d.reference}: a fit, no certificate"
    if d.computation == "certified":
        return (f"{d.reference} {d.computation}: the zone is proved minimal for these points"
                if d.reference == "MZC" else
                f"{d.reference} {d.computation}: its radius is proved optimal for these "
                "points (its RONt is computed, not proved)")
    return f"{d.reference} {d.computation}: the value is the solver's, not proved"


def _exact_text(x) -> str:
    """An exact rational as decimal text when it is one (the limits are decimals)."""
    from fractions import Fraction

    x = Fraction(x)
    for places in range(0, 41):
        if (x * 10 ** places).denominator == 1:
            return round_half_even(x, places)
    return f"{float(x)!r}"


def to_text(report: CircleReport) -> str:
    """The human-readable table (what ``tolerance circle`` prints).

    Lengths are rounded by the module's rule (:attr:`CircleReport.decimals`).

    Parameters
    ----------
    report : CircleReport
        From :func:`circle_report`.

    Returns
    -------
    str
        Header line, the table of the four references, contacts, the rounding sentence and
        notes, joined by newlines (no trailing newline).

    Examples
    --------
    >>> import reference
    >>> pts = reference.validate_points([[1, 0], [0, 1], [-1, 0], [0, -1]])
    >>> from tolerance.report import REFERENCES, circle_report
    >>> res = {name: getattr(reference, func)(pts) for name, func, _ in REFERENCES}
    >>> text = to_text(circle_report(res, source="c.csv", input_sha256="ab" * 32, n_points=4))
    >>> print(text.splitlines()[3])  # doctest: +ELLIPSIS +NORMALIZE_WHITESPACE
    LSC  (0.0000000000..., 0.0000000000...)  1.0000000000...  0.0000000000...  n/a
    """
    return "\n".join(line for _, block in text_sections(report) for line in block)


def text_sections(report: CircleReport) -> list[tuple[str | None, list[str]]]:
    """The text report as ``(heading, lines)`` blocks in page order: what :func:`to_text`
    joins (without the headings) and the PDF prints under the HTML's section headings.

    Headings: ``None`` (the header), ``"Reference circles"``, ``"Contact points"``,
    ``"Units and rounding"``, ``"Decision"``, ``"ISO 12181-1 parameters"``, ``"Notes"``;
    a block is left out when empty.

    Examples
    --------
    >>> import tolerance
    >>> rep = tolerance.roundness([[1, 0], [0, 1], [-1, 0], [0, -1.01]], tolerance="0.02")
    >>> [h for h, _ in text_sections(rep)][1:]  # doctest: +NORMALIZE_WHITESPACE
    ['Reference circles', 'Contact points', 'Units and rounding', 'Decision',
     'ISO 12181-1 parameters', 'Notes']
    """
    head = [f"circle: {report.n_points} points from {report.source} "
            f"(input sha256 {report.input_sha256[:16]}...)"]
    head.extend(meta_lines(report))
    head.append("")
    unit = report.units
    rows = [("ref", ("centre (x, y)" if report.projection is None else "centre (x, y, z)")
             + f" / {unit}", f"radius (inner / outer) / {unit}",
             f"RONt / {report.form_units}", "computation")]
    for name, xyz, radius, ront, verdict in _rows(report):
        centre = "-" if xyz[0] == "-" else "(" + ", ".join(xyz) + ")"
        rows.append((name, centre, radius, ront, verdict))
    table = _table(rows)
    table.append(VERDICT_LEGEND)
    table.extend(warning_lines(report))  # also on stderr; the table stays at line 3
    table.append("")
    contacts: dict[str, list[str]] = {}
    for name, which, idx in _contacts(report):
        contacts.setdefault(name, []).append(f"{which} {idx}" if name == "MZC" else f"{idx}")
    contact_lines = ["contacts (0-based, input order): " + "; ".join(
        f"{name} {' '.join(parts)}" for name, parts in contacts.items())] if contacts else []
    sections = [(None, head), ("Reference circles", table), ("Contact points", contact_lines),
                ("Units and rounding", [_units_sentence(report), rounding_sentence(report)]),
                ("Decision", decision_lines(report)),
                ("ISO 12181-1 parameters", evaluation_lines(report))]
    notes = _all_notes(report)
    if notes:
        sections.append(("Notes", ["notes:"] + [f"  - {n}" for n in notes]))
    return [(h, block) for h, block in sections if block]


def _decimals(values) -> int:
    vals = [v for v in values if v]
    if not vals:
        return 6
    return max(3, min(15, 5 - math.floor(math.log10(min(vals)))))


def _fixed_or_sci(x: float, decimals: int) -> str:
    """Fixed-point text with *decimals* places; scientific (10 significant digits) for
    magnitudes a fixed layout would show as 0 or as a long row of digits."""
    x = float(x)
    if x != 0 and not 10.0 ** (3 - decimals) <= abs(x) < 1e12:
        return f"{x:.9e}"
    return fixed_point(round(x, decimals), decimals)


def format_form_report(report: dict) -> str:
    """The human-readable table of a line or plane report (what ``tolerance line`` and
    ``tolerance plane`` print).

    Parameters
    ----------
    report : dict
        From :func:`form_report`.

    Returns
    -------
    str
        Header line, one row per reference (point, direction or normal, straightness or
        flatness, verdict), contacts and notes, joined by newlines (no trailing newline).

    Examples
    --------
    >>> import reference
    >>> from tolerance.report import form_report
    >>> pts = reference.validate_points([["0", "0"], ["1", "0.5"], ["2", "0"], ["3", "0.25"]])
    >>> res = {"LS": reference.least_squares_line(pts), "MZ": reference.minimum_zone_line(pts)}
    >>> print(format_form_report(form_report("line", pts, res)).splitlines()[3])
    ... # doctest: +NORMALIZE_WHITESPACE
    LS  (1.500000, 0.187500)  (0.999665471, 0.025863982)  0.525697  n/a
    """
    feature = report["feature"]
    value_key = "straightness" if feature == "line" else "flatness"
    axis_key = "direction" if feature == "line" else "normal"
    refs = report["references"]
    d = _decimals([e[value_key] for e in refs.values() if e["evaluated"]])
    lines = [f"{feature}: {report['n_points']} points from {report['source']} "
             f"(input sha256 {report['input_sha256'][:16]}...)", ""]
    rows = [("ref", "point", axis_key, value_key, "verdict")]
    for name, e in refs.items():
        if not e["evaluated"]:
            rows.append((name, "-", "-", "-", "not evaluated"))
            continue
        pt = "(" + ", ".join(_fixed_or_sci(c, 6) for c in e["point"]) + ")"
        ax = "(" + ", ".join(fixed_point(c, 9) for c in e[axis_key]) + ")"
        rows.append((name, pt, ax, _fixed_or_sci(e[value_key], d),
                     e.get("verdict") or "n/a"))
    lines.extend(_table(rows))
    lines.append("")
    params = [(n, e["parameters"]) for n, e in refs.items() if e.get("parameters")]
    if params:
        names = list(params[0][1])
        std = "ISO 12780-1:2011" if feature == "line" else "ISO 12781-1:2011"
        lines.append(f"{'/'.join(names)} ({std}, 3.2; about each reference, positive along "
                     "its normal; computed, not proved):")
        rows_p = [("ref",) + tuple(names)] + [
            (n,) + tuple(_fixed_or_sci(p[k], d) for k in names) for n, p in params]
        widths = [max(len(r[i]) for r in rows_p) for i in range(5)]
        lines.extend("  " + "  ".join(r[i].ljust(widths[i]) if i == 0 else r[i].rjust(widths[i])
                                      for i in range(5)) for r in rows_p)
    cont = [f"{n} {e['contacts']}" for n, e in refs.items() if e["evaluated"] and n != "LS"]
    if cont:
        lines.append("contacts (0-based, input order): " + "; ".join(cont))
    notes = list(report["notes"])
    for name, e in refs.items():
        if not e["evaluated"]:
            notes.append(f"{name} not evaluated: {e['reason']}")
        elif name == "LS":
            notes.append("LS: no certificate (a least-squares fit is not a zone)")
        elif "bracket" in e:
            lo, hi = e["bracket"]
            notes.append(f"{name}: certified bracket {lo!r} <= minimum-zone straightness "
                         f"<= {hi!r} (a spatial line: the exact optimum is not solved)")
        elif e["verdict"] != Verdict.CERTIFIED.value:
            notes.append(f"{name} {e['verdict']}: {e['verification']['reason']}")
    if notes:
        lines.append("notes:")
        lines.extend(f"  - {n}" for n in notes)
    return "\n".join(lines)
