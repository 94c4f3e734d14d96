"""The layouts a vehicle has in a MuJoCo model, declared once by name (``physics.named.Fields``).

A vehicle in a compiled model is found through one address layout, the header of its custom
numeric ``<p>tf_par`` (float64): the engine plugin's callbacks and the debug path
(``mj.debug``) read its inputs and write its outputs through it alike (``force``).

* ``PAR_*``: the header of ``<p>tf_par``: the signature of the model the parameters were packed
  for (``checks.parameters_fit`` checks it, with the watch list ``WATCHED``: every other model
  value the packing read, kept at the block's end), the vehicle's addresses in that model (bodies,
  joints, actuators), the vehicle state's blocks (``PAR_ROW_*``, ``PAR_HISTORY_*``,
  ``PAR_CACHE_*``: offsets in the state, as MuJoCo keeps ``*_adr``/``*_num`` in its models) and
  the scratch size; the packed kernel parameters (``physics.packing.pack``) follow at
  ``PAR_HEADER``.
* The vehicle's state (float64; in the plugin instance's ``plugin_state``, or in ``userdata`` on
  the debug path): ``ST_*`` (status and a search hint), then the blocks named in its ``tf_par``:
  the SCENARIO.md row of the last evaluation (``physics.outputs.write_row``), the track history
  (``physics.history``) and its int32 search hints (two per double).
* The plugin sensor ``<p>tf_outputs``: the row, then the plugin's ``Status`` (``sensor_size``).
* ``CONFIG``: the plugin's MJCF config attributes (``<config key=... value=.../>``), in order.
"""

from __future__ import annotations

from collections import namedtuple

from ...physics.named import Fields

PLUGIN_NAME = "trackforce.tracks"
INSTANCE_SUFFIX = "tf_plugin"
"""A vehicle's plugin instance is named ``<p>tf_plugin``; its parameters are ``<p>tf_par``."""
PAR_SUFFIX = "tf_par"
FORCE_BODY_SUFFIX = "tf_force"
"""The jointless child of ``<p>hull`` at its CoM whose ``xfrc_applied`` row the force stage writes."""
SENSOR_SUFFIX = "tf_outputs"
"""The plugin sensor ``<p>tf_outputs``: the output row, then the plugin's Status."""
OPTIONS_SUFFIX = "tf_options"
"""A vehicle without the plugin keeps its options (``CONFIG``'s keys) in the custom text
``<p>tf_options``, as ``key=value`` words."""
FORMAT = 3.0
"""``PAR_FORMAT`` of parameters packed by this version (0: not packed yet)."""

_par = Fields()
PAR_FORMAT = _par.add()          # FORMAT when packed, else 0
PAR_REFUSED = _par.add()         # 0: the parameters follow; else the Status the packing refused with
PAR_WARNED = _par.add()          # the Status last written to MuJoCo's log for this model (0: none)
PAR_TIMESTEP = _par.add()        # signature: opt.timestep [s]
PAR_GRAVITY = _par.add(3)        # signature: opt.gravity [m/s^2]
PAR_INTEGRATOR = _par.add()      # signature: opt.integrator
PAR_NQ = _par.add()              # signature: sizes of the model packed for
PAR_NV = _par.add()
PAR_NU = _par.add()
PAR_NBODY = _par.add()
PAR_NSITE = _par.add()
PAR_NNUMERICDATA = _par.add()
PAR_HULL = _par.add()            # body id of the hull
PAR_BODY = _par.add()            # body id of the force body (its xfrc_applied row is the vehicle's)
PAR_QPOS = _par.add(3)           # qpos addresses of slide_x, slide_y, yaw (the 3-D hull: its free joint's first)
PAR_DOF = _par.add(3)            # dof addresses of the same joints (the 3-D hull: its free joint's first)
PAR_ACTUATOR = _par.add(2)       # actuator ids of track_right, track_left
PAR_SPROCKET = _par.add(2)       # dof addresses of the sprockets (-1: kinematic tracks)
PAR_ROW_ADR = _par.add()         # the state's blocks: the output row (physics.outputs.column_count)
PAR_ROW_NUM = _par.add()
PAR_HISTORY_ADR = _par.add()     # the track history (physics.history.state_size doubles)
PAR_HISTORY_NUM = _par.add()
PAR_CACHE_ADR = _par.add()       # its search hints (physics.window.cache_size int32s, two per double)
PAR_CACHE_NUM = _par.add()
PAR_STATE_NUM = _par.add()       # doubles of the whole state
PAR_DIAG_NUM = _par.add()        # doubles of the evaluation's scratch (physics.layout.diag_size)
PAR_SENSED = _par.add()          # 1 if the vehicle has the plugin sensor (the row is kept), else 0
PAR_KERNEL_ADR = _par.add()      # offset in tf_par of the packed kernel parameters (physics.packing.pack)
PAR_WHEEL_ADR = _par.add()       # the 3-D hull: offset in tf_par of its WHEEL_* rows (one per road wheel)
PAR_NOSE_GEOM = _par.add(4)      # the 3-D hull: geom ids of its noses (physics.params.NOSE_NAMES' order)
PAR_CONTACT_ADR = _par.add()     # the 3-D hull: the state's block of CONTACT rows (the wheels', then the noses')
PAR_CONTACT_NUM = _par.add()     # and their count
PAR_SENSOR_Z = _par.add()        # hull-frame z of the sensor site [m] (its x, y: the kernel's P_SENSOR)
PAR_STATUS_COLUMN = _par.add()   # index of the status column in the row (physics.outputs.column_names)
PAR_WATCH_ADR = _par.add()       # offset in tf_par of the watch list (WATCHED): its spans, then their values
PAR_WATCH_NUM = _par.add()       # its spans
PAR_WATCH_VALUES = _par.add()    # its values
PAR_WATCH_END = _par.add()       # [bytes] the end of its last span in the model's buffer
PAR_HEADER = _par.size

_wheel = Fields()
WHEEL_BODY = _wheel.add()        # body id of the road wheel
WHEEL_GEOM = _wheel.add()        # geom id of its sphere
WHEEL_DOF = _wheel.add()         # dof address of its suspension slide
WHEEL_QPOS = _wheel.add()        # qpos address of the slide (its deflection)
WHEEL_ROW = _wheel.size

_contact = Fields()
CR_LOAD = _contact.add()         # normal force of the last constraint solve, summed over the contacts [N]
CR_C = _contact.add(3)           # force-weighted mean contact point, hull frame [m]
CR_N = _contact.add(3)           # force-weighted mean normal out of the ground, hull frame (normalised)
CR_GEOM = _contact.add()         # the other geom of the strongest contact, -1: none
CR_TERRAIN = _contact.add()      # that geom's own terrain: the id of its numeric tf_ground_<geom>, -1: the vehicle's
CONTACT_ROW = _contact.size
"""A row of the 3-D hull's contact block in the state, written once per step by the plugin's
``advance`` (``contacts``) and read by the next step's force stage (MODEL.md section 13: the
normal loads of the last constraint solve, a one-step lag)."""

_st = Fields()
ST_STATUS = _st.add()            # a Status
ST_NUMERIC = _st.add()           # id of <p>tf_par found at the last evaluation (a search hint)
ST_CONTACTS = _st.add()          # the 3-D hull: 1 once a step's constraint solve filled the contact rows
ST_WARNED = _st.add()            # the Status last written to MuJoCo's log for a model without tf_par
ST_LAYOUT = _st.add()            # PAR_HISTORY_NUM of the packing the history was kept for (another: rebuilt)
ST_FORCED = _st.add()            # 1 + the body id whose xfrc_applied row the last evaluation wrote (0: none)
ST_UNEVEN_GEOM = _st.add()       # a planar hull: 1 + the geom of its first contact on uneven ground (0: none yet)
ST_UNEVEN_TIME = _st.add()       # the data's time of that contact [s]
ST_HEADER = _st.size


def state_blocks(row_num: int, history_num: int, cache_num: int, contact_num: int = 0) -> tuple[int, int, int, int, int]:
    """(row_adr, history_adr, cache_adr, contact_adr, state_num) of a vehicle's state: ST_HEADER
    doubles, the output row, the history, the cache (int32, two per double), the contact rows
    (the 3-D hull's ``contact_num`` rows of CONTACT_ROW)."""
    row_adr = ST_HEADER
    history_adr = row_adr + row_num
    cache_adr = history_adr + history_num
    contact_adr = cache_adr + (cache_num + 1) // 2
    return row_adr, history_adr, cache_adr, contact_adr, contact_adr + CONTACT_ROW * contact_num


def sensor_status(row_num: int) -> int:
    """Index of the status in the plugin sensor's values: after the row of ``row_num`` values."""
    return row_num


def sensor_size(row_num: int) -> int:
    """Values of the plugin sensor: the row, then the status (``sensor_status``)."""
    return sensor_status(row_num) + 1


CONFIG = ("history", "slip", "slip_speed_eps", "load_iterations", "nstate", "noutput")
"""The config attributes, in MuJoCo's order. ``nstate`` and ``noutput`` (the sensor's dimension)
are sizes that ``attach`` writes: MuJoCo asks for them while compiling, before the model's
numerics exist; the others are the kernel options (``physics.Options``)."""
CONFIG_NSTATE = CONFIG.index("nstate")
CONFIG_NOUTPUT = CONFIG.index("noutput")
OPTION_KEYS = CONFIG[:CONFIG_NSTATE]


def codes(kind: str, names: list[str]):
    """An enumeration that numba reads as constants: a named tuple whose fields are ``names`` and
    whose values are 0, 1, ... (``Status.OK`` compiles to an integer; ``Status._fields[code]``
    is a code's name)."""
    return namedtuple(kind, names)(*range(len(names)))


Status = codes("Status", [
    "OK",                       # forces applied (the status column's 0, physics.step.STATUS_OK)
    "ROLLOVER",                 # a track carried no load for step.ROLLOVER_TIME: forces still applied
    "DIVERGED",                 # the state or the forces diverged: no force
    "UNEVEN",                   # a planar hull touches a slope or a step (``uneven``): forces still applied
    "PENDING",                  # not evaluated since the MjData was made or reset
    # No force, for a reason in the model (MuJoCo's log says it once per model):
    "UNPACKED",                 # no <p>tf_par, or never packed (declare the vehicle with attach)
    "STALE",                    # the model changed after packing (refresh(model) or a new MjData packs again)
    "INVALID",                  # the packing refused a value of the model (status() names it)
    "GRAVITY",                  # gravity does not point down: a planar hull cannot follow it
    "UNDERSIZED",               # the state is smaller than the parameters need
    "NOSTACK",                  # the mjData stack has no room for the scratch
    "SKIPPED",                  # the model's <option><flag> skip the vehicle's force stage
])
"""A vehicle's status: the state's ``ST_STATUS``, the last value of the sensor and the ``status``
column of its row, one number everywhere (0, 1, 2 are the kernel's own; OK, ROLLOVER and UNEVEN
apply force, DIVERGED and the REFUSALS do not)."""
REFUSALS = tuple(range(Status.UNPACKED, len(Status)))
"""The statuses in which the model keeps the force stage from applying any force."""

WATCHED = (
    # (mjModel array, its count field, values per element): what the packing reads from the
    # model beyond the PAR_* signature; packed blocks keep these values and the checks compare
    # them (every count field but nnumericdata, nsite and ngeom is also in the signature)
    ("numeric_data", "nnumericdata", 1),   # the vehicle's tf_* numerics (terrain, geometry)
    ("body_mass", "nbody", 1), ("body_inertia", "nbody", 3), ("body_ipos", "nbody", 3),
    ("body_iquat", "nbody", 4), ("body_pos", "nbody", 3), ("body_quat", "nbody", 4),
    ("site_pos", "nsite", 3), ("site_size", "nsite", 3),   # shoes and sensor
    ("qpos0", "nq", 1), ("dof_armature", "nv", 1),         # the planar joints; the sprockets
    ("actuator_gear", "nu", 6), ("actuator_biasprm", "nu", 10),   # the track actuators (servo gain)
    ("geom_quat", "ngeom", 4),             # the 3-D hull's track noses (the direction their belt runs)
)
"""The watch list of a block: ``PAR_WATCH_NUM`` spans (field index in WATCHED, byte offset of its
first value in the model's ``buffer``, count) of ``WATCH_SPAN`` doubles each from
``PAR_WATCH_ADR``, then the ``PAR_WATCH_VALUES`` values, in span order, compared bit for bit."""
WATCH_SPAN = 3
