"""Drivetrains at rest and near zero slip: the coupled stability bound of the default v_eps
(``physics.stability.stability_speed``), its refusals, and a parked torque drivetrain."""

import math
import subprocess
import sys
import warnings

import mujoco
import numpy as np
import pytest

from trackforce.mj import declare
from trackforce.mj.scene import add_vehicle
from trackforce.mj.tracks import Tracks
from trackforce.mj.vehicles import bare_scene_path as scene_path
from trackforce.physics.params import Terrain
from trackforce.physics.stability import shear_damping, stability_speed
from trackforce.scenario.runner import run_scenario
from trackforce.scenario.spec import InputProfile, ModelSpec, OutputSpec, Scenario, VehicleSpec

STOP = InputProfile(time=np.array([0.0, 1.0, 3.0, 3.5]), right=np.array([0.0, 3.0, 3.0, 0.0]),
                    left=np.array([0.0, 3.0, 3.0, 0.0]))   # 3 m/s, then stopped from t = 3.5 s


def _paper():
    decl = declare.read_vehicle(mujoco.MjModel.from_xml_path(str(scene_path("paper"))))
    return decl.vehicle, decl.terrain


def _stop(dt, eps=None, **vehicle):
    """Columns of a 3 m/s run stopped at 3.5 s, and the verdict of issue 14 on the stop: the
    track forces' peak-to-peak from 3 s after the stop over the next 3 s, as a fraction of
    mu m g / 2, and how far the hull moves meanwhile [m]."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")     # eps below v_min warns: that is the point here
        r = run_scenario(Scenario(duration=9.5, input=STOP, timestep=dt, model=ModelSpec(slip_speed_eps=eps),
                                  vehicle=VehicleSpec(drivetrain="servo", **vehicle),
                                  output=OutputSpec(rate=1.0 / dt)))   # every step: a cycle flips each step
    c = r.columns
    w = (c["t"] >= 6.5 - 1e-9) & (c["t"] <= 9.5 + 1e-9)
    ptp = max(np.ptp(c["force_right"][w]), np.ptp(c["force_left"][w]))
    return ptp / (0.5 * 0.9 * r.vehicle.mass * 9.81), math.hypot(np.ptp(c["x"][w]), np.ptp(c["y"][w])), r


def _iterate(m, c, dt, steps=4000):
    """|qdot| (initially about 2) after MuJoCo's explicit velocity update qdot <- qdot - dt M^-1 C qdot."""
    rng = np.random.default_rng(1)
    q = rng.standard_normal(len(m))
    a = np.linalg.solve(m, c)
    for _ in range(steps):
        q = q - dt * (a @ q)
    return np.linalg.norm(q)


@pytest.mark.parametrize("i_s, gain, dt", [(None, 0.0, 1e-3), (40.0, 0.0, 1e-3), (40.0, 2e4, 1e-3),
                                           (40.0, 2e4, 2e-3), (40.0, 3e4, 1e-3), (10.0, 1e4, 1e-3)])
def test_stability_speed_is_the_edge_of_the_linear_step(i_s, gain, dt):
    vehicle, terrain = _paper()
    vmin = stability_speed(vehicle, terrain, dt, i_s, gain)
    m, c1 = shear_damping(vehicle, terrain, i_s)
    k = np.zeros_like(m)
    if i_s is not None:
        k[3, 3] = k[4, 4] = gain / vehicle.sprocket_radius**2
    lam = np.max(np.real(np.linalg.eigvals(np.linalg.solve(m, k + c1 / vmin))))
    assert lam * dt == pytest.approx(2.0, rel=1e-9)
    assert _iterate(m, k + c1 / (0.98 * vmin), dt) > 1e3        # just below v_min: grows
    assert _iterate(m, k + c1 / (1.02 * vmin), dt) < 5.0        # just above: bounded (rolling: a null mode)


def test_stability_speed_reduces_to_model_md_for_the_kinematic_hull():
    vehicle, terrain = _paper()
    # MODEL.md section 6: (mu dt/2) max(g, sum P_c r_c^2 / Iz), plus the mode coupling that
    # the separate rates ignore, which only raises it.
    separate = 0.5 * 0.9 * 1e-3 * 9.81
    assert separate <= stability_speed(vehicle, terrain, 1e-3) < 1.3 * separate
    assert stability_speed(vehicle, terrain, 2e-3) == pytest.approx(2 * stability_speed(vehicle, terrain, 1e-3))
    assert stability_speed(vehicle, Terrain(friction=0.45), 1e-3) == pytest.approx(
        0.5 * stability_speed(vehicle, terrain, 1e-3))


def test_servo_alone_unstable_is_infinite_and_implicit_servo_is_not():
    vehicle, terrain = _paper()
    assert stability_speed(vehicle, terrain, 1e-3, 10.0, 2e4) == math.inf      # gain dt / I_s = 2
    assert stability_speed(vehicle, terrain, 1e-3, 10.0, 2e4, servo_implicit=True) < 0.2


def test_servo_stop_at_2ms_leaves_no_limit_cycle():
    # Issue 14 item 4: with the old default (0.137 m/s here) the track force flipped by tens of
    # kN every step after the stop and the hull crept.
    ptp, move, r = _stop(0.002)
    assert ptp < 0.01 and move < 1e-3
    assert r.info["v_eps"] == pytest.approx(1.5 * 0.1909, rel=1e-3)
    ptp, move, _ = _stop(0.002, eps=0.137)
    assert ptp > 0.5 and move > 1e-3


@pytest.mark.parametrize("vehicle", [dict(servo_gain=3e4), dict(mass=6000.0), dict(sprocket_inertia=20.0)],
                         ids=["gain3e4", "mass6000", "inertia20"])
def test_servo_stop_at_1ms_leaves_no_limit_cycle(vehicle):
    ptp, move, _ = _stop(0.001, **vehicle)
    assert ptp < 0.01 and move < 1e-3


def test_the_bound_is_tight_in_the_simulation():
    # Just below the derived v_min MuJoCo's run keeps a limit cycle after the stop; just above it
    # settles: the bound is the real system's, not a safe guess.
    vehicle, terrain = _paper()
    vmin = stability_speed(vehicle, terrain, 1e-3, 40.0, 3e4)
    assert _stop(0.001, eps=0.9 * vmin, servo_gain=3e4)[0] > 0.1
    assert _stop(0.001, eps=1.1 * vmin, servo_gain=3e4)[0] < 0.01


def _servo_model(dt, sprocket_inertia, servo_gain, integrator=None):
    spec = mujoco.MjSpec()
    spec.option.timestep = dt
    if integrator is not None:
        spec.option.integrator = integrator
    add_vehicle(spec, "paper", prefix="a/", drivetrain="servo", sprocket_inertia=sprocket_inertia,
                servo_gain=servo_gain)
    return spec.compile()


def test_unstable_servo_is_refused_naming_what_to_change():
    for dt, i_s, gain in ((1e-3, 10.0, 2e4), (1e-3, 10.0, 3e4), (5e-3, 40.0, 2e4)):
        with pytest.raises(ValueError, match=r"vehicle a/: the servo drivetrain is unstable .*smaller timestep, "
                                             r"a larger sprocket_inertia or a smaller servo_gain"):
            Tracks(_servo_model(dt, i_s, gain))
    # The same settings are stable when MuJoCo integrates the servo implicitly.
    tracks = Tracks(_servo_model(1e-3, 10.0, 2e4, mujoco.mjtIntegrator.mjINT_IMPLICITFAST))
    assert tracks.info["a/"]["drivetrain"] == "servo" and tracks.info["a/"]["servo_gain"] == pytest.approx(2e4)


def test_a_default_eps_beyond_the_limit_is_refused():
    spec = mujoco.MjSpec()
    spec.option.timestep = 0.1
    with pytest.raises(ValueError, match=r"vehicle a/: at time step 0.1 s the track forces need slip_speed_eps "
                                         r">= .* use a smaller timestep"):
        add_vehicle(spec, "paper", prefix="a/", history=1.0)
    add_vehicle(spec, "paper", prefix="a/", history=1.0, slip_speed_eps=1.0)   # the user's own v_eps is kept
    assert Tracks(spec.compile()).info["a/"]["v_eps"] == 1.0


def test_trackforce_run_refuses_an_unstable_servo(tmp_path):
    scn = tmp_path / "servo.toml"
    scn.write_text('[run]\nduration = 1.0\ntimestep = 0.001\n[vehicle]\ndrivetrain = "servo"\nsprocket_inertia = 10.0\n'
                   'servo_gain = 3.0e4\n[input]\ntime = [0.0, 1.0]\nright = [1.0, 1.0]\nleft = [1.0, 1.0]\n')
    p = subprocess.run([sys.executable, "-m", "trackforce.cli", "run", str(scn)], capture_output=True, text=True,
                       timeout=300)
    assert p.returncode == 2, p.stderr
    assert "servo_gain" in p.stderr and "Traceback" not in p.stderr


def test_parked_torque_drivetrain_stays_parked():
    # Issue 14 item 5: the sprocket bodies' centre of mass was 1.8 m off the axle; its gravity
    # torque turned the sprockets and the vehicle crept (17.8 mm in 60 s, 4.5 mm in 30 s).
    spec = mujoco.MjSpec()
    spec.option.timestep = 0.001
    add_vehicle(spec, "paper", prefix="a/", drivetrain="torque")
    model = spec.compile()
    for side in ("right", "left"):
        assert np.all(model.body_ipos[model.body(f"a/sprocket_{side}_body").id] == 0.0)
    data = mujoco.MjData(model)
    tracks = Tracks(model)
    spr = [model.joint(f"a/sprocket_{side}").qposadr[0] for side in ("right", "left")]
    data.ctrl[:] = 0.0
    mujoco.mj_step(model, data, nstep=30000)
    out = tracks.outputs(data, "a/")
    assert math.hypot(out["x"], out["y"]) < 1e-3
    assert np.all(np.abs(data.qpos[spr]) * 0.25 < 1e-4)      # the tracks moved by less than 0.1 mm
