"""Red team of the sharp parts added to the trusted verifier on 2026-12-18 (issue 10).

Targets: ``reference/verifier/cone_sharp.py`` (32 sub-boxes of a tilt piece, checked at
their vertices), ``reference/verifier/cylinder_mi_sharp.py`` (16 sub-boxes of an MI LP
cell's box, the largest vertex value) and the ``sharp`` part of the cylinder MZ/MC LP
cells (``reference/verifier/cylinder_lp.py``, ``sharp_lower``).

The adversary is the strongest the certificate format allows for a given cut: for each
sub-box, the weights that make the verifier's bound best are the solution of a small LP
(each vertex value is linear in the normalised weights, and in the target ``V`` for the
cone), solved here with HiGHS on the module docstrings' float models, written about the
cut's values and scaled so that HiGHS's absolute tolerances are relative ones.  Its
weights (floats, any value is valid) then go through the verifier's exact code.  The
truth is computed without the verifier: the widths / largest distances / least distances
of the points about explicit 3-D axes (and cones), minimised (maximised for MI) over the
sub-boxes' box by dense sampling and Nelder-Mead.  A lower bound above a sampled value
(an upper bound below one, for MI) is a false bound.

Whole certificates: the cylinder MZ, MC and MI certificates of the solvers (which carry
sharp parts) with the claim narrowed by 1e-9 relative, the axis moved, or a valid but
suboptimal claim, also with the sharp parts re-optimised by the adversary for it, are
never ``certified``; hostile values in the sharp parts give ``CertificateFormatError`` or
an honest bound, never another exception or a numpy warning.  The cone's certified
certificate costs ~2 CPU minutes to build, so the cone is attacked at the cell level
(:func:`reference.verifier.cone_cells.cone_cell_lower`, what ``verify`` takes the least
of) at the constructed optimum with the targets of suboptimal claims, and through
``verify`` with a certificate of few cells (undecided) carrying hostile sharp pieces.
Exact truths at the float edge: lattice points exactly on a cylinder (scaled by 2^-40,
2^40, offset by 2^30) and rational points exactly on a cone, where the true width is 0.

No false bound was found (the longer searches: /tmp/h4/REDTEAM_FINDINGS.md); every test
here fails on one.  Found by the whole-certificate attacks: a valid MI claim of a smaller
radius (even 0) came back certified (finding 1, fixed in 3f6f92d; the test below).
"""

from __future__ import annotations

from fractions import Fraction as F
from itertools import product
import json
import math
import sys
import warnings

import numpy as np
import pytest
from scipy.optimize import linprog, minimize

import reference
from reference import Verdict, verify
from reference._errors import CertificateFormatError
from reference.verifier import cone_cells as vc
from reference.verifier.cone_sharp import sharp_holds, SUBBOXES as CONE_SUBBOXES
from reference.verifier.cylinder_cells import cell_coordinates
from reference.verifier.cylinder_lp import _linear_model, _tilt_bound, sharp_lower
from reference.verifier.cylinder_mi_sharp import sharp_box_upper

MAX = sys.float_info.max
SQ2 = math.sqrt(2)
HIGHS = {"primal_feasibility_tolerance": 1e-10, "dual_feasibility_tolerance": 1e-10}


# ------------------------------------------------------------------ truth (3-D geometry)

def cone_widths(xyz, cbar, X):
    """Widths ``max e - min e`` of frame points about the cones ``X`` (rows ``delta_1,
    delta_2, tau_1, tau_2, t'``): axis through ``(cbar + delta, 0)`` along ``(tau, 1) /
    n``, ``tan(alpha) = t' n``, ``e = (rho - t h) / sqrt(1 + t^2)``."""
    X = np.atleast_2d(X)
    n = np.sqrt(1 + X[:, 2] ** 2 + X[:, 3] ** 2)
    u = np.column_stack([X[:, 2], X[:, 3], np.ones(len(X))]) / n[:, None]
    q = xyz[None, :, :] - np.column_stack([cbar[0] + X[:, 0], cbar[1] + X[:, 1],
                                           np.zeros(len(X))])[:, None, :]
    h = np.einsum("nij,nj->ni", q, u)
    rho = np.sqrt(((q - h[:, :, None] * u[:, None, :]) ** 2).sum(2))
    t = X[:, 4] * n
    e = (rho - t[:, None] * h) / np.sqrt(1 + t * t)[:, None]
    return e.max(1) - e.min(1)


def axis_distances(pts, X):
    """Distances of frame points from the axes ``X`` (rows ``delta, tau``): through
    ``(delta, 0)`` along ``(tau, 1)``."""
    X = np.atleast_2d(X)
    u = np.column_stack([X[:, 2], X[:, 3], np.ones(len(X))])
    u = u / np.linalg.norm(u, axis=1)[:, None]
    q = pts[None, :, :] - np.column_stack([X[:, 0], X[:, 1], np.zeros(len(X))])[:, None, :]
    h = np.einsum("nij,nj->ni", q, u)
    return np.sqrt(((q - h[:, :, None] * u[:, None, :]) ** 2).sum(2))


def box_min(fun, lo, hi, rng, samples=1200, starts=3, maxfev=600):
    """Least sampled value of the vectorised ``fun`` over the box ``[lo, hi]``: its
    vertices, uniform samples, the centre, then Nelder-Mead from the best ``starts``."""
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    X = np.vstack([np.array(list(product(*zip(lo, hi)))),
                   lo + (hi - lo) * rng.random((samples, len(lo))), (lo + hi) / 2])
    W = fun(X)
    best = float(W.min())
    span = np.where(hi > lo, hi - lo, 1.0)
    for x0 in X[np.argsort(W)[:starts]]:
        def f(s):
            return float(fun(np.clip(lo + s * span, lo, hi)[None, :])[0])
        r = minimize(f, (x0 - lo) / span, method="Nelder-Mead",
                     options={"xatol": 1e-13, "fatol": 1e-18, "maxfev": maxfev})
        best = min(best, float(r.fun))
    return best


def exact3(a):
    return [tuple(F(float(v)) for v in p) for p in a]


# ------------------------------------------------------------------ the LP adversaries

def _lp(cost, A, b, eq, free=0, cap=None):
    """HiGHS: the last variable free, the ``free`` before it in ``[0, cap]``, the others
    ``>= 0``; returns (the last variable, the others)."""
    nv = A.shape[1]
    r = linprog(cost, A_ub=A, b_ub=b, A_eq=eq, b_eq=np.ones(len(eq)),
                bounds=[(0, None)] * (nv - 1 - free) + [(0, cap)] * free + [(None, None)],
                method="highs", options=HIGHS)
    assert r.status == 0, r.message
    return float(r.x[-1]), np.maximum(r.x[:-1], 0.0)


def cone_best(xyz, cbar, h, T, t_lo, t_hi, cut):
    """The largest target ``V`` the vertex test of every sub-box can pass with the best
    weights (cone_sharp's docstring, float model), and those 32 weight pairs."""
    lo, hi = (-h, -h, -T, -T, t_lo), (h, h, T, T, t_hi)
    c = [min(max(x, a), b) for x, a, b in zip(cut, lo, hi)]
    P = xyz[:, :2] - np.asarray(cbar)
    w = xyz[:, 2]
    m = np.hypot(P[:, 0], P[:, 1])
    g = P / m[:, None]
    zeta = m + SQ2 * (h + np.abs(w) * T)
    s = len(P)
    best, pairs = math.inf, []
    for b in range(CONE_SUBBOXES):
        iv = [(lo[k], c[k]) if not (b >> k) & 1 else (c[k], hi[k]) for k in range(5)]
        tm = max(abs(iv[4][0]), abs(iv[4][1]))
        V_ = np.array(list(product(*iv)))
        d, tau, tp = V_[:, :2], V_[:, 2:4], V_[:, 4]
        tau2 = (tau ** 2).sum(1)
        L, U = np.empty((len(V_), s)), np.empty((len(V_), s))
        for i in range(s):
            tilt = tp * (w[i] + tau @ P[i])
            L[:, i] = (P[i] - d - w[i] * tau) @ g[i] - tilt - zeta[i] * tau2 / 2
            sh = d + w[i] * tau
            U[:, i] = m[i] - (sh @ P[i]) / m[i] - tilt + (sh ** 2).sum(1) / (2 * m[i])
        cv = np.sqrt(1 + tp ** 2) + tm * tm * tau2 / 2
        L0, U0 = float(L.max()), float(U.min())
        sc = max(abs(L0 - U0), 1e-300)
        eq = np.zeros((2, 2 * s + 1))
        eq[0, :s], eq[1, s:2 * s] = 1, 1
        cost = np.zeros(2 * s + 1)
        cost[-1] = -1
        v, x = _lp(cost, np.hstack([-(L - L0) / sc, (U - U0) / sc, cv[:, None]]),
                   np.full(len(V_), (L0 - U0) / sc), eq)
        best = min(best, v * sc)
        pairs.append(([F(float(t)) for t in x[:s]], [F(float(t)) for t in x[s:]]))
    return best, pairs


def cylinder_best(pts, h, T, cut, mc):
    """The best bound ``sharp_lower`` can give for this cut (cylinder_lp's docstring, float
    model: per sub-box the weights maximising the least vertex value), and the duals."""
    hw = (h, h, T, T)
    c = [min(max(x, -b), b) for x, b in zip(cut, hw)]
    P, w = pts[:, :2], pts[:, 2]
    m = np.hypot(P[:, 0], P[:, 1])
    g = P / m[:, None]
    wmax = np.abs(w).max()
    K = (m.max() + SQ2 * h + wmax * SQ2 * T) / 2
    s, nz = len(P), (0 if mc else len(P))
    best, duals = math.inf, []
    for k in range(16):
        V_ = np.array(list(product(*[(c[b], hw[b]) if k >> b & 1 else (-hw[b], c[b])
                                     for b in range(4)])))
        d, tau = V_[:, :2], V_[:, 2:4]
        tt = (tau ** 2).sum(1)
        Q = K * tt
        if not mc:
            Q = Q + (np.sqrt((d ** 2).sum(1)) + wmax * np.sqrt(tt)) ** 2 / (2 * m.min())
        L = np.column_stack([(P[i] - d - w[i] * tau) @ g[i] for i in range(s)])
        U = np.column_stack([m[i] - ((d + w[i] * tau) @ P[i]) / m[i] for i in range(s)])
        L0, U0 = float(L.max()), (0.0 if mc else float(U.min()))
        sc = max(abs(L0 - U0), 1e-300)
        eq = np.zeros((1 if mc else 2, s + nz + 1))
        eq[0, :s] = 1
        if not mc:
            eq[1, s:2 * s] = 1
        cost = np.zeros(s + nz + 1)
        cost[-1] = -1
        v, x = _lp(cost, np.hstack([-(L - L0) / sc, (U[:, :nz] - U0) / sc,
                                    np.ones((len(V_), 1))]), (L0 - U0 - Q) / sc, eq)
        best = min(best, v * sc)
        duals.append((tuple(F(float(t)) for t in x[:s]), tuple(F(float(t)) for t in x[s:])))
    return best, (tuple(F(float(x)) for x in cut), tuple(duals))


def mi_best(pts, H, T, rows, split):
    """The least upper bound ``sharp_box_upper`` can give for this split (its docstring,
    float model: per sub-box the ``lam``, ``mu`` minimising the largest vertex value)."""
    ends = (H, H, T, T)
    P, w = pts[:, :2], pts[:, 2]
    s, K = len(P), len(rows)
    best, lams, mus = -math.inf, [], []
    for b in range(16):
        V_ = np.array(list(product(*[((-e, c) if not (b >> k) & 1 else (c, e))
                                     for k, (c, e) in enumerate(zip(split, ends))])))
        d, tau = V_[:, :2], V_[:, 2:4]
        Phi = np.empty((len(V_), s))
        for i in range(s):
            Z = P[i] - d - w[i] * tau
            m = math.hypot(*(P[i] - np.asarray(split[:2]) - w[i] * np.asarray(split[2:])))
            Phi[:, i] = ((Z ** 2).sum(1) + m * m) / (2 * m)
        S = np.array([[r0 + G[0] * x[0] + G[1] * x[1] for r0, G in rows] for x in d])
        P0 = float(Phi.min())
        sc = max(abs(P0), 1e-300)
        eq = np.zeros((1, s + K + 1))
        eq[0, :s] = 1
        cost = np.zeros(s + K + 1)
        cost[-1] = 1
        v, x = _lp(cost, np.hstack([(Phi - P0) / sc, S.reshape(len(V_), K) / sc,
                                    -np.ones((len(V_), 1))]), np.full(len(V_), -P0 / sc), eq,
                  free=K, cap=1e3)   # a sub-box outside a half-plane has no bound below
        best = max(best, v * sc)
        lam = tuple(F(float(t)) for t in x[:s])
        lams.append(lam if sum(lam) > 0 else (F(1),) * s)
        mus.append(tuple(F(float(t)) for t in x[s:]))
    return best, (tuple(F(float(x)) for x in split), tuple(lams), tuple(mus))


# ------------------------------------------------------------------ cone sharp pieces

def _cone_case(seed):
    """A small noisy cone in its frame (any half-angle, long or short, the axis point off
    or on the subset's centre) and a box of any size about its axis."""
    rng = np.random.default_rng(seed)
    s = int(rng.integers(5, 11))
    t = rng.uniform(-3, 3)
    z = rng.uniform(-3, 3, s) * 10 ** rng.uniform(-1, 1)
    phi = rng.uniform(0, 2 * np.pi, s)
    r0 = 10 ** rng.uniform(-1, 1)
    r = r0 + abs(t) * 30 + t * z + rng.normal(0, 10 ** rng.uniform(-5, -1), s) * r0
    xyz = np.round(np.column_stack([r * np.cos(phi), r * np.sin(phi), z]), 8)
    cbar = rng.normal(0, 10 ** rng.uniform(-4, 0), 2) if seed % 2 else np.zeros(2)
    h, T, dt = (10 ** rng.uniform(-6, -0.5) for _ in range(3))
    t0 = t + rng.normal(0, dt)
    return rng, xyz, cbar, h, T, t0 - dt * rng.uniform(0, 1), t0 + dt * rng.uniform(0, 1)


def _cuts(rng, lo, hi):
    """The box's centre (the claimed cone), a random inner point, a vertex, and a point far
    beyond the box (clipped by the verifier)."""
    return [[0.0, 0.0, 0.0, 0.0, (lo[4] + hi[4]) / 2],
            [a + (b - a) * rng.random() for a, b in zip(lo, hi)],
            [b if rng.random() < 0.5 else a for a, b in zip(lo, hi)],
            list(rng.normal(0, 1, len(lo)) * 1e3)]


@pytest.mark.parametrize("seed", [0, 1, 3, 5, 9, 11])
def test_cone_best_sharp_weights_never_pass_above_the_sampled_width(seed):
    rng, xyz, cbar, h, T, t_lo, t_hi = _cone_case(seed)
    lo, hi = [-h, -h, -T, -T, t_lo], [h, h, T, T, t_hi]
    truth = box_min(lambda X: cone_widths(xyz, cbar, X), lo, hi, rng)
    pts, cb = exact3(xyz), (F(cbar[0]), F(cbar[1]))
    tol = 1e-9 * truth + 1e-13 * float(np.abs(xyz).max())
    tight = 0.0
    for cut in _cuts(rng, lo, hi):
        V, pairs = cone_best(xyz, cbar, h, T, t_lo, t_hi, cut)
        assert V <= truth + tol, (cut, V, truth)    # the lemma itself, in floats
        args = (pts, cb, F(h), F(T), F(t_lo), F(t_hi), [F(c) for c in cut], pairs)
        if V > 0 and sharp_holds(*args, F(V * (1 - 1e-6))):
            assert V * (1 - 1e-6) <= truth + tol
            tight = max(tight, V * (1 - 1e-6) / truth)
        assert not sharp_holds(*args, F(truth + 2 * tol))
    # the adversary has power: on every case here a cut passes above half the truth (0.55
    # on seed 1's box of 0.2 in offset, 0.9999+ on seeds 0, 9 and 11)
    assert tight > 0.5, tight


def test_cone_sharp_passes_only_for_a_target_the_box_has():
    # a target above the sampled width fails at every cut; the same weights pass below it
    # (seed 3: a box of 1e-4 about a sharp optimum)
    rng, xyz, cbar, h, T, t_lo, t_hi = _cone_case(3)
    lo, hi = [-h, -h, -T, -T, t_lo], [h, h, T, T, t_hi]
    truth = box_min(lambda X: cone_widths(xyz, cbar, X), lo, hi, rng)
    pts, cb = exact3(xyz), (F(cbar[0]), F(cbar[1]))
    V, pairs = cone_best(xyz, cbar, h, T, t_lo, t_hi, [0, 0, 0, 0, (t_lo + t_hi) / 2])
    args = (pts, cb, F(h), F(T), F(t_lo), F(t_hi), [F(0)] * 4 + [F((t_lo + t_hi) / 2)],
            pairs)
    assert sharp_holds(*args, F(0)) and sharp_holds(*args, F(V * (1 - 1e-6)))
    for V2 in (truth * (1 + 1e-7), 2 * truth, MAX):
        assert not sharp_holds(*args, F(V2))


# ------------------------------------------------------------------ cylinder MZ / MC sharp

def _ring(rng, s):
    """``s`` points within a random relative form of a random radius ``R`` about ``z``,
    over a random length: ``(R, points)``."""
    R = 10 ** rng.uniform(-1, 1)
    z = rng.uniform(-1, 1, s) * R * 10 ** rng.uniform(-1, 1)
    phi = rng.uniform(0, 2 * np.pi, s)
    r = R * (1 + rng.normal(0, 10 ** rng.uniform(-6, -1), s))
    pts = np.round(np.column_stack([r * np.cos(phi), r * np.sin(phi), z]), 9)
    return R, pts


def _cylinder_case(seed):
    """A small noisy cylinder (or bore) in the frame of an axis near ``z``, sometimes with a
    point near the axis (small ``m``), and a box of any size."""
    rng = np.random.default_rng(seed)
    s = int(rng.integers(5, 11))
    R, pts = _ring(rng, s)
    if seed % 3 == 2:
        pts[0, :2] *= 10 ** rng.uniform(-6, -1)
    return rng, pts, R * 10 ** rng.uniform(-7, -0.5), 10 ** rng.uniform(-7, -0.9)


@pytest.mark.parametrize("seed, mc", [(0, False), (1, False), (2, False), (4, False),
                                      (3, True), (5, True), (8, True)])
def test_cylinder_best_sharp_duals_stay_below_the_sampled_truth(seed, mc):
    rng, pts, h, T = _cylinder_case(seed)
    hw = [h, h, T, T]
    truth = box_min(lambda X: (lambda r: r.max(1) - (0.0 if mc else r.min(1)))(
        axis_distances(pts, X)), [-x for x in hw], hw, rng)
    ex = exact3(pts)
    P, ell, ups = _linear_model(ex, F(0), F(0))
    tol = 1e-9 * truth + 1e-13 * float(np.abs(pts).max())
    tight = -math.inf
    for cut in ([0.0] * 4, [x * rng.uniform(-1, 1) for x in hw],
                [x * rng.choice([-1, 1]) for x in hw], list(rng.normal(0, 1e3, 4))):
        best, sharp = cylinder_best(pts, h, T, cut, mc)
        assert best <= truth + tol, (cut, best, truth)
        got = sharp_lower(ell, ups, P, F(h), F(T), sharp, mc)
        assert got is not None and float(got) <= truth + tol, (cut, got, truth)
        assert abs(float(got) - best) <= 1e-6 * truth + tol     # the float model is the code's
        tight = max(tight, float(got) / truth)
    assert tight > 0.5, tight


# ------------------------------------------------------------------ cylinder MI sharp

def _mi_case(seed):
    """A small noisy bore about ``z`` in its frame, a box, and the region's 16 half-planes
    ``g_k . delta <= b_k`` (cutting the box on most seeds, absent on the others)."""
    rng = np.random.default_rng(seed)
    s = int(rng.integers(4, 11))
    R, pts = _ring(rng, s)
    H, T = R * 10 ** rng.uniform(-7, -0.5), 10 ** rng.uniform(-7, -0.9)
    ang = 2 * np.pi * np.arange(16) / 16
    G = np.column_stack([np.cos(ang), np.sin(ang)])
    b = H * rng.uniform(0.2, 3, 16) if seed % 4 else np.full(16, 1e300)
    return rng, pts, H, T, G, b


@pytest.mark.parametrize("seed", [0, 1, 2, 3, 5, 6])
def test_mi_best_sharp_weights_stay_above_the_sampled_least_distance(seed):
    rng, pts, H, T, G, b = _mi_case(seed)
    hw = [H, H, T, T]
    rows = [(F(float(bk)), (F(float(-gx)), F(float(-gy)))) for bk, (gx, gy) in zip(b, G)
            if bk < 1e300]
    rows_f = [(float(r0), (float(g[0]), float(g[1]))) for r0, g in rows]

    def neg_least(X):   # the largest least distance over the feasible part of the box
        feas = (X[:, :2] @ G.T <= b[None, :]).all(1)
        return np.where(feas, -axis_distances(pts, X).min(1), 1e300)
    truth = -box_min(neg_least, [-x for x in hw], hw, rng)
    assert truth > 0
    ex = [((F(float(p[0])), F(float(p[1]))), F(float(p[2]))) for p in pts]
    tol = 1e-9 * truth + 1e-13 * float(np.abs(pts).max())
    loose = math.inf
    for split in ([0.0] * 4, [x * rng.uniform(-1, 1) for x in hw],
                  [x * rng.choice([-1, 1]) for x in hw]):
        best, sharp = mi_best(pts, H, T, rows_f, split)
        assert best >= truth - tol, (split, best, truth)
        got = sharp_box_upper(ex, F(H), F(T), rows, sharp)
        assert got is not None and float(got) >= truth - tol, (split, got, truth)
        loose = min(loose, float(got) / truth)
    # beyond the box the split gives no bound (the sub-boxes would not cover the box)
    assert sharp_box_upper(ex, F(H), F(T), rows, (tuple(F(2 * x) for x in hw),)
                           + sharp[1:]) is None
    assert loose < 1.01, loose   # the adversary has power: within 1 % of the truth


# ------------------------------------------------------------------ whole cylinder certificates

def _frame_subset(ps, c, C, mc):
    """An LP cell's subset in its frame about ``C`` relative to its ``center`` (floats), its
    tilt bound ``T`` and box ``h``, and the cell read by the verifier's reader."""
    from reference.verifier.cylinder import read_cell
    rc = read_cell(c[:7] + [{**c[7], "sharp": c[7]["sharp"]}], len(ps.values), mc)
    pts, sin_hi, omc_hi = cell_coordinates(ps, rc, C)
    (cx, cy), h = rc[7][0], rc[7][1]
    A3 = np.array([[float(x - cx), float(y - cy), float(w)] for x, y, w in pts])
    return A3, float(_tilt_bound(sin_hi, omc_hi)), float(h), rc, (pts, sin_hi, omc_hi)


def _resharpen(doc, ps, mc):
    """Every sharp part of an MZ / MC certificate replaced by the adversary's: the best
    duals (:func:`cylinder_best`) at the better of two cuts (the box's centre, the sampled
    least point of the box)."""
    from reference.verifier.cylinder import _read_axis
    C, _ = _read_axis(doc["claim"], ps)
    rng = np.random.default_rng(0)
    n = 0
    for c in doc["witness"]["cells"]:
        if len(c) != 8 or "sharp" not in c[7]:
            continue
        A3, T, h, _, _ = _frame_subset(ps, c, C, mc)
        hw = np.array([h, h, T, T])
        X = rng.uniform(-1, 1, (400, 4)) * hw
        r = axis_distances(A3, X)
        far = X[int(np.argmin(r.max(1) - (0.0 if mc else r.min(1))))]
        got = max((cylinder_best(A3, h, T, list(cut), mc) for cut in (np.zeros(4), far)),
                  key=lambda t: t[0])
        c[7]["sharp"] = {"split": [float(x) for x in got[1][0]],
                         "duals": [[[float(x) for x in y], [float(x) for x in z]]
                                   for y, z in got[1][1]]}
        n += 1
    return n


@pytest.fixture(scope="module")
def mz_case():
    from test_cylinder_zone import synthetic
    P, _, _ = synthetic(3, n=60)
    ps = reference.PointSet(P)
    res = reference.minimum_zone_cylinder(ps, max_cells=400)
    assert res.verdict is Verdict.CERTIFIED, res.verification.reason
    return ps, json.loads(res.certificate.to_json()), res.verification


def _doc(base):
    return json.loads(json.dumps(base))


def _quiet_verify(doc, ps):
    """``verify`` with every warning an error."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        return verify(doc, ps)


def test_mz_certificates_tampered_or_suboptimal_are_never_certified(mz_case):
    ps, base, v0 = mz_case
    W = v0.upper_bound                      # an achieved zone: the minimum is at most this
    cl = base["claim"]
    ri, ro = F(cl["r_inner"]), F(cl["r_outer"])
    forged = []
    d = _doc(base)
    d["claim"]["r_outer"] = str(ro - (ro - ri) * F(1, 10 ** 9))        # narrowed 1e-9
    forged.append(("narrowed", d))
    d = _doc(base)
    d["claim"]["r_inner"] = str(ri + (ro - ri) * F(1, 10 ** 9))
    forged.append(("narrowed inside", d))
    d = _doc(base)
    d["claim"]["point"] = [str(F(x) + ro * F(1, 10 ** 9)) for x in cl["point"]]
    forged.append(("axis point moved", d))
    d = _doc(base)
    d["claim"]["direction"] = [str(F(x) * (1 + F(k, 10 ** 9))) for k, x in
                               enumerate(cl["direction"])]
    forged.append(("direction turned", d))
    wide = ro + F(1000 * v0.slack)                                       # valid, suboptimal
    d = _doc(base)
    d["claim"]["r_outer"] = str(wide)
    forged.append(("suboptimal", d))
    d = _doc(d)
    assert _resharpen(d, ps, False) >= 1
    forged.append(("suboptimal, adversary's sharp parts", d))
    for what, doc in forged:
        v = _quiet_verify(doc, ps)
        assert v.verdict is not Verdict.CERTIFIED, (what, v.reason)
        assert v.lower_bound is None or v.lower_bound <= W, (what, v.lower_bound, W)
    # the adversary's sharp parts on the honest claim: certified or not, never above W
    d = _doc(base)
    _resharpen(d, ps, False)
    v = _quiet_verify(d, ps)
    assert v.lower_bound <= W


def test_mc_certificates_tampered_or_suboptimal_are_never_certified(mz_case):
    ps = mz_case[0]
    res = reference.minimum_circumscribed_cylinder(ps, max_cells=400)
    assert res.verdict is Verdict.CERTIFIED, res.verification.reason
    base, v0 = json.loads(res.certificate.to_json()), res.verification
    R0 = v0.upper_bound                     # an achieved cylinder: the minimum is at most this
    R = F(base["claim"]["radius"])
    narrowed, moved, wide = _doc(base), _doc(base), _doc(base)
    narrowed["claim"]["radius"] = str(R * (1 - F(1, 10 ** 9)))
    moved["claim"]["point"] = [str(F(x) + R * F(1, 10 ** 9)) for x in base["claim"]["point"]]
    wide["claim"]["radius"] = str(R + F(1000 * v0.slack))
    assert _resharpen(wide, ps, True) >= 1
    assert _quiet_verify(narrowed, ps).verdict is Verdict.REFUTED
    for what, doc in (("moved", moved), ("suboptimal, adversary's sharp parts", wide)):
        v = _quiet_verify(doc, ps)
        assert v.verdict is not Verdict.CERTIFIED, (what, v.reason)
        assert v.lower_bound is None or v.lower_bound <= R0, (what, v.lower_bound, R0)


def _resharpen_mi(doc, ps):
    """Every MI sharp part replaced by the adversary's (:func:`mi_best`, with the region the
    verifier computes for the cell), at the better of the box's centre and its sampled
    largest least distance."""
    from reference.exact.numbers import float_up
    from reference.verifier.cylinder import _read_axis, read_cell
    from reference.verifier.cylinder_cells import householder_frame, stereo_direction
    from reference.verifier.cylinder_mi import _region_and_points, data_frame, G_DIRS
    from reference.verifier.cylinder_mi_lp import read_mi_lp
    C, _ = _read_axis(doc["claim"], ps)
    D, base, rho = data_frame(ps, C)
    rng = np.random.default_rng(1)
    n = 0
    for c in doc["witness"]["cells"]:
        if len(c) != 8 or "sharp" not in c[7]:
            continue
        rc = read_cell(c[:7], len(ps.values))
        (cx, cy), H = read_mi_lp(c[7], len(rc[6]))[:2]
        pts, sin_hi, omc_hi = cell_coordinates(ps, rc, C)
        T = float_up(sin_hi / (1 - omc_hi))
        e1, e2 = householder_frame(stereo_direction(rc[4], rc[5]))
        b = _region_and_points(D, base, e1, e2, float_up(rho * F(T)),
                               [(x, y) for x, y, _ in pts])[0]
        rows = [(F(bk) - F(gx) * cx - F(gy) * cy, (-F(gx), -F(gy)))
                for (gx, gy), bk in zip(G_DIRS.tolist(), b.tolist())]
        rows_f = [(float(r0), (float(g[0]), float(g[1]))) for r0, g in rows]
        A3 = np.array([[float(x - cx), float(y - cy), float(w)] for x, y, w in pts])
        hw = np.array([float(H)] * 2 + [T] * 2)
        X = rng.uniform(-1, 1, (400, 4)) * hw
        top = X[int(np.argmax(axis_distances(A3, X).min(1)))]
        got = min((mi_best(A3, float(H), T, rows_f, list(sp)) for sp in (np.zeros(4), top)),
                  key=lambda t: t[0])
        sp, lams, mus = got[1]
        c[7]["sharp"] = {"split": [float(x) for x in sp],
                         "weights": [[float(x) for x in lam] for lam in lams],
                         "region": [[float(x) for x in mu] for mu in mus]}
        n += 1
    return n


@pytest.fixture(scope="module")
def mi_case(mz_case):
    ps = mz_case[0]
    res = reference.maximum_inscribed_cylinder(ps, max_cells=400)
    assert res.verdict is Verdict.CERTIFIED, res.verification.reason
    return ps, json.loads(res.certificate.to_json()), res.verification


def test_mi_certificates_suboptimal_or_with_the_adversary_s_sharp_parts(mi_case):
    ps, base, v0 = mi_case
    r0 = v0.lower_bound                     # an achieved empty cylinder: the maximum is at least
    honest = _doc(base)
    assert _resharpen_mi(honest, ps) >= 1
    v = _quiet_verify(honest, ps)
    assert v.upper_bound >= r0, (v.upper_bound, r0)
    turned = _doc(base)                     # a valid claim about a turned axis: suboptimal
    turned["claim"]["direction"] = [str(F(x) * (1 + F(k, 10 ** 7))) for k, x in
                                    enumerate(base["claim"]["direction"])]
    turned["claim"]["radius"] = "0"
    v = _quiet_verify(turned, ps)
    if v.verdict is not Verdict.REFUTED:    # (the contacts may change with the axis)
        assert v.verdict is not Verdict.CERTIFIED, v.reason
    wider = _doc(base)                      # a claimed radius 1e-9 above the least distance
    wider["claim"]["radius"] = str(F(base["claim"]["radius"]) * (1 + F(1, 10 ** 9)))
    assert _quiet_verify(wider, ps).verdict is Verdict.REFUTED


@pytest.mark.parametrize("scale", [F(1, 2), F(0)])
def test_a_suboptimal_mi_radius_is_not_certified(mi_case, scale):
    # finding 1 (a strict xfail first): a valid claim of a smaller radius, even 0, came back
    # certified (the bracket's lower end was the proved least distance); fixed in 3f6f92d
    ps, base, v0 = mi_case
    small = _doc(base)
    small["claim"]["radius"] = str(F(base["claim"]["radius"]) * scale)
    assert _quiet_verify(small, ps).verdict is not Verdict.CERTIFIED


# ------------------------------------------------------------------ a cone cell at the optimum

@pytest.fixture(scope="module")
def cone_cell():
    """The level-18 cell whose corner is the constructed cone's axis (``e_z``, 30 degrees,
    width ``W``, an achieved zone: the minimum is at most ``W``), with tilt pieces."""
    from test_cone_mz import _cell_data, two_cones, widths
    P = two_cones(w=1e-3, seed=1)
    W = widths(P, np.array([0.0, 0.0, 1.0]), np.zeros(3), math.radians(30))
    ps, C, Cf, sub, lb, rc, _ = _cell_data(P, 2, 18, 131071, 131072, 1.5 * W)
    assert {p[0] for p in rc[8]} == {"tilt"}
    return P, ps, C, rc, W


def _sharpened(ps, C, rc, near):
    """The cell as certificate values, the pieces whose ``t'`` interval meets ``near`` made
    sharp by the adversary (the best weights at the better of two cuts: the claimed cone's
    ``t'`` at ``delta = tau = 0``, and the sampled thinnest cone of the piece's box)."""
    from reference.verifier.cone_lp import tilt_of
    xyz, sin_hi, omc = cell_coordinates(ps, rc[:7], C)
    T = float(tilt_of(sin_hi, omc))
    xf = np.array([[float(v) for v in p] for p in xyz])
    rng = np.random.default_rng(2)
    cell = list(rc[:4]) + [float(rc[4]), float(rc[5]), list(rc[6]), [float(b) for b in rc[7]]]
    pieces, n = [], 0
    for t_lo, t_hi, p in zip(rc[7], rc[7][1:], rc[8]):
        d = {"center": [float(x) for x in p[1]], "h": float(p[2]),
             "duals": [[[float(x) for x in y], [float(x) for x in z]] for y, z in p[3]]}
        lo, hi = float(t_lo), float(t_hi)
        if hi >= near[0] and lo <= near[1]:
            h, cb = float(p[2]), [float(x) for x in p[1]]
            box = np.array([h, h, T, T])
            X = np.column_stack([rng.uniform(-1, 1, (300, 4)) * box,
                                 rng.uniform(lo, hi, 300)])
            thin = X[int(np.argmin(cone_widths(xf, cb, X)))]
            V, pairs, cut = max((cone_best(xf, cb, h, T, lo, hi, list(c)) + (list(c),)
                                 for c in ([0, 0, 0, 0, (lo + hi) / 2], thin)),
                                key=lambda t: t[0])
            d.update(cut=[float(c) for c in cut],
                     sharp=[[[float(x) for x in y], [float(x) for x in z]] for y, z in pairs])
            n += 1
        pieces.append(d)
    assert n >= 1
    return cell + [pieces]


def test_a_cone_cell_with_the_adversary_s_sharp_pieces_never_passes_the_achieved_width(
        cone_cell):
    P, ps, C, rc, W = cone_cell
    t = math.tan(math.radians(30))
    cell = vc.read_cone_cell(_sharpened(ps, C, rc, (t - 1e-6, t + 1e-6)), ps.n)
    assert any(p[0] == "sharp" for p in cell[8])
    bounds = []
    for V in (1.5 * W, W * (1 + 1e-6), W * (1 - 1e-6)):   # suboptimal claims' targets, honest
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            lb = vc.cone_cell_lower(ps, cell, C, V)
        assert lb <= W, (V, lb, W)
        bounds.append(lb)
    # the adversary has power: at the honest target a sharp piece passes its vertex test
    from reference.verifier.cone_lp import tilt_of
    xyz, sin_hi, omc = cell_coordinates(ps, rc[:7], C)
    V = F(W * (1 - 1e-6))
    assert any(vc.sharp_piece_bound(xyz, p, lo, hi, tilt_of(sin_hi, omc), V) == V
               for lo, hi, p in zip(cell[7], cell[7][1:], cell[8]) if p[0] == "sharp")


# ------------------------------------------------------------------ hostile values

NAN, INF = float("nan"), float("inf")
HOSTILE = [NAN, INF, -INF, MAX, -MAX, 5e-324, -5e-324, -0.0, 1e-320, "1e400", "-1/3",
           2 ** 1100, True, None, "x", [], {}]


def _leaves(obj, path=()):
    """Paths of the numbers, and of the innermost lists, in a JSON value."""
    if isinstance(obj, list):
        out = [("list", path)] if obj and not isinstance(obj[0], list) else []
        for k, v in enumerate(obj):
            out += _leaves(v, path + (k,))
        return out
    return [("leaf", path)] if isinstance(obj, (int, float)) else []


def _set(obj, path, value):
    for k in path[:-1]:
        obj = obj[k]
    obj[path[-1]] = value


def _hostile_parts(part, keys, rng):
    """Forgeries of a sharp part (a mapping): in each of ``keys``, a random number made
    each hostile value, a random innermost list made all of one hostile value or shortened,
    every weight on one point at the float limits; the key not a list; the part not a
    mapping."""
    out = [[], "sharp", None]
    for key in keys:
        paths = _leaves(part[key])
        lists = [p for kind, p in paths if kind == "list"]
        nums = [p for kind, p in paths if kind == "leaf"]
        for x in HOSTILE:
            for where, whole in ((nums[int(rng.integers(len(nums)))], False),
                                 (lists[int(rng.integers(len(lists)))], True)):
                v = json.loads(json.dumps(part[key]))
                value = x
                if whole:   # a whole innermost list
                    inner = v
                    for k in where:
                        inner = inner[k]
                    value = [x] * len(inner)
                if where:
                    _set(v, where, value)
                else:
                    v = value
                out.append({**part, key: v})
        v = json.loads(json.dumps(part[key]))
        if lists[0]:
            _set(v, lists[0], [])
        else:
            v = v[:-1]
        out.append({**part, key: v})
        out.append({**part, key: "0" * len(part[key])})
        for big in (MAX, 5e-324):   # every weight of each list on its first point
            v = json.loads(json.dumps(part[key]))
            for p_ in lists:
                inner = v
                for k in p_:
                    inner = inner[k]
                inner[:] = [big] + [0.0] * (len(inner) - 1)
            out.append({**part, key: v})
    return out


def _check_quietly(fn):
    """``fn()`` with warnings as errors: its value, or None for a CertificateFormatError."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            return fn()
        except CertificateFormatError:
            return None


@pytest.mark.parametrize("mc", [False, True])
def test_hostile_cylinder_sharp_parts_are_refused_or_only_weaken(mz_case, mc):
    from reference.verifier.cylinder import _read_axis, lp_lower, read_cell
    ps = mz_case[0]
    if mc:
        res = reference.minimum_circumscribed_cylinder(ps, max_cells=400)
        base, v0 = json.loads(res.certificate.to_json()), res.verification
    else:
        _, base, v0 = mz_case
    C, _ = _read_axis(base["claim"], ps)
    truth = v0.upper_bound                  # an achieved zone / cylinder
    target = v0.upper_bound - v0.slack
    c = next(c for c in base["witness"]["cells"] if len(c) == 8 and "sharp" in c[7])
    rng = np.random.default_rng(5)
    refused = 0
    forgeries = _hostile_parts(c[7]["sharp"], ("split", "duals"), rng)
    for forged in forgeries:
        cell = c[:7] + [{**c[7], "sharp": forged}]
        got = _check_quietly(lambda: lp_lower(ps, read_cell(cell, ps.n, mc), C, target, mc))
        refused += got is None
        assert got is None or got <= truth, (forged, got, truth)
    assert 10 < refused < len(forgeries) - 10     # both kinds, refused and bounded
    # through verify: every sharp part forged at once, the honest claim is never refuted
    for k in (0, 7, 20):
        doc = _doc(base)
        for cc in doc["witness"]["cells"]:
            if len(cc) == 8 and "sharp" in cc[7]:
                cc[7]["sharp"] = _hostile_parts(cc[7]["sharp"], ("split", "duals"),
                                                np.random.default_rng(k))[3 + k]
        v = _check_quietly(lambda: verify(doc, ps))
        assert v is None or (v.verdict is not Verdict.REFUTED and v.lower_bound <= truth), v


def test_hostile_mi_sharp_parts_are_refused_or_only_weaken(mi_case):
    from reference.verifier.cylinder import _read_axis, read_cell
    from reference.verifier.cylinder_mi import data_frame
    from reference.verifier.cylinder_mi_lp import mi_lp_upper, read_mi_lp
    ps, base, v0 = mi_case
    C, _ = _read_axis(base["claim"], ps)
    frame = data_frame(ps, C)
    r0 = v0.lower_bound                     # an achieved empty cylinder
    c = next(c for c in base["witness"]["cells"] if len(c) == 8 and "sharp" in c[7])
    rc = read_cell(c[:7], ps.n)
    rng = np.random.default_rng(6)
    refused = 0
    forgeries = _hostile_parts(c[7]["sharp"], ("split", "weights", "region"), rng)
    for forged in forgeries:
        def upper():
            lp = read_mi_lp({**c[7], "sharp": forged}, len(rc[6]))
            return mi_lp_upper(ps, rc[:7] + (lp,), lp, C, frame, [5000])[0]
        got = _check_quietly(upper)
        refused += got is None
        assert got is None or got >= r0, (forged, got, r0)
    assert 10 < refused < len(forgeries) - 10     # both kinds, refused and bounded


def test_hostile_cone_sharp_pieces_are_refused_or_only_weaken(cone_cell):
    from reference.verifier.cone_lp import tilt_of
    P, ps, C, rc, W = cone_cell
    t = math.tan(math.radians(30))
    cell = _sharpened(ps, C, rc, (t - 1e-9, t + 1e-9))
    k = next(k for k, p in enumerate(cell[8]) if "sharp" in p)
    t_lo, t_hi = cell[7][k], cell[7][k + 1]
    xyz, sin_hi, omc = cell_coordinates(ps, rc[:7], C)
    T = tilt_of(sin_hi, omc)
    piece = cell[8][k]
    h, cb = piece["h"], piece["center"]
    Tf = float(T)
    xf = np.array([[float(v) for v in p] for p in xyz])
    truth = box_min(lambda X: cone_widths(xf, cb, X), [-h, -h, -Tf, -Tf, t_lo],
                    [h, h, Tf, Tf, t_hi], np.random.default_rng(8), samples=600, starts=2)
    rng = np.random.default_rng(7)
    refused = 0
    forgeries = _hostile_parts(piece, ("cut", "sharp"), rng)[3:]
    for forged in forgeries:
        def bound():
            p = vc.read_piece(forged, len(rc[6]))
            if p[0] != "sharp":
                return None
            return vc.sharp_piece_bound(xyz, p, F(t_lo), F(t_hi), T, F(1.5 * W))
        got = _check_quietly(bound)
        refused += got is None
        assert got is None or got <= truth * (1 + 1e-9), (forged, got, truth)
    assert 10 < refused < len(forgeries) - 10     # both kinds, refused and bounded
    # a cell mixing a sharp piece with an LP or ring piece is refused
    for other in ({"center": [0, 0], "h": 1e-3, "y": [1] * len(rc[6]), "z": [1] * len(rc[6])},
                  {"ring": [0, 1, 2, 3]}):
        mixed = cell[:8] + [cell[8][:k] + [other] + cell[8][k + 1:]]
        with pytest.raises(CertificateFormatError):
            vc.read_cone_cell(mixed, ps.n)


# ------------------------------------------------------------------ exact truths at the edge

def _lattice_circle(R=5525):
    """The integer points of the circle ``x^2 + y^2 = R^2`` (5525 = 5^2 13 17: 84 of them)."""
    out = []
    for x in range(-R, R + 1):
        y = math.isqrt(R * R - x * x)
        if y * y == R * R - x * x:
            out += [(x, y)] + ([(x, -y)] if y else [])
    return out


@pytest.mark.parametrize("scale, offset", [(1.0, 0.0), (2.0 ** -40, 0.0), (2.0 ** 40, 0.0),
                                           (1.0, 2.0 ** 30)])
def test_exact_cylinders_bound_the_exact_truth_exactly(scale, offset):
    # integer points exactly on a cylinder about z (radius R): the zone width about z is
    # exactly 0, the largest and the least distance exactly R; the box holds that axis, so
    # an MZ bound above 0, an MC bound above R or an MI bound below R is false, whatever
    # the rounding (the float parts of the sharp code: outward, checked here exactly)
    rng = np.random.default_rng(11)
    circ = _lattice_circle()
    R = 5525
    pick = [circ[k] for k in rng.choice(len(circ), 9, replace=False)]
    z = rng.integers(-3 * R, 3 * R, 9)
    pts = np.array([[x, y, w] for (x, y), w in zip(pick, z)], float) * scale
    ex = [(F(x) + F(offset), F(y) + F(offset), F(w)) for x, y, w in pts]
    P, ell, ups = _linear_model(ex, F(offset), F(offset))
    Rs = F(R) * F(scale)
    for h, T in ((1e-9 * R * scale, 1e-9), (1e-3 * R * scale, 1e-4)):
        for cut in ([0.0] * 4, [h / 3, -h / 5, T / 7, -T / 2]):
            for mc in (False, True):
                best, sharp = cylinder_best(pts, h, T, cut, mc)
                got = sharp_lower(ell, ups, P, F(h), F(T), sharp, mc)
                assert got is not None and got <= (Rs if mc else 0), (mc, h, T, got, best)
            mi = [((p[0] - F(offset), p[1] - F(offset)), p[2]) for p in ex]
            up = sharp_box_upper(mi, F(h), F(T), [], mi_best(pts, h, T, [], cut)[1])
            assert up is not None and up >= Rs, (h, T, up)
    # the adversary has power: on the larger box too it is within 1e-6 of the exact values
    assert got > Rs * (1 - F(1, 10 ** 6)) and up < Rs * (1 + F(1, 10 ** 6))


def test_an_exact_cone_of_zero_width_passes_no_positive_target():
    # rational points exactly on the cone rho = 3 + z / 2 (rings of the lattice circle,
    # scaled): the width about it is 0, so no sharp piece whose box holds it may pass any
    # V > 0, here the least positive float, with the adversary's weights at four cuts
    circ = _lattice_circle()
    rng = np.random.default_rng(12)
    R, t = 5525, F(1, 2)
    pts = []
    for z in (-2, 0, 1, 3):
        rho = 3 + t * z
        for k in rng.choice(len(circ), 3, replace=False):
            x, y = circ[k]
            pts.append((F(x) * rho / R, F(y) * rho / R, F(z)))
    xf = np.array([[float(v) for v in p] for p in pts])
    assert float(cone_widths(xf, (0, 0), [0, 0, 0, 0, 0.5])[0]) < 1e-14
    tiny = F(5e-324)
    for h, T, dt in ((1e-12, 1e-12, 1e-12), (1e-6, 1e-6, 1e-6), (1e-2, 1e-3, 1e-2)):
        lo, hi = [-h, -h, -T, -T, 0.5 - dt], [h, h, T, T, 0.5 + dt]
        for cut in _cuts(np.random.default_rng(13), lo, hi):
            V, pairs = cone_best(xf, (0, 0), h, T, lo[4], hi[4], cut)
            assert V < 1e-12
            assert not sharp_holds(pts, (F(0), F(0)), F(h), F(T), F(lo[4]), F(hi[4]),
                                   [F(c) for c in cut], pairs, tiny)


def _coarse_cone_certificate(P, sharp, level=8):
    """A cone.MZ certificate of the solver's claim whose cells cover the directions with
    few squares: the two other faces whole, on the axis' face the siblings of the path of
    squares down to ``level`` (one LP piece each) and the ``level`` square holding the
    axis direction, expanded at it, with a tilt piece and the piece ``sharp(s)`` about the
    claimed ``t'``.  Every verifier step of a sharp piece runs, in about a second."""
    from reference.solvers.cone._zone import exact_zone, slp
    ps = reference.validate_points(P, dim=3)
    ls = reference.least_squares_cone(ps)
    o, a, psi = slp(ps.values, np.array(ls.axis_point), np.array(ls.axis_direction),
                    ls.half_angle)
    claim, top, bot, C = exact_zone(ps, o, a, psi)
    sub = sorted(set(range(0, ps.n, 4)) | set(top) | set(bot))[:12]
    s = len(sub)
    f = int(np.argmax(np.abs(a)))
    st = [float(a[k] / a[f]) for k in range(3) if k != f]
    u = a if a[2] >= 0 else -a
    X, Y = float(u[0] / (1 + u[2])), float(u[1] / (1 + u[2]))
    tan = math.tan(psi) * (1 if a @ u > 0 else -1)
    lp = {"center": [0.0, 0.0], "h": 1.0, "y": [1.0] * s, "z": [1.0] * s}
    cells = [[g, 0, 0, 0, 0.0, 0.0, sub, [-1.0, 1.0], [lp]] for g in range(3) if g != f]
    for k in range(1, level + 1):
        side = 2.0 / (1 << k)
        here = [int((x + 1) / side) for x in st]
        for di in range(2):
            for dj in range(2):
                i, j = 2 * (here[0] >> 1) + di, 2 * (here[1] >> 1) + dj
                if [i, j] != here:
                    cells.append([f, k, i, j, 0.0, 0.0, sub, [-1.0, 1.0], [lp]])
    tilt = {"center": [0.0, 0.0], "h": 1e-2, "duals": [[[1.0] * s, [1.0] * s]] * 5}
    lo, hi = sorted([0.0, tan - 1e-3])[0], tan + 1e-3
    breaks, pieces = ([min(lo, -1e-3), tan - 1e-3, tan + 1e-3, max(hi, 1e-3) + 1],
                      [tilt, sharp(s, tan), tilt])
    cells.append([f, level, *here, X, Y, sub, breaks, pieces])
    doc = {"schema": "tolerance.certificate/1", "kind": "cone.MZ", "n_points": ps.n,
           "points_sha256": ps.sha256(),
           "claim": {k: ([str(F(x)) for x in val] if isinstance(val, list) else
                         (str(F(val)) if isinstance(val, float) else val))
                     for k, val in claim.items()},
           "witness": {"contacts_outer": top, "contacts_inner": bot, "cells": cells}}
    return ps, doc


def test_whole_cone_certificates_with_sharp_pieces_verify_quietly(monkeypatch):
    import reference.verifier.cone_sharp as cs
    from test_cone_mz import two_cones
    P = two_cones(w=1e-3, n_ring=5, rings=3, interior=4, seed=3)
    calls = []
    holds = cs.sharp_holds
    monkeypatch.setattr(cs, "sharp_holds", lambda *a, **k: calls.append(1) or holds(*a, **k))

    def piece(y, z, cut, h=1e-2):
        return lambda s, tan: {"center": [0.0, 0.0], "h": h,
                               "duals": [[[1.0] * s, [1.0] * s]] * 5,
                               "cut": [tan if c == "t" else c for c in cut],
                               "sharp": [[[y] * s, [z] * s]] * 32}
    for sharp, ok in ((piece(1.0, 1.0, [0.0] * 4 + ["t"]), True),
                      (piece(MAX, 5e-324, [MAX, -MAX, MAX, -MAX, MAX]), True),
                      (piece(5e-324, MAX, [5e-324] * 5, h=5e-324), True),
                      (piece(1.0, 1.0, [NAN] * 5), False),
                      (piece(-1.0, 1.0, [0.0] * 5), False)):
        ps, doc = _coarse_cone_certificate(P, sharp)
        v = _check_quietly(lambda: verify(doc, ps))
        if not ok:
            assert v is None       # a CertificateFormatError, nothing else
            continue
        assert v.verdict is Verdict.UNDECIDED, v.reason
        assert 0 <= v.lower_bound <= v.upper_bound
    assert len(calls) >= 2        # the sharp vertex test ran inside verify
