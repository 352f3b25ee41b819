"""``tolerance sphere``, ``tolerance cylinder``, ``tolerance cone``: form of the 3-D elements.

One module for the three subcommands: they differ only in the :mod:`reference` functions
they call (``_METHODS``) and in the element's name.  The report
(:func:`tolerance.report.element_report`) is a pure function of the points and the results;
the table and ``--json`` are two renderings of it.
"""

from __future__ import annotations

import argparse
import contextlib
import inspect
import json
import numbers
import sys
import textwrap

import reference
from reference import InvalidInputError, Verdict

from ._line import add_report_arguments, check_report_options, check_report_values, \
    plan_outputs
from ._main import EXIT_NOT_CERTIFIED, EXIT_OK, EXIT_OUT_OF_TOLERANCE
from ._progress import progress_bar
from ..io import read_points
from ..report import certificates_document, element_full_report
from ..report._decision import NONCONFORMANCE_PROVED
from ..report._element_report import ELEMENT_DECISION_REFERENCES

__all__ = ["register", "evaluate_element", "element_evaluation", "exit_status",
           "DEFAULT_CELLS"]

#: element -> ((reference name, reference function), ...); the first (LS) must succeed.
#: A cone has LS and MZ only (no circumscribed or inscribed cone is defined here).
_METHODS = {
    "sphere": (("LS", "least_squares_sphere"), ("MZ", "minimum_zone_sphere"),
               ("MC", "minimum_circumscribed_sphere"), ("MI", "maximum_inscribed_sphere")),
    "cylinder": (("LS", "least_squares_cylinder"), ("MZ", "minimum_zone_cylinder"),
                 ("MC", "minimum_circumscribed_cylinder"), ("MI", "maximum_inscribed_cylinder")),
    "cone": (("LS", "least_squares_cone"), ("MZ", "minimum_zone_cone")),
}

_WHAT = {
    "sphere": ("sphericity", "the least-squares (LS, Gaussian), minimum zone (MZ: two "
               "concentric spheres of least radial separation), minimum circumscribed (MC) "
               "and maximum inscribed (MI, centre in the convex hull) spheres", 4),
    "cylinder": ("cylindricity", "the least-squares (LS), minimum zone (MZ: two coaxial "
                 "cylinders of least radial separation), minimum circumscribed (MC, "
                 "shafts) and maximum inscribed (MI, bores: axis meeting the convex hull) "
                 "cylinders of ISO 12180-1", 5),
    "cone": ("conicity", "the least-squares (LS, Gaussian, orthogonal distances; NIST's "
             "parametrisation) and minimum zone (MZ: two coaxial cones of one apex angle, "
             "least separation along the surface normal, ISO 1101) cones", 6),
}

_SHORT = {"sphere": "sphericity: LS, MZ, MC and MI spheres, MZ, MC and MI certified",
          "cylinder": "cylindricity: LS, MZ, MC and MI cylinders, MZ, MC and MI as proved "
                      "brackets",
          "cone": "conicity: LS and MZ cones, MZ as a proved bracket"}

_INTRO = ("Evaluate the {form} of measured points: {what}, each with its {form} "
          "(peak-to-valley orthogonal deviation from the reference) and the verdict of the "
          "solver-free verifier on its certificate.  Where the minimum is not solved exactly "
          "(cylinders, cones) the zone reported holds every point and a proved bracket [lower, "
          "upper] on the optimum is given: verdict 'certified' when the bracket is closed to "
          "the verifier's slack, 'undecided' otherwise.")

_HELP = """\
{intro}

input formats: CSV (',' or ';', optional header row), whitespace-separated text, .npy,
NIST .ds; exactly 3 columns x y z, at least {least} points.

report: --units names the input's unit (a label, never converted); --report-units gives
the {form}, --tolerance and --uncertainty in another unit (converted exactly).  --tolerance
T [--uncertainty U] adds the ISO 14253-1:2017 decision on the {form} of
--decision-reference (MZ default), on the verifier's proved bracket [lower, upper] of the
minimum zone: conformance proved only if upper <= T - U, nonconformance proved only if
lower > T + U, otherwise not provable (an undecided bracket straddling a limit decides
nothing).  --html and --pdf write the printable report (references and what each verdict
means, decision, developed deviation map, verification with the proved brackets,
provenance, signature lines); --meta KEY=VALUE / --meta-file FILE and --digits N as for
'tolerance circle'.  Every output is a new file, or an existing one only with --force;
nothing is written on bad input.  In Python: tolerance.{form}(points, ...).

exit codes: 0 every exact reference certified (an open bracket is reported, not counted)
and no nonconformance proved; 2 usage error; 3 invalid input (also an output file that
exists, without --force); 4 a certificate refuted or an exact reference undecided
(the report is still printed and the outputs written; outranks 5); 5 out of tolerance:
nonconformance proved.
"""


_CELLS_HELP = {
    "cylinder": "cells of the branch and bound over axis directions for the MZ, MC and MI "
                "brackets (default 400, at most 1000, the verifier's limit; more cells, a "
                "narrower bracket, a longer run)",
    "cone": "direction cells for the MZ bracket's lower bound (default 3: the zone and a "
            "lower bound of 0, in seconds; 48 or more run the branch and bound, about 0.1 to "
            "0.3 s a cell, a few hundred for a positive lower bound; at most 1000)"}


def register(subparsers) -> None:
    for element in _METHODS:
        form, what, least = _WHAT[element]
        intro = textwrap.fill(_INTRO.format(form=form, what=what), 88)
        p = subparsers.add_parser(
            element, help=_SHORT[element],
            description=_HELP.format(intro=intro, least=least, form=form),
            formatter_class=argparse.RawDescriptionHelpFormatter)
        add_report_arguments(
            p, element, form, "deviation map", ELEMENT_DECISION_REFERENCES,
            "the only one with a proved bracket on the minimum zone",
            "header, references and what each verdict means, decision, deviation map as "
            "SVG, verification with the proved brackets, provenance, signature lines")
        p.set_defaults(part=None, strict=False)
        if element in DEFAULT_CELLS:
            p.add_argument("--cells", type=_positive_int, default=DEFAULT_CELLS[element],
                           metavar="N", help=_CELLS_HELP[element])
        p.set_defaults(func=_run, _parser=p, _element=element)


def _positive_int(text):
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a whole number; got {text!r}") from None
    if not 1 <= value <= 1000:
        raise argparse.ArgumentTypeError(f"must be between 1 and 1000; got {value}")
    return value


def evaluate_element(element, points, *, progress=None, **options) -> dict:
    """``{name: result or InvalidInputError}`` for every method of *element*; *options*
    go to every method but the least-squares fit (``max_cells`` for the cylinder brackets).
    ``progress(name)``, if given, is a context manager yielding the ``progress`` callback
    of the methods that take one (the cylinder brackets' branch and bound), or ``None``.

    The least-squares fit must succeed (its error is the input's error); a later method
    that refuses these data (an inscribed sphere of points that do not surround a centre)
    is reported as not evaluated, with its message.
    """
    src = getattr(points, "source", None)
    out = {}
    for i, (name, func) in enumerate(_METHODS[element]):
        fn = getattr(reference, func)
        try:
            if i and progress is not None and "progress" in inspect.signature(fn).parameters:
                with progress(name) as cb:
                    out[name] = fn(points, progress=cb, **options)
            else:
                out[name] = fn(points, **(options if i else {}))
        except InvalidInputError as exc:
            if i == 0:
                msg = str(exc)
                raise InvalidInputError(f"{src}: {msg}" if src and not msg.startswith(src)
                                        else msg) from None
            out[name] = exc
    return out


@contextlib.contextmanager
def _cells_progress(name, total, enabled=None):
    """A ``progress(cells, max_cells, lower, upper)`` callback drawing a bar of the branch
    and bound's ``total`` cells with the float gap, or ``None`` when no bar is shown (only
    on a terminal: quiet when piped).

    Examples
    --------
    >>> with _cells_progress("MZ", 400, enabled=False) as progress:
    ...     progress is None
    True
    """
    with progress_bar(total, desc=f"{name} cells", unit="cell", enabled=enabled) as bar:
        def progress(cells, _total, lower, upper):
            bar.set_postfix_str(f"gap {upper - lower:.3g}", refresh=False)
            bar.update(cells - bar.n)

        yield None if bar.disable else progress


def exit_status(report) -> int:
    """4 when an exact reference is not certified (an open bracket does not count); else 5
    when the decision proves nonconformance; else 0.  ``report``: an
    :class:`tolerance.report.ElementReport` or its document."""
    decision = getattr(report, "decision", None)
    report = getattr(report, "document", report)
    for e in report["references"].values():
        if not e["evaluated"] or e["verdict"] is None:
            continue
        if e.get("bounds") is not None and e["verdict"] == Verdict.UNDECIDED.value:
            continue
        if e["verdict"] != Verdict.CERTIFIED.value:
            return EXIT_NOT_CERTIFIED
    if decision is not None and decision.result == NONCONFORMANCE_PROVED:
        return EXIT_OUT_OF_TOLERANCE
    return EXIT_OK


#: the default cell budgets of the brackets (``--cells``): element -> cells
DEFAULT_CELLS = {"cylinder": 400, "cone": 3}


def element_evaluation(element, points, *, cells=None, progress=None, notes=None,
                       tolerance=None, uncertainty=None, units="mm", report_units=None,
                       decision_reference=None, part=None, meta=None, digits=None,
                       date=None):
    """``(results, report)``: every reference of a sphere's, cylinder's or cone's points
    and their :class:`tolerance.report.ElementReport` -- the one code path of ``tolerance
    sphere|cylinder|cone`` and :func:`tolerance.sphericity`, :func:`tolerance.cylindricity`,
    :func:`tolerance.conicity` (which document the arguments).  Option values are checked
    before any solver runs (``ValueError``); ``cells=None`` is the command's default
    (:data:`DEFAULT_CELLS`), a sphere takes none (its references are solved exactly).

    Examples
    --------
    >>> import reference
    >>> pts = reference.validate_points([[1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, -1, 0],
    ...                                  [0, 0, 1], [0, 0, -1.01]], dim=3)
    >>> results, rep = element_evaluation("sphere", pts, tolerance="0.003")
    >>> sorted(results), rep.decision.result, exit_status(rep)
    (['LS', 'MC', 'MI', 'MZ'], 'nonconformance proved', 5)
    """
    if element not in _METHODS:
        raise ValueError(f"element must be one of {', '.join(_METHODS)}; got {element!r}")
    if element in DEFAULT_CELLS:
        cells = DEFAULT_CELLS[element] if cells is None else cells
        if isinstance(cells, bool) or not isinstance(cells, numbers.Integral) \
                or not 1 <= cells <= 1000:
            raise ValueError(f"cells must be a whole number from 1 to 1000 (the verifier's "
                             f"limit); got {cells!r}")
        options = {"max_cells": int(cells)}
    elif cells is not None:
        raise ValueError(f"cells: a {element} takes no cell budget (its references are "
                         f"solved exactly); got {cells!r}")
    else:
        options = {}
    meta = check_report_values(units, report_units, tolerance, uncertainty, meta)
    decision_reference = "MZ" if decision_reference is None else decision_reference
    if decision_reference not in ELEMENT_DECISION_REFERENCES:
        raise ValueError("decision_reference must be one of "
                         f"{', '.join(ELEMENT_DECISION_REFERENCES)}; got {decision_reference!r}")
    if digits is not None and (isinstance(digits, bool) or not isinstance(
            digits, numbers.Integral) or not 0 <= digits <= 30):
        raise ValueError(f"digits must be a whole number from 0 to 30; got {digits!r}")
    results = evaluate_element(element, points, progress=progress, **options)
    report = element_full_report(
        element, points, results,
        notes=list(getattr(points, "notes", ())) if notes is None else list(notes),
        units=units, form_units=report_units, tolerance=tolerance, uncertainty=uncertainty,
        decision_reference=decision_reference, part=part, meta=meta, digits=digits,
        date=date)
    return results, report


def _run(args) -> int:
    element = args._element
    from ._circle import report_date

    check_report_options(args)
    outputs = plan_outputs(args)  # every output path checked before the input is read
    points = read_points(args.file, dim=3)
    cells = getattr(args, "cells", None)
    bar = (lambda name: _cells_progress(name, args.cells)) if element == "cylinder" else None
    results, report = element_evaluation(
        element, points, cells=cells, progress=bar, tolerance=args.tolerance,
        uncertainty=args.uncertainty, units=args.units, report_units=args.report_units,
        decision_reference=args.decision_reference, part=args.part, meta=args.meta_items,
        digits=args.digits,
        date=report_date() if (args.html or args.pdf) else None)
    for warning in report.warnings:
        sys.stderr.write(f"tolerance {element}: warning: {warning}\n")
    if args.certificate is not None:
        doc = certificates_document(element, points, results)
        outputs.put("--certificate", json.dumps(doc, indent=1, allow_nan=False) + "\n")
    if args.html is not None:
        outputs.put("--html", report.to_html())
    if args.pdf is not None:
        outputs.put("--pdf", report.to_pdf())
    outputs.commit()  # all or nothing
    if args.json:
        sys.stdout.write(json.dumps(report.to_json(), indent=2, allow_nan=False) + "\n")
    else:
        sys.stdout.write(report.to_text() + "\n")
    return exit_status(report)
