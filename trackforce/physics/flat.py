"""The flat float64 parameters ``par`` the kernels read, filled from the dataclasses (layout:
``layout``); the Python face of the load kernel on a vehicle.

``packing.pack`` is the public entry (it resolves the default v_eps, ``stability``); this module
takes v_eps as given, so that the static loads the stability bound needs can be packed below it.
"""

from __future__ import annotations

import math

import numpy as np

from .layout import (BODY_3D, BODY_PLANAR, COL_A, COL_B, COL_SIZE, COL_TRACK, COL_X, GEOM_BLOCKS, GEOM_TRACK,
                     GEOM_XC, GEOM_YC, NOSE_DIR, NOSE_ROW, NOSE_TRACK, NOSES, P_BODY, P_NOSE_ADR,
                     LOAD_TERMS, P_CELL_ADR, P_CELL_NUM, P_COL_ADR, P_COL_NUM, P_DT, P_FR, P_G, P_H, P_HEADER,
                     P_ITER, P_IZ, P_K, P_KNOT_CAP, P_KNOT_DS, P_KNOT_DT, P_KX, P_KY, P_LEAD, P_LG, P_LOAD_ADR,
                     P_MASS, P_MU, P_NH, P_PL, P_PW, P_RS, P_SENSOR, P_SIN_APPROACH, P_SIN_DEPARTURE, P_SLIP,
                     P_TP, P_TRAIL, P_VEPS, P_WHEEL_ADR, P_WHEEL_NUM, P_Y)
from .loads import load_table, normal_loads
from .params import (SLIP_MODELS, Noses, Options, Terrain, Vehicle, cell_geometry, history_knots, history_samples, knot_interval,
                     knot_travel, positive)

def flat_parameters(vehicle: Vehicle, terrain: Terrain, options: Options, dt: float, slip_speed_eps: float,
                    lever_origin: float = 0.0, noses: Noses | None = None) -> np.ndarray:
    """Flat float64 parameter array for the kernels (``layout``'s par) with v_eps =
    ``slip_speed_eps`` [m/s] at time step dt [s]; ``lever_origin`` is L_G of Eqs. 44-54 [m] (the
    loads do not depend on it: a test checks). ``noses``: the 3-D hull's (MODEL.md section 13;
    P_BODY is then BODY_3D), None for the planar hull."""
    dt = positive("timestep", "dt", dt)
    kx, ky = vehicle.cells
    n1, n2 = vehicle.right.n, vehicle.left.n
    track, _, xc, yc = cell_geometry(vehicle)
    ncell = len(xc)
    # Columns: the ky cells of a shoe that share xc share their contact window (section 5).
    cols = [(int(track[c]), float(xc[c])) for c in range(0, ncell, ky)]

    wheel_adr = P_HEADER
    cell_adr = wheel_adr + n1 + n2
    col_adr = cell_adr + GEOM_BLOCKS * ncell
    load_adr = col_adr + COL_SIZE * len(cols)
    nose_adr = load_adr + LOAD_TERMS * (n1 + n2)
    par = np.zeros(nose_adr + (NOSE_ROW * NOSES if noses is not None else 0))
    par[P_MASS], par[P_IZ], par[P_H], par[P_G] = vehicle.mass, vehicle.yaw_inertia, vehicle.cog_height, vehicle.gravity
    par[P_TP], par[P_MU], par[P_K], par[P_FR] = vehicle.pretension, terrain.friction, terrain.shear_modulus, terrain.motion_resistance
    par[P_VEPS], par[P_DT] = slip_speed_eps, dt
    par[P_PL], par[P_PW], par[P_KX], par[P_KY] = vehicle.shoe_length, vehicle.shoe_width, kx, ky
    par[P_SLIP] = SLIP_MODELS.index(options.slip)
    par[P_NH] = history_samples(options.history, dt)
    par[P_KNOT_CAP] = history_knots(options.history, dt, noses is not None)
    par[P_KNOT_DT] = knot_interval(options.history, dt)
    par[P_ITER] = options.load_iterations
    for j, tr in enumerate(vehicle.tracks):
        par[P_Y + j] = tr.y
        par[P_SIN_APPROACH + j] = math.sin(math.radians(tr.approach_deg))
        par[P_SIN_DEPARTURE + j] = math.sin(math.radians(tr.departure_deg))
        par[P_LEAD + j], par[P_TRAIL + j] = vehicle.contact_span(j)
        par[P_KNOT_DS + j] = knot_travel(vehicle, j)
        par[P_WHEEL_NUM + j] = tr.n
    par[P_SENSOR], par[P_SENSOR + 1] = vehicle.sensor
    par[P_LG] = lever_origin
    par[P_RS] = vehicle.sprocket_radius
    par[P_WHEEL_ADR], par[P_CELL_ADR], par[P_CELL_NUM] = wheel_adr, cell_adr, ncell
    par[P_COL_ADR], par[P_COL_NUM], par[P_LOAD_ADR] = col_adr, len(cols), load_adr
    par[wheel_adr:wheel_adr + n1] = vehicle.right.wheel_x
    par[wheel_adr + n1:cell_adr] = vehicle.left.wheel_x
    cell = par[cell_adr:col_adr].reshape(GEOM_BLOCKS, ncell)
    cell[GEOM_XC] = xc
    cell[GEOM_YC] = yc
    cell[GEOM_TRACK] = track
    col = par[col_adr:load_adr].reshape(len(cols), COL_SIZE)
    for c, (j, x) in enumerate(cols):
        lead, trail = vehicle.contact_span(j)
        col[c, COL_TRACK], col[c, COL_X], col[c, COL_A], col[c, COL_B] = j, x, lead - x, x - trail
    par[load_adr:nose_adr] = load_table(par).ravel()
    par[P_BODY] = BODY_PLANAR if noses is None else BODY_3D
    par[P_NOSE_ADR] = nose_adr
    if noses is not None:
        rows = par[nose_adr:].reshape(NOSES, NOSE_ROW)
        for k, d in enumerate(noses.directions):
            rows[k, NOSE_TRACK] = k // 2                   # right front, right rear, left front, left rear
            rows[k, NOSE_DIR:NOSE_DIR + 3] = d
    return par


def loads(vehicle: Vehicle, ax: float = 0.0, ay: float = 0.0, forces=(0.0, 0.0), lever_origin: float = 0.0):
    """Shoe loads [N] and tensions for a vehicle: the Python face of ``loads.normal_loads``.

    Returns (P_right, P_left, tensions, liftoffs) with P_* front to rear and tensions
    (T_11, T_n1, T_12, T_n2) [N].
    """
    par = flat_parameters(vehicle, Terrain(), Options(), 1e-3, 0.0, lever_origin)
    n1 = vehicle.right.n
    p = np.zeros(n1 + vehicle.left.n)
    t = np.zeros(4)
    lifts = normal_loads(par, float(ax), float(ay), float(forces[0]), float(forces[1]), p, t)
    return p[:n1].copy(), p[n1:].copy(), t, lifts
