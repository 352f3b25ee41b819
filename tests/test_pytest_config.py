"""The test configuration itself (``pyproject.toml``, ``conftest.py``): the suite runs on
parallel workers by default, in one process with ``-n 0`` or ``-p no:xdist``, and ``-n auto``
counts the CPUs this process may use.

Workers that collect different test ids are an error of pytest-xdist itself ("Different
tests were collected between gw0 and gw1"): every default run checks that collection is
deterministic.
"""

import importlib.util
import os
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def _root_conftest():
    spec = importlib.util.spec_from_file_location("_root_conftest", ROOT / "conftest.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_default_run_is_parallel_and_keeps_a_file_on_one_worker():
    ini = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    addopts = ini["tool"]["pytest"]["ini_options"]["addopts"]
    assert addopts[addopts.index("-n") + 1] == "auto"
    assert addopts[addopts.index("--dist") + 1] == "loadfile"
    extra = ini["project"]["optional-dependencies"]["test"]
    assert any(d.startswith("pytest-xdist") for d in extra)


def test_auto_is_the_cpus_this_process_may_use(monkeypatch):
    hook = _root_conftest().pytest_xdist_auto_num_workers
    monkeypatch.delenv("PYTEST_XDIST_AUTO_NUM_WORKERS", raising=False)
    expected = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") \
        else os.cpu_count()
    assert hook(None) == expected >= 1
    monkeypatch.setenv("PYTEST_XDIST_AUTO_NUM_WORKERS", "3")
    assert hook(None) == 3


@pytest.mark.parametrize("flag", [["-p", "no:xdist"], ["-n", "0"]])
def test_one_process_runs_need_one_flag(flag):
    # collects the repository's conftest.py alone (no tests: exit 5), so that only the root
    # hooks load (and no hypothesis: quick); an option of addopts unknown without xdist
    # would be a usage error (exit 4)
    proc = subprocess.run([sys.executable, "-m", "pytest", *flag, "-p", "no:cacheprovider",
                           "-p", "no:hypothesispytest", "-q", "conftest.py"], cwd=ROOT, capture_output=True, text=True,
                          timeout=120, env={**os.environ, "PYTEST_ADDOPTS": ""})
    assert proc.returncode == 5, proc.stdout + proc.stderr
    assert "no tests ran" in proc.stdout and "unrecognized arguments" not in proc.stderr
