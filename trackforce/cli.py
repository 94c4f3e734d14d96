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
"""

from __future__ import annotations

import argparse
import contextlib
import math
import os
import signal
import sys
import textwrap
import threading
import time
import traceback
import warnings
from pathlib import Path

from trackforce.outfile import STDOUT, OutputFile

__all__ = ["main"]

EXIT_OK = 0
EXIT_EXPECT_FAILED = 1
EXIT_BAD_INPUT = 2
EXIT_NON_FINITE = 3
EXIT_INTERNAL_ERROR = 4
EXIT_INTERRUPTED = 130      # 128 + SIGINT
EXIT_TERMINATED = 143       # 128 + SIGTERM

DEBUG_VARIABLE = "TRACKFORCE_DEBUG"
"""Set to 1 to get the traceback of an internal error (exit status 4)."""

PROGRESS_DELAY = 2.0
"""A progress bar appears once a run has taken this long [s] (and only on a terminal)."""

_clock = time.monotonic  # the progress bar's clock (tests replace it)


class _BadInput(Exception):
    """A command-line problem found before any run: exit status 2."""


class _WriteError(Exception):
    """An output that cannot be written (a full disk, a read-only folder): exit status 2."""

    def __init__(self, name: str, err: OSError):
        super().__init__(f"cannot write {name}: {err.strerror or err}")


class _Terminated(BaseException):
    """SIGTERM, raised in the main thread like KeyboardInterrupt so that every cleanup runs."""


def main(argv: list[str] | None = None) -> int:
    """Run the command line ``argv`` (default ``sys.argv[1:]``) and return the exit status."""
    parser = _build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, --version, or a usage error (argparse: status 2)
        return exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 2)
    quiet = getattr(args, "quiet", False)
    try:
        with _sigterm_raises(), _warnings_as_notes(quiet):
            return args.command(args)
    except KeyboardInterrupt:
        _error("interrupted")
        return EXIT_INTERRUPTED
    except _Terminated:
        _error("terminated (SIGTERM)")
        return EXIT_TERMINATED
    except Exception as err:   # the last resort: never a traceback unless asked for
        if os.environ.get(DEBUG_VARIABLE, "") not in ("", "0"):
            traceback.print_exc()
        _error(f"internal error: {type(err).__name__}: {_one_line(str(err))} (please report it "
               f"with the command and the scenario; {DEBUG_VARIABLE}=1 shows the traceback)")
        return EXIT_INTERNAL_ERROR


@contextlib.contextmanager
def _sigterm_raises():
    """While the command runs, SIGTERM raises ``_Terminated`` in the main thread (its cleanup
    then removes every temporary file, as for Ctrl-C); the previous handler is put back."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def terminate(signum, frame):
        raise _Terminated()

    previous = signal.signal(signal.SIGTERM, terminate)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


@contextlib.contextmanager
def _warnings_as_notes(quiet: bool):
    """Python warnings (from any thread) as one-line notes on stderr, nothing with -q."""
    def show(message, category, filename, lineno, file=None, line=None):
        if not quiet:
            _note(str(message))

    with warnings.catch_warnings():
        warnings.simplefilter("default")
        warnings.showwarning = show
        yield


def _one_line(text: str) -> str:
    return " ".join(text.split()) or "(no message)"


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


def _log_rate_default() -> float:
    from trackforce.record.defaults import DEFAULT_LOG_RATE
    return DEFAULT_LOG_RATE


def _csv_rate_default() -> float:
    from trackforce.scenario.spec import DEFAULT_OUTPUT_RATE
    return DEFAULT_OUTPUT_RATE


def _build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="trackforce",
        description="Tracked-vehicle track-terrain forces for MuJoCo: run scenario files "
                    "headless (SCENARIO.md).",
        epilog="exit status: 0 ok, 1 an [expect] failed, 2 bad input (or an output that cannot "
               "be written), 3 the run went non-finite, 4 internal error, 130 interrupted, 143 "
               "terminated")
    parser.add_argument("--version", action=_Version)
    sub = parser.add_subparsers(title="commands", metavar="COMMAND", required=True)

    run = sub.add_parser(
        "run", help="simulate scenarios and write their outputs",
        description=textwrap.fill(
            "Simulate one or more scenario files headless. Every file is loaded and validated "
            "before the first run: if any is bad, none runs. Outputs are written under "
            "temporary names and renamed when every run has finished, so an error leaves no "
            "output file; a FIFO, a device such as /dev/null, or '-' (standard output) is "
            "written directly instead, not atomically, and a symlink is followed to its "
            "target. With no output option the runs still happen (useful for [expect] in "
            "CI) and print their summaries.", 78),
        epilog="examples:\n"
               "  trackforce run examples/step_steer.toml --csv out.csv --rrd out.rrd\n"
               "  trackforce run examples/*.toml --out-dir results --rrd\n"
               "  trackforce run examples/step_steer.toml --csv - | gzip > out.csv.gz\n"
               + textwrap.fill("exit status: 0 ok, 1 an [expect] failed (outputs are still "
                               "written), 2 bad input or an output that cannot be written "
                               "(e.g. a full disk), 3 the run went non-finite, 4 internal "
                               "error, 130 interrupted, 143 terminated (SIGTERM)", 78),
        formatter_class=argparse.RawDescriptionHelpFormatter)
    run.add_argument("scenarios", nargs="+", metavar="SCENARIO.toml",
                     help="scenario files (SCENARIO.md)")
    run.add_argument("--csv", metavar="OUT.csv",
                     help="write the run's table to OUT.csv (one scenario only; '-': standard "
                          "output, the summary line then goes to stderr); rows at [output] rate, "
                          f"default {_csv_rate_default():g} per simulated second")
    run.add_argument("--rrd", nargs="?", const=True, metavar="OUT.rrd",
                     help="write a rerun recording: to OUT.rrd (one scenario), or, given "
                          "without a file name together with --out-dir, to DIR/<name>.rrd for "
                          "every scenario")
    run.add_argument("--out-dir", metavar="DIR",
                     help="write DIR/<name>.csv (and DIR/<name>.rrd with --rrd) for every "
                          "scenario, <name> being the scenario file's name without .toml; "
                          "DIR is created if missing (as mkdir -p does); needed to write "
                          "outputs of several scenarios")
    run.add_argument("--log-rate", type=_rate, metavar="HZ",
                     help="rows per simulated second in the recording (needs --rrd; default: "
                          f"{_log_rate_default():g})")
    run.add_argument("--plots-every-step", action="store_true",
                     help="log every output row to the recording's plots/* series (default: at "
                          "the log rate, like the 3-D data)")
    run.add_argument("-q", "--quiet", action="store_true",
                     help="print no summary line, no notes and no progress bar (errors and "
                          "[expect] failures are still printed)")
    run.set_defaults(command=_cmd_run)

    bench = sub.add_parser(
        "bench", help="time a trackforce step against bare mj_step, in one process",
        description="Time, in one process and as medians of repeated runs, bare mj_step of the "
                    "paper's hull in a Python and a compiled loop, a trackforce step in both "
                    "loops (paper and material models), the usual wheel workaround, the batch "
                    "throughput on two threads over one, and the history memory per vehicle.")
    bench.add_argument("--json", action="store_true",
                       help="print only the JSON object of the figures on stdout (the table goes "
                            "to stderr)")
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
    from trackforce.fit.cli import add_parser as add_fit_parser
    add_fit_parser(sub)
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

    from trackforce.scenario.load import load_scenario, output_notes
    from trackforce.scenario.spec import ScenarioError

    runner = importlib.import_module("trackforce.scenario.runner")  # via sys.modules (tests swap it)
    status = EXIT_OK
    for file in args.scenarios:
        try:
            scn = load_scenario(file)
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
    """One output of one scenario: its kind ("csv", "rrd"), the option that named it, the file
    (``trackforce.outfile.OutputFile``) and, during the run, the stream writing it."""

    def __init__(self, kind: str, option: str, path):
        self.kind, self.option = kind, option
        try:
            self.file = OutputFile(path)
        except OSError as err:
            raise _BadInput(f"{option} {path}: {err.strerror or err}") from None
        self.name = self.file.name
        self.stream = None

    def write(self, names, rows) -> None:
        try:
            self.stream.write(rows, names)
        except OSError as err:
            raise _WriteError(self.name, err) from None

    def finish(self) -> None:
        """Complete the written file (still under its temporary name)."""
        if self.stream is not None:
            try:
                self.stream.close()
            except OSError as err:
                raise _WriteError(self.name, err) from None

    def commit(self) -> None:
        try:
            self.file.commit()
        except OSError as err:
            raise _WriteError(self.name, err) from None

    def discard(self) -> None:
        if self.stream is not None:
            with contextlib.suppress(Exception):
                self.stream.discard()
        self.file.discard()


RERUN_LOG_VARIABLE = "RUST_LOG"
"""rerun's own log: off unless the user sets it (a failed write is reported as our one line)."""


def _cmd_run(args: argparse.Namespace) -> int:
    from trackforce.scenario.spec import ScenarioError

    os.environ.setdefault(RERUN_LOG_VARIABLE, "off")

    try:
        targets = _plan_outputs(args)
        scenarios = _load_all(args.scenarios)
        if scenarios is None:
            return EXIT_BAD_INPUT
        _check_not_inputs(scenarios, targets)
        if args.out_dir is not None:
            _make_folder(args.out_dir)
    except _BadInput as err:
        _error(str(err))
        return EXIT_BAD_INPUT

    outputs = [out for outs in targets for out in outs]
    try:
        status = _run_all(args, scenarios, targets)
        if status in (EXIT_OK, EXIT_EXPECT_FAILED):
            for out in outputs:
                out.commit()
        return status
    except (_WriteError, ScenarioError) as err:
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
        if folder.exists() and not folder.is_dir():
            raise _BadInput(f"--out-dir {args.out_dir}: not a folder")
        targets = []
        seen: dict[str, str] = {}
        for file in files:
            stem = Path(file).stem
            outs = [_Output("csv", "--out-dir", folder / f"{stem}.csv")]
            if want_rrd:
                outs.append(_Output("rrd", "--out-dir", folder / f"{stem}.rrd"))
            for out in outs:
                if out.name in seen:
                    raise _BadInput(f"{seen[out.name]} and {file} would both write {out.name}")
                seen[out.name] = file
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
        parent = Path(name).parent
        if name != STDOUT and not parent.is_dir():
            raise _BadInput(f"{option} {name}: folder '{parent}' does not exist")
        if name != STDOUT and Path(name).is_dir():
            raise _BadInput(f"{option} {name}: is a folder")
        outs.append(_Output(kind, option, name))
    same = len(outs) == 2 and outs[0].file.target == outs[1].file.target
    if same and (outs[0].file.to_stdout or not outs[0].file.direct):   # two writers of one file
        raise _BadInput(f"--csv and --rrd name the same file: {args.csv}")
    return [outs] + [[] for _ in files[1:]]


def _make_folder(name: str) -> None:
    """--out-dir's folder, made as ``mkdir -p`` makes it."""
    try:
        Path(name).mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise _BadInput(f"--out-dir {name}: cannot create the folder: {err.strerror or err}") from None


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
            name = None if out.file.to_stdout else inputs.get(out.file.target.resolve())
            if name is not None:
                raise _BadInput(f"refusing to write the {out.kind} output over the input {name}")


def _run_all(args, scenarios, targets) -> int:
    """Run every scenario, streaming its outputs into their (temporary) files. The exit status.

    The CSV and the recording are written chunk by chunk as the run produces rows, so a long
    run's memory stays flat. Several scenarios run in parallel, one thread each up to the number
    of cores (``runner.run_many``); Ctrl-C or SIGTERM stops them all at their next chunk.
    """
    import importlib

    runner = importlib.import_module("trackforce.scenario.runner")  # via sys.modules (tests swap it)
    from trackforce.mj import mujoco_warnings
    from trackforce.scenario.csvout import CsvStream
    from trackforce.scenario.expect import evaluate
    from trackforce.scenario.load import check_expect_columns
    from trackforce.scenario.spec import ScenarioError

    for outs in targets:
        for out in outs:
            if out.kind == "csv":
                out.stream = _opened(out, lambda: CsvStream(out.file))

    def start_for(outs, scn):
        def start(geometry):
            for out in outs:
                if out.kind == "rrd":
                    from trackforce.record.rerun_log import ColumnStream   # rerun: only with --rrd
                    out.stream = _opened(out, lambda: ColumnStream(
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
    notice = _CompileNotice() if not args.quiet and _is_tty(sys.stderr) else None
    summary_stream = sys.stderr if any(out.file.to_stdout for outs in targets for out in outs) else sys.stdout
    status = EXIT_OK
    with mujoco_warnings.recording() as mujoco_messages:
        if len(scenarios) == 1:
            show_progress = not args.quiet and _is_tty(sys.stderr)
            bar = _ProgressBar(scenarios[0].name, sys.stderr) if show_progress else None
            try:
                try:
                    results = [runner.run_scenario(scenarios[0], progress=bar, sink=sinks[0], keep=False,
                                                   start=starts[0], notice=notice)]
                except (runner.DivergedError, ScenarioError) as err:
                    results = [err]
            finally:
                if bar is not None:
                    bar.close()
        else:
            results = runner.run_many(scenarios, sinks=sinks, keeps=[False] * len(scenarios),
                                      starts=starts, notice=notice)
    if not args.quiet:
        for message in dict.fromkeys(mujoco_messages):
            _note(f"MuJoCo: {message}")
    for scn, outs, result in zip(scenarios, targets, results):
        if isinstance(result, runner.DivergedError):
            text = str(result)
            _error(text if text.startswith(str(scn.path)) else f"{scn.path}: {text}")
            return EXIT_NON_FINITE
        if isinstance(result, ScenarioError):
            _error(str(result) if result.file else f"{scn.path}: {result}")
            return EXIT_BAD_INPUT
        stats = result.stats
        check_expect_columns(scn, list(stats.last))
        if not args.quiet:
            note = _rate_note(scn, result)
            if note:
                _note(note)
            print(_summary(scn, result, stats), file=summary_stream, flush=True)
        failures = evaluate(scn.expect, stats)
        for message in failures:
            print(f"{scn.path}: {message}", file=sys.stderr)
        if failures:
            status = EXIT_EXPECT_FAILED
        for out in outs:
            out.finish()
    return status


def _opened(out: _Output, make):
    """``make()``, an output's stream, with an OSError as the output's write error."""
    try:
        return make()
    except OSError as err:
        raise _WriteError(out.name, err) from None


class _CompileNotice:
    """The one-time "compiling kernels" line (on a terminal), whichever run compiles first."""

    def __init__(self):
        self._lock = threading.Lock()
        self._shown = False

    def __call__(self) -> None:
        with self._lock:
            if not self._shown:
                self._shown = True
                print("trackforce: compiling kernels (first run only, about 10 s)...",
                      file=sys.stderr, flush=True)


def _rate_note(scn, result) -> str | None:
    """A note when ``[output] rate`` is not a whole number of steps (``spec.rate_note``)."""
    from trackforce.scenario.spec import rate_note

    if scn.output.rate is None:
        return None
    note = rate_note(scn.output.rate, result.timestep)
    return None if note is None else f"{scn.path}: [output] {note}"


# ------------------------------------------------------------------------------------------
# Printing
# ------------------------------------------------------------------------------------------

def _error(message: str) -> None:
    print(f"trackforce: error: {message}", file=sys.stderr, flush=True)


def _note(message: str) -> None:
    print(f"trackforce: note: {message}", file=sys.stderr, flush=True)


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
    text = (f"{scn.name}: final x={last('x'):.3f} m y={last('y'):.3f} m "
            f"yaw={math.degrees(last('yaw')):.2f}{_degree_sign()} | {sim:g} s simulated in "
            f"{wall:.2f} s ({_ratio(rtf)}x real time)")
    row_rate = getattr(result, "row_rate", math.nan)
    return text + (f", output rows at {row_rate:.6g} Hz" if math.isfinite(row_rate) else "")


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
