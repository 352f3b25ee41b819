"""The command line never destroys a file and never shows a traceback for bad input.

Outputs (docs/cli.md, "Output files"): a new name, or an existing regular file only with
--force; never an input, one file per output, checked before the work and written together
after it.  Every case below pins one reproducer; ``test_output_target_matrix`` runs every
output option of the first subcommands against every kind of target, and
``test_an_existing_output_needs_force`` every output option of every other subcommand
against an existing file with and without --force, and both check, by hashing every file in
the directory before and after, that nothing but the requested outputs changed.
"""

from __future__ import annotations

import hashlib
import json
import os
import stat
import struct
import time
import zlib
from pathlib import Path

import numpy as np
import pytest

from tolerance.cli import EXIT_INVALID_INPUT, EXIT_NOT_CERTIFIED, EXIT_OK, EXIT_USAGE, main
from cli_helpers import copies, issue_certificate


def run(capsys, *argv):
    """(exit code, stdout, stderr); a usage error from argparse counts as its exit code."""
    try:
        rc = main([str(a) for a in argv])
    except SystemExit as exc:
        rc = exc.code
    out, err = capsys.readouterr()
    assert "Traceback" not in err, err
    return rc, out, err


def snapshot(root: Path) -> dict:
    """Every entry under ``root``: kind and content hash (regular files), link target
    (symbolic links), kind (FIFOs, directories)."""
    out = {}
    for dirpath, dirnames, filenames in os.walk(root):
        for name in dirnames + filenames:
            p = Path(dirpath) / name
            st = os.lstat(p)
            rel = str(p.relative_to(root))
            if stat.S_ISLNK(st.st_mode):
                out[rel] = ("link", os.readlink(p))
            elif stat.S_ISREG(st.st_mode):
                out[rel] = ("file", hashlib.sha256(p.read_bytes()).hexdigest(), st.st_ino)
            elif stat.S_ISFIFO(st.st_mode):
                out[rel] = ("fifo",)
            elif stat.S_ISDIR(st.st_mode):
                out[rel] = ("dir",)
            else:  # pragma: no cover
                out[rel] = ("other", st.st_mode)
    return out


def changed(before: dict, after: dict) -> set:
    return {k for k in before.keys() | after.keys() if before.get(k) != after.get(k)}


# --------------------------------------------------------------------------- data

def circle_csv(n=12, r=10.0, dr=0.01):
    t = 2 * np.pi * np.arange(n) / n
    rr = r + dr * (-1.0) ** np.arange(n)
    return "".join(f"{5 + a * np.cos(b):.6f},{3 + a * np.sin(b):.6f}\n" for a, b in zip(rr, t))


def line_csv():
    return "".join(f"{i},{0.01 * (-1) ** i}\n" for i in range(10))


def plane_csv():
    return "".join(f"{x},{y},{0.01 * (-1) ** (x + y)}\n" for x in range(4) for y in range(4))


def drill_points(d: Path):
    """Margin and cutting-edge point files of a circular drill (radius 100 about (150, 150),
    edges at y = 150 +- 50), in pixel coordinates."""
    t = np.radians(np.r_[np.linspace(160, 330, 40), np.linspace(-20, 150, 40)])
    margin = np.c_[150 + 100 * np.cos(t), 150 + 100 * np.sin(t)]
    s = np.linspace(2, 60, 20)
    c = 100 * np.cos(np.radians(30))
    e1 = np.c_[150 - c + s, 150 + 50 + 0 * s]
    e2 = np.c_[150 + c - s, 150 - 50 + 0 * s]
    files = []
    for name, arr in (("m.csv", margin), ("e1.csv", e1), ("e2.csv", e2)):
        np.savetxt(d / name, arr, delimiter=",", fmt="%.9f")
        files.append(d / name)
    return files


_DRILL_PNG: list = []  # the rendered image's bytes, once per process (seeded: the same)


def drill_png(path: Path):
    """A rendered drill tip (seeded noise) at ``path``: rendered by the first call, the
    same bytes copied by the others (15 matrix cases read it)."""
    if not _DRILL_PNG:
        from tolerance.drill import render_drill, save_rendered
        r = render_drill(width=220, height=220, center=(110, 110), semi_axes=(90, 90),
                         offset=18, chisel=8, corner_radii=(4, 4), noise=0.5)
        save_rendered(r, path)
        _DRILL_PNG.append(path.read_bytes())
    else:
        path.write_bytes(_DRILL_PNG[0])


SYNTH = ["--size", "120", "120", "--center", "60", "60", "--semi-axes", "50", "50",
         "--offset", "10", "--chisel", "5", "--corner-radii", "2", "2"]

# subcommand -> (make inputs in a directory -> argv without outputs, input file names,
#                {output option: extension}, extra argv needed by the outputs, exit code)
COMMANDS = {
    "circle": (lambda d: ["circle", _w(d, "pts.csv", circle_csv())], ["pts.csv"],
               {"--certificate": ".json", "--html": ".html", "--plot": ".png"},
               ["--fitters", "ga", "--seed", "1"], EXIT_OK),
    "line": (lambda d: ["line", _w(d, "pts.csv", line_csv())], ["pts.csv"],
             {"--certificate": ".json"}, [], EXIT_OK),
    "plane": (lambda d: ["plane", _w(d, "pts.csv", plane_csv())], ["pts.csv"],
              {"--certificate": ".json"}, [], EXIT_OK),
    "drill-synthesize": (lambda d: ["drill", *SYNTH], [],
                         {"--synthesize": ".png", "--truth": ".json"}, [], EXIT_OK),
    "drill-image": (lambda d: ["drill", "--image", _png(d / "tip.png")], ["tip.png"],
                    {"--plot": ".png"}, [], EXIT_OK),
    "drill-points": (lambda d: ["drill", *_points_argv(d)], ["m.csv", "e1.csv", "e2.csv"],
                     {"--plot": ".png"}, [], EXIT_OK),
}


def _w(d, name, text):
    (d / name).write_text(text, encoding="utf-8")
    return d / name


def _png(path):
    drill_png(path)
    return path


def _points_argv(d):
    m, e1, e2 = drill_points(d)
    return ["--margin", m, "--edge", e1, "--edge", e2]


# target kind -> (make the target in d for an output with extension ext and the first
#                 input file; returns the path to pass), expected exit code (None: the
#                 command's own), whether the output is written
def _regular(d, ext, inp):
    p = d / f"old{ext}"
    p.write_bytes(b"old contents\n")
    return p


def _symlink(d, ext, inp):
    (d / "victim.txt").write_text("must stay\n")
    os.symlink("victim.txt", d / f"link{ext}")
    return d / f"link{ext}"


def _dangling(d, ext, inp):
    os.symlink("nowhere.txt", d / f"dangling{ext}")
    return d / f"dangling{ext}"


def _fifo(d, ext, inp):
    os.mkfifo(d / f"fifo{ext}")
    return d / f"fifo{ext}"


def _directory(d, ext, inp):
    (d / f"adir{ext}").mkdir()
    return d / f"adir{ext}"


def _input(d, ext, inp):
    return d / inp


def _hardlink(d, ext, inp):
    os.link(d / inp, d / f"hard{ext}")
    return d / f"hard{ext}"


def _link_to_input(d, ext, inp):
    os.symlink(inp, d / f"inlink{ext}")
    return d / f"inlink{ext}"


def _missing_dir(d, ext, inp):
    return d / "nodir" / f"out{ext}"


def _stdout(d, ext, inp):
    return "-"


# kind -> (make, exit code (None: the command's own), written, words of the message)
TARGETS = {
    "regular": (_regular, EXIT_INVALID_INPUT, False, "the file exists; give --force"),
    "regular+force": (_regular, None, True, None),
    "symlink": (_symlink, EXIT_INVALID_INPUT, False, "is a symbolic link"),
    "symlink+force": (_symlink, EXIT_INVALID_INPUT, False, "is a symbolic link"),
    "dangling-symlink": (_dangling, EXIT_INVALID_INPUT, False, "is a symbolic link"),
    "fifo": (_fifo, EXIT_INVALID_INPUT, False, "is a FIFO"),
    "fifo+force": (_fifo, EXIT_INVALID_INPUT, False, "is a FIFO"),
    "directory": (_directory, EXIT_INVALID_INPUT, False, "is a directory"),
    "the-input": (_input, EXIT_USAGE, False, ("is the input file", "file extension")),
    "the-input+force": (_input, EXIT_USAGE, False, ("is the input file", "file extension")),
    "hard-link-to-input": (_hardlink, EXIT_USAGE, False, "is the input file"),
    "hard-link-to-input+force": (_hardlink, EXIT_USAGE, False, "is the input file"),
    "symlink-to-input": (_link_to_input, EXIT_USAGE, False, "is the input file"),
    "missing-directory": (_missing_dir, EXIT_INVALID_INPUT, False, "does not exist"),
    "dash": (_stdout, EXIT_USAGE, False, "standard output"),
}

MATRIX = [(cmd, opt, kind) for cmd, (_, inputs, outs, _, _) in COMMANDS.items()
          for opt in outs for kind in TARGETS
          if inputs or not kind.startswith(("the-input", "hard-link-to-input",
                                            "symlink-to-input"))]


def _run_with_target(capsys, tmp_path, commands, cmd, option, make_target, force):
    """Run ``cmd`` with ``option`` on the target made, its other outputs on fresh names;
    (exit code, stderr, target, {others}, the entries of tmp_path that changed)."""
    make_argv, inputs, outs, extra, ok_code = commands[cmd]
    argv = make_argv(tmp_path)
    target = make_target(tmp_path, outs[option], inputs[0] if inputs else None)
    # the other outputs of the command go to fresh names: they must not appear on failure
    others = {o: tmp_path / f"other{o.strip('-')}{ext}" for o, ext in outs.items() if o != option}
    argv += extra
    for o, p in others.items():
        argv += [o, p]
    argv += [option, target] + (["--force"] if force else [])
    before = snapshot(tmp_path)
    rc, out, err = run(capsys, *argv)
    return rc, err, target, others, changed(before, snapshot(tmp_path))


def _check_written(tmp_path, target, others, diff, err):
    want = {str(Path(target).relative_to(tmp_path))} | {p.name for p in others.values()}
    assert diff == want, diff
    assert Path(target).read_bytes() != b"old contents\n"
    assert [x for x in err.splitlines() if ": warning: " not in x] == [], err  # no error


@pytest.mark.parametrize("cmd, option, kind", MATRIX)
def test_output_target_matrix(capsys, tmp_path, cmd, option, kind):
    make_target, code, written, words = TARGETS[kind]
    rc, err, target, others, diff = _run_with_target(
        capsys, tmp_path, COMMANDS, cmd, option, make_target, kind.endswith("+force"))
    expected = COMMANDS[cmd][4] if code is None else code
    assert rc == expected, (rc, err)
    if written:
        _check_written(tmp_path, target, others, diff, err)
    else:
        assert diff == set(), diff  # not even the valid outputs were written
        assert len(err.splitlines()) <= 2 and option in err, err
        assert any(w in err for w in ((words,) if isinstance(words, str) else words)), err
    if kind.startswith(("symlink", "dangling-symlink", "symlink-to-input")):
        assert os.path.islink(target)
    if kind.startswith("fifo"):
        assert stat.S_ISFIFO(os.lstat(target).st_mode)


def _sphere_csv(d):
    rng = np.random.default_rng(0)
    v = rng.normal(size=(24, 3))
    v *= (10 + 0.01 * (-1.0) ** np.arange(24))[:, None] / np.linalg.norm(v, axis=1)[:, None]
    return _w(d, "pts.csv", "".join(f"{a:.6f},{b:.6f},{c:.6f}\n" for a, b, c in v))


def _cylinder_csv(d, slope=0.0):
    t = np.tile(2 * np.pi * np.arange(12) / 12, 3)
    z = np.repeat([0.0, 1.0, 2.0], 12)
    r = 5 + slope * z + 0.001 * (-1.0) ** np.arange(36)
    return _w(d, "pts.csv", "".join(f"{a * np.cos(b):.6f},{a * np.sin(b):.6f},{c:.6f}\n"
                                     for a, b, c in zip(r, t, z)))


def _graded_suite(d):
    """A one-case suite and its exact answers: ``conformance grade`` passes (exit 0)."""
    from conformance import generate, write_suite
    cases = generate("circle", "LS", "full", 1, seed=1)
    write_suite(d / "suite", cases, {"seed": 1})
    (d / "res.json").write_text(json.dumps([{"id": c.id} | dict(c.reference) for c in cases]))
    return ["conformance", "grade", d / "suite", "--results", d / "res.json"]


# every other subcommand that writes files, as in COMMANDS
REPORTS = {
    "circle-reports": (lambda d: ["circle", _w(d, "pts.csv", circle_csv())], ["pts.csv"],
                       {"--pdf": ".pdf", "--html": ".html", "--certificate": ".json"}, [],
                       EXIT_OK),
    "line-reports": (lambda d: ["line", _w(d, "pts.csv", line_csv())], ["pts.csv"],
                     {"--html": ".html", "--pdf": ".pdf", "--certificate": ".json"}, [],
                     EXIT_OK),
    "plane-reports": (lambda d: ["plane", _w(d, "pts.csv", plane_csv())], ["pts.csv"],
                      {"--html": ".html", "--pdf": ".pdf", "--certificate": ".json"}, [],
                      EXIT_OK),
    "sphere": (lambda d: ["sphere", _sphere_csv(d)], ["pts.csv"],
               {"--certificate": ".json", "--html": ".html", "--pdf": ".pdf"}, [], EXIT_OK),
    "cylinder": (lambda d: ["cylinder", _cylinder_csv(d), "--cells", "2"], ["pts.csv"],
                 {"--certificate": ".json", "--html": ".html", "--pdf": ".pdf"}, [], EXIT_OK),
    "cone": (lambda d: ["cone", _cylinder_csv(d, 0.5)], ["pts.csv"],
             {"--certificate": ".json", "--html": ".html", "--pdf": ".pdf"}, [], None),
    "grade": (_graded_suite, ["res.json"],
              {"--html": ".html", "--json-report": ".json", "--pdf": ".pdf"}, [], EXIT_OK),
    "batch": (lambda d: ["batch", _w(d, "pts.csv", circle_csv()), "--feature", "circle"],
              ["pts.csv"], {"--out": ".jsonl", "--summary": ".csv"}, [], EXIT_OK),
}


@pytest.mark.parametrize("cmd, option", [(c, o) for c, v in REPORTS.items() for o in v[2]])
def test_an_existing_output_needs_force(capsys, tmp_path, cmd, option):
    """docs/cli.md, "Output files", rule 1: without --force an existing file stays
    byte-identical and no other output is written (exit 3)."""
    rc, err, target, others, diff = _run_with_target(capsys, tmp_path, REPORTS, cmd, option,
                                                     _regular, False)
    assert rc == EXIT_INVALID_INPUT, err
    hint = ("pass --resume to continue the run that wrote it, or --force to replace it"
            if cmd == "batch" else "give --force to replace it")
    assert err.endswith(f": error: {option} {target}: the file exists; {hint}\n"), err
    assert len(err.splitlines()) == 1, err
    assert diff == set(), diff
    assert Path(target).read_bytes() == b"old contents\n"


@pytest.mark.parametrize("cmd", list(REPORTS))
def test_force_replaces_every_existing_output(capsys, tmp_path, cmd):
    """With --force every output of the command replaces its existing file."""
    pytest.importorskip("matplotlib")
    make_argv, _, outs, extra, ok = REPORTS[cmd]
    argv = make_argv(tmp_path) + extra
    targets = [_regular(tmp_path, ext, None) for ext in outs.values()]  # old.EXT each
    assert len(set(targets)) == len(outs)
    for o, t in zip(outs, targets):
        argv += [o, t]
    before = snapshot(tmp_path)
    rc, _, err = run(capsys, *argv, "--force")
    assert rc == ok if ok is not None else rc in (EXIT_OK, EXIT_NOT_CERTIFIED), err
    assert [x for x in err.splitlines() if ": warning: " not in x] == [], err  # no error
    assert changed(before, snapshot(tmp_path)) == {str(t.relative_to(tmp_path)) for t in targets}
    assert all(t.read_bytes() != b"old contents\n" for t in targets)


@pytest.mark.parametrize("spelling", ["same", "dot-dot", "hard-link"])
@pytest.mark.parametrize("cmd", [c for c, v in COMMANDS.items() if len(v[2]) >= 2])
def test_two_outputs_on_one_file_are_refused_before_any_work(capsys, tmp_path, cmd, spelling):
    make_argv, _, outs, extra, _ = COMMANDS[cmd]
    argv = make_argv(tmp_path) + extra
    first, second = list(outs)[:2]
    path = tmp_path / f"same{outs[first]}"
    other = path
    if spelling == "dot-dot":
        (tmp_path / "sub").mkdir()
        other = tmp_path / "sub" / ".." / path.name
    elif spelling == "hard-link":  # existing files: --force, or the first is refused
        path.write_text("old\n")
        other = tmp_path / f"hard{outs[first]}"
        os.link(path, other)
        argv += ["--force"]
    argv += [first, path, second, other]
    before = snapshot(tmp_path)
    rc, _, err = run(capsys, *argv)
    assert rc == EXIT_USAGE and "the same file as" in err and second in err, err
    assert snapshot(tmp_path) == before


# --------------------------------------------------------------------------- item by item

def test_certificate_on_the_input_keeps_the_data(capsys, tmp_path):
    data = _w(tmp_path, "same.csv", circle_csv())
    before = data.read_bytes()
    rc, _, err = run(capsys, "circle", data, "--certificate", data)
    assert rc == EXIT_USAGE and "is the input file" in err and str(data) in err
    assert data.read_bytes() == before


def test_certificate_on_a_symlink_to_an_unrelated_file_keeps_it(capsys, tmp_path):
    victim = _w(tmp_path, "victim.txt", "precious\n")
    os.symlink(victim, tmp_path / "null.json")
    rc, _, err = run(capsys, "circle", "--example", "jywe1999", "--certificate",
                     tmp_path / "null.json")
    assert rc == EXIT_INVALID_INPUT and "symbolic link" in err
    assert victim.read_text() == "precious\n" and os.path.islink(tmp_path / "null.json")


def test_certificate_on_a_fifo_stays_a_fifo(capsys, tmp_path):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    rc, _, err = run(capsys, "circle", "--example", "jywe1999", "--certificate", fifo)
    assert rc == EXIT_INVALID_INPUT and "FIFO" in err
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)


def test_output_on_stdin_redirected_from_the_input_is_refused(capsys, tmp_path, monkeypatch):
    data = _w(tmp_path, "pts.csv", circle_csv())
    before = data.read_bytes()
    with open(data, "rb") as fh:
        class Stdin:  # what the shell gives for "< pts.csv"
            buffer = fh

            @staticmethod
            def fileno():
                return fh.fileno()
        monkeypatch.setattr("sys.stdin", Stdin)
        rc, _, err = run(capsys, "circle", "-", "--certificate", data)
    assert rc == EXIT_USAGE and "<stdin>" in err and data.read_bytes() == before


def test_certificate_is_not_left_when_html_is_a_directory(capsys, tmp_path):
    (tmp_path / "adir").mkdir()
    rc, _, err = run(capsys, "circle", "--example", "jywe1999", "--certificate",
                     tmp_path / "c.json", "--html", tmp_path / "adir")
    assert rc == EXIT_INVALID_INPUT and "--html" in err and "directory" in err
    assert not (tmp_path / "c.json").exists()


def test_synthesized_image_is_not_left_when_truth_is_a_directory(capsys, tmp_path):
    (tmp_path / "adir").mkdir()
    rc, _, err = run(capsys, "drill", "--synthesize", tmp_path / "s.png", "--truth",
                     tmp_path / "adir", *SYNTH)
    assert rc == EXIT_INVALID_INPUT and "--truth" in err
    assert sorted(os.listdir(tmp_path)) == ["adir"]


def test_a_failed_later_write_puts_the_earlier_outputs_back(capsys, tmp_path, monkeypatch):
    old = _w(tmp_path, "c.json", "old certificate\n")
    real = os.replace
    calls = []

    def second_fails(src, dst):
        calls.append(dst)
        if len(calls) == 2:
            raise OSError(28, "No space left on device", str(dst))
        return real(src, dst)

    monkeypatch.setattr(os, "replace", second_fails)
    rc, _, err = run(capsys, "circle", "--example", "jywe1999", "--certificate", old,
                     "--html", tmp_path / "r.html", "--force")
    assert rc == EXIT_INVALID_INPUT and "No space left on device" in err
    assert old.read_text() == "old certificate\n"  # restored
    assert sorted(os.listdir(tmp_path)) == ["c.json"]  # no report, no temporary file
    # the other order: the new file is removed again
    calls.clear()
    (tmp_path / "c.json").unlink()
    rc, _, _ = run(capsys, "circle", "--example", "jywe1999", "--certificate",
                   tmp_path / "c.json", "--html", tmp_path / "r.html", "--force")
    assert rc == EXIT_INVALID_INPUT and os.listdir(tmp_path) == []


@pytest.mark.parametrize("kind, name", [(stat.S_IFCHR, "a character device"),
                                        (stat.S_IFBLK, "a block device"),
                                        (stat.S_IFSOCK, "a socket")])
def test_devices_and_sockets_are_refused(monkeypatch, tmp_path, kind, name):
    # a device node cannot be made without privileges: the file system reports one instead
    from reference import InvalidInputError

    from tolerance.io import Outputs
    target = _w(tmp_path, "dev", "stays\n")
    real = os.lstat

    def lstat(path, *args, **kwargs):
        st = real(path, *args, **kwargs)
        if os.fspath(path) == str(target):
            return os.stat_result((kind | 0o666,) + tuple(st)[1:])
        return st

    monkeypatch.setattr(os, "lstat", lstat)
    with pytest.raises(InvalidInputError, match=f"dev: is {name}; outputs are written only"):
        Outputs().add("--certificate", target)
    assert target.read_text() == "stays\n"


def test_a_replaced_output_keeps_its_permissions(capsys, tmp_path):
    cert = _w(tmp_path, "c.json", "old\n")
    os.chmod(cert, 0o600)
    assert run(capsys, "circle", "--example", "jywe1999", "--certificate", cert,
               "--force")[0] == EXIT_OK
    assert stat.S_IMODE(os.stat(cert).st_mode) == 0o600 and cert.read_text() != "old\n"


def test_messages_stay_on_one_line(capsys, tmp_path):
    rc, _, err = run(capsys, "circle", tmp_path / "a\nb.csv")
    assert rc == EXIT_INVALID_INPUT and len(err.splitlines()) == 1 and "a\\nb.csv" in err


def test_a_target_that_becomes_a_fifo_during_the_work_is_not_replaced(tmp_path):
    from reference import InvalidInputError

    from tolerance.io import Outputs
    out = Outputs()
    out.add("--certificate", tmp_path / "c.json")
    out.put("--certificate", "{}\n")
    os.mkfifo(tmp_path / "c.json")
    with pytest.raises(InvalidInputError, match="is now a FIFO"):
        out.commit()
    assert stat.S_ISFIFO(os.lstat(tmp_path / "c.json").st_mode)
    assert os.listdir(tmp_path) == ["c.json"]


@pytest.mark.parametrize("argv, code, words", [
    (["drill", "--synthesize", "noext", "--truth", "t.json"], EXIT_USAGE,
     ["--synthesize", "no file extension", ".png"]),
    (["drill", "--synthesize", "s.jpg", "--truth", "t.json"], EXIT_USAGE,
     ["--synthesize", "'.jpg'"]),
    (["circle", "--example", "jywe1999", "--fitters", "ga", "--plot", "p.xyz"], EXIT_USAGE,
     ["--plot", "'.xyz'"]),
])
def test_output_extension_is_a_usage_error(capsys, tmp_path, monkeypatch, argv, code, words):
    monkeypatch.chdir(tmp_path)
    rc, _, err = run(capsys, *argv)
    assert rc == code and all(w in err for w in words), err
    assert os.listdir(tmp_path) == []


def test_drill_plot_extension_and_directory(capsys, tmp_path):
    png = _png(tmp_path / "tip.png")
    (tmp_path / "adir").mkdir()
    for plot, words in (("adir", ["--plot", "no file extension"]), ("p.xyz", ["'.xyz'"])):
        rc, _, err = run(capsys, "drill", "--image", png, "--plot", tmp_path / plot)
        assert rc == EXIT_USAGE and all(w in err for w in words), err
    (tmp_path / "adir.png").mkdir()
    rc, _, err = run(capsys, "drill", "--image", png, "--plot", tmp_path / "adir.png")
    assert rc == EXIT_INVALID_INPUT and "is a directory" in err


# --------------------------------------------------------------------------- option values

@pytest.mark.parametrize("argv, words", [
    (["drill", "--angle", "inf"], ["--angle", "finite"]),
    (["drill", "--center", "nan", "5"], ["--center", "finite"]),
    (["drill", "--edge-angle", "nan"], ["--edge-angle", "finite"]),
    (["drill", "--noise", "nan"], ["--noise", "finite"]),
    (["drill", "--chisel", "nan"], ["--chisel", "finite"]),
    (["drill", "--scale", "-1"], ["--scale", "positive"]),
    (["drill", "--size", "20000", "20000"], ["--size", "25000000 pixels"]),
    (["drill", "--blur", "1e6"], ["--blur", "20"]),
    (["drill", "--semi-axes", "1e300", "1e300"], ["--semi-axes", "1e+06"]),
    (["drill", "--center", "1e300", "0"], ["--center", "1e+06"]),
    (["drill", "--offset", "500"], ["--offset", "0.8 b"]),
    (["drill", "--seed", "-1"], ["--seed"]),
])
def test_drill_synthesize_option_values_are_usage_errors(capsys, tmp_path, argv, words):
    s, t = tmp_path / "s.png", tmp_path / "t.json"
    start = time.process_time()  # CPU time: the same on a loaded machine
    rc, out, err = run(capsys, *argv, "--synthesize", s, "--truth", t)
    assert rc == EXIT_USAGE and all(w in err for w in words), err
    assert time.process_time() - start < 10  # refused before anything is allocated
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize("argv, words", [
    (["ellipse", "{f}", "--method", "bogus"], ["--method", "bogus", "geometric"]),
    (["ellipse", "{f}", "--seed", "-1"], ["--seed"]),
    (["circle", "{f}", "--fitters", "bogus"], ["--fitters", "bogus"]),
    (["circle", "{f}", "--fitters", "ga", "--seed", "-1"], ["--seed"]),
    (["drill", "--margin", "{f}", "--edge", "{f}", "--edge", "{f}", "--method", "bogus"],
     ["--method", "bogus"]),
    (["drill", "--margin", "{f}", "--edge", "{f}", "--edge", "{f}", "--seed", "-1"],
     ["--seed"]),
])
def test_option_values_are_usage_errors(capsys, tmp_path, argv, words):
    f = _w(tmp_path, "pts.csv", circle_csv())
    rc, out, err = run(capsys, *[a.format(f=f) for a in argv])
    assert rc == EXIT_USAGE and all(w in err for w in words), err
    assert out == ""


# --------------------------------------------------------------------------- input limits

@pytest.mark.parametrize("cell, words", [
    ("1e-400", ["below 1e-150"]),
    ("1e-5000", ["below 1e-150"]),
    ("1e-999999999999", ["below 1e-150"]),
    ("1e999", ["above 1e150"]),
    ("１２", ["ASCII digits"]),
    ("٣", ["ASCII digits"]),
    ("1" * 101, ["101 significant digits", "at most 100"]),
    ("0." + "0" * 398 + "1", ["401 characters", "at most 400"]),
    ("0e-99999999999999", ["exponent", "e-999"]),
])
@pytest.mark.parametrize("cmd", ["circle", "line", "ellipse", "verify"])
def test_bad_cells_are_refused_quickly_naming_file_and_line(capsys, tmp_path, cell, words, cmd):
    f = _w(tmp_path, "pts.csv", circle_csv(8).replace("\n", f"\n{cell},1\n", 1))
    certs = '{"schema": "tolerance.certificates/1", "dim": 2, "certificates": {"x": {}}}'
    argv = [cmd, f] if cmd != "verify" else [cmd, _w(tmp_path, "c.json", certs), f]
    start = time.process_time()  # CPU time: the same on a loaded machine
    rc, _, err = run(capsys, *argv)
    assert time.process_time() - start < 10
    assert rc == EXIT_INVALID_INPUT
    assert len(err.splitlines()) == 1 and f"{f}: line 2: cell 1" in err, err
    assert all(w in err for w in words), err
    if "150" in words[0]:
        assert "coordinates below 1e-150 / above 1e150 are not supported" in err


@pytest.mark.parametrize("option", ["--margin", "--edge", "--contour"])
def test_drill_point_files_are_checked_and_named(capsys, tmp_path, option):
    m, e1, e2 = drill_points(tmp_path)
    bad = _w(tmp_path, "bad.csv", "1 2\n1e-400 3\n4 5\n")
    files = {"--margin": m, "--edge": e1, "--contour": None}
    files[option] = bad
    argv = ["drill", "--margin", files["--margin"], "--edge", files["--edge"], "--edge", e2]
    if files["--contour"] is not None:
        argv += ["--contour", files["--contour"]]
    rc, _, err = run(capsys, *argv)
    assert rc == EXIT_INVALID_INPUT and f"{bad}: line 2: cell 1" in err and "1e-150" in err


def test_ellipse_and_drill_errors_name_the_file(capsys, tmp_path):
    few = _w(tmp_path, "few.csv", "0 0\n1 0\n0 1\n1 1\n")
    rc, _, err = run(capsys, "ellipse", few)
    assert rc == EXIT_INVALID_INPUT and err.startswith(f"tolerance ellipse: error: {few}: ")
    m, e1, e2 = drill_points(tmp_path)
    rc, _, err = run(capsys, "drill", "--margin", few, "--edge", e1, "--edge", e2)
    assert rc == EXIT_INVALID_INPUT and f"{few}: margin:" in err, err
    one = _w(tmp_path, "one.csv", "3 4\n3 4\n")
    rc, _, err = run(capsys, "drill", "--margin", m, "--edge", e1, "--edge", one)
    assert rc == EXIT_INVALID_INPUT and f"{one}: edges[1]" in err, err
    blank = tmp_path / "blank.png"
    from PIL import Image
    Image.fromarray(np.full((100, 100), 90, np.uint8)).save(blank)
    rc, _, err = run(capsys, "drill", "--image", blank)
    assert rc == EXIT_INVALID_INPUT and f"{blank}: " in err and "no margin arc" in err


def _png_header(width, height):
    """A PNG with a valid header of the given size and no pixel data."""
    def chunk(kind, data):
        return (struct.pack(">I", len(data)) + kind + data
                + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF))
    ihdr = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IEND", b"")


def test_a_30000_by_30000_png_is_refused_from_its_header(capsys, tmp_path):
    big = tmp_path / "big.png"
    big.write_bytes(_png_header(30000, 30000))
    rc, _, err = run(capsys, "drill", "--image", big)
    assert rc == EXIT_INVALID_INPUT and len(err.splitlines()) == 1
    assert str(big) in err and "25000000 pixels" in err and "900000000 pixels" in err
    big.write_bytes(_png_header(5001, 5000))  # just above the limit, below Pillow's warning
    rc, _, err = run(capsys, "drill", "--image", big)
    assert rc == EXIT_INVALID_INPUT and "5001 x 5000" in err


# --------------------------------------------------------------------------- verify

@pytest.fixture(scope="module")
def issued_once(tmp_path_factory):
    return issue_certificate(tmp_path_factory.mktemp("issued"), "pts.csv", circle_csv())


@pytest.fixture
def issued(tmp_path, issued_once):
    """Points and their certificates, issued once for the module; the test's own copies."""
    return copies(tmp_path, *issued_once)


def test_verify_accepts_a_byte_order_mark(capsys, issued):
    data, cert = issued
    cert.write_bytes(b"\xef\xbb\xbf" + cert.read_bytes())
    rc, out, _ = run(capsys, "verify", cert, data)
    assert rc == EXIT_OK and "all certificates certified" in out


def test_verify_deep_nesting(capsys, issued):
    data, cert = issued
    doc = json.loads(cert.read_text())
    text = json.dumps(doc).replace('"witness": {', '"witness": ' + "[" * 500 + "]" * 500
                                   + ', "w": {', 1)
    cert.write_text(text)
    rc, out, err = run(capsys, "verify", cert, data)
    assert rc in (EXIT_NOT_CERTIFIED, EXIT_INVALID_INPUT)
    cert.write_text("[" * 100000 + "]" * 100000)
    rc, out, err = run(capsys, "verify", cert, data)
    assert rc == EXIT_INVALID_INPUT and "nested too deeply" in err and len(err.splitlines()) == 1
    doc["certificates"]["MCC"]["claim"]["center"] = json.loads("[" * 500 + "]" * 500)
    cert.write_text(json.dumps(doc))
    rc, out, err = run(capsys, "verify", cert, data)
    assert rc == EXIT_NOT_CERTIFIED and "MCC" in out and "malformed certificate" in out


@pytest.mark.parametrize("field", ["r_inner", "r_outer", "width", "n_points", "center"])
def test_verify_integer_beyond_the_float_range(capsys, issued, field):
    data, cert = issued
    doc = json.loads(cert.read_text())
    mzc = doc["certificates"]["MZC"]
    big = 10 ** 400
    if field == "n_points":
        mzc["n_points"] = big
    elif field == "center":
        mzc["claim"]["center"] = [big, 0]
    else:
        mzc["claim"][field] = big
    cert.write_text(json.dumps(doc))
    rc, out, err = run(capsys, "verify", cert, data)
    assert rc == EXIT_NOT_CERTIFIED and err == ""
    assert "MZC" in out and "MZC  circle.MZC: certified" not in out
    cert.write_text(json.dumps(doc).replace(str(big), "9" * 5000))  # past int() parsing
    rc, out, err = run(capsys, "verify", cert, data)
    assert rc == EXIT_INVALID_INPUT and len(err.splitlines()) == 1


def test_verify_file_limits_are_refused_fast(capsys, issued):
    from tolerance.cli._verify import MAX_CERTIFICATES, MAX_CERTIFICATES_BYTES
    data, cert = issued
    doc = json.loads(cert.read_text())
    one = doc["certificates"]["MCC"]
    doc["certificates"] = {str(i): one for i in range(MAX_CERTIFICATES + 1)}
    cert.write_text(json.dumps(doc))
    start = time.process_time()  # CPU time: the same on a loaded machine
    rc, _, err = run(capsys, "verify", cert, data)
    assert rc == EXIT_INVALID_INPUT and f"holds {MAX_CERTIFICATES + 1} certificates" in err
    cert.write_text(json.dumps(doc) + " " * MAX_CERTIFICATES_BYTES)
    rc, _, err = run(capsys, "verify", cert, data)
    assert rc == EXIT_INVALID_INPUT and "16 MiB" in err
    assert time.process_time() - start < 10


def test_a_folder_removed_during_the_work_is_named_not_a_temporary_file(capsys, tmp_path,
                                                                          monkeypatch):
    """docs/cli.md, "Output files": a write that fails is exit 3 and names OPTION PATH."""
    import tolerance.cli._circle as circle_cli

    folder = tmp_path / "reports"
    folder.mkdir()
    evaluate = circle_cli.evaluate_circles

    def evaluate_then_remove_the_folder(points):
        folder.rmdir()
        return evaluate(points)

    monkeypatch.setattr(circle_cli, "evaluate_circles", evaluate_then_remove_the_folder)
    target = folder / "r.html"
    rc, out, err = run(capsys, "circle", "--example", "jywe1999", "--html", target)
    assert rc == EXIT_INVALID_INPUT and out == ""
    assert err == (f"tolerance circle: error: --html {target}: the directory {folder} does "
                   f"not exist\n")
    assert os.listdir(tmp_path) == []


def test_a_write_that_fails_names_the_output_path(monkeypatch, tmp_path):
    import tempfile

    from reference import InvalidInputError

    from tolerance.io import Outputs

    def refuse(*args, **kwargs):
        raise PermissionError(13, "Permission denied", str(tmp_path / ".c.json.x1y2.tmp"))

    out = Outputs()
    out.add("--certificate", tmp_path / "c.json")
    out.put("--certificate", "{}\n")
    monkeypatch.setattr(tempfile, "mkstemp", refuse)
    with pytest.raises(InvalidInputError) as info:
        out.commit()
    assert str(info.value) == (f"--certificate {tmp_path / 'c.json'}: cannot be written: "
                               "Permission denied")
    assert os.listdir(tmp_path) == []


def test_a_failed_rollback_keeps_the_old_content_and_says_where(tmp_path, monkeypatch):
    # two outputs over existing files; the second replace fails, and so does putting the
    # first one back: the old content of the first must survive (its backup is never
    # deleted) and the error must say where it is
    from reference import InvalidInputError
    from tolerance.io import Outputs, _outputs
    a, b = tmp_path / "a.txt", tmp_path / "b.txt"
    a.write_text("old A")
    b.write_text("old B")
    out = Outputs(force=True)
    out.add("--one", str(a))
    out.add("--two", str(b))
    out.put("--one", "new A")
    out.put("--two", "new B")
    real = os.replace
    calls = []

    def replace(src, dst):
        calls.append((src, dst))
        if len(calls) == 1:
            return real(src, dst)
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(_outputs.os, "replace", replace)
    with pytest.raises(InvalidInputError, match="previous content is kept in") as exc:
        out.commit()
    kept = str(exc.value).rsplit("kept in ", 1)[1]
    assert Path(kept).read_text(encoding="utf-8") == "old A"
    assert b.read_text() == "old B"


# --------------------------------------------------------------------------- --force

def test_a_file_that_appears_during_the_work_is_not_replaced(tmp_path):
    from reference import InvalidInputError

    from tolerance.io import Outputs
    out = Outputs()
    out.add("--certificate", tmp_path / "c.json")
    out.add("--html", tmp_path / "r.html")
    out.put("--certificate", "{}\n")
    out.put("--html", "<p>\n")
    (tmp_path / "r.html").write_text("someone else's\n")
    with pytest.raises(InvalidInputError, match="r.html: the file exists; give --force"):
        out.commit()
    assert os.listdir(tmp_path) == ["r.html"]  # nothing else, no temporary file
    assert (tmp_path / "r.html").read_text() == "someone else's\n"


def test_a_file_that_appears_at_the_last_moment_is_not_replaced(tmp_path, monkeypatch):
    # between the last check and the move: os.link refuses an existing name atomically
    from reference import InvalidInputError

    from tolerance.io import Outputs, _outputs
    real = os.link

    def link(src, dst):
        if str(dst).endswith("r.html"):
            Path(dst).write_text("raced\n")
        return real(src, dst)

    out = Outputs()
    for option, name in (("--certificate", "c.json"), ("--html", "r.html")):
        out.add(option, tmp_path / name)
        out.put(option, "new\n")
    monkeypatch.setattr(_outputs.os, "link", link)
    with pytest.raises(InvalidInputError, match="--html .*r.html: the file exists"):
        out.commit()
    assert os.listdir(tmp_path) == ["r.html"]  # c.json, moved first, removed again
    assert (tmp_path / "r.html").read_text() == "raced\n"


def test_without_hard_links_a_new_file_is_still_written(tmp_path, monkeypatch):
    import errno

    from tolerance.io import Outputs, _outputs

    def no_link(src, dst):
        raise OSError(errno.EPERM, "Operation not permitted")

    monkeypatch.setattr(_outputs.os, "link", no_link)
    out = Outputs()
    out.add("--certificate", tmp_path / "c.json")
    out.put("--certificate", "new\n")
    out.commit()
    assert os.listdir(tmp_path) == ["c.json"] and (tmp_path / "c.json").read_text() == "new\n"


def test_a_failed_link_puts_the_earlier_new_outputs_back(tmp_path, monkeypatch):
    import errno

    from reference import InvalidInputError

    from tolerance.io import Outputs, _outputs
    real = os.link
    calls = []

    def second_fails(src, dst):
        calls.append(dst)
        if len(calls) == 2:
            raise OSError(errno.ENOSPC, "No space left on device")
        return real(src, dst)

    monkeypatch.setattr(_outputs.os, "link", second_fails)
    out = Outputs()
    for option, name in (("--certificate", "c.json"), ("--html", "r.html")):
        out.add(option, tmp_path / name)
        out.put(option, "new\n")
    with pytest.raises(InvalidInputError, match="--html .*r.html: cannot be written: No space"):
        out.commit()
    assert os.listdir(tmp_path) == []


def test_force_never_replaces_an_input_or_a_link(tmp_path):
    from reference import InvalidInputError

    from tolerance.io import Outputs, UsageError
    data = _w(tmp_path, "pts.csv", circle_csv())
    os.symlink("pts.csv", tmp_path / "l.json")
    out = Outputs([data], force=True)
    with pytest.raises(UsageError, match="is the input file"):
        out.add("--certificate", data)
    with pytest.raises(UsageError, match="is the input file"):  # a link to it
        out.add("--certificate", tmp_path / "l.json")
    os.unlink(tmp_path / "l.json")
    os.symlink("elsewhere.json", tmp_path / "l.json")
    with pytest.raises(InvalidInputError, match="is a symbolic link"):
        out.add("--certificate", tmp_path / "l.json")


@pytest.mark.parametrize("argv, words", [
    (["circle", "--example", "jywe1999"], "--certificate, --html, --pdf or --plot"),
    (["line", "{f}"], "--certificate, --html or --pdf"),
    (["plane", "{f}"], "--certificate, --html or --pdf"),
    (["sphere", "{f}"], "--certificate"),
    (["drill", "--margin", "{f}", "--edge", "{f}", "--edge", "{f}"],
     "--plot, --synthesize or --truth"),
])
def test_force_without_an_output_is_a_usage_error(capsys, tmp_path, argv, words):
    f = _w(tmp_path, "pts.csv", circle_csv())
    rc, out, err = run(capsys, *[a.format(f=f) for a in argv], "--force")
    assert rc == EXIT_USAGE and out == "" and f"--force needs {words}" in err, err


@pytest.mark.parametrize("argv", [["circle"], ["line"], ["plane"], ["sphere"], ["cylinder"],
                                  ["cone"], ["drill"], ["conformance", "generate"],
                                  ["conformance", "grade"], ["batch"]])
def test_every_command_that_writes_files_documents_force(capsys, argv):
    rc, out, _ = run(capsys, *argv, "--help")
    assert rc == 0 and "--force" in out


def test_conformance_generate_never_writes_over_existing_files(capsys, tmp_path):
    folder = tmp_path / "suite"
    argv = ["conformance", "generate", "--element", "circle", "--criterion", "LS",
            "--family", "full", "--count", "1", "--seed", "3", "--out", folder]
    assert run(capsys, *argv)[0] == EXIT_OK
    written = sorted(os.listdir(folder))
    (folder / "manifest.json").write_text("edited\n")
    (folder / "notes.txt").write_text("mine\n")
    before = snapshot(tmp_path)
    rc, _, err = run(capsys, *argv)  # not empty: refused, nothing touched
    assert rc == EXIT_INVALID_INPUT and "not empty" in err and snapshot(tmp_path) == before
    rc, _, err = run(capsys, *argv, "--force")
    assert rc == EXIT_OK, err
    assert sorted(os.listdir(folder)) == sorted(written + ["notes.txt"])
    assert (folder / "notes.txt").read_text() == "mine\n"  # not the suite's: it stays
    from conformance import read_suite
    manifest, _ = read_suite(folder)  # every file matches the manifest written again
    assert manifest["generator"]["seed"] == 3
    os.unlink(folder / "manifest.json")
    os.symlink("notes.txt", folder / "manifest.json")  # --force never writes through a link
    before = snapshot(tmp_path)
    rc, _, err = run(capsys, *argv, "--force")
    assert rc == EXIT_INVALID_INPUT and "symbolic link" in err and snapshot(tmp_path) == before
