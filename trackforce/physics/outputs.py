"""The per-step outputs of MODEL.md section 10 as one row of named columns (SCENARIO.md).

Row n holds the state at t_n and the forces and loads applied over the step from t_n to t_n+1.
``ax``, ``ay`` and ``omega_dot`` are the body-frame accelerations those track forces give the
hull, (sum Qx + R)/m, sum Qy/m and sum Mz/Iz (in a free run, exactly MuJoCo's); forces from
MuJoCo's own contacts (walls, crates) are not in them. ``beta`` and ``kappa`` are 0 below
V = 1 mm/s (MODEL.md section 2). ``status`` is the evaluation's ``step.STATUS_*``: 0 ok, 1 rolling
over (a track unloaded for ``step.ROLLOVER_TIME``), 2 diverged.
"""

from __future__ import annotations

import math

from numba import njit

from .layout import (G_F1, G_F2, G_FXB, G_FYB, G_LIFT1, G_LIFT2, G_MZ, G_R1, G_R2, G_STATUS, G_T, G_VT1, G_VT2, P_IZ,
                     P_MASS, P_SENSOR, P_X0, P_Y0, SHOE_LOAD, SHOE_MZ, SHOE_QX, SHOE_QY, SHOE_SLIP, shoe_adr, shoes_num)

BASE_COLUMNS = ("t", "x", "y", "yaw", "vx", "vy", "omega", "ax", "ay", "omega_dot", "speed", "beta", "kappa",
                "vt_right", "vt_left", "force_right", "force_left",
                "tension_front_right", "tension_rear_right", "tension_front_left", "tension_rear_left")
V_STILL = 1e-3  # m/s: below this speed beta and kappa are reported as 0


def column_names(n_right: int, n_left: int) -> list[str]:
    """Output columns in order: SCENARIO.md's required ones, then the optional ones it names."""
    names = list(BASE_COLUMNS)
    names += [f"load_right_{i}" for i in range(1, n_right + 1)]
    names += [f"load_left_{i}" for i in range(1, n_left + 1)]
    names += ["sensor_x", "sensor_y", "resistance_right", "resistance_left", "liftoff_right", "liftoff_left"]
    for q in ("qx", "qy", "mz", "slip"):
        names += [f"{q}_right_{i}" for i in range(1, n_right + 1)]
        names += [f"{q}_left_{i}" for i in range(1, n_left + 1)]
    names += ["sprocket_torque_right", "sprocket_torque_left", "power_right", "power_left", "status"]
    return names


def column_count(n_right: int, n_left: int) -> int:
    return len(BASE_COLUMNS) + 5 * (n_right + n_left) + 11


@njit(cache=True, error_model="numpy")
def write_row(par, diag, row, t, x, y, psi, vx, vy, om, r_s):
    """Fill ``row`` (``column_names`` order) from the state at t and the evaluation in ``diag``."""
    ntot = shoes_num(par)
    m, iz = par[P_MASS], par[P_IZ]
    ax = diag[G_FXB] / m
    ay = diag[G_FYB] / m
    v = math.sqrt(vx * vx + vy * vy)
    if v < 1e-3:
        beta = 0.0
        kappa = 0.0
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
