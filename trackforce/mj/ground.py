"""The ground of a scene for the 3-D vehicle (MODEL.md section 13): a tilted plane, the world geoms
of an MJCF file, a heightfield of bumps, and a terrain per ground geom.

The ground is the world body's geoms (planes, heightfields, boxes, meshes): the 3-D vehicle's
wheel spheres and track noses meet them through MuJoCo's contacts. A geom may carry its own
terrain in the custom numeric ``tf_ground_<geom name>`` = "mu K f_r" (MODEL.md sections 6-7);
elsewhere the vehicle's ``tf_terrain`` holds.

A tilted plane with grade theta and cross slope phi [deg] is z = x tan(theta) + y tan(phi) in the
world frame: positive grade rises towards +x (a vehicle at yaw 0 faces uphill), positive cross
slope rises towards +y (its left side is higher).
"""

from __future__ import annotations

import contextlib
import math
import warnings
from pathlib import Path

import mujoco
import numpy as np

from ..physics.params import Terrain
from . import mujoco_warnings
from .inertia import saved_quaternion, six_digits

TERRAIN_PREFIX = "tf_ground_"
"""A world geom's own terrain: ``<numeric name="tf_ground_<geom>" data="mu K f_r"/>``."""
MAX_SLOPE_DEG = 60.0
"""Steepest grade or cross slope of a tilted plane [deg]: beyond any tracked vehicle's reach."""
HFIELD_CELL_PER_WHEEL = 1.0
"""A heightfield's cell may be at most this many road-wheel radii across: a coarser grid turns a
wheel sphere's contact into jumps from facet to facet (and MuJoCo's heightfield contacts are
per facet)."""


def slope_frame(grade_deg: float, cross_slope_deg: float) -> np.ndarray:
    """The rotation (3, 3) whose columns are the tilted plane's axes in the world: x along the
    plane above world x, z its upward normal."""
    tg, tc = math.tan(math.radians(grade_deg)), math.tan(math.radians(cross_slope_deg))
    x = np.array([1.0, 0.0, tg]) / math.hypot(1.0, tg)
    z = np.array([-tg, -tc, 1.0]) / math.sqrt(1.0 + tg * tg + tc * tc)
    return np.column_stack([x, np.cross(z, x), z])


def world_planes(spec: mujoco.MjSpec) -> list:
    """The plane geoms that are direct children of the world body (outside any frame)."""
    return [g for g in spec.worldbody.geoms if g.type == mujoco.mjtGeom.mjGEOM_PLANE and g.frame is None]


def tilt(spec: mujoco.MjSpec, grade_deg: float, cross_slope_deg: float) -> None:
    """Turn every world plane of ``spec`` about the world origin onto the tilted plane (a plane
    named "ground" is added if there is none); ValueError beyond MAX_SLOPE_DEG."""
    for name, v in (("grade", grade_deg), ("cross slope", cross_slope_deg)):
        if not abs(v) <= MAX_SLOPE_DEG:
            raise ValueError(f"a {name} of {v:g} deg is steeper than {MAX_SLOPE_DEG:g} deg")
    r = slope_frame(grade_deg, cross_slope_deg)
    planes = world_planes(spec) or [spec.worldbody.add_geom(name="ground", type=mujoco.mjtGeom.mjGEOM_PLANE,
                                                            size=[0, 0, 0.05])]
    for g in planes:
        turned = np.zeros(4)
        mujoco.mju_mat2Quat(turned, r.flatten())
        q = np.zeros(4)
        mujoco.mju_mulQuat(q, turned, np.asarray(g.quat, float) / np.linalg.norm(g.quat))
        g.quat = list(saved_quaternion(q))
        g.pos = [six_digits(v) for v in r @ np.asarray(g.pos, float)]


def merge(spec: mujoco.MjSpec, path: str | Path) -> list[str]:
    """Replace the world planes of ``spec`` by the world of the MJCF file ``path``: its world
    geoms (the ground) and bodies, with their assets. Asset files are made absolute, so the
    merged scene compiles and saves from anywhere. Returns the names of the merged world geoms;
    ValueError (MuJoCo's message) if the file does not load."""
    path = Path(path).resolve()
    ground = mujoco.MjSpec.from_file(str(path))
    for kind, folder in (("hfields", ground.meshdir), ("meshes", ground.meshdir), ("skins", ground.meshdir),
                         ("textures", ground.texturedir)):
        for asset in getattr(ground, kind):
            name = getattr(asset, "file", "")
            if name and not Path(name).is_absolute():
                asset.file = str((path.parent / (folder or "") / name).resolve())
    names = [g.name for g in ground.worldbody.geoms]
    for g in world_planes(spec):
        spec.delete(g)
    with _no_prefix_note():
        spec.attach(ground, frame=spec.worldbody.add_frame(), prefix="")
    return names


@contextlib.contextmanager
def _no_prefix_note():
    """Without MuJoCo's note that an attachment with an empty prefix may clash with the scene's
    names (given when attaching and at each compile): the ground's names are the file's on
    purpose (``tf_ground_<geom>``), and a clash fails the compile, naming it."""
    with warnings.catch_warnings(), mujoco_warnings.recording() as seen:
        warnings.filterwarnings("ignore", message=".*empty prefix")
        before = len(seen)
        try:
            yield
        finally:
            seen[before:] = [m for m in seen[before:] if "empty prefix" not in m]


def compile_quietly(spec: mujoco.MjSpec) -> mujoco.MjModel:
    """``spec.compile()`` without the empty-prefix note of a merged ground (``merge``)."""
    with _no_prefix_note():
        return spec.compile()


def bumps(spec: mujoco.MjSpec, name: str = "bumps", amplitude: float = 0.1, wavelength: float = 1.0,
          length: float = 60.0, width: float = 20.0, cell: float = 0.05, centre=(0.0, 0.0)) -> mujoco.MjsGeom:
    """Add to ``spec``'s world a heightfield geom ``name`` (and its asset ``name``) of egg-crate
    bumps, z = A sin(2 pi x / L) sin(2 pi y / L) [m] with A = ``amplitude``, L = ``wavelength``
    (world x, y), ``length`` x ``width`` [m] around ``centre`` on a grid of ``cell`` [m]: +-0.1 m
    at 1 m by default, the ground of the heightfield checks of MODEL.md section 13 and of the
    benchmarks. Its surface spans z = -A ... +A; the base goes 0.1 m below."""
    ncol = int(round(length / cell)) + 1
    nrow = int(round(width / cell)) + 1
    x = centre[0] + np.linspace(-length / 2, length / 2, ncol)
    y = centre[1] + np.linspace(-width / 2, width / 2, nrow)
    z = amplitude * np.outer(np.sin(2 * np.pi * y / wavelength), np.sin(2 * np.pi * x / wavelength))
    elevation = (z + amplitude) / (2.0 * amplitude)       # MuJoCo's elevation data run 0 ... 1
    spec.add_hfield(name=name, size=[length / 2, width / 2, 2.0 * amplitude, 0.1], nrow=nrow, ncol=ncol,
                    userdata=[float(v) for v in elevation.flatten()])
    return spec.worldbody.add_geom(name=name, type=mujoco.mjtGeom.mjGEOM_HFIELD, hfieldname=name,
                                   pos=[centre[0], centre[1], -amplitude], rgba=[0.35, 0.4, 0.3, 1])


def set_terrain(spec: mujoco.MjSpec, geom: str, terrain: Terrain) -> None:
    """Give the world geom ``geom`` its own terrain (the numeric ``tf_ground_<geom>``)."""
    data = [terrain.friction, terrain.shear_modulus, terrain.motion_resistance]
    num = spec.numeric(TERRAIN_PREFIX + geom)
    if num is None:
        spec.add_numeric(name=TERRAIN_PREFIX + geom, data=data)
    else:
        num.data = data


def terrains(model: mujoco.MjModel) -> dict[int, Terrain]:
    """The ground geoms with their own terrain: geom id -> Terrain, from the ``tf_ground_*``
    numerics; ValueError naming a numeric whose geom does not exist or whose values are bad."""
    out = {}
    for k in range(model.nnumeric):
        name = model.numeric(k).name
        if not name.startswith(TERRAIN_PREFIX):
            continue
        geom = name[len(TERRAIN_PREFIX):]
        gid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, geom)
        if gid < 0:
            raise ValueError(f"numeric {name}: the model has no geom {geom!r}")
        data = np.asarray(model.numeric(k).data, float)
        if data.size != 3:
            raise ValueError(f"numeric {name} must hold 3 values (mu K f_r), has {data.size}")
        try:
            out[gid] = Terrain(*(float(v) for v in data))
        except ValueError as e:
            raise ValueError(f"numeric {name}: {e}") from None
    return out


def coarse_heightfields(model: mujoco.MjModel, wheel_radius: float) -> list[str]:
    """One line per world heightfield geom whose grid cell is wider than HFIELD_CELL_PER_WHEEL road-
    wheel radii (``wheel_radius`` [m]); empty when every heightfield is fine enough."""
    out = []
    for g in range(model.ngeom):
        if model.geom_type[g] != mujoco.mjtGeom.mjGEOM_HFIELD or model.geom_bodyid[g] != 0:
            continue
        h = model.geom_dataid[g]
        cells = (2.0 * model.hfield_size[h][0] / max(1, model.hfield_ncol[h] - 1),
                 2.0 * model.hfield_size[h][1] / max(1, model.hfield_nrow[h] - 1))
        if max(cells) > HFIELD_CELL_PER_WHEEL * wheel_radius:
            name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, g) or f"geom {g}"
            out.append(f"heightfield {name!r}: cells of {cells[0]:.3g} x {cells[1]:.3g} m are coarser than the road "
                       f"wheel (r_w = {wheel_radius:g} m): use cells of at most r_w")
    return out


def height(model: mujoco.MjModel, data: mujoco.MjData, x: float, y: float, top: float | None = None) -> float | None:
    """The height [m] of the ground (the world body's geoms, whatever else stands on it) at world
    (x, y): the highest hit of a ray cast down from ``top`` (default: above the whole model).
    None where there is no ground. ``data`` needs its kinematics (``mj_kinematics``)."""
    z = float(model.stat.center[2] + 10.0 * model.stat.extent + 100.0) if top is None else float(top)
    pnt, down = np.array([x, y, z]), np.array([0.0, 0.0, -1.0])
    best = None
    for g in np.flatnonzero(model.geom_bodyid == 0):
        kind = model.geom_type[g]
        if kind == mujoco.mjtGeom.mjGEOM_HFIELD:
            dist = mujoco.mj_rayHfield(model, data, int(g), pnt, down)
        elif kind == mujoco.mjtGeom.mjGEOM_MESH:
            dist = mujoco.mj_rayMesh(model, data, int(g), pnt, down)
        else:
            dist = mujoco.mju_rayGeom(data.geom_xpos[g], data.geom_xmat[g], model.geom_size[g], pnt, down, int(kind))
        if dist >= 0.0 and (best is None or dist < best):
            best = dist
    return None if best is None else z - best
