"""Reference lines for straightness (ISO 12780-1:2011, ASME Y14.5.1M-1994 5.4.1).

* **LS**, least-squares reference line (ISO 12780-1 3.3.1 LSLI): the line minimising the sum
  of squared *orthogonal* distances (total least squares), through the centroid along the
  principal axis of the centred points; 2-D or 3-D.
* **MZ**, minimum zone reference lines (3.3.2 MZLI): in 2-D the two parallel lines of least
  perpendicular separation enclosing the points (the minimum-width strip), exact.
* **MZ along an axis** (``direction="y"``): the classic profile straightness, deviations
  measured along a given coordinate axis (heights ``y`` over ``x``): the linear programme
  ``min h`` subject to ``c <= y_i - b x_i <= c + h`` (Chebyshev line fit).

Straightness (STRt, peak-to-valley) relative to a reference is the zone width: for the 2-D LS
line ``max r - min r`` of the signed orthogonal residuals; for the 3-D LS line twice the
largest distance from the line (the diameter of the coaxial cylinder that holds the points).

For 3-D points the minimum zone (the minimum-radius cylinder about a line) is not solved
exactly: :func:`minimum_zone_line` returns a feasible cylinder (a locally minimax axis) and a
*certified bracket* on the minimum-zone straightness (kind ``line3.MZ``, verdict
``undecided`` unless the bounds meet); see :mod:`reference.solvers.line3`.
"""

from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np

from reference._errors import InvalidInputError
from reference.exact.numbers import sqrt_float
from reference.exact.points import PointSet, validate_points
from reference.solvers.flat import (exchange, extreme_indices, find_basis, fixed_zone,
                                    mid_point, mid_point_exact, point_claim,
                                    sample_normal_extremes, total_least_squares, unit_float,
                                    compensated_least_squares)
from reference.verifier.certificate import Certificate, Verdict, Verification, verify
from reference.verifier.flat_claims import exact_dot
from reference.verifier.flat_geometry import axis_normal


AXES = "xyz"


@dataclass(frozen=True)
class LineResult:
    """A reference line (or the pair of zone lines) and the straightness relative to it.

    Attributes
    ----------
    method : str
        ``"LS"`` (orthogonal least squares), ``"MZ"`` (minimum zone, perpendicular
        widths) or ``"MZ-y"`` / ``"MZ-x"`` (minimum zone with deviations along that axis).
    point : tuple of float
        A point on the reference line (LS: the centroid; MZ: on the zone's mid-line,
        nearest the centroid).
    direction : tuple of float
        Unit direction of the line, its largest component positive.
    normal : tuple of float or None
        Unit normal of a 2-D line (``None`` for a 3-D line); residuals are measured along it.
    straightness : float
        Peak-to-valley width of the zone relative to this reference (see module doc); for
        ``MZ-<axis>`` the zone's extent along that axis.
    contacts : tuple of int
        0-based indices of the points on the zone's boundary lines (MZ only).
    certificate : Certificate or None
        ``None`` for LS (a least-squares fit is not a zone; it is checked against an
        independent extended-precision reference in the tests).
    verification : Verification or None
        What :func:`reference.verify` proved about ``certificate``.
    measured_along : str or None
        The axis of the deviations for ``MZ-<axis>``.
    nit : int
        Exchange rounds of the minimum-zone solver.
    message : str

    Examples
    --------
    The arch ``(0, 0), (1, 1), (2, 1), (3, 0)`` is symmetric about ``x = 1.5`` with zero
    covariance of ``x`` and ``y``, so its least-squares line is ``y = 0.5``; the residuals
    ``y - m x`` of a line of slope ``m`` span ``1 + 2|m|``, so the minimum zone is the pair
    ``y = 0`` and ``y = 1`` (width 1, all four points in contact):

    >>> import reference
    >>> pts = [[0, 0], [1, 1], [2, 1], [3, 0]]
    >>> ls = reference.least_squares_line(pts)
    >>> ls.point, ls.direction, ls.straightness
    ((1.5, 0.5), (1.0, 0.0), 1.0)
    >>> mz = reference.minimum_zone_line(pts)
    >>> mz.straightness, mz.contacts, mz.verdict.value
    (1.0, (0, 1, 2, 3), 'certified')
    """

    method: str
    point: tuple[float, ...]
    direction: tuple[float, ...]
    normal: tuple[float, ...] | None
    straightness: float
    contacts: tuple[int, ...] = ()
    certificate: Certificate | None = None
    verification: Verification | None = None
    measured_along: str | None = None
    nit: int = 0
    message: str = ""

    @property
    def form_error(self) -> float:
        """Alias of :attr:`straightness` (the same name for every feature).

        Examples
        --------
        >>> import reference
        >>> r = reference.least_squares_line([[0, 0], [1, 1], [2, 1], [3, 0]])
        >>> r.form_error == r.straightness == 1.0
        True
        """
        return self.straightness

    @property
    def verdict(self) -> Verdict | None:
        """The verifier's verdict on :attr:`certificate`, ``None`` for LS.

        Examples
        --------
        >>> import reference
        >>> pts = [[0, 0], [1, 1], [2, 1], [3, 0]]
        >>> reference.least_squares_line(pts).verdict is None
        True
        >>> reference.minimum_zone_line(pts).verdict
        <Verdict.CERTIFIED: 'certified'>
        """
        return None if self.verification is None else self.verification.verdict

    @property
    def certified(self) -> bool:
        """``True`` only when a certificate exists and :func:`reference.verify` proved it.

        Examples
        --------
        >>> import reference
        >>> pts = [[0, 0], [1, 1], [2, 1], [3, 0]]
        >>> reference.least_squares_line(pts).certified, reference.minimum_zone_line(pts).certified
        (False, True)
        """
        return self.verification is not None and self.verification.certified


# ------------------------------------------------------------------------ validation

def require_distinct(ps: PointSet, k: int, name: str) -> None:
    """Not all points identical (exactly, on the input as given); *k* names the minimum."""
    v = ps.values
    step = max(1, ps.n // 4096)
    if np.any(v[::step] != v[0]) or np.any(v != v[0]):  # a sample first: usually enough
        return
    if ps.text is not None:
        e0 = ps.exact(0)
        for i in range(1, ps.n):
            if ps.exact(i) != e0:
                return
    raise InvalidInputError(
        f"{name}: at least {k} distinct points are needed; all {ps.n} points are identical "
        f"at ({', '.join(repr(float(c)) for c in v[0])})")


def axis_of(direction, dim: int, name: str = "direction") -> int:
    if not isinstance(direction, str) or direction.lower() not in AXES[:dim]:
        allowed = ", ".join(repr(a) for a in AXES[:dim])
        raise InvalidInputError(f"{name} must be None (perpendicular) or one of {allowed} "
                                "(the axis along which deviations are measured); "
                                f"got {direction!r}")
    return AXES.index(direction.lower())


def _line_points(points, dim, name="points") -> PointSet:
    ps = validate_points(points, dim=dim, min_points=2, name=name)
    require_distinct(ps, 2, name)
    return ps


def _initial_subset(ps: PointSet) -> list[int]:
    return list(dict.fromkeys(extreme_indices(ps) + sample_normal_extremes(ps)))


# ---------------------------------------------------------------------------------- LS

def least_squares_line(points) -> LineResult:
    """Least-squares (Gaussian, orthogonal) reference line of 2-D or 3-D points.

    Minimises ``sum_i d(p_i, L)^2`` over lines ``L`` (ISO 12780-1 3.3.1; ISO 10360-6
    Gaussian line): ``L`` passes through the centroid along the eigenvector of the largest
    eigenvalue of the scatter matrix of the centred points.  Computed in extended precision
    (see :func:`reference.solvers.flat.total_least_squares`), or for large data in float64
    with compensated passes (:func:`reference.solvers.flat.compensated_least_squares`), so
    that the straightness of micrometre form 1000 mm from the origin keeps about 14
    significant digits.

    Parameters
    ----------
    points : array_like, shape (n, 2) or (n, 3), or PointSet
        At least 2 distinct points.

    Returns
    -------
    LineResult
        ``straightness``: 2-D, ``max r - min r`` of the signed residuals along ``normal``;
        3-D, ``2 max_i d(p_i, L)``.

    Examples
    --------
    >>> res = least_squares_line([[0, 0], [2, 0], [0, 1], [2, 1]])
    >>> res.point, res.direction, res.straightness
    ((1.0, 0.5), (1.0, 0.0), 1.0)
    """
    ps = _line_points(points, (2, 3))
    d = ps.dim
    fast = compensated_least_squares(ps, d - 1)
    if fast is not None:
        c, V, (r_hi, r_lo, q) = fast
        u = V[:, 0]
        if u[int(np.argmax(np.abs(u)))] < 0:
            u = -u
        width = r_hi - r_lo if d == 2 else 2 * math.sqrt(q)
        normal = (float(-u[1]), float(u[0])) if d == 2 else None
        return LineResult("LS", tuple(float(t) for t in c), tuple(float(t) for t in u), normal,
                          width, message="orthogonal least squares (compensated float64 "
                                         "frame and residuals)")
    c, Y, V, _ = total_least_squares(ps)
    u = V[:, 0]
    k = int(np.argmax(np.abs(u.astype(np.float64))))
    if u[k] < 0:
        u = -u
        V[:, 0] = u
    direction = tuple(float(x) for x in u)
    if d == 2:
        nrm = np.array([-u[1], u[0]], dtype=np.longdouble)
        r = Y @ nrm
        width = float(r.max() - r.min())
        normal = tuple(float(x) for x in nrm)
    else:
        a, b = Y @ V[:, 1], Y @ V[:, 2]
        width = float(2 * np.sqrt((a * a + b * b).max()))
        normal = None
    return LineResult("LS", c, direction, normal, width,
                      message="orthogonal least squares (extended-precision scatter matrix)")


# ---------------------------------------------------------------------------------- MZ

def minimum_zone_line(points, *, direction: str | None = None) -> LineResult:
    """Minimum-zone reference lines of 2-D points, exact and certified (3-D: a bracket).

    ``direction=None`` (ISO 12780 MZLI): the strip of least *perpendicular* width holding
    every point; one of its lines contains a convex-hull edge and the other an antipodal
    vertex (Houle & Toussaint 1988).  Solved by exchange on a subset ``S``: solve ``S``
    exactly over every candidate edge, test all points in one float pass, add violators;
    certified by :func:`reference.verify` (kind ``line.MZ``): all points in the zone
    (exact), and every candidate edge of ``S`` no thinner (exact), which bounds the minimum
    width of all the points from below by monotonicity.

    ``direction="y"`` (or ``"x"``): deviations measured along that axis, e.g. heights
    ``y`` over ``x``: ``min h`` s.t. ``c <= y_i - b x_i <= c + h`` (an LP).  Certified by
    its dual (kind ``line.MZ.fixed``): two contacts on one line and one on the other whose
    ``x`` lies between them (3-point alternation), with nonnegative exact multipliers.

    3-D points (``direction=None`` only): the minimum-radius cylinder is not solved exactly.
    The result is a cylinder holding every point about a locally minimax axis, its diameter
    as ``straightness`` (an upper bound on the minimum zone), and a certificate (kind
    ``line3.MZ``) of the bracket ``verification.lower_bound <= 2 R* <=
    verification.upper_bound``, verdict ``undecided`` unless the bounds meet.

    Parameters
    ----------
    points : array_like, shape (n, 2) or (n, 3), or PointSet
        At least 2 distinct points (for ``direction``, 2-D points with 2 distinct values of
        the other coordinate).
    direction : {None, "x", "y"}
        ``None`` for perpendicular widths, else the axis of the deviations (2-D only).

    Returns
    -------
    LineResult

    Examples
    --------
    >>> import reference
    >>> pts = [[0, 0], [1, 1], [2, 0], [3, 1], [4, 0]]
    >>> res = minimum_zone_line(pts)
    >>> res.straightness, res.contacts, res.verdict.value
    (1.0, (0, 1, 2, 3, 4), 'certified')
    >>> res = minimum_zone_line([[0, 0], [1, 1], [2, 2], [1, 0]])
    >>> round(res.straightness, 15), res.contacts
    (0.707106781186548, (0, 1, 2, 3))
    >>> res = minimum_zone_line(pts, direction="y")
    >>> res.straightness, res.verdict.value
    (1.0, 'certified')
    """
    ps = _line_points(points, (2, 3))
    if ps.dim == 3:
        if direction is not None:
            raise InvalidInputError(
                f"direction must be None for 3-D points (a spatial line has no height "
                f"axis); got {direction!r}")
        from reference.solvers.line3 import cylinder_bracket
        point, dirv, upper, lower, contacts, cert, ver = cylinder_bracket(ps)
        if ver.certified:
            msg = (f"3-D: the certified bracket [{lower!r}, {upper!r}] on the minimum-zone "
                   "straightness (cylinder diameter) is closed")
        else:
            msg = (f"3-D: certified bracket [{lower!r}, {upper!r}] on the minimum-zone "
                   "straightness (cylinder diameter); not an exact optimum")
        return LineResult("MZ", point, dirv, None, upper, contacts, cert, ver, None, 0, msg)
    if direction is None:
        return _mz_perpendicular(ps)
    axis = axis_of(direction, 2)
    return _mz_fixed(ps, axis)


def _mz_perpendicular(ps: PointSet) -> LineResult:
    sol, sub, on_lo, on_hi, nit, info = exchange(ps, _initial_subset(ps))
    row, N, lo, hi, ilo, ihi = sol
    nn = N[0] * N[0] + N[1] * N[1]
    W2 = (hi - lo) ** 2 / nn
    w = sqrt_float(W2)
    nrm = unit_float(N)
    dirv = (nrm[1], -nrm[0]) if abs(nrm[1]) >= abs(nrm[0]) else (-nrm[1], nrm[0])
    if max(dirv, key=abs) < 0:
        dirv = (-dirv[0], -dirv[1])
    P = mid_point_exact(ps, N, lo, hi)
    point = tuple(float(c) for c in P)
    contacts = tuple(sorted(set(on_lo) | set(on_hi)))
    cert = Certificate("line.MZ", ps.n, ps.sha256(),
                       {"width": w, "normal": list(nrm), **point_claim(ps, P, ilo),
                        "contacts": list(contacts)},
                       {"normal_from": list(row), "low": ilo, "high": ihi,
                        "subset": sorted(sub)})
    ver = verify(cert, ps)
    return LineResult("MZ", point, dirv, nrm, w, contacts, cert, ver, None, nit,
                      f"{nit} exchange rounds, essential subset of {len(sub)} points")


def _mz_fixed(ps: PointSet, axis: int) -> LineResult:
    other = 1 - axis
    t = ps.values[:, other]
    if not np.any(t != t[0]):
        raise InvalidInputError(
            f"points: with direction={AXES[axis]!r} the {AXES[other]} coordinates must "
            f"take at least 2 distinct values; all are {float(t[0])!r}")
    sol, sub, on_lo, on_hi, nit, info = exchange(ps, _initial_subset(ps), axis=axis)
    row, N, lo, hi, ilo, ihi = sol
    basis = find_basis(ps, axis, on_lo, on_hi, prefer=row)
    return fixed_result(ps, axis, basis, on_lo, on_hi, N, lo, hi, nit, sub)


def fixed_result(ps, axis, basis, on_lo, on_hi, N, lo, hi, nit, sub):
    dim = ps.dim
    if basis is None:
        # no basis with nonnegative multipliers among the contacts: the exchange gave up
        # (too large a subset) or the tight set is too degenerate to search; the zone holds
        # every point (an upper bound) but nothing proves it minimal
        beta = [-N[j] for j in range(dim) if j != axis]
        Nn = axis_normal(beta, axis, dim)
        ver = Verification(Verdict.UNDECIDED,
                           "no LP dual basis with nonnegative multipliers was found among the "
                           "contacts; the zone holds every point but is not proved minimal",
                           upper_bound=float(hi - lo))
        nrm, point = unit_float(Nn), mid_point(ps, Nn, lo, hi)
        contacts = tuple(sorted(set(on_lo) | set(on_hi)))
        msg = f"{nit} exchange rounds, subset of {len(sub)} points; not certified"
        if dim == 2:
            dirv = (nrm[1], -nrm[0])
            if max(dirv, key=abs) < 0:
                dirv = (-dirv[0], -dirv[1])
            return LineResult(f"MZ-{AXES[axis]}", point, dirv, nrm, float(hi - lo), contacts,
                              None, ver, AXES[axis], nit, msg)
        return point, nrm, float(hi - lo), contacts, None, ver, nit, msg
    else:
        up, dn = basis
        beta, lo, hi, _, _ = fixed_zone(ps, axis, up, dn)
    Nn = axis_normal(beta, axis, dim)
    H = hi - lo
    contacts = tuple(sorted(set(on_lo) | set(on_hi)))
    kind = "line.MZ.fixed" if dim == 2 else "plane.MZ.fixed"
    # offsets relative to a lower contact: 0 and the height, exact wherever the data sit
    o = dn[0]
    base = exact_dot(Nn, ps.exact(o))
    cert = Certificate(kind, ps.n, ps.sha256(),
                       {"axis": axis, "height": float(H), "slopes": [float(b) for b in beta],
                        "origin": o, "offsets": [float(lo - base), float(hi - base)],
                        "contacts": list(contacts)},
                       {"upper": list(up), "lower": list(dn)})
    ver = verify(cert, ps)
    nrm = unit_float(Nn)
    point = mid_point(ps, Nn, lo, hi)
    name = f"MZ-{AXES[axis]}"
    msg = (f"{nit} exchange rounds, subset of {len(sub)} points; "
           f"LP dual basis {list(up)} / {list(dn)}")
    if dim == 2:
        dirv = (nrm[1], -nrm[0])
        if max(dirv, key=abs) < 0:
            dirv = (-dirv[0], -dirv[1])
        return LineResult(name, point, dirv, nrm, float(H), contacts, cert, ver,
                          AXES[axis], nit, msg)
    return point, nrm, float(H), contacts, cert, ver, nit, msg
