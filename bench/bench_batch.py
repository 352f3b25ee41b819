"""tolerance batch: throughput of --jobs 2 against --jobs 1, a SIGKILLed run resumed, and a
dask LocalCluster against the local run, on generated files (docs/batch.md).

Baseline: this script's ratios are between runs of the same command on the same files in the
same session (``--jobs 2`` files/s over ``--jobs 1`` files/s); they are not ratios to the
numpy pass of the other ``bench/`` scripts, because what is measured is the parallel
machinery, not a solver.  Every run is a whole ``tolerance batch`` process (imports, worker
start-up, reading, the four certified circles, appending and fsyncing each line).

Checks (printed, and the script exits 1 when one fails):

* ``--jobs 2`` at >= 1.7x the throughput of ``--jobs 1`` (on a shared machine the ratio is
  noisy: the load average before and after each run is printed with it, and the CPU time
  each run obtained, so that a ratio limited by the machine's other load, CPU/wall well
  below the number of jobs, can be told from one limited by the code, CPU per file
  growing with the jobs);
* a ``--jobs 2`` run killed with SIGKILL (the command and its workers) once half the lines
  are written, then ``--resume``d: every file exactly once, the lines written before the
  kill kept byte for byte, every line equal to the ``--jobs 1`` run's line of that file;
* ``--scheduler local --jobs 2`` (a dask LocalCluster of 2 worker processes): every line
  byte-identical to the ``--jobs 1`` run's.

Run: ``python bench/bench_batch.py [--files 2000] [--points 1000] [--keep DIR]``.
"""

from __future__ import annotations

import argparse
import os
import resource
import shutil
import signal
import subprocess
import sys
import tempfile
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def make_files(folder, count, points, seed=20261218):
    """``count`` CSV files of ``points`` noisy circle points (6 decimals, centres and radii
    varying, a third of them arcs of 120 to 300 degrees)."""
    rng = np.random.default_rng(seed)
    os.makedirs(folder, exist_ok=True)
    for i in range(count):
        span = 2 * np.pi if i % 3 else rng.uniform(2 * np.pi / 3, 5 * np.pi / 3)
        t = rng.uniform(0, span, points)
        r = rng.uniform(5, 50)
        rr = r * (1 + 1e-4 * np.cos(3 * t)) + rng.normal(0, 1e-3, points)
        cx, cy = rng.uniform(-100, 100, 2)
        np.savetxt(os.path.join(folder, f"part{i:05d}.csv"),
                   np.c_[cx + rr * np.cos(t), cy + rr * np.sin(t)], delimiter=",",
                   fmt="%.6f")


def command(folder, out, *extra):
    return [sys.executable, "-m", "tolerance", "batch", os.path.join(folder, "*.csv"),
            "--feature", "circle", "--out", out, "--no-progress", *extra]


def _env():
    return {**os.environ, "PYTHONPATH": ROOT + os.pathsep + os.environ.get("PYTHONPATH", "")}


def timed(cmd):
    """``(wall seconds, CPU seconds of the command and every process below it, 1-minute
    load averages before/after)``.

    The CPU time of the worker processes (children of a forkserver or of dask nannies,
    which the command does not wait for) is sampled every 0.2 s with psutil: a process's
    last 0.2 s before it exits may be missed.  Without psutil only the command's own and
    its waited-for children's time is counted.
    """
    try:
        import psutil
    except ImportError:
        psutil = None
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    load0 = os.getloadavg()[0]
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, env=_env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)
    seen = {}
    if psutil is not None:
        root = psutil.Process(proc.pid)
        while proc.poll() is None:
            try:
                for p in [root, *root.children(recursive=True)]:
                    t = p.cpu_times()
                    seen[p.pid] = t.user + t.system
            except psutil.Error:
                pass
            time.sleep(0.2)
    _, err = proc.communicate()
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if proc.returncode != 0:
        sys.exit(f"{' '.join(cmd)}: exit {proc.returncode}\n{err}")
    waited = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, max(waited, sum(seen.values())), (load0, os.getloadavg()[0])


def lines_by_path(path):
    import json
    out = {}
    with open(path, "rb") as fh:
        for line in fh:
            p = json.loads(line)["path"]
            out.setdefault(p, []).append(line)
    return out


def kill_halfway(folder, out, count):
    """Start a --jobs 2 run, SIGKILL it (and its workers) at half the lines; the bytes
    written then."""
    proc = subprocess.Popen(command(folder, out, "--jobs", "2"), env=_env(),
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    try:
        while proc.poll() is None:
            if os.path.exists(out):
                with open(out, "rb") as fh:
                    if fh.read().count(b"\n") >= count // 2:
                        break
            time.sleep(0.05)
        if proc.poll() is not None:
            sys.exit("the run ended before it was killed")
        os.killpg(proc.pid, signal.SIGKILL)
    finally:
        proc.wait()
    with open(out, "rb") as fh:
        return fh.read()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--files", type=int, default=2000)
    ap.add_argument("--points", type=int, default=1000)
    ap.add_argument("--keep", metavar="DIR", help="work in DIR and keep it")
    ap.add_argument("--no-dask", action="store_true")
    a = ap.parse_args()
    work = a.keep or tempfile.mkdtemp(prefix="bench_batch.")
    folder = os.path.join(work, "parts")
    failures = []
    try:
        t0 = time.perf_counter()
        make_files(folder, a.files, a.points)
        print(f"{a.files} files of {a.points} points in {folder} "
              f"({time.perf_counter() - t0:.1f} s to write); {os.cpu_count()} cores")
        print(f"{'run':<34} {'wall s':>8} {'files/s':>8} {'ratio':>6} {'CPU s':>8} "
              f"{'CPU/wall':>8} {'load before/after':>18}")
        runs = {}
        for name, extra in (("--jobs 1", ("--jobs", "1")), ("--jobs 2", ("--jobs", "2"))):
            out = os.path.join(work, f"jobs{extra[1]}.jsonl")
            if os.path.exists(out):
                os.unlink(out)
            runs[name] = (out, *timed(command(folder, out, *extra)))
        base = a.files / runs["--jobs 1"][1]
        for name, (out, wall, cpu, load) in runs.items():
            print(f"{name:<34} {wall:8.1f} {a.files / wall:8.2f} {a.files / wall / base:6.2f} "
                  f"{cpu:8.1f} {cpu / wall:8.2f} {load[0]:8.2f}/{load[1]:<8.2f}")
        ratio = runs["--jobs 1"][1] / runs["--jobs 2"][1]
        ref = lines_by_path(runs["--jobs 1"][0])
        if ratio < 1.7:
            failures.append(f"--jobs 2 throughput {ratio:.2f}x --jobs 1 (< 1.7x)")
        if lines_by_path(runs["--jobs 2"][0]) != ref:
            failures.append("--jobs 2 lines differ from --jobs 1")

        out = os.path.join(work, "killed.jsonl")
        if os.path.exists(out):
            os.unlink(out)
        written = kill_halfway(folder, out, a.files)
        complete = written[:written.rfind(b"\n") + 1]
        torn = len(written) - len(complete)
        n_done = complete.count(b"\n")
        wall, cpu, load = timed(command(folder, out, "--jobs", "2", "--resume"))
        with open(out, "rb") as fh:
            data = fh.read()
        got = lines_by_path(out)
        once = sorted(got) == sorted(ref) and all(len(v) == 1 for v in got.values())
        same = once and all(got[p] == ref[p] for p in ref)
        print(f"{'SIGKILL at half, then --resume':<34} {wall:8.1f} "
              f"{(a.files - n_done) / wall:8.2f} {'':>6} {cpu:8.1f} {cpu / wall:8.2f} "
              f"{load[0]:8.2f}/{load[1]:<8.2f}")
        print(f"  killed after {n_done} complete lines (+{torn} bytes of a torn "
              f"line); after --resume: {len(got)} paths, every file exactly once: {once}; "
              f"lines before the kill kept byte for byte: {data.startswith(complete)}; "
              f"every line equal to --jobs 1: {same}")
        if not (once and same and data.startswith(complete)):
            failures.append("kill and resume")

        if not a.no_dask:
            out = os.path.join(work, "dask.jsonl")
            if os.path.exists(out):
                os.unlink(out)
            wall, cpu, load = timed(command(folder, out, "--scheduler", "local", "--jobs", "2"))
            identical = lines_by_path(out) == ref
            print(f"{'--scheduler local --jobs 2 (dask)':<34} {wall:8.1f} "
                  f"{a.files / wall:8.2f} {a.files / wall / base:6.2f} {cpu:8.1f} "
                  f"{cpu / wall:8.2f} {load[0]:8.2f}/{load[1]:<8.2f}")
            print(f"  every line byte-identical to --jobs 1: {identical}")
            if not identical:
                failures.append("dask lines differ from --jobs 1")
        (_, w1, c1, _), (_, w2, c2, _) = runs["--jobs 1"], runs["--jobs 2"]
        print(f"--jobs 2 / --jobs 1 throughput: {ratio:.2f}x (target >= 1.7x); CPU per "
              f"file {c1 / a.files * 1e3:.0f} / {c2 / a.files * 1e3:.0f} ms; CPU obtained "
              f"(CPU/wall) {c1 / w1:.2f} / {c2 / w2:.2f} cores: throughput per CPU-second "
              f"obtained, --jobs 2 over --jobs 1: {(a.files / c2) / (a.files / c1):.2f}")
    finally:
        if not a.keep:
            shutil.rmtree(work, ignore_errors=True)
    for f in failures:
        print("FAILED:", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
