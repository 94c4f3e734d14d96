"""The Warp batch (``trackforce.warp``) on Warp's CPU device against the engine plugin's runs:
whole manoeuvres to float32 tolerance (1e-5 of the path), a batch of terrains equal to its
single runs, graph replay equal to stepping, RK4 and ``forward`` leaving the history as it is,
and the refusal of a model that still has the plugin (issue 27)."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import mujoco
import numpy as np
import pytest

pytest.importorskip("mujoco_warp", reason="the extra warp (mujoco-warp, warp-lang) is not installed")

import trackforce  # noqa: E402
from trackforce.mj import plugin  # noqa: E402
from trackforce.physics import layout as L  # noqa: E402
from trackforce.scenario.spec import TerrainSpec  # noqa: E402
from trackforce.warp import Batch  # noqa: E402
from trackforce.warp import scenarios as wsc  # noqa: E402

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
PATH_TOL = 1e-5
"""Float32 tolerance of a trajectory: position and yaw within 1e-5 of the path (and of the yaw turned)."""


def _scenario(name: str, **changes):
    scn = trackforce.load_scenario(EXAMPLES / f"{name}.toml")
    return dataclasses.replace(scn, **changes) if changes else scn


def _same_path(warp: dict, c: dict, what: str, velocity_tol: float = PATH_TOL) -> None:
    """The Warp run's rows against the plugin's: the same times, positions within 1e-5 of the
    path length, yaw within 1e-5 of the yaw turned, velocities within ``velocity_tol`` of their
    scale (m/s, and rad/s times 1 m), loads and track forces within 1e-4 of m g."""
    assert len(warp["t"]) == len(c["t"]) and np.array_equal(warp["t"], c["t"]), what
    path = float(np.sum(np.hypot(np.diff(c["x"]), np.diff(c["y"]))))
    dpos = np.hypot(warp["x"] - c["x"], warp["y"] - c["y"]).max()
    assert dpos <= PATH_TOL * path, f"{what}: position off by {dpos:.3g} m over a {path:.4g} m path"
    turned = max(np.abs(c["yaw"] - c["yaw"][0]).max(), 1e-3)
    dyaw = np.abs(warp["yaw"] - c["yaw"]).max()
    assert dyaw <= PATH_TOL * turned, f"{what}: yaw off by {dyaw:.3g} rad over {turned:.4g} rad"
    speed = max(np.abs(c[k]).max() for k in ("vx", "vy", "omega"))
    for k in ("vx", "vy", "omega"):
        assert np.abs(warp[k] - c[k]).max() <= velocity_tol * speed, f"{what}: {k}"
    mg = float(np.sum([c[k][0] for k in c if k.startswith("load_")]))
    for k in [k for k in c if k.startswith(("load_", "force_", "qx_", "qy_"))]:
        assert np.abs(warp[k] - c[k]).max() <= 1e-4 * mg, f"{what}: {k}"


@pytest.mark.parametrize("name", ["step_steer", "pivot_turn"])
def test_manoeuvres_match_the_plugin(name):
    scn = _scenario(name)
    c = trackforce.run_scenario(scn).columns
    (w,), (run,) = wsc.columns([scn], device="cpu")
    assert run.stopped == -1
    _same_path(w, c, name)


def test_a_batch_of_terrains_equals_its_single_runs_and_the_plugin():
    frictions = (0.45, 0.9)
    base = _scenario("step_steer", duration=4.0)
    scns = [dataclasses.replace(base, terrain=TerrainSpec(friction=mu, shear_modulus=0.05 + 0.02 * k,
                                                          motion_resistance=0.02 * k))
            for k, mu in enumerate(frictions)]
    batch, _ = wsc.columns(scns, device="cpu")
    for k, scn in enumerate(scns):
        (single,), _ = wsc.columns([scn], device="cpu")
        for col, values in single.items():
            np.testing.assert_allclose(batch[k][col], values, rtol=1e-12, atol=1e-12, err_msg=f"world {k}: {col}")
        _same_path(batch[k], trackforce.run_scenario(scn).columns, f"friction {frictions[k]}")


def test_a_servo_drivetrain_matches_the_plugin():
    """The sprockets' speeds are MuJoCo Warp's float32 state, and the servo's torque its float32
    arithmetic: the track speeds, and so the hull's velocity, carry float32's rounding (1.4e-5 of
    the speed in the step's transient); the path stays within 1e-5."""
    scn = _scenario("step_steer", duration=4.0)
    scn = dataclasses.replace(scn, vehicle=dataclasses.replace(scn.vehicle, drivetrain="servo"))
    (w,), (run,) = wsc.columns([scn], device="cpu")
    assert run.stopped == -1
    _same_path(w, trackforce.run_scenario(scn).columns, "servo", velocity_tol=5e-5)


def _scene(integrator=mujoco.mjtIntegrator.mjINT_EULER) -> mujoco.MjSpec:
    plugin.register()
    spec = mujoco.MjSpec()
    spec.option.timestep = 0.001
    spec.option.integrator = integrator
    spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 0.05])
    trackforce.add_vehicle(spec, "paper", prefix="a/", history=3.0)
    return spec


def _driven(batch: Batch) -> Batch:
    batch.set_ctrl(np.column_stack([np.linspace(2.0, 3.0, batch.nworld), np.full(batch.nworld, 4.0)]))
    return batch


def _state(batch: Batch) -> tuple[np.ndarray, ...]:
    return batch._st.numpy(), batch.data.qpos.numpy(), batch.data.qvel.numpy(), batch._pose.numpy()


def test_graph_replay_equals_stepping():
    spec = _scene()
    plain = _driven(Batch(spec, 2, "cpu", graphs=False))
    plain.step(150)
    stepped = _driven(Batch(spec, 2, "cpu"))
    stepped.step(150)                                 # nine 16-step graphs and six one-step replays
    assert stepped.graphs                             # it did replay graphs (no fallback to plain launches)
    replayed = _driven(Batch(spec, 2, "cpu", graphs=False))
    graph = replayed.capture(50)
    for _ in range(3):
        replayed.replay(graph)
    for other in (stepped, replayed):
        assert np.array_equal(other.steps(), plain.steps())
        for a, b in zip(_state(other), _state(plain)):
            assert np.array_equal(a, b)


def test_forward_and_outputs_leave_the_history_unchanged():
    spec = _scene()
    straight = _driven(Batch(spec, 2, "cpu"))
    straight.step(300)
    poked = _driven(Batch(spec, 2, "cpu"))
    for _ in range(30):
        poked.step(10)
        poked.forward()
        poked.outputs()
        poked.forward()
    assert np.all(poked._st.numpy()[:, L.S_COUNT] == 300)     # forward at step 300 commits its head
    assert np.all(straight._st.numpy()[:, L.S_COUNT] == 299)  # which the next step commits otherwise
    straight.step(1)
    poked.step(1)
    for a, b in zip(_state(poked), _state(straight)):
        assert np.array_equal(a, b)


def test_rk4_commits_once_per_step_and_matches_the_plugin():
    spec = _scene(mujoco.mjtIntegrator.mjINT_RK4)
    model = spec.compile()
    data = mujoco.MjData(model)
    data.ctrl[:] = [2.5, 4.0]
    batch = Batch(spec, 1, "cpu")
    batch.set_ctrl([[2.5, 4.0]])
    n = 1000
    rows = batch.record_steps(n)[:, 0, 0]
    sensor = model.sensor_adr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SENSOR, "a/tf_outputs")]
    c = np.empty_like(rows)
    for k in range(n):
        mujoco.mj_step(model, data)
        c[k] = data.sensordata[sensor:sensor + rows.shape[1]]
    c[:, 0] = np.arange(n) * 1e-3
    names = batch.columns()
    assert int(batch._st.numpy()[0, L.S_COUNT]) == n == int(plugin.history_state(model, data, "a/")[L.S_COUNT])
    _same_path({k: rows[:, i] for i, k in enumerate(names)}, {k: c[:, i] for i, k in enumerate(names)}, "RK4")


def test_per_world_mass_moves_the_hull_as_the_plugin_does():
    scn = _scenario("step_steer", duration=3.0)
    heavy = dataclasses.replace(scn, vehicle=dataclasses.replace(scn.vehicle, mass=16000.0, yaw_inertia=27000.0))
    batch = wsc.build([scn, scn], device="cpu")
    batch.set_parameters(worlds=[1], mass=16000.0, yaw_inertia=27000.0)
    kept = [[], []]
    wsc.run([scn, scn], lambda w, names, rows: kept[w].append(rows), batch=batch)
    names = batch.columns()
    rows = np.concatenate(kept[1])[::10]
    _same_path({k: rows[:, i] for i, k in enumerate(names)}, trackforce.run_scenario(heavy).columns, "mass")


def test_a_model_with_the_plugin_or_without_the_callbacks_stage_is_refused():
    model = _scene().compile()
    with pytest.raises(ValueError, match="plugin"):
        Batch(model, 1, "cpu")
    spec = _scene()
    spec.option.disableflags = int(mujoco.mjtDisableBit.mjDSBL_ACTUATION)
    with pytest.raises(ValueError, match="enable actuation"):
        Batch(spec, 1, "cpu")


def test_reset_restarts_its_worlds_only():
    spec = _scene()
    batch = _driven(Batch(spec, 3, "cpu"))
    untouched = _driven(Batch(spec, 3, "cpu"))
    fresh = Batch(spec, 3, "cpu")
    batch.step(200)
    batch.reset([1])
    assert batch.steps().tolist() == [200, 0, 200]
    from trackforce.warp import wp
    command = wp.array(np.tile(np.float32([2.2, 3.1]), (3, 1)), dtype=wp.float32, device="cpu")
    for b in (batch, fresh):
        b.set_ctrl(np.array([[2.2, 3.1]]), worlds=[1])
    batch.step(100)
    fresh.set_ctrl(command)                        # a device array: every world
    fresh.step(100)
    untouched.step(300)

    def live(b):   # what the next steps depend on (a rebuilt ring leaves old knots beyond its end)
        st, qpos, qvel, pose = _state(b)
        return (st[:, :L.S_HEADER], qpos, qvel, pose, np.column_stack(list(b.outputs().values())))

    for now, new, old in zip(live(batch), live(fresh), live(untouched)):
        assert np.array_equal(now[1], new[1])      # the reset world runs as a new batch's
        assert np.array_equal(now[[0, 2]], old[[0, 2]])


def test_two_vehicles_in_one_scene_match_the_plugin():
    plugin.register()
    spec = mujoco.MjSpec()
    spec.option.timestep = 0.001
    spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 0.05])
    trackforce.add_vehicle(spec, "paper", prefix="a/", pos=(0.0, 0.0), yaw_deg=0.0, history=3.0)
    trackforce.add_vehicle(spec, "paper", prefix="b/", pos=(0.0, 20.0), yaw_deg=90.0, history=3.0,
                           slip="material")
    commands = {"a/": (3.0, 4.5), "b/": (5.0, 2.0)}
    model = spec.compile()
    data = mujoco.MjData(model)
    for p, (r, l) in commands.items():
        data.ctrl[model.actuator(p + "track_right").id] = r
        data.ctrl[model.actuator(p + "track_left").id] = l
    batch = Batch(spec, 2, "cpu")
    for p, cmd in commands.items():
        batch.set_ctrl([cmd], worlds=[1], prefix=p)
    mujoco.mj_step(model, data, nstep=2000)
    batch.step(2000)
    tracks = trackforce.Tracks(model)
    for p, (r, l) in commands.items():
        c, w = tracks.outputs(data, p), batch.outputs(p)
        path = 2.0 * 0.5 * (r + l)                    # about the distance driven in 2 s
        assert np.hypot(w["x"][1] - c["x"], w["y"][1] - c["y"]) <= PATH_TOL * path, p
        assert abs(w["yaw"][1] - c["yaw"]) <= PATH_TOL * abs(c["yaw"] - batch.outputs(p)["yaw"][0]), p




def test_a_compiled_bare_model_keeps_its_vehicles_options():
    """A model compiled from ``without_plugin(spec)`` runs with the options its vehicles were added
    with (their ``<p>tf_options``), as the spec itself does, not the defaults."""
    from trackforce.physics.params import Options
    from trackforce.warp.scene import bare_model

    spec = mujoco.MjSpec()
    spec.option.timestep = 0.001
    spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 0.05])
    trackforce.add_vehicle(spec, "paper", prefix="a/", history=2.0, slip="material", load_iterations=2)
    _, from_spec = bare_model(spec)
    _, from_model = bare_model(plugin.without_plugin(spec).compile())
    assert from_model == from_spec and from_spec["a/"] != Options()
    assert (from_spec["a/"].history, from_spec["a/"].slip, from_spec["a/"].load_iterations) == (2.0, "material", 2)
