"""The vector environment's Warp backend (``backend="warp"``, ``envs.warp_batch``; issue 27 item 3):
Gymnasium's batched spaces and infos, the CPU vector environment's trajectories to float32
tolerance with the same seeds and actions, NEXT_STEP autoreset after a termination and a
truncation, SAME_STEP through the SB3 adapter, the per-episode terrain in the worlds, and the
refusals (Terrain-v0, bad options)."""

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")
pytest.importorskip("mujoco_warp", reason="the extra warp (mujoco-warp, warp-lang) is not installed")

import trackforce.envs as tfe  # noqa: E402
from trackforce.physics import layout as L  # noqa: E402

ID = "trackforce/Waypoints-v0"
OBS_TOL = 1e-5
"""Observations within 1e-5 (1 + |value|): MuJoCo Warp integrates in float32, and the Warp batch's
own bound for a trajectory is 1e-5 of the path (tests/test_warp_batch.py); measured here 4.1e-6
(1.0e-6 of 1 + |value|; targets 10-20 m away), 6e-6 over 30 steps."""
REWARD_TOL = 1e-6
"""Rewards within 1e-6: the progress term is a distance over B = 2.24 m, float32's 6e-6 m of
position is 3e-6 of it, most of it common to the two ends of the step; measured 7.7e-8."""
SLIP_TOL = 1e-5
"""The step's slip energy within 1e-5 of itself (measured 3.4e-7 kinematic to 1.4e-6 torque)."""


def _warp(n, **options):
    return gymnasium.make_vec(ID, num_envs=n, backend="warp", device="cpu", **options)


def test_spaces_and_infos_are_batched():
    envs = _warp(3, time_limit=0.5)
    assert isinstance(envs.unwrapped, tfe.TrackedVectorEnv)
    obs, infos = envs.reset(seed=0)
    assert obs.shape == (3, 12) and obs.dtype == np.float32 and envs.observation_space.contains(obs)
    assert envs.action_space.shape == (3, 2) and envs.single_action_space.shape == (2,)
    assert infos["waypoint"].dtype == np.int64 and infos["_waypoint"].all()
    obs, rewards, terminated, truncated, infos = envs.step(envs.action_space.sample())
    assert envs.observation_space.contains(obs) and rewards.dtype == np.float64
    assert terminated.dtype == truncated.dtype == bool and infos["_slip_energy"].all()
    assert envs.unwrapped.rows(0).shape == (envs.unwrapped.world.frame_skip, len(envs.unwrapped.world.columns))
    envs.close()


@pytest.mark.parametrize("drivetrain", ["kinematic", "servo", "torque"])
def test_warp_backend_matches_the_cpu_backend_to_float32(drivetrain):
    n, options = 3, {"time_limit": 1.2, "terrain": {"friction": (0.5, 0.9)}, "drivetrain": drivetrain}
    cpu, warp = gymnasium.make_vec(ID, num_envs=n, **options), _warp(n, **options)
    a, b = cpu.reset(seed=3), warp.reset(seed=3)
    np.testing.assert_allclose(b[0], a[0], rtol=OBS_TOL, atol=OBS_TOL)
    rng = np.random.default_rng(3)
    ends = 0
    for t in range(20):                     # 12 steps to the time limit, a reset step, 7 more
        act = rng.uniform(-1, 1, (n, 2)).astype(np.float32)
        a, b = cpu.step(act), warp.step(act)
        np.testing.assert_allclose(b[0], a[0], rtol=OBS_TOL, atol=OBS_TOL, err_msg=f"obs at step {t}")
        np.testing.assert_allclose(b[1], a[1], rtol=0, atol=REWARD_TOL, err_msg=f"reward at step {t}")
        assert np.array_equal(b[2], a[2]) and np.array_equal(b[3], a[3]), f"ends at step {t}"
        np.testing.assert_allclose(b[4]["slip_energy"], a[4]["slip_energy"], rtol=SLIP_TOL, err_msg=f"slip {t}")
        assert list(b[4]["stop"]) == list(a[4]["stop"]) and np.array_equal(b[4]["waypoint"], a[4]["waypoint"])
        ends += int(np.sum(a[2] | a[3]))
    assert ends == n                         # every env truncated once, and was reset


def test_next_step_autoreset_after_a_termination_and_a_truncation():
    options = {"waypoints": 1, "time_limit": 0.3}
    envs, cpu = _warp(2, **options), gymnasium.make_vec(ID, num_envs=2, **options)
    for e in (envs, cpu):
        e.reset(seed=1)
        e.unwrapped.episodes.waypoints[0, 0] = (0.5, 0.0)    # env 0's waypoint by the start: reached at once
    act = np.full((2, 2), 0.5, np.float32)
    steps = [(envs.step(act), cpu.step(act)) for _ in range(4)]
    for t, (a, b) in enumerate(steps):
        np.testing.assert_allclose(a[0], b[0], rtol=OBS_TOL, atol=OBS_TOL, err_msg=f"obs at step {t}")
        assert np.array_equal(a[2], b[2]) and np.array_equal(a[3], b[3]) and np.array_equal(a[4]["time"], b[4]["time"])
    (_, _, term, trunc, info), _ = steps[0]
    assert term[0] and info["is_success"][0] and not (term[1] or trunc[1])
    (_, rewards, term, trunc, info), _ = steps[1]                    # env 0 resets, env 1 steps on
    assert rewards[0] == 0.0 and not term[0] and not trunc[0] and info["time"][0] == 0.0
    (_, _, _, trunc, info), _ = steps[2]                             # env 1 reaches 0.3 s
    assert trunc[1] and info["time"][0] == pytest.approx(0.1)
    (obs, rewards, term, trunc, info), _ = steps[3]                  # env 1 resets
    assert rewards[1] == 0.0 and not (term[1] or trunc[1]) and info["time"][1] == 0.0
    assert np.abs(obs[1, :5]).max() == 0.0                           # at rest


def test_same_step_autoreset_through_the_stable_baselines3_adapter():
    pytest.importorskip("stable_baselines3")
    from trackforce.envs.sb3 import TrackforceVecEnv

    runs = []
    for backend in ("warp", "cpu"):
        venv = TrackforceVecEnv(ID, 2, backend=backend, time_limit=0.3)
        venv.seed(4)
        venv.reset()
        runs.append([venv.step(np.full((2, 2), 0.5)) for _ in range(3)])
    (obs, _, dones, infos), (cpu_obs, _, cpu_dones, cpu_infos) = runs[0][-1], runs[1][-1]
    assert dones.all() and cpu_dones.all() and infos[0]["TimeLimit.truncated"]
    np.testing.assert_allclose(obs, cpu_obs, rtol=OBS_TOL, atol=OBS_TOL)          # the next episodes' start
    np.testing.assert_allclose(infos[0]["terminal_observation"], cpu_infos[0]["terminal_observation"],
                               rtol=OBS_TOL, atol=OBS_TOL)


def test_per_episode_terrain_reaches_the_worlds():
    envs = _warp(3, terrain={"friction": (0.3, 0.9), "shear_modulus": (0.02, 0.08)}, time_limit=0.2)
    for seed in (0, 10):
        envs.reset(seed=seed)
        par = envs.unwrapped.batch.sim.parameters()
        drawn = envs.unwrapped.episodes.terrains
        assert len({t.friction for t in drawn}) == 3
        assert np.array_equal(par[:, L.P_MU], [t.friction for t in drawn])
        assert np.array_equal(par[:, L.P_K], [t.shear_modulus for t in drawn])


def test_refusals_name_the_option():
    with pytest.raises(ValueError, match=r"option backend='warp' does not run Terrain-v0: its heightfield"):
        gymnasium.make_vec("trackforce/Terrain-v0", num_envs=2, backend="warp")
    with pytest.raises(ValueError, match="option backend must be 'cpu' or 'warp'"):
        gymnasium.make_vec(ID, num_envs=2, backend="gpu")
    with pytest.raises(ValueError, match="option threads applies to backend='cpu'"):
        gymnasium.make_vec(ID, num_envs=2, backend="warp", threads=2)
    with pytest.raises(ValueError, match="option device='cpu' needs backend='warp'"):
        gymnasium.make_vec(ID, num_envs=2, device="cpu")
