"""The physics core: numpy and numba only (no mujoco, no rerun).

params     frozen dataclasses (Vehicle, Track, Terrain, Options); the history's sizes
layout     the flat layouts the kernels share (parameters, outputs and scratch, history state)
flat       the flat parameters filled from the dataclasses
stability  the time-step stability bound and the default v_eps (section 6)
packing    ``pack``: the flat parameters with the options' or the default v_eps
loads      normal loads under the shoes (MODEL.md section 8)
history    track-travel history: the knots (section 5)
window     contact windows over the knots (section 5)
slip       slip velocities and slip displacements (sections 4-5)
shear      shear stress, cell forces, motion resistance (sections 6-7)
step       one force evaluation: kinematics -> loads -> slip -> shear -> wrench
outputs    the SCENARIO.md row of an evaluation
ptr        raw pointers for the kernels (ctypes pointers without the JIT)
"""

from .._jitcache import invalidate_if_stale

invalidate_if_stale()   # before any kernel is compiled or loaded from the cache

from .params import Options, Terrain, Track, Vehicle  # noqa: E402

_LAZY = {"pack": "packing", "default_slip_speed_eps": "stability", "stability_speed": "stability"}
"""Names whose modules load numba: imported on first use (``import trackforce`` loads no numba)."""

__all__ = ["Options", "Terrain", "Track", "Vehicle", *_LAZY]


def __getattr__(name):
    if name not in _LAZY:
        raise AttributeError(f"module 'trackforce.physics' has no attribute {name!r}")
    from importlib import import_module
    return getattr(import_module(f".{_LAZY[name]}", __name__), name)
