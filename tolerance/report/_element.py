"""The report model of the 3-D elements: the ``tolerance.sphere/1``, ``tolerance.cylinder/1``
and ``tolerance.cone/1`` documents, and their text table.

One entry per association (``LS`` least squares, ``MZ`` minimum zone, ``MC`` minimum
circumscribed, ``MI`` maximum inscribed; ISO 12180-1, ISO 14405-1, ISO 10360-6), each with
the element's parameters in the input's coordinates, ``r_inner`` / ``r_outer`` (the least and
greatest orthogonal distance of the points from the reference), ``form`` (sphericity,
cylindricity or conicity relative to the reference), the contacts, the verifier's verdict
and, where the method brackets the optimum instead of solving it, ``bounds: [lower, upper]``.
"""

from __future__ import annotations

import math

from ._json import _input_sha, json_safe
from ._rounding import fixed_point

__all__ = ["element_report", "format_element_report", "contacts_text", "ELEMENTS"]

#: element -> (name of its form deviation, ISO reference)
ELEMENTS = {
    "sphere": ("sphericity", "ISO 10360-6:2001, ISO 1101 (sphericity)"),
    "cylinder": ("cylindricity", "ISO 12180-1:2011"),
    "cone": ("conicity", "ISO 10360-6:2001, ISO 1101 (conicity)"),
}


def _floats(xs):
    return [float(c) for c in xs]


def _entry(name, res):
    if isinstance(res, BaseException):
        return {"evaluated": False, "method": name, "reason": str(res), "verdict": None,
                "form": None, "contacts": [], "bounds": None}
    e = {"evaluated": True, "method": res.method}
    if hasattr(res, "center"):
        e["center"] = _floats(res.center)
    else:
        e["axis"] = {"point": _floats(res.axis_point), "direction": _floats(res.axis_direction)}
    if hasattr(res, "half_angle"):  # a cone: NIST's parametrisation
        e["distance"] = float(res.distance)
        e["half_angle_degrees"] = math.degrees(res.half_angle)
        e["apex_angle_degrees"] = float(res.apex_angle_degrees)
    else:
        if name != "MZ":
            e["radius"] = float(res.radius)
        e["r_inner"] = float(res.r_inner)
        e["r_outer"] = float(res.r_outer)
    e["form"] = float(res.form)
    if name == "MZ":
        e["contacts"] = {"outer": [int(i) for i in res.contacts_outer],
                         "inner": [int(i) for i in res.contacts_inner]}
    elif name != "LS":
        e["contacts"] = [int(i) for i in res.contacts]
    e["verdict"] = None if res.verdict is None else res.verdict.value
    e["bounds"] = None if res.bounds is None else _floats(res.bounds)
    if res.verification is not None:
        e["verification"] = res.verification.to_dict()
    if res.caveats:
        e["caveats"] = list(res.caveats)
    if res.message:
        e["message"] = res.message
    return e


def element_report(element, points, results, notes=(), raw=None) -> dict:
    """The ``tolerance.<element>/1`` document (what ``tolerance sphere|cylinder|cone --json``
    prints).

    A pure function of the points and the results: no solver, no verifier, no I/O.  Floats
    at full precision; contacts are 0-based indices into the points in input order.

    Parameters
    ----------
    element : {"sphere", "cylinder", "cone"}
    points : PointSet
        The points the results were computed from.
    results : mapping
        ``{"LS": result, "MZ": ..., "MC": ..., "MI": ...}`` of :mod:`reference`'s
        ``SphereResult``, ``CylinderResult`` or ``ConeResult``; an exception stands for a
        method that refused these data (reported as not evaluated, with its message).
    notes : sequence of str
    raw : PointSet, optional
        The point set as read, when ``points`` is a reduction of it.

    Returns
    -------
    dict
        Strict-JSON-ready data; :func:`format_element_report` renders it as text.

    Examples
    --------
    >>> import reference
    >>> from reference.solvers.results3d import SphereResult
    >>> pts = reference.validate_points([[1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, 0, 1]], dim=3)
    >>> res = {"LS": SphereResult("LS", (0.0, 0.0, 0.0), 1.0, 1.0, 1.0, 0.0),
    ...        "MI": reference.InvalidInputError("the points do not surround a centre")}
    >>> doc = element_report("sphere", pts, res)
    >>> doc["schema"], doc["form_name"], doc["references"]["LS"]["radius"]
    ('tolerance.sphere/1', 'sphericity', 1.0)
    >>> doc["references"]["MI"]["evaluated"], doc["references"]["MI"]["reason"]
    (False, 'the points do not surround a centre')
    """
    from .. import __version__
    form_name, standard = ELEMENTS[element]
    return json_safe({
        "schema": f"tolerance.{element}/1",
        "feature": element,
        "form_name": form_name,
        "standard": standard,
        "n_points": int(points.n),
        "input_sha256": _input_sha(points, raw),
        "points_sha256": points.sha256(),
        "source": getattr(points, "source", None),
        "dim": int(points.dim),
        "exact_input": "decimal text" if points.text is not None else "binary floats",
        "indexing": "0-based indices into the points in input order",
        "notes": list(notes),
        "references": {name: _entry(name, res) for name, res in results.items()},
        "library": {"name": "tolerance", "version": __version__},
    })


def _decimals(values) -> int:
    vals = [abs(v) for v in values if v]
    return 6 if not vals else max(3, min(12, 5 - math.floor(math.log10(min(vals)))))


def _num(x, d) -> str:
    x = float(x)
    if x != 0 and not 10.0 ** (3 - d) <= abs(x) < 1e12:
        return f"{x:.9e}"
    return fixed_point(x, d)


def contacts_text(refs) -> list[str]:
    """``"MZ outer [..] inner [..]"``, ``"MC [..]"``: the contacts of every evaluated
    reference of the document's ``references`` (0-based indices, input order).

    Examples
    --------
    >>> contacts_text({"MZ": {"evaluated": True, "contacts": {"outer": [0], "inner": [2]}},
    ...                "MC": {"evaluated": True, "contacts": [0, 1]},
    ...                "LS": {"evaluated": True}})
    ['MZ outer [0] inner [2]', 'MC [0, 1]']
    """
    out = []
    for name, e in refs.items():
        c = e.get("contacts")
        if e["evaluated"] and c:
            out.append(f"{name} outer {c['outer']} inner {c['inner']}" if isinstance(c, dict)
                       else f"{name} {c}")
    return out


def format_element_report(report: dict) -> str:
    """The human-readable table of a sphere, cylinder or cone report.

    Parameters
    ----------
    report : dict
        From :func:`element_report`.

    Returns
    -------
    str
        Header, one row per reference (parameters, form, verdict, bounds), contacts and
        notes, joined by newlines.

    Examples
    --------
    >>> import reference
    >>> from reference.solvers.results3d import SphereResult
    >>> pts = reference.validate_points([[1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, 0, 1]], dim=3)
    >>> doc = element_report("sphere", pts, {"LS": SphereResult(
    ...     "LS", (0.0, 0.0, 0.0), 1.0, 0.999, 1.001, 0.002)})
    >>> print(format_element_report(doc).splitlines()[3])  # doctest: +NORMALIZE_WHITESPACE
    LS   (0.00000000, 0.00000000, 0.00000000)  1.00000000  0.999000000 / 1.00100000  0.00200000  n/a
    """
    refs = report["references"]
    forms = [e["form"] for e in refs.values() if e["evaluated"]]
    d = _decimals(forms)
    head = (f"{report['feature']}: {report['n_points']} points from {report['source']} "
            f"(input sha256 {report['input_sha256'][:16]}...)")
    rows = [("ref", "centre" if report["feature"] == "sphere" else "axis point / direction",
             "radius", "inner / outer" if report["feature"] != "cone" else "distance / angle",
             report["form_name"], "verdict")]
    for name, e in refs.items():
        if not e["evaluated"]:
            rows.append((name, "-", "-", "-", "-", "not evaluated"))
            continue
        if "center" in e:
            where = "(" + ", ".join(_num(c, d) for c in e["center"]) + ")"
        else:
            where = ("(" + ", ".join(_num(c, d) for c in e["axis"]["point"]) + ") / ("
                     + ", ".join(f"{c:.9f}" for c in e["axis"]["direction"]) + ")")
        if "half_angle_degrees" in e:
            radius, band = "-", (f"{_num(e['distance'], d)} / "
                                 f"{e['apex_angle_degrees']:.9f} deg apex")
        else:
            radius = _num(e["radius"], d) if "radius" in e else "-"
            band = f"{_num(e['r_inner'], d + 1)} / {_num(e['r_outer'], d)}"
        verdict = e.get("verdict") or "n/a"
        if e.get("bounds"):
            lo, hi = e["bounds"]
            verdict += f" [{lo!r}, {hi!r}]"
        rows.append((name, where, radius, band, _num(e["form"], d), verdict))
    widths = [max(len(r[i]) for r in rows) for i in range(6)]
    lines = [head, ""] + ["  ".join(r[i].ljust(widths[i]) if i in (0, 5) else
                                    r[i].rjust(widths[i]) for i in range(6)).rstrip()
                          for r in rows]
    cont = contacts_text(refs)
    if cont:
        lines += ["", "contacts (0-based, input order): " + "; ".join(cont)]
    notes = list(report["notes"])
    for name, e in refs.items():
        if not e["evaluated"]:
            notes.append(f"{name} not evaluated: {e['reason']}")
        notes += [f"{name}: {c}" for c in e.get("caveats", ())]
        if e["evaluated"] and e.get("bounds") and e.get("verdict") != "certified":
            what = ("the inscribed feature reported has no point inside (its radius is the "
                    "lower bound)" if name == "MI" else
                    "the zone reported holds every point (its value is the upper bound)")
            notes.append(f"{name}: the optimum lies in the proved bracket {e['bounds']}; {what}")
    if notes:
        lines += ["", "notes:"] + [f"  - {n}" for n in notes]
    return "\n".join(lines)
