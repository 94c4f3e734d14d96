"""Edits of a compiled model (trackforce.mj.plugin: params, watch, report, the callbacks' checks).

The contract (README, "Changing the model after compiling"): an edit the vehicle's parameters
depend on is honoured once they are packed again (a new MjData, ``refresh``, ``pack``) and
refused until then: no force, one line in MuJoCo's own log, and the same status from every
reader (``status``, ``status_code``, the sensor's last value, the row's ``status`` column,
``Tracks.outputs``). Never the old forces under OK.
"""

import math
import warnings

import mujoco
import numpy as np
import pytest

import trackforce
from trackforce.mj import mujoco_warnings
from trackforce.mj.debug import Driver
from trackforce.mj.plugin import Status, output_columns, refresh, register, status, status_code
from trackforce.mj.plugin.layout import PAR_WATCH_ADR
from trackforce.mj.plugin.state import parameters

HISTORY = 1.0     # [s] a short horizon keeps plugin_state small
DRIVE = (3.0, 4.0)   # track speeds [m/s], right and left: a gentle right turn


@pytest.fixture(scope="module", autouse=True)
def registered():
    assert register()


def _spec(mu=0.9, dt=0.001, gravity=(0.0, 0.0, -9.81), plugin=True):
    spec = mujoco.MjSpec()
    spec.option.timestep = dt
    spec.option.gravity = list(gravity)
    spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 0.05])
    trackforce.add_vehicle(spec, "paper", prefix="a/", history=HISTORY, terrain=trackforce.Terrain(friction=mu),
                           plugin=plugin)
    return spec


def _drive(model, data, steps=400):
    data.ctrl[:] = DRIVE
    mujoco.mj_step(model, data, nstep=steps)
    return data.qpos.copy()


def _readers(model, data, tracks):
    """The status as each reader gives it: status_code, the word of status(), the sensor's last
    value, the row's status column, Tracks.outputs' status column."""
    sensor = model.sensor("a/tf_outputs")
    end = int(sensor.adr[0] + sensor.dim[0])
    row_status = int(sensor.adr[0]) + tracks.columns("a/").index("status")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        outputs = tracks.outputs(data, "a/")["status"]
    word = status(model, data, "a/").split(": ")[1]
    return {"code": status_code(model, data, "a/"), "word": Status._fields.index(word),
            "sensor": data.sensordata[end - 1], "row": data.sensordata[row_status], "outputs": outputs}


def _refused(model, data, tracks, word):
    """Every reader says ``word``; the force body's row is zero; the log said it once."""
    force = model.body("a/tf_force").id
    with mujoco_warnings.recording() as seen:
        _drive(model, data, 50)
    assert set(_readers(model, data, tracks).values()) == {getattr(Status, word)}
    assert not data.xfrc_applied[force].any()
    assert len(seen) == 1 and seen[0].startswith("trackforce: a/tf_plugin: ")
    with mujoco_warnings.recording() as again:
        _drive(model, data, 50)
    assert again == []                          # once per model


def test_terrain_edit_is_refused_then_honoured_by_a_new_mjdata_and_by_refresh():
    low = _spec(mu=0.3).compile()
    want = _drive(low, mujoco.MjData(low))
    model = _spec(mu=0.9).compile()
    data = mujoco.MjData(model)
    tracks = trackforce.Tracks(model)
    high = _drive(model, data)
    model.numeric("a/tf_terrain").data[0] = 0.3
    _refused(model, data, tracks, "STALE")
    assert "numeric a/tf_terrain[0]: 0.9 -> 0.3" in status(model, data, "a/")
    np.testing.assert_array_equal(_drive(model, mujoco.MjData(model)), want)   # the new MjData packs it
    assert model.numeric("a/tf_terrain").data.tolist() == low.numeric("a/tf_terrain").data.tolist()
    assert abs(want[0] - high[0]) > 0.05
    model.numeric("a/tf_terrain").data[0] = 0.9
    with mujoco_warnings.recording():
        _drive(model, data, 1)
    refresh(model)
    assert _drive(model, mujoco.MjData(model)).tolist() == high.tolist()
    _drive(model, data, 1)
    assert set(_readers(model, data, tracks).values()) == {Status.OK}


def test_an_invalid_edit_raises_in_refresh_and_is_refused_everywhere():
    model = _spec().compile()
    data = mujoco.MjData(model)
    tracks = trackforce.Tracks(model)
    _drive(model, data)
    model.numeric("a/tf_terrain").data[0] = math.nan
    with pytest.raises(ValueError, match=r"numeric a/tf_terrain = \[nan, 0.075, 0\] must be finite"):
        refresh(model)
    _refused(model, data, tracks, "INVALID")
    assert "tf_terrain = [nan, 0.075, 0]" in status(model, data, "a/")
    fresh = mujoco.MjData(model)                # a new MjData cannot pack it either
    with mujoco_warnings.recording():
        _drive(model, fresh, 10)
    assert status_code(model, fresh, "a/") == Status.INVALID and not fresh.qpos.any()
    model.numeric("a/tf_terrain").data[0] = -0.5
    with pytest.raises(ValueError, match=r"tf_terrain = \[-0.5, 0.075, 0\].*friction"):
        refresh(model)
    model.numeric("a/tf_terrain").data[0] = 0.9
    refresh(model)
    _drive(model, data)
    assert status(model, data, "a/") == "a/tf_plugin: OK"


@pytest.mark.parametrize("dt", [0.002, 0.0005])
def test_a_timestep_edit_is_refused_until_refreshed_then_matches_a_model_compiled_so(dt):
    model = _spec().compile()
    data = mujoco.MjData(model)
    tracks = trackforce.Tracks(model)
    _drive(model, data)
    model.opt.timestep = dt
    _refused(model, data, tracks, "STALE")
    assert f"opt.timestep: 0.001 -> {dt:g}" in status(model, data, "a/")
    refresh(model)
    compiled = _spec(dt=dt).compile()
    np.testing.assert_array_equal(_drive(model, mujoco.MjData(model)), _drive(compiled, mujoco.MjData(compiled)))
    _drive(model, data)                          # the old MjData goes on, its history restarted
    assert status(model, data, "a/") == "a/tf_plugin: OK" and np.isfinite(data.qpos).all()


@pytest.mark.parametrize("gravity", [(0.0, 0.0, 9.81), (0.0, 0.0, 0.0), (1.0, 0.0, -9.76)])
def test_gravity_that_does_not_point_down_is_refused(gravity):
    model = _spec().compile()
    data = mujoco.MjData(model)
    tracks = trackforce.Tracks(model)
    _drive(model, data)
    model.opt.gravity[:] = gravity
    _refused(model, data, tracks, "STALE")
    with pytest.raises(ValueError, match=r"opt.gravity = .* does not point down"):
        refresh(model)
    _refused(model, data, tracks, "GRAVITY")
    assert "a planar hull can neither leave the ground nor feel a slope" in status(model, data, "a/")
    with pytest.raises(ValueError, match="does not point down"):
        _spec(gravity=gravity)                  # add_vehicle refuses such a scene at once


def test_a_weaker_gravity_is_honoured():
    model = _spec().compile()
    model.opt.gravity[:] = (0.0, 0.0, -3.71)
    refresh(model)
    compiled = _spec(gravity=(0.0, 0.0, -3.71)).compile()
    np.testing.assert_array_equal(_drive(model, mujoco.MjData(model)), _drive(compiled, mujoco.MjData(compiled)))


@pytest.mark.parametrize("edit, what, moves", [
    (lambda m: m.body_mass.__setitem__(m.body("a/hull").id, 6600.0), "body_mass[a/hull]: 13200 -> 6600", True),
    (lambda m: m.body_inertia.__setitem__((m.body("a/hull").id, 2), 3e4), "body_inertia[a/hull][2]: 22325 -> 30000", True),
    (lambda m: m.site_size.__setitem__((m.site("a/shoe_right_1").id, 0), 0.3), "site_size[a/shoe_right_1][0]", True),
    (lambda m: m.numeric("a/tf_cog_height").data.__setitem__(0, 1.5), "numeric a/tf_cog_height[0]: 1.028 -> 1.5", True),
    (lambda m: m.numeric("a/tf_pretension").data.__setitem__(0, 1000.0), "numeric a/tf_pretension[0]", True),
    # kinematic tracks: the integrator changes nothing of the planar hull's path, but v_eps may depend on it
    (lambda m: setattr(m.opt, "integrator", mujoco.mjtIntegrator.mjINT_IMPLICITFAST), "opt.integrator: 0 -> 3", False),
])
def test_mass_inertia_and_geometry_edits_are_refused_then_honoured(edit, what, moves):
    model = _spec().compile()
    data = mujoco.MjData(model)
    tracks = trackforce.Tracks(model)
    before = _drive(model, mujoco.MjData(model))
    _drive(model, data)
    edit(model)
    _refused(model, data, tracks, "STALE")
    assert what in status(model, data, "a/")
    after = _drive(model, mujoco.MjData(model))   # packed for the edited model (no mj_setConst needed)
    assert np.all(np.isfinite(after)) and (after != before).any() == moves


def test_the_debug_path_follows_a_timestep_edit_as_the_plugin_does():
    """The debug path packs an edited model at once; its history restarts with the new layout
    as the plugin's does after refresh, so both go on bit for bit."""
    model, debug = _spec().compile(), _spec(plugin=False).compile()
    data, ddata = mujoco.MjData(model), mujoco.MjData(debug)
    driver = Driver(debug)
    ddata.ctrl[:] = DRIVE
    _drive(model, data)
    driver.step(ddata, 400)
    np.testing.assert_array_equal(ddata.qpos, data.qpos)
    model.opt.timestep = debug.opt.timestep = 0.002
    refresh(model)
    _drive(model, data, 300)
    driver.step(ddata, 300)
    np.testing.assert_array_equal(ddata.qpos, data.qpos)


def test_the_debug_path_applies_no_force_for_a_vehicle_that_cannot_be_packed():
    debug = _spec(plugin=False).compile()
    data = mujoco.MjData(debug)
    driver = Driver(debug)
    data.ctrl[:] = DRIVE
    driver.step(data, 100)
    force = debug.body("a/tf_force").id
    assert data.xfrc_applied[force].any()
    debug.numeric("a/tf_terrain").data[0] = math.nan
    with pytest.raises(ValueError, match="must be finite"):
        driver.step(data)
    driver.step(data, 10)                         # the caller went on: the block is a refusal
    assert status_code(debug, data, "a/") == Status.INVALID
    assert not data.xfrc_applied[force].any() and np.isfinite(data.qpos).all()


def _nose_turned(m):
    """The right front nose turned to 45 deg down (a unit quaternion about y)."""
    m.geom_quat[m.geom("a/nose_right_front").id] = (math.cos(math.pi / 8), 0.0, math.sin(math.pi / 8), 0.0)


def _wheels_heavier(m):
    """Every road wheel 300 kg (the 3-D hull's wheels must stay alike)."""
    for i in range(m.nbody):
        if m.body(i).name.startswith("a/wheel_"):
            m.body_mass[i] = 300.0


@pytest.mark.parametrize("edit, what, moves", [
    (_nose_turned, "geom_quat[a/nose_right_front]", False),     # on flat ground no nose touches
    (_wheels_heavier, "body_mass[a/wheel_right_1]", True),
    (lambda m: m.numeric("a/tf_terrain").data.__setitem__(0, 0.3), "numeric a/tf_terrain[0]: 0.9 -> 0.3", True),
])
def test_a_3d_hull_edit_is_refused_then_honoured(edit, what, moves):
    spec = mujoco.MjSpec()
    spec.option.timestep = 0.001
    spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 0.05])
    trackforce.add_vehicle(spec, "paper", prefix="a/", history=HISTORY, body="3d")
    model = spec.compile()
    data = mujoco.MjData(model)
    tracks = trackforce.Tracks(model)
    before = _drive(model, mujoco.MjData(model))

    def kernel_parameters():                      # the packed block without its watch list
        block = parameters(model, "a/")
        return block[:int(block[PAR_WATCH_ADR])].copy()

    packed = kernel_parameters()
    _drive(model, data)
    edit(model)
    _refused(model, data, tracks, "STALE")
    assert what in status(model, data, "a/")
    refresh(model)
    assert (kernel_parameters() != packed).any()  # packed from the edited model
    _drive(model, data, 10)
    assert status_code(model, data, "a/") == Status.OK
    after = _drive(model, mujoco.MjData(model))
    assert np.all(np.isfinite(after)) and (after != before).any() == moves


def test_a_mass_edit_then_mj_setconst_equals_a_model_compiled_with_that_mass():
    model = _spec().compile()
    hull = model.body("a/hull").id
    model.body_mass[hull] = 10000.0
    mujoco.mj_setConst(model, mujoco.MjData(model))
    spec = _spec()
    spec.body("a/hull").mass = 10000.0
    compiled = spec.compile()
    np.testing.assert_array_equal(_drive(model, mujoco.MjData(model)), _drive(compiled, mujoco.MjData(compiled)))


@pytest.mark.parametrize("drivetrain, flags, why", [
    ("kinematic", mujoco.mjtDisableBit.mjDSBL_ACTUATION, "actuation is disabled"),
    ("servo", mujoco.mjtDisableBit.mjDSBL_SPRING | mujoco.mjtDisableBit.mjDSBL_DAMPER, "spring and damper are disabled")])
@pytest.mark.filterwarnings("ignore:trackforce. vehicle a/. at time step")
def test_flags_that_skip_the_force_stage_mid_run_stop_the_force(drivetrain, flags, why):
    spec = mujoco.MjSpec()
    spec.option.timestep = 0.001
    trackforce.add_vehicle(spec, "paper", prefix="a/", history=HISTORY, drivetrain=drivetrain)
    model = spec.compile()
    data = mujoco.MjData(model)
    tracks = trackforce.Tracks(model)
    _drive(model, data)
    assert data.xfrc_applied.any()
    model.opt.disableflags |= flags
    _refused(model, data, tracks, "SKIPPED")
    assert why in status(model, data, "a/")


def test_a_model_without_tf_par_values_gets_no_force_and_says_so():
    model = _spec().compile()
    data = mujoco.MjData(model)
    tracks = trackforce.Tracks(model)
    _drive(model, data)
    k = model.numeric("a/tf_par")
    model.numeric_data[k.adr[0]:k.adr[0] + k.size[0]] = 0.0     # e.g. a tool that zeroes numerics
    with mujoco_warnings.recording() as seen:
        _drive(model, data, 50)
    assert status_code(model, data, "a/") == Status.UNPACKED and not data.xfrc_applied.any()
    assert len(seen) == 1 and "no parameters" in seen[0]
    sensor = model.sensor("a/tf_outputs")
    assert data.sensordata[sensor.adr[0] + sensor.dim[0] - 1] == Status.UNPACKED
    with pytest.raises(ValueError, match="keeps no output row"):    # nothing to read: said, not zeros
        tracks.outputs(data, "a/")


def test_status_is_one_word_when_ok_and_the_sensor_row_is_nan_when_refused():
    model = _spec().compile()
    data = mujoco.MjData(model)
    assert status(model, data, "a/") == "a/tf_plugin: PENDING: not evaluated since the MjData was made or reset (step it)"
    _drive(model, data)
    assert status(model, data, "a/") == "a/tf_plugin: OK"
    model.opt.timestep = 0.002
    with mujoco_warnings.recording():
        _drive(model, data, 1)
    sensor = model.sensor("a/tf_outputs")
    row = data.sensordata[sensor.adr[0]:sensor.adr[0] + sensor.dim[0]]
    columns = output_columns(model, "a/")
    assert row[columns.index("t")] == data.time - 0.002 and np.isnan(row[columns.index("force_right")])
    assert row[columns.index("status")] == row[-1] == Status.STALE
