"""Maximum inscribed cylinder (``cylinder.MI``, bores) and the cone (LS cone, MZ cone bracket):
time against ONE numpy pass over the data (``x*n0 + y*n1 + z*n2``, bench/_baseline.py,
measured in the same run), with the verdict and the proved gap beside the time.

CPU time of this process by default (the machine is shared: ``--clock wall`` for the wall
clock); every method runs once after a warm-up on small data (imports, compiled kernels),
and the baseline is the best of 15 passes.  The data:

* MI: a lobed bore r = 10, L = 30 (bench/bench_cylinder.py's cylinder, form 1e-4 of the
  radius, rotated and offset), and with ``--short`` a short one (L = 8, 0.8 radii);
* cone: bench/bench_elements.py's cone (20 mm part at (100, -50, 30), half-angle about 16.7
  degrees, 3 lobes of 5e-4 of the size plus noise), LS and the MZ bracket with
  ``--cone-cells`` cells (default 3: the zone and a lower bound of 0; 48: the branch and
  bound).

Each time is the method end to end: validation, solve and, for MI and MZ, the verifier's
check of the certificate.  ``--cells`` takes several budgets for MI: the proved gap after
each shows how the bracket closes with time.

``--bores`` instead runs the synthetic bores of tests/test_cylinder_mi.py (seeds 0-15 by
default, ``--seeds``; 40 points, radius 10^U(-1,2), length 0.8-3 radii, lobing / taper /
bend, form 10^U(-6,-3) of the radius, rotated and offset) with each budget of ``--cells``:
verdict, cells used, relative gap and CPU time per bore (solve and verification).

Run: python bench/bench_mi_cone.py [--clock cpu|wall] [--cells 100,400] [--short]
     [--cone-cells 3] [--only mi|cone] [n ...]   (default n: 1000 100000 1000000)
     python bench/bench_mi_cone.py --bores [--cells 400,1000] [--seeds 16]
"""

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _baseline import baseline_seconds, CLOCKS, set_clock  # noqa: E402
from bench_cylinder import cylinder  # noqa: E402
from bench_elements import data  # noqa: E402

import reference  # noqa: E402


def bore(n, seed=0, length=30.0):
    """bench_cylinder's lobed cylinder (r = 10, form 1e-4 r) of the given length."""
    if length == 30.0:
        return cylinder(n, seed)
    rng = np.random.default_rng(seed)
    th, h = rng.uniform(0, 2 * np.pi, n), rng.uniform(0, length, n)
    rr = 10 * (1 + 1e-4 * np.cos(3 * th) * np.cos(np.pi * h / length) / 2)
    P = np.column_stack([rr * np.cos(th), rr * np.sin(th), h])
    Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    return P @ Q.T + 100


def line(name, n, dt, base, res):
    lo, hi = res.bounds if res.bounds is not None else (None, None)
    gap = ""
    if hi is not None and lo is not None:
        gap = f" bracket=[{lo:.6g}, {hi:.6g}] gap={hi - lo:.3g}"
        gap += f" gap/lo={(hi - lo) / lo:.2g}" if lo > 0 else ""
    verdict = res.verdict.value if res.verdict is not None else "n/a"
    return (f"{name:<12} n={n:>8} time={dt:8.2f}s ratio={dt / base:9.0f}x "
            f"(pass {base * 1e3:.3f} ms) verdict={verdict}{gap}")


def ten_bores(budgets, clock, seeds=16):
    """The bores ``0 .. seeds - 1`` of tests/test_cylinder_mi.py with each cell budget."""
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))
    from test_cylinder_mi import bore as test_bore
    for cells in budgets:
        closed, total = 0, 0.0
        for seed in range(seeds):
            P, _ = test_bore(seed)
            t0 = clock()
            res = reference.maximum_inscribed_cylinder(P, max_cells=cells)
            dt = clock() - t0
            total += dt
            lo, hi = res.bounds
            closed += res.verdict is reference.Verdict.CERTIFIED
            gap = "none" if hi is None else f"{(hi - lo) / lo:.2g}"
            print(f"bore {seed} budget={cells:>5} cells={res.nit:>4} verdict={res.verdict.value:<10}"
                  f" gap/lo={gap:<8} time={dt:6.2f}s", flush=True)
        print(f"budget {cells}: {closed} of {seeds} certified, {total:.1f} s in all",
              flush=True)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("n", nargs="*", type=float, default=[1e3, 1e5, 1e6])
    p.add_argument("--clock", choices=sorted(CLOCKS), default="cpu")
    p.add_argument("--cells", default="400", help="MI cell budgets, comma separated")
    p.add_argument("--cone-cells", type=int, default=3)
    p.add_argument("--short", action="store_true", help="also a short bore (L = 0.8 r)")
    p.add_argument("--only", choices=("mi", "cone"))
    p.add_argument("--bores", action="store_true", help="the test bores instead")
    p.add_argument("--seeds", type=int, default=16, help="with --bores: bores 0 .. seeds-1")
    args = p.parse_args(argv)
    set_clock(args.clock)
    clock = CLOCKS[args.clock]
    budgets = [int(c) for c in args.cells.split(",")]
    if args.bores:
        reference.maximum_inscribed_cylinder(bore(200, seed=1), max_cells=60)  # warm-up
        ten_bores(budgets, clock, args.seeds)
        return
    reference.maximum_inscribed_cylinder(bore(200, seed=1), max_cells=60)  # warm-up
    reference.least_squares_cone(data("cone", 200, seed=1))
    reference.minimum_zone_cone(data("cone", 200, seed=1))
    reference.exact.points.PointSet(bore(1 << 16))  # the compiled kernels' first call
    print(f"clock={args.clock}; ratio = method time / one pass x*n0 + y*n1 + z*n2 (same run)")
    for n in (int(x) for x in args.n):
        if args.only in (None, "mi"):
            shapes = [("MI", 30.0)] + ([("MI short", 8.0)] if args.short else [])
            for name, length in shapes:
                P = bore(n, length=length)
                base = baseline_seconds(P)
                for cells in budgets:
                    t0 = clock()
                    res = reference.maximum_inscribed_cylinder(P, max_cells=cells)
                    dt = clock() - t0
                    print(line(f"{name} {cells}c", n, dt, base, res) + f" cells={res.nit}",
                          flush=True)
        if args.only in (None, "cone"):
            P = data("cone", n)
            base = baseline_seconds(P)
            for name, fn in (("LS cone", reference.least_squares_cone),
                             (f"MZ cone {args.cone_cells}c",
                              lambda Q: reference.minimum_zone_cone(
                                  Q, max_cells=args.cone_cells))):
                t0 = clock()
                res = fn(P)
                dt = clock() - t0
                print(line(name, n, dt, base, res), flush=True)


if __name__ == "__main__":
    main()
