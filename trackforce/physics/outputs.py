"""The per-step outputs of MODEL.md section 10 as one row of named columns (SCENARIO.md).

Row n holds the state at t_n and the forces and loads applied over the step from t_n to t_n+1.
``ax``, ``ay`` and ``omega_dot`` are the body-frame accelerations those track forces give the
hull, (sum Qx + R)/m, sum Qy/m and sum Mz/Iz (in a free run, exactly MuJoCo's); forces from
MuJoCo's own contacts (walls, crates) are not in them. ``beta`` and ``kappa`` (the direction
of travel and its rate of turn) are NaN, undefined, below ``V_DIRECTION`` (MODEL.md section 2,
Decision). ``status`` is the evaluation's ``step.STATUS_*``: 0 ok, 1 rolling over (a track
unloaded for ``step.ROLLOVER_TIME``), 2 diverged; in a MuJoCo model the force stage then writes
its own ``mj.plugin.layout.Status`` there (3 UNEVEN, a refusal's code: ``checks.mark_row``).
"""

from __future__ import annotations

import math

from numba import njit

from .layout import (G_F1, G_F2, G_FXB, G_FYB, G_LIFT1, G_LIFT2, G_MZ, G_R1, G_R2, G_STATUS, G_T, G_VT1, G_VT2, P_IZ,
                     P_MASS, P_SENSOR, P_X0, P_Y0, SHOE_LOAD, SHOE_MZ, SHOE_QX, SHOE_QY, SHOE_SLIP, shoe_adr, shoes_num)

BASE_COLUMNS = ("t", "x", "y", "yaw", "vx", "vy", "omega", "ax", "ay", "omega_dot", "speed", "beta", "kappa",
                "vt_right", "vt_left", "force_right", "force_left",
                "tension_front_right", "tension_rear_right", "tension_front_left", "tension_rear_left")
V_DIRECTION = 0.05
"""m/s: below this CoG speed the side-slip ``beta`` and the curvature ``kappa`` are NaN (MODEL.md
section 2): the direction of so slow a motion is a wall's rebound or the creep of the
regularised shear, noise that swings beta through +-pi."""
DIRECTION_COLUMNS = ("beta", "kappa")
"""The columns that are NaN (undefined) below ``V_DIRECTION``: [expect], the sweep's metrics
and a fit's residuals skip their undefined steps (SCENARIO.md)."""


_UNITS = (("t", "s"), ("x", "m"), ("y", "m"), ("yaw", "rad"), ("vx", "m/s"), ("vy", "m/s"), ("omega", "rad/s"),
          ("ax", "m/s²"), ("ay", "m/s²"), ("omega_dot", "rad/s²"), ("speed", "m/s"), ("beta", "rad"),
          ("kappa", "1/m"), ("vt_", "m/s"), ("force_", "N"), ("tension_", "N"), ("load_", "N"),
          ("sensor_", "m"), ("resistance_", "N"), ("liftoff_", ""), ("qx_", "N"), ("qy_", "N"), ("mz_", "N m"),
          ("slip_", "m"), ("sprocket_torque_", "N m"), ("power_", "W"), ("status", ""), ("z", "m"), ("roll", "rad"),
          ("pitch", "rad"), ("vz", "m/s"), ("deflection_", "m"), ("contact_", ""))
"""(column or column prefix, SI unit), SCENARIO.md's; "" for a count or a code."""


def unit(column: str) -> str:
    """The SI unit of an output column (SCENARIO.md), "" for counts and codes."""
    for name, u in _UNITS:
        if column == name or (name.endswith("_") and column.startswith(name)):
            return u
    raise KeyError(f"no output column {column!r}")


THREE_D_COLUMNS = ("z", "roll", "pitch", "vz", "sensor_z")
"""The 3-D hull's further columns (MODEL.md section 13), after the planar ones: the CoG's height
[m], the hull's roll and pitch [rad] (Z-Y-X angles: roll about x, right side down positive;
pitch about y, nose down positive), the CoG's hull-frame vertical velocity [m/s], the sensor's
height [m]; then per road wheel its suspension deflection ``deflection_<side>_<i>`` [m] (the
slide from its rest position, positive up towards the hull) and ``contact_<side>_<i>`` (1 while
it touches the ground)."""


def column_names(n_right: int, n_left: int, three_d: bool = False) -> list[str]:
    """Output columns in order: SCENARIO.md's required ones, then the optional ones it names
    (and the 3-D hull's, ``THREE_D_COLUMNS`` and per wheel)."""
    names = list(BASE_COLUMNS)
    names += [f"load_right_{i}" for i in range(1, n_right + 1)]
    names += [f"load_left_{i}" for i in range(1, n_left + 1)]
    names += ["sensor_x", "sensor_y", "resistance_right", "resistance_left", "liftoff_right", "liftoff_left"]
    for q in ("qx", "qy", "mz", "slip"):
        names += [f"{q}_right_{i}" for i in range(1, n_right + 1)]
        names += [f"{q}_left_{i}" for i in range(1, n_left + 1)]
    names += ["sprocket_torque_right", "sprocket_torque_left", "power_right", "power_left", "status"]
    if three_d:
        names += list(THREE_D_COLUMNS)
        for q in ("deflection", "contact"):
            names += [f"{q}_right_{i}" for i in range(1, n_right + 1)]
            names += [f"{q}_left_{i}" for i in range(1, n_left + 1)]
    return names


def column_count(n_right: int, n_left: int, three_d: bool = False) -> int:
    base = len(BASE_COLUMNS) + 5 * (n_right + n_left) + 11
    return base + (len(THREE_D_COLUMNS) + 2 * (n_right + n_left) if three_d else 0)


@njit(cache=True, error_model="numpy")
def write_row(par, diag, row, t, x, y, psi, vx, vy, om, r_s):
    """Fill ``row`` (``column_names`` order) from the state at t and the evaluation in ``diag``."""
    ntot = shoes_num(par)
    m, iz = par[P_MASS], par[P_IZ]
    ax = diag[G_FXB] / m
    ay = diag[G_FYB] / m
    v = math.sqrt(vx * vx + vy * vy)
    if v < V_DIRECTION:
        beta = math.nan
        kappa = math.nan
    else:
        beta = math.atan2(vy, vx)
        kappa = (vx * ay - vy * ax) / (v * v * v)
    c, s = math.cos(psi), math.sin(psi)
    x += par[P_X0]
    y += par[P_Y0]
    vals = (t, x, y, psi, vx, vy, om, ax, ay, diag[G_MZ] / iz, v, beta, kappa,
            diag[G_VT1], diag[G_VT2], diag[G_F1], diag[G_F2])
    k = 0
    for val in vals:
        row[k] = val
        k += 1
    for i in range(4):
        row[k] = diag[G_T + i]
        k += 1
    loads = shoe_adr(par, SHOE_LOAD)
    for i in range(ntot):
        row[k] = diag[loads + i]
        k += 1
    sx, sy = par[P_SENSOR], par[P_SENSOR + 1]
    row[k] = x + c * sx - s * sy
    row[k + 1] = y + s * sx + c * sy
    row[k + 2] = diag[G_R1]
    row[k + 3] = diag[G_R2]
    row[k + 4] = diag[G_LIFT1]
    row[k + 5] = diag[G_LIFT2]
    k += 6
    for block in (SHOE_QX, SHOE_QY, SHOE_MZ, SHOE_SLIP):
        o = shoe_adr(par, block)
        for i in range(ntot):
            row[k] = diag[o + i]
            k += 1
    row[k] = r_s * diag[G_F1]
    row[k + 1] = r_s * diag[G_F2]
    row[k + 2] = diag[G_F1] * diag[G_VT1]
    row[k + 3] = diag[G_F2] * diag[G_VT2]
    row[k + 4] = diag[G_STATUS]


@njit(cache=True, error_model="numpy")
def write_row_3d(par, diag, row, t, x, y, z, yaw, roll, pitch, vx, vy, vz, om, r_s, sx, sy, sz, deflection):
    """The 3-D hull's row (``column_names(..., three_d=True)``): the planar columns at the CoG's
    ground position (x, y) [m] and continuous heading ``yaw`` [rad], with the hull-frame velocity
    (vx, vy) [m/s] and yaw rate ``om`` [rad/s], the sensor at its ground position (sx, sy); then
    z, roll, pitch [m, rad], vz [m/s], the sensor's height sz [m], each wheel's suspension
    deflection (``deflection``: ntot values [m]) and whether it touches the ground (its load > 0)."""
    ntot = shoes_num(par)
    write_row(par, diag, row, t, x - par[P_X0], y - par[P_Y0], yaw, vx, vy, om, r_s)
    k = len(BASE_COLUMNS) + ntot                     # sensor_x, sensor_y
    row[k] = sx
    row[k + 1] = sy
    k = len(BASE_COLUMNS) + 5 * ntot + 11           # after the planar columns
    row[k] = z
    row[k + 1] = roll
    row[k + 2] = pitch
    row[k + 3] = vz
    row[k + 4] = sz
    k += len(THREE_D_COLUMNS)
    loads = shoe_adr(par, SHOE_LOAD)
    for i in range(ntot):
        row[k + i] = deflection[i]
        row[k + ntot + i] = 1.0 if diag[loads + i] > 0.0 else 0.0
