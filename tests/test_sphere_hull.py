"""The exact convex hull check of the maximum inscribed sphere (reference/verifier/sphere_hull.py).

The octree scan, the flat compiled scan and the numpy blocks must reach the same decisions
(they compute the same float filter, the octree on boxes too; whatever it leaves open is
decided in rationals), on valid hulls, forged ones, data with many points on a facet's plane
and decimal data, and as all-rational brute force at every scale (hypothesis);
``exact_in_hull3``'s float filter must agree with the all-rational test; and the maximum
inscribed sphere of 20,000 points (refused before: more than 5e7 facet-point tests) is
certified and equals the largest empty ball at a Voronoi vertex (scipy, floats).
"""

from __future__ import annotations

from fractions import Fraction
from unittest import mock

import numpy as np
import pytest
from scipy.spatial import ConvexHull, Delaunay, Voronoi, cKDTree

import reference
from reference.exact.points import PointSet
from reference.verifier import sphere_hull
from reference.verifier.sphere_geometry import _sub3
from reference.verifier.sphere_hull import _det3, exact_in_hull3, facet_scan, hull_problem

pytest.importorskip("numba")


def _shell(n, seed, r=10.0):
    rng = np.random.default_rng(seed)
    d = rng.standard_normal((n, 3))
    d /= np.linalg.norm(d, axis=1)[:, None]
    return np.array([5.0, -3.0, 2.0]) + (r + rng.normal(0, 1e-3, n))[:, None] * d


def _outward(v):
    """The hull's triangles, oriented outward (what the MI solver lists)."""
    h = ConvexHull(v)
    t = h.simplices.astype(np.intp)
    nrm = np.cross(v[t[:, 1]] - v[t[:, 0]], v[t[:, 2]] - v[t[:, 0]])
    flip = np.einsum("ij,ij->i", nrm, h.equations[:, :3]) < 0
    t[flip] = t[flip][:, [0, 2, 1]]
    return t


def _dome(n_cap, n_disk, seed):
    """A half shell on a flat disk: every disk point lies on the planes of the disk's facets
    (their orientations are exactly 0, left open by the filter)."""
    rng = np.random.default_rng(seed)
    d = rng.standard_normal((n_cap, 3))
    d /= np.linalg.norm(d, axis=1)[:, None]
    d[:, 2] = np.abs(d[:, 2]) + 1e-3
    a, rr = rng.uniform(0, 2 * np.pi, n_disk), np.sqrt(rng.uniform(0, 0.98, n_disk))
    disk = np.column_stack([rr * np.cos(a), rr * np.sin(a), np.zeros(n_disk)])
    return np.vstack([d, disk]) * 8.0


def _paths(ps, tris):
    """facet_scan by the octree, the flat compiled loop and the numpy blocks."""
    out = []
    for jit, tree in ((0, 0), (0, 1 << 62), (1 << 62, 1 << 62)):
        with mock.patch.object(sphere_hull, "_JIT_WORK", jit), \
                mock.patch.object(sphere_hull, "_TREE_WORK", tree):
            out.append(facet_scan(ps, tris))
    return out


def _both_paths(ps, tris, monkeypatch):
    """The octree and the flat loop must agree with the numpy blocks: the same verdict,
    the same facets proved to have a point inside (when nothing is outside), and an outside
    pair that is one (the first in order for the flat scans)."""
    tree, fast, slow = _paths(ps, tris)
    assert (tree[0] is None) == (slow[0] is None)
    if tree[0] is None:
        assert np.array_equal(tree[1], slow[1])
    else:
        o, a, b = (int(x) for x in tris[tree[0][0]])
        P0 = ps.exact(o)
        assert _det3(_sub3(ps.exact(a), P0), _sub3(ps.exact(b), P0),
                     _sub3(ps.exact(tree[0][1]), P0)) > 0
    return fast, slow


def _brute_scan(ps, tris):
    """Every sign in rationals."""
    out, inside = None, []
    for f, (i, j, k) in enumerate(tris.tolist()):
        P0 = ps.exact(i)
        A, B = _sub3(ps.exact(j), P0), _sub3(ps.exact(k), P0)
        d = [_det3(A, B, _sub3(ps.exact(t), P0)) for t in range(ps.n)]
        if out is None and any(x > 0 for x in d):
            out = (f, next(t for t, x in enumerate(d) if x > 0))
        inside.append(any(x < 0 for x in d))
    return out, np.array(inside)


def test_compiled_scan_matches_numpy_on_a_valid_hull(monkeypatch):
    v = _shell(3000, 0)
    ps, tris = PointSet(v), _outward(v)
    assert ps.n * len(tris) >= sphere_hull._JIT_WORK  # the compiled loop runs
    fast, slow = _both_paths(ps, tris, monkeypatch)
    assert fast[0] is None and slow[0] is None
    assert fast[1].all() and np.array_equal(fast[1], slow[1])
    assert hull_problem(ps, tris) is None


def test_forged_hulls_are_named_the_same_way(monkeypatch):
    v = _shell(3000, 1)
    ps, tris = PointSet(v), _outward(v)
    flipped = tris.copy()
    flipped[7] = flipped[7][[0, 2, 1]]
    fast, slow = _both_paths(ps, flipped, monkeypatch)
    assert fast[0] == slow[0] and fast[0][0] == 7
    assert "not shared by exactly two facets" in hull_problem(ps, flipped)  # edges first
    # the hull of all points but one, listed for all: that point is outside some facet
    far = int(np.argmax(np.linalg.norm(v - v.mean(axis=0), axis=1)))
    rest = np.delete(np.arange(ps.n), far)
    partial = rest[_outward(v[rest])]
    fast, slow = _both_paths(ps, partial, monkeypatch)
    assert fast[0] == slow[0] and fast[0][1] == far
    assert f"point {far} lies outside hull facet" in hull_problem(ps, partial)


def test_points_on_a_facet_plane_are_decided_in_rationals(monkeypatch):
    v = _dome(2000, 1000, 2)
    ps, tris = PointSet(v), _outward(v)
    assert ps.n * len(tris) >= sphere_hull._JIT_WORK
    fast, slow = _both_paths(ps, tris, monkeypatch)
    assert fast[0] is None and slow[0] is None and fast[1].all() and slow[1].all()
    assert hull_problem(ps, tris) is None
    # the disk points sit exactly on the disk facets' plane: nudging one below it by one
    # ulp puts it outside those facets, and both paths find it
    w = v.copy()
    i = 2000 + int(np.argmin(np.abs(v[2000:, 0]) + np.abs(v[2000:, 1])))
    w[i, 2] = -np.nextafter(0.0, 1.0)
    ps2 = PointSet(w)
    fast, slow = _both_paths(ps2, tris, monkeypatch)
    assert fast[0] is not None and fast[0] == slow[0] and fast[0][1] == i


def test_small_hulls_against_all_rational_signs():
    rng = np.random.default_rng(3)
    for trial in range(6):
        v = np.round(rng.normal(size=(30, 3)) * 4) / 4  # a coarse grid: many ties
        v = np.unique(v, axis=0)
        ps, tris = PointSet(v), _outward(v)
        want = _brute_scan(ps, tris)
        got = facet_scan(ps, tris)
        assert got[0] == want[0] and np.array_equal(got[1], want[1]), trial
        bad = tris.copy()
        bad[trial] = bad[trial][[1, 0, 2]]
        want = _brute_scan(ps, bad)
        got = facet_scan(ps, bad)
        assert got[0] == want[0] is not None, trial  # (the scan stops at the first one)


def test_decimal_points_carry_their_representation_error():
    v = _shell(150, 4)
    text = tuple(tuple(f"{x:.6f}" for x in row) for row in v)
    ps = PointSet(np.array([[float(x) for x in row] for row in text]), text)
    tris = _outward(ps.values)
    assert ps.representation_error() > 0
    # the compiled loops on a small set: the octree's boxes are widened by the error
    for out, inside in _paths(ps, tris):
        assert out is None and inside.all()
    assert _brute_scan(ps, tris)[0] is None
    # a point moved just outside a facet's plane is found on its decimal text
    f = 5
    i, j, k = tris[f]
    nrm = np.cross(ps.values[j] - ps.values[i], ps.values[k] - ps.values[i])
    cen = (ps.values[i] + ps.values[j] + ps.values[k]) / 3 + 1e-4 * nrm / np.linalg.norm(nrm)
    rows = list(text) + [tuple(f"{x:.6f}" for x in cen)]
    ps2 = PointSet(np.array([[float(x) for x in r] for r in rows]), tuple(rows))
    want = _brute_scan(ps2, tris)[0]
    assert want is not None and want[1] == ps2.n - 1
    for out, _ in _paths(ps2, tris):
        assert out is not None and out[1] == ps2.n - 1


def test_exact_in_hull_filter_agrees_with_rationals():
    v = _shell(300, 5)
    ps, tris = PointSet(v), _outward(v)
    rng = np.random.default_rng(6)

    def brute(X):
        for i, j, k in tris.tolist():
            p0 = ps.exact(i)
            if _det3(_sub3(ps.exact(j), p0), _sub3(ps.exact(k), p0), _sub3(X, p0)) > 0:
                return False
        return True

    # points near the surface (just in and just out), the centre, and hull vertices
    c = v.mean(axis=0)
    for t in list(rng.integers(0, ps.n, 12)):
        for s in (Fraction(1) - Fraction(1, 10**9), Fraction(1), Fraction(1) + Fraction(1, 10**9)):
            X = tuple(Fraction(a) + s * (Fraction(b) - Fraction(a)) for a, b in zip(c, v[t]))
            assert exact_in_hull3(ps, tris, X) == brute(X)
    X = tuple(Fraction(a) for a in c) + ()
    assert exact_in_hull3(ps, tris, X) and brute(X)


def test_mi_sphere_of_20000_points_is_certified_at_the_largest_voronoi_ball():
    v = _shell(20_000, 7)
    res = reference.maximum_inscribed_sphere(v)
    assert res.verdict.value == "certified", res.verification.reason
    # beyond the former limit (5e7 tests), and the octree scan runs
    assert len(res.certificate.witness["hull"]) * 20_000 > max(5e7, sphere_hull._TREE_WORK)
    # independent: the largest empty ball at a Voronoi vertex inside the hull (floats)
    vor = Voronoi(v)
    X = vor.vertices[Delaunay(v).find_simplex(vor.vertices) >= 0]  # in the hull
    best = float(cKDTree(v).query(X)[0].max())
    assert res.radius == pytest.approx(best, rel=1e-12)
    assert reference.verify(res.certificate, v).verdict.value == "certified"


def test_a_degenerate_facet_is_refused():
    # a cube's corners plus the midpoint m of the edge a-b: the hull listed with the two
    # triangles over a-b split at m and a degenerate triangle (a, m, b) closing the surface
    # (every edge paired, no point outside any plane: the degenerate plane is 0 for all)
    cube = np.array([[x, y, z] for x in (0.0, 2.0) for y in (0.0, 2.0) for z in (0.0, 2.0)])
    v = np.vstack([cube, [[1.0, 0.0, 0.0]]])  # m = 8, on the edge from 0 to 4
    tris = _outward(cube)
    a, b, m = 0, 4, 8
    keep, split = [], []
    for t in tris.tolist():
        for r in range(3):
            i, j, k = t[r], t[(r + 1) % 3], t[(r + 2) % 3]
            if (i, j) == (b, a):
                split = [[b, m, k], [m, a, k]]
                break
        else:
            keep.append(t)
    forged = np.array(keep + split + [[a, m, b]])
    assert len(split) == 2
    why = hull_problem(PointSet(v), forged)
    assert why == f"hull facet {(a, m, b)} is degenerate (collinear points)"
    # (the former check compared a list with a tuple and never fired: this hull passed)


# --------------------------------------------------------------- hostile scales (hypothesis)


from hypothesis import example, given, strategies as st  # noqa: E402

_SCALES = (2.0 ** -480, 1e-140, 1.0, 3e7, 1e140)  # the supported range is 1e-150 .. 1e150


@st.composite
def _hull_data(draw):
    """8-14 points: a scale across the float range, a large offset (most of the digits in
    the offset, little left for the shape), small integers or floats, repeated coordinates
    (points on one facet's plane), and a sign."""
    scale = draw(st.sampled_from(_SCALES))
    n = draw(st.integers(8, 14))
    ints = draw(st.booleans())
    elem = st.integers(-6, 6).map(float) if ints else st.floats(-6, 6, allow_nan=False)
    P = np.array(draw(st.lists(st.tuples(elem, elem, elem), min_size=n, max_size=n)))
    off = draw(st.sampled_from((0.0, 1.0, 1e6, 2.0 ** 40)))
    sign = draw(st.sampled_from((1.0, -1.0)))
    return sign * (P + off) * scale


def _hull_or_none(v):
    v = np.unique(v, axis=0)
    if v.shape[0] < 5 or not np.all(np.isfinite(v)):
        return None
    try:
        return v, _outward(v)
    except Exception:  # qhull: flat or degenerate input, nothing to check
        return None


@given(_hull_data(), st.integers(0, 10**6))
@example(v=np.array([[0.0, 0, 0], [0, 0, 0], [0, 0, 0], [0, 0, 0], [0, 0, 1.43100337e-138],
                     [0, 1, 0], [0, 1, 1], [1, 0, 0]]), seed=0)  # found by the fuzz profile
def test_filter_decisions_are_the_rational_ones_at_every_scale(v, seed):
    got = _hull_or_none(v)
    if got is None:
        return
    v, tris = got
    ps = PointSet(v)
    rng = np.random.default_rng(seed)
    bad = tris.copy()
    f = int(rng.integers(len(bad)))
    bad[f] = bad[f][[1, 0, 2]]  # one facet turned inside out
    for T in (tris, bad):
        want = _brute_scan(ps, T)
        for out, inside in _paths(ps, T):  # the octree, the compiled loop, numpy
            assert (out is None) == (want[0] is None)
            if out is None:
                assert np.array_equal(inside, want[1])
            else:  # a pair the filter proved outside (not always the first one in order:
                # the float pass stops there before the open pairs are done in rationals)
                o, a, b = (int(x) for x in T[out[0]])
                P0 = ps.exact(o)
                assert _det3(_sub3(ps.exact(a), P0), _sub3(ps.exact(b), P0),
                             _sub3(ps.exact(out[1]), P0)) > 0
    # exact points: hull vertices, and rational points near a facet (in and out)
    i, j, k = (int(t) for t in tris[f])
    G = [Fraction(a) for a in v.mean(axis=0)]
    for eps in (Fraction(-1, 10**12), Fraction(0), Fraction(1, 10**12)):
        X = tuple((Fraction(v[i][m]) + Fraction(v[j][m]) + Fraction(v[k][m])) / 3
                  + eps * (Fraction(v[i][m]) - G[m]) for m in range(3))
        brute = all(_det3(_sub3(ps.exact(int(a)), ps.exact(int(o))),
                          _sub3(ps.exact(int(b)), ps.exact(int(o))),
                          _sub3(X, ps.exact(int(o)))) <= 0 for o, a, b in tris.tolist())
        assert exact_in_hull3(ps, tris, X) == brute
