"""Hull kinematics and slip velocity in Warp: MODEL.md sections 2 and 4 (Eqs. 1-12), float64."""

from __future__ import annotations

from ..physics.layout import CELL_VSX, CELL_VSY, GEOM_TRACK, GEOM_XC, GEOM_YC, P_CELL_ADR, P_CELL_NUM
from .arrays import Rows, cell_adr, f64
from .device import wp

__all__ = ["body_velocity", "cell_slip_velocity", "ground_vector", "slip_velocity"]


@wp.func
def body_velocity(psi: f64, vxw: f64, vyw: f64):
    """Body-frame (Vx, Vy) [m/s] of a hull at yaw psi [rad] moving at ground-frame (vxw, vyw) [m/s]."""
    c = wp.cos(psi)
    s = wp.sin(psi)
    return c * vxw + s * vyw, -s * vxw + c * vyw


@wp.func
def ground_vector(psi: f64, fx: f64, fy: f64):
    """A body-frame vector (fx, fy) turned into the ground frame at yaw psi [rad]."""
    c = wp.cos(psi)
    s = wp.sin(psi)
    return c * fx - s * fy, s * fx + c * fy


@wp.func
def cell_slip_velocity(vx: f64, vy: f64, omega: f64, vt: f64, xc: f64, yc: f64):
    """(Vsx, Vsy) [m/s] of a cell at (xc, yc) [m] on a track moving at vt [m/s] (Eqs. 10-11):
    Vsx = Vx - yc omega - Vt_j, Vsy = Vy + xc omega."""
    return vx - yc * omega - vt, vy + xc * omega


@wp.func
def slip_velocity(par: Rows, r: int, diag: Rows, vx: f64, vy: f64, omega: f64, vt1: f64, vt2: f64):
    """Section 4 for every cell (``physics.slip.slip_velocity``): its slip velocity into CELL_VSX,
    CELL_VSY for body-frame (vx, vy) [m/s], yaw rate omega [rad/s], track speeds vt1, vt2 [m/s]."""
    ncell = int(par[r, P_CELL_NUM])
    geom = int(par[r, P_CELL_ADR])
    ovx = cell_adr(par, r, CELL_VSX)
    ovy = cell_adr(par, r, CELL_VSY)
    for cc in range(ncell):
        vt = vt1
        if par[r, geom + GEOM_TRACK * ncell + cc] != f64(0.0):
            vt = vt2
        vsx, vsy = cell_slip_velocity(vx, vy, omega, vt, par[r, geom + GEOM_XC * ncell + cc],
                                      par[r, geom + GEOM_YC * ncell + cc])
        diag[r, ovx + cc] = vsx
        diag[r, ovy + cc] = vsy
