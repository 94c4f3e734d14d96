"""What a recording draws of a 3-D vehicle (MODEL.md section 13; ``geometry.gear3d`` set): the
entities of ``drawing`` under ``world/<vehicle>``, in the hull frame, with the running gear
moving on its suspension and the arrows on the ground.

Static (hull frame): ``hull``, ``cog``, ``sensor`` as ``drawing``; ``sprockets_<side>``: the
track loop's end wheels (``gear3d.track_ends``); ``noses``: the four track noses, the
frictionless capsules along the approach and departure runs (see-through).

Temporal (timeline ``sim_time``, at the 3-D rows):

- ``world/<vehicle>``: ``Transform3D``, translation (x, y, z) of the hull frame (the CoG at
  rest) and its rotation from yaw, pitch and roll (``pose``);
- ``wheels_<side>``: each road wheel at its deflection (``deflection_<side>_<i>``, + up towards
  the hull; 0 without the column), light grey while it touches the ground
  (``contact_<side>_<i>``, else its load > 0), a pale ghost while it does not;
- ``track_<side>``: the belt's links round the road wheels where they are and the end wheels;
- ``shoes_<side>``: the shoe under each road wheel, shaded by its load as ``drawing``;
- ``load/<side>``: the normal load along the ground's normal at each wheel's contact point
  (``LOAD_SCALE``); ``shear/<side>``: the shoe's force (qx, qy: hull-plane components) turned
  into the contact's tangent plane as the force stage applies it (x along the hull's x axis
  projected onto the plane, y = n x that), from ``ARROW_LIFT`` above the contact point
  (``SHEAR_SCALE``). The
  contact points and normals come from the ground description (``contact``); without one the
  ground is taken as the hull's own x-y plane under the wheels.

Ground paths (static, world frame): ``world/path/cog`` and ``world/path/sensor`` lie on the
ground (``PATH_LIFT`` above it) at the points nearest to the hull frame's (0, 0, -H) and (sensor
x, sensor y, -H), the ground under the CoG and the sensor (without a ground description, those
points ``PATH_Z`` above the hull's plane).
"""

from __future__ import annotations

import numpy as np

from . import contact, pose, shapes, shapes3d
from .checks import SIDES
from .drawing import (COG_COLOR, HULL_COLOR, LIFTED_COLOR, LOAD_COLOR, LOAD_SCALE, PATH_Z, SENSOR_COLOR,
                      SHEAR_COLOR, SHEAR_SCALE, SHOE_DARK, SPROCKET_COLOR, TIMELINE, WHEEL_COLOR, BELT_COLOR,
                      shoe_colors, static_shoe_load)
from .drawing import _axles_along_y as axles_along_y

POSE_COLUMNS = ("x", "y", "z", "yaw", "pitch", "roll")
"""The columns a 3-D vehicle's recording needs (``physics.outputs.THREE_D_COLUMNS``)."""
NOSE_COLOR = (120, 90, 40, 120)
PATH_LIFT = 0.03
"""m: the ground paths lie this far above a drawn ground (along its normal)."""
ARROW_LIFT = 0.04
"""m: the shear arrows start this far above the ground along its normal, so that they show over
a drawn ground (their shafts are 0.035 m thick)."""


def is_3d(geometry) -> bool:
    """Whether ``geometry`` is a 3-D vehicle's (it has ``gear3d``)."""
    return getattr(geometry, "gear3d", None) is not None


def check_columns_3d(cols) -> None:
    """A 3-D vehicle's columns must hold its pose."""
    missing = [k for k in POSE_COLUMNS if k not in cols]
    if missing:
        raise ValueError(f"columns lack {missing}, which a 3-D vehicle's recording needs")


def log_vehicle_shape_3d(rec, geometry, root: str) -> None:
    """The static part of a 3-D vehicle's drawing under ``root``, hull frame."""
    import rerun as rr

    center, half = shapes.hull_box(geometry)
    rec.log(f"{root}/hull", rr.Boxes3D(centers=[center], half_sizes=[half], colors=[HULL_COLOR],
                                       fill_mode="solid"), static=True)
    t = shapes3d.belt_thickness(geometry)
    width = shapes.belt_width(geometry)
    r_w = float(geometry.gear3d.wheel_radius)
    for side in SIDES:
        n, k = shapes3d.wheel_count(geometry, side), shapes3d.link_count(geometry, side)
        y = float(getattr(geometry, f"y_{side}"))
        ends = shapes3d.end_wheels(geometry, side)
        rec.log(f"{root}/sprockets_{side}", rr.Cylinders3D(
            lengths=np.full(2, 0.8 * width), radii=ends[:, 2] - t,
            centers=np.column_stack([ends[:, 0], np.full(2, y), ends[:, 1]]),
            rotation_axis_angles=axles_along_y(2), colors=[SPROCKET_COLOR]), static=True)
        rec.log(f"{root}/wheels_{side}", rr.Cylinders3D.from_fields(
            lengths=np.full(n, 0.8 * width), radii=np.full(n, r_w - t), rotation_axis_angles=axles_along_y(n)),
            static=True)
        length = shapes3d.belt_length(geometry, side)
        rec.log(f"{root}/track_{side}", rr.Boxes3D.from_fields(
            half_sizes=[[0.45 * length / k, 0.5 * width, 0.5 * t]], colors=[BELT_COLOR], fill_mode="solid"),
            static=True)
        rec.log(f"{root}/shoes_{side}", rr.Boxes3D.from_fields(
            half_sizes=[[0.5 * float(geometry.shoe_length), 0.55 * width, 0.65 * t]], fill_mode="solid"),
            static=True)
        for what, color, radius in (("shear", SHEAR_COLOR[side], 0.035), ("load", LOAD_COLOR[side], 0.02)):
            rec.log(f"{root}/{what}/{side}", rr.Arrows3D.from_fields(colors=[color], radii=[radius]), static=True)
    start, quats, lengths, radii = shapes3d.noses(geometry)
    rec.log(f"{root}/noses", rr.Capsules3D(translations=start, quaternions=quats, lengths=lengths, radii=radii,
                                           colors=[NOSE_COLOR]), static=True)
    rec.log(f"{root}/cog", rr.Points3D([[0.0, 0.0, 0.0]], colors=[COG_COLOR], radii=[0.05]), static=True)
    sx, sy = (float(v) for v in geometry.sensor)
    rec.log(f"{root}/sensor", rr.Points3D([[sx, sy, -float(geometry.cog_height) + PATH_Z]],
                                          colors=[SENSOR_COLOR], radii=[0.05]), static=True)


def _stack(cols, keys, default: float, rows: int) -> np.ndarray:
    """(rows, len(keys)) of the columns ``keys``, ``default`` where one is missing."""
    return np.column_stack([cols[k] if k in cols else np.full(rows, default) for k in keys])


def log_vehicle_motion_3d(rec, cols, geometry, times, root: str) -> None:
    """The temporal 3-D data of one 3-D vehicle at ``times`` (timedelta64[ns])."""
    import rerun as rr

    check_columns_3d(cols)
    index = [rr.TimeColumn(TIMELINE, duration=times)]
    N = times.size
    rot = pose.rotations(cols["yaw"], cols["pitch"], cols["roll"])
    origin = np.column_stack([cols["x"], cols["y"], cols["z"]])
    rec.send_columns(root, indexes=index, columns=rr.Transform3D.columns(
        translation=origin, quaternion=pose.quaternions(cols["yaw"], cols["pitch"], cols["roll"])))
    static_load = static_shoe_load(geometry)
    r_w = float(geometry.gear3d.wheel_radius)
    t = shapes3d.belt_thickness(geometry)
    for side in SIDES:
        n = shapes3d.wheel_count(geometry, side)
        numbers = range(1, n + 1)
        centres = shapes3d.wheel_centres(geometry, side, _stack(cols, [f"deflection_{side}_{i}" for i in numbers], 0.0, N))
        load_keys = [f"load_{side}_{i}" for i in numbers]
        loads = _stack(cols, load_keys, 0.0, N)
        touching = _stack(cols, [f"contact_{side}_{i}" for i in numbers], np.nan, N)
        touching = np.where(np.isnan(touching), loads > 0.0, touching > 0.5)
        colors = np.where(touching[..., None], np.array([*WHEEL_COLOR, 255]), np.array(LIFTED_COLOR))
        parts = [n] * N
        rec.send_columns(f"{root}/wheels_{side}", indexes=index, columns=rr.Cylinders3D.columns(
            centers=centres.reshape(-1, 3), colors=colors.reshape(-1, 4).astype(np.uint8)).partition(parts))
        k = shapes3d.link_count(geometry, side)
        links, angles = shapes3d.belt_links(geometry, side, centres[:, :, 2], k)
        quats = np.zeros((N * k, 4))
        quats[:, 1], quats[:, 3] = np.sin(0.5 * angles.ravel()), np.cos(0.5 * angles.ravel())
        rec.send_columns(f"{root}/track_{side}", indexes=index, columns=rr.Boxes3D.columns(
            centers=links.reshape(-1, 3), quaternions=quats).partition([k] * N))
        shoes = centres.copy()
        shoes[:, :, 2] += -r_w + 0.5 * t
        columns = {"centers": shoes.reshape(-1, 3)}
        if all(key in cols for key in load_keys):
            columns["colors"] = shoe_colors(loads, side, static_load).reshape(-1, 4)
        else:
            columns["colors"] = np.tile(SHOE_DARK.astype(np.uint8), (N * n, 1))
        rec.send_columns(f"{root}/shoes_{side}", indexes=index,
                         columns=rr.Boxes3D.columns(**columns).partition(parts))
        point, normal = contacts_in_hull(geometry, origin, rot, centres, r_w)
        if all(key in cols for key in load_keys):
            rec.send_columns(f"{root}/load/{side}", indexes=index, columns=rr.Arrows3D.columns(
                origins=point.reshape(-1, 3), vectors=(loads[..., None] * LOAD_SCALE * normal).reshape(-1, 3)
            ).partition(parts))
        qx_keys, qy_keys = [f"qx_{side}_{i}" for i in numbers], [f"qy_{side}_{i}" for i in numbers]
        if all(key in cols for key in qx_keys + qy_keys):
            along, across = tangent_axes(normal)
            force = (_stack(cols, qx_keys, 0.0, N)[..., None] * along + _stack(cols, qy_keys, 0.0, N)[..., None] * across)
            rec.send_columns(f"{root}/shear/{side}", indexes=index, columns=rr.Arrows3D.columns(
                origins=(point + ARROW_LIFT * normal).reshape(-1, 3),
                vectors=(force * SHEAR_SCALE).reshape(-1, 3)).partition(parts))


def contacts_in_hull(geometry, origin, rot, centres, radius):
    """Contact points and ground normals (N, n, 3) in the hull frame of the wheels at ``centres``
    (N, n, 3, hull frame) of the hull at ``origin`` (N, 3) with axes ``rot`` (N, 3, 3)."""
    N, n, _ = centres.shape
    world = origin[:, None, :] + np.einsum("rij,rwj->rwi", rot, centres)
    point, normal, found = contact.touch_points(getattr(geometry, "ground", None), world.reshape(-1, 3), radius)
    point_h = np.einsum("rji,rwj->rwi", rot, point.reshape(N, n, 3) - origin[:, None, :])
    normal_h = np.einsum("rji,rwj->rwi", rot, normal.reshape(N, n, 3))
    flat = ~found.reshape(N, n)
    point_h[flat] = centres[flat] - [0.0, 0.0, radius]
    normal_h[flat] = (0.0, 0.0, 1.0)
    return point_h, normal_h


def tangent_axes(normal: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(t, l) for hull-frame normals (…, 3): t the hull's x axis projected onto the plane normal
    to n (normalised), l = n x t (MODEL.md section 13)."""
    along = np.zeros_like(normal)
    along[..., 0] = 1.0
    along -= normal[..., :1] * normal
    along /= np.linalg.norm(along, axis=-1, keepdims=True)
    return along, np.cross(normal, along)


def log_paths_3d(rec, cols, geometry, path_root: str, cog_color=COG_COLOR) -> None:
    """The ground paths of a 3-D vehicle (module docstring; the CoG's in ``cog_color``); ``cols``
    at the 3-D rows."""
    import rerun as rr

    if not all(k in cols for k in POSE_COLUMNS):
        return
    rot = pose.rotations(cols["yaw"], cols["pitch"], cols["roll"])
    origin = np.column_stack([cols["x"], cols["y"], cols["z"]])
    h = float(geometry.cog_height)
    sx, sy = (float(v) for v in geometry.sensor)
    for what, point, color in (("cog", (0.0, 0.0, -h), cog_color), ("sensor", (sx, sy, -h), SENSOR_COLOR)):
        under = origin + rot @ np.asarray(point)
        on, normal, found = contact.touch_points(getattr(geometry, "ground", None), under, 0.0)
        strip = np.where(found[:, None], on + PATH_LIFT * normal, under + PATH_Z * rot[:, :, 2])
        rec.log(f"{path_root}/{what}", rr.LineStrips3D([strip], colors=[color], radii=[0.04]), static=True)
