"""One force evaluation, in the order of MODEL.md: kinematics -> loads -> slip -> shear -> wrench.

``evaluate`` is the whole model for one vehicle at one instant. It reads the hull state and the
track speeds, brings the track history to the current time (``history.sync``), computes the
shoe loads from the previous step's acceleration and tractive forces (section 8, Decision 1),
the slip displacement of every cell (section 5), the cell shear forces (section 6), the motion
resistance (section 7), and the wrench on the hull at the CoG (section 9, Eqs. 66-68). All
inputs and outputs are SI; frames as MODEL.md section 1.

Outputs go into ``diag``, a flat float64 array laid out in ``layout``: the world-frame wrench to
write into ``xfrc_applied`` (G_FX, G_FY, G_MZ), the body-frame force, track forces F_j,
resistances R_j, tensions, lift-off counts, the accelerations the loads used; then per shoe
(right track front to rear, then left) P, Qx, Qy, Mz and the mean slip displacement (SHOE_*),
per cell the slip displacement and slip velocity (CELL_*), each beside its own named scratch
blocks; then the signals at each column's window start and now (the head).
"""

from __future__ import annotations

import math

from numba import njit

from .history import SYNC_INTERMEDIATE, sync
from .window import window_starts
from .layout import (CELL_JX, CELL_JY, CELL_SLIP, CELL_UMZ, CELL_UX, CELL_UY, CELL_VSX, CELL_VSY, COL_SIZE, COL_TRACK,
                     G_AX, G_AY, G_F1, G_F2, G_FX, G_FXB, G_FY, G_FYB, G_LIFT1, G_LIFT2, G_MZ, G_R1, G_R2, G_STATUS,
                     G_SYNC, G_T, G_UNLOADED, G_VT1, G_VT2, G_VX, G_VY, GEOM_TRACK, GEOM_XC, GEOM_YC, P_CELL_ADR,
                     P_COL_ADR, P_DT, P_FR, P_ITER, P_K, P_KX, P_KY, P_MASS, P_MU, P_SLIP, P_VEPS, P_Y, S_FRESH,
                     S_HEADA, S_HEADCS, S_HEADF, S_HEADU, S_PREVCS, S_PREVF, S_PREVU, S_PREVV, SHOE_LOAD, SHOE_MZ,
                     SHOE_QX, SHOE_QY, SHOE_SLIP, SHOE_UMZ, SHOE_UX, SHOE_UY, cell_adr, cells_num, head_adr, shoe_adr,
                     shoes_num, window_adr, wheels_num)
from .loads import normal_loads
from .ptr import fptr, fptr_at, iptr
from .shear import motion_resistance, shear_weight, slip_speed
from .slip import SLIP_MATERIAL, displacement_coefficients, slip_velocity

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


@njit(cache=True, error_model="numpy", inline="always")
def _unit_shoe_sums(par, diag, ntot, ncell):
    """Per shoe, the sums over its cells of the unit forces (ux, uy) = -w (Vsx, Vsy) and unit
    moments xc uy - yc ux (the CELL_UX, CELL_UY, CELL_UMZ blocks) into SHOE_UX, SHOE_UY,
    SHOE_UMZ, and the mean slip displacement into SHOE_SLIP. A cell's force is mu P_cell times
    its unit force and P_cell is the same for the kx ky cells of a shoe (contiguous), so these
    sums are all the loads need: they do not depend on the loads (section 6)."""
    nper = int(par[P_KX]) * int(par[P_KY])
    oj, oux, ouy, oum = (cell_adr(par, CELL_SLIP), cell_adr(par, CELL_UX), cell_adr(par, CELL_UY),
                         cell_adr(par, CELL_UMZ))
    oslip, osx, osy, osm = (shoe_adr(par, SHOE_SLIP), shoe_adr(par, SHOE_UX), shoe_adr(par, SHOE_UY),
                            shoe_adr(par, SHOE_UMZ))
    for shoe in range(ntot):
        sj = sx = sy = sm = 0.0
        for cc in range(shoe * nper, shoe * nper + nper):
            sj += diag[oj + cc]
            sx += diag[oux + cc]
            sy += diag[ouy + cc]
            sm += diag[oum + cc]
        diag[oslip + shoe] = sj / nper
        diag[osx + shoe] = sx
        diag[osy + shoe] = sy
        diag[osm + shoe] = sm


@njit(cache=True, error_model="numpy", inline="always")
def _shear_pass(par, diag, n1, ntot, vx, om):
    """Shoe forces and moments from the shoe loads (SHOE_LOAD) and the unit sums
    (``_unit_shoe_sums``): Q_ij = mu P_ij / (kx ky) times the shoe's sum (Eqs. 55-64); then the
    track sums and resistances (``_track_sums``). Returns the body-frame (Fx, Fy, Mz)."""
    scale = par[P_MU] / (int(par[P_KX]) * int(par[P_KY]))
    op, oqx, oqy, omz = (shoe_adr(par, SHOE_LOAD), shoe_adr(par, SHOE_QX), shoe_adr(par, SHOE_QY),
                         shoe_adr(par, SHOE_MZ))
    osx, osy, osm = shoe_adr(par, SHOE_UX), shoe_adr(par, SHOE_UY), shoe_adr(par, SHOE_UMZ)
    for shoe in range(ntot):
        load = diag[op + shoe]
        k = scale * load if load > 0.0 else 0.0             # a lifted shoe makes no force
        diag[oqx + shoe] = k * diag[osx + shoe]
        diag[oqy + shoe] = k * diag[osy + shoe]
        diag[omz + shoe] = k * diag[osm + shoe]
    return _track_sums(par, diag, n1, ntot, vx, om)


@njit(cache=True, error_model="numpy")
def _track_sums(par, diag, n1, ntot, vx, om):
    """Track forces F_j, resistances R_j (section 7) and the body-frame wrench (Eqs. 66-68)
    from the shoe sums in diag."""
    op, oqx, oqy, omz = (shoe_adr(par, SHOE_LOAD), shoe_adr(par, SHOE_QX), shoe_adr(par, SHOE_QY),
                         shoe_adr(par, SHOE_MZ))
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
            load1 += diag[op + i]
        else:
            f2 += diag[oqx + i]
            load2 += diag[op + i]
    y1, y2 = par[P_Y], par[P_Y + 1]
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

    Writes everything into ``diag`` (``layout``: G_*, SHOE_*, CELL_* and the signals); returns
    nothing.
    """
    c, s = math.cos(psi), math.sin(psi)
    vx = c * vxw + s * vyw                                    # body-frame velocity (Eqs. 1-9)
    vy = -s * vxw + c * vyw
    ncell = cells_num(par)
    n1 = wheels_num(par, 0)
    ntot = shoes_num(par)
    head = fptr_at(diag, head_adr(par))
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
    window_starts(par, st, dq, head, diag, window_adr(par, 0))
    ch, sh = 1.0, 0.0                                        # only the material model uses them
    if model == SLIP_MATERIAL:
        ch, sh = st[S_HEADCS], st[S_HEADCS + 1]
    geom = int(par[P_CELL_ADR])
    oxc, oyc, otr = geom + GEOM_XC * ncell, geom + GEOM_YC * ncell, geom + GEOM_TRACK * ncell
    col_adr = int(par[P_COL_ADR])
    ky = int(par[P_KY])
    ojx, ojy = cell_adr(par, CELL_JX), cell_adr(par, CELL_JY)
    col = -1
    mc = ky - 1
    u = v = p = q = 0.0
    for cc in range(ncell):                                  # a column's ky cells are contiguous
        mc += 1
        if mc == ky:                                         # the next column (one loop over the
            mc = 0                                           # cells: no short inner loops)
            col += 1
            j = int(par[col_adr + COL_SIZE * col + COL_TRACK])
            u, v, p, q = displacement_coefficients(model, head, ch, sh, diag, window_adr(par, col), j)
        xc, yc = par[oxc + cc], par[oyc + cc]
        diag[ojx + cc] = u + xc * p - yc * q
        diag[ojy + cc] = v + xc * q + yc * p

    # Loads (section 8) from the previous step's acceleration and tractive forces.
    m = par[P_MASS]
    tens = fptr_at(diag, G_T)
    loads_view = fptr_at(diag, shoe_adr(par, SHOE_LOAD))
    lift1, lift2 = normal_loads(par, ax, ay, f1, f2, loads_view, tens)

    # Every cell: slip displacement and velocity (sections 4-5), then its unit force -w Vs with
    # w = (1 - e^(-j/K)) / |Vs|_reg (section 6; the force is mu P_cell times it), in passes over
    # contiguous arrays with independent iterations: they vectorise (the square roots, the
    # exponential, the division), where one loop per cell was bound by the latency of each
    # cell's sqrt, exp and division. Only the per-shoe scaling by the loads is left after.
    veps = par[P_VEPS]
    inv_k = 1.0 / par[P_K]
    oj, ovx, ovy = cell_adr(par, CELL_SLIP), cell_adr(par, CELL_VSX), cell_adr(par, CELL_VSY)
    for cc in range(ncell):
        xc, yc = par[oxc + cc], par[oyc + cc]
        jx, jy = diag[ojx + cc], diag[ojy + cc]
        vsx, vsy = slip_velocity(vx, vy, om, vt2 if par[otr + cc] != 0.0 else vt1, xc, yc)
        diag[oj + cc] = math.sqrt(jx * jx + jy * jy)
        diag[ovx + cc] = vsx
        diag[ovy + cc] = vsy
    oux, ouy, oum = cell_adr(par, CELL_UX), cell_adr(par, CELL_UY), cell_adr(par, CELL_UMZ)
    for cc in range(ncell):
        vsx, vsy = diag[ovx + cc], diag[ovy + cc]
        w = shear_weight(diag[oj + cc] * inv_k, slip_speed(vsx, vsy, veps))
        ux = -w * vsx
        uy = -w * vsy
        diag[oux + cc] = ux
        diag[ouy + cc] = uy
        diag[oum + cc] = par[oxc + cc] * uy - par[oyc + cc] * ux
    _unit_shoe_sums(par, diag, ntot, ncell)
    fxb, fyb, mzb = _shear_pass(par, diag, n1, ntot, vx, om)

    # Optionally iterate loads and shear to consistency within the step (Decision 1, option).
    for it in range(int(par[P_ITER])):
        ax = fxb / m
        ay = fyb / m
        lift1, lift2 = normal_loads(par, ax, ay, diag[G_F1], diag[G_F2], loads_view, tens)
        fxb, fyb, mzb = _shear_pass(par, diag, n1, ntot, vx, om)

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
