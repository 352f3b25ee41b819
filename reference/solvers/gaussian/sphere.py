"""The least-squares (Gaussian) sphere (ISO 10360-6 / NIST Algorithm Testing System)."""

from __future__ import annotations

import math

import numpy as np

from reference._errors import InvalidInputError
from reference.solvers.gaussian.common import Local, prepare
from reference.solvers.gaussian.gn import OnAxis, fit, subsample
from reference.solvers.passes import _kernels3d
from reference.solvers.results3d import SphereResult


_PAIRS = [(i, j) for i in range(4) for j in range(i, 4)]


class SphereModel:
    """State ``(c, R)``; residuals ``e_i = |y_i - c| - R``, whose negated Jacobian in
    ``(c, R)`` is ``(u_i, 1)`` with ``u_i = (y_i - c) / |y_i - c|``.  The kernel reports
    ``(max d, -min d)``."""

    k = 4

    @staticmethod
    def setup(state):
        return state

    @staticmethod
    def kernel(Y, ctx, ws, m, jac=True):
        c, R = ctx
        W, J, d = ws.Q[:, :m], ws.J[:, :m], ws.t[:m]
        np.subtract(Y, np.asarray(c, dtype=Y.dtype)[:, None], out=W)
        np.multiply(W[0], W[0], out=d)
        for j in (1, 2):
            np.multiply(W[j], W[j], out=J[0])
            d += J[0]
        np.sqrt(d, out=d)
        lo = d.min()
        if not lo > 0:
            raise OnAxis()
        if jac:
            np.divide(W, d, out=J[:3])
        np.subtract(d, Y.dtype.type(R), out=ws.e[:m])
        return (d.max(), -lo)

    @staticmethod
    def fused(yt, state, jac=True):
        """:func:`~reference.solvers.gaussian.gn.normal_equations` in one compiled pass
        (:func:`reference.solvers._kernels3d.sphere_normal_eq`, sums in blocks), or ``None``
        for data too small for the compiled kernels or without numba."""
        k = _kernels3d(yt.shape[1]) if yt.dtype == np.float64 else None
        if k is None:
            return None
        c, R = state
        acc, d2max, d2min = k.sphere_normal_eq(yt, float(c[0]), float(c[1]), float(c[2]),
                                               float(R), jac)
        if not d2min > 0:
            raise OnAxis()
        ext = np.array([math.sqrt(d2max), -math.sqrt(d2min)])
        if not jac:
            return None, None, float(acc[14]), ext
        A = np.empty((4, 4))
        for t, (i, j) in enumerate(_PAIRS):
            A[i, j] = A[j, i] = acc[t]
        return A, acc[10:14].copy(), float(acc[14]), ext

    @staticmethod
    def size(d, ext):
        return float(np.max(np.abs(d)))

    @staticmethod
    def step(state, d):
        return state[0] + d[:3], state[1] + float(d[3])

    @staticmethod
    def distance(s1, s2):
        return float(np.max(np.abs(s1[0] - s2[0]))) + abs(s1[1] - s2[1])


def algebraic_sphere(y) -> np.ndarray:
    """Centre of the algebraic sphere of local coordinates ``y`` (rows of points): the
    linear least-squares solution of ``2 y_i . c + k = |y_i|^2`` (a start value only)."""
    y = np.asarray(y, dtype=np.float64)
    A = np.column_stack([2 * y, np.ones(y.shape[0])])
    sol = np.linalg.lstsq(A, (y * y).sum(axis=1), rcond=None)[0]
    return sol[:3]


def fit_sphere_local(lo: Local, max_iter: int = 100):
    """``(centre, radius, (max d, -min d), nit, converged)`` of the LS sphere of ``lo``
    (local units): the algebraic sphere of the :func:`~reference.solvers.gaussian.gn.subsample`
    is the start, :func:`~reference.solvers.gaussian.gn.fit` iterates."""
    idx = subsample(lo.ps.n)
    y = lo.y if idx is None else lo.y[idx]
    c0 = algebraic_sphere(y)
    w = np.asarray(y, dtype=np.float64) - c0
    start = (c0, float(np.sqrt((w * w).sum(axis=1)).mean()))
    try:
        (c, R), _, ext, nit, ok = fit(SphereModel, lo.yt, [start], max_iter=max_iter)
    except OnAxis:
        raise InvalidInputError("points: a data point coincides with the sphere centre; "
                                "the least-squares sphere is not determined") from None
    return c, R, ext, nit, ok


def least_squares_sphere(points, *, max_iter: int = 100) -> SphereResult:
    """Gaussian least-squares sphere (ISO 10360-6 / NIST: orthogonal distances).

    Minimises ``sum_i (|p_i - c| - R)^2`` over the centre ``c`` and radius ``R``.  The data
    are centred on their centroid and scaled by a power of two near their RMS size (exact),
    the algebraic sphere (``2 p.c + k = |p|^2``, linear) of a subsample of at most 2000
    points is the start, and Gauss-Newton in ``(c, R)`` (chunked normal equations, one pass
    per iteration, damped only after a step that raised the sum of squares;
    :mod:`reference.solvers.gaussian.gn`) refines it, on the subsample first and then on
    all points, to a stationary point of the sum of squares.

    Parameters
    ----------
    points : array_like, shape (n, 3), or PointSet
        At least 4 points, not all on one plane.
    max_iter : int
        Iterations at most.

    Returns
    -------
    SphereResult
        ``method="LS"``, ``radius`` the fitted ``R``, ``r_inner`` / ``r_outer`` the least
        and greatest ``|p_i - c|``, ``form = r_outer - r_inner`` (sphericity about the LS
        centre).  No certificate (the LS fit is checked against NIST instead).

    Raises
    ------
    InvalidInputError
        Fewer than 4 points, coincident, collinear or coplanar points.

    Examples
    --------
    The six points at distance 2 from ``(1, 2, 3)`` along the axes:

    >>> r = least_squares_sphere([[3, 2, 3], [-1, 2, 3], [1, 4, 3], [1, 0, 3], [1, 2, 5],
    ...                           [1, 2, 1]])
    >>> [round(t, 12) + 0.0 for t in r.center], round(r.radius, 12), round(r.form, 12)
    ([1.0, 2.0, 3.0], 2.0, 0.0)
    """
    lo = prepare(points, min_points=4, element="sphere", extended=False)
    c, R, ext, nit, ok = fit_sphere_local(lo, max_iter)
    center = lo.to_global(c)
    r_out, r_in = float(ext[0]) * lo.scale, -float(ext[1]) * lo.scale
    return SphereResult("LS", center, R * lo.scale, r_in, r_out, r_out - r_in, nit=nit,
                        message="converged" if ok else
                        f"not converged after {max_iter} iterations")
