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
    wheel_radius: float | None = None      # road wheels as the model draws them, if it does
    sprocket_radius: float | None = None   # r_s

    @classmethod
    def of(cls, v: Vehicle, hull_size=None, wheel_radius=None) -> "Geometry":
        xs = v.right.wheel_x + v.left.wheel_x
        if hull_size is None:
            hull_size = (max(xs) - min(xs) + 1.5, v.tread + 0.5, 1.5)
        return cls(v.right.wheel_x, v.left.wheel_x, v.right.y, v.left.y, v.shoe_length, v.shoe_width,
                   v.cells, v.cog_height, v.sensor, tuple(hull_size), v.mass, v.gravity,
                   wheel_radius, v.sprocket_radius)


def vehicle_geometry(model, decl) -> Geometry:
    """The drawing geometry of a declared vehicle (``declare.read_vehicle``) of a compiled model:
    the hull's size from its collision box, the road wheels' radius from the first wheel geom."""
    import mujoco

    prefix = decl.prefix
    gid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, prefix + "hull_collision")
    size = None if gid < 0 else tuple(float(v) for v in 2.0 * model.geom_size[gid])
    wid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, prefix + "wheel_right_1")
    radius = None if wid < 0 else float(model.geom_size[wid][0])
    return Geometry.of(decl.vehicle, size, radius)
