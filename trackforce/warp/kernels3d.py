"""The 3-D hull's force stage as a Warp kernel (MODEL.md section 13; ``mj.plugin.force3d`` on a
batch): ``force_stage_3d``, launched by the same MuJoCo Warp callbacks as the planar
``kernels.force_stage`` (a vehicle with kinematic tracks in the control callback, a drivetrain in
the passive one), over every vehicle of every world, acting on the 3-D ones only.

1. inputs: the hull's pose (``d.xpos``, ``d.xmat``) and its free joint's velocities (linear in
   the world frame, turned into the hull's; angular in the hull's), the track speeds, and the
   contact rows of the last step (``contacts``: load, point, normal per wheel and nose) with the
   terrain there (the ground's own, ``tf_ground_<geom>``, else the vehicle's), written into the
   evaluation's inputs in ``diag``;
2. ``hull3d.evaluate_3d`` in float64;
3. outputs: the shoes' and noses' forces as one wrench into the force body's ``xfrc_applied`` row
   (moved from the hull's origin to the force body's centre of mass, where MuJoCo applies it),
   and, added to ``qfrc_passive`` (computed afresh by MuJoCo Warp before either callback), each
   suspension slide's part (its shoe's force along the hull's z axis and the tension's pull on an
   end wheel) and a drivetrain's sprocket reactions -r_s F_j; the row of the state. A wheel moves
   relative to the hull along its slide only, so a force at a point of the wheel is the same
   generalised force as at that point of the hull plus its slide component on the slide.
   A diverged state clears the wrench and adds nothing.
"""

from __future__ import annotations

import numpy as np

from ..physics.layout import (BODY_3D, CONTACT_C, CONTACT_F, CONTACT_FR, CONTACT_INVK, CONTACT_MU, CONTACT_N,
                              G_F1, G_F2, G_FXB, G_FYB, G_FZB, G_MXB, G_MYB, G_MZ, G_PULL, NOSEC_C, NOSEC_LOAD,
                              NOSEC_MU, NOSEC_N, NOSES, P_BODY, P_DT, P_FR, P_K, P_MU, P_RS, P_SENSOR, P_WHEEL_NUM,
                              SHOE_LOAD)
from ..mj.plugin.layout import CONTACT_ROW, CR_C, CR_LOAD, CR_N, CR_TERRAIN
from ..physics.named import Fields
from ..physics.step import STATUS_DIVERGED
from .arrays import Hints, Rows, contact_adr, f64, nose_adr, shoe_adr, shoes_num
from .device import wp
from .hull3d import deflection_column, evaluate_3d, write_row_3d
from .kernels import APPLY_NONE, STAGE_FIRST, STAGE_RK4_MID, evaluated, instant
from .loads import MAX_WHEELS

wp.set_module_options({"enable_backward": False})

_adr = Fields()
B_HULL = _adr.add()              # body id of the hull
B_FORCE = _adr.add()             # body id of the force body <p>tf_force
B_DOF = _adr.add()               # dof address of the free joint (3 linear, world frame; 3 angular, hull frame)
B_ACTUATOR = _adr.add(2)         # actuator ids of track_right, track_left
B_SPROCKET = _adr.add(2)         # dof addresses of the sprockets (-1: kinematic tracks)
B_WHEEL_DOF = _adr.add(2 * MAX_WHEELS)    # dof address of each road wheel's slide, right track first
B_WHEEL_QPOS = _adr.add(2 * MAX_WHEELS)   # qpos address of the same slides (their deflections)
ADDRESSES_3D = _adr.size
"""Columns of the 3-D vehicles' address table (``table``; -1 where a vehicle has none)."""


def table(decls, force_bodies) -> np.ndarray:
    """The address table (``B_*`` columns, one row per vehicle of the batch; a planar vehicle's row
    is -1 throughout) of the vehicles ``decls`` with force bodies ``force_bodies``."""
    out = np.full((len(decls), ADDRESSES_3D), -1, dtype=np.int32)
    for v, (d, body) in enumerate(zip(decls, force_bodies)):
        gear = d.body3d
        if gear is None:
            continue
        out[v, B_HULL], out[v, B_FORCE], out[v, B_DOF] = d.hull, body, gear.free_dof[0]
        out[v, B_ACTUATOR:B_ACTUATOR + 2] = d.actuators
        out[v, B_SPROCKET:B_SPROCKET + 2] = d.sprockets
        out[v, B_WHEEL_DOF:B_WHEEL_DOF + gear.wheels] = gear.wheel_dof
        out[v, B_WHEEL_QPOS:B_WHEEL_QPOS + gear.wheels] = gear.wheel_qpos
    return out


@wp.func
def ground_terrain(par: Rows, r: int, contacts: Rows, row: int, terrain: Rows) -> wp.vec3d:
    """(mu, 1/K, f_r) of contact row ``row``'s ground: its own (``contacts.ground_table``, the
    geom in CR_TERRAIN), else the vehicle's (``force3d._terrain``)."""
    g = int(contacts[r, CONTACT_ROW * row + CR_TERRAIN])
    if g >= 0:
        return wp.vec3d(terrain[g, 0], terrain[g, 1], terrain[g, 2])
    return wp.vec3d(par[r, P_MU], f64(1.0) / par[r, P_K], par[r, P_FR])


@wp.func
def contact_inputs(par: Rows, r: int, contacts: Rows, terrain: Rows, diag: Rows):
    """The last step's contact rows (``contacts``) and the terrain there into the evaluation's
    inputs in diag: SHOE_LOAD, CONTACT_C, CONTACT_N, CONTACT_MU, CONTACT_INVK, CONTACT_FR, NOSEC_*."""
    ntot = shoes_num(par, r)
    for k in range(ntot):
        row = CONTACT_ROW * k
        diag[r, shoe_adr(par, r, SHOE_LOAD) + k] = contacts[r, row + CR_LOAD]
        for a in range(3):
            diag[r, contact_adr(par, r, CONTACT_C + a) + k] = contacts[r, row + CR_C + a]
            diag[r, contact_adr(par, r, CONTACT_N + a) + k] = contacts[r, row + CR_N + a]
        t = ground_terrain(par, r, contacts, k, terrain)
        diag[r, contact_adr(par, r, CONTACT_MU) + k] = t[0]
        diag[r, contact_adr(par, r, CONTACT_INVK) + k] = t[1]
        diag[r, contact_adr(par, r, CONTACT_FR) + k] = t[2]
    for k in range(NOSES):
        row = CONTACT_ROW * (ntot + k)
        diag[r, nose_adr(par, r, NOSEC_LOAD) + k] = contacts[r, row + CR_LOAD]
        for a in range(3):
            diag[r, nose_adr(par, r, NOSEC_C + a) + k] = contacts[r, row + CR_C + a]
            diag[r, nose_adr(par, r, NOSEC_N + a) + k] = contacts[r, row + CR_N + a]
        diag[r, nose_adr(par, r, NOSEC_MU) + k] = ground_terrain(par, r, contacts, ntot + k, terrain)[0]


@wp.func
def _pull(par: Rows, r: int, diag: Rows, k: int) -> f64:
    """The tensions' pull on shoe k's wheel towards the hull [N] (G_PULL; the end wheels only)."""
    n1 = int(par[r, P_WHEEL_NUM])
    ntot = shoes_num(par, r)
    if k == 0:
        return diag[r, G_PULL]
    if k == n1 - 1:
        return diag[r, G_PULL + 1]
    if k == n1:
        return diag[r, G_PULL + 2]
    if k == ntot - 1:
        return diag[r, G_PULL + 3]
    return f64(0.0)


@wp.kernel
def force_stage_3d(par: Rows, st: Rows, dq: Hints, diag: Rows, rows: wp.array3d(dtype=wp.float64), slot: int,
                   steps: wp.array(dtype=wp.int32), heads: wp.array(dtype=wp.int32),
                   adr: wp.array2d(dtype=wp.int32), sensor_z: wp.array(dtype=wp.float64), contacts: Rows, terrain: Rows,
                   xpos: wp.array2d(dtype=wp.vec3), xmat: wp.array2d(dtype=wp.mat33),
                   xipos: wp.array2d(dtype=wp.vec3), qpos: wp.array2d(dtype=wp.float32),
                   qvel: wp.array2d(dtype=wp.float32), ctrl: wp.array2d(dtype=wp.float32),
                   xfrc: wp.array2d(dtype=wp.spatial_vector), qfrc: wp.array2d(dtype=wp.float32), stage: int,
                   apply: int):
    """One force evaluation of the 3-D vehicle v of world w (the module docstring)."""
    w, v = wp.tid()
    nveh = adr.shape[0]
    r = w * nveh + v
    if int(par[r, P_BODY]) != BODY_3D or not evaluated(apply, adr[v, B_SPROCKET]):
        return
    driven = adr[v, B_SPROCKET] >= 0
    now, code = instant(stage, steps, heads, st, w, r)
    dt = par[r, P_DT]
    hull = adr[v, B_HULL]
    o = wp.vec3d(xpos[w, hull])
    rm = wp.mat33d(xmat[w, hull])
    dof = adr[v, B_DOF]
    vel = wp.transpose(rm) * wp.vec3d(f64(qvel[w, dof]), f64(qvel[w, dof + 1]), f64(qvel[w, dof + 2]))
    omega = wp.vec3d(f64(qvel[w, dof + 3]), f64(qvel[w, dof + 4]), f64(qvel[w, dof + 5]))
    r_s = par[r, P_RS]
    vt1 = f64(0.0)
    vt2 = f64(0.0)
    if driven:
        vt1 = r_s * f64(qvel[w, adr[v, B_SPROCKET]])
        vt2 = r_s * f64(qvel[w, adr[v, B_SPROCKET + 1]])
    else:
        vt1 = f64(ctrl[w, adr[v, B_ACTUATOR]])
        vt2 = f64(ctrl[w, adr[v, B_ACTUATOR + 1]])
    contact_inputs(par, r, contacts, terrain, diag)
    status = evaluate_3d(par, st, dq, diag, r, code, f64(now) * dt, vel, omega, vt1, vt2, o, rm[2, 2])
    if stage != STAGE_RK4_MID:
        heads[r] = now
    ntot = shoes_num(par, r)
    if stage == STAGE_FIRST:   # the row of the state the step starts from (C: the sensor stage's copy)
        write_row_3d(par, diag, r, rows, slot, f64(now) * dt, o, rm, vel, omega[2], r_s,
                     wp.vec3d(par[r, P_SENSOR], par[r, P_SENSOR + 1], sensor_z[v]))
        k0 = deflection_column(par, r)
        for k in range(ntot):
            rows[slot, r, k0 + k] = f64(qpos[w, adr[v, B_WHEEL_QPOS + k]])
    if apply == APPLY_NONE:
        return
    body = adr[v, B_FORCE]
    if status == STATUS_DIVERGED:
        xfrc[w, body] = wp.spatial_vector()
        return
    ofz = contact_adr(par, r, CONTACT_F + 2)
    for k in range(ntot):
        dk = adr[v, B_WHEEL_DOF + k]
        qfrc[w, dk] = qfrc[w, dk] + wp.float32(diag[r, ofz + k] + _pull(par, r, diag, k))
    f = rm * wp.vec3d(diag[r, G_FXB], diag[r, G_FYB], diag[r, G_FZB])
    m = rm * wp.vec3d(diag[r, G_MXB], diag[r, G_MYB], diag[r, G_MZ])
    m = m - wp.cross(wp.vec3d(xipos[w, body]) - o, f)
    xfrc[w, body] = wp.spatial_vector(wp.float32(f[0]), wp.float32(f[1]), wp.float32(f[2]), wp.float32(m[0]),
                                      wp.float32(m[1]), wp.float32(m[2]))
    if driven:   # the ground's tractive force reacts on each sprocket as -r_s F_j
        s1 = adr[v, B_SPROCKET]
        s2 = adr[v, B_SPROCKET + 1]
        qfrc[w, s1] = qfrc[w, s1] + wp.float32(-r_s * diag[r, G_F1])
        qfrc[w, s2] = qfrc[w, s2] + wp.float32(-r_s * diag[r, G_F2])
