"""What the engine plugin did for a vehicle, in words: ``status(model, data, prefix)``.

The compiled callbacks can only leave a ``layout.Status`` code in the state; this turns it into
one line with its likely cause and remedy, for users and for error messages.
"""

from __future__ import annotations

import mujoco


from ...physics.step import ROLLOVER_TIME
from .layout import INSTANCE_SUFFIX, PAR_SPROCKET, PAR_SUFFIX
from .params import errors
from .state import parameters, status_name

_MEANING = {
    "NOT_EVALUATED": "not evaluated since the MjData was made or reset (step it)",
    "OK": "ok",
    "ROLLOVER": (f"a track has carried no load for {ROLLOVER_TIME:g} s: the vehicle is rolling over "
                 f"(forces still applied)"),
    "DIVERGED": "the state or the forces diverged: no force applied",
    "NO_PARAMETERS": f"the model has no numeric <p>{PAR_SUFFIX} for this instance: no force (declare it with attach)",
    "STALE_PARAMETERS": ("the parameters were packed for another model (time step, gravity, hull mass or sizes "
                         "changed after compiling): no force; call trackforce.mj.plugin.refresh(model)"),
    "STATE_TOO_SMALL": ("plugin_state is smaller than the parameters need (a smaller time step or a longer "
                        "history than attach sized it for): no force; attach with the final time step"),
    "NO_STACK": "the mjData stack has no room for the scratch: no force; raise <size memory=...>",
}


def status(model: mujoco.MjModel, data: mujoco.MjData, prefix: str = "") -> str:
    """One line: the plugin's status for the vehicle under ``prefix`` after the last evaluation."""
    name = prefix + INSTANCE_SUFFIX
    instance = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_PLUGIN, name)
    if instance < 0:
        raise KeyError(f"the model has no trackforce plugin instance {name!r} (see trackforce.mj.plugin.attach)")
    code = status_name(model, data, prefix)
    skipped = _skipped_stage(model, prefix)
    if skipped:
        return f"{name}: NO FORCE: {skipped}"
    line = f"{name}: {code}: {_MEANING[code]}"
    error = errors.get(name) or errors.get(f"instance {instance}")
    if error:
        line += f" (packing the parameters failed: {error})"
    return line


def _skipped_stage(model: mujoco.MjModel, prefix: str) -> str:
    """Why MuJoCo never calls the vehicle's force stage, or "" (see ``callbacks``: the actuator
    stage for kinematic tracks, the passive stage for a drivetrain)."""
    flags = int(model.opt.disableflags)
    bit = mujoco.mjtDisableBit
    k = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_NUMERIC, prefix + PAR_SUFFIX)
    driven = k >= 0 and parameters(model, prefix)[PAR_SPROCKET] >= 0
    if driven and flags & bit.mjDSBL_SPRING and flags & bit.mjDSBL_DAMPER:
        return ("both spring and damper are disabled in <option><flag>, so MuJoCo skips the passive stage where "
                "a drivetrain's track forces are computed; enable either")
    if not driven and flags & bit.mjDSBL_ACTUATION:
        return ("actuation is disabled in <option><flag>, so MuJoCo skips the actuator stage where the track "
                "forces are computed; enable it")
    return ""
