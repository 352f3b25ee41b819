"""Micro-drill defects (seed 000 sec. I): eccentricity, rounded corners, main-lip
straightness, chips and burrs, each with a decision against a tolerance.

Seed 000 names the defects that matter on a PCB micro-drill's cutting face, "eccentric,
rounded corner, main lips' straightness errors (that is chips)", and requires each to stay
under 0.5 um for drills of 0.1-0.3 mm.  The measures, on sub-pixel outline points:

eccentricity
    The drill axis is the centre of symmetry of the two main cutting edges (a two-flute
    drill is symmetric under a half turn about its axis, which maps one cutting edge onto
    the other).  A half turn maps a line onto a parallel line, so the points it can be
    about lie on the mid-line of the two (parallel) edges; the margin's centre ``O`` (the
    ellipse centre, seed 000 eq. 20) should lie on it.  With ``d_A`` and ``d_C`` the
    perpendicular distances of the edges from ``O`` and ``m`` the unit normal of edge A
    pointing out of the face (for edges that are not exactly parallel, the bisector
    ``(m_A - m_C) / |m_A - m_C|`` of the two outward normals), the eccentricity is the
    vector ``((d_C - d_A) / 2) m`` from the mid-line to ``O``, and its length
    ``|d_C - d_A| / 2``.  Its component along the edges is not determined by them (any
    point of the mid-line is a centre of symmetry of two parallel lines) and is not
    reported.
rounded corners
    Both seeds' values of :func:`tolerance.drill.measure_drill` (seed 000: distance from
    A/C to the nearest contour point; seed 001: largest radial deviation next to the edge).
main-lip straightness
    The minimum-zone straightness (ISO 12780-1 3.3.2, MZLI: the width of the thinnest
    strip holding the points) of each cutting edge's points, certified by
    :func:`reference.minimum_zone_line` and checked by the verifier.
chips and burrs
    Runs of outline points that depart from the fitted reference (the margin ellipse, or
    the cutting edge's line) by more than a threshold: inwards (material missing) a chip,
    outwards a burr.  The references are fitted robustly, without the departing points:
    a least-quantile-of-squares start (lines), refits to the points within half the
    threshold, then to those within ``4 sigma`` (between a tenth and half of the
    threshold).
    A run starts where ``|departure| > threshold`` and extends while it stays above half
    of it; it needs 3 points, 1.5 px of length, and, on the margin, the reference's points
    on both sides (a run that leaves the margin for good is where a flute begins, not a
    chip).  Each region is the polygon between the outline and its reference
    (:mod:`shapely`), with its position, length along the edge, greatest depth and area.
    The threshold is ``max(chip_threshold, 5 sigma)``, ``sigma`` the robust (median
    absolute deviation) scatter of the reference's residuals, so noise alone does not
    make chips.

Decisions (ISO 14253-1:2017 default rule, as :mod:`tolerance.report` words it): each value
``v`` (micrometres, by the scale) against the upper limit ``T`` (default seed 000's 0.5 um)
with the expanded uncertainty ``U``: ``conformance proved`` if ``v <= T - U``,
``nonconformance proved`` if ``v > T + U``, ``not proved either way`` otherwise.  A
certified straightness is compared by the verifier's proved bracket; other values by the
computed value widened by a float rounding allowance.  With no chip found the chips'
value is bracketed by ``[0, threshold]``.  Without a scale no micrometre value exists and
every decision is ``not proved either way``.  The overall decision is nonconformance
proved when one defect's is, conformance proved when every defect's is, otherwise not
proved either way.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from reference import InvalidInputError

from ..ellipse import ellipse_distance, fit_ellipse
from ..report._decision import (CONFORMANCE_PROVED, NONCONFORMANCE_PROVED, NOT_PROVED,
                                check_limits, classify)

__all__ = ["Departure", "LipStraightness", "Eccentricity", "DefectDecision", "DrillDefects",
           "inspect_defects", "DEFAULT_TOLERANCE_UM", "DEFAULT_CHIP_THRESHOLD_PX"]

#: seed 000 sec. I: "the micro-drill's defects should be smaller than 0.5 um"
DEFAULT_TOLERANCE_UM = 0.5

#: smallest departure from the reference reported as a chip or burr, pixels
DEFAULT_CHIP_THRESHOLD_PX = 0.3

DECISION_RULE = ("ISO 14253-1:2017 default decision rule for an upper limit T with expanded "
                 "uncertainty U (k = 2): conformance proved if v <= T - U, nonconformance "
                 "proved if v > T + U, otherwise not proved either way")


@dataclass(frozen=True)
class Departure:
    """A chip (``kind="chip"``, inwards) or burr (``"burr"``, outwards) found on the outline.

    Attributes
    ----------
    kind : {"chip", "burr"}
    where : {"edge A", "edge C", "margin"}
    point : (x, y)
        The deepest point.
    at : float
        On an edge: distance of the deepest point from the corner (A or C) along the edge,
        pixels.  On the margin: its polar angle from the margin centre, degrees.
    length : float
        Length along the reference, pixels.
    depth : float
        Greatest distance from the reference, pixels (> 0).
    area : float
        Area between the outline and the reference, square pixels (shapely).
    polygon : tuple of (x, y)
        That region's outline.
    n_points : int
    """

    kind: str
    where: str
    point: tuple
    at: float
    length: float
    depth: float
    area: float
    polygon: tuple
    n_points: int

    def to_dict(self, scale=None) -> dict:
        """JSON form (lengths also in um with a scale).

        Parameters
        ----------
        scale : float, optional
            Micrometres per pixel.

        Returns
        -------
        dict
            ``kind``, ``where``, ``point``, ``at``, ``length_px``, ``depth_px``,
            ``depth_um``, ``area_px2``, ``area_um2``, ``n_points``.

        Examples
        --------
        >>> d = Departure("chip", "edge A", (1.0, 2.0), 10.0, 20.0, 1.5, 23.0, (), 40)
        >>> d.to_dict(0.5)["depth_um"], d.to_dict()["area_um2"]
        (0.75, None)
        """
        um = (lambda v: None) if scale is None else (lambda v: v * scale)
        return {"kind": self.kind, "where": self.where, "point": list(self.point),
                "at": self.at, "length_px": self.length, "depth_px": self.depth,
                "depth_um": um(self.depth), "area_px2": self.area,
                "area_um2": None if scale is None else self.area * scale * scale,
                "n_points": self.n_points}


@dataclass(frozen=True)
class LipStraightness:
    """Minimum-zone straightness of one cutting edge's points (certified).

    Attributes
    ----------
    edge : {"A", "C"}
    straightness : float
        Width of the thinnest strip holding the points, pixels.
    verdict : str
        The verifier's verdict on the zone's certificate.
    bounds : (lower, upper) or None
        The verifier's proved bracket on the minimum-zone width.
    n_points : int
    result : reference.LineResult
        The solver's result with its certificate.
    """

    edge: str
    straightness: float
    verdict: str
    bounds: tuple | None
    n_points: int
    result: object = None


@dataclass(frozen=True)
class Eccentricity:
    """The margin centre's offset from the cutting edges' line of symmetry.

    Attributes
    ----------
    value : float
        ``|d_C - d_A| / 2``, pixels.
    vector : (x, y)
        From the line of symmetry to the margin centre.
    distances : (d_A, d_C)
        Perpendicular distances of the edges from the margin centre.
    center : (x, y)
        The margin centre used.
    """

    value: float
    vector: tuple
    distances: tuple
    center: tuple


@dataclass(frozen=True)
class DefectDecision:
    """The ISO 14253-1 decision on one defect (module docstring).

    Attributes
    ----------
    defect : str
        ``"eccentricity"``, ``"corner A"``, ``"corner C"``, ``"straightness A"``,
        ``"straightness C"``, ``"chips"``.
    value_px : float
    value_um, lower_um, upper_um : float or None
        The value and the bracket compared (``None`` without a scale).
    value_proved : bool
        The bracket is a proved one (a certified straightness).
    result : str
        ``conformance proved``, ``nonconformance proved`` or ``not proved either way``.
    reason : str
    """

    defect: str
    value_px: float
    value_um: float | None
    lower_um: float | None
    upper_um: float | None
    value_proved: bool
    result: str
    reason: str

    def to_dict(self) -> dict:
        """JSON form: ``defect``, ``value_px``, ``value_um``, ``bracket_um``,
        ``value_proved``, ``result``, ``reason``.

        Examples
        --------
        >>> DefectDecision("chips", 0.0, None, None, None, False, NOT_PROVED,
        ...                "no scale").to_dict()["bracket_um"] is None
        True
        """
        return {"defect": self.defect, "value_px": self.value_px, "value_um": self.value_um,
                "bracket_um": None if self.lower_um is None else [self.lower_um, self.upper_um],
                "value_proved": self.value_proved, "result": self.result,
                "reason": self.reason}


@dataclass(frozen=True)
class DrillDefects:
    """Every defect of one drill tip and the decisions on them (module docstring).

    Attributes
    ----------
    eccentricity : Eccentricity
    straightness : tuple of LipStraightness
        Edges A and C.
    departures : tuple of Departure
        Chips and burrs found.
    threshold_px : float
        The departure threshold used (``max(chip_threshold, 5 sigma)``).
    sigma_px : dict
        Robust scatter of the references' residuals (``margin``, ``edge A``, ``edge C``).
    decisions : tuple of DefectDecision
    overall : str
        The overall decision.
    tolerance_um, uncertainty_um : float or None
        ``T`` and ``U`` (``U`` ``None`` when not given).
    scale : float or None
        Micrometres per pixel.
    lip_lengths : dict
        ``"A"``, ``"C"``: each cutting edge's length from its corner to the inner end of its
        points, pixels (unequal lips: their difference).
    references : dict
        The robust refits: ``margin`` (centre, semi-axes, angle) and ``edges`` (unit normal
        line coefficients, normal out of the face).

    Examples
    --------
    A circle of radius 100, the edges ``y = +-50``, a burr 0.8 px high on edge C:

    >>> import numpy as np
    >>> t = np.radians(np.r_[np.linspace(-150, -30, 200), np.linspace(30, 150, 200)])
    >>> margin = np.column_stack([100 * np.cos(t), 100 * np.sin(t)])
    >>> x = np.linspace(-80, 80, 321)
    >>> burr = np.where(np.abs(x) < 10, 0.8 * np.sqrt(np.clip(1 - (x / 10) ** 2, 0, 1)), 0)
    >>> d = inspect_defects(margin, (np.column_stack([x, 50 + 0 * x]),
    ...                              np.column_stack([x, -50 - burr])),
    ...                     {"A": (-86.6, 50), "C": (86.6, -50)})
    >>> len(d.chips), [(b.where, round(b.depth, 6)) for b in d.burrs]
    (0, [('edge C', 0.8)])
    >>> sorted(d.to_dict())[:4]
    ['decision_rule', 'decisions', 'departures', 'eccentricity']
    """

    eccentricity: Eccentricity
    straightness: tuple
    departures: tuple
    threshold_px: float
    sigma_px: dict
    decisions: tuple
    overall: str
    tolerance_um: float
    uncertainty_um: float | None
    scale: float | None
    references: dict
    lip_lengths: dict = None

    @property
    def chips(self) -> tuple:
        """The departures of kind ``chip`` (example: the class docstring)."""
        return tuple(d for d in self.departures if d.kind == "chip")

    @property
    def burrs(self) -> tuple:
        """The departures of kind ``burr`` (example: the class docstring)."""
        return tuple(d for d in self.departures if d.kind == "burr")

    def to_dict(self) -> dict:
        """The ``defects`` entry of the ``tolerance.drill/1`` document (example: the class
        docstring): ``eccentricity``, ``straightness``, ``departures``, ``threshold_px``,
        ``sigma_px``, ``decisions``, ``overall``, ``tolerance_um``, ``uncertainty_um``,
        ``decision_rule``, ``references``."""
        sc = self.scale
        e = self.eccentricity
        return {
            "eccentricity": {"px": e.value, "um": None if sc is None else e.value * sc,
                             "vector_px": list(e.vector), "edge_distances_px": list(e.distances),
                             "center": list(e.center),
                             "definition": "offset of the margin centre from the cutting edges' "
                                           "line of symmetry, |d_C - d_A| / 2"},
            "straightness": [{"edge": s.edge, "px": s.straightness,
                              "um": None if sc is None else s.straightness * sc,
                              "verdict": s.verdict,
                              "bounds_px": None if s.bounds is None else list(s.bounds),
                              "n_points": s.n_points,
                              "definition": "minimum zone (ISO 12780-1 MZLI)"}
                             for s in self.straightness],
            "departures": [d.to_dict(sc) for d in self.departures],
            "lips": [{"edge": k, "length_px": v, "length_um": None if sc is None else v * sc}
                     for k, v in (self.lip_lengths or {}).items()],
            "threshold_px": self.threshold_px,
            "sigma_px": dict(self.sigma_px),
            "decisions": [d.to_dict() for d in self.decisions],
            "overall": self.overall,
            "tolerance_um": self.tolerance_um,
            "uncertainty_um": self.uncertainty_um,
            "decision_rule": DECISION_RULE,
            "references": self.references,
        }


def _robust_sigma(r) -> float:
    r = np.asarray(r, dtype=float)
    if len(r) == 0:
        return 0.0
    return float(1.4826 * np.median(np.abs(r - np.median(r))))


def _runs(r, thr, pos, closed, min_points=3, min_length=1.5, join=2.0):
    """Hysteresis runs of departures ``r`` (ordered along the outline by ``pos``, pixels).

    Returns a list of index slices ``(i0, i1)``.  A run starts at ``|r| > thr`` and grows
    while ``|r| > thr / 2`` with the same sign; runs of one sign less than ``join`` apart
    merge; with ``closed`` the three points before and the three after must be reference
    points (``|r| <= thr / 2``) within ``max(4, join) + 3`` pixels.
    """
    n = len(r)
    out = []
    i = 0
    half = 0.5 * thr
    while i < n:
        if abs(r[i]) <= thr:
            i += 1
            continue
        s = np.sign(r[i])
        a = i
        while a > 0 and r[a - 1] * s > half:
            a -= 1
        b = i
        while b + 1 < n and r[b + 1] * s > half:
            b += 1
        if out and out[-1][2] == s and pos[a] - pos[out[-1][1]] <= join:
            out[-1] = (out[-1][0], b, s)
        else:  # a run never reaches back into the previous one: it stopped at |r| <= thr/2
            out.append((a, b, s))
        i = b + 1
    keep = []
    for a, b, s in out:
        if b - a + 1 < min_points or pos[b] - pos[a] < min_length:
            continue
        if closed:   # three of the reference's own points on each side, close by
            near = max(4.0, join)
            lo_, hi_ = a - 3, b + 4
            if lo_ < 0 or hi_ > n or pos[a] - pos[lo_] > near + 3.0 or \
                    pos[hi_ - 1] - pos[b] > near + 3.0 or \
                    np.any(np.abs(r[lo_:a]) > half) or np.any(np.abs(r[b + 1:hi_]) > half):
                continue
        keep.append((a, b + 1))
    return keep


def _region(kind, where, pts, feet, dep, at_values, pos, sl):
    """The Departure of the slice ``sl`` of ordered points with their feet on the reference."""
    from shapely.geometry import Polygon
    a, b = sl
    P, F = pts[a:b], feet[a:b]
    ring = np.vstack([P, F[::-1]])
    poly = Polygon(ring)
    if not poly.is_valid:
        poly = poly.buffer(0)
    k = a + int(np.argmax(np.abs(dep[a:b])))
    return Departure(kind=kind, where=where, point=(float(pts[k, 0]), float(pts[k, 1])),
                     at=float(at_values[k]), length=float(pos[b - 1] - pos[a]),
                     depth=float(abs(dep[k])), area=float(poly.area),
                     polygon=tuple((float(x), float(y)) for x, y in ring), n_points=b - a)


def _inlier_band(r, thr_min, wide=False) -> float:
    """Half-width of the band of points a reference is fitted to: first (``wide``)
    ``max(thr_min / 2, 5 sigma_local)``, which leaves the chips out of a fit they pulled
    (``sigma_local``, from the differences of neighbouring residuals, does not see the
    smooth misfit a chip causes; ``r`` ordered along the outline); then ``4 sigma``
    (robust), at least ``thr_min / 10`` and at most ``thr_min / 2``, which leaves out the
    shoulders of a chip too (blur spreads them)."""
    if wide:
        local = _robust_sigma(np.diff(r)) / math.sqrt(2.0) if len(r) > 2 else 0.0
        return max(0.5 * thr_min, 5.0 * local)
    return min(0.5 * thr_min, max(0.1 * thr_min, 4.0 * _robust_sigma(r)))


def _lqs_keep(p, thr_min, quantile=0.4, tries=600):
    """Points near the least-quantile-of-squares line through pairs of ``p``: the line
    whose ``quantile`` of absolute residuals is least (a start that chips and burrs over
    up to 60 % of the points cannot tilt; every pair when there are few, else pairs from
    a fixed seed)."""
    n = len(p)
    if n * (n - 1) // 2 <= 2 * tries:
        i, j = np.triu_indices(n, 1)
    else:
        rng = np.random.default_rng(0)
        i = rng.integers(0, n, tries)
        j = rng.integers(0, n, tries)
    d = p[j] - p[i]
    L = np.hypot(d[:, 0], d[:, 1])
    ok = L > 1e-9
    if not ok.any():
        return np.ones(n, bool)
    i, d, L = i[ok], d[ok], L[ok]
    nrm = np.column_stack([-d[:, 1], d[:, 0]]) / L[:, None]
    r = np.abs((p[None, :, 0] - p[i][:, None, 0]) * nrm[:, :1]
               + (p[None, :, 1] - p[i][:, None, 1]) * nrm[:, 1:])
    qv = np.quantile(r, quantile, axis=1)
    k = int(np.argmin(qv))
    return r[k] <= max(0.5 * thr_min, 5.0 * qv[k])


def _robust_line(p0, thr_min, rounds=4):
    """Robust reference line of ``p0`` and the mask (into ``p0``) of the points fitted."""
    from ._measure import fit_line
    order = np.argsort(p0 @ np.array(fit_line(p0).direction))     # along the line
    p = p0[order]
    keep = _lqs_keep(p, thr_min) if len(p) >= 4 else np.ones(len(p), bool)
    if keep.sum() < 2:
        keep = np.ones(len(p), bool)
    ln, keep = _reweight(p, keep, fit_line, lambda f, q: f.distance(q), thr_min, rounds, 2)
    out = np.zeros(len(p0), bool)
    out[order] = keep
    return ln, out


def _reweight(p, keep, fit, residuals, thr_min, rounds, min_keep, model=None):
    """Refit on the points within the inlier band of the current fit's residuals: ``rounds``
    wide rounds, then ``rounds`` narrow ones (each ends early when the set is stable), never
    on fewer than ``min_keep`` points; ``model``: the fit of ``p[keep]`` when already made.
    Returns ``(fit, keep)``."""
    if model is None:
        model = fit(p[keep])
    for it in range(2 * rounds):
        r = residuals(model, p)
        new = np.abs(r) <= _inlier_band(r[keep], thr_min, wide=it < rounds)
        if new.sum() < min_keep:
            break
        if np.array_equal(new, keep):
            if it < rounds:
                continue
            break
        keep = new
        model = fit(p[keep])
    return model, keep


def _robust_ellipse(p0, thr_min, rounds=4):
    """Robust reference ellipse of ``p0`` and the mask (into ``p0``) of the points fitted."""
    fit = fit_ellipse(p0, "geometric")
    order = np.argsort(np.arctan2(p0[:, 1] - fit.center[1], p0[:, 0] - fit.center[0]))
    p = p0[order]
    keep = np.ones(len(p), bool)
    fit, keep = _reweight(p, keep, lambda q: fit_ellipse(q, "geometric"),
                          lambda f, q: f.residuals(q), thr_min, rounds, 6, model=fit)
    out = np.zeros(len(p0), bool)
    out[order] = keep
    return fit, out


def _decision(name, value_px, lo_px, hi_px, proved, scale, t, u, reason_px=""):
    if scale is None:
        return DefectDecision(name, float(value_px), None, None, None, proved, NOT_PROVED,
                              "no scale (um per pixel) given: a tolerance in um cannot be "
                              "compared with pixels")
    f = Fraction(float(scale))
    lo, hi = Fraction(float(lo_px)) * f, Fraction(float(hi_px)) * f
    what = "the proved bracket" if proved else ("the computed value (with its rounding "
                                                "allowance)" if not reason_px else reason_px)
    res, why = classify(lo, hi, t, u, what)
    return DefectDecision(name, float(value_px), float(Fraction(float(value_px)) * f),
                          float(lo), float(hi), proved, res, why)


def _allowance(value, *coords) -> float:
    """A float64 rounding allowance for a computed length: 2**-40 of the magnitudes."""
    return 2.0 ** -40 * (abs(value) + sum(abs(float(c)) for c in coords) + 1.0)


def inspect_defects(margin, edges, corners, *, contour_margin=None, contour_edges=None,
                    corner_values=None, scale=None, tolerance=DEFAULT_TOLERANCE_UM,
                    uncertainty=None, chip_threshold=DEFAULT_CHIP_THRESHOLD_PX,
                    corner_reach=(0.0, 0.0), lip_lengths=None) -> DrillDefects:
    """Eccentricity, lip straightness, chips and burrs of a drill tip, and the decisions.

    Parameters
    ----------
    margin : array_like (n, 2)
        Points of the margin (the references are refitted to them robustly: geometric
        ellipse, orthogonal lines, without the points that depart).
    edges : pair of array_like (m, 2)
        Points of cutting edges A and C; their minimum-zone straightness is certified.
    corners : dict
        ``"A"`` and ``"C"`` corner points ``(x, y)`` (where each edge meets the margin).
    contour_margin, contour_edges : optional
        Points searched for departures (default ``margin`` and ``edges``).
    corner_values : dict, optional
        ``"A"``, ``"C"``: rounded-corner values (pixels) to decide on.
    scale : float, optional
        Micrometres per pixel.
    tolerance, uncertainty : number or str
        ``T`` and ``U`` in micrometres (ISO 14253-1 decision).
    chip_threshold : float
        Smallest departure reported, pixels.
    corner_reach : pair of float
        Points within these distances of A and C belong to the corner's rounding and are
        not searched for departures.
    lip_lengths : dict, optional
        ``"A"``, ``"C"``: the edges' lengths from their corners, pixels; default the
        farthest of ``edges``' points from the corner, along the edge.

    Returns
    -------
    DrillDefects

    Examples
    --------
    A circle of radius 100 with the edges ``y = +-50``, the margin centre 0.5 px above
    the edges' mid-line (``d_A = 49.5``, ``d_C = 50.5``), a chip 1 px deep in edge A:

    >>> import numpy as np
    >>> t = np.radians(np.r_[np.linspace(-150, -30, 200), np.linspace(30, 150, 200)])
    >>> margin = np.column_stack([100 * np.cos(t), 0.5 + 100 * np.sin(t)])
    >>> x = np.linspace(-80, 80, 321)
    >>> chip = np.where(np.abs(x) < 10, np.sqrt(np.clip(1 - (x / 10) ** 2, 0, 1)), 0)
    >>> eA = np.column_stack([x, 50 - chip])
    >>> eC = np.column_stack([x, -50 + 0 * x])
    >>> d = inspect_defects(margin, (eA, eC), {"A": (-86.6, 50), "C": (86.6, -50)},
    ...                     scale=0.4569)
    >>> round(d.eccentricity.value, 9), [round(v, 9) + 0.0 for v in d.eccentricity.vector]
    (0.5, [0.0, 0.5])
    >>> [(c.kind, c.where, round(c.depth, 6)) for c in d.departures]
    [('chip', 'edge A', 1.0)]
    >>> [(s.edge, round(s.straightness, 9), s.verdict) for s in d.straightness]
    [('A', 1.0, 'certified'), ('C', 0.0, 'certified')]

    At 0.4569 um/px the chip is 0.4569 um deep: under seed 000's 0.5 um, over 0.4 um:

    >>> d.overall, [x.result for x in d.decisions if x.defect == "chips"]
    ('conformance proved', ['conformance proved'])
    >>> inspect_defects(margin, (eA, eC), {"A": (-86.6, 50), "C": (86.6, -50)},
    ...                 scale=0.4569, tolerance="0.4").overall
    'nonconformance proved'
    """
    t_lim, u_lim = check_limits(tolerance, uncertainty)
    thr_min = float(chip_threshold)
    if not (math.isfinite(thr_min) and thr_min > 0):
        raise InvalidInputError(f"chip_threshold must be a positive number of pixels; got "
                                f"{chip_threshold!r}")
    mp = np.asarray(margin, dtype=float)
    eps = [np.asarray(e, dtype=float) for e in edges]
    cm = mp if contour_margin is None else np.asarray(contour_margin, dtype=float)
    ce = eps if contour_edges is None else [np.asarray(e, dtype=float) for e in contour_edges]
    labels = ("A", "C")
    cpts = {k: np.asarray(corners[k], dtype=float) for k in labels}

    def off_corners(p):
        keep = np.ones(len(p), bool)
        for k, reach in zip(labels, corner_reach):
            keep &= np.hypot(p[:, 0] - cpts[k][0], p[:, 1] - cpts[k][1]) > reach
        return keep

    fit, mkeep = _robust_ellipse(mp[off_corners(mp)], thr_min)
    c = np.array(fit.center)
    sig = {"margin": _robust_sigma(fit.residuals(mp[off_corners(mp)][mkeep]))}
    lines = []
    for k, e in zip(labels, eps):
        ln, keep = _robust_line(e, thr_min)
        sig["edge " + k] = _robust_sigma(ln.distance(e[keep]))
        lines.append(ln)
    thr = max(thr_min, 5.0 * max(sig.values()))
    # outward normals of the edges (away from the margin centre, out of the face)
    outs, dists = [], []
    for ln in lines:
        nrm = np.array(ln.normal)
        dd = float(nrm @ (np.array(ln.point) - c))
        if dd < 0:
            nrm, dd = -nrm, -dd
        outs.append(nrm)
        dists.append(dd)
    bis = outs[0] - outs[1]
    bis = bis / np.linalg.norm(bis)
    ecc_val = 0.5 * (dists[1] - dists[0])
    ecc = Eccentricity(value=abs(ecc_val), vector=(float(ecc_val * bis[0]), float(ecc_val * bis[1])),
                       distances=(dists[0], dists[1]), center=(float(c[0]), float(c[1])))
    # straightness of each edge's points: certified minimum zone
    import reference
    straight = []
    for k, e in zip(labels, eps):
        res = reference.minimum_zone_line(e)
        ver = res.verification
        bounds = None
        if ver is not None and ver.lower_bound is not None and ver.upper_bound is not None:
            bounds = (float(ver.lower_bound), float(ver.upper_bound))
        straight.append(LipStraightness(edge=k, straightness=float(res.straightness),
                                        verdict=None if res.verdict is None else res.verdict.value,
                                        bounds=bounds, n_points=len(e), result=res))
    # departures along each edge, ordered from its corner
    deps = []
    for k, e, ln, nrm in zip(labels, ce, lines, outs):
        e = e[off_corners(e)]
        if len(e) < 3:
            continue
        dvec = np.array(ln.direction)
        tpos = (e - cpts[k]) @ dvec
        if np.median(tpos) < 0:
            dvec, tpos = -dvec, -tpos
        o = np.argsort(tpos)
        e, tpos = e[o], tpos[o]
        r = (e - np.array(ln.point)) @ nrm
        feet = e - r[:, None] * nrm
        for sl in _runs(r, thr, tpos, closed=False):
            kind = "burr" if r[sl[0]] > 0 else "chip"
            deps.append(_region(kind, "edge " + k, e, feet, r, tpos, tpos, sl))
    # departures along the margin, ordered by polar angle from its largest gap
    q = cm[off_corners(cm)]
    if len(q) >= 3:
        phi = np.arctan2(q[:, 1] - c[1], q[:, 0] - c[0])
        o = np.argsort(phi)
        q, phi = q[o], phi[o]
        gaps = np.diff(np.concatenate([phi, [phi[0] + 2 * np.pi]]))
        start = (int(np.argmax(gaps)) + 1) % len(q)
        q = np.roll(q, -start, axis=0)
        phi = np.unwrap(np.roll(phi, -start))
        r, feet = ellipse_distance(q, fit.center, fit.semi_axes, fit.angle, return_foot=True)
        seg = np.hypot(*np.diff(feet, axis=0).T)
        pos = np.concatenate([[0.0], np.cumsum(seg)])
        for sl in _runs(r, thr, pos, closed=True):
            kind = "burr" if r[sl[0]] > 0 else "chip"
            deps.append(_region(kind, "margin", q, feet, r,
                                np.degrees(np.angle(np.exp(1j * phi))), pos, sl))
    # decisions
    decisions = []
    coords = (abs(c[0]) + abs(c[1]),)
    decisions.append(_decision("eccentricity", ecc.value, max(ecc.value - _allowance(ecc.value, *coords), 0),
                               ecc.value + _allowance(ecc.value, *coords), False, scale, t_lim, u_lim))
    for k in labels:
        if corner_values is not None and k in corner_values:
            v = float(corner_values[k])
            a_ = _allowance(v, *coords)
            decisions.append(_decision(f"corner {k}", v, max(v - a_, 0), v + a_, False, scale,
                                       t_lim, u_lim))
    for s in straight:
        if s.verdict == "certified" and s.bounds is not None:
            decisions.append(_decision(f"straightness {s.edge}", s.straightness, s.bounds[0],
                                       s.bounds[1], True, scale, t_lim, u_lim))
        else:
            a_ = _allowance(s.straightness, *coords)
            decisions.append(_decision(f"straightness {s.edge}", s.straightness,
                                       max(s.straightness - a_, 0), s.straightness + a_, False,
                                       scale, t_lim, u_lim))
    if deps:
        v = max(d.depth for d in deps)
        a_ = _allowance(v, *coords)
        decisions.append(_decision("chips", v, max(v - a_, 0), v + a_, False, scale, t_lim, u_lim))
    else:
        decisions.append(_decision("chips", 0.0, 0.0, thr, False, scale, t_lim, u_lim,
                                   reason_px="no chip or burr above the threshold: the bracket "
                                             "[0, threshold]"))
    results = [d.result for d in decisions]
    if NONCONFORMANCE_PROVED in results:
        overall = NONCONFORMANCE_PROVED
    elif all(r_ == CONFORMANCE_PROVED for r_ in results):
        overall = CONFORMANCE_PROVED
    else:
        overall = NOT_PROVED
    refs = {"margin": {"center": [float(c[0]), float(c[1])],
                       "semi_axes": [float(v) for v in fit.semi_axes], "angle": float(fit.angle),
                       "n_points": int(mkeep.sum())},
            "edges": [{"edge": k, "line": [float(nrm[0]), float(nrm[1]),
                                           float(-(nrm @ np.array(ln.point)))],
                       "n_points": ln.n_points}
                      for k, ln, nrm in zip(labels, lines, outs)]}
    if lip_lengths is None:
        lip_lengths = {}
        for k, e, ln in zip(labels, eps, lines):
            tpos = (e - cpts[k]) @ np.array(ln.direction)
            lip_lengths[k] = float(np.max(np.abs(tpos)))
    return DrillDefects(eccentricity=ecc, straightness=tuple(straight),
                        lip_lengths={k: float(v) for k, v in lip_lengths.items()},
                        departures=tuple(sorted(deps, key=lambda d: (d.where, d.at))),
                        threshold_px=float(thr), sigma_px=sig, decisions=tuple(decisions),
                        overall=overall, tolerance_um=float(t_lim),
                        uncertainty_um=None if uncertainty is None else float(u_lim),
                        scale=scale, references=refs)
