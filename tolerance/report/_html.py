"""The printable HTML roundness report (:func:`to_html`)."""

from __future__ import annotations

import html

from ._circle import (ISO_12181_1, REPORT_SCHEMA, CircleReport, _all_notes,
                      _contacts, _rows)
from ._decision import DECISION_RULE, UNIT_DEFINITIONS, UNIT_SYMBOLS
from ._rounding import _ROUNDING_RULE, round_half_even
from ._roundness import _sentence, evaluation_html, polar_html
from ._text import VERDICT_LEGEND, _computation, _exact_text, rounding_sentence

__all__ = ["to_html", "verification_rows", "verification_note", "provenance_rows",
           "APPROVAL_ROLES", "page_start", "meta_rows", "approval_section", "columns"]


def _e(x) -> str:
    return html.escape("" if x is None else str(x), quote=True)


_CSS = """
@page { size: A4; margin: 8mm 10mm 8mm 10mm; }
* { box-sizing: border-box; }
body { font-family: "DejaVu Sans", Arial, Helvetica, sans-serif; font-size: 8.5pt;
       color: #000; background: #fff; margin: 0 auto; max-width: 190mm; padding: 6mm 0; }
h1 { font-size: 14pt; margin: 0 0 2mm 0; }
h1 .small { font-weight: normal; font-size: 8pt; }
h2 { font-size: 10pt; margin: 3mm 0 1mm 0; padding-bottom: 0.5mm;
     border-bottom: 0.6pt solid #000; }
p { margin: 1mm 0; }
table { border-collapse: collapse; width: 100%; }
th, td { border: 0.5pt solid #666; padding: 0.5mm 1.2mm; vertical-align: top; text-align: left; }
th { background: #eee; font-weight: bold; }
td.num { text-align: right; font-family: "DejaVu Sans Mono", Consolas, monospace;
         white-space: nowrap; }
td.ref { white-space: nowrap; }
.mono { font-family: "DejaVu Sans Mono", Consolas, monospace; word-break: break-all; }
table.meta th { width: 24mm; white-space: nowrap; }
.certified { font-weight: bold; }
.refuted, .undecided { font-weight: bold; text-decoration: underline; }
.small { font-size: 7.5pt; color: #222; }
ul { margin: 1mm 0; padding-left: 5mm; }
table.sign { margin-top: 2mm; }
table.sign td { height: 7mm; border: none; border-bottom: 0.6pt solid #000; }
table.sign th { border: none; background: none; vertical-align: bottom; font-weight: normal;
                white-space: nowrap; }
table.sign th.role { font-weight: bold; width: 16mm; }
table.sign th.label { width: 13mm; } table.sign th.dlabel { width: 7mm; }
table.sign td.date { width: 14mm; } table.sign td.sig { width: 24mm; }
table.sign .gap { width: 3mm; border: none; }
.fill { display: inline-block; min-width: 60mm; border-bottom: 0.6pt solid #000; }
.plots { display: flex; gap: 1mm 4mm; align-items: flex-start; flex-wrap: wrap; }
.plots svg { flex: none; }
svg { overflow: visible; }
.plot-side { flex: 1; min-width: 60mm; }
.key { white-space: nowrap; margin-right: 2mm; }
.cols { display: grid; grid-template-columns: minmax(0, 1fr) minmax(0, 1fr);
        column-gap: 5mm; align-items: start; }
.cols > .col > section:first-child > h2 { margin-top: 3mm; }
section, tr, svg, .col > * { page-break-inside: avoid; break-inside: avoid; }
h2 { page-break-after: avoid; break-after: avoid; }
@media screen and (max-width: 160mm) { .cols { display: block; } }
@media screen { .cols.print-only { display: block; } }
@media print {
  body { padding: 0; max-width: none; font-size: 7pt; line-height: 1.1;
         font-family: "DejaVu Sans Condensed", "Arial Narrow", Arial, sans-serif; }
  h1 { font-size: 11pt; margin-bottom: 1mm; } h1 .small { font-size: 7pt; }
  h2 { font-size: 8pt; margin: 1.3mm 0 0.5mm 0; padding-bottom: 0.1mm; }
  .cols > .col > section:first-child > h2 { margin-top: 1.3mm; }
  p { margin: 0.6mm 0; } ul { margin: 0.6mm 0; padding-left: 4mm; }
  th, td { padding: 0.1mm 0.8mm; }
  .mono { font-size: 6.5pt; }
  .small, .small .mono, td.num .small { font-size: 6.5pt; }
  p.small { line-height: 1.06; }
  table.meta th { width: 19mm; }
  table.sign { margin-top: 0; } table.sign td { height: 5mm; }
}
"""


def _fill(value) -> str:
    """The escaped value, or a blank line to write on."""
    return _e(value) if value else '<span class="fill">&nbsp;</span>'


def _float_repr(x) -> str:
    return "-" if x is None else repr(float(x) + 0.0)  # + 0.0: no -0.0


#: the signature lines of the printed reports (HTML and PDF)
APPROVAL_ROLES = ("Evaluated by", "Checked by", "Approved by")


def page_start(title, source, css="") -> list[str]:
    """The lines of a report page up to ``<body>``: the title with the source, the
    shared style (the body's 8.5 pt on screen; in print A4, 7 pt body and 6.5 pt small
    text in DejaVu Sans Condensed, the two-column grid of :func:`columns`) and ``css``
    after it.

    Examples
    --------
    >>> page_start("Roundness evaluation report", "<b>.csv")[4]
    '<title>Roundness evaluation report – &lt;b&gt;.csv</title>'
    """
    return ["<!DOCTYPE html>", '<html lang="en">', "<head>", '<meta charset="utf-8">',
            f"<title>{_e(title)} \u2013 {_e(source or 'points')}</title>",
            f"<style>{_CSS}{css}</style>", "</head>", "<body>"]


def meta_rows(meta) -> list[str]:
    """The header's metadata rows, two ``(key, value)`` entries a row (``part`` is the
    header's own row).

    Examples
    --------
    >>> meta_rows([("operator", "A. Smith"), ("part", "P-1"), ("probe", "<2 mm>")])
    ['<tr class="meta-entry"><th>Operator</th><td>A. Smith</td><th>Probe</th><td>&lt;2 mm&gt;</td></tr>']
    """
    extra = [(k, v) for k, v in meta if k != "part"]
    rows = []
    for i in range(0, len(extra), 2):
        pair = extra[i:i + 2]
        span = "" if len(pair) == 2 else ' colspan="3"'
        rows.append('<tr class="meta-entry">' + "".join(
            f"<th>{_e(k.capitalize())}</th><td{span}>{_e(v)}</td>" for k, v in pair) + "</tr>")
    return rows


def approval_section() -> list[str]:
    """The signature lines (:data:`APPROVAL_ROLES` side by side, each with its name,
    signature and date) and the end of the page.

    Examples
    --------
    >>> lines = approval_section()
    >>> lines[1], lines[-1], sum(x.count("Signature") for x in lines)
    ('<h2>Approval</h2>', '</html>', 3)
    """
    gap = '<td class="gap"></td>'
    names = gap.join(f'<th class="role">{_e(role)}</th><td class="name" colspan="3"></td>'
                     for role in APPROVAL_ROLES)
    signs = gap.join('<th class="label">Signature</th><td class="sig"></td>'
                     '<th class="dlabel">Date</th><td class="date"></td>'
                     for _ in APPROVAL_ROLES)
    return ['<section id="approval">', "<h2>Approval</h2>", '<table class="sign">',
            f"<tr>{names}</tr>", f"<tr>{signs}</tr>", "</table>", "</section>", "</body>",
            "</html>"]


def columns(left, right, screen: bool = True) -> list[str]:
    """Two columns side by side (a CSS grid; one column on a narrow screen, and on every
    screen unless ``screen``): the lines of the sections ``left`` and ``right``, kept in
    reading order (left, then right).

    Examples
    --------
    >>> columns(["<section>a</section>"], ["<section>b</section>"])[:3]
    ['<div class="cols">', '<div class="col">', '<section>a</section>']
    >>> columns([], [], screen=False)[0]
    '<div class="cols print-only">'
    """
    return ([f'<div class="cols{"" if screen else " print-only"}">', '<div class="col">',
             *left, "</div>", '<div class="col">', *right, "</div>", "</div>"])


def points_text(report: CircleReport) -> str:
    """The number of points, how they were read and their resolution (the header's
    "Points").

    Examples
    --------
    >>> import tolerance
    >>> points_text(tolerance.roundness([["1", "0"], ["0", "1"], ["-1", "0"], ["0", "-1.01"]]))
    '4 (decimal text; finest reading resolution 0.01 mm)'
    """
    pts = f"{report.n_points}"
    if report.exact_input:
        pts += f" ({report.exact_input}"
        if report.resolution:
            pts += f"; finest reading resolution {report.resolution} {report.units}"
        pts += ")"
    return pts


def units_text(report: CircleReport) -> str:
    """Which values are in which unit (the header's "Units").

    Examples
    --------
    >>> import tolerance
    >>> units_text(tolerance.roundness([[1, 0], [0, 1], [-1, 0], [0, -1.01]], units="in",
    ...                                report_units="um"))[-70:]
    'RONt in µm, converted exactly (1 in = 25.4 mm exactly; 1 mm = 1000 um)'
    """
    unit, form_unit = UNIT_SYMBOLS[report.units], UNIT_SYMBOLS[report.form_units]
    return (f"input {unit} (centres, radii and the certificates, as given: no conversion "
            f"inside a certificate); RONt in {form_unit}"
            + ("" if report.units == report.form_units else
               f", converted exactly ({UNIT_DEFINITIONS})"))


def verification_rows(report: CircleReport) -> list[tuple[str, ...]]:
    """``(reference, verdict, lower bound, upper bound, slack, what was proved, details)``
    of every verified reference, as the HTML and PDF print them: the bounds unrounded
    (shortest round-trip float: a bound rounded to nearest would no longer bracket the
    optimum), the slack to 3 significant digits.

    Examples
    --------
    >>> import tolerance
    >>> rep = tolerance.roundness([[1, 0], [0, 1], [-1, 0], [0, -1.01]])
    >>> [row[:2] for row in verification_rows(rep)]
    [('MZC', 'certified'), ('MCC', 'certified'), ('MIC', 'certified')]
    """
    verified = [e for e in report.references if e.verification is not None]
    several = len({e.verification.arithmetic for e in verified}) > 1
    rows = []
    for e in verified:
        ver = e.verification
        details = "; ".join(f"{k} {v}" for k, v in dict(ver.details).items())
        if several:
            details = f"arithmetic: {ver.arithmetic}" + (f"; {details}" if details else "")
        slack = "-" if ver.slack is None else f"{float(ver.slack) + 0.0:.3g}"
        rows.append((e.name, e.verdict, _float_repr(ver.lower_bound),
                     _float_repr(ver.upper_bound), slack, str(ver.reason), details))
    return rows


def verification_note(report: CircleReport, solver_free: bool = True) -> str:
    """The sentence under the verification table: what the bracket is, the unit, the
    arithmetic (and, with ``solver_free``, that the verifier calls no solver: the HTML
    page says so in its title and legend).

    Examples
    --------
    >>> import tolerance
    >>> verification_note(tolerance.roundness([[1, 0], [0, 1], [-1, 0], [0, -1.01]]))[:49]
    "Bracket: the verifier's rigorous bounds on the op"
    """
    arithmetic = list(dict.fromkeys(e.verification.arithmetic for e in report.references
                                    if e.verification is not None))
    text = ("Bracket: the verifier's rigorous bounds on the optimal value (RONt for MZC, the "
            "radius for MCC and MIC), rounded outward, shown unrounded, in "
            f"{UNIT_SYMBOLS[report.units]}, the unit of the input (a certificate is about the "
            "data as given)." + (" The verifier calls no solver and decides every comparison "
                                 "on the input exactly as given." if solver_free else ""))
    if len(arithmetic) == 1:
        text += f" Arithmetic: {arithmetic[0]}."
    return text


def provenance_rows(report: CircleReport) -> list[tuple[str, str]]:
    """``(label, text)`` rows of the provenance: software, methods, data, rounding.

    Examples
    --------
    >>> import tolerance
    >>> rep = tolerance.roundness([[1, 0], [0, 1], [-1, 0], [0, -1.01]])
    >>> [label for label, _ in provenance_rows(rep)]
    ['Software', 'Methods', 'Data', 'Rounding']
    """
    versions = [f"tolerance {report.library_version}"] + [
        f"{k} {v}" for k, v in report.environment]
    methods = "; ".join(f"{e.name} {e.method}, {e.iso}" for e in report.references)
    data = [f"schema {REPORT_SCHEMA}"]
    if report.format:
        data.append(f"format {report.format}")
    if report.dropped_column:
        data.append(f"constant column {report.dropped_column} dropped")
    if report.projection is not None:
        data.append("3-D points projected onto their least-squares plane")
    if report.points_sha256:
        data.append(f"points SHA-256 {report.points_sha256}")
    return [("Software", ", ".join(versions)), ("Methods", methods),
            ("Data", "; ".join(data)),
            ("Rounding", f"{_ROUNDING_RULE}; the JSON output (--json) keeps full precision")]


def _decision_section(report: CircleReport, w) -> None:
    """The decision: the *computation* (what the certificate proved) and the *part*
    (the ISO 14253-1 result) on separate rows."""
    d = report.decision
    if d is None:
        return
    unit, nd = _e(UNIT_SYMBOLS[d.units]), report.form_decimals

    def q(x):
        return "-" if x is None else _e(round_half_even(x, nd))

    w("<section>")
    w(f"<h2>Decision on the {_e(d.reference)} RONt</h2>")
    w('<table class="meta" id="decision">')
    u_text = (f"U = {_e(_exact_text(d.uncertainty))} {unit} (expanded, k = 2)"
              if d.uncertainty_given else
              "U not given (taken as 0: the decision ignores measurement uncertainty)")
    w(f"<tr><th>Limit</th><td>T = {_e(_exact_text(d.tolerance))} {unit}; {u_text}</td></tr>")
    w(f"<tr><th>Zones</th><td>conformance: RONt \u2264 T \u2212 U = "
      f"{_e(_exact_text(d.conformance_limit))} {unit}; nonconformance: RONt &gt; T + U = "
      f"{_e(_exact_text(d.nonconformance_limit))} {unit}</td></tr>")
    if d.value is not None:
        extra = (f" (proved bracket [{q(d.lower)}, {q(d.upper)}] {unit}, rounded)"
                 if d.value_proved else
                 f" (computed; with its rounding allowance [{q(d.lower)}, {q(d.upper)}] "
                 f"{unit}, not proved)")
        w(f'<tr><th>Value</th><td class="mono">RONt = {q(d.value)} {unit}{extra}</td></tr>')
    w(f"<tr><th>Computation</th><td>{_e(_computation(d))}</td></tr>")
    w(f'<tr><th>Part</th><td><b class="result">{_e(d.result)}</b>: {_e(d.reason)}</td></tr>')
    w(f'<tr><th>Rule</th><td class="small">{_e(DECISION_RULE)}</td></tr>')
    w("</table>")
    w("</section>")


#: the most characters of the references table's numbers (centre, radius, RONt) that fit
#: one column of the printed page's grid (DejaVu Sans Mono at 7 pt: 1.49 mm a character)
_COLUMN_DIGITS = 32


def _narrow(rows) -> bool:
    """Whether the references table of ``rows`` (:func:`_rows`) fits one column of the
    printed page's grid: two centre coordinates and at most :data:`_COLUMN_DIGITS`
    characters of numbers a row (the MZC's radius cell is "inner" or "outer" and one
    radius).

    Examples
    --------
    >>> _narrow([("MZC", ("0.0356", "-0.0529"), "0.9960 / 1.0045", "0.0085", "certified")])
    True
    >>> _narrow([("MCC", ("39.99916", "-12.00016", "7.00021"), "6.0001", "0.0021", "n/a")])
    False
    """
    def width(radius):
        return max(len(r) + 6 * (" / " in radius) for r in radius.split(" / "))

    return all(len(xyz) == 2 and sum(map(len, xyz)) + width(radius) + len(ront)
               <= _COLUMN_DIGITS for _, xyz, radius, ront, _ in rows)


def to_html(report: CircleReport) -> str:
    """A self-contained, printable HTML report (no scripts, no external files).

    Header (part, source, input SHA-256, number of points, date), the four reference
    circles (lengths rounded by the module's rule, identical to :func:`to_text`), the
    decision, the contact points, the polar plot with the harmonic chart (inline SVG) and
    the ISO 12181-1 parameters when the report has an evaluation (printed: the
    references, decision and contacts beside the plots, one A4 page), the verification of every
    certificate (proved bounds, slack, arithmetic, what was proved), notes, provenance (versions, methods with their
    ISO 12181-1 clauses, rounding rule) and signature lines.  Every string taken from the
    input or the results is HTML-escaped.

    Parameters
    ----------
    report : CircleReport
        From :func:`circle_report`.

    Returns
    -------
    str
        The whole HTML5 document.

    Examples
    --------
    >>> import reference
    >>> pts = reference.validate_points([[1, 0], [0, 1], [-1, 0], [0, -1]])
    >>> from tolerance.report import REFERENCES, circle_report
    >>> res = {name: getattr(reference, func)(pts) for name, func, _ in REFERENCES}
    >>> page = to_html(circle_report(res, source="<b>&.csv", input_sha256="0" * 64,
    ...                              n_points=4))
    >>> page.startswith("<!DOCTYPE html>"), "&lt;b&gt;&amp;.csv" in page, "<b>&" in page
    (True, True, False)
    """
    f = report.fmt
    out: list[str] = []
    w = out.append
    title = "Roundness evaluation report"
    out += page_start(title, report.source)
    w(f"<h1>{_e(title)} <span class='small'>ISO 12181-1:2011 reference circles and "
      "RONt; each zone checked by a solver-free verifier</span></h1>")

    w('<table class="meta" id="header">')
    pts = _e(points_text(report))
    w(f"<tr><th>Part / drawing</th><td>{_fill(report.part)}</td>"
      f"<th>Date</th><td>{_fill(report.date)}</td></tr>")
    w(f'<tr><th>Source</th><td class="mono">{_e(report.source or "(not given)")}</td>'
      f"<th>Points</th><td>{pts}</td></tr>")
    w(f'<tr><th>Input SHA-256</th><td class="mono" colspan="3">{_e(report.input_sha256)}'
      "</td></tr>")
    unit, form_unit = UNIT_SYMBOLS[report.units], UNIT_SYMBOLS[report.form_units]
    w(f'<tr><th>Units</th><td colspan="3" id="units">{_e(units_text(report))}</td></tr>')
    out += meta_rows(report.meta)
    w("</table>")
    if report.warnings:
        w('<section id="warnings">')
        w("<h2>Warnings</h2>")
        w("<ul>" + "".join(f"<li><b>Warning:</b> {_e(x)}</li>" for x in report.warnings)
          + "</ul>")
        w("</section>")

    refs: list[str] = []
    w = refs.append
    w("<section>")
    w("<h2>Reference circles</h2>")
    w('<table id="references">')
    axes = "xy" if report.projection is None else "xyz"
    w("<tr><th>Reference<br><span class='small'>ISO 12181-1</span></th>"
      + "".join(f"<th>Centre {a}</th>" for a in axes)
      + "<th>Radius</th><th>RONt</th>"
      "<th>Computation<br><span class='small'>certificate verdict</span></th></tr>")
    w('<tr class="units"><th>unit</th>' + "".join(f"<th>{_e(unit)}</th>" for _ in axes)
      + f"<th>{_e(unit)}</th><th>{_e(form_unit)}</th><th></th></tr>")
    for e, (name, xyz, radius, ront, verdict) in zip(report.references, _rows(report)):
        term, clause = ISO_12181_1[name]
        radius_html = _e(radius).replace(" / ", "<br>") if name == "MZC" else _e(radius)
        if name == "MZC" and e.evaluated:
            radius_html = (f"inner {_e(f(e.result.r_inner))}<br>"
                           f"outer {_e(f(e.result.r_outer))}")
        w(f"<tr><td class='ref'><b>{_e(name)}</b> <span class='small'>{_e(clause)} {_e(term)}</span></td>"
          + "".join(f'<td class="num">{_e(c)}</td>' for c in xyz) +
          f'<td class="num">{radius_html}</td><td class="num">{_e(ront)}</td>'
          f'<td class="{_e(verdict.split()[0])}">{_e(verdict)}</td></tr>')
    w("</table>")
    w(f'<p class="small" id="verdict-legend">{_e(_sentence(VERDICT_LEGEND))}.</p>')
    narrow = _narrow(_rows(report))
    plot, chart = polar_html(report, 48.0 if narrow else 46.0)
    w('<p class="small" id="rounding">' + _e(_sentence(rounding_sentence(report))) + "."
      + ("" if plot else  # else the parameters' definition says it
         f" RONt (ISO 12181-1:2011, {ISO_12181_1['RONt'][1]}): r_outer \u2212 r_inner, the "
         "width of the thinnest annulus about the reference centre that holds every point.")
      + "</p>")
    w("</section>")
    left: list[str] = []
    _decision_section(report, left.append)
    w = left.append
    contacts = _contacts(report)
    if contacts:
        by_ref: dict[str, list[str]] = {}
        for name, which, idx in contacts:
            text = (f"<span class='mono'>{_e(', '.join(map(str, idx)))}</span> "
                    f"<span class='small'>(no. {_e(', '.join(str(i + 1) for i in idx))})"
                    "</span>")
            by_ref.setdefault(name, []).append(f"{_e(which)} {text}" if name == "MZC"
                                               else text)
        w("<section>")
        w("<h2>Contact points</h2>")
        w('<p id="contacts">' + " &nbsp;\u00b7&nbsp; ".join(
            f"<b>{_e(name)}</b> " + "; ".join(parts) for name, parts in by_ref.items())
          + "<br><span class='small'>0-based indices into the points in input order "
          "(point numbers from 1 in parentheses).</span></p>")
        w("</section>")
    # the printed page's grid: the references, the decision and the contacts beside the
    # polar plot and the harmonics; a references table too wide for a column spans the
    # page, the decision and the contacts beside the polar plot, the harmonics below.
    # On screen one column (the references table's numbers at the screen's size need
    # more than a column)
    if not plot:
        out += refs + left
    elif narrow:
        out += columns(refs + left, plot + chart, screen=False)
    else:
        out += refs + columns(left, plot, screen=False) + chart
    w = out.append
    evaluation_html(report, w)

    w("<section>")
    w("<h2>Verification</h2>")
    w('<table id="verification"><tr><th>Reference</th><th>Proved bracket on the optimum'
      "</th><th>Slack</th><th>What was proved</th></tr>")
    rows = verification_rows(report)
    for name, verdict, lower, upper, slack, reason, details in rows:
        w(f"<tr><td>{_e(name)} <span class='{_e(verdict)}'>{_e(verdict)}</span></td>"
          f'<td class="num">\u2265 {_e(lower)}<br>\u2264 {_e(upper)}</td>'
          f'<td class="num">{_e(slack)}</td>'
          f"<td>{_e(reason)}"
          + (f"<br><span class='small'>{_e(details)}</span>" if details else "")
          + "</td></tr>")
    if not rows:
        w("<tr><td colspan='4'>no certificate was issued</td></tr>")
    w("</table>")
    w(f'<p class="small">{_e(verification_note(report, solver_free=False))}</p>')
    w("</section>")

    notes = _all_notes(report)
    if notes:
        w("<section>")
        w("<h2>Notes</h2>")
        w("<ul>" + "".join(f"<li>{_e(n)}</li>" for n in notes) + "</ul>")
        w("</section>")

    w("<section>")
    w("<h2>Provenance</h2>")
    w('<table class="meta" id="provenance">')
    for label, text in provenance_rows(report):
        w(f"<tr><th>{_e(label)}</th><td>{_e(text)}</td></tr>")
    w("</table>")
    w("</section>")

    out += approval_section()
    return "\n".join(out) + "\n"
