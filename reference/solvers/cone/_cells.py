"""The direction cells of the cone bracket: t-breaks, reference offsets, boxes and dual
weights for :mod:`reference.verifier.cone`, by a branch and bound over axis directions.

Nothing here is trusted: HiGHS (``scipy.optimize.linprog``) solves each piece's linear
model in floats; the verifier's exact bound (:func:`reference.verifier.cone.cone_cell_lower`)
decides what a cell is worth, and which cell to split next.
"""

from __future__ import annotations

from fractions import Fraction
import heapq
import math
import time

import numpy as np

from reference.exact.numbers import float_down, sqrt_bounds
from reference.exact.points import PointSet
from reference.solvers.cone._sharp import sharp_piece
from reference.solvers.cone._tilt import tilt_piece
from reference.solvers.cylinder._common import _cell_geometry, _chart, _stereo
from reference.verifier.circle import closing_target, slack_of
from reference.verifier.cone_cells import (cone_cell_lower, far_pair, MAX_PIECES, MAX_PIECES_TOTAL,
                                           MAX_SHARP_PIECES, piece_bound, read_cone_cell,
                                           read_piece, ring_bound, tail_bound)
from reference.verifier.cone_lp import tilt_of
from reference.verifier.cylinder import MAX_CELL_SUBSET, MAX_CELLS, MAX_LEVEL
from reference.verifier.cylinder_cells import (cell_angle, cell_coordinates, cell_corners,
                                               stereo_direction)


#: starting quadtree level of the cells (16 squares on each of the three faces)
START_LEVEL = 2


def float_frame(u):
    """Floats of the verifier's Householder frame ``e1, e2`` of the unit ``u``."""
    w = np.array([u[0], u[1], u[2] + 1.0])
    ww = float(w @ w)
    e1 = np.array([1.0, 0, 0]) - 2 * w * w[0] / ww
    e2 = np.array([0, 1.0, 0]) - 2 * w * w[1] / ww
    return e1, e2


def choose_subset(v, o, a, psi, k: int = MAX_CELL_SUBSET):
    """Points for every cell's subset: the extremes of the deviation about the claimed cone
    (the contacts a cell near the optimum needs), opposite points at mid height (the
    far-offset pairs) and points at both ends on four generators (the tails in ``t``)."""
    from reference.solvers.cone._zone import deviations
    e, (x, y, z, _, _, _, _) = deviations(v, o, a, psi)
    n = e.size
    if n <= k:
        return list(range(n))
    pick = []
    order = np.argsort(e)
    lo, hi = float(np.quantile(z, 0.4)), float(np.quantile(z, 0.6))
    mid = np.flatnonzero((z >= lo) & (z <= hi))
    bands = [np.flatnonzero(z <= np.quantile(z, 0.15)), np.flatnonzero(z >= np.quantile(z, 0.85))]
    for comp in (x, -x, y, -y):
        if mid.size:
            pick.append(int(mid[np.argmax(comp[mid])]))
        for b in bands:
            if b.size:
                pick.append(int(b[np.argmax(comp[b])]))
    for t in range(n):
        for i in (int(order[-1 - t]), int(order[t])):
            if len(set(pick)) >= k:
                return sorted(set(pick))
            pick.append(i)
    return sorted(set(pick))


def _tail_est(xyz, tb, eps2, upper):
    """Float estimate of the verifier's tail bound (``reference.verifier.cone.tail_bound``)."""
    dz = xyz[None, :, 2] - xyz[:, None, 2]
    if not upper:
        dz = -dz
    dP = np.hypot(xyz[None, :, 0] - xyz[:, None, 0], xyz[None, :, 1] - xyz[:, None, 1])
    tt = abs(tb)
    val = np.where(dz > 0, tt * dz - dP, -np.inf).max()
    return (val / math.sqrt(1 + tt * tt) if val >= 0 else val) - eps2


def _tail_break(xyz, t0, eps2, target, upper):
    """The nearest break beyond ``t0`` (on the side ``upper``) whose tail reaches the
    target (the farthest tried when none does)."""
    base = max(t0, 0.0) if upper else min(t0, 0.0)
    sg = 1 if upper else -1
    tb = base
    for k in range(-10, 24):
        tb = base + sg * 2.0 ** (k / 2)
        if _tail_est(xyz, tb, eps2, upper) >= target:
            break
    return tb


def _far_est(P, z, V2, t_lo, t_hi):
    """Float estimate of the verifier's far-offset radius ``H`` (the same pairs,
    :func:`reference.verifier.cone.far_pair`); ``None`` when a sector has none."""
    tm = max(abs(t_lo), abs(t_hi))
    H = 0.0
    for k, sig in ((0, 1), (0, -1), (1, 1), (1, -1)):
        pair = far_pair(P, z, V2, t_lo, t_hi, k, sig)
        if pair is None:
            return None
        i, j = pair
        G = P[j] - P[i]
        dz = z[i] - z[j]
        B = max(max(t_lo * dz, t_hi * dz) + V2 * math.sqrt(1 + tm * tm), 0.0)
        gam = 2 * (sig * G[k] - abs(G[1 - k])) - 2 * math.sqrt(2) * B
        ni, nj = float(P[i] @ P[i]), float(P[j] @ P[j])
        H = max(H, (B * (math.sqrt(ni) + math.sqrt(nj)) + nj - ni) / gam)
    return H


def _piece_lp(P, z, h, t_lo, t_hi):
    """HiGHS on the piece's model: ``min T_out - T_in`` over ``|delta|_inf <= h``, ``t`` in
    the piece, ``T_out >= g_i.(P_i - delta) - t z_i``, ``T_in <= v_j - t z_j``; returns
    ``(value, delta, t, y, z)`` or ``None``."""
    from scipy.optimize import linprog
    m = np.maximum(np.hypot(P[:, 0], P[:, 1]), 1e-300)
    g = P / m[:, None]
    n = len(z)
    l0 = m                     # g.P
    v0 = m                     # (|P|^2 + m^2) / (2m)
    scale = max(float(np.ptp(m)) + float(np.ptp(z)) * max(abs(t_lo), abs(t_hi)), 1e-300)
    # variables (d1, d2, t, To, Ti); rows: l_i - To <= 0, Ti - v_j <= 0
    A1 = np.column_stack([-g, -z, -np.ones(n), np.zeros(n)])
    A2 = np.column_stack([P / m[:, None], z, np.zeros(n), np.ones(n)])
    A = np.vstack([A1, A2]) / scale
    b = np.concatenate([-l0, v0]) / scale
    bounds = [(-h, h), (-h, h), (t_lo, t_hi), (None, None), (None, None)]
    try:
        res = linprog([0, 0, 0, 1, -1], A_ub=A, b_ub=b, bounds=bounds, method="highs")
    except ValueError:
        return None
    if res.status != 0:
        return None
    marg = np.maximum(-np.asarray(res.ineqlin.marginals), 0)
    return float(res.fun), res.x[:2], float(res.x[2]), marg[:n], marg[n:]


def _weights(w):
    w = np.asarray(w, float)
    s = w.sum()
    if not s > 0:
        return [1.0] * len(w)
    return [float(x / s) for x in w]


def _breaks(t_star, b0, bm, width=0.01):
    """Breaks in the half-angle, geometric about ``atan(t_star)``: pieces of ``width`` rad
    there, three times wider each step away, at most :data:`MAX_PIECES` pieces."""
    a0, am, s = math.atan(b0), math.atan(bm), math.atan(min(max(t_star, b0), bm))
    pts = {a0, am}
    w = width / 2
    while len(pts) < MAX_PIECES - 1 and (s - w > a0 or s + w < am):
        for x in (s - w, s + w):
            if a0 < x < am:
                pts.add(x)
        w *= 3
    out = sorted(math.tan(x) for x in pts)
    out[0], out[-1] = b0, bm
    uniq = [out[0]]
    for t in out[1:]:
        if t > uniq[-1]:
            uniq.append(t)
    return uniq


def near_star(f, k, i, j, star, reach: float = 1.0) -> bool:
    """Is the chart point ``star`` (the claimed direction) in the cell's square widened by
    ``reach`` sides on each side?

    Examples
    --------
    >>> near_star(2, 3, 4, 4, (2, [0.1, 0.1])), near_star(2, 3, 0, 0, (2, [0.1, 0.1]))
    (True, False)
    """
    side = 2.0 / (1 << k)
    fs, (ss, ts) = star
    s_lo, t_lo = -1 + i * side, -1 + j * side
    return fs == f and s_lo - reach * side <= ss <= s_lo + (1 + reach) * side \
        and t_lo - reach * side <= ts <= t_lo + (1 + reach) * side


def star_geometry(f, k, i, j, star):
    """The cell's geometry (``X, Y, u, sin_d``, as ``_cell_geometry``) expanded at the
    claimed direction ``star`` instead of the cell's centre (the verifier bounds the angle
    to the cell's corners from any direction).

    Examples
    --------
    >>> X, Y, u, sin_d = star_geometry(2, 3, 4, 4, (2, [0.1, 0.1]))
    >>> round(X, 6), [round(float(c), 4) for c in u], round(sin_d, 4)
    (0.049752, [0.099, 0.099, 0.9901], 0.198)
    """
    fs, (ss, ts) = star
    w = [ss, ts]
    w.insert(fs, 1.0)
    X, Y = _stereo(w)
    u = stereo_direction(Fraction(X), Fraction(Y))
    ang = cell_angle(u, cell_corners(f, k, i, j))
    sin_d = math.inf if ang is None else float(ang[0]) * (1 + 1e-9)
    return X, Y, np.array([float(t) for t in u]), sin_d


def make_cell(ps: PointSet, f, k, i, j, star, sub, Cf, C, t_claim, a, target,
              max_pieces: int = 12, tilt: bool = True, parent_breaks=None, slack=None):
    """One witness cell and the verifier's exact bound of it: ``(bound, cell)``; with
    ``tilt``, a cell narrow enough (tilt bound at most 1) gets tilt pieces
    (:mod:`reference.verifier.cone_lp`), the others the first-order pieces; a tilt cell
    starts from ``parent_breaks`` when given.  With ``slack``, a tilt cell next to the
    claimed direction is expanded there, about the claimed axis point, and its piece at the
    claimed angle is a sharp piece (:mod:`reference.verifier.cone_sharp`) when one reaches
    the target."""
    v = ps.values
    sharp = tilt and slack is not None and k >= START_LEVEL and near_star(f, k, i, j, star)
    if sharp:
        X, Y, u, sin_d = star_geometry(f, k, i, j, star)
    else:
        X, Y, u, sin_d = _cell_geometry(f, k, i, j, star)
    cell0 = [f, k, i, j, X, Y, sub]
    dummy = [[-1.0, 1.0], [{"center": [0.0, 0.0], "h": 1.0, "y": [1.0] * len(sub),
                            "z": [1.0] * len(sub)}]]
    if not math.isfinite(sin_d):
        return -math.inf, cell0 + dummy
    e1, e2 = float_frame(u)
    c = v[sub] - Cf
    xyz = np.column_stack([c @ e1, c @ e2, c @ u])
    eps2 = 2 * float(np.sqrt((c ** 2).sum(1)).max()) * sin_d * 1.0001 * (1 + sin_d)
    if eps2 >= ps.extent():
        return -eps2, cell0 + dummy
    t0 = t_claim if float(u @ a) > 0 else -t_claim
    bm = _tail_break(xyz, t0, eps2, target, True)
    b0 = _tail_break(xyz, t0, eps2, target, False)
    # the reference offset: the model's optimum on a wide box at the claimed angle
    cbar = np.zeros(2)
    tc = min(max(t0, b0), bm)
    for hb in (() if sharp else (0.05 * ps.extent(), 1e-3 * ps.extent())):
        got = _piece_lp(xyz[:, :2] - cbar, xyz[:, 2], hb, tc - 1e-9, tc + 1e-9)
        if got is None:
            break
        cbar = cbar + got[1]
    P = xyz[:, :2] - cbar
    z = xyz[:, 2]
    exact = cell_coordinates(ps, (f, k, i, j, Fraction(X), Fraction(Y), sub), C)
    if exact is None:
        return -math.inf, cell0 + dummy
    xyz_q, sin_q, omc = exact
    Tq = tilt_of(sin_q, omc) if tilt else None
    chord = sqrt_bounds(2 * omc)[1] if omc > 0 else Fraction(0)
    eps2_q = 2 * max(sqrt_bounds(x * x + y * y + w * w)[1] for x, y, w in xyz_q) * chord
    V = Fraction(max(target, 0.0))
    cache = {}
    ring = sorted(int(r) for r in np.argsort(np.abs(z - np.median(z)))[:8])

    def piece(t_lo, t_hi):
        if Tq is not None:
            best = tilt_piece(P, z, cbar, xyz_q, Tq, t_lo, t_hi, target, cache)
            if sharp and best[0] < target and t_lo <= t0 <= t_hi:
                got = sharp_piece(P, z, xyz_q, Tq, t_lo, t_hi, t0, target, slack, cache)
                if got is not None and got[0] > best[0]:
                    best = got
            return best
        H = _far_est(P, z, target + eps2, t_lo, t_hi)
        h = max(1.02 * H if H is not None else 1e-3 * ps.extent(), 1e-12 * ps.extent())
        got = _piece_lp(P, z, h, t_lo, t_hi)
        if got is None:
            y = zz = [1.0] * len(sub)
        else:
            y, zz = _weights(got[3]), _weights(got[4])
        d = {"center": [float(cbar[0]), float(cbar[1])], "h": float(h), "y": y, "z": zz}
        lp = read_piece(d, len(sub))
        pb = piece_bound(xyz_q, lp, Fraction(t_lo), Fraction(t_hi), eps2_q, V, cache)
        best = (-math.inf if pb is None else float(pb)), d
        if best[0] < target and len(ring) >= 4:
            rb = ring_bound(ps, cell0, ring, [xyz_q[r][2] for r in ring], Fraction(t_lo),
                            Fraction(t_hi), eps2_q, C, target, cache)
            if rb is not None and float(rb) > best[0]:
                best = float(rb), {"ring": ring}
        return best

    if parent_breaks is not None and Tq is not None and not sharp:
        # a child cell starts from its parent's cuts: most of them are still needed (not
        # next to the claimed direction: the sharp piece needs no cuts near the kink)
        breaks = [b0] + [b for b in parent_breaks if b0 < b < bm] + [bm]
    else:
        breaks = [b for b in _breaks(t0, b0, bm, width=0.04)]
    pieces = [piece(lo, hi) for lo, hi in zip(breaks, breaks[1:])]
    while len(pieces) < max_pieces:
        w = min(range(len(pieces)), key=lambda q: pieces[q][0])
        if pieces[w][0] >= target or (pieces[w][0] < -eps2 and len(pieces) >= 8):
            break  # done, or hopeless until the direction cell is split
        lo, hi = breaks[w], breaks[w + 1]
        mid = math.tan((math.atan(lo) + math.atan(hi)) / 2)
        if Tq is not None and lo <= t0 <= hi:
            # the width has a kink at the claimed angle: a tilt piece there loses about
            # W t d / (1 + t^2)^1.5 for its width d (the cos(alpha) bound), its neighbours
            # gain the kink's slope: cut at the kink, then close to it
            if lo < t0 < hi:
                mid = t0
            elif t0 == lo:
                mid = lo + (hi - lo) / 64
            else:
                mid = hi - (hi - lo) / 64
        if not lo < mid < hi or hi - lo < 1e-15 * (1 + abs(lo)):
            break
        breaks.insert(w + 1, mid)
        pieces[w:w + 1] = [piece(lo, mid), piece(mid, hi)]
    cell = cell0 + [[float(b) for b in breaks], [d for _, d in pieces]]
    if Tq is None:
        return cone_cell_lower(ps, read_cone_cell(cell, ps.n), C, target), cell
    # the verifier's bound of the cell (cone_cell_lower) from the exact bounds in hand
    tails = [tail_bound(xyz_q, Fraction(breaks[-1]), eps2_q, True),
             tail_bound(xyz_q, Fraction(breaks[0]), eps2_q, False)]
    if any(x is None for x in tails):
        return -math.inf, cell
    return min([float_down(min(tails + [V]))] + [b for b, _ in pieces]), cell


def branch_and_bound(ps: PointSet, C, o, a, psi, upper: float, sub, *, max_cells: int = 300,
                     time_budget: float | None = None):
    """Cells covering every axis direction, the weakest split first, until every cell
    reaches the closing target or a budget runs out."""
    max_cells = min(max_cells, MAX_CELLS)
    slack = slack_of(ps.extent(), upper)
    target = closing_target(upper, slack)
    star = _chart(np.asarray(a, float))
    Cf = np.array([float(x) for x in C])
    t_claim = math.tan(psi)
    t_start = time.monotonic()

    def evaluate(f, k, i, j, parent_breaks=None):
        return make_cell(ps, f, k, i, j, star, sub, Cf, C, t_claim, np.asarray(a, float),
                         target, parent_breaks=parent_breaks, slack=slack)

    heap, count = [], 0
    level = START_LEVEL if max_cells >= 3 << (2 * START_LEVEL) else 0
    side = 1 << level
    for f in range(3):
        for i in range(side):
            for j in range(side):
                lb, cell = evaluate(f, level, i, j)
                count += 1
                heapq.heappush(heap, (lb, count, cell))
    while heap and heap[0][0] < target:
        pieces = sum(len(c[8]) for _, _, c in heap)
        sharp = sum("sharp" in p for _, _, c in heap for p in c[8])
        if len(heap) + 3 > max_cells or pieces + 4 * MAX_PIECES > MAX_PIECES_TOTAL or \
                sharp + 8 > MAX_SHARP_PIECES or (
                time_budget is not None and time.monotonic() - t_start > time_budget):
            break
        lb, _, cell = heapq.heappop(heap)
        f, k, i, j = cell[:4]
        if k >= MAX_LEVEL:
            heapq.heappush(heap, (lb, count, cell))
            break
        for di in (0, 1):
            for dj in (0, 1):
                count += 1
                lb2, c2 = evaluate(f, k + 1, 2 * i + di, 2 * j + dj, cell[7])
                heapq.heappush(heap, (lb2, count, c2))
    return [c for _, _, c in heap]
