"""Sharp pieces of the cone cells (``reference.verifier.cone_sharp``, docs/cones.md).

The oracle is independent of the proof's algebra: the width ``W = max e - min e`` of the
points about a cone given by its axis (a point and a direction in 3-D) and its half-angle,
computed from the 3-D geometry (``e = rho cos(alpha) - h sin(alpha)``), minimised over the
piece's box by dense sampling and Nelder-Mead.  A sharp piece that passes for a target ``V``
claims ``W >= V`` on the whole box: no sampled cone may be thinner.
"""

from __future__ import annotations

from fractions import Fraction
import json
import math
import subprocess
import sys

import numpy as np
import pytest

from reference import Certificate, Verdict, verify
from reference._errors import CertificateFormatError
from reference.solvers.cone._sharp import near_contacts, subbox_weights
from reference.verifier.cone_sharp import read_sharp_piece, sharp_holds, SUBBOXES

from test_cone_mz import two_cones

F = Fraction


def widths(xyz, cbar, X):
    """Zone widths of the frame points ``xyz`` (float (n, 3)) about the cones ``X`` ((N,
    5): ``delta_1, delta_2, tau_1, tau_2, t'``): axis through ``(cbar + delta, 0)`` along
    ``(tau_1, tau_2, 1) / n``, ``tan(alpha) = t' n``."""
    X = np.atleast_2d(X)
    n = np.sqrt(1 + X[:, 2] ** 2 + X[:, 3] ** 2)
    u = np.column_stack([X[:, 2], X[:, 3], np.ones(len(X))]) / n[:, None]
    a0 = np.column_stack([cbar[0] + X[:, 0], cbar[1] + X[:, 1], np.zeros(len(X))])
    q = xyz[None, :, :] - a0[:, None, :]
    h = np.einsum("nij,nj->ni", q, u)
    rho = np.linalg.norm(q - h[:, :, None] * u[:, None, :], axis=2)
    t = X[:, 4] * n
    e = (rho - t[:, None] * h) / np.sqrt(1 + t * t)[:, None]
    return e.max(1) - e.min(1)


def box_minimum(xyz, cbar, lo, hi, rng, samples=3000):
    """The least sampled width over the box ``[lo, hi]`` (vertices, uniform samples, then
    Nelder-Mead from the three best, clipped into the box)."""
    from scipy.optimize import minimize
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    verts = np.array(np.meshgrid(*zip(lo, hi), indexing="ij")).reshape(5, -1).T
    X = np.vstack([verts, lo + (hi - lo) * rng.random((samples, 5)), (lo + hi) / 2])
    W = widths(xyz, cbar, X)
    best = float(W.min())
    span = np.where(hi > lo, hi - lo, 1.0)
    for x0 in X[np.argsort(W)[:3]]:
        def f(s):
            return float(widths(xyz, cbar, np.clip(lo + s * span, lo, hi))[0])
        r = minimize(f, (x0 - lo) / span, method="Nelder-Mead",
                     options={"xatol": 1e-12, "fatol": 1e-16, "maxfev": 600})
        best = min(best, float(r.fun))
    return best


def small_cone(rng, n=10):
    """``n`` frame points near a cone of random half-angle about an axis near ``z``."""
    t = rng.uniform(-1.2, 1.2)
    z = rng.uniform(-3, 3, n)
    phi = rng.uniform(0, 2 * np.pi, n)
    r = 4 + t * z + rng.normal(0, 10 ** rng.uniform(-4, -1), n)
    c = rng.normal(0, 0.05, 2)
    return np.column_stack([c[0] + r * np.cos(phi), c[1] + r * np.sin(phi), z]), t


def exact(xyz):
    return [tuple(F(float(v)) for v in p) for p in xyz]


def greedy_pairs(xyz, cbar, cut, rng, kind):
    """32 weight pairs: the extremes at the cut (``greedy``), random sparse weights, or the
    solver's sub-box LPs (``lp``, cut at ``delta = tau = 0``)."""
    s = len(xyz)
    k = widths_parts(xyz, cbar, cut)
    pairs = []
    for _ in range(SUBBOXES):
        if kind == "greedy":
            y, z = np.zeros(s), np.zeros(s)
            y[np.argmax(k)], z[np.argmin(k)] = 1, 1
        else:
            y, z = rng.random(s) ** 8, rng.random(s) ** 8
        pairs.append(([F(float(v)) for v in y], [F(float(v)) for v in z]))
    return pairs


def widths_parts(xyz, cbar, X):
    """``k_i = r_i - t' (w_i + P_i.tau)`` at one cone (the points' deviations / cos)."""
    d1, d2, t1, t2, tp = X
    n = math.sqrt(1 + t1 * t1 + t2 * t2)
    u = np.array([t1, t2, 1.0]) / n
    q = xyz - np.array([cbar[0] + d1, cbar[1] + d2, 0.0])
    h = q @ u
    rho = np.linalg.norm(q - np.outer(h, u), axis=1)
    return rho - tp * n * h


CASES = list(range(16))


@pytest.mark.parametrize("seed", CASES)
def test_a_passing_sharp_piece_is_below_every_sampled_cone(seed):
    rng = np.random.default_rng(seed)
    xyz, t = small_cone(rng)
    cbar = rng.normal(0, 0.05, 2) if seed % 2 else np.zeros(2)   # expansion off the centre
    h = 10 ** rng.uniform(-6, -0.5)
    T = 10 ** rng.uniform(-6, -1.5)
    t0 = t + rng.normal(0, 0.01)
    dt = 10 ** rng.uniform(-6, -1.5)
    lo = [-h, -h, -T, -T, t0 - dt]
    hi = [h, h, T, T, t0 + dt]
    cut = [rng.uniform(a, b) if seed % 3 else (a + b) / 2 for a, b in zip(lo, hi)]
    cut[:4] = [0.0] * 4 if seed % 4 == 0 else cut[:4]
    truth = box_minimum(xyz, cbar, lo, hi, rng)
    pts = exact(xyz)
    args = ((F(cbar[0]), F(cbar[1])), F(h), F(T), F(lo[4]), F(hi[4]),
            [F(c) for c in cut])
    for kind in ("greedy", "random"):
        pairs = greedy_pairs(xyz, cbar, cut, rng, kind)
        above = F(truth * (1 + 1e-7) + 1e-300)
        assert not sharp_holds(pts, *args, pairs, above), (kind, truth)
        if kind == "greedy" and h < 1e-3 and T < 1e-3 and dt < 1e-3:
            # the check has power: half the truth passes on a small box at the extremes
            assert sharp_holds(pts, *args, pairs, F(truth / 2)), truth


def test_the_solver_s_weights_reach_the_sampled_minimum_and_no_further():
    """A cone with a sharp optimum (the constructed two-cone data, frame of the true axis):
    the sub-box LPs' weights pass for a target just below the optimum and fail just above
    the sampled minimum of the box."""
    P3 = two_cones(w=1e-3, n_ring=5, rings=3, interior=4, seed=3)
    t = math.tan(math.radians(30))
    xyz = P3 - np.array([0.0, 0.0, 0.0])
    W0 = float(widths(xyz, (0, 0), [0, 0, 0, 0, t])[0])
    h, T, dt = 1e-4, 1e-5, 1e-4
    lo, hi = [-h, -h, -T, -T, t - dt], [h, h, T, T, t + dt]
    truth = box_minimum(xyz, (0, 0), lo, hi, np.random.default_rng(0))
    assert truth <= W0 * (1 + 1e-12)
    top, bot = near_contacts(xyz[:, :2], xyz[:, 2], t, 1e-12)[:2]
    pairs = []
    for b in range(SUBBOXES):
        got = subbox_weights(xyz[:, :2], xyz[:, 2], h, T, t - dt, t + dt, t, W0 * (1 - 1e-9),
                             top, bot, b)
        assert got is not None and got[0] > 0
        y, z = [0.0] * len(xyz), [0.0] * len(xyz)
        for i, v in zip(top, got[1]):
            y[i] = float(v)
        for j, v in zip(bot, got[2]):
            z[j] = float(v)
        pairs.append(([F(v) for v in y], [F(v) for v in z]))
    args = (exact(xyz), (F(0), F(0)), F(h), F(T), F(t - dt), F(t + dt),
            [F(0)] * 4 + [F(t)], pairs)
    assert sharp_holds(*args, F(W0 * (1 - 1e-9)))
    assert not sharp_holds(*args, F(truth * (1 + 1e-9)))


@pytest.mark.parametrize("h, T, cut", [
    (1e300, 1e-3, [0.0] * 5),             # a huge box: fails, no exception
    (1e-300, 1e-300, [1e308, -1e308, 1e308, -1e308, 1e308]),   # cut clipped into the box
    (1e-3, 1e-300, [0.0] * 5),
])
def test_extreme_boxes_only_weaken(h, T, cut):
    rng = np.random.default_rng(7)
    xyz, t = small_cone(rng, 8)
    lo, hi = [-h, -h, -T, -T, t], [h, h, T, T, t + 1e-6]
    box = [min(max(c, a), b) for c, a, b in zip(cut, lo, hi)]
    truth = box_minimum(xyz, (0, 0), [max(x, -1.0) for x in lo], [min(x, 1.0) for x in hi],
                        rng, samples=500)
    pairs = greedy_pairs(xyz, (0, 0), box, rng, "greedy")
    args = (exact(xyz), (F(0), F(0)), F(h), F(T), F(t), F(t + 1e-6), [F(c) for c in cut],
            pairs)
    assert not sharp_holds(*args, F(truth * (1 + 1e-7)))


def _piece(**kw):
    d = {"center": [0, 0], "h": 0.5, "duals": [[[1, 0], [0, 1]]] * 5,
         "cut": [0, 0, 0, 0, 0.25], "sharp": [[[1, 0], [0, 1]]] * 32}
    d.update(kw)
    return d


@pytest.mark.parametrize("bad", [
    {"cut": [0, 0, 0, 0]}, {"cut": "00000"}, {"cut": [0, 0, 0, 0, float("nan")]},
    {"cut": [0, 0, 0, 0, 2 ** 1024 - 2 ** 970]}, {"sharp": [[[1, 0], [0, 1]]] * 31},
    {"sharp": [[[1, 0], [0, -1]]] * 32}, {"sharp": [[[1, 0, 0], [0, 1]]] * 32},
    {"sharp": [[[1, 0]]] * 32}, {"h": -1}, {"duals": [[[1, 0], [0, 1]]] * 4},
])
def test_malformed_sharp_pieces_are_refused(bad):
    with pytest.raises(CertificateFormatError):
        read_sharp_piece(_piece(**bad), 2)


def test_a_forged_piece_in_a_cell_is_refused_or_weakens():
    from reference.verifier.cone_cells import read_cone_cell
    cell = [2, 3, 3, 3, 0.0, 0.0, [0, 1], [-1.0, 1.0], [_piece()]]
    assert read_cone_cell(cell, 5)[8][0][0] == "sharp"
    mixed = [2, 3, 3, 3, 0.0, 0.0, [0, 1], [-1.0, 0.0, 1.0],
             [_piece(), {"center": [0, 0], "h": 1, "y": [1, 0], "z": [0, 1]}]]
    with pytest.raises(CertificateFormatError):
        read_cone_cell(mixed, 5)


#: the constructed cone of the end-to-end test: 65 points exactly on (45) or between (20)
#: two coaxial 30-degree cones of normal separation ``W`` (the zone is at most ``W``; a
#: certified bracket at ``W`` confirms the construction independently of the solver)
W, CONE = 1e-3, dict(w=1e-3, seed=1, length=40.0)


@pytest.fixture(scope="module")
def certified(tmp_path_factory):
    """The constructed cone written as text, read back as the CLI reads it (exact
    decimals), and its bracket."""
    import reference
    from tolerance.io import read_points
    pf = tmp_path_factory.mktemp("cone") / "p.csv"
    np.savetxt(pf, two_cones(**CONE), delimiter=",", fmt="%.17g")
    ps = read_points(pf, dim=3)
    return pf, ps, reference.minimum_zone_cone(ps, max_cells=300)


@pytest.mark.slow
def test_the_constructed_cone_is_certified_and_survives_json_and_the_cli(certified, tmp_path):
    pf, ps, res = certified
    assert res.verdict is Verdict.CERTIFIED, res.message
    lo, hi = res.bounds
    assert lo <= W + 1e-13 and hi >= W - 1e-13   # the constructed width, float rounding
    cf = tmp_path / "c.json"
    cf.write_text(res.certificate.to_json())       # JSON round trip through the CLI
    run = subprocess.run([sys.executable, "-m", "tolerance", "verify", str(cf), str(pf)],
                         capture_output=True, text=True)
    assert run.returncode == 0 and "certified" in run.stdout, run.stdout + run.stderr


@pytest.mark.slow
def test_tampered_claims_are_never_certified(certified):
    pf, ps, res = certified
    base = json.loads(res.certificate.to_json())
    narrowed = json.loads(json.dumps(base))
    so, si = Fraction(narrowed["claim"]["s_outer"]), Fraction(narrowed["claim"]["s_inner"])
    narrowed["claim"]["s_outer"] = str(so - (so - si) * Fraction(1, 10 ** 6))
    moved = json.loads(json.dumps(base))
    moved["claim"]["point"] = [str(Fraction(x) + Fraction(1, 10 ** 5))
                               for x in moved["claim"]["point"]]
    for forged in (narrowed, moved):
        v = verify(Certificate.from_json(json.dumps(forged)), ps)
        assert v.verdict is not Verdict.CERTIFIED, v.reason


def test_more_sharp_pieces_than_the_limit_are_undecided():
    from reference.verifier.cone_cells import MAX_SHARP_PIECES, read_cells
    breaks = [-1.0 + k / 8 for k in range(17)]
    cells = [[2, 5, k, 0, 0.0, 0.0, [0, 1], breaks, [_piece()] * 16]
             for k in range(MAX_SHARP_PIECES // 16 + 1)]
    got, why = read_cells({"cells": cells}, 5)
    assert got is None and "sharp pieces" in why
