"""trackforce as a MuJoCo engine plugin: the track forces inside ``mj_step`` itself.

    import trackforce                       # registers the plugin (plugin.register, idempotent)
    from trackforce.mj import plugin
    trackforce.add_vehicle(spec, "paper", prefix="a/")   # calls plugin.attach(spec, "a/", ...)
    model = spec.compile(); data = mujoco.MjData(model)
    data.ctrl[:] = 3.0                      # track speeds [m/s]: set before mj_step
    mujoco.mj_step(model, data, nstep=1000)
    plugin.status(model, data, "a/")        # "a/tf_plugin: OK"

Modules: ``registration`` (``register``), ``declare`` (``attach``, ``without_plugin``,
``output_columns``), ``params`` (the parameters stored in the model; ``pack``, ``refresh``), ``callbacks``
(the compiled callbacks), ``checks`` (theirs: may the vehicle get a force?), ``layout`` (named
slots shared by all of them), ``fields`` and ``mjplugin`` (MuJoCo's struct layouts, from the
installed package), ``watch`` (what the packed parameters depend on in the model), ``report``
(``status``, ``status_code``).

A vehicle's status is one number everywhere (``Status``: the sensor's last value, the row's
``status`` column, ``status_code``): 0 OK, 1 ROLLOVER, 2 DIVERGED, 3 UNEVEN (a planar hull touches
a slope or a step: forces still applied, MuJoCo's log says it once; ``uneven``), 4 PENDING, and
from 5 on the refusals, in which the model keeps the vehicle from any force (each also one line in MuJoCo's
log, once per model): UNPACKED, STALE (the model changed after packing: ``refresh`` or a new
MjData packs it again), INVALID, GRAVITY, UNDERSIZED, NOSTACK, SKIPPED.
"""

from .declare import attach, detach, output_columns, plugin_sizes, without_plugin
from .layout import Status
from .params import pack, refresh
from .registration import register, registered
from .report import status, status_code
from .state import history_state, packed, slip_speed_eps

__all__ = ["Status", "attach", "detach", "history_state", "output_columns", "pack", "packed", "plugin_sizes", "refresh",
           "register", "registered", "slip_speed_eps", "status", "status_code", "without_plugin"]
