"""Closed roundness profiles: radial deviations about a reference centre, equiangular
resampling, harmonic analysis and the ISO 12181-1 parameters RONt, RONp, RONv, RONq.

Every value here is computed in float64 (not proved): the certificates of
:mod:`reference` cover the reference circles of the points as given, nothing else.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from reference import InvalidInputError

__all__ = ["ClosedProfile", "closed_profile", "Harmonics", "harmonics", "RonParameters",
           "ron_parameters", "reference_radius", "EQUIANGULAR_RTOL"]

#: points whose angles differ from ``theta_0 + 2 pi j / n`` by at most this fraction of the
#: spacing ``2 pi / n`` are taken as equiangular as they are (not resampled)
EQUIANGULAR_RTOL = 1e-9


def _values(points) -> np.ndarray:
    v = np.asarray(getattr(points, "values", points), dtype=float)
    if v.ndim != 2 or v.shape[1] != 2 or v.shape[0] < 3:
        raise InvalidInputError(f"points must be an (n, 2) array with n >= 3; got shape "
                                f"{v.shape}")
    if not np.all(np.isfinite(v)):
        raise InvalidInputError("points must be finite")
    return v


@dataclass(frozen=True)
class ClosedProfile:
    """A closed profile: the points' angles and radial deviations about a centre, and the
    same profile on an equiangular grid.

    Attributes
    ----------
    center : tuple of float
        The reference centre the angles and deviations are measured about.
    radius : float
        The reference radius ``R``; deviations are ``|p - c| - R`` (outward positive).
    theta, deviation : ndarray, shape (n,)
        Angle (radians in ``[0, 2 pi)``, counter-clockwise from +x) and radial deviation of
        every point, in input order.
    theta0 : float
        Angle of the first grid point (the smallest point angle).
    grid : ndarray, shape (n,), or None
        The deviations at ``theta0 + 2 pi j / n``, ``j = 0..n-1``: the points' own when
        they are equiangular (:data:`EQUIANGULAR_RTOL`), else periodic linear interpolation
        of the deviation against the angle; ``None`` when two points share an angle and no
        grid was asked for (:func:`closed_profile`).
    resampled : bool
        ``True`` when :attr:`grid` was interpolated.
    max_gap : float
        The largest angle between neighbouring points (cyclic), radians.

    Examples
    --------
    >>> import numpy as np
    >>> from tolerance.filters import closed_profile
    >>> t = 2 * np.pi * np.arange(8) / 8
    >>> prof = closed_profile(np.c_[np.cos(t), np.sin(t)], (0.0, 0.0), 1.0)
    >>> prof.n, prof.resampled, round(prof.max_gap / np.pi, 12)
    (8, False, 0.25)
    """

    center: tuple[float, float]
    radius: float
    theta: np.ndarray = field(repr=False, compare=False)
    deviation: np.ndarray = field(repr=False, compare=False)
    theta0: float = 0.0
    grid: np.ndarray = field(default=None, repr=False, compare=False)
    resampled: bool = False
    max_gap: float = 0.0

    @property
    def n(self) -> int:
        """Number of points (and of grid points)."""
        return int(self.theta.size)

    @property
    def grid_theta(self) -> np.ndarray:
        """The grid angles ``theta0 + 2 pi j / n``."""
        return self.theta0 + 2.0 * math.pi * np.arange(self.n) / self.n

    def grid_points(self, deviation=None) -> np.ndarray:
        """The grid profile (or ``deviation`` on the grid) as ``(n, 2)`` points
        ``c + (R + w_j) (cos theta_j, sin theta_j)``."""
        w = self.grid if deviation is None else np.asarray(deviation, dtype=float)
        t = self.grid_theta
        r = self.radius + w
        return np.c_[self.center[0] + r * np.cos(t), self.center[1] + r * np.sin(t)]


def closed_profile(points, center, radius, *, equiangular: bool = True) -> ClosedProfile:
    """The closed profile of ``points`` about ``center`` (ordered by angle, equiangular grid).

    The angles and radial deviations are measured about ``center`` (for a roundness report
    the LSC centre, the association ISO 12181-1 and the instruments use for the profile);
    points not already equiangular are resampled onto ``n`` equiangular angles from the
    smallest point angle by periodic linear interpolation of the deviation against the
    angle.  Two points at the same angle (more than one revolution, a repeated point) are
    refused, unless ``equiangular=False``: then the profile has no grid (``grid`` is
    ``None``; enough for the polar plot and the parameters).

    Parameters
    ----------
    points : array_like, shape (n, 2), or PointSet
    center : sequence of 2 floats
    radius : float
        The reference radius ``R``; deviations ``|p - c| - R``.
    equiangular : bool
        ``False``: no grid when two points share an angle (instead of an error).

    Returns
    -------
    ClosedProfile

    Examples
    --------
    Uneven angles are resampled; a pure 2-lobe profile keeps its mean and its lobes:

    >>> import numpy as np
    >>> from tolerance.filters import closed_profile
    >>> t = np.sort(np.random.default_rng(1).uniform(0, 2 * np.pi, 400))
    >>> r = 10 + 0.01 * np.cos(2 * t)
    >>> prof = closed_profile(np.c_[r * np.cos(t), r * np.sin(t)], (0, 0), 10.0)
    >>> prof.resampled, bool(abs(prof.grid.mean()) < 1e-6)
    (True, True)
    """
    v = _values(points)
    c = np.asarray(center, dtype=float)
    if c.shape != (2,) or not np.all(np.isfinite(c)):
        raise InvalidInputError(f"center must be 2 finite numbers; got {center!r}")
    R = float(radius)
    rel = v - c
    theta = np.mod(np.arctan2(rel[:, 1], rel[:, 0]), 2.0 * math.pi)
    theta[theta >= 2.0 * math.pi] = 0.0  # mod of a tiny negative angle rounds up to 2 pi
    dev = np.hypot(rel[:, 0], rel[:, 1]) - R
    order = np.argsort(theta, kind="stable")
    ts, ws = theta[order], dev[order]
    n = ts.size
    gaps = np.diff(np.r_[ts, ts[0] + 2.0 * math.pi])
    if np.any(gaps[:-1] <= 0.0):
        if not equiangular:
            return ClosedProfile(center=(float(c[0]), float(c[1])), radius=R, theta=theta,
                                 deviation=dev, theta0=float(ts[0]), grid=None,
                                 resampled=False, max_gap=float(gaps.max()))
        j = int(np.argmin(gaps[:-1]))
        raise InvalidInputError(
            f"points {int(order[j])} and {int(order[j + 1])} (0-based) lie at the same angle "
            "about the reference centre: a closed profile needs one point per angle (one "
            "revolution, no repeated points)")
    step = 2.0 * math.pi / n
    off = ts - ts[0] - step * np.arange(n)
    if np.max(np.abs(off)) <= EQUIANGULAR_RTOL * step:
        grid, resampled = ws.copy(), False
    else:
        tg = ts[0] + step * np.arange(n)
        grid, resampled = np.interp(tg, ts, ws, period=2.0 * math.pi), True
    return ClosedProfile(center=(float(c[0]), float(c[1])), radius=R, theta=theta,
                         deviation=dev, theta0=float(ts[0]), grid=grid,
                         resampled=resampled, max_gap=float(gaps.max()))


@dataclass(frozen=True)
class Harmonics:
    """Amplitudes and phases of the undulations ``1..N`` of a closed profile.

    ``w(theta) ~ w_0 + sum_k amplitude[k-1] cos(k theta + phase[k-1])``, ``theta`` about
    the profile's centre, counter-clockwise from +x.

    Attributes
    ----------
    orders : tuple of int
        ``1, ..., N``.
    amplitudes : tuple of float
        In the profile's unit.
    phases : tuple of float
        Radians in ``(-pi, pi]``.

    Examples
    --------
    >>> import numpy as np
    >>> from tolerance.filters import harmonics
    >>> t = 2 * np.pi * np.arange(64) / 64
    >>> h = harmonics(0.002 * np.cos(3 * t) + 0.0005 * np.sin(7 * t), 8)
    >>> h.lobing, [round(a, 12) for a in h.amplitudes[2::4]]
    (3, [0.002, 0.0005])
    """

    orders: tuple[int, ...]
    amplitudes: tuple[float, ...]
    phases: tuple[float, ...]

    @property
    def lobing(self) -> int | None:
        """The dominant order ``k >= 2`` (``k = 1`` is an eccentricity about the centre,
        not a lobe); ``None`` when ``N < 2`` or every amplitude is 0."""
        best = max(((a, k) for k, a in zip(self.orders, self.amplitudes) if k >= 2),
                   default=(0.0, None))
        return best[1] if best[0] > 0 else None

    def dominant(self, count: int = 3) -> list[tuple[int, float]]:
        """The ``count`` largest ``(order, amplitude)`` of orders ``>= 2``, largest first."""
        pairs = sorted(((a, k) for k, a in zip(self.orders, self.amplitudes) if k >= 2),
                       key=lambda p: (-p[0], p[1]))
        return [(k, a) for a, k in pairs[:count] if a > 0]


def harmonics(grid, n_harmonics: int, theta0: float = 0.0) -> Harmonics:
    """Harmonic analysis of an equiangular closed profile (DFT).

    With ``X_k = (1/n) sum_j w_j exp(-2 pi i j k / n)`` on the samples
    ``w_j = w(theta0 + 2 pi j / n)``: ``amplitude_k = 2 |X_k|`` (``|X_k|`` at the Nyquist
    order ``n / 2``) and ``phase_k = arg X_k - k theta0``, so that
    ``w(theta) = sum_k amplitude_k cos(k theta + phase_k)``.  A profile that is a
    trigonometric polynomial of degree below ``n / 2`` is recovered exactly (to rounding).

    Parameters
    ----------
    grid : array_like, shape (n,)
        Equiangular samples (:attr:`ClosedProfile.grid`).
    n_harmonics : int
        ``N >= 1``, at most ``n // 2``.
    theta0 : float
        Angle of the first sample.

    Returns
    -------
    Harmonics

    Examples
    --------
    >>> import numpy as np
    >>> from tolerance.filters import harmonics
    >>> t = 0.3 + 2 * np.pi * np.arange(50) / 50
    >>> h = harmonics(np.cos(5 * t + 1.0), 6, theta0=0.3)
    >>> round(h.amplitudes[4], 12), round(h.phases[4], 12)
    (1.0, 1.0)
    """
    w = np.asarray(grid, dtype=float)
    n = w.size
    N = int(n_harmonics)
    if N != n_harmonics or N < 1:
        raise InvalidInputError(f"the number of harmonics must be an integer >= 1; got "
                                f"{n_harmonics!r}")
    if N > n // 2:
        raise InvalidInputError(f"{N} harmonics need at least {2 * N} equiangular points "
                                f"(2 per shortest undulation, Nyquist); the profile has {n}")
    X = np.fft.rfft(w) / n
    k = np.arange(1, N + 1)
    amp = 2.0 * np.abs(X[k])
    if n % 2 == 0 and N == n // 2:
        amp[-1] = abs(X[N])
    phase = np.angle(X[k] * np.exp(-1j * k * float(theta0)))
    return Harmonics(orders=tuple(int(i) for i in k), amplitudes=tuple(float(a) for a in amp),
                     phases=tuple(float(p) for p in phase))


def reference_radius(name: str, result) -> float:
    """The radius local deviations are measured from: the circle's own for LSC, MCC and MIC,
    the mean of the two zone circles ``(r_inner + r_outer) / 2`` for the MZC.

    Examples
    --------
    >>> import reference
    >>> from tolerance.filters import reference_radius
    >>> pts = [[1, 0], [0, 1.1], [-1, 0], [0, -1.1]]
    >>> round(reference_radius("MZC", reference.minimum_zone_circle(pts)), 12)
    1.05
    """
    if name == "MZC":
        return 0.5 * (float(result.r_inner) + float(result.r_outer))
    return float(result.radius)


@dataclass(frozen=True)
class RonParameters:
    """ISO 12181-1:2011 roundness parameters about one reference circle.

    Attributes
    ----------
    reference : str
        ``"LSC"``, ``"MZC"``, ``"MCC"`` or ``"MIC"``.
    ront : float
        Peak-to-valley (3.2.2): ``r_outer - r_inner`` about the reference centre.
    ronp : float
        Peak-to-reference (3.2.3): the largest outward local deviation, ``r_outer - rho``.
    ronv : float
        Reference-to-valley (3.2.4): ``rho - r_inner``.
    ronq : float
        Root mean square of the local deviations ``|p - c| - rho`` (3.2.5), over the
        samples (for an equiangular profile the mean over the revolution).
    rho : float
        The reference radius (:func:`reference_radius`).

    Examples
    --------
    >>> from tolerance.filters import RonParameters
    >>> RonParameters("LSC", 0.3, 0.1, 0.2, 0.05, 1.0).as_dict()["ronp"]
    0.1
    """

    reference: str
    ront: float
    ronp: float
    ronv: float
    ronq: float
    rho: float

    def as_dict(self) -> dict:
        """``{"ront": ..., "ronp": ..., "ronv": ..., "ronq": ..., "reference_radius": ...}``."""
        return {"ront": self.ront, "ronp": self.ronp, "ronv": self.ronv, "ronq": self.ronq,
                "reference_radius": self.rho}


def ron_parameters(points, name: str, result) -> RonParameters:
    """RONt, RONp, RONv and RONq of ``points`` about the reference circle ``result``.

    ``RONt = r_outer - r_inner`` (the result's, so it is the value the certificate covers
    for the MZC), ``RONp = r_outer - rho``, ``RONv = rho - r_inner`` and
    ``RONq = sqrt(mean (|p_i - c| - rho)**2)`` with ``rho`` of :func:`reference_radius`
    (ISO 12181-1:2011, 3.2.2-3.2.5).  For the MCC ``RONp = 0``, for the MIC ``RONv = 0``,
    for the MZC ``RONp = RONv = RONt / 2``.

    Parameters
    ----------
    points : array_like, shape (n, 2), or PointSet
    name : {"LSC", "MZC", "MCC", "MIC"}
    result : CircleResult

    Returns
    -------
    RonParameters

    Examples
    --------
    Eight points of the ellipse with semi-axes 1.1 and 1 about its LSC (centre 0):

    >>> import numpy as np, reference
    >>> from tolerance.filters import ron_parameters
    >>> t = 2 * np.pi * np.arange(8) / 8
    >>> pts = np.c_[1.1 * np.cos(t), np.sin(t)]
    >>> p = ron_parameters(pts, "MCC", reference.minimum_circumscribed_circle(pts))
    >>> round(p.ront, 12), round(p.ronp, 12), round(p.ronv, 12)
    (0.1, 0.0, 0.1)
    """
    v = _values(points)
    rho = reference_radius(name, result)
    c = np.asarray(result.center, dtype=float)
    d = np.hypot(v[:, 0] - c[0], v[:, 1] - c[1]) - rho
    r_in, r_out = float(result.r_inner), float(result.r_outer)
    return RonParameters(reference=name, ront=float(result.ront), ronp=r_out - rho,
                         ronv=rho - r_in, ronq=float(np.sqrt(np.mean(d * d))), rho=rho)
