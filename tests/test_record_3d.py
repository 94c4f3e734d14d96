"""Recordings of the 3-D vehicle (MODEL.md section 13), read back from the .rrd: short runs on a
tilted plane and on the bumps hold the ground, the hull posed from its columns, the road wheels
at their deflections touching the ground, the arrows on it, and a follow view in 3-D."""

from __future__ import annotations

import math

import numpy as np
import pytest

rr = pytest.importorskip("rerun")
mujoco = pytest.importorskip("mujoco")

from record_data import Geometry, read_rrd, temporal  # noqa: E402

from trackforce.mj import ground  # noqa: E402
from trackforce.record import LOAD_SCALE, SHEAR_SCALE, blueprint, drawing3d, pose, write_rrd  # noqa: E402
from trackforce.scenario.runner import run_scenario  # noqa: E402
from trackforce.scenario.spec import GroundSpec, InitialState, InputProfile, Scenario, VehicleSpec  # noqa: E402

SIDES = ("right", "left")
GRADE, CROSS = 10.0, 5.0
TURN = InputProfile(time=np.array([0.0, 0.5, 2.0]), right=np.array([0.0, 2.0, 2.0]), left=np.array([0.0, 2.6, 2.6]))


def _record(scn, path, monkeypatch=None):
    result = run_scenario(scn)
    views = {}
    real = blueprint.blueprint

    def spy(vs, **kw):
        views["views"] = vs
        return real(vs, **kw)

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr("trackforce.record.rerun_log.blueprint", spy)
        write_rrd(result, path)
    return result, read_rrd(path), views["views"][0]


@pytest.fixture(scope="module")
def on_grade(tmp_path_factory):
    scn = Scenario(duration=1.5, input=TURN, vehicle=VehicleSpec(body="3d"),
                   ground=GroundSpec(grade_deg=GRADE, cross_slope_deg=CROSS))
    return _record(scn, tmp_path_factory.mktemp("rrd") / "grade.rrd")


@pytest.fixture(scope="module")
def on_bumps(tmp_path_factory):
    folder = tmp_path_factory.mktemp("bumps")
    spec = mujoco.MjSpec()
    ground.bumps(spec, length=16.0, width=8.0)
    (folder / "bumps.xml").write_text(spec.to_xml())
    speeds = InputProfile(time=np.array([0.0, 2.0]), right=np.array([3.0, 3.0]), left=np.array([3.0, 3.0]))
    scn = Scenario(duration=1.5, input=speeds, vehicle=VehicleSpec(body="3d"),
                   ground=GroundSpec(mjcf=str(folder / "bumps.xml")), initial=InitialState(x=-4.0, vx=3.0))
    return _record(scn, folder / "bumps.rrd")


def rows_at(result, times):
    """Indices of the result's rows at the logged times [ns]."""
    t = np.round(result.columns["t"] * 1e9).astype(np.int64)
    idx = np.searchsorted(t, times)
    assert np.array_equal(t[idx], times)
    return idx


def per_row(entities, entity, component):
    times, values = temporal(entities[entity], component)
    return times, np.array(values, dtype=np.float64)


def static(entities, entity, component):
    (batch,) = [b for b in entities[entity] if "sim_time" not in b.schema.names and component in b.schema.names]
    return np.array(batch.column(component).to_pylist()[0], dtype=np.float64)


def hull_pose(result, idx):
    c = result.columns
    return (np.column_stack([c["x"][idx], c["y"][idx], c["z"][idx]]),
            pose.rotations(c["yaw"][idx], c["pitch"][idx], c["roll"][idx]))


def to_world(origin, rot, points):
    return origin[:, None, :] + np.einsum("rij,rwj->rwi", rot, points)


def plane_normal():
    return ground.slope_frame(GRADE, CROSS)[:, 2]


@pytest.mark.parametrize("run", ["on_grade", "on_bumps"])
def test_the_hull_is_posed_from_its_columns(run, request):
    result, entities, _ = request.getfixturevalue(run)
    times, trans = per_row(entities, "/world/vehicle", "Transform3D:translation")
    idx = rows_at(result, times)
    origin, rot = hull_pose(result, idx)
    np.testing.assert_allclose(trans[:, 0], origin, atol=1e-5)
    _, quat = per_row(entities, "/world/vehicle", "Transform3D:quaternion")
    for (x, y, z, w), r in zip(quat[:, 0], rot):
        m = np.zeros(9)
        mujoco.mju_quat2Mat(m, np.array([w, x, y, z]))
        np.testing.assert_allclose(m.reshape(3, 3), r, atol=1e-6)
    assert times.size == 76                                        # 1.5 s at 50 Hz, and the last row
    if run == "on_grade":                                          # standing on the tilted plane
        assert math.degrees(math.acos(rot[-1][:, 2] @ plane_normal())) < 1.0


@pytest.mark.parametrize("run", ["on_grade", "on_bumps"])
def test_the_wheels_are_drawn_at_their_deflections(run, request):
    result, entities, _ = request.getfixturevalue(run)
    rest = np.array(result.geometry.gear3d.wheel_rest)
    moved = 0.0
    for k, side in enumerate(SIDES):
        times, centres = per_row(entities, f"/world/vehicle/wheels_{side}", "Cylinders3D:centers")
        idx = rows_at(result, times)
        deflection = np.column_stack([result.columns[f"deflection_{side}_{i}"][idx] for i in range(1, 6)])
        want = np.repeat(rest[None, 5 * k:5 * k + 5], idx.size, axis=0)
        want[:, :, 2] += deflection
        np.testing.assert_allclose(centres, want, atol=1e-6)
        moved = max(moved, np.abs(deflection).max())
        _, colors = temporal(entities[f"/world/vehicle/wheels_{side}"], "Cylinders3D:colors")
        alpha = np.array(colors) & 255
        touching = np.column_stack([result.columns[f"contact_{side}_{i}"][idx] for i in range(1, 6)]) > 0.5
        assert np.array_equal(alpha == 255, touching)               # a lifted wheel is a ghost
    assert moved > 0.01                                             # the suspension works in these runs


def _ground_check(run):
    """(distance above the ground [m], ground normal) of world points, for the run's ground."""
    if run == "on_grade":
        n = plane_normal()
        return lambda p: (p @ n, np.broadcast_to(n, p.shape))
    k = 2 * math.pi

    def bumps(p):
        x, y = p[..., 0], p[..., 1]
        z = 0.1 * np.sin(k * x) * np.sin(k * y)
        sx, sy = 0.1 * k * np.cos(k * x) * np.sin(k * y), 0.1 * k * np.sin(k * x) * np.cos(k * y)
        n = np.stack([-sx, -sy, np.ones_like(sx)], axis=-1)
        return p[..., 2] - z, n / np.linalg.norm(n, axis=-1, keepdims=True)
    return bumps


@pytest.mark.parametrize("run, tol, deep, angle", [("on_grade", 1e-5, 0.01, 1e-4), ("on_bumps", 4e-3, 0.02, 0.1)])
def test_loads_and_shear_arrows_sit_on_the_ground_under_touching_wheels(run, tol, deep, angle, request):
    """Each touching wheel's load arrow starts on the ground (a plane exactly, the bumps to the
    grid's error) r_w from the wheel's centre (MuJoCo's soft contacts sink a few millimetres, up
    to about a centimetre under the peak loads on the bumps), points along
    the ground's normal with the load's length; the shear arrow lies in the ground's tangent
    plane with the shoe force's length."""
    result, entities, _ = request.getfixturevalue(run)
    height = _ground_check(run)
    r_w = result.geometry.gear3d.wheel_radius
    checked = 0
    for side in SIDES:
        times, origins = per_row(entities, f"/world/vehicle/load/{side}", "Arrows3D:origins")
        idx = rows_at(result, times)
        origin, rot = hull_pose(result, idx)
        _, vectors = per_row(entities, f"/world/vehicle/load/{side}", "Arrows3D:vectors")
        _, centres = per_row(entities, f"/world/vehicle/wheels_{side}", "Cylinders3D:centers")
        _, shear_from = per_row(entities, f"/world/vehicle/shear/{side}", "Arrows3D:origins")
        _, shear = per_row(entities, f"/world/vehicle/shear/{side}", "Arrows3D:vectors")
        points, centres_w = to_world(origin, rot, origins), to_world(origin, rot, centres)
        vec = np.einsum("rij,rwj->rwi", rot, vectors)
        shear_w = np.einsum("rij,rwj->rwi", rot, shear)
        c = result.columns
        touch = np.column_stack([c[f"contact_{side}_{i}"][idx] for i in range(1, 6)]) > 0.5
        loads = np.column_stack([c[f"load_{side}_{i}"][idx] for i in range(1, 6)])
        q = np.hypot(np.column_stack([c[f"qx_{side}_{i}"][idx] for i in range(1, 6)]),
                     np.column_stack([c[f"qy_{side}_{i}"][idx] for i in range(1, 6)]))
        above, normal = height(points)
        assert np.abs(above[touch]).max() < tol
        gap = np.linalg.norm(centres_w - points, axis=-1)
        assert np.abs(gap[touch] - r_w).max() < deep
        np.testing.assert_allclose(np.linalg.norm(vec, axis=-1), loads * LOAD_SCALE, rtol=1e-5, atol=1e-6)
        cosine = np.einsum("rwi,rwi->rw", vec, normal)[touch] / np.linalg.norm(vec, axis=-1)[touch]
        assert np.arccos(np.clip(cosine, -1, 1)).max() < angle
        np.testing.assert_allclose(np.linalg.norm(shear_w, axis=-1), q * SHEAR_SCALE, rtol=1e-5, atol=1e-6)
        tangential = np.abs(np.einsum("rwi,rwi->rw", shear_w, normal))[touch]
        assert (tangential <= np.sin(angle) * np.linalg.norm(shear_w, axis=-1)[touch] + 1e-9).all()
        up = vectors[touch] / np.linalg.norm(vectors[touch], axis=-1, keepdims=True)   # the normal
        np.testing.assert_allclose((shear_from - origins)[touch], drawing3d.ARROW_LIFT * up, atol=1e-6)
        checked += touch.sum()
    assert checked > 200                                           # of 76 rows x 10 wheels


def test_the_ground_is_drawn(on_grade, on_bumps):
    _, grade, _ = on_grade
    vertices = static(grade, "/world/ground/floor", "Mesh3D:vertex_positions")
    np.testing.assert_allclose(vertices @ plane_normal(), 0.0, atol=1e-5)     # the tilted plane
    assert np.ptp(vertices[:, 0]) > 30.0 and np.ptp(vertices[:, 1]) > 30.0   # round the path, 15 m on
    lines = static(grade, "/world/ground/floor/grid", "LineStrips3D:strips")
    assert len(lines) > 60
    result, bumps, _ = on_bumps
    mesh = static(bumps, "/world/ground/bumps", "Mesh3D:vertex_positions")
    k = 2 * math.pi
    np.testing.assert_allclose(mesh[:, 2], 0.1 * np.sin(k * mesh[:, 0]) * np.sin(k * mesh[:, 1]), atol=1e-5)
    assert mesh[:, 0].min() == pytest.approx(-8.0) and mesh[:, 0].max() == pytest.approx(8.0)   # all of it
    assert len(mesh) == 321 * 161                                  # the field's every point (under the cap)


def test_a_large_heightfield_is_cropped_round_the_run_and_thinned():
    """The 60 x 20 m bumps at 5 cm (1201 x 401 points) round a 24 m run: 15 m on each side, every
    second point (10 cm), under MAX_HFIELD_VERTICES."""
    from trackforce.mj.ground_shapes import ground_of
    from trackforce.record import ground as drawn

    spec = mujoco.MjSpec()
    ground.bumps(spec)
    (g,) = ground_of(spec.compile()).geoms
    x, y, z = drawn.hfield_grid(g, (-25.0 - drawn.GROUND_MARGIN, -1.0 + drawn.GROUND_MARGIN, -drawn.GROUND_MARGIN,
                                     drawn.GROUND_MARGIN))
    assert x.min() == pytest.approx(-30.0) and x.max() == pytest.approx(14.0, abs=0.1)
    assert y.min() == pytest.approx(-10.0) and y.max() == pytest.approx(10.0)
    assert np.allclose(np.diff(x)[:-1], 0.1) and z.size <= drawn.MAX_HFIELD_VERTICES
    k = 2 * math.pi
    np.testing.assert_allclose(g.pos[2] + z, 0.1 * np.outer(np.sin(k * y), np.sin(k * x)), atol=1e-5)   # world z


def test_the_paths_run_on_the_ground(on_grade, on_bumps):
    for (result, entities, _), run in ((on_grade, "on_grade"), (on_bumps, "on_bumps")):
        height = _ground_check(run)
        for what in ("cog", "sensor"):
            strip = np.array(entities[f"/world/path/{what}"][0].column("LineStrips3D:strips").to_pylist()[0][0])
            above, _ = height(strip)
            assert np.abs(above - drawing3d.PATH_LIFT).max() < (1e-5 if run == "on_grade" else 6e-3), (run, what)


def test_the_follow_view_follows_in_3d(on_grade):
    result, _, view = on_grade
    h = result.geometry.cog_height
    assert view.base == pytest.approx(result.columns["z"][0] - h) and not view.grid
    assert view.eye == blueprint.EYE_3D
    layout = blueprint.blueprint([view])
    top, tabs = layout.root_container.contents
    follow = top.contents[1]
    eye = follow.properties["EyeControls3D"]
    assert eye.tracking_entity.as_arrow_array().to_pylist() == ["/world/vehicle/cog"]
    pos = np.array(eye.position.as_arrow_array().to_pylist()[0])
    d = blueprint.FOLLOW_DISTANCE * view.length
    assert pos[2] == pytest.approx(view.base + blueprint.EYE_3D[2] * d, rel=1e-6)
    assert [t.name for t in tabs.contents][-1] == "3-D body"


def test_the_columns_alone_draw_the_3d_paper_vehicle(on_grade, tmp_path):
    result, _, _ = on_grade
    entities = read_rrd(write_rrd(result.columns, tmp_path / "columns.rrd"))
    assert "/world/ground" not in " ".join(entities) and "/world/vehicle/noses" in entities
    times, centres = per_row(entities, "/world/vehicle/wheels_left", "Cylinders3D:centers")
    idx = rows_at(result, times)
    np.testing.assert_allclose(centres[:, 2, 2] - centres[0, 2, 2],
                               result.columns["deflection_left_3"][idx] - result.columns["deflection_left_3"][0], atol=1e-6)


def test_a_3d_geometry_needs_the_3d_columns(on_grade, tmp_path):
    result, _, _ = on_grade
    planar = {k: v for k, v in result.columns.items() if k not in ("z", "roll", "pitch")}
    with pytest.raises(ValueError, match=r"columns lack \['z', 'pitch', 'roll'\]"):
        write_rrd(planar, tmp_path / "x.rrd", geometry=result.geometry)
    assert list(tmp_path.iterdir()) == []


def test_a_planar_recording_has_no_3d_entities(tmp_path):
    from record_data import synthetic_columns

    entities = read_rrd(write_rrd(synthetic_columns(201), tmp_path / "p.rrd", geometry=Geometry()))
    assert not [e for e in entities if e.startswith("/world/ground") or e.endswith("/noses")]


def test_every_ground_kind_is_drawn_where_it_is(tmp_path):
    """The contact tests' scene (a tilted finite plane, a turned box on a static body, a sphere, a
    capsule, a cylinder, a mesh wedge, the bumps): each geom drawn at its place and size."""
    from test_record_contact import WEDGE, scene

    from trackforce.mj.ground_shapes import ground_of
    from trackforce.record import ground as drawn

    model = scene().compile()
    desc = ground_of(model)
    rec = rr.RecordingStream("trackforce")
    rec.save(tmp_path / "g.rrd")
    drawn.log_ground(rec, desc, (0.0, 120.0, -2.0, 2.0))
    rec.flush()
    rec.disconnect()
    entities = read_rrd(tmp_path / "g.rrd")
    geoms = {g.name: g for g in desc.geoms}
    plane = static(entities, "/world/ground/plane", "Mesh3D:vertex_positions")
    np.testing.assert_allclose((plane - geoms["plane"].pos) @ geoms["plane"].rot[:, 2], 0.0, atol=1e-5)
    local = (plane - geoms["plane"].pos) @ geoms["plane"].rot
    assert np.abs(local[:, :2]).max() == pytest.approx(5.0)           # a finite plane: its own size
    box = static(entities, "/world/ground/box", "Mesh3D:vertex_positions")
    g = geoms["box"]
    np.testing.assert_allclose(np.abs((box - g.pos) @ g.rot), np.tile([2.0, 1.0, 0.5], (24, 1)), atol=1e-5)
    wedge = static(entities, "/world/ground/wedge", "Mesh3D:vertex_positions")
    np.testing.assert_allclose(np.sort(wedge[:, 0]), np.sort(WEDGE[:, 0] + 100.0), atol=1e-5)
    np.testing.assert_allclose(static(entities, "/world/ground/rock", "Ellipsoids3D:half_sizes"), [[0.8] * 3])
    log = geoms["log"]
    start = static(entities, "/world/ground/log", "Capsules3D:translations")[0]
    np.testing.assert_allclose(start, log.pos - 1.5 * log.rot[:, 2], atol=1e-6)
    assert static(entities, "/world/ground/log", "Capsules3D:lengths")[0] == pytest.approx(3.0)
    assert static(entities, "/world/ground/drum", "Cylinders3D:lengths")[0] == pytest.approx(1.6)
    bumps = static(entities, "/world/ground/bumps", "Mesh3D:vertex_positions")
    assert bumps[:, 0].min() == pytest.approx(116.0) and bumps[:, 0].max() == pytest.approx(124.0)
    assert "/world/ground/sphere" not in entities                    # the free wheel is no ground


def test_a_scene_recording_of_a_3d_vehicle_in_a_loop(tmp_path):
    """Tracks on a 3-D vehicle with the plugin, ``geometries_of`` and ``SceneRecording``: the ground
    is drawn once, the vehicle under ``world/a`` with its wheels at their deflections."""
    import trackforce
    from trackforce.record import SceneRecording, geometries_of

    spec = mujoco.MjSpec()
    spec.option.timestep = 0.001
    spec.worldbody.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 0.05])
    trackforce.add_vehicle(spec, "paper", prefix="a/", body="3d")
    model = spec.compile()
    data = mujoco.MjData(model)
    tracks = trackforce.Tracks(model)
    geometries = geometries_of(tracks)
    assert geometries["a/"].gear3d is not None and geometries["a/"].ground is not None
    deflections = []
    with SceneRecording(tmp_path / "loop.rrd", geometries, log_rate=100.0) as rec:
        for n in range(301):
            data.ctrl[:] = 2.0 * min(1.0, data.time)
            row = tracks.outputs(data, "a/")
            rec.append_all(data.time, {"a/": row})
            deflections.append(row["deflection_right_1"])
            mujoco.mj_step(model, data)
    entities = read_rrd(tmp_path / "loop.rrd")
    assert [e for e in entities if e.startswith("/world/ground/")] == ["/world/ground/floor", "/world/ground/floor/grid"]
    times, centres = per_row(entities, "/world/a/wheels_right", "Cylinders3D:centers")
    rest = geometries["a/"].gear3d.wheel_rest[0][2]
    np.testing.assert_allclose(centres[:, 0, 2] - rest, np.array(deflections)[::10], atol=1e-6)
