"""Online (per-sample) against batch (per-epoch) learning: plain BP and Sanger/APEX.

Accuracy against the exact minor eigenvector (``minor_component_reference``) on the data
sets of ``tests/test_fitters.py``: a noisy full ellipse and a half ellipse (200 points,
noise 1e-3, centre (1e3, -2e3)) and the drill-like margin (200 points, two 120-degree
arcs, 0.3 px), normalised coordinates.  For each run: angle to the minor eigenvector,
``gap = objective - lambda_min``, ``gap / lambda_min``, evaluations, time, and the time of
the exact SVD measured in the same run.  The online runs are repeated for three seeds (the
seed draws the visiting order and the initial weights).  Also printed: the angle between
the minor eigenvector and the ``f``-fixed least-squares conic ``R^-1 e_6`` (the fixed
point of the published BP rule, docs/fitters.md).  Seeded: accuracies repeat exactly.

    python bench/bench_fitters_online.py [--quick]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))

from tolerance.fitters import bp_ellipse, minor_component_reference, sanger_ellipse  # noqa: E402
from tolerance.fitters._common import ConicProblem, sin_angle  # noqa: E402
from fitters_data import drill_points, noisy_ellipse  # noqa: E402

DATA = (
    ("full ellipse", lambda: noisy_ellipse(200, np.random.default_rng(7), center=(1e3, -2e3),
                                           noise=1e-3)),
    ("half ellipse", lambda: noisy_ellipse(200, np.random.default_rng(7), center=(1e3, -2e3),
                                           arc=np.pi, noise=1e-3)),
    ("drill margin", lambda: drill_points(200, np.random.default_rng(0))),
)

TIGHT = dict(eps1=1e-9, eps2=1e-12)


def runs(quick):
    out = [
        ("BP, 20000 epochs", bp_ellipse, dict(mode="batch"), (0,)),
        ("BP, 20000 epochs", bp_ellipse, dict(mode="online"), (0, 1, 2)),
        ("Sanger, published eps", sanger_ellipse, dict(mode="batch", variant="published"), (0,)),
        ("Sanger, published eps", sanger_ellipse, dict(mode="online", variant="published"), (0, 1, 2)),
        ("Sanger, eps 1e-9/1e-12", sanger_ellipse, dict(mode="batch", variant="published", **TIGHT), (0,)),
        ("Sanger, tight, 300 ep.", sanger_ellipse,
         dict(mode="online", variant="published", max_epochs=300, **TIGHT), (0, 1, 2)),
        ("Sanger, tight, 3000 ep.", sanger_ellipse,
         dict(mode="online", variant="published", max_epochs=3000, **TIGHT), (0, 1, 2)),
    ]
    if quick:
        out = [(a, f, kw, s[:1]) for a, f, kw, s in out if "3000" not in a]
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="one seed, no 3000-epoch runs")
    args = ap.parse_args(argv)
    print(f"{'data':<13} {'fitter':<24} {'mode':<7} {'seed':>4} {'angle':>9} {'gap':>9} "
          f"{'gap/lmin':>9} {'conv':>4} {'kind':<9} {'evals':>9} {'time':>7} {'x SVD':>7}")
    for label, mk in DATA:
        pts = mk()
        t_svd = np.inf
        for _ in range(5):
            t0 = time.perf_counter()
            ref = minor_component_reference(pts)
            t_svd = min(t_svd, time.perf_counter() - t0)
        prob = ConicProblem(pts, "ellipse", "normalised")
        ls = np.linalg.solve(prob.R, np.eye(6)[5])
        print(f"{label:<13} lambda_min {ref.eigenvalue_min:.3e}  cond(R) {ref.condition:.2e}  "
              f"angle(R^-1 e6, minor) {sin_angle(ls, prob.u_min):.2e}")
        for name, fit, kw, seeds in runs(args.quick):
            for s in seeds:
                t0 = time.perf_counter()
                res = fit(pts, seed=s, **kw)
                t = time.perf_counter() - t0
                print(f"{label:<13} {name:<24} {kw['mode']:<7} {s:>4} {res.angle:>9.2e} "
                      f"{res.gap:>9.2e} {res.relative_gap:>9.2e} "
                      f"{'yes' if res.converged else 'no':>4} {res.kind:<9} "
                      f"{res.evaluations:>9} {t:>7.2f} {t / t_svd:>7.0f}", flush=True)


if __name__ == "__main__":
    main()
