"""The ISO 16610-21 Gaussian profile filter, applied to a closed (roundness) profile.

Weighting function (ISO 16610-21:2011, 4.2; ``lambda_c`` the cut-off wavelength)::

    s(x) = 1 / (alpha lambda_c) * exp(-pi (x / (alpha lambda_c))**2),
    alpha = sqrt(ln 2 / pi) = 0.4697...

Its Fourier transform (the transmission of the mean line, a Gaussian's transform is a
Gaussian: ``int exp(-pi (x/b)**2) exp(-2 pi i f x) dx = b exp(-pi (b f)**2)``, here with
``b = alpha lambda_c``)::

    a(f) = exp(-pi (alpha lambda_c f)**2) = exp(-pi (alpha f / f_c)**2),   f_c = 1 / lambda_c,

so ``a(f_c) = exp(-pi alpha**2) = exp(-ln 2) = 1/2``: 50 % amplitude transmission at the
cut-off.  On a closed profile of circumference ``L`` the cut-off is given in undulations
per revolution (UPR, ISO 12181-2:2011, 3.5: ``lambda_c = L / UPR``) and the harmonic of order
``k`` has the frequency ``f = k / L``, hence ``alpha f / f_c = alpha k / UPR`` and::

    a_k = exp(-pi (alpha k / UPR)**2)          (independent of the radius).

The filter is the convolution of the periodic profile with ``s``; the Fourier series of a
periodic function convolved with ``s`` has the coefficients multiplied by ``a(k / L)``
(the periodised kernel's Fourier coefficients, Poisson summation), so on ``n`` equiangular
samples the filter is exactly: the real DFT of the samples, each coefficient ``k`` times
``a_k``, the inverse DFT (exact for a profile that is a trigonometric polynomial of degree
below ``n / 2``; the DFT is the band-limited interpolation of the samples otherwise).
``a_0 = 1``: the mean radius is kept.
"""

from __future__ import annotations

import math

import numpy as np

from reference import InvalidInputError

__all__ = ["ALPHA", "CUTOFFS_UPR", "POINTS_PER_CUTOFF", "gaussian_weighting",
           "gaussian_transmission", "gaussian_filter_closed", "check_sampling"]

#: ``sqrt(ln 2 / pi)``: the constant of ISO 16610-21 that puts 50 % transmission at the cut-off
ALPHA = math.sqrt(math.log(2.0) / math.pi)

#: the cut-offs of ISO 12181-2:2011 (undulations per revolution)
CUTOFFS_UPR = (15, 50, 150, 500, 1500)

#: fewest points per cut-off undulation (ISO 12181-2:2011 sampling guidance: 7 points per
#: cut-off wavelength, i.e. at least ``7 * UPR`` points around the revolution)
POINTS_PER_CUTOFF = 7


def _cutoff(cutoff) -> float:
    try:
        c = float(cutoff)
    except (TypeError, ValueError):
        raise InvalidInputError(f"cutoff must be a positive number of undulations per "
                                f"revolution; got {cutoff!r}") from None
    if not (math.isfinite(c) and c > 0):
        raise InvalidInputError(f"cutoff must be a positive number of undulations per "
                                f"revolution; got {cutoff!r}")
    return c


def gaussian_weighting(x, cutoff_wavelength):
    """The ISO 16610-21 Gaussian weighting function ``s(x)``.

    ``s(x) = exp(-pi (x / (alpha lambda_c))**2) / (alpha lambda_c)``,
    ``alpha = sqrt(ln 2 / pi)`` (ISO 16610-21:2011, 4.2); its integral over the real line
    is 1.

    Parameters
    ----------
    x : array_like
        Distance from the centre of the weighting function (a length along the profile).
    cutoff_wavelength : float
        ``lambda_c > 0`` in the unit of ``x`` (on a circle of circumference ``L``:
        ``L / UPR``).

    Returns
    -------
    ndarray or float

    Examples
    --------
    >>> from tolerance.filters import ALPHA, gaussian_weighting
    >>> round(float(gaussian_weighting(0.0, 0.8) * ALPHA * 0.8), 12)
    1.0
    >>> import numpy as np
    >>> x = np.linspace(-4, 4, 80001)
    >>> round(float(np.trapezoid(gaussian_weighting(x, 0.8), x)), 12)
    1.0
    """
    lam = _cutoff(cutoff_wavelength)
    b = ALPHA * lam
    return np.exp(-math.pi * (np.asarray(x, dtype=float) / b) ** 2) / b


def gaussian_transmission(k, cutoff):
    """Amplitude transmission ``a_k = exp(-pi (alpha k / UPR)**2)`` of the mean line for the
    harmonic of order ``k`` (undulations per revolution) at the cut-off ``UPR``.

    The Fourier transform of :func:`gaussian_weighting` at ``f = k / L`` with
    ``lambda_c = L / UPR`` (module docstring); ``a_UPR = 1/2`` exactly in real arithmetic.

    Parameters
    ----------
    k : array_like
        Harmonic orders (``>= 0``; ``0`` is the mean radius).
    cutoff : float
        Cut-off in UPR (ISO 12181-2: 15, 50, 150, 500 or 1500).

    Returns
    -------
    ndarray or float

    Examples
    --------
    >>> from tolerance.filters import gaussian_transmission
    >>> float(gaussian_transmission(50, 50))
    0.5
    >>> [round(float(a), 6) for a in gaussian_transmission([0, 3, 15], 50)]
    [1.0, 0.997508, 0.939523]
    """
    c = _cutoff(cutoff)
    k = np.asarray(k, dtype=float)
    # (alpha k / UPR)**2 * pi = ln 2 (k / UPR)**2: written so, a_UPR is 2**-1 to the ulp
    return np.exp2(-((k / c) ** 2))


def check_sampling(n: int, max_gap: float, cutoff) -> None:
    """Refuse a closed profile too coarsely sampled for a cut-off (ISO 12181-2 guidance).

    At least :data:`POINTS_PER_CUTOFF` (7) points per cut-off undulation: ``n >= 7 UPR``
    points around the revolution, and no angular gap between neighbouring points wider
    than ``2 pi / (7 UPR)`` (a partial arc or a gap the filter cannot bridge: the
    interpolated profile there would be invented, not measured).

    Parameters
    ----------
    n : int
        Number of points (angularly distinct) around the revolution.
    max_gap : float
        The largest angle between neighbouring points, radians (cyclic).
    cutoff : float
        Cut-off in UPR.

    Raises
    ------
    InvalidInputError
        With the numbers seen and the rule.

    Examples
    --------
    >>> import math
    >>> from tolerance.filters import check_sampling
    >>> check_sampling(360, 2 * math.pi / 360, 50)
    >>> check_sampling(100, 2 * math.pi / 100, 50)
    Traceback (most recent call last):
    ...
    reference._errors.InvalidInputError: filter 50 UPR: 100 points give 2 points per cut-off undulation; ISO 12181-2 asks for at least 7 (at least 350 points around the revolution)
    """
    c = _cutoff(cutoff)
    need = POINTS_PER_CUTOFF * c
    if n < need:
        raise InvalidInputError(
            f"filter {c:g} UPR: {n} points give {n / c:.3g} points per cut-off undulation; "
            f"ISO 12181-2 asks for at least {POINTS_PER_CUTOFF} (at least {math.ceil(need)} "
            "points around the revolution)")
    limit = 2.0 * math.pi / need
    if max_gap > limit * (1.0 + 1e-9):
        raise InvalidInputError(
            f"filter {c:g} UPR: the largest angular gap between neighbouring points is "
            f"{math.degrees(max_gap):.4g} degrees, wider than 1/{POINTS_PER_CUTOFF} of the "
            f"cut-off wavelength ({math.degrees(limit):.4g} degrees): a partial arc or a gap "
            "the filter cannot treat (the profile there would be invented)")


def gaussian_filter_closed(values, cutoff):
    """The ISO 16610-21 Gaussian mean line of an equiangular closed profile.

    ``w_f = IDFT(a_k DFT(w))`` with ``a_k`` of :func:`gaussian_transmission`: the periodic
    convolution of the profile with the weighting function (module docstring).  The
    samples must be equiangular over one whole revolution (``2 pi j / n`` from any start);
    :func:`tolerance.filters.closed_profile` resamples them.

    Parameters
    ----------
    values : array_like, shape (n,)
        Radial deviations (or radii) at ``n`` equiangular angles.
    cutoff : float
        Cut-off in UPR.

    Returns
    -------
    ndarray, shape (n,)
        The filtered profile (the same mean).

    Examples
    --------
    A 3-lobe and a 15-lobe undulation of amplitude 1 under the 50 UPR filter: the 3 lobes
    pass (``a_3 = 0.9975``), the 15 are attenuated to ``a_15 = 0.9395``:

    >>> import numpy as np
    >>> from tolerance.filters import gaussian_filter_closed, gaussian_transmission
    >>> t = 2 * np.pi * np.arange(720) / 720
    >>> wf = gaussian_filter_closed(np.cos(3 * t) + np.cos(15 * t), 50)
    >>> a3, a15 = gaussian_transmission([3, 15], 50)
    >>> bool(np.allclose(wf, a3 * np.cos(3 * t) + a15 * np.cos(15 * t), atol=1e-12))
    True
    """
    w = np.asarray(values, dtype=float)
    if w.ndim != 1 or w.size < 3:
        raise InvalidInputError(f"values must be a 1-D profile of at least 3 samples; got "
                                f"shape {w.shape}")
    if not np.all(np.isfinite(w)):
        raise InvalidInputError("values must be finite")
    spectrum = np.fft.rfft(w)
    spectrum *= gaussian_transmission(np.arange(spectrum.size), cutoff)
    return np.fft.irfft(spectrum, n=w.size)
