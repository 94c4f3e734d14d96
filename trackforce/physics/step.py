"""One force evaluation of the planar vehicle, in MODEL.md's order, stage by stage.

    evaluate:  body velocity (section 2)
               -> the track history now (section 5: history.sync)
               -> the loads' inputs: the previous step's acceleration and traction (section 8, Decision 1)
               -> contact windows, slip displacement (section 5)
               -> slip velocity (section 4)
               -> shear stress (section 6)
               -> normal loads, shoe forces, motion resistance, wrench (sections 8, 6, 7, 9)
               -> checks: rollover (section 8, Decision 2) and divergence

Each stage is a function of the same name as the reference model's (``physics.reference``),
in the module of its section: ``slip.slip_velocity``, ``window.contact_window``,
``slip.slip_displacement``, ``loads.normal_loads``, ``shear.shear_stress``,
``shear.shoe_forces``, ``shear.motion_resistance``, and ``wrench``, ``load_inputs`` and
``evaluate`` here. All inputs and outputs are SI; frames as MODEL.md section 1.

The stages pass their results through ``diag``, a flat float64 array laid out in ``layout``:
the world-frame wrench to write into ``xfrc_applied`` (G_FX, G_FY, G_MZ), the body-frame
force, track forces F_j, resistances R_j, tensions, lift-off counts, the accelerations the
loads used; then per shoe (right track front to rear, then left) P, Qx, Qy, Mz and the mean
slip displacement (SHOE_*), per cell the slip displacement, slip velocity and shear factor
(CELL_*), each beside its own named scratch blocks; then the signals at each column's window
start and now (the head).
"""

from __future__ import annotations

import math

from numba import njit

from .history import SYNC_INTERMEDIATE, sync
from .layout import (G_AX, G_AY, G_F1, G_F2, G_FX, G_FXB, G_FY, G_FYB, G_LIFT1, G_LIFT2, G_MZ, G_R1, G_R2,
                     G_STATUS, G_SYNC, G_T, G_UNLOADED, G_VT1, G_VT2, G_VX, G_VY, P_DT, P_ITER, P_MASS, P_Y, S_FRESH,
                     S_HEADA, S_HEADCS, S_HEADF, S_HEADU, S_PREVCS, S_PREVF, S_PREVU, S_PREVV, SHOE_LOAD, SHOE_MZ,
                     SHOE_QY, head_adr, shoe_adr, shoes_num, wheels_num)
from .loads import normal_loads
from .ptr import fptr, fptr_at, iptr
from .shear import motion_resistance, shear_stress, shoe_forces
from .slip import slip_displacement, slip_velocity
from .window import contact_window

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
def load_inputs(par, st, code, c, s, vxw, vyw):
    """Section 8, Decision 1: (a_x, a_y, F_1, F_2), the previous step's body-frame acceleration
    [m/s^2] and tractive forces [N] that the loads use; zero after a (re)build of the history.

    The acceleration is the hull's velocity change over the previous step, in the body frame of
    that step's yaw: with MuJoCo's Euler step this is its qacc (to rounding), it includes every
    force MuJoCo applied (walls, payloads), and unlike qacc it is carried by the saved state. An
    RK4 stage between two steps (``code`` SYNC_INTERMEDIATE) reuses its step's. (c, s): cos and
    sin of the current yaw, which become the head's (the next step's previous frame)."""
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
        st[S_HEADCS] = c
        st[S_HEADCS + 1] = s
    return ax, ay, f1, f2


@njit(cache=True, error_model="numpy", inline="always")
def wrench(par, diag):
    """Section 9 (Eqs. 66-68): the body-frame wrench (Fx, Fy, Mz) [N, N, N m] on the hull at the
    CoG from the shoe forces and moments (SHOE_*) and the motion resistances (G_R1, G_R2):
    Fx = sum Qx + R_1 + R_2, Fy = sum Qy, Mz = sum Mz_ij - y_1 R_1 - y_2 R_2."""
    oqy, omz = shoe_adr(par, SHOE_QY), shoe_adr(par, SHOE_MZ)
    fyb = 0.0
    mzb = 0.0
    for i in range(shoes_num(par)):
        fyb += diag[oqy + i]
        mzb += diag[omz + i]
    r1, r2 = diag[G_R1], diag[G_R2]
    fxb = diag[G_F1] + diag[G_F2] + r1 + r2                    # Eq. 66
    mzb += -par[P_Y] * r1 - par[P_Y + 1] * r2                  # Eq. 68
    return fxb, fyb, mzb


@njit(cache=True, error_model="numpy", inline="always")
def loaded_forces(par, diag, ax, ay, f1, f2, vx, om):
    """Sections 8, 6, 7 and 9 for given load inputs: the normal loads at body-frame acceleration
    (ax, ay) [m/s^2] and tractive forces (f1, f2) [N], the shoe forces from them and the cells'
    shear (``shear.shear_stress``), the motion resistances at body-frame vx [m/s] and yaw rate om
    [rad/s], and the wrench. Returns (liftoff_right, liftoff_left, Fx, Fy, Mz)."""
    lift1, lift2 = normal_loads(par, ax, ay, f1, f2, fptr_at(diag, shoe_adr(par, SHOE_LOAD)), fptr_at(diag, G_T))
    shoe_forces(par, diag)
    motion_resistance(par, diag, vx, om)
    fxb, fyb, mzb = wrench(par, diag)
    return lift1, lift2, fxb, fyb, mzb


@njit(cache=True, error_model="numpy", inline="always")
def rollover(par, st, code, lift1, lift2):
    """Section 8, Decision 2: how long [s] a track has carried no load, up to this step (kept in
    the head; an RK4 stage changes nothing), and whether that makes the vehicle roll over."""
    if code != SYNC_INTERMEDIATE:
        n1 = wheels_num(par, 0)
        unloaded = lift1 == n1 or lift2 == shoes_num(par) - n1
        st[S_HEADU] = st[S_PREVU] + par[P_DT] if unloaded else 0.0
    return st[S_HEADU]


@njit(cache=True, error_model="numpy", inline="always")
def diverged(fxb, fyb, mzb, vx, vy, om, x, y, psi):
    """Whether the state or the forces left finite, physically meaningful ranges (DIVERGED_*)."""
    return not (abs(fxb) + abs(fyb) + abs(mzb) < math.inf and math.sqrt(vx * vx + vy * vy) <= DIVERGED_SPEED
                and abs(om) <= DIVERGED_YAW_RATE and abs(x) <= DIVERGED_POSITION and abs(y) <= DIVERGED_POSITION
                and abs(psi) <= DIVERGED_POSITION)


@njit(cache=True, error_model="numpy")
def evaluate(par, st, dq, diag, t, x, y, psi, vxw, vyw, om, vt1, vt2):
    """``evaluate_p`` on arrays: see there. par, st, diag float64 and dq int32, C-contiguous."""
    evaluate_p(fptr(par), fptr(st), iptr(dq), fptr(diag), t, x, y, psi, vxw, vyw, om, vt1, vt2)


@njit(cache=True, error_model="numpy", inline="always")
def store_track_state(diag, lift1, lift2, unloaded, status, vx, vy, vt1, vt2, code):
    """What both hulls' steps report besides their wrench: the lift-off lengths [m] (G_LIFT1,
    G_LIFT2), the time unloaded [s] (G_UNLOADED), the status (G_STATUS), the body-frame velocity
    [m/s] (G_VX, G_VY), the track speeds [m/s] (G_VT1, G_VT2) and what history.sync did (G_SYNC)."""
    diag[G_LIFT1], diag[G_LIFT2] = lift1, lift2
    diag[G_UNLOADED] = unloaded
    diag[G_STATUS] = status
    diag[G_VX], diag[G_VY] = vx, vy
    diag[G_VT1], diag[G_VT2] = vt1, vt2
    diag[G_SYNC] = code


@njit(cache=True, error_model="numpy")
def evaluate_p(par, st, dq, diag, t, x, y, psi, vxw, vyw, om, vt1, vt2):
    """The model at time t [s] for a hull at (x, y, psi) [m, m, rad] moving at world-frame
    (vxw, vyw) [m/s] and om [rad/s], with tracks at vt1 (right), vt2 (left) [m/s]; the arrays as
    raw pointers (``ptr``: no reference counting in the hot path).

    ``st`` is the vehicle's state (``history``), ``dq`` its contact-window search hints (any
    contents give the same results). Writes everything into ``diag`` (``layout``: G_*, SHOE_*,
    CELL_* and the signals); returns nothing.
    """
    c, s = math.cos(psi), math.sin(psi)
    vx = c * vxw + s * vyw                                    # section 2: body-frame velocity
    vy = -s * vxw + c * vyw
    head = fptr_at(diag, head_adr(par))
    code = sync(par, st, head, t, x, y, psi, vx, vy, om, vt1, vt2)       # section 5: the history now
    ax, ay, f1, f2 = load_inputs(par, st, code, c, s, vxw, vyw)        # section 8, Decision 1
    contact_window(par, st, dq, head, diag)                   # section 5
    slip_displacement(par, st, head, diag)                    # section 5
    slip_velocity(par, diag, vx, vy, om, vt1, vt2)            # section 4
    shear_stress(par, diag)                                   # section 6
    lift1, lift2, fxb, fyb, mzb = loaded_forces(par, diag, ax, ay, f1, f2, vx, om)   # sections 8, 6, 7, 9
    m = par[P_MASS]
    for _ in range(int(par[P_ITER])):                         # Decision 1's option: iterate the loads
        ax = fxb / m
        ay = fyb / m
        lift1, lift2, fxb, fyb, mzb = loaded_forces(par, diag, ax, ay, diag[G_F1], diag[G_F2], vx, om)

    unloaded = rollover(par, st, code, lift1, lift2)
    status = STATUS_ROLLOVER if unloaded >= ROLLOVER_TIME - 1e-9 else STATUS_OK
    if diverged(fxb, fyb, mzb, vx, vy, om, x, y, psi):
        status = STATUS_DIVERGED
    store_track_state(diag, lift1, lift2, unloaded, status, vx, vy, vt1, vt2, code)
    diag[G_AX], diag[G_AY] = ax, ay
    diag[G_FXB], diag[G_FYB] = fxb, fyb
    diag[G_FX] = c * fxb - s * fyb                            # body -> world at the current yaw
    diag[G_FY] = s * fxb + c * fyb
    diag[G_MZ] = mzb
    if code != SYNC_INTERMEDIATE:
        st[S_HEADF] = diag[G_F1]
        st[S_HEADF + 1] = diag[G_F2]
