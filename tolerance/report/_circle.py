"""The roundness report model: the four ISO 12181 reference circles and the input's facts.

:func:`circle_report` gathers them into a frozen :class:`CircleReport`; the renderers
(:mod:`tolerance.report._json`, ``_text``, ``_html``) read only that object.
"""

from __future__ import annotations

import math
import operator
import platform
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from decimal import Decimal
from fractions import Fraction
from typing import Any

from reference import Verdict

from ._decision import DECISION_REFERENCES, Decision, decide, unit_factor, _unit
from ._meta import check_meta
from ._rounding import decimals_for_resolution, decimals_for_uncertainty, reading_resolution, \
    round_half_even

__all__ = ["CircleReport", "ReferenceEntry", "circle_report", "describe_input",
           "REFERENCES", "ISO_12181_1", "REPORT_SCHEMA", "looks_polar", "arc_degrees",
           "input_warnings", "WARNING_PREFIX", "SHORT_ARC_DEGREES", "COARSE_RESOLUTION"]

REPORT_SCHEMA = "tolerance.circle/1"

#: (name in the report, function of :mod:`reference`, what it is)
REFERENCES = (
    ("LSC", "least_squares_circle", "least-squares (Gaussian) circle"),
    ("MZC", "minimum_zone_circle", "minimum zone circles (thinnest annulus)"),
    ("MCC", "minimum_circumscribed_circle", "minimum circumscribed circle"),
    ("MIC", "maximum_inscribed_circle", "maximum inscribed circle (centre in the convex hull)"),
)

#: name -> (ISO 12181-1:2011 term, clause), as cited in :mod:`reference.solvers.circle`
ISO_12181_1 = {
    "LSC": ("LSCI", "3.3.1"),
    "MZC": ("MZCI", "3.3.2"),
    "MCC": ("MCCI", "3.3.3"),
    "MIC": ("MICI", "3.3.4"),
    "RONt": ("RONt", "3.2.2"),
}

_LSC_NOTE = ("LSC: no certificate (a least-squares fit is not a zone; the LSC is checked "
             "against NIST's Circle2d reference fits)")


@dataclass(frozen=True)
class ReferenceEntry:
    """One reference circle of a report.

    Attributes
    ----------
    name : str
        ``"LSC"``, ``"MZC"``, ``"MCC"`` or ``"MIC"``.
    method : str
        What it is (``"minimum zone circles (thinnest annulus)"``).
    result : CircleResult or None
        The solver's result (with its ``verification``); ``None`` when not evaluated.
    reason : str or None
        Why it was not evaluated (for instance a MIC refused on a short arc).

    Examples
    --------
    >>> import reference
    >>> from tolerance.report import ReferenceEntry
    >>> pts = [[1, 0], [0, 1], [-1, 0], [0, -1.5]]
    >>> e = ReferenceEntry("MCC", "minimum circumscribed circle",
    ...                    reference.minimum_circumscribed_circle(pts))
    >>> e.evaluated, e.verdict, e.iso
    (True, 'certified', 'ISO 12181-1:2011, 3.3.3 (MCCI)')
    >>> skipped = ReferenceEntry("MIC", "maximum inscribed circle", None, "arc too short")
    >>> skipped.evaluated, skipped.verification, skipped.verdict
    (False, None, None)
    """

    name: str
    method: str
    result: Any = None
    reason: str | None = None

    @property
    def evaluated(self) -> bool:
        """``True`` when there is a result (``False``: see :attr:`reason`).

        Examples
        --------
        >>> from tolerance.report import ReferenceEntry
        >>> ReferenceEntry("MIC", "maximum inscribed circle", None, "arc too short").evaluated
        False
        """
        return self.result is not None

    @property
    def verification(self):
        """The result's :class:`reference.Verification`, ``None`` if not evaluated or not
        certified by construction (LSC).

        Examples
        --------
        >>> import reference
        >>> from tolerance.report import ReferenceEntry
        >>> pts = [[1, 0], [0, 1], [-1, 0], [0, -1]]
        >>> lsc = ReferenceEntry("LSC", "least squares", reference.least_squares_circle(pts))
        >>> lsc.verification is None
        True
        """
        return None if self.result is None else getattr(self.result, "verification", None)

    @property
    def verdict(self) -> str | None:
        """The verdict's string value (``"certified"``, ...) or ``None`` without verification.

        Examples
        --------
        >>> import reference
        >>> from tolerance.report import ReferenceEntry
        >>> pts = [[1, 0], [0, 1], [-1, 0], [0, -1]]
        >>> ReferenceEntry("MZC", "minimum zone", reference.minimum_zone_circle(pts)).verdict
        'certified'
        """
        ver = self.verification
        return None if ver is None else ver.verdict.value

    @property
    def iso(self) -> str:
        """The ISO 12181-1:2011 clause and term of this reference (:data:`ISO_12181_1`).

        Examples
        --------
        >>> from tolerance.report import ReferenceEntry
        >>> ReferenceEntry("MZC", "minimum zone circles").iso
        'ISO 12181-1:2011, 3.3.2 (MZCI)'
        """
        term, clause = ISO_12181_1[self.name]
        return f"ISO 12181-1:2011, {clause} ({term})"


@dataclass(frozen=True)
class CircleReport:
    """Everything a roundness report shows, gathered by :func:`circle_report`.

    Attributes
    ----------
    references : tuple of ReferenceEntry
        LSC, MZC, MCC, MIC in that order (``report["MZC"]`` looks one up).
    source : str or None
        File name, ``"<stdin>"`` or ``"example:NAME"``.
    input_sha256 : str
        SHA-256 of the input bytes.
    n_points : int
    notes : tuple of str
        Notes about the input (a dropped column, a projection, a citation).
    points_sha256, format, exact_input, dropped_column, projection
        As in the ``tolerance.circle/1`` JSON (see :func:`describe_input`).
    resolution : str or None
        The input's reading resolution, the finest decimal place of readings
        (``"0.0001"``); ``None`` for binary input, floats written at full precision
        included (:func:`~tolerance.report._rounding.reading_resolution`).
    part : str or None
        Part or drawing identification (left blank for a hand entry when ``None``).
    date : str or None
        Date of the evaluation (left blank when ``None``: the report does not read the clock).
    library_version : str
    environment : tuple of (str, str)
        ``(("Python", "3.11.7"), ("numpy", ...), ("scipy", ...))``.
    units : str
        The input's unit (``"mm"``, ``"um"``, ``"in"``): every centre and radius, and the
        certificates, are in it.
    form_units : str
        The unit RONt is reported in (:attr:`units` unless chosen; exact conversion,
        :func:`tolerance.report.unit_factor`).
    decision : Decision or None
        The ISO 14253-1 decision on a RONt limit (``None`` without a tolerance).
    evaluation : RoundnessEvaluation or None
        The profile about the LSC centre, RONt/p/v/q unfiltered and filtered (ISO 16610-21
        Gaussian), the harmonics (:func:`tolerance.filters.evaluate_roundness`); ``None``:
        the report shows the reference circles only.
    meta : tuple of (str, str)
        Report metadata (part, drawing, operator, instrument, probe, temperature, customer,
        free keys), validated by :func:`tolerance.report.check_meta`, in the given order.
    digits : int or None
        Decimal places of every printed length (centres, radii, RONt and the parameters),
        overriding the rounding rule (``--digits``); ``None``: the rule.  The JSON keeps
        full precision either way.

    Examples
    --------
    Only the LSC of four points on the unit circle (centre ``(0, 0)``, radius 1, no
    verification): the rounding uncertainty is then ``u_float = 2**-52 * 1``, quoted as
    ``2.3e-16``, so lengths get 17 decimals (module docstring):

    >>> import reference
    >>> from tolerance.report import circle_report
    >>> pts = [[1, 0], [0, 1], [-1, 0], [0, -1]]
    >>> skip = ValueError("not evaluated in this example")
    >>> rep = circle_report({"LSC": reference.least_squares_circle(pts), "MZC": skip,
    ...                      "MCC": skip, "MIC": skip},
    ...                     source=None, input_sha256="0" * 64, n_points=4)
    >>> [e.name for e in rep.references], rep["MIC"].evaluated, rep["MIC"].reason
    (['LSC', 'MZC', 'MCC', 'MIC'], False, 'not evaluated in this example')
    >>> rep.uncertainty == 2.0 ** -52, rep.decimals
    (True, 17)
    """

    references: tuple[ReferenceEntry, ...]
    source: str | None
    input_sha256: str
    n_points: int
    notes: tuple[str, ...] = ()
    points_sha256: str | None = None
    format: str | None = None
    exact_input: str | None = None
    dropped_column: str | None = None
    projection: Mapping[str, Any] | None = field(default=None, hash=False)
    resolution: str | None = None
    part: str | None = None
    date: str | None = None
    library_version: str = ""
    environment: tuple[tuple[str, str], ...] = ()
    units: str = "mm"
    form_units: str = "mm"
    decision: Decision | None = None
    evaluation: Any = field(default=None, hash=False, compare=False)
    meta: tuple[tuple[str, str], ...] = ()
    digits: int | None = None

    def to_text(self) -> str:
        """:func:`tolerance.report.to_text` of this report (what ``tolerance circle``
        prints).

        Examples
        --------
        >>> import tolerance
        >>> rep = tolerance.roundness([[1, 0], [0, 1], [-1, 0], [0, -1]])
        >>> rep.to_text().startswith("circle: 4 points")
        True
        """
        from ._text import to_text

        return to_text(self)

    def to_json(self) -> dict:
        """:func:`tolerance.report.to_json` of this report (the ``tolerance.circle/1``
        document, full precision).

        Examples
        --------
        >>> import tolerance
        >>> tolerance.roundness([[1, 0], [0, 1], [-1, 0], [0, -1]]).to_json()["schema"]
        'tolerance.circle/1'
        """
        from ._json import to_json

        return to_json(self)

    def to_html(self) -> str:
        """:func:`tolerance.report.to_html` of this report (one printable page).

        Examples
        --------
        >>> import tolerance
        >>> tolerance.roundness([[1, 0], [0, 1], [-1, 0], [0, -1]]).to_html()[:15]
        '<!DOCTYPE html>'
        """
        from ._html import to_html

        return to_html(self)

    def to_pdf(self) -> bytes:
        """:func:`tolerance.report.to_pdf` of this report (needs matplotlib).

        Examples
        --------
        >>> import tolerance
        >>> tolerance.roundness([[1, 0], [0, 1], [-1, 0], [0, -1.01]]).to_pdf()[:5]
        b'%PDF-'
        """
        from ._pdf import to_pdf

        return to_pdf(self)

    @property
    def warnings(self) -> tuple[str, ...]:
        """The warnings about the input (:func:`input_warnings`): the notes that start
        with :data:`WARNING_PREFIX`, without it.  Every rendering shows them before the
        results; the JSON keeps them in ``notes``.

        Examples
        --------
        >>> import tolerance
        >>> rep = tolerance.roundness([["1.0", "0"], ["0", "1.0"], ["-1.0", "0"],
        ...                            ["0", "-1.1"]])
        >>> [w.split(",")[0] for w in rep.warnings]
        ['the resolution of the data']
        """
        n = len(WARNING_PREFIX)
        return tuple(x[n:] for x in self.notes if x.startswith(WARNING_PREFIX))

    def __getitem__(self, name: str) -> ReferenceEntry:
        """The entry named ``name`` (``"LSC"``, ``"MZC"``, ``"MCC"``, ``"MIC"``)."""
        for entry in self.references:
            if entry.name == name:
                return entry
        raise KeyError(name)

    @property
    def uncertainty(self) -> float:
        """``u = max(u_verifier, u_float)`` of the rounding rule (module docstring).

        ``u_verifier`` is the largest proved bracket ``upper_bound - lower_bound`` or
        ``slack``; ``u_float = 2**-52`` times the largest centre coordinate or radius.

        Examples
        --------
        Four points on the unit circle: every verified bracket is tiny, and the largest
        magnitude reported is the radius 1, so ``u >= 2**-52``:

        >>> import reference
        >>> from tolerance.report import REFERENCES, circle_report
        >>> pts = reference.validate_points([[1, 0], [0, 1], [-1, 0], [0, -1]])
        >>> res = {name: getattr(reference, func)(pts) for name, func, _ in REFERENCES}
        >>> u = circle_report(res, source=None, input_sha256="0" * 64, n_points=4).uncertainty
        >>> 2.0 ** -52 <= u < 1e-9
        True
        """
        u_ver = 0.0
        scale = 0.0
        for e in self.references:
            if not e.evaluated:
                continue
            res = e.result
            scale = max([scale, abs(float(res.radius)), abs(float(res.r_outer))]
                        + [abs(float(c)) for c in res.center])
            ver = e.verification
            if ver is None:
                continue
            lo, hi, slack = ver.lower_bound, ver.upper_bound, ver.slack
            if lo is not None and hi is not None and math.isfinite(hi - lo):
                u_ver = max(u_ver, float(hi) - float(lo))
            if slack is not None and math.isfinite(slack):
                u_ver = max(u_ver, float(slack))
        return max(u_ver, 2.0 ** -52 * scale)

    @property
    def decimals(self) -> int:
        """Decimal places of every length in the text, HTML and PDF renderings.

        Decimal input (:attr:`resolution` known): the resolution's place
        (:func:`decimals_for_resolution`; a reading says nothing below its resolution,
        GUM JCGM 100:2008, F.2.2.1), or fewer when the proved numerical uncertainty is
        coarser.  Binary input: :func:`decimals_for_uncertainty` of :attr:`uncertainty`
        (6 if that is 0).  ``digits`` overrides both.

        Examples
        --------
        >>> import reference
        >>> from tolerance.report import REFERENCES, circle_report, decimals_for_uncertainty
        >>> pts = reference.validate_points([[1, 0], [0, 1], [-1, 0], [0, -1]])
        >>> res = {name: getattr(reference, func)(pts) for name, func, _ in REFERENCES}
        >>> rep = circle_report(res, source=None, input_sha256="0" * 64, n_points=4)
        >>> rep.decimals == decimals_for_uncertainty(rep.uncertainty)
        True

        ``digits`` overrides the rule:

        >>> circle_report(res, source=None, input_sha256="0" * 64, n_points=4,
        ...               digits=3).decimals
        3
        """
        if self.digits is not None:
            return self.digits
        u = self.uncertainty
        by_u = decimals_for_uncertainty(u) if u > 0 else None
        if self.resolution is not None:
            by_res = decimals_for_resolution(self.resolution)
            return by_res if by_u is None else min(by_res, by_u)
        return 6 if by_u is None else by_u

    @property
    def rounding_basis(self) -> str:
        """What sets :attr:`decimals`: ``"digits"`` (asked for), ``"resolution"`` (the
        input's reading resolution), ``"numerical"`` (the proved numerical uncertainty:
        binary input, or an uncertainty coarser than the resolution).

        Examples
        --------
        >>> import tolerance
        >>> tolerance.roundness([["1", "0"], ["0", "1"], ["-1", "0"],
        ...                      ["0", "-1.01"]]).rounding_basis
        'resolution'
        >>> tolerance.roundness([[1, 0], [0, 1], [-1, 0], [0, -1.01]]).rounding_basis
        'numerical'
        """
        if self.digits is not None:
            return "digits"
        if self.resolution is not None:
            u = self.uncertainty
            if not u > 0 or decimals_for_resolution(self.resolution) <= \
                    decimals_for_uncertainty(u):
                return "resolution"
        return "numerical"

    @property
    def form_factor(self) -> Fraction:
        """The exact factor from :attr:`units` to :attr:`form_units` (1 when equal)."""
        return unit_factor(self.units, self.form_units)

    @property
    def measurement_uncertainty(self) -> Fraction | None:
        """The decision's expanded uncertainty ``U`` (k = 2, in :attr:`form_units`, exact)
        when it was given and is positive, else ``None``.

        Examples
        --------
        >>> import reference
        >>> from tolerance.report import REFERENCES, circle_report
        >>> pts = reference.validate_points([[1, 0], [0, 1], [-1, 0], [0, -1.01]])
        >>> res = {name: getattr(reference, func)(pts) for name, func, _ in REFERENCES}
        >>> rep = circle_report(res, source=None, input_sha256="0" * 64, n_points=4,
        ...                     tolerance="0.02", uncertainty="0.0015")
        >>> rep.measurement_uncertainty, rep.form_decimals, rep.fmt_form(rep["MZC"].result.ront)
        (Fraction(3, 2000), 4, '0.0050')
        """
        d = self.decision
        if d is None or not d.uncertainty_given or d.uncertainty is None or \
                not d.uncertainty > 0:
            return None
        return Fraction(d.uncertainty)

    @property
    def form_decimals(self) -> int:
        """Decimal places of RONt (and the parameters) in :attr:`form_units`: with an
        expanded measurement uncertainty ``U``, the second significant digit of ``U`` (or
        of ``u * form_factor`` when larger; GUM 7.2.6: the value to the decimal place of
        its uncertainty's second significant digit); otherwise the rule of
        :attr:`decimals` with the resolution and ``u`` converted exactly
        (``* form_factor``).

        Examples
        --------
        >>> import reference
        >>> from tolerance.report import REFERENCES, circle_report
        >>> pts = reference.validate_points([[1, 0], [0, 1], [-1, 0], [0, -1]])
        >>> res = {name: getattr(reference, func)(pts) for name, func, _ in REFERENCES}
        >>> rep = circle_report(res, source=None, input_sha256="0" * 64, n_points=4,
        ...                     units="mm", form_units="um")
        >>> rep.form_decimals == rep.decimals - 3
        True
        """
        if self.digits is not None:
            return self.digits
        u = self.uncertainty
        big_u = self.measurement_uncertainty
        if big_u is not None:
            return decimals_for_uncertainty(max(big_u, Fraction(u) * self.form_factor))
        by_u = decimals_for_uncertainty(Fraction(u) * self.form_factor) if u > 0 else None
        if self.resolution is not None:
            by_res = decimals_for_resolution(self.resolution, self.form_factor)
            return by_res if by_u is None else min(by_res, by_u)
        return self.decimals if by_u is None else by_u

    def fmt_form(self, x) -> str:
        """A form value ``x`` (in :attr:`units`) in :attr:`form_units`, converted exactly
        and rounded once to :attr:`form_decimals` places (``"-"`` for None / non-finite).

        Examples
        --------
        >>> import reference
        >>> from tolerance.report import circle_report
        >>> pts = [[1, 0], [0, 1], [-1, 0], [0, -1]]
        >>> skip = ValueError("not evaluated")
        >>> rep = circle_report({"LSC": reference.least_squares_circle(pts), "MZC": skip,
        ...                      "MCC": skip, "MIC": skip}, source=None,
        ...                     input_sha256="0" * 64, n_points=4, units="in",
        ...                     form_units="mm")
        >>> rep.form_decimals, rep.fmt_form(0.001)  # u = 2**-52 in = 5.7e-15 mm; 0.0254 mm
        (16, '0.0254000000000000')
        """
        if x is None or not math.isfinite(float(x)):
            return "-"
        return round_half_even(Fraction(float(x)) * self.form_factor, self.form_decimals)

    def center_xyz(self, center) -> tuple[float, float, float] | None:
        """An in-plane centre ``(s, t)`` in the input's 3-D coordinates,
        ``origin + s u + t v`` (``None`` when the points were not projected).

        Examples
        --------
        >>> import io
        >>> from tolerance import read_points
        >>> import reference
        >>> from tolerance.report import REFERENCES, circle_report, describe_input

        Six points of the circle about ``(1, 1, 1)`` on the plane ``x + y + z = 3``:

        >>> ps = read_points(io.StringIO("2 1 0\\n2 0 1\\n1 2 0\\n0 2 1\\n1 0 2\\n0 1 2\\n"),
        ...                  dim=2)
        >>> res = {n: getattr(reference, f)(ps) for n, f, _ in REFERENCES}
        >>> rep = circle_report(res, **describe_input(ps))
        >>> [round(c, 9) + 0.0 for c in rep.center_xyz(res["MCC"].center)]
        [1.0, 1.0, 1.0]
        """
        p = self.projection
        if p is None:
            return None
        s, t = float(center[0]), float(center[1])
        return tuple(float(o + s * a + t * b) for o, a, b in zip(p["origin"], p["u"], p["v"]))

    def fmt(self, x) -> str:
        """``x`` rounded by the report's rule (``"-"`` for None / non-finite).

        Parameters
        ----------
        x : float or None
            A length (centre coordinate, radius, RONt).

        Returns
        -------
        str
            :func:`round_half_even` of ``x`` to :attr:`decimals` places, or ``"-"``.

        Examples
        --------
        With 17 decimals (see the class example), ``1/3`` (exactly
        ``0.333333333333333314829...`` in binary) is printed as ``0.33333333333333331``:

        >>> import reference
        >>> from tolerance.report import circle_report
        >>> pts = [[1, 0], [0, 1], [-1, 0], [0, -1]]
        >>> skip = ValueError("not evaluated")
        >>> rep = circle_report({"LSC": reference.least_squares_circle(pts), "MZC": skip,
        ...                      "MCC": skip, "MIC": skip},
        ...                     source=None, input_sha256="0" * 64, n_points=4)
        >>> rep.fmt(1 / 3), rep.fmt(None), rep.fmt(float("nan"))
        ('0.33333333333333331', '-', '-')
        """
        if x is None or not math.isfinite(float(x)):
            return "-"
        return round_half_even(float(x), self.decimals)


def _environment() -> tuple[tuple[str, str], ...]:
    import numpy
    import scipy

    return (("Python", platform.python_version()), ("numpy", numpy.__version__),
            ("scipy", scipy.__version__))


def describe_input(points) -> dict[str, Any]:
    """The keyword arguments of :func:`circle_report` that describe ``points``.

    ``points`` is a :class:`reference.PointSet` (a :class:`tolerance.LoadedPoints` from
    :func:`tolerance.read_points` carries the file's name, hash, format and notes).

    Parameters
    ----------
    points : PointSet
        The points the results were computed from.

    Returns
    -------
    dict
        ``source``, ``input_sha256`` (the file's bytes, else :meth:`PointSet.sha256`),
        ``n_points``, ``notes``, ``points_sha256``, ``format``, ``exact_input``,
        ``dropped_column``, ``projection`` and ``resolution`` (the finest decimal place
        of readings, ``None`` for binary floats and for floats written at full precision:
        :func:`~tolerance.report._rounding.reading_resolution`).

    Examples
    --------
    >>> import reference
    >>> facts = describe_input(reference.validate_points([[1, 0], [0, 1], [-1, 0]]))
    >>> facts["n_points"], facts["exact_input"], facts["source"]
    (3, 'binary floats', None)
    >>> facts = describe_input(reference.validate_points([["1.25", "0"], ["0", "1.5"],
    ...                                                   ["-1", "0.001"]]))
    >>> facts["exact_input"], facts["resolution"]
    ('decimal text', '0.001')
    """
    proj = getattr(points, "projection", None)
    return {
        "source": getattr(points, "source", None),
        "input_sha256": getattr(points, "input_sha256", "") or points.sha256(),
        "n_points": int(points.n),
        "notes": tuple(getattr(points, "notes", ())),
        "points_sha256": points.sha256(),
        "format": getattr(points, "format", None),
        "exact_input": "decimal text" if points.text is not None else "binary floats",
        "dropped_column": getattr(points, "dropped_column", None),
        "projection": proj.to_dict() if proj is not None else None,
        "resolution": _resolution(points.text),
    }


def _resolution(text) -> str | None:
    """The input's reading resolution (:func:`~tolerance.report._rounding.reading_resolution`:
    the finest decimal place of readings; ``None`` for floats written at full precision)."""
    return reading_resolution(text)


def circle_report(results: Mapping[str, Any], *, points=None, source: str | None = None,
                  input_sha256: str | None = None, n_points: int | None = None,
                  notes: Sequence[str] | None = None, points_sha256: str | None = None,
                  format: str | None = None, exact_input: str | None = None,
                  dropped_column: str | None = None,
                  projection: Mapping[str, Any] | None = None,
                  resolution: str | None = None, part: str | None = None,
                  date: str | None = None,
                  environment: Sequence[tuple[str, str]] | None = None,
                  units: str = "mm", form_units: str | None = None, tolerance=None,
                  uncertainty=None, decision_reference: str = "MZC",
                  evaluation=None, meta=None, digits: int | None = None) -> CircleReport:
    """Gather the four reference circles and the input's facts into a :class:`CircleReport`.

    A pure function: no solver, no verifier, no I/O, no clock.

    Parameters
    ----------
    results : mapping
        ``{"LSC": CircleResult, "MZC": ..., "MCC": ..., "MIC": ...}``; a value may be an
        exception (a MIC refused on a short arc), reported as *not evaluated* with its
        message.  Each result's ``verification`` is reported as it is.
    points : PointSet, optional
        The points the results were computed from: every fact below that is not given is
        taken from :func:`describe_input` of them (the hashes are computed, not typed).
    source, input_sha256, n_points, notes
        Where the points came from, the SHA-256 of the input bytes, how many, notes
        (``input_sha256`` and ``n_points`` are required without ``points``).
    points_sha256, format, exact_input, dropped_column, projection, resolution
        Further facts about the input: :func:`describe_input` gives them all.
    part, date : str, optional
        Printed in the HTML header; left as blank lines to fill in by hand when ``None``.
    environment : sequence of (name, version), optional
        Software versions for the provenance section; default: this Python, numpy, scipy.
    units : {"mm", "um", "in"}
        The unit of the points (a label: nothing is converted; default ``"mm"``).
    form_units : {"mm", "um", "in"}, optional
        The unit RONt, the tolerance and the uncertainty are reported in (default
        ``units``); centres and radii stay in ``units``.
    tolerance, uncertainty : number or decimal str, optional
        The RONt limit ``T > 0`` and the expanded uncertainty ``0 <= U < T`` (k = 2), in
        ``form_units``, taken exactly: with ``tolerance`` the report carries the ISO 14253-1
        :class:`Decision` (:func:`tolerance.report.decide`); ``uncertainty``
        without ``tolerance`` is a ``ValueError``.
    decision_reference : {"MZC", "LSC", "MCC", "MIC"}
        Whose RONt is compared (default MZC, the ISO 12181 default association).
    evaluation : RoundnessEvaluation, optional
        From :func:`tolerance.filters.evaluate_roundness` on the same points and
        ``results``: the parameters, the filtered profile, the harmonics and the polar plot
        of the renderings.
    meta : mapping or iterable of (key, value), optional
        Report metadata (:func:`tolerance.report.check_meta`: printable values, bounded
        lengths; a bad entry is a ``ValueError``); a ``part`` entry is also the header's
        part when ``part`` is not given (both given and different: ``ValueError``).
    digits : int, optional
        Decimal places of the printed lengths, ``0 <= digits <= 30``, instead of the
        rounding rule (:attr:`CircleReport.decimals`); the JSON keeps full precision.

    Returns
    -------
    CircleReport

    Examples
    --------
    >>> import reference
    >>> pts = reference.validate_points([[1, 0], [0, 1], [-1, 0], [0, -1]])
    >>> res = {name: getattr(reference, func)(pts) for name, func, _ in REFERENCES}
    >>> rep = circle_report(res, source="c.csv", input_sha256="0" * 64, n_points=4)
    >>> rep["MZC"].verdict, rep.fmt(rep["MCC"].result.radius)  # doctest: +ELLIPSIS
    ('certified', '1.0000000000...')
    >>> rep.uncertainty < 1e-10 and rep.decimals == decimals_for_uncertainty(rep.uncertainty)
    True

    With ``points`` the hashes and counts come from the points themselves:

    >>> rep = circle_report(res, points=pts, meta={"operator": "A. Smith"}, digits=4)
    >>> rep.input_sha256 == pts.sha256(), rep.n_points, rep.meta, rep.fmt(1 / 3)
    (True, 4, (('operator', 'A. Smith'),), '0.3333')
    """
    from .. import __version__

    given = {"source": source, "input_sha256": input_sha256, "n_points": n_points,
             "notes": notes, "points_sha256": points_sha256, "format": format,
             "exact_input": exact_input, "dropped_column": dropped_column,
             "projection": projection, "resolution": resolution}
    if points is not None:
        for key, value in describe_input(points).items():
            if given[key] is None:
                given[key] = value
    elif input_sha256 is None or n_points is None:
        raise TypeError("circle_report needs points=, or input_sha256= and n_points=")
    source, input_sha256, n_points = given["source"], given["input_sha256"], given["n_points"]
    notes, points_sha256, format = given["notes"] or (), given["points_sha256"], given["format"]
    exact_input, dropped_column = given["exact_input"], given["dropped_column"]
    projection, resolution = given["projection"], given["resolution"]
    meta = check_meta(meta)
    meta_part = dict(meta).get("part")
    if part is not None and meta_part is not None and str(part) != meta_part:
        raise ValueError(f"part {part!r} and meta part {meta_part!r} differ: give one")
    part = meta_part if part is None else part
    if digits is not None:
        try:
            ok = not isinstance(digits, bool) and 0 <= operator.index(digits) <= 30
        except TypeError:
            ok = False
        if not ok:
            raise ValueError(f"digits must be an integer from 0 to 30; got {digits!r}")
        digits = operator.index(digits)

    missing = [name for name, _, _ in REFERENCES if name not in results]
    if missing:
        raise KeyError(f"results lack the reference(s) {', '.join(missing)}")
    _unit(units, "units")
    form_units = units if form_units is None else form_units
    _unit(form_units, "form_units")
    if decision_reference not in DECISION_REFERENCES:
        raise ValueError(f"decision_reference must be one of {', '.join(DECISION_REFERENCES)}; "
                         f"got {decision_reference!r}")
    if uncertainty is not None and tolerance is None:
        raise ValueError("an uncertainty needs a tolerance: the decision compares RONt "
                         "with T - U and T + U")
    entries = []
    for name, _, label in REFERENCES:
        res = results[name]
        if isinstance(res, BaseException):
            entries.append(ReferenceEntry(name, label, None, str(res)))
        else:
            entries.append(ReferenceEntry(name, label, res))
    if points is not None:
        notes = tuple(WARNING_PREFIX + w for w in
                      input_warnings(points, results, resolution, units)) + tuple(notes)
    decision = None
    if tolerance is not None:
        entry = next(e for e in entries if e.name == decision_reference)
        decision = decide(entry, tolerance, uncertainty, units=units, form_units=form_units)
    return CircleReport(
        references=tuple(entries), source=source, input_sha256=str(input_sha256),
        n_points=int(n_points), notes=tuple(str(n) for n in notes),
        points_sha256=points_sha256, format=format, exact_input=exact_input,
        dropped_column=dropped_column,
        projection=dict(projection) if projection is not None else None,
        resolution=resolution, part=part, date=date, library_version=__version__,
        environment=tuple((str(a), str(b)) for a, b in
                          (environment if environment is not None else _environment())),
        units=units, form_units=form_units, decision=decision, evaluation=evaluation,
        meta=meta, digits=digits)


# ------------------------------------------------------------------ guards against misuse

#: prefix of a note that is a warning about the input (:attr:`CircleReport.warnings`)
WARNING_PREFIX = "warning: "
#: fewest points for the polar-file check (fewer are too few to tell)
_POLAR_MIN_POINTS = 8
#: the second column's spread (max - min) at most this fraction of its smallest value
_POLAR_R_SPREAD = 0.1
#: an arc about the LSC centre shorter than this (degrees) is warned about
SHORT_ARC_DEGREES = 180.0
#: the resolution is called coarse when more than this fraction of RONt
COARSE_RESOLUTION = Fraction(1, 10)


def looks_polar(values) -> str | None:
    """``"rad"`` or ``"deg"`` when two columns look like polar ``(theta, r)`` data, else
    ``None``.

    The test (docs/cli.md, "Polar files"): at least 8 points; the first column strictly
    increasing from ``>= 0``, ending at most at ``2 pi`` (radians) or at most at 360
    (degrees), and covering at least half a turn; the second column positive with
    ``max - min <= 0.1 min`` (a radius with its small deviations).  Read as ``x, y`` such
    data are a nearly straight short stroke, and the "roundness" is meaningless.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.linspace(0, 350, 36)
    >>> looks_polar(np.c_[t, 20 + 0.01 * np.cos(3 * np.radians(t))])
    'deg'
    >>> looks_polar(np.c_[np.cos(np.radians(t)), np.sin(np.radians(t))]) is None
    True
    """
    import numpy as np

    v = np.asarray(values, dtype=float)
    if v.ndim != 2 or v.shape[1] != 2 or v.shape[0] < _POLAR_MIN_POINTS:
        return None
    theta, r = v[:, 0], v[:, 1]
    if not (np.all(np.diff(theta) > 0) and theta[0] >= 0 and r.min() > 0
            and r.max() - r.min() <= _POLAR_R_SPREAD * r.min()):
        return None
    span = theta[-1] - theta[0]
    if theta[-1] <= 2 * np.pi and span >= np.pi:
        return "rad"
    if theta[-1] <= 360 and span >= 180:
        return "deg"
    return None


def arc_degrees(values, center) -> float:
    """The arc the points cover about ``center``, in degrees: 360 minus the largest
    angular gap between neighbours (ordered by angle).

    Examples
    --------
    >>> import numpy as np
    >>> t = np.radians([0, 10, 20, 30, 40, 50, 60, 70, 80, 90])
    >>> round(arc_degrees(np.c_[np.cos(t), np.sin(t)], (0, 0)), 9)
    90.0
    """
    import numpy as np

    v = np.asarray(values, dtype=float)
    ang = np.sort(np.arctan2(v[:, 1] - float(center[1]), v[:, 0] - float(center[0])))
    if ang.size < 2:
        return 0.0
    gaps = np.diff(np.r_[ang, ang[0] + 2 * np.pi])
    return float(np.degrees(2 * np.pi - gaps.max()))


def input_warnings(points, results: Mapping[str, Any], resolution: str | None,
                   units: str = "mm") -> tuple[str, ...]:
    """The warnings a roundness report carries about its input (each without the
    :data:`WARNING_PREFIX`).

    * polar columns (:func:`looks_polar`) evaluated as ``x, y`` anyway;
    * a short arc: the points cover less than :data:`SHORT_ARC_DEGREES` about the LSC
      centre (:func:`arc_degrees`);
    * a coarse resolution: the input's resolution is more than
      :data:`COARSE_RESOLUTION` of the MZC RONt (the LSC's when there is no MZC), so the
      value is limited by the resolution of the data.

    None of them changes a certificate (it is about the points as given); they say when
    the number is not the roundness the reader may think it is.

    Parameters
    ----------
    points : PointSet or array_like, shape (n, 2)
    results : mapping
        The reference results of :func:`circle_report` (exceptions are skipped).
    resolution : str or None
        The input's resolution (:func:`describe_input`).
    units : str
        The input's unit, for the messages.

    Returns
    -------
    tuple of str

    Examples
    --------
    >>> import reference
    >>> pts = reference.validate_points([["1.0", "0"], ["0", "1.0"], ["-1.0", "0"],
    ...                                  ["0", "-1.1"]])
    >>> res = {"LSC": reference.least_squares_circle(pts),
    ...        "MZC": reference.minimum_zone_circle(pts)}
    >>> input_warnings(pts, res, "0.1")  # doctest: +ELLIPSIS
    ('the resolution of the data, 0.1 mm, is more than a tenth of RONt ...',)
    """
    values = getattr(points, "values", points)
    out = []
    kind = looks_polar(values)
    if kind is not None:
        out.append("the columns look like polar coordinates (theta in "
                   f"{'radians' if kind == 'rad' else 'degrees'}, r nearly constant) but "
                   "were evaluated as x, y as asked (--xy / xy=True): if they are polar, "
                   "the roundness below is meaningless (the certificates still hold for the "
                   "points as read)")
    lsc = results.get("LSC")
    if lsc is not None and not isinstance(lsc, BaseException):
        arc = arc_degrees(values, lsc.center)
        if arc < SHORT_ARC_DEGREES:
            shown = (f"{arc:.2g}" if arc < 1 else
                     f"{min(round(arc, 1), SHORT_ARC_DEGREES - 0.1):g}")
            out.append(f"short arc: the points cover {shown} degrees about the LSC centre "
                       f"(less than {SHORT_ARC_DEGREES:.0f}): the centre and radius are "
                       "poorly determined and RONt is the form of this arc, not of the whole "
                       "circle (the certificates hold for these points)")
    if resolution is not None:
        name, form = None, None
        for ref in ("MZC", "LSC"):
            r = results.get(ref)
            if r is not None and not isinstance(r, BaseException) and \
                    math.isfinite(float(r.ront)):
                name, form = ref, Fraction(float(r.ront))
                break
        res = Fraction(resolution)
        if form is not None and res > COARSE_RESOLUTION * form:
            out.append(f"the resolution of the data, {resolution} {units}, is more than a "
                       f"tenth of RONt ({name} {float(form):.3g} {units}): the value is "
                       "limited by the resolution of the data (each coordinate is known to "
                       f"+/- {Decimal(resolution) / 2} {units} at best), not only by the "
                       "form of the part")
    return tuple(out)


# ------------------------------------------------- views shared by the text and HTML renderings

def _ints(seq) -> list[int]:
    return [int(i) for i in (seq or ())]


def _rows(report: CircleReport) -> list[tuple[str, tuple[str, ...], str, str, str]]:
    """(ref, centre coordinates, radius, RONt, verdict) with the report's rounding; the
    centre in the input's coordinates (x, y, z for points projected onto a plane)."""
    f = report.fmt
    rows = []
    for e in report.references:
        if not e.evaluated:
            rows.append((e.name, ("-",) * (2 if report.projection is None else 3), "-", "-",
                         "not evaluated"))
            continue
        r = e.result
        radius = (f"{f(r.r_inner)} / {f(r.r_outer)}" if e.name == "MZC" else f(r.radius))
        xyz = report.center_xyz(r.center)
        centre = tuple(f(c) for c in (xyz if xyz is not None else r.center))
        rows.append((e.name, centre, radius, report.fmt_form(r.ront), e.verdict or "n/a"))
    return rows


def _contacts(report: CircleReport) -> list[tuple[str, str, list[int]]]:
    """(reference, which circle, 0-based indices) of every contact set."""
    out = []
    for e in report.references:
        if not e.evaluated or e.name == "LSC":
            continue
        if e.name == "MZC":
            out.append(("MZC", "outer", _ints(e.result.contacts_outer)))
            out.append(("MZC", "inner", _ints(e.result.contacts_inner)))
        else:
            out.append((e.name, "outer" if e.name == "MCC" else "inner",
                        _ints(e.result.contacts)))
    return out


def _all_notes(report: CircleReport) -> list[str]:
    """The notes of every rendering (the warnings are shown apart, before the results)."""
    notes = [n for n in report.notes if not n.startswith(WARNING_PREFIX)]
    for e in report.references:
        if not e.evaluated:
            notes.append(f"{e.name} not evaluated: {e.reason}")
        elif e.verdict is None:
            notes.append(_LSC_NOTE if e.name == "LSC" else f"{e.name}: no certificate")
        elif e.verdict != Verdict.CERTIFIED.value:
            notes.append(f"{e.name} {e.verdict}: {e.verification.reason}")
        if e.evaluated:
            notes.extend(f"{e.name}: {c}" for c in getattr(e.result, "caveats", ()))
    return notes
