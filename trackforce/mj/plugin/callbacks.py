"""The engine plugin's callbacks, compiled by numba as C functions (no Python, no GIL).

``compute`` evaluates each vehicle once per force evaluation, in the stage that sees all its
inputs: for kinematic tracks (the track speeds are the ctrl of ``<p>track_right``/``_left``) in
the actuator stage (``mj_fwdActuation``, after ``mjcb_control``, so a speed set there acts at
once, and finite differences of ctrl see the forces change); for a drivetrain (the track speed
is r_s times the sprocket's speed, MODEL.md section 9a; ctrl does not enter) in the passive stage
(``mj_passive``), whose ``qfrc_passive`` takes the sprocket reactions ``-r_s F_j``.

Each evaluation finds the vehicle's parameters in the model it is given (the numeric
``<p>tf_par``, packed by ``params``), checks that they were packed for this model (time step,
gravity, hull mass, sizes), evaluates the vehicle (``physics.step.evaluate_p``) from qpos and
qvel, and writes the world-frame wrench at the CoG (MODEL.md section 9) into the
``xfrc_applied`` row of the vehicle's force body, a child of the hull that nothing else writes
(``xfrc_applied`` is read in ``mj_fwdAcceleration``, after both stages). It keeps the SCENARIO.md
row of the evaluation (``physics.outputs.write_row``) in the state; the sensor stage
(acceleration) copies it, and the Status, into the plugin sensor ``<p>tf_outputs``. The history
lives in the instance's ``plugin_state``, the scratch on the mjData stack. A problem is
reported in the state's ``State.STATUS`` (``layout.Status``) with no force applied: the
callbacks never call ``mju_error`` and never print.

The history commits itself when time has moved on by one step (``physics.history.sync``), so
the four evaluations of an RK4 step, ``mj_forward`` and finite differences are harmless, and
no ``advance`` callback is needed. ``reset`` zeroes the state: the next evaluation rebuilds the
steady pre-history (MODEL.md section 5, Decision 3).
"""

from __future__ import annotations

import math

from numba import cfunc, njit, types

from ...physics import outputs, step
from ...physics.layout import G_F1, G_F2, G_FX, G_FY, G_MZ, G_STATUS, G_VX, G_VY, P_RS, P_YAW0
from ...physics.ptr import address, f64_ptr, i32_ptr
from . import fields, mjplugin
from .fields import DATA, MODEL, OPTION
from .layout import FORMAT, INSTANCE_SUFFIX, PAR_HEADER, PAR_SUFFIX, STATE_HEADER, Config, Par, State, Status
from .raw import int_elem, mj_freeStack, mj_markStack, mj_stackAllocNum, num_elem, pointer_at, size_at, u8_ptr, void_address

fields.require("mjModel", {"nq": "mjtSize", "nv": "mjtSize", "nu": "mjtSize", "nbody": "mjtSize",
                           "nnumeric": "mjtSize", "numeric_adr": "int*", "numeric_size": "int*",
                           "numeric_data": "mjtNum*", "name_numericadr": "int*", "name_pluginadr": "int*",
                           "names": "char*", "plugin_stateadr": "int*", "plugin_statenum": "int*",
                           "plugin_attr": "char*", "plugin_attradr": "int*", "body_subtreemass": "mjtNum*",
                           "body_mass": "mjtNum*", "body_inertia": "mjtNum*",
                           "opt": "mjOption", "nsensor": "mjtSize", "sensor_plugin": "int*",
                           "sensor_adr": "int*", "sensor_dim": "int*"})
fields.require("mjOption", {"timestep": "mjtNum"})
fields.require("mjData", {"time": "mjtNum", "qpos": "mjtNum*", "qvel": "mjtNum*", "ctrl": "mjtNum*",
                          "xfrc_applied": "mjtNum*", "qfrc_passive": "mjtNum*", "plugin_state": "mjtNum*",
                          "sensordata": "mjtNum*",
                          "narena": "mjtSize", "pstack": "size_t", "parena": "size_t"})

_M_NQ, _M_NV, _M_NU, _M_NBODY, _M_NNUMERIC = (MODEL[k] for k in ("nq", "nv", "nu", "nbody", "nnumeric"))
_M_NUMADR, _M_NUMSIZE, _M_NUMDATA = MODEL["numeric_adr"], MODEL["numeric_size"], MODEL["numeric_data"]
_M_NAMES, _M_NAME_NUMERIC, _M_NAME_PLUGIN = MODEL["names"], MODEL["name_numericadr"], MODEL["name_pluginadr"]
_M_STATEADR, _M_STATENUM = MODEL["plugin_stateadr"], MODEL["plugin_statenum"]
_M_ATTR, _M_ATTRADR = MODEL["plugin_attr"], MODEL["plugin_attradr"]
_M_SUBTREEMASS, _M_BODY_MASS, _M_BODY_INERTIA = MODEL["body_subtreemass"], MODEL["body_mass"], MODEL["body_inertia"]
_M_NSENSOR, _M_SENSOR_PLUGIN = MODEL["nsensor"], MODEL["sensor_plugin"]
_M_SENSOR_ADR, _M_SENSOR_DIM = MODEL["sensor_adr"], MODEL["sensor_dim"]
_M_TIMESTEP = MODEL["opt"] + OPTION["timestep"]
_M_GRAVITY = MODEL["opt"] + OPTION["gravity"]
_D_TIME, _D_QPOS, _D_QVEL, _D_CTRL = DATA["time"], DATA["qpos"], DATA["qvel"], DATA["ctrl"]
_D_XFRC, _D_QFRC_PASSIVE, _D_STATE = DATA["xfrc_applied"], DATA["qfrc_passive"], DATA["plugin_state"]
_D_NARENA, _D_PSTACK, _D_PARENA = DATA["narena"], DATA["pstack"], DATA["parena"]
_D_SENSORDATA = DATA["sensordata"]

_SUFFIX = tuple(INSTANCE_SUFFIX.encode())
_PAR = tuple(PAR_SUFFIX.encode())
_STACK_MARGIN = 4096
"""[bytes] room kept free on the mjData stack beyond the scratch (frame mark, red zones, alignment)."""
_EPOCH = 1
"""History tag: the cache lives in plugin_state beside the history, so copies carry both alike."""


@njit(cache=True, inline="always")
def _ends_with(s, n, suffix):
    """Whether the n chars at ``s`` end with ``suffix`` (a tuple of bytes)."""
    k = len(suffix)
    if n < k:
        return False
    for i in range(k):
        if s[n - k + i] != suffix[i]:
            return False
    return True


@njit(cache=True)
def _strlen(s):
    n = 0
    while s[n] != 0:
        n += 1
    return n


@njit(cache=True)
def _is_par_of(m, k, inst, plen):
    """Whether numeric k is named <p>tf_par for the prefix: the plen first chars at ``inst``."""
    nm = u8_ptr(pointer_at(m, _M_NAMES) + int_elem(m, _M_NAME_NUMERIC, k))
    for i in range(plen):
        if nm[i] != inst[i]:
            return False
    for i in range(len(_PAR)):
        if nm[plen + i] != _PAR[i]:
            return False
    return nm[plen + len(_PAR)] == 0


@njit(cache=True)
def find_parameters(m, instance, hint):
    """Id of the numeric <p>tf_par of plugin instance <p>tf_plugin, or -1; ``hint`` is tried first."""
    inst = u8_ptr(pointer_at(m, _M_NAMES) + int_elem(m, _M_NAME_PLUGIN, instance))
    n = _strlen(inst)
    if not _ends_with(inst, n, _SUFFIX):
        return -1
    plen = n - len(_SUFFIX)
    nnum = size_at(m, _M_NNUMERIC)
    if 0 <= hint < nnum and _is_par_of(m, hint, inst, plen):
        return hint
    for k in range(nnum):
        if _is_par_of(m, k, inst, plen):
            return k
    return -1


@njit(cache=True)
def parameters_fit(m, p, size):
    """Whether the tf_par block at ``p`` (``size`` doubles) was packed for model ``m`` (its
    ``Par`` signature: time step, gravity, the hull's masses and inertia, the model's sizes)."""
    if size <= PAR_HEADER or p[Par.FORMAT] != FORMAT:
        return False
    g = f64_ptr(m + _M_GRAVITY)
    hull = int(p[Par.HULL])
    nbody = size_at(m, _M_NBODY)
    return (p[Par.TIMESTEP] == f64_ptr(m + _M_TIMESTEP)[0] and p[Par.GX] == g[0] and p[Par.GY] == g[1]
            and p[Par.GZ] == g[2] and p[Par.NQ] == size_at(m, _M_NQ) and p[Par.NV] == size_at(m, _M_NV)
            and p[Par.NU] == size_at(m, _M_NU) and p[Par.NBODY] == nbody and 0 <= hull < nbody
            and p[Par.SUBTREEMASS] == num_elem(m, _M_SUBTREEMASS, hull)
            and p[Par.HULL_MASS] == num_elem(m, _M_BODY_MASS, hull)
            and p[Par.HULL_IZ] == num_elem(m, _M_BODY_INERTIA, 3 * hull + 2))


@njit(cache=True)
def _clear_force(d, p):
    xfrc = f64_ptr(pointer_at(d, _D_XFRC) + 48 * int(p[Par.BODY]))
    for k in range(6):
        xfrc[k] = 0.0


@njit(cache=True)
def _stack_room(d):
    """Free bytes on the mjData stack (between the arena's and the stack's used parts)."""
    return size_at(d, _D_NARENA) - size_at(d, _D_PSTACK) - size_at(d, _D_PARENA)   # size_t: 64 bits


@njit(cache=True)
def _evaluate(m, d, p, st, par):
    """Evaluate the vehicle described by tf_par ``p`` into its force body; returns a Status."""
    ndiag = int(p[Par.DIAG_NUM])
    if _stack_room(d) < 8 * ndiag + _STACK_MARGIN:
        return Status.NO_STACK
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
        _clear_force(d, p)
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
    """The force-stage work of one instance (see the module docstring): nothing unless
    ``capability`` is the vehicle's stage (ACTUATOR for kinematic tracks, PASSIVE for a drivetrain)."""
    st = f64_ptr(pointer_at(d, _D_STATE) + 8 * int_elem(m, _M_STATEADR, instance))
    nstate = int_elem(m, _M_STATENUM, instance)
    if nstate < STATE_HEADER:
        return
    k = find_parameters(m, instance, int(st[State.NUMERIC]))
    if k < 0:
        st[State.STATUS] = Status.NO_PARAMETERS
        return
    st[State.NUMERIC] = k
    p = f64_ptr(pointer_at(m, _M_NUMDATA) + 8 * int_elem(m, _M_NUMADR, k))
    size = int_elem(m, _M_NUMSIZE, k)
    packed = size > PAR_HEADER and p[Par.FORMAT] == FORMAT
    if packed:
        stage = mjplugin.PLUGIN_PASSIVE if p[Par.SPROCKET_RIGHT] >= 0 else mjplugin.PLUGIN_ACTUATOR
        if capability != stage:
            return                          # the vehicle's other force stage does the checks
    if not parameters_fit(m, p, size):
        st[State.STATUS] = Status.STALE_PARAMETERS
        if packed and p[Par.NBODY] == size_at(m, _M_NBODY):
            _clear_force(d, p)              # the same bodies: the force body's row, no one else's
        return
    if nstate < p[Par.STATE_NUM]:
        st[State.STATUS] = Status.STATE_TOO_SMALL
        _clear_force(d, p)
        return
    st[State.STATUS] = _evaluate(m, d, p, st, f64_ptr(address(p) + 8 * PAR_HEADER))


@njit(cache=True)
def report_instance(m, d, instance):
    """The sensor-stage work: the last evaluation's row and the Status into each sensor of the
    instance (as many values as the sensor has)."""
    st = f64_ptr(pointer_at(d, _D_STATE) + 8 * int_elem(m, _M_STATEADR, instance))
    nstate = int_elem(m, _M_STATENUM, instance)
    sensordata = f64_ptr(pointer_at(d, _D_SENSORDATA))
    for k in range(size_at(m, _M_NSENSOR)):
        if int_elem(m, _M_SENSOR_PLUGIN, k) != instance:
            continue
        out = f64_ptr(address(sensordata) + 8 * int_elem(m, _M_SENSOR_ADR, k))
        dim = int_elem(m, _M_SENSOR_DIM, k)
        nrow = min(dim - 1, nstate - STATE_HEADER)
        for i in range(nrow):
            out[i] = st[STATE_HEADER + i]
        for i in range(max(nrow, 0), dim - 1):
            out[i] = 0.0
        if dim > 0 and nstate > State.STATUS:
            out[dim - 1] = st[State.STATUS]


@cfunc(types.void(types.voidptr, types.voidptr, types.int32, types.int32), cache=True, error_model="numpy")
def compute(m, d, instance, capability):
    if capability == mjplugin.PLUGIN_SENSOR:
        report_instance(void_address(m), void_address(d), instance)
    else:
        compute_instance(void_address(m), void_address(d), instance, capability)


@cfunc(types.void(types.voidptr, types.voidptr, types.voidptr, types.int32), cache=True, error_model="numpy")
def reset(m, plugin_state, plugin_data, instance):
    """Zero the instance's state: status NOT_EVALUATED, the history to be rebuilt."""
    st = f64_ptr(void_address(plugin_state))
    for k in range(int_elem(void_address(m), _M_STATENUM, instance)):
        st[k] = 0.0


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


@njit(cache=True)
def parameters_fit_numeric(m, instance):
    """Whether the instance's <p>tf_par exists and was packed for model ``m`` (from Python: init)."""
    k = find_parameters(m, instance, -1)
    if k < 0:
        return False
    p = f64_ptr(pointer_at(m, _M_NUMDATA) + 8 * int_elem(m, _M_NUMADR, k))
    return parameters_fit(m, p, int_elem(m, _M_NUMSIZE, k))
