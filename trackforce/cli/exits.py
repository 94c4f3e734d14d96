"""The exit statuses of the ``trackforce`` command (SCENARIO.md) and the errors that lead to them.

0 the run finished and every [expect] held; 1 an [expect] failed (outputs written); 2 bad input,
or an output that cannot be written (``BadInput``, ``WriteError``, a ScenarioError); 3 the run
went non-finite; 4 an internal error; 130 interrupted (SIGINT); 143 terminated (SIGTERM).
:func:`crash_status` reports the last three in one line and gives their status.
"""

from __future__ import annotations

import os
import traceback

from trackforce.cli.console import error, one_line
from trackforce.cli.signals import Terminated

__all__ = ["DEBUG_VARIABLE", "EXIT_BAD_INPUT", "EXIT_EXPECT_FAILED", "EXIT_INTERNAL_ERROR",
           "EXIT_INTERRUPTED", "EXIT_NON_FINITE", "EXIT_OK", "EXIT_TERMINATED", "BadInput",
           "WriteError", "crash_status"]

EXIT_OK = 0
EXIT_EXPECT_FAILED = 1
EXIT_BAD_INPUT = 2
EXIT_NON_FINITE = 3
EXIT_INTERNAL_ERROR = 4
EXIT_INTERRUPTED = 130      # 128 + SIGINT
EXIT_TERMINATED = 143       # 128 + SIGTERM

DEBUG_VARIABLE = "TRACKFORCE_DEBUG"
"""Set to 1 to get the traceback of an internal error (exit status 4)."""


class BadInput(Exception):
    """A command-line problem found before any run: exit status 2."""


class WriteError(Exception):
    """An output that cannot be written (a full disk, a read-only folder): exit status 2."""

    def __init__(self, name: str, err: OSError):
        super().__init__(f"cannot write {name}: {err.strerror or err}")


def crash_status(err: BaseException) -> int:
    """Report what stopped a command (Ctrl-C, SIGTERM, or any other exception: an internal
    error, never a traceback unless DEBUG_VARIABLE is set) in one line; its exit status."""
    if isinstance(err, KeyboardInterrupt):
        error("interrupted")
        return EXIT_INTERRUPTED
    if isinstance(err, Terminated):
        error("terminated (SIGTERM)")
        return EXIT_TERMINATED
    if os.environ.get(DEBUG_VARIABLE, "") not in ("", "0"):
        traceback.print_exception(err)
    error(f"internal error: {type(err).__name__}: {one_line(str(err))} (please report it "
          f"with the command and the scenario; {DEBUG_VARIABLE}=1 shows the traceback)")
    return EXIT_INTERNAL_ERROR
