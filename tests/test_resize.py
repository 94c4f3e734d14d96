"""A vehicle resized by a scenario (issue 25, item 6): one note lists what it kept of its base
vehicle, its hull box, visuals and sensor follow the new size, and ``trackforce check --explain``
prints every value the run uses with its origin."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from trackforce.cli import main
from trackforce.mj import declare
from trackforce.mj.geometry import vehicle_geometry
from trackforce.scenario.build import build_spec
from trackforce.scenario.load import parse_scenario

ROBOT = {"mass": 61.05, "shoe_length": 0.1,
         "right": {"y": -0.303, "wheel_x": [0.2, 0.1, 0.0, -0.1, -0.2]},
         "left": {"y": 0.303, "wheel_x": [0.2, 0.1, 0.0, -0.1, -0.2]}}


def _scenario(vehicle, **tables):
    return parse_scenario({"run": {"duration": 1.0}, "vehicle": {"model": "paper", **vehicle},
                           "input": {"time": [0.0], "right": [0.4], "left": [0.3]}, **tables})


def _built(scn):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        spec = build_spec(scn)
    return spec, [str(w.message) for w in caught]


def test_one_note_lists_every_kept_value():
    _, notes = _built(_scenario(ROBOT))
    assert len(notes) == 1
    note = notes[0]
    assert note.startswith("trackforce: [vehicle] resizes 'paper' (mass, shoe_length, right.y, right.wheel_x")
    for kept in ("pretension = 7770 N", "right.approach_angle_deg = 21.5 deg", "left.departure_angle_deg = 29.6 deg",
                 "yaw_inertia = 22325 kg m^2", "cog_height = 1.028 m", "shoe_width = 0.056 m"):
        assert kept in note
    assert "mass =" not in note and "right.wheel_x =" not in note       # what it sets is not "kept"
    assert "hull box, visuals and sensor follow the new size" in note and "--explain" in note


def test_no_note_for_a_vehicle_as_it_is():
    for vehicle in ({}, {"pretension": 5000.0}, {"cog_height": 0.9}):
        assert _built(_scenario(vehicle))[1] == []


def test_hull_visuals_and_sensor_follow_the_new_size():
    spec, _ = _built(_scenario(ROBOT))
    model = spec.compile()
    d = declare.read_vehicle(model)
    geo = vehicle_geometry(model, d)
    # the paper's 5.2 x 2.7 m box, scaled by the contact spans (0.5 / 3.082) and treads (0.606 / 2.24)
    np.testing.assert_allclose(geo.hull_size[:2], [5.2 * 0.5 / 3.152, 2.7 * 0.606 / 2.24], rtol=1e-9)
    sx, sy = d.vehicle.sensor
    assert abs(sx) < 0.25 and abs(sy) < 0.303                # inside the robot, as the antenna was in the paper
    # mapped about the centre of the running gear: the paper's spans both tracks, x 0.056 m
    np.testing.assert_allclose((sx, sy), ((-0.931 - 0.056) * 0.5 / 3.152, -0.625 * 0.606 / 2.24), rtol=1e-9)
    for i in range(model.ngeom):
        name = model.geom(i).name
        if name.startswith("wheel_right_"):
            assert model.geom_pos[i][1] == pytest.approx(-0.303)
    given = _scenario(ROBOT, output={"sensor": [0.1, 0.05]})
    assert declare.read_vehicle(_built(given)[0].compile()).vehicle.sensor == (0.1, 0.05)


def test_check_explain_prints_each_value_with_its_origin(tmp_path, capsys):
    path = tmp_path / "robot.toml"
    path.write_text('[run]\nduration = 1.0\n[vehicle]\nmodel = "paper"\nmass = 61.05\nshoe_length = 0.1\n'
                    '[vehicle.right]\ny = -0.303\nwheel_x = [0.2, 0.1, 0.0, -0.1, -0.2]\n'
                    '[vehicle.left]\ny = 0.303\nwheel_x = [0.2, 0.1, 0.0, -0.1, -0.2]\n'
                    '[terrain]\nfriction = 0.4\n[input]\ntime = [0.0]\nright = [0.4]\nleft = [0.3]\n', encoding="utf-8")
    assert main(["check", "--explain", str(path)]) == 0
    captured = capsys.readouterr()
    lines = {line.split()[0]: line for line in captured.out.splitlines()[2:]}
    assert "61.05 kg" in lines["vehicle.mass"] and lines["vehicle.mass"].endswith("scenario")
    assert "7770 N" in lines["vehicle.pretension"] and lines["vehicle.pretension"].endswith("vehicle 'paper'")
    assert lines["output.sensor"].endswith("vehicle 'paper', moved with the new size")
    assert lines["terrain.friction"].endswith("scenario") and lines["terrain.shear_modulus"].endswith("vehicle 'paper'")
    assert "default: max(the vehicle's floor" in lines["model.slip_speed_eps"]
    assert lines["model.slip"].split()[1] == "paper" and lines["model.slip"].endswith("default")
    assert lines["run.timestep"].endswith("the scene of vehicle 'paper'")
    assert captured.err.count("trackforce: note: ") == 1 and "trackforce: note: trackforce:" not in captured.err
