"""What a recording needs to draw a vehicle: plain data, in the body frame [m].

A 3-D vehicle (MODEL.md section 13) carries two more: its running gear as built (``Gear3D``:
the road wheels' rest positions and radius, the track ends, the noses) and the ground it runs on
(``ground_shapes.Ground``); both are None for a planar vehicle, whose geometry is unchanged.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING

from ..physics.params import Vehicle

if TYPE_CHECKING:                       # the module stays light: ground_shapes imports MuJoCo
    from .ground_shapes import Ground


@dataclass(frozen=True)
class Gear3D:
    """The 3-D vehicle's running gear as its model has it (hull frame: origin at the CoG at rest,
    x forward, y left, z up [m]; ``declare3d.Body3D``). Per-wheel tuples run right 1 ... n, then
    left 1 ... n, like the output columns."""

    wheel_rest: tuple[tuple[float, float, float], ...]   # wheel centres at zero deflection
    wheel_radius: float                                   # r_w: the collision spheres'
    travel: float                                         # suspension travel each way
    track_ends: tuple[tuple[float, ...], tuple[float, ...]]
    """Per side (right, left): x_front, z_front, r_front, x_rear, z_rear, r_rear: the track loop's
    end wheels (the noses run from the first and last road wheel to them)."""
    noses: tuple[tuple[tuple[float, ...], tuple[float, ...], float, float], ...]
    """Right front, right rear, left front, left rear: (centre, quaternion w x y z, half-length,
    radius) of each nose capsule (its axis along the capsule's own z)."""


@dataclass(frozen=True)
class Geometry:
    """What a recording needs to draw the vehicle (body frame, m)."""

    wheel_x_right: tuple[float, ...]
    wheel_x_left: tuple[float, ...]
    y_right: float
    y_left: float
    shoe_length: float
    shoe_width: float
    cells: tuple[int, int]
    cog_height: float
    sensor: tuple[float, float]
    hull_size: tuple[float, float, float]
    mass: float
    gravity: float
    wheel_radius: float | None = None      # road wheels' axle height above the ground, if declared
    sprocket_radius: float | None = None   # r_s
    track_ends: tuple[float, ...] | None = None   # tf_track_ends: x, z, r of the loop's front and rear wheels
    gear3d: Gear3D | None = None           # the 3-D vehicle's wheels and noses (None: planar)
    ground: Ground | None = field(default=None, compare=False)   # its ground (None: planar)

    @classmethod
    def of(cls, v: Vehicle, hull_size=None, wheel_radius=None, track_ends=None) -> "Geometry":
        xs = v.right.wheel_x + v.left.wheel_x
        if hull_size is None:
            hull_size = (max(xs) - min(xs) + 1.5, v.tread + 0.5, 1.5)
        return cls(v.right.wheel_x, v.left.wheel_x, v.right.y, v.left.y, v.shoe_length, v.shoe_width,
                   v.cells, v.cog_height, v.sensor, tuple(hull_size), v.mass, v.gravity,
                   wheel_radius, v.sprocket_radius, None if track_ends is None else tuple(track_ends))


def vehicle_geometry(model, decl) -> Geometry:
    """The drawing geometry of a declared vehicle (``declare.read_vehicle``) of a compiled model:
    the hull's size from its collision box; the road wheels' axle height from ``tf_wheel`` (the
    3-D mode's r_w), else the first wheel geom's radius; the track loop's ends from
    ``tf_track_ends`` when declared (MODEL.md section 13); for a 3-D vehicle also its running
    gear as built (``Gear3D``) and the model's ground (``ground_shapes.ground_of``, the geoms its
    wheel spheres meet marked ``touches``)."""
    import mujoco

    from .ground_shapes import ground_of

    prefix = decl.prefix

    def numeric(name, size):
        i = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_NUMERIC, prefix + name)
        if i < 0 or int(model.numeric_size[i]) != size:
            return None
        adr = int(model.numeric_adr[i])
        return tuple(float(v) for v in model.numeric_data[adr:adr + size])

    gid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, prefix + "hull_collision")
    size = None if gid < 0 else tuple(float(v) for v in 2.0 * model.geom_size[gid])
    wid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, prefix + "wheel_right_1")
    radius = None if wid < 0 else float(model.geom_size[wid][0])
    wheel = numeric("tf_wheel", 2)
    if wheel is not None and wheel[0] > 0.0:
        radius = wheel[0]
    geometry = Geometry.of(decl.vehicle, size, radius, numeric("tf_track_ends", 6))
    body = getattr(decl, "body3d", None)
    if body is None:
        return geometry
    noses = tuple((tuple(float(v) for v in model.geom_pos[g]), tuple(float(v) for v in model.geom_quat[g]),
                   float(model.geom_size[g][1]), float(model.geom_size[g][0])) for g in body.noses)
    gear = Gear3D(wheel_rest=body.wheel_rest, wheel_radius=body.wheel_radius, travel=body.travel,
                  track_ends=body.track_ends, noses=noses)
    sphere = body.wheel_geom[0]
    ground = ground_of(model, int(model.geom_contype[sphere]), int(model.geom_conaffinity[sphere]))
    return replace(geometry, wheel_radius=body.wheel_radius, gear3d=gear, ground=ground)
