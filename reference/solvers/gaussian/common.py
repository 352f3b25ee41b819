"""What the Gaussian (least-squares) fits of the 3-D elements share.

* :func:`prepare` validates the points and centres and scales them: the local coordinates
  are ``(p - centroid) / s`` with ``s`` a power of two near the RMS distance from the
  centroid (exact scaling, so that no sum of squares or cubes leaves the float range at any
  scale the input allows).  With ``extended=True`` the centroid and principal axes come from
  :func:`reference.solvers.flat.total_least_squares` (scatter matrix in extended
  precision); otherwise from float64 passes (differences from the first point, then from
  their mean: two roundings, each below ``u`` times the data's extent), falling back to the
  extended path when squares of the centred data would leave the float64 range.
* :func:`affine_rank` decides coincident / collinear / coplanar data exactly (Fractions)
  when the float scatter matrix says the data are nearly degenerate.
* :func:`levenberg_marquardt` is the driver of every fit: the model supplies residuals and
  the Jacobian at the current estimate in a frame where the estimate is the origin
  (axis along ``z``), and the update that moves the estimate by a step.
* :func:`frame_to_z` is the rotation taking a unit axis to ``z`` (a Householder reflection
  followed by a sign fix, so it is a proper rotation).
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
import math

import numpy as np

from reference._errors import InvalidInputError
from reference.exact.points import PointSet, validate_points
from reference.solvers.flat import total_least_squares
from reference.solvers.passes import _kernels3d

#: relative thickness (smallest / largest principal spread) below which float64 cannot
#: tell the data from degenerate; exactly degenerate data are named as such
DEGENERATE = 1e-12


@dataclass(frozen=True, eq=False)
class Local:
    """Validated 3-D data in local coordinates.

    ``y = (p - centroid) / scale`` (float64), ``yl`` the same in ``numpy.longdouble`` when
    prepared with ``extended=True`` (else ``y`` itself), ``yt`` the rows of ``yl`` or ``y``
    (the chunked passes of :mod:`reference.solvers.gaussian.gn` read them); ``axes`` are
    the principal axes (columns, by decreasing spread) and ``spread`` the RMS distances of
    the points from the centroid along them.
    """

    ps: PointSet
    y: np.ndarray
    yl: np.ndarray
    centroid: np.ndarray
    scale: float
    axes: np.ndarray
    spread: np.ndarray
    yt: np.ndarray  # the local coordinates as rows x, y, z: shape (3, n), contiguous

    def to_global(self, q) -> tuple[float, float, float]:
        """A local point as a point in the input's coordinates."""
        return tuple(float(self.centroid[k] + self.scale * q[k]) for k in range(3))


def prepare(points, *, min_points: int, element: str, name: str = "points",
            allow_planar: bool = False, extended: bool = True) -> Local:
    """Validate 3-D points for ``element`` and centre and scale them.

    Raises :class:`reference.InvalidInputError` for fewer than ``min_points`` points, for
    coincident or collinear points, and (unless ``allow_planar``) for coplanar points,
    naming which; data that are degenerate only to within float64 precision (relative
    thickness below :data:`DEGENERATE`) are refused with a message saying so.
    ``extended`` keeps the local coordinates in ``numpy.longdouble`` (module docstring).

    Examples
    --------
    >>> lo = prepare([[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1]], min_points=4,
    ...              element="sphere", extended=False)
    >>> lo.centroid.tolist(), lo.scale, lo.yt.shape, lo.yt.dtype
    ([0.5, 0.5, 0.5], 1.0, (3, 4), dtype('float64'))
    """
    ps = validate_points(points, dim=3, min_points=min_points, name=name)
    n = ps.n
    fast = None if extended else _centre_float(ps)
    if fast is None:
        c, Y, V, ev = total_least_squares(ps)
        ev = np.maximum(np.asarray(ev, dtype=np.float64), 0.0)
        spread = np.sqrt(ev / n)
    else:
        c, Y, V, spread = fast
    need = 2 if allow_planar else 3
    if not spread[0] > 0 or spread[need - 1] <= DEGENERATE * spread[0]:
        rank = affine_rank(ps)
        what = {0: "coincident (all points identical)", 1: "collinear", 2: "coplanar"}
        if rank < need:
            raise InvalidInputError(
                f"{name}: all {n} points are {what[rank]}; a {element} needs points "
                f"spanning {'a plane' if need == 2 else 'space (not all on one plane)'}")
        raise InvalidInputError(
            f"{name}: the {n} points are {what[need - 1].split(' ')[0]} to within float64 "
            f"precision (relative thickness {spread[need - 1] / spread[0]:.3g} below "
            f"{DEGENERATE:g}); the {element} is not determined")
    rms = math.sqrt(float(spread @ spread))
    scale = 2.0 ** math.frexp(rms)[1]
    axes = np.asarray(V, dtype=np.float64)
    if fast is None:
        yl = Y / np.longdouble(scale)
        y = np.asarray(yl, dtype=np.float64)
        yt = np.ascontiguousarray(yl.T)
    else:
        yt = Y
        yt *= 1.0 / scale  # a power of two: exact
        y = yl = yt.T
    return Local(ps, y, yl, np.array(c, dtype=np.float64), scale, axes, spread, yt)


def _centre_float(ps: PointSet):
    """``(centroid, (p - c)^T as (3, n), axes, spread)`` in float64 passes, or ``None`` when
    the squares of the centred data would overflow or underflow (use the extended path).

    The differences ``fl(p - p_0)`` from the first point are one rounding of the exact
    ones; the local data are ``fl(fl(p - p_0) - m)`` with ``m`` their mean (two roundings,
    each below ``u`` times the data's extent), the centroid ``p_0 + m``.  A spread below ``1e-6`` of the largest (where the
    eigenvalues of a float64 scatter matrix carry no digits) is recomputed directly as the
    RMS of the projections onto its axis."""
    from reference.solvers.gaussian.gn import dot  # gn imports this module

    x = ps.values
    n = ps.n
    k = _kernels3d(n) if x.flags.c_contiguous and x.dtype == np.float64 else None
    S = np.empty((3, 3))
    if k is not None:  # the same differences in two compiled passes (sums in blocks)
        yt, m1, s6 = k.centred_scatter(x)
        for t, (i, j) in enumerate(((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2))):
            S[i, j] = S[j, i] = s6[t]
    else:
        yt = np.empty((3, n))
        for j in range(3):
            np.subtract(x[:, j], x[0, j], out=yt[j])
        m1 = yt.sum(axis=1) / n
        yt -= m1[:, None]
        for i in range(3):
            for j in range(i, 3):
                S[i, j] = S[j, i] = dot(yt[i], yt[j])
    c = x[0] + m1
    tr = float(np.trace(S))
    if not (math.isfinite(tr) and 2.0 ** -900 < tr < 2.0 ** 900):
        return None
    ev, V = np.linalg.eigh(S)
    order = np.argsort(-ev, kind="stable")
    V = V[:, order]
    spread = np.sqrt(np.maximum(ev[order], 0.0) / n)
    for k in (1, 2):
        if spread[k] <= 1e-6 * spread[0]:
            t = V[:, k] @ yt
            spread[k] = math.sqrt(float(t @ t) / n)
    return c, yt, V, spread


def affine_rank(ps: PointSet) -> int:
    """Exact affine rank (0 to 3) of the points as given (decimal text or floats).

    Examples
    --------
    >>> affine_rank(PointSet(np.array([[0., 0, 0], [1, 1, 1], [2, 2, 2]])))
    1
    >>> affine_rank(PointSet(np.array([[0., 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])))
    3
    """
    p0 = ps.exact(0)
    basis: list[tuple[Fraction, ...]] = []
    for i in range(1, ps.n):
        w = [a - b for a, b in zip(ps.exact(i), p0)]
        for b in basis:  # exact Gram-Schmidt-free elimination against the basis so far
            k = next(j for j, t in enumerate(b) if t != 0)
            if w[k] != 0:
                f = w[k] / b[k]
                w = [wj - f * bj for wj, bj in zip(w, b)]
        if any(t != 0 for t in w):
            basis.append(tuple(w))
            if len(basis) == 3:
                break
    return len(basis)


def frame_to_z(a) -> np.ndarray:
    """A rotation matrix ``R`` (orthogonal, det +1) with ``R @ a = (0, 0, 1)`` for unit ``a``.

    Examples
    --------
    >>> R = frame_to_z(np.array([0.0, 0.6, 0.8]))
    >>> np.allclose(R @ [0.0, 0.6, 0.8], [0, 0, 1]), round(float(np.linalg.det(R)), 12)
    (True, 1.0)
    """
    a = np.asarray(a, dtype=np.float64)
    a = a / math.sqrt(float(a @ a))
    z = np.array([0.0, 0.0, 1.0])
    if a[2] < 0:  # reflect from the nearer pole, then undo the reflection's sign
        v = a + z
    else:
        v = a - z
    vv = float(v @ v)
    H = np.eye(3) if vv == 0.0 else np.eye(3) - 2.0 * np.outer(v, v) / vv
    # H maps a to +-z; make it a proper rotation taking a to +z
    R = H.copy()
    if a[2] < 0:
        R = -R  # H a = -z, so -H a = z, det(-H) = +1
    else:
        R[0] = -R[0]  # H a = z; flipping x keeps z and makes det +1
    return R


def hemisphere_directions(axes) -> list[np.ndarray]:
    """Start directions: the three principal axes and the four diagonals between them
    (a fixed set covering the hemisphere to within 55 degrees of any axis)."""
    A = np.asarray(axes, dtype=np.float64)
    out = [A[:, 0], A[:, 2], A[:, 1]]
    for s1 in (1.0, -1.0):
        for s2 in (1.0, -1.0):
            d = A[:, 0] + s1 * A[:, 1] + s2 * A[:, 2]
            out.append(d / math.sqrt(float(d @ d)))
    return out


def kasa_plane(x, y):
    """Algebraic (Kasa) circle of local 2-D coordinates: ``(a, b, r)`` minimising
    ``sum (x^2 + y^2 - 2 a x - 2 b y - c)^2`` with ``r^2 = c + a^2 + b^2``; ``None`` when
    singular.  Only ever a start value."""
    A = np.column_stack([2 * x, 2 * y, np.ones_like(x)])
    sol, _, rank, _ = np.linalg.lstsq(A, x * x + y * y, rcond=None)
    if rank < 3:
        return None
    a, b, c = (float(t) for t in sol)
    r2 = c + a * a + b * b
    return (a, b, math.sqrt(r2)) if r2 > 0 else None


def levenberg_marquardt(model, state, *, max_iter: int = 100, tol: float = 1e-14):
    """Minimise ``sum r_i^2`` by Levenberg-Marquardt steps (Gauss-Newton when they succeed).

    ``model(state)`` returns ``(r, J)``, the residuals and their Jacobian with respect to
    the local step parameters at ``state`` (all in local, unit-size coordinates);
    ``model.step(state, delta)`` returns the moved state.  The step solves
    ``min |J d + r|^2 + lam |D d|^2`` (``D`` the column norms of ``J``) by a least-squares
    solve of the stacked system (no normal equations); ``lam`` starts at 0, grows tenfold
    while a step does not decrease the sum of squares and shrinks after a success.
    Converged when an undamped step is below ``tol`` (the local unit is the data's RMS
    size) or below ``1e-9`` and no longer shrinking (the rounding floor of an
    ill-conditioned fit); a damped step never counts.

    Returns ``(state, ssr, nit, converged)``.
    """
    def evaluate(st):
        r, J = model(st)
        return np.asarray(r, dtype=np.float64), np.asarray(J, dtype=np.float64)

    r, J = evaluate(state)
    ssr = float(r @ r)
    lam = 0.0
    nit = 0
    last = math.inf
    for nit in range(1, max_iter + 1):
        D = np.sqrt((J * J).sum(axis=0))
        D[D == 0] = 1.0
        while True:
            if lam > 0:
                A = np.vstack([J, math.sqrt(lam) * np.diag(D)])
                b = np.concatenate([-r, np.zeros(J.shape[1])])
            else:
                A, b = J, -r
            d = np.linalg.lstsq(A, b, rcond=None)[0]
            if not np.all(np.isfinite(d)):
                return state, ssr, nit, False
            new = model.step(state, d)
            r2, J2 = evaluate(new)
            ssr2 = float(r2 @ r2)
            size = float(np.max(np.abs(d)))
            if lam == 0.0:
                # an undamped (Gauss-Newton) step at the rounding level: below tol, or
                # small and no longer shrinking (rounding noise); a damped step says nothing
                floor = size <= tol or (size <= 1e-9 and size >= 0.5 * last)
                last = size
                if (floor or size <= 1e-9) and not ssr2 <= ssr * (1 + 1e-15):
                    # a step this small predicts a decrease below the rounding of the sum
                    # of squares, and it made it worse: the estimate is at the floor, stay
                    return _polish(model, evaluate, state, r, J, ssr, nit)
            else:
                floor = False
            if ssr2 <= ssr * (1 + 1e-15):
                break
            lam = max(1e-6, 10.0 * lam)
            if lam > 1e12:
                return state, ssr, nit, False
        state, r, J = new, r2, J2
        ssr = min(ssr, ssr2)
        if floor:
            return _polish(model, evaluate, state, r, J, ssr, nit)
        lam = lam / 10.0 if lam > 1e-5 else 0.0
    return state, ssr, nit, False


def _polish(model, evaluate, state, r, J, ssr, nit, steps: int = 6):
    """Undamped Gauss-Newton steps taken whatever the sum of squares does, while they keep
    shrinking: near the minimum the sum of squares cannot tell steps apart (its decrease is
    below its rounding), but the Gauss-Newton iteration still contracts to its fixed point."""
    last = math.inf
    for _ in range(steps):
        d = np.linalg.lstsq(J, -r, rcond=None)[0]
        size = float(np.max(np.abs(d))) if np.all(np.isfinite(d)) else math.inf
        if not (size < 0.5 * last and size <= 1e-6):
            break
        state = model.step(state, d)
        r, J = evaluate(state)
        ssr = float(r @ r)
        nit += 1
        last = size
    return state, ssr, nit, True


def signed_unit(v) -> tuple[float, float, float]:
    """``v / |v|`` with its component of largest magnitude positive (the first of equal
    ones): unlike "first nonzero component", stable under rounding noise in the others."""
    v = np.asarray(v, dtype=np.float64)
    v = v / math.sqrt(float(v @ v))
    k = int(np.argmax(np.abs(v)))
    if v[k] < 0:
        v = -v
    return tuple(float(t) + 0.0 for t in v)


def axial(w, a):
    """Heights ``h = w . a`` along the unit axis ``a`` and distances ``rho`` from it of the
    rows of ``w`` (points relative to a point on the axis)."""
    h = w @ np.asarray(a, dtype=np.float64)
    return h, np.sqrt(np.maximum((w * w).sum(axis=1) - h * h, 0.0))


def spread_caveat(lo: Local, ext, element: str) -> tuple[str, ...]:
    """A caveat when the points' extent along the axis is under a tenth of their extent
    across it: the axis direction of a disc is poorly determined.  ``ext`` are the extremes
    of an axis model's kernel: ``max rho`` first, ``(max q_z, -min q_z)`` last (local)."""
    length, width = float(ext[-2] + ext[-1]), float(2 * ext[0])
    if length < 0.1 * width:
        return (f"the points extend {length * lo.scale:.3g} along the axis and "
                f"{width * lo.scale:.3g} across it: a {element} this short is nearly a disc and "
                "its axis direction is poorly determined",)
    return ()
