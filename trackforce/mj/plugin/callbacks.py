"""The engine plugin's callbacks, compiled by numba as C functions (no Python, no GIL).

``compute`` evaluates each vehicle once per force evaluation, in the stage that sees all its
inputs: for kinematic tracks (the track speeds are the ctrl of ``<p>track_right``/``_left``) in
the actuator stage (``mj_fwdActuation``, after ``mjcb_control``, so a speed set there acts at
once, and finite differences of ctrl see the forces change); for a drivetrain (the track speed
is r_s times the sprocket's speed, MODEL.md section 9a; ctrl does not enter) in the passive stage
(``mj_passive``), whose ``qfrc_passive`` takes the sprocket reactions ``-r_s F_j``.

Each evaluation finds the vehicle's parameters in the model it is given (the numeric
``<p>tf_par``, packed by ``params``), checks that they were packed for this model as it is now
(time step, gravity, integrator, sizes, and every other value the packing read: the watch
list of ``layout.WATCHED``, so an edit of the terrain, a mass or the geometry is seen at the
next step), evaluates the vehicle (``physics.step.evaluate_p``) from qpos and
qvel, and writes the world-frame wrench at the CoG (MODEL.md section 9) into the
``xfrc_applied`` row of the vehicle's force body, a child of the hull that nothing else writes
(``xfrc_applied`` is read in ``mj_fwdAcceleration``, after both stages). It keeps the SCENARIO.md
row of the evaluation (``physics.outputs.write_row``) in the state; the sensor stage
(acceleration) copies it, and the Status, into the plugin sensor ``<p>tf_outputs``. The history
lives in the instance's ``plugin_state``, the scratch on the mjData stack. A problem is
reported in the state's ``State.STATUS`` (``layout.Status``), the sensor and the row's
``status`` column alike, with no force applied; a refusal (``layout.REFUSALS``: the model keeps
the vehicle from any force) is also one line in MuJoCo's own log (``mju_warning``, once per
model). The callbacks never call ``mju_error``.

The history commits itself when time has moved on by one step (``physics.history.sync``), so
the four evaluations of an RK4 step, ``mj_forward`` and finite differences are harmless, and
no ``advance`` callback is needed. ``reset`` zeroes the state: the next evaluation rebuilds the
steady pre-history (MODEL.md section 5, Decision 3).
"""

from __future__ import annotations

import math

from numba import cfunc, njit, types

from ...physics import outputs, step
from ...physics.layout import G_F1, G_F2, G_FX, G_FY, G_MZ, G_STATUS, G_VX, G_VY, P_RS, P_YAW0, S_VALID
from ...physics.ptr import address, f64_ptr, i32_ptr
from . import fields, mjplugin
from .checks import block_of, clear_force, parameters_fit, refuse, stage_of, stage_skipped
from .fields import DATA, MODEL
from .layout import FORMAT, PAR_HEADER, STATE_HEADER, Config, Par, State, Status
from .raw import int_elem, mj_freeStack, mj_markStack, mj_stackAllocNum, pointer_at, size_at, u8_ptr, void_address

fields.require("mjModel", {"plugin_stateadr": "int*", "plugin_statenum": "int*", "plugin_attr": "char*",
                           "plugin_attradr": "int*", "nsensor": "mjtSize", "sensor_plugin": "int*",
                           "sensor_adr": "int*", "sensor_dim": "int*"})
fields.require("mjData", {"time": "mjtNum", "qpos": "mjtNum*", "qvel": "mjtNum*", "ctrl": "mjtNum*",
                          "xfrc_applied": "mjtNum*", "qfrc_passive": "mjtNum*", "plugin_state": "mjtNum*",
                          "sensordata": "mjtNum*",
                          "narena": "mjtSize", "pstack": "size_t", "parena": "size_t"})

_M_STATEADR, _M_STATENUM = MODEL["plugin_stateadr"], MODEL["plugin_statenum"]
_M_ATTR, _M_ATTRADR = MODEL["plugin_attr"], MODEL["plugin_attradr"]
_M_NSENSOR, _M_SENSOR_PLUGIN = MODEL["nsensor"], MODEL["sensor_plugin"]
_M_SENSOR_ADR, _M_SENSOR_DIM = MODEL["sensor_adr"], MODEL["sensor_dim"]
_D_TIME, _D_QPOS, _D_QVEL, _D_CTRL = DATA["time"], DATA["qpos"], DATA["qvel"], DATA["ctrl"]
_D_XFRC, _D_QFRC_PASSIVE, _D_STATE = DATA["xfrc_applied"], DATA["qfrc_passive"], DATA["plugin_state"]
_D_NARENA, _D_PSTACK, _D_PARENA = DATA["narena"], DATA["pstack"], DATA["parena"]
_D_SENSORDATA = DATA["sensordata"]

_T_COLUMN = outputs.BASE_COLUMNS.index("t")
_STACK_MARGIN = 4096
"""[bytes] room kept free on the mjData stack beyond the scratch (frame mark, red zones, alignment)."""
_EPOCH = 1
"""History tag: the cache lives in plugin_state beside the history, so copies carry both alike."""


@njit(cache=True)
def _stack_room(d):
    """Free bytes on the mjData stack (between the arena's and the stack's used parts)."""
    return size_at(d, _D_NARENA) - size_at(d, _D_PSTACK) - size_at(d, _D_PARENA)   # size_t: 64 bits


@njit(cache=True)
def _evaluate(m, d, p, st, par):
    """Evaluate the vehicle described by tf_par ``p`` into its force body; returns a Status."""
    ndiag = int(p[Par.DIAG_NUM])
    if _stack_room(d) < 8 * ndiag + _STACK_MARGIN:
        return Status.NOSTACK
    qpos = f64_ptr(pointer_at(d, _D_QPOS))
    qvel = f64_ptr(pointer_at(d, _D_QVEL))
    r_s = par[P_RS]
    spr1 = int(p[Par.SPROCKET_RIGHT])
    spr2 = int(p[Par.SPROCKET_LEFT])
    if spr1 >= 0:
        # Drivetrain (MODEL.md section 9a): the track speed is r_s times the sprocket's speed.
        vt1 = r_s * qvel[spr1]
        vt2 = r_s * qvel[spr2]
    else:
        ctrl = f64_ptr(pointer_at(d, _D_CTRL))
        vt1 = ctrl[int(p[Par.ACT_RIGHT])]
        vt2 = ctrl[int(p[Par.ACT_LEFT])]
    row = f64_ptr(address(st) + 8 * STATE_HEADER)
    hist = f64_ptr(address(row) + 8 * int(p[Par.ROW_NUM]))
    cache = i32_ptr(address(hist) + 8 * int(p[Par.HISTORY_NUM]))
    t = f64_ptr(d + _D_TIME)[0]
    x, y, psi = qpos[int(p[Par.QX])], qpos[int(p[Par.QY])], qpos[int(p[Par.QYAW])] + par[P_YAW0]
    om = qvel[int(p[Par.DYAW])]
    mj_markStack(d)
    diag = f64_ptr(mj_stackAllocNum(d, ndiag))
    step.evaluate_p(par, hist, cache, diag, t, x, y, psi, qvel[int(p[Par.DX])], qvel[int(p[Par.DY])], om,
                    vt1, vt2, _EPOCH)
    if p[Par.SENSED] != 0.0:
        outputs.write_row(par, diag, row, t, x, y, psi, diag[G_VX], diag[G_VY], om, r_s)
    kernel = diag[G_STATUS]
    fx, fy, mz, f1, f2 = diag[G_FX], diag[G_FY], diag[G_MZ], diag[G_F1], diag[G_F2]
    mj_freeStack(d)
    if kernel == step.STATUS_DIVERGED or not (math.isfinite(fx) and math.isfinite(fy) and math.isfinite(mz)):
        clear_force(d, p)
        return Status.DIVERGED
    xfrc = f64_ptr(pointer_at(d, _D_XFRC) + 48 * int(p[Par.BODY]))
    xfrc[0] = fx
    xfrc[1] = fy
    xfrc[2] = 0.0
    xfrc[3] = 0.0
    xfrc[4] = 0.0
    xfrc[5] = mz
    if spr1 >= 0:
        # The ground's tractive force reacts on each sprocket as the torque -r_s F_j.
        qfrc = f64_ptr(pointer_at(d, _D_QFRC_PASSIVE))
        qfrc[spr1] += -r_s * f1
        qfrc[spr2] += -r_s * f2
    return Status.ROLLOVER if kernel == step.STATUS_ROLLOVER else Status.OK


@njit(cache=True)
def compute_instance(m, d, instance, capability):
    """The force-stage work of one instance (see the module docstring): the checks in either
    force stage, the evaluation in the vehicle's own (ACTUATOR for kinematic tracks, PASSIVE for
    a drivetrain). Every refusal is a ``layout.REFUSALS`` status with no force applied."""
    st = f64_ptr(pointer_at(d, _D_STATE) + 8 * int_elem(m, _M_STATEADR, instance))
    nstate = int_elem(m, _M_STATENUM, instance)
    if nstate < STATE_HEADER:
        return
    adr, size = block_of(m, st, instance)
    p = f64_ptr(adr)
    if adr == 0 or size <= PAR_HEADER or p[Par.FORMAT] != FORMAT:
        refuse(m, d, instance, st, f64_ptr(0), Status.UNPACKED)
        return
    stage = stage_of(p)
    if stage_skipped(m, stage):
        refuse(m, d, instance, st, p, Status.SKIPPED)
        return
    if capability != stage:
        return                              # the vehicle's own force stage does the rest
    if not parameters_fit(m, p, size):
        refuse(m, d, instance, st, p, Status.STALE)
    elif p[Par.REFUSED] != 0.0:
        refuse(m, d, instance, st, p, int(p[Par.REFUSED]))
    elif nstate < p[Par.STATE_NUM]:
        refuse(m, d, instance, st, p, Status.UNDERSIZED)
    else:
        if st[State.LAYOUT] != p[Par.HISTORY_NUM]:
            # Packed anew with another history layout (refresh after a time step change): the
            # history restarts, as after a reset.
            f64_ptr(address(st) + 8 * (STATE_HEADER + int(p[Par.ROW_NUM])))[S_VALID] = 0.0
            st[State.LAYOUT] = p[Par.HISTORY_NUM]
        code = _evaluate(m, d, p, st, f64_ptr(address(p) + 8 * PAR_HEADER))
        st[State.FORCED] = p[Par.BODY] + 1.0
        if code == Status.NOSTACK:
            refuse(m, d, instance, st, p, code)
        else:
            st[State.STATUS] = code


@njit(cache=True)
def report_instance(m, d, instance):
    """The sensor-stage work: the last evaluation's row and the status into each sensor of the
    instance (as many values as the sensor has): the status also in the row's ``status`` column,
    and, when nothing was evaluated (a refusal, PENDING), NaN for every column but ``t``. A
    model whose flags skip both force stages is refused here."""
    st = f64_ptr(pointer_at(d, _D_STATE) + 8 * int_elem(m, _M_STATEADR, instance))
    nstate = int_elem(m, _M_STATENUM, instance)
    if nstate <= State.STATUS:
        return
    if stage_skipped(m, mjplugin.PLUGIN_ACTUATOR) and stage_skipped(m, mjplugin.PLUGIN_PASSIVE):
        adr, size = block_of(m, st, instance)
        fit = adr != 0 and size > PAR_HEADER and f64_ptr(adr)[Par.FORMAT] == FORMAT
        refuse(m, d, instance, st, f64_ptr(adr if fit else 0), Status.SKIPPED)
    code = st[State.STATUS]
    evaluated = code == Status.OK or code == Status.ROLLOVER or code == Status.DIVERGED
    sensordata = f64_ptr(pointer_at(d, _D_SENSORDATA))
    for k in range(size_at(m, _M_NSENSOR)):
        if int_elem(m, _M_SENSOR_PLUGIN, k) != instance:
            continue
        out = f64_ptr(address(sensordata) + 8 * int_elem(m, _M_SENSOR_ADR, k))
        dim = int_elem(m, _M_SENSOR_DIM, k)
        nrow = min(dim - 1, nstate - STATE_HEADER)
        for i in range(nrow):
            out[i] = st[STATE_HEADER + i] if evaluated else math.nan
        for i in range(max(nrow, 0), dim - 1):
            out[i] = 0.0 if evaluated else math.nan
        if dim > 1:
            if not evaluated:
                out[_T_COLUMN] = f64_ptr(d + _D_TIME)[0]
            out[dim - 2] = code             # the row's status column (its last)
        if dim > 0:
            out[dim - 1] = code


@cfunc(types.void(types.voidptr, types.voidptr, types.int32, types.int32), cache=True, error_model="numpy")
def compute(m, d, instance, capability):
    if capability == mjplugin.PLUGIN_SENSOR:
        report_instance(void_address(m), void_address(d), instance)
    else:
        compute_instance(void_address(m), void_address(d), instance, capability)


@cfunc(types.void(types.voidptr, types.voidptr, types.voidptr, types.int32), cache=True, error_model="numpy")
def reset(m, plugin_state, plugin_data, instance):
    """Zero the instance's state (the history to be rebuilt), status PENDING."""
    st = f64_ptr(void_address(plugin_state))
    nstate = int_elem(void_address(m), _M_STATENUM, instance)
    for k in range(nstate):
        st[k] = 0.0
    if nstate > State.STATUS:
        st[State.STATUS] = Status.PENDING


@njit(cache=True)
def config_int(m, instance, which):
    """Config attribute number ``which`` of the instance as a non-negative integer, -1 if it is not one."""
    s = u8_ptr(pointer_at(m, _M_ATTR) + int_elem(m, _M_ATTRADR, instance))
    i = 0
    for _ in range(which):                     # attributes: null-terminated strings, in Config order
        while s[i] != 0:
            i += 1
        i += 1
    value = 0
    n = 0
    while s[i + n] != 0:
        c = s[i + n]
        if c < 48 or c > 57 or n > 9:
            return -1
        value = 10 * value + (c - 48)
        n += 1
    return value if n > 0 else -1


@cfunc(types.int32(types.voidptr, types.int32, types.int32), cache=True, error_model="numpy")
def nsensordata(m, instance, sensor_id):
    """The sensor's dimension: the ``noutput`` config attribute that ``attach`` writes (0 if absent)."""
    n = config_int(void_address(m), instance, Config.noutput)
    return n if n > 0 else 0


@cfunc(types.int32(types.voidptr, types.int32), cache=True, error_model="numpy")
def nstate(m, instance):
    """plugin_state doubles: the ``nstate`` config attribute that ``attach`` writes (0 if absent)."""
    n = config_int(void_address(m), instance, Config.nstate)
    return n if n > 0 else 0


