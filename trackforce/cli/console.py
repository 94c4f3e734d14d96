"""What the command prints on stderr besides its results: one-line errors and notes.

Every message starts with ``trackforce: error:`` or ``trackforce: note:``; Python warnings from
any thread become notes too (:func:`warnings_as_notes`), silenced by ``-q``.
"""

from __future__ import annotations

import contextlib
import sys
import warnings

__all__ = ["error", "is_tty", "note", "one_line", "warnings_as_notes"]


def error(message: str) -> None:
    """``trackforce: error: <message>`` on stderr."""
    print(f"trackforce: error: {message}", file=sys.stderr, flush=True)


def note(message: str) -> None:
    """``trackforce: note: <message>`` on stderr."""
    print(f"trackforce: note: {message}", file=sys.stderr, flush=True)


def one_line(text: str) -> str:
    """``text`` with its line breaks and runs of spaces made single spaces."""
    return " ".join(text.split()) or "(no message)"


def is_tty(stream) -> bool:
    """Whether ``stream`` is a terminal (False for a closed or replaced stream)."""
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError):
        return False


@contextlib.contextmanager
def warnings_as_notes(quiet: bool):
    """Python warnings (from any thread) as one-line notes on stderr, nothing with -q."""
    def show(message, category, filename, lineno, file=None, line=None):
        if not quiet:   # a warning's own "trackforce: " would come twice
            note(str(message).removeprefix("trackforce: "))

    with warnings.catch_warnings():
        warnings.simplefilter("default")
        warnings.showwarning = show
        yield
