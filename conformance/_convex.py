"""A second, independent route to the minimum-zone and minimum-circumscribed references:
convex programs in cvxpy solved by Clarabel (optional dependency: ``pip install
"tolerance[solvers]"``).  It shares no code with the exact solvers or the verifier; its
answers are claims compared with the suite's exact references, never certificates.

Formulations (data centred on its centroid and scaled to unit extent first):

* minimum-zone line and plane: in a frame whose first axes lie along the current direction,
  the LP ``min t_hi - t_lo`` s.t. ``t_lo <= z_i - a . x_i <= t_hi`` (the zone measured along
  the frame's last axis; its width is convex in the slope ``a``); the frame is turned by the
  slope found and the LP solved again until the slope is below 1e-12.  At that fixed point
  zero slope minimises the convex along-axis width, which is where the orthogonal width is
  stationary (the two agree to first order at zero slope).
* minimum-zone circle and sphere: the limacon linearisation of the distances about the
  current centre ``c0``, ``|p_i - c| ~ |p_i - c0| - u_i . (c - c0)`` (``u_i`` the unit
  vector from ``c0`` to ``p_i``), gives the LP ``min t_hi - t_lo`` s.t. ``t_lo <= |p_i - c0|
  - u_i . d <= t_hi``; the centre moves by ``d`` and the LP is solved again until the step
  is below 1e-12 of the extent.  The width reported is ``max - min`` of the true distances at
  the final centre.
* minimum circumscribed circle and sphere: the SOCP ``min r`` s.t. ``||p_i - c|| <= r``,
  solved on every point and then on those near the largest distance with a tighter
  tolerance, then crossed over to the circumcentre of the contacts its dual weights mark
  as active; positive weights give a lower bound of the radius (weak duality), the largest
  distance from the centre an upper bound.

References: Carr & Ferreira, Verification of form tolerances part I (Precision
Engineering 17, 1995) for the linearised LPs; the SOCP form is in Boyd & Vandenberghe,
Convex Optimization (2004), section 8.5.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["ConvexResult", "convex_reference", "have_cvxpy", "MAX_ITER", "STEP_TOL",
           "BRACKET_TOL"]

#: most LP solves of an iterated formulation
MAX_ITER = 60
#: an iteration stops when its step is below this (relative to the unit extent)
STEP_TOL = 1e-12
#: an MC answer converged when its dual bound is this close to its radius (unit extent)
BRACKET_TOL = 2e-10
_CLARABEL = dict(tol_gap_abs=1e-11, tol_gap_rel=1e-11, tol_feas=1e-11, max_iter=400)


def have_cvxpy() -> bool:
    """Whether cvxpy with the Clarabel solver is importable here.

    Examples
    --------
    >>> isinstance(have_cvxpy(), bool)
    True
    """
    try:
        import cvxpy as cp
    except ImportError:
        return False
    return "CLARABEL" in cp.installed_solvers()


@dataclass(frozen=True)
class ConvexResult:
    """The convex route's answer (a claim, not a proof).

    Attributes
    ----------
    converged : bool
        Every solve ended ``optimal`` (after one retry ten times looser) and the
        iteration's step fell below :data:`STEP_TOL` within :data:`MAX_ITER` solves (MC:
        the dual bound within :data:`BRACKET_TOL` of the radius).
    value : float
        The zone width (MZ) or the radius (MC), in the data's units, evaluated from the
        geometry at the final centre or direction (not the solver's objective).
    center : tuple of float
        The centre (circle, sphere) or a point of the line or plane.
    iterations : int
    message : str
        The solver status when not converged.
    bracket : tuple of float or None
        MC: ``(lower, upper)``, the dual bound of the SOCP's weights and the largest
        distance from the centre found (the radius lies between, up to float rounding);
        None for MZ.
    """

    converged: bool
    value: float
    center: tuple
    iterations: int
    message: str
    bracket: tuple | None = None


def _solve(prob):
    import warnings

    import cvxpy as cp
    base = _CLARABEL["tol_feas"]
    for tol in (base, 10 * base):  # once more, ten times looser, when inaccurate
        opts = _CLARABEL | dict(tol_gap_abs=tol, tol_gap_rel=tol, tol_feas=tol)
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # "may be inaccurate": the status says it
                prob.solve(solver=cp.CLARABEL, **opts)
        except cp.error.SolverError as exc:
            return f"solver error: {exc}"
        if prob.status == cp.OPTIMAL:
            return ""
    return f"status {prob.status}"


def _zone_lp(rows, z):
    """``min t_hi - t_lo`` s.t. ``t_lo <= z - rows @ a <= t_hi``; returns (a, msg)."""
    import cvxpy as cp
    a = cp.Variable(rows.shape[1])
    lo, hi = cp.Variable(), cp.Variable()
    r = z - rows @ a
    prob = cp.Problem(cp.Minimize(hi - lo), [r >= lo, r <= hi])
    msg = _solve(prob)
    return (None if msg else np.asarray(a.value, dtype=float)), msg


def _flat(x, dim):
    """MZ line (dim 2) or plane (dim 3): iterate frame rotations."""
    c = x.mean(axis=0)
    y = x - c
    # start: the least-squares normal (smallest singular vector)
    frame = np.linalg.svd(y, full_matrices=True)[2]  # rows: directions, last = normal
    for it in range(1, MAX_ITER + 1):
        local = y @ frame.T
        a, msg = _zone_lp(local[:, :-1], local[:, -1])
        if a is None:
            return False, math.nan, tuple(c), it, msg
        # the plane z = a . x has normal (-a, 1); turn the frame onto it
        n = np.r_[-a, 1.0] @ frame
        n /= np.linalg.norm(n)
        q = np.linalg.qr(np.c_[n, frame[:-1].T])[0].T  # Gram-Schmidt: n first
        frame = np.r_[q[1:], q[:1]]
        if np.linalg.norm(a) < STEP_TOL:
            d = y @ frame[-1]
            return True, float(d.max() - d.min()), tuple(c), it, ""
    d = y @ frame[-1]
    return False, float(d.max() - d.min()), tuple(c), MAX_ITER, "no fixed point"


def _round_mz(x):
    import cvxpy as cp
    c0 = x.mean(axis=0)
    for it in range(1, MAX_ITER + 1):
        v = x - c0
        d = np.linalg.norm(v, axis=1)
        u = v / d[:, None]
        step = cp.Variable(x.shape[1])
        lo, hi = cp.Variable(), cp.Variable()
        lin = d - u @ step
        prob = cp.Problem(cp.Minimize(hi - lo), [lin >= lo, lin <= hi,
                                                 cp.norm(step, "inf") <= 0.25])
        msg = _solve(prob)
        if msg:
            return False, math.nan, tuple(c0), it, msg
        s = np.asarray(step.value, dtype=float)
        c0 = c0 + s
        if np.linalg.norm(s) < STEP_TOL:
            d = np.linalg.norm(x - c0, axis=1)
            return True, float(d.max() - d.min()), tuple(c0), it, ""
    d = np.linalg.norm(x - c0, axis=1)
    return False, float(d.max() - d.min()), tuple(c0), MAX_ITER, "no fixed point"


def _socp_mc(x, tol):
    import cvxpy as cp
    c = cp.Variable(x.shape[1])
    r = cp.Variable()
    con = cp.norm(x - cp.reshape(c, (1, x.shape[1]), order="C"), 2, axis=1) <= r
    prob = cp.Problem(cp.Minimize(r), [con])
    saved = dict(_CLARABEL)
    _CLARABEL.update(tol_gap_abs=tol, tol_gap_rel=tol, tol_feas=tol)
    try:
        msg = _solve(prob)
    finally:
        _CLARABEL.clear()
        _CLARABEL.update(saved)
    if msg:
        return None, None, msg
    return np.asarray(c.value, dtype=float), np.asarray(con.dual_value, dtype=float), ""


def _dual_bound(x, lam) -> float:
    """``sqrt(sum l_i |p_i - c_l|^2)`` with ``c_l = sum l_i p_i``: for any weights ``l`` on
    the simplex a lower bound of the minimum circumscribed radius (weak duality:
    ``max_i |p_i - c|^2 >= sum l_i |p_i - c|^2 >= sum l_i |p_i - c_l|^2`` for every c)."""
    lam = np.clip(np.nan_to_num(lam), 0.0, None)
    if lam.sum() <= 0:
        return 0.0
    lam = lam / lam.sum()
    cl = lam @ x
    return float(math.sqrt(max(0.0, float(lam @ np.sum((x - cl) ** 2, axis=1)))))


def _polish(x, lam):
    """Crossover: the circumcentre of the contacts the SOCP's dual weights mark as active
    (at most dim + 1, the largest weights), with its barycentric weights; None when they
    are not all positive or the contacts are degenerate."""
    lam = np.nan_to_num(lam)
    order = np.argsort(-lam)[: x.shape[1] + 1]
    order = order[lam[order] > 1e-3 * lam[order[0]]] if lam[order[0]] > 0 else order[:0]
    if len(order) < 2:
        return None
    p = x[order]
    a = p[1:] - p[0]
    try:
        t = np.linalg.solve(2 * a @ a.T, np.sum(a * a, axis=1))
    except np.linalg.LinAlgError:
        return None
    w = np.r_[1 - t.sum(), t]
    if np.any(w <= 0) or not np.all(np.isfinite(w)):
        return None
    return p[0] + t @ a, w, p


def _round_mc(x):
    """SOCP on every point (tolerance 1e-9), then again on the points within 1e-4 of the
    largest distance (1e-11): the radius reported is the largest distance from the final
    centre (an upper bound of the MC radius), and the dual weights give a lower bound."""
    c1, lam, msg = _socp_mc(x, 1e-9)
    if msg:
        return False, math.nan, (), 1, msg, (math.nan, math.nan)
    d = np.linalg.norm(x - c1, axis=1)
    near = d >= d.max() - 1e-4
    c2, lam2, msg2 = _socp_mc(x[near], 1e-11)
    if msg2:  # the first solve stands
        c2, lam2, sub = c1, lam, x
    else:
        sub = x[near]
    upper = float(np.linalg.norm(x - c2, axis=1).max())
    lower = max(_dual_bound(sub, lam2), _dual_bound(x, lam))
    polished = _polish(sub, lam2)
    if polished is not None:  # the active set's circumcentre, if it encloses better
        cp_, lp_, act = polished
        up = float(np.linalg.norm(x - cp_, axis=1).max())
        lo = _dual_bound(act, lp_)
        if up - lo < upper - lower:
            c2, upper, lower = cp_, up, max(lower, lo)
    if upper - lower > BRACKET_TOL:
        return (False, upper, tuple(c2), 2, f"the bracket [{lower!r}, {upper!r}] is wider "
                f"than {BRACKET_TOL:g} of the extent", (lower, upper))
    return True, upper, tuple(c2), 2, "", (lower, upper)


def convex_reference(points, element: str, criterion: str) -> ConvexResult:
    """The MZ width or MC radius of ``points`` by the convex route (see the module notes).

    Parameters
    ----------
    points : array_like, shape (n, 2) or (n, 3)
        float64 coordinates.
    element : {"circle", "line", "plane", "sphere"}
    criterion : {"MZ", "MC"}
        MC for circle and sphere only.

    Returns
    -------
    ConvexResult
        In the data's units; ``converged`` False (with the reason) when a solve failed or
        the iteration did not settle.

    Examples
    --------
    >>> if not have_cvxpy():
    ...     import pytest; pytest.skip("cvxpy with Clarabel is not installed")
    >>> sq = [(1, 0), (0, 1), (-1, 0), (0, -1)]
    >>> r = convex_reference(sq, "circle", "MC")
    >>> r.converged, round(r.value, 9)
    (True, 1.0)
    >>> r = convex_reference([(0, 0), (1, 0.1), (2, 0), (3, 0.1)], "line", "MZ")
    >>> r.converged, round(r.value, 9)  # the horizontal zone: +-+- alternation
    (True, 0.1)
    """
    x = np.asarray(points, dtype=float)
    if element not in ("circle", "line", "plane", "sphere") or criterion not in ("MZ", "MC"):
        raise ValueError(f"no convex route for {element} {criterion}")
    if criterion == "MC" and element not in ("circle", "sphere"):
        raise ValueError(f"MC applies to circle and sphere; not to {element}")
    shift = x.mean(axis=0)
    scale = float(np.max(np.ptp(x, axis=0))) or 1.0
    y = (x - shift) / scale
    bracket = None
    if criterion == "MC":
        ok, v, c, it, msg, (lo, hi) = _round_mc(y)
        bracket = (lo * scale, hi * scale)
    elif element in ("circle", "sphere"):
        ok, v, c, it, msg = _round_mz(y)
    else:
        ok, v, c, it, msg = _flat(y, x.shape[1])
    center = tuple(float(ci) * scale + float(s) for ci, s in zip(c, shift)) if c else ()
    return ConvexResult(ok, v * scale, center, it, msg, bracket)
