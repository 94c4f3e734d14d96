"""Every built-in vehicle (``mjcf/<name>/``) tested the same way (issue 25, item 5).

Per vehicle: its files are what ``trackforce vehicle new`` writes from its table (where it has
one) and compile alone and beside another vehicle; the shoe loads sum to m g at rest and in a
turn; its static loads are MODEL.md section 8 computed here from its own declared table (the
3x3 suspension system solved with NumPy); a symmetric vehicle turns in mirror image; its example
manoeuvres (examples/vehicles/<name>_*.toml) run and pass their [expect]; the recording's
drawing has its declared sizes. The 3-D mode's checks of the same examples are the lead's.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import mujoco
import numpy as np
import pytest

import trackforce
from trackforce.cli import main
from trackforce.mj import declare
from trackforce.mj.geometry import vehicle_geometry
from trackforce.mj.vehicles import BUILTIN, builtin_names, mjcf_root, scene_path, vehicle_path
from trackforce.record import shapes
from trackforce.scenario.load import load_scenario
from trackforce.scenario.expect import evaluate
from trackforce.scenario.runner import run_scenario
from trackforce.mj.declare import read_vehicle
from trackforce.mj.scene import add_vehicle
from trackforce.mj.tracks import Tracks
from trackforce.physics.reference import normal_loads

ROOT = Path(__file__).resolve().parent.parent
NAMES = builtin_names()
EXAMPLES = ROOT / "examples" / "vehicles"


def _declared(name):
    model = mujoco.MjModel.from_xml_path(str(scene_path(name)))
    return model, declare.read_vehicle(model)


def test_the_library_is_installed():
    assert NAMES == tuple(BUILTIN) == ("paper", "m113", "ugv")


@pytest.mark.parametrize("name", NAMES)
def test_folder_is_what_vehicle_new_writes(name):
    """A vehicle with a table (mjcf/<name>/<name>.toml) ships the files the command writes from it."""
    table = mjcf_root() / name / f"{name}.toml"
    if not table.is_file():
        pytest.skip(f"{name} is written by hand (no table)")
    from trackforce.cli.vehicle import vehicle_files

    _, files = vehicle_files(table, name)
    for file in (f"{name}.xml", "scene.xml"):
        assert (mjcf_root() / name / file).read_text(encoding="utf-8") == files[file], file


@pytest.mark.parametrize("name", NAMES)
def test_compiles_alone_and_reads_its_declaration(name):
    model, d = _declared(name)
    v = d.vehicle
    assert model.nmeshvert == 0 and v.mass > 0 and v.right.n >= 2 and v.left.n >= 2
    assert v.right.y < 0 < v.left.y and v.cog_height >= 0
    root = mjcf_root() / name
    assert {"README.md", f"{name}.xml", "scene.xml"} <= {p.name for p in root.iterdir()}
    assert mujoco.MjSpec.from_file(str(vehicle_path(name))).option.timestep == 0.002   # no <option>


@pytest.mark.parametrize("name", NAMES)
def test_steps_in_a_scene_with_another_vehicle(name):
    other = "paper" if name != "paper" else "ugv"
    spec = mujoco.MjSpec()
    spec.option.timestep = min(float(mujoco.MjModel.from_xml_path(str(scene_path(n))).opt.timestep)
                               for n in (name, other))
    spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 0.05])
    trackforce.add_vehicle(spec, name, prefix="a/", pos=(0.0, 0.0))
    trackforce.add_vehicle(spec, other, prefix="b/", pos=(0.0, 12.0), yaw_deg=90.0)
    model = spec.compile()
    data = mujoco.MjData(model)
    for p in ("a/", "b/"):
        data.ctrl[model.actuator(p + "track_right").id] = 0.5
        data.ctrl[model.actuator(p + "track_left").id] = 0.5
    mujoco.mj_step(model, data, nstep=round(1.0 / model.opt.timestep))
    assert all(w.number == 0 for w in data.warning)
    tracks = trackforce.Tracks(model)
    a, b = tracks.outputs(data, "a/"), tracks.outputs(data, "b/")
    assert a["x"] > 0.2 and abs(a["y"]) < 0.05            # each went its own way at 0.5 m/s
    assert b["y"] > 12.2 and abs(b["x"]) < 0.05
    assert a["status"] == b["status"] == 0


def _example(name, kind):
    return load_scenario(EXAMPLES / f"{name}_{kind}.toml")


@pytest.fixture(scope="module")
def turns():
    """name -> the columns of its step steer at its own defaults."""
    return {name: run_scenario(_example(name, "step_steer")).columns for name in NAMES}


@pytest.mark.parametrize("name", NAMES)
def test_loads_sum_to_m_g_at_rest_and_in_a_turn(name, turns):
    _, d = _declared(name)
    v = d.vehicle
    c = turns[name]
    total = sum(c[f"load_{side}_{i}"] for side, tr in (("right", v.right), ("left", v.left)) for i in range(1, tr.n + 1))
    np.testing.assert_allclose(total, v.mass * v.gravity, rtol=1e-9)
    assert abs(c["omega"][-1]) > 0.2 and c["speed"][-1] > 0.3    # it was turning


def static_loads(v) -> np.ndarray:
    """MODEL.md section 8 at rest (a = 0, F_j = 0): Eq. 19, the tension pulls t = Tp sin(theta)
    on the end wheels (Eqs. 40-43) and the 3x3 system of Eqs. 44-54, solved here; right then left."""
    m, g, tracks = v.mass, v.gravity, (v.right, v.left)
    b = v.left.y - v.right.y
    l_share = (v.left.y / b, -v.right.y / b)              # L2/B for track 1, L1/B for track 2
    ps = [np.full(tr.n, m * g * share / tr.n) for tr, share in zip(tracks, l_share)]
    pulls = [(v.pretension * math.sin(math.radians(tr.approach_deg)),
              v.pretension * math.sin(math.radians(tr.departure_deg))) for tr in tracks]
    lg = 0.3                                              # any L_G: the loads do not depend on it
    lev = [lg - np.asarray(tr.wheel_x) for tr in tracks]
    a = np.array([[lev[0].sum(), tracks[0].n, 0.0],
                  [lev[1].sum(), 0.0, tracks[1].n],
                  [(lev[0] ** 2).sum() + (lev[1] ** 2).sum(), lev[0].sum(), lev[1].sum()]])
    rhs = np.array([m * g * l_share[0] - ps[0].sum() + sum(pulls[0]),
                    m * g * l_share[1] - ps[1].sum() + sum(pulls[1]),
                    m * g * lg - sum((p * L).sum() for p, L in zip(ps, lev))
                    + sum(t1 * L[0] + tn * L[-1] for (t1, tn), L in zip(pulls, lev))])
    gamma, g1, g2 = np.linalg.solve(a, rhs)
    out = []
    for j, (tr, p, (t1, tn), L) in enumerate(zip(tracks, ps, pulls, lev)):
        delta = gamma * L + (g1, g2)[j]
        delta[0] -= t1
        delta[-1] -= tn
        out.append(p + delta)
    return np.concatenate(out)


@pytest.mark.parametrize("name", NAMES)
def test_static_loads_are_the_closed_form(name):
    _, d = _declared(name)
    v = d.vehicle
    expected = static_loads(v)
    assert np.all(expected > 0), "a library vehicle stands on all its wheels"
    scn = _example(name, "straight")
    cols = run_scenario(dataclasses.replace(scn, duration=0.01)).columns
    got = np.array([cols[f"load_{side}_{i}"][0] for side, tr in (("right", v.right), ("left", v.left))
                    for i in range(1, tr.n + 1)])
    np.testing.assert_allclose(got, expected, rtol=1e-9)
    np.testing.assert_allclose(expected.sum(), v.mass * v.gravity, rtol=1e-12)


def _symmetric(v) -> bool:
    r, l = v.right, v.left
    return (r.wheel_x == l.wheel_x and math.isclose(-r.y, l.y) and r.approach_deg == l.approach_deg
            and r.departure_deg == l.departure_deg and v.sensor[1] == 0.0)


@pytest.mark.parametrize("name", NAMES)
def test_a_symmetric_vehicle_turns_in_mirror_image(name):
    _, d = _declared(name)
    if not _symmetric(d.vehicle):
        pytest.skip(f"{name} is not symmetric (its tracks' wheels or lines differ)")
    scn = _example(name, "step_steer")
    inp = scn.input
    mirror = dataclasses.replace(scn, input=dataclasses.replace(inp, right=inp.left, left=inp.right))
    a, b = run_scenario(scn).columns, run_scenario(mirror).columns
    for col in ("x", "vx", "speed"):
        np.testing.assert_allclose(a[col], b[col], rtol=1e-9, atol=1e-12)
    for col in ("y", "yaw", "vy", "omega"):
        np.testing.assert_allclose(a[col], -b[col], rtol=1e-9, atol=1e-12)
    for i in range(1, d.vehicle.right.n + 1):
        np.testing.assert_allclose(a[f"load_right_{i}"], b[f"load_left_{i}"], rtol=1e-9)


@pytest.mark.parametrize("name", NAMES)
def test_example_manoeuvres_run_and_pass(name, tmp_path):
    paths = sorted(EXAMPLES.glob(f"{name}_*.toml"))
    assert {p.stem.removeprefix(f"{name}_") for p in paths} >= {"straight", "step_steer", "pivot"}
    for path in paths:
        assert load_scenario(path).expect.final, f"{path.name} has no [expect.final]"
        assert main(["run", str(path), "-q", "--csv", str(tmp_path / f"{path.stem}.csv")]) == 0, path.name


@pytest.mark.parametrize("name", NAMES)
def test_example_manoeuvres_hold_on_the_3d_hull(name):
    """Issue 25 item 5: the vehicle's manoeuvres hold on both body modes (MODEL.md section 13)."""
    for path in sorted(EXAMPLES.glob(f"{name}_*.toml")):
        scn = load_scenario(path)
        scn = dataclasses.replace(scn, vehicle=dataclasses.replace(scn.vehicle, body="3d"))
        result = run_scenario(scn)
        assert evaluate(scn.expect, result.stats) == [], path.name


@pytest.mark.parametrize("name", NAMES)
def test_at_rest_on_the_3d_hull_the_loads_are_section_8s(name):
    """The 3-D hull of each vehicle settles on its springs with MODEL.md section 8's loads (the
    spring references are set for them) within 1 %, summing to m g."""
    spec = mujoco.MjSpec()
    spec.option.timestep = 2.5e-4 if name == "ugv" else 1e-3
    spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 0.05])
    add_vehicle(spec, name, prefix="a/", body="3d")
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_step(model, data, nstep=int(round(2.0 / model.opt.timestep)))
    tracks = Tracks(model)
    out = tracks.outputs(data, "a/")
    v = read_vehicle(model, "a/").vehicle
    loads = np.array([out[f"load_right_{i}"] for i in range(1, v.right.n + 1)] +
                     [out[f"load_left_{i}"] for i in range(1, v.left.n + 1)])
    np.testing.assert_allclose(loads, np.concatenate(normal_loads(v, 0.0, 0.0, (0.0, 0.0)).P), rtol=0.01)
    assert loads.sum() == pytest.approx(v.mass * v.gravity, rel=5e-4)     # 2 s after release: settled to 1e-4


@pytest.mark.parametrize("name", NAMES)
def test_the_recording_draws_it_at_scale(name):
    model, d = _declared(name)
    geo = vehicle_geometry(model, d)
    box = model.geom_size[model.geom("hull_collision").id]
    np.testing.assert_allclose(geo.hull_size, 2 * box)
    center, half = shapes.hull_box(geo)
    assert half[0] == pytest.approx(box[0])                  # the drawn hull is the declared length
    for side, tr in (("right", d.vehicle.right), ("left", d.vehicle.left)):
        g = shapes.gear(geo, side)
        np.testing.assert_allclose(g.wheel_x, tr.wheel_x)
        assert g.ground == pytest.approx(-d.vehicle.cog_height)
        assert g.loop[:, 1].min() == pytest.approx(g.ground + 0.5 * g.belt_thickness, abs=1e-3)   # on the ground
        if geo.track_ends is not None:                       # the loop round the declared end wheels
            xf, _, rf, xr, _, rr = geo.track_ends
            assert g.loop[:, 0].max() == pytest.approx(xf + rf + 0.5 * g.belt_thickness, abs=2e-3)
            assert g.loop[:, 0].min() == pytest.approx(xr - rr - 0.5 * g.belt_thickness, abs=2e-3)
        length = g.loop[:, 0].max() - g.loop[:, 0].min()
        assert 0.5 * geo.hull_size[0] < length < 1.6 * geo.hull_size[0]


@pytest.mark.parametrize("name", NAMES)
def test_readme_has_sources_parameters_and_licence(name):
    text = (mjcf_root() / name / "README.md").read_text(encoding="utf-8")
    for part in ("## Parameters", "| parameter |", "Licence", "declared as"):
        assert part in text, f"{name}/README.md lacks {part!r}"
    assert (mjcf_root() / name / f"{name}.png").is_file(), "a picture from the rerun viewer"
