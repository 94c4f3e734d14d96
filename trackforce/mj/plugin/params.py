"""The vehicle's parameters stored in the model: packing ``<p>tf_par`` from a compiled model.

The plugin's compute callback has no Python, so the kernel parameters (``physics.packing.pack``
of the vehicle that ``mj.declare.read_vehicle`` reads) are packed here, in Python, and stored in
the model itself, in the custom numeric ``<p>tf_par`` that ``attach`` declares: a ``layout.Par``
header (the signature of the model they were packed for, the vehicle's addresses, the sizes of
state and scratch), then the packed parameters. A model copied, saved or passed to another
MjData carries them; ``compute`` checks the signature against the model it is given.

They are packed by the plugin's ``init`` callback (``init_instance``), which MuJoCo calls when an
MjData is made (the compiler makes one at the end of every compile, so every compiled or loaded
model is packed before it is returned), and by ``refresh`` (after changing ``opt.timestep``,
gravity or the hull's mass or inertia of a compiled model; after a mass change call
``mujoco.mj_setConst`` first, which updates the subtree masses the vehicle's mass is read from).
"""

from __future__ import annotations

import ctypes
import threading

import mujoco
import numpy as np

from ...physics import history, outputs
from ...physics.layout import P_VEPS, diag_size, wheels_num
from ...physics.params import Options
from ..declare import read_vehicle
from ..parameters import implicit_integrator, vehicle_parameters
from ..native import library
from .fields import MODEL
from .layout import FORMAT, FORCE_BODY_SUFFIX, INSTANCE_SUFFIX, PAR_HEADER, PAR_SUFFIX, Config, Par, state_num

_lib = library()
_lib.mj_copyModel.restype = ctypes.c_void_p
_lib.mj_copyModel.argtypes = (ctypes.c_void_p, ctypes.c_void_p)
_busy = threading.local()
errors: dict[str, str] = {}
"""Why packing failed, by instance name (the callbacks cannot report text; ``status`` shows it)."""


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


def parameter_block(model: mujoco.MjModel, prefix: str, options: Options, instance: int = -1) -> np.ndarray:
    """The contents of ``<p>tf_par`` for the vehicle under ``prefix`` of a compiled model: the
    ``layout.Par`` header, then ``physics.packing.pack`` as ``Tracks`` packs it. ``instance``: the
    vehicle's plugin instance (-1 before it is declared)."""
    decl = read_vehicle(model, prefix)
    dt = float(model.opt.timestep)
    par, _ = vehicle_parameters(model, decl, decl.terrain, options, dt, implicit_integrator(model))
    head = np.zeros(PAR_HEADER)
    head[Par.FORMAT] = FORMAT
    head[Par.TIMESTEP] = dt
    head[[Par.GX, Par.GY, Par.GZ]] = model.opt.gravity
    head[Par.SUBTREEMASS] = model.body_subtreemass[decl.hull]
    head[Par.HULL_MASS] = model.body_mass[decl.hull]
    head[Par.HULL_IZ] = model.body_inertia[decl.hull][2]
    head[[Par.NQ, Par.NV, Par.NU, Par.NBODY]] = model.nq, model.nv, model.nu, model.nbody
    head[Par.HULL] = decl.hull
    head[Par.BODY] = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, prefix + FORCE_BODY_SUFFIX)
    head[[Par.QX, Par.QY, Par.QYAW]] = decl.qpos
    head[[Par.DX, Par.DY, Par.DYAW]] = decl.dof
    head[[Par.ACT_RIGHT, Par.ACT_LEFT]] = decl.actuators
    head[[Par.SPROCKET_RIGHT, Par.SPROCKET_LEFT]] = decl.sprockets
    head[Par.ROW_NUM] = outputs.column_count(wheels_num(par, 0), wheels_num(par, 1))
    head[Par.HISTORY_NUM] = history.state_size(par)
    head[Par.CACHE_NUM] = history.cache_size(par)
    head[Par.DIAG_NUM] = diag_size(par)
    head[Par.SENSED] = instance >= 0 and bool(np.any(model.sensor_plugin == instance))
    head[Par.STATE_NUM] = state_num(int(head[Par.ROW_NUM]), history.state_size(par), history.cache_size(par))
    return np.concatenate([head, par])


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


def _pack(model: mujoco.MjModel, instance: int, numeric_data: int) -> None:
    """Pack the instance's parameters from ``model`` into the numeric data at ``numeric_data``
    (the address of the numeric_data array of the model to write: ``model`` or its original);
    why it could not is kept in ``errors``."""
    name = instance_name(model, instance)
    if not name.endswith(INSTANCE_SUFFIX):
        return
    try:
        k, block = _block(model, instance, name[:-len(INSTANCE_SUFFIX)])
    except ValueError as e:
        errors[name] = str(e)
        return
    ctypes.memmove(numeric_data + 8 * int(model.numeric_adr[k]), block.ctypes.data, 8 * block.size)
    errors.pop(name, None)


def pack(model: mujoco.MjModel, prefix: str = "") -> None:
    """Pack the vehicle's parameters into ``model`` now (e.g. after writing its ``tf_terrain``);
    raises ValueError saying why they cannot be (``refresh`` records that instead, for
    ``status``). Thread-safe for distinct models: nothing global is read or written."""
    instance = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_PLUGIN, prefix + INSTANCE_SUFFIX)
    if instance < 0:
        raise ValueError(f"the model has no trackforce plugin instance {prefix + INSTANCE_SUFFIX!r}")
    k, block = _block(model, instance, prefix)
    adr = int(model.numeric_adr[k])
    model.numeric_data[adr:adr + block.size] = block


def init_instance(m_ptr: int, instance: int) -> None:
    """The plugin's ``init``: pack the parameters into the raw model at ``m_ptr`` unless they fit it.

    Works on a copy of the model (the binding's wrapper owns what it wraps) and writes the block
    into the original's numeric data. Re-entrant calls (``read_vehicle`` makes an MjData of the
    copy) return at once."""
    from .callbacks import parameters_fit_numeric   # compiled: only loaded once registered

    if getattr(_busy, "on", False):
        return
    if parameters_fit_numeric(m_ptr, instance):
        return
    _busy.on = True
    try:
        copy = mujoco.MjModel._from_model_ptr(_lib.mj_copyModel(None, m_ptr))
        _pack(copy, instance, ctypes.c_void_p.from_address(m_ptr + MODEL["numeric_data"]).value)
    finally:
        _busy.on = False


def refresh(model: mujoco.MjModel) -> None:
    """Pack every vehicle's parameters again from the model as it is now (after changing its
    ``opt.timestep``, gravity or masses; making an MjData does the same for a model that changed)."""
    for instance in range(model.nplugin):
        _pack(model, instance, model.numeric_data.ctypes.data)


def packed(model: mujoco.MjModel, prefix: str = "") -> np.ndarray:
    """The kernel parameters packed into the vehicle's ``<p>tf_par`` (``physics.params.pack``'s
    layout; a view, all zeros before an MjData of the model was made)."""
    k = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_NUMERIC, prefix + PAR_SUFFIX)
    if k < 0:
        raise KeyError(f"the model has no numeric {prefix + PAR_SUFFIX!r} (see trackforce.mj.plugin.attach)")
    adr = int(model.numeric_adr[k])
    return model.numeric_data[adr + PAR_HEADER:adr + int(model.numeric_size[k])]


def slip_speed_eps(model: mujoco.MjModel, prefix: str = "") -> float:
    """v_eps [m/s] the vehicle's parameters were packed with (its default: ``Tracks.info``)."""
    return float(packed(model, prefix)[P_VEPS])
