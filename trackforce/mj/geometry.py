"""What a recording needs to draw a vehicle: plain data, in the body frame [m]."""

from __future__ import annotations

from dataclasses import dataclass

from ..physics.params import Vehicle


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
    ``tf_track_ends`` when declared (MODEL.md section 13)."""
    import mujoco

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
    return Geometry.of(decl.vehicle, size, radius, numeric("tf_track_ends", 6))
