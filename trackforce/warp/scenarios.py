"""Scenario files (SCENARIO.md) as the worlds of one Warp batch: ``trackforce sweep --backend
warp`` and the tests that hold the batch to the engine plugin's runs.

The scenarios must share a vehicle layout: one compiled model (``scenario.build``'s key: the
vehicle file and its overrides, the model options, the time step), the same as a sweep's cases
that differ in their terrain, initial state, input profile, duration or expectations. Each world
then gets its scenario's terrain (``Batch.set_parameters``), initial state (``set_state``, as
``scenario.build.prepare`` sets it) and input profile (``set_profile``: the profile in the
actuators' units at the world's float64 clock, as the plugin path fills ``ctrl``), and every
world steps until the longest scenario is done. A world's rows are those of its own steps 0 ... n
(row n: the state after its last step, as ``run_scenario``'s final row), cut at the first row
whose status is not 0 (a rollover or a divergence stops a run, exit status 3).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from ..mj import plugin
from ..physics.params import Terrain
from ..scenario.build import _model_key, _vehicle_prefixes, build_spec, track_speeds
from ..scenario.spec import Scenario, ScenarioError, TerrainSpec
from .batch import Batch

CHUNK_STEPS = 1000
"""Steps per recorded chunk (the device buffer holds chunk x worlds rows)."""


@dataclass
class WorldRun:
    """What became of one world's scenario: its steps, and the step at which it stopped (-1: it
    finished) with the reason ("rollover" or "diverged")."""

    steps: int
    stopped: int = -1
    reason: str = ""

    def message(self, dt: float) -> str:
        """The run's stop as ``run_scenario``'s DivergedError starts it."""
        what = ("the vehicle rolled over (a track carried no load for 0.1 s, MODEL.md section 8)"
                if self.reason == "rollover" else "the state or the forces diverged")
        return f"stopped at t = {self.stopped * dt:.6g} s (step {self.stopped}): {what} (Warp batch)"


def layout_key(scn: Scenario) -> tuple:
    """What the scenario's compiled model depends on (``scenario.build``): scenarios with the
    same key can be worlds of one batch."""
    return _model_key(scn)


def build(scenarios: list[Scenario], device=None) -> Batch:
    """One batch with a world per scenario, each at its initial state with its terrain and input."""
    from ..scenario.load import check_timestep

    if not scenarios:
        raise ValueError("warp.scenarios.build: no scenarios")
    keys = {layout_key(s) for s in scenarios}
    if len(keys) != 1:
        raise ValueError("warp.scenarios.build: the scenarios do not share one vehicle layout (vehicle file and "
                         "overrides, model options, time step): group them by warp.scenarios.layout_key")
    first = scenarios[0]
    spec = build_spec(dataclasses.replace(first, terrain=TerrainSpec()))
    for scn in scenarios:
        check_timestep(scn, float(spec.option.timestep))
    prefix = _vehicle_prefixes(spec)[0]
    m = first.model
    try:
        plugin.attach(spec, prefix, history=m.history, slip=m.slip, slip_speed_eps=m.slip_speed_eps,
                      load_iterations=m.load_iterations)
        batch = Batch(spec, len(scenarios), device)
    except ValueError as e:
        raise ScenarioError(str(e), file=first.path, key="vehicle.model") from None
    base = batch._base[0]
    def terrain(scn: Scenario) -> Terrain:      # the scenario's values over the model file's
        given = {f: getattr(scn.terrain, f) for f in ("friction", "shear_modulus", "motion_resistance")}
        return Terrain(**{f: getattr(base.terrain, f) if v is None else float(v) for f, v in given.items()})

    terrains = [terrain(s) for s in scenarios]
    try:
        batch.set_parameters(terrain=terrains)
    except ValueError as e:
        raise ScenarioError(str(e), file=first.path, key="terrain") from None
    ini = [s.initial for s in scenarios]
    r_s = base.vehicle.sprocket_radius
    profiles = [track_speeds(s, s.input, r_s) for s in scenarios]
    speeds = None
    if base.sprockets[0] >= 0:   # sprockets start with their tracks (scenario.build.prepare)
        if first.vehicle.drivetrain == "servo":
            speeds = [p[1:, 0] for p in profiles]
        else:
            speeds = [(i.vx - base.vehicle.right.y * i.omega, i.vx - base.vehicle.left.y * i.omega) for i in ini]
    batch.set_state(x=[i.x for i in ini], y=[i.y for i in ini], yaw=[i.yaw for i in ini], vx=[i.vx for i in ini],
                    vy=[i.vy for i in ini], omega=[i.omega for i in ini], track_speeds=speeds)
    batch.set_profile(profiles)
    return batch


def run(scenarios: list[Scenario], on_rows, device=None, batch: Batch | None = None,
        chunk: int = CHUNK_STEPS) -> list[WorldRun]:
    """Run the scenarios as one batch (``build``), handing each world's rows, every step, to
    ``on_rows(world, names, rows)`` chunk by chunk (2-D float64, columns in ``names`` order).
    Returns each world's ``WorldRun``."""
    batch = build(scenarios, device) if batch is None else batch
    names = batch.columns()
    status = names.index("status")
    n = [max(1, int(round(s.duration / batch.dt))) for s in scenarios]
    runs = [WorldRun(steps=k) for k in n]
    total = max(n) + 1                       # rows 0 ... n: the last one is the state after n steps
    alive = list(range(len(scenarios)))
    done = 0
    while done < total and alive:
        k = min(chunk, total - done)
        rows = batch.record_steps(k)[:, :, 0]
        still = []
        for w in alive:
            block = rows[:min(k, n[w] + 1 - done), w]
            bad = np.flatnonzero(block[:, status] != 0.0)
            if bad.size:
                runs[w].stopped = done + int(bad[0])
                runs[w].reason = "rollover" if block[bad[0], status] == 1.0 else "diverged"
                block = block[:bad[0]]
            if len(block):
                on_rows(w, names, block)
            if not bad.size and done + k < n[w] + 1:
                still.append(w)
        alive = still
        done += k
    return runs


def columns(scenarios: list[Scenario], device=None) -> tuple[list[dict], list[WorldRun]]:
    """Each scenario's output columns at its own output rate (``run_scenario``'s ``columns``) and
    its ``WorldRun``."""
    from ..scenario.spec import DEFAULT_OUTPUT_RATE, output_stride

    kept: list[list[np.ndarray]] = [[] for _ in scenarios]
    seen = [0] * len(scenarios)
    names_of: list = [None]
    dt = []

    def keep(w, names, rows):
        names_of[0] = names
        scn = scenarios[w]
        stride = output_stride(DEFAULT_OUTPUT_RATE if scn.output.rate is None else scn.output.rate, dt[0])
        step = seen[w] + np.arange(len(rows))
        seen[w] += len(rows)
        last = max(1, int(round(scn.duration / dt[0])))
        kept[w].append(rows[(step % stride == 0) | (step == last)].copy())

    batch = build(scenarios, device)
    dt.append(batch.dt)
    runs = run(scenarios, keep, batch=batch)
    names = names_of[0] or batch.columns()
    out = []
    for blocks in kept:
        rows = np.concatenate(blocks) if blocks else np.empty((0, len(names)))
        out.append({name: rows[:, k].copy() for k, name in enumerate(names)})
    return out, runs
