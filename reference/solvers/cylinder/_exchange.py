"""The cylinder solvers' 2-D exchange: a small subset of a cell's points whose projection
along the cell's direction has nearly the 2-D minimum zone (MZ) or smallest circle (MC) of
the whole projected pool, and the float 2-D zone helpers it ranks candidates with.

Nothing here is trusted: a cell's bound is proved by :mod:`reference.verifier.cylinder`
(on :mod:`reference.verifier.cylinder_cells`) whatever subset is chosen; a better subset
gives a larger bound, a smaller one verifies faster.  The branch and bound that calls
:func:`_exchange_subset` is in :mod:`reference.solvers.cylinder._common`.
"""

from __future__ import annotations

from functools import lru_cache
from itertools import combinations
import math

import numpy as np



def _zone_2d(Q):
    """The float 2-D minimum zone of the few points ``Q``, as
    :func:`reference.solvers.circle.mzc._mzc_on_subset` with ``top=1`` returns it:
    ``([(width, ids)], (strip width, pair))`` (``[]`` when no candidate is finite).

    Every circumcentre and 2-2 bisector crossing (two bisectors by Cramer's rule, relative
    to one of the points), each evaluated from the squared distances only: ``max d - min d = (max d^2 - min d^2)
    / (max d + min d)``, one root per candidate instead of one per candidate and point.
    The centred cell projections keep the centres near the points, where this loses no
    accuracy that matters to a float estimate (the verifier recomputes every bound).

    Examples
    --------
    >>> t = np.arange(8) * np.pi / 4
    >>> r = 1 + 0.01 * (np.arange(8) % 2)
    >>> (w, ids), = _zone_2d(np.column_stack([r * np.cos(t), r * np.sin(t)]))[0]
    >>> round(w, 12)
    0.01
    """
    tri, p2, rows, ii, jj = _zone_rows(len(Q))
    x, y = Q[:, 0], Q[:, 1]
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        cxs = cys = None
        if len(rows):
            P = Q[rows]                                  # (m, 4, 2)
            rel = P[:, 1:] - P[:, :1]                    # j, k, l relative to i
            n1, n2 = rel[:, 0], rel[:, 2] - rel[:, 1]    # the two bisectors' normals
            h1 = 0.5 * (n1 * n1).sum(axis=1)
            h2 = 0.5 * ((rel[:, 2] ** 2).sum(axis=1) - (rel[:, 1] ** 2).sum(axis=1))
            det = n1[:, 0] * n2[:, 1] - n2[:, 0] * n1[:, 1]
            cxs = P[:, 0, 0] + (h1 * n2[:, 1] - h2 * n1[:, 1]) / det
            cys = P[:, 0, 1] + (n1[:, 0] * h2 - n2[:, 0] * h1) / det
        ranked = []
        if cxs is not None:
            CX, CY = cxs, cys
            dx, dy = x[None, :] - CX[:, None], y[None, :] - CY[:, None]
            d2 = dx * dx + dy * dy
            hi, lo = d2.max(axis=1), d2.min(axis=1)
            w = (hi - lo) / (np.sqrt(hi) + np.sqrt(lo))
            w[~np.isfinite(w)] = np.inf
            k = int(np.argmin(w))
            if math.isfinite(w[k]):
                ids = tri[k] if k < len(tri) else p2[k - len(tri)]
                ranked = [(float(w[k]), tuple(int(t) for t in ids))]
        # the strip at infinity: the thinnest strip has a side through two points, so the
        # least over pairs of the spread of the points along the pair's normal
        edge = Q[jj] - Q[ii]
        normal = np.column_stack([-edge[:, 1], edge[:, 0]]) / np.hypot(edge[:, 0], edge[:, 1])[:, None]
        sw = np.ptp(normal @ (Q - Q.mean(axis=0)).T, axis=1)
    sw[~np.isfinite(sw)] = np.inf
    j = int(np.argmin(sw)) if sw.size else -1
    strip = (float(sw[j]), (int(ii[j]), int(jj[j]))) if j >= 0 else (math.inf, None)
    return ranked, strip


@lru_cache(maxsize=64)
def _zone_rows(s: int):
    """The index arrays :func:`_zone_2d` uses on ``s`` points: the triples and 2-2
    configurations (:func:`reference.verifier.circle_geometry.mzc_candidate_ids`), every
    candidate as the crossing of two bisectors ``(i, j)`` and ``(k, l)`` solved relative to
    point ``i`` (a triple ``(a, b, c)`` is ``(a, b)`` and ``(a, c)``), and the pairs."""
    from reference.verifier.circle_geometry import mzc_candidate_ids
    tri, p2 = mzc_candidate_ids(s)
    rows = np.concatenate([tri[:, [0, 1, 0, 2]], p2]) if len(tri) else np.asarray(p2)
    ii, jj = np.triu_indices(s, 1)
    for a in (rows, ii, jj):
        a.setflags(write=False)   # cached: shared by every call
    return tri, p2, rows, ii, jj


def _centre_of(Q, ids):
    """Float centre of a candidate configuration of the 2-D points ``Q``: the circumcentre
    of 3 ids, or the crossing of the bisectors of ``(0, 1)`` and ``(2, 3)`` for 4 (as
    :func:`_zone_2d` ranks them)."""
    P = Q[list(ids)]
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        if len(ids) == 3:
            (bx, by), (cx, cy) = P[1] - P[0], P[2] - P[0]
            d = 2 * (bx * cy - by * cx)
            b2, c2 = bx * bx + by * by, cx * cx + cy * cy
            return P[0] + np.array([(cy * b2 - by * c2) / d, (bx * c2 - cx * b2) / d])
        (a1, b1), uu, vv = P[1] - P[0], P[2] - P[0], P[3] - P[0]
        a2, b2 = vv - uu
        c1 = 0.5 * (a1 * a1 + b1 * b1)
        c2 = 0.5 * (vv @ vv - uu @ uu)
        det = a1 * b2 - a2 * b1
        return P[0] + np.array([(c1 * b2 - c2 * b1) / det, (a1 * c2 - a2 * c1) / det])


def _mec_float(Q):
    """Float smallest enclosing circle ``(centre, radius)`` of a few 2-D points: the
    largest smallest circle of a pair or an acute triple (Helly: the smallest circle of a
    set is that of one of its pairs or triples)."""
    best = (None, -1.0)
    m = len(Q)
    for i in range(m):
        for j in range(i + 1, m):
            r = float(np.hypot(*(Q[i] - Q[j]))) / 2
            if r > best[1]:
                best = ((Q[i] + Q[j]) / 2, r)
    for ids in combinations(range(m), 3):
        A, B, Cc = Q[list(ids)]
        a2, b2, c2 = ((B - Cc) ** 2).sum(), ((A - Cc) ** 2).sum(), ((A - B) ** 2).sum()
        if a2 <= b2 + c2 and b2 <= a2 + c2 and c2 <= a2 + b2:
            c = _centre_of(Q, ids)
            if np.all(np.isfinite(c)):
                r = float(np.hypot(*(A - c)))
                if r > best[1]:
                    best = (c, r)
    return best


#: most points of a cell's subset from the exchange (the verifier's cost grows as s^4)
EXCHANGE_CAP = 10


def _exchange_subset(v, pool, u, method, start, cap: int | None = None, rounds: int = 8,
                     with_value: bool = False, enough: float = math.inf, centred=None,
                     where=None):
    """A small subset of ``pool`` whose projection along ``u`` has (in floats) nearly the
    2-D minimum zone (MZ) or smallest circle (MC) of the whole projected pool: from
    ``start`` (indices of data points), add the pool's farthest (and, MZ, nearest) point
    about the subset's own zone while it lies outside, up to ``cap`` points.  A cell's
    bound grows with its subset's 2-D value, and the verifier's cost with the subset's
    size, so the essential points are what a cell needs.  ``with_value``: also return
    the subset's float 2-D value when the exchange computed it last (else ``None``).
    ``enough``: stop as soon as the subset's 2-D value reaches it (a cell far from the
    optimum needs a bound, not the pool's zone: fewer points verify faster).  ``centred``,
    ``where``: ``v[pool]`` minus its mean and ``{data index: pool position}``, if the caller
    keeps them (the same values as computed here)."""
    from reference.solvers.cylinder._common import frame  # _common imports this module
    cap = EXCHANGE_CAP if cap is None else cap
    u, e1, e2 = frame(u)
    c = v[pool] - v[pool].mean(axis=0) if centred is None else centred
    Q = np.column_stack([c @ e1, c @ e2])
    if where is None:
        where = {int(t): k for k, t in enumerate(pool)}
    S = [where[int(i)] for i in start if int(i) in where]
    S = list(dict.fromkeys(S))
    tol = 1e-12 * float(np.abs(Q).max())
    value = None
    for _ in range(rounds):
        value = None
        if len(S) >= cap:
            break
        if method == "MC":
            centre, R = _mec_float(Q[S])
            r = np.hypot(*(Q - centre).T)
            i = int(np.argmax(r))
            if not r[i] > R + tol or R >= enough:
                value = R
                break
            S.append(i)
            continue
        if len(set(map(tuple, Q[S].tolist()))) < 4:  # distinct points (np.unique costs more)
            break
        ranked, strip = _zone_2d(Q[S])
        if not ranked or strip[0] <= ranked[0][0]:
            break
        if ranked[0][0] >= enough:
            value = ranked[0][0]
            break
        centre = _centre_of(Q[S], ranked[0][1])
        if not np.all(np.isfinite(centre)):
            break
        r = np.hypot(*(Q - centre).T)
        rs = r[S]
        add = [i for i in (int(np.argmax(r)), int(np.argmin(r)))
               if r[i] > rs.max() + tol or r[i] < rs.min() - tol]
        add = [i for i in add if i not in S][:cap - len(S)]
        if not add:
            value = min(strip[0], ranked[0][0])
            break
        S += add
    sub = sorted(set(int(pool[k]) for k in S))
    return (sub, value) if with_value else sub
