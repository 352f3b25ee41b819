"""Benchmark: certified straightness (2-D lines) and flatness (3-D planes), n = 1e3 .. 1e6.

Speed and accuracy, seeded.  Every time is the best of ``--repeat`` runs and is printed
with its ratio to the baseline measured in the same run, the one every ``bench/`` script
shares (``bench/_baseline.py``): ONE numpy pass over the columns, the radii
``np.sqrt((x - a)**2 + (y - b)**2)`` for 2-D data, ``x*n0 + y*n1 + z*n2`` for 3-D.

Timed per size:
    MZ        minimum_zone_line / minimum_zone_plane (solve + exact certificate, including
              hashing the data and the solver's own verification)
    verify    reference.verify(certificate, points) alone (hash check + exact proof)
    MZ-axis   the fixed-direction LP variant (heights y over x; z over x, y)
    LS        least_squares_line / least_squares_plane (extended precision)
Accuracy tracked: the MZ width against the LS width (MZ <= LS), the verifier's arithmetic
counts, and the exchange rounds / subset size.

Targets at 1e6 on this baseline (issue 14): LS line and plane <= 5x, certified straightness
and flatness MZ <= 5x (docs/lines_planes.md, "Tests and benchmark", had 10x / 20x on the
older ``(pts - p0) @ normal`` pass, about 5x slower than this one).

Run:  python bench/bench_line_plane.py [--sizes 1000 10000 100000 1000000] [--repeat 3]
      [--clock wall|cpu]   (cpu: the process's CPU time, robust on a shared machine)
"""

from __future__ import annotations

import argparse

import numpy as np

import reference
from _baseline import baseline_seconds, best_seconds, CLOCKS, set_clock


def _best(f, repeat):
    return best_seconds(f, repeat)


def line_data(n, rng):
    t = rng.uniform(0.0, 100.0, n)
    th = 0.3
    e = 1e-3 * rng.standard_normal(n)
    return np.c_[t * np.cos(th) - e * np.sin(th), t * np.sin(th) + e * np.cos(th)] + 1000.0


def plane_data(n, rng):
    uv = rng.uniform(-50.0, 50.0, (n, 2))
    e = 1e-3 * rng.standard_normal(n)
    nrm = np.array([0.1, -0.2, 1.0])
    nrm /= np.linalg.norm(nrm)
    a = np.cross(nrm, [1.0, 0, 0])
    a /= np.linalg.norm(a)
    b = np.cross(nrm, a)
    return uv[:, :1] * a + uv[:, 1:] * b + e[:, None] * nrm + np.array([1000.0, 500.0, 200.0])


def run(sizes, repeat, seed=0):
    rng = np.random.default_rng(seed)
    rows = []
    for feature, gen, mz, ls, axis in (
            ("line", line_data, reference.minimum_zone_line, reference.least_squares_line, "y"),
            ("plane", plane_data, reference.minimum_zone_plane, reference.least_squares_plane,
             "z")):
        for n in sizes:
            pts = gen(n, rng)
            t_pass = baseline_seconds(pts, max(repeat, 5) * 3)
            t_mz, res = _best(lambda: mz(pts), repeat)
            t_ver, ver = _best(lambda: reference.verify(res.certificate, pts), repeat)
            t_ax, res_ax = _best(lambda: mz(pts, direction=axis), repeat)
            t_ls, res_ls = _best(lambda: ls(pts), repeat)
            w = res.form_error
            rows.append((feature, n, t_pass, t_mz, t_ver, t_ax, t_ls, res, ver, res_ax, res_ls))
            print(f"{feature:5s} n={n:>8d} pass {t_pass * 1e3:8.2f} ms | "
                  f"MZ {t_mz * 1e3:8.1f} ms ({t_mz / t_pass:6.1f}x, {res.verdict.value}, "
                  f"{res.nit} rounds, subset {res.certificate.witness['subset'].__len__()}) | "
                  f"verify {t_ver * 1e3:7.1f} ms ({t_ver / t_pass:5.1f}x, {ver.verdict.value}) | "
                  f"MZ-{axis} {t_ax * 1e3:7.1f} ms ({t_ax / t_pass:5.1f}x, "
                  f"{res_ax.verdict.value}) | "
                  f"LS {t_ls * 1e3:7.1f} ms ({t_ls / t_pass:5.1f}x) | "
                  f"MZ {w:.6e} <= LS {res_ls.form_error:.6e}: {w <= res_ls.form_error}",
                  flush=True)
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[1000, 10000, 100000, 1000000])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--clock", choices=sorted(CLOCKS), default="wall",
                    help="wall time, or the process's CPU time (all threads; robust on a "
                         "shared machine)")
    a = ap.parse_args(argv)
    set_clock(a.clock)
    run(a.sizes, a.repeat, a.seed)


if __name__ == "__main__":
    main()
