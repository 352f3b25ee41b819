"""The verifier: the certificate format, :func:`verify`, one module per feature family.

This package and :mod:`reference.exact` are the trusted base: a verdict ``certified`` rests on
nothing else.  They import only the standard library, numpy (float filters whose error is
bounded) and each other: no scipy, no solver, nothing from :mod:`reference.solvers` (a test,
``tests/test_import_rules.py``, walks the imports).  Reading order for an audit:
``docs/architecture.md``.

* :mod:`reference.verifier.certificate`: ``Certificate``, ``Verdict``, ``Verification``,
  :func:`verify` and the registry of kinds;
* :mod:`reference.verifier.circle` (``circle.MZC``, ``circle.MCC``) and
  :mod:`reference.verifier.circle_mic` (``circle.MIC``), on the exact kernels of
  :mod:`reference.verifier.circle_geometry` and :mod:`reference.verifier.circle_radial`;
* :mod:`reference.verifier.flat` (``line.MZ``, ``line.MZ.fixed``, ``plane.MZ``,
  ``plane.MZ.fixed``), on :mod:`reference.verifier.flat_claims` and
  :mod:`reference.verifier.flat_geometry`;
* :mod:`reference.verifier.line3`: ``line3.MZ`` (a bracket on 3-D straightness);
* :mod:`reference.verifier.cylinder`: ``cylinder.MZ``, ``cylinder.MC`` (brackets, on the
  cells of :mod:`reference.verifier.cylinder_cells`), and
  :mod:`reference.verifier.cylinder_mi`: ``cylinder.MI`` (a bracket);
* :mod:`reference.verifier.cone`: ``cone.MZ`` (a bracket on conicity);
* :mod:`reference.verifier.sphere` (``sphere.MZ``, ``sphere.MC``, ``sphere.MI``), on the
  exact kernels of :mod:`reference.verifier.sphere_geometry` and the hull check of
  :mod:`reference.verifier.sphere_hull`.
"""

from reference.verifier.certificate import (Certificate, Verdict, Verification, register_verifier,
                                            verifier_kinds, verify)
# importing the feature modules registers their kinds with verify()
from reference.verifier import (circle, circle_mic, cone, cylinder, cylinder_mi,  # noqa: F401,E402
                                flat, line3, sphere)

__all__ = ["Certificate", "Verdict", "Verification", "verify", "verifier_kinds",
           "register_verifier", "circle", "circle_mic", "cone", "cylinder", "cylinder_mi", "flat",
           "line3", "sphere"]
