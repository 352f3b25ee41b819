"""The straightness profile plot and the flatness deviation map: geometry (shared by the
HTML's SVG and the PDF) and the SVG rendering.

Profile plot (ISO 12780-1 straightness, 2-D lines).  Every point ``p`` is drawn at
``(s, e)``: ``s = (p - c) . d`` its position along the least-squares line (point ``c``,
unit direction ``d``) and ``e = (p - c) . n`` its deviation from it (unit normal ``n``,
positive along the reported normal), the deviation axis magnified.  The LS line is
``e = 0``.  A minimum-zone boundary line ``(p - q) . m = k`` (MZ point ``q``, unit normal
``m``, ``k = +-w/2`` about the median line) is, in the same frame, the straight line
``e(s) = (k - (c - q) . m - s (d . m)) / (n . m)``: drawn exactly through its two ends.

Deviation map (ISO 12781-1 flatness).  Every point is drawn at its in-plane coordinates
``((p - q) . u, (p - q) . v)`` in the minimum-zone plane (``u`` the x axis projected onto
the plane, or the y axis when x is nearly normal to it; ``v = m x u``), true to scale,
coloured by its deviation from the zone's median plane, ``e = (p - q) . m - (max + min) / 2``
(so ``-w/2 <= e <= w/2``, the contacts at the two ends of the colour scale).  Up to
:data:`MAX_TRIANGLES` points the map is also filled: the Delaunay triangulation of the
in-plane coordinates (scipy), each triangle coloured by the mean deviation of its
corners, triangles with an edge longer than 4 times the median longest edge left out (the
concave parts of an outline).  Colours: the viridis scale (perceptually uniform, readable
in grey), sampled at 10 anchors and interpolated linearly.
"""

from __future__ import annotations

import html
import math
from dataclasses import dataclass, field

import numpy as np

from ._decision import UNIT_SYMBOLS, unit_factor
from ._plot import nice_step

__all__ = ["profile_geometry", "ProfileGeometry", "profile_svg", "map_geometry",
           "MapGeometry", "map_svg", "colour", "MAX_TRIANGLES", "MAX_DOTS"]

#: most profile vertices drawn (longer profiles: the extremes of each bin along the line)
MAX_VERTICES = 4000
#: most points of a map that is triangulated (more: dots only)
MAX_TRIANGLES = 5000
#: most dots of a map (more: an even subset, the contacts always drawn)
MAX_DOTS = 3000

#: viridis at 0, 1/9, ..., 1 (matplotlib's table, rounded to 8 bits)
_VIRIDIS = ("#440154", "#482878", "#3e4989", "#31688e", "#26828e", "#1f9e89", "#35b779",
            "#6ece58", "#b5de2b", "#fde725")


def colour(t: float) -> str:
    """The colour of ``t`` in ``[0, 1]`` (clipped) on the map's scale, as ``#rrggbb``.

    Examples
    --------
    >>> from tolerance.report._flat_plot import colour
    >>> colour(0.0), colour(1.0), colour(2.0), colour(0.5)
    ('#440154', '#fde725', '#fde725', '#22908c')
    """
    t = min(max(float(t), 0.0), 1.0) if math.isfinite(float(t)) else 0.5
    x = t * (len(_VIRIDIS) - 1)
    i = min(int(x), len(_VIRIDIS) - 2)
    f = x - i
    a, b = _VIRIDIS[i], _VIRIDIS[i + 1]
    rgb = [round(int(a[k:k + 2], 16) * (1 - f) + int(b[k:k + 2], 16) * f) for k in (1, 3, 5)]
    return "#" + "".join(f"{c:02x}" for c in rgb)


def _ticks(lo: float, hi: float, factor: float, n: float = 5.0):
    """``(value in the display unit, value in the input unit)`` of round ticks in
    ``[lo, hi]`` (input unit), about ``n`` of them; the two ends when no round step
    resolves the range (``lo == hi``, or a span below the float spacing of the values).

    Examples
    --------
    >>> [v for v, _ in _ticks(-4.758, 5.029, 1.0)[0]]
    [-4.0, -2.0, 0.0, 2.0, 4.0]
    >>> [v for v, _ in _ticks(1e17, 1e17, 1.0)[0]]
    [1e+17, 1e+17]
    """
    span = hi - lo
    if span > 0:
        step_d = nice_step(span * factor / n)
        step = step_d / factor
        j0, j1 = math.ceil(lo / step - 1e-9), math.floor(hi / step + 1e-9)
        if 0 <= j1 - j0 <= 4 * n and (j0 - 1) * step < lo and (j1 + 1) * step > hi:
            return [(j * step_d + 0.0, j * step) for j in range(j0, j1 + 1)], step_d
    return [(lo * factor + 0.0, lo), (hi * factor + 0.0, hi)], max(span, 0.0) * factor


@dataclass(frozen=True)
class ProfileGeometry:
    """The straightness profile plot in plot coordinates (``x`` and ``y`` in ``[0, 1]``).

    Attributes
    ----------
    profile : ndarray (m, 2)
        The points in order along the line (decimated to the extremes of
        :data:`MAX_VERTICES` / 2 bins when longer).
    lines : tuple of (str, ndarray (2, 2))
        ``("LS", ends)``, ``("MZ upper", ends)``, ``("MZ lower", ends)``.
    contacts : tuple of (str, float, float)
        ``("upper" | "lower", x, y)`` of the MZ contact points.
    yticks, xticks : tuple of (float, float)
        ``(label value, plot coordinate)``: deviations in the form unit, positions in the
        input unit.
    ystep, xstep : float
        The ticks' spacing (form unit, input unit).
    y_scale, x_scale : float
        Plot height per input unit of deviation, plot width per input unit of position
        (the renderer multiplies by its box size in mm).
    """

    profile: np.ndarray = field(repr=False)
    lines: tuple = field(repr=False)
    contacts: tuple = field(repr=False)
    yticks: tuple = ()
    xticks: tuple = ()
    ystep: float = 0.0
    xstep: float = 0.0
    y_scale: float = 0.0
    x_scale: float = 0.0

    def magnifications(self, width_mm: float, height_mm: float, units: str):
        """``(horizontal, vertical)`` printed mm per mm of the part at a box of that size."""
        mm = float(unit_factor(units, "mm"))
        return self.x_scale * width_mm / mm, self.y_scale * height_mm / mm


def _decimate(s: np.ndarray, e: np.ndarray) -> np.ndarray:
    order = np.argsort(s, kind="stable")
    if s.size <= MAX_VERTICES:
        return order
    nb = MAX_VERTICES // 2
    lo, hi = float(s.min()), float(s.max())
    bins = np.minimum(((s - lo) * (nb / max(hi - lo, 1e-300))).astype(int), nb - 1)
    by = np.lexsort((e, bins))
    b = bins[by]
    keep = np.unique(np.r_[by[np.r_[True, b[1:] != b[:-1]]], by[np.r_[b[1:] != b[:-1], True]]])
    return keep[np.argsort(s[keep], kind="stable")]


def profile_geometry(report) -> ProfileGeometry | None:
    """The profile plot of a straightness report (``None`` for a spatial line, whose
    deviations are distances without a sign, or without an LS line).

    Examples
    --------
    A zone of width 0.5 about the x axis: the MZ lines are ``e = +-0.25`` about the LS
    line ``y = 0.1875`` of these points (which is tilted a little):

    >>> import tolerance
    >>> from tolerance.report._flat_plot import profile_geometry
    >>> rep = tolerance.straightness([["0", "0"], ["1", "0.5"], ["2", "0"], ["3", "0.25"]])
    >>> g = profile_geometry(rep)
    >>> [name for name, _ in g.lines], len(g.contacts), g.ystep
    (['LS', 'MZ upper', 'MZ lower'], 3, 0.2)
    >>> bool(((g.profile >= 0) & (g.profile <= 1)).all())
    True
    """
    res = report.results
    ls, mz = res.get("LS"), res.get("MZ")
    x = report.values
    if ls is None or x.shape[1] != 2:
        return None
    c = np.asarray(ls.point, dtype=float)
    d = np.asarray(ls.direction, dtype=float)
    n = np.asarray(ls.normal, dtype=float)
    s = (x - c) @ d
    e = (x - c) @ n
    s_lo, s_hi = float(s.min()), float(s.max())
    ends = np.array([s_lo, s_hi])
    raw_lines = [("LS", np.zeros(2))]
    side = None
    if mz is not None and getattr(mz, "normal", None) is not None:
        q = np.asarray(mz.point, dtype=float)
        m = np.asarray(mz.normal, dtype=float)
        g = float(n @ m)
        if abs(g) > 0.5:  # the zone is along the LS line (always, unless degenerate)
            a, b = float((c - q) @ m), float(d @ m)
            r = (x - q) @ m
            mid = (float(r.max()) + float(r.min())) / 2
            half = float(mz.form_error) / 2
            for label, k in (("MZ upper", mid + half), ("MZ lower", mid - half)):
                raw_lines.append((label, (k - a - ends * b) / g))
            side = r - mid
    pieces = [e] + [y for _, y in raw_lines]
    lo = min(float(np.min(p)) for p in pieces)
    hi = max(float(np.max(p)) for p in pieces)
    span_e = max(hi - lo, 1e-12 * max(abs(s_hi - s_lo), 1e-300), 1e-300)
    pad = 0.08 * span_e
    lo, hi = lo - pad, hi + pad
    y_scale = 1.0 / (hi - lo)
    span_s = max(s_hi - s_lo, 1e-300)
    x_scale = 1.0 / span_s

    def to_xy(sv, ev):
        return np.c_[(np.asarray(sv) - s_lo) * x_scale, (np.asarray(ev) - lo) * y_scale]

    idx = _decimate(s, e)
    lines = tuple((label, to_xy(ends, y)) for label, y in raw_lines)
    contacts = []
    if side is not None:
        for i in mz.contacts or ():
            i = int(i)
            p = to_xy([s[i]], [e[i]])[0]
            contacts.append(("upper" if side[i] > 0 else "lower", float(p[0]), float(p[1])))
    factor = float(report.form_factor)
    yt, ystep = _ticks(lo, hi, factor)
    xt, xstep = _ticks(s_lo, s_hi, 1.0)
    return ProfileGeometry(
        profile=to_xy(s[idx], e[idx]), lines=lines, contacts=tuple(contacts),
        yticks=tuple((v, (w - lo) * y_scale) for v, w in yt),
        xticks=tuple((v, (w - s_lo) * x_scale) for v, w in xt), ystep=ystep, xstep=xstep,
        y_scale=y_scale, x_scale=x_scale)


#: (stroke colour, width in mm, dash) of each line of the profile plot (SVG and PDF)
PROFILE_STYLES = {"profile": ("#000000", 0.22, None), "LS": ("#777777", 0.25, "1.2,0.8"),
                  "MZ upper": ("#1f5fbf", 0.3, None), "MZ lower": ("#1f5fbf", 0.3, None)}
PROFILE_LEGEND = {"profile": "measured profile", "LS": "LS line (e = 0)",
                  "MZ upper": "MZ lines (the zone)", "MZ lower": None}


def _f(x: float) -> str:
    return f"{x:.3f}"


def _g(x: float) -> str:
    return f"{x + 0.0:g}"


def profile_svg(geom: ProfileGeometry, report, width_mm: float = 180.0,
                height_mm: float = 62.0) -> str:
    """The profile plot as an inline SVG element (mm units, no scripts, no external files).

    Examples
    --------
    >>> import tolerance
    >>> from tolerance.report._flat_plot import profile_geometry, profile_svg
    >>> rep = tolerance.straightness([["0", "0"], ["1", "0.5"], ["2", "0"], ["3", "0.25"]])
    >>> svg = profile_svg(profile_geometry(rep), rep)
    >>> svg.startswith("<svg"), svg.count('class="zone-line'), svg.count('class="contact')
    (True, 2, 3)
    """
    left, right, top, bottom = 16.0, 3.0, 3.0, 16.0
    W, H = width_mm - left - right, height_mm - top - bottom
    unit = html.escape(UNIT_SYMBOLS[report.form_units])
    in_unit = html.escape(UNIT_SYMBOLS[report.units])

    def P(xy):
        return " ".join(f"{_f(left + x * W)},{_f(top + (1 - y) * H)}" for x, y in xy)

    out = [f'<svg xmlns="http://www.w3.org/2000/svg" id="profile-plot" width="{width_mm}mm" '
           f'height="{height_mm}mm" viewBox="0 0 {width_mm} {height_mm}" '
           'font-family="DejaVu Sans, Arial, sans-serif" font-size="2.3">',
           "<title>Straightness profile: deviation from the LS line (magnified) against "
           "position along it</title>",
           f'<rect x="{left}" y="{top}" width="{_f(W)}" height="{_f(H)}" fill="none" '
           'stroke="#999999" stroke-width="0.2"/>']
    for v, y in geom.yticks:
        yy = top + (1 - y) * H
        out.append(f'<line x1="{left}" y1="{_f(yy)}" x2="{_f(left + W)}" y2="{_f(yy)}" '
                   'stroke="#dddddd" stroke-width="0.15"/>')
        out.append(f'<text x="{left - 1}" y="{_f(yy + 0.8)}" text-anchor="end">{_g(v)}</text>')
    for v, x in geom.xticks:
        xx = left + x * W
        out.append(f'<line x1="{_f(xx)}" y1="{top + H}" x2="{_f(xx)}" y2="{top + H + 1}" '
                   'stroke="#555555" stroke-width="0.15"/>')
        out.append(f'<text x="{_f(xx)}" y="{top + H + 3.5}" text-anchor="middle">{_g(v)}</text>')
    for label, xy in geom.lines:
        col, width, dash = PROFILE_STYLES[label]
        cls = "ls-line" if label == "LS" else f"zone-line {label.split()[1]}"
        out.append(f'<polyline class="{cls}" points="{P(xy)}" fill="none" stroke="{col}" '
                   f'stroke-width="{width}"' + (f' stroke-dasharray="{dash}"' if dash else "")
                   + "/>")
    col, width, _ = PROFILE_STYLES["profile"]
    out.append(f'<polyline id="profile" points="{P(geom.profile)}" fill="none" stroke="{col}" '
               f'stroke-width="{width}" stroke-linejoin="round"/>')
    for which, x, y in geom.contacts:
        fill = "#1f5fbf" if which == "upper" else "#ffffff"
        out.append(f'<circle class="contact {which}" cx="{_f(left + x * W)}" '
                   f'cy="{_f(top + (1 - y) * H)}" r="0.8" fill="{fill}" stroke="#1f5fbf" '
                   'stroke-width="0.3"/>')
    out.append(f'<text x="{left - 12}" y="{top + H / 2}" transform="rotate(-90 {left - 12} '
               f'{top + H / 2})" text-anchor="middle">deviation / {unit}</text>')
    mh, mv = geom.magnifications(W, H, report.units)
    out.append(f'<text x="{left + W / 2}" y="{top + H + 7}" text-anchor="middle">position '
               f"along the LS line / {in_unit}</text>")
    out.append(f'<text x="{left}" y="{height_mm - 3.6}" font-size="2.2">magnification: '
               f"vertical \u00d7{mv:.3g}, horizontal \u00d7{mh:.3g} at this size; grid every "
               f"{_g(geom.ystep)} {unit}</text>")
    out.append(f'<text x="{left}" y="{height_mm - 0.9}" font-size="2.2">LS line dashed, MZ '
               "lines blue (the zone); \u25cf/\u25cb contacts on the upper/lower MZ line</text>")
    out.append("</svg>")
    return "\n".join(out)


@dataclass(frozen=True)
class MapGeometry:
    """The flatness deviation map in plot coordinates (true to scale, inside the unit
    square, y up).

    Attributes
    ----------
    dots : ndarray (m, 2)
        The points drawn (all, or an even subset of :data:`MAX_DOTS` and the contacts).
    dot_colours : tuple of str
    triangles : ndarray (t, 3, 2) or None
        The filled triangulation (``None``: too many points, or none kept).
    triangle_colours : tuple of str
    contacts : tuple of (str, float, float)
        ``("upper" | "lower", x, y)`` of the MZ contacts.
    e_min, e_max : float
        The colour scale's ends (deviation from the median plane, input unit).
    bar_ticks : tuple of (float, float)
        ``(label value in the form unit, position 0..1 along the colour bar)``.
    scale : float
        Plot units per input unit (both axes).
    width : float
        The zone's width (input unit).
    """

    dots: np.ndarray = field(repr=False)
    dot_colours: tuple = field(repr=False)
    triangles: np.ndarray | None = field(repr=False)
    triangle_colours: tuple = field(repr=False)
    contacts: tuple = field(repr=False)
    e_min: float = 0.0
    e_max: float = 0.0
    bar_ticks: tuple = ()
    scale: float = 0.0
    width: float = 0.0
    extent: tuple = (1.0, 1.0)


def _in_plane_basis(m: np.ndarray):
    for axis in (np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])):
        u = axis - (axis @ m) * m
        if np.linalg.norm(u) > 0.5:
            u = u / np.linalg.norm(u)
            return u, np.cross(m, u)
    raise AssertionError("unreachable: x and y cannot both be nearly normal")  # pragma: no cover


#: most filled sub-triangles of a map (few points: each triangle split k x k)
MAX_CELLS = 6000


def _subdivide(tri: np.ndarray, val: np.ndarray):
    """Split each triangle into ``k**2`` (``k <= 6``, at most :data:`MAX_CELLS` in all)
    and give each piece the linear interpolation of the corners' values at its centroid:
    a piecewise-linear map, drawn with flat colours."""
    k = max(1, min(6, int(math.sqrt(MAX_CELLS / len(tri)))))
    if k == 1:
        return tri, val.mean(axis=1)
    pieces, values = [], []
    for i in range(k):
        for j in range(k - i):
            for up in (True, False):
                if up:
                    bc = [(i, j), (i + 1, j), (i, j + 1)]
                elif i + j + 1 < k:
                    bc = [(i + 1, j), (i + 1, j + 1), (i, j + 1)]
                else:
                    continue
                w = np.array([[a / k, b / k, 1 - (a + b) / k] for a, b in bc])  # 3 x 3
                pieces.append(np.einsum("vc,tcd->tvd", w, tri))
                values.append(val @ w.mean(axis=0))
    return np.concatenate(pieces), np.concatenate(values)


def map_geometry(report) -> MapGeometry | None:
    """The deviation map of a flatness report (``None`` without an MZ plane).

    Examples
    --------
    >>> import tolerance
    >>> from tolerance.report._flat_plot import map_geometry
    >>> pts = [[0, 0, 0], [1, 0, 0.01], [0, 1, 0.01], [1, 1, 0], [0.5, 0.5, 0.004]]
    >>> g = map_geometry(tolerance.flatness(pts))
    >>> len(g.dots), len(g.contacts), round(g.e_max - g.e_min, 12) == round(g.width, 12)
    (5, 4, True)
    """
    mz = report.results.get("MZ")
    x = report.values
    if mz is None or getattr(mz, "normal", None) is None or x.shape[1] != 3:
        return None
    q = np.asarray(mz.point, dtype=float)
    m = np.asarray(mz.normal, dtype=float)
    m = m / np.linalg.norm(m)
    u, v = _in_plane_basis(m)
    rel = x - q
    r = rel @ m
    e = r - (float(r.max()) + float(r.min())) / 2
    uv = np.c_[rel @ u, rel @ v]
    lo_uv, hi_uv = uv.min(axis=0), uv.max(axis=0)
    span = max(float((hi_uv - lo_uv).max()), 1e-300)
    scale = 1.0 / span
    xy = (uv - lo_uv) * scale
    e_min, e_max = float(e.min()), float(e.max())
    e_span = e_max - e_min

    def t_of(val):
        return (np.asarray(val) - e_min) / e_span if e_span > 0 else np.full(np.shape(val), 0.5)

    n = x.shape[0]
    contacts_idx = [int(i) for i in (mz.contacts or ())]
    if n <= MAX_DOTS:
        keep = np.arange(n)
    else:
        keep = np.unique(np.r_[np.linspace(0, n - 1, MAX_DOTS).astype(int), contacts_idx])
    dots = xy[keep]
    dot_colours = tuple(colour(t) for t in t_of(e[keep]))
    triangles, tri_colours = None, ()
    if 3 <= n <= MAX_TRIANGLES:
        try:
            from scipy.spatial import Delaunay

            simp = Delaunay(xy).simplices
        except Exception:  # noqa: BLE001 - a degenerate outline: dots only
            simp = None
        if simp is not None and len(simp):
            corners = xy[simp]
            edges = np.stack([np.linalg.norm(corners[:, i] - corners[:, (i + 1) % 3], axis=1)
                              for i in range(3)], axis=1).max(axis=1)
            ok = edges <= 4 * float(np.median(edges))
            if ok.any():
                triangles, tri_e = _subdivide(corners[ok], e[simp[ok]])
                tri_colours = tuple(colour(t) for t in t_of(tri_e))
    contacts = tuple(("upper" if e[i] > 0 else "lower", float(xy[i, 0]), float(xy[i, 1]))
                     for i in contacts_idx)
    factor = float(report.form_factor)
    if e_span > 0:
        ticks, _ = _ticks(e_min, e_max, factor, 4.0)
        bar = tuple((val, (w - e_min) / e_span) for val, w in ticks)
    else:
        bar = ((0.0, 0.5),)
    return MapGeometry(dots=dots, dot_colours=dot_colours, triangles=triangles,
                       triangle_colours=tri_colours, contacts=contacts, e_min=e_min,
                       e_max=e_max, bar_ticks=bar, scale=scale, width=float(mz.form_error),
                       extent=tuple(float(t) for t in (hi_uv - lo_uv) * scale))


def map_svg(geom: MapGeometry, report, size_mm: float = 80.0) -> str:
    """The deviation map as an inline SVG element with its colour bar (mm units, no
    scripts, no external files).

    Examples
    --------
    >>> import tolerance
    >>> from tolerance.report._flat_plot import map_geometry, map_svg
    >>> rep = tolerance.flatness([[0, 0, 0], [1, 0, 0.01], [0, 1, 0.01], [1, 1, 0],
    ...                           [0.5, 0.5, 0.004]])
    >>> svg = map_svg(map_geometry(rep), rep)
    >>> svg.count('class="dot"'), svg.count('class="contact'), 'id="colour-bar"' in svg
    (5, 4, True)
    """
    pad, bar_w, gap, label_w = 4.0, 4.0, 6.0, 16.0
    S = size_mm - 2 * pad
    width = size_mm + gap + bar_w + label_w
    ex, ey = geom.extent
    H = S * ey + 2 * pad + 10.0
    unit = html.escape(UNIT_SYMBOLS[report.form_units])

    def X(x):
        return pad + x * S

    def Y(y):
        return pad + (ey - y) * S

    out = [f'<svg xmlns="http://www.w3.org/2000/svg" id="deviation-map" width="{width:.1f}mm" '
           f'height="{H:.1f}mm" viewBox="0 0 {width:.3f} {H:.3f}" '
           'font-family="DejaVu Sans, Arial, sans-serif" font-size="2.3">',
           "<title>Flatness deviation map: deviation from the MZ median plane</title>"]
    if geom.triangles is not None:
        out.append('<g id="triangles" stroke-width="0.08">')
        for tri, col in zip(geom.triangles, geom.triangle_colours):
            pts = " ".join(f"{_f(X(a))},{_f(Y(b))}" for a, b in tri)
            out.append(f'<polygon points="{pts}" fill="{col}" stroke="{col}"/>')
        out.append("</g>")
    r = 0.45 if len(geom.dots) > 400 else 0.7
    for (a, b), col in zip(geom.dots, geom.dot_colours):
        out.append(f'<circle class="dot" cx="{_f(X(a))}" cy="{_f(Y(b))}" r="{r}" '
                   f'fill="{col}" stroke="#333333" stroke-width="0.08"/>')
    for which, a, b in geom.contacts:
        fill = "#000000" if which == "upper" else "#ffffff"
        out.append(f'<circle class="contact {which}" cx="{_f(X(a))}" cy="{_f(Y(b))}" r="1.1" '
                   f'fill="{fill}" stroke="#000000" stroke-width="0.35"/>')
    # the colour bar: 40 steps, bottom e_min, top e_max
    bx, by, bh = size_mm + gap, pad, S * max(ey, 0.5)
    out.append(f'<g id="colour-bar">')
    steps = 40
    for k in range(steps):
        y0 = by + bh * (1 - (k + 1) / steps)
        out.append(f'<rect x="{bx}" y="{_f(y0)}" width="{bar_w}" height="{_f(bh / steps + 0.02)}" '
                   f'fill="{colour((k + 0.5) / steps)}" stroke="none"/>')
    out.append(f'<rect x="{bx}" y="{by}" width="{bar_w}" height="{_f(bh)}" fill="none" '
               'stroke="#333333" stroke-width="0.15"/>')
    for val, t in geom.bar_ticks:
        yy = by + bh * (1 - t)
        out.append(f'<line x1="{bx + bar_w}" y1="{_f(yy)}" x2="{bx + bar_w + 1}" y2="{_f(yy)}" '
                   'stroke="#333333" stroke-width="0.15"/>')
        out.append(f'<text x="{bx + bar_w + 1.6}" y="{_f(yy + 0.8)}">{_g(val)}</text>')
    out.append(f'<text x="{bx}" y="{_f(by + bh + 4)}">{unit}</text>')
    out.append("</g>")
    mm = float(unit_factor(report.units, "mm"))
    out.append(f'<text x="{pad}" y="{_f(H - 5.2)}" font-size="2.2">in-plane coordinates '
               f"true to scale (\u00d7{geom.scale * S / mm:.3g} at this size); colour: "
               f"deviation from the MZ median plane in {unit}</text>")
    out.append(f'<text x="{pad}" y="{_f(H - 2.2)}" font-size="2.2">\u25cf/\u25cb contacts on '
               "the upper/lower MZ plane (the ends of the colour scale)</text>")
    out.append("</svg>")
    return "\n".join(out)


def _mpl_dash(d):
    if not d:
        return "solid"
    a, b = (float(x) for x in d.split(","))
    return (0, (a * 2.0, b * 2.0))


def draw_plot(fig, report, top: float) -> float:
    """Draw the profile plot or the deviation map on the matplotlib figure ``fig`` (an A4
    page, vector paths) below the figure coordinate ``top``; the new ``top``.

    The same geometry as the SVG (:func:`profile_geometry`, :func:`map_geometry`), the
    same colours and the scale printed under it.

    Examples
    --------
    >>> import tolerance
    >>> from matplotlib.figure import Figure
    >>> from tolerance.report._flat_plot import draw_plot
    >>> rep = tolerance.straightness([[0, 0], [1, 0.5], [2, 0], [3, 0.25]])
    >>> fig = Figure(figsize=(8.27, 11.69))
    >>> draw_plot(fig, rep, 0.92) < 0.92, len(fig.axes)
    (True, 1)
    """
    page_w, page_h = 8.27 * 25.4, 11.69 * 25.4  # mm
    unit = UNIT_SYMBOLS[report.form_units]
    if report.feature == "line":
        geom = profile_geometry(report)
        if geom is None:
            fig.text(0.06, top, "no profile plot for a spatial line (its deviations are "
                     "distances from an axis, without a sign)", fontsize=6, va="top")
            return top - 0.02
        x0, w, h = 0.10, 0.84, 0.20
        ax = fig.add_axes((x0, top - h, w, h))
        for v, y in geom.yticks:
            ax.axhline(y, color="#dddddd", lw=0.3)
        for label, xy in geom.lines:
            col, width, dash = PROFILE_STYLES[label]
            ax.plot(xy[:, 0], xy[:, 1], color=col, lw=width * 2.835, ls=_mpl_dash(dash),
                    label=PROFILE_LEGEND[label])
        col, width, _ = PROFILE_STYLES["profile"]
        ax.plot(geom.profile[:, 0], geom.profile[:, 1], color=col, lw=width * 2.835,
                label=PROFILE_LEGEND["profile"])
        for which, x, y in geom.contacts:
            ax.plot([x], [y], "o", ms=3.6, mec="#1f5fbf", mew=0.6,
                    mfc="#1f5fbf" if which == "upper" else "#ffffff")
        ax.set_xlim(0, 1)
        ax.set_ylim(0, 1)
        ax.set_yticks([y for _, y in geom.yticks], [f"{v + 0.0:g}" for v, _ in geom.yticks])
        ax.set_xticks([x for _, x in geom.xticks], [f"{v + 0.0:g}" for v, _ in geom.xticks])
        ax.tick_params(labelsize=5)
        ax.set_ylabel(f"deviation / {unit}", fontsize=5.5)
        ax.set_xlabel(f"position along the LS line / {UNIT_SYMBOLS[report.units]}",
                      fontsize=5.5)
        ax.legend(fontsize=5, frameon=False, loc="upper right", ncol=3)
        mh, mv = geom.magnifications(w * page_w, h * page_h, report.units)
        fig.text(0.06, top - h - 0.032, f"profile: deviation from the LS line, magnified "
                 f"vertically \u00d7{mv:.3g}, horizontally \u00d7{mh:.3g}; grid every "
                 f"{geom.ystep:g} {unit}; \u25cf/\u25cb contacts on the upper/lower MZ line",
                 fontsize=5.2, va="top")
        return top - h - 0.05
    geom = map_geometry(report)
    if geom is None:  # pragma: no cover - a plane report always has its MZ plane
        return top
    ex, ey = geom.extent
    side = 0.30 * page_h  # mm: the square the map fits in
    w_mm, h_mm = side * ex, side * ey
    w, h = w_mm / page_w, h_mm / page_h
    ax = fig.add_axes((0.08, top - h, w, h))
    if geom.triangles is not None:
        from matplotlib.collections import PolyCollection

        ax.add_collection(PolyCollection(list(geom.triangles),
                                         facecolors=list(geom.triangle_colours),
                                         edgecolors=list(geom.triangle_colours), linewidths=0.1))
    ax.scatter(geom.dots[:, 0], geom.dots[:, 1], s=3 if len(geom.dots) > 400 else 6,
               c=list(geom.dot_colours), edgecolors="#333333", linewidths=0.15)
    for which, x, y in geom.contacts:
        ax.plot([x], [y], "o", ms=3.2, mec="#000000", mew=0.6,
                mfc="#000000" if which == "upper" else "#ffffff")
    ax.set_xlim(-0.01, ex + 0.01)
    ax.set_ylim(-0.01, ey + 0.01)
    ax.set_aspect("equal")
    ax.axis("off")
    bh = max(h, 0.12)
    bx = fig.add_axes((0.08 + w + 0.03, top - bh, 0.025, bh))
    grid = np.linspace(0, 1, 64)
    from matplotlib.colors import ListedColormap

    bx.imshow(grid[:, None], origin="lower", aspect="auto", extent=(0, 1, 0, 1),
              cmap=ListedColormap([colour(t) for t in grid]))
    bx.set_xticks([])
    bx.yaxis.tick_right()
    bx.set_yticks([t for _, t in geom.bar_ticks], [f"{v + 0.0:g}" for v, _ in geom.bar_ticks])
    bx.tick_params(labelsize=5)
    bx.set_title(unit, fontsize=5.5)
    mm = float(unit_factor(report.units, "mm"))
    fig.text(0.06, top - max(h, bh) - 0.012,
             f"deviation map: in-plane coordinates of the MZ plane true to scale "
             f"(\u00d7{geom.scale * w_mm / max(ex, 1e-300) / mm:.3g}); colour: deviation from the MZ median "
             f"plane in {unit}; MZ zone width {report.fmt_form(geom.width)} {unit}; "
             "\u25cf/\u25cb contacts on the upper/lower MZ plane", fontsize=5.2, va="top")
    return top - max(h, bh) - 0.03
