"""The vocabulary of a scenario file (SCENARIO.md): its tables, their keys and the words keys take.

:data:`KEYS` lists every table and the keys it may hold; :func:`unknown_key` words the message
for a key that is not there (a close spelling, or the table where the key belongs).
"""

from __future__ import annotations

import difflib
from typing import Any

from trackforce.physics.params import SLIP_MODELS

__all__ = ["BODIES", "DRIVETRAINS", "INPUT_COLUMNS", "INPUT_UNITS", "KEYS", "SLIP_MODELS", "SPEED_UNITS",
           "TORQUE_UNIT", "unknown_key"]

BODIES = ("planar", "3d")
"""[vehicle] body values: the planar hull (MODEL.md section 9) or the 3-D hull (section 13)."""
SUSPENSION_KEYS = ("suspension_stiffness", "suspension_damping", "suspension_travel", "wheel_radius", "wheel_mass")
"""[vehicle] keys of the 3-D body's running gear (MODEL.md section 13)."""
DRIVETRAINS = ("kinematic", "servo", "torque")
"""[vehicle] drivetrain values (MODEL.md section 9a)."""
SPEED_UNITS = ("m/s", "km/h", "rad/s", "rpm")
"""[input] units of the kinematic and servo drivetrains (track or sprocket speeds)."""
TORQUE_UNIT = "N m"
"""[input] unit of the torque drivetrain (sprocket torque)."""
INPUT_UNITS = SPEED_UNITS + (TORQUE_UNIT,)
INPUT_COLUMNS = ("time", "right", "left")
"""The [input] arrays, and the columns an [input] csv must have."""

_TRACK_KEYS = ("y", "wheel_x", "approach_angle_deg", "departure_angle_deg")

KEYS: dict[str, tuple[str, ...]] = {
    "": ("run", "vehicle", "terrain", "ground", "model", "initial", "input", "output", "expect"),
    "run": ("duration", "timestep"),
    "vehicle": ("model", "mass", "yaw_inertia", "cog_height", "pretension", "shoe_length",
                "shoe_width", "cells", "sprocket_radius", "drivetrain", "sprocket_inertia",
                "servo_gain", "torque_limit", "right", "left", "body") + SUSPENSION_KEYS,
    "vehicle.right": _TRACK_KEYS,
    "vehicle.left": _TRACK_KEYS,
    "terrain": ("friction", "shear_modulus", "motion_resistance"),
    "ground": ("grade_deg", "cross_slope_deg", "mjcf", "terrain"),
    "model": ("slip", "slip_speed_eps", "history", "load_iterations"),
    "initial": ("x", "y", "yaw_deg", "vx", "vy", "omega"),
    "input": INPUT_COLUMNS + ("unit", "csv"),
    "output": ("sensor", "rate"),
    "expect": ("final", "max", "min"),
}
"""Every table and the keys it may hold; "" is the top level. [expect.final|max|min] hold
column names, which are known only with the vehicle (``tables.check_expect_columns``);
[ground.terrain] holds ground geom names, each a table of [terrain]'s keys."""


def unknown_key(key: str, value: Any, dotted: str) -> str:
    """The message for ``key`` (holding ``value``) found in table ``dotted``, which has no such
    key: a close spelling, the table it belongs in, or the keys the table has."""
    allowed = KEYS[dotted]
    kind = "table" if isinstance(value, dict) else "key"
    close = difflib.get_close_matches(key, allowed, n=1)
    if close:
        return f"unknown {kind} '{key}'; did you mean '{close[0]}'?"
    if dotted == "expect":
        return (f"unknown key '{key}'; columns go in [expect.final], [expect.max] or "
                "[expect.min]")
    homes = [t for t, keys in KEYS.items() if t and t != dotted and key in keys]
    if homes:
        return f"unknown {kind} '{key}'; it belongs in " + " or ".join(f"[{t}]" for t in homes)
    if isinstance(value, dict):
        tables = [k for k in allowed
                  if (f"{dotted}.{k}" if dotted else k) in KEYS or dotted == "expect"]
        if tables:
            full = [f"[{dotted}.{k}]" if dotted else f"[{k}]" for k in tables]
            return f"unknown table '{key}'; the tables here are {', '.join(full)}"
    return f"unknown {kind} '{key}'; the keys here are {', '.join(allowed)}"
