"""Helpers shared by the CLI tests."""

import contextlib
import io
import os
import shutil
import signal
import subprocess
from pathlib import Path

import pytest

from tolerance.cli import main


def run(capsys, *argv):
    """Run the CLI in-process; return (exit code, stdout, stderr)."""
    rc = main(list(argv))
    out, err = capsys.readouterr()
    return rc, out, err


def write(tmp_path, name, text):
    """Write a UTF-8 text file under tmp_path and return its path."""
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def issue_certificate(folder, name, text):
    """Write ``text`` to ``folder/name`` and run ``tolerance circle`` on it in-process with
    ``--certificate folder/cert.json`` (its printout discarded); (data, certificate) paths.

    For a module-scoped fixture: the tests take copies (:func:`copies`) and edit those."""
    data = write(folder, name, text)
    cert = folder / "cert.json"
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
        rc = main(["circle", str(data), "--certificate", str(cert)])
    assert rc == 0, rc
    return data, cert


def copies(tmp_path, *paths):
    """Copies of the files ``paths`` under ``tmp_path``, same names, same bytes."""
    return tuple(Path(shutil.copyfile(p, tmp_path / Path(p).name)) for p in paths)


def signed_zeros(doc) -> list:
    """Every ``-0.0`` in a parsed JSON document (no output may show a signed zero)."""
    if isinstance(doc, float):
        return [doc] if doc == 0 and str(doc).startswith("-") else []
    if isinstance(doc, dict):
        doc = list(doc.values())
    if isinstance(doc, list):
        return [z for v in doc for z in signed_zeros(v)]
    return []


#: a number printed as a negative zero: -0, -0.000, -0.0e+00 (not -0.001)
NEGATIVE_ZERO_TEXT = r"(?<![0-9.eE])-0(\.0*)?(e[+-]?0+)?(?![0-9.])"


def print_in_chromium(page, pdf, timeout=120) -> int:
    """Print the HTML file ``page`` to ``pdf`` with headless Chromium; its exit code.

    No pipes (Chromium's helper processes would hold them open past a timeout) and a
    session of its own, so that a timeout kills every process it started (and fails the
    test)."""
    proc = subprocess.Popen(["chromium", "--headless", "--no-sandbox", "--disable-gpu",
                             "--no-pdf-header-footer", f"--print-to-pdf={pdf}", page.as_uri()],
                            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        return proc.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
        pytest.fail(f"headless Chromium did not print the page within {timeout} s")
