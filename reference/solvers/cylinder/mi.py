"""The maximum inscribed cylinder of a bore (ISO 14405-1 GN; ASME Y14.5.1M 5.4.3) as a
certified bracket; the proof is in :mod:`reference.verifier.cylinder_mi`.

The axis: from the start axis of the other cylinder solvers, a sequential LP on the
linearised distances maximises the least distance (trust region, scaled variables, an active
set of the nearest points).  The cells: a branch and bound over axis directions that splits
the cell with the largest upper bound; each cell's subset grows by exchange (the data point
nearest to the centre where the subset leaves the largest empty circle joins it).  Near the
optimum and on a short bore's far cells an LP cell (:mod:`reference.solvers.cylinder.mi_lp`)
keeps the offset and tilt as variables; where its box limits it gets the sharp part (16
sub-boxes about the subset's local optimum, :mod:`reference.verifier.cylinder_mi_sharp`).
Nothing here is trusted: :func:`reference.verify` checks the certificate before it is
returned.
"""

from __future__ import annotations

from fractions import Fraction
import heapq
import math
import time

import numpy as np

from reference._errors import InvalidInputError
from reference.exact.numbers import float_up
from reference.solvers.cylinder._common import (_cell_geometry, _chart, distances, exact_axis,
                                                frame, kasa, prepare, root_bounds, START_LEVEL)
from reference.solvers.cylinder._start import start_axis
from reference.solvers.cylinder.mi_lp import _inside, _lp_part, _lp_weights, _region_max, _uframe
from reference.solvers.gaussian.common import signed_unit
from reference.solvers.results3d import CylinderResult
from reference.verifier.certificate import Certificate, verify
from reference.verifier.circle import gap_closed, slack_of
from reference.verifier.cylinder import MAX_CELLS, MAX_LEVEL
from reference.verifier.cylinder_mi import (G_DIRS, MAX_MI_CELL_SUBSET, spread_points,
                                            tetra_contains)


#: widest cell (sine of its angular radius) for which an LP cell is tried (with the
#: region's multipliers an LP cell also bounds the far cells of a short bore, whose
#: largest empty circle sits on the boundary of the projected hull)
LP_MAX_SIN = 0.3


#: most points the start's short sequential LPs run on (an even sample above it)
START_SAMPLE = 20_000


def slp_inscribed(v, o, a, iters: int = 200, active: int = 200):
    """Sequential LP: maximise ``min_i d(p_i, L)`` over the axis ``L`` (offset and tilt,
    linearised, trust region), from the axis through ``o`` along ``a``; returns ``(o,
    a)`` with ``o`` the projection of the centroid of the data.

    Examples
    --------
    >>> t = np.arange(12) * np.pi / 6
    >>> v = np.array([[np.cos(s), np.sin(s), z] for z in (-1.0, 1.0) for s in t])
    >>> o, a = slp_inscribed(v, np.array([0.05, 0.0, 0.0]), np.array([0.02, 0.0, 1.0]))
    >>> bool(np.abs(o[:2]).max() < 1e-9 and abs(a[0] / a[2]) < 1e-9)
    True
    """
    from scipy.optimize import linprog
    d, _ = distances(v, o, a)
    val = float(d.min())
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
        idx = np.argpartition(d, k - 1)[:k] if k < d.size else np.arange(d.size)
        dd = np.maximum(d[idx], 1e-300)
        zs = max(float(np.abs(z).max()), 1e-300)
        hw = np.array([trust, trust, trust / zs, trust / zs])
        G = -np.column_stack([x[idx], y[idx], x[idx] * z[idx], y[idx] * z[idx]]) / dd[:, None]
        d0 = float(d[idx].min())
        # maximise eta: d0 + trust * eta <= d_i + (G hw) xi, xi in [-1, 1]^4 (scaled)
        A = np.hstack([-(G * hw) / trust, np.ones((idx.size, 1))])
        b = (d[idx] - d0) / trust
        res = linprog([0, 0, 0, 0, -1], A_ub=A, b_ub=b,
                      bounds=[(-1, 1)] * 4 + [(None, None)], method="highs")
        if res.status != 0:
            break
        s = res.x[:4] * hw
        o2 = o + s[0] * e1 + s[1] * e2
        a2 = a + s[2] * e1 + s[3] * e2
        a2 = a2 / np.linalg.norm(a2)
        d2, _ = distances(v, o2, a2)
        val2 = float(d2.min())
        if val2 > val:
            o, a, val = o2, a2, val2
            trust = min(trust * 2, 0.05 * ext)
        else:
            trust /= 4
        if trust < 1e-17 * ext:
            break
    a, _, _ = frame(a)
    c = v - o
    return o + float((c @ a).mean()) * a, a


def _start(v):
    """The best of short sequential LPs from the three principal axes (each through the
    Kasa centre of the projections), from :func:`start_axis` and from the three most
    circular projections among 64 directions spread over the half sphere: a short bore's
    most circular projection need not be along its axis, and for a length near ``sqrt 6``
    radii the inertia tensor is nearly isotropic (its axes are then arbitrary).  Above
    :data:`START_SAMPLE` points the short LPs run on an even sample (the full sequential
    LP that follows refines the chosen start on every point)."""
    vs = v[::-(-len(v) // START_SAMPLE)]
    c = v - v.mean(axis=0)
    _, vecs = np.linalg.eigh(c.T @ c)
    starts = [start_axis(v)]
    for k in range(3):
        a, e1, e2 = frame(vecs[:, k])
        cx, cy = kasa(c @ e1, c @ e2)
        starts.append((v.mean(axis=0) + cx * e1 + cy * e2, a))
    # a Fibonacci spiral on the half sphere; each direction scored on <= 2048 points by the
    # relative spread of the radii about the projections' Kasa centre
    k = np.arange(64) + 0.5
    zz = k / 64
    ph = np.pi * (1 + 5 ** 0.5) * k
    dirs = np.column_stack([np.sqrt(1 - zz * zz) * np.cos(ph), np.sqrt(1 - zz * zz) * np.sin(ph),
                            zz])
    cs = c[::max(1, len(c) // 2048)]
    scored = []
    for u in dirs:
        a, e1, e2 = frame(u)
        x, y = cs @ e1, cs @ e2
        cx, cy = kasa(x, y)
        rr = np.hypot(x - cx, y - cy)
        scored.append((float(rr.std() / max(float(rr.mean()), 1e-300)), cx, cy, e1, e2, a))
    scored.sort(key=lambda t: t[0])
    for _, cx, cy, e1, e2, a in scored[:3]:
        starts.append((v.mean(axis=0) + cx * e1 + cy * e2, a))
    best = None
    for o, a in starts:
        o, a = slp_inscribed(vs, o, a, iters=25)
        val = float(distances(vs, o, a)[0].min())
        if best is None or val > best[0]:
            best = (val, o, a)
    return best[1], best[2]


def _tetrahedron(ps, v, C):
    """Four data points whose closed tetrahedron holds the exact point ``C`` (checked
    exactly); ``None`` when none is found (``C`` outside the hull).

    A convex combination of a sample (then of every point) with at most four nonzero
    weights (a vertex of the LP ``sum l_i p_i = C, sum l_i = 1, l >= 0``, Caratheodory),
    padded with points on either side of its span when ``C`` lies on a face or an edge."""
    from scipy.optimize import linprog
    Cf = np.array([float(t) for t in C])
    n = v.shape[0]
    dirs = np.vstack([np.eye(3), -np.eye(3), np.random.default_rng(0).normal(size=(120, 3))])
    ext = np.unique(np.concatenate([np.argmax(v @ dirs.T, axis=0),
                                    np.arange(0, n, max(1, n // 200))]))
    for idx in (ext, np.arange(n)):
        q = v[idx] - Cf
        scale = max(float(np.abs(q).max()), 1e-300)
        res = linprog(np.zeros(len(idx)), A_eq=np.vstack([(q / scale).T, np.ones(len(idx))]),
                      b_eq=[0, 0, 0, 1], bounds=(0, None), method="highs")
        if res.status != 0:
            continue
        sup = [int(idx[t]) for t in np.argsort(-res.x)[:4] if res.x[t] > 1e-13]
        if len(sup) == 4 and tetra_contains(ps, sup, C):
            return sup
        base = sup[:3]
        # pad: the points farthest on either side of (or from) the support's span
        d = v - v[base[0]]
        if len(base) == 3:
            nrm = np.cross(v[base[1]] - v[base[0]], v[base[2]] - v[base[0]])
            key = d @ nrm
        else:
            key = np.linalg.norm(d, axis=1)
        extra = [int(t) for t in np.concatenate([np.argsort(key)[:3], np.argsort(-key)[:3]])]
        from itertools import combinations
        pool = list(dict.fromkeys(base + extra))
        for tet in combinations(pool, 4):
            if set(base) <= set(tet) and tetra_contains(ps, list(tet), C):
                return list(tet)
    return None


class _Cells:
    """The float model of the cells: projections, regions and subsets (an estimate of the
    verifier's bound, which decides nothing)."""

    def __init__(self, v, C, o, contacts):
        self.v = v
        self.D = v - np.array([float(t) for t in C])
        self.rho = float(np.sqrt((self.D ** 2).sum(1)).max()) * (1 + 1e-12)
        self.star = _chart(np.asarray(o[1], float))
        self.contacts = list(contacts)
        self._mean = self.D.mean(axis=0)

    def _support(self, Px, Py):
        """``max_i g_k . P_i`` for the 16 directions of :data:`G_DIRS` (an estimate: the
        verifier computes its own bounds) from one ``8 x n`` product: the antipodal pairs
        are exact negatives, so the last eight are the first eight's minima negated."""
        X = G_DIRS[:8] @ np.vstack([Px, Py])
        return np.concatenate([X.max(axis=1), -X.min(axis=1)])

    def evaluate(self, f, k, i, j, target):
        X, Y, u, sin_d = _cell_geometry(f, k, i, j, self.star)
        if not math.isfinite(sin_d):
            return math.inf, [f, k, i, j, X, Y, list(self.contacts[:MAX_MI_CELL_SUBSET])]
        e1, e2 = _uframe(u)
        Px, Py = self.D @ e1, self.D @ e2
        P = np.column_stack([Px, Py])
        self._w = self.D @ u
        self._sup = self._support(Px, Py)
        self._inner = np.array([self._mean @ e1, self._mean @ e2])
        z, w = np.abs(self._w), np.sqrt(Px * Px + Py * Py)
        if not np.isfinite(w).all():  # squares beyond the float range
            w = np.hypot(Px, Py)
        omc = sin_d * sin_d
        b = self._sup + self.rho * (sin_d + omc) * (1 + 1e-9)
        b = b + 1e-12 * float(np.abs(b).max())
        # start: the contacts, the points nearest the axis' trace, a farthest-point sample
        r0 = w
        near4 = np.argpartition(r0, 3)[:4] if len(r0) > 4 else np.arange(len(r0))
        sub = list(dict.fromkeys(self.contacts + [int(t) for t in near4[np.argsort(r0[near4])]]))
        # the farthest-point sample runs on at most ~4096 points (all of them below that)
        pool = np.arange(0, len(P), max(1, len(P) // 4096))
        Pp = P[pool]
        far = np.full(len(pool), np.inf)
        for t in sub:
            far = np.minimum(far, np.hypot(*(Pp - P[t]).T))
        while len(sub) < 8:
            t = int(pool[int(np.argmax(far))])
            sub.append(t)
            far = np.minimum(far, np.hypot(*(Pp - P[t]).T))
        best = (math.inf, None)
        while True:
            S = np.array(sorted(set(sub[:MAX_MI_CELL_SUBSET])))
            eps = float((z[S] * sin_d + w[S] * omc).max())
            Q = spread_points(P[S])
            val, at = _region_max(Q, b)
            val += eps
            if val < best[0]:
                best = (val, [f, k, i, j, X, Y, [int(t) for t in S]], at)
            if val <= target or at is None or len(sub) >= MAX_MI_CELL_SUBSET:
                break
            # the nearest point by squared distance on the contiguous columns (hypot on
            # the (n, 2) array cost ~20x more)
            d2 = (Px - at[0]) ** 2 + (Py - at[1]) ** 2
            t = int(np.argmin(d2))
            if not math.isfinite(d2[t]):  # squares beyond the float range
                t = int(np.argmin(np.hypot(Px - at[0], Py - at[1])))
            if t in sub:
                break
            sub.append(t)
        if best[0] > target and sin_d < LP_MAX_SIN and best[2] is not None:
            lp = self._lp_cell(P, Px, Py, best[1], best[2], sin_d, target)
            if lp is not None and lp[0] < best[0]:
                return lp
        return best[:2]

    def _lp_cell(self, P, Px, Py, cell, at, sin_d, target):
        """The best LP cell over a few box sizes, ``(bound estimate, cell)``, or ``None``;
        the subset grows by exchange (the point nearest the LP's optimal axis joins)."""
        T = sin_d / math.sqrt(1 - sin_d * sin_d) * (1 + 1e-9)
        W = self._w  # signed axial coordinates along u0 (the verifier's w)
        b = self._sup + self.rho * T * (1 + 1e-9)
        b = b + 1e-12 * float(np.abs(b).max())
        best = None
        sub = list(cell[6])
        inner_pt = self._inner
        for mult in (1.0, 4.0):
            for _ in range(4):
                S = np.array(sorted(set(sub)))
                A3 = np.column_stack([P[S], W[S]])
                wmax = float(np.abs(A3[:, 2]).max())
                H = mult * max(wmax * T, 1e-300)
                cbar = _inside(np.asarray(at, float), b, inner_pt)
                got = _lp_weights(A3, cbar, H, T, None, b)
                for _ in range(6):  # move the box to the LP's optimum until it is inside
                    if got is None or np.abs(got[2]).max() < 0.5 * H:
                        break
                    cbar = _inside(cbar + got[2], b, inner_pt)
                    got = _lp_weights(A3, cbar, H, T, None, b)
                if got is None:
                    break
                inner, lam, dl, tau, _ = got
                part = _lp_part(A3, cbar, H, T, spread_points(P[S]), b, target)
                if part is None:
                    break
                val, lp, far = part
                if best is None or val < best[0]:
                    best = (val, list(cell[:6]) + [[int(t) for t in S], lp])
                if val <= target or len(sub) >= MAX_MI_CELL_SUBSET:
                    break
                if far is not None:
                    # the far part (first order beyond the box) limits: the point nearest
                    # its largest candidate joins, as in the first-order exchange
                    j = int(np.argmin((Px - far[0]) ** 2 + (Py - far[1]) ** 2))
                else:
                    rho2 = ((Px - (cbar[0] + dl[0]) - W * tau[0]) ** 2
                            + (Py - (cbar[1] + dl[1]) - W * tau[1]) ** 2)
                    j = int(np.argmin(rho2))
                    if not math.sqrt(rho2[j]) < inner:
                        break
                if j in sub:
                    break
                sub.append(j)
            if best is not None and best[0] <= target:
                break
        return best


def _branch_and_bound(model, target, max_cells, time_budget):
    t0 = time.monotonic()
    heap = []
    count = 0
    side = 1 << START_LEVEL
    for f in range(3):
        for i in range(side):
            for j in range(side):
                ub, cell = model.evaluate(f, START_LEVEL, i, j, target)
                heapq.heappush(heap, (-ub, count, cell))
                count += 1
    while heap and -heap[0][0] > target:
        if len(heap) + 3 > max_cells or (time_budget is not None
                                         and time.monotonic() - t0 > time_budget):
            break
        ub, _, cell = heapq.heappop(heap)
        f, k, i, j = cell[:4]
        if k >= MAX_LEVEL:
            heapq.heappush(heap, (ub, count, cell))
            break
        for di in (0, 1):
            for dj in (0, 1):
                count += 1
                ub2, c2 = model.evaluate(f, k + 1, 2 * i + di, 2 * j + dj, target)
                heapq.heappush(heap, (-ub2, count, c2))
    return [c for _, _, c in heap]


def maximum_inscribed_cylinder(points, *, max_cells: int = 400,
                               time_budget: float | None = None) -> CylinderResult:
    """The largest cylinder empty of points whose axis meets the points' convex hull (a
    bore's mating size).

    Maximises ``min_i d(p_i, L)`` over lines ``L`` meeting ``conv(P)`` (ISO 14405-1 GN
    maximum inscribed size; ASME Y14.5.1M-1994 5.4.3; for each direction, the maximum
    inscribed circle of the projected points with its centre in their hull, ISO 12181-1
    3.3.4).  Not convex over directions: ``bounds = (lower, upper)`` is a bracket proved by
    the verifier, ``lower`` the radius of the stated cylinder (no point inside it, its axis
    point in a tetrahedron of data points, exactly) and ``upper`` the largest bound of the
    cells covering every axis direction (docs/cylinders.md).  ``certified`` when ``upper -
    lower`` is within the slack ``1e-12 min(r, D) + 64 u D``.

    Parameters
    ----------
    points : array_like, shape (n, 3), or PointSet
        At least 5 points, neither collinear nor coplanar, around an axis.
    max_cells : int
        Most cells of the branch and bound (at most 1000, the verifier's limit).
    time_budget : float, optional
        Seconds at most for the branch and bound (``None``: no limit, so that the result
        depends on the data and ``max_cells`` only).

    Returns
    -------
    CylinderResult
        ``method="MI"``, ``radius`` the stated radius (``bounds[0]``), ``r_outer`` the
        largest distance from its axis, ``form = r_outer - radius``, ``contacts_inner``
        the nearest points.

    Raises
    ------
    InvalidInputError
        Fewer than 5 points, collinear or coplanar points, non-finite values, or no axis
        found that meets the convex hull.

    Examples
    --------
    >>> import numpy as np, reference
    >>> rng = np.random.default_rng(0)
    >>> t, h = rng.uniform(0, 2 * np.pi, 60), rng.uniform(0, 3, 60)
    >>> r = 2 + 1e-3 * np.cos(3 * t)                   # a three-lobed bore
    >>> pts = np.column_stack([r * np.cos(t), r * np.sin(t), h])
    >>> res = reference.maximum_inscribed_cylinder(pts, max_cells=400)
    >>> res.verdict.value, bool(1.998 < res.radius < 2.0), len(res.contacts_inner)
    ('certified', True, 1)
    >>> lo, hi = res.bounds; bool(lo == res.radius and hi - lo < 1e-11)
    True
    """
    ps = prepare(points)
    v = ps.values
    o, a = _start(v)
    o, a = slp_inscribed(v, o, a)
    g, A, C, ext = exact_axis(ps, o, a)
    if ext is None:
        raise RuntimeError("the nearest points could not be decided")  # pragma: no cover
    M, _, m, near = ext
    tet = _tetrahedron(ps, v, C)
    if tet is None:
        raise InvalidInputError("points: no axis found that meets the convex hull of the "
                                "points; a maximum inscribed cylinder needs points around "
                                "an axis (a bore)")
    r = root_bounds(m)[0]
    slack = slack_of(ps.extent(), r)
    target = r + slack
    while not gap_closed(target, r, slack):
        target = math.nextafter(target, -math.inf)
    d, _ = distances(v, o, a)
    order = np.argsort(d)[:8]
    close = [int(t) for t in order if d[t] <= d[order[0]] * (1 + 1e-9)]  # float contacts
    model = _Cells(v, C, (o, a), list(dict.fromkeys(list(near) + close)))
    cells = _branch_and_bound(model, target, min(max_cells, MAX_CELLS), time_budget)
    cert = Certificate("cylinder.MI", ps.n, ps.sha256(),
                       {"origin": 0, "point": g, "direction": A, "radius": r},
                       {"contacts": list(near), "tetrahedron": tet, "cells": cells})
    ver = verify(cert, ps)
    a = np.asarray(signed_unit(A))
    centroid = v.mean(axis=0)
    p = o + float((centroid - o) @ a) * a
    R = root_bounds(M)[1]
    return CylinderResult("MI", tuple(float(x) for x in p), tuple(float(x) for x in a), r,
                          r, R, float_up(Fraction(R) - Fraction(r)), (), tuple(near), cert, ver,
                          (ver.lower_bound, ver.upper_bound), len(cells), ver.reason)
