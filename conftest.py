"""Repository-level pytest hooks: how many parallel workers, and one-process runs.

``pyproject.toml`` runs the suite on parallel workers (pytest-xdist: ``-n auto --dist
loadfile`` in ``addopts``, so that ``pip install ".[test]" && pytest`` stays the command).
This file is loaded for every test path of the repository (``tests/conftest.py`` only for
``tests/``) and does two things:

- ``-n auto`` means the CPUs this process may run on (``os.sched_getaffinity``), or
  ``$PYTEST_XDIST_AUTO_NUM_WORKERS`` when set.  xdist itself asks psutil first, which counts
  the host's physical cores: 1 on a 2-vCPU runner with hyper-threading, 64 in a container
  limited to 2 CPUs of a large host.
- ``pytest -p no:xdist`` (or xdist not installed) runs everything in one process, for
  debugging: the ``-n`` and ``--dist`` options of ``addopts`` are then accepted and ignored
  (``-n 0`` does the same with xdist loaded).

And one fixture: the doctests' ``tempfile.mkdtemp()`` folders go into the test's own
``tmp_path`` (pytest keeps the last three runs' and removes older ones), not into ``/tmp``
where nothing would ever remove them.
"""

import os
import tempfile

import pytest


def pytest_addoption(parser, pluginmanager):
    if pluginmanager.has_plugin("xdist"):
        return
    group = parser.getgroup("xdist", "pytest-xdist is not loaded: one process")
    # _addoption: a short lowercase option is reserved to plugins (xdist registers it so)
    group._addoption("-n", "--numprocesses", dest="numprocesses", default=None,
                    help="ignored: pytest-xdist is not loaded (-p no:xdist)")
    group._addoption("--dist", dest="dist", default="no",
                    help="ignored: pytest-xdist is not loaded (-p no:xdist)")


@pytest.hookimpl(optionalhook=True)  # a hook of xdist's: unknown without it
def pytest_xdist_auto_num_workers(config):
    env = os.environ.get("PYTEST_XDIST_AUTO_NUM_WORKERS")
    if env:
        return max(1, int(env))
    affinity = getattr(os, "sched_getaffinity", None)
    return max(1, len(affinity(0)) if affinity is not None else os.cpu_count() or 1)


@pytest.fixture(autouse=True)
def _doctest_temporary_files(request):
    """A doctest's temporary files under its ``tmp_path`` (``tempfile.tempdir`` set there)."""
    if not isinstance(request.node, pytest.DoctestItem):
        yield
        return
    tmp = request.getfixturevalue("tmp_path")
    old, tempfile.tempdir = tempfile.tempdir, str(tmp)
    try:
        yield
    finally:
        tempfile.tempdir = old
