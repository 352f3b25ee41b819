"""The sharp sub-boxes' bound of the cylinder verifier (``cylinder_lp.sharp_lower``) takes
its least vertex value in integers over one common denominator
(``_vertex_min_integers``).  Checked here against the former rational loop, kept below as
the reference: the same rational on the sharp cells of solver certificates (MZ and MC) and
on random inputs (float weights, rational ``p/q`` weights, zero weights, zero totals,
splits outside the box), and ``None`` past the denominator limit.
"""

from __future__ import annotations

from fractions import Fraction
from itertools import product
import math

import numpy as np
import pytest

import reference
from reference.exact.points import PointSet
from reference.verifier import cylinder as vcyl
from reference.verifier import cylinder_lp as vl
from reference.verifier.cylinder_cells import _float_up, _up, _up_square, cell_coordinates

from test_cylinder_fast_cells import _cylinder   # the bench's lobed cylinder


def former_sharp(ell, ups, P, h, T, sharp, mc):
    """``cylinder_lp._sharp`` as it was: rationals throughout."""
    split, duals = sharp
    hw = (h, h, T, T)
    c = [min(max(x, -b), b) for x, b in zip(split, hw)]
    grid = [(-b, ck, b) for b, ck in zip(hw, c)]
    s2 = vl.float_up(vl.SQRT2_HI)
    pmax = max(vl._norm_up(x, y) for x, y, _ in P)
    wmax = max(_float_up(abs(w)) for _, _, w in P)
    K = _up(_up(_up(pmax + _up(s2 * float(h))) + _up(wmax * _up(s2 * float(T)))) / 2)
    if not mc:
        ms = [u[2] for u in ups if u is not None]
        if not ms:
            return None
        half_m = _up(0.5 / float(min(ms)))

    def Q(t):
        t0, t1, t2, t3 = (abs(float(x)) for x in t)
        tt = _up(_up_square(t2) + _up_square(t3))
        val = _up(K * tt)
        if not mc:
            sq = _up(vl._norm_up(t0, t1) + _up(wmax * _up(math.sqrt(tt))))
            val = _up(val + _up(_up_square(sq) * half_m))
        return Fraction(val)

    lows = vl._dyadic(ell, hw, False)
    highs = None if mc else vl._dyadic([u[:2] if u is not None else None for u in ups], hw, True)
    best = None
    for k, (yw, zw) in enumerate(duals):
        a = vl._affine(lows, yw)
        if a is None:
            return None
        if not mc:
            b = vl._affine([u or (0, (0, 0, 0, 0)) for u in highs],
                           [z if u is not None else 0 for z, u in zip(zw, highs)])
            if b is None:
                return None
            a = (a[0] - b[0], [p - q for p, q in zip(a[1], b[1])])
        a0, g = a
        for v in product(*[(1, 2) if k >> b & 1 else (0, 1) for b in range(4)]):
            t = tuple(grid[b][v[b]] for b in range(4))
            val = a0 + sum(gb * tb for gb, tb in zip(g, t) if gb) - Q(t)
            best = val if best is None else min(best, val)
    return best


@pytest.mark.parametrize("method", ["MZ", "MC"])
def test_sharp_cells_of_certificates_bound_the_same(method):
    P = _cylinder(1000, 0)
    solve = (reference.minimum_zone_cylinder if method == "MZ"
             else reference.minimum_circumscribed_cylinder)
    res = solve(P, max_cells=400)
    ps = PointSet(P)
    C, _ = vcyl._read_axis(res.certificate.claim, ps)
    cells, _ = vcyl._read_cells(res.certificate.witness, ps.n, mc=method == "MC")
    seen = 0
    for c in cells:
        if c[7] is None or c[7][4] is None:
            continue
        pts, sin_hi, omc_hi = cell_coordinates(ps, c, C)
        T = vl._tilt_bound(sin_hi, omc_hi)
        Pm, ell, ups = vl._linear_model(pts, *c[7][0])
        args = (ell, ups, Pm, c[7][1], T, c[7][4], method == "MC")
        assert vl.sharp_lower(*args) == former_sharp(*args)
        seen += 1
    assert seen >= 1 and res.certified


def _random_case(rng, mc, rational):
    s = int(rng.integers(3, 9))
    ang = rng.uniform(0, 2 * np.pi, s)
    r = 1 + 1e-3 * rng.standard_normal(s)
    pts = [(Fraction(float(a)), Fraction(float(b)), Fraction(float(w)))
           for a, b, w in zip(r * np.cos(ang), r * np.sin(ang), rng.uniform(-2, 2, s))]
    P, ell, ups = vl._linear_model(pts, Fraction(0), Fraction(0))

    def weights():
        w = rng.uniform(0, 1, s) * (rng.uniform(0, 1, s) < 0.6)
        if rational:
            return tuple(Fraction(int(x * 1000), int(rng.integers(1, 97))) for x in w)
        return tuple(Fraction(float(x)) for x in w)

    duals = tuple((weights(), () if mc else weights()) for _ in range(vl.SUBBOXES))
    h = Fraction(float(10.0 ** rng.uniform(-6, -3)))
    T = Fraction(float(10.0 ** rng.uniform(-5, -3)))
    if rational:
        h = Fraction(1, int(rng.integers(1000, 10 ** 6)))
    split = tuple(Fraction(float(x)) for x in rng.uniform(-2, 2, 4) * float(T))
    return ell, ups, P, h, T, (split, duals), mc


@pytest.mark.parametrize("mc", [False, True])
@pytest.mark.parametrize("rational", [False, True])
def test_random_inputs_bound_the_same(mc, rational):
    rng = np.random.default_rng(17 + 2 * mc + rational)
    values = 0
    for _ in range(25):
        args = _random_case(rng, mc, rational)
        got, want = vl.sharp_lower(*args), former_sharp(*args)
        assert got == want
        values += got is not None
    assert values >= 3   # both the values and the refusals (a zero total) were compared


def test_a_huge_common_denominator_is_refused():
    rng = np.random.default_rng(3)
    ell, ups, P, h, T, (split, duals), mc = _random_case(rng, False, False)
    primes = [p for p in range(3, 60000, 2) if all(p % q for q in range(3, int(p ** 0.5) + 1, 2))]
    y = tuple(Fraction(1, primes[k]) for k in range(len(ell)))
    duals = ((y, y),) * vl.SUBBOXES
    big = split[:3] + (Fraction(1, math.prod(primes[-5000:])),)   # ~79,000 bits
    assert vl.sharp_lower(ell, ups, P, h, T, (big, duals), mc) is None
    assert former_sharp(ell, ups, P, h, T, (split, duals), mc) == \
        vl.sharp_lower(ell, ups, P, h, T, (split, duals), mc)
