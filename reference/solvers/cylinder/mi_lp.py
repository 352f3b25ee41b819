"""The LP parts of the maximum inscribed cylinder's cells: the float frame, the region's
largest least distance, HiGHS weights with the region multipliers and the empty faces'
Farkas multipliers (:func:`_lp_part`), the solver's side of
:mod:`reference.verifier.cylinder_mi_lp` (whose docstring has the proof).  Nothing here is
trusted: the verifier re-derives every bound from the numbers these choose.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from reference.verifier.cylinder_mi import G_DIRS


def _uframe(u):
    """The float Householder frame of the verifier (``e_z`` reflected to ``-u``)."""
    w = np.array([u[0], u[1], u[2] + 1.0])
    ww = float(w @ w)
    e1 = np.array([1.0, 0, 0]) - 2 * w[0] * w / ww
    e2 = np.array([0, 1.0, 0]) - 2 * w[1] * w / ww
    return e1, e2


@functools.lru_cache(maxsize=64)
def _triples(s: int):
    """The index triples ``i < j < k < s`` (rows in lexicographic order), cached."""
    from itertools import combinations
    T = np.array(list(combinations(range(s), 3)), dtype=np.intp).reshape(-1, 3)
    T.flags.writeable = False
    return T


def _region_max(Q, b, box=None):
    """Float twin of :func:`reference.verifier.cylinder_mi.region_nearest_max`: the
    largest least distance from ``Q`` over the candidates in the polygon ``g.c <= b``
    (minus the open ``box = (lox, hix, loy, hiy)``)."""
    s = len(Q)
    lines, offs = G_DIRS, np.asarray(b, float)
    if box is not None:
        lines = np.vstack([G_DIRS, [[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]]])
        offs = np.concatenate([offs, [box[1], -box[0], box[3], -box[2]]])
    cands = []
    if s >= 3:
        T = _triples(s)
        A, B, Cc = Q[T[:, 0]], Q[T[:, 1]], Q[T[:, 2]]
        Bx, By = B[:, 0] - A[:, 0], B[:, 1] - A[:, 1]
        Cx, Cy = Cc[:, 0] - A[:, 0], Cc[:, 1] - A[:, 1]
        D = 2 * (Bx * Cy - By * Cx)
        b2, c2 = Bx * Bx + By * By, Cx * Cx + Cy * Cy
        with np.errstate(divide="ignore", invalid="ignore"):
            cands.append(np.column_stack([A[:, 0] + (Cy * b2 - By * c2) / D,
                                          A[:, 1] + (Bx * c2 - Cx * b2) / D]))
    if s >= 2:
        i, j = np.triu_indices(s, 1)
        a1, b1 = Q[j, 0] - Q[i, 0], Q[j, 1] - Q[i, 1]
        c1 = ((Q[j] ** 2).sum(1) - (Q[i] ** 2).sum(1)) / 2
        for (gx, gy), bk in zip(lines, offs):
            det = a1 * gy - gx * b1
            with np.errstate(divide="ignore", invalid="ignore"):
                cands.append(np.column_stack([(c1 * gy - bk * b1) / det,
                                              (a1 * bk - gx * c1) / det]))
    jj, kk = np.triu_indices(len(lines), 1)
    det = lines[jj, 0] * lines[kk, 1] - lines[kk, 0] * lines[jj, 1]
    with np.errstate(divide="ignore", invalid="ignore"):
        cands.append(np.column_stack([(offs[jj] * lines[kk, 1] - offs[kk] * lines[jj, 1]) / det,
                                      (lines[jj, 0] * offs[kk] - lines[kk, 0] * offs[jj]) / det]))
    X = np.concatenate(cands)
    X = X[np.all(np.isfinite(X), axis=1)]
    tol = 1e-9 * (float(np.abs(b).max()) + 1e-300)
    X = X[np.all(X @ G_DIRS.T <= b + tol, axis=1)]
    if box is not None:  # candidates on the box's sides stay (float noise)
        X = X[~((X[:, 0] > box[0] + tol) & (X[:, 0] < box[1] - tol) & (X[:, 1] > box[2] + tol)
                & (X[:, 1] < box[3] - tol))]
    if not len(X):
        return math.inf, None
    # the square root of the least square (sqrt is monotone and correctly rounded: the same
    # floats as the least root), without the (m, s, 2) array
    dist = np.sqrt(((X[:, 0, None] - Q[None, :, 0]) ** 2
                    + (X[:, 1, None] - Q[None, :, 1]) ** 2).min(axis=1))
    k = int(np.argmax(dist))
    return float(dist[k]), X[k]


def _lp_weights(A3, cbar, H, T, fix=None, b=None):
    """Weights of the LP ``max t, t <= v_i(theta)`` over the box ``|delta|_inf <= H,
    |tau|_inf <= T`` (``fix = (k, sigma)``: on its face ``delta_k = sigma H``) and, with
    ``b``, over the traces in the region ``G_DIRS . (cbar + delta) <= b``, from HiGHS' duals
    polished on the active set (any nonnegative weights are valid for the verifier; these
    make its bound tight): ``(bound, weights, delta, tau, region multipliers)`` or ``None``."""
    from scipy.optimize import linprog
    P = A3[:, :2] - cbar
    w = A3[:, 2]
    m = np.hypot(P[:, 0], P[:, 1])
    if not np.all(m > 0):
        return None
    a0 = ((P ** 2).sum(1) + m * m) / (2 * m)
    g = -np.column_stack([P, w[:, None] * P]) / m[:, None]
    hw = np.array([H, H, T, T])
    S = g * hw
    R0 = float(a0.mean())
    sc = max(float(np.ptp(a0)), float(np.abs(S).max()), 1e-300)
    A = np.hstack([-S / sc, np.ones((len(a0), 1))])
    rhs_ub = (a0 - R0) / sc
    K = 0
    if b is not None:
        K = len(G_DIRS)
        s0 = np.asarray(b, float) - G_DIRS @ cbar
        A = np.vstack([A, np.hstack([G_DIRS * H / sc, np.zeros((K, 3))])])
        rhs_ub = np.concatenate([rhs_ub, s0 / sc])
    bounds = [(-1, 1)] * 4 + [(None, None)]
    if fix is not None:
        bounds[fix[0]] = (fix[1], fix[1])
    res = linprog([0, 0, 0, 0, -1], A_ub=A, b_ub=rhs_ub, bounds=bounds, method="highs")
    if res.status == 2 and K and fix is not None:
        return _empty_face(A3, cbar, H, T, fix, b)
    if res.status != 0:
        return None
    dual = np.maximum(-np.asarray(res.ineqlin.marginals), 0.0)
    lam, mu = dual[:len(a0)], dual[len(a0):]
    if not lam.sum() > 0:
        return None
    mu, lam = mu / lam.sum(), lam / lam.sum()
    # polish (HiGHS' tolerances alone cost ~1e-9 of the radius): on the support, the
    # weights with sum 1 and a zero gradient in every coordinate not at a bound
    xi = res.x[:4]
    free = [k for k in range(4) if abs(xi[k]) < 1 - 1e-9 and not (fix and fix[0] == k)]
    sup = np.flatnonzero(lam > 1e-9 * lam.max())
    msup = np.flatnonzero(mu > 1e-9 * lam.max())
    gr = np.zeros((msup.size, 4))
    if K:
        gr[:, :2] = -G_DIRS[msup] * H
    M = np.vstack([np.concatenate([np.ones(sup.size), np.zeros(msup.size)])]
                  + [np.concatenate([S[sup, k], gr[:, k]]) / sc for k in free])
    rhs = np.zeros(M.shape[0])
    rhs[0] = 1.0
    sol = np.linalg.lstsq(M, rhs, rcond=None)[0]
    if (np.all(sol >= 0) and np.all(np.isfinite(sol)) and sol[:sup.size].sum() > 0
            and np.abs(M @ sol - rhs).max() < 1e-12):
        tot = sol[:sup.size].sum()
        lam, mu = np.zeros_like(lam), np.zeros_like(mu)
        lam[sup], mu[msup] = sol[:sup.size] / tot, sol[sup.size:] / tot
    aff0, aff = float(lam @ a0), lam @ g
    if K:
        aff0 += float(mu @ s0)
        aff = aff.copy()
        aff[:2] -= mu @ G_DIRS
    val = aff0 + T * math.hypot(aff[2], aff[3])
    for k in (0, 1):
        val += fix[1] * aff[k] * H if fix is not None and fix[0] == k else H * abs(aff[k])
    return val, lam, res.x[:2] * H, res.x[2:4] * T, mu


def _inside(c, b, c_in):
    """``c`` pulled toward the interior point ``c_in`` until it is in the region ``G_DIRS .
    c <= b`` with a margin (the faces' region multipliers count only for a centre in it)."""
    margin = 1e-9 * float(np.abs(b).max())
    top = np.asarray(b, float) - margin - G_DIRS @ c_in
    step = G_DIRS @ (c - c_in)
    t = 1.0
    for tk, sk in zip(top, step):
        if sk > 0 and tk < t * sk:
            t = max(tk / sk, 0.0)
    return c_in + t * (c - c_in)


def _empty_face(A3, cbar, H, T, fix, b):
    """Weights for a face ``delta_k = sigma H`` that holds no trace of the region: the
    face's LP without the region, plus region multipliers ``M mu`` where ``mu`` (sum 1)
    are the duals of ``max_face min_k s_k(delta) < 0``, so that the bound drops far below
    (any multipliers are valid; only a feasible face needs them small)."""
    from scipy.optimize import linprog
    plain = _lp_weights(A3, cbar, H, T, fix)
    if plain is None:
        return None
    s0 = np.asarray(b, float) - G_DIRS @ cbar
    sc = max(float(np.abs(s0).max()), H, 1e-300)
    A = np.hstack([G_DIRS * H / sc, np.ones((len(G_DIRS), 1))])
    bounds = [(-1, 1), (-1, 1), (None, None)]
    bounds[fix[0]] = (fix[1], fix[1])
    res = linprog([0, 0, -1], A_ub=A, b_ub=s0 / sc, bounds=bounds, method="highs")
    if res.status != 0 or not res.x[2] < 0:
        return plain
    mu = np.maximum(-np.asarray(res.ineqlin.marginals), 0.0)
    if not mu.sum() > 0:
        return plain
    drop = -float(res.x[2]) * sc  # max over the face of sum mu_k s_k is -drop
    M = (abs(plain[0]) + float(np.abs(A3).max()) + 1.0) / drop * 4 / mu.sum()
    return plain[0] - M * mu.sum() * drop, plain[1], plain[2], plain[3], M * mu


#: the faces of an LP cell's box, in the verifier's order (after the box itself)
_FACES = ((0, 1), (0, -1), (1, 1), (1, -1))


def _split_point(A3, cbar, H, T, b, tau):
    """The axis ``(delta*, tau*)`` of the box where the subset's least distance is largest
    (a vertex of the exact distances, not of the model expanded about ``cbar, u0``): a
    sequential LP, each step the model re-expanded about the current point (the points
    shifted by ``w tau*``), in a shrinking trust box; clipped inside the box."""
    d, t = np.zeros(2), np.asarray(tau, float).copy()
    h, tt = H, T
    for _ in range(4):
        A = A3.copy()
        A[:, :2] = A3[:, :2] - A3[:, 2:3] * t
        got = _lp_weights(A, cbar + d, h, tt, None, b)
        if got is None:
            break
        d, t = d + got[2], t + got[3]
        h, tt = h / 4, tt / 4
    return np.clip(d, -0.999 * H, 0.999 * H), np.clip(t, -0.999 * T, 0.999 * T)


def _sharp_part(A3, cbar, H, T, b, tau):
    """The verifier's sharp part (:func:`reference.verifier.cylinder_mi_sharp.
    sharp_box_upper`): the split point, for each of the 16 sub-boxes the weights and region
    multipliers minimising the largest value of the convex bound over its 16 vertices (an
    LP in the weights: each vertex's value is linear in them), and that bound in floats;
    ``(bound, part)`` or ``None``."""
    from scipy.optimize import linprog
    dstar, tstar = _split_point(A3, cbar, H, T, b, tau)
    split = np.concatenate([dstar, tstar])
    w = A3[:, 2]
    Pq = A3[:, :2] - cbar - dstar - w[:, None] * tstar
    m = np.hypot(Pq[:, 0], Pq[:, 1])
    if not np.all(m > 0):
        return None
    a0 = ((Pq ** 2).sum(1) + m * m) / (2 * m)
    g = -np.column_stack([Pq, w[:, None] * Pq]) / m[:, None]
    r0 = np.asarray(b, float) - G_DIRS @ (cbar + dstar)
    ends = np.array([H, H, T, T])
    sides = np.stack([-ends - split, ends - split])  # (2, 4): below, above
    V = np.array([[(v >> k) & 1 for k in range(4)] for v in range(16)], float)
    s, K = len(a0), len(G_DIRS)
    R0 = float(a0.min())
    blocks, phis, psis = [], [], []
    for box in range(16):
        X = V * sides[[(box >> k) & 1 for k in range(4)], range(4)]  # (16, 4) offsets
        xi, eta = X[:, :2], X[:, 2:]
        quad = (((xi[None, :, :] + w[:, None, None] * eta[None, :, :]) ** 2).sum(2)
                / (2 * m[:, None]))  # (s, 16)
        phi = a0[:, None] + g @ X.T + quad - R0
        psi = r0[:, None] - G_DIRS @ xi.T  # (K, 16)
        sc = max(float(np.abs(phi).max()), 1e-300)
        blocks.append(np.hstack([phi.T / sc, psi.T / sc, -np.ones((16, 1))]))
        phis.append(phi)
        psis.append(psi)
    # the 16 LPs are independent: one block-diagonal LP (one HiGHS call)
    from scipy.sparse import block_diag
    nb = s + K + 1
    eq = block_diag([np.r_[np.ones(s), np.zeros(K + 1)][None, :]] * 16)
    res = linprog(np.tile(np.r_[np.zeros(s + K), 1.0], 16), A_ub=block_diag(blocks),
                  b_ub=np.zeros(256), A_eq=eq, b_eq=np.ones(16),
                  bounds=([(0, None)] * (s + K) + [(None, None)]) * 16, method="highs")
    if res.status != 0:
        return None
    weights, region, worst = [], [], -math.inf
    for box in range(16):
        x = res.x[box * nb:(box + 1) * nb]
        lam, mu = np.maximum(x[:s], 0.0), np.maximum(x[s:s + K], 0.0)
        if not lam.sum() > 0:
            return None
        lam[lam < 1e-12 * lam.max()] = 0.0
        mu[mu < 1e-12 * lam.max()] = 0.0
        val = float(((lam @ (phis[box] + R0)) + mu @ psis[box]).max() / lam.sum())
        worst = max(worst, val)
        weights.append([float(t) for t in lam])
        region.append([float(t) for t in mu])
    return worst, {"split": [float(x) for x in split], "weights": weights, "region": region}


def _lp_part(A3, cbar, H, T, Q, b, target):
    """The LP part ``{center, h, weights, smax, region, tilt[, sharp]}`` with the least
    bound estimate over a few ``smax``, that estimate (the verifier's formula in floats)
    and the location of the far part's largest candidate when it is the larger part
    (else ``None``); ``None`` on failure.  The region's multipliers on the faces count
    only when ``cbar`` is in the region (the verifier's rule); the sharp part
    (:func:`_sharp_part`) only when the box part alone misses the target."""
    feasible = bool(np.all(G_DIRS @ cbar <= b))
    sols = [_lp_weights(A3, cbar, H, T, None, b)]
    for f in _FACES:  # a face outside the region: its LP without the region
        sols.append((feasible and _lp_weights(A3, cbar, H, T, f, b))
                    or _lp_weights(A3, cbar, H, T, f))
    if any(t is None for t in sols):
        return None
    P = A3[:, :2] - cbar
    m = np.hypot(P[:, 0], P[:, 1])
    aw = np.abs(A3[:, 2])
    tilt = np.asarray(sols[0][3], float)  # G(0) >= min_i v_i(0, tilt), |tilt|_2 <= T
    if math.hypot(*tilt) > T:
        tilt = tilt * (T / math.hypot(*tilt) * (1 - 1e-6))
    F0 = float(((((P ** 2).sum(1) + m * m) / (2 * m))
                - (P @ tilt) * A3[:, 2] / m).min())
    mb = max(t[0] for t in sols[1:])

    def E(s):
        return float(((math.sqrt(2) * s * H + aw * T) ** 2 / (2 * m)).max())

    zero = [0.0] * len(G_DIRS)
    box = sols[0][0] + E(1)
    sharp, tried = None, False
    best = None
    for smax in (1.0, 4.0, 16.0, 64.0):
        rest = max(mb + E(1), F0 + smax * (mb - F0) + E(smax))
        R = smax * H
        out, at = _region_max(Q, b, (cbar[0] - R, cbar[0] + R, cbar[1] - R, cbar[1] + R))
        out += float(aw.max()) * T
        if box > max(target, rest, out) and not tried:
            # the box limits: its sharp part (16 small LPs) is worth computing
            tried = True
            got = _sharp_part(A3, cbar, H, T, b, tilt)
            if got is not None and got[0] < box:
                sharp, box = got, got[0]
        inner = max(box, rest)
        val = max(inner, out)
        if best is None or val < best[0]:
            lp = {"center": [float(cbar[0]), float(cbar[1])], "h": float(H),
                  "smax": smax, "weights": [[float(x) for x in t[1]] for t in sols],
                  "region": [[float(x) for x in t[4]] if len(t[4]) else zero for t in sols],
                  "tilt": [float(tilt[0]), float(tilt[1])]}
            if sharp is not None:
                lp["sharp"] = sharp[1]
            best = (val, lp, at if out >= inner else None)
        if val <= target:
            break
    return best
