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

The track forces are computed by MuJoCo engine plugin ``trackforce.tracks`` (``mj.plugin``):
any model that has a vehicle gets them inside plain ``mj_step``, ``mj_forward``,
``mujoco.rollout`` and the viewer. The plugin is registered with MuJoCo on first use, by
``add_vehicle``, ``Tracks``, ``load_model`` and the scenario runs; a model saved to XML loads
again through ``trackforce.load_model(path)``, or MuJoCo's own loaders after
``trackforce.register()``.

The public names are ``__all__``:

- in a MuJoCo scene: ``add_vehicle``, ``set_drivetrain``, ``Tracks`` (and ``Terrain``),
  ``register`` and ``load_model``;
- scenario files (SCENARIO.md): ``load_scenario``, ``run`` (the output columns),
  ``run_scenario`` (a ``RunResult`` with columns, statistics and the ``geometry`` a recording
  needs);
- recordings (the optional extra ``trackforce[rerun]``): ``write_rrd``, ``Recording``; more in
  ``trackforce.record``;
- fitting terrain or vehicle parameters to a recorded run (the extra ``trackforce[fit]``):
  ``fit`` (the package ``trackforce.fit``, which is itself callable).

The physics parameter types ``Vehicle``, ``Track`` and ``Options`` are in ``trackforce.physics``.
Importing trackforce loads neither MuJoCo nor numba (nor rerun): the public names load on first
use. The first use after an install or an update compiles the kernels (about half a minute,
said in one line on a terminal), then numba's cache holds them. With ``NUMBA_DISABLE_JIT=1`` the
plugin cannot be built: a one-line notice says so and ``trackforce.mj.debug`` steps the kernels.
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
    "register": "mj.plugin.registration",
    "load_model": "mj.scene",
}

__all__ = ["Terrain", "sweep", *_LAZY]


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
