"""The Python entry points of the form reports: :func:`roundness`, :func:`straightness`,
:func:`flatness`, :func:`sphericity`, :func:`cylindricity`, :func:`conicity`.

One code path with the command line: :func:`roundness` reads or validates the points and
calls :func:`tolerance.cli._circle.roundness_report`, which ``tolerance circle`` and
``tolerance batch`` call too; :func:`straightness` and :func:`flatness` call
:func:`tolerance.cli._line.flat_evaluation`, as ``tolerance line`` and ``tolerance plane``
do; :func:`sphericity`, :func:`cylindricity` and :func:`conicity` call
:func:`tolerance.cli._element.element_evaluation`, as ``tolerance sphere|cylinder|cone`` do.
"""

from __future__ import annotations

import os

__all__ = ["roundness", "straightness", "flatness", "sphericity", "cylindricity",
           "conicity"]


def _points(points):
    """A path is read (:func:`tolerance.read_points`, 2-D: a constant third column is
    dropped, 3-D points projected onto their plane); a ``PointSet`` is used as it is; any
    other value is validated by :func:`reference.validate_points`."""
    import reference

    if isinstance(points, reference.PointSet):
        return points
    if isinstance(points, (str, os.PathLike)):
        from .io import read_points

        return read_points(os.fspath(points), dim=2)
    ps = reference.validate_points(points, dim=(2, 3), name="points")
    return ps if ps.dim == 2 else _planar(ps)


def _planar(ps):
    """3-D points reduced to the plane as :func:`tolerance.read_points` reduces a 3-column
    file with ``dim=2`` (a constant column dropped, else projected onto the least-squares
    plane, the projection kept for the report); the input's hash is the 3-D points'."""
    import reference

    from .io import LoadedPoints
    from .io._readers import _Fail, _reduce

    try:
        values, text, notes, projection, dropped = _reduce(ps.values, ps.text, 2)
    except _Fail as exc:
        raise reference.InvalidInputError(f"points: {exc}", row=exc.row) from None
    return LoadedPoints(values, text, ps.source, format="array", input_sha256=ps.sha256(),
                        notes=tuple(notes), projection=projection, dropped_column=dropped)


def roundness(points, tolerance=None, uncertainty=None, filter=None, harmonics=None,
              units="mm", *, report_units=None, filter_type=None, decision_reference="MZC",
              part=None, meta=None, digits=None, date=None, xy=False):
    """The roundness report of measured points: ISO 12181 LSC, MZC, MCC and MIC reference
    circles, each zone checked by the solver-free verifier, with RONt/p/v/q and optional
    filter, harmonics and ISO 14253-1 decision -- what ``tolerance circle`` prints.

    RONt (ISO 12181-1:2011, 3.2.2) is ``r_outer - r_inner`` about each reference centre;
    the MZC's is the minimum zone, certified when the verifier proves it minimal for these
    points.  With ``tolerance=T`` (and ``uncertainty=U``, expanded, k = 2) the decision
    follows ISO 14253-1:2017: conformance proved when RONt <= T - U, nonconformance
    proved when RONt > T + U, otherwise not proved either way.

    Parameters
    ----------
    points : array_like (n, 2) or (n, 3), PointSet or path
        The points: an array or nested sequence (numbers or decimal strings, taken
        exactly), a :class:`reference.PointSet` / :class:`tolerance.LoadedPoints`, or a
        path to a points file (every format of :func:`tolerance.read_points`).  Three
        columns are a circle measured in space: a constant column is dropped, otherwise
        the points are projected onto their least-squares plane (as ``tolerance circle``
        does with a 3-column file) and the report gives the centres in the input's
        coordinates, with the plane.
    tolerance, uncertainty : number or decimal str, optional
        The RONt limit ``T > 0`` and expanded uncertainty ``0 <= U < T`` in
        ``report_units`` (taken exactly; a decimal string avoids a binary float).
    filter : {15, 50, 150, 500, 1500}, optional
        ISO 16610-21 Gaussian filter cut-off in undulations per revolution (ISO 12181-2);
        the filtered values are computed, not certified.  Default: no filter.
    harmonics : int, optional
        Amplitudes and phases of undulations 1..N.
    units : {"mm", "um", "in"}
        The unit of the points (a label; nothing is converted).
    report_units : {"mm", "um", "in"}, optional
        The unit of RONt, the parameters, ``tolerance`` and ``uncertainty`` (default
        ``units``; converted exactly).
    filter_type : str, optional
        ``"gaussian"`` (the default and the ISO 16610-21 filter).
    decision_reference : {"MZC", "LSC", "MCC", "MIC"}
        Whose RONt is compared with the tolerance.
    part, meta : optional
        Part identification, and metadata ``{"drawing": ..., "operator": ...}`` (see
        :func:`tolerance.report.check_meta`).
    digits : int, optional
        Decimals of the printed lengths instead of the uncertainty rule (the JSON keeps
        full precision).
    date : str, optional
        Date printed in the HTML/PDF header (the function reads no clock).
    xy : bool
        Evaluate two columns that look like polar ``(theta, r)`` data as x, y anyway
        (otherwise an :class:`tolerance.InvalidInputError`).

    Returns
    -------
    CircleReport
        With ``to_text()``, ``to_json()``, ``to_html()`` and ``to_pdf()``.

    Raises
    ------
    ValueError
        A bad option value (:class:`tolerance.InvalidInputError`, a ``ValueError``, for
        bad points).

    Examples
    --------
    >>> import tolerance
    >>> rep = tolerance.roundness([["1", "0"], ["0", "1"], ["-1", "0"], ["0", "-1.01"]],
    ...                           tolerance="0.02", meta={"operator": "A. Smith"})
    >>> rep["MZC"].verdict, rep.decision.result
    ('certified', 'conformance proved')
    >>> rep.to_json()["meta"], round(rep.to_json()["references"]["MZC"]["ront"], 9)
    ({'operator': 'A. Smith'}, 0.0049875)
    >>> print(rep.to_text().splitlines()[1])
    meta: operator: A. Smith
    """
    from .cli._circle import roundness_report

    _, report = roundness_report(
        _points(points), tolerance=tolerance, uncertainty=uncertainty, filter=filter,
        filter_type=filter_type, harmonics=harmonics, units=units,
        report_units=report_units, decision_reference=decision_reference, part=part,
        date=date, meta=meta, digits=digits, xy=xy)
    return report


def _flat_points(points, feature):
    """``(as read, as evaluated, notes)`` of a line's (2 or 3 columns; a constant column
    of 3 dropped) or a plane's (3 columns) points: a path, a ``PointSet`` or an array."""
    import reference

    from .cli._line import drop_constant_column, load_line_points

    if isinstance(points, (str, os.PathLike)):
        if feature == "line":
            return load_line_points(os.fspath(points))
        from .io import read_points

        ps = read_points(os.fspath(points), dim=3)
        return ps, ps, list(getattr(ps, "notes", ()))
    if not isinstance(points, reference.PointSet):
        points = reference.validate_points(points, dim=(2, 3) if feature == "line" else 3,
                                           name="points")
    if feature == "plane":
        if points.dim != 3:
            raise reference.InvalidInputError(
                f"points: a plane needs 3 coordinates per point; got {points.dim}")
        return points, points, list(getattr(points, "notes", ()))
    if points.dim not in (2, 3):
        raise reference.InvalidInputError(
            f"points: a line needs 2 or 3 coordinates per point; got {points.dim}")
    red, dropped = drop_constant_column(points)
    notes = list(getattr(points, "notes", ()))
    if dropped:
        notes.append(f"coordinate {dropped} is constant: dropped (a line in a coordinate plane)")
    return points, red, notes


def _flat(feature, points, tolerance, uncertainty, units, report_units, direction,
          decision_reference, part, meta, digits, date):
    from .cli._line import flat_evaluation

    raw, pts, notes = _flat_points(points, feature)
    _, report = flat_evaluation(
        feature, pts, raw=raw, notes=notes, direction=direction, tolerance=tolerance,
        uncertainty=uncertainty, units=units, report_units=report_units,
        decision_reference=decision_reference, part=part, meta=meta, digits=digits,
        date=date)
    return report


def straightness(points, tolerance=None, uncertainty=None, units="mm", *,
                 report_units=None, direction=None, decision_reference="MZ", part=None,
                 meta=None, digits=None, date=None):
    """The straightness report of measured points: the ISO 12780-1 least-squares (LSLI)
    and minimum-zone (MZLI) reference lines, the zone checked by the solver-free
    verifier, STRt/p/v/q and an optional ISO 14253-1 decision -- what ``tolerance line``
    prints.

    STRt (ISO 12780-1:2011, 3.2.3) is the peak-to-valley deviation about the reference,
    the width of the strip that holds the points; the MZ's is the minimum zone (the
    thinnest strip, perpendicular width), certified when the verifier proves it minimal
    for these points.  With ``tolerance=T`` (and ``uncertainty=U``, expanded, k = 2):
    conformance proved when STRt <= T - U, nonconformance proved when STRt > T + U,
    otherwise not proved either way (ISO 14253-1:2017), decided exactly on the proved
    bracket of a certified MZ.

    Parameters
    ----------
    points : array_like (n, 2) or (n, 3), PointSet or path
        2-D points, or 3-D points (a constant column is dropped; otherwise a spatial line,
        whose MZ is a certified bracket, verdict ``undecided``).
    tolerance, uncertainty : number or decimal str, optional
        The STRt limit ``T > 0`` and ``0 <= U < T`` in ``report_units``, exactly.
    units : {"mm", "um", "in"}
        The unit of the points (a label; nothing is converted).
    report_units : {"mm", "um", "in"}, optional
        The unit of STRt/p/v/q, ``tolerance`` and ``uncertainty`` (default ``units``).
    direction : {"x", "y"}, optional
        Also the zone with the deviations measured along that axis (2-D).
    decision_reference : {"MZ", "LS"}
    part, meta, digits, date
        As for :func:`tolerance.roundness`.

    Returns
    -------
    FlatReport
        With ``to_text()``, ``to_json()``, ``to_html()`` and ``to_pdf()``.

    Raises
    ------
    ValueError
        A bad option value; :class:`tolerance.InvalidInputError` (a ``ValueError``) for
        bad points.

    Examples
    --------
    Four points in a strip 0.5 wide (contacts 0, 1, 2):

    >>> import tolerance
    >>> rep = tolerance.straightness([["0", "0"], ["1", "0.5"], ["2", "0"], ["3", "0.25"]],
    ...                              tolerance="0.6", meta={"operator": "A. Smith"})
    >>> rep["MZ"]["verdict"], rep["MZ"]["straightness"], rep.decision.result
    ('certified', 0.5, 'conformance proved')
    >>> rep.to_json()["meta"], rep["MZ"]["parameters"]["STRq"]
    ({'operator': 'A. Smith'}, 0.21650635094610965)
    """
    return _flat("line", points, tolerance, uncertainty, units, report_units, direction,
                 decision_reference, part, meta, digits, date)


def flatness(points, tolerance=None, uncertainty=None, units="mm", *, report_units=None,
             direction=None, decision_reference="MZ", part=None, meta=None, digits=None,
             date=None):
    """The flatness report of measured points: the ISO 12781-1 least-squares (LSPL) and
    minimum-zone (MZPL) reference planes, the zone checked by the solver-free verifier,
    FLTt/p/v/q and an optional ISO 14253-1 decision -- what ``tolerance plane`` prints.

    FLTt (ISO 12781-1:2011, 3.2.3) is the peak-to-valley deviation about the reference,
    the width of the slab that holds the points; the MZ's is the minimum zone, certified
    when the verifier proves it minimal for these points.  The decision is that of
    :func:`straightness` on FLTt.

    Parameters
    ----------
    points : array_like (n, 3), PointSet or path
    tolerance, uncertainty : number or decimal str, optional
        The FLTt limit ``T > 0`` and ``0 <= U < T`` in ``report_units``, exactly.
    units, report_units : {"mm", "um", "in"}
    direction : {"x", "y", "z"}, optional
        Also the zone with the deviations measured along that axis.
    decision_reference : {"MZ", "LS"}
    part, meta, digits, date
        As for :func:`tolerance.roundness`.

    Returns
    -------
    FlatReport

    Raises
    ------
    ValueError
        A bad option value; :class:`tolerance.InvalidInputError` for bad points.

    Examples
    --------
    Four corners of a unit square, two opposite ones 0.01 high (a twist), and the
    centre: the minimum zone is the slab between z = 0 and z = 0.01:

    >>> import tolerance
    >>> rep = tolerance.flatness([["0", "0", "0"], ["1", "0", "0.01"], ["0", "1", "0.01"],
    ...                           ["1", "1", "0"], ["0.5", "0.5", "0.004"]],
    ...                          tolerance="15", uncertainty="2", report_units="um")
    >>> rep["MZ"]["verdict"], rep.decision.result, rep.fmt_form(rep["MZ"]["flatness"])
    ('certified', 'conformance proved', '10.0')
    """
    return _flat("plane", points, tolerance, uncertainty, units, report_units, direction,
                 decision_reference, part, meta, digits, date)


def _points3(points):
    """A path is read with :func:`tolerance.read_points` (``dim=3``); a ``PointSet`` is
    used as it is (3 coordinates); any other value is validated by
    :func:`reference.validate_points` (``dim=3``)."""
    import reference

    if isinstance(points, (str, os.PathLike)):
        from .io import read_points

        return read_points(os.fspath(points), dim=3)
    if isinstance(points, reference.PointSet):
        if points.dim != 3:
            raise reference.InvalidInputError(
                f"points: must have shape (n, 3); got shape {points.values.shape}")
        return points
    return reference.validate_points(points, dim=3, name="points")


def _element(element, points, cells, tolerance, uncertainty, units, report_units,
             decision_reference, part, meta, digits, date, progress=None):
    import contextlib

    from .cli._element import element_evaluation

    bar = None if progress is None else (lambda name: contextlib.nullcontext(progress))
    _, report = element_evaluation(
        element, _points3(points), cells=cells, progress=bar, tolerance=tolerance,
        uncertainty=uncertainty, units=units, report_units=report_units,
        decision_reference=decision_reference, part=part, meta=meta, digits=digits,
        date=date)
    return report


_ELEMENT_PARAMETERS = """
    tolerance, uncertainty : number or decimal str, optional
        The limit ``T > 0`` of the form and the expanded uncertainty ``0 <= U < T``
        (k = 2) in ``report_units``, taken exactly.
    units : {"mm", "um", "in"}
        The unit of the points (a label; nothing is converted).
    report_units : {"mm", "um", "in"}, optional
        The unit of the form, ``tolerance`` and ``uncertainty`` (default ``units``;
        converted exactly).
    decision_reference : {"MZ", "LS", "MC", "MI"}
        Whose form is compared with the tolerance; only the MZ's is decided on a proved
        bracket, the others on the computed value (never proved).
    part, meta, digits, date
        As for :func:`tolerance.roundness`.
"""


def sphericity(points, tolerance=None, uncertainty=None, units="mm", *, report_units=None,
               decision_reference="MZ", part=None, meta=None, digits=None, date=None):
    """The sphericity report of measured points: the least-squares (LS, orthogonal
    distances, as NIST's reference fits), minimum zone (MZ), minimum circumscribed (MC)
    and maximum inscribed (MI) spheres of ISO 10360-6 / ISO 1101, the MZ, MC and MI
    certified by the solver-free verifier, with an optional ISO 14253-1 decision -- what
    ``tolerance sphere`` prints.

    The sphericity about a reference is ``r_outer - r_inner``, the peak-to-valley
    distance of the points from its centre; the MZ's is the least over all centres (two
    concentric spheres of least radial separation, ISO 1101 sphericity zone), certified
    when the verifier proves it minimal for these points (docs/spheres.md).  With
    ``tolerance=T`` (and ``uncertainty=U``): conformance proved when the proved bracket's
    upper end is ``<= T - U``, nonconformance proved when its lower end is ``> T + U``,
    otherwise not proved either way (ISO 14253-1:2017), decided exactly.

    Parameters
    ----------
    points : array_like (n, 3), PointSet or path
        At least 4 points not on one plane (numbers or decimal strings, taken exactly),
        a :class:`reference.PointSet`, or a path (every format of
        :func:`tolerance.read_points`, 3 columns).
    {parameters}
    Returns
    -------
    ElementReport
        With ``to_text()``, ``to_json()`` (the ``tolerance.sphere/1`` document of
        ``tolerance sphere --json``), ``to_html()`` and ``to_pdf()``.

    Raises
    ------
    ValueError
        A bad option value; :class:`tolerance.InvalidInputError` (a ``ValueError``) for
        bad points, with the message ``tolerance sphere`` prints.

    Examples
    --------
    The octahedron's vertices with one pole at 1.01: the MZ centre is (0, 0, -0.005),
    the poles 1.005 from it and the equator sqrt(1.000025), so the MZ sphericity is
    1.005 - sqrt(1.000025) = 0.00498750008:

    >>> import tolerance
    >>> rep = tolerance.sphericity([["1", "0", "0"], ["0", "1", "0"], ["-1", "0", "0"],
    ...                             ["0", "-1", "0"], ["0", "0", "1"], ["0", "0", "-1.01"]],
    ...                            tolerance="0.006", uncertainty="0.001")
    >>> mz = rep.to_json()["references"]["MZ"]
    >>> mz["verdict"], abs(mz["form"] - (1.005 - 1.000025 ** 0.5)) < 1e-15
    ('certified', True)
    >>> rep.decision.result, rep.fmt_form(mz["form"])
    ('conformance proved', '0.0050')
    """
    return _element("sphere", points, None, tolerance, uncertainty, units, report_units,
                    decision_reference, part, meta, digits, date)


def cylindricity(points, tolerance=None, uncertainty=None, units="mm", *, cells=400,
                 progress=None, report_units=None, decision_reference="MZ", part=None,
                 meta=None, digits=None, date=None):
    """The cylindricity report of measured points: the least-squares (LS), minimum zone
    (MZ: two coaxial cylinders of least radial separation), minimum circumscribed (MC,
    shafts) and maximum inscribed (MI, bores: the axis meets the convex hull) cylinders
    of ISO 12180-1:2011, each zone checked by the solver-free verifier, with an optional
    ISO 14253-1 decision -- what ``tolerance cylinder`` prints.

    The cylindricity about a reference axis is ``r_outer - r_inner``, the peak-to-valley
    distance of the points from it (ISO 12180-1:2011, 3.2.3 CYLt).  The MZ, MC and MI are
    not convex problems: each is a *proved bracket* ``[lower, upper]`` from a branch and
    bound over axis directions (``cells`` of them; docs/cylinders.md): the zone reported
    holds every point (its width is ``upper``) and no axis does better than ``lower``;
    verdict ``certified`` when the bracket closes to the verifier's slack, ``undecided``
    otherwise.  The decision (ISO 14253-1:2017) is taken on the MZ's proved bracket:
    conformance proved only if ``upper <= T - U``, nonconformance only if
    ``lower > T + U``.

    Parameters
    ----------
    points : array_like (n, 3), PointSet or path
        At least 5 points not on one plane or line.
    cells : int
        Cells of the branch and bound for each bracket, 1 to 1000 (the verifier's limit;
        default 400, as ``tolerance cylinder --cells``): more cells, a narrower bracket,
        a longer run.
    progress : callable, optional
        ``progress(cells, max_cells, lower, upper)``, called by each bracket's branch and
        bound (float values: for a progress display, not a proof).
    {parameters}
    Returns
    -------
    ElementReport
        With ``to_text()``, ``to_json()`` (``tolerance.cylinder/1``), ``to_html()`` and
        ``to_pdf()``.

    Raises
    ------
    ValueError
        A bad option value; :class:`tolerance.InvalidInputError` for bad points, with
        the message ``tolerance cylinder`` prints.

    Examples
    --------
    Three rings of four points on the unit cylinder about z, one pushed out by 0.01: the
    zone of radii 1 and 1.01 about z holds every point, so the MZ is at most 0.01 (the
    proved upper bound), and a tolerance of 0.02 is met whatever the lower bound:

    >>> import tolerance
    >>> ring = [["1", "0"], ["0", "1"], ["-1", "0"], ["0", "-1"]]
    >>> pts = [[x, y, z] for z in ("0", "1", "2") for x, y in ring]
    >>> pts[5] = ["0", "1.01", "1"]
    >>> rep = tolerance.cylindricity(pts, tolerance="0.02", cells=20)
    >>> lower, upper = rep.to_json()["references"]["MZ"]["bounds"]
    >>> 0 <= lower <= upper and abs(upper - 0.01) < 1e-12, rep.decision.result
    (True, 'conformance proved')
    """
    return _element("cylinder", points, cells, tolerance, uncertainty, units, report_units,
                    decision_reference, part, meta, digits, date, progress)


def conicity(points, tolerance=None, uncertainty=None, units="mm", *, cells=3,
             report_units=None, decision_reference="MZ", part=None, meta=None, digits=None,
             date=None):
    """The conicity report of measured points: the least-squares cone (LS, Gaussian,
    orthogonal distances; NIST's parametrisation, ISO 10360-6) and the minimum zone cone
    (MZ: two coaxial cones of one apex angle, least separation along the surface normal,
    ISO 1101 conicity), the zone checked by the solver-free verifier, with an optional
    ISO 14253-1 decision -- what ``tolerance cone`` prints.

    The conicity about a cone is the peak-to-valley orthogonal distance
    ``e = rho cos(alpha) - h sin(alpha)`` of the points from it (docs/cones.md).  The MZ
    is a proved bracket ``[lower, upper]``: the zone reported holds every point (its width
    is ``upper``), and the lower bound comes from ``cells`` direction cells (default 3, as
    ``tolerance cone``: the verified zone and a lower bound of 0, in about a second; 48 or
    more run the branch and bound).  The decision is taken on that bracket, as for
    :func:`cylindricity`.

    Parameters
    ----------
    points : array_like (n, 3), PointSet or path
        At least 6 points not on one plane or line.
    cells : int
        Direction cells of the MZ's lower bound, 1 to 1000.
    {parameters}
    Returns
    -------
    ElementReport
        With ``to_text()``, ``to_json()`` (``tolerance.cone/1``), ``to_html()`` and
        ``to_pdf()``.

    Raises
    ------
    ValueError
        A bad option value; :class:`tolerance.InvalidInputError` for bad points, with
        the message ``tolerance cone`` prints.

    Examples
    --------
    Three rings of four points on the cone ``r = 1 + z`` (apex angle 90 degrees), one
    pushed out radially by 0.01.  About the generating cone that point is 0.01 cos(45
    deg) = 0.0070711 off along the surface normal and the others on it, so the minimum
    zone is at most 0.0070711; the MZ's proved upper bound (the width of a zone that
    holds every point) is at most that:

    >>> import tolerance
    >>> pts = [[x, y, z] for z, r in (("0", "1"), ("1", "2"), ("2", "3"))
    ...        for x, y in ((r, "0"), ("0", r), ("-" + r, "0"), ("0", "-" + r))]
    >>> pts[5] = ["0", "2.01", "1"]
    >>> rep = tolerance.conicity(pts, tolerance="0.01")
    >>> doc = rep.to_json()["references"]
    >>> round(doc["LS"]["apex_angle_degrees"], 3), doc["MZ"]["verdict"]
    (90.0, 'undecided')
    >>> doc["MZ"]["bounds"][1] <= 0.01 * 0.5 ** 0.5, rep.decision.result
    (True, 'conformance proved')
    """
    return _element("cone", points, cells, tolerance, uncertainty, units, report_units,
                    decision_reference, part, meta, digits, date)


for _f in (sphericity, cylindricity, conicity):
    _f.__doc__ = _f.__doc__.replace("    {parameters}\n", _ELEMENT_PARAMETERS.lstrip("\n") + "\n")
del _f
