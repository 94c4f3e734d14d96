"""The 3-D hull with its force stage (MODEL.md section 13): the checks of section 13 on the
paper's vehicle, through the engine plugin (and the debug path, bit for bit)."""

from __future__ import annotations

import copy

import mujoco
import mujoco.rollout
import numpy as np
import pytest

import trackforce
from trackforce.mj import ground
from trackforce.mj.debug import Driver
from trackforce.mj.plugin.layout import CONTACT_ROW, CR_LOAD, CR_N, PAR_CONTACT_ADR, PAR_CONTACT_NUM
from trackforce.mj.plugin.state import parameters, vehicle_state
from trackforce.physics.reference import normal_loads
from trackforce.scenario.runner import run_scenario
from trackforce.scenario.spec import InputProfile, OutputSpec, Scenario, VehicleSpec

from conftest import make_paper_vehicle
from helpers import saved_and_reloaded

G = 9.81
M = 13200.0
STEER = InputProfile(time=np.array([0.0, 1.0, 3.0, 3.2, 12.0]), right=np.array([0.0, 5.56, 5.56, 4.5, 4.5]),
                     left=np.array([0.0, 5.56, 5.56, 6.5, 6.5]))
"""The paper's step steer (examples/step_steer.toml)."""


def _scene(gravity=(0.0, 0.0, -G), dt=1e-3, plugin=True, terrain=None, floor=True):
    spec = mujoco.MjSpec()
    spec.option.timestep = dt
    spec.option.gravity = list(gravity)
    if floor:
        spec.worldbody.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 0.05])
    trackforce.add_vehicle(spec, "paper", prefix="a/", body="3d", plugin=plugin)
    if terrain is not None:
        spec.numeric("a/tf_terrain").data = list(terrain)
    return spec


def _loads(out):
    return np.array([out[f"load_{s}_{i}"] for s in ("right", "left") for i in range(1, 6)])


def _tilted(grade_deg, cross_deg=0.0):
    """Gravity of a ground tilted by grade (the vehicle faces uphill, +x) and cross slope (its
    right side downhill), over a flat floor."""
    th, ph = np.radians(grade_deg), np.radians(cross_deg)
    return (-G * np.sin(th), -G * np.cos(th) * np.sin(ph), -G * np.cos(th) * np.cos(ph))


def test_at_rest_the_loads_are_section_8s_and_the_hull_is_level():
    model = _scene().compile()
    data = mujoco.MjData(model)
    mujoco.mj_step(model, data, nstep=2000)
    out = trackforce.Tracks(model).outputs(data, "a/")
    rest = normal_loads(make_paper_vehicle(), 0.0, 0.0, (0.0, 0.0))
    np.testing.assert_allclose(_loads(out), np.concatenate(rest.P), rtol=5e-3)      # section 13: within 0.5 %
    assert _loads(out).sum() == pytest.approx(M * G, rel=1e-6)
    assert abs(out["pitch"]) < np.radians(0.05) and abs(out["roll"]) < np.radians(0.05)
    assert out["tension_front_right"] == pytest.approx(7770.0) and out["status"] == 0
    assert all(out[f"contact_{s}_{i}"] == 1.0 for s in ("right", "left") for i in range(1, 6))


@pytest.mark.parametrize("grade, cross", [(20.0, 0.0), (0.0, 15.0)])
def test_loads_on_a_slope(grade, cross):
    """Sum P = m g cos(theta) on a grade; across a slope phi the track totals are
    W cos(phi)/2 +- W H sin(phi)/B (section 13: within 3 %)."""
    model = _scene(_tilted(grade, cross)).compile()
    data = mujoco.MjData(model)
    mujoco.mj_step(model, data, nstep=5000)
    p = _loads(trackforce.Tracks(model).outputs(data, "a/"))
    th, ph = np.radians(grade), np.radians(cross)
    w = M * G * np.cos(th)
    assert p.sum() == pytest.approx(w * np.cos(ph), rel=1e-3)
    shift = w * 1.028 * np.sin(ph) / 2.24
    assert p[:5].sum() == pytest.approx(w * np.cos(ph) / 2 + shift, rel=0.03)   # the right track is downhill
    assert p[5:].sum() == pytest.approx(w * np.cos(ph) / 2 - shift, rel=0.03)


def _run(body, dt=1e-3):
    return run_scenario(Scenario(duration=12.0, timestep=dt, input=STEER, output=OutputSpec(rate=100.0),
                                 vehicle=VehicleSpec(body=body))).columns


@pytest.fixture(scope="module")
def step_steers():
    return {"planar": _run("planar"), "3d": _run("3d"), "3d_half": _run("3d", dt=5e-4)}


def _at_seconds(cols):
    idx = [int(np.argmin(np.abs(cols["t"] - s))) for s in range(1, 13)]
    return cols["x"][idx], cols["y"][idx], cols["yaw"][idx]


def test_step_steer_on_flat_ground_follows_the_planar_model(step_steers):
    """Section 13: path within 1.5 % of the planar mode's at every second, yaw within 3 deg,
    steady yaw rate within 1 %."""
    plane, hull = step_steers["planar"], step_steers["3d"]
    path = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(plane["x"]), np.diff(plane["y"])))])
    px, py, pyaw = _at_seconds(plane)
    hx, hy, hyaw = _at_seconds(hull)
    share = np.hypot(px - hx, py - hy) / path[[int(np.argmin(np.abs(plane["t"] - s))) for s in range(1, 13)]]
    assert share.max() < 0.015, share
    assert np.degrees(np.abs(pyaw - hyaw)).max() < 3.0
    steady = plane["t"] > 9.6
    assert hull["omega"][steady].mean() == pytest.approx(plane["omega"][steady].mean(), rel=0.01)
    assert np.abs(hull["pitch"]).max() < np.radians(5.0) and np.all(np.isfinite(hull["z"]))


def test_halving_the_step_moves_the_manoeuvre_little(step_steers):
    """Section 13: halving the step moves a manoeuvre by < 0.5 % of its path."""
    a, b = step_steers["3d"], step_steers["3d_half"]
    path = np.sum(np.hypot(np.diff(a["x"]), np.diff(a["y"])))
    ax, ay, _ = _at_seconds(a)
    bx, by, _ = _at_seconds(b)
    assert np.hypot(ax - bx, ay - by).max() < 0.005 * path


@pytest.mark.parametrize("grade, settle_min, check_min", [(20.0, 1, 3), (35.0, 4, 4)])
def test_parked_on_a_grade_it_holds(grade, settle_min, check_min):
    """Tracks at zero speed on a grade with tan(theta) <= 0.8 mu (35 deg: 0.70 <= 0.72 for mu
    0.9): after settling it moves < 1 cm per minute (section 13)."""
    model = _scene(_tilted(grade)).compile()
    data = mujoco.MjData(model)
    mujoco.mj_step(model, data, nstep=60000 * settle_min)
    moved = []
    for _ in range(check_min):
        x0 = data.qpos[:2].copy()
        mujoco.mj_step(model, data, nstep=60000)
        moved.append(float(np.hypot(*(data.qpos[:2] - x0))))
    assert max(moved) < 0.01, moved
    assert trackforce.Tracks(model).outputs(data, "a/")["status"] == 0


def test_beyond_the_friction_slope_it_slides_at_coulombs_rate():
    """On a grade steeper than atan(mu) it slides at about g (sin(theta) - mu cos(theta))."""
    th, mu = np.radians(30.0), 0.5
    model = _scene(_tilted(30.0), terrain=(mu, 0.075, 0.0)).compile()
    data = mujoco.MjData(model)
    mujoco.mj_step(model, data, nstep=3000)
    v0, t0 = data.qvel[0], data.time
    mujoco.mj_step(model, data, nstep=2000)
    assert (data.qvel[0] - v0) / (data.time - t0) == pytest.approx(-G * (np.sin(th) - mu * np.cos(th)), rel=0.02)


@pytest.mark.parametrize("speed", [3.0, 5.0])
def test_across_the_heightfield(speed):
    """Section 13 on +-0.1 m bumps at 1 m wavelength (``ground.bumps``): every value finite, no
    wheel above 10 m g / (2 n), and the ground's mean vertical force (the contacts' normal forces
    and the shoes' shear, whose planes tilt with the bumps) m g within 1 %. The mean sum of the
    normal loads themselves is m g times the mean secant of the contact slopes (up to 32 deg on
    these bumps): measured 1.020 m g at 3 m/s and 1.008 m g at 5 m/s; held within 3 %."""
    spec = _scene(floor=False)
    ground.bumps(spec)
    spec.body("a/hull").pos = [-25.0, 0.0, 1.028 + 0.1]
    model = spec.compile()
    data = mujoco.MjData(model)
    data.qvel[0] = speed
    data.ctrl[:] = speed
    mujoco.mj_step(model, data, nstep=2000)
    p, hull = parameters(model, "a/"), model.body("a/hull").id
    pushed = [model.body(f"a/wheel_{s}_{i}").id for s in ("right", "left") for i in range(1, 6)] + \
        [model.body("a/tf_force").id]
    sums, vertical, peak = [], [], 0.0
    for _ in range(6000):
        mujoco.mj_step(model, data)
        rows = vehicle_state(model, data, "a/")[int(p[PAR_CONTACT_ADR]):][:CONTACT_ROW * int(p[PAR_CONTACT_NUM])]
        rows = rows.reshape(-1, CONTACT_ROW)
        normals = rows[:, CR_N:CR_N + 3] @ data.xmat[hull].reshape(3, 3).T
        sums.append(rows[:10, CR_LOAD].sum())
        vertical.append((rows[:, CR_LOAD] * normals[:, 2]).sum() + data.xfrc_applied[pushed, 2].sum())
        peak = max(peak, rows[:10, CR_LOAD].max())
    assert np.all(np.isfinite(data.qpos)) and np.all(np.isfinite(data.qvel)) and np.all(np.isfinite(sums))
    assert np.mean(vertical) == pytest.approx(M * G, rel=0.01)
    assert np.mean(sums) == pytest.approx(M * G, rel=0.03)
    assert peak < 10 * M * G / 10
    assert data.qpos[0] > -25.0 + 0.8 * speed * 8.0              # it kept going


def test_the_debug_path_is_the_plugin_bit_for_bit():
    """One force stage: mj.debug.Driver (mj_step1, the stage, mj_step2, the contact loads) gives
    the plugin's numbers for the 3-D hull too."""
    model = _scene().compile()
    debug = _scene(plugin=False).compile()
    a, b = mujoco.MjData(model), mujoco.MjData(debug)
    driver = Driver(debug)
    for n in range(1500):
        a.ctrl[:] = b.ctrl[:] = (3.0, 3.0 if n < 700 else 4.0)
        mujoco.mj_step(model, a)
        driver.step(b)
    assert np.array_equal(a.qpos, b.qpos) and np.array_equal(a.qvel, b.qvel)
    assert a.qvel[5] != 0.0                                 # it turned


def test_rollout_on_threads_equals_stepping_and_restored_states_continue():
    model = _scene().compile()
    data = mujoco.MjData(model)
    data.ctrl[:] = (3.0, 3.5)
    mujoco.mj_step(model, data, nstep=500)
    full = mujoco.mjtState.mjSTATE_FULLPHYSICS
    state = np.empty(mujoco.mj_stateSize(model, full))
    mujoco.mj_getState(model, data, state, full)
    warm = data.qacc_warmstart.copy()             # the contact solver's warm start: not in the state
    twin = copy.copy(data)
    mujoco.mj_step(model, data, nstep=300)
    datas = [mujoco.MjData(model) for _ in range(2)]
    control = np.tile(np.array([3.0, 3.5]), (2, 300, 1))
    states, _ = mujoco.rollout.rollout([model] * 2, datas, np.tile(state, (2, 1)), control, nstep=300,
                                       initial_warmstart=np.tile(warm, (2, 1)))
    ref = np.empty_like(state)
    mujoco.mj_getState(model, data, ref, full)
    np.testing.assert_array_equal(states[0, -1], ref)
    np.testing.assert_array_equal(states[1, -1], ref)
    mujoco.mj_step(model, twin, nstep=300)
    np.testing.assert_array_equal(twin.qpos, data.qpos)


def test_forward_and_rk4_do_not_read_the_loads_twice():
    """The loads are read once per step (the plugin's advance): mj_forward between steps changes
    nothing, and an RK4 model runs."""
    model = _scene().compile()
    a, b = mujoco.MjData(model), mujoco.MjData(model)
    for n in range(400):
        a.ctrl[:] = b.ctrl[:] = 3.0
        mujoco.mj_forward(model, b)
        mujoco.mj_forward(model, b)
        mujoco.mj_step(model, a)
        mujoco.mj_step(model, b)
    assert np.array_equal(a.qpos, b.qpos)
    rk4 = _scene().compile()
    rk4.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
    d = mujoco.MjData(rk4)
    d.ctrl[:] = 3.0
    mujoco.mj_step(rk4, d, nstep=2000)
    out = trackforce.Tracks(rk4).outputs(d, "a/")
    assert out["vx"] == pytest.approx(3.0, abs=0.05) and _loads(out).sum() == pytest.approx(M * G, rel=1e-3)


def test_saved_xml_steps_the_same_in_a_new_process(tmp_path):
    here, there = saved_and_reloaded(_scene(), tmp_path / "scene3d.xml", (2.0, 3.0), 700)
    np.testing.assert_allclose(there, here, rtol=0, atol=1e-9)


def test_a_ground_geom_with_its_own_terrain():
    """``tf_ground_<geom>`` gives a ground geom its own mu, K, f_r (docs/SCENARIO.md): on 20 deg
    the vehicle's own mu 0.9 holds, the floor's 0.3 slides at g (sin(theta) - 0.3 cos(theta))."""
    th = np.radians(20.0)
    spec = _scene(_tilted(20.0))
    ground.set_terrain(spec, "floor", trackforce.Terrain(0.3, 0.075, 0.0))
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_step(model, data, nstep=3000)
    v0, t0 = data.qvel[0], data.time
    mujoco.mj_step(model, data, nstep=2000)
    assert (data.qvel[0] - v0) / (data.time - t0) == pytest.approx(-G * (np.sin(th) - 0.3 * np.cos(th)), rel=0.02)
