"""Two tracked vehicles in a scene with a wall and a free crate, stepped by plain mujoco.mj_step.

    python examples/scene_two_vehicles.py --duration 12 --rrd two_vehicles.rrd
    python examples/scene_two_vehicles.py --viewer          # with a display: the MuJoCo viewer

``import trackforce`` registers the engine plugin and ``add_vehicle`` gives each vehicle its
instance, so the track forces act inside ``mujoco.mj_step``: the loop below only sets the track
speeds (ctrl, before the step) and steps. ``Tracks`` is used to read the outputs.

Vehicle "a/" drives a left-turning arc and shoves the free crate aside; vehicle "b/" drives straight into the
wall and stops there (the hull's collision box meets the wall through MuJoCo's own contacts;
the tracks never touch the floor, trackforce replaces that contact). The hull box's bottom is
0.45 m above the ground, so lower obstacles pass under it. Headless by default; with
``--viewer`` it runs under ``mujoco.viewer.launch_passive`` (needs a display), paced to real
time; a mouse drag on a hull (Ctrl + right button) pushes it on top of the track forces.
"""

from __future__ import annotations

import argparse
import time

import mujoco
import numpy as np

import trackforce


def build_scene() -> mujoco.MjModel:
    spec = mujoco.MjSpec()
    spec.option.timestep = 0.001          # set before add_vehicle: the plugin is sized for it
    spec.worldbody.add_light(pos=[0, 0, 20], dir=[0, 0, -1])
    spec.worldbody.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 0.05],
                            rgba=[0.3, 0.32, 0.3, 1])
    spec.worldbody.add_geom(name="wall", type=mujoco.mjtGeom.mjGEOM_BOX, pos=[25.0, 12.0, 1.0],
                            size=[0.3, 6.0, 1.0], rgba=[0.6, 0.5, 0.4, 1])
    crate = spec.worldbody.add_body(name="crate", pos=[12.5, 5.5, 0.75])
    crate.add_freejoint()
    crate.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.75, 0.75, 0.75], mass=400.0,
                   rgba=[0.7, 0.5, 0.2, 1])
    trackforce.add_vehicle(spec, "paper", prefix="a/", pos=(0.0, 0.0), yaw_deg=0.0)
    trackforce.add_vehicle(spec, "paper", prefix="b/", pos=(0.0, 12.0), yaw_deg=0.0)
    return spec.compile()


def commands(t: float) -> dict[str, tuple[float, float]]:
    """Track speeds (right, left) [m/s] of each vehicle at time t [s]."""
    ramp = min(t / 2.0, 1.0)
    return {"a/": (4.0 * ramp, 3.2 * ramp),    # right faster: a left turn
            "b/": (4.0 * ramp, 4.0 * ramp)}    # straight at the wall


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=12.0, help="simulated seconds (default 12)")
    ap.add_argument("--rrd", help="write a rerun recording of both vehicles and the crate")
    ap.add_argument("--viewer", action="store_true", help="show the MuJoCo viewer (needs a display)")
    args = ap.parse_args(argv)

    model = build_scene()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)          # poses (xpos, xquat) for the first logged row
    tracks = trackforce.Tracks(model)
    acts = {p: (model.actuator(p + "track_right").id, model.actuator(p + "track_left").id) for p in tracks.prefixes}
    crate = model.body("crate").id
    rec = None
    if args.rrd:
        from trackforce.record import SceneRecording, geometries_of
        rec = SceneRecording(args.rrd, geometries_of(tracks))
        rec.log_static_box("wall", center=[25.0, 12.0, 1.0], half_sizes=[0.3, 6.0, 1.0])
    crate_t, crate_pos, crate_quat = [], [], []
    steps = int(round(args.duration / model.opt.timestep))
    log_every = max(1, int(round(0.02 / model.opt.timestep)))

    viewer = None
    if args.viewer:
        from mujoco import viewer as mjviewer
        viewer = mjviewer.launch_passive(model, data)
    wall0 = time.perf_counter()
    for n in range(steps + 1):
        for p, (vr, vl) in commands(data.time).items():
            data.ctrl[acts[p][0]], data.ctrl[acts[p][1]] = vr, vl
        if rec is not None and n % log_every == 0:
            rec.append_all(data.time, {p: tracks.outputs(data, p) for p in tracks.prefixes})
            crate_t.append(data.time)
            crate_pos.append(data.xpos[crate].copy())
            crate_quat.append(data.xquat[crate].copy())
        if n == steps:
            break
        mujoco.mj_step(model, data)
        if not (np.all(np.isfinite(data.qpos)) and np.all(np.isfinite(data.qvel))):
            raise SystemExit(f"non-finite state at t = {data.time:.3f} s")
        if viewer is not None:
            if not viewer.is_running():
                break
            viewer.sync()
            ahead = data.time - (time.perf_counter() - wall0)    # real time: wait for the clock
            if ahead > 0.0:
                time.sleep(ahead)
    if rec is not None:
        rec.log_box_poses("crate", crate_t, np.array(crate_pos), np.array(crate_quat), half_sizes=[0.75, 0.75, 0.75])
        rec.close()
    for p in tracks.prefixes:
        o = tracks.outputs(data, p)
        print(f"{p}: x={o['x']:.2f} m y={o['y']:.2f} m yaw={np.degrees(o['yaw']):.1f} deg vx={o['vx']:.2f} m/s")
    print(f"crate at ({data.xpos[crate][0]:.2f}, {data.xpos[crate][1]:.2f}) m; "
          f"{args.duration:g} s in {time.perf_counter() - wall0:.2f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
