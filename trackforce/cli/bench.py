"""``trackforce bench``: time a trackforce step against bare mj_step, in one process."""

from __future__ import annotations

import argparse

from trackforce.cli.console import error
from trackforce.cli.exits import EXIT_BAD_INPUT

__all__ = ["add_parser", "main"]


def add_parser(subparsers) -> argparse.ArgumentParser:
    """The ``bench`` subcommand's parser, added to ``subparsers``."""
    bench = subparsers.add_parser(
        "bench", help="time a trackforce step against bare mj_step, in one process",
        description="Time, in one process and as medians of repeated runs, bare mj_step of the "
                    "paper's hull in a Python and a compiled loop, a trackforce step in both "
                    "loops (paper and material models), the usual wheel workaround, the batch "
                    "throughput on two threads over one, the history memory per vehicle, and the "
                    "3-D hull beside MuJoCo's surfacevel tank on flat ground and on bumps.")
    bench.add_argument("--json", action="store_true",
                       help="print only the JSON object of the figures on stdout (the table goes "
                            "to stderr)")
    bench.add_argument("--steps", type=int, default=2000, help="steps per timed slice (default 2000)")
    bench.add_argument("--repeats", type=int, default=25, help="rounds of slices; medians are kept (default 25)")
    bench.add_argument("--warp", action="store_true",
                       help="also time the Warp batch (the extra warp): warp_vehicle_steps_per_s for "
                            "nworld = 1, 64, 1024, 4096 on one Warp device")
    bench.add_argument("--warp-device", metavar="DEV", help="the Warp device (default: Warp's, the first GPU "
                                                           "if there is one)")
    bench.add_argument("--warp-worlds", metavar="N,N,...", help="the batch sizes to time (default 1,64,1024,4096)")
    return bench


def main(args: argparse.Namespace) -> int:
    """Run ``trackforce.bench`` with the parsed options; the exit status."""
    if args.steps < 100 or args.repeats < 1:
        error("bench: --steps must be >= 100 and --repeats >= 1")
        return EXIT_BAD_INPUT
    worlds = None
    if args.warp_worlds is not None:
        try:
            worlds = tuple(int(v) for v in args.warp_worlds.split(","))
        except ValueError:
            worlds = ()
        if not worlds or min(worlds) < 1:
            error(f"bench: --warp-worlds must be a list of integers >= 1, got {args.warp_worlds!r}")
            return EXIT_BAD_INPUT
    if (args.warp_device is not None or worlds is not None) and not args.warp:
        error("bench: --warp-device and --warp-worlds need --warp")
        return EXIT_BAD_INPUT
    from trackforce import bench

    if args.warp:
        try:
            import trackforce.warp  # noqa: F401
        except ImportError as err:
            error(f"bench --warp: {err}")
            return EXIT_BAD_INPUT
    warp = {"device": args.warp_device, "nworlds": worlds} if args.warp else None
    return bench.main(steps=args.steps, repeats=args.repeats, as_json=args.json, warp=warp)
