"""The force stage: one vehicle evaluated in a MuJoCo model, the same for every path.

``force_stage(m, d, p, st)`` takes the raw ``mjModel*`` and ``mjData*`` (as integers), the
vehicle's ``tf_par`` block ``p`` (its header ``layout.PAR_*``, then the kernel parameters) and
its state ``st`` (``layout.ST_*`` and the blocks ``p`` names), and

1. reads its inputs: the hull's pose and velocity from qpos and qvel (the addresses in ``p``),
   the track speeds from the ctrl of ``<p>track_right``/``<p>track_left`` (kinematic tracks) or
   r_s times the sprockets' speeds (a drivetrain, MODEL.md section 9a);
2. evaluates the model (``physics.step.evaluate_p``, MODEL.md sections 2-9) with its scratch on
   the mjData stack;
3. writes its outputs: the SCENARIO.md row into the state (``physics.outputs.write_row``; the
   plugin sensor reports it), the world-frame wrench at the CoG (MODEL.md section 9) into the
   ``xfrc_applied`` row of the vehicle's force body ``<p>tf_force`` (a child of the hull that
   nothing else writes, so the hull's own row stays the user's), and a drivetrain's sprocket
   reactions -r_s F_j added to ``qfrc_passive``; and returns a ``layout.Status``. A state or a
   force that diverged applies no force (the row is cleared to zero).

The engine plugin's compute callback calls it inside ``mj_step`` (``callbacks``), and the debug
path calls it between ``mj_step1`` and ``mj_step2`` (``mj.debug``): one computation, written to
the same rows. It never calls ``mju_error`` and never prints.
"""

from __future__ import annotations

import math

from numba import njit

from ...physics import outputs, step
from ...physics.layout import (BODY_3D, G_F1, G_F2, G_FX, G_FY, G_MZ, G_STATUS, G_VX, G_VY, P_BODY, P_H, P_RS, P_YAW0,
                               S_VALID)
from ...physics.ptr import address, f64_ptr, i32_ptr
from . import fields
from .fields import DATA
from .contacts import read_contacts
from .force3d import force_stage_3d
from .layout import (PAR_ACTUATOR, PAR_BODY, PAR_CACHE_ADR, PAR_CONTACT_NUM, PAR_DIAG_NUM, PAR_DOF, PAR_HISTORY_ADR,
                     PAR_HISTORY_NUM, PAR_HULL, PAR_KERNEL_ADR, PAR_QPOS, PAR_REFUSED, PAR_ROW_ADR, PAR_SENSED,
                     PAR_SPROCKET, ST_LAYOUT, ST_UNEVEN_GEOM, ST_UNEVEN_TIME, Status)
from .raw import mj_freeStack, mj_markStack, mj_stackAllocNum, pointer_at, size_at
from .uneven import uneven_contact
from .wrench import clear_row, wrench_row

fields.require("mjData", {"time": "mjtNum", "qpos": "mjtNum*", "qvel": "mjtNum*", "ctrl": "mjtNum*", "xipos": "mjtNum*",
                          "qfrc_passive": "mjtNum*",
                          "narena": "mjtSize", "pstack": "size_t", "parena": "size_t"})

_D_TIME, _D_QPOS, _D_QVEL, _D_CTRL = DATA["time"], DATA["qpos"], DATA["qvel"], DATA["ctrl"]
_D_QFRC_PASSIVE, _D_XIPOS = DATA["qfrc_passive"], DATA["xipos"]
_D_NARENA, _D_PSTACK, _D_PARENA = DATA["narena"], DATA["pstack"], DATA["parena"]

STACK_MARGIN = 4096
"""[bytes] room kept free on the mjData stack beyond the scratch (frame mark, red zones, alignment)."""


@njit(cache=True)
def clear_force(d, p):
    """Zero the vehicle's wrench row (its force body's ``xfrc_applied``)."""
    clear_row(d, int(p[PAR_BODY]))


@njit(cache=True)
def stack_room(d):
    """Free bytes on the mjData stack (between the arena's and the stack's used parts)."""
    return size_at(d, _D_NARENA) - size_at(d, _D_PSTACK) - size_at(d, _D_PARENA)   # size_t: 64 bits


@njit(cache=True, inline="always")
def track_speeds(d, p, qvel, r_s):
    """(Vt_1, Vt_2) [m/s]: the ctrl of the track actuators (kinematic tracks), or r_s times the
    sprockets' angular speeds (a drivetrain, MODEL.md section 9a)."""
    spr1 = int(p[PAR_SPROCKET])
    if spr1 >= 0:
        return r_s * qvel[spr1], r_s * qvel[int(p[PAR_SPROCKET + 1])]
    ctrl = f64_ptr(pointer_at(d, _D_CTRL))
    return ctrl[int(p[PAR_ACTUATOR])], ctrl[int(p[PAR_ACTUATOR + 1])]


@njit(cache=True)
def force_stage(m, d, p, st):
    """Evaluate the vehicle of ``tf_par`` block ``p`` (a pointer) with state ``st`` (a pointer) in
    the model and data at addresses ``m``, ``d`` (see the module docstring); returns a Status.
    The 3-D hull's stage is ``force3d.force_stage_3d``. A block that could not be packed
    (``PAR_REFUSED``) or no room for the scratch returns that refusal and evaluates nothing; a
    block packed anew with another history layout (a refresh after a time step change) restarts
    the history, as after a reset. Both callers (the plugin's compute, the debug path) rely on
    it."""
    if p[PAR_REFUSED] != 0.0:
        return int(p[PAR_REFUSED])
    if st[ST_LAYOUT] != p[PAR_HISTORY_NUM]:
        f64_ptr(address(st) + 8 * int(p[PAR_HISTORY_ADR]))[S_VALID] = 0.0
        st[ST_LAYOUT] = p[PAR_HISTORY_NUM]
    ndiag = int(p[PAR_DIAG_NUM])
    if stack_room(d) < 8 * ndiag + STACK_MARGIN:
        return Status.NOSTACK
    par = f64_ptr(address(p) + 8 * int(p[PAR_KERNEL_ADR]))
    qvel = f64_ptr(pointer_at(d, _D_QVEL))
    vt1, vt2 = track_speeds(d, p, qvel, par[P_RS])
    mj_markStack(d)
    diag = f64_ptr(mj_stackAllocNum(d, ndiag))
    if int(par[P_BODY]) == BODY_3D:
        status = force_stage_3d(m, d, p, st, par, vt1, vt2, diag)
    else:
        status = _planar(m, d, p, st, par, vt1, vt2, diag)
    mj_freeStack(d)
    return status


@njit(cache=True)
def _planar(m, d, p, st, par, vt1, vt2, diag):
    """The planar hull's stage: MODEL.md sections 2-9 on the hull's three planar joints; UNEVEN
    for a step that would be OK while the hull touches a slope or a step (``uneven``)."""
    qpos = f64_ptr(pointer_at(d, _D_QPOS))
    qvel = f64_ptr(pointer_at(d, _D_QVEL))
    r_s = par[P_RS]
    row = f64_ptr(address(st) + 8 * int(p[PAR_ROW_ADR]))
    hist = f64_ptr(address(st) + 8 * int(p[PAR_HISTORY_ADR]))
    cache = i32_ptr(address(st) + 8 * int(p[PAR_CACHE_ADR]))
    t = f64_ptr(d + _D_TIME)[0]
    x, y = qpos[int(p[PAR_QPOS])], qpos[int(p[PAR_QPOS + 1])]
    psi = qpos[int(p[PAR_QPOS + 2])] + par[P_YAW0]
    om = qvel[int(p[PAR_DOF + 2])]
    step.evaluate_p(par, hist, cache, diag, t, x, y, psi, qvel[int(p[PAR_DOF])], qvel[int(p[PAR_DOF + 1])], om,
                    vt1, vt2)
    if p[PAR_SENSED] != 0.0:
        outputs.write_row(par, diag, row, t, x, y, psi, diag[G_VX], diag[G_VY], om, r_s)
    kernel = diag[G_STATUS]
    fx, fy, mz, f1, f2 = diag[G_FX], diag[G_FY], diag[G_MZ], diag[G_F1], diag[G_F2]
    if kernel == step.STATUS_DIVERGED or not (math.isfinite(fx) and math.isfinite(fy) and math.isfinite(mz)):
        clear_force(d, p)
        return Status.DIVERGED
    wrench = wrench_row(d, int(p[PAR_BODY]))
    wrench[0] = fx
    wrench[1] = fy
    wrench[2] = 0.0
    wrench[3] = 0.0
    wrench[4] = 0.0
    wrench[5] = mz
    spr1 = int(p[PAR_SPROCKET])
    if spr1 >= 0:
        # The ground's tractive force reacts on each sprocket as the torque -r_s F_j.
        qfrc = f64_ptr(pointer_at(d, _D_QFRC_PASSIVE))
        qfrc[spr1] += -r_s * f1
        qfrc[int(p[PAR_SPROCKET + 1])] += -r_s * f2
    if kernel == step.STATUS_ROLLOVER:
        return Status.ROLLOVER
    return Status.UNEVEN if _on_uneven_ground(m, d, p, st, par, t) else Status.OK


@njit(cache=True)
def _on_uneven_ground(m, d, p, st, par, t):
    """Whether the planar hull touches ground it would have to climb (``uneven.uneven_contact``);
    the first such contact's geom and time stay in the state (``ST_UNEVEN_*``) until a reset."""
    hull = int(p[PAR_HULL])
    h = par[P_H]
    geom = uneven_contact(m, d, hull, f64_ptr(pointer_at(d, _D_XIPOS))[3 * hull + 2] - h, h)
    if geom < 0:
        return False
    if st[ST_UNEVEN_GEOM] == 0.0:
        st[ST_UNEVEN_GEOM] = geom + 1.0
        st[ST_UNEVEN_TIME] = t
    return True


@njit(cache=True)
def force_stage_at(m, d, p_adr, st_adr):
    """``force_stage`` with the ``tf_par`` block and the state at integer addresses (from Python:
    the debug path)."""
    return force_stage(m, d, f64_ptr(p_adr), f64_ptr(st_adr))


@njit(cache=True)
def read_contacts_at(m, d, p_adr, st_adr):
    """``contacts.read_contacts`` with the ``tf_par`` block and the state at integer addresses
    (the debug path: after ``mj_step2``, where the plugin's ``advance`` would run)."""
    p = f64_ptr(p_adr)
    if p[PAR_CONTACT_NUM] > 0:
        read_contacts(m, d, p, f64_ptr(st_adr))
