"""Whether the engine plugin may apply a vehicle's force, compiled (no Python, no GIL).

``compute`` (``callbacks``) asks, at every evaluation: where the vehicle's parameters are in the
model it is given (``find_parameters``, the numeric ``<p>tf_par``), whether they were packed for
that model as it is now (``parameters_fit``: the ``layout.Par`` signature and the watch list of
``layout.WATCHED``, compared bit for bit, so an edit of the compiled model is seen at the next
step), and whether the model's flags skip the vehicle's force stage (``stage_skipped``). When
the answer is no, ``refuse`` applies no force: the status, the force body's row cleared, and
one line in MuJoCo's own log (``mju_warning``) once per model.
"""

from __future__ import annotations

import math

from numba import njit

from ...physics.ptr import address, f64_ptr, i32_ptr
from . import fields, mjplugin
from ...physics.outputs import BASE_COLUMNS
from .fields import DATA, MODEL, OPTION
from .force import clear_force
from .layout import (FORMAT, INSTANCE_SUFFIX, PAR_BODY, PAR_CONTACT_NUM, PAR_FORMAT, PAR_GRAVITY, PAR_HEADER, PAR_HULL,
                     PAR_INTEGRATOR, PAR_NBODY, PAR_NNUMERICDATA, PAR_NQ, PAR_NSITE, PAR_NU, PAR_NV, PAR_ROW_ADR,
                     PAR_ROW_NUM, PAR_SPROCKET, PAR_STATUS_COLUMN, PAR_SUFFIX, PAR_TIMESTEP, PAR_WARNED, PAR_WATCH_ADR,
                     PAR_WATCH_END, PAR_WATCH_NUM, PAR_WATCH_VALUES, ST_FORCED, ST_HEADER, ST_NUMERIC, ST_STATUS,
                     ST_WARNED, WATCH_SPAN, WATCHED, Status)
from .raw import i64_ptr, int_elem, log_warning, pointer_at, size_at, u8_ptr
from .wrench import clear_row

fields.require("mjModel", {"nq": "mjtSize", "nv": "mjtSize", "nu": "mjtSize", "nbody": "mjtSize",
                           "nnumeric": "mjtSize", "numeric_adr": "int*", "numeric_size": "int*",
                           "numeric_data": "mjtNum*", "name_numericadr": "int*", "name_pluginadr": "int*",
                           "names": "char*", "opt": "mjOption", "buffer": "void*", "nbuffer": "mjtSize",
                           **{name: "mjtNum*" for name, _, _ in WATCHED}, **{count: "mjtSize" for _, count, _ in WATCHED}})
fields.require("mjOption", {"timestep": "mjtNum", "integrator": "int", "disableflags": "int"})
fields.require("mjData", {"time": "mjtNum"})

_M_NQ, _M_NV, _M_NU, _M_NBODY, _M_NNUMERIC = (MODEL[k] for k in ("nq", "nv", "nu", "nbody", "nnumeric"))
_M_NSITE, _M_NNUMERICDATA = MODEL["nsite"], MODEL["nnumericdata"]
_M_NUMADR, _M_NUMSIZE, _M_NUMDATA = MODEL["numeric_adr"], MODEL["numeric_size"], MODEL["numeric_data"]
_M_NAMES, _M_NAME_NUMERIC, _M_NAME_PLUGIN = MODEL["names"], MODEL["name_numericadr"], MODEL["name_pluginadr"]
_M_BUFFER, _M_NBUFFER = MODEL["buffer"], MODEL["nbuffer"]
_M_TIMESTEP = MODEL["opt"] + OPTION["timestep"]
_M_GRAVITY = MODEL["opt"] + OPTION["gravity"]
_M_INTEGRATOR = MODEL["opt"] + OPTION["integrator"]
_M_DISABLE = MODEL["opt"] + OPTION["disableflags"]

_D_TIME = DATA["time"]
_T_COLUMN = BASE_COLUMNS.index("t")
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
def _watched_unchanged(m, p, size):
    """Whether every value of the block's watch list (``layout.WATCHED``) is, bit for bit, what
    the model holds now (NaN included: a refused NaN stays refused, it does not turn stale).
    The spans are byte offsets into the model's buffer (one block of memory for all its arrays),
    checked against its size once; no branch per value or span, so the loops vectorise."""
    table = int(p[PAR_WATCH_ADR])
    nspan = int(p[PAR_WATCH_NUM])
    n = table + WATCH_SPAN * nspan
    if nspan == 0:
        return True                             # nothing watched (a refusal too large to list)
    if table < PAR_HEADER or nspan < 0 or n + p[PAR_WATCH_VALUES] > size or p[PAR_WATCH_END] > size_at(m, _M_NBUFFER):
        return False
    buffer = pointer_at(m, _M_BUFFER)
    differ = 0
    for s in range(nspan):
        span = table + WATCH_SPAN * s
        now = i64_ptr(buffer + int(p[span + 1]))
        kept = i64_ptr(address(p) + 8 * n)
        count = int(p[span + 2])
        for i in range(count):
            differ |= now[i] ^ kept[i]
        n += count
    return differ == 0


@njit(cache=True)
def parameters_fit(m, p, size):
    """Whether the tf_par block at ``p`` (``size`` doubles) was packed (or refused) for model
    ``m`` as it is now: its signature (time step, gravity, integrator, the model's sizes) and its
    watch list (the terrain, masses, geometry the packing read)."""
    if size <= PAR_HEADER or p[PAR_FORMAT] != FORMAT:
        return False
    g = f64_ptr(m + _M_GRAVITY)
    hull = int(p[PAR_HULL])
    nbody = size_at(m, _M_NBODY)
    return (p[PAR_TIMESTEP] == f64_ptr(m + _M_TIMESTEP)[0] and p[PAR_GRAVITY] == g[0]
            and p[PAR_GRAVITY + 1] == g[1] and p[PAR_GRAVITY + 2] == g[2]
            and p[PAR_INTEGRATOR] == i32_ptr(m + _M_INTEGRATOR)[0]
            and p[PAR_NQ] == size_at(m, _M_NQ) and p[PAR_NV] == size_at(m, _M_NV)
            and p[PAR_NU] == size_at(m, _M_NU) and p[PAR_NBODY] == nbody and 0 <= hull < nbody
            and p[PAR_NSITE] == size_at(m, _M_NSITE) and p[PAR_NNUMERICDATA] == size_at(m, _M_NNUMERICDATA)
            and _watched_unchanged(m, p, size))


@njit(cache=True)
def stage_skipped(m, stage):
    """Whether the model's ``<option><flag>`` make MuJoCo skip the force stage ``stage``
    (ACTUATOR: actuation disabled; PASSIVE: both spring and damper disabled)."""
    flags = i32_ptr(m + _M_DISABLE)[0]
    if stage == mjplugin.PLUGIN_ACTUATOR:
        return (flags & mjplugin.DSBL_ACTUATION) != 0
    both = mjplugin.DSBL_SPRING | mjplugin.DSBL_DAMPER
    return (flags & both) == both


@njit(cache=True)
def body_3d_blind(m, p):
    """Whether the vehicle of block ``p`` is a 3-D hull in a model whose ``<option><flag>``
    disable what it stands on (``mjplugin.DSBL_3D``: contacts, constraints, springs, dampers)."""
    return p[PAR_CONTACT_NUM] > 0 and (i32_ptr(m + _M_DISABLE)[0] & mjplugin.DSBL_3D_ANY) != 0


@njit(cache=True)
def stage_of(p):
    """The force stage of the vehicle of block ``p``: PASSIVE for a drivetrain, else ACTUATOR."""
    return mjplugin.PLUGIN_PASSIVE if p[PAR_SPROCKET] >= 0 else mjplugin.PLUGIN_ACTUATOR


@njit(cache=True)
def log_refusal(name, code):
    """One line in MuJoCo's log (``mju_warning``) saying why the vehicle gets no force (UNEVEN:
    why its forces are those of flat ground)."""
    if code == Status.UNPACKED:
        log_warning(name, "no parameters for this vehicle in the model (its numeric tf_par is missing or was "
                          "never packed): no track force")
    elif code == Status.STALE:
        log_warning(name, "the model changed after the vehicle's parameters were packed (time step, gravity, "
                          "integrator, a mass, the terrain or the geometry): no track force until "
                          "trackforce.mj.plugin.refresh(model) or a new MjData packs them again")
    elif code == Status.INVALID:
        log_warning(name, "the vehicle's parameters cannot be packed from the model (a value out of range): no "
                          "track force; trackforce.mj.plugin.status(model, data, prefix) names it")
    elif code == Status.GRAVITY:
        log_warning(name, "gravity does not point down (-z): a planar hull can neither leave the ground nor "
                          "feel a slope, so it gets no track force")
    elif code == Status.UNDERSIZED:
        log_warning(name, "plugin_state is smaller than the parameters need (a smaller time step or a longer "
                          "history than attach sized it for): no track force")
    elif code == Status.NOSTACK:
        log_warning(name, "the mjData stack has no room for the scratch: no track force; raise <size memory=...>")
    elif code == Status.SKIPPED:
        log_warning(name, "the model's <option><flag> skip the stage where its track forces are computed "
                          "(actuation, or both spring and damper, disabled), or, for a 3-D hull, disable contact, "
                          "constraint, spring or damper: no track force; trackforce.mj.plugin.status names the flag")
    elif code == Status.UNEVEN:
        log_warning(name, "the hull touches a slope or a step (a contact normal within 45 deg of vertical, or an "
                          "obstacle whose top is below the CoG): the planar model assumes flat, level ground and "
                          "meets it as a wall; declare the vehicle with "
                          "body=\"3d\" (MODEL.md section 13). Forces still applied; said once per model")


@njit(cache=True)
def refuse(m, d, name, st, p, code):
    """No force for the instance, for the reason ``code``: its status, its force body's row
    cleared (when the block still names this model's bodies), and MuJoCo's log told once per
    model (``PAR_WARNED``; in the state when the model has no block). ``name``: the address of
    the vehicle's name as a C string (its plugin instance's)."""
    st[ST_STATUS] = code
    if address(p) == 0:
        forced = int(st[ST_FORCED]) - 1          # no block to name the force body: the row last written
        if 0 <= forced < size_at(m, _M_NBODY):
            clear_row(d, forced)
        if st[ST_WARNED] != code:
            st[ST_WARNED] = code
            log_refusal(name, code)
        return
    mark_row(d, st, p, code)
    if p[PAR_NBODY] == size_at(m, _M_NBODY) and 0 <= p[PAR_BODY] < p[PAR_NBODY]:
        clear_force(d, p)
    warn_once(name, p, code)


@njit(cache=True)
def warn_once(name, p, code):
    """``log_refusal`` once per model and status (``PAR_WARNED`` of the model's own block: a flag,
    the same from any thread)."""
    if p[PAR_WARNED] != code:
        p[PAR_WARNED] = code
        log_refusal(name, code)


@njit(cache=True)
def mark_row(d, st, p, code):
    """The status ``code`` into the ``status`` column of the row the block keeps in the state
    (``PAR_STATUS_COLUMN``), and, for no evaluation (a refusal, PENDING), NaN in every other
    column but ``t`` (the data's time): the sensor and ``Tracks.outputs`` read this row."""
    row_adr, row_num, col = int(p[PAR_ROW_ADR]), int(p[PAR_ROW_NUM]), int(p[PAR_STATUS_COLUMN])
    if row_adr < ST_HEADER or not 0 <= col < row_num:
        return
    row = f64_ptr(address(st) + 8 * row_adr)
    if code >= Status.PENDING:              # nothing evaluated: PENDING and the REFUSALS
        for i in range(row_num):
            row[i] = math.nan
        row[_T_COLUMN] = f64_ptr(d + _D_TIME)[0]
    row[col] = code


@njit(cache=True)
def instance_name(m, instance):
    """The address of the plugin instance's name (a C string in the model's names)."""
    return pointer_at(m, _M_NAMES) + int_elem(m, _M_NAME_PLUGIN, instance)


@njit(cache=True)
def block_of(m, st, instance):
    """The address and size of the instance's <p>tf_par block (0, 0 if it has none)."""
    k = find_parameters(m, instance, int(st[ST_NUMERIC]))
    if k < 0:
        return 0, 0
    st[ST_NUMERIC] = k
    return pointer_at(m, _M_NUMDATA) + 8 * int_elem(m, _M_NUMADR, k), int_elem(m, _M_NUMSIZE, k)


@njit(cache=True)
def parameters_fit_numeric(m, instance):
    """Whether the instance's <p>tf_par exists and was packed for model ``m`` (from Python: init)."""
    k = find_parameters(m, instance, -1)
    if k < 0:
        return False
    p = f64_ptr(pointer_at(m, _M_NUMDATA) + 8 * int_elem(m, _M_NUMADR, k))
    return parameters_fit(m, p, int_elem(m, _M_NUMSIZE, k))


@njit(cache=True)
def parameters_fit_at(m, p_adr, size):
    """``parameters_fit`` of the block at integer address ``p_adr`` (from Python: the debug path)."""
    return parameters_fit(m, f64_ptr(p_adr), size)


@njit(cache=True)
def mark_row_at(d, st_adr, p_adr, code):
    """``mark_row`` with the state and the block at integer addresses (the debug path)."""
    mark_row(d, f64_ptr(st_adr), f64_ptr(p_adr), code)
