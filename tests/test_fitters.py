"""The seed papers' fitters against exact references (docs/fitters.md).

Expected values come from the papers (seed 002 Table 1, the Jywe data), from an
independent brute-force MZC (tests/fitters_data.py), from numpy's eigen-decomposition, or
from exact geometry; never from the fitters' own output.  Thresholds were written down
before the runs (see docs/fitters.md for the measured distributions).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import given, strategies as st

import reference
from reference import InvalidInputError
from tolerance import fitters
from tolerance.fitters import (bp_ellipse, bp_pso_ellipse, bp_pso_line, circle_zone_width,
                               conic_kind, ga_circle, hopfield_ellipse,
                               minor_component_reference, pso_circle, sanger_ellipse)

from fitters_data import (brute_force_mzc_width, drill_points, noisy_circle, noisy_ellipse)

U = 2.0 ** -53
JYWE_MZC = 0.0085374644           # certified MZC width of the Jywe data (docs/fitters.md)
PAPER_GA_WIDTH = 0.00853799707    # seed 002 Table 1, "minimum zone solution of the paper"


def _width_slack(points, center):
    """A proved bound on the float error of max r - min r (a few roundings per radius)."""
    p = np.asarray(points, dtype=float)
    m = float(np.max(np.abs(p - np.asarray(center)))) + float(np.max(np.abs(p)))
    return 16 * U * 2 * m


@pytest.fixture(scope="module")
def jywe():
    from tolerance import load_example
    return load_example("jywe1999").values


@pytest.fixture(scope="module")
def jywe_mzc(jywe):
    return reference.minimum_zone_circle(jywe)


# ------------------------------------------------------------------ the references themselves
def test_brute_force_mzc_reproduces_the_certified_jywe_width(jywe, jywe_mzc):
    w, c = brute_force_mzc_width(jywe)
    assert abs(w - JYWE_MZC) < 1e-9
    assert abs(jywe_mzc.ront - JYWE_MZC) < 1e-9
    assert abs(w - jywe_mzc.ront) < 1e-12


def test_seed002_published_ga_answer_reproduces_under_our_objective(jywe):
    # Table 1 / section 5: v* = [0.00001515758038, 0.00067093147337] added to the LS centre.
    # The printed A = (0.00001515758038, ...) drops a; with the LS centre rounded to 4
    # decimals, (0.0356, -0.0536), every published number is reproduced.
    c = (0.0356 + 0.00001515758038, -0.0536 + 0.00067093147337)
    assert abs(c[1] - (-0.05292906852663)) < 1e-14
    r = np.hypot(jywe[:, 0] - c[0], jywe[:, 1] - c[1])
    assert abs((r.max() - r.min()) - PAPER_GA_WIDTH) < 1e-11
    assert abs(r.max() - 1.00449436739) < 1e-11
    assert abs(r.min() - 0.99595637032) < 1e-11
    assert abs((r.max() + r.min()) / 2 - 1.00022536885910) < 1e-13
    # and the paper's zone is (correctly) not thinner than the certified one
    assert PAPER_GA_WIDTH - JYWE_MZC == pytest.approx(5.33e-7, rel=0.01)


def test_least_squares_start_matches_seed002_table1(jywe):
    res = ga_circle(jywe, seed=0, generations=0)
    assert res.start[0] == pytest.approx(0.0356, abs=1e-4)
    assert res.start[1] == pytest.approx(-0.0536, abs=1e-4)
    lsc = reference.least_squares_circle(jywe)
    assert np.allclose(res.start, lsc.center, atol=1e-12)
    # Table 1 LS row: r 1.0005, r_max 1.00514, r_min 0.995878, width 0.009263: these are
    # the radii about the LS centre rounded to 4 decimals, (0.0356, -0.0536); at the
    # unrounded LS centre the width is 0.0091679
    r = np.hypot(jywe[:, 0] - 0.0356, jywe[:, 1] + 0.0536)
    assert (round(r.max(), 5), round(r.min(), 6), round(r.max() - r.min(), 6)) == \
        (1.00514, 0.995878, 0.009263)
    assert round(r.mean(), 4) == 1.0005
    assert circle_zone_width(jywe, lsc.center) == pytest.approx(0.0091679208, abs=1e-9)


# ------------------------------------------------------------------ GA (seed 002)
def test_ga_defaults_and_bookkeeping(jywe):
    res = ga_circle(jywe, seed=11)
    opts = res.options_dict
    assert (opts["pop_size"], opts["pcrossover"], opts["pmutation"], opts["generations"]) == \
        (30, 0.35, 0.06, 20)
    assert opts["k"] == pytest.approx(circle_zone_width(jywe, res.start), rel=1e-12)
    assert res.evaluations == 30 * 21 and len(res.history) == 21
    assert all(b <= a for a, b in zip(res.history, res.history[1:]))
    assert res.history[-1] == res.ront == res.objective
    assert res.radius == pytest.approx((res.r_inner + res.r_outer) / 2, abs=1e-15)
    assert circle_zone_width(jywe, res.center) == pytest.approx(res.ront, abs=1e-15)
    assert ga_circle(jywe, seed=11) == res
    assert ga_circle(jywe, rng=np.random.default_rng(11)).ront == res.ront
    assert ga_circle(jywe, seed=12).ront != res.ront
    with pytest.raises(dataclasses.FrozenInstanceError):
        res.ront = 0.0
    paper = ga_circle(jywe, seed=11, start=(0.0356, -0.0536))
    assert paper.start == (0.0356, -0.0536)
    assert paper.options_dict["k"] == pytest.approx(0.009263161, abs=1e-9)
    with pytest.raises(InvalidInputError, match="start"):
        ga_circle(jywe, seed=1, start=(0.0, np.nan))


def test_ga_on_jywe_over_seeds_is_never_thinner_than_the_mzc(jywe, jywe_mzc):
    # 40 seeds here; the 100-seed study is bench/bench_fitters.py --ga-study (docs/fitters.md)
    gaps = np.array([ga_circle(jywe, seed=s).ront - jywe_mzc.ront for s in range(40)])
    lower = jywe_mzc.verification.lower_bound
    assert gaps.min() + jywe_mzc.ront >= lower - _width_slack(jywe, jywe_mzc.center)
    lsq_gap = 0.0091679208 - JYWE_MZC
    # thresholds written before the run: the GA improves on its LS start in most runs,
    # and its median lands within a quarter of the LS gap
    assert np.median(gaps) < 0.25 * lsq_gap
    assert np.mean(gaps < lsq_gap) >= 0.9
    # the published 5.3e-7 is far below what 20 generations of 30 reach (docs/fitters.md)
    assert gaps.min() > PAPER_GA_WIDTH - JYWE_MZC


def test_ga_with_more_generations_approaches_the_published_width(jywe):
    res = ga_circle(jywe, seed=0, generations=400)
    assert JYWE_MZC - 1e-12 <= res.ront < PAPER_GA_WIDTH + 2e-5


# ------------------------------------------------------------------ PSO on the MZC objective
def test_pso_circle_on_jywe_reaches_the_certified_width(jywe, jywe_mzc):
    for s in range(3):
        res = pso_circle(jywe, seed=s)
        gap = res.ront - jywe_mzc.ront
        lower = jywe_mzc.verification.lower_bound
        assert res.ront >= lower - _width_slack(jywe, jywe_mzc.center)
        assert gap < 1e-9
        assert res.evaluations == 40 * 281 and len(res.history) == 281
        assert np.hypot(res.center[0] - jywe_mzc.center[0],
                        res.center[1] - jywe_mzc.center[1]) < 1e-6
    assert pso_circle(jywe, seed=5) == pso_circle(jywe, seed=5)


@given(seed=st.integers(0, 2**32 - 1), arc=st.sampled_from([2 * np.pi, np.pi, np.pi / 2]),
       n=st.integers(8, 24))
def test_heuristic_zones_are_never_thinner_than_the_exact_mzc(seed, arc, n):
    rng = np.random.default_rng(seed)
    pts = noisy_circle(n, rng, radius=10.0, center=(3e3, -2e3), form=2e-3, arc=arc)
    w_bf, c_bf = brute_force_mzc_width(pts)
    slack = _width_slack(pts, c_bf) + 1e-12 * 10.0  # brute force: centred float candidates
    for fit in (ga_circle, pso_circle):    # published budgets: PSO lands on the optimum
        res = fit(pts, seed=seed % 1000)
        assert res.ront >= w_bf - slack
        assert circle_zone_width(pts, res.center) >= w_bf - slack


@pytest.mark.parametrize("fit", [ga_circle, pso_circle])
def test_circle_fitters_far_from_origin_and_integer_input(fit):
    rng = np.random.default_rng(3)
    base = noisy_circle(30, rng, radius=1.0, form=5e-3)
    ref = fit(base, seed=4).ront
    for off in (1e3, 1e6):
        moved = fit(base + off, seed=4).ront
        assert moved == pytest.approx(ref, rel=1e-6, abs=1e-9)
    ints = np.round(base * 1e4).astype(np.int64) + 10**7
    res = fit(ints, seed=4)
    w_bf, _ = brute_force_mzc_width(ints.astype(float) - 10**7)
    assert res.ront >= w_bf - 1e-6
    assert res.ront == pytest.approx(fit(ints - 10**7, seed=4).ront, rel=1e-7)


# ------------------------------------------------------------------ the exact ellipse reference
def test_minor_component_reference_against_numpy_eigh_and_exact_conics():
    rng = np.random.default_rng(1)
    pts = noisy_ellipse(100, rng, noise=1e-2, center=(2.0, -1.0))
    ref = minor_component_reference(pts)
    # independent: eigh of R formed from our own normalisation steps
    c = pts.mean(axis=0)
    s = np.sqrt(np.mean(np.sum((pts - c) ** 2, axis=1)))
    q = (pts - c) / s
    x, y = q.T
    W = np.c_[x * x, x * y, y * y, x, y, np.ones_like(x)]
    lam, vec = np.linalg.eigh(W.T @ W)
    assert ref.eigenvalue_min == pytest.approx(lam[0], rel=1e-9)
    assert abs(abs(np.dot(vec[:, 0], ref.coefficients_fit)) - 1) < 1e-12
    # exact conic far from the origin: the returned input-coordinate coefficients vanish
    t = np.linspace(0, 2 * np.pi, 30, endpoint=False)
    for off in (1e3, 1e6):
        P = np.c_[off + 3 * np.cos(t), -off + np.sin(t)]
        a, b, cc, d, e, f = minor_component_reference(P).coefficients
        X, Y = P.T
        resid = a * X * X + b * X * Y + cc * Y * Y + d * X + e * Y + f
        scale = abs(a) * off ** 2 + abs(f) + abs(d) * off + abs(e) * off
        assert np.max(np.abs(resid)) < 1e-9 * scale
        assert conic_kind((a, b, cc)) == "ellipse"
        # (x - off)^2 / 9 + (y + off)^2 = 1, up to scale: c/a = 9
        assert cc / a == pytest.approx(9.0, rel=1e-6)


# ------------------------------------------------------------------ Sanger / APEX (seed 001)
SANGER_CASES = [
    dict(arc=2 * np.pi, noise=1e-3), dict(arc=2 * np.pi, noise=1e-2),
    dict(arc=np.pi, noise=1e-3), dict(arc=np.pi / 2, noise=1e-3),
    dict(arc=np.pi / 2, noise=1e-2), dict(arc=np.pi / 3, noise=1e-3),
]


@pytest.mark.parametrize("case", SANGER_CASES, ids=lambda c: f"arc{c['arc']:.2f}-n{c['noise']}")
def test_sanger_converges_to_the_minor_eigenvector(case):
    rng = np.random.default_rng(7)
    pts = noisy_ellipse(200, rng, center=(1e3, -2e3), arc=case["arc"], noise=case["noise"])
    res = sanger_ellipse(pts, variant="published", seed=2, eps1=1e-9, eps2=1e-12, mode="batch")
    assert res.converged, res.message
    assert res.angle < 1e-6
    assert res.relative_gap < 1e-9
    assert res.kind == "ellipse"
    ev = dict(res.extra)["eigenvalue_estimates"]
    ref = minor_component_reference(pts)
    # neuron j learnt the j-th largest eigenvalue
    assert np.allclose(ev, ref.eigenvalues[::-1], rtol=1e-6, atol=1e-9 * ref.eigenvalues[-1])


def test_sanger_with_the_published_thresholds_is_reported_honestly():
    rng = np.random.default_rng(0)
    t = rng.uniform(0, 2 * np.pi, 100)
    pts = np.c_[2 * np.cos(t), np.sin(t)] + 0.01 * rng.standard_normal((100, 2))
    res = sanger_ellipse(pts, variant="published", seed=0, mode="batch")
    assert res.options_dict["eps1"] == 0.002 and res.options_dict["eps2"] == 0.0001
    # loose thresholds leave the principal neurons ~1e-4 off; the answer is then that far
    assert res.angle > 1e-7
    # on the drill-like data the sixth neuron does not settle: the result must say so
    drill = drill_points(200, np.random.default_rng(0))
    bad = sanger_ellipse(drill, variant="published", seed=0, mode="batch")
    assert not bad.converged and "neuron(s) 6" in bad.message
    assert bad.angle > 1e-3


def test_sanger_on_raw_pixel_coordinates_does_not_find_the_minor_component():
    drill = drill_points(200, np.random.default_rng(0))
    good = sanger_ellipse(drill, variant="published", seed=0, eps1=1e-9, eps2=1e-12, mode="batch")
    assert good.converged and good.angle < 1e-6
    raw = sanger_ellipse(drill, variant="published", seed=0, coordinates="raw", eps1=1e-9, eps2=1e-12,
                         max_epochs=3000, mode="batch")
    assert not raw.converged
    # judged against the normalised-coordinate optimum mapped to pixels
    assert _angle(raw.coefficients, good.coefficients) > 1e-3


def _angle(u, v):
    u = np.asarray(u) / np.linalg.norm(u)
    v = np.asarray(v) / np.linalg.norm(v)
    return float(np.arccos(min(1.0, abs(u @ v))))


# ------------------------------------------------------------------ BP + adaptive PSO (seed 000)
def test_bp_pso_with_published_defaults_on_full_ellipses():
    # written before the run: at least 8 of 10 seeded runs within 1 % of lambda_min,
    # the median far inside it (measured 19/20 and 18/20 over 20 runs, docs/fitters.md)
    rel = []
    for seed in range(10):
        rng = np.random.default_rng(100 + seed)
        pts = noisy_ellipse(150, rng, center=(5e3, 1e3), noise=5e-3)
        res = bp_pso_ellipse(pts, seed=seed)
        assert res.gap >= -1e-9 * res.eigenvalue_min
        assert len(res.history) == 281 and res.evaluations == 40 * 11 * 281
        # history: Rayleigh quotient of the swarm's best by F = E (not always unit norm:
        # eq. 8's random branch), so it need not be monotone; it ends at the answer
        assert res.history[-1] == pytest.approx(res.objective, rel=1e-9)
        rel.append(res.relative_gap)
    o = res.options_dict
    assert (o["n_particles"], o["generations"], o["bp_steps"], o["alpha"], o["beta"]) == \
        (40, 280, 10, 1e-4, 1e-5)
    assert (o["w_ini"], o["w_e"], o["w_s"], o["k_mut"], o["sigma_d"], o["f_d"]) == \
        (1.1, 0.5, 0.04, 0.1, 0.08, 0.06)
    rel = np.array(rel)
    assert np.sum(rel < 0.01) >= 8
    assert np.median(rel) < 1e-6


def test_bp_pso_on_the_drill_like_margin():
    pts = drill_points(200, np.random.default_rng(0))
    res = bp_pso_ellipse(pts, seed=0)
    assert res.relative_gap < 0.01 and res.kind == "ellipse"


def test_bp_pso_is_never_below_the_exact_optimum_and_reports_arc_failures():
    # a 90-degree arc: measured relative gaps of 0.1 to 60 (docs/fitters.md); the check is
    # only that the result is honest: objective >= lambda_min and the fields agree
    rng = np.random.default_rng(5)
    pts = noisy_ellipse(200, rng, arc=np.pi / 2, noise=1e-3)
    res = bp_pso_ellipse(pts, seed=1)
    ref = minor_component_reference(pts)
    assert res.objective >= ref.eigenvalue_min * (1 - 1e-9)
    assert res.eigenvalue_min == pytest.approx(ref.eigenvalue_min, rel=1e-12)
    assert res.gap == pytest.approx(res.objective - ref.eigenvalue_min, rel=1e-9, abs=1e-18)


def test_bp_pso_line_fits_the_3_input_network():
    rng = np.random.default_rng(9)
    x = rng.uniform(100, 600, 80)
    pts = np.c_[x, 0.8 * x + 30] + 0.2 * rng.standard_normal((80, 2))
    res = bp_pso_line(pts, seed=0)
    assert res.model == "line" and len(res.coefficients) == 3
    assert res.options_dict["bp_steps"] == 10
    ref = minor_component_reference(pts, model="line")
    assert res.objective >= ref.eigenvalue_min * (1 - 1e-9)
    d, e, f = res.coefficients
    rd, re_, rf = ref.coefficients
    # the line itself is close ...
    assert -d / e == pytest.approx(-rd / re_, abs=3e-3)
    assert -f / e == pytest.approx(-rf / re_, abs=1.0)
    # ... but on centred data the optimum has f = 0, where eq. (8)'s chart
    # f = sqrt(1 - d^2 - e^2) is singular: the objective stays well above lambda_min
    # (measured relative gaps 0.03 to 2.3, docs/fitters.md)
    assert abs(ref.coefficients_fit[2]) < 1e-9


# ------------------------------------------------------------------ plain BP (seeds 000/001)
def test_plain_bp_from_the_published_start():
    pts = drill_points(200, np.random.default_rng(0))
    # raw pixel coordinates as published: alpha * lambda_max ~ 1e7, diverges at once
    # (the batch form here; the published per-sample form: tests/test_fitters_online.py)
    raw = bp_ellipse(pts, seed=0, coordinates="raw", mode="batch")
    assert not raw.converged and "diverged" in raw.message
    assert len(raw.history) < 50
    # normalised: slides from f ~ 1 towards the minor eigenvector, slowly
    short = bp_ellipse(pts, seed=0, epochs=100, mode="batch")
    assert short.angle > 0.1 and not short.converged
    long = bp_ellipse(pts, seed=0, epochs=50000, mode="batch")
    assert long.angle < 1e-4 and long.kind == "ellipse"
    assert long.options_dict["w0"] == 0.001
    h = np.asarray(long.history)
    assert np.all(np.diff(h) <= 1e-12 * h[:-1])           # descent
    assert h[-1] >= long.eigenvalue_min * (1 - 1e-9)


# ------------------------------------------------------------------ Hopfield
@pytest.mark.parametrize("arc", [2 * np.pi, np.pi])
def test_hopfield_reaches_the_minor_eigenvector(arc):
    rng = np.random.default_rng(4)
    pts = noisy_ellipse(120, rng, arc=arc, noise=5e-3, center=(-3e3, 7e2))
    res = hopfield_ellipse(pts, seed=0)
    assert res.converged, res.message
    assert res.angle < 1e-6 and res.relative_gap < 1e-8
    # penalty minimum: |v|^2 = 1 - lambda_min / rho
    rho = res.options_dict["rho"]
    lam_mean = res.eigenvalue_min / 120
    assert dict(res.extra)["norm_v"] ** 2 == pytest.approx(1 - lam_mean / rho, rel=1e-8)


# ------------------------------------------------------------------ the shared interface
@pytest.mark.parametrize("fit", [ga_circle, pso_circle, bp_pso_ellipse, bp_ellipse,
                                 sanger_ellipse, hopfield_ellipse])
def test_shared_interface_errors(fit):
    pts = noisy_ellipse(40, np.random.default_rng(0))
    with pytest.raises(InvalidInputError, match="either seed or rng"):
        fit(pts, seed=1, rng=np.random.default_rng(1))
    with pytest.raises(InvalidInputError, match="seed must be a non-negative int"):
        fit(pts, seed=-1)
    with pytest.raises(InvalidInputError, match="seed must be a non-negative int"):
        fit(pts, seed=1.5)
    with pytest.raises(InvalidInputError, match="not finite"):
        fit(np.r_[pts, [[np.nan, 0.0]]], seed=1)


def test_option_errors_name_the_argument():
    pts = noisy_circle(20, np.random.default_rng(0))
    with pytest.raises(InvalidInputError, match="pcrossover"):
        ga_circle(pts, seed=0, pcrossover=1.5)
    with pytest.raises(InvalidInputError, match="unknown option.*bogus"):
        pso_circle(pts, seed=0, bogus=1)
    with pytest.raises(InvalidInputError, match="coordinates must be one of"):
        sanger_ellipse(noisy_ellipse(30, np.random.default_rng(0)), seed=0, coordinates="pixel")
    with pytest.raises(InvalidInputError, match="hebbian"):
        sanger_ellipse(noisy_ellipse(30, np.random.default_rng(0)), seed=0, hebbian="x")


def test_unseeded_runs_record_a_seed_that_reproduces_them():
    pts = noisy_circle(20, np.random.default_rng(0))
    res = ga_circle(pts)
    assert isinstance(res.seed, int)
    assert ga_circle(pts, seed=res.seed) == res


def test_public_names():
    assert set(fitters.CIRCLE_FITTERS) == {"ga", "pso"}
    for name in fitters.__all__:
        assert hasattr(fitters, name)


@pytest.mark.parametrize("arc", [2 * np.pi, np.pi / 2])
def test_heuristic_zones_against_the_certified_lower_bound_at_n_500(arc):
    rng = np.random.default_rng(21)
    pts = noisy_circle(500, rng, radius=40.0, center=(-7e3, 2e4), form=1e-3, arc=arc)
    mzc = reference.minimum_zone_circle(pts)
    lower = mzc.verification.lower_bound
    for fit in (ga_circle, pso_circle):
        res = fit(pts, seed=2)
        w = circle_zone_width(pts, res.center)
        assert w >= lower - _width_slack(pts, res.center)
        assert res.ront >= lower - _width_slack(pts, res.center)


@pytest.mark.parametrize("fit", [sanger_ellipse, hopfield_ellipse, bp_pso_ellipse])
def test_conic_fitters_are_reproducible_and_translation_invariant(fit):
    rng = np.random.default_rng(33)
    pts = noisy_ellipse(80, rng, noise=1e-2)
    kw = dict(eps1=1e-9, eps2=1e-12, mode="batch", variant="published") \
        if fit is sanger_ellipse else {}
    a = fit(pts, seed=8, **kw)
    assert fit(pts, seed=8, **kw) == a
    for off in (1e3, 1e6):
        b = fit(pts + np.array([off, -off]), seed=8, **kw)
        # normalised coordinates are translation invariant up to rounding of the centring
        assert np.allclose(b.coefficients_fit, a.coefficients_fit, atol=1e-6)
        assert b.relative_gap == pytest.approx(a.relative_gap, rel=1e-3, abs=1e-6)
