"""The ISO 16610-21 Gaussian filter on closed profiles, the harmonic analysis and the
ISO 12181-1 parameters, each against its definition or a constructed truth."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import reference
from reference import InvalidInputError
from tolerance.filters import (ALPHA, CUTOFFS_UPR, closed_profile, evaluate_roundness,
                               gaussian_filter_closed, gaussian_transmission,
                               gaussian_weighting, harmonics, ron_parameters)


def lobed(n, R, terms, jitter=0.0, seed=0, center=(0.0, 0.0)):
    """``n`` points of ``r(t) = R + sum A cos(k t + phi)`` (terms: (k, A, phi)); with
    ``jitter``, the angles are moved by up to ``jitter`` of the spacing (not equiangular)."""
    t = 2 * np.pi * np.arange(n) / n
    if jitter:
        t = t + np.random.default_rng(seed).uniform(-jitter, jitter, n) * 2 * np.pi / n
    r = R + sum(A * np.cos(k * t + phi) for k, A, phi in terms)
    return np.c_[center[0] + r * np.cos(t), center[1] + r * np.sin(t)], t


def test_alpha_and_half_transmission_at_every_cutoff():
    assert ALPHA == pytest.approx(math.sqrt(math.log(2) / math.pi), rel=1e-15)
    for upr in CUTOFFS_UPR:
        # the closed form exp(-pi (alpha k / UPR)^2), written independently of the module
        assert gaussian_transmission(upr, upr) == pytest.approx(0.5, abs=1e-15)
        k = np.arange(0, 3 * upr)
        assert np.allclose(gaussian_transmission(k, upr),
                           np.exp(-np.pi * (ALPHA * k / upr) ** 2), rtol=1e-13, atol=0)


def test_weighting_integral_and_its_fourier_transform_is_the_transmission():
    lam = 2.5
    x = np.linspace(-6 * lam, 6 * lam, 240001)
    s = gaussian_weighting(x, lam)
    assert np.trapezoid(s, x) == pytest.approx(1.0, abs=1e-12)
    for f in (0.0, 0.1 / lam, 0.5 / lam, 1.0 / lam, 2.0 / lam):
        # the transform by quadrature (s is even: the cosine transform) against a(f)
        ft = np.trapezoid(s * np.cos(2 * np.pi * f * x), x)
        assert ft == pytest.approx(math.exp(-math.pi * (ALPHA * lam * f) ** 2), abs=1e-12)
    assert np.trapezoid(s * np.cos(2 * np.pi * x / lam), x) == pytest.approx(0.5, abs=1e-12)


def test_fft_filter_is_the_periodic_convolution_with_the_weighting_function():
    """A second method: the closed profile convolved directly with s(x), wrapped around
    the circumference L (arc length x), as a Riemann sum over the samples."""
    n, R, upr = 360, 10.0, 15
    w = np.random.default_rng(3).normal(0, 1e-3, n)
    L = 2 * np.pi * R
    lam = L / upr
    arc = L * np.arange(n) / n
    direct = np.empty(n)
    for i in range(n):
        dx = (arc - arc[i] + L / 2) % L - L / 2
        kernel = sum(gaussian_weighting(dx + m * L, lam) for m in (-1, 0, 1))
        direct[i] = np.sum(kernel * w) * (L / n)
    assert np.max(np.abs(direct - gaussian_filter_closed(w, upr))) < 1e-15


@pytest.mark.parametrize("upr", [15, 50, 150])
def test_pure_harmonic_attenuated_by_the_transmission(upr):
    n = 8 * upr + 16
    t = 2 * np.pi * np.arange(n) / n
    for k in sorted({1, 2, upr // 3, upr, 2 * upr, n // 2 - 3}):
        wf = gaussian_filter_closed(1e-3 * np.cos(k * t + 0.4), upr)
        expect = 1e-3 * math.exp(-math.pi * (ALPHA * k / upr) ** 2) * np.cos(k * t + 0.4)
        assert np.max(np.abs(wf - expect)) < 1e-15  # 1e-12 of the amplitude


def test_acceptance_3_and_15_lobes_under_50_upr():
    """The 3 lobes kept and the 15 attenuated as ISO 16610-21 predicts (to 1e-3 of the
    amplitude, here also after resampling uneven angles); harmonics to 1e-6."""
    A3, A15 = 4e-3, 1e-3
    a3, a15 = (math.exp(-math.pi * (ALPHA * k / 50) ** 2) for k in (3, 15))
    for jitter in (0.0, 0.3):
        pts, _ = lobed(3600, 25.0, [(3, A3, 0.2), (15, A15, -1.1)], jitter=jitter,
                       center=(120.0, -40.0))
        ev = evaluate_roundness(pts, cutoff=50, n_harmonics=20)
        assert ev.profile.resampled is bool(jitter)
        hf = harmonics(ev.filtered_grid, 20, ev.profile.theta0)
        assert hf.amplitudes[2] == pytest.approx(a3 * A3, abs=1e-3 * A3)
        assert hf.amplitudes[14] == pytest.approx(a15 * A15, abs=1e-3 * A15)
        h = ev.harmonics
        tol = 1e-6 if not jitter else 1e-3  # linear interpolation: ~(k h)^2 / 8
        assert h.amplitudes[2] == pytest.approx(A3, abs=tol * A3)
        assert h.amplitudes[14] == pytest.approx(A15, abs=tol * A15)
        assert h.phases[2] == pytest.approx(0.2, abs=1e-6 if not jitter else 1e-3)
        assert h.lobing == 3 and [k for k, _ in h.dominant(2)] == [3, 15]
        others = [a for k, a in zip(h.orders, h.amplitudes) if k not in (3, 15)]
        assert max(others) < (1e-9 if not jitter else 1e-4) * A3  # order 1: the LSC's offset
        # the mean radius is kept: the filtered profile's LSC radius is the raw one
        mean = np.mean(ev.profile.grid)  # 0 when equiangular; the interpolation's otherwise
        assert np.mean(ev.filtered_grid) == pytest.approx(mean, abs=1e-17)
        assert ev.filtered_parameters("LSC").rho == pytest.approx(ev.profile.radius + mean,
                                                                  abs=1e-11)


@pytest.mark.parametrize("k,amp,phase", [(2, 5e-3, 0.0), (3, 1e-4, 1.0), (7, 2e-3, -2.5),
                                          (48, 1e-6, 3.0)])
def test_harmonics_of_k_lobed_shapes(k, amp, phase):
    pts, _ = lobed(256, 40.0, [(k, amp, phase), (1 if k != 1 else 2, 0.0, 0.0)])
    ev = evaluate_roundness(pts, n_harmonics=60)
    h = ev.harmonics
    assert h.amplitudes[k - 1] == pytest.approx(amp, abs=1e-6 * amp)
    assert math.remainder(h.phases[k - 1] - phase, 2 * math.pi) == pytest.approx(0, abs=1e-6)
    assert h.lobing == k
    assert sum(a for o, a in zip(h.orders, h.amplitudes) if o != k) < 1e-6 * amp


def test_ron_parameters_against_closed_forms():
    """r = R + A cos(k t) on an equiangular grid: the LSC is (0, 0) with radius R, so
    RONp = RONv = A, RONq = A / sqrt(2); MZC: p = v = t / 2; MCC p = 0; MIC v = 0."""
    A, R = 2e-3, 15.0
    pts, _ = lobed(400, R, [(5, A, 0.0)])
    res = {n: getattr(reference, f)(pts) for n, f in
           (("LSC", "least_squares_circle"), ("MZC", "minimum_zone_circle"),
            ("MCC", "minimum_circumscribed_circle"), ("MIC", "maximum_inscribed_circle"))}
    lsc = ron_parameters(pts, "LSC", res["LSC"])
    assert (lsc.ronp, lsc.ronv, lsc.ront) == pytest.approx((A, A, 2 * A), abs=1e-12)
    assert lsc.ronq == pytest.approx(A / math.sqrt(2), abs=1e-12)
    mzc = ron_parameters(pts, "MZC", res["MZC"])
    assert mzc.ronp == pytest.approx(mzc.ront / 2, abs=1e-15)
    assert mzc.ronv == pytest.approx(mzc.ront / 2, abs=1e-15)
    assert ron_parameters(pts, "MCC", res["MCC"]).ronp == pytest.approx(0, abs=1e-15)
    assert ron_parameters(pts, "MIC", res["MIC"]).ronv == pytest.approx(0, abs=1e-15)


def test_sampling_guard_refuses_too_few_points_and_gaps():
    pts, _ = lobed(349, 10.0, [(3, 1e-3, 0.0)])
    with pytest.raises(InvalidInputError, match="at least 350 points"):
        evaluate_roundness(pts, cutoff=50)
    evaluate_roundness(lobed(350, 10.0, [(3, 1e-3, 0.0)])[0], cutoff=50)
    t = np.linspace(0, np.radians(300), 2000)  # a 300-degree arc: a 60-degree gap
    with pytest.raises(InvalidInputError, match="partial arc or a gap"):
        evaluate_roundness(np.c_[np.cos(t), np.sin(t)] * 10, cutoff=15)
    with pytest.raises(InvalidInputError, match="half the shortest undulation"):
        evaluate_roundness(np.c_[np.cos(t), np.sin(t)] * 10, n_harmonics=5)
    with pytest.raises(InvalidInputError, match="ISO 12181-2 cut-offs"):
        evaluate_roundness(pts, cutoff=60)
    with pytest.raises(InvalidInputError, match="filter_type"):
        evaluate_roundness(pts, cutoff=50, filter_type="spline")
    evaluate_roundness(lobed(350, 10.0, [])[0], n_harmonics=175)
    with pytest.raises(InvalidInputError, match="half the shortest undulation"):
        evaluate_roundness(pts, n_harmonics=175)  # 349 points: at most 174 (Nyquist)
    with pytest.raises(InvalidInputError, match="at least 352 equiangular"):
        harmonics(np.zeros(350), 176)


def test_two_points_at_one_angle_are_refused():
    pts, _ = lobed(40, 10.0, [(3, 1e-3, 0.0)])
    pts = np.r_[pts, 1.001 * pts[5:6]]
    with pytest.raises(InvalidInputError, match="same angle"):
        closed_profile(pts, (0, 0), 10.0)


@given(n=st.integers(16, 300), shift=st.integers(0, 299), upr=st.sampled_from(CUTOFFS_UPR),
       seed=st.integers(0, 2 ** 32 - 1))
def test_filter_is_linear_shift_invariant_and_keeps_the_mean(n, shift, upr, seed):
    """Metamorphic properties of a convolution on the circle: rotating the profile rotates
    the mean line, the filter is linear, the mean is kept, nothing is amplified."""
    rng = np.random.default_rng(seed)
    w, v = rng.normal(0, 1e-3, n), rng.normal(0, 1e-3, n)
    f = gaussian_filter_closed(w, upr)
    assert np.allclose(gaussian_filter_closed(np.roll(w, shift), upr), np.roll(f, shift),
                       rtol=0, atol=1e-17)
    assert np.allclose(gaussian_filter_closed(2 * w - v, upr),
                       2 * f - gaussian_filter_closed(v, upr), rtol=0, atol=1e-17)
    assert abs(f.mean() - w.mean()) < 1e-18
    assert np.sum(f ** 2) <= np.sum(w ** 2) * (1 + 1e-12)


@given(k=st.integers(2, 40), phase=st.floats(-3.1, 3.1), tenth=st.integers(0, 3599))
def test_harmonic_amplitude_does_not_depend_on_the_orientation(k, phase, tenth):
    """Rotating a k-lobed part by any angle keeps every amplitude (and shifts the phase
    by k times the angle).  Angles in 0.1-degree steps plus 0.05: a float turn of 1e-236
    gives a coordinate below 1e-150, which :func:`reference.validate_points` refuses."""
    turn = math.radians(tenth / 10 + 0.05)
    n = 128
    t = 2 * np.pi * np.arange(n) / n + turn
    r = 20 + 1e-3 * np.cos(k * (t - turn) + phase)
    ev = evaluate_roundness(np.c_[r * np.cos(t), r * np.sin(t)], n_harmonics=48)
    h = ev.harmonics
    assert h.amplitudes[k - 1] == pytest.approx(1e-3, rel=1e-6)
    assert math.remainder(h.phases[k - 1] - (phase - k * turn), 2 * math.pi) == \
        pytest.approx(0, abs=1e-6)
