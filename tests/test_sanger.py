"""The Sanger/APEX network of seed 001 at the published thresholds (docs/sanger.md).

Every expected value is the minor eigenvector of ``R = sum w_i w_i^T`` computed here with
``numpy.linalg.eigh`` on coordinates normalised here, independently of the fitter; the
acceptance counts (batch >= 19/20 within 1e-6 rad, online >= 18/20 within 1e-4 rad, on
full ellipses and drill-like margins) were written down before the runs.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from tolerance.fitters import sanger_ellipse


def _ellipse(n, rng, a, b, angle, centre, noise, arcs=None):
    if arcs is None:
        t = rng.uniform(0, 2 * np.pi, n)
    else:
        k = rng.integers(0, len(arcs), n)
        lo = np.array([arcs[i][0] for i in k])
        hi = np.array([arcs[i][1] for i in k])
        t = np.deg2rad(rng.uniform(lo, hi))
    x, y = a * np.cos(t), b * np.sin(t)
    c, s = np.cos(angle), np.sin(angle)
    p = np.c_[centre[0] + c * x - s * y, centre[1] + s * x + c * y]
    return p + noise * rng.standard_normal(p.shape)


def full_ellipse(seed):
    """Random full ellipse: semi-axes 326 and 326/q, q in [1, 1.5], noise 0.05-0.5 px."""
    rng = np.random.default_rng(seed)
    a = 326.0
    b = a / rng.uniform(1.0, 1.5)
    noise = rng.uniform(0.05, 0.5)
    return _ellipse(300, rng, a, b, rng.uniform(0, np.pi), (350.0, 276.0), noise)


def drill_margin(seed):
    """Drill-like margin (tolerance/drill/_render.py: two opposite arcs of ~120 degrees
    between the flutes): arcs of 100-130 degrees each, random orientation."""
    rng = np.random.default_rng(1000 + seed)
    a = 326.0
    b = a / rng.uniform(1.0, 1.5)
    noise = rng.uniform(0.05, 0.5)
    start = rng.uniform(0, 180)
    span = rng.uniform(100, 130)
    arcs = ((start, start + span), (start + 180, start + 180 + span))
    return _ellipse(400, rng, a, b, rng.uniform(0, np.pi), (380.0, 360.0), noise, arcs)


def eigh_reference(points):
    """Eigenvalues and the minor eigenvector of R, computed independently."""
    p = np.asarray(points, dtype=float)
    q = p - p.mean(axis=0)
    q /= np.sqrt(np.mean(np.sum(q * q, axis=1)))
    x, y = q[:, 0], q[:, 1]
    W = np.column_stack([x * x, x * y, y * y, x, y, np.ones_like(x)])
    lam, U = np.linalg.eigh(W.T @ W)
    return lam, U[:, 0]


def angle(u, v):
    u = np.asarray(u, dtype=float) / np.linalg.norm(u)
    v = np.asarray(v, dtype=float) / np.linalg.norm(v)
    if u @ v < 0:
        v = -v
    return float(2 * np.arctan2(np.linalg.norm(u - v), np.linalg.norm(u + v)))


def _count(make, mode, tol):
    hits, worst = 0, []
    for s in range(20):
        pts = make(s)
        lam, u = eigh_reference(pts)
        res = sanger_ellipse(pts, seed=s, mode=mode)
        assert (res.options_dict["eps1"], res.options_dict["eps2"]) == (0.002, 0.0001)
        a = angle(res.coefficients_fit, u)
        hits += a < tol and res.converged
        worst.append(a)
        # the detector's estimate of lambda_5 / lambda_6 against eigh
        sep = dict(res.extra)["separation"]
        assert sep == pytest.approx(lam[1] / lam[0], rel=1e-2)
    return hits, sorted(worst)


@pytest.mark.parametrize("make", [full_ellipse, drill_margin], ids=["full", "drill"])
def test_batch_reaches_the_tls_conic_at_the_published_thresholds(make):
    hits, worst = _count(make, "batch", 1e-6)
    assert hits >= 19, worst


@pytest.mark.parametrize("make", [full_ellipse, drill_margin], ids=["full", "drill"])
def test_online_reaches_the_tls_conic_at_the_published_thresholds(make):
    hits, worst = _count(make, "online", 1e-4)
    assert hits >= 18, worst


# ------------------------------------------------------------------ the CLI case
def _issue_points(b, seed):
    """300 points of a full ellipse, semi-axes 326 and ``b`` px, centre (350, 276),
    noise 0.2 px (the micro-drill margin of seed 001 section 4)."""
    rng = np.random.default_rng(seed)
    return _ellipse(300, rng, 326.0, b, 0.0, (350.0, 276.0), 0.2)


@pytest.mark.parametrize("b", [322.0, 300.0])
def test_cli_sanger_matches_tls(tmp_path, capsys, b):
    from tolerance.cli import main
    for seed in (0, 3):
        pts = _issue_points(b, seed)
        f = tmp_path / f"m{int(b)}_{seed}.txt"
        np.savetxt(f, pts)
        assert main(["ellipse", str(f), "--method", "tls,sanger", "--seed", str(seed),
                     "--json"]) == 0
        rep = json.loads(capsys.readouterr().out)
        tls, san = rep["fits"]["tls"], rep["fits"]["sanger"]
        assert san["success"] is True, san["message"]
        assert angle(san["conic"], tls["conic"]) < 1e-6
        assert np.allclose(san["center"], tls["center"], atol=1e-3)
        assert np.allclose(san["semi_axes"], tls["semi_axes"], atol=1e-3)
        # and the TLS conic is the eigh minor eigenvector (in normalised coordinates)
        _, u = eigh_reference(pts)
        res = sanger_ellipse(pts, seed=seed, mode="batch")
        assert angle(res.coefficients_fit, u) < 1e-6


def test_cli_published_variant_reproduces_the_reported_failure(tmp_path, capsys):
    # the record: the network as published fails on this case for seeds 0-3, with the
    # centre 40-100 px from the TLS centre (measured before the inverse variant)
    pts = _issue_points(322.0, 0)
    f = tmp_path / "m.txt"
    np.savetxt(f, pts)
    assert main_ok(["ellipse", str(f), "--method", "tls,sanger", "--seed", "0", "--json",
                    "--sanger-variant", "published"])
    rep = json.loads(capsys.readouterr().out)
    san, tls = rep["fits"]["sanger"], rep["fits"]["tls"]
    assert san["success"] is False
    assert "max_epochs reached before eps1/eps2 for neuron(s) 6" in san["message"]
    assert angle(san["conic"], tls["conic"]) > 1e-3


def main_ok(argv):
    from tolerance.cli import main
    return main(argv) == 0


def test_published_variant_is_the_previous_network():
    pts = _issue_points(322.0, 1)
    res = sanger_ellipse(pts, seed=1, mode="batch", variant="published")
    o = res.options_dict
    assert (o["variant"], o["eta"], o["tau"], o["hebbian"]) == ("published", 0.5, 1000.0, "oja")
    ep = dict(res.extra)["epochs"]
    assert len(ep) == 6 and ep[5] == 20000 and not res.converged
    _, u = eigh_reference(pts)
    assert angle(res.coefficients_fit, u) > 1e-3


# ------------------------------------------------------------------ detection
def test_collinear_points_cannot_be_separated():
    # R has a three-fold zero eigenvalue (any line pair through the line fits): the minor
    # component is not unique, the network must not claim one
    s = np.linspace(0.0, 10.0, 50)
    pts = np.c_[3 + s, 1 - 2 * s]
    for mode in ("batch", "online"):
        res = sanger_ellipse(pts, seed=0, mode=mode, max_epochs=200)
        assert not res.converged
        assert "too close for the thresholds" in res.message
        assert "cannot separate" in res.message


def test_close_eigenvalues_are_detected_and_the_ratio_reported():
    # a 40-degree arc with 0.5 px noise: lambda_5 / lambda_6 = 1.31 (eigh), below the
    # batch limit 2 (kappa = mu_6/mu_5 > 1/2 at eta = 1)
    rng = np.random.default_rng(0)
    pts = _ellipse(300, rng, 326.0, 322.0, 0.0, (350.0, 276.0), 0.5, arcs=((70, 110),))
    lam, _ = eigh_reference(pts)
    ratio = lam[1] / lam[0]
    assert ratio < 2
    res = sanger_ellipse(pts, seed=0, mode="batch")
    ex = dict(res.extra)
    assert not res.converged and "too close" in res.message
    assert ex["separation"] == pytest.approx(ratio, rel=1e-2)
    assert ex["contraction"] > 0.5 and ex["angle_bound"] > 1e-4


def test_well_separated_case_reports_its_bound():
    pts = full_ellipse(3)
    lam, u = eigh_reference(pts)
    res = sanger_ellipse(pts, seed=3, mode="batch")
    ex = dict(res.extra)
    assert res.converged
    assert ex["contraction"] < 0.01 and ex["angle_bound"] < 1e-6
    assert angle(res.coefficients_fit, u) <= max(ex["angle_bound"], 1e-12)
    # eigenvalue estimates (lambda_6, lambda_5) of the two neurons against eigh
    assert ex["eigenvalue_estimates"] == pytest.approx((lam[0], lam[1]), rel=1e-3)
