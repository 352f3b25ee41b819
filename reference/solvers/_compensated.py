"""Error-free transformations on numpy arrays, for solvers that refine a float64 fit with
residuals computed more accurately than float64 (the least-squares circle and the geometric
ellipse of :mod:`tolerance.ellipse`).

Knuth's TwoSum and Dekker's TwoProduct (Dekker 1971, "A floating-point technique for
extending the available precision"; Ogita, Rump & Oishi 2005, algorithms 3.1 and 3.3):
``a + b = s + e`` and ``a * b = p + e`` exactly in round-to-nearest float64, the error term
itself a float.  Vectorised with plain numpy operations (numpy has no fused multiply-add), so
TwoProduct splits each factor into two 26-bit halves: exact as long as no intermediate
overflows (``|a|, |b| < 2^995``) or underflows into subnormals (then the error term is only
approximate; callers scale their data to about unit size by a power of two first).

Nothing here is used by a verifier.
"""

from __future__ import annotations

import numpy as np

__all__ = ["two_sum", "two_prod", "dot2", "dd_add", "dd_mul", "dd_div", "dd_sqrt",
           "circle_residual_sums"]

_SPLIT = 134217729.0  # 2^27 + 1, Dekker's splitter for 53-bit significands


def two_sum(a, b):
    """``(s, e)`` with ``s = fl(a + b)`` and ``a + b = s + e`` exactly (Knuth's TwoSum).

    Parameters
    ----------
    a, b : float or numpy.ndarray
        Float64 operands (broadcast).

    Returns
    -------
    tuple of numpy.ndarray
        The rounded sum and its exact rounding error.

    Examples
    --------
    >>> s, e = two_sum(1.0, 2.0 ** -60)
    >>> float(s), float(e) == 2.0 ** -60
    (1.0, True)
    """
    s = np.add(a, b)
    bb = s - a
    return s, (a - (s - bb)) + (b - bb)


def dot2(A, x):
    """``A @ x`` as if computed in twice the working precision (Ogita, Rump & Oishi 2005,
    Dot2, with a pairwise TwoSum tree): the products split exactly by TwoProduct, their
    sum by TwoSum level by level, the error terms added in float64.  Returns ``(hi, lo)``
    with ``hi + lo`` within about ``u |A x| + n u^2 |A| |x|`` of the exact value.

    Parameters
    ----------
    A : numpy.ndarray, (k, n)
    x : numpy.ndarray, (n,)

    Returns
    -------
    tuple of numpy.ndarray, each (k,)

    Examples
    --------
    >>> A = np.array([[1e16, 1.0, -1e16]])
    >>> hi, lo = dot2(A, np.array([1.0, 1.0, 1.0]))
    >>> float((A @ np.ones(3))[0]), float(hi[0] + lo[0])
    (0.0, 1.0)
    """
    p, e = two_prod(np.asarray(A, dtype=np.float64), np.asarray(x, dtype=np.float64))
    lo = e.sum(axis=1)
    while p.shape[1] > 1:
        if p.shape[1] % 2:
            p = np.concatenate([p, np.zeros((p.shape[0], 1))], axis=1)
        p, err = two_sum(p[:, 0::2], p[:, 1::2])
        lo = lo + err.sum(axis=1)
    hi, err = two_sum(p[:, 0], lo)
    return hi, err


def dd_mul(xh, xl, yh, yl):
    """``(xh + xl) (yh + yl)`` as a two-float ``(h, l)``: TwoProduct of the leading parts
    plus the cross terms (``xl yl`` dropped), relative error about ``4 u^2`` when the
    trailing parts are at most ``u`` of the leading ones (Dekker 1971, mul2).

    Examples
    --------
    >>> h, l = dd_mul(1.0 + 2.0 ** -30, 0.0, 1.0 + 2.0 ** -30, 0.0)
    >>> float(h) == 1.0 + 2.0 ** -29, float(l) == 2.0 ** -60
    (True, True)
    """
    h, e = two_prod(xh, yh)
    return h, e + (xh * yl + xl * yh)


def dd_add(xh, xl, yh, yl):
    """``(xh + xl) + (yh + yl)`` as a two-float ``(h, l)`` (TwoSum of the leading parts,
    the trailing ones added to the error; Dekker 1971, add2 without renormalisation).

    Examples
    --------
    >>> h, l = dd_add(1.0, 2.0 ** -60, -1.0, 2.0 ** -61)
    >>> float(h), float(l) == 1.5 * 2.0 ** -60
    (0.0, True)
    """
    h, e = two_sum(xh, yh)
    return h, e + (xl + yl)


def dd_div(xh, xl, yh, yl):
    """``(xh + xl) / (yh + yl)`` as a two-float: the float quotient ``q`` and the exact
    remainder ``x - q yh`` (TwoProduct) corrected by ``xl - q yl``, divided by ``yh``.

    Examples
    --------
    >>> h, l = dd_div(1.0, 0.0, 3.0, 0.0)
    >>> abs(float(h) + float(l) - 1 / 3) < 1e-16, 0 < abs(float(l)) < 1e-16
    (True, True)
    """
    q = np.divide(xh, yh)
    p, e = two_prod(q, yh)
    return q, (((xh - p) - e) + (xl - q * yl)) / yh


def dd_sqrt(xh, xl):
    """``sqrt(xh + xl)`` as a two-float: the float root ``r`` and one Newton correction
    ``(x - r^2) / (2 r)`` with ``r^2`` by TwoProduct (``x > 0``).

    Examples
    --------
    >>> h, l = dd_sqrt(2.0, 0.0)
    >>> float(h) == 2 ** 0.5, 0 < abs(float(l)) < 2e-16
    (True, True)
    """
    r = np.sqrt(xh)
    p, e = two_prod(r, r)
    return r, (((xh - p) - e) + xl) / (2.0 * r)


def _split(a):
    c = _SPLIT * a
    hi = c - (c - a)
    return hi, a - hi


def two_prod(a, b):
    """``(p, e)`` with ``p = fl(a * b)`` and ``a * b = p + e`` exactly (Dekker's TwoProduct
    with Veltkamp's split; exact for ``|a|, |b| < 2^995`` away from the subnormal range).

    Parameters
    ----------
    a, b : float or numpy.ndarray
        Float64 operands (broadcast).

    Returns
    -------
    tuple of numpy.ndarray
        The rounded product and its exact rounding error.

    Examples
    --------
    >>> x = 1.0 + 2.0 ** -30
    >>> p, e = two_prod(x, x)          # x^2 = 1 + 2^-29 + 2^-60
    >>> float(p) == 1.0 + 2.0 ** -29, float(e) == 2.0 ** -60
    (True, True)
    """
    p = np.multiply(a, b)
    ah, al = _split(np.asarray(a, dtype=np.float64))
    bh, bl = _split(np.asarray(b, dtype=np.float64))
    return p, ((ah * bh - p) + ah * bl + al * bh) + al * bl


def circle_residual_sums(v, cx, cy, sig, r0):
    """One pass of compensated Gauss-Newton sums of the least-squares circle about
    ``(cx, cy)`` (the kernel of :func:`reference.solvers.circle.lsc._compensated_step`).

    With ``x_i - cx = xh + xl`` exactly (TwoSum), both scaled by ``sig`` (a power of two),
    ``d_i^2 - r^2`` (``r = sig r0``) from TwoProduct and TwoSum terms, and
    ``r_i = (d_i^2 - r^2) / (d_i + r)`` (``d_i`` the float distance): the sums
    ``(sum r_i, sum ux, sum uy, sum ux r, sum uy r, sum ux^2, sum ux uy, sum uy^2)`` with
    ``u = (xh, yh) / d_i``, accumulated per block of 512 rows.

    Parameters
    ----------
    v : numpy.ndarray, (n, 2)
        Float64 points.
    cx, cy, sig, r0 : float
        Centre, power-of-two scale, and the radius the residuals are taken from.

    Returns
    -------
    (numpy.ndarray, bool)
        The 8 sums (in the scaled units) and whether every ``d_i > 0``.

    Examples
    --------
    >>> acc, ok = circle_residual_sums(np.array([[1.0, 0.0], [0.0, 2.0]]), 0.0, 0.0, 0.5, 1.5)
    >>> ok, [float(t) for t in acc[:3]]
    (True, [0.0, 1.0, 1.0])
    """
    v = np.ascontiguousarray(v, dtype=np.float64)
    k = _kernel(v.shape[0])
    if k is not None:
        return k(v, float(cx), float(cy), float(sig), float(r0))
    return _circle_sums_numpy(v, cx, cy, sig, r0)


def _circle_sums_numpy(v, cx, cy, sig, r0):
    from reference.exact.passes import blocks
    q0, q1 = two_prod(r0 * sig, r0 * sig)
    acc = np.zeros(8)
    for a, b in blocks(v.shape[0]):
        blk = v[a:b]
        xh, xl = two_sum(blk[:, 0], -cx)
        yh, yl = two_sum(blk[:, 1], -cy)
        xh *= sig
        xl *= sig
        yh *= sig
        yl *= sig
        px, ex = two_prod(xh, xh)
        py, ey = two_prod(yh, yh)
        s2, es = two_sum(px, py)
        d = np.sqrt(s2)
        if not d.min() > 0:
            return acc, False
        # d^2 - r^2: the large terms cancel exactly (Sterbenz) near the circle
        r = ((s2 - q0) + (((es + ex) + (ey - q1)) + 2.0 * (xh * xl + yh * yl))) / (d + r0 * sig)
        ux, uy = xh / d, yh / d
        acc += (float(r.sum()), float(ux.sum()), float(uy.sum()), float(ux @ r),
                float(uy @ r), float(ux @ ux), float(ux @ uy), float(uy @ uy))
    return acc, True


_KERNEL = []


def _kernel(n):
    """The compiled pass (numba, strict IEEE arithmetic: no fastmath, which would undo the
    error-free transformations) for ``n`` rows at or above the project's threshold for
    compiled passes, else ``None``."""
    from reference.exact.passes import JIT_MIN_ROWS
    if n < JIT_MIN_ROWS:
        return None
    if not _KERNEL:
        try:
            import numba
        except ImportError:  # the numpy blocks compute the same sums
            _KERNEL.append(None)
        else:
            _KERNEL.append(numba.njit(cache=True, nogil=True, error_model="numpy",
                                      boundscheck=False)(_circle_sums_loop))
    return _KERNEL[0]


def _circle_sums_loop(v, cx, cy, sig, r0):
    n = v.shape[0]
    rs = r0 * sig
    c = _SPLIT * rs
    rh = c - (c - rs)
    rl = rs - rh
    q0 = rs * rs
    q1 = ((rh * rh - q0) + 2.0 * rh * rl) + rl * rl
    acc = np.zeros(8)
    ok = True
    for a in range(0, n, 512):
        b = min(n, a + 512)
        s0 = s1 = s2 = s3 = s4 = s5 = s6 = s7 = 0.0
        for i in range(a, b):
            x = v[i, 0]
            xh = x - cx
            bb = xh - x
            xl = ((x - (xh - bb)) + (-cx - bb)) * sig
            xh *= sig
            y = v[i, 1]
            yh = y - cy
            bb = yh - y
            yl = ((y - (yh - bb)) + (-cy - bb)) * sig
            yh *= sig
            c = _SPLIT * xh
            hh = c - (c - xh)
            ll = xh - hh
            px = xh * xh
            ex = ((hh * hh - px) + 2.0 * hh * ll) + ll * ll
            c = _SPLIT * yh
            hh = c - (c - yh)
            ll = yh - hh
            py = yh * yh
            ey = ((hh * hh - py) + 2.0 * hh * ll) + ll * ll
            sq = px + py
            bb = sq - px
            es = (px - (sq - bb)) + (py - bb)
            d = np.sqrt(sq)
            if not d > 0.0:
                ok = False
                d = 1.0
            r = ((sq - q0) + (((es + ex) + (ey - q1)) + 2.0 * (xh * xl + yh * yl))) / (d + rs)
            ux = xh / d
            uy = yh / d
            s0 += r
            s1 += ux
            s2 += uy
            s3 += ux * r
            s4 += uy * r
            s5 += ux * ux
            s6 += ux * uy
            s7 += uy * uy
        acc += np.array((s0, s1, s2, s3, s4, s5, s6, s7))
    return acc, ok
