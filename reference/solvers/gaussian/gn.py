"""Chunked Gauss-Newton for the least-squares sphere, cylinder and cone.

Each iteration is **one pass** over the local coordinates ``yt`` (shape ``(3, n)``, rows
``x, y, z``) in blocks of :data:`CHUNK` points with scratch buffers
reused across blocks and passes.  A model's ``kernel`` fills, for one block, the rows of
``J' = -J`` (the negated Jacobian of the residuals with respect to the step parameters) and
the residuals ``e``; the pass accumulates only the normal equations ``A = J'^T J'``,
``g = J'^T e``, the sum of squares ``e^T e`` and the block extremes the model reports, so no
``n x k`` matrix is ever formed.  The step solves ``(A + lam diag(A)) d = g`` (Gauss-Newton
when ``lam = 0``; Levenberg-Marquardt damping only after a step that raised the sum of
squares, and only the pass at the new estimate is repeated: the normal equations are reused).

:func:`fit` runs every start on a deterministic subsample of at most :data:`SUBSAMPLE` points
(stratified: one point from each of ``m`` equal runs of the input order, at a position drawn
from a fixed-seed generator, so periodic scan orders cannot alias it), one iteration of each
in turn, and refines the best one or two distinct converged fits on all points.
"""

from __future__ import annotations

import math

import numpy as np

#: points per block: OpenBLAS computes a dot product of at most 10000 elements on one
#: thread (longer ones go to its thread pool, which on a loaded machine is several times
#: slower), and a power of two would make the rows of the scratch buffers collide in cache
CHUNK = 10000

#: points on which every start is iterated; the best fits are then refined on all points
SUBSAMPLE = 2000
#: a Gauss-Newton step below this (local units, the data's RMS size) is converged
TOL = 1e-13
#: the same on the subsample, whose fits are only starts for the refinement on all points
PRE_TOL = 1e-8


class OnAxis(Exception):
    """A data point lies on the current axis or at the centre (the residual is not
    differentiable there)."""


def subsample(n: int, m: int = SUBSAMPLE) -> np.ndarray | None:
    """Sorted indices of a deterministic stratified subsample of ``m`` of ``range(n)``
    (``None`` when ``n <= m``: use every point).

    Examples
    --------
    >>> subsample(10, 20) is None
    True
    >>> idx = subsample(10**6)
    >>> len(idx), bool(np.all(np.diff(idx) > 0)), int(idx[0]) < 500, int(idx[-1]) >= 999500
    (2000, True, True, True)
    """
    if n <= m:
        return None
    u = np.random.default_rng(20240611).random(m)
    idx = np.floor((np.arange(m) + u) * (n / m)).astype(np.intp)
    return np.minimum(idx, n - 1)


class Workspace:
    """Scratch buffers of one fit: the rotated block ``Q`` (3 rows), the Jacobian rows
    ``J`` (``k`` rows, the last preset to the constant column 1), residuals and one spare."""

    def __init__(self, n: int, k: int, dtype):
        m = min(n, CHUNK)
        self.Q = np.empty((3, m), dtype=dtype)
        self.J = np.empty((k, m), dtype=dtype)
        self.J[k - 1] = 1.0
        self.e = np.empty(m, dtype=dtype)
        self.t = np.empty(m, dtype=dtype)


def normal_equations(model, yt, state, ws: Workspace, jac: bool = True):
    """One pass: ``(A, g, ssr, ext)`` at ``state`` (module docstring); ``ext`` is the
    elementwise maximum over the blocks of what ``model.kernel`` returns.  Without ``jac``
    only ``ssr`` and ``ext`` (``A`` and ``g`` are ``None``).  A model with a ``fused``
    method (a compiled pass, :mod:`reference.solvers._kernels3d`) computes all of it in one
    loop when the data are large enough for the compiled kernels (it returns ``None``
    otherwise, and the blocks below run)."""
    fused = getattr(model, "fused", None)
    got = None if fused is None else fused(yt, state, jac)
    if got is not None:
        return got
    ctx = model.setup(state)
    if not jac:
        ssr, ext = 0.0, None
        n = yt.shape[1]
        for a in range(0, n, CHUNK):
            m = min(n, a + CHUNK) - a
            x = model.kernel(yt[:, a:a + m], ctx, ws, m, False)
            ssr += float(np.dot(ws.e[:m], ws.e[:m]))
            ext = x if ext is None else np.maximum(ext, x)
        return None, None, ssr, np.asarray(ext, dtype=np.float64)
    k = ws.J.shape[0]
    pairs = [(i, j) for i in range(k) for j in range(i, k)]
    acc = np.zeros(len(pairs) + k + 1)
    part = np.empty_like(acc)
    ext = None
    n = yt.shape[1]
    for a in range(0, n, CHUNK):
        m = min(n, a + CHUNK) - a
        e = ws.e[:m]
        x = model.kernel(yt[:, a:a + m], ctx, ws, m)
        J = ws.J[:, :m]
        # dot products one by one: a (k x m) @ (m x k) product is slower for so few rows
        for t, (i, j) in enumerate(pairs):
            part[t] = np.dot(J[i], J[j]) if j < k - 1 else (J[i].sum() if i < k - 1 else m)
        for i in range(k):
            part[len(pairs) + i] = np.dot(J[i], e)
        part[-1] = np.dot(e, e)
        acc += part
        ext = x if ext is None else np.maximum(ext, x)
    A = np.empty((k, k))
    for t, (i, j) in enumerate(pairs):
        A[i, j] = A[j, i] = acc[t]
    return A, acc[len(pairs):-1].copy(), float(acc[-1]), np.asarray(ext, dtype=np.float64)


def dot(u, v) -> float:
    """``u . v`` of two long float64 vectors, summed over blocks of :data:`CHUNK`."""
    return float(sum(np.dot(u[a:a + CHUNK], v[a:a + CHUNK]) for a in range(0, u.shape[0], CHUNK)))


class Runs:
    """What the runs from several starts on the same points share: ``beat``, the least sum
    of squares of a converged run so far, and ``known``, the converged states."""

    def __init__(self):
        self.beat = math.inf
        self.known = []


def iterate(model, yt, state, *, max_iter: int = 100, tol: float = TOL, runs=None):
    """Gauss-Newton on the model's sum of squares from ``state`` on the points ``yt``: a
    generator yielding after every iteration, so that :func:`lockstep` can interleave the
    runs from several starts; its return value is ``(state, ssr, ext, nit, converged)``.

    Converged when an undamped step is below ``tol``, or below ``1e-9`` and no longer
    shrinking (the rounding floor), or shrinking at a linear rate ``rate`` (this step over
    the last) such that the rest of the way, ``step rate / (1 - rate)``, is below
    ``tol / 1000`` (``rate < 1/2``) or below ``tol`` (slower: Gauss-Newton at large
    residuals); that step is taken and the pass at the new estimate supplies the extremes
    (and no normal equations).  Such steps, and
    steps below ``1e-9``, are taken whatever the sum of squares does (its change is below
    its rounding there); a larger step that raises it is retried with damping.  Step sizes
    are ``model.size(d, ext)``: shifts and radii as they are, tilts times the largest
    distance along the axis.

    With ``runs`` (a :class:`Runs`): a run that after 10 iterations still has a sum of
    squares above ``100 runs.beat`` and has lowered it by less than a tenth in its last 5
    iterations is given up as not converged (it is creeping towards a stationary point of a
    worse basin: Gauss-Newton is linear, with a rate near 1, at large residuals, and would
    only exhaust ``max_iter``), and a run whose undamped step is below ``1e-3`` within
    ``1e-3`` (``model.distance``) of a converged state in ``runs.known`` is stopped as a
    duplicate (not converged: it adds nothing).  Raises :class:`OnAxis` if the start itself
    has a point on the axis.
    """
    runs = runs or Runs()
    ws = Workspace(yt.shape[1], model.k, yt.dtype)
    A, g, ssr, ext = normal_equations(model, yt, state, ws)
    lam, last, nit = 0.0, math.inf, 0
    history = []
    while nit < max_iter:
        yield
        nit += 1
        history.append(ssr)
        if nit > 10 and ssr > 100 * runs.beat and ssr > 0.9 * history[-6]:
            return state, ssr, ext, nit, False
        try:
            d = np.linalg.solve(A + lam * np.diag(np.diag(A)) if lam else A, g)
        except np.linalg.LinAlgError:
            return state, ssr, ext, nit, False
        if not np.all(np.isfinite(d)):
            return state, ssr, ext, nit, False
        size = model.size(d, ext)
        if lam == 0.0 and size < 1e-3 and any(model.distance(state, k) < 1e-3
                                              for k in runs.known):
            return state, ssr, ext, nit, False
        rho = size / last if math.isfinite(last) else math.nan  # the observed linear rate
        left = size * rho / (1.0 - rho) if rho < 1.0 else math.inf  # what is left to go
        done = lam == 0.0 and (size <= tol or (size <= 1e-9 and rho >= 1.0)
                               or left <= (1e-3 * tol if rho < 0.5 else tol))
        new = model.step(state, d)
        try:  # after a converged step only the extremes are needed
            got = normal_equations(model, yt, new, ws, jac=not done)
        except OnAxis:
            got = None
        if got is not None and (done or got[2] <= ssr * (1 + 1e-12)
                                or (lam == 0.0 and size <= 1e-9)):
            state, (A, g, ssr, ext) = new, got
            if done:
                return state, ssr, ext, nit, True
            if lam == 0.0:
                last = size
            lam = lam / 10.0 if lam > 1e-5 else 0.0
            continue
        lam = max(1e-6, 10.0 * lam)
        if lam > 1e12:
            return state, ssr, ext, nit, False
    return state, ssr, ext, nit, False


def lockstep(model, yt, starts, *, max_iter: int = 100, tol: float = TOL):
    """Every run from ``starts`` on ``yt`` (:func:`iterate`), one iteration of each in turn,
    so that which start converges first does not depend on their order; the results,
    converged ones first, by sum of squares, and the total of their iterations."""
    runs = Runs()
    live = [iterate(model, yt, st, max_iter=max_iter, tol=tol, runs=runs) for st in starts]
    out = []
    while live:
        for it in list(live):
            try:
                next(it)
            except OnAxis:
                live.remove(it)
            except StopIteration as stop:
                live.remove(it)
                out.append(stop.value)
                if stop.value[4]:
                    runs.beat = min(runs.beat, stop.value[1])
                    runs.known.append(stop.value[0])
    return sorted(out, key=lambda r: (not r[4], r[1])), sum(r[3] for r in out)


def fit(model, yt, starts, *, max_iter: int = 100):
    """Best fit from ``starts`` (states in local coordinates) on the points ``yt``.

    ``model`` supplies ``k`` (parameters), ``setup``, ``kernel``, ``size``, ``step`` and
    ``distance`` (between two states, to tell distinct fits apart).  Every start is iterated
    (:func:`lockstep`) on the :func:`subsample` to :data:`PRE_TOL` (on all points and to
    :data:`TOL` when ``n <=`` :data:`SUBSAMPLE`); the best converged fit, and the second
    best distinct one if its sum of squares is within a factor 2, are then refined on all
    points and the one of least sum of squares is kept (converged ones first).  If no
    start converges on the subsample, or no refinement converges, every start is run on
    all points.

    Returns ``(state, ssr, ext, nit, converged)``, ``nit`` counting the iterations of every
    run; raises :class:`OnAxis` when every run hit a point on the axis.
    """
    idx = subsample(yt.shape[1])
    if idx is None:
        runs, nit = lockstep(model, yt, starts, max_iter=max_iter)
    else:
        pre, nit = lockstep(model, np.ascontiguousarray(yt[:, idx]), starts,
                            max_iter=max_iter, tol=PRE_TOL)
        chosen = []
        for r in (r for r in pre if r[4]):
            if len(chosen) == 2 or (chosen and r[1] > 2 * chosen[0][1]):
                break
            if all(model.distance(r[0], c[0]) > 1e-6 for c in chosen):
                chosen.append(r)
        runs, more = lockstep(model, yt, [r[0] for r in chosen], max_iter=max_iter)
        nit += more
        if not runs or not runs[0][4]:
            again, more = lockstep(model, yt, starts, max_iter=max_iter)
            runs = sorted(runs + again, key=lambda r: (not r[4], r[1]))
            nit += more
    if not runs:
        raise OnAxis()
    state, ssr, ext, _, ok = runs[0]
    return state, ssr, ext, nit, ok
