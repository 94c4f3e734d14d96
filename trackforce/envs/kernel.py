"""The compiled step of many environments at once: ``advance`` (numba, threads, no GIL).

Each environment is one vehicle in its own ``MjData`` (and its own ``MjModel``: its terrain and
ground are its own). ``advance`` runs, compiled and without the GIL, for every active
environment: the actuators' ctrl set once, ``frame_skip`` calls of MuJoCo's own ``mj_step``
(the engine plugin computes the track forces inside it), each step's plugin row copied out of
``sensordata``; then what the task needs of the final state (``FEATURES``) and of the rows (the
slip energy, the first stop). One call steps all the vehicles it is given (``batch`` gives each
of its threads a share of them: the call releases the GIL); no Python runs per physics step.
``summarise`` reports the same of rows recorded elsewhere (the Warp backend, ``warp_batch``),
and ``state_features`` the final state's features of host arrays as well as of pointers.

``mj_step`` is MuJoCo's C function resolved by name in the ``libmujoco`` the ``mujoco`` package
ships (``mj.plugin.raw`` makes it visible to LLVM), so numba's cache holds no process address.
An environment's arithmetic depends on its own data alone, in a fixed order: a batch of N steps
each environment bit for bit as a batch of one does, on any number of threads, and as
``mujoco.mj_step(m, d, nstep)`` does (tests/test_envs.py, tests/test_envs_vector.py).
"""

from __future__ import annotations

import math

from numba import njit, types

from ..mj.plugin import raw
from ..mj.plugin.layout import Status
from ..physics.named import Fields
from ..physics.ptr import f64_ptr, i32_ptr

_LIBMUJOCO = raw.library      # importing raw made libmujoco's symbols visible to LLVM
mj_step = types.ExternalFunction("mj_step", types.void(types.intp, types.intp))
"""``void mj_step(const mjModel*, mjData*)``, pointers as 64-bit integers."""

_f = Fields()
F_X = _f.add()        # CoG x [m], world
F_Y = _f.add()        # CoG y [m]
F_Z = _f.add()        # CoG z [m] (planar: 0)
F_COS = _f.add()      # cos and sin of the heading: the hull's x axis projected on the ground
F_SIN = _f.add()
F_YAW = _f.add()      # heading [rad], atan2(sin, cos)
F_ROLL = _f.add()     # roll and pitch [rad] (ZYX Euler angles of the hull; planar: 0)
F_PITCH = _f.add()
F_VX = _f.add()       # hull-frame velocity [m/s]: forward, left
F_VY = _f.add()
F_VZ = _f.add()       # world vertical velocity [m/s]
F_OMEGA = _f.add()    # yaw rate [rad/s] about the hull's z axis
F_VT_RIGHT = _f.add()  # track speeds [m/s]: the command (kinematic) or r_s times the sprocket's speed
F_VT_LEFT = _f.add()
FEATURES = _f.size
"""What ``advance`` reports of each final state, in this order (F_* indices)."""

_i = Fields()
I_QPOS = _i.add()     # planar: qpos of slide_x (then slide_y, yaw); 3-D: qpos of the free joint
I_QVEL = _i.add()     # planar: dof of slide_x (then slide_y, yaw); 3-D: dof of the free joint
I_SPROCKET_R = _i.add()  # dof of the right and left sprocket joints, -1: kinematic tracks
I_SPROCKET_L = _i.add()
I_ACT_R = _i.add()    # actuator ids of track_right, track_left
I_ACT_L = _i.add()
I_VX = _i.add()       # row columns: vx, vy, omega, vt_right, vt_left, status, the plugin's status
I_VY = _i.add()
I_OMEGA = _i.add()
I_VT_R = _i.add()
I_VT_L = _i.add()
I_STATUS = _i.add()
I_PLUGIN = _i.add()
I_QX = _i.add()       # first column of qx_right_1 ... qx_left_n, then of qy_* (n shoes in all)
I_QY = _i.add()
I_NSHOE = _i.add()
I_BODY3D = _i.add()   # 1: the 3-D hull's free joint
INDEX_SIZE = _i.size
"""The integer layout ``advance`` reads (I_* indices), built once per world (``batch``)."""

_r = Fields()
R_X0 = _r.add()       # ground (X, Y) of the CoG and its yaw at qpos = 0 (planar)
R_Y0 = _r.add()
R_YAW0 = _r.add()
R_DT = _r.add()       # the time step [s]
R_SPROCKET = _r.add()  # r_s [m]
REAL_SIZE = _r.size
"""The float layout ``advance`` reads beside the shoes' positions (R_* indices)."""

NO_STOP, STOP_ROLLOVER, STOP_DIVERGED = 0, 1, 2
"""``stop`` of an environment: none, the kernel's rollover status, or the state or the forces
diverged (the kernel's status 2, the plugin's DIVERGED, or a MuJoCo warning); negative: the
plugin applied no force (-1 - its Status: parameters that do not fit, a disabled stage)."""


@njit(cache=True, nogil=True)
def state_features(qpos, qvel, ctrl, index, real, out):
    """The task's view of one final state (``FEATURES``) from its qpos, qvel and ctrl (pointers
    or arrays)."""
    q, v = index[I_QPOS], index[I_QVEL]
    if index[I_BODY3D]:
        w, a, b, c = qpos[q + 3], qpos[q + 4], qpos[q + 5], qpos[q + 6]
        r00 = 1.0 - 2.0 * (b * b + c * c)
        r10 = 2.0 * (a * b + w * c)
        r20 = 2.0 * (a * c - w * b)
        r01 = 2.0 * (a * b - w * c)
        r11 = 1.0 - 2.0 * (a * a + c * c)
        r21 = 2.0 * (b * c + w * a)
        r22 = 1.0 - 2.0 * (a * a + b * b)
        h = math.sqrt(r00 * r00 + r10 * r10)
        cs, sn = (r00 / h, r10 / h) if h > 0.0 else (1.0, 0.0)
        out[F_X], out[F_Y], out[F_Z] = qpos[q], qpos[q + 1], qpos[q + 2]
        out[F_ROLL] = math.atan2(r21, r22)
        out[F_PITCH] = math.asin(min(1.0, max(-1.0, -r20)))
        vx, vy, vz = qvel[v], qvel[v + 1], qvel[v + 2]          # world frame, at the hull's origin
        out[F_VX] = r00 * vx + r10 * vy + r20 * vz
        out[F_VY] = r01 * vx + r11 * vy + r21 * vz
        out[F_VZ] = vz
        out[F_OMEGA] = qvel[v + 5]                               # body frame
    else:
        yaw = qpos[q + 2] + real[R_YAW0]
        cs, sn = math.cos(yaw), math.sin(yaw)
        out[F_X], out[F_Y], out[F_Z] = qpos[q] + real[R_X0], qpos[q + 1] + real[R_Y0], 0.0
        out[F_ROLL] = 0.0
        out[F_PITCH] = 0.0
        out[F_VX] = cs * qvel[v] + sn * qvel[v + 1]
        out[F_VY] = -sn * qvel[v] + cs * qvel[v + 1]
        out[F_VZ] = 0.0
        out[F_OMEGA] = qvel[v + 2]
    out[F_COS], out[F_SIN] = cs, sn
    out[F_YAW] = math.atan2(sn, cs)
    if index[I_SPROCKET_R] >= 0:
        out[F_VT_RIGHT] = real[R_SPROCKET] * qvel[index[I_SPROCKET_R]]
        out[F_VT_LEFT] = real[R_SPROCKET] * qvel[index[I_SPROCKET_L]]
    else:
        out[F_VT_RIGHT] = ctrl[index[I_ACT_R]]
        out[F_VT_LEFT] = ctrl[index[I_ACT_L]]


@njit(cache=True, nogil=True)
def _slip_power(row, index, shoe_x, shoe_y):
    """[W] the power the shoes dissipate slipping: sum over shoes of -(q . v_slip), q the shoe's
    ground force (qx, qy, hull frame) and v_slip its ground velocity, (vx - omega y - v_t,
    vy + omega x) at the shoe centre (x, y) of a track moving at v_t."""
    vx, vy, om = row[index[I_VX]], row[index[I_VY]], row[index[I_OMEGA]]
    n = index[I_NSHOE]
    half = n // 2
    p = 0.0
    for k in range(n):
        vt = row[index[I_VT_R]] if k < half else row[index[I_VT_L]]
        sx = vx - om * shoe_y[k] - vt
        sy = vy + om * shoe_x[k]
        p -= row[index[I_QX] + k] * sx + row[index[I_QY] + k] * sy
    return p


@njit(cache=True, nogil=True)
def _stop_code(row, index, warned):
    """The stop (NO_STOP, STOP_ROLLOVER, STOP_DIVERGED or negative: no force) a step's row calls
    for; ``warned``: MuJoCo raised a warning in the step."""
    plugin = row[index[I_PLUGIN]]
    if row[index[I_STATUS]] == 2.0 or plugin == Status.DIVERGED or warned:
        return STOP_DIVERGED
    if row[index[I_STATUS]] == 1.0 or plugin == Status.ROLLOVER:
        return STOP_ROLLOVER
    if plugin != Status.OK and plugin != Status.UNEVEN:     # UNEVEN: forces applied
        return -1 - int(plugin)          # the plugin served no force (negative): the caller says why
    return NO_STOP


@njit(cache=True, nogil=True)
def summarise(rows, index, shoe_x, shoe_y, dt, nrows, slip_energy, stop):
    """What ``advance`` reports of its rows, from rows recorded elsewhere (the Warp backend):
    rows (N, nstep, ncol) every step's row; fills nrows (the steps up to and including the first
    stop, as ``advance`` stops there), slip_energy (N,) [J] over those steps, stop (N,)."""
    for i in range(rows.shape[0]):
        energy = 0.0
        code = NO_STOP
        ran = 0
        for t in range(rows.shape[1]):
            ran += 1
            energy += _slip_power(rows[i, t], index, shoe_x, shoe_y) * dt
            code = _stop_code(rows[i, t], index, False)
            if code != NO_STOP:
                break
        nrows[i] = ran
        slip_energy[i] = energy
        stop[i] = code


@njit(cache=True, nogil=True)
def advance(models, datas, ctrl_adr, sens_adr, qpos_adr, qvel_adr, warn_adr, nwarn, active, ctrl, nstep,
            row_adr, index, real, shoe_x, shoe_y, rows, nrows, features, slip_energy, stop):
    """Step every active environment ``nstep`` times.

    Args (N environments, int64 address arrays of length N): models, datas (``mjModel*``,
      ``mjData*``), ctrl_adr, sens_adr, qpos_adr, qvel_adr (their ``ctrl``, ``sensordata``,
      ``qpos``, ``qvel`` arrays), warn_adr (``mjData.warning``: nwarn ``mjWarningStat`` of two
      int32, the count second); active (N,) bool; ctrl (N, 2) the track actuators' ctrl; row_adr:
      the plugin row's first value in ``sensordata``; index, real: the layouts I_*, R_*; shoe_x,
      shoe_y: the shoes' centres in the hull frame [m] (right then left).
    Outputs: rows (N, nstep, ncol) each step's plugin row (that of the state before the step),
      nrows (N,) how many steps ran (fewer after a stop), features (N, FEATURES) of the final
      state, slip_energy (N,) [J], stop (N,) NO_STOP, STOP_ROLLOVER or STOP_DIVERGED. An inactive
      environment is left untouched (its outputs too).
    """
    ncol = rows.shape[2]
    dt = real[R_DT]
    for i in range(models.shape[0]):
        if not active[i]:
            continue
        c = f64_ptr(ctrl_adr[i])
        c[index[I_ACT_R]] = ctrl[i, 0]
        c[index[I_ACT_L]] = ctrl[i, 1]
        w = i32_ptr(warn_adr[i])
        warned = 0
        for k in range(nwarn):
            warned += w[2 * k + 1]
        s = f64_ptr(sens_adr[i])
        energy = 0.0
        code = NO_STOP
        ran = 0
        for t in range(nstep):
            mj_step(models[i], datas[i])
            ran += 1
            for j in range(ncol):
                rows[i, t, j] = s[row_adr + j]
            energy += _slip_power(rows[i, t], index, shoe_x, shoe_y) * dt
            after = 0
            for k in range(nwarn):
                after += w[2 * k + 1]
            code = _stop_code(rows[i, t], index, after != warned)
            if code != NO_STOP:
                break
        nrows[i] = ran
        slip_energy[i] = energy
        stop[i] = code
        state_features(f64_ptr(qpos_adr[i]), f64_ptr(qvel_adr[i]), c, index, real, features[i])

