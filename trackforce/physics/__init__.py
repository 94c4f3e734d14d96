"""The physics core: numpy and numba only (no mujoco, no rerun).

params   frozen dataclasses (Vehicle, Track, Terrain, Options) and their flat layout
loads    normal loads under the shoes (MODEL.md section 8)
history  track-travel history and contact windows (section 5)
slip     slip velocities and slip displacements (sections 4-5)
shear    shear stress, cell forces, motion resistance (sections 6-7)
step     one force evaluation: kinematics -> loads -> slip -> shear -> wrench
"""

from .._jitcache import invalidate_if_stale

invalidate_if_stale()   # before any kernel is compiled or loaded from the cache

from .params import (Options, Terrain, Track, Vehicle, default_slip_speed_eps, pack,  # noqa: E402
                     stability_speed)

__all__ = ["Options", "Terrain", "Track", "Vehicle", "default_slip_speed_eps", "pack", "stability_speed"]
