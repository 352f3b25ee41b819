"""Solvers for zones between parallel lines or planes: the exchange on an essential
subset, the fixed-direction LP basis, total least squares.  Their answers are checked by
:func:`reference.verify` (:mod:`reference.verifier.flat`).
"""

from __future__ import annotations

from fractions import Fraction
from itertools import combinations
import math

import numpy as np

from reference.exact.numbers import U
from reference.exact.points import PointSet
from reference.verifier.flat_claims import exact_dot
from reference.verifier.flat_geometry import (basis_system, candidate_error_bounds,
                                              candidate_ids, candidate_normals_exact,
                                              dot_error, dual_multipliers, exact_candidate,
                                              float_candidates, hull_edge_rows, int_frame,
                                              iter_chunks, MAX_SUBSET, normal_floats,
                                              solve_linear, subset_frame, zone_classify)


def extreme_indices(ps: PointSet, sample: int = 65536) -> list[int]:
    """Indices of the smallest and largest point in each coordinate, taken from an evenly
    strided sample of at most about ``sample`` points (a start for the exchange, which
    adds whatever the sample misses)."""
    v = ps.values
    k = max(1, ps.n // sample)
    w = v[::k]
    out = []
    for j in range(v.shape[1]):
        col = w[:, j]
        out += [int(np.argmin(col)) * k, int(np.argmax(col)) * k]
    return out


def sample_normal_extremes(ps: PointSet, sample: int = 4096) -> list[int]:
    """A start for the exchange: the extreme points of all the data along the normal of
    the least-squares line/plane of an evenly strided sample (one pass over the data).
    Then the first zone is already close and few points violate it."""
    v = ps.values
    k = max(1, ps.n // sample)
    w = v[::k]
    w = w - w.mean(axis=0)
    try:
        _, _, vt = np.linalg.svd(w, full_matrices=False)
    except np.linalg.LinAlgError:
        return []
    from reference.solvers.passes import _kernels
    kern = _kernels(ps.n)
    if kern is not None:
        _, imax, imin, _, _ = kern.heights_scan(v, np.ascontiguousarray(vt[-1]), -np.inf, np.inf)
        return [int(imin), int(imax)]
    d = v @ vt[-1]
    return [int(np.argmin(d)), int(np.argmax(d))]


def centroid_float(ps: PointSet) -> np.ndarray:
    """Float mean of the points (one BLAS pass; compiled block sums for large data)."""
    v = ps.values
    from reference.solvers.passes import _kernels
    kern = _kernels(ps.n)
    if kern is not None:
        x0, s1, _ = kern.shifted_moments(v)
        return x0 + s1 / v.shape[0]
    return (np.ones(v.shape[0]) @ v) / v.shape[0]


# -------------------------------------------------------------------- subset solver

def _hull_candidate_rows(q: np.ndarray):
    """Candidate rows from the float convex hull of ``q`` (3-D): facet normals and pairs
    of disjoint hull edges.  A heuristic for the *solver* only (the verifier enumerates
    every candidate); ``None`` when qhull refuses the input."""
    from scipy.spatial import ConvexHull, QhullError
    try:
        h = ConvexHull(q)
    except (QhullError, ValueError):
        return None
    simp = h.simplices
    rows = [(a, b, a, c) for a, b, c in simp.tolist()]
    edges = set()
    for a, b, c in simp.tolist():
        for x, y in ((a, b), (b, c), (a, c)):
            edges.add((min(x, y), max(x, y)))
    edges = sorted(edges)
    E = np.array(edges, dtype=np.intp)
    i, j = np.triu_indices(len(edges), 1)
    disjoint = ((E[i, 0] != E[j, 0]) & (E[i, 0] != E[j, 1]) & (E[i, 1] != E[j, 0])
                & (E[i, 1] != E[j, 1]))
    i, j = i[disjoint], j[disjoint]
    ee = np.concatenate([E[i], E[j]], axis=1)
    return np.concatenate([np.array(rows, dtype=np.intp).reshape(-1, 4), ee], axis=0)


#: most candidates the solver resolves exactly in one subset solve (the rest of a near-tie
#: is ranked by floats; the verifier re-proves whatever is returned)
SOLVE_EXACT = 20000


def solve_subset(ps: PointSet, sub, *, axis: int | None = None,
                 hull_candidates: bool = False):
    """Exact minimum zone of the subset ``sub`` (indices into ``ps``).

    ``axis=None``: perpendicular width; otherwise the width along coordinate ``axis``
    (candidates with ``N_axis = 0`` are skipped).  Candidates are bounded in floats with
    the rigorous bounds of :func:`float_candidates`; every candidate whose lower bound does
    not exceed the least upper bound is resolved exactly (integer frame), up to
    :data:`SOLVE_EXACT` of them.

    Returns ``(row, N, lo, hi, i_lo, i_hi)`` with ``row`` the defining candidate as indices
    into ``ps``, ``N`` exact (for ``axis`` scaled so that ``N_axis = 1``), ``lo``/``hi`` the
    exact extremes of ``N . x`` over the subset attained at ``i_lo``/``i_hi``; or ``None``
    when no candidate exists (all of ``sub`` coincident or, with ``axis``, degenerate).
    """
    dim = ps.dim
    sub = list(sub)
    s = len(sub)
    if s < 2:
        return None
    q, d0, A, _ = subset_frame(ps, sub)
    dN, C, dv = candidate_error_bounds(dim, d0, A)
    ids = None
    if dim == 2:
        ids = hull_edge_rows(ps, sub)
    elif hull_candidates and s > 12:
        ids = _hull_candidate_rows(q)
    if ids is None:
        ids = candidate_ids(s, dim)
    m = ids.shape[0]
    o_lo, o_hi = np.empty(m), np.empty(m)
    chunk = max(1, 2_000_000 // max(s, 1))
    for a, b in iter_chunks(m, chunk):
        R, dR, _, den_lo, den_hi = float_candidates(q, ids[a:b], dim, dN, C, dv, axis)
        Rlo = np.maximum(R - dR, 0.0)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            lo_ = Rlo * Rlo / den_hi * (1 - 4 * U)
            hi_ = (R + dR) ** 2 / den_lo * (1 + 4 * U)
        lo_[~np.isfinite(lo_)] = 0.0
        hi_[~(den_lo > 0) | np.isnan(hi_)] = np.inf
        o_lo[a:b], o_hi[a:b] = lo_, hi_
    best_hi = float(np.min(o_hi)) if m else math.inf
    near = np.flatnonzero(o_lo <= best_hi)
    if near.size > SOLVE_EXACT:
        near = near[np.argsort(o_lo[near] + o_hi[near], kind="stable")[:SOLVE_EXACT]]
    pts = [ps.exact(i) for i in sub]
    Q, _ = int_frame(pts)
    found = None
    for k in near.tolist():
        row = tuple(int(i) for i in ids[k])
        R, N, vals = exact_candidate(Q, row)
        den = sum(c * c for c in N) if axis is None else N[axis] * N[axis]
        if den == 0:
            continue
        if found is not None:
            c = R * R * found[1] - found[0] * den  # sign of obj - best (den > 0)
            if c > 0 or (c == 0 and found[2]):
                continue
        lo_, hi_ = min(vals), max(vals)
        # among exact ties prefer a *supporting* candidate (its defining points on the
        # boundary: a vertex of the overlay, which the theorem guarantees); a
        # non-supporting tie may sit inside a degenerate optimal face
        if len(row) == 2:
            sup = vals[row[0]] == vals[row[1]] and vals[row[0]] in (lo_, hi_)
        else:
            a, b, c_, d = (vals[i] for i in row)
            sup = a == b and c_ == d and a in (lo_, hi_) and c_ in (lo_, hi_)
        if found is None or c < 0 or sup:
            found = (R * R, den, sup, row)
    if found is None:
        return None
    row = found[3]
    N = candidate_normals_exact(pts, row)
    if axis is not None:
        N = tuple(c / N[axis] for c in N)
    vals = [exact_dot(N, p) for p in pts]
    lo, hi = min(vals), max(vals)
    i_lo = sub[vals.index(lo)]
    i_hi = sub[vals.index(hi)]
    return tuple(sub[i] for i in row), N, lo, hi, i_lo, i_hi


# ------------------------------------------------------------------- exchange solver

def exchange(ps: PointSet, init, *, axis: int | None = None, max_iter: int = 500,
             add_per_side: int = 3, pool_size: int = 1024, full_enumeration: bool = False):
    """Grow a subset ``S`` until its exact minimum zone holds every point of ``ps``.

    Each round: solve ``S`` exactly (:func:`solve_subset`), evaluate the zone on the points
    in floats, add the most violating points of each side.  For large inputs the rounds run
    on a *pool* (the points most outside an earlier zone, refreshed from each full pass);
    a full float pass over all points is made only when the pool holds no violator.  When
    the full pass sees no violator, the points are classified exactly
    (:func:`zone_classify`) and exact violators, if any, are added.  The zone of the last
    round is the minimum zone of the whole set by monotonicity (the verifier re-proves it).

    Returns ``(sol, sub, on_lo, on_hi, nit, info)``.
    """
    sub = list(dict.fromkeys(int(i) for i in init))
    seen = set(sub)
    v_all = ps.values
    use_pool = ps.n > 8 * pool_size
    pool = None
    k = add_per_side

    def top(idx, vals, sign):
        if idx.size > k:
            idx = idx[np.argpartition(sign * vals, k - 1)[:k]]
        return [int(i) for i in idx]

    dim = ps.dim
    hull_added = False
    from reference.solvers.passes import _kernels
    kern = _kernels(ps.n)
    for it in range(1, max_iter + 1):
        if not hull_added and (it > 30 or len(sub) > 200) and ps.n > len(sub):
            # slow convergence (points on a circle, say): add the float hull's vertices of
            # all points, which contain every point that can matter (up to rounding;
            # exact violators are still added below)
            hull_added = True
            extra = _float_hull_vertices(ps)
            if dim == 3 and extra is not None and len(extra) + len(sub) > MAX_SUBSET[3] - 6:
                extra = None
            if extra is not None:
                new = [i for i in extra if i not in seen]
                sub.extend(new)
                seen.update(new)
        cap = MAX_SUBSET[dim] - 6  # room for the witness points the verifier adds
        if len(sub) > cap:
            sol = solve_subset(ps, sub[:cap], axis=axis, hull_candidates=True)
            return _inflate(ps, sol, sub[:cap], it)
        sol = solve_subset(ps, sub, axis=axis, hull_candidates=not full_enumeration)
        if sol is None:
            return None, sub, [], [], it, {}
        row, N, lo, hi, ilo, ihi = sol
        nf, _, s_ = normal_floats(N)
        E = dot_error(ps, nf)
        lo_f, hi_f = float(lo * s_), float(hi * s_)
        t_hi = hi_f + 1.01 * (E + 2 * U * abs(hi_f))
        t_lo = lo_f - 1.01 * (E + 2 * U * abs(lo_f))
        t_hi_f, t_lo_f = float(t_hi), float(t_lo)
        new = []
        if pool is not None:
            vp = v_all[pool] @ nf
            up, dn = np.flatnonzero(vp > t_hi), np.flatnonzero(vp < t_lo)
            new = [int(pool[j]) for j in top(up, vp[up], -1) + top(dn, vp[dn], 1)]
            new = [i for i in new if i not in seen]
        if not new:
            if kern is not None:  # the heights, extremes and violators in one pass
                v, imax, imin, up, dn = kern.heights_scan(v_all, nf, t_lo_f, t_hi_f)
            else:
                v = v_all @ nf
                imax, imin = int(np.argmax(v)), int(np.argmin(v))
                up = dn = None
            if v[imax] > t_hi or v[imin] < t_lo:
                if up is None:
                    up, dn = np.flatnonzero(v > t_hi), np.flatnonzero(v < t_lo)
                if use_pool:  # the pool keeps the most violating points of each side
                    extra = [] if pool is None else [pool]
                    for idx, sign in ((up, -1), (dn, 1)):
                        if idx.size > pool_size:
                            idx = idx[np.argpartition(sign * v[idx], pool_size - 1)[:pool_size]]
                        extra.append(idx)
                    up, dn = extra[-2], extra[-1]
                    pool = np.unique(np.concatenate(extra))
                new = top(up, v[up], -1) + top(dn, v[dn], 1)
            else:
                below, above, on_lo, on_hi, info, _ = zone_classify(ps, N, lo, hi, values=v)
                if not below and not above:
                    return sol, sub, on_lo, on_hi, it, info
                new = below[:k] + above[:k]
            new = [i for i in new if i not in seen]
            if not new:  # cannot happen in exact arithmetic; guard against a loop
                below, above, on_lo, on_hi, info, _ = zone_classify(ps, N, lo, hi, values=v)
                return sol, sub, on_lo, on_hi, it, info
        sub.extend(new)
        seen.update(new)
    return _inflate(ps, sol, sub, max_iter)


def _float_hull_vertices(ps: PointSet):
    from scipy.spatial import ConvexHull, QhullError
    try:
        return [int(i) for i in ConvexHull(ps.values).vertices]
    except (QhullError, ValueError):
        return None


def _inflate(ps: PointSet, sol, sub, nit):
    """The exchange gave up (subset too large or too many rounds): widen the subset's zone
    so that it holds every point (exactly), an upper bound the verifier will confirm but
    cannot prove minimal (its verdict is then ``undecided``)."""
    row, N, lo, hi, ilo, ihi = sol
    nf, _, _ = normal_floats(N)
    v = ps.values @ nf
    E = dot_error(ps, nf)
    out = []
    for side in (1, -1):
        w = side * v
        m = float(w.max())
        cand = np.flatnonzero(w >= m - 2.02 * (E + 2 * U * abs(m)))
        vals = {int(i): side * exact_dot(N, ps.exact(int(i))) for i in cand}
        best = max(vals, key=vals.get)
        out.append((best, side * vals[best]))
    (ihi, hi), (ilo, lo) = out
    below, above, on_lo, on_hi, info, _ = zone_classify(ps, N, lo, hi, values=v)
    info = {**info, "converged": False}
    return (row, N, lo, hi, ilo, ihi), list(sub), on_lo, on_hi, nit, info


def find_basis(ps: PointSet, axis: int, on_lo, on_hi, prefer=()):
    """Upper and lower contacts (``d + 1`` in all) whose exact LP dual multipliers are
    nonnegative and whose primal system is nonsingular; ``None`` if none is found."""
    dim = ps.dim
    pref = set(prefer)

    def pick(lst):
        lst = sorted(set(lst), key=lambda i: (i not in pref, i))
        return lst[:10]

    up, dn = pick(on_hi), pick(on_lo)
    for k_up in range(1, dim + 1):
        k_dn = dim + 1 - k_up
        for U_ in combinations(up, k_up):
            for L_ in combinations(dn, k_dn):
                if fixed_zone(ps, axis, U_, L_) is not None:
                    return list(U_), list(L_)
    return None


def fixed_zone(ps: PointSet, axis: int, U_, L_):
    """Exact zone and multipliers of a fixed-direction basis, or ``None`` if the basis is
    singular or a multiplier is negative.  Returns ``(beta, lo, hi, lam, mu)``."""
    dim = ps.dim
    A, b, oth, P_up, P_dn = basis_system(ps, axis, U_, L_)
    if len(A) != dim + 1:
        return None
    x = solve_linear(A, b)
    if x is None:
        return None
    beta, lo, hi = x[:dim - 1], x[dim - 1], x[dim]
    dual = dual_multipliers([[p[j] for j in oth] for p in P_up],
                            [[p[j] for j in oth] for p in P_dn])
    if dual is None:
        return None
    lam, mu = dual
    if any(c < 0 for c in lam) or any(c < 0 for c in mu) or hi < lo:
        return None
    return beta, lo, hi, lam, mu


def mid_point_exact(ps: PointSet, N, lo: Fraction, hi: Fraction, base=None):
    """Exact point on the mid-plane ``N . x = (lo + hi) / 2`` nearest the float centroid
    (or ``base``)."""
    c = centroid_float(ps) if base is None else np.asarray(base, dtype=float)
    C = [Fraction(float(x)) for x in c]
    nn = sum(x * x for x in N)
    t = (exact_dot(N, C) - (lo + hi) / 2) / nn
    return tuple(C[j] - t * N[j] for j in range(len(N)))


def point_claim(ps: PointSet, P, origin: int) -> dict:
    """Claim fields stating the exact point ``P`` as float offsets from the data point
    ``origin``: rounding costs ``u |P - X_origin|``, a fraction of the part's size wherever
    the part sits (absolute float coordinates would cost ``u |P|``)."""
    X = ps.exact(origin)
    return {"origin": int(origin), "point": [float(P[j] - X[j]) for j in range(len(P))]}


def mid_point(ps: PointSet, N, lo: Fraction, hi: Fraction, base=None):
    """Float point on the mid-plane ``N . x = (lo + hi) / 2`` nearest the centroid."""
    return tuple(float(c) for c in mid_point_exact(ps, N, lo, hi, base))


def unit_float(N):
    """``N / |N|`` in floats (angle error a few ulps), sign chosen so that the
    component of largest magnitude is positive.  ``N`` is first scaled by a power of two,
    so that neither its square nor the division leaves the float range."""
    nf, _, _ = normal_floats(N)
    nf = nf / math.sqrt(float(np.dot(nf, nf)))
    k = int(np.argmax(np.abs(nf)))
    if nf[k] < 0:
        nf = -nf
    return tuple(float(x) for x in nf)


# -------------------------------------------------------------------- least squares

def _orthonormalise(V):
    """Modified Gram-Schmidt, twice, in the dtype of ``V``."""
    V = V.copy()
    d = V.shape[1]
    for _ in range(2):
        for k in range(d):
            for j in range(k):
                V[:, k] -= (V[:, j] @ V[:, k]) * V[:, j]
            V[:, k] /= np.sqrt(V[:, k] @ V[:, k])
    return V


def total_least_squares(ps: PointSet):
    """Centroid and principal axes of the points in extended precision.

    The centroid is the float mean plus the mean of the residuals (two passes); the scatter
    matrix of the centred points is accumulated in ``numpy.longdouble`` (64-bit mantissa on
    x86-64), diagonalised by ``numpy.linalg.eigh`` in float64 and refined by cyclic Jacobi
    rotations in ``longdouble``.  Returns ``(centroid (float64), Y (longdouble centred
    coordinates), V (longdouble, columns = axes by decreasing eigenvalue), eigenvalues)``.
    """
    ld = np.longdouble
    x = ps.values
    m0 = x.mean(axis=0)
    Y = x.astype(ld) - m0.astype(ld)
    m1 = Y.mean(axis=0)
    Y -= m1
    c = (m0.astype(ld) + m1)
    S = Y.T @ Y
    d = S.shape[0]
    _, V0 = np.linalg.eigh(S.astype(np.float64))
    V = _orthonormalise(V0.astype(ld))  # a similarity only if V is orthogonal in ld
    A = V.T @ S @ V
    for _ in range(6):
        off = sum(abs(A[p, q]) for p in range(d) for q in range(d) if p != q)
        scale = sum(abs(A[p, p]) for p in range(d))
        if off <= scale * ld(1e-30):
            break
        for p in range(d - 1):
            for q in range(p + 1, d):
                if A[p, q] == 0:
                    continue
                tau = (A[q, q] - A[p, p]) / (2 * A[p, q])
                t = (ld(1) if tau >= 0 else ld(-1)) / (abs(tau) + np.sqrt(ld(1) + tau * tau))
                cs = ld(1) / np.sqrt(ld(1) + t * t)
                sn = t * cs
                J = np.eye(d, dtype=ld)
                J[p, p] = cs
                J[q, q] = cs
                J[p, q] = sn
                J[q, p] = -sn
                A = J.T @ A @ J
                V = V @ J
    ev = np.array([A[k, k] for k in range(d)], dtype=ld)
    order = np.argsort(-ev.astype(np.float64), kind="stable")
    V = V[:, order]
    V = _orthonormalise(V)
    return tuple(float(ci) for ci in c), Y, V, ev[order]


def compensated_least_squares(ps: PointSet, n_normals: int):
    """The least-squares frame of a large point set in float64 with compensated passes
    (compiled), as accurate as :func:`total_least_squares` in ``longdouble``.

    1. One vectorised pass of moments about the first point: the float mean ``m0`` and
       scatter matrix, whose eigenvectors (``numpy.linalg.eigh``, largest eigenvalue
       first) are the start frame ``V``.
    2. One compensated pass: the coordinates ``z = (x - m0) V`` of every point, the centred
       coordinates as exact two-float sums and the ``n_normals`` last (small) coordinates
       as compensated dot products (TwoSum, TwoProduct by fma), and their sums
       ``sum z``, ``sum z z^T``; so ``S = sum z z^T - n mu mu^T`` in the frame is nearly
       diagonal with accurate small entries, and each normal ``s`` is turned towards each
       axis ``b`` by the Jacobi angle ``theta = S_bs / (S_bb - S_ss)`` (first order; the
       pass is repeated while some ``|theta| > 1e-10``).  The same pass keeps the rows
       within ``tau`` of the extremes of the normal coordinate (of the distance from the
       axis, for a 3-D line).
    3. The residuals along the turned normals, ``r = (z_s - mu_s) - sum_b theta_bs (z_b -
       mu_b)``, never rounded to the size of the data: on the kept rows when
       ``tau >= 2 (|theta| E + |mu_s|)`` (``E`` the largest ``|z_b - mu_b|``), which proves
       the extremes are among them; else in one more pass.

    Returns ``(centroid, V (columns: axes first, normals last, float64), (r_max, r_min,
    max r_0^2 + r_1^2))``, or ``None`` for small data (no compiled kernels) or when the
    eigenvalues are too close for the refinement to settle (the caller then uses
    :func:`total_least_squares`).
    """
    from reference.solvers.passes import _kernels
    k = _kernels(ps.n)
    if k is None:
        return None
    v = ps.values
    n, d = v.shape
    x0, s1, s2 = k.shifted_moments(v)
    m0 = x0 + s1 / n
    w, V = np.linalg.eigh(s2 - np.outer(s1, s1) / n)
    V = np.ascontiguousarray(V[:, np.argsort(-w, kind="stable")])
    big_i, small_i = np.arange(d - n_normals), np.arange(d - n_normals, d)
    tau = 1e-10 * math.sqrt(max(float(w.max()), 0.0) / n)  # 1e-10 of the rms size
    for _ in range(4):
        s1, s2, cand, big = k.frame_pass(v, m0, V, n_normals, tau)
        mu = s1 / n
        S = s2 - n * np.outer(mu, mu)
        theta = np.zeros((d, d))
        for s in small_i:
            for b in big_i:
                gap = S[b, b] - S[s, s]
                if not gap > 0:
                    return None
                theta[b, s] = S[b, s] / gap
        if np.abs(theta).max() <= 1e-10:
            break
        V = np.ascontiguousarray(_orthonormalise(V + _turn(V, theta)))
    else:
        return None
    R = np.zeros((d, 2))
    for j, s in enumerate(small_i):
        R[s, j] = 1.0
        R[big_i, j] = -theta[big_i, s]
    E = (big + np.abs(mu).max()) * 1.01
    if tau >= 2 * (np.abs(theta).sum() * E + np.abs(mu[small_i]).sum() * (n_normals == 2)):
        got = k.frame_residuals(np.ascontiguousarray(v[cand]), m0, V, n_normals, mu, R)
    else:
        got = k.frame_residuals(v, m0, V, n_normals, mu, R)
    axes = V + _turn(V, theta)
    axes = axes / np.sqrt((axes * axes).sum(axis=0))
    return m0 + V @ mu, axes, tuple(float(t) for t in got)


def _turn(V, theta):
    """First-order Jacobi turn of the frame: normal ``s`` by ``-theta_bs`` towards axis
    ``b`` and ``b`` by ``+theta_bs`` towards ``s`` (the change of the columns)."""
    dV = np.zeros_like(V)
    for b, s in zip(*np.nonzero(theta)):
        dV[:, s] -= theta[b, s] * V[:, b]
        dV[:, b] += theta[b, s] * V[:, s]
    return dV
