"""Shear stress, shoe forces, motion resistance and the wrench on the hull: MODEL.md sections 6, 7
and 9 (Eqs. 55-68), plainly. Forces in N, moments in N m, speeds in m/s, lengths in m."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .kinematics import Cells


def shear_stress(p, mu: float, j, K: float):
    """tau = p mu (1 - exp(-j/K)) [Pa] under normal pressure p [Pa] after slip displacement j [m]
    on ground of friction mu and shear modulus K [m] (Eq. 56)."""
    return p * mu * -np.expm1(-np.asarray(j) / K)


@dataclass(frozen=True)
class ShoeForces:
    """Cell forces (fx, fy) [N] in cell order and their sums per shoe: Qx, Qy [N], Mz [N m]."""

    fx: np.ndarray
    fy: np.ndarray
    Qx: np.ndarray
    Qy: np.ndarray
    Mz: np.ndarray


def shoe_forces(cells: Cells, P: np.ndarray, j: np.ndarray, Vsx: np.ndarray, Vsy: np.ndarray, mu: float, K: float,
                v_eps: float) -> ShoeForces:
    """The shear forces of every cell and shoe (Eqs. 55-64) from the shoe loads P [N] (per shoe),
    the cells' slip displacements j [m] and slip velocities (Vsx, Vsy) [m/s]:

        p = P_ij / A_tp,   tau = p mu (1 - exp(-j/K)),
        (fx, fy) = -tau dx dy (Vsx, Vsy) / sqrt(Vsx^2 + Vsy^2 + v_eps^2)
        Qx_ij = sum fx,  Qy_ij = sum fy,  Mz_ij = sum (xc fy - yc fx)   over the shoe's cells

    The force opposes the slip velocity; v_eps [m/s] regularises its direction (section 6); with
    v_eps = 0 a cell with exactly zero slip velocity makes no force."""
    tau = shear_stress(P[cells.shoe] / cells.shoe_area, mu, j, K)
    speed = np.sqrt(Vsx ** 2 + Vsy ** 2 + v_eps ** 2)
    opposing = np.divide(tau * cells.area, speed, out=np.zeros_like(speed), where=speed > 0.0)
    fx, fy = -opposing * Vsx, -opposing * Vsy
    shoes = len(P)
    return ShoeForces(fx=fx, fy=fy, Qx=np.bincount(cells.shoe, fx, shoes), Qy=np.bincount(cells.shoe, fy, shoes),
                      Mz=np.bincount(cells.shoe, cells.xc * fy - cells.yc * fx, shoes))


def motion_resistance(f_r: float, P_track: float, Vx: float, omega: float, y: float, v_eps: float) -> float:
    """R_j [N] along x of a track at lateral position y [m] carrying P_track = sum_i P_ij [N]
    (Eq. 65, section 7): R_j = -f_r P_track u / sqrt(u^2 + v_eps^2) with u = Vx - y omega, the
    ground speed of the track line (Decision: not its slip velocity)."""
    u = Vx - y * omega
    speed = (u * u + v_eps * v_eps) ** 0.5
    return 0.0 if speed == 0.0 else -f_r * P_track * u / speed


def wrench(Qx: np.ndarray, Qy: np.ndarray, Mz: np.ndarray, R: tuple[float, float],
           y: tuple[float, float]) -> tuple[float, float, float]:
    """Body-frame force (Fx, Fy) [N] and yaw moment Mz [N m] on the hull at the CoG (Eqs. 66-68)
    from the shoe forces and the tracks' resistances R_j at lateral positions y_j [m]:

        Fx = sum Qx + R_1 + R_2,   Fy = sum Qy,   Mz = sum Mz_ij - y_1 R_1 - y_2 R_2"""
    return (float(Qx.sum() + R[0] + R[1]), float(Qy.sum()),
            float(Mz.sum() - y[0] * R[0] - y[1] * R[1]))
