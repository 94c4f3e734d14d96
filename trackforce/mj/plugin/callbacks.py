"""The engine plugin's callbacks, compiled by numba as C functions (no Python, no GIL).

``compute`` evaluates each vehicle once per force evaluation through the force stage
(``force.force_stage``), in the stage that sees all its inputs: for kinematic tracks (the track
speeds are the ctrl of ``<p>track_right``/``_left``) in the actuator stage (``mj_fwdActuation``,
after ``mjcb_control``, so a speed set there acts at once, and finite differences of ctrl see
the forces change); for a drivetrain (the track speed is r_s times the sprocket's speed, MODEL.md
section 9a; ctrl does not enter) in the passive stage (``mj_passive``), whose ``qfrc_passive``
takes the sprocket reactions ``-r_s F_j``. ``xfrc_applied``, where the wrench goes, is read in
``mj_fwdAcceleration``, after both stages.

Each evaluation finds the vehicle's parameters in the model it is given (the numeric
``<p>tf_par``, packed by ``params``) and checks that they were packed for this model (time step,
gravity, hull mass, sizes: ``parameters_fit``). The sensor stage (acceleration) copies the row the
force stage kept in the state, and the Status, into the plugin sensor ``<p>tf_outputs``. The
history lives in the instance's ``plugin_state``, the scratch on the mjData stack. A problem is
reported in the state's ``ST_STATUS`` (``layout.Status``) with no force applied: the callbacks
never call ``mju_error`` and never print.

The history commits itself when time has moved on by one step (``physics.history.sync``), so
the four evaluations of an RK4 step, ``mj_forward`` and finite differences are harmless, and
no ``advance`` callback is needed. ``reset`` zeroes the state: the next evaluation rebuilds the
steady pre-history (MODEL.md section 5, Decision 3).
"""

from __future__ import annotations

from numba import cfunc, njit, types

from ...physics.ptr import address, f64_ptr
from . import fields, mjplugin
from .fields import DATA, MODEL, OPTION
from .contacts import read_contacts
from .force import clear_force, force_stage
from .layout import (CONFIG_NOUTPUT, CONFIG_NSTATE, FORMAT, INSTANCE_SUFFIX, PAR_GRAVITY, PAR_FORMAT,
                     PAR_HEADER, PAR_HULL, PAR_HULL_IZ, PAR_HULL_MASS, PAR_NBODY, PAR_NQ, PAR_NU, PAR_NV,
                     PAR_ROW_ADR, PAR_ROW_NUM, PAR_SPROCKET, PAR_STATE_NUM, PAR_SUBTREEMASS, PAR_SUFFIX,
                     PAR_TIMESTEP, ST_HEADER, ST_NUMERIC, ST_STATUS, Status, PAR_CONTACT_NUM)
from .raw import int_elem, num_elem, pointer_at, size_at, u8_ptr, void_address

fields.require("mjModel", {"nq": "mjtSize", "nv": "mjtSize", "nu": "mjtSize", "nbody": "mjtSize",
                           "nnumeric": "mjtSize", "numeric_adr": "int*", "numeric_size": "int*",
                           "numeric_data": "mjtNum*", "name_numericadr": "int*", "name_pluginadr": "int*",
                           "names": "char*", "plugin_stateadr": "int*", "plugin_statenum": "int*",
                           "plugin_attr": "char*", "plugin_attradr": "int*", "body_subtreemass": "mjtNum*",
                           "body_mass": "mjtNum*", "body_inertia": "mjtNum*",
                           "opt": "mjOption", "nsensor": "mjtSize", "sensor_plugin": "int*",
                           "sensor_adr": "int*", "sensor_dim": "int*"})
fields.require("mjOption", {"timestep": "mjtNum"})
fields.require("mjData", {"plugin_state": "mjtNum*", "sensordata": "mjtNum*"})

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
_D_STATE, _D_SENSORDATA = DATA["plugin_state"], DATA["sensordata"]

_SUFFIX = tuple(INSTANCE_SUFFIX.encode())
_PAR = tuple(PAR_SUFFIX.encode())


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
    signature: time step, gravity, the hull's masses and inertia, the model's sizes)."""
    if size <= PAR_HEADER or p[PAR_FORMAT] != FORMAT:
        return False
    g = f64_ptr(m + _M_GRAVITY)
    hull = int(p[PAR_HULL])
    nbody = size_at(m, _M_NBODY)
    return (p[PAR_TIMESTEP] == f64_ptr(m + _M_TIMESTEP)[0] and p[PAR_GRAVITY] == g[0]
            and p[PAR_GRAVITY + 1] == g[1] and p[PAR_GRAVITY + 2] == g[2] and p[PAR_NQ] == size_at(m, _M_NQ)
            and p[PAR_NV] == size_at(m, _M_NV) and p[PAR_NU] == size_at(m, _M_NU) and p[PAR_NBODY] == nbody
            and 0 <= hull < nbody
            and p[PAR_SUBTREEMASS] == num_elem(m, _M_SUBTREEMASS, hull)
            and p[PAR_HULL_MASS] == num_elem(m, _M_BODY_MASS, hull)
            and p[PAR_HULL_IZ] == num_elem(m, _M_BODY_INERTIA, 3 * hull + 2))


@njit(cache=True)
def compute_instance(m, d, instance, capability):
    """The force-stage work of one instance (see the module docstring): nothing unless
    ``capability`` is the vehicle's stage (ACTUATOR for kinematic tracks, PASSIVE for a drivetrain)."""
    st = f64_ptr(pointer_at(d, _D_STATE) + 8 * int_elem(m, _M_STATEADR, instance))
    nstate = int_elem(m, _M_STATENUM, instance)
    if nstate < ST_HEADER:
        return
    k = find_parameters(m, instance, int(st[ST_NUMERIC]))
    if k < 0:
        st[ST_STATUS] = Status.NO_PARAMETERS
        return
    st[ST_NUMERIC] = k
    p = f64_ptr(pointer_at(m, _M_NUMDATA) + 8 * int_elem(m, _M_NUMADR, k))
    size = int_elem(m, _M_NUMSIZE, k)
    packed = size > PAR_HEADER and p[PAR_FORMAT] == FORMAT
    if packed:
        stage = mjplugin.PLUGIN_PASSIVE if p[PAR_SPROCKET] >= 0 else mjplugin.PLUGIN_ACTUATOR
        if capability != stage:
            return                          # the vehicle's other force stage does the checks
    if not parameters_fit(m, p, size):
        st[ST_STATUS] = Status.STALE_PARAMETERS
        if packed and p[PAR_NBODY] == size_at(m, _M_NBODY):
            clear_force(d, p)               # the same bodies: the force body's row, no one else's
        return
    if nstate < p[PAR_STATE_NUM]:
        st[ST_STATUS] = Status.STATE_TOO_SMALL
        clear_force(d, p)
        return
    st[ST_STATUS] = force_stage(m, d, p, st)


@njit(cache=True)
def report_instance(m, d, instance):
    """The sensor-stage work: the last evaluation's row and the Status into each sensor of the
    instance (``layout.sensor_size``: the row, then the status; as many values as the sensor has)."""
    st = f64_ptr(pointer_at(d, _D_STATE) + 8 * int_elem(m, _M_STATEADR, instance))
    nstate = int_elem(m, _M_STATENUM, instance)
    if nstate <= ST_STATUS:
        return
    k = int(st[ST_NUMERIC])
    row_adr, row_num = ST_HEADER, 0
    if 0 <= k < size_at(m, _M_NNUMERIC) and int_elem(m, _M_NUMSIZE, k) > PAR_HEADER:
        p = f64_ptr(pointer_at(m, _M_NUMDATA) + 8 * int_elem(m, _M_NUMADR, k))
        row_adr, row_num = int(p[PAR_ROW_ADR]), int(p[PAR_ROW_NUM])
    sensordata = f64_ptr(pointer_at(d, _D_SENSORDATA))
    for s in range(size_at(m, _M_NSENSOR)):
        if int_elem(m, _M_SENSOR_PLUGIN, s) != instance:
            continue
        out = f64_ptr(address(sensordata) + 8 * int_elem(m, _M_SENSOR_ADR, s))
        dim = int_elem(m, _M_SENSOR_DIM, s)
        status = dim - 1                   # sensor_status: the last value, after the row
        nrow = max(min(status, row_num, nstate - row_adr), 0)
        for i in range(nrow):
            out[i] = st[row_adr + i]
        for i in range(nrow, status):
            out[i] = 0.0
        if dim > 0:
            out[status] = st[ST_STATUS]


@cfunc(types.void(types.voidptr, types.voidptr, types.int32, types.int32), cache=True, error_model="numpy")
def compute(m, d, instance, capability):
    if capability == mjplugin.PLUGIN_SENSOR:
        report_instance(void_address(m), void_address(d), instance)
    else:
        compute_instance(void_address(m), void_address(d), instance, capability)


@njit(cache=True)
def advance_instance(m, d, instance):
    """The advance-stage work of one instance: a 3-D hull's contact loads of the step just solved
    (``contacts.read_contacts``), once per ``mj_step``."""
    st = f64_ptr(pointer_at(d, _D_STATE) + 8 * int_elem(m, _M_STATEADR, instance))
    nstate = int_elem(m, _M_STATENUM, instance)
    if nstate < ST_HEADER:
        return
    k = find_parameters(m, instance, int(st[ST_NUMERIC]))
    if k < 0:
        return
    p = f64_ptr(pointer_at(m, _M_NUMDATA) + 8 * int_elem(m, _M_NUMADR, k))
    if not parameters_fit(m, p, int_elem(m, _M_NUMSIZE, k)) or nstate < p[PAR_STATE_NUM]:
        return
    if p[PAR_CONTACT_NUM] > 0:
        read_contacts(m, d, p, st)


@cfunc(types.void(types.voidptr, types.voidptr, types.int32), cache=True, error_model="numpy")
def advance(m, d, instance):
    """After each step's integration (``mj_advance``): the 3-D hulls' contact loads."""
    advance_instance(void_address(m), void_address(d), instance)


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
    for _ in range(which):                     # attributes: null-terminated strings, in CONFIG order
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
    n = config_int(void_address(m), instance, CONFIG_NOUTPUT)
    return n if n > 0 else 0


@cfunc(types.int32(types.voidptr, types.int32), cache=True, error_model="numpy")
def nstate(m, instance):
    """The state's doubles: the ``nstate`` config attribute that ``attach`` writes (0 if absent)."""
    n = config_int(void_address(m), instance, CONFIG_NSTATE)
    return n if n > 0 else 0


@njit(cache=True)
def parameters_fit_numeric(m, instance):
    """Whether the instance's <p>tf_par exists and was packed for model ``m`` (from Python: init)."""
    k = find_parameters(m, instance, -1)
    if k < 0:
        return False
    p = f64_ptr(pointer_at(m, _M_NUMDATA) + 8 * int_elem(m, _M_NUMADR, k))
    return parameters_fit(m, p, int_elem(m, _M_NUMSIZE, k))
