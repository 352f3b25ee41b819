"""What the fit entry points (:mod:`._fit`) and the method implementations
(:mod:`._algebraic`, :mod:`._geometric`) share: the error a method raises, the centred and
scaled coordinates every method works on, and the conic's canonical form and mapping back.

All methods work on centred and isotropically scaled coordinates
``x' = (x - m) / s`` (``m`` the centroid, ``s`` the RMS distance to it); :func:`_denormalize`
maps a conic in that frame back to the original coordinates (unit 2-norm, ``A + C > 0``).
"""

from __future__ import annotations

import math

import numpy as np

from reference import InvalidInputError, ToleranceError

__all__ = ["EllipseFitError", "normalize_points"]


class EllipseFitError(ToleranceError):
    """A method could not produce a conic (e.g. no ellipse-specific solution exists), or an
    ellipse-only quantity was asked of a fit that is not an ellipse.

    Examples
    --------
    Six points on the hyperbola ``x^2 - y^2 = 1``: the algebraic ``lsm`` fit reproduces the
    hyperbola, which has no orthogonal residuals to an ellipse:

    >>> from tolerance.ellipse import EllipseFitError, fit_ellipse
    >>> r = 2 ** 0.5
    >>> fit = fit_ellipse([[1, 0], [-1, 0], [r, 1], [r, -1], [-r, 1], [-r, -1]], "lsm")
    >>> fit.conic_type.value, fit.semi_axes
    ('hyperbola', None)
    >>> try:
    ...     fit.residuals([[0, 0]])
    ... except EllipseFitError as exc:
    ...     print(exc)
    the lsm fit is a hyperbola, not an ellipse: it has no orthogonal residuals
    """


def normalize_points(p: np.ndarray):
    """Centroid ``m`` and RMS radius ``s`` of the points, and ``(p - m) / s``.

    Examples
    --------
    >>> m, s, q = normalize_points(np.array([[1.0, 1.0], [3.0, 1.0]]))
    >>> m.tolist(), s, q.tolist()
    ([2.0, 1.0], 1.0, [[-1.0, 0.0], [1.0, 0.0]])
    """
    d = _Scaled.from_points(p)
    return np.array(d.m), d.s, d.q


_CHUNK = 1 << 15


class _Scaled:
    """Centred, isotropically scaled coordinates and their moments (computed once).

    ``x, y``: contiguous 1-D arrays; ``S = Z Z^T / n`` with ``Z`` the (6, n) design rows
    ``x^2, xy, y^2, x, y, 1`` (accumulated block by block).
    """

    def __init__(self, x, y, m=(0.0, 0.0), s=1.0, points=None):
        self.x, self.y, self.m, self.s = x, y, m, s
        self.n = len(x)
        self._S = self._q = self._lo = None
        self._points = points

    @classmethod
    def from_points(cls, p):
        p = np.asarray(p, dtype=np.float64)
        x = np.ascontiguousarray(p[:, 0])
        y = np.ascontiguousarray(p[:, 1])
        n = len(x)
        mx, my = float(x.sum()) / n, float(y.sum()) / n
        x -= mx
        y -= my
        # second pass: the centroid of the centred data (removes the rounding of the first)
        cx, cy = float(x.sum()) / n, float(y.sum()) / n
        x -= cx
        y -= cy
        mx, my = mx + cx, my + cy
        ss = (float(np.dot(x, x)) + float(np.dot(y, y))) / n
        if ss == 0.0:
            raise InvalidInputError("points: all points coincide (a circle of zero size)")
        sc = math.sqrt(ss)
        x *= 1.0 / sc
        y *= 1.0 / sc
        return cls(x, y, (mx, my), sc, p)

    def lo(self):
        """``(xl, yl)``: what the float coordinates miss of the exact scaled points,
        ``(p - m) / s = x + xl`` to about ``u^2 |x|`` (``m``, ``s`` the floats the fit maps
        back with).  ``p - m`` exactly by TwoSum, ``x s`` by TwoProduct, and their
        difference is exact (Sterbenz).  Zeros when the original points are not kept (the
        scaled points were given)."""
        if self._lo is None:
            if self._points is None:
                z = np.zeros(self.n)
                self._lo = (z, z)
            else:
                from reference.solvers._compensated import two_prod, two_sum
                out = []
                for j, q in enumerate((self.x, self.y)):
                    t, e = two_sum(self._points[:, j], -self.m[j])
                    hp, he = two_prod(q, self.s)
                    out.append(((t - hp) + (e - he)) / self.s)
                self._lo = tuple(out)
        return self._lo

    @classmethod
    def of(cls, q):
        if isinstance(q, _Scaled):
            return q
        q = np.asarray(q, dtype=np.float64)
        return cls(np.ascontiguousarray(q[:, 0]), np.ascontiguousarray(q[:, 1]))

    @property
    def q(self):
        if self._q is None:
            self._q = np.column_stack([self.x, self.y])
        return self._q

    def chunks(self, size=_CHUNK):
        """Yield (x, y, Z) per block of points, Z the (6, m) design rows (a reused buffer,
        so that large inputs stream through the cache instead of allocating n x 6)."""
        buf = np.empty((6, min(size, self.n)))
        buf[5] = 1.0
        for i in range(0, self.n, size):
            x = self.x[i:i + size]
            y = self.y[i:i + size]
            m = len(x)
            Z = buf[:, :m]
            np.multiply(x, x, out=Z[0])
            np.multiply(x, y, out=Z[1])
            np.multiply(y, y, out=Z[2])
            Z[3] = x
            Z[4] = y
            if m < buf.shape[1]:
                Z[5] = 1.0
            yield x, y, Z

    @property
    def S(self):
        if self._S is None:
            S = np.zeros((6, 6))
            for _, _, Z in self.chunks():
                S += Z @ Z.T
            self._S = S / self.n
        return self._S


def _check_spread(d: _Scaled):
    S = d.S
    cov = np.array([[S[3, 3], S[3, 4]], [S[3, 4], S[4, 4]]])
    ev = np.linalg.eigvalsh(cov)
    if ev[0] <= 1e-20 * ev[1]:
        raise InvalidInputError(
            f"points: all points lie on a line (spread ratio {math.sqrt(max(ev[0], 0) / ev[1]):.3g}); "
            "an ellipse needs points spread in two directions")
    w = np.linalg.eigvalsh(S)
    if w[1] <= 1e-13 * w[-1]:
        raise InvalidInputError("points: fewer than 5 distinct points (the 6 x 6 moment "
                                "matrix has rank below 5); an ellipse needs 5")


def _denormalize(v, m, s):
    """Conic in x' = (x - m)/s to the conic in x (same zero set), unit norm, A + C >= 0."""
    A, B, C, D, E, F = v
    # scale: x' = (x - m)/s -> multiply through by s^2
    A2, B2, C2 = A, B, C
    D2, E2, F2 = D * s, E * s, F * s * s
    mx, my = m
    Dn = D2 - 2 * A2 * mx - B2 * my
    En = E2 - B2 * mx - 2 * C2 * my
    Fn = A2 * mx * mx + B2 * mx * my + C2 * my * my - D2 * mx - E2 * my + F2
    w = np.array([A2, B2, C2, Dn, En, Fn], dtype=float)
    return _canon(w)


def _canon(v):
    v = np.asarray(v, dtype=float)
    n = np.linalg.norm(v)
    if n == 0 or not np.isfinite(n):
        return v
    v = v / n
    if v[0] + v[2] < 0 or (v[0] + v[2] == 0 and v[5] > 0):
        v = -v
    return v
