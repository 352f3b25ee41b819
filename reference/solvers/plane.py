"""Reference planes for flatness (ISO 12781-1:2011, ASME Y14.5.1M-1994 5.4.2).

* **LS**, least-squares reference plane (ISO 12781-1 3.3.1 LSPL): minimises the sum of
  squared orthogonal distances; through the centroid, normal to the eigenvector of the
  smallest eigenvalue of the scatter matrix of the centred points.
* **MZ**, minimum zone reference planes (3.3.2 MZPL): the two parallel planes of least
  perpendicular separation enclosing the points (the thinnest slab), exact.
* **MZ along an axis** (``direction="z"``): deviations measured along a given axis
  (heights ``z`` over ``x, y``): the LP ``min h`` s.t. ``c <= z_i - a x_i - b y_i <= c + h``.

Flatness (FLTt, peak-to-valley) relative to a reference is the width of the zone: for LS
``max r - min r`` of the signed orthogonal residuals.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import combinations

import numpy as np

from reference._errors import InvalidInputError
from reference.exact.numbers import sqrt_float
from reference.exact.points import PointSet, validate_points
from reference.solvers.flat import (exchange, extreme_indices, find_basis, mid_point_exact,
                                    point_claim, sample_normal_extremes, total_least_squares,
                                    unit_float, compensated_least_squares)
from reference.solvers.line import AXES, axis_of, fixed_result, require_distinct
from reference.verifier.certificate import Certificate, Verdict, Verification, verify


@dataclass(frozen=True)
class PlaneResult:
    """A reference plane (or the pair of zone planes) and the flatness relative to it.

    Attributes
    ----------
    method : str
        ``"LS"``, ``"MZ"`` (perpendicular widths) or ``"MZ-z"`` (``-x``, ``-y``:
        deviations along that axis).
    point : tuple of float
        A point on the reference plane (LS: the centroid; MZ: on the zone's mid-plane,
        nearest the centroid).
    normal : tuple of float
        Unit normal, its largest component positive.
    flatness : float
        Peak-to-valley width of the zone relative to this reference; for ``MZ-<axis>`` the
        zone's extent along that axis.
    contacts : tuple of int
        0-based indices of the points on the zone's boundary planes (MZ only).
    certificate, verification
        As for :class:`reference.LineResult` (``None`` for LS).
    measured_along : str or None
    nit : int
    message : str

    Examples
    --------
    Four corners of the unit square at height 0 and its centre at height 0.2.  The data are
    symmetric under ``x -> 1 - x`` and ``y -> 1 - y``, so the least-squares normal is the
    z axis through the centroid ``(0.5, 0.5, 0.04)``.  Any plane's residual at the centre
    minus the mean of its residuals at the corners is ``0.2 n_z``, and tilting spreads the
    corners by more than it gains, so the minimum zone is ``z = 0`` and ``z = 0.2``:

    >>> import reference
    >>> pts = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0], [0.5, 0.5, 0.2]]
    >>> ls = reference.least_squares_plane(pts)
    >>> ls.point, ls.normal, ls.flatness
    ((0.5, 0.5, 0.04), (0.0, 0.0, 1.0), 0.2)
    >>> mz = reference.minimum_zone_plane(pts)
    >>> mz.flatness, mz.contacts, mz.verdict.value
    (0.2, (0, 1, 2, 3, 4), 'certified')
    """

    method: str
    point: tuple[float, float, float]
    normal: tuple[float, float, float]
    flatness: float
    contacts: tuple[int, ...] = ()
    certificate: Certificate | None = None
    verification: Verification | None = None
    measured_along: str | None = None
    nit: int = 0
    message: str = ""

    @property
    def form_error(self) -> float:
        """Alias of :attr:`flatness` (the same name for every feature).

        Examples
        --------
        >>> import reference
        >>> r = reference.least_squares_plane([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 1]])
        >>> r.form_error == r.flatness
        True
        """
        return self.flatness

    @property
    def verdict(self) -> Verdict | None:
        """The verifier's verdict on :attr:`certificate`, ``None`` for LS.

        Examples
        --------
        >>> import reference
        >>> pts = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0], [0.5, 0.5, 0.2]]
        >>> reference.least_squares_plane(pts).verdict is None
        True
        >>> reference.minimum_zone_plane(pts).verdict
        <Verdict.CERTIFIED: 'certified'>
        """
        return None if self.verification is None else self.verification.verdict

    @property
    def certified(self) -> bool:
        """``True`` only when a certificate exists and :func:`reference.verify` proved it.

        Examples
        --------
        >>> import reference
        >>> pts = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0], [0.5, 0.5, 0.2]]
        >>> reference.least_squares_plane(pts).certified
        False
        >>> reference.minimum_zone_plane(pts).certified
        True
        """
        return self.verification is not None and self.verification.certified


# ------------------------------------------------------------------------ validation

def _spread_triple(ps: PointSet, cols, name: str, what: str):
    """Three points whose projection onto the coordinates ``cols`` is exactly not
    collinear (2 coordinates: a triangle; 3: a plane), or raise InvalidInputError."""
    vals = ps.values

    def ex(i):
        p = ps.exact(i)
        return [p[j] for j in cols]

    def area(a, b, c):
        u = [b[j] - a[j] for j in range(len(cols))]
        w = [c[j] - a[j] for j in range(len(cols))]
        if len(cols) == 2:
            return [u[0] * w[1] - u[1] * w[0]]
        return [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]]

    # cheap path: the column extremes (and point 0) almost always contain a triangle
    ext = extreme_indices(ps)
    few = list(dict.fromkeys([0] + [ext[2 * j + k] for j in cols for k in (0, 1)]))
    P = {i: ex(i) for i in few}
    for a, b, c in combinations(few, 3):
        if any(area(P[a], P[b], P[c])):
            return [a, b, c]
    v = vals[:, cols]
    i0 = 0
    d = v - v[i0]
    i1 = int(np.argmax(np.einsum("ij,ij->i", d, d)))
    A, B = ex(i0), ex(i1)
    if A == B:  # the float-farthest point coincides exactly: look for any other
        i1 = next((i for i in range(ps.n) if ex(i) != A), None)
        if i1 is None:
            raise InvalidInputError(f"{name}: all {ps.n} points coincide{what}; a plane needs "
                                    "3 points that are not collinear")
        B = ex(i1)
    for i in range(ps.n):  # rare: exact scan
        if any(area(A, B, ex(i))):
            return [i0, i1, i]
    raise InvalidInputError(f"{name}: all {ps.n} points are collinear{what}; a plane needs "
                            "3 points that are not collinear")


def _plane_points(points, name="points") -> tuple[PointSet, list[int]]:
    ps = validate_points(points, dim=3, min_points=3, name=name)
    require_distinct(ps, 3, name)
    tri = _spread_triple(ps, [0, 1, 2], name, "")
    return ps, tri


def _initial_subset(ps: PointSet, extra) -> list[int]:
    return list(dict.fromkeys(list(extra) + extreme_indices(ps) + sample_normal_extremes(ps)))


# ---------------------------------------------------------------------------------- LS

def least_squares_plane(points) -> PlaneResult:
    """Least-squares (Gaussian, orthogonal) reference plane of 3-D points.

    Minimises ``sum_i d(p_i, P)^2`` (ISO 12781-1 3.3.1; ISO 10360-6 Gaussian plane): the
    plane through the centroid normal to the eigenvector of the smallest eigenvalue of the
    scatter matrix of the centred points, computed in extended precision
    (:func:`reference.solvers.flat.total_least_squares`), or for large data in float64 with
    compensated passes (:func:`reference.solvers.flat.compensated_least_squares`).

    Parameters
    ----------
    points : array_like, shape (n, 3), or PointSet
        At least 3 points, not all collinear.

    Returns
    -------
    PlaneResult
        ``flatness = max r - min r`` of the signed residuals along ``normal``.

    Examples
    --------
    >>> res = least_squares_plane([[0, 0, 0.1], [1, 0, -0.1], [0, 1, -0.1], [1, 1, 0.1]])
    >>> res.point, res.normal, round(res.flatness, 15)
    ((0.5, 0.5, 0.0), (0.0, 0.0, 1.0), 0.2)
    """
    ps, _ = _plane_points(points)
    fast = compensated_least_squares(ps, 1)
    if fast is not None:
        c, V, (r_hi, r_lo, _) = fast
        nrm = V[:, 2]
        if nrm[int(np.argmax(np.abs(nrm)))] < 0:
            nrm = -nrm
        return PlaneResult("LS", tuple(float(t) for t in c), tuple(float(x) for x in nrm),
                           r_hi - r_lo, message="orthogonal least squares (compensated "
                                                "float64 frame and residuals)")
    c, Y, V, _ = total_least_squares(ps)
    nrm = V[:, 2]
    k = int(np.argmax(np.abs(nrm.astype(np.float64))))
    if nrm[k] < 0:
        nrm = -nrm
    r = Y @ nrm
    return PlaneResult("LS", c, tuple(float(x) for x in nrm), float(r.max() - r.min()),
                       message="orthogonal least squares (extended-precision scatter matrix)")


# ---------------------------------------------------------------------------------- MZ

def minimum_zone_plane(points, *, direction: str | None = None) -> PlaneResult:
    """Minimum-zone reference planes of 3-D points (flatness), exact and certified.

    ``direction=None`` (ISO 12781 MZPL): the slab of least perpendicular width holding
    every point.  Its normal is that of a hull facet (facet-vertex contact) or the cross
    product of two hull edges (edge-edge); see :mod:`reference.verifier.flat_geometry` for the proof that
    these candidates contain the optimum.  Solved by exchange on a subset ``S`` (all
    candidates of ``S`` enumerated exactly, one float pass over all points per round) and
    certified by :func:`reference.verify` (kind ``plane.MZ``): all points in the slab
    (exact) and every candidate normal of ``S`` no thinner (exact), a global lower bound by
    monotonicity.

    ``direction="z"`` (or ``"x"``, ``"y"``): deviations along that axis, e.g. heights ``z``
    over ``(x, y)``: ``min h`` s.t. ``c <= z_i - a x_i - b y_i <= c + h`` (an LP),
    certified by its exact dual multipliers (kind ``plane.MZ.fixed``): 4 contacts, e.g. 3
    on one plane whose ``(x, y)`` triangle contains the ``(x, y)`` of the 4th on the other,
    or 2 + 2 with crossing segments.

    Parameters
    ----------
    points : array_like, shape (n, 3), or PointSet
        At least 3 points, not all collinear (with ``direction``: their projections along
        it not all collinear).
    direction : {None, "x", "y", "z"}

    Returns
    -------
    PlaneResult

    Examples
    --------
    >>> pts = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0], [0.5, 0.5, 0.25]]
    >>> res = minimum_zone_plane(pts)
    >>> res.flatness, res.contacts, res.verdict.value
    (0.25, (0, 1, 2, 3, 4), 'certified')
    >>> minimum_zone_plane(pts, direction="z").flatness
    0.25
    """
    ps, tri = _plane_points(points)
    if direction is None:
        return _mz_perpendicular(ps, tri)
    axis = axis_of(direction, 3)
    oth = [j for j in range(3) if j != axis]
    tri2 = _spread_triple(ps, oth, "points",
                          f" when projected along {AXES[axis]} (heights over a line do not "
                          "define a plane)")
    sol, sub, on_lo, on_hi, nit, info = exchange(ps, _initial_subset(ps, tri + tri2), axis=axis)
    row, N, lo, hi, ilo, ihi = sol
    basis = find_basis(ps, axis, on_lo, on_hi, prefer=sub)
    point, nrm, h, contacts, cert, ver, nit, msg = fixed_result(
        ps, axis, basis, on_lo, on_hi, N, lo, hi, nit, sub)
    return PlaneResult(f"MZ-{AXES[axis]}", point, nrm, h, contacts, cert, ver, AXES[axis],
                       nit, msg)


def _mz_perpendicular(ps: PointSet, tri, *, full_enumeration: bool = False) -> PlaneResult:
    sol, sub, on_lo, on_hi, nit, info = exchange(ps, _initial_subset(ps, tri),
                                                 full_enumeration=full_enumeration)
    row, N, lo, hi, ilo, ihi = sol
    nn = sum(c * c for c in N)
    W2 = (hi - lo) ** 2 / nn
    w = sqrt_float(W2)
    nrm = unit_float(N)
    P = mid_point_exact(ps, N, lo, hi)
    point = tuple(float(c) for c in P)
    contacts = tuple(sorted(set(on_lo) | set(on_hi)))
    cert = Certificate("plane.MZ", ps.n, ps.sha256(),
                       {"width": w, "normal": list(nrm), **point_claim(ps, P, ilo),
                        "contacts": list(contacts)},
                       {"normal_from": list(row), "low": ilo, "high": ihi,
                        "subset": sorted(sub)})
    ver = verify(cert, ps)
    if not ver.certified and not full_enumeration and info.get("converged", True):
        # the solver ranks the subset's candidates from its float hull (qhull); should that
        # have missed the subset's optimum, redo the exchange enumerating every candidate
        return _mz_perpendicular(ps, sorted(set(tri) | set(sub)), full_enumeration=True)
    return PlaneResult("MZ", point, nrm, w, contacts, cert, ver, None, nit,
                       f"{nit} exchange rounds, essential subset of {len(sub)} points")
