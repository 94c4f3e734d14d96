"""The scripted baseline ``PurePursuit`` completes Waypoints-v0 on at least 95 % of 100 seeds
(run as one vector environment of 100 vehicles, one episode each)."""

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")
import trackforce.envs as tfe  # noqa: E402


def test_pure_pursuit_completes_95_percent_of_100_seeds():
    seeds = list(range(5000, 5100))
    envs = gymnasium.make_vec("trackforce/Waypoints-v0", num_envs=len(seeds))
    policy = tfe.PurePursuit(envs)
    obs, _ = envs.reset(seed=seeds)
    done = np.zeros(len(seeds), bool)
    success = np.zeros(len(seeds), bool)
    returns = np.zeros(len(seeds))
    while not done.all():
        obs, reward, term, trunc, info = envs.step(policy(obs))
        returns += np.where(done, 0.0, reward)
        success |= ~done & info["is_success"]
        done |= term | trunc
    assert success.mean() >= 0.95, np.flatnonzero(~success)
    assert returns[success].min() > 10.0        # progress over 4-7 B legs and 4 waypoint bonuses


def test_pure_pursuit_takes_one_observation_or_a_batch():
    env = gymnasium.make("trackforce/Waypoints-v0")
    obs, _ = env.reset(seed=0)
    policy = tfe.PurePursuit(env)
    one = policy(obs)
    assert one.shape == (2,) and one.dtype == np.float32 and env.action_space.contains(one)
    assert np.array_equal(policy(np.stack([obs, obs]))[1], one)
