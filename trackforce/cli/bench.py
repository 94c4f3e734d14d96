"""``trackforce bench``: time a trackforce step against bare mj_step, in one process."""

from __future__ import annotations

import argparse

from trackforce.cli.console import error
from trackforce.cli.exits import EXIT_BAD_INPUT
from trackforce.cli.parsers import subcommand

__all__ = ["add_parser", "main"]


def add_parser(subparsers) -> argparse.ArgumentParser:
    """The ``bench`` subcommand's parser, added to ``subparsers``."""
    bench = subcommand(
        subparsers, "bench", "time a trackforce step against bare mj_step, in one process",
        """Time, in one process and as medians of repeated runs, bare mj_step of the paper's hull
        in a Python and a compiled loop, a trackforce step in both loops (paper and material
        models), the usual wheel workaround, the batch throughput on two threads over one, and
        the history memory per vehicle.""")
    bench.add_argument("--json", action="store_true",
                       help="print only the JSON object of the figures on stdout (the table goes "
                            "to stderr)")
    bench.add_argument("--steps", type=int, default=2000, help="steps per timed slice (default 2000)")
    bench.add_argument("--repeats", type=int, default=25, help="rounds of slices; medians are kept (default 25)")
    return bench


def main(args: argparse.Namespace) -> int:
    """Run ``trackforce.bench`` with the parsed options; the exit status."""
    if args.steps < 100 or args.repeats < 1:
        error("bench: --steps must be >= 100 and --repeats >= 1")
        return EXIT_BAD_INPUT
    from trackforce import bench

    return bench.main(steps=args.steps, repeats=args.repeats, as_json=args.json)
