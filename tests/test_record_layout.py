"""trackforce.record's layout (blueprint), read back from the blueprint object and the file."""

from __future__ import annotations

import math

import numpy as np
import pytest

rr = pytest.importorskip("rerun")
rrb = pytest.importorskip("rerun.blueprint")

from record_data import Geometry, read_rrd, synthetic_columns  # noqa: E402

from trackforce.record import SceneRecording, write_rrd  # noqa: E402
from trackforce.record import blueprint as bp  # noqa: E402
from trackforce.record.drawing import LOAD_SCALE, SHEAR_SCALE  # noqa: E402
from trackforce.record.map_view import framed  # noqa: E402


def values(batch):
    return batch.as_arrow_array().to_pylist()


def view(names=None, **kw):
    names = tuple(synthetic_columns(3)) if names is None else names
    args = dict(root="world/vehicle", plots_root="plots", names=names, start=(3.0, -2.0, 0.5),
                length=5.0, bounds=(-10.0, 30.0, -20.0, 4.0),
                ranges={k: (-1.0, 2.0) for k in names})
    return bp.VehicleView(**{**args, **kw})


def split(blueprint):
    """(map view, follow views, {tab: [time-series views]}) of a layout."""
    top, tabs = blueprint.root_container.contents
    top_down, follow = top.contents
    follows = list(follow.contents) if isinstance(follow, rrb.Tabs) else [follow]
    return top_down, follows, {t.name: list(t.contents) for t in tabs.contents}


def test_single_vehicle_layout_has_map_follow_view_and_tabs():
    top_down, follows, tabs = split(bp.blueprint([view()]))
    assert list(tabs) == ["motion", "loads", "tensions and forces", "drivetrain"]
    motion = {v.name: v.contents for v in tabs["motion"]}
    assert motion["yaw angle [rad]"] == ["/plots/yaw"]
    assert motion["side-slip [rad], curvature [1/m]"] == ["/plots/beta", "/plots/kappa"]
    assert [v.contents for v in tabs["loads"]][0] == [f"/plots/load_right_{i}" for i in range(1, 6)]
    assert all(v.origin == "/plots" for vs in tabs.values() for v in vs)

    (follow,) = follows
    eye = follow.properties["EyeControls3D"]
    assert values(eye.tracking_entity) == ["/world/vehicle/cog"]
    pos = np.array(values(eye.position)[0])
    x, y, yaw = 3.0, -2.0, 0.5
    behind = (pos[0] - x) * math.cos(yaw) + (pos[1] - y) * math.sin(yaw)
    assert behind < -5.0 and 2.0 < pos[2] < 10.0          # behind and above the start pose
    assert f"shear 1 m per {1e-3 / SHEAR_SCALE:g} kN" in follow.name
    assert f"load 1 m per {1e-3 / LOAD_SCALE:g} kN" in follow.name

    assert top_down.origin == "/world" and "+ /world/path/**" in top_down.contents
    # level: only what lies on the ground (the outline, the paths, the axes), no 3-D hull
    assert "+ /world/vehicle/footprint" in top_down.contents and "+ /world/map_axes/**" in top_down.contents
    assert not any(c.startswith("+ /world/vehicle/**") for c in top_down.contents)
    assert "- /world/map_axes/**" in follow.contents and "- /world/vehicle/footprint" in follow.contents
    eye = top_down.properties["EyeControls3D"]
    pos, target = np.array(values(eye.position)[0]), np.array(values(eye.look_target)[0])
    x0, x1, y0, y1 = framed((-10.0, 30.0, -20.0, 4.0))       # the bounds of view() with the axes
    np.testing.assert_allclose(target[:2], [0.5 * (x0 + x1), 0.5 * (y0 + y1)])
    assert values(eye.eye_up) == [[0.0, 1.0, 0.0]] and abs(pos[0] - 10.0) < 1e-6
    half_view = pos[2] * math.tan(0.5 * bp.MAP_FOV)          # the whole 40 m x 24 m box in view
    assert half_view >= 0.5 * 40.0 and half_view >= 0.5 * 24.0


def test_a_tab_or_panel_without_columns_is_left_out():
    names = ("t", "x", "y", "yaw", "vx", "omega")
    _, _, tabs = split(bp.blueprint([view(names)]))
    assert list(tabs) == ["motion"]
    assert [v.name for v in tabs["motion"]] == ["speeds [m/s], yaw rate [rad/s]", "yaw angle [rad]"]


def test_legends_sit_over_a_band_the_curves_leave_free():
    corner = values(rrb.PlotLegend(corner="RightTop").corner)
    _, _, tabs = split(bp.blueprint([view()]))
    for v in (v for vs in tabs.values() for v in vs):
        legend = v.properties["PlotLegend"]
        assert values(legend.corner) == corner and values(legend.visible) == [True], v.name
        lo, hi = values(v.properties["ScalarAxis"].range)[0]
        free = (hi - 2.0) / (hi - lo)                        # every curve of view() is in [-1, 2]
        assert lo < -1.0 and free >= 0.1 + 0.075 * len(v.contents) - 1e-9, v.name


def test_a_legend_of_many_lines_is_hidden():
    views = [view(root=f"world/{p}", plots_root=f"plots/{p}", label=p) for p in ("a", "b")]
    _, follows, tabs = split(bp.blueprint(views, scene=True))
    loads = tabs["loads"][0]
    assert len(loads.contents) == 10 and values(loads.properties["PlotLegend"].visible) == [False]
    assert [values(f.properties["EyeControls3D"].tracking_entity) for f in follows] == \
        [["/world/a/cog"], ["/world/b/cog"]]


def test_the_file_carries_the_layout(tmp_path):
    path = write_rrd({**synthetic_columns(201)}, tmp_path / "a.rrd", geometry=Geometry())
    reader = rr.chunk.RrdReader(str(path))
    (store,) = reader.blueprints()
    found = {}
    for chunk in reader.stream(store=store):
        batch = chunk.to_record_batch()
        for name in batch.schema.names:
            if name in ("EyeControls3D:tracking_entity", "TimePanelBlueprint:play_state"):
                found[name] = batch.column(name).to_pylist()
    assert found["EyeControls3D:tracking_entity"] == [["/world/vehicle/cog"]]
    assert "TimePanelBlueprint:play_state" in found


def test_scene_map_frames_every_vehicle_and_box(tmp_path):
    c = synthetic_columns(101)
    far = {**c, "x": c["x"] + 100.0, "sensor_x": c["sensor_x"] + 100.0}
    captured = {}
    real = bp.blueprint

    def spy(views, **kw):
        captured["views"], captured["kw"] = views, kw
        return real(views, **kw)

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr("trackforce.record.scene.blueprint", spy)
        with SceneRecording(tmp_path / "s.rrd", {"a/": Geometry(), "b/": Geometry()}) as rec:
            rec.log_static_box("wall", center=[-50.0, 0.0, 1.0], half_sizes=[0.2, 5.0, 1.0])
            for i in range(101):
                rec.append_all(None, {"a/": {k: v[i] for k, v in c.items()},
                                      "b/": {k: v[i] for k, v in far.items()}})
    views = captured["views"]
    assert [v.root for v in views] == ["world/a", "world/b"]
    x0, x1, _, _ = bp.union([v.bounds for v in views] + list(captured["kw"]["extra_bounds"]))
    assert x0 == -50.0 and x1 >= 100.0 + far["x"].max() - 100.0
    assert "/world/a/hull" in read_rrd(tmp_path / "s.rrd")
