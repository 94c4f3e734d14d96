"""The 3-D hull's figures of ``trackforce bench`` (issue 24), next to MuJoCo's own tracked vehicle.

    plugin3d_nstep_us           the paper vehicle's 3-D hull (MODEL.md section 13) on a flat floor,
                                mj_step(nstep), turning at ``bench.SPEEDS``
    surfacevel_nstep_us         MuJoCo's surfacevel tank of the same mass, tread and contact length
                                (tools/surfacevel), the same speeds
    plugin3d_hfield_nstep_us    the 3-D hull straight ahead at 3 m/s over the +-0.1 m, 1 m
                                egg-crate bumps of ``mj.ground.bumps`` (the heightfield check of
                                section 13)
    surfacevel_hfield_nstep_us  the tank on the same bumps, the same speed

On flat ground each case continues one run across its slices. On the bumps every slice starts
again from the same state, saved once 1 s into the run (each vehicle stays on the bumps however
many slices a bench takes).
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

import mujoco
import numpy as np

from .bench import SPEEDS, Case
from .mj import ground

HFIELD_SPEED = 3.0
"""[m/s] of both vehicles over the bumps."""
HFIELD = dict(amplitude=0.1, wavelength=1.0, length=60.0, width=20.0, cell=0.05)

PAIRED = {"plugin3d_nstep_us": "surfacevel_nstep_us", "plugin3d_hfield_nstep_us": "surfacevel_hfield_nstep_us"}
RATIOS = {
    "plugin3d_over_surfacevel": ("plugin3d_nstep_us", "surfacevel_nstep_us"),                        # <= 1.5
    "plugin3d_over_surfacevel_hfield": ("plugin3d_hfield_nstep_us", "surfacevel_hfield_nstep_us"),   # <= 1.2
}


def _peer():
    """tools/surfacevel/peer.py of a checkout (None in an installed wheel)."""
    path = Path(__file__).resolve().parent.parent / "tools" / "surfacevel" / "peer.py"
    if not path.is_file():
        return None
    spec = importlib.util.spec_from_file_location("surfacevel_peer", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _replay(model: mujoco.MjModel, data: mujoco.MjData, warm_steps: int) -> Case:
    """A case whose every slice starts from the state ``warm_steps`` steps into the run."""
    mujoco.mj_step(model, data, nstep=warm_steps)
    full = mujoco.mjtState.mjSTATE_FULLPHYSICS
    saved = np.empty(mujoco.mj_stateSize(model, full))
    mujoco.mj_getState(model, data, saved, full)
    warm = data.qacc_warmstart.copy()

    def step_n(n):
        mujoco.mj_setState(model, data, saved, full)
        data.qacc_warmstart[:] = warm
        mujoco.mj_step(model, data, nstep=n)
    return Case(step_n)


def hull3d(hfield: bool = False) -> tuple[mujoco.MjModel, mujoco.MjData]:
    """The paper vehicle's 3-D hull on a floor or on the bumps, driving (not yet stepped)."""
    from .mj.scene import add_vehicle

    spec = mujoco.MjSpec()
    spec.option.timestep = 0.001
    if hfield:
        ground.bumps(spec, **HFIELD)
    else:
        spec.worldbody.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 0.05])
    prefix = add_vehicle(spec, "paper", prefix="a/", body="3d", pos=(-25.0, 0.0) if hfield else (0.0, 0.0))
    if hfield:
        hull = spec.body(prefix + "hull")
        hull.pos = [hull.pos[0], 0.0, 1.028 + HFIELD["amplitude"]]
    model = spec.compile()
    data = mujoco.MjData(model)
    data.ctrl[:] = (HFIELD_SPEED, HFIELD_SPEED) if hfield else SPEEDS
    if hfield:
        data.qvel[0] = HFIELD_SPEED
    return model, data


def tank(peer, hfield: bool = False) -> tuple[mujoco.MjModel, mujoco.MjData]:
    model, data = peer.load("bumps" if hfield else "flat")
    speeds = (HFIELD_SPEED, HFIELD_SPEED) if hfield else SPEEDS
    peer.set_speeds(model, data, *speeds)
    return model, data


def makers() -> dict:
    """bench.run's makers of the 3-D figures (the tank's: None without tools/surfacevel)."""
    peer = _peer()
    return {
        "plugin3d_nstep_us": lambda: Case(_nstep(*hull3d())),
        "surfacevel_nstep_us": lambda: None if peer is None else Case(_nstep(*tank(peer))),
        "plugin3d_hfield_nstep_us": lambda: _replay(*hull3d(True), 1000),
        "surfacevel_hfield_nstep_us": lambda: None if peer is None else _replay(*tank(peer, True), 1000),
    }


def _nstep(model, data):
    return lambda n: mujoco.mj_step(model, data, nstep=n)
