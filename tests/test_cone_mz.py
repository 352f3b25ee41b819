"""The minimum-zone cone (conicity) bracket: ``reference.minimum_zone_cone``, ``cone.MZ``.

Truths are constructed: points exactly on two coaxial cones of one half-angle (normal
separation ``w``) plus interior points, so the optimum is at most ``w``; the lower bound is
checked against widths of sampled cones (brute force: every sampled cone of a cell is a zone
whose width bounds the optimum over that cell from above), cell by cell and piece by piece.
"""

from __future__ import annotations

from fractions import Fraction
import math

from hypothesis import example, given, settings, strategies as st
import numpy as np
import pytest

import reference
from reference import Verdict, verify
from reference.exact.points import validate_points
from reference.solvers.cone import _cells, _zone
from reference.solvers.cylinder._common import _chart
from reference.verifier import cone as vcone, cone_cells as vc
from reference.verifier.cylinder_cells import cell_coordinates


def rotation(seed):
    q, _ = np.linalg.qr(np.random.default_rng(seed).normal(size=(3, 3)))
    return q * np.sign(np.linalg.det(q))


def two_cones(alpha=math.radians(30), r0=10.0, length=20.0, w=1e-3, n_ring=9, rings=5,
              interior=20, seed=0, rot=None, shift=(0.0, 0.0, 0.0)):
    """Points on the cones ``rho cos(alpha) - z sin(alpha) = s0`` and ``= s0 + w`` about the
    z axis (alternating by ring and azimuth) and points strictly between them."""
    rng = np.random.default_rng(seed)
    s0 = r0 * math.cos(alpha)
    pts = []
    for k, z in enumerate(np.linspace(0.0, length, rings)):
        for m in range(n_ring):
            phi = 2 * math.pi * m / n_ring + 0.37 * k
            s = s0 + (w if (k + m) % 2 else 0.0)
            rho = (s + z * math.sin(alpha)) / math.cos(alpha)
            pts.append([rho * math.cos(phi), rho * math.sin(phi), z])
    for _ in range(interior):
        z, phi = rng.uniform(0, length), rng.uniform(0, 2 * math.pi)
        s = s0 + rng.uniform(0.1, 0.9) * w
        rho = (s + z * math.sin(alpha)) / math.cos(alpha)
        pts.append([rho * math.cos(phi), rho * math.sin(phi), z])
    pts = np.array(pts)
    if rot is not None:
        pts = pts @ rot.T
    return pts + np.asarray(shift)


def widths(P, a, o, psi):
    """Float zone widths ``max e - min e`` of points ``P`` about the axis through ``o``
    along unit ``a`` with half-angle ``psi`` (a cone zone exists for every value)."""
    c = P - o
    h = c @ a
    rho = np.linalg.norm(c - np.outer(h, a), axis=1)
    e = rho * math.cos(psi) - h * math.sin(psi)
    return float(e.max() - e.min())


def in_zone(P, cert):
    """Float recomputation of the deviations about the certificate's cone, and the offsets
    widened by the float error of the recomputation."""
    cl = cert.claim
    C = P[cl["origin"]] + np.array([float(x) for x in cl["point"]])
    A = np.array([float(Fraction(x)) for x in cl["direction"]])
    c, s = (float(Fraction(x)) for x in cl["cos_sin"])
    q = P - C
    h = q @ A
    rho = np.linalg.norm(np.cross(q, A), axis=1)
    tol = 1e-14 * float(np.abs(q).max())
    return rho * c - h * s, float(cl["s_inner"]) - tol, float(cl["s_outer"]) + tol


@pytest.fixture(scope="module")
def base():
    P = two_cones()
    return P, reference.minimum_zone_cone(P, max_cells=3)


def test_the_stated_zone_holds_every_point_and_is_the_constructed_one(base):
    P, res = base
    w = 1e-3
    e, lo, hi = in_zone(P, res.certificate)
    assert lo <= e.min() and e.max() <= hi
    lower, upper = res.bounds
    assert 0 <= lower <= upper == res.form
    # the construction is a zone of width w: the optimum is <= w; the solver finds it
    assert upper <= w * (1 + 1e-9)
    assert upper >= w * (1 - 1e-6)  # the points on both cones pin it (LS start, SLP)
    assert math.isclose(res.half_angle, math.radians(30), rel_tol=1e-6)
    assert res.verdict is Verdict.UNDECIDED
    assert verify(res.certificate, P).verdict is Verdict.UNDECIDED
    # the contacts are the points on the cones of the construction
    assert set(res.contacts_outer) | set(res.contacts_inner) <= set(range(45))


def test_tampered_certificates_are_refuted(base):
    P, res = base
    d = res.certificate.to_dict()

    def with_claim(**kw):
        dd = {**d, "claim": {**d["claim"], **kw}}
        return verify(dd, P)

    g = list(d["claim"]["point"])
    moved = with_claim(point=[g[0] + 1e-3, g[1], g[2]])
    assert moved.verdict is Verdict.REFUTED
    c, s = (Fraction(x) for x in d["claim"]["cos_sin"])
    m = Fraction(math.tan(math.radians(30.01) / 2))
    turned = with_claim(cos_sin=[str((1 - m * m) / (1 + m * m)), str(2 * m / (1 + m * m))])
    assert turned.verdict is Verdict.REFUTED
    narrowed = with_claim(s_outer=d["claim"]["s_outer"] - 1e-4)
    assert narrowed.verdict is Verdict.REFUTED
    dropped = {**d, "witness": {**d["witness"],
                                "contacts_outer": d["witness"]["contacts_outer"][1:]}}
    assert verify(dropped, P).verdict is Verdict.REFUTED
    with pytest.raises(reference.CertificateFormatError):
        with_claim(direction=[0.6, 0.8, 0.1])  # not a unit vector
    with pytest.raises(reference.CertificateFormatError):
        with_claim(cos_sin=[0.6, 0.7])
    # cells that leave a direction uncovered: undecided, the upper bound kept
    few = {**d, "witness": {**d["witness"], "cells": d["witness"]["cells"][:2]}}
    v = verify(few, P)
    assert v.verdict is Verdict.UNDECIDED and "cover" in v.reason
    assert v.upper_bound == res.bounds[1]


def test_forged_weights_and_breaks_only_weaken_the_bound(base):
    P, res = base
    d = res.certificate.to_dict()
    cells = [list(c) for c in d["witness"]["cells"]]
    for c in cells:
        c[7] = [-1e300, 0.0, 1e300]
        c[8] = [{"center": [1e300, -1e300], "h": 1e-300, "y": [1e300] * len(c[6]),
                 "z": [0.0] * (len(c[6]) - 1) + [1e-300]},
                {"ring": list(range(min(4, len(c[6]))))}]
    v = verify({**d, "witness": {**d["witness"], "cells": cells}}, P)
    assert v.verdict is Verdict.UNDECIDED and v.lower_bound == 0.0


def test_sign_of_sqrt_differences_against_high_precision():
    from decimal import Decimal, getcontext
    getcontext().prec = 80
    rng = np.random.default_rng(3)
    for _ in range(400):
        a, b = (Fraction(int(x), int(y)) for x, y in rng.integers(0, 50, (2, 2)) + [0, 1])
        if rng.random() < 0.3:  # ties: perfect squares
            r1, r2 = Fraction(int(rng.integers(0, 9)), int(rng.integers(1, 5))), \
                Fraction(int(rng.integers(0, 9)), int(rng.integers(1, 5)))
            a, b, D = r1 * r1, r2 * r2, r1 - r2
        else:
            D = Fraction(int(rng.integers(-40, 40)), int(rng.integers(1, 9)))
        val = (Decimal(a.numerator) / a.denominator).sqrt() - \
            (Decimal(b.numerator) / b.denominator).sqrt() - Decimal(D.numerator) / D.denominator
        want = 0 if abs(val) < Decimal(10) ** -60 else (1 if val > 0 else -1)
        assert vcone.sign_sqrt_diff(a, b, D) == want, (a, b, D)


def _cell_data(P, f, lev, i, j, target, tilt=True):
    ps = validate_points(P, dim=3)
    ls = reference.least_squares_cone(ps)
    o, a, psi = _zone.slp(ps.values, np.array(ls.axis_point), np.array(ls.axis_direction),
                          ls.half_angle)
    claim, top, bot, C = _zone.exact_zone(ps, o, a, psi)
    sub = sorted(set(_cells.choose_subset(ps.values, o, a, psi)) | set(top) | set(bot))[:24]
    Cf = np.array([float(x) for x in C])
    lb, cell = _cells.make_cell(ps, f, lev, i, j, _chart(a), sub, Cf, C, math.tan(psi), a,
                                target, tilt=tilt)
    return ps, C, Cf, sub, lb, vc.read_cone_cell(cell, ps.n), (o, a, psi)


def _sample_cones(rng, rc, Cf, t_lo, t_hi, n, scales):
    """Random cones of the cell: direction in the square, axis through ``Cf + delta``
    (frame of the direction), ``t`` in ``[t_lo, t_hi]``."""
    f, k, i, j = rc[:4]
    side = 2.0 / (1 << k)
    for m in range(n):
        s_, t_ = -1 + (i + rng.random()) * side, -1 + (j + rng.random()) * side
        v = [s_, t_]
        v.insert(f, 1.0)
        u = np.array(v) / np.linalg.norm(v)
        e1 = np.cross(u, [1.0, 0, 0] if abs(u[0]) < 0.9 else [0, 1.0, 0])
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(u, e1)
        sc = scales[m % len(scales)]
        o = Cf + sc * (rng.normal() * e1 + rng.normal() * e2)
        t = t_lo + (t_hi - t_lo) * rng.random()
        yield u, o, math.atan(t)


@pytest.mark.parametrize("where", ["optimum", "off-axis"])
def test_every_piece_bound_is_below_the_width_of_every_sampled_cone(where):
    P = two_cones(w=1e-3, seed=1)
    target = 0.99e-3
    if where == "optimum":  # a small cell about the axis e_z: LP pieces
        cellid = (2, 22, 1 << 21, 1 << 21)
    else:  # a coarse cell about 40 degrees off: ring pieces and tails
        cellid = (0, 3, 4, 4)
    ps, C, Cf, sub, lb, rc, (o, a, psi) = _cell_data(P, *cellid, target, tilt=False)
    S = P[rc[6]]
    rng = np.random.default_rng(7)
    breaks = rc[7]
    spans = list(zip(breaks, breaks[1:])) + [(breaks[-1], breaks[-1] + 50.0),
                                             (breaks[0] - 50.0, breaks[0])]
    xyz, _, omc = cell_coordinates(ps, rc[:7], C)
    chord = vc._sqrt_hi(2 * omc) if omc > 0 else Fraction(0)
    eps2 = 2 * max(vc._sqrt_hi(x * x + y * y + w * w) for x, y, w in xyz) * chord
    least = math.inf
    for q, (t_lo, t_hi) in enumerate(spans):
        if q < len(rc[8]):
            lp = rc[8][q]
            if lp[0] == "ring":
                pb = vc.ring_bound(ps, rc, lp[1], [xyz[r][2] for r in lp[1]], t_lo, t_hi,
                                   eps2, C, target)
            else:
                pb = vc.piece_bound(xyz, lp, t_lo, t_hi, eps2, Fraction(target))
        else:
            up = t_lo == breaks[-1]
            pb = vc.tail_bound(xyz, t_lo if up else t_hi, eps2, up)
        if pb is None:
            continue
        for u, oo, ang in _sample_cones(rng, rc, Cf, float(t_lo), float(t_hi), 40,
                                        (0.0, 1e-4, 1e-2, 1.0, 30.0)):
            wdt = widths(S, u, oo, ang) * (1 + 1e-12) + 1e-13
            least = min(least, wdt)
            assert float(pb) <= wdt, (q, float(pb), wdt)
    assert lb <= least
    if where == "optimum":
        # near the optimal axis the first-order cell is nearly tight
        assert lb >= 0.95e-3
        assert lb <= widths(S, a, o, psi)


def test_points_near_and_beyond_the_apex():
    # a cone whose inner surface has its apex inside the data: points on the axis
    alpha = math.radians(40)
    P = two_cones(alpha=alpha, r0=1.0, length=4.0, w=0.05, rings=4)
    apex = -1.0 / math.tan(alpha)          # the outer (s0) cone's apex on the axis
    extra = np.array([[0, 0, apex + 0.01], [0.002, 0, apex + 0.02], [0, 0, apex - 0.01]])
    P = np.vstack([P, extra])
    res = reference.minimum_zone_cone(P, max_cells=3)
    e, lo, hi = in_zone(P, res.certificate)
    assert lo <= e.min() and e.max() <= hi
    assert res.verdict is Verdict.UNDECIDED and res.bounds[0] <= res.bounds[1]
    assert res.form >= 0.05 * math.cos(alpha) * (1 - 1e-6) or res.form > 0


def test_rigid_motion_and_far_from_the_origin(base):
    P, res = base
    R = rotation(5)
    Q = two_cones(rot=R, shift=(1e5, -3e4, 7e3))
    moved = reference.minimum_zone_cone(Q, max_cells=3)
    assert math.isclose(moved.form, res.form, rel_tol=1e-6)
    assert math.isclose(moved.half_angle, res.half_angle, rel_tol=1e-6)
    assert abs(abs(float(np.dot(moved.axis_direction, R[:, 2]))) - 1) < 1e-9
    e, lo, hi = in_zone(Q, moved.certificate)
    assert lo <= e.min() and e.max() <= hi


def test_bad_input():
    with pytest.raises(reference.InvalidInputError, match="6"):
        reference.minimum_zone_cone(np.eye(3).tolist() + [[1, 1, 1], [2, 0, 1]])
    flat = [[x, y, 0.0] for x in range(3) for y in range(3)]
    with pytest.raises(reference.InvalidInputError, match="coplanar"):
        reference.minimum_zone_cone(flat)
    with pytest.raises(reference.InvalidInputError):
        reference.minimum_zone_cone([[0, 0, float("nan")]] + two_cones().tolist())


def test_nist_cones_upper_bound_at_most_the_ls_form():
    import conformance
    cases = conformance.cases(element="cone")
    assert cases
    for case in cases:
        pts = case.points()
        ls = reference.least_squares_cone(pts)
        mz = reference.minimum_zone_cone(pts, max_cells=3)
        assert mz.bounds[1] <= ls.form * (1 + 1e-12), case.id
        assert verify(mz.certificate, pts).verdict is not Verdict.REFUTED


@settings(max_examples=8, deadline=None)
@given(st.floats(10, 60), st.floats(0.5, 50), st.floats(1e-5, 1e-2), st.integers(0, 2**16))
@example(45.0, 1.0, 1e-3, 0)
def test_random_cones(alpha_deg, r0, rel_w, seed):
    w = rel_w * r0
    P = two_cones(alpha=math.radians(alpha_deg), r0=r0, length=1.5 * r0, w=w, n_ring=7,
                  rings=4, interior=8, seed=seed, rot=rotation(seed))
    res = reference.minimum_zone_cone(P, max_cells=3)
    lower, upper = res.bounds
    assert 0 <= lower <= upper <= w * (1 + 1e-7) + 1e-12 * r0
    e, lo, hi = in_zone(P, res.certificate)
    assert lo <= e.min() and e.max() <= hi
    assert verify(res.certificate, P).verdict is res.verdict is Verdict.UNDECIDED
    # brute force about the stated cone: no sampled cone is thinner than the lower bound
    o, a = np.array(res.axis_point), np.array(res.axis_direction)
    rng = np.random.default_rng(seed)
    for _ in range(30):
        a2 = a + 1e-4 * rng.normal(size=3)
        a2 /= np.linalg.norm(a2)
        assert widths(P, a2, o + 1e-4 * r0 * rng.normal(size=3),
                      res.half_angle + 1e-4 * rng.normal()) >= lower


def test_certified_only_when_the_bracket_is_closed():
    # points on one cone (to float rounding): the stated zone is within the slack, so the
    # bracket [0, upper] is closed; perturb one point by 1e-6 and it is not
    P = two_cones(w=0.0, interior=0, rot=rotation(2), shift=(5.0, -2.0, 1.0))
    res = reference.minimum_zone_cone(P, max_cells=3)
    assert res.verdict is Verdict.CERTIFIED, res.verification.reason
    assert res.bounds[1] <= res.verification.slack
    Q = P.copy()
    Q[3] += 1e-6 * np.array([0.3, -0.5, 0.8])
    res2 = reference.minimum_zone_cone(Q, max_cells=3)
    assert res2.verdict is Verdict.UNDECIDED and res2.bounds[1] > res2.verification.slack


def test_claims_at_the_edge_of_the_range(base):
    P, res = base
    d = res.certificate.to_dict()
    far = {**d, "claim": {**d["claim"], "point": [1e200, 0.0, 0.0]}}
    assert verify(far, P).verdict is Verdict.UNDECIDED
    assert verify({**d, "claim": {**d["claim"], "s_outer": 1e300}}, P).verdict \
        is Verdict.UNDECIDED  # beyond the supported range
    wide = {**d, "claim": {**d["claim"], "s_inner": -1e100, "s_outer": 1e100}}
    v = verify(wide, P)  # a valid zone (every point is in it), merely a wide one
    assert v.verdict is Verdict.UNDECIDED and v.upper_bound >= 2e100
    # exact rationals of 4,000 digits are read and decided (no float shortcut)
    c, s = (Fraction(x) for x in d["claim"]["cos_sin"])
    m = Fraction(math.tan(math.radians(30) / 2)) + Fraction(1, 10 ** 950)
    cs = [str((1 - m * m) / (1 + m * m)), str(2 * m / (1 + m * m))]
    assert 3000 < max(map(len, cs)) <= 4096
    long = {**d, "claim": {**d["claim"], "cos_sin": cs}}
    assert verify(long, P).verdict in (Verdict.REFUTED, Verdict.UNDECIDED)
