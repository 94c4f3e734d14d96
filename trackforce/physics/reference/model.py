"""The whole model for one vehicle at one instant, read top to bottom (MODEL.md sections 2-9).

    hull state, track speeds  ->  body velocity (section 2)
                              ->  running signals now, contact windows (section 5)
                              ->  slip displacement (section 5), slip velocity (section 4)
    previous step's a, F      ->  normal loads with lift-off (section 8)
                              ->  shear stress, shoe forces (section 6), motion resistance (section 7)
                              ->  wrench on the hull (section 9)

``evaluate`` takes the named inputs (``Hull``) and what the model remembers (``Memory``: the
knots of the track history and the previous step's velocities and tractive forces) and returns
the named outputs (``Outputs``) and the memory for the next step. ``euler_step`` and
``simulate`` integrate the hull without MuJoCo, by MuJoCo's semi-implicit Euler step.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from ..params import Options, Terrain, Vehicle
from ..stability import default_slip_speed_eps
from .displacement import slip_displacement
from .kinematics import Cells, body_velocity, cells, ground_vector, slip_velocity
from .loads import Loads, normal_loads
from .shear import ShoeForces, motion_resistance, shoe_forces, wrench
from .window import TIME_TOL, KnotRule, Sample, contact_window, next_sample, steady_knots, steady_sample, within_horizon


@dataclass(frozen=True)
class Model:
    """Everything fixed: the vehicle, terrain and options, the time step dt [s], the slip-speed
    regularisation v_eps [m/s] (``Options.slip_speed_eps`` or its default for dt), the knot
    rule of the history, the cells, and L_G [m] of the load equations."""

    vehicle: Vehicle
    terrain: Terrain
    options: Options
    dt: float
    v_eps: float
    rule: KnotRule
    cells: Cells
    lever_origin: float = 0.0

    @classmethod
    def of(cls, vehicle: Vehicle, terrain: Terrain, options: Options, dt: float, every_sample: bool = False,
           lever_origin: float = 0.0) -> "Model":
        """The model at time step dt [s]; ``every_sample``: keep every step in the history, not only knots."""
        if not dt > 0.0:
            raise ValueError(f"reference.Model.of: dt must be a time step > 0 [s], got {dt!r}")
        v_eps = options.slip_speed_eps
        if v_eps is None:
            v_eps = default_slip_speed_eps(vehicle, terrain, dt)
        return cls(vehicle, terrain, options, dt, v_eps, KnotRule.of(vehicle, options, dt, every_sample),
                   cells(vehicle), lever_origin)


@dataclass(frozen=True)
class Hull:
    """The named inputs at one instant: time t [s], CoG ground position (X, Y) [m], yaw psi [rad],
    ground-frame velocity (VX, VY) [m/s] (MuJoCo's qvel), yaw rate omega [rad/s], and the track
    speeds Vt = (Vt_1 right, Vt_2 left) [m/s] relative to the hull."""

    t: float
    X: float
    Y: float
    psi: float
    VX: float
    VY: float
    omega: float
    Vt: tuple[float, float]


@dataclass(frozen=True)
class Memory:
    """What the model remembers from the last step: its running signals and body-frame velocity
    (Vx, Vy, Vt_1, Vt_2) [m/s] (for the trapezoid and for the acceleration), each track's knots
    (oldest first), and the tractive forces (F_1, F_2) [N] it computed."""

    last: Sample
    velocity: tuple[float, float, float, float]
    knots: tuple[tuple[Sample, ...], tuple[Sample, ...]]
    traction: tuple[float, float]


@dataclass(frozen=True)
class Outputs:
    """The model's outputs at one instant.

    Attributes:
      Vx, Vy: body-frame velocity [m/s]; ax, ay: the body-frame acceleration the loads used [m/s^2].
      loads: the normal loads and their terms (section 8); P: all shoe loads, right track first [N].
      tau0: window start of every cell [s]; j: its slip displacement [m]; Vsx, Vsy: its slip velocity [m/s].
      forces: cell and shoe forces (section 6); slip: mean slip displacement per shoe [m].
      F: tractive forces (F_1, F_2) = sum_i Qx_ij [N]; R: motion resistances (R_1, R_2) [N].
      body: (Fx, Fy, Mz) on the hull in the body frame [N, N, N m]; world: (F_X, F_Y, Mz) in the ground frame.
    """

    Vx: float
    Vy: float
    ax: float
    ay: float
    loads: Loads
    P: np.ndarray
    tau0: np.ndarray
    j: np.ndarray
    Vsx: np.ndarray
    Vsy: np.ndarray
    forces: ShoeForces
    slip: np.ndarray
    F: tuple[float, float]
    R: tuple[float, float]
    body: tuple[float, float, float]
    world: tuple[float, float, float]


def evaluate(model: Model, memory: Memory | None, hull: Hull) -> tuple[Outputs, Memory]:
    """The model at ``hull``, one step after ``memory`` (None: the first step, with the steady
    pre-history of section 5, Decision 3). Returns the outputs and the memory for the next step."""
    v, o, c = model.vehicle, model.options, model.cells
    Vx, Vy = body_velocity(hull.psi, hull.VX, hull.VY)                                   # section 2
    if memory is None:
        now = steady_sample(o.slip, hull.t, 0.0, hull.X, hull.Y, hull.psi, Vx, Vy, hull.omega, hull.Vt)
        knots = steady_knots(model.rule, o.slip, hull.t, hull.X, hull.Y, hull.psi, Vx, Vy, hull.omega, hull.Vt)
    else:
        if abs(hull.t - memory.last.t - model.dt) > TIME_TOL * model.dt:
            raise ValueError(f"reference.evaluate: hull.t = {hull.t!r} s must be one step (dt = {model.dt:g} s) after "
                             f"the memory's {memory.last.t!r} s; pass memory=None to start again")
        now = next_sample(o.slip, memory.last, memory.velocity, hull.t, hull.X, hull.Y, hull.psi, (Vx, Vy, *hull.Vt))
        knots = tuple(within_horizon(k, hull.t, model.rule) for k in memory.knots)
    ax, ay, F = load_inputs(model, memory, hull)                                          # section 8, Decision 1

    # Sections 4-5: each cell's contact window, slip displacement and slip velocity.
    ground = o.slip == "material"
    ncell = len(c.xc)
    tau0, j = np.zeros(ncell), np.zeros(ncell)
    for cell in range(ncell):
        jt = c.track[cell]
        start = contact_window(knots[jt], now, jt, c.a[cell], c.b[cell], model.rule.horizon, ground)
        tau0[cell] = start.t
        j[cell] = math.hypot(*slip_displacement(o.slip, now, start, jt, c.xc[cell], c.yc[cell]))
    Vsx, Vsy = slip_velocity(Vx, Vy, hull.omega, np.asarray(hull.Vt)[c.track], c.xc, c.yc)

    # Sections 8, 6, 7, 9; with load iterations, again from this step's forces (Decision 1).
    loads, forces, F_now, R, body = loaded_forces(model, ax, ay, F, j, Vsx, Vsy, Vx, hull.omega)
    for _ in range(o.load_iterations):
        ax, ay = body[0] / v.mass, body[1] / v.mass
        loads, forces, F_now, R, body = loaded_forces(model, ax, ay, F_now, j, Vsx, Vsy, Vx, hull.omega)

    P = np.concatenate(loads.P)
    outputs = Outputs(Vx=Vx, Vy=Vy, ax=ax, ay=ay, loads=loads, P=P, tau0=tau0, j=j, Vsx=Vsx, Vsy=Vsy, forces=forces,
                      slip=np.bincount(c.shoe, j, len(P)) / np.bincount(c.shoe, minlength=len(P)), F=F_now, R=R,
                      body=body, world=(*ground_vector(hull.psi, body[0], body[1]), body[2]))
    return outputs, remember(model, knots, now, (Vx, Vy, *hull.Vt), F_now)


def loaded_forces(model: Model, ax: float, ay: float, F: tuple[float, float], j, Vsx, Vsy, Vx: float, omega: float):
    """Sections 8, 6, 7 and 9 for given load inputs: the normal loads at (ax, ay) [m/s^2] and
    tractive forces F [N], the shoe forces from the cells' slip displacements j [m] and slip
    velocities (Vsx, Vsy) [m/s], the motion resistances at body-frame Vx [m/s] and omega
    [rad/s], and the wrench. Returns (loads, forces, (F_1, F_2), (R_1, R_2), (Fx, Fy, Mz))."""
    v, terrain = model.vehicle, model.terrain
    loads = normal_loads(v, ax, ay, F, model.lever_origin)
    forces = shoe_forces(model.cells, np.concatenate(loads.P), j, Vsx, Vsy, terrain.friction, terrain.shear_modulus,
                         model.v_eps)
    n1 = v.right.n
    traction = (float(forces.Qx[:n1].sum()), float(forces.Qx[n1:].sum()))
    R = tuple(motion_resistance(terrain.motion_resistance, float(loads.P[k].sum()), Vx, omega, v.tracks[k].y,
                                model.v_eps) for k in range(2))
    return loads, forces, traction, R, wrench(forces.Qx, forces.Qy, forces.Mz, R, (v.right.y, v.left.y))


def load_inputs(model: Model, memory: Memory | None, hull: Hull):
    """(a_x, a_y, (F_1, F_2)) for the loads (section 8, Decision 1): the hull's body-frame
    acceleration over the previous step (its velocity change, in that step's frame) [m/s^2]
    and that step's tractive forces [N]; zero at the first step."""
    if memory is None:
        return 0.0, 0.0, (0.0, 0.0)
    Vx, Vy = body_velocity(memory.last.psi, hull.VX, hull.VY)
    return ((Vx - memory.velocity[0]) / model.dt, (Vy - memory.velocity[1]) / model.dt, memory.traction)


def remember(model: Model, knots, now: Sample, velocity, traction) -> Memory:
    """The memory after this step: ``now`` becomes each track's knot if the knot rule says so."""
    kept = tuple(k + (now,) if model.rule.due(k[-1], now, jt) else k for jt, k in enumerate(knots))
    return Memory(last=now, velocity=velocity, knots=kept, traction=traction)


def euler_step(model: Model, hull: Hull, world: tuple[float, float, float], Vt: tuple[float, float]) -> Hull:
    """The hull one step later under the ground-frame wrench ``world`` = (F_X, F_Y, Mz) (section 9,
    Eqs. 66-68), by MuJoCo's semi-implicit Euler: velocities first, then the pose with the new
    velocities; Vt [m/s]: the track speeds at the new time."""
    dt, m, Iz = model.dt, model.vehicle.mass, model.vehicle.yaw_inertia
    VX, VY, omega = hull.VX + dt * world[0] / m, hull.VY + dt * world[1] / m, hull.omega + dt * world[2] / Iz
    return Hull(hull.t + dt, hull.X + dt * VX, hull.Y + dt * VY, hull.psi + dt * omega, VX, VY, omega, Vt)


def simulate(model: Model, hull: Hull, track_speeds: Callable[[float], tuple[float, float]],
             steps: int) -> list[tuple[Hull, Outputs]]:
    """``steps`` steps from ``hull`` (its Vt replaced by track_speeds(hull.t)) with the track
    speeds track_speeds(t) [m/s]: every step's inputs and outputs."""
    hull = Hull(hull.t, hull.X, hull.Y, hull.psi, hull.VX, hull.VY, hull.omega, track_speeds(hull.t))
    memory, out = None, []
    for _ in range(steps):
        outputs, memory = evaluate(model, memory, hull)
        out.append((hull, outputs))
        hull = euler_step(model, hull, outputs.world, track_speeds(hull.t + model.dt))
    return out
