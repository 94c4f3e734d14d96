"""Cost of a trackforce step against bare mj_step of the same hull, in one process.

    python tools/bench_step.py [--steps 20000] [--repeats 5]

Prints µs per step (median of repeats) for: bare mj_step in a Python loop, Tracks.apply +
mj_step in a Python loop (paper, material), and the compiled run loop (paper, material), and
the memory of one vehicle's history. The full benchmark is `trackforce bench` (issue #6).
"""

from __future__ import annotations

import argparse
import statistics
import time

import mujoco
import numpy as np

from trackforce.mj import declare
from trackforce.mj.tracks import Tracks
from trackforce.mj.vehicles import scene_path


def _model(slip):
    spec = mujoco.MjSpec.from_file(str(scene_path("paper")))
    probe = Tracks(spec.compile(), slip=slip)
    declare.ensure_userdata(spec, probe.userdata_size)
    model = spec.compile()
    return model, Tracks(model, slip=slip)


def bare_python(steps):
    model, _ = _model("paper")
    data = mujoco.MjData(model)
    t0 = time.perf_counter()
    for _ in range(steps):
        mujoco.mj_step(model, data)
    return (time.perf_counter() - t0) / steps * 1e6


def python_step(steps, slip):
    model, tracks = _model(slip)
    data = mujoco.MjData(model)
    data.ctrl[:] = [5.0, 5.5]
    tracks.apply(data)
    t0 = time.perf_counter()
    for _ in range(steps):
        tracks.apply(data)
        mujoco.mj_step(model, data)
    return (time.perf_counter() - t0) / steps * 1e6


def compiled_step(steps, slip):
    model, tracks = _model(slip)
    data = mujoco.MjData(model)
    prof = np.array([[0.0, 1.0], [0.0, 5.0], [0.0, 5.5]])
    out = np.empty((1, len(tracks.columns())))
    tracks.rollout_chunk(data, "", prof, 0, 10, 10**9, 10**9, out, 0)
    t0 = time.perf_counter()
    tracks.rollout_chunk(data, "", prof, 10, 10 + steps, 10**9, 10**9, out, 0)
    return (time.perf_counter() - t0) / steps * 1e6


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=20000)
    ap.add_argument("--repeats", type=int, default=5)
    a = ap.parse_args()
    cases = {
        "bare_python_us": lambda: bare_python(a.steps),
        "python_step_us (paper)": lambda: python_step(a.steps, "paper"),
        "python_step_us (material)": lambda: python_step(a.steps, "material"),
        "compiled_step_us (paper)": lambda: compiled_step(a.steps, "paper"),
        "compiled_step_us (material)": lambda: compiled_step(a.steps, "material"),
    }
    for f in cases.values():
        f()  # warm-up: JIT and caches
    res = {k: statistics.median(f() for _ in range(a.repeats)) for k, f in cases.items()}
    for k, v in res.items():
        print(f"{k:30s} {v:7.3f} µs/step   ({v / res['bare_python_us']:.2f} x bare mj_step)")
    model, tracks = _model("paper")
    slot = tracks.slots[""]
    from trackforce.physics import history
    nbytes = 8 * slot.size + 4 * history.cache_size(slot.par)
    print(f"history per vehicle: {nbytes / 1e6:.2f} MB ({slot.size} doubles of state in userdata "
          f"+ {history.cache_size(slot.par)} int32 of cache)")


if __name__ == "__main__":
    main()
