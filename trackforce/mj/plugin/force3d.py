"""The 3-D hull's force stage (MODEL.md section 13): ``force_stage_3d(m, d, p, st, par)``.

Called by ``force.force_stage`` for a vehicle whose kernel parameters say BODY_3D, with the same
arguments and the same duties:

1. inputs: the hull's pose (``xpos``, ``xmat``) and the free joint's velocities (linear in the
   world frame, angular in the hull's), turned into the hull frame; the track speeds; each wheel's
   and nose's contact rows of the last step (``contacts.read_contacts``: load, point, normal, the
   ground geom) and the terrain there (the ground's ``tf_ground_<geom>`` if it has one, else the
   vehicle's ``tf_terrain``), written into the kernel's inputs in ``diag``;
2. ``physics.hull3d.evaluate_3d``;
3. outputs (``_apply``): the force body's ``xfrc_applied`` row, the shoes' forces at their
   contact points (with their moments about the normals) and the noses', as one wrench; added to
   ``qfrc_passive`` (computed afresh by MuJoCo each evaluation, before either stage the force
   stage runs in): each suspension slide's part, its shoe's force along the slide and the
   tension's pull on an end wheel, and a drivetrain's sprocket reactions; the row. A diverged
   state clears the wrench and adds nothing. ``qfrc_applied`` stays the user's.
"""

from __future__ import annotations

import math

from numba import njit

from ...physics import hull3d, outputs, step
from ...physics.layout import (CONTACT_C, CONTACT_F, CONTACT_FR, CONTACT_INVK, CONTACT_MU, CONTACT_N,
                               G_F1, G_F2, G_FXB, G_FYB, G_FZB, G_MXB, G_MYB, G_MZ, G_PULL, G_STATUS, NOSEC_C,
                               NOSEC_LOAD, NOSEC_MU, NOSEC_N, NOSES,
                               P_FR, P_K, P_MU, P_RS, P_SENSOR, SHOE_LOAD, SIG_PSI, contact_adr,
                               head_adr, nose_adr, shoe_adr, shoes_num, wheels_num)
from ...physics.ptr import address, f64_ptr, i32_ptr
from . import fields
from .fields import DATA, MODEL
from ..declare import TERRAIN_FRICTION, TERRAIN_MOTION_RESISTANCE, TERRAIN_SHEAR_MODULUS
from .layout import (CONTACT_ROW, CR_C, CR_LOAD, CR_N, CR_TERRAIN, PAR_BODY, PAR_CACHE_ADR, PAR_CONTACT_ADR,
                     PAR_DOF, PAR_HISTORY_ADR, PAR_HULL, PAR_ROW_ADR, PAR_SENSED, PAR_SENSOR_Z, PAR_SPROCKET,
                     PAR_WHEEL_ADR, ST_CONTACTS, WHEEL_DOF, WHEEL_QPOS, WHEEL_ROW, Status)
from .contacts import seed_contacts
from .raw import int_elem, mj_freeStack, mj_markStack, mj_stackAllocNum, pointer_at
from .wrench import clear_row, wrench_row

fields.require("mjData", {"xpos": "mjtNum*", "xmat": "mjtNum*", "xipos": "mjtNum*", "qpos": "mjtNum*",
                          "qvel": "mjtNum*", "time": "mjtNum", "qfrc_passive": "mjtNum*"})

_D_XPOS, _D_XMAT, _D_XIPOS = DATA["xpos"], DATA["xmat"], DATA["xipos"]
_D_QPOS, _D_QVEL, _D_TIME, _D_QFRC_PASSIVE = DATA["qpos"], DATA["qvel"], DATA["time"], DATA["qfrc_passive"]
_M_NUMADR, _M_NUMDATA = MODEL["numeric_adr"], MODEL["numeric_data"]


@njit(cache=True, inline="always")
def _terrain(m, par, numeric):
    """(mu, 1/K, f_r) of a contact row's ground: its numeric tf_ground_<geom> (id ``numeric``,
    ``contacts.ground_terrain``; the order of ``mj.declare``'s TERRAIN_*), else the vehicle's."""
    if numeric < 0.0:
        return par[P_MU], 1.0 / par[P_K], par[P_FR]
    t = f64_ptr(pointer_at(m, _M_NUMDATA) + 8 * int_elem(m, _M_NUMADR, int(numeric)))
    return t[TERRAIN_FRICTION], 1.0 / t[TERRAIN_SHEAR_MODULUS], t[TERRAIN_MOTION_RESISTANCE]


@njit(cache=True, inline="always")
def _to_world(rm, x, y, z):
    return (rm[0] * x + rm[1] * y + rm[2] * z, rm[3] * x + rm[4] * y + rm[5] * z, rm[6] * x + rm[7] * y + rm[8] * z)


@njit(cache=True)
def _contact_inputs(m, p, par, st, diag):
    """The last step's contact rows and the terrain there into the kernel's inputs in diag."""
    ntot = shoes_num(par)
    rows = int(p[PAR_CONTACT_ADR])
    oload, oc, on = shoe_adr(par, SHOE_LOAD), contact_adr(par, CONTACT_C), contact_adr(par, CONTACT_N)
    omu, oik, ofr = contact_adr(par, CONTACT_MU), contact_adr(par, CONTACT_INVK), contact_adr(par, CONTACT_FR)
    for k in range(ntot):
        row = rows + CONTACT_ROW * k
        diag[oload + k] = st[row + CR_LOAD]
        for a in range(3):
            diag[oc + a * ntot + k] = st[row + CR_C + a]
            diag[on + a * ntot + k] = st[row + CR_N + a]
        mu, inv_k, fr = _terrain(m, par, st[row + CR_TERRAIN])
        diag[omu + k], diag[oik + k], diag[ofr + k] = mu, inv_k, fr
    nload, nc, nn, nmu = nose_adr(par, NOSEC_LOAD), nose_adr(par, NOSEC_C), nose_adr(par, NOSEC_N), \
        nose_adr(par, NOSEC_MU)
    for k in range(NOSES):
        row = rows + CONTACT_ROW * (ntot + k)
        diag[nload + k] = st[row + CR_LOAD]
        for a in range(3):
            diag[nc + a * NOSES + k] = st[row + CR_C + a]
            diag[nn + a * NOSES + k] = st[row + CR_N + a]
        diag[nmu + k] = _terrain(m, par, st[row + CR_TERRAIN])[0]


@njit(cache=True)
def _apply(d, p, par, diag, o, rm):
    """The evaluation's forces into MuJoCo (world frame). A road wheel moves relative to the hull
    only along its slide, so a force F at a point c of the wheel is the same generalised force as
    F at c on the hull plus F . z (the slide's axis, the hull's z) on the slide: the wrench of
    every shoe's and nose's force (``hull3d.hull_wrench``, about the hull's origin ``o``) goes into
    the force body's ``xfrc_applied`` row, moved to the force body's centre of mass where MuJoCo
    applies it, and each slide's part, with the tension's pull on the end wheels towards the hull
    (internal: it acts on the slide alone), is added to the slide's ``qfrc_passive``."""
    ntot = shoes_num(par)
    n1 = wheels_num(par, 0)
    wheels = int(p[PAR_WHEEL_ADR])
    qfrc = f64_ptr(pointer_at(d, _D_QFRC_PASSIVE))
    ofz = contact_adr(par, CONTACT_F) + 2 * ntot
    for k in range(ntot):
        pull = 0.0                             # the tensions' pulls on the end wheels
        if k == 0:
            pull = diag[G_PULL]
        elif k == n1 - 1:
            pull = diag[G_PULL + 1]
        elif k == n1:
            pull = diag[G_PULL + 2]
        elif k == ntot - 1:
            pull = diag[G_PULL + 3]
        qfrc[int(p[wheels + WHEEL_ROW * k + WHEEL_DOF])] += diag[ofz + k] + pull
    body = int(p[PAR_BODY])
    xipos = f64_ptr(pointer_at(d, _D_XIPOS))
    ax, ay, az = xipos[3 * body] - o[0], xipos[3 * body + 1] - o[1], xipos[3 * body + 2] - o[2]
    fx, fy, fz = _to_world(rm, diag[G_FXB], diag[G_FYB], diag[G_FZB])
    mx, my, mz = _to_world(rm, diag[G_MXB], diag[G_MYB], diag[G_MZ])
    w = wrench_row(d, body)
    w[0], w[1], w[2] = fx, fy, fz
    w[3], w[4], w[5] = mx - (ay * fz - az * fy), my - (az * fx - ax * fz), mz - (ax * fy - ay * fx)

@njit(cache=True)
def _write_row(d, p, par, diag, row, t, o, rm, vx, vy, vz, om, r_s):
    """The 3-D hull's SCENARIO.md row (``physics.outputs.write_row_3d``) at the state now."""
    ntot = shoes_num(par)
    psi = diag[head_adr(par) + SIG_PSI]                   # psi~: the heading is kept near it (continuous)
    yaw = math.atan2(rm[3], rm[0])
    gap = (yaw - psi) % (2.0 * math.pi)
    yaw = psi + (gap - 2.0 * math.pi if gap > math.pi else gap)
    roll = math.atan2(rm[7], rm[8])
    pitch = math.asin(max(-1.0, min(1.0, -rm[6])))
    sx, sy, sz = _to_world(rm, par[P_SENSOR], par[P_SENSOR + 1], p[PAR_SENSOR_Z])
    qpos = f64_ptr(pointer_at(d, _D_QPOS))
    mj_markStack(d)
    deflection = f64_ptr(mj_stackAllocNum(d, ntot))
    wheels = int(p[PAR_WHEEL_ADR])
    for k in range(ntot):
        deflection[k] = qpos[int(p[wheels + WHEEL_ROW * k + WHEEL_QPOS])]
    outputs.write_row_3d(par, diag, row, t, o[0], o[1], o[2], yaw, roll, pitch, vx, vy, vz, om, r_s,
                         o[0] + sx, o[1] + sy, o[2] + sz, deflection)
    mj_freeStack(d)


@njit(cache=True)
def force_stage_3d(m, d, p, st, par, vt1, vt2, diag):
    """The 3-D hull's force stage (module docstring) with the track speeds (vt1, vt2) [m/s] and
    the scratch ``diag`` given (``force.force_stage``); returns a Status."""
    hull = int(p[PAR_HULL])
    o = f64_ptr(pointer_at(d, _D_XPOS) + 8 * 3 * hull)
    rm = f64_ptr(pointer_at(d, _D_XMAT) + 8 * 9 * hull)
    qvel = f64_ptr(pointer_at(d, _D_QVEL))
    dof = int(p[PAR_DOF])
    vwx, vwy, vwz = qvel[dof], qvel[dof + 1], qvel[dof + 2]
    vx = rm[0] * vwx + rm[3] * vwy + rm[6] * vwz          # world -> hull: R^T v
    vy = rm[1] * vwx + rm[4] * vwy + rm[7] * vwz
    vz = rm[2] * vwx + rm[5] * vwy + rm[8] * vwz
    wx, wy, wz = qvel[dof + 3], qvel[dof + 4], qvel[dof + 5]   # the free joint's: hull frame already
    hist = f64_ptr(address(st) + 8 * int(p[PAR_HISTORY_ADR]))
    cache = i32_ptr(address(st) + 8 * int(p[PAR_CACHE_ADR]))
    t = f64_ptr(d + _D_TIME)[0]
    if st[ST_CONTACTS] != 1.0:
        seed_contacts(m, d, p, par, st)              # before the first constraint solve
    _contact_inputs(m, p, par, st, diag)
    hull3d.evaluate_3d(par, hist, cache, diag, t, vx, vy, vz, wx, wy, wz, vt1, vt2, o[0], o[1], o[2], rm[8])
    r_s = par[P_RS]
    if p[PAR_SENSED] != 0.0:
        _write_row(d, p, par, diag, f64_ptr(address(st) + 8 * int(p[PAR_ROW_ADR])), t, o, rm, vx, vy, vz, wz, r_s)
    if diag[G_STATUS] == step.STATUS_DIVERGED:
        clear_row(d, int(p[PAR_BODY]))   # the slides' forces are in qfrc_passive, computed afresh
        return Status.DIVERGED
    _apply(d, p, par, diag, o, rm)
    spr1 = int(p[PAR_SPROCKET])
    if spr1 >= 0:
        qfrc = f64_ptr(pointer_at(d, _D_QFRC_PASSIVE))
        qfrc[spr1] += -r_s * diag[G_F1]
        qfrc[int(p[PAR_SPROCKET + 1])] += -r_s * diag[G_F2]
    return Status.ROLLOVER if diag[G_STATUS] == step.STATUS_ROLLOVER else Status.OK
