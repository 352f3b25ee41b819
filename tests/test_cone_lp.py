"""Tilt pieces of the cone cells (:mod:`reference.verifier.cone_lp`).

Truths are computed without the verifier: float widths ``max e - min e`` of the cell's subset
about sampled cones (axis direction in the cell's square, axis point in the piece's box and
far beyond it, ``t' = t / sqrt(1 + |tau|^2)`` in the piece), each an upper bound of the
optimum over the piece; and, for the whole lower bound, a dense sampling of axis directions
and half-angles with a local minimisation of the width (an upper estimate of the true
minimum zone).
"""

from __future__ import annotations

from fractions import Fraction
import functools
import math

import numpy as np
import pytest

import reference
from reference.solvers.cone._cells import float_frame
from reference.verifier import cone_cells as vc, cone_lp
from reference.verifier.cylinder_cells import cell_coordinates, stereo_direction
from test_cone_mz import _cell_data, two_cones, widths


def _tilt_cones(rng, rc, Cf, cbar, h, t_lo, t_hi, n):
    """Cones of a tilt piece: direction in the cell's square, ``t'`` in ``[t_lo, t_hi]``,
    the axis through ``C + cbar + delta`` (the frame of ``u0``) with ``|delta|_inf`` from 0
    to far beyond the box."""
    f, k, i, j, X, Y = rc[:6]
    u0 = np.array([float(x) for x in stereo_direction(X, Y)])
    e1, e2 = float_frame(u0)
    side = 2.0 / (1 << k)
    for m in range(n):
        v = [-1 + (i + rng.random()) * side, -1 + (j + rng.random()) * side]
        v.insert(f, 1.0)
        u = np.array(v) / np.linalg.norm(v)
        if u @ u0 < 0:
            u = -u
        nrm = 1 / float(u @ u0)  # sqrt(1 + |tau|^2)
        s = (0.0, 0.3, 1.0, 1.7, 6.0, 40.0, 1e3)[m % 7]
        d = h * s * rng.uniform(-1, 1, 2)
        if s:
            d[m % 2] = h * s * (1 if m % 4 < 2 else -1)
        o = Cf + (cbar[0] + d[0]) * e1 + (cbar[1] + d[1]) * e2
        tp = t_lo + (t_hi - t_lo) * (rng.random() if m % 5 else float(m % 2))
        yield u, o, math.atan(tp * nrm)


@functools.lru_cache(maxsize=None)
def _tilt_cell(where):
    P = two_cones(w=1e-3, seed=1)
    # cells of 2^-10 and 2^-22 about the axis e_z, and a coarse one 50 degrees off (all
    # tilt cells); the deep one against the closing target, so that its bound is sharp
    cellid = {"optimum": (2, 10, 512, 512), "deep": (2, 22, 1 << 21, 1 << 21),
              "off-axis": (0, 2, 0, 2)}[where]
    target = 0.9999999996e-3 if where == "deep" else 0.99e-3
    return (where, P, target) + _cell_data(P, *cellid, target)


@pytest.fixture(scope="module", params=["optimum", "deep", "off-axis"])
def tilt_cell(request):
    return _tilt_cell(request.param)


@pytest.fixture(scope="module", params=["optimum", "off-axis"])
def forge_cell(request):
    return _tilt_cell(request.param)


def test_every_tilt_piece_is_below_the_width_of_every_sampled_cone(tilt_cell):
    where, P, target, ps, C, Cf, sub, lb, rc, (o, a, psi) = tilt_cell
    assert {p[0] for p in rc[8]} == {"tilt"}
    S = P[rc[6]]
    xyz, sin_hi, omc = cell_coordinates(ps, rc[:7], C)
    T = cone_lp.tilt_of(sin_hi, omc)
    rng = np.random.default_rng(11)
    least = math.inf
    for t_lo, t_hi, piece in zip(rc[7], rc[7][1:], rc[8]):
        pb = cone_lp.tilt_piece_bound(xyz, piece, t_lo, t_hi, T, Fraction(target))
        if pb is None:
            continue
        cbar = [float(x) for x in piece[1]]
        for u, oo, ang in _tilt_cones(rng, rc, Cf, cbar, float(piece[2]), float(t_lo),
                                      float(t_hi), 70):
            wdt = widths(S, u, oo, ang) * (1 + 1e-12) + 1e-13
            least = min(least, wdt)
            assert float(pb) <= wdt, (float(pb), wdt, float(t_lo), float(t_hi))
    assert lb <= least
    if where == "optimum":
        # second order: a 2^-10 cell (angle 1.4e-3 rad, |p - C| up to 23) is worth 0.9 W;
        # a first-order cell of that size proves nothing (2 eps ~ 0.06)
        assert 0.9e-3 <= lb <= widths(S, a, o, psi)
        first, _ = _cell_data(P, 2, 10, 512, 512, 0.99e-3, tilt=False)[4:6]
        assert first < 0
    elif where == "deep":
        # within 1e-10 of the optimum (W = 1e-3 up to rounding), and below the claimed cone
        assert 1e-3 - 1e-10 <= lb <= widths(S, a, o, psi) * (1 + 1e-12)
    else:
        assert lb == pytest.approx(0.99e-3)  # the target: every cone there is wider


def test_tilt_pieces_are_quadratic_in_the_cell():
    # the loss W - lb shrinks about fourfold when the cell's angle halves
    P = two_cones(w=1e-3, seed=1)
    losses = []
    for lev in (8, 9):
        c = 1 << (lev - 1)
        lb = _cell_data(P, 2, lev, c, c, 2e-3)[4]
        losses.append(1e-3 - lb)
    assert losses[1] < losses[0] / 3, losses


def test_forged_tilt_pieces_only_weaken_or_are_refused(forge_cell):
    where, P, target, ps, C, Cf, sub, lb, rc, _ = forge_cell
    cell = [rc[0], rc[1], rc[2], rc[3], float(rc[4]), float(rc[5]), rc[6],
            [float(b) for b in rc[7]]]
    s = len(rc[6])
    honest = [{"center": [float(x) for x in p[1]], "h": float(p[2]),
               "duals": [[[float(x) for x in y], [float(x) for x in z]] for y, z in p[3]]}
              for p in rc[8]]

    def bound(pieces, breaks=None):
        c = cell + [pieces]
        if breaks is not None:
            c[7] = breaks
        return vc.cone_cell_lower(ps, vc.read_cone_cell(c, ps.n), C, target)

    assert bound(honest) == lb
    forged = [
        [{**p, "h": 1e300} for p in honest],
        [{**p, "h": 5e-324} for p in honest],
        [{**p, "center": [1e300, -1e300]} for p in honest],
        [{**p, "duals": [[[1e300] * s, [5e-324] * (s - 1) + [1e300]]] * 5} for p in honest],
        [{**p, "duals": [[[0.0] * s, [1.0] * s]] * 5} for p in honest],  # no lower weight
        [{**p, "duals": [[[1.0] * s, [0.0] * s]] * 5} for p in honest],  # no upper weight
    ]
    for pieces in forged:
        assert bound(pieces) <= lb
    # breaks from -1e300 to 1e300: two pieces, valid but weak
    two = honest[:2]
    assert bound(two, [-1e300, 0.0, 1e300]) <= lb
    assert bound(two, [-1.7e308, 0.0, 1.7e308]) <= lb  # no overflow warning either
    bad = [
        [{**honest[0], "duals": honest[0]["duals"][:4]}] + honest[1:],
        [{**honest[0], "duals": [[[1.0] * (s - 1), [1.0] * s]] * 5}] + honest[1:],
        [{**honest[0], "duals": [[[-1.0] + [1.0] * (s - 1), [1.0] * s]] * 5}] + honest[1:],
        [{**honest[0], "h": float("nan")}] + honest[1:],
        [{**honest[0], "h": "1.7976931348623159e308"}] + honest[1:],
        [{**honest[0], "h": -1.0}] + honest[1:],
        [{**honest[0], "center": [0.0]}] + honest[1:],
        [{"ring": [0, 1, 2, 3]}] + honest[1:],  # kinds mixed in one cell
    ]
    for pieces in bad:
        with pytest.raises(reference.CertificateFormatError):
            bound(pieces)


def test_tilt_pieces_on_a_cell_too_wide_prove_nothing():
    P = two_cones(w=1e-3, seed=1)
    ps, C, Cf, sub, lb, rc, _ = _cell_data(P, 2, 5, 16, 16, 0.99e-3)
    s = len(rc[6])
    piece = {"center": [0.0, 0.0], "h": 1.0, "duals": [[[1.0] * s, [1.0] * s]] * 5}
    cell = [2, 0, 0, 0, 0.0, 0.0, rc[6], [-1.0, 1.0], [piece]]  # a whole face: T > 1
    assert vc.cone_cell_lower(ps, vc.read_cone_cell(cell, ps.n), C, 0.99e-3) == -math.inf
    assert cone_lp.tilt_of(Fraction(9, 10), Fraction(1, 2)) is None
