"""The output files of ``trackforce run``: planned from the options, written, then committed.

Each output is an :class:`Output` over a ``trackforce.outfile.OutputFile``: written under a
temporary name beside its target and renamed only when every run has finished (``commit``), or
removed (``discard``), so an error leaves no output file behind; FIFOs, devices and ``-``
(standard output) are written directly. :func:`plan_outputs` turns ``--csv``, ``--rrd`` and
``--out-dir`` into the outputs of each scenario, refusing bad combinations before any run.
"""

from __future__ import annotations

import argparse
import contextlib
from pathlib import Path

from trackforce.cli.exits import BadInput, WriteError
from trackforce.outfile import STDOUT, OutputFile

__all__ = ["Output", "check_not_inputs", "make_folders", "opened", "plan_outputs", "remove_made"]


class Output:
    """One output of one scenario: its kind ("csv", "rrd"), the option that named it, the file
    (``trackforce.outfile.OutputFile``) and, during the run, the stream writing it."""

    def __init__(self, kind: str, option: str, path):
        self.kind, self.option = kind, option
        try:
            self.file = OutputFile(path)
        except OSError as err:
            raise BadInput(f"{option} {path}: {err.strerror or err}") from None
        self.name = self.file.name
        self.stream = None

    def write(self, names, rows) -> None:
        try:
            self.stream.write(rows, names)
        except OSError as err:
            raise WriteError(self.name, err) from None

    def finish(self) -> None:
        """Complete the written file (still under its temporary name)."""
        if self.stream is not None:
            try:
                self.stream.close()
            except OSError as err:
                raise WriteError(self.name, err) from None

    def commit(self) -> None:
        try:
            self.file.commit()
        except OSError as err:
            raise WriteError(self.name, err) from None

    def discard(self) -> None:
        if self.stream is not None:
            with contextlib.suppress(Exception):
                self.stream.discard()
        self.file.discard()


def plan_outputs(args: argparse.Namespace) -> list[list[Output]]:
    """The output files of each scenario, their folders checked (exit 2 before any run)."""
    files = args.scenarios
    rrd_name = args.rrd if isinstance(args.rrd, str) else None
    want_rrd = args.rrd is not None
    if args.log_rate is not None and not want_rrd:
        raise BadInput("--log-rate sets the recording's rate: give --rrd too")
    for option, value in (("--csv", args.csv), ("--rrd", rrd_name)):
        if value is not None and value.lower().endswith(".toml"):
            raise BadInput(f"{option} {value}: refusing to write over a scenario file "
                            f"(to record, put {option} after the scenarios or name an output file)")

    if args.out_dir is not None:
        if args.csv is not None:
            raise BadInput("--csv and --out-dir do not go together: --out-dir writes "
                            "DIR/<name>.csv for every scenario")
        if rrd_name is not None:
            raise BadInput("--rrd takes no file name with --out-dir: it writes DIR/<name>.rrd")
        folder = Path(args.out_dir)
        if folder.exists() and not folder.is_dir():
            raise BadInput(f"--out-dir {args.out_dir}: not a folder")
        targets = []
        seen: dict[str, str] = {}
        for file in files:
            stem = Path(file).stem
            outs = [Output("csv", "--out-dir", folder / f"{stem}.csv")]
            if want_rrd:
                outs.append(Output("rrd", "--out-dir", folder / f"{stem}.rrd"))
            for out in outs:
                if out.name in seen:
                    raise BadInput(f"{seen[out.name]} and {file} would both write {out.name}")
                seen[out.name] = file
            targets.append(outs)
        return targets

    if len(files) > 1 and (args.csv is not None or want_rrd):
        raise BadInput("several scenarios write their outputs with --out-dir DIR "
                        "(--csv and --rrd name the files of one scenario)")
    if want_rrd and rrd_name is None:
        raise BadInput("--rrd needs a file name (or --out-dir DIR)")
    outs = []
    for option, kind, name in (("--csv", "csv", args.csv), ("--rrd", "rrd", rrd_name)):
        if name is None:
            continue
        if name != STDOUT and Path(name).is_dir():
            raise BadInput(f"{option} {name}: is a folder")
        for folder in Path(name).parents:       # made when missing (make_folders), if it can be
            if folder.exists():
                if not folder.is_dir():
                    raise BadInput(f"{option} {name}: '{folder}' is not a folder")
                break
        outs.append(Output(kind, option, name))
    same = len(outs) == 2 and outs[0].file.target == outs[1].file.target
    if same and (outs[0].file.to_stdout or not outs[0].file.direct):   # two writers of one file
        raise BadInput(f"--csv and --rrd name the same file: {args.csv}")
    return [outs] + [[] for _ in files[1:]]


def make_folders(args: argparse.Namespace, targets: list[list[Output]]) -> list[Path]:
    """--out-dir's folder and the folders of --csv and --rrd files, made as ``mkdir -p`` makes
    them; the folders made, outermost first (``remove_made`` takes them away after a failure)."""
    wanted = [("--out-dir", Path(args.out_dir))] if args.out_dir is not None else []
    wanted += [(out.option, Path(out.name).parent) for outs in targets for out in outs
               if not out.file.to_stdout and out.option != "--out-dir"]
    made: list[Path] = []
    for option, folder in wanted:
        new = [p for p in reversed([folder, *folder.parents]) if not p.exists()]
        try:
            folder.mkdir(parents=True, exist_ok=True)
        except OSError as err:
            remove_made(made)
            raise BadInput(f"{option} {folder}: cannot create the folder: {err.strerror or err}") from None
        made += new
    return made


def remove_made(made: list[Path]) -> None:
    """Remove the folders ``make_folders`` made, innermost first, those that are still empty."""
    for folder in reversed(made):
        with contextlib.suppress(OSError):
            folder.rmdir()


def check_not_inputs(scenarios, targets) -> None:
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
                raise BadInput(f"refusing to write the {out.kind} output over the input {name}")


def opened(out: Output, make):
    """``make()``, an output's stream, with an OSError as the output's write error."""
    try:
        return make()
    except OSError as err:
        raise WriteError(out.name, err) from None
