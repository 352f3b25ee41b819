"""Plug the seed fitters (:mod:`tolerance.fitters`, docs/fitters.md) into the ellipse registry.

Registered as ``bp`` (linear BP network, seed 000 ref. [14-15]), ``bp-pso`` (BP + adaptive
PSO, seed 000), ``sanger`` (Sanger network with lateral connections / APEX, seed 001, on the
inputs ``C w``, docs/sanger.md), ``sanger-published`` (the same network as published, kept
for the record; ``tolerance ellipse --sanger-variant published``) and ``hopfield`` (seed 000
ref. [13]).  Each receives the points already centred and scaled by
:func:`tolerance.ellipse.fit_ellipse` and works on them as given (``coordinates="raw"``),
with the published defaults and the ``rng`` passed to ``fit_ellipse``.  While
:mod:`tolerance.fitters` is absent the names stay unknown (an ``InvalidInputError`` lists
the available methods), never a silent substitute.
"""

from __future__ import annotations

import importlib
import importlib.util

from ._fit import register_ellipse_method

__all__ = ["register_seed_methods"]

#: ellipse registry name -> (key in tolerance.fitters.CONIC_FITTERS, criterion)
SEED_METHODS = {
    "bp": ("bp", "unit-norm algebraic residuals by a linear BP network (seed 000, "
                 "refs. 14-15; may stop in a local minimum)"),
    "bp-pso": ("bp_pso", "unit-norm algebraic residuals by BP + adaptive PSO (seed 000 "
                         "eqs. 2-16)"),
    "sanger": ("sanger", "unit-norm algebraic residuals: minor component by a Sanger/APEX "
                         "network with lateral connections (seed 001 eqs. 6-11) on the "
                         "inputs C w, C = R^-1 (docs/sanger.md)"),
    "sanger-published": ("sanger", "unit-norm algebraic residuals: the Sanger/APEX network "
                                   "as published, six neurons on w, the sixth the minor "
                                   "component (kept for the record; docs/sanger.md)"),
    "hopfield": ("hopfield", "unit-norm algebraic residuals by a Hopfield network (seed 000 "
                             "ref. 13)"),
}


#: the plain BP and Sanger networks learn per sample by default (the published form); the
#: registry keeps their batch form (keyed by registry name) (one mean step per epoch): per-sample learning on
#: thousands of edge points would take minutes at the published epoch budgets
#: (docs/fitters.md, "Online and batch learning")
FITTER_OPTIONS = {"bp": {"mode": "batch"}, "sanger": {"mode": "batch"},
                  "sanger-published": {"mode": "batch", "variant": "published"}}


def _adapter(fitter, **options):
    def run(q, *, rng=None):
        res = fitter(q, rng=rng, coordinates="raw", **options) if rng is not None else \
            fitter(q, seed=0, coordinates="raw", **options)
        return (res.coefficients, len(res.history), res.message, bool(res.converged))
    run.__doc__ = f"{fitter.__name__} on the centred, scaled points."
    return run


def register_seed_methods() -> None:
    """Register the seed fitters that :mod:`tolerance.fitters` has (replacing any earlier
    registration of the same names); nothing while that package is absent.

    Called once by :mod:`tolerance.ellipse` on import."""
    try:
        if importlib.util.find_spec("tolerance.fitters") is None:
            return
        fitters = importlib.import_module("tolerance.fitters")
    except ImportError:  # pragma: no cover - a broken work-in-progress package
        return
    table = getattr(fitters, "CONIC_FITTERS", {})
    for name, (key, criterion) in SEED_METHODS.items():
        if key in table:
            register_ellipse_method(name, _adapter(table[key], **FITTER_OPTIONS.get(name, {})),
                                    criterion=criterion, replace=True)
