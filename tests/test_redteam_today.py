"""Red team of the trusted base's changes of 2026-12-18 (from commit b1e43c6).

Targets and the independent truth each attack is checked against:

* ``reference/exact/interval.py`` (outward rounding by ``y +- max(|y| 2^-52, 2^-1074)``
  on arrays above ``_SMALL`` elements, one ``nextafter`` step below): chained operations
  with cancellation on hostile floats (zeros of both signs, subnormals, the largest floats,
  overflowing products) must enclose the exact ``Fraction`` value of the chain at every
  step, on the arithmetic path and on the ``nextafter`` path;
* ``reference/verifier/cylinder_cells.py`` (``integer_frame``): the same rationals as
  ``stereo_direction`` / ``householder_frame`` for hostile ``X, Y`` (huge and tiny
  denominators, zero, signs);
* ``reference/verifier/cone_lp.py`` (tilt pieces): (a) each linear model against the exact
  geometry (``l_i <= k_i <= u_i + |delta + w_i tau|^2 / (2 m_i)`` at random cones); (b) the
  far-offset exclusion attacked directly: Nelder-Mead minimises the width over the cones of
  the piece with ``|delta|_inf >= H`` (every such width must exceed ``V``); (c) each tilt
  piece of a real cell below the Nelder-Mead minimum of the width over the cones of the
  piece (direction in the cell's square, ``t'`` in the piece, any axis point: achieved
  widths, so upper estimates of the piece's minimum); (d) hostile piece values (subnormal
  ``h``, centres and weights near the float limit, breaks at ``+-1e308``) give
  ``CertificateFormatError`` or a bound below that minimum, never another exception;
* ``reference/verifier/cylinder_mi_lp.py`` (region multipliers, the stated tilt): forged
  multipliers and tilts on a real LP cell never give an upper bound below an explicit empty
  cylinder whose axis meets the hull.

No false bound was found by these attacks (the longer searches are reported in
``/tmp/h3/REDTEAM_FINDINGS.md``); every test here would fail on a false bound.  Found while
writing this file: a numpy overflow RuntimeWarning escaping ``verify()`` for cone breaks near
the largest float (``cone_cells.tail_bound``; pinned as a strict xfail, fixed in 33e363b,
now the regression ``test_breaks_at_the_float_limit_are_a_weak_bound_not_a_warning``).
"""

from __future__ import annotations

from fractions import Fraction as F
import math
import sys

import numpy as np
import pytest
from scipy.optimize import minimize

import reference
from reference.exact import interval
from reference.exact.interval import Interval
from reference.exact.numbers import sqrt_bounds
from reference.solvers.cone._cells import float_frame
from reference.verifier import cone_cells as vc, cone_lp
from reference.verifier.cylinder_cells import (cell_coordinates, householder_frame,
                                               integer_frame, stereo_direction)
from test_cone_mz import _cell_data, two_cones, widths

MAX = sys.float_info.max


# ------------------------------------------------------------------ intervals

def _hostile_floats(rng, n):
    special = np.array([0.0, -0.0, 5e-324, -5e-324, 2.0 ** -1022, -(2.0 ** -1022),
                        2.0 ** -1022 - 5e-324, 1e-310, 1.0, -1.0, 1 + 2.0 ** -52,
                        1 - 2.0 ** -53, MAX, -MAX, 2.0 ** 1023, 1.7e308, 2.0 ** 512,
                        2.0 ** -537, 1 / 3, 0.1, 3.0])
    e = rng.integers(-1074, 1024, n)
    with np.errstate(over="ignore"):
        wide = np.ldexp(rng.uniform(1, 2, n) * rng.choice([-1.0, 1.0], n), e)
    pick = rng.integers(0, 3, n)
    out = np.where(pick == 0, rng.choice(special, n), np.where(pick == 1, wide,
                                                               rng.normal(size=n)))
    return np.where(np.isfinite(out), out, 1.0)


def _encloses(iv: Interval, exact) -> list[int]:
    """Indices where ``iv`` does not enclose ``exact`` (a list of Fractions or None)."""
    bad = []
    for k, z in enumerate(exact):
        lo, hi = float(iv.lo[k]), float(iv.hi[k])
        if math.isnan(lo) or math.isnan(hi) or lo == math.inf or hi == -math.inf:
            bad.append(k)
        elif z is not None and ((lo != -math.inf and F(lo) > z)
                                or (hi != math.inf and F(hi) < z)):
            bad.append(k)
    return bad


@pytest.mark.parametrize("path", ["arithmetic", "nextafter"])
def test_chained_interval_operations_enclose_the_exact_chain(path, monkeypatch):
    # ((a + b) - a) * c, then / d, then the square and sqrt of |.|: cancellation (a huge, b
    # tiny), overflow of the product, subnormal quotients; the exact value is carried in
    # Fractions step by step (None once it leaves the float range: then only "not NaN")
    monkeypatch.setattr(interval, "_SMALL", -1 if path == "arithmetic" else 1 << 62)
    rng = np.random.default_rng(7)
    n = 500
    a, b, c, d = (_hostile_floats(rng, n) for _ in range(4))
    A, B, Cc, D = (Interval(x) for x in (a, b, c, d))
    ex = [F(x) for x in a], [F(x) for x in b], [F(x) for x in c], [F(x) for x in d]
    s = (A + B) - A
    zs = [(p + q) - p for p, q in zip(ex[0], ex[1])]
    assert _encloses(s, zs) == []
    m = s * Cc
    zm = [z * r for z, r in zip(zs, ex[2])]
    assert _encloses(m, zm) == []
    q = m / D
    zq = [z / r if r != 0 else None for z, r in zip(zm, ex[3])]
    assert _encloses(q, zq) == []
    sq = q.square()
    assert _encloses(sq, [None if z is None else z * z for z in zq]) == []
    assert np.all(sq.lo >= 0)
    r = (A.square() + B.square()).sqrt()
    for k in range(n):
        x2 = ex[0][k] ** 2 + ex[1][k] ** 2
        lo, hi = float(r.lo[k]), float(r.hi[k])
        assert lo >= 0 and not math.isnan(hi)
        assert F(lo) ** 2 <= x2 and (hi == math.inf or F(hi) ** 2 >= x2), (k, a[k], b[k])


# ------------------------------------------------------------------ the integer frame

@pytest.mark.parametrize("X, Y", [
    (F(0), F(0)), (F(-1), F(1)), (F(10 ** 30, 7), F(-3, 10 ** 40)),
    (F(1, 2 ** 1074), F(2 ** 1023)), (F(-5, 3), F(-5, 3)), (F(123456789, 987654321), F(0)),
    (F(1e-300), F(-1e300)),
])
def test_integer_frame_is_the_householder_frame(X, Y):
    u = stereo_direction(X, Y)
    e1, e2 = householder_frame(u)
    U, E1, E2, q = integer_frame(X, Y)
    assert all(isinstance(t, int) for t in U + E1 + E2) and q > 0
    assert tuple(F(t, q) for t in U) == u
    assert (tuple(F(t, q) for t in E1), tuple(F(t, q) for t in E2)) == (e1, e2)


# ------------------------------------------------------------------ cone tilt pieces

def _width(S, cb, delta, tau, tp):
    """Float width of ``S`` (frame coordinates) about the cone through ``(cb + delta, 0)``
    with direction ``(tau, 1) / n`` and ``t = t' n`` (the tilt pieces' parameters)."""
    n = math.sqrt(1 + tau @ tau)
    u = np.array([tau[0], tau[1], 1.0]) / n
    q = S - np.array([cb[0] + delta[0], cb[1] + delta[1], 0.0])
    h = q @ u
    r = np.linalg.norm(q - h[:, None] * u, axis=1)
    t = tp * n
    e = (r - t * h) / math.sqrt(1 + t * t)
    return float(e.max() - e.min())


def test_tilt_models_bound_the_exact_deviations():
    rng = np.random.default_rng(5)
    for _ in range(40):
        S = rng.normal(size=(6, 3)) * 2
        xyz = [tuple(F(float(x)) for x in p) for p in S]
        T = F(float(rng.choice([1e-3, 0.1, 0.5, 1.0])))
        cb = (F(float(rng.normal())), F(float(rng.normal())))
        P, w, ell, ups, ms = cone_lp._models(xyz, cb[0], cb[1], 1 - T * T / 2)
        for _ in range(4):
            d = rng.normal(size=2) * 10 ** rng.uniform(-3, 1)
            ang, rr = rng.uniform(0, 2 * np.pi), float(T) * math.sqrt(rng.uniform())
            tau = np.array([rr * math.cos(ang), rr * math.sin(ang)])
            tp = rng.uniform(-2, 2)
            u = np.array([tau[0], tau[1], 1.0]) / math.sqrt(1 + tau @ tau)
            for i in range(6):
                q = S[i] - np.array([float(cb[0]) + d[0], float(cb[1]) + d[1], 0.0])
                r = float(np.linalg.norm(q - (q @ u) * u))
                k = r - tp * (float(w[i]) + float(P[i][0]) * tau[0] + float(P[i][1]) * tau[1])

                def ev(a):
                    a = [float(x) for x in a]
                    return (a[0] + a[1] * d[0] + a[2] * d[1] + a[3] * tau[0] + a[4] * tau[1]
                            + a[5] * tp + tp * (a[6] * tau[0] + a[7] * tau[1]))
                tol = 1e-12 * (1 + abs(k))
                assert ev(ell[i]) <= k + tol
                if ups[i] is not None:
                    z = d + float(w[i]) * tau
                    assert k <= ev(ups[i]) + (z @ z) / (2 * float(ms[i])) + tol


def _far_case(seed):
    rng = np.random.default_rng(seed)
    s = int(rng.integers(4, 10))
    t = rng.uniform(-1.5, 1.5)
    z, a = rng.uniform(-2, 2, s), rng.uniform(0, 2 * np.pi, s)
    r = rng.uniform(0.5, 3) + t * z + rng.normal(size=s) * 10 ** rng.uniform(-4, -1)
    S = np.round(np.c_[r * np.cos(a), r * np.sin(a), z], 6)
    xyz = [tuple(F(float(x)) for x in p) for p in S]
    T = F(float(rng.choice([1e-4, 1e-2, 0.1, 0.5, 1.0])))
    tl = float(rng.uniform(-2, 1))
    th = tl + float(rng.choice([1e-3, 0.1, 1.0]))
    cb = (F(float(rng.normal() * 0.3)), F(float(rng.normal() * 0.3)))
    V = F(float(10 ** rng.uniform(-4, 0)))
    return S, xyz, T, tl, th, cb, V, rng


@pytest.mark.parametrize("seed", [1, 3, 6, 12, 26])
def test_no_cone_beyond_the_far_offset_radius_is_within_the_target(seed):
    S, xyz, T, tl, th, cb, V, rng = _far_case(seed)
    P = [(x - cb[0], y - cb[1]) for x, y, _ in xyz]
    w = [z for _, _, z in xyz]
    tm = max(abs(F(tl)), abs(F(th)))
    R = sqrt_bounds(1 + tm * tm * (1 + T * T))[1]
    H = cone_lp._far_offset(P, w, V * R, F(tl), F(th), T)
    assert H is not None, "every seed here has a far-offset radius (chosen so)"
    Hf, Tf, cbf = float(H), float(T), (float(cb[0]), float(cb[1]))
    for sector, (k, sg) in enumerate(((0, 1), (0, -1), (1, 1), (1, -1))):
        def fun(x):
            mag = Hf * (1 + x[0] ** 2) * (1 + 1e-9)
            d = np.zeros(2)
            d[k], d[1 - k] = sg * mag, mag * math.tanh(x[1])
            tv = np.array(x[2:4])
            nt = math.hypot(*tv)
            tau = tv if nt <= Tf else tv * (Tf / nt)
            return _width(S, cbf, d, tau, min(max(x[4], tl), th))
        x0 = np.r_[rng.uniform(0, 0.3), rng.normal(), rng.uniform(-1, 1, 2) * Tf,
                   rng.uniform(tl, th)]
        res = minimize(fun, x0, method="Nelder-Mead",
                       options=dict(xatol=1e-12, fatol=1e-15, maxiter=2000))
        assert res.fun > float(V), (sector, res.fun, float(V), Hf)


@pytest.fixture(scope="module")
def optimum_cell():
    P = two_cones(w=1e-3, seed=1)
    return (P,) + _cell_data(P, 2, 10, 512, 512, 0.99e-3)


def _piece_minimum(S, rc, Cf, t_lo, t_hi, rng, starts=3):
    """Nelder-Mead minimum of the width of ``S`` over cones with a direction in the cell's
    square, ``t' = t / sqrt(1 + |tau|^2)`` in ``[t_lo, t_hi]`` and any axis point."""
    f, k, i, j, X, Y = rc[:6]
    u0 = np.array([float(x) for x in stereo_direction(X, Y)])
    e1, e2 = float_frame(u0)
    side = 2.0 / (1 << k)
    best = math.inf

    def fun(x):
        a = [-1 + (i + min(max(x[0], 0.0), 1.0)) * side,
             -1 + (j + min(max(x[1], 0.0), 1.0)) * side]
        a.insert(f, 1.0)
        u = np.array(a) / np.linalg.norm(a)
        if u @ u0 < 0:
            u = -u
        tp = min(max(x[4], t_lo), t_hi)
        t = tp / float(u @ u0)
        return widths(S, u, Cf + x[2] * e1 + x[3] * e2, math.atan(t))
    for m in range(starts):
        x0 = np.r_[rng.uniform(0, 1, 2), rng.normal(size=2) * 10.0 ** -m,
                   rng.uniform(t_lo, t_hi)]
        res = minimize(fun, x0, method="Nelder-Mead",
                       options=dict(xatol=1e-13, fatol=1e-17, maxiter=2500))
        best = min(best, float(res.fun))
    return best


def test_every_tilt_piece_is_below_the_minimised_width_over_its_cones(optimum_cell):
    P, ps, C, Cf, sub, lb, rc, _ = optimum_cell
    assert {p[0] for p in rc[8]} == {"tilt"} and lb > 0.9e-3
    S = P[rc[6]]
    xyz, sin_hi, omc = cell_coordinates(ps, rc[:7], C)
    T = cone_lp.tilt_of(sin_hi, omc)
    rng = np.random.default_rng(3)
    for t_lo, t_hi, piece in zip(rc[7], rc[7][1:], rc[8]):
        pb = cone_lp.tilt_piece_bound(xyz, piece, t_lo, t_hi, T, F(0.99e-3))
        if pb is None:
            continue
        least = _piece_minimum(S, rc, Cf, float(t_lo), float(t_hi), rng)
        assert float(pb) <= least * (1 + 1e-9), (float(pb), least, float(t_lo), float(t_hi))


def _as_text(rc):
    """A read cone cell back as certificate values: the cell without its pieces, and the
    pieces as mappings."""
    cell = list(rc[:4]) + [float(rc[4]), float(rc[5]), rc[6], [float(b) for b in rc[7]]]
    return cell, [{"center": [float(x) for x in p[1]], "h": float(p[2]),
                   "duals": [[[float(x) for x in y], [float(x) for x in z]]
                             for y, z in p[3]]} for p in rc[8]]


def test_hostile_tilt_piece_values_weaken_or_are_refused(optimum_cell):
    P, ps, C, Cf, sub, lb, rc, _ = optimum_cell
    cell, honest = _as_text(rc)
    s = len(rc[6])

    def bound(pieces, breaks=None):
        c = cell + [pieces]
        if breaks is not None:
            c[7] = breaks
        try:
            return vc.cone_cell_lower(ps, vc.read_cone_cell(c, ps.n), C, 0.99e-3)
        except reference.CertificateFormatError:
            return None
    sub_w = [5e-324] * s
    forged = [
        [{**p, "h": 2.0 ** -1074} for p in honest],
        [{**p, "h": MAX} for p in honest],
        [{**p, "h": "1e-320"} for p in honest],
        [{**p, "center": [MAX, -MAX]} for p in honest],
        [{**p, "center": [5e-324, -0.0]} for p in honest],
        [{**p, "duals": [[sub_w, sub_w]] * 5} for p in honest],
        [{**p, "duals": [[[MAX] * s, [MAX] * s]] * 5} for p in honest],
        [{**p, "duals": [[[2 ** 1023] + [0] * (s - 1), [0] * (s - 1) + ["1/3"]]] * 5}
         for p in honest],
        [{**p, "duals": [[[1.0] * s, [1.0] * s]] * 5} for p in honest],
    ]
    for pieces in forged:
        got = bound(pieces)
        assert got is None or got <= lb
    # the whole t' line in two pieces, and breaks at the float limit
    two = honest[:2]
    for br in ([-1e300, 0.0, 1e300], [-1e300, -5e-324, 1e300], [-0.0, 5e-324, 1.0]):
        got = bound(two, br)
        assert got is None or got <= lb


def test_breaks_at_the_float_limit_are_a_weak_bound_not_a_warning(optimum_cell):
    # found here (first a strict xfail): tail_bound multiplied the float break by dz outside
    # numpy.errstate, so breaks near the largest float raised an overflow RuntimeWarning that
    # escaped cone_cell_lower and verify() with warnings as errors; fixed in 33e363b
    P, ps, C, Cf, sub, lb, rc, _ = optimum_cell
    cell, honest = _as_text(rc)
    cell[7] = [-MAX, 0.0, MAX]
    got = vc.cone_cell_lower(ps, vc.read_cone_cell(cell + [honest[:2]], ps.n), C, 0.99e-3)
    assert got <= lb


def test_deep_tilt_cells_at_the_constructed_optimum_stay_below_it():
    # the constructed zone (axis z, 30 degrees, width 1e-3) is an achieved cone whose
    # direction is the corner of these cells, so no cell bound may exceed its width, whatever
    # the target; level 18 is within 2.2e-4 of it (sharp enough to see a 0.03 % error)
    P = two_cones(w=1e-3, seed=1)
    W = widths(P, np.array([0.0, 0.0, 1.0]), np.zeros(3), math.radians(30))
    lbs = [_cell_data(P, *key, target)[4] for key, target in
           (((2, 18, 131071, 131072), 1.5 * W), ((2, 12, 2048, 2047), 10 * W))]
    assert max(lbs) <= W
    assert lbs[0] > 0.999 * W


# ------------------------------------------------------------------ MI LP cells

def _mutated_mi_part(part, rng, s):
    """One forgery of an MI LP part: region multipliers, weights, centre, box, smax, the
    stated tilt (any values; the reader rounds them to floats)."""
    p = {k: (list(v) if isinstance(v, list) else v) for k, v in part.items()}
    how = int(rng.integers(6))
    if how == 0:
        p["region"] = [(rng.exponential(1, 16) * (rng.random(16) < 0.3)
                        * 10 ** rng.uniform(-6, 2)).tolist() for _ in range(5)]
    elif how == 1:
        p["weights"] = [(np.asarray(w) * np.exp(0.5 * rng.normal(size=s))).tolist()
                        for w in part["weights"]]
    elif how == 2:
        sc = float(part["h"]) * 10 ** rng.uniform(-3, 1)
        p["center"] = [float(x) + sc * rng.normal() for x in part["center"]]
    elif how == 3:
        p["h"] = float(part["h"]) * math.exp(rng.normal())
    elif how == 4:
        p["smax"] = max(1.0, float(part["smax"]) * math.exp(2 * rng.normal()))
    else:
        p["tilt"] = (rng.normal(size=2) * 10 ** rng.uniform(-9, -1)).tolist()
    return p


def test_greedy_forged_mi_lp_parts_never_fall_below_an_empty_cylinder():
    # three rings of ten points of the unit cylinder about z: the z axis meets the hull and
    # every point is at distance ~1 (exact rationals), so MI >= truth and every LP cell
    # holding e_z must bound above it; a greedy search keeps the forgery that lowers the
    # bound most (level 16: the honest bound is truth + 4e-8)
    from reference.solvers.cylinder.mi import _Cells
    from reference.verifier.cylinder import read_cell
    from reference.verifier.cylinder_mi import data_frame
    from reference.verifier.cylinder_mi_lp import mi_lp_upper, read_mi_lp
    from test_redteam_3d import _ring_points, exact_sq_distances
    P = _ring_points(10, (0.0, 1.0, 2.0))
    ps = reference.PointSet(P)
    C = [F(0), F(0), F(1)]
    truth = float(sqrt_bounds(min(exact_sq_distances(P, C, [F(0), F(0), F(1)])))[0])
    model = _Cells(P, C, (np.array([0.0, 0, 1]), np.array([0.0, 0, 1])), [])
    frame = data_frame(ps, C)
    rng = np.random.default_rng(4)
    for key in ((2, 12, 2048, 2047), (2, 16, 32767, 32767)):
        _, cell = model.evaluate(*key, truth)
        assert len(cell) == 8
        rc = read_cell(list(cell[:7]), ps.n)
        s = len(rc[6])
        best_part = cell[7]
        best = mi_lp_upper(ps, rc, read_mi_lp(best_part, s), C, frame, [5000])[0]
        assert truth <= best < truth + 2e-5
        for _ in range(40):
            p = _mutated_mi_part(best_part, rng, s)
            v = mi_lp_upper(ps, rc, read_mi_lp(p, s), C, frame, [5000])[0]
            assert v >= truth, (key, p)
            if v < best:
                best, best_part = v, p


def test_a_level_60_tilt_cell_is_close_below_the_achieved_width():
    # at level 60 (angle ~1e-18) a tilt cell's bound is 5e-14 to 2e-13 below the width of its
    # own subset about the constructed cone (axis z, 30 degrees), evaluated here to 40
    # digits (measured with today's solver; the second assertion only asks for 1e-9, the
    # solver's pieces being work in progress): about the slack (~4e-13), where a false
    # certificate would show
    mpmath = pytest.importorskip("mpmath")
    P = two_cones(w=1e-2, seed=2)
    W = widths(P, np.array([0.0, 0.0, 1.0]), np.zeros(3), math.radians(30))
    c = 1 << 59
    ps, C, Cf, sub, lb, rc, _ = _cell_data(P, 2, 60, c, c, 1.0001 * W)
    with mpmath.workdps(40):
        t = mpmath.tan(mpmath.pi / 6)
        e = [(mpmath.sqrt(mpmath.mpf(float(p[0])) ** 2 + mpmath.mpf(float(p[1])) ** 2)
              - t * mpmath.mpf(float(p[2]))) / mpmath.sqrt(1 + t * t) for p in P[rc[6]]]
        ws = max(e) - min(e)
    assert mpmath.mpf(lb) <= ws
    assert ws - mpmath.mpf(lb) < 1e-9
