"""Radial checks and exact extremes of points about a claimed circle centre (verifier kernels).

Nothing here calls an optimiser.  Two kernels, both decided on the exact input: a float
filter with the error bound of :func:`reference.exact.numbers.sqdist_error_bound`, then
:class:`fractions.Fraction` for the undecided few:

* :func:`radial_classify`: the exact signs of ``|p_i - c|^2 - rho_k^2`` for every point and
  every claimed radius (:class:`RadialSigns`);
* :func:`exact_extremes`: the farthest and nearest points from a centre, their exact
  squared distances and the points within a band of them (:class:`Extremes`).

:func:`centre_floats` rounds an exact centre to floats with a bound on the rounding.  The
candidate centres, the width bounds and the orientation tests are in
:mod:`reference.verifier.circle_geometry`; the solvers use these kernels too.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from fractions import Fraction

import numpy as np

from reference.exact.numbers import float_down, float_up, sqdist_error_bound, sqrt_bounds, TINY, U
from reference.exact.points import PointSet



def centre_floats(C):
    """The nearest floats of an exact centre and a bound on their distance from it.

    ``C`` is a pair of Fractions (or floats).  Returns ``((cx, cy), delta)`` with
    ``max(|cx - Cx|, |cy - Cy|) <= delta``; ``delta`` is 0 when the centre is two floats.
    """
    cx, cy = float(C[0]), float(C[1])
    dx = abs(Fraction(cx) - Fraction(C[0]))
    dy = abs(Fraction(cy) - Fraction(C[1]))
    return (cx, cy), float_up(max(dx, dy))


# --------------------------------------------------------------------------- radial checks

class RadialSigns:
    """Exact signs of ``|p_i - c|^2 - rho_k^2`` for every point ``i`` and radius ``rho_k``.

    Stored compactly: the bulk of the points, proved by the float filter to lie in one gap
    between the radii, share one sign vector; the rest carry their own signs.
    """

    def __init__(self, m, bulk_signs, rest_idx, rest_signs, n_exact):
        self.m = m  # the bulk is the complement of rest_idx
        self.bulk_signs = bulk_signs
        self.rest_idx = rest_idx
        self.rest_signs = rest_signs
        self.n_exact = n_exact
        self.n_bulk = m - rest_idx.size

    def where(self, k, test):
        """Sorted point positions whose sign for radius ``k`` satisfies ``test`` (a function
        of an int8 array returning a boolean array)."""
        hits = self.rest_idx[test(self.rest_signs[k])]
        if self.n_bulk and bool(test(np.array([self.bulk_signs[k]], dtype=np.int8))[0]):
            bulk = np.setdiff1d(np.arange(self.m), self.rest_idx)
            hits = np.union1d(hits, bulk)
        return np.sort(hits)

    def first(self, k, test):
        """The smallest position satisfying ``test``, or ``None``."""
        w = self.where(k, test)
        return int(w[0]) if w.size else None


def _sqdist_error(ps: PointSet, v, whole: bool, cx: float, cy: float, delta: float) -> float:
    """A bound on the error of every float squared distance ``(x - cx)^2 + (y - cy)^2`` of
    the points ``v`` (all of ``ps`` when ``whole``; then its cached bounding box), the
    centre's own rounding ``delta`` and the data's representation error included
    (:func:`reference.exact.numbers.sqdist_error_bound`)."""
    if whole:
        xmin, xmax, ymin, ymax = ps.bbox()
    else:
        xmin, xmax = float(v[:, 0].min()), float(v[:, 0].max())
        ymin, ymax = float(v[:, 1].min()), float(v[:, 1].max())
    # |fl(x) - cx| <= max(xmax - cx, cx - xmin) up to the rounding of that subtraction
    ax = max(xmax - cx, cx - xmin, 0.0) * (1 + 4 * U)
    ay = max(ymax - cy, cy - ymin, 0.0) * (1 + 4 * U)
    return sqdist_error_bound(ax, ay, ps.representation_error() + delta) + TINY


def radial_classify(ps: PointSet, center, radii, *, idx=None) -> RadialSigns:
    """Exact signs of ``|p_i - c|^2 - rho^2`` for every radius ``rho`` in ``radii``.

    Parameters
    ----------
    ps : PointSet
    center : (float, float)
        Exact binary centre.
    radii : sequence of float
        Exact binary radii (``rho >= 0``).
    idx : array of int, optional
        Restrict to these points (positions in the result refer to ``idx``).

    Returns
    -------
    RadialSigns
        Decided exactly: the float filter (error bound of
        :func:`reference.exact.numbers.sqdist_error_bound`) settles all but the points within the
        bound of some circle, which are decided in rational arithmetic.
    """
    from reference.exact.passes import radial_outside
    v = ps.values if idx is None else ps.values[np.asarray(idx, dtype=np.intp)]
    (cx, cy), delta = centre_floats(center)
    m = v.shape[0]
    k_r = len(radii)
    if m == 0:
        return RadialSigns(0, np.zeros(k_r, np.int8),
                           np.zeros(0, np.intp), np.zeros((k_r, 0), np.int8), 0)
    e = _sqdist_error(ps, v, idx is None, cx, cy, delta)
    r2 = np.array([float(r) * float(r) for r in radii])
    margin = e + 2 * U * r2
    hi = np.nextafter(r2 + margin, np.inf)
    lo = np.nextafter(r2 - margin, -np.inf)
    # the gap between uncertainty bands that holds most of a sample of the points
    edges_lo = np.concatenate([[-np.inf], np.sort(hi)])
    edges_hi = np.concatenate([np.sort(lo), [np.inf]])
    smp = v[:: max(1, m // 1000)]
    sd2 = (smp[:, 0] - cx) ** 2 + (smp[:, 1] - cy) ** 2
    counts = [int(np.count_nonzero((sd2 > a) & (sd2 < b))) for a, b in zip(edges_lo, edges_hi)]
    g = int(np.argmax(counts))
    g_lo, g_hi = edges_lo[g], edges_hi[g]
    if not g_lo < g_hi:
        g_lo, g_hi = np.inf, -np.inf  # empty gap: every point is "rest"
    rest, rd, _, _ = radial_outside(v, cx, cy, g_lo, g_hi)
    bulk_signs = np.where(r2 <= g_lo, 1, -1).astype(np.int8)
    rest_signs = np.zeros((k_r, rest.size), dtype=np.int8)
    n_exact = 0
    fc = None
    for k in range(k_r):
        sk = rest_signs[k]
        sk[rd > hi[k]] = 1
        sk[rd < lo[k]] = -1
        und = np.flatnonzero((rd <= hi[k]) & (rd >= lo[k]))
        if und.size:
            n_exact += int(und.size)
            if fc is None:
                fc = (Fraction(center[0]), Fraction(center[1]))
            fr2 = Fraction(float(radii[k])) ** 2
            for j in und:
                pos = int(rest[j])
                i = pos if idx is None else int(np.asarray(idx)[pos])
                px, py = ps.exact(i)
                q = (px - fc[0]) ** 2 + (py - fc[1]) ** 2 - fr2
                sk[j] = (q > 0) - (q < 0)
    return RadialSigns(m, bulk_signs, rest, rest_signs, n_exact)


# ------------------------------------------------------------------ exact extremes

@dataclass(frozen=True)
class Extremes:
    """Exact farthest and nearest squared distances of the points from an exact centre.

    Attributes
    ----------
    max_d2, min_d2 : Fraction
        ``max_i |p_i - c|^2`` and ``min_i |p_i - c|^2``, exactly.
    i_max, i_min : int
        A point attaining each.
    outer, inner : tuple of int
        The points within ``band`` of the outer / inner circle:
        ``sqrt(d_i^2) + band >= sqrt(max_d2)`` / ``sqrt(d_i^2) - band <= sqrt(min_d2)``,
        decided on 110-bit square-root bounds.
    n_exact : int
        Points whose squared distance was computed in rational arithmetic.
    rows : tuple of (int, Fraction)
        Those points and their exact squared distances (every point within ``band`` of an
        extreme circle is among them), for :meth:`within`.
    """

    max_d2: Fraction
    min_d2: Fraction
    i_max: int
    i_min: int
    outer: tuple
    inner: tuple
    n_exact: int
    rows: tuple = field(default=(), repr=False, compare=False)

    def within(self, band: float) -> "Extremes":
        """The same extremes with the contacts of a band no wider than the one they were
        computed with (its rows hold every such point): ``outer`` / ``inner`` by the rule
        of :func:`exact_extremes`, decided on the kept exact squared distances.

        Examples
        --------
        >>> from reference.exact.points import PointSet
        >>> ps = PointSet(np.array([[1.0, 0.0], [0.0, 1.0 + 1e-9], [-1.0, 0.0], [0.0, -0.5]]))
        >>> wide = exact_extremes(ps, (0, 0), 1e-6)
        >>> wide.outer, wide.within(0.0).outer, exact_extremes(ps, (0, 0)).outer
        ((0, 1, 2), (1,), (1,))
        """
        return replace(self, **_contacts(self.rows, self.max_d2, self.min_d2, band))

    def width_bounds(self) -> tuple[float, float]:
        """Floats ``lo <= sqrt(max_d2) - sqrt(min_d2) <= hi`` (rounded outward)."""
        if self.max_d2 == self.min_d2:
            return 0.0, 0.0
        far_lo, far_hi = sqrt_bounds(self.max_d2)
        near_lo, near_hi = sqrt_bounds(self.min_d2)
        return float_down(far_lo - near_hi), float_up(far_hi - near_lo)

    def radii(self) -> tuple[float, float]:
        """Floats ``r_in <= sqrt(min_d2)`` and ``r_out >= sqrt(max_d2)``, the tightest."""
        return float_down(sqrt_bounds(self.min_d2)[0]), float_up(sqrt_bounds(self.max_d2)[1])


def exact_extremes(ps: PointSet, C, band: float = 0.0, *, idx=None,
                   max_exact: int = 200_000) -> Extremes | None:
    """The exact extreme distances of the points from the exact centre ``C``.

    One float pass finds the float extremes; the float filter (error bound of
    :func:`reference.exact.numbers.sqdist_error_bound`, widened by the centre's own rounding)
    keeps every point that could be the true extreme or lie within ``band`` of an extreme
    circle; those are evaluated in rational arithmetic.  Returns ``None`` when more than
    ``max_exact`` points need rational arithmetic (a centre so far from the data that
    float64 cannot tell the points apart), so that the caller can answer ``undecided``.

    ``idx`` restricts the computation to those points (positions refer to ``ps``).
    """
    from reference.exact.passes import extreme_candidates
    sel = None if idx is None else np.asarray(idx, dtype=np.intp)
    v = ps.values if sel is None else ps.values[sel]
    (cx, cy), delta = centre_floats(C)
    e = _sqdist_error(ps, v, sel is None, cx, cy, delta)
    # a point within band of the outer circle has d >= sqrt(max) - band >= s (every
    # rounding taken downward), so its float d2 is >= s^2 - e; likewise inside (the
    # thresholds s, thr_out, t, thr_in are in reference.exact.passes.extreme_candidates)
    got = extreme_candidates(v, cx, cy, e, band)
    if got is None:
        return None
    pos = got[0]
    if pos.size > max_exact:
        return None
    pts = pos if sel is None else sel[pos]
    fc = (Fraction(C[0]), Fraction(C[1]))
    d2 = []
    for i in pts:
        px, py = ps.exact(int(i))
        d2.append((px - fc[0]) ** 2 + (py - fc[1]) ** 2)
    k_max = max(range(len(d2)), key=d2.__getitem__)
    k_min = min(range(len(d2)), key=d2.__getitem__)
    M, m = d2[k_max], d2[k_min]
    rows = tuple(zip((int(i) for i in pts), d2))
    return Extremes(M, m, int(pts[k_max]), int(pts[k_min]), n_exact=len(d2), rows=rows,
                    **_contacts(rows, M, m, band))


def _contacts(rows, M, m, band) -> dict:
    """``outer`` / ``inner``: the rows ``(i, d2)`` with ``sqrt(d2) + band >= sqrt(M)`` /
    ``sqrt(d2) - band <= sqrt(m)`` (110-bit square-root bounds; the extremes themselves
    always)."""
    M_lo = sqrt_bounds(M)[0]
    m_hi = sqrt_bounds(m)[1]
    fb = Fraction(band)
    outer, inner = [], []
    for i, q in rows:
        if q == M or sqrt_bounds(q)[1] + fb >= M_lo:
            outer.append(i)
        if q == m or sqrt_bounds(q)[0] - fb <= m_hi:
            inner.append(i)
    return {"outer": tuple(sorted(outer)), "inner": tuple(sorted(inner))}
