"""What a recording draws, and in which colours and scales: the vehicle in 3-D (``world/<vehicle>``),
its ground paths (``world/path``), the plotted columns (``plots``) and boxes (``world/obstacles``).
This is the planar vehicle's drawing; the 3-D vehicle's (MODEL.md section 13) is ``drawing3d``'s,
with its ground under ``world/ground`` (``ground``).

Static entities under ``world/<vehicle>`` (logged once, in the body frame, so the one transform
on ``world/<vehicle>`` moves them all; shapes as in ``shapes``):

- ``hull``: the hull box between the belts (olive, see-through);
- ``track_<side>``: the belt, links about half a shoe length long round the road wheels, the
  drive sprocket (front) and the idler (rear), to scale;
- ``wheels_<side>``: the road wheels (radius r_w less the belt's thickness, on the belt);
- ``sprockets_<side>``: the drive sprocket and the idler (radius r_s less half the belt);
- ``cog``, ``sensor``: the CoG, and the sensor point on the ground.

Temporal entities (timeline ``sim_time``, at the 3-D rows):

- ``world/<vehicle>``: ``Transform3D``, translation (x, y, cog_height), rotation yaw about z as
  the quaternion (0, 0, sin(yaw/2), cos(yaw/2)), computed in float64, bounded for any yaw;
- ``shoes_<side>``: the loaded shoe under each road wheel (pl long, on the belt's ground run),
  shaded by its normal load from dark (no load) to the track's colour at twice the static load
  m g / n (``mass``, ``gravity`` of the geometry; 10 kN without them); a lifted shoe (load 0) is
  a pale, see-through ghost;
- ``shear/<side>``: ``Arrows3D``, the shear force (qx_<side>_i, qy_<side>_i) of each shoe in the
  body frame from the shoe centre on the ground, ``SHEAR_SCALE``; only when all those columns
  are there;
- ``load/<side>``: ``Arrows3D``, the normal load load_<side>_i of each shoe pointing up (the
  ground's push on the track), ``LOAD_SCALE``; a lifted wheel's arrow has zero length;
- ``plots/<column>``: ``Scalars``, every column but ``t``, the exact float64 values of the run.

Ground paths (static, world frame, z = ``PATH_Z``): ``world/path/cog`` (x, y) and
``world/path/sensor`` (sensor_x, sensor_y), ``LineStrips3D`` through the 3-D rows.

Colours: right track red shades, left track blue shades (shear arrows, loaded shoes), load
arrows orange (right) and cyan (left); hull olive; belts dark grey; wheels light grey; CoG path
yellow, sensor path magenta; boxes brown unless given a colour.
"""

from __future__ import annotations

import numpy as np

from . import shapes
from .checks import SIDES

TIMELINE = "sim_time"
SHEAR_SCALE = 2.0e-4
"""m per N: shear arrows are 1 m long per 5 kN (readable from the 3-D view's follow distance)."""
LOAD_SCALE = 1.0e-4
"""m per N: load arrows are 1 m long per 10 kN."""
SCALES_TEXT = f"arrows: shear 1 m per {1e-3 / SHEAR_SCALE:g} kN, load 1 m per {1e-3 / LOAD_SCALE:g} kN"
"""The arrow scales as the 3-D view's name states them."""
PATH_Z = 0.01
"""m: height of the ground paths above the ground plane."""
NO_MASS_LOAD = 1.0e4
"""N: the static shoe load that shading assumes when the geometry has no mass and gravity."""

SHEAR_COLOR = {"right": (230, 60, 60), "left": (60, 110, 230)}
LOAD_COLOR = {"right": (255, 165, 40), "left": (40, 200, 220)}
SHOE_DARK = np.array([60, 60, 60, 255], dtype=np.float64)
LIFTED_COLOR = (235, 235, 235, 70)
HULL_COLOR = (107, 115, 84, 170)   # see-through: the far belt and the arrows show
BELT_COLOR = (55, 55, 55)
WHEEL_COLOR = (185, 185, 185)
SPROCKET_COLOR = (140, 140, 150)
COG_COLOR = (240, 220, 40)
SENSOR_COLOR = (220, 60, 220)
BOX_COLOR = (150, 110, 70)


def _axles_along_y(n: int):
    import rerun as rr

    return [rr.RotationAxisAngle(axis=[1, 0, 0], degrees=90.0)] * n


def log_vehicle_shape(rec, geometry, root: str) -> None:
    """The static drawing of one vehicle under ``root`` (``world/vehicle``), body frame."""
    import rerun as rr

    center, half = shapes.hull_box(geometry)
    rec.log(f"{root}/hull", rr.Boxes3D(centers=[center], half_sizes=[half], colors=[HULL_COLOR],
                                       fill_mode="solid"), static=True)
    for side in SIDES:
        g = shapes.gear(geometry, side)
        xz, angle = shapes.links(g, 0.5 * float(geometry.shoe_length))
        k = angle.size
        rec.log(f"{root}/track_{side}", rr.Boxes3D(
            centers=np.column_stack([xz[:, 0], np.full(k, g.y), xz[:, 1]]),
            half_sizes=[[0.45 * g.belt_length / k, 0.5 * g.belt_width, 0.5 * g.belt_thickness]],
            rotation_axis_angles=[rr.RotationAxisAngle(axis=[0, 1, 0], radians=a) for a in angle],
            colors=[BELT_COLOR], fill_mode="solid"), static=True)
        n = g.wheel_x.size
        rec.log(f"{root}/wheels_{side}", rr.Cylinders3D(
            lengths=np.full(n, 0.8 * g.belt_width), radii=np.full(n, g.wheel_radius - g.belt_thickness),
            centers=np.column_stack([g.wheel_x, np.full(n, g.y), np.full(n, g.wheel_z)]),
            rotation_axis_angles=_axles_along_y(n), colors=[WHEEL_COLOR]), static=True)
        rec.log(f"{root}/sprockets_{side}", rr.Cylinders3D(
            lengths=np.full(2, 0.8 * g.belt_width),
            radii=[g.sprocket_radius - 0.5 * g.belt_thickness, (g.idler_radius or g.sprocket_radius) - 0.5 * g.belt_thickness],
            centers=[[g.sprocket[0], g.y, g.sprocket[1]], [g.idler[0], g.y, g.idler[1]]],
            rotation_axis_angles=_axles_along_y(2), colors=[SPROCKET_COLOR]), static=True)
        rec.log(f"{root}/shoes_{side}", rr.Boxes3D(
            centers=_shoe_centers(g), half_sizes=[_shoe_half_size(geometry, g)],
            colors=[SHOE_DARK.astype(np.uint8)], fill_mode="solid"), static=True)
    rec.log(f"{root}/cog", rr.Points3D([[0.0, 0.0, 0.0]], colors=[COG_COLOR], radii=[0.05]),
            static=True)
    sx, sy = (float(v) for v in geometry.sensor)
    ground = -float(geometry.cog_height)
    rec.log(f"{root}/sensor", rr.Points3D([[sx, sy, ground + PATH_Z]], colors=[SENSOR_COLOR],
                                          radii=[0.05]), static=True)


def _shoe_centers(g: shapes.Gear) -> np.ndarray:
    """(n, 3): the loaded shoes on the belt's ground run, under the road wheels."""
    n = g.wheel_x.size
    return np.column_stack([g.wheel_x, np.full(n, g.y), np.full(n, g.ground + 0.5 * g.belt_thickness)])


def _shoe_half_size(geometry, g: shapes.Gear) -> list[float]:
    return [0.5 * float(geometry.shoe_length), 0.55 * g.belt_width, 0.65 * g.belt_thickness]


def static_shoe_load(geometry) -> float:
    """N: m g / (number of road wheels), the load a shoe carries at rest on level ground."""
    m, grav = getattr(geometry, "mass", None), getattr(geometry, "gravity", None)
    n = sum(len(getattr(geometry, f"wheel_x_{side}")) for side in SIDES)
    if m is None or grav is None:
        return NO_MASS_LOAD
    return float(m) * float(grav) / n


def shoe_colors(loads: np.ndarray, side: str, static_load: float) -> np.ndarray:
    """RGBA (…, 4) uint8 of shoes carrying ``loads`` [N]: dark at 0 to the track's shear colour
    at twice ``static_load``; ``LIFTED_COLOR`` where a shoe carries nothing (load <= 0)."""
    f = np.clip(np.asarray(loads, dtype=np.float64) / (2.0 * static_load), 0.0, 1.0)[..., None]
    bright = np.array([*SHEAR_COLOR[side], 255], dtype=np.float64)
    rgba = SHOE_DARK + f * (bright - SHOE_DARK)
    rgba[np.asarray(loads) <= 0.0] = LIFTED_COLOR
    return np.round(rgba).astype(np.uint8)


def log_vehicle_motion(rec, cols, geometry, times, root: str) -> None:
    """The temporal 3-D data of one vehicle at ``times`` (timedelta64[ns]), ``cols`` at those rows."""
    import rerun as rr

    index = [rr.TimeColumn(TIMELINE, duration=times)]
    N = times.size
    H = float(geometry.cog_height)
    yaw = cols["yaw"]
    quat = np.zeros((N, 4))
    quat[:, 2] = np.sin(0.5 * yaw)
    quat[:, 3] = np.cos(0.5 * yaw)
    translation = np.column_stack([cols["x"], cols["y"], np.full(N, H)])
    rec.send_columns(root, indexes=index,
                     columns=rr.Transform3D.columns(translation=translation, quaternion=quat))
    static_load = static_shoe_load(geometry)
    for side in SIDES:
        xs = np.asarray(getattr(geometry, f"wheel_x_{side}"), dtype=np.float64)
        n = xs.size
        y = float(getattr(geometry, f"y_{side}"))
        origins = np.column_stack([xs, np.full(n, y), np.full(n, -H)])  # shoe centres, ground
        qx_keys = [f"qx_{side}_{i}" for i in range(1, n + 1)]
        qy_keys = [f"qy_{side}_{i}" for i in range(1, n + 1)]
        if all(k in cols for k in qx_keys + qy_keys):
            vec = np.zeros((N, n, 3))
            vec[:, :, 0] = np.column_stack([cols[k] for k in qx_keys]) * SHEAR_SCALE
            vec[:, :, 1] = np.column_stack([cols[k] for k in qy_keys]) * SHEAR_SCALE
            rec.log(f"{root}/shear/{side}", rr.Arrows3D.from_fields(
                origins=origins, colors=[SHEAR_COLOR[side]], radii=[0.035]), static=True)
            rec.send_columns(f"{root}/shear/{side}", indexes=index,
                             columns=rr.Arrows3D.columns(vectors=vec.reshape(N * n, 3)).partition([n] * N))
        load_keys = [f"load_{side}_{i}" for i in range(1, n + 1)]
        if all(k in cols for k in load_keys):
            loads = np.column_stack([cols[k] for k in load_keys])
            vec = np.zeros((N, n, 3))
            vec[:, :, 2] = loads * LOAD_SCALE
            rec.log(f"{root}/load/{side}", rr.Arrows3D.from_fields(
                origins=origins, colors=[LOAD_COLOR[side]], radii=[0.02]), static=True)
            rec.send_columns(f"{root}/load/{side}", indexes=index,
                             columns=rr.Arrows3D.columns(vectors=vec.reshape(N * n, 3)).partition([n] * N))
            colors = shoe_colors(loads, side, static_load).reshape(N * n, 4)
            rec.send_columns(f"{root}/shoes_{side}", indexes=index,
                             columns=rr.Boxes3D.columns(colors=colors).partition([n] * N))


def log_series(rec, names, plots_root: str, colors: dict, label: str | None = None) -> None:
    """Each plotted column's line colour (``colors``: column -> RGB) and name ("<label>
    <column>" in a scene, else the column), once."""
    import rerun as rr

    for k in names:
        if k != "t":
            rec.log(f"{plots_root}/{k}", rr.SeriesLines(colors=[colors.get(k, COG_COLOR)],
                                                        names=[f"{label} {k}" if label else k]), static=True)


def log_plots(rec, cols, times, plots_root: str) -> None:
    """Every column but ``t`` as ``<plots_root>/<column>`` at ``times`` (a NaN, such as beta below
    ``physics.outputs.V_DIRECTION``, is a gap in the line)."""
    import rerun as rr

    index = [rr.TimeColumn(TIMELINE, duration=times)]
    for k, a in cols.items():
        if k == "t":
            continue
        rec.send_columns(f"{plots_root}/{k}", indexes=index, columns=rr.Scalars.columns(scalars=a))


def log_paths(rec, cols, path_root: str, cog_color=COG_COLOR) -> None:
    """The ground paths of the CoG (in ``cog_color``) and the sensor: ``cols`` holds x, y (and
    sensor_x, sensor_y) at the 3-D rows."""
    import rerun as rr

    for what, xk, yk, color in (("cog", "x", "y", cog_color),
                                ("sensor", "sensor_x", "sensor_y", SENSOR_COLOR)):
        if xk in cols and yk in cols:
            strip = np.column_stack([cols[xk], cols[yk], np.full(cols[xk].size, PATH_Z)])
            rec.log(f"{path_root}/{what}", rr.LineStrips3D([strip], colors=[color], radii=[0.04]),
                    static=True)


def log_box(rec, box) -> None:
    """A box of a scene (``scene.Box``): static, or its poses at its times."""
    import rerun as rr

    entity = f"world/obstacles/{box.name}"
    if box.times is None:
        rec.log(entity, rr.Boxes3D(centers=[box.center], half_sizes=[box.half_sizes],
                                   quaternions=[rr.Quaternion(xyzw=box.quat)], colors=[box.color],
                                   fill_mode="solid"),
                static=True)
        return
    t = np.concatenate(box.times)
    order = np.argsort(t, kind="stable")
    rec.log(entity, rr.Boxes3D(half_sizes=[box.half_sizes], colors=[box.color], fill_mode="solid"),
            static=True)
    rec.send_columns(entity, indexes=[rr.TimeColumn(TIMELINE, duration=nanoseconds(t[order]))],
                     columns=rr.Transform3D.columns(translation=np.concatenate(box.centers)[order],
                                                    quaternion=np.concatenate(box.quats)[order]))


def nanoseconds(t: np.ndarray) -> np.ndarray:
    """Times [s] as exact nanoseconds, ``timedelta64[ns]`` (``round(t·1e9)``): rerun 0.41 reads
    float durations as seconds truncated to ns, and plain int64 durations as whole seconds."""
    return np.round(t * 1e9).astype(np.int64).astype("timedelta64[ns]")

