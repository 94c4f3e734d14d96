"""Shear stress, cell forces, shoe forces and moments, motion resistance: MODEL.md sections 6-7
(the paper's Eqs. 55-65).

    p = P_ij / A_tp,   tau = p * mu * (1 - exp(-j / K))                          (Eqs. 55-56)
    (fx, fy) = -tau * dx*dy * (Vsx, Vsy) / sqrt(Vsx^2 + Vsy^2 + v_eps^2)         (Eqs. 57-61)
    Mz += xc*fy - yc*fx                                                           (Eqs. 62, 64)

The cells tile the shoe, so tau*dx*dy = mu * P_ij/(kx*ky) * (1 - exp(-j/K)): the shoe area
cancels out of the magnitudes. The force opposes the slip velocity; v_eps regularises its
direction near zero slip (v_eps = 0 is the paper exactly, and then a cell with exactly zero
slip velocity makes no force). Hence |(fx, fy)| <= mu * P_cell and |Q_ij| <= mu * P_ij.

    R_j = -f_r * sum_i P_ij * u / sqrt(u^2 + v_eps^2),   u = Vx - y_j * omega          (Eq. 65)

Decision (section 7): R_j opposes the ground speed u of the track line, not its slip velocity.
"""

from __future__ import annotations

import math

from numba import njit


V_ZERO = 1e-150
"""m/s: a slip speed below this is zero. Its square would be subnormal, and the norm taken from
it imprecise enough to break |f| <= mu P (hypothesis found |Vs| = 1.5e-159 m/s with v_eps = 0)."""


@njit(cache=True, error_model="numpy", inline="always")
def cell_force(p_cell, mu, k, disp, vsx, vsy, veps):
    """Shear force (fx, fy) [N] of a cell carrying p_cell [N] with slip displacement disp [m]
    and slip velocity (vsx, vsy) [m/s], on ground of friction mu and shear modulus k [m]."""
    denom = math.sqrt(vsx * vsx + vsy * vsy + veps * veps)
    if p_cell <= 0.0 or denom < V_ZERO:
        return 0.0, 0.0
    f = mu * p_cell * (-math.expm1(-disp / k)) / denom
    return -f * vsx, -f * vsy


@njit(cache=True, error_model="numpy", inline="always")
def motion_resistance(fr, load, vx, omega, y, veps):
    """R_j [N], along x, of a track at lateral position y [m] carrying ``load`` [N] (Eq. 65)."""
    u = vx - y * omega
    denom = math.sqrt(u * u + veps * veps)
    if fr == 0.0 or denom < V_ZERO:
        return 0.0
    return -fr * load * u / denom
