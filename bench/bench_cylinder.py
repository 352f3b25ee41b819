"""Cylinder brackets (MZ cylindricity, MC shafts): time against ONE numpy pass over the data
(``x*n0 + y*n1 + z*n2``, bench/_baseline.py, measured in the same run), and how the bracket's
gap shrinks with time (the branch and bound's ``progress`` callback: the float estimate of
the gap against the seconds spent; the proved gap at the end is the verifier's), with the
cells that carry sharp sub-boxes and the time of the verification alone (``verify``, a
second call after the solve, outside the ratio).

CPU time of this process by default (the machine is shared: ``--clock wall`` for the wall
clock); each method runs once after a warm-up on a small cylinder (imports, JIT).  The data:
a lobed cylinder r = 10, L = 30 (length 3 radii), form 1e-4 of the radius, randomly rotated
and offset.

Run: python bench/bench_cylinder.py [--clock cpu|wall] [--cells N] [--gap] [n ...]
     (default: 1000 100000 1000000, 400 cells)
"""

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _baseline import baseline_seconds, CLOCKS, set_clock  # noqa: E402

import reference  # noqa: E402


def cylinder(n, seed=0, rel=1e-4):
    rng = np.random.default_rng(seed)
    th, h = rng.uniform(0, 2 * np.pi, n), rng.uniform(0, 30, n)
    rr = 10 * (1 + rel * np.cos(3 * th) * np.cos(np.pi * h / 30) / 2)
    P = np.column_stack([rr * np.cos(th), rr * np.sin(th), h])
    Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    return P @ Q.T + 100


METHODS = (("MZ", reference.minimum_zone_cylinder),
           ("MC", reference.minimum_circumscribed_cylinder))


def gap_trace(trace, t_end, final_gap, slack):
    """The estimate's gap (relative to the slack) each time it drops by a decade, and the
    proved gap at the end."""
    out, last = [], None
    for t, cells, lo, hi in trace:
        g = (hi - lo) / slack
        dec = int(np.floor(np.log10(g))) if np.isfinite(g) and g > 0 else None
        if g == np.inf:
            dec = 999
        if dec != last:
            out.append(f"{t:6.2f}s {cells:4d} cells gap/slack {g:.3g}")
            last = dec
    out.append(f"{t_end:6.2f}s proved gap/slack {final_gap / slack:.3g}")
    return out


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("n", nargs="*", type=float, default=[1e3, 1e5, 1e6])
    p.add_argument("--clock", choices=sorted(CLOCKS), default="cpu")
    p.add_argument("--cells", type=int, default=400)
    p.add_argument("--gap", action="store_true", help="print the gap against the seconds")
    args = p.parse_args(argv)
    set_clock(args.clock)
    clock = CLOCKS[args.clock]
    warm = cylinder(300, seed=1)
    for _, func in METHODS:
        func(warm, max_cells=60)
    big = cylinder(1 << 16)  # the compiled kernels' first calls (numba's cache loads)
    reference.exact.points.PointSet(big).extent()   # (column_ranges: its compiled loop)
    reference.exact.points.validate_points(big, dim=3)
    print(f"clock={args.clock}; ratio = method time / one pass x*n0 + y*n1 + z*n2 (same run)")
    for n in (int(x) for x in args.n):
        P = cylinder(n)
        base = baseline_seconds(P)
        for name, func in METHODS:
            trace = []
            t0 = clock()
            res = func(P, max_cells=args.cells,
                       progress=lambda c, m, lo, hi: trace.append((clock() - t0, c, lo, hi)))
            dt = clock() - t0
            lo, hi = res.bounds
            slack = res.verification.slack
            t1 = clock()
            reference.verify(res.certificate, P)   # the verification alone, not in the ratio
            dv = clock() - t1
            sharp = sum(len(c) == 8 and "sharp" in c[7] for c in res.certificate.witness["cells"])
            print(f"{name} n={n:>8} cells={res.nit:>4} (sharp {sharp}) time={dt:7.2f}s "
                  f"ratio={dt / base:8.0f}x (pass {base * 1e3:.3f} ms) verify={dv:.2f}s "
                  f"bracket=[{lo:.10g}, {hi:.10g}] "
                  f"gap/slack={(hi - lo) / slack:.3g} verdict={res.verdict.value}")
            if args.gap:
                for line in gap_trace(trace, dt, hi - lo, slack):
                    print("    " + line)
            sys.stdout.flush()


if __name__ == "__main__":
    main()
