"""The named layouts the engine plugin shares between Python and its callbacks.

Three blocks, each declared once as a tuple of names from which the slot numbers are derived:

* ``Par``: the header of the model's custom numeric ``<p>tf_par`` (float64): the signature of
  the model the parameters were packed for, the vehicle's addresses in that model, the sizes of
  the plugin state and scratch; the packed kernel parameters (``physics.packing.pack``) follow,
  then the watch list (``WATCHED``): every other model value the packing read, as it was.
* ``State``: the head of the instance's ``plugin_state`` (float64): status and bookkeeping; then
  the outputs of the last evaluation (the SCENARIO.md row of ``physics.outputs.write_row``, which
  the plugin's sensor reports), the track history (``history.state_size`` doubles) and its int32
  cache (``history.cache_size`` int32s, stored two per double).
* ``Config``: the plugin's MJCF config attributes (``<config key=... value=.../>``), in order.
"""

from __future__ import annotations

from collections import namedtuple



def slots(kind: str, names: list[str]):
    """A named tuple whose fields are ``names`` and whose values are their slot numbers 0, 1, ...
    (numba reads it as a constant: ``Par.TIMESTEP`` compiles to an integer)."""
    return namedtuple(kind, names)(*range(len(names)))


PLUGIN_NAME = "trackforce.tracks"
INSTANCE_SUFFIX = "tf_plugin"
"""A vehicle's plugin instance is named ``<p>tf_plugin``; its parameters are ``<p>tf_par``."""
PAR_SUFFIX = "tf_par"
FORCE_BODY_SUFFIX = "tf_force"
"""The jointless child of ``<p>hull`` at its CoM whose ``xfrc_applied`` row the plugin writes."""
FORMAT = 2.0
"""``Par.FORMAT`` of parameters packed by this version (0: not packed yet)."""

Par = slots("Par", [
    "FORMAT",                   # FORMAT when packed, else 0
    "REFUSED",                  # 0: the parameters follow; else the Status the packing refused with
    "WARNED",                   # the Status last written to MuJoCo's log for this model (0: none)
    "TIMESTEP", "GX", "GY", "GZ", "INTEGRATOR",   # signature: opt.timestep [s], opt.gravity [m/s^2], opt.integrator
    "NQ", "NV", "NU", "NBODY", "NSITE", "NNUMERICDATA",   # signature: sizes of the model packed for
    "HULL", "BODY",             # body ids: the hull and the force body
    "QX", "QY", "QYAW",         # qpos addresses of slide_x, slide_y, yaw
    "DX", "DY", "DYAW",         # dof addresses of the same joints
    "ACT_RIGHT", "ACT_LEFT",    # actuator ids of track_right, track_left
    "SPROCKET_RIGHT", "SPROCKET_LEFT",   # dof addresses of the sprockets (-1: kinematic tracks)
    "ROW_NUM",                  # output row doubles (physics.outputs.column_count)
    "HISTORY_NUM", "CACHE_NUM", "DIAG_NUM",   # history doubles, cache int32s, scratch doubles
    "STATE_NUM",                # plugin_state doubles the instance needs
    "SENSED",                   # 1 if the instance has a sensor (the output row is kept), else 0
    "WATCH_ADR", "WATCH_NUM",   # the watch list: offset in the block, spans (see WATCHED)
    "WATCH_VALUES", "WATCH_END",   # its values; the end of its last span in the model's buffer [bytes]
])
PAR_HEADER = len(Par)

State = slots("State", [
    "STATUS",                   # a Status
    "NUMERIC",                  # id of <p>tf_par found at the last evaluation (a search hint)
    "WARNED",                   # the Status last written to MuJoCo's log for a model without tf_par
    "LAYOUT",                   # Par.HISTORY_NUM of the packing the history was kept for (another: rebuilt)
    "FORCED",                   # 1 + the body id whose xfrc_applied row the last evaluation wrote (0: none)
])
STATE_HEADER = len(State)

Config = slots("Config", ["history", "slip", "slip_speed_eps", "load_iterations", "nstate", "noutput"])
"""``nstate`` and ``noutput`` (the sensor's dimension) are sizes that ``attach`` writes: MuJoCo asks
for them while compiling, before the model's numerics exist."""
SENSOR_SUFFIX = "tf_outputs"
"""The plugin sensor ``<p>tf_outputs``: the output row, then the plugin's Status."""

Status = slots("Status", [
    "OK",                       # forces applied (the status column's 0, physics.step.STATUS_OK)
    "ROLLOVER",                 # a track carried no load for step.ROLLOVER_TIME: forces still applied
    "DIVERGED",                 # the state or the forces diverged: no force
    "PENDING",                  # not evaluated since the MjData was made or reset
    # No force, for a reason in the model (MuJoCo's log says it once per model):
    "UNPACKED",                 # no <p>tf_par, or never packed (declare the vehicle with attach)
    "STALE",                    # the model changed after packing (refresh(model) or a new MjData packs again)
    "INVALID",                  # the packing refused a value of the model (status() names it)
    "GRAVITY",                  # gravity does not point down: a planar hull cannot follow it
    "UNDERSIZED",               # plugin_state is smaller than the parameters need
    "NOSTACK",                  # the mjData stack has no room for the scratch
    "SKIPPED",                  # the model's <option><flag> skip the vehicle's force stage
])
"""A vehicle's status: the plugin state's ``State.STATUS``, the last value of the sensor and the
``status`` column of its row, one number everywhere (0, 1, 2 are the kernel's own)."""
REFUSALS = tuple(range(Status.UNPACKED, len(Status)))
"""The statuses in which the model keeps the plugin from applying any force."""

WATCHED = (
    # (mjModel array, its count field, values per element): what the packing reads from the
    # model beyond the Par signature; packed blocks keep these values and compute compares them
    # (every count field but nnumericdata and nsite is also in the signature)
    ("numeric_data", "nnumericdata", 1),   # the vehicle's tf_* numerics (terrain, geometry)
    ("body_mass", "nbody", 1), ("body_inertia", "nbody", 3), ("body_ipos", "nbody", 3),
    ("body_iquat", "nbody", 4), ("body_pos", "nbody", 3), ("body_quat", "nbody", 4),
    ("site_pos", "nsite", 3), ("site_size", "nsite", 3),   # shoes and sensor
    ("qpos0", "nq", 1), ("dof_armature", "nv", 1),         # the planar joints; the sprockets
    ("actuator_gear", "nu", 6), ("actuator_biasprm", "nu", 10),   # the track actuators (servo gain)
)
"""The watch list of a block: ``WATCH_NUM`` spans (field index in WATCHED, byte offset of its first
value in the model's ``buffer``, count) of three doubles each from ``WATCH_ADR``, then the
``WATCH_VALUES`` values, in span order, compared bit for bit."""
WATCH_SPAN = 3


def state_num(row_num: int, history_num: int, cache_num: int) -> int:
    """plugin_state doubles of one instance: the head, the output row, the history, the cache
    (int32, two per double)."""
    return STATE_HEADER + row_num + history_num + (cache_num + 1) // 2
