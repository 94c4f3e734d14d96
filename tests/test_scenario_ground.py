"""Scenario keys of the 3-D body and its [ground] (SCENARIO.md; MODEL.md section 13): what the
loader refuses, what the build makes of them, and `trackforce check` / `run` on them."""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np
import pytest

from test_body3d import H, M, G, TABLE1_REST, wheel_loads
from trackforce.cli import main
from trackforce.mj import ground
from trackforce.scenario import runner
from trackforce.scenario.load import load_scenario
from trackforce.scenario.spec import ScenarioError

INPUT = "[input]\ntime = [0.0]\nright = [0.0]\nleft = [0.0]\n"
HEAD = "[run]\nduration = 1.0\n"
BODY = '[vehicle]\nbody = "3d"\n'


def write(folder: Path, text: str, name: str = "s.toml") -> Path:
    path = folder / name
    path.write_text(text)
    return path


def bad(folder, text, fragment, name="s.toml"):
    path = write(folder, text, name)
    with pytest.raises(ScenarioError) as err:
        runner.prepare(load_scenario(path))
    message = str(err.value)
    assert str(path) in message and fragment in message, message
    assert len(message.splitlines()) <= 3
    return message


@pytest.mark.parametrize("text, fragment", [
    (HEAD + '[vehicle]\nbody = "3D"\n' + INPUT, "[vehicle] body: must be one of 'planar', '3d', got '3D'; did you mean '3d'?"),
    (HEAD + "[vehicle]\nsuspension_travel = 0.2\n" + INPUT, '[vehicle] suspension_travel: applies to body = "3d" only'),
    (HEAD + BODY + "suspension_stiffness = -1.0\n" + INPUT, "[vehicle] suspension_stiffness: must be > 0, got -1"),
    (HEAD + BODY + "wheel_mass = 1e6\n" + INPUT, "[vehicle] wheel_mass: must be <= 1e5 kg"),
    (HEAD + "[ground]\ngrade_deg = 10\n" + INPUT, 'ground: needs [vehicle] body = "3d": the planar mode assumes flat'),
    (HEAD + BODY + "[ground]\ngrade_deg = 61\n" + INPUT, "[ground] grade_deg: must be between -60 and 60 deg"),
    (HEAD + BODY + "[ground]\ncross_slope_deg = -75\n" + INPUT, "[ground] cross_slope_deg: must be between -60 and 60 deg"),
    (HEAD + BODY + '[ground]\nmjcf = "nothere.xml"\n' + INPUT, "[ground] mjcf: no such file:"),
    (HEAD + BODY + '[ground]\nmjcf = "g.xml"\ngrade_deg = 5\n' + INPUT, "[ground] mjcf: give either mjcf or grade_deg"),
    (HEAD + BODY + "[ground]\ngrad_deg = 5\n" + INPUT, "[ground] grad_deg: unknown key 'grad_deg'; did you mean 'grade_deg'?"),
    (HEAD + BODY + "[ground.terrain.floor]\nfriction = 7\n" + INPUT, "[ground.terrain.floor] friction: must be <= 5"),
    (HEAD + BODY + "[ground.terrain.floor]\nfrictio = 0.5\n" + INPUT, "[ground.terrain.floor] frictio: unknown key 'frictio'; did you mean 'friction'?"),
    (HEAD + BODY + "[ground.terrain.rock]\nfriction = 0.5\n" + INPUT, "[ground.terrain] rock: no ground geom named 'rock'"),
])
def test_bad_keys_are_one_line_errors(tmp_path, text, fragment):
    write(tmp_path, "<mujoco><worldbody><geom name='g' type='plane' size='0 0 1'/></worldbody></mujoco>", "g.xml")
    bad(tmp_path, text, fragment)


def test_a_bad_or_coarse_ground_file_is_refused(tmp_path):
    write(tmp_path, "<mujoco><worldbody><geom type='nonsense'/></worldbody></mujoco>", "broken.xml")
    bad(tmp_path, HEAD + BODY + '[ground]\nmjcf = "broken.xml"\n' + INPUT, "[ground] mjcf: cannot load MJCF")
    write(tmp_path, "<mujoco><asset><hfield name='h' nrow='11' ncol='11' size='5 5 0.2 0.1'/></asset>"
                    "<worldbody><geom name='hf' type='hfield' hfield='h'/></worldbody></mujoco>", "coarse.xml")
    bad(tmp_path, HEAD + BODY + '[ground]\nmjcf = "coarse.xml"\n' + INPUT,
        "heightfield 'hf': cells of 1 x 1 m are coarser than the road wheel (r_w = 0.3 m)")


def test_the_3d_body_with_its_running_gear(tmp_path):
    path = write(tmp_path, HEAD + BODY + "suspension_stiffness = 4e5\nsuspension_damping = 2.5e4\n"
                                         "suspension_travel = 0.12\nwheel_mass = 100\n"
                                         "[initial]\nx = 3.0\ny = -2.0\nyaw_deg = 30\nvx = 2.0\nomega = 0.1\n" + INPUT)
    prep = runner.prepare(load_scenario(path))
    model, data, decl = prep.model, prep.data, prep.decl
    b = decl.body3d
    assert decl.body == "3d" and (b.stiffness, b.damping, b.travel, b.wheel_mass) == (4e5, 2.5e4, 0.12, 100.0)
    assert model.body_subtreemass[decl.hull] == pytest.approx(M)
    q = data.qpos[list(b.free_qpos)]
    assert np.allclose(q[:3], (3.0, -2.0, H)) and np.allclose(q[3:], (math.cos(math.pi / 12), 0, 0, math.sin(math.pi / 12)))
    v = data.qvel[list(b.free_dof)]
    assert np.allclose(v, (2.0 * math.cos(math.pi / 6), 2.0 * math.sin(math.pi / 6), 0, 0, 0, 0.1))
    assert model.nplugin == 1          # its force stage: the engine plugin, as for the planar hull


def test_at_rest_in_its_scenario_the_wheels_carry_section_8s_loads(tmp_path):
    prep = runner.prepare(load_scenario(write(tmp_path, HEAD + BODY + "[initial]\nx = -4.0\n" + INPUT)))
    data = prep.data
    mujoco.mj_step(prep.model, data, nstep=1500)          # with its force stage: the pulls are its own
    loads = wheel_loads(prep.model, data, prep.decl)
    assert np.max(np.abs(loads / np.array(TABLE1_REST * 2) - 1.0)) < 0.005
    assert loads.sum() == pytest.approx(M * G, rel=1e-5)


@pytest.mark.parametrize("grade, cross, yaw", [(20.0, 0.0, 0.0), (-10.0, 15.0, 40.0)])
def test_on_a_tilted_ground_the_hull_stands_aligned(tmp_path, grade, cross, yaw):
    path = write(tmp_path, HEAD + BODY + f"[ground]\ngrade_deg = {grade}\ncross_slope_deg = {cross}\n"
                                         f"[initial]\nx = 5.0\ny = 2.0\nyaw_deg = {yaw}\n" + INPUT)
    prep = runner.prepare(load_scenario(path))
    data, hull = prep.data, prep.decl.hull
    n = ground.slope_frame(grade, cross)[:, 2]
    axes = data.xmat[hull].reshape(3, 3)
    assert np.allclose(axes[:, 2], n, atol=1e-5)    # the plane as saved: its quaternion to 6 digits
    assert math.degrees(math.atan2(axes[1, 0], axes[0, 0])) == pytest.approx(yaw, abs=1e-9)   # heading from above
    centre = data.xpos[hull]
    plane = 5.0 * math.tan(math.radians(grade)) + 2.0 * math.tan(math.radians(cross))
    assert np.allclose(centre[:2], (5.0, 2.0)) and centre[2] > plane
    assert float((centre - [5.0, 2.0, plane]) @ n) == pytest.approx(H, abs=1e-4)
    mujoco.mj_forward(prep.model, data)
    assert min([c.dist for c in data.contact[:data.ncon]] + [0.0]) > -1e-5     # the spheres touch, no deeper


def test_a_ground_file_with_assets_and_its_own_terrains(tmp_path):
    from PIL import Image

    (tmp_path / "grounds" / "tex").mkdir(parents=True)
    Image.fromarray((np.random.default_rng(0).random((81, 81)) * 40).astype(np.uint8)).save(tmp_path / "grounds" / "tex" / "h.png")
    write(tmp_path / "grounds", "<mujoco><compiler assetdir='tex'/><asset><hfield name='h' file='h.png' "
                                "size='10 10 0.1 0.1'/></asset><worldbody><geom name='bumps' type='hfield' "
                                "hfield='h'/><geom name='kerb' type='box' size='1 3 0.1' pos='20 0 0.1'/></worldbody>"
                                "<custom><numeric name='tf_ground_kerb' data='0.6 0.02 0.01'/></custom></mujoco>", "g.xml")
    path = write(tmp_path, HEAD + BODY + '[terrain]\nfriction = 0.8\n[ground]\nmjcf = "grounds/g.xml"\n'
                                         "[ground.terrain.bumps]\nshear_modulus = 0.05\n"
                                         "[ground.terrain.kerb]\nfriction = 0.7\n" + INPUT)
    prep = runner.prepare(load_scenario(path))
    model = prep.model
    assert model.nhfield == 1 and mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "floor") < 0   # replaced
    terrains = ground.terrains(model)
    bumps, kerb = model.geom("bumps").id, model.geom("kerb").id
    assert (terrains[bumps].friction, terrains[bumps].shear_modulus, terrains[bumps].motion_resistance) == (0.8, 0.05, 0.0)
    assert (terrains[kerb].friction, terrains[kerb].shear_modulus, terrains[kerb].motion_resistance) == (0.7, 0.02, 0.01)
    mujoco.mj_forward(model, prep.data)
    assert min([c.dist for c in prep.data.contact[:prep.data.ncon]] + [0.0]) > -1e-4   # placed on the bumps


def test_check_passes_and_run_writes_the_3d_columns(tmp_path, capsys):
    path = write(tmp_path, HEAD + BODY + "[ground]\ngrade_deg = 10\n" + INPUT)
    assert main(["check", str(path)]) == 0
    out, err = capsys.readouterr()
    assert out == f"{path}: ok\n" and err == ""
    csv = tmp_path / "out.csv"
    assert main(["run", str(path), "--csv", str(csv)]) == 0
    header = csv.read_text().splitlines()[0].split(",")
    assert {"z", "roll", "pitch", "vz", "contact_right_1", "deflection_left_5"} <= set(header), header


def test_bumps_are_the_documented_heightfield():
    spec = mujoco.MjSpec()
    geom = ground.bumps(spec, length=8.0, width=4.0, cell=0.05)
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    assert ground.coarse_heightfields(model, 0.05) == [] and ground.coarse_heightfields(model, 0.04) != []
    for x, y in ((0.25, 0.25), (0.25, -0.25), (1.1, 0.6), (0.0, 1.3)):
        want = 0.1 * math.sin(2 * math.pi * x) * math.sin(2 * math.pi * y)
        assert ground.height(model, data, x, y) == pytest.approx(want, abs=2e-3), (x, y)
    assert geom.name == "bumps"


def test_a_saved_3d_model_runs_as_saved(tmp_path):
    import warnings

    from trackforce.mj.scene import add_vehicle

    spec = mujoco.MjSpec()
    spec.option.timestep = 0.001
    spec.worldbody.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 0.05])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")          # MuJoCo's note on the empty prefix
        add_vehicle(spec, "paper", body="3d", plugin=False)
        write(tmp_path, spec.to_xml(), "saved.xml")
    model = '[vehicle]\nmodel = "saved.xml"\n'
    prep = runner.prepare(load_scenario(write(tmp_path, HEAD + model + 'body = "3d"\n[output]\nsensor = [1.0, 0.5]\n' + INPUT)))
    assert prep.decl.body == "3d" and prep.decl.vehicle.sensor == (1.0, 0.5)
    assert prep.model.body_subtreemass[prep.decl.hull] == pytest.approx(M)
    bad(tmp_path, HEAD + model + INPUT, '[vehicle] body: ')
    bad(tmp_path, HEAD + model + 'body = "3d"\nmass = 1e4\n' + INPUT, "[vehicle] mass: ")
