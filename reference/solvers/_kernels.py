"""Compiled one-pass sums (numba) for the circle solvers' :mod:`reference.solvers.passes`.

Solver code, never trusted: the sums may be reassociated (``fastmath`` reassociation,
contraction and no-NaN/no-inf, so that the loops vectorise: the data are validated finite); each is accumulated in blocks of ``_B`` rows and
the block sums are added, which keeps the rounding error of a sum near ``(_B + n/_B) u``
rather than ``n u``.  Imported by :mod:`reference.solvers.passes` only for large arrays
(the same threshold as :func:`reference.exact.passes.kernels`); ``cache=True``.
"""

from __future__ import annotations

from llvmlite import ir
import numba
from numba import types
from numba.core.extending import intrinsic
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
            ia, ib = f, far[p + 1 if p + 1 < nf else 0]
        else:
            ia, ib = far[p - 1 if p > 0 else nf - 1], f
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


# ----------------------------------------------------------- least squares, compensated

_strict = numba.njit(cache=True, nogil=True, error_model="numpy", boundscheck=False)


@intrinsic
def _fma(typingctx, a, b, c):
    """``a * b + c`` rounded once (LLVM's fma: the hardware instruction, or an exact
    software fallback where there is none)."""
    sig = types.float64(types.float64, types.float64, types.float64)

    def codegen(context, builder, signature, args):
        d = ir.DoubleType()
        fn = builder.module.declare_intrinsic("llvm.fma", [d], ir.FunctionType(d, [d, d, d]))
        return builder.call(fn, args)
    return sig, codegen


_INLINE = dict(inline="always", cache=True, nogil=True, error_model="numpy", boundscheck=False)


@numba.njit(**_INLINE)
def _two_diff(a, b):
    """``a - b`` as an exact two-float sum (TwoSum)."""
    hi = a - b
    bb = hi - a
    return hi, (a - (hi - bb)) - (b + bb)


@numba.njit(**_INLINE)
def _dot_dd(h0, l0, h1, l1, h2, l2, a0, a1, a2):
    """``(h + l) . a`` compensated: exact products (fma) and TwoSum on the large terms,
    so the result is correct to about ``u |result|`` plus ``u^2 |h| |a|``."""
    p0 = h0 * a0
    p1 = h1 * a1
    p2 = h2 * a2
    e = _fma(h0, a0, -p0) + _fma(h1, a1, -p1) + _fma(h2, a2, -p2)
    s = p0 + p1
    bb = s - p0
    e += (p0 - (s - bb)) + (p1 - bb)
    t = s + p2
    bb = t - s
    e += (s - (t - bb)) + (p2 - bb)
    return t + (e + (l0 * a0 + l1 * a1 + l2 * a2))


@numba.njit(**_INLINE)
def _coords(v, i, d, m0, V, ns):
    """Frame coordinates ``z = (x_i - m0) V`` of row ``i`` (``d`` = 2 or 3 columns): the
    centred coordinates as exact two-float sums, the last ``ns`` columns of ``V`` (the
    normals, tiny values beside the data) compensated (:func:`_dot_dd`), the others
    plain."""
    h0, l0 = _two_diff(v[i, 0], m0[0])
    h1, l1 = _two_diff(v[i, 1], m0[1])
    h2, l2 = 0.0, 0.0
    if d == 3:
        h2, l2 = _two_diff(v[i, 2], m0[2])
    z0 = h0 * V[0, 0] + h1 * V[1, 0]
    if d == 2:
        return z0, _dot_dd(h0, l0, h1, l1, 0.0, 0.0, V[0, 1], V[1, 1], 0.0), 0.0
    z0 += h2 * V[2, 0]
    if ns == 1:
        z1 = h0 * V[0, 1] + h1 * V[1, 1] + h2 * V[2, 1]
    else:
        z1 = _dot_dd(h0, l0, h1, l1, h2, l2, V[0, 1], V[1, 1], V[2, 1])
    return z0, z1, _dot_dd(h0, l0, h1, l1, h2, l2, V[0, 2], V[1, 2], V[2, 2])


_ZERO9 = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


@numba.njit(**_INLINE)
def _moments_add(m, p, q, r):
    """The 9 running sums ``(p, q, r, pp, pq, pr, qq, qr, rr)`` with one more row."""
    return (m[0] + p, m[1] + q, m[2] + r, m[3] + p * p, m[4] + p * q, m[5] + p * r,
            m[6] + q * q, m[7] + q * r, m[8] + r * r)


@numba.njit(**_INLINE)
def _add_sums(s1, s2, m):
    """Add a block's 9 sums of :func:`_moments_add` to the totals (upper triangle)."""
    s1[0] += m[0]
    s1[1] += m[1]
    s1[2] += m[2]
    s2[0, 0] += m[3]
    s2[0, 1] += m[4]
    s2[0, 2] += m[5]
    s2[1, 1] += m[6]
    s2[1, 2] += m[7]
    s2[2, 2] += m[8]


@_strict
def frame_pass(v, m0, V, ns, tau):
    """One compensated pass in the frame ``V``: ``(sum z, sum z z^T, cand, big)`` with
    ``z`` of :func:`_coords` (block sums of 512 rows), ``big`` the largest ``|z_b|`` of the
    axes' coordinates and ``cand`` the rows whose normal
    coordinate is within ``tau`` of its running max or min (``ns == 1``), or whose distance
    ``sqrt(z_1^2 + z_2^2)`` from the axis is within ``tau`` of its running max
    (``ns == 2``): a superset of the rows within ``tau`` of the final extremes."""
    n, d = v.shape
    s1 = np.zeros(3)
    s2 = np.zeros((3, 3))
    cand = np.empty(n, np.intp)
    k = 0
    hi, lo = -np.inf, np.inf
    big = 0.0
    for a in range(0, n, 512):
        acc = _ZERO9
        for i in range(a, min(n, a + 512)):
            z0, z1, z2 = _coords(v, i, d, m0, V, ns)
            acc = _moments_add(acc, z0, z1, z2)
            big = max(big, abs(z0), abs(z1) if (d == 3 and ns == 1) else 0.0)
            if ns == 2:
                w = np.sqrt(z1 * z1 + z2 * z2)
                if w > hi:
                    hi = w
                keep = w >= hi - tau
            else:
                w = z1 if d == 2 else z2
                if w > hi:
                    hi = w
                if w < lo:
                    lo = w
                keep = w >= hi - tau or w <= lo + tau
            if keep:
                cand[k] = i
                k += 1
        _add_sums(s1, s2, acc)
    s2[1, 0] = s2[0, 1]
    s2[2, 0] = s2[0, 2]
    s2[2, 1] = s2[1, 2]
    return s1[:d].copy(), s2[:d, :d].copy(), cand[:k].copy(), big


@_strict
def frame_residuals(v, m0, V, ns, mu, R):
    """Over the rows: max and min of ``r_0 = (z - mu) . R[:, 0]`` and max of
    ``r_0^2 + r_1^2``, ``z`` of :func:`_coords` (``R[:, 1]`` is zero for one normal)."""
    n, d = v.shape
    hi, lo, q = -np.inf, np.inf, 0.0
    for i in range(n):
        z0, z1, z2 = _coords(v, i, d, m0, V, ns)
        w0, w1, w2 = z0 - mu[0], z1 - mu[1], (z2 - mu[2]) if d == 3 else 0.0
        r0 = w0 * R[0, 0] + w1 * R[1, 0] + (w2 * R[2, 0] if d == 3 else 0.0)
        r1 = w0 * R[0, 1] + w1 * R[1, 1] + (w2 * R[2, 1] if d == 3 else 0.0)
        hi = max(hi, r0)
        lo = min(lo, r0)
        q = max(q, r0 * r0 + r1 * r1)
    return hi, lo, q


@_jit
def shifted_moments(v):
    """``(x0, sum (x - x0), sum (x - x0)(x - x0)^T)`` about the first row, 2 or 3 columns
    (one vectorised pass; a start for the frame, not the result)."""
    n, d = v.shape
    s1 = np.zeros(3)
    s2 = np.zeros((3, 3))
    x0, y0 = v[0, 0], v[0, 1]
    w0 = v[0, 2] if d == 3 else 0.0
    for a in range(0, n, 512):
        acc = _ZERO9
        for i in range(a, min(n, a + 512)):
            r = (v[i, 2] - w0) if d == 3 else 0.0
            acc = _moments_add(acc, v[i, 0] - x0, v[i, 1] - y0, r)
        _add_sums(s1, s2, acc)
    s2[1, 0] = s2[0, 1]
    s2[2, 0] = s2[0, 2]
    s2[2, 1] = s2[1, 2]
    return v[0].copy(), s1[:d].copy(), s2[:d, :d].copy()


@_strict
def heights_scan(v, nf, t_lo, t_hi):
    """One pass for the flat exchange: the heights ``h = x . nf`` (a float dot product of
    2 or 3 terms, within :func:`reference.verifier.flat_geometry.dot_error` of the exact
    value), the rows of the largest and smallest height, and the rows with ``h > t_hi`` /
    ``h < t_lo``."""
    n, d = v.shape
    h = np.empty(n)
    up = np.empty(n, np.intp)
    dn = np.empty(n, np.intp)
    ku = kd = 0
    imax = imin = 0
    n0, n1 = nf[0], nf[1]
    n2 = nf[2] if d == 3 else 0.0
    for i in range(n):
        t = v[i, 0] * n0 + v[i, 1] * n1
        if d == 3:
            t += v[i, 2] * n2
        h[i] = t
        if t > h[imax]:
            imax = i
        if t < h[imin]:
            imin = i
        if t > t_hi:
            up[ku] = i
            ku += 1
        elif t < t_lo:
            dn[kd] = i
            kd += 1
    return h, imax, imin, up[:ku].copy(), dn[:kd].copy()



