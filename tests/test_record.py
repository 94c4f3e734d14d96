"""trackforce.record: the .rrd file read back holds the run's columns exactly, and the 3-D data."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

rr = pytest.importorskip("rerun")

from trackforce.record import LOAD_SCALE, SHEAR_SCALE, Recording, SceneRecording, write_rrd  # noqa: E402
from trackforce.record import blueprint, drawing, rerun_log  # noqa: E402

from record_data import (N_WHEELS, Geometry, read_rrd, scalars, synthetic_columns,  # noqa: E402
                         synthetic_result, temporal)


@pytest.fixture(scope="module")
def default_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("rrd") / "circle.rrd"
    result = synthetic_result()
    write_rrd(result, path)
    return path, result, read_rrd(path)


def test_plots_hold_the_columns_exactly_at_the_logged_times(default_file):
    _, result, entities = default_file
    rows = np.arange(0, 2001, 20)  # 1 kHz rows, 50 Hz default; row 2000 is a multiple already
    for name in ("vx", "omega", "yaw"):
        times, values = scalars(entities[f"/plots/{name}"])
        np.testing.assert_array_equal(times, rows * 1_000_000)
        np.testing.assert_array_equal(values, result.columns[name][rows])
        assert values.dtype == np.float64


def test_every_column_but_t_is_plotted(default_file):
    _, result, entities = default_file
    assert "/plots/t" not in entities
    for name in result.columns:
        if name != "t":
            times, values = scalars(entities[f"/plots/{name}"])
            assert values.size == 101
            np.testing.assert_array_equal(values, result.columns[name][::20])


def test_pose_and_arrows_are_present(default_file):
    _, result, entities = default_file
    c, rows = result.columns, np.arange(0, 2001, 20)
    times, trans = temporal(entities["/world/vehicle"], "Transform3D:translation")
    np.testing.assert_array_equal(times, rows * 1_000_000)
    trans = np.array([v[0] for v in trans])
    np.testing.assert_allclose(trans[:, 0], c["x"][rows], atol=1e-5)
    np.testing.assert_allclose(trans[:, 1], c["y"][rows], atol=1e-5)
    np.testing.assert_allclose(trans[:, 2], Geometry().cog_height, atol=1e-6)
    _, quat = temporal(entities["/world/vehicle"], "Transform3D:quaternion")
    quat = np.array([v[0] for v in quat])
    np.testing.assert_allclose(2.0 * np.arctan2(quat[:, 2], quat[:, 3]),
                               np.angle(np.exp(1j * c["yaw"][rows])), atol=1e-5)

    _, vectors = temporal(entities["/world/vehicle/shear/right"], "Arrows3D:vectors")
    static = [b for b in entities["/world/vehicle/shear/right"] if "sim_time" not in b.schema.names]
    origins = static[0].column("Arrows3D:origins").to_pylist()[0]
    assert len(vectors) == rows.size and all(len(v) == N_WHEELS for v in vectors)
    vec = np.array(vectors)  # (N, n, 3)
    qx = np.column_stack([c[f"qx_right_{i}"][rows] for i in range(1, N_WHEELS + 1)])
    np.testing.assert_allclose(vec[:, :, 0], qx * SHEAR_SCALE, rtol=1e-6)
    org = np.array(origins)  # static: the shoe centres on the ground, body frame
    np.testing.assert_allclose(org[:, 0], Geometry().wheel_x_right, rtol=1e-6)
    np.testing.assert_allclose(org[:, 1], Geometry().y_right, rtol=1e-6)
    np.testing.assert_allclose(org[:, 2], -Geometry().cog_height, rtol=1e-6)

    _, loads = temporal(entities["/world/vehicle/load/left"], "Arrows3D:vectors")
    load = np.array(loads)
    np.testing.assert_allclose(load[:, 2, 2], c["load_left_3"][rows] * LOAD_SCALE, rtol=1e-6)

    for static in ("/world/vehicle/hull", "/world/vehicle/track_right", "/world/vehicle/wheels_left",
                   "/world/vehicle/shoes_right", "/world/path/cog", "/world/path/sensor"):
        assert static in entities, static
    strip = entities["/world/path/sensor"][0].column("LineStrips3D:strips").to_pylist()[0][0]
    np.testing.assert_allclose(np.array(strip)[:, 1], c["sensor_y"][rows], atol=1e-5)


def _verifies_with_one_blueprint(path) -> None:
    """``rerun rrd verify`` passes, one trackforce recording and one blueprint are in the file."""
    exe = shutil.which("rerun")
    cmd = [exe] if exe else [sys.executable, "-m", "rerun"]
    proc = subprocess.run(cmd + ["rrd", "verify", str(path)], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    reader = rr.chunk.RrdReader(str(path))
    assert [s.application_id for s in reader.recordings()] == ["trackforce"]
    assert len(reader.blueprints()) == 1


def test_the_file_verifies_and_carries_a_blueprint(default_file):
    _verifies_with_one_blueprint(default_file[0])


def test_plots_every_step_and_log_rate(tmp_path):
    result = synthetic_result(rows=1001)
    path = write_rrd(result, tmp_path / "all.rrd", log_rate=30.0, plots_every_step=True)
    entities = read_rrd(path)
    times, values = scalars(entities["/plots/beta"])
    np.testing.assert_array_equal(times, np.arange(1001) * 1_000_000)
    np.testing.assert_array_equal(values, result.columns["beta"])
    times, _ = temporal(entities["/world/vehicle"], "Transform3D:translation")
    # every round(1000 / 30) = 33rd row, then the last (1000 is not a multiple of 33)
    np.testing.assert_array_equal(times, np.append(np.arange(0, 1001, 33), 1000) * 1_000_000)


def test_times_are_exact_nanoseconds_for_an_awkward_step(tmp_path):
    dt = 1.0 / 3000.0
    result = synthetic_result(rows=301, dt=dt)
    path = write_rrd(result, tmp_path / "odd.rrd", plots_every_step=True)
    times, _ = scalars(read_rrd(path)["/plots/vx"])
    np.testing.assert_array_equal(times, np.round(result.columns["t"] * 1e9).astype(np.int64))


def test_missing_optional_columns_are_skipped(tmp_path):
    result = synthetic_result(rows=201)
    result.columns = {k: v for k, v in result.columns.items()
                      if not k.startswith(("qx_", "qy_", "tension_", "sensor_"))}
    entities = read_rrd(write_rrd(result, tmp_path / "few.rrd"))
    assert "/world/vehicle/shear/right" not in entities
    assert "/world/path/sensor" not in entities
    assert "/world/vehicle/load/right" in entities


def test_an_exception_mid_write_leaves_no_file(tmp_path, monkeypatch):
    def boom(*args, **kwargs):
        raise RuntimeError("disk on fire")

    monkeypatch.setattr(drawing, "log_plots", boom)
    target = tmp_path / "out.rrd"
    with pytest.raises(RuntimeError, match="disk on fire"):
        write_rrd(synthetic_result(rows=201), target)
    assert list(tmp_path.iterdir()) == []

    target.write_bytes(b"previous")  # an older file at the path is left as it was
    with pytest.raises(RuntimeError):
        write_rrd(synthetic_result(rows=201), target)
    assert list(tmp_path.iterdir()) == [target] and target.read_bytes() == b"previous"


def _logged(entities):
    """Entity -> (times, values) of every plot and the vehicle's pose, as read back."""
    out = {k: scalars(v) for k, v in entities.items() if k.startswith("/plots/")}
    out["pose"] = temporal(entities["/world/vehicle"], "Transform3D:translation")
    return out


@pytest.mark.parametrize("chunks", [[1, 2010], [7, 13, 500, 1491], [1000, 1010, 1], [2000, 11]])
def test_streamed_chunks_log_what_the_whole_columns_log(tmp_path, chunks):
    """ColumnStream (what `trackforce run --rrd` writes, chunk by chunk as the run goes) picks
    the same rows as write_columns: every 20th at 50 Hz and the last, whatever the chunks."""
    cols = synthetic_columns(rows=2011)
    whole = _logged(read_rrd(rerun_log.write_columns(cols, Geometry(), tmp_path / "whole.rrd")))
    stream = rerun_log.ColumnStream(tmp_path / "chunks.rrd", Geometry())
    names = list(cols)
    data = np.column_stack([cols[k] for k in names])
    start = 0
    for size in chunks:
        stream.write(data[start:start + size], names)
        start += size
    stream.close()
    streamed = _logged(read_rrd(tmp_path / "chunks.rrd"))
    assert streamed.keys() == whole.keys()
    for key, (times, values) in whole.items():
        np.testing.assert_array_equal(streamed[key][0], times)
        if key != "pose":
            np.testing.assert_array_equal(streamed[key][1], values)
    rows = np.append(np.arange(0, 2011, 20), 2010)
    np.testing.assert_array_equal(whole["/plots/vx"][1], cols["vx"][rows])


def test_stream_leaves_no_file_when_discarded(tmp_path):
    cols = synthetic_columns(rows=101)
    stream = rerun_log.ColumnStream(tmp_path / "out.rrd", Geometry())
    stream.write(np.column_stack(list(cols.values())), list(cols))
    stream.discard()
    assert list(tmp_path.iterdir()) == []


def test_write_rrd_takes_the_columns_of_trackforce_run(tmp_path):
    """``write_rrd(trackforce.run(...), path)``: a bare columns dict gets the paper vehicle's
    geometry, with the sensor point the columns show."""
    cols = synthetic_columns(rows=201)
    entities = read_rrd(write_rrd(cols, tmp_path / "run.rrd"))
    times, values = scalars(entities["/plots/vx"])
    np.testing.assert_array_equal(values, cols["vx"][::20])
    geometry = rerun_log.columns_geometry(cols)
    assert len(geometry.wheel_x_right) == N_WHEELS
    np.testing.assert_allclose(geometry.sensor, Geometry().sensor, atol=1e-9)


def test_bad_arguments_are_named(tmp_path):
    result = synthetic_result(rows=11)
    with pytest.raises(ValueError, match="log_rate"):
        write_rrd(result, tmp_path / "a.rrd", log_rate=0.0)
    result.columns = dict(result.columns, vx=np.zeros(3))
    with pytest.raises(ValueError, match="vx"):
        write_rrd(result, tmp_path / "a.rrd")
    assert list(tmp_path.iterdir()) == []


def test_recording_writes_what_write_rrd_writes(tmp_path):
    result = synthetic_result(rows=401)
    names = list(result.columns)
    table = np.column_stack([result.columns[k] for k in names])
    with Recording(tmp_path / "loop.rrd", result.geometry, log_rate=50.0, name="circle") as rec:
        for row in table:
            rec.append(dict(zip(names, row.tolist())))
        assert len(rec) == 401
    write_rrd(result, tmp_path / "batch.rrd", log_rate=50.0)
    loop, batch = read_rrd(tmp_path / "loop.rrd"), read_rrd(tmp_path / "batch.rrd")
    assert set(loop) == set(batch)
    for name in ("vx", "omega", "yaw", "load_left_5"):
        t1, v1 = scalars(loop[f"/plots/{name}"])
        t2, v2 = scalars(batch[f"/plots/{name}"])
        np.testing.assert_array_equal(t1, t2)
        np.testing.assert_array_equal(v1, v2)
    with pytest.raises(RuntimeError, match="closed"):
        rec.append(dict(zip(names, table[0].tolist())))


def test_recording_rejects_changing_rows_and_discards_on_exception(tmp_path):
    geometry = Geometry()
    rec = Recording(tmp_path / "r.rrd", geometry)
    with pytest.raises(ValueError, match="'yaw'"):
        rec.append({"t": 0.0, "x": 0.0, "y": 0.0})
    rec.append({"t": 0.0, "x": 0.0, "y": 0.0, "yaw": 0.0})
    with pytest.raises(ValueError, match="'yaw'"):
        rec.append({"t": 0.001, "x": 0.0, "y": 0.0})
    with pytest.raises(ValueError, match="extra"):
        rec.append({"t": 0.001, "x": 0.0, "y": 0.0, "yaw": 0.0, "extra": 1.0})
    with pytest.raises(ValueError, match="log_rate"):
        Recording(tmp_path / "r.rrd", geometry, log_rate=-1.0)

    with pytest.raises(ZeroDivisionError):
        with Recording(tmp_path / "r.rrd", geometry) as rec:
            rec.append({"t": 0.0, "x": 0.0, "y": 0.0, "yaw": 0.0})
            1 / 0
    assert list(tmp_path.iterdir()) == []


def test_recording_entity_and_plots_prefix_move_the_vehicle(tmp_path):
    result = synthetic_result(rows=201)
    path = write_rrd(result, tmp_path / "moved.rrd", entity="tank", plots_prefix="plots/tank")
    entities = read_rrd(path)
    assert "/world/vehicle" not in entities and "/plots/vx" not in entities
    times, values = scalars(entities["/plots/tank/vx"])
    np.testing.assert_array_equal(values, result.columns["vx"][::20])
    _, trans = temporal(entities["/world/tank"], "Transform3D:translation")
    np.testing.assert_allclose(np.array([v[0] for v in trans])[:, 0], result.columns["x"][::20], atol=1e-5)
    assert "/world/tank/hull" in entities and "/world/tank/shear/left" in entities
    assert "/world/path/cog" in entities
    for bad in ("path", "", "a b", "obstacles/x"):
        with pytest.raises(ValueError, match="entity"):
            Recording(tmp_path / "x.rrd", Geometry(), entity=bad)
    with pytest.raises(ValueError, match="plots_prefix"):
        Recording(tmp_path / "x.rrd", Geometry(), plots_prefix="world/plots")


# --------------------------------------------------------------------------------------------
# several vehicles: SceneRecording


def second_vehicle(rows: int) -> dict[str, np.ndarray]:
    """Vehicle b: the circle shifted 20 m in y, other speeds, so nothing equals vehicle a's."""
    c = synthetic_columns(rows)
    c["y"] = c["y"] + 20.0
    c["sensor_y"] = c["sensor_y"] + 20.0
    c["vx"] = 3.0 + 0.2 * np.cos(c["t"])
    c["force_right"] = c["force_right"] * 0.5 - 11.0
    return c


def rows_of(columns: dict[str, np.ndarray]) -> list[dict[str, float]]:
    names = list(columns)
    table = np.column_stack([columns[k] for k in names])
    return [dict(zip(names, row.tolist())) for row in table]


def box_entity(entities, name):
    return entities[f"/world/obstacles/{name}"]


@pytest.fixture(scope="module")
def scene_file(tmp_path_factory):
    """Two vehicles (b stops recording 150 rows earlier), a wall and a moving crate."""
    path = tmp_path_factory.mktemp("scene") / "two.rrd"
    a, b = synthetic_columns(601), second_vehicle(451)
    rows_a, rows_b = rows_of(a), rows_of(b)
    crate_t = np.arange(0, 0.6, 0.1)
    crate_c = np.column_stack([5.0 + crate_t, np.zeros_like(crate_t), np.full_like(crate_t, 0.5)])
    yaw = 0.3 * crate_t
    crate_q = np.column_stack([np.cos(yaw / 2), np.zeros_like(yaw), np.zeros_like(yaw), np.sin(yaw / 2)])  # w first
    with SceneRecording(path, {"a/": Geometry(), "b/": Geometry()}, log_rate=50.0, name="duel") as rec:
        rec.log_static_box("wall", center=[30.0, 0.0, 1.0], half_sizes=[0.2, 10.0, 1.0], yaw=0.5,
                           color=(90, 90, 90))
        for k in range(601):
            row_a = {key: v for key, v in rows_a[k].items() if key != "t"}  # t from append_all
            if k < 451:
                rec.append_all(rows_a[k]["t"], {"a/": row_a, "b/": rows_b[k]})
            else:
                rec.append("a/", rows_a[k])
            if k % 100 == 0 and k // 100 < crate_t.size:  # once per 0.1 s, as a loop would
                i = k // 100
                rec.log_box_poses("crate", crate_t[i:i + 1], crate_c[i:i + 1], crate_q[i:i + 1],
                                  half_sizes=[0.5, 0.5, 0.5])
        assert len(rec) == 601
    return path, a, b, (crate_t, crate_c, yaw), read_rrd(path)


def test_scene_plots_hold_each_vehicles_columns(scene_file):
    _, a, b, _, entities = scene_file
    for prefix, cols, n in (("a", a, 601), ("b", b, 451)):
        rows = np.arange(0, n, 20)
        if rows[-1] != n - 1:
            rows = np.append(rows, n - 1)
        for name in ("vx", "omega", "force_right", "load_left_3"):
            times, values = scalars(entities[f"/plots/{prefix}/{name}"])
            np.testing.assert_array_equal(times, rows * 1_000_000)
            np.testing.assert_array_equal(values, cols[name][rows])
        names = [bt.column("SeriesLines:names").to_pylist() for bt in entities[f"/plots/{prefix}/vx"]
                 if "SeriesLines:names" in bt.schema.names]
        assert names == [[[f"{prefix} vx"]]]
    assert not np.array_equal(scalars(entities["/plots/a/vx"])[1][:23], scalars(entities["/plots/b/vx"])[1])
    assert "/plots/vx" not in entities and "/world/vehicle" not in entities


def test_scene_has_both_vehicles_in_3d(scene_file):
    _, a, b, _, entities = scene_file
    for prefix, cols, n in (("a", a, 601), ("b", b, 451)):
        rows = np.arange(0, n, 20)
        rows = rows if rows[-1] == n - 1 else np.append(rows, n - 1)
        times, trans = temporal(entities[f"/world/{prefix}"], "Transform3D:translation")
        np.testing.assert_array_equal(times, rows * 1_000_000)
        trans = np.array([v[0] for v in trans])
        np.testing.assert_allclose(trans[:, 0], cols["x"][rows], atol=1e-5)
        np.testing.assert_allclose(trans[:, 1], cols["y"][rows], atol=1e-5)
        _, vectors = temporal(entities[f"/world/{prefix}/shear/right"], "Arrows3D:vectors")
        assert len(vectors) == rows.size
        for static in ("hull", "track_left", "wheels_right", "shoes_left", "cog", "sensor"):
            assert f"/world/{prefix}/{static}" in entities
        strip = entities[f"/world/path/{prefix}/sensor"][0].column("LineStrips3D:strips").to_pylist()[0][0]
        np.testing.assert_allclose(np.array(strip)[:, 1], cols["sensor_y"][rows], atol=1e-5)
        assert f"/world/path/{prefix}/cog" in entities


def test_scene_boxes(scene_file):
    _, _, _, (crate_t, crate_c, yaw), entities = scene_file
    (wall,) = box_entity(entities, "wall")
    np.testing.assert_allclose(wall.column("Boxes3D:centers").to_pylist()[0], [[30.0, 0.0, 1.0]])
    np.testing.assert_allclose(wall.column("Boxes3D:half_sizes").to_pylist()[0], [[0.2, 10.0, 1.0]])
    np.testing.assert_allclose(wall.column("Boxes3D:quaternions").to_pylist()[0],
                               [[0.0, 0.0, np.sin(0.25), np.cos(0.25)]], atol=1e-7)
    crate = box_entity(entities, "crate")
    times, trans = temporal(crate, "Transform3D:translation")
    np.testing.assert_array_equal(times, np.round(crate_t * 1e9).astype(np.int64))
    np.testing.assert_allclose(np.array([v[0] for v in trans]), crate_c, atol=1e-6)
    _, quat = temporal(crate, "Transform3D:quaternion")
    quat = np.array([v[0] for v in quat])  # rerun's order: x, y, z, w
    np.testing.assert_allclose(quat[:, 2], np.sin(yaw / 2), atol=1e-7)
    np.testing.assert_allclose(quat[:, 3], np.cos(yaw / 2), atol=1e-7)
    static = [bt for bt in crate if "sim_time" not in bt.schema.names]
    np.testing.assert_allclose(static[0].column("Boxes3D:half_sizes").to_pylist()[0], [[0.5, 0.5, 0.5]])


def test_scene_file_verifies_and_carries_a_blueprint(scene_file):
    _verifies_with_one_blueprint(scene_file[0])


def test_scene_blueprint_puts_every_vehicle_in_each_panel():
    views = [blueprint.VehicleView(root=f"world/{p}", plots_root=f"plots/{p}",
                                   names=tuple(synthetic_columns(3)), start=(0.0, 0.0, 0.0),
                                   length=5.0, bounds=(0.0, 1.0, 0.0, 1.0), label=p)
             for p in ("a", "b")]
    panels = {title: paths for _, views_ in blueprint.panels(blueprint.SCENE_PANEL_TABS, views)
              for title, paths, _ in views_}
    assert panels["forward speed vx [m/s]"] == ["/plots/a/vx", "/plots/b/vx"]
    assert panels["track forces [N]"] == ["/plots/a/force_right", "/plots/a/force_left",
                                          "/plots/b/force_right", "/plots/b/force_left"]


def test_scene_empty_prefix_and_box_poses_after_a_static_box(tmp_path):
    cols = synthetic_columns(101)
    with SceneRecording(tmp_path / "one.rrd", {"": Geometry()}) as rec:
        for row in rows_of(cols):
            rec.append("", row)
        rec.log_static_box("crate", [1.0, 2.0, 0.5], [0.4, 0.3, 0.5], color=(10, 20, 30))
        rec.log_box_poses("crate", [0.0, 0.05], [[1.0, 2.0, 0.5], [1.1, 2.0, 0.5]],
                          [[0.0, 0.0, 0.0, 2.0], [0.0, 0.0, 0.0, 1.0]], quat_order="xyzw")
        rec.log_box_poses("pallet", [0.0], [[0.0, 0.0, 0.1]], half_sizes=[1.0, 1.0, 0.1])
    entities = read_rrd(tmp_path / "one.rrd")
    _, values = scalars(entities["/plots/vehicle/vx"])
    np.testing.assert_array_equal(values, cols["vx"][::20])
    assert "/world/vehicle" in entities and "/world/path/vehicle/cog" in entities
    crate = box_entity(entities, "crate")
    static = [bt for bt in crate if "sim_time" not in bt.schema.names]
    np.testing.assert_allclose(static[0].column("Boxes3D:half_sizes").to_pylist()[0], [[0.4, 0.3, 0.5]])
    assert static[0].column("Boxes3D:colors").to_pylist()[0] == [0x0A141EFF]  # the static box's colour
    assert "Boxes3D:centers" not in static[0].schema.names  # the poses replace the placement
    _, quat = temporal(crate, "Transform3D:quaternion")
    np.testing.assert_allclose([v[0] for v in quat], [[0, 0, 0, 1], [0, 0, 0, 1]])  # normalised
    _, quat = temporal(box_entity(entities, "pallet"), "Transform3D:quaternion")
    np.testing.assert_allclose([v[0] for v in quat], [[0, 0, 0, 1]])


def test_scene_rejects_bad_vehicles_rows_and_boxes(tmp_path):
    g = Geometry()
    with pytest.raises(ValueError, match="both map"):
        SceneRecording(tmp_path / "s.rrd", {"a/": g, "a": g})
    with pytest.raises(ValueError, match="both map"):
        SceneRecording(tmp_path / "s.rrd", {"": g, "vehicle/": g})
    for bad in ("path/", "obstacles/", "a/b/", "a b/"):
        with pytest.raises(ValueError, match="segment"):
            SceneRecording(tmp_path / "s.rrd", {bad: g})
    with pytest.raises(ValueError, match="vehicle 'b/'.*hull_size"):
        SceneRecording(tmp_path / "s.rrd", {"a/": g, "b/": SimpleNamespace()})
    with pytest.raises(ValueError, match="non-empty"):
        SceneRecording(tmp_path / "s.rrd", {})

    rec = SceneRecording(tmp_path / "s.rrd", {"a/": g, "b/": g})
    row = {"t": 0.0, "x": 0.0, "y": 0.0, "yaw": 0.0}
    with pytest.raises(ValueError, match="no vehicle with prefix 'c/'"):
        rec.append("c/", row)
    with pytest.raises(ValueError, match="no vehicle"):
        rec.append_all(0.0, {"a/": row, "c/": row})
    assert len(rec) == 0  # nothing buffered by the refused call
    with pytest.raises(ValueError, match="t = 0.0, not 0.5"):
        rec.append_all(0.5, {"a/": row})
    with pytest.raises(ValueError, match=r"SceneRecording.append\('b/'\).*'yaw'"):
        rec.append("b/", {"t": 0.0, "x": 0.0, "y": 0.0})
    rec.append("a/", row)
    with pytest.raises(ValueError, match="no rows were appended for vehicles \\['b/'\\]"):
        rec.close()
    with pytest.raises(ValueError, match="half_sizes"):
        rec.log_box_poses("crate", [0.0], [[0.0, 0.0, 0.0]])
    with pytest.raises(ValueError, match="centers"):
        rec.log_box_poses("crate", [0.0, 1.0], [[0.0, 0.0, 0.0]], half_sizes=[1, 1, 1])
    with pytest.raises(ValueError, match="zero length"):
        rec.log_box_poses("crate", [0.0], [[0.0, 0.0, 0.0]], [[0.0, 0.0, 0.0, 0.0]], half_sizes=[1, 1, 1])
    with pytest.raises(ValueError, match="color"):
        rec.log_static_box("wall", [0, 0, 0], [1, 1, 1], color=(300, 0, 0))
    rec.log_static_box("wall", [0, 0, 0], [1, 1, 1])
    with pytest.raises(ValueError, match="already"):
        rec.log_static_box("wall", [0, 0, 0], [1, 1, 1])
    with pytest.raises(ValueError, match="box name"):
        rec.log_static_box("bad name", [0, 0, 0], [1, 1, 1])
    assert list(tmp_path.iterdir()) == []

    with pytest.raises(ZeroDivisionError):
        with SceneRecording(tmp_path / "s.rrd", {"a/": g}) as rec:
            rec.append("a/", row)
            1 / 0
    assert list(tmp_path.iterdir()) == []
    with pytest.raises(RuntimeError, match="closed"):
        rec.append("a/", row)


def test_scene_recording_of_two_mujoco_vehicles(tmp_path):
    """End to end: Tracks on a two-vehicle scene, geometries_of, append_all every step."""
    mujoco = pytest.importorskip("mujoco")
    import trackforce
    from trackforce.record import geometries_of

    spec = mujoco.MjSpec()
    spec.option.timestep = 0.001
    spec.worldbody.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 0.05])
    trackforce.add_vehicle(spec, "paper", prefix="a/", pos=(0.0, 0.0))
    trackforce.add_vehicle(spec, "paper", prefix="b/", pos=(0.0, 30.0), yaw_deg=90.0)
    model = spec.compile()
    data = mujoco.MjData(model)
    tracks = trackforce.Tracks(model)
    geometries = geometries_of(tracks)
    assert list(geometries) == ["a/", "b/"]
    gid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "a/hull_collision")
    if gid >= 0:
        np.testing.assert_allclose(geometries["a/"].hull_size, 2.0 * model.geom_size[gid])
    speeds = {"a/": (2.0, 2.0), "b/": (1.0, 3.0)}
    vx = {p: [] for p in speeds}
    with SceneRecording(tmp_path / "mj.rrd", geometries, log_rate=100.0) as rec:
        for n in range(501):
            for p, (vr, vl) in speeds.items():
                data.ctrl[model.actuator(p + "track_right").id] = vr * min(1.0, data.time)
                data.ctrl[model.actuator(p + "track_left").id] = vl * min(1.0, data.time)
            rows = {p: tracks.outputs(data, p) for p in tracks.prefixes}
            rec.append_all(data.time, rows)
            for p in speeds:
                vx[p].append(rows[p]["vx"])
            mujoco.mj_step(model, data)
    entities = read_rrd(tmp_path / "mj.rrd")
    for p, seg in (("a/", "a"), ("b/", "b")):
        times, values = scalars(entities[f"/plots/{seg}/vx"])
        np.testing.assert_array_equal(times, np.arange(0, 501, 10) * 1_000_000)
        np.testing.assert_array_equal(values, np.array(vx[p])[::10])
        assert f"/world/{seg}" in entities and f"/world/{seg}/load/right" in entities
    _, trans = temporal(entities["/world/b"], "Transform3D:translation")
    assert abs(trans[0][0][1] - 30.0) < 1e-9


def test_importing_record_imports_no_rerun():
    code = ("import sys, trackforce.record; "
            "bad = [m for m in ('rerun', 'pyarrow') if m in sys.modules]; "
            "assert not bad, bad")
    root = Path(__file__).resolve().parents[1]
    subprocess.run([sys.executable, "-c", code], check=True, cwd=root, timeout=60)
