"""The vehicle's parameters stored in the model: packing ``<p>tf_par`` from a compiled model.

The plugin's compute callback has no Python, so the kernel parameters (``physics.packing.pack``
of the vehicle that ``mj.declare.read_vehicle`` reads) are packed here, in Python, and stored in
the model itself, in the custom numeric ``<p>tf_par`` that ``attach`` declares: a ``layout.Par``
header (the signature of the model they were packed for, the vehicle's addresses, the sizes of
state and scratch), the packed parameters, then the watch list (``watch``: every other model
value the packing read). A model copied, saved or passed to another MjData carries them;
``compute`` checks them against the model it is given at every evaluation.

They are packed by the plugin's ``init`` callback (``init_instance``), which MuJoCo calls when an
MjData is made (the compiler makes one at the end of every compile, so every compiled or loaded
model is packed before it is returned), and by ``refresh`` and ``pack``. An edit of the compiled
model that the parameters depend on (the terrain in ``<p>tf_terrain``, ``opt.timestep``,
gravity, the integrator, a mass or inertia, a shoe or the sensor site) is thus honoured from
the next MjData or ``refresh`` on, and refused until then (``Status.STALE``: no force, one line
in MuJoCo's log). A model the parameters cannot be packed from (a value out of range: ValueError
from ``pack`` and ``refresh``; gravity that does not point down) gets a refusal block instead:
the signature and watch list of the model as it is, and ``Par.REFUSED``, so ``compute`` applies
no force and reports why, until the model is changed and packed again. Nothing is kept outside
the model: ``status`` packs again (without writing) to say why packing failed.
"""

from __future__ import annotations

import ctypes

import mujoco
import numpy as np

from ...physics import history, outputs
from ...physics.layout import P_VEPS, diag_size, wheels_num
from ...physics.params import Options
from ..declare import GravityError, read_vehicle, signature
from ..parameters import implicit_integrator, vehicle_parameters
from ..native import library
from ..probe import idle, packing_idle
from .fields import MODEL
from .layout import FORMAT, FORCE_BODY_SUFFIX, INSTANCE_SUFFIX, PAR_HEADER, PAR_SUFFIX, Config, Par, Status, state_num
from .watch import watch_list

_lib = library()
_lib.mj_copyModel.restype = ctypes.c_void_p
_lib.mj_copyModel.argtypes = (ctypes.c_void_p, ctypes.c_void_p)


def options_of(model: mujoco.MjModel, instance: int) -> Options:
    """The kernel options from the instance's config attributes (an absent one: Options' default)."""
    start = int(model.plugin_attradr[instance])
    raw = bytes(np.asarray(model.plugin_attr[start:], np.uint8)).split(b"\0")[:len(Config)]
    given = {name: raw[slot].decode() for name, slot in Config._asdict().items() if raw[slot]}
    kwargs = {}
    if "history" in given:
        kwargs["history"] = float(given["history"])
    if "slip" in given:
        kwargs["slip"] = given["slip"]
    if "slip_speed_eps" in given:
        kwargs["slip_speed_eps"] = float(given["slip_speed_eps"])
    if "load_iterations" in given:
        kwargs["load_iterations"] = int(given["load_iterations"])
    return Options(**kwargs)


def _header(model: mujoco.MjModel, prefix: str, refused: int = 0) -> np.ndarray:
    """The ``layout.Par`` header's signature and addresses for the vehicle under ``prefix`` (found
    by name: -1 for what is missing), ``Par.REFUSED`` = ``refused``."""
    hull, qpos, dof, actuators, sprockets = signature(model, prefix)
    head = np.zeros(PAR_HEADER)
    head[Par.FORMAT] = FORMAT
    head[Par.REFUSED] = refused
    head[Par.TIMESTEP] = model.opt.timestep
    head[[Par.GX, Par.GY, Par.GZ]] = model.opt.gravity
    head[Par.INTEGRATOR] = int(model.opt.integrator)
    head[[Par.NQ, Par.NV, Par.NU, Par.NBODY, Par.NSITE, Par.NNUMERICDATA]] = (
        model.nq, model.nv, model.nu, model.nbody, model.nsite, model.nnumericdata)
    head[Par.HULL] = hull
    head[Par.BODY] = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, prefix + FORCE_BODY_SUFFIX)
    head[[Par.QX, Par.QY, Par.QYAW]] = qpos
    head[[Par.DX, Par.DY, Par.DYAW]] = dof
    head[[Par.ACT_RIGHT, Par.ACT_LEFT]] = actuators
    head[[Par.SPROCKET_RIGHT, Par.SPROCKET_LEFT]] = sprockets
    return head


def _with_watch(head: np.ndarray, par: np.ndarray, model: mujoco.MjModel, prefix: str) -> np.ndarray:
    table, values = watch_list(model, prefix)
    head[Par.WATCH_ADR] = PAR_HEADER + par.size
    head[Par.WATCH_NUM] = len(table)
    head[Par.WATCH_VALUES] = len(values)
    head[Par.WATCH_END] = max((offset + 8 * count for _, offset, count in table), default=0)
    return np.concatenate([head, par, table.reshape(-1), values])


def parameter_block(model: mujoco.MjModel, prefix: str, options: Options, instance: int = -1) -> np.ndarray:
    """The contents of ``<p>tf_par`` for the vehicle under ``prefix`` of a compiled model: the
    ``layout.Par`` header, ``physics.packing.pack`` as ``Tracks`` packs it, the watch list.
    ``instance``: the vehicle's plugin instance (-1 before it is declared). Raises ValueError
    (``DeclarationError``, ``declare.GravityError``, a bad config value) saying why not."""
    decl = read_vehicle(model, prefix)
    dt = float(model.opt.timestep)
    par, _ = vehicle_parameters(model, decl, decl.terrain, options, dt, implicit_integrator(model))
    head = _header(model, prefix)
    head[Par.ROW_NUM] = outputs.column_count(wheels_num(par, 0), wheels_num(par, 1))
    head[Par.HISTORY_NUM] = history.state_size(par)
    head[Par.CACHE_NUM] = history.cache_size(par)
    head[Par.DIAG_NUM] = diag_size(par)
    head[Par.SENSED] = instance >= 0 and bool(np.any(model.sensor_plugin == instance))
    head[Par.STATE_NUM] = state_num(int(head[Par.ROW_NUM]), history.state_size(par), history.cache_size(par))
    return _with_watch(head, par, model, prefix)


def refusal_block(model: mujoco.MjModel, prefix: str, error: Exception, size: int) -> np.ndarray:
    """What ``<p>tf_par`` (``size`` values) holds for a vehicle whose parameters cannot be packed
    (``error``): the header of the model as it is with ``Par.REFUSED`` (GRAVITY or INVALID), and
    the watch list if it fits (then an edit that may mend it is seen as STALE)."""
    head = _header(model, prefix, Status.GRAVITY if isinstance(error, GravityError) else Status.INVALID)
    try:
        block = _with_watch(head, np.zeros(0), model, prefix)
    except Exception:                   # noqa: BLE001 - a vehicle too broken to list: the header says it
        block = head
    if block.size > size:
        head[[Par.WATCH_ADR, Par.WATCH_NUM, Par.WATCH_VALUES, Par.WATCH_END]] = 0
        block = head
    return block[:size]


def instance_name(model: mujoco.MjModel, instance: int) -> str:
    start = int(model.name_pluginadr[instance])
    return model.names[start:model.names.index(b"\0", start)].decode()


def _block(model: mujoco.MjModel, instance: int, prefix: str) -> tuple[int, np.ndarray]:
    """The numeric ``<p>tf_par`` of the instance and its contents packed from ``model``;
    ValueError (DeclarationError, a bad config value, a size that does not fit) says why not."""
    k = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_NUMERIC, prefix + PAR_SUFFIX)
    if k < 0:
        raise ValueError(f"no <numeric name=\"{prefix + PAR_SUFFIX}\"> (declare the vehicle with "
                         f"trackforce.mj.plugin.attach)")
    block = parameter_block(model, prefix, options_of(model, instance), instance)
    size = int(model.numeric_size[k])
    if block.size != size:
        raise ValueError(f"numeric {prefix + PAR_SUFFIX} has {size} values, the vehicle needs {block.size} "
                         f"(the vehicle changed after attach: attach it again)")
    return k, block


def _write(model: mujoco.MjModel, instance: int, numeric_data: int) -> Exception | None:
    """Pack the instance's parameters from ``model`` into the numeric data at ``numeric_data``
    (the address of the numeric_data array of the model to write: ``model`` or its original),
    or, when they cannot be packed, a refusal block; returns why not (None: packed)."""
    name = instance_name(model, instance)
    if not name.endswith(INSTANCE_SUFFIX):
        return None
    prefix = name[:-len(INSTANCE_SUFFIX)]
    k = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_NUMERIC, prefix + PAR_SUFFIX)
    error = None
    try:
        k, block = _block(model, instance, prefix)
    except Exception as e:              # noqa: BLE001 - refused in the model, said by status() and refresh()
        error = e
        if k < 0 or int(model.numeric_size[k]) < PAR_HEADER:
            return error
        block = refusal_block(model, prefix, e, int(model.numeric_size[k]))
    ctypes.memmove(numeric_data + 8 * int(model.numeric_adr[k]), block.ctypes.data, 8 * block.size)
    return error


def _packing(function, *args):
    """Run ``function(*args)`` with the plugin's ``init`` idle on this thread (``probe.idle``: the
    packing makes MjData of the model it packs, and those need no packing of their own)."""
    with idle():
        return function(*args)


def pack(model: mujoco.MjModel, prefix: str = "") -> None:
    """Pack the vehicle's parameters into ``model`` now (e.g. after writing its ``tf_terrain``);
    raises ValueError saying why they cannot be (the model then holds a refusal: no force, its
    ``status`` says why). Thread-safe for distinct models: nothing global is read or written."""
    instance = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_PLUGIN, prefix + INSTANCE_SUFFIX)
    if instance < 0:
        raise ValueError(f"the model has no trackforce plugin instance {prefix + INSTANCE_SUFFIX!r}")
    error = _packing(_write, model, instance, model.numeric_data.ctypes.data)
    if error is not None:
        raise error if isinstance(error, ValueError) else ValueError(f"{type(error).__name__}: {error}")


def packing_error(model: mujoco.MjModel, prefix: str = "") -> str | None:
    """Why the vehicle's parameters cannot be packed from ``model`` as it is (None: they can);
    writes nothing."""
    instance = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_PLUGIN, prefix + INSTANCE_SUFFIX)
    try:
        _packing(_block, model, instance, prefix)
    except Exception as e:              # noqa: BLE001 - the reason, as text
        return str(e) if isinstance(e, ValueError) else f"{type(e).__name__}: {e}"
    return None


def init_instance(m_ptr: int, instance: int) -> None:
    """The plugin's ``init``: pack the parameters into the raw model at ``m_ptr`` unless they fit it.

    Works on a copy of the model (the binding's wrapper owns what it wraps) and writes the block
    (or a refusal: a model the vehicle cannot be packed from) into the original's numeric data.
    Calls made while this thread packs, or looks at a model (``probe.idle``: ``read_vehicle``,
    ``Tracks.outputs``), return at once."""
    from .checks import parameters_fit_numeric   # compiled: only loaded once registered

    if packing_idle() or parameters_fit_numeric(m_ptr, instance):
        return
    copy = mujoco.MjModel._from_model_ptr(_lib.mj_copyModel(None, m_ptr))
    _packing(_write, copy, instance, ctypes.c_void_p.from_address(m_ptr + MODEL["numeric_data"]).value)


def refresh(model: mujoco.MjModel) -> None:
    """Pack every vehicle's parameters again from the model as it is now (after changing its
    terrain, ``opt.timestep``, gravity, masses or geometry; making an MjData does the same for a
    model that changed). Raises ValueError naming the value when a vehicle's cannot be packed
    (that vehicle then gets no force, and its ``status`` says why); the others are packed."""
    errors = []
    for instance in range(model.nplugin):
        error = _packing(_write, model, instance, model.numeric_data.ctypes.data)
        if error is not None:
            errors.append(f"{instance_name(model, instance)}: {error}")
    if errors:
        raise ValueError("trackforce.mj.plugin.refresh: " + "; ".join(errors))


def block_of(model: mujoco.MjModel, prefix: str = "") -> np.ndarray:
    """The vehicle's whole ``<p>tf_par`` block (a view): header, parameters, watch list."""
    k = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_NUMERIC, prefix + PAR_SUFFIX)
    if k < 0:
        raise KeyError(f"the model has no numeric {prefix + PAR_SUFFIX!r} (see trackforce.mj.plugin.attach)")
    adr = int(model.numeric_adr[k])
    return model.numeric_data[adr:adr + int(model.numeric_size[k])]


def packed(model: mujoco.MjModel, prefix: str = "") -> np.ndarray:
    """The kernel parameters packed into the vehicle's ``<p>tf_par`` (``physics.packing.pack``'s
    layout; a view, empty when the model holds a refusal)."""
    block = block_of(model, prefix)
    if block.size <= PAR_HEADER or block[Par.FORMAT] != FORMAT or block[Par.REFUSED] != 0:
        return block[PAR_HEADER:PAR_HEADER]
    return block[PAR_HEADER:int(block[Par.WATCH_ADR])]


def slip_speed_eps(model: mujoco.MjModel, prefix: str = "") -> float:
    """v_eps [m/s] the vehicle's parameters were packed with (its default: ``Tracks.info``)."""
    return float(packed(model, prefix)[P_VEPS])
