"""trackforce: tracked-vehicle track-terrain forces for MuJoCo.

The transient steering model of Ozdemir, Kilic and Unlusoy (ISTVS 2016), on Wong and Chiang's
shear-displacement theory, applied each step to a planar MuJoCo hull.

    trackforce.run("examples/step_steer.toml")       # -> dict of output columns
    tracks = trackforce.Tracks(model); tracks.apply(data)   # in your own loop
"""

__version__ = "0.1.0"

from .physics import Options, Terrain, Track, Vehicle  # noqa: E402


def __getattr__(name):
    # Heavy parts (mujoco, numba kernels) load on first use, so `trackforce check` stays fast.
    if name == "Tracks":
        from .mj.tracks import Tracks
        return Tracks
    if name in ("add_vehicle", "set_drivetrain"):
        from .mj import scene
        return getattr(scene, name)
    if name in ("run", "run_scenario"):
        from .scenario import runner
        return getattr(runner, name)
    if name == "load_scenario":
        from .scenario.load import load_scenario
        return load_scenario
    if name in ("write_rrd", "Recording"):
        from . import record
        return getattr(record, name)
    raise AttributeError(f"module 'trackforce' has no attribute {name!r}")


__all__ = ["Options", "Terrain", "Track", "Tracks", "add_vehicle", "Vehicle", "load_scenario", "run", "run_scenario",
           "write_rrd", "Recording", "__version__"]
