"""Adapters that grade common circle fitters of other libraries on the suite's circle cases
(optional dependencies: OpenCV, scikit-image, circle-fit; scipy's ``least_squares`` done the
obvious way).  Each adapter takes the points as float64 and returns the fitted centre and
radius as floats (their exact binary values are graded: no rounding allowance)."""

from __future__ import annotations

import importlib
import math
import warnings
from dataclasses import dataclass
from typing import Callable

import numpy as np

from ._performance import PARAMETERS, grade_feature

__all__ = ["Peer", "PEERS", "available_peers", "circle_cases", "grade_peer", "PeerGrade",
           "peer_table"]


def _cv2_min_enclosing(xy):
    import cv2
    (x, y), r = cv2.minEnclosingCircle(xy.astype(np.float32))  # float32 or int32 only
    return {"center": [float(x), float(y)], "radius": float(r)}


def _cv2_fit_ellipse(xy):
    import cv2
    (x, y), (w, h), _angle = cv2.fitEllipse(xy.astype(np.float32))
    return {"center": [float(x), float(y)], "radius": (float(w) + float(h)) / 4}


def _sk_model(name):
    def fit(xy):
        from skimage import measure
        model_cls = getattr(measure, name)
        if hasattr(model_cls, "from_estimate"):
            m = model_cls.from_estimate(xy)
            if not m:
                raise RuntimeError(f"{name}.from_estimate failed: {m}")
        else:  # pragma: no cover - scikit-image before 0.26
            m = model_cls()
            if not m.estimate(xy):
                raise RuntimeError(f"{name}.estimate returned False")
        if name == "CircleModel":
            c, r = m.center, m.radius
        else:
            c, r = m.center, float(np.mean(m.axis_lengths))
        return {"center": [float(c[0]), float(c[1])], "radius": float(r)}
    return fit


def _circle_fit(fn):
    def fit(xy):
        import circle_fit
        xc, yc, r, _sigma = getattr(circle_fit, fn)(xy)
        return {"center": [float(xc), float(yc)], "radius": float(r)}
    return fit


def _scipy_least_squares(xy):
    """Geometric LS the obvious way: residuals ``|p - c| - r`` from the centroid start."""
    from scipy.optimize import least_squares
    c0 = xy.mean(axis=0)
    r0 = float(np.mean(np.hypot(*(xy - c0).T)))

    def res(p):
        return np.hypot(xy[:, 0] - p[0], xy[:, 1] - p[1]) - p[2]
    sol = least_squares(res, [c0[0], c0[1], r0])
    return {"center": [float(sol.x[0]), float(sol.x[1])], "radius": float(sol.x[2])}


@dataclass(frozen=True)
class Peer:
    """A program of another library graded as a circle fitter.

    Attributes
    ----------
    name : str
        The call graded, e.g. ``cv2.minEnclosingCircle``.
    criterion : {"LS", "MC"}
        The reference it is graded against: least squares (its documented aim, or the
        nearest: an ellipse fit is graded as a circle with the mean semi-axis as radius)
        or the minimum circumscribed circle.
    module : str
        The import it needs.
    fit : callable
        ``(n, 2) float64 array -> {"center": [x, y], "radius": r}``.
    """

    name: str
    criterion: str
    module: str
    fit: Callable


def _ours(name):
    def fit(xy):
        import reference
        r = getattr(reference, name)(xy)
        return {"center": [float(r.center[0]), float(r.center[1])], "radius": float(r.radius)}
    return fit


PEERS = (
    Peer("reference.least_squares_circle", "LS", "reference", _ours("least_squares_circle")),
    Peer("reference.minimum_circumscribed_circle", "MC", "reference",
         _ours("minimum_circumscribed_circle")),
    Peer("cv2.minEnclosingCircle", "MC", "cv2", _cv2_min_enclosing),
    Peer("cv2.fitEllipse", "LS", "cv2", _cv2_fit_ellipse),
    Peer("skimage.measure.CircleModel", "LS", "skimage", _sk_model("CircleModel")),
    Peer("skimage.measure.EllipseModel", "LS", "skimage", _sk_model("EllipseModel")),
    Peer("circle_fit.least_squares_circle", "LS", "circle_fit",
         _circle_fit("least_squares_circle")),
    Peer("circle_fit.hyperLSQ", "LS", "circle_fit", _circle_fit("hyperLSQ")),
    Peer("circle_fit.taubinSVD", "LS", "circle_fit", _circle_fit("taubinSVD")),
    Peer("scipy.optimize.least_squares", "LS", "scipy", _scipy_least_squares),
)


def available_peers() -> list:
    """The peers whose library imports here.

    Examples
    --------
    >>> "scipy.optimize.least_squares" in [p.name for p in available_peers()]
    True
    """
    out = []
    for p in PEERS:
        try:
            importlib.import_module(p.module)
        except ImportError:
            continue
        out.append(p)
    return out


@dataclass(frozen=True)
class _CircleCase:
    id: str
    criterion: str
    reference: dict
    uncertainty: dict
    size: float
    xy: np.ndarray
    provenance: str


def circle_cases(criterion: str, *, seed: int = 11, count: int = 5, nist: bool = True,
                 n_max: int = 300):
    """The circle cases a peer of ``criterion`` is graded on: every generated family
    (``count`` cases each, from ``seed``) and, for LS, the 30 NIST Circle2d pairs.

    Examples
    --------
    >>> len(circle_cases("MC", count=1)), len(circle_cases("LS", count=1, nist=False))
    (6, 8)
    """
    from ._catalog import cases as shipped
    from ._generate import FAMILIES, MC_FAMILIES, generate

    fams = MC_FAMILIES if criterion == "MC" else [f for f, els in FAMILIES.items()
                                                  if "circle" in els]
    out = []
    for fam in fams:
        for c in generate("circle", criterion, fam, count, seed, n_max=n_max):
            xy = np.array([[float(v) for v in row] for row in c.text])
            out.append(_CircleCase(c.id, criterion, dict(c.reference), dict(c.uncertainty),
                                   c.size, xy, f"generated {fam}, seed {seed}"))
    if criterion == "LS" and nist:
        for c in shipped(source="nist", element="circle"):
            ref = {"center": [str(v) for v in c.reference["center"]],
                   "radius": str(c.reference["diameter"] / 2)}
            unc = {"center": [float(v) for v in c.tolerance["center"]],
                   "radius": float(c.tolerance["diameter"]) / 2}
            xy = np.asarray(c.points().values, dtype=float)
            out.append(_CircleCase(c.id, "LS", ref, unc, float(c.reference["diameter"]), xy,
                                   "NIST Circle2d"))
    return out


@dataclass(frozen=True)
class PeerGrade:
    """A peer graded on a set of cases.

    Attributes
    ----------
    peer : str
    criterion : str
    graded, passed : int
        Cases graded; cases passing every parameter at the MPE.
    worst_position, worst_size : float
        The largest centre distance and radius difference, relative to the case's size.
    worst_case : str
        The case of the largest of the two.
    errors : int
        Cases where the peer raised (each a failure).
    grades : dict
        Case id -> :class:`conformance.CaseGrade`.
    """

    peer: str
    criterion: str
    graded: int
    passed: int
    worst_position: float
    worst_size: float
    worst_case: str
    errors: int
    grades: dict


def grade_peer(peer: Peer, cases, *, mpe=None, mpe_relative=None) -> PeerGrade:
    """Grade ``peer`` on ``cases`` (:func:`circle_cases` of its criterion).

    The peer's floats are graded as their exact values (no printed-digit allowance); the
    reference keeps its own uncertainty; the MPE defaults to 1e-9 of each case's size
    (:func:`conformance.grade_feature`); ``mpe_relative`` sets every parameter's MPE to
    that fraction of each case's size instead.  A peer that raises fails that case.

    Examples
    --------
    >>> peer = next(p for p in PEERS if p.name == "scipy.optimize.least_squares")
    >>> g = grade_peer(peer, circle_cases("LS", count=1, nist=False)[:2])
    >>> g.graded, g.errors
    (2, 0)
    """
    from ._performance import CaseGrade

    grades, wp, ws, worst, werr, errors = {}, 0.0, 0.0, "", -1.0, 0
    for c in cases:
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # a peer's own warnings are not ours
                res = peer.fit(c.xy)
        except Exception as exc:  # a peer's failure is a graded failure
            errors += 1
            grades[c.id] = CaseGrade(c.id, False, {},
                                     f"raised {type(exc).__name__}: {str(exc).strip()}")
            continue
        m = mpe if mpe_relative is None else dict.fromkeys(PARAMETERS, mpe_relative * c.size)
        g = grade_feature(c.id, "circle", c.reference, res, size=c.size,
                          uncertainty=c.uncertainty, mpe=m)
        grades[c.id] = g
        p = g.parameters["position"].value / c.size
        s = g.parameters["size"].value / c.size
        if not (math.isfinite(p) and math.isfinite(s)):
            p = s = math.inf
        wp, ws = max(wp, p), max(ws, s)
        if max(p, s) > werr:
            werr, worst = max(p, s), c.id
    return PeerGrade(peer.name, peer.criterion, len(grades),
                     sum(g.passed for g in grades.values()), wp, ws, worst, errors, grades)


def peer_table(*, seed: int = 11, count: int = 5) -> str:
    """The peers table of docs/conformance.md (Markdown), measured here and now: per peer,
    the cases passed at MPE 1e-9 and 1e-6 of the size (every parameter), of those the NIST
    Circle2d ones, the worst centre and radius errors relative to the size, and how many
    cases it raised on.  Peers whose library is missing are listed as such.

    Examples
    --------
    >>> peer_table(count=1).splitlines()[0].startswith("| peer | reference |")
    True
    """
    cases = {k: circle_cases(k, seed=seed, count=count) for k in ("LS", "MC")}
    lines = ["| peer | reference | cases | pass 1e-9 | pass 1e-6 | NIST pass 1e-9 | "
             "worst centre / size | worst radius / size | raised |",
             "|---|---|---:|---:|---:|---:|---:|---:|---:|"]
    have = {p.name for p in available_peers()}
    for peer in PEERS:
        if peer.name not in have:
            lines.append(f"| `{peer.name}` | {peer.criterion} | not installed | | | | | | |")
            continue
        cs = cases[peer.criterion]
        g9 = grade_peer(peer, cs, mpe_relative=1e-9)
        g6 = grade_peer(peer, cs, mpe_relative=1e-6)
        nist = [k for k in g9.grades if k.startswith("nist-")]
        npass = f"{sum(g9.grades[k].passed for k in nist)} / {len(nist)}" if nist else "-"
        lines.append(f"| `{peer.name}` | {peer.criterion} | {g9.graded} | {g9.passed} | "
                     f"{g6.passed} | {npass} | {g9.worst_position:.2g} | "
                     f"{g9.worst_size:.2g} | {g9.errors} |")
    return "\n".join(lines)
