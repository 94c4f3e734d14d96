"""The environments' throughput, for ``trackforce bench``: ``figures(steps, repeats)``.

    env_steps_per_s_single       one Waypoints-v0 environment (paper, frame_skip 100), a Python
                                 loop of ``env.step``
    env_steps_per_s_vector_64    ``gymnasium.make_vec(..., num_envs=64)``: the vector environment,
                                 one compiled call per step on the machine's cores
    env_steps_per_s_sync_64      Gymnasium's ``SyncVectorEnv`` of 64 single environments
    env_vector_over_sync_64      the vector environment's throughput over the SyncVectorEnv's (goal >= 5)
    env_vector_over_raw_physics  the vector environment's time per env-step on one thread over the
                                 raw physics of its ``frame_skip`` steps (``mujoco.mj_step(m, d,
                                 nstep=frame_skip)`` of the same 64 vehicles, one after the other,
                                 on one thread): what the environment adds (goal <= 1.3)

Each figure is the median of rounds of a few steps with fixed actions (the vehicles drive on,
turning; episodes that end reset as usual); rounds of the compared cases alternate.
"""

from __future__ import annotations

import statistics
import time

import numpy as np

from ..bench import ENV_KEYS as KEYS

ENV_ID = "trackforce/Waypoints-v0"
N = 64


def _timed(fn, k: int) -> float:
    t0 = time.perf_counter()
    for _ in range(k):
        fn()
    return (time.perf_counter() - t0) / k


def figures(steps: int = 2000, repeats: int = 25) -> dict:
    """The figures of ``KEYS`` (the module docstring)."""
    import gymnasium
    import mujoco
    rounds = max(1, min(repeats, 7))
    k = max(2, steps // 500)
    rng = np.random.default_rng(0)
    actions = rng.uniform(0.2, 0.9, (N, 2)).astype(np.float32)

    single = gymnasium.make(ENV_ID)
    single.reset(seed=0)
    vector = gymnasium.make_vec(ENV_ID, num_envs=N)
    vector.reset(seed=0)
    serial = gymnasium.make_vec(ENV_ID, num_envs=N, threads=1)
    serial.reset(seed=0)
    sync = gymnasium.make_vec(ENV_ID, num_envs=N, vectorization_mode="sync")
    sync.reset(seed=0)
    batch = serial.unwrapped.batch
    raw_models, raw_datas = batch.models, [mujoco.MjData(m) for m in batch.models]
    for m, d, src in zip(raw_models, raw_datas, batch.datas):
        mujoco.mj_copyData(d, m, src)
        d.ctrl[:] = 3.0
    fs = serial.unwrapped.world.frame_skip

    def one():
        _, _, term, trunc, _ = single.step(actions[0])
        if term or trunc:
            single.reset()

    def raw():
        for m, d in zip(raw_models, raw_datas):
            mujoco.mj_step(m, d, nstep=fs)

    cases = {"single": (one, 10 * k), "vector": (lambda: vector.step(actions), k),
             "serial": (lambda: serial.step(actions), k), "raw": (raw, k), "sync": (lambda: sync.step(actions), k)}
    for fn, _ in cases.values():
        fn()                                                       # warm up (compiles nothing: numba's cache)
    times = {name: [] for name in cases}
    for _ in range(rounds):
        for name, (fn, n) in cases.items():
            times[name].append(_timed(fn, n))
    med = {name: statistics.median(v) for name, v in times.items()}
    for env in (single, vector, serial, sync):
        env.close()
    out = {
        "env_steps_per_s_single": 1.0 / med["single"],
        "env_steps_per_s_vector_64": N / med["vector"],
        "env_steps_per_s_sync_64": N / med["sync"],
        "env_vector_over_sync_64": med["sync"] / med["vector"],
        "env_vector_over_raw_physics": statistics.median(s / r for s, r in zip(times["serial"], times["raw"])),
    }
    assert set(out) == set(KEYS)
    return out
