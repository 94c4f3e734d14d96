"""Physics through the full run path (scenario -> MuJoCo -> columns): mirror symmetry, time-step
convergence, and Table 1 at t = 0. Runs are short (<= 3 s at 1 ms)."""

from __future__ import annotations

import numpy as np
import pytest

from trackforce.scenario.runner import run_scenario
from trackforce.scenario.spec import InitialState, InputProfile, ModelSpec, Scenario, TrackOverrides, VehicleSpec
from paper_table1 import TABLE1_LOADS


RIGHT_X = (1.355, 0.688, 0.022, -0.645, -1.313)
N = 5


def run(time, right, left, *, dt=1e-3, duration=3.0, slip="paper", symmetric=False, vx=0.0):
    vehicle = VehicleSpec(left=TrackOverrides(wheel_x=RIGHT_X)) if symmetric else VehicleSpec()
    scn = Scenario(duration=duration, timestep=dt,
                   input=InputProfile(time=np.array(time, float), right=np.array(right, float),
                                      left=np.array(left, float)),
                   vehicle=vehicle, model=ModelSpec(slip=slip, slip_speed_eps=0.01), initial=InitialState(vx=vx))
    return run_scenario(scn)


# A step steer to the left, then a reversal of the steer (m/s).
T_PROFILE = [0.0, 0.5, 0.7, 1.5, 1.7, 3.0]
R_PROFILE = [5.0, 5.0, 6.5, 6.5, 3.0, 3.0]
L_PROFILE = [5.0, 5.0, 3.5, 3.5, 6.0, 6.0]


@pytest.mark.parametrize("slip", ["paper", "material"])
def test_mirrored_inputs_mirror_the_path(slip):
    a = run(T_PROFILE, R_PROFILE, L_PROFILE, slip=slip, symmetric=True, vx=5.0)
    b = run(T_PROFILE, L_PROFILE, R_PROFILE, slip=slip, symmetric=True, vx=5.0)
    assert a.vehicle.left.wheel_x == a.vehicle.right.wheel_x == RIGHT_X
    assert a.vehicle.left.approach_deg == a.vehicle.right.approach_deg
    assert a.vehicle.left.departure_deg == a.vehicle.right.departure_deg
    ca, cb = a.columns, b.columns
    assert abs(ca["yaw"][-1]) > 0.1 and np.max(np.abs(ca["y"])) > 0.5   # it really turned
    for name in ("y", "yaw", "vy", "omega"):
        np.testing.assert_allclose(ca[name], -cb[name], rtol=0, atol=1e-9, err_msg=name)
    for name in ("x", "vx"):
        np.testing.assert_allclose(ca[name], cb[name], rtol=0, atol=1e-9, err_msg=name)
    for i in range(1, N + 1):
        np.testing.assert_allclose(ca[f"load_right_{i}"], cb[f"load_left_{i}"], rtol=1e-9, atol=1e-6)
        np.testing.assert_allclose(ca[f"qx_right_{i}"], cb[f"qx_left_{i}"], rtol=1e-9, atol=1e-6)
        np.testing.assert_allclose(ca[f"qy_right_{i}"], -cb[f"qy_left_{i}"], rtol=1e-9, atol=1e-6)


@pytest.mark.parametrize("slip", ["paper", "material"])
def test_halving_the_time_step_barely_moves_a_step_steer(slip):
    t, r, l = [0.0, 0.5, 0.5, 3.0], [5.0, 5.0, 6.5, 6.5], [5.0, 5.0, 3.5, 3.5]
    c1 = run(t, r, l, dt=1e-3, slip=slip, vx=5.0).columns
    c2 = run(t, r, l, dt=5e-4, slip=slip, vx=5.0).columns
    assert c1["t"][-1] == pytest.approx(3.0) and c2["t"][-1] == pytest.approx(3.0)
    path = np.sum(np.hypot(np.diff(c1["x"]), np.diff(c1["y"])))
    assert path > 10.0
    moved = np.hypot(c1["x"][-1] - c2["x"][-1], c1["y"][-1] - c2["y"][-1])
    assert moved < 0.005 * path, (moved, path)
    assert abs(c1["yaw"][-1] - c2["yaw"][-1]) < 0.005 * abs(c1["yaw"][-1])
    # (measured: about 0.04 % of the path for both models)


@pytest.mark.parametrize("vx", [0.0, 20.0 / 3.6])
def test_loads_at_t0_are_table1(vx):
    """The first step uses a = F = 0 whatever the initial state (MODEL.md section 8, Decision 1)."""
    res = run([0.0, 1.0], [vx, vx], [vx, vx], duration=0.01, vx=vx)
    c = res.columns
    for side in ("right", "left"):
        got = [c[f"load_{side}_{i}"][0] for i in range(1, N + 1)]
        np.testing.assert_allclose(got, TABLE1_LOADS, rtol=0, atol=0.05 + 1e-9)
        assert c[f"liftoff_{side}"][0] == 0
    for name in ("tension_front_right", "tension_rear_right", "tension_front_left", "tension_rear_left"):
        assert c[name][0] == 7770.0
    assert sum(c[f"load_right_{i}"][0] + c[f"load_left_{i}"][0] for i in range(1, N + 1)) == \
        pytest.approx(13200 * 9.81, rel=1e-12)


def test_matching_track_speeds_from_the_start_do_not_slip():
    """Decision 3: a vehicle that starts at 20 km/h with matching track speeds has no slip."""
    v = 20.0 / 3.6
    c = run([0.0, 1.0], [v, v], [v, v], duration=1.0, vx=v).columns
    np.testing.assert_allclose(c["vx"], v, rtol=0, atol=1e-12)
    np.testing.assert_allclose(c["x"], v * c["t"], rtol=0, atol=1e-9)
    np.testing.assert_allclose(c["y"], 0.0, atol=1e-12)
    for i in range(1, N + 1):
        np.testing.assert_allclose(c[f"qx_right_{i}"], 0.0, atol=1e-9)
        np.testing.assert_allclose(c[f"slip_left_{i}"], 0.0, atol=1e-12)
