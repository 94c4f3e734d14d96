"""Hull kinematics and slip velocity in Warp: MODEL.md sections 2 and 4 (Eqs. 1-12), float64."""

from __future__ import annotations

from .arrays import f64
from .device import wp

__all__ = ["body_velocity", "ground_vector", "slip_velocity"]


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
def slip_velocity(vx: f64, vy: f64, omega: f64, vt: f64, xc: f64, yc: f64):
    """(Vsx, Vsy) [m/s] of a cell at (xc, yc) [m] on a track moving at vt [m/s] (Eqs. 10-11):
    Vsx = Vx - yc omega - Vt_j, Vsy = Vy + xc omega."""
    return vx - yc * omega - vt, vy + xc * omega
