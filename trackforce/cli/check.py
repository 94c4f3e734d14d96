"""``trackforce check``: validate scenario files and build their vehicles, without running them."""

from __future__ import annotations

import argparse
import warnings

from trackforce.cli.console import error, note
from trackforce.cli.exits import EXIT_BAD_INPUT, EXIT_OK

__all__ = ["add_parser", "main"]


def add_parser(subparsers) -> argparse.ArgumentParser:
    """The ``check`` subcommand's parser, added to ``subparsers``."""
    check = subparsers.add_parser(
        "check", help="validate scenario files without running them",
        description="Load and validate scenario files and build each vehicle model as 'run' "
                    "would (compiled, [expect] columns checked against the vehicle's), without "
                    "simulating: prints '<file>: ok' for each good file and a short message for "
                    "each bad one, and a note on stderr when [output] rate is rounded to a whole "
                    "number of steps or a CSV of the run would exceed 1 GB. Exit status 0 if "
                    "every file is good, 2 otherwise.")
    check.add_argument("scenarios", nargs="+", metavar="SCENARIO.toml", help="scenario files")
    check.add_argument("--explain", action="store_true",
                       help="also print the vehicle each file runs: every value, and whether it comes from "
                            "the scenario, the base vehicle or a default")
    return check


def main(args: argparse.Namespace) -> int:
    """Load each scenario and build its vehicle as ``run`` would (compiled, Tracks set up, the
    [expect] columns checked), without stepping; print ``<file>: ok`` or the error, and a note
    for what the run would write (a rounded [output] rate, a CSV over 1 GB) or warn about."""
    from trackforce.scenario import runner
    from trackforce.scenario.load import load_scenario, output_notes
    from trackforce.scenario.spec import ScenarioError

    status = EXIT_OK
    for file in args.scenarios:
        try:
            scn = load_scenario(file)
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                prepared = runner.prepare(scn)
        except ScenarioError as err:
            error(str(err) if err.file else f"{file}: {err}")
            status = EXIT_BAD_INPUT
            continue
        print(f"{file}: ok", flush=True)
        if getattr(args, "explain", False):
            from trackforce.scenario.explain import lines

            print("\n".join(lines(scn, prepared)), flush=True)
        notes = [f"{file}: {str(w.message).removeprefix('trackforce: ')}" for w in caught]
        notes += output_notes(scn, float(prepared.model.opt.timestep), len(prepared.columns))
        for text in notes:
            note(text)
    return status
