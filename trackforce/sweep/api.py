"""``trackforce.sweep(...)``: expand a sweep, validate every case, run them, write the summary.

The steps, each in its own module: ``cases`` (the [sweep] table, ``--set``, expansion and
validation), the model-dependent checks below (the time step and the [expect] columns, once
per vehicle layout), ``backends`` (where the cases run), ``run`` (one case), ``metrics``,
``table`` (summary.csv / .parquet), ``plot`` (summary.png) and ``paths`` (paths.rrd).
"""

from __future__ import annotations

import copy
import json
import os
import time
from collections.abc import Callable, Mapping
from pathlib import Path

from trackforce.scenario.spec import ScenarioError

from . import table
from .backends import BACKENDS, LOCAL_WORKERS, run_local, run_ray
from .cases import Case, Sweep, case_error, expand, read_sweep_file, sweep_of
from .run import EACH_KINDS, STATUS_OK, CaseResult, Task

__all__ = ["SUMMARY_EVERY", "load_cases", "run_sweep", "sweep_status"]

SUMMARY_EVERY = 5.0
"""s: while a sweep runs, ``summary.csv`` is rewritten at most this often, so that an
interrupted sweep resumes (``--resume``) from the cases already done."""


def load_cases(source, grid: Mapping | None = None, *, settings: list[str] = (),
               zip_mode: bool = False) -> tuple[Sweep, list[Case], list[float]]:
    """The sweep of ``source`` (a sweep file's path, or its tables as ``tomllib`` returns
    them) with ``grid`` (key -> values) and ``settings`` (``--set`` texts) added, every case
    validated, and each case's time step [s]. Raises ScenarioError (exit 2) for the first bad
    case, naming the file, the case and the key."""
    if isinstance(source, Mapping):
        base = copy.deepcopy(dict(source))
        table_, path = base.pop("sweep", None), None
    else:
        path = os.fspath(source)
        base, table_ = read_sweep_file(path)
    merged = dict(table_ or {})
    for key, values in (grid or {}).items():
        merged[key] = list(values)
    sweep = sweep_of(merged, settings, zip_mode, file=path)
    cases = expand(base, sweep, path)
    return sweep, cases, _checked_timesteps(cases)


def _checked_timesteps(cases: list[Case]) -> list[float]:
    """Each case's time step, after the checks that need its vehicle model (the run length at
    that step, the [expect] columns): the model is built once per vehicle layout (model file,
    wheels, drivetrain, cells, [run] timestep), not once per case."""
    from trackforce.scenario import runner
    from trackforce.scenario.load import check_expect_columns, check_timestep


    built: dict[str, tuple[float, list[str]]] = {}
    steps = []
    for case in cases:
        vehicle = case.data.get("vehicle", {})
        layout = json.dumps([{k: v for k, v in vehicle.items()
                              if k in ("model", "drivetrain", "cells", "right", "left")},
                             case.data.get("run", {}).get("timestep")], sort_keys=True, default=str)
        try:
            if layout not in built:
                prepared = runner.prepare(case.scenario)
                built[layout] = (float(prepared.model.opt.timestep), prepared.columns)
            dt, columns = built[layout]
            check_timestep(case.scenario, dt)
            check_expect_columns(case.scenario, columns)
        except ScenarioError as err:
            raise case_error(err, case.index, case.values, case.scenario.path) from None
        steps.append(dt)
    return steps


def run_sweep(source, grid: Mapping | None = None, *, backend: str = "local",
              jobs: int | None = None, workers: str = "threads", ray_address: str | None = None,
              out_dir: str | os.PathLike | None = None, each=(), resume: bool = False,
              plot: bool = False, plot_x: str | None = None, plot_by: str | None = None,
              settings: list[str] = (), zip_mode: bool = False, table_format: str = "numpy",
              progress: Callable[[int, int], None] | None = None, device: str | None = None):
    """Run a parameter sweep and return its summary (``table``: one row per case).

    Args:
      source: a sweep file (a scenario file with a ``[sweep]`` table), or its tables as a dict.
      grid: more swept keys, ``{"terrain.friction": [0.3, 0.5]}`` (replacing the file's list
        of the same key); combined as the file's ``mode`` says, or side by side if ``zip_mode``.
      backend: "local" (``jobs`` threads, or processes with ``workers="processes"``), "ray"
        (the cluster at ``ray_address``, or a local Ray instance of ``jobs`` CPUs) or "warp"
        (the cases of a vehicle layout as the worlds of one MuJoCo Warp batch on ``device``, a
        Warp device name; None: Warp's default; the extra ``warp``).
      out_dir: where ``summary.csv`` (and ``summary.parquet`` with pyarrow) go; with ``each``
        ("csv", "rrd") also ``case-<index>.csv/.rrd``; with ``plot`` ``summary.png`` (axes
        ``plot_x``, ``plot_by``) and ``paths.rrd``. None: nothing is written.
      resume: skip the cases already in ``out_dir/summary.csv`` (matched by scenario hash).
      table_format: "numpy" (dict of numpy arrays) or "arrow" (a pyarrow Table).
      progress: ``progress(done, total)`` after each case.

    Raises ScenarioError (bad input, exit 2) before any case runs; a case that fails is a row
    with its status (``sweep_status`` gives the sweep's exit status).
    """
    each = tuple(each)
    _check_options(backend, workers, each, out_dir, resume, plot, table_format)
    if backend == "warp":
        from .warp_backend import require_warp
        require_warp()
    sweep, cases, steps = load_cases(source, grid, settings=settings, zip_mode=zip_mode)
    folder = None if out_dir is None else Path(out_dir)
    if plot:
        from .plot import check_axes
        check_axes(sweep, plot_x, plot_by)
    done = _resumed(folder, cases) if resume else {}
    if folder is not None:
        try:
            folder.mkdir(parents=True, exist_ok=True)
        except OSError as err:
            raise ScenarioError(f"out_dir {folder}: cannot create the folder: "
                                f"{err.strerror or err}") from None
    names = table.column_names(cases)
    rows = {c.index: table.full_row(c, done[c.hash]) for c in cases if c.hash in done}
    paths: dict[int, CaseResult] = {}
    tasks = [Task(case=c, timestep=dt, out_dir=folder, each=each, keep_path=plot)
             for c, dt in zip(cases, steps) if c.hash not in done]
    by_index = {c.index: c for c in cases}
    last_write = [time.monotonic()]

    def on_result(task: Task, result: CaseResult) -> None:
        rows[task.case.index] = table.full_row(task.case, result.row)
        if result.path is not None:
            paths[task.case.index] = result
        if progress is not None:
            progress(len(rows), len(cases))
        if folder is not None and time.monotonic() - last_write[0] > SUMMARY_EVERY:
            table.write_csv(table.columns_of(names, list(rows.values())), folder / "summary.csv")
            last_write[0] = time.monotonic()

    if progress is not None and rows:
        progress(len(rows), len(cases))
    if backend == "ray":
        run_ray(tasks, on_result, ray_address, jobs)
    elif backend == "warp":
        from .warp_backend import run_warp
        run_warp(tasks, on_result, device)
    else:
        run_local(tasks, on_result, jobs, workers)
    columns = table.columns_of(names, list(rows.values()))
    if folder is not None:
        table.write_csv(columns, folder / "summary.csv")
        table.write_parquet(columns, folder / "summary.parquet")
        if plot:
            from .paths import write_paths
            from .plot import write_plots
            write_plots(columns, sweep, cases, folder, plot_x, plot_by)
            write_paths({i: paths[i] for i in sorted(paths)}, by_index, folder / "paths.rrd")
    return table.to_arrow(columns) if table_format == "arrow" else columns


def sweep_status(columns) -> int:
    """The sweep's exit status: 0 every case finished and every [expect] held; 1 a case failed
    an [expect] or stopped (status 1 or 3); 2 a case could not be built."""
    status = [int(s) for s in (columns["status"].to_pylist() if hasattr(columns["status"], "to_pylist")
                               else columns["status"])]
    if 2 in status:
        return 2
    return STATUS_OK if all(s == STATUS_OK for s in status) else 1


def _check_options(backend, workers, each, out_dir, resume, plot, table_format) -> None:
    if backend not in BACKENDS:
        raise ScenarioError(f"backend must be one of {', '.join(BACKENDS)}, got {backend!r}")
    if workers not in LOCAL_WORKERS:
        raise ScenarioError(f"workers must be one of {', '.join(LOCAL_WORKERS)}, got {workers!r}")
    bad = [k for k in each if k not in EACH_KINDS]
    if bad:
        raise ScenarioError(f"each: unknown output {bad[0]!r}; choose from {', '.join(EACH_KINDS)}")
    if out_dir is None and (each or resume or plot):
        raise ScenarioError("each, resume and plot write into out_dir: give out_dir too")
    if table_format not in ("numpy", "arrow"):
        raise ScenarioError(f"table_format must be 'numpy' or 'arrow', got {table_format!r}")
    if out_dir is not None and Path(out_dir).exists() and not Path(out_dir).is_dir():
        raise ScenarioError(f"out_dir {out_dir}: not a folder")


def _resumed(folder: Path, cases: list[Case]) -> dict[str, dict]:
    """The rows of cases already in ``folder/summary.csv``, by scenario hash."""
    try:
        done = table.read_done(folder / "summary.csv")
    except (OSError, ValueError, KeyError) as err:
        raise ScenarioError(f"--resume: cannot read {folder / 'summary.csv'}: {err}") from None
    hashes = {c.hash for c in cases}
    return {h: row for h, row in done.items() if h in hashes}
