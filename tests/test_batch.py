"""``tolerance batch`` and :mod:`tolerance.batch`: the records are the single commands'
reports, bad files are recorded, outputs are never overwritten, a SIGKILLed run resumes
with every file exactly once, local processes and a dask LocalCluster give byte-identical
records; the seed heuristics' progress callback.

Oracles: the single-file commands themselves (``tolerance <feature> FILE --json``, run
through :func:`tolerance.cli.main`, a different code path from the batch's), files
constructed with known defects, and counting paths in the results file.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from cli_helpers import run
from tolerance.batch import (RECORD_SCHEMA, ResultsFile, evaluate_file, evaluate_many,
                             expand_inputs, file_sha256, read_manifest, read_results,
                             summary_csv)
from tolerance.batch._run import iter_lines

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _usage(capsys, *argv):
    """A usage error: argparse exits 2 (no traceback); (code, stderr)."""
    with pytest.raises(SystemExit) as exc:
        run(capsys, *argv)
    return exc.value.code, capsys.readouterr().err


def _circle_text(rng, n=40, r=10.0, noise=1e-3, centre=(3.0, -2.0)):
    t = rng.uniform(0, 2 * np.pi, n)
    rr = r + rng.normal(0, noise, n)
    return "".join(f"{centre[0] + a:.6f},{centre[1] + b:.6f}\n"
                   for a, b in zip(rr * np.cos(t), rr * np.sin(t)))


def _rows(a):
    return "".join(",".join(f"{v:.6f}" for v in row) + "\n" for row in a)


def _files(tmp_path, count, *, n=40, seed=0):
    rng = np.random.default_rng(seed)
    d = tmp_path / "parts"
    d.mkdir(exist_ok=True)
    paths = []
    for i in range(count):
        p = d / f"p{i:03d}.csv"
        p.write_text(_circle_text(rng, n=n))
        paths.append(str(p))
    return paths


def _element_files(tmp_path):
    """One small file per feature, with shapes that each command evaluates."""
    rng = np.random.default_rng(5)
    n = 30
    x = rng.uniform(0, 10, n)
    t = rng.uniform(0, 2 * np.pi, n)
    z = rng.uniform(0, 10, n)
    u = rng.normal(size=(n, 3))
    u /= np.linalg.norm(u, axis=1)[:, None]
    e = rng.normal(0, 1e-3, n)
    data = {
        "circle": _circle_text(rng, n),
        "line": _rows(np.c_[x, 0.5 * x + 1 + e]),
        "plane": _rows(np.c_[x, z, 0.1 * x - 0.2 * z + e]),
        "sphere": _rows(5 * u + rng.normal(0, 1e-3, (n, 3))),
        "cylinder": _rows(np.c_[(4 + e) * np.cos(t), (4 + e) * np.sin(t), z]),
        "cone": _rows(np.c_[(2 + 0.3 * z + e) * np.cos(t), (2 + 0.3 * z + e) * np.sin(t), z]),
    }
    out = {}
    for feature, text in data.items():
        p = tmp_path / f"{feature}.csv"
        p.write_text(text)
        out[feature] = str(p)
    return out


# --------------------------------------------------------------------------- records

@pytest.mark.parametrize("feature", ["circle", "line", "plane", "sphere", "cone"])
def test_record_is_the_single_command_json(tmp_path, capsys, feature):
    path = _element_files(tmp_path)[feature]
    code, out, _ = run(capsys, feature, path, "--json")
    rec = evaluate_file(path, feature)
    assert rec["report"] == json.loads(out)
    assert rec["exit_code"] == code
    assert rec["error"] is None and rec["feature"] == feature
    assert rec["input_sha256"] == rec["report"]["input_sha256"] == file_sha256(path)
    assert set(rec) == {"schema", "path", "input_sha256", "feature", "exit_code", "error",
                        "report"}


@pytest.mark.parametrize("text, fragment", [
    ("", "empty"),
    ("1,2\n3,4,5\n6,7\n", "line 2"),
    ("1,2\n3,x\n5,6\n", "'x'"),
    ("1,0\n2,0\n3,0\n4,0\n", "collinear"),
])
def test_bad_input_recorded_as_the_single_command_reports_it(tmp_path, capsys, text,
                                                             fragment):
    p = tmp_path / "bad.csv"
    p.write_text(text)
    code, out, err = run(capsys, "circle", str(p))
    rec = evaluate_file(str(p), "circle")
    assert code == rec["exit_code"] == 3 and out == ""
    assert err.strip() == f"tolerance circle: error: {rec['error']['message']}"
    assert fragment in rec["error"]["message"].lower() or fragment in rec["error"]["message"]
    assert rec["report"] is None and rec["input_sha256"] == file_sha256(p)


def test_missing_file_record(tmp_path, capsys):
    p = str(tmp_path / "nope.csv")
    code, _, err = run(capsys, "plane", p)
    rec = evaluate_file(p, "plane")
    assert (rec["exit_code"], rec["error"]["kind"], rec["input_sha256"]) == \
        (code, "FileNotFoundError", None)
    assert err.strip() == f"tolerance plane: error: {rec['error']['message']}"


def test_auto_by_columns(tmp_path):
    files = _element_files(tmp_path)
    assert evaluate_file(files["circle"])["feature"] == "circle"
    assert evaluate_file(files["sphere"])["feature"] == "plane"
    assert evaluate_file(files["sphere"], auto={2: "circle", 3: "sphere"})["report"][
        "schema"] == "tolerance.sphere/1"
    four = tmp_path / "four.csv"
    four.write_text("1,2,3,4\n5,6,7,8\n9,1,2,3\n4,5,6,8\n")
    rec = evaluate_file(str(four))
    assert rec["exit_code"] == 3 and "4 columns" in rec["error"]["message"]
    with pytest.raises(ValueError, match="feature must be auto or one of"):
        evaluate_file(files["circle"], "ellipse")
    with pytest.raises(ValueError, match="not a feature of 2-column points"):
        evaluate_file(files["circle"], auto={2: "sphere"})


# --------------------------------------------------------------------------- inputs

def test_inputs_globs_folders_manifest(tmp_path):
    paths = _files(tmp_path, 3)
    (tmp_path / "parts" / "notes.md").write_text("x")
    (tmp_path / "parts" / ".hidden.csv").write_text("x")
    folder = expand_inputs([str(tmp_path / "parts")])
    assert folder == paths
    assert expand_inputs([str(tmp_path / "parts" / "p00[12].csv"), paths[1], paths[0]]) == \
        [paths[1], paths[2], paths[0]]
    assert expand_inputs([str(tmp_path / "**" / "p000.csv")]) == [paths[0]]
    with pytest.raises(ValueError, match="no file matches"):
        expand_inputs([str(tmp_path / "*.npy")])
    m = tmp_path / "list.csv"
    m.write_text("id,Path\n1,parts/p002.csv\n# skipped\n\n2," + paths[0] + "\n")
    assert read_manifest(str(m)) == [os.path.join(str(tmp_path), "parts/p002.csv"), paths[0]]
    assert expand_inputs([], manifest=str(m))[1] == paths[0]
    (tmp_path / "empty.csv").write_text("path\n")
    with pytest.raises(ValueError, match="lists no file"):
        read_manifest(str(tmp_path / "empty.csv"))


# --------------------------------------------------------------------------- CLI

def test_cli_run_goes_on_after_bad_files_and_writes_a_summary(tmp_path, capsys):
    paths = _files(tmp_path, 3)
    bad = tmp_path / "parts" / "p100.csv"
    bad.write_text("1,2\n3,x\n")
    out = tmp_path / "r.jsonl"
    code, stdout, err = run(capsys, "batch", str(tmp_path / "parts"), "--feature", "circle",
                            "--out", str(out))
    assert code == 3 and err == ""  # the largest exit code of the files; piped: no bar
    assert "4 files (4 evaluated, 0 already" in stdout
    recs = read_results(out)
    assert [r["path"] for r in recs] == [*paths, str(bad)]
    assert [r["exit_code"] for r in recs] == [0, 0, 0, 3]
    assert recs[3]["error"]["kind"] == "InvalidInputError" and recs[3]["report"] is None
    assert all(r["schema"] == RECORD_SCHEMA for r in recs)
    lines = (tmp_path / "r.summary.csv").read_text().splitlines()
    header = lines[0].split(",")
    assert header[:7] == ["path", "feature", "input_sha256", "n_points", "exit_code",
                          "error_kind", "error"]
    first = dict(zip(header, lines[1].split(",")))
    mzc = recs[0]["report"]["references"]["MZC"]
    assert float(first["MZC"]) == mzc["ront"] and first["MZC_verdict"] == mzc["verdict"]
    assert lines[4].startswith(f"{bad},circle,{file_sha256(bad)},,3,InvalidInputError,")


def test_cli_never_overwrites_without_resume_or_force(tmp_path, capsys):
    paths = _files(tmp_path, 2)
    out = tmp_path / "r.jsonl"
    out.write_text("precious\n")
    code, _, err = run(capsys, "batch", *paths, "--out", str(out))
    assert code == 3 and "exists; pass --resume" in err
    assert out.read_text() == "precious\n" and not (tmp_path / "r.summary.csv").exists()
    code, _, err = run(capsys, "batch", *paths, "--out", str(out), "--resume")
    assert code == 3 and "line 1 is not a tolerance.batch/1 record" in err
    assert out.read_text() == "precious\n"
    code, err = _usage(capsys, "batch", *paths, "--out", str(out), "--resume", "--force")
    assert code == 2 and "not allowed with argument" in err
    code, _, _ = run(capsys, "batch", *paths, "--out", str(out), "--force")
    assert code == 0 and len(read_results(out)) == 2
    code, _, err = run(capsys, "batch", *paths, "--out", paths[0], "--force")
    assert code == 2 and "an output never replaces an input" in err
    code, _, err = run(capsys, "batch", *paths, "--out", str(tmp_path / "o.jsonl"),
                       "--summary", str(tmp_path / "o.jsonl"))
    assert code == 2 and "every output needs a file of its own" in err
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    code, _, err = run(capsys, "batch", *paths, "--out", str(fifo), "--resume")
    assert code == 3 and "FIFO" in err
    code, err = _usage(capsys, "batch", "--out", str(tmp_path / "x.jsonl"))
    assert code == 2 and "give at least one INPUT" in err
    code, _, err = run(capsys, "batch", str(tmp_path / "*.npy"), "--out",
                       str(tmp_path / "x.jsonl"))
    assert code == 3 and "no file matches" in err
    assert not (tmp_path / "x.jsonl").exists()


def test_resume_repairs_a_torn_line_and_skips_what_is_done(tmp_path, capsys):
    paths = _files(tmp_path, 4)
    out = tmp_path / "r.jsonl"
    with ResultsFile(out, "new") as f:
        lines = [line for _, _, _, line in iter_lines(paths[:2], "circle")]
        for line in lines:
            f.append(line)
    torn = lines[0][: len(lines[0]) // 2]  # a write cut short by a kill
    with open(out, "ab") as fh:
        fh.write(torn)
    code, stdout, _ = run(capsys, "batch", *paths, "--feature", "circle", "--out", str(out),
                          "--resume")
    assert code == 0 and "4 files (2 evaluated, 2 already" in stdout
    data = out.read_bytes()
    assert data.startswith(b"".join(lines)) and torn not in data[len(b"".join(lines)):]
    assert [r["path"] for r in read_results(out)] == paths
    # a file whose content changed is evaluated again; its newer record follows
    with open(paths[0], "a") as fh:
        fh.write("3.1,-12.0\n")
    code, stdout, _ = run(capsys, "batch", *paths, "--feature", "circle", "--out", str(out),
                          "--resume")
    assert "4 files (1 evaluated, 3 already" in stdout
    recs = read_results(out)
    assert [r["path"] for r in recs] == [*paths, paths[0]]
    assert recs[-1]["input_sha256"] == file_sha256(paths[0]) != recs[0]["input_sha256"]
    summary = (tmp_path / "r.summary.csv").read_text().splitlines()
    assert len(summary) == 5 and summary[1].startswith(f"{paths[0]},circle,"
                                                       f"{file_sha256(paths[0])},41,")


def test_lost_worker_keeps_the_lines_written(tmp_path, capsys, monkeypatch):
    from concurrent.futures.process import BrokenProcessPool

    import tolerance.batch._run as batch_run
    paths = _files(tmp_path, 3)
    real = batch_run.iter_lines

    def dies_after_one(todo, *args, **kwargs):
        for i, item in enumerate(real(todo, *args, **kwargs)):
            if i == 1:
                raise BrokenProcessPool("a child process terminated abruptly")
            yield item

    monkeypatch.setattr(batch_run, "iter_lines", dies_after_one)
    out = tmp_path / "r.jsonl"
    code, _, err = run(capsys, "batch", *paths, "--feature", "circle", "--out", str(out))
    assert code == 3 and "a worker was lost (BrokenProcessPool" in err
    assert "1 of 3 files are in" in err and len(read_results(out)) == 1
    monkeypatch.setattr(batch_run, "iter_lines", real)
    code, stdout, _ = run(capsys, "batch", *paths, "--feature", "circle", "--out", str(out),
                          "--resume")
    assert code == 0 and "3 files (2 evaluated, 1 already" in stdout


def test_sigkill_halfway_then_resume_every_file_exactly_once(tmp_path):
    paths = _files(tmp_path, 60, n=30, seed=3)
    out = tmp_path / "r.jsonl"
    cmd = [sys.executable, "-m", "tolerance", "batch", str(tmp_path / "parts" / "*.csv"),
           "--feature", "circle", "--out", str(out), "--jobs", "2", "--no-progress"]
    env = {**os.environ, "PYTHONPATH": ROOT}
    proc = subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)
    deadline = time.monotonic() + 300
    try:
        while time.monotonic() < deadline and proc.poll() is None:
            if out.exists() and out.read_bytes().count(b"\n") >= 20:
                break
            time.sleep(0.02)
        assert proc.poll() is None, "the run ended before it could be killed"
        os.killpg(proc.pid, signal.SIGKILL)  # the command and its worker processes
    finally:
        proc.wait()
    before = out.read_bytes()
    done = before.count(b"\n")
    assert 20 <= done < 60
    rc = subprocess.run([*cmd, "--resume"], env=env, capture_output=True, text=True)
    assert rc.returncode == 0, rc.stderr
    assert f"60 files ({60 - done} evaluated, {done} already" in rc.stdout
    after = out.read_bytes()
    assert after.startswith(before[:before.rfind(b"\n") + 1])  # nothing written was lost
    recs = read_results(out)
    assert sorted(r["path"] for r in recs) == paths  # every file exactly once
    assert all(r["exit_code"] == 0 for r in recs)
    # the records of the killed and the resumed run are those of a run in one go
    assert {r["path"]: r for r in recs}[paths[7]] == evaluate_file(paths[7], "circle")


# --------------------------------------------------------------------------- parallel

def test_processes_and_dask_local_cluster_give_byte_identical_records(tmp_path):
    pytest.importorskip("distributed")
    from tolerance.batch import local_cluster
    paths = _files(tmp_path, 20, n=30, seed=11)
    paths.append(str(tmp_path / "missing.csv"))
    serial = {p: line for _, p, _, line in iter_lines(paths, "circle")}
    pooled = {p: line for _, p, _, line in iter_lines(paths, "circle", jobs=2)}
    with local_cluster(2, processes=False) as client:
        on_dask = {p: line for _, p, _, line in iter_lines(paths, "circle", client=client)}
        recs = list(evaluate_many(paths, "circle", client=client))
    assert pooled == serial and on_dask == serial
    assert [r["path"] for r in recs] == paths
    assert [json.dumps(r, separators=(",", ":"), ensure_ascii=False).encode() + b"\n"
            for r in recs] == [serial[p] for p in paths]


def test_cli_scheduler_local(tmp_path, capsys):
    pytest.importorskip("distributed")
    paths = _files(tmp_path, 4, n=30, seed=12)
    out = tmp_path / "r.jsonl"
    code, stdout, _ = run(capsys, "batch", *paths, "--feature", "circle", "--out", str(out),
                          "--scheduler", "local", "--jobs", "2")
    assert code == 0 and "4 files (4 evaluated" in stdout
    assert sorted(out.read_bytes().splitlines(keepends=True)) == \
        sorted(line for _, _, _, line in iter_lines(paths, "circle"))
    code, err = _usage(capsys, "batch", *paths, "--out", str(tmp_path / "o.jsonl"),
                       "--scheduler", "tcp://127.0.0.1:1", "--jobs", "2")
    assert code == 2 and "--jobs applies to local work" in err


def test_cli_unreachable_scheduler(tmp_path, capsys, monkeypatch):
    pytest.importorskip("distributed")
    import tolerance.cli._batch as batch
    monkeypatch.setattr(batch, "CONNECT_TIMEOUT", 0.5)
    paths = _files(tmp_path, 1)
    code, _, err = run(capsys, "batch", *paths, "--out", str(tmp_path / "o.jsonl"),
                       "--scheduler", "tcp://127.0.0.1:9")
    assert code == 3 and "--scheduler tcp://127.0.0.1:9: cannot connect" in err
    assert not (tmp_path / "o.jsonl").exists()


def test_plain_commands_do_not_import_dask_or_tqdm(tmp_path):
    p = _files(tmp_path, 1)[0]
    code = ("import sys; from tolerance.cli import main; rc = main(['circle', %r, '--json']);"
            "print(rc, sorted({m.split('.')[0] for m in sys.modules} & "
            "{'dask', 'distributed', 'tqdm'}))" % p)
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env={**os.environ, "PYTHONPATH": ROOT})
    assert res.stdout.splitlines()[-1] == "0 []", res.stderr


def test_progress_bar_only_when_asked_or_on_a_terminal(tmp_path, capsys):
    paths = _files(tmp_path, 2)
    code, _, err = run(capsys, "batch", *paths, "--out", str(tmp_path / "a.jsonl"))
    assert code == 0 and err == ""
    code, _, err = run(capsys, "batch", *paths, "--out", str(tmp_path / "b.jsonl"),
                       "--progress")
    assert code == 0 and "tolerance batch: 100%" in err and "2/2" in err


def test_summary_keeps_the_latest_record_per_path():
    a1 = {"path": "a", "feature": "line", "input_sha256": "1", "exit_code": 3,
          "error": {"kind": "InvalidInputError", "message": "a: empty"}, "report": None}
    a2 = {**a1, "input_sha256": "2", "exit_code": 0, "error": None,
          "report": {"n_points": 3, "references": {"MZ": {"evaluated": True,
                                                          "straightness": 0.1,
                                                          "verdict": "certified"}}}}
    assert summary_csv([a1, a2]).splitlines() == [
        "path,feature,input_sha256,n_points,exit_code,error_kind,error,MZ,MZ_verdict",
        "a,line,2,3,0,,,0.1,certified"]


# --------------------------------------------------------------------------- heuristics

@pytest.mark.parametrize("name", ["ga_circle", "pso_circle"])
def test_heuristic_progress_callback_sees_every_generation_and_changes_nothing(name):
    import tolerance.fitters as fitters
    func = getattr(fitters, name)
    t = np.linspace(0, 2 * np.pi, 24, endpoint=False)
    pts = np.c_[np.cos(t), np.sin(t)] * (1 + 0.01 * np.cos(3 * t))[:, None]
    calls = []
    res = func(pts, seed=4, progress=lambda g, n: calls.append((g, n)))
    total = len(res.history) - 1
    assert calls == [(g, total) for g in range(1, total + 1)]
    assert func(pts, seed=4) == res


def test_fitters_cli_progress_on_a_terminal(tmp_path, capsys, monkeypatch):
    import tolerance.cli._progress as progress
    p = _files(tmp_path, 1)[0]
    monkeypatch.setattr(progress, "_shown", lambda enabled: True)
    code, _, err = run(capsys, "circle", p, "--fitters", "ga,pso", "--seed", "1", "--json")
    assert code == 0 and "GA generations: 100%" in err and "20/20" in err
    assert "PSO generations: 100%" in err and "280/280" in err
