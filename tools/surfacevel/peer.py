"""MuJoCo's surfacevel tank, trackforce's 3-D peer: the paper's hull on two conveyor-belt boxes.

    python tools/surfacevel/peer.py                 # the step steer, then µs/step flat and on bumps
    python tools/surfacevel/peer.py --steps 20000 --repeats 5

From Python (this folder is not a package: put it on ``sys.path`` or load the file)::

    model, data = peer.load()                    # flat ground; peer.load("bumps"): the +-0.1 m heightfield
    peer.set_speeds(model, data, 3.0, 3.5)       # track speeds, m/s: right, left
    mujoco.mj_step(model, data, nstep=1000)
    peer.yaw(data), peer.body_velocity(data)

``surfacevel_nstep_us`` and ``surfacevel_hfield_nstep_us`` time ``mj_step(nstep=...)`` on flat
ground and on ``trackforce.mj.ground.bumps`` (the heightfield of MODEL.md section 13's checks and
of the 3-D benchmark); ``step_steer`` runs the paper's step steer (examples/step_steer.toml).
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import sys
import time

import mujoco
import numpy as np

XML = os.path.join(os.path.dirname(os.path.abspath(__file__)), "tank.xml")
SIDES = ("right", "left")
SETTLE_S = 0.5       # settle at rest before anything, s
RUN_UP_S = 1.0       # at the commanded speeds before a timing starts, s
STEP_STEER = ((0.0, 1.0, 3.0, 3.2, 12.0),      # examples/step_steer.toml: time [s],
              (0.0, 5.56, 5.56, 4.5, 4.5),     # right track [m/s],
              (0.0, 5.56, 5.56, 6.5, 6.5))     # left track [m/s]
BUMPS = dict(amplitude=0.1, wavelength=1.0, length=120.0, width=20.0, cell=0.05)
"""The heightfield of ``load("bumps")``: trackforce.mj.ground.bumps, 120 m x 20 m around x = 55 m
(the tank starts at its near end, x = 0, and has 110 m of bumps ahead)."""
BUMPS_CENTRE = (55.0, 0.0)


def track_geoms(model) -> tuple[int, int]:
    """Geom ids of the right and left track boxes."""
    return tuple(model.geom(f"track_{s}").id for s in SIDES)


def set_speeds(model, data, right: float, left: float) -> None:
    """Run the belts at the track speeds [m/s] (right, left): each box's surface moves backwards
    under the hull at its speed, geom_surfacevel = (-Vt, 0, 0, 0, 0, 0) in the box's frame."""
    for g, v in zip(track_geoms(model), (right, left)):
        model.geom_surfacevel[g] = (-float(v), 0.0, 0.0, 0.0, 0.0, 0.0)


def _spec(ground: str) -> mujoco.MjSpec:
    spec = mujoco.MjSpec.from_file(XML)
    if ground == "bumps":
        from trackforce.mj.ground import bumps

        spec.delete(spec.geom("floor"))
        geom = bumps(spec, centre=BUMPS_CENTRE, **BUMPS)
        geom.friction = [0.9, 0.005, 0.0001]
        spec.body("hull").pos = [0.0, 0.0, 1.028 + BUMPS["amplitude"] + 0.01]   # above the highest bump
    elif ground != "flat":
        raise ValueError(f"ground must be 'flat' or 'bumps', got {ground!r}")
    return spec


def load(ground: str = "flat", settle_s: float = SETTLE_S):
    """``(model, data)``: the tank on ``ground`` ("flat" or "bumps"), its surface velocities
    enabled (``flg_surfacevel``: the boxes are compiled at rest), settled at zero track speed."""
    model = _spec(ground).compile()
    model.flg_surfacevel = 1
    data = mujoco.MjData(model)
    set_speeds(model, data, 0.0, 0.0)
    mujoco.mj_step(model, data, nstep=int(round(settle_s / model.opt.timestep)))
    return model, data


def hull_axes(data) -> np.ndarray:
    """The hull's axes (columns, world frame) at the current qpos (xmat lags a step after mj_step)."""
    r = np.zeros(9)
    mujoco.mju_quat2Mat(r, data.qpos[3:7])
    return r.reshape(3, 3)


def yaw(data) -> float:
    """Heading of the hull [rad]: its x axis seen from above, counter-clockwise from world x."""
    axes = hull_axes(data)
    return math.atan2(float(axes[1, 0]), float(axes[0, 0]))


def body_velocity(data) -> np.ndarray:
    """Hull CoG velocity [m/s] in the hull's axes: (vx forward, vy left, vz up)."""
    return hull_axes(data).T @ data.qvel[:3]


def normal_force(model, data) -> float:
    """Sum of the contacts' normal forces [N]."""
    f = np.zeros(6)
    total = 0.0
    for c in range(data.ncon):
        mujoco.mj_contactForce(model, data, c, f)
        total += f[0]
    return total


def step_steer(duration: float = 12.0, profile=STEP_STEER):
    """The paper's step steer on flat ground, the track speeds set every step from the profile
    (piecewise linear). Returns a dict of arrays: t [s], yaw [rad] (continuous), omega [rad/s]
    (about the hull's z axis), x, y [m], speed [m/s]."""
    model, data = load()
    n = int(round(duration / model.opt.timestep))
    t0 = data.time
    out = {k: np.zeros(n + 1) for k in ("t", "yaw", "omega", "x", "y", "speed")}
    turned, last = 0.0, yaw(data)
    for k in range(n + 1):
        t = data.time - t0
        now = yaw(data)
        turned += math.remainder(now - last, 2 * math.pi)
        last = now
        out["t"][k], out["yaw"][k] = t, turned
        out["omega"][k] = data.qvel[5]
        out["x"][k], out["y"][k] = data.qpos[0], data.qpos[1]
        out["speed"][k] = float(np.hypot(*data.qvel[:2]))
        if k < n:
            set_speeds(model, data, np.interp(t, profile[0], profile[1]), np.interp(t, profile[0], profile[2]))
            mujoco.mj_step(model, data)
    return out


def _nstep_us(ground: str, steps: int, right: float, left: float) -> float:
    model, data = load(ground)
    set_speeds(model, data, right, left)
    mujoco.mj_step(model, data, nstep=int(round(RUN_UP_S / model.opt.timestep)))
    t0 = time.perf_counter()
    mujoco.mj_step(model, data, nstep=steps)
    return (time.perf_counter() - t0) / steps * 1e6


def surfacevel_nstep_us(steps: int = 2000, right: float = 5.0, left: float = 5.5) -> float:
    """µs per step of ``mujoco.mj_step(model, data, nstep=steps)`` on flat ground, turning at the
    benchmark's track speeds (5.0, 5.5 m/s) after RUN_UP_S at them (constant speeds: set once)."""
    return _nstep_us("flat", steps, right, left)


def surfacevel_hfield_nstep_us(steps: int = 2000, right: float = 3.0, left: float = 3.0) -> float:
    """µs per step of ``mj_step(nstep=steps)`` on the +-0.1 m, 1 m bumps (``BUMPS``), driving at
    3 m/s after RUN_UP_S; at most about 100 m of bumps: keep steps * speed * dt below that."""
    if steps * max(abs(right), abs(left)) * 1e-3 > 100.0:
        raise ValueError("the tank would leave the bumps: fewer steps or lower speeds")
    return _nstep_us("bumps", steps, right, left)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--repeats", type=int, default=5)
    a = ap.parse_args()
    run = step_steer()
    late = run["t"] > 8.0
    print(f"step steer: steady yaw rate {math.degrees(np.mean(run['omega'][late])):.1f} deg/s "
          f"(min {math.degrees(run['omega'][late].min()):.1f}, max {math.degrees(run['omega'][late].max()):.1f}) "
          f"over t > 8 s, final yaw {math.degrees(run['yaw'][-1]):.1f} deg, x {run['x'][-1]:.2f} m, y {run['y'][-1]:.2f} m")
    flat = [surfacevel_nstep_us(a.steps) for _ in range(a.repeats)]
    bumps = [surfacevel_hfield_nstep_us(a.steps) for _ in range(a.repeats)]
    print(f"median of {a.repeats} x {a.steps} steps: flat {statistics.median(flat):.2f} µs/step, "
          f"bumps {statistics.median(bumps):.2f} µs/step")


if __name__ == "__main__":
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, os.pardir))
    main()
