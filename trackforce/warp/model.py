"""One force evaluation in Warp, in the order of MODEL.md: kinematics -> history and contact
windows -> slip displacement -> loads -> shear -> wrench (``physics.step.evaluate_p``, stage by
stage: ``kinematics``, ``history``, ``window``, ``displacement``, ``loads``, ``shear``), float64,
one vehicle (a row ``r`` of the batch's arrays) per call; and its SCENARIO.md row (``write_row``).

The outputs go into the row's ``diag`` (``physics.layout``: G_*, SHOE_*, CELL_*, the window
starts and the head), as the numba kernel writes them.
"""

from __future__ import annotations

from ..physics.layout import (CELL_JX, CELL_JY, CELL_SLIP, CELL_UMZ, CELL_UX, CELL_UY, CELL_VSX, CELL_VSY, COL_SIZE,
                              COL_TRACK, G_AX, G_AY, G_F1, G_F2, G_FX, G_FXB, G_FY, G_FYB, G_LIFT1, G_LIFT2, G_MZ, G_R1,
                              G_R2, G_STATUS, G_SYNC, G_T, G_UNLOADED, G_VT1, G_VT2, G_VX, G_VY, GEOM_TRACK, GEOM_XC,
                              GEOM_YC, P_CELL_ADR, P_CELL_NUM, P_COL_ADR, P_COL_NUM, P_DT, P_ITER, P_IZ, P_K,
                              P_KX, P_KY, P_MASS, P_SENSOR, P_SLIP, P_VEPS, P_WHEEL_NUM, P_X0, P_Y0, S_FRESH, S_HEAD,
                              S_HEADA, S_HEADCS, S_HEADF, S_HEADU, S_PREVCS, S_PREVF, S_PREVU, S_PREVV, SHOE_LOAD,
                              SHOE_MZ, SHOE_QX, SHOE_QY, SHOE_SLIP, SHOE_UMZ, SHOE_UX, SHOE_UY)
from ..physics.outputs import BASE_COLUMNS, V_STILL
from ..physics.slip import SLIP_MATERIAL
from ..physics.step import (DIVERGED_POSITION, DIVERGED_SPEED, DIVERGED_YAW_RATE, ROLLOVER_TIME, STATUS_DIVERGED,
                            STATUS_OK, STATUS_ROLLOVER)
from .arrays import Hints, Rows, f64, get_signals, put_signals, cell_adr, head_adr, shoe_adr, shoes_num, window_adr
from .device import wp
from .displacement import displacement_coefficients, slip_displacement
from .history import SYNC_INTERMEDIATE, sync
from .kinematics import body_velocity, ground_vector, slip_velocity
from .loads import normal_loads
from .shear import shear_weight, shoe_forces, slip_speed
from .window import contact_window

__all__ = ["evaluate", "write_row"]

_NBASE = len(BASE_COLUMNS)
_ROLLOVER = wp.constant(wp.float64(ROLLOVER_TIME - 1e-9))
"""[s] a track unloaded this long rolls the vehicle over (``physics.step``'s test, in float64)."""


@wp.func
def _unit_forces(par: Rows, r: int, diag: Rows, vx: f64, vy: f64, om: f64, vt1: f64, vt2: f64):
    """Every cell's slip displacement j = |(jx, jy)| and slip velocity (sections 4-5), its unit
    force -w (Vsx, Vsy) and moment (section 6), and per shoe the sums of those and the mean slip
    displacement (SHOE_UX, SHOE_UY, SHOE_UMZ, SHOE_SLIP): all that the loads then scale."""
    ncell = int(par[r, P_CELL_NUM])
    geom = int(par[r, P_CELL_ADR])
    veps = par[r, P_VEPS]
    inv_k = f64(1.0) / par[r, P_K]
    o = cell_adr(par, r, 0)                     # cell block b of cell cc: o + b ncell + cc
    for cc in range(ncell):
        xc = par[r, geom + GEOM_XC * ncell + cc]
        yc = par[r, geom + GEOM_YC * ncell + cc]
        vt = vt1
        if par[r, geom + GEOM_TRACK * ncell + cc] != f64(0.0):
            vt = vt2
        vsx, vsy = slip_velocity(vx, vy, om, vt, xc, yc)
        jx = diag[r, o + CELL_JX * ncell + cc]
        jy = diag[r, o + CELL_JY * ncell + cc]
        j = wp.sqrt(jx * jx + jy * jy)
        w = shear_weight(j, inv_k, slip_speed(vsx, vsy, veps))
        ux = -w * vsx
        uy = -w * vsy
        diag[r, o + CELL_SLIP * ncell + cc] = j
        diag[r, o + CELL_VSX * ncell + cc] = vsx
        diag[r, o + CELL_VSY * ncell + cc] = vsy
        diag[r, o + CELL_UX * ncell + cc] = ux
        diag[r, o + CELL_UY * ncell + cc] = uy
        diag[r, o + CELL_UMZ * ncell + cc] = xc * uy - yc * ux
    nper = int(par[r, P_KX]) * int(par[r, P_KY])
    for shoe in range(shoes_num(par, r)):
        sj = f64(0.0)
        sx = f64(0.0)
        sy = f64(0.0)
        sm = f64(0.0)
        for cc in range(shoe * nper, shoe * nper + nper):
            sj = sj + diag[r, o + CELL_SLIP * ncell + cc]
            sx = sx + diag[r, o + CELL_UX * ncell + cc]
            sy = sy + diag[r, o + CELL_UY * ncell + cc]
            sm = sm + diag[r, o + CELL_UMZ * ncell + cc]
        diag[r, shoe_adr(par, r, SHOE_SLIP) + shoe] = sj / f64(nper)
        diag[r, shoe_adr(par, r, SHOE_UX) + shoe] = sx
        diag[r, shoe_adr(par, r, SHOE_UY) + shoe] = sy
        diag[r, shoe_adr(par, r, SHOE_UMZ) + shoe] = sm


@wp.func
def _displacements(par: Rows, st: Rows, dq: Hints, diag: Rows, r: int):
    """Each column's contact window (section 5, its signals into diag) and each cell's slip
    displacement vector (Eqs. 13-14) into CELL_JX, CELL_JY."""
    head = get_signals(st, r, S_HEAD)
    model = int(par[r, P_SLIP])
    ch = f64(1.0)
    sh = f64(0.0)
    if model == SLIP_MATERIAL:
        ch = st[r, S_HEADCS]
        sh = st[r, S_HEADCS + 1]
    put_signals(diag, r, head_adr(par, r), head)
    ncell = int(par[r, P_CELL_NUM])
    geom = int(par[r, P_CELL_ADR])
    ky = int(par[r, P_KY])
    ojx = cell_adr(par, r, CELL_JX)
    ojy = cell_adr(par, r, CELL_JY)
    for col in range(int(par[r, P_COL_NUM])):
        tau0, start = contact_window(par, st, dq, r, col, head)
        put_signals(diag, r, window_adr(par, r, col), start)
        j = int(par[r, int(par[r, P_COL_ADR]) + COL_SIZE * col + COL_TRACK])
        u, v, p, q = displacement_coefficients(model, head, ch, sh, start, j)
        for cc in range(col * ky, col * ky + ky):
            jx, jy = slip_displacement(u, v, p, q, par[r, geom + GEOM_XC * ncell + cc],
                                       par[r, geom + GEOM_YC * ncell + cc])
            diag[r, ojx + cc] = jx
            diag[r, ojy + cc] = jy


@wp.func
def evaluate(par: Rows, st: Rows, dq: Hints, diag: Rows, r: int, when: int, t: f64, x: f64, y: f64, psi: f64,
             vxw: f64, vyw: f64, om: f64, vt1: f64, vt2: f64) -> int:
    """The model at time t [s] for a hull at (x, y, psi) [m, m, rad] moving at ground-frame
    (vxw, vyw) [m/s] and om [rad/s], tracks at vt1 (right), vt2 (left) [m/s]: the numba
    kernel's ``evaluate_p`` with the history told ``when`` (``history.sync``). Everything goes
    into diag's row; returns the kernel status (STATUS_*)."""
    c = wp.cos(psi)
    s = wp.sin(psi)
    vx, vy = body_velocity(psi, vxw, vyw)                          # section 2
    code = sync(par, st, r, when, t, x, y, psi, vx, vy, om, vt1, vt2)

    # The loads' inputs: the previous step's acceleration and tractive forces (Decision 1).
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

    _displacements(par, st, dq, diag, r)                          # section 5
    n1 = int(par[r, P_WHEEL_NUM])
    ntot = shoes_num(par, r)
    lift1, lift2 = normal_loads(par, r, ax, ay, f1, f2, diag, shoe_adr(par, r, SHOE_LOAD), G_T)   # section 8
    _unit_forces(par, r, diag, vx, vy, om, vt1, vt2)              # sections 4, 6
    fxb, fyb, mzb = shoe_forces(par, r, diag, vx, om)             # sections 6, 7, 9
    m = par[r, P_MASS]
    for it in range(int(par[r, P_ITER])):                         # Decision 1's option
        ax = fxb / m
        ay = fyb / m
        lift1, lift2 = normal_loads(par, r, ax, ay, diag[r, G_F1], diag[r, G_F2], diag, shoe_adr(par, r, SHOE_LOAD),
                                    G_T)
        fxb, fyb, mzb = shoe_forces(par, r, diag, vx, om)
    diag[r, G_LIFT1] = f64(lift1)
    diag[r, G_LIFT2] = f64(lift2)
    if code != SYNC_INTERMEDIATE:                                 # Decision 2: rolling over
        unloaded = lift1 == n1 or lift2 == ntot - n1
        u = f64(0.0)
        if unloaded:
            u = st[r, S_PREVU] + par[r, P_DT]
        st[r, S_HEADU] = u
    diag[r, G_UNLOADED] = st[r, S_HEADU]
    status = STATUS_OK
    if st[r, S_HEADU] >= _ROLLOVER:
        status = STATUS_ROLLOVER
    finite = wp.abs(fxb) + wp.abs(fyb) + wp.abs(mzb) < f64(1e308)
    if not (finite and wp.sqrt(vx * vx + vy * vy) <= f64(DIVERGED_SPEED) and wp.abs(om) <= f64(DIVERGED_YAW_RATE)
            and wp.abs(x) <= f64(DIVERGED_POSITION) and wp.abs(y) <= f64(DIVERGED_POSITION)
            and wp.abs(psi) <= f64(DIVERGED_POSITION)):
        status = STATUS_DIVERGED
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
    fx, fy = ground_vector(psi, fxb, fyb)                         # body -> world at the current yaw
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
    beta = f64(0.0)
    kappa = f64(0.0)
    if v >= f64(V_STILL):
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
