"""Benchmark: the cost of the short-arc accuracy work in the least-squares circle and the
geometric ellipse, as before/after ratios measured in the same run.

"Before" is the same code with the additions switched off (``lsc.REFINE_FLOOR`` and the
ellipse's ``REFINE_FLOOR`` at infinity: no compensated steps; ``ACCELERATE_AFTER`` at
infinity: no geodesic acceleration); "after" is the default.  Each fit is timed end to end
on the same array, best of ``--repeat``, with the CPU clock by default (the machine is
shared), and divided by one numpy pass over the data (``bench/_baseline.py``).  Data: a
circle of radius 10 (form 1e-3, noise 2e-4) and the ellipse 150 x 100 with noise 0.5 (as
``bench/bench_ellipse.py``) on arcs of 360, 180, 90 and 30 degrees (20 for the circle).

Run:  python bench/bench_ls_short_arcs.py [--sizes 1e3,1e4,1e5] [--repeat 5] [--clock cpu]
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import reference  # noqa: E402
import reference.solvers.circle.lsc as lsc  # noqa: E402
import tolerance.ellipse._geometric as geo  # noqa: E402
from tolerance.ellipse import ellipse_points, fit_ellipse  # noqa: E402
from _baseline import baseline_seconds, best_seconds, CLOCKS, set_clock  # noqa: E402


def circle(n, arc, rng):
    t = rng.uniform(0, math.radians(arc), n)
    r = 10 + 1e-3 * np.cos(5 * t) + rng.normal(0, 2e-4, n)
    return np.column_stack([250.0 + r * np.cos(t), -40.0 + r * np.sin(t)])


def ellipse(n, arc, rng):
    t = rng.uniform(0, math.radians(arc), n)
    return ellipse_points((300.0, 200.0), (150.0, 100.0), 0.3, t) + rng.normal(0, 0.5, (n, 2))


_DEFAULTS = (lsc.REFINE_FLOOR, geo.REFINE_FLOOR, geo.ACCELERATE_AFTER)


def _switch(on):
    lsc.REFINE_FLOOR = _DEFAULTS[0] if on else math.inf
    geo.REFINE_FLOOR = _DEFAULTS[1] if on else math.inf
    geo.ACCELERATE_AFTER = _DEFAULTS[2] if on else 10 ** 9


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="1e3,1e4,1e5")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--clock", choices=sorted(CLOCKS), default="cpu")
    args = ap.parse_args(argv)
    set_clock(args.clock)
    print(f"{'fit':>8} {'n':>7} {'arc':>4} {'before':>8} {'after':>8} {'after/before':>12}"
          f" {'nit':>8}  (times in numpy passes)")
    for n in (int(float(s)) for s in args.sizes.split(",")):
        for name, make, fit, arcs in (
                ("circle", circle, reference.least_squares_circle, (360, 180, 90, 20)),
                ("ellipse", ellipse, lambda P: fit_ellipse(P, "geometric"), (360, 180, 90, 30))):
            for arc in arcs:
                P = make(n, arc, np.random.default_rng(n + arc))
                tb = baseline_seconds(P, args.repeat * 3)
                row = []
                for on in (False, True):
                    _switch(on)
                    t, res = best_seconds(lambda: fit(P), args.repeat)
                    row.append((t / tb, res.nit))
                _switch(True)
                (b, nb), (a, na) = row
                print(f"{name:>8} {n:>7} {arc:>4} {b:8.1f} {a:8.1f} {a / b:12.2f} "
                      f"{nb:>3}->{na:<3}")


if __name__ == "__main__":
    main()
