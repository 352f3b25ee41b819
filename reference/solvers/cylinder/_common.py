"""What the cylinder solvers share: validation, the start axis, the sequential LP on the
zone, the branch and bound over axis directions and the certificate.

Nothing here is trusted: the certificate is checked by :func:`reference.verify`
(:mod:`reference.verifier.cylinder` holds the proof) before a result is returned.
"""

from __future__ import annotations

import heapq
import math
import time

import numpy as np

from reference._errors import InvalidInputError
from reference.exact.numbers import float_down, float_up, sqrt_bounds
from reference.exact.points import PointSet, validate_points
from reference.verifier.circle import slack_of
from reference.verifier.cylinder import axis_extremes, MAX_CELL_SUBSET, MAX_CELLS, MAX_LEVEL
from reference.solvers.cylinder.lp_cells import propose


#: starting quadtree level of the cells (16 squares on each of the three faces)
START_LEVEL = 2


#: widest cell (sine of its angular radius) for which an LP cell is tried
LP_MAX_SIN = 1e-2


def prepare(points, name: str = "points") -> PointSet:
    """Validated 3-D points: at least 5, neither collinear nor coplanar (relative singular
    values of the centred data above ``1e-12``)."""
    ps = validate_points(points, dim=3, min_points=5, name=name)
    v = ps.values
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


def frame(a):
    """Unit ``a`` and two unit vectors completing it to an orthonormal frame (floats)."""
    a = np.asarray(a, float) / np.linalg.norm(a)
    t = np.zeros(3)
    t[int(np.argmin(np.abs(a)))] = 1.0
    e1 = np.cross(a, t)
    e1 /= np.linalg.norm(e1)
    return a, e1, np.cross(a, e1)


def kasa(x, y):
    """Algebraic (Kasa) circle centre of 2-D points: a start, never a claim."""
    M = np.column_stack([x, y, np.ones_like(x)])
    sol = np.linalg.lstsq(M, x * x + y * y, rcond=None)[0]
    return sol[0] / 2, sol[1] / 2


def start_axis(v):
    """The principal axis of the centred data whose projection is most nearly a circle
    (least relative Kasa residual): the axis of a long or a short cylinder alike."""
    o = v.mean(axis=0)
    c = v - o
    _, vecs = np.linalg.eigh(c.T @ c)
    best = None
    for k in range(3):
        a, e1, e2 = frame(vecs[:, k])
        x, y = c @ e1, c @ e2
        cx, cy = kasa(x, y)
        r = np.hypot(x - cx, y - cy)
        score = float(r.std() / max(r.mean(), 1e-300))
        if best is None or score < best[0]:
            best = (score, o + cx * e1 + cy * e2, a)
    return best[1], best[2]


def distances(v, o, a):
    """Float distances of the points from the axis through ``o`` along unit ``a``."""
    a, e1, e2 = frame(a)
    c = v - o
    return np.hypot(c @ e1, c @ e2), c @ a


def slp(v, o, a, method: str, iters: int = 60, active: int = 400):
    """Sequential LP on the linearised zone: minimise ``max d - min d`` (MZ) or ``max d``
    (MC) over the axis, with a trust region; an active set of the extreme points."""
    from scipy.optimize import linprog
    d, z = distances(v, o, a)
    val = float(d.max() - (d.min() if method == "MZ" else 0.0))
    ext = float(np.ptp(v, axis=0).max())
    trust = 0.05 * ext
    for _ in range(iters):
        a, e1, e2 = frame(a)
        c = v - o
        x, y, z = c @ e1, c @ e2, c @ a
        o = o + float(z.mean()) * a
        z = z - z.mean()
        d = np.hypot(x, y)
        k = min(active, d.size)
        idx = np.argpartition(-d, k - 1)[:k] if k < d.size else np.arange(d.size)
        if method == "MZ":
            low = np.argpartition(d, k - 1)[:k] if k < d.size else np.arange(d.size)
            idx = np.union1d(idx, low)
        dd = np.maximum(d[idx], 1e-300)
        G = -np.column_stack([x[idx], y[idx], x[idx] * z[idx], y[idx] * z[idx]]) / dd[:, None]
        zs = max(float(np.abs(z).max()), 1e-300)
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
        res = linprog(cost, A_ub=A, b_ub=b, bounds=bounds, method="highs")
        if res.status != 0:
            break
        s = res.x
        o2 = o + s[0] * e1 + s[1] * e2
        a2 = a + s[2] * e1 + s[3] * e2
        a2 = a2 / np.linalg.norm(a2)
        d2, _ = distances(v, o2, a2)
        val2 = float(d2.max() - (d2.min() if method == "MZ" else 0.0))
        if val2 < val:
            o, a, val = o2, a2, val2
            trust = min(trust * 2, 0.05 * ext)
        else:
            trust /= 4
        if trust < 1e-17 * ext:
            break
    a, _, _ = frame(a)
    return o, a


def exact_axis(ps: PointSet, o, a):
    """The claim's axis: offsets from data point 0 (floats, exact as given) and the float
    direction; the exact extremes about it (:func:`axis_extremes`)."""
    g = [float(x) for x in (np.asarray(o) - ps.values[0])]
    A = [float(x) for x in a]
    from fractions import Fraction
    P = ps.exact(0)
    C = [P[j] + Fraction(g[j]) for j in range(3)]
    ext = axis_extremes(ps, C, [Fraction(x) for x in A])
    return g, A, C, ext


def root_bounds(q):
    """Floats ``lo <= sqrt(q) <= hi`` of a rational ``q >= 0``."""
    lo, hi = sqrt_bounds(q)
    return float_down(lo), float_up(hi)


def _chart(u):
    """Face and chart coordinates of the line of unit ``u``."""
    f = int(np.argmax(np.abs(u)))
    w = u / u[f]
    return f, [float(w[k]) for k in range(3) if k != f]


def _stereo(u):
    u = np.asarray(u, float)
    u = u / np.linalg.norm(u)
    if u[2] < 0:
        u = -u
    return float(u[0] / (1 + u[2])), float(u[1] / (1 + u[2]))


def _cell_direction(f, k, i, j, star):
    side = 2.0 / (1 << k)
    s_lo, t_lo = -1 + i * side, -1 + j * side
    fs, (ss, ts) = star
    if fs == f and s_lo <= ss <= s_lo + side and t_lo <= ts <= t_lo + side:
        v = [ss, ts]
    else:
        v = [s_lo + side / 2, t_lo + side / 2]
    v.insert(f, 1.0)
    return _stereo(v)


def near_extremes(v, o, a, method: str, k: int = 4):
    """The points near the extremes about the found axis (within 5 % of the spread): the
    contacts a cell at the optimal direction needs in its subset."""
    d, _ = distances(v, o, a)
    lo, hi = float(d.min()), float(d.max())
    band = 0.05 * (hi - lo)
    order = np.argsort(d)
    top = [int(i) for i in order[::-1][:k] if d[i] >= hi - band]
    if method == "MC":
        return top
    return top + [int(i) for i in order[:k] if d[i] <= lo + band]


def _pool(v, o, a, k: int = 48):
    """Points worth a place in a cell's subset: the extremes about the claimed axis and a
    spread sample."""
    d, _ = distances(v, o, a)
    n = d.size
    if n <= 3 * k:
        return np.arange(n)
    top = np.argpartition(-d, k - 1)[:k]
    bot = np.argpartition(d, k - 1)[:k]
    spread = np.linspace(0, n - 1, k).astype(np.intp)
    return np.unique(np.concatenate([top, bot, spread]))


def _estimate(v, sub, u, o, sin_d, method):
    """Float estimate of a cell's bound (which cells to split; the proof is the
    verifier's): the subset's 2-D MZC (or largest pair/triple circle) minus the
    displacement term."""
    from reference.solvers.circle.mzc import _mzc_on_subset
    u, e1, e2 = frame(u)
    c = v[sub] - o
    x, y, z = c @ e1, c @ e2, c @ u
    eps = float(np.abs(z).max()) * sin_d + float(np.hypot(x, y).max()) * sin_d * sin_d
    Q = np.column_stack([x, y])
    if method == "MZ":
        Q = np.unique(Q, axis=0)
        if len(Q) < 4:
            return -math.inf
        ranked, strip = _mzc_on_subset(Q, top=1)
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


def _cell_geometry(f, k, i, j, star):
    """The cell's direction (stereographic floats) and the sine of its angular radius."""
    from fractions import Fraction
    from reference.verifier.cylinder import cell_angle, cell_corners, stereo_direction
    X, Y = _cell_direction(f, k, i, j, star)
    u = stereo_direction(Fraction(X), Fraction(Y))
    ang = cell_angle(u, cell_corners(f, k, i, j))
    sin_d = math.inf if ang is None else float(ang[0]) * (1 + 1e-9)
    return X, Y, np.array([float(t) for t in u]), sin_d


def _cell_subset(v, pool, glob, u, method, k):
    u, e1, e2 = frame(u)
    c = v[pool] - v[pool].mean(axis=0)
    x, y = c @ e1, c @ e2
    cx, cy = kasa(x, y)
    r = np.hypot(x - cx, y - cy)
    order = np.argsort(r)
    pick = list(pool[order[-k:]])
    if method == "MZ":
        pick += list(pool[order[:k]])
    return sorted(set(int(i) for i in pick) | set(glob))


def branch_and_bound(ps: PointSet, C, a, upper: float, glob, method: str, *,
                     max_cells: int = 6000, time_budget: float | None = None, o=None):
    """Cells covering every axis direction, split where the float estimate of the cell's
    bound is below ``upper - slack``, until every cell reaches it or a budget runs out.
    Returns the cells (the verifier proves their bounds; it reads at most
    :data:`reference.verifier.cylinder.MAX_CELLS` of them)."""
    max_cells = min(max_cells, MAX_CELLS)
    v = ps.values
    slack = slack_of(ps.extent(), upper)
    target = upper - slack
    while upper - target > slack:  # as the verifier: a cell worth target closes the bracket
        target = math.nextafter(target, math.inf)
    pool = _pool(v, o, a)
    star = _chart(np.asarray(a, float))
    glob = sorted(set(int(i) for i in glob))
    k_sub = 4
    t0 = time.monotonic()
    of = np.array([float(x) for x in C])

    d_claim, _ = distances(v, o, a)
    order = np.argsort(d_claim)
    near = order[::-1][:MAX_CELL_SUBSET] if method == "MC" else np.concatenate(
        [order[::-1][:MAX_CELL_SUBSET // 2], order[:MAX_CELL_SUBSET // 2]])
    lp_sub = sorted(set(int(t) for t in near))
    hb = 1e-4 * ps.extent()

    def evaluate(f, k, i, j):
        X, Y, u, sin_d = _cell_geometry(f, k, i, j, star)
        if not math.isfinite(sin_d):
            return -math.inf, [f, k, i, j, X, Y, list(glob)]
        # a small subset first (the verifier's cost grows as its size^4), the full one if
        # the small one does not reach the target
        lb, cell = -math.inf, None
        for sub in (_cell_subset(v, pool, [], u, method, 3),
                    _cell_subset(v, pool, glob, u, method, k_sub)):
            est = _estimate(v, sub, u, of, sin_d, method)
            if cell is None or est > lb:
                lb, cell = est, [f, k, i, j, X, Y, sub]
            if lb >= target:
                return lb, cell
        if lb < target and sin_d < LP_MAX_SIN:
            got = propose(ps, [f, k, i, j, X, Y, lp_sub], C, method, target, slack, hb)
            if got is not None and got[0] > lb:
                return got
        return lb, cell

    heap = []
    side = 1 << START_LEVEL
    for f in range(3):
        for i in range(side):
            for j in range(side):
                lb, cell = evaluate(f, START_LEVEL, i, j)
                heapq.heappush(heap, (lb, len(heap), cell))
    count = len(heap)
    while heap and heap[0][0] < target:
        if len(heap) + 3 > max_cells or (time_budget is not None
                                         and time.monotonic() - t0 > time_budget):
            break
        lb, _, cell = heapq.heappop(heap)
        f, k, i, j = cell[:4]
        if k >= MAX_LEVEL:
            heapq.heappush(heap, (lb, count, cell))
            break
        for di in (0, 1):
            for dj in (0, 1):
                count += 1
                lb2, c2 = evaluate(f, k + 1, 2 * i + di, 2 * j + dj)
                heapq.heappush(heap, (lb2, count, c2))
    return [c for _, _, c in heap]
