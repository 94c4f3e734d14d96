"""The named layouts the engine plugin shares between Python and its callbacks.

Three blocks, each declared once as a tuple of names from which the slot numbers are derived:

* ``Par``: the header of the model's custom numeric ``<p>tf_par`` (float64): the signature of
  the model the parameters were packed for, the vehicle's addresses in that model, the sizes of
  the plugin state and scratch; the packed kernel parameters (``physics.packing.pack``) follow.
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
FORMAT = 1.0
"""``Par.FORMAT`` of parameters packed by this version (0: not packed yet)."""

Par = slots("Par", [
    "FORMAT",                   # FORMAT when packed, else 0
    "TIMESTEP", "GX", "GY", "GZ",   # signature: opt.timestep [s], opt.gravity [m/s^2]
    "SUBTREEMASS", "HULL_MASS", "HULL_IZ",   # signature: the hull's subtree mass, mass [kg], inertia about z [kg m^2]
    "NQ", "NV", "NU", "NBODY",  # signature: sizes of the model packed for
    "HULL", "BODY",             # body ids: the hull and the force body
    "QX", "QY", "QYAW",         # qpos addresses of slide_x, slide_y, yaw
    "DX", "DY", "DYAW",         # dof addresses of the same joints
    "ACT_RIGHT", "ACT_LEFT",    # actuator ids of track_right, track_left
    "SPROCKET_RIGHT", "SPROCKET_LEFT",   # dof addresses of the sprockets (-1: kinematic tracks)
    "ROW_NUM",                  # output row doubles (physics.outputs.column_count)
    "HISTORY_NUM", "CACHE_NUM", "DIAG_NUM",   # history doubles, cache int32s, scratch doubles
    "STATE_NUM",                # plugin_state doubles the instance needs
    "SENSED",                   # 1 if the instance has a sensor (the output row is kept), else 0
])
PAR_HEADER = len(Par)

State = slots("State", [
    "STATUS",                   # a Status
    "NUMERIC",                  # id of <p>tf_par found at the last evaluation (a search hint)
])
STATE_HEADER = len(State)

Config = slots("Config", ["history", "slip", "slip_speed_eps", "load_iterations", "nstate", "noutput"])
"""``nstate`` and ``noutput`` (the sensor's dimension) are sizes that ``attach`` writes: MuJoCo asks
for them while compiling, before the model's numerics exist."""
SENSOR_SUFFIX = "tf_outputs"
"""The plugin sensor ``<p>tf_outputs``: the output row, then the plugin's Status."""

Status = slots("Status", [
    "NOT_EVALUATED",            # no evaluation since the state was made or reset
    "OK",
    "ROLLOVER",                 # a track carried no load for step.ROLLOVER_TIME (forces still applied)
    "DIVERGED",                 # the state or the forces diverged: no force applied
    "NO_PARAMETERS",            # no <p>tf_par numeric for the instance: no force
    "STALE_PARAMETERS",         # tf_par was packed for another model (time step, mass, sizes): no force
    "STATE_TOO_SMALL",          # plugin_state is smaller than the parameters need: no force
    "NO_STACK",                 # the mjData stack has no room for the scratch: no force
])


def state_num(row_num: int, history_num: int, cache_num: int) -> int:
    """plugin_state doubles of one instance: the head, the output row, the history, the cache
    (int32, two per double)."""
    return STATE_HEADER + row_num + history_num + (cache_num + 1) // 2
