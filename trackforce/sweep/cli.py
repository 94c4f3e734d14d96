"""``trackforce sweep S.toml --out-dir D``: the command line of ``api.run_sweep``.

Exit statuses (SCENARIO.md): 0 every case finished and every [expect] held; 1 some case failed
an [expect] or stopped with status 3 (its row says which, and stderr has one line per such
case); 2 bad input, with nothing run and nothing written.
"""

from __future__ import annotations

import argparse
import os
import sys
import textwrap

__all__ = ["add_parser", "main"]


def add_parser(subparsers) -> argparse.ArgumentParser:
    """Add the ``sweep`` subcommand to ``subparsers`` (``main`` is its command)."""
    from .backends import BACKENDS, LOCAL_WORKERS
    from .run import EACH_KINDS

    p = subparsers.add_parser(
        "sweep", help="run a scenario over lists of values of its keys, one summary row per case",
        description=textwrap.fill(
            "Run every case of a sweep (a scenario file with a [sweep] table, docs/SCENARIO.md, "
            "and/or --set) and write DIR/summary.csv (and summary.parquet with pyarrow): one "
            "row per case with its swept values, status and summary metrics. Every case is "
            "validated before any runs.", 78),
        epilog="examples:\n"
               "  trackforce sweep examples/sweeps/turning_radius.toml --out-dir out --plot\n"
               "  trackforce sweep examples/straight.toml --set terrain.friction=0.3,0.6,0.9 "
               "--out-dir out\n"
               "  trackforce sweep S.toml --out-dir out --backend ray --ray-address HOST:6379\n"
               "exit status: 0 ok, 1 an [expect] failed or a case stopped (status 3), 2 bad input",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("sweep", metavar="SWEEP.toml", help="the sweep (or plain scenario) file")
    p.add_argument("--out-dir", required=True, metavar="DIR", help="where the summary goes "
                   "(created if missing)")
    p.add_argument("--set", dest="settings", action="append", default=[], metavar="KEY=V1,V2",
                   help="sweep a dotted scenario key over these values (repeatable; TOML values, "
                        "e.g. terrain.friction=0.3,0.5 or input.right=[0,5],[0,6])")
    p.add_argument("--zip", action="store_true", help="pair the lists side by side instead of "
                                                      "every combination")
    p.add_argument("--each", type=_kinds(EACH_KINDS), default=(), metavar="csv,rrd",
                   help="also write each case's DIR/case-<index>.csv and/or .rrd")
    p.add_argument("--plot", action="store_true", help="write DIR/summary.png (matplotlib) and "
                                                       "DIR/paths.rrd (rerun)")
    p.add_argument("--plot-x", metavar="KEY", help="the swept key on the x axis (default: the first)")
    p.add_argument("--plot-by", metavar="KEY", help="the swept key drawn as one line per value "
                                                    "(default: the second, in grid mode)")
    p.add_argument("--backend", choices=BACKENDS, default="local",
                   help="local (default): this machine's cores; ray: a Ray cluster; warp: the cases of "
                        "a vehicle layout as the worlds of one MuJoCo Warp batch (extra warp)")
    p.add_argument("--device", metavar="DEV", help="warp backend: the Warp device, e.g. cpu or cuda:0 "
                                                   "(default: Warp's, the first GPU if there is one)")
    p.add_argument("--jobs", type=_positive, metavar="N",
                   help="parallel cases (default: the cores; with ray and no address, its CPUs)")
    p.add_argument("--workers", choices=LOCAL_WORKERS, default="threads",
                   help="local backend: threads (default, measured faster) or processes")
    p.add_argument("--ray-address", metavar="ADDR", help="the Ray cluster (default: start a "
                                                         "local instance)")
    p.add_argument("--resume", action="store_true", help="skip the cases already in "
                                                         "DIR/summary.csv (matched by scenario)")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress bar, no summary line")
    p.set_defaults(command=main)
    return p


def main(args: argparse.Namespace) -> int:
    """Run the sweep of parsed ``args``; the exit status."""
    from trackforce.cli.console import error as _error
    from trackforce.cli.console import is_tty as _is_tty
    from trackforce.cli.exits import EXIT_BAD_INPUT
    from trackforce.cli.progress import ProgressBar as _ProgressBar
    from trackforce.scenario.spec import ScenarioError

    from .api import run_sweep, sweep_status

    if args.ray_address is not None and args.backend != "ray":
        _error("--ray-address needs --backend ray")
        return EXIT_BAD_INPUT
    if args.device is not None and args.backend != "warp":
        _error("--device needs --backend warp")
        return EXIT_BAD_INPUT
    os.environ.setdefault("RUST_LOG", "off")
    bar = None
    if not args.quiet and _is_tty(sys.stderr):
        bar = _ProgressBar(os.path.basename(args.sweep), sys.stderr)
    try:
        _require_recording(args)
        columns = run_sweep(args.sweep, backend=args.backend, jobs=args.jobs,
                            workers=args.workers, ray_address=args.ray_address,
                            out_dir=args.out_dir, each=args.each, resume=args.resume,
                            plot=args.plot, plot_x=args.plot_x, plot_by=args.plot_by,
                            settings=args.settings, zip_mode=args.zip,
                            progress=None if bar is None else lambda done, total: bar(done / total),
                            device=args.device)
    except ScenarioError as err:
        _error(str(err))
        return EXIT_BAD_INPUT
    finally:
        if bar is not None:
            bar.close()
    status = columns["status"]
    for index, code, message in zip(columns["case"], status, columns["message"]):
        if code != 0:
            print(f"{args.sweep}: case {index}: status {code}: {message}", file=sys.stderr)
    if not args.quiet:
        counts = {code: int((status == code).sum()) for code in (0, 1, 3)}
        print(f"{args.sweep}: {len(status)} cases: {counts[0]} ok, {counts[1]} [expect] failed, "
              f"{counts[3]} stopped; summary in {os.path.join(args.out_dir, 'summary.csv')}")
    return sweep_status(columns)


def _require_recording(args) -> None:
    """rerun for --each rrd and --plot's paths.rrd, checked before any case runs."""
    if "rrd" in args.each or args.plot:
        from trackforce.record import RecordingUnavailable, require
        from trackforce.scenario.spec import ScenarioError
        try:
            require()
        except RecordingUnavailable as err:
            raise ScenarioError(str(err)) from None


def _kinds(allowed):
    def parse(text: str) -> tuple[str, ...]:
        kinds = tuple(k.strip() for k in text.split(",") if k.strip())
        bad = [k for k in kinds if k not in allowed]
        if bad or not kinds:
            raise argparse.ArgumentTypeError(f"choose from {', '.join(allowed)}, got {text!r}")
        return kinds
    return parse


def _positive(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {value}")
    return value
