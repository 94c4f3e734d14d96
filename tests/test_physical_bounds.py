"""Physical bounds that hold whatever the inputs: through the whole run path (scenario -> MuJoCo ->
columns), on the defects the adversarial review of issue 14 found.

- Coulomb: a locked-track stop decelerates at no more than (mu + f_r) g and the loads sum to m g
  with wheels lifted (MODEL.md section 8, Decision 2; with the clamp alone the Table 1 vehicle
  stopped from 10 m/s in 4.83 m on mu = 0.9, at 1.19 mu g).
- A run that rolls over, diverges or makes MuJoCo warn stops with ``DivergedError`` (exit 3)
  naming the time, the quantity and the likely cause.
- Property tests over random valid vehicles, terrains, drivetrains and time steps: sum P = m g,
  |a| <= (mu + f_r) g, |Q_ij| <= mu P_ij, a parked vehicle stays parked, no limit cycle after a
  stop.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from trackforce.scenario.runner import DivergedError, run_scenario
from trackforce.scenario.spec import (InitialState, InputProfile, OutputSpec, Scenario, ScenarioError, TerrainSpec,
                                      VehicleSpec)

G = 9.81
N = 5


def scenario(time, right, left, duration, *, dt=1e-3, vx=0.0, friction=0.9, resistance=0.0, **vehicle):
    return Scenario(duration=duration, timestep=dt,
                    input=InputProfile(time=np.array(time, float), right=np.array(right, float),
                                       left=np.array(left, float), unit="N m" if vehicle.get("drivetrain") == "torque"
                                       else "m/s"),
                    vehicle=VehicleSpec(**vehicle), terrain=TerrainSpec(friction=friction, motion_resistance=resistance),
                    initial=InitialState(vx=vx), output=OutputSpec(rate=1.0 / dt))


def loads(c):
    return np.stack([c[f"load_{s}_{i}"] for s in ("right", "left") for i in range(1, N + 1)], axis=1)


def check_bounds(c, mass, friction, resistance=0.0):
    """sum P = m g, every load >= 0, |Q_ij| <= mu P_ij and |(ax, ay)| <= (mu + f_r) g, every row."""
    p = loads(c)
    assert np.all(p >= 0.0)
    np.testing.assert_allclose(p.sum(axis=1), mass * G, rtol=1e-12)
    q = np.stack([np.hypot(c[f"qx_{s}_{i}"], c[f"qy_{s}_{i}"]) for s in ("right", "left") for i in range(1, N + 1)],
                 axis=1)
    assert np.all(q <= friction * p * (1 + 1e-12) + 1e-9)
    assert np.all(np.hypot(c["ax"], c["ay"]) <= (friction + resistance) * G * (1 + 1e-12))


@pytest.mark.parametrize("friction", [0.9, 1.2])
def test_locked_track_stop_obeys_coulomb(friction):
    """Both tracks locked at 10 m/s: no friction stops a vehicle in less than v^2/(2 mu g) (less
    the v dt/2 of the semi-implicit Euler step); loads sum to m g while the rear wheels lift."""
    v0, dt = 10.0, 1e-3
    c = run_scenario(scenario([0.0, 1.0], [0.0, 0.0], [0.0, 0.0], 2.5, vx=v0, friction=friction)).columns
    assert c["liftoff_right"].max() >= 1 and c["liftoff_left"].max() >= 1     # wheels do lift
    check_bounds(c, 13200.0, friction)
    stop = int(np.argmax(c["vx"] <= 1e-9))
    assert stop > 0
    assert c["x"][stop] >= v0 ** 2 / (2 * friction * G) - 0.5 * v0 * dt - 1e-6
    assert c["ax"].min() >= -friction * G * (1 + 1e-12)


def test_rollover_stops_the_run():
    """A high CoG in a sharp turn: the inner track unloads; after 0.1 s the run stops (exit 3)."""
    scn = scenario([0.0, 0.5, 1.0], [10.0, 10.0, 14.0], [10.0, 10.0, 6.0], 5.0, vx=10.0, cog_height=2.0)
    with pytest.raises(DivergedError, match=r"(?s)t = 1\.\d+ s.*rolling over: the left track.*0\.1 s"):
        run_scenario(scn)


def _unloading(steps_unloaded, steps_after, repeat_each=1):
    """``step.evaluate`` of the Table 1 hull pushed sideways at 15 m/s^2 (> g B / 2H = 10.7:
    the left track unloads) for ``steps_unloaded`` steps, then at a constant speed; each instant
    evaluated ``repeat_each`` times (as mj_forward does). Returns (G_UNLOADED, G_STATUS) per step."""
    from conftest import make_paper_vehicle
    from trackforce.physics import layout, step
    from trackforce.physics.history import new_state
    from trackforce.physics import Options, Terrain, pack

    dt = 1e-3
    par = pack(make_paper_vehicle(), Terrain(), Options(slip_speed_eps=0.01), dt)
    st, dq = new_state(par)
    diag = np.zeros(layout.diag_size(par))
    out = []
    for n in range(steps_unloaded + steps_after + 1):
        vy = 15.0 * dt * min(n, steps_unloaded)
        for _ in range(repeat_each):
            step.evaluate(par, st, dq, diag, n * dt, 0.0, 0.0, 0.0, 5.0, vy, 0.0, 5.0, 5.0)
        out.append((diag[layout.G_UNLOADED], diag[layout.G_STATUS], diag[layout.G_LIFT2]))
    return np.array(out)


def test_rollover_timer_counts_simulated_time():
    """The loads of step n use the velocity change from step n-1 to n, so the left track is
    unloaded from step 1 on; the status turns to rolling over once that has lasted 0.1 s (100 steps), however
    often each instant is evaluated, and an episode of 50 steps leaves no trace but the counts."""
    from trackforce.physics import step

    long = _unloading(150, 0, repeat_each=3)
    first = int(np.argmax(long[:, 2] == N))
    assert first == 1
    np.testing.assert_allclose(long[first:, 0], 1e-3 * np.arange(1, len(long) - first + 1), rtol=1e-9)
    roll = np.flatnonzero(long[:, 1] == step.STATUS_ROLLOVER)
    assert roll[0] == first + 99 and np.all(long[roll[0]:, 1] == step.STATUS_ROLLOVER)
    short = _unloading(50, 50)
    assert short[:, 2].max() == N and np.all(short[:, 1] == step.STATUS_OK)
    assert short[-1, 0] == 0.0


def test_divergence_stops_the_run():
    with pytest.raises(DivergedError, match=r"(?s)t = 0 s.*hull speed is 1e\+04 m/s.*likely cause"):
        run_scenario(scenario([0.0, 1.0], [0.0, 0.0], [0.0, 0.0], 1.0, vx=1e4))


def test_nan_input_stops_the_run():
    nan = float("nan")
    with pytest.raises(DivergedError, match=r"(?s)t = 0\.5 s.*track speeds are NaN"):
        run_scenario(scenario([0.0, 0.5, 0.5, 1.0], [1.0, 1.0, nan, 1.0], [1.0] * 4, 1.0))


def test_mujoco_warning_stops_the_run(tmp_path, monkeypatch, capfd):
    """MuJoCo's own checks (here a NaN ctrl of a servo) stop the run at once, with its message;
    MuJoCo prints nothing and leaves no MUJOCO_LOG.TXT in the working folder."""
    monkeypatch.chdir(tmp_path)
    nan = float("nan")
    with pytest.raises(DivergedError, match=r"(?s)t = 0\.501 s.*MuJoCo warned: Nan, Inf or huge value in CTRL"):
        run_scenario(scenario([0.0, 0.5, 0.5, 1.0], [1.0, 1.0, nan, 1.0], [1.0] * 4, 1.0, drivetrain="servo"))
    assert list(tmp_path.iterdir()) == []
    assert "WARNING" not in capfd.readouterr().out


# ------------------------------------------------------------------------------------------
# Property tests over random valid vehicles, terrains, drivetrains and time steps
# ------------------------------------------------------------------------------------------
vehicles = st.fixed_dictionaries({
    "mass": st.floats(3000.0, 40000.0),
    "yaw_inertia_per_mass": st.floats(0.8, 2.5),     # Iz / m [m^2]: the paper's is 1.69
    "cog_height": st.floats(0.5, 1.0),               # with mu <= 1 and B = 2.24 m: no rollover
    "pretension": st.floats(0.0, 20000.0),
})
terrains = st.fixed_dictionaries({"friction": st.floats(0.3, 1.0), "resistance": st.floats(0.0, 0.1)})
PROPERTY = settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def vehicle_keys(v, drivetrain="kinematic"):
    return dict(mass=v["mass"], yaw_inertia=v["mass"] * v["yaw_inertia_per_mass"], cog_height=v["cog_height"],
                pretension=v["pretension"], drivetrain=drivetrain)


def run_or_refused(scn):
    """The run's columns, or None when the settings are refused as unstable (exit 2)."""
    try:
        return run_scenario(scn).columns
    except ScenarioError:
        return None


@PROPERTY
@given(v=vehicles, t=terrains, dt=st.sampled_from([5e-4, 1e-3, 2e-3]), v0=st.floats(2.0, 15.0),
       dv=st.floats(-3.0, 3.0), brake=st.floats(0.0, 1.0))
def test_bounds_hold_in_any_manoeuvre(v, t, dt, v0, dv, brake):
    """A run-up, a steer of +-dv, then the tracks slowed to brake * v0 (0: locked): every row."""
    scn = scenario([0.0, 0.5, 1.0, 1.5, 1.7], [v0, v0, v0 + dv, v0 + dv, brake * v0],
                   [v0, v0, v0 - dv, v0 - dv, brake * v0], 2.5, dt=dt, vx=v0, friction=t["friction"],
                   resistance=t["resistance"], **vehicle_keys(v))
    check_bounds(run_scenario(scn).columns, v["mass"], t["friction"], t["resistance"])


@PROPERTY
@given(v=vehicles, t=terrains, dt=st.sampled_from([5e-4, 1e-3, 2e-3, 5e-3]),
       drivetrain=st.sampled_from(["kinematic", "servo", "torque"]))
def test_a_parked_vehicle_stays_parked(v, t, dt, drivetrain):
    """At rest with zero command (track speed or torque) for 30 s: it moves less than 1 mm."""
    c = run_or_refused(scenario([0.0, 1.0], [0.0, 0.0], [0.0, 0.0], 30.0, dt=dt, friction=t["friction"],
                                resistance=t["resistance"], **vehicle_keys(v, drivetrain)))
    assume(c is not None)
    moved = np.hypot(c["x"] - c["x"][0], c["y"] - c["y"][0])
    assert moved.max() < 1e-3
    assert np.abs(c["yaw"] - c["yaw"][0]).max() < 1e-3 / 1.12


@PROPERTY
@given(v=vehicles, t=terrains, dt=st.sampled_from([5e-4, 1e-3, 2e-3]), drivetrain=st.sampled_from(["kinematic", "servo"]),
       v0=st.floats(1.0, 6.0))
def test_no_limit_cycle_after_a_stop(v, t, dt, drivetrain, v0):
    """Drive at v0, command 0 at t = 2 s: from 3 s after the stop, the track forces' peak-to-peak
    over 3 s stays below 1 % of mu m g / 2 and the hull is still."""
    c = run_or_refused(scenario([0.0, 2.0, 2.0], [v0, v0, 0.0], [v0, v0, 0.0], 8.0, dt=dt, vx=v0,
                                friction=t["friction"], resistance=t["resistance"], **vehicle_keys(v, drivetrain)))
    assume(c is not None)
    late = c["t"] >= 5.0
    for side in ("right", "left"):
        f = c[f"force_{side}"][late]
        assert f.max() - f.min() < 0.01 * t["friction"] * v["mass"] * G / 2
    assert np.abs(c["vx"][late]).max() < 1e-3
