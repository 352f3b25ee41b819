"""Benchmark: the Sanger/APEX network of seed 001 at the published thresholds, against TLS.

Accuracy AND time per fit, measured in the same run (STYLE.md 14, 19): the baseline is the
TLS conic, ``fit_ellipse(points, "tls")`` (one eigen-decomposition of the 6 x 6 scatter
matrix), and every angle is against the minor eigenvector of ``R`` from
``numpy.linalg.eigh`` on the normalised coordinates.

Data (the acceptance sets of tests/test_sanger.py): 20 random full ellipses (semi-axes
326 and 326/q, q in [1, 1.5], noise 0.05-0.5 px, 300 points) and 20 drill-like margins
(two opposite arcs of 100-130 degrees, 400 points).  Rows: the inverse variant (default)
in batch and online form, the network as published (``variant="published"``), and the
transformed-matrix alternative ``c I - R`` (``c = trace(R/n)``, batch power iteration with
the same eps2 rule) that we measured and did not adopt.  Then the separation
``lambda_5 / lambda_6`` on the issue's cases, a 40-degree arc and collinear points.

    python bench/bench_sanger.py [--quick]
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

from tolerance.ellipse import fit_ellipse  # noqa: E402
from tolerance.fitters import sanger_ellipse  # noqa: E402
from test_sanger import (_ellipse, angle, drill_margin, eigh_reference,  # noqa: E402
                         full_ellipse)


def _timed(f, repeat=1):
    best, out = np.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = f()
        best = min(best, time.perf_counter() - t0)
    return out, best


def _shifted_power(points, eps2=1e-4, max_epochs=20000):
    """The alternative: the principal eigenvector of c I - R/n by power iteration (the
    batch Oja step with eta = 1) from a seeded random start, stopped by the eps2 rule."""
    p = np.asarray(points, dtype=float)
    q = p - p.mean(axis=0)
    q /= np.sqrt(np.mean(np.sum(q * q, axis=1)))
    x, y = q[:, 0], q[:, 1]
    W = np.column_stack([x * x, x * y, y * y, x, y, np.ones_like(x)])
    Rm = W.T @ W / len(W)
    M = np.trace(Rm) * np.eye(6) - Rm
    v = np.random.default_rng(0).uniform(-1, 1, 6)
    v /= np.linalg.norm(v)
    for t in range(1, max_epochs + 1):
        new = M @ v
        new /= np.linalg.norm(new)
        done = np.linalg.norm(new - v) < eps2
        v = new
        if done:
            break
    return v, t


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="5 data sets per family")
    args = ap.parse_args(argv)
    k = 5 if args.quick else 20
    print(f"{'data':<14} {'method':<26} {'ok':>6} {'median angle':>13} {'max angle':>10} "
          f"{'time/fit':>10} {'x TLS':>8}")
    for name, make in (("full ellipse", full_ellipse), ("drill margin", drill_margin)):
        sets = [make(s) for s in range(k)]
        refs = [eigh_reference(p)[1] for p in sets]
        tls_t = np.mean([_timed(lambda p=p: fit_ellipse(p, "tls"), 5)[1] for p in sets])
        rows = [
            ("TLS (eigh, baseline)", None, 1e-6),
            ("inverse, batch", dict(mode="batch"), 1e-6),
            ("inverse, online", dict(mode="online"), 1e-4),
            ("published, batch", dict(mode="batch", variant="published"), 1e-6),
        ]
        for label, kw, tol in rows:
            if kw is None:
                print(f"{name:<14} {label:<26} {'':>6} {'':>13} {'':>10} "
                      f"{tls_t * 1e3:>8.3f}ms {1.0:>8.1f}")
                continue
            ok, angles, times = 0, [], []
            for s, (p, u) in enumerate(zip(sets, refs)):
                res, dt = _timed(lambda p=p, s=s: sanger_ellipse(p, seed=s, **kw))
                a = angle(res.coefficients_fit, u)
                ok += res.converged and a < tol
                angles.append(a)
                times.append(dt)
            print(f"{name:<14} {label:<26} {ok:>3}/{k:<2} {np.median(angles):>13.2e} "
                  f"{max(angles):>10.2e} {np.mean(times) * 1e3:>8.2f}ms "
                  f"{np.mean(times) / tls_t:>8.0f}")
        ok, angles, eps = 0, [], []
        for p, u in zip(sets, refs):
            v, t = _shifted_power(p)
            a = angle(v, u)
            ok += a < 1e-6
            angles.append(a)
            eps.append(t)
        print(f"{name:<14} {'c I - R (not adopted)':<26} {ok:>3}/{k:<2} "
              f"{np.median(angles):>13.2e} {max(angles):>10.2e}   median {int(np.median(eps))} "
              "epochs")
    print("\nseparation lambda_5 / lambda_6 (eigh) and what the network reports (batch, seed 0)")
    cases = []
    for b in (322.0, 300.0):
        cases.append((f"issue 326/{int(b)}", _ellipse(300, np.random.default_rng(0), 326.0, b,
                                                      0.0, (350.0, 276.0), 0.2)))
    cases.append(("40-degree arc", _ellipse(300, np.random.default_rng(0), 326.0, 322.0, 0.0,
                                            (350.0, 276.0), 0.5, arcs=((70, 110),))))
    s = np.linspace(0.0, 10.0, 50)
    cases.append(("collinear", np.c_[3 + s, 1 - 2 * s]))
    for label, p in cases:
        lam, _ = eigh_reference(p)
        res = sanger_ellipse(p, seed=0, mode="batch", max_epochs=200)
        ex = dict(res.extra)
        # collinear: lambda_4 = lambda_5 = lambda_6 = 0 up to rounding, the ratio is 0/0
        ratio = lam[1] / lam[0] if lam[1] > 1e-12 * lam[-1] else float("nan")
        print(f"{label:<16} eigh {ratio:>11.4g}  network {ex['separation']:>11.4g}  "
              f"kappa {ex['contraction']:.3g}  bound {ex['angle_bound']:.2e}  "
              f"converged {res.converged}")


if __name__ == "__main__":
    main()
