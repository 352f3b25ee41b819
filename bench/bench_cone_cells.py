"""The cone bracket's lower bound against cells and CPU time (docs/cones.md, "How tight").

For each cell budget: ``reference.minimum_zone_cone(P, max_cells=N)`` end to end (LS start,
SLP, branch and bound with tilt pieces, the verifier's check), its CPU time and that time
over ONE numpy pass over the data (``x*n0 + y*n1 + z*n2``, bench/_baseline.py, measured in
the same run, CPU clock), the proved bracket, ``lower / upper`` and the cells used (fewer
than the budget when every cell reached the target: ``certified``).

The data: the constructed cone of tests/test_cone_mz.py (``two_cones(w=1e-3, seed=1)``: 65
points, 30 degrees, ``r0 = 10``, length 20, ``W <= 1e-3``) and, with ``--nist``, the NIST
cones of ``conformance``.

Run: python bench/bench_cone_cells.py [--nist] [cells ...]   (default: 3 48 150 300)
"""

from __future__ import annotations

import argparse
from pathlib import Path
import sys
import time

import reference
from _baseline import baseline_seconds, set_clock


def _cases(nist: bool):
    if nist:
        import conformance
        return [(c.id, c.points()) for c in conformance.cases(element="cone")]
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))
    from test_cone_mz import two_cones
    return [("two_cones(w=1e-3, seed=1)", two_cones(w=1e-3, seed=1))]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("cells", nargs="*", type=int, default=[3, 48, 150, 300])
    ap.add_argument("--nist", action="store_true", help="the NIST cones instead")
    args = ap.parse_args(argv)
    set_clock("cpu")
    reference.minimum_zone_cone(_cases(False)[0][1], max_cells=3)  # warm-up: imports
    print(f"{'data':28s} {'cells':>5s} {'CPU s':>7s} {'x pass':>10s} {'lower':>12s} "
          f"{'upper':>12s} {'low/up':>7s} {'used':>5s} verdict")
    for name, P in _cases(args.nist):
        tb = baseline_seconds(P)
        for n in args.cells:
            t = time.process_time()
            r = reference.minimum_zone_cone(P, max_cells=n)
            dt = time.process_time() - t
            lo, up = r.bounds
            print(f"{name:28s} {n:5d} {dt:7.1f} {dt / tb:10.3g} {lo:12.6g} {up:12.6g} "
                  f"{lo / up:7.4f} {r.nit:5d} {r.verdict.value}", flush=True)


if __name__ == "__main__":
    main()
