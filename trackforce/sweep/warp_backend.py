"""The ``warp`` backend: a sweep's cases as the worlds of Warp batches (issue 27).

Cases that share a vehicle layout (``warp.scenarios.layout_key``: the vehicle file and its
overrides, the model options, the time step) run as one batch on the Warp device, each world
its case's terrain, initial state, input and duration; each world's every-step rows feed its
case's metrics, [expect] statistics and per-case files (``run.CaseRun``), as the local backend's
runs do, so the summary is the same to float32 tolerance (MuJoCo Warp is float32). A case's
``wall_time`` is its batch's wall time over the batch's cases.
"""

from __future__ import annotations

import time

from trackforce.scenario.spec import ScenarioError

from .run import STATUS_BAD_INPUT, STATUS_DIVERGED, CaseRun, Task

__all__ = ["require_warp", "run_warp"]


def require_warp() -> None:
    """ScenarioError (exit 2, before any case runs) when the extra ``warp`` is missing."""
    try:
        import trackforce.warp  # noqa: F401
    except ImportError as err:
        raise ScenarioError(f"--backend warp: {err}") from None


def run_warp(tasks: list[Task], on_result, device=None) -> None:
    """Run the tasks as worlds of one batch per vehicle layout on the Warp ``device`` (None:
    Warp's default), calling ``on_result(task, CaseResult)`` as each batch finishes."""
    from trackforce.mj.geometry import vehicle_geometry
    from trackforce.warp import scenarios as wsc

    groups: dict[tuple, list[Task]] = {}
    for task in tasks:
        groups.setdefault(wsc.layout_key(task.case.scenario), []).append(task)
    for group in groups.values():
        start = time.perf_counter()
        cases = [CaseRun(task, own_stats=True) for task in group]
        scenarios = [task.case.scenario for task in group]
        try:
            batch = wsc.build(scenarios, device)
        except ScenarioError as err:
            for task, case in zip(group, cases):
                on_result(task, case.failed(STATUS_BAD_INPUT, " ".join(str(err).split())))
            continue
        geometry = vehicle_geometry(batch.model, batch._base[0])
        for case in cases:
            case.outputs.start(geometry)
        try:
            runs = wsc.run(scenarios, lambda w, names, rows: cases[w].sink(names, rows), batch=batch)
        except BaseException:
            for case in cases:
                case.outputs.discard()
            raise
        wall = (time.perf_counter() - start) / len(group)
        for task, case, run in zip(group, cases, runs):
            result = (case.failed(STATUS_DIVERGED, run.message(batch.dt)) if run.stopped >= 0
                      else case.finished(case.stats, geometry))
            result.row["wall_time"] = wall
            on_result(task, result)
