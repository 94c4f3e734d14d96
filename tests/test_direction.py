"""Side-slip and curvature are undefined below a stated speed (MODEL.md section 2, Decision;
``physics.outputs.V_DIRECTION``): NaN in the rows, and every consumer of the rows ([expect], the
sweep's metrics, a fit's residuals) skips those steps and says so, never passing or failing on a
NaN silently."""

import math

import mujoco
import numpy as np
import pytest

import trackforce
from trackforce.fit.residuals import Residuals
from trackforce.mj.plugin import output_columns, register
from trackforce.physics.outputs import DIRECTION_COLUMNS, V_DIRECTION
from trackforce.scenario.expect import ColumnStats, evaluate, undefined_notes
from trackforce.scenario.spec import Expectations
from trackforce.sweep.metrics import Metrics


def _wall_run(steps=4000):
    """The paper's vehicle driven into a wall at 2 m/s: it stops, rebounds, creeps. Its rows."""
    assert register()
    spec = mujoco.MjSpec()
    spec.option.timestep = 0.001
    spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 0.05])
    spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.2, 5, 1.5], pos=[6, 0, 1.5])
    trackforce.add_vehicle(spec, "paper", prefix="a/", history=5.0)
    model = spec.compile()
    data = mujoco.MjData(model)
    sensor = model.sensor("a/tf_outputs")
    rows = []
    data.ctrl[:] = (2.0, 2.05)
    for _ in range(steps):
        mujoco.mj_step(model, data)
        rows.append(data.sensordata[sensor.adr[0]:sensor.adr[0] + sensor.dim[0]].copy())
    return dict(zip(output_columns(model, "a/"), np.array(rows).T))


def test_after_a_wall_stop_beta_is_nan_below_the_speed_and_defined_above():
    rows = _wall_run()
    slow = rows["speed"] < V_DIRECTION
    assert slow.sum() > 100 and (~slow).sum() > 100            # it drove, hit the wall, crept
    for name in DIRECTION_COLUMNS:
        np.testing.assert_array_equal(np.isnan(rows[name]), slow, err_msg=name)
    moving = (rows["speed"] > 1.0) & (rows["x"] < 3.0)          # before the hull meets the wall
    assert np.abs(rows["beta"][moving]).max() < 0.05           # straight at 2 m/s: no side-slip


def _stats(beta, t=None):
    t = np.arange(len(beta), dtype=float) if t is None else t
    return ColumnStats.of({"t": t, "beta": np.asarray(beta, float), "x": t})


def test_expect_bounds_on_beta_hold_over_the_defined_steps_and_say_so():
    stats = _stats([math.nan, 0.01, 0.03, math.nan])
    assert stats.max["beta"] == (0.03, 2.0) and stats.min["beta"] == (0.01, 1.0) and stats.undefined["beta"] == 2
    ok = Expectations(max={"beta": 0.05}, min={"beta": 0.0})
    assert evaluate(ok, stats) == []
    notes = undefined_notes(ok, stats)
    assert len(notes) == 2 and "checked over the 2 of 4 steps where beta is defined" in notes[0]
    assert evaluate(Expectations(max={"beta": 0.02}), stats) == ["expect.max.beta: max 0.03 at t = 2 s exceeds 0.02"]


def test_expect_on_beta_undefined_everywhere_or_at_the_end_fails_saying_why():
    stats = _stats([math.nan, math.nan])
    out = evaluate(Expectations(max={"beta": 1.0}, final={"beta": (-1.0, 1.0)}), stats)
    assert out == [f"expect.final.beta: beta is undefined (NaN) at the last step: the CoG was slower than "
                   f"{V_DIRECTION:g} m/s: no direction of travel (MODEL.md section 2)",
                   f"expect.max.beta: beta is undefined (NaN) at every step: the CoG was slower than "
                   f"{V_DIRECTION:g} m/s: no direction of travel (MODEL.md section 2)"]


def test_a_nan_elsewhere_still_fails_every_bound():
    stats = ColumnStats.of({"t": np.arange(3.0), "x": np.array([0.0, math.nan, 1.0])})
    out = evaluate(Expectations(max={"x": 10.0}, min={"x": -10.0}), stats)
    assert [m.split(":")[0] for m in out] == ["expect.max.x", "expect.min.x"] and "nan" in out[0]


def test_sweep_metrics_skip_undefined_beta():
    names = ["t", "x", "y", "omega", "speed", "beta", "liftoff_right", "liftoff_left"]
    t = np.linspace(0.0, 10.0, 101)
    speed = np.where(t < 5.0, 1.0, 0.0)                          # moving, then at rest
    beta = np.where(t < 5.0, 0.02, math.nan)
    cols = [t, t, 0 * t, 0 * t, speed, beta, 0 * t, 0 * t]
    m = Metrics(10.0, 100)
    m.add(names, np.column_stack(cols))
    steady = m.steady()
    assert steady["steady"] == 1.0 and math.isnan(steady["side_slip"]) and steady["speed"] == 0.0
    stats = ColumnStats.of(dict(zip(names, cols)))
    assert stats.max["beta"][0] == 0.02


def test_fit_residuals_of_an_undefined_beta_count_as_zero():
    times = np.array([0.0, 1.0, 2.0])
    res = Residuals(("beta",), {"beta": times}, {"beta": np.array([0.01, 0.02, 0.03])}, {"beta": 0.01})
    run = {"t": times, "beta": np.array([math.nan, 0.02, 0.05])}
    np.testing.assert_allclose(res.weighted(run), [0.0, 0.0, 2.0], rtol=1e-12)
    assert res.rms(run)["beta"] == pytest.approx(math.sqrt(0.02 ** 2 / 2))
