"""Roundness data generators, hypothesis profiles of noisy circles, and assertions on
certified references (the helpers the project's own suite uses)."""

from __future__ import annotations

import math

import numpy as np

import reference

__all__ = ["noisy_circle", "circle_profiles", "assert_certified", "assert_zone_contains",
           "assert_not_thinner_than_minimum_zone"]


def noisy_circle(n: int, *, seed: int, center=(0.0, 0.0), radius: float = 1.0,
                 arc_deg: float = 360.0, noise: float = 1e-3, lobes: int = 0,
                 lobe_amplitude: float = 0.0, even: bool = False) -> np.ndarray:
    """Points of a measured circular profile.

    ``r(t) = radius + lobe_amplitude cos(lobes t) + U(-noise, noise)`` at angles ``t`` drawn
    uniformly on ``[0, arc_deg]`` (or jittered even spacing with ``even=True``), about
    ``center``.  The form error of the profile is at most ``2 (lobe_amplitude + noise)``,
    so a roundness evaluation of these points can never exceed that.

    Parameters
    ----------
    n : int
        Number of points.
    seed : int, keyword-only
        Seed of :func:`numpy.random.default_rng` (required: the data are reproducible).
    center : pair of float
        Centre of the nominal circle.
    radius : float
        Nominal radius.
    arc_deg : float
        Angular extent of the profile in degrees, starting at angle 0.
    noise : float
        Half-width of the uniform radial noise.
    lobes, lobe_amplitude : int, float
        Lobing ``lobe_amplitude cos(lobes t)`` added to the radius.
    even : bool
        Evenly spaced angles with a jitter of 0.3 of the spacing instead of uniform ones.

    Returns
    -------
    numpy.ndarray
        ``(n, 2)`` float64 points, sorted by angle unless ``even``.

    Examples
    --------
    >>> P = noisy_circle(100, seed=1, radius=5, noise=1e-3)
    >>> P.shape
    (100, 2)
    >>> bool(np.all(np.abs(np.hypot(P[:, 0], P[:, 1]) - 5) <= 1e-3))
    True
    """
    rng = np.random.default_rng(seed)
    span = math.radians(arc_deg)
    if even:
        t = (np.arange(n) + rng.uniform(-0.3, 0.3, n)) * span / n
    else:
        t = np.sort(rng.uniform(0.0, span, n))
    r = radius + lobe_amplitude * np.cos(lobes * t) + rng.uniform(-noise, noise, n)
    return np.column_stack([center[0] + r * np.cos(t), center[1] + r * np.sin(t)])


def circle_profiles(*, min_points: int = 8, max_points: int = 60,
                    arcs=(360.0, 270.0, 120.0, 60.0), max_offset: float = 1e3):
    """Hypothesis strategy of ``(points, bound)``: a noisy circular profile (random size,
    offset, arc, noise and lobing) and an upper bound on its true form error.

    Parameters
    ----------
    min_points, max_points : int, keyword-only
        Range of the number of points.
    arcs : sequence of float, keyword-only
        Arc extents (degrees) to draw from.
    max_offset : float, keyword-only
        Largest absolute centre coordinate.

    Returns
    -------
    hypothesis.strategies.SearchStrategy
        Of ``(points, bound)``, ``points`` from :func:`noisy_circle` and ``bound`` its
        ``2 (lobe_amplitude + noise)`` plus a rounding margin.

    Examples
    --------
    >>> from hypothesis import HealthCheck, given, settings
    >>> @settings(max_examples=5, derandomize=True, deadline=None,
    ...           suppress_health_check=list(HealthCheck))
    ... @given(circle_profiles(max_points=20))
    ... def check(case):
    ...     points, bound = case
    ...     assert reference.minimum_zone_circle(points).ront <= bound
    >>> check()
    """
    from hypothesis import strategies as st

    @st.composite
    def build(draw):
        n = draw(st.integers(min_points, max_points))
        seed = draw(st.integers(0, 2**32 - 1))
        radius = draw(st.sampled_from([0.5, 1.0, 10.0, 250.0]))
        noise = radius * draw(st.sampled_from([1e-5, 1e-4, 1e-3, 1e-2]))
        amp = radius * draw(st.sampled_from([0.0, 1e-4, 1e-3]))
        lobes = draw(st.integers(2, 7))
        arc = draw(st.sampled_from(list(arcs)))
        cx = draw(st.floats(-max_offset, max_offset))
        cy = draw(st.floats(-max_offset, max_offset))
        P = noisy_circle(n, seed=seed, center=(cx, cy), radius=radius, arc_deg=arc,
                         noise=noise, lobes=lobes, lobe_amplitude=amp)
        return P, 2 * (amp + noise) * (1 + 1e-9) + 1e-12 * (abs(cx) + abs(cy) + radius)

    return build()


def assert_certified(result) -> None:
    """Raise AssertionError unless ``result`` carries a ``certified`` verification.

    Parameters
    ----------
    result : object
        Anything with a ``verification`` attribute (:class:`reference.CircleResult`,
        :class:`reference.LineResult`, ...); ``None`` fails.

    Raises
    ------
    AssertionError
        Naming the method, the verdict and the verifier's reason.

    Examples
    --------
    >>> assert_certified(reference.minimum_zone_circle([[1, 0], [0, 1.1], [-1, 0], [0, -1.1]]))
    >>> assert_certified(reference.least_squares_circle([[1, 0], [0, 1], [-1, 0]]))
    Traceback (most recent call last):
    ...
    AssertionError: LSC is not certified (no verification)
    """
    ver = getattr(result, "verification", None)
    if ver is None or not ver.certified:
        reason = "no verification" if ver is None else f"{ver.verdict.value}: {ver.reason}"
        raise AssertionError(f"{getattr(result, 'method', 'result')} is not certified ({reason})")


def assert_zone_contains(points, center, r_inner: float, r_outer: float) -> None:
    """Raise AssertionError unless every point lies in the closed annulus about ``center``
    with radii ``r_inner <= r_outer``, decided exactly (the same check the verifier uses).

    Parameters
    ----------
    points : array_like or PointSet
        2-D points (decimal text in a PointSet is decided as exact decimals).
    center : pair of float, Fraction or exact string
        Floats are taken as exact binary values; Fractions (``CircleResult.center_exact``)
        and ``"p/q"`` or decimal strings exactly.
    r_inner, r_outer : float
        The annulus radii; a point on either circle counts as inside the zone.

    Raises
    ------
    AssertionError
        Naming the first point (0-based) inside the inner or outside the outer circle.

    Examples
    --------
    >>> assert_zone_contains([[1, 0], [0, 1.1], [-1, 0]], (0, 0), 1.0, 1.1)
    >>> assert_zone_contains([[1, 0], [0, 1.1], [-1, 0]], (0, 0), 1.0, 1.05)
    Traceback (most recent call last):
    ...
    AssertionError: point 1 lies outside the outer circle r=1.05
    """
    ps = reference.validate_points(points, dim=2)
    from reference.verifier.circle_radial import radial_classify  # the verifier's own exact check
    from reference.exact.numbers import exact_number
    c = (exact_number(center[0], "center[0]"), exact_number(center[1], "center[1]"))
    sg = radial_classify(ps, c, [r_inner, r_outer])
    inside = sg.first(0, lambda t: t < 0)
    outside = sg.first(1, lambda t: t > 0)
    if inside is not None:
        raise AssertionError(f"point {inside} lies inside the inner circle r={r_inner!r}")
    if outside is not None:
        raise AssertionError(f"point {outside} lies outside the outer circle r={r_outer!r}")


def assert_not_thinner_than_minimum_zone(points, width: float, *, slack: float | None = None):
    """Raise AssertionError if a claimed roundness ``width`` (from any program) is thinner
    than the certified minimum zone of ``points`` by more than the verifier's slack: no
    correct zone can be thinner than the minimum.  Returns the certified MZC result.

    Parameters
    ----------
    points : array_like or PointSet
        The data the claim is about.
    width : float
        The claimed roundness (RONt, ISO 12181-1 3.2.2).
    slack : float, optional, keyword-only
        Tolerance below the certified lower bound; default the verifier's own slack.

    Returns
    -------
    CircleResult
        The certified minimum-zone result of :func:`reference.minimum_zone_circle`.

    Raises
    ------
    AssertionError
        If the MZC is not certified, or ``width`` is below its lower bound minus the slack.

    Examples
    --------
    >>> pts = [[1, 0], [0, 1.1], [-1, 0], [0, -1.1]]
    >>> assert_not_thinner_than_minimum_zone(pts, 0.1).ront  # doctest: +ELLIPSIS
    0.1000...
    >>> assert_not_thinner_than_minimum_zone(pts, 0.09)
    Traceback (most recent call last):
    ...
    AssertionError: claimed width 0.09 is thinner than the certified minimum zone 0.1000... (gap -0.0...)
    """
    mzc = reference.minimum_zone_circle(points)
    assert_certified(mzc)
    tol = mzc.verification.slack if slack is None else slack
    lower = mzc.verification.lower_bound
    if width < lower - tol:
        raise AssertionError(f"claimed width {width!r} is thinner than the certified minimum "
                             f"zone {mzc.ront!r} (gap {width - mzc.ront:.3g})")
    return mzc
