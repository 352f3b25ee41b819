"""The convex hull of points in space, checked exactly (the maximum inscribed sphere's
region ``K = conv P``, :mod:`reference.verifier.sphere`).

A certificate lists the hull as outward triangles of point indices.  :func:`hull_problem`
proves that they bound ``K`` (closed oriented surface, every point on the inner side of
every facet's plane, every facet with a point strictly inside), :func:`exact_in_hull3`
decides whether an exact point is in ``K``.  Both decide signs of orientation
determinants ``det(p_j - p_i, p_k - p_i, x - p_i)``: a float filter with a proved error
bound (Shewchuk's orient3d bound plus the data's representation error and the rounding
of an exact point to floats), rationals for what the filter leaves open.  For large
inputs the filter runs in a compiled loop (:func:`reference.exact._kernels.facet_scan`)
computing the same bound, and for larger ones over an octree of boxes
(:func:`reference.exact._kernels.facet_scan_tree`): the orientation is affine in the
point, so a box whose 8 corners are proved strictly inside a facet's plane holds only
points strictly inside it (each box holds every exact point of its node: the float
extremes widened by the representation error), and only the points of the boxes near
the plane are tested one by one.
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np

from reference.exact.numbers import TINY, U
from reference.exact.passes import JIT_MIN_ROWS, kernels
from reference.exact.points import PointSet
from reference.verifier.sphere_geometry import _cross, _dot, _sub3, centre_floats3

#: most facet-point pairs a hull check takes on (``undecided`` beyond): 200,000 facets over
#: 100,000 points is 2e10, which the octree scan does in about 3.5 s (the work it actually
#: does has its own budget, :data:`MAX_TREE_WORK`)
MAX_HULL_WORK = 100_000_000_000

#: most signs the float filter may leave to rationals in one hull check
MAX_HULL_EXACT = 100_000

#: facet-point tests from which :func:`facet_scan` runs the compiled loop
_JIT_WORK = 1 << 23

#: facet-point tests from which it runs the compiled loop over an octree of boxes
_TREE_WORK = 1 << 28

#: most box-corner and point tests of the octree scan (seconds; ``undecided`` beyond)
MAX_TREE_WORK = 4_000_000_000

#: Shewchuk's orient3d errboundA, ``(7 + 56 u) u`` times the permanent
_O3_ERR = (7.0 + 56.0 * U) * U


def _det3(a, b, c):
    return _dot(a, _cross(b, c))


def _facet_rows(v, tris):
    """Per facet ``(i, j, k)``: the float edges ``a = fl(p_j - p_i)``, ``b = fl(p_k - p_i)``
    (``(F, 3)`` each), the float cross product ``a x b`` and the permanent's weights ``w``
    (``w_0 = |a_1 b_2| + |a_2 b_1|`` and cyclically), so that the orientation of ``x`` is
    ``det = c . (a x b)`` and its permanent ``|c| . w`` with ``c = fl(x - p_i)``."""
    P0 = v[tris[:, 0]]
    a, b = v[tris[:, 1]] - P0, v[tris[:, 2]] - P0
    cr = np.stack([a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1], a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2],
                   a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]], axis=1)
    w = np.stack([np.abs(a[:, 1] * b[:, 2]) + np.abs(a[:, 2] * b[:, 1]),
                  np.abs(a[:, 2] * b[:, 0]) + np.abs(a[:, 0] * b[:, 2]),
                  np.abs(a[:, 0] * b[:, 1]) + np.abs(a[:, 1] * b[:, 0])], axis=1)
    M = np.maximum(np.abs(a).max(axis=1), np.abs(b).max(axis=1))
    return P0, cr, w, M


def orient_error(perm, mm, E):
    """The bound on ``|det_float - det_exact|`` of an orientation: ``1.01 ((7 + 56u) u perm
    + 6 (3 E mm^2 + 3 E^2 mm + E^3)) + TINY``.

    ``perm`` is the float permanent (``|c| . w``), ``mm`` bounds every entry of the three
    rows, ``E`` how far each entry's exact value may be from the float difference it is
    computed from.  Shewchuk's errboundA covers the float evaluation of the Laplace
    expansion along ``c`` (the differences' rounding included); moving every entry of the
    exact rows by at most ``E`` moves each of the six products of three entries by at most
    ``3 E mm^2 + 3 E^2 mm + E^3``; the factor 1.01 covers the rounding of the bound's own
    evaluation and ``TINY`` gradual underflow."""
    return 1.01 * (_O3_ERR * perm + 6 * (3 * E * mm * mm + 3 * E * E * mm + E ** 3)) + TINY


def _scan_numpy(v, tris, e2, cap, block: int = 1 << 20):
    """:func:`reference.exact._kernels.facet_scan` in numpy blocks of facets (about
    ``block`` facet-point pairs each), the same filter: ``(outside, has_neg, und_f,
    und_t)``, ``outside`` the first pair proved outside in (facet, point) order or
    ``None``; ``und_f`` is ``None`` when more than ``cap`` pairs are open."""
    P0, cr, w, M = _facet_rows(v, tris)
    F, n = tris.shape[0], v.shape[0]
    has_neg = np.zeros(F, dtype=bool)
    und_f, und_t = [], []
    n_open = 0
    step = max(1, block // max(n, 1))
    for f0 in range(0, F, step):
        sl = slice(f0, min(F, f0 + step))
        c = v[None, :, :] - P0[sl, None, :]                       # (facets, points, 3)
        with np.errstate(over="ignore", invalid="ignore"):
            det = np.einsum("fpk,fk->fp", c, cr[sl])
            ac = np.abs(c)
            perm = np.einsum("fpk,fk->fp", ac, w[sl])
            mm = np.maximum(M[sl, None] + e2, ac.max(axis=2) + e2)
            err = orient_error(perm, mm, e2)
        own = np.zeros(det.shape, dtype=bool)  # the facets' own vertices: on their planes
        own[np.arange(det.shape[0])[:, None], tris[sl]] = True
        pos, neg = (det > err) & ~own, (det < -err) & ~own
        up = np.argwhere(pos)
        if up.size:
            return (f0 + int(up[0, 0]), int(up[0, 1])), has_neg, None, None
        has_neg[sl] = neg.any(axis=1)
        op = np.argwhere(~pos & ~neg & ~own)
        n_open += op.shape[0]
        if n_open > cap:
            return None, has_neg, None, None
        und_f.append(op[:, 0] + f0)
        und_t.append(op[:, 1])
    cat = (lambda parts: np.concatenate(parts) if parts else np.zeros(0, dtype=np.intp))
    return None, has_neg, cat(und_f), cat(und_t)


def _tree(v, e, leaf: int = 16):
    """The points in an octree for :func:`reference.exact._kernels.facet_scan_tree`:
    ``(x, y, z, order, node_lo, node_hi, node_pts, node_kids)``.

    The bounding box is cut into a ``2^L`` grid (``L`` so that a leaf of a surface holds
    about 8 points), the points sorted by the Morton code of their cell, so that every
    node of every level (a prefix of the code) holds a contiguous run of them; a node with
    at most ``leaf`` points or at the last level has no children.  Which cell a point
    falls in is a float heuristic; what the proof uses is each node's box: the least and
    greatest float coordinates of its points (exact), widened outward by the
    representation error ``e`` (the next float beyond ``lo - e``, ``hi + e``), so that it
    holds every exact point of the node."""
    n = v.shape[0]
    L = int(min(10, max(1, round(np.log2(max(n / 8, 2.0)) / 2))))
    lo, hi = v.min(axis=0), v.max(axis=0)
    span = np.where(hi > lo, hi - lo, 1.0)
    with np.errstate(over="ignore", invalid="ignore"):
        ijk = np.floor((v - lo) / span * (1 << L))
    ijk = np.clip(np.nan_to_num(ijk, nan=0.0), 0, (1 << L) - 1).astype(np.int64)
    code = np.zeros(n, dtype=np.int64)
    for bit in range(L):
        for d in range(3):
            code |= ((ijk[:, d] >> bit) & 1) << (3 * bit + 2 - d)
    order = np.argsort(code, kind="stable").astype(np.intp)
    cs, vs = code[order], v[order]
    levels = []
    for lev in range(L + 1):
        pre = cs >> (3 * (L - lev))
        start = np.concatenate([[0], np.flatnonzero(np.diff(pre)) + 1]).astype(np.intp)
        levels.append((pre[start], start, np.append(start[1:], n).astype(np.intp)))
    offs = np.cumsum([0] + [len(t[0]) for t in levels])
    lo_all, hi_all, pts, kids = [], [], [], []
    for lev, (pre, start, end) in enumerate(levels):
        lo_all.append(np.minimum.reduceat(vs, start, axis=0))
        hi_all.append(np.maximum.reduceat(vs, start, axis=0))
        pts.append(np.column_stack([start, end]))
        k = np.zeros((len(pre), 2), dtype=np.intp)
        if lev < L:
            up = levels[lev + 1][0] >> 3
            k[:, 0] = np.searchsorted(up, pre, side="left") + offs[lev + 1]
            k[:, 1] = np.searchsorted(up, pre, side="right") + offs[lev + 1]
            small = (end - start) <= leaf
            k[small] = 0
        kids.append(k)
    node_lo, node_hi = np.concatenate(lo_all), np.concatenate(hi_all)
    if e > 0:
        node_lo = np.nextafter(node_lo - e, -np.inf)
        node_hi = np.nextafter(node_hi + e, np.inf)
    x, y, z = (np.ascontiguousarray(vs[:, j]) for j in range(3))
    return (x, y, z, order, np.ascontiguousarray(node_lo), np.ascontiguousarray(node_hi),
            np.concatenate(pts), np.concatenate(kids))


def facet_scan(ps: PointSet, tris: np.ndarray, cap: int = MAX_HULL_EXACT):
    """The signs of every point against every facet's plane, summarised: ``(outside,
    has_inside)`` with ``outside`` a pair ``(facet, point)`` proved strictly outside (or
    ``None``) and ``has_inside[f]`` whether some point is proved strictly inside facet
    ``f``'s plane; ``None`` when more than ``cap`` signs need rationals.

    A point that is one of the facet's three vertices is exactly on its plane (the
    determinant has a zero or a repeated row) and is neither.  Every other sign is decided
    by the float filter (:func:`orient_error` with ``E = 2e``, ``e`` the data's
    representation error: two points' errors in each difference) or in rationals; the
    compiled loop and the numpy blocks compute the same filter.

    Examples
    --------
    The unit tetrahedron with an inner point: no point outside, a point inside every facet:

    >>> ps = PointSet(np.array([[0., 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [.1, .1, .1]]))
    >>> tris = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
    >>> out, inside = facet_scan(ps, tris)
    >>> out, inside.tolist()
    (None, [True, True, True, True])
    """
    v = ps.values
    tris = np.asarray(tris, dtype=np.intp).reshape(-1, 3)
    e2 = 2 * ps.representation_error()
    # the compiled loop for hulls worth it (below, the numpy blocks: no numba import)
    k = kernels(JIT_MIN_ROWS) if v.shape[0] * tris.shape[0] >= _JIT_WORK else None
    if k is not None and v.dtype == np.float64:
        P0, cr, w, M = _facet_rows(v, tris)
        if v.shape[0] * tris.shape[0] >= _TREE_WORK:
            g = _tree(v, ps.representation_error())
            of, ot, has_neg, und_f, und_t, n_open, _ = k.facet_scan_tree(
                *g, tris, P0, cr, w, M, e2, TINY, _O3_ERR, cap, MAX_TREE_WORK)
            if n_open < 0:
                return None
        else:
            x, y, z = (np.ascontiguousarray(v[:, j]) for j in range(3))
            of, ot, has_neg, und_f, und_t, n_open = k.facet_scan(
                x, y, z, tris, P0, cr, w, M, e2, TINY, _O3_ERR, cap)
        if of >= 0:
            return (int(of), int(ot)), has_neg
        if n_open > cap:
            return None
    else:
        out, has_neg, und_f, und_t = _scan_numpy(v, tris, e2, cap)
        if out is not None:
            return out, has_neg
        if und_f is None:
            return None
    for f, t in zip(und_f.tolist(), und_t.tolist()):
        i, j, kk = (int(x) for x in tris[f])
        P0 = ps.exact(i)
        d = _det3(_sub3(ps.exact(j), P0), _sub3(ps.exact(kk), P0), _sub3(ps.exact(t), P0))
        if d > 0:
            return (f, t), has_neg
        if d < 0:
            has_neg[f] = True
    return None, has_neg


def hull_problem(ps: PointSet, tris: np.ndarray) -> str | None:
    """Why ``tris`` is not the boundary of the convex hull of the points, or ``None``.

    Checked: every facet has three distinct vertices, every directed edge ``(i, j)`` occurs
    exactly once and its reverse exactly once (a closed oriented surface), no point lies
    strictly outside any facet's plane, and some point lies strictly inside each facet's
    plane (exact signs, :func:`facet_scan`).  A nonzero orientation of some point proves
    the facet a proper triangle (``a x b != 0``) and the points not coplanar.  Then the
    facets' half-spaces cut out exactly ``K = conv P``: each triangle lies in a supporting
    plane, so in the boundary sphere of ``K`` (which has interior), oriented outward; the
    triangles form an integral 2-cycle on that sphere whose local degree is the number of
    triangles over a point, all counted ``+1``, hence a positive multiple of the
    fundamental class: every point of the boundary is covered, every facet plane of ``K``
    is listed.

    Examples
    --------
    >>> ps = PointSet(np.array([[0., 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [.1, .1, .1]]))
    >>> hull_problem(ps, np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])) is None
    True
    >>> hull_problem(ps, np.array([[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]]))
    'point 3 lies outside hull facet (0, 1, 2)'
    """
    if tris.ndim != 2 or tris.shape[1] != 3 or tris.shape[0] < 4:
        return "the hull must list at least 4 triangles of 3 point indices"
    if tris.shape[0] * ps.n > MAX_HULL_WORK:
        return (f"too many facet-point tests ({tris.shape[0]} facets x {ps.n} points > "
                f"{MAX_HULL_WORK})")
    edges = {}
    for i, j, k in tris.tolist():
        if len({i, j, k}) < 3:
            return f"hull facet {(i, j, k)} repeats a point"
        for e in ((i, j), (j, k), (k, i)):
            edges[e] = edges.get(e, 0) + 1
    for (i, j), m in edges.items():
        if m != 1 or edges.get((j, i)) != 1:
            return f"hull edge {i}-{j} is not shared by exactly two facets in opposite senses"
    got = facet_scan(ps, tris)
    if got is None:
        return ("too many points need exact arithmetic against the hull's facets, or too "
                "many tests (the octree scan's budget)")
    out, has_inside = got
    if out is not None:
        f, t = out
        return f"point {t} lies outside hull facet {tuple(int(x) for x in tris[f])}"
    if not np.all(has_inside):
        i, j, k = (int(x) for x in tris[int(np.argmin(has_inside))])
        p0 = ps.exact(i)
        if _cross(_sub3(ps.exact(j), p0), _sub3(ps.exact(k), p0)) == [0, 0, 0]:
            return f"hull facet {(i, j, k)} is degenerate (collinear points)"
        # every point on one facet's plane: the data are coplanar and the half-spaces cut
        # out no bounded hull (the argument above needs a hull of positive volume)
        return "the points are coplanar: they have no hull of positive volume"
    return None


def exact_in_hull3(ps: PointSet, tris, X) -> bool:
    """Is the exact point ``X`` in the closed hull whose (checked) facets are ``tris``?

    No facet may have ``X`` strictly on its outer side.  Float filter first: ``X``'s
    nearest floats ``xf`` are within ``delta`` of it (:func:`centre_floats3`), so each
    entry of the row ``X - p_i`` is within ``E = max(2e, e + delta)`` of the float
    ``xf - v_i`` (and the edge rows within ``2e``): :func:`orient_error` with that ``E``
    bounds every determinant's error; the facets it leaves open are decided in rationals.

    Examples
    --------
    >>> ps = PointSet(np.array([[0., 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]))
    >>> tris = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
    >>> third = Fraction(1, 3)
    >>> exact_in_hull3(ps, tris, (third, third, third)), exact_in_hull3(ps, tris, (0.4, 0.4, 0.3))
    (True, False)
    """
    tris = np.asarray(tris, dtype=np.intp).reshape(-1, 3)
    X = tuple(Fraction(t) for t in X)
    xf, delta = centre_floats3(X)
    e = ps.representation_error()
    E = max(2 * e, e + delta)
    v = ps.values
    P0, cr, w, M = _facet_rows(v, tris)
    with np.errstate(over="ignore", invalid="ignore"):
        c = np.asarray(xf) - P0
        det = np.einsum("ij,ij->i", c, cr)
        mm = np.maximum(M, np.abs(c).max(axis=1)) + E
        err = orient_error(np.einsum("ij,ij->i", np.abs(c), w), mm, E)
    if np.any(det > err):
        return False
    for f in np.flatnonzero(~(det < -err)):
        i, j, k = (int(x) for x in tris[f])
        p0 = ps.exact(i)
        if _det3(_sub3(ps.exact(j), p0), _sub3(ps.exact(k), p0), _sub3(X, p0)) > 0:
            return False
    return True
