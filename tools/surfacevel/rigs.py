"""The two vehicles of compare.py on the same ground, stepped alike: trackforce's 3-D hull and the surfacevel tank.

``hull(example, **tables)`` builds the paper vehicle's 3-D hull (MODEL.md section 13) as the
scenario runner does (``prepare``) from examples/<example>.toml with ``[vehicle] body = "3d"``;
``tank(ground, x, vx)`` builds peer.py's tank on the same ``[ground]`` (``trackforce.mj.ground``:
``merge`` of the same MJCF file, ``tilt`` of its floor, ``bumps``), every ground geom at the
tank's friction. ``run(rig, profile, duration)`` steps either with ``mujoco.mj_step`` one step at
a time, the track speeds set before every step from a piecewise-linear profile (the hull's ctrl;
the tank through ``peer.set_speeds``, as ``peer.step_steer`` does), and samples the hull's pose.
"""

from __future__ import annotations

import importlib.util
import math
import sys
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

HERE = Path(__file__).resolve().parent
EXAMPLES = HERE.parent.parent / "examples"
MU, G = 0.9, 9.81
"""The friction coefficient of both vehicles (the paper's terrain; the tank's Coulomb) and gravity [m/s^2]."""


def load(name: str):
    """``<name>.py`` of this folder as the module ``surfacevel_<name>`` (tools/ is not a package)."""
    key = f"surfacevel_{name}"
    if key not in sys.modules:
        spec = importlib.util.spec_from_file_location(key, HERE / f"{name}.py")
        module = importlib.util.module_from_spec(spec)
        sys.modules[key] = module
        spec.loader.exec_module(module)
    return sys.modules[key]


peer = load("peer")


@dataclass
class Rig:
    """One vehicle ready to run: ``drive(right, left)`` sets its track speeds [m/s] for the next step."""

    model: mujoco.MjModel
    data: mujoco.MjData
    drive: object
    t0: float = 0.0
    """data.time at the manoeuvre's t = 0."""

    def __post_init__(self):
        # peer.yaw, peer.hull_axes and run read the hull's pose at qpos[0:7], its velocity at qvel[0:6]
        if self.model.jnt_type[0] != mujoco.mjtJoint.mjJNT_FREE or self.model.jnt_bodyid[0] != self.model.body("hull").id:
            raise ValueError("the model's first joint must be the hull's free joint")

    @property
    def weight(self) -> float:
        """m g [N] of the whole vehicle."""
        return float(self.model.body_mass.sum()) * G


def example_toml(example: str, **tables) -> tuple[dict, Path]:
    """examples/<example>.toml read as a dict with its tables replaced by ``tables``, and its path."""
    from trackforce.scenario.load import read_toml

    path = EXAMPLES / f"{example}.toml"
    toml = read_toml(path)
    toml.update(tables)
    return toml, path


def hull(example: str, **tables) -> Rig:
    """The paper vehicle's 3-D hull as examples/<example>.toml builds it (``prepare``), with its
    TOML tables replaced by ``tables`` (e.g. ``ground={"grade_deg": 20.0}``)."""
    import trackforce
    from trackforce.scenario.build import prepare
    from trackforce.scenario.load import parse_scenario

    trackforce.register()
    toml, path = example_toml(example, **tables)
    toml.setdefault("vehicle", {})["body"] = "3d"
    model, data, decl, _ = prepare(parse_scenario(toml, path))
    right, left = decl.actuators

    def drive(vr, vl):
        data.ctrl[right], data.ctrl[left] = vr, vl
    return Rig(model, data, drive)


def hull_on_bumps() -> Rig:
    """The 3-D hull of ``trackforce bench`` on ``mj.ground.bumps`` (bench3d.hull3d), at 3 m/s."""
    from trackforce import bench3d

    model, data = bench3d.hull3d(hfield=True)

    def drive(vr, vl):
        data.ctrl[:] = vr, vl
    return Rig(model, data, drive)


def tank(ground: dict | None = None, x: float = 0.0, vx: float = 0.0) -> Rig:
    """The surfacevel tank on a scenario's ``[ground]`` (None: the tank's floor; ``grade_deg``: its
    floor tilted, the tank on it at the origin; ``mjcf``: that file, relative to examples/;
    ``bumps``: ``mj.ground.bumps`` as bench3d makes it), at world x = ``x`` [m], settled
    ``peer.SETTLE_S`` at rest, then given the forward speed ``vx`` [m/s]."""
    from trackforce import bench3d
    from trackforce.mj import ground as grounds

    ground = ground or {}
    spec = mujoco.MjSpec.from_file(peer.XML)
    body = spec.body("hull")
    body.pos = [x, 0.0, 1.028]
    if "mjcf" in ground or "bumps" in ground:
        if "bumps" in ground:
            spec.delete(spec.geom("floor"))
            grounds.bumps(spec, **bench3d.HFIELD)
        else:
            grounds.merge(spec, EXAMPLES / ground["mjcf"])
        if any(g.type == mujoco.mjtGeom.mjGEOM_HFIELD for g in spec.worldbody.geoms):
            body.pos = [x, 0.0, 1.028 + peer.BUMPS["amplitude"] + 0.01]      # above the highest bump
    elif ground.get("grade_deg"):
        grounds.tilt(spec, ground["grade_deg"], 0.0)
        frame = grounds.slope_frame(ground["grade_deg"], 0.0)
        quat = np.zeros(4)
        mujoco.mju_mat2Quat(quat, frame.flatten())
        body.pos, body.quat = list(frame @ [x, 0.0, 1.028]), list(quat)
    for g in spec.worldbody.geoms:
        g.friction = [MU, 0.005, 0.0001]
    model = grounds.compile_quietly(spec)
    model.flg_surfacevel = 1
    data = mujoco.MjData(model)
    peer.set_speeds(model, data, 0.0, 0.0)
    mujoco.mj_step(model, data, nstep=int(round(peer.SETTLE_S / model.opt.timestep)))
    data.qvel[:3] += vx * peer.hull_axes(data)[:, 0]
    return Rig(model, data, lambda vr, vl: peer.set_speeds(model, data, vr, vl), float(data.time))


def run(rig: Rig, profile, duration: float, every: int = 10, forces: bool = False, into: dict | None = None) -> dict:
    """Step ``rig`` for ``duration`` [s], its track speeds from ``profile`` (time, right[, left]:
    piecewise linear; one row of speeds drives both tracks) set before every step. Returns arrays
    sampled every ``every`` steps: t [s], pos (n, 3) [m] and v (n, 3) [m/s] of the hull in the
    world, vel (n, 3) [m/s] in the hull frame, yaw [rad] (continuous), pitch (nose up), roll
    [rad], omega [rad/s] (about the hull's z axis); with ``forces`` every step's ncon and total
    normal force [N] (``fn``) at the times after the steps (``t_step``). ``into``: a result of
    ``run`` to continue (the run goes on from its rig's state; the arrays are extended)."""
    model, data = rig.model, rig.data
    left = profile[2] if len(profile) > 2 else profile[1]
    n = int(round(duration / model.opt.timestep))
    out = {k: [] for k in ("t", "pos", "v", "vel", "yaw", "pitch", "roll", "omega", "t_step", "ncon", "fn")}
    turned = 0.0 if into is None else float(into["yaw"][-1])
    last = peer.yaw(data)
    for k in range(n + 1):
        t = data.time - rig.t0
        if (k % every == 0 or k == n) and (k > 0 or into is None):
            axes = peer.hull_axes(data)
            now = peer.yaw(data)
            turned += math.remainder(now - last, 2 * math.pi)
            last = now
            for key, v in (("t", t), ("pos", data.qpos[:3].copy()), ("v", data.qvel[:3].copy()),
                           ("vel", axes.T @ data.qvel[:3]), ("yaw", turned), ("pitch", math.asin(axes[2, 0])),
                           ("roll", math.atan2(axes[2, 1], axes[2, 2])), ("omega", data.qvel[5])):
                out[key].append(v)
        if k == n:
            break
        rig.drive(np.interp(t, profile[0], profile[1]), np.interp(t, profile[0], left))
        mujoco.mj_step(model, data)
        if forces:
            out["t_step"].append(data.time - rig.t0)
            out["ncon"].append(data.ncon)
            out["fn"].append(peer.normal_force(model, data))
    res = {k: np.asarray(v) for k, v in out.items()}
    if into is not None:
        res = {k: np.concatenate([into[k], v]) if len(v) else into[k] for k, v in res.items()}
    return res


def _inside(r: dict, window) -> np.ndarray:
    return (r["t"] >= window[0]) & (r["t"] <= window[1])


def creep(r: dict, downhill, window) -> float:
    """Mean speed [mm/s] down the slope (``downhill``, a unit vector) over ``window`` (t0, t1)."""
    t, s = r["t"][_inside(r, window)], r["pos"][_inside(r, window)] @ downhill
    return 1e3 * (s[-1] - s[0]) / (t[-1] - t[0])


def acceleration(r: dict, downhill, window) -> float:
    """Acceleration [m/s^2] down the slope over ``window``: the slope of a line through the
    sampled velocities down it."""
    inside = _inside(r, window)
    return float(np.polyfit(r["t"][inside], r["v"][inside] @ downhill, 1)[0])
