"""The vector environments: ``make_vec`` through the vector entry point equals N single
environments (Gymnasium's SyncVectorEnv of ``make``) bit for bit across autoresets, NEXT_STEP and
SAME_STEP, threads, and the SB3 adapter."""

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")
import trackforce.envs as tfe  # noqa: E402
from gymnasium.vector import AutoresetMode  # noqa: E402


def _same(a, b, what):
    if isinstance(a, dict):
        assert set(a) == set(b), (what, set(a) ^ set(b))
        for k in a:
            _same(a[k], b[k], f"{what}.{k}")
        return
    if isinstance(a, tuple):
        assert len(a) == len(b), what
        for k, (x, y) in enumerate(zip(a, b)):
            _same(x, y, f"{what}[{k}]")
        return
    a, b = np.asarray(a), np.asarray(b)
    assert a.dtype == b.dtype and a.shape == b.shape, (what, a.dtype, b.dtype, a.shape, b.shape)
    if a.dtype == object:
        assert list(a) == list(b), what
    else:
        assert np.array_equal(a, b), what        # bit for bit (no NaN is ever returned)


def _compare(env_id, n, steps, seed, **options):
    vec = gymnasium.make_vec(env_id, num_envs=n, vectorization_mode="vector_entry_point", **options)
    sync = gymnasium.make_vec(env_id, num_envs=n, vectorization_mode="sync", **options)
    assert isinstance(vec.unwrapped, tfe.TrackedVectorEnv)
    assert vec.metadata["autoreset_mode"] == sync.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP
    _same(vec.reset(seed=seed), sync.reset(seed=seed), "reset")
    rng = np.random.default_rng(seed)
    policy = tfe.PurePursuit(vec)
    ends = 0
    obs = None
    for t in range(steps):
        act = rng.uniform(-1, 1, (n, 2)).astype(np.float32) if t % 3 else policy(obs) if obs is not None else \
            np.zeros((n, 2), np.float32)
        a, b = vec.step(act), sync.step(act)
        for k, name in enumerate(("obs", "reward", "terminated", "truncated", "infos")):
            _same(a[k], b[k], f"{name} at step {t}")
        obs = a[0]
        ends += int(np.sum(a[2] | a[3]))
    return ends


def test_waypoints_vector_equals_single_envs_bit_for_bit_across_autoresets():
    ends = _compare("trackforce/Waypoints-v0", 4, 45, 7, time_limit=1.2, terrain={"friction": (0.5, 0.9)})
    assert ends >= 8                              # truncations at 1.2 s: 12 steps, then a reset step


def test_terrain_vector_equals_single_envs_bit_for_bit():
    assert _compare("trackforce/Terrain-v0", 2, 14, 3, time_limit=0.6) >= 2


def test_next_step_autoreset_and_same_step_give_the_same_episodes():
    options = {"time_limit": 0.5}
    nxt = gymnasium.make_vec("trackforce/Waypoints-v0", num_envs=2, **options)
    same = tfe.WaypointsVectorEnv(2, autoreset_mode=AutoresetMode.SAME_STEP, **options)
    o1, _ = nxt.reset(seed=1)
    o2, _ = same.reset(seed=1)
    act = np.full((2, 2), 0.5, np.float32)
    for t in range(4):
        _same(nxt.step(act)[:4], same.step(act)[:4], f"step {t}")
    a, b = nxt.step(act), same.step(act)           # the 5th step reaches 0.5 s: both truncate
    _same(a[1:4], b[1:4], "the last step")
    assert b[3].all() and b[4]["_final_obs"].all() and b[4]["final_info"]["time"][0] == pytest.approx(0.5)
    for i in range(2):
        assert np.array_equal(b[4]["final_obs"][i], a[0][i])    # SAME_STEP: the final observation in infos
    c = nxt.step(act)                              # NEXT_STEP: the step after the end resets
    assert not c[2].any() and not c[3].any() and np.all(c[1] == 0.0)
    _same(c[0], b[0], "the reset observation")     # which SAME_STEP returned at once


def test_one_thread_and_two_threads_step_alike():
    runs = []
    for threads in (1, 2):
        envs = tfe.WaypointsVectorEnv(3, threads=threads)
        obs, _ = envs.reset(seed=5)
        for _ in range(4):
            obs, *_ = envs.step(np.array([[0.4, 0.8], [0.9, 0.1], [-0.3, 0.3]], np.float32))
        runs.append(obs)
    assert np.array_equal(*runs)


def test_spaces_and_infos_are_batched():
    envs = gymnasium.make_vec("trackforce/Waypoints-v0", num_envs=3)
    obs, infos = envs.reset(seed=0)
    assert obs.shape == (3, 12) and obs.dtype == np.float32 and envs.observation_space.contains(obs)
    assert envs.action_space.shape == (3, 2) and envs.single_action_space.shape == (2,)
    assert infos["waypoint"].dtype == np.int64 and infos["_waypoint"].all()
    assert len({tuple(o[5:7]) for o in obs}) == 3               # seeds 0, 1, 2: three routes
    with pytest.raises(ValueError, match="render"):
        gymnasium.make_vec("trackforce/Waypoints-v0", num_envs=2, render_mode="rgb_array")


def test_stable_baselines3_adapter_hands_over_terminal_observations():
    pytest.importorskip("stable_baselines3")
    from trackforce.envs.sb3 import TrackforceVecEnv

    venv = TrackforceVecEnv("trackforce/Waypoints-v0", 2, time_limit=0.3)
    venv.seed(4)
    obs = venv.reset()
    ref = gymnasium.make("trackforce/Waypoints-v0", time_limit=0.3)
    first, _ = ref.reset(seed=4)
    assert np.array_equal(obs[0], first)
    for t in range(3):
        obs, rewards, dones, infos = venv.step(np.full((2, 2), 0.5))
        last = ref.step(np.full(2, 0.5, np.float32))
    assert dones.all() and infos[0]["TimeLimit.truncated"] and "terminal_observation" in infos[0]
    assert np.array_equal(infos[0]["terminal_observation"], last[0]) and rewards[0] == np.float32(last[1])
