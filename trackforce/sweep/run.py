"""Running one case of a sweep into one summary row (and, if asked, its own CSV and recording).

``run_case(task)`` is what every backend calls, in a thread, a worker process or a Ray task: it
runs the case's scenario with ``runner.run_scenario`` and returns a ``CaseResult``, never
raising for a case that fails (a diverged run is a row with status 3 and the message).

The run hands its sink every step (its output rate set to the step rate, which changes no
force or state), so the metrics see every step; the case's CSV and recording get the rows the
scenario's own [output] rate picks, the file ``trackforce run --csv`` writes for that case.
"""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from trackforce.scenario.spec import DEFAULT_OUTPUT_RATE, ScenarioError, output_stride

from .cases import Case
from .metrics import METRICS, Metrics

__all__ = ["EACH_KINDS", "STATUS_BAD_INPUT", "STATUS_DIVERGED", "STATUS_EXPECT_FAILED", "STATUS_OK", "CaseResult",
           "CaseRun", "Task", "case_file", "expect_keys", "run_case"]

STATUS_OK, STATUS_EXPECT_FAILED, STATUS_BAD_INPUT, STATUS_DIVERGED = 0, 1, 2, 3
"""A case's status, as ``trackforce run`` of its scenario would exit (SCENARIO.md)."""
EACH_KINDS = ("csv", "rrd")
"""``--each`` outputs: ``D/case-<index>.csv`` and ``D/case-<index>.rrd``."""
PATH_RATE = 10.0
"""Hz: rows per simulated second kept of each case for ``paths.rrd``."""


@dataclass(frozen=True)
class Task:
    """What a backend hands ``run_case``: the case, its time step [s] (known from validation),
    the folder and kinds of per-case outputs, and whether to keep the rows for ``paths.rrd``."""

    case: Case
    timestep: float
    out_dir: Path | None = None
    each: tuple[str, ...] = ()
    keep_path: bool = False


@dataclass
class CaseResult:
    """One case's summary row (column -> value; NaN for what does not exist) and, when asked,
    its rows at PATH_RATE (column -> array) and drawing geometry for ``paths.rrd``. The row's
    ``wall_time`` [s] is the whole case: building, compiling and stepping."""

    row: dict
    path: dict | None = None
    geometry: object = None


def case_file(out_dir: Path, index: int, kind: str) -> Path:
    """``D/case-<index>.<kind>``."""
    return Path(out_dir) / f"case-{index}.{kind}"


def expect_keys(case: Case) -> list[str]:
    """The summary columns of a case's [expect] checks: ``expect.final.x``, ``expect.max.beta``."""
    e = case.scenario.expect
    return [f"expect.{kind}.{col}" for kind in ("final", "max", "min") for col in getattr(e, kind)]


def run_case(task: Task) -> CaseResult:
    """Run one case; its row has status 0 (finished, every [expect] held), 1 (an [expect]
    failed), 3 (the run diverged or rolled over) or 2 (bad input found while building)."""
    from trackforce.scenario import runner

    scn = task.case.scenario
    every_step = dataclasses.replace(scn, output=dataclasses.replace(scn.output, rate=1.0 / task.timestep))
    case = CaseRun(task)
    try:
        result = runner.run_scenario(every_step, sink=case.sink, keep=False, start=case.outputs.start)
    except (runner.DivergedError, ScenarioError) as err:
        status = STATUS_DIVERGED if isinstance(err, runner.DivergedError) else STATUS_BAD_INPUT
        return case.failed(status, _one_line(str(err), scn))
    except BaseException:
        case.outputs.discard()
        raise
    return case.finished(result.stats, result.geometry)


class CaseRun:
    """One case on its way to its summary row: its metrics and per-case files, fed every step's
    rows (``sink``), and with ``own_stats`` its [expect] statistics too (a backend whose runs do
    not gather them, ``warp_backend``); ``finished`` or ``failed`` makes the row."""

    def __init__(self, task: Task, own_stats: bool = False):
        from trackforce.scenario.expect import ColumnStats

        scn, dt = task.case.scenario, task.timestep
        self.task = task
        steps = max(1, int(round(scn.duration / dt)))
        stride = output_stride(DEFAULT_OUTPUT_RATE if scn.output.rate is None else scn.output.rate, dt)
        self.metrics = Metrics(scn.duration, steps)
        self.outputs = _CaseOutputs(task, stride, steps)
        self.stats = ColumnStats() if own_stats else None
        self.row = {name: math.nan for name in METRICS}
        self.row.update({k: math.nan for k in expect_keys(task.case)})
        self.start = time.perf_counter()

    def sink(self, names, rows) -> None:
        self.metrics.add(names, rows)
        self.outputs.write(names, rows)
        if self.stats is not None:
            self.stats.update(names, rows)

    def failed(self, status: int, message: str) -> CaseResult:
        """The row of a case that stopped (status 3) or could not be built (2)."""
        self.outputs.discard()
        self.row.update(status=status, message=message, wall_time=time.perf_counter() - self.start)
        return CaseResult(row=self.row)

    def finished(self, stats, geometry) -> CaseResult:
        """The row of a case that ran to its end, from its [expect] statistics ``stats``."""
        from trackforce.scenario.expect import evaluate

        self.outputs.close()
        self.row.update(self.metrics.summary(stats))
        failures = evaluate(self.task.case.scenario.expect, stats)
        failed = {f.split(":", 1)[0] for f in failures}
        self.row.update({k: float(k not in failed) for k in expect_keys(self.task.case)})
        self.row.update(status=STATUS_EXPECT_FAILED if failures else STATUS_OK, message="; ".join(failures),
                        wall_time=time.perf_counter() - self.start)
        return CaseResult(row=self.row, path=self.outputs.path_columns(), geometry=geometry)


def _one_line(text: str, scn) -> str:
    """A run's error on one line, without the scenario file's name (the row says which case)."""
    prefix = f"{scn.path or scn.name}: "
    text = text.removeprefix(prefix)
    return " ".join(text.split())


class _CaseOutputs:
    """The per-case files (``--each``) and rows for ``paths.rrd``, fed every step and keeping
    the rows the scenario's output rate picks (every ``stride``-th step and the last)."""

    def __init__(self, task: Task, stride: int, steps: int):
        self.task, self.stride, self.steps = task, stride, steps
        self.path_stride = max(stride, output_stride(PATH_RATE, task.timestep))
        self.streams: list = []
        self.kept: list[np.ndarray] = []
        self.names: list[str] | None = None
        self.done = 0

    def start(self, geometry) -> None:
        task = self.task
        if "csv" in task.each:
            from trackforce.scenario.csvout import CsvStream
            self.streams.append(CsvStream(case_file(task.out_dir, task.case.index, "csv")))
        if "rrd" in task.each:
            from trackforce.record.rerun_log import ColumnStream
            self.streams.append(ColumnStream(case_file(task.out_dir, task.case.index, "rrd"),
                                             geometry, name=f"case-{task.case.index}"))

    def write(self, names, rows) -> None:
        step = self.done + np.arange(len(rows))
        self.done += len(rows)
        last = step == self.steps
        out = rows[(step % self.stride == 0) | last]
        if len(out):
            for stream in self.streams:
                stream.write(out, names)
        if self.task.keep_path:
            self.names = list(names)
            self.kept.append(rows[(step % self.path_stride == 0) | last].copy())

    def path_columns(self) -> dict | None:
        if not self.task.keep_path or self.names is None:
            return None
        rows = np.concatenate(self.kept)
        return {n: rows[:, j].copy() for j, n in enumerate(self.names)}

    def close(self) -> None:
        for stream in self.streams:
            stream.close()

    def discard(self) -> None:
        for stream in self.streams:
            stream.discard()
