"""Benchmark: the seed papers' fitters at their published budgets against the exact references.

Time AND accuracy, measured in the same run (STYLE.md 14):

* circles (GA of seed 002, adaptive PSO of seed 000 on the MZC objective) against the
  certified ``reference.minimum_zone_circle``: gap = heuristic width - certified width,
  and time as a multiple of the certified solver's time;
* conics (plain BP, BP+PSO, Sanger/APEX, Hopfield) against the exact minor eigenvector
  (``minor_component_reference``, one SVD): relative gap ``(E - lambda_min)/lambda_min``,
  angle, and time as a multiple of the SVD's;
* a one-pass numpy baseline (all radii from a centre / the feature matrix) for scale.

n = 39 (the Jywe data for circles), 1e3 and 1e4.  ``--ga-study`` adds the 100-seed GA
distribution on Jywe and the BP+PSO success rates.  Seeded: rerunning prints the same
accuracies (timings vary).

    python bench/bench_fitters.py [--quick] [--ga-study]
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

import reference  # noqa: E402
from tolerance.io import load_example  # noqa: E402
from tolerance.fitters import (bp_ellipse, bp_pso_ellipse, ga_circle, hopfield_ellipse,  # noqa: E402
                               minor_component_reference, pso_circle, sanger_ellipse)
from fitters_data import drill_points, noisy_circle, noisy_ellipse  # noqa: E402

JYWE_MZC = 0.0085374644
PAPER_GA = 0.00853799707


def timed(f, *a, repeat=1, **k):
    best, out = np.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = f(*a, **k)
        best = min(best, time.perf_counter() - t0)
    return best, out


def circles(sizes):
    print("\n== circles: heuristic zone vs certified MZC (published budgets) ==")
    print(f"{'n':>6} {'method':<22} {'time [s]':>10} {'x exact':>9} {'width':>16} "
          f"{'gap to MZC':>11} {'evals':>7}")
    for n in sizes:
        if n == 39:
            pts = load_example("jywe1999").values
        else:
            pts = noisy_circle(n, np.random.default_rng(n), radius=50.0, center=(1e3, -2e3),
                               form=2e-3)
        t_np, _ = timed(lambda: np.ptp(np.hypot(pts[:, 0] - 1e3, pts[:, 1] + 2e3)), repeat=5)
        t_ex, mzc = timed(reference.minimum_zone_circle, pts, repeat=3)
        assert mzc.verification.verdict.value == "certified"
        print(f"{n:>6} {'numpy one pass':<22} {t_np:>10.2e} {t_np / t_ex:>9.3f}")
        print(f"{n:>6} {'certified MZC':<22} {t_ex:>10.2e} {1.0:>9.1f} {mzc.ront:>16.10g} "
              f"{0.0:>11.1e}")
        lower = mzc.verification.lower_bound
        for name, fit in (("GA (seed 002)", ga_circle), ("adaptive PSO (seed 000)", pso_circle)):
            t, res = timed(fit, pts, seed=0)
            gap = res.ront - mzc.ront
            assert res.ront >= lower - 1e-15 * (1 + np.abs(pts).max()) * 16
            print(f"{n:>6} {name:<22} {t:>10.2e} {t / t_ex:>9.1f} {res.ront:>16.10g} "
                  f"{gap:>11.2e} {res.evaluations:>7}")


def conics(sizes):
    print("\n== ellipses: unit-norm algebraic objective vs the exact minor eigenvector ==")
    print("data: noisy full ellipse (axes 1, 0.6; noise 1e-3; centre (5e3, 1e3)) and the "
          "drill-like margin (two 120-degree arcs, 0.3 px noise); normalised coordinates")
    print(f"{'data':<7}{'n':>6} {'method':<30} {'time [s]':>10} {'x exact':>9} "
          f"{'rel gap':>10} {'angle':>9} {'conv':>5} kind")
    for label in ("ellipse", "drill"):
        for n in sizes:
            rng = np.random.default_rng(n + 7)
            pts = (noisy_ellipse(n, rng, center=(5e3, 1e3), noise=1e-3) if label == "ellipse"
                   else drill_points(n, rng))
            x, y = pts.T
            t_np, _ = timed(lambda: np.c_[x * x, x * y, y * y, x, y, np.ones_like(x)].sum(0),
                            repeat=5)
            t_ex, ref = timed(minor_component_reference, pts, repeat=5)
            print(f"{label:<7}{n:>6} {'numpy one pass (features)':<30} {t_np:>10.2e} "
                  f"{t_np / t_ex:>9.3f}")
            print(f"{label:<7}{n:>6} {'exact: SVD minor eigenvector':<30} {t_ex:>10.2e} "
                  f"{1.0:>9.1f} {0.0:>10.1e} {0.0:>9.1e}   -  cond(R) {ref.condition:.1e}")
            runs = (
                ("BP+PSO (seed 000)", bp_pso_ellipse, {}),
                # batch forms (one mean step per epoch); the published per-sample forms
                # are compared with them in bench/bench_fitters_online.py
                ("plain BP 0.001 start (batch)", bp_ellipse, dict(mode="batch")),
                ("Sanger, published eps (batch)", sanger_ellipse,
                 dict(mode="batch", variant="published")),
                ("Sanger, eps 1e-9/1e-12 (batch)", sanger_ellipse,
                 dict(eps1=1e-9, eps2=1e-12, mode="batch", variant="published")),
                ("Hopfield (penalty energy)", hopfield_ellipse, {}),
            )
            for name, fit, kw in runs:
                t, res = timed(fit, pts, seed=0, **kw)
                print(f"{label:<7}{n:>6} {name:<30} {t:>10.2e} {t / t_ex:>9.0f} "
                      f"{res.relative_gap:>10.2e} {res.angle:>9.1e} "
                      f"{'yes' if res.converged else 'no':>5} {res.kind}")


def ga_study():
    pts = load_example("jywe1999").values
    mzc = reference.minimum_zone_circle(pts)
    print("\n== GA on Jywe 1999, published defaults, 100 seeds ==")
    print(f"certified MZC width {mzc.ront:.10f}; paper's GA width {PAPER_GA} "
          f"(gap {PAPER_GA - mzc.ront:.3e})")
    for label, kw in (("published (20 generations, k = LS width)", {}),
                      ("paper's start (0.0356, -0.0536)", dict(start=(0.0356, -0.0536))),
                      ("k = 0.001", dict(k=0.001)),
                      ("200 generations", dict(generations=200)),
                      ("2000 generations", dict(generations=2000))):
        gaps = np.array([ga_circle(pts, seed=s, **kw).ront - mzc.ront for s in range(100)])
        q = np.percentile(gaps, [0, 10, 50, 90, 100])
        print(f"  {label:<42} min {q[0]:.2e}  p10 {q[1]:.2e}  median {q[2]:.2e}  "
              f"p90 {q[3]:.2e}  max {q[4]:.2e}  negative {int(np.sum(gaps < 0))}  "
              f"<= paper's gap {int(np.sum(gaps <= PAPER_GA - mzc.ront))}/100")
    gaps = np.array([pso_circle(pts, seed=s).ront - mzc.ront for s in range(100)])
    q = np.percentile(gaps, [0, 50, 100])
    print(f"  {'adaptive PSO, published budget':<42} min {q[0]:.2e}  median {q[1]:.2e}  "
          f"max {q[2]:.2e}  below lower bound "
          f"{int(np.sum(gaps + mzc.ront < mzc.verification.lower_bound))}")

    print("\n== BP+PSO (published defaults), 20 seeded data sets, one seeded run each ==")
    cases = (
        ("full ellipse, noise 5e-3", lambda r: noisy_ellipse(150, r, center=(5e3, 1e3),
                                                             noise=5e-3)),
        ("full ellipse, noise 1e-2", lambda r: noisy_ellipse(150, r, noise=1e-2)),
        ("half ellipse, noise 1e-3", lambda r: noisy_ellipse(150, r, arc=np.pi, noise=1e-3)),
        ("quarter ellipse, noise 1e-3", lambda r: noisy_ellipse(150, r, arc=np.pi / 2,
                                                                noise=1e-3)),
        ("drill-like margin", lambda r: drill_points(200, r)),
    )
    for label, mk in cases:
        rel = np.array([bp_pso_ellipse(mk(np.random.default_rng(100 + s)), seed=s).relative_gap
                        for s in range(20)])
        print(f"  {label:<30} within 1 %: {int(np.sum(rel < 0.01)):>2}/20   median "
              f"{np.median(rel):.2e}   max {rel.max():.2e}")
    print("\n== Sanger/APEX (batch) with the published thresholds, the same 20 data sets ==")
    for label, mk in cases:
        res = [sanger_ellipse(mk(np.random.default_rng(100 + s)), seed=s, mode="batch",
                                  variant="published")
               for s in range(20)]
        ang = np.array([r.angle for r in res])
        print(f"  {label:<30} converged {sum(r.converged for r in res):>2}/20   angle < 1e-3: "
              f"{int(np.sum(ang < 1e-3)):>2}/20   median angle {np.median(ang):.1e}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="n = 39 and 1e3 only")
    ap.add_argument("--ga-study", action="store_true",
                    help="also the 100-seed GA study and the BP+PSO/Sanger success rates")
    args = ap.parse_args(argv)
    sizes = (39, 1000) if args.quick else (39, 1000, 10000)
    circles(sizes)
    conics(sizes)
    if args.ga_study:
        ga_study()


if __name__ == "__main__":
    main()
