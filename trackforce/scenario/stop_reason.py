"""Why a run stopped early (exit status 3), in a line or two: when, what, the likely cause."""

from __future__ import annotations

import math

import mujoco
import numpy as np

from ..mj.stepping import STOP_MUJOCO_WARNING, STOP_ROLLOVER, Stepping
from ..physics import step


def stop_reason(stepping: Stepping, data, names: list[str], block: np.ndarray, bad: int) -> str:
    """What stopped a run (``Stepping.stopped``), the quantity and the likely cause, in a line or two."""
    if stepping.stopped == STOP_MUJOCO_WARNING:
        kinds = [k for k in range(len(data.warning)) if data.warning[k].number > 0]
        text = "; ".join(mujoco.mju_warningText(k, data.warning[k].lastinfo) for k in kinds) or "a warning"
        w = mujoco.mjtWarning
        if set(kinds) <= {int(w.mjWARN_CONTACTFULL), int(w.mjWARN_CNSTRFULL)}:
            cause = "more contacts than MuJoCo's buffers hold: give the scene more memory (<size memory=...>)"
        elif int(w.mjWARN_BADCTRL) in kinds:
            cause = "an input (ctrl) that is NaN, infinite or huge"
        else:
            cause = ("the simulation diverged (a time step too large for this vehicle, or an initial "
                     "state or input beyond physical ranges)")
        return f"MuJoCo warned: {text}\nlikely cause: {cause}"
    # The row of the step that stopped (the rows handed back end before it).
    row = dict(zip(names, stepping.stopped_row(bad).tolist()))
    if stepping.stopped == STOP_ROLLOVER:
        side = "right" if row["liftoff_right"] == stepping.decl.vehicle.right.n else "left"
        return (f"the vehicle is rolling over: the {side} track has carried no load for "
                f"{step.ROLLOVER_TIME:g} s (MODEL.md section 8), which this planar model does not cover;\n"
                f"likely cause: a turn too sharp or too fast for the track width and CoG height")
    vx, vy, om = row["vx"], row["vy"], row["omega"]
    qx, qy, qyaw = row["x"], row["y"], row["yaw"]
    if not all(math.isfinite(row[k]) for k in ("vt_right", "vt_left")):
        return ("the track speeds are NaN or infinite;\nlikely cause: an input (ctrl of the track "
                "actuators) that is NaN or infinite")
    if not all(math.isfinite(v) for v in (vx, vy, om, qx, qy, qyaw)):
        what = "the hull state is NaN or infinite"
    elif not all(math.isfinite(row[k]) for k in ("force_right", "force_left", "ax", "ay", "omega_dot")):
        what = "the track forces are NaN or infinite"
    elif math.hypot(vx, vy) > step.DIVERGED_SPEED:
        what = f"the hull speed is {math.hypot(vx, vy):.3g} m/s (> {step.DIVERGED_SPEED:g} m/s)"
    elif abs(om) > step.DIVERGED_YAW_RATE:
        what = f"the yaw rate is {om:.3g} rad/s (> {step.DIVERGED_YAW_RATE:g} rad/s)"
    else:
        what = f"the hull pose (x, y, yaw) = ({qx:.3g}, {qy:.3g}, {qyaw:.3g}) is beyond {step.DIVERGED_POSITION:g}"
    return (f"the simulation diverged: {what};\nlikely cause: a time step too large for this vehicle, "
            f"or an initial state or input beyond physical ranges")
