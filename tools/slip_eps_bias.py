"""The bias of the default v_eps on steady turns, for every built-in vehicle (docs/MODEL.md, section 6 notes).

    PYTHONPATH=. python tools/slip_eps_bias.py [--vehicles paper,m113,ugv] [--quick]

Each vehicle turns steadily at its own speeds (``SPEEDS``: the track speeds v -/+ omega_c B/2 for a
commanded yaw rate omega_c) from rest at its scene's time step with the default v_eps, and again with
v_eps at a twentieth of it and a time step short enough for that v_eps to be the default (1.5 v_min
below it): the v_eps -> 0 limit, within (1/20)^2 of the bias. The table gives the steady yaw rate
(mean over the last 20 % of the run) of both and their relative difference.
"""

from __future__ import annotations

import argparse
import math

import numpy as np

SPEEDS = {
    "paper": ((2.0, 5.0, 8.0), (0.15, 0.3, 0.6), 12.0),
    "m113": ((2.0, 5.0, 8.0), (0.15, 0.3, 0.6), 12.0),
    "ugv": ((0.2, 0.4, 0.8), (0.15, 0.3, 0.6), 4.0),
}
"""name -> (speeds v [m/s], commanded yaw rates omega_c [rad/s], run length [s])."""


def steady_yaw_rate(name: str, v: float, w: float, duration: float, dt: float | None = None, eps: float | None = None):
    from trackforce.scenario.load import parse_scenario
    from trackforce.scenario.runner import run_scenario

    tread = _tread(name)
    data = {"run": {"duration": duration}, "vehicle": {"model": name},
            "input": {"time": [0.0], "right": [v + 0.5 * w * tread], "left": [v - 0.5 * w * tread]},
            "output": {"rate": 10.0}}
    if dt is not None:
        data["run"]["timestep"] = dt
    if eps is not None:
        data["model"] = {"slip_speed_eps": eps}
    cols = run_scenario(parse_scenario(data)).columns
    n = len(cols["omega"])
    return float(np.mean(cols["omega"][int(0.8 * n):]))


def _tread(name: str) -> float:
    import mujoco

    from trackforce.mj import declare
    from trackforce.mj.vehicles import scene_path

    return declare.read_vehicle(mujoco.MjModel.from_xml_path(str(scene_path(name)))).vehicle.tread


def defaults(name: str):
    """(dt, v_eps, v_min, floor) of the vehicle at its scene's step, on its own terrain."""
    import mujoco

    from trackforce.mj import declare
    from trackforce.mj.vehicles import scene_path
    from trackforce.physics.stability import default_slip_speed_eps, slip_speed_floor, stability_speed

    model = mujoco.MjModel.from_xml_path(str(scene_path(name)))
    d = declare.read_vehicle(model)
    dt = float(model.opt.timestep)
    return (dt, default_slip_speed_eps(d.vehicle, d.terrain, dt), stability_speed(d.vehicle, d.terrain, dt),
            slip_speed_floor(d.vehicle))


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--vehicles", default=",".join(SPEEDS))
    p.add_argument("--quick", action="store_true", help="the mildest turn at each speed only")
    args = p.parse_args()
    print("| vehicle | v [m/s] | omega_c [rad/s] | v_eps [m/s] | omega [rad/s] | limit [rad/s] | bias |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for name in args.vehicles.split(","):
        dt, eps, vmin, floor = defaults(name)
        speeds, rates, duration = SPEEDS[name]
        ref_eps = eps / 20.0
        ref_dt = dt * ref_eps / (1.5 * vmin) if 1.5 * vmin > ref_eps else dt
        ref_dt = 1.0 / math.ceil(1.0 / ref_dt)
        for v in speeds:
            for w in rates[:1] if args.quick else rates:
                got = steady_yaw_rate(name, v, w, duration)
                lim = steady_yaw_rate(name, v, w, duration, dt=ref_dt, eps=ref_eps)
                print(f"| {name} | {v:g} | {w:g} | {eps:.3g} | {got:.5f} | {lim:.5f} | {100 * (got / lim - 1):+.2f} % |",
                      flush=True)


if __name__ == "__main__":
    main()
