"""Chunked single passes over large point arrays: the float filters the verifiers use.

Every pass over the data walks it in blocks of ``CHUNK`` rows with small scratch buffers
that stay in cache and are reused, instead of materialising full-size temporaries: a fresh
8 MB temporary costs more in page faults than the arithmetic it holds.  Each function
returns only reductions (sums, extremes) and the few indices its caller asked for.

The solvers' own passes (Kasa and Gauss-Newton sums) are in :mod:`reference.solvers.passes`.
"""

from __future__ import annotations

import math

import numpy as np

from reference.exact.numbers import U


CHUNK = 1 << 16

#: rows from which the compiled kernels of :mod:`reference.exact._kernels` are used (below,
#: the numpy blocks: small inputs never import numba)
JIT_MIN_ROWS = 1 << 15

_KERNELS = []


def kernels(n: int):
    """The compiled kernels module for an array of ``n`` rows, or ``None`` (small arrays,
    or numba not installed): the caller then runs its numpy blocks, which compute the
    same floats."""
    if n < JIT_MIN_ROWS:
        return None
    if not _KERNELS:
        try:
            from reference.exact import _kernels
        except ImportError:  # numba missing: the numpy path is complete on its own
            _kernels = None
        _KERNELS.append(_kernels)
    return _KERNELS[0]


def sq_dist(blk, cx, cy, d2, t):
    """``d2 = (x - cx)^2 + (y - cy)^2`` for the rows of ``blk``, in place (``t`` scratch)."""
    np.subtract(blk[:, 0], cx, out=d2)
    np.multiply(d2, d2, out=d2)
    np.subtract(blk[:, 1], cy, out=t)
    np.multiply(t, t, out=t)
    np.add(d2, t, out=d2)


def blocks(n):
    for a in range(0, n, CHUNK):
        yield a, min(n, a + CHUNK)


_INF_BITS = 0x7FF0000000000000


def finite_range(v: np.ndarray):
    """``(finite, amax, amin)`` of a C-contiguous float64 array with the compiled kernel:
    are all values finite, the largest ``|x|`` and the smallest nonzero ``|x|`` (inf if
    none); ``None`` when the kernel is not used (small array, no numba, not contiguous)."""
    k = kernels(v.shape[0] if v.ndim else 0)
    if k is None or not v.flags.c_contiguous or v.dtype != np.float64:
        return None
    hi, lo = k.abs_bits_range(v.reshape(-1).view(np.uint64))
    hi, lo = int(hi), int(lo)
    if hi >= _INF_BITS:
        return False, math.inf, 0.0
    amax = float(np.array(hi, dtype=np.uint64).view(np.float64))
    amin = math.inf if lo == 2**64 - 1 else float(np.array(lo + 1, dtype=np.uint64).view(np.float64))
    return True, amax, amin


def column_ranges(v: np.ndarray):
    """``(lo, hi)`` arrays of the per-column minima and maxima of a finite ``(n, d)`` float
    array (``n >= 1``): the compiled kernel for large C-contiguous float64 arrays, else
    numpy's column reductions (the same values: comparisons only)."""
    k = kernels(v.shape[0])
    if k is not None and v.flags.c_contiguous and v.dtype == np.float64 and v.ndim == 2:
        return k.column_ranges(v)
    return (np.array([v[:, j].min() for j in range(v.shape[1])]),
            np.array([v[:, j].max() for j in range(v.shape[1])]))


def radial_extremes(v, cx, cy, *, block_maxima=None):
    """Farthest and nearest point from (cx, cy): ``(d2max, imax, d2min, imin)`` in float.

    ``block_maxima``, a list, receives ``(d2, index)`` of the farthest point of every
    block: a cheap sample of far points spread over the data."""
    n = v.shape[0]
    k = kernels(n)
    if k is not None:
        if block_maxima is None:
            hi, ih, lo, il = k.radial_extremes(v, float(cx), float(cy))
        else:
            hi, ih, lo, il, bd, bi = k.radial_extremes_blocks(v, float(cx), float(cy), CHUNK)
            block_maxima.extend(zip(bd.tolist(), bi.tolist()))
        return float(hi), int(ih), float(lo), int(il)
    best_hi, i_hi, best_lo, i_lo = -np.inf, 0, np.inf, 0
    buf = np.empty(CHUNK)
    tmp = np.empty(CHUNK)
    for a, b in blocks(n):
        m = b - a
        d2, t = buf[:m], tmp[:m]
        blk = v[a:b]
        sq_dist(blk, cx, cy, d2, t)
        k = int(np.argmax(d2))
        if block_maxima is not None:
            block_maxima.append((float(d2[k]), a + k))
        if d2[k] > best_hi:
            best_hi, i_hi = float(d2[k]), a + k
        k = int(np.argmin(d2))
        if d2[k] < best_lo:
            best_lo, i_lo = float(d2[k]), a + k
    return best_hi, i_hi, best_lo, i_lo


def radial_outside(v, cx, cy, lo2, hi2):
    """Indices and float squared distances of the points with ``d2 <= lo2`` or
    ``d2 >= hi2`` about (cx, cy), plus ``(d2max, d2min)`` over all points."""
    n = v.shape[0]
    k = kernels(n)
    if k is not None:
        idx, d2v, dmax, dmin = k.radial_outside(v, float(cx), float(cy), float(lo2), float(hi2))
        return idx, d2v, float(dmax), float(dmin)
    buf = np.empty(CHUNK)
    tmp = np.empty(CHUNK)
    mask = np.empty(CHUNK, dtype=bool)
    m2 = np.empty(CHUNK, dtype=bool)
    idx_parts, d2_parts = [], []
    dmax, dmin = -np.inf, np.inf
    for a, b in blocks(n):
        m = b - a
        d2, t = buf[:m], tmp[:m]
        blk = v[a:b]
        sq_dist(blk, cx, cy, d2, t)
        dmax = max(dmax, float(d2.max()))
        dmin = min(dmin, float(d2.min()))
        mk = mask[:m]
        np.less_equal(d2, lo2, out=mk)
        np.greater_equal(d2, hi2, out=m2[:m])
        np.logical_or(mk, m2[:m], out=mk)
        k = np.flatnonzero(mk)
        if k.size:
            idx_parts.append(k + a)
            d2_parts.append(d2[k].copy())
    idx = np.concatenate(idx_parts) if idx_parts else np.zeros(0, dtype=np.intp)
    d2v = np.concatenate(d2_parts) if d2_parts else np.zeros(0)
    return idx, d2v, dmax, dmin


def extreme_candidates(v, cx, cy, e, band):
    """The points that may be an extreme of the distances from ``(cx, cy)`` or lie within
    ``band`` of one, as :func:`reference.verifier.circle_radial.exact_extremes` selects
    them: with ``(M, m)`` the float ``(max d2, min d2)`` and ``e`` the bound on the error
    of a float ``d2``, the rows with ``d2 >= thr_out`` or ``d2 <= thr_in``, where
    ``s = sqrt(max(M - e, 0)) (1 - 4u) - band (1 + 4u)``,
    ``thr_out = max(s, 0)^2 (1 - 4u) - e``, ``t = (sqrt(m + e) + band)(1 + 4u)`` and
    ``thr_in = t^2 (1 + 4u) + e``.

    Returns ``(pos, d2, thr_in, thr_out)``, or ``None`` when a threshold is not finite.
    Large arrays take one compiled pass (a superset by running thresholds, then this exact
    filter); small ones the float extremes, then :func:`radial_outside`: the same rows.
    """
    c4 = 4 * U
    k = kernels(v.shape[0])
    if k is not None:
        idx, d2, M, m = k.extreme_candidates(v, float(cx), float(cy), float(e), float(band), c4)
    else:
        M, _, m, _ = radial_extremes(v, cx, cy)
    s = math.sqrt(max(M - e, 0.0)) * (1 - c4) - band * (1 + c4)
    thr_out = max(s, 0.0) ** 2 * (1 - c4) - e
    t = (math.sqrt(m + e) + band) * (1 + c4)
    thr_in = t * t * (1 + c4) + e
    if not (math.isfinite(thr_out) and math.isfinite(thr_in)):
        return None
    if k is None:
        idx, d2, _, _ = radial_outside(v, cx, cy, thr_in, thr_out)
    else:
        keep = (d2 <= thr_in) | (d2 >= thr_out)
        idx, d2 = idx[keep], d2[keep]
    return idx, d2, thr_in, thr_out
