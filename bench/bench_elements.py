"""Benchmark: the 3-D elements (sphere, cylinder, cone) against one numpy pass, in the same run.

Usage: ``python bench/bench_elements.py [--sizes 1e3,1e5,1e6] [--repeat 3] [--large-repeat 1]
[--clock wall|cpu] [--only sphere]``

The baseline is the one every ``bench/`` script shares (``bench/_baseline.py``): one numpy
pass over the columns of the (n, 3) input, the heights ``x*n0 + y*n1 + z*n2`` along a fixed
normal.  Each method is timed
end to end on the same array (validation, solve and, for the associations with a
certificate, the independent verification), the minimum over ``--repeat`` runs
(``--large-repeat`` above 1e5 points) for the method and over five times as many for the
baseline, so the ratio is robust to a noisy shared machine; every element is first run
once on 40,000 points, so that no timed call pays numba's import and cache load.  Accuracy is
tracked beside time: the verdict and, for brackets, the proved gap ``upper - lower``.

Targets at 1e6 points (docs/architecture.md, "Adding a feature"; the 3-D elements' issue):
LS sphere <= 10x, certified MZ sphere <= 15x, LS cylinder <= 20x, the cylinder MZ bracket
closed to slack on data with form <= 1e-3 of the radius <= 200x.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import reference
from _baseline import baseline_seconds, best_seconds, set_clock

_METHODS = {
    "sphere": ("least_squares_sphere", "minimum_zone_sphere", "minimum_circumscribed_sphere",
               "maximum_inscribed_sphere"),
    "cylinder": ("least_squares_cylinder", "minimum_zone_cylinder",
                 "minimum_circumscribed_cylinder", "maximum_inscribed_cylinder"),
    "cone": ("least_squares_cone", "minimum_zone_cone"),
}


def _frame(a):
    a = np.asarray(a, float) / np.linalg.norm(a)
    e = np.eye(3)[int(np.argmin(np.abs(a)))]
    u = np.cross(a, e)
    u /= np.linalg.norm(u)
    return u, np.cross(a, u), a


def data(element, n, seed=0):
    """Measured-looking points of a 20 mm part at (100, -50, 30) with form ~ 1e-3 of the
    size (3-lobed, plus noise), in a random orientation."""
    rng = np.random.default_rng(seed)
    c = np.array([100.0, -50.0, 30.0])
    u, v, a = _frame(rng.standard_normal(3))
    if element == "sphere":
        d = rng.standard_normal((n, 3))
        d /= np.linalg.norm(d, axis=1)[:, None]
        lobes = 1 + 5e-4 * np.cos(3 * np.arctan2(d[:, 1], d[:, 0]))
        r = 10 * lobes + rng.normal(0, 2e-4, n)
        return c + r[:, None] * d
    t = rng.uniform(0, 2 * np.pi, n)
    h = rng.uniform(0, 30, n)
    r = 10 * (1 + 5e-4 * np.cos(3 * t)) + rng.normal(0, 2e-4, n)
    if element == "cone":
        r = r + 0.3 * h  # half-angle about 16.7 degrees
    return c + h[:, None] * a + r[:, None] * (np.cos(t)[:, None] * u + np.sin(t)[:, None] * v)


def best_time(fn, repeat):
    """The least time of ``repeat`` calls (the clock chosen with ``--clock``) and the last
    result."""
    return best_seconds(fn, repeat)


def warm_up(element):
    """One call of every method but the inscribed ones (they take seconds on 40,000
    points) on 40,000 points, above the compiled kernels' threshold, so that no timed call
    pays numba's import and cache load (about 0.6 s, once per process): ``(seconds,
    refused)``, the methods that refused the data (named in the output; the timed calls
    report their refusals too)."""
    P = data(element, 40_000, seed=1)
    t0 = time.perf_counter()
    refused = []
    for name in _METHODS[element][:3]:
        try:
            getattr(reference, name)(P)
        except reference.InvalidInputError:
            refused.append(name)
    return time.perf_counter() - t0, refused


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="1e3,1e5,1e6")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--only", choices=sorted(_METHODS), action="append")
    ap.add_argument("--large-repeat", type=int, default=1,
                    help="runs above 1e5 points (default 1: the cone takes minutes)")
    ap.add_argument("--clock", choices=("wall", "cpu"), default="wall",
                    help="cpu: the process's CPU time (a shared machine disturbs it less; "
                         "the hash thread's time counts)")
    args = ap.parse_args(argv)
    set_clock(args.clock)
    sizes = [int(float(s)) for s in args.sizes.split(",")]
    print(f"clock={args.clock}; ratio = method time / one pass x*n0 + y*n1 + z*n2 (same run)")
    for element in args.only or list(_METHODS):
        secs, refused = warm_up(element)
        print(f"{element}: warm-up (imports, compiled kernels) {secs:.2f} s"
              + (f"; refused: {', '.join(refused)}" if refused else ""), flush=True)
        for n in sizes:
            P = data(element, n)
            tb = baseline_seconds(P, 5 * args.repeat)
            cells = []
            for label, name in zip(("LS", "MZ", "MC", "MI"), _METHODS[element]):
                fn = getattr(reference, name, None)
                if fn is None:
                    cells.append(f"{name}: not available")
                    continue
                try:
                    t, res = best_time(lambda: fn(P), args.repeat if n <= 1e5 else args.large_repeat)
                except reference.InvalidInputError as exc:
                    cells.append(f"{name}: refused ({str(exc)[:40]})")
                    continue
                verdict = res.verdict.value if res.verdict else "n/a"
                gap = ""
                if res.bounds is not None:
                    gap = f" gap {res.bounds[1] - res.bounds[0]:.2e}"
                cells.append(f"{label}: {t / tb:7.1f}x {t * 1e3:8.1f} ms "
                             f"{verdict}{gap} form {res.form:.4e}")
            print(f"{element:8} n={n:>8} pass {tb * 1e3:7.2f} ms | " + " | ".join(cells),
                  flush=True)


if __name__ == "__main__":
    main()
