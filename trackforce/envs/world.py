"""The MuJoCo model of a task: one vehicle on flat ground (Waypoints-v0) or on a heightfield drawn
per episode (Terrain-v0), compiled once; each environment steps its own copy of it.

``World(config)`` builds and compiles the model (the vehicle ``v/`` through ``add_vehicle``,
planar on a plane, or the 3-D hull of MODEL.md section 13 on a heightfield) and reads what the
environments need of it once: the plugin row's columns and address, the tread B, the time step
and ``frame_skip``, the action's scale. Per episode, on an environment's own model:
``set_terrain`` (mu, K, f_r into ``v/tf_terrain``, then ``plugin.pack``), ``set_ground`` (the
heightfield's elevations; ``ground_height`` evaluates the same surface), and ``place`` (the
vehicle at rest at a pose: ``mj_resetData``, then the planar joints or ``mj.placement``).
"""

from __future__ import annotations

import copy
import math
import warnings

import mujoco
import numpy as np

from ..mj import body3d, declare, ground, placement
from ..mj.plugin import output_columns, pack, register
from ..mj.plugin.layout import SENSOR_SUFFIX
from ..mj.scene import add_vehicle
from ..mj.vehicles import builtin_names, scene_path, vehicle_path
from ..physics.params import Terrain
from . import kernel
from .config import CONTROL_PERIOD, PAPER_MASS, TRACTION, Ground, TaskConfig

PREFIX = "v/"
"""The vehicle's prefix in every task model."""
HFIELD = "ground"
"""Terrain-v0's heightfield geom and asset."""
RENDER_SIZE = (480, 640)
"""(height, width) [px] of ``render()``'s frames (the model's offscreen buffer is this size)."""
_NROLE = int(mujoco.mjtTextureRole.mjNTEXROLE)


def _rgb_roles(texture: str) -> list[str]:
    """A material's texture names, one per role, ``texture`` as its RGB: all ``mjNTEXROLE`` of
    them (MuJoCo 4.0.1's ``MjSpec.copy`` keeps a shorter list, which the copy cannot compile)."""
    return ["", texture] + [""] * (_NROLE - 2)


def _vehicle_basics(vehicle: str) -> tuple[float, float, float, float]:
    """(time step [s], mass [kg], r_s [m], r_w [m]) of a vehicle, from its MJCF alone (no plugin)."""
    path = vehicle_path(vehicle) if vehicle in builtin_names() else vehicle
    try:
        spec = mujoco.MjSpec.from_file(str(path))
    except Exception as e:   # MuJoCo's parser: ValueError with its message
        raise ValueError(f"option vehicle: {vehicle!r} is no built-in vehicle ({', '.join(builtin_names())}) "
                         f"and no loadable MJCF file ({e})") from None
    dt = 0.001
    if vehicle in builtin_names():
        dt = float(mujoco.MjSpec.from_file(str(scene_path(vehicle))).option.timestep)
    model = spec.compile()
    hull = model.body("hull").id
    r_s = float(model.numeric("tf_sprocket_radius").data[0])
    try:
        r_w = float(model.numeric("tf_wheel").data[0])
    except KeyError:
        r_w = body3d.WHEEL_DEFAULT[0]
    return dt, float(model.body_subtreemass[hull]), r_s, r_w


class World:
    """A task's compiled model and the facts about it the environments share (read-only)."""

    def __init__(self, config: TaskConfig):
        register()
        self.config = config
        dt, mass, r_s, r_w = _vehicle_basics(config.vehicle)
        self.timestep = dt
        self.frame_skip = config.frame_skip or max(1, round(CONTROL_PERIOD / dt))
        self.period = self.frame_skip * dt
        torque = 0.5 * TRACTION * mass * 9.81 * r_s
        self.action_scale = torque if config.drivetrain == "torque" else config.speed
        """ctrl of an action of +1: [N m] sprocket torque (torque drivetrain), else [m/s] track speed."""
        spec = mujoco.MjSpec()
        spec.option.timestep = dt
        spec.visual.global_.offheight, spec.visual.global_.offwidth = RENDER_SIZE
        spec.visual.headlight.ambient = [0.3, 0.3, 0.3]
        spec.worldbody.add_light(name="sun", type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL, pos=[0, 0, 50], dir=[0.3, 0.4, -1.0],
                                 diffuse=[0.6, 0.6, 0.6], castshadow=False)
        spec.add_texture(name="grid", type=mujoco.mjtTexture.mjTEXTURE_2D, builtin=mujoco.mjtBuiltin.mjBUILTIN_CHECKER,
                         rgb1=[0.32, 0.36, 0.30], rgb2=[0.38, 0.42, 0.35], width=256, height=256)
        spec.add_material(name="grid", textures=_rgb_roles("grid"), texrepeat=[1, 1], texuniform=True)
        self.ground = config.ground
        self.zmax = 0.0
        """[m] the heightfield's surface spans -zmax ... +zmax (0: flat ground)."""
        scale = mass / PAPER_MASS
        drive = {} if config.drivetrain == "kinematic" else {
            "sprocket_inertia": 40.0 * scale, "servo_gain": 2.0e4 * scale, "torque_limit": torque}
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")          # MuJoCo's notes on the prefix and spec copies
            if config.ground is None:
                spec.worldbody.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 0.05],
                                        material="grid")
                add_vehicle(spec, config.vehicle, prefix=PREFIX, drivetrain=config.drivetrain, **drive)
            else:
                self._add_heightfield(spec, config.ground, r_w, mass)
                add_vehicle(spec, config.vehicle, prefix=PREFIX, body="3d", drivetrain=config.drivetrain, **drive)
            self.model = ground.compile_quietly(spec)
        self.spec = spec
        """The scene as built (the Warp backend puts it on the device without the plugin)."""
        self.decl = declare.read_vehicle(self.model, PREFIX)
        v = self.decl.vehicle
        self.tread = float(v.left.y - v.right.y)
        self.mass = float(v.mass)
        self.base_terrain = self.decl.terrain
        self.columns = output_columns(self.model, PREFIX)
        """The plugin row's names (SCENARIO.md columns, then ``plugin_status``)."""
        sid = self.model.sensor(PREFIX + SENSOR_SUFFIX).id
        self.row_adr = int(self.model.sensor_adr[sid])
        self.body3d = self.decl.body == "3d"
        self.shoe_x = np.array([*v.right.wheel_x, *v.left.wheel_x], float)
        self.shoe_y = np.array([v.right.y] * v.right.n + [v.left.y] * v.left.n, float)
        self.index, self.real = self._layouts(r_s)

    def _layouts(self, r_s: float) -> tuple[np.ndarray, np.ndarray]:
        d, col = self.decl, self.columns.index
        index = np.zeros(kernel.INDEX_SIZE, np.int64)
        if self.body3d:
            index[kernel.I_QPOS], index[kernel.I_QVEL] = d.body3d.free_qpos[0], d.body3d.free_dof[0]
        else:
            index[kernel.I_QPOS], index[kernel.I_QVEL] = d.qpos[0], d.dof[0]
            if d.qpos[1] != d.qpos[0] + 1 or d.qpos[2] != d.qpos[0] + 2 or d.dof[2] != d.dof[0] + 2:
                raise ValueError("the vehicle's planar joints are not consecutive in qpos and qvel")
        index[kernel.I_SPROCKET_R], index[kernel.I_SPROCKET_L] = d.sprockets
        index[kernel.I_ACT_R], index[kernel.I_ACT_L] = d.actuators
        for slot, name in ((kernel.I_VX, "vx"), (kernel.I_VY, "vy"), (kernel.I_OMEGA, "omega"),
                           (kernel.I_VT_R, "vt_right"), (kernel.I_VT_L, "vt_left"), (kernel.I_STATUS, "status"),
                           (kernel.I_PLUGIN, "plugin_status"), (kernel.I_QX, "qx_right_1"),
                           (kernel.I_QY, "qy_right_1")):
            index[slot] = col(name)
        index[kernel.I_NSHOE] = self.shoe_x.size
        index[kernel.I_BODY3D] = int(self.body3d)
        real = np.zeros(kernel.REAL_SIZE)
        real[kernel.R_X0], real[kernel.R_Y0] = d.origin
        real[kernel.R_YAW0] = d.yaw0
        real[kernel.R_DT] = self.timestep
        real[kernel.R_SPROCKET] = r_s
        return index, real

    # -- per environment -------------------------------------------------------------------------
    def copy(self) -> mujoco.MjModel:
        """A model of its own for one environment (its terrain and ground change per episode)."""
        return copy.copy(self.model)

    def set_terrain(self, model: mujoco.MjModel, terrain: Terrain) -> None:
        """The vehicle's (mu, K, f_r) in ``model``, packed for the plugin (MODEL.md sections 6-7)."""
        k = model.numeric(PREFIX + "tf_terrain").id
        adr = int(model.numeric_adr[k])
        values = declare.terrain_values(terrain.friction, terrain.shear_modulus, terrain.motion_resistance)
        model.numeric_data[adr:adr + declare.TERRAIN_SIZE] = values
        pack(model, PREFIX)

    def place(self, model: mujoco.MjModel, data: mujoco.MjData, x: float, y: float, yaw: float) -> None:
        """Reset ``data`` and put the vehicle's CoG at rest at (x, y) [m], heading ``yaw`` [rad]."""
        mujoco.mj_resetData(model, data)
        d = self.decl
        if self.body3d:
            placement.place(model, data, d, x, y, yaw)
            return
        data.qpos[d.qpos[0]] = x - d.origin[0]
        data.qpos[d.qpos[1]] = y - d.origin[1]
        data.qpos[d.qpos[2]] = yaw - d.yaw0

    # -- Terrain-v0's heightfield ----------------------------------------------------------------
    def _add_heightfield(self, spec: mujoco.MjSpec, g: Ground, r_w: float, mass: float) -> None:
        b = self._tread_of(spec)
        half = g.half_size * b
        n = int(math.ceil(2.0 * half / r_w)) + 1
        self.zmax = (2.0 * g.hill_height + g.bump_height) * b
        self._grid = np.linspace(-half, half, n)
        self.half_size = half
        spec.add_hfield(name=HFIELD, size=[half, half, 2.0 * self.zmax, 0.1 * b], nrow=n, ncol=n,
                        userdata=[0.5] * (n * n))
        spec.worldbody.add_geom(name=HFIELD, type=mujoco.mjtGeom.mjGEOM_HFIELD, hfieldname=HFIELD,
                                pos=[0.0, 0.0, -self.zmax], material="grid")

    def _tread_of(self, spec: mujoco.MjSpec) -> float:
        probe = mujoco.MjSpec.from_file(str(vehicle_path(self.config.vehicle) if self.config.vehicle in builtin_names()
                                            else self.config.vehicle))
        sites = [s for s in probe.sites if s.name.startswith("shoe_")]
        ys = [float(s.pos[1]) for s in sites]
        return max(ys) - min(ys)

    def draw_ground(self, rng) -> np.ndarray:
        """The parameters of an episode's heightfield, drawn from ``rng``: rows (cx, cy, h, sigma)
        of the hills [m], then (A, L, phase x, phase y) of the bumps."""
        g, b = self.ground, self.tread
        reach = g.half_size * b
        hills = np.empty((g.hills + 1, 4))
        for k in range(g.hills):
            hills[k] = (rng.uniform(-reach, reach), rng.uniform(-reach, reach),
                        rng.uniform(-g.hill_height, g.hill_height) * b, rng.uniform(*g.hill_width) * b)
        hills[g.hills] = (rng.uniform(0.0, g.bump_height) * b, rng.uniform(*g.bump_wavelength) * b,
                          rng.uniform(0.0, 2 * math.pi), rng.uniform(0.0, 2 * math.pi))
        return hills

    def ground_height(self, surface: np.ndarray, x, y) -> np.ndarray:
        """[m] the surface ``surface`` (``draw_ground``) at world (x, y), clipped to the field's range."""
        x, y = np.asarray(x, float), np.asarray(y, float)
        z = np.zeros(np.broadcast(x, y).shape)
        for cx, cy, h, s in surface[:-1]:
            z += h * np.exp(-((x - cx) ** 2 + (y - cy) ** 2) / (2.0 * s * s))
        a, wl, px, py = surface[-1]
        z += a * np.sin(2 * math.pi * x / wl + px) * np.sin(2 * math.pi * y / wl + py)
        return np.clip(z, -self.zmax, self.zmax)

    def set_ground(self, model: mujoco.MjModel, surface: np.ndarray) -> None:
        """Write the surface into ``model``'s heightfield (elevations 0 ... 1 over its z range)."""
        x, y = np.meshgrid(self._grid, self._grid)        # rows along y, columns along x (MuJoCo's order)
        z = self.ground_height(surface, x, y)
        h = model.hfield(HFIELD).id
        adr, n = int(model.hfield_adr[h]), int(model.hfield_nrow[h] * model.hfield_ncol[h])
        model.hfield_data[adr:adr + n] = ((z + self.zmax) / (2.0 * self.zmax)).ravel()
