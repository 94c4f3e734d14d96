"""Declaring a vehicle's engine plugin in a spec: ``attach``.

    trackforce.add_vehicle(spec, "paper", prefix="a/")
    attach(spec, "a/", history=5.0)

adds, to a spec that has a trackforce vehicle under ``prefix``, everything the plugin needs, as
plain MJCF that a saved XML keeps:

* ``<extension><plugin plugin="trackforce.tracks"><instance name="<p>tf_plugin">`` with the
  kernel options and the state size as config attributes (``layout.Config``);
* the force body ``<p>tf_force``: a jointless child of ``<p>hull`` at its centre of mass with an
  explicit ``<inertial pos="0 0 0" mass=FORCE_BODY_MASS/>`` (without one MuJoCo puts its CoM at
  twice its offset), holding ``<plugin instance="<p>tf_plugin"/>``. The plugin writes this
  body's ``xfrc_applied`` row, so the hull's own row stays the user's (and the viewer's);
* the custom numeric ``<p>tf_par``, sized for the vehicle's packed parameters, which the plugin
  fills in the compiled model (``params``);
* the plugin sensor ``<p>tf_outputs``: the SCENARIO.md columns of the vehicle at the state
  (``output_columns``), then the plugin's ``layout.Status``, in ``sensordata``.
"""

from __future__ import annotations

import mujoco

from ...physics.params import Options
from .. import declare
from .layout import (FORCE_BODY_SUFFIX, INSTANCE_SUFFIX, OPTION_KEYS, OPTIONS_SUFFIX, PAR_ROW_NUM, PAR_STATE_NUM, PAR_SUFFIX,
                     PLUGIN_NAME, SENSOR_SUFFIX, sensor_size)
from .params import USERDATA_KEY, options_text, parameter_block

FORCE_BODY_MASS = 1e-9
"""[kg] mass of the force body (MuJoCo needs one for a body with an explicit inertial)."""


def attach(spec: mujoco.MjSpec, prefix: str = "", *, history: float | None = None, slip: str | None = None,
           slip_speed_eps: float | None = None, load_iterations: int | None = None, sensor: bool = True,
           sizes: tuple[int, int, int] | None = None, plugin: bool = True) -> str:
    """Give the vehicle under ``prefix`` (added with ``add_vehicle``) what the force stage needs;
    returns the plugin instance's name. Keywords are the kernel options (``physics.Options``; None:
    its default, and for ``slip`` the vehicle's declared ``tf_slip`` first); ``history`` [s] sizes
    the state. ``sensor``: add the sensor ``<p>tf_outputs``
    (``output_columns`` values per step in sensordata; a batch that records sensordata and needs
    only a few values is lighter without it). ``sizes``: the ``plugin_sizes`` of an identical
    vehicle attached before (same shoes, cells, options and time step), which saves the compile
    that measures them and the checks it makes (a wrong size or an unstable setting is then found
    when the parameters are packed: ``pack`` raises, ``status`` says it). ``plugin=False``: no
    plugin instance and no sensor, the options in the custom text ``<p>tf_options`` and the state
    in ``userdata`` (grown for it): the debug path (``mj.debug``), which works without numba's JIT."""
    if spec.numeric(prefix + declare.MARKER) is None:
        raise declare.DeclarationError(f"attach: the spec has no trackforce vehicle with prefix {prefix!r} "
                                       f"(add it with trackforce.add_vehicle first)")
    if spec.numeric(prefix + PAR_SUFFIX) is not None:
        raise ValueError(f"attach: the vehicle {prefix!r} already has the engine plugin")
    if plugin:
        from .registration import register

        if not register():
            raise RuntimeError("attach: the engine plugin is not available (NUMBA_DISABLE_JIT is set)")
    if slip is None:                # the vehicle's own slip model (``tf_slip``), if it declares one
        text = spec.text(prefix + "tf_slip")
        slip = text.data if text is not None else None
    given = {"history": history, "slip": slip, "slip_speed_eps": slip_speed_eps, "load_iterations": load_iterations}
    options = Options(**{k: v for k, v in given.items() if v is not None})
    hull = spec.body(prefix + "hull")
    if hull is None:
        raise declare.DeclarationError(f"attach: missing body {prefix + 'hull'!r}")
    body = hull.add_body(name=prefix + FORCE_BODY_SUFFIX, pos=list(hull.ipos))
    body.explicitinertial = True
    body.ipos = [0.0, 0.0, 0.0]
    body.mass = FORCE_BODY_MASS
    body.inertia = [0.0, 0.0, 0.0]
    if sizes is None:
        # The block's size needs the compiled vehicle; the plugin is not declared yet, so this
        # compile packs nothing of this vehicle.
        block = parameter_block(spec.copy().compile(), prefix, options)
        sizes = (block.size, int(block[PAR_STATE_NUM]), sensor_size(int(block[PAR_ROW_NUM])))
    spec.add_numeric(name=prefix + PAR_SUFFIX, size=sizes[0])
    if not plugin:
        words = {**given, USERDATA_KEY: int(spec.nuserdata), "nstate": sizes[1]}
        spec.add_text(name=prefix + OPTIONS_SUFFIX, data=options_text(words))
        spec.nuserdata = int(spec.nuserdata) + sizes[1]
        return prefix + INSTANCE_SUFFIX
    config = {k: str(v) for k, v in given.items() if v is not None}
    config["nstate"] = str(sizes[1])
    config["noutput"] = str(sizes[2])
    spec.activate_plugin(PLUGIN_NAME)
    instance = spec.add_plugin(name=prefix + INSTANCE_SUFFIX, plugin_name=PLUGIN_NAME, active=True)
    instance.config = config
    body.plugin = instance
    if sensor:
        outputs_sensor = spec.add_sensor(name=prefix + SENSOR_SUFFIX, type=mujoco.mjtSensor.mjSENS_PLUGIN)
        outputs_sensor.plugin = instance
    return prefix + INSTANCE_SUFFIX


def plugin_sizes(spec: mujoco.MjSpec, prefix: str = "") -> tuple[int, int, int]:
    """What ``attach`` sized for the vehicle: ``<p>tf_par`` values, state doubles, sensor values
    (0 without the plugin) (``attach(..., sizes=...)`` of an identical vehicle takes them)."""
    npar = int(spec.numeric(prefix + PAR_SUFFIX).size)
    instance = next((p for p in spec.plugins if p.name == prefix + INSTANCE_SUFFIX), None)
    if instance is None:          # attach(plugin=False): the sizes are in <p>tf_options
        words = dict(w.split("=", 1) for w in spec.text(prefix + OPTIONS_SUFFIX).data.split() if "=" in w)
        return npar, int(words["nstate"]), 0
    return npar, int(instance.config["nstate"]), int(instance.config["noutput"])


def detach(spec: mujoco.MjSpec, prefix: str = "") -> None:
    """Remove what ``attach`` added to the vehicle under ``prefix`` (instance, sensor, force body,
    ``<p>tf_par``), e.g. to attach it again with other options."""
    name = prefix + INSTANCE_SUFFIX
    for sensor in list(spec.sensors):
        if sensor.type == mujoco.mjtSensor.mjSENS_PLUGIN and sensor.plugin.name == name:
            spec.delete(sensor)
    for element in (spec.body(prefix + FORCE_BODY_SUFFIX), spec.numeric(prefix + PAR_SUFFIX),
                    spec.text(prefix + OPTIONS_SUFFIX)):
        if element is not None:
            spec.delete(element)
    for instance in list(spec.plugins):
        if instance.name == name:
            spec.delete(instance)


def output_columns(model: mujoco.MjModel, prefix: str = "") -> list[str]:
    """Names of the values of the sensor ``<p>tf_outputs``: ``Tracks.columns``, then "plugin_status"."""
    return declare.read_vehicle(model, prefix).columns() + ["plugin_status"]


def without_plugin(spec: mujoco.MjSpec) -> mujoco.MjSpec:
    """A copy of ``spec`` with every trackforce plugin instance and its sensor removed: each
    vehicle is left as ``attach(..., plugin=False)`` leaves it (force body and ``tf_par`` as they
    were, its options in ``<p>tf_options``, its state in ``userdata``), so the model is otherwise
    the same: the bare scene to time the plugin against, and the debug path's (``mj.debug``)."""
    bare = spec.copy()
    ours = [p for p in bare.plugins if p.plugin_name == PLUGIN_NAME]
    names = {p.name for p in ours}
    for sensor in list(bare.sensors):
        if sensor.type == mujoco.mjtSensor.mjSENS_PLUGIN and sensor.plugin.name in names:
            bare.delete(sensor)
    for instance in ours:
        prefix = instance.name[:-len(INSTANCE_SUFFIX)]
        words = {k: instance.config[k] for k in OPTION_KEYS if k in instance.config}
        words.update({USERDATA_KEY: int(bare.nuserdata), "nstate": instance.config["nstate"]})
        bare.add_text(name=prefix + OPTIONS_SUFFIX, data=options_text(words))
        bare.nuserdata = int(bare.nuserdata) + int(instance.config["nstate"])
        force = bare.body(prefix + FORCE_BODY_SUFFIX)
        if force is not None:
            # The force body still names the instance: without this, the compile follows that
            # reference into the deleted instance ("body_plugin out of bounds", or a segfault,
            # now and then). Only ``active`` may be written (setting its names crashed MuJoCo 4.0.1).
            force.plugin.active = False
        bare.delete(instance)
    return bare
