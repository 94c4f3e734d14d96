"""``trackforce bench``: what a trackforce step costs, as ratios measured in one process.

Every case runs in ``repeats`` rounds of a slice of ``steps`` steps, each round timing every
case once (after a warm-up: JIT compilation is not counted), for the Table 1 vehicle with
2 x 2 cells at 1 ms. The two bare figures are medians over the rounds. Every other figure is
paired with the bare loop of its kind (``PAIRED``): the bare median times the median over the
rounds of the case's time over the bare time of the same round. A shared machine changes speed
by 2x within seconds, and a ratio of two medians taken over different rounds moved by +-0.1
between runs of one build where the per-round ratios moved by +-0.02; on a machine of steady
speed the two agree. The plain medians are given too (``<figure>_median``), and the ratios the
goals are about (``RATIOS``) as medians of the per-round ratios:

    bare_python_us             mj_step of the same hull, Python loop
    bare_compiled_us           mj_step of the same hull, from a numba loop (C library call)
    python_step_us             Tracks.apply + mj_step, Python loop (paper model)
    compiled_step_us           the compiled rollout, paper model (what `trackforce run` uses)
    material_compiled_step_us  the same, material model
    wheel_workaround_us        the usual MuJoCo workaround, a free hull on 2 x 5 driven wheels
                               with frictional contact (tools/wheel_workaround), compiled loop
    batch_speedup_2_threads    throughput of a batch of 8 vehicles on two threads over one (median
                               of ``repeats`` adjacent pairs of runs of ``steps`` steps each)
    history_bytes_per_vehicle  track history of one vehicle (userdata state + int32 cache)
"""

from __future__ import annotations

import json
import statistics
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import mujoco
import numpy as np
from numba import njit

from .mj import declare
from .mj.native import call_mj, function_address
from .mj.tracks import Tracks
from .mj.vehicles import scene_path
from .physics import history

PAIRED = {  # figure: the bare loop it is timed next to (same kind of loop)
    "compiled_step_us": "bare_compiled_us",
    "material_compiled_step_us": "bare_compiled_us",
    "wheel_workaround_us": "bare_compiled_us",
    "python_step_us": "bare_python_us",
}

RATIOS = {  # the goals of issue #6, as ratios of the timings
    "compiled_over_bare": ("compiled_step_us", "bare_compiled_us"),           # <= 1.5
    "python_over_bare": ("python_step_us", "bare_python_us"),                 # <= 2.0
    "material_over_paper": ("material_compiled_step_us", "compiled_step_us"),  # <= 1.5
    "wheels_over_compiled": ("wheel_workaround_us", "compiled_step_us"),      # >= 4
}


def _paper(slip="paper"):
    spec = mujoco.MjSpec.from_file(str(scene_path("paper")))
    declare.ensure_userdata(spec, Tracks(spec.compile()).userdata_size)
    model = spec.compile()
    return model, Tracks(model, slip=slip)


def peer_path() -> Path | None:
    """The wheel-workaround peer model: in a checkout, tools/; in a wheel, trackforce/peers/."""
    here = Path(__file__).resolve().parent
    for cand in (here.parent / "tools" / "wheel_workaround" / "wheels.xml", here / "peers" / "wheels.xml"):
        if cand.is_file():
            return cand
    return None


@njit(cache=True, nogil=True)
def _step_loop(fn, m, d, n):
    for _ in range(n):
        call_mj(fn, m, d)


class _Case:
    """One timed case: its model and data persist, so each slice continues the same run."""

    def __init__(self, step_n):
        self.step_n = step_n                 # step_n(n): advance n steps

    def us(self, n):
        t0 = time.perf_counter()
        self.step_n(n)
        return (time.perf_counter() - t0) / n * 1e6


def bare_python():
    model, _ = _paper()
    data = mujoco.MjData(model)

    def step_n(n):
        for _ in range(n):
            mujoco.mj_step(model, data)
    return _Case(step_n)


def _compiled_loop(model, data):
    fn = function_address("mj_step")
    _step_loop(fn, model._address, data._address, 2)
    return _Case(lambda n: _step_loop(fn, model._address, data._address, n))


def bare_compiled():
    model, _ = _paper()
    return _compiled_loop(model, mujoco.MjData(model))


def python_step(slip="paper"):
    model, tracks = _paper(slip)
    data = mujoco.MjData(model)
    data.ctrl[:] = [5.0, 5.5]
    apply, step = tracks.apply, mujoco.mj_step

    def step_n(n):
        for _ in range(n):
            apply(data)
            step(model, data)
    step_n(2)
    return _Case(step_n)


_PROFILE = np.array([[0.0, 1.0], [0.0, 5.0], [0.0, 5.5]])
_BIG = 2**62


def _rollout(tracks, data, steps, out, n0=0):
    tracks.rollout_chunk(data, "", _PROFILE, n0, n0 + steps, _BIG, _BIG, out, 0)


def compiled_step(slip="paper"):
    model, tracks = _paper(slip)
    data = mujoco.MjData(model)
    out = np.empty((1, len(tracks.columns())))
    done = [0]

    def step_n(n):
        _rollout(tracks, data, n, out, done[0])
        done[0] += n
    step_n(10)
    return _Case(step_n)


def wheel_workaround():
    path = peer_path()
    if path is None:
        return None
    model = mujoco.MjModel.from_xml_path(str(path))
    data = mujoco.MjData(model)
    data.ctrl[:] = 5.0
    return _compiled_loop(model, data)


class _Batch:
    """``vehicles`` independent tracked vehicles, one MjData each, that every timed run advances
    by ``steps`` steps on one or two threads (one vehicle per task, as ``run_many`` runs one
    scenario per task); each run continues the same rollouts, so no run pays the build of a
    history, and the thread pools are made once."""

    def __init__(self, vehicles, steps):
        model, self.tracks = _paper()
        self.datas = [mujoco.MjData(model) for _ in range(vehicles)]
        self.out = [np.empty((1, len(self.tracks.columns()))) for _ in range(vehicles)]
        self.done = [0] * vehicles
        self.steps = steps
        self.pools = {n: ThreadPoolExecutor(max_workers=n) for n in (1, 2)}

    def _advance(self, k):
        _rollout(self.tracks, self.datas[k], self.steps, self.out[k], self.done[k])
        self.done[k] += self.steps

    def seconds(self, threads):
        t0 = time.perf_counter()
        list(self.pools[threads].map(self._advance, range(len(self.datas))))
        return time.perf_counter() - t0

    def close(self):
        for pool in self.pools.values():
            pool.shutdown()


def batch_speedup(steps=2000, pairs=25, vehicles=8):
    """Throughput of ``vehicles`` independent rollouts on two threads over one thread: the median,
    over ``pairs`` adjacent pairs of runs that each advance every vehicle by ``steps`` steps, of
    the one-thread time over the two-thread time. The order within a pair alternates, so a
    steady drift of the machine's speed cancels in the median."""
    batch = _Batch(vehicles, steps)
    try:
        batch.seconds(2)                    # warm-up: histories built, both pools started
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


def history_bytes_per_vehicle():
    _, tracks = _paper()
    slot = tracks.slots[""]
    return 8 * slot.size + 4 * history.cache_size(slot.par)


def run(steps=2000, repeats=25):
    """Every figure of the module docstring, as a dict."""
    # Rounds of short slices, each round timing every case once, each next to the case it is
    # compared with: a shared machine changes speed (seen here: 2x within seconds), and in a
    # ratio of neighbouring slices most of that cancels. Every case continues one run across
    # its slices (the tracked vehicles drive on, turning).
    makers = {
        "bare_compiled_us": bare_compiled,
        "compiled_step_us": compiled_step,
        "material_compiled_step_us": lambda: compiled_step("material"),
        "wheel_workaround_us": wheel_workaround,
        "bare_python_us": bare_python,
        "python_step_us": python_step,
    }
    cases = {k: f() for k, f in makers.items()}
    samples = {k: [] for k in cases}
    for _ in range(repeats):
        for k, case in cases.items():
            samples[k].append(None if case is None else case.us(steps))
    medians = {k: None if v[0] is None else statistics.median(v) for k, v in samples.items()}
    res = dict(medians)
    for k, ref in PAIRED.items():
        if medians[k] is not None:
            res[k] = medians[ref] * statistics.median(x / y for x, y in zip(samples[k], samples[ref]))
    res["batch_speedup_2_threads"] = batch_speedup(steps, pairs=repeats)
    res["history_bytes_per_vehicle"] = history_bytes_per_vehicle()
    # The ratios of the goals, as medians of the per-round ratios.
    for name, (a, b) in RATIOS.items():
        if samples[a][0] is not None and samples[b][0] is not None:
            res[name] = statistics.median(x / y for x, y in zip(samples[a], samples[b]))
    for k in PAIRED:
        res[k + "_median"] = medians[k]
    return res


def report(res) -> str:
    """A readable table with the ratios the goals are about."""
    lines = []
    for k, v in res.items():
        if v is None:
            lines.append(f"{k:28s} (not available)")
        elif k.endswith("_us") or k.endswith("_us_median"):
            lines.append(f"{k:28s} {v:8.3f} µs/step")
        elif k == "history_bytes_per_vehicle":
            lines.append(f"{k:28s} {v / 1e6:8.3f} MB")
        elif k in RATIOS:
            continue
        else:
            lines.append(f"{k:28s} {v:8.3f}")

    def r(name):
        v = res.get(name)
        return float("nan") if v is None else v

    lines.append("")
    lines.append("ratios (medians of the per-round ratios):")
    lines.append(f"compiled_step / bare_compiled   {r('compiled_over_bare'):.2f}  (goal <= 1.5)")
    lines.append(f"python_step / bare_python       {r('python_over_bare'):.2f}  (goal <= 2.0)")
    lines.append(f"material / paper (compiled)     {r('material_over_paper'):.2f}  (goal <= 1.5)")
    if res.get("wheels_over_compiled"):
        lines.append(f"wheel workaround / compiled     {r('wheels_over_compiled'):.2f}  (goal >= 4)")
    lines.append(f"two threads over one            {res['batch_speedup_2_threads']:.2f}  (goal >= 1.8)")
    lines.append(f"history per vehicle             {res['history_bytes_per_vehicle'] / 1e3:.1f} kB  (goal <= 64 kB)")
    return "\n".join(lines)


def main(steps=2000, repeats=25, as_json=False):
    """``trackforce bench``: the table on stdout; with ``as_json``, the JSON object of the figures
    alone on stdout (so ``trackforce bench --json > figures.json`` works) and the table on stderr."""
    res = run(steps, repeats)
    print(report(res), file=sys.stderr if as_json else sys.stdout)
    if as_json:
        print(json.dumps(res), flush=True)
    return 0
