"""The Python entry points of the form reports: :func:`roundness`.

One code path with the command line: :func:`roundness` reads or validates the points and
calls :func:`tolerance.cli._circle.roundness_report`, which ``tolerance circle`` and
``tolerance batch`` call too.
"""

from __future__ import annotations

import os

__all__ = ["roundness"]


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
    return reference.validate_points(points, dim=2, name="points")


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
    points : array_like (n, 2), PointSet or path
        The points: an array or nested sequence (numbers or decimal strings, taken
        exactly), a :class:`reference.PointSet` / :class:`tolerance.LoadedPoints`, or a
        path to a points file (every format of :func:`tolerance.read_points`).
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
