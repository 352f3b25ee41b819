"""The roundness evaluation of a report: the raw ISO 12181-1 parameters, the ISO 16610-21
filtered profile with its reference circles and parameters, the harmonic analysis."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

import reference
from reference import InvalidInputError

from ._gaussian import CUTOFFS_UPR, check_sampling, gaussian_filter_closed
from ._profile import ClosedProfile, Harmonics, RonParameters, closed_profile, harmonics, \
    ron_parameters

__all__ = ["RoundnessEvaluation", "evaluate_roundness", "FILTER_TYPES", "REFERENCE_FUNCTIONS"]

#: filter types of ``--filter-type`` (ISO 16610-21 Gaussian only)
FILTER_TYPES = ("gaussian",)

#: name -> :mod:`reference` function, in report order
REFERENCE_FUNCTIONS = (("LSC", "least_squares_circle"), ("MZC", "minimum_zone_circle"),
                       ("MCC", "minimum_circumscribed_circle"),
                       ("MIC", "maximum_inscribed_circle"))


@dataclass(frozen=True)
class RoundnessEvaluation:
    """What a roundness report shows beyond the reference circles.

    Attributes
    ----------
    profile : ClosedProfile
        The measured (unfiltered) profile about the LSC centre and radius.
    raw : tuple of (str, RonParameters or str)
        RONt/p/v/q of the points as given about each reference circle, or why not
        evaluated.  Only the MZC RONt of a certified MZC is proved (by its certificate);
        the other values are computed in float64.
    cutoff : float or None
        The Gaussian filter's cut-off in UPR (``None``: no filter).
    filter_type : str or None
        ``"gaussian"`` (ISO 16610-21) with a cut-off.
    filtered_grid : ndarray or None
        The filtered deviations on the profile's equiangular grid.
    filtered : tuple of (str, RonParameters or str)
        The parameters of the four reference circles associated with the filtered profile
        (re-evaluated on it): computed, never proved (the filtered points are computed).
    harmonics : Harmonics or None
        Of the unfiltered profile (the filter multiplies order ``k`` by ``a_k``).

    Examples
    --------
    >>> import numpy as np
    >>> from tolerance.filters import evaluate_roundness
    >>> t = 2 * np.pi * np.arange(720) / 720
    >>> r = 20 + 0.002 * np.cos(3 * t) + 0.001 * np.cos(75 * t)
    >>> ev = evaluate_roundness(np.c_[r * np.cos(t), r * np.sin(t)], cutoff=50,
    ...                         n_harmonics=100)
    >>> a3, a75 = 2.0 ** -(3 / 50) ** 2, 2.0 ** -(75 / 50) ** 2  # transmissions
    >>> ront = ev.filtered_parameters("LSC").ront  # peak at 0, valley at 60 degrees
    >>> ev.harmonics.lobing, bool(abs(ront - 2 * (0.002 * a3 + 0.001 * a75)) < 1e-13)
    (3, True)
    """

    profile: ClosedProfile
    raw: tuple = ()
    cutoff: float | None = None
    filter_type: str | None = None
    filtered_grid: Any = field(default=None, repr=False, compare=False)
    filtered: tuple = ()
    harmonics: Harmonics | None = None

    def raw_parameters(self, name: str) -> RonParameters | None:
        """The raw parameters about ``name``'s circle (``None`` if not evaluated)."""
        v = dict(self.raw).get(name)
        return v if isinstance(v, RonParameters) else None

    def filtered_parameters(self, name: str) -> RonParameters | None:
        """The filtered parameters about ``name``'s circle (``None`` if not evaluated)."""
        v = dict(self.filtered).get(name)
        return v if isinstance(v, RonParameters) else None


def _check_cutoff(cutoff, filter_type):
    if cutoff is None:
        return None
    if filter_type not in FILTER_TYPES:
        raise InvalidInputError(f"filter_type must be one of {', '.join(FILTER_TYPES)}; got "
                                f"{filter_type!r}")
    try:
        c = float(cutoff)
    except (TypeError, ValueError):
        c = None
    if c not in CUTOFFS_UPR:
        raise InvalidInputError(f"cutoff must be one of the ISO 12181-2 cut-offs "
                                f"{', '.join(map(str, CUTOFFS_UPR))} UPR; got {cutoff!r}")
    return c


def _parameters(points, results) -> tuple:
    out = []
    for name, _ in REFERENCE_FUNCTIONS:
        res = results.get(name)
        if res is None or isinstance(res, BaseException):
            out.append((name, str(res) if res is not None else "not evaluated"))
        else:
            out.append((name, ron_parameters(points, name, res)))
    return tuple(out)


def evaluate_roundness(points, results=None, *, cutoff=None, filter_type="gaussian",
                       n_harmonics=None) -> RoundnessEvaluation:
    """Raw parameters, the filtered profile's reference circles and parameters, harmonics.

    1. The profile: angles and radial deviations about the LSC centre (ISO 12181-1, the
       LSCI), ordered by angle, resampled onto ``n`` equiangular angles when they are not
       (:func:`tolerance.filters.closed_profile`).
    2. Raw RONt/p/v/q about each of ``results`` (:func:`tolerance.filters.ron_parameters`).
    3. With ``cutoff``: the sampling guard (:func:`tolerance.filters.check_sampling`, at
       least 7 points per cut-off undulation, no wider gap), the ISO 16610-21 Gaussian
       mean line of the grid profile (:func:`tolerance.filters.gaussian_filter_closed`),
       the filtered points ``c + (R + w_f) (cos theta, sin theta)``, their four reference
       circles (the solvers of :mod:`reference` on the filtered points) and parameters.
    4. With ``n_harmonics``: amplitudes and phases of orders ``1..N`` of the unfiltered
       grid profile; refused when a gap is wider than half the shortest undulation
       (``pi / N``).

    Parameters
    ----------
    points : array_like, shape (n, 2), or PointSet
    results : mapping, optional
        ``{"LSC": CircleResult, "MZC": ..., ...}`` of ``points`` (a value may be an
        exception: not evaluated); default: the LSC only, computed here.
    cutoff : {15, 50, 150, 500, 1500}, optional
        Cut-off in undulations per revolution (ISO 12181-2); ``None``: no filter.
    filter_type : {"gaussian"}
    n_harmonics : int, optional

    Returns
    -------
    RoundnessEvaluation

    Raises
    ------
    InvalidInputError
        A cut-off not in the list, too few points per cut-off, a gap, two points at one
        angle (with a filter or harmonics), too many harmonics for the points.

    Examples
    --------
    >>> import numpy as np
    >>> from tolerance.filters import evaluate_roundness
    >>> t = 2 * np.pi * np.arange(100) / 100
    >>> pts = np.c_[np.cos(t), np.sin(t)]
    >>> evaluate_roundness(pts, cutoff=50)
    Traceback (most recent call last):
    ...
    reference._errors.InvalidInputError: filter 50 UPR: 100 points give 2 points per cut-off undulation; ISO 12181-2 asks for at least 7 (at least 350 points around the revolution)
    """
    c = _check_cutoff(cutoff, filter_type)
    if results is None:
        results = {"LSC": reference.least_squares_circle(points)}
    lsc = results["LSC"]
    if isinstance(lsc, BaseException):
        raise InvalidInputError(f"the LSC defines the profile's angles: {lsc}")
    profile = closed_profile(points, lsc.center, lsc.radius,
                             equiangular=c is not None or n_harmonics is not None)
    raw = _parameters(points, results)
    grid_f, filtered, harm = None, (), None
    if n_harmonics is not None:
        N = int(n_harmonics)
        if N != n_harmonics or N < 1:
            raise InvalidInputError(f"the number of harmonics must be an integer >= 1; got "
                                    f"{n_harmonics!r}")
        if profile.max_gap > np.pi / N * (1 + 1e-9):
            raise InvalidInputError(
                f"{N} harmonics: the largest angular gap between neighbouring points is "
                f"{np.degrees(profile.max_gap):.4g} degrees, wider than half the shortest "
                f"undulation ({180.0 / N:.4g} degrees)")
        harm = harmonics(profile.grid, N, profile.theta0)
    if c is not None:
        check_sampling(profile.n, profile.max_gap, c)
        grid_f = gaussian_filter_closed(profile.grid, c)
        fpts = profile.grid_points(grid_f)
        fres = {}
        for name, func in REFERENCE_FUNCTIONS:
            try:
                fres[name] = getattr(reference, func)(fpts)
            except InvalidInputError as exc:
                fres[name] = exc
        filtered = _parameters(fpts, fres)
    return RoundnessEvaluation(profile=profile, raw=raw, cutoff=c,
                               filter_type=filter_type if c is not None else None,
                               filtered_grid=grid_f, filtered=filtered, harmonics=harm)
