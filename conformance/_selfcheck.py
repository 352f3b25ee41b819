"""The suite's self-check: every minimum-zone and minimum-circumscribed reference of a suite
recomputed by our exact solvers (their certificate checked by the verifier) and by the
convex route (cvxpy + Clarabel, :mod:`conformance._convex`), with the agreement per case."""

from __future__ import annotations

from dataclasses import dataclass
from decimal import Decimal

import numpy as np

__all__ = ["SelfCheck", "selfcheck", "AGREEMENT"]

#: the convex route agrees with a reference when within this fraction of the case's size
AGREEMENT = 1e-9

_EXACT = {("circle", "MZ"): ("minimum_zone_circle", "ront"),
          ("line", "MZ"): ("minimum_zone_line", "straightness"),
          ("plane", "MZ"): ("minimum_zone_plane", "flatness"),
          ("sphere", "MZ"): ("minimum_zone_sphere", "form"),
          ("circle", "MC"): ("minimum_circumscribed_circle", "radius"),
          ("sphere", "MC"): ("minimum_circumscribed_sphere", "radius")}


@dataclass(frozen=True)
class SelfCheck:
    """One case of the self-check.

    Attributes
    ----------
    case, element, criterion : str
    reference : float
        The suite's reference (MZ: the zone width; MC: the radius), exact by construction.
    exact : float
        Our exact solver's value on the points.
    verdict : str
        The verifier's verdict on that solver's certificate (``certified``, ...).
    convex : float or None
        The convex route's value (None: it did not converge).
    converged : bool
    agreement : float or None
        ``|convex - reference| / size``.
    agrees : bool or None
        ``agreement <= AGREEMENT`` (None when the route did not converge).
    message : str
        Why the route did not converge, or empty.
    """

    case: str
    element: str
    criterion: str
    reference: float
    exact: float
    verdict: str
    convex: float | None
    converged: bool
    agreement: float | None
    agrees: bool | None
    message: str


def selfcheck(folder, *, cases=None) -> list:
    """Recompute each MZ and MC reference of the suite in ``folder`` by both routes.

    Least-squares cases are left out (no convex route).  Raises ImportError when cvxpy or
    its Clarabel solver is missing (:func:`conformance._convex.have_cvxpy`).

    Parameters
    ----------
    folder : path
        A suite (checked against its manifest).
    cases : iterable of str, optional
        Only these case ids.

    Returns
    -------
    list of SelfCheck

    Examples
    --------
    >>> from conformance._convex import have_cvxpy
    >>> if not have_cvxpy():
    ...     import pytest; pytest.skip("cvxpy with Clarabel is not installed")
    >>> import os, tempfile
    >>> from conformance import generate, write_suite
    >>> d = os.path.join(tempfile.mkdtemp(), "s")
    >>> _ = write_suite(d, generate("plane", "MZ", "full", 2, seed=4), {})
    >>> [(c.verdict, c.agrees) for c in selfcheck(d)]
    [('certified', True), ('certified', True)]
    """
    import reference

    from ._convex import convex_reference, have_cvxpy
    from ._suite import read_suite

    if not have_cvxpy():
        raise ImportError("the convex route needs cvxpy with the Clarabel solver: "
                          'pip install "tolerance[solvers]"')
    _manifest, docs = read_suite(folder)
    want = None if cases is None else set(cases)
    out = []
    for doc in docs:
        key = (doc["element"], doc["criterion"])
        if key not in _EXACT or (want is not None and doc["id"] not in want):
            continue
        dim = 2 if doc["element"] in ("circle", "line") else 3
        pts = reference.validate_points([list(r) for r in doc["points"]], dim=dim)
        solver, field = _EXACT[key]
        r = getattr(reference, solver)(pts)
        verdict = reference.verify(r.certificate, pts).verdict.value
        ref = float(Decimal(doc["reference"]["form" if doc["criterion"] == "MZ" else
                                             "radius"]))
        x = np.array([[float(v) for v in row] for row in doc["points"]])
        cv = convex_reference(x, doc["element"], doc["criterion"])
        agreement = abs(cv.value - ref) / doc["size"] if cv.converged else None
        out.append(SelfCheck(doc["id"], doc["element"], doc["criterion"], ref,
                             float(getattr(r, field)), verdict,
                             cv.value if cv.converged else None, cv.converged, agreement,
                             None if agreement is None else agreement <= AGREEMENT,
                             cv.message))
    return out
