"""A vehicle as a design: its parameters (``physics.params.Vehicle``, ``Terrain``) and its shapes.

What ``trackforce vehicle new`` writes into an MJCF file (``mjcf_text``) and what a scenario that
resizes a vehicle redraws (``edit.refit_shapes``). Frames as in MODEL.md section 1: the hull
frame's origin is the CoG, x forward, y left, z up; the ground is the plane z = -H.

Shapes, in the x-z plane of each track (hull frame, m):

- road wheels: axles at (xw_i, -H + r_w), r_w the axle's height above the ground (the wheel and
  the track under it): they stand on the ground through the track;
- the track loop's end wheels, ``front`` and ``rear`` (x, z, r): the drive sprocket and the idler,
  whichever is in front (``sprocket_front``); r their radius, the track of thickness t round it;
- the track: the outer tangents from the rear wheel over the top to the front wheel, down to the
  first road wheel (the approach run, at theta_f), under the road wheels, and up from the last
  road wheel to the rear wheel (the departure run, at theta_r: ``track_angles``);
- the hull box, ``hull_size`` (length, width, height) with its centre at x = ``hull_x`` and its
  bottom ``hull_bottom`` above the ground: the only collision geometry (walls, crates).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import NamedTuple

from ..physics.params import SLIP_MODELS, Terrain, Vehicle, finite, non_negative, positive

SIDES = ("right", "left")


class Circle(NamedTuple):
    """A wheel in a track's x-z plane: centre (x, z) and radius r [m]."""

    x: float
    z: float
    r: float


class Geom(NamedTuple):
    """One geom of the hull as the MJCF declares it (hull frame, m; MuJoCo's half sizes)."""

    name: str
    type: str                     # "box" or "cylinder"
    pos: tuple[float, float, float]
    size: tuple[float, ...]
    pitch: float = 0.0            # rotation about the hull's y axis [rad]
    axle: bool = False            # a cylinder with its axis along y (a wheel)
    material: str = "tf_track"
    visual: bool = True           # False: the collision box


@dataclass(frozen=True)
class Design:
    """A vehicle's parameters and shapes (hull frame, m; see the module docstring).

    Attributes:
      name: the model's and its folder's name.
      vehicle, terrain: the planar model's parameters (MODEL.md sections 1-8; ``vehicle.sensor``
        the reported point), the terrain declared with the vehicle.
      roll_inertia, pitch_inertia: Ixx, Iyy of the whole vehicle about its CoG [kg m^2] (the 3-D
        mode's; the planar mode moves in yaw only).
      hull_size, hull_x, hull_bottom: the hull box (length, width, height) [m], its centre's x and
        its bottom's height above the ground [m].
      wheel_radius: r_w, the road wheels' axle height above the ground [m].
      front, rear: the track loop's end wheels (x, z, r) [m]; ``sprocket_front``: which is the
        drive sprocket (the other is the idler).
      track_thickness: t [m], drawn round the end wheels and under the road wheels.
      suspension: (k_s [N/m], c_s [N s/m], travel [m]) per road wheel; wheel_mass: m_w [kg], a
        road wheel with its share of the arm (3-D mode, MODEL.md section 13).
      timestep: the scene's time step [s].
      slip: the vehicle's own slip model (``tf_slip``: "paper" or "material", MODEL.md section 5)
        where the options name none; None: the options' default ("paper").
      notes: lines for the README (where the numbers come from).
    """

    name: str
    vehicle: Vehicle
    terrain: Terrain
    roll_inertia: float
    pitch_inertia: float
    hull_size: tuple[float, float, float]
    hull_x: float
    hull_bottom: float
    wheel_radius: float
    front: Circle
    rear: Circle
    sprocket_front: bool
    track_thickness: float
    suspension: tuple[float, float, float]
    wheel_mass: float
    timestep: float
    slip: str | None = None
    notes: tuple[str, ...] = field(default=(), compare=False)

    def __post_init__(self):
        o = f"Design({self.name})"
        if self.slip is not None and self.slip not in SLIP_MODELS:
            raise ValueError(f"{o}.slip must be one of {', '.join(SLIP_MODELS)}, got {self.slip!r}")
        for name in ("roll_inertia", "pitch_inertia", "wheel_radius", "track_thickness", "wheel_mass", "timestep"):
            object.__setattr__(self, name, positive(o, name, getattr(self, name)))
        object.__setattr__(self, "hull_x", finite(o, "hull_x", self.hull_x))
        object.__setattr__(self, "hull_bottom", non_negative(o, "hull_bottom", self.hull_bottom))
        size = tuple(positive(o, "hull_size", v) for v in self.hull_size)
        if len(size) != 3:
            raise ValueError(f"{o}.hull_size must be (length, width, height), got {list(self.hull_size)}")
        object.__setattr__(self, "hull_size", size)
        k, c, travel = (float(v) for v in self.suspension)
        object.__setattr__(self, "suspension", (positive(o, "suspension stiffness", k),
                                                non_negative(o, "suspension damping", c),
                                                positive(o, "suspension travel", travel)))
        for name in ("front", "rear"):
            x, z, r = (finite(o, name, v) for v in getattr(self, name))
            object.__setattr__(self, name, Circle(x, z, positive(o, f"{name} radius", r)))
        if not self.front.x > self.rear.x:
            raise ValueError(f"{o}: the front wheel of the track loop (x = {self.front.x:g} m) must lie ahead of "
                             f"the rear one (x = {self.rear.x:g} m)")
        iz = self.vehicle.yaw_inertia
        a, b = self.roll_inertia, self.pitch_inertia
        if not (a + b >= iz and a + iz >= b and b + iz >= a):
            raise ValueError(f"{o}: the inertias Ixx = {a:g}, Iyy = {b:g}, Iz = {iz:g} kg m^2 violate the triangle "
                             f"inequality (each at most the sum of the other two): no body has them")

    @property
    def ground(self) -> float:
        """z of the ground in the hull frame, -H [m]."""
        return -self.vehicle.cog_height

    @property
    def track_ends(self) -> tuple[float, ...]:
        """``tf_track_ends``: x_front z_front r_front x_rear z_rear r_rear [m, hull frame]."""
        return (*self.front, *self.rear)


def outer_tangent(a: Circle, b: Circle) -> tuple[tuple[float, float], tuple[float, float]]:
    """The tangent points on a and b [m] of the outer tangent to their right, seen from a to b
    (the side of n = (-u_z, u_x) for the unit vector u from a to b): the track's straight run
    from a to b when the loop runs clockwise in the x-z plane seen from the left (+y)."""
    dx, dz = b.x - a.x, b.z - a.z
    dist = math.hypot(dx, dz)
    if dist <= abs(a.r - b.r):
        raise ValueError(f"wheels at ({a.x:g}, {a.z:g}) and ({b.x:g}, {b.z:g}) overlap: no straight track run joins them")
    ux, uz = dx / dist, dz / dist
    nx, nz = -uz, ux
    s = (a.r - b.r) / dist
    c = math.sqrt(1.0 - s * s)
    mx, mz = c * nx + s * ux, c * nz + s * uz          # unit normal of the tangent line, m . (b - a) = a.r - b.r
    return (a.x + a.r * mx, a.z + a.r * mz), (b.x + b.r * mx, b.z + b.r * mz)


def road_wheels(design: Design, side: str) -> list[Circle]:
    """The road wheels of track ``side``, front to rear, as circles of the track's outer face."""
    tr = design.vehicle.right if side == "right" else design.vehicle.left
    z = design.ground + design.wheel_radius
    return [Circle(x, z, design.wheel_radius) for x in tr.wheel_x]


def _outer(c: Circle, t: float) -> Circle:
    return Circle(c.x, c.z, c.r + t)


def runs(design: Design, side: str) -> list[tuple[str, tuple[float, float], tuple[float, float]]]:
    """The track's straight runs of ``side`` (name, start, end) along its outer face, clockwise:
    upper (rear wheel to front wheel), front (front wheel to the first road wheel: the approach),
    lower (under the road wheels), rear (last road wheel to the rear wheel: the departure)."""
    t = design.track_thickness
    wheels = road_wheels(design, side)
    front, rear = _outer(design.front, t), _outer(design.rear, t)
    upper = outer_tangent(rear, front)
    approach = outer_tangent(front, wheels[0])
    lower = outer_tangent(wheels[0], wheels[-1])
    departure = outer_tangent(wheels[-1], rear)
    return [("upper", *upper), ("front", *approach), ("lower", *lower), ("rear", *departure)]


def track_angles(design: Design, side: str) -> tuple[float, float]:
    """(theta_f, theta_r) [deg] of track ``side``: the angles of its approach and departure runs
    to the ground (MODEL.md section 8, Eqs. 40-43), from the shapes."""
    out = []
    for name, (x0, z0), (x1, z1) in runs(design, side):
        if name in ("front", "rear"):
            out.append(math.degrees(math.atan2(abs(z1 - z0), abs(x1 - x0))))
    return out[0], out[1]


def default_inertias(yaw_inertia: float, hull_size) -> tuple[float, float]:
    """(Ixx, Iyy) [kg m^2] in the ratios of a uniform box of the hull's size to the given Iz: an
    estimate for a vehicle whose source gives none (a box's inertias are always a body's)."""
    length, width, height = hull_size
    iz_box = length**2 + width**2
    return yaw_inertia * (width**2 + height**2) / iz_box, yaw_inertia * (length**2 + height**2) / iz_box


def belt_width(design: Design) -> float:
    """The drawn track width [m]: the shoe width pw, or 0.15 B when pw is narrower (as the
    recording draws it, ``record.shapes.belt_width``)."""
    return max(design.vehicle.shoe_width, 0.15 * design.vehicle.tread)


def hull_geoms(design: Design) -> list[Geom]:
    """Every geom of the hull: the collision box, and per track the road wheels, the sprocket
    and idler and the track's straight runs (visual only)."""
    length, width, height = design.hull_size
    zb = design.ground + design.hull_bottom
    out = [Geom("hull_collision", "box", (design.hull_x, 0.0, zb + 0.5 * height),
                (0.5 * length, 0.5 * width, 0.5 * height), material="tf_hull", visual=False)]
    t, bw = design.track_thickness, belt_width(design)
    for side in SIDES:
        y = (design.vehicle.right if side == "right" else design.vehicle.left).y
        for i, c in enumerate(road_wheels(design, side), start=1):
            out.append(Geom(f"wheel_{side}_{i}", "cylinder", (c.x, y, c.z), (c.r - t, 0.4 * bw), axle=True,
                            material="tf_wheel"))
        drive, idler = (design.front, design.rear) if design.sprocket_front else (design.rear, design.front)
        out.append(Geom(f"drive_{side}", "cylinder", (drive.x, y, drive.z), (drive.r, 0.4 * bw), axle=True,
                        material="tf_wheel"))
        out.append(Geom(f"idler_{side}", "cylinder", (idler.x, y, idler.z), (idler.r, 0.4 * bw), axle=True,
                        material="tf_wheel"))
        for name, (x0, z0), (x1, z1) in runs(design, side):
            half = 0.5 * math.hypot(x1 - x0, z1 - z0)
            if half < 1e-6:
                continue
            pos = (0.5 * (x0 + x1), y, 0.5 * (z0 + z1))
            # the run's mid-line lies half a thickness inside its outer face (inward: (dz, -dx)/|d|)
            nx, nz = (z1 - z0) / (2 * half), -(x1 - x0) / (2 * half)
            pos = (pos[0] + 0.5 * t * nx, y, pos[2] + 0.5 * t * nz)
            out.append(Geom(f"track_{side}_{name}", "box", pos, (half, 0.5 * bw, 0.5 * t),
                            pitch=math.atan2(-(z1 - z0), x1 - x0)))
    return out
