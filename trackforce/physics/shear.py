"""Shear stress, shoe forces and moments, motion resistance: MODEL.md sections 6-7 (the paper's
Eqs. 55-65).

    p = P_ij / A_tp,   tau = p * mu * (1 - exp(-j / K))                          (Eqs. 55-56)
    (fx, fy) = -tau * dx*dy * (Vsx, Vsy) / sqrt(Vsx^2 + Vsy^2 + v_eps^2)         (Eqs. 57-61)
    Qx_ij = sum fx,  Qy_ij = sum fy,  Mz_ij = sum (xc*fy - yc*fx)                 (Eqs. 62-64)

The cells tile the shoe, so tau*dx*dy = mu * P_ij/(kx*ky) * s with the shear factor
s = 1 - exp(-j/K) = tau / (mu p): the shoe area cancels out of the magnitudes. The force opposes
the slip velocity; v_eps regularises its direction near zero slip (v_eps = 0 is the paper
exactly, and then a cell with exactly zero slip velocity makes no force). Hence
|(fx, fy)| <= mu * P_cell and |Q_ij| <= mu * P_ij.

The stages split where the loads enter: ``shear_stress`` computes, per cell, s and the unit force
-s (Vsx, Vsy) / |Vs|_reg (the cell's force is mu P_cell times it) and sums them per shoe, none of
which depends on the loads; ``shoe_forces`` scales those sums by mu P_ij / (kx ky). So the load
iterations of section 8 (Decision 1) repeat only the per-shoe scaling.

    R_j = -f_r * sum_i P_ij * u / sqrt(u^2 + v_eps^2),   u = Vx - y_j * omega          (Eq. 65)

Decision (section 7): R_j opposes the ground speed u of the track line, not its slip velocity.
"""

from __future__ import annotations

import math

from numba import njit

from .fastmath import one_minus_exp
from .layout import (CELL_SHEAR, CELL_SLIP, CELL_UMZ, CELL_UX, CELL_UY, CELL_VSX, CELL_VSY, G_F1, G_F2, G_R1, G_R2,
                     GEOM_XC, GEOM_YC, P_CELL_ADR, P_FR, P_K, P_KX, P_KY, P_MU, P_VEPS, P_Y, SHOE_LOAD, SHOE_MZ,
                     SHOE_QX, SHOE_QY, SHOE_SLIP, SHOE_UMZ, SHOE_UX, SHOE_UY, cell_adr, cells_num, shoe_adr,
                     shoes_num, wheels_num)

V_ZERO = 1e-150
"""m/s: a slip speed below this is zero. Its square would be subnormal, and the norm taken from
it imprecise enough to break |f| <= mu P (hypothesis found |Vs| = 1.5e-159 m/s with v_eps = 0)."""


@njit(cache=True, error_model="numpy", inline="always")
def slip_speed(vsx, vsy, veps):
    """The regularised slip speed sqrt(Vsx^2 + Vsy^2 + v_eps^2) [m/s] of Eqs. 57-61."""
    return math.sqrt(vsx * vsx + vsy * vsy + veps * veps)


@njit(cache=True, error_model="numpy", inline="always")
def unit_weight(s, speed):
    """w = s / sqrt(Vsx^2 + Vsy^2 + v_eps^2) [s/m] for the shear factor s = 1 - e^(-j/K) and the
    regularised slip speed ``speed`` (``slip_speed``): the cell carrying p_cell [N] makes the force
    (fx, fy) = -mu p_cell w (Vsx, Vsy) (Eqs. 55-61). Zero for a slip speed below V_ZERO (no
    direction, no force); a NaN propagates. Written without a branch around the division, so a
    loop of it vectorises."""
    w = s / speed
    return 0.0 if speed < V_ZERO else w


@njit(cache=True, error_model="numpy", inline="always")
def shear_stress(par, diag):
    """Section 6, the part that does not depend on the loads, for every cell: the shear factor
    s = tau / (mu p) = 1 - e^(-j/K) (Eq. 56) from its slip displacement j (CELL_SLIP) into
    CELL_SHEAR, and its unit force (ux, uy) = -s (Vsx, Vsy) / |Vs|_reg and unit moment
    xc uy - yc ux [m] (CELL_UX, CELL_UY, CELL_UMZ); then their sums per shoe (``shoe_sums``).
    A pass over contiguous arrays with independent iterations: it vectorises (the exponential,
    the square root, the division)."""
    ncell = cells_num(par)
    veps = par[P_VEPS]
    inv_k = 1.0 / par[P_K]
    oj, ovx, ovy = cell_adr(par, CELL_SLIP), cell_adr(par, CELL_VSX), cell_adr(par, CELL_VSY)
    adr = unit_force_adr(par)
    for cc in range(ncell):
        s = one_minus_exp(diag[oj + cc] * inv_k)
        vsx, vsy = diag[ovx + cc], diag[ovy + cc]
        w = unit_weight(s, slip_speed(vsx, vsy, veps))
        ux = -w * vsx
        uy = -w * vsy
        store_unit_force(par, diag, adr, cc, s, ux, uy)
    shoe_sums(par, diag)


@njit(cache=True, error_model="numpy", inline="always")
def unit_force_adr(par):
    """Where ``store_unit_force`` writes and reads, found once per pass (par and diag are both
    float64 arrays, so a loop that read them from par after writing diag could not hoist them):
    CELL_SHEAR, CELL_UX, CELL_UY, CELL_UMZ in diag, the cell centres GEOM_XC, GEOM_YC in par."""
    ncell = cells_num(par)
    geom = int(par[P_CELL_ADR])
    return (cell_adr(par, CELL_SHEAR), cell_adr(par, CELL_UX), cell_adr(par, CELL_UY), cell_adr(par, CELL_UMZ),
            geom + GEOM_XC * ncell, geom + GEOM_YC * ncell)


@njit(cache=True, error_model="numpy", inline="always")
def store_unit_force(par, diag, adr, cc, s, ux, uy):
    """Cell cc's shear factor s into CELL_SHEAR, its unit force (ux, uy) into CELL_UX, CELL_UY and
    its unit moment about the CoG, xc uy - yc ux [m], into CELL_UMZ (both hulls' shear passes);
    adr from ``unit_force_adr``."""
    osh, oux, ouy, oum, oxc, oyc = adr
    diag[osh + cc] = s
    diag[oux + cc] = ux
    diag[ouy + cc] = uy
    diag[oum + cc] = par[oxc + cc] * uy - par[oyc + cc] * ux


@njit(cache=True, error_model="numpy", inline="always")
def shoe_sums(par, diag):
    """Per shoe (its kx ky cells are contiguous and share one pressure), the sums of its cells'
    unit forces and moments (CELL_UX, CELL_UY, CELL_UMZ) into SHOE_UX, SHOE_UY, SHOE_UMZ, and its
    cells' mean slip displacement into SHOE_SLIP."""
    oj = cell_adr(par, CELL_SLIP)
    oux, ouy, oum = cell_adr(par, CELL_UX), cell_adr(par, CELL_UY), cell_adr(par, CELL_UMZ)
    nper = int(par[P_KX]) * int(par[P_KY])
    oslip, osx, osy, osm = (shoe_adr(par, SHOE_SLIP), shoe_adr(par, SHOE_UX), shoe_adr(par, SHOE_UY),
                            shoe_adr(par, SHOE_UMZ))
    for shoe in range(shoes_num(par)):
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
def shoe_forces(par, diag, mu_adr=-1):
    """Shoe forces and moments about the CoG (Eqs. 57-64) from the shoe loads (SHOE_LOAD) and
    the unit sums of ``shear_stress``: Q_ij = mu P_ij / (kx ky) times the shoe's sums, into
    SHOE_QX, SHOE_QY, SHOE_MZ; a lifted shoe (P_ij <= 0) makes no force. Then each track's
    tractive force F_j = sum_i Qx_ij into G_F1, G_F2 (Eqs. 28-39 use it next step). mu is the
    vehicle's terrain P_MU, or, with ``mu_adr`` >= 0 (the 3-D hull, MODEL.md section 13), each
    shoe's own terrain at ``diag[mu_adr + shoe]``."""
    nper = int(par[P_KX]) * int(par[P_KY])
    scale = par[P_MU] / nper
    op, oqx, oqy, omz = (shoe_adr(par, SHOE_LOAD), shoe_adr(par, SHOE_QX), shoe_adr(par, SHOE_QY),
                         shoe_adr(par, SHOE_MZ))
    osx, osy, osm = shoe_adr(par, SHOE_UX), shoe_adr(par, SHOE_UY), shoe_adr(par, SHOE_UMZ)
    n1 = wheels_num(par, 0)
    f1 = 0.0
    f2 = 0.0
    for shoe in range(shoes_num(par)):
        load = diag[op + shoe]
        k = 0.0
        if load > 0.0:
            k = scale * load if mu_adr < 0 else diag[mu_adr + shoe] * load / nper
        qx = k * diag[osx + shoe]
        diag[oqx + shoe] = qx
        diag[oqy + shoe] = k * diag[osy + shoe]
        diag[omz + shoe] = k * diag[osm + shoe]
        if shoe < n1:
            f1 += qx
        else:
            f2 += qx
    diag[G_F1], diag[G_F2] = f1, f2


@njit(cache=True, error_model="numpy", inline="always")
def track_resistance(fr, load, vx, omega, y, veps):
    """R_j [N], along x, of a track at lateral position y [m] carrying ``load`` [N] (Eq. 65)."""
    u = vx - y * omega
    denom = math.sqrt(u * u + veps * veps)
    if fr == 0.0 or denom < V_ZERO:
        return 0.0
    return -fr * load * u / denom


@njit(cache=True, error_model="numpy", inline="always")
def motion_resistance(par, diag, vx, omega):
    """Section 7 (Eq. 65): R_1, R_2 [N] of the two tracks from their shoe loads (SHOE_LOAD) at
    body-frame Vx [m/s] and yaw rate omega [rad/s], into G_R1, G_R2."""
    op = shoe_adr(par, SHOE_LOAD)
    n1 = wheels_num(par, 0)
    load1 = 0.0
    load2 = 0.0
    for shoe in range(shoes_num(par)):
        if shoe < n1:
            load1 += diag[op + shoe]
        else:
            load2 += diag[op + shoe]
    veps = par[P_VEPS]
    diag[G_R1] = track_resistance(par[P_FR], load1, vx, omega, par[P_Y], veps)
    diag[G_R2] = track_resistance(par[P_FR], load2, vx, omega, par[P_Y + 1], veps)
