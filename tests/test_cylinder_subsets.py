"""The 2-D minimum-zone lower bound of the verifier (``circle.mzc_lower_bound``, used by the
circle MZC verifier and by every first-order cylinder cell) computes its Lipschitz and
far-centre bounds only when a candidate is below the target.  Checked here against the
former implementation, kept below as the reference, on random subsets of several kinds
(noisy circles, lattice points with ties and duplicates, nearly collinear points, tiny and
huge scales, far offsets) and targets below, at and above the true bound: the same
candidates recomputed exactly, the same witness, the same answer to ``lower >= target``, a
lower bound never above the former one and equal to it whenever a candidate needed the
extra bounds; and a cylinder certificate verifies to the same verdict with either.
"""

from fractions import Fraction
import math

import numpy as np
import pytest

import reference
from reference.exact.numbers import U
from reference.exact.points import PointSet
from reference.verifier import circle as vcircle
from reference.verifier import cylinder as vcylinder
from reference.verifier.circle_geometry import (candidate_centres, candidate_distance_lower,
                                                exact_candidate_centre, exact_width_lower,
                                                far_width_lower, mzc_candidate_ids,
                                                strip_width_bounds, subset_intervals,
                                                width_bounds)


def former_mzc_lower_bound(ps, sub, C, target):
    """``mzc_lower_bound`` as it was before the lazy bounds (reference; unchanged code)."""
    origin = (float(ps.values[sub[0], 0]), float(ps.values[sub[0], 1]))
    X, Y = subset_intervals(ps, sub, origin)
    tri, p2 = mzc_candidate_ids(len(sub))
    CX, CY = candidate_centres(X, Y, tri, p2)
    lo, hi = width_bounds(CX, CY, X, Y)
    lip = vcircle._lipschitz_lower(ps, sub, C, origin, CX, CY)
    if lip is not None:
        lo = np.maximum(lo, lip)
    s_lo, s_hi, _ = strip_width_bounds(X, Y)
    lo = np.maximum(lo, 0.0)
    reach = float(np.nextafter(np.sqrt(np.maximum(X.lo ** 2, X.hi ** 2).max()
                                       + np.maximum(Y.lo ** 2, Y.hi ** 2).max()), np.inf)
                  * (1 + 4 * U))
    lo = np.maximum(lo, far_width_lower(s_lo, reach, candidate_distance_lower(X, Y, tri, p2)))
    redo = np.flatnonzero(~(lo >= target))
    info = {"candidates": int(lo.size), "candidates_exact": int(redo.size)}
    if redo.size > vcircle._MAX_EXACT_CANDIDATES:
        return None, {**info, "why": "too many"}
    pts = [ps.exact(i) for i in sub]
    nt = len(tri)
    best, best_w = None, math.inf
    for k in redo:
        ids = tri[k] if k < nt else p2[k - nt]
        c = exact_candidate_centre(pts, list(ids))
        if c is None:
            lo[k] = np.inf
            continue
        lo[k] = exact_width_lower(pts, c)
        if lo[k] < best_w:
            best, best_w = c, float(lo[k])
    lower = min(float(lo.min()) if lo.size else math.inf, s_lo)
    if best is not None:
        info["best"] = best
    return lower, info


def _subset(rng, kind, s):
    t = np.sort(rng.uniform(0, 2 * np.pi, s))
    if kind == "noisy":
        r = 1 + 1e-3 * rng.standard_normal(s)
        P = np.column_stack([r * np.cos(t), r * np.sin(t)])
    elif kind == "lattice":  # ties, duplicates, concyclic quadruples
        P = rng.integers(-3, 4, size=(s, 2)).astype(float)
    elif kind == "collinear":
        x = rng.uniform(-1, 1, s)
        P = np.column_stack([x, 1e-9 * rng.standard_normal(s)])
    elif kind == "arc":  # a short arc: centres far away, the strip nearly optimal
        a = rng.uniform(0, 0.05, s)
        P = np.column_stack([100 * np.cos(a), 100 * np.sin(a)]) + 1e-4 * rng.standard_normal((s, 2))
    else:
        P = rng.uniform(-1, 1, size=(s, 2))
    scale = 10.0 ** rng.choice([-8, 0, 0, 6])
    offset = rng.choice([0.0, 0.0, 1e8]) * scale
    return P * scale + offset


def _cases(n):
    rng = np.random.default_rng(20261218)
    kinds = ["noisy", "lattice", "collinear", "arc", "uniform"]
    for k in range(n):
        P = _subset(rng, kinds[k % len(kinds)], int(rng.integers(4, 11)))
        ps = PointSet(P)
        sub = vcircle.distinct_indices(ps, range(ps.n))
        if len(sub) < 4:
            continue
        c = P[sub].mean(axis=0) + rng.choice([0.0, 1e-3, 10.0]) * np.ptp(P, axis=0).max()
        C = (Fraction(float(c[0])), Fraction(float(c[1])))
        yield ps, sub, C, rng


def test_lazy_bounds_match_the_former_implementation():
    seen_lazy = seen_full = 0
    for ps, sub, C, rng in _cases(60):
        first, _ = former_mzc_lower_bound(ps, sub, C, -math.inf)
        for target in (-math.inf, first * (1 - 1e-6), first, first * (1 + 1e-3) + 1e-300):
            old, old_info = former_mzc_lower_bound(ps, sub, C, target)
            new, new_info = vcircle.mzc_lower_bound(ps, sub, C, target)
            assert (old is None) == (new is None)
            assert new_info["candidates"] == old_info["candidates"]
            assert new_info["candidates_exact"] == old_info["candidates_exact"]
            assert new_info.get("best") == old_info.get("best")
            if old is None:
                continue
            assert new <= old
            assert (new >= target) == (old >= target)
            if old_info["candidates_exact"]:
                assert new == old
                seen_full += 1
            else:
                seen_lazy += 1
    assert seen_lazy > 100 and seen_full > 25  # both paths were exercised


def test_a_cylinder_certificate_verifies_the_same_with_the_former_bound(monkeypatch):
    rng = np.random.default_rng(3)
    th, h = rng.uniform(0, 2 * np.pi, 100), rng.uniform(0, 30, 100)
    r = 10 * (1 + 1e-4 * np.cos(3 * th))
    P = np.column_stack([r * np.cos(th), r * np.sin(th), h])
    res = reference.minimum_zone_cylinder(P, max_cells=400)
    new = reference.verify(res.certificate, P)
    monkeypatch.setattr(vcylinder, "mzc_lower_bound", former_mzc_lower_bound)
    old = reference.verify(res.certificate, P)
    assert new.verdict == old.verdict and new.upper_bound == old.upper_bound
    assert new.lower_bound <= old.lower_bound
    assert res.certified and new.certified


@pytest.mark.parametrize("target", [-math.inf, 0.5])
def test_degenerate_subsets_agree(target):
    # four concyclic lattice points and a repeated pair: every candidate is degenerate or tied
    ps = PointSet(np.array([[1.0, 0], [0, 1], [-1, 0], [0, -1], [2, 0]]))
    C = (Fraction(0), Fraction(0))
    old, old_info = former_mzc_lower_bound(ps, list(range(5)), C, target)
    new, new_info = vcircle.mzc_lower_bound(ps, list(range(5)), C, target)
    assert new <= old and (new >= target) == (old >= target)
    assert new_info["candidates_exact"] == old_info["candidates_exact"]
