"""One force evaluation of the planar vehicle in Warp, in MODEL.md's order, stage by stage as the
numba kernel (``physics.step.evaluate_p``) and the reference model name them:

    evaluate:  body velocity (section 2: kinematics.body_velocity)
               -> the track history now (section 5: history.sync)
               -> the loads' inputs (section 8, Decision 1: load_inputs)
               -> contact windows, slip displacement (section 5: window.contact_window,
                  displacement.slip_displacement)
               -> slip velocity (section 4: kinematics.slip_velocity)
               -> shear stress (section 6: shear.shear_stress)
               -> normal loads, shoe forces, motion resistance, wrench (sections 8, 6, 7, 9:
                  loaded_forces: loads.normal_loads, shear.shoe_forces, shear.motion_resistance, wrench)
               -> checks: rollover (section 8, Decision 2) and divergence (diverged)

float64, one vehicle (a row ``r`` of the batch's arrays) per call; the stages pass their results
through the row's ``diag`` (``physics.layout``: G_*, SHOE_*, CELL_*, the window starts and the
head), as the numba kernel's do. ``write_row`` makes the SCENARIO.md row of an evaluation.
"""

from __future__ import annotations

from ..physics.layout import (G_AX, G_AY, G_F1, G_F2, G_FX, G_FXB, G_FY, G_FYB, G_LIFT1, G_LIFT2, G_MZ, G_R1, G_R2,
                              G_STATUS, G_SYNC, G_T, G_UNLOADED, G_VT1, G_VT2, G_VX, G_VY, P_DT, P_ITER, P_IZ, P_MASS,
                              P_SENSOR, P_WHEEL_NUM, P_X0, P_Y, P_Y0, S_FRESH, S_HEAD, S_HEADA, S_HEADCS, S_HEADF,
                              S_HEADU, S_PREVCS, S_PREVF, S_PREVU, S_PREVV, SHOE_LOAD, SHOE_MZ, SHOE_QX, SHOE_QY,
                              SHOE_SLIP)
from ..physics.outputs import BASE_COLUMNS, V_DIRECTION
from ..physics.step import (DIVERGED_POSITION, DIVERGED_SPEED, DIVERGED_YAW_RATE, ROLLOVER_TIME, STATUS_DIVERGED,
                            STATUS_OK, STATUS_ROLLOVER)
from .arrays import Hints, Rows, f64, get_signals, head_adr, put_signals, shoe_adr, shoes_num
from .device import wp
from .displacement import slip_displacement
from .history import SYNC_INTERMEDIATE, sync
from .kinematics import body_velocity, ground_vector, slip_velocity
from .loads import normal_loads
from .shear import motion_resistance, shear_stress, shoe_forces
from .window import contact_window

__all__ = ["diverged", "evaluate", "load_inputs", "loaded_forces", "rollover", "wrench", "write_row"]

_NBASE = len(BASE_COLUMNS)
_ROLLOVER = wp.constant(wp.float64(ROLLOVER_TIME - 1e-9))
"""[s] a track unloaded this long rolls the vehicle over (``physics.step``'s test, in float64)."""


@wp.func
def load_inputs(par: Rows, st: Rows, r: int, code: int, c: f64, s: f64, vxw: f64, vyw: f64):
    """Section 8, Decision 1: (a_x, a_y, F_1, F_2), the previous step's body-frame acceleration
    [m/s^2] (the velocity change over it, in its frame) and tractive forces [N]; zero after a
    (re)build; an RK4 stage reuses its step's. (c, s) of the current yaw become the head's."""
    ax = f64(0.0)
    ay = f64(0.0)
    f1 = f64(0.0)
    f2 = f64(0.0)
    if st[r, S_FRESH] != f64(1.0):
        f1 = st[r, S_PREVF]
        f2 = st[r, S_PREVF + 1]
        if code == SYNC_INTERMEDIATE:
            ax = st[r, S_HEADA]
            ay = st[r, S_HEADA + 1]
        else:
            cp = st[r, S_PREVCS]
            sp = st[r, S_PREVCS + 1]
            dt = par[r, P_DT]
            ax = (cp * vxw + sp * vyw - st[r, S_PREVV]) / dt
            ay = (-sp * vxw + cp * vyw - st[r, S_PREVV + 1]) / dt
    if code != SYNC_INTERMEDIATE:
        st[r, S_HEADA] = ax
        st[r, S_HEADA + 1] = ay
        st[r, S_HEADCS] = c
        st[r, S_HEADCS + 1] = s
    return ax, ay, f1, f2


@wp.func
def wrench(par: Rows, r: int, diag: Rows):
    """Section 9 (Eqs. 66-68): the body-frame (Fx, Fy, Mz) [N, N, N m] at the CoG from the shoe
    forces and the resistances: Fx = sum Qx + R_1 + R_2, Fy = sum Qy, Mz = sum Mz_ij - y_1 R_1 - y_2 R_2."""
    oqy = shoe_adr(par, r, SHOE_QY)
    omz = shoe_adr(par, r, SHOE_MZ)
    fyb = f64(0.0)
    mzb = f64(0.0)
    for i in range(shoes_num(par, r)):
        fyb = fyb + diag[r, oqy + i]
        mzb = mzb + diag[r, omz + i]
    r1 = diag[r, G_R1]
    r2 = diag[r, G_R2]
    return diag[r, G_F1] + diag[r, G_F2] + r1 + r2, fyb, mzb - par[r, P_Y] * r1 - par[r, P_Y + 1] * r2


@wp.func
def loaded_forces(par: Rows, r: int, diag: Rows, ax: f64, ay: f64, f1: f64, f2: f64, vx: f64, om: f64):
    """Sections 8, 6, 7, 9 for given load inputs: the normal loads, the shoe forces, the motion
    resistances and the wrench. Returns (liftoff_right, liftoff_left, Fx, Fy, Mz)."""
    lift1, lift2 = normal_loads(par, r, ax, ay, f1, f2, diag, shoe_adr(par, r, SHOE_LOAD), G_T)
    shoe_forces(par, r, diag, -1)
    motion_resistance(par, r, diag, vx, om)
    fxb, fyb, mzb = wrench(par, r, diag)
    return lift1, lift2, fxb, fyb, mzb


@wp.func
def rollover(par: Rows, st: Rows, r: int, code: int, lift1: int, lift2: int) -> f64:
    """Section 8, Decision 2: how long [s] a track has carried no load, up to this step (kept in
    the head; an RK4 stage changes nothing)."""
    if code != SYNC_INTERMEDIATE:
        n1 = int(par[r, P_WHEEL_NUM])
        u = f64(0.0)
        if lift1 == n1 or lift2 == shoes_num(par, r) - n1:
            u = st[r, S_PREVU] + par[r, P_DT]
        st[r, S_HEADU] = u
    return st[r, S_HEADU]


@wp.func
def diverged(fxb: f64, fyb: f64, mzb: f64, vx: f64, vy: f64, om: f64, x: f64, y: f64, psi: f64) -> bool:
    """Whether the state or the forces left finite, physically meaningful ranges (``physics.step``)."""
    finite = wp.isfinite(wp.abs(fxb) + wp.abs(fyb) + wp.abs(mzb))
    return not (finite and wp.sqrt(vx * vx + vy * vy) <= f64(DIVERGED_SPEED) and wp.abs(om) <= f64(DIVERGED_YAW_RATE)
                and wp.abs(x) <= f64(DIVERGED_POSITION) and wp.abs(y) <= f64(DIVERGED_POSITION)
                and wp.abs(psi) <= f64(DIVERGED_POSITION))


@wp.func
def evaluate(par: Rows, st: Rows, dq: Hints, diag: Rows, r: int, when: int, t: f64, x: f64, y: f64, psi: f64,
             vxw: f64, vyw: f64, om: f64, vt1: f64, vt2: f64) -> int:
    """The model at time t [s] for a hull at (x, y, psi) [m, m, rad] moving at ground-frame
    (vxw, vyw) [m/s] and om [rad/s], tracks at vt1 (right), vt2 (left) [m/s]: the numba
    kernel's ``evaluate_p`` with the history told ``when`` (``history.sync``). Everything goes
    into diag's row; returns the kernel status (STATUS_*)."""
    c = wp.cos(psi)
    s = wp.sin(psi)
    vx, vy = body_velocity(psi, vxw, vyw)                                  # section 2
    code = sync(par, st, r, when, t, x, y, psi, vx, vy, om, vt1, vt2)       # section 5: the history now
    head = get_signals(st, r, S_HEAD)
    put_signals(diag, r, head_adr(par, r), head)
    ax, ay, f1, f2 = load_inputs(par, st, r, code, c, s, vxw, vyw)          # section 8, Decision 1
    contact_window(par, st, dq, r, head, diag)                             # section 5
    slip_displacement(par, st, r, head, diag)                              # section 5
    slip_velocity(par, r, diag, vx, vy, om, vt1, vt2)                      # section 4
    shear_stress(par, r, diag)                                             # section 6
    lift1, lift2, fxb, fyb, mzb = loaded_forces(par, r, diag, ax, ay, f1, f2, vx, om)   # sections 8, 6, 7, 9
    m = par[r, P_MASS]
    for it in range(int(par[r, P_ITER])):                                  # Decision 1's option
        ax = fxb / m
        ay = fyb / m
        lift1, lift2, fxb, fyb, mzb = loaded_forces(par, r, diag, ax, ay, diag[r, G_F1], diag[r, G_F2], vx, om)

    unloaded = rollover(par, st, r, code, lift1, lift2)
    status = STATUS_OK
    if unloaded >= _ROLLOVER:
        status = STATUS_ROLLOVER
    if diverged(fxb, fyb, mzb, vx, vy, om, x, y, psi):
        status = STATUS_DIVERGED
    diag[r, G_LIFT1] = f64(lift1)
    diag[r, G_LIFT2] = f64(lift2)
    diag[r, G_UNLOADED] = unloaded
    diag[r, G_STATUS] = f64(status)
    diag[r, G_AX] = ax
    diag[r, G_AY] = ay
    diag[r, G_VX] = vx
    diag[r, G_VY] = vy
    diag[r, G_VT1] = vt1
    diag[r, G_VT2] = vt2
    diag[r, G_SYNC] = f64(code)
    diag[r, G_FXB] = fxb
    diag[r, G_FYB] = fyb
    fx, fy = ground_vector(psi, fxb, fyb)                                  # body -> world at the current yaw
    diag[r, G_FX] = fx
    diag[r, G_FY] = fy
    diag[r, G_MZ] = mzb
    if code != SYNC_INTERMEDIATE:
        st[r, S_HEADF] = diag[r, G_F1]
        st[r, S_HEADF + 1] = diag[r, G_F2]
    return status


@wp.func
def write_row(par: Rows, diag: Rows, r: int, rows: wp.array3d(dtype=wp.float64), slot: int, t: f64, x: f64,
              y: f64, psi: f64, om: f64, r_s: f64):
    """rows[slot, r] = the SCENARIO.md row (``physics.outputs.column_names`` order) of the state
    at t [s] and the evaluation in diag (``physics.outputs.write_row``)."""
    ntot = shoes_num(par, r)
    vx = diag[r, G_VX]
    vy = diag[r, G_VY]
    ax = diag[r, G_FXB] / par[r, P_MASS]
    ay = diag[r, G_FYB] / par[r, P_MASS]
    v = wp.sqrt(vx * vx + vy * vy)
    beta = f64(wp.nan)                 # undefined below V_DIRECTION (MODEL.md section 2)
    kappa = f64(wp.nan)
    if v >= f64(V_DIRECTION):
        beta = wp.atan2(vy, vx)
        kappa = (vx * ay - vy * ax) / (v * v * v)
    gx = x + par[r, P_X0]
    gy = y + par[r, P_Y0]
    rows[slot, r, 0] = t
    rows[slot, r, 1] = gx
    rows[slot, r, 2] = gy
    rows[slot, r, 3] = psi
    rows[slot, r, 4] = vx
    rows[slot, r, 5] = vy
    rows[slot, r, 6] = om
    rows[slot, r, 7] = ax
    rows[slot, r, 8] = ay
    rows[slot, r, 9] = diag[r, G_MZ] / par[r, P_IZ]
    rows[slot, r, 10] = v
    rows[slot, r, 11] = beta
    rows[slot, r, 12] = kappa
    rows[slot, r, 13] = diag[r, G_VT1]
    rows[slot, r, 14] = diag[r, G_VT2]
    rows[slot, r, 15] = diag[r, G_F1]
    rows[slot, r, 16] = diag[r, G_F2]
    for i in range(4):
        rows[slot, r, 17 + i] = diag[r, G_T + i]
    k = _NBASE
    op = shoe_adr(par, r, SHOE_LOAD)
    for i in range(ntot):
        rows[slot, r, k + i] = diag[r, op + i]
    k = k + ntot
    sx, sy = ground_vector(psi, par[r, P_SENSOR], par[r, P_SENSOR + 1])
    rows[slot, r, k] = gx + sx
    rows[slot, r, k + 1] = gy + sy
    rows[slot, r, k + 2] = diag[r, G_R1]
    rows[slot, r, k + 3] = diag[r, G_R2]
    rows[slot, r, k + 4] = diag[r, G_LIFT1]
    rows[slot, r, k + 5] = diag[r, G_LIFT2]
    k = k + 6
    for b in range(4):
        block = SHOE_QX
        if b == 1:
            block = SHOE_QY
        elif b == 2:
            block = SHOE_MZ
        elif b == 3:
            block = SHOE_SLIP
        o = shoe_adr(par, r, block)
        for i in range(ntot):
            rows[slot, r, k + i] = diag[r, o + i]
        k = k + ntot
    rows[slot, r, k] = r_s * diag[r, G_F1]
    rows[slot, r, k + 1] = r_s * diag[r, G_F2]
    rows[slot, r, k + 2] = diag[r, G_F1] * diag[r, G_VT1]
    rows[slot, r, k + 3] = diag[r, G_F2] * diag[r, G_VT2]
    rows[slot, r, k + 4] = diag[r, G_STATUS]
