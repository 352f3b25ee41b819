"""Least squares on short arcs to the rounding level: the compensated refinement of the LS
circle (reference.solvers.circle.lsc) and of the geometric ellipse (tolerance.ellipse).

Oracles, independent of the fits: exact rationals for the error-free transformations, and a
40-digit Gauss-Newton in mpmath on the same float64 points (the circle's written here; the
ellipse's is the conformance generator's, another code path than the fit's).  Thresholds
written before the runs: 1e-14 of the size plus the centre's distance from the origin
(float64 printing of the answer itself costs ~1e-16 of that).
"""

import math
from fractions import Fraction

import mpmath as mp
import numpy as np
import pytest

import reference
import reference.solvers.circle.lsc as lsc
from reference.solvers._compensated import (_circle_sums_numpy, _kernel, circle_residual_sums,
                                            two_prod, two_sum)


def test_two_sum_and_two_prod_are_exact():
    rng = np.random.default_rng(3)
    a = rng.standard_normal(300) * 10.0 ** rng.uniform(-150, 150, 300)
    b = rng.standard_normal(300) * 10.0 ** rng.uniform(-150, 150, 300)
    s, e = two_sum(a, b)
    p, f = two_prod(a, b)
    for x, y, si, ei, pi, fi in zip(a, b, s, e, p, f):
        assert Fraction(x) + Fraction(y) == Fraction(si) + Fraction(ei)
        assert Fraction(x) * Fraction(y) == Fraction(pi) + Fraction(fi)


def _arc(n, span_deg, offset, seed, r=7.0, form=1e-5):
    rng = np.random.default_rng(seed)
    t = np.radians(rng.uniform(0, span_deg, n)) + rng.uniform(0, 2 * math.pi)
    rr = r * (1 + form * rng.standard_normal(n))
    c = offset * r * np.array([math.cos(seed), math.sin(seed)])
    return np.column_stack([c[0] + rr * np.cos(t), c[1] + rr * np.sin(t)])


def test_compiled_and_numpy_sums_agree():
    v = _arc(1 << 15, 20, 100.0, 1)
    r = reference.least_squares_circle(v)
    args = (r.center[0], r.center[1], 0.125, r.radius)
    got, ok = _kernel(len(v))(v, *args)
    ref, ok2 = _circle_sums_numpy(v, *args)
    assert ok and ok2
    assert np.allclose(got, ref, rtol=1e-12, atol=1e-12 * np.abs(ref).max())
    assert circle_residual_sums(v[:3], *args)[1]


def _mp_circle(v, c0):
    """40-digit variable-projection Gauss-Newton of the LS circle of the float64 points."""
    with mp.workdps(40):
        pts = [(mp.mpf(float(x)), mp.mpf(float(y))) for x, y in v]
        cx, cy, n = mp.mpf(c0[0]), mp.mpf(c0[1]), len(pts)
        for _ in range(50):
            d = [mp.sqrt((x - cx) ** 2 + (y - cy) ** 2) for x, y in pts]
            R = mp.fsum(d) / n
            u = [((x - cx) / di, (y - cy) / di) for (x, y), di in zip(pts, d)]
            mu = [mp.fsum(t[j] for t in u) / n for j in range(2)]
            J = mp.matrix([[t[0] - mu[0], t[1] - mu[1]] for t in u])
            s = mp.lu_solve(J.T * J, J.T * mp.matrix([di - R for di in d]))
            cx, cy = cx + s[0], cy + s[1]
            if mp.norm(s) < mp.mpf(10) ** -34 * (abs(cx) + abs(cy) + R):
                break
        R = mp.fsum(mp.sqrt((x - cx) ** 2 + (y - cy) ** 2) for x, y in pts) / n
        return float(cx), float(cy), float(R), cx, cy, R


@pytest.mark.parametrize("n, span, offset, seed", [(30, 20, 2.0, 0), (43, 30, 11.0, 1),
                                                   (25, 20, 1e3, 2), (60, 45, 5.0, 3)])
def test_short_arc_circle_against_forty_digits(n, span, offset, seed, monkeypatch):
    v = _arc(n, span, offset, seed)
    r = reference.least_squares_circle(v)
    *_, cx, cy, R = _mp_circle(v, r.center)
    scale = 2 * float(R) + math.hypot(float(cx), float(cy))
    err = float(max(abs(r.center[0] - cx), abs(r.center[1] - cy), abs(r.radius - R))) / scale
    assert err <= 1e-14, err
    # the float64 fixed point alone is farther (the refinement is what is tested)
    monkeypatch.setattr(lsc, "REFINE_FLOOR", math.inf)
    f = reference.least_squares_circle(v)
    plain = float(max(abs(f.center[0] - cx), abs(f.center[1] - cy))) / scale
    assert plain > err


def test_full_circles_skip_the_refinement(monkeypatch):
    def boom(*a):
        raise AssertionError("refined a well-conditioned circle")
    monkeypatch.setattr(lsc, "_refine", boom)
    for span in (360, 180, 90):
        reference.least_squares_circle(_arc(200, span, 3.0, 5))


def _ellipse_arc(n, span_deg, seed, noise=1e-4):
    from tolerance.ellipse import ellipse_points
    rng = np.random.default_rng(seed)
    t = rng.uniform(0, math.radians(span_deg), n) + rng.uniform(0, 2 * math.pi)
    return ellipse_points((7.0, -3.0), (2.0, 1.1), 0.4, t) + rng.normal(0, noise, (n, 2))


def _mp_gradient(data, p):
    """``J^T d`` in 45 digits at the float parameters ``p`` (the rotation entries the
    float64 ``cos``/``sin`` of the angle, as the fit uses them), the feet by Newton on the
    foot equation from the float foot, the exact scaled points ``x + xl``."""
    from conformance._ellipse import _foot_parameter
    xl, yl = data.lo()
    with mp.workdps(45):
        h, k, a, b = (mp.mpf(float(v)) for v in p[:4])
        c, s = mp.mpf(math.cos(p[4])), mp.mpf(math.sin(p[4]))
        g = [mp.mpf(0)] * 5
        for x0, x1, y0, y1 in zip(data.x, xl, data.y, yl):
            dx = mp.mpf(float(x0)) + mp.mpf(float(x1)) - h
            dy = mp.mpf(float(y0)) + mp.mpf(float(y1)) - k
            u, w = c * dx + s * dy, c * dy - s * dx
            t = _foot_parameter(mp, a, b, u, w, mp.atan2(w / b, u / a), mp.mpf(10) ** -43)
            ct, st = mp.cos(t), mp.sin(t)
            N = mp.sqrt((b * ct) ** 2 + (a * st) ** 2)
            n0, n1 = b * ct / N, a * st / N
            d = n0 * (u - a * ct) + n1 * (w - b * st)
            row = (-(c * n0 - s * n1), -(s * n0 + c * n1), -n0 * ct, -n1 * st,
                   n0 * b * st - n1 * a * ct)
            g = [gj + rj * d for gj, rj in zip(g, row)]
        return np.array([float(v) for v in g])


def test_compensated_ellipse_gradient_against_forty_five_digits():
    """At the fitted parameters of a 30-degree arc 20 sizes from the origin, the gradient
    ``J^T d`` of the compensated pass agrees with a 45-digit one to 1e-3 of the float64
    pass's error, componentwise (measured: 2e-8 to 1.5e-4 of it; absolute 1e-21 to 1e-19)."""
    from tolerance.ellipse import fit_ellipse
    from tolerance.ellipse._common import _Scaled
    from tolerance.ellipse._geometric import _geom_normal_eqs, _geom_normal_eqs_compensated
    P = _ellipse_arc(40, 30, 4) + [40.0, 25.0]
    d = _Scaled.from_points(P)
    f = fit_ellipse(P, "geometric")
    assert f.success and "compensated" in f.message, f.message
    p = np.array([(f.center[0] - d.m[0]) / d.s, (f.center[1] - d.m[1]) / d.s,
                  f.semi_axes[0] / d.s, f.semi_axes[1] / d.s, f.angle])
    ref = _mp_gradient(d, p)
    plain = np.abs(_geom_normal_eqs(d, p)[2] - ref)
    comp = np.abs(_geom_normal_eqs_compensated(d, p)[2] - ref)
    assert np.all(comp <= 1e-3 * plain), (comp, plain)
