"""A vehicle resized by a scenario keeps its drawing in proportion: the hull box, the wheels, the
tracks and the sensor follow the new running gear (issue 25, item 6).

A scenario's [vehicle] keys move the shoes (``edit.set_track``, ``edit.set_shoe_size``) and
``tf_cog_height``; ``refit_shapes`` then redraws the hull (its collision box and visuals, as
``design.hull_geoms`` draws a vehicle of the new size) and moves the sensor site, mapping the base
vehicle's shapes onto the new running gear: lengths along x by the ratio of the contact spans,
along y by the ratio of the treads, heights by the geometric mean of the two. ``Gear`` is what is
read from the MjSpec before and after the edits (no compile).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import mujoco
import numpy as np

from ..physics.params import Terrain, Track, Vehicle
from .declare import DeclarationError
from .design import Circle, Design, hull_geoms


class Gear(NamedTuple):
    """A vehicle's running gear as its MjSpec declares it (hull frame, m)."""

    cog_height: float
    y: tuple[float, float]                     # right, left
    wheel_x: tuple[tuple[float, ...], tuple[float, ...]]
    shoe: tuple[float, float]                  # pl, pw

    def span(self) -> tuple[float, float]:
        """(x_trail, x_lead) over both tracks [m]."""
        xs = self.wheel_x[0] + self.wheel_x[1]
        return min(xs) - 0.5 * self.shoe[0], max(xs) + 0.5 * self.shoe[0]

    @property
    def tread(self) -> float:
        return self.y[1] - self.y[0]


def _numeric(spec, name):
    num = spec.numeric(name)
    return None if num is None else [float(v) for v in num.data]


def gear(spec: mujoco.MjSpec, prefix: str) -> Gear:
    """The running gear of the vehicle under ``prefix`` in ``spec``."""
    body = spec.body(prefix + "hull")
    if body is None:
        raise DeclarationError(f"missing body {prefix + 'hull'!r}")
    ipos = np.array(body.ipos, float)
    ys, xs, size = [], [], None
    for side in ("right", "left"):
        i, x = 1, []
        while (s := spec.site(f"{prefix}shoe_{side}_{i}")) is not None:
            x.append(float(s.pos[0] - ipos[0]))
            ys_side = float(s.pos[1] - ipos[1])
            size = (2.0 * float(s.size[0]), 2.0 * float(s.size[1]))
            i += 1
        if not x:
            raise DeclarationError(f"missing sites {prefix}shoe_{side}_*")
        ys.append(ys_side)
        xs.append(tuple(x))
    h = _numeric(spec, prefix + "tf_cog_height")
    return Gear(h[0] if h else 0.0, (ys[0], ys[1]), (xs[0], xs[1]), size)


def _base_shapes(spec, prefix, g: Gear):
    """The base vehicle's shapes: hull box (size, x, bottom above ground), road-wheel axle height
    and drawn thickness under it, track ends (front, rear circles in the hull frame)."""
    h = g.cog_height
    box = spec.geom(prefix + "hull_collision")
    if box is not None and box.type == mujoco.mjtGeom.mjGEOM_BOX:
        size = tuple(2.0 * float(v) for v in box.size)
        hull_x, bottom = float(box.pos[0]), float(box.pos[2]) - 0.5 * size[2] + h
    else:
        (x0, x1) = g.span()
        size, hull_x, bottom = (x1 - x0 + 1.0, g.tread + 0.4, 1.0), 0.5 * (x0 + x1), 0.3
    wheel = spec.geom(prefix + "wheel_right_1")
    r_w = float(wheel.pos[2]) + h if wheel is not None else min(0.3, 0.25 * g.tread)
    if not r_w > 0.0:
        r_w = min(0.3, 0.25 * g.tread)
    t = min(0.05, 0.2 * r_w)
    if wheel is not None and 1e-6 < r_w - float(wheel.size[0]) < r_w:
        t = r_w - float(wheel.size[0])
    ends = _numeric(spec, prefix + "tf_track_ends")
    if ends is not None and len(ends) == 6:
        front, rear = Circle(*ends[:3]), Circle(*ends[3:])
    else:
        x0, x1 = g.span()
        r = 0.8 * r_w
        front = Circle(x1 + r, -h + r_w + 0.5 * r, r)
        rear = Circle(x0 - r, -h + r_w + 0.5 * r, r)
    return size, hull_x, bottom, r_w, t, front, rear


def refit_shapes(spec: mujoco.MjSpec, prefix: str, before: Gear, after: Gear, move_sensor: bool = True) -> None:
    """Redraw the hull of the vehicle under ``prefix`` for its new running gear ``after`` (read
    with ``gear`` once the scenario's keys are applied; ``before``: the base vehicle's), and move
    its sensor with it unless ``move_sensor`` is False (the scenario sets the sensor)."""
    size, hull_x, bottom, r_w, t, front, rear = _base_shapes(spec, prefix, before)
    (a0, a1), (b0, b1) = before.span(), after.span()
    sx = (b1 - b0) / (a1 - a0)
    sy = after.tread / before.tread
    sz = math.sqrt(sx * sy)
    cx0, cx1 = 0.5 * (a0 + a1), 0.5 * (b0 + b1)
    cy0, cy1 = 0.5 * sum(before.y), 0.5 * sum(after.y)
    h0, h1 = before.cog_height, after.cog_height

    def mx(x):
        return cx1 + (x - cx0) * sx

    def end(c: Circle) -> Circle:
        return Circle(mx(c.x), (c.z + h0) * sz - h1, c.r * sz)

    front, rear = end(front), end(rear)
    front = front if front.x > after.wheel_x[0][0] and front.x > after.wheel_x[1][0] else front._replace(
        x=max(after.wheel_x[0][0], after.wheel_x[1][0]) + front.r)
    rear = rear if rear.x < after.wheel_x[0][-1] and rear.x < after.wheel_x[1][-1] else rear._replace(
        x=min(after.wheel_x[0][-1], after.wheel_x[1][-1]) - rear.r)
    drawn = Vehicle(mass=1.0, yaw_inertia=1.0, cog_height=h1, pretension=0.0, shoe_length=after.shoe[0],
                    shoe_width=after.shoe[1], cells=(1, 1),
                    right=Track(after.y[0], after.wheel_x[0], name="right"),
                    left=Track(after.y[1], after.wheel_x[1], name="left"))
    design = Design(name="refit", vehicle=drawn, terrain=Terrain(), roll_inertia=1.0, pitch_inertia=1.0,
                    hull_size=(size[0] * sx, size[1] * sy, size[2] * sz), hull_x=mx(hull_x), hull_bottom=bottom * sz,
                    wheel_radius=r_w * sz, front=front, rear=rear, sprocket_front=True, track_thickness=t * sz,
                    suspension=(1.0, 0.0, 1.0), wheel_mass=1.0, timestep=1e-3)
    body = spec.body(prefix + "hull")
    ipos = np.array(body.ipos, float)
    for g in list(body.geoms):
        spec.delete(g)
    materials = {m.name for m in spec.materials}
    for g in hull_geoms(design):
        quat = [1.0, 0.0, 0.0, 0.0]
        if g.axle:
            quat = [math.cos(math.pi / 4), math.sin(math.pi / 4), 0.0, 0.0]
        elif g.pitch:
            quat = [math.cos(g.pitch / 2), 0.0, math.sin(g.pitch / 2), 0.0]
        kind = mujoco.mjtGeom.mjGEOM_BOX if g.type == "box" else mujoco.mjtGeom.mjGEOM_CYLINDER
        size3 = list(g.size) + [0.0] * (3 - len(g.size))
        pos = [g.pos[0] + ipos[0], g.pos[1] + ipos[1], g.pos[2] + ipos[2]]
        geom = body.add_geom(name=prefix + g.name, type=kind, pos=pos, size=size3, quat=quat, density=0.0)
        if prefix + g.material in materials:
            geom.material = prefix + g.material
        if g.visual:
            geom.contype, geom.conaffinity, geom.group = 0, 0, 1
        else:
            geom.friction = [0.5, 0.005, 0.0001]
    hull_pos = list(body.pos)
    body.pos = [hull_pos[0], hull_pos[1], hull_pos[2] + h1 - h0]
    for side in ("right", "left"):
        i = 1
        while (s := spec.site(f"{prefix}shoe_{side}_{i}")) is not None:
            s.pos = [s.pos[0], s.pos[1], ipos[2] - h1]
            i += 1
    sensor = spec.site(prefix + "sensor")
    if sensor is not None:
        sx_, sy_ = float(sensor.pos[0] - ipos[0]), float(sensor.pos[1] - ipos[1])
        top = design.ground + design.hull_bottom + design.hull_size[2]
        new = (mx(sx_), cy1 + (sy_ - cy0) * sy) if move_sensor else (sx_, sy_)
        sensor.pos = [new[0] + ipos[0], new[1] + ipos[1], top + ipos[2]]
