"""The time-step stability bound of the track forces and the default v_eps (MODEL.md section 6).

Near zero slip the regularised shear force is a damper C1 / v_eps, and MuJoCo applies it
explicitly, so each time step has a smallest stable v_eps (``stability_speed``); the default
v_eps follows it above a floor of the vehicle's own (``slip_speed_floor``: small enough that its
mild turns stay unbiased; ``default_slip_speed_eps``), and ``check_stability`` refuses settings
no v_eps makes stable.
"""

from __future__ import annotations

import math

import numpy as np

from .params import Terrain, Vehicle, cell_geometry, positive


def static_cell_loads(vehicle: Vehicle) -> np.ndarray:
    """Load of each cell at rest [N], in ``params.cell_geometry`` order (MODEL.md section 6):
    the shoe loads of section 8 at rest (the plain model's ``reference.normal_loads``, so the
    bound needs no compiled kernel) shared equally by the shoe's cells."""
    from .reference.loads import normal_loads      # here: the reference model imports this module

    per = vehicle.cells[0] * vehicle.cells[1]
    return np.repeat(np.concatenate(normal_loads(vehicle, 0.0, 0.0, (0.0, 0.0), 0.0).P), per) / per


def shear_damping(vehicle: Vehicle, terrain: Terrain, sprocket_inertia: float | None = None,
                  tilt_inertia: tuple[float, float] | None = None):
    """Mass matrix M and near-zero-slip damping C1 of the vehicle (``stability_speed``).

    Generalised velocities qdot = (vx, vy, omega) [m/s, m/s, rad/s], and with a drivetrain also
    (vt_1, vt_2) [m/s]. M = diag(m, m, Iz[, I_s/r_s^2, I_s/r_s^2]) [kg, kg m^2]. At zero slip
    each cell's regularised force (section 6) is the damper -(mu P_c / v_eps) Vs_c with
    Vs_c = J_c qdot (section 4: rows (1, 0, -yc, -[j=1], -[j=2]) and (0, 1, xc, 0, 0)), and the
    motion resistance (section 7) the damper -(f_r P_j / v_eps)(vx - y_j omega); the track's
    reaction -F_j acts on vt_j through the sprocket (section 9a). Both are symmetric:
    C1 = sum_c mu P_c J_c^T J_c + sum_j f_r P_j a_j^T a_j, so the damping is C1 / v_eps [N s/m].
    P_c are the static cell loads.

    ``tilt_inertia`` = (Ixx, Iyy) [kg m^2]: the 3-D hull (MODEL.md section 13), whose roll and pitch
    rates (omega_x, omega_y, the last two generalised velocities) move each cell's ground point
    (xc, yc, -H) too, by (-H omega_y, +H omega_x): a shear force at the ground rolls and pitches the
    hull, so the ground points are more mobile than the CoG (laterally by 1/m + H^2/Ixx, 2.5 times
    1/m for Table 1) and the bound is higher.
    """
    track, _, xc, yc = cell_geometry(vehicle)
    pc = static_cell_loads(vehicle)
    driven = sprocket_inertia is not None
    tilt = 2 if tilt_inertia is not None else 0
    n = (5 if driven else 3) + tilt
    m = np.diag([vehicle.mass, vehicle.mass, vehicle.yaw_inertia] +
                ([sprocket_inertia / vehicle.sprocket_radius**2] * 2 if driven else []) +
                (list(tilt_inertia) if tilt else []))
    c1 = np.zeros((n, n))
    for j, tr in enumerate(vehicle.tracks):
        on = track == j
        jx = np.zeros((int(on.sum()), n))          # d Vsx_c / d qdot
        jx[:, 0], jx[:, 2] = 1.0, -yc[on]
        jy = np.zeros_like(jx)                     # d Vsy_c / d qdot
        jy[:, 1], jy[:, 2] = 1.0, xc[on]
        a = np.zeros(n)                            # d (vx - y_j omega) / d qdot
        a[0], a[2] = 1.0, -tr.y
        if driven:
            jx[:, 3 + j] = -1.0
        if tilt:
            jx[:, n - 1] = -vehicle.cog_height          # omega_y moves the ground point by -H omega_y along x
            jy[:, n - 2] = vehicle.cog_height           # omega_x by +H omega_x along y
        w = terrain.friction * pc[on]
        c1 += jx.T @ (w[:, None] * jx) + jy.T @ (w[:, None] * jy)
        c1 += terrain.motion_resistance * float(pc[on].sum()) * np.outer(a, a)
    return m, c1


def stability_speed(vehicle: Vehicle, terrain: Terrain, dt: float, sprocket_inertia: float | None = None,
                    servo_gain: float = 0.0, servo_implicit: bool = False,
                    tilt_inertia: tuple[float, float] | None = None) -> float:
    """v_min [m/s]: the smallest v_eps an explicit step of dt keeps stable near zero slip
    (``math.inf`` when no v_eps can: the servo alone is unstable, ``servo_stable``).

    MODEL.md section 6 bounds translation and yaw separately; this is the bound of the coupled
    system, which goes beyond it. Near zero slip the track forces are the damper C1 / v_eps
    (``shear_damping``); a velocity servo (``set_drivetrain``: joint torque
    (servo_gain / r_s)(ctrl - r_s omega_s)) adds the damper K = servo_gain / r_s^2 [N s/m] on
    each vt_j, whose "mass" is I_s / r_s^2. MuJoCo applies xfrc_applied and qfrc_applied
    explicitly, so one step maps qdot to (1 - dt M^-1 (K + C1/v_eps)) qdot (Euler; RK4's real
    stability interval is longer, so the bound is safe for it): stable iff
    lambda_max(M^-1 (K + C1/v_eps)) dt < 2, i.e. iff D - C1/v_eps is positive definite with
    D = (2/dt) M - K. With the implicit integrators the servo's velocity derivative is implicit,
    the step is (M + dt K)^-1 (M - dt C1/v_eps), and D = (2/dt) M + K. So D must be positive
    definite (for the explicit servo: servo_gain dt / I_s < 2), and then
    v_min = lambda_max(D^-1/2 C1 D^-1/2), the largest generalised eigenvalue of (C1, D):
    lambda_max falls monotonically as v_eps grows. Without a drivetrain (or for a torque
    drivetrain, K = 0) this reduces to (dt/2) lambda_max(M^-1 C1), which is MODEL.md's
    (mu dt/2) max(g, sum P_c r_c^2 / Iz) when the translation and yaw modes do not couple.
    """
    dt = positive("timestep", "dt", dt)
    m, c1 = shear_damping(vehicle, terrain, sprocket_inertia, tilt_inertia)
    d = (2.0 / dt) * m
    if sprocket_inertia is not None:
        k = servo_gain / vehicle.sprocket_radius**2
        d[3, 3] += k if servo_implicit else -k
        d[4, 4] += k if servo_implicit else -k
    if not servo_stable(sprocket_inertia, servo_gain, dt, servo_implicit):
        return math.inf
    s = 1.0 / np.sqrt(np.diag(d))                 # D is diagonal: D^-1/2 C1 D^-1/2 is symmetric
    return float(np.linalg.eigvalsh(s[:, None] * c1 * s[None, :])[-1])


def servo_stable(sprocket_inertia: float | None, servo_gain: float, dt: float, servo_implicit: bool = False) -> bool:
    """Whether the sprocket with its velocity servo alone is stable under MuJoCo's step:
    servo_gain dt / I_s < 2 when the servo is explicit (Euler, RK4), always when implicit."""
    return sprocket_inertia is None or servo_implicit or servo_gain * dt / sprocket_inertia < 2.0


V_MIN_LIMIT = 0.5
"""[m/s] the largest v_min a default v_eps follows. Beyond it the regularised shear force
(section 6) would be smeared over slip speeds that manoeuvres reach (a pivot turn slips at about
1 m/s), so ``check_stability`` asks for a smaller time step instead."""


def check_stability(vehicle: Vehicle, terrain: Terrain, dt: float, sprocket_inertia: float | None = None,
                    servo_gain: float = 0.0, servo_implicit: bool = False, user_eps: bool = False,
                    tilt_inertia: tuple[float, float] | None = None) -> float:
    """v_min of ``stability_speed``, or ValueError naming the setting to change: when the servo
    alone is unstable (no v_eps helps), or, for a default v_eps (``user_eps`` False), when v_min
    exceeds ``V_MIN_LIMIT``."""
    if not servo_stable(sprocket_inertia, servo_gain, dt, servo_implicit):
        raise ValueError(f"the servo drivetrain is unstable at time step {dt:g} s: servo_gain*dt/sprocket_inertia = "
                         f"{servo_gain:g}*{dt:g}/{sprocket_inertia:g} = {servo_gain * dt / sprocket_inertia:.3g} >= 2 "
                         f"(MuJoCo's Euler and RK4 steps apply the servo explicitly); use a smaller timestep, a "
                         f"larger sprocket_inertia or a smaller servo_gain (or the implicitfast integrator)")
    vmin = stability_speed(vehicle, terrain, dt, sprocket_inertia, servo_gain, servo_implicit, tilt_inertia)
    if not user_eps and vmin > V_MIN_LIMIT:
        knobs = "a smaller timestep"
        if sprocket_inertia is not None:
            knobs += ", a larger sprocket_inertia" + (" or a smaller servo_gain" if servo_gain > 0 else "")
        raise ValueError(f"at time step {dt:g} s the track forces need slip_speed_eps >= {vmin:.3g} m/s to stay stable, "
                         f"beyond the {V_MIN_LIMIT:g} m/s a slip model can smear and still be friction; use {knobs}")
    return vmin


V_EPS_CAP = 0.01
"""[m/s] the largest floor of the default v_eps: MODEL.md section 6's 0.01 m/s, the paper
vehicle's (its floor, ``slip_speed_floor``, is this cap: its results stay as they were)."""
MILD_TURN = 0.1
"""[rad/s] the mildest steady turn (5.7 deg/s, 63 s per revolution) whose yaw rate the default
v_eps keeps within ``TURN_BIAS`` of the v_eps -> 0 limit (``slip_speed_floor``)."""
EPS_SHARE = 0.034
"""v_eps over the slip speed omega * l across the contact that keeps a steady turn's yaw rate
within ``TURN_BIAS`` (measured: the bias grows about as (1.6 ... 3.2) (v_eps / (omega l))^2 on
the library's vehicles, tools/slip_eps_bias.py; docs/MODEL.md, section 6 notes)."""
TURN_BIAS = 0.005
"""The bias of a steady turn's yaw rate [-] that the default v_eps allows at ``MILD_TURN``."""


def contact_length(vehicle: Vehicle) -> float:
    """l [m]: the shorter of the two tracks' contact spans x_lead - x_trail (section 5)."""
    return min(lead - trail for lead, trail in (vehicle.contact_span(j) for j in range(2)))


def slip_speed_floor(vehicle: Vehicle) -> float:
    """The vehicle's floor of the default v_eps [m/s]: min(V_EPS_CAP, EPS_SHARE MILD_TURN l).

    The regularised shear (section 6) weakens the cells whose slip speed is below about v_eps. In
    a steady turn of yaw rate omega the slip speeds across a contact of length l are of order
    omega l, so the yaw rate's bias against the v_eps -> 0 limit is a function of
    v_eps / (omega l): below TURN_BIAS (0.5 %) for v_eps <= EPS_SHARE omega l. The floor keeps it
    there for every turn at least as fast as MILD_TURN: 1.7 mm/s on the 0.5 m contact of the
    ``ugv``, 9.6 mm/s on the M113's 2.82 m, and the cap 0.01 m/s (MODEL.md section 6) on the
    paper's 3.08 m (whose results therefore stay as they were)."""
    return min(V_EPS_CAP, EPS_SHARE * MILD_TURN * contact_length(vehicle))


def default_slip_speed_eps(vehicle: Vehicle, terrain: Terrain, dt: float, sprocket_inertia: float | None = None,
                           servo_gain: float = 0.0, servo_implicit: bool = False,
                           tilt_inertia: tuple[float, float] | None = None) -> float:
    """The default v_eps = max(v_floor, 1.5 v_min) for time step dt [m/s] (MODEL.md section 6,
    and its notes): v_floor of ``slip_speed_floor`` (the vehicle's own turns stay unbiased),
    v_min of ``stability_speed`` (the step stays stable; ``tilt_inertia``: the 3-D hull's
    (Ixx, Iyy)). Where 1.5 v_min exceeds the floor the step is too long for the vehicle's mildest
    turns (without a servo v_min grows in proportion to the step: the floor holds up to
    dt v_floor / (1.5 v_min))."""
    floor = slip_speed_floor(vehicle)
    return max(floor, 1.5 * stability_speed(vehicle, terrain, dt, sprocket_inertia, servo_gain, servo_implicit,
                                            tilt_inertia))



def safe_time_step(vehicle: Vehicle, terrain: Terrain, v_eps: float, dt: float, sprocket_inertia: float | None = None,
                   servo_gain: float = 0.0, servo_implicit: bool = False,
                   tilt_inertia: tuple[float, float] | None = None) -> float:
    """The longest time step [s], at most dt, at which ``v_eps`` [m/s] has the default's margin,
    v_eps >= 1.5 v_min (0 when no step gives it: v_eps = 0). Without a servo v_min grows in
    proportion to the step, so it is dt v_eps / (1.5 v_min(dt)); with one, it is found by
    bisection (v_min still rises with the step)."""
    if v_eps <= 0.0:
        return 0.0

    def ok(step):
        return 1.5 * stability_speed(vehicle, terrain, step, sprocket_inertia, servo_gain, servo_implicit,
                                     tilt_inertia) <= v_eps

    if ok(dt):
        return dt
    if sprocket_inertia is None or servo_gain == 0.0:
        return dt * v_eps / (1.5 * stability_speed(vehicle, terrain, dt, sprocket_inertia, tilt_inertia=tilt_inertia))
    lo, hi = 0.0, dt
    for _ in range(50):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if ok(mid) else (lo, mid)
    return lo
