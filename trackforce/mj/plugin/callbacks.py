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
``<p>tf_par``, packed by ``params``) and checks that they were packed for this model as it is now
(``checks``: the time step, gravity, integrator, sizes, and every other value the packing read,
the watch list of ``layout.WATCHED``, so an edit of the terrain, a mass or the geometry is seen
at the next step). The sensor stage (acceleration) copies the row the force stage kept in the
state, and the Status, into the plugin sensor ``<p>tf_outputs``. The history lives in the
instance's ``plugin_state``, the scratch on the mjData stack. A problem is reported in the state's
``ST_STATUS`` (``layout.Status``), the sensor and the row's ``status`` column alike, with no force
applied; a refusal (``layout.REFUSALS``: the model keeps the vehicle from any force) is also one
line in MuJoCo's own log (``mju_warning``, once per model). The callbacks never call
``mju_error``.

The history commits itself when time has moved on by one step (``physics.history.sync``), so
the four evaluations of an RK4 step, ``mj_forward`` and finite differences are harmless, and
no ``advance`` callback is needed for them (a 3-D hull's contact loads are read there).
``reset`` zeroes the state (status PENDING): the next evaluation rebuilds the steady pre-history
(MODEL.md section 5, Decision 3).
"""

from __future__ import annotations

from numba import cfunc, njit, types

import math

from ...physics.ptr import address, f64_ptr
from . import fields, mjplugin
from .checks import (block_of, body_3d_blind, instance_name, mark_row, parameters_fit, refuse, stage_of, stage_skipped,
                     warn_once)
from .contacts import read_contacts
from .fields import DATA, MODEL
from .force import force_stage
from .layout import (CONFIG_NOUTPUT, CONFIG_NSTATE, FORMAT, PAR_BODY, PAR_CONTACT_NUM, PAR_FORMAT, PAR_HEADER,
                     PAR_REFUSED, PAR_ROW_ADR, PAR_ROW_NUM, PAR_STATE_NUM, ST_FORCED, ST_HEADER, ST_STATUS,
                     Status)
from .raw import int_elem, pointer_at, size_at, u8_ptr, void_address

fields.require("mjModel", {"plugin_stateadr": "int*", "plugin_statenum": "int*", "plugin_attr": "char*",
                           "plugin_attradr": "int*", "nsensor": "mjtSize", "sensor_plugin": "int*",
                           "sensor_adr": "int*", "sensor_dim": "int*", "nnumeric": "mjtSize",
                           "numeric_adr": "int*", "numeric_size": "int*", "numeric_data": "mjtNum*"})
fields.require("mjData", {"time": "mjtNum", "plugin_state": "mjtNum*", "sensordata": "mjtNum*"})

_M_NNUMERIC, _M_NUMADR, _M_NUMSIZE, _M_NUMDATA = (MODEL[k] for k in ("nnumeric", "numeric_adr", "numeric_size",
                                                                      "numeric_data"))
_M_STATEADR, _M_STATENUM = MODEL["plugin_stateadr"], MODEL["plugin_statenum"]
_M_ATTR, _M_ATTRADR = MODEL["plugin_attr"], MODEL["plugin_attradr"]
_M_NSENSOR, _M_SENSOR_PLUGIN = MODEL["nsensor"], MODEL["sensor_plugin"]
_M_SENSOR_ADR, _M_SENSOR_DIM = MODEL["sensor_adr"], MODEL["sensor_dim"]
_D_STATE, _D_SENSORDATA = DATA["plugin_state"], DATA["sensordata"]


@njit(cache=True)
def compute_instance(m, d, instance, capability):
    """The force-stage work of one instance (see the module docstring): the checks in either
    force stage, the evaluation in the vehicle's own (ACTUATOR for kinematic tracks, PASSIVE for
    a drivetrain). Every refusal is a ``layout.REFUSALS`` status with no force applied."""
    st = f64_ptr(pointer_at(d, _D_STATE) + 8 * int_elem(m, _M_STATEADR, instance))
    nstate = int_elem(m, _M_STATENUM, instance)
    if nstate < ST_HEADER:
        return
    name = instance_name(m, instance)
    adr, size = block_of(m, st, instance)
    p = f64_ptr(adr)
    if adr == 0 or size <= PAR_HEADER or p[PAR_FORMAT] != FORMAT:
        refuse(m, d, name, st, f64_ptr(0), Status.UNPACKED)
        return
    stage = stage_of(p)
    if stage_skipped(m, stage) or body_3d_blind(m, p):
        refuse(m, d, name, st, p, Status.SKIPPED)
        return
    if capability != stage:
        return                              # the vehicle's own force stage does the rest
    if not parameters_fit(m, p, size):
        refuse(m, d, name, st, p, Status.STALE)
    elif p[PAR_REFUSED] == 0.0 and nstate < p[PAR_STATE_NUM]:
        refuse(m, d, name, st, p, Status.UNDERSIZED)
    else:
        code = force_stage(m, d, p, st)
        if code >= Status.UNPACKED:         # layout.REFUSALS: the block's own refusal, no stack room
            refuse(m, d, name, st, p, code)
        else:
            st[ST_FORCED] = p[PAR_BODY] + 1.0
            st[ST_STATUS] = code
            mark_row(d, st, p, code)        # the row's status column: the stage's, not the kernel's
            if code == Status.UNEVEN:
                warn_once(name, p, code)    # a planar hull on a slope or a step (uneven)


@njit(cache=True)
def report_instance(m, d, instance):
    """The sensor-stage work: the last evaluation's row (its status column and, when nothing was
    evaluated, its NaN: ``checks.mark_row``) and the status into each sensor of the instance
    (``layout.sensor_size``: the row, then the status; as many values as the sensor has). A
    model whose flags skip both force stages is refused here."""
    st = f64_ptr(pointer_at(d, _D_STATE) + 8 * int_elem(m, _M_STATEADR, instance))
    nstate = int_elem(m, _M_STATENUM, instance)
    if nstate <= ST_STATUS:
        return
    adr, size = block_of(m, st, instance)
    p = f64_ptr(adr)
    packed = adr != 0 and size > PAR_HEADER and p[PAR_FORMAT] == FORMAT
    if stage_skipped(m, mjplugin.PLUGIN_ACTUATOR) and stage_skipped(m, mjplugin.PLUGIN_PASSIVE):
        refuse(m, d, instance_name(m, instance), st, f64_ptr(adr if packed else 0), Status.SKIPPED)
    row_adr, row_num = ST_HEADER, 0
    if packed:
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
            out[i] = math.nan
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
    adr, size = block_of(m, st, instance)
    if adr == 0:
        return
    p = f64_ptr(adr)
    if size <= PAR_CONTACT_NUM or p[PAR_CONTACT_NUM] <= 0:
        return                              # a planar hull: nothing to read (and no checks to repeat)
    if st[ST_STATUS] >= Status.PENDING:
        return                              # this step's compute evaluated nothing (it checked the block)
    read_contacts(m, d, p, st)


@cfunc(types.void(types.voidptr, types.voidptr, types.int32), cache=True, error_model="numpy")
def advance(m, d, instance):
    """After each step's integration (``mj_advance``): the 3-D hulls' contact loads."""
    advance_instance(void_address(m), void_address(d), instance)


@cfunc(types.void(types.voidptr, types.voidptr, types.voidptr, types.int32), cache=True, error_model="numpy")
def reset(m, plugin_state, plugin_data, instance):
    """Zero the instance's state (the history to be rebuilt), status PENDING."""
    st = f64_ptr(void_address(plugin_state))
    nstate = int_elem(void_address(m), _M_STATENUM, instance)
    for k in range(nstate):
        st[k] = 0.0
    if nstate > ST_STATUS:
        st[ST_STATUS] = Status.PENDING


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
