"""trackforce fit end to end on short manoeuvres (2.5-3 s at the default step): logs made by
trackforce itself from known terrains, so the model is the truth."""

import json
import math
import tomllib

import numpy as np
import pytest

import trackforce
from trackforce import cli
from trackforce.fit.simulate import with_values
from trackforce.scenario.load import parse_scenario
from trackforce.scenario.runner import run_scenario

STEP_STEER = """\
[run]
duration = 2.5
[vehicle]
model = "paper"
[input]
time  = [0.0, 0.8, 1.2, 1.4, 2.5]
right = [0.0, 4.0, 4.0, 2.8, 2.8]
left  = [0.0, 4.0, 4.0, 5.2, 5.2]
"""
STRAIGHT = """\
[run]
duration = 2.0
[vehicle]
model = "paper"
[input]
time  = [0.0, 1.0, 2.0]
right = [0.0, 3.0, 3.0]
left  = [0.0, 3.0, 3.0]
"""
TRUTH = {"terrain.friction": 0.7, "terrain.shear_modulus": 0.05}
FREE = "terrain.friction,terrain.shear_modulus"
COLUMNS = ("sensor_x", "sensor_y", "yaw")


def _write_log(scenario, path, values, noise=None, seed=0, every=0.05, delay=0.0):
    """A log of ``scenario`` run with ``values``: COLUMNS every ``every`` s, with Gaussian
    ``noise`` [SI] per column if given, its clock ``delay`` s behind the run's."""
    data = tomllib.loads(scenario.read_text())
    cols = run_scenario(parse_scenario(with_values(data, {**values, "output.rate": 1000.0}),
                                       scenario)).columns
    rows = slice(0, None, round(every * 1000))
    rng = np.random.default_rng(seed)
    table = {c: cols[c][rows] + (rng.normal(0.0, noise[c], len(cols[c][rows])) if noise else 0.0)
             for c in COLUMNS}
    lines = ["t," + ",".join(COLUMNS)]
    lines += [",".join(f"{v:.17g}" for v in (t - delay, *(table[c][k] for c in COLUMNS)))
              for k, t in enumerate(cols["t"][rows]) if t >= delay]
    path.write_text("\n".join(lines) + "\n")
    return path


@pytest.fixture(scope="module")
def case(tmp_path_factory):
    d = tmp_path_factory.mktemp("fit")
    scenario = d / "step_steer.toml"
    scenario.write_text(STEP_STEER)
    return scenario, _write_log(scenario, d / "exact.csv", TRUTH)


def test_recovers_mu_k_and_the_delay_from_a_noise_free_log(case, tmp_path):
    """The log's clock runs 30 ms behind the run's; the fit also predicts a straight run on the
    same ground and writes its report."""
    scenario, _ = case
    log = _write_log(scenario, tmp_path / "delayed.csv", TRUTH, delay=0.03)
    other = tmp_path / "straight.toml"
    other.write_text(STRAIGHT)
    other_log = _write_log(other, tmp_path / "straight.csv", TRUTH, every=0.1)
    result = trackforce.fit(scenario, log, FREE + ",time_offset", out=tmp_path / "fitted" / "s.toml",
                            report=tmp_path / "report", validate=other, validate_log=other_log)
    assert result.values["time_offset"] == pytest.approx(0.03, rel=1e-4)
    for k, truth in TRUTH.items():
        assert result.values[k] == pytest.approx(truth, rel=1e-4)
        assert result.start[k] != pytest.approx(truth, rel=0.1)     # it had to move
    assert all(result.rms_after[c] < 1e-3 * result.rms_before[c] for c in COLUMNS)
    assert result.frozen == {"model.slip_speed_eps": 0.01}
    assert result.runs > 3 and result.warnings == []
    # the fitted scenario holds the values and reproduces the fitted run
    fitted = trackforce.load_scenario(tmp_path / "fitted" / "s.toml")
    assert fitted.terrain.friction == result.values["terrain.friction"]
    assert fitted.terrain.shear_modulus == result.values["terrain.shear_modulus"]
    assert fitted.model.slip_speed_eps == 0.01
    assert "fitted from" in (tmp_path / "fitted" / "s.toml").read_text()
    # the second manoeuvre (straight: its friction shows in sensor_x only) is predicted
    v = result.validation
    assert v.rms_before["sensor_x"] > 1e-3
    assert v.rms_after["sensor_x"] < 1e-3 * v.rms_before["sensor_x"]
    summary = json.loads((tmp_path / "report" / "fit.json").read_text())
    assert summary["parameters"]["terrain.friction"]["value"] == result.values["terrain.friction"]
    assert summary["runs"] == result.runs and set(summary["validation"]["rms_after"]) == set(COLUMNS)
    assert (tmp_path / "report" / "fit.png").read_bytes()[:4] == b"\x89PNG"


def test_noisy_log_gives_the_truth_within_three_standard_errors(case, tmp_path):
    scenario, _ = case
    noise = {"sensor_x": 0.02, "sensor_y": 0.02, "yaw": math.radians(0.2)}
    log = _write_log(scenario, tmp_path / "noisy.csv", TRUTH, noise, seed=7)
    result = trackforce.fit(scenario, log, FREE, sigma=noise)
    for k, truth in TRUTH.items():
        se = result.std_error[k]
        assert 0.0 < se < 0.2 * truth
        assert abs(result.values[k] - truth) < 3.0 * se, (k, result.values[k], se)
    # white residuals: the correction for correlation changes little
    for k in TRUTH:
        assert result.std_error[k] / result.std_error_white[k] < 2.0
    for c in COLUMNS:
        assert result.rms_after[c] == pytest.approx(noise[c], rel=0.3)


def test_a_parameter_the_run_does_not_excite_is_flagged(tmp_path, capsys):
    """A straight run never turns: the yaw inertia changes nothing measured (exit status 0,
    with the warning on stderr)."""
    scenario = tmp_path / "straight.toml"
    scenario.write_text(STRAIGHT)
    log = _write_log(scenario, tmp_path / "straight.csv", {"terrain.friction": 0.7}, every=0.1)
    rc = cli.main(["fit", str(scenario), "--log", str(log), "--free",
                   "terrain.friction,vehicle.yaw_inertia", "--max-iterations", "6"])
    err = capsys.readouterr().err
    assert rc == 0
    assert "warning: vehicle.yaw_inertia is not identifiable from this run" in err
    assert "terrain.friction is not" not in err


def test_a_bad_log_is_exit_status_2_naming_file_line_and_column(case, tmp_path, capsys):
    scenario, _ = case
    bad = tmp_path / "bad.csv"
    bad.write_text("t,sensor_x,sensor_y,yaw\n0,1,2,nan\n")
    rc = cli.main(["fit", str(scenario), "--log", str(bad), "--free", FREE, "-q"])
    err = capsys.readouterr().err.strip()
    assert rc == 2
    assert err.startswith("trackforce: error: ") and len(err.splitlines()) == 1
    assert f"{bad}: line 2, column yaw: must be finite" in err
