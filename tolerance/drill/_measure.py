"""Micro-drill measurement from margin and cutting-edge points (seeds 000 and 001).

Chain (seed 000 sec. II/IV, seed 001 sec. 4.2): fit the margin projection with an ellipse
and the two main cutting edges (AE and FC) with straight lines; the corner points A and C
are where each cutting edge meets the margin ellipse; the centre is the ellipse centre
(seed 000 eq. 20); the rounded corners are read off the sampled contour near A and C.

Definitions used here
---------------------
diameter
    ``2 a``, the major axis of the fitted margin ellipse.  Under orthographic projection a
    circle of diameter D tilted against the image plane images as an ellipse whose major axis
    is D, so ``2a`` is the drill's outer diameter (the seeds' "diameter", 000 Table I, and
    "外径", 001 sec. 4.2).  The seeds do not say how they computed theirs: their three fits
    have semi-axes that differ by up to 90 px yet report 652.23 +- 0.01 px, so their number
    cannot be reproduced from the printed coefficients (see ``docs/ellipse_drill.md``).
    ``diameter_mean_px`` = 2 x the mean distance of the margin points from the centre is
    reported as well: it is the definition seed 001's corner values imply (they are
    reproduced exactly by ``|D/2 - |p - O||`` with the printed D), and it is stable across
    fits whose semi-axes differ a lot, as the seeds' diameters are.
rounded corner, seed 000
    the distance from A (or C) to the nearest sampled contour point (000 sec. IV).
rounded corner, seed 001
    the largest absolute radial deviation ``|r_i - R(phi_i)|`` of sampled contour points
    from the fitted ellipse, near the cutting edge (001 sec. 4.2), where ``r_i`` is the
    distance from the ellipse centre and ``R(phi)`` the ellipse's radius in that direction.
    "Near the cutting edge" is made precise as: the contour points on the margin side of
    the ray from the centre through A, within ``window_deg`` of it; the value on the ray
    itself is interpolated from the contour points next to it.
cutting-edge lines
    orthogonal (total) least-squares lines (the seeds fit ``a x + b y = 1`` by algebraic
    least squares, which is not translation invariant; the orthogonal line is).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from reference import InvalidInputError, ToleranceError, validate_points

from ..ellipse import (EllipseFit, ellipse_polar_radius, fit_ellipse,
                       intersect_ellipse_line)

__all__ = ["EdgeLine", "Corner", "DrillMeasurement", "measure_drill", "fit_line",
           "seed001_corner_value", "SEED_SCALE_UM_PER_PX"]

#: the seeds' calibrated scale factor (000 sec. IV; 001 sec. 4.2), micrometres per pixel
SEED_SCALE_UM_PER_PX = 0.4569


@dataclass(frozen=True)
class EdgeLine:
    """An orthogonal least-squares line ``normal . p + offset = 0`` (unit normal).

    ``point`` is the centroid of the fitted points, ``direction`` a unit vector along the
    line, ``rms`` the RMS orthogonal residual, ``extent`` the (min, max) of the points'
    coordinate along ``direction`` measured from ``point``.

    Attributes
    ----------
    point : tuple of float
        Centroid of the fitted points (on the line).
    direction : tuple of float
        Unit direction, x component >= 0 (y > 0 for a vertical line).
    normal : tuple of float
        ``(-direction[1], direction[0])``.
    offset : float
        ``-normal . point``.
    rms : float
        RMS orthogonal residual of the fitted points.
    n_points : int
    extent : tuple of float
        (min, max) coordinate of the points along ``direction``, from ``point``.

    Examples
    --------
    >>> from tolerance.drill import fit_line
    >>> ln = fit_line([[0, 0], [1, 1], [2, 2], [3, 3]])
    >>> ln.point, ln.rms, ln.n_points
    ((1.5, 1.5), 0.0, 4)
    >>> [round(c, 12) for c in ln.direction], [round(e, 12) for e in ln.extent]
    ([0.707106781187, 0.707106781187], [-2.12132034356, 2.12132034356])
    """

    point: tuple
    direction: tuple
    normal: tuple
    offset: float
    rms: float
    n_points: int
    extent: tuple

    @property
    def coefficients(self) -> tuple:
        """``(a, b, c)`` of ``a x + b y + c = 0`` with ``a^2 + b^2 = 1``.

        Examples
        --------
        >>> from tolerance.drill import fit_line
        >>> a, b, c = fit_line([[0, 2], [1, 2], [5, 2]]).coefficients   # y = 2
        >>> abs(a), b, c
        (0.0, 1.0, -2.0)
        """
        return (self.normal[0], self.normal[1], self.offset)

    def distance(self, points) -> np.ndarray:
        """Signed orthogonal distances ``normal . (p - point)`` of points to the line.

        Parameters
        ----------
        points : array_like, (m, 2)

        Returns
        -------
        numpy.ndarray
            ``(m,)``, positive on the side ``normal`` points to.

        Examples
        --------
        >>> from tolerance.drill import fit_line
        >>> fit_line([[0, 2], [1, 2], [5, 2]]).distance([[0, 0], [3, 5]]).tolist()
        [-2.0, 3.0]
        """
        p = np.asarray(points, dtype=float)
        return (p[:, 0] - self.point[0]) * self.normal[0] + (p[:, 1] - self.point[1]) * self.normal[1]


def fit_line(points, *, name: str = "edge") -> EdgeLine:
    """Orthogonal (total least squares) line through 2-D points.

    The line passes through the centroid along the principal axis of the centred scatter
    matrix (the eigenvector of its largest eigenvalue).

    Parameters
    ----------
    points : array_like, (n, 2)
        At least 2 distinct points.
    name : str, keyword-only
        Argument name used in error messages.

    Returns
    -------
    EdgeLine

    Examples
    --------
    >>> ln = fit_line([[0, 1], [1, 1], [2, 1]])
    >>> [round(abs(c), 12) for c in ln.coefficients]
    [0.0, 1.0, 1.0]
    """
    ps = validate_points(points, dim=2, min_points=2, min_distinct=2, name=name)
    p = ps.values
    m = p.mean(axis=0)
    q = p - m
    w, V = np.linalg.eigh(q.T @ q)
    d = V[:, 1]
    if d[0] < 0 or (d[0] == 0 and d[1] < 0):
        d = -d
    n = np.array([-d[1], d[0]])
    res = q @ n
    t = q @ d
    return EdgeLine(point=(float(m[0]), float(m[1])), direction=(float(d[0]), float(d[1])),
                    normal=(float(n[0]), float(n[1])), offset=float(-(n @ m)),
                    rms=float(math.sqrt(np.mean(res * res))), n_points=ps.n,
                    extent=(float(t.min()), float(t.max())))


@dataclass(frozen=True)
class Corner:
    """One rounded corner (A or C).

    Examples
    --------
    A circular margin of radius 100 and the edge ``y = 50``: the corner A is where they
    meet, ``(-100 cos 30deg, 50) = (-86.6025, 50)``; the edge's first point is exactly
    there, so seed 000's distance is 0:

    >>> import numpy as np
    >>> from tolerance.drill import measure_drill
    >>> t = np.radians(np.linspace(-150, 150, 301))
    >>> margin = np.column_stack([100 * np.cos(t), 100 * np.sin(t)])
    >>> s = np.linspace(0, 60, 61)
    >>> e1 = np.column_stack([-100 * np.cos(np.radians(30)) + s, 50 + 0 * s])
    >>> e2 = np.column_stack([100 * np.cos(np.radians(30)) - s, -50 + 0 * s])
    >>> A = measure_drill(margin, (e1, e2), method="direct").corners["A"]
    >>> np.round(A.point, 4).tolist(), round(A.seed000_px, 9), A.seed001_px < 1e-9
    ([-86.6025, 50.0], 0.0, True)

    Attributes
    ----------
    point : (x, y)
        The intersection of the cutting edge with the margin ellipse.
    seed000_px : float
        Distance from ``point`` to the nearest contour point (seed 000's rounded corner).
    seed000_nearest : (x, y)
        That nearest contour point.
    seed001_px : float
        Largest radial deviation of the contour from the ellipse near the corner (seed 001).
    seed001_point : (x, y)
        Where it occurs (a contour point, or the interpolated point on the ray through A).
    seed001_circle_px : float
        Seed 001's formula literally: the largest ``|D/2 - |p_i - O||`` over the same
        contour points, ``O`` the centre and ``D`` the mean-radius diameter
        (:attr:`DrillMeasurement.diameter_mean_px`).  It reproduces all six corner values
        printed in seed 001 from its printed centre and diameter; it equals
        ``seed001_px`` for a circular margin and departs from it on an elliptical one.
    """

    point: tuple
    seed000_px: float
    seed000_nearest: tuple
    seed001_px: float
    seed001_point: tuple
    seed001_circle_px: float = float("nan")


@dataclass(frozen=True)
class DrillMeasurement:
    """Result of :func:`measure_drill` (lengths in pixels; ``scale`` in um per pixel).

    Attributes
    ----------
    method : str
        Ellipse method of the margin fit.
    margin : EllipseFit
        The margin ellipse.
    edges : tuple of EdgeLine
        Cutting edges AE and FC.
    center, semi_axes : tuple of float
        Of the margin ellipse (the drill centre, seed 000 eq. 20).
    diameter_px : float
        ``2 a`` (see the module notes).
    corners : dict of str to Corner
        ``"A"`` and ``"C"``.
    scale : float or None
        Micrometres per pixel.
    corner_definition : str
        Which corner value the JSON reports as ``px`` (``"seed000"`` or ``"seed001"``).
    diameter_mean_px : float
        Twice the mean distance of the margin points from the centre.
    defects : DrillDefects or None
        Eccentricity, lip straightness, chips and burrs and the decisions on them
        (:func:`tolerance.drill.inspect_defects`); ``None`` when not evaluated.
    defects_reason : str
        Why the defects were not evaluated (empty when they were, or were not asked for).

    Examples
    --------
    A circular margin of radius 100 px at the seeds' scale 0.4569 um/px:
    ``D = 200 px = 91.38 um = 0.09138 mm``.

    >>> import numpy as np
    >>> from tolerance.drill import measure_drill
    >>> t = np.radians(np.linspace(-150, 150, 301))
    >>> margin = np.column_stack([100 * np.cos(t), 100 * np.sin(t)])
    >>> s = np.linspace(0, 60, 61)
    >>> e1 = np.column_stack([-100 * np.cos(np.radians(30)) + s, 50 + 0 * s])
    >>> e2 = np.column_stack([100 * np.cos(np.radians(30)) - s, -50 + 0 * s])
    >>> m = measure_drill(margin, (e1, e2), method="direct", scale=0.4569)
    >>> round(m.diameter_px, 9), round(m.diameter_mean_px, 9), round(m.diameter_mm, 9)
    (200.0, 200.0, 0.09138)
    >>> sorted(m.corners), len(m.edges), m.corner_definition
    (['A', 'C'], 2, 'seed000')
    """

    method: str
    margin: EllipseFit
    edges: tuple
    center: tuple
    semi_axes: tuple
    diameter_px: float
    corners: dict
    scale: float | None
    corner_definition: str = "seed000"
    diameter_mean_px: float = float("nan")
    defects: object = None
    defects_reason: str = ""

    def um(self, px: float) -> float | None:
        """A length in pixels converted to micrometres (``None`` without a scale).

        Parameters
        ----------
        px : float

        Returns
        -------
        float or None
            ``px * scale``.

        Examples
        --------
        >>> import numpy as np
        >>> from tolerance.drill import measure_drill
        >>> t = np.radians(np.linspace(-150, 150, 301))
        >>> margin = np.column_stack([100 * np.cos(t), 100 * np.sin(t)])
        >>> s = np.linspace(0, 60, 61)
        >>> e1 = np.column_stack([-100 * np.cos(np.radians(30)) + s, 50 + 0 * s])
        >>> e2 = np.column_stack([100 * np.cos(np.radians(30)) - s, -50 + 0 * s])
        >>> m = measure_drill(margin, (e1, e2), method="direct", scale=0.4569)
        >>> m.um(10.0), measure_drill(margin, (e1, e2), method="direct").um(10.0)
        (4.569, None)
        """
        return None if self.scale is None else px * self.scale

    @property
    def diameter_mm(self) -> float | None:
        """``diameter_px * scale / 1000`` (``None`` without a scale).

        Examples
        --------
        A margin circle of radius 100 px at 0.4569 um/px: ``200 * 0.4569 / 1000`` mm.

        >>> import numpy as np
        >>> from tolerance.drill import measure_drill
        >>> t = np.radians(np.linspace(-150, 150, 301))
        >>> margin = np.column_stack([100 * np.cos(t), 100 * np.sin(t)])
        >>> s = np.linspace(0, 60, 61)
        >>> e1 = np.column_stack([-100 * np.cos(np.radians(30)) + s, 50 + 0 * s])
        >>> e2 = np.column_stack([100 * np.cos(np.radians(30)) - s, -50 + 0 * s])
        >>> round(measure_drill(margin, (e1, e2), method="direct", scale=0.4569).diameter_mm, 9)
        0.09138
        >>> measure_drill(margin, (e1, e2), method="direct").diameter_mm is None
        True
        """
        return None if self.scale is None else self.diameter_px * self.scale / 1000.0

    def to_dict(self) -> dict:
        """The ``tolerance.drill/1`` JSON document.

        Returns
        -------
        dict
            ``schema``, ``center``, ``diameter`` (px, mm, um, definition, mean-radius
            values), ``semi_axes``, ``corners`` (both seeds' values for A and C),
            ``method``, ``scale_um_per_px``, ``margin``, ``edges`` and, when evaluated,
            ``defects`` (:meth:`tolerance.drill.DrillDefects.to_dict`).

        Examples
        --------
        >>> import numpy as np
        >>> from tolerance.drill import measure_drill
        >>> t = np.radians(np.linspace(-150, 150, 301))
        >>> margin = np.column_stack([100 * np.cos(t), 100 * np.sin(t)])
        >>> s = np.linspace(0, 60, 61)
        >>> e1 = np.column_stack([-100 * np.cos(np.radians(30)) + s, 50 + 0 * s])
        >>> e2 = np.column_stack([100 * np.cos(np.radians(30)) - s, -50 + 0 * s])
        >>> d = measure_drill(margin, (e1, e2), method="direct", scale=0.4569).to_dict()
        >>> d["schema"], sorted(d["corners"]), round(d["diameter"]["um"], 9)
        ('tolerance.drill/1', ['A', 'C'], 91.38)
        """
        corners = {}
        for key, c in self.corners.items():
            main = c.seed000_px if self.corner_definition == "seed000" else c.seed001_px
            corners[key] = {
                "point": list(c.point), "px": main, "um": self.um(main),
                "definition": self.corner_definition,
                "seed000": {"px": c.seed000_px, "um": self.um(c.seed000_px),
                            "nearest": list(c.seed000_nearest)},
                "seed001": {"px": c.seed001_px, "um": self.um(c.seed001_px),
                            "at": list(c.seed001_point),
                            "circle_px": c.seed001_circle_px,
                            "circle_um": self.um(c.seed001_circle_px)},
            }
        doc = {
            "schema": "tolerance.drill/1",
            "center": list(self.center),
            "diameter": {"px": self.diameter_px, "mm": self.diameter_mm,
                         "um": self.um(self.diameter_px),
                         "definition": "2a, major axis of the margin ellipse",
                         "mean_radius_px": self.diameter_mean_px,
                         "mean_radius_mm": None if self.scale is None
                         else self.diameter_mean_px * self.scale / 1000.0},
            "semi_axes": list(self.semi_axes),
            "corners": corners,
            "method": self.method,
            "scale_um_per_px": self.scale,
            "margin": {"conic": list(self.margin.conic), "angle": self.margin.angle,
                       "rms_orthogonal": self.margin.rms_orthogonal,
                       "n_points": self.margin.n_points},
            "edges": [{"line": list(e.coefficients), "rms": e.rms, "n_points": e.n_points}
                      for e in self.edges],
        }
        if self.defects is not None:
            doc["defects"] = self.defects.to_dict()
        elif self.defects_reason:
            doc["defects"] = {"evaluated": False, "reason": self.defects_reason}
        return doc


def _corner_point(fit: EllipseFit, line: EdgeLine, edge_pts: np.ndarray, label: str):
    pts = intersect_ellipse_line(fit.center, fit.semi_axes, fit.angle, line.point, line.direction)
    if len(pts) == 0:
        raise ToleranceError(f"cutting edge {label} does not meet the margin ellipse "
                             f"(line {line.coefficients}); not a drill tip?")
    # the end of the cutting edge that is on the margin: the intersection nearest the points
    dmin = [float(np.min(np.hypot(edge_pts[:, 0] - p[0], edge_pts[:, 1] - p[1]))) for p in pts]
    return pts[int(np.argmin(dmin))]


def seed001_corner_value(point, center, diameter) -> float:
    """Seed 001's rounded-corner value of one contour point: ``|D/2 - |p - O||`` (001 sec.
    4.2: "the absolute difference between the distance of a sampled point from the ellipse
    centre and the radius", with the radius ``D/2`` of the reported diameter).

    Parameters
    ----------
    point : pair of float
        A sampled contour point ``p``.
    center : pair of float
        The ellipse centre ``O``.
    diameter : float
        The reported diameter ``D``.

    Returns
    -------
    float

    Examples
    --------
    >>> # 001 sec. 4.2 (Sanger): centre (349.7766, 275.8774), diameter 652.2314 px, the
    >>> # corner located at (111.8367, 63.7429) is printed as 7.3424 px
    >>> round(seed001_corner_value((111.8367, 63.7429), (349.7766, 275.8774), 652.2314), 4)
    7.3424
    """
    return abs(0.5 * float(diameter) - math.hypot(point[0] - center[0], point[1] - center[1]))


def _seed001_corner(fit, A, line, contour, window_deg, edge_pts, mean_radius):
    c = np.array(fit.center)
    rel = contour - c
    phi = np.arctan2(rel[:, 1], rel[:, 0])
    r = np.hypot(rel[:, 0], rel[:, 1])
    dev = r - ellipse_polar_radius(fit.center, fit.semi_axes, fit.angle, phi)
    phiA = math.atan2(A[1] - c[1], A[0] - c[0])
    dphi = np.angle(np.exp(1j * (phi - phiA)))
    # which side of the ray is the cutting edge: the side its points lie on
    erel = edge_pts - c
    ephi = np.angle(np.exp(1j * (np.arctan2(erel[:, 1], erel[:, 0]) - phiA)))
    edge_side = 1.0 if np.median(ephi) > 0 else -1.0
    w = math.radians(window_deg)
    near_margin = np.abs(dev) < 0.25 * min(fit.semi_axes)
    sel = (dphi * edge_side <= 0) & (np.abs(dphi) <= w) & near_margin
    best_val, best_pt, circ = 0.0, tuple(float(v) for v in A), 0.0
    if sel.any():
        i = np.flatnonzero(sel)[int(np.argmax(np.abs(dev[sel])))]
        best_val, best_pt = float(abs(dev[i])), (float(contour[i, 0]), float(contour[i, 1]))
        circ = float(np.max(np.abs(r[sel] - mean_radius)))
    # value on the ray itself: interpolate the contour across the ray (signed offset 0)
    u = (A - c) / np.linalg.norm(A - c)
    nrm = np.array([-u[1], u[0]])
    off = rel @ nrm
    along = rel @ u
    dA = np.hypot(contour[:, 0] - A[0], contour[:, 1] - A[1])
    reach = 4.0 * max(best_val, 1.0) + 4.0
    band = (np.abs(off) < 2.0) & (dA < reach) & near_margin
    if band.sum() >= 2 and (off[band] > 0).any() and (off[band] < 0).any():
        ob = off[band]
        lo = np.flatnonzero(band)[np.flatnonzero(ob < 0)[np.argmax(ob[ob < 0])]]
        hi = np.flatnonzero(band)[np.flatnonzero(ob > 0)[np.argmin(ob[ob > 0])]]
        t = -off[lo] / (off[hi] - off[lo])
        a_ray = along[lo] + t * (along[hi] - along[lo])
        q = c + a_ray * u
        val = float(abs(a_ray - ellipse_polar_radius(fit.center, fit.semi_axes, fit.angle, phiA)))
        circ = max(circ, float(abs(a_ray - mean_radius)))
        if val > best_val:
            best_val, best_pt = val, (float(q[0]), float(q[1]))
    return best_val, best_pt, circ


def _check_defect_options(tolerance, uncertainty, chip_threshold):
    """``InvalidInputError`` naming the option for limits or a threshold that cannot be used."""
    from ..report._decision import check_limits
    try:
        check_limits(tolerance, uncertainty)
    except ValueError as exc:
        raise InvalidInputError(f"tolerance: {exc}") from None
    if not (isinstance(chip_threshold, (int, float)) and math.isfinite(chip_threshold)
            and chip_threshold > 0):
        raise InvalidInputError(f"chip_threshold must be a positive number of pixels; got "
                                f"{chip_threshold!r}")


def measure_drill(margin, edges, *, contour=None, method: str = "geometric",
                  scale: float | None = None, corner_definition: str = "seed000",
                  window_deg: float = 15.0, rng=None, defects: bool = True,
                  tolerance=0.5, uncertainty=None,
                  chip_threshold: float = 0.3) -> DrillMeasurement:
    """Measure a micro-drill tip from margin points and the two cutting-edge point sets.

    Fits the margin ellipse with ``method`` (any name of
    :func:`tolerance.ellipse.ellipse_methods`) and each cutting edge with an orthogonal
    least-squares line, intersects them (A from ``edges[0]``, C from ``edges[1]``), and reads
    the rounded corners off ``contour`` (default: all given points) by both seeds'
    definitions (see the module notes).

    Parameters
    ----------
    margin : array_like (n, 2)
        Sub-pixel points of the margin projection (the arc).
    edges : pair of array_like (m, 2)
        Points of the main cutting edges AE and FC.
    contour : array_like (k, 2), optional
        The sampled contour the corners are measured on.
    method : str
        Ellipse fitting method.
    scale : float, optional
        Micrometres per pixel (the seeds' system: 0.4569).
    corner_definition : {"seed000", "seed001"}
        Which corner value goes into ``px``/``um`` of the JSON (both are always computed).
    window_deg : float
        Angular reach of seed 001's "near the cutting edge".
    rng : numpy Generator or int, optional
        Passed to stochastic ellipse methods (the seed fitters).
    defects : bool
        Evaluate the defects (:func:`tolerance.drill.inspect_defects` on ``margin`` and
        ``edges`` as given) into :attr:`DrillMeasurement.defects`.
    tolerance, uncertainty : number or str
        ``T`` (default seed 000's 0.5 um) and ``U`` in micrometres for the defects'
        ISO 14253-1 decisions (they need ``scale``).
    chip_threshold : float
        Smallest departure from the references reported as a chip or burr, pixels.

    Returns
    -------
    DrillMeasurement

    Examples
    --------
    >>> t = np.radians(np.linspace(-150, 150, 301))
    >>> margin = np.column_stack([100 * np.cos(t), 100 * np.sin(t)])
    >>> s = np.linspace(0, 60, 61)
    >>> e1 = np.column_stack([-100 * np.cos(np.radians(30)) + s, 50 + 0 * s])
    >>> e2 = np.column_stack([100 * np.cos(np.radians(30)) - s, -50 + 0 * s])
    >>> m = measure_drill(margin, (e1, e2), method="direct", scale=0.4569)
    >>> round(m.diameter_px, 9), [round(v, 6) for v in m.corners["A"].point]
    (200.0, [-86.60254, 50.0])
    """
    if corner_definition not in ("seed000", "seed001"):
        raise InvalidInputError("corner_definition must be one of seed000, seed001; "
                                f"got {corner_definition!r}")
    if scale is not None:
        if not (isinstance(scale, (int, float)) and math.isfinite(scale) and scale > 0):
            raise InvalidInputError(f"scale must be a positive number of um per pixel; got {scale!r}")
        scale = float(scale)
    _check_defect_options(tolerance, uncertainty, chip_threshold)
    try:
        e_list = list(edges)
    except TypeError:
        raise InvalidInputError("edges must be a pair of point arrays") from None
    if len(e_list) != 2:
        raise InvalidInputError(f"edges must be exactly 2 point sets (AE and FC); got {len(e_list)}")
    mp = validate_points(margin, dim=2, min_points=5, min_distinct=5, name="margin").values
    eps = [validate_points(e, dim=2, min_points=2, min_distinct=2, name=f"edges[{i}]").values
           for i, e in enumerate(e_list)]
    if contour is None:
        cp = np.vstack([mp] + eps)
    else:
        cp = validate_points(contour, dim=2, min_points=1, name="contour").values
    try:
        fit = fit_ellipse(mp, method, rng=rng)
    except InvalidInputError as exc:  # about the margin points: say so
        if not str(exc).startswith("points: "):
            raise
        raise InvalidInputError("margin: " + str(exc).removeprefix("points: ")) from None
    if not fit.is_ellipse:
        raise ToleranceError(f"margin: the {method} fit is a {fit.conic_type.value}, not an "
                             "ellipse; no drill measurement is made from it")
    lines = tuple(fit_line(e, name=f"edges[{i}]") for i, e in enumerate(eps))
    mean_radius = float(np.mean(np.hypot(mp[:, 0] - fit.center[0], mp[:, 1] - fit.center[1])))
    corners = {}
    for label, line, ep in zip(("A", "C"), lines, eps):
        A = _corner_point(fit, line, ep, label)
        d = np.hypot(cp[:, 0] - A[0], cp[:, 1] - A[1])
        i = int(np.argmin(d))
        v001, p001, c001 = _seed001_corner(fit, A, line, cp, window_deg, ep, mean_radius)
        corners[label] = Corner(point=(float(A[0]), float(A[1])), seed000_px=float(d[i]),
                                seed000_nearest=(float(cp[i, 0]), float(cp[i, 1])),
                                seed001_px=v001, seed001_point=p001,
                                seed001_circle_px=c001)
    found = None
    if defects:
        from ._defects import inspect_defects
        values = {k: (c.seed000_px if corner_definition == "seed000" else c.seed001_px)
                  for k, c in corners.items()}
        found = inspect_defects(mp, eps, {k: c.point for k, c in corners.items()},
                                corner_values=values, scale=scale, tolerance=tolerance,
                                uncertainty=uncertainty, chip_threshold=chip_threshold)
    return DrillMeasurement(method=method, margin=fit, edges=lines, center=fit.center,
                            semi_axes=fit.semi_axes, diameter_px=2.0 * fit.semi_axes[0],
                            corners=corners, scale=scale, corner_definition=corner_definition,
                            diameter_mean_px=2.0 * mean_radius, defects=found)
