"""``trackforce run``: simulate scenario files headless and write their outputs.

Every scenario is loaded and validated before the first run; the outputs (``outputs``) are
streamed chunk by chunk into temporary files and committed only when every run has finished
with status 0 or 1, so an error leaves no output file behind.
"""

from __future__ import annotations

import argparse
import os
import sys

from trackforce.cli.console import error, is_tty, note
from trackforce.cli.exits import (EXIT_BAD_INPUT, EXIT_EXPECT_FAILED, EXIT_NON_FINITE, EXIT_OK,
                                  BadInput, WriteError)
from trackforce.cli.parsers import positive, subcommand
from trackforce.cli.outputs import check_not_inputs, make_folders, opened, plan_outputs, remove_made
from trackforce.extras import ExtraMissing, need
from trackforce.cli.progress import CompileNotice, ProgressBar
from trackforce.cli.summary import rate_note, summary

__all__ = ["RERUN_LOG_VARIABLE", "add_parser", "main"]

RERUN_LOG_VARIABLE = "RUST_LOG"
"""rerun's own log: off unless the user sets it (a failed write is reported as our one line)."""


def add_parser(subparsers) -> argparse.ArgumentParser:
    """The ``run`` subcommand's parser, added to ``subparsers``."""
    from trackforce.record.defaults import DEFAULT_LOG_RATE
    from trackforce.scenario.spec import DEFAULT_OUTPUT_RATE

    run = subcommand(
        subparsers, "run", "simulate scenarios and write their outputs",
        """Simulate one or more scenario files headless. Every file is loaded and validated before the
        first run: if any is bad, none runs. Outputs are written under temporary names and
        renamed when every run has finished, so an error leaves no output file; a FIFO, a
        device such as /dev/null, or '-' (standard output) is written directly instead, not
        atomically, and a symlink is followed to its target. With no output option the runs
        still happen (useful for [expect] in CI) and print their summaries.""",
        examples=["trackforce run examples/step_steer.toml --csv out/step_steer.csv --rrd out/step_steer.rrd",
                  "trackforce run examples/*.toml --out-dir results --rrd",
                  "trackforce run examples/step_steer.toml --csv - | gzip > out.csv.gz"],
        status="0 ok, 1 an [expect] failed (outputs are still written), 2 bad input or an output "
               "that cannot be written (e.g. a full disk), 3 the run went non-finite, 4 internal "
               "error, 130 interrupted, 143 terminated (SIGTERM)")
    run.add_argument("scenarios", nargs="+", metavar="SCENARIO.toml",
                     help="scenario files (SCENARIO.md)")
    run.add_argument("--csv", metavar="OUT.csv",
                     help="write the run's table to OUT.csv (one scenario only; '-': standard "
                          "output, the summary line then goes to stderr; its folder is created "
                          "if missing); rows at [output] rate, "
                          f"default {DEFAULT_OUTPUT_RATE:g} per simulated second")
    run.add_argument("--rrd", nargs="?", const=True, metavar="OUT.rrd",
                     help="write a rerun recording (needs trackforce[rerun]): to OUT.rrd (one "
                          "scenario; its folder is created if missing), or, given without a file "
                          "name together with --out-dir, to DIR/<name>.rrd for every scenario")
    run.add_argument("--out-dir", metavar="DIR",
                     help="write DIR/<name>.csv (and DIR/<name>.rrd with --rrd) for every "
                          "scenario, <name> being the scenario file's name without .toml; "
                          "DIR is created if missing (as mkdir -p does); needed to write "
                          "outputs of several scenarios")
    run.add_argument("--log-rate", type=positive(float, "Hz"), metavar="HZ",
                     help="rows per simulated second in the recording (needs --rrd; default: "
                          f"{DEFAULT_LOG_RATE:g})")
    run.add_argument("--plots-every-step", action="store_true",
                     help="log every output row to the recording's plots/* series (default: at "
                          "the log rate, like the 3-D data)")
    run.add_argument("-q", "--quiet", action="store_true",
                     help="print no summary line, no notes and no progress bar (errors and "
                          "[expect] failures are still printed)")
    return run


def main(args: argparse.Namespace) -> int:
    """Plan the outputs, load every scenario, run them all and commit the outputs; the exit
    status (bad input is found before any run)."""
    from trackforce.scenario.spec import ScenarioError

    os.environ.setdefault(RERUN_LOG_VARIABLE, "off")

    try:
        if args.rrd is not None:
            need("rerun", "--rrd")              # before any run: nothing is written without it
        targets = plan_outputs(args)
        scenarios = _load_all(args.scenarios)
        if scenarios is None:
            return EXIT_BAD_INPUT
        check_not_inputs(scenarios, targets)
        made = make_folders(args, targets)
    except (BadInput, ExtraMissing) as err:
        error(str(err))
        return EXIT_BAD_INPUT

    outputs = [out for outs in targets for out in outs]
    status = EXIT_BAD_INPUT
    try:
        status = _run_all(args, scenarios, targets)
        if status in (EXIT_OK, EXIT_EXPECT_FAILED):
            for out in outputs:
                out.commit()
        return status
    except (WriteError, ScenarioError) as err:
        status = EXIT_BAD_INPUT
        error(str(err))
        return EXIT_BAD_INPUT
    finally:
        for out in outputs:
            out.discard()
        if status not in (EXIT_OK, EXIT_EXPECT_FAILED):
            remove_made(made)                   # a failed run leaves no folder it made either


def _load_all(files: list[str]):
    """Every scenario, or None after printing the error of each bad file."""
    from trackforce.scenario.load import load_scenario
    from trackforce.scenario.spec import ScenarioError

    scenarios, bad = [], False
    for file in files:
        try:
            scenarios.append(load_scenario(file))
        except ScenarioError as err:
            error(str(err))
            bad = True
    return None if bad else scenarios


def _run_all(args, scenarios, targets) -> int:
    """Run every scenario, streaming its outputs into their (temporary) files, and report each
    run; the exit status.

    The CSV and the recording are written chunk by chunk as the run produces rows, so a long
    run's memory stays flat. Several scenarios run in parallel, one thread each up to the number
    of cores (``runner.run_many``); Ctrl-C or SIGTERM stops them all at their next chunk.
    """
    from trackforce.mj import mujoco_warnings
    from trackforce.scenario.csvout import CsvStream

    for outs in targets:
        for out in outs:
            if out.kind == "csv":
                out.stream = opened(out, lambda: CsvStream(out.file))
    with mujoco_warnings.recording() as mujoco_messages:
        results = _simulate(args, scenarios, targets)
    if not args.quiet:
        for message in dict.fromkeys(mujoco_messages):
            if not message.startswith("trackforce: "):   # the plugin's own refusal: the run's error says it
                note(f"MuJoCo: {message}")
    return _report(args, scenarios, targets, results)


def _simulate(args, scenarios, targets) -> list:
    """The result of each scenario's run (or the DivergedError or ScenarioError that stopped
    it), its rows handed to its outputs as they come; a progress bar for a single run."""
    from trackforce.scenario import runner
    from trackforce.scenario.spec import ScenarioError

    def start_for(outs, scn):
        def start(geometry):
            for out in outs:
                if out.kind == "rrd":
                    from trackforce.record.rerun_log import ColumnStream   # rerun: only with --rrd
                    out.stream = opened(out, lambda: ColumnStream(
                        out.file, geometry, name=scn.name, log_rate=args.log_rate,
                        plots_every_step=args.plots_every_step))
        return start

    def sink_for(outs):
        def sink(names, rows):
            for out in outs:
                out.write(names, rows)
        return sink

    sinks = [sink_for(outs) for outs in targets]
    starts = [start_for(outs, scn) for outs, scn in zip(targets, scenarios)]
    notice = CompileNotice() if not args.quiet and is_tty(sys.stderr) else None
    if len(scenarios) > 1:
        return runner.run_many(scenarios, sinks=sinks, keeps=[False] * len(scenarios),
                               starts=starts, notice=notice)
    show_progress = not args.quiet and is_tty(sys.stderr)
    bar = ProgressBar(scenarios[0].name, sys.stderr) if show_progress else None
    try:
        return [runner.run_scenario(scenarios[0], progress=bar, sink=sinks[0], keep=False,
                                    start=starts[0], notice=notice)]
    except (runner.DivergedError, ScenarioError) as err:
        return [err]
    finally:
        if bar is not None:
            bar.close()


def _report(args, scenarios, targets, results) -> int:
    """Print each run's summary and [expect] failures and complete its outputs; the exit
    status (3 or 2 at the first run that went non-finite or had bad input)."""
    from trackforce.scenario import runner
    from trackforce.scenario.expect import evaluate, undefined_notes
    from trackforce.scenario.load import check_expect_columns
    from trackforce.scenario.spec import ScenarioError

    to_stdout = any(out.file.to_stdout for outs in targets for out in outs)
    summary_stream = sys.stderr if to_stdout else sys.stdout
    status = EXIT_OK
    for scn, outs, result in zip(scenarios, targets, results):
        if isinstance(result, runner.DivergedError):
            text = str(result)
            error(text if text.startswith(str(scn.path)) else f"{scn.path}: {text}")
            return EXIT_NON_FINITE
        if isinstance(result, ScenarioError):
            error(str(result) if result.file else f"{scn.path}: {result}")
            return EXIT_BAD_INPUT
        stats = result.stats
        check_expect_columns(scn, list(stats.last))
        if not args.quiet:
            rounded = rate_note(scn, result)
            if rounded:
                note(rounded)
            if result.info.get("uneven"):      # a planar hull on a slope or a step: once per run
                note(f"{scn.path}: {result.info['uneven']}: the planar model assumes flat, level ground and "
                     f"meets it as a wall; set [vehicle] body = \"3d\" (MODEL.md section 13)")
            print(summary(scn, result, stats), file=summary_stream, flush=True)
        failures = evaluate(scn.expect, stats)
        if not args.quiet:
            for message in undefined_notes(scn.expect, stats):
                note(f"{scn.path}: {message}")
        for message in failures:
            print(f"{scn.path}: {message}", file=sys.stderr)
        if failures:
            status = EXIT_EXPECT_FAILED
        for out in outs:
            out.finish()
    return status
