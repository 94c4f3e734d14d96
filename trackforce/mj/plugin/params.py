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
from ...physics.layout import diag_size, wheels_num
from ...physics.params import Options
from ...physics.params import NOSE_NAMES
from ..declare import read_vehicle
from ..ground import terrains
from ..parameters import implicit_integrator, vehicle_parameters
from ..native import library
from .fields import MODEL
from .layout import (CONFIG, FORCE_BODY_SUFFIX, FORMAT, INSTANCE_SUFFIX, OPTION_KEYS, OPTIONS_SUFFIX, PAR_ACTUATOR,
                     PAR_BODY, PAR_CACHE_ADR, PAR_CACHE_NUM, PAR_DIAG_NUM, PAR_DOF, PAR_FORMAT, PAR_GRAVITY,
                     PAR_HEADER, PAR_HISTORY_ADR, PAR_HISTORY_NUM, PAR_HULL, PAR_HULL_IZ, PAR_HULL_MASS, PAR_NBODY,
                     PAR_NQ, PAR_NU, PAR_NV, PAR_QPOS, PAR_ROW_ADR, PAR_ROW_NUM, PAR_SENSED, PAR_SPROCKET,
                     PAR_STATE_NUM, PAR_SUBTREEMASS, PAR_SUFFIX, PAR_TIMESTEP, state_blocks, PAR_CONTACT_ADR,
                     PAR_CONTACT_NUM, PAR_KERNEL_ADR, PAR_NOSE_GEOM, PAR_WHEEL_ADR, WHEEL_BODY, WHEEL_DOF, WHEEL_GEOM,
                     WHEEL_QPOS, WHEEL_ROW, PAR_SENSOR_Z)

_lib = library()
_lib.mj_copyModel.restype = ctypes.c_void_p
_lib.mj_copyModel.argtypes = (ctypes.c_void_p, ctypes.c_void_p)
_busy = threading.local()
errors: dict[str, str] = {}
"""Why packing failed, by instance name (the callbacks cannot report text; ``status`` shows it)."""


USERDATA_KEY = "userdata"
"""The key in ``<p>tf_options`` (a vehicle without the plugin) of its state's offset in
``userdata``; ``nstate`` beside it is the state's size, as in the plugin's config."""


def options_words(model: mujoco.MjModel, prefix: str) -> dict[str, str]:
    """The ``key=value`` words of the vehicle's ``<p>tf_options`` ({} if it has none)."""
    k = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_TEXT, prefix + OPTIONS_SUFFIX)
    if k < 0:
        return {}
    adr = int(model.text_adr[k])
    words = bytes(model.text_data[adr:adr + int(model.text_size[k])]).rstrip(b"\0").decode().split()
    return dict(w.split("=", 1) for w in words if "=" in w)


def options_of(model: mujoco.MjModel, prefix: str) -> Options:
    """The kernel options of the vehicle under ``prefix``: its plugin instance's config attributes,
    or for a vehicle without the plugin its custom text ``<p>tf_options`` (``key=value`` words);
    an absent one is Options' default."""
    instance = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_PLUGIN, prefix + INSTANCE_SUFFIX)
    if instance >= 0:
        start = int(model.plugin_attradr[instance])
        raw = bytes(np.asarray(model.plugin_attr[start:], np.uint8)).split(b"\0")[:len(CONFIG)]
        given = {name: raw[slot].decode() for slot, name in enumerate(OPTION_KEYS) if raw[slot]}
    else:
        given = options_words(model, prefix)
    kinds = {"history": float, "slip": str, "slip_speed_eps": float, "load_iterations": int}
    return Options(**{k: kinds[k](v) for k, v in given.items() if k in kinds})


def options_text(options: dict) -> str:
    """``<p>tf_options`` for the options given (None: the default, left out)."""
    return " ".join(f"{k}={v}" for k, v in options.items() if v is not None)


def parameter_block(model: mujoco.MjModel, prefix: str, options: Options, sensed: bool = True) -> np.ndarray:
    """The contents of ``<p>tf_par`` for the vehicle under ``prefix`` of a compiled model: the
    header (``layout.PAR_*``), then ``physics.packing.pack``. ``sensed``: the force stage keeps the
    output row (the vehicle has the plugin sensor, or no plugin: the debug path reads the row)."""
    decl = read_vehicle(model, prefix)
    dt = float(model.opt.timestep)
    par, _ = vehicle_parameters(model, decl, decl.terrain, options, dt, implicit_integrator(model))
    wheels = _wheel_rows(model, decl)
    head = np.zeros(PAR_HEADER)
    head[PAR_FORMAT] = FORMAT
    head[PAR_TIMESTEP] = dt
    head[PAR_GRAVITY:PAR_GRAVITY + 3] = model.opt.gravity
    head[PAR_SUBTREEMASS] = model.body_subtreemass[decl.hull]
    head[PAR_HULL_MASS] = model.body_mass[decl.hull]
    head[PAR_HULL_IZ] = model.body_inertia[decl.hull][2]
    head[[PAR_NQ, PAR_NV, PAR_NU, PAR_NBODY]] = model.nq, model.nv, model.nu, model.nbody
    head[PAR_HULL] = decl.hull
    head[PAR_BODY] = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, prefix + FORCE_BODY_SUFFIX)
    if decl.body3d is None:
        head[PAR_QPOS:PAR_QPOS + 3] = decl.qpos
        head[PAR_DOF:PAR_DOF + 3] = decl.dof
    else:
        head[PAR_QPOS:PAR_QPOS + 3] = decl.body3d.free_qpos[0], -1, -1
        head[PAR_DOF:PAR_DOF + 3] = decl.body3d.free_dof[0], -1, -1
        head[PAR_NOSE_GEOM:PAR_NOSE_GEOM + len(NOSE_NAMES)] = decl.body3d.noses
    head[PAR_ACTUATOR:PAR_ACTUATOR + 2] = decl.actuators
    head[PAR_SPROCKET:PAR_SPROCKET + 2] = decl.sprockets
    three_d = decl.body3d is not None
    row_num = outputs.column_count(wheels_num(par, 0), wheels_num(par, 1), three_d)
    history_num, cache_num = history.state_size(par), history.cache_size(par)
    contact_num = wheels.shape[0] + len(NOSE_NAMES) if three_d else 0
    row_adr, history_adr, cache_adr, contact_adr, state_num = state_blocks(row_num, history_num, cache_num,
                                                                           contact_num)
    head[PAR_ROW_ADR], head[PAR_ROW_NUM] = row_adr, row_num
    head[PAR_HISTORY_ADR], head[PAR_HISTORY_NUM] = history_adr, history_num
    head[PAR_CACHE_ADR], head[PAR_CACHE_NUM] = cache_adr, cache_num
    head[PAR_CONTACT_ADR], head[PAR_CONTACT_NUM] = contact_adr, contact_num
    head[PAR_STATE_NUM] = state_num
    head[PAR_DIAG_NUM] = diag_size(par)
    head[PAR_SENSED] = sensed
    sensor = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, prefix + "sensor")
    if sensor >= 0 and decl.body3d is not None:         # the hull frame's origin is the CoG
        head[PAR_SENSOR_Z] = model.site_pos[sensor][2]
    head[PAR_WHEEL_ADR] = PAR_HEADER
    head[PAR_KERNEL_ADR] = PAR_HEADER + wheels.size
    return np.concatenate([head, wheels.ravel(), par])


def _wheel_rows(model: mujoco.MjModel, decl) -> np.ndarray:
    """The 3-D hull's WHEEL_* rows (one per road wheel, right track first; none for the planar
    hull). The ground geoms' own terrains (``tf_ground_<geom>``) are checked here
    (``mj.ground.terrains`` raises for a bad one) and read by the force stage from the model."""
    gear = decl.body3d
    if gear is None:
        return np.zeros((0, WHEEL_ROW))
    terrains(model)
    wheels = np.zeros((gear.wheels, WHEEL_ROW))
    wheels[:, WHEEL_BODY] = gear.wheel_body
    wheels[:, WHEEL_GEOM] = gear.wheel_geom
    wheels[:, WHEEL_DOF] = gear.wheel_dof
    wheels[:, WHEEL_QPOS] = gear.wheel_qpos
    return wheels


def instance_name(model: mujoco.MjModel, instance: int) -> str:
    start = int(model.name_pluginadr[instance])
    return model.names[start:model.names.index(b"\0", start)].decode()


def _block(model: mujoco.MjModel, prefix: str) -> tuple[int, np.ndarray]:
    """The numeric ``<p>tf_par`` of the vehicle under ``prefix`` and its contents packed from
    ``model``; ValueError (DeclarationError, a bad option, a size that does not fit) says why not."""
    k = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_NUMERIC, prefix + PAR_SUFFIX)
    if k < 0:
        raise ValueError(f"no <numeric name=\"{prefix + PAR_SUFFIX}\"> (declare the vehicle with "
                         f"trackforce.mj.plugin.attach)")
    instance = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_PLUGIN, prefix + INSTANCE_SUFFIX)
    sensed = instance < 0 or bool(np.any(model.sensor_plugin == instance))
    block = parameter_block(model, prefix, options_of(model, prefix), sensed)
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
        k, block = _block(model, name[:-len(INSTANCE_SUFFIX)])
    except ValueError as e:
        errors[name] = str(e)
        return
    ctypes.memmove(numeric_data + 8 * int(model.numeric_adr[k]), block.ctypes.data, 8 * block.size)
    errors.pop(name, None)


def pack(model: mujoco.MjModel, prefix: str = "") -> None:
    """Pack the vehicle's parameters into ``model`` now (e.g. after writing its ``tf_terrain``;
    a vehicle without the plugin: before the debug path steps it); raises ValueError saying why
    they cannot be (``refresh`` records that instead, for ``status``). Thread-safe for distinct
    models: nothing global is read or written."""
    k, block = _block(model, prefix)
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
