"""``trackforce bench``: what a trackforce step costs, as ratios measured in one process.

Every figure is the median of ``repeats`` runs of ``steps`` steps, after a warm-up run (JIT
compilation and caches are not counted), for the Table 1 vehicle with 2 x 2 cells at 1 ms:

    bare_python_us             mj_step of the same hull, Python loop
    bare_compiled_us           mj_step of the same hull, from a numba loop (C library call)
    python_step_us             Tracks.apply + mj_step, Python loop (paper model)
    compiled_step_us           the compiled rollout, paper model (what `trackforce run` uses)
    material_compiled_step_us  the same, material model
    wheel_workaround_us        the usual MuJoCo workaround, a free hull on 2 x 5 driven wheels
                               with frictional contact (tools/wheel_workaround), compiled loop
    batch_speedup_2_threads    throughput of a batch of vehicles on two threads over one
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

GOALS = {  # issue #6
    "compiled_step_us / bare_compiled_us": 1.5,
    "python_step_us / bare_python_us": 2.0,
    "material_compiled_step_us / compiled_step_us": 1.5,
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


def bare_python_us(steps):
    model, _ = _paper()
    data = mujoco.MjData(model)
    t0 = time.perf_counter()
    for _ in range(steps):
        mujoco.mj_step(model, data)
    return (time.perf_counter() - t0) / steps * 1e6


def _compiled_bare(model, data, steps):
    fn = function_address("mj_step")
    _step_loop(fn, model._address, data._address, 2)
    t0 = time.perf_counter()
    _step_loop(fn, model._address, data._address, steps)
    return (time.perf_counter() - t0) / steps * 1e6


def bare_compiled_us(steps):
    model, _ = _paper()
    return _compiled_bare(model, mujoco.MjData(model), steps)


def python_step_us(steps, slip="paper"):
    model, tracks = _paper(slip)
    data = mujoco.MjData(model)
    data.ctrl[:] = [5.0, 5.5]
    tracks.apply(data)
    apply, step = tracks.apply, mujoco.mj_step
    t0 = time.perf_counter()
    for _ in range(steps):
        apply(data)
        step(model, data)
    return (time.perf_counter() - t0) / steps * 1e6


_PROFILE = np.array([[0.0, 1.0], [0.0, 5.0], [0.0, 5.5]])


def _rollout(tracks, data, steps, out):
    big = 2**62
    tracks.rollout_chunk(data, "", _PROFILE, 0, steps, big, big, out, 0)


def compiled_step_us(steps, slip="paper"):
    model, tracks = _paper(slip)
    data = mujoco.MjData(model)
    out = np.empty((1, len(tracks.columns())))
    _rollout(tracks, data, 10, out)
    mujoco.mj_resetData(model, data)
    t0 = time.perf_counter()
    _rollout(tracks, data, steps, out)
    return (time.perf_counter() - t0) / steps * 1e6


def wheel_workaround_us(steps):
    path = peer_path()
    if path is None:
        return None
    model = mujoco.MjModel.from_xml_path(str(path))
    data = mujoco.MjData(model)
    data.ctrl[:] = 5.0
    return _compiled_bare(model, data, steps)


def batch_speedup(steps, vehicles=8):
    """Throughput of ``vehicles`` independent rollouts on two threads over one thread."""
    model, tracks = _paper()
    out = [np.empty((1, len(tracks.columns()))) for _ in range(vehicles)]

    def timed(threads):
        datas = [mujoco.MjData(model) for _ in range(vehicles)]
        for d in datas:
            tracks._bind(d)
        t0 = time.perf_counter()
        with ThreadPoolExecutor(max_workers=threads) as pool:
            list(pool.map(lambda k: _rollout(tracks, datas[k], steps, out[k]), range(vehicles)))
        return time.perf_counter() - t0

    timed(2)
    return timed(1) / timed(2)


def history_bytes_per_vehicle():
    _, tracks = _paper()
    slot = tracks.slots[""]
    return 8 * slot.size + 4 * history.cache_size(slot.par)


def run(steps=20000, repeats=5):
    """Every figure of the module docstring, as a dict."""
    cases = {
        "bare_python_us": lambda: bare_python_us(steps),
        "bare_compiled_us": lambda: bare_compiled_us(steps),
        "python_step_us": lambda: python_step_us(steps),
        "compiled_step_us": lambda: compiled_step_us(steps),
        "material_compiled_step_us": lambda: compiled_step_us(steps, "material"),
        "wheel_workaround_us": lambda: wheel_workaround_us(steps),
    }
    for f in cases.values():
        f()
    res = {}
    # Interleave the cases so a slow phase of a shared machine spreads over all of them.
    samples = {k: [] for k in cases}
    for _ in range(repeats):
        for k, f in cases.items():
            samples[k].append(f())
    for k, v in samples.items():
        res[k] = None if v[0] is None else statistics.median(v)
    res["batch_speedup_2_threads"] = statistics.median(batch_speedup(steps) for _ in range(repeats))
    res["history_bytes_per_vehicle"] = history_bytes_per_vehicle()
    return res


def report(res) -> str:
    """A readable table with the ratios the goals are about."""
    lines = []
    for k, v in res.items():
        if v is None:
            lines.append(f"{k:28s} (not available)")
        elif k.endswith("_us"):
            lines.append(f"{k:28s} {v:8.3f} µs/step")
        elif k == "history_bytes_per_vehicle":
            lines.append(f"{k:28s} {v / 1e6:8.3f} MB")
        else:
            lines.append(f"{k:28s} {v:8.3f}")
    r = lambda a, b: res[a] / res[b] if res.get(a) and res.get(b) else float("nan")  # noqa: E731
    lines.append("")
    lines.append(f"compiled_step / bare_compiled   {r('compiled_step_us', 'bare_compiled_us'):.2f}  (goal <= 1.5)")
    lines.append(f"python_step / bare_python       {r('python_step_us', 'bare_python_us'):.2f}  (goal <= 2.0)")
    lines.append(f"material / paper (compiled)     {r('material_compiled_step_us', 'compiled_step_us'):.2f}  (goal <= 1.5)")
    if res.get("wheel_workaround_us"):
        lines.append(f"wheel workaround / compiled     {r('wheel_workaround_us', 'compiled_step_us'):.2f}  (goal >= 4)")
    lines.append(f"two threads over one            {res['batch_speedup_2_threads']:.2f}  (goal >= 1.8)")
    lines.append(f"history per vehicle             {res['history_bytes_per_vehicle'] / 1e6:.2f} MB  (goal <= 2 MB)")
    return "\n".join(lines)


def main(steps=20000, repeats=5, as_json=False, stream=sys.stdout):
    res = run(steps, repeats)
    print(report(res), file=stream)
    if as_json:
        print(json.dumps(res), file=stream)
    return 0
