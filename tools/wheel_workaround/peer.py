"""The usual MuJoCo workaround for a tracked vehicle: the paper's hull on 2 x 5 driven wheels.

    python tools/wheel_workaround/peer.py [--steps 20000] [--repeats 5] [--right 3] [--left 3]

prints the µs per step of bare ``mj_step`` on ``wheels.xml`` in a Python loop and in
``mj_step(nstep=...)`` (each run is printed, then the medians), steady at the given track speeds. From Python (this folder is not a package: put it on ``sys.path`` or load the file)::

    model, data = peer.load()              # compiled, settled on its wheels at zero command
    peer.set_speeds(model, data, 3.0, 3.5) # track (rim) speeds, m/s: right, left
    mujoco.mj_step(model, data)
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

import mujoco
import numpy as np


XML = os.path.join(os.path.dirname(os.path.abspath(__file__)), "wheels.xml")
SIDES = ("right", "left")
N_WHEELS = 5
SETTLE_S = 0.5       # settle phase at zero command, s
RUN_UP_S = 1.0       # time at the commanded speeds before a timing starts, s


def actuator_ids(model) -> dict[str, np.ndarray]:
    """Actuator ids of each track, front wheel first: ``{"right": [...], "left": [...]}``."""
    return {s: np.array([model.actuator(f"wheel_{s}_{i}").id for i in range(1, N_WHEELS + 1)])
            for s in SIDES}


def set_speeds(model, data, right: float, left: float) -> None:
    """Command the rim (track) speeds in m/s: ``right`` for wheel_right_1..5, ``left`` for the left."""
    ids = actuator_ids(model)
    data.ctrl[ids["right"]] = right
    data.ctrl[ids["left"]] = left


def settle(model, data, seconds: float = SETTLE_S) -> None:
    """Step at zero command until the hull rests on its wheels (it starts exactly touching)."""
    set_speeds(model, data, 0.0, 0.0)
    for _ in range(int(round(seconds / model.opt.timestep))):
        mujoco.mj_step(model, data)


def load(settle_s: float = SETTLE_S):
    """``(model, data)`` of ``wheels.xml``, settled on the wheels at zero command, ready to step."""
    model = mujoco.MjModel.from_xml_path(XML)
    data = mujoco.MjData(model)
    settle(model, data, settle_s)
    return model, data


def yaw(data) -> float:
    """Heading of the hull, rad (about world z, counter-clockwise positive)."""
    w, x, y, z = data.qpos[3:7]
    return float(np.arctan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z)))


def body_velocity(data) -> np.ndarray:
    """Hull CoG velocity in the hull frame: (vx forward, vy left, vz up), m/s."""
    return data.xmat[1].reshape(3, 3).T @ data.qvel[0:3]


def _prepared(right: float, left: float):
    model, data = load()
    set_speeds(model, data, right, left)
    for _ in range(int(round(RUN_UP_S / model.opt.timestep))):
        mujoco.mj_step(model, data)
    return model, data


def step_us(steps: int = 20000, right: float = 3.0, left: float = 3.0, quiet: bool = False) -> float:
    """µs per bare ``mujoco.mj_step`` in a Python loop, cruising at the given track speeds.

    The model is settled and run up at (right, left) for RUN_UP_S first, so the timing is of
    steady driving: straight at 3 m/s by default (20 wheel-floor contacts every step).
    """
    model, data = _prepared(right, left)
    step = mujoco.mj_step
    t0 = time.perf_counter()
    for _ in range(steps):
        step(model, data)
    us = (time.perf_counter() - t0) / steps * 1e6
    if not quiet:
        print(f"wheel peer, Python loop:   {us:7.2f} µs/step  ({steps} steps, right {right}, left {left} m/s)")
    return us


def nstep_us(steps: int = 20000, right: float = 3.0, left: float = 3.0, quiet: bool = False) -> float:
    """µs per step of ``mujoco.mj_step(model, data, nstep=steps)`` (MuJoCo's own loop, no Python
    per step), in the same state as ``step_us``."""
    model, data = _prepared(right, left)
    t0 = time.perf_counter()
    mujoco.mj_step(model, data, nstep=steps)
    us = (time.perf_counter() - t0) / steps * 1e6
    if not quiet:
        print(f"wheel peer, mj_step(nstep): {us:7.2f} µs/step  ({steps} steps, right {right}, left {left} m/s)")
    return us


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=20000)
    ap.add_argument("--right", type=float, default=3.0, help="right track speed, m/s")
    ap.add_argument("--left", type=float, default=3.0, help="left track speed, m/s")
    ap.add_argument("--repeats", type=int, default=5)
    a = ap.parse_args()
    py = [step_us(a.steps, a.right, a.left) for _ in range(a.repeats)]
    nb = [nstep_us(a.steps, a.right, a.left) for _ in range(a.repeats)]
    print(f"median of {a.repeats}: Python loop {statistics.median(py):.2f} µs/step, "
          f"mj_step(nstep) {statistics.median(nb):.2f} µs/step")


if __name__ == "__main__":
    main()
