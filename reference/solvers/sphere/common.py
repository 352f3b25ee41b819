"""Validation and start values shared by the sphere solvers."""

from __future__ import annotations

from fractions import Fraction

import numpy as np

from reference._errors import InvalidInputError
from reference.exact.points import PointSet, validate_points


def sphere_points(points, name: str, min_distinct: int) -> PointSet:
    """Validate ``(n, 3)`` points with at least ``min_distinct`` distinct ones."""
    ps = validate_points(points, dim=3, min_points=1, name=name)
    # the first few rows usually hold enough distinct points: count all only when not
    for rows in dict.fromkeys((min(ps.n, 256), ps.n)):
        k = np.unique(ps.values[:rows], axis=0).shape[0] if ps.exact_floats else len(
            {ps.exact(i) for i in range(rows)})
        if k >= min_distinct:
            break
    if k < min_distinct:
        raise InvalidInputError(
            f"{name}: a sphere needs at least {min_distinct} distinct points; got {k} distinct "
            f"among {ps.n}")
    return ps


def _exact_det(ps: PointSet, i, j, k, m) -> Fraction:
    p = [ps.exact(t) for t in (i, j, k, m)]
    a, b, c = ([p[r][d] - p[0][d] for d in range(3)] for r in (1, 2, 3))
    return (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
            + a[2] * (b[0] * c[1] - b[1] * c[0]))


def _likely_tetrahedron(v):
    """Float search for the likeliest tetrahedron among the rows of ``v`` (farthest point
    from the centroid, the farthest from it, the farthest from their line, the farthest
    from their plane)."""
    c = v.mean(axis=0)
    i = int(np.argmax(((v - c) ** 2).sum(axis=1)))
    j = int(np.argmax(((v - v[i]) ** 2).sum(axis=1)))
    d = v[j] - v[i]
    k = int(np.argmax((np.cross(v - v[i], d) ** 2).sum(axis=1)))
    nrm = np.cross(v[k] - v[i], d)
    m = int(np.argmax(np.abs((v - v[i]) @ nrm)))
    return i, j, k, m


def raise_if_coplanar(ps: PointSet, name: str, hint=None) -> None:
    """Raise unless four of the points are affinely independent, decided exactly.

    The likeliest tetrahedron of the few points ``hint`` (indices), then of all points,
    by a float search (:func:`_likely_tetrahedron`), then an exact determinant; only when
    both are zero, an exact scan of every point."""
    def tries():
        if hint is not None:
            sel = [int(t) for t in hint]
            yield [sel[q] for q in _likely_tetrahedron(ps.values[sel])]
        yield _likely_tetrahedron(ps.values)

    for t in tries():
        if len(set(t)) == 4 and _exact_det(ps, *t) != 0:
            return
    pts = [ps.exact(t) for t in range(ps.n)]
    base = [0]
    for t in range(1, ps.n):
        cand = base + [t]
        if len(cand) == 2 and pts[t] != pts[0]:
            base = cand
        elif len(cand) == 3:
            a = [pts[base[1]][q] - pts[0][q] for q in range(3)]
            b = [pts[t][q] - pts[0][q] for q in range(3)]
            if (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                    a[0] * b[1] - a[1] * b[0]) != (0, 0, 0):
                base = cand
        elif len(cand) == 4 and _exact_det(ps, *cand) != 0:
            return
    raise InvalidInputError(f"{name}: all {ps.n} points are coplanar (exactly, as given); "
                            "no finite sphere is determined by them")


def algebraic_centre(v: np.ndarray, sample: int | None = None) -> np.ndarray:
    """The algebraic (Kasa) sphere centre: least squares of ``|p|^2 = 2 c.p + k`` on the
    centred, scaled points (every ``ceil(n / sample)``-th one when ``sample`` is given);
    only a start value (the centroid if the fit is singular)."""
    if sample is not None and v.shape[0] > sample:
        v = v[:: -(-v.shape[0] // sample)]
    o = v.mean(axis=0)
    q = v - o
    s = float(np.sqrt((q * q).sum(axis=1).mean())) or 1.0
    q = q / s
    A = np.column_stack([2 * q, np.ones(len(q))])
    b = (q * q).sum(axis=1)
    sol, *_ = np.linalg.lstsq(A, b, rcond=None)
    c = o + s * sol[:3]
    return c if np.all(np.isfinite(c)) else o
