"""The vector environments: N vehicles stepped by the compiled ``kernel.advance`` (one call per
thread, each thread a share of the vehicles; MuJoCo's ``mj_step`` inside, no GIL and no Python
per physics step).

    envs = gymnasium.make_vec("trackforce/Waypoints-v0", num_envs=64)     # its vector_entry_point
    obs, infos = envs.reset(seed=0)                  # sub-environment i is seeded with 0 + i
    obs, rewards, terminated, truncated, infos = envs.step(envs.action_space.sample())

Autoreset is Gymnasium's ``AutoresetMode.NEXT_STEP`` (the default): the step after a
sub-environment terminates or truncates resets it (its action is ignored; reward 0, neither
terminated nor truncated, the reset's observation and info). ``autoreset_mode=SAME_STEP`` resets
it in the step that ends it (the final observation and info in ``infos["final_obs"]`` and
``infos["final_info"]``: what Stable-Baselines3 expects, see ``envs.sb3``). Each sub-environment
has its own generator, seeded as Gymnasium seeds N single environments, and draws its episodes as
a single environment does: the trajectories equal N ``gymnasium.make`` environments with the
same seeds (``SyncVectorEnv``) bit for bit, observations, rewards, ends and infos.

``backend="warp"`` (``device``: a Warp device name, None: Warp's default) steps the N vehicles as
the N worlds of one ``trackforce.warp.Batch`` instead (``warp_batch.WarpBatch``, the same
interface as ``batch.Batch``): the same episodes, rewards and ends, to float32 tolerance
(tests/test_envs_warp.py); Waypoints-v0 only (Terrain-v0's heightfield per environment is refused).
"""

from __future__ import annotations

import numpy as np
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from . import config as cfg
from .batch import Batch
from .env import ACTION_SPACE, observation_space
from .task import INFO, Episodes
from .world import World

_DTYPES = {"is_success": bool, "waypoint": np.int64, "stop": object}
"""The infos' array types (as ``VectorEnv._add_info`` makes them of a single env's info); float64 else."""


class TrackedVectorEnv(VectorEnv):
    """``num_envs`` tracked vehicles (the options of the single environment, plus ``threads``:
    the threads that step the vehicles, each a share of them, None: one per core; ``autoreset_mode``;
    ``backend`` "cpu" or "warp" and the latter's ``device``)."""

    DEFAULTS: dict = cfg.WAYPOINTS

    def __init__(self, num_envs: int = 1, *, threads: int | None = None,
                 autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP, render_mode: str | None = None,
                 backend: str = "cpu", device=None, **options):
        if not (isinstance(num_envs, int) and num_envs >= 1):
            raise ValueError(f"num_envs must be a whole number >= 1, got {num_envs!r}")
        if render_mode is not None:
            raise ValueError("the vector environment does not render: make a single environment with "
                             "render_mode='rgb_array' (or wrap one in RecordEpisodes)")
        mode = AutoresetMode(autoreset_mode)
        if mode not in (AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP):
            raise ValueError(f"autoreset_mode must be NEXT_STEP or SAME_STEP, got {mode}")
        self.config = cfg.make_config(self.DEFAULTS, options)
        self.world = World(self.config)
        self.batch = _batch(self.world, num_envs, backend, threads, device)
        self.episodes = Episodes(self.world, self.batch)
        self.num_envs = num_envs
        self.single_observation_space = observation_space(self.episodes)
        self.single_action_space = ACTION_SPACE
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)
        self.metadata = {"autoreset_mode": mode, "render_fps": round(1.0 / self.world.period, 6)}
        self.render_mode = None
        self._rngs = [None] * num_envs
        self._autoreset = np.zeros(num_envs, bool)

    def reset(self, *, seed: int | list | None = None, options: dict | None = None):
        """Reset every sub-environment; ``seed``: an int (sub-environment i gets seed + i), a list
        of ints or Nones, or None (each keeps its generator, or gets a random one at first)."""
        n = self.num_envs
        if seed is None:
            seeds = [None] * n
        elif isinstance(seed, (int, np.integer)):
            seeds = [int(seed) + i for i in range(n)]
        else:
            seeds = list(seed)
            if len(seeds) != n:
                raise ValueError(f"reset: {len(seeds)} seeds for {n} sub-environments")
        self._rngs = [seeding.np_random(s)[0] if s is not None or self._rngs[i] is None else self._rngs[i]
                      for i, s in enumerate(seeds)]
        obs = np.stack([self.episodes.reset(i, self._rngs[i]) for i in range(n)])
        self._autoreset[:] = False
        return obs, self._infos([self.episodes.info(i) for i in range(n)])

    def step(self, actions):
        n = self.num_envs
        actions = np.asarray(actions, dtype=np.float64).reshape(n, 2)
        resetting = self._autoreset.copy() if self.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP \
            else np.zeros(n, bool)
        active = ~resetting
        self.batch.advance(self.episodes.ctrl(actions), active)
        idx = np.flatnonzero(active)
        obs_a, reward_a, term_a, trunc_a = self.episodes.step(actions, idx)
        obs = np.empty((n, self.single_observation_space.shape[0]), np.float32)
        rewards, terminated, truncated = np.zeros(n), np.zeros(n, bool), np.zeros(n, bool)
        obs[idx], rewards[idx], terminated[idx], truncated[idx] = obs_a, reward_a, term_a, trunc_a
        infos = [None] * n
        for k, i in enumerate(idx):
            infos[i] = self.episodes.info(int(i), k)
        ended = terminated | truncated
        for i in np.flatnonzero(resetting):
            obs[i] = self.episodes.reset(int(i), self._rngs[i])
            infos[i] = self.episodes.info(int(i))
        final = {}
        if self.metadata["autoreset_mode"] == AutoresetMode.SAME_STEP:
            for i in np.flatnonzero(ended):
                final[int(i)] = (obs[i].copy(), infos[i])
                obs[i] = self.episodes.reset(int(i), self._rngs[i])
                infos[i] = self.episodes.info(int(i))
        else:
            self._autoreset = ended
        out = self._infos(infos)
        if final:
            out["final_obs"] = np.full(n, None, dtype=object)
            out["_final_obs"] = np.zeros(n, bool)
            out["final_info"] = self._infos([final[i][1] if i in final else None for i in range(n)])
            out["_final_info"] = out["_final_obs"]
            for i, (o, _) in final.items():
                out["final_obs"][i] = o
                out["_final_obs"][i] = True
        return obs, rewards, terminated, truncated, out

    def _infos(self, infos: list) -> dict:
        """The infos of the sub-environments as Gymnasium batches them: key -> array, ``_key`` -> mask."""
        n = self.num_envs
        out = {}
        there = np.array([info is not None for info in infos])
        for key in INFO:
            values = np.zeros(n, dtype=_DTYPES.get(key, np.float64)) if key != "stop" else np.full(n, None, object)
            for i, info in enumerate(infos):
                if info is not None:
                    values[i] = info[key]
            out[key] = values
            out["_" + key] = there.copy()
        return out

    def close_extras(self, **kwargs) -> None:
        self.batch.close()

    def rows(self, i: int) -> np.ndarray:
        """Sub-environment i's plugin rows of the last step (a copy; columns: ``world.columns``)."""
        return self.batch.valid_rows(i).copy()


def _batch(world: World, n: int, backend: str, threads: int | None, device):
    """The vehicles' stepper of the ``backend`` option: the CPU ``Batch`` or the ``WarpBatch``."""
    if backend == "cpu":
        if device is not None:
            raise ValueError(f"option device={device!r} needs backend='warp' (the CPU backend runs on the host)")
        return Batch(world, n, threads)
    if backend == "warp":
        if threads is not None:
            raise ValueError("option threads applies to backend='cpu' (the Warp backend steps all worlds at once)")
        from .warp_batch import WarpBatch

        return WarpBatch(world, n, device)
    raise ValueError(f"option backend must be 'cpu' or 'warp', got {backend!r}")


class WaypointsVectorEnv(TrackedVectorEnv):
    """``trackforce/Waypoints-v0``'s vector environment."""

    DEFAULTS = cfg.WAYPOINTS


class TerrainVectorEnv(TrackedVectorEnv):
    """``trackforce/Terrain-v0``'s vector environment."""

    DEFAULTS = cfg.TERRAIN
