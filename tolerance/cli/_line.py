"""``tolerance line``: straightness of measured points (LS and MZ reference lines).

The report (:class:`tolerance.report._flat_report.FlatReport`, around the document of
:func:`tolerance.report.form_report`) is a pure function of the points and the results; the
text table, ``--json``, ``--html`` and ``--pdf`` are its renderings.  The ``plane``
subcommand (:mod:`tolerance.cli._plane`) shares this machinery, and
:func:`tolerance.straightness` / :func:`tolerance.flatness` call :func:`flat_evaluation`.
"""

from __future__ import annotations

import argparse
import json
import sys
from decimal import Decimal
from fractions import Fraction

import numpy as np

import reference
from reference import InvalidInputError, PointSet, Verdict

from ._args import add_force_argument, check_force, decimal_text
from ._main import EXIT_NOT_CERTIFIED, EXIT_OK, EXIT_OUT_OF_TOLERANCE
from ..io import Outputs, UsageError, read_points
from ..report import certificates_document, check_meta
from ..report._decision import CONFORMANCE_PROVED, NONCONFORMANCE_PROVED, UNITS, \
    check_limits, unit_factor
from ..report._flat_report import FLAT_DECISION_REFERENCES, FlatReport, flat_report

__all__ = ["register", "evaluate_line", "LINE_SCHEMA", "flat_evaluation", "exit_status",
           "load_line_points", "drop_constant_column", "check_report_values"]

LINE_SCHEMA = "tolerance.line/1"

_HELP = """\
Evaluate the straightness of measured points: the least-squares (LS, orthogonal) and
minimum zone (MZ, the thinnest strip, perpendicular widths) reference lines of ISO 12780,
each with its straightness (peak-to-valley width of the zone), and the verdict of the
solver-free verifier on the MZ certificate.  --direction y adds the minimum zone with the
deviations measured along y (heights y over x, an LP certified by its dual multipliers).

input formats: CSV (',' or ';', optional header row), whitespace-separated text, .npy,
NIST .ds.  2 columns: x y.  3 columns: a constant column is dropped (a line in a
coordinate plane); otherwise the points are a spatial line: the MZ entry is then a cylinder
holding every point with a certified bracket [lower, upper] on the minimum-zone
straightness (verdict 'undecided' unless the bounds meet; the exact optimum is not solved).

REPORT_HELP
exit codes: 0 every certificate certified (a 3-D bracket left undecided is reported, not
counted) and no nonconformance proved; 2 usage error; 3 invalid input (also an output file
that exists, without --force); 4 a reference is not certified (the report is
still printed and the certificates written; outranks 5); 5 out of tolerance:
nonconformance proved (with --strict also a result not proved either way).
"""

#: the report options' help, shared by ``line`` and ``plane`` (PARAM: STRt or FLTt)
REPORT_HELP = """\
report: --units names the input's unit (a label, never converted); --report-units gives
PARAM/p/v/q, --tolerance and --uncertainty in another unit (converted exactly: 1 in = 25.4
mm, 1 mm = 1000 um).  --tolerance T [--uncertainty U] adds the ISO 14253-1:2017 decision on
the PARAM of --decision-reference (MZ default): conformance proved if PARAM <= T - U,
nonconformance proved if PARAM > T + U, otherwise not proved either way (exact, on the
verifier's proved bracket of a certified MZ).  The certificate verdict is about the
computation (the zone is minimal for these points); the decision is about the part.
--html and --pdf write the printable report (the PLOT, the references, parameters,
decision, verification, provenance).  Every output (also --certificate) is a new file, or
an existing one only with --force.
--meta KEY=VALUE / --meta-file FILE and --digits N as for 'tolerance circle'.  A reading
resolution coarser than a tenth of the MZ PARAM is warned about (on stderr, the text's
second line, the HTML, the PDF and the JSON notes; the exit code unchanged).

"""
_HELP = _HELP.replace("REPORT_HELP\n", REPORT_HELP.replace("PARAM", "STRt").replace(
    "PLOT", "profile plot"))


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "line", help="straightness: LS and MZ reference lines, certified",
        description=_HELP, formatter_class=argparse.RawDescriptionHelpFormatter)
    _add_common(p, "line", ("x", "y"))
    p.set_defaults(func=_run, _parser=p)


def _add_common(p, feature, axes):
    param = "STRt" if feature == "line" else "FLTt"
    what = "profile plot" if feature == "line" else "deviation map"
    add_report_arguments(
        p, feature, param, what, FLAT_DECISION_REFERENCES, "the ISO default association",
        f"header, references, parameters, decision, the {what} as SVG, contacts, "
        "verification, provenance, signature lines")
    p.add_argument("--direction", choices=axes, metavar="AXIS",
                   help=f"also the minimum zone with deviations measured along AXIS "
                        f"({', '.join(axes)})")
    p.add_argument("--part", metavar="TEXT",
                   help="part or drawing identification for the --html and --pdf header")
    p.add_argument("--strict", action="store_true",
                   help="exit 5 unless conformance is proved (needs --tolerance)")


def add_report_arguments(p, feature, param, what, references, why, contents) -> None:
    """The arguments of every form report command but ``circle``: ``FILE``, ``--json``,
    ``--certificate``, ``--html``, ``--pdf``, ``--force``, ``--meta``, ``--meta-file``,
    ``--digits``, ``--units``, ``--report-units``, ``--tolerance``, ``--uncertainty`` and
    ``--decision-reference`` (one of ``references``, MZ by default: ``why``), checked by
    :func:`check_report_options`; ``param`` names the form value, ``what`` the plot,
    ``contents`` the HTML page's sections."""
    p.add_argument("file", metavar="FILE", help="points file, or '-' for standard input")
    p.add_argument("--json", action="store_true",
                   help=f"print the report as JSON (schema tolerance.{feature}/1)")
    p.add_argument("--certificate", metavar="OUT.json",
                   help="write the certificates (and the input's sha256) to OUT.json; "
                        "re-check them with 'tolerance verify OUT.json FILE'")
    p.add_argument("--html", metavar="OUT.html",
                   help=f"write a printable HTML report ({contents})")
    p.add_argument("--pdf", metavar="OUT.pdf",
                   help=f"write the report as PDF (the {what}, vector, and the text report; "
                        "needs matplotlib: pip install 'tolerance[report]')")
    add_force_argument(p, ("--certificate", "--html", "--pdf"))
    p.add_argument("--meta", action="append", metavar="KEY=VALUE",
                   help="report metadata (part, drawing, operator, instrument, probe, "
                        "temperature, customer or a free key); repeatable")
    p.add_argument("--meta-file", metavar="FILE",
                   help="report metadata from a sidecar: a JSON object or KEY=VALUE lines")
    p.add_argument("--digits", type=int, metavar="N",
                   help="print lengths with N decimals (0..30) instead of the rounding "
                        "rule; the JSON keeps full precision")
    p.add_argument("--units", choices=UNITS, default="mm",
                   help="unit of the input's coordinates (default mm); a label, stated in "
                        "every rendering, never converted")
    p.add_argument("--report-units", choices=UNITS, metavar="{" + ",".join(UNITS) + "}",
                   help=f"unit of the {param} in the report, --tolerance and --uncertainty "
                        "(default: --units; converted exactly)")
    p.add_argument("--tolerance", type=decimal_text, metavar="T",
                   help=f"{param} limit T > 0 in the report unit: adds an ISO 14253-1 decision")
    p.add_argument("--uncertainty", type=decimal_text, metavar="U",
                   help="expanded measurement uncertainty U (k = 2), 0 <= U < T (needs "
                        "--tolerance)")
    p.add_argument("--decision-reference", choices=references, default=None,
                   help=f"whose {param} is compared with T (default MZ, {why}; needs "
                        "--tolerance)")


def drop_constant_column(ps):
    """3-column points with exactly one constant column -> ``(the other two columns with
    their exact text, the dropped axis)``, as :func:`tolerance.read_points` does with
    ``dim=2``; else ``(ps, None)``."""
    v = ps.values
    if v.shape[1] != 3:
        return ps, None
    const = [j for j in range(3) if np.all(v[:, j] == v[0, j])]
    if ps.text is not None:  # equal floats need not be equal decimals
        const = [j for j in const
                 if len({Fraction(Decimal(s)) for s in {row[j] for row in ps.text}}) == 1]
    if len(const) != 1:
        return ps, None
    keep = [j for j in range(3) if j != const[0]]
    text = None if ps.text is None else tuple(tuple(r[j] for j in keep) for r in ps.text)
    return PointSet(np.ascontiguousarray(v[:, keep]), text, ps.source), "xyz"[const[0]]


def load_line_points(path):
    """Read a line's points: ``(as read, as evaluated, notes)``."""
    ps = read_points(path, dim=None)
    if ps.dim not in (2, 3):
        raise InvalidInputError(f"{ps.source}: a line needs 2 or 3 columns; got {ps.dim}")
    notes = list(getattr(ps, "notes", ()))
    red, dropped = drop_constant_column(ps)
    if dropped:
        notes.append(f"coordinate {dropped} is constant: dropped (a line in a coordinate plane)")
    return ps, red, notes


def _tag(exc, src):
    msg = str(exc)
    return InvalidInputError(f"{src}: {msg}" if src and not msg.startswith(src) else msg,
                             row=getattr(exc, "row", None))


def evaluate_line(points, direction=None) -> dict:
    """``{"LS": LineResult, "MZ": LineResult or None, "MZ-<axis>": ...}``."""
    src = getattr(points, "source", None)
    out = {}
    try:
        out["LS"] = reference.least_squares_line(points)
        out["MZ"] = reference.minimum_zone_line(points)
        if direction and points.dim == 2:
            out[f"MZ-{direction}"] = reference.minimum_zone_line(points, direction=direction)
    except InvalidInputError as exc:
        raise _tag(exc, src) from None
    return out


def exit_status(report, strict: bool = False) -> int:
    """4 when an evaluated zone is not certified (a 3-D bracket, undecided by design, is
    not counted); else 5 when the decision proves nonconformance (with ``strict``: does
    not prove conformance); else 0.  ``report`` is a :class:`FlatReport` or its
    ``tolerance.line/1`` / ``tolerance.plane/1`` document (no decision)."""
    doc = report.document if isinstance(report, FlatReport) else report
    for e in doc["references"].values():
        if "bracket" in e and e.get("verdict") == Verdict.UNDECIDED.value:
            continue  # a 3-D straightness bracket: undecided by design
        if e["evaluated"] and e.get("verdict") not in (None, Verdict.CERTIFIED.value):
            return EXIT_NOT_CERTIFIED
    d = report.decision if isinstance(report, FlatReport) else None
    if d is not None and (d.result == NONCONFORMANCE_PROVED
                          or (strict and d.result != CONFORMANCE_PROVED)):
        return EXIT_OUT_OF_TOLERANCE
    return EXIT_OK


def check_report_values(units, report_units, tolerance, uncertainty, meta):
    """The report options of the Python API checked before any solver runs (a
    ``ValueError`` naming the option): the units, ``0 <= U < T``, an uncertainty only
    with a tolerance; the checked metadata (:func:`tolerance.report.check_meta`).

    Examples
    --------
    >>> check_report_values("mm", "um", "0.01", None, {"operator": "A. Smith"})
    (('operator', 'A. Smith'),)
    """
    unit_factor(units, units if report_units is None else report_units)
    if tolerance is not None:
        check_limits(tolerance, uncertainty)
    elif uncertainty is not None:
        raise ValueError("an uncertainty needs a tolerance: the decision compares the form "
                         "with T - U and T + U")
    return check_meta(meta)


def flat_evaluation(feature, points, *, raw=None, notes=(), direction=None, tolerance=None,
                    uncertainty=None, units="mm", report_units=None, decision_reference=None,
                    part=None, meta=None, digits=None, date=None):
    """``(results, report)``: the LS and MZ references of a line's or a plane's points
    and their :class:`FlatReport` -- the one code path of ``tolerance line``, ``tolerance
    plane``, :func:`tolerance.straightness` and :func:`tolerance.flatness` (which document
    the arguments).  Option values are checked before any solver runs (``ValueError``).

    Examples
    --------
    >>> import reference
    >>> pts = reference.validate_points([["0", "0"], ["1", "0.5"], ["2", "0"], ["3", "0.25"]])
    >>> results, rep = flat_evaluation("line", pts, tolerance="0.4")
    >>> sorted(results), rep.decision.result, exit_status(rep)
    (['LS', 'MZ'], 'nonconformance proved', 5)
    """
    axes = ("x", "y") if feature == "line" else ("x", "y", "z")
    if direction is not None and direction not in axes:
        raise ValueError(f"direction must be one of {', '.join(axes)}; got {direction!r}")
    meta = check_report_values(units, report_units, tolerance, uncertainty, meta)
    if direction and feature == "line" and points.dim != 2:
        src = getattr(raw if raw is not None else points, "source", None) or "points"
        raise InvalidInputError(f"{src}: --direction needs 2-D points; got 3-D points")
    if feature == "line":
        results = evaluate_line(points, direction)
    else:
        from ._plane import evaluate_plane

        results = evaluate_plane(points, direction)
    report = flat_report(feature, points, results, notes=notes, raw=raw, units=units,
                         form_units=report_units, tolerance=tolerance,
                         uncertainty=uncertainty,
                         decision_reference=decision_reference or "MZ", part=part,
                         date=date, meta=meta, digits=digits)
    return results, report


def check_report_options(args) -> None:
    """Usage errors (exit 2) of the report options, before any file is read; sets
    ``args.meta_items`` (:func:`tolerance.cli._circle._meta_options`)."""
    from ._circle import _meta_options

    err = args._parser.error
    if args.part is not None and not (args.html or args.pdf):
        err("--part needs --html or --pdf")
    check_force(args)
    if args.digits is not None and not 0 <= args.digits <= 30:
        err(f"--digits must be from 0 to 30; got {args.digits}")
    if args.tolerance is None:
        for given, option in ((args.uncertainty is not None, "--uncertainty"),
                              (args.decision_reference is not None, "--decision-reference"),
                              (args.strict, "--strict")):
            if given:
                err(f"{option} needs --tolerance T (the limit of the zone width)")
    else:
        try:
            check_limits(args.tolerance, args.uncertainty)
        except ValueError as exc:
            err(f"--tolerance/--uncertainty: {exc}")
    _meta_options(args)


def plan_outputs(args) -> Outputs:
    """Every output (``--certificate``, ``--html``, ``--pdf``) checked before any work
    (see :class:`Outputs`: an existing file only with ``--force``), and ``--pdf`` needs
    matplotlib."""
    outputs = Outputs(inputs=[args.file], force=args.force)
    for option, formats in (("--certificate", None), ("--html", None),
                            ("--pdf", {".pdf": "PDF"})):
        path = getattr(args, option[2:], None)
        if path is not None:
            outputs.add(option, path, formats=formats)
    if getattr(args, "pdf", None) is not None:
        try:
            import matplotlib  # noqa: F401
        except ImportError:
            raise UsageError("--pdf needs matplotlib, which is not installed: "
                             'pip install "tolerance[report]"') from None
    return outputs


def run_report(feature, args, points, notes, raw=None) -> int:
    """Check the options, evaluate, write the outputs (all or nothing) and print the
    report; the exit status."""
    from ._circle import report_date

    outputs = plan_outputs(args)
    results, report = flat_evaluation(
        feature, points, raw=raw, notes=notes, direction=args.direction,
        tolerance=args.tolerance, uncertainty=args.uncertainty, units=args.units,
        report_units=args.report_units, decision_reference=args.decision_reference,
        part=args.part, meta=args.meta_items, digits=args.digits,
        date=report_date() if (args.html or args.pdf) else None)
    for warning in report.warnings:  # as tolerance circle: on stderr and in every rendering
        sys.stderr.write(f"tolerance {feature}: warning: {warning}\n")
    if args.certificate is not None:
        doc = certificates_document(feature, points, results, raw)
        outputs.put("--certificate", json.dumps(doc, indent=1, allow_nan=False) + "\n")
    if args.html is not None:
        outputs.put("--html", report.to_html())
    if args.pdf is not None:
        outputs.put("--pdf", report.to_pdf())
    outputs.commit()
    if args.json:
        sys.stdout.write(json.dumps(report.to_json(), indent=2, allow_nan=False) + "\n")
    else:
        sys.stdout.write(report.to_text() + "\n")
    return exit_status(report, strict=args.strict)


def _run(args) -> int:
    check_report_options(args)
    plan_outputs(args)  # the output paths are checked before the input is read
    raw, points, notes = load_line_points(args.file)
    return run_report("line", args, points, notes, raw)
