"""A batch of tracked vehicles through MuJoCo's own multi-threaded rollout, forces by the plugin.

    python examples/rollout_batch.py --vehicles 300 --seconds 4 --threads 2

Every vehicle of the batch is the paper's vehicle (one model, one vehicle), started from rest
with its own constant track commands: a mean speed of 3 m/s and a track-speed difference spread
over [-1.5, 1.5] m/s. ``mujoco.rollout.rollout`` steps them on ``--threads`` threads with the
track forces inside ``mj_step`` (the engine plugin: no Python per step). It records only what
the plot needs: the hull's position from a ``framepos`` sensor (``state=None``; recording the
whole state would copy the track history, tens of kB, every step). The paths are written as an
SVG (``--out``).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import mujoco
import mujoco.rollout
import numpy as np

import trackforce
from trackforce import add_vehicle

HISTORY = 2.0   # [s] T_h: the longest contact window, and the state's size (history / timestep)
PREFIX = "v/"


def scene(dt: float) -> mujoco.MjModel:
    """The paper's vehicle on a floor, with the plugin and a sensor of the hull's position."""
    spec = mujoco.MjSpec()
    spec.option.timestep = dt
    spec.worldbody.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 0.05])
    add_vehicle(spec, "paper", prefix=PREFIX, history=HISTORY, sensor=False)
    spec.add_sensor(name="hull_pos", type=mujoco.mjtSensor.mjSENS_FRAMEPOS, objtype=mujoco.mjtObj.mjOBJ_BODY,
                    objname=PREFIX + "hull")
    return spec.compile()


def commands(n: int) -> np.ndarray:
    """(n, 2) right and left track speeds [m/s]: mean 3 m/s, differences evenly over [-1.5, 1.5]."""
    diff = np.linspace(-1.5, 1.5, n)
    return np.stack([3.0 + diff / 2, 3.0 - diff / 2], axis=1)


def run(model: mujoco.MjModel, speeds: np.ndarray, nstep: int, threads: int) -> np.ndarray:
    """Hull positions (nbatch, nstep, 3) [m] after each step, from rest at the origin."""
    nbatch = len(speeds)
    data = mujoco.MjData(model)
    full = mujoco.mjtState.mjSTATE_FULLPHYSICS
    start = np.empty(mujoco.mj_stateSize(model, full))
    mujoco.mj_getState(model, data, start, full)
    initial = np.ascontiguousarray(np.tile(start, (nbatch, 1)))
    control = np.ascontiguousarray(np.repeat(speeds[:, None, :], nstep, axis=1))
    sensordata = np.empty((nbatch, nstep, model.nsensordata))
    datas = [mujoco.MjData(model) for _ in range(threads)]
    mujoco.rollout.rollout([model] * nbatch, datas, initial, control, skip_checks=True, nstep=nstep,
                           state=None, sensordata=sensordata)
    return sensordata


def svg(paths: np.ndarray, speeds: np.ndarray) -> str:
    """The (x, y) paths as SVG polylines, coloured by the track-speed difference."""
    xy = paths[:, :, :2]
    lo, hi = xy.reshape(-1, 2).min(axis=0) - 1.0, xy.reshape(-1, 2).max(axis=0) + 1.0
    scale = 800.0 / max(hi - lo)
    diff = speeds[:, 0] - speeds[:, 1]
    lines = []
    for p, d in zip(xy[:, ::10], diff):
        u = (d - diff.min()) / max(np.ptp(diff), 1e-12)
        colour = f"rgb({int(255 * u)},60,{int(255 * (1 - u))})"
        pts = " ".join(f"{(x - lo[0]) * scale:.1f},{(hi[1] - y) * scale:.1f}" for x, y in p)
        lines.append(f'<polyline fill="none" stroke="{colour}" stroke-width="1" points="{pts}"/>')
    w, h = (hi - lo) * scale
    return (f'<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0f}" height="{h:.0f}">'
            f'<rect width="100%" height="100%" fill="white"/>{"".join(lines)}</svg>\n')


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--vehicles", type=int, default=300)
    ap.add_argument("--seconds", type=float, default=4.0)
    ap.add_argument("--timestep", type=float, default=0.001)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--out", type=Path, default=Path("results/rollout_paths.svg"))
    args = ap.parse_args()
    if not trackforce.register():
        raise SystemExit("rollout_batch: the engine plugin is not available (NUMBA_DISABLE_JIT is set)")
    model = scene(args.timestep)
    speeds = commands(args.vehicles)
    nstep = int(round(args.seconds / args.timestep))
    t0 = time.perf_counter()
    paths = run(model, speeds, nstep, args.threads)
    wall = time.perf_counter() - t0
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(svg(paths, speeds))
    print(f"{args.vehicles} vehicles x {nstep} steps on {args.threads} thread(s): {wall:.2f} s "
          f"({wall / (args.vehicles * nstep) * 1e6:.2f} us per vehicle-step); plugin_state "
          f"{model.npluginstate * 8} bytes per vehicle; paths in {args.out}")
    final = paths[:, -1, :2]
    print(f"final x from {final[:, 0].min():.2f} to {final[:, 0].max():.2f} m, "
          f"y from {final[:, 1].min():.2f} to {final[:, 1].max():.2f} m")


if __name__ == "__main__":
    main()
