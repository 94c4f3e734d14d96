"""The 3-D hull's track forces on MuJoCo's contacts, plainly: MODEL.md section 13.

The same model as the numba stages of ``physics.hull3d.evaluate_3d``, function for function
with the same names. Read ``evaluate_3d`` top to bottom:

    the history now, in the hull's plane   next_sample_3d: psi~ = int omega dt,
                                           (X~, Y~) = int R(psi~) (vx, vy) dt (trapezoids)
    section 5    window.contact_window with no horizon, displacement.slip_displacement
    section 4    kinematics.slip_velocity at the CoG's velocity, then ground_point_slip: at
                 each cell's ground point (pitch and roll rates count)
    section 6    holding_shear (the hold of section 13), terrain_shoe_forces (mu of the terrain
                 under each shoe)
    section 7    shoe_resistance (Eq. 65 per shoe, f_r of its terrain)
    section 13   contact_forces (each shoe's force in its contact's tangent plane),
                 nose_forces (the saturated shear of section 6 on the track noses)
    section 8    tension_pulls (Eqs. 28-43: the tensions' pulls on the end wheels)
                 hull_wrench (about the CoG)

Frames: the hull frame (x forward, y left, z up, origin at the CoG), every vector in it. The
inputs are named (``Hull3d``: velocities, track speeds, each shoe's and nose's ``Contact``), so
are the outputs (``Outputs3d``) and the memory one step to the next (``Memory3d``).

Section 13's decisions (``physics.hull3d`` says why): below v_eps the shear turns towards the
slip displacement (``holding_shear``); the windows are found in track travel only, never capped
at T_h, and knots come by travel alone, none in time (``knot_due_3d``; T_h only sets how far back
the steady pre-history of section 5, Decision 3, reaches); the loads P_ij are inputs (the
contacts' normal forces), so section 8 gives only the tensions.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..params import NOSE_NAMES, Noses, Options, Terrain, Vehicle
from ..stability import default_slip_speed_eps
from .displacement import slip_displacement
from .kinematics import Cells, cells, ground_vector, slip_velocity
from .loads import track_tensions
from .shear import ShoeForces
from .window import TIME_TOL, KnotRule, Sample, contact_window, next_sample, steady_knots, steady_sample

J_ZERO = 1e-12
"""[m] a slip displacement below this has no direction (its shear factor is ~1e-11 anyway)."""
V_ZERO = 1e-150
"""[m/s] a slip speed below this is zero: no direction, no force (``physics.shear.V_ZERO``)."""


@dataclass(frozen=True)
class Contact:
    """A shoe's or a track nose's contact with the ground, as MuJoCo's last constraint solve
    left it: the normal force ``load`` P [N] (0: no contact), the force-weighted contact point
    ``point`` c [m] and unit normal ``normal`` n (out of the ground) [-] in the hull frame, and
    the ``terrain`` there (mu, K, f_r; a nose uses only mu)."""

    load: float
    point: tuple[float, float, float]
    normal: tuple[float, float, float]
    terrain: Terrain = Terrain()


@dataclass(frozen=True)
class Hull3d:
    """The named inputs at one instant: time t [s]; the CoG's velocity ``v`` = (vx, vy, vz) [m/s]
    and the hull's angular velocity ``w`` = (wx, wy, wz) [rad/s], both in the hull frame; the
    track speeds Vt = (Vt_1 right, Vt_2 left) [m/s]; each shoe's contact (``shoes``: right track
    front to rear, then left) and each nose's (``noses``: ``params.NOSE_NAMES`` order)."""

    t: float
    v: tuple[float, float, float]
    w: tuple[float, float, float]
    Vt: tuple[float, float]
    shoes: tuple[Contact, ...]
    noses: tuple[Contact, ...]


@dataclass(frozen=True)
class Model3d:
    """Everything fixed: the vehicle, the options, the time step dt [s], v_eps [m/s], the knot
    rule, the cells and the noses' directions (``params.Noses``)."""

    vehicle: Vehicle
    options: Options
    dt: float
    v_eps: float
    rule: KnotRule
    cells: Cells
    noses: Noses

    @classmethod
    def of(cls, vehicle: Vehicle, options: Options, dt: float, noses: Noses, terrain: Terrain = Terrain(),
           tilt_inertia: tuple[float, float] | None = None) -> "Model3d":
        """The model at time step dt [s]; v_eps is ``options.slip_speed_eps`` or the default for
        dt on ``terrain`` with the hull's (Ixx, Iyy) ``tilt_inertia`` [kg m^2] (``stability``)."""
        if not dt > 0.0:
            raise ValueError(f"reference.Model3d.of: dt must be a time step > 0 [s], got {dt!r}")
        v_eps = options.slip_speed_eps
        if v_eps is None:
            v_eps = default_slip_speed_eps(vehicle, terrain, dt, tilt_inertia=tilt_inertia)
        return cls(vehicle, options, dt, v_eps, KnotRule.of(vehicle, options, dt), cells(vehicle), noses)


@dataclass(frozen=True)
class Memory3d:
    """What the model remembers from the last step: its running signals (psi~ and, for the
    material model, X~, Y~ in the hull's plane), the hull-frame (vx, vy, Vt_1, Vt_2) [m/s] and
    yaw rate wz [rad/s] then (the trapezoids'), each track's knots (oldest first) and the
    tractive forces (F_1, F_2) [N] it computed (the next step's tensions)."""

    last: Sample
    velocity: tuple[float, float, float, float]
    omega: float
    knots: tuple[tuple[Sample, ...], tuple[Sample, ...]]
    traction: tuple[float, float]


@dataclass(frozen=True)
class Outputs3d:
    """The model's outputs at one instant (ncell cells, nshoe shoes, 4 noses; hull frame).

    Attributes:
      tau0: window start of every cell [s]; J: its slip displacement (jx, jy) [m] as section 5
        gives it (the hull frame for ``paper``, the hull's plane for ``material``), shape
        (ncell, 2); j = |J| [m]; Vsx, Vsy: its slip velocity at its ground point [m/s];
        shear: s = 1 - exp(-j/K) [-]; ux, uy: its unit force [-] (the force is mu P_cell times it).
      forces: cell forces and shoe sums Qx, Qy [N], Mz about the CoG [N m]; slip: mean j per shoe [m].
      F: (F_1, F_2) = sum_i Qx_ij [N]; R_shoe: R_ij per shoe [N]; R: (R_1, R_2) [N].
      contact_force: each shoe's force in its contact's tangent plane, (nshoe, 3) [N];
        contact_moment: its moment about n_ij at c_ij [N m]; nose_force: (4, 3) [N].
      T: (T_11, T_n1, T_12, T_n2) [N]; pulls: (t_11, t_n1, t_12, t_n2) on the end wheels [N].
      wrench: (Fx, Fy, Fz, Mx, My, Mz) about the CoG [N, N m]; lifts: unloaded shoes per track.
    """

    tau0: np.ndarray
    J: np.ndarray
    j: np.ndarray
    Vsx: np.ndarray
    Vsy: np.ndarray
    shear: np.ndarray
    ux: np.ndarray
    uy: np.ndarray
    forces: ShoeForces
    slip: np.ndarray
    F: tuple[float, float]
    R_shoe: np.ndarray
    R: tuple[float, float]
    contact_force: np.ndarray
    contact_moment: np.ndarray
    nose_force: np.ndarray
    T: tuple[float, float, float, float]
    pulls: tuple[float, float, float, float]
    wrench: tuple[float, float, float, float, float, float]
    lifts: tuple[int, int]


# --------------------------------------------------------------------------------------------
# The history in the hull's plane (sections 5 and 13)
# --------------------------------------------------------------------------------------------
def next_sample_3d(slip: str, last: Sample, last_velocity, last_omega: float, t: float, velocity,
                   omega: float) -> Sample:
    """The signals at time t [s], one step after ``last``, integrated in the hull's own plane by
    the trapezoid rule: psi~ = int wz dt, and for the material model (X~, Y~) = int R(psi~)
    (vx, vy) dt; velocity = (vx, vy, Vt_1, Vt_2) [m/s] and omega = wz [rad/s] now,
    ``last_velocity`` and ``last_omega`` then. On flat level ground these are the planar hull's
    yaw and ground position, so both slip models are the planar model's (section 13)."""
    h = 0.5 * (t - last.t)
    psi = last.psi + h * (last_omega + omega)
    X = Y = 0.0
    if slip == "material":
        X0, Y0 = ground_vector(last.psi, last_velocity[0], last_velocity[1])
        X1, Y1 = ground_vector(psi, velocity[0], velocity[1])
        X, Y = last.A + h * (X0 + X1), last.B + h * (Y0 + Y1)
    return next_sample(slip, last, last_velocity, t, X, Y, psi, velocity)


def knot_due_3d(rule: KnotRule, knot: Sample, sample: Sample, j: int) -> bool:
    """Section 5's knot rule for the 3-D hull: a knot when track j has travelled delta_j since
    ``knot`` (no knots in time: there is no horizon, section 13, so a parked or creeping track's
    window reaches back to when its material touched down)."""
    return abs(sample.S[j] - knot.S[j]) >= rule.delta[j]


# --------------------------------------------------------------------------------------------
# The stages
# --------------------------------------------------------------------------------------------
def ground_point_slip(Vsx, Vsy, wx: float, wy: float, cz):
    """Section 13: the slip velocity (Vsx, Vsy) [m/s] of cells (section 4, at the CoG's velocity)
    moved to their ground points (xc, yc, cz), cz [m] the contact point's height under the
    cell's shoe: the pitch and roll rates (wx, wy) [rad/s] add (w x (0, 0, cz))_xy = (wy cz, -wx cz)."""
    return Vsx + wy * cz, Vsy - wx * cz


def holding_shear(j, J, Vsx, Vsy, K, v_eps: float):
    """Section 6 per cell with the hold of section 13: the shear factor s = 1 - exp(-j/K)
    (Eq. 56; K [m] of the terrain under the cell's shoe) and the unit force

        u = -s [Vs / |Vs|_reg + (1 - |Vs| / |Vs|_reg) J / |J|],   |Vs|_reg = sqrt(|Vs|^2 + v_eps^2),

    with J [m] the slip displacement in the hull frame, shape (ncell, 2). Above v_eps the second
    term fades as (v_eps / |Vs|)^2 / 2 (section 6's force); at rest it points the force against
    the displacement, as the soil's stress does. No force for a slip speed below V_ZERO; no hold
    for |J| <= J_ZERO. Returns (s, ux, uy)."""
    s = -np.expm1(-j / K)
    Vs = np.hypot(Vsx, Vsy)
    reg = np.sqrt(Vsx ** 2 + Vsy ** 2 + v_eps ** 2)
    moving = reg >= V_ZERO
    along = np.divide(s, reg, out=np.zeros_like(s), where=moving)                 # s / |Vs|_reg
    hold = np.divide(s * (1.0 - np.divide(Vs, reg, out=np.ones_like(s), where=moving)), j, out=np.zeros_like(s),
                     where=moving & (j > J_ZERO))                                  # s (1 - |Vs|/|Vs|_reg) / |J|
    return s, -along * Vsx - hold * J[:, 0], -along * Vsy - hold * J[:, 1]


def terrain_shoe_forces(cells: Cells, P, mu, ux, uy) -> ShoeForces:
    """Eqs. 57-64 on the terrain under each shoe: the cell force is mu_ij P_ij / (kx ky) times its
    unit force, from the shoe loads P [N] and frictions mu [-] (per shoe); a shoe without load
    (P <= 0) makes none. Qx, Qy [N] and Mz = sum (xc fy - yc fx) [N m] about the CoG per shoe."""
    per_cell = np.where(P > 0.0, mu * P, 0.0)[cells.shoe] / np.bincount(cells.shoe)[cells.shoe]
    fx, fy = per_cell * ux, per_cell * uy
    n = len(P)
    return ShoeForces(fx=fx, fy=fy, Qx=np.bincount(cells.shoe, fx, n), Qy=np.bincount(cells.shoe, fy, n),
                      Mz=np.bincount(cells.shoe, cells.xc * fy - cells.yc * fx, n))


def shoe_resistance(P, f_r, vx: float, wy: float, wz: float, cz, y, v_eps: float):
    """Eq. 65 per shoe, R_ij = -f_r P_ij u / sqrt(u^2 + v_eps^2) [N] against the ground speed
    u = vx + wy cz - y_j wz [m/s] of the track line under it (section 7's decision), with f_r [-]
    of its terrain, cz [m] its contact point's height and y_j [m] its track's line (per shoe)."""
    u = vx + wy * cz - y * wz
    speed = np.sqrt(u ** 2 + v_eps ** 2)
    return np.where((P > 0.0) & (speed >= V_ZERO), -f_r * P * np.divide(u, speed, out=np.zeros_like(u),
                                                                         where=speed >= V_ZERO), 0.0)


def tangent_frame(n):
    """(t, l) of a contact normal n (unit, shape (3,)): t the hull's x axis projected onto the plane
    normal to n (normalised; the z axis's for a normal along x), l = n x t."""
    x = np.array([1.0, 0.0, 0.0])
    t = x - np.dot(x, n) * n
    if np.linalg.norm(t) < 1e-9:
        t = np.array([0.0, 0.0, 1.0]) - n[2] * n
    t = t / np.linalg.norm(t)
    return t, np.cross(n, t)


def contact_forces(Qx, Qy, Mz, R, c, n):
    """Section 13: each shoe's force (Qx + R, Qy) [N] in its contact's tangent plane, F = (Qx + R) t
    + Qy l (``tangent_frame`` of its normal n, shape (nshoe, 3)), to act at its contact point c [m]
    (shape (nshoe, 3)); and its moment about n at c, Mz_ij less the moment of (Qx, Qy) at c [N m].
    Returns (F of shape (nshoe, 3), the moments)."""
    F = np.zeros((len(Qx), 3))
    for k in range(len(Qx)):
        t, l = tangent_frame(n[k])
        F[k] = (Qx[k] + R[k]) * t + Qy[k] * l
    return F, Mz - (c[:, 0] * Qy - c[:, 1] * Qx)


def nose_forces(noses: tuple[Contact, ...], directions, track, v, w, Vt, v_eps: float):
    """Section 13, the track noses: a loaded nose carries the saturated shear of section 6
    (j >> K: tau = p mu), F = -mu N s / sqrt(|s|^2 + v_eps^2) [N], against the slip velocity s of
    the track there: the velocity of the hull's point c, v + w x c, plus the track's material
    running along the nose at Vt_j (``directions``: per nose its unit vector at Vt_j > 0; ``track``:
    its j), less its part along the contact normal. Returns shape (4, 3)."""
    F = np.zeros((len(noses), 3))
    for k, nose in enumerate(noses):
        if not nose.load > 0.0:
            continue
        c, n = np.asarray(nose.point), np.asarray(nose.normal)
        s = np.asarray(v) + np.cross(w, c) + Vt[track[k]] * np.asarray(directions[k])
        s = s - np.dot(s, n) * n
        speed = math.sqrt(np.dot(s, s) + v_eps ** 2)
        if speed >= V_ZERO:
            F[k] = -nose.terrain.friction * nose.load / speed * s
    return F


def tension_pulls(vehicle: Vehicle, traction: tuple[float, float]):
    """Section 8's track tensions (Eqs. 28-39) from the previous step's tractive forces F_j [N]
    (zero at the first step), and their pulls on the end wheels towards the hull (Eqs. 40-43),
    t_1j = T_1j sin(theta_f), t_nj = T_nj sin(theta_r). Returns ((T_11, T_n1, T_12, T_n2),
    (t_11, t_n1, t_12, t_n2)) [N]."""
    T, pulls = [], []
    for tr, F in zip(vehicle.tracks, traction):
        t1, tn = track_tensions(vehicle.pretension, F)
        T += [t1, tn]
        pulls += [t1 * math.sin(math.radians(tr.approach_deg)), tn * math.sin(math.radians(tr.departure_deg))]
    return tuple(T), tuple(pulls)


def hull_wrench(c, F, mn, n, nose_c, nose_F):
    """The track forces' wrench (Fx, Fy, Fz, Mx, My, Mz) [N, N m] about the CoG: the shoes' forces
    F at their contact points c with their moments mn about the normals n (each (nshoe, 3) but mn),
    and the noses' forces nose_F at their contact points nose_c (the tensions are internal)."""
    force = F.sum(axis=0) + nose_F.sum(axis=0)
    moment = np.cross(c, F).sum(axis=0) + (mn[:, None] * n).sum(axis=0) + np.cross(nose_c, nose_F).sum(axis=0)
    return (*(float(f) for f in force), *(float(m) for m in moment))


# --------------------------------------------------------------------------------------------
# The whole evaluation
# --------------------------------------------------------------------------------------------
def evaluate_3d(model: Model3d, memory: Memory3d | None, hull: Hull3d) -> tuple[Outputs3d, Memory3d]:
    """The 3-D hull's track forces at ``hull``, one step after ``memory`` (None: the first step,
    with section 5's steady pre-history of the hull's hull-frame motion, in its plane from
    psi~ = X~ = Y~ = 0). Returns the outputs and the memory for the next step."""
    v, o, c = model.vehicle, model.options, model.cells
    if len(hull.shoes) != v.right.n + v.left.n or len(hull.noses) != len(NOSE_NAMES):
        raise ValueError(f"reference.evaluate_3d: hull.shoes must hold {v.right.n + v.left.n} contacts (right track "
                         f"front to rear, then left) and hull.noses {len(NOSE_NAMES)} ({', '.join(NOSE_NAMES)}); got "
                         f"{len(hull.shoes)} and {len(hull.noses)}")
    (vx, vy, _), (wx, wy, wz) = hull.v, hull.w          # vz moves only the noses (nose_forces)
    velocity = (vx, vy, *hull.Vt)
    if memory is None:
        now = steady_sample(o.slip, hull.t, 0.0, 0.0, 0.0, 0.0, vx, vy, wz, hull.Vt)
        knots = steady_knots(model.rule, o.slip, hull.t, 0.0, 0.0, 0.0, vx, vy, wz, hull.Vt)
        traction = (0.0, 0.0)
    else:
        if abs(hull.t - memory.last.t - model.dt) > TIME_TOL * model.dt:
            raise ValueError(f"reference.evaluate_3d: hull.t = {hull.t!r} s must be one step (dt = {model.dt:g} s) "
                             f"after the memory's {memory.last.t!r} s; pass memory=None to start again")
        now = next_sample_3d(o.slip, memory.last, memory.velocity, memory.omega, hull.t, velocity, wz)
        knots, traction = memory.knots, memory.traction
    shoes = hull.shoes
    P = np.array([s.load for s in shoes], float)
    point = np.array([s.point for s in shoes], float).reshape(-1, 3)
    normal = np.array([s.normal for s in shoes], float).reshape(-1, 3)
    mu, K, f_r = (np.array([getattr(s.terrain, a) for s in shoes], float)
                  for a in ("friction", "shear_modulus", "motion_resistance"))

    # Section 5: each cell's contact window (in track travel only) and slip displacement.
    ncell = len(c.xc)
    tau0, J = np.zeros(ncell), np.zeros((ncell, 2))
    for cell in range(ncell):
        jt = c.track[cell]
        start = contact_window(knots[jt], now, jt, c.a[cell], c.b[cell], math.inf, o.slip == "material")
        tau0[cell] = start.t
        J[cell] = slip_displacement(o.slip, now, start, jt, c.xc[cell], c.yc[cell])
    j = np.hypot(J[:, 0], J[:, 1])
    # Section 4 at each cell's ground point; section 6 with the hold (J in the hull frame).
    Vsx, Vsy = ground_point_slip(*slip_velocity(vx, vy, wz, np.asarray(hull.Vt)[c.track], c.xc, c.yc), wx, wy,
                                 point[c.shoe, 2])
    ch, sh = (math.cos(now.psi), math.sin(now.psi)) if o.slip == "material" else (1.0, 0.0)
    J_hull = np.c_[ch * J[:, 0] + sh * J[:, 1], ch * J[:, 1] - sh * J[:, 0]]        # R(-psi~) J
    s, ux, uy = holding_shear(j, J_hull, Vsx, Vsy, K[c.shoe], model.v_eps)
    forces = terrain_shoe_forces(c, P, mu, ux, uy)
    n1 = v.right.n
    F_now = (float(forces.Qx[:n1].sum()), float(forces.Qx[n1:].sum()))
    # Section 7 per shoe; section 13 in the contact planes and on the noses; section 8's tensions.
    y = np.array([tr.y for tr in v.tracks for _ in tr.wheel_x])
    R_shoe = shoe_resistance(P, f_r, vx, wy, wz, point[:, 2], y, model.v_eps)
    F_contact, mn = contact_forces(forces.Qx, forces.Qy, forces.Mz, R_shoe, point, normal)
    track = tuple(k // 2 for k in range(len(hull.noses)))
    F_nose = nose_forces(hull.noses, model.noses.directions, track, hull.v, hull.w, hull.Vt, model.v_eps)
    T, pulls = tension_pulls(v, traction)
    nose_point = np.array([n.point for n in hull.noses], float).reshape(-1, 3)
    wrench = hull_wrench(point, F_contact, mn, normal, nose_point, F_nose)

    shoe_cells = np.bincount(c.shoe, minlength=len(P))
    outputs = Outputs3d(tau0=tau0, J=J, j=j, Vsx=Vsx, Vsy=Vsy, shear=s, ux=ux, uy=uy, forces=forces,
                        slip=np.bincount(c.shoe, j, len(P)) / shoe_cells, F=F_now, R_shoe=R_shoe,
                        R=(float(R_shoe[:n1].sum()), float(R_shoe[n1:].sum())), contact_force=F_contact,
                        contact_moment=mn, nose_force=F_nose, T=T, pulls=pulls, wrench=wrench,
                        lifts=(int(np.sum(~(P[:n1] > 0.0))), int(np.sum(~(P[n1:] > 0.0)))))
    kept = tuple(k + (now,) if knot_due_3d(model.rule, k[-1], now, jt) else k for jt, k in enumerate(knots))
    return outputs, Memory3d(last=now, velocity=velocity, omega=wz, knots=kept, traction=F_now)
