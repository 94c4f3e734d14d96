"""The one place tests call the fast kernels (``physics.step.evaluate``, ``physics.loads.loads``)
and read their outputs by slot (``physics.layout``): the kernels' layouts are addressed only here.

``Kernel.eval`` takes the reference model's named inputs (``reference.Hull``) and returns the
kernel's outputs under the reference's names, so a test compares the two field by field.
"""

from __future__ import annotations

import math

import numpy as np

from trackforce.physics import layout as L
from trackforce.physics import reference as ref
from trackforce.physics import step as S
from trackforce.physics.flat import loads as _kernel_loads
from trackforce.physics.history import new_state
from trackforce.physics.layout import P_COL_NUM
from trackforce.physics.packing import pack
from trackforce.physics.params import Options, Terrain, Vehicle, cell_geometry


class Kernel:
    """``step.evaluate`` for one vehicle, its state kept between calls."""

    def __init__(self, vehicle: Vehicle, terrain: Terrain, options: Options, dt: float):
        self.vehicle, self.dt = vehicle, dt
        self.par = pack(vehicle, terrain, options, dt)
        self.st, self.dq = new_state(self.par)
        self.diag = np.zeros(L.diag_size(self.par))
        self.ntot = vehicle.right.n + vehicle.left.n
        self.ncell = len(cell_geometry(vehicle)[0])

    @property
    def columns(self) -> int:
        """Cell columns the kernel searches a window for (the ky cells of a shoe sharing xc)."""
        return int(self.par[P_COL_NUM])

    def evaluate(self, hull: ref.Hull) -> dict:
        """The kernel at ``hull``: a dict with the reference's output names (``reference.Outputs``)."""
        S.evaluate(self.par, self.st, self.dq, self.diag, hull.t, hull.X, hull.Y, hull.psi, hull.VX, hull.VY,
                   hull.omega, hull.Vt[0], hull.Vt[1])
        return self.outputs()

    def eval(self, t, vx, vy, om, vt1, vt2, x=0.0, y=0.0, psi=0.0) -> dict:
        """The kernel for body-frame velocities (vx, vy) [m/s] at yaw psi [rad]."""
        c, s = math.cos(psi), math.sin(psi)
        return self.evaluate(ref.Hull(t, x, y, psi, c * vx - s * vy, s * vx + c * vy, om, (vt1, vt2)))

    def outputs(self) -> dict:
        d, par, n, nc = self.diag, self.par, self.ntot, self.ncell

        def shoes(block):
            a = L.shoe_adr(par, block)
            return d[a:a + n].copy()

        def cells(block):
            a = L.cell_adr(par, block)
            return d[a:a + nc].copy()

        return dict(P=shoes(L.SHOE_LOAD), Qx=shoes(L.SHOE_QX), Qy=shoes(L.SHOE_QY), Mz=shoes(L.SHOE_MZ),
                    slip=shoes(L.SHOE_SLIP), j=cells(L.CELL_SLIP), Vsx=cells(L.CELL_VSX), Vsy=cells(L.CELL_VSY),
                    world=(d[L.G_FX], d[L.G_FY], d[L.G_MZ]), body=(d[L.G_FXB], d[L.G_FYB], d[L.G_MZ]),
                    F=(d[L.G_F1], d[L.G_F2]), R=(d[L.G_R1], d[L.G_R2]), T=tuple(d[L.G_T:L.G_T + 4]),
                    lifts=(int(d[L.G_LIFT1]), int(d[L.G_LIFT2])), ax=d[L.G_AX], ay=d[L.G_AY],
                    Vx=d[L.G_VX], Vy=d[L.G_VY], diag=d.copy())


def kernel_simulate(model: ref.Model, hull: ref.Hull, track_speeds, steps: int) -> list[tuple[ref.Hull, dict]]:
    """``reference.simulate`` with the kernel in place of ``reference.evaluate``: the same Euler
    loop (``reference.euler_step``), so the two runs differ only by their force models."""
    k = Kernel(model.vehicle, model.terrain, model.options, model.dt)
    hull = ref.Hull(hull.t, hull.X, hull.Y, hull.psi, hull.VX, hull.VY, hull.omega, track_speeds(hull.t))
    out = []
    for _ in range(steps):
        r = k.evaluate(hull)
        out.append((hull, r))
        hull = ref.euler_step(model, hull, r["world"], track_speeds(hull.t + model.dt))
    return out


def kernel_loads(vehicle: Vehicle, ax=0.0, ay=0.0, F=(0.0, 0.0), L_G=0.0):
    """The kernel's shoe loads (right then left) [N], tensions (T_11, T_n1, T_12, T_n2) [N] and lift-off counts."""
    pr, pl, t, lifts = _kernel_loads(vehicle, ax, ay, F, L_G)
    return np.concatenate([pr, pl]), np.asarray(t), tuple(int(x) for x in lifts)
