"""The default v_eps per vehicle and time step (issue 25, item 7; MODEL.md section 6 and its notes):
max(the vehicle's floor, 1.5 v_min); the paper vehicle's is unchanged; a v_eps below v_min has
one note (one prefix) that says at which time step it is safe."""

from __future__ import annotations

import math

import mujoco
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from conftest import make_paper_vehicle
from trackforce.cli import main
from trackforce.mj import declare
from trackforce.mj.vehicles import scene_path
from trackforce.physics.params import Terrain
from trackforce.physics.stability import (EPS_SHARE, MILD_TURN, V_EPS_CAP, contact_length, default_slip_speed_eps,
                                          safe_time_step, slip_speed_floor, stability_speed)


def test_the_paper_vehicle_keeps_its_default():
    """max(0.01, 1.5 v_min) as before: 0.01 m/s at 1 ms, 1.5 v_min from the step where that is larger."""
    v, t = make_paper_vehicle(), Terrain(0.9, 0.075, 0.0)
    assert contact_length(v) == pytest.approx(3.082)
    assert slip_speed_floor(v) == V_EPS_CAP == 0.01
    for dt in (5e-4, 1e-3, 2e-3, 5e-3):
        assert default_slip_speed_eps(v, t, dt) == max(0.01, 1.5 * stability_speed(v, t, dt))
    assert default_slip_speed_eps(v, t, 1e-3) == 0.01


def test_the_floor_follows_the_contact_length():
    for name, length in (("ugv", 0.5), ("m113", 2.821)):
        d = declare.read_vehicle(mujoco.MjModel.from_xml_path(str(scene_path(name))))
        assert contact_length(d.vehicle) == pytest.approx(length, abs=1e-3)
        assert slip_speed_floor(d.vehicle) == pytest.approx(EPS_SHARE * MILD_TURN * length, rel=1e-3)
        assert slip_speed_floor(d.vehicle) < V_EPS_CAP


def test_each_library_vehicle_runs_at_its_floor_at_its_own_step():
    for name in ("paper", "m113", "ugv"):
        model = mujoco.MjModel.from_xml_path(str(scene_path(name)))
        d = declare.read_vehicle(model)
        dt = float(model.opt.timestep)
        assert default_slip_speed_eps(d.vehicle, d.terrain, dt) == slip_speed_floor(d.vehicle), name


@settings(max_examples=30, deadline=None)
@given(eps=st.floats(1e-4, 0.05), dt=st.floats(2e-4, 5e-3), mu=st.floats(0.1, 1.2))
def test_the_safe_step_has_the_default_margin(eps, dt, mu):
    v, t = make_paper_vehicle(), Terrain(mu, 0.075, 0.0)
    step = safe_time_step(v, t, eps, dt)
    assert 0.0 < step <= dt
    assert 1.5 * stability_speed(v, t, step) <= eps * (1 + 1e-9)
    if step < dt:                                  # and it is the longest such step
        assert 1.5 * stability_speed(v, t, step * 1.001) > eps


def test_a_v_eps_below_v_min_is_one_note_that_says_when_it_is_safe(tmp_path, capsys):
    path = tmp_path / "low.toml"
    path.write_text('[run]\nduration = 0.2\n[vehicle]\nmodel = "paper"\n[model]\nslip_speed_eps = 0.002\n'
                    '[input]\ntime = [0.0]\nright = [1.0]\nleft = [1.0]\n', encoding="utf-8")
    assert main(["run", str(path)]) == 0
    err = capsys.readouterr().err
    notes = [line for line in err.splitlines() if "slip_speed_eps = 0.002" in line]
    assert len(notes) == 1 and notes[0].startswith("trackforce: note: vehicle ")
    assert "trackforce: note: trackforce:" not in err
    v = make_paper_vehicle()
    safe = safe_time_step(v, Terrain(0.9, 0.075, 0.0), 0.002, 1e-3)
    assert f"safe at a time step of {safe:.3g} s or less" in notes[0]
    assert math.isclose(safe, 1e-3 * 0.002 / (1.5 * stability_speed(v, Terrain(0.9, 0.075, 0.0), 1e-3)))
