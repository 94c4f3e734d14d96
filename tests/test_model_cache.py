"""Runs of scenarios that share a vehicle layout reuse its compiled model (``scenario.build``):
each run must equal the same scenario run from a fresh compile, whatever ran before it."""

import dataclasses

import numpy as np
import pytest

from trackforce.scenario import build
from trackforce.scenario.runner import run_scenario
from trackforce.scenario.spec import InitialState, InputProfile, Scenario, ScenarioError, TerrainSpec, VehicleSpec

STEER = InputProfile(time=np.array([0.0, 0.5, 1.0, 1.2, 2.0]), right=np.array([0.0, 3.0, 3.0, 2.0, 2.0]),
                     left=np.array([0.0, 3.0, 3.0, 4.0, 4.0]))
BASE = Scenario(duration=2.0, input=STEER)


def fresh(scn):
    build.clear_model_cache()
    return run_scenario(scn).columns


@pytest.mark.parametrize("change", [
    dict(terrain=TerrainSpec(friction=0.4, shear_modulus=0.05)),
    dict(terrain=TerrainSpec(motion_resistance=0.06), initial=InitialState(vx=1.0)),
    dict(vehicle=VehicleSpec(mass=15000.0)),
    dict(vehicle=VehicleSpec(drivetrain="servo")),
])
def test_a_run_after_another_equals_a_fresh_one(change):
    other = dataclasses.replace(BASE, **change)
    want = fresh(other)
    run_scenario(BASE)                               # the layout compiled with other values
    got = run_scenario(other).columns
    for k in ("x", "y", "yaw", "vx", "force_left", "load_right_1"):
        np.testing.assert_array_equal(got[k], want[k], err_msg=k)
    assert abs(want["yaw"][-1] - fresh(BASE)["yaw"][-1]) > 1e-6      # the change mattered


def test_a_terrain_no_time_step_can_serve_is_still_refused_after_a_good_run():
    run_scenario(BASE)
    bad = dataclasses.replace(BASE, timestep=0.02, terrain=TerrainSpec(friction=5.0))
    with pytest.raises(ScenarioError, match="slip_speed_eps"):
        run_scenario(bad)
