"""Shear stress, shoe forces and motion resistance in Warp: MODEL.md sections 6-7 (Eqs. 55-65),
stage by stage as the numba kernel (``physics.shear``): ``shear_stress`` (per cell the shear
factor s = tau / (mu p) = 1 - e^(-j/K) and the unit force -s (Vsx, Vsy) / |Vs|_reg, summed per
shoe: none of it depends on the loads), ``shoe_forces`` (the sums scaled by mu P_ij / (kx ky),
and the tractive forces F_j), ``motion_resistance`` (R_j).
"""

from __future__ import annotations

import math

from ..physics.layout import (CELL_SHEAR, CELL_SLIP, CELL_UMZ, CELL_UX, CELL_UY, CELL_VSX, CELL_VSY, G_F1, G_F2, G_R1,
                              G_R2, GEOM_XC, GEOM_YC, P_CELL_ADR, P_CELL_NUM, P_FR, P_K, P_KX, P_KY, P_MU, P_VEPS,
                              P_WHEEL_NUM, P_Y, SHOE_LOAD, SHOE_MZ, SHOE_QX, SHOE_QY, SHOE_SLIP, SHOE_UMZ, SHOE_UX,
                              SHOE_UY)
from ..physics.shear import V_ZERO
from .arrays import Rows, cell_adr, f64, shoe_adr, shoes_num
from .device import wp

__all__ = ["motion_resistance", "one_minus_exp", "shear_stress", "shoe_forces", "shoe_sums", "slip_speed",
           "track_resistance", "unit_weight"]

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
def slip_speed(vsx: f64, vsy: f64, veps: f64) -> f64:
    """The regularised slip speed sqrt(Vsx^2 + Vsy^2 + v_eps^2) [m/s] of Eqs. 57-61."""
    return wp.sqrt(vsx * vsx + vsy * vsy + veps * veps)


@wp.func
def unit_weight(s: f64, speed: f64) -> f64:
    """w = s / |Vs|_reg [s/m] for the shear factor s and the regularised slip speed ``speed``: the
    cell carrying p_cell makes the force -mu p_cell w (Vsx, Vsy); zero below V_ZERO (no direction)."""
    if speed < _V_ZERO:
        return f64(0.0)
    return s / speed


@wp.func
def shear_stress(par: Rows, r: int, diag: Rows):
    """Section 6, the part that does not depend on the loads, for every cell: the shear factor
    s = tau / (mu p) = 1 - e^(-j/K) (Eq. 56) into CELL_SHEAR, the unit force -s (Vsx, Vsy) /
    |Vs|_reg and moment xc uy - yc ux (CELL_UX, CELL_UY, CELL_UMZ); then their sums per shoe."""
    ncell = int(par[r, P_CELL_NUM])
    geom = int(par[r, P_CELL_ADR])
    veps = par[r, P_VEPS]
    inv_k = f64(1.0) / par[r, P_K]
    o = cell_adr(par, r, 0)                     # cell block b of cell cc: o + b ncell + cc
    oxc = geom + GEOM_XC * ncell
    oyc = geom + GEOM_YC * ncell
    for cc in range(ncell):
        s = one_minus_exp(diag[r, o + CELL_SLIP * ncell + cc] * inv_k)
        vsx = diag[r, o + CELL_VSX * ncell + cc]
        vsy = diag[r, o + CELL_VSY * ncell + cc]
        w = unit_weight(s, slip_speed(vsx, vsy, veps))
        ux = -w * vsx
        uy = -w * vsy
        diag[r, o + CELL_SHEAR * ncell + cc] = s
        diag[r, o + CELL_UX * ncell + cc] = ux
        diag[r, o + CELL_UY * ncell + cc] = uy
        diag[r, o + CELL_UMZ * ncell + cc] = par[r, oxc + cc] * uy - par[r, oyc + cc] * ux
    shoe_sums(par, r, diag)


@wp.func
def shoe_sums(par: Rows, r: int, diag: Rows):
    """Per shoe, the sums of its cells' unit forces and moments into SHOE_UX, SHOE_UY, SHOE_UMZ and
    its cells' mean slip displacement into SHOE_SLIP (``physics.shear.shoe_sums``)."""
    ncell = int(par[r, P_CELL_NUM])
    o = cell_adr(par, r, 0)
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
def shoe_forces(par: Rows, r: int, diag: Rows, mu_adr: int):
    """Shoe forces and moments Q_ij = mu P_ij / (kx ky) times the shoe's unit sums (Eqs. 57-64; a
    lifted shoe makes none) into SHOE_QX, SHOE_QY, SHOE_MZ, and each track's tractive force
    F_j = sum_i Qx_ij into G_F1, G_F2 (``physics.shear.shoe_forces``): mu the vehicle's terrain's
    (``mu_adr`` < 0) or each shoe's own at diag[r, mu_adr + shoe] (the 3-D hull, MODEL.md section 13)."""
    nper = f64(int(par[r, P_KX]) * int(par[r, P_KY]))
    scale = par[r, P_MU] / nper
    n = shoes_num(par, r)
    n1 = int(par[r, P_WHEEL_NUM])
    o = shoe_adr(par, r, 0)                     # shoe block b of shoe i: o + b n + i
    f1 = f64(0.0)
    f2 = f64(0.0)
    for i in range(n):
        load = diag[r, o + SHOE_LOAD * n + i]
        k = f64(0.0)
        if load > f64(0.0):
            k = scale * load
            if mu_adr >= 0:
                k = diag[r, mu_adr + i] * load / nper
        qx = k * diag[r, o + SHOE_UX * n + i]
        diag[r, o + SHOE_QX * n + i] = qx
        diag[r, o + SHOE_QY * n + i] = k * diag[r, o + SHOE_UY * n + i]
        diag[r, o + SHOE_MZ * n + i] = k * diag[r, o + SHOE_UMZ * n + i]
        if i < n1:
            f1 = f1 + qx
        else:
            f2 = f2 + qx
    diag[r, G_F1] = f1
    diag[r, G_F2] = f2


@wp.func
def track_resistance(fr: f64, load: f64, vx: f64, omega: f64, y: f64, veps: f64) -> f64:
    """R_j [N] along x of a track at lateral position y [m] carrying ``load`` [N] (Eq. 65):
    -f_r load u / sqrt(u^2 + v_eps^2), u = Vx - y omega (section 7's Decision)."""
    u = vx - y * omega
    denom = wp.sqrt(u * u + veps * veps)
    if fr == f64(0.0) or denom < _V_ZERO:
        return f64(0.0)
    return -fr * load * u / denom


@wp.func
def motion_resistance(par: Rows, r: int, diag: Rows, vx: f64, omega: f64):
    """Section 7 (Eq. 65): R_1, R_2 [N] of the two tracks from their shoe loads at body-frame Vx
    [m/s] and yaw rate omega [rad/s], into G_R1, G_R2 (``physics.shear.motion_resistance``)."""
    op = shoe_adr(par, r, SHOE_LOAD)
    n1 = int(par[r, P_WHEEL_NUM])
    load1 = f64(0.0)
    load2 = f64(0.0)
    for i in range(shoes_num(par, r)):
        if i < n1:
            load1 = load1 + diag[r, op + i]
        else:
            load2 = load2 + diag[r, op + i]
    veps = par[r, P_VEPS]
    diag[r, G_R1] = track_resistance(par[r, P_FR], load1, vx, omega, par[r, P_Y], veps)
    diag[r, G_R2] = track_resistance(par[r, P_FR], load2, vx, omega, par[r, P_Y + 1], veps)
