"""The polar roundness plot and the harmonic bar chart: geometry (shared by the HTML's SVG
and the PDF) and the SVG rendering.

The plot follows the roundness instruments' convention: the angle is true, the radial
deviation from the LSC circle magnified.  A deviation ``delta`` (input unit, about the LSC
centre) is drawn at the plot radius ``rho(delta) = B + M (delta - lo)`` (``B = 0.35``,
``M = 0.6 / (hi - lo)`` of the plot radius, ``[lo, hi]`` the range of the profile and of
the MZC circles at the points' angles), so the profile fills the outer 60 % of the plot
(an MCC or MIC far from a short arc is cut where it leaves the plot).  A reference
circle (centre ``c``, radius ``r``) is drawn through its exact deviation along each ray
from the LSC centre ``c0``: with ``e = c - c0`` and ``u`` the ray's direction,
``delta(u) = u.e + (r - R0) + ((u.e)**2 - |e|**2) / (sqrt(r**2 - |e|**2 + (u.e)**2) + r)``.
"""

from __future__ import annotations

import html
import math
from dataclasses import dataclass, field

import numpy as np

from ._decision import UNIT_SYMBOLS, unit_factor
from ._rounding import round_half_even

__all__ = ["polar_geometry", "PolarGeometry", "polar_svg", "harmonics_svg", "nice_step"]

_BASE, _SPAN = 0.35, 0.6
#: most profile vertices drawn (longer profiles: the extremes of each angular bin)
MAX_VERTICES = 4000


def nice_step(x: float) -> float:
    """The smallest of 1, 2, 5 times a power of ten that is ``>= x`` (``x > 0``).

    Examples
    --------
    >>> from tolerance.report._plot import nice_step
    >>> nice_step(0.0013), nice_step(3.0), nice_step(7.0)
    (0.002, 5.0, 10.0)
    """
    e = math.floor(math.log10(x))
    for m in (1, 2, 5, 10):
        s = float(round_half_even(m * 10.0 ** e, max(0, -e) + 1))
        if s >= x * (1 - 1e-12):
            return s
    return 10.0 ** (e + 1)  # pragma: no cover - the loop ends at 10 * 10**e


def _nice_top(x: float) -> float:
    """The axis top: the smallest of 1, 1.2, 1.5, 2, 2.5, 3, 4, 5, 6, 8 times a power of
    ten that is ``>= x``."""
    e = math.floor(math.log10(x))
    for m in (1, 1.2, 1.5, 2, 2.5, 3, 4, 5, 6, 8, 10):
        if m * 10.0 ** e >= x * (1 - 1e-12):
            return float(f"{m * 10.0 ** e:.3g}")
    return 10.0 ** (e + 1)  # pragma: no cover


@dataclass(frozen=True)
class PolarGeometry:
    """The polar plot in plot coordinates (plot radius 1, y up).

    Attributes
    ----------
    profile : ndarray, shape (m, 2)
        The measured profile, closed polyline in angle order (decimated to the extremes of
        :data:`MAX_VERTICES` / 2 angular bins when longer).
    filtered : ndarray or None
        The filtered profile (grid), when the report has a filter.
    circles : tuple of (str, ndarray)
        ``("LSC", xy)``, ``("MZC inner", xy)``, ``("MZC outer", xy)``, ``("MCC", xy)``,
        ``("MIC", xy)`` for the references evaluated (721 points around; rows of NaN where
        the circle leaves the plot: a far centre on a short arc).
    contacts : tuple of (str, float, float)
        ``("outer" | "inner", x, y)`` of the MZC contact points.
    rings : tuple of (float, float)
        ``(deviation in the form unit, plot radius)`` of the scale rings.
    step : float
        The rings' spacing in the form unit.
    magnification : float
        Plot radius per input unit of deviation (the renderer multiplies by its plot radius
        and converts the units).
    closed : bool
        ``False`` for a partial arc: :attr:`profile` starts after its widest gap and is
        drawn open.
    """

    profile: np.ndarray = field(repr=False)
    filtered: np.ndarray | None = field(repr=False)
    circles: tuple = field(repr=False)
    contacts: tuple = field(repr=False)
    rings: tuple = ()
    step: float = 0.0
    magnification: float = 0.0
    closed: bool = True

    def paper_magnification(self, plot_radius_mm: float, units: str) -> float:
        """The magnification at a printed plot radius: printed mm per mm of deviation."""
        return self.magnification * plot_radius_mm / float(unit_factor(units, "mm"))


def _decimate(theta: np.ndarray, dev: np.ndarray) -> np.ndarray:
    """Indices, in angle order, of the profile to draw (all, or each bin's extremes)."""
    order = np.argsort(theta, kind="stable")
    if theta.size <= MAX_VERTICES:
        return order
    nb = MAX_VERTICES // 2
    bins = np.minimum((theta * (nb / (2 * math.pi))).astype(int), nb - 1)
    by = np.lexsort((dev, bins))
    b = bins[by]
    first = np.r_[True, b[1:] != b[:-1]]
    last = np.r_[b[1:] != b[:-1], True]
    keep = np.unique(np.r_[by[first], by[last]])
    return keep[np.argsort(theta[keep], kind="stable")]


def _circle_deviation(theta, e, r, R0):
    u_e = np.cos(theta) * e[0] + np.sin(theta) * e[1]
    e2 = e[0] ** 2 + e[1] ** 2
    root = np.sqrt(np.maximum(r * r - e2 + u_e * u_e, 0.0))
    return u_e + (r - R0) + (u_e * u_e - e2) / (root + r)


def polar_geometry(report) -> PolarGeometry | None:
    """The polar plot of ``report`` (a :class:`CircleReport` with an evaluation), or
    ``None`` without one.

    Examples
    --------
    >>> import numpy as np, reference
    >>> from tolerance.filters import evaluate_roundness
    >>> from tolerance.report import REFERENCES, circle_report
    >>> from tolerance.report._plot import polar_geometry
    >>> t = 2 * np.pi * np.arange(90) / 90
    >>> pts = np.c_[(5 + 0.01 * np.cos(3 * t)) * np.cos(t), (5 + 0.01 * np.cos(3 * t)) * np.sin(t)]
    >>> res = {n: getattr(reference, f)(pts) for n, f, _ in REFERENCES}
    >>> rep = circle_report(res, source=None, input_sha256="0" * 64, n_points=90,
    ...                     evaluation=evaluate_roundness(pts, res))
    >>> g = polar_geometry(rep)
    >>> [name for name, _ in g.circles], g.step, len(g.contacts) >= 4
    (['LSC', 'MZC inner', 'MZC outer', 'MCC', 'MIC'], 0.005, True)
    >>> bool(np.all(np.hypot(*g.profile.T) <= 0.95 + 1e-12))
    True
    """
    ev = getattr(report, "evaluation", None)
    if ev is None:
        return None
    prof = ev.profile
    c0 = np.asarray(prof.center, dtype=float)
    R0 = prof.radius
    ang = np.linspace(0.0, 2 * math.pi, 721)
    curves = []
    for e in report.references:
        if not e.evaluated:
            continue
        res = e.result
        ec = np.asarray(res.center, dtype=float) - c0
        radii = ((("MZC inner", float(res.r_inner)), ("MZC outer", float(res.r_outer)))
                 if e.name == "MZC" else ((e.name, float(res.radius)),))
        for label, r in radii:
            # the range: the circles where the points are (on a short arc a circle about a
            # far centre leaves the plot elsewhere; it is cut there, not fitted in)
            curves.append((label, _circle_deviation(ang, ec, r, R0),
                           _circle_deviation(prof.theta, ec, r, R0)))
    idx = _decimate(prof.theta, prof.deviation)
    # the range: the profile and the MZC (it holds the profile); an MCC or MIC far from
    # the profile (a short arc) is cut where it leaves the plot
    pieces = [prof.deviation] + [d for label, _, d in curves if label.startswith("MZC")]
    filtered_dev = None
    if ev.filtered_grid is not None:
        filtered_dev = np.asarray(ev.filtered_grid, dtype=float)
        pieces.append(filtered_dev)
    lo = min(float(np.min(p)) for p in pieces)
    hi = max(float(np.max(p)) for p in pieces)
    # a perfect circle (RONt 0 or rounding noise): at least 1e-12 of the radius
    span = max(hi - lo, 1e-12 * abs(R0), 1e-300)
    M = _SPAN / span

    def xy(theta, dev):
        rho = _BASE + M * (np.asarray(dev) - lo)
        return np.c_[rho * np.cos(theta), rho * np.sin(theta)]

    profile = xy(prof.theta[idx], prof.deviation[idx])
    # a partial arc (a gap wider than 4 mean spacings) is drawn open at its widest gap
    ts = prof.theta[idx]
    gaps = np.diff(np.r_[ts, ts[0] + 2 * math.pi])
    closed = bool(gaps.max() <= 4 * 2 * math.pi / max(prof.n, 1))
    in_gap = np.zeros(ang.size, dtype=bool)
    if not closed:
        k = int(np.argmax(gaps)) + 1
        profile = np.r_[profile[k:], profile[:k]]
        gap_start = ts[k - 1]  # the circles are drawn over the arc only
        in_gap = np.mod(ang - gap_start, 2 * math.pi) < gaps.max()
        in_gap &= np.mod(ang - gap_start, 2 * math.pi) > 0
    filtered = None
    if filtered_dev is not None:
        filtered = xy(prof.grid_theta, filtered_dev)
    contacts = []
    mzc = next((e for e in report.references if e.name == "MZC" and e.evaluated), None)
    if mzc is not None:
        for which, ids in (("outer", mzc.result.contacts_outer),
                           ("inner", mzc.result.contacts_inner)):
            for i in ids or ():
                p = xy(prof.theta[int(i)], prof.deviation[int(i)])[0]
                contacts.append((which, float(p[0]), float(p[1])))
    factor = float(report.form_factor)
    step_form = nice_step(span * factor / 5.0)
    step = step_form / factor
    rings = []
    j = math.ceil(lo / step - 1e-9)
    while j * step <= hi + 1e-9 * span:
        rings.append((j * step_form, _BASE + M * (j * step - lo)))
        j += 1
    circles = []
    for label, d, _ in curves:
        c = xy(ang, d)
        rho = _BASE + M * (d - lo)
        c[~((rho >= 0.02) & (rho <= 1.12) & np.isfinite(rho)) | in_gap] = np.nan
        circles.append((label, c))
    return PolarGeometry(profile=profile, filtered=filtered, circles=tuple(circles),
                         contacts=tuple(contacts), rings=tuple(rings), step=step_form,
                         magnification=M, closed=closed)


#: (stroke colour, width in mm, dash) of each curve of the plot (SVG and PDF)
STYLES = {"profile": ("#000000", 0.22, None), "filtered": ("#c0392b", 0.3, None),
          "LSC": ("#777777", 0.25, None), "MZC inner": ("#1f5fbf", 0.3, None),
          "MZC outer": ("#1f5fbf", 0.3, None), "MCC": ("#2e8b57", 0.25, "1.2,0.8"),
          "MIC": ("#d2691e", 0.25, "1.2,0.8")}
LEGEND = {"profile": "measured profile", "filtered": "filtered profile",
          "LSC": "LSC", "MZC inner": "MZC inner and outer (the zone)", "MZC outer": None,
          "MCC": "MCC", "MIC": "MIC"}


def _path(xy, R) -> str:
    pts = " ".join(f"{x * R:.3f},{-y * R:.3f}" for x, y in xy)
    return pts


def runs(xy):
    """The pieces of a curve between its NaN rows, and whether it is whole (no NaN)."""
    bad = ~np.isfinite(xy).all(axis=1)
    if not bad.any():
        return [xy], True
    out, start = [], None
    for i, b in enumerate(np.r_[bad, True]):
        if not b and start is None:
            start = i
        elif b and start is not None:
            if i - start >= 2:
                out.append(xy[start:i])
            start = None
    if len(out) > 1 and not bad[0] and not bad[-1]:  # the run across 0 degrees
        out = [np.r_[out[-1], out[0]]] + out[1:-1]
    return out, False


def _fmt_step(x: float) -> str:
    return f"{x:g}"


def polar_svg(geom: PolarGeometry, report, size_mm: float = 92.0) -> str:
    """The polar plot as an inline SVG element (mm units, no scripts, no external files).

    Examples
    --------
    See :func:`polar_geometry`; ``polar_svg(g, rep).startswith("<svg")`` is ``True``.
    """
    R = size_mm / 2 - 6.0
    h = size_mm / 2
    foot = 7.0  # the two scale lines below the plot
    unit = UNIT_SYMBOLS[report.form_units]
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" id="polar-plot" width="{size_mm}mm" '
           f'height="{size_mm + foot}mm" viewBox="{-h} {-h} {size_mm} {size_mm + foot}" '
           'font-family="DejaVu Sans, Arial, sans-serif" font-size="2.4">',
           '<title>Polar plot of the radial deviation (magnified)</title>']
    for deg in range(0, 360, 30):
        a = math.radians(deg)
        out.append(f'<line x1="0" y1="0" x2="{R * math.cos(a):.3f}" '
                   f'y2="{-R * math.sin(a):.3f}" stroke="#dddddd" stroke-width="0.15"/>')
        out.append(f'<text x="{(R + 3) * math.cos(a):.3f}" y="{-(R + 3) * math.sin(a) + 0.8:.3f}" '
                   f'text-anchor="middle" fill="#555555">{deg}\u00b0</text>')
    for dev, rho in geom.rings:
        out.append(f'<circle cx="0" cy="0" r="{rho * R:.3f}" fill="none" stroke="#cccccc" '
                   'stroke-width="0.15" stroke-dasharray="0.6,0.6"/>')
        label = "0" if dev == 0 else f"{dev:+g}"
        out.append(f'<text x="{rho * R * math.cos(math.radians(75)):.3f}" '
                   f'y="{-rho * R * math.sin(math.radians(75)):.3f}" fill="#888888" '
                   f'font-size="1.9">{html.escape(label)}</text>')
    circles = dict(geom.circles)
    if "MZC inner" in circles and "MZC outer" in circles and \
            runs(circles["MZC inner"])[1] and runs(circles["MZC outer"])[1]:
        d = ("M " + _path(circles["MZC outer"], R) + " Z M "
             + _path(circles["MZC inner"][::-1], R) + " Z")
        out.append(f'<path d="{d}" fill="#1f5fbf" fill-opacity="0.10" stroke="none" '
                   'fill-rule="evenodd"/>')
    for label, xy in geom.circles:
        col, width, dash = STYLES[label]
        pieces, whole = runs(xy)
        tag = "polygon" if whole else "polyline"
        for piece in pieces:
            out.append(f'<{tag} class="ref {html.escape(label)}" points="{_path(piece, R)}" '
                       f'fill="none" stroke="{col}" stroke-width="{width}"'
                       + (f' stroke-dasharray="{dash}"' if dash else "") + "/>")
    col, width, _ = STYLES["profile"]
    tag = "polygon" if geom.closed else "polyline"
    out.append(f'<{tag} id="profile" points="{_path(geom.profile, R)}" fill="none" '
               f'stroke="{col}" stroke-width="{width}" stroke-linejoin="round"/>')
    if geom.filtered is not None:
        col, width, _ = STYLES["filtered"]
        out.append(f'<polygon id="filtered" points="{_path(geom.filtered, R)}" fill="none" '
                   f'stroke="{col}" stroke-width="{width}" stroke-linejoin="round"/>')
    for which, x, y in geom.contacts:
        fill = "#1f5fbf" if which == "outer" else "#ffffff"
        out.append(f'<circle class="contact {which}" cx="{x * R:.3f}" cy="{-y * R:.3f}" '
                   f'r="0.8" fill="{fill}" stroke="#1f5fbf" stroke-width="0.3"/>')
    mag = geom.paper_magnification(R, report.units)
    out.append(f'<text x="{-h + 1}" y="{h + foot - 4.2}" font-size="2.2">rings every '
               f'{html.escape(_fmt_step(geom.step))} {html.escape(unit)} from the LSC circle'
               "</text>")
    out.append(f'<text x="{-h + 1}" y="{h + foot - 1.4}" font-size="2.2">magnification '
               f'\u00d7{mag:.3g} at this size ({size_mm:g} mm plot)</text>')
    out.append("</svg>")
    return "\n".join(out)


def harmonics_svg(report, width_mm: float = 92.0, height_mm: float = 46.0) -> str | None:
    """The harmonic amplitudes 1..N as an inline SVG bar chart (``None`` without them).

    Examples
    --------
    >>> import numpy as np, reference
    >>> from tolerance.filters import evaluate_roundness
    >>> from tolerance.report import REFERENCES, circle_report
    >>> from tolerance.report._plot import harmonics_svg
    >>> t = 2 * np.pi * np.arange(64) / 64
    >>> r = 5 + 0.01 * np.cos(3 * t)
    >>> pts = np.c_[r * np.cos(t), r * np.sin(t)]
    >>> res = {n: getattr(reference, f)(pts) for n, f, _ in REFERENCES}
    >>> rep = circle_report(res, source=None, input_sha256="0" * 64, n_points=64,
    ...                     evaluation=evaluate_roundness(pts, res, n_harmonics=10))
    >>> svg = harmonics_svg(rep)
    >>> svg.startswith("<svg") and svg.count('class="bar"') == 10
    True
    """
    ev = getattr(report, "evaluation", None)
    h = None if ev is None else ev.harmonics
    if h is None:
        return None
    factor = float(report.form_factor)
    amps = np.asarray(h.amplitudes) * factor
    top = _nice_top(float(amps.max()) if amps.max() > 0 else 1.0)
    left, bottom, right, topm = 11.0, 7.0, 2.0, 3.0
    W, H = width_mm - left - right, height_mm - bottom - topm
    n = len(h.orders)
    bw = W / n
    unit = UNIT_SYMBOLS[report.form_units]
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" id="harmonics-chart" '
           f'width="{width_mm}mm" height="{height_mm}mm" viewBox="0 0 {width_mm} {height_mm}" '
           'font-family="DejaVu Sans, Arial, sans-serif" font-size="2.2">',
           '<title>Harmonic amplitudes of the unfiltered profile</title>']
    for frac in (0.0, 0.5, 1.0):
        y = topm + H * (1 - frac)
        out.append(f'<line x1="{left}" y1="{y:.3f}" x2="{left + W}" y2="{y:.3f}" '
                   'stroke="#cccccc" stroke-width="0.15"/>')
        out.append(f'<text x="{left - 1}" y="{y + 0.8:.3f}" text-anchor="end">'
                   f'{top * frac:g}</text>')
    for k, a in zip(h.orders, amps):
        bh = H * min(a / top, 1.0)
        x = left + (k - 1) * bw
        out.append(f'<rect class="bar" x="{x + 0.1 * bw:.3f}" y="{topm + H - bh:.3f}" '
                   f'width="{0.8 * bw:.3f}" height="{bh:.3f}" fill="#1f5fbf">'
                   f"<title>order {k}: {a:.4g} {html.escape(unit)}</title></rect>")
    ticks = sorted({1, n} | set(range(0, n + 1, max(1, int(nice_step(n / 8)))))) if n > 1 else [1]
    for k in ticks:
        if 1 <= k <= n:
            out.append(f'<text x="{left + (k - 0.5) * bw:.3f}" y="{topm + H + 3}" '
                       f'text-anchor="middle">{k}</text>')
    out.append(f'<text x="{left + W / 2}" y="{height_mm - 0.6}" text-anchor="middle">'
               f"undulations per revolution (amplitude in {html.escape(unit)})</text>")
    out.append("</svg>")
    return "\n".join(out)
