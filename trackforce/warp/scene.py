"""The scene a Warp batch runs: the spec without the vehicles' engine plugin (MuJoCo Warp cannot
run C plugins), compiled, with each vehicle's model options."""

from __future__ import annotations

import mujoco
import numpy as np

from ..mj import plugin
from ..mj.declare import find_prefixes
from ..mj.plugin.layout import INSTANCE_SUFFIX
from ..mj.plugin.params import instance_name, options_of
from ..physics.params import Options

__all__ = ["bare_model"]


def bare_model(source, options: Options | None = None) -> tuple[mujoco.MjModel, dict[str, Options]]:
    """The compiled scene without the trackforce plugin, and each vehicle's options (``options``,
    else its own: ``mj.plugin.params.options_of``, the ``<p>tf_options`` that ``without_plugin``
    writes from the plugin's config). A compiled model must not have the plugin any more: MuJoCo
    Warp cannot run it."""
    if isinstance(source, mujoco.MjSpec):
        plugin.register()                 # the spec still activates the plugin's extension
        bare = plugin.without_plugin(source)
        bare.nuserdata = int(source.nuserdata)   # no room for Tracks.apply's histories: not used
        model = bare.compile()
        prefixes = find_prefixes(model)
        return model, {p: options or options_of(model, p) for p in prefixes}
    if not isinstance(source, mujoco.MjModel):
        raise TypeError(f"Batch: expected a mujoco.MjSpec or MjModel, got {type(source).__name__}")
    names = [instance_name(source, i) for i in range(source.nplugin)]
    ours = [n for n in names if n.endswith(INSTANCE_SUFFIX)]
    if ours or np.any(source.sensor_plugin >= 0) or np.any(source.body_plugin >= 0):
        raise ValueError(f"Batch: the model still has engine plugin instances ({', '.join(ours or names)}) or "
                         f"their sensors, which MuJoCo Warp cannot run: pass the MjSpec (the batch removes them) "
                         f"or compile trackforce.mj.plugin.without_plugin(spec)")
    return source, {p: options or options_of(source, p) for p in find_prefixes(source)}
