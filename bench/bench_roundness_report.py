"""Benchmark: the roundness evaluation of a report against one numpy pass, in the same run.

Usage: ``python bench/bench_roundness_report.py [--sizes 1e3,1e4,1e5] [--repeat 3]``

The baseline is the one every ``bench/`` script shares (``bench/_baseline.py``): one numpy
pass computing every radius from a fixed centre, ``np.sqrt((x - a)**2 + (y - b)**2)``.
Timed on the same equiangular (n, 2) profile ``r = 10 + 2e-3 cos 3t + 5e-4 cos 15t +
noise``, with the four reference circles already computed (what ``tolerance circle``
passes in):

* ``raw``: :func:`tolerance.filters.evaluate_roundness` without filter (profile about the
  LSC centre, RONt/p/v/q of the four references): what every ``tolerance circle`` adds;
* ``filter``: with the 50 UPR Gaussian filter (DFT) and 100 harmonics: the four reference
  solvers run again on the filtered points, so this is dominated by them;
* ``plot``: the polar geometry of the HTML/PDF (decimated to 4000 vertices).

Accuracy is tracked beside time: the filtered LSC RONt against the constructed truth
``2 (a_3 A3 + a_15 A15)`` (noise-free profile) and the recovered harmonic amplitudes.
"""

from __future__ import annotations

import argparse
import math

import numpy as np

import reference
from _baseline import baseline_seconds, best_seconds
from tolerance.filters import evaluate_roundness
from tolerance.report import REFERENCES, circle_report
from tolerance.report._plot import polar_geometry

A3, A15 = 2e-3, 5e-4


def profile(n, noise, seed=0):
    t = 2 * np.pi * np.arange(n) / n
    rng = np.random.default_rng(seed)
    r = 10 + A3 * np.cos(3 * t) + A15 * np.cos(15 * t) + noise * rng.normal(size=n)
    return np.c_[r * np.cos(t), r * np.sin(t)]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="1e3,1e4,1e5")
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    print(f"{'n':>8} {'raw/pass':>9} {'filter/pass':>12} {'plot/pass':>10} "
          f"{'filtered RONt err':>18} {'harmonic err':>13}")
    for n in (int(float(s)) for s in args.sizes.split(",")):
        for noise in (0.0,):
            P = profile(n, noise)
            res = {name: getattr(reference, f)(P) for name, f, _ in REFERENCES}
            tb = baseline_seconds(P)
            t_raw, _ = best_seconds(lambda: evaluate_roundness(P, res), args.repeat)
            t_f, ev = best_seconds(lambda: evaluate_roundness(P, res, cutoff=50,
                                                              n_harmonics=100), 1)
            rep = circle_report(res, source=None, input_sha256="0" * 64, n_points=n,
                                evaluation=ev)
            t_p, _ = best_seconds(lambda: polar_geometry(rep), args.repeat)
            a = [math.exp(-math.pi * (math.sqrt(math.log(2) / math.pi) * k / 50) ** 2)
                 for k in (3, 15)]
            truth = 2 * (a[0] * A3 + a[1] * A15)
            err = abs(ev.filtered_parameters("LSC").ront - truth) / truth
            h = ev.harmonics
            herr = max(abs(h.amplitudes[2] - A3) / A3, abs(h.amplitudes[14] - A15) / A15)
            print(f"{n:>8} {t_raw / tb:>9.1f} {t_f / tb:>12.1f} {t_p / tb:>10.1f} "
                  f"{err:>18.2e} {herr:>13.2e}")


if __name__ == "__main__":
    main()
