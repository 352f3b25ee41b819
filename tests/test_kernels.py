"""The compiled float passes (numba) against the numpy blocks they replace.

The trusted kernels (:mod:`reference.exact._kernels`) must return bit-identical floats and
the same indices as the numpy path, since the float filters' error bounds are proved for
those operations; the solver kernels (:mod:`reference.solvers._kernels`) only need to agree
to rounding.  Arrays are just above :data:`reference.exact.passes.JIT_MIN_ROWS` so the
kernels run; the numpy path is forced by raising the threshold.
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest

from reference.exact import passes
from reference.exact.points import PointSet, validate_points
from reference.verifier.circle_radial import exact_extremes

pytest.importorskip("numba")

N = passes.JIT_MIN_ROWS + 1234


def _numpy_path(monkeypatch):
    monkeypatch.setattr(passes, "JIT_MIN_ROWS", 1 << 62)


def _ring(n, seed, offset=(250.0, -40.0)):
    rng = np.random.default_rng(seed)
    t = rng.uniform(0, 2 * np.pi, n)
    r = 10 + 1e-3 * np.cos(5 * t) + rng.normal(0, 2e-4, n)
    return np.column_stack([offset[0] + r * np.cos(t), offset[1] + r * np.sin(t)])


def _cases():
    ring = _ring(N, 0)
    by_radius = ring[np.argsort(np.hypot(ring[:, 0] - 250.0, ring[:, 1] + 40.0))]
    lattice = np.array([[i % 7, (i // 7) % 5] for i in range(N)], dtype=float)  # ties
    return {"ring": ring, "sorted by radius": by_radius, "lattice ties": lattice,
            "reversed": by_radius[::-1].copy()}


@pytest.mark.parametrize("name", sorted(_cases()))
def test_trusted_kernels_are_bit_identical(name, monkeypatch):
    v = _cases()[name]
    c = (250.0 + 1e-3, -40.0 - 2e-3) if name != "lattice ties" else (3.0, 2.0)
    got = [passes.radial_extremes(v, *c), passes.radial_outside(v, *c, 99.99, 100.01)]
    far_k = []
    got.append(passes.radial_extremes(v, *c, block_maxima=far_k))
    cand = [passes.extreme_candidates(v, *c, 1e-12, band) for band in (0.0, 1e-4, 1.0)]
    _numpy_path(monkeypatch)
    want = [passes.radial_extremes(v, *c), passes.radial_outside(v, *c, 99.99, 100.01)]
    far_n = []
    want.append(passes.radial_extremes(v, *c, block_maxima=far_n))
    assert got[0] == want[0] and got[2] == want[2] and far_k == far_n
    for a, b in zip(got[1], want[1]):
        assert np.array_equal(a, b)
    for band, k in zip((0.0, 1e-4, 1.0), cand):
        w = passes.extreme_candidates(v, *c, 1e-12, band)
        assert np.array_equal(k[0], w[0]) and np.array_equal(k[1], w[1]), band
        assert k[2:] == w[2:]


def test_validation_kernel_matches_numpy(monkeypatch):
    rng = np.random.default_rng(1)
    v = rng.normal(size=(N, 3)) * 1e3
    v[17, 2] = 0.0
    v[99, 0] = -3e-140
    fast = passes.finite_range(v)
    assert fast == (True, float(np.abs(v).max()), 3e-140)
    assert passes.finite_range(np.zeros((N, 2))) == (True, 0.0, np.inf)
    for bad in (np.nan, np.inf, -np.inf):
        w = v.copy()
        w[N - 5, 1] = bad
        assert passes.finite_range(w)[0] is False
        with pytest.raises(ValueError, match=f"row {N - 5} is not finite"):
            validate_points(w, dim=3)
    w = v.copy()
    w[7, 0] = 1e-151
    with pytest.raises(ValueError, match="row 7 has a coordinate of magnitude 1e-151"):
        validate_points(w, dim=3)
    w[7, 0] = -2e150
    with pytest.raises(ValueError, match="row 7 has a coordinate of magnitude 2e"):
        validate_points(w, dim=3)


def test_exact_extremes_on_decimal_text_large():
    # decimal text: the floats are not the data; the kernel path must still find the exact
    # extremes (checked against every point in rationals)
    rng = np.random.default_rng(2)
    k = np.round(rng.normal(0, 1, (N, 2)) * 1e4).astype(int)
    text = tuple((f"{a / 10000:.4f}", f"{b / 10000:.4f}") for a, b in k)
    ps = validate_points(text, dim=2)
    C = (Fraction(1, 3), Fraction(-2, 7))
    ext = exact_extremes(ps, C, 1e-6)
    d2 = [(Fraction(int(a), 10000) - C[0]) ** 2 + (Fraction(int(b), 10000) - C[1]) ** 2
          for a, b in k]
    assert ext.max_d2 == max(d2) and ext.min_d2 == min(d2)
    assert d2[ext.i_max] == max(d2) and d2[ext.i_min] == min(d2)


def test_solver_kernels_agree_to_rounding(monkeypatch):
    from reference.solvers import passes as sp
    v = _ring(N, 3)
    got = (sp.kasa_sums(v, *v[0]), sp.gn_sums(v, 250.0, -40.0), sp.radial_stats(v, 250.0, -40.0))
    _numpy_path(monkeypatch)
    want = (sp.kasa_sums(v, *v[0]), sp.gn_sums(v, 250.0, -40.0), sp.radial_stats(v, 250.0, -40.0))
    np.testing.assert_allclose(got[0][0], want[0][0], rtol=1e-11, atol=1e-9)
    assert got[0][1:] == want[0][1:]  # box and arg exactly
    np.testing.assert_allclose(got[1], want[1], rtol=1e-11, atol=1e-6)
    np.testing.assert_allclose(got[2], want[2], rtol=1e-13)
    assert sp.gn_sums(np.vstack([v, [[1.0, 2.0]]]), 1.0, 2.0) is None


def _shell(n, seed, centre=(100.0, -50.0, 30.0), r=10.0):
    rng = np.random.default_rng(seed)
    d = rng.standard_normal((n, 3))
    d /= np.linalg.norm(d, axis=1)[:, None]
    return np.asarray(centre) + (r + 1e-3 * d[:, 0] * d[:, 1] + rng.normal(0, 2e-4, n))[:, None] * d


def _shell_cases():
    shell = _shell(N, 7)
    c = np.array([100.0, -50.0, 30.0])
    by_radius = shell[np.argsort(((shell - c) ** 2).sum(axis=1))]
    lattice = np.array([[i % 7, (i // 7) % 5, (i // 35) % 3] for i in range(N)], dtype=float)
    return {"shell": shell, "sorted by radius": by_radius, "lattice ties": lattice,
            "reversed": by_radius[::-1].copy(), "far from the origin": shell + 1e8}


@pytest.mark.parametrize("name", sorted(_shell_cases()))
def test_trusted_3d_kernels_are_bit_identical(name, monkeypatch):
    from reference.solvers.sphere.mz import far_near
    from reference.verifier.sphere_geometry import radial_pass3
    v = _shell_cases()[name]
    c = np.array([3.0, 2.0, 1.0]) if name == "lattice ties" else (
        np.array([100.0 + 1e-3, -50.0 - 2e-3, 30.0]) + (1e8 if "far" in name else 0.0))

    def select(hi, lo):  # non-decreasing in both, as radial_pass3 requires
        return lo * (1 + 1e-7) + 1e-9, hi * (1 - 1e-7) - 1e-9

    def run():
        out = [radial_pass3(v, c), radial_pass3(v, c, select), far_near(v, c, 3),
               far_near(v, c, 40), PointSet(v).column_ranges()]
        hi, lo = out[1][0], out[1][2]
        lo2, hi2 = select(hi, lo)
        keep = (out[1][5] >= hi2) | (out[1][5] <= lo2)  # the callers' final filter
        out[1] = out[1][:4] + (out[1][4][keep], out[1][5][keep])
        return out

    got = run()
    assert got[1][4].size > 0
    _numpy_path(monkeypatch)
    want = run()
    for a, b in zip(got[0] + got[1], want[0] + want[1]):
        assert np.array_equal(a, b)
    assert got[2] == want[2] and got[3] == want[3]
    assert all(np.array_equal(a, b) for a, b in zip(got[4], want[4]))


def test_far_near_kernel_matches_the_numpy_blocks(monkeypatch):
    from reference.solvers.sphere.mz import far_near
    n = 3 * passes.CHUNK + 5  # four blocks, the last of 5 rows: one extreme per block
    v = _shell(n, 8)
    v[passes.CHUNK + 11] = v[passes.CHUNK + 10]  # a tie inside a block: the first row wins
    c = np.array([100.0, -50.0, 30.0])
    got = far_near(v, c, 3), far_near(v, c, 4)
    _numpy_path(monkeypatch)
    assert got == (far_near(v, c, 3), far_near(v, c, 4))
    d2 = ((v - c) ** 2).sum(axis=1)
    assert got[0][0][0] == int(np.argmax(d2)) and got[0][1][0] == int(np.argmin(d2))


def test_sphere_normal_equations_kernel_against_numpy_blocks(monkeypatch):
    from reference.solvers.gaussian import gn
    from reference.solvers.gaussian.common import prepare
    from reference.solvers.gaussian.sphere import SphereModel
    lo = prepare(_shell(N, 5), min_points=4, element="sphere", extended=False)
    state = (np.array([0.01, -0.02, 0.03]), 0.9)
    ws = gn.Workspace(N, 4, np.float64)
    fast = [gn.normal_equations(SphereModel, lo.yt, state, ws, jac) for jac in (True, False)]
    assert fast[0][0].shape == (4, 4) and fast[1][0] is None
    y = lo.yt.copy()
    y[:, 7] = state[0]  # a point at the centre: the residual is not differentiable there
    with pytest.raises(gn.OnAxis):
        SphereModel.fused(y, state)
    monkeypatch.setattr(SphereModel, "fused", None)
    for got, jac in zip(fast, (True, False)):
        want = gn.normal_equations(SphereModel, lo.yt, state, ws, jac)
        if jac:
            np.testing.assert_allclose(got[0], want[0], rtol=1e-12)
            np.testing.assert_allclose(got[1], want[1], rtol=1e-9, atol=1e-12 * N)
        assert got[2] == pytest.approx(want[2], rel=1e-12)
        np.testing.assert_allclose(got[3], want[3], rtol=1e-15)


def test_centred_scatter_kernel_and_large_ls_sphere_against_numpy(monkeypatch):
    import reference
    from reference.solvers.gaussian.common import prepare
    P = _shell(N, 6)
    fast = prepare(P, min_points=4, element="sphere", extended=False)
    fit = reference.least_squares_sphere(P)
    _numpy_path(monkeypatch)
    slow = prepare(P, min_points=4, element="sphere", extended=False)
    ref = reference.least_squares_sphere(P)
    np.testing.assert_allclose(fast.centroid, slow.centroid, rtol=0, atol=1e-12)
    np.testing.assert_allclose(fast.yt, slow.yt, rtol=0, atol=1e-14)
    np.testing.assert_allclose(fast.spread, slow.spread, rtol=1e-12)
    np.testing.assert_allclose(np.abs(fast.axes.T @ slow.axes), np.eye(3), atol=1e-9)
    np.testing.assert_allclose(fit.center, ref.center, rtol=0, atol=1e-12)
    assert fit.radius == pytest.approx(ref.radius, abs=1e-12)
    assert fit.form == pytest.approx(ref.form, abs=1e-12)


def test_large_circle_references_certify_and_agree_with_numpy(monkeypatch):
    import reference
    v = _ring(N, 4)
    got = [f(v) for f in (reference.minimum_zone_circle, reference.minimum_circumscribed_circle)]
    ps = PointSet(v)
    _numpy_path(monkeypatch)
    for g in got:
        assert g.certified
        assert reference.verify(g.certificate, ps).certified
    want = [f(v) for f in (reference.minimum_zone_circle, reference.minimum_circumscribed_circle)]
    for g, w in zip(got, want):
        assert (g.center_exact, g.r_inner, g.r_outer, g.contacts) == \
            (w.center_exact, w.r_inner, w.r_outer, w.contacts)


def _with_planted(v):
    """A ring plus points just outside its hull, on a hull edge, and exact duplicates."""
    from reference.solvers.circle.mic import _convex_hull_exact
    ps = PointSet(v)
    hull = _convex_hull_exact(ps)
    a, b = v[hull[0]], v[hull[1]]
    mid = 0.5 * (a + b)
    out = mid + 1e-9 * np.array([b[1] - a[1], a[0] - b[0]])  # right of the CCW edge
    return np.vstack([v, [mid], [out], v[hull[5]], [v[hull[7]] * (1 + 2**-52)]]), hull


def test_fan_containment_kernel_matches_numpy_and_finds_outside(monkeypatch):
    from reference.verifier.circle_mic import hull_outside
    v, hull = _with_planted(_ring(N, 5))
    ps = PointSet(v)
    got = hull_outside(ps, hull)
    _numpy_path(monkeypatch)
    want = hull_outside(PointSet(v), hull)
    assert np.array_equal(got, want)
    n0 = N
    assert n0 + 1 in set(got.tolist())          # the planted outside point
    assert n0 not in set(got.tolist()) and n0 + 2 not in set(got.tolist())
    # brute force on the flagged and the planted points: right of some edge, exactly
    from reference.verifier.circle_mic import _outside_by_edges
    probe = np.array(sorted(set(got.tolist()) | {n0, n0 + 1, n0 + 2, n0 + 3}))
    assert np.array_equal(_outside_by_edges(ps, np.asarray(hull), probe), got)


def test_fan_containment_on_decimal_text():
    from reference.verifier.circle_mic import hull_outside
    from reference.solvers.circle.mic import _convex_hull_exact
    v = np.round(_ring(N, 6), 4)
    text = tuple((f"{a:.4f}", f"{b:.4f}") for a, b in v)
    ps = validate_points(text, dim=2)
    hull = _convex_hull_exact(ps, inside=v.mean(axis=0))
    assert hull_outside(ps, hull).size == 0
    import reference
    res = reference.maximum_inscribed_circle(ps)
    assert res.certified, res.verification.reason


def test_large_mic_certifies_and_agrees_with_numpy(monkeypatch):
    import reference
    v = _ring(N, 7)
    got = reference.maximum_inscribed_circle(v)
    assert got.certified, got.verification.reason
    _numpy_path(monkeypatch)
    assert reference.verify(got.certificate, PointSet(v)).certified
    want = reference.maximum_inscribed_circle(v)
    assert (got.center_exact, got.radius, got.contacts) == \
        (want.center_exact, want.radius, want.contacts)
    assert sorted(got.certificate.witness["hull"]) == sorted(want.certificate.witness["hull"])


def test_compensated_least_squares_against_mpmath_and_longdouble(monkeypatch):
    # the compiled compensated LS frame (large data) against mpmath at 40 digits on the
    # exact input (2-D line 1e6 from the origin) and against the longdouble path
    import mpmath
    import reference
    rng = np.random.default_rng(8)
    t = rng.uniform(0.0, 100.0, N)
    e = 1e-3 * rng.standard_normal(N)
    th = 0.3
    p = np.c_[t * np.cos(th) - e * np.sin(th), t * np.sin(th) + e * np.cos(th)] + 1e6
    t3 = rng.uniform(0.0, 100.0, N)
    u3 = np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8])
    q = t3[:, None] * u3 + 1e-3 * rng.standard_normal((N, 3)) + 1000.0
    uv = rng.uniform(-50.0, 50.0, (N, 2))
    a, b = np.array([1.0, 0.0, -0.1]), np.array([0.0, 1.0, 0.2])
    pl = uv[:, :1] * a + uv[:, 1:] * b + 1e-3 * rng.standard_normal((N, 1)) * np.cross(a, b) \
        + np.array([1000.0, -1000.0, 1000.0])
    got = (reference.least_squares_line(p), reference.least_squares_line(q),
           reference.least_squares_plane(pl))
    assert all("compensated" in g.message for g in got)
    with mpmath.workdps(40):
        c = [mpmath.fsum(mpmath.mpf(float(x)) for x in p[:, j]) / N for j in range(2)]
        Y = [(mpmath.mpf(float(a)) - c[0], mpmath.mpf(float(b)) - c[1]) for a, b in p]
        S = mpmath.matrix([[mpmath.fsum(y[i] * y[j] for y in Y) for j in range(2)]
                           for i in range(2)])
        E, Q = mpmath.eigsy(S)
        k = 0 if E[0] < E[1] else 1
        r = [y[0] * Q[0, k] + y[1] * Q[1, k] for y in Y]
        width = float(max(r) - min(r))
    assert got[0].straightness == pytest.approx(width, rel=1e-14, abs=0)
    assert np.allclose(got[0].point, [float(x) for x in c], rtol=1e-15, atol=0)
    _numpy_path(monkeypatch)
    want = (reference.least_squares_line(p), reference.least_squares_line(q),
            reference.least_squares_plane(pl))
    for g, w in zip(got, want):
        assert "extended" in w.message
        assert g.form_error == pytest.approx(w.form_error, rel=1e-13, abs=0)
        axis = (lambda z: z.normal) if w.normal is not None and len(w.point) == 3 else \
            (lambda z: z.direction)
        assert np.abs(np.subtract(axis(g), axis(w))).max() < 1e-13
        assert np.allclose(g.point, w.point, rtol=1e-14, atol=0)


def test_hull_of_points_on_the_edges_of_a_square(monkeypatch):
    # every point on the hull's boundary: the float filter decides none of the edge points,
    # the exact tests must (and the compiled chain defers to the exact one: collinear turns)
    from reference.solvers.circle.mic import _convex_hull_exact
    from reference.verifier.circle_mic import hull_outside
    t = np.arange(N // 4, dtype=float)
    L = float(N // 4)
    v = np.vstack([np.c_[t, 0 * t], np.c_[L + 0 * t, t], np.c_[L - t, L + 0 * t], np.c_[0 * t, L - t]])
    ps = PointSet(v)
    hull = _convex_hull_exact(ps, inside=(L / 2, L / 2))
    assert sorted(tuple(v[i]) for i in hull) == [(0.0, 0.0), (0.0, L), (L, 0.0), (L, L)]
    assert hull_outside(ps, hull).size == 0
    w = np.vstack([v, [[L / 3, -2.0**-40]]])
    assert hull_outside(PointSet(w), hull).tolist() == [len(v)]


def test_large_decimal_mic_with_repeated_rows():
    # repeated CSV rows are exact duplicates: the compiled hull path keeps one of each
    import reference
    v = np.round(_ring(N, 9), 4)
    v[N // 2:N // 2 + 50] = v[:50]
    text = tuple((f"{a:.4f}", f"{b:.4f}") for a, b in v)
    ps = validate_points(text, dim=2)
    res = reference.maximum_inscribed_circle(ps)
    assert res.certified, res.verification.reason
    want = reference.maximum_inscribed_circle(v[np.unique(v, axis=0, return_index=True)[1]])
    assert res.radius == pytest.approx(want.radius, rel=1e-12)


def test_large_mz_line_and_plane_agree_with_numpy(monkeypatch):
    import reference
    rng = np.random.default_rng(10)
    t = rng.uniform(0.0, 100.0, N)
    p = np.c_[t, 0.2 * t + 1e-3 * rng.standard_normal(N)] + 1000.0
    uv = rng.uniform(-50.0, 50.0, (N, 2))
    q = np.c_[uv, 0.1 * uv[:, 0] - 0.2 * uv[:, 1] + 1e-3 * rng.standard_normal(N)] + 500.0
    fs = ((reference.minimum_zone_line, p), (reference.minimum_zone_plane, q),
          (lambda z: reference.minimum_zone_line(z, direction="y"), p))
    got = [f(z) for f, z in fs]
    _numpy_path(monkeypatch)
    for g, (f, z) in zip(got, fs):
        assert g.certified, g.verification.reason
        w = f(z)
        assert (g.form_error, sorted(g.contacts)) == (w.form_error, sorted(w.contacts))
