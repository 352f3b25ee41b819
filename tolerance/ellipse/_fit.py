"""Ellipse (conic) fitting, every method named by the criterion it minimises.

The public entry points: :func:`fit_ellipse`, its result :class:`EllipseFit`, and the
method registry (:func:`ellipse_methods`, :func:`register_ellipse_method`) with the built-in
methods of :mod:`._algebraic` and :mod:`._geometric`; the shared scaled coordinates and
:class:`EllipseFitError` are in :mod:`._common`.

All methods work on centred and isotropically scaled coordinates
``x' = (x - m) / s`` (``m`` the centroid, ``s`` the RMS distance to it) and map the result
back: the geometry (centre, semi-axes, angle) is computed from the conic in the scaled
frame, so it stays accurate 10^6 feature sizes from the origin; ``conic`` is also given in
the original coordinates (unit 2-norm, ``A + C > 0``), which far from the origin is
ill-conditioned by nature (``F`` ~ ``A |m|^2``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from reference import InvalidInputError, validate_points

from ._algebraic import _fit_direct, _fit_hyper, _fit_lsm, _fit_taubin, _fit_tls
from ._common import (EllipseFitError, _canon, _check_spread, _denormalize, _Scaled,
                      normalize_points)
from ._conic import (ConicGeometry, ConicType, _as_conic, _distance_xy, conic_to_geometric,
                     ellipse_distance)
from ._geometric import _fit_geometric

__all__ = ["EllipseFit", "EllipseFitError", "fit_ellipse", "ellipse_methods",
           "register_ellipse_method", "normalize_points"]


@dataclass(frozen=True)
class EllipseFit:
    """Result of an ellipse (conic) fit.

    Attributes
    ----------
    method : str
        Registry name of the method (``lsm``, ``tls``, ``direct``, ...).
    criterion : str
        What the method minimises, in words.
    conic_type : ConicType
        ``ELLIPSE`` or what the fitted conic is instead (hyperbola, parabola, ...).
    conic : tuple of 6 float
        ``[A, B, C, D, E, F]`` in the original coordinates, unit 2-norm, ``A + C >= 0``.
    center, semi_axes, angle
        Ellipse geometry (``semi_axes[0] >= semi_axes[1]``; ``angle`` of the first axis, in
        ``(-pi/2, pi/2]``); ``None`` unless ``conic_type`` is ``ELLIPSE``.  ``center`` is
        also set for a hyperbola (eq. 20 of seed 000 applies to it).
    rms_orthogonal : float or None
        Root-mean-square orthogonal (exact point-to-ellipse) distance of the points to the
        fitted ellipse; ``None`` for a non-ellipse.  Computed on first access (one exact
        distance pass over the points), then kept.
    n_points : int
    nit : int
        Iterations (0 for closed-form methods).
    success : bool
    message : str

    Examples
    --------
    Twenty points exactly on the ellipse centred at ``(5, -2)`` with semi-axes 3 and 1: the
    direct fit reproduces it, so every orthogonal distance is zero to rounding.

    >>> import numpy as np
    >>> from tolerance.ellipse import fit_ellipse
    >>> t = np.linspace(0, 2 * np.pi, 20, endpoint=False)
    >>> fit = fit_ellipse(np.column_stack([5 + 3 * np.cos(t), -2 + np.sin(t)]), "direct")
    >>> fit.method, fit.conic_type.value, fit.n_points, fit.nit, fit.success
    ('direct', 'ellipse', 20, 0, True)
    >>> fit.rms_orthogonal < 1e-12
    True
    """

    method: str
    criterion: str
    conic_type: ConicType
    conic: tuple
    center: tuple | None
    semi_axes: tuple | None
    angle: float | None
    n_points: int
    nit: int = 0
    success: bool = True
    message: str = ""
    normalized_conic: tuple = field(default=(), repr=False)
    normalization: tuple = field(default=(), repr=False)
    _scaled: object = field(default=None, repr=False, compare=False)

    @property
    def rms_orthogonal(self) -> float | None:
        """``sqrt(mean(d_i^2))`` of the exact orthogonal distances ``d_i`` of the fitted
        points to the ellipse (Eberly 2013); ``None`` for a non-ellipse.

        Examples
        --------
        The five points of ``x^2/4 + y^2 = 1`` at ``t = 0, 1, 2, 3, 4`` determine that
        ellipse, so the RMS distance of the direct fit is 0 to rounding:

        >>> import numpy as np
        >>> from tolerance.ellipse import fit_ellipse
        >>> t = np.arange(5.0)
        >>> fit = fit_ellipse(np.column_stack([2 * np.cos(t), np.sin(t)]), "direct")
        >>> fit.rms_orthogonal < 1e-12
        True
        """
        if not self.is_ellipse:
            return None
        got = self.__dict__.get("_rms")
        if got is None:
            d = self._scaled
            gq = self.__dict__["_gq"]
            r = _distance_xy(d.x, d.y, gq.center, gq.semi_axes, gq.angle)
            got = float(d.s * math.sqrt(float(r @ r) / len(r)))
            object.__setattr__(self, "_rms", got)
        return got

    @property
    def is_ellipse(self) -> bool:
        """``True`` when the fitted conic is a real ellipse (``conic_type`` is ``ELLIPSE``).

        Examples
        --------
        >>> import numpy as np
        >>> from tolerance.ellipse import fit_ellipse
        >>> t = np.arange(6.0)
        >>> fit_ellipse(np.column_stack([2 * np.cos(t), np.sin(t)]), "tls").is_ellipse
        True
        """
        return self.conic_type is ConicType.ELLIPSE

    def residuals(self, points) -> np.ndarray:
        """Signed orthogonal distances of ``points`` to the fitted ellipse (outside > 0).

        Parameters
        ----------
        points : array_like, (m, 2)
            Any points (not necessarily those fitted).

        Returns
        -------
        numpy.ndarray
            ``(m,)`` exact point-to-ellipse distances (:func:`ellipse_distance`).

        Raises
        ------
        EllipseFitError
            If the fit is not an ellipse.

        Examples
        --------
        For the ellipse centred at ``(5, -2)`` with semi-axes 3 and 1, the point ``(9, -2)``
        on the major axis is 1 outside the vertex ``(8, -2)``, and the centre is 1 inside
        the co-vertex ``(5, -1)``:

        >>> import numpy as np
        >>> from tolerance.ellipse import fit_ellipse
        >>> t = np.linspace(0, 2 * np.pi, 20, endpoint=False)
        >>> fit = fit_ellipse(np.column_stack([5 + 3 * np.cos(t), -2 + np.sin(t)]), "direct")
        >>> np.round(fit.residuals([[9, -2], [5, -2]]), 9).tolist()
        [1.0, -1.0]
        """
        if not self.is_ellipse:
            raise EllipseFitError(f"the {self.method} fit is a {self.conic_type.value}, "
                                  "not an ellipse: it has no orthogonal residuals")
        p = validate_points(points, dim=2).values
        return ellipse_distance(p, self.center, self.semi_axes, self.angle)

    def to_dict(self) -> dict:
        """JSON-ready dict with the names of the ``tolerance.ellipse/1`` schema.

        Returns
        -------
        dict
            ``center``, ``semi_axes``, ``angle``, ``conic``, ``rms_orthogonal``,
            ``conic_type`` (its string value), ``criterion``, ``nit``, ``success``,
            ``message``; geometry entries are ``None`` for a non-ellipse.

        Examples
        --------
        >>> from tolerance.ellipse import fit_ellipse
        >>> r = 2 ** 0.5
        >>> d = fit_ellipse([[1, 0], [-1, 0], [r, 1], [r, -1], [-r, 1], [-r, -1]],
        ...                 "lsm").to_dict()
        >>> d["conic_type"], d["semi_axes"], d["rms_orthogonal"]
        ('hyperbola', None, None)
        """
        return {"center": None if self.center is None else list(self.center),
                "semi_axes": None if self.semi_axes is None else list(self.semi_axes),
                "angle": self.angle, "conic": list(self.conic),
                "rms_orthogonal": self.rms_orthogonal, "conic_type": self.conic_type.value,
                "criterion": self.criterion, "nit": self.nit, "success": self.success,
                "message": self.message}


@dataclass(frozen=True)
class _Method:
    name: str
    criterion: str
    func: Callable
    normalized: bool = True


_METHODS: dict[str, _Method] = {}


def register_ellipse_method(name: str, func: Callable, *, criterion: str,
                            replace: bool = False) -> None:
    """Add a fitting method to the registry used by :func:`fit_ellipse` and the CLI.

    ``func(q, *, rng=None) -> conic`` receives centred, scaled points ``q`` (n, 2) and
    returns six conic coefficients in that frame (any scale), or a tuple
    ``(conic, nit, message)`` or ``(conic, nit, message, success)``.  This is how the
    seed fitters (BP, BP+PSO, Sanger, Hopfield) plug in.

    Parameters
    ----------
    name : str
        Registry name (``fit_ellipse(points, name)``, ``tolerance ellipse --method name``).
    func : callable
        ``func(q, *, rng=None)`` as above.
    criterion : str, keyword-only
        What the method minimises, in words (reported with every fit).
    replace : bool, keyword-only
        Allow replacing an existing method of that name.

    Raises
    ------
    InvalidInputError
        For an empty name, or an existing name without ``replace``.

    Examples
    --------
    A (useless) method that always returns the unit circle ``x^2 + y^2 - 1 = 0`` of the
    normalised frame:

    >>> import numpy as np
    >>> from tolerance.ellipse import _fit, ellipse_methods, fit_ellipse, register_ellipse_method
    >>> register_ellipse_method("demo-unit", lambda q, rng=None: [1, 0, 1, 0, 0, -1],
    ...                         criterion="none: always the unit circle (demo)")
    >>> 'demo-unit' in ellipse_methods() and 'direct' in ellipse_methods()
    True
    >>> t = np.linspace(0, 2 * np.pi, 8, endpoint=False)
    >>> fit = fit_ellipse(np.column_stack([np.cos(t), np.sin(t)]), "demo-unit")
    >>> fit.criterion
    'none: always the unit circle (demo)'
    >>> del _fit._METHODS["demo-unit"]
    """
    if not isinstance(name, str) or not name:
        raise InvalidInputError(f"name must be a non-empty string; got {name!r}")
    if name in _METHODS and not replace:
        raise InvalidInputError(f"an ellipse method named {name!r} already exists")
    _METHODS[name] = _Method(name, criterion, func)


def ellipse_methods() -> dict[str, str]:
    """Registered method names and the criterion each minimises (sorted by name).

    Returns
    -------
    dict
        ``{name: criterion}``, the built-in methods and any registered with
        :func:`register_ellipse_method`.

    Examples
    --------
    >>> [m for m in ellipse_methods() if m in ('direct', 'geometric', 'hyper', 'lsm')]
    ['direct', 'geometric', 'hyper', 'lsm']
    """
    return {k: _METHODS[k].criterion for k in sorted(_METHODS)}


for _name, _crit, _f in [
        ("lsm", "algebraic least squares with F = -1 (seeds' LSM, 000 eq. 21)", _fit_lsm),
        ("tls", "algebraic least squares with ||v|| = 1: smallest eigenvector of the "
                "scatter matrix (the seeds' Sanger target, 001 eq. 4-5)", _fit_tls),
        ("direct", "algebraic least squares subject to 4AC - B^2 = 1 (Fitzgibbon, "
                   "Halir-Flusser form)", _fit_direct),
        ("taubin", "algebraic residuals over mean squared gradient (Taubin 1991; "
                   "OpenCV fitEllipseAMS)", _fit_taubin),
        ("hyper", "HyperLS: algebraic fit with the bias-removing normalisation "
                  "(Kanatani-Rangarajan 2011)", _fit_hyper),
        ("geometric", "sum of squared orthogonal distances (Levenberg-Marquardt, exact "
                      "point-to-ellipse distance)", None)]:
    _METHODS[_name] = _Method(_name, _crit, _f)


def fit_ellipse(points, method: str = "geometric", *, start=None, rng=None,
                max_iter: int = 100) -> EllipseFit:
    """Fit a conic to 2-D points by the named criterion.

    Methods (see :func:`ellipse_methods`): ``lsm`` (algebraic, ``F = -1``, the seeds' LSM),
    ``tls`` (algebraic, ``||v|| = 1``: the smallest eigenvector of ``sum w w^T``, seed 001
    eq. 4-5), ``direct`` (Fitzgibbon et al. 1999, in the numerically stable form of Halir &
    Flusser 1998; always an ellipse), ``taubin`` (Taubin 1991, OpenCV's AMS), ``hyper``
    (HyperLS, Kanatani & Rangarajan 2011) and ``geometric`` (minimum sum of squared
    orthogonal distances, Levenberg-Marquardt from the better of the direct and HyperLS
    fits, exact distances; geodesic acceleration after 12 iterations, and on short arcs a
    final refinement with residuals and gradient computed beyond float64, so that the
    result is the LS ellipse of the given points to the rounding of its parameters).
    A fit that is a hyperbola or parabola is reported as such (``conic_type``) with
    ``semi_axes``, ``angle`` and ``rms_orthogonal`` set to ``None``.

    Parameters
    ----------
    points : array_like, (n, 2), n >= 5
    method : str
    start : array_like of 6, optional
        Starting conic for ``geometric`` (in original coordinates).
    rng : numpy Generator or int, optional
        Passed to stochastic methods (the seed fitters).
    max_iter : int
        Iteration cap of ``geometric`` (the generated 30-degree arcs need 12 to 28).

    Returns
    -------
    EllipseFit

    Raises
    ------
    InvalidInputError
        Fewer than 5 distinct points, all points on a line, an unknown method.
    EllipseFitError
        The method has no solution for these points.

    Examples
    --------
    >>> t = np.linspace(0, 2 * np.pi, 20, endpoint=False)
    >>> pts = np.column_stack([5 + 3 * np.cos(t), -2 + np.sin(t)])
    >>> f = fit_ellipse(pts, "direct")
    >>> np.round(f.center, 9).tolist(), np.round(f.semi_axes, 9).tolist()
    ([5.0, -2.0], [3.0, 1.0])
    """
    if not isinstance(method, str) or method not in _METHODS:
        raise InvalidInputError(
            f"method must be one of {', '.join(sorted(_METHODS))}; got {method!r}")
    # distinct points are counted exactly for small inputs (a sort); for large ones the
    # rank check of the moment matrix in _check_spread covers "fewer than 5 distinct"
    ps = validate_points(points, dim=2, min_points=5, name="points",
                         min_distinct=5 if len(points) <= 20_000 else None)
    p = ps.values
    data = _Scaled.from_points(p)
    m, s = np.array(data.m), data.s
    _check_spread(data)
    entry = _METHODS[method]
    nit, msg, success, gparams = 0, "", True, None
    if method == "geometric":
        st = None
        if start is not None:
            st = _as_conic(start, "start")
            # express the start conic in the scaled frame
            A, B, C, D, E, F = st
            mx, my = m
            Dq = (D + 2 * A * mx + B * my) * s
            Eq = (E + B * mx + 2 * C * my) * s
            Fq = A * mx * mx + B * mx * my + C * my * my + D * mx + E * my + F
            st = np.array([A * s * s, B * s * s, C * s * s, Dq, Eq, Fq])
        vq, nit, msg, success, gparams = _fit_geometric(data, start=st, max_iter=max_iter)
    else:
        try:
            out = entry.func(data) if entry.func in _BUILTIN else entry.func(data.q, rng=rng)
        except np.linalg.LinAlgError as exc:
            raise EllipseFitError(f"{method}: linear algebra failed ({exc})") from None
        if isinstance(out, tuple):
            vq, nit, msg = out[0], out[1], out[2]
            if len(out) > 3:
                success = bool(out[3])
        else:
            vq = out
    vq = _canon(np.asarray(vq, dtype=float))
    if not np.all(np.isfinite(vq)) or not np.any(vq):
        raise EllipseFitError(f"{method}: the fit produced no usable conic")
    if method == "geometric":   # the parameters themselves (a conic round trip would
        h, k, a, b, t = gparams  # lose a very elongated ellipse to 'parabola')
        gq = ConicGeometry(ConicType.ELLIPSE, (h, k), (a, b), t)
    else:
        gq = conic_to_geometric(vq)
    conic = tuple(float(c) for c in _denormalize(vq, m, s))
    center = semi_axes = angle = None
    if gq.center is not None:
        center = (float(m[0] + s * gq.center[0]), float(m[1] + s * gq.center[1]))
    if gq.is_ellipse:
        semi_axes = (float(s * gq.semi_axes[0]), float(s * gq.semi_axes[1]))
        angle = gq.angle
    else:
        msg = (msg + "; " if msg else "") + f"the fitted conic is a {gq.conic_type.value}"
    data._q = data._points = data._lo = None   # keep only the scaled coordinates
    res = EllipseFit(method=method, criterion=entry.criterion, conic_type=gq.conic_type,
                     conic=conic, center=center, semi_axes=semi_axes, angle=angle,
                     n_points=ps.n, nit=int(nit), success=bool(success),
                     message=msg, normalized_conic=tuple(float(c) for c in vq),
                     normalization=(float(m[0]), float(m[1]), float(s)), _scaled=data)
    object.__setattr__(res, "_gq", gq)
    return res


_BUILTIN = {_fit_lsm, _fit_tls, _fit_direct, _fit_taubin, _fit_hyper}
