"""The planar vehicle knows when it is out of its depth (issue 24, item 6; ``mj.plugin.uneven``),
and a 3-D hull is refused in a model whose flags take away what it stands on (item 2).

A planar hull that touches a slope (a contact normal within 45 deg of vertical) or a step (an
obstacle whose top is below its CoG) reports Status.UNEVEN (forces still applied) in the sensor,
``status``, ``Tracks.outputs`` and ``trackforce run``, and MuJoCo's log says so once; a wall
taller than the CoG does not."""

from __future__ import annotations

import math
import subprocess
import sys
import warnings
from pathlib import Path

import mujoco
import numpy as np
import pytest

from trackforce.mj import mujoco_warnings
from trackforce.mj.plugin import Status, register, status, status_code
from trackforce.mj.plugin.report import uneven_contact_text
from trackforce.mj.scene import add_vehicle
from trackforce.mj.tracks import Tracks
from trackforce.mj.vehicles import vehicle_path

ROOT = Path(__file__).resolve().parent.parent
RAMP_START = 4.0       # m: where the 10 deg ramp leaves the ground; the hull's front edge, 2.6 m ahead of
# the CoG and 0.45 m up, meets it 0.45 / tan 10 deg = 2.55 m further on: the CoG at x = 3.95 m


def _ramp_geom(grade_deg: float = 10.0, start: float = RAMP_START) -> dict:
    """A box whose top face rises at ``grade_deg`` from the ground at x = ``start``."""
    th = -math.radians(grade_deg)
    half_length, half_height = 10.0, 0.5
    normal = np.array([math.sin(th), 0.0, math.cos(th)])
    along = np.array([math.cos(th), 0.0, -math.sin(th)])
    centre = np.array([start, 0.0, 0.0]) - half_height * normal + half_length * along
    return dict(type=mujoco.mjtGeom.mjGEOM_BOX, size=[half_length, 4.0, half_height], pos=centre,
                quat=[math.cos(th / 2), 0.0, math.sin(th / 2), 0.0])


def _model(obstacle: str | None, body: str = "planar", flags: int = 0) -> mujoco.MjModel:
    spec = mujoco.MjSpec()
    spec.option.timestep = 0.001
    spec.option.disableflags |= flags
    spec.worldbody.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 0.05])
    if obstacle == "ramp":
        spec.worldbody.add_geom(name="ramp", **_ramp_geom())
    elif obstacle == "wall":              # a vertical face at x = 6 m, 4 m tall: the hull meets it head on
        spec.worldbody.add_geom(name="wall", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.5, 4.0, 2.0], pos=[6.5, 0.0, 2.0])
    elif obstacle == "step":              # 0.6 m at x = 6 m: above the hull's 0.45 m clearance, below its 1.028 m CoG
        spec.worldbody.add_geom(name="step", type=mujoco.mjtGeom.mjGEOM_BOX, size=[3.0, 4.0, 0.3], pos=[9.0, 0.0, 0.3])
    elif obstacle == "crate":             # a free 1.5 m, 400 kg crate at x = 6 m: taller than the CoG, shoved aside
        crate = spec.worldbody.add_body(name="crate", pos=[6.0 + 2.6 + 0.75, 0.8, 0.75])
        crate.add_freejoint()
        crate.add_geom(name="crate", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.75, 0.75, 0.75], mass=400.0)
    add_vehicle(spec, "paper", prefix="a/", history=1.0, body=body)
    return spec.compile()


def _drive(model, data, steps: int) -> np.ndarray:
    """Both tracks up to 3 m/s over 1 s; the status after each step."""
    codes = np.empty(steps, dtype=int)
    for k in range(steps):
        data.ctrl[:] = 3.0 * min(1.0, data.time)
        mujoco.mj_step(model, data)
        codes[k] = status_code(model, data, "a/")
    return codes


@pytest.fixture(scope="module", autouse=True)
def registered():
    assert register()


def test_a_planar_hull_on_a_ramp_says_so_once_and_keeps_its_forces():
    model = _model("ramp")
    data = mujoco.MjData(model)
    with mujoco_warnings.recording() as seen:
        codes = _drive(model, data, 3000)
    uneven = np.flatnonzero(codes == Status.UNEVEN)
    assert len(uneven) > 0 and set(codes[:uneven[0]]) == {Status.OK}       # OK until the hull meets the ramp
    assert np.all(codes[uneven[0]:] == Status.UNEVEN)                       # and stuck against it from then on
    assert 3.8 < data.qpos[0] < 4.1                                          # the wall the issue names, at x = 3.95 m
    sid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SENSOR, "a/tf_outputs")
    assert data.sensordata[model.sensor_adr[sid] + model.sensor_dim[sid] - 1] == Status.UNEVEN
    said = [m for m in seen if "slope or a step" in m]
    assert len(said) == 1 and 'body="3d"' in said[0]                        # MuJoCo's log: once, not per step
    text = status(model, data, "a/")
    assert text.startswith("a/tf_plugin: UNEVEN: ") and "'ramp'" in text and 'body="3d"' in text
    first = float(text.split("first at t = ")[1].split(" s")[0])
    assert first == pytest.approx((uneven[0] + 1) * 1e-3, abs=1.5e-3)
    force_body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "a/tf_force")
    assert abs(data.xfrc_applied[force_body, 0]) > 1e3                      # the tracks still push (forces applied)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        tracks = Tracks(model)
        rows = [tracks.outputs(data, "a/") for _ in range(3)]
    assert [r["status"] for r in rows] == [Status.UNEVEN] * 3 and math.isfinite(rows[0]["force_right"])
    assert len(caught) == 1 and 'body="3d"' in str(caught[0].message)      # Tracks: once per vehicle
    mujoco.mj_resetData(model, data)
    assert uneven_contact_text(model, data, "a/") == ""                     # a reset forgets it


def test_a_step_below_the_cog_is_one_the_planar_hull_cannot_climb():
    model = _model("step")
    data = mujoco.MjData(model)
    with mujoco_warnings.recording():
        codes = _drive(model, data, 3000)
    assert codes[0] == Status.OK and codes[-1] == Status.UNEVEN
    assert data.qpos[0] == pytest.approx(6.0 - 2.6, abs=0.05)              # its front face against the step's
    assert {abs(data.contact[i].frame[0]) for i in range(data.ncon)} == {1.0}  # horizontal normals: a step, not a slope
    assert "'step'" in status(model, data, "a/")


@pytest.mark.parametrize("obstacle", [None, "wall", "crate"])
def test_flat_ground_a_wall_and_a_tall_crate_are_no_slope(obstacle):
    model = _model(obstacle)
    data = mujoco.MjData(model)
    codes = _drive(model, data, 3000)
    assert set(codes) == {Status.OK}
    if obstacle == "wall":
        assert data.ncon > 0 and data.qpos[0] < 3.5                        # it did meet the wall
    if obstacle == "crate":
        crate = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "crate")
        assert data.xpos[crate, 0] > 6.0 + 2.6 + 0.75 + 0.3                 # it did shove the crate
    assert uneven_contact_text(model, data, "a/") == ""


@pytest.mark.parametrize("flag", ["contact", "constraint", "spring", "damper"])
def test_a_3d_hull_without_what_it_stands_on_is_refused_naming_the_flag(flag):
    bit = int(getattr(mujoco.mjtDisableBit, f"mjDSBL_{flag.upper()}"))
    model = _model(None, body="3d", flags=bit)
    data = mujoco.MjData(model)
    _drive(model, data, 5)
    assert status_code(model, data, "a/") == Status.SKIPPED
    assert f'{flag}="disable"' in status(model, data, "a/")
    force_body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "a/tf_force")
    assert not np.any(data.xfrc_applied[force_body])
    planar = _model(None, flags=bit)                    # the planar hull needs none of them
    pdata = mujoco.MjData(planar)
    assert set(_drive(planar, pdata, 5)) == {Status.OK}


def test_trackforce_run_notes_the_slope_once(tmp_path):
    """A vehicle file whose world holds a ramp (attached with the vehicle): the run goes on (exit 0)
    and says once where the hull met it and that the 3-D body would climb it."""
    text = vehicle_path("paper").read_text()
    ramp = _ramp_geom(start=4.0)
    pos, quat, size = (" ".join(f"{v:.9g}" for v in ramp[k]) for k in ("pos", "quat", "size"))
    text = text.replace("<worldbody>", f'<worldbody>\n    <geom name="ramp" type="box" size="{size}" pos="{pos}" '
                                       f'quat="{quat}" contype="1" conaffinity="1"/>', 1)
    (tmp_path / "ramped.xml").write_text(text)
    (tmp_path / "ramp.toml").write_text('[run]\nduration = 3.0\n[vehicle]\nmodel = "ramped.xml"\n'
                                        '[input]\ntime = [0.0, 1.0]\nright = [0.0, 3.0]\nleft = [0.0, 3.0]\n')
    res = subprocess.run([sys.executable, "-m", "trackforce.cli", "run", "ramp.toml", "--csv", "out.csv"],
                         cwd=tmp_path, capture_output=True, text=True, timeout=600,
                         env={"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin"})
    assert res.returncode == 0, res.stderr
    notes = [line for line in res.stderr.splitlines() if "slope" in line or "level" in line]
    assert len(notes) == 1 and "'ramp'" in notes[0] and 'body = "3d"' in notes[0], res.stderr
    status_column = np.genfromtxt(tmp_path / "out.csv", delimiter=",", names=True)["status"]
    assert status_column[0] == Status.OK and status_column[-1] == Status.UNEVEN
