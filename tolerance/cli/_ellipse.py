"""``tolerance ellipse``: fit an ellipse (conic) to a file of points by named criteria.

``--json`` prints the ``tolerance.ellipse/1`` document built by :func:`ellipse_report`.
"""

from __future__ import annotations

import argparse
import json
import math
import sys

import numpy as np

from reference import InvalidInputError

from ._args import seed_int
from ..io import read_points
from ..report import fixed_point, json_safe

__all__ = ["register", "ellipse_report", "format_ellipse_report", "REPORT_SCHEMA"]

REPORT_SCHEMA = "tolerance.ellipse/1"

_HELP = """\
Fit an ellipse to measured points.  Methods are named by the criterion they minimise:
  lsm        algebraic least squares with F = -1 (the seeds' LSM)
  tls        algebraic least squares with ||v|| = 1 (smallest eigenvector; Sanger's target)
  direct     Fitzgibbon's ellipse-specific fit, Halir-Flusser form (always an ellipse)
  taubin     Taubin's gradient-weighted algebraic fit (OpenCV's fitEllipseAMS)
  hyper      HyperLS (Kanatani-Rangarajan), bias-corrected algebraic fit
  geometric  least squares of the exact orthogonal distances (Levenberg-Marquardt)
and, when tolerance.fitters provides them, the seed networks bp, bp-pso, sanger, hopfield.
A fit that is a hyperbola or parabola is reported as such, without semi-axes.

exit codes: 0 at least one method produced a conic; 2 usage error; 3 invalid input, or no
method produced a conic.
"""


def register(subparsers) -> None:
    p = subparsers.add_parser("ellipse", help="ellipse (conic) fits by named criteria",
                              description=_HELP,
                              formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("file", metavar="FILE", help="points file, or '-' for standard input")
    p.add_argument("--method", default="geometric", metavar="NAME[,NAME...]",
                   help="comma-separated methods, or 'all' (default: geometric)")
    p.add_argument("--seed", type=seed_int, default=0,
                   help="seed of the stochastic (seed-network) methods, 0 to 2**64 - 1 "
                        "(default 0)")
    p.add_argument("--sanger-variant", choices=("inverse", "published"), default="inverse",
                   help="the sanger method's network: 'inverse' (default: the minor "
                        "component as the principal one of C = R^-1, docs/sanger.md) or "
                        "'published' (six neurons on w, kept for the record)")
    p.add_argument("--json", action="store_true",
                   help="print the report as JSON (schema tolerance.ellipse/1)")
    p.set_defaults(func=_run, _parser=p)


def _methods(text: str, parser) -> list[str]:
    from ..ellipse import ellipse_methods
    known = ellipse_methods()
    if text.strip() == "all":   # sanger-published: through --sanger-variant only
        return [m for m in known if m != "sanger-published"]
    names = [t.strip() for t in text.split(",") if t.strip()]
    if not names:
        parser.error("--method: give at least one method name")
    bad = [n for n in names if n not in known]
    if bad:
        parser.error(f"--method: unknown method {bad[0]!r}; choose from "
                     f"{', '.join(sorted(known))}")
    return list(dict.fromkeys(names))


def _f(x):
    if x is None:
        return None
    x = float(x)
    return x if math.isfinite(x) else None


def ellipse_report(points, methods, *, seed: int = 0, sanger_variant: str = "inverse") -> dict:
    """The ``tolerance.ellipse/1`` document: one entry per method (or its error).

    ``sanger_variant="published"`` fits the ``sanger`` entry with the network as published
    (registry method ``sanger-published``); the entry keeps the name ``sanger``."""
    from ..ellipse import EllipseFitError, fit_ellipse
    fits = {}
    n = None
    for name in methods:
        reg = "sanger-published" if name == "sanger" and sanger_variant == "published" else name
        try:
            r = fit_ellipse(points, reg, rng=np.random.default_rng(seed))
        except EllipseFitError as exc:
            fits[name] = {"error": str(exc)}
            continue
        n = r.n_points
        fits[name] = {
            "center": None if r.center is None else [_f(c) for c in r.center],
            "semi_axes": None if r.semi_axes is None else [_f(c) for c in r.semi_axes],
            "angle": _f(r.angle), "conic": [_f(c) for c in r.conic],
            "rms_orthogonal": _f(r.rms_orthogonal), "conic_type": r.conic_type.value,
            "criterion": r.criterion, "nit": r.nit, "success": r.success,
            "message": r.message}
    return json_safe({"schema": REPORT_SCHEMA, "feature": "ellipse",
                      "n_points": n if n is not None else len(getattr(points, "values", points)),
                      "fits": fits})


def format_ellipse_report(rep: dict, source: str = "") -> str:
    lines = [f"ellipse fits of {rep['n_points']} points" + (f" from {source}" if source else "")]
    lines.append(f"{'method':<10} {'type':<10} {'centre x':>16} {'centre y':>16} "
                 f"{'a':>14} {'b':>14} {'angle deg':>11} {'rms orth':>12}")
    for name, f in rep["fits"].items():
        if "error" in f:
            lines.append(f"{name:<10} error: {f['error']}")
            continue
        c = f["center"] or [float("nan")] * 2
        ax = f["semi_axes"] or [float("nan")] * 2
        ang = math.degrees(f["angle"]) if f["angle"] is not None else float("nan")
        rms = f["rms_orthogonal"] if f["rms_orthogonal"] is not None else float("nan")
        lines.append(f"{name:<10} {f['conic_type']:<10} {fixed_point(c[0], 6):>16} "
                     f"{fixed_point(c[1], 6):>16} {fixed_point(ax[0], 6):>14} "
                     f"{fixed_point(ax[1], 6):>14} {fixed_point(ang, 5):>11} {rms:12.3e}")
    return "\n".join(lines)


def _run(args) -> int:
    methods = _methods(args.method, args._parser)
    pts = read_points(args.file, dim=2)
    try:
        rep = ellipse_report(pts, methods, seed=args.seed, sanger_variant=args.sanger_variant)
    except InvalidInputError as exc:  # the points themselves: name the file
        msg = str(exc).removeprefix("points: ")
        raise InvalidInputError(msg if msg.startswith(pts.source) else f"{pts.source}: {msg}",
                                row=exc.row) from None
    if args.json:
        print(json.dumps(rep, indent=2))
    else:
        print(format_ellipse_report(rep, getattr(pts, "source", "")))
    if all("error" in f for f in rep["fits"].values()):
        first = next(iter(rep["fits"].items()))
        print(f"tolerance ellipse: error: {pts.source}: no method produced a conic "
              f"({first[0]}: {first[1]['error']})", file=sys.stderr)
        return 3
    return 0
