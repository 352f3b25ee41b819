"""Direction geometry of the cylinder branch and bound: the charts of the claimed
direction, the cells' named directions, their angular radii, and which cells are worth a
sharp proposal (floats: decisions of the search; the verifier proves every bound).
"""

from __future__ import annotations

from fractions import Fraction
import math

import numpy as np

from reference.verifier.cylinder_cells import cell_angle_of, integer_frame


def _chart(u):
    """Face and chart coordinates of the line of unit ``u``."""
    f = int(np.argmax(np.abs(u)))
    w = u / u[f]
    return f, [float(w[k]) for k in range(3) if k != f]


def _stereo(u):
    u = np.asarray(u, float)
    u = u / np.linalg.norm(u)
    if u[2] < 0:
        u = -u
    return float(u[0] / (1 + u[2])), float(u[1] / (1 + u[2]))


def _holds(f, k, i, j, star):
    """Does the cell's square hold the chart point ``star``?"""
    side = 2.0 / (1 << k)
    s_lo, t_lo = -1 + i * side, -1 + j * side
    fs, (ss, ts) = star
    return fs == f and s_lo <= ss <= s_lo + side and t_lo <= ts <= t_lo + side


def _disc_holds(u, sin_d, star) -> bool:
    """Is the line of unit ``star`` (the claimed direction) within the cell's angular
    radius (sine ``sin_d``) of the cell's direction ``u``?  A first-order bound holds for
    every axis within that angle of ``u`` (the verifier's rotation argument), the claimed
    axis among them, so it is at most the claimed width, and it loses the displacement
    ``2 max e_i ~ L sin_d`` where the claimed width is the least: such a cell closes only
    with an LP or sharp part, whose loss is second order (floats: a test that decides
    where the branch and bound spends its work, not a bound)."""
    return math.acos(min(abs(float(u @ star)), 1.0)) < math.asin(min(sin_d, 1.0))


def _cell_direction(f, k, i, j, star):
    side = 2.0 / (1 << k)
    s_lo, t_lo = -1 + i * side, -1 + j * side
    fs, (ss, ts) = star
    if _holds(f, k, i, j, star):
        v = [ss, ts]
    else:
        v = [s_lo + side / 2, t_lo + side / 2]
    v.insert(f, 1.0)
    return _stereo(v)


def _cell_geometry(f, k, i, j, star):
    """The cell's direction (stereographic floats) and the sine of its angular radius."""
    X, Y = _cell_direction(f, k, i, j, star)
    ang = cell_angle_of(f, k, i, j, Fraction(X), Fraction(Y))
    U, _, _, q = integer_frame(Fraction(X), Fraction(Y))   # u = U / q (int / int rounds once)
    sin_d = math.inf if ang is None else float(ang[0]) * (1 + 1e-9)
    return X, Y, np.array([t / q for t in U]), sin_d


def _sharp_hopeless(misses, ang: float) -> bool:
    """Is a sharp proposal at angle ``ang`` from the claimed direction not worth trying?
    The first box's shortfall of failed proposals falls about linearly with the angle
    (1e6 bench points: 1.9e7, 7.0e6, 3.4e6, 1.5e6 slacks at 3.5e-3 .. 5.0e-4 rad, first
    success at 2.3e-4; 1e3 points: success at 5.9e-4 where the line gave 6.6e-4): the
    line through the two failures nearest the claim, where it reaches 0, times 1.25
    (floats, a decision of the search, not a bound)."""
    pts = sorted(t for t in misses if math.isfinite(t[1]) and t[1] > 0)
    if len(pts) < 2:
        return False
    (t2, m2), (t1, m1) = pts[0], pts[1]
    if not (t1 > 1.05 * t2 and m1 > m2):
        return False
    return ang > 1.25 * (t2 - m2 * (t1 - t2) / (m1 - m2))
