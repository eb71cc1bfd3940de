"""The ``gearmon`` command: parses arguments, calls the library, prints.

Each subcommand lives in its own small module under :mod:`gearmon.commands` with
``add_arguments(parser)`` and ``run(args) -> int``. Those modules import only the standard
library at module level, so ``gearmon indicators`` never pays for numba, scikit-learn or
matplotlib. A :class:`gearmon.errors.GearmonError` becomes one line on stderr and exit
status 2, without a traceback; a warning is one line on stderr; the library's INFO messages
(``logging``: a one-time compile, a long integration) are shown on stderr; a reader that
stops reading (``gearmon ... | head``) ends the command quietly with status 0.
"""

from __future__ import annotations

import argparse
import importlib
import logging
import os
import sys
import warnings
from collections.abc import Sequence

from gearmon import __version__
from gearmon.errors import GearmonError

#: subcommand name -> module under gearmon.commands
COMMANDS: dict[str, str] = {
    "stiffness": "stiffness",
    "simulate": "simulate",
    "indicators": "indicators",
    "spectrum": "spectrum",
    "envelope": "envelope",
    "bearing-frequencies": "bearing_frequencies",
    "dataset": "dataset",
    "train": "train",
    "predict": "predict",
    "demo": "demo",
}


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line on stderr and exit status 2."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(2, f"{self.prog}: error: {one_line(message)}\n")


def _available_commands() -> dict[str, object]:
    modules = {}
    for name, module in COMMANDS.items():
        try:
            modules[name] = importlib.import_module(f"gearmon.commands.{module}")
        except ModuleNotFoundError as exc:  # a command not built yet is simply not offered
            if exc.name != f"gearmon.commands.{module}":
                raise
    return modules


DESCRIPTION = """\
Gear and bearing condition monitoring: simulate labelled vibration records of spur gear pairs
(healthy, cracked teeth, variable load, bearing faults, cracked shafts) and compute fault
indicators, spectra and envelope diagnoses of signals in CSV, NPY or Parquet files."""

EPILOG = """\
examples:
  gearmon simulate crack_50 -o crack.csv        a record of a library scenario
  gearmon indicators crack.csv --rpm 1500 --teeth 36 90 --baseline healthy.csv
  gearmon envelope bearing.csv --band auto --bearing skf6205 --rpm 1797
  gearmon dataset generate demo -o demo-data --jobs 2   a training dataset from a recipe
  gearmon train demo-data -o model.skops                 a crack-severity classifier
  gearmon predict model.skops crack.csv --rpm 1500       its call per window of a signal
  gearmon COMMAND --help                        the options of one command

Bad input is one line on stderr naming the option, the value and the allowed range, with
exit status 2. Documentation: docs/ (make docs)."""


def build_parser() -> argparse.ArgumentParser:
    """The full argument parser, one subparser per available subcommand."""
    parser = _Parser(
        prog="gearmon",
        description=DESCRIPTION,
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"gearmon {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name, module in _available_commands().items():
        doc = (module.__doc__ or name).strip().splitlines()[0]
        p = sub.add_parser(
            name,
            help=doc,
            description=module.__doc__,
            formatter_class=argparse.RawDescriptionHelpFormatter,
        )
        module.add_arguments(p)
        p.set_defaults(_run=module.run)
    return parser


_CONTROL = {i: f"\\x{i:02x}" for i in (*range(32), 127)} | {10: "\\n", 13: "\\r", 9: "\\t"}


def one_line(message: object) -> str:
    r"""``message`` on one line: control characters (from a file name, a column name, a
    value a user typed) written as escapes, so an error or a warning is always one line.

    Examples
    --------
    >>> print(one_line("bad.csv\nrm -rf: no such file"))
    bad.csv\nrm -rf: no such file
    """
    return str(message).translate(_CONTROL)


def _warning_printer(command: str):
    def show(message, category, filename, lineno, file=None, line=None) -> None:
        print(f"gearmon {command}: warning: {one_line(message)}", file=sys.stderr)

    return show


class _OneLine(logging.Formatter):
    def format(self, record: logging.LogRecord) -> str:
        return one_line(super().format(record))


def _quiet_stdout() -> None:
    """After a broken pipe: point stdout at /dev/null, so the interpreter's final flush
    raises nothing (Python documentation, signal module, "Note on SIGPIPE")."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):  # stdout without a file descriptor (tests)
        pass


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``gearmon`` command line; return the exit status."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, --version and argument errors
        return exc.code if isinstance(exc.code, int) else 2
    if getattr(args, "_run", None) is None:
        parser.print_help(sys.stderr)
        return 2
    old = warnings.showwarning
    warnings.showwarning = _warning_printer(args.command)
    log = logging.getLogger("gearmon")
    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(_OneLine(f"gearmon {args.command}: %(message)s"))
    old_level = log.level
    log.addHandler(handler)
    log.setLevel(logging.INFO)
    try:
        status = int(args._run(args) or 0)
        sys.stdout.flush()  # a broken pipe shows here, not in the interpreter's exit
        return status
    except GearmonError as exc:
        print(f"gearmon {args.command}: error: {one_line(exc)}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        _quiet_stdout()
        return 0
    except KeyboardInterrupt:
        print("gearmon: interrupted", file=sys.stderr)
        return 130
    finally:
        warnings.showwarning = old
        log.removeHandler(handler)
        log.setLevel(old_level)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
