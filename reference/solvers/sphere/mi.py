"""The maximum inscribed sphere (the largest ball empty of points, its centre in the convex
hull) with a certificate ``sphere.MI``.

Start: the largest Delaunay circumsphere (scipy) whose centre is inside the hull (qhull),
solved exactly from its four points.  The certificate lists the hull's triangles, the
contacts and a subset ``S``: the contacts plus, greedily, a vertex of every hull triangle
not yet inside one ball ``B(s, r)``.  While the verifier names a centre in the hull where
``S`` leaves a larger empty ball, the data point nearest to it joins ``S`` (or, when no
data point is near enough, that centre is a better answer and becomes the claim).
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np

from reference._errors import InvalidInputError
from reference.exact.numbers import exact_number, exact_text, float_down, sqrt_bounds, sqrt_float
from reference.solvers.results3d import SphereResult
from reference.solvers.sphere.common import algebraic_centre, raise_if_coplanar, sphere_points
from reference.verifier.certificate import Certificate, Verdict, verify
from reference.verifier.circle import distinct_indices, slack_of
from reference.verifier.sphere import MAX_MI_SUBSET
from reference.verifier.sphere_geometry import exact_candidate3, extent3, extremes3
from reference.verifier.sphere_hull import MAX_HULL_WORK


def _hull(q):
    from scipy.spatial import ConvexHull
    h = ConvexHull(q)
    t = h.simplices.astype(np.intp)
    nrm = np.cross(q[t[:, 1]] - q[t[:, 0]], q[t[:, 2]] - q[t[:, 0]])
    flip = np.einsum("ij,ij->i", nrm, h.equations[:, :3]) < 0  # orient outward
    t[flip] = t[flip][:, [0, 2, 1]]
    return t.tolist(), h.equations


def _delaunay_start(q, eqs):
    """The four points of the largest Delaunay circumsphere centred inside the hull
    (``eqs``: its facets' outward planes), or ``None``: the circumcentres by decreasing
    radius, tested against every facet a chunk at a time (rows x facets <= 4e6) until one
    is inside."""
    from scipy.spatial import Delaunay
    t = Delaunay(q).simplices
    a = q[t[:, 0]]
    M = np.stack([q[t[:, k]] - a for k in (1, 2, 3)], axis=1)
    rhs = 0.5 * (M ** 2).sum(axis=2)
    ok = np.abs(np.linalg.det(M)) > 1e-12
    x = np.full((len(t), 3), np.nan)
    x[ok] = np.linalg.solve(M[ok], rhs[ok][..., None])[..., 0]
    c = a + x
    # a centre inside the hull is inside the bounding box (slivers' centres far outside
    # are dropped before the test against every facet)
    with np.errstate(invalid="ignore"):
        ok &= np.all((c >= q.min(axis=0)) & (c <= q.max(axis=0)), axis=1)
    order = np.flatnonzero(ok)
    order = order[np.argsort(-(x[order] ** 2).sum(axis=1), kind="stable")]
    chunk = max(16, 4_000_000 // max(len(eqs), 1))
    for i in range(0, len(order), chunk):
        ids = order[i:i + chunk]
        inside = np.all(c[ids] @ eqs[:, :3].T + eqs[:, 3] < -1e-9, axis=1)
        if np.any(inside):
            return [int(k) for k in t[ids[int(np.argmax(inside))]]]
    return None


def _cover(v, tris, sub, r):
    """Add a vertex of every hull triangle not inside one ball ``B(s, r)`` of ``sub``
    (in order: a vertex added covers the later triangles it can; the triangles the first
    ``sub`` covers are found at once)."""
    sub = list(sub)
    if len(sub) > MAX_MI_SUBSET:  # the verifier takes no more (and near would be n x s)
        return sub
    r2 = r * r * (1 - 1e-9)
    T = np.asarray(tris, dtype=np.intp).reshape(-1, 3)
    near = ((v[:, None, :] - v[sub][None, :, :]) ** 2).sum(axis=2) <= r2 if len(T) else None
    open_ = [] if near is None else np.flatnonzero(
        ~np.any(near[T[:, 0]] & near[T[:, 1]] & near[T[:, 2]], axis=1))
    for f in open_:
        tri = T[f]
        P = v[tri]
        S = v[sub]
        d2 = ((P[:, None, :] - S[None, :, :]) ** 2).sum(axis=2)
        if not np.any(np.all(d2 <= r2, axis=0)):
            sub.append(int(tri[0]))
    return sub


def maximum_inscribed_sphere(points, *, certify: bool = True) -> SphereResult:
    """The maximum inscribed sphere (ISO 12181-1-style MIC for a sphere): the largest ball
    containing no point in its interior, its centre constrained to the convex hull of the
    points, with a certificate proved by :func:`reference.verify` (docs/spheres.md).

    Parameters
    ----------
    points : array_like, shape (n, 3), or PointSet
        At least five distinct points, not coplanar, that surround their algebraic
        (Kasa) centre: it must lie strictly inside their convex hull.
    certify : bool
        Check the certificate (``verification``) before returning.

    Returns
    -------
    SphereResult
        ``method="MI"``, ``radius`` (rounded down), ``center`` (nearest floats of
        ``center_exact``), ``r_outer`` the largest distance to a point, ``form = r_outer -
        radius``, ``contacts_inner`` (the points on the sphere), the certificate
        ``sphere.MI`` (claim ``center``, ``radius``; witness ``hull`` (outward triangles),
        ``subset``, ``contacts``) and its verification.

    Raises
    ------
    reference.InvalidInputError
        Wrong shape, non-finite values, too few distinct points, coplanar points, or points
        that do not surround their centre (a cap: the inscribed sphere is not defined by
        them).

    Examples
    --------
    >>> import reference
    >>> pts = [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -2]]
    >>> r = reference.maximum_inscribed_sphere(pts)
    >>> r.center, r.radius, r.verdict.value
    ((0.0, 0.0, -0.75), 1.25, 'certified')
    """
    ps = sphere_points(points, "points", 5)
    raise_if_coplanar(ps, "points")
    v = ps.values
    o = v.mean(axis=0)
    scale = float(np.abs(v - o).max())
    q = (v - o) / scale
    tris, eqs = _hull(q)
    if len(tris) * ps.n > MAX_HULL_WORK:
        raise InvalidInputError(
            f"points: the convex hull has {len(tris)} facets; checking it against the "
            f"{ps.n} points takes {len(tris) * ps.n:.3g} facet-point tests, more than the "
            f"verifier's limit {MAX_HULL_WORK:.3g} (docs/spheres.md): the maximum inscribed "
            "sphere is not evaluated for so many points on the hull")
    c0 = (algebraic_centre(v) - o) / scale
    if not np.all(eqs[:, :3] @ c0 + eqs[:, 3] < -1e-9):
        raise InvalidInputError(
            "points: the points do not surround their fitted centre (it is not strictly "
            "inside their convex hull, as for a cap); the maximum inscribed sphere is not "
            "defined by them")
    # points on one sphere to within 1e-9 of its radius: every Delaunay circumsphere is
    # that sphere, and qhull takes minutes on such data (8.5 s at 8,000 points); the MI
    # centre is then the sphere's, and the algebraic centre the start
    d = np.sqrt(((q - c0) ** 2).sum(axis=1))
    tet = None if d.max() - d.min() <= 1e-9 * d.mean() else _delaunay_start(q, eqs)
    # the circumcentre of the start tetrahedron, exactly (only its four points are needed)
    C = None if tet is None else exact_candidate3([ps.exact(i) for i in tet],
                                                  [0, 1, 0, 2, 0, 3])
    if C is None:
        C = tuple(Fraction(float(t)) for t in algebraic_centre(v))
    D = extent3(ps)
    sub = None
    ver = cert = None
    for nit in range(1, 60):
        ext = extremes3(ps, C, max_exact=ps.n)
        r = sqrt_bounds(ext.min_d2)[0]
        ext = extremes3(ps, C, slack_of(D, float(r)), max_exact=ps.n)
        if sub is None:
            sub = _cover(v, tris, distinct_indices(ps, set(ext.inner)), float(r))
        sub = distinct_indices(ps, set(sub) | set(ext.inner))
        cert = Certificate("sphere.MI", ps.n, ps.sha256(),
                           {"center": [exact_text(t) for t in C], "radius": exact_text(r)},
                           {"hull": tris, "subset": sub, "contacts": list(ext.inner)})
        if not certify:
            break
        ver = verify(cert, ps)
        X = ver.details.get("blocking_centre")
        if ver.certified or X is None or len(sub) > MAX_MI_SUBSET:
            break
        X = tuple(exact_number(t, "x") for t in X)
        if ver.verdict is Verdict.REFUTED:
            C = X  # a larger empty ball centred in the hull: move there
            continue
        xf = np.array([float(t) for t in X])
        sub = sub + [int(np.argmin(((v - xf) ** 2).sum(axis=1)))]
    radius = float_down(r)
    ro = sqrt_float(ext.max_d2)
    return SphereResult("MI", tuple(float(t) for t in C), radius, radius, ro, ro - radius,
                        contacts_outer=tuple(ext.outer), contacts_inner=tuple(ext.inner),
                        certificate=cert, verification=ver, center_exact=tuple(C), nit=nit,
                        message=f"Delaunay start, subset of {len(sub)} points")
