"""Menagerie-style: every shipped scene compiles, steps with trackforce forces, and MuJoCo
raises no warning; the working scene (with the plugin) is the one tools/make_scenes.py writes."""

import subprocess
import sys

import mujoco
import numpy as np
import pytest

from trackforce.mj import declare
from trackforce.mj.debug import Driver
from trackforce.mj.plugin import attach, register, status
from trackforce.mj.tracks import Tracks
from trackforce.mj.vehicles import bare_scene_path, builtin_names, mjcf_root, scene_path, scene_xml

SCENES = sorted(mjcf_root().glob("*/scene*.xml"))


def test_there_is_a_scene_per_vehicle():
    assert builtin_names() == ("paper", "m113", "ugv")
    assert {p.parent.name for p in SCENES} >= set(builtin_names())


def _steps_clean(model, data) -> None:
    assert all(w.number == 0 for w in data.warning), [(i, w.number) for i, w in enumerate(data.warning)]
    assert np.all(np.isfinite(data.qpos)) and data.qpos[0] > 0.4
    assert data.ncon == 0  # the hull rides above the floor


@pytest.mark.parametrize("name", builtin_names())
def test_bare_scene_steps_with_the_debug_path(name):
    spec = mujoco.MjSpec.from_file(str(bare_scene_path(name)))
    attach(spec, "", plugin=False)             # the debug path: the same force stage as the plugin's
    model = spec.compile()
    data = mujoco.MjData(model)
    data.ctrl[:] = 2.0
    Driver(model).step(data, nstep=round(0.5 / model.opt.timestep))   # half a second at the scene's own step
    _steps_clean(model, data)


@pytest.mark.parametrize("name", builtin_names())
def test_shipped_scene_steps_with_the_plugin_as_it_is(name):
    assert register()
    model = mujoco.MjModel.from_xml_path(str(scene_path(name)))
    data = mujoco.MjData(model)
    data.ctrl[:] = 2.0
    mujoco.mj_step(model, data, nstep=round(0.5 / model.opt.timestep))
    _steps_clean(model, data)
    assert status(model, data) == "tf_plugin: OK"


@pytest.mark.parametrize("name", builtin_names())
def test_shipped_scene_is_current(name):
    """tools/make_scenes.py writes it: run it after changing the vehicle or the bare scene."""
    assert register()
    assert scene_path(name).read_text() == scene_xml(name)


def test_shipped_scene_without_the_plugin_is_refused_by_mujoco_naming_it():
    code = ("import mujoco\ntry:\n    mujoco.MjModel.from_xml_path(%r)\nexcept ValueError as e:\n    print(e)\n"
            % str(scene_path("paper")))
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120).stdout
    assert "plugin trackforce.tracks not found" in out
    assert "trackforce.mj.plugin.register()" in scene_path("paper").read_text()


def test_vehicle_file_has_no_option():
    import xml.etree.ElementTree as ET

    for name in builtin_names():
        root = ET.parse(mjcf_root() / name / f"{name}.xml").getroot()
        assert root.find("option") is None, "a vehicle file must leave the options to its scene"


def test_declaration_is_read_from_the_model():
    model = mujoco.MjModel.from_xml_path(str(mjcf_root() / "paper" / "scene_bare.xml"))
    d = declare.read_vehicle(model)
    v = d.vehicle
    assert v.mass == 13200.0 and abs(v.yaw_inertia - 22325.0) < 1e-9
    assert v.right.wheel_x == (1.355, 0.688, 0.022, -0.645, -1.313)
    assert v.left.wheel_x == (1.425, 0.758, 0.092, -0.575, -1.243)
    assert (v.right.y, v.left.y) == (-1.12, 1.12)
    assert abs(v.shoe_length - 0.414) < 1e-12 and abs(v.shoe_width - 0.056) < 1e-12
    assert v.cells == (2, 2) and v.pretension == 7770.0 and v.cog_height == 1.028
    assert (v.right.approach_deg, v.right.departure_deg) == (21.5, 29.6)
    assert v.sensor == (-0.931, -0.625)
    assert abs(v.gravity - 9.81) < 1e-12
    assert (d.terrain.friction, d.terrain.shear_modulus, d.terrain.motion_resistance) == (0.9, 0.075, 0.0)


def test_model_without_vehicle_is_refused():
    model = mujoco.MjModel.from_xml_string("<mujoco><worldbody><body><freejoint/><geom size='1'/></body></worldbody></mujoco>")
    with pytest.raises(declare.DeclarationError, match="no trackforce vehicle"):
        Tracks(model)
