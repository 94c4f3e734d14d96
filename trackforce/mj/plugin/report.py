"""What the engine plugin did for a vehicle, in words: ``status(model, data, prefix)``.

The compiled callbacks can only leave a ``layout.Status`` code in the state (and, with it, in
the sensor and the row's ``status`` column); this turns it into one line: the status word, then,
when there is one, why and what to do. A refusal's reason is read from the model itself: what
changed since packing (``watch.changes``), or why packing fails (``params.packing_error``).
"""

from __future__ import annotations

import mujoco
import numpy as np

from ...physics.step import ROLLOVER_TIME
from .layout import INSTANCE_SUFFIX, PAR_HEADER, PAR_SUFFIX, STATE_HEADER, Par, State, Status
from .mjplugin import DSBL_ACTUATION, DSBL_DAMPER, DSBL_SPRING
from .params import block_of, packing_error
from .watch import changes

_WHY = {
    "ROLLOVER": f"a track has carried no load for {ROLLOVER_TIME:g} s: the vehicle is rolling over (forces still applied)",
    "DIVERGED": "the state or the forces diverged: no force applied",
    "PENDING": "not evaluated since the MjData was made or reset (step it)",
    "UNPACKED": f"the model has no packed numeric <p>{PAR_SUFFIX} for this instance: no force (declare it with attach)",
    "STALE": ("the model changed after the parameters were packed{changed}: no force; call "
              "trackforce.mj.plugin.refresh(model) or make a new MjData to pack them for the model as it is"),
    "INVALID": "the parameters cannot be packed from the model: {error}; no force",
    "GRAVITY": "{error}",
    "UNDERSIZED": ("plugin_state is smaller than the parameters need (a smaller time step or a longer "
                   "history than attach sized it for): no force; attach with the final time step"),
    "NOSTACK": "the mjData stack has no room for the scratch: no force; raise <size memory=...>",
    "SKIPPED": "{skipped}",
}


def status_code(model: mujoco.MjModel, data: mujoco.MjData, prefix: str = "") -> int:
    """The vehicle's ``layout.Status`` after the last evaluation: the sensor's last value, the
    row's ``status`` column (SKIPPED as soon as the model's flags skip the vehicle's stage)."""
    instance = _instance(model, prefix)
    if _skipped_stage(model, prefix):
        return Status.SKIPPED
    return int(data.plugin_state[model.plugin_stateadr[instance] + State.STATUS])


def status(model: mujoco.MjModel, data: mujoco.MjData, prefix: str = "") -> str:
    """One line: ``<p>tf_plugin: WORD`` for the vehicle under ``prefix`` after the last evaluation
    (``OK``), and, for any other status, why and what to do."""
    word = Status._fields[status_code(model, data, prefix)]
    name = prefix + INSTANCE_SUFFIX
    if word == "OK":
        return f"{name}: OK"
    block = block_of(model, prefix)
    changed = changes(model, block) if block.size > PAR_HEADER else []
    since = f" ({'; '.join(changed)})" if changed else " (packed again since then: the next step applies force)"
    why = _WHY[word].format(changed=since,
                            error=packing_error(model, prefix) or "(it packs now: call refresh(model))",
                            skipped=_skipped_stage(model, prefix))
    return f"{name}: {word}: {why}"


def _instance(model: mujoco.MjModel, prefix: str) -> int:
    name = prefix + INSTANCE_SUFFIX
    instance = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_PLUGIN, name)
    if instance < 0:
        raise KeyError(f"the model has no trackforce plugin instance {name!r} (see trackforce.mj.plugin.attach)")
    return instance


def _skipped_stage(model: mujoco.MjModel, prefix: str) -> str:
    """Why MuJoCo never calls the vehicle's force stage, or "" (see ``callbacks``: the actuator
    stage for kinematic tracks, the passive stage for a drivetrain)."""
    k = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_NUMERIC, prefix + PAR_SUFFIX)
    driven = k >= 0 and model.numeric_data[model.numeric_adr[k] + Par.SPROCKET_RIGHT] >= 0
    flags = int(model.opt.disableflags)
    if driven and flags & DSBL_SPRING and flags & DSBL_DAMPER:
        return ("both spring and damper are disabled in <option><flag>, so MuJoCo skips the passive stage where "
                "a drivetrain's track forces are computed: no force; enable either")
    if not driven and flags & DSBL_ACTUATION:
        return ("actuation is disabled in <option><flag>, so MuJoCo skips the actuator stage where the track "
                "forces are computed: no force; enable it")
    return ""


def history_state(model: mujoco.MjModel, data: mujoco.MjData, prefix: str = "") -> np.ndarray:
    """The vehicle's track history (``physics.history``'s state, slots ``physics.layout.S_*``)
    inside ``data.plugin_state``: a view, for inspection (e.g. ``S_COUNT``, the steps committed)."""
    instance = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_PLUGIN, prefix + INSTANCE_SUFFIX)
    k = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_NUMERIC, prefix + PAR_SUFFIX)
    if instance < 0 or k < 0:
        raise KeyError(f"the model has no trackforce plugin instance {prefix + INSTANCE_SUFFIX!r}")
    head = model.numeric_data[model.numeric_adr[k]:]
    start = int(model.plugin_stateadr[instance]) + STATE_HEADER + int(head[Par.ROW_NUM])
    return data.plugin_state[start:start + int(head[Par.HISTORY_NUM])]
