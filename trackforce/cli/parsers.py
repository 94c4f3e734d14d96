"""One way to declare a subcommand's parser: its one-line summary for ``trackforce --help``, its
description and examples and exit statuses for its own ``--help``, each wrapped to ``WIDTH``.

    p = subcommand(subparsers, "run", "simulate scenarios and write their outputs",
                   "Simulate one or more scenario files headless. ...",
                   examples=["trackforce run examples/step_steer.toml --csv out/step_steer.csv"],
                   status="0 ok, 1 an [expect] failed, 2 bad input")

Standard library only (the parser is built for ``--help``, which loads nothing else).
"""

from __future__ import annotations

import argparse
import math
import textwrap

__all__ = ["WIDTH", "positive", "subcommand"]

WIDTH = 78
"""Columns the help texts are wrapped to."""


def subcommand(subparsers, name: str, summary: str, description: str, *, examples=(),
               status: str | None = None) -> argparse.ArgumentParser:
    """Add the subcommand ``name`` to ``subparsers`` and return its parser: ``examples`` (command
    lines, shown as written) and ``status`` (the exit statuses) go after the options. The
    description's line breaks and indentation do not count (a triple-quoted text reads as prose)."""
    epilog = [("examples:" if len(examples) > 1 else "example:")] if examples else []
    epilog += [f"  {line}" for line in examples]
    if status is not None:
        epilog.append(textwrap.fill(f"exit status: {status}", WIDTH))
    return subparsers.add_parser(name, help=summary, description=textwrap.fill(" ".join(description.split()), WIDTH),
                                 epilog="\n".join(epilog) or None,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)


def positive(kind=float, unit: str = ""):
    """An argparse ``type``: a finite number of ``kind`` (float or int) above 0, in ``unit``
    (e.g. ``--log-rate``: a rate > 0 Hz; ``--jobs``: an integer >= 1)."""
    what = "integer" if kind is int else "number"

    def parse(text: str):
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"not a{'n' if kind is int else ''} {what}: {text!r}") from None
        if not (math.isfinite(value) and value > 0):
            raise argparse.ArgumentTypeError(f"must be a finite {what} > 0{' ' + unit if unit else ''}, got {text}")
        return value

    return parse
