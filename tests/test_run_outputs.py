"""What a real run hands to its outputs: the row rate, statistics over every step, the split of
compile time from the run's wall time, MuJoCo's whole MJCF message, MuJoCo's warnings recorded."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from trackforce.cli import main
from trackforce.scenario import runner
from trackforce.scenario.csvout import read_csv
from trackforce.scenario.load import load_scenario
from trackforce.scenario.spec import ScenarioError

ROOT = Path(__file__).resolve().parent.parent

STEER = """
[run]
duration = 1.0
[input]
time = [0.0, 0.3, 0.3]
right = [0.0, 2.0, 1.0]
left = [0.0, 2.0, 3.0]
"""


def scenario(tmp_path, extra: str = "", name: str = "s") -> Path:
    path = tmp_path / f"{name}.toml"
    path.write_text(STEER + extra)
    return path


def test_default_rows_are_100_hz_and_stats_cover_every_step(tmp_path):
    every = runner.run_scenario(load_scenario(scenario(tmp_path, "[output]\nrate = 1000.0\n", "a")))
    sparse = runner.run_scenario(load_scenario(scenario(tmp_path, "", "b")))
    assert every.row_rate == 1000.0 and sparse.row_rate == pytest.approx(100.0)
    assert len(sparse.columns["t"]) == 101
    np.testing.assert_array_equal(sparse.columns["t"], every.columns["t"][::10])
    for name in ("beta", "omega", "load_right_1"):
        np.testing.assert_array_equal(sparse.columns[name], every.columns[name][::10])
        # [expect] sees every step whatever the output rate: the extremes of the 1 kHz rows
        assert sparse.stats.max[name] == every.stats.max[name]
        assert sparse.stats.min[name] == every.stats.min[name]
    assert sparse.stats.rows == 1001
    between = [n for n in sparse.columns if sparse.stats.max[n][0] > sparse.columns[n].max()]
    assert "ax" in between                   # a peak that falls between the 100 Hz rows


def test_a_rate_that_is_not_whole_steps_gets_a_note(tmp_path, capsys):
    path = scenario(tmp_path, "[output]\nrate = 300.0\n")
    assert main(["run", str(path), "--csv", str(tmp_path / "o.csv")]) == 0
    out, err = capsys.readouterr()
    assert "trackforce: note:" in err and "rate = 300 Hz at 1 ms gives a row every 3 steps: 333.3 Hz" in err
    assert "output rows at 333.333 Hz" in out
    assert np.diff(read_csv(tmp_path / "o.csv")["t"][:3]).tolist() == pytest.approx([0.003, 0.003])
    assert main(["run", str(path), "-q"]) == 0
    assert capsys.readouterr().err == ""


def test_compile_time_is_not_wall_time(tmp_path, monkeypatch):
    prepare = runner.prepare
    notices = []

    def slow_prepare(scn):
        time.sleep(0.6)               # stands in for numba compiling the kernels
        return prepare(scn)

    monkeypatch.setattr(runner, "prepare", slow_prepare)
    monkeypatch.setattr(runner, "COMPILE_NOTICE_DELAY", 0.2)
    result = runner.run_scenario(load_scenario(scenario(tmp_path)), notice=lambda: notices.append(1))
    assert result.compile_time >= 0.6
    assert result.wall_time < 0.5     # one simulated second takes a few hundredths
    assert notices == [1]


def test_no_compile_notice_for_a_quick_start(tmp_path):
    notices = []
    runner.run_scenario(load_scenario(scenario(tmp_path)), notice=lambda: notices.append(1))
    assert notices == []


def test_mjcf_error_keeps_mujocos_line_number(tmp_path):
    (tmp_path / "bad.xml").write_text("<mujoco>\n<worldbody>\n<body>\n</worldbody>\n</mujoco>\n")
    path = scenario(tmp_path, '[vehicle]\nmodel = "bad.xml"\n')
    with pytest.raises(ScenarioError) as info:
        runner.build_spec(load_scenario(path))
    message = str(info.value)
    assert "XML parse error 14" in message and "Line number=3" in message
    assert len(message.splitlines()) <= 3


def test_mujoco_warnings_are_recorded_not_printed(tmp_path):
    code = """
import math, mujoco
from trackforce.mj import mujoco_warnings
m = mujoco.MjModel.from_xml_string('<mujoco><worldbody><body><freejoint/><geom size="1"/></body></worldbody></mujoco>')
d = mujoco.MjData(m)
d.qpos[0] = math.nan
with mujoco_warnings.recording() as seen:
    mujoco.mj_step(m, d)
print(len(seen), "QPOS" in seen[0], mujoco.get_mju_user_warning())
"""
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path,
                          env={**os.environ, "PYTHONPATH": str(ROOT)}, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == "1 True None"      # no "WARNING: ..." line; handler put back
    assert list(tmp_path.iterdir()) == []            # no MUJOCO_LOG.TXT


def test_csv_columns_are_the_recordings_plots_value_for_value(tmp_path, capsys):
    """`run --csv --rrd --plots-every-step`: each CSV column c is plots/c on sim_time, exactly."""
    rr = pytest.importorskip("rerun")
    path = scenario(tmp_path)
    assert main(["run", str(path), "--csv", str(tmp_path / "o.csv"), "--rrd", str(tmp_path / "o.rrd"),
                 "--plots-every-step", "-q"]) == 0, capsys.readouterr().err
    csv = read_csv(tmp_path / "o.csv")
    plots: dict[str, list] = {}
    for chunk in rr.chunk.RrdReader(str(tmp_path / "o.rrd")).stream():
        entity = str(chunk.entity_path)
        batch = chunk.to_record_batch()
        if entity.startswith("/plots/") and "sim_time" in batch.schema.names:
            plots.setdefault(entity[len("/plots/"):], []).append(batch)
    assert set(plots) == set(csv) - {"t"}
    expected_ns = np.round(csv["t"] * 1e9).astype(np.int64)
    for name, batches in plots.items():
        ns = np.concatenate([b.column("sim_time").cast("int64").to_numpy() for b in batches])
        values = np.array([v[0] for b in batches for v in b.column("Scalars:scalars").to_pylist()])
        order = np.argsort(ns, kind="stable")
        np.testing.assert_array_equal(ns[order], expected_ns)
        np.testing.assert_array_equal(values[order], csv[name])


def test_a_scene_that_skips_the_plugins_stage_is_bad_input(tmp_path, capsys):
    """A scene whose <option><flag> disables actuation never calls the kinematic tracks' stage:
    the run stops with exit 2 saying so, not with an internal error or a vehicle without force."""
    scene = (ROOT / "mjcf" / "paper" / "scene_bare.xml").read_text()
    scene = scene.replace('<include file="paper.xml"/>', f'<include file="{ROOT / "mjcf" / "paper" / "paper.xml"}"/>')
    scene = scene.replace('integrator="Euler"/>', 'integrator="Euler"><flag actuation="disable"/></option>')
    assert 'actuation="disable"' in scene
    (tmp_path / "flagged.xml").write_text(scene)
    path = scenario(tmp_path, '[vehicle]\nmodel = "flagged.xml"\n')
    assert main(["run", str(path), "--out-dir", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert "[vehicle] model: the engine plugin applied no force" in err and "actuation is disabled" in err
    assert len(err.strip().splitlines()) == 1 and not (tmp_path / "out" / "s.csv").exists()
