"""``trackforce vehicle new TABLE.toml --out DIR`` (issue 25, item 4): a vehicle folder from one
table, good tables and bad ones (one line naming the file and key, exit 2, nothing written)."""

from __future__ import annotations

import math
import textwrap
from pathlib import Path

import mujoco
import numpy as np
import pytest

import trackforce
from trackforce.cli import main
from trackforce.mj import declare
from trackforce.mj.design import Circle, outer_tangent, track_angles
from trackforce.scenario.vehicle_table import design_from_table, load_vehicle_table

GOOD = textwrap.dedent("""\
    [vehicle]
    mass = 250.0
    yaw_inertia = 40.0
    cog_height = 0.3
    shoe_length = 0.12
    shoe_width = 0.15
    sprocket_radius = 0.1
    hull_size = [1.2, 0.6, 0.4]
    wheel_radius = 0.08
    sprocket = [0.55, -0.12]
    idler = [-0.55, -0.16]

    [vehicle.right]
    y = -0.4
    wheel_x = [0.36, 0.12, -0.12, -0.36]

    [vehicle.left]
    y = 0.4
    wheel_x = [0.36, 0.12, -0.12, -0.36]
    """)


def _write(tmp_path, text, name="robot.toml"):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def test_a_good_table_makes_a_folder_that_add_vehicle_takes(tmp_path, capsys):
    table = _write(tmp_path, GOOD)
    out = tmp_path / "mjcf" / "myrobot"
    assert main(["vehicle", "new", str(table), "--out", str(out)]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["README.md", "myrobot.toml", "myrobot.xml", "scene.xml"]
    assert "myrobot" in capsys.readouterr().out
    spec = mujoco.MjSpec()
    spec.option.timestep = 0.001
    spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 0.05])
    trackforce.add_vehicle(spec, str(out / "myrobot.xml"), prefix="r/")
    trackforce.add_vehicle(spec, "paper", prefix="p/", pos=(0.0, 10.0))
    model = spec.compile()
    v = declare.read_vehicle(model, "r/").vehicle
    assert v.mass == pytest.approx(250.0) and v.yaw_inertia == pytest.approx(40.0)
    assert v.right.wheel_x == (0.36, 0.12, -0.12, -0.36) and (v.right.y, v.left.y) == (-0.4, 0.4)
    assert v.pretension == 0.0 and v.cells == (2, 2)
    data = mujoco.MjData(model)
    data.ctrl[model.actuator("r/track_right").id] = data.ctrl[model.actuator("r/track_left").id] = 1.0
    mujoco.mj_step(model, data, nstep=1000)
    assert trackforce.Tracks(model).outputs(data, "r/")["x"] > 0.5
    scene = mujoco.MjModel.from_xml_path(str(out / "scene.xml"))
    assert declare.read_vehicle(scene).vehicle.mass == pytest.approx(250.0)
    readme = (out / "README.md").read_text(encoding="utf-8")
    assert "| m | 250 kg |" in readme and "tf_suspension" in readme


def test_the_angles_follow_from_the_shapes():
    """Approach and departure runs: the outer tangents of road wheel and end wheel (the track
    round both), so a front wheel on the same ground line as the road wheels gives 0 deg."""
    d = design_from_table(__import__("tomllib").loads(GOOD), None, "r")
    t = d.track_thickness
    a, b = Circle(0.36, -0.3 + 0.08, 0.08), Circle(0.55, -0.12, 0.1 + t)
    (x0, z0), (x1, z1) = outer_tangent(b, a)
    assert math.isclose(math.hypot(x0 - b.x, z0 - b.z), b.r) and math.isclose(math.hypot(x1 - a.x, z1 - a.z), a.r)
    # the tangent is perpendicular to both radii
    assert abs((x1 - x0) * (x0 - b.x) + (z1 - z0) * (z0 - b.z)) < 1e-12
    assert track_angles(d, "right")[0] == pytest.approx(math.degrees(math.atan2(z0 - z1, x0 - x1)))
    flat = design_from_table(__import__("tomllib").loads(GOOD.replace("sprocket = [0.55, -0.12]", f"sprocket = [0.5, {-0.3 + t + 0.1}]")), None, "r")
    assert track_angles(flat, "right")[0] == pytest.approx(0.0, abs=1e-9)


def test_the_3d_numerics_may_be_given_as_their_numerics():
    import tomllib

    text = GOOD.replace("wheel_radius = 0.08", "wheel = [0.08, 2.5]\nsuspension = [2e4, 800.0, 0.05]")
    d = design_from_table(tomllib.loads(text), None, "r")
    assert d.suspension == (2e4, 800.0, 0.05) and (d.wheel_radius, d.wheel_mass) == (0.08, 2.5)


def test_defaults_are_documented_values():
    d = design_from_table(__import__("tomllib").loads(GOOD), None, "r")
    n = 8
    assert d.suspension[0] == pytest.approx(250 * 9.81 / n / (0.08 / 8))
    assert d.suspension[1] == pytest.approx(1.4 * math.sqrt(d.suspension[0] * 250 / n))
    assert d.suspension[2] == pytest.approx(0.04) and d.wheel_mass == pytest.approx(0.05 * 250 / n)
    assert (d.roll_inertia, d.pitch_inertia) == pytest.approx((40 * (0.36 + 0.16) / 1.8, 40 * (1.44 + 0.16) / 1.8))
    assert d.terrain.friction == 0.9 and d.hull_bottom == pytest.approx(0.12)
    from trackforce.physics.stability import stability_speed, slip_speed_floor
    from trackforce.scenario.vehicle_table import TIMESTEPS

    ok = [dt for dt in TIMESTEPS if 1.5 * stability_speed(d.vehicle, d.terrain, dt) <= slip_speed_floor(d.vehicle)]
    assert d.timestep == ok[0] == 2.5e-4    # the longest step at which v_eps is the floor (mu 0.9, l 0.84 m)


BAD = {
    "missing mass": (GOOD.replace("mass = 250.0\n", ""), "[vehicle] mass: required"),
    "negative mass": (GOOD.replace("mass = 250.0", "mass = -1"), "[vehicle] mass: must be > 0"),
    "mass string": (GOOD.replace("mass = 250.0", 'mass = "heavy"'), "[vehicle] mass: must be a number"),
    "huge mass": (GOOD.replace("mass = 250.0", "mass = 1e12"), "[vehicle] mass: must be <="),
    "no hull": (GOOD.replace("hull_size = [1.2, 0.6, 0.4]\n", ""), "[vehicle] hull_size: required"),
    "hull pair": (GOOD.replace("hull_size = [1.2, 0.6, 0.4]", "hull_size = [1.2, 0.6]"), "[vehicle] hull_size: must be [length"),
    "hull zero": (GOOD.replace("hull_size = [1.2, 0.6, 0.4]", "hull_size = [1.2, 0.0, 0.4]"), "[vehicle] hull_size: value 2 of 3"),
    "wheels up": (GOOD.replace("wheel_x = [0.36, 0.12, -0.12, -0.36]\n\n[vehicle.left]", "wheel_x = [-0.36, 0.36]\n\n[vehicle.left]", 1),
                  "[vehicle.right] wheel_x: must run front to rear"),
    "right y": (GOOD.replace("y = -0.4", "y = 0.4"), "[vehicle.right] y: the right track must be at y < 0"),
    "no left": (GOOD[:GOOD.index("[vehicle.left]")], "[vehicle] left: required"),
    "sprocket behind wheel": (GOOD.replace("sprocket = [0.55, -0.12]", "sprocket = [0.3, -0.12]"),
                              "[vehicle] sprocket: the track loop's end wheels must lie ahead"),
    "sprocket one value": (GOOD.replace("sprocket = [0.55, -0.12]", "sprocket = [0.55]"), "[vehicle] sprocket: must be [x, z]"),
    "inertia triangle": (GOOD + "", None),
    "typo": (GOOD.replace("cog_height", "cog_hieght"), "[vehicle] cog_hieght: unknown key 'cog_hieght'; did you mean 'cog_height'?"),
    "drivetrain": (GOOD.replace("mass = 250.0", 'mass = 250.0\ndrivetrain = "servo"'), "[vehicle] drivetrain: the drivetrain is chosen per run"),
    "base model": (GOOD.replace("mass = 250.0", 'mass = 250.0\nmodel = "paper"'), "[vehicle] model: a vehicle table describes a new vehicle"),
    "input table": (GOOD + "\n[input]\ntime = [0.0]\n", "input: a scenario table"),
    "bad slip": (GOOD + '\n[model]\nslip = "wong"\n', "[model] slip: must be one of 'paper', 'material'"),
    "not toml": ("[vehicle\nmass = 1", "not valid TOML"),
    "thick track": (GOOD.replace("wheel_radius = 0.08", "wheel_radius = 0.08\ntrack_thickness = 0.1"),
                    "[vehicle] track_thickness: must be below wheel_radius"),
    "bad name": (GOOD.replace("mass = 250.0", 'mass = 250.0\nname = "my robot/"'), "[vehicle] name: must be a file name"),
    "cells": (GOOD.replace("mass = 250.0", "mass = 250.0\ncells = [2]"), "[vehicle] cells: must be two integers"),
    "suspension twice": (GOOD.replace("mass = 250.0", "mass = 250.0\nsuspension = [1e4, 100, 0.05]\nsuspension_travel = 0.1"),
                         "[vehicle] suspension: give either suspension = [k_s N/m, c_s N s/m, travel m] or"),
    "suspension zero": (GOOD.replace("mass = 250.0", "mass = 250.0\nsuspension = [0, 100, 0.05]"),
                        "[vehicle] suspension: value 1 of 3: must be > 0"),
}
BAD["inertia triangle"] = (GOOD.replace("yaw_inertia = 40.0", "yaw_inertia = 40.0\nroll_inertia = 1.0\npitch_inertia = 1.0"),
                           "[vehicle] roll_inertia:")


@pytest.mark.parametrize("case", sorted(BAD))
def test_a_bad_table_is_one_line_naming_the_key_and_writes_nothing(case, tmp_path, capsys):
    text, expected = BAD[case]
    table = _write(tmp_path, text)
    out = tmp_path / "out"
    assert main(["vehicle", "new", str(table), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0, err
    assert err.startswith("trackforce: error: ") and str(table) in err and expected in err, err
    assert not out.exists()


def test_an_existing_folder_needs_force(tmp_path, capsys):
    table = _write(tmp_path, GOOD)
    out = tmp_path / "r"
    assert main(["vehicle", "new", str(table), "--out", str(out)]) == 0
    before = (out / "r.xml").read_text()
    edited = _write(tmp_path, GOOD.replace("mass = 250.0", "mass = 300.0"))
    assert main(["vehicle", "new", str(edited), "--out", str(out)]) == 2
    assert "exists: give --force" in capsys.readouterr().err
    assert (out / "r.xml").read_text() == before
    assert main(["vehicle", "new", str(edited), "--out", str(out), "--force"]) == 0
    assert 'mass="300"' in (out / "r.xml").read_text()
    assert not [p for p in out.iterdir() if p.name.startswith(".")], "no temporary left behind"


def test_the_table_s_own_folder_is_rewritten_in_place(tmp_path):
    out = tmp_path / "r"
    out.mkdir()
    table = _write(out, GOOD, "r.toml")
    assert main(["vehicle", "new", str(table), "--out", str(out)]) == 0
    assert (out / "r.toml").read_text() == GOOD


def test_a_table_whose_vehicle_cannot_be_stable_is_refused(tmp_path, capsys):
    table = _write(tmp_path, GOOD + "\n[run]\ntimestep = 0.02\n[terrain]\nfriction = 4.0\n")
    assert main(["vehicle", "new", str(table), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "slip_speed_eps" in err and "smaller timestep" in err and not (tmp_path / "o").exists()


def test_the_default_time_step_keeps_v_eps_at_the_floor(tmp_path):
    from trackforce.physics.stability import default_slip_speed_eps, slip_speed_floor

    small = GOOD.replace("mass = 250.0", "mass = 20.0").replace("yaw_inertia = 40.0", "yaw_inertia = 2.0")
    d = load_vehicle_table(_write(tmp_path, small + "\n[terrain]\nfriction = 0.8\n"), "small")
    assert d.timestep < 1e-3
    assert default_slip_speed_eps(d.vehicle, d.terrain, d.timestep) == pytest.approx(slip_speed_floor(d.vehicle))
    assert np.isfinite(d.timestep)


def test_the_table_in_scenario_md_is_a_good_one(tmp_path, capsys):
    text = (Path(__file__).resolve().parent.parent / "docs" / "SCENARIO.md").read_text(encoding="utf-8")
    block = text[text.index("## Your own vehicle"):].split("```toml\n", 1)[1].split("```", 1)[0]
    table = _write(tmp_path, block, "my.toml")
    assert main(["vehicle", "new", str(table), "--out", str(tmp_path / "myrobot")]) == 0
    assert capsys.readouterr().err == ""            # its time step keeps v_eps at the floor: no note
    assert (tmp_path / "myrobot" / "myrobot.xml").is_file()
