"""The geometric ellipse fit (``geometric``): minimum sum of squared orthogonal distances
over the parameters ``q = (h, k, a, b, angle)`` by Levenberg-Marquardt with exact
point-to-ellipse distances (ISO 10360-6 style orthogonal-distance fit, Ahn, Rauh &
Warnecke 2001), started from the better of the ``direct`` and ``hyper`` fits of
:mod:`._algebraic`.

Objective: ``S(q) = sum d_i^2``, ``d_i = n_i . (p_i - x(t_i))`` the signed distance of
``p_i`` to its foot ``x(t_i) = (h, k) + R(angle) (a cos t_i, b sin t_i)`` (Eberly's exact
foot), ``n_i`` the outward unit normal there.  Jacobian (the foot is optimal, so ``t_i`` is
held fixed): ``dd_i/dq = -n_i . dx/dq``, i.e. ``-n_x``, ``-n_y``, ``-b cos^2 t / N``,
``-a sin^2 t / N``, ``-(a^2 - b^2) sin t cos t / N`` with ``N = |(b cos t, a sin t)|``.

Stopping rule (:func:`_lm`): iterate until the Gauss-Newton step
``-(J^T J)^+ J^T d`` is at the rounding level of the parameters (``|s_j| <= 4 u R``,
``u = 2^-53``, ``R`` the magnitude of the coordinates, centre and axes) or, with the
first-order test passing, stops shrinking (it is then rounding noise of the gradient).
``converged`` is the first-order test at the returned point::

    gamma = max_j |(J^T d)_j| / (u |J_j| (|d| + sqrt(n) R)) <= 64

(the gradient within 64 times its own float64 rounding bound), never a cost-decrease or
step-size heuristic; otherwise ``converged`` is false and the message says why.

Short arcs: from iteration ``ACCELERATE_AFTER`` on, each LM step gets Transtrum & Sethna's
geodesic acceleration (:func:`_acceleration`), which follows the curved valley of the
cost along "larger ellipse" (a 30-degree arc: 28 iterations instead of 174).  When the
float64 fixed point is ill-conditioned (:func:`_floor` above ``REFINE_FLOOR``: arcs below
about 60 degrees), a few Gauss-Newton steps follow with the residuals, the Jacobian rows
and ``J^T d`` computed beyond float64 (:func:`_geom_normal_eqs_compensated`,
:func:`_refine`): the fit is then the LS ellipse of the float64 points to the rounding of
its own parameters (30-degree arcs: within 2e-16 of a 40-digit Gauss-Newton; float64
alone: 3e-12).  ``converged`` is then the same first-order test on the compensated
gradient.

Works on scaled data (a :class:`._common._Scaled` or an (n, 2) array of scaled points) and
returns ``(conic in the scaled frame, nit, msg, converged, parameters)``.
"""

from __future__ import annotations

import math

import numpy as np

from ._algebraic import _fit_direct, _fit_hyper
from ._common import _CHUNK, EllipseFitError, _Scaled
from ._conic import (_distance_xy, _foot_first_quadrant, _wrap_angle, conic_to_geometric,
                     geometric_to_conic)


def _geom_params_from_conic(v):
    g = conic_to_geometric(v)
    if not g.is_ellipse:
        return None
    return np.array([g.center[0], g.center[1], g.semi_axes[0], g.semi_axes[1], g.angle])


def _rows(x, y, p):
    """Signed orthogonal distances ``d`` (m,) and Jacobian rows ``J`` (5, m) of the points
    ``(x, y)`` (one block) at parameters ``p``."""
    h, k, a, b, t = p
    c, s = math.cos(t), math.sin(t)
    d, foot = _distance_xy(x, y, (h, k), (a, b), t, return_foot=True)
    # foot in the local frame -> parameter angle and outward unit normal
    fx, fy = foot[:, 0] - h, foot[:, 1] - k
    fu = c * fx + s * fy
    fw = c * fy - s * fx
    cu, sw = fu / a, fw / b                      # cos t_i, sin t_i
    nu, nw = cu / a, sw / b                      # gradient of (u/a)^2 + (w/b)^2, halved
    nn = np.hypot(nu, nw)
    nu /= nn
    nw /= nn
    return d, _jacobian(c, s, fu, fw, cu, sw, nu, nw)


def _geom_normal_eqs(data, p):
    """Cost sum d_i^2, J^T J and J^T d of the orthogonal residuals at parameters p,
    accumulated block by block (J is never stored whole)."""
    cost, JTJ, g = 0.0, np.zeros((5, 5)), np.zeros(5)
    for i in range(0, data.n, _CHUNK):
        d, J = _rows(data.x[i:i + _CHUNK], data.y[i:i + _CHUNK], p)
        cost += float(d @ d)
        JTJ += J @ J.T
        g += J @ d
    return cost, JTJ, g


def _acceleration(data, p, step, rows, A, lam, Ds):
    """Geodesic acceleration of the Levenberg-Marquardt step ``step`` (Transtrum & Sethna
    2012, "Improvements to the Levenberg-Marquardt algorithm for nonlinear least-squares
    minimization", eq. 15): the second directional derivative of the residuals
    ``r_vv = (2/h) ((d(p + h v) - d(p)) / h - J v)`` (``h = 0.1``), and the acceleration
    ``a = -(J^T J + lam D^2)^-1 J^T r_vv`` (in the scaled variables of ``A``); ``rows`` is
    ``(d, J)`` at ``p``.  Returns ``a`` in the parameters' units."""
    d0, J0 = rows
    hh = 0.1
    q = p + hh * step
    d1 = _distance_xy(data.x, data.y, (q[0], q[1]), (q[2], q[3]), q[4])
    rvv = (2.0 / hh) * ((d1 - d0) / hh - step @ J0)
    return np.linalg.solve(A + lam * np.eye(5), -(J0 @ rvv) / Ds) / Ds


def _jacobian(c, s, fu, fw, cu, sw, nu, nw):
    """Rows ``dd_i/dq`` (5, m) from the feet ``(fu, fw)`` in the ellipse's frame,
    ``(cu, sw) = (cos t_i, sin t_i)`` and the outward unit normal ``(nu, nw)`` there."""
    # d_i = n . (p_i - x(t_i)); dd/dq = -n . dx/dq at fixed t_i (foot optimality);
    # dx/d angle = R'(angle)(a cos, b sin): (-fw, fu) in the local frame
    J = np.empty((5, len(fu)))
    J[0] = -(c * nu - s * nw)
    J[1] = -(s * nu + c * nw)
    J[2] = -nu * cu
    J[3] = -nw * sw
    J[4] = nu * fw - nw * fu
    return J


def _geom_normal_eqs_compensated(data, p):
    """:func:`_geom_normal_eqs` with the residuals computed beyond float64: the exact
    scaled points ``x + xl`` (:meth:`._common._Scaled.lo`), ``p_i - (h, k)`` by TwoSum and
    its rotation into the ellipse's frame by TwoProduct (``(u, w)`` as two-float sums), the
    foot ``(a cos t_i, b sin t_i)`` from Eberly's float iteration on the leading parts,
    moved exactly onto the ellipse (``(cos t, sin t)`` divided by ``sqrt(cos^2 + sin^2)``,
    the square's excess from TwoProduct), and ``d_i = n_i . (p_i - x(t_i))`` from the
    differences of the leading parts (exact near the curve) plus the trailing ones.  The
    distance is stationary in ``t_i`` at the foot, so the float foot costs only its square:
    ``d_i`` is correct to a few ``u |d_i|`` plus ``u^2 R`` (float64: ``u R``, ``R`` the
    magnitude of the coordinates).  The Jacobian rows are two-float sums too
    (:func:`_jacobian_compensated`) and ``J^T d`` is summed by Dot2 and ``math.fsum``:
    both the residuals and the rows set the fixed point of Gauss-Newton.  ``J^T J`` is the
    float64 one (it sets only the rate).  Returns ``(cost, J^T J, J^T d)``."""
    from reference.solvers._compensated import dot2, two_prod, two_sum
    h, k, a, b, t = p
    parts = []
    c, s = math.cos(t), math.sin(t)
    swap = b > a
    xlo, ylo = data.lo()
    cost, JTJ, g = 0.0, np.zeros((5, 5)), np.zeros(5)
    for i in range(0, data.n, _CHUNK):
        sl = slice(i, i + _CHUNK)
        xh, xl = two_sum(data.x[sl], -h)
        yh, yl = two_sum(data.y[sl], -k)
        xl = xl + xlo[sl]
        yl = yl + ylo[sl]
        p1, e1 = two_prod(c, xh)
        p2, e2 = two_prod(s, yh)
        uh, e3 = two_sum(p1, p2)
        ul = ((e1 + e2) + e3) + (c * xl + s * yl)
        p1, e1 = two_prod(c, yh)
        p2, e2 = two_prod(s, xh)
        wh, e3 = two_sum(p1, -p2)
        wl = ((e1 - e2) + e3) + (c * yl - s * xl)
        if swap:   # Eberly's foot wants the major axis first
            g1, g0 = _foot_first_quadrant(b, a, np.abs(wh), np.abs(uh))
        else:
            g0, g1 = _foot_first_quadrant(a, b, np.abs(uh), np.abs(wh))
        cu, sw = np.copysign(g0, uh) / a, np.copysign(g1, wh) / b
        q0, r0 = two_prod(cu, cu)
        q1, r1 = two_prod(sw, sw)
        sq, es = two_sum(q0, q1)
        half = 0.5 * ((sq - 1.0) + ((es + r0) + r1))    # (cos^2 + sin^2 - 1) / 2
        fu, fue = two_prod(a, cu)
        fw, fwe = two_prod(b, sw)
        du = (uh - fu) + ((ul - fue) + fu * half)
        dw = (wh - fw) + ((wl - fwe) + fw * half)
        nu, nw = b * cu, a * sw
        nn = np.hypot(nu, nw)
        nu /= nn
        nw /= nn
        d = nu * du + nw * dw
        J, Jl = _jacobian_compensated(c, s, a, b, (uh, ul), (wh, wl), cu, sw, half)
        cost += float(d @ d)
        JTJ += J @ J.T
        gh, gl = dot2(J, d)
        parts += [gh, gl, Jl @ d]
    g = np.array([math.fsum(q[j] for q in parts) for j in range(5)])
    return cost, JTJ, g


def _neg(x):
    """``-(h + l)`` of a two-float ``(h, l)``."""
    return -x[0], -x[1]


def _jacobian_compensated(c, s, a, b, U, W, cu, sw, half):
    """The Jacobian rows of :func:`_jacobian` as two-float sums ``(J, Jl)``, from a foot
    made accurate first: ``(C, S) = (cu, sw)(1 - half)`` exactly on the unit circle, then
    one Newton step on the foot equation ``g(t) = (b^2 - a^2) S C + a U S - b W C = 0``
    (``g`` in two-float arithmetic from the two-float local point ``U, W``: the float foot
    is only within ``u`` of the root), ``C -= S dt``, ``S += C dt``; the normal and the
    rows then in two-float arithmetic (:func:`reference.solvers._compensated.dd_mul` and
    friends).  The gradient's fixed point needs the rows to better than ``u``: their
    float64 rounding, weighted by the residuals and amplified by the condition of a short
    arc, moves the LS ellipse by ~1e-13 of its size."""
    from reference.solvers._compensated import dd_add, dd_div, dd_mul, dd_sqrt, two_prod
    Ch, Cl = cu, -cu * half
    Sh, Sl = sw, -sw * half
    neg = _neg
    e2 = dd_add(*two_prod(b, b), *neg(two_prod(a, a)))    # b^2 - a^2
    aU = dd_mul(a, 0.0, *U)
    bW = dd_mul(b, 0.0, *W)
    gt = dd_add(*dd_mul(*e2, *dd_mul(Sh, Sl, Ch, Cl)), *dd_mul(*aU, Sh, Sl))
    gt = dd_add(*gt, *neg(dd_mul(*bW, Ch, Cl)))
    dg = e2[0] * (Ch * Ch - Sh * Sh) + aU[0] * Ch + bW[0] * Sh
    dt = -(gt[0] + gt[1]) / dg
    C = (Ch, Cl - Sh * dt)
    S = (Sh, Sl + Ch * dt)
    bC, aS = dd_mul(b, 0.0, *C), dd_mul(a, 0.0, *S)
    N = dd_sqrt(*dd_add(*dd_mul(*bC, *bC), *dd_mul(*aS, *aS)))
    n0, n1 = dd_div(*bC, *N), dd_div(*aS, *N)
    cn0, sn0, cn1, sn1 = (dd_mul(r, 0.0, *q) for r, q in ((c, n0), (s, n0), (c, n1), (s, n1)))
    rows = [dd_add(*neg(cn0), *sn1), dd_add(*neg(sn0), *neg(cn1)),
            dd_mul(*neg(n0), *C), dd_mul(*neg(n1), *S),
            dd_add(*dd_mul(*n0, *dd_mul(b, 0.0, *S)), *neg(dd_mul(*n1, *dd_mul(a, 0.0, *C))))]
    return np.array([r[0] for r in rows]), np.array([r[1] for r in rows])


_U = 2.0 ** -53          # unit roundoff of float64
#: the first-order test: every scaled gradient component within this many times its
#: rounding bound (see :func:`_stationarity`)
GRADIENT_TOL = 64.0
#: compensated refinement (:func:`_refine`) when the float64 floor of the parameters,
#: :func:`_floor`, exceeds this many ``u R`` (a pessimistic bound: measured errors are 1e4
#: to 1e5 times smaller, so the float64 fit is within ~1e-14 below it); at most
#: ``REFINE_STEPS`` steps
REFINE_FLOOR = 2.0 ** 20
REFINE_STEPS = 4


def _magnitude(data, p):
    """``R``: a bound on the magnitudes in the distance computation (the largest scaled
    coordinate, the centre and the semi-major axis)."""
    xm = data.__dict__.get("_absmax")
    if xm is None:
        xm = float(max(np.max(np.abs(data.x)), np.max(np.abs(data.y))))
        data._absmax = xm
    h, k, a, b, _ = p
    return float(xm + abs(h) + abs(k) + max(a, b))


def _stationarity(data, p, cost, JTJ, g):
    """``gamma = max_j |(J^T d)_j| / (u |J_j| (|d| + sqrt(n) R))``: the gradient of the
    objective in units of its own float64 rounding bound (``u = 2^-53``; a residual is
    computed with an error of a few ``u R``, a Jacobian entry with a relative error of a
    few ``u``, so ``|J_j^T d|`` cannot be resolved below ``u |J_j| (|d| + sqrt(n) R)``).
    A column that is identically 0 (the angle of a circle) has a 0 gradient too."""
    col = np.sqrt(np.maximum(np.diag(JTJ), 0.0))
    bound = _U * col * (math.sqrt(max(cost, 0.0)) + math.sqrt(data.n) * _magnitude(data, p))
    with np.errstate(divide="ignore", invalid="ignore"):
        gam = np.where(col > 0, np.abs(g) / bound, 0.0)
    return float(np.max(gam))


#: geodesic acceleration (:func:`_acceleration`) from this iteration on: the fits that
#: need more are in a curved valley (short arcs: 174 iterations for a 30-degree arc
#: without, 28 with); fits done within it (full ellipses: 3 to 9) never pay for it
ACCELERATE_AFTER = 12


def _lm(data, p, max_iter, lam=1e-3):
    """Levenberg-Marquardt on the orthogonal residuals from parameters ``p``.

    Step: ``(J^T J + lam D^2) s = -J^T d`` with ``D`` the running maximum of the column
    norms of ``J`` (Moré 1978 scaling); ``lam`` follows the gain ratio ``rho`` = actual over
    predicted decrease (Nielsen 1999: ``lam *= max(1/3, 1 - (2 rho - 1)^3)`` on success,
    ``lam *= nu, nu *= 2`` on failure).  When the predicted decrease is below the rounding
    level of the cost (``64 u cost``), the cost cannot judge the step; it is taken when the
    cost has not grown beyond that level (the first-order test judges the end point).

    Stopping rule: after an accepted step, stop when every parameter moved by at most
    ``4 u R`` (the angle: ``4 u``), i.e. the iteration is at the rounding level of the
    parameters, or when, with the first-order test passing (``gamma <= GRADIENT_TOL``,
    :func:`_stationarity`), the undamped step no longer shrinks (it is rounding noise of
    the gradient).  ``converged`` is ``gamma <= GRADIENT_TOL`` at the returned point,
    whatever stopped the iteration; otherwise the message gives the reason and ``gamma``.
    Returns ``(p, nit, msg, converged, J^T J at p)``."""
    cost, JTJ, g = _geom_normal_eqs(data, p)
    D = np.sqrt(np.maximum(np.diag(JTJ), 0.0))
    nu, nit, prev, why, rows = 2.0, 0, math.inf, None, None
    for nit in range(max_iter + 1):
        D = np.maximum(D, np.sqrt(np.maximum(np.diag(JTJ), 0.0)))
        Ds = np.where(D > 0, D, 1.0)
        A = JTJ / np.outer(Ds, Ds)
        gs = g / Ds
        R = _magnitude(data, p)
        zgn = np.linalg.lstsq(A, -gs, rcond=1e-15)[0]        # the undamped step
        sgn = float(np.linalg.norm(zgn))
        if np.all(np.abs(zgn / Ds) <= np.array([R, R, R, R, 1.0]) * 4 * _U):
            why = "the Gauss-Newton step is at the rounding level of the parameters"
            break
        if sgn > 0.5 * prev and _stationarity(data, p, cost, JTJ, g) <= GRADIENT_TOL:
            why = "the Gauss-Newton step no longer shrinks (rounding noise of the gradient)"
            break
        prev = sgn
        if nit == max_iter:
            why = f"{max_iter} iterations"
            break
        # the cost's own rounding: each d_i is computed within a few u R
        level = 64 * _U * (cost + math.sqrt(max(cost, 0.0) * data.n) * R)
        accepted, accel = False, nit >= ACCELERATE_AFTER
        for _ in range(60):
            try:
                z = np.linalg.solve(A + lam * np.eye(5), -gs)
            except np.linalg.LinAlgError:
                z = None
            if z is None or not np.all(np.isfinite(z)):
                lam, nu = max(lam, 1e-12) * nu, nu * 2
                continue
            step = z / Ds
            if accel:
                if rows is None:
                    rows = _rows(data.x, data.y, p)
                acc = _acceleration(data, p, step, rows, A, lam, Ds)
                if not 2 * np.linalg.norm(acc * Ds) <= 0.75 * np.linalg.norm(z):
                    lam, nu = max(lam, 1e-12) * nu, nu * 2
                    continue
                step = step + 0.5 * acc
                z = step * Ds
            pn = p + step
            if pn[2] <= 0 or pn[3] <= 0:
                lam, nu = max(lam, 1e-12) * nu, nu * 2
                continue
            pred = -(2 * float(gs @ z) + float(z @ A @ z))
            if nit + 1 >= ACCELERATE_AFTER:   # keep the rows for the next acceleration
                rows_n = _rows(data.x, data.y, pn)
                cn, JTJn, gn = (float(rows_n[0] @ rows_n[0]), rows_n[1] @ rows_n[1].T,
                                rows_n[1] @ rows_n[0])
            else:
                rows_n, (cn, JTJn, gn) = None, _geom_normal_eqs(data, pn)
            if pred <= level:
                ok, rho = cn <= cost + level, 1.0
            else:
                rho = (cost - cn) / pred
                ok = rho > 1e-4
            if ok:
                accepted = True
                break
            lam, nu = max(lam, 1e-12) * nu, nu * 2
        if not accepted:
            why = "no step decreases the cost"
            break
        p, cost, JTJ, g, rows = pn, cn, JTJn, gn, rows_n
        lam *= max(0.1, 1 - (2 * rho - 1) ** 3)
        nu = 2.0
    gam = _stationarity(data, p, cost, JTJ, g)
    if gam <= GRADIENT_TOL:
        return p, nit, f"converged: {why}; first-order test gamma = {gam:.3g}", True, JTJ
    return p, nit, (f"not converged: {why}; first-order test fails, gamma = {gam:.3g} > "
                    f"{GRADIENT_TOL:g}"), False, JTJ


def _floor(data, JTJ):
    """``n / lambda_min(J^T J)`` with the angle's column in units of the semi-major axis
    (``a J_angle``): the float64 floor of the parameters in units of ``u R``, as for the
    LS circle (generated cases: full ellipses 6 to 1e3, 2.5e4 for ``b/a = 0.99``, whose
    angle is barely determined; 180-degree arcs 2e2, 90-degree arcs 5e5, 30-degree arcs
    1.4e9)."""
    w = np.linalg.eigvalsh(JTJ)
    return data.n / float(w[0]) if w[0] > 0 else math.inf


def _refine(data, p, max_steps=REFINE_STEPS):
    """Gauss-Newton steps with compensated residuals (:func:`_geom_normal_eqs_compensated`)
    from the float64 fixed point ``p``: the undamped step ``-(J^T J)^+ J^T d`` (Moré's
    column scaling), taken while the compensated cost does not grow beyond its rounding
    level ``64 u cost``, until the step is at the rounding level of the parameters (``4 u
    R``, the angle ``4 u``) or stops shrinking, at most ``max_steps``.  Returns ``(p, cost,
    JTJ, g, steps)`` with the normal equations (compensated) at the returned ``p``."""
    cost, JTJ, g = _geom_normal_eqs_compensated(data, p)
    if not (math.isfinite(cost) and np.all(np.isfinite(g))):   # keep the float64 answer
        return (p, *_geom_normal_eqs(data, p), 0)
    prev, steps = math.inf, 0
    for _ in range(max_steps):
        D = np.sqrt(np.maximum(np.diag(JTJ), 0.0))
        Ds = np.where(D > 0, D, 1.0)
        z = np.linalg.lstsq(JTJ / np.outer(Ds, Ds), -g / Ds, rcond=1e-15)[0]
        step = z / Ds
        R = _magnitude(data, p)
        size = float(np.linalg.norm(z))
        if np.all(np.abs(step) <= np.array([R, R, R, R, 1.0]) * 4 * _U) or size > 0.5 * prev:
            break
        pn = p + step
        if not np.all(np.isfinite(pn)) or pn[2] <= 0 or pn[3] <= 0:
            break
        cn, JTJn, gn = _geom_normal_eqs_compensated(data, pn)
        if not (cn <= cost * (1 + 64 * _U) and np.all(np.isfinite(gn))):
            break
        p, cost, JTJ, g, prev, steps = pn, cn, JTJn, gn, size, steps + 1
    return p, cost, JTJ, g, steps


def _refined(data, p, msg, JTJ):
    """The float64 optimum ``p`` (``JTJ`` there) refined by :func:`_refine` when its floor
    (:func:`_floor`) is above ``REFINE_FLOOR``; ``converged`` is the first-order test on
    the compensated gradient at the returned point.  Returns ``(p, msg, converged)``."""
    Ja = JTJ.copy()
    Ja[4, :] /= p[2]
    Ja[:, 4] /= p[2]
    if _floor(data, Ja) <= REFINE_FLOOR:
        return p, msg, True
    p, cost, JTJ, g, steps = _refine(data, p)
    gam = _stationarity(data, p, cost, JTJ, g)
    ok = gam <= GRADIENT_TOL
    return p, (f"{'converged' if ok else 'not converged'}: {msg.split(': ', 1)[1]}; then "
               f"{steps} Gauss-Newton steps with compensated residuals, first-order test "
               f"gamma = {gam:.3g}"), ok


def _fit_geometric(q, *, start=None, max_iter=100):
    """Orthogonal distance regression: min sum d_i^2 over (h, k, a, b, angle) by
    Levenberg-Marquardt with exact point-to-ellipse distances (Ahn, Rauh & Warnecke 2001),
    stopping and ``converged`` as in :func:`_lm`.

    Started from ``start`` when it is an ellipse, else from whichever of the ``direct`` and
    ``hyper`` fits has the smaller sum of squared orthogonal distances (on short arcs the
    direct fit is biased towards small ellipses: on a 30-degree arc its cost is twice the
    minimum, HyperLS's 1 % above it).  Large inputs (n > 50 000) are first iterated on an
    evenly strided subset of about 20 000 points (a warm start only; the two starts are
    also compared there); the answer is the LM optimum on all points, refined with
    compensated residuals when ill-conditioned (:func:`_refined`)."""
    p = None
    data = sub = _Scaled.of(q)
    if data.n > 50_000:
        k = data.n // 20_000
        sub = _Scaled(np.ascontiguousarray(data.x[::k]), np.ascontiguousarray(data.y[::k]))
    if start is not None:
        p = _geom_params_from_conic(start)
    if p is None:
        best = math.inf
        for f in (_fit_direct, _fit_hyper):
            try:
                c = _geom_params_from_conic(f(data)[0])
            except (EllipseFitError, np.linalg.LinAlgError):
                c = None
            if c is None:
                continue
            d = _distance_xy(sub.x, sub.y, (c[0], c[1]), (c[2], c[3]), c[4])
            cost = float(d @ d)
            if cost < best:
                p, best = c, cost
    if p is None:
        raise EllipseFitError("geometric: no ellipse to start from")
    if sub is not data:
        p = _lm(sub, p, max_iter)[0]
        p, nit, msg, converged, JTJ = _lm(data, p, max_iter, lam=1e-6)
    else:
        p, nit, msg, converged, JTJ = _lm(data, p, max_iter)
    if converged:
        p, msg, converged = _refined(data, p, msg, JTJ)
    h, k, a, b, t = p
    if b > a:
        a, b, t = b, a, t + math.pi / 2
    params = (float(h), float(k), float(a), float(b), _wrap_angle(float(t)))
    v = geometric_to_conic((h, k), (a, b), t)
    return v, nit, msg, converged, params
