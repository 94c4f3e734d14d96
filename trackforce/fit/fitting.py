"""``trackforce.fit``: terrain and vehicle parameters from a recorded run, end to end.

Load the scenario (its [input] is the run's recorded track or sprocket speeds), read the
measured log, run once at the starting values, fit (``solve``), estimate how sure the fit is
(``uncertainty``), and optionally predict a second recorded manoeuvre with the fitted values
(cross-validation). ``slip_speed_eps`` is frozen at the starting run's value throughout (its
default depends on mu, MODEL.md section 6), and written into the fitted scenario.
"""

from __future__ import annotations

import time
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..extras import missing
from ..scenario.load import load_scenario, parse_scenario
from ..scenario.runner import prepare, run_scenario
from ..scenario.spec import ModelSpec
from .errors import FitError
from .free import TIME_OFFSET, FreeParameter, parse_free, parse_sigma
from .log import read_log
from .residuals import Residuals
from .simulate import Simulator
from .solve import solve
from .uncertainty import uncertainty

SLIP_SPEED_EPS = "model.slip_speed_eps"
OUTPUT_RATE = "output.rate"


@dataclass
class Validation:
    """A second recorded manoeuvre predicted with the scenario's own values and the fitted ones:
    RMS of simulated minus measured per column [SI]."""

    scenario: str
    log: str
    rms_before: dict[str, float]
    rms_after: dict[str, float]
    residuals: Residuals = field(repr=False)
    run_before: dict = field(repr=False)
    run_after: dict = field(repr=False)


@dataclass
class FitResult:
    """What a fit found. Values and standard errors by key in scenario units; ``rms_*`` per
    measured column [SI]; ``runs`` counts every simulation (``failed_runs`` the trial steps
    whose run failed and were rejected), ``wall_time`` [s] the whole fit."""

    scenario: str
    log: str
    free: list[FreeParameter]
    start: dict[str, float]
    values: dict[str, float]
    std_error: dict[str, float]
    std_error_white: dict[str, float]
    correlation: np.ndarray
    effective_samples: dict[str, float]
    sigma: dict[str, float]
    rms_before: dict[str, float]
    rms_after: dict[str, float]
    frozen: dict[str, float]
    warnings: list[str]
    runs: int
    failed_runs: int
    iterations: int
    status: str
    wall_time: float
    loss: str
    validation: Validation | None = None
    residuals: Residuals = field(default=None, repr=False)
    run_before: dict = field(default=None, repr=False)
    run_after: dict = field(default=None, repr=False)
    data: dict = field(default=None, repr=False)

    def summary(self) -> dict:
        """Everything above as JSON-ready data (what ``--report D`` writes to fit.json)."""
        keys = [p.key for p in self.free]
        out = {
            "scenario": self.scenario, "log": self.log, "loss": self.loss,
            "parameters": {k: {"start": self.start[k], "value": self.values[k],
                               "std_error": _finite(self.std_error[k]),
                               "std_error_white_noise": _finite(self.std_error_white[k]),
                               "bounds": [p.low, p.high]} for k, p in zip(keys, self.free)},
            "correlation": {"keys": keys, "matrix": [[_finite(v) for v in row]
                                                     for row in self.correlation.tolist()]},
            "sigma": self.sigma, "effective_samples": self.effective_samples,
            "rms_before": self.rms_before, "rms_after": self.rms_after, "frozen": self.frozen,
            "warnings": self.warnings, "runs": self.runs, "failed_runs": self.failed_runs,
            "iterations": self.iterations,
            "status": self.status, "wall_time": self.wall_time,
        }
        if self.validation is not None:
            v = self.validation
            out["validation"] = {"scenario": v.scenario, "log": v.log,
                                 "rms_before": v.rms_before, "rms_after": v.rms_after}
        return out


def _finite(v: float):
    return v if np.isfinite(v) else None


def fit(scenario, log, free, *, sigma=None, loss: str = "linear", loss_scale: float = 3.0,
        pool: str = "threads", workers: int | None = None, max_iterations: int = 50,
        validate=None, validate_log=None, out=None, report=None) -> FitResult:
    """Fit the ``free`` keys of ``scenario`` (a TOML path) to the measured ``log`` (a CSV path).

    Args:
      free: keys to fit, e.g. ``["terrain.friction", "terrain.shear_modulus=0.01:0.2"]`` or
        ``"terrain.friction,time_offset"`` (``trackforce.fit.free``).
      sigma: measurement noise per column [SI], ``{"sensor_x": 0.02}`` or ``"yaw=0.0035"``.
      loss: "linear" (least squares) or a robust loss of scipy ("soft_l1", "huber", "cauchy",
        "arctan"), with residuals beyond ``loss_scale`` noise units counting less.
      pool, workers: the finite-difference runs go on "threads" or "processes".
      validate, validate_log: a second scenario and its log, predicted with the fitted values.
      out: write the fitted scenario to this TOML path; report: write fit.json and fit.png here.

    Raises FitError or ScenarioError (bad input: exit status 2 on the command line).
    """
    wall0 = time.perf_counter()
    _require("fit", "trackforce fit")
    if report is not None:
        _require("plot", "--report (fit.png)")
    if (validate is None) != (validate_log is None):
        raise FitError("--validate and --validate-log go together: a second scenario and its log")
    path = Path(scenario)
    data = _read_table(path)
    params = parse_free(free)
    second = None if validate is None else _validation_case(validate, validate_log)
    base = _base_run(data, path)
    measured = read_log(log, list(base.columns), base.scenario.duration)
    sig = parse_sigma(sigma, measured.columns)
    keys = [p.key for p in params]
    frozen = {} if SLIP_SPEED_EPS in keys else {SLIP_SPEED_EPS: float(base.info["v_eps"])}
    start = {p.key: _start_value(data, base, p.key) for p in params}
    sim = Simulator(data, path, measured.columns, {**frozen, OUTPUT_RATE: 1.0 / base.timestep},
                    pool, workers)
    try:
        run_before = sim.run({k: v for k, v in start.items() if k != TIME_OFFSET})
        res = Residuals.from_log(measured, sig, run_before)
        sol = solve(params, start, res, sim, loss, loss_scale, max_iterations)
    finally:
        sim.close()
    offset = sol.values.get(TIME_OFFSET, 0.0)
    unc = uncertainty(sol.keys, sol.values, sol.residual, sol.jacobian, res.slices(),
                      signed={p.key for p in params if p.low < 0.0})
    result = FitResult(
        scenario=str(path), log=str(log), free=params, start=start, values=sol.values,
        std_error=unc.std_error, std_error_white=unc.std_error_white, correlation=unc.correlation,
        effective_samples=unc.effective_samples, sigma=sig,
        rms_before=res.rms(run_before), rms_after=res.rms(sol.run, offset),
        frozen=frozen, warnings=unc.warnings, runs=sim.runs + 1, failed_runs=sol.failed_runs,
        iterations=sol.iterations,
        status=sol.status, wall_time=0.0, loss=loss, residuals=res, run_before=run_before,
        run_after=sol.run, data=data)
    if second is not None:
        result.validation = _predict(second, result, workers)
    result.wall_time = time.perf_counter() - wall0
    if out is not None:
        from .fitted_toml import write_fitted
        write_fitted(result, path, out)
    if report is not None:
        from .report import write_report
        write_report(result, report)
    return result


def cross_validate(scenario, log, result: FitResult, workers: int | None = None) -> Validation:
    """Predict a second recorded manoeuvre (``scenario`` with its ``log``) with its own values
    and with the fitted ones (``time_offset`` belongs to the fitted log and is not applied)."""
    return _predict(_validation_case(scenario, log), result, workers)


def _validation_case(scenario, log):
    """The second manoeuvre read and checked (before the fit, so bad input stops it early)."""
    path = Path(scenario)
    data = _read_table(path)
    base = _base_run(data, path)
    return path, data, base, read_log(log, list(base.columns), base.scenario.duration)


def _predict(case, result: FitResult, workers) -> Validation:
    path, data, base, measured = case
    fitted = {k: v for k, v in result.values.items() if k != TIME_OFFSET}
    sim = Simulator(data, path, measured.columns, {OUTPUT_RATE: 1.0 / base.timestep}, "threads", workers)
    before, after = sim.run_all([{}, fitted])
    res = Residuals.from_log(measured, dict.fromkeys(measured.columns, 1.0), before)  # RMS only
    return Validation(scenario=str(path), log=measured.path, rms_before=res.rms(before),
                      rms_after=res.rms(after), residuals=res, run_before=before, run_after=after)


def _require(extra: str, option: str) -> None:
    """FitError naming ``option`` and the install command before any run when an extra is missing."""
    why = missing(extra)
    if why is not None:
        raise FitError(f"{option}: {why}")


def _read_table(path: Path) -> dict:
    """The scenario's TOML table, validated once as ``load_scenario`` does."""
    load_scenario(path)   # every error of a scenario file, with file and key
    return tomllib.loads(path.read_bytes().decode("utf-8-sig"))


def _base_run(data: dict, path: Path):
    """The scenario as written: its time step, output columns and slip_speed_eps (raises
    DivergedError, exit status 3, when it does not run)."""
    return run_scenario(parse_scenario(data, path))


def _start_value(data: dict, base, key: str) -> float:
    """The starting value of a free key: the scenario's, else the vehicle model's or the
    documented default."""
    if key == TIME_OFFSET:
        return 0.0
    table, _, name = key.rpartition(".")
    tbl = data
    for t in table.split(".") if table else []:
        tbl = tbl.get(t, {}) if isinstance(tbl, dict) else {}
    if isinstance(tbl, dict) and name in tbl:
        value = tbl[name]
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise FitError(f"--free: {key} is not a number in the scenario (got {value!r})")
        return float(value)
    model_value = _model_value(base, key)
    if model_value is None:
        raise FitError(f"--free: {key}: the scenario does not set it and it has no known default; "
                       f"give a starting value in the scenario file")
    return model_value


def _model_value(base, key: str) -> float | None:
    """The value a run used for a key the scenario left out (the vehicle model's, or a default)."""
    table, _, name = key.partition(".")
    if table == "terrain":
        return float(getattr(prepare(base.scenario).decl.terrain, name))
    if table == "vehicle":
        obj = base.vehicle
        for part in name.split("."):
            obj = getattr(obj, part, None)
        return float(obj) if isinstance(obj, (int, float)) and not isinstance(obj, bool) else None
    if table == "initial":
        return 0.0
    if table == "model" and hasattr(ModelSpec(), name):
        value = getattr(ModelSpec(), name)
        return float(value) if isinstance(value, (int, float)) else None
    return None
