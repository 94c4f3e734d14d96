"""One force evaluation, in the order of MODEL.md: kinematics -> loads -> slip -> shear -> wrench.

``evaluate`` is the whole model for one vehicle at one instant. It reads the hull state and the
track speeds, brings the track history to the current time (``history.sync``), computes the
shoe loads from the previous step's acceleration and tractive forces (section 8, Decision 1),
the slip displacement of every cell (section 5), the cell shear forces (section 6), the motion
resistance (section 7), and the wrench on the hull at the CoG (section 9, Eqs. 66-68). All
inputs and outputs are SI; frames as MODEL.md section 1.

Outputs go into ``diag``, a flat float64 array whose slots are the ``G_*`` constants below:
the world-frame wrench to write into ``xfrc_applied`` (G_FX, G_FY, G_MZ), the body-frame force,
track forces F_j, resistances R_j, tensions, lift-off counts, the accelerations the loads used,
then per shoe (right track front to rear, then left) P, Qx, Qy, Mz and the mean slip
displacement, then per cell the slip displacement and slip velocity; after the per-column
blocks (signals at each window start) and the head, per-cell and per-shoe scratch.
"""

from __future__ import annotations

import math

from numba import njit

from .history import SYNC_INTERMEDIATE, sync, window_starts
from .layout import NSIG, S_FRESH, S_HEADA, S_HEADCS, S_HEADF, S_HEADU, S_PREVCS, S_PREVF, S_PREVU, S_PREVV
from .loads import normal_loads
from .params import (CELL_TRACK, CELL_X, CELL_Y, COL_STRIDE, COL_TRACK, P_DT, P_FR, P_ITER, P_K, P_KX, P_KY,
                     P_MASS, P_MU, P_N1, P_N2, P_NCELL, P_NCOL, P_OFF_CELL, P_OFF_COL, P_SLIP, P_VEPS, P_Y1, P_Y2)
from .ptr import fptr, fptr_at, iptr
from .shear import motion_resistance, shear_weight, slip_speed
from .slip import SLIP_MATERIAL, displacement_coefficients, slip_velocity

G_FX, G_FY, G_MZ = 0, 1, 2            # world-frame wrench at the CoG [N, N, N m]
G_FXB, G_FYB = 3, 4                   # body-frame force [N]
G_F1, G_F2 = 5, 6                     # tractive force F_j = sum_i Qx_ij [N]
G_R1, G_R2 = 7, 8                     # motion resistance R_j [N]
G_T = 9                               # T_11, T_n1, T_12, T_n2 [N] (4 slots)
G_LIFT1, G_LIFT2 = 13, 14             # shoes clamped at zero load
G_AX, G_AY = 15, 16                   # body-frame acceleration the loads used [m/s^2]
G_VX, G_VY = 17, 18                   # body-frame velocity [m/s]
G_SYNC = 19                           # what history.sync did (SYNC_*)
G_VT1, G_VT2 = 20, 21                 # track speeds used [m/s]
G_STATUS = 22                         # STATUS_* of this evaluation
G_UNLOADED = 23                       # how long a track has carried no load [s] (Decision 2)
G_SHOE = 24                           # then 5 blocks of ntot: P, Qx, Qy, Mz, mean slip
COLBLK = NSIG                         # per column scratch: the signals at tau0

STATUS_OK, STATUS_ROLLOVER, STATUS_DIVERGED = 0, 1, 2
"""What an evaluation reports in G_STATUS: 0 ok; 1 a track has carried no load for
ROLLOVER_TIME or longer (the vehicle is rolling over, beyond this planar model: MODEL.md section
8, Decision 2); 2 the state or the forces left finite, physically meaningful ranges (the
simulation diverged: see DIVERGED_*)."""
ROLLOVER_TIME = 0.1
"""[s] how long a track may carry no load before the vehicle counts as rolling over (MODEL.md
section 8, Decision 2: shorter episodes, e.g. an impact against a wall, only show in the
lift-off counts)."""
DIVERGED_SPEED = 1.0e3
"""[m/s] a hull speed no tracked vehicle reaches: beyond it the simulation has diverged."""
DIVERGED_YAW_RATE = 1.0e3
"""[rad/s] likewise for the yaw rate."""
DIVERGED_POSITION = 1.0e9
"""[m] and [rad]: positions and yaw beyond which float64 keeps too few digits for the model
(its slip displacements are differences of positions)."""


def diag_size(par) -> int:
    """Length of the ``diag`` array for parameters ``par``."""
    ntot = int(par[P_N1]) + int(par[P_N2])
    return G_SHOE + 8 * ntot + 6 * int(par[P_NCELL]) + COLBLK * int(par[P_NCOL]) + NSIG


@njit(cache=True, error_model="numpy", inline="always")
def _unit_shoe_sums(par, diag, off_p, ou, ous):
    """Per shoe, the sums over its cells of the unit forces (ux, uy) = -w (Vsx, Vsy) and unit
    moments xc uy - yc ux at ``ou`` (three blocks of ncell), into three blocks of ntot at
    ``ous``, and the mean slip displacement into diag's shoe block. A cell's force is mu P_cell
    times its unit force and P_cell is the same for the kx ky cells of a shoe (contiguous), so
    these sums are all the loads need: they do not depend on the loads (section 6)."""
    ncell = int(par[P_NCELL])
    ntot = int(par[P_N1]) + int(par[P_N2])
    nper = int(par[P_KX]) * int(par[P_KY])
    ocj = off_p + 5 * ntot
    for shoe in range(ntot):
        sj = sx = sy = sm = 0.0
        for cc in range(shoe * nper, shoe * nper + nper):
            sj += diag[ocj + cc]
            sx += diag[ou + cc]
            sy += diag[ou + ncell + cc]
            sm += diag[ou + 2 * ncell + cc]
        diag[off_p + 4 * ntot + shoe] = sj / nper
        diag[ous + shoe] = sx
        diag[ous + ntot + shoe] = sy
        diag[ous + 2 * ntot + shoe] = sm


@njit(cache=True, error_model="numpy", inline="always")
def _shear_pass(par, diag, off_p, ous, vx, om):
    """Shoe forces and moments from the shoe loads in diag and the unit sums at ``ous``
    (``_unit_shoe_sums``): Q_ij = mu P_ij / (kx ky) times the shoe's sum (Eqs. 55-64); then
    the track sums and resistances (``_track_sums``). Returns the body-frame (Fx, Fy, Mz)."""
    ntot = int(par[P_N1]) + int(par[P_N2])
    scale = par[P_MU] / (int(par[P_KX]) * int(par[P_KY]))
    for shoe in range(ntot):
        load = diag[off_p + shoe]
        k = scale * load if load > 0.0 else 0.0             # a lifted shoe makes no force
        diag[off_p + ntot + shoe] = k * diag[ous + shoe]
        diag[off_p + 2 * ntot + shoe] = k * diag[ous + ntot + shoe]
        diag[off_p + 3 * ntot + shoe] = k * diag[ous + 2 * ntot + shoe]
    return _track_sums(par, diag, off_p, vx, om)


@njit(cache=True, error_model="numpy")
def _track_sums(par, diag, off_p, vx, om):
    """Track forces F_j, resistances R_j (section 7) and the body-frame wrench (Eqs. 66-68)
    from the shoe sums in diag."""
    n1 = int(par[P_N1])
    ntot = n1 + int(par[P_N2])
    oqx, oqy, omz = off_p + ntot, off_p + 2 * ntot, off_p + 3 * ntot
    veps = par[P_VEPS]
    fyb = 0.0
    mzb = 0.0
    f1 = 0.0
    f2 = 0.0
    load1 = 0.0
    load2 = 0.0
    for i in range(ntot):
        fyb += diag[oqy + i]
        mzb += diag[omz + i]
        if i < n1:
            f1 += diag[oqx + i]
            load1 += diag[off_p + i]
        else:
            f2 += diag[oqx + i]
            load2 += diag[off_p + i]
    y1, y2 = par[P_Y1], par[P_Y2]
    r1 = motion_resistance(par[P_FR], load1, vx, om, y1, veps)
    r2 = motion_resistance(par[P_FR], load2, vx, om, y2, veps)
    fxb = f1 + f2 + r1 + r2                                   # Eq. 66
    mzb += -y1 * r1 - y2 * r2                                 # Eq. 68
    diag[G_F1], diag[G_F2], diag[G_R1], diag[G_R2] = f1, f2, r1, r2
    return fxb, fyb, mzb


@njit(cache=True, error_model="numpy")
def evaluate(par, st, dq, diag, t, x, y, psi, vxw, vyw, om, vt1, vt2, epoch):
    """``evaluate_p`` on arrays: see there. par, st, diag float64 and dq int32, C-contiguous."""
    evaluate_p(fptr(par), fptr(st), iptr(dq), fptr(diag), t, x, y, psi, vxw, vyw, om, vt1, vt2, epoch)


@njit(cache=True, error_model="numpy")
def evaluate_p(par, st, dq, diag, t, x, y, psi, vxw, vyw, om, vt1, vt2, epoch):
    """The model at time t [s] for a hull at (x, y, psi) [m, m, rad] moving at world-frame
    (vxw, vyw) [m/s] and om [rad/s], with tracks at vt1 (right), vt2 (left) [m/s].

    The loads use the previous step's body-frame acceleration, taken from the velocity change
    over that step, and its tractive forces; the first evaluation after a (re)build of the history
    uses zero acceleration and tractive force (MODEL.md section 8, Decision 1). ``st`` is the
    vehicle's state (``history``), ``dq`` its contact-window search hints (any contents give the
    same results). ``epoch`` is not used any more (the history needs no cache to validate); it
    stays so that callers keep working.

    Writes everything into ``diag`` (``G_*`` slots); returns nothing.
    """
    c, s = math.cos(psi), math.sin(psi)
    vx = c * vxw + s * vyw                                    # body-frame velocity (Eqs. 1-9)
    vy = -s * vxw + c * vyw
    ncell = int(par[P_NCELL])
    ncol = int(par[P_NCOL])
    n1 = int(par[P_N1])
    ntot = n1 + int(par[P_N2])
    off_p = G_SHOE
    ocj = off_p + 5 * ntot
    ocx, ocy = ocj + ncell, ocj + 2 * ncell
    ocol = ocj + 3 * ncell
    ohead = ocol + COLBLK * ncol
    head = fptr_at(diag, ohead)
    code = sync(par, st, head, t, x, y, psi, vx, vy, om, vt1, vt2)

    # Loads' inputs: the previous step's acceleration and tractive forces (section 8, Decision 1).
    # The acceleration is the hull's velocity change over the previous step, in the body frame of
    # that step's yaw: with MuJoCo's Euler step this is its qacc (to rounding), it includes every
    # force MuJoCo applied (walls, payloads), and unlike qacc it is carried by the saved state.
    if st[S_FRESH] == 1.0:
        ax = 0.0
        ay = 0.0
        f1 = 0.0
        f2 = 0.0
    else:
        f1 = st[S_PREVF]
        f2 = st[S_PREVF + 1]
        if code == SYNC_INTERMEDIATE:
            ax = st[S_HEADA]
            ay = st[S_HEADA + 1]
        else:
            cp, sp = st[S_PREVCS], st[S_PREVCS + 1]            # of the newest committed yaw
            dt = par[P_DT]
            ax = (cp * vxw + sp * vyw - st[S_PREVV]) / dt
            ay = (-sp * vxw + cp * vyw - st[S_PREVV + 1]) / dt
    if code != SYNC_INTERMEDIATE:
        st[S_HEADA] = ax
        st[S_HEADA + 1] = ay
        st[S_HEADCS] = c                                      # the head's yaw is psi
        st[S_HEADCS + 1] = s

    # Contact windows (section 5) and each cell's slip displacement vector from its column's
    # coefficients; independent of the loads.
    model = int(par[P_SLIP])
    window_starts(par, st, dq, head, diag, ocol)
    ch, sh = 1.0, 0.0                                        # only the material model uses them
    if model == SLIP_MATERIAL:
        ch, sh = st[S_HEADCS], st[S_HEADCS + 1]
    off_cell = int(par[P_OFF_CELL])
    oxc, oyc, otr = off_cell + CELL_X * ncell, off_cell + CELL_Y * ncell, off_cell + CELL_TRACK * ncell
    off_col = int(par[P_OFF_COL])
    ky = int(par[P_KY])
    ow = ohead + NSIG                                        # scratch: jx, then j/K, then ux
    oden = ow + ncell                                        # scratch: jy, then |Vs|_reg, then uy
    col = -1
    mc = ky - 1
    u = v = p = q = 0.0
    for cc in range(ncell):                                  # a column's ky cells are contiguous
        mc += 1
        if mc == ky:                                         # the next column (one loop over the
            mc = 0                                           # cells: no short inner loops)
            col += 1
            j = int(par[off_col + COL_STRIDE * col + COL_TRACK])
            u, v, p, q = displacement_coefficients(model, head, ch, sh, diag, ocol + COLBLK * col, j)
        xc, yc = par[oxc + cc], par[oyc + cc]
        diag[ow + cc] = u + xc * p - yc * q
        diag[oden + cc] = v + xc * q + yc * p

    # Loads (section 8) from the previous step's acceleration and tractive forces.
    m = par[P_MASS]
    tens = fptr_at(diag, G_T)
    loads_view = fptr_at(diag, off_p)
    lift1, lift2 = normal_loads(par, ax, ay, f1, f2, loads_view, tens)

    # Every cell: slip displacement and velocity (sections 4-5), then its unit force -w Vs with
    # w = (1 - e^(-j/K)) / |Vs|_reg (section 6; the force is mu P_cell times it), in passes over
    # contiguous arrays with independent iterations: they vectorise (the square roots, the
    # exponential, the division), where one loop per cell was bound by the latency of each
    # cell's sqrt, exp and division. Only the per-shoe scaling by the loads is left after.
    veps = par[P_VEPS]
    inv_k = 1.0 / par[P_K]
    for cc in range(ncell):
        xc, yc = par[oxc + cc], par[oyc + cc]
        jx, jy = diag[ow + cc], diag[oden + cc]
        vsx, vsy = slip_velocity(vx, vy, om, vt2 if par[otr + cc] != 0.0 else vt1, xc, yc)
        disp = math.sqrt(jx * jx + jy * jy)
        diag[ocj + cc] = disp
        diag[ocx + cc] = vsx
        diag[ocy + cc] = vsy
        diag[ow + cc] = disp * inv_k
        diag[oden + cc] = slip_speed(vsx, vsy, veps)
    ouy, omu = oden, oden + ncell                             # scratch: unit forces and moment
    for cc in range(ncell):
        w = shear_weight(diag[ow + cc], diag[oden + cc])
        ux = -w * diag[ocx + cc]
        uy = -w * diag[ocy + cc]
        diag[ow + cc] = ux
        diag[ouy + cc] = uy
        diag[omu + cc] = par[oxc + cc] * uy - par[oyc + cc] * ux
    ous = omu + ncell                                         # scratch: their sums per shoe
    _unit_shoe_sums(par, diag, off_p, ow, ous)
    fxb, fyb, mzb = _shear_pass(par, diag, off_p, ous, vx, om)

    # Optionally iterate loads and shear to consistency within the step (Decision 1, option).
    for it in range(int(par[P_ITER])):
        ax = fxb / m
        ay = fyb / m
        lift1, lift2 = normal_loads(par, ax, ay, diag[G_F1], diag[G_F2], loads_view, tens)
        fxb, fyb, mzb = _shear_pass(par, diag, off_p, ous, vx, om)

    diag[G_LIFT1] = lift1
    diag[G_LIFT2] = lift2
    # Decision 2: a track that carries nothing for ROLLOVER_TIME means the vehicle rolls over.
    if code != SYNC_INTERMEDIATE:
        unloaded = lift1 == n1 or lift2 == ntot - n1
        st[S_HEADU] = st[S_PREVU] + par[P_DT] if unloaded else 0.0
    diag[G_UNLOADED] = st[S_HEADU]
    status = STATUS_ROLLOVER if st[S_HEADU] >= ROLLOVER_TIME - 1e-9 else STATUS_OK
    if not (abs(fxb) + abs(fyb) + abs(mzb) < math.inf and math.sqrt(vx * vx + vy * vy) <= DIVERGED_SPEED
            and abs(om) <= DIVERGED_YAW_RATE and abs(x) <= DIVERGED_POSITION and abs(y) <= DIVERGED_POSITION
            and abs(psi) <= DIVERGED_POSITION):
        status = STATUS_DIVERGED
    diag[G_STATUS] = status
    diag[G_AX], diag[G_AY] = ax, ay
    diag[G_VX], diag[G_VY] = vx, vy
    diag[G_VT1], diag[G_VT2] = vt1, vt2
    diag[G_SYNC] = code
    diag[G_FXB], diag[G_FYB] = fxb, fyb
    diag[G_FX] = c * fxb - s * fyb                            # body -> world at the current yaw
    diag[G_FY] = s * fxb + c * fyb
    diag[G_MZ] = mzb
    if code != SYNC_INTERMEDIATE:
        st[S_HEADF] = diag[G_F1]
        st[S_HEADF + 1] = diag[G_F2]
