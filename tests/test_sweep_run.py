"""Running sweeps (trackforce.sweep): metrics against closed forms and single runs, identical
summaries whatever the workers, --resume, a stopped case as a row, the CLI's exit statuses."""

from __future__ import annotations

import csv
import dataclasses

import numpy as np
import pytest

from helpers import same_summary as check_same_summary

import trackforce
from trackforce.cli import main as cli_main
from trackforce.scenario import runner
from trackforce.scenario.csvout import read_csv
from trackforce.sweep import backends, load_cases, run_sweep, sweep_status
from trackforce.sweep.metrics import STEADY_WINDOW
from trackforce.sweep.table import TIMING_COLUMNS

V = 3.0   # m/s


def straight(duration=1.0):
    """Hull and tracks at V from the start: no slip, so the CoG moves at exactly V."""
    return {"run": {"duration": duration}, "vehicle": {"model": "paper"},
            "initial": {"vx": V},
            "input": {"time": [0.0], "right": [V], "left": [V]}, "output": {"rate": 100.0}}


def turn(duration=2.0):
    """A left turn (right track faster) from rest: ramp up in 0.5 s, then hold."""
    return {"run": {"duration": duration}, "vehicle": {"model": "paper"},
            "input": {"time": [0.0, 0.5, duration], "right": [0.0, 4.0, 4.0],
                      "left": [0.0, 2.5, 2.5]},
            "output": {"rate": 50.0},
            "expect": {"final": {"x": [-100.0, 100.0]}, "max": {"beta": 1e-6}}}


def same_summary(a, b):
    check_same_summary(a, b, skip=TIMING_COLUMNS)


def test_a_straight_run_travels_v_t_and_has_no_turning_radius():
    cols = trackforce.sweep(straight(), {"run.duration": [0.5, 1.0]})
    np.testing.assert_allclose(cols["distance"], V * np.array([0.5, 1.0]), rtol=1e-9)
    np.testing.assert_allclose(cols["final_x"], V * np.array([0.5, 1.0]), rtol=1e-9)
    np.testing.assert_allclose(cols["speed"], V, rtol=1e-9)
    assert np.isnan(cols["turning_radius"]).all()       # straight: empty, not infinite
    assert (cols["steady"] == 1.0).all() and (cols["lifted_steps"] == 0).all()
    assert (cols["status"] == 0).all()


def test_a_rows_metrics_equal_those_of_the_case_run_alone():
    """The steady turn's radius is v/omega from the run's own every-step columns, and the
    row's other metrics are those of the same case run by itself."""
    cols = run_sweep(turn(3.0), {"terrain.friction": [0.6]})
    _, cases, steps = load_cases(turn(3.0), {"terrain.friction": [0.6]})
    scn = cases[0].scenario
    every = dataclasses.replace(scn, output=dataclasses.replace(scn.output, rate=1.0 / steps[0]))
    run = runner.run_scenario(every).columns
    window = run["t"] >= (1 - STEADY_WINDOW) * scn.duration
    omega, speed = run["omega"][window].mean(), run["speed"][window].mean()
    assert omega > 0.1 and cols["steady"][0] == 1.0     # a steady left turn
    np.testing.assert_allclose(cols["yaw_rate"], omega, rtol=1e-12)
    np.testing.assert_allclose(cols["turning_radius"], speed / omega, rtol=1e-12)
    assert cols["final_x"][0] == run["x"][-1] and cols["final_yaw"][0] == run["yaw"][-1]
    path = np.hypot(np.diff(run["x"]), np.diff(run["y"])).sum()
    np.testing.assert_allclose(cols["distance"], path, rtol=1e-12)
    assert cols["peak_beta"][0] == np.nanmax(np.abs(run["beta"])) and np.isnan(run["beta"][0])   # at rest: NaN
    loads = np.concatenate([run[n] for n in run if n.startswith("load_")])
    assert cols["min_shoe_load"][0] == loads.min() and cols["max_shoe_load"][0] == loads.max()
    force = max(np.abs(run["force_right"]).max(), np.abs(run["force_left"]).max())
    assert cols["peak_track_force"][0] == force
    lifted = (run["liftoff_right"][:-1] > 0) | (run["liftoff_left"][:-1] > 0)
    assert cols["lifted_steps"][0] == lifted.sum()
    # [expect]: final x held, max beta failed -> status 1 with the failure named
    assert cols["expect.final.x"][0] == 1.0 and cols["expect.max.beta"][0] == 0.0
    assert cols["status"][0] == 1 and "expect.max.beta" in cols["message"][0]
    assert sweep_status(cols) == 1


def test_one_and_two_workers_give_the_same_summary():
    grid = {"terrain.friction": [0.5, 0.9], "input.scale_left": [1.0, 1.2]}
    one = run_sweep(turn(1.0), grid, jobs=1)
    two = run_sweep(turn(1.0), grid, jobs=2)
    same_summary(one, two)
    assert one["case"].tolist() == [0, 1, 2, 3]


def test_worker_processes_give_the_same_summary_as_threads():
    """Spawned processes (each loads the compiled kernels anew: about 15 s here)."""
    grid = {"input.scale_left": [1.0, 1.2]}
    same_summary(run_sweep(turn(1.0), grid, jobs=1),
                 run_sweep(turn(1.0), grid, jobs=2, workers="processes"))


def test_a_case_that_rolls_over_is_a_row_and_the_rest_complete():
    base = turn(1.5)
    base["input"] = {"time": [0.0, 0.5, 1.5], "right": [0.0, 6.0, 6.0], "left": [0.0, 1.0, 1.0]}
    cols = run_sweep(base, {"vehicle.cog_height": [1.028, 8.0]}, table_format="arrow")
    assert cols.column("status").to_pylist() == [1, 3]
    message = cols.column("message").to_pylist()[1]
    assert "rolling over" in message
    assert cols.column("distance").to_pylist()[1] is None     # empty, not infinite
    assert sweep_status(cols) == 1


def test_resume_skips_the_cases_already_in_the_summary(tmp_path, monkeypatch):
    first = run_sweep(straight(0.5), {"initial.y": [0.0, 1.0]}, out_dir=tmp_path)
    ran = []
    real = backends.run_case
    monkeypatch.setattr(backends, "run_case", lambda task: ran.append(task.case.index) or real(task))
    again = run_sweep(straight(0.5), {"initial.y": [2.0, 1.0, 0.0]}, out_dir=tmp_path, resume=True)
    assert ran == [0]                                          # only y = 2 is new
    assert again["initial.y"].tolist() == [2.0, 1.0, 0.0]
    np.testing.assert_array_equal(again["final_y"][1:], first["final_y"][::-1])
    np.testing.assert_array_equal(again["wall_time"][1:], first["wall_time"][::-1])
    with open(tmp_path / "summary.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert [float(r["final_y"]) for r in rows] == again["final_y"].tolist()   # reads back exactly


def test_cli_writes_the_summary_and_each_case_as_trackforce_run_would(tmp_path, capsys):
    sweep = tmp_path / "s.toml"
    sweep.write_text('[sweep]\n"initial.y" = [0.0, 2.0]\n'
                     '[run]\nduration = 0.5\n[vehicle]\nmodel = "paper"\n[initial]\nvx = 3.0\n'
                     '[input]\ntime = [0.0]\nright = [3.0]\nleft = [3.0]\n[output]\nrate = 20.0\n')
    out = tmp_path / "out"
    assert cli_main(["sweep", str(sweep), "--out-dir", str(out), "--each", "csv"]) == 0
    assert (out / "summary.csv").is_file() and (out / "summary.parquet").is_file()
    _, cases, _ = load_cases(sweep)
    alone = runner.run_scenario(cases[1].scenario).columns
    written = read_csv(out / "case-1.csv")
    assert list(written) == list(alone)
    for name in alone:
        np.testing.assert_array_equal(written[name], alone[name], err_msg=name)
    assert "2 cases: 2 ok" in capsys.readouterr().out


@pytest.mark.parametrize("extra, message", [
    (["--set", "terrain.frction=0.3"], "unknown key 'frction'"),
    (["--set", "terrain.friction=0.3,-1"], "sweep case 1 (terrain.friction = -1)"),
    (["--plot-x", "nope", "--plot"], "--plot-x nope: not a swept key"),
])
def test_cli_bad_input_is_exit_2_and_writes_nothing(tmp_path, capsys, extra, message):
    sweep = tmp_path / "s.toml"
    sweep.write_text('[run]\nduration = 0.5\n[input]\ntime = [0.0]\nright = [1.0]\nleft = [1.0]\n')
    out = tmp_path / "out"
    assert cli_main(["sweep", str(sweep), "--out-dir", str(out), *extra]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err
    assert not out.exists()


def test_trackforce_run_of_a_sweep_file_says_to_use_sweep(tmp_path, capsys):
    sweep = tmp_path / "s.toml"
    sweep.write_text('[sweep]\n"initial.y" = [0.0]\n'
                     '[run]\nduration = 0.5\n[input]\ntime = [0.0]\nright = [1.0]\nleft = [1.0]\n')
    assert cli_main(["run", str(sweep)]) == 2
    assert "trackforce sweep" in capsys.readouterr().err
