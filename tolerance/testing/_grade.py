"""Grading a user's fitted feature against a :class:`FitCase`'s reference with maximum
permissible errors (ISO 10360-6 performance values, through :func:`conformance.grade_feature`)."""

from __future__ import annotations

import math
from collections.abc import Mapping
from decimal import Decimal, localcontext

import numpy as np

import conformance
from conformance import PARAMETERS, CaseGrade, ParameterGrade
from reference import InvalidInputError

__all__ = ["grade_fit", "assert_fit_within"]

#: result attribute (or key) names read for each canonical feature parameter, in order
_ALIASES = {
    "center": ("center", "point", "axis_point"),
    "direction": ("direction", "axis_direction", "normal"),
    "radius": ("radius",),
    "form": ("form", "ront", "straightness", "flatness", "sphericity", "cylindricity"),
    "semi_axes": ("semi_axes",),
    "angle": ("angle",),
}
#: MPE of a parameter given none, as in conformance.grade_feature: 1e-9 of the size (1e-9 rad)
_DEFAULT_REL = 1e-9
#: the reference values each graded parameter needs
_NEEDS = {"position": ("center", "direction"), "orientation": ("direction", "angle"),
          "size": ("radius", "semi_axes"), "angle": ("apex_angle",), "form": ("form",)}


def _exact(v):
    """A float as its exact binary value, written with digits below a thousandth of its ulp
    (a program's float is no rounded printout: ``1.0`` must not count for +-0.05); text and
    Decimal as printed (rounding-aware: half a unit of the last digit)."""
    if isinstance(v, (str, Decimal)):
        return v
    if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, float, np.integer,
                                                              np.floating)):
        raise InvalidInputError(f"a result value must be a number or decimal text; got "
                                f"{type(v).__name__}")
    f = float(v)
    if not math.isfinite(f):
        raise InvalidInputError(f"a result value is not finite: {v!r}")
    d = Decimal(f)
    target = math.floor(math.log10(math.ulp(f))) - 3
    if d.as_tuple().exponent > target:
        with localcontext() as ctx:
            ctx.prec = 1000
            d = d.quantize(Decimal(1).scaleb(target))  # appends zeros: still exact
    return d


def _values(result, keys):
    """The canonical parameters ``keys`` read from a mapping or an object's attributes."""
    out = {}
    for key in keys:
        for name in _ALIASES[key]:
            v = result.get(name) if isinstance(result, Mapping) else getattr(result, name,
                                                                              None)
            if v is not None:
                break
        if v is None:
            continue
        if key in ("center", "direction", "semi_axes"):
            try:
                out[key] = [_exact(x) for x in np.asarray(v, dtype=object).ravel()]
            except TypeError:
                raise InvalidInputError(f"result {key}: expected a vector of numbers; got "
                                        f"{v!r}") from None
        else:
            out[key] = _exact(v)
    return out


def _mpe(case, mpe, rel):
    if mpe is not None and rel is not None:
        raise InvalidInputError("give mpe (absolute) or rel (relative to the case size), "
                                "not both")
    raw = mpe if mpe is not None else rel
    if raw is None:
        return None
    if isinstance(raw, str):
        out = conformance.parse_mpe(raw)
    elif isinstance(raw, Mapping):
        out = conformance.parse_mpe(",".join(f"{k}={v!r}" for k, v in raw.items()))
    else:
        out = conformance.parse_mpe(repr(float(raw)))
    if rel is not None:  # orientation and angle are already relative (radians)
        out = {k: v * (1.0 if k in ("orientation", "angle") else case.size)
               for k, v in out.items()}
    return out


def _angle(a):
    """An ellipse angle folded into ``(-pi/2, pi/2]``."""
    return a - math.pi * math.ceil((a - math.pi / 2) / math.pi)


def _grade_ellipse(case, res, mpe):
    ref, unc, size = case.reference, case.uncertainty, case.size
    mpe = mpe or {}
    out = {}

    def add(name, value, allowance, scale):
        limit = mpe.get(name, _DEFAULT_REL * (1.0 if name == "orientation" else size))
        excess = max(0.0, value - allowance)
        out[name] = ParameterGrade(name, value, allowance, excess, limit, excess <= limit,
                                   conformance.digits(value, scale))

    def allow(v):
        return float(conformance.half_unit(v)) if isinstance(v, (str, Decimal)) else 0.0

    if "center" in res:
        c = [float(v) for v in res["center"]]
        d = [float(r) - t for r, t in zip(ref["center"], c)]
        add("position", math.hypot(*d), math.hypot(*unc["center"])
            + math.hypot(*(allow(v) for v in res["center"])), size)
    swapped = False
    if "semi_axes" in res:
        ab = [float(v) for v in res["semi_axes"]]
        h = max(allow(v) for v in res["semi_axes"])
        swapped = ab[1] > ab[0]
        if swapped:
            ab = ab[::-1]
        err = max(abs(float(r) - t) for r, t in zip(ref["semi_axes"], ab))
        add("size", err, max(unc["semi_axes"]) + h, size)
    if "angle" in res:
        t = float(res["angle"]) + (math.pi / 2 if swapped else 0.0)
        diff = abs(_angle(float(ref["angle"]) - t))
        add("orientation", diff, unc["angle"] + allow(res["angle"]), 1.0)
    missing = [k for k in ("center", "semi_axes", "angle") if k not in res]
    return CaseGrade(case.id, not missing and all(g.passed for g in out.values()),
                     {k: out[k] for k in PARAMETERS if k in out},
                     f"result lacks {', '.join(missing)}" if missing else "")


def grade_fit(case, result, *, mpe=None, rel=None, parameters=None) -> CaseGrade:
    """Grade a fitted feature against ``case``'s reference: ISO 10360-6 performance values
    (position, orientation, size, form), each charged ``excess = max(0, value -
    allowance)`` and passed when ``excess <= MPE``.

    The values are those of :func:`conformance.grade_feature` (position: distance between
    centres, or of the reference point from the tested line, plane or axis; orientation:
    angle between directions, sign-free; size: radius difference, for an ellipse the larger
    semi-axis difference; form: zone-width difference).  The allowance is the reference's
    stated uncertainty, plus half a unit of the last digit for values given as text; a float
    result is taken as its exact binary value (no allowance).

    Parameters
    ----------
    case : FitCase
    result : Mapping or object
        The fitted feature: keys or attributes ``center`` (or ``point``, ``axis_point``),
        ``direction`` (or ``axis_direction``, ``normal``), ``radius``, ``form`` (or ``ront``,
        ``straightness``, ``flatness``), ``semi_axes`` and ``angle`` (ellipse: the angle of
        the axis of the first semi-axis).  So :class:`reference.CircleResult`,
        ``LineResult``, ``PlaneResult``, ``SphereResult``, ``CylinderResult`` and
        :class:`tolerance.ellipse.EllipseFit` are graded as they are.
    mpe : float, str or Mapping, optional, keyword-only
        Absolute MPE for every parameter, ``"size=1e-6,form=2e-6"``, or a mapping
        (:func:`conformance.parse_mpe`); orientation in radians.
    rel : float, str or Mapping, optional, keyword-only
        The same, as fractions of the case size (orientation still in radians).  Without
        ``mpe`` or ``rel``, 1e-9 of the size (1e-9 rad).
    parameters : sequence of str, optional, keyword-only
        Grade only these of ``position, orientation, size, form`` (default every one the
        reference has).

    Returns
    -------
    conformance.CaseGrade

    Examples
    --------
    >>> from tolerance.testing import generated_case, grade_fit
    >>> case = generated_case("circle", "LS", "full", seed=1, n=8)
    >>> fit = {"center": [float(v) for v in case.reference["center"]],
    ...        "radius": float(case.reference["radius"]) + 1e-6}
    >>> g = grade_fit(case, fit, rel=1e-9)
    >>> g.passed, g.parameters["position"].passed, g.parameters["size"].excess > 9e-7
    (False, True, True)
    """
    if parameters is not None:
        parameters = (parameters,) if isinstance(parameters, str) else tuple(parameters)
        bad = [p for p in parameters if p not in PARAMETERS]
        if bad or not parameters:
            raise InvalidInputError(f"parameters must be some of "
                                    f"{', '.join(sorted(PARAMETERS))}; got {bad or parameters!r}")
    wanted = parameters or PARAMETERS
    needed = {k for p in wanted for k in _NEEDS[p] if k in case.reference}
    limits = _mpe(case, mpe, rel)
    res = _values(result, sorted(needed))
    if case.element == "ellipse":
        grade = _grade_ellipse(case, res, limits)
    else:
        element = "line" if case.element == "cylinder" else case.element
        ref = {k: v for k, v in case.reference.items() if k in needed}
        grade = conformance.grade_feature(case.id, element, ref, res, size=case.size,
                                          uncertainty=case.uncertainty, mpe=limits)
    kept = {k: g for k, g in grade.parameters.items() if k in wanted}
    missing = sorted(k for k in needed if k not in res)
    return CaseGrade(case.id, not missing and all(g.passed for g in kept.values()), kept,
                     f"result lacks {', '.join(missing)}" if missing else grade.message)


def assert_fit_within(case, result, *, mpe=None, rel=None, parameters=None) -> CaseGrade:
    """Raise AssertionError unless ``result`` matches ``case``'s reference within the MPEs
    (:func:`grade_fit`, same arguments); return the grade when it does.

    The message names the case (its id reproduces it: :func:`generated_case`,
    :func:`ellipse_case`, :func:`cylinder_case`), how it was made, and each failing
    parameter with its value, allowance, excess and MPE.

    Examples
    --------
    >>> from tolerance.testing import assert_fit_within, generated_case
    >>> import reference
    >>> case = generated_case("circle", "LS", "full", seed=1, n=8)
    >>> g = assert_fit_within(case, reference.least_squares_circle(case.points()), rel=1e-12)
    >>> assert_fit_within(case, {"center": (0.0, 0.0), "radius": 1.0},
    ...                   rel=1e-6)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    AssertionError: FitCase('circle-LS-full-1-0', n=8, ...) fails position: error 219 exceeds the allowance 5.02e-23 by 219 > MPE 2.96e-05; size: error 13.8 ...
    """
    grade = grade_fit(case, result, mpe=mpe, rel=rel, parameters=parameters)
    if grade.passed:
        return grade
    if grade.message.startswith("result lacks"):
        raise AssertionError(f"{case!r}: {grade.message}")
    failed = [g for g in grade.parameters.values() if not g.passed]
    detail = "; ".join(f"{g.name}: error {g.value:.3g} exceeds the allowance "
                       f"{g.allowance:.3g} by {g.excess:.3g} > MPE {g.mpe:.3g}" for g in failed)
    raise AssertionError(f"{case!r} fails {detail}")
