"""Separating sub-pixel edge points into the margin arc and the two cutting edges (the
second step of :func:`tolerance.drill.measure_drill_image`).

Separation
    The margin is the largest set of points consistent with one ellipse (seeded RANSAC over
    5-point direct fits, then iterated orthogonal refits with a 3-sigma band); the cutting
    edges are the two largest straight runs among the remaining points (seeded RANSAC over
    point pairs, the longest contiguous run; runs on one line separated by gaps of up to
    ``max_gap`` count as one, so that a chip, whose points leave the line, does not cut a
    cutting edge in two).  No margin arc (fewer than 20 % of the edge
    points on one ellipse, or an arc under 45 degrees) or fewer than two straight edges is an
    error, never a guess.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from reference import InvalidInputError

from ..ellipse import EllipseFitError, conic_to_geometric, ellipse_distance, fit_ellipse
from ..ellipse._algebraic import _fit_direct
from ..ellipse._common import normalize_points
from ._measure import fit_line

__all__ = ["separate_outline", "OutlineParts"]


@dataclass(frozen=True)
class OutlineParts:
    """Edge points split into the margin arc, the two cutting edges and the rest.

    Attributes
    ----------
    points : numpy.ndarray
        ``(n, 2)`` sub-pixel edge points.
    margin, edge1, edge2 : numpy.ndarray
        Disjoint boolean masks into ``points``; points in none of them are "the rest".

    Examples
    --------
    >>> import numpy as np
    >>> from tolerance.drill import separate_outline
    >>> t = np.radians(np.linspace(-150, 150, 600))
    >>> arc = np.column_stack([100 * np.cos(t), 100 * np.sin(t)])
    >>> s = np.linspace(0, 80, 160)
    >>> parts = separate_outline(np.vstack([arc, np.column_stack([-86.6 + s, 50 + 0 * s]),
    ...                                     np.column_stack([86.6 - s, -50 + 0 * s])]))
    >>> parts.points.shape, bool((parts.margin & parts.edge1).any())
    ((920, 2), False)
    """

    points: np.ndarray
    margin: np.ndarray       # boolean masks into ``points``
    edge1: np.ndarray
    edge2: np.ndarray


def _ransac_ellipse(p, rng, tol, iters=300, max_score=4000):
    """Seeded RANSAC over 5-point direct fits, scored on at most ``max_score`` points."""
    n = len(p)
    sub = p if n <= max_score else p[rng.choice(n, max_score, replace=False)]
    best, best_count = None, 0
    m, s, q = normalize_points(sub)
    for _ in range(iters):
        idx = rng.choice(len(sub), 5, replace=False)
        try:
            v = _fit_direct(q[idx])[0]
        except (EllipseFitError, np.linalg.LinAlgError):
            continue
        g = conic_to_geometric(v)
        if not g.is_ellipse or g.semi_axes[1] < 0.5 * g.semi_axes[0]:
            continue
        d = np.abs(ellipse_distance(q, g.center, g.semi_axes, g.angle)) * s
        cnt = int(np.count_nonzero(d < tol))
        if cnt > best_count:
            best_count, best = cnt, g
    if best is None:
        return None
    c = (m[0] + s * best.center[0], m[1] + s * best.center[1])
    ax = (s * best.semi_axes[0], s * best.semi_axes[1])
    return np.abs(ellipse_distance(p, c, ax, best.angle)) < tol


def _refine_margin(p, mask, band_min):
    for _ in range(6):
        fit = fit_ellipse(p[mask], "geometric")
        d = fit.residuals(p)
        sd = float(np.sqrt(np.mean(d[mask] ** 2)))
        new = np.abs(d) < max(3.0 * sd, band_min)
        if np.array_equal(new, mask):
            break
        mask = new
    return fit, mask


def _longest_run(ts, max_gap, step=4.0):
    """``(lo, hi)``: the slice of sorted coordinates ``ts`` holding the most points whose
    neighbours are at most ``step`` apart, runs separated by at most ``max_gap`` joined."""
    breaks = np.flatnonzero(np.diff(ts) > step)
    starts = np.concatenate([[0], breaks + 1])
    ends = np.concatenate([breaks + 1, [len(ts)]])
    # join consecutive runs across gaps of at most max_gap (a chip's length)
    js, je = [int(starts[0])], [int(ends[0])]
    for a, b in zip(starts[1:], ends[1:]):
        if ts[a] - ts[je[-1] - 1] <= max_gap:
            je[-1] = int(b)
        else:
            js.append(int(a))
            je.append(int(b))
    sizes = [e - b for b, e in zip(js, je)]
    k = int(np.argmax(sizes))
    return js[k], je[k]


def _ransac_line(p, rng, tol, iters=400, max_score=4000, max_gap=4.0):
    n = len(p)
    if n > max_score:   # score on a subset, then take the run on all points
        sub = rng.choice(n, max_score, replace=False)
        run, _ = _ransac_line(p[sub], rng, tol, iters, max_score, max_gap)
        if run is None:
            return None, 0
        q = p[sub][run]
        ln = fit_line(q)
        r = np.abs(ln.distance(p))
        inl = r < tol
        t = (p - np.array(ln.point)) @ np.array(ln.direction)
        idx = np.flatnonzero(inl)
        order = np.argsort(t[idx])
        lo, hi = _longest_run(t[idx][order], max_gap)
        out = np.zeros(n, bool)
        out[idx[order[lo:hi]]] = True
        return out, int(out.sum())
    best, best_count = None, 0
    for _ in range(iters):
        i, j = rng.choice(n, 2, replace=False)
        d = p[j] - p[i]
        L = math.hypot(*d)
        if L < 1e-9:
            continue
        nrm = np.array([-d[1], d[0]]) / L
        r = np.abs((p - p[i]) @ nrm)
        inl = r < tol
        # longest contiguous run along the line (gaps < 4 px)
        t = (p[inl] - p[i]) @ (d / L)
        idx = np.flatnonzero(inl)
        order = np.argsort(t)
        lo, hi = _longest_run(t[order], max_gap)
        cnt = hi - lo
        if cnt > best_count:
            best_count = cnt
            run = np.zeros(n, bool)
            run[idx[order[lo:hi]]] = True
            best = run
    return best, best_count


def separate_outline(points, *, seed: int = 0, tol: float = 1.0,
                     max_gap: float | None = None) -> OutlineParts:
    """Split sub-pixel outline points into margin arc and the two cutting edges.

    Raises ``InvalidInputError`` when no margin arc or fewer than two straight edges are
    found (the image is not a drill tip).

    Parameters
    ----------
    points : array_like, (n, 2)
        Outline points, e.g. from :func:`extract_edges`; at least 50.
    seed : int, keyword-only
        Seed of the RANSAC sampling (the split is reproducible).
    tol : float, keyword-only
        RANSAC inlier distance of the margin ellipse, pixels; the margin refits keep the
        points within ``max(3 sigma, tol / 2)`` of the ellipse, the lines use ``tol / 2``.
    max_gap : float, optional, keyword-only
        Longest gap (pixels) along a cutting edge bridged by one edge (a chip); default
        half the margin ellipse's minor semi-axis.

    Returns
    -------
    OutlineParts

    Examples
    --------
    >>> t = np.radians(np.linspace(-150, 150, 600))
    >>> arc = np.column_stack([100 * np.cos(t), 100 * np.sin(t)])
    >>> s = np.linspace(0, 80, 160)
    >>> e1 = np.column_stack([-86.6 + s, 50 + 0 * s])
    >>> e2 = np.column_stack([86.6 - s, -50 + 0 * s])
    >>> parts = separate_outline(np.vstack([arc, e1, e2]))
    >>> # (the edge points at A and C lie on the arc too and go to the margin)
    >>> int(parts.margin.sum()) >= 590, int(parts.edge1.sum()), int(parts.edge2.sum())
    (True, 158, 158)
    """
    p = np.asarray(points, dtype=float)
    n = len(p)
    if n < 50:
        raise InvalidInputError(f"image: only {n} edge points found; not a drill tip "
                                "(no margin arc found)")
    rng = np.random.default_rng(seed)
    mask = _ransac_ellipse(p, rng, tol)
    if mask is None or mask.sum() < max(20, 0.2 * n):
        raise InvalidInputError("image: no margin arc found (no ellipse carries 20 % of the "
                                f"{n} edge points); not a drill tip")
    fit, mask = _refine_margin(p, mask, 0.5 * tol)
    c = np.array(fit.center)
    ang = np.sort(np.arctan2(p[mask, 1] - c[1], p[mask, 0] - c[0]))
    gaps = np.diff(np.concatenate([ang, [ang[0] + 2 * np.pi]])) if len(ang) else np.array([2 * np.pi])
    big = np.flatnonzero(gaps > np.radians(3))
    if len(big) == 0:
        longest = 2 * np.pi
    else:   # longest run of arc between two gaps wider than 3 degrees
        ends = ang[big]
        starts = np.roll(ang[(big + 1) % len(ang)], 1)
        longest = float(np.max((ends - starts) % (2 * np.pi)))
    ratio = fit.semi_axes[1] / fit.semi_axes[0]
    if mask.sum() < max(20, 0.2 * n) or longest < np.radians(45) or ratio < 0.5:
        raise InvalidInputError(
            "image: no margin arc found (best ellipse: longest continuous arc "
            f"{math.degrees(longest):.0f} degrees, axis ratio {ratio:.2f}, "
            f"{int(mask.sum())} of {n} points); not a drill tip")
    if max_gap is None:
        max_gap = 0.5 * min(fit.semi_axes)
    rest = ~mask
    lines = []
    avail = rest.copy()
    for _ in range(2):
        idx = np.flatnonzero(avail)
        if len(idx) < 10:
            break
        run, cnt = _ransac_line(p[idx], rng, 0.5 * tol, max_gap=max_gap)
        if run is None or cnt < max(10, 0.02 * n):
            break
        sel = np.zeros(n, bool)
        sel[idx[run]] = True
        ext = np.ptp((p[sel] - p[sel].mean(0)) @ np.array(fit_line(p[sel]).direction))
        if ext < 0.1 * min(fit.semi_axes):
            break
        lines.append(sel)
        avail &= ~sel
    if len(lines) < 2:
        raise InvalidInputError("image: fewer than two straight cutting edges found; "
                                "not a drill tip")
    return OutlineParts(points=p, margin=mask, edge1=lines[0], edge2=lines[1])
