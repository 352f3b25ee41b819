"""The minimum zone sphere (sphericity: two concentric spheres of least radial separation
holding every point) with a certificate ``sphere.MZ``.

An exchange on a small essential subset ``S``: the best candidate centre of ``S`` (every
circumcentre of four points and every crossing of the circumaxis of three with the
bisector plane of two more, :func:`reference.verifier.sphere_geometry.mz_candidate_rows`)
is found in floats, the points of the data farthest outside its shell join ``S``, and so
on until no point is outside by more than rounding; restarted from the 3 farthest and 3
nearest points about the last centre, run first on a sample and on a pool of near-extreme
points for large data (docs/spheres.md, "The minimum zone solver").  The winning candidate is then solved
exactly in rationals, the radii are the exact extreme distances about it, and the
certificate is checked by :func:`reference.verify` before the result is returned.
"""

from __future__ import annotations

from fractions import Fraction
import math

import numpy as np

from reference.exact.numbers import exact_text, float_up, sqrt_bounds, sqrt_float, U
from reference.solvers.results3d import SphereResult
from reference.solvers.sphere.common import algebraic_centre, raise_if_coplanar, sphere_points
from reference.verifier.certificate import Certificate, verify
from reference.verifier.circle import distinct_indices, slack_of
from reference.verifier.sphere import MAX_MZ_SUBSET
from reference.exact.passes import blocks, CHUNK, kernels
from reference.solvers.passes import _kernels3d as solver_kernels
from reference.exact.points import PointSet
from reference.verifier.sphere_geometry import (bbox3, exact_candidate3, extent3, extremes3,
                                                mz_candidate_rows, radial_pass3, sq_dist3)


def subset_mz(Q: np.ndarray, chunk: int = 20000, fast=None):
    """Best candidate centre of the few points ``Q`` (local float coordinates), ranked in
    plain floats: ``(width, row, centre)`` (the proof is the verifier's, not this).
    ``fast``: the compiled solver kernels (:mod:`reference.solvers._kernels3d`), which rank
    the same candidates in one loop (used for large data, which has numba loaded)."""
    rows = mz_candidate_rows(Q.shape[0])
    if fast is not None:
        w, k, c = fast.subset_mz_rank(np.ascontiguousarray(Q, dtype=np.float64), rows)
        return (float(w), rows[k], c) if k >= 0 else (np.inf, None, None)
    best = (np.inf, None, None)
    for a in range(0, rows.shape[0], chunk):
        r = rows[a:a + chunk]
        M = np.stack([2 * (Q[r[:, 2 * k + 1]] - Q[r[:, 2 * k]]) for k in range(3)], axis=1)
        b = np.stack([(Q[r[:, 2 * k + 1]] ** 2).sum(1) - (Q[r[:, 2 * k]] ** 2).sum(1)
                      for k in range(3)], axis=1)
        c12 = np.cross(M[:, 1], M[:, 2])
        det = np.einsum("ij,ij->i", M[:, 0], c12)
        scale = np.abs(M).max(axis=(1, 2)) ** 3
        ok = np.abs(det) > 1e-12 * scale
        if not np.any(ok):
            continue
        M, b, c12, det = M[ok], b[ok], c12[ok], det[ok]
        c = (b[:, 0, None] * c12 + b[:, 1, None] * np.cross(M[:, 2], M[:, 0])
             + b[:, 2, None] * np.cross(M[:, 0], M[:, 1])) / det[:, None]
        d = np.sqrt(((Q[None, :, :] - c[:, None, :]) ** 2).sum(axis=2))
        w = d.max(axis=1) - d.min(axis=1)
        k = int(np.argmin(w))
        if w[k] < best[0]:
            best = (float(w[k]), r[np.flatnonzero(ok)[k]], c[k])
    return best


def far_near(v, c, k: int):
    """About ``k`` of the farthest and ``k`` of the nearest points from the float centre
    ``c``, spread over the data, in one chunked pass: the ``ceil(k / blocks)`` extremes of
    every block (a start set, not a proof).  Returns ``(far, near)``, index lists from the
    farthest / nearest on: ``far[0]`` and ``near[0]`` are the float extremes."""
    n = v.shape[0]
    kb = max(1, -(-k // -(-n // CHUNK)))
    kern = kernels(n)
    if kern is not None and kb == 1 and n > 2 * CHUNK and v.dtype == np.float64:
        # the same rows as the blocks below (first of ties), in one compiled loop
        *_, bmax, bmin = kern.radial_extremes3(v, *(float(t) for t in c), CHUNK, True)
        d2 = ((v[bmax] - c) ** 2).sum(axis=1), ((v[bmin] - c) ** 2).sum(axis=1)
        far = sorted(zip((-d2[0]).tolist(), bmax.tolist()))
        near = sorted(zip(d2[1].tolist(), bmin.tolist()))
        return [i for _, i in far[:k]], [i for _, i in near[:k]]
    buf, tmp = np.empty(min(n, CHUNK)), np.empty(min(n, CHUNK))
    far, near = [], []
    for a, b in blocks(n):
        d2, t = buf[:b - a], tmp[:b - a]
        sq_dist3(v[a:b], c, d2, t)
        m = b - a
        if kb == 1 or m <= 2 * kb:
            ks = ([int(np.argmax(d2))], [int(np.argmin(d2))]) if m > 2 * kb else (
                range(m), range(m))
        else:
            part = np.argpartition(d2, (kb - 1, m - kb))
            ks = part[m - kb:].tolist(), part[:kb].tolist()
        far += [(-float(d2[j]), a + j) for j in ks[0]]
        near += [(float(d2[j]), a + j) for j in ks[1]]
    return [i for _, i in sorted(far)[:k]], [i for _, i in sorted(near)[:k]]


def _exchange(ps, v, c, S, k: int, cap: int = 10, max_it: int = 40, fast=None):
    """Exchange from the start set ``S``: the subset's best candidate (floats), then one
    pass over every point; the farthest and the nearest join ``S`` while they stick out
    of the subset's shell by more than rounding.  A subset growing beyond ``cap`` points
    is compressed to the points defining its best candidate, the ``k`` farthest and
    nearest about it and the new ones (the float ranking's cost grows as ``s^6``); at most
    ``max_it`` rounds.  Returns ``(S, row, c, nit, done,
    seed)``: ``row`` positions in ``S`` (``None`` if no candidate), ``c`` the float centre,
    ``done`` whether no point sticks out (else the subset limit was reached), ``seed``
    the ``k`` farthest and nearest points about the centre of the last pass."""
    S = distinct_indices(ps, set(S))
    lo, hi = bbox3(ps)
    tol = 16 * U * (extent3(ps) + float(np.abs(np.concatenate([lo, hi])).max()))
    nit, row, done, seed = 0, None, False, S
    while len(S) <= MAX_MZ_SUBSET and nit < max_it:
        nit += 1
        o = v[S[0]]
        w, row_s, c_loc = subset_mz(v[S] - o, fast=fast)
        if row_s is None:
            row = None
            break
        row, c = [int(t) for t in row_s], o + c_loc
        dq = np.sqrt(((v[S] - c) ** 2).sum(axis=1))
        far, near = far_near(v, c, k)
        seed = far + near
        add = [far[0]] if np.sqrt(((v[far[0]] - c) ** 2).sum()) - dq.max() > tol else []
        add += [near[0]] if dq.min() - np.sqrt(((v[near[0]] - c) ** 2).sum()) > tol else []
        if not add:
            done = True
            break
        keep = set(S) if len(S) + len(add) <= cap else {S[t] for t in row} | set(seed)
        S2 = distinct_indices(ps, keep | set(add))
        row = [S2.index(S[t]) if S[t] in S2 else None for t in row]
        if None in row:  # a defining point was a duplicate of a kept one: recompute
            row = None
        S = S2
    return S, row, c, nit, done, seed


def _reseeded_exchange(ps, v, c, seed, k: int = 3, rounds: int = 4, fast=None):
    """Exchanges restarted from the ``k`` farthest and ``k`` nearest points about the
    last centre (``seed`` first): about a centre near the optimum those few points (plus
    the exchange's additions) are usually an essential subset already, so the verifier
    enumerates a handful of points instead of the twenty an exchange from a poor start
    collects.  Returns the smallest converged ``(S, row, c, nit)`` (the first if none
    converged) and the other subsets seen (fallbacks for the certificate)."""
    best, seen, nit = None, [], 0
    for _ in range(rounds):
        S, row, c2, k_it, done, seed = _exchange(ps, v, c, seed, k, fast=fast)
        nit += k_it
        seen.append(S)
        if best is None or (done and (not best[4] or len(S) < len(best[0]))):
            best = (S, row, c2, k_it, done)
        if k_it == 1 or row is None or np.array_equal(c2, c):
            break
        c = c2
    S, row, c, _, done = best
    return S, row, c, nit, [t for t in seen if t is not S], done


def _pool(ps, v, c, rho: float):
    """The points within ``2 rho`` of the farthest or the nearest distance from ``c`` (one
    chunked pass, :func:`reference.verifier.sphere_geometry.radial_pass3`), as a point set
    of their own and their indices.  Every distance is 1-Lipschitz in the centre, so about
    any centre within ``rho`` of ``c`` the farthest and the nearest points are in the pool:
    an exchange whose centre ends that close needs no pass over the other points (its
    intermediate centres only choose the points to add)."""
    def select(d2max, d2min):
        return (math.sqrt(d2min) + 2 * rho) ** 2, max(math.sqrt(d2max) - 2 * rho, 0.0) ** 2

    d2max, _, d2min, _, idx, d2 = radial_pass3(v, c, select)
    lo2, hi2 = select(d2max, d2min)
    idx = idx[(d2 >= hi2) | (d2 <= lo2)]
    text = None if ps.text is None else tuple(ps.text[int(i)] for i in idx)
    return PointSet(v[idx], text), idx


def _start(ps, v, k: int = 3, sample: int = 20_000, fast=None):
    """A start centre and set: the Kasa centre of a sample, moved (for large data) by
    reseeded exchanges on every ``ceil(n / sample)``-th point, whose passes cost a few
    percent of one over all points; then the ``k`` farthest and nearest of all points."""
    c = algebraic_centre(v, sample=sample)
    rho = None
    if v.shape[0] > 2 * sample:
        w = v[:: -(-v.shape[0] // sample)]
        _, row, cs, _, _, _ = _reseeded_exchange(PointSet(w), w, c, sum(far_near(w, c, k), []),
                                                 k, fast=fast)
        if row is not None and np.all(np.isfinite(cs)):
            c = cs
            d = np.sqrt(((w - c) ** 2).sum(axis=1))
            rho = float(d.max() - d.min()) / 40
    far, near = far_near(v, c, k)
    return c, far + near, rho


def minimum_zone_sphere(points, *, certify: bool = True) -> SphereResult:
    """The minimum zone sphere (Chebyshev sphere; sphericity as the minimum radial
    separation, ISO 12181-1 MZCI extended to the sphere): two concentric spheres of least
    radial separation ``W(c) = max_i |p_i - c| - min_i |p_i - c|`` holding every point,
    with a certificate proved by :func:`reference.verify`.

    Parameters
    ----------
    points : array_like, shape (n, 3), or PointSet
        At least five distinct points, not all coplanar (exact check); decimal text is
        taken exactly.
    certify : bool
        Check the certificate (``verification``) before returning.

    Returns
    -------
    SphereResult
        ``method="MZ"``, ``center`` (nearest floats of ``center_exact``, the exact candidate
        centre), ``r_inner`` / ``r_outer`` (rounded inward / outward), ``radius`` their
        mean, ``form`` the zone width (rounded up), the contacts, the certificate
        ``sphere.MZ`` (claim ``center``, ``r_inner``, ``r_outer`` as exact numbers; witness
        ``subset``, ``contacts_outer``, ``contacts_inner``) and its verification.  An
        ``undecided`` verdict (an essential subset beyond the verifier's limit, a minimum
        at infinity) is reported, never hidden.

    Raises
    ------
    reference.InvalidInputError
        Wrong shape, non-finite values, fewer than five distinct points, coplanar points.

    Examples
    --------
    >>> import reference
    >>> pts = [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1.25], [0, 0, -1.25]]
    >>> r = reference.minimum_zone_sphere(pts)
    >>> r.center, r.form, r.verdict.value
    ((0.0, 0.0, 0.0), 0.25, 'certified')
    """
    ps = sphere_points(points, "points", 5)
    ps.prefetch_sha256()
    v = ps.values
    fast = solver_kernels(ps.n)  # numba is loaded for data this large anyway
    c0, seed, rho = _start(ps, v, fast=fast)
    raise_if_coplanar(ps, "points", hint=seed)
    done = False
    if rho is not None and rho > 0:
        # the exchange on the pool of near-extreme points, while its centres stay close
        qs, pool = _pool(ps, v, c0, rho)
        pos = {int(i): t for t, i in enumerate(pool)}
        if all(i in pos for i in seed):
            S, row, c, nit, others, done = _reseeded_exchange(qs, qs.values, c0,
                                                              [pos[i] for i in seed], fast=fast)
            done = done and bool(np.linalg.norm(c - c0) <= 0.9 * rho)
            S, others = [int(pool[t]) for t in S], [[int(pool[t]) for t in o] for o in others]
    if not done:
        S, row, c, nit, others, _ = _reseeded_exchange(ps, v, c0, seed, fast=fast)
    C = None
    if row is not None:
        C = exact_candidate3([ps.exact(i) for i in S], row)
    if C is None:
        C = tuple(Fraction(float(t)) for t in c)
    D = extent3(ps)
    # one pass with the widest band the width can give (the slack grows with the width),
    # then the contacts for the true width among those few points
    wide = extremes3(ps, C, slack_of(D, D), max_exact=ps.n)
    r_out, r_in = sqrt_bounds(wide.max_d2)[1], sqrt_bounds(wide.min_d2)[0]
    width = float_up(r_out - r_in)
    ext = extremes3(ps, C, slack_of(D, min(width, D)), idx=set(wide.outer) | set(wide.inner))
    cert = None
    ver = None
    contacts = set(ext.outer) | set(ext.inner)
    tries = [S, sorted(set(S) | contacts)] + [sorted(set(t) | contacts) for t in others]
    for sub in tries:
        cert = Certificate("sphere.MZ", ps.n, ps.sha256(),
                           {"center": [exact_text(t) for t in C], "r_inner": exact_text(r_in),
                            "r_outer": exact_text(r_out)},
                           {"subset": list(sub), "contacts_outer": list(ext.outer),
                            "contacts_inner": list(ext.inner)})
        if not certify:
            break
        ver = verify(cert, ps)
        if ver.certified or len(sub) > MAX_MZ_SUBSET:
            break
    ri, ro = sqrt_float(ext.min_d2), sqrt_float(ext.max_d2)
    return SphereResult("MZ", tuple(float(t) for t in C), (ri + ro) / 2, ri, ro, width,
                        contacts_outer=tuple(ext.outer), contacts_inner=tuple(ext.inner),
                        certificate=cert, verification=ver, center_exact=tuple(C), nit=nit,
                        message=f"exchange on an essential subset of {len(S)} points")
