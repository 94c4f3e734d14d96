"""The ``trackforce`` command: run scenario files headless (``run``) or validate them (``check``).

Exit statuses (SCENARIO.md): 0 the run finished and every [expect] held; 1 an [expect] failed
(outputs written, one line per failure on stderr); 2 bad input, or an output that cannot be
written (a full disk): a short message naming the file and key, no traceback, no output file;
3 the run went non-finite (no output file); 4 an internal error (one line asking for a report;
``TRACKFORCE_DEBUG=1`` adds the traceback); 130 interrupted (SIGINT, Ctrl-C); 143 terminated
(SIGTERM: ``timeout``, CI cancellation, ``docker stop``), with no output file left either way.

Imports are lazy: ``check``, ``--help`` and ``--version`` never load MuJoCo, numba or rerun. Every
scenario is loaded and validated before the first run, and outputs are written to temporary
names beside their targets and renamed only when every run has finished, so an error leaves no
output file behind (and an older file of the same name as it was); FIFOs, devices and ``-``
(standard output) are written directly instead (``trackforce.outfile``). Python warnings and
MuJoCo's own warnings become one-line notes ("trackforce: note: ..."), silenced by ``-q``.

Each subcommand is a module named in :data:`COMMANDS`, with ``add_parser(subparsers)`` (returns
its parser) and ``main(args) -> int`` (the exit status). The package's other modules: ``exits``
(statuses and the errors that lead to them), ``signals`` (SIGTERM), ``console`` (errors and
notes on stderr), ``progress``, ``outputs`` (the output files of ``run``) and ``summary``.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from trackforce.cli.console import warnings_as_notes
from trackforce.cli.exits import (DEBUG_VARIABLE, EXIT_BAD_INPUT, EXIT_EXPECT_FAILED,
                                  EXIT_INTERNAL_ERROR, EXIT_INTERRUPTED, EXIT_NON_FINITE, EXIT_OK,
                                  EXIT_TERMINATED, crash_status)
from trackforce.cli.signals import Terminated, sigterm_raises

__all__ = ["COMMANDS", "DEBUG_VARIABLE", "EXIT_BAD_INPUT", "EXIT_EXPECT_FAILED",
           "EXIT_INTERNAL_ERROR", "EXIT_INTERRUPTED", "EXIT_NON_FINITE", "EXIT_OK",
           "EXIT_TERMINATED", "build_parser", "main"]

COMMANDS: dict[str, str] = {
    "run": "trackforce.cli.run",
    "bench": "trackforce.cli.bench",
    "check": "trackforce.cli.check",
    "sweep": "trackforce.sweep.cli",
    "fit": "trackforce.fit.cli",
    "vehicle": "trackforce.cli.vehicle",
}
"""Subcommand name -> the module that defines it (``add_parser(subparsers)``, ``main(args)``),
in the order ``--help`` lists them. Its module is imported to build the parser, so it imports
only the standard library at module level."""


def main(argv: list[str] | None = None) -> int:
    """Run the command line ``argv`` (default ``sys.argv[1:]``) and return the exit status."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, --version, or a usage error (argparse: status 2)
        return exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 2)
    quiet = getattr(args, "quiet", False)
    try:
        with sigterm_raises(), warnings_as_notes(quiet):
            return args.command(args)
    except (KeyboardInterrupt, Terminated, Exception) as err:  # never a traceback unless asked
        return crash_status(err)


class _Parser(argparse.ArgumentParser):
    """argparse with a two-line error instead of the usage block."""

    def error(self, message: str):
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message}\n"
                                  f"(see '{self.prog} --help')\n")


class _Version(argparse.Action):
    def __init__(self, option_strings, dest, **kwargs):
        super().__init__(option_strings, dest, nargs=0, help="print the version and exit")

    def __call__(self, parser, namespace, values, option_string=None):
        print(f"trackforce {_version()}")
        parser.exit(EXIT_OK)


def _version() -> str:
    try:
        from importlib.metadata import version
        return version("trackforce")
    except Exception:  # not installed (a source checkout): the package's own string
        return str(getattr(sys.modules.get("trackforce"), "__version__", "unknown"))


def build_parser() -> argparse.ArgumentParser:
    """The command's parser: one subparser per entry of COMMANDS, whose ``main`` becomes
    ``args.command``."""
    parser = _Parser(
        prog="trackforce",
        description="Tracked-vehicle track-terrain forces for MuJoCo: run scenario files "
                    "headless (SCENARIO.md).",
        epilog="exit status: 0 ok, 1 an [expect] failed, 2 bad input (or an output that cannot "
               "be written), 3 the run went non-finite, 4 internal error, 130 interrupted, 143 "
               "terminated")
    parser.add_argument("--version", action=_Version)
    sub = parser.add_subparsers(title="commands", metavar="COMMAND", required=True)
    for module_name in COMMANDS.values():
        command = importlib.import_module(module_name)
        command.add_parser(sub).set_defaults(command=command.main)
    return parser
