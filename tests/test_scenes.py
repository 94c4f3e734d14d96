"""Menagerie-style: every shipped scene compiles, steps with trackforce forces, and MuJoCo
raises no warning."""

import mujoco
import numpy as np
import pytest

from trackforce.mj import declare
from trackforce.mj.debug import Driver
from trackforce.mj.plugin import attach
from trackforce.mj.tracks import Tracks
from trackforce.mj.vehicles import builtin_names, mjcf_root

SCENES = sorted(mjcf_root().glob("*/scene*.xml"))


def test_there_is_a_scene_per_vehicle():
    assert builtin_names() == ("paper", "m113", "ugv")
    assert {p.parent.name for p in SCENES} >= set(builtin_names())


@pytest.mark.parametrize("path", SCENES, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_scene_steps_without_warnings(path):
    spec = mujoco.MjSpec.from_file(str(path))
    attach(spec, "", plugin=False)             # the debug path: the same force stage as the plugin's
    model = spec.compile()
    data = mujoco.MjData(model)
    data.ctrl[:] = 2.0
    Driver(model).step(data, nstep=round(0.5 / model.opt.timestep))   # half a second at the scene's own step
    assert all(w.number == 0 for w in data.warning), [(i, w.number) for i, w in enumerate(data.warning)]
    assert np.all(np.isfinite(data.qpos)) and data.qpos[0] > 0.4
    assert data.ncon == 0  # the hull rides above the floor


def test_vehicle_file_has_no_option():
    import xml.etree.ElementTree as ET

    for name in builtin_names():
        root = ET.parse(mjcf_root() / name / f"{name}.xml").getroot()
        assert root.find("option") is None, "a vehicle file must leave the options to its scene"


def test_declaration_is_read_from_the_model():
    model = mujoco.MjModel.from_xml_path(str(mjcf_root() / "paper" / "scene.xml"))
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
