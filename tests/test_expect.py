"""[expect]: final ranges, maxima and minima of a run's columns."""

from __future__ import annotations

import numpy as np

from trackforce.scenario.expect import evaluate
from trackforce.scenario.spec import Expectations

COLS = {
    "t": np.array([0.0, 1.0, 2.0, 3.0]),
    "x": np.array([0.0, 5.0, 10.0, 16.5]),
    "yaw": np.array([0.0, 0.05, 0.1, 0.12]),
    "beta": np.array([0.0, 0.07, 0.02, 0.01]),
    "load_right_1": np.array([100.0, 50.0, -12.5, 10.0]),
}


def test_all_hold():
    exp = Expectations(final={"x": (16.0, 17.0), "yaw": (0.12, 0.12)}, max={"beta": 0.07},
                       min={"load_right_1": -12.5})
    assert evaluate(exp, COLS) == []


def test_no_expectations():
    assert evaluate(Expectations(), COLS) == []


def test_final_out_of_range():
    assert evaluate(Expectations(final={"yaw": (0.2, 0.3)}), COLS) == \
        ["expect.final.yaw: 0.12 not in [0.2, 0.3]"]


def test_max_and_min_say_value_and_time():
    out = evaluate(Expectations(max={"beta": 0.06}, min={"load_right_1": 0.0}), COLS)
    assert out == ["expect.max.beta: max 0.07 at t = 1 s exceeds 0.06",
                   "expect.min.load_right_1: min -12.5 at t = 2 s is below 0"]


def test_one_message_per_failure():
    exp = Expectations(final={"x": (0.0, 1.0), "yaw": (0.0, 1.0)}, max={"beta": 0.0, "x": 100.0},
                       min={"yaw": 0.01})
    out = evaluate(exp, COLS)
    assert [m.split(":")[0] for m in out] == ["expect.final.x", "expect.max.beta", "expect.min.yaw"]
    assert all("\n" not in m for m in out)


def test_shown_value_has_enough_digits_to_fail():
    cols = {"t": np.array([0.0]), "x": np.array([17.000000001])}
    out = evaluate(Expectations(final={"x": (16.0, 17.0)}), cols)
    assert out == ["expect.final.x: 17.000000001 not in [16, 17]"]


def test_nan_never_holds():
    cols = {"t": np.array([0.0, 1.0]), "x": np.array([0.0, np.nan])}
    exp = Expectations(final={"x": (-1.0, 1.0)}, max={"x": 1.0}, min={"x": -1.0})
    out = evaluate(exp, cols)
    assert len(out) == 3
    assert "nan not in" in out[0] and "max nan at t = 1 s" in out[1]


def test_missing_column_is_a_failure_not_a_crash():
    assert evaluate(Expectations(max={"nope": 1.0}), COLS) == ["expect.max.nope: the run has no column 'nope'"]
