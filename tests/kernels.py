"""The one place tests call the fast kernels (``physics.step.evaluate``, ``physics.loads.loads``,
``physics.hull3d.evaluate_3d``) and read their outputs by slot (``physics.layout``): the kernels'
layouts are addressed only here.

``Kernel.eval`` takes the reference model's named inputs (``reference.Hull``) and returns the
kernel's outputs under the reference's names, so a test compares the two field by field;
``Kernel3d.evaluate`` does the same for the 3-D hull (``reference.Hull3d``, ``reference.Outputs3d``).
"""

from __future__ import annotations

import math

import numpy as np

from numba import njit

from trackforce.physics import hull3d as H3
from trackforce.physics import layout as L
from trackforce.physics import reference as ref
from trackforce.physics import step as S
from trackforce.physics.flat import loads as _kernel_loads
from trackforce.physics.history import new_state
from trackforce.physics.layout import P_COL_NUM
from trackforce.physics.packing import pack
from trackforce.physics.params import Noses, Options, Terrain, Vehicle, cell_geometry
from trackforce.physics.ptr import fptr, iptr


class _Slots:
    """What the adapters share: a kernel's packed parameters, state and ``diag`` for one vehicle,
    and its outputs both hulls have, read by slot."""

    def __init__(self, vehicle: Vehicle, terrain: Terrain, options: Options, dt: float, noses: Noses | None = None):
        self.vehicle, self.dt = vehicle, dt
        self.par = pack(vehicle, terrain, options, dt, noses=noses)
        self.st, self.dq = new_state(self.par)
        self.diag = np.zeros(L.diag_size(self.par))
        self.ntot = vehicle.right.n + vehicle.left.n
        self.ncell = len(cell_geometry(vehicle)[0])

    def shoes(self, block) -> np.ndarray:
        """The SHOE_* ``block`` (right track front to rear, then left)."""
        a = L.shoe_adr(self.par, block)
        return self.diag[a:a + self.ntot].copy()

    def cells(self, block) -> np.ndarray:
        """The CELL_* ``block`` (``params.cell_geometry`` order)."""
        a = L.cell_adr(self.par, block)
        return self.diag[a:a + self.ncell].copy()

    def shared_outputs(self) -> dict:
        """Shoe loads and forces, cell slip, tractive forces, resistances, tensions, lift-offs."""
        d = self.diag
        return dict(P=self.shoes(L.SHOE_LOAD), Qx=self.shoes(L.SHOE_QX), Qy=self.shoes(L.SHOE_QY),
                    Mz=self.shoes(L.SHOE_MZ), slip=self.shoes(L.SHOE_SLIP), j=self.cells(L.CELL_SLIP),
                    Vsx=self.cells(L.CELL_VSX), Vsy=self.cells(L.CELL_VSY), F=(d[L.G_F1], d[L.G_F2]),
                    R=(d[L.G_R1], d[L.G_R2]), T=tuple(d[L.G_T:L.G_T + 4]),
                    lifts=(int(d[L.G_LIFT1]), int(d[L.G_LIFT2])))


class Kernel(_Slots):
    """``step.evaluate`` for one vehicle, its state kept between calls."""

    def __init__(self, vehicle: Vehicle, terrain: Terrain, options: Options, dt: float):
        super().__init__(vehicle, terrain, options, dt)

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
        d = self.diag
        return dict(self.shared_outputs(), world=(d[L.G_FX], d[L.G_FY], d[L.G_MZ]),
                    body=(d[L.G_FXB], d[L.G_FYB], d[L.G_MZ]), ax=d[L.G_AX], ay=d[L.G_AY], Vx=d[L.G_VX],
                    Vy=d[L.G_VY], diag=d.copy())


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


@njit(cache=True)
def _evaluate_3d(par, st, dq, diag, t, v, w, vt1, vt2):
    """``hull3d.evaluate_3d`` on arrays (it takes raw pointers, ``ptr``), the CoG's ground position 0,
    the hull upright."""
    H3.evaluate_3d(fptr(par), fptr(st), iptr(dq), fptr(diag), t, v[0], v[1], v[2], w[0], w[1], w[2], vt1, vt2,
                   0.0, 0.0, 0.0, 1.0)


class Kernel3d(_Slots):
    """``hull3d.evaluate_3d`` for one 3-D vehicle, its state kept between calls: the inputs it
    reads from ``diag`` (each shoe's and nose's contact) written there from a ``reference.Hull3d``."""

    def __init__(self, vehicle: Vehicle, terrain: Terrain, options: Options, dt: float, noses: Noses):
        super().__init__(vehicle, terrain, options, dt, noses)

    def _inputs(self, hull: ref.Hull3d):
        """Each shoe's and nose's load, contact point, normal and terrain into the kernel's inputs."""
        d, par = self.diag, self.par
        for contacts, load, adr, point, normal, mu in (
                (hull.shoes, L.shoe_adr(par, L.SHOE_LOAD), L.contact_adr, L.CONTACT_C, L.CONTACT_N, L.CONTACT_MU),
                (hull.noses, L.nose_adr(par, L.NOSEC_LOAD), L.nose_adr, L.NOSEC_C, L.NOSEC_N, L.NOSEC_MU)):
            count = len(contacts)
            d[load:load + count] = [c.load for c in contacts]
            for block, rows in ((point, [c.point for c in contacts]), (normal, [c.normal for c in contacts])):
                a = adr(par, block)
                d[a:a + 3 * count] = np.asarray(rows, float).T.ravel()         # blocks x, y, z
            a = adr(par, mu)
            d[a:a + count] = [c.terrain.friction for c in contacts]
        for block, values in ((L.CONTACT_INVK, [1.0 / c.terrain.shear_modulus for c in hull.shoes]),
                              (L.CONTACT_FR, [c.terrain.motion_resistance for c in hull.shoes])):
            a = L.contact_adr(par, block)
            d[a:a + self.ntot] = values

    def evaluate(self, hull: ref.Hull3d) -> dict:
        """The kernel at ``hull``: a dict with the reference's output names (``reference.Outputs3d``),
        and the head's psi~, the status, the knots the fuller ring holds and its capacity."""
        self._inputs(hull)
        _evaluate_3d(self.par, self.st, self.dq, self.diag, hull.t, np.asarray(hull.v, float),
                     np.asarray(hull.w, float), hull.Vt[0], hull.Vt[1])
        return self.outputs()

    def outputs(self) -> dict:
        d, par, n = self.diag, self.par, self.ntot

        def contacts(block):
            a = L.contact_adr(par, block)
            return d[a:a + n].copy()

        def vectors(a, count):                  # three blocks x, y, z of ``count`` values -> (count, 3)
            return d[a:a + 3 * count].reshape(3, count).T.copy()

        return dict(self.shared_outputs(), J=np.c_[self.cells(L.CELL_JX), self.cells(L.CELL_JY)],
                    shear=self.cells(L.CELL_SHEAR), ux=self.cells(L.CELL_UX), uy=self.cells(L.CELL_UY),
                    R_shoe=contacts(L.CONTACT_RES), contact_force=vectors(L.contact_adr(par, L.CONTACT_F), n),
                    contact_moment=contacts(L.CONTACT_MN), nose_force=vectors(L.nose_adr(par, L.NOSEC_F), L.NOSES),
                    pulls=tuple(d[L.G_PULL:L.G_PULL + 4]),
                    wrench=(d[L.G_FXB], d[L.G_FYB], d[L.G_FZB], d[L.G_MXB], d[L.G_MYB], d[L.G_MZ]),
                    psi=d[L.head_adr(par) + L.SIG_PSI], status=int(d[L.G_STATUS]),
                    knots=int(max(self.st[L.S_KNOT_NUM], self.st[L.S_KNOT_NUM + 1])), knot_cap=int(par[L.P_KNOT_CAP]))
