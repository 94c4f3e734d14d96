"""A scenario's ``[ground]`` in its model (SCENARIO.md, the 3-D body of MODEL.md section 13).

``build`` puts the ground into the scenario's spec: a tilted plane (``mj.ground.tilt``: the
scene's planes turned about the world origin) or the world of an MJCF file (``mj.ground.merge``:
replacing the scene's planes), and a ``tf_ground_<geom>`` numeric for each
``[ground.terrain.<geom>]`` (values left out are NaN there until ``fill_terrains`` writes the
vehicle's terrain into the compiled model). ``compile_checked`` compiles it and refuses a
heightfield too coarse for the road wheels. Every problem is a ScenarioError naming the key.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from ..mj import ground
from .spec import Scenario, ScenarioError


def _message(err: Exception) -> str:
    """MuJoCo's message on one line (its parser splits it over lines)."""
    return " ".join(line.strip() for line in str(err).splitlines() if line.strip()) or type(err).__name__


def build(scn: Scenario, spec: mujoco.MjSpec) -> None:
    """Put the scenario's [ground] into ``spec`` (the scene with the 3-D vehicle)."""
    g = scn.ground
    if g.mjcf is not None:
        try:
            ground.merge(spec, g.mjcf)
        except ValueError as e:
            raise ScenarioError(f"cannot load MJCF {g.mjcf!r}: {_message(e)}", file=scn.path, key="ground.mjcf") from None
    elif g.grade_deg or g.cross_slope_deg:
        ground.tilt(spec, g.grade_deg, g.cross_slope_deg)
    world = [geom.name for geom in spec.worldbody.geoms if geom.name]
    for name, terrain in g.terrain.items():
        if name not in world:
            shown = ", ".join(repr(w) for w in world[:8]) or "none"
            raise ScenarioError(f"no ground geom named {name!r} (the world's named geoms: {shown})", file=scn.path,
                                key=f"ground.terrain.{name}")
        values = [math.nan if v is None else float(v)
                  for v in (terrain.friction, terrain.shear_modulus, terrain.motion_resistance)]
        num = spec.numeric(ground.TERRAIN_PREFIX + name)
        if num is None:
            spec.add_numeric(name=ground.TERRAIN_PREFIX + name, data=values)
        else:                             # the file's own: the scenario's values win, the rest stay
            old = [float(v) for v in num.data]
            num.data = [o if math.isnan(v) else v for o, v in zip(old, values)] if len(old) == 3 else values


def compile_checked(scn: Scenario, spec: mujoco.MjSpec, prefix: str) -> mujoco.MjModel:
    """``spec`` compiled; ScenarioError for MuJoCo's complaint or a heightfield coarser than the
    road wheels (``ground.coarse_heightfields``: cells of at most r_w)."""
    key = "ground.mjcf" if scn.ground.mjcf is not None else "vehicle.model"
    try:
        model = ground.compile_quietly(spec)
    except ValueError as e:
        raise ScenarioError(_message(e), file=scn.path, key=key) from None
    radius = float(model.geom(prefix + "wheel_right_1").size[0])
    coarse = ground.coarse_heightfields(model, radius)
    if coarse:
        raise ScenarioError(coarse[0], file=scn.path, key=key)
    return model


def fill_terrains(model: mujoco.MjModel, prefix: str) -> None:
    """Write the vehicle's terrain (its ``tf_terrain``, the scenario's [terrain] in it) into the
    values that the ``tf_ground_*`` numerics left out (NaN)."""
    vehicle = np.asarray(model.numeric(prefix + "tf_terrain").data, float)
    for k in range(model.nnumeric):
        num = model.numeric(k)
        if num.name.startswith(ground.TERRAIN_PREFIX) and num.data.size == 3:
            gap = np.isnan(num.data)
            num.data[gap] = vehicle[gap]
