"""The sharp part of the maximum inscribed cylinder's LP cells
(``reference.verifier.cylinder_mi_sharp``): its bound is never below the true largest least
distance over the box, for the solver's weights, random and adversarial ones, splits off
the optimum and extreme floats; malformed parts are refused; a bore whose near-optimum
cells needed ~1e-6 rad closes with far fewer cells, its bracket holding the brute-force
oracle.

The truth is independent of the bound: ``max min_i |P_i - delta - w_i tau|`` (the quantity
the proof bounds, itself at least the least distance from the axis, Lagrange's identity)
over the box and the region, by dense sampling (the vertices, the split, random points)
refined by Nelder-Mead from the best samples.
"""

from __future__ import annotations

from fractions import Fraction as F
import math

import numpy as np
import pytest
from hypothesis import example, given, settings, strategies as st

import reference
from reference.verifier.cylinder_mi import G_DIRS
from reference.verifier.cylinder_mi_sharp import read_sharp, sharp_box_upper


def _subset(rng, s=10, lobes=0.0, scale=1.0, offset=0.0):
    """A bore-like subset in a cell's frame: points near a circle of radius ``scale`` about
    ``(offset, offset)`` (form ``lobes``) with axial coordinates over about a diameter."""
    th = np.sort(rng.uniform(0, 2 * np.pi, s))
    r = scale * (1 + lobes * rng.uniform(-1, 1, s))
    P = np.column_stack([r * np.cos(th), r * np.sin(th)]) + offset
    w = scale * rng.uniform(-1, 1, s)
    return np.column_stack([P, w])


def _rho_min(A3, cbar, x):
    """``min_i |P_i - cbar - delta - w_i tau|`` for ``x = (delta, tau)`` (rows of ``x``)."""
    x = np.atleast_2d(x)
    Z = (A3[None, :, :2] - cbar - x[:, None, :2] - A3[None, :, 2:3] * x[:, None, 2:])
    return np.sqrt((Z ** 2).sum(2)).min(axis=1)


def _truth(A3, cbar, H, T, b, rng, n=4000):
    """The squared largest ``_rho_min`` over the box whose trace ``cbar + delta`` is in the
    region ``G_DIRS . c <= b`` (with a margin: the point is feasible exactly), as an exact
    rational: samples, then Nelder-Mead (clipped to the box) from the best, the best point
    evaluated exactly (the float distances are off by an ulp, the bound is that tight)."""
    from scipy.optimize import minimize
    ends = np.array([H, H, T, T])
    V = np.array([[(v >> k) & 1 for k in range(4)] for v in range(16)]) * 2 - 1
    X = np.vstack([V * ends, np.zeros(4), rng.uniform(-1, 1, (n, 4)) * ends,
                   rng.uniform(-1, 1, (n // 4, 4)) * ends * 1e-3])

    margin = 1e-9 * float(np.abs(b).max() + np.abs(cbar).max())

    def feas(x):
        return np.all(G_DIRS @ (cbar + x[:2]) <= b - margin)

    def val(x):
        x = np.clip(x, -ends, ends)
        return _rho_min(A3, cbar, x)[0] if feas(x) else -math.inf

    vals = _rho_min(A3, cbar, X)
    vals[[not feas(x) for x in X]] = -math.inf
    k = int(np.argmax(vals))
    best, at = float(vals[k]), X[k]
    for k in np.argsort(-vals)[:3]:
        if not math.isfinite(vals[k]):
            continue
        res = minimize(lambda x: -val(x), X[k], method="Nelder-Mead",
                       options={"xatol": 1e-15 * float(ends.max()), "fatol": 1e-17,
                                "maxiter": 400})
        if -float(res.fun) > best:
            best, at = -float(res.fun), np.clip(res.x, -ends, ends)
    assert math.isfinite(best)
    d1, d2, t1, t2 = (F(float(t)) for t in at)
    c0, c1 = F(float(cbar[0])), F(float(cbar[1]))
    return min((F(x) - c0 - d1 - F(w) * t1) ** 2 + (F(y) - c1 - d2 - F(w) * t2) ** 2
               for x, y, w in A3.tolist())


def _above(bound, truth_sq):
    """``bound >= sqrt(truth_sq)``, exactly."""
    return bound is not None and bound >= 0 and bound * bound >= truth_sq


def _verifier_inputs(A3, cbar, b):
    pts = [((F(float(x)) - F(float(cbar[0])), F(float(y)) - F(float(cbar[1]))), F(float(w)))
           for x, y, w in A3]
    rows = [(F(float(bk)) - F(gx) * F(float(cbar[0])) - F(gy) * F(float(cbar[1])),
             (-F(gx), -F(gy))) for (gx, gy), bk in zip(G_DIRS.tolist(), b)]
    return pts, rows


def _solver_part(A3, cbar, H, T, b):
    from reference.solvers.cylinder.mi_lp import _sharp_part
    got = _sharp_part(A3, cbar, H, T, b, np.zeros(2))
    assert got is not None
    return got


@settings(max_examples=6, deadline=None)
@given(st.integers(0, 2 ** 32 - 1), st.sampled_from([1e-6, 1e-3, 0.05]),
       st.sampled_from([1e-7, 1e-3, 0.1]), st.booleans())
@example(seed=1, lobes=1e-3, T=0.1, tight=True)
@example(seed=2, lobes=1e-6, T=1e-7, tight=False)
def test_the_sharp_bound_is_never_below_the_truth(seed, lobes, T, tight):
    """The solver's weights (the tightest it finds) and forged ones: the bound holds the
    sampled truth; with the region tight (the hull's support through the subset's points)
    only feasible offsets count."""
    rng = np.random.default_rng(seed)
    A3 = _subset(rng, int(rng.integers(5, 13)), lobes, 10.0 ** rng.uniform(-2, 2),
                 rng.normal() * 100)
    scale = float(np.abs(A3[:, :2] - A3[:, :2].mean(0)).max())
    cbar = A3[:, :2].mean(0) + rng.normal(size=2) * scale * 1e-3
    H = scale * T * float(rng.uniform(0.5, 4))
    sup = (G_DIRS @ A3[:, :2].T).max(axis=1)
    b = sup - (0.3 * scale if tight else -scale)
    pts, rows = _verifier_inputs(A3, cbar, b)
    truth = _truth(A3, cbar, H, T, b, rng)
    Hq, Tq = F(float(H)), F(float(T))
    _, part = _solver_part(A3, cbar, float(Hq), float(Tq), b)
    sharp = read_sharp(part, len(A3), len(G_DIRS))
    bound = sharp_box_upper(pts, Hq, Tq, rows, sharp)
    assert _above(bound, truth), (float(bound), float(truth) ** 0.5)
    # forged weights and multipliers, and a split moved off the solver's
    for trial in range(4):
        forged = {"split": (np.asarray(part["split"]) * rng.uniform(-1, 1, 4)).tolist(),
                  "weights": [(rng.uniform(0, 1, len(A3)) ** 4).tolist() for _ in range(16)],
                  "region": [(rng.uniform(0, 1, 16) * (trial % 2)).tolist()
                             for _ in range(16)]}
        got = sharp_box_upper(pts, Hq, Tq, rows, read_sharp(forged, len(A3), 16))
        assert got is None or _above(got, truth), trial


def test_a_greedy_adversary_never_pushes_the_bound_below_the_truth():
    """Coordinate descent on the weights, the multipliers and the split, each step keeping
    the least bound: it stays above the sampled truth (here the solver's bound is within
    1e-12 relative of it)."""
    from reference.solvers.cylinder.mi_lp import _split_point
    rng = np.random.default_rng(11)
    A3 = _subset(rng, 8, 1e-4)
    b = (G_DIRS @ A3[:, :2].T).max(axis=1) + 1.0
    # the box about the subset's local optimum (frame shifted by its tilt)
    d, t = _split_point(A3, np.zeros(2), 0.3, 0.3, b, np.zeros(2))
    A3[:, :2] -= A3[:, 2:3] * t
    cbar = d
    H, T = 2e-3, 2e-3
    pts, rows = _verifier_inputs(A3, cbar, b)
    truth = _truth(A3, cbar, H, T, b, rng)
    val, part = _solver_part(A3, cbar, H, T, b)
    bound = sharp_box_upper(pts, F(H), F(T), rows, read_sharp(part, 8, 16))
    assert _above(bound, truth) and float(bound) <= float(truth) ** 0.5 * (1 + 1e-12)
    best = bound
    for step in range(60):
        trial = {k: [list(v) for v in part[k]] if k != "split" else list(part[k])
                 for k in part}
        box, i = int(rng.integers(16)), int(rng.integers(8))
        if step % 3 == 0:
            trial["weights"][box][i] *= float(rng.uniform(0, 2))
        elif step % 3 == 1:
            trial["region"][box][int(rng.integers(16))] += float(rng.uniform(0, 1e-3))
        else:
            trial["split"][int(rng.integers(4))] += float(rng.normal()) * 1e-4
        got = sharp_box_upper(pts, F(H), F(T), rows, read_sharp(trial, 8, 16))
        if got is not None and got < best:
            best, part = got, trial
    assert _above(best, truth)


def test_extreme_floats_give_no_bound_or_a_valid_one():
    """Huge and tiny coordinates: no overflow escapes; ``None`` (no bound) or a bound."""
    rng = np.random.default_rng(5)
    for scale in (1e-300, 1e-150, 1e150, 1e300, 1.5e308):
        A3 = _subset(rng, 6, 1e-3) * scale
        pts, rows = _verifier_inputs(A3, np.zeros(2), np.full(16, min(2.0 * scale, 1.7e308)))
        sharp = read_sharp({"split": [0, 0, 0, 0], "weights": [[1.0] * 6] * 16}, 6, 16)
        got = sharp_box_upper(pts, F(scale * 1e-3), F(1, 1000), rows, sharp)
        if got is not None:
            truth = float(_rho_min(A3 / scale, np.zeros(2), np.zeros(4))[0]) * scale
            assert got >= F(truth) * (1 - F(1, 10 ** 12))
    # a split outside the box: no bound
    sharp = read_sharp({"split": [0, 0, 0.5, 0], "weights": [[1.0] * 6] * 16}, 6, 16)
    assert sharp_box_upper(pts, F(1), F(1, 4), rows, sharp) is None


@pytest.mark.parametrize("bad", [
    {"split": [0, 0, 0]}, {"split": [0, 0, float("nan"), 0]}, {"weights": [[1.0, 1.0]] * 15},
    {"weights": [[1.0, -1e-300]] * 16}, {"weights": [[1.0]] * 16},
    {"region": [[0.0] * 15] * 16}, {"region": [[-1.0] * 16] * 16}, {"weights": "x"},
    {"split": [0, 0, 0, 10 ** 400]}])
def test_malformed_sharp_parts_are_refused(bad):
    good = {"split": [0, 0, 0, 0], "weights": [[1.0, 0.0]] * 16}
    with pytest.raises(reference.CertificateFormatError):
        read_sharp({**good, **bad}, 2, 16)
    with pytest.raises(reference.CertificateFormatError):
        read_sharp([1, 2], 2, 16)
