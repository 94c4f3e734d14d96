"""Running a scenario: build the model (``build``), step, collect the outputs.

The vehicle gets the engine plugin with the scenario's model options, and the run steps with
MuJoCo's own loop (``mj.stepping.Stepping``: ``mujoco.rollout``), a chunk of rows at a time;
``stop_reason`` says why a run stopped early.
"""

from __future__ import annotations

import math
import threading
import time as _time
from dataclasses import dataclass, field

import numpy as np

from ..mj import mujoco_warnings, plugin
from ..mj.plugin.report import uneven_contact_text
from ..mj.geometry import Geometry, vehicle_geometry
from ..mj.stepping import PluginInactive, Stepping
from ..physics.params import Vehicle
from .build import Prepared, build_spec, prepare, track_speeds
from .expect import ColumnStats
from .spec import DEFAULT_OUTPUT_RATE, Scenario, ScenarioError, output_stride
from .stop_reason import stop_reason

__all__ = ["CHUNK_ROWS", "DivergedError", "Prepared", "RunResult", "Stopped", "build_spec", "prepare", "run",
           "run_many", "run_scenario"]

CHUNK_ROWS = 4096
"""Steps per compiled chunk: the run checks for a stop request, reports progress and hands
rows to its sink between chunks."""
COMPILE_NOTICE_DELAY = 1.0
"""s: ``notice`` is called when preparing a run (building the model, loading or compiling the
kernels) takes longer than this, i.e. when numba compiles (a cached load takes a fraction)."""


class DivergedError(RuntimeError):
    """The run stopped early (exit status 3): the state or the forces went non-finite or left
    physically meaningful ranges, MuJoCo raised a warning, or the vehicle rolled over (a track
    unloaded for ``physics.step.ROLLOVER_TIME``, MODEL.md section 8). The message says when, what and the likely cause."""


class Stopped(Exception):
    """The run was asked to stop (``stop`` was set) before it finished."""


@dataclass
class RunResult:
    """A finished run: ``columns`` maps SCENARIO.md column names to arrays, one entry per row
    (empty when the run was not kept); ``stats`` holds each column's last value, max and min."""

    scenario: Scenario
    columns: dict[str, np.ndarray]
    wall_time: float
    vehicle: Vehicle
    geometry: Geometry
    timestep: float
    steps: int
    stats: ColumnStats = field(default_factory=ColumnStats)
    info: dict = field(default_factory=dict)
    """What the run chose and met: ``v_eps`` [m/s] (MODEL.md section 2), ``uneven`` (a planar
    hull's first contact with a slope or a step, in words: ``plugin.report.uneven_contact_text``;
    "" if none)."""
    row_rate: float = math.nan
    """Hz: output rows per simulated second (``spec.effective_rate``)."""
    compile_time: float = 0.0
    """s: building the model and loading or compiling the kernels, not in ``wall_time``."""


def run_scenario(scn: Scenario, progress=None, sink=None, keep: bool = True, *, stop=None,
                 start=None, notice=None) -> RunResult:
    """Run a scenario headless.

    Every step goes into ``RunResult.stats`` (what [expect] checks); the output rows, every
    ``output_stride``-th step and the last, go to ``sink`` and ``columns``. The vehicle's engine
    plugin applies the track forces inside MuJoCo's own steps (``mj.stepping``: ``mujoco.rollout``
    a chunk of steps at a time, the rows from the plugin's sensor).

    Args:
      progress: ``progress(fraction)``, called about every 0.1 s of wall time.
      sink: ``sink(names, rows)``, called with each chunk of output rows (2-D array, columns in
        ``names`` order) as the run produces it, e.g. a ``CsvStream``; memory then stays flat.
      keep: keep every output row in ``RunResult.columns`` (False: only ``RunResult.stats``).
      stop: a ``threading.Event``; once set, the run raises ``Stopped`` at its next chunk.
      start: ``start(geometry)``, called once the model is built, before the first row (a
        recording streamed from the sink draws the vehicle with it).
      notice: ``notice()``, called once (from a timer thread) if building the model and loading
        the kernels takes more than ``COMPILE_NOTICE_DELAY``: numba is compiling them.

    Raises ScenarioError (bad input found while building), DivergedError (exit status 3: the
    run diverged, MuJoCo warned, or the vehicle rolled over) or Stopped; no sink is called with
    the rows of a stopped chunk. ``wall_time`` counts the stepping only; building and compiling
    is ``compile_time``.
    MuJoCo's own warnings are recorded (``mj.mujoco_warnings``), not printed: no
    ``MUJOCO_LOG.TXT`` is left in the working folder, and a warning during the run stops it
    with ``DivergedError`` naming it.
    """
    with mujoco_warnings.recording():
        return _run_scenario(scn, progress, sink, keep, stop, start, notice)


def _run_scenario(scn, progress, sink, keep, stop, start, notice) -> RunResult:
    prep0 = _time.perf_counter()
    timer = None
    if notice is not None:
        timer = threading.Timer(COMPILE_NOTICE_DELAY, notice)
        timer.daemon = True
        timer.start()
    try:
        model, data, decl, names = prepare(scn)
        prof = track_speeds(scn, scn.input, decl.vehicle.sprocket_radius)
        stepping = Stepping(model, data, decl.prefix, prof, CHUNK_ROWS)
    finally:
        if timer is not None:
            timer.cancel()
    compile_time = _time.perf_counter() - prep0
    geometry = vehicle_geometry(model, decl)
    if start is not None:
        start(geometry)
    dt = float(model.opt.timestep)
    n_steps = max(1, int(round(scn.duration / dt)))
    stride = output_stride(DEFAULT_OUTPUT_RATE if scn.output.rate is None else scn.output.rate, dt)
    kept = []
    t_col = names.index("t")
    stats = ColumnStats()
    wall0 = _time.perf_counter()
    last_report = wall0
    n = 0
    while n <= n_steps:
        if stop is not None and stop.is_set():
            raise Stopped(f"{scn.path or scn.name}: stopped at t = {n * dt:.6g} s")
        try:
            if n < n_steps:
                block, bad = stepping.advance(min(CHUNK_ROWS, n_steps - n))
            else:
                block, bad = stepping.final_row()      # the last row: the state after the last step
        except PluginInactive as e:                    # e.g. the model's <option><flag> skip its stage
            raise ScenarioError(str(e), file=scn.path, key="vehicle.model") from None
        if bad >= 0:
            raise DivergedError(f"{scn.path or scn.name}: stopped at t = {(n + bad) * dt:.6g} s (step {n + bad}): "
                                + stop_reason(stepping, data, names, block, bad))
        rows = len(block)
        step = np.arange(n, n + rows)
        block[:, t_col] = step * dt           # t_n = n dt exactly (data.time adds dt step by step)
        stats.update(names, block)
        out = block[(step % stride == 0) | (step == n_steps)]
        if sink is not None and len(out):
            sink(names, out)
        if keep:
            kept.append(out.copy())
        n += rows
        now = _time.perf_counter()
        if progress is not None and now - last_report > 0.1:
            progress(min(1.0, n / (n_steps + 1)))
            last_report = now
    wall = _time.perf_counter() - wall0
    if progress is not None:
        progress(1.0)
    columns = {}
    if keep:
        out = np.concatenate(kept) if kept else np.empty((0, len(names)))
        columns = {name: out[:, k].copy() for k, name in enumerate(names)}
    return RunResult(scenario=scn, columns=columns, wall_time=wall, vehicle=decl.vehicle,
                     geometry=geometry, timestep=dt, steps=n_steps, stats=stats,
                     info={"v_eps": plugin.slip_speed_eps(model, decl.prefix),
                           "uneven": uneven_contact_text(model, data, decl.prefix)}, row_rate=1.0 / (stride * dt),
                     compile_time=compile_time)


def run_many(scenarios, threads: int | None = None, sinks=None, keeps=None, *, starts=None,
             notice=None) -> list:
    """Run independent scenarios in parallel, one MjData each, on ``threads`` threads (default:
    the machine's cores). The compiled loop releases the GIL, so the runs use every core; each
    result equals the one-by-one run exactly. Returns, in order, a RunResult or the exception
    (ScenarioError, DivergedError) that scenario raised. ``sinks``/``keeps``/``starts``: per
    scenario, as ``run_scenario``'s ``sink``/``keep``/``start``; ``notice`` as there.

    The calling thread waits interruptibly: on KeyboardInterrupt (or any exception raised in it
    by a signal handler) every run stops at its next chunk, and the exception is re-raised once
    the workers have returned (within one chunk's time).
    """
    import os
    from concurrent.futures import FIRST_EXCEPTION, ThreadPoolExecutor, wait

    scenarios = list(scenarios)
    threads = max(1, min(len(scenarios), threads or os.cpu_count() or 1))
    sinks = [None] * len(scenarios) if sinks is None else list(sinks)
    keeps = [True] * len(scenarios) if keeps is None else list(keeps)
    starts = [None] * len(scenarios) if starts is None else list(starts)
    stop = threading.Event()

    def one(k):
        try:
            return run_scenario(scenarios[k], sink=sinks[k], keep=keeps[k], stop=stop,
                                start=starts[k], notice=notice)
        except (ScenarioError, DivergedError) as e:
            return e

    pool = ThreadPoolExecutor(max_workers=threads)
    futures = []
    try:
        futures = [pool.submit(one, k) for k in range(len(scenarios))]
        pending = set(futures)
        while pending:   # short waits, so that a signal handler runs in this thread promptly
            done, pending = wait(pending, timeout=0.1, return_when=FIRST_EXCEPTION)
            for f in done:
                if f.exception() is not None:
                    raise f.exception()
        return [f.result() for f in futures]
    finally:
        stop.set()   # after an exception, the runs still going stop at their next chunk
        pool.shutdown(wait=True, cancel_futures=True)


def run(scenario, progress=None) -> dict[str, np.ndarray]:
    """Run a scenario (a path to a TOML file, or a ``Scenario``) and return its output columns."""
    if not isinstance(scenario, Scenario):
        from .load import load_scenario
        scenario = load_scenario(scenario)
    return run_scenario(scenario, progress).columns
