"""Sweep files and --set (trackforce.sweep.cases): sizes, values set, errors naming case and key.

Nothing here runs a simulation: the cases are only expanded and validated.
"""

from __future__ import annotations

import numpy as np
import pytest

from trackforce.scenario.spec import ScenarioError
from trackforce.sweep.cases import expand, parse_set, read_sweep_file, sweep_of

BASE = {"run": {"duration": 1.0}, "vehicle": {"model": "paper"},
        "input": {"time": [0.0, 1.0], "right": [0.0, 2.0], "left": [0.0, 3.0]}}


def cases_of(table, settings=(), zip_mode=False, base=BASE):
    return expand(base, sweep_of(table, list(settings), zip_mode), None)


def test_grid_is_every_combination_first_key_slowest():
    cases = cases_of({"terrain.friction": [0.3, 0.5, 0.7], "vehicle.cog_height": [0.8, 1.3]})
    assert len(cases) == 6
    assert [c.values["terrain.friction"] for c in cases] == [0.3, 0.3, 0.5, 0.5, 0.7, 0.7]
    assert [c.scenario.vehicle.cog_height for c in cases] == [0.8, 1.3] * 3
    assert [c.index for c in cases] == list(range(6))


def test_zip_pairs_the_lists_and_needs_one_length():
    cases = cases_of({"mode": "zip", "terrain.friction": [0.3, 0.5], "initial.vx": [1.0, 2.0]})
    assert [(c.scenario.terrain.friction, c.scenario.initial.vx) for c in cases] == [(0.3, 1.0), (0.5, 2.0)]
    with pytest.raises(ScenarioError, match=r"zip needs lists of one length.*terrain.friction: 2.*initial.vx: 3"):
        cases_of({"mode": "zip", "terrain.friction": [0.3, 0.5], "initial.vx": [1.0, 2.0, 3.0]})


def test_dotted_toml_keys_and_quoted_keys_mean_the_same(tmp_path):
    f = tmp_path / "s.toml"
    f.write_text('[sweep]\nterrain.friction = [0.3, 0.6]\n"initial.vx" = [1.0]\n'
                 '[run]\nduration = 1.0\n[input]\ntime = [0.0]\nright = [1.0]\nleft = [1.0]\n')
    base, table = read_sweep_file(f)
    assert "sweep" not in base
    sweep = sweep_of(table, file=str(f))
    assert sweep.axes == {"terrain.friction": [0.3, 0.6], "initial.vx": [1.0]}


def test_set_adds_keys_replaces_the_files_list_and_zip_flag_pairs():
    sweep = sweep_of({"terrain.friction": [0.3, 0.5]},
                     ["terrain.friction=0.7,0.9", "model.slip=paper,material"], zip_mode=True)
    assert sweep.mode == "zip"
    assert sweep.axes == {"terrain.friction": [0.7, 0.9], "model.slip": ["paper", "material"]}
    assert parse_set("input.right=[0, 5],[0, 6]") == ("input.right", [[0, 5], [0, 6]])
    assert parse_set('vehicle.model="paper"') == ("vehicle.model", ["paper"])
    with pytest.raises(ScenarioError, match="KEY=V1,V2"):
        parse_set("terrain.friction")


def test_input_lists_of_lists_and_scale_factors():
    cases = cases_of({"input.right": [[0.0, 4.0], [0.0, 5.0]], "input.scale_left": [1.0, 0.5]})
    assert len(cases) == 4
    last = cases[-1].scenario.input
    np.testing.assert_array_equal(last.right, [0.0, 5.0])
    np.testing.assert_array_equal(last.left, [0.0, 1.5])          # 3.0 * 0.5
    np.testing.assert_array_equal(cases[0].scenario.input.left, [0.0, 3.0])


def test_a_scale_factor_in_the_files_input_table_applies_to_every_case():
    base = {**BASE, "input": {**BASE["input"], "scale_right": 2.0}}
    cases = cases_of({"terrain.friction": [0.5]}, base=base)
    np.testing.assert_array_equal(cases[0].scenario.input.right, [0.0, 4.0])


def test_hash_follows_the_scenario_not_the_index():
    a = cases_of({"terrain.friction": [0.3, 0.5]})
    b = cases_of({"terrain.friction": [0.5, 0.3, 0.7]})
    assert a[1].hash == b[0].hash and a[0].hash == b[1].hash
    assert len({c.hash for c in b}) == 3


@pytest.mark.parametrize("table, pattern", [
    ({"terrain.friction": [0.3, 7.0]},
     r"sweep case 1 \(terrain.friction = 7.0\): terrain.friction: must be <= 5"),
    ({"terrain.frction": [0.3]}, r"sweep case 0 .*terrain.frction: unknown key 'frction'; did you mean 'friction'"),
    ({"input.scale_right": [1.0, 100.0]}, r"sweep case 1 .*input.scale_right: times 100"),
    ({"terrain.friction": 0.3}, r'\[sweep\] "terrain.friction": must be a non-empty list'),
    ({"terrain.friction": []}, r'\[sweep\] "terrain.friction": must be a non-empty list'),
    ({"input.scale_left": ["x"]}, r"a factor must be a finite number"),
    ({"mode": "grids", "terrain.friction": [0.3]}, r"sweep.mode: must be one of 'grid', 'zip'"),
    ({"run.duration.x": [1.0]}, r"sweep case 0 .*\[run.duration\] is not a table"),
])
def test_bad_sweeps_name_the_case_and_the_key(table, pattern):
    with pytest.raises(ScenarioError, match=pattern):
        cases_of(table)


def test_an_error_names_the_file(tmp_path):
    f = tmp_path / "s.toml"
    f.write_text('[sweep]\n"initial.vx" = [1.0, 1000.0]\n'
                 '[run]\nduration = 1.0\n[input]\ntime = [0.0]\nright = [1.0]\nleft = [1.0]\n')
    base, table = read_sweep_file(f)
    with pytest.raises(ScenarioError) as info:
        expand(base, sweep_of(table, file=str(f)), f)
    assert str(info.value).startswith(f"{f}: sweep case 1 (initial.vx = 1000.0): [initial] vx:")
    assert info.value.key == "initial.vx"


def test_a_plain_scenario_refuses_a_sweep_table(tmp_path):
    from trackforce.scenario.load import load_scenario

    f = tmp_path / "s.toml"
    f.write_text('[sweep]\n"initial.vx" = [1.0]\n'
                 '[run]\nduration = 1.0\n[input]\ntime = [0.0]\nright = [1.0]\nleft = [1.0]\n')
    with pytest.raises(ScenarioError, match="trackforce sweep"):
        load_scenario(f)
