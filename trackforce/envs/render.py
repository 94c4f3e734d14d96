"""``render_mode="rgb_array"``: frames from MuJoCo's own renderer, following the vehicle.

Frames are (480, 640, 3) uint8, seen from behind and above the vehicle at 6 B (the tread) and
25 deg down, with the route drawn in: the target waypoint as a green post, those after it
yellow, the ones reached grey. Rendering reads a copy of the state (``mj_kinematics`` on a
separate MjData), so it never changes a trajectory.

It needs an OpenGL context. Headless, set ``MUJOCO_GL=egl`` (Mesa's software EGL works without a
GPU; about 50 ms a frame) or ``MUJOCO_GL=osmesa`` (``apt-get install libosmesa6``) before
importing mujoco. Without one, ``render()`` raises ``RenderUnavailable`` with that advice;
``render_mode=None`` (the default) never touches OpenGL.
"""

from __future__ import annotations

import math
import os

import mujoco
import numpy as np

from . import kernel
from .world import HFIELD, RENDER_SIZE

_COLOURS = {"target": (0.2, 0.85, 0.3, 1.0), "ahead": (0.95, 0.8, 0.2, 0.9), "done": (0.6, 0.6, 0.6, 0.6)}


class RenderUnavailable(RuntimeError):
    """No OpenGL context for MuJoCo's renderer (the message says how to get one)."""


class Renderer:
    """MuJoCo's offscreen renderer of one environment's ``model`` (of ``world``): ``frame``."""

    def __init__(self, world, model):
        self.world, self.model = world, model
        try:
            self._r = mujoco.Renderer(model, *RENDER_SIZE)
        except Exception as e:   # no display and no EGL/OSMesa: MuJoCo's own error, several kinds
            raise RenderUnavailable(
                f"render_mode='rgb_array' needs an OpenGL context (MUJOCO_GL={os.environ.get('MUJOCO_GL', 'unset')}): "
                f"headless, set MUJOCO_GL=egl (or osmesa, apt-get install libosmesa6) before importing mujoco "
                f"({type(e).__name__}: {e})") from None
        self._data = mujoco.MjData(model)
        self._camera = mujoco.MjvCamera()
        self._camera.type = mujoco.mjtCamera.mjCAMERA_FREE
        self._camera.distance = 6.0 * world.tread
        self._camera.elevation = -25.0
        self._uploaded = None

    def frame(self, data, episodes, i: int) -> np.ndarray:
        """The frame of environment i (its ``data``, and its route from ``episodes``)."""
        w = self.world
        if w.ground is not None and self._uploaded is not episodes.surfaces[i]:
            mujoco.mjr_uploadHField(self.model, self._r._mjr_context, self.model.hfield(HFIELD).id)
            self._uploaded = episodes.surfaces[i]
        self._data.qpos[:] = data.qpos
        mujoco.mj_kinematics(self.model, self._data)
        f = episodes.batch.features[i]
        self._camera.lookat[:] = (f[kernel.F_X], f[kernel.F_Y], f[kernel.F_Z] + 0.5 * w.decl.vehicle.cog_height)
        self._camera.azimuth = math.degrees(f[kernel.F_YAW])
        self._r.update_scene(self._data, self._camera)
        self._route(episodes, i)
        return self._r.render()

    def _route(self, episodes, i: int) -> None:
        scene, w = self._r.scene, self.world
        b = w.tread
        for k, (x, y) in enumerate(episodes.waypoints[i]):
            if scene.ngeom >= scene.maxgeom:
                break
            kind = "done" if k < episodes.target[i] else "target" if k == episodes.target[i] else "ahead"
            z = episodes.heights[i, k] if w.ground is not None else 0.0
            mujoco.mjv_initGeom(scene.geoms[scene.ngeom], mujoco.mjtGeom.mjGEOM_CYLINDER,
                                np.array([w.config.reach * b, 0.01 * b, 0.0]),
                                np.array([x, y, z + 0.01 * b]), np.eye(3).ravel(), np.array(_COLOURS[kind], np.float32))
            scene.ngeom += 1
            mujoco.mjv_initGeom(scene.geoms[scene.ngeom], mujoco.mjtGeom.mjGEOM_CYLINDER,
                                np.array([0.04 * b, 0.6 * b, 0.0]), np.array([x, y, z + 0.6 * b]),
                                np.eye(3).ravel(), np.array(_COLOURS[kind], np.float32))
            scene.ngeom += 1

    def close(self) -> None:
        self._r.close()
