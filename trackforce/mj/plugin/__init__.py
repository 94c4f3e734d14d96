"""trackforce as a MuJoCo engine plugin: the track forces inside ``mj_step`` itself.

    import trackforce                       # registers the plugin (plugin.register, idempotent)
    from trackforce.mj import plugin
    trackforce.add_vehicle(spec, "paper", prefix="a/")   # calls plugin.attach(spec, "a/", ...)
    model = spec.compile(); data = mujoco.MjData(model)
    data.ctrl[:] = 3.0                      # track speeds [m/s]: set before mj_step
    mujoco.mj_step(model, data, nstep=1000)
    plugin.status(model, data, "a/")        # "a/tf_plugin: OK: ok"

Modules: ``registration`` (``register``), ``declare`` (``attach``, ``without_plugin``,
``output_columns``), ``params`` (the parameters stored in the model; ``pack``, ``refresh``), ``callbacks``
(the compiled callbacks), ``layout`` (named slots shared by all of them), ``fields`` and
``mjplugin`` (MuJoCo's struct layouts, from the installed package), ``report`` (``status``).
"""

from .declare import attach, detach, output_columns, plugin_sizes, without_plugin
from .params import pack, refresh
from .registration import register, registered
from .report import status
from .state import history_state, packed, slip_speed_eps

__all__ = ["attach", "detach", "history_state", "output_columns", "pack", "packed", "plugin_sizes", "refresh", "register", "registered",
           "slip_speed_eps", "status", "without_plugin"]
