"""The engine plugin (trackforce.mj.plugin): the track forces inside plain mujoco.mj_step.

Each test fails without the plugin: the reference is the debug path (``mj.debug.Driver``: mj_step1,
the force stage, mj_step2) on the same scene with the plugin removed (``without_plugin``)."""

import copy
import subprocess
import sys
import textwrap

import mujoco
import mujoco.rollout
import numpy as np
import pytest

from trackforce.mj.plugin import Status, history_state, output_columns, refresh, register, status, status_code, without_plugin
from trackforce.physics import layout
from trackforce.mj.debug import Driver
from trackforce.mj.scene import add_vehicle
from trackforce.mj.stepping import profile_value
from trackforce.mj.tracks import Tracks

from helpers import saved_and_reloaded

HISTORY = 1.0     # [s] a short horizon keeps plugin_state small (7069 doubles for the paper vehicle)
STEER = (np.array([0.0, 0.5, 1.0, 1.0, 2.0]), np.array([0.0, 3.0, 3.0, 2.0, 2.0]), np.array([0.0, 3.0, 3.0, 4.0, 4.0]))
"""A step steer: time [s], right and left track speeds [m/s]."""
FULL = mujoco.mjtState.mjSTATE_FULLPHYSICS


@pytest.fixture(scope="module", autouse=True)
def registered():
    assert register()


def _scene(prefixes=("a/",), drivetrain="kinematic", dt=0.001):
    spec = mujoco.MjSpec()
    spec.option.timestep = dt
    spec.worldbody.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 0.05])
    for k, p in enumerate(prefixes):
        add_vehicle(spec, "paper", prefix=p, pos=(0.0, 20.0 * k), history=HISTORY, drivetrain=drivetrain)
    return spec


def _steer(model, data):
    """The step steer's ctrl at data.time into every vehicle's track actuators (before mj_step)."""
    t, right, left = STEER
    for a in range(model.nu):
        name = model.actuator(a).name
        data.ctrl[a] = profile_value(t, right if name.endswith("right") else left, data.time)


def _run(model, data, steps, driver=None):
    """qpos after each step of the step steer; ``driver``: step with it (the debug path)."""
    out = []
    for _ in range(steps):
        _steer(model, data)
        if driver is not None:
            driver.step(data)
        else:
            mujoco.mj_step(model, data)
        out.append(data.qpos.copy())
    return np.array(out)


def _status(model, data, prefix="a/"):
    return Status._fields[status_code(model, data, prefix)]


def test_plain_mj_step_matches_the_debug_path():
    spec = _scene(("a/", "b/"))
    model = spec.compile()
    bare = without_plugin(spec).compile()
    assert model.nplugin == 2 and bare.nplugin == 0
    got = _run(model, mujoco.MjData(model), 2000)
    want = _run(bare, mujoco.MjData(bare), 2000, Driver(bare))
    assert np.max(np.abs(got - want)) <= 1e-9
    assert abs(got[-1, 2]) > 0.3          # the vehicles turned
    assert np.max(np.abs(got[:, :3] - got[:, 3:6])) <= 1e-9   # and the two did alike


@pytest.mark.filterwarnings("ignore:trackforce. vehicle a/. at time step")   # both paths use the same v_eps
def test_servo_drivetrain_reaction_matches_the_debug_path():
    spec = _scene(drivetrain="servo")
    model = spec.compile()
    bare = without_plugin(spec).compile()
    got = _run(model, mujoco.MjData(model), 1000)
    want = _run(bare, mujoco.MjData(bare), 1000, Driver(bare))
    assert np.max(np.abs(got - want)) <= 1e-9


def test_sensor_holds_the_output_columns_before_the_step():
    spec = _scene()
    model = spec.compile()
    bare = without_plugin(spec).compile()
    data, ref = mujoco.MjData(model), mujoco.MjData(bare)
    tracks = Tracks(bare)
    driver = Driver(bare)
    names = output_columns(model, "a/")
    sensor = model.sensor("a/tf_outputs")
    assert sensor.dim[0] == len(names) == len(tracks.columns("a/")) + 1
    for n in range(1200):
        _steer(model, data)
        _steer(bare, ref)
        want = tracks.outputs(ref, "a/")                     # the row at t_n, applied over the step
        mujoco.mj_step(model, data)
        driver.step(ref)
        got = dict(zip(names, data.sensordata[sensor.adr[0]:sensor.adr[0] + sensor.dim[0]]))
        if n % 100 == 99:
            for k in ("t", "x", "vx", "vy", "omega", "beta", "force_right", "force_left", "load_left_3", "status"):
                assert got[k] == pytest.approx(want[k], rel=1e-9, abs=1e-9), k
    assert Status._fields[int(got["plugin_status"])] == "OK" and got["force_right"] != 0.0


def test_nstep_copies_and_restored_states_continue_bit_identically():
    model = _scene().compile()
    data = mujoco.MjData(model)
    _run(model, data, 800)
    saved = np.empty(mujoco.mj_stateSize(model, FULL))
    mujoco.mj_getState(model, data, saved, FULL)
    twin = copy.copy(data)
    _steer(model, data)
    mujoco.mj_step(model, data, nstep=500)
    for other in (twin, mujoco.MjData(model)):
        if other is not twin:
            mujoco.mj_setState(model, other, saved, FULL)
        _steer(model, other)
        for _ in range(500):
            mujoco.mj_step(model, other)
        np.testing.assert_array_equal(other.qpos, data.qpos)
        np.testing.assert_array_equal(other.plugin_state, data.plugin_state)
    assert _status(model, data) == "OK" and data.qvel[0] > 1.0


def test_two_thread_rollout_from_mid_run_states_equals_continuing():
    model = _scene().compile()
    data = mujoco.MjData(model)
    starts = []
    for _ in range(4):
        _run(model, data, 300)
        state = np.empty(mujoco.mj_stateSize(model, FULL))
        mujoco.mj_getState(model, data, state, FULL)
        starts.append(state)
    control = np.array([[2.0, 4.0], [4.0, 2.0], [3.0, 3.0], [0.0, 5.0]])[:, None, :].repeat(400, axis=1)
    datas = [mujoco.MjData(model) for _ in range(2)]
    states, _ = mujoco.rollout.rollout(model, datas, np.array(starts), control)
    for b, start in enumerate(starts):
        mujoco.mj_setState(model, data, start, FULL)
        data.ctrl[:] = control[b, 0]
        mujoco.mj_step(model, data, nstep=400)
        serial = np.empty(mujoco.mj_stateSize(model, FULL))
        mujoco.mj_getState(model, data, serial, FULL)
        np.testing.assert_array_equal(states[b, -1], serial)
    vx = states[2, -1, 1 + model.nq]                        # tracks at 3 m/s: the hull follows
    assert 2.5 < vx <= 3.0 and _status(model, data) == "OK"


def test_reset_data_rebuilds_the_history():
    model = _scene().compile()
    data = mujoco.MjData(model)
    _run(model, data, 500)
    mujoco.mj_resetData(model, data)
    assert _status(model, data) == "PENDING"
    np.testing.assert_array_equal(_run(model, data, 500), _run(model, mujoco.MjData(model), 500))


def test_a_push_on_the_hull_adds_to_the_track_forces():
    spec = _scene()
    model = spec.compile()
    bare = without_plugin(spec).compile()
    push = np.array([0.0, 2.0e4, 0.0, 0.0, 0.0, 0.0])       # sideways [N]
    data, ref = mujoco.MjData(model), mujoco.MjData(bare)
    data.xfrc_applied[model.body("a/hull").id] = push
    ref.xfrc_applied[bare.body("a/hull").id] = push
    driver = Driver(bare)
    for _ in range(1000):
        _steer(model, data)
        _steer(bare, ref)
        mujoco.mj_step(model, data)
        driver.step(ref)
    assert np.max(np.abs(data.qpos - ref.qpos)) <= 1e-9
    assert ref.qpos[1] > 0.05                                # the push moved it


def _python(code, **env):
    """Run code in a fresh interpreter; its stdout."""
    import os

    res = subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True, text=True,
                         env={**os.environ, **env}, timeout=300)
    assert res.returncode == 0, res.stderr
    return res


@pytest.mark.parametrize("load", ["trackforce.load_model({path!r})",
                                  "trackforce.register() and mujoco.MjModel.from_xml_path({path!r})"])
def test_saved_xml_reloads_in_a_new_process_and_steps_the_same(tmp_path, load):
    here, there = saved_and_reloaded(_scene(), tmp_path / "scene.xml", (2.0, 4.0), 700, load)
    assert there == here


def test_a_model_without_vehicle_steps_as_without_trackforce():
    code = """
        import mujoco
        m = mujoco.MjModel.from_xml_string("<mujoco><worldbody><body><joint type='hinge' damping='0.1'/>"
                                           "<geom size='.1' pos='0 0 -.5'/></body></worldbody></mujoco>")
        d = mujoco.MjData(m)
        d.qvel[:] = 1.0
        mujoco.mj_step(m, d, nstep=1000)
        print(repr(float(d.qpos[0])))
    """
    plain = _python(code).stdout
    registered = _python("from trackforce.mj.plugin import register; register()\n" + textwrap.dedent(code)).stdout
    assert plain == registered


def test_another_model_compiled_in_between_changes_nothing():
    spec = _scene()
    model = spec.compile()
    data, twin = mujoco.MjData(model), mujoco.MjData(model)
    first = _run(model, data, 300)
    _scene(("z/",)).compile()                  # another vehicle's model, packed at its compile
    mujoco.MjModel.from_xml_string("<mujoco/>")
    np.testing.assert_array_equal(_run(model, twin, 300), first)
    assert first[-1, 0] > 0.1


def test_without_jit_nothing_is_registered_and_one_line_says_so():
    res = _python("from trackforce.mj.plugin import register; print(register())", NUMBA_DISABLE_JIT="1")
    assert res.stdout.strip() == "False"
    assert len(res.stderr.strip().splitlines()) == 1 and "NUMBA_DISABLE_JIT" in res.stderr


def test_rk4_commits_the_history_once_per_step_and_agrees_with_euler():
    spec = _scene()
    euler = spec.compile()
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_RK4
    model = spec.compile()
    data = mujoco.MjData(model)
    got = _run(model, data, 1000)              # compute runs four times per step, commits once
    st = history_state(model, data, "a/")
    assert st[layout.S_COUNT] == 1000 and abs(st[layout.S_TIME] - data.time) < 1e-12
    want = _run(euler, mujoco.MjData(euler), 1000)
    path = np.sum(np.hypot(*np.diff(want[:, :2], axis=0).T))
    assert np.max(np.hypot(*(got[:, :2] - want[:, :2]).T)) < 1e-3 * path and path > 1.0


def test_forward_and_finite_difference_derivatives_leave_the_run_unchanged():
    model = _scene().compile()
    data, twin = mujoco.MjData(model), mujoco.MjData(model)
    _run(model, data, 400)
    _run(model, twin, 400)
    mujoco.mj_forward(model, data)
    mujoco.mj_forward(model, data)
    nv = model.nv
    a, b = np.zeros((2 * nv, 2 * nv)), np.zeros((2 * nv, model.nu))
    mujoco.mjd_transitionFD(model, data, 1e-6, True, a, b, None, None)
    # ctrl (the track speeds) acts within the step: faster tracks push forward, the faster right
    # track turns left (evaluated in the actuator stage; from the passive stage B would be 0)
    assert b[nv, 0] > 1e-7 and b[nv, 1] > 1e-7 and b[nv + 2, 0] > 1e-7 > -1e-7 > b[nv + 2, 1]
    np.testing.assert_array_equal(_run(model, data, 200), _run(model, twin, 200))


def test_ctrl_set_in_a_control_callback_acts_in_the_same_step():
    model = _scene().compile()
    want = _run(model, mujoco.MjData(model), 300)
    data = mujoco.MjData(model)
    got = []
    mujoco.set_mjcb_control(_steer)            # a user's callback coexists with the plugin
    try:
        for _ in range(300):
            mujoco.mj_step(model, data)
            got.append(data.qpos.copy())
    finally:
        mujoco.set_mjcb_control(None)
    np.testing.assert_array_equal(np.array(got), want)


def test_a_scene_attached_under_another_prefix_keeps_its_plugin():
    inner = _scene()
    outer = mujoco.MjSpec()
    outer.option.timestep = 0.001
    outer.nuserdata = inner.nuserdata
    outer.attach(inner, frame=outer.worldbody.add_frame(), prefix="x/")
    model = outer.compile()
    data = mujoco.MjData(model)
    data.ctrl[:] = (3.0, 3.0)
    mujoco.mj_step(model, data, nstep=500)
    assert status(model, data, "x/a/") == "x/a/tf_plugin: OK" and data.qvel[0] > 1.0


def test_batch_example_runs(tmp_path):
    out = tmp_path / "paths.svg"
    res = subprocess.run([sys.executable, "examples/rollout_batch.py", "--vehicles", "8", "--seconds", "0.5",
                          "--out", str(out)], capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    assert out.read_text().count("<polyline") == 8 and "8 vehicles x 500 steps" in res.stdout


def test_a_rollout_over_several_models_uses_each_models_vehicle():
    model = _scene().compile()
    heavier = copy.copy(model)
    heavier.body_mass[heavier.body("a/hull").id] *= 1.5
    mujoco.mj_setConst(heavier, mujoco.MjData(heavier))
    refresh(heavier)
    data = mujoco.MjData(model)
    start = np.empty(mujoco.mj_stateSize(model, FULL))
    mujoco.mj_getState(model, data, start, FULL)
    control = np.tile([[[2.0, 4.0]]], (2, 300, 1))
    states, _ = mujoco.rollout.rollout([model, heavier], data, np.tile(start, (2, 1)), control)
    for b, m in enumerate((model, heavier)):
        serial = mujoco.MjData(m)
        serial.ctrl[:] = (2.0, 4.0)
        mujoco.mj_step(m, serial, nstep=300)
        np.testing.assert_array_equal(states[b, -1, 1:1 + m.nq], serial.qpos)
    assert abs(states[0, -1, 3] - states[1, -1, 3]) > 1e-3     # the heavier one turned less quickly
