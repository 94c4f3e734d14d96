"""The single environments: ``WaypointsEnv`` (``trackforce/Waypoints-v0``) and ``TerrainEnv``
(``trackforce/Terrain-v0``), Gymnasium ``Env``s of one tracked vehicle.

    env = gymnasium.make("trackforce/Waypoints-v0", vehicle="paper", render_mode="rgb_array")
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())

A step holds the action for ``frame_skip`` physics steps (MuJoCo's ``mj_step`` with the engine
plugin, compiled: ``kernel.advance``). The observation, action and reward are documented in
``trackforce.envs`` (and ``task.OBSERVATION``, ``config.Rewards``).
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from . import config as cfg
from .batch import Batch
from .task import Episodes
from .world import World


def observation_space(episodes: Episodes) -> spaces.Box:
    """The Box of the observation (``task.OBSERVATION``; float32, bounds ``Episodes._bounds``)."""
    return spaces.Box(episodes.low, episodes.high, dtype=np.float32)


ACTION_SPACE = spaces.Box(-1.0, 1.0, (2,), np.float32)
"""(right, left), each scaled to the vehicle's limit: x ``max_speed`` [m/s] of track speed
(kinematic and servo drivetrains) or x r_s m g / 2 [N m] of sprocket torque (torque)."""


class TrackedEnv(gym.Env):
    """One tracked vehicle driving through waypoints (the options: ``config.OPTIONS``)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}
    DEFAULTS: dict = cfg.WAYPOINTS

    def __init__(self, render_mode: str | None = None, **options):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        self.config = cfg.make_config(self.DEFAULTS, options)
        self.world = World(self.config)
        self.batch = Batch(self.world, 1)
        self.episodes = Episodes(self.world, self.batch)
        self.observation_space = observation_space(self.episodes)
        self.action_space = ACTION_SPACE
        self.render_mode = render_mode
        self.metadata = {**self.metadata, "render_fps": round(1.0 / self.world.period, 6)}
        self._renderer = None
        self._active = np.ones(1, bool)

    @property
    def columns(self) -> list[str]:
        """The names of ``rows()``' columns: SCENARIO.md's, then the plugin's status."""
        return list(self.world.columns)

    def rows(self) -> np.ndarray:
        """The plugin rows of the last step's physics steps (steps x columns; a copy)."""
        return self.batch.valid_rows(0).copy()

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        obs = self.episodes.reset(0, self.np_random)
        self.batch.nrows[0] = 0
        return obs, self.episodes.info(0)

    def step(self, action):
        a = np.asarray(action, dtype=np.float64).reshape(1, 2)
        self.batch.advance(self.episodes.ctrl(a), self._active)
        obs, reward, terminated, truncated = self.episodes.step(a, np.zeros(1, np.int64))
        return obs[0], float(reward[0]), bool(terminated[0]), bool(truncated[0]), self.episodes.info(0, 0)

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        if self._renderer is None:
            from .render import Renderer

            self._renderer = Renderer(self.world, self.batch.models[0])
        return self._renderer.frame(self.batch.datas[0], self.episodes, 0)

    def close(self):
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
        super().close()


class WaypointsEnv(TrackedEnv):
    """``trackforce/Waypoints-v0``: waypoints on flat ground."""

    DEFAULTS = cfg.WAYPOINTS


class TerrainEnv(TrackedEnv):
    """``trackforce/Terrain-v0``: the 3-D hull over a heightfield of hills and bumps drawn per episode."""

    DEFAULTS = cfg.TERRAIN
