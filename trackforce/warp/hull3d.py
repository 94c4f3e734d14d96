"""The 3-D hull's track forces in Warp (MODEL.md section 13): ``evaluate_3d``, the numba kernel
``physics.hull3d.evaluate_3d`` as Warp functions of the same names, in its order (its docstring
says what each stage models): the history in the hull's own plane (``history.sync``), the
windows and slip displacements of section 5, ``ground_point_slip`` (section 4 at the cells'
ground points), ``holding_shear`` (section 6 with the hold), ``shear.shoe_forces`` on each shoe's
terrain, ``shoe_resistance`` (section 7), ``contact_forces`` and ``nose_forces`` (section 13),
``tension_pulls`` (section 8), ``hull_wrench``, then rollover and divergence.

float64, one vehicle (row ``r``) per call, its inputs and outputs in the row's ``diag`` as the
numba kernel's (``physics.layout``: SHOE_LOAD, CONTACT_*, NOSEC_* in; CONTACT_F, CONTACT_MN,
NOSEC_F, G_PULL, G_* out), so a row of the batch and the numba kernel's diag compare slot for slot.
The contact rows come from MuJoCo Warp's contacts of the last step (``contacts``), the hull's pose
and velocities from its free joint (``kernels3d``). ``write_row_3d`` makes the SCENARIO.md row.
"""

from __future__ import annotations

import math

from ..physics.history import SYNC_INTERMEDIATE
from ..physics.hull3d import J_ZERO
from ..physics.layout import (CELL_JX, CELL_JY, CELL_SHEAR, CELL_SLIP, CELL_UMZ, CELL_UX, CELL_UY, CELL_VSX, CELL_VSY,
                              CONTACT_C, CONTACT_F, CONTACT_FR, CONTACT_INVK, CONTACT_MN, CONTACT_MU, CONTACT_N,
                              CONTACT_RES, G_F1, G_F2, G_FXB, G_FYB, G_FZB, G_LIFT1, G_LIFT2, G_MXB, G_MYB, G_MZ,
                              G_PULL, G_R1, G_R2, G_STATUS, G_SYNC, G_T, G_UNLOADED, G_VT1, G_VT2, G_VX, G_VY, GEOM_XC,
                              GEOM_YC, NOSE_DIR, NOSE_ROW, NOSE_TRACK, NOSEC_C, NOSEC_F, NOSEC_LOAD, NOSEC_MU, NOSEC_N,
                              NOSES, P_CELL_ADR, P_CELL_NUM, P_KX, P_KY, P_NOSE_ADR, P_SIN_APPROACH, P_SIN_DEPARTURE,
                              P_SLIP, P_TP, P_VEPS, P_WHEEL_NUM, P_X0, P_Y, P_Y0, S_FRESH, S_HEAD, S_HEADCS, S_HEADF,
                              S_PREVF, SHOE_LOAD, SHOE_MZ, SHOE_QX, SHOE_QY, SIG_PSI)
from ..physics.outputs import BASE_COLUMNS, THREE_D_COLUMNS, column_count
from ..physics.slip import SLIP_MATERIAL
from ..physics.step import (DIVERGED_POSITION, DIVERGED_SPEED, DIVERGED_YAW_RATE, STATUS_DIVERGED, STATUS_OK,
                            STATUS_ROLLOVER)
from .arrays import (Hints, Rows, cell_adr, contact_adr, f64, get_signals, head_adr, nose_adr, put_signals, shoe_adr,
                     shoes_num)
from .device import wp
from .displacement import slip_displacement
from .history import sync
from .kinematics import slip_velocity
from .loads import track_tensions
from .model import rollover, write_row
from .shear import _V_ZERO, one_minus_exp, shoe_forces, shoe_sums, slip_speed
from .window import contact_window

__all__ = ["contact_forces", "evaluate_3d", "ground_point_slip", "holding_shear", "hull_wrench", "nose_forces",
           "shoe_resistance", "tension_pulls", "deflection_column", "write_row_3d"]

_J_ZERO = wp.constant(wp.float64(J_ZERO))
_PI = wp.constant(wp.float64(math.pi))
_TWO_PI = wp.constant(wp.float64(2.0 * math.pi))
_NBASE = len(BASE_COLUMNS)
_N3D = len(THREE_D_COLUMNS)
_PER_VEHICLE = column_count(0, 0) - _NBASE
"""The planar row's columns beyond the base ones and five per shoe (sensor, resistances, ...)."""


@wp.func
def ground_point_slip(par: Rows, r: int, diag: Rows, wx: f64, wy: f64):
    """Section 4 at each cell's ground point (xc, yc, cz_ij): the hull's roll and pitch rates
    (wx, wy) [rad/s] move it by (wy cz, -wx cz) in the hull's plane, added to CELL_VSX, CELL_VSY."""
    ncell = int(par[r, P_CELL_NUM])
    nper = int(par[r, P_KX]) * int(par[r, P_KY])
    ovx = cell_adr(par, r, CELL_VSX)
    ovy = cell_adr(par, r, CELL_VSY)
    ocz = contact_adr(par, r, CONTACT_C + 2)
    for cc in range(ncell):
        cz = diag[r, ocz + cc // nper]
        diag[r, ovx + cc] = diag[r, ovx + cc] + wy * cz
        diag[r, ovy + cc] = diag[r, ovy + cc] - wx * cz


@wp.func
def holding_shear(par: Rows, st: Rows, r: int, diag: Rows):
    """Section 6 per cell with the hold of section 13: s = 1 - e^(-j/K) on the terrain under the
    cell's shoe (CONTACT_INVK), the unit force -s [Vs / |Vs|_reg + (1 - |Vs| / |Vs|_reg) J / |J|]
    (J in the hull frame: the material model's ground-frame J turned by -psi~) and its moment
    about the CoG; then the per-shoe sums (``shear.shoe_sums``)."""
    ncell = int(par[r, P_CELL_NUM])
    nper = int(par[r, P_KX]) * int(par[r, P_KY])
    geom = int(par[r, P_CELL_ADR])
    veps = par[r, P_VEPS]
    ch = f64(1.0)
    sh = f64(0.0)
    if int(par[r, P_SLIP]) == SLIP_MATERIAL:
        ch = st[r, S_HEADCS]
        sh = st[r, S_HEADCS + 1]
    oik = contact_adr(par, r, CONTACT_INVK)
    for cc in range(ncell):
        j = diag[r, cell_adr(par, r, CELL_SLIP) + cc]
        s = one_minus_exp(j * diag[r, oik + cc // nper])
        vsx = diag[r, cell_adr(par, r, CELL_VSX) + cc]
        vsy = diag[r, cell_adr(par, r, CELL_VSY) + cc]
        speed = slip_speed(vsx, vsy, veps)
        ux = f64(0.0)
        uy = f64(0.0)
        if speed >= _V_ZERO:
            hold = f64(0.0)
            if j > _J_ZERO:
                hold = s * (f64(1.0) - wp.sqrt(vsx * vsx + vsy * vsy) / speed) / j
            jx = diag[r, cell_adr(par, r, CELL_JX) + cc]
            jy = diag[r, cell_adr(par, r, CELL_JY) + cc]
            ux = -s * vsx / speed - hold * (ch * jx + sh * jy)
            uy = -s * vsy / speed - hold * (ch * jy - sh * jx)
        diag[r, cell_adr(par, r, CELL_SHEAR) + cc] = s
        diag[r, cell_adr(par, r, CELL_UX) + cc] = ux
        diag[r, cell_adr(par, r, CELL_UY) + cc] = uy
        diag[r, cell_adr(par, r, CELL_UMZ) + cc] = par[r, geom + GEOM_XC * ncell + cc] * uy - \
            par[r, geom + GEOM_YC * ncell + cc] * ux
    shoe_sums(par, r, diag)


@wp.func
def shoe_resistance(par: Rows, r: int, diag: Rows, vx: f64, wy: f64, wz: f64):
    """Eq. 65 per shoe: R_ij = -f_r P_ij u / sqrt(u^2 + v_eps^2) against the ground speed
    u = vx + wy cz_ij - y_j wz of the track line under it (CONTACT_RES); R_j into G_R1, G_R2."""
    op = shoe_adr(par, r, SHOE_LOAD)
    ofr = contact_adr(par, r, CONTACT_FR)
    ocz = contact_adr(par, r, CONTACT_C + 2)
    ores = contact_adr(par, r, CONTACT_RES)
    n1 = int(par[r, P_WHEEL_NUM])
    veps = par[r, P_VEPS]
    ntot = shoes_num(par, r)
    for shoe in range(ntot):
        j = 0
        if shoe >= n1:
            j = 1
        u = vx + wy * diag[r, ocz + shoe] - par[r, P_Y + j] * wz
        denom = wp.sqrt(u * u + veps * veps)
        load = diag[r, op + shoe]
        res = f64(0.0)
        if load > f64(0.0) and denom >= _V_ZERO:
            res = -diag[r, ofr + shoe] * load * u / denom
        diag[r, ores + shoe] = res
    diag[r, G_R1] = _sum(diag, r, ores, 0, n1)
    diag[r, G_R2] = _sum(diag, r, ores, n1, ntot)


@wp.func
def _sum(diag: Rows, r: int, o: int, lo: int, hi: int) -> f64:
    """diag[r, o + lo] + ... + diag[r, o + hi - 1], in order."""
    total = f64(0.0)
    for k in range(lo, hi):
        total = total + diag[r, o + k]
    return total


@wp.func
def contact_forces(par: Rows, r: int, diag: Rows):
    """Section 13: each shoe's (Qx_ij + R_ij, Qy_ij) in its contact's tangent plane, t = the hull's
    x axis projected onto the plane normal to n_ij (normalised), l = n x t: F = (Qx + R) t + Qy l
    (CONTACT_F, hull frame) at c_ij, and its moment about n_ij there, Mz_ij less the moment of
    (Qx, Qy) at c_ij (CONTACT_MN)."""
    ntot = shoes_num(par, r)
    oqx = shoe_adr(par, r, SHOE_QX)
    oqy = shoe_adr(par, r, SHOE_QY)
    omz = shoe_adr(par, r, SHOE_MZ)
    on = contact_adr(par, r, CONTACT_N)
    oc = contact_adr(par, r, CONTACT_C)
    of = contact_adr(par, r, CONTACT_F)
    ores = contact_adr(par, r, CONTACT_RES)
    omn = contact_adr(par, r, CONTACT_MN)
    for shoe in range(ntot):
        nx = diag[r, on + shoe]
        ny = diag[r, on + ntot + shoe]
        nz = diag[r, on + 2 * ntot + shoe]
        tx = f64(1.0) - nx * nx                 # x - (x . n) n
        ty = -nx * ny
        tz = -nx * nz
        norm = wp.sqrt(tx * tx + ty * ty + tz * tz)
        if norm < f64(1e-9):                    # a contact normal along the hull's x axis
            tx = -nz * nx
            ty = -nz * ny
            tz = f64(1.0) - nz * nz
            norm = wp.sqrt(wp.max(f64(1.0) - nz * nz, f64(1e-18)))
        tx = tx / norm
        ty = ty / norm
        tz = tz / norm
        lx = ny * tz - nz * ty
        ly = nz * tx - nx * tz
        lz = nx * ty - ny * tx
        qx = diag[r, oqx + shoe] + diag[r, ores + shoe]
        qy = diag[r, oqy + shoe]
        diag[r, of + shoe] = qx * tx + qy * lx
        diag[r, of + ntot + shoe] = qx * ty + qy * ly
        diag[r, of + 2 * ntot + shoe] = qx * tz + qy * lz
        cx = diag[r, oc + shoe]
        cy = diag[r, oc + ntot + shoe]
        diag[r, omn + shoe] = diag[r, omz + shoe] - (cx * diag[r, oqy + shoe] - cy * diag[r, oqx + shoe])


@wp.func
def nose_forces(par: Rows, r: int, diag: Rows, v: wp.vec3d, w: wp.vec3d, vt1: f64, vt2: f64):
    """Section 13, the track noses: the saturated shear -mu N s / sqrt(|s|^2 + v_eps^2) against the
    slip velocity s of the track there (the hull's point c moving at v + w x c [m/s], hull frame,
    plus the track running along the nose at Vt_j, less its part along the normal) into NOSEC_F."""
    rows = int(par[r, P_NOSE_ADR])
    veps = par[r, P_VEPS]
    on = nose_adr(par, r, NOSEC_N)
    oc = nose_adr(par, r, NOSEC_C)
    of = nose_adr(par, r, NOSEC_F)
    for k in range(NOSES):
        load = diag[r, nose_adr(par, r, NOSEC_LOAD) + k]
        f = wp.vec3d()
        if load > f64(0.0):
            row = rows + NOSE_ROW * k
            vt = vt2
            if par[r, row + NOSE_TRACK] == f64(0.0):
                vt = vt1
            c = wp.vec3d(diag[r, oc + k], diag[r, oc + NOSES + k], diag[r, oc + 2 * NOSES + k])
            dirn = wp.vec3d(par[r, row + NOSE_DIR], par[r, row + NOSE_DIR + 1], par[r, row + NOSE_DIR + 2])
            s = v + wp.cross(w, c) + vt * dirn
            n = wp.vec3d(diag[r, on + k], diag[r, on + NOSES + k], diag[r, on + 2 * NOSES + k])
            s = s - wp.dot(s, n) * n
            speed = wp.sqrt(wp.dot(s, s) + veps * veps)
            if speed >= _V_ZERO:
                f = (-diag[r, nose_adr(par, r, NOSEC_MU) + k] * load / speed) * s
        for a in range(3):
            diag[r, of + a * NOSES + k] = f[a]


@wp.func
def tension_pulls(par: Rows, st: Rows, r: int, diag: Rows):
    """Section 8's track tensions (Eqs. 28-39) from the previous step's tractive forces (zero at
    the first step) into G_T, and their pulls on the end wheels towards the hull (Eqs. 40-43),
    t_1j = T_1j sin(theta_f), t_nj = T_nj sin(theta_r), into G_PULL."""
    for j in range(2):
        f = st[r, S_PREVF + j]
        if st[r, S_FRESH] == f64(1.0):
            f = f64(0.0)
        t1, tn = track_tensions(par[r, P_TP], f)
        diag[r, G_T + 2 * j] = t1
        diag[r, G_T + 2 * j + 1] = tn
        diag[r, G_PULL + 2 * j] = t1 * par[r, P_SIN_APPROACH + j]
        diag[r, G_PULL + 2 * j + 1] = tn * par[r, P_SIN_DEPARTURE + j]


@wp.func
def _vec(diag: Rows, r: int, o: int, stride: int, k: int) -> wp.vec3d:
    """The vector of item k of the three blocks of ``stride`` values at o (x, y, z)."""
    return wp.vec3d(diag[r, o + k], diag[r, o + stride + k], diag[r, o + 2 * stride + k])


@wp.func
def hull_wrench(par: Rows, r: int, diag: Rows):
    """The track forces' wrench about the CoG, hull frame: (F, M) [N, N m] of the shoes' forces at
    their contact points with their own moments about the normals, and of the noses' (the
    tensions' pulls are internal to the vehicle)."""
    ntot = shoes_num(par, r)
    oc = contact_adr(par, r, CONTACT_C)
    of = contact_adr(par, r, CONTACT_F)
    on = contact_adr(par, r, CONTACT_N)
    omn = contact_adr(par, r, CONTACT_MN)
    force = wp.vec3d()
    moment = wp.vec3d()
    for shoe in range(ntot):
        g = _vec(diag, r, of, ntot, shoe)
        force = force + g
        moment = moment + wp.cross(_vec(diag, r, oc, ntot, shoe), g) + diag[r, omn + shoe] * _vec(diag, r, on, ntot,
                                                                                                   shoe)
    for k in range(NOSES):
        g = _vec(diag, r, nose_adr(par, r, NOSEC_F), NOSES, k)
        force = force + g
        moment = moment + wp.cross(_vec(diag, r, nose_adr(par, r, NOSEC_C), NOSES, k), g)
    return force, moment


@wp.func
def liftoffs(par: Rows, r: int, diag: Rows):
    """Shoes of each track without load (no contact)."""
    op = shoe_adr(par, r, SHOE_LOAD)
    n1 = int(par[r, P_WHEEL_NUM])
    lift1 = int(0)
    lift2 = int(0)
    for shoe in range(shoes_num(par, r)):
        if not diag[r, op + shoe] > f64(0.0):
            if shoe < n1:
                lift1 = lift1 + 1
            else:
                lift2 = lift2 + 1
    return lift1, lift2


@wp.func
def evaluate_3d(par: Rows, st: Rows, dq: Hints, diag: Rows, r: int, when: int, t: f64, v: wp.vec3d, w: wp.vec3d,
                vt1: f64, vt2: f64, o: wp.vec3d, upright: f64) -> int:
    """The 3-D hull's track forces at time t [s] (the module docstring; ``physics.hull3d.evaluate_3d``)
    for the CoG velocity v [m/s] and angular velocity w [rad/s] in the hull frame, track speeds
    vt1 (right), vt2 (left) [m/s], the CoG at o [m] (the divergence check), ``upright`` the world z
    component of the hull's z axis; the history told ``when`` (``history.sync``). The contact
    inputs are in diag already; returns the kernel status (STATUS_*)."""
    zero = f64(0.0)
    code = sync(par, st, r, when, t, zero, zero, zero, v[0], v[1], w[2], vt1, vt2)   # section 13: in the hull's plane
    head = get_signals(st, r, S_HEAD)
    put_signals(diag, r, head_adr(par, r), head)
    if code != SYNC_INTERMEDIATE:
        st[r, S_HEADCS] = wp.cos(head[SIG_PSI])
        st[r, S_HEADCS + 1] = wp.sin(head[SIG_PSI])
    contact_window(par, st, dq, r, head, diag)                        # section 5
    slip_displacement(par, st, r, head, diag)                         # section 5
    slip_velocity(par, r, diag, v[0], v[1], w[2], vt1, vt2)           # section 4, at the CoG's velocity
    ground_point_slip(par, r, diag, w[0], w[1])                       # ... and the cells' ground points'
    holding_shear(par, st, r, diag)                                   # section 6, with the hold
    shoe_forces(par, r, diag, contact_adr(par, r, CONTACT_MU))        # section 6: mu of each shoe's terrain
    shoe_resistance(par, r, diag, v[0], w[1], w[2])                   # section 7
    contact_forces(par, r, diag)                                      # section 13: in the contact planes
    nose_forces(par, r, diag, v, w, vt1, vt2)
    tension_pulls(par, st, r, diag)                                   # section 8, Eqs. 28-43
    force, moment = hull_wrench(par, r, diag)
    lift1, lift2 = liftoffs(par, r, diag)
    unloaded = rollover(par, st, r, code, lift1, lift2)
    status = STATUS_OK
    if upright < f64(0.0):
        status = STATUS_ROLLOVER
    total = wp.abs(force[0]) + wp.abs(force[1]) + wp.abs(force[2]) + wp.abs(moment[0]) + wp.abs(moment[1]) + \
        wp.abs(moment[2])
    if not (wp.isfinite(total) and wp.length(v) <= f64(DIVERGED_SPEED) and wp.length(w) <= f64(DIVERGED_YAW_RATE)
            and wp.abs(o[0]) <= f64(DIVERGED_POSITION) and wp.abs(o[1]) <= f64(DIVERGED_POSITION)
            and wp.abs(o[2]) <= f64(DIVERGED_POSITION)):
        status = STATUS_DIVERGED
    diag[r, G_LIFT1] = f64(lift1)
    diag[r, G_LIFT2] = f64(lift2)
    diag[r, G_UNLOADED] = unloaded
    diag[r, G_STATUS] = f64(status)
    diag[r, G_VX] = v[0]
    diag[r, G_VY] = v[1]
    diag[r, G_VT1] = vt1
    diag[r, G_VT2] = vt2
    diag[r, G_SYNC] = f64(code)
    diag[r, G_FXB] = force[0]
    diag[r, G_FYB] = force[1]
    diag[r, G_FZB] = force[2]
    diag[r, G_MXB] = moment[0]
    diag[r, G_MYB] = moment[1]
    diag[r, G_MZ] = moment[2]
    if code != SYNC_INTERMEDIATE:
        st[r, S_HEADF] = diag[r, G_F1]
        st[r, S_HEADF + 1] = diag[r, G_F2]
    return status


@wp.func
def write_row_3d(par: Rows, diag: Rows, r: int, rows: wp.array3d(dtype=wp.float64), slot: int, t: f64, o: wp.vec3d,
                 rm: wp.mat33d, v: wp.vec3d, om: f64, r_s: f64, sensor: wp.vec3d):
    """rows[slot, r] = the 3-D hull's SCENARIO.md row (``physics.outputs.write_row_3d``) at t [s]:
    the planar columns at the CoG's ground position o [m] with the heading kept near psi~ (continuous),
    the hull-frame velocity v [m/s] and yaw rate om; the sensor at o + R ``sensor``; then z, roll,
    pitch [m, rad], vz [m/s], the sensor's height, each wheel's deflection (written by the caller
    from ``deflection_column``) and contact (its load > 0). rm: the hull's rotation (hull to world)."""
    psi = diag[r, head_adr(par, r) + SIG_PSI]
    yaw = wp.atan2(rm[1, 0], rm[0, 0])
    gap = yaw - psi
    gap = gap - _TWO_PI * wp.floor(gap / _TWO_PI)                    # Python's %: in [0, 2 pi)
    if gap > _PI:
        gap = gap - _TWO_PI
    yaw = psi + gap
    roll = wp.atan2(rm[2, 1], rm[2, 2])
    pitch = wp.asin(wp.clamp(-rm[2, 0], f64(-1.0), f64(1.0)))
    write_row(par, diag, r, rows, slot, t, o[0] - par[r, P_X0], o[1] - par[r, P_Y0], yaw, om, r_s)
    ntot = shoes_num(par, r)
    s = o + rm * sensor
    k = _NBASE + ntot                                                   # sensor_x, sensor_y
    rows[slot, r, k] = s[0]
    rows[slot, r, k + 1] = s[1]
    k = _NBASE + 5 * ntot + _PER_VEHICLE                                # after the planar columns
    rows[slot, r, k] = o[2]
    rows[slot, r, k + 1] = roll
    rows[slot, r, k + 2] = pitch
    rows[slot, r, k + 3] = v[2]
    rows[slot, r, k + 4] = s[2]
    k = deflection_column(par, r) + ntot
    op = shoe_adr(par, r, SHOE_LOAD)
    for i in range(ntot):
        touch = f64(0.0)
        if diag[r, op + i] > f64(0.0):
            touch = f64(1.0)
        rows[slot, r, k + i] = touch


@wp.func
def deflection_column(par: Rows, r: int) -> int:
    """Column of the first wheel's suspension deflection in the 3-D hull's row (after the planar
    columns and THREE_D_COLUMNS, ``physics.outputs.column_names``)."""
    return _NBASE + 5 * shoes_num(par, r) + _PER_VEHICLE + _N3D
