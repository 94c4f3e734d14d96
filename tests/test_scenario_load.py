"""Scenario files (SCENARIO.md): every key read, every kind of bad input rejected clearly."""

from __future__ import annotations

import ast
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from trackforce.scenario.bounds import BOUNDS
from trackforce.scenario.keys import SUSPENSION_KEYS
from trackforce.scenario.load import check_expect_columns, load_scenario, parse_scenario
from trackforce.scenario.messages import limit as shown_limit
from trackforce.scenario.spec import Scenario, ScenarioError

ROOT = Path(__file__).resolve().parent.parent

RUN = "[run]\nduration = 2.0\n"
INPUT = "[input]\ntime = [0.0, 1.0]\nright = [0.0, 1.0]\nleft = [0.0, 1.5]\n"

FULL = """
[run]
duration = 12.0
timestep = 0.001

[vehicle]
model = "paper"
mass = 13200.0
yaw_inertia = 22325.0
cog_height = 1.028
pretension = 7770.0
shoe_length = 0.414
shoe_width = 0.056
cells = [2, 3]
sprocket_radius = 0.25
drivetrain = "servo"
sprocket_inertia = 40.0
servo_gain = 2.0e4
torque_limit = 1.5e4

[vehicle.right]
y = -1.12
wheel_x = [1.355, 0.688, 0.022, -0.645, -1.313]
approach_angle_deg = 21.5
departure_angle_deg = 29.6

[vehicle.left]
y = 1.12
wheel_x = [1.425, 0.758, 0.092, -0.575, -1.243]

[terrain]
friction = 0.9
shear_modulus = 0.075
motion_resistance = 0.0

[model]
slip = "material"
slip_speed_eps = 0.02
history = 20.0
load_iterations = 2

[initial]
x = 1.0
y = 2.0
yaw_deg = 90.0
vx = 3.0
vy = 0.5
omega = 0.1

[input]
time  = [0.0, 1.0, 3.0, 3.0, 12.0]
right = [0.0, 5.56, 5.56, 4.5, 4.5]
left  = [0.0, 5.56, 5.56, 6.5, 6.5]
unit = "km/h"

[output]
sensor = [-0.931, -0.625]
rate = 100.0

[expect.final]
x = [16.0, 17.0]
yaw = [-7.05, -6.90]
[expect.max]
beta = 0.06
[expect.min]
load_right_1 = 0.0
"""


def write(tmp_path: Path, text: str, name: str = "s.toml") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def load_error(path: Path) -> ScenarioError:
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    return info.value


def assert_short(err: ScenarioError, path: Path, key: str | None, fragment: str) -> None:
    msg = str(err)
    assert 1 <= len(msg.splitlines()) <= 3, msg
    assert msg.startswith(str(path)), msg
    assert "Traceback" not in msg
    assert err.key == key, msg
    if key and "." in key:
        table, name = key.rsplit(".", 1)
        assert f"[{table}] {name}:" in msg, msg
    assert fragment in msg, msg


# ------------------------------------------------------------------------------------------
# Valid files
# ------------------------------------------------------------------------------------------

def test_full_example_reads_every_key(tmp_path):
    scn = load_scenario(write(tmp_path, FULL, "step.toml"))
    assert isinstance(scn, Scenario)
    assert scn.name == "step" and scn.path == tmp_path / "step.toml"
    assert scn.duration == 12.0 and scn.timestep == 0.001
    v = scn.vehicle
    assert v.model == "paper"
    assert (v.mass, v.yaw_inertia, v.cog_height, v.pretension) == (13200.0, 22325.0, 1.028, 7770.0)
    assert (v.shoe_length, v.shoe_width, v.cells, v.sprocket_radius) == (0.414, 0.056, (2, 3), 0.25)
    assert (v.drivetrain, v.sprocket_inertia, v.servo_gain, v.torque_limit) == ("servo", 40.0, 2e4, 1.5e4)
    assert v.right.y == -1.12 and v.right.wheel_x == (1.355, 0.688, 0.022, -0.645, -1.313)
    assert v.right.approach_deg == 21.5 and v.right.departure_deg == 29.6
    assert v.left.y == 1.12 and v.left.approach_deg is None and len(v.left.wheel_x) == 5
    assert (scn.terrain.friction, scn.terrain.shear_modulus, scn.terrain.motion_resistance) == (0.9, 0.075, 0.0)
    m = scn.model
    assert (m.slip, m.slip_speed_eps, m.history, m.load_iterations) == ("material", 0.02, 20.0, 2)
    ini = scn.initial
    assert (ini.x, ini.y, ini.vx, ini.vy, ini.omega) == (1.0, 2.0, 3.0, 0.5, 0.1)
    assert ini.yaw == pytest.approx(math.pi / 2)
    inp = scn.input
    assert inp.unit == "km/h" and inp.source == "[input]"
    np.testing.assert_array_equal(inp.time, [0.0, 1.0, 3.0, 3.0, 12.0])
    np.testing.assert_array_equal(inp.left, [0.0, 5.56, 5.56, 6.5, 6.5])
    assert inp.time.dtype == np.float64
    assert scn.output.sensor == (-0.931, -0.625) and scn.output.rate == 100.0
    assert scn.expect.final == {"x": (16.0, 17.0), "yaw": (-7.05, -6.9)}
    assert scn.expect.max == {"beta": 0.06} and scn.expect.min == {"load_right_1": 0.0}


def test_minimal_file_takes_defaults(tmp_path):
    scn = load_scenario(write(tmp_path, RUN + INPUT))
    assert scn.timestep is None and scn.vehicle.model == "paper"
    assert scn.vehicle.mass is None and scn.vehicle.drivetrain == "kinematic"
    assert scn.model.slip is None and scn.model.history == 30.0 and scn.model.slip_speed_eps is None
    assert scn.initial.yaw == 0.0 and scn.input.unit == "m/s"
    assert scn.output.sensor is None and scn.output.rate is None
    assert scn.expect.final == {} and scn.expect.max == {} and scn.expect.min == {}


def test_integers_are_fine_for_floats(tmp_path):
    scn = load_scenario(write(tmp_path, "[run]\nduration = 12\n[vehicle]\nmass = 13200\n"
                                        "[input]\ntime = [0, 1]\nright = [0, 1]\nleft = [0, 2]\n"))
    assert scn.duration == 12.0 and isinstance(scn.duration, float)
    assert isinstance(scn.vehicle.mass, float)
    assert scn.input.right.dtype == np.float64


def test_single_input_row_is_enough(tmp_path):
    scn = load_scenario(write(tmp_path, RUN + "[input]\ntime = [0.0]\nright = [1.0]\nleft = [1.0]\n"))
    assert len(scn.input.time) == 1


def test_mjcf_path_is_resolved_against_the_scenario_folder(tmp_path):
    (tmp_path / "models").mkdir()
    (tmp_path / "models" / "tank.xml").write_text("<mujoco/>")
    sub = tmp_path / "scenarios"
    sub.mkdir()
    scn = load_scenario(write(sub, RUN + '[vehicle]\nmodel = "../models/tank.xml"\n' + INPUT))
    assert Path(scn.vehicle.model).is_absolute()
    assert Path(scn.vehicle.model) == (tmp_path / "models" / "tank.xml").resolve()


def test_input_csv_relative_to_the_file_with_extra_columns(tmp_path):
    sub = tmp_path / "runs"
    sub.mkdir()
    (sub / "speeds.csv").write_text("\ufefftime, right ,left,comment\n0,0,0,start\n\n1.5,2.0,2.5,x\n"
                                    "1.5,3,3.5,step\n", encoding="utf-8")
    scn = load_scenario(write(sub, RUN + '[input]\ncsv = "speeds.csv"\nunit = "rad/s"\n'))
    np.testing.assert_array_equal(scn.input.time, [0.0, 1.5, 1.5])
    np.testing.assert_array_equal(scn.input.right, [0.0, 2.0, 3.0])
    np.testing.assert_array_equal(scn.input.left, [0.0, 2.5, 3.5])
    assert scn.input.unit == "rad/s"
    assert scn.input.source.endswith("speeds.csv")


def test_torque_drivetrain_defaults_to_newton_metres(tmp_path):
    scn = load_scenario(write(tmp_path, RUN + '[vehicle]\ndrivetrain = "torque"\n' + INPUT))
    assert scn.input.unit == "N m"
    scn = load_scenario(write(tmp_path, RUN + '[vehicle]\ndrivetrain = "torque"\n' + INPUT
                              + 'unit = "N m"\n'))
    assert scn.input.unit == "N m"


def test_parse_scenario_from_a_dict():
    scn = parse_scenario({"run": {"duration": 3}, "input": {"time": [0.0], "right": [1.0], "left": [1.0]}})
    assert scn.path is None and scn.name == "scenario" and scn.duration == 3.0
    with pytest.raises(ScenarioError) as info:
        parse_scenario({"run": {"duration": -1}, "input": {}})
    assert info.value.key == "run.duration" and str(info.value).endswith("must be > 0, got -1")


def test_check_expect_columns(tmp_path):
    path = write(tmp_path, RUN + INPUT + "[expect.final]\nx = [0.0, 1.0]\n[expect.max]\nbetta = 0.1\n")
    scn = load_scenario(path)
    columns = ["t", "x", "y", "yaw", "beta"]
    with pytest.raises(ScenarioError) as info:
        check_expect_columns(scn, columns)
    assert_short(info.value, path, "expect.max.betta", "unknown column 'betta'; did you mean 'beta'?")
    check_expect_columns(load_scenario(write(tmp_path, RUN + INPUT + "[expect.min]\nyaw = 0.0\n")), columns)


# ------------------------------------------------------------------------------------------
# Bad files: (text, key, fragment of the message)
# ------------------------------------------------------------------------------------------

def _v(body: str) -> str:
    return RUN + "[vehicle]\n" + body + "\n" + INPUT


def _track(side: str, body: str) -> str:
    return RUN + f"[vehicle.{side}]\n" + body + "\n" + INPUT


BAD = {
    # unknown tables and keys, with suggestions
    "unknown key": ("[run]\nduraton = 2.0\n" + INPUT, "run.duraton",
                    "unknown key 'duraton'; did you mean 'duration'?"),
    "unknown table": (RUN + INPUT + "[runn]\nx = 1\n", "runn", "unknown table 'runn'; did you mean 'run'?"),
    "key at top level": ("duration = 2.0\n" + RUN + INPUT, "duration", "belongs in [run]"),
    "unknown track key": (_track("right", "wheelx = [1.0, 0.0]"), "vehicle.right.wheelx",
                          "did you mean 'wheel_x'?"),
    "unknown vehicle table": (RUN + "[vehicle.front]\ny = 1.0\n" + INPUT, "vehicle.front",
                              "unknown table 'front'; the tables here are [vehicle.right], [vehicle.left]"),
    "unknown initial key": (RUN + "[initial]\nyaw = 5.0\n" + INPUT, "initial.yaw", "did you mean 'yaw_deg'?"),
    "unknown expect table": (RUN + INPUT + "[expect.finl]\nx = [0.0, 1.0]\n", "expect.finl",
                             "did you mean 'final'?"),
    "column directly in expect": (RUN + INPUT + "[expect]\nx = [0.0, 1.0]\n", "expect.x",
                                  "columns go in [expect.final]"),
    "table where a value belongs": ("[run]\nduration = {x = 1}\n" + INPUT, "run.duration",
                                    "must be a number, got a table"),
    "value where a table belongs": ("run = 5\n" + INPUT, "run", "must be a table, got an integer"),
    # [run]
    "missing duration": ("[run]\ntimestep = 0.001\n" + INPUT, "run.duration", "required"),
    "no run table": (INPUT, "run.duration", "required"),
    "duration string": ('[run]\nduration = "12"\n' + INPUT, "run.duration",
                        "must be a number, got a string ('12')"),
    "duration bool": ("[run]\nduration = true\n" + INPUT, "run.duration", "got a boolean"),
    "duration date": ("[run]\nduration = 2024-01-01\n" + INPUT, "run.duration", "got a date"),
    "duration nan": ("[run]\nduration = nan\n" + INPUT, "run.duration", "must be finite, got nan"),
    "duration inf": ("[run]\nduration = inf\n" + INPUT, "run.duration", "must be finite, got inf"),
    "duration -inf": ("[run]\nduration = -inf\n" + INPUT, "run.duration", "must be finite"),
    "duration huge int": ("[run]\nduration = 9" + "9" * 400 + "\n" + INPUT, "run.duration", "finite"),
    "duration negative": ("[run]\nduration = -5\n" + INPUT, "run.duration", "must be > 0, got -5"),
    "duration zero": ("[run]\nduration = 0.0\n" + INPUT, "run.duration", "must be > 0, got 0.0"),
    "timestep zero": ("[run]\nduration = 2.0\ntimestep = 0\n" + INPUT, "run.timestep", "must be > 0"),
    "timestep > duration": ("[run]\nduration = 0.01\ntimestep = 0.015\n" + INPUT, "run.timestep",
                            "must not exceed [run] duration"),
    # [vehicle]
    "missing input": (RUN, "input", "[input] table is required"),
    "mass negative": (_v("mass = -5"), "vehicle.mass", "must be > 0, got -5"),
    "yaw_inertia zero": (_v("yaw_inertia = 0.0"), "vehicle.yaw_inertia", "must be > 0"),
    "cog_height negative": (_v("cog_height = -0.1"), "vehicle.cog_height", "must be >= 0, got -0.1"),
    "pretension negative": (_v("pretension = -1.0"), "vehicle.pretension", "must be >= 0, got -1.0"),
    "shoe_length zero": (_v("shoe_length = 0"), "vehicle.shoe_length", "must be > 0"),
    "shoe_width negative": (_v("shoe_width = -0.05"), "vehicle.shoe_width", "must be > 0"),
    "sprocket_radius zero": (_v("sprocket_radius = 0"), "vehicle.sprocket_radius", "must be > 0"),
    "sprocket_inertia zero": (_v("sprocket_inertia = 0"), "vehicle.sprocket_inertia", "must be > 0"),
    "servo_gain negative": (_v("servo_gain = -1"), "vehicle.servo_gain", "must be > 0"),
    "torque_limit zero": (_v("torque_limit = 0"), "vehicle.torque_limit", "must be > 0"),
    "mass nan": (_v("mass = nan"), "vehicle.mass", "finite"),
    "cells zero": (_v("cells = [0, 2]"), "vehicle.cells", "value 1 of 2: must be >= 1, got 0"),
    "cells float": (_v("cells = [2.0, 2]"), "vehicle.cells", "must be an integer, got a float"),
    "cells one": (_v("cells = [2]"), "vehicle.cells", "must be two integers [kx, ky]"),
    "cells scalar": (_v("cells = 2"), "vehicle.cells", "must be an array"),
    "drivetrain unknown": (_v('drivetrain = "electric"'), "vehicle.drivetrain",
                           "must be one of 'kinematic', 'servo', 'torque', got 'electric'"),
    "drivetrain typo": (_v('drivetrain = "servos"'), "vehicle.drivetrain", "did you mean 'servo'?"),
    "drivetrain number": (_v("drivetrain = 1"), "vehicle.drivetrain", "must be a string"),
    "model typo": (_v('model = "papr"'), "vehicle.model", "unknown vehicle 'papr'; did you mean 'paper'?"),
    "model missing file": (_v('model = "no/such.xml"'), "vehicle.model", "no such file"),
    "model number": (_v("model = 5"), "vehicle.model", "must be a string"),
    "model empty": (_v('model = ""'), "vehicle.model", "must name a built-in vehicle"),
    "right y positive": (_track("right", "y = 1.12"), "vehicle.right.y", "right track must be at y < 0"),
    "left y negative": (_track("left", "y = -1.12"), "vehicle.left.y", "left track must be at y > 0"),
    "left y zero": (_track("left", "y = 0"), "vehicle.left.y", "y > 0, got 0"),
    "one wheel": (_track("right", "wheel_x = [1.0]"), "vehicle.right.wheel_x", "at least two wheels"),
    "wheels equal": (_track("right", "wheel_x = [1.0, 1.0]"), "vehicle.right.wheel_x",
                     "strictly decreasing"),
    "wheels rear to front": (_track("left", "wheel_x = [-1.0, 0.0, 1.0]"), "vehicle.left.wheel_x",
                             "front to rear"),
    "wheel string": (_track("right", 'wheel_x = [1.0, "a"]'), "vehicle.right.wheel_x",
                     "value 2 of 2: must be a number, got a string"),
    "wheel inf": (_track("right", "wheel_x = [inf, 0.0]"), "vehicle.right.wheel_x", "finite"),
    "approach 90": (_track("right", "approach_angle_deg = 90"), "vehicle.right.approach_angle_deg",
                    "must be >= 0 and < 90, got 90"),
    "departure negative": (_track("left", "departure_angle_deg = -1.0"),
                           "vehicle.left.departure_angle_deg", ">= 0"),
    # [terrain]
    "friction negative": (RUN + "[terrain]\nfriction = -0.1\n" + INPUT, "terrain.friction", ">= 0"),
    "shear_modulus zero": (RUN + "[terrain]\nshear_modulus = 0\n" + INPUT, "terrain.shear_modulus", "> 0"),
    "motion_resistance negative": (RUN + "[terrain]\nmotion_resistance = -1\n" + INPUT,
                                   "terrain.motion_resistance", ">= 0"),
    # [model]
    "slip typo": (RUN + '[model]\nslip = "papr"\n' + INPUT, "model.slip", "did you mean 'paper'?"),
    "slip_speed_eps negative": (RUN + "[model]\nslip_speed_eps = -0.01\n" + INPUT, "model.slip_speed_eps",
                                ">= 0"),
    "history zero": (RUN + "[model]\nhistory = 0\n" + INPUT, "model.history", "> 0"),
    "load_iterations negative": (RUN + "[model]\nload_iterations = -1\n" + INPUT, "model.load_iterations",
                                 ">= 0, got -1"),
    "load_iterations float": (RUN + "[model]\nload_iterations = 1.5\n" + INPUT, "model.load_iterations",
                              "must be an integer"),
    "load_iterations bool": (RUN + "[model]\nload_iterations = true\n" + INPUT, "model.load_iterations",
                             "must be an integer, got a boolean"),
    # [initial]
    "initial string": (RUN + '[initial]\nx = "0"\n' + INPUT, "initial.x", "must be a number"),
    "initial nan": (RUN + "[initial]\nyaw_deg = nan\n" + INPUT, "initial.yaw_deg", "finite"),
    # [input]
    "input unequal": (RUN + "[input]\ntime = [0.0, 1.0]\nright = [0.0, 1.0, 2.0]\nleft = [0.0, 1.0]\n",
                      "input.right", "has 3 values but time has 2"),
    "input left short": (RUN + "[input]\ntime = [0.0, 1.0]\nright = [0.0, 1.0]\nleft = [0.0]\n",
                         "input.left", "has 1 value but time has 2"),
    "input decreasing": (RUN + "[input]\ntime = [0.0, 2.0, 1.0]\nright = [0, 1, 2]\nleft = [0, 1, 2]\n",
                         "input.time", "must be non-decreasing: value 3 (1.0) is below value 2 (2.0)"),
    "input empty": (RUN + "[input]\ntime = []\nright = []\nleft = []\n", "input.time", "at least one value"),
    "input missing left": (RUN + "[input]\ntime = [0.0]\nright = [1.0]\n", "input.left", "required"),
    "input only unit": (RUN + '[input]\nunit = "m/s"\n', "input", "needs time, right and left arrays"),
    "input both": (RUN + INPUT + 'csv = "x.csv"\n', "input.csv", "not both"),
    "input nan": (RUN + "[input]\ntime = [0.0, nan]\nright = [0, 1]\nleft = [0, 1]\n", "input.time",
                  "value 2 of 2: must be finite, got nan"),
    "input scalar": (RUN + "[input]\ntime = 0.0\nright = [0]\nleft = [0]\n", "input.time", "must be an array"),
    "input unknown key": (RUN + INPUT + "rigth = [1.0]\n", "input.rigth", "did you mean 'right'?"),
    "unit typo": (RUN + INPUT + 'unit = "kmh"\n', "input.unit", "did you mean 'km/h'?"),
    "unit torque kinematic": (RUN + INPUT + 'unit = "N m"\n', "input.unit", 'drivetrain = "torque"'),
    "torque with speeds": (RUN + '[vehicle]\ndrivetrain = "torque"\n' + INPUT + 'unit = "m/s"\n',
                           "input.unit", "the unit must be 'N m'"),
    # [output]
    "sensor one value": (RUN + INPUT + "[output]\nsensor = [1.0]\n", "output.sensor", "must be [x, y]"),
    "sensor string": (RUN + INPUT + '[output]\nsensor = ["a", 1.0]\n', "output.sensor", "must be a number"),
    "rate zero": (RUN + INPUT + "[output]\nrate = 0\n", "output.rate", "must be > 0"),
    "rate above step rate": ("[run]\nduration = 2.0\ntimestep = 0.001\n" + INPUT + "[output]\nrate = 2000\n",
                             "output.rate", "one row per step"),
    # [expect]
    "final scalar": (RUN + INPUT + "[expect.final]\nx = 1.0\n", "expect.final.x", "must be an array"),
    "final one value": (RUN + INPUT + "[expect.final]\nx = [1.0]\n", "expect.final.x", "[low, high]"),
    "final reversed": (RUN + INPUT + "[expect.final]\nx = [2.0, 1.0]\n", "expect.final.x",
                       "low must not exceed high"),
    "final nan": (RUN + INPUT + "[expect.final]\nx = [nan, 1.0]\n", "expect.final.x", "finite"),
    "max string": (RUN + INPUT + '[expect.max]\nbeta = "a"\n', "expect.max.beta", "must be a number"),
    "min inf": (RUN + INPUT + "[expect.min]\nbeta = -inf\n", "expect.min.beta", "finite"),
    "expect final not a table": (RUN + INPUT + "[expect]\nfinal = 1\n", "expect.final", "must be a table"),
}


@pytest.mark.parametrize("case", list(BAD), ids=list(BAD))
def test_bad_file(tmp_path, case):
    text, key, fragment = BAD[case]
    path = write(tmp_path, text)
    assert_short(load_error(path), path, key, fragment)


# ------------------------------------------------------------------------------------------
# Files that cannot be read, and CSV inputs
# ------------------------------------------------------------------------------------------

def test_missing_file(tmp_path):
    path = tmp_path / "nope.toml"
    err = load_error(path)
    assert_short(err, path, None, "cannot read the scenario: No such file or directory")


def test_folder_instead_of_file(tmp_path):
    err = load_error(tmp_path)
    assert_short(err, tmp_path, None, "cannot read the scenario")


def test_not_utf8(tmp_path):
    path = tmp_path / "s.toml"
    path.write_bytes(b"[run]\nduration = 1.0 # \xff\xfe\n")
    assert_short(load_error(path), path, None, "not UTF-8")


@pytest.mark.parametrize("text, line", [("[run\nduration = 1\n", "line 1"),
                                        ("[run]\nduration = 1\nmass = = 3\n", "line 3"),
                                        ("[run]\nduration = 1\nduration = 2\n", "line 3")])
def test_not_toml_names_the_line(tmp_path, text, line):
    path = write(tmp_path, text)
    assert_short(load_error(path), path, None, "not valid TOML")
    assert line in str(load_error(path))


CSV_BAD = {
    "missing file": (None, "cannot read"),
    "missing column": ("time,right,lft\n0,0,0\n", "has no column 'left'; did you mean 'lft'?"),
    "no similar column": ("a,b\n0,0\n", "has no column 'time' (header: a,b)"),
    "not a number": ("time,right,left\n0,0,0\n1,abc,1\n", "line 3, column right: not a number: 'abc'"),
    "empty field": ("time,right,left\n0,,0\n", "line 2, column right: not a number"),
    "nan": ("time,right,left\n0,0,nan\n", "line 2, column left: must be finite"),
    "decreasing": ("time,right,left\n0,0,0\n2,1,1\n1,1,1\n", "line 4: time must be non-decreasing"),
    "short row": ("time,right,left\n0,0\n", "line 2: 2 fields, the header has 3"),
    "header only": ("time,right,left\n", "no data rows"),
    "empty": ("", "is empty"),
    "duplicate column": ("time,right,left,right\n0,0,0,0\n", "more than one column 'right'"),
}


@pytest.mark.parametrize("case", list(CSV_BAD), ids=list(CSV_BAD))
def test_bad_input_csv(tmp_path, case):
    content, fragment = CSV_BAD[case]
    if content is not None:
        (tmp_path / "speeds.csv").write_text(content)
    path = write(tmp_path, RUN + '[input]\ncsv = "speeds.csv"\n')
    err = load_error(path)
    assert_short(err, path, "input.csv", fragment)
    assert "speeds.csv" in str(err)


def test_csv_path_must_be_a_string(tmp_path):
    path = write(tmp_path, RUN + "[input]\ncsv = 3\n")
    assert_short(load_error(path), path, "input.csv", "must be a string")


# ------------------------------------------------------------------------------------------
# Scenarios and the CLI work without the optional extras
# ------------------------------------------------------------------------------------------

HEAVY = ("rerun", "pyarrow", "matplotlib", "ray", "scipy.optimize")
"""The optional extras (recording, sweeps' tables and plots, Ray, fitting): imported where used
(numba itself loads a little of scipy when it is installed)."""


LIGHT_MODULES = sorted(str(p.relative_to(ROOT)) for p in [
    *(ROOT / "trackforce" / "scenario").glob("*.py"), *(ROOT / "trackforce" / "cli").glob("*.py")]
    if p.name != "runner.py")


@pytest.mark.parametrize("module", LIGHT_MODULES)
def test_module_level_imports_are_light(module):
    tree = ast.parse((ROOT / module).read_text())
    names = []
    for node in tree.body:
        if isinstance(node, ast.Import):
            names += [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            names.append(node.module or "")
    for name in names:
        assert not name.startswith(HEAVY), f"{module} imports {name} at module level"
        assert not name.startswith(("trackforce.record", "trackforce.sweep")), name


def test_loading_imports_no_optional_extra(tmp_path):
    """Loading a scenario needs none of the extras (``import trackforce`` itself loads MuJoCo
    and the engine plugin's compiled callbacks)."""
    path = write(tmp_path, FULL)
    code = ("import sys; from trackforce.scenario.load import load_scenario; load_scenario(sys.argv[1]); "
            f"heavy = sorted(m for m in sys.modules if m.split('.')[0] in {HEAVY!r}); "
            "print(heavy)")
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    out = subprocess.run([sys.executable, "-c", code, str(path)], capture_output=True, text=True,
                         cwd=tmp_path, env=env, timeout=60)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "[]", out.stdout


# ------------------------------------------------------------------------------------------
# The bounds table: every entry applies to its key, at its limit inclusive
# ------------------------------------------------------------------------------------------

def _with(key: str, value: float) -> dict:
    """A valid scenario table with ``key`` set to ``value`` (array keys: as one of their values)."""
    data = {"run": {"duration": 2.0}, "input": {"time": [0.0, 1.0], "right": [0.0, 1.0], "left": [0.0, 1.5]}}
    wheels = lambda v: [v, v - 1.0] if v > 0 else [v + 1.0, v]  # noqa: E731 (front to rear)
    arrays = {"vehicle.cells": lambda v: [v, 1], "vehicle.right.wheel_x": wheels,
              "vehicle.left.wheel_x": wheels, "output.sensor": lambda v: [v, 0.0],
              "input.time": lambda v: sorted([0.0, v])}
    *tables, name = key.split(".")
    tbl = data
    for t in tables:
        tbl = tbl.setdefault(t, {})
    tbl[name] = arrays[key](value) if key in arrays else value
    if key.startswith("ground.") or key.removeprefix("vehicle.") in SUSPENSION_KEYS:
        data.setdefault("vehicle", {})["body"] = "3d"   # keys of the 3-D body only
    return data


@pytest.mark.parametrize("key", list(BOUNDS))
def test_every_bound_applies_to_its_key(key):
    bound = BOUNDS[key]
    for limit, beyond in ((bound.high, None if bound.high is None else bound.high * 2 + 1),
                          (bound.low, None if bound.low is None else
                           (bound.low * 2 - 1 if bound.low < 0 else bound.low / 2))):
        if limit is None or (key == "vehicle.right.y" and limit > 0) or (key == "vehicle.left.y" and limit < 0):
            continue
        if isinstance(limit, int) and not isinstance(beyond, int):
            beyond = int(beyond)
        parse_scenario(_with(key, limit))           # the limit itself is accepted
        with pytest.raises(ScenarioError) as info:
            parse_scenario(_with(key, beyond))
        assert info.value.key == key, str(info.value)
        assert shown_limit(limit) in str(info.value), str(info.value)
        assert (bound.low_reason if limit == bound.low and bound.low_reason else bound.reason) in str(info.value)
