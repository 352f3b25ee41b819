"""The roundness evaluation in the renderings: RONt/p/v/q unfiltered and filtered, the
filter, the harmonics, and what of them is proved (text, JSON and HTML views)."""

from __future__ import annotations

import html
import math

from reference import Verdict

from ._decision import UNIT_SYMBOLS, convert

__all__ = ["parameter_rows", "evaluation_lines", "evaluation_json", "evaluation_html",
           "polar_html", "PARAMETERS_DEFINITION", "FILTER_STANDARD", "FILTER_DEFAULT"]

PARAMETERS_DEFINITION = (
    "ISO 12181-1:2011, 3.2.2-3.2.5, about each reference circle's own centre: "
    "RONt = r_outer - r_inner (peak to valley), RONp = r_outer - rho (peak to reference), "
    "RONv = rho - r_inner (reference to valley), RONq = root mean square of |p - c| - rho "
    "over the profile's points; rho the circle's radius (MZC: the mean of its two circles)")

FILTER_STANDARD = ("ISO 16610-21:2011 Gaussian profile filter on the closed profile "
                   "(periodic convolution, by DFT), cut-off in undulations per revolution "
                   "(ISO 12181-2:2011)")

_KEYS = ("ront", "ronp", "ronv", "ronq")


def _proved_ront(report, name: str) -> bool:
    """Only the MZC RONt of a certified MZC is proved (the certificate's zone width)."""
    if name != "MZC":
        return False
    e = report["MZC"]
    return e.evaluated and e.verdict == Verdict.CERTIFIED.value


def _status(report, name: str, filtered: bool) -> str:
    if filtered:
        return "computed on the filtered profile (not proved)"
    if _proved_ront(report, name):
        return ("RONt certified (the zone is proved minimal for these points); RONp, RONv, "
                "RONq computed")
    return "computed (not proved)"


def parameter_rows(report) -> list[tuple[str, str, tuple[str, ...], str]]:
    """``(reference, profile, (RONt, RONp, RONv, RONq) rounded, status)`` rows; empty
    without an evaluation.  Values in the form unit, rounded like RONt of the table."""
    ev = report.evaluation
    if ev is None:
        return []
    rows = []
    blocks = [("unfiltered", ev.raw, False)]
    if ev.cutoff is not None:
        blocks.append((f"{ev.cutoff:g} UPR", ev.filtered, True))
    for label, block, filtered in blocks:
        for name, p in block:
            if isinstance(p, str):
                rows.append((name, label, ("-",) * 4, f"not evaluated: {p}"))
                continue
            vals = tuple(report.fmt_form(getattr(p, k)) for k in _KEYS)
            rows.append((name, label, vals, _status(report, name, filtered)))
    return rows


#: what an unfiltered report says about the filter (the tool's default and its source)
FILTER_DEFAULT = ("filter: none, the default of this tool (it filters only when asked: "
                  "--filter UPR, filter=UPR): every value is of the points as given, which is "
                  "what the certificates cover; ISO 12181-2:2011 lists the cut-offs 15, 50, "
                  "150, 500, 1500 UPR of the ISO 16610-21 Gaussian filter, and the one that "
                  "applies belongs to the specification (drawing or contract): an "
                  "instrument's filtered RONt (e.g. 50 UPR) is comparable only with a "
                  "filtered one")


def _filter_sentence(report) -> str:
    """The filter: the default statement (:data:`FILTER_DEFAULT`) or the filter applied."""
    ev = report.evaluation
    if ev is None or ev.cutoff is None:
        return FILTER_DEFAULT
    prof = ev.profile
    how = ("resampled onto them by periodic linear interpolation of the deviation against "
           "the angle" if prof.resampled else "the points as measured (already equiangular)")
    c = f"{ev.cutoff:g}"
    return (f"filter: {FILTER_STANDARD}; Gaussian, cut-off {c} UPR, transmission "
            f"a_k = exp(-pi (alpha k / {c})^2), alpha = sqrt(ln 2 / pi) (50 % at {c} UPR, "
            f"mean radius kept); {prof.n} equiangular points about the LSC centre ({how}); "
            "the four reference circles re-associated on the filtered profile; filtered as "
            "asked (the default is no filter; the certificates cover the unfiltered points)"
            + ("; the decision compares the unfiltered RONt (proved when the MZC is "
               "certified)" if report.decision is not None else ""))


def _harmonics_sentence(report) -> str | None:
    ev = report.evaluation
    h = None if ev is None else ev.harmonics
    if h is None:
        return None
    unit = report.form_units
    top = ", ".join(f"{k} UPR {report.fmt_form(a)}" for k, a in h.dominant(5))
    lob = "none" if h.lobing is None else f"{h.lobing} UPR"
    grid = ("resampled by periodic linear interpolation onto" if ev.profile.resampled
            else "on")
    return (f"harmonics 1..{len(h.orders)} of the unfiltered profile about the LSC centre "
            f"(DFT, {grid} {ev.profile.n} equiangular points; amplitude / {unit}): dominant "
            f"lobing {lob}; "
            f"largest (orders >= 2): {top or 'none'}; order 1 "
            f"{report.fmt_form(h.amplitudes[0])} (an offset from the LSC centre)")


def evaluation_lines(report) -> list[str]:
    """The text report's block: the parameter table, the filter, the harmonics."""
    rows = parameter_rows(report)
    if not rows:
        return [_filter_sentence(report)]
    unit = report.form_units
    head = ("ref", "profile", f"RONt / {unit}", f"RONp / {unit}", f"RONv / {unit}",
            f"RONq / {unit}", "what is proved")
    table = [head] + [(r, prof, *vals, status) for r, prof, vals, status in rows]
    widths = [max(len(t[i]) for t in table) for i in range(6)]
    lines = ["ISO 12181-1 parameters about each reference circle (unfiltered: the points "
             "as given):"]
    for t in table:
        cells = [t[0].ljust(widths[0]), t[1].ljust(widths[1])] + \
                [t[i].rjust(widths[i]) for i in range(2, 6)] + [t[6]]
        lines.append("  " + "  ".join(cells).rstrip())
    lines.append("  " + PARAMETERS_DEFINITION)
    for sentence in (_filter_sentence(report), _harmonics_sentence(report)):
        if sentence:
            lines.append(sentence)
    return lines


def _params_json(report, block, filtered: bool) -> dict:
    out = {}
    for name, p in block:
        if isinstance(p, str):
            out[name] = {"evaluated": False, "reason": p}
            continue
        d = {k: float(getattr(p, k)) for k in _KEYS}
        d["reference_radius"] = float(p.rho)
        d["units"] = report.units
        d["form"] = {"units": report.form_units,
                     **{k: convert(getattr(p, k), report.units, report.form_units)
                        for k in _KEYS}}
        d["evaluated"] = True
        d["proved"] = ["ront"] if (not filtered and _proved_ront(report, name)) else []
        d["status"] = _status(report, name, filtered)
        out[name] = d
    return out


def evaluation_json(report) -> dict:
    """The additive ``tolerance.circle/1`` fields ``parameters``, ``filter`` and
    ``harmonics`` (each ``None`` when not evaluated), full precision, input unit (with a
    ``form`` copy in the form unit)."""
    ev = report.evaluation
    if ev is None:
        return {"parameters": None, "filter": None, "harmonics": None}
    prof = ev.profile
    params = {"definition": PARAMETERS_DEFINITION, "filter_statement": _filter_sentence(report),
              "profile": {"angles_about": "LSC", "center": list(prof.center),
                          "radius": prof.radius, "n": prof.n,
                          "equiangular": (None if prof.grid is None
                                          else not prof.resampled),
                          "max_gap_degrees": math.degrees(prof.max_gap)},
              "unfiltered": _params_json(report, ev.raw, False)}
    flt = None
    if ev.cutoff is not None:
        flt = {"type": ev.filter_type, "standard": FILTER_STANDARD, "cutoff_upr": ev.cutoff,
               "alpha": math.sqrt(math.log(2) / math.pi),
               "transmission": f"a_k = exp(-pi (alpha k / {ev.cutoff:g})**2)",
               "points": prof.n, "resampled": prof.resampled,
               "resampling": ("periodic linear interpolation of the deviation against the "
                              "angle onto n equiangular angles from the smallest point angle"
                              if prof.resampled else None),
               "parameters": _params_json(report, ev.filtered, True)}
    harm = None
    if ev.harmonics is not None:
        h = ev.harmonics
        harm = {"of": "unfiltered profile about the LSC centre", "orders": list(h.orders),
                "amplitudes": list(h.amplitudes), "phases": list(h.phases),
                "phase_convention": "w(theta) = sum_k amplitude_k cos(k theta + phase_k), "
                                    "theta counter-clockwise from +x, radians",
                "units": report.units, "lobing": h.lobing,
                "dominant": [list(p) for p in h.dominant(5)]}
    return {"parameters": params, "filter": flt, "harmonics": harm}


def _e(x) -> str:
    return html.escape("" if x is None else str(x), quote=True)


def _sentence(text: str) -> str:
    return text[0].upper() + text[1:]


def evaluation_html(report, w) -> None:
    """The HTML section of the ISO 12181-1 parameters and the filter (without an
    evaluation: the filter statement alone); :func:`polar_html` draws the plots."""
    rows = parameter_rows(report)
    if not rows:
        w(f'<p class="small" id="filter">{_e(_sentence(_filter_sentence(report)))}.</p>')
        return
    unit = _e(UNIT_SYMBOLS[report.form_units])
    w("<section>")
    w("<h2>ISO 12181-1 parameters</h2>")
    w('<table id="parameters"><tr><th>Reference</th><th>Profile</th><th>RONt</th>'
      "<th>RONp</th><th>RONv</th><th>RONq</th><th>What is proved</th></tr>")
    w('<tr class="units"><th></th><th></th>' + f"<th>{unit}</th>" * 4 + "<th></th></tr>")
    for name, prof, vals, status in rows:
        cls = "certified" if status.startswith("RONt certified") else "computed"
        w(f"<tr><td><b>{_e(name)}</b></td><td>{_e(prof)}</td>"
          + "".join(f'<td class="num">{_e(v)}</td>' for v in vals)
          + f'<td class="{cls} small">{_e(status)}</td></tr>')
    w("</table>")
    w(f'<p class="small">{_e(PARAMETERS_DEFINITION)}.</p>')
    w(f'<p class="small" id="filter">{_e(_sentence(_filter_sentence(report)))}.</p>')
    w("</section>")


def polar_html(report, size_mm: float = 52.0) -> tuple[list[str], list[str]]:
    """The HTML of the polar plot (with the section's heading) and of the harmonic chart
    with the legend, for two cells of the printed page's grid (the polar plot
    ``size_mm`` wide); both empty without an evaluation."""
    from ._plot import harmonics_svg, polar_geometry, polar_svg, LEGEND, STYLES

    if not parameter_rows(report):
        return [], []
    geom = polar_geometry(report)
    hsvg = harmonics_svg(report, width_mm=86.0, height_mm=25.0)
    plot = ['<section id="polar"><h2>Polar plot' + (" and harmonics" if hsvg else "")
            + "</h2>", polar_svg(geom, report, size_mm=size_mm), "</section>"]
    chart = ['<section id="harmonics"><div class="plots">'] + ([hsvg] if hsvg else [])
    present = {"profile"} | {label for label, _ in geom.circles}
    if geom.filtered is not None:
        present.add("filtered")
    items = []
    for key, text in LEGEND.items():
        if text is None or key not in present:
            continue
        col, _, dash = STYLES[key]
        style = "dashed" if dash else "solid"
        items.append(f'<span class="key"><span style="display:inline-block; width:6mm; '
                     f'vertical-align:middle; border-top:1.5px {style} {col}"></span>&nbsp;'
                     f"{_e(text)}</span>")
    items.append('<span class="key" style="color:#1f5fbf">\u25cf MZC outer contacts, '
                 "\u25cb inner contacts</span>")
    h = _harmonics_sentence(report)
    chart.append('<p class="small plot-side" id="legend">' + " ".join(items)
                 + "<br>The radial deviation about the LSC centre is magnified, the angle "
                 "true; each reference circle is drawn through its exact deviation along "
                 "every ray from the LSC centre." + (f" {_e(_sentence(h))}." if h else "")
                 + "</p>")
    return plot, chart + ["</div></section>"]
