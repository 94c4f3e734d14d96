"""The batch's Warp kernels (one module: one compile, cached by Warp): the force stage that the
MuJoCo Warp callbacks launch over every vehicle of every world, the end of a step, and reset.

``force_stage`` reads each vehicle's hull state from MuJoCo Warp's float32 ``qpos``/``qvel``
and its track speeds (``ctrl`` of the track actuators, or r_s times the sprocket speeds of a
drivetrain, MODEL.md section 9a), evaluates the model in float64 (``model.evaluate``), writes the
world-frame wrench into the ``xfrc_applied`` row of the vehicle's force body (and the sprocket
reactions -r_s F_j into ``qfrc_passive``) and the SCENARIO.md row of the state.

The hull's pose is kept in float64 beside MuJoCo Warp's float32 ``qpos`` (``pose``): with an
integrator whose position update is qpos += dt qvel (Euler, implicit, implicitfast) the batch
takes that update in float64 from the new velocities and writes the float32 rounding of the
result back, so the pose does not drift by float32's rounding of each step's small increment
(a systematic 1e-5 to 1e-4 of the path over 10^4 steps of 1 ms otherwise); a pose that moved by
more than its float32 rounding allows was set from outside and is taken as it is.
"""

from __future__ import annotations

from ..physics.history import SYNC_ADVANCED, SYNC_INTERMEDIATE, SYNC_REBUILT, SYNC_SAME
from ..physics.layout import BODY_3D, G_F1, G_F2, G_FX, G_FY, G_MZ, P_BODY, P_DT, P_RS, P_YAW0, S_VALID
from ..physics.step import STATUS_DIVERGED
from .arrays import Hints, Rows, f64
from .device import wp
from .model import evaluate, write_row

wp.set_module_options({"enable_backward": False})   # no adjoints: half the compile time

STAGE_FIRST, STAGE_RK4_MID, STAGE_RK4_LAST = 0, 1, 2
"""Which force evaluation of a step a callback is: the first (``mj_forward``'s, or the only one
of Euler and the implicit integrators), one of RK4's two midpoint stages (between the step's
instants: the head is reused), RK4's last stage (at the next instant)."""
APPLY_NONE, APPLY_KINEMATIC, APPLY_DRIVETRAIN = 0, 1, 2
"""Which vehicles a launch evaluates and applies forces to: none applied (outputs only, every
vehicle), those with kinematic tracks (the control callback), those with a drivetrain (the
passive callback)."""

A_QX, A_QY, A_QYAW, A_DX, A_DY, A_DYAW, A_ACT1, A_ACT2, A_SPR1, A_SPR2, A_BODY = range(11)
"""Columns of the per-vehicle address table: qpos and dof addresses of slide_x, slide_y, yaw, the
track actuators, the sprocket dofs (-1: kinematic tracks) and the force body."""
POSE_VALID = 3
"""Column of ``pose`` that is 1.0 while the float64 pose (x, y, yaw of the joints) holds."""


@wp.func
def profile_value(time: wp.array2d(dtype=wp.float64), values: wp.array2d(dtype=wp.float64), r: int, n: int,
                  t: f64) -> f64:
    """Piecewise-linear input of row r (its n first points) at t (``mj.stepping.profile_value``):
    a repeated time is a step, the first value holds before the first time, the last after."""
    if t < time[r, 0]:
        return values[r, 0]
    lo = int(0)
    hi = n - 1
    if t >= time[r, hi]:
        return values[r, hi]
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if time[r, mid] <= t:
            lo = mid
        else:
            hi = mid
    return values[r, lo] + (t - time[r, lo]) * (values[r, lo + 1] - values[r, lo]) / (time[r, lo + 1] - time[r, lo])


@wp.func
def when(stage: int, now: int, head: int, valid: f64) -> int:
    """What the evaluation is to the history (``history.sync``'s ``when``) at step ``now`` of a
    vehicle whose head is at step ``head``, its history valid (``valid``: S_VALID) or not."""
    if valid != f64(1.0):
        return SYNC_REBUILT
    if stage == STAGE_RK4_MID:
        return SYNC_INTERMEDIATE
    if now == head:
        return SYNC_SAME
    if now == head + 1:
        return SYNC_ADVANCED
    return SYNC_REBUILT


@wp.func
def instant(stage: int, steps: wp.array(dtype=wp.int32), heads: wp.array(dtype=wp.int32), st: Rows, w: int, r: int):
    """(now, told): the step an evaluation at ``stage`` of row r in world w is at (RK4's last stage:
    the next one) and what it is to the history (``when``)."""
    now = steps[w]
    if stage == STAGE_RK4_LAST:
        now = now + 1
    return now, when(stage, now, heads[r], st[r, S_VALID])


@wp.func
def evaluated(apply: int, sprocket: int) -> bool:
    """Whether a launch for ``apply`` evaluates a vehicle whose first sprocket dof is ``sprocket``
    (-1: kinematic tracks, else a drivetrain)."""
    if apply == APPLY_KINEMATIC:
        return sprocket < 0
    return apply != APPLY_DRIVETRAIN or sprocket >= 0


@wp.func
def _pose(pose: Rows, r: int, k: int, q: f64, dq: f64, advanced: bool, shadow: int) -> f64:
    """Coordinate k of the float64 pose (see the module docstring) from MuJoCo's float32 one q
    and velocity dq; the caller writes it back."""
    p = q
    if shadow != 0 and pose[r, POSE_VALID] == f64(1.0):
        p = pose[r, k]
        if advanced:
            p = p + dq
        if wp.abs(p - q) > f64(1e-4) + f64(1e-6) * wp.abs(q):   # moved from outside
            p = q
    pose[r, k] = p
    return p


@wp.kernel
def force_stage(par: Rows, st: Rows, dq: Hints, diag: Rows, rows: wp.array3d(dtype=wp.float64), slot: int,
                steps: wp.array(dtype=wp.int32), heads: wp.array(dtype=wp.int32), pose: Rows,
                adr: wp.array2d(dtype=wp.int32), qpos: wp.array2d(dtype=wp.float32),
                qvel: wp.array2d(dtype=wp.float32), ctrl: wp.array2d(dtype=wp.float32),
                xfrc: wp.array2d(dtype=wp.spatial_vector), qfrc: wp.array2d(dtype=wp.float32), stage: int,
                apply: int, shadow: int):
    """One force evaluation of vehicle v of world w (the module docstring)."""
    w, v = wp.tid()
    nveh = adr.shape[0]
    r = w * nveh + v
    if int(par[r, P_BODY]) == BODY_3D or not evaluated(apply, adr[v, A_SPR1]):   # 3-D: kernels3d
        return
    driven = adr[v, A_SPR1] >= 0
    now, told = instant(stage, steps, heads, st, w, r)
    dt = par[r, P_DT]
    advanced = told == SYNC_ADVANCED
    x = _pose(pose, r, 0, f64(qpos[w, adr[v, A_QX]]), dt * f64(qvel[w, adr[v, A_DX]]), advanced, shadow)
    y = _pose(pose, r, 1, f64(qpos[w, adr[v, A_QY]]), dt * f64(qvel[w, adr[v, A_DY]]), advanced, shadow)
    yaw = _pose(pose, r, 2, f64(qpos[w, adr[v, A_QYAW]]), dt * f64(qvel[w, adr[v, A_DYAW]]), advanced, shadow)
    pose[r, POSE_VALID] = f64(1.0)
    if shadow != 0:
        qpos[w, adr[v, A_QX]] = wp.float32(x)
        qpos[w, adr[v, A_QY]] = wp.float32(y)
        qpos[w, adr[v, A_QYAW]] = wp.float32(yaw)
    r_s = par[r, P_RS]
    om = f64(qvel[w, adr[v, A_DYAW]])
    vt1 = f64(0.0)
    vt2 = f64(0.0)
    if driven:
        vt1 = r_s * f64(qvel[w, adr[v, A_SPR1]])
        vt2 = r_s * f64(qvel[w, adr[v, A_SPR2]])
    else:
        vt1 = f64(ctrl[w, adr[v, A_ACT1]])
        vt2 = f64(ctrl[w, adr[v, A_ACT2]])
    psi = yaw + par[r, P_YAW0]
    status = evaluate(par, st, dq, diag, r, told, f64(now) * dt, x, y, psi, f64(qvel[w, adr[v, A_DX]]),
                      f64(qvel[w, adr[v, A_DY]]), om, vt1, vt2)
    if stage != STAGE_RK4_MID:
        heads[r] = now
    if stage == STAGE_FIRST:   # the row of the state the step starts from (C: the sensor stage's copy)
        write_row(par, diag, r, rows, slot, f64(now) * dt, x, y, psi, om, r_s)
    if apply == APPLY_NONE:
        return
    fx = diag[r, G_FX]
    fy = diag[r, G_FY]
    mz = diag[r, G_MZ]
    if status == STATUS_DIVERGED or not (wp.isfinite(fx) and wp.isfinite(fy) and wp.isfinite(mz)):
        xfrc[w, adr[v, A_BODY]] = wp.spatial_vector()
        return
    xfrc[w, adr[v, A_BODY]] = wp.spatial_vector(wp.float32(fx), wp.float32(fy), wp.float32(0.0), wp.float32(0.0),
                                                wp.float32(0.0), wp.float32(mz))
    if driven:   # the ground's tractive force reacts on each sprocket as -r_s F_j
        s1 = adr[v, A_SPR1]
        s2 = adr[v, A_SPR2]
        qfrc[w, s1] = qfrc[w, s1] + wp.float32(-r_s * diag[r, G_F1])
        qfrc[w, s2] = qfrc[w, s2] + wp.float32(-r_s * diag[r, G_F2])


@wp.kernel
def end_step(steps: wp.array(dtype=wp.int32), clock: wp.array(dtype=wp.float64), dt: f64,
             adr: wp.array2d(dtype=wp.int32), ptime: Rows, pright: Rows, pleft: Rows,
             plen: wp.array(dtype=wp.int32), ctrl: wp.array2d(dtype=wp.float32), advance: int):
    """After a step (``advance`` 1; 0 at a reset): world w's step count and float64 clock (which
    adds dt per step as MuJoCo's ``d.time`` does in C), and the track actuators' ctrl from each
    vehicle's input profile at the new time (a vehicle without a profile: ctrl untouched)."""
    w = wp.tid()
    if advance != 0:
        steps[w] = steps[w] + 1
        clock[w] = clock[w] + dt
    nveh = adr.shape[0]
    for v in range(nveh):
        r = w * nveh + v
        n = plen[r]
        if n > 0:
            ctrl[w, adr[v, A_ACT1]] = wp.float32(profile_value(ptime, pright, r, n, clock[w]))
            ctrl[w, adr[v, A_ACT2]] = wp.float32(profile_value(ptime, pleft, r, n, clock[w]))


@wp.kernel
def reset_worlds(mask: wp.array(dtype=wp.bool), steps: wp.array(dtype=wp.int32),
                 clock: wp.array(dtype=wp.float64), st: Rows, heads: wp.array(dtype=wp.int32), pose: Rows,
                 nveh: int):
    """Worlds in ``mask`` start again: step 0, the history rebuilt at the next evaluation
    (the steady pre-history of MODEL.md section 5 at the state then), the pose taken from qpos."""
    w = wp.tid()
    if not mask[w]:
        return
    steps[w] = 0
    clock[w] = f64(0.0)
    for v in range(nveh):
        r = w * nveh + v
        st[r, S_VALID] = f64(0.0)
        heads[r] = -2
        pose[r, POSE_VALID] = f64(0.0)


@wp.kernel
def set_commands(cmd: wp.array2d(dtype=wp.float32), mask: wp.array(dtype=wp.bool), v: int,
                 adr: wp.array2d(dtype=wp.int32), ctrl: wp.array2d(dtype=wp.float32)):
    """ctrl of vehicle v's track actuators (right, left) in the worlds of ``mask`` = cmd[w]."""
    w = wp.tid()
    if mask[w]:
        ctrl[w, adr[v, A_ACT1]] = cmd[w, 0]
        ctrl[w, adr[v, A_ACT2]] = cmd[w, 1]
