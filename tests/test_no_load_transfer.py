"""``cog_height = 0``: no load transfer (MODEL.md section 8, Eqs. 23-27), through the whole chain
(issue 25, item 6): the parameters accept it, the stability bound and the default v_eps do not
depend on it, the kernels and the reference model agree on it, and a scenario or a vehicle table
that sets it runs, its loads then independent of the accelerations."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from conftest import make_paper_vehicle
from kernels import kernel_loads, kernel_simulate
from trackforce.cli import main
from trackforce.physics import reference as ref
from trackforce.physics.params import Options, Terrain
from trackforce.physics.stability import default_slip_speed_eps, stability_speed
from trackforce.scenario.load import parse_scenario
from trackforce.scenario.runner import run_scenario

FLAT = make_paper_vehicle(cog_height=0.0)
TERRAIN = Terrain(0.9, 0.075, 0.02)


def test_the_parameters_take_zero_but_not_less():
    assert FLAT.cog_height == 0.0
    with pytest.raises(ValueError, match="cog_height must be >= 0"):
        make_paper_vehicle(cog_height=-0.1)


def test_stability_and_the_default_v_eps_do_not_depend_on_it():
    tall = make_paper_vehicle()
    for dt in (1e-3, 2e-3):
        assert stability_speed(FLAT, TERRAIN, dt) == stability_speed(tall, TERRAIN, dt)
        assert default_slip_speed_eps(FLAT, TERRAIN, dt) == default_slip_speed_eps(tall, TERRAIN, dt)


@settings(max_examples=40, deadline=None)
@given(ax=st.floats(-20, 20), ay=st.floats(-20, 20))
def test_loads_do_not_depend_on_the_acceleration(ax, ay):
    """With H = 0 neither the lateral (Eq. 23) nor the longitudinal (Eqs. 24-27) transfer acts:
    the loads at any acceleration are those at rest (the tensions still act, from F_j)."""
    rest, t0, lifts0 = kernel_loads(FLAT, 0.0, 0.0, (3000.0, -2000.0))
    got, t1, lifts1 = kernel_loads(FLAT, ax, ay, (3000.0, -2000.0))
    np.testing.assert_allclose(got, rest, rtol=1e-12, atol=1e-9)
    assert lifts0 == lifts1


def test_the_kernels_match_the_reference_model_with_it():
    options = Options(slip="material", slip_speed_eps=0.02, history=0.5)
    model = ref.Model.of(FLAT, TERRAIN, options, 2e-3)

    def speeds(t):
        return (4.0 + 2.0 * min(t, 0.1) * 10, 4.0 - 1.5 * min(t, 0.1) * 10)

    psi = 0.3
    hull = ref.Hull(0.0, 1.0, -2.0, psi, 4.0 * math.cos(psi), 4.0 * math.sin(psi), 0.0, (0.0, 0.0))
    a = ref.simulate(model, hull, speeds, 120)
    b = kernel_simulate(model, hull, speeds, 120)
    scale = 0.9 * FLAT.mass * FLAT.gravity / 10
    for (ha, ra), (hb, rb) in zip(a, b):
        np.testing.assert_allclose([ha.X, ha.Y, ha.psi, ha.omega], [hb.X, hb.Y, hb.psi, hb.omega], atol=1e-12)
        np.testing.assert_allclose(ra.P, rb["P"], rtol=1e-9, atol=1e-9 * scale)
    assert abs(a[-1][0].omega) > 0.1                         # it turned


def test_a_scenario_with_cog_height_zero_runs_with_loads_fixed_in_a_turn(tmp_path):
    """The ugv with H = 0 and no pretension: a steady turn's loads stay m g / (2 n) on every shoe."""
    scn = parse_scenario({"run": {"duration": 3.0}, "vehicle": {"model": "ugv", "cog_height": 0.0},
                          "input": {"time": [0.0, 0.5], "right": [0.0, 0.5], "left": [0.0, 0.3]}})
    cols = run_scenario(scn).columns
    share = 61.05 * 9.81 / 10
    for side in ("right", "left"):
        for i in range(1, 6):
            np.testing.assert_allclose(cols[f"load_{side}_{i}"], share, rtol=1e-9)
    assert abs(cols["ay"][-1]) > 0.05                         # though it accelerates sideways
    path = tmp_path / "flat.toml"
    path.write_text('[run]\nduration = 0.5\n[vehicle]\nmodel = "paper"\ncog_height = 0.0\n'
                    '[input]\ntime = [0.0]\nright = [1.0]\nleft = [0.5]\n', encoding="utf-8")
    assert main(["run", str(path), "-q"]) == 0
