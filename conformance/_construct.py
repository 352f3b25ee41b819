"""The constructions behind :func:`conformance.generate`: exact minimum-zone contact sets and
least-squares data by the null-space method, with the reference recomputed in mpmath."""

from __future__ import annotations

import math
from decimal import ROUND_HALF_EVEN, Decimal
from fractions import Fraction

import numpy as np

from reference import InvalidInputError

from . import _exactgeom as xg

__all__ = ["construct_mz", "construct_ls", "construct_mc"]

_DPS = 40          # mpmath digits of the LS references
_REF_DIGITS = 25   # significant digits printed for an LS reference


def _round(x, dec: int) -> Fraction:
    """``x`` (float or mpmath number) rounded to ``dec`` decimals, exactly."""
    d = Decimal(str(x)).quantize(Decimal(1).scaleb(-dec), rounding=ROUND_HALF_EVEN)
    return Fraction(d)


def _center(rng, dim, p) -> tuple:
    v = rng.normal(size=dim)
    v *= p["offset_ratio"] * float(p["size"]) / np.linalg.norm(v)
    return tuple(_round(float(x), p["decimals"]) for x in v)


def _text(point) -> tuple:
    return tuple(xg.decimal_text(c) for c in point)


# ------------------------------------------------------------------------ minimum zone

def _inside_round(center, rel, lo2, hi2, dec):
    """``center + rel`` rounded to ``dec`` decimals, or None when rounding left it outside
    the open annulus / shell ``lo2 < |p - c|**2 < hi2`` (checked exactly)."""
    q = tuple(c + _round(r, dec) for c, r in zip(center, rel))
    d2 = sum((a - c) ** 2 for a, c in zip(q, center))
    return q if lo2 < d2 < hi2 else None


def _mz_round_feature(rng, element, family, p):
    R, h, dec, n = p["half_size"], p["h"], p["decimals"], p["n"]
    ro, ri = R + h / 2, R - h / 2
    dim = 2 if element == "circle" else 3
    c = _center(rng, dim, p)
    alpha = math.radians(p["span"])
    full = p["span"] >= 360
    contacts = []  # (unit vector as Fractions, radius)
    if element == "circle":
        th0 = rng.uniform(0, 2 * math.pi)
        if family == "polygon":
            m = int(min(max(2, n // 2), 40))
            angles = [th0 + math.pi * k / m for k in range(2 * m)]
        else:
            step = math.pi / 2 if full else alpha / 3
            angles = [th0 + step * k for k in range(4)]
        dirs = [xg.nearest_2d(a) for a in angles]
        if len(set(dirs)) != len(dirs):
            raise InvalidInputError("contact directions coincide after snapping")
    else:
        perm = rng.permutation(3)
        signs = rng.choice([-1, 1], size=3)

        def orient(u):
            return tuple(int(signs[j]) * u[perm[j]] for j in range(3))

        if family == "polygon":
            m = int(min(max(4, n - 2), 6))
            ring = [xg.nearest_2d(2 * math.pi * k / m) for k in range(m)]
            outer = [(a, b, Fraction(0)) for a, b in ring]
            inner = [(Fraction(0), Fraction(0), Fraction(1)),
                     (Fraction(0), Fraction(0), Fraction(-1))]
            dirs = [orient(u) for u in outer + inner]
            kinds = [1] * len(outer) + [-1] * 2
        elif full:
            rot = _random_rotation(rng)
            tet = np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]]) / math.sqrt(3)
            want = np.vstack([tet, -tet]) @ rot.T
            dirs = [xg.unit_3d(math.acos(max(-1.0, min(1.0, w[2]))), math.atan2(w[1], w[0]))
                    for w in want]
            kinds = [1] * 4 + [-1] * 4
        else:  # a cap of opening angle span about the pole: outer pole and rim, inner ring
            a = alpha / 2
            phi0 = rng.uniform(0, 2 * math.pi)
            raw = [(Fraction(0), Fraction(0), Fraction(1)), xg.unit_3d(a, phi0)]
            raw += [xg.unit_3d(a / 2, phi0 + 2 * math.pi * k / 3) for k in range(3)]
            dirs = [orient(u) for u in raw]
            kinds = [1, 1, -1, -1, -1]
        if len(set(dirs)) != len(dirs):
            raise InvalidInputError("contact directions coincide after snapping")
    if element == "circle":
        kinds = [1 if k % 2 == 0 else -1 for k in range(len(dirs))]
    sigma = int(rng.choice([-1, 1])) if element == "circle" else 1
    for u, k in zip(dirs, kinds):
        r = ro if k * sigma > 0 else ri
        contacts.append(tuple(ci + r * ui for ci, ui in zip(c, u)))
    band = 0.02 if family == "outliers" else 0.9
    others = []
    if family != "polygon":
        lo2, hi2 = ri * ri, ro * ro
        for _ in range(max(0, n - len(contacts))):
            if element == "circle":
                t = rng.uniform(0, 2 * math.pi) if full else th0 + rng.uniform(0, alpha)
                u = np.array([math.cos(t), math.sin(t)])
            else:
                u = _cap_direction(rng, None if full else alpha / 2)
                u = np.array([float(x) for x in orient(tuple(u))])
            s = rng.uniform(-band, band)
            for _try in range(6):
                q = _inside_round(c, (float(R) + s * float(h) / 2) * u, lo2, hi2, dec)
                if q is not None:
                    others.append(q)
                    break
                s /= 2
    pts = contacts + others
    order = rng.permutation(len(pts))
    text = [_text(pts[i]) for i in order]
    ref = {"center": _text(c), "radius": xg.decimal_text(R), "form": xg.decimal_text(h)}
    return text, ref


def _cone_half_angle(rng) -> float:
    """A cone's half-angle in degrees, three significant digits, in [2, 35]."""
    return float(f"{rng.uniform(2.0, 35.0):.3g}")


def _random_rotation(rng):
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q *= np.sign(np.diag(r))
    return q if np.linalg.det(q) > 0 else -q


def _cap_direction(rng, half_angle):
    """A random unit vector, uniform on the sphere or on the cap about +z."""
    if half_angle is None:
        v = rng.normal(size=3)
        return v / np.linalg.norm(v)
    z = rng.uniform(math.cos(half_angle), 1.0)
    phi = rng.uniform(0, 2 * math.pi)
    s = math.sqrt(max(0.0, 1 - z * z))
    return np.array([s * math.cos(phi), s * math.sin(phi), z])


def _mz_flat(rng, element, family, p):
    """Line (2-D) or plane: exact frame, contacts on the two boundaries, others inside."""
    h, dec, n, L = p["h"], p["decimals"], p["n"], p["size"]
    dim = 2 if element == "line" else 3
    c = _center(rng, dim, p)
    if element == "line":
        u = xg.nearest_2d(rng.uniform(0, 2 * math.pi))
        frame = (u, (-u[1], u[0]))
    else:
        frame = xg.frame_3d(rng.uniform(0, math.pi), rng.uniform(0, 2 * math.pi),
                            rng.uniform(0, 2 * math.pi))
    normal = frame[-1]
    sigma = int(rng.choice([-1, 1]))
    half = h / 2
    thin = Fraction(1, 100) if family == "near-degenerate" else Fraction(1)
    local = []  # (in-frame coordinates..., offset along the normal)
    if family == "polygon":
        if element == "line":
            for k in range(max(3, n)):
                t = _round(float(-L / 2 + L * Fraction(k, max(3, n) - 1)), dec)
                local.append(((t,), half if k % 2 == 0 else -half))
        else:
            m = max(2, math.isqrt(max(4, n)))
            for i in range(m):
                for j in range(m):
                    s = _round(float(-L / 2 + L * Fraction(i, m - 1)), dec)
                    t = _round(float(-L / 2 + L * Fraction(j, m - 1)), dec)
                    local.append(((s, t), half if (i + j) % 2 == 0 else -half))
    else:
        if element == "line":
            t2 = -L / 2 + L / 1000 if family == "near-degenerate" else Fraction(0)
            local += [((-L / 2,), sigma * half), ((t2,), -sigma * half),
                      ((L / 2,), sigma * half)]
        else:
            local += [((-L / 2, -L / 2 * thin), sigma * half),
                      ((L / 2, -L / 2 * thin), sigma * half),
                      ((Fraction(0), L / 2 * thin), sigma * half),
                      ((Fraction(0), -L / 4 * thin), -sigma * half)]
        band = 0.02 if family == "outliers" else 0.9
        for _ in range(max(0, n - len(local))):
            xy = tuple(_round(rng.uniform(-0.5, 0.5) * float(L * (thin if j == 1 else 1)), dec)
                       for j in range(dim - 1))
            e = _round(rng.uniform(-band, band) * float(half), dec)
            local.append((xy, e))
    pts = []
    for xy, e in local:
        pts.append(tuple(c[i] + sum(x * frame[j][i] for j, x in enumerate(xy)) + e * normal[i]
                         for i in range(dim)))
    order = rng.permutation(len(pts))
    text = [_text(pts[i]) for i in order]
    ref = {"center": _text(c), "direction": _text(normal if element == "plane" else frame[0]),
           "form": xg.decimal_text(h)}
    return text, ref


def construct_mc(rng, element, family, p):
    """``(text, reference, uncertainty, extra)`` of an exact minimum circumscribed circle or
    sphere: contacts exactly on the circle (sphere) of radius ``R`` whose directions leave
    no open half-plane (half-space) empty, so the centre lies in their convex hull and the
    circle is the smallest holding them (ISO 12181 MCC); the other points strictly inside,
    in a band of width ``h`` below the circle (checked exactly after rounding).

    Families: ``full`` (3 contacts about 120 degrees apart; sphere: a tetrahedron),
    ``polygon`` (ties: 3 to 12 contacts of a regular polygon; sphere: an octahedron),
    ``near-degenerate`` (two antipodal contacts, the rest within 1e-6 to 1e-4 of the size
    below the circle), and ``form``, ``offset``, ``n-sweep`` with the full contact set.
    """
    R, h, dec, n = p["half_size"], p["h"], p["decimals"], p["n"]
    dim = 2 if element == "circle" else 3
    c = _center(rng, dim, p)
    th0 = rng.uniform(0, 2 * math.pi)
    if element == "circle":
        if family == "polygon":
            m = int(min(max(3, n), 12))
            dirs = [xg.nearest_2d(th0 + 2 * math.pi * k / m) for k in range(m)]
        elif family == "near-degenerate":
            u = xg.nearest_2d(th0)
            dirs = [u, (-u[0], -u[1])]
        else:
            dirs = [xg.nearest_2d(th0 + 2 * math.pi * k / 3 + rng.uniform(-0.4, 0.4))
                    for k in range(3)]
    else:
        rot = _random_rotation(rng)
        if family == "polygon":
            want = np.vstack([np.eye(3), -np.eye(3)]) @ rot.T
        elif family == "near-degenerate":
            want = None
        else:
            tet = np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]]) / math.sqrt(3)
            want = tet @ rot.T
        if want is None:
            w = rot[0]
            u = xg.unit_3d(math.acos(max(-1.0, min(1.0, w[2]))), math.atan2(w[1], w[0]))
            dirs = [u, tuple(-x for x in u)]
        else:
            dirs = [xg.unit_3d(math.acos(max(-1.0, min(1.0, w[2]))), math.atan2(w[1], w[0]))
                    for w in want]
    if len(set(dirs)) != len(dirs):
        raise InvalidInputError("contact directions coincide after snapping")
    pts = [tuple(ci + R * ui for ci, ui in zip(c, u)) for u in dirs]
    hi2 = R * R
    for _ in range(max(0, n - len(pts))):
        if element == "circle":
            t = rng.uniform(0, 2 * math.pi)
            u = np.array([math.cos(t), math.sin(t)])
        else:
            u = _cap_direction(rng, None)
        s = rng.uniform(0.05, 1.0)
        for _try in range(6):
            q = _inside_round(c, (float(R) - s * float(h)) * u, Fraction(-1), hi2, dec)
            if q is not None:
                pts.append(q)
                break
            s = min(1.0, 2 * s)
    order = rng.permutation(len(pts))
    text = [_text(pts[i]) for i in order]
    ref = {"center": _text(c), "radius": xg.decimal_text(R)}
    unc = {"center": [0.0] * dim, "radius": 0.0}
    return text, ref, unc, {"parameters": {"contacts": len(dirs)}}


def construct_mz(rng, element, family, p):
    """``(text, reference, uncertainty, extra)`` of an exact minimum-zone construction."""
    if element in ("circle", "sphere"):
        text, ref = _mz_round_feature(rng, element, family, p)
    else:
        text, ref = _mz_flat(rng, element, family, p)
    unc = {k: ([0.0] * len(v) if isinstance(v, tuple) else 0.0) for k, v in ref.items()}
    return text, ref, unc, {}


# ------------------------------------------------------------------------ least squares

def _mp():
    try:
        import mpmath
    except ImportError:  # pragma: no cover - mpmath ships with the test extras
        raise InvalidInputError("generating least-squares cases needs mpmath (pip install "
                                "mpmath)") from None
    return mpmath


def _null_space_residuals(mp, J, e):
    """``e - J (J^T J)^{-1} J^T e``: residuals orthogonal to every column of ``J``."""
    Jm = mp.matrix(J)
    ev = mp.matrix(e)
    x = mp.lu_solve(Jm.T * Jm, Jm.T * ev)
    return [ev[i] - (Jm * x)[i] for i in range(len(e))]


def _mp_text(mp, x) -> str:
    return mp.nstr(x, _REF_DIGITS, strip_zeros=False, min_fixed=-mp.inf, max_fixed=mp.inf)


def _ls_reference(mp, element, pts, start):
    """The LS feature of ``pts`` (mp numbers) in 40 digits: ``(center, direction, radius,
    last step)``; orthogonal regression (scatter eigenvector) for lines and planes, Gauss-
    Newton from ``start`` for circles and spheres."""
    n, dim = len(pts), len(pts[0])
    m = [mp.fsum(p[i] for p in pts) / n for i in range(dim)]
    if element in ("line", "plane"):
        S = mp.matrix(dim, dim)
        for p in pts:
            for i in range(dim):
                for j in range(dim):
                    S[i, j] += (p[i] - m[i]) * (p[j] - m[j])
        w, V = mp.eigsy(S)
        order = sorted(range(dim), key=lambda k: w[k])
        k = order[-1] if element == "line" else order[0]
        d = [V[i, k] for i in range(dim)]
        return m, d, None, mp.mpf(0)
    if element == "cylinder":
        return _ls_cylinder(mp, pts, start)
    c, r = list(start[0]), start[1]
    step = mp.inf
    for _ in range(80):
        rows, res = [], []
        for p in pts:
            dist = mp.sqrt(mp.fsum((p[i] - c[i]) ** 2 for i in range(dim)))
            rows.append([-(p[i] - c[i]) / dist for i in range(dim)] + [-1])
            res.append(dist - r)
        J = mp.matrix(rows)
        dx = mp.lu_solve(J.T * J, -(J.T * mp.matrix(res)))
        c = [c[i] + dx[i] for i in range(dim)]
        r += dx[dim]
        step = mp.sqrt(mp.fsum(dx[i] ** 2 for i in range(dim + 1)))
        if step < mp.mpf(10) ** (-_DPS + 5) * (abs(r) + 1):
            break
    return c, None, r, step


def _unit(mp, v):
    nv = mp.sqrt(mp.fsum(x * x for x in v))
    return [x / nv for x in v]


def _cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def _axial_terms(mp, pts, c, a):
    """The frame ``(e1, e2)`` across the unit axis ``a`` through ``c`` and per point ``(h,
    rho, u . e1, u . e2)``: its height along the axis, distance from it and unit direction
    ``u`` away from it."""
    seed = [mp.mpf(1), 0, 0] if abs(a[0]) < 0.9 else [0, mp.mpf(1), 0]
    e1 = _unit(mp, _cross(a, seed))
    e2 = _cross(a, e1)
    out = []
    for p in pts:
        w = [p[i] - c[i] for i in range(3)]
        t = mp.fsum(w[i] * a[i] for i in range(3))
        q = [w[i] - t * a[i] for i in range(3)]
        rho = mp.sqrt(mp.fsum(x * x for x in q))
        u = [x / rho for x in q]
        out.append((t, rho, mp.fsum(u[i] * e1[i] for i in range(3)),
                    mp.fsum(u[i] * e2[i] for i in range(3))))
    return e1, e2, out


def _ls_cylinder(mp, pts, start):
    """Gauss-Newton for the orthogonal-distance cylinder (ISO 10360-6 / NIST): at each step
    the frame ``(e1, e2, a)`` of the current axis; the distance ``d = |q| - r`` of a point
    with ``w = p - c``, ``t = w . a``, ``q = w - t a``, ``u = q / |q|`` has the derivatives
    ``-u . e_k`` (axis point moved along ``e_k``), ``-t u . e_k`` (axis tilted towards
    ``e_k`` about ``c``) and ``-1`` (radius).  Returns (axis point nearest the start's
    point, direction, radius, last step)."""
    c, a, r = list(start[0]), _unit(mp, list(start[2])), start[1]
    step = mp.inf
    for _ in range(80):
        e1, e2, terms = _axial_terms(mp, pts, c, a)
        rows, res = [], []
        for t, rho, ue1, ue2 in terms:
            rows.append([-ue1, -ue2, -t * ue1, -t * ue2, -1])
            res.append(rho - r)
        J = mp.matrix(rows)
        dx = mp.lu_solve(J.T * J, -(J.T * mp.matrix(res)))
        c = [c[i] + dx[0] * e1[i] + dx[1] * e2[i] for i in range(3)]
        a = _unit(mp, [a[i] + dx[2] * e1[i] + dx[3] * e2[i] for i in range(3)])
        r += dx[4]
        step = mp.sqrt(mp.fsum(dx[i] ** 2 for i in range(5)))
        if step < mp.mpf(10) ** (-_DPS + 5) * (abs(r) + 1):
            break
    # the axis point nearest the start's point (a tilt about c moved it along the axis)
    w = [start[0][i] - c[i] for i in range(3)]
    t = mp.fsum(w[i] * a[i] for i in range(3))
    return [c[i] + t * a[i] for i in range(3)], a, r, step


def _ls_cone(mp, pts, start):
    """Gauss-Newton for the orthogonal-distance cone (ISO 10360-6 / NIST): residual ``e =
    rho cos(psi) - h sin(psi) - s`` of a point with ``w = p - c``, ``h = w . a``, ``q = w -
    h a``, ``rho = |q|``, ``u = q / rho``; its derivatives in the frame ``(e1, e2, a)`` are
    ``-cos(psi) u . e_k`` (axis point moved along ``e_k``), ``-g u . e_k`` with ``g = h
    cos(psi) + rho sin(psi)`` (axis tilted towards ``e_k`` about ``c``), ``-g`` (``psi``)
    and ``-1`` (``s``).  Returns NIST's form: (the points' centroid projected onto the
    axis, direction, ``s`` there, ``psi``, last step)."""
    c, a, psi, s = list(start[0]), _unit(mp, list(start[1])), start[2], start[3]
    step = mp.inf
    for _ in range(80):
        e1, e2, terms = _axial_terms(mp, pts, c, a)
        cp, sp = mp.cos(psi), mp.sin(psi)
        rows, res = [], []
        for h, rho, ue1, ue2 in terms:
            g = h * cp + rho * sp
            rows.append([-cp * ue1, -cp * ue2, -g * ue1, -g * ue2, -g, -1])
            res.append(rho * cp - h * sp - s)
        J = mp.matrix(rows)
        dx = mp.lu_solve(J.T * J, -(J.T * mp.matrix(res)))
        c = [c[i] + dx[0] * e1[i] + dx[1] * e2[i] for i in range(3)]
        a = _unit(mp, [a[i] + dx[2] * e1[i] + dx[3] * e2[i] for i in range(3)])
        psi += dx[4]
        s += dx[5]
        step = mp.sqrt(mp.fsum(dx[i] ** 2 for i in range(6)))
        if step < mp.mpf(10) ** (-_DPS + 5) * (abs(s) + 1):
            break
    c, s = _cone_canonical(mp, pts, c, a, psi, s)
    return c, a, s, psi, step


def _cone_canonical(mp, pts, c, a, psi, s):
    """The axis point moved to the centroid's projection, ``s`` with it (``+ t sin psi``)."""
    n = len(pts)
    m = [mp.fsum(p[i] for p in pts) / n for i in range(3)]
    t = mp.fsum((m[i] - c[i]) * a[i] for i in range(3))
    return [c[i] + t * a[i] for i in range(3)], s + t * mp.sin(psi)


def construct_ls(rng, element, family, p):
    """``(text, reference, uncertainty, extra)`` of a null-space LS construction."""
    mp = _mp()
    with mp.workdps(_DPS):
        return _construct_ls(mp, rng, element, family, p)


def _construct_ls(mp, rng, element, family, p):
    n, dec, L, h = p["n"], p["decimals"], p["size"], p["h"]
    R = p["half_size"]
    dim = 2 if element in ("circle", "line") else 3
    c = [mp.mpf(Fraction(x).numerator) / Fraction(x).denominator for x in _center(rng, dim, p)]
    span = math.radians(p["span"])
    feet, normals, J = [], [], []
    if element == "circle":
        th0 = rng.uniform(0, 2 * math.pi)
        if family == "polygon":
            th = th0 + 2 * math.pi * np.arange(n) / n
        else:
            th = th0 + rng.uniform(0, span, n)
        for t in th:
            u = [mp.cos(t), mp.sin(t)]
            feet.append([c[i] + mp.mpf(R.numerator) / R.denominator * u[i] for i in range(2)])
            normals.append(u)
            J.append([1] + u)
    elif element == "sphere":
        rot = _random_rotation(rng)
        for k in range(n):
            v = _cap_direction(rng, None if span >= 2 * math.pi else span / 2) @ rot.T
            u = [mp.mpf(float(x)) for x in v]
            norm = mp.sqrt(mp.fsum(x * x for x in u))
            u = [x / norm for x in u]
            feet.append([c[i] + mp.mpf(R.numerator) / R.denominator * u[i] for i in range(3)])
            normals.append(u)
            J.append([1] + u)
    elif element == "cone":
        # foot points c + h a + rho(h) u on the cone of half-angle psi whose radius at c is
        # R, the outward normal cos(psi) u - sin(psi) a; the residuals' Jacobian has the
        # columns 1 (s), g (psi), cos th, sin th (axis point moved across the axis), g cos th,
        # g sin th (axis tilted about c), g = h cos(psi) + rho sin(psi)
        frame = [[mp.mpf(float(x)) for x in row] for row in _random_rotation(rng).T]
        e1, e2, axis = frame
        Rm = mp.mpf(R.numerator) / R.denominator
        psi = mp.radians(mp.mpf(float(_cone_half_angle(rng))))
        cp, sp = mp.cos(psi), mp.sin(psi)
        length = float(L) * (0.05 if family == "near-degenerate" else 0.5)
        th0 = rng.uniform(0, 2 * math.pi)
        for k in range(n):
            hh = mp.mpf(rng.uniform(-0.5, 0.5) * length)
            th = th0 + rng.uniform(0, span)
            rho = Rm + hh * sp / cp
            u = [mp.cos(th) * e1[i] + mp.sin(th) * e2[i] for i in range(3)]
            feet.append([c[i] + hh * axis[i] + rho * u[i] for i in range(3)])
            normals.append([cp * u[i] - sp * axis[i] for i in range(3)])
            g = hh * cp + rho * sp
            J.append([1, g, mp.cos(th), mp.sin(th), g * mp.cos(th), g * mp.sin(th)])
    elif element == "cylinder":
        frame = [[mp.mpf(float(x)) for x in row] for row in _random_rotation(rng).T]
        e1, e2, axis = frame
        Rm = mp.mpf(R.numerator) / R.denominator
        length = float(L) * (0.05 if family == "near-degenerate" else 1.0)
        th0 = rng.uniform(0, 2 * math.pi)
        for k in range(n):
            t = rng.uniform(-0.5, 0.5) * length
            th = th0 + rng.uniform(0, span)
            u = [mp.cos(th) * e1[i] + mp.sin(th) * e2[i] for i in range(3)]
            feet.append([c[i] + mp.mpf(t) * axis[i] + Rm * u[i] for i in range(3)])
            normals.append(u)
            J.append([1, mp.cos(th), mp.sin(th), mp.mpf(t) * mp.cos(th),
                      mp.mpf(t) * mp.sin(th)])
    else:
        if element == "line":
            phi = rng.uniform(0, 2 * math.pi)
            frame = [[mp.cos(phi), mp.sin(phi)], [-mp.sin(phi), mp.cos(phi)]]
        else:
            frame = [[mp.mpf(float(x)) for x in row] for row in _random_rotation(rng).T]
        thin = 0.01 if family == "near-degenerate" else 1.0
        Lf = float(L)
        for k in range(n):
            if family == "polygon":
                xy = [-Lf / 2 + Lf * k / (n - 1)] + ([Lf * ((k * 7) % n / (n - 1) - 0.5)]
                                                      if dim == 3 else [])
            else:
                xy = [rng.uniform(-0.5, 0.5) * Lf * (thin if j == 1 else 1.0)
                      for j in range(dim - 1)]
            feet.append([c[i] + mp.fsum(mp.mpf(x) * frame[j][i] for j, x in enumerate(xy))
                         for i in range(dim)])
            normals.append(frame[-1])
            J.append([1] + [mp.mpf(x) for x in xy])
    e = rng.normal(size=n)
    if family == "outliers":
        e[rng.choice(n, size=min(3, n - 1), replace=False)] *= 100
    e = _null_space_residuals(mp, J, [mp.mpf(float(x)) for x in e])
    big = max(abs(x) for x in e)
    amp = mp.mpf(h.numerator) / h.denominator / 2
    e = [x * amp / big for x in e] if big > 0 else e
    ideal = [[f[i] + ei * nv[i] for i in range(dim)] for f, nv, ei in zip(feet, normals, e)]
    rounded = [[_round(mp.nstr(x, _DPS), dec) for x in q] for q in ideal]
    text = [_text(q) for q in rounded]
    mp_pts = [[mp.mpf(q.numerator) / q.denominator for q in row] for row in rounded]
    Rm = mp.mpf(R.numerator) / R.denominator
    if element == "cone":
        cc, d, r, half, step = _ls_cone(mp, mp_pts, (c, axis, psi, Rm * cp))
    elif element == "cylinder":
        cc, d, r, step = _ls_reference(mp, element, mp_pts, (c, Rm, axis))
    else:
        cc, d, r, step = _ls_reference(mp, element, mp_pts, (c, Rm))
    constructed = {"center": tuple(_mp_text(mp, x) for x in c)}
    ref = {"center": tuple(_mp_text(mp, x) for x in cc)}
    if element == "cone":  # NIST's form: axis point, direction, distance, apex angle
        ideal_mp = [[mp.mpf(x) for x in q] for q in ideal]
        c0, s0 = _cone_canonical(mp, ideal_mp, c, axis, psi, Rm * cp)
        constructed = {"center": tuple(_mp_text(mp, x) for x in c0),
                       "direction": tuple(_mp_text(mp, x) for x in axis),
                       "distance": _mp_text(mp, s0),
                       "apex_angle": _mp_text(mp, 2 * mp.degrees(psi))}
        ref = {"center": tuple(_mp_text(mp, x) for x in cc),
               "direction": tuple(_mp_text(mp, x) for x in d),
               "distance": _mp_text(mp, r), "apex_angle": _mp_text(mp, 2 * mp.degrees(half))}
    elif element == "cylinder":
        constructed["direction"] = tuple(_mp_text(mp, x) for x in axis)
        ref["direction"] = tuple(_mp_text(mp, x) for x in d)
        constructed["radius"] = _mp_text(mp, Rm)
        ref["radius"] = _mp_text(mp, r)
    elif element in ("circle", "sphere"):
        constructed["radius"] = _mp_text(mp, Rm)
        ref["radius"] = _mp_text(mp, r)
    else:
        nd = frame[0] if element == "line" else frame[-1]
        constructed["direction"] = tuple(_mp_text(mp, x) for x in nd)
        ref["direction"] = tuple(_mp_text(mp, x) for x in d)
    from ._catalog import half_unit

    def u(t):  # the printed digits' half unit plus the last Gauss-Newton step
        return float(half_unit(t)) + float(step) * (1.0 if element != "cone" else 360 / math.pi)

    unc = {k: ([u(t) for t in v] if isinstance(v, tuple) else u(v)) for k, v in ref.items()}
    scale = float(L) + float(mp.sqrt(mp.fsum(x * x for x in c)))
    report = max(0, min(dec + 6, math.floor(-math.log10(1e-12 * scale))))
    unrounded = tuple(tuple(repr(float(x)) for x in q) for q in ideal)
    return text, ref, unc, {"constructed": constructed, "unrounded": unrounded,
                            "parameters": {"report_decimals": report,
                                           "gauss_newton_step": float(step)}}
