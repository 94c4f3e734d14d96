"""trackforce.envs, the single environments: Gymnasium's and SB3's checkers on every id, seeding,
the spaces, what the observation, the reward terms and the ends mean (against MuJoCo's own state
and the plugin's rows), the options."""

import math
import warnings

import mujoco
import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")
import trackforce.envs as tfe  # noqa: E402
from trackforce.envs import kernel  # noqa: E402
from trackforce.envs.world import PREFIX  # noqa: E402
from trackforce.mj.tracks import Tracks  # noqa: E402

SHORT = {"time_limit": 3.0}


@pytest.fixture(scope="module")
def waypoints():
    env = gymnasium.make("trackforce/Waypoints-v0")
    yield env
    env.close()


def _rollout(env, seed, actions):
    obs, info = env.reset(seed=seed)
    out = [(obs, 0.0, False, False, info)]
    for a in actions:
        out.append(env.step(a))
        if out[-1][2] or out[-1][3]:
            break
    return out


@pytest.mark.parametrize("env_id", sorted(tfe.IDS))
def test_gymnasium_check_env_passes_without_a_warning(env_id):
    from gymnasium.utils.env_checker import check_env

    env = gymnasium.make(env_id, **SHORT)
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        check_env(env.unwrapped, skip_render_check=True)   # rendering: test_envs_render.py (needs EGL)
    assert [str(w.message) for w in seen if "gymnasium" in str(w.filename) or "WARN" in str(w.message)] == []
    spec = gymnasium.spec(env_id)
    assert spec.vector_entry_point is not None


@pytest.mark.parametrize("env_id", sorted(tfe.IDS))
def test_stable_baselines3_check_env_passes(env_id):
    sb3 = pytest.importorskip("stable_baselines3.common.env_checker")
    env = gymnasium.make(env_id, **SHORT)
    with warnings.catch_warnings():
        warnings.simplefilter("error", UserWarning)
        warnings.filterwarnings("ignore", message=".*empty prefix")
        sb3.check_env(env.unwrapped)


def test_reset_with_a_seed_repeats_the_episode_bit_for_bit_and_another_seed_does_not(waypoints):
    actions = np.random.default_rng(1).uniform(-1, 1, (25, 2)).astype(np.float32)
    a, b = _rollout(waypoints, 11, actions), _rollout(waypoints, 11, actions)
    assert len(a) == len(b)
    for x, y in zip(a, b):
        assert np.array_equal(x[0], y[0]) and x[1:4] == y[1:4] and x[4] == y[4]
    c = _rollout(waypoints, 12, actions)
    assert not np.array_equal(a[0][0], c[0][0])


def test_every_observation_lies_in_the_space_and_actions_are_clipped(waypoints):
    env = waypoints
    rng = np.random.default_rng(3)
    for seed in range(3):
        obs, _ = env.reset(seed=seed)
        assert env.observation_space.contains(obs)
        for _ in range(30):
            obs, *_ , info = env.step(rng.uniform(-3, 3, 2).astype(np.float32))   # beyond [-1, 1]
            assert env.observation_space.contains(obs)
            assert abs(obs[3]) <= env.unwrapped.config.speed + 1e-6     # vt: the clipped command


def test_observation_is_the_route_in_the_hull_frame_and_the_state_of_mujoco(waypoints):
    env = waypoints.unwrapped
    obs, info = env.reset(seed=5)
    ep, feat = env.episodes, env.batch.features[0]
    yaw = feat[kernel.F_YAW]
    wx, wy = ep.waypoints[0, 0]
    c, s = math.cos(yaw), math.sin(yaw)
    assert obs[5] == pytest.approx(c * wx + s * wy, abs=1e-4)      # the start is the origin
    assert obs[6] == pytest.approx(-s * wx + c * wy, abs=1e-4)
    assert obs[9] == pytest.approx(math.hypot(wx, wy), rel=1e-6) == info["distance"]
    assert obs[0] == obs[1] == obs[2] == 0.0 and obs[10] == 1.0 and obs[11] == 1.0
    for _ in range(5):
        obs, *_ = env.step(np.array([0.6, 0.4], np.float32))
    row = Tracks(env.batch.models[0]).outputs(env.batch.datas[0], PREFIX)   # the plugin's row at the state now
    for k, name in enumerate(("vx", "vy", "omega", "vt_right", "vt_left")):
        assert obs[k] == pytest.approx(row[name], rel=1e-6, abs=1e-6), name
    assert feat[kernel.F_X] == pytest.approx(row["x"], abs=1e-9) and feat[kernel.F_YAW] == pytest.approx(row["yaw"])


def test_a_step_is_frame_skip_calls_of_mj_step_bit_for_bit(waypoints):
    env = waypoints.unwrapped
    env.reset(seed=2)
    model, data = env.batch.models[0], env.batch.datas[0]
    twin = mujoco.MjData(model)
    mujoco.mj_copyData(twin, model, data)
    for a in ([0.5, 0.7], [-0.2, 0.9]):
        a = np.array(a, np.float32)
        env.step(a)
        twin.ctrl[list(env.world.decl.actuators)] = a.astype(np.float64) * env.world.action_scale
        mujoco.mj_step(model, twin, nstep=env.world.frame_skip)
        assert np.array_equal(twin.qpos, data.qpos) and np.array_equal(twin.qvel, data.qvel)


def test_reward_terms_add_up_and_the_slip_energy_is_the_rows_sum(waypoints):
    env = waypoints.unwrapped
    obs, info = env.reset(seed=8)
    before = info["distance"]
    w = env.world
    for _ in range(12):
        obs, reward, term, trunc, info = env.step(np.array([0.9, 0.2], np.float32))
        terms = {t: info[f"reward_{t}"] for t in tfe.config.Rewards.TERMS}
        assert reward == pytest.approx(sum(terms.values()), abs=1e-12)
        if info["waypoint"] == 0:
            assert terms["progress"] == pytest.approx((before - info["distance"]) / w.tread, abs=1e-12)
        before = info["distance"]
        rows, cols = env.rows(), env.columns
        col = {c: rows[:, k] for k, c in enumerate(cols)}
        n = w.shoe_x.size
        power = np.zeros(len(rows))
        for k in range(n):
            side = "right" if k < n // 2 else "left"
            i = k + 1 if k < n // 2 else k + 1 - n // 2
            sx = col["vx"] - col["omega"] * w.shoe_y[k] - col[f"vt_{side}"]
            sy = col["vy"] + col["omega"] * w.shoe_x[k]
            power -= col[f"qx_{side}_{i}"] * sx + col[f"qy_{side}_{i}"] * sy
        assert info["slip_energy"] == pytest.approx(power.sum() * w.timestep, rel=1e-9)
        assert info["slip_energy"] >= 0.0      # the shear opposes the slip
        assert terms["slip"] == pytest.approx(-info["slip_energy"] / (w.mass * 9.81 * w.tread))


def test_the_baseline_reaches_each_waypoint_and_the_episode_ends_with_success(waypoints):
    env = waypoints
    policy = tfe.PurePursuit(env)
    obs, info = env.reset(seed=21)
    reached, total = 0, 0.0
    while True:
        obs, reward, term, trunc, info = env.step(policy(obs))
        reached += info["reward_waypoint"] > 0
        total += reward
        if term or trunc:
            break
    assert term and not trunc and info["is_success"] and reached == env.unwrapped.config.waypoints
    assert info["distance"] <= env.unwrapped.config.reach * env.unwrapped.world.tread + 1e-9


def test_a_diverged_state_terminates_with_the_failure_penalty_and_finite_observations(waypoints):
    env = waypoints.unwrapped
    env.reset(seed=4)
    env.batch.datas[0].qvel[:] = 1e7                # beyond the plugin's physical bounds
    obs, reward, term, trunc, info = env.step(np.zeros(2, np.float32))
    assert term and not trunc and info["stop"] == "diverged" and not info["is_success"]
    assert info["reward_failure"] == -env.config.rewards.failure
    assert np.all(np.isfinite(obs)) and env.observation_space.contains(obs)


def test_a_plugin_that_applies_no_force_is_an_error_not_an_outcome():
    from trackforce.envs.batch import PluginInactive

    env = gymnasium.make("trackforce/Waypoints-v0")
    env.reset(seed=0)
    env.unwrapped.batch.models[0].opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_ACTUATION
    with pytest.raises(PluginInactive, match="actuation is disabled"):
        env.step(np.zeros(2, np.float32))


def test_truncation_at_the_time_limit():
    env = gymnasium.make("trackforce/Waypoints-v0", time_limit=0.55)
    env.reset(seed=0)
    ends = [env.step(np.zeros(2, np.float32))[2:4] for _ in range(6)]
    assert ends == [(False, False)] * 5 + [(False, True)]      # 0.55 s at 0.1 s: the 6th step


def test_terrain_ranges_are_drawn_per_episode_into_the_model():
    env = gymnasium.make("trackforce/Waypoints-v0", terrain={"friction": (0.4, 0.6), "motion_resistance": 0.02})
    u = env.unwrapped
    seen = set()
    for seed in range(4):
        env.reset(seed=seed)
        t = u.episodes.terrains[0]
        assert 0.4 <= t.friction <= 0.6 and t.motion_resistance == 0.02
        assert t.shear_modulus == u.world.base_terrain.shear_modulus
        values = u.batch.models[0].numeric(PREFIX + "tf_terrain").data
        assert np.array_equal(values, [t.friction, t.shear_modulus, t.motion_resistance])
        assert Tracks(u.batch.models[0]).info[PREFIX]["v_eps"] > 0
        seen.add(t.friction)
    assert len(seen) == 4
    fixed = gymnasium.make("trackforce/Waypoints-v0", terrain=tfe.config.Terrain(0.5, 0.05, 0.0))
    fixed.reset(seed=0)
    assert fixed.unwrapped.episodes.terrains[0].friction == 0.5


@pytest.mark.parametrize("drivetrain", ["servo", "torque"])
def test_drivetrains_report_the_sprockets_track_speeds(drivetrain):
    env = gymnasium.make("trackforce/Waypoints-v0", drivetrain=drivetrain)
    u = env.unwrapped
    obs, _ = env.reset(seed=1)
    for _ in range(5):
        obs, *_ = env.step(np.array([0.5, 0.5], np.float32))
    data, r_s = u.batch.datas[0], u.world.real[kernel.R_SPROCKET]
    assert obs[3] == pytest.approx(r_s * data.qvel[u.world.decl.sprockets[0]], rel=1e-6)
    assert obs[3] > 0.1 and obs[0] > 0.1                          # it drives forward
    if drivetrain == "torque":
        assert u.world.action_scale == pytest.approx(0.5 * u.world.mass * 9.81 * r_s, rel=0.01)


@pytest.mark.parametrize("env_id, vehicle, dt, speed", [
    ("trackforce/Waypoints-v0", "ugv", 0.00025, 0.6), ("trackforce/Waypoints-v0", "m113", 0.001, 6.0),
    ("trackforce/Terrain-v0", "ugv", 0.00025, 0.6)])
def test_the_library_vehicles_scale_the_task(env_id, vehicle, dt, speed):
    env = gymnasium.make(env_id, vehicle=vehicle)
    u = env.unwrapped
    assert u.world.timestep == dt and u.world.frame_skip == round(0.1 / dt) and u.world.action_scale == speed
    obs, info = env.reset(seed=0)
    assert 3 * u.world.tread <= info["distance"] <= 7 * u.world.tread
    for _ in range(3):
        obs, *_ = env.step(np.array([1.0, 1.0], np.float32))
    assert 0.05 * speed < obs[0] < 1.5 * speed and env.observation_space.contains(obs)   # downhill: faster than the tracks


@pytest.mark.parametrize("options, word", [
    ({"drivetrain": "tank"}, "drivetrain"), ({"frame_skip": 0}, "frame_skip"), ({"wheels": 3}, "wheels"),
    ({"terrain": {"friction": (0.9, 0.1)}}, "friction"), ({"terrain": {"mu": 1}}, "mu"),
    ({"vehicle": "no_such.xml"}, "vehicle"), ({"waypoints": 0}, "waypoints"), ({"max_speed": -1.0}, "max_speed"),
])
def test_bad_options_are_refused_naming_the_option(options, word):
    with pytest.raises(ValueError, match=word):
        gymnasium.make("trackforce/Waypoints-v0", **options)


def test_terrain_v0_observes_roll_pitch_and_the_height_ahead():
    env = gymnasium.make("trackforce/Terrain-v0")
    u = env.unwrapped
    obs, info = env.reset(seed=3)
    assert obs.shape == (16,) and env.observation_space.contains(obs)
    m = u.batch.models[0]
    assert 0.0 <= m.hfield_data.min() and m.hfield_data.max() <= 1.0 and np.ptp(m.hfield_data) > 0.05
    x, y = u.episodes.waypoints[0, 0]
    d = mujoco.MjData(m)
    mujoco.mj_kinematics(m, d)
    from trackforce.mj.ground import height

    assert height(m, d, x, y) == pytest.approx(u.episodes.heights[0, 0], abs=0.05)   # the field is the surface
    policy = tfe.PurePursuit(env)
    tilt = []
    for _ in range(40):
        obs, r, term, trunc, info = env.step(policy(obs))
        tilt.append(obs[12:14])
        assert env.observation_space.contains(obs)
        if term or trunc:
            break
    assert np.abs(tilt).max() > 0.01                 # the hull rolls and pitches on the hills
