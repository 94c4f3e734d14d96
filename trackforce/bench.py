"""``trackforce bench``: what a trackforce step costs, as ratios measured in one process.

Every case runs in ``repeats`` rounds of a slice of ``steps`` steps, each round timing every
case once (after a warm-up: JIT compilation is not counted), for the Table 1 vehicle with
2 x 2 cells at 1 ms, turning (track speeds 5.0 and 5.5 m/s). The two bare figures are medians
over the rounds. Every other figure is paired with the bare loop of its kind (``PAIRED``): the
bare median times the median over the rounds of the case's time over the bare time of the same
round. A shared machine changes speed by 2x within seconds, and a ratio of two medians taken
over different rounds moved by +-0.1 between runs of one build where the per-round ratios moved
by +-0.02; on a machine of steady speed the two agree. The plain medians are given too
(``<figure>_median``), and the ratios the goals are about (``RATIOS``) as medians of the
per-round ratios. The bare scene is the same scene with the vehicle's engine plugin removed
(``mj.plugin.without_plugin``):

    bare_nstep_us              mujoco.mj_step(m, d, nstep=steps) of the bare scene
    plugin_nstep_us            the same with the plugin (what `trackforce run` costs per step)
    material_nstep_us          the same, material slip model
    wheel_workaround_us        the usual MuJoCo workaround, a free hull on 2 x 5 driven wheels
                               with frictional contact (tools/wheel_workaround), mj_step(nstep)
    bare_python_loop_us        a Python loop calling mujoco.mj_step(m, d) once per step, bare
    plugin_python_loop_us      the same with the plugin
    rollout_speedup_2_threads  mujoco.rollout of 16 vehicles from mid-run states for ``steps``
                               steps (no state recorded), 2 threads over 1: the median of
                               ``repeats`` adjacent pairs, order alternating
    state_bytes_per_vehicle    the plugin state of one vehicle (the track history and all it
                               remembers: what mj_getState(mjSTATE_FULLPHYSICS) carries for it)
    warp_vehicle_steps_per_s   with ``--warp`` (the extra warp): the Warp batch's vehicle-steps
                               per second by nworld, on its device (``warp.bench``)
    env_*                      the Gymnasium environments' throughput (``trackforce.envs.bench``;
                               None without the extra ``gym``)

and the 3-D hull's, next to MuJoCo's surfacevel tank (``bench3d``): ``plugin3d_nstep_us``,
``surfacevel_nstep_us``, ``plugin3d_hfield_nstep_us``, ``surfacevel_hfield_nstep_us``.

Older keys stay as aliases of the nearest figure (``ALIASES``): ``compiled_step_us`` (the
numba loop calling mj_step, gone: the plugin inside mj_step(nstep) replaced it),
``python_step_us``, ``bare_compiled_us``, ``bare_python_us``, ``material_compiled_step_us``,
``batch_speedup_2_threads``, ``history_bytes_per_vehicle`` and the ratios
``compiled_over_bare``, ``python_over_bare``.
"""

from __future__ import annotations

import json
import statistics
import sys
import time
from pathlib import Path

import mujoco
import numpy as np
from mujoco import rollout as mj_rollout

from .mj.plugin import attach, without_plugin
from .mj.plugin.layout import INSTANCE_SUFFIX
from .mj.vehicles import bare_scene_path

SPEEDS = (5.0, 5.5)
"""[m/s] right and left track speeds of every timed vehicle (a turn)."""

PAIRED = {  # figure: the bare loop it is timed next to (same kind of loop)
    "plugin_nstep_us": "bare_nstep_us",
    "material_nstep_us": "bare_nstep_us",
    "wheel_workaround_us": "bare_nstep_us",
    "plugin_python_loop_us": "bare_python_loop_us",
}

RATIOS = {  # the goals of issues #6 and #12, as ratios of the timings
    "plugin_over_bare_nstep": ("plugin_nstep_us", "bare_nstep_us"),                      # <= 1.3
    "plugin_over_bare_python_loop": ("plugin_python_loop_us", "bare_python_loop_us"),    # <= 1.3
    "material_over_paper": ("material_nstep_us", "plugin_nstep_us"),                     # <= 1.1 (#23)
    "wheels_over_compiled": ("wheel_workaround_us", "plugin_nstep_us"),                  # >= 4
}

ENV_KEYS = ("env_steps_per_s_single", "env_steps_per_s_vector_64", "env_steps_per_s_sync_64",
            "env_vector_over_sync_64", "env_vector_over_raw_physics")
"""The environments' figures (``trackforce.envs.bench``), None without gymnasium."""

ALIASES = {  # an older key: the figure it now reports
    "compiled_step_us": "plugin_nstep_us",
    "bare_compiled_us": "bare_nstep_us",
    "material_compiled_step_us": "material_nstep_us",
    "python_step_us": "plugin_python_loop_us",
    "bare_python_us": "bare_python_loop_us",
    "batch_speedup_2_threads": "rollout_speedup_2_threads",
    "history_bytes_per_vehicle": "state_bytes_per_vehicle",
    "compiled_over_bare": "plugin_over_bare_nstep",
    "python_over_bare": "plugin_over_bare_python_loop",
}


def paper_scene(slip: str = "paper", plugin: bool = True) -> tuple[mujoco.MjModel, mujoco.MjData]:
    """The paper vehicle's scene with its engine plugin (or the same scene without it), and an
    MjData driving at ``SPEEDS``."""
    spec = mujoco.MjSpec.from_file(str(bare_scene_path("paper")))
    attach(spec, "", slip=slip)
    model = (spec if plugin else without_plugin(spec)).compile()
    data = mujoco.MjData(model)
    data.ctrl[:] = SPEEDS
    return model, data


def peer_path() -> Path | None:
    """The wheel-workaround peer model: in a checkout, tools/; in a wheel, trackforce/peers/."""
    here = Path(__file__).resolve().parent
    for cand in (here.parent / "tools" / "wheel_workaround" / "wheels.xml", here / "peers" / "wheels.xml"):
        if cand.is_file():
            return cand
    return None


class Case:
    """One timed case: its model and data persist, so each slice continues the same run."""

    def __init__(self, step_n):
        self.step_n = step_n                 # step_n(n): advance n steps
        step_n(10)                           # warm-up: the history built, code and data in cache

    def us(self, n):
        t0 = time.perf_counter()
        self.step_n(n)
        return (time.perf_counter() - t0) / n * 1e6


def nstep(model: mujoco.MjModel, data: mujoco.MjData) -> Case:
    return Case(lambda n: mujoco.mj_step(model, data, nstep=n))


def python_loop(model: mujoco.MjModel, data: mujoco.MjData) -> Case:
    step = mujoco.mj_step

    def step_n(n):
        for _ in range(n):
            step(model, data)
    return Case(step_n)


def wheel_workaround() -> Case | None:
    path = peer_path()
    if path is None:
        return None
    model = mujoco.MjModel.from_xml_path(str(path))
    data = mujoco.MjData(model)
    data.ctrl[:] = 5.0
    return nstep(model, data)


class _Batch:
    """``mujoco.rollout`` of ``vehicles`` vehicles for ``steps`` steps from the same mid-run
    states every time (the plugin's state carries the history), on one or two threads, with
    nothing recorded (``state`` and ``sensordata`` left out: recording a 64 kB state every step
    would cost more than the step). The rollout objects (and their thread pools) are made once."""

    def __init__(self, vehicles: int, steps: int):
        model, data = paper_scene()
        full = mujoco.mjtState.mjSTATE_FULLPHYSICS
        states = []
        for k in range(vehicles):           # each vehicle at its own point of the turn
            mujoco.mj_step(model, data, nstep=50 + 10 * k)
            state = np.empty(mujoco.mj_stateSize(model, full))
            mujoco.mj_getState(model, data, state, full)
            states.append(state)
        self.models, self.states = [model] * vehicles, np.array(states)
        self.control = np.tile(np.array(SPEEDS), (vehicles, steps, 1))
        self.datas = {n: [mujoco.MjData(model) for _ in range(n)] for n in (1, 2)}
        self.runners = {n: mj_rollout.Rollout(nthread=n) for n in (1, 2)}
        self.steps = steps

    def seconds(self, threads: int) -> float:
        t0 = time.perf_counter()
        self.runners[threads].rollout(self.models, self.datas[threads], self.states, self.control,
                                      nstep=self.steps, skip_checks=True)   # state=None: not recorded
        return time.perf_counter() - t0

    def close(self) -> None:
        for runner in self.runners.values():
            runner.close()


def rollout_speedup(steps: int = 2000, pairs: int = 25, vehicles: int = 16) -> float:
    """Throughput of ``vehicles`` vehicles in one ``mujoco.rollout`` on two threads over one:
    the median, over ``pairs`` adjacent pairs of runs, of the one-thread time over the
    two-thread time. The order within a pair alternates, so a steady drift of the machine's
    speed cancels in the median."""
    batch = _Batch(vehicles, steps)
    try:
        batch.seconds(2)                    # warm-up: both pools started
        batch.seconds(1)
        ratios = []
        for k in range(pairs):
            if k % 2 == 0:
                one = batch.seconds(1)
                two = batch.seconds(2)
            else:
                two = batch.seconds(2)
                one = batch.seconds(1)
            ratios.append(one / two)
        return statistics.median(ratios)
    finally:
        batch.close()


def state_bytes_per_vehicle() -> int:
    """Bytes of plugin state of the paper vehicle (plugin_statenum doubles)."""
    model, _ = paper_scene()
    instance = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_PLUGIN, INSTANCE_SUFFIX)
    return 8 * int(model.plugin_statenum[instance])


def run(steps=2000, repeats=25):
    """Every figure of the module docstring, as a dict."""
    # Rounds of short slices, each round timing every case once, each next to the case it is
    # compared with: a shared machine changes speed (seen here: 2x within seconds), and in a
    # ratio of neighbouring slices most of that cancels. Every case continues one run across
    # its slices (the tracked vehicles drive on, turning).
    makers = {
        "bare_nstep_us": lambda: nstep(*paper_scene(plugin=False)),
        "plugin_nstep_us": lambda: nstep(*paper_scene()),
        "material_nstep_us": lambda: nstep(*paper_scene("material")),
        "wheel_workaround_us": wheel_workaround,
        "bare_python_loop_us": lambda: python_loop(*paper_scene(plugin=False)),
        "plugin_python_loop_us": lambda: python_loop(*paper_scene()),
    }
    from . import bench3d

    makers.update(bench3d.makers())
    paired = {**PAIRED, **bench3d.PAIRED}
    ratios = {**RATIOS, **bench3d.RATIOS}
    cases = {k: f() for k, f in makers.items()}
    samples = {k: [] for k in cases}
    for _ in range(repeats):
        for k, case in cases.items():
            samples[k].append(None if case is None else case.us(steps))
    medians = {k: None if v[0] is None else statistics.median(v) for k, v in samples.items()}
    res = dict(medians)
    for k, ref in paired.items():
        if medians[k] is not None and medians[ref] is not None:
            res[k] = medians[ref] * statistics.median(x / y for x, y in zip(samples[k], samples[ref]))
    res["rollout_speedup_2_threads"] = rollout_speedup(steps, pairs=repeats)
    res["state_bytes_per_vehicle"] = state_bytes_per_vehicle()
    try:
        from .envs.bench import figures as env_figures   # the extra gym
    except ImportError:
        res.update(dict.fromkeys(ENV_KEYS))
    else:
        res.update(env_figures(steps, repeats))
    # The ratios of the goals, as medians of the per-round ratios.
    for name, (a, b) in ratios.items():
        if samples[a][0] is not None and samples[b][0] is not None:
            res[name] = statistics.median(x / y for x, y in zip(samples[a], samples[b]))
    for k in paired:
        res[k + "_median"] = medians[k]
    for old, new in ALIASES.items():
        res[old] = res.get(new)
    return res


def report(res) -> str:
    """A readable table with the ratios the goals are about (aliases left out)."""
    from .bench3d import RATIOS as RATIOS_3D

    lines = []
    for k, v in res.items():
        if k in RATIOS or k in RATIOS_3D or k in ALIASES:
            continue
        if v is None:
            lines.append(f"{k:28s} (not available)")
        elif k.endswith("_us") or k.endswith("_us_median"):
            lines.append(f"{k:28s} {v:8.3f} µs/step")
        elif k.startswith("env_steps_per_s"):
            lines.append(f"{k:28s} {v:8.0f} env-steps/s")
        elif k == "state_bytes_per_vehicle":
            lines.append(f"{k:28s} {v / 1e3:8.1f} kB")
        elif k == "warp_vehicle_steps_per_s":
            per = ", ".join(f"{n}: {s:.3g}" for n, s in v.items() if n != "device")
            lines.append(f"{k:28s} on {v['device']}, by nworld: {per}")
        else:
            lines.append(f"{k:28s} {v:8.3f}")

    def r(name):
        v = res.get(name)
        return float("nan") if v is None else v

    lines.append("")
    lines.append("ratios (medians of the per-round ratios):")
    lines.append(f"plugin / bare, mj_step(nstep)   {r('plugin_over_bare_nstep'):.2f}  (goal <= 1.3)")
    lines.append(f"plugin / bare, Python loop      {r('plugin_over_bare_python_loop'):.2f}  (goal <= 1.3)")
    lines.append(f"material / paper                {r('material_over_paper'):.2f}  (goal <= 1.1)")
    if res.get("wheels_over_compiled"):
        lines.append(f"wheel workaround / plugin       {r('wheels_over_compiled'):.2f}  (goal >= 4)")
    lines.append(f"rollout, two threads over one   {r('rollout_speedup_2_threads'):.2f}  (goal >= 1.8)")
    lines.append(f"state per vehicle               {r('state_bytes_per_vehicle') / 1e3:.1f} kB  (goal <= 65.5 kB)")
    lines.append(f"3-D hull / surfacevel tank      {r('plugin3d_over_surfacevel'):.2f}  (goal <= 1.5)")
    lines.append(f"  on the bumps                  {r('plugin3d_over_surfacevel_hfield'):.2f}  (goal <= 1.2)")
    lines.append(f"vector env / SyncVectorEnv, 64  {r('env_vector_over_sync_64'):.2f}  (goal >= 5)")
    lines.append(f"vector env / raw physics        {r('env_vector_over_raw_physics'):.2f}  (goal <= 1.3)")
    return "\n".join(lines)


def main(steps=2000, repeats=25, as_json=False, warp=None):
    """``trackforce bench``: the table on stdout; with ``as_json``, the JSON object of the figures
    alone on stdout (so ``trackforce bench --json > figures.json`` works) and the table on stderr.
    ``warp``: also ``warp_vehicle_steps_per_s`` (``warp.bench``; a dict of its ``device`` and
    ``nworlds``, None for the defaults)."""
    res = run(steps, repeats)
    if warp is not None:
        from .warp.bench import NWORLDS, vehicle_steps_per_s

        res["warp_vehicle_steps_per_s"] = vehicle_steps_per_s(warp.get("device"), warp.get("nworlds") or NWORLDS)
    print(report(res), file=sys.stderr if as_json else sys.stdout)
    if as_json:
        print(json.dumps(res), flush=True)
    return 0
