"""Compiled one-pass sums (numba) for the sphere's solvers and the 3-D least-squares
start (:mod:`reference.solvers.gaussian`): the same discipline as
:mod:`reference.solvers._kernels` (solver code, never trusted; sums reassociated in blocks
of ``_B`` rows, the block sums added); imported only for large arrays.
"""

from __future__ import annotations

import numpy as np

import numba

from reference.solvers._kernels import _add8, _B, _FLAGS, _jit


@numba.njit(inline="always", **_FLAGS)
def _add6(acc, k, s0, s1, s2, s3, s4, s5):
    """``acc[k:k + 6] += (s0, ..., s5)``."""
    acc[k] += s0
    acc[k + 1] += s1
    acc[k + 2] += s2
    acc[k + 3] += s3
    acc[k + 4] += s4
    acc[k + 5] += s5


@numba.njit(inline="always", **_FLAGS)
def _offset(x, y, z, i, c0, c1, c2):
    """``(w, |w|^2)``, ``w = (x_i, y_i, z_i) - c``."""
    w0 = x[i] - c0
    w1 = y[i] - c1
    w2 = z[i] - c2
    return w0, w1, w2, w0 * w0 + w1 * w1 + w2 * w2


@_jit
def sphere_normal_eq(yt, c0, c1, c2, R, jac):
    """One Gauss-Newton pass of the sphere model of
    :class:`reference.solvers.gaussian.sphere.SphereModel` over the local coordinates ``yt``
    (shape ``(3, n)``): ``(acc, d2max, d2min)``, ``acc`` the 10 entries of the upper
    triangle of ``A = J'^T J'`` in row order, the 4 of ``g = J'^T e`` and ``e^T e``, with
    ``J'_i = (u_i, 1)``, ``u_i = (y_i - c) / d_i``, ``e_i = d_i - R``, ``d_i = |y_i - c|``
    (without ``jac``, ``acc`` holds only ``e^T e``), and the extreme squared distances
    (``d2min = 0`` when a point is the centre: the caller raises).  The extremes are taken
    in a second loop over a block's squared distances: in the first, a ``max`` would keep
    the loop from vectorising (half the speed)."""
    n = yt.shape[1]
    acc = np.zeros(15)
    buf = np.empty(_B)
    hi, lo = -np.inf, np.inf
    x, y, z = yt[0], yt[1], yt[2]
    for a in range(0, n, _B):
        b = min(n, a + _B)
        s0 = s1 = s2 = s3 = s4 = s5 = s6 = s7 = 0.0
        t0 = t1 = t2 = t3 = t4 = t5 = 0.0
        if jac:
            for i in range(a, b):
                w0, w1, w2, q = _offset(x, y, z, i, c0, c1, c2)
                buf[i - a] = q
                d = np.sqrt(q)
                e = d - R
                r = 1.0 / d
                u0 = w0 * r
                u1 = w1 * r
                u2 = w2 * r
                s0 += u0 * u0
                s1 += u0 * u1
                s2 += u0 * u2
                s3 += u0
                s4 += u1 * u1
                s5 += u1 * u2
                s6 += u1
                s7 += u2 * u2
                t0 += u2
                t1 += u0 * e
                t2 += u1 * e
                t3 += u2 * e
                t4 += e * e
                t5 += e
        else:
            for i in range(a, b):
                q = _offset(x, y, z, i, c0, c1, c2)[3]
                buf[i - a] = q
                e = np.sqrt(q) - R
                t4 += e * e
        for j in range(b - a):
            hi = max(hi, buf[j])
            lo = min(lo, buf[j])
        _add8(acc, s0, s1, s2, s3, s4, s5, s6, s7)
        _add6(acc, 8, t0, b - a, t1, t2, t3, t5)
        acc[14] += t4
    return acc, hi, lo


@_jit
def centred_scatter(x):
    """Two passes over the ``(n, 3)`` points ``x`` for
    :func:`reference.solvers.gaussian.common.prepare`: ``yt[j, i] = fl(fl(x[i, j] - x[0, j])
    - m_j)`` (shape ``(3, n)``), ``m`` the mean of the first differences, and the 6 sums
    ``sum yt[j] yt[k]`` (``j <= k``, row order) of the scatter matrix; sums in blocks."""
    n = x.shape[0]
    yt = np.empty((3, n))
    a0, a1, a2 = x[0, 0], x[0, 1], x[0, 2]
    s = np.zeros(3)
    for a in range(0, n, _B):
        b = min(n, a + _B)
        t0 = t1 = t2 = 0.0
        for i in range(a, b):
            d0 = x[i, 0] - a0
            d1 = x[i, 1] - a1
            d2 = x[i, 2] - a2
            yt[0, i] = d0
            yt[1, i] = d1
            yt[2, i] = d2
            t0 += d0
            t1 += d1
            t2 += d2
        s[0] += t0
        s[1] += t1
        s[2] += t2
    m = s / n
    m0, m1, m2 = m[0], m[1], m[2]
    S = np.zeros(6)
    for a in range(0, n, _B):
        b = min(n, a + _B)
        q0 = q1 = q2 = q3 = q4 = q5 = 0.0
        for i in range(a, b):
            d0 = yt[0, i] - m0
            d1 = yt[1, i] - m1
            d2 = yt[2, i] - m2
            yt[0, i] = d0
            yt[1, i] = d1
            yt[2, i] = d2
            q0 += d0 * d0
            q1 += d0 * d1
            q2 += d0 * d2
            q3 += d1 * d1
            q4 += d1 * d2
            q5 += d2 * d2
        _add6(S, 0, q0, q1, q2, q3, q4, q5)
    return yt, m, S


@_jit
def subset_mz_rank(Q, rows):
    """The float ranking of :func:`reference.solvers.sphere.mz.subset_mz` in one loop:
    ``(width, k, c)`` of the candidate row ``k`` of least width ``max_i |q_i - c| -
    min_i |q_i - c|`` (``k = -1`` if every candidate is degenerate, ``|det| <= 1e-12
    max|M|^3``); each row's three point pairs ``(i, j)`` give the linear system ``2 (q_j -
    q_i) . c = |q_j|^2 - |q_i|^2`` solved by Cramer's rule."""
    s = Q.shape[0]
    best, kbest = np.inf, -1
    cb = np.zeros(3)
    M = np.empty((3, 3))
    bv = np.empty(3)
    for k in range(rows.shape[0]):
        amax = 0.0
        for t in range(3):
            i, j = rows[k, 2 * t], rows[k, 2 * t + 1]
            qi = qj = 0.0
            for a in range(3):
                M[t, a] = 2 * (Q[j, a] - Q[i, a])
                amax = max(amax, abs(M[t, a]))
                qi += Q[i, a] * Q[i, a]
                qj += Q[j, a] * Q[j, a]
            bv[t] = qj - qi
        c0 = M[1, 1] * M[2, 2] - M[1, 2] * M[2, 1]
        c1 = M[1, 2] * M[2, 0] - M[1, 0] * M[2, 2]
        c2 = M[1, 0] * M[2, 1] - M[1, 1] * M[2, 0]
        det = M[0, 0] * c0 + M[0, 1] * c1 + M[0, 2] * c2
        if not abs(det) > 1e-12 * amax ** 3:
            continue
        d0 = M[2, 1] * M[0, 2] - M[2, 2] * M[0, 1]
        d1 = M[2, 2] * M[0, 0] - M[2, 0] * M[0, 2]
        d2 = M[2, 0] * M[0, 1] - M[2, 1] * M[0, 0]
        e0 = M[0, 1] * M[1, 2] - M[0, 2] * M[1, 1]
        e1 = M[0, 2] * M[1, 0] - M[0, 0] * M[1, 2]
        e2 = M[0, 0] * M[1, 1] - M[0, 1] * M[1, 0]
        x = (bv[0] * c0 + bv[1] * d0 + bv[2] * e0) / det
        y = (bv[0] * c1 + bv[1] * d1 + bv[2] * e1) / det
        z = (bv[0] * c2 + bv[1] * d2 + bv[2] * e2) / det
        hi, lo = -np.inf, np.inf
        for i in range(s):
            d = np.sqrt((Q[i, 0] - x) ** 2 + (Q[i, 1] - y) ** 2 + (Q[i, 2] - z) ** 2)
            hi = max(hi, d)
            lo = min(lo, d)
        if hi - lo < best:
            best, kbest = hi - lo, k
            cb[0], cb[1], cb[2] = x, y, z
    return best, kbest, cb
