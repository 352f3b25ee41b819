"""The minimum-zone cone (conicity, ISO 1101) as a certified bracket.

The zone (two coaxial cones of one half-angle) comes from a sequential LP on the linearised
zone width started from the least-squares cone; its width is an upper bound on the
optimum, the cells of a branch and bound over axis directions (each with pieces in the
half-angle's tangent) a proved lower bound (:mod:`reference.verifier.cone`,
docs/cones.md).  The certificate is checked by :func:`reference.verify` before the result
is returned.
"""

from __future__ import annotations

from fractions import Fraction
import math

import numpy as np

from reference.exact.numbers import exact_text, float_up
from reference.exact.points import validate_points
from reference.solvers.cone._cells import branch_and_bound, choose_subset
from reference.solvers.cone._zone import exact_zone, slp
from reference.solvers.gaussian.cone import least_squares_cone
from reference.solvers.results3d import ConeResult
from reference.verifier.certificate import Certificate, verify


def minimum_zone_cone(points, *, max_cells: int = 3,
                      time_budget: float | None = None) -> ConeResult:
    """Minimum-zone conicity: the thinnest pair of coaxial cones of one apex angle holding
    every point.

    Minimises ``W = max_i e_i - min_i e_i``, ``e_i = rho_i cos(alpha) - h_i sin(alpha)``,
    over the axis (``rho_i`` the distance of point ``i`` from it, ``h_i`` its coordinate
    along it) and the half-angle ``alpha`` (ISO 1101 conicity: the zone between two coaxial
    cones of the same apex angle, their separation measured along the surface normal;
    ISO 10360-6 cone).  ``{s_in <= e <= s_out}`` is exactly the region between the cones for
    every point, near the apex and beyond it too (docs/cones.md).  The problem is not
    convex: the result is a bracket ``bounds = (lower, upper)`` proved by the verifier,
    ``upper`` the width of the stated zone (which holds every point, decided exactly) and
    ``lower`` a bound no cone beats (direction cells with pieces in ``tan(alpha)``).
    ``verdict`` is ``certified`` only when ``upper - lower`` is within the slack ``1e-12
    min(w, D) + 64 u D``, else ``undecided`` with the proved bracket (docs/cones.md: the
    cells next to the claimed direction carry sharp pieces, which lose nothing at the
    claimed cone, so a sharp optimum closes once every cell far from it reaches the
    target, a few hundred cells).

    Parameters
    ----------
    points : array_like, shape (n, 3), or PointSet
        At least 6 points, not coplanar.
    max_cells : int
        Most direction cells of the branch and bound (the lower bound's time knob).  The
        default 3 (the three cube faces as they are) gives the verified zone and a lower
        bound of 0 in about a second; 48 or more run the branch and bound (about 0.4 s a
        cell; the 30-degree test cone of docs/cones.md is certified with 285 cells).
    time_budget : float, optional
        Seconds at most for the branch and bound (``None``: no limit, so that the result
        depends on the data and ``max_cells`` only).

    Returns
    -------
    ConeResult
        ``method="MZ"``; ``form`` and ``bounds[1]`` the stated zone's width; ``distance``
        the mid surface's offset from ``axis_point`` (NIST's parametrisation, the axis
        point the data centroid projected onto the axis); ``half_angle`` in radians.

    Raises
    ------
    InvalidInputError
        Fewer than 6 points, coplanar or collinear points, non-finite values.

    Examples
    --------
    Two rings on the cone ``rho = 1 + z`` and a ring a little inside it:

    >>> import numpy as np, reference
    >>> t = np.linspace(0, 2 * np.pi, 8, endpoint=False)
    >>> pts = [[(1 + z - d) * np.cos(a), (1 + z - d) * np.sin(a), z]
    ...        for z, d in ((0.0, 0.0), (1.0, 0.01), (2.0, 0.0)) for a in t + z]
    >>> res = reference.minimum_zone_cone(pts, max_cells=3)
    >>> lo, hi = res.bounds
    >>> 0 <= lo <= hi == res.form < 0.0072, res.verdict.value
    (True, 'undecided')
    """
    ps = validate_points(points, dim=3, min_points=6)
    ls = least_squares_cone(ps)
    v = ps.values
    o = np.asarray(ls.axis_point, float)
    a = np.asarray(ls.axis_direction, float)
    psi = float(ls.half_angle)
    if not 0 < psi < math.pi / 2:  # a cylinder-like LS fit: a small positive angle
        a, psi = (-a, -psi) if psi < 0 else (a, max(psi, 1e-6))
    o, a, psi = slp(v, o, a, psi)
    claim, top, bot, C = exact_zone(ps, o, a, psi)
    upper = float_up(Fraction(claim["s_outer"]) - Fraction(claim["s_inner"]))
    sub = sorted(set(choose_subset(v, o, a, psi)) | set(top) | set(bot))[:24]
    cells = branch_and_bound(ps, C, o, a, psi, upper, sub, max_cells=max_cells,
                             time_budget=time_budget)
    text = {k: ([exact_text(Fraction(x)) for x in val] if isinstance(val, list) else val)
            for k, val in claim.items()}
    cert = Certificate("cone.MZ", ps.n, ps.sha256(), text,
                       {"contacts_outer": top, "contacts_inner": bot, "cells": cells})
    ver = verify(cert, ps)
    centroid = v.mean(axis=0)
    p = o + float((centroid - o) @ a) * a
    h0 = float((p - o) @ a)
    s_mid = (float(claim["s_inner"]) + float(claim["s_outer"])) / 2
    return ConeResult("MZ", tuple(float(x) for x in p), tuple(float(x) for x in a),
                      s_mid + h0 * math.sin(psi), psi, upper, tuple(top), tuple(bot), cert,
                      ver, (ver.lower_bound, ver.upper_bound), len(cells), ver.reason)
