"""Runs of a scenario with some keys set: the fit's residual evaluations.

The scenario is kept as its TOML table (what ``tomllib`` reads); each run sets the free keys in
a copy and validates it with ``parse_scenario``, so a fitted value is checked exactly as a typed
one. Runs go through ``runner.run_scenario``, the fastest run path (no output files), with a
row every step, so the comparison interpolates the run itself. Several runs (the columns of a
finite-difference Jacobian) go in parallel on threads (``runner.run_many``) or processes.
"""

from __future__ import annotations

import copy
import os
from concurrent.futures import ProcessPoolExecutor
from multiprocessing import get_context

import numpy as np

from ..scenario.load import parse_scenario
from ..scenario.runner import DivergedError, run_many, run_scenario
from ..scenario.spec import ScenarioError
from .errors import FitError

POOLS = ("threads", "processes")


def with_values(data: dict, values: dict[str, float]) -> dict:
    """A copy of the scenario table with each dotted key set (tables created as needed)."""
    out = copy.deepcopy(data)
    for key, value in values.items():
        *tables, name = key.split(".")
        tbl = out
        for t in tables:
            tbl = tbl.setdefault(t, {})
            if not isinstance(tbl, dict):
                raise FitError(f"--free: {key}: {t} is not a table in the scenario")
        tbl[name] = value
    return out


def _columns(data: dict, path, names: tuple[str, ...]) -> dict[str, np.ndarray]:
    """One run: ``t`` and the columns ``names`` (a process pool's task: plain data in and out)."""
    result = run_scenario(parse_scenario(data, path))
    return {k: result.columns[k] for k in ("t", *names)}


class Simulator:
    """Runs the scenario ``data`` (read from ``path``) with free keys set, counting the runs.

    ``fixed`` keys are set in every run (the frozen ``model.slip_speed_eps``, the output rate);
    ``pool`` is "threads" or "processes", ``workers`` their number (default: the cores).
    """

    def __init__(self, data: dict, path, names, fixed: dict, pool: str = "threads",
                 workers: int | None = None):
        if pool not in POOLS:
            raise FitError(f"pool: {pool!r} is not one of {', '.join(POOLS)}")
        self.data = with_values(data, fixed)
        self.path = path
        self.names = tuple(names)
        self.pool = pool
        self.workers = max(1, workers or os.cpu_count() or 1)
        self.runs = 0
        self._processes = None

    def run(self, values: dict[str, float]) -> dict[str, np.ndarray]:
        """The columns of one run with ``values`` set."""
        return self.run_all([values])[0]

    def run_all(self, value_sets: list[dict[str, float]]) -> list[dict[str, np.ndarray]]:
        """The columns of several runs, in parallel. FitError names the values of a run that
        the loader refuses or that diverges."""
        tables = [with_values(self.data, v) for v in value_sets]
        self.runs += len(tables)
        if self.pool == "processes" and len(tables) > 1:
            return self._in_processes(tables, value_sets)
        scenarios = [self._scenario(t, v) for t, v in zip(tables, value_sets)]
        results = run_many(scenarios, self.workers) if len(scenarios) > 1 else [_one(scenarios[0])]
        out = []
        for res, values in zip(results, value_sets):
            if isinstance(res, Exception):
                raise _failed(values, res)
            out.append({k: res.columns[k] for k in ("t", *self.names)})
        return out

    def _scenario(self, table: dict, values: dict):
        try:
            return parse_scenario(table, self.path)
        except ScenarioError as err:
            raise _failed(values, err) from None

    def _in_processes(self, tables, value_sets):
        if self._processes is None:
            # spawn, not fork: MuJoCo and numba hold threads and locks a fork would copy
            self._processes = ProcessPoolExecutor(self.workers, mp_context=get_context("spawn"))
        futures = [self._processes.submit(_columns, t, self.path, self.names) for t in tables]
        out = []
        for f, values in zip(futures, value_sets):
            try:
                out.append(f.result())
            except (ScenarioError, DivergedError) as err:
                raise _failed(values, err) from None
        return out

    def close(self) -> None:
        if self._processes is not None:
            self._processes.shutdown(wait=True, cancel_futures=True)
            self._processes = None


def _one(scn):
    try:
        return run_scenario(scn)
    except (ScenarioError, DivergedError) as err:
        return err


def _failed(values: dict, err: Exception) -> FitError:
    shown = ", ".join(f"{k} = {v:.6g}" for k, v in values.items())
    return FitError(f"the run with {shown or 'the starting values'} failed: {err}\n"
                    f"narrow the bounds of --free (key=low:high) to values the vehicle can run at")
