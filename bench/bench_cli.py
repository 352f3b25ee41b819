"""Benchmark: the ``tolerance`` command as a whole process, against processes measured in
the same run.

Usage: ``python bench/bench_cli.py [--sizes 1e6] [--repeat 3] [--keep DIR]``

What is timed (wall time of a fresh process, best of ``--repeat``, the runs of a method and
of its baseline alternated so that both see the same load on a shared machine) and its
peak resident memory (``/usr/bin/time -f %M``, else ``getrusage(RUSAGE_CHILDREN)`` of a
fresh wrapper process):

* ``tolerance circle FILE.csv --json`` on a noisy full circle of n points written as
  decimal text (9 digits after the point), against a process that only imports pandas and
  reads the same file with ``pandas.read_csv`` (target: <= 3x);
* its peak RSS against the float array (n x 2 x 8 bytes) plus the interpreter: the peak of
  a process that imports every module the command imports and reads nothing (target:
  (peak - interpreter) <= 3x the array);
* ``tolerance --version`` and ``tolerance --help`` against ``python -c "import numpy"``
  (target: <= 2x);
* in-process, for the record: ``read_points`` on the CSV and the bench/ baseline (one
  numpy radii pass, ``bench/_baseline.py``) on its array.

With two sizes or more, the growth of time and memory from one size to the next is
printed (linear: the ratio of the sizes).
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from _baseline import baseline_seconds

PY = sys.executable
TIME = "/usr/bin/time" if os.path.exists("/usr/bin/time") else None


def write_data(folder: Path, n: int, seed: int = 0) -> tuple[Path, np.ndarray]:
    rng = np.random.default_rng(seed)
    t = rng.uniform(0, 2 * np.pi, n)
    r = 10 + 1e-3 * np.cos(5 * t) + rng.normal(0, 2e-4, n)
    P = np.column_stack([250.0 + r * np.cos(t), -40.0 + r * np.sin(t)])
    path = folder / f"circle_{n}.csv"
    if not path.exists():
        np.savetxt(path, P, fmt="%.9f", delimiter=",", header="x,y", comments="")
    return path, np.loadtxt(path, delimiter=",", skiprows=1) if n <= 10_000 else P


def run(cmd) -> tuple[float, int]:
    """(wall seconds, peak RSS in bytes) of one fresh process running ``cmd``."""
    with tempfile.NamedTemporaryFile("r", suffix=".txt") as out:
        full = [TIME, "-f", "%M", "-o", out.name, *cmd] if TIME else cmd
        t0 = time.perf_counter()
        done = subprocess.run(full, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        wall = time.perf_counter() - t0
        if done.returncode not in (0, 4):  # 4: a reference not certified (still a full run)
            raise SystemExit(f"{cmd} failed ({done.returncode}): {done.stderr.decode()[-400:]}")
        if TIME:
            rss = int(out.read().strip().splitlines()[-1]) * 1024
        else:  # pragma: no cover - no /usr/bin/time
            rss = _rss_via_wrapper(cmd)
    return wall, rss


def _rss_via_wrapper(cmd) -> int:
    code = ("import resource, subprocess, sys; subprocess.run(sys.argv[1:], "
            "stdout=subprocess.DEVNULL); "
            "print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)")
    got = subprocess.run([PY, "-c", code, *cmd], capture_output=True, text=True)
    return int(got.stdout.strip()) * 1024


def paired(cmd_a, cmd_b, repeat: int):
    """Best (time, rss) of ``cmd_a`` and of ``cmd_b``, their runs alternated."""
    a, b = [], []
    for _ in range(repeat):
        a.append(run(cmd_a))
        b.append(run(cmd_b))
    return min(a), min(b)


def _seconds(fn) -> float:
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def _pyarrow_floats(raw: bytes):
    from tolerance.io import _fast

    body = raw.index(b"\n") + 1  # after the header line
    return _fast._floats(raw, body, raw.count(b"\n", body), 2, ",")


def _pandas_floats(raw: bytes):
    import io

    import pandas

    return pandas.read_csv(io.BytesIO(raw)).to_numpy()


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sizes", default="1e6", help="comma-separated point counts")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--keep", metavar="DIR", help="keep the data files in DIR")
    opt = ap.parse_args()
    sizes = [int(float(s)) for s in opt.sizes.split(",")]
    folder = Path(opt.keep or tempfile.mkdtemp(prefix="bench_cli_"))
    folder.mkdir(parents=True, exist_ok=True)
    tol = [PY, "-m", "tolerance"]
    print(f"bench_cli: python {sys.version.split()[0]}, {os.cpu_count()} cores, "
          f"RSS by {'/usr/bin/time' if TIME else 'getrusage'}; best of {opt.repeat}, paired")

    (tv, _), (tn, _) = paired(tol + ["--version"], [PY, "-c", "import numpy"], opt.repeat)
    (th, _), _ = paired(tol + ["--help"], [PY, "-c", "import numpy"], opt.repeat)
    print(f"tolerance --version {tv * 1e3:7.0f} ms   --help {th * 1e3:5.0f} ms   "
          f"import numpy {tn * 1e3:5.0f} ms   ratios {tv / tn:.2f}x / {th / tn:.2f}x "
          f"(target <= 2x)")

    imports = ("import pyarrow, pyarrow.csv, tolerance.cli._circle, tolerance.report, "
               "reference.solvers")
    (_, rss_interp), _ = paired([PY, "-c", imports], [PY, "-c", "pass"], 1)
    (ta, _), (tpi, _) = paired([PY, "-c", "import pyarrow.csv"], [PY, "-c", "import pandas"],
                               opt.repeat)
    print(f"import pyarrow.csv {ta * 1e3:5.0f} ms   import pandas {tpi * 1e3:5.0f} ms "
          f"(fresh processes)")
    rows = []
    for n in sizes:
        path, P = write_data(folder, n)
        pandas_read = [PY, "-c", f"import pandas; pandas.read_csv({str(path)!r})"]
        (tc, rc), (tp, _) = paired(tol + ["circle", str(path), "--json"], pandas_read,
                                   opt.repeat)
        array = n * 2 * 8
        extra = (rc - rss_interp) / array
        t0 = time.perf_counter()
        import tolerance

        ps = tolerance.read_points(path)
        tr = time.perf_counter() - t0
        tb = baseline_seconds(ps.values)
        del ps
        with open(path, "rb") as fh:
            raw = fh.read()
        tpa = min(_seconds(lambda: _pyarrow_floats(raw)) for _ in range(opt.repeat))
        tpd = min(_seconds(lambda: _pandas_floats(raw)) for _ in range(opt.repeat))
        del raw
        rows.append((n, tc, rc))
        print(f"n={n:>9,}  circle --json {tc:7.2f} s  pandas import+read_csv {tp:5.2f} s  "
              f"ratio {tc / tp:5.2f}x (target <= 3x)")
        print(f"{'':13}peak RSS {rc / 2**20:7.0f} MiB  interpreter {rss_interp / 2**20:5.0f} MiB"
              f"  array {array / 2**20:5.1f} MiB  (peak - interpreter) / array "
              f"{extra:5.2f}x (target <= 3x)")
        print(f"{'':13}read_points {tr:5.2f} s = {tr / tb:6.0f}x one numpy pass "
              f"({tb * 1e3:.1f} ms, bench/_baseline.py)")
        print(f"{'':13}floats alone: pyarrow (tolerance's reader) {tpa:5.2f} s, pandas.read_csv "
              f"{tpd:5.2f} s, after their imports")
    for (n0, t0_, r0), (n1, t1, r1) in zip(rows, rows[1:]):
        print(f"{n0:,} -> {n1:,} points ({n1 / n0:.0f}x): time {t1 / t0_:.1f}x, "
              f"memory above the interpreter {(r1 - rss_interp) / (r0 - rss_interp):.1f}x")
    if not opt.keep:
        shutil.rmtree(folder, ignore_errors=True)


if __name__ == "__main__":
    main()
