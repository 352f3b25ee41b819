"""Cylinder brackets: time against one numpy pass over the data (the baseline of every
bench/ script, measured in the same run), and the bracket gap against the cell budget
(how the gap shrinks with time: the budget is the knob; LP cells close it near the optimum,
docs/cylinders.md).  Wall and CPU time of this process are both printed (the machine may be
shared).

Run: python bench/bench_cylinder.py [n ...]   (default 1000 100000)
"""

import sys
import time

import numpy as np

import reference


def cylinder(n, seed=0, rel=1e-4):
    rng = np.random.default_rng(seed)
    th, h = rng.uniform(0, 2 * np.pi, n), rng.uniform(0, 30, n)
    rr = 10 * (1 + rel * np.cos(3 * th) * np.cos(np.pi * h / 30) / 2)
    P = np.column_stack([rr * np.cos(th), rr * np.sin(th), h])
    Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    return P @ Q.T + 100


def one_pass(P):
    t = time.perf_counter()
    c = P - P.mean(axis=0)
    float(np.einsum("ij,ij->i", c, c).max())
    return time.perf_counter() - t


def main(ns):
    for n in ns:
        P = cylinder(n)
        base = max(one_pass(P), 1e-6)
        for method, cells in (("MZ", 100), ("MZ", 200), ("MZ", 400), ("MC", 400)):
            func = (reference.minimum_zone_cylinder if method == "MZ"
                    else reference.minimum_circumscribed_cylinder)
            t, c = time.perf_counter(), time.process_time()
            r = func(P, max_cells=cells)
            dt, dc = time.perf_counter() - t, time.process_time() - c
            lo, hi = r.bounds
            print(f"{method} n={n:>8} cells={cells:>5} time={dt:8.2f}s cpu={dc:8.2f}s "
                  f"ratio={dt / base:10.0f}x bracket=[{lo:.6e}, {hi:.6e}] "
                  f"gap/slack={(hi - lo) / r.verification.slack:.3g} "
                  f"verdict={r.verdict.value}")


if __name__ == "__main__":
    main([int(float(a)) for a in sys.argv[1:]] or [1000, 100000])
