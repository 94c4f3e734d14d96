"""What the force stage did for a vehicle, in words: ``status(model, data, prefix)``.

The compiled callbacks can only leave a ``layout.Status`` code in the state (and, with it, in
the sensor and the row's ``status`` column); this turns it into one line: the status word, then,
when there is one, why and what to do. A refusal's reason is read from the model itself: what
changed since packing (``watch.changes``), or why packing fails (``params.packing_error``).
"""

from __future__ import annotations

import mujoco

from ...physics.step import ROLLOVER_TIME
from .layout import (INSTANCE_SUFFIX, PAR_CONTACT_NUM, PAR_HEADER, PAR_SPROCKET, PAR_SUFFIX, ST_STATUS, ST_UNEVEN_GEOM, ST_UNEVEN_TIME,
                     Status)
from .mjplugin import DSBL_3D, DSBL_ACTUATION, DSBL_DAMPER, DSBL_SPRING
from .params import packing_error
from .uneven import UNEVEN_NORMAL_DEG
from .state import parameters, vehicle_state
from .watch import changes

_WHY = {
    "ROLLOVER": (f"a track has carried no load for {ROLLOVER_TIME:g} s: the vehicle is rolling over "
                 f"(forces still applied)"),
    "DIVERGED": "the state or the forces diverged: no force applied",
    "UNEVEN": ("{uneven}: the planar model assumes flat, level ground and meets a slope or a step as a wall "
               "(forces still applied, as on flat ground); declare the vehicle with body=\"3d\" (add_vehicle(..., "
               "body=\"3d\"), [vehicle] body = \"3d\"; MODEL.md section 13)"),
    "PENDING": "not evaluated since the MjData was made or reset (step it)",
    "UNPACKED": f"the model has no packed numeric <p>{PAR_SUFFIX} for this vehicle: no force (declare it with attach)",
    "STALE": ("the model changed after the parameters were packed{changed}: no force; call "
              "trackforce.mj.plugin.refresh(model) or make a new MjData to pack them for the model as it is"),
    "INVALID": "the parameters cannot be packed from the model: {error}; no force",
    "GRAVITY": "{error}",
    "UNDERSIZED": ("the state is smaller than the parameters need (a smaller time step or a longer "
                   "history than attach sized it for): no force; attach with the final time step"),
    "NOSTACK": "the mjData stack has no room for the scratch: no force; raise <size memory=...>",
    "SKIPPED": "{skipped}",
}


def status_code(model: mujoco.MjModel, data: mujoco.MjData, prefix: str = "") -> int:
    """The vehicle's ``layout.Status`` after the last evaluation: the sensor's last value, the
    row's ``status`` column (SKIPPED as soon as the model's flags skip the vehicle's stage)."""
    if _skipped_stage(model, prefix):
        return Status.SKIPPED
    return int(vehicle_state(model, data, prefix)[ST_STATUS])


def status(model: mujoco.MjModel, data: mujoco.MjData, prefix: str = "") -> str:
    """One line: ``<p>tf_plugin: WORD`` for the vehicle under ``prefix`` after the last evaluation
    (``OK``), and, for any other status, why and what to do."""
    word = Status._fields[status_code(model, data, prefix)]
    name = prefix + INSTANCE_SUFFIX
    if word == "OK":
        return f"{name}: OK"
    block = parameters(model, prefix)
    changed = changes(model, block) if block.size > PAR_HEADER else []
    since = f" ({'; '.join(changed)})" if changed else " (packed again since then: the next step applies force)"
    why = _WHY[word].format(changed=since,
                            error=packing_error(model, prefix) or "(it packs now: call refresh(model))",
                            skipped=_skipped_stage(model, prefix), uneven=uneven_contact_text(model, data, prefix))
    return f"{name}: {word}: {why}"


def uneven_contact_text(model: mujoco.MjModel, data: mujoco.MjData, prefix: str = "") -> str:
    """Where and when the planar hull first touched a slope or a step since the MjData was made
    or reset (``uneven``), or "" if it has not."""
    st = vehicle_state(model, data, prefix)
    if len(st) <= ST_UNEVEN_TIME or st[ST_UNEVEN_GEOM] <= 0:
        return ""
    geom = int(st[ST_UNEVEN_GEOM]) - 1
    name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, geom) if geom < model.ngeom else None
    what = f"geom {name!r}" if name else f"geom {geom}"
    return (f"the hull touches a slope or a step ({what}, first at t = {st[ST_UNEVEN_TIME]:.3f} s: a contact "
            f"normal within {UNEVEN_NORMAL_DEG:g} deg of vertical, or an obstacle whose top is below the CoG)")


def _skipped_stage(model: mujoco.MjModel, prefix: str) -> str:
    """Why MuJoCo never calls the vehicle's force stage, or "" (see ``callbacks``: the actuator
    stage for kinematic tracks, the passive stage for a drivetrain)."""
    if mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_PLUGIN, prefix + INSTANCE_SUFFIX) < 0:
        return ""                      # the debug path calls the force stage itself
    k = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_NUMERIC, prefix + PAR_SUFFIX)
    driven = k >= 0 and parameters(model, prefix)[PAR_SPROCKET] >= 0
    flags = int(model.opt.disableflags)
    blind = [name for name, bit in DSBL_3D.items() if flags & bit]
    if k >= 0 and blind and parameters(model, prefix)[PAR_CONTACT_NUM] > 0:
        flags_text = ", ".join(f'{n}="disable"' for n in blind)
        return (f"{' and '.join(blind)} disabled in <option><flag> ({flags_text}): "
                f"a 3-D hull stands on MuJoCo's contacts and their constraint forces, sprung by its joints' springs "
                f"and dampers (MODEL.md section 13): no force; enable {'them' if len(blind) > 1 else 'it'}")
    if driven and flags & DSBL_SPRING and flags & DSBL_DAMPER:
        return ("both spring and damper are disabled in <option><flag>, so MuJoCo skips the passive stage where "
                "a drivetrain's track forces are computed: no force; enable either")
    if not driven and flags & DSBL_ACTUATION:
        return ("actuation is disabled in <option><flag>, so MuJoCo skips the actuator stage where the track "
                "forces are computed: no force; enable it")
    return ""
