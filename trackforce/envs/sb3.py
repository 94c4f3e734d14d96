"""Stable-Baselines3's view of the vector environment (the extra ``trackforce[rl]``).

    from trackforce.envs.sb3 import TrackforceVecEnv
    venv = TrackforceVecEnv("trackforce/Waypoints-v0", num_envs=8)
    model = stable_baselines3.PPO("MlpPolicy", venv).learn(100_000)

SB3 steps its own ``VecEnv`` interface, which resets a sub-environment in the step that ends it
and hands the final observation in ``infos[i]["terminal_observation"]``: this adapter runs the
trackforce vector environment with ``AutoresetMode.SAME_STEP`` (one compiled step for all
vehicles, as with ``gymnasium.make_vec``) and translates its batched infos into SB3's list of
dicts (``TimeLimit.truncated`` for a truncation).
"""

from __future__ import annotations

import gymnasium
import numpy as np
from gymnasium.vector import AutoresetMode
from stable_baselines3.common.vec_env.base_vec_env import VecEnv

from .task import INFO
from .vector import TrackedVectorEnv


class TrackforceVecEnv(VecEnv):
    """A trackforce vector environment as an SB3 ``VecEnv`` (``env_id``: a registered id;
    ``threads``: threads stepping the vehicles, None: one per core; ``options``: the environment's options)."""

    def __init__(self, env_id: str, num_envs: int, *, threads: int | None = None, **options):
        spec = gymnasium.spec(env_id)
        creator = gymnasium.envs.registration.load_env_creator(spec.vector_entry_point)
        self.venv: TrackedVectorEnv = creator(num_envs=num_envs, threads=threads,
                                              autoreset_mode=AutoresetMode.SAME_STEP, **{**spec.kwargs, **options})
        super().__init__(num_envs, self.venv.single_observation_space, self.venv.single_action_space)
        self._actions = None

    def reset(self):
        """Reset every sub-environment, with the seeds of ``seed()`` if it was called since."""
        seeds = self._seeds if any(s is not None for s in self._seeds) else None
        obs, _ = self.venv.reset(seed=seeds)
        self._reset_seeds()
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = actions

    def step_wait(self):
        obs, rewards, terminated, truncated, infos = self.venv.step(self._actions)
        dones = terminated | truncated
        out = []
        for i in range(self.num_envs):
            info = {k: infos[k][i] for k in INFO}
            if dones[i]:
                final = infos["final_info"]
                info = {k: final[k][i] for k in INFO}
                info["terminal_observation"] = infos["final_obs"][i]
                info["TimeLimit.truncated"] = bool(truncated[i] and not terminated[i])
            out.append(info)
        return obs, rewards.astype(np.float32), dones, out

    def close(self) -> None:
        self.venv.close()

    def get_attr(self, attr_name, indices=None):
        return [getattr(self.venv, attr_name) for _ in self._get_indices(indices)]

    def set_attr(self, attr_name, value, indices=None) -> None:
        setattr(self.venv, attr_name, value)

    def env_method(self, method_name, *method_args, indices=None, **method_kwargs):
        return [getattr(self.venv, method_name)(*method_args, **method_kwargs) for _ in self._get_indices(indices)]

    def env_is_wrapped(self, wrapper_class, indices=None):
        return [False for _ in self._get_indices(indices)]

    def get_images(self):
        return [None] * self.num_envs
