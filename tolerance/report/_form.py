"""The straightness and flatness report model: the ``tolerance.line/1`` and
``tolerance.plane/1`` documents of the LS and MZ reference lines and planes (ISO 12780,
ISO 12781); :func:`tolerance.report.format_form_report` renders them as text."""

from __future__ import annotations

from ._json import _input_sha, json_safe

__all__ = ["form_report"]


#: ISO 12780-1:2011 / ISO 12781-1:2011 parameter names, 3.2.x of each
_PARAMS = {"line": ("STRt", "STRp", "STRv", "STRq"), "plane": ("FLTt", "FLTp", "FLTv", "FLTq")}


def form_parameters(name, res, points, feature) -> dict | None:
    """The peak-to-valley, peak, valley and root-mean-square deviations of ``points``
    from the reference ``res`` (ISO 12780-1:2011, 3.2.3-3.2.6, STRt/p/v/q; ISO
    12781-1:2011, 3.2.3-3.2.6, FLTt/p/v/q).

    The local deviation of point ``p_i`` is ``e_i = (p_i - point) . normal - m``,
    positive along the reported normal: ``m = 0`` about the least-squares line or plane
    (which holds the centroid), and ``m = (max + min) / 2`` about a minimum-zone result,
    whose reference is the zone's median line or plane.  Then ``t = p + v``, ``p =
    max e_i``, ``v = -min e_i``, ``q = sqrt(mean e_i^2)``.  Float64, computed, not proved;
    the certificate of a certified MZ covers the zone width (its ``straightness`` or
    ``flatness``), nothing else.  ``None`` for a 3-D line (its deviations are radial
    distances, no sign) and a zone measured along an axis.

    Examples
    --------
    >>> import reference
    >>> from tolerance.report._form import form_parameters
    >>> pts = reference.validate_points([["0", "0"], ["1", "0.5"], ["2", "0"], ["3", "0.25"]])
    >>> form_parameters("MZ", reference.minimum_zone_line(pts), pts, "line")  # e = -1, 1, -1, 0 quarters
    {'STRt': 0.5, 'STRp': 0.25, 'STRv': 0.25, 'STRq': 0.21650635094610965}
    """
    import numpy as np

    normal = getattr(res, "normal", None)
    if res is None or normal is None or getattr(res, "measured_along", None) or \
            (feature == "line" and int(points.dim) != 2):
        return None
    x = np.asarray(points.values, dtype=float)
    d = (x - np.asarray(res.point, dtype=float)) @ np.asarray(normal, dtype=float)
    if name != "LS":
        d = d - (d.max() + d.min()) / 2
    peak, valley = float(d.max()), float(-d.min())
    t, p, v, q = _PARAMS[feature]
    return {t: peak + valley, p: peak, v: valley, q: float(np.sqrt(np.mean(d * d)))}


def _entry(name, res, feature, points):
    """One reference of the report."""
    value_key = "straightness" if feature == "line" else "flatness"
    axis_key = "direction" if feature == "line" else "normal"
    if res is None:
        return {"evaluated": False, "reason": "the 3-D minimum-zone straightness (minimum-"
                                              "radius cylinder) is not provided",
                "point": None, axis_key: None, value_key: None, "contacts": [],
                "verdict": None}
    e = {"evaluated": True, "method": res.method, "point": [float(c) for c in res.point],
         axis_key: [float(c) for c in getattr(res, axis_key)]}
    if feature == "line" and res.normal is not None:
        e["normal"] = [float(c) for c in res.normal]
    e[value_key] = float(res.form_error)
    params = form_parameters(name, res, points, feature)
    if params is not None:
        e["parameters"] = params
    if name != "LS":
        e["contacts"] = [int(i) for i in res.contacts]
        if res.measured_along:
            e["measured_along"] = res.measured_along
        ver = res.verification
        e["verdict"] = ver.verdict.value
        if res.certificate is not None and res.certificate.kind == "line3.MZ":
            e["bracket"] = [ver.lower_bound, ver.upper_bound]
        e["verification"] = json_safe(ver.to_dict())
    return e


def form_report(feature, points, results, notes=(), raw=None) -> dict:
    """The ``tolerance.line/1`` / ``tolerance.plane/1`` document (what ``tolerance line
    --json`` and ``tolerance plane --json`` print).

    A pure function of the points and the results: no solver, no verifier, no I/O.  Floats
    at full precision; contacts are 0-based indices into the points in input order.  An
    entry of a 2-D line or a plane also has ``parameters``: STRt/p/v/q or FLTt/p/v/q
    (:func:`form_parameters`; computed, not proved).

    Parameters
    ----------
    feature : {"line", "plane"}
    points : PointSet
        The points the results were computed from.
    results : mapping
        ``{"LS": result, "MZ": result or None, "MZ-<axis>": result, ...}`` of the
        :mod:`reference` line or plane solvers (``None``: not evaluated, the 3-D MZ line).
    notes : sequence of str
        Notes about the input (a dropped column, ...).
    raw : PointSet, optional
        The point set as read, when ``points`` is a reduction of it (its ``input_sha256``
        is the file's).

    Returns
    -------
    dict
        Strict-JSON-ready data; :func:`format_form_report` renders it as text.

    Examples
    --------
    >>> import reference
    >>> pts = reference.validate_points([["0", "0"], ["1", "0.5"], ["2", "0"], ["3", "0.25"]])
    >>> res = {"LS": reference.least_squares_line(pts), "MZ": reference.minimum_zone_line(pts)}
    >>> doc = form_report("line", pts, res)
    >>> doc["schema"], doc["references"]["MZ"]["straightness"], doc["references"]["MZ"]["verdict"]
    ('tolerance.line/1', 0.5, 'certified')
    """
    from .. import __version__
    return json_safe({
        "schema": f"tolerance.{feature}/1",
        "feature": feature,
        "n_points": int(points.n),
        "input_sha256": _input_sha(points, raw),
        "points_sha256": points.sha256(),
        "source": getattr(points, "source", None),
        "dim": int(points.dim),
        "exact_input": "decimal text" if points.text is not None else "binary floats",
        "indexing": "0-based indices into the points in input order",
        "notes": list(notes),
        "references": {name: _entry(name, res, feature, points) for name, res in results.items()},
        "library": {"name": "tolerance", "version": __version__},
    })
