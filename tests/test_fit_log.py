"""The measured log reader, the --free / --sigma parsing, the residuals and the uncertainty
formulas of trackforce.fit: no simulation, so these take milliseconds."""

import math

import numpy as np
import pytest

from trackforce.fit.errors import FitError
from trackforce.fit.free import DEFAULT_SIGMA, parse_free, parse_sigma
from trackforce.fit.log import read_log
from trackforce.fit.residuals import Residuals
from trackforce.fit.uncertainty import uncertainty

KNOWN = ["t", "x", "y", "yaw", "vx", "omega", "sensor_x", "sensor_y"]


def _log(tmp_path, text, duration=3.0):
    path = tmp_path / "measured.csv"
    path.write_text(text)
    return read_log(path, KNOWN, duration)


def _error(tmp_path, text, duration=3.0) -> str:
    with pytest.raises(FitError) as info:
        _log(tmp_path, text, duration)
    message = str(info.value)
    assert 1 <= len(message.splitlines()) <= 3
    assert "measured.csv" in message
    return message


def test_reads_columns_with_empty_cells_as_not_measured(tmp_path):
    log = _log(tmp_path, "t,sensor_x,yaw\n0,1.5,0.1\n0.5,,0.2\n1.0,2.5,\n")
    assert log.columns == ["sensor_x", "yaw"]
    np.testing.assert_array_equal(log.t, [0.0, 0.5, 1.0])
    np.testing.assert_array_equal(log.mask("sensor_x"), [True, False, True])
    assert log.values["yaw"][1] == 0.2


@pytest.mark.parametrize("text, where", [
    ("time,sensor_x\n0,1\n", "no column 't'"),
    ("t,sensor_z\n0,1\n", "column 'sensor_z'"),
    ("t,yaw\n0,0.1\n0.2,nan\n", "line 3, column yaw"),
    ("t,yaw\n0,0.1\n0.2,abc\n", "line 3, column yaw: not a number"),
    ("t,yaw\n0,0.1\n0.2,0.3\n0.1,0.2\n", "line 4, column t: times must increase"),
    ("t,yaw\n0,0.1\n3.5,0.3\n", "line 3, column t: 3.5 s is outside the run"),
    ("t,yaw\n-0.1,0.1\n", "line 2, column t"),
    ("t,yaw,yaw\n0,1,2\n", "column 'yaw': appears more than once"),
    ("t,yaw\n0,0.1,7\n", "line 2: 3 fields"),
    ("t\n0\n", "no measured column"),
    ("t,yaw\n", "no data rows"),
    ("", "empty"),
    ("t,yaw\n0,\n1,\n", "column yaw: no measured value"),
])
def test_bad_logs_name_the_file_line_and_column(tmp_path, text, where):
    assert where in _error(tmp_path, text)


def test_an_unknown_column_suggests_the_close_name(tmp_path):
    assert "did you mean 'sensor_x'" in _error(tmp_path, "t,sensor_xx\n0,1\n")


def test_free_bounds_from_the_loader_table_or_given():
    mu, k, off = parse_free(["terrain.friction,terrain.shear_modulus=0.01:0.2", "time_offset"])
    assert (mu.low, mu.high) == (0.0, 5.0)            # BOUNDS: >= 0 checked by the loader, <= 5
    assert (k.low, k.high) == (0.01, 0.2)
    assert (off.low, off.high) == (-1.0, 1.0) and not off.simulated


@pytest.mark.parametrize("items, where", [
    ([""], "name at least one"),
    (["terrain.friction,terrain.friction"], "named twice"),
    (["terrain.friction=1:0.5"], "low < high"),
    (["terrain.friction=a:b"], "key=low:high"),
    (["vehicle.drivetrain"], "give one as vehicle.drivetrain=low:high"),
])
def test_bad_free_items(items, where):
    with pytest.raises(FitError, match="--free") as info:
        parse_free(items)
    assert where in str(info.value)


def test_sigma_defaults_and_overrides():
    sig = parse_sigma(["sensor_x=0.05", "yaw=0.01"], ["sensor_x", "sensor_y", "yaw"])
    assert sig == {"sensor_x": 0.05, "sensor_y": DEFAULT_SIGMA["sensor_y"], "yaw": 0.01}
    with pytest.raises(FitError, match="'load_right_1' has no default noise"):
        parse_sigma(None, ["load_right_1"])
    with pytest.raises(FitError, match="not a column of the measured log"):
        parse_sigma("vx=0.1", ["yaw"])
    with pytest.raises(FitError, match="noise > 0"):
        parse_sigma("yaw=-1", ["yaw"])


def test_a_wrapped_measured_yaw_is_compared_unwrapped(tmp_path):
    """A heading logged in (-pi, pi] over a turn of 1.6 revolutions, starting near 2 pi: the
    residuals equal those of the continuous yaw."""
    t = np.linspace(0.0, 3.0, 31)
    yaw = 2.0 * math.pi + 3.4 * t
    wrapped = np.angle(np.exp(1j * yaw))
    run = {"t": t, "yaw": yaw + 0.01}
    text = "t,yaw\n" + "".join(f"{a:.17g},{b:.17g}\n" for a, b in zip(t, wrapped))
    res = Residuals.from_log(_log(tmp_path, text), {"yaw": 0.01}, run)
    np.testing.assert_allclose(res.weighted(run), 1.0, atol=1e-9)


def test_time_offset_shifts_the_comparison(tmp_path):
    t = np.linspace(0.0, 3.0, 301)
    run = {"t": t, "x": 2.0 * t}
    res = Residuals.from_log(_log(tmp_path, "t,x\n1.0,2.0\n2.0,4.0\n"), {"x": 1.0}, run)
    np.testing.assert_allclose(res.weighted(run, offset=0.1), [0.2, 0.2], atol=1e-12)


def _linear_problem(rho, n=4000, seed=1):
    """Residuals of a straight-line fit with AR(1) noise of unit variance."""
    rng = np.random.default_rng(seed)
    e = np.empty(n)
    e[0] = rng.normal()
    for i in range(1, n):
        e[i] = rho * e[i - 1] + math.sqrt(1 - rho ** 2) * rng.normal()
    J = np.column_stack([np.ones(n), np.linspace(0.0, 1.0, n)])
    beta, *_ = np.linalg.lstsq(J, e, rcond=None)
    return e - J @ beta, J


def test_correlated_residuals_widen_the_standard_errors():
    """AR(1) residuals with rho = 0.9 carry about n (1 - rho) / (1 + rho) independent samples:
    the corrected standard error is about sqrt(19) = 4.4 times the white-noise one."""
    r, J = _linear_problem(0.9)
    u = uncertainty(["a", "b"], {"a": 10.0, "b": 10.0}, r, J, {"x": slice(0, len(r))})
    ratio = u.std_error["a"] / u.std_error_white["a"]
    assert 3.5 < ratio < 5.5
    assert 150 < u.effective_samples["x"] < 270
    r, J = _linear_problem(0.0)
    u = uncertainty(["a", "b"], {"a": 10.0, "b": 10.0}, r, J, {"x": slice(0, len(r))})
    assert 0.9 < u.std_error["a"] / u.std_error_white["a"] < 1.1


def test_a_parameter_that_changes_nothing_is_flagged():
    r, J = _linear_problem(0.0, n=200)
    J = np.column_stack([J, np.zeros(len(r))])
    u = uncertainty(["a", "b", "c"], {"a": 10.0, "b": 10.0, "c": 1.0}, r, J, {"x": slice(0, len(r))})
    assert math.isinf(u.std_error["c"])
    assert any(w.startswith("c is not identifiable") for w in u.warnings)
    assert not any(w.startswith(("a ", "b ")) for w in u.warnings)


def test_two_parameters_the_run_cannot_tell_apart_are_flagged():
    r, J = _linear_problem(0.0, n=200)
    J = np.column_stack([J[:, 1], J[:, 1] * 2.0 + 1e-4 * J[:, 0]])
    u = uncertainty(["a", "b"], {"a": 1e6, "b": 1e6}, r, J, {"x": slice(0, len(r))})
    assert any("a and b are not separable" in w for w in u.warnings)


def test_trackforce_fit_is_callable_and_importing_it_loads_no_optimiser():
    import subprocess
    import sys

    code = ("import sys, trackforce; f = trackforce.fit; import trackforce.fit.cli; "
            "print(callable(f), callable(trackforce.fit), "
            "sorted(m for m in sys.modules if m.startswith(('scipy.optimize', 'matplotlib'))))")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    assert res.stdout.split() == ["True", "True", "[]"]


def test_a_trial_step_whose_run_fails_is_rejected_not_fatal(tmp_path):
    """The optimiser may try values the vehicle cannot run at: that step gets a huge residual
    (and is counted); a failure at the starting values is still an error."""
    from trackforce.fit.free import FreeParameter
    from trackforce.fit.solve import FAILED_RUN_RESIDUAL, Problem

    t = np.linspace(0.0, 3.0, 31)

    class Sim:
        def run(self, values):
            if values["terrain.friction"] < 0.5:
                raise FitError("the run diverged")
            return {"t": t, "x": values["terrain.friction"] * t}

    res = Residuals.from_log(_log(tmp_path, "t,x\n1,0.9\n2,1.8\n"), {"x": 0.1}, {"t": t, "x": t})
    prob = Problem([FreeParameter("terrain.friction", 0.0, 5.0)], {"terrain.friction": 0.8}, res, Sim())
    np.testing.assert_allclose(prob.fun(prob.z0), [-1.0, -2.0])
    np.testing.assert_array_equal(prob.fun(prob.z0 * 0.5), FAILED_RUN_RESIDUAL)
    assert prob.failed_runs == 1
    start_fails = Problem([FreeParameter("terrain.friction", 0.0, 5.0)], {"terrain.friction": 0.4}, res, Sim())
    with pytest.raises(FitError, match="diverged"):
        start_fails.fun(start_fails.z0)


def test_the_fitted_scenario_keeps_comments_and_re_bases_relative_paths(tmp_path):
    from types import SimpleNamespace

    from trackforce.fit.fitted_toml import write_fitted
    from trackforce.scenario.load import load_scenario

    import tomllib

    (tmp_path / "a").mkdir()
    (tmp_path / "a" / "speeds.csv").write_text("time,right,left\n0,0,0\n1,1,2\n")
    source = tmp_path / "a" / "s.toml"
    source.write_text("# my test drive\n[run]\nduration = 1.0\n\n[terrain]\nfriction = 0.9   # paved\n\n"
                      "[input]\ncsv = \"speeds.csv\"\n")
    result = SimpleNamespace(
        values={"terrain.friction": 0.61, "terrain.shear_modulus": 0.04, "time_offset": 0.02},
        std_error={"terrain.friction": 0.01, "terrain.shear_modulus": math.inf, "time_offset": 0.001},
        start={"terrain.friction": 0.9, "terrain.shear_modulus": 0.075, "time_offset": 0.0},
        frozen={"model.slip_speed_eps": 0.01}, data=tomllib.loads(source.read_text()),
        log="log.csv", rms_before={"yaw": 0.1}, rms_after={"yaw": 0.01})
    out = tmp_path / "b" / "fitted.toml"
    write_fitted(result, source, out)
    text = out.read_text()
    scn = load_scenario(out)
    assert scn.terrain.friction == 0.61 and scn.terrain.shear_modulus == 0.04
    assert scn.model.slip_speed_eps == 0.01
    np.testing.assert_array_equal(scn.input.left, [0.0, 2.0])      # the csv found from b/
    assert "# my test drive" in text and "0.04 (not identifiable)" in text
    assert "#   time_offset = 0.02" in text and "\ntime_offset" not in text   # noted, not a key
