"""Online (per-sample) learning of the plain BP network (seed 000 eqs. 5-8) and the
Sanger/APEX network (seed 001 eqs. 6-9), the published form and the fitters' default.

Expected values come from numpy's eigen-decomposition of ``R = sum w_i w_i^T`` and a
linear solve, done here on coordinates normalised here (never from the fitters' own
output).  The thresholds were written down after measuring three seeds each
(``python bench/bench_fitters_online.py``, docs/fitters.md), with the margin stated.
"""

from __future__ import annotations

import numpy as np
import pytest

from reference import InvalidInputError
from tolerance.fitters import bp_ellipse, bp_pso_ellipse, bp_pso_line, sanger_ellipse

from fitters_data import drill_points, noisy_ellipse

TIGHT = dict(eps1=1e-9, eps2=1e-12)


def _full_ellipse():
    # the data of tests/test_fitters.py::test_sanger_converges_to_the_minor_eigenvector
    return noisy_ellipse(200, np.random.default_rng(7), center=(1e3, -2e3), noise=1e-3)


def _exact(points):
    """Minor eigenvector and the f-fixed least-squares conic R^-1 e_6, independently."""
    p = np.asarray(points, dtype=float)
    q = p - p.mean(axis=0)
    q /= np.sqrt(np.mean(np.sum(q * q, axis=1)))
    x, y = q[:, 0], q[:, 1]
    W = np.column_stack([x * x, x * y, y * y, x, y, np.ones_like(x)])
    R = W.T @ W
    lam, U = np.linalg.eigh(R)
    return lam, U[:, 0], np.linalg.solve(R, np.eye(6)[5])


def _angle(u, v):
    u = np.asarray(u, dtype=float) / np.linalg.norm(u)
    v = np.asarray(v, dtype=float) / np.linalg.norm(v)
    if u @ v < 0:
        v = -v
    return float(2 * np.arctan2(np.linalg.norm(u - v), np.linalg.norm(u + v)))


# ------------------------------------------------------------------ interface
def test_online_is_the_default_and_batch_stays_available():
    pts = noisy_ellipse(40, np.random.default_rng(3), noise=1e-2)
    on = bp_ellipse(pts, seed=0, epochs=5)
    ba = bp_ellipse(pts, seed=0, epochs=5, mode="batch")
    assert on.options_dict["mode"] == "online" and on.options_dict["sign_rule"] == "sample"
    assert ba.options_dict["mode"] == "batch" and "sign_rule" not in ba.options_dict
    # evaluations: one per sample update (online), one per epoch (batch), + the start
    assert on.evaluations == 1 + 5 * 40 and ba.evaluations == 1 + 5
    assert len(on.history) == len(ba.history) == 6
    s = sanger_ellipse(pts, variant="published", seed=0, max_epochs=4, **TIGHT)
    assert s.options_dict["mode"] == "online"
    assert s.evaluations == 6 * 4 * 40 and len(s.history) == 6 * 4
    assert dict(s.extra)["epochs"] == (4,) * 6
    for fit in (bp_ellipse, sanger_ellipse):
        with pytest.raises(InvalidInputError, match="mode must be one of 'online', 'batch'"):
            fit(pts, seed=0, mode="stochastic")
    with pytest.raises(InvalidInputError, match="sign_rule"):
        bp_ellipse(pts, seed=0, sign_rule="E")


def test_online_runs_reproduce_from_their_seed():
    pts = _full_ellipse()
    a = sanger_ellipse(pts, variant="published", seed=4, max_epochs=20, **TIGHT)
    assert sanger_ellipse(pts, variant="published", seed=4, max_epochs=20, **TIGHT) == a
    assert sanger_ellipse(pts, variant="published", rng=np.random.default_rng(4), max_epochs=20,
                          **TIGHT).coefficients_fit == a.coefficients_fit
    b = sanger_ellipse(pts, variant="published", seed=5, max_epochs=20, **TIGHT)
    assert b.coefficients_fit != a.coefficients_fit
    c = bp_ellipse(pts, seed=4, epochs=30)
    assert bp_ellipse(pts, seed=4, epochs=30) == c
    # the seed draws the visiting order: another seed, other weights (to rounding: alpha
    # is small), the same mean path
    d = bp_ellipse(pts, seed=5, epochs=30)
    assert d.coefficients_fit != c.coefficients_fit
    assert d.history[-1] == pytest.approx(c.history[-1], rel=1e-2)


# ------------------------------------------------------------------ Sanger / APEX online
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_online_sanger_converges_to_the_minor_eigenvector_on_a_full_ellipse(seed):
    # measured (seeds 0, 1, 2; 300 epochs a neuron): angle 9.1e-6, 2.3e-5, 8.5e-6 rad,
    # relative gap 3.4e-5, 6.7e-5, 2.4e-5, eigenvalue estimates within 7e-5 relative.
    # Asserted with a margin of ~4x: angle < 1e-4, relative gap < 5e-4, eigenvalues 1e-3.
    pts = _full_ellipse()
    lam, u_min, _ = _exact(pts)
    res = sanger_ellipse(pts, variant="published", seed=seed, max_epochs=300, **TIGHT)
    assert _angle(res.coefficients_fit, u_min) == pytest.approx(res.angle, rel=1e-6,
                                                                abs=1e-12)
    assert res.angle < 1e-4
    assert 0 <= res.gap + 1e-12 * lam[0] and res.relative_gap < 5e-4
    assert res.kind == "ellipse"
    # stochastic: nowhere near the batch form's 1e-12 for the same budget, and the tight
    # thresholds are never met (the result says so)
    assert res.angle > 1e-8
    assert not res.converged and "neuron(s) 1, 2, 3, 4, 5, 6" in res.message
    ev = np.array(dict(res.extra)["eigenvalue_estimates"])
    assert np.allclose(ev, lam[::-1], rtol=1e-3)
    assert res.evaluations == 6 * 300 * 200 and len(res.history) == 6 * 300
    assert res.history[-1] == pytest.approx(res.objective, rel=1e-8)


def test_online_sanger_improves_with_the_epoch_budget():
    # 1/t rates: measured seed 0, 300 -> 1000 epochs a neuron: angle 9.1e-6 -> 4.3e-6
    pts = _full_ellipse()
    short = sanger_ellipse(pts, variant="published", seed=0, max_epochs=300, **TIGHT)
    long = sanger_ellipse(pts, variant="published", seed=0, max_epochs=1000, **TIGHT)
    assert long.angle < 0.75 * short.angle
    assert long.relative_gap < short.relative_gap


def test_online_sanger_with_the_published_thresholds_is_reported_honestly():
    # measured (seed 0, max_epochs 1000): neurons 1-5 meet eps1 = 0.002, eps2 = 1e-4 after
    # 575, 664, 176, 36, 19 epochs with errors ~2e-3; the sixth never settles and ends
    # 1.47 rad from the minor eigenvector (a hyperbola).  The result must say so.
    pts = _full_ellipse()
    res = sanger_ellipse(pts, variant="published", seed=0, max_epochs=1000)
    assert (res.options_dict["eps1"], res.options_dict["eps2"]) == (0.002, 0.0001)
    epochs = dict(res.extra)["epochs"]
    assert all(e < 1000 for e in epochs[:5]) and epochs[5] == 1000
    assert not res.converged and res.message.endswith("neuron(s) 6")
    assert res.angle > 0.1


# ------------------------------------------------------------------ plain BP online
def test_online_bp_on_raw_pixels_diverges_in_the_first_epoch():
    pts = drill_points(200, np.random.default_rng(0))
    raw = bp_ellipse(pts, seed=0, coordinates="raw")
    assert not raw.converged and raw.message.startswith("diverged at epoch 1 ")
    assert len(raw.history) == 1          # only the start: no epoch ended finite
    assert raw.coefficients_fit[5] == pytest.approx(1.0, abs=1e-5)   # the 0.001 start


def test_online_bp_follows_the_batch_mean_path():
    # measured on the drill margin: the per-epoch Rayleigh quotients of the two forms
    # differ by at most 3 % over 1000 epochs (both: angle 0.38 after 100, 0.08 after 1000)
    pts = drill_points(200, np.random.default_rng(0))
    on = bp_ellipse(pts, seed=0, epochs=1000)
    ba = bp_ellipse(pts, seed=0, epochs=1000, mode="batch")
    h_on, h_ba = np.asarray(on.history), np.asarray(ba.history)
    assert np.max(np.abs(h_on / h_ba - 1)) < 0.1
    assert 0.05 < on.angle < 0.2 and on.kind == "ellipse"
    assert on.options_dict["w0"] == 0.001 and on.options_dict["alpha"] == 1e-4


def test_online_bp_from_the_published_start_converges_to_the_f_fixed_ls_conic():
    # Eq. (6) differentiates E in a..e with f held fixed: its fixed point is
    # (R W)_{a..e} = 0, W ~ R^-1 e_6, not the minor eigenvector.  Measured (full ellipse,
    # published 20 000 epochs, seeds 0/1): 2.6e-8 / 7.4e-8 rad from R^-1 e_6, and
    # 7.93e-6 / 7.95e-6 from the minor eigenvector, which is 7.94e-6 from R^-1 e_6.
    pts = _full_ellipse()
    lam, u_min, ls = _exact(pts)
    res = bp_ellipse(pts, seed=0)
    assert not res.converged and res.message == "20000 epochs done"
    assert res.evaluations == 1 + 20000 * 200
    assert _angle(res.coefficients_fit, ls) < 5e-7
    gap_ls_minor = _angle(ls, u_min)
    assert 5e-6 < gap_ls_minor < 1e-5
    assert res.angle == pytest.approx(gap_ls_minor, rel=0.05)
    assert res.gap > 0 and res.kind == "ellipse"


# ------------------------------------------------------------------ BP + PSO, online option
def test_vectorised_online_bp_pass_equals_the_scalar_one():
    # two codings of eqs. 6-8 (the swarm's vectorised pass, bp_ellipse's scalar loop) with
    # the same seed visit the inputs in the same order and must give the same weights
    from tolerance.fitters._bp import bp_steps_online
    pts = noisy_ellipse(60, np.random.default_rng(11), noise=1e-2, center=(300.0, 200.0))
    p = pts - pts.mean(axis=0)
    p /= np.sqrt(np.mean(np.sum(p * p, axis=1)))
    x, y = p[:, 0], p[:, 1]
    W = np.column_stack([x * x, x * y, y * y, x, y, np.ones_like(x)])
    R = W.T @ W
    h = np.full(5, 0.001)
    fa = np.sqrt(1 - h @ h)
    x0 = np.r_[h, -fa if h @ R[:5, 5] > 0 else fa]
    for rule in ("sample", "set"):
        X = bp_steps_online(np.tile(x0, (3, 1)), W, R, np.random.default_rng(0), alpha=1e-4,
                            beta=1e-5, steps=3, sign_rule=rule)
        ref = bp_ellipse(pts, seed=0, epochs=3, sign_rule=rule).coefficients_fit
        for row in X:
            assert _angle(row, ref) < 1e-12


def test_bp_pso_online_option():
    pts = noisy_ellipse(40, np.random.default_rng(2), noise=1e-2)
    res = bp_pso_ellipse(pts, seed=3, generations=3, mode="online")
    o = res.options_dict
    assert (o["mode"], o["sign_rule"], o["bp_steps"]) == ("online", "sample", 10)
    assert res.evaluations == 40 * (1 + 10 * 40) * 4 and len(res.history) == 4
    assert bp_pso_ellipse(pts, seed=3, generations=3, mode="online") == res
    assert res.gap >= -1e-12 * res.eigenvalue_min
    batch = bp_pso_ellipse(pts, seed=3, generations=3)
    assert batch.options_dict["mode"] == "batch" and batch.evaluations == 40 * 11 * 4
    line = bp_pso_line(pts[:, ::-1] * [1, 0.1], seed=0, generations=2, mode="online")
    assert line.options_dict["mode"] == "online" and line.model == "line"
    with pytest.raises(InvalidInputError, match="mode must be one of"):
        bp_pso_ellipse(pts, seed=0, mode="epoch")
    with pytest.raises(InvalidInputError, match="sign_rule"):
        bp_pso_ellipse(pts, seed=0, mode="online", sign_rule="x")
