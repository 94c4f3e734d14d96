"""Shear stress, shoe forces, motion resistance and the wrench in Warp: MODEL.md sections 6, 7, 9
(Eqs. 55-68), as the numba kernel computes them (``physics.shear``, ``physics.step``).

A cell's force is mu P_cell times its unit force -w (Vsx, Vsy), w = (1 - e^(-j/K)) / |Vs|_reg,
and P_cell is the same for the kx ky cells of a shoe, so ``shoe_forces`` sums the unit forces
per shoe (independent of the loads) and scales each shoe's sum by its load once.
"""

from __future__ import annotations

import math

from ..physics.layout import (G_F1, G_F2, G_R1, G_R2, P_FR, P_KX, P_KY, P_MU, P_VEPS, P_WHEEL_NUM, P_Y, SHOE_LOAD,
                              SHOE_MZ, SHOE_QX, SHOE_QY, SHOE_UMZ, SHOE_UX, SHOE_UY)
from ..physics.shear import V_ZERO
from .arrays import Rows, f64, shoe_adr, shoes_num
from .device import wp

__all__ = ["motion_resistance", "one_minus_exp", "shear_stress", "shear_weight", "shoe_forces", "slip_speed",
           "wrench"]

_SERIES = wp.constant(wp.float64(1.0 / 16.0))
"""Below this j/K, 1 - e^(-x) by its Taylor series to x^8 (truncation < 1e-15 relative), as the
numba kernel; above, 1 - exp(-x) loses nothing to cancellation."""
_C3, _C4, _C5, _C6, _C7, _C8 = (wp.constant(wp.float64(1.0 / math.factorial(k))) for k in range(3, 9))
"""1/k!, the series' coefficients (constants, computed in float64: arithmetic on literals inside a
Warp function is float32)."""
_V_ZERO = wp.constant(wp.float64(V_ZERO))


@wp.func
def one_minus_exp(x: f64) -> f64:
    """1 - e^(-x) for x >= 0 (the shear-stress factor of Eq. 56), to about 1e-15 relative."""
    if x < _SERIES:
        x2 = x * x
        p = (f64(1.0) - x * f64(0.5)) + x2 * (_C3 - x * _C4) + x2 * x2 * ((_C5 - x * _C6) + x2 * (_C7 - x * _C8))
        return x * p
    return f64(1.0) - wp.exp(-x)


@wp.func
def shear_stress(p: f64, mu: f64, j: f64, inv_k: f64) -> f64:
    """tau = p mu (1 - exp(-j/K)) [Pa] under normal pressure p [Pa] after slip displacement j [m]
    on ground of friction mu and shear modulus K = 1/inv_k [m] (Eq. 56)."""
    return p * mu * one_minus_exp(j * inv_k)


@wp.func
def slip_speed(vsx: f64, vsy: f64, veps: f64) -> f64:
    """The regularised slip speed sqrt(Vsx^2 + Vsy^2 + v_eps^2) [m/s] of Eqs. 57-61."""
    return wp.sqrt(vsx * vsx + vsy * vsy + veps * veps)


@wp.func
def shear_weight(j: f64, inv_k: f64, denom: f64) -> f64:
    """w = (1 - e^(-j/K)) / |Vs|_reg [s/m] (the cell's force is -mu P_cell w (Vsx, Vsy)); zero
    below the slip speed V_ZERO (no direction, no force)."""
    if denom < _V_ZERO:
        return f64(0.0)
    return shear_stress(f64(1.0), f64(1.0), j, inv_k) / denom


@wp.func
def motion_resistance(fr: f64, load: f64, vx: f64, omega: f64, y: f64, veps: f64) -> f64:
    """R_j [N] along x of a track at lateral position y [m] carrying ``load`` [N] (Eq. 65):
    -f_r load u / sqrt(u^2 + v_eps^2), u = Vx - y omega (section 7's Decision)."""
    u = vx - y * omega
    denom = wp.sqrt(u * u + veps * veps)
    if fr == f64(0.0) or denom < _V_ZERO:
        return f64(0.0)
    return -fr * load * u / denom


@wp.func
def wrench(par: Rows, r: int, diag: Rows, vx: f64, om: f64):
    """Track forces F_j, resistances R_j (into diag's G_F1, G_F2, G_R1, G_R2) and the body-frame
    wrench (Fx, Fy, Mz) [N, N, N m] at the CoG from the shoe forces in diag (Eqs. 65-68):
    Fx = sum Qx + R_1 + R_2, Fy = sum Qy, Mz = sum Mz_ij - y_1 R_1 - y_2 R_2."""
    n1 = int(par[r, P_WHEEL_NUM])
    op = shoe_adr(par, r, SHOE_LOAD)
    oqx = shoe_adr(par, r, SHOE_QX)
    oqy = shoe_adr(par, r, SHOE_QY)
    omz = shoe_adr(par, r, SHOE_MZ)
    fyb = f64(0.0)
    mzb = f64(0.0)
    f1 = f64(0.0)
    f2 = f64(0.0)
    load1 = f64(0.0)
    load2 = f64(0.0)
    for i in range(shoes_num(par, r)):
        fyb = fyb + diag[r, oqy + i]
        mzb = mzb + diag[r, omz + i]
        if i < n1:
            f1 = f1 + diag[r, oqx + i]
            load1 = load1 + diag[r, op + i]
        else:
            f2 = f2 + diag[r, oqx + i]
            load2 = load2 + diag[r, op + i]
    y1 = par[r, P_Y]
    y2 = par[r, P_Y + 1]
    veps = par[r, P_VEPS]
    r1 = motion_resistance(par[r, P_FR], load1, vx, om, y1, veps)
    r2 = motion_resistance(par[r, P_FR], load2, vx, om, y2, veps)
    diag[r, G_F1] = f1
    diag[r, G_F2] = f2
    diag[r, G_R1] = r1
    diag[r, G_R2] = r2
    return f1 + f2 + r1 + r2, fyb, mzb - y1 * r1 - y2 * r2


@wp.func
def shoe_forces(par: Rows, r: int, diag: Rows, vx: f64, om: f64):
    """Shoe forces and moments Q_ij = mu P_ij / (kx ky) times the shoe's unit sums (Eqs. 55-64;
    a lifted shoe makes none) into diag's SHOE_QX, SHOE_QY, SHOE_MZ, then ``wrench``."""
    scale = par[r, P_MU] / f64(int(par[r, P_KX]) * int(par[r, P_KY]))
    n = shoes_num(par, r)
    o = shoe_adr(par, r, 0)                     # shoe block b of shoe i: o + b n + i
    for i in range(n):
        load = diag[r, o + SHOE_LOAD * n + i]
        k = f64(0.0)
        if load > f64(0.0):
            k = scale * load
        diag[r, o + SHOE_QX * n + i] = k * diag[r, o + SHOE_UX * n + i]
        diag[r, o + SHOE_QY * n + i] = k * diag[r, o + SHOE_UY * n + i]
        diag[r, o + SHOE_MZ * n + i] = k * diag[r, o + SHOE_UMZ * n + i]
    return wrench(par, r, diag, vx, om)
