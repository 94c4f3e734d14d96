"""The 3-D hull (MODEL.md section 13) in the Warp batch (``trackforce.warp``) on Warp's CPU device
against the engine plugin (plain ``mujoco.mj_step`` on the same spec): a step steer on flat
ground, holding and climbing a 10 deg grade, a batch of two terrains equal to its single runs,
sum P = m g at rest, a ground with its own terrain, and set_state's placement (issue 27).

Tolerances, measured (22 December 2026, paper vehicle, 1 ms, Euler): MuJoCo Warp's float32
contacts and constraint solve give the wheels' normal loads within 2.5e-6 m g of C's float64
ones, so the track forces, and with them the path, follow to about float32's precision: the step
steer's CoG within 2.7e-5 m over an 11.9 m path (2.3e-6 of it), its yaw within 9.9e-6 rad of
0.83 rad turned (1.2e-5), the velocities within 4e-6 of their scale; on the grade the parked
hull's slide of 2.6 cm within 2.3e-7 m and the climb of 1.7 m within 5.5e-7 m. The bounds below
are about five times those."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import mujoco
import numpy as np
import pytest

pytest.importorskip("mujoco_warp", reason="the extra warp (mujoco-warp, warp-lang) is not installed")

import trackforce  # noqa: E402
from trackforce.mj import ground, placement  # noqa: E402
from trackforce.mj.declare import read_vehicle  # noqa: E402
from trackforce.mj.stepping import profile_value  # noqa: E402
from trackforce.warp import Batch  # noqa: E402
from trackforce.warp import scenarios as wsc  # noqa: E402

G = 9.81
M = 13200.0
STEER = np.array([[0.0, 0.5, 1.0, 1.2, 9.0], [0.0, 5.56, 5.56, 4.5, 4.5], [0.0, 5.56, 5.56, 6.5, 6.5]])
"""The paper's step steer (examples/step_steer.toml) compressed: 5.56 m/s after 0.5 s, the step at 1 s."""
PATH_TOL = 1e-5
"""The CoG's position within 1e-5 of the path (measured 2.3e-6) and at least 1e-5 m."""
YAW_TOL = 5e-5
"""The yaw within 5e-5 of the yaw turned (measured 1.2e-5) and at least 5e-8 rad."""
SPEED_TOL = 2e-5
"""Velocities within 2e-5 of their scale (m/s, and rad/s times 1 m; at least 1 m/s; measured 3.7e-6)."""
HEAVE_TOL = 2e-4
"""[m/s] the hull's heave velocity vz (hull frame; the sprung hull's bounce on MuJoCo's soft
contacts, where float32's rounding of the 0.1 mm penetrations shows most: measured 3.8e-5 parked
on the grade, against a vz of 2.3e-5 m/s still settling there)."""
LOAD_TOL = 1e-5
"""Normal loads and track forces within 1e-5 of m g (measured 2.5e-6)."""
DEFLECTION_TOL = 1e-5
"""[m] suspension deflections and the CoG's height (the heave's float32 jitter: measured 1.5e-6)."""


def _scene(gravity=(0.0, 0.0, -G), integrator=mujoco.mjtIntegrator.mjINT_EULER, drivetrain="kinematic"):
    spec = mujoco.MjSpec()
    spec.option.timestep = 1e-3
    spec.option.gravity = list(gravity)
    spec.option.integrator = integrator
    spec.worldbody.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 0.05])
    trackforce.add_vehicle(spec, "paper", prefix="a/", body="3d", drivetrain=drivetrain)
    return spec


def _grade(deg: float):
    """Gravity of a ground tilted by a grade (the vehicle faces uphill, +x), as tests/test_hull3d.py."""
    th = np.radians(deg)
    return -G * np.sin(th), 0.0, -G * np.cos(th)


def _plugin_run(spec, profile, steps: int):
    """The engine plugin's run of ``steps`` steps: its outputs at the end and the path length [m]."""
    model = spec.compile()
    data = mujoco.MjData(model)
    tracks = trackforce.Tracks(model)
    xy = np.empty((steps, 2))
    for k in range(steps):
        data.ctrl[0] = profile_value(profile[0], profile[1], data.time)
        data.ctrl[1] = profile_value(profile[0], profile[2], data.time)
        mujoco.mj_step(model, data)
        out = tracks.outputs(data, "a/")
        xy[k] = out["x"], out["y"]
    return out, float(np.sum(np.hypot(*np.diff(xy, axis=0).T)))


def _warp_run(spec, profile, steps: int, nworld: int = 1, **parameters):
    batch = Batch(spec, nworld, "cpu")
    if parameters:
        batch.set_parameters(**parameters)
    batch.set_profile(profile)
    batch.step(steps)
    return batch.outputs()


def _same_state(w: dict, c: dict, path: float, what: str) -> None:
    """World 0 of the Warp batch's outputs ``w`` against the plugin's ``c`` (the module docstring)."""
    dpos = float(np.hypot(w["x"][0] - c["x"], w["y"][0] - c["y"]))
    assert dpos <= PATH_TOL * max(path, 1.0), f"{what}: position off by {dpos:.3g} m over a {path:.4g} m path"
    dyaw = abs(float(w["yaw"][0]) - c["yaw"])
    assert dyaw <= YAW_TOL * max(abs(c["yaw"]), 1e-3), f"{what}: yaw off by {dyaw:.3g} rad"
    speed = max([abs(c[k]) for k in ("vx", "vy", "omega")] + [1.0])
    for k in ("vx", "vy", "omega"):
        assert abs(w[k][0] - c[k]) <= SPEED_TOL * speed, f"{what}: {k}"
    assert abs(w["vz"][0] - c["vz"]) <= HEAVE_TOL, f"{what}: vz"
    for k in [k for k in c if k.startswith(("load_", "force_", "qx_", "qy_", "tension_", "resistance_"))]:
        assert abs(w[k][0] - c[k]) <= LOAD_TOL * M * G, f"{what}: {k} {w[k][0]} against {c[k]}"
    for k in [k for k in c if k.startswith(("deflection_", "z"))]:
        assert abs(w[k][0] - c[k]) <= DEFLECTION_TOL, f"{what}: {k}"
    for k in [k for k in c if k.startswith(("contact_", "status"))]:
        assert w[k][0] == c[k], f"{what}: {k}"
    assert w["t"][0] == pytest.approx(c["t"], abs=1e-9)
    for k in ("roll", "pitch"):
        assert abs(w[k][0] - c[k]) <= YAW_TOL * 0.1, f"{what}: {k}"


def test_a_step_steer_on_flat_ground_matches_the_plugin():
    steps = 2500
    c, path = _plugin_run(_scene(), STEER, steps)
    w = _warp_run(_scene(), STEER, steps)
    assert path > 11.0 and c["yaw"] < -0.8            # it turned
    _same_state(w, c, path, "step steer")


@pytest.mark.parametrize("integrator, drivetrain", [(mujoco.mjtIntegrator.mjINT_IMPLICITFAST, "kinematic"),
                                                    (mujoco.mjtIntegrator.mjINT_RK4, "kinematic"),
                                                    (mujoco.mjtIntegrator.mjINT_EULER, "servo")])
def test_other_integrators_and_a_drivetrain_match_the_plugin(integrator, drivetrain):
    """1.5 s of the step steer with implicitfast, with RK4 (whose stages leave the history and the
    contact rows as they are), and with a servo drivetrain (the passive callback; the sprockets'
    reactions in qfrc_passive): measured within 8.7e-6 m over 6.3 m."""
    steps = 1500
    c, path = _plugin_run(_scene(integrator=integrator, drivetrain=drivetrain), STEER, steps)
    w = _warp_run(_scene(integrator=integrator, drivetrain=drivetrain), STEER, steps)
    _same_state(w, c, path, f"integrator {integrator}, {drivetrain}")


@pytest.mark.parametrize("speed", [0.0, 1.0])
def test_holding_and_climbing_a_grade_match_the_plugin(speed):
    """Parked (the hold of section 13 builds the shear while the hull slides 2.6 cm) and climbing
    at 1 m/s on a 10 deg grade; parked, sum P = m g cos(theta) (still settling: within 1e-4)."""
    profile = np.array([[0.0, 0.5, 9.0], [0.0, speed, speed], [0.0, speed, speed]])
    steps = 2000
    c, path = _plugin_run(_scene(_grade(10.0)), profile, steps)
    w = _warp_run(_scene(_grade(10.0)), profile, steps)
    _same_state(w, c, path, f"grade at {speed} m/s")
    total = sum(w[k][0] for k in w if k.startswith("load_"))
    assert speed > 0.0 or total == pytest.approx(M * G * np.cos(np.radians(10.0)), rel=1e-4)


def test_a_batch_of_two_terrains_equals_its_single_runs():
    frictions = (0.5, 0.9)
    steps = 1500
    batch = _warp_run(_scene(), STEER, steps, nworld=2, friction=list(frictions))
    for k, mu in enumerate(frictions):
        single = _warp_run(_scene(), STEER, steps, friction=mu)
        for col, values in single.items():
            np.testing.assert_allclose(batch[col][k], values[0], rtol=1e-12, atol=1e-12, err_msg=f"world {k}: {col}")
    assert batch["yaw"][0] != batch["yaw"][1]           # the terrains differ


def test_at_rest_the_loads_carry_the_weight():
    """Sum P = m g (section 13's check, 1e-6 in the plugin; float32 contacts here) after 1 s parked."""
    w = _warp_run(_scene(), np.array([[0.0, 1.0], [0.0, 0.0], [0.0, 0.0]]), 1000)
    loads = np.array([w[k][0] for k in w if k.startswith("load_")])
    assert loads.sum() == pytest.approx(M * G, rel=1e-5)
    assert np.all(loads > 0.0) and all(w[k][0] == 1.0 for k in w if k.startswith("contact_"))
    assert abs(w["pitch"][0]) < np.radians(0.05) and abs(w["roll"][0]) < np.radians(0.05)


def test_a_ground_with_its_own_terrain_matches_the_plugin():
    """The floor's tf_ground_floor (mu 0.5, K 5 cm, f_r 0.05) under the shoes instead of the
    vehicle's terrain (0.9, 7.5 cm, 0): the step steer turns less, as the plugin's does."""
    def scene():
        spec = _scene()
        ground.set_terrain(spec, "floor", trackforce.Terrain(0.5, 0.05, 0.05))
        return spec

    steps = 2000
    c, path = _plugin_run(scene(), STEER, steps)
    w = _warp_run(scene(), STEER, steps)
    _same_state(w, c, path, "floor terrain")
    plain = _warp_run(_scene(), STEER, steps)
    assert abs(plain["yaw"][0] - w["yaw"][0]) > 0.05 and c["resistance_right"] < 0.0


def test_set_state_places_the_hull_on_the_ground_and_set_parameters_takes_the_terrain_only():
    batch = Batch(_scene(), 2, "cpu")
    batch.set_state(worlds=[1], x=2.0, y=1.0, yaw=0.5, vx=1.0, omega=0.1)
    out = batch.outputs()
    for k, value in {"x": 2.0, "y": 1.0, "yaw": 0.5, "vx": 1.0, "omega": 0.1, "vy": 0.0, "pitch": 0.0}.items():
        assert out[k][1] == pytest.approx(value, abs=1e-6), k
        assert out[k][0] == pytest.approx(0.0, abs=1e-6), k
    model = _scene().compile()                        # the plugin path's placement (scenario.build.prepare)
    data = mujoco.MjData(model)
    placement.place(model, data, read_vehicle(model, "a/"), 2.0, 1.0, 0.5, 1.0, 0.0, 0.1)
    np.testing.assert_allclose(batch.data.qpos.numpy()[1], data.qpos, atol=1e-6)
    np.testing.assert_allclose(batch.data.qvel.numpy()[1], data.qvel, atol=1e-6)
    with pytest.raises(ValueError, match="terrain only"):
        batch.set_parameters(mass=12000.0)


def test_a_planar_and_a_3d_vehicle_in_one_scene_match_the_plugin():
    """Both kernels in one batch, each evaluating its own hulls (two worlds, the same commands)."""
    def scene():
        spec = _scene()
        trackforce.add_vehicle(spec, "paper", prefix="p/", pos=(0.0, 8.0))
        return spec

    commands = {"a/": (3.0, 4.0), "p/": (4.0, 3.0)}
    batch = Batch(scene(), 2, "cpu")
    model = scene().compile()
    data = mujoco.MjData(model)
    for p, speeds in commands.items():
        batch.set_ctrl(np.array([speeds]), prefix=p)
        data.ctrl[[model.actuator(p + "track_right").id, model.actuator(p + "track_left").id]] = speeds
    batch.step(1000)
    mujoco.mj_step(model, data, nstep=1000)
    tracks = trackforce.Tracks(model)
    for p in commands:
        w, c = batch.outputs(p), tracks.outputs(data, p)
        assert w["x"][0] == w["x"][1] and w["status"][0] == 0.0, p
        assert np.hypot(w["x"][0] - c["x"], w["y"][0] - c["y"]) <= PATH_TOL * 3.5, p     # about 3.5 m driven
        assert abs(w["yaw"][0] - c["yaw"]) <= YAW_TOL * abs(c["yaw"]), p


def test_reset_seeds_its_worlds_again():
    """A reset world starts again as a new batch does (the rest loads before its first solve; until
    its next step no loads: MuJoCo Warp's contacts are still the old pose's, as the plugin has
    none after mj_resetData)."""
    profile = np.array([[0.0, 0.3, 9.0], [0.0, 2.0, 2.0], [0.0, 3.0, 3.0]])
    batch = Batch(_scene(), 2, "cpu")
    batch.set_profile(profile)
    batch.step(300)
    batch.reset([1])
    first = batch.outputs()
    batch.step(300)
    fresh = _warp_run(_scene(), profile, 300)
    again = batch.outputs()
    for col, values in fresh.items():
        np.testing.assert_allclose(again[col][1], values[0], rtol=1e-12, atol=1e-12, err_msg=col)
    assert first["x"][0] > 0.1 and again["x"][0] > again["x"][1]
    assert first["load_right_1"][1] == 0.0 and first["contact_right_1"][1] == 0.0     # no solve since the reset


def test_a_3d_scenario_runs_as_the_warp_sweep_runs_it():
    """examples/park_grade.toml (20 deg, parked) for 2 s through ``warp.scenarios`` (``sweep --backend
    warp``: set_state places the hull) against ``run_scenario``: measured within 4.9e-7 m."""
    scn = trackforce.load_scenario(Path(__file__).resolve().parent.parent / "examples" / "park_grade.toml")
    scn = dataclasses.replace(scn, duration=2.0)
    c = trackforce.run_scenario(scn).columns
    (w,), (run,) = wsc.columns([scn], device="cpu")
    assert run.stopped == -1 and np.array_equal(w["t"], c["t"])
    assert np.hypot(w["x"] - c["x"], w["y"] - c["y"]).max() <= 1e-5
    assert np.abs(w["z"] - c["z"]).max() <= DEFLECTION_TOL
    assert -0.1 < c["x"][-1] < -0.01                    # it slid while the shear built up
