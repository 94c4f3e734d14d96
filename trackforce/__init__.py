"""trackforce: tracked-vehicle track-terrain forces for MuJoCo.

The transient steering model of Ozdemir, Kilic and Unlusoy (ISTVS 2016), on Wong and Chiang's
shear-displacement theory, applied each step to a planar MuJoCo hull.

    trackforce.run("examples/step_steer.toml")       # -> dict of output columns
    tracks = trackforce.Tracks(model); tracks.apply(data)   # in your own loop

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
Everything but ``Terrain`` loads on first use, so ``import trackforce`` (and ``trackforce check``)
loads neither MuJoCo, numba nor rerun.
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

__all__ = ["Terrain", *_LAZY]


def __getattr__(name):
    if name not in _LAZY:
        raise AttributeError(f"module 'trackforce' has no attribute {name!r}")
    from importlib import import_module
    return getattr(import_module(f".{_LAZY[name]}", __name__), name)


def __dir__():
    return sorted([*globals(), *_LAZY])
