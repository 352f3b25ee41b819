"""Compiled one-pass sums (numba) for the circle solvers' :mod:`reference.solvers.passes`.

Solver code, never trusted: the sums may be reassociated (``fastmath`` reassociation,
contraction and no-NaN/no-inf, so that the loops vectorise: the data are validated finite); each is accumulated in blocks of ``_B`` rows and
the block sums are added, which keeps the rounding error of a sum near ``(_B + n/_B) u``
rather than ``n u``.  Imported by :mod:`reference.solvers.passes` only for large arrays
(the same threshold as :func:`reference.exact.passes.kernels`); ``cache=True``.
"""

from __future__ import annotations

import numba
import numpy as np

from reference.exact._kernels import _orient, _pseudo

_FLAGS = dict(cache=True, nogil=True, error_model="numpy", boundscheck=False,
              fastmath={"reassoc", "contract", "nsz", "nnan", "ninf"})
_jit = numba.njit(**_FLAGS)

_B = 512


@numba.njit(inline="always", **_FLAGS)
def _add8(acc, s0, s1, s2, s3, s4, s5, s6, s7):
    acc[0] += s0
    acc[1] += s1
    acc[2] += s2
    acc[3] += s3
    acc[4] += s4
    acc[5] += s5
    acc[6] += s6
    acc[7] += s7


@_jit
def kasa_sums(v, ox, oy, scale, with_z):
    """``(sums[8], box[4], arg[4])`` of :func:`reference.solvers.passes.kasa_sums`."""
    n = v.shape[0]
    acc = np.zeros(8)
    box = np.array([np.inf, -np.inf, np.inf, -np.inf])
    arg = np.zeros(4, np.intp)
    for a in range(0, n, _B):
        b = min(n, a + _B)
        s0 = s1 = s2 = s3 = s4 = s5 = s6 = s7 = 0.0
        for i in range(a, b):
            x = (v[i, 0] - ox) * scale
            y = (v[i, 1] - oy) * scale
            s0 += x
            s1 += y
            s2 += x * x
            s3 += x * y
            s4 += y * y
            if with_z:
                z = x * x + y * y
                s5 += x * z
                s6 += y * z
                s7 += z
        _add8(acc, s0, s1, s2, s3, s4, s5, s6, s7)
    for i in range(n):  # the extremes (first index of ties, as numpy's argmin/argmax)
        x = v[i, 0]
        y = v[i, 1]
        if x < box[0]:
            box[0], arg[0] = x, i
        if x > box[1]:
            box[1], arg[1] = x, i
        if y < box[2]:
            box[2], arg[2] = y, i
        if y > box[3]:
            box[3], arg[3] = y, i
    return acc, box, arg


@_jit
def gn_sums(v, cx, cy):
    """The 8 Gauss-Newton sums of :func:`reference.solvers.passes.gn_sums`; ``ok`` false
    when a point coincides with the centre."""
    n = v.shape[0]
    acc = np.zeros(8)
    zeros = 0
    for a in range(0, n, _B):
        b = min(n, a + _B)
        s0 = s1 = s2 = s3 = s4 = s5 = s6 = s7 = 0.0
        for i in range(a, b):
            dx = v[i, 0] - cx
            dy = v[i, 1] - cy
            d = np.sqrt(dx * dx + dy * dy)
            zeros += d == 0.0
            ux = dx / d
            uy = dy / d
            s0 += dx
            s1 += dy
            s2 += d
            s3 += ux
            s4 += uy
            s5 += ux * ux
            s6 += ux * uy
            s7 += uy * uy
        _add8(acc, s0, s1, s2, s3, s4, s5, s6, s7)
    return acc, zeros == 0


@_jit
def radial_stats(v, cx, cy):
    """``(sum d, d min, d max)`` about (cx, cy)."""
    n = v.shape[0]
    s = 0.0
    lo, hi = np.inf, -np.inf
    for a in range(0, n, _B):
        b = min(n, a + _B)
        t = 0.0
        for i in range(a, b):
            dx = v[i, 0] - cx
            dy = v[i, 1] - cy
            d = np.sqrt(dx * dx + dy * dy)
            t += d
            lo = min(lo, d)
            hi = max(hi, d)
        s += t
    return s, lo, hi


@_jit
def fan_candidates(v, ox, oy, nb):
    """Rows that may be vertices of the convex hull (a superset, up to float error: the
    solver's hull is checked exactly afterwards).  The farthest row from ``o`` (a point
    inside the hull) in each of ``nb`` pseudo-angle slices spans a star polygon inside the
    hull; a row strictly inside it (by a relative margin) is no vertex (Akl-Toussaint with
    many directions)."""
    n = v.shape[0]
    bd = np.full(nb, -1.0)
    bi = np.full(nb, -1, np.intp)
    ang = np.empty(n)
    sc = nb / 4.0
    for i in range(n):
        dx = v[i, 0] - ox
        dy = v[i, 1] - oy
        ang[i] = _pseudo(dx, dy)
        b = min(int(ang[i] * sc), nb - 1)
        d2 = dx * dx + dy * dy
        if d2 > bd[b]:
            bd[b] = d2
            bi[b] = i
    far = bi[bi >= 0]
    nf = far.shape[0]
    if nf < 3:
        return np.arange(n)
    pos = np.empty(nb, np.intp)  # slice -> position of its (or the previous) far row
    j = -1
    for b in range(nb):
        if bi[b] >= 0:
            j += 1
        pos[b] = j
    keep = np.empty(n, np.intp)
    k = 0
    for i in range(n):
        px = v[i, 0]
        py = v[i, 1]
        a = ang[i]
        b = min(int(a * sc), nb - 1)
        p = pos[b]
        f = far[p]
        if a >= ang[f]:
            ia, ib = f, far[(p + 1) % nf]
        else:
            ia, ib = far[(p - 1) % nf], f
        ex = v[ib, 0] - v[ia, 0]
        ey = v[ib, 1] - v[ia, 1]
        qx = px - v[ia, 0]
        qy = py - v[ia, 1]
        cr = ex * qy - ey * qx
        if cr > 1e-9 * (abs(ex) + abs(ey)) * (abs(qx) + abs(qy)):
            continue
        keep[k] = i
        k += 1
    return keep[:k].copy()


@_jit
def _chain_push(x, y, h, k, lo, i, e, u):
    """Pop the turns of ``h[:k]`` (keeping ``lo`` points) that are not strict left turns
    towards ``i``, push ``i``: ``(k, unsure)``."""
    unsure = False
    while k >= lo + 2:
        s = _orient(x[h[k - 2]], y[h[k - 2]], x[h[k - 1]], y[h[k - 1]], x[i], y[i], e, u)
        if s == 0:
            unsure = True
        if s > 0:
            break
        k -= 1
    h[k] = i
    return k + 1, unsure


@_jit
def monotone_chain(x, y, e, u):
    """Andrew's monotone chain on points sorted by (x, y), distinct, with the orientation
    float filter of the verifier: ``(hull positions CCW from the first, unsure)``;
    ``unsure`` when some turn could not be decided in floats (the caller then uses the
    exact chain)."""
    n = x.shape[0]
    h = np.empty(2 * n + 1, np.intp)
    k = 0
    unsure = False
    for i in range(n):
        k, un = _chain_push(x, y, h, k, 0, i, e, u)
        unsure |= un
    lo = k - 1
    for i in range(n - 2, -1, -1):
        k, un = _chain_push(x, y, h, k, lo, i, e, u)
        unsure |= un
    return h[:k - 1].copy(), unsure


@_jit
def sector_nearest(v, cx, cy, nsec):
    """The nearest row to ``c`` in each of ``nsec`` pseudo-angle sectors (-1 if empty)."""
    bd = np.full(nsec, np.inf)
    bi = np.full(nsec, -1, np.intp)
    sc = nsec / 4.0
    for i in range(v.shape[0]):
        dx = v[i, 0] - cx
        dy = v[i, 1] - cy
        b = min(int(_pseudo(dx, dy) * sc), nsec - 1)
        d2 = dx * dx + dy * dy
        if d2 < bd[b]:
            bd[b] = d2
            bi[b] = i
    return bi
