"""The pictures a newcomer opens: sweep plots along a key that does not run back and forth, in
distinct colours with units; recordings whose series are told apart by colour, whose map is
level with axes, and whose sweep cases are named by their values; fit.png with units."""

import pytest

from trackforce.physics.outputs import column_names, unit
from trackforce.record.blueprint import PANEL_TABS
from trackforce.record.map_view import PALETTE, axes_box, series_colors, tick_step
from trackforce.sweep.cases import sweep_of
from trackforce.sweep.plot import axes_of

pytest.importorskip("rerun")
from record_data import Geometry, read_rrd, synthetic_columns  # noqa: E402

from trackforce.record import SceneRecording  # noqa: E402

TURNS = {"mode": "zip", "input.scale_right": [2.0, 2.0, 2.0, 4.0, 4.0, 4.0],
         "input.scale_left": [1.0, 1.4, 1.8, 2.0, 2.8, 3.6]}


def test_a_zip_sweep_is_drawn_one_line_per_repeated_key_along_a_key_distinct_in_each():
    sweep = sweep_of(TURNS)
    x, by, others = axes_of(sweep, None, None)
    assert (x, by, others) == ("input.scale_left", "input.scale_right", [])
    lines = {}
    for line, along in zip(sweep.axes[by], sweep.axes[x]):       # the lines the chosen keys draw
        lines.setdefault(line, []).append(along)
    assert len(lines) == 2 and all(len(set(v)) == len(v) for v in lines.values())   # none goes back and forth


def test_series_of_one_panel_have_distinct_colours():
    names = column_names(5, 5)
    colors = series_colors([p for _, tab in PANEL_TABS for p in tab], names)
    for _, tab in PANEL_TABS:
        for _, columns in tab:
            present = [n for n in names if n.startswith(columns)] if isinstance(columns, str) else \
                [n for n in columns if n in names]
            shades = [colors[n] for n in present]
            assert len(set(shades)) == len(shades) and set(shades) <= set(PALETTE)


@pytest.mark.parametrize("span, step", [(1.0, 0.2), (24.0, 5.0), (40.0, 5.0), (380.0, 50.0), (2.0, 0.5)])
def test_map_ticks_are_round_and_few(span, step):
    assert tick_step(span) == pytest.approx(step)
    x0, x1, y0, y1, s = axes_box((0.0, span, 0.0, span / 2))
    assert x0 < 0.0 and x1 > span and 4 <= (x1 - x0) / s <= 12


def test_each_output_column_has_its_unit():
    names = column_names(5, 5)
    assert {unit(n) for n in ("x", "yaw", "omega", "ax", "kappa", "load_right_3", "mz_left_1", "power_left")} == \
        {"m", "rad", "rad/s", "m/s²", "1/m", "N", "N m", "W"}
    assert all(isinstance(unit(n), str) for n in names)


def test_scene_vehicles_are_named_and_coloured_apart(tmp_path):
    path = tmp_path / "paths.rrd"
    cols = synthetic_columns(201, 1e-2)
    labels = {"case-0/": "case 0: terrain.friction = 0.3", "case-1/": "case 1: terrain.friction = 0.9"}
    with SceneRecording(path, {p: Geometry() for p in labels}, labels=labels) as rec:
        for p in labels:
            for k in range(len(cols["t"])):
                rec.append(p, {n: float(v[k]) for n, v in cols.items()})
    entities = read_rrd(path)
    names = [entities[f"/world/path/case-{i}/name"][0].column("Points3D:labels").to_pylist()[0] for i in (0, 1)]
    assert names == [[labels["case-0/"]], [labels["case-1/"]]]
    series = [next(b for b in entities[f"/plots/case-{i}/vx"] if "SeriesLines:colors" in b.schema.names)
              .column("SeriesLines:colors").to_pylist()[0] for i in (0, 1)]
    assert series[0] != series[1]
    assert "/world/map_axes/labels" in entities and "/world/case-0/footprint" in entities
