"""The direction cells of ``cone.MZ``: reading them and their exact lower bounds.

The proof is in the docstring of :mod:`reference.verifier.cone` (steps 1-6, numbered the
same here); docs/cones.md has it with the constants.  Everything here is exact rational
arithmetic on the exact input except ``sqrt`` (rational bounds, outward) and the final
rounding down; floats only *choose* (pairs, never values), and every number a certificate
gives can only weaken a bound.
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
import math

import numpy as np

from reference._errors import CertificateFormatError
from reference.exact.numbers import float_down, sqrt_bounds
from reference.exact.points import PointSet
from reference.verifier.cylinder import MAX_CELL_SUBSET, MAX_CELLS, MAX_LEVEL, mz_cell_lower
from reference.verifier.cylinder_cells import cell_coordinates, covers_faces
from reference.verifier.cylinder_lp import FACES, SQRT2_HI, unit_below
from reference.verifier.cone_lp import (delta_min, float_number, read_center_h, read_pairs,
                                        read_tilt_piece, read_weights, tilt_of,
                                        tilt_piece_bound, weighted_mean)
from reference.verifier.cone_sharp import read_sharp_piece, sharp_piece_bound
from reference.verifier.flat_claims import check_indices, claim_field, claim_number


#: the pieces in ``t'`` (a cell's pieces are all of these kinds or none)
TILT_KINDS = ("tilt", "sharp")


#: most t-pieces in one cell
MAX_PIECES = 16


#: most points of a ring piece (the 2-D minimum-zone bound enumerates O(s^4) candidates)
MAX_RING = 10


#: most ``sum s^4`` over the ring pieces (the 2-D candidate work)
RING_BUDGET = 20_000_000


#: most t-pieces over all cells (each costs O(s^2) float and O(s) rational operations)
MAX_PIECES_TOTAL = 4000


#: most sharp pieces over all cells (each checks up to 32 x 32 vertices in rationals, about
#: 0.1 s at 24 points: a forged certificate costs at most ~20-50 s)
MAX_SHARP_PIECES = 160


def read_cone_cell(c, n: int):
    """``(face, level, i, j, X, Y, subset, breaks, pieces)`` from a witness cell ``[face,
    level, i, j, X, Y, subset, breaks, pieces]``: ``breaks`` strictly increasing numbers
    with the first ``<= 0 <=`` the last, ``pieces`` one LP part
    (:func:`read_piece`) per interval between breaks.  The
    breaks are rounded to floats (any breaks are valid; rounding bounds the cost)."""
    if isinstance(c, (str, bytes)) or not hasattr(c, "__len__") or len(c) != 9:
        raise CertificateFormatError("a cone cell is [face, level, i, j, X, Y, subset, "
                                     "breaks, pieces]")
    f, k, i, j = c[0], c[1], c[2], c[3]
    for name, x in (("face", f), ("level", k), ("i", i), ("j", j)):
        if isinstance(x, bool) or not isinstance(x, int):
            raise CertificateFormatError(f"cell {name} must be an integer; got {x!r}")
    if not (0 <= f < 3 and 0 <= k <= MAX_LEVEL and 0 <= i < (1 << k) and 0 <= j < (1 << k)):
        raise CertificateFormatError(f"cell ({f}, {k}, {i}, {j}) is not a square of a face "
                                     f"(levels 0..{MAX_LEVEL})")
    X, Y = claim_number(c[4], "cell X"), claim_number(c[5], "cell Y")
    sub = check_indices(c[6], n, "cell subset", limit=MAX_CELL_SUBSET, distinct=True)
    if len(sub) < 2:
        raise CertificateFormatError("a cone cell's subset needs at least 2 points")
    br = c[7]
    if isinstance(br, (str, bytes)) or not hasattr(br, "__len__") \
            or not 2 <= len(br) <= MAX_PIECES + 1:
        raise CertificateFormatError(f"cell breaks must be 2 to {MAX_PIECES + 1} numbers")
    breaks = [float_number(b, "cell break") for b in br]
    if any(b2 <= b1 for b1, b2 in zip(breaks, breaks[1:])):
        raise CertificateFormatError("cell breaks must increase strictly")
    if not breaks[0] <= 0 <= breaks[-1]:
        raise CertificateFormatError("cell breaks must start at or below 0 and end at or "
                                     "above 0")
    pc = c[8]
    if isinstance(pc, (str, bytes)) or not hasattr(pc, "__len__") or len(pc) != len(breaks) - 1:
        raise CertificateFormatError("a cell needs one LP piece between consecutive breaks")
    pieces = [read_piece(p, len(sub)) for p in pc]
    if len({p[0] in TILT_KINDS for p in pieces}) > 1:
        raise CertificateFormatError("a cone cell's pieces are all tilt pieces (intervals of "
                                     "t') or none (intervals of t)")
    return f, k, i, j, X, Y, sub, breaks, pieces


def read_piece(obj, s: int):
    """A piece: an LP piece (:func:`read_lp_piece`), a ring piece ``{ring: [k, ...]}``,
    indices into the cell's subset (at most :data:`MAX_RING` distinct), returned as
    ``("ring", indices)``, a tilt piece ``{center, h, duals}``
    (:func:`reference.verifier.cone_lp.read_tilt_piece`) or a sharp piece, a tilt piece
    with ``cut`` and ``sharp`` (:func:`reference.verifier.cone_sharp.read_sharp_piece`).

    Examples
    --------
    >>> read_piece({"ring": [0, 2, 1, 3]}, 5)
    ('ring', [0, 1, 2, 3])
    """
    if isinstance(obj, Mapping) and "ring" in obj:
        return "ring", check_indices(obj["ring"], s, "piece ring", limit=MAX_RING,
                                     distinct=True)
    if isinstance(obj, Mapping) and "sharp" in obj:
        return read_sharp_piece(obj, s)
    if isinstance(obj, Mapping) and "duals" in obj:
        return read_tilt_piece(obj, s)
    return read_lp_piece(obj, s)


def read_lp_piece(obj, s: int):
    """``(cbar, h, duals)`` from a piece ``{center: [x, y], h, y: [...], z: [...]}`` (one
    weight vector ``y`` for the lower models, ``z`` for the upper, ``s`` each, used on the
    box and on its four faces) or with ``faces``: four more ``[y, z]`` pairs for the faces
    ``delta_0 = +h, -h, delta_1 = +h, -h``.  Values are rounded to floats (any value is
    valid; rounding bounds the cost).

    Examples
    --------
    >>> cb, h, d = read_lp_piece({"center": [0, 0.5], "h": 1e-3, "y": [1, 0], "z": [0, 1]}, 2)
    >>> cb, h == Fraction(1e-3), len(d), d[0] is d[4]
    ((Fraction(0, 1), Fraction(1, 2)), True, 5, True)
    """
    cbar, h = read_center_h(obj, "piece")
    box = (read_weights(obj.get("y"), s, "piece y"), read_weights(obj.get("z"), s, "piece z"))
    faces = obj.get("faces")
    if faces is None:
        return cbar, h, (box,) * 5
    return cbar, h, (box,) + read_pairs(faces, 4, s, "piece faces")


def _sqrt_hi(q: Fraction) -> Fraction:
    return sqrt_bounds(q)[1]


def _conv(x: Fraction, root_hi: Fraction, eps2: Fraction) -> Fraction:
    """A lower bound of ``cos(alpha) x - 2 eps`` given ``1/cos(alpha) <= root_hi``."""
    return (x / root_hi if x >= 0 else x) - eps2


def tail_bound(pts, tb: Fraction, eps2: Fraction, upper: bool) -> Fraction | None:
    """Lower bound on ``W`` for every ``t >= tb`` (``upper``, ``tb >= 0``) or ``t <= tb``
    (``tb <= 0``) from the best pair of ``pts`` (:mod:`reference.verifier.cone`, step 3); ``None`` when no
    pair has ``Dz > 0`` in the needed sense."""
    tt = tb if upper else -tb
    fl = np.array([[float(x), float(y), float(z)] for x, y, z in pts])
    dz = fl[None, :, 2] - fl[:, None, 2]
    if not upper:
        dz = -dz
    with np.errstate(over="ignore", invalid="ignore"):  # breaks near the float limit
        val = np.where(dz > 0, float(tt) * dz - np.hypot(fl[None, :, 0] - fl[:, None, 0],
                                                         fl[None, :, 1] - fl[:, None, 1]),
                       -np.inf)
    pair = np.unravel_index(int(np.argmax(val)), val.shape) if np.isfinite(val.max()) else None
    if pair is None:
        return None
    (xi, yi, zi), (xj, yj, zj) = pts[pair[0]], pts[pair[1]]
    dz = (zj - zi) if upper else (zi - zj)
    if not dz > 0:
        return None
    num = tt * dz - _sqrt_hi((xi - xj) ** 2 + (yi - yj) ** 2)
    return _conv(num, _sqrt_hi(1 + tt * tt), eps2)


def far_pair(P, z, V2: float, t_lo: float, t_hi: float, k: int, sig: int):
    """The pair ``(i, j)`` of least float estimate of the far-offset radius in the sector
    ``sig delta_k = |delta|_inf`` (:mod:`reference.verifier.cone`, step 5), or ``None`` when no pair has
    ``gamma > 0`` in floats.  Only a choice: the bound of the chosen pair is exact.

    ``P`` (s, 2) and ``z`` (s,) float arrays of the subset's frame coordinates.
    """
    tm = max(abs(t_lo), abs(t_hi))
    G = P[None, :, :] - P[:, None, :]
    dz = z[:, None] - z[None, :]
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        B = np.maximum(np.maximum(t_lo * dz, t_hi * dz) + V2 * math.sqrt(1 + tm * tm), 0)
        gam = 2 * (sig * G[:, :, k] - np.abs(G[:, :, 1 - k])) - 2 * 1.4142135624 * B
        n2 = (P ** 2).sum(1)
        q = np.sqrt(n2)[:, None] + np.sqrt(n2)[None, :]
        Hk = np.where(gam > 0, (B * q + n2[None, :] - n2[:, None]) / gam, np.inf)
    Hk = np.where(np.isnan(Hk), np.inf, Hk)
    if not np.isfinite(Hk.min()):
        return None
    i, j = np.unravel_index(int(np.argmin(Hk)), Hk.shape)
    return int(i), int(j)


def _far_offset(P, z, V2: Fraction, t_lo: Fraction, t_hi: Fraction, root_hi: Fraction):
    """``H`` with no cone of the piece at ``|delta|_inf > H`` of width ``<= V`` (module
    docstring, step 5; ``V2 = V + 2 eps``), or ``None`` when a sector has no pair with
    ``gamma > 0``."""
    fl = np.array([[float(x), float(y)] for x, y in P])
    fz = np.array([float(w) for w in z])
    H = Fraction(0)
    for k, sig in FACES:
        pair = far_pair(fl, fz, float(V2), float(t_lo), float(t_hi), k, sig)
        if pair is None:
            return None
        i, j = pair
        (xi, yi), (xj, yj) = P[i], P[j]
        G = (xj - xi, yj - yi)
        dz = z[i] - z[j]
        B = max(t_lo * dz, t_hi * dz) + V2 * root_hi
        B = max(B, Fraction(0))
        gamma = 2 * (sig * G[k] - abs(G[1 - k])) - 2 * SQRT2_HI * B
        if not gamma > 0:
            return None
        ni, nj = xi * xi + yi * yi, xj * xj + yj * yj
        q = _sqrt_hi(ni) + _sqrt_hi(nj)
        H = max(H, (B * q + nj - ni) / gamma)
    return H


def _box_min(a, h, t_lo, t_hi, face=None):
    """Exact minimum of ``a0 + a1 d1 + a2 d2 + a3 t`` over ``|d|_inf <= h``, ``t`` in
    ``[t_lo, t_hi]``, or over the face ``d_k = sigma h``."""
    return a[0] + min(a[3] * t_lo, a[3] * t_hi) + delta_min(a, h, face)


def _models(xyz, cx, cy):
    """The exact linear models of a piece about ``cbar = (cx, cy)`` (:mod:`reference.verifier.cone`, step
    4): ``P``, ``z``, the lower models ``(a0, a1, a2, a3)``, the upper ones (``None`` where
    ``m`` is not positive) and the ``m``."""
    P = [(x - cx, y - cy) for x, y, _ in xyz]
    z = [w for _, _, w in xyz]
    ell, ups, ms = [], [], []
    for (x, y), w in zip(P, z):
        gx, gy = unit_below(x, y)
        ell.append((gx * x + gy * y, -gx, -gy, -w))
        m = Fraction(math.hypot(float(x), float(y)))
        if not (m > 0 and math.isfinite(m)):
            ups.append(None)
            ms.append(None)
            continue
        ups.append(((x * x + y * y + m * m) / (2 * m), -x / m, -y / m, -w))
        ms.append(m)
    return P, z, ell, ups, ms


def piece_bound(xyz, lp, t_lo: Fraction, t_hi: Fraction, eps2: Fraction, V: Fraction,
                cache=None):
    """Lower bound on ``W`` over the cones of the cell with ``t`` in ``[t_lo, t_hi]``
    (:mod:`reference.verifier.cone`, steps 4-6); ``xyz`` exact frame coordinates of the subset, ``lp`` from
    :func:`read_piece`.  ``None`` when not established.

    Examples
    --------
    Two rings of four points on the cone ``rho = 1 + z`` (``t = 1``), one piece:

    >>> F = Fraction
    >>> pts = [(F(x) * r, F(y) * r, F(r - 1)) for r in (1, 2)
    ...        for x, y in ((1, 0), (0, 1), (-1, 0), (0, -1))]
    >>> lp = ((F(0), F(0)), F(1, 100), ((tuple([F(1)] * 8), tuple([F(1)] * 8)),) * 5)
    >>> b = piece_bound(pts, lp, F(0), F(2), F(0), F(1, 10))
    >>> b is not None and b <= 0
    True
    """
    (cx, cy), h, duals = lp
    key = (cx, cy)
    if cache is not None and key in cache:
        P, z, ell, ups, ms = cache[key]
    else:
        P, z, ell, ups, ms = _models(xyz, cx, cy)
        if cache is not None:
            cache[key] = (P, z, ell, ups, ms)
    J = sorted({j for _, zw in duals for j, wt in enumerate(zw) if wt > 0})
    if not J or any(ups[j] is None for j in J):
        return None
    bounds, affs = [], {}
    for pair, face in zip(duals, (None,) + FACES):
        if id(pair) not in affs:
            yw, zw = pair
            a = weighted_mean(ell, yw)
            b = weighted_mean([ups[j] for j in J], [zw[j] for j in J])
            if a is None or b is None:
                return None
            affs[id(pair)] = [p - q for p, q in zip(a, b)]
        bounds.append(_box_min(affs[id(pair)], h, t_lo, t_hi, face))
    lam, mb = bounds[0], min(bounds[1:])
    F0 = min(max(l0 + l3 * t for l0, _, _, l3 in ell)
             - min(ups[j][0] + ups[j][3] * t for j in J) for t in (t_lo, t_hi))
    m = min(ms[j] for j in J)
    tm = max(abs(t_lo), abs(t_hi))
    root_hi = _sqrt_hi(1 + tm * tm)
    H = _far_offset(P, z, V + eps2, t_lo, t_hi, root_hi)
    if H is None:
        return None
    smax = max(Fraction(1), H / h)

    def g(s):
        return F0 + s * (mb - F0) - s * s * h * h / m

    box = lam - h * h / m
    ring = min(g(Fraction(1)), g(smax))
    return min(_conv(box, root_hi, eps2), _conv(ring, root_hi, eps2), V)


def ring_bound(ps: PointSet, cell, ring, z, t_lo, t_hi, eps2, C, V: float, cache=None):
    """A ring piece's bound (:mod:`reference.verifier.cone`, step 4'): for every cone of the
    cell with ``|t| <= tm`` and the ring ``R`` (a part of the subset), ``W >= cos(alpha)
    (spread_R(rho) - tm spread_R(h))``, where ``spread_R(rho)`` is at least the cylinder
    cell's first-order bound (:func:`reference.verifier.cylinder.mz_cell_lower`, which
    accounts for the direction itself) and ``spread_R(h) <= max z - min z + eps2`` (``h``
    along the true axis differs from ``z`` by at most ``|p_i - p_j| chord``).  ``None``
    when not established."""
    if len(ring) < 4:
        return None
    sub = cell[6]
    key = ("ring",) + tuple(ring)
    if cache is not None and key in cache:
        low = cache[key]
    else:
        low, _ = mz_cell_lower(ps, tuple(cell[:6]) + ([sub[r] for r in ring],), C, V)
        if cache is not None:
            cache[key] = low
    if not math.isfinite(low):
        return None
    tm = max(abs(t_lo), abs(t_hi))
    x = Fraction(low) - tm * (max(z) - min(z) + eps2)
    return min(x / _sqrt_hi(1 + tm * tm) if x >= 0 else x, Fraction(max(V, 0.0)))


def cone_cell_lower(ps: PointSet, cell, C, V: float) -> float:
    """Rigorous float lower bound on the conicity over every cone whose axis direction lies
    in the cell (:mod:`reference.verifier.cone`); ``-inf`` when not established."""
    try:
        got = cell_coordinates(ps, cell[:7], C)
        if got is None:
            return -math.inf
        xyz, sin_hi, omc_hi = got
        chord = _sqrt_hi(2 * omc_hi) if omc_hi > 0 else Fraction(0)
        eps = max(_sqrt_hi(x * x + y * y + w * w) for x, y, w in xyz) * chord
        eps2 = 2 * eps
        Vq = Fraction(max(V, 0.0))
        breaks, pieces = cell[7], cell[8]
        out, cache = Vq, {}
        for tb, up in ((breaks[-1], True), (breaks[0], False)):
            tl = tail_bound(xyz, tb, eps2, up)
            if tl is None:
                return -math.inf
            out = min(out, tl)
        zs = [w for _, _, w in xyz]
        tilted = pieces[0][0] in TILT_KINDS
        T = tilt_of(sin_hi, omc_hi) if tilted else None
        if tilted and T is None:
            return -math.inf
        for t_lo, t_hi, lp in zip(breaks, breaks[1:], pieces):
            if lp[0] == "tilt":
                pb = tilt_piece_bound(xyz, lp, t_lo, t_hi, T, Vq, cache)
            elif lp[0] == "sharp":
                pb = sharp_piece_bound(xyz, lp, t_lo, t_hi, T, Vq, cache)
            elif lp[0] == "ring":
                pb = ring_bound(ps, cell, lp[1], [zs[r] for r in lp[1]], t_lo, t_hi, eps2, C,
                                V, cache)
            else:
                pb = piece_bound(xyz, lp, t_lo, t_hi, eps2, Vq, cache)
            if pb is None:
                return -math.inf
            out = min(out, pb)
        return float_down(out)
    except (OverflowError, ZeroDivisionError, ValueError):
        return -math.inf


def read_cells(wit, n):
    """The witness cells, read and checked to cover every axis direction: ``(cells, None)``
    or ``(None, reason)`` when a limit is passed or a direction is not covered."""
    cells = claim_field(wit, "cells", "witness")
    if isinstance(cells, (str, bytes)) or not isinstance(cells, (list, tuple)) or not cells:
        raise CertificateFormatError("certificate cells must be a nonempty list")
    if len(cells) > MAX_CELLS:
        return None, f"{len(cells)} cells: more than the verifier's limit of {MAX_CELLS}"
    out = [read_cone_cell(c, n) for c in cells]
    total = sum(len(c[8]) for c in out)
    rings = sum(len(p[1]) ** 4 for c in out for p in c[8] if p[0] == "ring")
    if rings > RING_BUDGET:
        return None, f"the ring pieces ask for {rings} units of work (limit {RING_BUDGET})"
    if total > MAX_PIECES_TOTAL:
        return None, f"{total} t-pieces: more than the verifier's limit of {MAX_PIECES_TOTAL}"
    sharp = sum(p[0] == "sharp" for c in out for p in c[8])
    if sharp > MAX_SHARP_PIECES:
        return None, f"{sharp} sharp pieces: more than the verifier's limit of {MAX_SHARP_PIECES}"
    gap = covers_faces([c[:4] for c in out])
    if gap is not None:
        return None, f"the cells do not cover every axis direction: {gap} is missing"
    return out, None
