"""The PDF roundness report (:func:`to_pdf`), drawn with matplotlib's ``pdf`` backend.

Why matplotlib: it is already the project's plotting library (the ``plot`` extra), draws
vector paths, embeds its fonts as TrueType subsets (``pdf.fonttype = 42``), needs no
browser and no system library, and writes a reproducible file (no creation date).  The
page carries the text report's content (:func:`tolerance.report.to_text`) and the same
polar plot and harmonic chart as the HTML (:mod:`tolerance.report._plot`).
"""

from __future__ import annotations

import io
import math
import textwrap

import numpy as np

from ._decision import UNIT_SYMBOLS
from ._plot import LEGEND, STYLES, polar_geometry, runs

__all__ = ["to_pdf", "PDF_EXTRA"]

#: how to install what :func:`to_pdf` needs
PDF_EXTRA = 'pip install "tolerance[report]"'

_A4 = (8.27, 11.69)  # inches
_FONT = 6.2  # points, monospace body
_WRAP = 118  # characters per line at that size across the page


def _require():
    try:
        import matplotlib  # noqa: F401
        from matplotlib.backends.backend_pdf import PdfPages  # noqa: F401
    except ImportError:  # pragma: no cover - matplotlib is in the test extra
        raise ImportError(f"the PDF report needs matplotlib: {PDF_EXTRA}") from None


def _dash(d):
    if not d:
        return "solid"
    a, b = (float(x) for x in d.split(","))
    return (0, (a * 2.0, b * 2.0))


def _polar(ax, geom, report):
    """The polar plot on ``ax`` (data coordinates: plot radius 1)."""
    for deg in range(0, 360, 30):
        a = math.radians(deg)
        ax.plot([0, math.cos(a)], [0, math.sin(a)], color="#dddddd", lw=0.3)
        ax.text(1.08 * math.cos(a), 1.08 * math.sin(a), f"{deg}\u00b0", fontsize=5,
                ha="center", va="center", color="#555555")
    t = [2 * math.pi * i / 360 for i in range(361)]
    for dev, rho in geom.rings:
        ax.plot([rho * math.cos(a) for a in t], [rho * math.sin(a) for a in t],
                color="#cccccc", lw=0.3, ls=(0, (2, 2)))
        a = math.radians(75)
        ax.text(rho * math.cos(a), rho * math.sin(a), "0" if dev == 0 else f"{dev:+g}",
                fontsize=4.2, color="#888888")
    circles = dict(geom.circles)
    if "MZC inner" in circles and "MZC outer" in circles and \
            runs(circles["MZC inner"])[1] and runs(circles["MZC outer"])[1]:
        o, i = circles["MZC outer"], circles["MZC inner"]
        ax.fill(list(o[:, 0]) + list(i[::-1, 0]), list(o[:, 1]) + list(i[::-1, 1]),
                color="#1f5fbf", alpha=0.10, lw=0)
    for label, xy in geom.circles:
        col, width, dash = STYLES[label]
        for i, piece in enumerate(runs(xy)[0]):  # matplotlib breaks a line at NaN too
            ax.plot(piece[:, 0], piece[:, 1], color=col, lw=width * 2.835, ls=_dash(dash),
                    label=LEGEND.get(label) if i == 0 else None)
    col, width, _ = STYLES["profile"]
    prof = geom.profile
    if geom.closed:
        prof = np.r_[prof, prof[:1]]
    ax.plot(prof[:, 0], prof[:, 1], color=col, lw=width * 2.835, label=LEGEND["profile"])
    if geom.filtered is not None:
        col, width, _ = STYLES["filtered"]
        f = geom.filtered
        ax.plot(list(f[:, 0]) + [f[0, 0]], list(f[:, 1]) + [f[0, 1]], color=col,
                lw=width * 2.835, label=LEGEND["filtered"])
    for which, x, y in geom.contacts:
        ax.plot([x], [y], "o", ms=2.2, mec="#1f5fbf", mew=0.5,
                mfc="#1f5fbf" if which == "outer" else "#ffffff")
    ax.set_xlim(-1.15, 1.15)
    ax.set_ylim(-1.15, 1.15)
    ax.set_aspect("equal")
    ax.axis("off")


def _bars(ax, report):
    h = report.evaluation.harmonics
    factor = float(report.form_factor)
    amps = [a * factor for a in h.amplitudes]
    ax.bar(h.orders, amps, width=0.8, color="#1f5fbf")
    ax.set_xlim(0.4, len(h.orders) + 0.6)
    ax.set_xlabel("undulations per revolution", fontsize=5.5)
    ax.set_ylabel(f"amplitude / {UNIT_SYMBOLS[report.form_units]}", fontsize=5.5)
    ax.tick_params(labelsize=5)
    ax.set_title("harmonics of the unfiltered profile", fontsize=6)
    for side in ("top", "right"):
        ax.spines[side].set_visible(False)


def _header_lines(report) -> list[str]:
    lines = [f"part / drawing: {report.part or '________________________'}    "
             f"date: {report.date or '____________'}",
             f"input sha256 {report.input_sha256}"]
    if report.points_sha256:
        lines.append(f"points sha256 {report.points_sha256}")
    return lines


def to_pdf(report) -> bytes:
    """The roundness report as PDF bytes: one A4 page (more when the text is longer).

    Title, header (part, date, hashes), the polar plot and the harmonic chart (when the
    report has an evaluation), then the text report (:func:`tolerance.report.to_text`):
    reference circles, decision, parameters, what is certified and what is computed,
    notes; provenance (library and versions) in the footer and the PDF metadata.  Fonts are
    embedded (TrueType, ``pdf.fonttype = 42``); no creation date, so the same report gives
    the same bytes.

    Parameters
    ----------
    report : CircleReport
        From :func:`circle_report`.

    Returns
    -------
    bytes
        The PDF file.

    Examples
    --------
    >>> import reference
    >>> from tolerance.report import REFERENCES, circle_report, to_pdf
    >>> pts = reference.validate_points([[1, 0], [0, 1], [-1, 0], [0, -1.01]])
    >>> res = {name: getattr(reference, func)(pts) for name, func, _ in REFERENCES}
    >>> pdf = to_pdf(circle_report(res, source="c.csv", input_sha256="0" * 64, n_points=4))
    >>> pdf[:5], pdf.rstrip().endswith(b"%%EOF")
    (b'%PDF-', True)
    """
    _require()
    import matplotlib
    from matplotlib.backends.backend_pdf import PdfPages
    from matplotlib.figure import Figure

    from ._text import to_text

    body = []
    for line in _header_lines(report) + [""] + to_text(report).splitlines():
        indent = len(line) - len(line.lstrip())
        wrapped = textwrap.wrap(line, _WRAP, subsequent_indent=" " * (indent + 4),
                                break_long_words=True, break_on_hyphens=False)
        body.extend(wrapped or [""])
    geom = polar_geometry(report)
    has_harm = report.evaluation is not None and report.evaluation.harmonics is not None
    line_h = _FONT * 1.3 / 72 / _A4[1]  # figure fraction per line
    title = "Roundness evaluation report"
    sub = ("ISO 12181-1 reference circles, RONt/p/v/q; each zone checked by a solver-free "
           "verifier (the computation verdicts concern the points, not the part)")
    meta = {"Title": f"{title} - {report.source or 'points'}",
            "Subject": "roundness (ISO 12181-1); " + (
                f"decision: {report.decision.result}" if report.decision else "no decision"),
            "Creator": f"tolerance {report.library_version}", "Producer": "matplotlib",
            "CreationDate": None}
    buf = io.BytesIO()
    rc = {"pdf.fonttype": 42, "font.family": "DejaVu Sans", "svg.fonttype": "none",
          "path.simplify": False}
    with matplotlib.rc_context(rc), PdfPages(buf, metadata=meta) as pdf:
        remaining = list(body)
        page = 0
        while page == 0 or remaining:
            fig = Figure(figsize=_A4)
            top = 0.965
            if page == 0:
                fig.text(0.06, top, title, fontsize=13, weight="bold", va="top")
                fig.text(0.06, top - 0.022, sub, fontsize=6.5, va="top")
                top -= 0.04
                if geom is not None:
                    ax = fig.add_axes((0.04, top - 0.36, 0.46, 0.36))
                    _polar(ax, geom, report)
                    mag = geom.paper_magnification(0.46 * _A4[0] * 25.4 / 2 / 1.15,
                                                   report.units)
                    unit = UNIT_SYMBOLS[report.form_units]
                    fig.text(0.06, top - 0.372, f"polar plot: radial deviation about the LSC "
                             f"centre magnified \u00d7{mag:.3g}, rings every {geom.step:g} "
                             f"{unit} from the LSC circle; \u25cf/\u25cb MZC outer/inner "
                             "contacts", fontsize=5.2, va="top")
                    if has_harm:
                        bx = fig.add_axes((0.58, top - 0.24, 0.37, 0.20))
                        _bars(bx, report)
                    handles, labels = ax.get_legend_handles_labels()
                    fig.legend(handles, labels, loc="upper left", fontsize=5.5,
                               frameon=False, bbox_to_anchor=(0.57, top - (0.27 if has_harm
                                                                       else 0.05)))
                    top -= 0.39
            n_lines = int((top - 0.04) / line_h)
            chunk, remaining = remaining[:n_lines], remaining[n_lines:]
            fig.text(0.05, top, "\n".join(chunk), family="DejaVu Sans Mono", fontsize=_FONT,
                     va="top", linespacing=1.3)
            fig.text(0.05, 0.018, f"tolerance {report.library_version}; "
                     + ", ".join(f"{k} {v}" for k, v in report.environment)
                     + f"; page {page + 1}", fontsize=5, color="#444444")
            pdf.savefig(fig)
            page += 1
    return buf.getvalue()
