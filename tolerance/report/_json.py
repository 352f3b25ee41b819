"""JSON renderings: strict JSON values (:func:`json_safe`), the ``tolerance.circle/1``
document (:func:`to_json`) and the ``tolerance.certificates/1`` document
(:func:`certificates_document`)."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from ._circle import REPORT_SCHEMA, CircleReport, ReferenceEntry, _ints
from ._decision import DECISION_RULE, UNIT_DEFINITIONS, convert
from ._roundness import evaluation_json

__all__ = ["json_safe", "to_json", "certificates_document", "CERTIFICATES_SCHEMA"]

#: schema of the certificates file (``--certificate``; read by ``tolerance verify``)
CERTIFICATES_SCHEMA = "tolerance.certificates/1"


def json_safe(obj):
    """``obj`` with non-finite floats replaced by ``None`` (strict JSON has no inf/NaN),
    ``-0.0`` by ``0.0`` (no signed zeros in any output) and tuples by lists.

    RFC 8259, section 6: "Numeric values that cannot be represented [...] (such as Infinity
    and NaN) are not permitted."  Mapping keys become strings, numpy scalars Python
    numbers, string enums (:class:`reference.Verdict`) their value.

    Parameters
    ----------
    obj : object
        Nested mappings, sequences, floats, numpy scalars, enums.

    Returns
    -------
    object
        The same structure in plain JSON types.

    Examples
    --------
    >>> import numpy as np
    >>> from reference import Verdict
    >>> json_safe({"a": (1.0, float("nan")), 2: float("inf"), "v": Verdict.CERTIFIED})
    {'a': [1.0, None], '2': None, 'v': 'certified'}
    >>> json_safe(np.float64(1.5)), json_safe(np.int64(3)), json_safe([-0.0, np.float64(-0.0)])
    (1.5, 3, [0.0, 0.0])
    """
    if isinstance(obj, float):  # numpy.float64 is a float subclass: plain float out
        return float(obj) + 0.0 if math.isfinite(obj) else None  # + 0.0: -0.0 -> 0.0
    if isinstance(obj, Mapping):
        return {str(k): json_safe(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [json_safe(v) for v in obj]
    if hasattr(obj, "item") and callable(obj.item):  # numpy scalar
        return json_safe(obj.item())
    if hasattr(obj, "value") and isinstance(getattr(obj, "value"), str):  # enums
        return obj.value
    return obj


def _float(x):
    return None if x is None else float(x)


def _json_entry(e: ReferenceEntry, report: CircleReport) -> dict:
    form_units = report.form_units
    if not e.evaluated:
        return {"evaluated": False, "reason": e.reason, "center": None, "radius": None,
                "ront": None, "contacts": [], "verdict": None, "method": e.method,
                "units": report.units, "form": {"units": form_units, "ront": None}}
    res, ver = e.result, e.verification
    entry: dict[str, Any] = {"evaluated": True, "method": e.method,
                             "center": [float(c) for c in res.center]}
    if e.name != "MZC":
        entry["radius"] = _float(res.radius)
    entry["r_inner"] = _float(res.r_inner)
    entry["r_outer"] = _float(res.r_outer)
    entry["ront"] = _float(res.ront)
    entry["units"] = report.units
    entry["form"] = {"units": form_units,
                     "ront": convert(res.ront, report.units, form_units)}
    if e.name == "MZC":
        entry["contacts"] = {"outer": _ints(res.contacts_outer),
                             "inner": _ints(res.contacts_inner)}
    elif e.name != "LSC":
        entry["contacts"] = _ints(res.contacts)
    entry["verdict"] = e.verdict
    if ver is not None:
        entry["verification"] = json_safe(ver.to_dict())
    return entry


def to_json(report: CircleReport) -> dict:
    """The ``tolerance.circle/1`` document (what ``tolerance circle --json`` prints).

    Full-precision floats (non-finite ones as ``null``); contacts are 0-based indices into
    the points in input order.  ``part``, ``date``, ``resolution`` and ``environment`` are
    HTML-header facts and not part of this schema.  ``units`` names the input's unit (every
    ``center``, ``radius``, ``r_inner``, ``r_outer``, ``ront`` and the verification) and the
    form unit of each entry's ``form.ront`` (the exact product, rounded once to a float);
    ``decision`` is ``null`` without a tolerance.  ``parameters`` (RONt/p/v/q of the points
    as given about each reference, which of them are proved), ``filter`` (the ISO 16610-21
    Gaussian filter and the parameters of the filtered profile) and ``harmonics`` are
    ``null`` without an evaluation (``circle_report(..., evaluation=...)``).  ``meta`` is
    the report metadata as given (``{}`` without), ``--digits`` changes no value here.

    Parameters
    ----------
    report : CircleReport
        From :func:`circle_report`.

    Returns
    -------
    dict
        Strict-JSON-ready data (``json.dumps(..., allow_nan=False)`` accepts it).

    Examples
    --------
    >>> import json, reference
    >>> pts = reference.validate_points([[1, 0], [0, 1], [-1, 0], [0, -1]])
    >>> from tolerance.report import REFERENCES, circle_report
    >>> res = {name: getattr(reference, func)(pts) for name, func, _ in REFERENCES}
    >>> doc = to_json(circle_report(res, source=None, input_sha256="0" * 64, n_points=4))
    >>> doc["schema"], sorted(doc["references"]), doc["references"]["MZC"]["ront"]
    ('tolerance.circle/1', ['LSC', 'MCC', 'MIC', 'MZC'], 0.0)
    >>> json.loads(json.dumps(doc, allow_nan=False)) == doc
    True
    """
    return json_safe({
        "schema": REPORT_SCHEMA,
        "feature": "circle",
        "n_points": report.n_points,
        "input_sha256": report.input_sha256,
        "points_sha256": report.points_sha256,
        "source": report.source,
        "format": report.format,
        "exact_input": report.exact_input,
        "indexing": "0-based indices into the points in input order",
        "notes": list(report.notes),
        "meta": dict(report.meta),
        "dropped_column": report.dropped_column,
        "projection": json_safe(report.projection) if report.projection is not None else None,
        "references": {e.name: _in_input_coordinates(report, _json_entry(e, report))
                       for e in report.references},
        "units": {"input": report.units, "lengths": report.units, "form": report.form_units,
                  "definitions": UNIT_DEFINITIONS},
        "decision": _json_decision(report),
        **evaluation_json(report),
        "library": {"name": "tolerance", "version": report.library_version},
    })


def _json_decision(report: CircleReport) -> dict | None:
    """The ``decision`` object: floats nearest to the exact values (``tolerance`` and
    ``uncertainty`` as given, ``value`` and ``bounds`` in ``units``)."""
    d = report.decision
    if d is None:
        return None

    def fl(x):
        return None if x is None else float(x)

    return {"reference": d.reference, "units": d.units, "value": fl(d.value),
            "bounds": None if d.value is None else [fl(d.lower), fl(d.upper)],
            "value_proved": d.value_proved, "computation": d.computation,
            "tolerance": fl(d.tolerance), "uncertainty": fl(d.uncertainty),
            "uncertainty_given": d.uncertainty_given, "coverage_factor": 2,
            "conformance_limit": fl(d.conformance_limit),
            "nonconformance_limit": fl(d.nonconformance_limit),
            "rule": DECISION_RULE, "result": d.result, "reason": d.reason}


def _in_input_coordinates(report: CircleReport, entry: dict) -> dict:
    """For points projected onto a plane: ``center`` in the input's 3-D coordinates and
    ``center_in_plane`` the ``(s, t)`` the circle was evaluated in (see ``projection``)."""
    if report.projection is not None and entry.get("center") is not None:
        entry["center_in_plane"] = entry["center"]
        entry["center"] = list(report.center_xyz(entry["center"]))
    return entry


def _input_sha(points, raw=None) -> str:
    """SHA-256 of the input bytes: of ``raw`` (the points as read) when ``points`` is a
    reduction of it, else of ``points``' file, else :meth:`PointSet.sha256`."""
    return (getattr(raw, "input_sha256", "") or getattr(points, "input_sha256", "")
            or points.sha256())


def certificates_document(feature: str, points, results: Mapping[str, Any], raw=None) -> dict:
    """The ``tolerance.certificates/1`` document: every certificate of ``results`` with the
    input's hashes (what ``--certificate`` writes and ``tolerance verify`` reads).

    Parameters
    ----------
    feature : {"circle", "line", "plane"}
    points : PointSet
        The points the results were computed from.
    results : mapping
        ``{name: result}``; a result without a ``certificate`` (the LSC, an LS line), a
        ``None`` and an exception (a refused MIC) are left out.
    raw : PointSet, optional
        The point set as read, when ``points`` is a reduction of it.

    Returns
    -------
    dict
        ``schema``, ``feature``, ``dim``, ``n_points``, ``input_sha256``,
        ``points_sha256``, ``source`` and ``certificates`` (``{name: certificate dict}``
        in the order of ``results``).

    Examples
    --------
    >>> import reference
    >>> pts = reference.validate_points([[1, 0], [0, 1], [-1, 0], [0, -1.5]])
    >>> res = {"LSC": reference.least_squares_circle(pts),
    ...        "MCC": reference.minimum_circumscribed_circle(pts)}
    >>> doc = certificates_document("circle", pts, res)
    >>> doc["schema"], list(doc["certificates"]), doc["input_sha256"] == pts.sha256()
    ('tolerance.certificates/1', ['MCC'], True)
    """
    certs = {}
    for name, res in results.items():
        cert = None if res is None or isinstance(res, BaseException) else \
            getattr(res, "certificate", None)
        if cert is not None:
            certs[name] = cert.to_dict()
    return {"schema": CERTIFICATES_SCHEMA, "feature": feature, "dim": int(points.dim),
            "n_points": int(points.n),
            "input_sha256": _input_sha(points, raw),
            "points_sha256": points.sha256(),
            "source": getattr(points, "source", None), "certificates": certs}
