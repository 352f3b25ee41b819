"""Chunked single passes for the circle solvers: the Kasa start and Gauss-Newton sums.

Same discipline as :mod:`reference.exact.passes` (blocks of ``CHUNK`` rows, reused scratch
buffers, reductions only); nothing here is used by a verifier.
"""

from __future__ import annotations

import numpy as np

from reference.exact.passes import blocks, CHUNK, kernels as _exact_kernels, sq_dist


def _kernels(n: int):
    """The compiled sums of :mod:`reference.solvers._kernels` for ``n`` rows, or ``None``
    (small arrays or no numba: the numpy blocks below)."""
    if _exact_kernels(n) is None:
        return None
    from reference.solvers import _kernels as k
    return k


def _kernels3d(n: int):
    """The compiled sums of :mod:`reference.solvers._kernels3d` (the sphere's solvers and
    the 3-D least-squares start) for ``n`` rows, or ``None`` as :func:`_kernels`."""
    if _exact_kernels(n) is None:
        return None
    from reference.solvers import _kernels3d as k
    return k


def bbox(v: np.ndarray):
    """(xmin, xmax, ymin, ymax) of an (n, 2) array."""
    x, y = v[:, 0], v[:, 1]
    return float(x.min()), float(x.max()), float(y.min()), float(y.max())


def kasa_sums(v, ox, oy, *, with_z: bool = True, scale: float = 1.0):
    """One pass of sums about (ox, oy) for the Kasa normal equations and the scatter matrix,
    and the bounding box with its extreme points.

    The shifted coordinates are multiplied by *scale* (a power of two, so exactly) before
    the sums: data far above or below unit size would overflow or underflow in the cubic
    sums otherwise.

    Returns ``(sums, box)``: ``sums = (sx, sy, sxx, sxy, syy, sxz, syz, sz)`` with
    ``z = x^2 + y^2`` of the shifted coordinates; ``box = (xmin, xmax, ymin, ymax)`` and
    ``arg = (i_xmin, i_xmax, i_ymin, i_ymax)``.
    """
    n = v.shape[0]
    k = _kernels(n)
    if k is not None:
        acc, box, arg = k.kasa_sums(v, float(ox), float(oy), float(scale), bool(with_z))
        arg = tuple(int(t) for t in arg)
        box = (float(v[arg[0], 0]), float(v[arg[1], 0]), float(v[arg[2], 1]),
               float(v[arg[3], 1]))
        return tuple(float(t) for t in acc), box, arg
    xb, yb, zb, y2 = np.empty(CHUNK), np.empty(CHUNK), np.empty(CHUNK), np.empty(CHUNK)
    acc = np.zeros(8)
    box = [np.inf, -np.inf, np.inf, -np.inf]
    arg = [0, 0, 0, 0]
    for a, b in blocks(n):
        m = b - a
        x, y, z = xb[:m], yb[:m], zb[:m]
        blk = v[a:b]
        np.subtract(blk[:, 0], ox, out=x)
        np.subtract(blk[:, 1], oy, out=y)
        if scale != 1.0:
            x *= scale
            y *= scale
        # extremes of the original coordinates (a shifted tie may hide an ulp)
        for k, arr in ((0, blk[:, 0]), (2, blk[:, 1])):
            i, j = int(np.argmin(arr)), int(np.argmax(arr))
            if arr[i] < box[k]:
                box[k], arg[k] = float(arr[i]), a + i
            if arr[j] > box[k + 1]:
                box[k + 1], arg[k + 1] = float(arr[j]), a + j
        if not with_z:  # scatter only: no Kasa right-hand side
            acc[:5] += (float(x.sum()), float(y.sum()), float(np.einsum("i,i->", x, x)),
                        float(np.einsum("i,i->", x, y)), float(np.einsum("i,i->", y, y)))
            continue
        np.multiply(x, x, out=z)
        sxx = float(z.sum())
        syy = float(np.einsum("i,i->", y, y))
        np.multiply(y, y, out=y2[:m])
        z += y2[:m]
        acc += (float(x.sum()), float(y.sum()), sxx, float(np.einsum("i,i->", x, y)), syy,
                float(np.einsum("i,i->", x, z)), float(np.einsum("i,i->", y, z)),
                float(z.sum()))
    # the box of the original coordinates: the extreme points themselves
    box = (float(v[arg[0], 0]), float(v[arg[1], 0]), float(v[arg[2], 1]), float(v[arg[3], 1]))
    return tuple(float(t) for t in acc), box, tuple(arg)


def gn_sums(v, cx, cy):
    """Sums for one Gauss-Newton step of the least-squares circle about (cx, cy):
    ``(sdx, sdy, sd, sux, suy, suxx, suxy, suyy)`` with ``u = (p - c) / |p - c|``.
    Returns ``None`` if a point coincides with the centre."""
    n = v.shape[0]
    k = _kernels(n)
    if k is not None:
        acc, ok = k.gn_sums(v, float(cx), float(cy))
        return tuple(float(t) for t in acc) if ok else None
    dxb, dyb, db, uxb, uyb = (np.empty(CHUNK) for _ in range(5))
    acc = np.zeros(8)
    for a, b in blocks(n):
        m = b - a
        dx, dy, d, ux, uy = dxb[:m], dyb[:m], db[:m], uxb[:m], uyb[:m]
        blk = v[a:b]
        np.subtract(blk[:, 0], cx, out=dx)
        np.subtract(blk[:, 1], cy, out=dy)
        np.multiply(dx, dx, out=d)
        np.multiply(dy, dy, out=ux)
        np.add(d, ux, out=d)
        np.sqrt(d, out=d)
        if not d.min() > 0:
            return None
        np.divide(dx, d, out=ux)
        np.divide(dy, d, out=uy)
        acc += (float(dx.sum()), float(dy.sum()), float(d.sum()), float(ux.sum()),
                float(uy.sum()), float(np.einsum("i,i->", ux, ux)),
                float(np.einsum("i,i->", ux, uy)), float(np.einsum("i,i->", uy, uy)))
    return tuple(float(t) for t in acc)


def radial_stats(v, cx, cy):
    """``(sum d, d min, d max)`` of the distances about (cx, cy) (one pass, reductions
    only)."""
    n = v.shape[0]
    k = _kernels(n)
    if k is not None:
        s, lo, hi = k.radial_stats(v, float(cx), float(cy))
        return float(s), float(lo), float(hi)
    db, tb = np.empty(CHUNK), np.empty(CHUNK)
    s, lo, hi = 0.0, np.inf, -np.inf
    for a, b in blocks(n):
        m = b - a
        d, t = db[:m], tb[:m]
        blk = v[a:b]
        sq_dist(blk, cx, cy, d, t)
        np.sqrt(d, out=d)
        s += float(d.sum())
        lo = min(lo, float(d.min()))
        hi = max(hi, float(d.max()))
    return s, lo, hi
