"""Where a vehicle's parameters and state live in a compiled model and its data, from Python.

The force stage (``force``) reads them through raw pointers; these are the same blocks as numpy
views, for the readers (``Tracks``, ``status``, ``history_state``) and the debug path:

* ``parameters(model, prefix)``: the vehicle's ``<p>tf_par`` (its ``layout.PAR_*`` header, then
  the packed kernel parameters);
* ``vehicle_state(model, data, prefix)``: its state (``layout.ST_*`` and the blocks the header
  names): the plugin instance's ``plugin_state``, or for a vehicle without the plugin its place
  in ``userdata`` (``<p>tf_options``' ``userdata=`` offset, ``attach(..., plugin=False)``).
"""

from __future__ import annotations

import mujoco
import numpy as np

from ...physics.layout import P_VEPS
from .layout import (INSTANCE_SUFFIX, PAR_HEADER, PAR_HISTORY_ADR, PAR_HISTORY_NUM, PAR_ROW_ADR, PAR_ROW_NUM,
                     PAR_STATE_NUM, PAR_SUFFIX, ST_STATUS, Status)
from .params import USERDATA_KEY, options_words


def has_plugin(model: mujoco.MjModel, prefix: str = "") -> bool:
    """Whether the vehicle under ``prefix`` has the engine plugin (else the debug path steps it)."""
    return mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_PLUGIN, prefix + INSTANCE_SUFFIX) >= 0


def parameters(model: mujoco.MjModel, prefix: str = "") -> np.ndarray:
    """The vehicle's ``<p>tf_par`` (a view: all zeros until packed)."""
    k = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_NUMERIC, prefix + PAR_SUFFIX)
    if k < 0:
        raise KeyError(f"the model has no numeric {prefix + PAR_SUFFIX!r} (declare the vehicle with "
                       f"trackforce.add_vehicle or trackforce.mj.plugin.attach)")
    adr = int(model.numeric_adr[k])
    return model.numeric_data[adr:adr + int(model.numeric_size[k])]


def packed(model: mujoco.MjModel, prefix: str = "") -> np.ndarray:
    """The kernel parameters packed into the vehicle's ``<p>tf_par`` (``physics.packing.pack``'s
    layout; a view, all zeros before they were packed)."""
    return parameters(model, prefix)[PAR_HEADER:]


def vehicle_state(model: mujoco.MjModel, data: mujoco.MjData, prefix: str = "") -> np.ndarray:
    """The vehicle's state in ``data`` (a view)."""
    instance = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_PLUGIN, prefix + INSTANCE_SUFFIX)
    if instance >= 0:
        adr, num = int(model.plugin_stateadr[instance]), int(model.plugin_statenum[instance])
        return data.plugin_state[adr:adr + num]
    words = options_words(model, prefix)
    if USERDATA_KEY not in words:
        raise KeyError(f"vehicle {prefix or '(no prefix)'} has neither the engine plugin nor a state in userdata "
                       f"(declare it with trackforce.add_vehicle)")
    adr = int(words[USERDATA_KEY])
    return data.userdata[adr:adr + int(parameters(model, prefix)[PAR_STATE_NUM])]


def status_name(model: mujoco.MjModel, data: mujoco.MjData, prefix: str = "") -> str:
    """The name of the vehicle's last ``layout.Status``."""
    return Status._fields[int(vehicle_state(model, data, prefix)[ST_STATUS])]


def row(model: mujoco.MjModel, data: mujoco.MjData, prefix: str = "") -> np.ndarray:
    """The SCENARIO.md row the force stage kept at the vehicle's last evaluation (a view)."""
    head = parameters(model, prefix)
    adr = int(head[PAR_ROW_ADR])
    return vehicle_state(model, data, prefix)[adr:adr + int(head[PAR_ROW_NUM])]


def history_state(model: mujoco.MjModel, data: mujoco.MjData, prefix: str = "") -> np.ndarray:
    """The vehicle's track history (``physics.history``'s state, slots ``physics.layout.S_*``)
    inside its state: a view, for inspection (e.g. ``S_COUNT``, the steps committed)."""
    head = parameters(model, prefix)
    adr = int(head[PAR_HISTORY_ADR])
    return vehicle_state(model, data, prefix)[adr:adr + int(head[PAR_HISTORY_NUM])]


def slip_speed_eps(model: mujoco.MjModel, prefix: str = "") -> float:
    """v_eps [m/s] the vehicle's parameters were packed with (its default: ``Tracks.info``)."""
    return float(packed(model, prefix)[P_VEPS])
