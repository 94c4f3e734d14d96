"""trackforce as a MuJoCo engine plugin: the track forces inside ``mj_step`` itself.

    from trackforce.mj import plugin
    plugin.register()                       # once per process (idempotent)
    trackforce.add_vehicle(spec, "paper", prefix="a/")
    plugin.attach(spec, "a/")               # the vehicle now steps with plain mujoco.mj_step
"""

from .register import register, registered

__all__ = ["register", "registered"]
