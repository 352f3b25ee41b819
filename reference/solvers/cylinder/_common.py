"""What the cylinder solvers share: validation, the start axis, the sequential LP on the
zone, the branch and bound over axis directions and the certificate (a cell's subset comes
from the 2-D exchange of :mod:`reference.solvers.cylinder._exchange`).

Nothing here is trusted: the certificate is checked by :func:`reference.verify`
(:mod:`reference.verifier.cylinder` holds the proof) before a result is returned.
"""

from __future__ import annotations

from fractions import Fraction
import heapq
import math
import time

import numpy as np

from reference._errors import InvalidInputError
from reference.exact.numbers import float_down, float_up, sqrt_bounds
from reference.exact.points import PointSet, validate_points
from reference.verifier.circle import slack_of
from reference.verifier.cylinder import axis_extremes, MAX_CELL_SUBSET, MAX_CELLS, MAX_LEVEL
from reference.verifier.cylinder_cells import cell_angle, cell_corners, stereo_direction
# the cells' direction geometry (also imported from here by the MI and cone solvers)
from reference.solvers.cylinder._geometry import (_cell_geometry, _chart, _disc_holds,  # noqa: F401
                                                  _holds, _sharp_hopeless, _stereo)
from reference.solvers.cylinder._exchange import _exchange_subset, _zone_2d
from reference.solvers.cylinder._highs import lp_min
from reference.solvers.cylinder._select import _extreme_order, _largest
from reference.solvers.cylinder.lp_cells import propose, propose_sharp


#: starting quadtree level of the cells (16 squares on each of the three faces)
START_LEVEL = 2


#: widest cell (sine of its angular radius) for which an LP cell is tried
LP_MAX_SIN = 1e-2


#: cells wider than this (sine of the angular radius) may take WIDE_CAP points (MZ)
WIDE_SIN = 0.1
WIDE_CAP = 14


#: largest sine of the angle from the claimed direction to a cell's corners for which a
#: cell expanded at the claimed axis with sharp sub-boxes is tried
SHARP_MAX_SIN = 4e-3


def prepare(points, name: str = "points") -> PointSet:
    """Validated 3-D points: at least 5, neither collinear nor coplanar (relative singular
    values of the centred data above ``1e-12``)."""
    ps = validate_points(points, dim=3, min_points=5, name=name)
    v = ps.values
    if _spread_is_clear(v):
        return ps
    c = v - v.mean(axis=0)
    sv = np.linalg.svd(c / max(float(np.abs(c).max()), 1e-300), compute_uv=False)
    if not sv[0] > 0:
        raise InvalidInputError(f"{name}: all {ps.n} points coincide; a cylinder needs "
                                "points that span three dimensions")
    if sv[1] <= 1e-12 * sv[0]:
        raise InvalidInputError(f"{name}: the points are collinear; a cylinder needs points "
                                "that span three dimensions")
    if sv[2] <= 1e-12 * sv[0]:
        raise InvalidInputError(f"{name}: the points are coplanar; a cylinder needs points "
                                "that span three dimensions")
    return ps


def _spread_is_clear(v) -> bool:
    """Do the centred points have relative singular values far above ``prepare``'s
    ``1e-12`` (``> 1e-3``)?  From the ``3 x 3`` scatter matrix accumulated in blocks (no
    ``N x 3`` temporary): its eigenvalues err by at most about ``n u`` of the largest
    (``1e-9`` at ``1e7`` points), so an eigenvalue ratio above ``1e-6`` is decided;
    anything closer is left to the SVD."""
    mean = v.mean(axis=0)
    S = np.zeros((3, 3))
    for s in range(0, len(v), _BLOCK):
        c = v[s:s + _BLOCK] - mean
        S += c.T @ c
    lam = np.linalg.eigvalsh(S)
    return bool(np.all(np.isfinite(lam)) and lam[-1] > 0 and lam[0] > 1e-6 * lam[-1])


def frame(a):
    """Unit ``a`` and two unit vectors completing it to an orthonormal frame (floats)."""
    a = np.asarray(a, float)
    a = a / math.sqrt(float(a @ a))
    k = int(np.argmin(np.abs(a)))
    # e1 = a x e_k, e2 = a x e1 (written out: numpy.cross costs more than the rest)
    e1 = np.zeros(3)
    e1[(k + 1) % 3], e1[(k + 2) % 3] = a[(k + 2) % 3], -a[(k + 1) % 3]
    e1 /= math.sqrt(float(e1 @ e1))
    e2 = np.array([a[1] * e1[2] - a[2] * e1[1], a[2] * e1[0] - a[0] * e1[2],
                   a[0] * e1[1] - a[1] * e1[0]])
    return a, e1, e2


def kasa(x, y):
    """Algebraic (Kasa) circle centre of 2-D points: a start, never a claim."""
    M = np.column_stack([x, y, np.ones_like(x)])
    sol = np.linalg.lstsq(M, x * x + y * y, rcond=None)[0]
    return sol[0] / 2, sol[1] / 2


def _zone_value(v, o, a, method: str) -> float:
    d, _ = distances(v, o, a)
    return float(d.max() - (d.min() if method == "MZ" else 0.0))


def distances(v, o, a):
    """Float distances of the points from the axis through ``o`` along unit ``a``, and their
    axial coordinates (large inputs in blocks that stay in cache: no ``N x 3`` temporary).

    A large input's distances are ``sqrt(x^2 + y^2)`` (a relative error of at most about
    ``2 u``, against ``numpy.hypot``'s ``u``, at a ninth of its cost) in every block whose
    largest ``x^2 + y^2`` is finite and above ``1e-280`` (no overflow, and any underflow is
    absolute, below ``1e-290`` of the block's largest); the other blocks use ``hypot``.

    Examples
    --------
    >>> rng = np.random.default_rng(0)
    >>> v = rng.normal(size=(_BLOCK + 5, 3))
    >>> for s in (1.0, 1e150, 1e-160, 1e200):   # sqrt, sqrt, hypot (underflow), hypot
    ...     d, z = distances(v * s, np.zeros(3), np.array([0.0, 0.0, 1.0]))
    ...     h = np.hypot(v[:, 0] * s, v[:, 1] * s)
    ...     print(bool(np.all(np.abs(d - h) <= 3e-16 * h) and np.all(z == v[:, 2] * s)))
    True
    True
    True
    True
    """
    a, e1, e2 = frame(a)
    n = len(v)
    if n <= _BLOCK:
        c = v - o
        return np.hypot(c @ e1, c @ e2), c @ a
    B = np.column_stack([e1, e2, a])
    d, z = np.empty(n), np.empty(n)
    for s in range(0, n, _BLOCK):
        W = (v[s:s + _BLOCK] - o) @ B
        q = d[s:s + _BLOCK]
        with np.errstate(over="ignore", under="ignore"):   # decided just below
            np.multiply(W[:, 0], W[:, 0], out=q)
            q += W[:, 1] * W[:, 1]
        if 1e-280 < float(q.max()) < math.inf:
            np.sqrt(q, out=q)
        else:
            np.hypot(W[:, 0], W[:, 1], out=q)
        z[s:s + _BLOCK] = W[:, 2]
    return d, z


_BLOCK = 1 << 15


def slp(v, o, a, method: str, iters: int = 60, active: int = 400, tol: float = 1e-17,
        trust0: float = 0.05, stall: float = 0.0):
    """Sequential LP on the linearised zone: minimise ``max d - min d`` (MZ) or ``max d``
    (MC) over the axis, with a trust region (``trust0`` times the extent at first); an
    active set of the extreme points.  A rejected step shrinks the region to a quarter, or
    to half the step when that is smaller (the step's largest coordinate relative to the
    region, at least 1/64 of it): a step well inside the region shows where the model
    fails, and the quarters in between would be rejected alike.  Stops after
    ``iters`` LPs, when the trust region is below ``tol`` times the extent, or when the LP's
    step lies inside half the region and its model value is not below the current value
    by more than ``stall`` times it (the linear model has no descent there: a stationary
    point of the sampled zone; floats, a start for the polish, never a claim)."""
    d, z = distances(v, o, a)
    val = float(d.max() - (d.min() if method == "MZ" else 0.0))
    ext = float(np.ptp(v, axis=0).max())
    trust = trust0 * ext
    for _ in range(iters):
        a, e1, e2 = frame(a)
        c = v - o
        x, y, z = c @ e1, c @ e2, c @ a
        o = o + float(z.mean()) * a
        z = z - z.mean()
        d = np.hypot(x, y)
        zs = max(float(np.abs(z).max()), 1e-300)
        k = min(active, d.size)
        idx = np.argpartition(-d, k - 1)[:k] if k < d.size else np.arange(d.size)
        if method == "MZ":
            low = np.argpartition(d, k - 1)[:k] if k < d.size else np.arange(d.size)
            idx = np.union1d(idx, low)
        dd = np.maximum(d[idx], 1e-300)
        G = -np.column_stack([x[idx], y[idx], x[idx] * z[idx], y[idx] * z[idx]]) / dd[:, None]
        m = idx.size
        if method == "MZ":
            A = np.block([[G, -np.ones((m, 1)), np.zeros((m, 1))],
                          [-G, np.zeros((m, 1)), np.ones((m, 1))]])
            b = np.concatenate([-d[idx], d[idx]])
            cost = [0, 0, 0, 0, 1, -1]
            extra = [(None, None), (None, None)]
        else:
            A = np.hstack([G, -np.ones((m, 1))])
            b = -d[idx]
            cost = [0, 0, 0, 0, 1]
            extra = [(None, None)]
        bounds = [(-trust, trust)] * 2 + [(-trust / zs, trust / zs)] * 2 + extra
        # no presolve: nothing to remove from a dense 6-column LP, and a third of its time
        s = lp_min(cost, A, b, [-math.inf if t[0] is None else t[0] for t in bounds],
                   [math.inf if t[1] is None else t[1] for t in bounds])
        if s is None:
            break
        o2 = o + s[0] * e1 + s[1] * e2
        a2 = a + s[2] * e1 + s[3] * e2
        a2 = a2 / np.linalg.norm(a2)
        d2, _ = distances(v, o2, a2)
        val2 = float(d2.max() - (d2.min() if method == "MZ" else 0.0))
        # the step's size relative to the trust region (1: on its boundary)
        frac = max(abs(s[0]) / trust, abs(s[1]) / trust, abs(s[2]) * zs / trust,
                   abs(s[3]) * zs / trust)
        model = s[4] - (s[5] if method == "MZ" else 0.0)
        descent = val - model   # the model's decrease from the current axis
        if val2 < val:
            o, a, val = o2, a2, val2
            trust = min(trust * 2, 0.05 * ext)
        else:
            # a rejected step well inside the region: the region shrinks below the step
            trust = min(trust, 2 * max(frac, 1 / 64) * trust) / 4
        if frac < 0.5 and descent <= stall * val:
            break  # the model has no descent within the region: stationary
        if trust < tol * ext:
            break
    a, _, _ = frame(a)
    return o, a


#: inputs larger than ``3 * FIT_POOL`` points are fitted on a candidate pool
FIT_POOL = 1024


def fit_axis(v, method: str, *, pool: int = FIT_POOL, rounds: int = 8):
    """The zone's axis ``(o, a, d, z)``: the start axis, the sequential LP and the polish
    (:func:`slp`, :func:`reference.solvers.cylinder.lp_cells.polish_axis`), with the float
    distances ``d`` and axial coordinates ``z`` of every point about it.

    Up to ``3 pool`` points the fit runs on all of them.  Beyond, it runs on a candidate
    pool (the ``pool`` farthest and, MZ, nearest points about the current axis, and the
    axial extremes) and touches all ``N`` points only to check it: each round one pass of
    the distances about the pool's axis; the points outside the pool's range of distances
    join the pool, until none is outside (then the pool's extremes are the data's, and the
    axis is a local optimum for all the points) or ``rounds`` are done.  The start axis is
    taken from an even sample of at most 20,000 points (a start, not a claim).

    Examples
    --------
    >>> t = np.arange(16) * np.pi / 8
    >>> v = np.array([[np.cos(a), np.sin(a), z] for z in (0.0, 1.0, 2.0) for a in t])
    >>> o, a, d, z = fit_axis(v, "MC")
    >>> bool(abs(abs(a[2]) - 1) < 1e-12 and abs(d.max() - 1) < 1e-12)
    True
    """
    from reference.solvers.cylinder._start import CLEAR_START, start_axes
    from reference.solvers.cylinder.lp_cells import polish_axis
    n = len(v)
    starts = start_axes(v[::max(1, n // 20000)])
    if starts[0][0] < CLEAR_START:
        starts = starts[:1]
    if n <= 3 * pool:
        best = None
        for _, o, a in starts:
            o, a = slp(v, o, a, method)
            o, a = polish_axis(v, o, a, method)
            val = _zone_value(v, o, a, method)
            if best is None or val < best[0]:
                best = (val, o, a)
        o, a = best[1], best[2]
        d, z = distances(v, o, a)
        return o, a, d, z
    # a first fit on an even sample, so that the pool about its axis holds the extremes
    sample = v[::max(1, n // (8 * pool))]
    best = None
    for _, o, a in starts:
        o, a = slp(sample, o, a, method, iters=40, active=150, tol=1e-6)
        val = _zone_value(sample, o, a, method)
        if best is None or val < best[0]:
            best = (val, o, a)
    o, a = best[1], best[2]
    d, z = distances(v, o, a)
    idx = np.unique(np.concatenate([_largest(d, pool), _largest(z, 8), _largest(-z, 8)]
                                   + ([_largest(-d, pool)] if method == "MZ" else [])))
    for _ in range(rounds):
        sub = v[idx]
        # from the sample's axis (or the last round's): a small first trust region
        o, a = slp(sub, o, a, method, iters=40, active=150, tol=1e-10, trust0=1e-3)
        o, a = polish_axis(sub, o, a, method)
        d, z = distances(v, o, a)
        ds = d[idx]
        out = d > ds.max()
        if method == "MZ":
            out |= d < ds.min()
        new = np.flatnonzero(out)
        if new.size == 0:
            break
        if new.size > pool:  # the worst violators first
            dev = np.maximum(d[new] - ds.max(), (ds.min() - d[new]) if method == "MZ" else 0)
            new = new[np.argpartition(-dev, pool - 1)[:pool]]
        idx = np.union1d(idx, new)
    return o, a, d, z


def exact_axis(ps: PointSet, o, a):
    """The claim's axis: offsets from data point 0 (floats, exact as given) and the float
    direction; the exact extremes about it (:func:`axis_extremes`)."""
    g = [float(x) for x in (np.asarray(o) - ps.values[0])]
    A = [float(x) for x in a]
    P = ps.exact(0)
    C = [P[j] + Fraction(g[j]) for j in range(3)]
    ext = axis_extremes(ps, C, [Fraction(x) for x in A])
    return g, A, C, ext


def root_bounds(q):
    """Floats ``lo <= sqrt(q) <= hi`` of a rational ``q >= 0``."""
    lo, hi = sqrt_bounds(q)
    return float_down(lo), float_up(hi)


def near_extremes(v, o, a, method: str, k: int = 4, d=None):
    """The points near the extremes about the found axis (within 5 % of the spread): the
    contacts a cell at the optimal direction needs in its subset (``d``: the distances
    about the axis, if already computed)."""
    if d is None:
        d, _ = distances(v, o, a)
    lo, hi = float(d.min()), float(d.max())
    band = 0.05 * (hi - lo)
    top = _extreme_order(-d, k)
    top = [int(i) for i in top if d[i] >= hi - band]
    if method == "MC":
        return top
    return top + [int(i) for i in _extreme_order(d, k) if d[i] <= lo + band]


def _pool(v, o, a, k: int = 48, d=None, z=None):
    """Points worth a place in a cell's subset: the extremes about the claimed axis, the
    extremes along it (the two ends: an oblique projection of a long cylinder is bounded
    by them) and a spread sample."""
    if d is None or z is None:
        d, z = distances(v, o, a)
    n = d.size
    if n <= 5 * k:
        return np.arange(n)
    spread = np.linspace(0, n - 1, k).astype(np.intp)
    return np.unique(np.concatenate([_extreme_order(-d, k), _extreme_order(d, k),
                                     _extreme_order(-z, k), _extreme_order(z, k), spread]))


def _estimate(v, sub, u, o, sin_d, method, value=None):
    """Float estimate of a cell's bound (which cells to split; the proof is the
    verifier's): the subset's 2-D MZC (or largest pair/triple circle) minus the
    displacement term (``value``: that 2-D value, if already known)."""
    u, e1, e2 = frame(u)
    c = v[sub] - o
    x, y, z = c @ e1, c @ e2, c @ u
    eps = float(np.abs(z).max()) * sin_d + float(np.hypot(x, y).max()) * sin_d * sin_d
    if value is not None:
        return value - (2 * eps if method == "MZ" else eps)
    Q = np.column_stack([x, y])
    if method == "MZ":
        if len(set(map(tuple, Q.tolist()))) < len(Q):  # duplicates (rare: unique costs)
            Q = np.unique(Q, axis=0)
        if len(Q) < 4:
            return -math.inf
        ranked, strip = _zone_2d(Q)
        w = min([strip[0]] + [r[0] for r in ranked])
        return w - 2 * eps
    ii, jj = np.triu_indices(len(Q), 1)
    best = float(np.hypot(*(Q[ii] - Q[jj]).T).max()) / 2
    from itertools import combinations
    T = np.array(list(combinations(range(len(Q)), 3)))
    if len(T):
        A, B, Cc = Q[T[:, 0]], Q[T[:, 1]], Q[T[:, 2]]
        a2 = ((B - Cc) ** 2).sum(1)
        b2 = ((A - Cc) ** 2).sum(1)
        c2 = ((A - B) ** 2).sum(1)
        acute = (a2 <= b2 + c2) & (b2 <= a2 + c2) & (c2 <= a2 + b2)
        cross = np.abs((B - A)[:, 0] * (Cc - A)[:, 1] - (B - A)[:, 1] * (Cc - A)[:, 0])
        with np.errstate(divide="ignore", invalid="ignore"):
            R = np.sqrt(a2 * b2 * c2) / (2 * cross)
        R = R[acute & np.isfinite(R)]
        if R.size:
            best = max(best, float(R.max()))
    return best - eps


def _cell_subset(v, pool, glob, u, method, k, centred=None):
    u, e1, e2 = frame(u)
    c = v[pool] - v[pool].mean(axis=0) if centred is None else centred
    x, y = c @ e1, c @ e2
    cx, cy = kasa(x, y)
    r = np.hypot(x - cx, y - cy)
    order = np.argsort(r)
    pick = list(pool[order[-k:]])
    if method == "MZ":
        pick += list(pool[order[:k]])
    return sorted(set(int(i) for i in pick) | set(glob))


def branch_and_bound(ps: PointSet, C, a, upper: float, glob, method: str, *,
                     max_cells: int = 6000, time_budget: float | None = None, o=None,
                     progress=None, d=None, z=None):
    """Cells covering every axis direction, split where the float estimate of the cell's
    bound is below ``upper - slack``, until every cell reaches it or a budget runs out.
    Returns the cells (the verifier proves their bounds; it reads at most
    :data:`reference.verifier.cylinder.MAX_CELLS` of them).

    ``progress``, if given, is called as ``progress(cells, max_cells, lower, upper)`` after
    the start cells and after every split: ``lower`` is the least float *estimate* of the
    cells' bounds (a cell's estimate taken as at least its parent's, which also covers it:
    so it never decreases), not the proved bound, which is the verifier's.  ``d, z``: the
    float distances and axial coordinates of every point about the claimed axis, if
    already computed (:func:`fit_axis`).
    """
    max_cells = min(max_cells, MAX_CELLS)
    v = ps.values
    slack = slack_of(ps.extent(), upper)
    target = upper - slack
    while upper - target > slack:  # as the verifier: a cell worth target closes the bracket
        target = math.nextafter(target, math.inf)
    if d is None or z is None:
        d, z = distances(v, o, a)
    pool = _pool(v, o, a, d=d, z=z)
    cpool = v[pool] - v[pool].mean(axis=0)   # the pool centred, for every cell's projection
    where = {int(t): k for k, t in enumerate(pool)}
    star = _chart(np.asarray(a, float))
    glob = sorted(set(int(i) for i in glob))
    k_sub = 4
    t0 = time.monotonic()
    of = np.array([float(x) for x in C])

    near = _extreme_order(-d, MAX_CELL_SUBSET) if method == "MC" else np.concatenate(
        [_extreme_order(-d, MAX_CELL_SUBSET // 2), _extreme_order(d, MAX_CELL_SUBSET // 2)])
    lp_sub = sorted(set(int(t) for t in near))
    hb = 1e-4 * ps.extent()
    r_max = float(d.max())
    ext = ps.extent()
    # every subset is drawn from the pool: |p - C| over it bounds |z| and |w| of _estimate
    rho_pool = float(np.sqrt(((v[pool] - of) ** 2).sum(axis=1)).max())
    X_star, Y_star = _stereo(a)
    u_star = stereo_direction(Fraction(X_star), Fraction(Y_star))
    uf_star = np.array([float(t) for t in u_star])
    sharp_fail = [math.inf]
    sharp_miss = []   # (angle, first box's shortfall) of the failed sharp proposals

    def evaluate(f, k, i, j):
        X, Y, u, sin_d = _cell_geometry(f, k, i, j, star)
        if not math.isfinite(sin_d):
            return -math.inf, [f, k, i, j, X, Y, list(glob)]
        if _disc_holds(u, sin_d, uf_star):
            # no first-order bound of this cell can reach the target (_disc_holds): only
            # an LP or sharp part can close it, else it is split; its estimate is that of
            # a first-order bound whose 2-D value is the claim's
            loss = (2 if method == "MZ" else 1) * rho_pool * (sin_d + sin_d * sin_d)
            return _near_claim(f, k, i, j, X, Y, u, sin_d, upper - loss,
                               [f, k, i, j, X, Y, _cell_subset(v, pool, glob, u, method,
                                                               k_sub, cpool)])
        # the exchange's small subset first (the verifier's cost grows as its size^4)
        first = _cell_subset(v, pool, [], u, method, 3 if method == "MZ" else 2, cpool)
        # a 2-D value this far above the target closes the cell whatever the rest of the
        # pool: the displacement over the pool (an upper bound of the subset's) and a
        # margin of 1e-9 D for the float estimate against the verifier's rigorous bound
        enough = target + (2 if method == "MZ" else 1) * (
            rho_pool * (sin_d + sin_d * sin_d)) + 1e-9 * ext
        sub, value = _exchange_subset(v, pool, u, method, first, with_value=True,
                                      enough=enough, centred=cpool, where=where)
        lb, cell = _estimate(v, sub, u, of, sin_d, method, value), [f, k, i, j, X, Y, sub]
        if lb >= target:
            return lb, cell
        if value is None:  # the exchange stopped short of the pool's 2-D value
            short = sub
            if method == "MZ" and sin_d > WIDE_SIN:
                # a wide cell: the exchange goes on to WIDE_CAP points (a 14-point cell
                # verifies in about the time of two 10-point cells, its four children
                # cost four)
                sub, value = _exchange_subset(v, pool, u, method, short, cap=WIDE_CAP,
                                              rounds=12, with_value=True, enough=enough,
                                              centred=cpool, where=where)
                est = _estimate(v, sub, u, of, sin_d, method, value)
                if est > lb:
                    lb, cell = est, [f, k, i, j, X, Y, sub]
                if lb >= target:
                    return lb, cell
        return _near_claim(f, k, i, j, X, Y, u, sin_d, lb, cell)

    def _near_claim(f, k, i, j, X, Y, u, sin_d, lb, cell):
        # a cell near the claimed direction: expanded at the claimed axis, with sharp
        # sub-boxes (a failure at one angle skips the cells at least that far)
        reach = min(SHARP_MAX_SIN, sharp_fail[0])
        near_star = math.acos(min(abs(float(u @ uf_star)), 1.0)) < math.asin(
            min(sin_d, 1.0)) + 2 * reach  # in floats first: the exact angle costs more
        ang = cell_angle(u_star, cell_corners(f, k, i, j)) if near_star else None
        if ang is not None and float(ang[0]) < reach and not _sharp_hopeless(
                sharp_miss, float(ang[0])):
            trace = []
            got = propose_sharp(ps, [f, k, i, j, X_star, Y_star, lp_sub], C, method, target,
                                slack, r_max, trace)
            if got is not None and got[0] >= target:
                return got
            sharp_fail[0] = min(sharp_fail[0], float(ang[0]))
            sharp_miss.extend((float(ang[0]), m) for m in trace)
            if got is not None and got[0] > lb:
                lb, cell = got
        # an LP cell holding the claimed direction is worth at most about the claim, so
        # its margin is at most the slack: no use solving it while its curvature term
        # R T^2 / 2 (lp_cells.propose) is beyond that
        if lb < target and sin_d < LP_MAX_SIN and not (
                _holds(f, k, i, j, star) and r_max * sin_d * sin_d / 2 >= slack / 3):
            got = propose(ps, [f, k, i, j, X, Y, lp_sub], C, method, target, slack, hb)
            if got is not None and got[0] > lb:
                return got
        return lb, cell

    # heap entries: (own estimate, tie-break, cell, estimate inherited from the ancestors)
    heap = []
    side = 1 << START_LEVEL
    for f in range(3):
        for i in range(side):
            for j in range(side):
                lb, cell = evaluate(f, START_LEVEL, i, j)
                heapq.heappush(heap, (lb, len(heap), cell, lb))
    count = len(heap)

    def report():
        if progress is not None:
            progress(len(heap), max_cells, min(min(e[3] for e in heap), upper), upper)

    report()
    while heap and heap[0][0] < target:
        if len(heap) + 3 > max_cells or (time_budget is not None
                                         and time.monotonic() - t0 > time_budget):
            break
        lb, _, cell, inherited = heapq.heappop(heap)
        f, k, i, j = cell[:4]
        if k >= MAX_LEVEL:
            heapq.heappush(heap, (lb, count, cell, inherited))
            break
        for di in (0, 1):
            for dj in (0, 1):
                count += 1
                lb2, c2 = evaluate(f, k + 1, 2 * i + di, 2 * j + dj)
                heapq.heappush(heap, (lb2, count, c2, max(lb2, inherited)))
        report()
    return [e[2] for e in heap]
