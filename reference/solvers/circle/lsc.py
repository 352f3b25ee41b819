"""The least-squares reference circle (LSCI, ISO 12181-1:2011 3.3.1), geometric fit.

Gauss-Newton in float64 to its fixed point, then, on short arcs (where the float64 rounding
of the residuals, amplified by the ill-conditioned normal equations, would leave the centre
up to 1e-12 of the size from the least-squares circle of the given points), a few
Gauss-Newton steps whose residuals ``d_i - R`` are computed with error-free transformations
(:func:`_compensated_step`): the fixed point of Gauss-Newton is set by the accuracy of the
residuals, not of the Jacobian.
"""

from __future__ import annotations

import math

import numpy as np

from reference._errors import InvalidInputError
from reference.exact.numbers import U
from reference.exact.passes import radial_outside
from reference.solvers._compensated import circle_residual_sums
from reference.solvers.circle.common import circle_points, CircleResult, ULP_SLACK
from reference.solvers.passes import gn_sums, radial_stats

#: compensated refinement when the float64 floor of the centre, ``n / lambda_min(J^T J)``
#: in units of ``u R``, exceeds this (1e-13 R; evenly spread points: full circles 2, half
#: circles 11, 90-degree arcs 130, 45-degree arcs 2000, 20-degree arcs 5e4)
REFINE_FLOOR = 1024.0
#: compensated Gauss-Newton steps at most (one normally suffices: the rate of Gauss-Newton
#: is about form / radius; the next shows the step at the rounding level)
REFINE_STEPS = 4


def _compensated_step(v, cx, cy, r0):
    """One Gauss-Newton step of the LS circle from ``(cx, cy)`` with accurate residuals.

    ``p_i - c`` as exact two-float sums (TwoSum), scaled by a power of two ``sigma`` near
    ``1 / r0`` (exact), then ``d_i^2 - r0^2`` from TwoProduct and TwoSum terms (Ogita, Rump
    & Oishi 2005) and ``r_i = d_i - r0 = (d_i^2 - r0^2) / (d_i + r0)``: correct to a few
    ``u |r_i|`` plus ``u^2 r0``, where float64 ``|p_i - c| - r0`` is only within ``u r0``
    (one pass: :func:`reference.solvers._compensated.circle_residual_sums`, compiled for
    large inputs).  The variable-projection step (``R`` = the mean of ``d_i``) uses the
    float Jacobian ``u_i - mean u``, ``u_i = (p_i - c) / d_i``:
    ``(J^T J) s = sum_i (u_i - mean u) r_i``.

    Returns ``(step, R, jtj)`` (``R`` the mean distance about ``(cx, cy)``, as accurate),
    or ``None`` if a point is at the centre or the normal equations are singular.
    """
    n = v.shape[0]
    sig = 2.0 ** -math.frexp(r0)[1]
    acc, ok = circle_residual_sums(v, cx, cy, sig, r0)
    if not ok:
        return None
    sr, sux, suy, sxr, syr, uxx, uxy, uyy = acc
    rbar = sr / n
    step, jtj = _vp_step(n, (sux, suy, uxx, uxy, uyy), sxr - rbar * sux, syr - rbar * suy)
    if step is None or not math.isfinite(rbar):
        return None
    return step / sig, r0 + rbar / sig, jtj


def _vp_step(n, u_sums, gx, gy):
    """The variable-projection Gauss-Newton step ``(J^T J)^-1 g`` and ``J^T J`` from the
    sums ``(sum ux, sum uy, sum ux^2, sum ux uy, sum uy^2)`` (``J_i = u_i - mean u``) and
    the gradient ``g = (gx, gy)``; the step is ``None`` when it is not finite."""
    sux, suy, uxx, uxy, uyy = u_sums
    jtj = np.array([[uxx - sux * sux / n, uxy - sux * suy / n],
                    [uxy - sux * suy / n, uyy - suy * suy / n]])
    try:
        step = np.linalg.solve(jtj, np.array([gx, gy]))
    except np.linalg.LinAlgError:
        return None, jtj
    return (step if np.all(np.isfinite(step)) else None), jtj


# ---------------------------------------------------------------------------------- LSC

def _floor(jtj, n):
    """``n / lambda_min(J^T J)``: the float64 floor of the centre in units of ``u R``.  The
    float gradient ``sum (p_i - c) - R sum u_i`` is a difference of sums of size ``n R``,
    so it is resolved to about ``u n R``, and the step divides it by ``lambda_min``."""
    lam = float(np.linalg.eigvalsh(jtj)[0])
    return n / lam if lam > 0 else math.inf


def _refine(v, c, r0):
    """Compensated Gauss-Newton steps (:func:`_compensated_step`) from the float64 fixed
    point ``c``: until the step is at the rounding level of the centre (``4 u (|c| + R)``)
    or stops shrinking, at most ``REFINE_STEPS``.  Returns ``(R, c)``, ``R`` the accurate
    mean distance about the returned centre (``None`` if a step failed: ``c`` unchanged)."""
    last, radius = math.inf, None
    for _ in range(REFINE_STEPS):
        got = _compensated_step(v, float(c[0]), float(c[1]), r0)
        if got is None:
            return None, c
        step, radius, _ = got
        size = float(np.max(np.abs(step)))
        if size <= 4 * U * (abs(c[0]) + abs(c[1]) + radius) or size >= 0.5 * last:
            break
        c = c + step
        r0 = radius
        last = size
        radius = None
    if radius is None:  # the mean distance about the last centre
        got = _compensated_step(v, float(c[0]), float(c[1]), r0)
        radius = None if got is None else got[1]
    return radius, c


def least_squares_circle(points, *, max_iter: int = 50) -> CircleResult:
    """Gaussian least-squares reference circle (LSCI, ISO 12181-1 3.3.1).

    Minimises the sum of squared radial deviations ``sum_i (|p_i - c| - R)^2`` over centre
    ``c`` and radius ``R`` (a geometric fit, as ISO 10360-6 and NIST's Algorithm Testing
    System define it).  Gauss-Newton on centred, scaled coordinates with
    ``J_i = [-(x_i - a)/d_i, -(y_i - b)/d_i, -1]``; the algebraic Kasa fit is only the start.
    When the normal equations are ill-conditioned (short arcs: the float64 floor of the
    centre ``u R n / lambda_min(J^T J)`` above ``REFINE_FLOOR u R``), up to
    ``REFINE_STEPS`` further steps use residuals computed with error-free transformations
    (TwoSum, TwoProduct; :func:`_compensated_step`), which takes the centre from within
    ``~1e-12`` of the size (20-degree arcs) to the rounding level of its coordinates.

    Parameters
    ----------
    points : array_like, shape (n, 2)
        At least 3 distinct, non-collinear points.
    max_iter : int
        Gauss-Newton iterations at most.

    Returns
    -------
    CircleResult
        ``radius`` is the fitted R; ``ront`` is ``max d_i - min d_i`` about the centre.
        No certificate: the LSC is checked against NIST's reference fits instead.

    Examples
    --------
    >>> import reference
    >>> r = reference.least_squares_circle([[1, 0], [0, 1], [-1, 0], [0, -1]])
    >>> [round(float(t), 12) + 0.0 for t in r.center], round(r.radius, 12)
    ([0.0, 0.0], 1.0)
    """
    pr = circle_points(points, certify=False)
    v = pr.v
    n = v.shape[0]
    c = np.array(pr.kasa)
    nit = 0
    ok = False
    last = math.inf
    for nit in range(1, max_iter + 1):
        # variable projection: R(c) = mean d_i; residual d_i - R has Jacobian -(u_i - mean u)
        # so J^T J = sum u u^T - n ubar ubar^T and -J^T r = sum (d_i u_i) - R sum u_i, with
        # d_i u_i = p_i - c.  Everything is a difference from the current centre.
        sums = gn_sums(v, c[0], c[1])
        if sums is None:
            raise InvalidInputError("points: a data point coincides with the circle centre; "
                                    "the least-squares circle is not determined")
        sdx, sdy, sd, sux, suy, uxx, uxy, uyy = sums
        R = sd / n
        step, jtj = _vp_step(n, (sux, suy, uxx, uxy, uyy), sdx - R * sux, sdy - R * suy)
        if step is None:
            raise InvalidInputError("points: the least-squares circle is not determined "
                                    "(singular normal equations)")
        c = c + step
        size = float(np.max(np.abs(step)))
        if (size <= 1e-13 * pr.scale or (size <= 1e-9 * pr.scale and size >= 0.5 * last)
                or (math.isfinite(last) and size < 0.1 * last
                    and size * (size / last) <= 1e-14 * pr.scale)):
            # converged: the step is at the rounding level, stopped shrinking there, or the
            # linear rate of Gauss-Newton predicts a next step below 1e-14 of the size
            ok = True
            break
        last = size
    radius = None
    if ok and _floor(jtj, n) > REFINE_FLOOR:
        radius, c = _refine(v, c, R)
    center = (float(c[0]), float(c[1]))
    sd, r_in, r_out = radial_stats(v, *center)
    if radius is None:
        radius = sd / n
    tol = 1e-9 * (r_out - r_in) + ULP_SLACK * U * (abs(center[0]) + abs(center[1]) + r_out)
    lo2 = (r_in + tol) ** 2
    hi2 = max(r_out - tol, 0.0) ** 2
    idx, d2, _, _ = radial_outside(v, *center, lo2, hi2)
    return CircleResult(
        "LSC", center, radius, r_in, r_out, r_out - r_in,
        contacts_outer=tuple(int(i) for i in idx[d2 >= hi2]),
        contacts_inner=tuple(int(i) for i in idx[d2 <= lo2]),
        nit=nit,
        message="converged" if ok else f"stopped after {max_iter} Gauss-Newton iterations")
