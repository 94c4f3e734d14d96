"""The drop-in API: add_vehicle, Tracks (outputs, info, reset), the debug path (mj.debug.Driver),
state in MjData, drivetrain, and its agreement with `trackforce run`."""

import copy
import warnings

import mujoco
import numpy as np
import pytest

import trackforce
from trackforce.mj import declare, edit
from trackforce.mj.debug import Driver
from trackforce.mj.scene import add_vehicle
from trackforce.mj.plugin import history_state, plugin_sizes
from trackforce.mj.stepping import profile_value
from trackforce.mj.tracks import Tracks
from trackforce.physics import layout
from trackforce.scenario.runner import run_scenario
from trackforce.scenario.spec import InputProfile, OutputSpec, Scenario, VehicleSpec

PROFILE = InputProfile(time=np.array([0.0, 1.0, 2.0, 2.2, 4.0]), right=np.array([0.0, 4.0, 4.0, 3.0, 3.0]),
                       left=np.array([0.0, 4.0, 4.0, 5.0, 5.0]))


def _empty_scene(dt=0.001, integrator=None):
    spec = mujoco.MjSpec()
    spec.option.timestep = dt
    if integrator is not None:
        spec.option.integrator = integrator
    spec.worldbody.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 0.05])
    return spec


def _drive(model, data, tracks, prefix, steps, profile=PROFILE):
    """Step with the profile written into the prefix's actuators (by ``mj_step``, or by the debug
    path for a vehicle without the plugin); rows of outputs."""
    ar = model.actuator(prefix + "track_right").id
    al = model.actuator(prefix + "track_left").id
    driver = None if tracks.plugin else Driver(model)
    rows = []
    for n in range(steps + 1):
        data.ctrl[ar] = profile_value(profile.time, profile.right, data.time)
        data.ctrl[al] = profile_value(profile.time, profile.left, data.time)
        rows.append(tracks.outputs(data, prefix))
        if n < steps:
            if driver is None:
                mujoco.mj_step(model, data)
            else:
                driver.step(data)
    return {k: np.array([r[k] for r in rows]) for k in rows[0]}


def test_added_vehicle_matches_trackforce_run():
    ref = run_scenario(Scenario(duration=4.0, input=PROFILE, output=OutputSpec(rate=1000.0))).columns
    spec = _empty_scene()
    add_vehicle(spec, "paper", prefix="a/", pos=(0.0, 0.0))
    model = spec.compile()
    data = mujoco.MjData(model)
    got = _drive(model, data, Tracks(model), "a/", 4000)
    for k in ("x", "y", "yaw", "vx", "omega", "load_right_1", "force_left"):
        np.testing.assert_allclose(got[k], ref[k], rtol=0, atol=1e-9 * max(1.0, np.abs(ref[k]).max()), err_msg=k)


def test_placement_keeps_slides_on_world_axes():
    spec = _empty_scene()
    add_vehicle(spec, "paper", prefix="a/", pos=(3.0, -2.0), yaw_deg=90.0)
    model = spec.compile()
    data = mujoco.MjData(model)
    tracks = Tracks(model)
    out = _drive(model, data, tracks, "a/", 1500)
    assert abs(out["x"][0] - 3.0) < 1e-12 and abs(out["y"][0] + 2.0) < 1e-12
    assert abs(out["yaw"][0] - np.pi / 2) < 1e-12
    # Heading +Y: the vehicle moves along +Y, not along X.
    assert out["y"][-1] - out["y"][0] > 2.0 and abs(out["x"][-1] - 3.0) < 0.05


def test_two_vehicles_are_independent():
    spec = _empty_scene()
    add_vehicle(spec, "paper", prefix="a/", pos=(0.0, 0.0))
    add_vehicle(spec, "paper", prefix="b/", pos=(0.0, 30.0))
    model = spec.compile()
    data = mujoco.MjData(model)
    tracks = Tracks(model)
    assert tracks.prefixes == ["a/", "b/"] and tracks.plugin
    ar, al, br, bl = (model.actuator(n).id for n in ("a/track_right", "a/track_left", "b/track_right", "b/track_left"))
    for n in range(2000):
        t = data.time
        data.ctrl[ar] = profile_value(PROFILE.time, PROFILE.right, t)
        data.ctrl[al] = profile_value(PROFILE.time, PROFILE.left, t)
        data.ctrl[br] = data.ctrl[bl] = 2.0
        mujoco.mj_step(model, data)
    a = tracks.outputs(data, "a/")
    # Vehicle a alone in a scene:
    spec1 = _empty_scene()
    add_vehicle(spec1, "paper", prefix="a/", pos=(0.0, 0.0))
    m1 = spec1.compile()
    d1 = mujoco.MjData(m1)
    alone = _drive(m1, d1, Tracks(m1), "a/", 2000)
    assert a["x"] == alone["x"][-1] and a["yaw"] == alone["yaw"][-1]
    b = tracks.outputs(data, "b/")
    assert abs(b["yaw"]) < 1e-12 and abs(b["y"] - 30.0) < 1e-9


def test_vehicle_stops_at_a_wall():
    spec = _empty_scene()
    add_vehicle(spec, "paper", prefix="a/")
    spec.worldbody.add_geom(name="wall", type=mujoco.mjtGeom.mjGEOM_BOX, pos=[8.0, 0.0, 1.0], size=[0.2, 5.0, 1.0])
    model = spec.compile()
    data = mujoco.MjData(model)
    tracks = Tracks(model)
    data.ctrl[:] = 4.0
    xs = []
    for _ in range(6000):
        mujoco.mj_step(model, data)
        xs.append(tracks.outputs(data, "a/")["x"])
        assert np.all(np.isfinite(data.qpos)) and np.all(np.isfinite(data.qvel))
    # Hull front at x + 2.6 m meets the wall face at 7.8 m.
    assert 5.0 < xs[-1] < 5.3 and abs(xs[-1] - xs[-1000]) < 0.02


def test_copied_data_continues_identically():
    spec = _empty_scene()
    add_vehicle(spec, "paper", prefix="a/")
    model = spec.compile()
    data = mujoco.MjData(model)
    tracks = Tracks(model)
    _drive(model, data, tracks, "a/", 1500)
    twin = copy.copy(data)   # mj_copyData: plugin_state, and so the history, comes along
    other = mujoco.MjData(model)
    mujoco.mj_copyData(other, model, data)
    runs = [_drive(model, d, tracks, "a/", 1000, profile=PROFILE) for d in (data, twin, other)]
    for r in runs[1:]:
        for k in ("x", "yaw", "qx_right_5", "slip_left_3"):
            np.testing.assert_array_equal(r[k], runs[0][k])


def test_restored_state_continues_identically():
    spec = _empty_scene()
    add_vehicle(spec, "paper", prefix="a/")
    model = spec.compile()
    data = mujoco.MjData(model)
    tracks = Tracks(model)
    _drive(model, data, tracks, "a/", 1200)
    what = mujoco.mjtState.mjSTATE_INTEGRATION
    saved = np.empty(mujoco.mj_stateSize(model, what))
    mujoco.mj_getState(model, data, saved, what)
    first = _drive(model, data, tracks, "a/", 800)
    mujoco.mj_setState(model, data, saved, what)
    second = _drive(model, data, tracks, "a/", 800)
    for k in ("x", "yaw", "qy_left_1"):
        np.testing.assert_array_equal(first[k], second[k])


def test_reset_rebuilds_history():
    spec = _empty_scene()
    add_vehicle(spec, "paper", prefix="a/")
    model = spec.compile()
    data = mujoco.MjData(model)
    tracks = Tracks(model)
    _drive(model, data, tracks, "a/", 300)
    mujoco.mj_resetData(model, data)   # time back to 0, plugin_state zeroed
    again = _drive(model, data, tracks, "a/", 300)
    fresh_data = mujoco.MjData(model)
    fresh = _drive(model, fresh_data, Tracks(model), "a/", 300)
    np.testing.assert_array_equal(again["x"], fresh["x"])
    _drive(model, data, tracks, "a/", 10)
    assert history_state(model, data, "a/")[layout.S_VALID] == 1.0
    tracks.reset(data)
    assert history_state(model, data, "a/")[layout.S_VALID] == 0.0


def test_the_debug_path_is_the_plugin_bit_for_bit():
    spec = _empty_scene()
    add_vehicle(spec, "paper", prefix="a/", slip="material", history=10.0)
    model = spec.compile()
    with pytest.raises(TypeError):
        Tracks(model, history=10.0)                   # options are the model's: add_vehicle's
    plain = _empty_scene()
    add_vehicle(plain, "paper", prefix="a/", plugin=False, slip="material", history=10.0)
    debug = plain.compile()
    assert debug.nplugin == 0 and debug.nuserdata > 0
    via_plugin = _drive(model, mujoco.MjData(model), Tracks(model), "a/", 1000)
    via_driver = _drive(debug, mujoco.MjData(debug), Tracks(debug), "a/", 1000)
    for k in via_plugin:                              # one force stage: the same numbers
        np.testing.assert_array_equal(via_plugin[k], via_driver[k], err_msg=k)


def test_stiff_servo_converges_to_kinematic():
    scn = Scenario(duration=4.0, input=PROFILE)
    kin = run_scenario(scn).columns
    path = np.sum(np.hypot(np.diff(kin["x"]), np.diff(kin["y"])))
    errors = []
    for gain in (2.0e4, 2.0e5, 1.2e6):
        # A heavy driveline allows a stiff servo at 1 ms (gain dt / I_s < 2) and keeps the
        # default v_eps at 0.01 m/s, the kinematic run's.
        servo = run_scenario(Scenario(duration=4.0, input=PROFILE, vehicle=VehicleSpec(
            drivetrain="servo", servo_gain=gain, torque_limit=1e9, sprocket_inertia=800.0))).columns
        errors.append((np.hypot(servo["x"][-1] - kin["x"][-1], servo["y"][-1] - kin["y"][-1]),
                       abs(servo["yaw"][-1] - kin["yaw"][-1])))
    assert errors[0] > errors[1] > errors[2]
    assert errors[2][0] < 0.002 * path and errors[2][1] < np.radians(0.2)
    # The outputs carry the drivetrain: sprocket torque r_s F_j and power F_j Vt_j.
    np.testing.assert_allclose(servo["sprocket_torque_right"], 0.25 * servo["force_right"])
    np.testing.assert_allclose(servo["power_left"], servo["force_left"] * servo["vt_left"])
    assert np.abs(kin["vt_right"][-1] - servo["vt_right"][-1]) < 0.05


def test_torque_limit_loses_track_speed_in_a_pivot():
    pivot = InputProfile(time=np.array([0.0, 1.0, 5.0]), right=np.array([0.0, -1.5, -1.5]), left=np.array([0.0, 1.5, 1.5]))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        weak = run_scenario(Scenario(duration=5.0, input=pivot, vehicle=VehicleSpec(
            drivetrain="servo", torque_limit=3000.0))).columns
    assert abs(weak["vt_left"][-1]) < 0.5 * 1.5
    assert abs(abs(weak["sprocket_torque_left"][-1]) - 3000.0) < 100.0


def test_bad_input_is_named():
    spec = _empty_scene()
    with pytest.raises(ValueError, match="unknown vehicle 'tank'"):
        add_vehicle(spec, "tank")
    add_vehicle(spec, "paper", prefix="a/")
    with pytest.raises(ValueError, match="prefix 'a/'"):
        add_vehicle(spec, "paper", prefix="a/")
    model = spec.compile()
    tracks = Tracks(model)
    with pytest.raises(KeyError, match="'b/'"):
        tracks.outputs(mujoco.MjData(model), "b/")
    with pytest.raises(ValueError, match="drivetrain"):
        add_vehicle(_empty_scene(), "paper", drivetrain="diesel")
    with pytest.warns(UserWarning, match="below the stability limit"):
        add_vehicle(_empty_scene(), "paper", prefix="a/", slip_speed_eps=0.001)
    big = _empty_scene(dt=0.01)
    add_vehicle(big, "paper", prefix="a/")
    big_model = big.compile()
    with warnings.catch_warnings():
        warnings.simplefilter("error")       # a default that rises is information, not a warning
        coarse = Tracks(big_model)
    info = coarse.info["a/"]
    assert info["v_eps_default"] and info["v_eps"] == pytest.approx(1.5 * info["v_min"]) and info["v_eps"] > 0.01


def test_missing_actuator_is_named():
    spec = mujoco.MjSpec.from_file(str(trackforce.mj.vehicles.scene_path("paper")))
    spec.delete(spec.actuator("track_left"))
    with pytest.raises(declare.DeclarationError, match="track_left"):
        Tracks(spec.compile())


def test_debug_vehicles_keep_their_state_in_userdata_after_the_users():
    spec = _empty_scene(dt=0.002)
    spec.nuserdata = 7                                 # the user's own
    add_vehicle(spec, "paper", prefix="a/", history=10.0, plugin=False)
    add_vehicle(spec, "paper", prefix="b/", pos=(0.0, 20.0), history=10.0, plugin=False)
    state = plugin_sizes(spec, "a/")[1]
    model = spec.compile()
    assert model.nuserdata == 7 + 2 * state
    data = mujoco.MjData(model)
    data.userdata[:7] = 1.5
    _drive(model, data, Tracks(model), "b/", 20)
    assert np.all(data.userdata[:7] == 1.5)            # untouched
    assert history_state(model, data, "a/")[layout.S_VALID] == 1.0
    assert history_state(model, data, "b/")[layout.S_VALID] == 1.0


def test_two_vehicle_example_scene(tmp_path, capsys):
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "examples" / "scene_two_vehicles.py"
    spec = importlib.util.spec_from_file_location("scene_two_vehicles", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    rrd = tmp_path / "two.rrd"
    assert mod.main(["--duration", "9", "--rrd", str(rrd)]) == 0
    out = capsys.readouterr().out
    b = next(line for line in out.splitlines() if line.startswith("b/"))
    vx = float(b.split("vx=")[1].split()[0])
    assert "x=22.10 m" in b and abs(vx) < 0.005          # stopped at the wall face (25 - 0.3 - 2.6)
    assert rrd.stat().st_size > 0


def _paper_scene(dt):
    spec = _empty_scene(dt=dt)
    add_vehicle(spec, "paper", prefix="a/")
    return spec.compile()


def test_timestep_changed_after_tracks_follows_the_new_step():
    # Issue 14 item 6: the history was packed for the old step and rebuilt at every new one.
    model = _paper_scene(0.001)
    tracks = Tracks(model)
    model.opt.timestep = 0.002
    changed = _drive(model, mujoco.MjData(model), tracks, "a/", 1000)
    assert tracks.info["a/"]["dt"] == 0.002
    fresh_model = _paper_scene(0.002)
    fresh = _drive(fresh_model, mujoco.MjData(fresh_model), Tracks(fresh_model), "a/", 1000)
    for k in ("x", "y", "yaw", "load_right_1", "slip_left_3"):
        np.testing.assert_array_equal(changed[k], fresh[k], err_msg=k)
    # Back to a finer step than the model was built at: the knot history's size does not
    # depend on the step (params.history_knots), so it fits and follows too.
    tracks_2ms = Tracks(fresh_model)
    fresh_model.opt.timestep = 0.001
    back = _drive(fresh_model, mujoco.MjData(fresh_model), tracks_2ms, "a/", 1000)
    assert tracks_2ms.info["a/"]["dt"] == 0.001
    ms_model = _paper_scene(0.001)
    at_1ms = _drive(ms_model, mujoco.MjData(ms_model), Tracks(ms_model), "a/", 1000)
    for k in ("x", "yaw", "load_right_1"):
        np.testing.assert_array_equal(back[k], at_1ms[k], err_msg=k)


def test_light_vehicles_compile_and_run():
    # Issue 14 item 7: Ixx, Iyy of the paper hull were kept, and Iz < 11 000 kg m^2 was invalid.
    r = run_scenario(Scenario(duration=1.0, input=PROFILE, vehicle=VehicleSpec(mass=3000.0, yaw_inertia=5000.0)))
    assert r.vehicle.yaw_inertia == pytest.approx(5000.0, rel=1e-6) and r.columns["vx"][-1] > 1.0
    path = trackforce.mj.vehicles.scene_path("paper")
    for mass in (200.0, 3000.0, 13200.0, 80000.0):
        for iz in (10.0, 1000.0, 5000.0, 10999.0, 22325.0, 3e5):
            spec = mujoco.MjSpec.from_file(str(path))
            edit.set_mass(spec, "", mass)
            edit.set_yaw_inertia(spec, "", iz)
            v = declare.read_vehicle(spec.compile()).vehicle
            assert v.mass == mass and v.yaw_inertia == pytest.approx(iz, rel=1e-9)


@pytest.mark.parametrize("yaw_deg", [15.0, 30.0, 45.0, 137.5, -60.0])
def test_saved_model_at_any_yaw_steps_like_the_original(yaw_deg, tmp_path):
    spec = _empty_scene()
    add_vehicle(spec, "paper", prefix="a/", pos=(1.5, -2.0), yaw_deg=yaw_deg)
    model = spec.compile()
    reloaded = mujoco.MjModel.from_xml_string(spec.to_xml())
    mujoco.mj_saveLastXML(str(tmp_path / "saved.xml"), reloaded)      # and saved again by MuJoCo
    loaded = [reloaded, mujoco.MjModel.from_xml_path(str(tmp_path / "saved.xml"))]
    ref = _drive(model, mujoco.MjData(model), Tracks(model), "a/", 600)
    assert ref["yaw"][0] == pytest.approx(np.radians(yaw_deg), abs=3e-6)   # the 6-digit fixed point
    for m in loaded:
        got = _drive(m, mujoco.MjData(m), Tracks(m), "a/", 600)
        for k in ("x", "y", "yaw", "vx", "force_left"):
            np.testing.assert_allclose(got[k], ref[k], rtol=0, atol=1e-9, err_msg=k)


def test_turned_attachment_frame_gets_a_hint():
    spec = _empty_scene()
    add_vehicle(spec, "paper", prefix="a/")
    spec.body("a/hull").quat = [np.cos(0.2), 0, 0, np.sin(0.2)]     # the hull turned, its slides with it
    with pytest.raises(declare.DeclarationError, match=r"a/slide_x must point along world \(1, 0, 0\), points "
                                                       r"along .*add_vehicle\(\.\.\., yaw_deg=\.\.\.\)"):
        Tracks(spec.compile())


def test_repr_and_info_tell_what_was_built():
    spec = _empty_scene()
    add_vehicle(spec, "paper", prefix="a/")
    add_vehicle(spec, "paper", prefix="b/", pos=(0.0, 20.0), drivetrain="servo")
    tracks = Tracks(spec.compile())
    text = repr(tracks)
    assert text.startswith("Tracks(2 vehicles [a/: kinematic, v_eps=0.01 m/s (default), b/: servo, v_eps=0.09")
    assert "dt=0.001 s" in text
    info = tracks.info
    assert info["a/"]["v_eps"] == 0.01 and info["b/"]["servo_gain"] == pytest.approx(2e4)
    assert info["b/"]["v_eps"] == pytest.approx(1.5 * info["b/"]["v_min"])


def test_bad_status_warns_once_per_vehicle():
    """A hull at 2 km/s (beyond DIVERGED_SPEED): the kernel's status is 2 (diverged), and
    ``outputs`` warns once per vehicle, saying what to check."""
    spec = _empty_scene()
    add_vehicle(spec, "paper", prefix="a/")
    add_vehicle(spec, "paper", prefix="b/", pos=(0.0, 20.0))
    model = spec.compile()
    tracks = Tracks(model)
    data = mujoco.MjData(model)
    data.qvel[model.joint("a/slide_x").dofadr[0]] = 2000.0
    with pytest.warns(UserWarning, match=r"vehicle a/ at t = 0 s: the state or the track forces are not finite or "
                                         r"beyond physical ranges: the simulation diverged; check"):
        assert tracks.outputs(data, "a/")["status"] == 2
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        tracks.outputs(data, "a/")                       # once per vehicle
        assert tracks.outputs(data, "b/")["status"] == 0
