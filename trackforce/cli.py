"""The ``trackforce`` command: run scenario files headless (``run``) or validate them (``check``).

Exit statuses (SCENARIO.md): 0 the run finished and every [expect] held; 1 an [expect] failed
(outputs written, one line per failure on stderr); 2 bad input (a short message naming the file
and key, no traceback, no output file); 3 the run went non-finite (no output file); 130
interrupted.

Imports are lazy: ``check``, ``--help`` and ``--version`` never load MuJoCo, numba or rerun. Every
scenario is loaded and validated before the first run, and outputs are written to temporary
names beside their targets and renamed only when every run has finished, so an error leaves no
output file behind (and an older file of the same name as it was).
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import tempfile
import textwrap
import time
from pathlib import Path

__all__ = ["main"]

EXIT_OK = 0
EXIT_EXPECT_FAILED = 1
EXIT_BAD_INPUT = 2
EXIT_NON_FINITE = 3
EXIT_INTERRUPTED = 130

PROGRESS_DELAY = 2.0
"""A progress bar appears once a run has taken this long [s] (and only on a terminal)."""

_clock = time.monotonic  # the progress bar's clock (tests replace it)


class _BadInput(Exception):
    """A command-line problem found before any run: exit status 2."""


def main(argv: list[str] | None = None) -> int:
    """Run the command line ``argv`` (default ``sys.argv[1:]``) and return the exit status."""
    parser = _build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, --version, or a usage error (argparse: status 2)
        return exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 2)
    try:
        return args.command(args)
    except KeyboardInterrupt:
        return EXIT_INTERRUPTED


# ------------------------------------------------------------------------------------------
# Command line
# ------------------------------------------------------------------------------------------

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


def _rate(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"must be a finite rate > 0 Hz, got {text}")
    return value


def _build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="trackforce",
        description="Tracked-vehicle track-terrain forces for MuJoCo: run scenario files "
                    "headless (SCENARIO.md).",
        epilog="exit status: 0 ok, 1 an [expect] failed, 2 bad input, 3 the run went "
               "non-finite, 130 interrupted")
    parser.add_argument("--version", action=_Version)
    sub = parser.add_subparsers(title="commands", metavar="COMMAND", required=True)

    run = sub.add_parser(
        "run", help="simulate scenarios and write their outputs",
        description=textwrap.fill(
            "Simulate one or more scenario files headless. Every file is loaded and validated "
            "before the first run: if any is bad, none runs. Outputs are written under "
            "temporary names and renamed when every run has finished, so an error leaves no "
            "output file. With no output option the runs still happen (useful for [expect] in "
            "CI) and print their summaries.", 78),
        epilog="examples:\n"
               "  trackforce run step_steer.toml --csv out.csv --rrd out.rrd\n"
               "  trackforce run examples/*.toml --out-dir results --rrd\n"
               + textwrap.fill("exit status: 0 ok, 1 an [expect] failed (outputs are still "
                               "written), 2 bad input, 3 the run went non-finite, 130 "
                               "interrupted", 78),
        formatter_class=argparse.RawDescriptionHelpFormatter)
    run.add_argument("scenarios", nargs="+", metavar="SCENARIO.toml",
                     help="scenario files (SCENARIO.md)")
    run.add_argument("--csv", metavar="OUT.csv",
                     help="write the run's table to OUT.csv (one scenario only)")
    run.add_argument("--rrd", nargs="?", const=True, metavar="OUT.rrd",
                     help="write a rerun recording: to OUT.rrd (one scenario), or, given "
                          "without a file name together with --out-dir, to DIR/<name>.rrd for "
                          "every scenario")
    run.add_argument("--out-dir", metavar="DIR",
                     help="write DIR/<name>.csv (and DIR/<name>.rrd with --rrd) for every "
                          "scenario, <name> being the scenario file's name without .toml; "
                          "DIR must exist; needed to write outputs of several scenarios")
    run.add_argument("--log-rate", type=_rate, metavar="HZ",
                     help="rows per simulated second in the recording (needs --rrd; default: "
                          "the recorder's)")
    run.add_argument("--plots-every-step", action="store_true",
                     help="log every output row to the recording's plots/* series (default: at "
                          "the log rate, like the 3-D data)")
    run.add_argument("-q", "--quiet", action="store_true",
                     help="print no summary line and no progress bar (errors and [expect] "
                          "failures are still printed)")
    run.set_defaults(command=_cmd_run)

    bench = sub.add_parser(
        "bench", help="time a trackforce step against bare mj_step, in one process",
        description="Time, in one process and as medians of repeated runs, bare mj_step of the "
                    "paper's hull in a Python and a compiled loop, a trackforce step in both "
                    "loops (paper and material models), the usual wheel workaround, the batch "
                    "throughput on two threads over one, and the history memory per vehicle.")
    bench.add_argument("--json", action="store_true", help="end the output with one JSON object of the figures")
    bench.add_argument("--steps", type=int, default=2000, help="steps per timed slice (default 2000)")
    bench.add_argument("--repeats", type=int, default=25, help="rounds of slices; medians are kept (default 25)")
    bench.set_defaults(command=_cmd_bench)

    check = sub.add_parser(
        "check", help="validate scenario files without running them",
        description="Load and validate scenario files and build each vehicle model as 'run' "
                    "would (compiled, [expect] columns checked against the vehicle's), without "
                    "simulating: prints '<file>: ok' for each good file and a short message for "
                    "each bad one, and a note on stderr when [output] rate is rounded to a whole "
                    "number of steps or a CSV of the run would exceed 1 GB. Exit status 0 if "
                    "every file is good, 2 otherwise.")
    check.add_argument("scenarios", nargs="+", metavar="SCENARIO.toml", help="scenario files")
    check.set_defaults(command=_cmd_check)
    return parser


# ------------------------------------------------------------------------------------------
# bench
# ------------------------------------------------------------------------------------------

def _cmd_bench(args: argparse.Namespace) -> int:
    if args.steps < 100 or args.repeats < 1:
        _error("bench: --steps must be >= 100 and --repeats >= 1")
        return EXIT_BAD_INPUT
    from trackforce import bench

    return bench.main(steps=args.steps, repeats=args.repeats, as_json=args.json)


# ------------------------------------------------------------------------------------------
# check
# ------------------------------------------------------------------------------------------

def _cmd_check(args: argparse.Namespace) -> int:
    """Load each scenario and build its vehicle as ``run`` would (compiled, Tracks set up, the
    [expect] columns checked), without stepping; print ``<file>: ok`` or the error, and a note
    for what the run would write (a rounded [output] rate, a CSV over 1 GB) or warn about."""
    import importlib
    import warnings

    from trackforce.scenario.load import check_timestep, load_scenario, output_notes
    from trackforce.scenario.spec import ScenarioError

    runner = importlib.import_module("trackforce.scenario.runner")  # via sys.modules (tests swap it)
    status = EXIT_OK
    for file in args.scenarios:
        try:
            scn = load_scenario(file)
            # The step may be the vehicle model's: bound the history and the run length at it
            # before prepare allocates the history.
            check_timestep(scn, runner.build_spec(scn).option.timestep)
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                model, _, tracks, prefix = runner.prepare(scn)
        except ScenarioError as err:
            _error(str(err) if err.file else f"{file}: {err}")
            status = EXIT_BAD_INPUT
            continue
        print(f"{file}: ok", flush=True)
        notes = [f"{file}: {str(w.message).removeprefix('trackforce: ')}" for w in caught]
        notes += output_notes(scn, float(model.opt.timestep), len(tracks.columns(prefix)))
        for note in notes:
            print(f"trackforce: note: {note}", file=sys.stderr, flush=True)
    return status


# ------------------------------------------------------------------------------------------
# run
# ------------------------------------------------------------------------------------------

class _Output:
    """One output file: its final path and the temporary file it is written to first."""

    def __init__(self, kind: str, path: Path):
        self.kind, self.path, self.temp = kind, path, None

    def stage(self) -> None:
        fd, temp = tempfile.mkstemp(prefix=f".{self.path.name}.", suffix=f".part{self.path.suffix}",
                                    dir=self.path.parent)
        os.close(fd)
        self.temp = Path(temp)
        mask = os.umask(0)
        os.umask(mask)
        os.chmod(self.temp, 0o666 & ~mask)

    def discard(self) -> None:
        if self.temp is not None:
            try:
                self.temp.unlink()
            except OSError:
                pass
            self.temp = None

    def commit(self) -> None:
        os.replace(self.temp, self.path)
        self.temp = None


def _cmd_run(args: argparse.Namespace) -> int:
    from trackforce.scenario.spec import ScenarioError

    try:
        targets = _plan_outputs(args)
    except _BadInput as err:
        _error(str(err))
        return EXIT_BAD_INPUT

    scenarios = _load_all(args.scenarios)
    if scenarios is None:
        return EXIT_BAD_INPUT
    try:
        _check_not_inputs(scenarios, targets)
    except _BadInput as err:
        _error(str(err))
        return EXIT_BAD_INPUT

    outputs = [out for outs in targets for out in outs]
    try:
        for out in outputs:
            try:
                out.stage()
            except OSError as err:
                _error(f"cannot write {out.path}: {err.strerror or err}")
                return EXIT_BAD_INPUT
        status = _run_all(args, scenarios, targets)
        if status in (EXIT_OK, EXIT_EXPECT_FAILED):
            for out in outputs:
                try:
                    out.commit()
                except OSError as err:
                    _error(f"cannot write {out.path}: {err.strerror or err}")
                    return EXIT_BAD_INPUT
        return status
    except ScenarioError as err:
        _error(str(err))
        return EXIT_BAD_INPUT
    finally:
        for out in outputs:
            out.discard()


def _plan_outputs(args: argparse.Namespace) -> list[list[_Output]]:
    """The output files of each scenario, their folders checked (exit 2 before any run)."""
    files = args.scenarios
    rrd_name = args.rrd if isinstance(args.rrd, str) else None
    want_rrd = args.rrd is not None
    if args.log_rate is not None and not want_rrd:
        raise _BadInput("--log-rate sets the recording's rate: give --rrd too")
    for option, value in (("--csv", args.csv), ("--rrd", rrd_name)):
        if value is not None and value.lower().endswith(".toml"):
            raise _BadInput(f"{option} {value}: refusing to write over a scenario file "
                            f"(to record, put {option} after the scenarios or name an output file)")

    if args.out_dir is not None:
        if args.csv is not None:
            raise _BadInput("--csv and --out-dir do not go together: --out-dir writes "
                            "DIR/<name>.csv for every scenario")
        if rrd_name is not None:
            raise _BadInput("--rrd takes no file name with --out-dir: it writes DIR/<name>.rrd")
        folder = Path(args.out_dir)
        if not folder.is_dir():
            raise _BadInput(f"--out-dir {args.out_dir}: "
                            + ("not a folder" if folder.exists() else "no such folder"))
        targets = []
        seen: dict[Path, str] = {}
        for file in files:
            stem = Path(file).stem
            outs = [_Output("csv", folder / f"{stem}.csv")]
            if want_rrd:
                outs.append(_Output("rrd", folder / f"{stem}.rrd"))
            for out in outs:
                if out.path in seen:
                    raise _BadInput(f"{seen[out.path]} and {file} would both write {out.path}")
                seen[out.path] = file
            targets.append(outs)
        return targets

    if len(files) > 1 and (args.csv is not None or want_rrd):
        raise _BadInput("several scenarios write their outputs with --out-dir DIR "
                        "(--csv and --rrd name the files of one scenario)")
    if want_rrd and rrd_name is None:
        raise _BadInput("--rrd needs a file name (or --out-dir DIR)")
    outs = []
    for option, kind, name in (("--csv", "csv", args.csv), ("--rrd", "rrd", rrd_name)):
        if name is None:
            continue
        path = Path(name)
        parent = path.parent
        if not parent.is_dir():
            raise _BadInput(f"{option} {name}: folder '{parent}' does not exist")
        if path.is_dir():
            raise _BadInput(f"{option} {name}: is a folder")
        outs.append(_Output(kind, path))
    if len(outs) == 2 and outs[0].path.resolve() == outs[1].path.resolve():
        raise _BadInput(f"--csv and --rrd name the same file: {args.csv}")
    return [outs] + [[] for _ in files[1:]]


def _load_all(files: list[str]):
    """Every scenario, or None after printing the error of each bad file."""
    from trackforce.scenario.load import load_scenario
    from trackforce.scenario.spec import ScenarioError

    scenarios, bad = [], False
    for file in files:
        try:
            scenarios.append(load_scenario(file))
        except ScenarioError as err:
            _error(str(err))
            bad = True
    return None if bad else scenarios


def _check_not_inputs(scenarios, targets) -> None:
    """Refuse to write an output over a scenario file or an [input] csv."""
    inputs = {}
    for scn in scenarios:
        inputs[Path(scn.path).resolve()] = str(scn.path)
        if scn.input.source != "[input]":
            inputs[Path(scn.input.source).resolve()] = scn.input.source
    for outs in targets:
        for out in outs:
            name = inputs.get(out.path.resolve())
            if name is not None:
                raise _BadInput(f"refusing to write the {out.kind} output over the input {name}")


def _run_all(args, scenarios, targets) -> int:
    """Run every scenario, writing its outputs to their temporary files. The exit status.

    CSV outputs stream to disk as the run produces rows, so a long run's memory stays flat; a
    run that also writes a recording keeps its rows for it. Several scenarios run in parallel,
    one thread each up to the number of cores (``runner.run_many``)."""
    import numpy as np

    import importlib

    runner = importlib.import_module("trackforce.scenario.runner")  # via sys.modules (tests swap it)
    from trackforce.scenario.csvout import CsvStream
    from trackforce.scenario.expect import ColumnStats, evaluate
    from trackforce.scenario.load import check_expect_columns
    from trackforce.scenario.spec import ScenarioError

    streams = [[CsvStream(out.temp) if out.kind == "csv" else None for out in outs] for outs in targets]
    keeps = [any(out.kind == "rrd" for out in outs) for outs in targets]

    def sink_for(k):
        started = []

        def sink(names, rows):
            for stream in streams[k]:
                if stream is not None:
                    stream.write(rows, names)
            started.append(True)
        sink.started = started
        return sink

    sinks = [sink_for(k) for k in range(len(scenarios))]
    status = EXIT_OK
    show_progress = not args.quiet and _is_tty(sys.stderr) and len(scenarios) == 1
    try:
        if len(scenarios) == 1:
            bar = _ProgressBar(scenarios[0].name, sys.stderr) if show_progress else None
            try:
                try:
                    results = [runner.run_scenario(scenarios[0], progress=bar, sink=sinks[0], keep=keeps[0])]
                except (runner.NonFiniteError, ScenarioError) as err:
                    results = [err]
            finally:
                if bar is not None:
                    bar.close()
        else:
            results = runner.run_many(scenarios, sinks=sinks, keeps=keeps)
        for k, (scn, outs, result) in enumerate(zip(scenarios, targets, results)):
            if isinstance(result, runner.NonFiniteError):
                text = str(result)
                _error(text if text.startswith(str(scn.path)) else f"{scn.path}: {text}")
                return EXIT_NON_FINITE
            if isinstance(result, ScenarioError):
                _error(str(result) if result.file else f"{scn.path}: {result}")
                return EXIT_BAD_INPUT
            stats = getattr(result, "stats", None)
            if stats is None or not stats.last:
                stats = ColumnStats.of(result.columns)
            check_expect_columns(scn, list(stats.last))
            if not sinks[k].started and result.columns:   # a runner that kept its rows only
                names = list(result.columns)
                sinks[k](names, np.column_stack([np.asarray(result.columns[n], float) for n in names]))
            if not args.quiet:
                print(_summary(scn, result, stats), flush=True)
            failures = evaluate(scn.expect, stats)
            for message in failures:
                print(f"{scn.path}: {message}", file=sys.stderr)
            if failures:
                status = EXIT_EXPECT_FAILED
            for out, stream in zip(outs, streams[k]):
                try:
                    if stream is not None:
                        stream.close()
                    else:
                        from trackforce.record import write_rrd
                        write_rrd(result, out.temp, log_rate=args.log_rate,
                                  plots_every_step=args.plots_every_step)
                except OSError as err:
                    _error(f"cannot write {out.path}: {err.strerror or err}")
                    return EXIT_BAD_INPUT
    finally:
        for row in streams:
            for stream in row:
                if stream is not None:
                    stream.close()
    return status


# ------------------------------------------------------------------------------------------
# Printing
# ------------------------------------------------------------------------------------------

def _error(message: str) -> None:
    print(f"trackforce: error: {message}", file=sys.stderr, flush=True)


def _is_tty(stream) -> bool:
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError):
        return False


def _summary(scn, result, stats) -> str:
    """``<name>: final x=.. m y=.. m yaw=..° | <sim> s simulated in <wall> s (<rtf>x real time)``."""

    def last(name: str) -> float:
        v = stats.last.get(name)
        return math.nan if v is None else float(v)

    sim = last("t")
    if math.isnan(sim):
        sim = float(scn.duration)
    wall = float(result.wall_time)
    rtf = sim / wall if wall > 0 else math.inf
    return (f"{scn.name}: final x={last('x'):.3f} m y={last('y'):.3f} m "
            f"yaw={math.degrees(last('yaw')):.2f}{_degree_sign()} | {sim:g} s simulated in "
            f"{wall:.2f} s ({_ratio(rtf)}x real time)")


def _ratio(r: float) -> str:
    if not math.isfinite(r):
        return "inf"
    return f"{r:.0f}" if r >= 100 else f"{r:.1f}" if r >= 10 else f"{r:.2f}"


def _degree_sign() -> str:
    try:
        "°".encode(sys.stdout.encoding or "ascii")
    except (UnicodeEncodeError, LookupError):
        return " deg"
    return "°"


class _ProgressBar:
    """A one-line progress bar on a terminal, drawn once a run has taken PROGRESS_DELAY s.

    The runner calls it with the fraction done; ``close`` erases the line.
    """

    WIDTH = 30

    def __init__(self, label: str, stream):
        self.label = label if len(label) <= 30 else label[:27] + "..."
        self.stream = stream
        self.start = _clock()
        self.last = None
        self.drawn = 0

    def __call__(self, fraction: float) -> None:
        now = _clock()
        elapsed = now - self.start
        if elapsed < PROGRESS_DELAY or (self.last is not None and now - self.last < 0.1):
            return
        self.last = now
        f = float(fraction)
        f = 0.0 if math.isnan(f) else min(max(f, 0.0), 1.0)
        filled = int(f * self.WIDTH + 0.5)
        line = (f"{self.label} [{'#' * filled}{'.' * (self.WIDTH - filled)}] {100 * f:3.0f}%"
                f"  {elapsed:.0f} s")
        if 0 < f < 1:
            line += f", about {elapsed * (1 - f) / f:.0f} s left"
        self.stream.write("\r" + line + " " * max(0, self.drawn - len(line)))
        self.stream.flush()
        self.drawn = len(line)

    def close(self) -> None:
        if self.drawn:
            self.stream.write("\r" + " " * self.drawn + "\r")
            self.stream.flush()
            self.drawn = 0


if __name__ == "__main__":
    sys.exit(main())
