"""trackforce.record draws the running gear to scale: wheels, sprockets, belt and loaded shoes
against the declared geometry, read back from the file where rerun stores them."""

from __future__ import annotations

import math
import numpy as np
import pytest

rr = pytest.importorskip("rerun")

from record_data import Geometry, read_rrd, synthetic_columns, temporal  # noqa: E402

from trackforce.record import shapes, write_rrd  # noqa: E402
from trackforce.record.drawing import LIFTED_COLOR, shoe_colors, static_shoe_load  # noqa: E402

def declared():
    """The paper's geometry with the declared wheel and sprocket radii (as ``Tracks.geometry``)."""
    from types import SimpleNamespace

    g = Geometry()
    return SimpleNamespace(**{k: getattr(g, k) for k in g.__dataclass_fields__},
                           wheel_radius=0.3, sprocket_radius=0.25)


def static(entities, entity, component):
    (batch,) = [b for b in entities[entity] if "sim_time" not in b.schema.names and component in b.schema.names]
    return np.array(batch.column(component).to_pylist()[0])


@pytest.fixture(scope="module")
def entities(tmp_path_factory):
    cols = synthetic_columns(201)
    cols["load_right_1"] = np.where(np.arange(201) >= 100, 0.0, cols["load_right_1"])  # lifts off
    path = write_rrd(cols, tmp_path_factory.mktemp("rrd") / "a.rrd", geometry=declared())
    return cols, read_rrd(path)


def test_road_wheels_stand_on_the_ground_at_the_declared_axles(entities):
    _, ents = entities
    g = declared()
    for side in ("right", "left"):
        gear = shapes.gear(g, side)
        centers = static(ents, f"/world/vehicle/wheels_{side}", "Cylinders3D:centers")
        radii = static(ents, f"/world/vehicle/wheels_{side}", "Cylinders3D:radii")
        np.testing.assert_allclose(centers[:, 0], getattr(g, f"wheel_x_{side}"), atol=1e-6)
        np.testing.assert_allclose(centers[:, 1], getattr(g, f"y_{side}"), atol=1e-6)
        np.testing.assert_allclose(centers[:, 2], -g.cog_height + 0.3, atol=1e-6)
        np.testing.assert_allclose(radii + gear.belt_thickness, 0.3, atol=1e-6)  # on the belt
        sprockets = static(ents, f"/world/vehicle/sprockets_{side}", "Cylinders3D:radii")
        np.testing.assert_allclose(sprockets + 0.5 * gear.belt_thickness, 0.25, atol=1e-6)
        front = static(ents, f"/world/vehicle/sprockets_{side}", "Cylinders3D:centers")[0]
        gap = math.hypot(front[0] - max(g.wheel_x_right if side == "right" else g.wheel_x_left),
                         front[2] - centers[0, 2]) - 0.3 - 0.25
        assert gap == pytest.approx(shapes.SPROCKET_CLEARANCE, abs=1e-6)


def test_the_belt_is_the_loop_round_the_wheels():
    """With sprocket and idler of the belt's radius under the road wheels, the loop is the hull
    of the centres grown by that radius: its length is the centres' perimeter + 2 pi R."""
    g = declared()
    t = shapes.gear(g, "right").belt_thickness
    g.sprocket_radius = 0.3 - 0.5 * t
    gear = shapes.gear(g, "right")
    R = 0.3 - 0.5 * t
    (sx, sz), (ix, iz) = gear.sprocket, gear.idler
    xf, xr, zw = max(gear.wheel_x), min(gear.wheel_x), gear.wheel_z
    centres = math.hypot(sx - xf, sz - zw) + (xf - xr) + math.hypot(xr - ix, zw - iz) + (sx - ix)
    assert gear.belt_length == pytest.approx(centres + 2.0 * math.pi * R, abs=2e-3)
    assert gear.loop[:, 1].min() - 0.5 * t == pytest.approx(-g.cog_height, abs=1e-4)  # on the ground
    assert gear.loop[:, 0].max() == pytest.approx(sx + R, abs=1e-3)


def test_belt_links_follow_the_loop_in_the_file(entities):
    _, ents = entities
    gear = shapes.gear(declared(), "left")
    centers = static(ents, "/world/vehicle/track_left", "Boxes3D:centers")
    np.testing.assert_allclose(centers[:, 1], gear.y, atol=1e-6)
    assert centers[:, 2].min() == pytest.approx(gear.ground + 0.5 * gear.belt_thickness, abs=2e-3)
    pitch = gear.belt_length / len(centers)
    assert 0.5 * 0.414 * 0.8 < pitch < 0.5 * 0.414 * 1.25


def test_the_hull_stands_between_the_belts():
    g = declared()
    center, half = shapes.hull_box(g)
    belt = shapes.belt_width(g)
    assert center[1] + half[1] <= g.y_left - 0.5 * belt and center[1] - half[1] >= g.y_right + 0.5 * belt
    assert center[2] - half[2] == pytest.approx(-g.cog_height + 1.5 * 0.3)
    assert 2.0 * half[2] == pytest.approx(g.hull_size[2]) and 2.0 * half[0] == pytest.approx(g.hull_size[0])


def test_loaded_shoes_are_shaded_by_load_and_a_lifted_one_is_a_ghost(entities):
    cols, ents = entities
    times, colors = temporal(ents["/world/vehicle/shoes_right"], "Boxes3D:colors")
    rows = times // 1_000_000          # 1 ms rows, all logged (201 rows at 50 Hz: every 20th)
    assert all(len(c) == 5 for c in colors)
    rgba = np.array([[[(v >> 24) & 255, (v >> 16) & 255, (v >> 8) & 255, v & 255] for v in c] for c in colors])
    lifted = cols["load_right_1"][rows] <= 0.0
    assert lifted.any() and (~lifted).any()
    np.testing.assert_array_equal(rgba[lifted, 0], np.tile(LIFTED_COLOR, (lifted.sum(), 1)))
    assert np.all(rgba[~lifted, 0, 3] == 255)
    # more load, brighter red: the ramp is monotonic and reaches the track colour at 2 m g / n
    static_load = static_shoe_load(declared())
    ramp = shoe_colors(np.array([0.1, 0.5, 1.0, 2.0, 3.0]) * static_load, "right", static_load)
    assert np.all(np.diff(ramp[:, 0].astype(int)) >= 0) and np.array_equal(ramp[3], ramp[4])
    assert static_load == pytest.approx(13200.0 * 9.81 / 10)


@pytest.mark.parametrize("field, value", [("wheel_radius", 0.0), ("sprocket_radius", "big"),
                                          ("wheel_radius", float("nan"))])
def test_a_bad_declared_radius_is_named(tmp_path, field, value):
    g = declared()
    setattr(g, field, value)
    with pytest.raises(ValueError, match=f"geometry.{field} must be > 0"):
        write_rrd(synthetic_columns(5), tmp_path / "a.rrd", geometry=g)
    assert list(tmp_path.iterdir()) == []
