"""Verifier of cylinder brackets: ``cylinder.MZ``, ``cylinder.MC`` (docs/cylinders.md).

Cylindricity (ISO 12180-1 3.3.2 minimum zone; ISO 14405 / ASME Y14.5.1M 5.4.3 minimum
circumscribed cylinder) is not a convex problem; no exact algorithm is implemented.  A
certificate states a *bracket* ``lower <= optimum <= upper`` which this module proves on the
exact input, calling no solver:

**Upper bound** (the claimed zone).  An axis through the exact point ``C`` (offsets from the
data point ``origin``) along the exact direction ``A``, and exact radii.  Every squared
distance ``|(p - C) x A|^2 / |A|^2`` (Lagrange's identity) is bounded in outward-rounded
interval arithmetic relative to a data point; the points that may be the farthest or the
nearest are decided in rationals.  MZ: ``r_inner^2 <= d^2 <= r_outer^2`` for every point;
MC: ``d^2 <= radius^2``.  The contacts must be exactly the farthest (and nearest) points.

**Lower bound** (the witness cells).  Line directions are the union of three cube faces:
every direction has a largest component, and scaled to make it ``+1`` the other two lie in
``[-1, 1]^2``.  A cell is a dyadic square ``(face, level, i, j)`` of side ``2**(1-level)``
of one face; the cells must cover the three faces (checked exactly on the quadtree).  Each
cell names a rational unit direction ``u0`` (the inverse stereographic image of exact ``X,
Y``: ``(2X, 2Y, 1 - X^2 - Y^2) / (1 + X^2 + Y^2)``) and a subset ``S`` of the points.
The cells' geometry below (directions, frames, angles, projections, the cover of the faces)
is computed in :mod:`reference.verifier.cylinder_cells`.

*Angle.*  The cone ``{v : u0.v >= cos(d) |v|}`` is convex; if the four corner vectors of
the square have ``sigma u0.c >= cos(d) |c|`` for one sign ``sigma``, every direction of the
square (a convex combination of the corners) is within the angle ``d`` of ``sigma u0``.

*Displacement.*  For a direction ``u`` at angle ``t <= d`` from ``u0``, the rotation ``R``
about an axis through the point ``o`` perpendicular to both, taking ``u`` to ``u0``, maps a
cylinder of direction ``u`` to one of direction ``u0`` with the same radii.  Write ``p - o =
z u0 + w`` (``w`` perpendicular to ``u0``); Rodrigues' formula gives the component of ``R(p
- o) - (p - o)`` perpendicular to ``u0`` as ``z sin(t) + beta (1 - cos t)`` along one unit
vector (``|beta| <= |w|``), so the projections on the plane normal to ``u0`` move by at most
``e_i = |z_i| sin(d) + |w_i| (1 - cos(d))``.

*Bound.*  For every axis of direction ``u``: the zone width of ``S`` is at least the 2-D
minimum-zone width of ``S`` projected along ``u0`` minus ``2 max e_i`` (distances are
1-Lipschitz in the points); the circumscribed radius at least the projected MCC minus ``max
e_i``.  The projection uses the rational orthonormal frame of a Householder reflection, so
the projected points are exact; for the MZ they are rounded to floats for the circle
kernels (``mzc_lower_bound``: every circumcentre, every 2-2 bisector crossing and the strip
at infinity), and twice the rounding is subtracted too.  ``S`` is a subset of the data, so
(monotonicity) the cell's bound holds for all the points; the least bound over the cells is
a lower bound on the optimum over every direction.

*LP cells.*  A cell with an eighth entry (an LP part) is bounded instead by the second-order
bound of :mod:`reference.verifier.cylinder_lp` (tilt and offset as variables of a linear
model with a quadratic remainder, its minimum bounded by the certificate's weights, checked
exactly; convexity beyond the box of offsets and a far-offset exclusion).

Certified iff ``upper - lower <= slack`` with the circle verifiers' data-relative slack
``1e-12 min(value, D) + 64 u D`` (``D`` the data's diameter); else ``undecided`` with both
bounds.  Limits (:data:`MAX_CELLS`, :data:`MAX_CELL_SUBSET`, :data:`MAX_LEVEL`,
:data:`CELL_BUDGET`) answer ``undecided`` fast beyond them.
"""

from __future__ import annotations

from fractions import Fraction
from itertools import combinations
import math

import numpy as np

from reference._errors import CertificateFormatError
from reference.exact.interval import Interval
from reference.exact.numbers import float_down, float_up, MAX_COORDINATE, TINY, U
from reference.exact.points import PointSet
from reference.verifier.certificate import (Certificate, register_verifier, Verdict,
                                            Verification)
from reference.verifier.circle_geometry import mzc_interval_lower_many
from reference.verifier.cylinder_cells import (_float_up, _up, _up_square, cell_coordinates,
                                               covers_faces, project_cell, project_cell_floats)
# re-exported: tests/test_cone_lp.py imports it from here
from reference.verifier.cylinder_lp import lp_cell_lower, read_lp
from reference.verifier.circle import (closing_target, distinct_indices, gap_closed,
                                       mec_exact_lower, mzc_lower_bound, slack_of)
from reference.verifier.flat_claims import (check_index, check_indices, claim_field,
                                            claim_number, claim_numbers)


#: most cells a certificate may list (each costs one exact projection and a 2-D bound:
#: about 5 ms for an MZ cell of 8-10 points, 15-25 ms for 14-16, so 1000 cells verify in
#: 5-25 s)
MAX_CELLS = 1000


#: deepest quadtree level of a cell (side ``2**(1 - level)``)
MAX_LEVEL = 60


#: most points in one cell's subset (MZ: ``O(s^4)`` candidates; MC: ``O(s^3)`` triples)
MAX_CELL_SUBSET = 24


#: most ``sum over cells of s^4`` (the MZ candidate work)
CELL_BUDGET = 60_000_000


#: most MZ candidates recomputed in rationals over all the cells together; past it the
#: remaining cells keep their interval lower bounds (still rigorous, only weaker), so a
#: certificate whose claim no cell can reach costs no more than this
MAX_EXACT_CANDIDATES_TOTAL = 20_000


#: most exact smallest circles (pairs and triples of a cell's subset, about 0.2 ms each)
#: an MC certificate may ask for, over all its cells
MC_BUDGET = 50_000


#: most points decided in rationals for the zone's extremes (the rest: interval bound)
MAX_EXACT_EXTREMES = 20_000


# ------------------------------------------------ reading cells (geometry: cylinder_cells)

def read_cell(c, n: int, mc: bool = False):
    """``(face, level, i, j, X, Y, subset, lp)`` from a witness cell ``[face, level, i, j, X,
    Y, subset]`` or, for an LP cell (:mod:`reference.verifier.cylinder_lp`), ``[..., subset,
    lp]``; ``lp`` is ``None`` for a first-order cell."""
    if isinstance(c, (str, bytes)) or len(c) not in (7, 8):
        raise CertificateFormatError("a cell is [face, level, i, j, X, Y, subset] or "
                                     "[face, level, i, j, X, Y, subset, lp]")
    f, k, i, j = c[0], c[1], c[2], c[3]
    for name, x in (("face", f), ("level", k), ("i", i), ("j", j)):
        if isinstance(x, bool) or not isinstance(x, int):
            raise CertificateFormatError(f"cell {name} must be an integer; got {x!r}")
    if not (0 <= f < 3 and 0 <= k <= MAX_LEVEL and 0 <= i < (1 << k) and 0 <= j < (1 << k)):
        raise CertificateFormatError(f"cell ({f}, {k}, {i}, {j}) is not a square of a face "
                                     f"(levels 0..{MAX_LEVEL})")
    X, Y = claim_number(c[4], "cell X"), claim_number(c[5], "cell Y")
    sub = check_indices(c[6], n, "cell subset", limit=4 * MAX_CELL_SUBSET)
    lp = read_lp(c[7], len(sub), mc) if len(c) == 8 else None
    return f, k, i, j, X, Y, sub, lp


def lp_lower(ps: PointSet, cell, o, V: float, mc: bool) -> float:
    """The LP cell's bound (:func:`reference.verifier.cylinder_lp.lp_cell_lower`) over the
    axes whose direction is in the cell, about the claimed axis point ``o``.

    Examples
    --------
    Four points of a unit circle at heights 0 and 1 (a cylinder of radius 1 along ``e_z``,
    whose frame is ``-e_x, e_y``), a small cell about ``e_z``, uniform weights:

    >>> import numpy as np
    >>> ring = [[1, 0], [0, 1], [-1, 0], [0, -1]]
    >>> ps = PointSet(np.array([[x, y, z] for z in (0.0, 1.0) for x, y in ring]))
    >>> lp = ((Fraction(0), Fraction(0)), Fraction(1, 1000), (((1,) * 8, ()),) * 5, None)
    >>> cell = (2, 12, 2048, 2048, Fraction(0), Fraction(0), list(range(8)), lp)
    >>> 0.99 < lp_lower(ps, cell, [Fraction(0)] * 3, 1.0, True) <= 1.0
    True
    """
    got = cell_coordinates(ps, cell, o)
    if got is None:
        return -math.inf
    return lp_cell_lower(got[0], cell[7], got[1], got[2], V, mc)


def mz_cell_lower(ps: PointSet, cell, o, target: float):
    """Rigorous float lower bound on the zone width of the cell's subset over every axis
    whose direction lies in the cell (``-inf`` when not established; ``target`` only
    decides which candidates are computed exactly: ``-inf`` for none), and the number of
    candidates computed exactly: ``(lower, exact)``."""
    pr = project_cell(ps, cell, o)
    if pr is None:
        return -math.inf, 0
    xy, eps = pr
    fl = [(float(x), float(y)) for x, y in xy]
    # the rounding of each projected point to floats, bounded above in directed floats
    rnd = Fraction(max(_up(math.sqrt(_up(_up_square(_float_up(abs(x - Fraction(a))))
                                         + _up_square(_float_up(abs(y - Fraction(b)))))))
                       for (x, y), (a, b) in zip(xy, fl)))
    if not all(math.isfinite(a) and math.isfinite(b) for a, b in fl):
        return -math.inf, 0
    ps2 = PointSet(np.array(fl, dtype=np.float64).reshape(-1, 2))
    sub2 = distinct_indices(ps2, range(ps2.n))
    if len(sub2) < 4:
        return 0.0, 0  # three points lie on one circle (or one line): a width of 0 is possible
    lose = 2 * (eps + rnd)
    lower, info = mzc_lower_bound(ps2, sub2, (Fraction(0), Fraction(0)),
                                  float_up(Fraction(target) + lose) if math.isfinite(target)
                                  else target)
    if lower is None or not math.isfinite(lower):
        return -math.inf, int(info.get("candidates_exact", 0))
    return float_down(Fraction(lower) - lose), int(info.get("candidates_exact", 0))


def mz_cells_lower_fast(ps: PointSet, cells, o, target: float) -> dict:
    """:func:`mz_cell_lower` of many first-order cells at once, for the cells it can settle
    without exact candidates: ``{position in cells: lower}``; the others are left out (the
    caller runs :func:`mz_cell_lower` on them).

    Per cell the same bound: the projection's correctly rounded floats and displacement
    bound ``eps`` (:func:`project_cell_floats`: integers, no rationals, the rounding bound
    ``rnd`` from ulps), then the interval stage of
    :func:`reference.verifier.circle.mzc_lower_bound` on every cell with ``s`` distinct
    points at once (:func:`reference.verifier.circle_geometry.mzc_interval_lower_many`:
    elementwise, each cell from its own intervals).  A cell is settled when every
    candidate's bound is at least ``target + 2 (eps + rnd)`` rounded up (``mz_cell_lower``'s
    threshold): then that function computes no candidate exactly and returns ``min(cand,
    strip) - 2 (eps + rnd)`` rounded down, as here.  Cells with duplicate projected points,
    fewer than 4, a non-finite float or a bound below the threshold are left out.

    Examples
    --------
    Twelve points at radii 1 and 1.01 about ``e_z``, two cells about ``e_z`` (the second's
    subset repeats a point: left out):

    >>> t = np.random.default_rng(0).uniform(0, 2 * np.pi, 12)
    >>> r = 1 + 0.01 * (np.arange(12) % 2)
    >>> ps = PointSet(np.array([[q * np.cos(a), q * np.sin(a), a % 2] for q, a in zip(r, t)]))
    >>> cells = [(2, 20, 2 ** 19, 2 ** 19, Fraction(0), Fraction(0), list(range(12))),
    ...          (2, 20, 2 ** 19, 2 ** 19, Fraction(0), Fraction(0), [0, 1, 2, 3, 3])]
    >>> got = mz_cells_lower_fast(ps, cells, [Fraction(0)] * 3, 0.009)
    >>> slow = mz_cell_lower(ps, cells[0], [Fraction(0)] * 3, 0.009)[0]
    >>> sorted(got), 0.009 < got[0] <= 0.01, abs(got[0] - slow) < 1e-15
    ([0], True, True)
    """
    groups = {}
    for pos, c in enumerate(cells):
        if len(c) > 7 and c[7] is not None:
            continue  # an LP cell: not a first-order bound
        pr = project_cell_floats(ps, c, o)
        if pr is None:
            continue
        xy, eps, rnd = pr
        if not (np.all(np.isfinite(xy)) and math.isfinite(eps)):
            continue
        if xy.shape[0] < 4 or len(set(map(tuple, xy.tolist()))) < xy.shape[0]:
            continue  # mz_cell_lower removes duplicates; a cell of <= 3 points is worth 0
        lose = 2 * (Fraction(eps) + Fraction(rnd))
        need = float_up(Fraction(target) + lose) if math.isfinite(target) else target
        groups.setdefault(xy.shape[0], []).append((pos, xy, lose, need))
    out = {}
    for s, every in groups.items():
        per = max(1, _BATCH_CANDIDATES // (math.comb(s, 3) + 3 * math.comb(s, 4)))
        for first in range(0, len(every), per):
            rows = every[first:first + per]
            A = np.stack([r[1] for r in rows], axis=-1)          # (s, 2, m)
            X = Interval(A[:, 0]) - Interval(A[:1, 0])          # each cell about its point 0
            Y = Interval(A[:, 1]) - Interval(A[:1, 1])
            _settle(rows, *mzc_interval_lower_many(X, Y), out)
    return out


#: most candidate centres of one batch of cells (each array of them a few megabytes, also
#: for 1000 cells of 24 points)
_BATCH_CANDIDATES = 1 << 19


def _settle(rows, cand, strip, out):
    """The cells of ``rows`` whose every candidate reaches their threshold, into ``out``."""
    for (pos, _, lose, need), c_lo, s_lo in zip(rows, cand, strip):
        lower = min(float(c_lo), float(s_lo))
        if c_lo >= need and math.isfinite(lower):
            out[pos] = float_down(Fraction(lower) - lose)


def mc_cell_lower(ps: PointSet, cell, o) -> tuple[float, int]:
    """Rigorous float lower bound on the circumscribed radius of the cell's subset over every
    axis whose direction lies in the cell: the largest exact smallest enclosing circle of a
    pair or triple of the projected subset, minus the displacement bound."""
    pr = project_cell(ps, cell, o)
    if pr is None:
        return -math.inf, 0  # no bound: the pair every cell bound is (bound, exact count)
    xy, eps = pr
    best = 0.0
    for m in (2, 3):
        for ids in combinations(range(len(xy)), m):
            best = max(best, mec_exact_lower([xy[t] for t in ids]))
    return float_down(Fraction(best) - eps), 0


# ------------------------------------------------------------------ the claimed zone

def _float_candidates(ps: PointSet, C, An):
    """The float filter of :func:`axis_extremes`: ``(top, bot)``, supersets of the points
    that may attain the largest and the least ``s = |(p - C) x An|^2``, or ``None`` when a
    float is not finite (the caller then takes the interval path).

    One float pass computes ``s^`` and a bound ``e`` with ``|s^_i - s_i| <= e`` for every
    point; a point attaining the true maximum has ``s^_i >= s_i - e >= s_j - e >= s^_j - 2e``
    for every ``j``, so ``top = {s^_i >= max s^ - 2e}`` holds every maximiser (likewise
    ``bot = {s^_i <= min s^ + 2e}``).  The bound (``u = 2^-53``; every float operation
    errs by a relative ``u``, products also by an absolute ``eta = 2^-1074`` below the
    normal range; sums and differences are exact there):

    * ``X^_j = fl(fl(v_j - o_j) - c_j)`` with ``o`` the float data point 0, ``c_j`` the
      float nearest to the exact ``C_j - o_j`` (``|c_j - (C_j - o_j)| <= dc_j``, computed
      exactly), ``v`` the float within ``rep`` (:meth:`PointSet.representation_error`) of
      the exact ``V``: with ``t = fl(v - o)``, ``X^ - X = (t - (v - o)) + (v - V) + ((C -
      o) - c) + delta (t - c)``, so ``|X^_j - X_j| <= E_j = rep + dc_j + u/(1-u) (max|t_j|
      + max|X^_j|)``;
    * ``c^ = fl(fl(X^_p a^_q) - fl(X^_q a^_p))`` with ``a^_k`` the float nearest to the
      exact ``An_k`` (``|An_k| <= 1``, so ``|a^_k| <= 1``; ``|a^_k - An_k| <= da``): ``|c^ -
      c| <= e_c = 2 Em + 2 (Xm + Em) da + 2u Xm + u (1+2u) Cm + 2 eta`` (``Em, Xm, Cm``
      the maxima of ``E_j``, ``|X^_j|`` and ``|c^|`` over the points and components);
    * ``s^ = fl(fl(c^_1^2 + c^_2^2) + c^_3^2)``: ``|c^_k^2 - c_k^2| <= e_c (2 Cm + e_c)``
      and the three squares and two sums add at most ``3u (1+u)^2 3 Cm^2 + 3 eta``;

    ``e`` is their sum times ``1.01`` (absorbing the second-order terms) plus ``TINY``;
    the thresholds ``max s^ - 2e``, ``min s^ + 2e`` are rounded outward by one ulp.  The
    pass runs in blocks of :data:`_FILTER_BLOCK` rows: each element's operations are those
    of the whole-array formulas, the maxima the largest of the blocks' maxima."""
    v = ps.values
    o = v[0]
    eta = 2.0 ** -1074
    rep = ps.representation_error()
    try:
        c = [float(C[j] - Fraction(float(o[j]))) for j in range(3)]
    except OverflowError:
        return None
    dc = max(float_up(abs(Fraction(c[j]) - (C[j] - Fraction(float(o[j]))))) for j in range(3))
    ah = [float(t) for t in An]
    da = max(float_up(abs(Fraction(ah[k]) - An[k])) for k in range(3))
    n = v.shape[0]
    sh = np.empty(n)
    tmax, xmax, cmax = [], [], []
    with np.errstate(over="ignore", invalid="ignore"):
        # in blocks of rows that stay in cache: the same operations on each element, the
        # maxima of the blocks' maxima (numpy.max keeps a NaN, as the whole-array max did)
        for s in range(0, n, _FILTER_BLOCK):
            blk = v[s:s + _FILTER_BLOCK]
            X = [blk[:, j] - o[j] for j in range(3)]
            tmax.append([np.abs(t).max() for t in X])
            X = [X[j] - c[j] for j in range(3)]
            xmax.append([np.abs(x).max() for x in X])
            cr = [X[1] * ah[2] - X[2] * ah[1], X[2] * ah[0] - X[0] * ah[2],
                  X[0] * ah[1] - X[1] * ah[0]]
            cmax.append([np.abs(q).max() for q in cr])
            q = sh[s:s + _FILTER_BLOCK]
            np.multiply(cr[0], cr[0], out=q)
            q += cr[1] * cr[1]
            q += cr[2] * cr[2]
        tmax, xmax, Cm = np.max(tmax, axis=0), np.max(xmax, axis=0), float(np.max(cmax))
        Em, Xm = 0.0, 0.0
        for j in range(3):
            xm = float(xmax[j])
            Xm = max(Xm, xm)
            Em = max(Em, rep + dc + U / (1 - U) * (float(tmax[j]) + xm))
        ec = 2 * Em + 2 * (Xm + Em) * da + 2 * U * Xm + U * (1 + 2 * U) * Cm + 2 * eta
        e = 1.01 * (3 * ec * (2 * Cm + ec) + 9 * U * (1 + U) ** 2 * Cm * Cm + 3 * eta) + TINY
        if not (math.isfinite(e) and np.all(np.isfinite(sh))):
            return None
        top = np.flatnonzero(sh >= math.nextafter(float(sh.max()) - 2 * e, -math.inf))
        bot = np.flatnonzero(sh <= math.nextafter(float(sh.min()) + 2 * e, math.inf))
    return top, bot


#: rows of one block of the float filter (its temporaries stay in cache)
_FILTER_BLOCK = 1 << 15


def axis_extremes(ps: PointSet, C, A):
    """Exact ``(max_q, far, min_q, near)``: the largest and least squared distance from the
    axis through ``C`` along ``A`` (rationals), and the points attaining each; ``None`` when
    too many points may be extreme to decide them in rationals.

    The points that may be extreme: a superset of the maximisers and minimisers from the
    float filter (:func:`_float_candidates`), or, if a float is not finite there or it keeps
    more than :data:`MAX_EXACT_EXTREMES` points, from outward-rounded intervals relative to
    data point 0.  Their ``|(p - C) x A|^2`` (Lagrange's identity) are compared in
    rationals: the extreme over a superset of the extreme points is the extreme, attained
    by all of them.
    """
    v = ps.values
    o = v[0]
    inexact = not ps.exact_floats
    scale = max(abs(a) for a in A)
    An = [a / scale for a in A]
    aa = sum(a * a for a in An)

    def iv(q):
        return Interval(float_down(q), float_up(q))

    got = _float_candidates(ps, C, An)
    if got is None or got[0].size + got[1].size > MAX_EXACT_EXTREMES:
        X = [Interval.of_floats(v[:, j], inexact) - float(o[j])
             - iv(C[j] - Fraction(float(o[j]))) for j in range(3)]
        ax, ay, az = (iv(t) for t in An)
        s = ((X[1] * az - X[2] * ay).square() + (X[2] * ax - X[0] * az).square()
             + (X[0] * ay - X[1] * ax).square())
        if not (np.all(np.isfinite(s.hi)) and np.all(np.isfinite(s.lo))):
            return None
        got = (np.flatnonzero(s.hi >= s.lo.max()), np.flatnonzero(s.lo <= s.hi.min()))
    top, bot = got
    if top.size + bot.size > MAX_EXACT_EXTREMES:
        return None

    def exact_q(i):
        P = ps.exact(int(i))
        Q = [P[m] - C[m] for m in range(3)]
        cr = (Q[1] * An[2] - Q[2] * An[1], Q[2] * An[0] - Q[0] * An[2],
              Q[0] * An[1] - Q[1] * An[0])
        return sum(t * t for t in cr) / aa

    qt = {int(i): exact_q(i) for i in top}
    qb = {int(i): qt[int(i)] if int(i) in qt else exact_q(i) for i in bot}
    M, m = max(qt.values()), min(qb.values())
    return (M, sorted(i for i, q in qt.items() if q == M),
            m, sorted(i for i, q in qb.items() if q == m))


def _read_axis(cl, ps: PointSet):
    g = claim_numbers(claim_field(cl, "point"), 3, "point")
    o = check_index(claim_field(cl, "origin"), ps.n, "origin")
    P = ps.exact(o)
    C = [P[j] + g[j] for j in range(3)]
    A = claim_numbers(claim_field(cl, "direction"), 3, "direction")
    if not any(A):
        raise CertificateFormatError("certificate direction must be nonzero")
    return C, A


def _read_cells(wit, n, mc=False):
    cells = claim_field(wit, "cells", "witness")
    if isinstance(cells, (str, bytes)) or not isinstance(cells, (list, tuple)) or not cells:
        raise CertificateFormatError("certificate cells must be a nonempty list")
    if len(cells) > MAX_CELLS:
        return None, f"{len(cells)} cells: more than the verifier's limit of {MAX_CELLS}"
    out = [read_cell(c, n, mc) for c in cells]
    big = max(len(c[6]) for c in out)
    # an LP cell costs O(s^2), its sharp part (16 weight pairs, 256 vertices) about what
    # a first-order cell's s^4 candidates do
    work = sum(len(c[6]) ** (2 if c[7] is not None and c[7][4] is None else 4) for c in out)
    if big > MAX_CELL_SUBSET or work > CELL_BUDGET:
        return None, (f"the cells ask for {work} units of work (limit {CELL_BUDGET}, at most "
                      f"{MAX_CELL_SUBSET} points a cell)")
    circles = sum(math.comb(len(c[6]), 2) + math.comb(len(c[6]), 3) for c in out
                  if c[7] is None)
    if mc and circles > MC_BUDGET:
        return None, (f"the cells ask for {circles} exact smallest circles (limit "
                      f"{MC_BUDGET})")
    gap = covers_faces([c[:4] for c in out])
    if gap is not None:
        return None, f"the cells do not cover every axis direction: {gap} is missing"
    return out, None


def _too_far(C, R):
    if max(abs(c) for c in C) > MAX_COORDINATE or R > 2 * MAX_COORDINATE:
        return (f"the claimed axis point or radius is beyond {MAX_COORDINATE:g}, outside the "
                "range this verifier supports (docs/threat_model.md)")
    return None


def _bracket(kind, ps, C, cells, lower_of, upper, value_name, details):
    D = ps.extent()
    slack = slack_of(D, upper)
    target = closing_target(upper, slack)  # a cell worth target closes the bracket
    lower = math.inf
    weakest = None
    exact = 0
    # MZ first-order cells settled without exact candidates, all at once (the same bounds)
    fast = mz_cells_lower_fast(ps, cells, C, target) if kind == "MZ" else {}
    for pos, c in enumerate(cells):
        if pos in fast:
            lb = fast[pos]
        elif c[7] is not None:
            lb, used = lp_lower(ps, c, C, target, kind == "MC"), 0
        else:
            # past the exact budget the cells keep their interval bounds (rigorous, weaker)
            lb, used = lower_of(c, target if exact < MAX_EXACT_CANDIDATES_TOTAL else -math.inf)
            exact += used
        if lb < lower:
            lower, weakest = lb, c[:4]
    lower = max(lower, 0.0)
    details = {**details, "cells": len(cells), "weakest_cell": list(weakest or ()),
               "candidates_exact": exact}
    if gap_closed(upper, lower, slack):
        return Verification(Verdict.CERTIFIED,
                            f"the bracket is closed: {value_name} {upper!r} (gap "
                            f"{upper - lower:.3g} <= slack {slack:.3g}, {len(cells)} cells)",
                            lower_bound=lower, upper_bound=upper, slack=slack, details=details)
    return Verification(Verdict.UNDECIDED,
                        f"proved bracket {lower!r} <= {value_name} <= {upper!r} (gap "
                        f"{upper - lower:.3g} > slack {slack:.3g}; weakest cell "
                        f"{tuple(weakest or ())})", lower_bound=lower, upper_bound=upper,
                        slack=slack, details=details)


def _contacts(wit, key, n):
    return check_indices(claim_field(wit, key, "witness"), n, key, distinct=True)


def _axis_extremes_of_claim(cl, ps: PointSet, R):
    """The claimed axis and the exact extremes of the distances from it, ``(C, (M, outer,
    m, inner))`` (squared distances, indices), or the :class:`Verification` that ends the
    check (points not 3-D, a claim beyond the supported range, too many possible extremes).
    """
    if ps.dim != 3:
        return Verification(Verdict.REFUTED, f"the certificate is for 3-D points; got {ps.dim}-D")
    C, A = _read_axis(cl, ps)
    far = _too_far(C, R)
    if far:
        return Verification(Verdict.UNDECIDED, far)
    ext = axis_extremes(ps, C, A)
    if ext is None:
        return Verification(Verdict.UNDECIDED, "too many points may be extreme to decide "
                                               "them exactly (or the axis is out of range)")
    return C, ext


@register_verifier("cylinder.MZ")
def verify_cylinder_mz(cert: Certificate, ps: PointSet) -> Verification:
    """Verifier of ``cylinder.MZ`` certificates (module docstring).

    Claim: ``origin`` (a point index), ``point`` (offsets from it), ``direction``,
    ``r_inner``, ``r_outer`` (exact numbers).  Witness: ``contacts_outer``,
    ``contacts_inner`` (exactly the farthest / nearest points) and ``cells``.
    ``refuted`` only with a proof (a point outside the zone, wrong contacts);
    ``certified`` only when the proved bracket closes to the slack.
    """
    cl, wit = cert.claim, cert.witness
    r_in = claim_number(claim_field(cl, "r_inner"), "r_inner")
    r_out = claim_number(claim_field(cl, "r_outer"), "r_outer")
    if not 0 <= r_in <= r_out:
        return Verification(Verdict.REFUTED, "radii must satisfy 0 <= r_inner <= r_outer")
    got = _axis_extremes_of_claim(cl, ps, r_out)
    if isinstance(got, Verification):
        return got
    C, (M, outer, m, inner) = got
    if M > r_out * r_out:
        return Verification(Verdict.REFUTED, f"point {outer[0]} lies outside the claimed "
                                             "outer cylinder")
    if m < r_in * r_in:
        return Verification(Verdict.REFUTED, f"point {inner[0]} lies inside the claimed "
                                             "inner cylinder")
    if (_contacts(wit, "contacts_outer", ps.n) != outer
            or _contacts(wit, "contacts_inner", ps.n) != inner):
        return Verification(Verdict.REFUTED, "the contacts are not exactly the farthest and "
                                             "nearest points")
    upper = float_up(r_out - r_in)
    cells, why = _read_cells(wit, ps.n)
    if cells is None:
        return Verification(Verdict.UNDECIDED, why, upper_bound=upper)
    return _bracket("MZ", ps, C, cells, lambda c, t: mz_cell_lower(ps, c, C, t), upper,
                    "minimum-zone cylindricity", {"pattern": f"{len(outer)}-{len(inner)}"})


@register_verifier("cylinder.MC")
def verify_cylinder_mc(cert: Certificate, ps: PointSet) -> Verification:
    """Verifier of ``cylinder.MC`` certificates (the minimum circumscribed cylinder of a
    shaft): claim ``origin``, ``point``, ``direction``, ``radius``; witness ``contacts``
    (exactly the farthest points) and ``cells`` (module docstring)."""
    cl, wit = cert.claim, cert.witness
    R = claim_number(claim_field(cl, "radius"), "radius")
    if R < 0:
        return Verification(Verdict.REFUTED, "the radius must be >= 0")
    got = _axis_extremes_of_claim(cl, ps, R)
    if isinstance(got, Verification):
        return got
    C, (M, outer, _, _) = got
    if M > R * R:
        return Verification(Verdict.REFUTED, f"point {outer[0]} lies outside the claimed "
                                             "cylinder")
    if _contacts(wit, "contacts", ps.n) != outer:
        return Verification(Verdict.REFUTED, "the contacts are not exactly the farthest points")
    upper = float_up(R)
    cells, why = _read_cells(wit, ps.n, mc=True)
    if cells is None:
        return Verification(Verdict.UNDECIDED, why, upper_bound=upper)
    if max((len(c[6]) for c in cells if c[7] is None), default=0) > 12:
        return Verification(Verdict.UNDECIDED, "an MC cell subset has more than 12 points",
                            upper_bound=upper)
    return _bracket("MC", ps, C, cells, lambda c, t: mc_cell_lower(ps, c, C), upper,
                    "minimum circumscribed radius", {})
