"""Compiled float passes (numba) behind :mod:`reference.exact.passes` and the validation.

Each kernel is one loop over the rows doing the same IEEE 754 operations, in the same
order, as the numpy code it replaces, with numba's default strict floating point (no
fast-math flags: no reassociation, no contraction into fused multiply-adds, no
reciprocal approximations).  So every float a kernel returns is bit-identical to the numpy
path, and the error bounds proved for the float filters hold unchanged; the tests compare
the two paths on random and adversarial data (``tests/test_kernels.py``).  What the loop
saves is numpy's temporaries: one read of the data instead of five to eight array sweeps.

This module imports numba at import time; :mod:`reference.exact.passes` imports it only
when a large array is met (and works without numba).  ``cache=True`` keeps the compiled
code beside this file, so the compile cost (about a second) is paid once per machine.
"""

from __future__ import annotations

import numba
import numpy as np

_FLAGS = dict(cache=True, nogil=True, error_model="numpy", boundscheck=False)
_jit = numba.njit(**_FLAGS)


@numba.njit(inline="always", **_FLAGS)
def _d2(v, i, cx, cy):
    """``(x - cx)^2 + (y - cy)^2`` of row ``i``: numpy's ``sq_dist`` operation by operation."""
    dx = v[i, 0] - cx
    dy = v[i, 1] - cy
    return dx * dx + dy * dy


@_jit
def radial_extremes(v, cx, cy):
    """``(d2max, imax, d2min, imin)``, ``d2 = (x - cx)^2 + (y - cy)^2``; first index of ties."""
    hi, lo = -np.inf, np.inf
    ih, il = 0, 0
    for i in range(v.shape[0]):
        d2 = _d2(v, i, cx, cy)
        if d2 > hi:
            hi, ih = d2, i
        if d2 < lo:
            lo, il = d2, i
    return hi, ih, lo, il


@_jit
def radial_outside(v, cx, cy, lo2, hi2):
    """Indices and ``d2`` of the rows with ``d2 <= lo2`` or ``d2 >= hi2``; max and min d2."""
    n = v.shape[0]
    idx = np.empty(n, np.intp)   # pages never written are never touched
    d2s = np.empty(n, np.float64)
    k = 0
    hi, lo = -np.inf, np.inf
    for i in range(n):
        d2 = _d2(v, i, cx, cy)
        if d2 > hi:
            hi = d2
        if d2 < lo:
            lo = d2
        if d2 <= lo2 or d2 >= hi2:
            idx[k] = i
            d2s[k] = d2
            k += 1
    return idx[:k].copy(), d2s[:k].copy(), hi, lo


@numba.njit(inline="always", **_FLAGS)
def _d2_3(v, i, cx, cy, cz):
    """``((x - cx)^2 + (y - cy)^2) + (z - cz)^2`` of row ``i``: the operations of
    :func:`reference.verifier.sphere_geometry.sq_dist3`, in its order."""
    dx = v[i, 0] - cx
    dy = v[i, 1] - cy
    dz = v[i, 2] - cz
    return (dx * dx + dy * dy) + dz * dz


@_jit
def radial_extremes3(v, cx, cy, cz, chunk, per_block):
    """``(d2max, imax, d2min, imin, block_max, block_min)`` of the 3-D squared distances
    ``d2`` from ``(cx, cy, cz)`` (first index of ties); with ``per_block`` also the rows of
    the largest and smallest ``d2`` in every block of ``chunk`` rows (first of ties),
    else two empty arrays."""
    n = v.shape[0]
    nb = (n + chunk - 1) // chunk if per_block else 0
    bmax = np.zeros(nb, np.intp)
    bmin = np.zeros(nb, np.intp)
    hi, lo = -np.inf, np.inf
    ih, il = 0, 0
    for blk in range((n + chunk - 1) // chunk):
        a = blk * chunk
        b = min(n, a + chunk)
        bh, bl = -np.inf, np.inf
        jh, jl = a, a
        for i in range(a, b):
            d2 = _d2_3(v, i, cx, cy, cz)
            if d2 > bh:
                bh, jh = d2, i
            if d2 < bl:
                bl, jl = d2, i
        if per_block:
            bmax[blk] = jh
            bmin[blk] = jl
        if bh > hi:
            hi, ih = bh, jh
        if bl < lo:
            lo, il = bl, jl
    return hi, ih, lo, il, bmax, bmin


@_jit
def radial_outside3(v, cx, cy, cz, lo2, hi2):
    """Ascending rows with ``d2 <= lo2`` or ``d2 >= hi2`` (the 3-D ``d2`` of
    :func:`radial_extremes3`) and their ``d2``."""
    n = v.shape[0]
    idx = np.empty(n, np.intp)   # pages never written are never touched
    d2s = np.empty(n, np.float64)
    k = 0
    for i in range(n):
        d2 = _d2_3(v, i, cx, cy, cz)
        if d2 <= lo2 or d2 >= hi2:
            idx[k] = i
            d2s[k] = d2
            k += 1
    return idx[:k].copy(), d2s[:k].copy()


@_jit
def column_ranges(v):
    """``(lo, hi)``: the per-column minima and maxima of the finite float array ``v``
    (shape ``(n, d)``, ``n >= 1``), in one pass (comparisons only: exact)."""
    n, d = v.shape
    lo = v[0].copy()
    hi = v[0].copy()
    for i in range(1, n):
        for j in range(d):
            x = v[i, j]
            lo[j] = min(lo[j], x)
            hi[j] = max(hi[j], x)
    return lo, hi


_MAG = np.uint64(0x7FFFFFFFFFFFFFFF)
_ONE = np.uint64(1)


@_jit
def abs_bits_range(u):
    """``(hi, lo)`` over the float64 bit patterns ``u`` (uint64, one per value) with the
    sign bit cleared: ``hi`` is the largest ``|x|``'s pattern (>= ``0x7FF0...`` iff some
    value is NaN or inf), ``lo + 1`` the smallest nonzero ``|x|``'s (``lo`` wraps to
    ``2**64 - 1`` when every value is 0).  For non-negative floats the patterns, read as
    unsigned integers, are in the order of the values, so these integer reductions are
    exact (and vectorise)."""
    hi = np.uint64(0)
    lo = np.uint64(0xFFFFFFFFFFFFFFFF)
    for i in range(u.shape[0]):
        b = u[i] & _MAG
        hi = max(hi, b)
        lo = min(lo, b - _ONE)
    return hi, lo


@_jit
def radial_extremes_blocks(v, cx, cy, chunk):
    """:func:`radial_extremes` plus the farthest row of every block of ``chunk`` rows:
    ``(d2max, imax, d2min, imin, block_d2, block_idx)``."""
    n = v.shape[0]
    nb = (n + chunk - 1) // chunk
    bd = np.full(nb, -np.inf)
    bi = np.zeros(nb, np.intp)
    hi, lo = -np.inf, np.inf
    ih, il = 0, 0
    for i in range(n):
        d2 = _d2(v, i, cx, cy)
        b = i // chunk
        if d2 > bd[b]:
            bd[b], bi[b] = d2, i
        if d2 > hi:
            hi, ih = d2, i
        if d2 < lo:
            lo, il = d2, i
    return hi, ih, lo, il, bd, bi


@_jit
def extreme_candidates(v, cx, cy, e, band, c4):
    """One pass of :func:`reference.exact.passes.extreme_candidates`: the rows whose ``d2``
    reaches the running outer threshold or stays below the running inner one, and the
    final ``(d2max, d2min)``.  The thresholds are those of the two-pass filter evaluated
    at the running extremes and loosened by a relative ``1e-9``; every operation in them
    is monotone (rounding to nearest included), and the running max (min) never exceeds
    (falls below) the final one, so the rows kept are a superset of the rows the final
    thresholds select."""
    n = v.shape[0]
    idx = np.empty(n, np.intp)   # pages never written are never touched
    d2s = np.empty(n, np.float64)
    k = 0
    hi, lo = -np.inf, np.inf
    t_out, t_in = np.inf, -np.inf
    for i in range(n):
        d2 = _d2(v, i, cx, cy)
        if d2 > hi:
            hi = d2
            s = np.sqrt(max(hi - e, 0.0)) * (1 - c4) - band * (1 + c4)
            s = max(s, 0.0)
            t_out = s * s * (1 - c4) - e
            t_out -= abs(t_out) * 1e-9
        if d2 < lo:
            lo = d2
            t = (np.sqrt(lo + e) + band) * (1 + c4)
            t_in = t * t * (1 + c4) + e
            t_in += abs(t_in) * 1e-9
        if d2 >= t_out or d2 <= t_in:
            idx[k] = i
            d2s[k] = d2
            k += 1
    return idx[:k].copy(), d2s[:k].copy(), hi, lo


@numba.njit(inline="always", **_FLAGS)
def _det_bound(ax, ay, bx, by, px, py, e, u):
    """``(det, bound)``: the float ``(b - a) x (p - a)`` and the bound on its error of
    :func:`reference.verifier.circle_geometry.orient_signs` (every coordinate within ``e``
    of its exact value), operation by operation."""
    ex = bx - ax
    ey = by - ay
    qx = px - ax
    qy = py - ay
    t1 = ex * qy
    t2 = ey * qx
    ea = 2 * e + u * max(abs(ex), abs(ey))
    eq = 2 * e + u * max(abs(qx), abs(qy))
    bound = 1.01 * (ea * (abs(qx) + abs(qy)) + eq * (abs(ex) + abs(ey)) + 2 * ea * eq
                    + 4 * u * (abs(t1) + abs(t2)))
    return t1 - t2, bound


@numba.njit(inline="always", **_FLAGS)
def _orient(ax, ay, bx, by, px, py, e, u):
    """Sign of ``(b - a) x (p - a)``: +1 or -1 when the float filter proves it, else 0."""
    det, bound = _det_bound(ax, ay, bx, by, px, py, e, u)
    if det > bound:
        return 1
    if det < -bound:
        return -1
    return 0


@numba.njit(inline="always", **_FLAGS)
def _pseudo(dx, dy):
    """A float in ``[0, 4)`` increasing with the direction angle of ``(dx, dy)``."""
    t = dx / max(abs(dx) + abs(dy), 1e-300)  # (0 at the origin itself: any value will do)
    return _select(dy >= 0, 1.0 - t, 3.0 + t)


@numba.njit(inline="always", **_FLAGS)
def _select(c, a, b):
    """``a if c else b`` (a select, not a branch)."""
    return a * c + b * (1 - c)


@numba.njit(inline="always", **_FLAGS)
def _wedge(ph, tbl, a):
    """The last vertex whose pseudo-angle is <= ``a`` (the wedge ``a`` falls in)."""
    m = ph.shape[0]
    nb = tbl.shape[0]
    k = tbl[min(max(int(a * (nb / 4.0)), 0), nb - 1)]
    k += (k + 1 < m) and ph[min(k + 1, m - 1)] <= a  # usually enough (4 slices a vertex)
    while k + 1 < m and ph[k + 1] <= a:
        k += 1
    return k if k >= 0 else m - 1


@_jit
def fan_rest(v, hx, hy, hid, ph, tbl, ox, oy, rx, ry, ex, ey, b1, b2, b3):
    """One pass of :func:`reference.verifier.circle_mic.hull_outside`: the rows NOT proved
    (float filter) to lie strictly inside the triangle ``(o, h_k, h_k+1)`` of the fan
    about ``o`` whose wedge holds their pseudo-angle, with that ``k``; a row that is one
    of the two vertices (index in ``hid``) is in the hull.

    The three orientations are ``(h_k - o) x (p - o)``, ``(h_k+1 - h_k) x (p - h_k)`` and
    ``(o - h_k+1) x (p - h_k+1)``, with the float differences ``rx, ry = h - o`` and
    ``ex, ey = h_k+1 - h_k`` computed once; each is proved positive when it exceeds the
    per-wedge bound ``b1[k]``, ``b2[k]``, ``b3[k+1]`` (the filter of ``orient_signs`` with
    ``|q|_1`` replaced by its maximum over the data, see ``circle_mic._fan_bounds``).
    ``ph``: pseudo-angles of the vertices about ``o`` (non-decreasing); ``tbl``: for each
    of ``len(tbl)`` equal slices of ``[0, 4)`` the last vertex at or below the slice's
    start (-1 if none).  The wedge is a heuristic; the triangle test is the proof."""
    n = v.shape[0]
    m = hx.shape[0]
    rest = np.empty(n, np.intp)
    wk = np.empty(n, np.intp)
    r = 0
    for i in range(n):
        px = v[i, 0]
        py = v[i, 1]
        qx = px - ox
        qy = py - oy
        k = _wedge(ph, tbl, _pseudo(qx, qy))
        k1 = k + 1 if k + 1 < m else 0
        sx = px - hx[k]
        sy = py - hy[k]
        tx = px - hx[k1]
        ty = py - hy[k1]
        if ((rx[k] * qy - ry[k] * qx > b1[k]) & (ex[k] * sy - ey[k] * sx > b2[k])
                & ((-rx[k1]) * ty - (-ry[k1]) * tx > b3[k1])):
            continue
        if hid[k] == i or hid[k1] == i:
            continue
        rest[r] = i
        wk[r] = k
        r += 1
    return rest[:r].copy(), wk[:r].copy()




@numba.njit(inline="always", **_FLAGS)
def _orient_at(px, py, pz, ox, oy, oz, r0, r1, r2, w0, w1, w2, Mf, e2, t3, e3, tiny, o3):
    """``(det, err)`` of the float point ``p`` against one facet (:func:`facet_scan`); the
    maxima as selects (a ``max`` call kept the loop from vectorising)."""
    c0 = px - ox
    c1 = py - oy
    c2 = pz - oz
    det = (c0 * r0 + c1 * r1) + c2 * r2
    a0, a1, a2 = abs(c0), abs(c1), abs(c2)
    perm = (a0 * w0 + a1 * w1) + a2 * w2
    m = a0 if a0 > a1 else a1
    m = (m if m > a2 else a2) + e2
    mm = Mf if Mf > m else m
    return det, 1.01 * (o3 * perm + 6 * (t3 * mm * mm + t3 * e2 * mm + e3)) + tiny


@numba.njit(inline="always", **_FLAGS)
def _orient_filter(x, y, z, t, ox, oy, oz, r0, r1, r2, w0, w1, w2, Mf, e2, t3, e3, tiny, o3):
    """:func:`_orient_at` of row ``t``."""
    return _orient_at(x[t], y[t], z[t], ox, oy, oz, r0, r1, r2, w0, w1, w2, Mf, e2, t3, e3,
                      tiny, o3)


@_jit
def facet_scan(x, y, z, tris, P0, cr, w, M, e2, tiny, o3, cap):
    """The float filter of :func:`reference.verifier.sphere_hull.facet_scan` over every
    facet and point (coordinates as three contiguous columns ``x, y, z``): ``(of, ot,
    has_neg, und_f, und_t, n_open)``: the first pair proved outside (``of = -1`` if none;
    the scan stops there), whether each facet has a point proved inside, the pairs left
    open (a facet's own vertices excluded: exactly on its plane, so never proved either
    way) and their count (the scan stops when it exceeds ``cap``).  Per pair the
    operations of :func:`reference.verifier.sphere_hull.orient_error`: ``c = fl(x - p_i)``,
    ``det = (c_0 cr_0 + c_1 cr_1) + c_2 cr_2``, ``perm = (|c_0| w_0 + |c_1| w_1) + |c_2|
    w_2``, ``mm = max(M + e2, max|c| + e2)``.  A first loop over the points only counts
    (no branch: it vectorises, 1.4 ns a pair); a facet with a point outside or open
    points besides its vertices is scanned again to name them."""
    n = x.shape[0]
    F = tris.shape[0]
    has_neg = np.zeros(F, np.bool_)
    und_f = np.empty(cap + 1, np.intp)
    und_t = np.empty(cap + 1, np.intp)
    k = 0
    t3 = 3 * e2
    e3 = e2 * e2 * e2
    for f in range(F):
        ox, oy, oz = P0[f, 0], P0[f, 1], P0[f, 2]
        r0, r1, r2 = cr[f, 0], cr[f, 1], cr[f, 2]
        w0, w1, w2 = w[f, 0], w[f, 1], w[f, 2]
        Mf = M[f] + e2
        i0, i1, i2 = tris[f, 0], tris[f, 1], tris[f, 2]
        n_out = 0
        n_neg = 0
        for t in range(n):
            det, err = _orient_filter(x, y, z, t, ox, oy, oz, r0, r1, r2, w0, w1, w2, Mf,
                                      e2, t3, e3, tiny, o3)
            n_out += det > err
            n_neg += det < -err
        has_neg[f] = n_neg > 0
        own = 1 + (i1 != i0) + (i2 != i0 and i2 != i1)
        if n_out == 0 and n - n_neg == own:
            continue  # only the vertices open: nothing to name
        for t in range(n):
            det, err = _orient_filter(x, y, z, t, ox, oy, oz, r0, r1, r2, w0, w1, w2, Mf,
                                      e2, t3, e3, tiny, o3)
            if det > err:
                return f, t, has_neg, und_f[:k].copy(), und_t[:k].copy(), k
            if det < -err or t == i0 or t == i1 or t == i2:
                continue
            if k <= cap:
                und_f[k] = f
                und_t[k] = t
            k += 1
            if k > cap:
                return -1, -1, has_neg, und_f[:0].copy(), und_t[:0].copy(), k
    return -1, -1, has_neg, und_f[:k].copy(), und_t[:k].copy(), k


@numba.njit(inline="always", **_FLAGS)
def _box_inside(lo, hi, b, ox, oy, oz, r0, r1, r2, w0, w1, w2, Mf, e2, t3, e3, tiny, o3):
    """Is the orientation proved negative at all 8 corners of box ``b`` (``lo[b]``,
    ``hi[b]``)?  Then it is negative on the whole box: it is affine in the point."""
    for q in range(8):
        px = hi[b, 0] if q & 1 else lo[b, 0]
        py = hi[b, 1] if q & 2 else lo[b, 1]
        pz = hi[b, 2] if q & 4 else lo[b, 2]
        det, err = _orient_at(px, py, pz, ox, oy, oz, r0, r1, r2, w0, w1, w2, Mf, e2, t3, e3,
                              tiny, o3)
        if not det < -err:
            return False
    return True


@_jit
def facet_scan_tree(x, y, z, order, node_lo, node_hi, node_pts, node_kids, tris, P0, cr, w,
                    M, e2, tiny, o3, cap, budget):
    """:func:`facet_scan` over an octree of boxes: the points sorted so that every node
    holds a contiguous range of them (``x, y, z`` in that order, ``order`` their original
    rows); node ``q`` has the float box ``node_lo[q], node_hi[q]`` holding every exact point
    in it, the points ``node_pts[q, 0] <= s < node_pts[q, 1]`` and the children
    ``node_kids[q, 0] <= c < node_kids[q, 1]`` (none: a leaf).  Per facet, from the root: a
    node whose 8 corners are proved inside (:func:`_box_inside`) holds only points
    strictly inside; a leaf's points are tested one by one as in :func:`facet_scan`; any
    other node's children are visited.  Returns :func:`facet_scan`'s tuple (rows original)
    and the work done (corner and point tests); past ``budget`` the scan stops with
    ``n_open = -1``."""
    F = tris.shape[0]
    has_neg = np.zeros(F, np.bool_)
    und_f = np.empty(cap + 1, np.intp)
    und_t = np.empty(cap + 1, np.intp)
    stack = np.empty(node_lo.shape[0] + 1, np.intp)
    k = 0
    work = 0
    t3 = 3 * e2
    e3 = e2 * e2 * e2
    for f in range(F):
        ox, oy, oz = P0[f, 0], P0[f, 1], P0[f, 2]
        r0, r1, r2 = cr[f, 0], cr[f, 1], cr[f, 2]
        w0, w1, w2 = w[f, 0], w[f, 1], w[f, 2]
        Mf = M[f] + e2
        i0, i1, i2 = tris[f, 0], tris[f, 1], tris[f, 2]
        neg = False
        top = 1
        stack[0] = 0
        while top > 0:
            top -= 1
            q = stack[top]
            work += 8
            if _box_inside(node_lo, node_hi, q, ox, oy, oz, r0, r1, r2, w0, w1, w2, Mf, e2,
                           t3, e3, tiny, o3):
                neg = True
                continue
            if node_kids[q, 1] > node_kids[q, 0]:
                for c in range(node_kids[q, 0], node_kids[q, 1]):
                    stack[top] = c
                    top += 1
                continue
            a, b = node_pts[q, 0], node_pts[q, 1]
            work += b - a
            n_neg = 0
            for s in range(a, b):  # counting only: vectorises
                det, err = _orient_filter(x, y, z, s, ox, oy, oz, r0, r1, r2, w0, w1, w2, Mf,
                                          e2, t3, e3, tiny, o3)
                n_neg += det < -err
            if n_neg > 0:
                neg = True
            if n_neg == b - a:
                continue  # every point of the leaf proved inside
            for s in range(a, b):
                det, err = _orient_filter(x, y, z, s, ox, oy, oz, r0, r1, r2, w0, w1, w2, Mf,
                                          e2, t3, e3, tiny, o3)
                t = order[s]
                if det > err:
                    return f, t, has_neg, und_f[:k].copy(), und_t[:k].copy(), k, work
                if det < -err:
                    neg = True
                    continue
                if t == i0 or t == i1 or t == i2:
                    continue
                if k <= cap:
                    und_f[k] = f
                    und_t[k] = t
                k += 1
                if k > cap:
                    return -1, -1, has_neg, und_f[:0].copy(), und_t[:0].copy(), k, work
        if work > budget:
            return -1, -1, has_neg, und_f[:0].copy(), und_t[:0].copy(), -1, work
        has_neg[f] = neg
    return -1, -1, has_neg, und_f[:k].copy(), und_t[:k].copy(), k, work
