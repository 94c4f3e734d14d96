"""The 3-D hull's force stage (MODEL.md section 13): ``force_stage_3d(m, d, p, st, par)``.

Called by ``force.force_stage`` for a vehicle whose kernel parameters say BODY_3D, with the same
arguments and the same duties:

1. inputs: the hull's pose (``xpos``, ``xmat``) and the free joint's velocities (linear in the
   world frame, angular in the hull's), turned into the hull frame; the track speeds; each wheel's
   and nose's contact rows of the last step (``contacts.read_contacts``: load, point, normal, the
   ground geom) and the terrain there (the ground's ``tf_ground_<geom>`` if it has one, else the
   vehicle's ``tf_terrain``), written into the kernel's inputs in ``diag``;
2. ``physics.hull3d.evaluate_3d``;
3. outputs: each wheel's ``xfrc_applied`` row, its shoe's force at its contact point (with the
   shoe's moment about the normal) plus the tension's pull towards the hull at the wheel's centre;
   the force body's row (on the hull): the noses' forces at their contact points and the pulls'
   reactions; a drivetrain's sprocket reactions added to ``qfrc_passive``; the row. A diverged
   state clears every one of those rows. trackforce owns the wheels' ``xfrc_applied`` rows (push
   the hull, not a wheel).
"""

from __future__ import annotations

import math

from numba import njit

from ...physics import hull3d, outputs, step
from ...physics.layout import (CONTACT_C, CONTACT_F, CONTACT_FR, CONTACT_INVK, CONTACT_MN, CONTACT_MU, CONTACT_N,
                               G_F1, G_F2, G_PULL, G_STATUS, NOSEC_C, NOSEC_F, NOSEC_LOAD, NOSEC_MU, NOSEC_N, NOSES,
                               P_FR, P_K, P_MU, P_RS, P_SENSOR, P_WHEEL_ADR, SHOE_LOAD, SIG_PSI, contact_adr,
                               head_adr, nose_adr, shoe_adr, shoes_num, wheels_num)
from ...physics.ptr import address, f64_ptr, i32_ptr
from . import fields
from .fields import DATA
from .layout import (CONTACT_ROW, CR_C, CR_GEOM, CR_LOAD, CR_N, GROUND_FR, GROUND_GEOM, GROUND_K, GROUND_MU,
                     GROUND_ROW, PAR_BODY, PAR_CACHE_ADR, PAR_CONTACT_ADR, PAR_DIAG_NUM, PAR_DOF, PAR_GROUND_ADR,
                     PAR_GROUND_NUM, PAR_HISTORY_ADR, PAR_HULL, PAR_ROW_ADR, PAR_SENSED, PAR_SENSOR_Z, PAR_SPROCKET,
                     PAR_WHEEL_ADR, ST_CONTACTS, WHEEL_BODY, WHEEL_QPOS, WHEEL_ROW, Status)
from .contacts import seed_contacts
from .raw import mj_freeStack, mj_markStack, mj_stackAllocNum, pointer_at

fields.require("mjData", {"xpos": "mjtNum*", "xmat": "mjtNum*", "xipos": "mjtNum*", "qpos": "mjtNum*",
                          "qvel": "mjtNum*", "time": "mjtNum", "qfrc_passive": "mjtNum*", "xfrc_applied": "mjtNum*"})

_D_XPOS, _D_XMAT, _D_XIPOS = DATA["xpos"], DATA["xmat"], DATA["xipos"]
_D_QPOS, _D_QVEL, _D_TIME, _D_QFRC_PASSIVE = DATA["qpos"], DATA["qvel"], DATA["time"], DATA["qfrc_passive"]
_D_XFRC = DATA["xfrc_applied"]


@njit(cache=True, inline="always")
def _wrench(d, body):
    return f64_ptr(pointer_at(d, _D_XFRC) + 8 * 6 * body)


@njit(cache=True, inline="always")
def _terrain(p, par, geom):
    """(mu, 1/K, f_r) of ground geom ``geom``: its own (GROUND_* rows), else the vehicle's."""
    rows = int(p[PAR_GROUND_ADR])
    for k in range(int(p[PAR_GROUND_NUM])):
        row = rows + GROUND_ROW * k
        if p[row + GROUND_GEOM] == geom:
            return p[row + GROUND_MU], 1.0 / p[row + GROUND_K], p[row + GROUND_FR]
    return par[P_MU], 1.0 / par[P_K], par[P_FR]


@njit(cache=True, inline="always")
def _to_world(rm, x, y, z):
    return (rm[0] * x + rm[1] * y + rm[2] * z, rm[3] * x + rm[4] * y + rm[5] * z, rm[6] * x + rm[7] * y + rm[8] * z)


@njit(cache=True)
def _contact_inputs(p, par, st, diag):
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
        mu, inv_k, fr = _terrain(p, par, st[row + CR_GEOM])
        diag[omu + k], diag[oik + k], diag[ofr + k] = mu, inv_k, fr
    nload, nc, nn, nmu = nose_adr(par, NOSEC_LOAD), nose_adr(par, NOSEC_C), nose_adr(par, NOSEC_N), \
        nose_adr(par, NOSEC_MU)
    for k in range(NOSES):
        row = rows + CONTACT_ROW * (ntot + k)
        diag[nload + k] = st[row + CR_LOAD]
        for a in range(3):
            diag[nc + a * NOSES + k] = st[row + CR_C + a]
            diag[nn + a * NOSES + k] = st[row + CR_N + a]
        diag[nmu + k] = _terrain(p, par, st[row + CR_GEOM])[0]


@njit(cache=True)
def _clear(d, p, par):
    """Zero every row the 3-D force stage writes: the wheels' and the force body's."""
    wheels = int(p[PAR_WHEEL_ADR])
    for k in range(shoes_num(par)):
        w = _wrench(d, int(p[wheels + WHEEL_ROW * k + WHEEL_BODY]))
        for a in range(6):
            w[a] = 0.0
    w = _wrench(d, int(p[PAR_BODY]))
    for a in range(6):
        w[a] = 0.0


@njit(cache=True)
def _apply(d, p, par, diag, o, rm):
    """The evaluation's forces into the wheels' and the force body's xfrc_applied rows (world)."""
    ntot = shoes_num(par)
    n1 = wheels_num(par, 0)
    wheels = int(p[PAR_WHEEL_ADR])
    xipos = f64_ptr(pointer_at(d, _D_XIPOS))
    oc, of, on, omn = contact_adr(par, CONTACT_C), contact_adr(par, CONTACT_F), contact_adr(par, CONTACT_N), \
        contact_adr(par, CONTACT_MN)
    ux, uy, uz = rm[2], rm[5], rm[8]                    # the hull's z axis, world frame
    body = int(p[PAR_BODY])
    hx, hy, hz = xipos[3 * body], xipos[3 * body + 1], xipos[3 * body + 2]
    hf0 = hf1 = hf2 = ht0 = ht1 = ht2 = 0.0             # the force body's wrench about its xipos
    for k in range(ntot):
        wb = int(p[wheels + WHEEL_ROW * k + WHEEL_BODY])
        fx, fy, fz = _to_world(rm, diag[of + k], diag[of + ntot + k], diag[of + 2 * ntot + k])
        cx, cy, cz = _to_world(rm, diag[oc + k], diag[oc + ntot + k], diag[oc + 2 * ntot + k])
        nx, ny, nz = _to_world(rm, diag[on + k], diag[on + ntot + k], diag[on + 2 * ntot + k])
        cx, cy, cz = cx + o[0], cy + o[1], cz + o[2]
        wx, wy, wz = xipos[3 * wb], xipos[3 * wb + 1], xipos[3 * wb + 2]
        rx, ry, rz = cx - wx, cy - wy, cz - wz
        mn = diag[omn + k]
        pull = 0.0                                     # the tensions' pulls on the end wheels
        if k == 0:
            pull = diag[G_PULL]
        elif k == n1 - 1:
            pull = diag[G_PULL + 1]
        elif k == n1:
            pull = diag[G_PULL + 2]
        elif k == ntot - 1:
            pull = diag[G_PULL + 3]
        w = _wrench(d, wb)
        w[0] = fx + pull * ux
        w[1] = fy + pull * uy
        w[2] = fz + pull * uz
        w[3] = ry * fz - rz * fy + mn * nx
        w[4] = rz * fx - rx * fz + mn * ny
        w[5] = rx * fy - ry * fx + mn * nz
        if pull != 0.0:                                # its reaction on the hull, at the wheel's centre
            hf0 -= pull * ux
            hf1 -= pull * uy
            hf2 -= pull * uz
            ax, ay, az = wx - hx, wy - hy, wz - hz
            ht0 -= pull * (ay * uz - az * uy)
            ht1 -= pull * (az * ux - ax * uz)
            ht2 -= pull * (ax * uy - ay * ux)
    nc, nf = nose_adr(par, NOSEC_C), nose_adr(par, NOSEC_F)
    for k in range(NOSES):
        fx, fy, fz = _to_world(rm, diag[nf + k], diag[nf + NOSES + k], diag[nf + 2 * NOSES + k])
        if fx == 0.0 and fy == 0.0 and fz == 0.0:
            continue
        cx, cy, cz = _to_world(rm, diag[nc + k], diag[nc + NOSES + k], diag[nc + 2 * NOSES + k])
        ax, ay, az = cx + o[0] - hx, cy + o[1] - hy, cz + o[2] - hz
        hf0 += fx
        hf1 += fy
        hf2 += fz
        ht0 += ay * fz - az * fy
        ht1 += az * fx - ax * fz
        ht2 += ax * fy - ay * fx
    w = _wrench(d, body)
    w[0], w[1], w[2], w[3], w[4], w[5] = hf0, hf1, hf2, ht0, ht1, ht2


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
    _contact_inputs(p, par, st, diag)
    hull3d.evaluate_3d(par, hist, cache, diag, t, vx, vy, vz, wx, wy, wz, vt1, vt2, o[0], o[1], o[2], rm[8])
    r_s = par[P_RS]
    if p[PAR_SENSED] != 0.0:
        _write_row(d, p, par, diag, f64_ptr(address(st) + 8 * int(p[PAR_ROW_ADR])), t, o, rm, vx, vy, vz, wz, r_s)
    if diag[G_STATUS] == step.STATUS_DIVERGED:
        _clear(d, p, par)
        return Status.DIVERGED
    _apply(d, p, par, diag, o, rm)
    spr1 = int(p[PAR_SPROCKET])
    if spr1 >= 0:
        qfrc = f64_ptr(pointer_at(d, _D_QFRC_PASSIVE))
        qfrc[spr1] += -r_s * diag[G_F1]
        qfrc[int(p[PAR_SPROCKET + 1])] += -r_s * diag[G_F2]
    return Status.ROLLOVER if diag[G_STATUS] == step.STATUS_ROLLOVER else Status.OK
