"""The 3-D hull's track forces: sections 4-7 on MuJoCo's contacts (MODEL.md section 13).

    evaluate_3d:  the history now, in the hull's own plane (history.sync: psi~, X~, Y~ integrated)
                  -> contact windows, slip displacement (section 5)
                  -> slip velocity at each cell's ground point (section 4, ``ground_point_slip``)
                  -> shear stress, holding at rest (section 6, ``holding_shear``)
                  -> shoe forces on the terrain under each shoe, motion resistance per shoe
                     (sections 6-7: ``shear.shoe_forces`` with mu per shoe, ``shoe_resistance``)
                  -> each shoe's force in its contact's tangent plane (``contact_forces``), the
                     track noses' saturated shear (``nose_forces``)
                  -> the track tensions' pulls on the end wheels (section 8, Eqs. 28-43)
                  -> the wrench about the CoG, checks (rollover, divergence)

Frames: the hull frame (x forward, y left, z up, origin at the CoG at rest), velocities of the
CoG and angular velocities in it. The MuJoCo layer (``mj.plugin.force3d``) writes the inputs into
``diag`` before: each shoe's load P_ij from the last constraint solve (SHOE_LOAD), its contact
point c_ij and normal n_ij (CONTACT_C, CONTACT_N) and the terrain there (CONTACT_MU, CONTACT_INVK,
CONTACT_FR); each nose's normal force, contact point, normal and mu (NOSEC_*). It reads the
outputs after: CONTACT_F and CONTACT_MN (to apply at c_ij on the wheel), NOSEC_F (at the nose's
contact point on the hull), G_PULL (along the hull's z axis on the end wheels, the reaction on the
hull), and for the row the shoe forces (SHOE_*), F_j, R_j, tensions and the wrench (G_*).

Decisions of section 13, made here:

* **Holding on a slope.** Below the slip speed v_eps the shear turns from the slip velocity's
  direction towards the slip displacement's: the cell's unit force is
  -s [Vs / |Vs|_reg + (1 - |Vs| / |Vs|_reg) J / |J|], |Vs|_reg = sqrt(|Vs|^2 + v_eps^2), so
  at rest the soil's stress acts along its displacement with tau(j) = p mu (1 - e^(-j/K)), as
  shear on real soil does, and a parked vehicle holds at the j where tau(j) balances the slope
  (j = -K ln(1 - tan(theta)/mu), 12 cm at tan(theta) = 0.8 mu for K = 7.5 cm); above v_eps the
  extra term falls as (v_eps / |Vs|)^2 / 2, so a moving vehicle's forces are the planar model's.
  The first term keeps §6's damper mu P / v_eps near zero slip, so the explicit step's stability
  bound is unchanged, and |unit force| <= s still (a convex mix of two unit vectors).
* **No horizon.** The 3-D hull's windows are found in track travel only (``window.horizon``),
  and its knots come by travel alone, none in time (``history``): the window of a parked or
  creeping track reaches back to when its material touched down. With §5's T_h cap a parked vehicle's slip
  displacement would be its creep over the last T_h, so it would creep at j_hold / T_h.
* **Loads, not load transfer.** Section 8's loads are not computed: P_ij is the normal force of
  wheel ij's contacts, so load transfer comes from the sprung hull's own pitch and roll.
"""

from __future__ import annotations

import math

from numba import njit

from .fastmath import one_minus_exp
from .history import SYNC_INTERMEDIATE, sync
from .layout import (CELL_JX, CELL_JY, CELL_SLIP, CELL_VSX, CELL_VSY, CONTACT_C, CONTACT_F, CONTACT_FR, CONTACT_INVK,
                     CONTACT_MN, CONTACT_MU, CONTACT_N, CONTACT_RES, G_F1, G_F2, G_FXB, G_FYB, G_FZB, G_MXB, G_MYB,
                     G_MZ, G_PULL, G_R1, G_R2, G_T, NOSE_DIR, NOSE_ROW, NOSE_TRACK, NOSEC_C, NOSEC_F, NOSEC_LOAD,
                     NOSEC_MU, NOSEC_N, NOSES, P_KX, P_KY, P_NOSE_ADR, P_SIN_APPROACH, P_SIN_DEPARTURE, P_SLIP, P_TP,
                     P_VEPS, P_Y, S_FRESH, S_HEADCS, S_HEADF, S_PREVF, SHOE_LOAD, SHOE_MZ, SHOE_QX, SHOE_QY, SIG_PSI,
                     cell_adr, cells_num, contact_adr, head_adr, nose_adr, shoe_adr, shoes_num, wheels_num)
from .loads import track_tensions
from .ptr import fptr_at
from .shear import V_ZERO, shoe_forces, shoe_sums, slip_speed, store_unit_force, unit_force_adr
from .slip import SLIP_MATERIAL, slip_displacement, slip_velocity
from .step import (DIVERGED_POSITION, DIVERGED_SPEED, DIVERGED_YAW_RATE, STATUS_DIVERGED, STATUS_OK,
                   STATUS_ROLLOVER, rollover, store_track_state)
from .window import contact_window

J_ZERO = 1e-12
"""[m] a slip displacement below this has no direction (and its shear factor is ~1e-11 anyway)."""


@njit(cache=True, error_model="numpy", inline="always")
def ground_point_slip(par, diag, wx, wy):
    """Section 4 at each cell's ground point (xc, yc, cz_ij): the hull's pitch and roll rates
    (wx, wy) [rad/s] move it too, by (wy cz, -wx cz) in the hull's plane; added to the cells' slip
    velocities (CELL_VSX, CELL_VSY, which ``slip.slip_velocity`` made from the CoG's)."""
    ncell = cells_num(par)
    nper = int(par[P_KX]) * int(par[P_KY])
    ovx, ovy, ocz = cell_adr(par, CELL_VSX), cell_adr(par, CELL_VSY), contact_adr(par, CONTACT_C + 2)
    for cc in range(ncell):
        cz = diag[ocz + cc // nper]
        diag[ovx + cc] += wy * cz
        diag[ovy + cc] -= wx * cz


@njit(cache=True, error_model="numpy", inline="always")
def holding_shear(par, st, diag):
    """Section 6 per cell, with the hold of section 13 (module docstring): the shear factor
    s = 1 - e^(-j/K) on the terrain under the cell's shoe (CONTACT_INVK), and the unit force
    -s [Vs / |Vs|_reg + (1 - |Vs| / |Vs|_reg) J / |J|] and its moment about the CoG, the slip
    displacement J in the hull frame (the material model's ground-frame J turned by -psi~); then
    the per-shoe sums (``shear.shoe_sums``)."""
    ncell = cells_num(par)
    nper = int(par[P_KX]) * int(par[P_KY])
    veps = par[P_VEPS]
    ch, sh = 1.0, 0.0
    if int(par[P_SLIP]) == SLIP_MATERIAL:
        ch, sh = st[S_HEADCS], st[S_HEADCS + 1]
    oj, ovx, ovy = cell_adr(par, CELL_SLIP), cell_adr(par, CELL_VSX), cell_adr(par, CELL_VSY)
    ojx, ojy, oik = cell_adr(par, CELL_JX), cell_adr(par, CELL_JY), contact_adr(par, CONTACT_INVK)
    adr = unit_force_adr(par)
    for cc in range(ncell):
        j = diag[oj + cc]
        s = one_minus_exp(j * diag[oik + cc // nper])
        vsx, vsy = diag[ovx + cc], diag[ovy + cc]
        speed = slip_speed(vsx, vsy, veps)
        ux = uy = 0.0
        if speed >= V_ZERO:
            hold = s * (1.0 - math.sqrt(vsx * vsx + vsy * vsy) / speed) / j if j > J_ZERO else 0.0
            jx, jy = diag[ojx + cc], diag[ojy + cc]
            ux = -s * vsx / speed - hold * (ch * jx + sh * jy)
            uy = -s * vsy / speed - hold * (ch * jy - sh * jx)
        store_unit_force(par, diag, adr, cc, s, ux, uy)
    shoe_sums(par, diag)


@njit(cache=True, error_model="numpy", inline="always")
def shoe_resistance(par, diag, vx, wy, wz):
    """Eq. 65 per shoe: R_ij = -f_r P_ij u / sqrt(u^2 + v_eps^2) against the ground speed
    u = vx + wy cz_ij - y_j wz of the track line under it (CONTACT_RES); R_j = sum_i R_ij into
    G_R1, G_R2."""
    op, ofr, ocz, ores = (shoe_adr(par, SHOE_LOAD), contact_adr(par, CONTACT_FR), contact_adr(par, CONTACT_C + 2),
                          contact_adr(par, CONTACT_RES))
    n1 = wheels_num(par, 0)
    veps = par[P_VEPS]
    r1 = r2 = 0.0
    for shoe in range(shoes_num(par)):
        j = 0 if shoe < n1 else 1
        u = vx + wy * diag[ocz + shoe] - par[P_Y + j] * wz
        denom = math.sqrt(u * u + veps * veps)
        load = diag[op + shoe]
        r = -diag[ofr + shoe] * load * u / denom if load > 0.0 and denom >= V_ZERO else 0.0
        diag[ores + shoe] = r
        if j == 0:
            r1 += r
        else:
            r2 += r
    diag[G_R1], diag[G_R2] = r1, r2


@njit(cache=True, error_model="numpy", inline="always")
def contact_forces(par, diag):
    """Section 13: each shoe's force (Qx_ij + R_ij, Qy_ij) mapped into its contact's tangent
    plane, t = the hull's x axis projected onto the plane normal to n_ij (normalised), l = n x t:
    F = (Qx + R) t + Qy l (CONTACT_F, hull frame), to act at c_ij on the wheel; and its own moment
    about n_ij at c_ij, Mz_ij (about the CoG) less that of (Qx, Qy) at c_ij (CONTACT_MN)."""
    ntot = shoes_num(par)
    oqx, oqy, omz = shoe_adr(par, SHOE_QX), shoe_adr(par, SHOE_QY), shoe_adr(par, SHOE_MZ)
    on, oc, of = contact_adr(par, CONTACT_N), contact_adr(par, CONTACT_C), contact_adr(par, CONTACT_F)
    ores, omn = contact_adr(par, CONTACT_RES), contact_adr(par, CONTACT_MN)
    for shoe in range(ntot):
        nx, ny, nz = diag[on + shoe], diag[on + ntot + shoe], diag[on + 2 * ntot + shoe]
        tx, ty, tz = 1.0 - nx * nx, -nx * ny, -nx * nz          # x - (x . n) n
        norm = math.sqrt(tx * tx + ty * ty + tz * tz)
        if norm < 1e-9:                                        # a contact normal along the hull's x axis
            tx, ty, tz, norm = -nz * nx, -nz * ny, 1.0 - nz * nz, math.sqrt(max(1.0 - nz * nz, 1e-18))
        tx, ty, tz = tx / norm, ty / norm, tz / norm
        lx, ly, lz = ny * tz - nz * ty, nz * tx - nx * tz, nx * ty - ny * tx
        qx, qy = diag[oqx + shoe] + diag[ores + shoe], diag[oqy + shoe]
        diag[of + shoe] = qx * tx + qy * lx
        diag[of + ntot + shoe] = qx * ty + qy * ly
        diag[of + 2 * ntot + shoe] = qx * tz + qy * lz
        cx, cy = diag[oc + shoe], diag[oc + ntot + shoe]
        diag[omn + shoe] = diag[omz + shoe] - (cx * diag[oqy + shoe] - cy * diag[oqx + shoe])


@njit(cache=True, error_model="numpy", inline="always")
def nose_forces(par, diag, vx, vy, vz, wx, wy, wz, vt1, vt2):
    """Section 13, the track noses: a nose contact carries the saturated shear of section 6
    (j >> K: tau = p mu), -mu N s / sqrt(|s|^2 + v_eps^2), against the slip velocity s of the
    track there: the velocity of the hull's point c plus the track running along the nose at
    Vt_j (NOSE_DIR), less its part along the contact normal (NOSEC_F, hull frame)."""
    rows = int(par[P_NOSE_ADR])
    veps = par[P_VEPS]
    on, oc, of = nose_adr(par, NOSEC_N), nose_adr(par, NOSEC_C), nose_adr(par, NOSEC_F)
    oload, omu = nose_adr(par, NOSEC_LOAD), nose_adr(par, NOSEC_MU)
    for k in range(NOSES):
        load = diag[oload + k]
        fx = fy = fz = 0.0
        if load > 0.0:
            row = rows + NOSE_ROW * k
            vt = vt1 if par[row + NOSE_TRACK] == 0.0 else vt2
            cx, cy, cz = diag[oc + k], diag[oc + NOSES + k], diag[oc + 2 * NOSES + k]
            sx = vx + wy * cz - wz * cy + vt * par[row + NOSE_DIR]
            sy = vy + wz * cx - wx * cz + vt * par[row + NOSE_DIR + 1]
            sz = vz + wx * cy - wy * cx + vt * par[row + NOSE_DIR + 2]
            nx, ny, nz = diag[on + k], diag[on + NOSES + k], diag[on + 2 * NOSES + k]
            sn = sx * nx + sy * ny + sz * nz
            sx, sy, sz = sx - sn * nx, sy - sn * ny, sz - sn * nz
            speed = math.sqrt(sx * sx + sy * sy + sz * sz + veps * veps)
            if speed >= V_ZERO:
                scale = -diag[omu + k] * load / speed
                fx, fy, fz = scale * sx, scale * sy, scale * sz
        diag[of + k], diag[of + NOSES + k], diag[of + 2 * NOSES + k] = fx, fy, fz


@njit(cache=True, error_model="numpy", inline="always")
def tension_pulls(par, st, diag):
    """Section 8's track tensions (Eqs. 28-39) from the previous step's tractive forces (zero at
    the first step) into G_T, and their pulls on the end wheels towards the hull (Eqs. 40-43),
    t_1j = T_1j sin(theta_f), t_nj = T_nj sin(theta_r), into G_PULL."""
    fresh = st[S_FRESH] == 1.0
    for j in range(2):
        t1, tn = track_tensions(par[P_TP], 0.0 if fresh else st[S_PREVF + j])
        diag[G_T + 2 * j], diag[G_T + 2 * j + 1] = t1, tn
        diag[G_PULL + 2 * j] = t1 * par[P_SIN_APPROACH + j]
        diag[G_PULL + 2 * j + 1] = tn * par[P_SIN_DEPARTURE + j]


@njit(cache=True, error_model="numpy", inline="always")
def hull_wrench(par, diag):
    """The track forces' wrench about the CoG, hull frame: (Fx, Fy, Fz, Mx, My, Mz) [N, N m] of
    the shoes' forces at their contact points with their own moments about the normals, and of
    the noses' (the tensions' pulls are internal to the vehicle)."""
    ntot = shoes_num(par)
    oc, of, on, omn = contact_adr(par, CONTACT_C), contact_adr(par, CONTACT_F), contact_adr(par, CONTACT_N), \
        contact_adr(par, CONTACT_MN)
    fx = fy = fz = mx = my = mz = 0.0
    for shoe in range(ntot):
        cx, cy, cz = diag[oc + shoe], diag[oc + ntot + shoe], diag[oc + 2 * ntot + shoe]
        gx, gy, gz = diag[of + shoe], diag[of + ntot + shoe], diag[of + 2 * ntot + shoe]
        mn = diag[omn + shoe]
        fx += gx
        fy += gy
        fz += gz
        mx += cy * gz - cz * gy + mn * diag[on + shoe]
        my += cz * gx - cx * gz + mn * diag[on + ntot + shoe]
        mz += cx * gy - cy * gx + mn * diag[on + 2 * ntot + shoe]
    oc, of = nose_adr(par, NOSEC_C), nose_adr(par, NOSEC_F)
    for k in range(NOSES):
        cx, cy, cz = diag[oc + k], diag[oc + NOSES + k], diag[oc + 2 * NOSES + k]
        gx, gy, gz = diag[of + k], diag[of + NOSES + k], diag[of + 2 * NOSES + k]
        fx += gx
        fy += gy
        fz += gz
        mx += cy * gz - cz * gy
        my += cz * gx - cx * gz
        mz += cx * gy - cy * gx
    return fx, fy, fz, mx, my, mz


@njit(cache=True, error_model="numpy", inline="always")
def liftoffs(par, diag):
    """Shoes of each track without load (no contact)."""
    op = shoe_adr(par, SHOE_LOAD)
    n1 = wheels_num(par, 0)
    lift1 = lift2 = 0
    for shoe in range(shoes_num(par)):
        if not diag[op + shoe] > 0.0:
            if shoe < n1:
                lift1 += 1
            else:
                lift2 += 1
    return lift1, lift2


@njit(cache=True, error_model="numpy")
def evaluate_3d(par, st, dq, diag, t, vx, vy, vz, wx, wy, wz, vt1, vt2, x, y, z, upright):
    """The 3-D hull's track forces at time t [s] (see the module docstring; the arrays are raw
    pointers, ``ptr``): CoG velocity (vx, vy, vz) [m/s] and angular velocity (wx, wy, wz) [rad/s]
    in the hull frame, track speeds vt1 (right), vt2 (left) [m/s], the CoG's ground position
    (x, y, z) [m] (for the divergence check only), ``upright``: the world z component of the
    hull's z axis (the cosine of its tilt). Inputs and outputs in ``diag``.

    Rollover (the status STATUS_ROLLOVER) is the hull tipped beyond 90 deg (``upright`` < 0):
    the 3-D hull rolls over in MuJoCo's dynamics, where section 8's rule (a track unloaded for
    ROLLOVER_TIME) would also fire for a vehicle that leaves the ground over a bump or a kerb."""
    head = fptr_at(diag, head_adr(par))
    code = sync(par, st, head, t, 0.0, 0.0, 0.0, vx, vy, wz, vt1, vt2)   # section 13: in the hull's plane
    if code != SYNC_INTERMEDIATE:
        st[S_HEADCS] = math.cos(head[SIG_PSI])
        st[S_HEADCS + 1] = math.sin(head[SIG_PSI])
    contact_window(par, st, dq, head, diag)                   # section 5
    slip_displacement(par, st, head, diag)                    # section 5
    slip_velocity(par, diag, vx, vy, wz, vt1, vt2)            # section 4, at the CoG's velocity
    ground_point_slip(par, diag, wx, wy)                      # ... and the cells' ground points'
    holding_shear(par, st, diag)                              # section 6, with the hold
    shoe_forces(par, diag, contact_adr(par, CONTACT_MU))      # section 6: mu of each shoe's terrain
    shoe_resistance(par, diag, vx, wy, wz)                    # section 7
    contact_forces(par, diag)                                 # section 13: in the contact planes
    nose_forces(par, diag, vx, vy, vz, wx, wy, wz, vt1, vt2)
    tension_pulls(par, st, diag)                              # section 8, Eqs. 28-43
    fx, fy, fz, mx, my, mz = hull_wrench(par, diag)
    lift1, lift2 = liftoffs(par, diag)
    unloaded = rollover(par, st, code, lift1, lift2)
    status = STATUS_ROLLOVER if upright < 0.0 else STATUS_OK
    if not (abs(fx) + abs(fy) + abs(fz) + abs(mx) + abs(my) + abs(mz) < math.inf
            and math.sqrt(vx * vx + vy * vy + vz * vz) <= DIVERGED_SPEED
            and math.sqrt(wx * wx + wy * wy + wz * wz) <= DIVERGED_YAW_RATE
            and abs(x) <= DIVERGED_POSITION and abs(y) <= DIVERGED_POSITION and abs(z) <= DIVERGED_POSITION):
        status = STATUS_DIVERGED
    store_track_state(diag, lift1, lift2, unloaded, status, vx, vy, vt1, vt2, code)
    diag[G_FXB], diag[G_FYB], diag[G_FZB] = fx, fy, fz
    diag[G_MXB], diag[G_MYB], diag[G_MZ] = mx, my, mz
    if code != SYNC_INTERMEDIATE:
        st[S_HEADF] = diag[G_F1]
        st[S_HEADF + 1] = diag[G_F2]
