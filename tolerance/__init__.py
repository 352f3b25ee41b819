"""tolerance: form tolerances from measured points, checked against certified references.

Reference features (from :mod:`reference`; lines and planes: ``reference.*_line``,
``reference.*_plane``)
    least_squares_circle, minimum_zone_circle, minimum_circumscribed_circle,
    maximum_inscribed_circle
Certificates and data (from :mod:`reference`)
    verify, Certificate, Verification, Verdict, PointSet, validate_points
Input
    read_points, load_example, example_names, LoadedPoints, PlaneProjection
Reports (:mod:`tolerance.report`)
    circle_report, CircleReport, to_json, to_text, to_html
    roundness (points, array or path -> the CircleReport, as ``tolerance circle``)
    straightness, flatness (-> the FlatReport, as ``tolerance line`` / ``tolerance plane``)
    sphericity, cylindricity, conicity (-> the ElementReport, as ``tolerance sphere`` /
    ``tolerance cylinder`` / ``tolerance cone``)
Errors
    ToleranceError, InvalidInputError
Version
    __version__
Subpackages and modules
    tolerance.ellipse: ellipse (conic) fits by named criterion, conic algebra, exact
    point-to-ellipse distance (docs/ellipse_drill.md)
    tolerance.drill: micro-drill tip measurement from points or images (seeds 000, 001)
    tolerance.fitters: the seed papers' GA, adaptive PSO, BP, BP+PSO, Sanger/APEX and
    Hopfield fitters, measured against the exact references (docs/fitters.md)
    tolerance.report: the roundness report data and its JSON, text and HTML renderings
    tolerance.testing: data generators, hypothesis strategies and assert_* helpers
"""

import importlib

__version__ = "0.1.0"

__all__ = [
    "__version__",
    "Certificate", "InvalidInputError", "PointSet", "ToleranceError",
    "Verdict", "Verification", "validate_points", "verify",
    "least_squares_circle", "minimum_zone_circle", "minimum_circumscribed_circle",
    "maximum_inscribed_circle",
    "read_points", "load_example", "example_names", "LoadedPoints", "PlaneProjection",
    "circle_report", "CircleReport", "to_json", "to_text", "to_html",
    "roundness", "straightness", "flatness", "sphericity", "cylindricity", "conicity",
]

# The names above are imported on first use (PEP 562): ``tolerance --version`` and
# ``--help`` need none of them, and numpy, scipy and the solvers cost ~0.2 s to import.
_FROM = {name: "reference" for name in __all__[1:13]}
_FROM.update({name: "tolerance.io" for name in __all__[13:18]})
_FROM.update({name: "tolerance.report" for name in __all__[18:23]})
_FROM.update({name: "tolerance._api" for name in __all__[23:]})


def __getattr__(name):
    module = _FROM.get(name)
    if module is None:
        raise AttributeError(f"module 'tolerance' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value  # once imported, a plain attribute
    return value


def __dir__():
    return sorted(set(globals()) | set(__all__))
