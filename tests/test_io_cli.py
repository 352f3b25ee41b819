"""The CLI's lazy imports (tolerance/cli/_main.py, tolerance/__init__.py, tolerance/io):
the parser of a run imports only its subcommand's module, --help and --version none, and
what they print is what the full parser prints."""

from __future__ import annotations

import argparse
import ast
import contextlib
import io
import subprocess
import sys

import pytest

import tolerance
from tolerance.cli import _main


def subcommands(parser):
    action = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return {c.dest: c.help for c in action._choices_actions}, action


def test_command_table_is_the_modules_own():
    parser = _main.build_parser()
    helps, action = subcommands(parser)
    assert helps == {name: text for name, (_, text) in _main._COMMANDS.items()}, (
        "every subcommand's name, module and help go in _COMMANDS (tolerance/cli/_main.py)")
    assert list(helps) == list(_main._COMMANDS)  # the same order in --help
    for name, (module, _) in _main._COMMANDS.items():
        assert action.choices[name].get_default("func").__module__ == module


def test_top_level_help_is_the_full_parsers():
    lazy = _main._parser_for(["--help"])
    assert subcommands(lazy)[1].choices["circle"].get_default("func") is None
    assert lazy.format_help() == _main.build_parser().format_help()


@pytest.mark.parametrize("argv", [["--version"], ["--help"], ["-h"]])
def test_version_and_help_import_no_solver(argv):
    code = ("import sys; from tolerance.cli import main\n"
            "try:\n    main(sys.argv[1:])\nexcept SystemExit:\n    pass\n"
            "heavy = sorted(m for m in ('numpy', 'scipy', 'reference', 'tolerance.io._readers')"
            " if m in sys.modules)\nprint('IMPORTED', heavy)")
    got = subprocess.run([sys.executable, "-c", code, *argv], capture_output=True, text=True,
                         timeout=120)
    assert "IMPORTED []" in got.stdout, got.stdout + got.stderr
    assert ("tolerance 0.1.0" in got.stdout) == (argv == ["--version"])


def test_a_run_imports_only_its_subcommand():
    code = ("import sys; from tolerance.cli import main\n"
            "rc = main(['circle', '--example', 'jywe1999', '--json'])\n"
            "print('RC', rc, sorted(m for m in sys.modules if m.startswith('tolerance.cli._')))")
    got = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=300)
    line = next(s for s in got.stdout.splitlines() if s.startswith("RC "))
    assert line.startswith("RC 0 ")
    loaded = ast.literal_eval(line.split(" ", 2)[2])  # a printed list of module names
    assert "tolerance.cli._circle" in loaded
    assert not {"tolerance.cli._element", "tolerance.cli._drill",
                "tolerance.cli._conformance"} & set(loaded)


def test_unknown_command_still_lists_every_choice():
    err = io.StringIO()
    with contextlib.redirect_stderr(err), pytest.raises(SystemExit) as exc:
        _main.main(["nope"])
    assert exc.value.code == _main.EXIT_USAGE
    assert "invalid choice: 'nope'" in err.getvalue()
    assert all(repr(name) in err.getvalue() for name in _main._COMMANDS)


def test_lazy_package_names_resolve():
    for name in tolerance.__all__:
        assert getattr(tolerance, name) is not None
    assert set(tolerance.__all__) <= set(dir(tolerance))
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        tolerance.nope
    import tolerance.io as tio

    for name in tio.__all__:
        assert getattr(tio, name).__module__.startswith("tolerance.io.")
