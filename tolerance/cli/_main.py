"""Command-line interface: a thin layer over the public API.

Exit codes (documented in ``tolerance --help`` and the README):

====  ==========================================================================
0     success
2     usage error (unknown option, missing argument, an option value out of its domain,
      an output path that is an input or another output's file, a bad output extension)
3     invalid input (bad file, bad points, a file past a limit, an output path that is a
      link, directory, FIFO or device, or that cannot be written): one line on stderr
      naming the path given, no traceback
4     a certificate that is not certified (``verify``, or a result that failed)
5     out of tolerance: nonconformance proved per ISO 14253-1 (``circle --tolerance``;
      with ``--strict`` also a result in the uncertainty zone)
====  ==========================================================================

Each subcommand lives in its own private module ``tolerance/cli/_<name>.py`` (the three
3-D elements, sphere, cylinder and cone, share ``_element.py``) exposing
``register(subparsers)``, which adds its parser and sets ``func`` (``args -> int``) as the
parser default.  Add the module name to ``_SUBCOMMAND_MODULES`` to make it available.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from reference import ToleranceError

from ..io import UsageError

__all__ = ["main", "build_parser", "EXIT_OK", "EXIT_USAGE", "EXIT_INVALID_INPUT",
           "EXIT_NOT_CERTIFIED", "EXIT_OUT_OF_TOLERANCE"]

EXIT_OK = 0
EXIT_USAGE = 2
EXIT_INVALID_INPUT = 3
EXIT_NOT_CERTIFIED = 4
EXIT_OUT_OF_TOLERANCE = 5

_SUBCOMMAND_MODULES = (
    "tolerance.cli._circle",
    "tolerance.cli._verify",
    "tolerance.cli._ellipse",
    "tolerance.cli._drill",
    "tolerance.cli._line",
    "tolerance.cli._plane",
    "tolerance.cli._element",
    "tolerance.cli._conformance",
    "tolerance.cli._batch",
)

_EPILOG = """exit codes: 0 success; 2 usage error; 3 invalid input (one line on stderr);
4 a certificate that is not certified; 5 out of tolerance (circle --tolerance: nonconformance
proved, ISO 14253-1)

output files are regular files only, never an input, written together after every step
succeeded (docs/cli.md, "Output files")"""


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # argparse exits 2 on usage errors: keep that, no traceback
        self.print_usage(sys.stderr)
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="tolerance",
                     description="Form tolerances from measured points, with certified "
                                 "minimum-zone references.",
                     epilog=_EPILOG,
                     formatter_class=argparse.RawDescriptionHelpFormatter)
    from .. import __version__
    parser.add_argument("--version", action="version", version=f"tolerance {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name in _SUBCOMMAND_MODULES:
        importlib.import_module(name).register(sub)
    return parser


def main(argv=None) -> int:
    """Run the CLI; return the exit code (see module docstring).

    Examples
    --------
    >>> main(["--version"])  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    SystemExit: 0
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help(sys.stderr)
        return EXIT_USAGE
    try:
        return int(args.func(args))
    except UsageError as exc:  # a conflict between options (two outputs on one file, ...)
        _error(args, exc)
        return EXIT_USAGE
    except ToleranceError as exc:
        _error(args, exc)
        return EXIT_INVALID_INPUT
    except OSError as exc:
        _error(args, f"{exc.strerror or exc}: {getattr(exc, 'filename', '') or ''}".rstrip(": "))
        return EXIT_INVALID_INPUT
    except KeyboardInterrupt:  # pragma: no cover
        return 130


def _error(args, message) -> None:
    """The one line on stderr (a line break in a file name is shown as ``\\n``)."""
    text = str(message).replace("\r", "\\r").replace("\n", "\\n")
    print(f"tolerance {args.command}: error: {text}", file=sys.stderr)
