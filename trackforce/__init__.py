"""trackforce: tracked-vehicle track-terrain forces for MuJoCo.

The transient steering model of Ozdemir, Kilic and Unlusoy (ISTVS 2016), on Wong and Chiang's
shear-displacement theory, applied each step to a planar MuJoCo hull.

    trackforce.run("examples/step_steer.toml")       # -> dict of output columns

    import mujoco, trackforce
    spec = mujoco.MjSpec.from_file("my_scene.xml")
    trackforce.add_vehicle(spec, "paper", prefix="a/")
    model = spec.compile(); data = mujoco.MjData(model)
    data.ctrl[:] = 2.0                                 # track speeds [m/s]
    mujoco.mj_step(model, data, nstep=1000)            # the track forces act inside mj_step

Importing trackforce registers MuJoCo engine plugin ``trackforce.tracks`` (``mj.plugin``) for the
process: any model that has a vehicle then gets its track forces inside plain ``mj_step``,
``mj_forward``, ``mujoco.rollout`` and the viewer, and a model saved to XML loads again in any
process that has imported trackforce first.

The public names are ``__all__``:

- in a MuJoCo scene: ``add_vehicle``, ``set_drivetrain``, ``Tracks`` (and ``Terrain``, which
  ``Tracks(terrain=...)`` takes);
- scenario files (SCENARIO.md): ``load_scenario``, ``run`` (the output columns),
  ``run_scenario`` (a ``RunResult`` with columns, statistics and the ``geometry`` a recording
  needs);
- recordings (the optional extra ``trackforce[rerun]``): ``write_rrd``, ``Recording``; more in
  ``trackforce.record``;
- fitting terrain or vehicle parameters to a recorded run (the extra ``trackforce[fit]``):
  ``fit`` (the package ``trackforce.fit``, which is itself callable).

The physics parameter types ``Vehicle``, ``Track`` and ``Options`` are in ``trackforce.physics``.
The public names load on first use; ``import trackforce`` loads MuJoCo and the plugin's compiled
callbacks (numba's cache: about a second), never rerun. With ``NUMBA_DISABLE_JIT=1`` the plugin
cannot be built: a one-line notice says so and ``trackforce.mj.debug`` steps the kernels instead.
"""

__version__ = "0.1.0"

from .physics import Terrain  # noqa: E402

_LAZY = {
    "Tracks": "mj.tracks",
    "add_vehicle": "mj.scene",
    "set_drivetrain": "mj.scene",
    "load_scenario": "scenario.load",
    "run": "scenario.runner",
    "run_scenario": "scenario.runner",
    "fit": "fit",
    "write_rrd": "record",
    "Recording": "record",
}

__all__ = ["Terrain", "sweep", *_LAZY]


def _register_plugin() -> None:
    """Register the engine plugin; on a MuJoCo whose plugin struct this version does not know,
    say so in one line (models with vehicles then do not load) rather than fail the import."""
    import sys

    from .mj import plugin

    try:
        plugin.register()
    except RuntimeError as e:
        sys.stderr.write(f"{e}\n")


_register_plugin()


def __getattr__(name):
    if name == "sweep":   # the package trackforce.sweep, callable as trackforce.sweep(...)
        from importlib import import_module
        return import_module(".sweep", __name__)
    if name not in _LAZY:
        raise AttributeError(f"module 'trackforce' has no attribute {name!r}")
    from importlib import import_module
    return getattr(import_module(f".{_LAZY[name]}", __name__), name)


def __dir__():
    return sorted([*globals(), "sweep", *_LAZY])
