"""Start axes of the cylinder fits: the principal axes of the data, scored by how nearly
the points projected along each make a circle (floats that choose a start, never a claim).
"""

from __future__ import annotations

import numpy as np

from reference.solvers.cylinder._common import frame, kasa


def start_axes(v):
    """The three principal axes of the centred data, each with the Kasa centre of the
    points projected along it, as ``(score, o, a)`` sorted by the score, the relative Kasa
    residual ``std(r) / mean(r)`` (small: the projection is nearly a circle).

    Examples
    --------
    >>> t = np.arange(24) * np.pi / 12
    >>> v = np.array([[np.cos(a), np.sin(a), z] for z in (0.0, 4.0) for a in t])
    >>> score, o, a = start_axes(v)[0]
    >>> bool(score < 1e-12 and abs(abs(a[2]) - 1) < 1e-12)
    True
    """
    o = v.mean(axis=0)
    c = v - o
    _, vecs = np.linalg.eigh(c.T @ c)
    out = []
    for k in range(3):
        a, e1, e2 = frame(vecs[:, k])
        x, y = c @ e1, c @ e2
        cx, cy = kasa(x, y)
        r = np.hypot(x - cx, y - cy)
        out.append((float(r.std() / max(r.mean(), 1e-300)), o + cx * e1 + cy * e2, a))
    out.sort(key=lambda t: t[0])
    return out


def start_axis(v):
    """The principal axis of the centred data whose projection is most nearly a circle
    (least relative Kasa residual): the axis of a long or a short cylinder alike.

    Examples
    --------
    >>> t = np.arange(24) * np.pi / 12
    >>> o, a = start_axis(np.array([[np.cos(s), 2 + np.sin(s), z] for z in (0.0, 0.5)
    ...                             for s in t]))
    >>> bool(abs(abs(a[2]) - 1) < 1e-12 and np.allclose(o[:2], [0, 2]))
    True
    """
    _, o, a = start_axes(v)[0]
    return o, a


#: a start axis whose projection's relative Kasa residual is below this is taken alone;
#: above it (no principal axis shows a circle: a cylinder about as long as wide, sampled
#: unevenly, has principal axes tens of degrees off its own) the fit starts from all three
#: and keeps the least zone
CLEAR_START = 0.05
