"""The conformance report as one self-contained HTML page: the suite (generator arguments,
manifest hash), per program the summary per performance value against its MPE and pass/fail
per element, the worst cases, and per element a table of every case with its provenance,
verdict and errors against the allowance and the MPE.  A pure function of the grades."""

from __future__ import annotations

import html
import math
from urllib.parse import quote

from ._performance import PARAMETERS
from ._report import worst_cases

__all__ = ["render_html", "REPORT_TITLE"]

REPORT_TITLE = "Conformance report"

_CSS = """
body{font-family:system-ui,-apple-system,'Segoe UI',sans-serif;margin:1.5em auto;
max-width:80em;padding:0 1em;color:#1b1b1b;line-height:1.35}
h1{font-size:1.5em;margin-bottom:.2em}h2{font-size:1.2em;margin-top:1.6em;
border-bottom:1px solid #bbb}h3{font-size:1.05em;margin-top:1.2em}
table{border-collapse:collapse;margin:.5em 0;font-size:.85em}
th,td{border:1px solid #ccc;padding:.2em .45em;text-align:left;vertical-align:top}
th{background:#f0f0f0}td.num{text-align:right;font-variant-numeric:tabular-nums;
white-space:nowrap}
.pass{color:#0a6b1f;font-weight:600}.fail{color:#b00020;font-weight:600}
tr.failed td{background:#fff3f3}code{font-size:.95em}
dl{display:grid;grid-template-columns:max-content auto;gap:.1em 1em;margin:.5em 0}
dt{font-weight:600}dd{margin:0}.note{color:#555;font-size:.85em}
.msg{max-width:28em}td.id{white-space:nowrap}
svg.plot{margin:.3em .6em .3em 0;font-size:10px}svg.plot text{fill:#333}
@media print{body{max-width:none;margin:0}section.element{break-before:page}
tr.case{break-inside:avoid}a{color:inherit}}
"""


def _e(x) -> str:
    return html.escape(str(x), quote=True)


def _g(x) -> str:
    if x is None:
        return ""
    if isinstance(x, float) and math.isinf(x):
        return "inf"
    return f"{x:.3g}"


def _verdict(ok: bool) -> str:
    return '<span class="pass">PASS</span>' if ok else '<span class="fail">FAIL</span>'


def _provenance(doc: dict) -> str:
    p = doc.get("parameters", {})
    if doc.get("provenance"):
        return _e(doc["provenance"])
    bits = [f"generated: {doc.get('criterion', '')} {doc.get('family', '')}",
            f"seed {p.get('seed')}, case {p.get('index')}", f"n = {p.get('n')}"]
    if p.get("span_deg") is not None and doc.get("element") in ("circle", "sphere"):
        bits.append(f"span {p['span_deg']:g} deg")
    if p.get("offset_ratio") is not None:
        bits.append(f"offset {p['offset_ratio']:.3g} x size")
    if p.get("form_ratio") is not None:
        bits.append(f"form {p['form_ratio']:.3g} x size")
    return _e("; ".join(bits))


_NEEDS = {"position": ("center",), "orientation": ("direction",),
          "size": ("radius", "distance"), "angle": ("apex_angle",), "form": ("form",)}


def _params_of(docs) -> list:
    """The performance values the cases' references can grade, in report order."""
    return [p for p in PARAMETERS if any(k in d["reference"] for d in docs for k in _NEEDS[p])]


_AXES = (("n", "n (points)", True), ("offset_ratio", "offset / size", True),
         ("span_deg", "arc span (deg)", False), ("form_ratio", "form / size", True))


def _worst_relative(g, size):
    rad = ("orientation", "angle")  # radians already
    vals = [pg.value / size for pg in g.parameters.values() if pg.name not in rad]
    vals += [pg.value for pg in g.parameters.values() if pg.name in rad]
    return max(vals) if vals else None


def _plots(rep, docs) -> str:
    """Inline SVG scatter plots: each case's largest error (relative to its size; angles
    in radians) against each family parameter that varies; failed cases red, cases without
    a graded value on the top edge."""
    out = []
    w, h, m = 260, 170, 34
    for key, label, log in _AXES:
        xs = [d.get("parameters", {}).get(key) for d in docs]
        if any(x is None for x in xs) or len(set(xs)) < 2 or (log and min(xs) <= 0):
            continue
        tx = [math.log10(x) if log else float(x) for x in xs]
        x0, x1 = min(tx), max(tx)
        ys = []
        for d in docs:
            e = _worst_relative(rep["grades"][d["id"]], d["size"])
            ys.append(None if e is None else max(-17.0, min(1.0, math.log10(e) if e > 0
                                                            else -17.0)))
        pts = []
        for d, xv, yv in zip(docs, tx, ys):
            px = m + (w - m - 8) * (xv - x0) / (x1 - x0)
            py = 8 if yv is None else 8 + (h - m - 8) * (1.0 - yv) / 18.0
            ok = rep["grades"][d["id"]].passed
            pts.append(f'<circle cx="{px:.1f}" cy="{py:.1f}" r="3" fill="'
                       f'{"#0a6b1f" if ok else "#b00020"}"><title>{_e(d["id"])}</title>'
                       f"</circle>")
        ticks = "".join(f'<text x="{m - 4}" y="{8 + (h - m - 8) * (1 - t) / 18 + 4:.1f}" '
                        f'text-anchor="end">1e{t}</text>' for t in (0, -6, -12))
        xl = (f"1e{x0:.0f}" if log else f"{x0:g}", f"1e{x1:.0f}" if log else f"{x1:g}")
        out.append(f'<svg class="plot" width="{w}" height="{h}" viewBox="0 0 {w} {h}" '
                   f'role="img" aria-label="largest error against {_e(label)}">'
                   f'<rect x="{m}" y="8" width="{w - m - 8}" height="{h - m - 8}" '
                   f'fill="#fafafa" stroke="#999"/>{ticks}'
                   f'<text x="{m}" y="{h - m + 14}">{xl[0]}</text>'
                   f'<text x="{w - 8}" y="{h - m + 14}" text-anchor="end">{xl[1]}</text>'
                   f'<text x="{(w + m) / 2:.0f}" y="{h - 6}" text-anchor="middle">{_e(label)}'
                   f"</text>{''.join(pts)}</svg>")
    if not out:
        return ""
    return ('<div class="plots"><p class="note">Largest error of each case relative to its '
            "size (orientation, angle: radians), log scale, against the family parameters "
            "that vary; red: failed; on the top edge: nothing graded.</p>" + "".join(out)
            + "</div>")


def _anchor(label_index: int, case_id: str) -> str:
    return f"p{label_index}-{case_id}"


def _param_cell(pg) -> str:
    if pg is None:
        return '<td class="num">-</td>'
    cls = "pass" if pg.passed else "fail"
    title = (f"value {pg.value:.6g}; allowance {pg.allowance:.3g}; excess {pg.excess:.3g}; "
             f"MPE {pg.mpe:.3g}; digits {pg.digits}")
    return (f'<td class="num" title="{_e(title)}"><span class="{cls}">{_g(pg.excess)}</span>'
            f' / {_g(pg.mpe)}<br><span class="note">{_g(pg.value)} &minus; {_g(pg.allowance)}'
            f"</span></td>")


def render_html(reports, *, suite: str, suite_sha256: str, data_href: str = "") -> str:
    """The conformance report of one or more programs graded on one suite, as HTML.

    Parameters
    ----------
    reports : list of dict
        One per program under test: :func:`conformance.grade_suite`'s result with
        ``program`` (its label: the command or results file) and optionally ``runs`` (case
        id -> :class:`conformance.ProgramRun`) and ``timeout``.
    suite : str
        The suite folder as the user named it.
    suite_sha256 : str
        SHA-256 of the suite's ``manifest.json`` (which holds the SHA-256 of every file).
    data_href : str
        Prefix of links to the cases' data files (the suite folder relative to the report).

    Returns
    -------
    str
        A self-contained page (no script, no external resource).  Per case: ``excess /
        MPE`` of each performance value with ``value - allowance`` below it (the program is
        charged ``excess = max(0, value - allowance)``, docs/conformance.md).

    Examples
    --------
    >>> import os, tempfile
    >>> from conformance import generate, grade_suite, write_suite
    >>> d = os.path.join(tempfile.mkdtemp(), "s")
    >>> cases = generate("line", "MZ", "full", 2, seed=3)
    >>> _ = write_suite(d, cases, {"seed": 3})
    >>> res = {c.id: dict(c.reference) for c in cases}  # the exact answers
    >>> rep = grade_suite(d, res) | {"program": "exact widths"}
    >>> page = render_html([rep], suite=d, suite_sha256="0" * 64)
    >>> page.count('<tr class="case'), "2 of 2 cases passed" in page
    (2, True)
    """
    reports = list(reports)
    docs = reports[0]["cases"] if reports else []
    gen = reports[0].get("generator", {}) if reports else {}
    elements = sorted({d["element"] for d in docs})
    out = ["<!DOCTYPE html>", '<html lang="en"><head><meta charset="utf-8">',
           '<meta name="viewport" content="width=device-width, initial-scale=1">',
           f"<title>{REPORT_TITLE}: {_e(suite)}</title><style>{_CSS}</style></head><body>",
           f"<h1>{REPORT_TITLE}</h1>",
           '<p class="note">Performance values per ISO 10360-6 (position, orientation, '
           "size, a cone's apex angle, form), graded rounding-aware: a value printed with k "
           "decimals is allowed half a unit of its last digit, the reference its own "
           "uncertainty; a program passes a parameter when its excess over that allowance is "
           "at most the MPE.</p>",
           "<h2>Suite</h2><dl>", f"<dt>folder</dt><dd><code>{_e(suite)}</code></dd>",
           f"<dt>manifest SHA-256</dt><dd><code>{_e(suite_sha256)}</code></dd>",
           f"<dt>cases</dt><dd>{len(docs)} ({_e(', '.join(elements))})</dd>"]
    for k in ("element", "criterion", "family", "count", "seed", "n", "n_max",
              "tolerance_version"):
        if gen.get(k) is not None:
            out.append(f"<dt>generator {_e(k)}</dt><dd>{_e(gen[k])}</dd>")
    out.append("</dl>")

    params = _params_of(docs)
    out.append("<h2>Summary</h2><p class=\"note\">Per performance value: cases failed / "
               "graded; the largest excess / the MPE.  Runs: the cases where the program "
               "crashed, timed out or gave an unreadable answer.</p>"
               "<table class=\"summary\"><thead><tr><th>program</th>"
               "<th>verdict</th><th>cases passed</th><th>runs failed</th>")
    out += [f"<th>{p}</th>" for p in params]
    out.append("</tr></thead><tbody>")
    for i, rep in enumerate(reports):
        grades = rep["grades"]
        n_ok = sum(g.passed for g in grades.values())
        row = [f'<tr class="program"><td><code>{_e(rep["program"])}</code></td>',
               f"<td>{_verdict(rep['passed'])}</td>",
               f'<td class="num">{n_ok} of {len(grades)} cases passed</td>']
        runs = rep.get("runs")
        if runs is None:
            row.append("<td>(results file)</td>")
        else:
            bad = {}
            for r in runs.values():
                if r.status != "ok":
                    bad[r.status] = bad.get(r.status, 0) + 1
            row.append("<td>" + (_e(", ".join(f"{v} {k}" for k, v in sorted(bad.items())))
                                 or "none") + "</td>")
        for p in params:
            s = rep["summary"].get(p)
            row.append('<td class="num">-</td>' if s is None else
                       f'<td class="num">{s["failed"]} / {s["graded"]}, '
                       f'{_g(s["max_excess"])} / {_g(s["mpe"])}</td>')
        out.append("".join(row) + "</tr>")
    out.append("</tbody></table>")

    if reports:
        out.append('<h3>Per element</h3><table class="elements"><thead><tr><th>program</th>'
                   + "".join(f"<th>{_e(el)}</th>" for el in elements)
                   + "</tr></thead><tbody>")
        for rep in reports:
            cells = []
            for el in elements:
                ids = [d["id"] for d in docs if d["element"] == el]
                ok = sum(rep["grades"][k].passed for k in ids)
                cells.append(f"<td>{_verdict(ok == len(ids))} {ok} / {len(ids)}</td>")
            out.append(f"<tr><td><code>{_e(rep['program'])}</code></td>{''.join(cells)}</tr>")
        out.append("</tbody></table>")

    for i, rep in enumerate(reports):
        runs = rep.get("runs") or {}
        out.append(f"<h2>Program {i + 1}: <code>{_e(rep['program'])}</code></h2>")
        if rep.get("timeout") is not None:
            out.append(f'<p class="note">Run once per case, timeout {rep["timeout"]:g} s; '
                       f"a crash, timeout or unreadable answer fails the case.</p>")
        worst = worst_cases(rep)
        if worst:
            out.append("<p>Worst cases (largest excess / MPE): " + ", ".join(
                f'<a href="#{_e(_anchor(i, k))}">{_e(k)}</a> ({_g(r)})' for r, k in worst)
                + "</p>")
        for el in elements:
            el_docs = [d for d in docs if d["element"] == el]
            el_params = _params_of(el_docs)
            ok = sum(rep["grades"][d["id"]].passed for d in el_docs)
            out.append(f'<section class="element" data-program="{i}" '
                       f'data-element="{_e(el)}">')
            out.append(f"<h3>{_e(el)}: {_verdict(ok == len(el_docs))} {ok} of "
                       f"{len(el_docs)} cases passed</h3>")
            out.append(_plots(rep, el_docs))
            out.append(f'<table class="cases" data-program="{i}" data-element="{_e(el)}">'
                       "<thead><tr><th>case</th><th>provenance</th><th>verdict</th>"
                       + "".join(f"<th>{p}<br><span class=\"note\">excess / MPE</span></th>"
                                 for p in el_params)
                       + "<th>time (s)</th><th>message</th></tr></thead><tbody>")
            for d in el_docs:
                g = rep["grades"][d["id"]]
                run = runs.get(d["id"])
                link = (f'<a href="{_e(quote(data_href + d["id"] + ".csv"))}">'
                        f'{_e(d["id"])}</a>' if data_href is not None else _e(d["id"]))
                cells = [f'<tr class="case{"" if g.passed else " failed"}" '
                         f'id="{_e(_anchor(i, d["id"]))}"><td class="id">{link}</td>',
                         f"<td>{_provenance(d)}</td><td>{_verdict(g.passed)}</td>"]
                cells += [_param_cell(g.parameters.get(p)) for p in el_params]
                cells.append(f'<td class="num">{"" if run is None else f"{run.seconds:.2f}"}'
                             f'</td><td class="msg">{_e(g.message)}</td></tr>')
                out.append("".join(cells))
            out.append("</tbody></table></section>")
    out.append('<p class="note">Written by tolerance conformance grade; the reference '
               "values, their uncertainty and the grading rules: docs/conformance.md.</p>")
    out.append("</body></html>")
    return "\n".join(out) + "\n"
